// bench_render [scene.gltf] [--repeat N] [--threads N]
//
// Table 1, throughput: rays per second of prism rendering DamagedHelmet
// (camera at (0,0,3.2), yfov 0.4, 640x360, 16 spp, depth 5) with each
// uplifter, against plain Embree casting as many random incoherent rays
// (rtcIntersect1) into the same BVH in the same run. The gap is the cost of
// shading, uplifting, sampling and bookkeeping.
//
// Table 2, uplift cost: a close-up filling the frame with a colourful RGB
// texture (a quad, orthographic camera, uniform environment), rendered with
// the moment cube and with the sigmoid cube in both interpolation modes at
// equal spp; the ratio moment / sigmoid (coefficient interpolation, its
// faster mode) is the uplift-cost figure.
//
// Every row reports wall time and process CPU time (all threads): on a
// shared machine the CPU-time rate is the steadier figure. With --repeat N
// each row is the fastest of N runs (rows interleaved).
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "renderer/gltf/loader.h"
#include "renderer/integrator/path_integrator.h"
#include "renderer/job/render_job.h"
#include "renderer/base/sampler.h"
#include "common/error.h"
#include "uplift/illuminant.h"
#include "uplift/rgb_space.h"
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

struct Row {
  std::string what;
  double wall = INFINITY, cpu = INFINITY;
  uint64_t rays = 0;
};

// Runs f (which returns a ray count) and keeps the fastest wall and CPU time.
void measure(Row& row, const std::function<uint64_t()>& f) {
  const double w0 = wall_now(), c0 = cpu_now();
  row.rays = f();
  row.wall = std::min(row.wall, wall_now() - w0);
  row.cpu = std::min(row.cpu, cpu_now() - c0);
}

uint64_t render_rays(const Scene& scene, const RayTracer& tracer, const Uplifter& up, const EmissionSpectrum& em,
                     const CameraDesc& cd, int spp, const SpectralBins* bins = nullptr) {
  RenderSettings s;
  s.width = 640, s.height = 360, s.spp = spp, s.max_depth = 5;
  const Camera cam(cd, s.width, s.height);
  const SpectralContext ctx{&up, &em};
  const LightSet lights(scene, ctx, true, 1.0f);
  const PathIntegrator integrator(scene, tracer, lights, ctx, s.max_depth);
  RenderStats st;
  SpectralFilm film;
  if (bins) film = SpectralFilm(s.width, s.height, *bins);
  render_image(integrator, cam, s, st, bins ? &film : nullptr);
  return st.rays;
}

// Random rays from points on a sphere around the scene towards random
// points inside its bounds: incoherent, and most of them hit.
uint64_t embree_rays(const Scene& scene, const RayTracer& tracer, uint64_t count, double& hit_share) {
  auto* top = static_cast<RTCScene>(tracer.embree_scene());
  const Vec3f c = scene.bounds.center(), d = scene.bounds.diagonal();
  const float r = 0.5f * length(d);
  std::atomic<uint64_t> hits{0};
  constexpr uint64_t kChunk = 4096;
  tbb::parallel_for(tbb::blocked_range<uint64_t>(0, (count + kChunk - 1) / kChunk), [&](const auto& range) {
    uint64_t local = 0;
    for (uint64_t chunk = range.begin(); chunk != range.end(); ++chunk) {
      PixelSampler rng(99, chunk, 0);
      for (uint64_t i = chunk * kChunk; i < std::min(count, (chunk + 1) * kChunk); ++i) {
        const float z = 1 - 2 * rng.next(), phi = 2 * kPi * rng.next();
        const float sr = std::sqrt(std::max(0.0f, 1 - z * z));
        const Vec3f o = c + Vec3f{sr * std::cos(phi), sr * std::sin(phi), z} * (1.5f * r);
        const Vec3f t = scene.bounds.lo + Vec3f{rng.next() * d.x, rng.next() * d.y, rng.next() * d.z};
        const Vec3f dir = normalize(t - o);
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
        rh.ray.dir_x = dir.x, rh.ray.dir_y = dir.y, rh.ray.dir_z = dir.z;
        rh.ray.tnear = 0, rh.ray.tfar = INFINITY, rh.ray.mask = ~0u, rh.ray.flags = 0, rh.ray.time = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(top, &ctx, &rh);
        local += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      }
    }
    hits += local;
  });
  hit_share = double(hits.load()) / double(count);
  return count;
}

// No uplift at all (the mean of r, g, b as a flat spectrum): what the
// render costs without the uplifter, so the uplift's share shows.
class FlatUplifter : public Uplifter {
 public:
  void reflectance(const float rgb[3], const float[4], float out[4]) const override {
    const float v = std::clamp((rgb[0] + rgb[1] + rgb[2]) * (1.0f / 3.0f), 0.0f, 1.0f);
    for (int i = 0; i < 4; ++i) out[i] = v;
  }
  RgbSpaceId space() const override { return RgbSpaceId::SRGB; }
  std::string describe() const override { return "flat (no uplift)"; }
};

// The close-up: a 2x2 quad in the z = 0 plane wearing a 512x512 texture of
// hues (x), saturations (y) and a fine value pattern, seen head-on by an
// orthographic camera that it fills. Built in memory, no files.
Scene closeup_scene() {
  Scene s;
  s.source = "close-up";
  Image im;
  im.width = im.height = 512;
  im.bits = 8;
  im.codes8.resize(size_t(512) * 512 * 4);
  const RgbSpace& srgb = rgb_space(RgbSpaceId::SRGB);
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 512; ++x) {
      const float h = float(x) / 512.0f * 6.0f, sat = 0.15f + 0.85f * float(y) / 511.0f;
      const float v = 0.55f + 0.45f * float(((x / 8) ^ (y / 8)) & 3) / 3.0f;
      const int sector = int(h) % 6;
      const float f = h - std::floor(h);
      const float p = v * (1 - sat), q = v * (1 - sat * f), t = v * (1 - sat * (1 - f));
      const float rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
      uint8_t* px = &im.codes8[(size_t(y) * 512 + size_t(x)) * 4];
      for (int c = 0; c < 3; ++c) px[c] = uint8_t(std::lround(255.0 * srgb.encode(rgb[sector][c])));
      px[3] = 255;
    }
  im.lut_rgb.resize(256), im.lut_alpha.resize(256);
  for (int i = 0; i < 256; ++i) {
    im.lut_alpha[size_t(i)] = float(i) / 255.0f;
    im.lut_rgb[size_t(i)] = float(srgb.decode(double(i) / 255.0));
  }
  s.images.push_back(std::move(im));
  Material m;
  m.name = "texture";
  m.base_color_texture.image = 0;
  m.metallic = 0;
  m.roughness = 0.6f;
  m.double_sided = true;
  s.materials.push_back(m);
  Mesh mesh;
  MeshPrimitive p;
  p.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  p.normals.assign(4, Vec3f{0, 0, 1});
  p.uv[0] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = 0;
  for (const Vec3f& v : p.positions) mesh.bounds.extend(v);
  mesh.primitives.push_back(std::move(p));
  s.meshes.push_back(std::move(mesh));
  Instance inst;
  inst.mesh = 0;
  inst.set_transform(Mat4{});
  s.instances.push_back(inst);
  s.bounds = s.meshes[0].bounds;
  return s;
}

void print_table(const std::vector<Row>& rows) {
  std::printf("%-58s %8s %8s %11s %9s %9s\n", "what", "wall s", "cpu s", "rays", "Mrays/s", "Mrays/cpu-s");
  for (const Row& r : rows)
    std::printf("%-58s %8.3f %8.3f %11llu %9.2f %9.2f\n", r.what.c_str(), r.wall, r.cpu, (unsigned long long)r.rays,
                double(r.rays) / r.wall / 1e6, double(r.rays) / r.cpu / 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string path = PRISM_DEFAULT_BENCH_SCENE;
    int repeat = 1, threads = 0;
    bool spectral_only = false;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
      else if (a == "--threads" && i + 1 < argc) threads = std::max(0, std::atoi(argv[++i]));
      else if (a == "--spectral-only") spectral_only = true;
      else if (a == "--help" || a == "-h") {
        std::printf("usage: bench_render [scene.gltf] [--repeat N] [--threads N] [--spectral-only]\n");
        return 0;
      } else path = a;
    }
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
    const int nthreads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));

    const Illuminant il = illuminant("D65");
    const EmissionSpectrum em(il);
    const auto moment = load_uplifter("builtin-moment-srgb");
    const auto sig_spec = load_uplifter("builtin-sigmoid-srgb", Interpolation::Spectra);
    const auto sig_coeff = load_uplifter("builtin-sigmoid-srgb", Interpolation::Coefficients);
    const FlatUplifter flat;
    struct Up {
      const char* name;
      const Uplifter* up;
    } ups[] = {{"moment", moment.get()}, {"sigmoid, spectral interp", sig_spec.get()},
               {"sigmoid, coeff interp", sig_coeff.get()}, {"no uplift (flat grey; reference)", &flat}};
    constexpr int kUps = 4;

    // --- Table 1: DamagedHelmet throughput ------------------------------
    const double l0 = wall_now();
    const Scene scene = load_gltf(path);
    const double load_s = wall_now() - l0;
    const RayTracer tracer(scene);
    CameraDesc cd;
    cd.yfov = 0.4f;
    cd.to_world = Mat4::translation(0, 0, 3.2);
    // --- First table (issue 17): cost of the spectral film, interleaved ---
    {
      const SpectralBins bins = SpectralBins::parse("380:780:5");
      std::vector<Row> sp(2);
      sp[0].what = "moment, XYZ film only";
      sp[1].what = "moment, + spectral film 380:780:5 (81 bins)";
      for (int rep = 0; rep < repeat; ++rep) {
        measure(sp[0], [&] { return render_rays(scene, tracer, *moment, em, cd, 16); });
        measure(sp[1], [&] { return render_rays(scene, tracer, *moment, em, cd, 16, &bins); });
      }
      std::printf("Spectral film cost: %s, 640x360, 16 spp, max depth 5, %d threads (fastest of %d)\n", path.c_str(),
                  nthreads, repeat);
      print_table(sp);
      std::printf("with / without spectral film: %.3fx (wall), %.3fx (cpu); target <= 1.15x\n\n", sp[1].wall / sp[0].wall,
                  sp[1].cpu / sp[0].cpu);
      if (spectral_only) return 0;
    }
    std::vector<Row> rows(kUps + 1);
    for (int i = 0; i < kUps; ++i) rows[size_t(i)].what = std::string("prism render, ") + ups[i].name;
    double hit_share = 0;
    for (int rep = 0; rep < repeat; ++rep) {
      for (int i = 0; i < kUps; ++i)
        measure(rows[size_t(i)], [&] { return render_rays(scene, tracer, *ups[i].up, em, cd, 16); });
      measure(rows[kUps], [&] { return embree_rays(scene, tracer, rows[0].rays, hit_share); });
    }
    char what[128];
    std::snprintf(what, sizeof what, "plain Embree rtcIntersect1, random rays (%.0f%% hit)", 100.0 * hit_share);
    rows[kUps].what = what;
    std::printf("Throughput: %s, 640x360, 16 spp, max depth 5, camera (0,0,3.2) yfov 0.4, %d threads\n",
                path.c_str(), nthreads);
    print_table(rows);
    const double pw = double(rows[0].rays) / rows[0].wall, pc = double(rows[0].rays) / rows[0].cpu;
    const double ew = double(rows[kUps].rays) / rows[kUps].wall, ec = double(rows[kUps].rays) / rows[kUps].cpu;
    std::printf("prism (moment) / plain Embree rays/s: %.0f%% (wall), %.0f%% (cpu); target >= 60%%\n",
                100.0 * pw / ew, 100.0 * pc / ec);
    const size_t tex = scene.texture_bytes(), geo = scene.geometry_bytes();
    std::printf("Scene: load %.2f s; decoded textures %.1f MB + geometry %.1f MB = %.1f MB (3x = %.0f MB); "
                "peak RSS of this process so far %.0f MB\n\n",
                load_s, double(tex) / 1048576.0, double(geo) / 1048576.0, double(tex + geo) / 1048576.0,
                3.0 * double(tex + geo) / 1048576.0, double(peak_memory_bytes()) / 1048576.0);

    // --- Table 2: uplift cost on a textured close-up --------------------
    const Scene close = closeup_scene();
    const RayTracer close_tracer(close);
    CameraDesc oc;
    oc.projection = Projection::Orthographic;
    oc.ymag = 0.55f;  // half height; the 16:9 frame (1.96 x 1.1) lies inside the 2x2 quad
    oc.to_world = Mat4::translation(0, 0, 2);
    std::vector<Row> up_rows(kUps);
    for (int i = 0; i < kUps; ++i) up_rows[size_t(i)].what = std::string("close-up, ") + ups[i].name;
    for (int rep = 0; rep < repeat; ++rep)
      for (int i = 0; i < kUps; ++i)
        measure(up_rows[size_t(i)], [&] { return render_rays(close, close_tracer, *ups[i].up, em, oc, 16); });
    std::printf("Uplift cost: textured quad filling the frame (512x512 hue/saturation texture), 640x360, 16 spp, "
                "max depth 5, %d threads\n",
                nthreads);
    print_table(up_rows);
    std::printf("moment / sigmoid (coeff interp) render time: %.2fx (wall), %.2fx (cpu); target <= 1.3x\n",
                up_rows[0].wall / up_rows[2].wall, up_rows[0].cpu / up_rows[2].cpu);
    std::printf("moment / sigmoid (spectral interp) render time: %.2fx (wall), %.2fx (cpu)\n",
                up_rows[0].wall / up_rows[1].wall, up_rows[0].cpu / up_rows[1].cpu);
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 1;
  }
  return 0;
}
