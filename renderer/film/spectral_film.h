#pragma once
// The spectral film of `prism render --spectral LO:HI:STEP` (issue 17): per
// pixel, the radiance binned over wavelength, next to the XYZ film.
//
// Bins. N = (HI − LO)/STEP + 1 channels centred on LO, LO + STEP, …, HI; bin
// i covers [λ_i − STEP/2, λ_i + STEP/2), the box the spectral OpenEXR layout
// assumes between neighbouring centres (Fichet et al. 2021).
//
// Estimator. Each camera sample carries 4 hero wavelengths λ_j with pdf
// p(λ_j); it adds L(λ_j) / (4 p(λ_j)) to the bin holding λ_j. After S samples
// per pixel the sums are divided by S · STEP, so bin i estimates
//   (1/STEP) ∫_bin L(λ) dλ,
// the mean spectral radiance over the bin (unbiased: E[Σ_j 1_bin(λ_j) L/(4p)]
// = ∫_bin L dλ). Wavelengths outside [LO − STEP/2, HI + STEP/2) add nothing.
//
// The film only holds sums; `render_images` feeds it per sample (add) into a
// per-task pixel accumulator and adds each finished pixel (accumulate), so
// it works for any split of the samples into passes; `finish` normalises.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "renderer/base/spectral.h"

namespace prism::render {

struct SpectralBins {
  double lo = 380, hi = 780, step = 5;
  int count = 81;
  double centre(int i) const { return lo + step * i; }
  // "LO:HI:STEP" in nm; throws prism::Error("--spectral: …") when malformed,
  // outside 360–830 nm, or with more than 1024 bins.
  static SpectralBins parse(const std::string& text);
};

class SpectralFilm {
 public:
  SpectralFilm() = default;
  SpectralFilm(int width, int height, const SpectralBins& bins);

  // Memory of the film (float per bin and pixel), to check before allocating.
  static size_t bytes_for(int width, int height, int bins) {
    return size_t(width) * size_t(height) * size_t(bins) * sizeof(float);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  const SpectralBins& bins() const { return bins_; }

  // One radiance sample into a pixel accumulator of bins().count doubles.
  // Float arithmetic for the bin index and weight (the hot path: 4 per
  // camera sample), double for the sums.
  void add(double* acc, const Wavelengths& wl, const Spectral& L) const {
    for (int j = 0; j < kSpectralSamples; ++j) {
      const float x = (wl.lambda[j] - edge0f_) * inv_stepf_;
      if (!(x >= 0.0f) || x >= countf_) continue;
      acc[int(x)] += double(L[j] / (wl.pdf[j] * float(kSpectralSamples)));
    }
  }
  // Adds a finished pixel's sums (one task per pixel and pass: no races).
  void accumulate(int x, int y, const double* acc);
  // Divides the sums by samples-per-pixel × bin width (call once, at the end).
  void finish(uint64_t spp);

  const float* pixel(int x, int y) const { return &data_[(size_t(y) * size_t(width_) + size_t(x)) * size_t(bins_.count)]; }
  const std::vector<float>& data() const { return data_; }  // bins interleaved per pixel, top row first

 private:
  int width_ = 0, height_ = 0;
  SpectralBins bins_;
  float edge0f_ = 0, inv_stepf_ = 1, countf_ = 0;
  std::vector<float> data_;
};

}  // namespace prism::render
