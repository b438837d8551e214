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

struct SpectralContext {
  const Uplifter* uplifter = nullptr;
  const EmissionSpectrum* emission = nullptr;  // unit-luminance illuminant SPD
};

Spectral uplift_reflectance(const Uplifter& up, const float rgb[3], const Wavelengths& wl);
// E(λ) · scale · max(rgb) · uplift(rgb / max(rgb)); zero for black rgb.
Spectral emitted_spectrum(const SpectralContext& ctx, const float rgb[3], float scale, const Wavelengths& wl);

// Emissive RGB (factor × strength × texture) at a surface point.
void emissive_rgb(const Scene& scene, const SurfacePoint& sp, float out[3]);

struct ShadingPoint {
  Frame frame;  // shading frame (normal-mapped), n on the side of wo
  Vec3f ng;     // geometric normal on the side of wo
  MetalRoughBsdf bsdf;
  Spectral emitted;  // radiance leaving towards wo (0 for back faces of single-sided emitters)
};

// wo: unit direction from the point towards the viewer / previous vertex.
ShadingPoint shade(const Scene& scene, const SpectralContext& ctx, const SurfacePoint& sp, Vec3f wo,
                   const Wavelengths& wl);

}  // namespace prism::render
