#pragma once
// The importance a pinhole camera emits (Veach 1997, ch. 10; pbrt-v4's
// PerspectiveCamera::We / PDF_We / SampleWi), for light tracing and the
// MIS weights of bidirectional path tracing (renderer/integrator/bdpt_*).
//
// The normalisation matches the film: a pixel's value is the mean of its
// samples' radiance, and a render takes spp samples per pixel over the
// whole image. With A the area of the image rectangle on the plane at
// distance 1 in front of the pinhole, a ray at angle θ to the view axis
// carries W_e = 1 / (A cos⁴θ); camera rays, drawn uniformly over the image,
// have the direction density 1 / (A cos³θ). A light-path vertex connected
// to the pinhole then adds W_e · cos θ / d² × its throughput to the sum of
// the pixel it projects to, and the film's division by spp makes it the
// same estimator as the camera's (pbrt-v4's splat convention).
//
// Perspective pinholes only: a thin lens (docs/depth-of-field.md) or an
// orthographic camera has no importance here (supported() says so).
#include "renderer/scene/camera.h"

namespace prism::render {

class CameraImportance {
 public:
  CameraImportance(const CameraDesc& desc, int width, int height, const ThinLens& lens = {});
  // False for a lens or an orthographic projection (the caller refuses).
  bool supported() const { return supported_; }
  Vec3f origin() const { return frame_.origin; }
  Vec3f forward() const { return frame_.forward; }
  // W_e of the ray leaving the pinhole along unit d, and its continuous
  // pixel coordinates (0 and false outside the image).
  bool raster(const Vec3f& d, float& px, float& py) const;
  float We(const Vec3f& d) const;
  // Solid-angle density of a camera ray's direction d (0 outside).
  float pdf_direction(const Vec3f& d) const;
  // Importance arriving at p from the pinhole: wi (unit, p to the
  // pinhole), the distance, W_e and the density of the pinhole "position"
  // in p's solid angle, d² / cos θ (pbrt's SampleWi with a lens area of 1).
  struct Connection {
    Vec3f wi;
    float distance = 0, We = 0, pdf = 0;
    float px = 0, py = 0;
  };
  bool sample_Wi(const Vec3f& p, Connection& out) const;

 private:
  CameraFrame frame_;  // the same as Camera's, so both map pixels alike
  float area_ = 1;
  int width_ = 1, height_ = 1;
  bool supported_ = false;
};

}  // namespace prism::render
