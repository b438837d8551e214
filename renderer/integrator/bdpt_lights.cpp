#include "renderer/integrator/bdpt_lights.h"

#include <algorithm>
#include <cmath>

#include "renderer/bsdf/microfacet.h"
#include "renderer/lights/environment_map.h"
#include "renderer/scene/spectral_inputs.h"

namespace prism::render {

namespace {

// A uniform point of the unit disk (polar; the density is all that matters).
void uniform_disk(float u1, float u2, float& x, float& y) {
  const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
  x = r * std::cos(phi), y = r * std::sin(phi);
}

// The colour record of a lamp's point (Point::rgb, bdpt_lanes.h).
void colour_of(const PunctualLight& L, BdptLights::Point& out) {
  for (int c = 0; c < 3; ++c) out.rgb[c] = L.color[c];
  out.scale = L.intensity;
  out.spectrum = L.emission_spectrum;
}

// Whether a point's colour emits at all (emitted_spectrum's zero test):
// the same for every uplift channel and illuminant.
bool emits(const BdptLights::Point& pt) {
  const float m = std::max({pt.rgb[0], pt.rgb[1], pt.rgb[2]});
  return m > 0 && pt.scale > 0;
}

float spot_falloff(const PunctualLight& L, const Vec3f& w) {
  if (L.type != LightType::Spot) return 1.0f;
  // KHR_lights_punctual's smooth falloff, as LightSet::sample_punctual.
  const float cd = dot(normalize(L.direction), w);
  const float scale = 1.0f / std::max(1e-3f, L.cos_inner - L.cos_outer);
  const float a = std::clamp((cd - L.cos_outer) * scale, 0.0f, 1.0f);
  return a * a;
}

}  // namespace

BdptLights::BdptLights(const Scene& scene, const LightSet& lights, const SpectralContext& ctx,
                       const EnvironmentMap* env_map, const RayTracer* tracer)
    : scene_(scene), lights_(lights), ctx_(ctx), env_map_(env_map) {
  std::vector<double> power;
  punctual_slot_.assign(scene.lights.size(), -1);
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const PunctualLight& L = scene.lights[i];
    if (L.type == LightType::Directional) {
      directional_.push_back(int(i));
      continue;
    }
    const float m = std::max({L.color[0], L.color[1], L.color[2]});
    punctual_slot_[i] = int(punctual_.size());
    punctual_.push_back(int(i));
    power.push_back(4.0 * kPi * std::max(0.0f, L.intensity) * std::max(0.0f, m));
  }
  tri_base_.resize(scene.instances.size());
  for (size_t ii = 0; ii < scene.instances.size(); ++ii) {
    const Mesh& mesh = scene.meshes[size_t(scene.instances[ii].mesh)];
    tri_base_[ii].assign(mesh.primitives.size(), -1);
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const MeshPrimitive& prim = mesh.primitives[pi];
      const Material& mat = scene.material(prim.material);
      if (!mat.is_emissive()) continue;
      tri_base_[ii][pi] = int(tris_.size());
      for (uint32_t t = 0; t < prim.triangle_count(); ++t) {
        // LightSet's power estimate: area × mean luminance of 4 points × π (× 2).
        double lum = 0;
        float area = 0;
        const float corners[4][2] = {{0, 0}, {1, 0}, {0, 1}, {1.0f / 3, 1.0f / 3}};
        for (const auto& c : corners) {
          const SurfacePoint sp = surface_point(scene, int(ii), int(pi), t, c[0], c[1], false);
          float e[3];
          emissive_rgb(scene, sp, e);
          lum += 0.25 * double(rgb_luminance(e));
          area = sp.area;
        }
        const double w = std::isfinite(area) ? double(area) * std::max(0.0, lum) * kPi * (mat.double_sided ? 2 : 1) : 0.0;
        tris_.push_back({int(ii), int(pi), t, mat.double_sided});
        power.push_back(w);
      }
    }
  }
  double total = 0;
  for (double p : power) cdf_.push_back(total += (p > 0 && std::isfinite(p) ? p : 0.0));
  pmf_.resize(power.size());
  for (size_t i = 0; i < power.size(); ++i) pmf_[i] = total > 0 ? float((cdf_[i] - (i ? cdf_[i - 1] : 0.0)) / total) : 0;
  infinite_ = int(lights.has_environment()) + int(directional_.size());
  const Bounds3f& b = scene.bounds;
  if (!b.empty()) {
    center_ = b.center();
    radius_ = std::max(1e-3f, 0.5f * length(b.diagonal()));
  }
  // The classes' shares (header): power with a robust part.
  const int classes = int(lights.has_environment()) + int(!directional_.empty()) + int(total > 0);
  if (classes) {
    const double r2 = double(radius_) * double(radius_);
    double p_env = lights.has_environment() ? 4.0 * kPi * kPi * r2 * std::max(0.0f, lights.environment_mean_luminance()) : 0;
    double p_dir = 0;
    for (int i : directional_) {
      const PunctualLight& L = scene.lights[size_t(i)];
      p_dir += kPi * r2 * std::max(0.0f, L.intensity) * std::max({0.0f, L.color[0], L.color[1], L.color[2]});
    }
    if (!std::isfinite(p_env)) p_env = 0;
    if (!std::isfinite(p_dir)) p_dir = 0;
    const double all = p_env + p_dir + total;
    const float robust = 1.0f / float(classes);
    // An infinite class: the mixture, never above its robust share (a
    // bright sky keeps the local lights' share); the local lights the rest.
    auto share = [&](bool present, double power) {
      if (!present) return 0.0f;
      if (!(total > 0)) return robust;  // no local lights: the robust shares
      return std::min(robust, float((1.0 - kRobust) * (power / all) + kRobust * double(robust)));
    };
    p_env_ = share(lights.has_environment(), p_env);
    const float dir_all = directional_.empty() ? 0 : share(true, p_dir);
    p_directional_ = directional_.empty() ? 0 : dir_all / float(directional_.size());
    p_bvh_ = total > 0 ? std::max(0.0f, 1.0f - p_env_ - dir_all) : 0;
  }
  build_aim(scene, tracer);
}

void BdptLights::build_aim(const Scene& scene, const RayTracer* tracer) {
  // Only worth it when some light subpaths can start elsewhere than at
  // the targets (AimTargets, bdpt_aim.h).
  if (!(p_bvh_ > 0) || !targets_.build(scene)) return;
  aim_.assign(pmf_.size(), Aim{});
  if (!tracer) {
    const int g = targets_.shared_group();
    for (Aim& a : aim_) a.group = g;
  } else {
    for (size_t j = 0; j < punctual_.size(); ++j) {
      if (!(pmf_[j] > 0)) continue;
      const PunctualLight& L = scene.lights[size_t(punctual_[j])];
      AimTargets::Origin o;
      o.p = L.position;
      if (L.type == LightType::Spot) o.axis = normalize(L.direction), o.cos_outer = std::clamp(L.cos_outer, -1.0f, 1.0f);
      aim_[j].group = targets_.add_group(scene, *tracer, {o});
      trace_other(scene, *tracer, aim_[j].group, {o}, &L);
    }
    // Triangle groups: the emissive triangles of one primitive, kAimPoints
    // stratified points over them by area.
    for (size_t ii = 0; ii < tri_base_.size(); ++ii)
      for (size_t pi = 0; pi < tri_base_[ii].size(); ++pi) {
        const int base = tri_base_[ii][pi];
        if (base < 0) continue;
        const Mesh& mesh = scene.meshes[size_t(scene.instances[ii].mesh)];
        const uint32_t n = mesh.primitives[pi].triangle_count();
        std::vector<double> area_cdf;
        double acc = 0;
        for (uint32_t t = 0; t < n; ++t) {
          const float a = surface_point(scene, int(ii), int(pi), t, 1.0f / 3, 1.0f / 3, false).area;
          area_cdf.push_back(acc += std::isfinite(a) && a > 0 ? double(a) : 0.0);
        }
        if (!(acc > 0)) continue;
        std::vector<AimTargets::Origin> points;
        for (int k = 0; k < kAimPoints; ++k) {
          const double target = (double(k) + 0.5) / kAimPoints * acc;
          const uint32_t t = std::min(n - 1, uint32_t(std::upper_bound(area_cdf.begin(), area_cdf.end(), target) - area_cdf.begin()));
          // a fixed point of the triangle (R2 sequence), uniform by area
          const float u1 = std::fmod(0.5f + 0.7548777f * float(k), 1.0f), u2 = std::fmod(0.5f + 0.5698403f * float(k), 1.0f);
          const float su = std::sqrt(u1);
          const SurfacePoint sp = surface_point(scene, int(ii), int(pi), t, 1.0f - su, u2 * su, false);
          AimTargets::Origin o;
          o.p = sp.p, o.ng = sp.ng, o.one_sided = !tris_[size_t(base) + t].double_sided;
          if (finite(o.p) && finite(o.ng)) points.push_back(o);
        }
        const int g = targets_.add_group(scene, *tracer, points);
        trace_other(scene, *tracer, g, points, nullptr);
        for (uint32_t t = 0; t < n; ++t) aim_[punctual_.size() + size_t(base) + t].group = g;
      }
  }
  choose_aim_shares();
}

// The own direction density of a light at p (normal n for a triangle) along
// unit w, without the aimed part: what pdf_direction mixes.
namespace {
float own_triangle(const Vec3f& n, bool double_sided, const Vec3f& w) {
  const float c = dot(n, w);
  return c <= 0 && !double_sided ? 0.0f : std::abs(c) * kInvPi * (double_sided ? 0.5f : 1.0f);
}
float own_punctual(const PunctualLight& L, const Vec3f& w) {
  if (L.type != LightType::Spot) return 1.0f / (4.0f * kPi);
  const float co = std::clamp(L.cos_outer, -1.0f, 1.0f);
  return dot(normalize(L.direction), w) < co ? 0.0f : 1.0f / (2.0f * kPi * std::max(1e-7f, 1.0f - co));
}
}  // namespace

void BdptLights::trace_other(const Scene& scene, const RayTracer& tracer, int group,
                             const std::vector<AimTargets::Origin>& points, const PunctualLight* light) {
  // o by a fixed stratified set of the light's own directions (about 256
  // per group): cosine-weighted about a triangle point's normal (a
  // double-sided one alternates its sides), uniform over a point light's
  // sphere or a spot's outer cone.
  if (group < 0 || points.empty()) return;
  if (group_other_.size() < targets_.group_count()) group_other_.resize(targets_.group_count(), -1.0f);
  if (targets_.is_shared(group)) return;  // several lights share it: unknown
  const int K = std::max(1, int(std::lround(std::sqrt(256.0 / double(points.size())))));
  int total = 0, scatter = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const AimTargets::Origin& o = points[i];
    for (int a = 0; a < K; ++a)
      for (int b = 0; b < K; ++b) {
        const float u1 = (float(a) + 0.5f) / float(K), u2 = (float(b) + 0.5f) / float(K);
        Vec3f w;
        if (light) {
          if (light->type == LightType::Spot) {
            const float co = std::clamp(light->cos_outer, -1.0f, 1.0f);
            const float z = 1.0f - u1 * (1.0f - co), s = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = 2.0f * kPi * u2;
            w = Frame::from_normal(normalize(light->direction)).to_world({s * std::cos(phi), s * std::sin(phi), z});
          } else {
            w = uniform_sphere(u1, u2);
          }
        } else {
          const Vec3f n = !o.one_sided && ((a + b) & 1) ? -o.ng : o.ng;
          w = Frame::from_normal(n).to_world(sample_cosine_hemisphere(u1, u2));
        }
        if (!finite(w)) continue;
        ++total;
        float t = 0;
        const Material* m = AimTargets::first_hit(scene, tracer, o.p, o.ng, w, t);
        if (m && !AimTargets::is_target(*m) && !AimTargets::absorbs(*m)) ++scatter;
      }
  }
  group_other_[size_t(group)] = total ? float(scatter) / float(total) : -1.0f;
}

void BdptLights::choose_aim_shares() {
  // f = E_aim[own / aim] (the own emission's share inside the aimed
  // density) and g = P_aim(own > 0), by a fixed quadrature of the aimed
  // density: each leaf of the light's group K × K stratified directions,
  // weighted by the leaf's weight, so the shares depend on the scene alone
  // (K = 1 when 3 × 3 would cost more than ~2e8 cone tests: many emissive
  // triangles).
  double work = 0;
  for (size_t j = 0; j < pmf_.size(); ++j)
    if (aim_[j].group >= 0) {
      const double leaves = double(targets_.leaves(aim_[j].group).size());
      work += leaves * leaves * 9.0;
    }
  const int K = work > 2e8 ? 1 : 3;
  for (size_t j = 0; j < pmf_.size(); ++j) {
    Aim& aim = aim_[j];
    aim.share = 0;
    if (!(pmf_[j] > 0) || aim.group < 0) continue;
    Vec3f p, n;
    bool ds = false;
    const PunctualLight* L = nullptr;
    if (j < punctual_.size()) {
      L = &scene_.lights[size_t(punctual_[j])];
      p = L->position;
    } else {
      const Tri& t = tris_[j - punctual_.size()];
      const SurfacePoint sp = surface_point(scene_, t.instance, t.primitive, t.tri, 1.0f / 3, 1.0f / 3, false);
      p = sp.p, n = sp.ng, ds = t.double_sided;
    }
    double f = 0, g = 0;
    const auto& leaves = targets_.leaves(aim.group);
    for (size_t li = 0; li < leaves.size(); ++li) {
      // The leaf's part of [0, 1): u0 in its middle picks it in sample().
      const AimTargets::Leaf& leaf = leaves[li];
      double lf = 0, lg = 0;
      for (int a = 0; a < K; ++a)
        for (int b = 0; b < K; ++b) {
          Vec3f w;
          const float u1 = (float(a) + 0.5f) / K, u2 = (float(b) + 0.5f) / K;
          if (!AimTargets::cone_direction(leaf.c, leaf.r, p, u1, u2, w)) continue;
          const float own = L ? own_punctual(*L, w) : own_triangle(n, ds, w), aimed = targets_.pdf(aim.group, p, w);
          if (!(aimed > 0) || !(own > 0)) continue;
          lf += double(own) / double(aimed);
          lg += 1;
        }
      f += double(leaf.weight) * lf / double(K * K);
      g += double(leaf.weight) * lg / double(K * K);
    }
    // The cost of aiming is the rest of the light's own emission, which
    // gets fewer subpaths: where that rest scatters nothing (o small: a
    // lamp in a black channel), f counts only as much as o does.
    const float o = size_t(aim.group) < group_other_.size() ? group_other_[size_t(aim.group)] : -1.0f;
    if (o >= 0) f = f + o > 0 ? f * o / (f + o) : 0.0;
    float share = kAimMax * float(g) * std::max(0.0f, 1.0f - float(f) / kAimFull);
    if (!(share >= kAimMin)) share = 0;
    aim.share = share;
    aims_ = aims_ || share > 0;
  }
}

BdptLights::Aim BdptLights::aim_of(const Ref& r) const {
  if (aim_.empty()) return {};
  if (r.kind == kPunctual) {
    const int s = r.index >= 0 && size_t(r.index) < punctual_slot_.size() ? punctual_slot_[size_t(r.index)] : -1;
    return s < 0 ? Aim{} : aim_[size_t(s)];
  }
  if (r.kind == kTriangle) return aim_[punctual_.size() + size_t(r.index)];
  return {};
}

BdptLights::Aim BdptLights::aim_triangle(int instance, int primitive, uint32_t tri) const {
  if (aim_.empty() || instance < 0 || size_t(instance) >= tri_base_.size()) return {};
  const int base = tri_base_[size_t(instance)][size_t(primitive)];
  if (base < 0) return {};
  return aim_[punctual_.size() + size_t(base) + tri];
}

float BdptLights::pdf_triangle_direction(const Vec3f& p, const Vec3f& n, bool double_sided, const Vec3f& w,
                                          const Aim& aim) const {
  return mix(own_triangle(n, double_sided, w), p, w, aim);
}

bool BdptLights::choose(float u, Ref& ref, float& pmf) const {
  if (u < p_env_) {
    ref = {kEnvironment, 0};
    pmf = p_env_;
    return true;
  }
  u -= p_env_;
  const float p_dir_all = p_directional_ * float(directional_.size());
  if (u < p_dir_all) {
    ref = {kDirectional, directional_[std::min(directional_.size() - 1, size_t(u / p_directional_))]};
    pmf = p_directional_;
    return true;
  }
  if (!(p_bvh_ > 0)) return false;
  const double target = double(std::min((u - p_dir_all) / p_bvh_, 0x1.fffffep-1f)) * cdf_.back();
  size_t j = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), target) - cdf_.begin());
  j = std::min(j, cdf_.size() - 1);
  pmf = p_bvh_ * pmf_[j];
  if (j < punctual_.size())
    ref = {kPunctual, punctual_[j]};
  else
    ref = {kTriangle, int(j - punctual_.size())};
  return pmf > 0;
}

float BdptLights::pmf_triangle(int instance, int primitive, uint32_t tri) const {
  if (instance < 0 || size_t(instance) >= tri_base_.size()) return 0;
  const int base = tri_base_[size_t(instance)][size_t(primitive)];
  if (base < 0) return 0;
  return p_bvh_ * pmf_[punctual_.size() + size_t(base) + tri];
}

float BdptLights::environment_pdf(const Vec3f& d) const {
  return env_map_ ? env_map_->pdf(d) : 1.0f / (4.0f * kPi);
}

Vec3f BdptLights::sample_environment(float u1, float u2, float& pdf) const {
  if (env_map_) return env_map_->sample(u1, u2, pdf);
  pdf = 1.0f / (4.0f * kPi);
  return uniform_sphere(u1, u2);
}

bool BdptLights::sample_point(const Ref& r, float u1, float u2, const Wavelengths& wl, const Spectral& E,
                              Point& out) const {
  out = Point{};
  switch (r.kind) {
    case kTriangle: {
      const Tri& t = tris_[size_t(r.index)];
      const float su = std::sqrt(u1);
      const SurfacePoint sp = surface_point(scene_, t.instance, t.primitive, t.tri, 1.0f - su, u2 * su, false);
      if (!(sp.area > 0)) return false;
      out.p = sp.p;
      out.n = sp.ng;
      out.pdf_pos = 1.0f / sp.area;
      out.double_sided = t.double_sided;
      out.instance = t.instance, out.primitive = t.primitive;
      emissive_rgb(scene_, sp, out.rgb);
      out.scale = 1;
      out.spectrum = sp.material->emission_spectrum;
      out.Le = emitted_spectrum(ctx_, out.rgb, 1.0f, wl,
                                emitter_emission(scene_.spectral.get(), sp.material->emission_spectrum, wl, E));  // both faces
      return emits(out);
    }
    case kPunctual: {
      const PunctualLight& L = scene_.lights[size_t(r.index)];
      out.p = L.position;
      out.pdf_pos = 1;
      out.delta_position = true;
      colour_of(L, out);
      out.Le = emitted_spectrum(ctx_, L.color, L.intensity, wl, emitter_emission(scene_.spectral.get(), L.emission_spectrum, wl, E));
      return emits(out);
    }
    case kDirectional: {
      const PunctualLight& L = scene_.lights[size_t(r.index)];
      out.infinite = out.delta_direction = true;
      out.d = normalize(L.direction);
      out.pdf_pos = 1.0f / (kPi * radius_ * radius_);
      colour_of(L, out);
      out.Le = emitted_spectrum(ctx_, L.color, L.intensity, wl, emitter_emission(scene_.spectral.get(), L.emission_spectrum, wl, E));
      return emits(out);
    }
    case kEnvironment: {
      out.infinite = true;
      out.pdf_pos = 1.0f / (kPi * radius_ * radius_);
      return true;  // the direction is the caller's
    }
    default:
      return false;
  }
}

float BdptLights::emission_factor(const Ref& r, const Point& pt, const Vec3f& w, float dist) const {
  if (r.kind == kTriangle) return dot(pt.n, w) <= 0 && !pt.double_sided ? 0.0f : 1.0f;
  if (r.kind == kPunctual) {
    const PunctualLight& L = scene_.lights[size_t(r.index)];
    return spot_falloff(L, w) * light_range_window(dist, L.range);
  }
  return 1;
}

Spectral BdptLights::triangle_Le(const Point& pt, const Vec3f& w, const Wavelengths&, const Spectral&) const {
  if (!(emission_factor({kTriangle, 0}, pt, w, 0) > 0)) return Spectral(0);
  return pt.Le;
}

Spectral BdptLights::punctual_Le(const Ref& r, const Vec3f& w, float dist, const Wavelengths& wl,
                                 const Spectral& E) const {
  const PunctualLight& L = scene_.lights[size_t(r.index)];
  const float f = emission_factor(r, Point{}, w, dist);
  if (!(f > 0)) return Spectral(0);
  return emitted_spectrum(ctx_, L.color, L.intensity, wl, emitter_emission(scene_.spectral.get(), L.emission_spectrum, wl, E)) * f;
}

float BdptLights::pdf_direction(const Ref& r, const Point& pt, const Vec3f& w) const {
  switch (r.kind) {
    case kTriangle:
      return pdf_triangle_direction(pt.p, pt.n, pt.double_sided, w, aim_of(r));
    case kPunctual:
      return mix(own_punctual(scene_.lights[size_t(r.index)], w), pt.p, w, aim_of(r));
    case kDirectional:
      return 1;
    case kEnvironment:
      return environment_pdf(-w);
    default:
      return 0;
  }
}

bool BdptLights::sample_Le(const Ref& r, float u1, float u2, float u3, float u4, float u5, float u6,
                           const Wavelengths& wl, const Spectral& E, Point& pt, Vec3f& dir, float& pdf_dir) const {
  if (!sample_point(r, u1, u2, wl, E, pt)) return false;
  const Aim aim = aim_of(r);
  const float share = aim.share;
  const bool aimed = share > 0 && u6 < share;
  switch (r.kind) {
    case kTriangle: {
      if (aimed) {
        if (!targets_.sample(aim.group, pt.p, u6 / share, u3, u4, dir)) return false;
        if (dot(pt.n, dir) <= 0 && !pt.double_sided) return false;  // not emitted that way
      } else {
        Vec3f local = sample_cosine_hemisphere(u3, u4);
        Vec3f n = pt.n;
        if (pt.double_sided && u5 < 0.5f) n = -n;
        dir = Frame::from_normal(n).to_world(local);
      }
      pdf_dir = pdf_direction(r, pt, dir);
      return pdf_dir > 0;
    }
    case kPunctual: {
      const PunctualLight& L = scene_.lights[size_t(r.index)];
      if (aimed) {
        if (!targets_.sample(aim.group, pt.p, u6 / share, u3, u4, dir)) return false;
      } else if (L.type == LightType::Spot) {
        const float co = std::clamp(L.cos_outer, -1.0f, 1.0f);
        const float z = 1.0f - u3 * (1.0f - co), s = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = 2.0f * kPi * u4;
        dir = Frame::from_normal(normalize(L.direction)).to_world({s * std::cos(phi), s * std::sin(phi), z});
      } else {
        dir = uniform_sphere(u3, u4);
      }
      pdf_dir = pdf_direction(r, pt, dir);
      const float falloff = spot_falloff(L, dir);
      pt.Le *= falloff;
      return pdf_dir > 0 && falloff > 0;
    }
    case kDirectional:
    case kEnvironment: {
      if (r.kind == kEnvironment) {
        float pdf = 0;
        const Vec3f to_light = sample_environment(u3, u4, pdf);
        if (!(pdf > 0)) return false;
        pt.d = -to_light;
        pt.Le = environment(to_light, wl, E);  // black: a sample all the same (sample_point)
        pdf_dir = pdf;
      } else {
        pdf_dir = 1;
      }
      // The disk of the bounding sphere facing the light, a radius behind it.
      float x, y;
      uniform_disk(u1, u2, x, y);
      const Frame f = Frame::from_normal(pt.d);
      pt.p = center_ + (f.s * x + f.t * y) * radius_ - pt.d * radius_;
      dir = pt.d;
      return true;
    }
    default:
      return false;
  }
}

}  // namespace prism::render
