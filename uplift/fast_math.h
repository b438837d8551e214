#pragma once
// Branch-free float approximations for the shading-time spectral
// evaluations, written so the compiler can vectorise 4 lanes. Accurate to a
// few float ulps over the ranges used (see tests/uplift/test_moments.cpp).
#include <cmath>

#include "uplift/wavelengths.h"

namespace prism::fast {

// sin(u) for u in [-π/2, π/2] (odd Taylor polynomial to u^13).
inline float sin_half_range(float u) {
  const float u2 = u * u;
  return u - u * u2 * (1.0f / 6.0f - u2 * (1.0f / 120.0f - u2 * (1.0f / 5040.0f -
         u2 * (1.0f / 362880.0f - u2 * (1.0f / 39916800.0f - u2 * (1.0f / 6227020800.0f))))));
}

// cos(φ(λ)) with φ = π (λ - λmin) / (λmax - λmin) - π, for λ in range:
// cos(φ) = sin(φ + π/2) with φ + π/2 in [-π/2, π/2].
inline float cos_phase(float lambda_nm) {
  constexpr float k = static_cast<float>(3.14159265358979323846 / kLambdaRange);
  float u = k * (lambda_nm - static_cast<float>(kLambdaMin)) - 1.57079632679489662f;
  u = u < -1.57079632679489662f ? -1.57079632679489662f : u;
  u = u > 1.57079632679489662f ? 1.57079632679489662f : u;
  return sin_half_range(u);
}

// atan(x) for any finite x: reduce to |z| <= tan(π/8), odd series to z^15.
inline float atan(float x) {
  const float a = std::fabs(x);
  const bool invert = a > 1.0f;
  float z = invert ? 1.0f / a : a;  // z in [0, 1]
  const bool shift = z > 0.41421356237f;
  z = shift ? (z - 1.0f) / (z + 1.0f) : z;  // |z| <= tan(π/8)
  const float z2 = z * z;
  float p = -1.0f / 15.0f;
  p = p * z2 + 1.0f / 13.0f;
  p = p * z2 - 1.0f / 11.0f;
  p = p * z2 + 1.0f / 9.0f;
  p = p * z2 - 1.0f / 7.0f;
  p = p * z2 + 1.0f / 5.0f;
  p = p * z2 - 1.0f / 3.0f;
  p = p * z2 + 1.0f;
  float r = z * p + (shift ? 0.785398163397f : 0.0f);
  r = invert ? 1.57079632679f - r : r;
  return x < 0 ? -r : r;
}

}  // namespace prism::fast

namespace prism::fast {

// Four float lanes as one SSE register (GCC/Clang vector extension).
typedef float f4 __attribute__((vector_size(16)));

inline f4 splat(float v) { return f4{v, v, v, v}; }

inline f4 cos_phase4(f4 lambda_nm) {
  constexpr float k = static_cast<float>(3.14159265358979323846 / kLambdaRange);
  const f4 half_pi = splat(1.57079632679489662f);
  f4 u = splat(k) * (lambda_nm - splat(static_cast<float>(kLambdaMin))) - half_pi;
  u = u < -half_pi ? -half_pi : u;
  u = u > half_pi ? half_pi : u;
  const f4 u2 = u * u;
  return u - u * u2 * (1.0f / 6.0f - u2 * (1.0f / 120.0f - u2 * (1.0f / 5040.0f -
         u2 * (1.0f / 362880.0f - u2 * (1.0f / 39916800.0f - u2 * (1.0f / 6227020800.0f))))));
}

// atan with one division (the Cephes atanf reduction, both branches folded
// into one quotient): |x| > tan(3π/8): -1/|x| + π/2; |x| > tan(π/8):
// (|x| - 1)/(|x| + 1) + π/4; then a degree-9 odd polynomial.
inline f4 atan4(f4 x) {
  const f4 zero = splat(0.0f), one = splat(1.0f);
  const f4 a = x < zero ? -x : x;
  const auto big = a > splat(2.414213562373095f);
  const auto mid = a > splat(0.4142135623730950f);
  const f4 num = big ? -one : (mid ? a - one : a);
  const f4 den = big ? a : (mid ? a + one : one);
  const f4 offset = big ? splat(1.5707963267948966f) : (mid ? splat(0.7853981633974483f) : zero);
  const f4 z = num / den;
  const f4 z2 = z * z;
  const f4 p = (((8.05374449538e-2f * z2 - 1.38776856032e-1f) * z2 + 1.99777106478e-1f) * z2 -
                3.33329491539e-1f) * z2 * z + z;
  const f4 r = offset + p;
  return x < zero ? -r : r;
}

}  // namespace prism::fast
