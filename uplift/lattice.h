#pragma once
// The res³ lattice over the RGB cube [0, 1]³: res points per axis, lattice
// point (i, j, k) at RGB (i, j, k) / (res - 1). Fitting propagates outwards
// from seed points in breadth-first layers over the 26-neighbourhood, so
// every point's prior comes from neighbours of the previous layer; points of
// one layer are independent, which makes the fit parallel and deterministic.
#include <array>
#include <cstdint>
#include <vector>

#include "uplift/vec3.h"

namespace prism {

struct Lattice {
  int res = 0;

  size_t size() const { return size_t(res) * res * res; }
  size_t index(int i, int j, int k) const { return (size_t(k) * res + j) * res + i; }
  std::array<int, 3> coords(size_t idx) const {
    return {int(idx % res), int((idx / res) % res), int(idx / (size_t(res) * res))};
  }
  Vec3 rgb(size_t idx) const {
    const auto c = coords(idx);
    const double s = 1.0 / (res - 1);
    return {c[0] * s, c[1] * s, c[2] * s};
  }
  // The (up to 26) neighbours of a point, in a fixed order.
  std::vector<size_t> neighbours(size_t idx) const;
  // The points nearest the cube centre (1 for odd res, 8 for even).
  std::vector<size_t> centre_points() const;
};

struct Propagation {
  std::vector<std::vector<size_t>> layers;  // layers[0] = the seeds
  std::vector<int> layer_of;                // -1: unreachable (never for a full BFS)
  // Neighbours of idx in the layer before its own (its priors), sorted.
  std::vector<size_t> priors(const Lattice& lattice, size_t idx) const;
};

Propagation propagate_from(const Lattice& lattice, const std::vector<size_t>& seeds);

// Locates an RGB (clamped to [0, 1]) in the lattice: the voxel's lower
// corner and the fractional position inside it.
struct VoxelPosition {
  int i[3];
  float t[3];
};
inline VoxelPosition locate(int res, const float rgb[3]) {
  VoxelPosition p;
  const float scale = static_cast<float>(res - 1);
  for (int a = 0; a < 3; ++a) {
    float v = rgb[a];
    v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;  // also maps NaN to 0
    const float x = v * scale;
    int i = static_cast<int>(x);
    i = i > res - 2 ? res - 2 : i;
    p.i[a] = i;
    p.t[a] = x - static_cast<float>(i);
  }
  return p;
}

}  // namespace prism
