#pragma once
// Glass that KHR_materials_transmission makes thin walled but whose mesh is
// closed (docs/materials.md, "Closed meshes without KHR_materials_volume").
// By the spec a transmissive material without KHR_materials_volume (or with
// thickness 0) is thin walled; Blender's exporter writes exactly that for a
// Principled glass unless the artist sets a thickness, while Cycles renders
// the same closed mesh as solid glass. prism keeps the spec's reading by
// default, names every such material (prism info, the render summary), and
// on request (--closed-transmission solid) reads the mesh as the boundary of
// a clear volume with the material's IOR, as Cycles does.
#include <string>
#include <vector>

#include "renderer/scene/scene.h"

namespace prism::render {

// Transmissive (KHR_materials_transmission > 0), thin-walled materials used
// by at least one mesh whose primitives of that material form a closed
// surface (mesh_topology.h closed_surface): one entry per material, in
// material order.
struct ThinOnClosed {
  int material = -1;
  std::vector<int> meshes;  // the closed meshes that use it
  bool also_open = false;   // some open mesh uses it too (it stays thin there)
};
std::vector<ThinOnClosed> thin_transmission_on_closed_meshes(const Scene& scene);

// Makes those materials bound a volume on their closed meshes: the material
// itself when only closed meshes use it, else a copy named "<name> (solid)"
// that the closed meshes' primitives use. The volume is clear (no
// attenuation) unless the material says otherwise; the IOR is the
// material's. Call before mark_open_volumes.
void make_closed_transmission_solid(Scene& scene, const std::vector<ThinOnClosed>& found);

// "'Glass' (material 2) on mesh 'Sphere'" for each, joined by "; ".
std::string describe(const Scene& scene, const std::vector<ThinOnClosed>& found);

}  // namespace prism::render
