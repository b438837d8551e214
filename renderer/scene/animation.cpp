#include "renderer/scene/animation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "common/error.h"
#include "renderer/scene/animation_pointer.h"
#include "renderer/scene/deform.h"

namespace prism::render {
namespace {

void normalise4(double q[4]) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n > 0)
    for (int i = 0; i < 4; ++i) q[i] /= n;
}

void slerp(const float* a, const float* b, double s, double out[4]) {
  double qa[4] = {a[0], a[1], a[2], a[3]}, qb[4] = {b[0], b[1], b[2], b[3]};
  normalise4(qa);
  normalise4(qb);
  double d = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3];
  if (d < 0) {  // the shorter arc
    for (double& v : qb) v = -v;
    d = -d;
  }
  double wa = 1 - s, wb = s;
  if (d < 0.9995) {
    const double theta = std::acos(std::min(d, 1.0));
    wa = std::sin((1 - s) * theta) / std::sin(theta);
    wb = std::sin(s * theta) / std::sin(theta);
  }
  for (int i = 0; i < 4; ++i) out[i] = wa * qa[i] + wb * qb[i];
  normalise4(out);
}

}  // namespace

int find_animation(const Scene& scene, const std::string& key) {
  for (size_t i = 0; i < scene.animations.size(); ++i)
    if (scene.animations[i].name == key) return int(i);
  char* end = nullptr;
  const long i = std::strtol(key.c_str(), &end, 10);
  if (!key.empty() && end && *end == 0 && i >= 0 && size_t(i) < scene.animations.size()) return int(i);
  std::string names;
  for (size_t k = 0; k < scene.animations.size(); ++k)
    names += (k ? ", " : "") + std::to_string(k) + " '" + scene.animations[k].name + "'";
  throw Error(scene.source + ": no animation '" + key + "' (" +
              (names.empty() ? std::string("the file has no animations") : "its animations: " + names) + ")");
}

void sample_channel(const AnimationChannel& c, double t, double* out) {
  const int n = c.width();
  const bool quat = c.quaternion || c.path == AnimationChannel::Path::Rotation;
  const bool cubic = c.interpolation == AnimationChannel::Interpolation::CubicSpline;
  const size_t stride = size_t(n) * (cubic ? 3 : 1);
  const size_t keys = c.times.size();
  // The value of key k (the middle of the three for CUBICSPLINE).
  auto value = [&](size_t k) { return &c.values[k * stride + (cubic ? size_t(n) : 0)]; };
  auto copy = [&](const float* v) {
    for (int i = 0; i < n; ++i) out[i] = v[i];
    if (quat) normalise4(out);
  };
  if (keys == 1 || t <= c.times.front()) return copy(value(0));
  if (t >= c.times.back()) return copy(value(keys - 1));
  const size_t k = size_t(std::upper_bound(c.times.begin(), c.times.end(), float(t)) - c.times.begin()) - 1;
  const double t0 = c.times[k], t1 = c.times[k + 1], td = t1 - t0;
  const double s = td > 0 ? std::clamp((t - t0) / td, 0.0, 1.0) : 0.0;
  switch (c.interpolation) {
    case AnimationChannel::Interpolation::Step:
      return copy(value(k));
    case AnimationChannel::Interpolation::Linear:
      if (quat) return slerp(value(k), value(k + 1), s, out);
      for (int i = 0; i < n; ++i) out[i] = (1 - s) * value(k)[i] + s * value(k + 1)[i];
      return;
    case AnimationChannel::Interpolation::CubicSpline: {
      // p(s) = (2s³−3s²+1) v_k + td (s³−2s²+s) b_k + (−2s³+3s²) v_k+1 + td (s³−s²) a_k+1
      const float* bk = &c.values[k * stride + 2 * size_t(n)];  // out-tangent of k
      const float* ak1 = &c.values[(k + 1) * stride];            // in-tangent of k+1
      const double s2 = s * s, s3 = s2 * s;
      for (int i = 0; i < n; ++i)
        out[i] = (2 * s3 - 3 * s2 + 1) * value(k)[i] + td * (s3 - 2 * s2 + s) * bk[i] +
                 (-2 * s3 + 3 * s2) * value(k + 1)[i] + td * (s3 - s2) * ak1[i];
      if (quat) normalise4(out);
      return;
    }
  }
}

namespace {

// The property a channel sets, as a JSON pointer (channels built by hand
// may leave `target` empty).
std::string animated_property_of(const AnimationChannel& c) {
  if (!c.target.empty()) return c.target;
  static const char* const names[] = {"translation", "rotation", "scale", "weights", "pointer"};
  return "/nodes/" + std::to_string(c.node) + "/" + names[int(c.path)];
}

}  // namespace

std::vector<int> choose_animations(const Scene& scene, const std::vector<std::string>& names) {
  std::vector<int> out;
  if (names.empty()) {
    for (size_t i = 0; i < scene.animations.size(); ++i) out.push_back(int(i));
    return out;
  }
  for (const std::string& n : names) {
    const int i = find_animation(scene, n);
    if (std::find(out.begin(), out.end(), i) == out.end()) out.push_back(i);
  }
  return out;
}

std::vector<std::string> animation_conflicts(const Scene& scene, const std::vector<int>& playing) {
  std::map<std::string, int> owner;  // property -> the animation that sets it
  std::map<std::string, std::vector<int>> losers;
  std::vector<std::string> order;
  for (int a : playing) {
    std::set<std::string> mine;
    for (const AnimationChannel& c : scene.animations[size_t(a)].channels) {
      const std::string t = animated_property_of(c);
      auto it = owner.find(t);
      if (it == owner.end()) {
        mine.insert(t);
      } else if (it->second != a) {
        auto& l = losers[t];
        if (l.empty()) order.push_back(t);
        if (std::find(l.begin(), l.end(), a) == l.end()) l.push_back(a);
      }
    }
    for (const std::string& t : mine) owner.emplace(t, a);
  }
  auto label = [&](int a) { return std::to_string(a) + " '" + scene.animations[size_t(a)].name + "'"; };
  std::vector<std::string> lines;
  for (const std::string& t : order) {
    std::string ignored;
    for (int a : losers[t]) ignored += (ignored.empty() ? "" : ", ") + label(a);
    lines.push_back("animations " + label(owner[t]) + " and " + ignored + " both animate " + t + "; " +
                    label(owner[t]) + " (listed first) wins");
  }
  return lines;
}

namespace {

// World transforms of the posed graph; instances, cameras and lights
// re-placed, visibility, deformation and bounds.
void place_posed_nodes(Scene& scene, const std::vector<SceneNode>& posed) {
  // World transforms from the roots down (iteratively: graphs can be deep).
  std::vector<Mat4> world(posed.size());
  std::vector<bool> done(posed.size(), false), visible(posed.size(), true);
  std::vector<std::tuple<int, Mat4, bool>> stack;
  for (int r : scene.roots) stack.push_back({r, Mat4{}, true});
  while (!stack.empty()) {
    auto [n, parent, parent_visible] = stack.back();
    stack.pop_back();
    const SceneNode& sn = posed[size_t(n)];
    const Mat4 local = sn.has_matrix ? sn.matrix
                                     : Mat4::translation(sn.translation[0], sn.translation[1], sn.translation[2]) *
                                           Mat4::rotation(sn.rotation[0], sn.rotation[1], sn.rotation[2], sn.rotation[3]) *
                                           Mat4::scale(sn.scale[0], sn.scale[1], sn.scale[2]);
    world[size_t(n)] = parent * local;
    done[size_t(n)] = true;
    visible[size_t(n)] = parent_visible && sn.visible;
    for (int c : sn.children) stack.push_back({c, world[size_t(n)], visible[size_t(n)]});
  }
  for (Instance& inst : scene.instances)
    if (inst.node >= 0 && done[size_t(inst.node)]) {
      inst.set_transform(world[size_t(inst.node)] * inst.local);
      inst.visible = visible[size_t(inst.node)];
    }
  for (CameraDesc& c : scene.cameras)
    if (c.node >= 0 && done[size_t(c.node)]) c.to_world = world[size_t(c.node)];
  for (PunctualLight& L : scene.lights)
    if (L.node >= 0 && done[size_t(L.node)]) {
      L.position = world[size_t(L.node)].point({0, 0, 0});
      L.direction = normalize(world[size_t(L.node)].vector({0, 0, -1}));
      L.visible = visible[size_t(L.node)];
    }
  if (!scene.deformers.empty()) deform_meshes(scene, world, posed);
  scene.bounds = Bounds3f{};
  for (const Instance& inst : scene.instances) {
    const Bounds3f& b = scene.meshes[size_t(inst.mesh)].bounds;
    for (int k = 0; k < 8; ++k)
      scene.bounds.extend(inst.to_world.point({k & 1 ? b.hi.x : b.lo.x, k & 2 ? b.hi.y : b.lo.y, k & 4 ? b.hi.z : b.lo.z}));
  }
}

}  // namespace

void pose_scene(Scene& scene, const std::vector<int>& playing, double seconds) {
  std::vector<SceneNode> posed = scene.nodes;
  PoseState state{scene, posed};
  std::set<std::string> taken;  // properties an earlier animation set: it wins
  std::vector<double> v;
  for (int a : playing) {
    if (a < 0 || size_t(a) >= scene.animations.size()) throw Error(scene.source + ": no such animation");
    std::set<std::string> mine;
    for (const AnimationChannel& c : scene.animations[size_t(a)].channels) {
      const std::string t = animated_property_of(c);
      if (taken.count(t)) continue;
      mine.insert(t);
      v.assign(size_t(std::max(4, c.width())), 0.0);
      sample_channel(c, seconds, v.data());
      // (A pointer channel's index names a material, light, ...: not a node.)
      auto node = [&]() -> SceneNode& { return posed[size_t(c.node)]; };
      switch (c.path) {
        case AnimationChannel::Path::Translation: std::copy(v.begin(), v.begin() + 3, node().translation); break;
        case AnimationChannel::Path::Rotation: std::copy(v.begin(), v.begin() + 4, node().rotation); break;
        case AnimationChannel::Path::Scale: std::copy(v.begin(), v.begin() + 3, node().scale); break;
        case AnimationChannel::Path::Weights: node().weights.assign(v.begin(), v.begin() + c.width()); break;
        case AnimationChannel::Path::Pointer: pointer_targets()[size_t(c.pointer)].set(state, c.node, v.data(), c.width()); break;
      }
    }
    taken.insert(mine.begin(), mine.end());
  }
  place_posed_nodes(scene, posed);
}

void pose_scene(Scene& scene, int index, double seconds) { pose_scene(scene, std::vector<int>{index}, seconds); }

void pose_rest(Scene& scene) { place_posed_nodes(scene, scene.nodes); }

}  // namespace prism::render
