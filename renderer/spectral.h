#pragma once
// Hero wavelength sampling (Wilkie et al. 2014, DESIGN.md §8): every camera
// sample carries 4 wavelengths, a hero λ_h uniform in [λmin, λmax) and three
// more at equal offsets of Δ/4, wrapped into the range. Each has the marginal
// pdf 1/Δ, so the film estimate of ∫ L(λ) x̄(λ) dλ is (Δ/4) Σ_j L(λ_j) x̄(λ_j).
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
  // Marginal pdf of every wavelength (uniform hero sampling).
  static constexpr float pdf() { return float(1.0 / kLambdaRange); }

  // u in [0, 1): the hero wavelength, then the rotated equal offsets.
  static Wavelengths sample(float u) {
    Wavelengths w;
    const float range = float(kLambdaRange);
    const float hero = u * range;
    for (int j = 0; j < kSpectralSamples; ++j) {
      float o = hero + float(j) * range / kSpectralSamples;
      if (o >= range) o -= range;
      w.lambda[j] = float(kLambdaMin) + std::min(o, std::nextafter(range, 0.0f));
    }
    return w;
  }
};

}  // namespace prism::render
