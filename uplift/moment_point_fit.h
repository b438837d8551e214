#pragma once
// One lattice point's moment fit (paper Sec. 3.3, Eq. 3), shared by the
// seeded corner fits and the fill of uplift/moment_fit.cpp: the sample sets,
// Levenberg-Marquardt on CIELAB (+ distance) residuals, the fill routine.
#include <array>
#include <vector>

#include "uplift/learned_basis.h"
#include "uplift/rgb_space.h"
#include "uplift/sigmoid_fit.h"
#include "uplift/spectrum.h"

namespace prism::moment_fit_detail {

// Where and how a fit samples the reconstructed spectrum: cos φ of each
// sample and the weights taking the samples to XYZ under the fitting
// illuminant. The fine set is the 1 nm grid itself; the coarse set takes
// every 5th grid wavelength with hat-function weights (exact for spectra
// that are linear between them), 5x cheaper, for the bulk of the iterations.
struct SampleSet {
  std::vector<double> cos_phase;
  std::vector<double> w[3];
  std::vector<int> grid_index;  // grid sample each sample sits on
  static SampleSet fine(const Colorimeter& cm);
  static SampleSet coarse(const Colorimeter& cm, int step);
};

// A fitted representation: moments and Lagrange multipliers, or (basis
// set) a code of the cube's learned basis (uplift/learned_basis.h).
struct Fitted {
  std::vector<double> moments, lagrange;
  double delta_e = 1e9;
  bool ok = false;
  const LearnedBasis* basis = nullptr;
  BasisCode code{};
};

struct FitContext {
  const SpectrumToRgb* to_rgb;
  SampleSet fine, coarse;
  explicit FitContext(const SpectrumToRgb& t)
      : to_rgb(&t), fine(SampleSet::fine(t.colorimeter())), coarse(SampleSet::coarse(t.colorimeter(), 5)) {}
};

// LM from `start` (|c| = its size) towards target_rgb; with a constraint
// spectrum also the distance residual to it. `iterations` on the coarse
// samples, then a polish on the 1 nm grid (fine_iterations; < 0: twice
// `iterations` with a constraint, 6 without).
Fitted fit_point(const FitContext& ctx, const Vec3& target_rgb, std::vector<double> start,
                 const GridSpectrum* constraint, int iterations, int fine_iterations = -1);
// A flat 3-moment representation of the target's mean (the last resort).
Fitted flat_fallback(const Vec3& tgt);
// B = Wᵀ (W Wᵀ)⁻¹: column k is the smallest spectrum with RGB e_k.
std::array<GridSpectrum, 3> least_norm_basis(const SpectrumToRgb& to_rgb);
// Equal-part average of all representations of a fitted point (Sec. 3.4).
GridSpectrum averaged_spectrum(const std::vector<Fitted>& reps);
// A fill point (Sec. 3.3.1) from the coefficient recalculation of `prior`.
Fitted fill_fit(const FitContext& ctx, const SigmoidPointFitter& sigmoid_fitter, const Vec3& tgt,
                const GridSpectrum& prior);

}  // namespace prism::moment_fit_detail
