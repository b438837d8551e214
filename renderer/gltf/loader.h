#pragma once
// glTF 2.0 (.gltf with external or data-URI buffers, .glb) into a Scene.
// Everything read from the file is validated against real sizes before it
// is used or allocated; every defect is one prism::Error line
// "<file>: <what is wrong>". Unsupported-but-harmless content (points,
// lines, animations, skins) is skipped with a warning in Scene::warnings.
// The implementation is in renderer/gltf/, one file per concern (see
// renderer/gltf/README.md; the rules: docs/gltf-loader.md).
#include <string>

#include "renderer/scene/scene.h"

namespace prism {
struct RgbSpace;
}

namespace prism::render {

struct LoadOptions {
  int scene = -1;                   // glTF scene index; -1: the file's default (or 0)
  bool allow_outside_uris = false;  // let URIs reach files outside the scene's folder
  // The RGB space the scene's colours are in; colour textures are decoded
  // with its transfer function. nullptr: sRGB (what glTF specifies).
  const RgbSpace* space = nullptr;
  // KHR_materials_variants: the variant to apply by name ("" : the default
  // materials); an unknown name is an error listing the file's variants.
  std::string variant;
  // Transmissive materials without KHR_materials_volume on closed meshes:
  // thin walled as the spec reads them (false), or solid glass bounded by
  // the mesh, as Cycles renders them (true; renderer/scene/closed_transmission.h).
  bool closed_transmission_solid = false;
};

Scene load_gltf(const std::string& path, const LoadOptions& options = {});

}  // namespace prism::render
