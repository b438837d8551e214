#include "renderer/scene/camera.h"

#include <string>

#include "common/error.h"

namespace prism::render {

Camera::Camera(const CameraDesc& desc, int width, int height)
    : desc_(desc), width_(width), height_(height) {
  origin_ = desc.to_world.point({0, 0, 0});
  // Scale in the camera node is not a zoom: normalise the basis.
  right_ = normalize(desc.to_world.vector({1, 0, 0}));
  up_ = normalize(desc.to_world.vector({0, 1, 0}));
  forward_ = normalize(desc.to_world.vector({0, 0, -1}));
  tan_half_ = std::tan(0.5f * desc.yfov);
  aspect_ = float(width) / float(height);
}

Ray Camera::generate(float px, float py) const {
  const float sx = 2.0f * px / float(width_) - 1.0f;  // -1 left .. 1 right
  const float sy = 1.0f - 2.0f * py / float(height_);  // 1 top .. -1 bottom
  Ray r;
  if (desc_.projection == Projection::Orthographic) {
    r.o = origin_ + right_ * (sx * desc_.ymag * aspect_) + up_ * (sy * desc_.ymag);
    r.d = forward_;
    r.tmin = desc_.znear;
  } else {
    const Vec3f d = forward_ + right_ * (sx * tan_half_ * aspect_) + up_ * (sy * tan_half_);
    const float len = length(d);
    r.o = origin_;
    r.d = d / len;
    r.tmin = desc_.znear / len;  // the near plane, not a sphere
  }
  return r;
}

namespace {

// The camera-to-world matrix of an orthonormal frame (the camera looks down
// -back) placed at `eye`.
Mat4 camera_to_world(Vec3f right, Vec3f up, Vec3f back, Vec3f eye) {
  Mat4 m;
  for (int i = 0; i < 3; ++i) {
    m.at(i, 0) = right[i];
    m.at(i, 1) = up[i];
    m.at(i, 2) = back[i];
    m.at(i, 3) = eye[i];
  }
  return m;
}

}  // namespace

CameraDesc frame_bounds(const Bounds3f& b, float aspect) {
  CameraDesc c;
  c.name = "auto";
  c.yfov = 0.6f;
  Vec3f center{0, 0, 0};
  float radius = 1;
  if (!b.empty()) {
    center = b.center();
    radius = std::max(0.5f * length(b.diagonal()), 1e-4f);
  }
  const float half = 0.5f * std::min(c.yfov, 2.0f * std::atan(std::tan(0.5f * c.yfov) * aspect));
  const float dist = radius / std::sin(half) * 1.02f;
  const Vec3f back = normalize({0.35f, 0.3f, 1.0f});
  const Vec3f eye = center + back * dist;
  const Vec3f right = normalize(cross({0, 1, 0}, back));
  const Vec3f up = cross(back, right);
  c.to_world = camera_to_world(right, up, back, eye);
  c.znear = 0;
  return c;
}

CameraDesc look_at_camera(Vec3f from, Vec3f at, Vec3f up, float yfov) {
  if (!finite(from) || !finite(at) || !finite(up)) throw Error("camera: --look-from, --look-at and --up must be finite");
  if (!(yfov > 0 && yfov < 3.14159f)) throw Error("camera: --yfov " + std::to_string(yfov) + " is not in (0, pi)");
  const Vec3f d = at - from;
  if (!(length(d) > 0)) throw Error("camera: --look-from and --look-at are the same point");
  const Vec3f back = normalize(-d);
  const Vec3f r = cross(up, back);
  if (!(length(r) > 1e-6f * length(up))) throw Error("camera: --up is parallel to the view direction");
  const Vec3f right = normalize(r);
  const Vec3f true_up = cross(back, right);
  CameraDesc c;
  c.name = "look-at";
  c.yfov = yfov;
  c.znear = 0;
  c.to_world = camera_to_world(right, true_up, back, from);
  return c;
}

}  // namespace prism::render
