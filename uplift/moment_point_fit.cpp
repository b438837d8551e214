#include "uplift/moment_point_fit.h"

#include <ceres/tiny_solver.h>

#include <algorithm>
#include <cmath>

#include "uplift/colorimetry.h"
#include "uplift/moments.h"

namespace prism::moment_fit_detail {
namespace {

// Reconstructs a moment vector on the 1 nm grid; false for invalid moments.
bool reconstruct(const double* c, int n, GridSpectrum& out, std::vector<double>* lagrange = nullptr) {
  try {
    std::vector<double> a = prepare_lagrange(c, n);
    out = reconstruct_on_grid(a);
    if (lagrange) *lagrange = std::move(a);
    return true;
  } catch (const InvalidMoments&) {
    return false;
  }
}

// Residuals for one lattice point: CIELAB difference to the target under the
// fitting illuminant (3), plus optionally the distance to the spectrum the
// point aims at (Eq. 3's distance residual, as an RMS over the samples
// instead of the paper's sum of absolute values, so that it is smooth).
// Central differences give the Jacobian: preparation has no closed-form
// derivative.
struct MomentCost {
  typedef double Scalar;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = Eigen::Dynamic };
  const SampleSet* samples;
  Vec3 white, target_lab;
  const GridSpectrum* constraint = nullptr;
  double distance_weight = 0;
  int n = 3;

  int NumResiduals() const { return constraint ? 4 : 3; }
  int NumParameters() const { return n; }

  bool residuals(const double* c, double* r) const {
    std::vector<double> a;
    try {
      a = prepare_lagrange(c, n);
    } catch (const InvalidMoments&) {
      return false;
    }
    double xyz[3] = {0, 0, 0}, dist = 0;
    const size_t m = samples->cos_phase.size();
    for (size_t j = 0; j < m; ++j) {
      const double g = evaluate_lagrange_cos(a.data(), n, samples->cos_phase[j]);
      for (int k = 0; k < 3; ++k) xyz[k] += samples->w[k][j] * g;
      if (constraint) {
        const double d = g - (*constraint)[samples->grid_index[j]];
        dist += d * d;
      }
    }
    const Vec3 lab = xyz_to_lab({xyz[0], xyz[1], xyz[2]}, white);
    for (int k = 0; k < 3; ++k) r[k] = lab[k] - target_lab[k];
    if (constraint) r[3] = distance_weight * std::sqrt(dist / m);
    return true;
  }

  // Moments outside the valid region get a huge constant cost, so
  // Levenberg-Marquardt rejects the step and shrinks its trust region
  // instead of aborting.
  bool operator()(const double* c, double* r, double* jacobian) const {
    if (!residuals(c, r)) {
      for (int k = 0; k < NumResiduals(); ++k) r[k] = 1e6;
      if (jacobian) std::fill(jacobian, jacobian + NumResiduals() * n, 0.0);
      return true;
    }
    if (!jacobian) return true;
    const int m = NumResiduals();
    std::vector<double> x(c, c + n), rp(m), rm(m);
    for (int p = 0; p < n; ++p) {
      const double h = 1e-6 * std::max(1.0, std::abs(c[p]));
      x[p] = c[p] + h;
      const bool okp = residuals(x.data(), rp.data());
      x[p] = c[p] - h;
      const bool okm = residuals(x.data(), rm.data());
      x[p] = c[p];
      for (int k = 0; k < m; ++k) {
        if (okp && okm) jacobian[k + m * p] = (rp[k] - rm[k]) / (2 * h);
        else if (okp) jacobian[k + m * p] = (rp[k] - r[k]) / h;
        else if (okm) jacobian[k + m * p] = (r[k] - rm[k]) / h;
        else jacobian[k + m * p] = 0;
      }
    }
    return true;
  }
};

}  // namespace

SampleSet SampleSet::fine(const Colorimeter& cm) {
    SampleSet s;
    for (int i = 0; i < kGridCount; ++i) {
      s.cos_phase.push_back(std::cos(phase_of(grid_lambda(i))));
      for (int k = 0; k < 3; ++k) s.w[k].push_back(cm.weights()[k][i]);
      s.grid_index.push_back(i);
    }
    return s;
}

SampleSet SampleSet::coarse(const Colorimeter& cm, int step) {
    SampleSet s;
    for (int i = 0; i < kGridCount; i += step) {
      s.cos_phase.push_back(std::cos(phase_of(grid_lambda(i))));
      s.grid_index.push_back(i);
    }
    const int n = static_cast<int>(s.grid_index.size());
    for (int k = 0; k < 3; ++k) s.w[k].assign(n, 0.0);
    for (int i = 0; i < kGridCount; ++i) {
      const int j = std::min(i / step, n - 2);
      const double t = double(i - s.grid_index[j]) / double(s.grid_index[j + 1] - s.grid_index[j]);
      for (int k = 0; k < 3; ++k) {
        s.w[k][j] += (1 - t) * cm.weights()[k][i];
        s.w[k][j + 1] += t * cm.weights()[k][i];
      }
    }
    return s;
  }

Fitted fit_point(const FitContext& ctx, const Vec3& target_rgb, std::vector<double> start,
                 const GridSpectrum* constraint, int iterations, int fine_iterations) {
  const SpectrumToRgb& to_rgb = *ctx.to_rgb;
  MomentCost cost;
  const Vec3& white = to_rgb.colorimeter().white();
  cost.white = white;
  cost.target_lab = xyz_to_lab(to_rgb.rgb_to_xyz(target_rgb), white);
  cost.constraint = constraint;
  cost.distance_weight = 30.0;
  cost.n = static_cast<int>(start.size());
  ceres::TinySolver<MomentCost> solver;
  solver.options.gradient_tolerance = 1e-10;
  solver.options.parameter_tolerance = 1e-10;
  solver.options.cost_threshold = 1e-12;
  Eigen::VectorXd x = Eigen::Map<Eigen::VectorXd>(start.data(), cost.n);
  // Most iterations on the coarse samples, then a polish on the 1 nm grid.
  cost.samples = &ctx.coarse;
  solver.options.max_num_iterations = iterations;
  solver.Solve(cost, &x);
  cost.samples = &ctx.fine;
  solver.options.max_num_iterations = fine_iterations >= 0 ? fine_iterations : constraint ? 2 * iterations : 6;
  solver.Solve(cost, &x);
  Fitted f;
  f.moments.assign(x.data(), x.data() + cost.n);
  GridSpectrum s;
  if (!x.allFinite() || !reconstruct(f.moments.data(), cost.n, s, &f.lagrange)) return f;
  f.delta_e = ciede2000(cost.target_lab, xyz_to_lab(to_rgb.colorimeter().xyz(s), white));
  f.ok = true;
  return f;
}

// A flat 3-moment representation of the target's mean: the last resort that
// keeps every stored representation valid.
Fitted flat_fallback(const Vec3& tgt) {
  Fitted f;
  f.moments = {std::clamp((tgt[0] + tgt[1] + tgt[2]) / 3, 0.0, 1.0), 0.0, 0.0};
  f.lagrange = prepare_lagrange(f.moments.data(), 3);
  f.ok = true;
  return f;
}

// B = Wᵀ (W Wᵀ)⁻¹: column k is the smallest spectrum (L2 on the grid) with
// RGB e_k. (A variant weighted by s (1 - s), which keeps offsets away from
// 0 and 1, measured worse on the ColorChecker: 0.061 vs 0.058 mean ΔE00.)
std::array<GridSpectrum, 3> least_norm_basis(const SpectrumToRgb& to_rgb) {
  const auto& w = to_rgb.weights();
  Mat3 g{};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int i = 0; i < kGridCount; ++i) g[a][b] += w[a][i] * w[b][i];
  const Mat3 gi = inverse(g);
  std::array<GridSpectrum, 3> basis{};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < kGridCount; ++i)
      basis[k][i] = w[0][i] * gi[0][k] + w[1][i] * gi[1][k] + w[2][i] * gi[2][k];
  return basis;
}

// Equal-part average of all representations of a fitted point (Sec. 3.4).
GridSpectrum averaged_spectrum(const std::vector<Fitted>& reps) {
  GridSpectrum acc{};
  for (const Fitted& f : reps) {
    const GridSpectrum s = f.basis ? f.basis->spectrum(f.code) : reconstruct_on_grid(f.lagrange);
    for (int i = 0; i < kGridCount; ++i) acc[i] += s[i] / reps.size();
  }
  return acc;
}

// A fill point (Sec. 3.3.1): a 3-moment fit, colour residuals only, from
// the coefficient recalculation of its prior spectrum. Greys get the exact
// flat representation (v, 0, 0).
Fitted fill_fit(const FitContext& ctx, const SigmoidPointFitter& sigmoid_fitter, const Vec3& tgt,
                const GridSpectrum& prior) {
  Fitted f;
  if (tgt[0] == tgt[1] && tgt[1] == tgt[2]) {
    f.moments = {tgt[0], 0.0, 0.0};
    f.lagrange = prepare_lagrange(f.moments.data(), 3);
    f.ok = true;
    f.delta_e = 0;
    return f;
  }
  f = fit_point(ctx, tgt, trigonometric_moments(prior, 3), nullptr, 50);
  if (!f.ok || f.delta_e > 0.01) {
    // Far from the seeds a neighbour's prior can lead LM astray for
    // saturated colours: restart from the 3 moments of the sigmoid
    // spectrum fitted to the same RGB (always smooth and close).
    double c[3] = {0, 0, sigmoid_inverse((tgt[0] + tgt[1] + tgt[2]) / 3)};
    sigmoid_fitter.fit(tgt, c);
    GridSpectrum sig;
    for (int i = 0; i < kGridCount; ++i) sig[i] = evaluate_sigmoid(c, grid_lambda(i));
    Fitted g = fit_point(ctx, tgt, trigonometric_moments(sig, 3), nullptr, 50);
    if (g.ok && (!f.ok || g.delta_e < f.delta_e)) f = std::move(g);
    if (f.ok && f.delta_e > 0.01) {
      // Near the object-colour boundary (wide gamut) three moments
      // cannot reach some colours at all: grow |c| up to 8, colour
      // residuals only, from the best spectrum so far and the sigmoid's.
      for (int n = 4; n <= 8 && f.delta_e > 0.01; ++n) {
        for (const GridSpectrum& start : {reconstruct_on_grid(f.lagrange), sig}) {
          Fitted h = fit_point(ctx, tgt, trigonometric_moments(start, n), nullptr, 50);
          if (h.ok && h.delta_e < f.delta_e) f = std::move(h);
        }
      }
    }
  }
  if (!f.ok) {
    GridSpectrum flat;
    flat.fill(std::clamp((tgt[0] + tgt[1] + tgt[2]) / 3, 0.0, 1.0));
    f = fit_point(ctx, tgt, trigonometric_moments(flat, 3), nullptr, 50);
  }
  if (!f.ok) f = flat_fallback(tgt);
  return f;
}

}  // namespace prism::moment_fit_detail
