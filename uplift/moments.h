#pragma once
// Moment-based reflectance spectra: bounded MESE of Peters et al. 2019, as
// used by the paper (Sec. 3.1-3.2) and summarised in docs/DESIGN.md,
// "Moment spectra".
//
// Phase: λ in [kLambdaMin, kLambdaMax] maps linearly to φ in [-π, 0], the
// signal is mirrored (g(-φ) = g(φ)) so every trigonometric moment is real:
//   c_j = (1/π) ∫_{-π}^{0} g(φ) cos(jφ) dφ,   j = 0..m,  |c| = m + 1.
//
// Preparation turns c into exponential moments and the Levinson polynomial
// (the Herglotz form), and from those into Lagrange multipliers a_0..a_m
// with   g(φ) = atan(Σ_l a_l cos(lφ)) / π + 1/2,
// the cached, shading-ready form: O(m) per wavelength, no complex numbers.
// tests/uplift/test_moments.cpp proves both forms equal.
#include <complex>
#include <cstring>
#include <vector>

#include "uplift/fast_math.h"
#include "uplift/spectrum.h"

namespace prism {

constexpr int kMaxCoefficients = 64;  // |c| supported by preparation

// φ of a wavelength in nm.
double phase_of(double lambda_nm);
float phase_of(float lambda_nm);

// Exact trigonometric moments of the piecewise-linear signal through the
// spectrum's samples (held constant to the ends of the range); the signal
// is clamped to [1e-5, 1 - 1e-5] first (bounded MESE represents
// reflectances only, and reaches 0 or 1 only in the limit).
std::vector<double> trigonometric_moments(const SampledSpectrum& s, int count);
std::vector<double> trigonometric_moments(const GridSpectrum& g, int count);

// Thrown by prepare_* for moment vectors that no signal in [0, 1] has.
struct InvalidMoments : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The Herglotz form: exponential moments e_0..e_m (e_0 doubled) and the
// first column q of the inverse Toeplitz matrix (times 2π).
struct HerglotzForm {
  std::vector<std::complex<double>> e, q;
};

// c_0 is clamped to [1e-7, 1 - 1e-7] (a perfect black or white sits on the
// boundary of the moment space); any other invalid vector throws.
HerglotzForm prepare_herglotz(const double* c, int count);
double evaluate_herglotz(const HerglotzForm& h, double phase);

// Lagrange multipliers a_0..a_m from the Herglotz form (count = m + 1).
std::vector<double> lagrange_multipliers(const HerglotzForm& h);
// prepare_herglotz + lagrange_multipliers.
std::vector<double> prepare_lagrange(const double* c, int count);

// Evaluation of the cached form. Double for fitting, float for rendering;
// results are always in [0, 1].
double evaluate_lagrange(const double* a, int count, double phase);
float evaluate_lagrange(const float* a, int count, float phase);
// The same given cos(phase) (fitting evaluates fixed samples many times).
double evaluate_lagrange_cos(const double* a, int count, double cos_phase);
// The hero-wavelength packet: 4 wavelengths in nm at once (inline below:
// it sits on the renderer's per-hit path).
inline void evaluate_lagrange4(const float* a, int count, const float lambda_nm[4], float out[4]);

// Reconstruction on the 1 nm grid (double).
GridSpectrum reconstruct_on_grid(const std::vector<double>& lagrange);

// The paper's coefficient-count rule (Sec. 3.2): the smallest |c| from
// `first` up to `last` whose FL11 round trip (CIEDE2000 between the spectrum
// and its reconstruction under FL11) is <= max_de.
struct CoefficientChoice {
  int count = 0;        // chosen |c|
  double delta_e = 0;   // FL11 round-trip ΔE00 at that count
  bool sufficient = true;  // false: `last` was not enough (count = last)
  std::vector<double> moments;
};
CoefficientChoice choose_coefficient_count(const GridSpectrum& g, double max_de,
                                           int first = 4, int last = 21);

// The same with cos φ of the 4 wavelengths given: the hero wavelengths are
// fixed along a path, so the renderer computes them once per camera sample.
inline void evaluate_lagrange4_cos(const float* a, int count, const float cos_phase[4], float out[4]) {
  using fast::f4;
  f4 x;
  std::memcpy(&x, cos_phase, sizeof(x));
  const f4 two_x = x + x;
  // Clenshaw recurrence for Σ a_k T_k(x), with T_k(cos φ) = cos(kφ).
  f4 b1 = fast::splat(0.0f), b2 = b1;
  for (int k = count - 1; k >= 1; --k) {
    const f4 b0 = a[k] + two_x * b1 - b2;
    b2 = b1;
    b1 = b0;
  }
  const f4 series = a[0] + x * b1 - b2;
  f4 g = fast::atan4(series) * 0.318309886183790672f + 0.5f;
  g = g < 0.0f ? fast::splat(0.0f) : g;
  g = g > 1.0f ? fast::splat(1.0f) : g;
  std::memcpy(out, &g, sizeof(g));
}

inline void cos_phase4(const float lambda_nm[4], float cos_phase[4]) {
  fast::f4 lambda;
  std::memcpy(&lambda, lambda_nm, sizeof(lambda));
  const fast::f4 x = fast::cos_phase4(lambda);
  std::memcpy(cos_phase, &x, sizeof(x));
}

inline void evaluate_lagrange4(const float* a, int count, const float lambda_nm[4], float out[4]) {
  float c[4];
  cos_phase4(lambda_nm, c);
  evaluate_lagrange4_cos(a, count, c, out);
}

}  // namespace prism
