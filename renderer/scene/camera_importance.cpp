#include "renderer/scene/camera_importance.h"

#include <cmath>

namespace prism::render {

CameraImportance::CameraImportance(const CameraDesc& desc, int width, int height, const ThinLens& lens)
    : frame_(desc, width, height), width_(width), height_(height) {
  // The image rectangle's area on the plane at distance 1.
  area_ = 4.0f * frame_.tan_half * frame_.tan_half * frame_.aspect;
  supported_ = desc.projection == Projection::Perspective && !(lens.radius > 0) && area_ > 0 && std::isfinite(area_);
}

bool CameraImportance::raster(const Vec3f& d, float& px, float& py) const {
  const float z = dot(d, frame_.forward);
  if (!(z > 0)) return false;
  const float sx = dot(d, frame_.right) / (z * frame_.tan_half * frame_.aspect), sy = dot(d, frame_.up) / (z * frame_.tan_half);
  px = 0.5f * (sx + 1.0f) * float(width_);
  py = 0.5f * (1.0f - sy) * float(height_);
  return px >= 0 && px < float(width_) && py >= 0 && py < float(height_);
}

float CameraImportance::We(const Vec3f& d) const {
  float px, py;
  if (!raster(d, px, py)) return 0;
  const float c = dot(d, frame_.forward);
  return 1.0f / (area_ * c * c * c * c);
}

float CameraImportance::pdf_direction(const Vec3f& d) const {
  float px, py;
  if (!raster(d, px, py)) return 0;
  const float c = dot(d, frame_.forward);
  return 1.0f / (area_ * c * c * c);
}

bool CameraImportance::sample_Wi(const Vec3f& p, Connection& out) const {
  const Vec3f v = frame_.origin - p;
  const float d2 = dot(v, v);
  if (!(d2 > 0)) return false;
  out.distance = std::sqrt(d2);
  out.wi = v / out.distance;
  const Vec3f d = -out.wi;  // the camera ray's direction
  if (!raster(d, out.px, out.py)) return false;
  const float c = dot(d, frame_.forward);
  out.We = 1.0f / (area_ * c * c * c * c);
  out.pdf = d2 / c;
  return std::isfinite(out.pdf) && out.pdf > 0;
}

}  // namespace prism::render
