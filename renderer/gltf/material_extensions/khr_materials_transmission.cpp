// KHR_materials_transmission: the share of the dielectric base that
// refracts instead of scattering diffusely (factor × texture R).
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_transmission(const ExtensionObject& e, Material& m) {
  m.transmission = e.number("transmissionFactor", 0.0f, 0.0f, 1.0f);
  m.transmission_texture = e.texture("transmissionTexture", false);
}

}  // namespace prism::render::gltf
