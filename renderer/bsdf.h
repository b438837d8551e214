#pragma once
// The glTF metallic-roughness BSDF (glTF 2.0 spec, Appendix B), per
// wavelength:
//   f = (1 - m) [ (1 - F̄_d(wo)) c / π + F_d · S ] + m · F_m · S
// with S = D G2 / (4 |n·wo| |n·wi|) (GGX, height-correlated Smith), α = r²,
// F_d = s · Schlick(0.04, v·h) the dielectric Fresnel (s: KHR_materials_
// specular factor, 1 by default), F_m = Schlick(c, v·h) the metal Fresnel,
// c the uplifted base colour. Together F = Schlick(mix(0.04, c, m)) as the
// spec writes it, with one change: the diffuse lobe is weighted by
// 1 - F̄_d(wo), the average of F_d over the visible normals seen from wo,
// instead of the spec's per-direction 1 - F_d(v·h). The spec's form
// reflects up to ~15% more energy than arrives at grazing angles; this one
// provably conserves energy (the specular albedo is ≤ F̄_d because
// G2 ≤ G1), and matches the spec's look elsewhere.
// Directions are in the shading frame (z = normal); reflection only.
#include <cmath>
#include <optional>

#include "renderer/math.h"
#include "renderer/spectral.h"

namespace prism::render {

namespace detail {
inline float schlick_weight(float cos_theta) {
  const float m = std::clamp(1.0f - cos_theta, 0.0f, 1.0f);
  const float m2 = m * m;
  return m2 * m2 * m;
}
}  // namespace detail

struct BsdfSample {
  Vec3f wi;
  Spectral f;     // BSDF value (without the cosine)
  float pdf = 0;  // solid angle
};

class MetalRoughBsdf {
 public:
  MetalRoughBsdf(const Spectral& base_color, float metallic, float roughness, float specular = 1.0f);

  Spectral eval(Vec3f wo, Vec3f wi) const;
  float pdf(Vec3f wo, Vec3f wi) const;
  // eval() and pdf() together (they share the half vector and D): the same
  // values as the two calls.
  Spectral eval_pdf(Vec3f wo, Vec3f wi, float& pdf) const;
  // u: three uniform numbers (lobe choice, two for the direction).
  std::optional<BsdfSample> sample(Vec3f wo, float u0, float u1, float u2) const;

  // The GGX pieces, public for tests (inline: on the per-sample path).
  float D(Vec3f h) const {
    if (h.z <= 0) return 0;
    const float a2 = alpha_ * alpha_;
    const float c2 = h.z * h.z;
    const float d = c2 * (a2 - 1.0f) + 1.0f;
    return a2 / (kPi * d * d);
  }
  float lambda(Vec3f w) const {
    const float c2 = w.z * w.z;
    if (c2 <= 0) return INFINITY;
    const float t2 = std::max(0.0f, 1.0f - c2) / c2;
    return 0.5f * (-1.0f + std::sqrt(1.0f + alpha_ * alpha_ * t2));
  }
  float G1(Vec3f w) const { return 1.0f / (1.0f + lambda(w)); }
  Vec3f sample_visible_normal(Vec3f wo, float u1, float u2) const;  // Heitz 2018

 private:
  float specular_probability(Vec3f wo) const;  // needs cache_.fd_mean for wo
  float mean_dielectric_fresnel(Vec3f wo) const;
  // The wo-dependent terms, computed once per direction: a path vertex
  // evaluates, samples and takes pdfs for the same wo several times. (So a
  // BSDF object is not for sharing between threads; each shading point
  // makes its own.)
  struct OutgoingTerms {
    Vec3f wo{NAN, NAN, NAN};
    float fd_mean = 0, ps = 0;
    float lambda = 0, g1 = 0;  // lambda(wo), G1(wo)
  };
  Spectral eval_terms(const OutgoingTerms& o, Vec3f wo, Vec3f wi, Vec3f h, float d) const;
  const OutgoingTerms& outgoing(Vec3f wo) const;
  Spectral base_;
  float metallic_, alpha_, specular_;
  mutable OutgoingTerms cache_;
};

// Inline: per-sample path (called from the integrator for every vertex).
inline MetalRoughBsdf::MetalRoughBsdf(const Spectral& base_color, float metallic, float roughness, float specular)
    : base_(base_color),
      metallic_(std::clamp(metallic, 0.0f, 1.0f)),
      // α below ~1e-3 makes D a near-delta that float precision cannot
      // represent; clamp (a mirror is then very slightly rough).
      alpha_(std::max(roughness * roughness, 1e-3f)),
      specular_(std::clamp(specular, 0.0f, 1.0f)) {
  for (int i = 0; i < kSpectralSamples; ++i) base_[i] = std::clamp(base_[i], 0.0f, 1.0f);
}

inline const MetalRoughBsdf::OutgoingTerms& MetalRoughBsdf::outgoing(Vec3f wo) const {
  if (wo.x != cache_.wo.x || wo.y != cache_.wo.y || wo.z != cache_.wo.z) {
    cache_.wo = wo;
    cache_.fd_mean = specular_ > 0 ? mean_dielectric_fresnel(wo) : 0.0f;
    cache_.ps = specular_probability(wo);
    cache_.lambda = lambda(wo);
    cache_.g1 = 1.0f / (1.0f + cache_.lambda);  // G1(wo)
  }
  return cache_;
}

// f for unit h = normalize(wo + wi) and d = D(h) (wo.z, wi.z > 0).
inline Spectral MetalRoughBsdf::eval_terms(const OutgoingTerms& o, Vec3f wo, Vec3f wi, Vec3f h, float d) const {
  const float voh = std::max(0.0f, dot(wo, h));
  const float fw = detail::schlick_weight(voh);
  const float fd = specular_ * (0.04f + 0.96f * fw);
  const float fd_mean = o.fd_mean;
  const float spec = d / (1.0f + o.lambda + lambda(wi)) / (4.0f * wo.z * wi.z);
  Spectral f;
  for (int i = 0; i < kSpectralSamples; ++i) {
    const float c = base_[i];
    const float fm = c + (1.0f - c) * fw;
    f[i] = (1.0f - metallic_) * ((1.0f - fd_mean) * c * kInvPi + fd * spec) + metallic_ * fm * spec;
  }
  return f;
}

inline Spectral MetalRoughBsdf::eval(Vec3f wo, Vec3f wi) const {
  if (wo.z <= 0 || wi.z <= 0) return Spectral(0);
  Vec3f h = wo + wi;
  const float hl = length(h);
  if (!(hl > 0)) return Spectral(0);
  h = h / hl;
  return eval_terms(outgoing(wo), wo, wi, h, D(h));
}

inline Spectral MetalRoughBsdf::eval_pdf(Vec3f wo, Vec3f wi, float& pdf) const {
  pdf = 0;
  if (wo.z <= 0 || wi.z <= 0) return Spectral(0);
  const OutgoingTerms& o = outgoing(wo);
  float p = (1.0f - o.ps) * wi.z * kInvPi;
  Vec3f h = wo + wi;
  const float hl = length(h);
  if (!(hl > 0)) {
    pdf = p;
    return Spectral(0);
  }
  h = h / hl;
  const float d = D(h);
  if (o.ps > 0) p += o.ps * o.g1 * d / (4.0f * wo.z);
  pdf = p;
  return eval_terms(o, wo, wi, h, d);
}

// Lobe selection from the Fresnel-weighted albedos at normal-ish incidence;
// the same for all 4 wavelengths (it uses their average), so the path pdf
// does not depend on λ and the hero weights stay equal.
inline float MetalRoughBsdf::specular_probability(Vec3f wo) const {
  const float fw = detail::schlick_weight(wo.z);
  const float c = base_.average();
  const float fd = cache_.fd_mean;  // set by outgoing() just before
  const float spec = (1.0f - metallic_) * fd + metallic_ * (c + (1.0f - c) * fw);
  const float diff = (1.0f - metallic_) * (1.0f - fd) * c;
  if (spec <= 0) return 0;
  if (diff <= 0) return 1;
  return std::clamp(spec / (spec + diff), 0.05f, 0.95f);
}

inline float MetalRoughBsdf::pdf(Vec3f wo, Vec3f wi) const {
  if (wo.z <= 0 || wi.z <= 0) return 0;
  const OutgoingTerms& o = outgoing(wo);
  const float ps = o.ps;
  float p = (1.0f - ps) * wi.z * kInvPi;
  if (ps > 0) {
    Vec3f h = wo + wi;
    const float hl = length(h);
    if (hl > 0) {
      h = h / hl;
      // VNDF: D_wo(h) = G1(wo) max(0, wo·h) D(h) / wo.z; Jacobian 1/(4 wo·h).
      p += ps * o.g1 * D(h) / (4.0f * wo.z);
    }
  }
  return p;
}

}  // namespace prism::render
