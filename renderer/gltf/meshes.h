#pragma once
// glTF meshes into MeshPrimitive triangle lists: attributes from accessors
// or a Draco payload, strips and fans converted, the material chosen by
// KHR_materials_variants, tangents generated under normal maps.
#include <map>

#include "renderer/gltf/document.h"
#include "renderer/scene/scene.h"

namespace prism::render::gltf {

class MeshReader {
 public:
  // variant: index into the root's KHR_materials_variants list, or -1.
  MeshReader(Document& doc, Scene& scene, int variant) : doc_(doc), scene_(scene), variant_(variant) {}
  // The Scene mesh of glTF mesh `index` (converted once); -1 when it has no
  // triangles. what: who asks ("node 4").
  int mesh(int index, const std::string& what);

 private:
  void primitive(const Json& p, const std::string& what, Mesh& mesh);
  int material_of(const Json& p, const std::string& what) const;
  Document& doc_;
  Scene& scene_;
  int variant_;
  std::map<int, int> meshes_;
};

// Per-vertex tangents from UV derivatives (Lengyel's method) accumulated
// over adjacent triangles, orthogonalised against the normal; w is the
// bitangent's handedness as glTF stores it.
void generate_tangents(MeshPrimitive& p, int uvset);

}  // namespace prism::render::gltf
