#include "renderer/integrator/bdpt_integrator.h"
#include "renderer/integrator/scene_wavelengths.h"
#include "renderer/integrator/bdpt_subpath_rate.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "renderer/base/deferred.h"
#include "renderer/film/film.h"
#include "renderer/shading/material.h"
#include "renderer/shading/medium.h"
#include "renderer/shading/shading_inputs.h"

namespace prism::render {

namespace {

inline Spectral beer_lambert(const Spectral& sigma, float t) {
  Spectral T;
  for (int j = 0; j < kSpectralSamples; ++j) T[j] = sigma[j] > 0 ? std::exp(-sigma[j] * t) : 1.0f;
  return T;
}

inline Spectral hero_lane(const Spectral& f) { return Spectral(f[0], 0, 0, 0); }
template <int Max>
inline void hero_lanes(SpectrumBundle<Max>& f) {
  for (int i = 0; i < f.size(); ++i) f[i] = hero_lane(f[i]);
}

constexpr uint32_t kCameraBlock = 1, kLightBlock = 1000, kConnectBlock = 2000, kLensBlock = 3000;
constexpr uint32_t kRateBlock = kLightBlock - 2;  // whether a sparse light subpath is traced
constexpr uint32_t kSplitBlock = 4000;  // + 1000 j: the split subpath of lane j (its bounces)

}  // namespace

struct BdptIntegrator::Vertex {
  enum Type : uint8_t { kCamera, kLight, kSurface } type = kSurface;
  Vec3f p;
  Vec3f ng;  // surface: geometric normal on the side of wo; triangle light: its front normal; else 0
  LaneSpectra beta;  // per lane (bdpt_lanes.h)
  float pdf_fwd = 0, pdf_rev = 0;
  bool delta = false;        // its sampled scattering was a delta event
  bool disp_next = false;    // the edge to the next vertex of its subpath crosses a dispersive transmission
  bool hero = false;         // lanes 1-3 of beta dropped (a dispersive refraction before it)
  // Lights (type kLight: a light subpath's start, an s = 1 sample, an escaped camera ray).
  BdptLights::Ref light;
  BdptLights::Point lp;
  float light_pmf = 0;
  // Surfaces.
  Hit hit;
  SurfacePoint sp;
  Deferred<ShadingPoint> sh;          // shaded from wo's side
  // shade() gives a point a frame that depends on the side of wo and on
  // whether the normal-mapped normal faces wo (else the geometric one):
  // key() of a direction. A BSDF "from direction w" is the one shade()
  // builds for wo = w: sh for wo's key, the others built when needed.
  Vec3f mapped;  // the normal-mapped (or interpolated) normal of the front face
  int key = 0;
  mutable Deferred<ShadingPoint> other[4];
  // Proxy sampling: the proxy and the other channels' BSDFs per frame key
  // (the walk's storage; kept by clear()).
  BdptLanes::Bsdfs* bsdfs = nullptr;
  Vec3f wo;                           // unit, towards the previous vertex of its subpath
  bool has_eta = false, volume = false;
  Spectral eta{1};
  ChannelSpectra sigma_wo, sigma_far;  // absorption per channel on wo's side and beyond the surface
  bool emitter = false;                // emits towards wo (camera subpaths)
  float emitter_pmf = 0;
  BdptLights::Aim emitter_aim;  // its aiming (BdptLights::aim_triangle)
  const Wavelengths* wl = nullptr;  // the sample's (for shading the other side)

  bool infinite() const { return type == kLight && lp.infinite; }
  bool on_surface() const { return type == kSurface || (type == kLight && light.kind == BdptLights::kTriangle); }
  // The surface normal used for area conversions (0: a point or direction).
  Vec3f normal() const { return type == kSurface ? ng : lp.n; }
  // Whether a connection may end here: not on a delta direction (a
  // surface whose BSDF is all delta gives the connection 0 by its value).
  bool connectible() const { return type != kLight || !lp.delta_direction; }
  // Direction towards v from here (infinite vertices: along their direction).
  Vec3f towards(const Vertex& v) const {
    if (v.infinite()) return -v.lp.d;
    if (infinite()) return lp.d;
    return normalize(v.p - p);
  }
};

struct BdptIntegrator::Walk {
  std::vector<Vertex> camera, light;
  std::vector<BdptLanes::Bsdfs> bsdfs;  // proxy sampling: 4 per vertex, camera then light
  bool slots = false;                    // the vertices point into bsdfs
  Vertex sampled;  // the s = 1 / t = 1 strategies' own vertex (connect() clears it)
};

namespace {
// Channel 0's context under illuminant 0 (BdptLights' and shade()'s).
SpectralContext first_context(const BdptLanes& lanes) {
  SpectralContext c = lanes.ctx(0);
  c.emission = lanes.illuminant_spectra()[0];
  return c;
}
}  // namespace

BdptIntegrator::BdptIntegrator(const Scene& scene, const RayTracer& tracer, const LightSet& lights,
                               const SpectralContext& ctx, const EnvironmentMap* env_map, const CameraImportance& camera,
                               int max_depth)
    : BdptIntegrator(scene, tracer, {{ctx, &lights}}, {ctx.emission}, env_map, camera, max_depth, false) {}

BdptIntegrator::BdptIntegrator(const Scene& scene, const RayTracer& tracer, std::vector<BdptLanes::Channel> channels,
                               std::vector<const EmissionSpectrum*> illuminants, const EnvironmentMap* env_map,
                               const CameraImportance& camera, int max_depth, bool proxy_sampling)
    : scene_(scene), tracer_(tracer), lanes_(scene, std::move(channels), std::move(illuminants), proxy_sampling),
      lights_(lanes_.lights(0)), ctx_(first_context(lanes_)), emitters_(scene, lights_, ctx_, env_map, &tracer),
      camera_(camera), wavelengths_(scene_wavelengths(scene, lanes_.illuminant_spectra(), &lights_)), max_depth_(max_depth),
      light_rate_(light_subpath_rate(scene)) {
  // The subpaths apply Beer–Lambert only: a scattering medium would lose its
  // scattered light without a word (docs/bdpt.md).
  for (const Material& m : scene.materials)
    if (m.volume_scatter)
      throw Error("--integrator bdpt: KHR_materials_volume_scatter (material '" + m.name +
                  "') is rendered by the path tracer only");
}

namespace {

using Vertex = BdptIntegrator::Vertex;

}  // namespace

void BdptIntegrator::clear(Vertex& v) const {
  v.type = Vertex::kSurface;
  v.p = v.ng = v.wo = Vec3f{0, 0, 0};
  v.beta.reset(lanes_.lanes(), lanes_.illuminants(), Spectral(0));
  v.pdf_fwd = v.pdf_rev = 0;
  v.delta = v.disp_next = v.hero = false;
  v.light = BdptLights::Ref{};
  v.lp = BdptLights::Point{};
  v.light_pmf = 0;
  v.sh.reset();
  for (auto& o : v.other) o.reset();
  v.key = 0;
  v.has_eta = v.volume = false;
  v.eta = Spectral(1);
  v.sigma_wo.reset(lanes_.channels(), 1, Spectral(0));
  v.sigma_far.reset(lanes_.channels(), 1, Spectral(0));
  v.emitter = false;
  v.emitter_pmf = 0;
  v.emitter_aim = {};
  v.wl = nullptr;
  if (v.bsdfs)
    for (int k = 0; k < 4; ++k) v.bsdfs[k].reset();
}

namespace {

// Veach's shading-normal correction of adjoint transport (Veach 1997, 5.3;
// pbrt's CorrectShadingNormal): |wo·ns| |wi·ng| / (|wo·ng| |wi·ns|).
float shading_correction(const Vec3f& ns, const Vec3f& ng, const Vec3f& wo, const Vec3f& wi) {
  const float den = std::abs(dot(wo, ng)) * std::abs(dot(wi, ns));
  if (!(den > 0)) return 0;
  return std::abs(dot(wo, ns)) * std::abs(dot(wi, ng)) / den;
}

// shade()'s normal before its fallback (material.cpp): the normal map in
// the interpolated normal's tangent frame, else the interpolated normal.
Vec3f mapped_normal(const Scene& scene, const SurfacePoint& sp) {
  const Material& m = *sp.material;
  if (m.normal_texture.valid() && sp.tangent.w != 0) {
    const Vec4f t = sample_texture(scene.images[size_t(m.normal_texture.image)], m.normal_texture,
                                   sp.uv[m.normal_texture.texcoord]);
    const Vec3f tn{(2 * t.x - 1) * m.normal_scale, (2 * t.y - 1) * m.normal_scale, 2 * t.z - 1};
    const Frame tbn0 = Frame::from_normal_tangent(sp.ns, {sp.tangent.x, sp.tangent.y, sp.tangent.z});
    const Vec3f b = tbn0.t * sp.tangent.w;
    const Vec3f mapped = normalize(tbn0.s * tn.x + b * tn.y + tbn0.n * tn.z);
    if (finite(mapped)) return mapped;
  }
  return sp.ns;
}

int frame_key(const Vertex& v, const Vec3f& w) {
  const bool front = dot(v.sp.ng, w) >= 0;
  const float side = front ? 1.0f : -1.0f;
  return (front ? 0 : 2) + (dot(v.mapped * side, w) <= 1e-4f ? 1 : 0);
}

inline bool same(const Vec3f& a, const Vec3f& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

inline float ratio(float num, float den) { return den > 0 ? num / den : 0.0f; }

}  // namespace

const ShadingPoint& BdptIntegrator::side_of(const Vertex& v, const Vec3f& w) const {
  const int k = frame_key(v, w);
  if (k == v.key) return *v.sh;
  if (!v.other[k]) {
    // The relative IOR seen from w's side: a volume's inverts on the other
    // side, a thin wall's is the same from both.
    Spectral eta = v.eta;
    if (v.volume && (k & 2) != (v.key & 2))
      for (int j = 0; j < kSpectralSamples; ++j) eta[j] = 1.0f / eta[j];
    v.other[k].emplace(shade(scene_, ctx_, v.sp, w, *v.wl, Spectral(0), v.has_eta ? &eta : nullptr));
  }
  return *v.other[k];
}

const GltfBsdf& BdptIntegrator::bsdf_of(const Vertex& v, const Vec3f& w, int c) const {
  const ShadingPoint& s = side_of(v, w);
  if (!lanes_.proxy() || c == 0) return s.bsdf;  // one channel samples with its own
  BdptLanes::Bsdfs& b = v.bsdfs[frame_key(v, w)];
  if (!b.proxy) lanes_.build(s, *v.wl, b);
  return c < 0 ? *b.proxy : *b.own[c];
}

ChannelSpectra BdptIntegrator::light_factor(const Vertex& v, const Vec3f& w_out, float* pdf_wo) const {
  // f̂ · |w_out·ng|: the adjoint BSDF f*(wo, w_out) = f(w_out, wo) from
  // w_out's frame, its shading cosine, and Veach's correction.
  if (pdf_wo) *pdf_wo = 0;
  ChannelSpectra f = lanes_.channels_of(Spectral(0));
  // An opaque surface sends nothing to the side opposite wo: 0 without
  // shading that side (the value below would be 0 too, bitwise).
  if (dot(w_out, v.ng) < 0 && !v.sh->bsdf.has_transmission()) return f;
  const ShadingPoint& s = side_of(v, w_out);
  const Vec3f lo = s.frame.to_local(w_out), li = s.frame.to_local(v.wo);
  const bool crosses = dot(v.wo, s.ng) < 0;
  if (!(lo.z > 0) || crosses != (li.z < 0) || li.z == 0) return f;
  const float den = std::abs(dot(v.wo, v.ng));
  if (!(den > 0)) return f;
  const float scale = std::abs(li.z) * std::abs(dot(w_out, v.ng)) / den;
  if (!lanes_.proxy()) {
    f[0] = (pdf_wo ? s.bsdf.eval_pdf(lo, li, *pdf_wo) : s.bsdf.eval(lo, li)) * scale;
    return f;
  }
  if (pdf_wo) *pdf_wo = bsdf_of(v, w_out).pdf(lo, li);
  for (int c = 0; c < f.size(); ++c) f[c] = bsdf_of(v, w_out, c).eval(lo, li) * scale;
  return f;
}

ChannelSpectra BdptIntegrator::eval(const Vertex& v, const Vec3f& w_out, const Vec3f& w_in, float& pdf) const {
  const ShadingPoint& s = side_of(v, w_out);
  const Vec3f lo = s.frame.to_local(w_out), li = s.frame.to_local(w_in);
  const bool crosses = dot(w_in, s.ng) < 0;
  pdf = 0;
  ChannelSpectra f = lanes_.channels_of(Spectral(0));
  if (!(lo.z > 0) || crosses != (li.z < 0) || li.z == 0) return f;
  if (!lanes_.proxy()) {
    f[0] = s.bsdf.eval_pdf(lo, li, pdf);
    return f;
  }
  pdf = bsdf_of(v, w_out).pdf(lo, li);
  for (int c = 0; c < f.size(); ++c) f[c] = bsdf_of(v, w_out, c).eval(lo, li);
  return f;
}

float BdptIntegrator::pdf(const Vertex& v, const Vec3f& w_from, const Vec3f& w_to) const {
  const ShadingPoint& s = side_of(v, w_from);
  const Vec3f lo = s.frame.to_local(w_from), li = s.frame.to_local(w_to);
  const bool crosses = dot(w_to, s.ng) < 0;
  if (!(lo.z > 0) || crosses != (li.z < 0) || li.z == 0) return 0;
  return (lanes_.proxy() ? bsdf_of(v, w_from) : s.bsdf).pdf(lo, li);
}

namespace {

// A solid-angle pdf at `from` as an area pdf at `next` (infinite: unchanged).
float to_area(float pdf, const Vertex& from, const Vertex& next) {
  if (next.infinite()) return pdf;
  const Vec3f d = next.p - from.p;
  const float d2 = dot(d, d);
  if (!(d2 > 0)) return 0;
  if (next.on_surface()) pdf *= std::abs(dot(next.normal(), d)) / std::sqrt(d2);
  return pdf / d2;
}

}  // namespace

float BdptIntegrator::pdf_light(const Vertex& v, const Vertex& next) const {
  const Vec3f w = v.towards(next);
  if (v.infinite()) {
    float pdf = 1.0f / (kPi * emitters_.scene_radius() * emitters_.scene_radius());
    if (next.on_surface()) pdf *= std::abs(dot(next.normal(), w));
    return pdf;
  }
  float pdf_dir = 0;
  if (v.type == Vertex::kSurface) {
    // An emitter the camera subpath hit: as its light subpaths leave it.
    pdf_dir = emitters_.pdf_triangle_direction(v.p, v.sp.ng, v.sp.material->double_sided, w, v.emitter_aim);
  } else {
    pdf_dir = emitters_.pdf_direction(v.light, v.lp, w);
  }
  return to_area(pdf_dir, v, next);
}

float BdptIntegrator::pdf_light_origin(const Vertex& v) const {
  if (v.type == Vertex::kSurface) return v.sp.area > 0 ? v.emitter_pmf / v.sp.area : 0.0f;
  switch (v.light.kind) {
    case BdptLights::kEnvironment:
      return emitters_.pmf_environment() * emitters_.environment_pdf(-v.lp.d);
    case BdptLights::kTriangle:
      return v.light_pmf * v.lp.pdf_pos;
    default:
      return v.light_pmf;  // delta positions or directions
  }
}

float BdptIntegrator::pdf_area(const Vertex& v, const Vertex* prev, const Vertex& next) const {
  if (v.type == Vertex::kCamera) return to_area(camera_.pdf_direction(v.p, v.towards(next)), v, next);
  if (v.type == Vertex::kLight) return pdf_light(v, next);
  const Vec3f w_prev = prev ? v.towards(*prev) : v.wo;
  return to_area(pdf(v, w_prev, v.towards(next)), v, next);
}

ChannelSpectra BdptIntegrator::transmittance(const Vertex& v, const Vec3f& w, float distance) const {
  ChannelSpectra T = lanes_.channels_of(Spectral(1));
  if (v.type != Vertex::kSurface) return T;
  const ChannelSpectra& sigma = dot(w, v.ng) >= 0 ? v.sigma_wo : v.sigma_far;
  for (int c = 0; c < T.size(); ++c)
    if (!sigma[c].is_black()) T[c] = std::isinf(distance) ? Spectral(0) : beer_lambert(sigma[c], distance);
  return T;
}

bool BdptIntegrator::visible(const Vertex& a, const Vertex& b, uint64_t& rays) const {
  Ray r;
  r.d = a.towards(b);
  r.o = a.type == Vertex::kSurface ? offset_origin(a.p, a.ng, r.d) : a.p;
  r.tmin = 0;
  if (b.infinite()) {
    r.tmax = INFINITY;
  } else {
    const float d = length(b.p - r.o);
    r.tmax = d * (1.0f - 1e-4f);
  }
  ++rays;
  return !tracer_.occluded(r);
}

int BdptIntegrator::random_walk(Ray ray, const LaneSpectra& beta_start, float pdf_dir, bool from_infinite, Vertex* path,
                                int max_vertices, bool adjoint, const Wavelengths& wl, const Spectral* E,
                                PixelSampler& sampler, uint32_t block, uint64_t& rays) const {
  LaneSpectra beta = beta_start;
  const int C = lanes_.channels();
  int n = 1;
  bool hero = false;
  int nulls = 0, bounce = 0;
  Deferred<MediumStack> media;  // medium.h, engaged at the first medium entered
  auto top = [&]() -> const Medium* { return media ? media->top() : nullptr; };
  while (n < max_vertices) {
    sampler.start_dimension(block + uint32_t(bounce));
    Hit hit;
    ++rays;
    const bool found = tracer_.intersect(ray, hit);
    if (const Medium* md = top(); md && md->absorbing) {
      ChannelSpectra T = lanes_.channels_of(Spectral(1));
      for (int c = 0; c < C; ++c) T[c] = beer_lambert(md->sigma_a[c], found ? hit.t : INFINITY);
      beta *= T;
    }
    Vertex& prev = path[n - 1];
    if (!found) {
      // A camera subpath that escapes ends on the environment (unless the
      // camera ray itself escapes under --env-hidden).
      if (!adjoint && emitters_.has_environment() && (n > 1 || lights_.environment_visible())) {
        Vertex& v = path[n];
        clear(v);
        v.type = Vertex::kLight;
        v.light = {BdptLights::kEnvironment, 0};
        v.lp.infinite = true;
        v.lp.d = -ray.d;
        v.lp.Le = emitters_.environment(ray.d, wl, E[0]);  // lane 0's (connect() makes the others)
        v.light_pmf = emitters_.pmf_environment();
        v.beta = beta;
        v.hero = hero;
        v.pdf_fwd = prev.delta ? 1.0f : pdf_dir;
        v.wl = &wl;
        ++n;
      }
      break;
    }
    const SurfacePoint sp = surface_point(scene_, hit.instance, hit.primitive, hit.triangle, hit.u, hit.v);
    const Material& mat = *sp.material;
    const bool volume = bounds_volume(sp);
    const int mid = int(sp.material - scene_.materials.data());
    const bool front = dot(sp.ng, -ray.d) >= 0;
    Spectral eta_rel(1);
    bool has_eta = false;
    if (mat.transmits()) {
      if (volume && !front && media && media->find(mid) >= 0 && media->top()->material != mid) {
        // A false interface (medium.h): pass through.
        media->remove(mid);
        if (++nulls > kMaxNullCrossings) break;
        ray.o = offset_origin(sp.p, sp.ng, ray.d);
        ray.tmin = 0;
        ray.tmax = INFINITY;
        continue;
      }
      const Spectral nm = material_ior(mat, wl);
      const Spectral o = !volume || front ? (media ? media->ior() : Spectral(1))
                                          : (media ? media->ior_outside(mid) : Spectral(1));
      for (int j = 0; j < kSpectralSamples; ++j) eta_rel[j] = !volume || front ? nm[j] / o[j] : o[j] / nm[j];
      has_eta = true;
    }
    nulls = 0;
    Vertex& v = path[n];
    clear(v);
    v.type = Vertex::kSurface;
    v.hit = hit;
    v.sp = sp;
    v.p = sp.p;
    v.wo = -ray.d;
    v.wl = &wl;
    v.volume = volume;
    v.has_eta = has_eta;
    v.eta = eta_rel;
    if (const Medium* md = top(); md && md->absorbing)
      for (int c = 0; c < C; ++c) v.sigma_wo[c] = md->sigma_a[c];
    if (!volume) {
      v.sigma_far = v.sigma_wo;
    } else if (front) {
      lanes_.absorption(mat, wl, v.sigma_far);
    } else if (media) {
      if (const Medium* out = media->outside(mid); out && out->absorbing)
        for (int c = 0; c < C; ++c) v.sigma_far[c] = out->sigma_a[c];
    }
    v.sh.emplace(shade(scene_, ctx_, sp, v.wo, wl, E[0], has_eta ? &eta_rel : nullptr));
    v.ng = v.sh->ng;
    // shade()'s normal is the mapped one on wo's side unless it fell back
    // to the geometric normal: only then sample the normal map again.
    v.mapped = same(v.sh->frame.n, v.ng) ? mapped_normal(scene_, sp) : v.sh->frame.n * (front ? 1.0f : -1.0f);
    v.key = frame_key(v, v.wo);
    v.beta = beta;
    v.hero = hero;
    if (prev.delta) {
      v.pdf_fwd = 1;
    } else if (from_infinite && n == 1) {
      v.pdf_fwd = pdf_dir * std::abs(dot(v.ng, ray.d));  // the disk's density, projected
    } else {
      v.pdf_fwd = to_area(pdf_dir, prev, v);
    }
    if (!adjoint && !v.sh->emitted.is_black()) {
      v.emitter = true;
      v.emitter_pmf = emitters_.pmf_triangle(hit.instance, hit.primitive, hit.triangle);
      v.emitter_aim = emitters_.aim_triangle(hit.instance, hit.primitive, hit.triangle);
    }
    ++n;
    if (n >= max_vertices) break;

    // Scattering: the BSDF samples from wo's side (the proxy's decisions
    // for every channel, bdpt_lanes.h).
    const float u0 = sampler.next(), u1 = sampler.next(), u2 = sampler.next();
    const GltfBsdf& bsdf = lanes_.proxy() ? bsdf_of(v, v.wo) : v.sh->bsdf;
    const Vec3f wo_local = v.sh->frame.to_local(v.wo);
    const auto bs = bsdf.sample(wo_local, u0, u1, u2);
    if (!bs || !(bs->pdf > 0)) break;
    const Vec3f wi = v.sh->frame.to_world(bs->wi);
    const bool crosses = dot(wi, v.ng) < 0;
    if (crosses != (bs->wi.z < 0) || (crosses && !bsdf.has_transmission())) break;
    // Channel c's value of the sampled event (the sample's own without a proxy).
    auto value = [&](int c) { return lanes_.proxy() ? bsdf_of(v, v.wo, c).value_of(wo_local, *bs) : bs->f; };
    // The throughput's factor f·|cos|/pdf (importance: the adjoint BSDF).
    ChannelSpectra factor = lanes_.channels_of(Spectral(0));
    if (!adjoint) {
      for (int c = 0; c < C; ++c) factor[c] = value(c) * (std::abs(bs->wi.z) / bs->pdf);
    } else if (bs->delta) {
      // Smooth reflection is symmetric; a smooth refraction's radiance
      // carries 1/η², importance does not (Veach 1997, 5.2).
      for (int c = 0; c < C; ++c) {
        Spectral f = value(c);
        if (crosses && v.volume)
          for (int j = 0; j < kSpectralSamples; ++j) f[j] *= eta_rel[j] * eta_rel[j];
        factor[c] = f * (std::abs(bs->wi.z) * shading_correction(v.sh->frame.n, v.ng, v.wo, wi) / bs->pdf);
      }
    } else {
      factor = light_factor(v, wi) * (1.0f / bs->pdf);  // f*(wo, wi) = f(wi, wo) (Veach 1997, 3.7.6)
    }
    v.disp_next = crosses && bsdf.dispersive_transmission();
    if (bs->dispersive && !hero) {
      hero_lanes(factor);
      hero = true;
    } else if (hero) {
      hero_lanes(factor);
    }
    beta *= factor;
    v.delta = bs->delta;
    // The previous vertex's reverse pdf: sampled from here towards it.
    if (bs->delta) {
      prev.pdf_rev = 1;
    } else {
      const float rev = pdf(v, wi, v.wo);
      prev.pdf_rev = prev.type == Vertex::kLight && prev.lp.infinite ? rev : to_area(rev, v, prev);
    }
    if (!beta.alive()) break;
    if (crosses && volume) {
      if (front) {
        Medium m;
        m.material = mid;
        m.ior = material_ior(mat, wl);
        ChannelSpectra sigma;
        m.absorbing = lanes_.absorption(mat, wl, sigma);
        for (int c = 0; c < C; ++c) m.sigma_a[c] = sigma[c];
        if (!media) media.emplace();
        media->push(m);
      } else if (media) {
        media->remove(mid);
      }
    }
    if (bounce >= 3) {
      const float q = std::min(0.95f, beta.max());
      if (sampler.next() >= q) break;
      beta *= 1.0f / q;
    }
    pdf_dir = bs->pdf;
    ray.o = offset_origin(sp.p, v.ng, wi);
    ray.d = wi;
    ray.tmin = 0;
    ray.tmax = INFINITY;
    ++bounce;
  }
  return n;
}

LaneSpectra BdptIntegrator::connect(Vertex* light, int s, Vertex* camera, int t, const Wavelengths& wl,
                                    const Spectral* E, PixelSampler& sampler, uint64_t& rays, Vertex& sampled, float& px,
                                    float& py, Pdfs& pdfs) const {
  Vertex& pt = camera[t - 1];
  const LaneSpectra none = lanes_.lanes_of(Spectral(0));
  if (s == 0) {
    LaneSpectra L = pt.beta;
    if (pt.type == Vertex::kLight) return L *= lanes_.environment(-pt.lp.d, pt.lp.Le, wl, E), L;
    if (pt.type == Vertex::kSurface && pt.emitter) return L *= lanes_.surface(*pt.sh, *pt.sp.material, wl, E), L;
    return none;
  }
  if (pt.type == Vertex::kLight) return none;
  if (t == 1) {
    // Light tracing: the light vertex seen by the pinhole.
    const Vertex& qs = light[s - 1];
    if (qs.type != Vertex::kSurface || !qs.connectible()) return none;
    CameraImportance::Connection c;
    float u1 = 0, u2 = 0;
    if (camera_.has_lens()) {  // an aperture point (pinholes draw nothing)
      sampler.start_dimension(kLensBlock + uint32_t(s));
      u1 = sampler.next(), u2 = sampler.next();
    }
    if (!camera_.sample_Wi(qs.p, u1, u2, c)) return none;
    const Vec3f w = c.wi;
    if (dot(w, qs.ng) < 0 && qs.sh->bsdf.dispersive_transmission()) return none;
    clear(sampled);
    sampled.type = Vertex::kCamera;
    sampled.p = c.p;
    sampled.beta = lanes_.lanes_of(Spectral(c.We / c.pdf));
    // (Products in place: a bundle's copies cost one lane what a Spectral did.)
    LaneSpectra L = qs.beta;
    L *= light_factor(qs, w, &pdfs.light);
    L *= sampled.beta;
    if (L.is_black()) return L;
    L *= transmittance(qs, w, c.distance);
    if (L.is_black() || !visible(qs, sampled, rays)) return none;
    px = c.px, py = c.py;
    return L;
  }
  if (s == 1) {
    // A point on a light for the camera vertex (next-event estimation).
    if (pt.type != Vertex::kSurface || !pt.connectible()) return none;
    sampler.start_dimension(kConnectBlock + uint32_t(t));
    const float u0 = sampler.next(), u1 = sampler.next(), u2 = sampler.next();
    BdptLights::Ref r;
    float pmf = 0;
    if (!emitters_.choose(u0, r, pmf)) return none;
    clear(sampled);
    sampled.type = Vertex::kLight;
    sampled.light = r;
    sampled.light_pmf = pmf;
    sampled.wl = &wl;
    BdptLights::Point& lp = sampled.lp;
    if (!emitters_.sample_point(r, u1, u2, wl, E[0], lp)) return none;
    Vec3f w;
    float dist = INFINITY;
    switch (r.kind) {
      case BdptLights::kTriangle: {
        const Vec3f d = lp.p - pt.p;
        dist = length(d);
        if (!(dist > 0)) return none;
        w = d / dist;
        const float cos_l = std::abs(dot(lp.n, w));
        const float pdf_solid = pmf * lp.pdf_pos * dist * dist / cos_l;
        if (!(pdf_solid > 0) || !std::isfinite(pdf_solid)) return none;
        sampled.beta = light_lanes(r, lp, -w, dist, emitters_.triangle_Le(lp, -w, wl, E[0]), wl, E) / pdf_solid;
        break;
      }
      case BdptLights::kPunctual: {
        const Vec3f d = lp.p - pt.p;
        dist = length(d);
        if (!(dist > 0)) return none;
        w = d / dist;
        sampled.beta = light_lanes(r, lp, -w, dist, emitters_.punctual_Le(r, -w, dist, wl, E[0]), wl, E) / (pmf * dist * dist);
        break;
      }
      case BdptLights::kDirectional:
        w = -lp.d;
        sampled.beta = light_lanes(r, lp, lp.d, 0, lp.Le, wl, E) / pmf;
        break;
      case BdptLights::kEnvironment: {
        float pdf_env = 0;
        w = emitters_.sample_environment(u1, u2, pdf_env);
        if (!(pdf_env > 0)) return none;
        lp.d = -w;
        lp.Le = emitters_.environment(w, wl, E[0]);
        sampled.beta = lanes_.environment(w, lp.Le, wl, E) / (pmf * pdf_env);
        break;
      }
      default:
        return none;
    }
    sampled.p = lp.p;
    sampled.pdf_fwd = pdf_light_origin(sampled);
    if (dot(w, pt.ng) < 0 && pt.sh->bsdf.dispersive_transmission()) return none;
    LaneSpectra L = pt.beta;
    L *= eval(pt, pt.wo, w, pdfs.camera);
    L *= sampled.beta;
    L *= std::abs(dot(w, pt.sh->frame.n));
    if (L.is_black()) return L;
    L *= transmittance(pt, w, dist);
    if (L.is_black() || !visible(pt, sampled, rays)) return none;
    return L;
  }
  const Vertex& qs = light[s - 1];
  if (pt.type != Vertex::kSurface || qs.type != Vertex::kSurface || !pt.connectible() || !qs.connectible())
    return none;
  const Vec3f d = qs.p - pt.p;
  const float dist = length(d);
  if (!(dist > 0)) return none;
  const Vec3f w = d / dist;
  if ((dot(w, pt.ng) < 0 && pt.sh->bsdf.dispersive_transmission()) ||
      (dot(-w, qs.ng) < 0 && qs.sh->bsdf.dispersive_transmission()))
    return none;
  const ChannelSpectra fc = eval(pt, pt.wo, w, pdfs.camera);
  if (fc.is_black()) return none;
  const ChannelSpectra fl = light_factor(qs, -w, &pdfs.light);  // with its cosine at qs
  const float G = std::abs(dot(w, pt.sh->frame.n)) / (dist * dist);
  LaneSpectra L = pt.beta;
  L *= fc;
  L *= fl;
  L *= qs.beta;
  L *= G;
  if (L.is_black()) return L;
  L *= transmittance(pt, w, dist);
  if (L.is_black() || !visible(pt, qs, rays)) return none;
  return L;
}

LaneSpectra BdptIntegrator::light_lanes(const BdptLights::Ref& r, const BdptLights::Point& pt, const Vec3f& w,
                                        float dist, const Spectral& lane0, const Wavelengths& wl,
                                        const Spectral* E) const {
  if (lanes_.lanes() == 1) return lanes_.lanes_of(lane0);
  return lanes_.light(pt, emitters_.emission_factor(r, pt, w, dist), lane0, wl, E);
}

float BdptIntegrator::mis_weight(Vertex* light, int s, Vertex* camera, int t, Vertex& sampled,
                                 const Pdfs& pdfs) const {
  if (s + t == 2) return 1;
  constexpr int kMax = 256;
  if (s > kMax || t > kMax) return 0;
  // The vertices of this strategy: the sampled one replaces the light
  // subpath's start (s = 1) or the camera (t = 1).
  auto cam = [&](int i) -> const Vertex& { return t == 1 && i == 0 ? sampled : camera[i]; };
  auto lit = [&](int i) -> const Vertex& { return s == 1 && i == 0 ? sampled : light[i]; };
  float cf[kMax], cr[kMax], lf[kMax], lr[kMax];
  bool cd[kMax], cx[kMax], ld[kMax], lx[kMax];
  for (int i = 0; i < t; ++i) {
    const Vertex& v = cam(i);
    cf[i] = v.pdf_fwd, cr[i] = v.pdf_rev, cd[i] = v.delta, cx[i] = v.disp_next;
  }
  for (int i = 0; i < s; ++i) {
    const Vertex& v = lit(i);
    lf[i] = v.pdf_fwd, lr[i] = v.pdf_rev, ld[i] = v.delta, lx[i] = v.disp_next;
  }
  const Vertex& pt = cam(t - 1);
  const Vertex* ptm = t > 1 ? &cam(t - 2) : nullptr;
  const Vertex* qs = s > 0 ? &lit(s - 1) : nullptr;
  const Vertex* qsm = s > 1 ? &lit(s - 2) : nullptr;
  // The pdfs this connection changes (pbrt-v4's ScopedAssignments).
  // connect() computed two of them with the BSDF values (Pdfs).
  if (qs) lr[s - 1] = pdfs.camera >= 0 ? to_area(pdfs.camera, pt, *qs) : pdf_area(pt, ptm, *qs);
  cr[t - 1] = qs ? pdf_area(*qs, qsm, pt) : pdf_light_origin(pt);
  if (ptm) cr[t - 2] = qs ? pdf_area(pt, qs, *ptm) : pdf_light(pt, *ptm);
  if (qsm) lr[s - 2] = pdfs.light >= 0 ? to_area(pdfs.light, *qs, *qsm) : pdf_area(*qs, &pt, *qsm);
  cd[t - 1] = false;
  if (qs) ld[s - 1] = false;
  const bool delta_light = lit(0).type == Vertex::kLight && emitters_.is_delta(lit(0).light);
  // Sparse light subpaths (bdpt_subpath_rate.h): the pdf of a strategy
  // with s' >= 2 carries the rate q. rate(s'): q(s') / q(s), exactly 1
  // when q = 1 (so those images stay bitwise as they were).
  const float q = light_rate_, q_own = s >= 2 ? q : 1.0f;
  auto rate = [&](int s_other) { return (s_other >= 2 ? q : 1.0f) / q_own; };
  // Power heuristic: Σ (p_i / p_s)² over the other strategies.
  float sum = 0, ri = 1;
  for (int i = t - 1; i > 0; --i) {
    ri *= ratio(cr[i], cf[i]);
    if (!cd[i] && !cd[i - 1] && !cx[i - 1]) {
      const float r = ri * rate(s + t - i);
      sum += r * r;
    }
  }
  ri = 1;
  for (int i = s - 1; i >= 0; --i) {
    ri *= ratio(lr[i], lf[i]);
    const bool delta_before = i > 0 ? ld[i - 1] : delta_light;
    if (!ld[i] && !delta_before && (i == 0 || !lx[i - 1])) {
      const float r = ri * rate(i);
      sum += r * r;
    }
  }
  const float w = 1.0f / (1.0f + sum);
  return std::isfinite(w) ? w : 0.0f;
}

int BdptIntegrator::dispersion_split(const Vertex* light, int nl) const {
  // m: the first vertex with a dispersive BSDF, whatever it sampled. The
  // split subpaths restart there with an empty medium stack: only when no
  // vertex before m entered or left a volume.
  for (int m = 1; m < nl; ++m) {
    const Vertex& v = light[m];
    if (v.type != Vertex::kSurface) return -1;
    if (v.sh->bsdf.dispersive_transmission()) return m;
    if (m + 1 < nl && v.volume && dot(light[m + 1].p - v.p, v.ng) < 0) return -1;
  }
  return -1;
}

void BdptIntegrator::trace_split_lanes(Vertex* lit, Vertex* cam, int m, const Wavelengths& wl, PixelSampler& sampler,
                                       uint64_t& rays, SplatBuffer& splats) const {
  // Lane j's wavelength as the hero of its own continuation from vertex m
  // (the first with a dispersive BSDF): the same vertices 0 .. m - 1
  // (their scalars: the MIS weights'), vertex m traced again from the same
  // ray and shaded with the wavelengths turned so that λ_j is lane 0, its
  // scattering sampled afresh for λ_j (reflection or dispersive
  // refraction), and the walk continued (random numbers block kSplitBlock
  // + 1000 j). Each light vertex after m connects to the camera (t = 1)
  // with its own MIS weight and counts once, in lane 0 of the turned
  // wavelengths (λ_j); the subpath of λ_0, itself a free sample at m,
  // counts there in lane 0 only, once (radiance()). So every lane has one
  // continuation from m that does not depend on another lane's choice
  // there (a split conditioned on λ_0 having refracted would count each
  // lane's refraction with λ_0's probability). Light tracing is one
  // strategy: the 4 lanes by 4 subpaths have the expectation of the
  // 4× hero lane, strategy by strategy, so the others keep the 4× hero lane.
  const int max_light = max_depth_ + 1;
  const Vertex& prev = lit[m - 1];
  Ray ray;
  ray.d = -lit[m].wo;
  if (prev.type == Vertex::kSurface)
    ray.o = offset_origin(prev.p, prev.ng, ray.d);
  else
    ray.o = prev.light.kind == BdptLights::kTriangle ? offset_origin(prev.p, prev.lp.n, ray.d) : prev.p;
  ray.tmin = 0;
  ray.tmax = INFINITY;
  const LaneSpectra beta0 = lit[m].beta;
  const float pdf_m = lit[m].pdf_fwd;
  const bool from_infinite = m == 1 && prev.type == Vertex::kLight && prev.lp.infinite;
  const CmfTable& cmf = CmfTable::get();
  Vertex sampled;
  const int lanes = lanes_.lanes();
  for (int j = 1; j < kSpectralSamples; ++j) {
    Wavelengths wj;
    LaneSpectra beta = beta0;
    for (int k = 0; k < kSpectralSamples; ++k) {
      const int from = (k + j) % kSpectralSamples;
      wj.lambda[k] = wl.lambda[from], wj.pdf[k] = wl.pdf[from];
      for (int i = 0; i < lanes; ++i) beta[i][k] = beta0[i][from];
    }
    if (beta.is_black()) continue;
    Spectral Ej[kMaxBdptIlluminants];
    lanes_.illuminants_at(wj, Ej);
    // pdf_dir only sets vertex m's pdf_fwd, restored below (the same
    // points: the same area density).
    const int n = random_walk(ray, beta, 1.0f, from_infinite, lit + (m - 1), max_light - (m - 1), true, wj, Ej,
                              sampler, kSplitBlock + 1000 * uint32_t(j), rays);
    const int nl = (m - 1) + n;
    if (nl <= m) continue;
    lit[m].pdf_fwd = pdf_m;
    for (int s = m + 2; s <= nl; ++s) {
      if (s - 1 > max_depth_) break;  // depth s + 1 - 2
      if (only_s_ >= 0 && (s != only_s_ || only_t_ != 1)) continue;
      float px = 0, py = 0;
      Pdfs pdfs;
      LaneSpectra c = connect(lit, s, cam, 1, wj, Ej, sampler, rays, sampled, px, py, pdfs);
      if (c.is_black()) continue;
      if (only_s_ < 0) c *= mis_weight(lit, s, cam, 1, sampled, pdfs);
      if (light_rate_ < 1) c *= 1.0f / light_rate_;  // its light subpath's probability (s >= 3 here)
      for (int i = 0; i < lanes; ++i) {
        const Spectral ci = hero_lane(c[i]);
        if (!std::isfinite(ci[0])) continue;
        const Vec3 xyz = xyz_of_sample(ci, wj, cmf);
        const double v[3] = {xyz[0], xyz[1], xyz[2]};
        splats.add(px, py, v, i);
      }
    }
  }
}

void BdptIntegrator::radiance(Ray ray, const Wavelengths& wl, PixelSampler& sampler, uint64_t& rays, Spectral* L,
                              SplatBuffer& splats) const {
  thread_local Walk walk;
  const int max_camera = max_depth_ + 2, max_light = max_depth_ + 1;
  if (int(walk.camera.size()) < max_camera) walk.camera.resize(size_t(max_camera));
  if (int(walk.light.size()) < max_light) walk.light.resize(size_t(max_light));
  Vertex* cam = walk.camera.data();
  Vertex* lit = walk.light.data();
  // Proxy sampling: each vertex's slots for the proxy and channel BSDFs.
  // (The walk is the thread's: integrators of either kind may share it.)
  if (lanes_.proxy()) {
    if (walk.bsdfs.size() < size_t(max_camera + max_light) * 4) walk.bsdfs.resize(size_t(max_camera + max_light) * 4);
    for (int i = 0; i < max_camera; ++i) cam[i].bsdfs = &walk.bsdfs[size_t(i) * 4];
    for (int i = 0; i < max_light; ++i) lit[i].bsdfs = &walk.bsdfs[size_t(max_camera + i) * 4];
    walk.slots = true;
  } else if (walk.slots) {
    for (Vertex& v : walk.camera) v.bsdfs = nullptr;
    for (Vertex& v : walk.light) v.bsdfs = nullptr;
    walk.slots = false;
  }
  const int lanes = lanes_.lanes();
  Spectral E[kMaxBdptIlluminants];
  lanes_.illuminants_at(wl, E);
  for (int i = 0; i < lanes; ++i) L[i] = Spectral(0);

  // The camera subpath.
  clear(cam[0]);
  cam[0].type = Vertex::kCamera;
  cam[0].p = ray.o;
  cam[0].beta = lanes_.lanes_of(Spectral(1));
  const int nc = random_walk(ray, cam[0].beta, camera_.pdf_direction(ray.o, ray.d), false, cam, max_camera, false, wl, E,
                             sampler, kCameraBlock, rays);

  // The light subpath.
  int nl = 0;
  // Sparse light subpaths (bdpt_subpath_rate.h): traced with probability
  // light_rate_, by a number of its own block (drawn only when it is < 1).
  bool traced = true;
  if (light_rate_ < 1) {
    sampler.start_dimension(kRateBlock);
    traced = sampler.next() < light_rate_;
  }
  if (traced) {
    sampler.start_dimension(kLightBlock - 1);
    float u[7];
    for (float& x : u) x = sampler.next();
    BdptLights::Ref r;
    float pmf = 0;
    Vertex& l0 = lit[0];
    clear(l0);
    Vec3f dir;
    float pdf_dir = 0;
    LaneSpectra Le;  // every lane's emission of the start (black at the 4 wavelengths: no subpath)
    if (emitters_.choose(u[0], r, pmf) &&
        emitters_.sample_Le(r, u[1], u[2], u[3], u[4], u[5], u[6], wl, E[0], l0.lp, dir, pdf_dir) &&
        !(Le = r.kind == BdptLights::kEnvironment ? lanes_.environment(-l0.lp.d, l0.lp.Le, wl, E)
                                                  : light_lanes(r, l0.lp, dir, 0, l0.lp.Le, wl, E))
             .is_black()) {
      l0.type = Vertex::kLight;
      l0.light = r;
      l0.light_pmf = pmf;
      l0.p = l0.lp.p;
      l0.wl = &wl;
      l0.pdf_fwd = r.kind == BdptLights::kEnvironment ? pmf * pdf_dir : pdf_light_origin(l0);
      const float cos_l = r.kind == BdptLights::kTriangle ? std::abs(dot(l0.lp.n, dir)) : 1.0f;
      const float pdf = pmf * l0.lp.pdf_pos * pdf_dir;
      l0.beta = Le / (pmf * l0.lp.pdf_pos);
      nl = 1;
      if (pdf > 0 && std::isfinite(pdf)) {
        Ray lr;
        lr.o = r.kind == BdptLights::kTriangle ? offset_origin(l0.p, l0.lp.n, dir) : l0.p;
        lr.d = dir;
        const bool inf = l0.lp.infinite;
        nl = random_walk(lr, Le * (cos_l / pdf), inf ? l0.lp.pdf_pos : pdf_dir, inf, lit, max_light, true, wl, E,
                         sampler, kLightBlock, rays);
        if (r.kind == BdptLights::kPunctual && nl > 1) {
          // KHR_lights_punctual's range window, at the first hit's distance.
          const float win = light_range_window(length(lit[1].p - l0.p), scene_.lights[size_t(r.index)].range);
          for (int i = 1; i < nl; ++i) lit[i].beta *= win;
        }
      }
    }
  }

  // Every strategy.
  const CmfTable& cmf = CmfTable::get();
  Vertex& sampled = walk.sampled;
  // s = 1 samples its own light vertex: it runs even when the light
  // subpath did not start (an aimed direction a one-sided lamp does not
  // emit into, bdpt_lights.h), or its weight would be missing there.
  const int s_max = std::max(nl, 1);
  // A light subpath that reaches a dispersive surface at vertex m splits
  // there for light tracing (trace_split_lanes): after m its own t = 1
  // contributions count in lane 0 only, once.
  const int split = split_lanes_ ? dispersion_split(lit, nl) : -1;
  for (int t = 1; t <= nc; ++t)
    for (int s = 0; s <= s_max; ++s) {
      const int depth = s + t - 2;
      if ((s == 1 && t == 1) || depth < 0 || depth > max_depth_) continue;
      const bool only = only_s_ >= 0;
      if (only && (s != only_s_ || t != only_t_)) continue;
      float px = 0, py = 0;
      Pdfs pdfs;
      LaneSpectra c = connect(lit, s, cam, t, wl, E, sampler, rays, sampled, px, py, pdfs);
      if (c.is_black()) continue;
      if (!only) c *= mis_weight(lit, s, cam, t, sampled, pdfs);
      if (s >= 2 && light_rate_ < 1) c *= 1.0f / light_rate_;  // its light subpath's probability
      // A path with a dispersive refraction keeps lane 0, 4× (see the header).
      // After a split (trace_split_lanes) light tracing from vertex split on
      // counts lane 0 once: every other wavelength has its own continuation.
      const bool split_lane0 = t == 1 && split > 0 && s - 1 > split;
      const bool hero = cam[t - 1].hero || (s > 1 && lit[s - 1].hero);
      for (int i = 0; i < lanes; ++i) {
        Spectral ci = c[i];
        if (split_lane0)
          ci = hero_lane(ci);
        else if (hero)
          ci = hero_lane(ci) * 4.0f;
        bool finite = true;
        for (int j = 0; j < kSpectralSamples; ++j) finite = finite && std::isfinite(ci[j]);
        if (!finite) continue;
        if (t == 1) {
          const Vec3 xyz = xyz_of_sample(ci, wl, cmf);
          const double v[3] = {xyz[0], xyz[1], xyz[2]};
          splats.add(px, py, v, i);
        } else {
          L[i] += ci;
        }
      }
    }
  if (split > 0) trace_split_lanes(lit, cam, split, wl, sampler, rays, splats);
}

}  // namespace prism::render
