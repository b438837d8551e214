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
  // What a Scene mesh needs to deform (morph targets, JOINTS_n/WEIGHTS_n),
  // its rest data parallel to its primitives; nullptr when it has neither.
  struct Deformable {
    std::vector<PrimitiveRest> rest;
    size_t targets = 0;       // morph targets (the most of any primitive)
    bool joints = false;      // some primitive has JOINTS_0
    uint16_t max_joint = 0;   // the largest joint index (checked against the skin)
    std::vector<float> weights;  // the mesh's default weights, one per target
  };
  const Deformable* deformable(int mesh) const {
    auto it = deformable_.find(mesh);
    return it == deformable_.end() ? nullptr : &it->second;
  }

 private:
  void primitive(const Json& p, const std::string& what, Mesh& mesh, Deformable& def);
  void deform_data(const Json& p, const Json& attrs, const std::string& what, MeshPrimitive& out, PrimitiveRest& rest,
                   Deformable& def);
  int material_of(const Json& p, const std::string& what) const;
  Document& doc_;
  Scene& scene_;
  int variant_;
  std::map<int, int> meshes_;
  std::map<int, Deformable> deformable_;  // by Scene mesh
};

// Per-vertex tangents from UV derivatives (Lengyel's method) accumulated
// over adjacent triangles, orthogonalised against the normal; w is the
// bitangent's handedness as glTF stores it.
void generate_tangents(MeshPrimitive& p, int uvset);

}  // namespace prism::render::gltf
