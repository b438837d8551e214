#pragma once
// Adaptive sampling (issue 30, docs/adaptive-sampling.md): which pixels the
// next pass of the image loop renders.
//
// Error estimate. Per pixel and film the loop keeps, beside the exact sums
// of X, Y, Z, the exact sums of X², Y², Z² (sample_sums.h: fixed-point
// integers), so after N samples the standard error of the pixel's mean of
// each component c is
//   se_c = sqrt((Σc² − (Σc)²/N) / ((N − 1) N)),
// a deterministic function of integers (any thread count). The pixel's
// error is the largest relative standard error of its X, Y, Z,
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
  AdaptiveSampling(int width, int height, int films, double threshold, int min_spp, int max_spp);

  // Sample counts so far and the exact Σ X², Σ Y², Σ Z² per pixel × film.
  std::vector<uint32_t>& counts() { return count_; }
  const std::vector<uint32_t>& counts() const { return count_; }
  SampleSum* squares(size_t pixel) { return &sq_[pixel * size_t(films_) * 3]; }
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
  std::vector<float> error_;
  std::vector<uint8_t> active_;
  size_t active_count_;
};

}  // namespace prism::render
