#pragma once
// Which surfaces can bound a volume (KHR_materials_volume): the extension
// asks for a closed (manifold) mesh, whose geometry then gives a path
// tracer the path length inside. A transmitting volume material on an open
// surface (a single quad for a window pane, a leaf) cannot be entered and
// left; prism renders it with the extension's thin-walled approximation
// instead: thin walled, absorbing along thickness × thicknessTexture.G
// (mesh units) per crossing (renderer/shading/shading_inputs.cpp).
#include <vector>

#include "renderer/scene/scene.h"

namespace prism::render {

// Whether the triangles of these primitives form closed surfaces: after
// welding vertices closer than 1e-5 of the parts' size, every edge is
// shared by an even number of triangles (2 for a manifold; 4 where two
// shells touch); degenerate triangles are skipped.
bool closed_surface(const std::vector<const MeshPrimitive*>& parts);

// Whether the triangles of these primitives (one mesh) can shadow light
// the mesh emits (scene.h SelfShadow): planar within 1e-5 of their size;
// or a closed convex surface: after welding, every edge shared by exactly
// two triangles that traverse it in opposite directions, one connected
// piece, every edge convex (each triangle's neighbour on or behind its
// plane, within 1e-5 of the size) and no vertex in front of any triangle's
// plane (every vertex for meshes of ≤ 2048 vertices, else the extreme
// vertices in 26 directions). A closed, connected, embedded surface whose
// edges are all convex bounds a convex body; a self-intersecting mesh is
// not detected.
SelfShadow self_shadow(const std::vector<const MeshPrimitive*>& parts);

// Sets Mesh::self_shadow for every mesh with an emissive primitive and at
// least kMinShadowSkipTriangles, and Instance::shadow_bit for up to 31
// instances of those that never shadow themselves, the ones of most
// triangles first (the classification of a 262144-triangle sphere takes
// ~0.2 s of loading). (A skippable instance is an Embree instance, whose
// transform every other ray pays: a 480-triangle sphere renders 8% slower
// that way, a 262144-triangle one ~22% faster;
// docs/measurements/light-sampling.md, "session 5, the 4-wide tree and
// shadow rays that skip their emitter".)
constexpr size_t kMinShadowSkipTriangles = 4096;
void mark_self_shadowing(Scene& scene);

// Sets MeshPrimitive::open_volume on every primitive whose material bounds
// a volume (bounds_volume) while the mesh's primitives of that material do
// not form a closed surface. Called by the loader (and by tests that set
// materials after loading).
void mark_open_volumes(Scene& scene);

}  // namespace prism::render
