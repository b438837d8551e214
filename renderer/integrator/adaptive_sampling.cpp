#include "renderer/integrator/adaptive_sampling.h"

#include <algorithm>
#include <cmath>

#include "renderer/film/output_space.h"

namespace prism::render {

AdaptiveSampling::AdaptiveSampling(int width, int height, int films, double threshold, int min_spp, int max_spp)
    : width_(width), height_(height), films_(films), threshold_(threshold), min_spp_(uint32_t(std::max(min_spp, 0))),
      max_spp_(uint32_t(max_spp)), count_(size_t(width) * size_t(height), 0), add_(count_.size(), 0),
      sq_(count_.size() * size_t(films) * 3, 0), carry_(count_.size() * size_t(films) * 3, 0.0),
      rays_(count_.size(), 0), coarse_(count_.size() * size_t(films) * kLevels, Coarse{}), w_(count_.size(), NAN), error_(count_.size(), INFINITY) {
  const Mat3 m = output_space_matrix(output_space("srgb"), d65_white_xyz());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m_[r * 3 + c] = m[size_t(r)][size_t(c)];
}

double AdaptiveSampling::cost_per_sample(size_t p) const {
  if (count_[p] == 0) return 1.0;
  return std::max(double(rays_[p]) / double(count_[p]) - 1.0, 0.0) + kMissCost;
}

SplatStatistics AdaptiveSampling::splats() const {
  SplatStatistics st;
  if (!splat_xyz_) return st;
  st.xyz = splat_xyz_, st.squares = splat_sq_, st.pixels = count_.size(), st.films = size_t(films_);
  for (uint32_t c : count_) st.subpaths += c;
  return st;
}

double AdaptiveSampling::rendered_cost() const {
  double c = 0;
  for (size_t p = 0; p < count_.size(); ++p) c += add_[p] * cost_per_sample(p);
  return c;
}

void AdaptiveSampling::estimate(const std::vector<SampleSum>& sums) {
  const size_t pixels = count_.size(), n = size_t(films_);
  auto rgb = [&](const double* xyz, double* out) {
    for (int r = 0; r < 3; ++r) out[r] = m_[r * 3] * xyz[0] + m_[r * 3 + 1] * xyz[1] + m_[r * 3 + 2] * xyz[2];
  };
  // Light tracing's part: its mean and variance per pixel and film.
  const SplatStatistics st = splats();
  std::vector<double> splat_mean, splat_var;
  if (st.any()) {
    splat_mean.resize(pixels * n * 3), splat_var.resize(pixels * n * 3);
    for (size_t p = 0; p < pixels; ++p)
      for (size_t f = 0; f < n; ++f)
        st.pixel(p, f, m_, &splat_mean[(p * n + f) * 3], &splat_var[(p * n + f) * 3]);
    vs_.assign(pixels, 0.0);
  } else {
    vs_.clear();
  }
  // The image's mean R, G, B per film, summed in pixel order (deterministic).
  std::vector<double> mean_img(n * 3, 0.0);
  for (size_t p = 0; p < pixels; ++p)
    if (count_[p] > 0)
      for (size_t f = 0; f < n; ++f) {
        double xyz[3], c[3];
        for (int k = 0; k < 3; ++k) xyz[k] = from_fixed(sums[(p * n + f) * 3 + size_t(k)]) / double(count_[p]);
        rgb(xyz, c);
        for (int k = 0; k < 3; ++k)
          mean_img[f * 3 + size_t(k)] += (c[k] + (st.any() ? splat_mean[(p * n + f) * 3 + size_t(k)] : 0.0)) / double(pixels);
      }
  double total = 0;
  bool all = true;
  for (size_t p = 0; p < pixels; ++p) {
    const double N = count_[p], nb = double(count_[p] / uint32_t(kBatch));
    if (nb < kMinBatches) {
      w_[p] = NAN, error_[p] = INFINITY, all = false;
      continue;
    }
    // The coarsest level with kMinBatches complete batches (level 0: the
    // batches of 8, exact sums; above: Coarse).
    int level = 0;
    while (level + 1 < kLevels && count_[p] / (uint32_t(kBatch) << (2 * (level + 1))) >= uint32_t(kMinBatches)) ++level;
    double w = 0;
    for (size_t f = 0; f < n; ++f) {
      const size_t i = (p * n + f) * 3;
      double whole[3], closed[3], s[3], mean[3];
      for (int k = 0; k < 3; ++k) {
        const double t = from_fixed(sums[i + size_t(k)]);
        whole[k] = t / N;
        closed[k] = (t - carry_[i + size_t(k)]) / kBatch;  // Σ m_b in XYZ
      }
      rgb(closed, s);
      rgb(whole, mean);
      if (st.any())  // the pixel's value: camera part + light-traced part
        for (int k = 0; k < 3; ++k) mean[k] += splat_mean[i + size_t(k)];
      // Relative variance of the pixel's mean at a level: the variance of
      // its batch means over their number (batches taken as independent).
      auto relvar = [&](int l) {
        const Coarse* cl = l > 0 ? coarse(p) + f * kLevels + size_t(l - 1)
                                 : l < 0 ? coarse(p) + f * kLevels + size_t(kLevels - 1) : nullptr;
        const double b = l < 0 ? double(count_[p] / 2) : double(count_[p] / (uint32_t(kBatch) << (2 * l)));
        double r = 0;
        for (int k = 0; k < 3; ++k) {
          const double img = mean_img[f * 3 + size_t(k)];
          if (!(img > 0)) continue;  // a black channel: nothing to resolve
          const double q = cl ? double(cl->sq[k]) : from_fixed(sq_[i + size_t(k)]);
          const double m = cl ? double(cl->sum[k]) : s[k];
          const double var = std::max(0.0, (q - m * m / b) / (b - 1));
          const double den = std::max(mean[k], kDarkFloor * img);
          r += var / b / (den * den) / 3;
        }
        return r;
      };
      double v = relvar(level);
      if (v > 0) {
        // Stratification across batches: the mean of nb batches varies
        // less than nb independent ones would. From two levels, the
        // variance's rate V ∝ B^(1 − α) (α = 1 independent, 3 a smooth
        // stratified integrand); extrapolated from the level's batch size
        // to the whole count: × nb^(1 − α).
        // (level 0: from the pairs, level −1)
        const double ratio = std::clamp(relvar(level - 1) / v, 1.0, 16.0);
        const double nb_level = double(count_[p] / (uint32_t(kBatch) << (2 * level)));
        v *= std::pow(ratio, -std::log(nb_level) / std::log(4.0));
      }
      w = std::max(w, v * N / kBatch);  // per batch of kBatch, as the allocation takes it
      if (st.any()) {
        // Light tracing's relative variance, against the same denominators
        // (the largest of any film, as w).
        double vs = 0;
        for (int k = 0; k < 3; ++k) {
          const double img = mean_img[f * 3 + size_t(k)];
          if (!(img > 0)) continue;
          const double den = std::max(mean[k], kDarkFloor * img);
          vs += splat_var[i + size_t(k)] / (den * den) / 3;
        }
        vs_[p] = std::max(vs_[p], vs);
      }
    }
    w_[p] = w;
    const double e2 = w * kBatch / N + (vs_.empty() ? 0.0 : vs_[p]);
    error_[p] = float(std::sqrt(e2));
    total += e2;
  }
  image_error_ = all ? std::sqrt(total / double(pixels)) : INFINITY;
}

int AdaptiveSampling::plan(const std::vector<SampleSum>& sums, double budget, bool timed) {
  const size_t pixels = count_.size();
  std::fill(add_.begin(), add_.end(), 0u);
  planned_cost_ = 0;
  converged_ = out_of_budget_ = false;
  auto finish = [&] {
    uint32_t most = 0;
    for (size_t p = 0; p < pixels; ++p) most = std::max(most, add_[p]), planned_cost_ += add_[p] * cost_per_sample(p);
    out_of_budget_ = most == 0;  // otherwise some pixel would have got a batch
    return int(most);
  };
  // First every pixel gets its estimate (and min_spp), in one pass.
  const uint32_t first =
      std::min(max_spp_, (std::max(min_spp_, uint32_t(kMinBatches * kBatch)) + kBatch - 1) / kBatch * kBatch);
  bool fresh = true;
  uint32_t least = UINT32_MAX;
  for (uint32_t c : count_) fresh &= c == 0, least = std::min(least, c);
  if (least < first) {
    uint32_t step = first - least;
    // A time limit: one batch first (a bdpt pass of 32 spp can outlast a
    // short limit, and a pass cut between pixels leaves the rest black).
    if (fresh && timed) step = std::min(step, uint32_t(kBatch));
    if (!fresh && std::isfinite(budget)) {  // a time limit: the samples that fit (as a fixed render fills it)
      double per = 0;
      for (size_t p = 0; p < pixels; ++p)
        if (count_[p] < first) per += cost_per_sample(p);
      step = uint32_t(std::min(double(step), std::floor(std::max(budget, 0.0) / std::max(per, 1e-30))));
    }
    for (size_t p = 0; p < pixels; ++p)
      if (count_[p] < first) add_[p] = std::min(first - count_[p], step);
    return finish();
  }
  estimate(sums);
  if (least >= max_spp_) return 0;  // every pixel at max_spp
  if (image_error_ <= threshold_) {
    // The image is at T; now every pixel to kPixelCap · T (adaptive_sampling.h).
    const double cap2 = kPixelCap * kPixelCap * threshold_ * threshold_;
    double planned = 0;
    for (size_t p = 0; p < pixels; ++p) {
      if (count_[p] >= max_spp_ || !(w_[p] * kBatch / count_[p] > cap2)) continue;
      const double want = std::ceil(w_[p] / cap2) * kBatch;  // its error² is w kBatch / N
      const uint32_t to = uint32_t(std::min({double(max_spp_), want, 2.0 * count_[p]}));
      add_[p] = to > count_[p] ? to - count_[p] : 0;
      planned += add_[p] * cost_per_sample(p);
    }
    if (planned == 0) {
      converged_ = true;
      return 0;
    }
    if (std::isfinite(budget) && planned > budget) {  // a time limit: the share that fits, in whole batches
      const double f = std::max(budget, 0.0) / planned;
      for (size_t p = 0; p < pixels; ++p) add_[p] = uint32_t(std::floor(add_[p] * f / kBatch)) * kBatch;
    }
    return finish();
  }
  // Neyman allocation in batches: n_p(λ) = clamp(λ s_p, nb_p, nb_max).
  std::vector<double> s(pixels, 0.0), c(pixels), nb(pixels);
  const double nb_max = double(max_spp_) / kBatch;
  double cost_so_far = 0;
  // Light tracing (bdpt): the image's mean splat variance vs̄ falls as
  // N_now / N with the samples N of every pixel. For the allocation it is
  // a variance every pixel shares, in per-batch form u = vs̄ · n̄ / kBatch
  // (exact for uniform sampling), added to each pixel's own.
  double vs_mean = 0, u = 0, n_now = 0;
  for (size_t p = 0; p < pixels; ++p) n_now += count_[p], vs_mean += vs_.empty() ? 0.0 : vs_[p] / double(pixels);
  u = vs_mean * n_now / double(pixels) / kBatch;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const size_t p = size_t(y) * size_t(width_) + size_t(x);
      double sum = 0, sumc = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= width_ || qy >= height_) continue;
          sum += w_[size_t(qy) * size_t(width_) + size_t(qx)];
          sumc += cost_per_sample(size_t(qy) * size_t(width_) + size_t(qx)) * kBatch;
        }
      c[p] = cost_per_sample(p) * kBatch;
      nb[p] = double(count_[p]) / kBatch;
      cost_so_far += nb[p] * c[p];
      // The neighbourhood's variance per cost where it is the larger
      // (adaptive_sampling.h, "Passes").
      s[p] = std::sqrt(std::max(w_[p] / c[p], sum / sumc) + u / c[p]);
    }
  double lo = INFINITY, hi = 0;
  for (size_t p = 0; p < pixels; ++p)
    if (s[p] > 0 && nb[p] < nb_max) lo = std::min(lo, nb[p] / s[p]), hi = std::max(hi, nb_max / s[p]);
  if (!(hi > 0)) return 0;  // every noisy pixel is at max_spp
  auto n_of = [&](double l, size_t p) { return std::clamp(l * s[p], nb[p], std::max(nb[p], nb_max)); };
  auto error2 = [&](double l) {
    double e = 0, n_then = 0;
    for (size_t p = 0; p < pixels; ++p) e += w_[p] / n_of(l, p), n_then += n_of(l, p) * kBatch;
    return e / double(pixels) + (vs_mean > 0 ? vs_mean * n_now / n_then : 0.0);
  };
  auto cost = [&](double l) {
    double e = 0;
    for (size_t p = 0; p < pixels; ++p) e += (n_of(l, p) - nb[p]) * c[p];
    return e;
  };
  // Geometric bisection: the first λ in [lo, hi] where `done` holds
  // (monotone in λ), 48 halvings of the log range.
  auto solve = [&](auto done) {
    double a = lo, b = hi;
    if (done(a)) return a;
    if (!done(b)) return b;
    for (int i = 0; i < 48; ++i) {
      const double mid = std::sqrt(a * b);
      (done(mid) ? b : a) = mid;
    }
    return b;
  };
  const double target2 = threshold_ * threshold_;
  const double lambda_t = solve([&](double l) { return error2(l) <= target2; });
  const double allowed = std::min(kGrowth * cost_so_far, std::isfinite(budget) ? std::max(budget, 0.0) : INFINITY);
  // The largest λ whose cost fits: the last one where "cost exceeds" is false.
  const double lambda_b = cost(hi) <= allowed ? hi : solve([&](double l) { return cost(l) > allowed; });
  const double lambda = std::min(lambda_t, lambda_b);
  for (size_t p = 0; p < pixels; ++p) {
    const double want = std::ceil(n_of(lambda, p) - 1e-9) * kBatch;
    const uint32_t to = uint32_t(std::min(double(max_spp_), want));
    add_[p] = to > count_[p] ? to - count_[p] : 0;
  }
  return finish();
}

}  // namespace prism::render
