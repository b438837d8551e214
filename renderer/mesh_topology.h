#pragma once
// Which surfaces can bound a volume (KHR_materials_volume): the extension
// asks for a closed (manifold) mesh, whose geometry then gives a path
// tracer the path length inside. A transmitting volume material on an open
// surface (a single quad for a window pane, a leaf) cannot be entered and
// left; prism renders it with the extension's thin-walled approximation
// instead: thin walled, absorbing along thickness × thicknessTexture.G
// (mesh units) per crossing (material_extensions.cpp).
#include <vector>

#include "renderer/scene.h"

namespace prism::render {

// Whether the triangles of these primitives form closed surfaces: after
// welding vertices closer than 1e-5 of the parts' size, every edge is
// shared by an even number of triangles (2 for a manifold; 4 where two
// shells touch); degenerate triangles are skipped.
bool closed_surface(const std::vector<const MeshPrimitive*>& parts);

// Sets MeshPrimitive::open_volume on every primitive whose material bounds
// a volume (bounds_volume) while the mesh's primitives of that material do
// not form a closed surface. Called by the loader (and by tests that set
// materials after loading).
void mark_open_volumes(Scene& scene);

}  // namespace prism::render
