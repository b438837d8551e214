#include "renderer/scene/animation.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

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

void sample_channel(const AnimationChannel& c, double t, double out[4]) {
  const int n = c.path == AnimationChannel::Path::Rotation ? 4 : 3;
  const bool cubic = c.interpolation == AnimationChannel::Interpolation::CubicSpline;
  const size_t stride = size_t(n) * (cubic ? 3 : 1);
  const size_t keys = c.times.size();
  // The value of key k (the middle of the three for CUBICSPLINE).
  auto value = [&](size_t k) { return &c.values[k * stride + (cubic ? size_t(n) : 0)]; };
  auto copy = [&](const float* v) {
    for (int i = 0; i < n; ++i) out[i] = v[i];
    if (n == 4) normalise4(out);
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
      if (n == 4) return slerp(value(k), value(k + 1), s, out);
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
      if (n == 4) normalise4(out);
      return;
    }
  }
}

void pose_scene(Scene& scene, int index, double seconds) {
  if (index < 0 || size_t(index) >= scene.animations.size()) throw Error(scene.source + ": no such animation");
  std::vector<SceneNode> posed = scene.nodes;
  for (const AnimationChannel& c : scene.animations[size_t(index)].channels) {
    double v[4];
    sample_channel(c, seconds, v);
    SceneNode& n = posed[size_t(c.node)];
    switch (c.path) {
      case AnimationChannel::Path::Translation: std::copy(v, v + 3, n.translation); break;
      case AnimationChannel::Path::Rotation: std::copy(v, v + 4, n.rotation); break;
      case AnimationChannel::Path::Scale: std::copy(v, v + 3, n.scale); break;
    }
  }
  // World transforms from the roots down (iteratively: graphs can be deep).
  std::vector<Mat4> world(posed.size());
  std::vector<bool> done(posed.size(), false);
  std::vector<std::pair<int, Mat4>> stack;
  for (int r : scene.roots) stack.push_back({r, Mat4{}});
  while (!stack.empty()) {
    auto [n, parent] = stack.back();
    stack.pop_back();
    const SceneNode& sn = posed[size_t(n)];
    const Mat4 local = sn.has_matrix ? sn.matrix
                                     : Mat4::translation(sn.translation[0], sn.translation[1], sn.translation[2]) *
                                           Mat4::rotation(sn.rotation[0], sn.rotation[1], sn.rotation[2], sn.rotation[3]) *
                                           Mat4::scale(sn.scale[0], sn.scale[1], sn.scale[2]);
    world[size_t(n)] = parent * local;
    done[size_t(n)] = true;
    for (int c : sn.children) stack.push_back({c, world[size_t(n)]});
  }
  for (Instance& inst : scene.instances)
    if (inst.node >= 0 && done[size_t(inst.node)]) inst.set_transform(world[size_t(inst.node)] * inst.local);
  for (CameraDesc& c : scene.cameras)
    if (c.node >= 0 && done[size_t(c.node)]) c.to_world = world[size_t(c.node)];
  for (PunctualLight& L : scene.lights)
    if (L.node >= 0 && done[size_t(L.node)]) {
      L.position = world[size_t(L.node)].point({0, 0, 0});
      L.direction = normalize(world[size_t(L.node)].vector({0, 0, -1}));
    }
  scene.bounds = Bounds3f{};
  for (const Instance& inst : scene.instances) {
    const Bounds3f& b = scene.meshes[size_t(inst.mesh)].bounds;
    for (int k = 0; k < 8; ++k)
      scene.bounds.extend(inst.to_world.point({k & 1 ? b.hi.x : b.lo.x, k & 2 ? b.hi.y : b.lo.y, k & 4 ? b.hi.z : b.lo.z}));
  }
}

}  // namespace prism::render
