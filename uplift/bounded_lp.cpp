#include "uplift/bounded_lp.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace prism {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPivotTol = 1e-11;  // |w_i| below this never leaves the basis
constexpr int kRefactorEvery = 32;
constexpr int kDegenerateRun = 40;  // then Bland's rule until progress
}  // namespace

BoundedLp::BoundedLp(int m, int n, const double* A, const double* b, std::vector<double> lo, std::vector<double> hi)
    : m_(m), n_(n), A_(A, A + size_t(m) * size_t(n)), lo_(std::move(lo)), hi_(std::move(hi)) {
  if (m < 1 || m > kMaxRows || n < 1 || lo_.size() != size_t(n) || hi_.size() != size_t(n))
    throw Error("internal: BoundedLp: bad dimensions");
  for (int i = 0; i < m_; ++i) {
    double s = 0;
    for (int j = 0; j < n_; ++j) s = std::max(s, std::abs(A_[size_t(i) * n_ + j]));
    if (!(s > 0)) s = 1;
    for (int j = 0; j < n_; ++j) A_[size_t(i) * n_ + j] /= s;
    b_[i] = b[i] / s;
  }
  for (int j = 0; j < n_; ++j)
    if (!std::isfinite(lo_[j]) || !(hi_[j] >= lo_[j])) throw Error("internal: BoundedLp: bad bounds");
  lo_.resize(size_t(n_ + m_), 0.0);
  hi_.resize(size_t(n_ + m_), kInf);
  x_.assign(size_t(n_ + m_), 0.0);
  position_.assign(size_t(n_ + m_), -1);
}

double BoundedLp::column(int j, int row) const {
  if (j < n_) return A_[size_t(row) * n_ + j];
  return j - n_ == row ? art_sign_[row] : 0.0;
}

double BoundedLp::basic_lo(int i) const { return lo_[size_t(basis_[i])]; }
double BoundedLp::basic_hi(int i) const { return hi_[size_t(basis_[i])]; }

void BoundedLp::refactor() {
  // Gauss-Jordan with partial pivoting on [B | I].
  double a[kMaxRows][2 * kMaxRows];
  for (int r = 0; r < m_; ++r)
    for (int c = 0; c < m_; ++c) {
      a[r][c] = column(basis_[c], r);
      a[r][m_ + c] = r == c ? 1.0 : 0.0;
    }
  for (int c = 0; c < m_; ++c) {
    int p = c;
    for (int r = c + 1; r < m_; ++r)
      if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
    if (!(std::abs(a[p][c]) > 0)) throw Error("internal: BoundedLp: singular basis");
    if (p != c)
      for (int k = 0; k < 2 * m_; ++k) std::swap(a[p][k], a[c][k]);
    const double inv = 1.0 / a[c][c];
    for (int k = 0; k < 2 * m_; ++k) a[c][k] *= inv;
    for (int r = 0; r < m_; ++r) {
      if (r == c || a[r][c] == 0) continue;
      const double f = a[r][c];
      for (int k = 0; k < 2 * m_; ++k) a[r][k] -= f * a[c][k];
    }
  }
  // Row c of the reduced [I | B^-1] belongs to basis position c.
  for (int r = 0; r < m_; ++r)
    for (int c = 0; c < m_; ++c) binv_[r * m_ + c] = a[r][m_ + c];
  // x_B = B^-1 (b - N x_N).
  double rhs[kMaxRows];
  for (int r = 0; r < m_; ++r) rhs[r] = b_[r];
  for (int j = 0; j < n_ + m_; ++j) {
    if (position_[size_t(j)] >= 0 || x_[size_t(j)] == 0) continue;
    for (int r = 0; r < m_; ++r) rhs[r] -= column(j, r) * x_[size_t(j)];
  }
  for (int i = 0; i < m_; ++i) {
    double v = 0;
    for (int k = 0; k < m_; ++k) v += binv_[i * m_ + k] * rhs[k];
    x_[size_t(basis_[i])] = v;
  }
  since_refactor_ = 0;
}

bool BoundedLp::find_feasible() {
  for (int j = 0; j < n_; ++j) {
    x_[size_t(j)] = lo_[size_t(j)];
    position_[size_t(j)] = -1;
  }
  double resid[kMaxRows], scale = 1;
  for (int r = 0; r < m_; ++r) {
    double v = b_[r];
    for (int j = 0; j < n_; ++j) v -= A_[size_t(r) * n_ + j] * x_[size_t(j)];
    resid[r] = v;
    scale += std::abs(b_[r]);
  }
  for (int r = 0; r < m_; ++r) {
    art_sign_[r] = resid[r] >= 0 ? 1.0 : -1.0;
    basis_[r] = n_ + r;
    position_[size_t(n_ + r)] = r;
    x_[size_t(n_ + r)] = std::abs(resid[r]);
    lo_[size_t(n_ + r)] = 0;
    hi_[size_t(n_ + r)] = kInf;
  }
  artificials_fixed_ = false;
  refactor();
  std::vector<double> cost(size_t(n_ + m_), 0.0);
  for (int r = 0; r < m_; ++r) cost[size_t(n_ + r)] = -1.0;
  iterate(cost, 50 * (n_ + m_));
  double infeasibility = 0;
  for (int r = 0; r < m_; ++r) infeasibility += std::abs(x_[size_t(n_ + r)]);
  if (infeasibility > 1e-9 * scale) return false;
  // Artificials still in the basis (at 0, a redundant row) stay there fixed
  // at [0, 0]; the nonbasic ones are never priced again.
  for (int r = 0; r < m_; ++r) {
    hi_[size_t(n_ + r)] = 0;
    if (position_[size_t(n_ + r)] < 0) x_[size_t(n_ + r)] = 0;
  }
  artificials_fixed_ = true;
  refactor();
  return true;
}

bool BoundedLp::maximise(const double* c) {
  if (!artificials_fixed_) throw Error("internal: BoundedLp::maximise before find_feasible");
  std::vector<double> cost(c, c + n_);
  cost.resize(size_t(n_ + m_), 0.0);
  return iterate(cost, 50 * (n_ + m_));
}

double BoundedLp::objective(const double* c) const {
  double v = 0;
  for (int j = 0; j < n_; ++j) v += c[j] * x_[size_t(j)];
  return v;
}

bool BoundedLp::iterate(const std::vector<double>& cost, int max_iter) {
  double cmax = 0;
  for (double v : cost) cmax = std::max(cmax, std::abs(v));
  if (cmax == 0) return true;
  const double dtol = 1e-10 * cmax;
  int degenerate = 0;
  for (int it = 0; it < max_iter; ++it) {
    double pi[kMaxRows];
    for (int k = 0; k < m_; ++k) {
      double v = 0;
      for (int i = 0; i < m_; ++i) v += cost[size_t(basis_[i])] * binv_[i * m_ + k];
      pi[k] = v;
    }
    // One pricing pass. A bound flip leaves the basis, hence π and every
    // reduced cost, unchanged: each improving candidate whose whole flip
    // keeps the basics within their bounds is flipped at once (in index
    // order, deterministic), and only the blocked candidates compete to
    // enter the basis (Dantzig's largest |d|, or Bland's smallest index
    // after a run of degenerate pivots). A flip gains |d| (hi − lo) > 0, so
    // flips never cycle.
    const bool bland = degenerate > kDegenerateRun;
    int q = -1;
    double best = 0, dq = 0;
    const int priced = artificials_fixed_ ? n_ : n_ + m_;
    for (int j = 0; j < priced; ++j) {
      if (position_[size_t(j)] >= 0) continue;
      const double range = hi_[size_t(j)] - lo_[size_t(j)];
      if (!(range > 0)) continue;
      double d = cost[size_t(j)];
      if (j < n_) {
        for (int k = 0; k < m_; ++k) d -= pi[k] * A_[size_t(k) * n_ + j];
      } else {
        d -= pi[j - n_] * art_sign_[j - n_];
      }
      const bool at_lo = x_[size_t(j)] <= lo_[size_t(j)];
      if (!(at_lo ? d > dtol : d < -dtol)) continue;
      const double s = d > 0 ? 1.0 : -1.0;
      if (range != kInf) {
        double w[kMaxRows], aj[kMaxRows];
        for (int r = 0; r < m_; ++r) aj[r] = column(j, r);
        bool fits = true;
        for (int i = 0; i < m_ && fits; ++i) {
          double v = 0;
          for (int k = 0; k < m_; ++k) v += binv_[i * m_ + k] * aj[k];
          w[i] = v;
          const double xb = x_[size_t(basis_[i])] - s * range * v;
          fits = xb >= basic_lo(i) - 1e-12 && xb <= basic_hi(i) + 1e-12;
        }
        if (fits) {
          x_[size_t(j)] = s > 0 ? hi_[size_t(j)] : lo_[size_t(j)];
          for (int i = 0; i < m_; ++i) x_[size_t(basis_[i])] -= s * range * w[i];
          continue;
        }
      }
      if (bland ? q < 0 : std::abs(d) > best) {
        best = std::abs(d);
        q = j;
        dq = d;
      }
    }
    if (q < 0) return true;
    const double s = dq > 0 ? 1.0 : -1.0;
    double aq[kMaxRows], w[kMaxRows];
    for (int r = 0; r < m_; ++r) aq[r] = column(q, r);
    for (int i = 0; i < m_; ++i) {
      double v = 0;
      for (int k = 0; k < m_; ++k) v += binv_[i * m_ + k] * aq[k];
      w[i] = v;
    }
    // x_q moves by s t; basic i moves by -s t w_i.
    double t = hi_[size_t(q)] - lo_[size_t(q)];
    int leave = -1;
    bool leave_to_hi = false;
    for (int i = 0; i < m_; ++i) {
      const double delta = -s * w[i];
      if (std::abs(w[i]) < kPivotTol) continue;
      const double xb = x_[size_t(basis_[i])];
      double ti;
      bool to_hi;
      if (delta < 0) {
        ti = std::max(0.0, xb - basic_lo(i)) / -delta;
        to_hi = false;
      } else {
        const double h = basic_hi(i);
        if (h == kInf) continue;
        ti = std::max(0.0, h - xb) / delta;
        to_hi = true;
      }
      if (ti < t || (ti == t && leave >= 0 && std::abs(w[i]) > std::abs(w[leave]))) {
        t = ti;
        leave = i;
        leave_to_hi = to_hi;
      }
    }
    if (t == kInf) return false;
    degenerate = t <= 1e-14 ? degenerate + 1 : 0;
    ++pivots_;
    x_[size_t(q)] += s * t;
    for (int i = 0; i < m_; ++i) x_[size_t(basis_[i])] -= s * t * w[i];
    if (leave < 0) {
      // Bound flip: q goes from one bound to the other, the basis stays.
      x_[size_t(q)] = s > 0 ? hi_[size_t(q)] : lo_[size_t(q)];
      continue;
    }
    const int out = basis_[leave];
    x_[size_t(out)] = leave_to_hi ? hi_[size_t(out)] : lo_[size_t(out)];
    position_[size_t(out)] = -1;
    basis_[leave] = q;
    position_[size_t(q)] = leave;
    const double inv = 1.0 / w[leave];
    for (int k = 0; k < m_; ++k) binv_[leave * m_ + k] *= inv;
    for (int i = 0; i < m_; ++i) {
      if (i == leave || w[i] == 0) continue;
      for (int k = 0; k < m_; ++k) binv_[i * m_ + k] -= w[i] * binv_[leave * m_ + k];
    }
    if (++since_refactor_ >= kRefactorEvery) refactor();
  }
  throw Error("internal: BoundedLp: no convergence");
}

}  // namespace prism
