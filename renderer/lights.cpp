#include "renderer/lights.h"

#include "uplift/uplifter.h"

namespace prism::render {

LightSet::LightSet(const Scene& scene, const SpectralContext& ctx, bool environment, float env_strength)
    : scene_(scene), ctx_(ctx), env_(environment && env_strength > 0), env_strength_(env_strength) {
  tri_base_.resize(scene.instances.size());
  double total = 0;
  for (size_t ii = 0; ii < scene.instances.size(); ++ii) {
    const Instance& inst = scene.instances[ii];
    const Mesh& mesh = scene.meshes[size_t(inst.mesh)];
    tri_base_[ii].assign(mesh.primitives.size(), -1);
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const MeshPrimitive& prim = mesh.primitives[pi];
      const Material& mat = scene.material(prim.material);
      if (!mat.is_emissive()) continue;
      tri_base_[ii][pi] = int(tris_.size());
      for (uint32_t t = 0; t < prim.triangle_count(); ++t) {
        // Estimated emitted luminance × area; a triangle whose samples are
        // all black gets weight 0 and is left to BSDF sampling (the MIS
        // weights use this same pmf, so the estimate stays unbiased).
        double lum = 0;
        float area = 0;
        const float corners[4][2] = {{0, 0}, {1, 0}, {0, 1}, {1.0f / 3, 1.0f / 3}};
        for (const auto& c : corners) {
          const SurfacePoint sp = surface_point(scene, int(ii), int(pi), t, c[0], c[1], false);
          float e[3];
          emissive_rgb(scene, sp, e);
          lum += 0.25 * (0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2]);
          area = sp.area;
        }
        const double w = std::isfinite(area) ? double(area) * std::max(0.0, lum) : 0.0;
        tris_.push_back({int(ii), int(pi), t});
        total += w;
        tri_weight_cdf_.push_back(total);
      }
    }
  }
  if (!(total > 0)) {
    tris_.clear();
    tri_weight_cdf_.clear();
  } else {
    tri_pmf_.resize(tris_.size());
    double prev = 0;
    for (size_t i = 0; i < tris_.size(); ++i) {
      tri_pmf_[i] = float((tri_weight_cdf_[i] - prev) / total);
      prev = tri_weight_cdf_[i];
    }
  }
  const int groups = int(env_) + int(!scene.lights.empty()) + int(!tris_.empty());
  if (groups) {
    const float share = 1.0f / float(groups);
    p_env_ = env_ ? share : 0;
    p_punctual_ = scene.lights.empty() ? 0 : share;
    p_tri_ = tris_.empty() ? 0 : share;
  }
}

Spectral LightSet::environment(const Wavelengths& wl) const {
  if (!env_) return Spectral(0);
  Spectral s;
  for (int i = 0; i < kSpectralSamples; ++i) s[i] = env_strength_ * ctx_.emission->at(wl.lambda[i]);
  return s;
}

float LightSet::pdf_environment(const Vec3f& n, const Vec3f& wi) const {
  if (!env_) return 0;
  return p_env_ * std::max(0.0f, dot(n, wi)) * kInvPi;
}

float LightSet::pdf_triangle(int instance, int primitive, uint32_t tri, const Vec3f& p_ref,
                             const SurfacePoint& sl) const {
  if (tris_.empty()) return 0;
  const int base = tri_base_[size_t(instance)][size_t(primitive)];
  if (base < 0) return 0;
  const float pmf = tri_pmf_[size_t(base) + tri];
  const Vec3f d = sl.p - p_ref;
  const float dist2 = dot(d, d);
  const float cos_l = std::abs(dot(sl.ng, d)) / std::sqrt(dist2);
  if (!(cos_l > 0) || !(sl.area > 0)) return 0;
  return p_tri_ * pmf * dist2 / (cos_l * sl.area);
}

bool LightSet::resolve(LightSample& s, const Wavelengths& wl, const Spectral& E) const {
  if (!s.pending) return true;
  s.pending = false;
  s.Li = emitted_spectrum(ctx_, s.rgb, s.scale, wl, E);
  s.Li *= s.factor[0];
  s.Li *= s.factor[1];
  return !s.Li.is_black();
}

bool LightSet::sample_direction(const Vec3f& p, const Vec3f& n, const Wavelengths&, const Spectral& E, float u0,
                                float u1, float u2, LightSample& out) const {
  out.pending = false;
  // Pick a group with u0, then reuse the remainder of u0 inside the group.
  if (u0 < p_env_) {
    const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
    const Vec3f local{r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u1))};
    out.wi = Frame::from_normal(n).to_world(local);
    out.distance = INFINITY;
    out.pdf = pdf_environment(n, out.wi);
    out.Li = environment_from(E);
    out.delta = false;
    return out.pdf > 0;
  }
  u0 -= p_env_;
  if (u0 < p_punctual_) {
    const size_t count = scene_.lights.size();
    const size_t k = std::min(count - 1, size_t(u0 / p_punctual_ * float(count)));
    const PunctualLight& L = scene_.lights[k];
    // Li = emitted_spectrum(color, intensity) × window / d² × spot falloff².
    out.factor[0] = out.factor[1] = 1.0f;
    if (L.type == LightType::Directional) {
      out.wi = -L.direction;
      out.distance = INFINITY;
    } else {
      const Vec3f d = L.position - p;
      const float dist2 = dot(d, d);
      if (!(dist2 > 0)) return false;
      out.distance = std::sqrt(dist2);
      out.wi = d / out.distance;
      out.factor[0] = light_range_window(out.distance, L.range) / dist2;
      if (L.type == LightType::Spot) {
        // KHR_lights_punctual's recommended smooth falloff.
        const float cd = dot(L.direction, -out.wi);
        const float scale = 1.0f / std::max(1e-3f, L.cos_inner - L.cos_outer);
        const float a = std::clamp((cd - L.cos_outer) * scale, 0.0f, 1.0f);
        out.factor[1] = a * a;
      }
    }
    out.pdf = p_punctual_ / float(count);
    out.delta = true;
    // Black for certain (emitted_spectrum gives 0 for these): no uplift.
    const float m = std::max(std::max(L.color[0], L.color[1]), L.color[2]);
    if (!(m > 0) || !(L.intensity > 0) || out.factor[0] == 0 || out.factor[1] == 0) return false;
    for (int c = 0; c < 3; ++c) out.rgb[c] = L.color[c];
    out.scale = L.intensity;
    out.pending = true;
    return true;
  }
  if (tris_.empty()) return false;
  // Triangle by weight, then uniform by area.
  const double target = double(u0 - p_punctual_) / double(p_tri_) * tri_weight_cdf_.back();
  size_t k = size_t(std::upper_bound(tri_weight_cdf_.begin(), tri_weight_cdf_.end(), target) - tri_weight_cdf_.begin());
  k = std::min(k, tris_.size() - 1);
  while (k > 0 && tri_pmf_[k] == 0) --k;  // guard rounding onto a zero-weight entry
  const TriLight& t = tris_[k];
  const float su = std::sqrt(u1);
  const float b1 = 1.0f - su, b2 = u2 * su;  // barycentrics of vertices 1, 2
  const SurfacePoint sl = surface_point(scene_, t.instance, t.primitive, t.tri, b1, b2, false);
  const Vec3f d = sl.p - p;
  const float dist2 = dot(d, d);
  if (!(dist2 > 0)) return false;
  out.distance = std::sqrt(dist2);
  out.wi = d / out.distance;
  const float cos_l = dot(sl.ng, -out.wi);
  if (cos_l <= 0 && !sl.material->double_sided) return false;
  out.pdf = pdf_triangle(t.instance, t.primitive, t.tri, p, sl);
  if (!(out.pdf > 0)) return false;
  emissive_rgb(scene_, sl, out.rgb);
  out.delta = false;
  if (!(std::max(std::max(out.rgb[0], out.rgb[1]), out.rgb[2]) > 0)) return false;  // emitted_spectrum: 0
  out.scale = 1.0f;
  out.factor[0] = out.factor[1] = 1.0f;
  out.pending = true;
  return true;
}

}  // namespace prism::render
