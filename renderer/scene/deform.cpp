#include "renderer/scene/deform.h"

#include <cmath>

namespace prism::render {
namespace deform_detail {  // named: unity builds merge anonymous namespaces

Vec3f unit_or(Vec3f v, Vec3f fallback) {
  const float l = length(v);
  return l > 0 && std::isfinite(l) ? v / l : fallback;
}

}  // namespace deform_detail

using deform_detail::unit_or;

void deform_meshes(Scene& scene, const std::vector<Mat4>& world, const std::vector<SceneNode>& nodes) {
  // Vertices are blended with float 3x4 maps (Affine3f, base/math.h).
  std::vector<Affine3f> joint;
  for (Deformer& d : scene.deformers) {
    Mesh& mesh = scene.meshes[size_t(d.mesh)];
    const std::vector<float>& w = nodes[size_t(d.node)].weights;
    const Skin* skin = d.skin >= 0 ? &scene.skins[size_t(d.skin)] : nullptr;
    if (skin) {
      joint.resize(skin->joints.size());
      for (size_t j = 0; j < skin->joints.size(); ++j)
        joint[j] = Affine3f(world[size_t(skin->joints[j])] * skin->inverse_bind[j]);
    }
    const Affine3f node_world(world[size_t(d.node)]);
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
          Affine3f m;
          if (r.influences > 0) {
            for (float& x : m.m) x = 0;
            m.identity = false;  // a blend: point()/vector() below, never the _fast ones
            const uint16_t* jv = &r.joints[v * size_t(r.influences)];
            const float* wv = &r.weights[v * size_t(r.influences)];
            for (int k = 0; k < r.influences; ++k) {
              if (wv[k] == 0 || jv[k] >= joint.size()) continue;  // the loader checks weighted ones
              const Affine3f& J = joint[jv[k]];
              for (int e = 0; e < 12; ++e) m.m[e] += wv[k] * J.m[e];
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
