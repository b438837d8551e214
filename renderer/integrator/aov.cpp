#include "renderer/integrator/aov.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <memory>
#include <utility>

#include "renderer/scene/camera.h"
#include "renderer/scene/ray_tracer.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/shading/material.h"
#include "renderer/base/sampler.h"
#include "renderer/film/spectral_exr.h"
#include "common/error.h"

namespace prism::render {

using prism::operator*;

AovSet AovSet::parse(const std::string& list) {
  AovSet s;
  size_t start = 0;
  for (;;) {
    const size_t c = list.find(',', start);
    const std::string n = list.substr(start, c == std::string::npos ? std::string::npos : c - start);
    if (n == "albedo") s.albedo = true;
    else if (n == "normal") s.normal = true;
    else if (n == "depth") s.depth = true;
    else if (n == "position") s.position = true;
    else if (n == "uv") s.uv = true;
    else if (n == "material") s.material = true;
    else if (n == "instance") s.instance = true;
    else if (!n.empty())
      throw Error("--aov: '" + n + "' is not one of albedo, normal, depth, position, uv, material, instance");
    if (c == std::string::npos) break;
    start = c + 1;
  }
  if (!s.any()) throw Error("--aov: empty list");
  return s;
}

size_t AovImages::bytes() const {
  return (albedo.size() + normal.size() + depth.size() + position.size() + uv.size() + material.size() + instance.size()) *
         sizeof(float);
}

namespace {

// The most frequent id of a pixel's samples (ties: the smaller id).
float mode_of(std::vector<int>& ids) {
  std::sort(ids.begin(), ids.end());
  int best = -1;
  size_t best_n = 0;
  for (size_t i = 0; i < ids.size();) {
    size_t j = i;
    while (j < ids.size() && ids[j] == ids[i]) ++j;
    if (j - i > best_n) best = ids[i], best_n = j - i;
    i = j;
  }
  return float(best);
}

}  // namespace

AovImages render_aovs(const Scene& scene, const RayTracer& tracer, const Camera& camera, const SpectralContext& ctx,
                      const RenderSettings& s, const AovSet& set, const Mat3& to_output) {
  AovImages out;
  out.width = s.width, out.height = s.height, out.set = set;
  const size_t np = size_t(s.width) * size_t(s.height);
  if (set.albedo) out.albedo.assign(np * 3, 0.0f);
  if (set.normal) out.normal.assign(np * 3, 0.0f);
  if (set.depth) out.depth.assign(np, 1e10f);
  if (set.position) out.position.assign(np * 3, 0.0f);
  if (set.uv) out.uv.assign(np * 2, 0.0f);
  if (set.material) out.material.assign(np, -1.0f);
  if (set.instance) out.instance.assign(np, -1.0f);
  for (const Material& m : scene.materials) out.material_names.push_back(m.name);
  for (const Instance& inst : scene.instances)
    out.instance_names.push_back(inst.mesh >= 0 ? scene.meshes[size_t(inst.mesh)].name : std::string());
  const Vec3f fwd = camera.forward();
  std::unique_ptr<tbb::global_control> limit;
  if (s.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(s.threads));
  tbb::parallel_for(tbb::blocked_range<int>(0, s.height, 1), [&](const tbb::blocked_range<int>& r) {
    std::vector<int> mats, insts;
    for (int y = r.begin(); y != r.end(); ++y)
      for (int x = 0; x < s.width; ++x) {
        const size_t pi = size_t(y) * size_t(s.width) + size_t(x);
        double alb[3] = {0, 0, 0}, nrm[3] = {0, 0, 0}, pos[3] = {0, 0, 0}, uv[2] = {0, 0}, z = 0;
        int hits = 0;
        mats.clear(), insts.clear();
        for (int k = 0; k < s.spp; ++k) {
          // The beauty pass's camera dimensions, in its order.
          PixelSampler sampler(s.seed, uint64_t(pi), uint32_t(k));
          sampler.start_dimension(0);
          const float jx = sampler.next(), jy = sampler.next(), ul = sampler.next();
          const Wavelengths wl = Wavelengths::sample(ul);
          const Ray ray = camera.generate(float(x) + jx, float(y) + jy);
          Hit hit;
          if (!tracer.intersect(ray, hit)) {
            mats.push_back(-1), insts.push_back(-1);
            continue;
          }
          ++hits;
          const SurfacePoint sp = surface_point(scene, hit.instance, hit.primitive, hit.triangle, hit.u, hit.v);
          insts.push_back(hit.instance);
          if (set.albedo || set.normal || set.material) {
            const ShadingPoint sh = shade(scene, ctx, sp, -ray.d, wl, unit_emission(ctx, wl));
            for (int c = 0; c < 3; ++c) alb[c] += sh.rgb[c];
            nrm[0] += sh.frame.n.x, nrm[1] += sh.frame.n.y, nrm[2] += sh.frame.n.z;
            mats.push_back(sh.material);
          }
          z += double(hit.t) * double(dot(ray.d, fwd));
          pos[0] += sp.p.x, pos[1] += sp.p.y, pos[2] += sp.p.z;
          uv[0] += sp.uv[0].x, uv[1] += sp.uv[0].y;
        }
        const double inv = 1.0 / double(s.spp), invh = hits ? 1.0 / double(hits) : 0.0;
        if (set.albedo) {
          const Vec3 a = to_output * Vec3{alb[0] * inv, alb[1] * inv, alb[2] * inv};
          for (int c = 0; c < 3; ++c) out.albedo[pi * 3 + size_t(c)] = float(a[c]);
        }
        if (set.normal)
          for (int c = 0; c < 3; ++c) out.normal[pi * 3 + size_t(c)] = float(nrm[c] * inv);
        if (set.depth && hits) out.depth[pi] = float(z * invh);
        if (set.position)
          for (int c = 0; c < 3; ++c) out.position[pi * 3 + size_t(c)] = float(pos[c] * invh);
        if (set.uv)
          for (int c = 0; c < 2; ++c) out.uv[pi * 2 + size_t(c)] = float(uv[c] * invh);
        if (set.material) out.material[pi] = mode_of(mats);
        if (set.instance) out.instance[pi] = mode_of(insts);
      }
  });
  return out;
}

void add_aov_layers(ExrOutput& out, const AovImages& a, bool half) {
  auto add = [&](const std::vector<float>& v, int n, std::initializer_list<const char*> names, bool h) {
    int i = 0;
    for (const char* name : names) out.channels.push_back({name, v.data() + i++, size_t(n), h});
  };
  if (a.set.albedo) add(a.albedo, 3, {"albedo.R", "albedo.G", "albedo.B"}, half);
  if (a.set.normal) add(a.normal, 3, {"N.X", "N.Y", "N.Z"}, half);
  if (a.set.depth) add(a.depth, 1, {"Z"}, false);  // float: depth and positions need the precision
  if (a.set.position) add(a.position, 3, {"P.X", "P.Y", "P.Z"}, false);
  if (a.set.uv) add(a.uv, 2, {"UV.U", "UV.V"}, false);
  if (a.set.material) {
    add(a.material, 1, {"IndexMA.X"}, false);
    for (size_t i = 0; i < a.material_names.size(); ++i)
      out.strings.emplace_back("material." + std::to_string(i), a.material_names[i]);
  }
  if (a.set.instance) {
    add(a.instance, 1, {"IndexOB.X"}, false);
    for (size_t i = 0; i < a.instance_names.size(); ++i)
      out.strings.emplace_back("instance." + std::to_string(i), a.instance_names[i]);
  }
}

}  // namespace prism::render
