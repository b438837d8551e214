#include "renderer/integrator/splat_statistics.h"

#include <algorithm>

namespace prism::render {

void SplatStatistics::pixel(size_t p, size_t f, const double* m, double mean[3], double var[3]) const {
  for (int c = 0; c < 3; ++c) mean[c] = var[c] = 0;
  if (!any()) return;
  const double N = double(subpaths), P = double(pixels);
  double x[3];
  const size_t i = (p * films + f) * 3;
  for (int c = 0; c < 3; ++c) x[c] = from_fixed((*xyz)[i + size_t(c)]);
  for (int r = 0; r < 3; ++r) {
    const double s = m[r * 3] * x[0] + m[r * 3 + 1] * x[1] + m[r * 3 + 2] * x[2];  // Σ X in RGB
    mean[r] = P * s / N;
    if (subpaths < 2) continue;
    const double q = from_fixed((*squares)[i + size_t(r)]);
    const double s2 = std::max(0.0, (q - s * s / N) / (N - 1));
    var[r] = P * P * s2 / N;
  }
}

}  // namespace prism::render
