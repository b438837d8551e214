#include "renderer/scene/closed_transmission.h"

#include "renderer/scene/mesh_topology.h"

namespace prism::render {
namespace {

bool thin_glass(const Material& m) { return m.transmission > 0 && m.thin_walled; }

}  // namespace

std::vector<ThinOnClosed> thin_transmission_on_closed_meshes(const Scene& scene) {
  std::vector<ThinOnClosed> out;
  for (size_t mat = 0; mat < scene.materials.size(); ++mat) {
    if (!thin_glass(scene.materials[mat])) continue;
    ThinOnClosed t;
    t.material = int(mat);
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
      std::vector<const MeshPrimitive*> parts;
      for (const MeshPrimitive& p : scene.meshes[m].primitives)
        if (p.material == int(mat)) parts.push_back(&p);
      if (parts.empty()) continue;
      if (closed_surface(parts)) t.meshes.push_back(int(m));
      else t.also_open = true;
    }
    if (!t.meshes.empty()) out.push_back(std::move(t));
  }
  return out;
}

void make_closed_transmission_solid(Scene& scene, const std::vector<ThinOnClosed>& found) {
  for (const ThinOnClosed& t : found) {
    int target = t.material;
    if (t.also_open) {  // the open meshes keep the thin-walled original
      Material copy = scene.materials[size_t(t.material)];
      copy.name += " (solid)";
      scene.materials.push_back(std::move(copy));
      target = int(scene.materials.size()) - 1;
      for (int m : t.meshes)
        for (MeshPrimitive& p : scene.meshes[size_t(m)].primitives)
          if (p.material == t.material) p.material = target;
    }
    scene.materials[size_t(target)].thin_walled = false;  // bounds_volume(): a medium of the material's IOR
  }
}

std::string describe(const Scene& scene, const std::vector<ThinOnClosed>& found) {
  std::string out;
  for (const ThinOnClosed& t : found) {
    if (!out.empty()) out += "; ";
    const std::string& name = scene.materials[size_t(t.material)].name;
    out += (name.empty() ? std::string() : "'" + name + "' ") + "(material " + std::to_string(t.material) + ") on ";
    for (size_t i = 0; i < t.meshes.size() && i < 4; ++i)
      out += (i ? ", mesh " : "mesh ") + (scene.meshes[size_t(t.meshes[i])].name.empty()
                                               ? std::to_string(t.meshes[i])
                                               : "'" + scene.meshes[size_t(t.meshes[i])].name + "'");
    if (t.meshes.size() > 4) out += " and " + std::to_string(t.meshes.size() - 4) + " more";
  }
  return out;
}

}  // namespace prism::render
