#pragma once
// The spectral prior of the learned fill (issue 35, `prism fit --fill
// learned`; uplift/MOMENT_CUBE.md, "The learned fill"): at an RGB t, the
// spectrum predicted from the cube's own constraints instead of a generic
// smooth one.
//
//   ŝ(t) = Σ_j K(d_j) [s_j + C (t − rgb_j)] / Σ_j K(d_j)
//
// over the k constraints nearest to t in CIELAB (under the fitting
// illuminant), d_j their ΔE*ab to t. C = P (W P)⁻¹ moves a spectrum's RGB
// by an offset along the linear model of the constraint set: P are its
// first three principal components (Maloney 1986; Maloney & Wandell's
// linear models), W the spectrum -> RGB weights, so every corrected
// neighbour has exactly t's RGB and stays in the span the set spans. The
// neighbours are weighted with a Gaussian kernel of adaptive width (half the
// distance to the k-th neighbour), i.e. Nadaraya-Watson regression in
// colour space (the locally weighted reconstruction of Agahian, Amirshahi &
// Amirshahi 2008, who weight training samples by their colour difference to
// the target; kernel regression of reflectances: Heikkinen et al. 2008).
//
// confidence(t) = exp(−½ (d_1 / reach)²) says how far t is from the nearest
// constraint; the fill blends ŝ with its generic prior by it, so far from
// every constraint it is today's fill.
#include <array>
#include <functional>
#include <vector>

#include "uplift/colorimetry.h"
#include "uplift/rgb_space.h"
#include "uplift/spectrum.h"

namespace prism {

struct LearnedPriorOptions {
  // k, and the kernel width as a fraction of the distance to the k-th
  // neighbour. 0: chosen by leave-one-out on the constraints themselves
  // (below), the default.
  int neighbours = 0;
  double bandwidth = 0;
  // ΔE*ab at which the confidence is exp(−½). 0: chosen by leave-one-out
  // among kLooReaches (below), where 0 itself is a candidate: the
  // recalculation fill, i.e. the learned fill declines.
  double reach = 0;
};

// The reach candidates (0: decline, fill as the recalculation). Each
// constraint's leave-one-out prediction ŝ is blended with the
// recalculation's spectrum at its colour exactly as the fill blends them
// (confidence from the distance to its nearest other constraint), moved
// back to its RGB, and scored as the k / bandwidth pairs are; the lowest
// mean wins, ties to the smaller reach (so to the recalculation).
inline constexpr double kLooReaches[] = {0.0, 2.5, 5.0, 10.0, 20.0, 40.0};
// Without a choice (reach 0 but no recalculation given, or fewer than 8
// constraints) the reach is this one.
inline constexpr double kDefaultReach = 10.0;

// The recalculation's spectrum at an RGB (the colour-only 3-moment fit the
// recalculation fill stores there), started from `prior`.
using RecalculationFn = std::function<GridSpectrum(const Vec3& rgb, const GridSpectrum& prior)>;
// What the fill stores for an aim at an RGB (the learned basis's code, as
// the lookup reads it), with constraint `left_out` not seen by the storage
// where that is affordable. Empty: the aim itself is scored.
using StorageFn = std::function<GridSpectrum(size_t left_out, const Vec3& rgb, const GridSpectrum& aim)>;

// Leave-one-out selection (bandwidth selection by cross-validation, as for
// any kernel smoother; Heikkinen et al. 2008 choose their kernel's
// parameters so): every constraint is predicted from all the others at its
// own RGB, for k in kLooNeighbours and bandwidth in kLooBandwidths, and
// scored by the mean ΔE00 to its measured spectrum under A, FL2, FL7 and
// FL11 (its colour under the fitting illuminant is exact by construction).
// The pair with the lowest mean wins (ties: the earlier pair); an option
// given (> 0) is kept and only the other is chosen. Sets of fewer than 8
// constraints keep k = 8, bandwidth 0.5.
inline constexpr int kLooNeighbours[] = {2, 4, 8, 16, 32};
inline constexpr double kLooBandwidths[] = {0.25, 0.5, 1.0};

class LearnedPrior {
 public:
  // spectra: the constraints on the 1 nm grid (in [0, 1]); rgb: theirs under
  // to_rgb's illuminant. Fewer than 4 constraints, or a set whose principal
  // components do not span three colours, use the least-norm offset instead
  // of the linear model.
  // observer: the one to_rgb was made with (the leave-one-out scores use it).
  // recalc: needed to choose the reach (options.reach 0); without it the
  // reach is kDefaultReach.
  LearnedPrior(const SpectrumToRgb& to_rgb, std::vector<GridSpectrum> spectra, std::vector<Vec3> rgb,
               LearnedPriorOptions options = {}, const Observer& observer = cie1931(),
               const RecalculationFn& recalc = {}, const StorageFn& store = {});

  struct Prediction {
    GridSpectrum spectrum{};  // in [0, 1]; its RGB is t unless clamping prevented it
    double confidence = 0;    // 0 without constraints
  };
  Prediction predict(const Vec3& rgb) const;

  // Moves s towards the RGB t along the correction basis, clamped to [0, 1]
  // (three rounds, as clamping moves the colour again).
  void correct_to(GridSpectrum& s, const Vec3& t) const;

  // C: column k moves a spectrum's RGB by e_k (the least-norm offset when
  // there is no linear model).
  const std::array<GridSpectrum, 3>& correction() const { return correction_; }
  bool empty() const { return spectra_.empty(); }
  // The k and bandwidth in use, and (when chosen by leave-one-out) the mean
  // ΔE00 of the winning pair and of today's fixed pair (k = 8, 0.5); NaN
  // when not selected.
  int neighbours() const { return options_.neighbours; }
  double bandwidth() const { return options_.bandwidth; }
  double loo_delta_e() const { return loo_de_; }
  double loo_delta_e_fixed() const { return loo_de_fixed_; }
  bool uses_linear_model() const { return linear_model_; }
  // The reach in use; 0 when leave-one-out chose the recalculation (the
  // fill then declines: the cube is the recalculation's). Its score and
  // the recalculation's (NaN when not chosen).
  double reach() const { return options_.reach; }
  bool declined() const { return options_.reach <= 0; }
  double loo_reach_delta_e() const { return loo_reach_de_; }
  double loo_recalc_delta_e() const { return loo_recalc_de_; }

 private:
  const SpectrumToRgb* to_rgb_;
  Observer observer_;
  LearnedPriorOptions options_;
  std::vector<GridSpectrum> spectra_;
  std::vector<Vec3> rgb_, lab_;
  std::array<GridSpectrum, 3> correction_{};
  bool linear_model_ = false;
  double loo_de_ = 0, loo_de_fixed_ = 0, loo_reach_de_ = 0, loo_recalc_de_ = 0;
  Vec3 lab(const Vec3& rgb) const;
  // The k nearest constraints to Lab lt (skipping `exclude`), nearest first.
  std::vector<size_t> nearest(const Vec3& lt, size_t k, size_t exclude, std::vector<double>& d) const;
  GridSpectrum blend(const Vec3& t, const std::vector<size_t>& idx, const std::vector<double>& d, int k,
                     double bandwidth) const;
  void fit_linear_model();
  void select_by_leave_one_out(bool choose_k, bool choose_bandwidth);
  void select_reach(const RecalculationFn& recalc, const StorageFn& store);
};

}  // namespace prism
