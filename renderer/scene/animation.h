#pragma once
// glTF animation: the scene at a time. Channels set node translation,
// rotation, scale and morph weights, and through KHR_animation_pointer the
// properties of animation_pointer.h (LINEAR: lerp, rotations by slerp on
// the shorter arc; STEP; CUBICSPLINE: the spec's Hermite form with its
// in/out tangents, rotations renormalised); times outside the keys clamp
// to the first or last key. Every animation of the file plays by default,
// on one timeline (as Blender plays the actions it exported); channels of
// different animations on the same property conflict, and the animation
// listed first wins. World transforms are recomputed down the node graph,
// instances, cameras and lights re-placed, skins and morph targets
// deformed (deform.h), KHR_node_visibility applied; Scene::bounds follows.
#include <string>
#include <vector>

#include "renderer/scene/scene.h"

namespace prism::render {

// An animation by name or index; throws prism::Error naming the scene and
// listing the animations when there is no such one.
int find_animation(const Scene& scene, const std::string& name_or_index);

// The animations to play: those named (in the order given, duplicates
// dropped), or every one of the file when `names` is empty.
std::vector<int> choose_animations(const Scene& scene, const std::vector<std::string>& names);

// One line per property animated by more than one of `playing`: which
// animation wins (the first listed) and which are ignored there.
std::vector<std::string> animation_conflicts(const Scene& scene, const std::vector<int>& playing);

// The value of one channel at time t (c.width() numbers into out).
void sample_channel(const AnimationChannel& c, double t, double* out);

// Poses `scene` at `seconds` into the animations `playing` (all on one
// timeline; nodes none of them targets keep their rest pose).
void pose_scene(Scene& scene, const std::vector<int>& playing, double seconds);
// One animation.
void pose_scene(Scene& scene, int index, double seconds);

// The rest pose with its deformations (skins at the nodes' own
// transforms, the default morph weights) and node visibility: what the
// loader renders without an animation.
void pose_rest(Scene& scene);

}  // namespace prism::render
