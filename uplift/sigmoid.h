#pragma once
// The sigmoid spectral model of Jakob & Hanika 2019 (docs/DESIGN.md,
// "The sigmoid model"):
//   s(λ) = σ(c0 t² + c1 t + c2),  σ(x) = 1/2 + x / (2 sqrt(1 + x²)),
// with t = (λ - kLambdaMin) / kLambdaRange in [0, 1]. The coefficients are
// stored for normalised t (not nm as rgb2spec does): in nm, c0 λ² + c1 λ
// cancels catastrophically in float for saturated colours.
#include <immintrin.h>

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

// The 4 wavelengths in one SSE register: one sqrt and one division.
inline void evaluate_sigmoid4(const float c[3], const float lambda[4], float out[4]) {
  const __m128 t = _mm_mul_ps(_mm_sub_ps(_mm_loadu_ps(lambda), _mm_set1_ps(static_cast<float>(kLambdaMin))),
                              _mm_set1_ps(static_cast<float>(1.0 / kLambdaRange)));
  const __m128 x = _mm_add_ps(_mm_mul_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(c[0]), t), _mm_set1_ps(c[1])), t),
                              _mm_set1_ps(c[2]));
  const __m128 root = _mm_sqrt_ps(_mm_add_ps(_mm_set1_ps(1.0f), _mm_mul_ps(x, x)));
  const __m128 s = _mm_add_ps(_mm_set1_ps(0.5f), _mm_div_ps(x, _mm_add_ps(root, root)));
  _mm_storeu_ps(out, s);
}

// Inverse of σ for a flat spectrum of value v in (0, 1): the c2 that gives
// s(λ) = v everywhere (c0 = c1 = 0). Clamped so black and white stay finite.
inline double sigmoid_inverse(double v) {
  v = v < 1e-9 ? 1e-9 : (v > 1 - 1e-9 ? 1 - 1e-9 : v);
  return (v - 0.5) / std::sqrt(v * (1.0 - v));
}

}  // namespace prism
