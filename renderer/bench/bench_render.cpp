// bench_render [scene.gltf] : rays per second of prism rendering
// DamagedHelmet (camera at (0,0,3.2), yfov 0.4, 640x360, 16 spp, depth 5)
// against plain Embree casting as many random incoherent rays into the same
// BVH. The gap is the cost of shading, uplifting, sampling and bookkeeping.
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>

#include "renderer/gltf_loader.h"
#include "renderer/integrator.h"
#include "renderer/sampler.h"
#include "uplift/error.h"
#include "uplift/illuminant.h"
#include "uplift/uplifter.h"

using namespace prism;
using namespace prism::render;

namespace {

struct Row {
  std::string what;
  double seconds;
  uint64_t rays;
};

Row render_row(const Scene& scene, const RayTracer& tracer, const Uplifter& up, const EmissionSpectrum& em,
               const std::string& name) {
  CameraDesc cd;
  cd.yfov = 0.4f;
  cd.to_world = Mat4::translation(0, 0, 3.2);
  RenderSettings s;
  s.width = 640, s.height = 360, s.spp = 16, s.max_depth = 5;
  const Camera cam(cd, s.width, s.height);
  const SpectralContext ctx{&up, &em};
  const LightSet lights(scene, ctx, true, 1.0f);
  const PathIntegrator integrator(scene, tracer, lights, ctx, s.max_depth);
  RenderStats st;
  render_image(integrator, cam, s, st);
  return {"prism render, " + name, st.seconds, st.rays};
}

// Random rays from points on a sphere around the scene towards random
// points inside its bounds: incoherent, and most of them hit.
Row embree_row(const Scene& scene, const RayTracer& tracer, uint64_t count) {
  auto* top = static_cast<RTCScene>(tracer.embree_scene());
  const Vec3f c = scene.bounds.center(), d = scene.bounds.diagonal();
  const float r = 0.5f * length(d);
  std::atomic<uint64_t> hits{0};
  const auto start = std::chrono::steady_clock::now();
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
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char what[128];
  std::snprintf(what, sizeof what, "plain Embree rtcIntersect1, random rays (%.0f%% hit)",
                100.0 * double(hits.load()) / double(count));
  return {what, secs, count};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string path = argc > 1 ? argv[1] : PRISM_DEFAULT_BENCH_SCENE;
    const Scene scene = load_gltf(path);
    const RayTracer tracer(scene);
    const Illuminant il = illuminant("D65");
    const EmissionSpectrum em(il);
    std::vector<Row> rows;
    for (const char* cube : {"builtin-moment-srgb", "builtin-sigmoid-srgb"}) {
      try {
        const auto up = load_uplifter(cube);
        rows.push_back(render_row(scene, tracer, *up, em, cube));
      } catch (const Error& e) {
        std::fprintf(stderr, "bench_render: skipping %s: %s\n", cube, e.what());
      }
    }
    const uint64_t n = rows.empty() ? 20000000 : rows.front().rays;
    rows.push_back(embree_row(scene, tracer, n));
    std::printf("DamagedHelmet, 640x360, 16 spp, max depth 5, camera (0,0,3.2) yfov 0.4\n");
    std::printf("%-60s %10s %12s %10s\n", "what", "time s", "rays", "Mrays/s");
    for (const Row& r : rows)
      std::printf("%-60s %10.3f %12llu %10.2f\n", r.what.c_str(), r.seconds, (unsigned long long)r.rays,
                  double(r.rays) / r.seconds / 1e6);
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 1;
  }
  return 0;
}
