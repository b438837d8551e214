// KHR_materials_sheen: a Charlie-distribution sheen layer for cloth
// (colour factor × colour texture RGB, roughness factor × texture A).
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_sheen(const ExtensionObject& e, Material& m) {
  e.color("sheenColorFactor", m.sheen_color);
  m.sheen_color_texture = e.texture("sheenColorTexture", true);
  m.sheen_roughness = e.number("sheenRoughnessFactor", 0.0f, 0.0f, 1.0f);
  m.sheen_roughness_texture = e.texture("sheenRoughnessTexture", false);
}

}  // namespace prism::render::gltf
