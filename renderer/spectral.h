#pragma once
// Hero wavelength sampling (Wilkie et al. 2014, DESIGN.md §8): every camera
// sample carries 4 wavelengths, a hero and three more at equal offsets
// (rotated, wrapped). By default the offsets are taken in the domain of a
// visible-response CDF (importance sampling, which DESIGN.md allows), see
// Wavelengths::sample; sample_uniform is the plain form.
#include <algorithm>
#include <array>
#include <cmath>

#include "uplift/wavelengths.h"

namespace prism::render {

constexpr int kSpectralSamples = 4;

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

  // u in [0, 1): the hero, then the rotated equal offsets.
  static Wavelengths sample(float u) {
    Wavelengths w;
    for (int j = 0; j < kSpectralSamples; ++j) {
      float uj = u + float(j) / kSpectralSamples;
      if (uj >= 1.0f) uj -= 1.0f;
      w.lambda[j] = warp(uj);
      w.pdf[j] = warp_pdf(w.lambda[j]);
    }
    return w;
  }
  // Uniform hero sampling (DESIGN.md §8's basic form), for tests.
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
