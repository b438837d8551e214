#include "renderer/scene/ray_tracer.h"

#include <embree3/rtcore.h>

#include <cstring>
#include <string>
#include <vector>

#include "renderer/base/sampler.h"
#include "common/error.h"
#include "common/hot_text.h"

namespace prism::render {

namespace {

// What an intersection filter needs to know about one Embree geometry.
struct FilterData {
  const MeshPrimitive* prim = nullptr;
  const Material* material = nullptr;
  const Image* base_image = nullptr;
  bool cull_back = false;  // single-sided material
  bool flip = false;       // Embree's normal points to the back (baked mirrored transform)
  bool alpha = false;      // MASK or BLEND
};

float alpha_at(const FilterData& fd, uint32_t tri, float u, float v) {
  const Material& m = *fd.material;
  float a = m.base_color[3];
  const MeshPrimitive& p = *fd.prim;
  const uint32_t i0 = p.indices[3 * tri], i1 = p.indices[3 * tri + 1], i2 = p.indices[3 * tri + 2];
  const float w = 1 - u - v;
  if (!p.colors.empty()) a *= w * p.colors[i0].w + u * p.colors[i1].w + v * p.colors[i2].w;
  if (fd.base_image) {
    const auto& uv = p.uv[m.base_color_texture.texcoord];
    if (!uv.empty()) {
      const Vec2f t{w * uv[i0].x + u * uv[i1].x + v * uv[i2].x, w * uv[i0].y + u * uv[i1].y + v * uv[i2].y};
      a *= sample_texture(*fd.base_image, m.base_color_texture, t).w;
    }
  }
  return a;
}

void filter(const RTCFilterFunctionNArguments* args) {
  const auto* fd = static_cast<const FilterData*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const float dx = RTCRayN_dir_x(args->ray, args->N, i), dy = RTCRayN_dir_y(args->ray, args->N, i),
                dz = RTCRayN_dir_z(args->ray, args->N, i);
    const float nx = RTCHitN_Ng_x(args->hit, args->N, i), ny = RTCHitN_Ng_y(args->hit, args->N, i),
                nz = RTCHitN_Ng_z(args->hit, args->N, i);
    if (fd->cull_back) {
      // Embree's Ng is the counter-clockwise normal (the glTF front face).
      const float c = dx * nx + dy * ny + dz * nz;
      if ((fd->flip ? -c : c) > 0) {
        args->valid[i] = 0;
        continue;
      }
    }
    if (fd->alpha) {
      const uint32_t tri = RTCHitN_primID(args->hit, args->N, i);
      const float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
      const float a = alpha_at(*fd, tri, u, v);
      if (fd->material->alpha_mode == AlphaMode::Mask) {
        if (a < fd->material->alpha_cutoff) args->valid[i] = 0;
      } else {
        // BLEND as stochastic transparency: a deterministic hash of the
        // hit, so images stay reproducible.
        uint32_t tb;
        const float t = RTCRayN_tfar(args->ray, args->N, i);
        std::memcpy(&tb, &t, 4);
        const float xi = PixelSampler::to_unit(mix64((uint64_t(tri) << 32) ^ tb));
        if (xi >= a) args->valid[i] = 0;
      }
    }
  }
}

void embree_error(void*, RTCError code, const char* str) {
  (void)code;
  (void)str;  // reported through rtcGetDeviceError where it matters
}

}  // namespace

struct RayTracer::Impl {
  const Scene& scene;
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  std::vector<RTCScene> mesh_scenes;  // per mesh (only for instanced ones)
  std::vector<std::unique_ptr<FilterData>> filters;
  // top-level geomID -> (instance, primitive or -1 for an Embree instance)
  std::vector<std::pair<int, int>> top_geoms;
  size_t instanced = 0;

  std::vector<char> enabled;  // per top-level geometry (KHR_node_visibility)

  explicit Impl(const Scene& s) : scene(s) {}

  // Geometries of hidden instances are disabled (only changes are applied).
  void apply_visibility() {
    enabled.resize(top_geoms.size(), 1);
    for (size_t id = 0; id < top_geoms.size(); ++id) {
      const int ii = top_geoms[id].first;
      if (ii < 0) continue;
      const char want = scene.instances[size_t(ii)].visible ? 1 : 0;
      if (want == enabled[id]) continue;
      RTCGeometry g = rtcGetGeometry(top, unsigned(id));
      if (want) rtcEnableGeometry(g);
      else rtcDisableGeometry(g);
      enabled[id] = want;
    }
  }
  ~Impl() {
    if (top) rtcReleaseScene(top);
    for (RTCScene m : mesh_scenes)
      if (m) rtcReleaseScene(m);
    if (device) rtcReleaseDevice(device);
  }

  RTCGeometry triangles(const MeshPrimitive& p, const Mat4* to_world, bool mirrored, bool deforms = false) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // A deforming mesh's BVH is refit per frame (its topology never changes).
    if (deforms) rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_REFIT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), p.positions.size()));
    for (size_t i = 0; i < p.positions.size(); ++i) {
      const Vec3f q = to_world ? to_world->point(p.positions[i]) : p.positions[i];
      v[3 * i] = q.x, v[3 * i + 1] = q.y, v[3 * i + 2] = q.z;
    }
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), p.triangle_count()));
    std::copy(p.indices.begin(), p.indices.end(), idx);
    const Material& m = scene.material(p.material);
    auto fd = std::make_unique<FilterData>();
    fd->prim = &p;
    fd->material = &m;
    // A transmitting surface is seen from inside too (glass, liquids): never culled.
    fd->cull_back = !m.double_sided && !m.transmits();
    fd->flip = mirrored;
    fd->alpha = m.alpha_mode != AlphaMode::Opaque;
    if (fd->alpha && m.base_color_texture.valid()) fd->base_image = &scene.images[size_t(m.base_color_texture.image)];
    if (fd->cull_back || fd->alpha) {
      rtcSetGeometryUserData(g, fd.get());
      rtcSetGeometryIntersectFilterFunction(g, filter);
      rtcSetGeometryOccludedFilterFunction(g, filter);
    }
    filters.push_back(std::move(fd));
    rtcCommitGeometry(g);
    return g;
  }
};

RayTracer::RayTracer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {
  Impl& I = *impl_;
  I.device = rtcNewDevice(nullptr);
  if (!I.device) throw Error("embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  rtcSetDeviceErrorFunction(I.device, embree_error, nullptr);
  I.top = rtcNewScene(I.device);
  rtcSetSceneBuildQuality(I.top, RTC_BUILD_QUALITY_HIGH);

  std::vector<int> uses(scene.meshes.size(), 0);
  for (const Instance& inst : scene.instances) ++uses[size_t(inst.mesh)];
  I.mesh_scenes.assign(scene.meshes.size(), nullptr);

  for (size_t ii = 0; ii < scene.instances.size(); ++ii) {
    const Instance& inst = scene.instances[ii];
    const Mesh& mesh = scene.meshes[size_t(inst.mesh)];
    // An instance whose BVH shadow rays may skip (Instance::shadow_bit) is
    // an Embree instance even if placed once: ray masks skip a whole
    // instance, but inside one BVH only its triangles one by one.
    if (uses[size_t(inst.mesh)] == 1 && !inst.animated && !inst.deforms && inst.shadow_bit == 0) {
      // Placed once: bake into world space, one geometry per primitive.
      for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        RTCGeometry g = I.triangles(mesh.primitives[pi], &inst.to_world, inst.mirrored);
        const unsigned id = rtcAttachGeometry(I.top, g);
        rtcReleaseGeometry(g);
        if (I.top_geoms.size() <= id) I.top_geoms.resize(id + 1);
        I.top_geoms[id] = {int(ii), int(pi)};
      }
    } else {
      RTCScene& ms = I.mesh_scenes[size_t(inst.mesh)];
      if (!ms) {
        ms = rtcNewScene(I.device);
        rtcSetSceneBuildQuality(ms, RTC_BUILD_QUALITY_HIGH);
        for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
          // Object space: the ray is transformed into it, so no flip.
          RTCGeometry g = I.triangles(mesh.primitives[pi], nullptr, false, inst.deforms);
          rtcAttachGeometryByID(ms, g, unsigned(pi));
          rtcReleaseGeometry(g);
        }
        rtcCommitScene(ms);
      }
      RTCGeometry g = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(g, ms);
      float xf[12];  // column-major 3x4
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) xf[c * 3 + r] = float(inst.to_world.at(r, c));
      rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xf);
      if (inst.shadow_bit) rtcSetGeometryMask(g, inst.shadow_bit);  // else all bits
      rtcCommitGeometry(g);
      const unsigned id = rtcAttachGeometry(I.top, g);
      rtcReleaseGeometry(g);
      if (I.top_geoms.size() <= id) I.top_geoms.resize(id + 1);
      I.top_geoms[id] = {int(ii), -1};
      ++I.instanced;
    }
  }
  I.apply_visibility();
  rtcCommitScene(I.top);
  if (const RTCError e = rtcGetDeviceError(I.device); e != RTC_ERROR_NONE)
    throw Error(scene.source + ": embree could not build the scene (error " + std::to_string(int(e)) + ")");
}

void RayTracer::update_transforms() {
  Impl& I = *impl_;
  for (size_t id = 0; id < I.top_geoms.size(); ++id) {
    const auto [ii, prim] = I.top_geoms[id];
    if (prim >= 0 || ii < 0) continue;  // baked geometry never moves
    const Instance& inst = I.scene.instances[size_t(ii)];
    if (inst.deforms) {
      // New vertices (deform.h), then a refit of the mesh's own BVH.
      RTCScene ms = I.mesh_scenes[size_t(inst.mesh)];
      const Mesh& mesh = I.scene.meshes[size_t(inst.mesh)];
      for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        RTCGeometry g = rtcGetGeometry(ms, unsigned(pi));
        auto* v = static_cast<float*>(rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_VERTEX, 0));
        const std::vector<Vec3f>& pos = mesh.primitives[pi].positions;
        for (size_t k = 0; k < pos.size(); ++k) v[3 * k] = pos[k].x, v[3 * k + 1] = pos[k].y, v[3 * k + 2] = pos[k].z;
        rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
        rtcCommitGeometry(g);
      }
      rtcCommitScene(ms);
    }
    if (!inst.animated && !inst.deforms) continue;
    RTCGeometry g = rtcGetGeometry(I.top, unsigned(id));
    float xf[12];  // column-major 3x4
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 3; ++r) xf[c * 3 + r] = float(inst.to_world.at(r, c));
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xf);
    rtcCommitGeometry(g);
  }
  I.apply_visibility();
  rtcCommitScene(I.top);  // the top level (and the deforming meshes' refits above); other BVHs stay
}

RayTracer::~RayTracer() = default;

size_t RayTracer::embree_instances() const { return impl_->instanced; }
void* RayTracer::embree_scene() const { return impl_->top; }

PRISM_HOT bool RayTracer::intersect(const Ray& ray, Hit& hit) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = ray.o.x, rh.ray.org_y = ray.o.y, rh.ray.org_z = ray.o.z;
  rh.ray.dir_x = ray.d.x, rh.ray.dir_y = ray.d.y, rh.ray.dir_z = ray.d.z;
  rh.ray.tnear = ray.tmin, rh.ray.tfar = ray.tmax;
  rh.ray.mask = ray.mask, rh.ray.flags = 0, rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->top, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit.t = rh.ray.tfar;
  hit.u = rh.hit.u, hit.v = rh.hit.v;
  hit.triangle = rh.hit.primID;
  if (rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID) {
    hit.instance = impl_->top_geoms[rh.hit.instID[0]].first;
    hit.primitive = int(rh.hit.geomID);
  } else {
    hit.instance = impl_->top_geoms[rh.hit.geomID].first;
    hit.primitive = impl_->top_geoms[rh.hit.geomID].second;
  }
  return true;
}

PRISM_HOT bool RayTracer::occluded(const Ray& ray) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  r.org_x = ray.o.x, r.org_y = ray.o.y, r.org_z = ray.o.z;
  r.dir_x = ray.d.x, r.dir_y = ray.d.y, r.dir_z = ray.d.z;
  r.tnear = ray.tmin, r.tfar = ray.tmax;
  r.mask = ray.mask, r.flags = 0, r.time = 0;
  rtcOccluded1(impl_->top, &ctx, &r);
  return r.tfar < 0;  // Embree sets tfar = -inf on a hit
}

namespace {

// A unit thickness along the object-space normal n spans 1 / |M^-T n| in
// the world (thicknessFactor on an open volume mesh). Out of line: rare.
[[gnu::noinline]] float thin_volume_scale_of(const Instance& inst, const MeshPrimitive& p, uint32_t i0, uint32_t i1,
                                             uint32_t i2) {
  const Vec3f n_obj = normalize(cross(p.positions[i1] - p.positions[i0], p.positions[i2] - p.positions[i0]));
  const float l = length(inst.normal_xf.vector_fast(n_obj));
  return l > 0 && std::isfinite(l) ? 1.0f / l : 1.0f;
}

}  // namespace

PRISM_HOT SurfacePoint surface_point(const Scene& scene, int instance, int primitive, uint32_t tri, float u, float v,
                                     bool full) {
  const Instance& inst = scene.instances[size_t(instance)];
  const MeshPrimitive& p = scene.meshes[size_t(inst.mesh)].primitives[size_t(primitive)];
  const uint32_t i0 = p.indices[3 * tri], i1 = p.indices[3 * tri + 1], i2 = p.indices[3 * tri + 2];
  const float w = 1 - u - v;
  const Material* material = &scene.material(p.material);
  const Vec3f p0 = inst.xf.point_fast(p.positions[i0]), p1 = inst.xf.point_fast(p.positions[i1]),
              p2 = inst.xf.point_fast(p.positions[i2]);
  const Vec3f pos = p0 * w + p1 * u + p2 * v;
  const Vec3f c = cross(p1 - p0, p2 - p0);
  const float area = 0.5f * length(c);
  // The counter-clockwise normal in world space; a mirroring transform
  // reverses the winding, and glTF keeps the object-space front face.
  const Vec3f ng = normalize(inst.mirrored ? -c : c);
  const float thin_volume_scale = p.open_volume ? thin_volume_scale_of(inst, p, i0, i1, i2) : 0.0f;
  Vec3f ns = ng;
  Vec4f tangent;
  Vec4f color{1, 1, 1, 1};
  if (full) {
    if (!p.normals.empty()) {
      const Vec3f n = p.normals[i0] * w + p.normals[i1] * u + p.normals[i2] * v;
      ns = normalize(inst.normal_xf.vector_fast(n));
      if (!finite(ns) || dot(ns, ns) < 0.5f) ns = ng;
    }
    if (!p.tangents.empty()) {
      const Vec4f &a = p.tangents[i0], &b = p.tangents[i1], &d = p.tangents[i2];
      const Vec3f t = inst.xf.vector_fast({a.x * w + b.x * u + d.x * v, a.y * w + b.y * u + d.y * v,
                                            a.z * w + b.z * u + d.z * v});
      const Vec3f tn = normalize(t);
      tangent = {tn.x, tn.y, tn.z, (a.w < 0 ? -1.0f : 1.0f) * (inst.mirrored ? -1.0f : 1.0f)};
    }
    if (!p.colors.empty()) {
      const Vec4f &a = p.colors[i0], &b = p.colors[i1], &d = p.colors[i2];
      color = {a.x * w + b.x * u + d.x * v, a.y * w + b.y * u + d.y * v, a.z * w + b.z * u + d.z * v,
               a.w * w + b.w * u + d.w * v};
    }
  }
  SurfacePoint sp(pos, ng, ns, tangent, color, area, material, thin_volume_scale);
  // Not unrolled: most meshes have one UV set, and four inlined copies of
  // the interpolation were hot-path code for nothing.
#pragma GCC unroll 1
  for (int s = 0; s < kUvSets; ++s)
    if (!p.uv[s].empty())
      sp.uv[s] = {p.uv[s][i0].x * w + p.uv[s][i1].x * u + p.uv[s][i2].x * v,
                  p.uv[s][i0].y * w + p.uv[s][i1].y * u + p.uv[s][i2].y * v};
  return sp;
}

}  // namespace prism::render
