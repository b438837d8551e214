#pragma once
// KHR_materials_sheen's lobe: the "Charlie" distribution with the
// visibility of Estevez & Kulla 2017 ("Production Friendly Microfacet Sheen
// BRDF"), as the extension defines it:
//   f = D(h) / (4 (1 + Λ(wo) + Λ(wi)) |n·wo| |n·wi|),
//   D(h) = (2 + 1/α) sin(θh)^(1/α) / (2π),  α = sheenRoughness²,
// times the sheen colour (applied by the composition). Sampled cosine-
// weighted. E(μ) is its directional albedo (colour 1), tabulated once
// by quadrature, for the spec's albedo scaling of the layers beneath:
//   base · (1 − max(sheenColor) · E) — see gltf_bsdf.h.
#include "renderer/base/math.h"

namespace prism::render {

class SheenLobe {
 public:
  SheenLobe() = default;
  explicit SheenLobe(float roughness);
  // Both directions above the surface (z > 0), else 0.
  float eval(Vec3f wo, Vec3f wi) const;
  static float pdf(Vec3f wi) { return wi.z > 0 ? wi.z * kInvPi : 0.0f; }
  // E(μ): ∫ f cos θi dωi at cos θo = mu.
  float albedo(float mu) const;
  float roughness() const { return roughness_; }

 private:
  float lambda(float cos_theta) const;
  float roughness_ = 0.5f, alpha_ = 0.25f;
};

}  // namespace prism::render
