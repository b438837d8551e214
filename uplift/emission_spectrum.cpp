#include "uplift/colorimetry.h"
#include "uplift/uplifter.h"

namespace prism {

EmissionSpectrum::EmissionSpectrum(const Illuminant& il) {
  const Observer& o = cie1931();
  double y = 0;
  for (int i = 0; i < kGridCount; ++i) y += il.grid[i] * o.y[i];
  for (int i = 0; i < kGridCount; ++i) grid_[i] = static_cast<float>(il.grid[i] / y);
}

}  // namespace prism
