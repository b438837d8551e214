#pragma once
// The GGX (Trowbridge-Reitz) microfacet distribution with height-correlated
// Smith masking (Heitz 2014), isotropic or anisotropic (α_x along the
// shading frame's s axis, α_y along t), and sampling of the visible normals
// (Heitz 2018). Directions are in the shading frame (z = normal).
// Inline: on the per-sample path of every BSDF evaluation.
#include <algorithm>
#include <cmath>

#include "renderer/base/math.h"

namespace prism::render {

class GgxDistribution {
 public:
  GgxDistribution() = default;
  // α below ~1e-3 makes D a near-delta that float precision cannot
  // represent; callers clamp (or use a smooth lobe instead).
  GgxDistribution(float alpha_x, float alpha_y) : ax_(alpha_x), ay_(alpha_y), iso_(alpha_x == alpha_y) {}
  static GgxDistribution isotropic(float alpha) { return {alpha, alpha}; }

  float alpha_x() const { return ax_; }
  float alpha_y() const { return ay_; }
  // A single roughness for tables indexed by α: the geometric mean.
  float alpha() const { return iso_ ? ax_ : std::sqrt(ax_ * ay_); }

  float D(Vec3f h) const {
    if (h.z <= 0) return 0;
    if (iso_) {
      const float a2 = ax_ * ax_;
      const float c2 = h.z * h.z;
      const float d = c2 * (a2 - 1.0f) + 1.0f;
      return a2 / (kPi * d * d);
    }
    const float x = h.x / ax_, y = h.y / ay_;
    const float d = x * x + y * y + h.z * h.z;
    return 1.0f / (kPi * ax_ * ay_ * d * d);
  }
  float lambda(Vec3f w) const {
    const float c2 = w.z * w.z;
    if (c2 <= 0) return INFINITY;
    if (iso_) {
      const float t2 = std::max(0.0f, 1.0f - c2) / c2;
      return 0.5f * (-1.0f + std::sqrt(1.0f + ax_ * ax_ * t2));
    }
    const float a2t2 = (w.x * w.x * ax_ * ax_ + w.y * w.y * ay_ * ay_) / c2;
    return 0.5f * (-1.0f + std::sqrt(1.0f + a2t2));
  }
  float G1(Vec3f w) const { return 1.0f / (1.0f + lambda(w)); }
  // Density of the visible normals seen from wo (wo.z > 0):
  // D_wo(h) = G1(wo) max(0, wo·h) D(h) / wo.z.
  float visible_normal_pdf(Vec3f wo, Vec3f h, float g1_wo) const {
    return g1_wo * std::max(0.0f, dot(wo, h)) * D(h) / wo.z;
  }
  // Heitz 2018, "Sampling the GGX distribution of visible normals".
  Vec3f sample_visible_normal(Vec3f wo, float u1, float u2) const {
    const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
    return sample_visible_normal(visible_frame(wo), r * std::cos(phi), r * std::sin(phi));
  }
  // The same in two parts, for loops over many (u1, u2) at one wo (the
  // Schlick-average table): the frame of the hemisphere-configuration
  // view direction, and the sample at the unit-disk point (p1, p2) =
  // √u1 (cos 2πu2, sin 2πu2).
  struct VisibleFrame {
    Vec3f vh, t1, t2;
  };
  VisibleFrame visible_frame(Vec3f wo) const {
    const Vec3f vh = normalize({ax_ * wo.x, ay_ * wo.y, wo.z});
    const float lensq = vh.x * vh.x + vh.y * vh.y;
    const Vec3f t1 = lensq > 0 ? Vec3f{-vh.y, vh.x, 0} / std::sqrt(lensq) : Vec3f{1, 0, 0};
    return {vh, t1, cross(vh, t1)};
  }
  Vec3f sample_visible_normal(const VisibleFrame& f, float p1, float p2) const {
    const float s = 0.5f * (1.0f + f.vh.z);
    p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
    const Vec3f nh = f.t1 * p1 + f.t2 * p2 + f.vh * std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2));
    return normalize({ax_ * nh.x, ay_ * nh.y, std::max(1e-7f, nh.z)});
  }

 private:
  float ax_ = 1, ay_ = 1;
  bool iso_ = true;
};

// Cosine-weighted hemisphere (Malley's method, polar form), z > 0.
inline Vec3f sample_cosine_hemisphere(float u1, float u2) {
  const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
  return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u1))};
}

inline Vec3f reflect(Vec3f wo, Vec3f h) { return h * (2.0f * dot(wo, h)) - wo; }

// Refraction of wo (on the side h points to) through a surface of normal h,
// eta = η_transmitted / η_incident. False on total internal reflection.
inline bool refract(Vec3f wo, Vec3f h, float eta, Vec3f& wt) {
  const float c = dot(wo, h);
  const float s2t = std::max(0.0f, 1.0f - c * c) / (eta * eta);
  if (s2t >= 1.0f) return false;
  const float ct = std::sqrt(1.0f - s2t);
  wt = -wo / eta + h * (c / eta - ct);
  return true;
}

}  // namespace prism::render
