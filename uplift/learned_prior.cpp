#include "uplift/learned_prior.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "uplift/colorimetry.h"
#include "uplift/moment_point_fit.h"

namespace prism {

LearnedPrior::LearnedPrior(const SpectrumToRgb& to_rgb, std::vector<GridSpectrum> spectra, std::vector<Vec3> rgb,
                           LearnedPriorOptions options)
    : to_rgb_(&to_rgb), options_(options), spectra_(std::move(spectra)), rgb_(std::move(rgb)) {
  options_.neighbours = std::max(1, options_.neighbours);
  for (const Vec3& v : rgb_) lab_.push_back(lab(v));
  correction_ = moment_fit_detail::least_norm_basis(to_rgb);
  const size_t k = spectra_.size();
  if (k < 4) return;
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

LearnedPrior::Prediction LearnedPrior::predict(const Vec3& t) const {
  Prediction out;
  if (spectra_.empty()) return out;
  const Vec3 lt = lab(t);
  const size_t n = spectra_.size(), k = std::min(n, size_t(options_.neighbours));
  std::vector<double> d(n);
  for (size_t j = 0; j < n; ++j)
    d[j] = std::sqrt((lt[0] - lab_[j][0]) * (lt[0] - lab_[j][0]) + (lt[1] - lab_[j][1]) * (lt[1] - lab_[j][1]) +
                     (lt[2] - lab_[j][2]) * (lt[2] - lab_[j][2]));
  std::vector<size_t> idx(n);
  std::iota(idx.begin(), idx.end(), size_t(0));
  // Ties go to the earlier constraint: the prediction does not depend on
  // the sort's implementation.
  std::partial_sort(idx.begin(), idx.begin() + std::ptrdiff_t(k), idx.end(),
                    [&](size_t a, size_t b) { return d[a] < d[b] || (d[a] == d[b] && a < b); });
  // Adaptive bandwidth: half the distance to the k-th neighbour (at least
  // 0.5 ΔE*ab, so that coincident colours do not divide by zero).
  const double h = std::max(0.5, 0.5 * d[idx[k - 1]]);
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
  for (int i = 0; i < kGridCount; ++i) out.spectrum[i] = std::clamp(acc[i] / wsum, 0.0, 1.0);
  correct_to(out.spectrum, t);
  const double r = d[idx[0]] / options_.reach;
  out.confidence = std::exp(-0.5 * r * r);
  return out;
}

}  // namespace prism
