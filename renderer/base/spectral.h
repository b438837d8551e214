#pragma once
// Hero wavelength sampling (Wilkie et al. 2014; docs/DESIGN.md, "Hero
// wavelengths"): every camera sample carries 4 wavelengths, a hero and three
// more at equal offsets (rotated, wrapped) in the domain of a CDF
// (importance sampling, divided by its pdf). Renders draw them from the
// illuminants (wavelength_distribution.h, whose floor is
// Wavelengths::sample's fixed visible-response distribution);
// sample_uniform is the plain form.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "uplift/wavelengths.h"

namespace prism::render {

constexpr int kSpectralSamples = 4;

namespace simd {
// Four float lanes in one SSE register (GCC / Clang vector extension).
typedef float f4 __attribute__((vector_size(16)));
typedef int32_t i4 __attribute__((vector_size(16)));

// Natural logarithm of 4 positive normal floats (Cephes logf: x = m·2^e
// with m in [√½, √2), a degree-8 polynomial in m − 1; about 1 ulp).
inline f4 log4(f4 x) {
  const i4 bits = (i4)x;  // GCC vector casts reinterpret the bits
  i4 e = ((bits >> 23) & 0xff) - 126;
  f4 m = (f4)((bits & 0x007fffff) | 0x3f000000);  // [0.5, 1)
  const i4 small = m < 0.707106781186547524f;     // -1 where true
  e += small;
  m = (small ? m + m : m) - 1.0f;
  const f4 z = m * m;
  f4 y = 7.0376836292e-2f * m - 1.1514610310e-1f;
  y = y * m + 1.1676998740e-1f;
  y = y * m - 1.2420140846e-1f;
  y = y * m + 1.4249322787e-1f;
  y = y * m - 1.6668057665e-1f;
  y = y * m + 2.0000714765e-1f;
  y = y * m - 2.4999993993e-1f;
  y = y * m + 3.3333331174e-1f;
  y = y * m * z;
  const f4 ef = __builtin_convertvector(e, f4);
  y += -2.12194440e-4f * ef;
  y += -0.5f * z;
  return m + y + 0.693359375f * ef;
}
}  // namespace simd

// Per-wavelength values travelling along a path (radiance, throughput,
// reflectance) at the 4 wavelengths of a camera sample.
struct Spectral {
  std::array<float, kSpectralSamples> v{};
  Spectral() = default;
  explicit Spectral(float c) { v.fill(c); }
  Spectral(float a, float b, float c, float d) : v{a, b, c, d} {}
  float& operator[](int i) { return v[i]; }
  float operator[](int i) const { return v[i]; }
  float max() const { return std::max(std::max(v[0], v[1]), std::max(v[2], v[3])); }
  float average() const { return 0.25f * (v[0] + v[1] + v[2] + v[3]); }
  bool is_black() const { return v[0] == 0 && v[1] == 0 && v[2] == 0 && v[3] == 0; }
};

#define PRISM_SPECTRAL_OP(op)                                                      \
  inline Spectral operator op(const Spectral& a, const Spectral& b) {             \
    return {a[0] op b[0], a[1] op b[1], a[2] op b[2], a[3] op b[3]};              \
  }                                                                                \
  inline Spectral operator op(const Spectral& a, float s) {                       \
    return {a[0] op s, a[1] op s, a[2] op s, a[3] op s};                          \
  }                                                                                \
  inline Spectral& operator op##=(Spectral & a, const Spectral & b) { return a = a op b; } \
  inline Spectral& operator op##=(Spectral & a, float s) { return a = a op s; }
PRISM_SPECTRAL_OP(+)
PRISM_SPECTRAL_OP(-)
PRISM_SPECTRAL_OP(*)
#undef PRISM_SPECTRAL_OP
inline Spectral operator*(float s, const Spectral& a) { return a * s; }
inline Spectral operator/(const Spectral& a, float s) { return a * (1.0f / s); }

struct Wavelengths {
  float lambda[kSpectralSamples];
  float pdf[kSpectralSamples];  // marginal pdf of each wavelength (1/nm)

  // Visible-response importance sampling (pbrt-v4's sech² fit to the
  // luminous efficiency, normalised to [λmin, λmax]): the hero is drawn in
  // the CDF's domain and the other three sit at equal offsets of 1/4 there,
  // so each λ_j has this pdf marginally and the 4 are stratified.
  // Estimate of ∫ L x̄ dλ: (1/4) Σ_j L(λ_j) x̄(λ_j) / pdf_j.
  static constexpr float kB = 0.0072f, kCentre = 538.0f;
  // tanh at the ends of the range (computed once).
  static float tanh_lo() {
    static const float v = std::tanh(kB * (float(kLambdaMin) - kCentre));
    return v;
  }
  static float tanh_hi() {
    static const float v = std::tanh(kB * (float(kLambdaMax) - kCentre));
    return v;
  }
  static float warp_pdf(float l) {
    const float c = std::cosh(kB * (l - kCentre));
    return kB / (tanh_hi() - tanh_lo()) / (c * c);
  }
  static float warp(float u) {
    const float lo = tanh_lo(), hi = tanh_hi();
    const float l = kCentre + std::atanh(lo + u * (hi - lo)) / kB;
    return std::clamp(l, float(kLambdaMin), float(kLambdaMax));
  }

  // u in [0, 1): the hero, then the rotated equal offsets. The same
  // distribution as warp / warp_pdf, without their libm calls (once per
  // camera sample, they were ~10% of a render): with
  // x = tanh(kB (λ − kCentre)) = lo + u (hi − lo),
  //   λ = kCentre + atanh(x) / kB = kCentre + log((1 + x) / (1 − x)) / (2 kB),
  //   pdf = kB / (hi − lo) · (1 − x²)      (cosh⁻²(atanh x) = 1 − x²),
  // which is the exact density of the λ drawn; the 4 lanes at once.
  static Wavelengths sample(float u) {
    using simd::f4;
    static const float lo = tanh_lo(), hi = tanh_hi();
    f4 uj = u + f4{0.0f, 0.25f, 0.5f, 0.75f};
    uj = uj >= 1.0f ? uj - 1.0f : uj;
    const f4 x = lo + uj * (hi - lo);
    f4 l = kCentre + simd::log4((1.0f + x) / (1.0f - x)) * (0.5f / kB);
    l = l < float(kLambdaMin) ? f4{} + float(kLambdaMin) : l;
    l = l > float(kLambdaMax) ? f4{} + float(kLambdaMax) : l;
    const f4 pdf = kB / (hi - lo) * (1.0f - x * x);
    Wavelengths w;
    std::memcpy(w.lambda, &l, sizeof l);
    std::memcpy(w.pdf, &pdf, sizeof pdf);
    return w;
  }
  // Uniform hero sampling (the basic form, docs/DESIGN.md, "Hero
  // wavelengths"), for tests.
  static Wavelengths sample_uniform(float u) {
    Wavelengths w;
    const float range = float(kLambdaRange);
    for (int j = 0; j < kSpectralSamples; ++j) {
      float o = u * range + float(j) * range / kSpectralSamples;
      if (o >= range) o -= range;
      w.lambda[j] = float(kLambdaMin) + std::min(o, std::nextafter(range, 0.0f));
      w.pdf[j] = 1.0f / range;
    }
    return w;
  }
};

}  // namespace prism::render
