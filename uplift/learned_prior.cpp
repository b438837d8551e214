#include "uplift/learned_prior.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>

#include <tbb/parallel_for.h>

#include "uplift/colorimetry.h"
#include "uplift/illuminant.h"
#include "uplift/moment_point_fit.h"

namespace prism {

LearnedPrior::LearnedPrior(const SpectrumToRgb& to_rgb, std::vector<GridSpectrum> spectra, std::vector<Vec3> rgb,
                           LearnedPriorOptions options, const Observer& observer, const RecalculationFn& recalc,
                           const StorageFn& store)
    : to_rgb_(&to_rgb), observer_(observer), options_(options), spectra_(std::move(spectra)), rgb_(std::move(rgb)) {
  for (const Vec3& v : rgb_) lab_.push_back(lab(v));
  correction_ = moment_fit_detail::least_norm_basis(to_rgb);
  const size_t k = spectra_.size();
  loo_de_ = loo_de_fixed_ = loo_reach_de_ = loo_recalc_de_ = std::numeric_limits<double>::quiet_NaN();
  // What leave-one-out chooses: the options left at 0 (it scores with the
  // linear model, so after it).
  const bool choose_k = options_.neighbours <= 0, choose_bandwidth = options_.bandwidth <= 0;
  if (choose_k) options_.neighbours = 8;
  if (choose_bandwidth) options_.bandwidth = 0.5;
  if (k >= 4) fit_linear_model();
  if ((choose_k || choose_bandwidth) && k >= 8) select_by_leave_one_out(choose_k, choose_bandwidth);
  // The reach after k and the bandwidth: it scores their prediction.
  if (options_.reach <= 0) {
    if (recalc && k >= 8) select_reach(recalc, store);
    else options_.reach = kDefaultReach;
  }
}

void LearnedPrior::select_reach(const RecalculationFn& recalc, const StorageFn& store) {
  const size_t n = spectra_.size();
  static const char* kScoreIlluminants[] = {"A", "FL2", "FL7", "FL11"};
  std::vector<Colorimeter> cms;
  for (const char* name : kScoreIlluminants) cms.emplace_back(illuminant(name), observer_);
  constexpr size_t kNr = std::size(kLooReaches);
  // The fill's cut-off (moment_fit.cpp): below it the point is the
  // recalculation's.
  constexpr double kMinConfidence = 0.05;
  std::vector<double> score(n * kNr, 0.0);  // own slots: a fixed-order sum below
  tbb::parallel_for(size_t(0), n, [&](size_t j) {
    std::vector<double> d;
    const std::vector<size_t> idx = nearest(lab_[j], size_t(options_.neighbours), j, d);
    const GridSpectrum pred = blend(rgb_[j], idx, d, options_.neighbours, options_.bandwidth);
    // The recalculation at j's colour, started from what its neighbours
    // predict (never from j itself).
    const GridSpectrum generic = recalc(rgb_[j], pred);
    std::vector<Vec3> truth;
    for (const Colorimeter& cm : cms) truth.push_back(xyz_to_lab(cm.xyz(spectra_[j]), cm.white()));
    for (size_t r = 0; r < kNr; ++r) {
      // What the fill would store: the confidence blend, back to the RGB.
      // Reach 0 stores the recalculation's own spectrum; every other reach
      // stores its aim (far: the recalculation's) through the storage.
      GridSpectrum s = generic;
      if (kLooReaches[r] > 0) {
        const double q = d[idx[0]] / kLooReaches[r], conf = std::exp(-0.5 * q * q);
        if (conf >= kMinConfidence) {
          for (int i = 0; i < kGridCount; ++i) s[i] = conf * pred[i] + (1 - conf) * generic[i];
          correct_to(s, rgb_[j]);
        }
        if (store) s = store(j, rgb_[j], s);
      }
      double de = 0;
      for (size_t c = 0; c < cms.size(); ++c) de += ciede2000(xyz_to_lab(cms[c].xyz(s), cms[c].white()), truth[c]);
      score[j * kNr + r] = de / double(cms.size());
    }
  });
  double best = std::numeric_limits<double>::infinity();
  for (size_t r = 0; r < kNr; ++r) {
    double mean = 0;
    for (size_t j = 0; j < n; ++j) mean += score[j * kNr + r];
    mean /= double(n);
    if (kLooReaches[r] == 0) loo_recalc_de_ = mean;
    if (mean < best) {
      best = mean;
      options_.reach = kLooReaches[r];
    }
  }
  loo_reach_de_ = best;
}

void LearnedPrior::fit_linear_model() {
  const size_t k = spectra_.size();
  const SpectrumToRgb& to_rgb = *to_rgb_;
  // The linear model: the first three principal components of the set.
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(kGridCount);
  for (const GridSpectrum& s : spectra_) mean += Eigen::Map<const Eigen::VectorXd>(s.data(), kGridCount);
  mean /= double(k);
  Eigen::MatrixXd centred(kGridCount, k);
  for (size_t j = 0; j < k; ++j)
    centred.col(Eigen::Index(j)) = Eigen::Map<const Eigen::VectorXd>(spectra_[j].data(), kGridCount) - mean;
  const Eigen::MatrixXd cov = centred * centred.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  if (eig.info() != Eigen::Success) return;
  const Eigen::MatrixXd p = eig.eigenvectors().rightCols(3);  // ascending order: the largest three
  Eigen::MatrixXd w(3, kGridCount);
  for (int a = 0; a < 3; ++a) w.row(a) = Eigen::Map<const Eigen::RowVectorXd>(to_rgb.weights()[a].data(), kGridCount);
  const Eigen::Matrix3d wp = w * p;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(wp);
  const auto& sv = svd.singularValues();
  // A set whose components cannot make three independent colours (e.g. all
  // greys) keeps the least-norm offset.
  if (!(sv(2) > 1e-6 * sv(0))) return;
  const Eigen::MatrixXd c = p * wp.inverse();
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < kGridCount; ++i) correction_[a][i] = c(i, a);
  linear_model_ = true;
}

Vec3 LearnedPrior::lab(const Vec3& rgb) const {
  return xyz_to_lab(to_rgb_->rgb_to_xyz(rgb), to_rgb_->colorimeter().white());
}

void LearnedPrior::correct_to(GridSpectrum& s, const Vec3& t) const {
  for (int round = 0; round < 3; ++round) {
    const Vec3 now = to_rgb_->rgb(s);
    const Vec3 d = {t[0] - now[0], t[1] - now[1], t[2] - now[2]};
    if (std::max({std::abs(d[0]), std::abs(d[1]), std::abs(d[2])}) < 1e-9) return;
    for (int i = 0; i < kGridCount; ++i)
      s[i] = std::clamp(s[i] + d[0] * correction_[0][i] + d[1] * correction_[1][i] + d[2] * correction_[2][i], 0.0,
                        1.0);
  }
}

std::vector<size_t> LearnedPrior::nearest(const Vec3& lt, size_t k, size_t exclude, std::vector<double>& d) const {
  const size_t n = spectra_.size();
  d.resize(n);
  for (size_t j = 0; j < n; ++j)
    d[j] = std::sqrt((lt[0] - lab_[j][0]) * (lt[0] - lab_[j][0]) + (lt[1] - lab_[j][1]) * (lt[1] - lab_[j][1]) +
                     (lt[2] - lab_[j][2]) * (lt[2] - lab_[j][2]));
  std::vector<size_t> idx;
  idx.reserve(n);
  for (size_t j = 0; j < n; ++j)
    if (j != exclude) idx.push_back(j);
  k = std::min(k, idx.size());
  // Ties go to the earlier constraint: the prediction does not depend on
  // the sort's implementation.
  std::partial_sort(idx.begin(), idx.begin() + std::ptrdiff_t(k), idx.end(),
                    [&](size_t a, size_t b) { return d[a] < d[b] || (d[a] == d[b] && a < b); });
  idx.resize(k);
  return idx;
}

GridSpectrum LearnedPrior::blend(const Vec3& t, const std::vector<size_t>& idx, const std::vector<double>& d, int kk,
                                 double bandwidth) const {
  const size_t k = std::min(idx.size(), size_t(kk));
  // Adaptive width: `bandwidth` times the distance to the k-th neighbour
  // (at least 0.5 ΔE*ab, so that coincident colours do not divide by zero).
  const double h = std::max(0.5, bandwidth * d[idx[k - 1]]);
  double wsum = 0;
  GridSpectrum acc{};
  for (size_t m = 0; m < k; ++m) {
    const size_t j = idx[m];
    const double w = std::exp(-0.5 * (d[j] / h) * (d[j] / h));
    const Vec3 dr = {t[0] - rgb_[j][0], t[1] - rgb_[j][1], t[2] - rgb_[j][2]};
    for (int i = 0; i < kGridCount; ++i)
      acc[i] += w * (spectra_[j][i] + dr[0] * correction_[0][i] + dr[1] * correction_[1][i] +
                     dr[2] * correction_[2][i]);
    wsum += w;
  }
  GridSpectrum out;
  for (int i = 0; i < kGridCount; ++i) out[i] = std::clamp(acc[i] / wsum, 0.0, 1.0);
  correct_to(out, t);
  return out;
}

void LearnedPrior::select_by_leave_one_out(bool choose_k, bool choose_bandwidth) {
  const size_t n = spectra_.size();
  static const char* kScoreIlluminants[] = {"A", "FL2", "FL7", "FL11"};
  std::vector<Colorimeter> cms;
  for (const char* name : kScoreIlluminants) cms.emplace_back(illuminant(name), observer_);
  std::vector<int> ks = {options_.neighbours};
  std::vector<double> bs = {options_.bandwidth};
  if (choose_k) ks.assign(std::begin(kLooNeighbours), std::end(kLooNeighbours));
  if (choose_bandwidth) bs.assign(std::begin(kLooBandwidths), std::end(kLooBandwidths));
  const size_t kNk = ks.size(), kNb = bs.size();
  // Per constraint and candidate pair, the mean ΔE00 (own slots: the sum
  // below is in a fixed order, whatever the threads).
  std::vector<double> score(n * kNk * kNb, 0.0);
  tbb::parallel_for(size_t(0), n, [&](size_t j) {
    std::vector<double> d;
    const std::vector<size_t> idx = nearest(lab_[j], size_t(*std::max_element(ks.begin(), ks.end())), j, d);
    std::vector<Vec3> truth;
    for (const Colorimeter& cm : cms) truth.push_back(xyz_to_lab(cm.xyz(spectra_[j]), cm.white()));
    for (size_t a = 0; a < kNk; ++a)
      for (size_t b = 0; b < kNb; ++b) {
        const GridSpectrum s = blend(rgb_[j], idx, d, ks[a], bs[b]);
        double de = 0;
        for (size_t c = 0; c < cms.size(); ++c) de += ciede2000(xyz_to_lab(cms[c].xyz(s), cms[c].white()), truth[c]);
        score[(j * kNk + a) * kNb + b] = de / double(cms.size());
      }
  });
  double best = std::numeric_limits<double>::infinity();
  for (size_t a = 0; a < kNk; ++a)
    for (size_t b = 0; b < kNb; ++b) {
      double mean = 0;
      for (size_t j = 0; j < n; ++j) mean += score[(j * kNk + a) * kNb + b];
      mean /= double(n);
      if (ks[a] == 8 && bs[b] == 0.5) loo_de_fixed_ = mean;
      if (mean < best) {
        best = mean;
        options_.neighbours = ks[a];
        options_.bandwidth = bs[b];
      }
    }
  loo_de_ = best;
}

LearnedPrior::Prediction LearnedPrior::predict(const Vec3& t) const {
  Prediction out;
  if (spectra_.empty()) return out;
  std::vector<double> d;
  const std::vector<size_t> idx = nearest(lab(t), size_t(options_.neighbours), size_t(-1), d);
  out.spectrum = blend(t, idx, d, options_.neighbours, options_.bandwidth);
  const double r = d[idx[0]] / options_.reach;
  out.confidence = options_.reach > 0 ? std::exp(-0.5 * r * r) : 0.0;
  return out;
}

}  // namespace prism
