#pragma once
// KHR_animation_pointer: the animatable properties prism renders, as one
// table from JSON-pointer patterns ("/materials/{}/emissiveFactor", `{}`
// the index) to setters (animation_pointer.cpp). A new animatable
// property is one line in that table; a pointer that matches no pattern
// names something prism does not render, and the loader ignores its
// channel with one warning.
#include <string>
#include <vector>

#include "renderer/scene/scene.h"

namespace prism::render {

// What a setter writes into: the scene, and the node graph being posed
// (node properties are set before world transforms are computed).
struct PoseState {
  Scene& scene;
  std::vector<SceneNode>& nodes;
};

struct PointerTarget {
  enum class Collection : uint8_t { Node, Mesh, Material, Light, Camera };
  const char* pattern;  // "{}" stands for the index
  Collection collection;
  int components;        // numbers per key; 0: the morph-target count (weights)
  bool quaternion = false;
  bool node_stage = false;  // sets SceneNode values (before world transforms)
  // n numbers at v into the element `index` of the collection (checked by
  // the loader to exist).
  void (*set)(PoseState& state, int index, const double* v, int n) = nullptr;
};

// The table, in a fixed order (a channel keeps its entry's position).
const std::vector<PointerTarget>& pointer_targets();

// The table entry matching `pointer`, with the index it names; -1 when
// prism does not render what it points to.
int match_pointer(const std::string& pointer, int& index);

}  // namespace prism::render
