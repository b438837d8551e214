// KHR_materials_dispersion: 20 / V, V the Abbe number; the renderer varies
// the IOR per wavelength (the extension's formula around n_d at 587.56 nm).
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_dispersion(const ExtensionObject& e, Material& m) {
  m.dispersion = e.number("dispersion", 0.0f, 0.0f, 1e6f);
}

}  // namespace prism::render::gltf
