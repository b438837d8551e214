// KHR_materials_specular: strength (factor × texture A) and colour (factor
// × texture RGB, a colour texture) of the dielectric Fresnel.
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_specular(const ExtensionObject& e, Material& m) {
  m.specular = e.number("specularFactor", 1.0f, 0.0f, 1.0f);
  m.specular_texture = e.texture("specularTexture", false);
  e.color("specularColorFactor", m.specular_color);
  m.specular_color_texture = e.texture("specularColorTexture", true);
}

}  // namespace prism::render::gltf
