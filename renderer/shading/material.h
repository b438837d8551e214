#pragma once
// Turning a glTF material at a surface point into spectral quantities: the
// base colour (factor × texture × vertex colour, linear RGB of the scene
// space) is uplifted at the 4 wavelengths; emission follows the project's
// emitter convention (DESIGN.md §8):
//   L_e(λ) = E(λ) · max(rgb) · uplift(rgb / max(rgb))(λ)
// where E is the illuminant's SPD normalised to unit luminance.
#include "renderer/bsdf.h"
#include "renderer/deferred.h"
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

// A material's inputs at a shading point before any uplift (textures
// applied): what each uplift channel turns into its own BSDF (make_bsdf).
// The extension blocks keep the spec's defaults when absent.
struct ShadingInputs {
  bool extended = false;  // any extension beyond the core metallic-roughness model
  float rgb[3] = {0, 0, 0};
  float metallic = 0, roughness = 1, specular = 1;
  float ior = 1.5f;
  bool tinted = false;
  float specular_color[3] = {1, 1, 1};
  float anisotropy = 0;
  int conductor = -1;
  float iridescence = 0, film_ior = 1.3f, film_thickness = 0;
  float transmission = 0;
  bool thin_walled = true, dispersive = false;
  // The thin-walled approximation of an open volume mesh (mesh_topology.h):
  // world thickness (thicknessFactor × texture G × scale) and the medium.
  float thin_thickness = 0, attenuation_distance = INFINITY;
  float attenuation_color[3] = {1, 1, 1};
  Spectral eta{1.5f};  // relative IOR across the surface at this hit (below / above), per lane
  float diffuse_transmission = 0;
  float diffuse_transmission_color[3] = {1, 1, 1};
  float sheen[3] = {0, 0, 0};
  float sheen_roughness = 0;
  float clearcoat = 0, clearcoat_roughness = 0;
  Vec3f clearcoat_normal{0, 0, 1};  // in the shading frame
};

// The BSDF of channel ctx for the inputs (ctx null: the channel-independent
// proxy, every colour replaced by its luminance as a flat spectrum).
Bsdf make_bsdf(const ShadingInputs& in, const SpectralContext* ctx, int material, const Wavelengths& wl);

// The IOR of a material per lane: a catalogue dielectric's (prism:ior),
// else KHR_materials_ior with KHR_materials_dispersion's Abbe model.
Spectral material_ior(const Material& m, const Wavelengths& wl, bool* dispersive = nullptr);
// Whether the material's mesh encloses a medium (transmits, not thin-walled).
inline bool bounds_volume(const Material& m) {
  return !m.thin_walled && (m.transmission > 0 || m.diffuse_transmission > 0);
}
// At a hit: also false on an open mesh (rendered thin walled, mesh_topology.h).
inline bool bounds_volume(const SurfacePoint& sp) {
  return bounds_volume(*sp.material) && !(sp.thin_volume_scale > 0);
}
// σ_a(λ) = −ln c(λ) / attenuationDistance with c the uplifted attenuation
// colour (KHR_materials_volume); false when the medium does not absorb.
bool medium_absorption(const Material& m, const SpectralContext& ctx, const Wavelengths& wl, Spectral& sigma_a);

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
  MetalRoughBsdf bsdf;
  // The inputs of an extended material (material_extended()), for the
  // other channels' make_bsdf(); empty for the core model, whose channels
  // need only rgb, metallic, roughness and specular below.
  Deferred<ShadingInputs> inputs;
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
// E: unit_emission(ctx, wl). eta: the relative IOR across the surface
// (below / above as seen from wo) per lane, from the media around it
// (null: the material's IOR against vacuum).
ShadingPoint shade(const Scene& scene, const SpectralContext& ctx, const SurfacePoint& sp, Vec3f wo,
                   const Wavelengths& wl, const Spectral& E, const Spectral* eta = nullptr);

}  // namespace prism::render
