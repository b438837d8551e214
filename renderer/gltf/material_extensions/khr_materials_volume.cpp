// KHR_materials_volume: the mesh encloses a homogeneous absorbing medium.
// thicknessFactor 0 keeps the surface thin walled (the extension's rule);
// attenuationColor is the transmittance after attenuationDistance, uplifted
// per wavelength by the renderer (σ_a(λ) = −ln T(λ) / distance).
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_volume(const ExtensionObject& e, Material& m) {
  m.thickness = e.number("thicknessFactor", 0.0f, 0.0f, 1e30f);
  m.thickness_texture = e.texture("thicknessTexture", false);
  m.thin_walled = !(m.thickness > 0);
  m.attenuation_distance = e.has("attenuationDistance") ? e.number("attenuationDistance", 0, 1e-30f, 1e30f) : INFINITY;
  e.color("attenuationColor", m.attenuation_color);
  for (float& c : m.attenuation_color) c = std::min(c, 1.0f);
}

}  // namespace prism::render::gltf
