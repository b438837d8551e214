#pragma once
// Spatial many-light selection: a BVH over light bounds (pbrt-v4's
// BVHLightSampler, after Conty Estevez & Kulla 2018). Every node bounds its
// lights' positions, total power φ and emission directions (a cone of
// normals w, θ_o, plus the spread θ_e of emission around them); a shading
// point descends from the root choosing each child with probability ∝ its
// importance — φ / d² times the bounds of the emitter's and the receiver's
// cosines — so near, bright, facing lights are chosen often and lights
// behind a surface or facing away never. The pmf of a given light is the
// product of the choices along its path (a trail per light), so MIS of
// BSDF-sampled hits evaluates exactly the probability the sampler used.
//
// The tree is built binary with pbrt-v4's splits and then collapsed to
// four children per node (their bounds one per SSE lane): a node's four
// importances cost about one scalar evaluation, over half the levels. A
// child is chosen with probability importance / the sum of the four, so
// the pmfs differ from the binary tree's but are as exact.
//
// Receiver cosine: one-sided, about the normal n passed in (the integrator
// passes the geometric normal on the viewer's side and only uses light
// above it); n = 0 drops the receiver term (for points that also transmit).
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "renderer/base/math.h"

namespace prism::render {

struct LightBounds {
  Bounds3f bounds;
  float phi = 0;                   // power (any consistent unit)
  Vec3f w{0, 0, 1};                // cone axis of the emitters' normals
  float cos_theta_o = 1;           // half angle of the cone of normals
  float cos_theta_e = 0;           // emission spread around a normal (π/2: cos = 0)
  bool two_sided = false;
  // Conservative importance for a receiver at p with normal n (0: none).
  float importance(const Vec3f& p, const Vec3f& n) const;
};

LightBounds union_bounds(const LightBounds& a, const LightBounds& b);

// What importance() needs of a LightBounds, precomputed (a node is 64 bytes).
struct CompactLightBounds {
  Vec3f center;
  float radius = 0;   // of the bounding sphere of the bounds
  float d2_min = 0;   // pbrt-v4's floor of d² (half the diagonal's length)
  float phi = 0;
  Vec3f w;
  float cos_o = 1, sin_o = 0, cos_e = 0;
  bool two_sided = false;
  CompactLightBounds() = default;
  explicit CompactLightBounds(const LightBounds& b);
  float importance(const Vec3f& p, const Vec3f& n) const;
};

class LightBvh {
 public:
  // Leaves hold lights of one group (e.g. the triangles of one emissive
  // primitive), chosen inside the leaf by power with an alias table: up to
  // kLeafLights, and for a large group up to 1/kLeavesPerGroup of it (at
  // most kMaxLeafLights). A mesh of 262144 triangles thus becomes ~64
  // clusters of ≤ 4096 instead of a tree 15 levels deep: its nodes stay in
  // cache and a sample costs a descent as short as for a mesh of a few
  // hundred triangles plus one alias lookup. 64 clusters resolve a mesh as
  // finely as 8-triangle leaves resolve a 480-triangle one
  // (docs/measurements/light-sampling.md, "leaf clusters with alias tables",
  // for the noise measured against 1024-triangle leaves).
  static constexpr int kLeafLights = 8;
  static constexpr int kLeavesPerGroup = 64;
  static constexpr int kMaxLeafLights = 4096;
  LightBvh() = default;
  // Light i of `lights` is index i; group[i] >= 0 lets lights of the same
  // group share a leaf (-1: a leaf of its own). Lights with phi <= 0 are
  // left out (pmf 0: BSDF sampling alone finds them, which keeps MIS
  // unbiased).
  LightBvh(const std::vector<LightBounds>& lights, const std::vector<int>& group);
  bool empty() const { return wide_.empty() && root_.count == 0; }
  // A light for a receiver at (p, n) with its probability; -1 if none
  // has importance. slot (optional): the light's position in leaf order
  // (order()), for callers that keep their light records in that order.
  int sample(const Vec3f& p, const Vec3f& n, float u, float& pmf, int* slot = nullptr) const {
    Descent d;
    return descend(p, n, u, d) ? choose(d, pmf, slot) : (pmf = 0, -1);
  }
  // sample() in two steps: the descent to a leaf, then the alias table
  // (choose(), or a caller's copy of it, alias()).
  struct Descent {
    int first = 0, count = 0;  // the leaf's slots
    float prob = 0, u = 0;     // probability of the leaf, u rescaled into it
  };
  bool descend(const Vec3f& p, const Vec3f& n, float u, Descent& d) const;
  int choose(const Descent& d, float& pmf, int* slot = nullptr) const;
  // Walker's choice inside the leaf of d: slot first + ⌊u·count⌋, kept when
  // the fraction of u·count is below its q, else its alias. q_other(slot)
  // gives a slot's (q, other) from wherever the caller keeps the table
  // (choose(): this tree's; LightSet: its own records).
  template <typename QOther>
  static int alias_slot(const Descent& d, QOther&& q_other) {
    const int s = alias_start(d);
    const std::pair<float, int32_t> e = q_other(s);
    return d.u * float(d.count) - float(s - d.first) < e.first ? s : e.second;
  }
  // The slot alias_slot() reads first (to prefetch its record).
  static int alias_start(const Descent& d) { return d.first + std::min(int(d.u * float(d.count)), d.count - 1); }
  // Slot s's entry of its leaf's alias table: keep s when the fraction of
  // u·count is below q, else take slot `other`; share: the probability of
  // s's light inside its leaf. For callers that keep their own per-slot
  // records (LightSet), so that one cache line serves the choice and the
  // light.
  struct AliasEntry {
    float q;
    int32_t other;
    float share;
  };
  AliasEntry alias(int slot) const {
    const Alias& a = alias_[size_t(slot)];
    return {a.q, a.other, ref_[size_t(order_[size_t(slot)])].share};
  }
  float pmf(const Vec3f& p, const Vec3f& n, int light) const;
  // Nodes of the 4-wide tree the descent walks.
  size_t node_count() const { return wide_.size(); }
  // Light indices in leaf order (the lights in the tree).
  const std::vector<int>& order() const { return order_; }
  // The deepest leaf (4-wide levels below the root), for the benchmarks.
  int depth() const { return depth_; }

 private:
  // The binary tree of the build (pbrt-v4's splits), collapsed into the
  // 4-wide tree below: the descent then evaluates four children's
  // importances at once (SSE, one lane each) on half as many levels.
  struct BuildNode {
    CompactLightBounds lb;
    int32_t child1 = -1;  // interior: second child (the first is the next node); leaf: -1
    int32_t first = 0;    // leaf: lights order_[first, first + count)
    int32_t count = 0;
  };
  // Four children's CompactLightBounds, one SSE lane each (4 cache lines).
  // child[k] >= 0: a node; kLeafLane: a leaf of slots [first, first +
  // count); kEmptyLane: no child (importance 0).
  static constexpr int32_t kLeafLane = -1, kEmptyLane = -2;
  struct alignas(64) WideNode {
    float cx[4], cy[4], cz[4], radius[4], d2_min[4], phi[4];
    float wx[4], wy[4], wz[4], cos_o[4], sin_o[4], cos_e[4];
    uint32_t two_sided[4];  // all bits set when two-sided
    int32_t child[4], first[4], count[4];
  };
  struct Item {
    int light, group;
    LightBounds lb;
  };
  // Per slot of order_: Walker's alias table of its leaf (the light and
  // its share are order_ and ref_'s; LightSet keeps its own copy of the
  // table beside its records, so this one serves sample() and alias()).
  struct Alias {
    float q = 1;        // keep this slot when the fraction of u·count is below q
    int32_t other = 0;  // else this slot (absolute)
  };
  // Per light: its path, leaf and share, for pmf().
  struct LightRef {
    uint64_t trail = 0;  // bits 2d, 2d+1: the lane its path takes at wide depth d
    int32_t leaf = -1;   // its leaf's first slot, -1 when not in the tree
    float share = 0;     // phi / the leaf's phi (1 alone in its leaf); build: phi
  };
  // The four lanes' importances (or, when all are 0, their powers) and
  // their sum; false when the importances are all 0.
  bool lane_weights(const WideNode& node, const Vec3f& p, const Vec3f& n, float weight[4], float& sum) const;
  int build(std::vector<BuildNode>& nodes, std::vector<Item>& items, size_t begin, size_t end, int depth);
  int collapse(const std::vector<BuildNode>& nodes, size_t binary, uint64_t trail, int depth);
  void build_alias(const BuildNode& leaf);
  std::vector<WideNode> wide_;    // root first (empty when the root is a leaf)
  BuildNode root_;                // the root when it is a leaf (count 0: no tree)
  std::vector<int> order_;        // light indices in leaf order
  std::vector<Alias> alias_;      // per slot
  std::vector<LightRef> ref_;     // per light
  std::vector<int> capacity_;     // per group: the most lights a leaf of it holds
  int depth_ = 0;
};

}  // namespace prism::render
