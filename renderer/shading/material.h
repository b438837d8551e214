#pragma once
// The material at a hit: the base colour (factor × texture × vertex
// colour, linear RGB of the scene space) uplifted at the 4 wavelengths,
// the BSDF built from the material's inputs (shading_inputs.h), and the
// emission, which follows the project's emitter convention
// (docs/DESIGN.md, "Emission"):
//   L_e(λ) = E(λ) · max(rgb) · uplift(rgb / max(rgb))(λ)
// where E is the illuminant's SPD normalised to unit luminance.
#include "renderer/base/deferred.h"
#include "renderer/shading/shading_inputs.h"

namespace prism::render {

// E(λ) at the 4 wavelengths: the unit-luminance illuminant SPD. Constant
// along a path, so the integrator looks it up once per camera sample and
// passes it to everything below.
Spectral unit_emission(const SpectralContext& ctx, const Wavelengths& wl);
// E(λ) · scale · max(rgb) · uplift(rgb / max(rgb)); zero for black rgb.
// E: unit_emission(ctx, wl).
Spectral emitted_spectrum(const SpectralContext& ctx, const float rgb[3], float scale, const Wavelengths& wl,
                          const Spectral& E);
inline Spectral emitted_spectrum(const SpectralContext& ctx, const float rgb[3], float scale, const Wavelengths& wl) {
  return emitted_spectrum(ctx, rgb, scale, wl, unit_emission(ctx, wl));
}

// Emissive RGB (factor × strength × texture) at a surface point.
// lookup: an optional footprint memo shared with the other textures of the point.
void emissive_rgb(const Scene& scene, const SurfacePoint& sp, float out[3], TextureLookup* lookup = nullptr);

struct ShadingPoint {
  // A constructor, not aggregate initialisation: GCC zeroed the whole
  // ~440-byte aggregate before filling it (a rep stos at every vertex).
  // make_bsdf() returns the BSDF by value, so it is built in place (no
  // temporary to copy); the inputs are copied only for an extended material.
  template <class MakeBsdf>
  ShadingPoint(const Frame& f, const Vec3f& n, MakeBsdf&& make_bsdf, const Deferred<ShadingInputs>& in)
      : frame(f), ng(n), bsdf(make_bsdf()), inputs(in), emitted(0) {}
  Frame frame;  // shading frame (normal-mapped), n on the side of wo
  Vec3f ng;     // geometric normal on the side of wo
  GltfBsdf bsdf;
  // The inputs of an extended material (Material::extended()), for the
  // other channels' make_bsdf(); empty for the core model, whose channels
  // need only rgb, metallic, roughness and specular below.
  Deferred<ShadingInputs> inputs;
  Spectral emitted;  // radiance leaving towards wo (0 for back faces of single-sided emitters)
  // The RGB inputs, for channels that uplift them differently
  // (MultiChannelPathIntegrator): base colour (factor × texture × vertex colour),
  // metallic, roughness, specular factor, emissive RGB (0 when not emitting
  // towards wo), and the material's index in scene.materials (-1: default).
  float rgb[3] = {0, 0, 0};
  float metallic = 0, roughness = 1, specular = 1;
  float emissive[3] = {0, 0, 0};
  int material = -1;
};

// The emission of a surface point towards wo, all the last vertex of a path
// needs (shade() computes the same as part of the full material): the
// emissive RGB, 0 when the point does not emit towards wo (a back face of a
// single-sided material), and its spectrum under ctx (E: unit_emission).
// lookup: an optional footprint memo shared with the other textures of the point.
void surface_emission(const Scene& scene, const SpectralContext& ctx, const SurfacePoint& sp, Vec3f wo,
                      const Wavelengths& wl, const Spectral& E, float emissive[3], Spectral& emitted,
                      TextureLookup* lookup = nullptr);

// wo: unit direction from the point towards the viewer / previous vertex.
// E: unit_emission(ctx, wl). eta: the relative IOR across the surface
// (below / above as seen from wo) per lane, from the media around it
// (null: the material's IOR against vacuum).
ShadingPoint shade(const Scene& scene, const SpectralContext& ctx, const SurfacePoint& sp, Vec3f wo,
                   const Wavelengths& wl, const Spectral& E, const Spectral* eta = nullptr);

}  // namespace prism::render
