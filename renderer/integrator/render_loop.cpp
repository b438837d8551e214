#include "renderer/integrator/render_loop.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <memory>

#include "renderer/base/deferred.h"
#include "renderer/base/wavelength_sequence.h"
#include "renderer/integrator/adaptive_sampling.h"
#include "renderer/integrator/bdpt_integrator.h"
#include "renderer/integrator/pass_schedule.h"
#include "common/progress.h"
#include "common/hot_text.h"
#include "common/error.h"
#include "renderer/film/splat_film.h"
#include <type_traits>

namespace prism::render {

namespace {

// Dimension block 0 of the sampler is the camera's.
constexpr uint32_t kCameraDims = 0;

// Means of the exact sums (renderer/film/sample_sums.h) over `spp` samples,
// or over each pixel's own count (adaptive renders).
// splats (adaptive bdpt): light tracing's sums kept apart (the layout of
// `sum`), each film's light-traced part P · Σ X / N over all N samples
// (splat_statistics.h).
std::vector<Film> films_of(const std::vector<SampleSum>& sum, int n, int width, int height, int spp,
                           const std::vector<SampleSum>& coverage = {}, const std::vector<SampleSum>& catcher = {},
                           const std::vector<uint32_t>* counts = nullptr,
                           const std::vector<SampleSum>* splats = nullptr) {
  std::vector<Film> films(size_t(n), Film(width, height));
  const size_t pixels = size_t(width) * size_t(height);
  auto count = [&](size_t p) { return counts ? int((*counts)[p]) : spp; };
  if (!coverage.empty())
    for (Film& f : films) {
      f.alpha.resize(pixels);
      for (size_t p = 0; p < pixels; ++p)
        f.alpha[p] = catcher.empty() ? pixel_alpha(from_fixed(coverage[p]), 0, 0, 0, count(p))
                                     : pixel_alpha(from_fixed(coverage[p]), from_fixed(catcher[3 * p]),
                                                   from_fixed(catcher[3 * p + 1]), from_fixed(catcher[3 * p + 2]),
                                                   count(p));
    }
  uint64_t total = 0;
  if (splats)
    for (size_t p = 0; p < pixels; ++p) total += uint64_t(count(p));
  for (size_t p = 0; p < pixels; ++p) {
    const double d = double(count(p));
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        const size_t k = (p * size_t(n) + size_t(i)) * 3 + size_t(c);
        float& out = films[size_t(i)].xyz[p * 3 + size_t(c)];
        if (!splats) {
          out = d > 0 ? float(from_fixed(sum[k]) / d) : 0.0f;
        } else if (uint64_t(count(p)) * pixels == total) {
          // The pixel has the image's mean count: the one sum a fixed
          // render divides (bitwise that render where every pixel has it).
          out = d > 0 ? float(from_fixed(sum[k] + (*splats)[k]) / d) : 0.0f;
        } else {
          const double cam = d > 0 ? from_fixed(sum[k]) / d : 0.0;
          out = float(cam + (total > 0 ? from_fixed((*splats)[k]) * double(pixels) / double(total) : 0.0));
        }
      }
  }
  return films;
}

// One pixel's samples [k0, k1) of a pass (Integrator: MultiChannelPathIntegrator
// or BdptIntegrator, whose light tracing splats into `splats`).
template <class Integrator>
struct PixelJob {
  const Integrator& integrator;
  const Camera& camera;
  const CmfTable& cmf;
  uint64_t seed;
  int x, y;
  uint64_t pixel;
  int k0, k1;
  SplatBuffer* splats = nullptr;
};

template <class Integrator>
constexpr bool kBidirectional = std::is_same_v<Integrator, BdptIntegrator>;

// A sample's camera ray and wavelengths (sampler dimension block 0). The
// hero wavelength is stratified over the pixel's samples k
// (base/wavelength_sequence.h); the third number picks the hero lane.
template <class I>
inline Ray camera_sample(const PixelJob<I>& j, PixelSampler& sampler, Wavelengths& wl, int k) {
  sampler.start_dimension(kCameraDims);
  const float jx = sampler.next(), jy = sampler.next(), ul = sampler.next();
  wl = j.integrator.wavelengths().sample(stratified_wavelength_u(wavelength_scramble(j.seed, j.pixel), uint32_t(k), ul));
  if (j.camera.has_lens()) [[unlikely]] {
    // The aperture point: two more numbers of the camera's block, drawn
    // only with a lens, so pinhole renders keep their random numbers.
    float lu, lv;
    sampler.next2(lu, lv);
    return j.camera.generate(float(j.x) + jx, float(j.y) + jy, lu, lv);
  }
  return j.camera.generate(float(j.x) + jx, float(j.y) + jy);
}

// Adaptive sampling's batch sums (adaptive_sampling.h): sample k's XYZ
// into the pixel's running batch, and a completed batch's mean, in linear
// sRGB (m: XYZ → RGB, row-major), squared into Σ m². In k order, per
// pixel: the same doubles for any pass split.
inline void add_to_batch(const Vec3& xyz, int k, SampleSum* sq, double* carry, const double* m,
                         AdaptiveSampling::Coarse* coarse) {
  for (int c = 0; c < 3; ++c) carry[c] += xyz[size_t(c)];
  // Level −1: pairs of samples.
  AdaptiveSampling::Coarse& pair = coarse[AdaptiveSampling::kLevels - 1];
  for (int c = 0; c < 3; ++c) pair.carry[c] += float(xyz[size_t(c)]);
  if (k % 2 == 1) {
    for (int r = 0; r < 3; ++r) {
      const float v = (float(m[r * 3]) * pair.carry[0] + float(m[r * 3 + 1]) * pair.carry[1] +
                       float(m[r * 3 + 2]) * pair.carry[2]) / 2;
      pair.sq[r] += v * v, pair.sum[r] += v;
    }
    for (int c = 0; c < 3; ++c) pair.carry[c] = 0;
  }
  if ((k + 1) % AdaptiveSampling::kBatch == 0) {
    double S[3] = {carry[0], carry[1], carry[2]};
    for (int r = 0; r < 3; ++r) {
      const double v = (m[r * 3] * S[0] + m[r * 3 + 1] * S[1] + m[r * 3 + 2] * S[2]) / AdaptiveSampling::kBatch;
      sq[r] += to_fixed(v * v);
    }
    for (int c = 0; c < 3; ++c) carry[c] = 0;
    // The coarser levels: a closed batch's sum into the next level's.
    for (int l = 1; l < AdaptiveSampling::kLevels; ++l) {
      AdaptiveSampling::Coarse& cl = coarse[l - 1];
      for (int c = 0; c < 3; ++c) cl.carry[c] += float(S[c]);
      const int size = AdaptiveSampling::kBatch << (2 * l);
      if ((k + 1) % size != 0) break;
      for (int c = 0; c < 3; ++c) S[c] = cl.carry[c], cl.carry[c] = 0;
      for (int r = 0; r < 3; ++r) {
        const double v = (m[r * 3] * S[0] + m[r * 3 + 1] * S[1] + m[r * 3 + 2] * S[2]) / size;
        cl.sq[r] += float(v * v), cl.sum[r] += float(v);
      }
    }
  }
}

// One film, no spectral bins (`prism render`): the per-sample loop of
// most renders, apart from the general one below (together they made the
// pass loop 8.4 KB of code beside the path vertex's; this one is 3.1 KB,
// in the hot text).
// Adaptive: also the batch sums of X, Y, Z (add_to_batch).
template <class I, bool Adaptive>
[[gnu::noinline]] PRISM_HOT void one_film_samples(const PixelJob<I>& j, uint64_t& rays, SampleSum* acc,
                                                  SampleSum* sq = nullptr, double* carry = nullptr,
                                                  const double* m = nullptr,
                                                  AdaptiveSampling::Coarse* coarse = nullptr) {
  SampleSum s0[3] = {0, 0, 0};
  for (int k = j.k0; k < j.k1; ++k) {
    PixelSampler sampler(j.seed, j.pixel, uint32_t(k));
    Wavelengths wl;
    const Ray ray = camera_sample(j, sampler, wl, k);
    Spectral L;
    if constexpr (kBidirectional<I>) {
      j.integrator.radiance(ray, wl, sampler, rays, &L, *j.splats);
      if constexpr (Adaptive) j.splats->end_subpath();  // the subpath's Σ X² (splat_film.h)
    } else
      j.integrator.radiance(ray, wl, sampler, rays, &L);
    const Vec3 xyz = xyz_of_sample(L, wl, j.cmf);
    for (int c = 0; c < 3; ++c) s0[c] += to_fixed(xyz[size_t(c)]);
    if constexpr (Adaptive) add_to_batch(xyz, k, sq, carry, m, coarse);
  }
  for (int c = 0; c < 3; ++c) acc[c] += s0[c];
}

// A thread's buffers for all_film_samples.
struct PixelScratch {
  std::vector<Spectral> L;
  std::vector<SampleSum> pixel_sum;  // the pixel's sums of this pass
  std::vector<double> bins;          // the pixel's spectral sums of this pass
  PixelScratch(int n, size_t nb) : L(size_t(n)), pixel_sum(size_t(n) * 3), bins(size_t(n) * nb) {}
};

// Every film (channel × illuminant) and the optional spectral films. The
// pixel's sums of the pass are added to `acc` once (the same integers:
// integer addition is associative). bdpt: its splats go to j.splats (no
// alpha or spectral films; adaptive: each subpath's squares closed).
template <class I>
[[gnu::noinline]] void all_film_samples(const PixelJob<I>& j, int n, std::vector<SpectralFilm>* spectral,
                                        PixelScratch& sc, uint64_t& rays, SampleSum* acc, SampleSum* coverage,
                                        SampleSum* catcher, SampleSum* sq, double* carry, const double* m,
                                        AdaptiveSampling::Coarse* coarse) {
  SampleSum covered = 0, caught[3] = {0, 0, 0};
  const size_t nb = sc.bins.size() / size_t(n);
  std::fill(sc.bins.begin(), sc.bins.end(), 0.0);
  std::fill(sc.pixel_sum.begin(), sc.pixel_sum.end(), SampleSum(0));
  for (int k = j.k0; k < j.k1; ++k) {
    PixelSampler sampler(j.seed, j.pixel, uint32_t(k));
    Wavelengths wl;
    const Ray ray = camera_sample(j, sampler, wl, k);
    if constexpr (kBidirectional<I>) {
      j.integrator.radiance(ray, wl, sampler, rays, sc.L.data(), *j.splats);
      if (sq) j.splats->end_subpath();  // adaptive: the subpath's Σ X² (splat_film.h)
    } else if (coverage) {
      AlphaSample a;
      j.integrator.radiance(ray, wl, sampler, rays, sc.L.data(), &a);
      covered += to_fixed(1.0 - double(a.transparency) - double(a.catcher));
      if (a.catcher > 0) {
        caught[0] += to_fixed(a.catcher);
        caught[1] += to_fixed(a.lit);
        caught[2] += to_fixed(a.shadowed);
      }
    } else {
      j.integrator.radiance(ray, wl, sampler, rays, sc.L.data());
    }
    for (int i = 0; i < n; ++i) {
      const Vec3 xyz = xyz_of_sample(sc.L[size_t(i)], wl, j.cmf);
      for (int c = 0; c < 3; ++c) sc.pixel_sum[size_t(i * 3 + c)] += to_fixed(xyz[size_t(c)]);
      if (sq) add_to_batch(xyz, k, sq + i * 3, carry + i * 3, m, coarse + i * AdaptiveSampling::kLevels);
    }
    if (nb)
      for (int i = 0; i < n; ++i) (*spectral)[size_t(i)].add(&sc.bins[size_t(i) * nb], wl, sc.L[size_t(i)]);
  }
  for (size_t i = 0; i < sc.pixel_sum.size(); ++i) acc[i] += sc.pixel_sum[i];
  if (coverage) *coverage += covered;
  if (catcher)
    for (int k = 0; k < 3; ++k) catcher[k] += caught[k];
  if (nb)
    for (int i = 0; i < n; ++i) (*spectral)[size_t(i)].accumulate(j.x, j.y, &sc.bins[size_t(i) * nb]);
}

// render_passes for either integrator; splats: BdptIntegrator's (a splat
// film per film; no alpha or spectral films). Adaptive bdpt keeps the
// splats apart from the camera samples' sums (splat_statistics.h).
template <class Integrator>
std::vector<Film> render_passes_of(const Integrator& integrator, const Camera& camera, const RenderSettings& s,
                                   const PassControl& control, RenderStats& stats, PassReport& report,
                                   SplatFilm* splats) {
  using clock = std::chrono::steady_clock;
  const int n = integrator.channels() * integrator.illuminants();
  constexpr int kTile = 16;
  const int tiles_x = (s.width + kTile - 1) / kTile, tiles_y = (s.height + kTile - 1) / kTile;
  const int tiles = tiles_x * tiles_y;
  // Samples [first, spp) in passes sized by PassSchedule. The sums are exact
  // integers, so neither the pass sizes nor where a range starts changes them.
  const int first = std::clamp(s.first_sample, 0, s.spp);
  if (control.spectral && int(control.spectral->size()) != n)
    throw std::invalid_argument("render_passes: one spectral film per film");
  const size_t nb = control.spectral ? size_t((*control.spectral)[0].bins().count) : 0;
  // Exact running sums (sample_sums.h): pixel-major, then film, then XYZ.
  std::vector<SampleSum> sum(size_t(s.width) * size_t(s.height) * size_t(n) * 3, 0);
  std::vector<SampleSum> coverage(control.alpha ? size_t(s.width) * size_t(s.height) : 0, 0);
  std::vector<SampleSum> catcher(control.alpha && control.catcher ? size_t(s.width) * size_t(s.height) * 3 : 0, 0);
  // Adaptive sampling: per-pixel counts, batch sums, rays and each pass's plan.
  std::unique_ptr<AdaptiveSampling> adapt;
  if (s.noise_threshold > 0) {
    if (first > 0) throw std::invalid_argument("render_passes: adaptive sampling renders whole images (no first_sample)");
    if (nb) throw std::invalid_argument("render_passes: spectral films are not adaptive");
    adapt = std::make_unique<AdaptiveSampling>(s.width, s.height, n, s.noise_threshold, s.min_spp, s.spp);
  }
  // Adaptive bdpt: light tracing's exact Σ X (XYZ) and Σ X² (linear sRGB) per pixel.
  std::unique_ptr<SplatFilm> adaptive_splats;
  std::vector<SampleSum> splat_sum, splat_sq;
  if (adapt && splats) {
    adaptive_splats = std::make_unique<SplatFilm>(s.width, s.height, n, adapt->xyz_to_rgb());
    splats = adaptive_splats.get();
    splat_sum.assign(size_t(s.width) * size_t(s.height) * size_t(n) * 3, 0);
    splat_sq.assign(splat_sum.size(), 0);
    adapt->set_splats(&splat_sum, &splat_sq);
  }
  const std::vector<SampleSum>* kept_splats = adaptive_splats ? &splat_sum : nullptr;
  const CmfTable& cmf = CmfTable::get();
  std::atomic<uint64_t> rays{0};
  std::unique_ptr<tbb::global_control> limit;
  if (s.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(s.threads));
  const auto start = clock::now();
  auto since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  const bool timed = control.time_limit > 0;
  const bool checkpointing = control.checkpoint && control.checkpoint_interval > 0;
  // Untimed, every pass has kPassSamples samples but the last (the bar
  // counts tiles of passes); a timed render draws no bar.
  const int64_t passes = (s.spp - first + PassSchedule::kPassSamples - 1) / PassSchedule::kPassSamples;
  ProgressBar progress(s.progress && !timed, int(std::min<int64_t>(passes * tiles, 1 << 30)), "rendering");
  std::atomic<int> done{0};
  report = PassReport{};
  auto last_checkpoint = start;
  int spp_done = first, pass = 0;
  PassSchedule::State schedule;
  schedule.remaining = s.spp - first;
  double seconds_per_cost = 0;  // adaptive: the last pass's seconds per cost unit
  std::atomic<bool> cut{false};  // adaptive: a pass cut short by the time limit or SIGINT
  auto most_count = [&] { return adapt ? int(*std::max_element(adapt->counts().begin(), adapt->counts().end())) : 0; };
  for (;;) {
    if (pass > 0) {  // between passes
      if (control.stop && control.stop->load()) {
        report.stopped = true;
        break;
      }
      if (checkpointing && since(last_checkpoint) >= control.checkpoint_interval) {
        control.checkpoint(films_of(sum, n, s.width, s.height, spp_done - first, coverage, catcher,
                                    adapt ? &adapt->counts() : nullptr, kept_splats),
                           adapt ? most_count() : spp_done - first);
        last_checkpoint = clock::now();
      }
    }
    int samples;
    if (adapt) {
      // The pass's samples per pixel (adaptive_sampling.h), decided from the
      // integer sums and counted rays only; a time limit caps its cost.
      const double budget =
          timed && seconds_per_cost > 0 ? (control.time_limit - since(start)) / seconds_per_cost : INFINITY;
      samples = adapt->plan(sum, budget, timed);
      if (samples == 0) {
        report.out_of_time = adapt->out_of_budget();
        break;
      }
    } else {
      schedule.budget_left = timed ? control.time_limit - since(start) : INFINITY;
      samples = PassSchedule::next(schedule);
      if (samples == 0) {
        report.out_of_time = schedule.remaining > 0;
        break;
      }
    }
    ++pass;
    const int k0 = spp_done, k1 = k0 + samples;
    const auto pass_start = clock::now();
    if (adapt) {
      // The pixels the pass samples, in tile order, shared out one by one
      // (not by tile: late passes have few pixels, often in one tile).
      std::vector<uint32_t> todo;
      for (int t = 0; t < tiles; ++t) {
        const int x0 = (t % tiles_x) * kTile, y0 = (t / tiles_x) * kTile;
        for (int y = y0; y < std::min(y0 + kTile, s.height); ++y)
          for (int x = x0; x < std::min(x0 + kTile, s.width); ++x)
            if (adapt->add(size_t(y) * size_t(s.width) + size_t(x)) > 0) todo.push_back(uint32_t(y * s.width + x));
      }
      tbb::parallel_for(tbb::blocked_range<size_t>(0, todo.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
        Deferred<PixelScratch> scratch;  // several films only
        if (n > 1 || control.alpha) scratch.emplace(n, 0);
        SplatBuffer* splat_buffer = splats ? &splats->local() : nullptr;
        uint64_t local_rays = 0;
        for (size_t i = r.begin(); i != r.end(); ++i) {
          const uint64_t pixel = todo[i];
          // A time limit or SIGINT ends the pass between pixels (each
          // pixel's mean is over its own count, so the image stays whole).
          if ((timed && since(start) >= control.time_limit) || (control.stop && control.stop->load())) {
            cut = true;
            continue;
          }
          const int x = int(pixel % uint64_t(s.width)), y = int(pixel / uint64_t(s.width));
          SampleSum* acc = &sum[size_t(pixel) * size_t(n) * 3];
          uint32_t& count = adapt->counts()[size_t(pixel)];
          const int a0 = int(count), a1 = a0 + int(adapt->add(size_t(pixel)));
          const uint64_t rays0 = local_rays;
          const PixelJob<Integrator> job{integrator, camera, cmf, s.seed, x, y, pixel, a0, a1, splat_buffer};
          if (n == 1 && !control.alpha)
            one_film_samples<Integrator, true>(job, local_rays, acc, adapt->squares(size_t(pixel)),
                                               adapt->carry(size_t(pixel)), adapt->xyz_to_rgb(), adapt->coarse(size_t(pixel)));
          else
            all_film_samples(job, n, nullptr, *scratch, local_rays, acc,
                             control.alpha ? &coverage[size_t(pixel)] : nullptr,
                             catcher.empty() ? nullptr : &catcher[3 * size_t(pixel)], adapt->squares(size_t(pixel)),
                             adapt->carry(size_t(pixel)), adapt->xyz_to_rgb(), adapt->coarse(size_t(pixel)));
          count = uint32_t(a1);
          adapt->rays(size_t(pixel)) += local_rays - rays0;
        }
        rays += local_rays;
      });
    } else
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& r) {
      PixelScratch scratch(n, nb);
      SplatBuffer* splat_buffer = splats ? &splats->local() : nullptr;
      for (int t = r.begin(); t != r.end(); ++t) {
        uint64_t local_rays = 0;
        const int x0 = (t % tiles_x) * kTile, y0 = (t / tiles_x) * kTile;
        for (int y = y0; y < std::min(y0 + kTile, s.height); ++y)
          for (int x = x0; x < std::min(x0 + kTile, s.width); ++x) {
            const uint64_t pixel = uint64_t(y) * uint64_t(s.width) + uint64_t(x);
            SampleSum* acc = &sum[size_t(pixel) * size_t(n) * 3];
            // The pixel's running sums are read and written once per pass:
            // ask for their cache line now, the samples take far longer.
            __builtin_prefetch(acc, 1);
            const PixelJob<Integrator> job{integrator, camera, cmf, s.seed, x, y, pixel, k0, k1, splat_buffer};
            if (n == 1 && !nb && !control.alpha)
              one_film_samples<Integrator, false>(job, local_rays, acc);
            else
              all_film_samples(job, n, control.spectral, scratch, local_rays, acc,
                               control.alpha ? &coverage[size_t(pixel)] : nullptr,
                               catcher.empty() ? nullptr : &catcher[3 * size_t(pixel)], nullptr, nullptr, nullptr, nullptr);
          }
        rays += local_rays;
        const int d = ++done;
        progress.advance(d);
        if (control.fraction && !timed) control.fraction->store(double(d) / double(std::max<int64_t>(passes * tiles, 1)));
      }
    });
    // Light tracing's splats of the pass into the exact sums (integers: the
    // order of the threads' buffers does not matter).
    if (adaptive_splats)
      splats->flush_into(splat_sum, &splat_sq);  // kept apart (films_of)
    else if (splats)
      splats->flush_into(sum);
    const double pass_seconds = since(pass_start);
    spp_done = k1;
    report.last_pass_seconds = pass_seconds;
    if (control.fraction && timed) control.fraction->store(std::min(1.0, since(start) / control.time_limit));
    if (adapt) {
      seconds_per_cost = pass_seconds / std::max(adapt->rendered_cost(), 1e-30);
      if (cut) {
        report.out_of_time = timed && !(control.stop && control.stop->load());
        report.stopped = !report.out_of_time;
        break;
      }
    } else {
      schedule.seconds_per_sample = pass_seconds / samples;
      schedule.remaining -= samples;
    }
  }
  progress.finish();
  int rendered = spp_done - first;
  if (nb)
    for (SpectralFilm& f : *control.spectral) f.finish(uint64_t(rendered));
  stats.seconds = since(start);
  stats.rays = rays;
  stats.samples = uint64_t(s.width) * uint64_t(s.height) * uint64_t(rendered);
  if (adapt) {
    uint64_t total = 0;
    uint32_t most = 0, least = UINT32_MAX;
    for (uint32_t c : adapt->counts()) total += c, most = std::max(most, c), least = std::min(least, c);
    stats.samples = total;
    rendered = int(most);
    report.spp_min = int(least);
    report.spp_mean = double(total) / double(adapt->counts().size());
    report.pixel_spp = adapt->counts();
    adapt->estimate(sum);
    report.pixel_error.resize(report.pixel_spp.size());
    report.pixel_cost.resize(report.pixel_spp.size());
    for (size_t p = 0; p < report.pixel_error.size(); ++p)
      report.pixel_error[p] = adapt->error(p), report.pixel_cost[p] = float(adapt->cost_per_sample(p));
    report.image_error = adapt->image_error();
  }
  report.spp = rendered;
  std::vector<Film> films =
      films_of(sum, n, s.width, s.height, rendered, coverage, catcher, adapt ? &adapt->counts() : nullptr, kept_splats);
  if (control.sums) {
    // Adaptive renders are whole (no first_sample): their sums are not a part's.
    if (adaptive_splats)
      for (size_t i = 0; i < splat_sum.size(); ++i) sum[i] += splat_sum[i];
    control.sums->clear();
    if (n == 1) {
      // One film: the running sums already are a SampleSums' layout (no
      // second 48-byte-per-pixel copy to allocate, zero and fault in).
      control.sums->emplace_back(s.width, s.height, std::move(sum));
    } else {
      control.sums->assign(size_t(n), SampleSums(s.width, s.height));
      const size_t pixels = size_t(s.width) * size_t(s.height);
      for (size_t p = 0; p < pixels; ++p)
        for (int i = 0; i < n; ++i)
          for (int c = 0; c < 3; ++c)
            (*control.sums)[size_t(i)].xyz[p * 3 + size_t(c)] = sum[(p * size_t(n) + size_t(i)) * 3 + size_t(c)];
    }
    if (control.alpha)
      for (SampleSums& ss : *control.sums) ss.alpha = coverage, ss.catcher = catcher;
  }
  return films;
}

}  // namespace

std::vector<Film> render_passes(const MultiChannelPathIntegrator& integrator, const Camera& camera, const RenderSettings& s,
                                const PassControl& control, RenderStats& stats, PassReport& report) {
  return render_passes_of(integrator, camera, s, control, stats, report, nullptr);
}

std::vector<Film> render_passes(const BdptIntegrator& integrator, const Camera& camera, const RenderSettings& s,
                                const PassControl& control, RenderStats& stats, PassReport& report) {
  // One line each for what light tracing's splats do not feed (docs/bdpt.md).
  if (control.spectral) throw Error("--integrator bdpt: spectral films (--spectral) are not supported");
  if (control.alpha) throw Error("--integrator bdpt: film alpha is not supported");
  SplatFilm splats(s.width, s.height, integrator.channels() * integrator.illuminants());
  return render_passes_of(integrator, camera, s, control, stats, report, &splats);
}

std::vector<Film> render_images(const MultiChannelPathIntegrator& integrator, const Camera& camera, const RenderSettings& s,
                                RenderStats& stats, std::vector<SpectralFilm>* spectral) {
  PassReport report;
  PassControl control;
  control.spectral = spectral;
  return render_passes(integrator, camera, s, control, stats, report);
}

Film render_image(const PathIntegrator& integrator, const Camera& camera, const RenderSettings& s,
                  RenderStats& stats, SpectralFilm* spectral) {
  if (!spectral) return std::move(render_images(integrator.multi(), camera, s, stats)[0]);
  std::vector<SpectralFilm> one(1);
  one[0] = std::move(*spectral);
  Film f = std::move(render_images(integrator.multi(), camera, s, stats, &one)[0]);
  *spectral = std::move(one[0]);
  return f;
}

}  // namespace prism::render
