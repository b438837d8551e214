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
  // u: three uniform numbers (lobe choice, two for the direction).
  std::optional<BsdfSample> sample(Vec3f wo, float u0, float u1, float u2) const;

  // The GGX pieces, public for tests.
  float D(Vec3f h) const;
  float lambda(Vec3f w) const;
  float G1(Vec3f w) const { return 1.0f / (1.0f + lambda(w)); }
  Vec3f sample_visible_normal(Vec3f wo, float u1, float u2) const;  // Heitz 2018

 private:
  float specular_probability(Vec3f wo) const;
  float mean_dielectric_fresnel(Vec3f wo) const;
  Spectral base_;
  float metallic_, alpha_, specular_;
};

}  // namespace prism::render
