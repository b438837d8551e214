#include "renderer/light_bvh.h"

#include <algorithm>
#include <stdexcept>

namespace prism::render {

namespace {

inline float safe_sqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
inline float safe_acos(float x) { return std::acos(std::clamp(x, -1.0f, 1.0f)); }
// acos to within 7e-5 rad (Abramowitz & Stegun 4.4.45), plus that much: the
// cone unions of the build stay conservative and cost no libm call.
inline float fast_acos(float x) {
  x = std::clamp(x, -1.0f, 1.0f);
  const float a = std::abs(x);
  const float r = std::sqrt(1 - a) * (1.5707288f + a * (-0.2121144f + a * (0.0742610f - 0.0187293f * a)));
  return std::min(kPi, (x >= 0 ? r : kPi - r) + 7e-5f);
}

// cos(max(0, a − b)) and sin(max(0, a − b)) from the cosines and sines of
// angles a, b in [0, π].
inline float cos_sub_clamped(float sin_a, float cos_a, float sin_b, float cos_b) {
  return cos_a > cos_b ? 1.0f : cos_a * cos_b + sin_a * sin_b;
}
inline float sin_sub_clamped(float sin_a, float cos_a, float sin_b, float cos_b) {
  return cos_a > cos_b ? 0.0f : sin_a * cos_b - cos_a * sin_b;
}

// The orientation term of the build cost (pbrt-v4's M_Ω): the solid angle
// the cone of normals spreads its emission into.
float orientation_measure(const LightBounds& b) {
  const float theta_o = safe_acos(b.cos_theta_o), theta_e = safe_acos(b.cos_theta_e);
  const float theta_w = std::min(theta_o + theta_e, kPi);
  const float sin_o = safe_sqrt(1 - b.cos_theta_o * b.cos_theta_o);
  return 2 * kPi * (1 - b.cos_theta_o) +
         kPi / 2 * (2 * theta_w * sin_o - std::cos(theta_o - 2 * theta_w) - 2 * theta_o * sin_o + b.cos_theta_o);
}

float surface_area(const Bounds3f& b) {
  const Vec3f d = b.diagonal();
  return 2 * (d.x * d.y + d.y * d.z + d.z * d.x);
}

Vec3f centroid(const LightBounds& b) { return b.bounds.center(); }

}  // namespace

CompactLightBounds::CompactLightBounds(const LightBounds& b)
    : center(b.bounds.center()), phi(b.phi), w(b.w), cos_o(b.cos_theta_o), cos_e(b.cos_theta_e),
      two_sided(b.two_sided) {
  const Vec3f diag = b.bounds.diagonal();
  radius = length(diag) / 2;
  d2_min = radius;  // pbrt-v4: max(d², |diagonal| / 2) against d → 0 inside the bounds
  sin_o = safe_sqrt(1 - cos_o * cos_o);
}

// Inlined into the descent (importance_of below), so that the two
// children's evaluations (independent chains of square roots and a
// division) overlap.
[[gnu::always_inline]] inline float CompactLightBounds::importance_inline(const Vec3f& p, const Vec3f& n) const {
  const Vec3f d = p - center;  // from the lights to the receiver
  const float dc2 = dot(d, d);
  const float inv_len = dc2 > 0 ? 1.0f / std::sqrt(dc2) : 0.0f;
  const Vec3f wi = d * inv_len;
  float cos_w = dot(w, wi);
  if (two_sided) cos_w = std::abs(cos_w);
  const float sin_w = safe_sqrt(1 - cos_w * cos_w);
  // Half angle θ_b of the cone from p holding the bounds' sphere.
  float cos_b = -1, sin_b = 0;
  if (dc2 > radius * radius) {
    sin_b = radius * inv_len;
    cos_b = safe_sqrt(1 - sin_b * sin_b);
  }
  // Smallest angle between an emitter normal and the direction to p,
  // θ' = max(0, θ_w − θ_o − θ_b).
  const float cos_x = cos_sub_clamped(sin_w, cos_w, sin_o, cos_o);
  const float sin_x = sin_sub_clamped(sin_w, cos_w, sin_o, cos_o);
  const float cos_p = cos_sub_clamped(sin_x, cos_x, sin_b, cos_b);
  if (cos_p <= cos_e) return 0;
  float imp = phi * cos_p / std::max(dc2, d2_min);
  if (n.x != 0 || n.y != 0 || n.z != 0) {
    // One-sided receiver: the smallest angle between n and a direction
    // into the bounds.
    const float cos_i = -dot(wi, n), sin_i = safe_sqrt(1 - cos_i * cos_i);
    imp *= std::max(0.0f, cos_sub_clamped(sin_i, cos_i, sin_b, cos_b));
  }
  return std::max(imp, 0.0f);
}

[[gnu::always_inline]] inline float importance_of(const CompactLightBounds& b, const Vec3f& p, const Vec3f& n) {
  return b.importance_inline(p, n);
}

float CompactLightBounds::importance(const Vec3f& p, const Vec3f& n) const { return importance_inline(p, n); }

float LightBounds::importance(const Vec3f& p, const Vec3f& n) const { return CompactLightBounds(*this).importance(p, n); }

LightBounds union_bounds(const LightBounds& a, const LightBounds& b) {
  if (!(a.phi > 0)) return b;
  if (!(b.phi > 0)) return a;
  LightBounds r;
  r.bounds = a.bounds;
  r.bounds.extend(b.bounds);
  r.phi = a.phi + b.phi;
  r.two_sided = a.two_sided || b.two_sided;
  r.cos_theta_e = std::min(a.cos_theta_e, b.cos_theta_e);
  // The smallest cone holding both cones of normals.
  const float theta_a = fast_acos(a.cos_theta_o), theta_b = fast_acos(b.cos_theta_o);
  const float theta_d = fast_acos(dot(a.w, b.w));
  if (std::min(theta_d + theta_b, kPi) <= theta_a) {
    r.w = a.w, r.cos_theta_o = a.cos_theta_o;
  } else if (std::min(theta_d + theta_a, kPi) <= theta_b) {
    r.w = b.w, r.cos_theta_o = b.cos_theta_o;
  } else {
    const float theta_o = (theta_a + theta_d + theta_b) / 2;
    const Vec3f axis = cross(a.w, b.w);
    if (theta_o >= kPi || !(dot(axis, axis) > 0)) {
      r.w = a.w, r.cos_theta_o = -1;  // the whole sphere
    } else {
      // Rotate a.w towards b.w by θ_o − θ_a (a.w ⟂ axis: Rodrigues).
      const float theta_r = theta_o - theta_a;
      const Vec3f k = normalize(axis);
      r.w = normalize(a.w * std::cos(theta_r) + cross(k, a.w) * std::sin(theta_r));
      r.cos_theta_o = std::cos(theta_o);
    }
  }
  return r;
}

LightBvh::LightBvh(const std::vector<LightBounds>& lights, const std::vector<int>& group) {
  std::vector<Item> items;
  ref_.assign(lights.size(), LightRef{});
  std::vector<int> group_size;
  for (size_t i = 0; i < lights.size(); ++i)
    if (lights[i].phi > 0 && std::isfinite(lights[i].phi)) {
      const int g = i < group.size() ? group[i] : -1;
      items.push_back({int(i), g, lights[i]});
      ref_[i].share = lights[i].phi;
      if (g >= 0) {
        if (size_t(g) >= group_size.size()) group_size.resize(size_t(g) + 1, 0);
        ++group_size[size_t(g)];
      }
    }
  if (items.empty()) return;
  capacity_.resize(group_size.size());
  for (size_t g = 0; g < group_size.size(); ++g)
    capacity_[g] = std::clamp(group_size[g] / kLeavesPerGroup, kLeafLights, kMaxLeafLights);
  nodes_.reserve(2 * (items.size() / kLeafLights + 1) * 2);
  order_.reserve(items.size());
  alias_.reserve(items.size());
  build(items, 0, items.size(), 0, 0);
}

// Walker's alias table over the leaf's lights ∝ power (Vose's method, in
// double): slot k is chosen with probability phi_k / Σ phi, the share that
// sample() and pmf() report (the same float).
void LightBvh::build_alias(const Node& leaf) {
  const size_t n = size_t(leaf.count), first = size_t(leaf.first);
  alias_.resize(first + n);
  double total = 0;
  for (size_t k = 0; k < n; ++k) total += double(ref_[size_t(order_[first + k])].share);
  std::vector<double> scaled(n);
  std::vector<int32_t> small, large;
  for (size_t k = 0; k < n; ++k) {
    scaled[k] = double(ref_[size_t(order_[first + k])].share) * double(n) / total;
    (scaled[k] < 1 ? small : large).push_back(int32_t(k));
  }
  for (size_t k = 0; k < n; ++k) alias_[first + k] = {1.0f, int32_t(first + k)};
  while (!small.empty() && !large.empty()) {
    const int32_t s = small.back(), l = large.back();
    small.pop_back();
    alias_[first + size_t(s)].q = float(scaled[size_t(s)]);
    alias_[first + size_t(s)].other = int32_t(first) + l;
    scaled[size_t(l)] -= 1 - scaled[size_t(s)];
    if (scaled[size_t(l)] < 1) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // What is left has probability 1 up to rounding: keeps itself (above).
  for (size_t k = 0; k < n; ++k) {
    LightRef& r = ref_[size_t(order_[first + k])];
    r.share = n == 1 ? 1.0f : float(double(r.share) / total);
  }
  for (size_t k = 0; k < n; ++k) {
    Alias& a = alias_[first + k];
    for (int c = 0; c < 2; ++c) {
      const int light = order_[c == 0 ? first + k : size_t(a.other)];
      a.light[c] = light;
      a.share[c] = ref_[size_t(light)].share;
    }
  }
}

int LightBvh::build(std::vector<Item>& items, size_t begin, size_t end, uint64_t trail, int depth) {
  const int index = int(nodes_.size());
  nodes_.emplace_back();
  depth_ = std::max(depth_, depth);
  LightBounds all;
  Bounds3f cb;
  bool one_group = items[begin].group >= 0;
  for (size_t i = begin; i < end; ++i) {
    cb.extend(centroid(items[i].lb));
    one_group = one_group && items[i].group == items[begin].group;
  }
  const bool leaf =
      end - begin == 1 || (one_group && end - begin <= size_t(capacity_[size_t(items[begin].group)]));
  const Vec3f cd = cb.diagonal();
  // The node's bounds: from the buckets below when they are built (one
  // union per light and level), else directly.
  if (leaf || !(cd.x > 0 || cd.y > 0 || cd.z > 0) || depth >= 40)
    for (size_t i = begin; i < end; ++i) all = union_bounds(all, items[i].lb);
  if (leaf) {
    Node& leaf = nodes_[size_t(index)];
    leaf.lb = CompactLightBounds(all);
    leaf.first = int32_t(order_.size());
    leaf.count = int32_t(end - begin);
    for (size_t i = begin; i < end; ++i) {
      order_.push_back(items[i].light);
      ref_[size_t(items[i].light)].trail = trail;
      ref_[size_t(items[i].light)].leaf = index;
    }
    // The leaf's power as the sum in double (the denominator of pmf()).
    double phi = 0;
    for (size_t i = begin; i < end; ++i) phi += double(items[i].lb.phi);
    leaf.lb.phi = float(phi);
    build_alias(leaf);
    return index;
  }
  const int axis = cd.x >= cd.y && cd.x >= cd.z ? 0 : (cd.y >= cd.z ? 1 : 2);
  size_t mid = begin + (end - begin) / 2;
  bool split = false;
  // pbrt-v4's cost: φ · M_Ω · surface area per side, 12 buckets along the
  // widest centroid axis (Kr is the same for every split of one axis).
  // Deep in degenerate sets the median split bounds the depth (trail: 64 bits).
  if (cd[axis] > 0 && depth < 40) {
    constexpr int kBuckets = 12;
    LightBounds bucket[kBuckets];
    auto bucket_of = [&](const LightBounds& b) {
      const int k = int(float(kBuckets) * (centroid(b)[axis] - cb.lo[axis]) / cd[axis]);
      return std::clamp(k, 0, kBuckets - 1);
    };
    for (size_t i = begin; i < end; ++i) {
      LightBounds& bk = bucket[bucket_of(items[i].lb)];
      bk = union_bounds(bk, items[i].lb);
    }
    for (const LightBounds& bk : bucket) all = union_bounds(all, bk);
    auto cost = [](const LightBounds& b) { return b.phi > 0 ? b.phi * orientation_measure(b) * surface_area(b.bounds) : 0.0f; };
    float best = INFINITY;
    int best_k = -1;
    for (int k = 0; k < kBuckets - 1; ++k) {
      LightBounds lo, hi;
      for (int j = 0; j <= k; ++j) lo = union_bounds(lo, bucket[j]);
      for (int j = k + 1; j < kBuckets; ++j) hi = union_bounds(hi, bucket[j]);
      if (!(lo.phi > 0) || !(hi.phi > 0)) continue;
      const float c = cost(lo) + cost(hi);
      if (c < best) best = c, best_k = k;
    }
    if (best_k >= 0) {
      auto it = std::partition(items.begin() + std::ptrdiff_t(begin), items.begin() + std::ptrdiff_t(end),
                               [&](const Item& e) { return bucket_of(e.lb) <= best_k; });
      const size_t m = size_t(it - items.begin());
      if (m > begin && m < end) mid = m, split = true;
    }
  }
  if (!split)
    std::nth_element(items.begin() + std::ptrdiff_t(begin), items.begin() + std::ptrdiff_t(mid),
                     items.begin() + std::ptrdiff_t(end),
                     [&](const Item& a, const Item& b) { return centroid(a.lb)[axis] < centroid(b.lb)[axis]; });
  if (depth >= 63) throw std::length_error("LightBvh: too deep");
  build(items, begin, mid, trail, depth + 1);
  const int right = build(items, mid, end, trail | (uint64_t(1) << depth), depth + 1);
  nodes_[size_t(index)].child1 = right;
  nodes_[size_t(index)].lb = CompactLightBounds(all);
  return index;
}

float LightBvh::child0_probability(size_t i, const Node& node, const Vec3f& p, const Vec3f& n) const {
  const float c0 = importance_of(nodes_[i + 1].lb, p, n), c1 = importance_of(nodes_[size_t(node.child1)].lb, p, n);
  if (c0 + c1 > 0) return c0 / (c0 + c1);
  // A node the parent found important whose children both bound to 0 (the
  // bounds are not monotone): by power, so that the probabilities of all
  // lights still sum to 1.
  const float f0 = nodes_[i + 1].lb.phi, f1 = nodes_[size_t(node.child1)].lb.phi;
  return f0 / (f0 + f1);
}

bool LightBvh::descend(const Vec3f& p, const Vec3f& n, float u, Descent& d) const {
  if (nodes_.empty()) return false;
  size_t i = 0;
  float prob = 1;
  for (;;) {
    const Node& node = nodes_[i];
    // A root leaf (one light, or one cluster: a single area light) is
    // chosen without its importance (pmf() agrees): a light it bounds to 0
    // is then rejected by its own sample instead, for the cost of one
    // importance evaluation per sample saved in the most common scene.
    if (node.child1 < 0) {
      d.first = node.first, d.count = node.count, d.prob = prob, d.u = u;
      return true;
    }
    const float p0 = child0_probability(i, node, p, n);
    if (u < p0) {
      u = std::min(u / p0, 0x1.fffffep-1f);
      prob *= p0;
      i = i + 1;
    } else {
      u = std::min((u - p0) / (1 - p0), 0x1.fffffep-1f);
      prob *= 1 - p0;
      i = size_t(node.child1);
    }
  }
}

int LightBvh::choose(const Descent& d, float& pmf, int* slot) const {
  // Inside the leaf by power: the alias table (the same share as pmf()).
  const float x = d.u * float(d.count);
  const int k = std::min(int(x), d.count - 1);
  const Alias& a = alias_[size_t(d.first + k)];
  const int c = x - float(k) < a.q ? 0 : 1;
  pmf = d.prob * a.share[c];
  if (slot) *slot = c == 0 ? d.first + k : a.other;
  return a.light[c];
}

float LightBvh::pmf(const Vec3f& p, const Vec3f& n, int light) const {
  if (nodes_.empty() || light < 0 || size_t(light) >= ref_.size() || ref_[size_t(light)].leaf < 0) return 0;
  const LightRef& ref = ref_[size_t(light)];
  size_t i = 0;
  float prob = 1;
  for (int depth = 0;; ++depth) {
    const Node& node = nodes_[i];
    if (node.child1 < 0) return prob * ref.share;
    const float p0 = child0_probability(i, node, p, n);
    if (ref.trail >> depth & 1) {
      prob *= 1 - p0;
      i = size_t(node.child1);
    } else {
      prob *= p0;
      i = i + 1;
    }
  }
}

}  // namespace prism::render
