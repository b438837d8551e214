#include "renderer/gltf/skins.h"

#include <cmath>

#include "renderer/gltf/accessors.h"
#include "renderer/gltf/json_access.h"

namespace prism::render::gltf {

void read_skins(Document& doc, Scene& scene) {
  const Json& list = doc.array("skins");
  const size_t nodes = doc.array("nodes").size();
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string what = "skin " + std::to_string(i);
    const Json& gs = doc.element("skins", int64_t(i), what);
    Skin skin;
    skin.name = string(doc, gs, "name", what, what);
    const Json* joints = array_member(doc, gs, "joints", what);
    if (!joints || joints->empty()) doc.fail(what + ": has no joints");
    // Joint indices per vertex are 16-bit (UNSIGNED_SHORT at most).
    if (joints->size() > 65536) doc.fail(what + ": " + std::to_string(joints->size()) + " joints, more than 65536");
    for (const Json& j : *joints) {
      if (!j.is_number_integer() || j.get<int64_t>() < 0 || uint64_t(j.get<int64_t>()) >= nodes)
        doc.fail(what + ": joint " + printable(j.dump(), 20) + " is not a node");
      skin.joints.push_back(j.get<int>());
    }
    skin.inverse_bind.assign(skin.joints.size(), Mat4{});
    const int ibm = index_into(doc, gs, "inverseBindMatrices", "accessors", what);
    if (ibm >= 0) {
      const Elements m = read_accessor(doc, ibm, what + " inverseBindMatrices", {"MAT4"});
      if (m.count < skin.joints.size())
        doc.fail(what + " inverseBindMatrices: " + std::to_string(m.count) + " matrices for " +
                 std::to_string(skin.joints.size()) + " joints");
      for (size_t j = 0; j < skin.joints.size(); ++j)
        for (int k = 0; k < 16; ++k) {
          const float v = m.values[16 * j + size_t(k)];
          if (!std::isfinite(v)) doc.fail(what + " inverseBindMatrices: matrix " + std::to_string(j) + " is not finite");
          skin.inverse_bind[j].m[k] = v;  // both column-major
        }
    }
    scene.skins.push_back(std::move(skin));
  }
}

}  // namespace prism::render::gltf
