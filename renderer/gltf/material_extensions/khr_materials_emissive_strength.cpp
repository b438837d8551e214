// KHR_materials_emissive_strength: a multiplier on the emissive factor
// (the core material is read first), so emission may exceed 1 nit.
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_emissive_strength(const ExtensionObject& e, Material& m) {
  const float s = e.number("emissiveStrength", 1.0f, 0.0f, 1e30f);
  for (float& c : m.emissive) c *= s;
  m.emissive_strength = s;
}

}  // namespace prism::render::gltf
