#include "renderer/integrator/adaptive_sampling.h"

#include <algorithm>
#include <cmath>

namespace prism::render {

AdaptiveSampling::AdaptiveSampling(int width, int height, int films, double threshold, int min_spp, int max_spp)
    : width_(width), height_(height), films_(films), threshold_(threshold), min_spp_(uint32_t(std::max(min_spp, 0))),
      max_spp_(uint32_t(max_spp)), count_(size_t(width) * size_t(height), 0),
      sq_(size_t(width) * size_t(height) * size_t(films) * 3, 0),
      carry_(size_t(width) * size_t(height) * size_t(films) * 3, 0.0), error_(size_t(width) * size_t(height), INFINITY),
      active_(size_t(width) * size_t(height), 1), active_count_(size_t(width) * size_t(height)) {}

void AdaptiveSampling::update(const std::vector<SampleSum>& sums) {
  const size_t pixels = count_.size(), n = size_t(films_);
  // The image's mean X, Y, Z per film, summed in pixel order (deterministic).
  std::vector<double> mean_img(n * 3, 0.0);
  for (size_t p = 0; p < pixels; ++p)
    if (count_[p] > 0)
      for (size_t i = 0; i < n * 3; ++i) mean_img[i] += from_fixed(sums[p * n * 3 + i]) / double(count_[p]);
  for (double& m : mean_img) m /= double(pixels);
  for (size_t p = 0; p < pixels; ++p) {
    const double N = count_[p], nb = double(count_[p] / uint32_t(kBatch));
    float e = nb < kMinBatches ? INFINITY : 0.0f;
    if (nb >= kMinBatches)
      for (size_t i = 0; i < n * 3; ++i) {
        if (!(mean_img[i] > 0)) continue;  // a black image: nothing to resolve
        const double total = from_fixed(sums[p * n * 3 + i]);
        const double s = (total - carry_[p * n * 3 + i]) / kBatch, q = from_fixed(sq_[p * n * 3 + i]);
        const double var = std::max(0.0, (q - s * s / nb) / (nb - 1));
        const double se = std::sqrt(var / nb);
        const double mean = std::max(total / N, kDarkFloor * mean_img[i]);
        e = std::max(e, float(se / mean));
      }
    error_[p] = e;
  }
  active_count_ = 0;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const size_t p = size_t(y) * size_t(width_) + size_t(x);
      bool on = count_[p] < max_spp_ && count_[p] < min_spp_;
      if (count_[p] < max_spp_ && !on)
        for (int dy = -1; dy <= 1 && !on; ++dy)
          for (int dx = -1; dx <= 1 && !on; ++dx) {
            const int qx = x + dx, qy = y + dy;
            if (qx < 0 || qy < 0 || qx >= width_ || qy >= height_) continue;
            on = !(error_[size_t(qy) * size_t(width_) + size_t(qx)] < threshold_);
          }
      active_[p] = on;
      active_count_ += on;
    }
}

}  // namespace prism::render
