#pragma once
// The ray-tracing layer: one Embree scene for a Scene. Meshes placed once
// are baked into world space; meshes placed several times become Embree
// instances of one shared BVH. Alpha-masked / blended materials and
// single-sided back faces are handled by intersection filters, so the
// integrator never sees a hit it must ignore. Embree stays out of this header.
#include <cstdint>
#include <memory>

#include "renderer/scene/scene.h"

namespace prism::render {

struct Hit {
  float t = 0;
  int instance = -1, primitive = -1;
  uint32_t triangle = 0;
  float u = 0, v = 0;  // barycentrics of vertices 1 and 2
};

class RayTracer {
 public:
  explicit RayTracer(const Scene& scene);
  ~RayTracer();
  RayTracer(const RayTracer&) = delete;
  RayTracer& operator=(const RayTracer&) = delete;

  bool intersect(const Ray& ray, Hit& hit) const;
  bool occluded(const Ray& ray) const;  // anything in (tmin, tmax)?

  size_t embree_instances() const;  // how many meshes became instances
  // After pose_scene(): re-reads the transforms of animated instances,
  // refits the BVHs of deforming meshes (skins, morph targets) from their
  // new vertices, applies KHR_node_visibility and rebuilds the top-level
  // BVH (every other mesh's BVH is kept).
  void update_transforms();
  // Raw access for the plain-Embree benchmark (an RTCScene).
  void* embree_scene() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Surface attributes at a point of a triangle, in world space.
struct SurfacePoint {
  SurfacePoint() = default;
  // Every member from its final value: surface_point() builds its result
  // with this, because the default construction (zeroes, then the values)
  // compiled to a `rep stos` over the whole object at every hit.
  // (uv is zero here, for the caller to fill in place.)
  SurfacePoint(const Vec3f& p_, const Vec3f& ng_, const Vec3f& ns_, const Vec4f& tangent_, const Vec4f& color_,
               float area_, const Material* material_, float thin_volume_scale_)
      : p(p_), ng(ng_), ns(ns_), tangent(tangent_), color(color_), area(area_), material(material_),
        thin_volume_scale(thin_volume_scale_) {}
  Vec3f p;
  Vec3f ng;       // geometric normal of the front face (glTF winding rule)
  Vec3f ns;       // interpolated shading normal (= ng when flat), same side as ng
  Vec4f tangent;  // world xyz + handedness; w == 0 when absent
  Vec2f uv[kUvSets];
  Vec4f color{1, 1, 1, 1};
  float area = 0;  // world-space area of the triangle
  const Material* material = nullptr;
  // > 0 on an open_volume primitive (mesh_topology.h): the world length of
  // one mesh unit along the surface normal (the scale of thicknessFactor).
  float thin_volume_scale = 0;
};

// full = false: only what emission needs (p, ng, area, uv, material); the
// shading normal is ng and there is no tangent or vertex colour.
SurfacePoint surface_point(const Scene& scene, int instance, int primitive, uint32_t triangle, float u,
                           float v, bool full = true);

}  // namespace prism::render
