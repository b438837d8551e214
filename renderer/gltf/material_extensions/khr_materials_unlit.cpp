// KHR_materials_unlit: the surface shows its base colour and nothing else.
// In a spectral renderer "shows" needs a light: prism emits the base colour
// as radiance under the chosen illuminant, E(λ) · uplift(base colour), and
// scatters nothing (docs/gltf-loader.md, "Conformance").
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_unlit(const ExtensionObject&, Material& m) { m.unlit = true; }

}  // namespace prism::render::gltf
