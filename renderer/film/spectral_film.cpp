#include "renderer/film/spectral_film.h"

#include <cmath>
#include <cstdio>

#include "common/error.h"

namespace prism::render {

SpectralBins SpectralBins::parse(const std::string& text) {
  double lo = 0, hi = 0, step = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf:%lf%c", &lo, &hi, &step, &tail) != 3)
    throw Error("--spectral: '" + text + "' is not LO:HI:STEP in nm (e.g. 380:780:5)");
  if (!(std::isfinite(lo) && std::isfinite(hi) && std::isfinite(step)) || !(step > 0) || !(hi >= lo))
    throw Error("--spectral: '" + text + "' needs LO <= HI and STEP > 0");
  if (lo - step / 2 < double(kLambdaMin) || hi + step / 2 > double(kLambdaMax))
    throw Error("--spectral: '" + text + "': the bins (centres +- STEP/2) must lie within " +
                std::to_string(kLambdaMin) + "-" + std::to_string(kLambdaMax) + " nm");
  const double n = (hi - lo) / step;
  if (std::abs(n - std::round(n)) > 1e-6 * std::max(1.0, n))
    throw Error("--spectral: '" + text + "': HI - LO must be a whole number of STEPs");
  if (n + 1 > 1024) throw Error("--spectral: '" + text + "' gives more than 1024 bins");
  SpectralBins b;
  b.lo = lo, b.hi = hi, b.step = step;
  b.count = int(std::lround(n)) + 1;
  return b;
}

SpectralFilm::SpectralFilm(int width, int height, const SpectralBins& bins)
    : width_(width), height_(height), bins_(bins), edge0f_(float(bins.lo - bins.step / 2)),
      inv_stepf_(float(1.0 / bins.step)), countf_(float(bins.count)),
      data_(size_t(width) * size_t(height) * size_t(bins.count), 0.0f) {}

void SpectralFilm::accumulate(int x, int y, const double* acc) {
  float* px = &data_[(size_t(y) * size_t(width_) + size_t(x)) * size_t(bins_.count)];
  for (int i = 0; i < bins_.count; ++i) px[i] = float(double(px[i]) + acc[i]);
}

void SpectralFilm::finish(uint64_t spp) {
  const double s = 1.0 / (double(spp) * bins_.step);
  for (float& v : data_) v = float(double(v) * s);
}

}  // namespace prism::render
