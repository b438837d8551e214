// KHR_materials_iridescence: a thin dielectric film on the base (factor ×
// texture R), its IOR, and its thickness in nm lerped between minimum and
// maximum by texture G (maximum alone without a texture).
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_iridescence(const ExtensionObject& e, Material& m) {
  m.iridescence = e.number("iridescenceFactor", 0.0f, 0.0f, 1.0f);
  m.iridescence_texture = e.texture("iridescenceTexture", false);
  m.iridescence_ior = e.number("iridescenceIor", 1.3f, 1.0f, 10.0f);
  m.iridescence_thickness_min = e.number("iridescenceThicknessMinimum", 100.0f, 0.0f, 1e6f);
  m.iridescence_thickness_max = e.number("iridescenceThicknessMaximum", 400.0f, 0.0f, 1e6f);
  m.iridescence_thickness_texture = e.texture("iridescenceThicknessTexture", false);
}

}  // namespace prism::render::gltf
