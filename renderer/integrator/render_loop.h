#pragma once
// The image loop: passes of samples per pixel over the whole image (tiles
// of 16×16 in parallel, TBB; pass sizes from pass_schedule.h), every
// sample's XYZ added to its pixel's exact 128-bit fixed-point sum
// (sample_sums.h). Sample k of a pixel always uses PixelSampler(seed,
// pixel, k) and integer sums do not depend on the order of addition, so a
// render is bitwise the same for any thread count, pass sizes or split of
// its sample range across machines. Between passes the loop checks a time
// budget, a stop request (signals) and the checkpoint interval.
#include <atomic>
#include <functional>
#include <vector>

#include "renderer/film/film.h"
#include "renderer/integrator/path_integrator.h"
#include "renderer/scene/camera.h"
#include "renderer/film/sample_sums.h"
#include "renderer/film/spectral_film.h"

namespace prism::render {

struct RenderSettings {
  int width = 640, height = 360;
  int spp = 16;
  // Render only samples [first_sample, spp) of every pixel (a part of a
  // split render, docs/split-renders.md); 0: all.
  int first_sample = 0;
  int max_depth = 12;  // Cycles' default (issue 29; docs/measurements/max-depth.md)
  uint64_t seed = 0;
  int threads = 0;        // 0: all cores
  bool progress = false;  // progress bar on stderr
  // Adaptive sampling (adaptive_sampling.h) when > 0: spp is the most a
  // pixel gets, min_spp the least; not with first_sample > 0.
  double noise_threshold = 0;
  int min_spp = 16;
};

struct RenderStats {
  double seconds = 0;
  uint64_t samples = 0;
  uint64_t rays = 0;  // camera + bounce + shadow rays
};

struct PassControl {
  // Seconds; 0: none. After the first pass, a pass renders only as many
  // samples as the previous pass's time per sample says fit the time
  // left, and none when not one fits.
  double time_limit = 0;
  // Seconds between calls of `checkpoint` (0: none), with the films so far
  // and their spp.
  double checkpoint_interval = 0;
  // Adaptive renders: spp is the most any pixel has.
  std::function<void(const std::vector<Film>&, int spp)> checkpoint;
  const std::atomic<bool>* stop = nullptr;  // stop after the current pass when set
  // When set, the fraction done so far: tiles of passes, or with a time
  // limit the share of the budget spent (for a caller on another thread).
  std::atomic<double>* fraction = nullptr;
  // Optional spectral films, one per output film, fed with every sample
  // and finished (divided by the spp rendered) at the end.
  std::vector<SpectralFilm>* spectral = nullptr;
  // When set: the exact sample sums of every film (for partial renders).
  std::vector<SampleSums>* sums = nullptr;
  // Film alpha (docs/compositing.md): every film gets `alpha`, from the
  // integrator's per-sample transparency, summed exactly like XYZ (and
  // into `sums`' alpha for partial renders).
  bool alpha = false;
  // With alpha: the scene has a shadow catcher (3 more exact sums a pixel).
  bool catcher = false;
};

struct PassReport {
  int spp = 0;                  // samples per pixel rendered
  bool stopped = false;         // by `stop`
  bool out_of_time = false;     // by `time_limit` before settings.spp
  // The last pass alone: it was sized to fit the budget, so the render
  // ends at most about this long after it.
  double last_pass_seconds = 0;
  // Adaptive renders: the samples each pixel received (row-major), their
  // mean and least; spp is then the most.
  std::vector<uint32_t> pixel_spp;
  std::vector<float> pixel_error;  // each pixel's estimated relative error at the end (adaptive_sampling.h)
  std::vector<float> pixel_cost;   // each pixel's counted cost per sample (adaptive_sampling.h)
  double image_error = 0;          // the estimated image error T aims at
  double spp_mean = 0;
  int spp_min = 0;
};

// settings.spp is the number of samples (the upper bound with a time
// limit). One Film per channel × illuminant (index c * illuminants + k).
std::vector<Film> render_passes(const MultiChannelPathIntegrator& integrator, const Camera& camera,
                                const RenderSettings& settings, const PassControl& control, RenderStats& stats,
                                PassReport& report);

// The same with bidirectional path tracing (bdpt_integrator.h): one film per
// lane (channel × illuminant), light tracing's splats into each; throws
// prism::Error (one line) for spectral films or alpha. Adaptive: light
// tracing's splats kept apart per lane and counted over the image's mean
// count (splat_statistics.h).
class BdptIntegrator;
std::vector<Film> render_passes(const BdptIntegrator& integrator, const Camera& camera,
                                const RenderSettings& settings, const PassControl& control, RenderStats& stats,
                                PassReport& report);

// Renders the whole image into a Film (XYZ): render_passes() without a time limit or checkpoints.
Film render_image(const PathIntegrator& integrator, const Camera& camera, const RenderSettings& settings,
                  RenderStats& stats, SpectralFilm* spectral = nullptr);
// One Film per channel x illuminant (index c * illuminants + k), one pass.
// spectral: optional film sinks, one per output film (same index), fed with
// every sample's (pixel, wavelengths, L) and finished at the end.
std::vector<Film> render_images(const MultiChannelPathIntegrator& integrator, const Camera& camera,
                                const RenderSettings& settings, RenderStats& stats,
                                std::vector<SpectralFilm>* spectral = nullptr);

}  // namespace prism::render
