#pragma once
// Adaptive sampling (issue 30, docs/adaptive-sampling.md): which pixels the
// next pass of the image loop renders.
//
// Error estimate. The hero wavelength is stratified over a pixel's
// samples (base/wavelength_sequence.h), so the samples are not independent
// and their sample variance overstates the error of their mean (most of a
// directly seen sky's variance is wavelength noise the strata cancel).
// Batch means instead: samples kB·b … kB·b + kB − 1 of a pixel (aligned,
// kBatch = 8) hold one point in each of 8 wavelength strata, and their mean
// m_b is one stratified estimate; the batch means are (nearly) independent
// — Owen scrambling makes them slightly negatively correlated, so the
// estimate errs on the safe side. Per pixel, film and component c the loop
// keeps Σ m_b² exactly (sample_sums.h fixed point) and the running sum of
// the batch under way (a double, summed in k order: the same for any pass
// split or thread count). After nb ≥ kMinBatches complete batches
//   se_c = sqrt((Σ m_b² − (Σ m_b)²/nb) / ((nb − 1) nb)),
// Σ m_b = (the pixel's sum − the open batch's) / kBatch; before, the
// error is infinite (the pixel samples on). The pixel's error is the
// largest relative standard error of its X, Y, Z,
//   e = max_c se_c / max(c̄, kDarkFloor · c̄_img),
// c̄ the pixel's mean and c̄_img the image's: components darker than 5% of
// the image's mean are judged against 5% of it (their noise is invisible
// at the image's exposure, and a relative error of a black pixel is
// undefined). Luminance alone is not enough: spectral (chroma) noise
// leaves Y converged while X or Z are not (bench_convergence.sh measured
// it). With several films (compare) the largest e counts.
//
// Stopping. At a pass boundary a pixel is active (renders the next pass)
// when it has fewer than the maximum spp and either fewer than min_spp, or
// some pixel of its 3×3 neighbourhood (itself included) has e ≥ T: a pixel
// stops only when its whole neighbourhood is below T, so an isolated
// firefly keeps its neighbours (and, through them, itself: its own e is
// high) sampling. A stopped pixel wakes again if a neighbour's e rises.
// Pixel p always renders its samples 0, 1, …, N_p − 1, so its value is that
// of a fixed render at N_p spp with the same seed.
#include <cstdint>
#include <vector>

#include "renderer/film/sample_sums.h"

namespace prism::render {

class AdaptiveSampling {
 public:
  static constexpr double kDarkFloor = 0.05;
  static constexpr int kBatch = 8;       // samples per batch (see above)
  static constexpr int kMinBatches = 4;  // before: no estimate (32 samples)
  AdaptiveSampling(int width, int height, int films, double threshold, int min_spp, int max_spp);

  // Sample counts so far; per pixel × film × XYZ the exact Σ m_b² of the
  // complete batches and the open batch's running sum.
  std::vector<uint32_t>& counts() { return count_; }
  const std::vector<uint32_t>& counts() const { return count_; }
  SampleSum* squares(size_t pixel) { return &sq_[pixel * size_t(films_) * 3]; }
  double* carry(size_t pixel) { return &carry_[pixel * size_t(films_) * 3]; }
  bool active(size_t pixel) const { return active_[pixel] != 0; }
  size_t active_pixels() const { return active_count_; }

  // Recomputes every pixel's error and the active set from the XYZ sums
  // (pixel-major, film, XYZ: render_loop.cpp's layout).
  void update(const std::vector<SampleSum>& sums);
  // The last update's error of a pixel (the largest over films).
  float error(size_t pixel) const { return error_[pixel]; }

 private:
  int width_, height_, films_;
  double threshold_;
  uint32_t min_spp_, max_spp_;
  std::vector<uint32_t> count_;
  std::vector<SampleSum> sq_;
  std::vector<double> carry_;
  std::vector<float> error_;
  std::vector<uint8_t> active_;
  size_t active_count_;
};

}  // namespace prism::render
