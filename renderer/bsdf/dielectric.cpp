#include "renderer/bsdf/dielectric.h"

#include "renderer/bsdf/fresnel.h"
#include "renderer/bsdf/thin_film.h"

namespace prism::render {

DielectricLobe::DielectricLobe(const Params& p, const GgxDistribution& ggx, bool smooth)
    : p_(p), ggx_(ggx), smooth_(smooth) {
  const float f0 = f0_from_ior(p.eta.average());
  weight_est_ = p.weight * (p.specular * f0 * p.tint.average() + (1.0f - p.specular * f0 * p.tint_max) * p.transmit.average());
}

void DielectricLobe::weights(float cos_oh, Spectral& R, Spectral& T) const {
  // Per lane when the IOR or the thin film's colour depends on λ.
  const int lanes = p_.dispersive || p_.iridescence > 0 ? kSpectralSamples : 1;
  float F[kSpectralSamples];
  for (int j = 0; j < lanes; ++j) {
    F[j] = fresnel_dielectric(cos_oh, p_.eta[j]);
    // The film sits on the outside of the interface: from inside (η < 1)
    // the plain interface is used.
    if (p_.iridescence > 0 && p_.eta[j] >= 1.0f)
      F[j] += p_.iridescence *
              (thin_film_reflectance(cos_oh, p_.lambda[j], p_.film_ior, p_.film_thickness, p_.eta[j], 0.0f) - F[j]);
  }
  for (int j = lanes; j < kSpectralSamples; ++j) F[j] = F[0];
  for (int j = 0; j < kSpectralSamples; ++j) {
    const float sf = p_.specular * F[j];
    R[j] = p_.weight * sf * p_.tint[j];
    T[j] = p_.weight * std::max(0.0f, 1.0f - sf * p_.tint_max) * p_.transmit[j];
  }
  if (p_.thin_absorbs) {
    const float eta = std::max(p_.eta[0], 1e-3f);
    const float sin2_t = (1.0f - cos_oh * cos_oh) / (eta * eta);
    const float cos_t = std::sqrt(std::max(1.0f - sin2_t, 1e-6f));
    for (int j = 0; j < kSpectralSamples; ++j) T[j] *= std::exp(-p_.thin_depth[j] / cos_t);
  }
}

Spectral DielectricLobe::eval(Vec3f wo, Vec3f wi, float lambda_o) const {
  if (smooth_ || wo.z <= 0 || wi.z == 0) return Spectral(0);
  Spectral R, T;
  if (wi.z > 0 || p_.thin_walled) {
    // Reflection, or the mirrored reflection of a thin wall.
    const Vec3f wr{wi.x, wi.y, std::abs(wi.z)};
    const Vec3f h = normalize(wo + wr);
    const float coh = dot(wo, h);
    if (!(coh > 0)) return Spectral(0);
    weights(coh, R, T);
    const float s = ggx_.D(h) / (1.0f + lambda_o + ggx_.lambda(wr)) / (4.0f * wo.z * wr.z);
    return (wi.z > 0 ? R : T) * s;
  }
  // Refraction: h from the generalised half vector, per lane when the IOR is.
  const int lanes = p_.dispersive ? kSpectralSamples : 1;
  Spectral f(0);
  const float g = 1.0f / (1.0f + lambda_o + ggx_.lambda(wi));
  for (int j = 0; j < lanes; ++j) {
    const float eta = p_.eta[j];
    Vec3f h = wo + wi * eta;
    const float hl = length(h);
    if (!(hl > 0)) continue;
    h = h / hl;
    if (h.z < 0) h = -h;
    const float coh = dot(wo, h), cih = dot(wi, h);
    if (!(coh > 0) || !(cih < 0)) continue;
    weights(coh, R, T);
    const float denom = coh + eta * cih;
    const float s = ggx_.D(h) * g * std::abs(cih) * coh / (wo.z * std::abs(wi.z) * denom * denom);
    if (lanes == 1) return T * s;
    f[j] = T[j] * s;
  }
  return f;
}

float DielectricLobe::pdf(Vec3f wo, Vec3f wi, float lambda_o) const {
  if (smooth_ || wo.z <= 0 || wi.z == 0) return 0;
  const float g1 = 1.0f / (1.0f + lambda_o);
  Spectral R, T;
  if (wi.z > 0 || p_.thin_walled) {
    const Vec3f wr{wi.x, wi.y, std::abs(wi.z)};
    const Vec3f h = normalize(wo + wr);
    const float coh = dot(wo, h);
    if (!(coh > 0)) return 0;
    weights(coh, R, T);
    const float pr = reflect_probability(R, T);
    return (wi.z > 0 ? pr : 1.0f - pr) * ggx_.visible_normal_pdf(wo, h, g1) / (4.0f * coh);
  }
  const float eta = p_.eta[0];  // sampling refracts lane 0
  Vec3f h = wo + wi * eta;
  const float hl = length(h);
  if (!(hl > 0)) return 0;
  h = h / hl;
  if (h.z < 0) h = -h;
  const float coh = dot(wo, h), cih = dot(wi, h);
  if (!(coh > 0) || !(cih < 0)) return 0;
  weights(coh, R, T);
  const float denom = coh + eta * cih;
  return (1.0f - reflect_probability(R, T)) * ggx_.visible_normal_pdf(wo, h, g1) * eta * eta * std::abs(cih) /
         (denom * denom);
}

bool DielectricLobe::sample(Vec3f wo, float u0, float u1, float u2, float lambda_o, BsdfSample& s) const {
  if (wo.z <= 0) return false;
  Spectral R, T;
  if (smooth_) {
    weights(wo.z, R, T);
    const float pr = reflect_probability(R, T);
    s.delta = true;
    if (u0 < pr) {
      s.wi = {-wo.x, -wo.y, wo.z};
      s.f = R / wo.z;
      s.pdf = pr;
      return pr > 0;
    }
    if (p_.thin_walled) {
      s.wi = -wo;
      s.f = T / wo.z;
    } else {
      if (!refract(wo, {0, 0, 1}, p_.eta[0], s.wi)) return false;
      for (int j = 0; j < kSpectralSamples; ++j) s.f[j] = T[j] / (p_.eta[j] * p_.eta[j] * std::abs(s.wi.z));
      s.dispersive = p_.dispersive;
    }
    s.pdf = 1.0f - pr;
    return s.pdf > 0;
  }
  const Vec3f h = ggx_.sample_visible_normal(wo, u1, u2);
  const float coh = dot(wo, h);
  if (!(coh > 0)) return false;
  weights(coh, R, T);
  const float pr = reflect_probability(R, T);
  if (u0 < pr) {
    s.wi = reflect(wo, h);
    if (s.wi.z <= 0) return false;
  } else if (p_.thin_walled) {
    s.wi = reflect(wo, h);
    if (s.wi.z <= 0) return false;
    s.wi.z = -s.wi.z;
  } else {
    if (!refract(wo, h, p_.eta[0], s.wi) || s.wi.z >= 0) return false;
    s.dispersive = p_.dispersive;
  }
  s.delta = false;
  s.f = eval(wo, s.wi, lambda_o);
  s.pdf = pdf(wo, s.wi, lambda_o);
  return s.pdf > 0;
}

Spectral DielectricLobe::delta_weight(Vec3f wo, Vec3f wi) const {
  if (!smooth_ || wo.z <= 0) return Spectral(0);
  Spectral R, T;
  weights(wo.z, R, T);
  if (wi.z > 0) return R;
  if (p_.thin_walled) return T;
  Spectral t;
  for (int j = 0; j < kSpectralSamples; ++j) t[j] = T[j] / (p_.eta[j] * p_.eta[j]);
  return t;
}

}  // namespace prism::render
