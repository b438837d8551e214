#include "uplift/learned_basis.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/error.h"
#include "uplift/colorimetry.h"
#include "uplift/moments.h"

namespace prism {

float half_to_float(uint16_t h) {
  // Exact for every finite binary16 (subnormals included): the magnitude
  // bits shifted into a float's place are off by 2^112 in the exponent.
  const uint32_t x = uint32_t(h & 0x7FFFu) << 13;
  float f;
  std::memcpy(&f, &x, sizeof f);
  f *= 0x1p112f;
  return (h & 0x8000u) ? -f : f;
}

uint16_t float_to_half(double v) {
  const uint16_t sign = std::signbit(v) ? 0x8000u : 0u;
  const double a = std::fabs(v);
  if (!(a < 65520.0)) return sign | 0x7BFFu;  // saturate at 65504 (NaN too)
  if (a < 0x1p-14) return uint16_t(sign | uint16_t(std::nearbyint(a * 0x1p24)));  // subnormal (1024 = the smallest normal)
  int e;
  const double f = std::frexp(a, &e);  // a = f 2^e, f in [0.5, 1)
  double m = std::nearbyint((2 * f - 1) * 1024);
  int exponent = e + 14;
  if (m == 1024) {
    m = 0;
    ++exponent;
  }
  if (exponent >= 31) return sign | 0x7BFFu;
  return uint16_t(sign | uint16_t(exponent << 10) | uint16_t(m));
}

namespace {

// binary16 of v for coefficient k. h_6's lowest bit carries the lookup's
// flag (uplift/moment_cube.h, DensePoint), so h_6 is rounded to an even
// pattern: the nearer of the two neighbours of an odd one.
uint16_t quantise(int k, double v) {
  uint16_t h = float_to_half(v);
  if (k == 6 && (h & 1u)) {
    const uint16_t lo = uint16_t(h - 1), hi = uint16_t(h + 1);
    const bool hi_ok = (hi & 0x7C00u) != 0x7C00u;  // still finite
    h = hi_ok && std::abs(half_to_float(hi) - v) < std::abs(half_to_float(lo) - v) ? hi : lo;
  }
  return h;
}

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

}  // namespace

LearnedBasis LearnedBasis::learn(const std::vector<GridSpectrum>& spectra, int res) {
  LearnedBasis b;
  Mat basis = Mat::Zero(kGridCount, kBasisSize);
  // T_0: flat, 1 / ((res − 1) 2^m) with (res − 1) 2^m <= 2048, so that
  // h_0 = i 2^m of the grey i / (res − 1) is an integer binary16 holds exactly.
  int m = 0;
  while ((res - 1) << (m + 1) <= 2048) ++m;
  const double t0 = 1.0 / double((res - 1) << m);
  basis.col(0).setConstant(t0);
  // Principal directions of the spectra without their flat parts.
  int cols = 1;
  if (!spectra.empty()) {
    Mat x(kGridCount, Eigen::Index(spectra.size()));
    for (size_t j = 0; j < spectra.size(); ++j) {
      const Eigen::Map<const Vec> s(spectra[j].data(), kGridCount);
      x.col(Eigen::Index(j)) = s.array() - s.mean();
    }
    const Eigen::SelfAdjointEigenSolver<Mat> eig(x * x.transpose());
    if (eig.info() == Eigen::Success) {
      const Vec& ev = eig.eigenvalues();  // ascending
      const double top = ev(kGridCount - 1);
      for (int k = 0; k < kBasisSize - 1 && top > 0; ++k) {
        const double lambda = ev(kGridCount - 1 - k);
        // Directions carrying less than 1e-10 of the largest one's energy
        // are numerical noise (a set spanned by fewer directions).
        if (!(lambda > 1e-10 * top)) break;
        basis.col(cols++) = eig.eigenvectors().col(kGridCount - 1 - k);
      }
    }
  }
  b.learned_ = cols - 1;
  // Cosines where the set spans fewer directions, orthogonalised (twice,
  // for rounding) against all columns so far.
  for (int j = 1; cols < kBasisSize && j < 64; ++j) {
    Vec c(kGridCount);
    for (int i = 0; i < kGridCount; ++i) c(i) = std::cos(j * phase_of(grid_lambda(i)));
    for (int pass = 0; pass < 2; ++pass)
      for (int q = 0; q < cols; ++q) {
        const Vec u = basis.col(q).normalized();
        c -= u.dot(c) * u;
      }
    if (c.norm() < 1e-6 * std::sqrt(double(kGridCount))) continue;
    basis.col(cols++) = c;
  }
  // Each direction scaled to a largest |value| of 1, its largest sample
  // positive (the sign of an eigenvector is arbitrary; this fixes it).
  for (int k = 1; k < kBasisSize; ++k) {
    Eigen::Index at;
    basis.col(k).cwiseAbs().maxCoeff(&at);
    const double peak = basis(at, k);
    if (peak != 0) basis.col(k) /= peak;
  }
  b.table_.resize(size_t(kGridCount) * kBasisSize);
  for (int i = 0; i < kGridCount; ++i)
    for (int k = 0; k < kBasisSize; ++k) b.table_[size_t(i) * kBasisSize + k] = float(basis(i, k));
  return b;
}

LearnedBasis LearnedBasis::from_table(std::vector<float> table, const std::string& source) {
  if (table.size() != size_t(kGridCount) * kBasisSize)
    throw Error(source + ": learned basis of " + std::to_string(table.size()) + " values (expected " +
                std::to_string(kGridCount * kBasisSize) + ")");
  for (float v : table)
    if (!std::isfinite(v) || std::abs(v) > 1e3f) throw Error(source + ": learned basis value out of range");
  LearnedBasis b;
  b.table_ = std::move(table);
  b.learned_ = -1;  // not recorded in the file
  return b;
}

GridSpectrum LearnedBasis::spectrum(const BasisCode& code) const {
  float h[kBasisSize];
  for (int k = 0; k < kBasisSize; ++k) h[k] = half_to_float(code[k]);
  GridSpectrum s;
  for (int i = 0; i < kGridCount; ++i) {
    const float* row = table_.data() + size_t(i) * kBasisSize;
    float v = 0;
    for (int k = 0; k < kBasisSize; ++k) v += h[k] * row[k];
    s[i] = std::clamp(double(v), 0.0, 1.0);
  }
  return s;
}

BasisCode LearnedBasis::flat(double v) const {
  BasisCode c{};
  c[0] = quantise(0, v / double(table_[0]));
  return c;
}

LearnedBasis::Result LearnedBasis::fit(const SpectrumToRgb& to_rgb, const Vec3& t, const GridSpectrum& aim,
                                       bool sequential_rounding) const {
  Result out;
  if (empty()) return out;
  constexpr int n = kBasisSize;
  Mat a(kGridCount, n);
  for (int i = 0; i < kGridCount; ++i)
    for (int k = 0; k < n; ++k) a(i, k) = table_[size_t(i) * n + k];
  Mat w(3, kGridCount);
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < kGridCount; ++i) w(c, i) = to_rgb.weights()[c][i];
  const Eigen::Map<const Vec> target_aim(aim.data(), kGridCount);
  // Samples held at a bound (the clamp): in[i] false, their value z[i].
  std::vector<char> in(kGridCount, 1);
  Vec z = Vec::Zero(kGridCount);
  // Normal equations over the free samples and the colour rows: H u = b,
  // G u = g (G: RGB of the free samples' part, g: t minus the held part).
  Mat h(n, n), g(3, n);
  Vec bvec(n), gvec(3);
  auto assemble = [&]() {
    Mat af = a;
    Vec held = z;
    for (int i = 0; i < kGridCount; ++i) {
      if (!in[i]) af.row(i).setZero();
      else held(i) = 0;
    }
    h = af.transpose() * af;
    h.diagonal().array() += 1e-12 * h.trace() / n;  // columns the free samples cannot tell apart
    bvec = af.transpose() * target_aim;
    g = w * af;
    gvec = Eigen::Map<const Vec>(t.data(), 3) - w * held;
  };
  // Minimise |A_R u_R − (aim − A_F q_F)|² over the free samples with the
  // colour exact (KKT; fewer than 3 unknowns left: the colour in least
  // squares). fixed[k]: coefficient k is rounded, its value in u.
  std::array<bool, n> fixed{};
  Vec u = Vec::Zero(n);
  auto solve = [&]() {
    std::vector<int> r;
    for (int k = 0; k < n; ++k)
      if (!fixed[k]) r.push_back(k);
    const int m = int(r.size());
    if (m == 0) return;
    Vec uf = u;
    for (int k : r) uf(k) = 0;
    const Vec rhs_h = bvec - h * uf, rhs_g = gvec - g * uf;
    Mat hr(m, m), gr(3, m);
    Vec br(m);
    for (int p = 0; p < m; ++p) {
      br(p) = rhs_h(r[p]);
      for (int q = 0; q < m; ++q) hr(p, q) = h(r[p], r[q]);
      for (int c = 0; c < 3; ++c) gr(c, p) = g(c, r[p]);
    }
    Vec x;
    if (m >= 3) {
      Mat kkt = Mat::Zero(m + 3, m + 3);
      kkt.topLeftCorner(m, m) = hr;
      kkt.topRightCorner(m, 3) = gr.transpose();
      kkt.bottomLeftCorner(3, m) = gr;
      Vec rhs(m + 3);
      rhs << br, rhs_g;
      x = kkt.fullPivLu().solve(rhs).head(m);
    } else {
      x = gr.colPivHouseholderQr().solve(rhs_g);
    }
    if (!x.allFinite()) return;
    for (int p = 0; p < m; ++p) u(r[p]) = x(p);
  };
  // The active set: a sample whose value the clamp would cut is held at
  // its bound, until the set no longer changes.
  for (int round = 0; round < 8; ++round) {
    assemble();
    solve();
    const Vec s = a * u;
    bool changed = false;
    for (int i = 0; i < kGridCount; ++i) {
      const bool inside = s(i) >= 0 && s(i) <= 1;
      if (bool(in[i]) != inside) changed = true;
      in[i] = inside;
      z(i) = std::clamp(s(i), 0.0, 1.0);
    }
    if (!changed) break;
  }
  assemble();
  if (!u.allFinite()) return out;
  if (sequential_rounding) {
    // Largest contribution first; the others are solved again after each.
    std::vector<double> peak(n);
    for (int k = 0; k < n; ++k) peak[k] = a.col(k).cwiseAbs().maxCoeff();
    for (int step = 0; step < n; ++step) {
      int best = -1;
      for (int k = 0; k < n; ++k)
        if (!fixed[k] && (best < 0 || std::abs(u(k)) * peak[k] > std::abs(u(best)) * peak[best])) best = k;
      out.code[best] = quantise(best, u(best));
      u(best) = half_to_float(out.code[best]);
      fixed[best] = true;
      solve();
    }
  } else {
    for (int k = 0; k < n; ++k) out.code[k] = quantise(k, u(k));
  }
  const Vec3& white = to_rgb.colorimeter().white();
  out.delta_e = ciede2000(xyz_to_lab(to_rgb.rgb_to_xyz(t), white), xyz_to_lab(to_rgb.colorimeter().xyz(spectrum(out.code)), white));
  out.ok = std::isfinite(out.delta_e);
  return out;
}

}  // namespace prism
