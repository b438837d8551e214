#pragma once
// The dielectric interface of KHR_materials_transmission: microfacet
// reflection and refraction through one GGX surface (Walter et al. 2007,
// VNDF sampling), with the exact unpolarised Fresnel factor of the
// relative IOR per wavelength, or a smooth (delta) interface when the
// roughness is below what float can resolve; thin-walled (no volume) the
// transmitted lobe is the reflected one mirrored through the surface, so
// light passes without bending (the extension's thin-walled model).
//
// Per wavelength j, at the microfacet normal h:
//   R_j = w · s · F_j(wo·h) · tint_j                (reflected)
//   T_j = w · (1 − s · F_j(wo·h) · max tint) · c_j  (transmitted)
// w: the lobe's weight in the composition ((1 − metallic) · transmission),
// s, tint: KHR_materials_specular's factor and colour, c: the base colour
// (the extension tints transmission by it), F_j optionally replaced by the
// thin film's Airy reflectance (KHR_materials_iridescence). Transmitted
// radiance carries 1/η² (radiance, not importance, is transported).
// Directions in the shading frame with wo above (z > 0); eta = η below /
// η above (relative, per lane).
#include "renderer/bsdf/microfacet.h"
#include "renderer/bsdf/sample.h"

namespace prism::render {

class DielectricLobe {
 public:
  struct Params {
    float weight = 1;
    Spectral eta{1.5f};  // relative IOR per lane
    bool dispersive = false;
    bool thin_walled = false;
    // Thin walled with the volume's thickness approximation: the wall's
    // optical depth at normal incidence per lane; T carries
    // exp(−depth / cos θ_t), θ_t refracted from wo·h (a slab's path length).
    bool thin_absorbs = false;
    Spectral thin_depth{0};
    float specular = 1;
    Spectral tint{1};
    float tint_max = 1;
    Spectral transmit{1};  // base colour
    float iridescence = 0, film_ior = 1.3f, film_thickness = 0;
    Spectral lambda{550};  // the lanes' wavelengths (nm), for the film
  };
  DielectricLobe() = default;
  DielectricLobe(const Params& p, const GgxDistribution& ggx, bool smooth);

  bool smooth() const { return smooth_; }
  // Non-delta part (the rough lobe; 0 for a smooth one). lambda_o: Λ(wo).
  Spectral eval(Vec3f wo, Vec3f wi, float lambda_o) const;
  float pdf(Vec3f wo, Vec3f wi, float lambda_o) const;
  // f and pdf as the lobe's own (not scaled by the lobe choice).
  bool sample(Vec3f wo, float u0, float u1, float u2, float lambda_o, BsdfSample& s) const;
  // A smooth lobe's event weight (f |cos|) towards wi, one of its two
  // delta directions (0 elsewhere): what another BSDF with the same
  // geometry gives a sample this one took.
  Spectral delta_weight(Vec3f wo, Vec3f wi) const;
  // Estimated albedo at wo (lobe selection).
  float albedo_estimate() const { return weight_est_; }

 private:
  // R_j, T_j at cos(wo, h) for lanes `lanes` (1: lane 0 for all).
  void weights(float cos_oh, Spectral& R, Spectral& T) const;
  static float reflect_probability(const Spectral& R, const Spectral& T) {
    const float r = R.average(), t = T.average();
    return r + t > 0 ? r / (r + t) : 0.0f;
  }
  Params p_;
  GgxDistribution ggx_;
  bool smooth_ = true;
  float weight_est_ = 0;
};

}  // namespace prism::render
