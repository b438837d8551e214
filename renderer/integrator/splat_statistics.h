#pragma once
// Light tracing's part of a pixel under adaptive sampling (bdpt, t = 1;
// docs/adaptive-sampling.md, "Light tracing"). Every camera sample, in any
// pixel, starts one light subpath, and subpath i adds X_ij to pixel j (the
// sum of its splats there, most often 0). With N subpaths over the image's
// P pixels the unbiased estimate of pixel j's light-traced part is
//
//     S_j = (P / N) Σ_i X_ij,
//
// whatever pixels launched them (a fixed render: N = P · spp, S_j = Σ X / spp).
// The subpaths that land in one pixel come from all over the image, so
// they are independent draws of one distribution and
//
//     Var S_j = P² s_j² / N,   s_j² = (Σ X_ij² − (Σ X_ij)² / N) / (N − 1),
//
// from the exact sums of X and X² over every subpath (splat_film.h). It
// falls as 1/N: a pixel's own samples lower it no more than anyone else's.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "renderer/film/sample_sums.h"

namespace prism::render {

struct SplatStatistics {
  const std::vector<SampleSum>* xyz = nullptr;      // Σ_i X_ij, XYZ, pixel-major, then film
  const std::vector<SampleSum>* squares = nullptr;  // Σ_i X_ij², linear sRGB, likewise
  uint64_t subpaths = 0;                            // N
  size_t pixels = 0;                                // P
  size_t films = 1;                                 // compare's lanes

  bool any() const { return xyz != nullptr && subpaths > 0; }
  // Pixel p's S_p of film f in linear sRGB (m: XYZ → RGB, row-major) and
  // Var S_p per channel.
  void pixel(size_t p, size_t f, const double* m, double mean[3], double var[3]) const;
};

}  // namespace prism::render
