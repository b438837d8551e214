#pragma once
// The sigmoid spectral model of Jakob & Hanika 2019 (DESIGN.md §5):
//   s(λ) = σ(c0 t² + c1 t + c2),  σ(x) = 1/2 + x / (2 sqrt(1 + x²)),
// with t = (λ - kLambdaMin) / kLambdaRange in [0, 1]. The coefficients are
// stored for normalised t (not nm as rgb2spec does): in nm, c0 λ² + c1 λ
// cancels catastrophically in float for saturated colours.
#include <cmath>

#include "uplift/wavelengths.h"

namespace prism {

struct SigmoidCoeffs {
  float c[3];
};

inline double sigmoid(double x) { return 0.5 + x / (2.0 * std::sqrt(1.0 + x * x)); }
inline float sigmoidf(float x) { return 0.5f + x / (2.0f * std::sqrt(1.0f + x * x)); }

inline double normalised_lambda(double lambda) { return (lambda - kLambdaMin) / kLambdaRange; }

inline double evaluate_sigmoid(const double c[3], double lambda) {
  const double t = normalised_lambda(lambda);
  return sigmoid((c[0] * t + c[1]) * t + c[2]);
}

inline void evaluate_sigmoid4(const float c[3], const float lambda[4], float out[4]) {
  constexpr float inv = static_cast<float>(1.0 / kLambdaRange);
  for (int i = 0; i < 4; ++i) {
    const float t = (lambda[i] - static_cast<float>(kLambdaMin)) * inv;
    out[i] = sigmoidf((c[0] * t + c[1]) * t + c[2]);
  }
}

// Inverse of σ for a flat spectrum of value v in (0, 1): the c2 that gives
// s(λ) = v everywhere (c0 = c1 = 0). Clamped so black and white stay finite.
inline double sigmoid_inverse(double v) {
  v = v < 1e-9 ? 1e-9 : (v > 1 - 1e-9 ? 1 - 1e-9 : v);
  return (v - 0.5) / std::sqrt(v * (1.0 - v));
}

}  // namespace prism
