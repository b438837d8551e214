#pragma once
// The glTF material extensions at a shading point (material_extensions.cpp).
#include "renderer/material.h"

namespace prism::render {

// Whether the material uses anything beyond the core metallic-roughness
// model (the core takes a faster path that renders exactly as before).
// Inline: asked at every path vertex.
inline bool material_extended(const Material& m) {
  const float* sc = m.specular_color;
  return m.transmission > 0 || m.diffuse_transmission > 0 || m.clearcoat > 0 || m.iridescence > 0 ||
         m.anisotropy_strength > 0 || m.sheen_color[0] > 0 || m.sheen_color[1] > 0 || m.sheen_color[2] > 0 ||
         m.specular_texture.valid() || m.specular_color_texture.valid() || !(sc[0] == 1 && sc[1] == 1 && sc[2] == 1) ||
         m.conductor >= 0 || m.dielectric >= 0 || m.ior != 1.5f || m.dispersion > 0;
}

// Fills the extension inputs of `in` from the material and its textures
// (tex: the point's texture memo); anisotropy turns `frame` so its s axis
// is the anisotropy direction. side: ±1, the side of wo (double-sided
// shading). eta: as for shade().
void read_extensions(const Scene& scene, const Material& m, const SurfacePoint& sp, float side,
                     const Wavelengths& wl, const Spectral* eta, TextureLookup& tex, Frame& frame,
                     ShadingInputs& in);

}  // namespace prism::render
