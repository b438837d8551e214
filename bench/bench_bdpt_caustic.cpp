// bench_bdpt_caustic [--seconds S] [--threads N]: equal-time relative RMSE of
// bidirectional path tracing against path tracing on a glass-ball caustic
// (issue 30's "glass sphere focusing a small lamp onto a floor"): a glass
// ball (radius 0.5, IOR 1.5) over a grey Lambertian floor, lit from the
// upper left either by a spot light aimed at the ball (a point light whose
// light all goes at the ball) or by a small spherical emitter (radius
// 0.05) at the same place; the camera looks straight down at the floor
// where the caustic lands, 48×48. The reference is bdpt at 32× the
// samples bdpt reaches in S seconds (another seed). Prints per light and
// integrator the spp reached in S seconds and the relative RMSE
// sqrt(Σ (a − r)² / Σ r²) of Y over the caustic pixels (reference above
// twice the image median) and over the whole image, then bdpt / path.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_meshes.h"
#include "renderer/integrator/bdpt_integrator.h"
#include "renderer/integrator/path_integrator.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/lights/light_set.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/camera_importance.h"
#include "renderer/scene/ray_tracer.h"
#include "uplift/uplifter.h"
#include "uplift/illuminant.h"

using namespace prism;
using namespace prism::render;

namespace {

// bench::uv_sphere moved to c (c + x: the same floats as building it there).
MeshPrimitive sphere(Vec3f c, float r, int slices, int stacks, int material) {
  MeshPrimitive p = bench::uv_sphere(r, slices, stacks, material);
  for (Vec3f& q : p.positions) q = c + q;
  return p;
}

MeshPrimitive floor_quad(float h, int material) {
  MeshPrimitive p;
  p.positions = {{-h, 0, -h}, {-h, 0, h}, {h, 0, h}, {h, 0, -h}};
  p.normals.assign(4, Vec3f{0, 1, 0});
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = material;
  return p;
}

Scene make_scene(bool spot, Vec3f lamp) {
  Scene s;
  Material floor;
  floor.metallic = 0;
  floor.roughness = 1;
  floor.specular = 0;
  for (int c = 0; c < 3; ++c) floor.base_color[c] = 0.5f;
  Material glass;
  glass.metallic = 0;
  glass.roughness = 0;
  glass.transmission = 1;
  glass.thin_walled = false;
  glass.ior = 1.5f;
  Material emitter;
  emitter.metallic = 0;
  for (int c = 0; c < 3; ++c) emitter.base_color[c] = 0, emitter.emissive[c] = 1;
  s.materials = {floor, glass, emitter};
  const Vec3f centre{0, 1, 0};
  Mesh m;
  m.primitives = {floor_quad(3, 0), sphere(centre, 0.5f, 256, 128, 1)};
  const float lamp_r = 0.05f;
  if (!spot) {
    // Emission 1 / (π r²) per unit area: the same power as a 1 cd... order of
    // magnitude (the comparison is relative).
    m.primitives.push_back(sphere(lamp, lamp_r, 32, 16, 2));
    for (int c = 0; c < 3; ++c) s.materials[2].emissive[c] = 1.0f / (float(M_PI) * lamp_r * lamp_r);
  }
  for (const MeshPrimitive& p : m.primitives)
    for (const Vec3f& v : p.positions) m.bounds.extend(v);
  s.meshes.push_back(m);
  Instance in;
  in.mesh = 0;
  in.set_transform(Mat4{});
  s.instances.push_back(in);
  s.bounds = m.bounds;
  if (spot) {
    PunctualLight L;
    L.type = LightType::Spot;
    L.position = lamp;
    L.direction = normalize(centre - lamp);
    const float cone = std::asin(0.5f / length(centre - lamp)) + 0.02f;
    L.cos_outer = std::cos(cone);
    L.cos_inner = std::cos(cone - 1e-4f);
    L.intensity = 1;
    s.lights.push_back(L);
  }
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 4;
  int threads = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seconds")) seconds = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: bench_bdpt_caustic [--seconds S] [--threads N]\n");
      return 2;
    }
  }
  const auto up = load_uplifter("builtin-moment-srgb", Interpolation::Spectra);
  const Illuminant il = illuminant("D65");
  const EmissionSpectrum emission(il);
  const SpectralContext ctx{up.get(), &emission};
  const Vec3f lamp{-1.6f, 2.6f, 0.2f}, target{1.0f, 0, -0.1f};
  const int size = 48, depth = 8;
  std::printf("%-8s %-5s %8s %12s %12s\n", "light", "integ", "spp", "rmse_caustic", "rmse_image");
  for (const bool spot : {true, false}) {
    Scene scene = make_scene(spot, lamp);
    const RayTracer tracer(scene);
    const LightSet lights(scene, ctx, false, 0);
    const CameraDesc cd = look_at_camera({target.x, 4, target.z + 1e-3f}, target, {0, 1, 0}, 0.2f);
    const Camera camera(cd, size, size);
    const CameraImportance imp(cd, size, size);
    const MultiChannelPathIntegrator path(scene, tracer, {{ctx, &lights}}, {&emission}, depth);
    const BdptIntegrator bdpt(scene, tracer, lights, ctx, nullptr, imp, depth);
    RenderSettings s;
    s.width = s.height = size;
    s.max_depth = depth;
    s.threads = threads;
    s.spp = 1 << 20;
    auto timed = [&](auto& integrator, uint64_t seed, double limit, int& spp) {
      RenderSettings r = s;
      r.seed = seed;
      PassControl c;
      c.time_limit = limit;
      RenderStats stats;
      PassReport report;
      Film f = std::move(render_passes(integrator, camera, r, c, stats, report)[0]);
      spp = report.spp;
      return f;
    };
    int spp_path = 0, spp_bdpt = 0;
    const Film fp = timed(path, 1, seconds, spp_path);
    const Film fb = timed(bdpt, 1, seconds, spp_bdpt);
    RenderSettings r = s;
    r.spp = 32 * spp_bdpt;
    r.seed = 99;
    RenderStats stats;
    PassReport report;
    const auto t0 = std::chrono::steady_clock::now();
    const Film ref = std::move(render_passes(bdpt, camera, r, PassControl{}, stats, report)[0]);
    std::fprintf(stderr, "reference: %d spp in %.1f s\n", r.spp, seconds_since(t0));
    std::vector<double> ys;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) ys.push_back(ref.pixel(x, y)[1]);
    std::vector<double> sorted = ys;
    std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
    const double median = sorted[sorted.size() / 2];
    auto rmse = [&](const Film& f, bool caustic) {
      double num = 0, den = 0;
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
          const double rv = ref.pixel(x, y)[1], a = f.pixel(x, y)[1];
          if (caustic && !(rv > 2 * median)) continue;
          num += (a - rv) * (a - rv), den += rv * rv;
        }
      return std::sqrt(num / den);
    };
    const char* light = spot ? "spot" : "sphere";
    const double pc = rmse(fp, true), pi = rmse(fp, false), bc = rmse(fb, true), bi = rmse(fb, false);
    std::printf("%-8s %-5s %8d %12.4f %12.4f\n", light, "path", spp_path, pc, pi);
    std::printf("%-8s %-5s %8d %12.4f %12.4f\n", light, "bdpt", spp_bdpt, bc, bi);
    std::printf("%-8s %-5s %8s %12.3f %12.3f\n", light, "ratio", "", bc / pc, bi / pi);
  }
  return 0;
}
