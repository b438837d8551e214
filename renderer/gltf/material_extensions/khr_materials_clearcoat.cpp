// KHR_materials_clearcoat: a dielectric coat (IOR 1.5) over the material,
// with its own roughness and normal map.
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_clearcoat(const ExtensionObject& e, Material& m) {
  m.clearcoat = e.number("clearcoatFactor", 0.0f, 0.0f, 1.0f);
  m.clearcoat_texture = e.texture("clearcoatTexture", false);
  m.clearcoat_roughness = e.number("clearcoatRoughnessFactor", 0.0f, 0.0f, 1.0f);
  m.clearcoat_roughness_texture = e.texture("clearcoatRoughnessTexture", false);
  m.clearcoat_normal_texture = e.normal_texture("clearcoatNormalTexture", &m.clearcoat_normal_scale);
}

}  // namespace prism::render::gltf
