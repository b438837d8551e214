#pragma once
// Turning a glTF material at a surface point into spectral quantities: the
// base colour (factor × texture × vertex colour, linear RGB of the scene
// space) is uplifted at the 4 wavelengths; emission follows the project's
// emitter convention (DESIGN.md §8):
//   L_e(λ) = E(λ) · max(rgb) · uplift(rgb / max(rgb))(λ)
// where E is the illuminant's SPD normalised to unit luminance.
#include "renderer/bsdf.h"
#include "renderer/embree_scene.h"
#include "renderer/scene.h"
#include "renderer/spectral.h"

namespace prism {
class Uplifter;
class EmissionSpectrum;
}  // namespace prism

namespace prism::render {

struct MeasuredMaterials;

struct SpectralContext {
  const Uplifter* uplifter = nullptr;
  const EmissionSpectrum* emission = nullptr;  // unit-luminance illuminant SPD
  // The truth channel of `prism compare`: materials with a measured
  // spectrum use it instead of uplifting their base colour.
  const MeasuredMaterials* measured = nullptr;
};

Spectral uplift_reflectance(const Uplifter& up, const float rgb[3], const Wavelengths& wl);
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
  Frame frame;  // shading frame (normal-mapped), n on the side of wo
  Vec3f ng;     // geometric normal on the side of wo
  MetalRoughBsdf bsdf;
  Spectral emitted;  // radiance leaving towards wo (0 for back faces of single-sided emitters)
  // The RGB inputs, for channels that uplift them differently
  // (MultiPathIntegrator): base colour (factor × texture × vertex colour),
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

// The base-colour reflectance of channel `ctx` at a shading point: the
// measured spectrum of its material in a truth channel, else the uplift.
Spectral base_reflectance(const SpectralContext& ctx, int material, const float rgb[3], const Wavelengths& wl);

// wo: unit direction from the point towards the viewer / previous vertex.
// E: unit_emission(ctx, wl).
ShadingPoint shade(const Scene& scene, const SpectralContext& ctx, const SurfacePoint& sp, Vec3f wo,
                   const Wavelengths& wl, const Spectral& E);

}  // namespace prism::render
