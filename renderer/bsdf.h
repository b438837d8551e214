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

}  // namespace prism::render
