#pragma once
// The object-colour solid by another route than uplift/gamut.cpp, for tests
// that check gamut counts and gamut mapping against a reference the code did
// not compute.
//
// The solid is the one uplift/gamut.h documents: the RGB of reflectances in
// [0, 1] that are constant on 5 nm bands, {W t : t ∈ [0, 1]^N}, W's columns
// g_i the bands' RGB responses. gamut.cpp decides membership by the
// zonotope's facet slabs; here a point p is placed by solving
//   min |W t − p|  over t ∈ [0, 1]^N
// (accelerated projected gradient, FISTA, on the box) — the residual is an
// upper bound on p's distance to the solid — and by the dual certificate of
// that solution: along n = (p − W t)/|p − W t|, the margin
//   n·p − max_t n·W t = n·p − Σ_i max(0, n·g_i)
// is a lower bound on the distance (> 0 proves p outside). A point is inside
// when the residual is below eps, outside when the margin is above eps, and
// undecided otherwise (near the surface; reported, never guessed).
#include <algorithm>
#include <cmath>
#include <vector>

#include "uplift/rgb_space.h"

namespace prism::test {

class ObjectColourSolid {
 public:
  enum class Side { Inside, Outside, Undecided };

  explicit ObjectColourSolid(const SpectrumToRgb& to_rgb) {
    for (int start = 0; start < kGridCount; start += 5) {
      Vec3 g{0, 0, 0};
      for (int i = start; i < std::min(start + 5, kGridCount); ++i)
        for (int k = 0; k < 3; ++k) g[k] += to_rgb.weights()[k][size_t(i)];
      if (std::abs(g[0]) + std::abs(g[1]) + std::abs(g[2]) > 1e-12) g_.push_back(g);
    }
    // The gradient of |W t − p|² is 2 Wᵀ(W t − p); its Lipschitz constant
    // 2 λmax(W Wᵀ) is bounded by 2 trace(W Wᵀ).
    double tr = 0;
    for (const Vec3& g : g_) tr += g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    step_ = 1 / (2 * tr);
  }

  Side side(const Vec3& p, double eps = 1e-5, int iterations = 20000) const {
    const size_t n = g_.size();
    std::vector<double> t(n, 0.5), y = t, prev = t;
    double a = 1;
    for (int it = 0; it < iterations; ++it) {
      const Vec3 r = residual(y, p);
      for (size_t i = 0; i < n; ++i)
        t[i] = std::clamp(y[i] - step_ * 2 * (g_[i][0] * r[0] + g_[i][1] * r[1] + g_[i][2] * r[2]), 0.0, 1.0);
      const double a1 = (1 + std::sqrt(1 + 4 * a * a)) / 2;
      for (size_t i = 0; i < n; ++i) y[i] = t[i] + (a - 1) / a1 * (t[i] - prev[i]);
      a = a1, prev = t;
      if (it % 50 != 49) continue;
      const Vec3 d = residual(t, p);
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (len < eps) return Side::Inside;
      // The dual margin along -d (d = W t − p points from p to the solid).
      const Vec3 nrm{-d[0] / len, -d[1] / len, -d[2] / len};
      double support = 0;
      for (const Vec3& g : g_) support += std::max(0.0, nrm[0] * g[0] + nrm[1] * g[1] + nrm[2] * g[2]);
      if (nrm[0] * p[0] + nrm[1] * p[1] + nrm[2] * p[2] - support > eps) return Side::Outside;
    }
    return Side::Undecided;
  }

 private:
  Vec3 residual(const std::vector<double>& t, const Vec3& p) const {
    Vec3 r{-p[0], -p[1], -p[2]};
    for (size_t i = 0; i < g_.size(); ++i)
      for (int k = 0; k < 3; ++k) r[k] += t[i] * g_[i][k];
    return r;
  }
  std::vector<Vec3> g_;
  double step_ = 1;
};

}  // namespace prism::test
