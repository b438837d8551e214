// KHR_materials_volume_scatter (draft, KhronosGroup/glTF PR #2453, as the
// Khronos sample viewer reads it): the KHR_materials_volume medium also
// scatters. multiscatterColor[Factor] is the multi-scatter albedo (the
// sample viewer's name is multiscatterColor, the PR's latest
// multiscatterColorFactor: either is read), scatterAnisotropy Henyey–
// Greenstein's g in (−1, 1). How prism renders it:
// renderer/shading/random_walk.h and docs/materials.md, "Subsurface scattering".
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_volume_scatter(const ExtensionObject& e, Material& m) {
  m.volume_scatter = true;
  e.numbers("multiscatterColor", 3, m.multiscatter_color, 0.0f, 1.0f);
  e.numbers("multiscatterColorFactor", 3, m.multiscatter_color, 0.0f, 1.0f);
  if (e.has("multiscatterColorTexture"))
    e.warn("multiscatterColorTexture is not used (prism's medium is homogeneous: the factor alone)");
  m.scatter_anisotropy = e.number("scatterAnisotropy", 0.0f, -0.999f, 0.999f);
}

}  // namespace prism::render::gltf
