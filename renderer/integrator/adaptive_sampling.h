#pragma once
// Adaptive sampling (issue 30, docs/adaptive-sampling.md): how many samples
// each pixel renders in the next pass of the image loop.
//
// Goal. T is the image's relative RMSE to reach: the root mean square,
// over pixels and linear-sRGB R, G, B, of each pixel's standard error
// relative to max(its value, kDarkFloor × the channel's image mean) — the
// "per-pixel relative RMSE" bench/relative_rmse.cpp measures. For that
// error and a cost c_p per sample, the fewest-cost allocation is
// Neyman's (samples ∝ sqrt(v_p / c_p), v_p the pixel's relative variance
// per sample): a pixel that is clean early or costly gets fewer samples,
// but no pixel is sampled "until it is below T" (that equalises the error,
// which is optimal only when every pixel costs and varies alike).
//
// Error estimate. The hero wavelength is stratified over a pixel's samples
// (base/wavelength_sequence.h), so single samples' variance overstates the
// error of their mean. Batch means instead: samples B·b … B·b + B − 1
// (aligned) of a pixel, at batch sizes B = kBatch · 4^L (levels L = 0 …
// kLevels − 1: 8, 32, …, 2048) and pairs of samples (level −1). Per
// pixel, film, level and R, G, B the loop keeps Σ m_b² and Σ m_b of the complete batches (level 0 exactly,
// sample_sums.h fixed point; above in floats; m_b converted from XYZ to
// linear sRGB when the batch closes) and the open batch's running XYZ sum,
// summed in k order: the same for any pass split or thread count. The
// coarsest level L with nb ≥ kMinBatches complete batches gives
//   V_L = mean_c s_c² / nb / max(c̄, kDarkFloor · c̄_img)²,
//   s_c² = (Σ m_b² − (Σ m_b)²/nb) / (nb − 1),
// the relative variance of the pixel's mean if its batches were
// independent. They are not: the whole set is stratified more finely than
// any batch, and a directly seen sky (noise that is all wavelength) has a
// V_L nb² times its true one. So with the next finer level (level 0's:
// the pairs), r = V_{L−1} / V_L ∈ [1, 16] (1: independent samples; 16: a smooth stratified
// integrand, variance ∝ B⁻³) measures the rate, and V = V_L · r^(−log₄ nb)
// extrapolates it from the batch size to the pixel's count. The pixel's
// w_p = V · N / kBatch (its squared relative error is then w_p kBatch / N,
// the form the allocation extrapolates with); with several films
// (compare) the largest counts.
//
// Cost. c_p = the pixel's counted rays per sample − 1 + kMissCost (a
// sample whose camera ray misses costs kMissCost of a bounce: measured on
// DamagedHelmet, docs/measurements/adaptive-sampling.md): counted, not
// timed, so every decision is a function of the sums and the same for any
// thread count.
//
// Passes (plan()). First every pixel gets max(min_spp, kMinBatches ×
// kBatch) samples. Then each pass solves, by bisection on λ, the
// allocation n_p(λ) = clamp(λ · sqrt(w̃_p / c_p), N_p, max_spp) with
//   λ = min(λ_T: the predicted error mean_p w_p kBatch / n_p is T²,
//           λ_B: the pass costs at most kGrowth × the cost so far, and
//                what fits a time limit's budget),
// w̃_p / c_p = max(w_p / c_p, Σ w / Σ c over its 3×3 neighbourhood): a
// pixel next to noisy ones is sampled as if it were one of them (an
// isolated firefly's neighbours, which have not drawn theirs yet, are not
// starved; the neighbourhood's cost, not the pixel's, so a cheap pixel
// beside costly noisy ones is not oversampled). Pixel p
// always renders its samples 0, 1, …, N_p − 1, so its value is that of a
// fixed render at N_p spp with the same seed. Once the estimated error is
// at most T, the pixels whose own error is above kPixelCap · T get the
// samples that bring them to it (at most doubling their count per pass,
// within a time limit's budget): the image's RMSE is the target, but a
// noisy patch in a clean frame is what a viewer sees. The render ends when
// both hold or every pixel has max_spp.
//
// bdpt (set_splats): light tracing's part of a pixel has a variance
// vs_p that falls as 1 / (every pixel's samples), not with N_p. It adds to
// the pixel's error; the predicted error adds mean_p vs_p · N_now / N(λ);
// s_p² gets u / c_p, u = vs̄ · n̄ / kBatch (a variance all pixels share);
// the kPixelCap rule looks at the camera part only (w_p), the part a
// pixel's own samples lower (docs/adaptive-sampling.md, "Light tracing").
#include <cmath>
#include <cstdint>
#include <vector>

#include "renderer/film/sample_sums.h"
#include "renderer/integrator/splat_statistics.h"

namespace prism::render {

class AdaptiveSampling {
 public:
  static constexpr double kDarkFloor = 0.05;
  static constexpr int kBatch = 8;          // samples per batch (see above)
  static constexpr int kMinBatches = 4;     // before: no estimate (32 samples)
  static constexpr double kMissCost = 0.2;  // a camera-ray miss, in bounces
  static constexpr double kGrowth = 1.0;    // a pass adds at most this × the cost so far
  // No pixel ends noisier than kPixelCap × T (unless at max_spp): the image
  // target alone would leave a costly dark patch visibly grainy (plan()).
  static constexpr double kPixelCap = 3.0;
  // Coarser batches: levels 1 … kLevels − 1 of kBatch · 4^L samples
  // (32, 128, 512, 2048), float sums (estimates only); level −1, pairs of
  // samples (kBatch / 4), is coarse()[kLevels − 1].
  static constexpr int kLevels = 5;
  struct Coarse {
    float sq[3], sum[3], carry[3];  // Σ m_b² and Σ m_b (RGB), the open batch's XYZ sum
  };
  AdaptiveSampling(int width, int height, int films, double threshold, int min_spp, int max_spp);

  // Sample counts so far; per pixel × film × RGB the exact Σ m_b² of the
  // complete batches; per pixel × film × XYZ the open batch's running sum;
  // per pixel the rays its samples traced.
  std::vector<uint32_t>& counts() { return count_; }
  const std::vector<uint32_t>& counts() const { return count_; }
  SampleSum* squares(size_t pixel) { return &sq_[pixel * size_t(films_) * 3]; }
  double* carry(size_t pixel) { return &carry_[pixel * size_t(films_) * 3]; }
  uint64_t& rays(size_t pixel) { return rays_[pixel]; }
  // Per pixel × film: levels 1 … kLevels − 1, then level −1.
  Coarse* coarse(size_t pixel) { return &coarse_[pixel * size_t(films_) * kLevels]; }
  // XYZ → linear sRGB (D65), row-major: the batch means' colour space.
  const double* xyz_to_rgb() const { return m_; }

  // Decides the next pass from the XYZ sums (pixel-major, film, XYZ:
  // render_loop.cpp's layout): each pixel's samples to add (add(p), a
  // multiple of kBatch unless capped by max_spp). `budget` caps the pass's
  // cost in cost units (a time limit: seconds left / seconds per unit; the
  // first pass ignores it). Returns the most samples any pixel adds; 0:
  // done (converged(), or every pixel at max_spp, or out of budget).
  // timed: a time limit holds, so the first pass (no speed known yet)
  // renders one batch, and the rest of the first samples what fits.
  int plan(const std::vector<SampleSum>& sums, double budget, bool timed = false);
  uint32_t add(size_t pixel) const { return add_[pixel]; }
  double planned_cost() const { return planned_cost_; }  // Σ add_p c_p of the pass
  // Σ add_p c_p with the costs counted after the pass (a pixel's first
  // samples are planned at cost 1, before its rays are known): the loop's
  // seconds per cost unit for a time limit.
  double rendered_cost() const;
  double cost_per_sample(size_t pixel) const;
  bool converged() const { return converged_; }
  // The last plan returned 0 only because the budget held no more.
  bool out_of_budget() const { return out_of_budget_; }
  // The last plan's estimated relative standard error of a pixel (RMS over
  // R, G, B; the largest over films; infinite before kMinBatches batches)
  // and of the image (RMS over pixels, the quantity T bounds).
  float error(size_t pixel) const { return error_[pixel]; }
  double image_error() const { return image_error_; }
  // Recomputes error() and image_error() (plan() does it first).
  void estimate(const std::vector<SampleSum>& sums);

  // bdpt: light tracing's part of each pixel of every film, kept apart from
  // `sums` (the camera samples' own; the same layout): its exact Σ X (XYZ)
  // and Σ X² (linear sRGB) per pixel and film over every light subpath, one
  // per sample counted; with several films the largest relative variance counts
  // (splat_statistics.h). Its mean adds to the pixel's, its variance
  // (falling as 1 / Σ counts, not with the pixel's own count) to the
  // pixel's error; the allocation and the predicted error take both
  // (docs/adaptive-sampling.md, "Light tracing").
  void set_splats(const std::vector<SampleSum>* xyz, const std::vector<SampleSum>* squares) {
    splat_xyz_ = xyz, splat_sq_ = squares;
  }
  SplatStatistics splats() const;
  // The last estimate's light-traced part of a pixel's squared relative error.
  double splat_error2(size_t pixel) const { return vs_.empty() ? 0.0 : vs_[pixel]; }

 private:
  int width_, height_, films_;
  double threshold_;
  uint32_t min_spp_, max_spp_;
  double m_[9];
  std::vector<uint32_t> count_, add_;
  std::vector<SampleSum> sq_;
  std::vector<double> carry_;
  std::vector<uint64_t> rays_;
  std::vector<Coarse> coarse_;
  std::vector<double> w_;  // per batch relative variance (NaN: no estimate)
  const std::vector<SampleSum>* splat_xyz_ = nullptr;
  const std::vector<SampleSum>* splat_sq_ = nullptr;
  std::vector<double> vs_;  // light tracing's relative variance of the pixel's mean (splats only)
  std::vector<float> error_;
  double image_error_ = INFINITY, planned_cost_ = 0;
  bool converged_ = false, out_of_budget_ = false;
};

}  // namespace prism::render
