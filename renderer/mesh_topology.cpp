#include "renderer/mesh_topology.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <unordered_map>
#include <utility>

#include "renderer/material.h"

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

}  // namespace

bool closed_surface(const std::vector<const MeshPrimitive*>& parts) {
  Bounds3f b;
  for (const MeshPrimitive* p : parts)
    for (const Vec3f& v : p->positions) b.extend(v);
  const Vec3f ext = b.hi - b.lo;
  const float size = std::max({ext.x, ext.y, ext.z});
  const float eps = 1e-5f * size;
  if (!(eps > 0) || !std::isfinite(size)) return false;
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

void mark_open_volumes(Scene& scene) {
  for (Mesh& mesh : scene.meshes) {
    for (MeshPrimitive& p : mesh.primitives) p.open_volume = false;
    for (size_t i = 0; i < mesh.primitives.size(); ++i) {
      const int mat = mesh.primitives[i].material;
      if (!bounds_volume(scene.material(mat))) continue;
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
