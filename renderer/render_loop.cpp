#include "renderer/render_loop.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <memory>

#include "renderer/progress.h"

namespace prism::render {

namespace {

// Dimension block 0 of the sampler is the camera's.
constexpr uint32_t kCameraDims = 0;

// Means of the exact sums (renderer/sample_sums.h) over `spp` samples.
std::vector<Film> films_of(const std::vector<SampleSum>& sum, int n, int width, int height, int spp) {
  std::vector<Film> films(size_t(n), Film(width, height));
  const size_t pixels = size_t(width) * size_t(height);
  for (size_t p = 0; p < pixels; ++p)
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c)
        films[size_t(i)].xyz[p * 3 + size_t(c)] =
            spp > 0 ? float(from_fixed(sum[(p * size_t(n) + size_t(i)) * 3 + size_t(c)]) / double(spp)) : 0.0f;
  return films;
}

}  // namespace

std::vector<Film> render_passes(const MultiPathIntegrator& integrator, const Camera& camera, const RenderSettings& s,
                                const PassControl& control, RenderStats& stats, PassReport& report) {
  using clock = std::chrono::steady_clock;
  const int n = integrator.channels() * integrator.illuminants();
  constexpr int kTile = 16;
  const int tiles_x = (s.width + kTile - 1) / kTile, tiles_y = (s.height + kTile - 1) / kTile;
  const int tiles = tiles_x * tiles_y;
  // Samples [first, spp) in passes of kPassSamples. The sums are exact
  // integers, so neither the pass size nor where a range starts changes them.
  const int first = std::clamp(s.first_sample, 0, s.spp);
  const int passes = (s.spp - first + kPassSamples - 1) / kPassSamples;
  if (control.spectral && int(control.spectral->size()) != n)
    throw std::invalid_argument("render_passes: one spectral film per film");
  const size_t nb = control.spectral ? size_t((*control.spectral)[0].bins().count) : 0;
  // Exact running sums (sample_sums.h): pixel-major, then film, then XYZ.
  std::vector<SampleSum> sum(size_t(s.width) * size_t(s.height) * size_t(n) * 3, 0);
  const CmfTable& cmf = CmfTable::get();
  std::atomic<uint64_t> rays{0};
  std::atomic<int> done{0};
  std::unique_ptr<tbb::global_control> limit;
  if (s.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(s.threads));
  const auto start = clock::now();
  auto since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  const bool timed = control.time_limit > 0;
  ProgressBar progress(s.progress && !timed, int(std::min<int64_t>(int64_t(passes) * tiles, 1 << 30)), "rendering");
  report = PassReport{};
  auto last_checkpoint = start;
  int spp_done = first;
  for (int pass = 0; pass < passes; ++pass) {
    if (pass > 0) {
      if (control.stop && control.stop->load()) {
        report.stopped = true;
        break;
      }
      const double elapsed = since(start), mean = elapsed / pass;
      if (timed && elapsed + mean > control.time_limit) {
        report.out_of_time = true;
        break;
      }
      if (control.checkpoint && control.checkpoint_interval > 0 &&
          since(last_checkpoint) >= control.checkpoint_interval) {
        control.checkpoint(films_of(sum, n, s.width, s.height, spp_done - first), spp_done - first);
        last_checkpoint = clock::now();
      }
    }
    const int k0 = first + pass * kPassSamples, k1 = std::min(s.spp, k0 + kPassSamples);
    const auto pass_start = clock::now();
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& r) {
      std::vector<Spectral> L(static_cast<size_t>(n));
      // The pixel's sums of this pass, added to `sum` once per pixel (the
      // same integers: integer addition is associative).
      std::vector<SampleSum> pixel_sum(size_t(n) * 3);
      std::vector<double> bins(size_t(n) * nb);  // the pixel's spectral sums of this pass
      for (int t = r.begin(); t != r.end(); ++t) {
        uint64_t local_rays = 0;
        const int x0 = (t % tiles_x) * kTile, y0 = (t / tiles_x) * kTile;
        for (int y = y0; y < std::min(y0 + kTile, s.height); ++y)
          for (int x = x0; x < std::min(x0 + kTile, s.width); ++x) {
            std::fill(bins.begin(), bins.end(), 0.0);
            std::fill(pixel_sum.begin(), pixel_sum.end(), SampleSum(0));
            const uint64_t pixel = uint64_t(y) * uint64_t(s.width) + uint64_t(x);
            SampleSum* acc = &sum[size_t(pixel) * size_t(n) * 3];
            // The pixel's running sums are read and written once per pass:
            // ask for their cache line now, the samples take far longer.
            __builtin_prefetch(acc, 1);
            // Film 0 (the only one of `prism render`) in locals; the others in pixel_sum.
            SampleSum s0[3] = {0, 0, 0};
            for (int k = k0; k < k1; ++k) {
              PixelSampler sampler(s.seed, pixel, uint32_t(k));
              sampler.start_dimension(kCameraDims);
              const float jx = sampler.next(), jy = sampler.next(), ul = sampler.next();
              const Wavelengths wl = Wavelengths::sample(ul);
              const Ray ray = camera.generate(float(x) + jx, float(y) + jy);
              integrator.radiance(ray, wl, sampler, local_rays, L.data());
              const Vec3 xyz0 = xyz_of_sample(L[0], wl, cmf);
              for (int c = 0; c < 3; ++c) s0[c] += to_fixed(xyz0[size_t(c)]);
              for (int i = 1; i < n; ++i) {
                const Vec3 xyz = xyz_of_sample(L[size_t(i)], wl, cmf);
                for (int c = 0; c < 3; ++c) pixel_sum[size_t(i * 3 + c)] += to_fixed(xyz[size_t(c)]);
              }
              if (nb)
                for (int i = 0; i < n; ++i) (*control.spectral)[size_t(i)].add(&bins[size_t(i) * nb], wl, L[size_t(i)]);
            }
            for (int c = 0; c < 3; ++c) acc[c] += s0[c];
            for (size_t j = 3; j < pixel_sum.size(); ++j) acc[j] += pixel_sum[j];
            if (nb)
              for (int i = 0; i < n; ++i) (*control.spectral)[size_t(i)].accumulate(x, y, &bins[size_t(i) * nb]);
          }
        rays += local_rays;
        progress.advance(++done);
      }
    });
    spp_done = k1;
    report.last_pass_seconds = since(pass_start);
  }
  progress.finish();
  const int rendered = spp_done - first;
  if (nb)
    for (SpectralFilm& f : *control.spectral) f.finish(uint64_t(rendered));
  stats.seconds = since(start);
  stats.rays = rays;
  stats.samples = uint64_t(s.width) * uint64_t(s.height) * uint64_t(rendered);
  report.spp = rendered;
  report.mean_pass_seconds = rendered ? stats.seconds / double((rendered + kPassSamples - 1) / kPassSamples) : 0;
  std::vector<Film> films = films_of(sum, n, s.width, s.height, rendered);
  if (control.sums) {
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
  }
  return films;
}

std::vector<Film> render_images(const MultiPathIntegrator& integrator, const Camera& camera, const RenderSettings& s,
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
