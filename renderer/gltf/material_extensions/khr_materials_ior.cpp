// KHR_materials_ior: the dielectric's index of refraction (default 1.5).
// The extension allows [1, ∞) and 0, which it defines as F0 = 1
// ((0 − 1)/(0 + 1))² = 1); values above 10 are clamped.
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_ior(const ExtensionObject& e, Material& m) {
  const float ior = e.number("ior", 1.5f, 0.0f, 1e30f);
  if (ior > 0 && ior < 1) e.warn("ior " + std::to_string(ior) + " is below 1; using 1");
  m.ior = ior == 0 ? 0.0f : std::clamp(ior, 1.0f, 10.0f);
}

}  // namespace prism::render::gltf
