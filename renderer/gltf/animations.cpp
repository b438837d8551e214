#include "renderer/gltf/animations.h"

#include <cmath>

#include "renderer/gltf/accessors.h"
#include "renderer/gltf/json_access.h"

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

void read_animations(Document& doc, Scene& scene) {
  const Json& list = doc.array("animations");
  std::vector<bool> moves(scene.nodes.size(), false);
  bool warned_weights = false;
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
    std::vector<int> anim_moves;  // nodes this animation moves
    for (size_t c = 0; c < channels->size(); ++c) {
      const std::string cwhat = what + " channel " + std::to_string(c);
      const Json& ch = (*channels)[c];
      if (!ch.is_object()) doc.fail(cwhat + " must be an object");
      const int64_t si = integer(doc, ch, "sampler", -1, cwhat);
      if (si < 0 || size_t(si) >= samplers->size()) doc.fail(cwhat + ": sampler " + std::to_string(si) + " does not exist");
      const Json* target = object_member(doc, ch, "target", cwhat);
      if (!target) doc.fail(cwhat + ": has no target");
      const std::string path = string(doc, *target, "path", "", cwhat);
      const int node = index_into(doc, *target, "node", "nodes", cwhat);
      if (node < 0) continue;  // the spec: an extension may target something else
      AnimationChannel out;
      out.node = node;
      int comps = 3;
      if (path == "translation") out.path = AnimationChannel::Path::Translation;
      else if (path == "rotation") out.path = AnimationChannel::Path::Rotation, comps = 4;
      else if (path == "scale") out.path = AnimationChannel::Path::Scale;
      else if (path == "weights") {
        if (!warned_weights) doc.warn(cwhat + ": morph target weights are not animated");
        warned_weights = true;
        continue;
      } else {
        doc.warn(cwhat + ": unknown path '" + printable(path, 20) + "'; channel ignored");
        continue;
      }
      if (scene.nodes[size_t(node)].has_matrix)
        doc.fail(cwhat + ": node " + std::to_string(node) + " has a matrix, which animations may not target");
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
      const Elements values = read_accessor(doc, outp, swhat + " output", {comps == 4 ? "VEC4" : "VEC3"});
      const size_t per_key = out.interpolation == AnimationChannel::Interpolation::CubicSpline ? 3 : 1;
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
      anim_moves.push_back(node);
      anim.channels.push_back(std::move(out));
    }
    if (skipped) anim.channels.clear();  // kept by name and index, so --animation still finds it
    else
      for (int n : anim_moves) moves[size_t(n)] = true;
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
}

}  // namespace prism::render::gltf
