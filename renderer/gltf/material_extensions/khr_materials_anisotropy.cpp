// KHR_materials_anisotropy: anisotropic GGX roughness along a direction
// rotated from the tangent (strength × texture B, direction texture RG).
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_anisotropy(const ExtensionObject& e, Material& m) {
  m.anisotropy_strength = e.number("anisotropyStrength", 0.0f, 0.0f, 1.0f);
  m.anisotropy_rotation = e.number("anisotropyRotation", 0.0f, -1e6f, 1e6f);
  m.anisotropy_texture = e.texture("anisotropyTexture", false);
}

}  // namespace prism::render::gltf
