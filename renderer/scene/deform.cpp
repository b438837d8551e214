#include "renderer/scene/deform.h"

#include <cmath>

namespace prism::render {
namespace deform_detail {  // named: unity builds merge anonymous namespaces

// A 3x4 affine matrix in float, row-major: what a vertex is blended with.
struct Affine34 {
  float r[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  static Affine34 from(const Mat4& m) {
    Affine34 a;
    for (int row = 0; row < 3; ++row)
      for (int c = 0; c < 4; ++c) a.r[row * 4 + c] = float(m.at(row, c));
    return a;
  }
  Vec3f point(Vec3f p) const {
    return {r[0] * p.x + r[1] * p.y + r[2] * p.z + r[3], r[4] * p.x + r[5] * p.y + r[6] * p.z + r[7],
            r[8] * p.x + r[9] * p.y + r[10] * p.z + r[11]};
  }
  Vec3f vector(Vec3f v) const {
    return {r[0] * v.x + r[1] * v.y + r[2] * v.z, r[4] * v.x + r[5] * v.y + r[6] * v.z,
            r[8] * v.x + r[9] * v.y + r[10] * v.z};
  }
  // The cofactor matrix of the 3x3 part times v: the inverse transpose up
  // to the determinant's magnitude, with its sign kept so normals face out.
  Vec3f cofactor(Vec3f n) const {
    const float a = r[0], b = r[1], c = r[2], d = r[4], e = r[5], f = r[6], g = r[8], h = r[9], i = r[10];
    const float c00 = e * i - f * h, c01 = f * g - d * i, c02 = d * h - e * g;
    const float c10 = c * h - b * i, c11 = a * i - c * g, c12 = b * g - a * h;
    const float c20 = b * f - c * e, c21 = c * d - a * f, c22 = a * e - b * d;
    const float det = a * c00 + b * c01 + c * c02;
    const float s = det < 0 ? -1.0f : 1.0f;
    return Vec3f{c00 * n.x + c01 * n.y + c02 * n.z, c10 * n.x + c11 * n.y + c12 * n.z,
                 c20 * n.x + c21 * n.y + c22 * n.z} * s;
  }
};

Vec3f unit_or(Vec3f v, Vec3f fallback) {
  const float l = length(v);
  return l > 0 && std::isfinite(l) ? v / l : fallback;
}

}  // namespace deform_detail

using deform_detail::Affine34;
using deform_detail::unit_or;

void deform_meshes(Scene& scene, const std::vector<Mat4>& world, const std::vector<SceneNode>& nodes) {
  std::vector<Affine34> joint;
  for (Deformer& d : scene.deformers) {
    Mesh& mesh = scene.meshes[size_t(d.mesh)];
    const std::vector<float>& w = nodes[size_t(d.node)].weights;
    const Skin* skin = d.skin >= 0 ? &scene.skins[size_t(d.skin)] : nullptr;
    if (skin) {
      joint.resize(skin->joints.size());
      for (size_t j = 0; j < skin->joints.size(); ++j)
        joint[j] = Affine34::from(world[size_t(skin->joints[j])] * skin->inverse_bind[j]);
    }
    const Affine34 node_world = Affine34::from(world[size_t(d.node)]);
    mesh.bounds = Bounds3f{};
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      MeshPrimitive& p = mesh.primitives[pi];
      const PrimitiveRest& r = d.rest[pi];
      const size_t n = r.positions.size();
      const bool has_n = !r.normals.empty(), has_t = !r.tangents.empty();
      for (size_t v = 0; v < n; ++v) {
        Vec3f pos = r.positions[v];
        Vec3f nor = has_n ? r.normals[v] : Vec3f{};
        Vec3f tan = has_t ? Vec3f{r.tangents[v].x, r.tangents[v].y, r.tangents[v].z} : Vec3f{};
        for (size_t t = 0; t < r.targets.size() && t < w.size(); ++t) {
          const float wt = w[t];
          if (wt == 0) continue;
          const PrimitiveRest::Target& tg = r.targets[t];
          if (!tg.positions.empty()) pos += tg.positions[v] * wt;
          if (has_n && !tg.normals.empty()) nor += tg.normals[v] * wt;
          if (has_t && !tg.tangents.empty()) tan += tg.tangents[v] * wt;
        }
        if (skin) {
          Affine34 m;
          if (r.influences > 0) {
            for (float& x : m.r) x = 0;
            const uint16_t* jv = &r.joints[v * size_t(r.influences)];
            const float* wv = &r.weights[v * size_t(r.influences)];
            for (int k = 0; k < r.influences; ++k) {
              if (wv[k] == 0 || jv[k] >= joint.size()) continue;  // the loader checks weighted ones
              const Affine34& J = joint[jv[k]];
              for (int e = 0; e < 12; ++e) m.r[e] += wv[k] * J.r[e];
            }
          } else {
            m = node_world;  // a primitive of a skinned mesh without JOINTS_0: rigid on its node
          }
          pos = m.point(pos);
          if (has_n) nor = m.cofactor(nor);
          if (has_t) tan = m.vector(tan);
        }
        p.positions[v] = pos;
        mesh.bounds.extend(pos);
        if (has_n) p.normals[v] = unit_or(nor, r.normals[v]);
        if (has_t) {
          const Vec3f t3 = unit_or(tan, {r.tangents[v].x, r.tangents[v].y, r.tangents[v].z});
          p.tangents[v] = {t3.x, t3.y, t3.z, r.tangents[v].w};
        }
      }
    }
    if (skin && d.instance >= 0) scene.instances[size_t(d.instance)].set_transform(Mat4{});
  }
}

}  // namespace prism::render
