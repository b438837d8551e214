#include "renderer/integrator.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <memory>

#include "renderer/material.h"
#include "renderer/progress.h"

namespace prism::render {

namespace {

inline float power_heuristic(float a, float b) {
  const float a2 = a * a, b2 = b * b;
  return a2 + b2 > 0 ? a2 / (a2 + b2) : 0.0f;
}

// Origin offset along the geometric normal towards the side of `dir`: a
// scale-aware epsilon against self-intersection.
inline Vec3f offset_origin(const Vec3f& p, const Vec3f& ng, const Vec3f& dir) {
  const float m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), 1.0f});
  const float eps = 2e-5f * m;
  return p + ng * (dot(ng, dir) >= 0 ? eps : -eps);
}

// Dimension blocks of the sampler: 0 camera, 1 + depth for each bounce.
constexpr uint32_t kCameraDims = 0;

}  // namespace

Spectral PathIntegrator::radiance(Ray ray, const Wavelengths& wl, PixelSampler& sampler, uint64_t& rays) const {
  Spectral L(0), beta(1);
  float prev_pdf = 0;
  bool from_camera = true;
  Vec3f prev_p, prev_n;
  const Spectral E = unit_emission(ctx_, wl);
  for (int depth = 0;; ++depth) {
    sampler.start_dimension(1 + uint32_t(depth));
    Hit hit;
    ++rays;
    if (!tracer_.intersect(ray, hit)) {
      if (lights_.has_environment()) {
        const float w = from_camera ? 1.0f : power_heuristic(prev_pdf, lights_.pdf_environment(prev_n, ray.d));
        L += beta * lights_.environment_from(E) * w;
      }
      break;
    }
    const SurfacePoint sp = surface_point(scene_, hit.instance, hit.primitive, hit.triangle, hit.u, hit.v);
    const Vec3f wo = -ray.d;
    const ShadingPoint sh = shade(scene_, ctx_, sp, wo, wl, E);
    if (!sh.emitted.is_black()) {
      float w = 1.0f;
      if (!from_camera)
        w = power_heuristic(prev_pdf, lights_.pdf_triangle(hit.instance, hit.primitive, hit.triangle, prev_p, sp));
      L += beta * sh.emitted * w;
    }
    if (depth >= max_depth_) break;

    const Vec3f wo_local = sh.frame.to_local(wo);
    // Next-event estimation.
    {
      const float u0 = sampler.next(), u1 = sampler.next(), u2 = sampler.next();
      LightSample ls;
      if (lights_.sample(sp.p, sh.ng, wl, E, u0, u1, u2, ls) && dot(ls.wi, sh.ng) > 0) {
        const Vec3f wi_local = sh.frame.to_local(ls.wi);
        const Spectral f = sh.bsdf.eval(wo_local, wi_local);
        if (!f.is_black()) {
          Ray shadow;
          shadow.o = offset_origin(sp.p, sh.ng, ls.wi);
          shadow.d = ls.wi;
          shadow.tmin = 0;
          shadow.tmax = std::isinf(ls.distance) ? INFINITY : ls.distance * (1.0f - 1e-4f);
          ++rays;
          if (!tracer_.occluded(shadow)) {
            const float w = ls.delta ? 1.0f : power_heuristic(ls.pdf, sh.bsdf.pdf(wo_local, wi_local));
            L += beta * f * ls.Li * (std::abs(wi_local.z) * w / ls.pdf);
          }
        }
      }
    }
    // BSDF sampling for the next vertex.
    const float u0 = sampler.next(), u1 = sampler.next(), u2 = sampler.next();
    const auto bs = sh.bsdf.sample(wo_local, u0, u1, u2);
    if (!bs) break;
    const Vec3f wi = sh.frame.to_world(bs->wi);
    if (dot(wi, sh.ng) <= 0) break;  // below the geometric surface: no transmission
    beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
    if (beta.is_black()) break;
    if (depth >= 3) {
      const float q = std::min(0.95f, beta.max());
      if (sampler.next() >= q) break;
      beta *= 1.0f / q;
    }
    prev_pdf = bs->pdf;
    prev_p = sp.p;
    prev_n = sh.ng;
    from_camera = false;
    ray.o = offset_origin(sp.p, sh.ng, wi);
    ray.d = wi;
    ray.tmin = 0;
    ray.tmax = INFINITY;
  }
  // A NaN from a degenerate configuration must not poison the pixel.
  for (int i = 0; i < kSpectralSamples; ++i)
    if (!std::isfinite(L[i])) L[i] = 0;
  return L;
}

Film render_image(const PathIntegrator& integrator, const Camera& camera, const RenderSettings& s,
                  RenderStats& stats) {
  Film film(s.width, s.height);
  constexpr int kTile = 16;
  const int tiles_x = (s.width + kTile - 1) / kTile, tiles_y = (s.height + kTile - 1) / kTile;
  const int tiles = tiles_x * tiles_y;
  std::atomic<uint64_t> rays{0};
  std::atomic<int> done{0};
  std::unique_ptr<tbb::global_control> limit;
  if (s.threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(s.threads));
  const auto start = std::chrono::steady_clock::now();
  ProgressBar progress(s.progress, tiles, "rendering");
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& r) {
    for (int t = r.begin(); t != r.end(); ++t) {
      uint64_t local_rays = 0;
      const int x0 = (t % tiles_x) * kTile, y0 = (t / tiles_x) * kTile;
      for (int y = y0; y < std::min(y0 + kTile, s.height); ++y)
        for (int x = x0; x < std::min(x0 + kTile, s.width); ++x) {
          Vec3 sum{0, 0, 0};
          const uint64_t pixel = uint64_t(y) * uint64_t(s.width) + uint64_t(x);
          for (int k = 0; k < s.spp; ++k) {
            PixelSampler sampler(s.seed, pixel, uint32_t(k));
            sampler.start_dimension(kCameraDims);
            const float jx = sampler.next(), jy = sampler.next(), ul = sampler.next();
            const Wavelengths wl = Wavelengths::sample(ul);
            const Ray ray = camera.generate(float(x) + jx, float(y) + jy);
            const Spectral L = integrator.radiance(ray, wl, sampler, local_rays);
            const Vec3 xyz = xyz_of_sample(L, wl);
            for (int c = 0; c < 3; ++c) sum[c] += xyz[c];
          }
          float* px = film.pixel(x, y);
          for (int c = 0; c < 3; ++c) px[c] = float(sum[c] / double(s.spp));
        }
      rays += local_rays;
      progress.advance(++done);
    }
  });
  progress.finish();
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats.rays = rays;
  stats.samples = uint64_t(s.width) * uint64_t(s.height) * uint64_t(s.spp);
  return film;
}

}  // namespace prism::render
