#include <algorithm>
#include <cmath>

#include "uplift/colorimetry.h"
#include "uplift/uplifter.h"

namespace prism {

EmissionSpectrum::EmissionSpectrum(const Illuminant& il) {
  const Observer& o = cie1931();
  double y = 0;
  for (int i = 0; i < kGridCount; ++i) y += il.grid[i] * o.y[i];
  for (int i = 0; i < kGridCount; ++i) grid_[i] = static_cast<float>(il.grid[i] / y);
}

float EmissionSpectrum::at(float lambda) const {
  const float x = std::clamp(lambda - static_cast<float>(kLambdaMin), 0.0f,
                             static_cast<float>(kGridCount - 1));
  const int i = std::min(static_cast<int>(x), kGridCount - 2);
  const float t = x - static_cast<float>(i);
  return grid_[i] + t * (grid_[i + 1] - grid_[i]);
}

}  // namespace prism
