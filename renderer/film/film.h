#pragma once
// The film: per-pixel CIE XYZ, the average over samples of
//   (1/4) Σ_j L(λ_j) · x̄ȳz̄(λ_j) / pdf(λ_j)
// in the units of the emission convention: a white diffuser lit by a
// unit environment has Y = 1. Conversion to an output RGB space happens
// once at the end (optionally white-balanced with Bradford).
#include <algorithm>
#include <vector>

#include "renderer/base/spectral.h"
#include "uplift/vec3.h"

namespace prism {
struct RgbSpace;
}

namespace prism {
struct Observer;
}

namespace prism::render {

// The observer's colour matching functions (CIE 1931 unless a render chose
// another, issue 34) as a float table for per-sample use.
class CmfTable {
 public:
  static const CmfTable& get();
  // Loads `o` into the table every render reads. Call before a render
  // starts, never while one runs (run_render_sequence does, once per job).
  static void use(const Observer& o);
  // x̄, ȳ, z̄ at λ (linear interpolation on the 1 nm grid; 0 outside).
  // Inline: 4 calls per camera sample.
  void at(float lambda, float out[3]) const {
    const float x = lambda - float(kLambdaMin);
    if (!(x >= 0) || x > float(kGridCount - 1)) {
      out[0] = out[1] = out[2] = 0;
      return;
    }
    const int i = std::min(int(x), kGridCount - 2);
    const float t = x - float(i);
    const float* g = xyz_.data() + size_t(i) * 3;
    for (int k = 0; k < 3; ++k) out[k] = g[k] + t * (g[3 + k] - g[k]);
  }

 private:
  CmfTable();
  static CmfTable& table();
  std::vector<float> xyz_;  // 3 per grid sample
};

// XYZ contribution of one 4-wavelength radiance sample. cmf:
// CmfTable::get(), for loops that hoist the guarded static out.
inline Vec3 xyz_of_sample(const Spectral& L, const Wavelengths& wl, const CmfTable& cmf) {
  Vec3 xyz{0, 0, 0};
  for (int j = 0; j < kSpectralSamples; ++j) {
    float c[3];
    cmf.at(wl.lambda[j], c);
    const double w = 1.0 / (double(wl.pdf[j]) * kSpectralSamples);
    for (int k = 0; k < 3; ++k) xyz[k] += w * double(L[j]) * double(c[k]);
  }
  return xyz;
}
inline Vec3 xyz_of_sample(const Spectral& L, const Wavelengths& wl) { return xyz_of_sample(L, wl, CmfTable::get()); }

struct Film {
  int width = 0, height = 0;
  std::vector<float> xyz;  // 3 floats per pixel, row-major, top row first
  // Coverage (film alpha, docs/compositing.md): one float per pixel, the
  // mean over samples of 1 − the sample's transparency; empty: no alpha.
  std::vector<float> alpha;
  Film() = default;
  Film(int w, int h) : width(w), height(h), xyz(size_t(w) * size_t(h) * 3, 0.0f) {}
  float* pixel(int x, int y) { return &xyz[(size_t(y) * size_t(width) + size_t(x)) * 3]; }
  const float* pixel(int x, int y) const { return &xyz[(size_t(y) * size_t(width) + size_t(x)) * 3]; }
};

// The linear map from film XYZ to the output: the space's XYZ->RGB, after a
// Bradford adaptation from `scene_white` (XYZ of the illuminant's white) to
// the space's white when white balancing. `space == nullptr`: XYZ output.
Mat3 output_matrix(const RgbSpace* space, bool white_balance, const Vec3& scene_white);

// A pixel's alpha from its exact sums over `spp` samples: the objects'
// coverage, plus the share of samples that saw a shadow catcher times the
// light the scene takes from it there, 1 − shadowed / lit (Cycles' shadow
// catcher convention, docs/compositing.md).
inline float pixel_alpha(double coverage, double catcher, double lit, double shadowed, int spp) {
  if (spp <= 0) return 0;
  double a = coverage / spp;
  if (catcher > 0 && lit > 0) a += catcher / spp * std::clamp(1.0 - shadowed / lit, 0.0, 1.0);
  return float(std::clamp(a, 0.0, 1.0));
}

// Applies a 3x3 matrix to every pixel.
std::vector<float> transform_pixels(const Film& film, const Mat3& m);

}  // namespace prism::render
