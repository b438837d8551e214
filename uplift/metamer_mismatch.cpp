#include "uplift/metamer_mismatch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "common/error.h"
#include "uplift/bounded_lp.h"

namespace prism {
namespace {

// The linear part of CIELAB relative to `white`: (116 y, 500 (x − y), 200 (y − z))
// with x = X / Xn, ... (the cube roots left out).
Mat3 linear_lab(const Vec3& white) {
  return {{{0, 116.0 / white[1], 0}, {500.0 / white[0], -500.0 / white[1], 0}, {0, 200.0 / white[1], -200.0 / white[2]}}};
}

}  // namespace

std::vector<Vec3> spiral_directions(int n) {
  if (n < 4) throw Error("mismatch: at least 4 directions are needed");
  std::vector<Vec3> d(static_cast<size_t>(n));
  double phi = 0;
  for (int k = 0; k < n; ++k) {
    const double h = -1.0 + 2.0 * k / (n - 1);
    const double theta = std::acos(std::clamp(h, -1.0, 1.0));
    if (k == 0 || k == n - 1) phi = 0;
    else phi = std::fmod(phi + 3.6 / std::sqrt(double(n) * (1.0 - h * h)), 2 * std::numbers::pi);
    d[size_t(k)] = {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
  }
  return d;
}

MetamerMismatch::MetamerMismatch(const Colorimeter& from, const Colorimeter& to, int directions, int knot_step)
    : from_(from), to_(to), dirs_(spiral_directions(directions)) {
  if (knot_step < 1 || (kGridCount - 1) % knot_step != 0)
    throw Error("mismatch: the knot step must divide " + std::to_string(kGridCount - 1) + " nm");
  knots_ = (kGridCount - 1) / knot_step + 1;
  // Hat function of knot k on the grid: 1 at the knot, linear to 0 at the
  // neighbouring knots; a reflectance Σ r_k hat_k has colour Σ r_k Φ(hat_k).
  from_w_.assign(3 * size_t(knots_), 0.0);
  to_w_.assign(3 * size_t(knots_), 0.0);
  for (int i = 0; i < kGridCount; ++i) {
    const int k0 = i / knot_step, off = i % knot_step;
    const double t = double(off) / knot_step;
    for (int c = 0; c < 3; ++c) {
      const double wf = from_.weights()[size_t(c)][size_t(i)], wt = to_.weights()[size_t(c)][size_t(i)];
      from_w_[size_t(c) * knots_ + k0] += (1 - t) * wf;
      to_w_[size_t(c) * knots_ + k0] += (1 - t) * wt;
      if (off) {
        from_w_[size_t(c) * knots_ + k0 + 1] += t * wf;
        to_w_[size_t(c) * knots_ + k0 + 1] += t * wt;
      }
    }
  }
  const Mat3 m = linear_lab(to_.white());
  for (const Vec3& u : dirs_) {
    // u · (M Φ r) = (Mᵀ u) · Φ r.
    const Vec3 g{m[0][0] * u[0] + m[1][0] * u[1] + m[2][0] * u[2], m[0][1] * u[0] + m[1][1] * u[1] + m[2][1] * u[2],
                 m[0][2] * u[0] + m[1][2] * u[1] + m[2][2] * u[2]};
    std::vector<double> c(static_cast<size_t>(knots_));
    for (int k = 0; k < knots_; ++k)
      c[size_t(k)] = g[0] * to_w_[size_t(k)] + g[1] * to_w_[size_t(knots_) + k] + g[2] * to_w_[2 * size_t(knots_) + k];
    costs_.push_back(std::move(c));
  }
}

Vec3 MetamerMismatch::to_xyz(const double* r) const {
  Vec3 v{0, 0, 0};
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < knots_; ++k) v[size_t(c)] += to_w_[size_t(c) * knots_ + k] * r[k];
  return v;
}

MismatchVolume MetamerMismatch::volume(const Vec3& x) const {
  MismatchVolume v;
  BoundedLp lp(3, knots_, from_w_.data(), x.data(), std::vector<double>(size_t(knots_), 0.0),
               std::vector<double>(size_t(knots_), 1.0));
  if (!lp.find_feasible()) return v;
  v.realisable = true;
  v.boundary.reserve(dirs_.size());
  Vec3 sum{0, 0, 0};
  for (const auto& c : costs_) {
    if (!lp.maximise(c.data())) throw Error("internal: mismatch LP unbounded");
    const Vec3 p = to_xyz(lp.x().data());
    v.boundary.push_back(p);
    for (int k = 0; k < 3; ++k) sum[size_t(k)] += p[size_t(k)];
  }
  for (int k = 0; k < 3; ++k) v.centre_xyz[size_t(k)] = sum[size_t(k)] / double(v.boundary.size());
  v.centre_lab = xyz_to_lab(v.centre_xyz, to_.white());
  for (const Vec3& p : v.boundary) v.extent_de00 = std::max(v.extent_de00, ciede2000(v.centre_lab, xyz_to_lab(p, to_.white())));
  return v;
}

double MetamerMismatch::ray_depth(const Vec3& x, const Vec3& centre, const Vec3& p) const {
  // Variables: r (one per knot, in [0, 1]) and t in [0, kMaxDepth].
  // Rows: Φ_from r = x;  Φ_to r − t (p − centre) = centre.
  const int n = knots_ + 1;
  std::vector<double> a(6 * size_t(n), 0.0);
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < knots_; ++k) {
      a[size_t(c) * n + k] = from_w_[size_t(c) * knots_ + k];
      a[size_t(3 + c) * n + k] = to_w_[size_t(c) * knots_ + k];
    }
  for (int c = 0; c < 3; ++c) a[size_t(3 + c) * n + knots_] = -(p[size_t(c)] - centre[size_t(c)]);
  const double b[6] = {x[0], x[1], x[2], centre[0], centre[1], centre[2]};
  std::vector<double> lo(size_t(n), 0.0), hi(size_t(n), 1.0);
  hi[size_t(knots_)] = kMaxDepth;
  BoundedLp lp(6, n, a.data(), b, lo, hi);
  if (!lp.find_feasible()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> c(size_t(n), 0.0);
  c[size_t(knots_)] = 1.0;
  lp.maximise(c.data());
  return lp.x()[size_t(knots_)];
}

bool MetamerMismatch::hull_contains(const std::vector<Vec3>& pts, const Vec3& p) {
  if (pts.empty()) return false;
  const int n = int(pts.size());
  std::vector<double> a(4 * size_t(n));
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < 3; ++k) a[size_t(k) * n + j] = pts[size_t(j)][size_t(k)];
    a[3 * size_t(n) + j] = 1.0;
  }
  const double b[4] = {p[0], p[1], p[2], 1.0};
  BoundedLp lp(4, n, a.data(), b, std::vector<double>(size_t(n), 0.0), std::vector<double>(size_t(n), 1.0));
  return lp.find_feasible();
}

Vec3 MetamerMismatch::hull_nearest(const std::vector<Vec3>& pts, const Vec3& p) {
  if (pts.empty()) throw Error("internal: hull_nearest of no points");
  // Variables: weights w (n, in [0, 1]), then s+ and s- (3 each, ≥ 0).
  // Rows: Σ w_k b_k + s+ − s− = p;  Σ w_k = 1.  Maximise −Σ (s+ + s−).
  const int n = int(pts.size()), cols = n + 6;
  std::vector<double> a(4 * size_t(cols), 0.0);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < 3; ++k) a[size_t(k) * cols + j] = pts[size_t(j)][size_t(k)];
    a[3 * size_t(cols) + j] = 1.0;
  }
  for (int k = 0; k < 3; ++k) {
    a[size_t(k) * cols + n + k] = 1.0;
    a[size_t(k) * cols + n + 3 + k] = -1.0;
  }
  const double b[4] = {p[0], p[1], p[2], 1.0};
  std::vector<double> lo(size_t(cols), 0.0), hi(size_t(cols), 1.0), c(size_t(cols), 0.0);
  for (int k = 0; k < 6; ++k) {
    hi[size_t(n + k)] = std::numeric_limits<double>::infinity();
    c[size_t(n + k)] = -1.0;
  }
  BoundedLp lp(4, cols, a.data(), b, lo, hi);
  if (!lp.find_feasible()) throw Error("internal: hull_nearest infeasible");
  lp.maximise(c.data());
  Vec3 q{0, 0, 0};
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < 3; ++k) q[size_t(k)] += lp.x()[size_t(j)] * pts[size_t(j)][size_t(k)];
  return q;
}

}  // namespace prism
