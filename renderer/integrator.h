#pragma once
// Unidirectional path tracing with next-event estimation and multiple
// importance sampling (power heuristic) between BSDF sampling and light
// sampling (environment, emissive triangles; punctual lights are delta and
// get no MIS), Russian roulette after 3 bounces, hero wavelength sampling.
//
// Depth convention (pbrt's): max_depth = the number of scattering events;
// 0 renders only directly visible emission, 1 is direct lighting.
//
// Determinism: every random number comes from PixelSampler(seed, pixel,
// sample) with fixed dimension blocks per bounce, and each pixel is
// accumulated by one task in sample order, so the image is bitwise identical
// for any number of threads.
#include <atomic>
#include <cstdint>

#include "renderer/camera.h"
#include "renderer/embree_scene.h"
#include "renderer/film.h"
#include "renderer/lights.h"
#include "renderer/sampler.h"

namespace prism::render {

struct RenderSettings {
  int width = 640, height = 360;
  int spp = 16;
  int max_depth = 5;
  uint64_t seed = 0;
  int threads = 0;        // 0: all cores
  bool progress = false;  // progress bar on stderr
};

struct RenderStats {
  double seconds = 0;
  uint64_t samples = 0;
  uint64_t rays = 0;  // camera + bounce + shadow rays
};

class PathIntegrator {
 public:
  PathIntegrator(const Scene& scene, const RayTracer& tracer, const LightSet& lights, const SpectralContext& ctx,
                 int max_depth)
      : scene_(scene), tracer_(tracer), lights_(lights), ctx_(ctx), max_depth_(max_depth) {}

  // Radiance arriving along `ray` at the 4 wavelengths.
  Spectral radiance(Ray ray, const Wavelengths& wl, PixelSampler& sampler, uint64_t& rays) const;

 private:
  const Scene& scene_;
  const RayTracer& tracer_;
  const LightSet& lights_;
  SpectralContext ctx_;
  int max_depth_;
};

// Renders the whole image into a Film (XYZ). Tiles of 16x16 pixels in
// parallel (TBB).
Film render_image(const PathIntegrator& integrator, const Camera& camera, const RenderSettings& settings,
                  RenderStats& stats);

}  // namespace prism::render
