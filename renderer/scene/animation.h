#pragma once
// glTF animation: the scene at a time. Channels set node translation,
// rotation and scale (LINEAR: lerp, rotations by slerp on the shorter arc;
// STEP; CUBICSPLINE: the spec's Hermite form with its in/out tangents,
// rotations renormalised); times outside the keys clamp to the first or
// last key. World transforms are recomputed down the node graph and
// instances, cameras and lights re-placed; Scene::bounds follows.
#include <string>

#include "renderer/scene/scene.h"

namespace prism::render {

// An animation by name or index; throws prism::Error naming the scene and
// listing the animations when there is no such one.
int find_animation(const Scene& scene, const std::string& name_or_index);

// The value of one channel at time t (3 or 4 numbers into out).
void sample_channel(const AnimationChannel& c, double t, double out[4]);

// Poses `scene` at `seconds` into animation `index` (other animations are
// not applied; nodes they target keep their rest pose).
void pose_scene(Scene& scene, int index, double seconds);

}  // namespace prism::render
