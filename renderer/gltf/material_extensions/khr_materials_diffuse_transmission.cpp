// KHR_materials_diffuse_transmission: the share of the diffuse lobe that
// leaves through the back (factor × texture A), tinted by its colour
// (factor × colour texture RGB).
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_diffuse_transmission(const ExtensionObject& e, Material& m) {
  m.diffuse_transmission = e.number("diffuseTransmissionFactor", 0.0f, 0.0f, 1.0f);
  m.diffuse_transmission_texture = e.texture("diffuseTransmissionTexture", false);
  e.color("diffuseTransmissionColorFactor", m.diffuse_transmission_color);
  m.diffuse_transmission_color_texture = e.texture("diffuseTransmissionColorTexture", true);
}

}  // namespace prism::render::gltf
