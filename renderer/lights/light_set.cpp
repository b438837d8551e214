#include "renderer/lights/light_set.h"

#include <cctype>

#include "renderer/lights/environment_map.h"
#include "renderer/scene/spectral_inputs.h"
#include "common/error.h"
#include "common/hot_text.h"
#include "uplift/uplifter.h"

namespace prism::render {

LightSelection parse_light_selection(const std::string& name) {
  std::string n = name;
  for (char& c : n) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (n == "bvh") return LightSelection::Bvh;
  if (n == "power") return LightSelection::Power;
  throw Error("--light-sampler: '" + name + "' is not one of bvh, power");
}

namespace {

bool inside(const Bounds3f& b, const Vec3f& p) {
  return p.x >= b.lo.x && p.y >= b.lo.y && p.z >= b.lo.z && p.x <= b.hi.x && p.y <= b.hi.y && p.z <= b.hi.z;
}

// Every primitive of a closed convex mesh opaque: nothing passes its shell
// (no transmission, no alpha cut-outs), so from outside nothing reaches
// its inside.
bool opaque_shell(const Scene& scene, const Mesh& mesh) {
  if (mesh.self_shadow != SelfShadow::NeverFacingOut && mesh.self_shadow != SelfShadow::NeverFacingIn) return false;
  for (const MeshPrimitive& prim : mesh.primitives) {
    const Material& m = scene.material(prim.material);
    if (m.transmits() || m.alpha_mode != AlphaMode::Opaque) return false;
  }
  return true;
}

}  // namespace

LightSet::LightSet(const Scene& scene, const SpectralContext& ctx, bool environment, float env_strength,
                   const EnvironmentMap* env_map, bool env_hidden, LightSelection selection, const Vec3f* viewer)
    : scene_(scene), ctx_(ctx),
      env_(environment && (env_map ? env_map->emits() : env_strength > 0)), env_strength_(env_strength),
      env_map_(env_map), env_hidden_(env_hidden), selection_(selection) {
  std::vector<LightBounds> bounds;
  // Point and spot lights: power 4π I max(colour) (pbrt-v4 uses 4π I for
  // spots too: conservative, the cone is in the bounds).
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const PunctualLight& L = scene.lights[i];
    if (!L.visible) continue;  // KHR_node_visibility
    if (L.type == LightType::Directional) {
      directional_.push_back(int(i));
      continue;
    }
    punctual_.push_back(int(i));
    LightBounds b;
    b.bounds.extend(L.position);
    const float m = std::max(std::max(L.color[0], L.color[1]), L.color[2]);
    b.phi = 4 * kPi * std::max(0.0f, L.intensity) * std::max(0.0f, m);
    if (L.type == LightType::Spot) {
      b.w = normalize(L.direction);
      b.cos_theta_o = L.cos_inner;
      b.cos_theta_e = std::cos(std::max(0.0f, std::acos(std::clamp(L.cos_outer, -1.0f, 1.0f)) -
                                                   std::acos(std::clamp(L.cos_inner, -1.0f, 1.0f))));
    } else {
      b.cos_theta_o = -1;  // every direction
      b.cos_theta_e = 0;
    }
    bounds.push_back(b);
  }
  std::vector<int> group(bounds.size(), -1);
  int primitives = 0;
  tri_base_.resize(scene.instances.size());
  for (size_t ii = 0; ii < scene.instances.size(); ++ii) {
    const Instance& inst = scene.instances[ii];
    const Mesh& mesh = scene.meshes[size_t(inst.mesh)];
    tri_base_[ii].assign(mesh.primitives.size(), -1);
    for (size_t pi = 0; pi < mesh.primitives.size() && inst.visible; ++pi) {
      const MeshPrimitive& prim = mesh.primitives[pi];
      const Material& mat = scene.material(prim.material);
      if (!mat.is_emissive()) continue;
      tri_base_[ii][pi] = int(tris_.size());
      Emitter em;
      for (int c = 0; c < 3; ++c) em.rgb[c] = mat.emissive[c];
      em.instance = int(ii), em.primitive = int(pi);
      em.double_sided = mat.double_sided;
      em.textured = mat.emissive_texture.valid();
      em.mirrored = inst.mirrored;
      em.self_shadow = mesh.self_shadow;
      em.shadow_bit = inst.shadow_bit;
      if (mesh.self_shadow == SelfShadow::NeverFacingOut || mesh.self_shadow == SelfShadow::NeverFacingIn) {
        // The world bounds of every vertex of the mesh (all its parts make the body).
        for (const MeshPrimitive& part : mesh.primitives)
          for (const Vec3f& v : part.positions) em.body.extend(inst.xf.point(v));
        const Vec3f margin = em.body.diagonal() * 1e-3f + Vec3f{1e-6f, 1e-6f, 1e-6f};
        em.body.lo = em.body.lo - margin, em.body.hi = em.body.hi + margin;
      }
      em.blocks_far_side = mat.double_sided && !em.body.empty() && opaque_shell(scene, mesh);
      em.spectrum = mat.emission_spectrum;
      const bool outward_only = em.blocks_far_side && viewer && !inside(em.body, *viewer);
      emitters_.push_back(em);
      const int this_group = primitives++;
      for (uint32_t t = 0; t < prim.triangle_count(); ++t) {
        // Power ∝ area × estimated emitted luminance (from the emissive
        // texture at the corners and centroid) × π (× 2 double-sided); a
        // triangle whose samples are all black gets power 0 and is left to
        // BSDF sampling (its selection pmf is 0 in the MIS weights too, so
        // the estimate stays unbiased).
        double lum = 0;
        float area = 0;
        LightBounds b;
        Vec3f corner[3];
        const float corners[4][2] = {{0, 0}, {1, 0}, {0, 1}, {1.0f / 3, 1.0f / 3}};
        for (int k = 0; k < 4; ++k) {
          const SurfacePoint sp = surface_point(scene, int(ii), int(pi), t, corners[k][0], corners[k][1], false);
          float e[3];
          emissive_rgb(scene, sp, e);
          lum += 0.25 * double(rgb_luminance(e));
          area = sp.area;
          b.bounds.extend(sp.p);
          b.w = sp.ng;
          if (k < 3) corner[k] = sp.p;
        }
        TriLight tl;
        // Vertex 0 at (b1, b2) = (0, 0), vertex 1 at (1, 0), vertex 2 at (0, 1).
        tl.p0 = corner[0], tl.e1 = corner[1] - corner[0], tl.e2 = corner[2] - corner[0];
        tl.emitter = int32_t(emitters_.size() - 1), tl.tri = t;
        const double w = std::isfinite(area) && finite(b.bounds.lo) && finite(b.bounds.hi)
                             ? double(area) * std::max(0.0, lum) * kPi * (mat.double_sided ? 2 : 1)
                             : 0.0;
        b.phi = float(w);
        b.w = normalize(b.w);
        b.cos_theta_o = 1;
        b.cos_theta_e = 0;
        b.two_sided = mat.double_sided && !outward_only;
        if (outward_only && mesh.self_shadow == SelfShadow::NeverFacingIn) b.w = -b.w;  // its back faces out
        tris_.push_back(tl);
        bounds.push_back(b);
        group.push_back(this_group);
      }
    }
  }
  double total = 0;
  std::vector<double> cdf;
  cdf.reserve(bounds.size());
  for (const LightBounds& b : bounds) {
    total += b.phi > 0 && std::isfinite(b.phi) ? double(b.phi) : 0.0;
    cdf.push_back(total);
  }
  if (total > 0) {
    bvh_power_.resize(bounds.size());
    double prev = 0;
    for (size_t i = 0; i < bounds.size(); ++i) {
      bvh_power_[i] = float((cdf[i] - prev) / total);
      // The power CDF keeps only lights with power: an emissive texture
      // black over most of its mesh (DamagedHelmet: 374 of 46k triangles
      // emit) would otherwise make every choice a binary search of the
      // whole mesh. upper_bound never lands on a zero-power entry of the
      // full CDF, so the choice is the same.
      if (cdf[i] > prev) power_cdf_.push_back(cdf[i]), power_light_.push_back(int32_t(i));
      prev = cdf[i];
    }
    if (selection_ == LightSelection::Bvh) {
      bvh_ = LightBvh(bounds, group);
      std::vector<TriLight> by_slot(bvh_.order().size());
      for (size_t s = 0; s < by_slot.size(); ++s) {
        TriLight& r = by_slot[s];
        if (const size_t l = size_t(bvh_.order()[s]); l >= punctual_.size())
          r = tris_[l - punctual_.size()];
        else
          r.emitter = -1 - int32_t(l);
        const LightBvh::AliasEntry a = bvh_.alias(int(s));
        r.q = a.q, r.other = a.other, r.share = a.share;
      }
      triangles_ = tris_.size();
      tris_ = std::move(by_slot);
    } else {
      triangles_ = tris_.size();
    }
  } else {
    tris_.clear();
    punctual_.clear();
    for (auto& v : tri_base_) std::fill(v.begin(), v.end(), -1);
  }
  const int infinite = int(env_) + int(directional_.size());
  const int shares = infinite + int(!bvh_power_.empty());
  if (shares) {
    const float share = 1.0f / float(shares);
    p_env_ = env_ ? share : 0;
    p_directional_ = directional_.empty() ? 0 : share;
    p_bvh_ = bvh_power_.empty() ? 0 : share;
  }
}

float LightSet::environment_mean_luminance() const {
  if (!env_) return 0;
  return env_map_ ? env_map_->mean_luminance() : env_strength_;
}

Spectral LightSet::environment(const Vec3f& d, const Wavelengths& wl, const Spectral& E) const {
  if (!env_) return Spectral(0);
  if (!env_map_) return E * env_strength_;
  if (env_map_->spectral()) return env_map_->spectral_radiance(d, wl);
  float rgb[3];
  env_map_->radiance(d, rgb);
  return emitted_spectrum(ctx_, rgb, 1.0f, wl, E);
}

float LightSet::pdf_environment(const Vec3f& n, const Vec3f& wi) const {
  if (!env_) return 0;
  if (env_map_) return p_env_ * env_map_->pdf(wi);
  return p_env_ * std::max(0.0f, dot(n, wi)) * kInvPi;
}

float LightSet::bvh_light_pmf(const Vec3f& p, const Vec3f& n, int i) const {
  if (bvh_power_.empty() || i < 0 || size_t(i) >= bvh_power_.size()) return 0;
  return selection_ == LightSelection::Bvh ? bvh_.pmf(p, n, i) : bvh_power_[size_t(i)];
}

PRISM_HOT bool LightSet::start_bvh(const Vec3f& p, const Vec3f& n, float u, Choice& c) const {
  if (bvh_power_.empty()) return false;
  if (selection_ == LightSelection::Bvh) {
    if (!bvh_.descend(p, n, u, c.leaf)) return false;
    // The slot the alias table starts from (alias_slot): its record holds
    // the table's entry and, mostly, the light.
    __builtin_prefetch(&tris_[size_t(LightBvh::alias_start(c.leaf))]);
    return true;
  }
  BvhChoice& l = c.light;
  const double target = double(u) * power_cdf_.back();
  size_t j = size_t(std::upper_bound(power_cdf_.begin(), power_cdf_.end(), target) - power_cdf_.begin());
  j = std::min(j, power_cdf_.size() - 1);  // rounding past the end: the last light with power
  const size_t k = size_t(power_light_[j]);
  l.pmf = bvh_power_[k];
  // Power selection keeps tris_ in light order, after the punctual lights.
  if (k < punctual_.size())
    l.punctual = int(k);
  else
    l.tri = int(k - punctual_.size());
  return l.pmf > 0;
}

PRISM_HOT void LightSet::finish_bvh(const Choice& c, BvhChoice& out) const {
  if (selection_ != LightSelection::Bvh) {
    out = c.light;
    return;
  }
  // The leaf's alias table, read from the slots' own records
  // (LightBvh::choose's choice and share, one cache line).
  const int slot =
      LightBvh::alias_slot(c.leaf, [&](int i) { return std::pair(tris_[size_t(i)].q, tris_[size_t(i)].other); });
  const TriLight& r = tris_[size_t(slot)];
  out.pmf = c.leaf.prob * r.share;
  if (r.emitter < 0)
    out.punctual = -1 - r.emitter;
  else
    out.tri = slot;
}

PRISM_HOT float LightSet::pdf_triangle(int instance, int primitive, uint32_t tri, const Vec3f& p_ref,
                                       const Vec3f& n_ref, const SurfacePoint& sl) const {
  if (triangles_ == 0) return 0;
  const int base = tri_base_[size_t(instance)][size_t(primitive)];
  if (base < 0) return 0;
  const float pmf = bvh_light_pmf(p_ref, n_ref, int(punctual_.size()) + base + int(tri));
  if (!(pmf > 0)) return 0;
  const Vec3f d = sl.p - p_ref;
  const float dist2 = dot(d, d);
  const float cos_l = std::abs(dot(sl.ng, d)) / std::sqrt(dist2);
  if (!(cos_l > 0) || !(sl.area > 0)) return 0;
  return p_bvh_ * pmf * dist2 / (cos_l * sl.area);
}

bool LightSet::resolve(LightSample& s, const Wavelengths& wl, const Spectral& E) const {
  if (!s.pending) return true;
  s.pending = false;
  if (s.env_spectral) {
    s.Li = env_map_->spectral_radiance(s.wi, wl);
    return !s.Li.is_black();
  }
  s.Li = emitted_spectrum(ctx_, s.rgb, s.scale, wl, emitter_emission(scene_.spectral.get(), s.spectrum, wl, E));
  s.Li *= s.factor[0];
  s.Li *= s.factor[1];
  return !s.Li.is_black();
}

bool LightSet::sample_punctual(const PunctualLight& L, const Vec3f& p, float pmf, LightSample& out) const {
  // Li = emitted_spectrum(color, intensity) × window / d² × spot falloff².
  out.factor[0] = out.factor[1] = 1.0f;
  if (L.type == LightType::Directional) {
    out.wi = -L.direction;
    out.distance = INFINITY;
  } else {
    const Vec3f d = L.position - p;
    const float dist2 = dot(d, d);
    if (!(dist2 > 0)) return false;
    out.distance = std::sqrt(dist2);
    out.wi = d / out.distance;
    out.factor[0] = light_range_window(out.distance, L.range) / dist2;
    if (L.type == LightType::Spot) {
      // KHR_lights_punctual's recommended smooth falloff.
      const float cd = dot(L.direction, -out.wi);
      const float scale = 1.0f / std::max(1e-3f, L.cos_inner - L.cos_outer);
      const float a = std::clamp((cd - L.cos_outer) * scale, 0.0f, 1.0f);
      out.factor[1] = a * a;
    }
  }
  out.pdf = pmf;
  out.delta = true;
  // Black for certain (emitted_spectrum gives 0 for these): no uplift.
  const float m = std::max(std::max(L.color[0], L.color[1]), L.color[2]);
  if (!(m > 0) || !(L.intensity > 0) || out.factor[0] == 0 || out.factor[1] == 0 || !(pmf > 0)) return false;
  for (int c = 0; c < 3; ++c) out.rgb[c] = L.color[c];
  out.scale = L.intensity;
  out.spectrum = L.emission_spectrum;
  out.env_spectral = false;
  out.pending = true;
  return true;
}

PRISM_HOT bool LightSet::sample_triangle(size_t k, const Vec3f& p, float pmf, float u1, float u2, LightSample& out) const {
  const TriLight& t = tris_[k];
  const Emitter& em = emitters_[size_t(t.emitter)];
  const float su = std::sqrt(u1);
  const float b1 = 1.0f - su, b2 = u2 * su;  // barycentrics of vertices 1, 2
  const Vec3f pl = t.p0 + t.e1 * b1 + t.e2 * b2;
  const Vec3f d = pl - p;
  const float dist2 = dot(d, d);
  if (!(dist2 > 0)) return false;
  out.distance = std::sqrt(dist2);
  out.wi = d / out.distance;
  // surface_point's area and geometric normal, from the same edges.
  const Vec3f c = cross(t.e1, t.e2);
  const float area = 0.5f * length(c);
  const Vec3f ng = normalize(em.mirrored ? -c : c);
  const float cos_l = dot(ng, -out.wi);
  if (cos_l <= 0 && !em.double_sided) return false;
  // The inner side of a double-sided, opaque, closed convex emitter, seen
  // from outside its bounds: the shadow ray would end on the body's near
  // side (not culled: double-sided), so the
  // sample contributes nothing; skip the ray (a double-sided Blender
  // sphere draws such triangles for half its samples: the light BVH's
  // two-sided bounds cannot tell them apart; docs/measurements/light-sampling.md).
  // The pdf is unchanged: the sample is drawn as before and is zero.
  if (em.blocks_far_side &&
      ((em.self_shadow == SelfShadow::NeverFacingOut && cos_l < 0) ||
       (em.self_shadow == SelfShadow::NeverFacingIn && cos_l > 0)) &&
      !inside(em.body, p))
    return false;
  // A shadow ray to a planar emitter, or to the side of a convex one that
  // faces the receiver, cannot be blocked by that emitter: skip its BVH.
  if (em.shadow_bit &&
      (em.self_shadow == SelfShadow::Never || (em.self_shadow == SelfShadow::NeverFacingOut && cos_l > 0) ||
       (em.self_shadow == SelfShadow::NeverFacingIn && cos_l < 0)))
    out.shadow_mask = ~em.shadow_bit;
  // pdf_triangle(..., p, n, sl) without walking the BVH again (the same
  // product of the same factors).
  const float cos_abs = std::abs(cos_l);
  if (!(cos_abs > 0) || !(area > 0)) return false;
  out.pdf = p_bvh_ * pmf * dist2 / (cos_abs * area);
  if (!(out.pdf > 0)) return false;
  if (em.textured) {
    const SurfacePoint sl = surface_point(scene_, em.instance, em.primitive, t.tri, b1, b2, false);
    emissive_rgb(scene_, sl, out.rgb);
  } else {
    for (int c = 0; c < 3; ++c) out.rgb[c] = em.rgb[c];
  }
  out.delta = false;
  if (!(std::max(std::max(out.rgb[0], out.rgb[1]), out.rgb[2]) > 0)) return false;  // emitted_spectrum: 0
  out.scale = 1.0f;
  out.factor[0] = out.factor[1] = 1.0f;
  out.spectrum = em.spectrum;
  out.env_spectral = false;
  out.pending = true;
  return true;
}

PRISM_HOT LightSet::Choice LightSet::choose(const Vec3f& p, const Vec3f& n, float u0) const {
  Choice c;
  // Pick a share with u0, then reuse the remainder of u0 inside it.
  if (u0 < p_env_) {
    c.kind = Choice::kEnvironment;
    return c;
  }
  u0 -= p_env_;
  const float p_dir_all = p_directional_ * float(directional_.size());
  if (u0 < p_dir_all) {
    c.kind = Choice::kDirectional;
    c.directional = int(std::min(directional_.size() - 1, size_t(u0 / p_directional_)));
    return c;
  }
  if (!(p_bvh_ > 0)) return c;
  const float u = std::min((u0 - p_dir_all) / p_bvh_, 0x1.fffffep-1f);
  if (start_bvh(p, n, u, c)) c.kind = Choice::kBvh;
  return c;
}

PRISM_HOT bool LightSet::sample_direction(const Choice& choice, const Vec3f& p, const Vec3f& n, const Wavelengths&,
                                          const Spectral& E, float u1, float u2, LightSample& out) const {
  out.pending = false;
  out.shadow_mask = ~0u;
  if (choice.kind == Choice::kEnvironment) {
    out.distance = INFINITY;
    out.delta = false;
    if (env_map_) {
      float pdf = 0;
      out.wi = env_map_->sample(u1, u2, pdf);
      out.pdf = p_env_ * pdf;
      if (!(out.pdf > 0)) return false;
      env_map_->radiance(out.wi, out.rgb);
      if (!(std::max(std::max(out.rgb[0], out.rgb[1]), out.rgb[2]) > 0)) return false;
      out.scale = 1.0f;
      out.factor[0] = out.factor[1] = 1.0f;
      out.spectrum = -1;
      out.env_spectral = env_map_->spectral();
      out.pending = true;
      return true;
    }
    const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
    const Vec3f local{r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u1))};
    out.wi = Frame::from_normal(n).to_world(local);
    out.pdf = pdf_environment(n, out.wi);
    out.Li = E * env_strength_;
    return out.pdf > 0;
  }
  if (choice.kind == Choice::kDirectional)
    return sample_punctual(scene_.lights[size_t(directional_[size_t(choice.directional)])], p, p_directional_, out);
  if (choice.kind != Choice::kBvh) return false;
  BvhChoice c;
  finish_bvh(choice, c);
  if (c.punctual >= 0) return sample_punctual(scene_.lights[size_t(punctual_[size_t(c.punctual)])], p, p_bvh_ * c.pmf, out);
  return sample_triangle(size_t(c.tri), p, c.pmf, u1, u2, out);
}

}  // namespace prism::render
