#pragma once
// glTF skins: joints and inverse bind matrices into Scene::skins (before
// read_nodes, which deforms the meshes of skinned nodes).
#include "renderer/gltf/document.h"
#include "renderer/scene/scene.h"

namespace prism::render::gltf {

void read_skins(Document& doc, Scene& scene);

}  // namespace prism::render::gltf
