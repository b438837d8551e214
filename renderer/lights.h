#pragma once
// The lights next-event estimation can sample: KHR_lights_punctual lights,
// emissive triangles, and a uniform environment of the chosen illuminant.
//
// Selection: each non-empty group (environment, punctual lights, emissive
// triangles) gets an equal share; punctual lights are then picked
// uniformly and triangles by area × estimated emitted luminance (from the
// emissive texture at the corners and centroid). The pdf used for MIS of a
// BSDF-sampled hit is exactly this selection pdf × the area/solid-angle pdf.
//
// Units: spectra are the illuminant's unit-luminance SPD E(λ) times the
// photometric quantity: a point light of I cd gives radiant intensity I·E(λ),
// a directional light of L lux gives irradiance L·E(λ), an emissive surface
// of emissive rgb e gives radiance E(λ)·max(e)·uplift(e/max(e)), the
// environment radiance env_strength·E(λ) (a white diffuser under it has Y =
// env_strength).
#include <vector>

#include "renderer/material.h"
#include "renderer/scene.h"

namespace prism::render {

struct LightSample {
  Vec3f wi;             // unit, from the shading point to the light
  float distance = 0;   // INFINITY for directional / environment
  Spectral Li;          // incident radiance (or irradiance-like for delta lights)
  float pdf = 0;        // selection × solid-angle pdf; for delta lights the selection pmf
  bool delta = false;   // punctual: no MIS
  // Left by sample_direction() for resolve(): Li = emitted_spectrum(rgb,
  // scale) × factor[0] × factor[1] (an uplift), when `pending`.
  bool pending = false;
  float rgb[3] = {0, 0, 0};
  float scale = 0, factor[2] = {1, 1};
};

class LightSet {
 public:
  LightSet(const Scene& scene, const SpectralContext& ctx, bool environment, float env_strength);

  // p: shading point, n: geometric normal on the side of the viewer (the
  // environment is sampled cosine-weighted around it).
  // E: unit_emission(ctx, wl) (constant along a path).
  bool sample(const Vec3f& p, const Vec3f& n, const Wavelengths& wl, const Spectral& E, float u0, float u1,
              float u2, LightSample& out) const {
    return sample_direction(p, n, wl, E, u0, u1, u2, out) && resolve(out, wl, E);
  }
  // sample() in two steps, so that a sample the BSDF or the shadow ray
  // discards costs no uplift: sample_direction() sets everything but Li
  // when Li needs an uplift (emissive triangles, punctual lights) and
  // returns false where sample() does, except for a non-black emissive RGB
  // whose spectrum at the 4 wavelengths is black, which resolve() (Li,
  // false when black) catches. Both together give sample()'s values exactly.
  bool sample_direction(const Vec3f& p, const Vec3f& n, const Wavelengths& wl, const Spectral& E, float u0,
                        float u1, float u2, LightSample& out) const;
  bool resolve(LightSample& s, const Wavelengths& wl, const Spectral& E) const;

  // MIS pdfs of directions the BSDF found.
  float pdf_environment(const Vec3f& n, const Vec3f& wi) const;
  float pdf_triangle(int instance, int primitive, uint32_t tri, const Vec3f& p_ref, const SurfacePoint& sl) const;

  bool has_environment() const { return env_; }
  Spectral environment(const Wavelengths& wl) const;
  Spectral environment_from(const Spectral& E) const { return env_ ? E * env_strength_ : Spectral(0); }
  size_t triangle_count() const { return tri_weight_cdf_.size(); }

 private:
  const Scene& scene_;
  SpectralContext ctx_;
  bool env_;
  float env_strength_;
  float p_env_ = 0, p_punctual_ = 0, p_tri_ = 0;
  struct TriLight {
    int instance, primitive;
    uint32_t tri;
  };
  std::vector<TriLight> tris_;
  std::vector<double> tri_weight_cdf_;  // inclusive prefix sums
  std::vector<float> tri_pmf_;
  // (instance, primitive) -> first index into tris_, or -1
  std::vector<std::vector<int>> tri_base_;
};

}  // namespace prism::render
