#pragma once
// glTF materials: the core metallic-roughness model, then each material
// extension through its unit (material_extensions/registry.h).
#include "renderer/gltf/textures.h"

namespace prism::render::gltf {

// Fills scene.materials from the document, one per glTF material.
void read_materials(Document& doc, TextureReader& textures, Scene& scene);

// After every image is decoded: each extension unit's finish step
// (per-texel conversions; material_extensions/registry.h).
void finish_materials(Scene& scene);

// Whether a material extension has a unit (for the extensionsRequired check).
bool is_material_extension(const std::string& name);

}  // namespace prism::render::gltf
