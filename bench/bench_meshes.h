#pragma once
// Meshes the benchmark programs build their scenes from (bench_glass,
// bench_bdpt_caustic), so that their spheres are the same tessellation.
#include <cmath>
#include <cstdint>

#include "renderer/base/math.h"
#include "renderer/scene/scene.h"

namespace prism::bench {

// A UV sphere (latitude-longitude tessellation) of radius r about the
// origin with its exact normals: stacks rings from +y to -y, slices
// segments each; the seam's vertices are duplicated so rings close.
inline render::MeshPrimitive uv_sphere(float r, int slices, int stacks, int material) {
  render::MeshPrimitive p;
  for (int j = 0; j <= stacks; ++j) {
    const float th = render::kPi * float(j) / float(stacks);
    for (int i = 0; i <= slices; ++i) {
      const float ph = 2.0f * render::kPi * float(i) / float(slices);
      const render::Vec3f n{std::sin(th) * std::cos(ph), std::cos(th), -std::sin(th) * std::sin(ph)};
      p.positions.push_back(n * r);
      p.normals.push_back(n);
    }
  }
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const uint32_t a = uint32_t(j * (slices + 1) + i), b = a + uint32_t(slices + 1);
      p.indices.insert(p.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  p.material = material;
  return p;
}

}  // namespace prism::bench
