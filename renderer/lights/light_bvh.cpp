#include "renderer/lights/light_bvh.h"

#include <emmintrin.h>

#include <algorithm>
#include <stdexcept>

#include "common/hot_text.h"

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

// The descent evaluates this four lanes at a time (lane_weights).
float CompactLightBounds::importance(const Vec3f& p, const Vec3f& n) const {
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
  std::vector<BuildNode> nodes;
  nodes.reserve(2 * (items.size() / kLeafLights + 1) * 2);
  order_.reserve(items.size());
  alias_.reserve(items.size());
  build(nodes, items, 0, items.size(), 0);
  if (nodes[0].child1 < 0)
    root_ = nodes[0];  // trail 0, depth 0
  else
    collapse(nodes, 0, 0, 0);
}

// Walker's alias table over the leaf's lights ∝ power (Vose's method, in
// double): slot k is chosen with probability phi_k / Σ phi, the share that
// sample() and pmf() report (the same float).
void LightBvh::build_alias(const BuildNode& leaf) {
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
}

int LightBvh::build(std::vector<BuildNode>& nodes, std::vector<Item>& items, size_t begin, size_t end, int depth) {
  const int index = int(nodes.size());
  nodes.emplace_back();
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
    BuildNode& leaf = nodes[size_t(index)];
    leaf.lb = CompactLightBounds(all);
    leaf.first = int32_t(order_.size());
    leaf.count = int32_t(end - begin);
    for (size_t i = begin; i < end; ++i) {
      order_.push_back(items[i].light);
      ref_[size_t(items[i].light)].leaf = leaf.first;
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
  build(nodes, items, begin, mid, depth + 1);
  const int right = build(nodes, items, mid, end, depth + 1);
  nodes[size_t(index)].child1 = right;
  nodes[size_t(index)].lb = CompactLightBounds(all);
  return index;
}

// The wide node of binary interior node `binary`: its two children, then
// while there are fewer than four lanes, the interior lane of most power
// replaced by its two children (the likeliest path gets shortest; a lopsided
// power split does not leave lanes empty).
int LightBvh::collapse(const std::vector<BuildNode>& nodes, size_t binary, uint64_t trail, int depth) {
  if (depth >= 32) throw std::length_error("LightBvh: too deep");
  const int index = int(wide_.size());
  wide_.emplace_back();
  size_t lane_node[4] = {binary + 1, size_t(nodes[binary].child1), 0, 0};
  int lanes = 2;
  while (lanes < 4) {
    int expand = -1;
    for (int k = 0; k < lanes; ++k)
      if (nodes[lane_node[k]].child1 >= 0 && (expand < 0 || nodes[lane_node[k]].lb.phi > nodes[lane_node[size_t(expand)]].lb.phi))
        expand = k;
    if (expand < 0) break;
    const size_t c = lane_node[expand];
    lane_node[expand] = c + 1;
    lane_node[lanes++] = size_t(nodes[c].child1);
  }
  for (int k = 0; k < 4; ++k) {
    WideNode& w = wide_[size_t(index)];
    if (k >= lanes) {
      // No child: power 0 and an emission spread no direction passes
      // (cos_e = 2), a finite d² floor: importance exactly 0.
      w.cx[k] = w.cy[k] = w.cz[k] = w.radius[k] = w.phi[k] = 0;
      w.wx[k] = w.wy[k] = 0, w.wz[k] = 1;
      w.d2_min[k] = 1, w.cos_o[k] = 1, w.sin_o[k] = 0, w.cos_e[k] = 2;
      w.two_sided[k] = 0;
      w.child[k] = kEmptyLane, w.first[k] = w.count[k] = 0;
      continue;
    }
    const BuildNode& c = nodes[lane_node[k]];
    const CompactLightBounds& b = c.lb;
    w.cx[k] = b.center.x, w.cy[k] = b.center.y, w.cz[k] = b.center.z;
    w.radius[k] = b.radius, w.d2_min[k] = b.d2_min, w.phi[k] = b.phi;
    w.wx[k] = b.w.x, w.wy[k] = b.w.y, w.wz[k] = b.w.z;
    w.cos_o[k] = b.cos_o, w.sin_o[k] = b.sin_o, w.cos_e[k] = b.cos_e;
    w.two_sided[k] = b.two_sided ? ~0u : 0u;
    const uint64_t lane_trail = trail | uint64_t(k) << (2 * depth);
    if (c.child1 < 0) {
      w.child[k] = kLeafLane, w.first[k] = c.first, w.count[k] = c.count;
      depth_ = std::max(depth_, depth + 1);
      for (int32_t s = c.first; s < c.first + c.count; ++s) ref_[size_t(order_[size_t(s)])].trail = lane_trail;
    } else {
      w.first[k] = w.count[k] = 0;
      const int child = collapse(nodes, lane_node[k], lane_trail, depth + 1);
      wide_[size_t(index)].child[k] = child;  // wide_ may have moved
    }
  }
  return index;
}

namespace {

// CompactLightBounds::importance_inline for the four lanes of a wide node,
// operation for operation (the same IEEE results per lane; SSE2 only).
inline __m128 ld(const float* x) { return _mm_load_ps(x); }
inline __m128 set1(float x) { return _mm_set1_ps(x); }
inline __m128 select(__m128 mask, __m128 a, __m128 b) { return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b)); }
inline __m128 safe_sqrt4(__m128 x) { return _mm_sqrt_ps(_mm_max_ps(x, _mm_setzero_ps())); }
// cos_sub_clamped / sin_sub_clamped above, per lane.
inline __m128 cos_sub4(__m128 sin_a, __m128 cos_a, __m128 sin_b, __m128 cos_b) {
  return select(_mm_cmpgt_ps(cos_a, cos_b), set1(1.0f),
                _mm_add_ps(_mm_mul_ps(cos_a, cos_b), _mm_mul_ps(sin_a, sin_b)));
}
inline __m128 sin_sub4(__m128 sin_a, __m128 cos_a, __m128 sin_b, __m128 cos_b) {
  return select(_mm_cmpgt_ps(cos_a, cos_b), _mm_setzero_ps(),
                _mm_sub_ps(_mm_mul_ps(sin_a, cos_b), _mm_mul_ps(cos_a, sin_b)));
}

}  // namespace

[[gnu::always_inline]] inline bool LightBvh::lane_weights(const WideNode& node, const Vec3f& p, const Vec3f& n,
                                                          float weight[4], float& sum) const {
  const __m128 zero = _mm_setzero_ps(), one = set1(1.0f);
  const __m128 dx = _mm_sub_ps(set1(p.x), ld(node.cx)), dy = _mm_sub_ps(set1(p.y), ld(node.cy)),
               dz = _mm_sub_ps(set1(p.z), ld(node.cz));
  const __m128 dc2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
  const __m128 inv_len = _mm_and_ps(_mm_cmpgt_ps(dc2, zero), _mm_div_ps(one, _mm_sqrt_ps(dc2)));
  const __m128 wix = _mm_mul_ps(dx, inv_len), wiy = _mm_mul_ps(dy, inv_len), wiz = _mm_mul_ps(dz, inv_len);
  __m128 cos_w = _mm_add_ps(_mm_add_ps(_mm_mul_ps(ld(node.wx), wix), _mm_mul_ps(ld(node.wy), wiy)),
                            _mm_mul_ps(ld(node.wz), wiz));
  const __m128 two_sided = _mm_castsi128_ps(_mm_load_si128(reinterpret_cast<const __m128i*>(node.two_sided)));
  cos_w = select(two_sided, _mm_andnot_ps(set1(-0.0f), cos_w), cos_w);
  const __m128 sin_w = safe_sqrt4(_mm_sub_ps(one, _mm_mul_ps(cos_w, cos_w)));
  const __m128 radius = ld(node.radius);
  const __m128 far = _mm_cmpgt_ps(dc2, _mm_mul_ps(radius, radius));
  const __m128 sin_b = _mm_and_ps(far, _mm_mul_ps(radius, inv_len));
  const __m128 cos_b = select(far, safe_sqrt4(_mm_sub_ps(one, _mm_mul_ps(sin_b, sin_b))), set1(-1.0f));
  const __m128 sin_o = ld(node.sin_o), cos_o = ld(node.cos_o);
  const __m128 cos_x = cos_sub4(sin_w, cos_w, sin_o, cos_o), sin_x = sin_sub4(sin_w, cos_w, sin_o, cos_o);
  const __m128 cos_p = cos_sub4(sin_x, cos_x, sin_b, cos_b);
  // φ / max(d², floor) as φ × a reciprocal taken beside the square roots
  // (a division less on the dependent chain).
  const __m128 phi_d2 = _mm_div_ps(ld(node.phi), _mm_max_ps(ld(node.d2_min), dc2));
  __m128 imp = _mm_mul_ps(phi_d2, cos_p);
  if (n.x != 0 || n.y != 0 || n.z != 0) {
    const __m128 cos_i = _mm_xor_ps(set1(-0.0f), _mm_add_ps(_mm_add_ps(_mm_mul_ps(wix, set1(n.x)), _mm_mul_ps(wiy, set1(n.y))),
                                                           _mm_mul_ps(wiz, set1(n.z))));
    const __m128 sin_i = safe_sqrt4(_mm_sub_ps(one, _mm_mul_ps(cos_i, cos_i)));
    imp = _mm_mul_ps(imp, _mm_max_ps(cos_sub4(sin_i, cos_i, sin_b, cos_b), zero));
  }
  imp = _mm_and_ps(_mm_cmpgt_ps(cos_p, ld(node.cos_e)), imp);  // cos_p <= cos_e: 0
  imp = _mm_max_ps(zero, imp);
  _mm_storeu_ps(weight, imp);
  sum = ((weight[0] + weight[1]) + weight[2]) + weight[3];
  if (sum > 0) return true;
  // A node the parent found important whose children all bound to 0 (the
  // bounds are not monotone): by power, so that the probabilities of all
  // lights still sum to 1. (At the root, the caller stops instead.)
  _mm_storeu_ps(weight, ld(node.phi));
  sum = ((weight[0] + weight[1]) + weight[2]) + weight[3];
  return false;
}

PRISM_HOT bool LightBvh::descend(const Vec3f& p, const Vec3f& n, float u, Descent& d) const {
  if (wide_.empty()) {
    // A root leaf (one light, or one cluster: a single area light) is
    // chosen without its importance (pmf() agrees): a light it bounds to 0
    // is then rejected by its own sample instead, for the cost of one
    // importance evaluation per sample saved in the most common scene.
    if (root_.count == 0) return false;
    d.first = root_.first, d.count = root_.count, d.prob = 1, d.u = u;
    return true;
  }
  size_t i = 0;
  float prob = 1;
  for (;;) {
    const WideNode& node = wide_[i];
    float w[4], sum;
    // No child of the root has importance: no light can reach (p, n).
    if (!lane_weights(node, p, n, w, sum) && i == 0) return false;
    // The lane whose interval of the running sum holds u × sum: the number
    // of partial sums at or below it (branch-free; a lane of weight 0 has an
    // empty interval and is never it). Rounding past the end keeps the last
    // lane that has a weight. Its probability is w / sum, as in pmf().
    const float target = u * sum;
    float c[4];
    c[0] = w[0], c[1] = c[0] + w[1], c[2] = c[1] + w[2], c[3] = c[2] + w[3];
    int k = int(c[0] <= target) + int(c[1] <= target) + int(c[2] <= target) + int(c[3] <= target);
    if (k == 4)
      for (k = 3; k > 0 && !(w[k] > 0);) --k;
    const float below = k > 0 ? c[k - 1] : 0.0f;
    u = std::min(std::max(0.0f, target - below) / w[k], 0x1.fffffep-1f);
    prob *= w[k] / sum;
    if (node.child[k] < 0) {
      d.first = node.first[k], d.count = node.count[k], d.prob = prob, d.u = u;
      return true;
    }
    i = size_t(node.child[k]);
  }
}

int LightBvh::choose(const Descent& d, float& pmf, int* slot) const {
  // Inside the leaf by power: the alias table (the same share as pmf()).
  const int s = alias_slot(d, [&](int i) { return std::pair(alias_[size_t(i)].q, alias_[size_t(i)].other); });
  const int light = order_[size_t(s)];
  pmf = d.prob * ref_[size_t(light)].share;
  if (slot) *slot = s;
  return light;
}

float LightBvh::pmf(const Vec3f& p, const Vec3f& n, int light) const {
  if (empty() || light < 0 || size_t(light) >= ref_.size() || ref_[size_t(light)].leaf < 0) return 0;
  const LightRef& ref = ref_[size_t(light)];
  if (wide_.empty()) return ref.share;
  size_t i = 0;
  float prob = 1;
  for (int depth = 0;; ++depth) {
    const WideNode& node = wide_[i];
    float w[4], sum;
    if (!lane_weights(node, p, n, w, sum) && i == 0) return 0;
    const int k = int(ref.trail >> (2 * depth) & 3);
    prob *= w[k] / sum;
    if (node.child[k] < 0) return prob * ref.share;
    i = size_t(node.child[k]);
  }
}

}  // namespace prism::render
