#pragma once
// A small dense linear program with box bounds, solved by the bounded-
// variable primal simplex method (Dantzig; the upper-bounding technique of
// Dantzig 1955 / Chvátal, "Linear Programming", ch. 8):
//
//   maximise c·x  subject to  A x = b,  lo_j ≤ x_j ≤ hi_j,
//
// with few rows (m ≤ kMaxRows) and many columns. Built for the metamer
// mismatch volume (uplift/metamer_mismatch.h): 3 or 6 colour constraints on
// a reflectance of 471 grid values in [0, 1]. The basis inverse is kept
// explicitly (m × m) and refactored every few pivots. Phase 1 adds one
// artificial per row; the constraints stay fixed after it, so `maximise` can
// be called for many objectives, each warm-started from the last optimal
// basis (consecutive directions of a spherical sampling need few pivots).
// Deterministic: Dantzig pricing with ties to the smaller index, Bland's
// rule after a run of degenerate pivots (no cycling).
#include <vector>

namespace prism {

class BoundedLp {
 public:
  static constexpr int kMaxRows = 8;
  // A: m rows of n values (row-major). Rows are scaled to unit max-norm
  // internally. Upper bounds may be +infinity, lower bounds must be finite.
  BoundedLp(int m, int n, const double* A, const double* b, std::vector<double> lo, std::vector<double> hi);

  // Phase 1. False when {A x = b, lo ≤ x ≤ hi} is empty (to a tolerance of
  // 1e-9 of the rows' scale).
  bool find_feasible();
  // Phase 2 for objective c (n values). Requires a successful
  // find_feasible(). Returns false if unbounded (never for finite bounds).
  bool maximise(const double* c);

  const std::vector<double>& x() const { return x_; }
  double objective(const double* c) const;
  int pivots() const { return pivots_; }  // total, for benchmarks

 private:
  bool iterate(const std::vector<double>& cost, int max_iter);
  void refactor();
  double basic_lo(int i) const;
  double basic_hi(int i) const;
  double column(int j, int row) const;  // j ≥ n: artificial

  int m_, n_;
  std::vector<double> A_;  // m × n, row-scaled
  double b_[kMaxRows]{};
  double art_sign_[kMaxRows]{};
  std::vector<double> lo_, hi_, x_;  // x_ has n + m entries (artificials last)
  bool artificials_fixed_ = false;   // after phase 1: artificials bounded by [0, 0]
  int basis_[kMaxRows]{};
  std::vector<int> position_;  // column -> its row in the basis, or -1
  double binv_[kMaxRows * kMaxRows]{};
  int since_refactor_ = 0;
  int pivots_ = 0;
};

}  // namespace prism
