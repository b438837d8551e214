#pragma once
// Skinning and morph targets (glTF 2.0 §3.7.2.2, §3.7.3): the attributes
// of every Deformer's mesh for a pose, from its rest data.
//   morph:  x = x_base + Σ_t w_t Δx_t        (POSITION, NORMAL, TANGENT)
//   skin:   x' = Σ_k w_k J_k x,  J_k = world(joint_k) · inverseBind_k
// Normals are transformed by the cofactor matrix of the blended J (the
// inverse transpose up to scale) and renormalised, tangents by J; a
// skinned instance is placed by the identity (the node's own transform is
// ignored, the spec's rule). Mesh bounds follow.
#include <vector>

#include "renderer/scene/scene.h"

namespace prism::render {

// world: every node's world transform at the pose; nodes: the posed graph
// (morph weights).
void deform_meshes(Scene& scene, const std::vector<Mat4>& world, const std::vector<SceneNode>& nodes);

}  // namespace prism::render
