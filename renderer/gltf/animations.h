#pragma once
// glTF animations: TRS channels with their samplers into Scene::animations,
// and which instances they move (those are then never baked).
#include "renderer/gltf/document.h"
#include "renderer/scene/scene.h"

namespace prism::render::gltf {

// After read_nodes (needs Scene::nodes and the instances).
void read_animations(Document& doc, Scene& scene);

}  // namespace prism::render::gltf
