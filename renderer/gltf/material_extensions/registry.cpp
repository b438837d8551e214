// The table of material extensions: adding one is its unit in
// material_extensions/ and one line here.
#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {

void read_khr_materials_emissive_strength(const ExtensionObject&, Material&);
void read_khr_materials_pbr_specular_glossiness(const ExtensionObject&, Material&);
void finish_khr_materials_pbr_specular_glossiness(Scene&, Material&);
void read_khr_materials_unlit(const ExtensionObject&, Material&);
void read_khr_materials_ior(const ExtensionObject&, Material&);
void read_khr_materials_specular(const ExtensionObject&, Material&);
void read_khr_materials_transmission(const ExtensionObject&, Material&);
void read_khr_materials_volume(const ExtensionObject&, Material&);
void read_khr_materials_volume_scatter(const ExtensionObject&, Material&);
void read_khr_materials_dispersion(const ExtensionObject&, Material&);
void read_khr_materials_iridescence(const ExtensionObject&, Material&);
void read_khr_materials_clearcoat(const ExtensionObject&, Material&);
void read_khr_materials_sheen(const ExtensionObject&, Material&);
void read_khr_materials_anisotropy(const ExtensionObject&, Material&);
void read_khr_materials_diffuse_transmission(const ExtensionObject&, Material&);

const std::vector<MaterialExtension>& material_extensions() {
  static const std::vector<MaterialExtension> table = {
      {"KHR_materials_emissive_strength", read_khr_materials_emissive_strength},
      // archived, converted to metal/rough + specular + ior (first: the others refine that)
      {"KHR_materials_pbrSpecularGlossiness", read_khr_materials_pbr_specular_glossiness,
       finish_khr_materials_pbr_specular_glossiness},
      {"KHR_materials_unlit", read_khr_materials_unlit},
      {"KHR_materials_ior", read_khr_materials_ior},
      {"KHR_materials_specular", read_khr_materials_specular},
      {"KHR_materials_transmission", read_khr_materials_transmission},
      {"KHR_materials_volume", read_khr_materials_volume},
      {"KHR_materials_volume_scatter", read_khr_materials_volume_scatter},
      {"KHR_materials_dispersion", read_khr_materials_dispersion},
      {"KHR_materials_iridescence", read_khr_materials_iridescence},
      {"KHR_materials_clearcoat", read_khr_materials_clearcoat},
      {"KHR_materials_sheen", read_khr_materials_sheen},
      {"KHR_materials_anisotropy", read_khr_materials_anisotropy},
      {"KHR_materials_diffuse_transmission", read_khr_materials_diffuse_transmission},
  };
  return table;
}

}  // namespace prism::render::gltf
