#include "renderer/gltf/animations.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "renderer/gltf/accessors.h"
#include "renderer/gltf/json_access.h"
#include "renderer/scene/animation_pointer.h"

namespace prism::render::gltf {
namespace {

// Why a channel's keys cannot be played ("" when they can). An input
// accessor without bufferView is all zeros (the validator accepts it): every
// key at t = 0, so the channel holds its last key, as a viewer evaluating at
// or after the last key shows it; the keys collapse to that one. Otherwise
// times must be finite, non-negative and strictly increasing.
std::string check_keys(const AccessorInfo& input, AnimationChannel& ch) {
  const size_t n = ch.times.size();
  if (n == 0) return "no keys";
  const size_t per_key = ch.values.size() / n;
  bool all_zero = true;
  for (float t : ch.times) all_zero &= t == 0.0f;
  if (all_zero && input.buffer_view < 0 && n > 1) {
    ch.values.erase(ch.values.begin(), ch.values.end() - std::ptrdiff_t(per_key));
    ch.times.assign(1, 0.0f);
  }
  for (size_t k = 0; k < ch.times.size(); ++k)
    if (!std::isfinite(ch.times[k]) || ch.times[k] < 0 || (k && !(ch.times[k] > ch.times[k - 1])))
      return "input key " + std::to_string(k) + " is not a finite time after the previous one";
  for (float v : ch.values)
    if (!std::isfinite(v)) return "output holds a NaN or Inf";
  return "";
}

}  // namespace

namespace {

size_t punctual_light_count(Document& doc) {
  const Json* ext = object_member(doc, doc.json, "extensions", "the root");
  const Json* kl = ext ? member(*ext, "KHR_lights_punctual") : nullptr;
  const Json* list = kl && kl->is_object() ? member(*kl, "lights") : nullptr;
  return list && list->is_array() ? list->size() : 0;
}

}  // namespace

void read_animations(Document& doc, Scene& scene) {
  const Json& list = doc.array("animations");
  std::vector<bool> moves(scene.nodes.size(), false), weights_animated(scene.nodes.size(), false),
      visibility_animated(scene.nodes.size(), false);
  std::set<std::string> unrendered;  // pointers to what prism does not render
  std::vector<int> mesh_weights_animated;
  for (size_t a = 0; a < list.size(); ++a) {
    const std::string what = "animation " + std::to_string(a);
    const Json& ga = doc.element("animations", int64_t(a), what);
    Animation anim;
    anim.name = string(doc, ga, "name", what, what);
    const Json* samplers = array_member(doc, ga, "samplers", what);
    const Json* channels = array_member(doc, ga, "channels", what);
    if (!samplers || !channels) doc.fail(what + ": needs samplers and channels");
    anim.start = INFINITY, anim.end = -INFINITY;
    bool skipped = false;
    // What this animation animates on which node, marked only if it plays.
    enum class Mark { Moves, Weights, Visibility };
    std::vector<std::pair<int, Mark>> anim_marks;
    for (size_t c = 0; c < channels->size(); ++c) {
      const std::string cwhat = what + " channel " + std::to_string(c);
      const Json& ch = (*channels)[c];
      if (!ch.is_object()) doc.fail(cwhat + " must be an object");
      const int64_t si = integer(doc, ch, "sampler", -1, cwhat);
      if (si < 0 || size_t(si) >= samplers->size()) doc.fail(cwhat + ": sampler " + std::to_string(si) + " does not exist");
      const Json* target = object_member(doc, ch, "target", cwhat);
      if (!target) doc.fail(cwhat + ": has no target");
      const std::string path = string(doc, *target, "path", "", cwhat);
      AnimationChannel out;
      int comps = 3;
      int node = -1;
      bool weight_list = false;  // weights: SCALAR outputs, one per morph target per key
      if (path == "pointer") {
        // KHR_animation_pointer: the property is a JSON pointer.
        const Json* ext = object_member(doc, *target, "extensions", cwhat);
        const Json* kap = ext ? member(*ext, "KHR_animation_pointer") : nullptr;
        if (!kap || !kap->is_object()) {
          doc.warn(cwhat + ": path 'pointer' without KHR_animation_pointer; channel ignored");
          continue;
        }
        out.target = string(doc, *kap, "pointer", "", cwhat + " KHR_animation_pointer");
        int index = -1;
        out.pointer = match_pointer(out.target, index);
        if (out.pointer < 0) {
          unrendered.insert(printable(out.target, 80));
          continue;
        }
        const PointerTarget& pt = pointer_targets()[size_t(out.pointer)];
        size_t count = 0;
        switch (pt.collection) {
          case PointerTarget::Collection::Node: count = scene.nodes.size(); break;
          case PointerTarget::Collection::Mesh: count = doc.array("meshes").size(); break;
          case PointerTarget::Collection::Material: count = scene.materials.size(); break;
          case PointerTarget::Collection::Camera: count = scene.cameras.size(); break;
          case PointerTarget::Collection::Light: count = punctual_light_count(doc); break;
        }
        if (index < 0 || size_t(index) >= count) {
          doc.warn(cwhat + ": pointer " + printable(out.target, 80) + " names nothing in the file; channel ignored");
          continue;
        }
        out.path = AnimationChannel::Path::Pointer;
        out.node = index;
        out.quaternion = pt.quaternion;
        comps = pt.components;
        if (pt.collection == PointerTarget::Collection::Node) node = index;
        if (comps == 0) {  // weights: one per morph target
          comps = -1;
          if (pt.collection == PointerTarget::Collection::Node) {
            for (const Deformer& d : scene.deformers)
              if (d.node == index) comps = int(d.targets);
          } else {
            for (const Deformer& d : scene.deformers)
              if (d.gltf_mesh == index) comps = int(d.targets), mesh_weights_animated.push_back(index);
          }
          if (comps <= 0) {
            doc.warn(cwhat + ": " + out.target + " animates the weights of no morphed mesh; channel ignored");
            continue;
          }
        }
        const bool trs = pt.set == pointer_targets()[0].set || pt.set == pointer_targets()[1].set ||
                         pt.set == pointer_targets()[2].set;
        if (trs && scene.nodes[size_t(index)].has_matrix)
          doc.fail(cwhat + ": node " + std::to_string(index) + " has a matrix, which animations may not target");
        weight_list = pt.components == 0;
      } else {
        node = index_into(doc, *target, "node", "nodes", cwhat);
        if (node < 0) continue;  // the spec: an extension may target something else
        out.node = node;
        if (path == "translation") out.path = AnimationChannel::Path::Translation;
        else if (path == "rotation") out.path = AnimationChannel::Path::Rotation, comps = 4, out.quaternion = true;
        else if (path == "scale") out.path = AnimationChannel::Path::Scale;
        else if (path == "weights") {
          out.path = AnimationChannel::Path::Weights;
          comps = -1;
          weight_list = true;
          for (const Deformer& d : scene.deformers)
            if (d.node == node) comps = int(d.targets);
          if (comps <= 0) {
            doc.warn(cwhat + ": node " + std::to_string(node) + " has no morphed mesh; weights channel ignored");
            continue;
          }
        } else {
          doc.warn(cwhat + ": unknown path '" + printable(path, 20) + "'; channel ignored");
          continue;
        }
        if (out.path != AnimationChannel::Path::Weights && scene.nodes[size_t(node)].has_matrix)
          doc.fail(cwhat + ": node " + std::to_string(node) + " has a matrix, which animations may not target");
        out.target = "/nodes/" + std::to_string(node) + "/" + path;
      }
      out.components = comps;
      const std::string swhat = what + " sampler " + std::to_string(si);
      const Json& sm = (*samplers)[size_t(si)];
      if (!sm.is_object()) doc.fail(swhat + " must be an object");
      const std::string interp = string(doc, sm, "interpolation", "LINEAR", swhat);
      if (interp == "LINEAR") out.interpolation = AnimationChannel::Interpolation::Linear;
      else if (interp == "STEP") out.interpolation = AnimationChannel::Interpolation::Step;
      else if (interp == "CUBICSPLINE") out.interpolation = AnimationChannel::Interpolation::CubicSpline;
      else {
        doc.warn(swhat + ": unknown interpolation '" + printable(interp, 20) + "'; channel ignored");
        continue;
      }
      const int in = index_into(doc, sm, "input", "accessors", swhat);
      const int outp = index_into(doc, sm, "output", "accessors", swhat);
      if (in < 0 || outp < 0) doc.fail(swhat + ": needs input and output");
      const Elements times = read_accessor(doc, in, swhat + " input", {"SCALAR"});
      if (!times.count) {
        doc.warn(swhat + " input: no keys; channel ignored");
        continue;
      }
      const char* type = weight_list ? "SCALAR" : comps == 4 ? "VEC4" : comps == 3 ? "VEC3" : comps == 2 ? "VEC2" : "SCALAR";
      const Elements values = read_accessor(doc, outp, swhat + " output", {type});
      const size_t per_key = (out.interpolation == AnimationChannel::Interpolation::CubicSpline ? 3 : 1) *
                             size_t(weight_list ? comps : 1);
      if (values.count != times.count * per_key)
        doc.fail(swhat + ": " + std::to_string(values.count) + " output values for " + std::to_string(times.count) +
                 " keys (" + interp + " needs " + std::to_string(times.count * per_key) + ")");
      out.times = times.values;
      out.values = values.values;
      // Bad keys spoil only this animation (docs/gltf-loader.md, "Conformance").
      const std::string bad = check_keys(accessor_info(doc, in, swhat + " input"), out);
      if (!bad.empty()) {
        doc.warn(swhat + ": " + bad + "; animation " + std::to_string(a) + " skipped (it renders at rest)");
        skipped = true;
        break;
      }
      anim.start = std::min(anim.start, out.times.front());
      anim.end = std::max(anim.end, out.times.back());
      if (node >= 0)
        anim_marks.push_back({node, weight_list                                               ? Mark::Weights
                                    : out.target.find("KHR_node_visibility") != std::string::npos ? Mark::Visibility
                                                                                                : Mark::Moves});
      anim.channels.push_back(std::move(out));
    }
    if (skipped) anim.channels.clear();  // kept by name and index, so --animation still finds it
    else
      for (const auto& [n, mark] : anim_marks)
        (mark == Mark::Weights ? weights_animated : mark == Mark::Visibility ? visibility_animated : moves)[size_t(n)] =
            true;
    if (anim.channels.empty()) anim.start = anim.end = 0;
    scene.animations.push_back(std::move(anim));
  }
  // A node moves when it or an ancestor is animated.
  std::vector<bool> moved(scene.nodes.size(), false);
  std::vector<std::pair<int, bool>> stack;
  for (int r : scene.roots) stack.push_back({r, false});
  while (!stack.empty()) {
    auto [n, parent] = stack.back();
    stack.pop_back();
    const bool m = parent || moves[size_t(n)];
    if (moved[size_t(n)] && !m) continue;
    moved[size_t(n)] = m;
    for (int c : scene.nodes[size_t(n)].children) stack.push_back({c, m});
  }
  for (Instance& inst : scene.instances) inst.animated = inst.node >= 0 && moved[size_t(inst.node)];
  // Visibility: re-enabled per frame like a move.
  std::vector<bool> shown(scene.nodes.size(), false);
  stack.clear();
  for (int r : scene.roots) stack.push_back({r, false});
  while (!stack.empty()) {
    auto [n, parent] = stack.back();
    stack.pop_back();
    const bool m = parent || visibility_animated[size_t(n)];
    if (shown[size_t(n)] && !m) continue;
    shown[size_t(n)] = m;
    for (int c : scene.nodes[size_t(n)].children) stack.push_back({c, m});
  }
  for (Instance& inst : scene.instances) inst.animated = inst.animated || (inst.node >= 0 && shown[size_t(inst.node)]);
  // A deformer deforms per frame when a joint of its skin moves or its
  // weights are animated.
  for (const Deformer& d : scene.deformers) {
    bool deforms = weights_animated[size_t(d.node)] ||
                   std::find(mesh_weights_animated.begin(), mesh_weights_animated.end(), d.gltf_mesh) != mesh_weights_animated.end();
    if (d.skin >= 0)
      for (int j : scene.skins[size_t(d.skin)].joints) deforms = deforms || moved[size_t(j)];
    if (deforms) scene.instances[size_t(d.instance)].deforms = true;
  }
  if (!unrendered.empty()) {
    std::string list;
    for (const std::string& u : unrendered) list += (list.empty() ? "" : ", ") + u;
    doc.warn("KHR_animation_pointer: " + std::to_string(unrendered.size()) +
             " animated pointer(s) name what prism does not render, ignored: " + list);
  }
}

}  // namespace prism::render::gltf
