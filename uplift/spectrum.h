#pragma once
// A spectrum given as samples at increasing wavelengths, linearly
// interpolated between them. Outside the sampled range a reflectance is held
// at its end values and an illuminant is zero (docs/DESIGN.md, "Colorimetry").
#include <array>
#include <string>
#include <vector>

#include "uplift/wavelengths.h"

namespace prism {

enum class Extrapolation { Hold, Zero };

// Values on the project's 1 nm grid (kLambdaMin..kLambdaMax).
using GridSpectrum = std::array<double, kGridCount>;

class SampledSpectrum {
 public:
  SampledSpectrum() = default;
  // wavelengths must be strictly increasing and the same length as values.
  SampledSpectrum(std::vector<double> wavelengths, std::vector<double> values,
                  Extrapolation outside);

  double operator()(double lambda) const;
  GridSpectrum on_grid() const;

  const std::vector<double>& wavelengths() const { return lambda_; }
  const std::vector<double>& values() const { return value_; }
  Extrapolation extrapolation() const { return outside_; }
  bool empty() const { return lambda_.empty(); }

 private:
  std::vector<double> lambda_, value_;
  Extrapolation outside_ = Extrapolation::Hold;
};

// A grid spectrum as a SampledSpectrum (for writing, plotting, moments).
SampledSpectrum from_grid(const GridSpectrum& g, Extrapolation outside);

}  // namespace prism
