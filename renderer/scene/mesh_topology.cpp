#include "renderer/scene/mesh_topology.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <unordered_map>
#include <utility>


namespace prism::render {

namespace {

struct Cell {
  int64_t x, y, z;
  bool operator==(const Cell& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
  size_t operator()(const Cell& c) const {
    return size_t(c.x) * 73856093u ^ size_t(c.y) * 19349663u ^ size_t(c.z) * 83492791u;
  }
};

// Welds positions closer than eps (a grid of eps cells, the 27 around a
// point searched): generated meshes repeat seam vertices with float
// rounding (sin 2π ≠ 0), exporters split them at UV seams.
class Welder {
 public:
  Welder(Vec3f origin, float eps) : origin_(origin), eps_(eps) {}
  uint32_t id(const Vec3f& p) {
    const Cell c{cell(p.x, origin_.x), cell(p.y, origin_.y), cell(p.z, origin_.z)};
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find({c.x + dx, c.y + dy, c.z + dz});
          if (it == cells_.end()) continue;
          for (uint32_t i : it->second) {
            const Vec3f d = points_[i] - p;
            if (std::abs(d.x) <= eps_ && std::abs(d.y) <= eps_ && std::abs(d.z) <= eps_) return i;
          }
        }
    const uint32_t i = uint32_t(points_.size());
    points_.push_back(p);
    cells_[c].push_back(i);
    return i;
  }

 private:
  // Cells counted from the bounds' corner (at most ~1e5 of them along an
  // axis); anything non-finite shares one cell (no out-of-range casts).
  int64_t cell(float v, float lo) const {
    const double q = (double(v) - double(lo)) / double(eps_);
    return std::isfinite(q) ? int64_t(std::clamp(std::floor(q), -2.0, 4e6)) : -4;
  }
  Vec3f origin_;
  float eps_;
  std::vector<Vec3f> points_;
  std::unordered_map<Cell, std::vector<uint32_t>, CellHash> cells_;
};

// The parts' bounds and the weld / flatness tolerance, 1e-5 of their
// largest extent; false when that is 0 or not finite.
bool tolerance(const std::vector<const MeshPrimitive*>& parts, Bounds3f& b, float& eps) {
  for (const MeshPrimitive* p : parts)
    for (const Vec3f& v : p->positions) b.extend(v);
  const Vec3f ext = b.hi - b.lo;
  const float size = std::max({ext.x, ext.y, ext.z});
  eps = 1e-5f * size;
  return eps > 0 && std::isfinite(size);
}

}  // namespace

bool closed_surface(const std::vector<const MeshPrimitive*>& parts) {
  Bounds3f b;
  float eps = 0;
  if (!tolerance(parts, b, eps)) return false;
  Welder welder(b.lo, eps);
  std::unordered_map<uint64_t, uint32_t> edges;
  for (const MeshPrimitive* p : parts) {
    std::vector<uint32_t> weld(p->positions.size());
    for (size_t i = 0; i < weld.size(); ++i) weld[i] = welder.id(p->positions[i]);
    for (size_t t = 0; t + 2 < p->indices.size(); t += 3) {
      const uint32_t v[3] = {weld[p->indices[t]], weld[p->indices[t + 1]], weld[p->indices[t + 2]]};
      if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;  // degenerate: no edges of its own
      for (int e = 0; e < 3; ++e) {
        const uint32_t a = std::min(v[e], v[(e + 1) % 3]), c = std::max(v[e], v[(e + 1) % 3]);
        ++edges[uint64_t(a) << 32 | c];
      }
    }
  }
  if (edges.empty()) return false;
  return std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second % 2 == 0; });
}

SelfShadow self_shadow(const std::vector<const MeshPrimitive*>& parts) {
  Bounds3f b;
  float eps = 0;
  if (!tolerance(parts, b, eps)) return SelfShadow::Possible;
  // The parts' vertices in one numbering, and their triangles.
  std::vector<Vec3f> point;
  std::vector<std::array<uint32_t, 3>> tri;
  for (const MeshPrimitive* p : parts) {
    const uint32_t base = uint32_t(point.size());
    point.insert(point.end(), p->positions.begin(), p->positions.end());
    for (size_t t = 0; t + 2 < p->indices.size(); t += 3)
      tri.push_back({base + p->indices[t], base + p->indices[t + 1], base + p->indices[t + 2]});
  }
  // Weld only where the index topology has a border (UV seams, split
  // poles, generated meshes' repeated seam vertices): the vertices of
  // edges not used exactly twice. Interior vertices keep their numbers,
  // which keeps a dense mesh's weld to a few hundred points.
  std::vector<uint32_t> id(point.size());
  for (uint32_t i = 0; i < id.size(); ++i) id[i] = i;
  {
    std::vector<uint64_t> keys;
    keys.reserve(3 * tri.size());
    for (const auto& t : tri)
      for (int e = 0; e < 3; ++e) {
        const uint32_t u = t[size_t(e)], w = t[size_t((e + 1) % 3)];
        keys.push_back(uint64_t(std::min(u, w)) << 32 | std::max(u, w));
      }
    std::sort(keys.begin(), keys.end());
    Welder welder(b.lo, eps);
    std::vector<uint32_t> welded(point.size(), UINT32_MAX);
    for (size_t i = 0; i < keys.size();) {
      size_t j = i;
      while (j < keys.size() && keys[j] == keys[i]) ++j;
      if (j - i != 2)
        for (const uint32_t v : {uint32_t(keys[i] >> 32), uint32_t(keys[i])})
          if (welded[v] == UINT32_MAX) welded[v] = welder.id(point[v]);
      i = j;
    }
    // Border points that weld together share the first one's number.
    std::vector<uint32_t> first;
    for (uint32_t v = 0; v < point.size(); ++v) {
      if (welded[v] == UINT32_MAX) continue;
      if (welded[v] >= first.size()) first.resize(size_t(welded[v]) + 1, UINT32_MAX);
      if (first[welded[v]] == UINT32_MAX) first[welded[v]] = v;
      id[v] = first[welded[v]];
    }
  }
  std::vector<std::array<uint32_t, 3>> kept;
  kept.reserve(tri.size());
  for (const auto& t : tri) {
    const std::array<uint32_t, 3> v = {id[t[0]], id[t[1]], id[t[2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;  // degenerate once welded
    kept.push_back(v);
  }
  tri = std::move(kept);
  if (tri.empty()) return SelfShadow::Possible;
  // Unit counter-clockwise normals and plane offsets.
  std::vector<Vec3f> n(tri.size());
  std::vector<float> d(tri.size());
  size_t largest = 0;
  float largest_area = -1;
  for (size_t t = 0; t < tri.size(); ++t) {
    const Vec3f& p0 = point[tri[t][0]];
    const Vec3f c = cross(point[tri[t][1]] - p0, point[tri[t][2]] - p0);
    const float l = length(c);
    if (!(l > 0) || !std::isfinite(l)) return SelfShadow::Possible;
    n[t] = c / l, d[t] = dot(n[t], p0);
    if (l > largest_area) largest_area = l, largest = t;
  }
  // Planar: every point on the plane of the largest triangle.
  bool planar = true;
  for (const Vec3f& v : point) planar = planar && std::abs(dot(n[largest], v) - d[largest]) <= eps;
  if (planar) return SelfShadow::Never;
  // Closed and consistently oriented: each undirected edge twice, once in
  // each direction (sorted half-edges: key, triangle, direction).
  struct HalfEdge {
    uint64_t key;
    uint32_t tri;
    bool forward;
    bool operator<(const HalfEdge& o) const { return key < o.key || (key == o.key && tri < o.tri); }
  };
  std::vector<HalfEdge> half;
  half.reserve(3 * tri.size());
  for (size_t t = 0; t < tri.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = tri[t][size_t(e)], c = tri[t][size_t((e + 1) % 3)];
      half.push_back({uint64_t(std::min(a, c)) << 32 | std::max(a, c), uint32_t(t), a < c});
    }
  std::sort(half.begin(), half.end());
  std::vector<uint32_t> parent(tri.size());
  for (size_t t = 0; t < parent.size(); ++t) parent[t] = uint32_t(t);
  auto root = [&](uint32_t t) {
    while (parent[t] != t) t = parent[t] = parent[parent[t]];
    return t;
  };
  // Signed distances of each edge's far vertices to the other triangle's plane.
  float front = -INFINITY, back = INFINITY;
  for (size_t i = 0; i < half.size(); i += 2) {
    if (i + 1 >= half.size() || half[i + 1].key != half[i].key || (i + 2 < half.size() && half[i + 2].key == half[i].key))
      return SelfShadow::Possible;  // open or non-manifold
    const HalfEdge& e0 = half[i];
    const HalfEdge& e1 = half[i + 1];
    if (e0.forward == e1.forward) return SelfShadow::Possible;  // inconsistently oriented
    parent[root(e0.tri)] = root(e1.tri);
    const uint32_t a = uint32_t(e0.key >> 32), c = uint32_t(e0.key);
    auto off_edge = [&](uint32_t t) {
      for (uint32_t v : tri[t])
        if (v != a && v != c) return v;
      return tri[t][0];
    };
    const float s0 = dot(n[e0.tri], point[off_edge(e1.tri)]) - d[e0.tri];
    const float s1 = dot(n[e1.tri], point[off_edge(e0.tri)]) - d[e1.tri];
    front = std::max({front, s0, s1});
    back = std::min({back, s0, s1});
  }
  for (size_t t = 0; t < tri.size(); ++t)
    if (root(uint32_t(t)) != root(0)) return SelfShadow::Possible;  // several pieces
  const bool outward = front <= eps, inward = back >= -eps;
  if (outward == inward) return SelfShadow::Possible;  // reflex edges (or flat both ways)
  // No point in front of (outward) or behind (inward) any triangle's plane.
  std::vector<uint32_t> probe;
  if (point.size() <= 2048) {
    for (uint32_t i = 0; i < point.size(); ++i) probe.push_back(i);
  } else {
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z) {
          if (x == 0 && y == 0 && z == 0) continue;
          const Vec3f dir{float(x), float(y), float(z)};
          uint32_t best = 0;
          for (uint32_t i = 1; i < point.size(); ++i)
            if (dot(dir, point[i]) > dot(dir, point[best])) best = i;
          probe.push_back(best);
        }
  }
  const float sign = outward ? 1.0f : -1.0f;
  for (size_t t = 0; t < tri.size(); ++t)
    for (uint32_t i : probe)
      if (sign * (dot(n[t], point[i]) - d[t]) > eps) return SelfShadow::Possible;
  return outward ? SelfShadow::NeverFacingOut : SelfShadow::NeverFacingIn;
}

void mark_self_shadowing(Scene& scene) {
  std::vector<size_t> triangles(scene.meshes.size(), 0);
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    Mesh& mesh = scene.meshes[m];
    mesh.self_shadow = SelfShadow::Possible;
    bool emits = false;
    std::vector<const MeshPrimitive*> parts;
    for (const MeshPrimitive& p : mesh.primitives) {
      emits = emits || scene.material(p.material).is_emissive();
      parts.push_back(&p);
      triangles[m] += p.triangle_count();
    }
    // Only where a skip can pay (the instance then costs every other ray).
    if (emits && triangles[m] >= kMinShadowSkipTriangles) mesh.self_shadow = self_shadow(parts);
  }
  std::vector<size_t> order;
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    scene.instances[i].shadow_bit = 0;
    const size_t m = size_t(scene.instances[i].mesh);
    if (scene.meshes[m].self_shadow != SelfShadow::Possible) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return triangles[size_t(scene.instances[a].mesh)] > triangles[size_t(scene.instances[b].mesh)];
  });
  for (size_t k = 0; k < order.size() && k < 31; ++k) scene.instances[order[k]].shadow_bit = 1u << (k + 1);
}

void mark_open_volumes(Scene& scene) {
  for (Mesh& mesh : scene.meshes) {
    for (MeshPrimitive& p : mesh.primitives) p.open_volume = false;
    for (size_t i = 0; i < mesh.primitives.size(); ++i) {
      const int mat = mesh.primitives[i].material;
      if (!scene.material(mat).bounds_volume()) continue;
      bool first = true;  // the first primitive of this material decides for all of them
      for (size_t j = 0; j < i; ++j) first &= mesh.primitives[j].material != mat;
      if (!first) continue;
      std::vector<const MeshPrimitive*> parts;
      for (const MeshPrimitive& q : mesh.primitives)
        if (q.material == mat) parts.push_back(&q);
      if (closed_surface(parts)) continue;
      for (MeshPrimitive& q : mesh.primitives)
        if (q.material == mat) q.open_volume = true;
    }
  }
}

}  // namespace prism::render
