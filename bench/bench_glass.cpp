// bench_glass [--repeat N] [--threads N] [--spp N]
//
// Glass-heavy scene (issue 13): nine glass spheres (radius 0.3, 64×32
// facets, instanced) over a grey diffuse floor under a uniform white
// environment, 320×180, depth 12, camera looking down at 35°. Rows: smooth
// glass, rough glass (roughness 0.3), smooth dispersive glass (N-BK7
// catalogue; and Abbe 20 for strong dispersion), each rendered with 4
// seeds: rays/s, and the noise as the mean over pixels of the variance of
// Y between the seeds (of one seed's image, so independent of the seed
// count), and the efficiency 1 / (variance × seconds). The dispersive rows
// report their cost and variance relative to the non-dispersive smooth row
// at equal spp (target: cost ≤ 1.5×).
//
// The scene is built in code with the transmission fields set directly
// (the glTF loader fills the same fields from the KHR extensions).
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_meshes.h"
#include "renderer/integrator/path_integrator.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/scene/optics_catalogue.h"
#include "common/error.h"
#include "uplift/illuminant.h"
#include "uplift/uplifter.h"

using namespace prism;
using namespace prism::render;

namespace {

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
double wall_now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Variant: 0 smooth, 1 rough, 2 N-BK7 (dispersive), 3 Abbe 20 (dispersive).
Scene glass_scene(int variant) {
  Scene s;
  s.source = "glass spheres";
  Material floor;
  floor.metallic = 0, floor.roughness = 0.8f;
  floor.base_color[0] = floor.base_color[1] = floor.base_color[2] = 0.5f;
  Material glass;
  glass.metallic = 0, glass.roughness = variant == 1 ? 0.3f : 0.0f;
  glass.transmission = 1, glass.thin_walled = false;
  if (variant == 2) glass.dielectric = find_dielectric("N-BK7");
  if (variant == 3) glass.dispersion = 1.0f;  // Abbe number 20
  s.materials = {floor, glass};
  Mesh fm;
  MeshPrimitive q;
  q.positions = {{-4, 0, -4}, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}};
  q.normals.assign(4, Vec3f{0, 1, 0});
  q.indices = {0, 1, 2, 0, 2, 3};
  q.material = 0;
  fm.primitives.push_back(q);
  Mesh sm;
  sm.primitives.push_back(bench::uv_sphere(0.3f, 64, 32, 1));
  for (Mesh* m : {&fm, &sm})
    for (const Vec3f& v : m->primitives[0].positions) m->bounds.extend(v);
  s.meshes = {fm, sm};
  Instance f;
  f.mesh = 0;
  f.set_transform(Mat4{});
  s.instances.push_back(f);
  for (int i = 0; i < 9; ++i) {
    Instance in;
    in.mesh = 1;
    in.set_transform(Mat4::translation(-0.8 + 0.8 * (i % 3), 0.3, -0.8 + 0.8 * (i / 3)));
    s.instances.push_back(in);
  }
  for (const Instance& in : s.instances) {
    const Bounds3f& b = s.meshes[size_t(in.mesh)].bounds;
    for (int c = 0; c < 8; ++c) {
      const double p[3] = {c & 1 ? b.hi.x : b.lo.x, c & 2 ? b.hi.y : b.lo.y, c & 4 ? b.hi.z : b.lo.z};
      const Mat4& m = in.to_world;
      s.bounds.extend(Vec3f{float(m.m[0] * p[0] + m.m[4] * p[1] + m.m[8] * p[2] + m.m[12]),
                            float(m.m[1] * p[0] + m.m[5] * p[1] + m.m[9] * p[2] + m.m[13]),
                            float(m.m[2] * p[0] + m.m[6] * p[1] + m.m[10] * p[2] + m.m[14])});
    }
  }
  return s;
}

struct Row {
  std::string what;
  double wall = INFINITY, cpu = INFINITY, variance = 0;
  uint64_t rays = 0;
};

}  // namespace

int main(int argc, char** argv) {
  try {
    int repeat = 1, threads = 0, spp = 16;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
      else if (a == "--threads" && i + 1 < argc) threads = std::max(0, std::atoi(argv[++i]));
      else if (a == "--spp" && i + 1 < argc) spp = std::max(1, std::atoi(argv[++i]));
      else {
        std::printf("usage: bench_glass [--repeat N] [--threads N] [--spp N]\n");
        return a == "--help" || a == "-h" ? 0 : 1;
      }
    }
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
    const int nthreads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    const Illuminant il = illuminant("D65");
    const EmissionSpectrum em(il);
    const auto up = load_uplifter("builtin-moment-srgb");
    const SpectralContext ctx{up.get(), &em};
    const char* names[] = {"smooth glass (ior 1.5)", "rough glass (roughness 0.3)", "dispersive glass (N-BK7, V 64)",
                           "dispersive glass (Abbe 20)"};
    constexpr int kRows = 4, kSeeds = 4;
    std::vector<Row> rows(kRows);
    RenderSettings s;
    s.width = 320, s.height = 180, s.spp = spp, s.max_depth = 12;
    CameraDesc cd;
    cd.yfov = 0.6f;
    cd.to_world = Mat4::translation(0, 1.9, 2.6) * Mat4::rotation(-std::sin(0.305), 0, 0, std::cos(0.305));
    const Camera cam(cd, s.width, s.height);
    for (int rep = 0; rep < repeat; ++rep)
      for (int r = 0; r < kRows; ++r) {
        const Scene scene = glass_scene(r);
        const RayTracer tracer(scene);
        const LightSet lights(scene, ctx, true, 1.0f);
        const PathIntegrator integrator(scene, tracer, lights, ctx, s.max_depth);
        std::vector<Film> films;
        const double w0 = wall_now(), c0 = cpu_now();
        uint64_t rays = 0;
        for (int k = 0; k < kSeeds; ++k) {
          RenderStats st;
          s.seed = uint64_t(100 + k);
          films.push_back(render_image(integrator, cam, s, st));
          rays += st.rays;
        }
        Row& row = rows[size_t(r)];
        row.what = names[r];
        row.wall = std::min(row.wall, (wall_now() - w0) / kSeeds);
        row.cpu = std::min(row.cpu, (cpu_now() - c0) / kSeeds);
        row.rays = rays / kSeeds;
        double var = 0;
        for (int y = 0; y < s.height; ++y)
          for (int x = 0; x < s.width; ++x) {
            double m = 0, m2 = 0;
            for (const Film& f : films) m += f.pixel(x, y)[1], m2 += double(f.pixel(x, y)[1]) * f.pixel(x, y)[1];
            m /= kSeeds;
            var += (m2 / kSeeds - m * m) * kSeeds / (kSeeds - 1);
          }
        row.variance = var / (double(s.width) * s.height);
      }
    std::printf("Glass: 9 spheres over a floor, uniform white environment, %dx%d, %d spp, max depth %d, %d threads, "
                "moment cube, D65 (per render; variance of Y between %d seeds)\n",
                s.width, s.height, spp, s.max_depth, nthreads, kSeeds);
    std::printf("%-34s %8s %8s %11s %9s %11s %11s %10s %10s\n", "what", "wall s", "cpu s", "rays", "Mrays/s",
                "Mrays/cpu-s", "var(Y)", "1/(var*s)", "cost, var");
    for (const Row& r : rows)
      std::printf("%-34s %8.3f %8.3f %11llu %9.2f %11.2f %11.3e %10.3g  %4.2fx %5.2fx\n", r.what.c_str(), r.wall, r.cpu,
                  (unsigned long long)r.rays, double(r.rays) / r.wall / 1e6, double(r.rays) / r.cpu / 1e6, r.variance,
                  1.0 / (r.variance * r.cpu), r.cpu / rows[0].cpu, r.variance / rows[0].variance);
    std::printf("dispersive (N-BK7) / smooth at equal spp: cost %.2fx (cpu), %.2fx (wall), variance %.2fx; target cost <= 1.5x\n",
                rows[2].cpu / rows[0].cpu, rows[2].wall / rows[0].wall, rows[2].variance / rows[0].variance);
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_glass: %s\n", e.what());
    return 1;
  }
  return 0;
}
