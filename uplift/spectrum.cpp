#include "uplift/spectrum.h"

#include <algorithm>
#include <stdexcept>

namespace prism {

SampledSpectrum::SampledSpectrum(std::vector<double> wavelengths,
                                 std::vector<double> values,
                                 Extrapolation outside)
    : lambda_(std::move(wavelengths)), value_(std::move(values)), outside_(outside) {
  if (lambda_.size() != value_.size() || lambda_.empty())
    throw std::invalid_argument("SampledSpectrum: sizes differ or empty");
  for (size_t i = 1; i < lambda_.size(); ++i)
    if (!(lambda_[i] > lambda_[i - 1]))
      throw std::invalid_argument("SampledSpectrum: wavelengths not increasing");
}

double SampledSpectrum::operator()(double lambda) const {
  if (lambda_.empty()) return 0.0;
  if (lambda < lambda_.front())
    return outside_ == Extrapolation::Hold ? value_.front() : 0.0;
  if (lambda > lambda_.back())
    return outside_ == Extrapolation::Hold ? value_.back() : 0.0;
  if (lambda_.size() == 1) return value_.front();
  // First sample strictly greater than lambda, so [i-1, i] brackets it.
  size_t i = std::upper_bound(lambda_.begin(), lambda_.end(), lambda) - lambda_.begin();
  if (i >= lambda_.size()) return value_.back();
  const double t = (lambda - lambda_[i - 1]) / (lambda_[i] - lambda_[i - 1]);
  return value_[i - 1] + t * (value_[i] - value_[i - 1]);
}

GridSpectrum SampledSpectrum::on_grid() const {
  GridSpectrum g;
  for (int i = 0; i < kGridCount; ++i) g[i] = (*this)(grid_lambda(i));
  return g;
}

SampledSpectrum from_grid(const GridSpectrum& g, Extrapolation outside) {
  std::vector<double> l(kGridCount), v(g.begin(), g.end());
  for (int i = 0; i < kGridCount; ++i) l[i] = grid_lambda(i);
  return SampledSpectrum(std::move(l), std::move(v), outside);
}

}  // namespace prism
