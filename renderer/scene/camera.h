#pragma once
// Cameras: glTF perspective (vertical field of view, image aspect) and
// orthographic (ymag half-height, width from the image aspect), looking
// down -Z with +Y up in their node's frame. Pinhole, no depth of field.
#include "renderer/scene/scene.h"

namespace prism::render {

class Camera {
 public:
  Camera(const CameraDesc& desc, int width, int height);
  // (px, py): continuous pixel coordinates, (0,0) the top-left corner.
  Ray generate(float px, float py) const;
  const CameraDesc& desc() const { return desc_; }
  // World-space unit view direction (depth AOVs measure along it).
  Vec3f forward() const { return forward_; }
  Vec3f origin() const { return origin_; }

 private:
  CameraDesc desc_;
  int width_, height_;
  Vec3f origin_, right_, up_, forward_;  // world-space, unit
  float tan_half_ = 0, aspect_ = 1;
};

// A perspective camera that frames the bounds from the front, slightly
// above, for scenes without cameras (and for --camera -1 / auto).
CameraDesc frame_bounds(const Bounds3f& bounds, float aspect);

// A perspective camera at `from` looking at `at`, `up` giving the image's
// vertical (it need not be orthogonal to the view direction, only not
// parallel to it). Throws prism::Error for degenerate input.
CameraDesc look_at_camera(Vec3f from, Vec3f at, Vec3f up, float yfov);

}  // namespace prism::render
