#pragma once
// Piecewise-constant 1D and 2D distributions on [0, 1) and [0, 1)²
// (pbrt-v4's PiecewiseConstant1D/2D): sampling by inverting the CDF and the
// density of any point, used by the environment map (texel luminance ×
// sin θ). Sums are in double, so a map with a sun 10⁶ times brighter than
// the sky keeps the sky's probabilities.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace prism::render {

class PiecewiseConstant1D {
 public:
  PiecewiseConstant1D() = default;
  // f: non-negative, finite. All zero: integral() == 0 (and sample() is
  // uniform, but callers give such a row probability 0).
  explicit PiecewiseConstant1D(const std::vector<double>& f) : func_(f.size()), cdf_(f.size() + 1, 0.0) {
    const size_t n = f.size();
    for (size_t i = 0; i < n; ++i) cdf_[i + 1] = cdf_[i] + f[i] / double(n);
    integral_ = cdf_[n];
    for (size_t i = 0; i < n; ++i) func_[i] = float(f[i]);
    if (integral_ > 0)
      for (size_t i = 1; i <= n; ++i) cdf_[i] /= integral_;
    else
      for (size_t i = 1; i <= n; ++i) cdf_[i] = double(i) / double(n);
    cdf_[n] = 1.0;
  }
  size_t size() const { return func_.size(); }
  double integral() const { return integral_; }
  // x in [0, 1) with density pdf; offset: the piece.
  float sample(float u, float& pdf, size_t& offset) const {
    const size_t n = func_.size();
    // Last i with cdf_[i] <= u, in [0, n-1]; a piece of zero width is
    // never returned (its cdf equals the next one's).
    size_t i = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), double(u)) - cdf_.begin());
    i = std::min(n - 1, i == 0 ? 0 : i - 1);
    while (i > 0 && cdf_[i + 1] == cdf_[i]) --i;
    offset = i;
    const double width = cdf_[i + 1] - cdf_[i];
    double du = width > 0 ? (double(u) - cdf_[i]) / width : 0.5;
    du = std::clamp(du, 0.0, 1.0);
    pdf = integral_ > 0 ? float(double(func_[i]) / integral_) : 1.0f;
    return std::min(float((double(i) + du) / double(n)), 0x1.fffffep-1f);
  }
  float pdf(size_t i) const { return integral_ > 0 ? float(double(func_[i]) / integral_) : 1.0f; }

 private:
  std::vector<float> func_;
  std::vector<double> cdf_;
  double integral_ = 0;
};

// f(u, v) on an nu × nv grid, row v = f[v * nu + u]: the marginal picks a
// row (v), the row's conditional a column (u).
class PiecewiseConstant2D {
 public:
  PiecewiseConstant2D() = default;
  PiecewiseConstant2D(const std::vector<double>& f, size_t nu, size_t nv) {
    rows_.reserve(nv);
    std::vector<double> marginal(nv);
    for (size_t v = 0; v < nv; ++v) {
      rows_.emplace_back(std::vector<double>(f.begin() + std::ptrdiff_t(v * nu), f.begin() + std::ptrdiff_t((v + 1) * nu)));
      marginal[v] = rows_.back().integral();
    }
    marginal_ = PiecewiseConstant1D(marginal);
  }
  double integral() const { return marginal_.integral(); }
  // (u, v) in [0, 1)² with density pdf over [0, 1)².
  void sample(float u0, float u1, float& u, float& v, float& pdf) const {
    float pv = 0, pu = 0;
    size_t row = 0, col = 0;
    v = marginal_.sample(u1, pv, row);
    u = rows_[row].sample(u0, pu, col);
    pdf = pv * pu;
  }
  float pdf(float u, float v) const {
    const size_t nu = rows_.empty() ? 0 : rows_[0].size(), nv = rows_.size();
    if (nu == 0 || !(integral() > 0)) return 0;
    const size_t iu = std::min(nu - 1, size_t(std::max(0.0f, u) * float(nu)));
    const size_t iv = std::min(nv - 1, size_t(std::max(0.0f, v) * float(nv)));
    return marginal_.pdf(iv) * rows_[iv].pdf(iu);
  }

 private:
  std::vector<PiecewiseConstant1D> rows_;
  PiecewiseConstant1D marginal_;
};

}  // namespace prism::render
