#include "renderer/shading/random_walk.h"

#include <algorithm>
#include <cmath>

namespace prism::render {

float single_scatter_albedo(float multiscatter, float g) {
  const float a = std::clamp(multiscatter, 0.0f, 1.0f);
  if (!(a > 0)) return 0;
  const double s = 4.09712 + 4.20863 * a - std::sqrt(9.59217 + 41.6808 * a + 17.7126 * double(a) * a);
  const double s2 = std::clamp(s * s, 0.0, 1.0);
  return float(std::clamp((1.0 - s2) / (1.0 - double(g) * s2), 0.0, 1.0));
}

float hg_phase(float cos_theta, float g) {
  const float denom = 1.0f + g * g - 2.0f * g * cos_theta;
  return (1.0f - g * g) / (4.0f * kPi * denom * std::sqrt(std::max(denom, 1e-12f)));
}

Vec3f sample_hg(Vec3f d, float g, float u0, float u1) {
  // The inverse CDF of cos θ (pbrt-v4's form, in the convention above).
  float cos_theta;
  if (std::abs(g) < 1e-3f) {
    cos_theta = 1.0f - 2.0f * u0;
  } else {
    const float sq = (1.0f - g * g) / (1.0f + g - 2.0f * g * u0);
    cos_theta = std::clamp((1.0f + g * g - sq * sq) / (2.0f * g), -1.0f, 1.0f);
  }
  const float sin_theta = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta));
  const float phi = 2.0f * kPi * u1;
  const Frame f = Frame::from_normal(d);
  return normalize(f.to_world({sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta}));
}

bool sample_free_flight(const ScatteringMedium& m, int channels, float t_surface, float u_lane, float u_dist,
                        Spectral& lanes, Spectral* beta, float* t) {
  // The lane that draws the distance, from the path's lane posterior (one
  // lane chosen per path, made sequential: see random_walk.h).
  float total = 0;
  for (int j = 0; j < kSpectralSamples; ++j) total += lanes[j];
  int lane = kSpectralSamples - 1;
  float cdf = 0;
  for (int j = 0; j < kSpectralSamples - 1; ++j)
    if (u_lane * total < (cdf += lanes[j])) {
      lane = j;
      break;
    }
  const float st = m.sigma_t_mean[lane];
  const float ts = st > 0 ? -std::log1p(-std::min(u_dist, 0.99999994f)) / st : INFINITY;
  const bool scatter = ts < t_surface;
  const float d = scatter ? ts : t_surface;
  // Each lane's density (scatter) or probability (pass) at d, and their
  // mixture under the posterior.
  Spectral pdf;
  float p = 0;
  for (int j = 0; j < kSpectralSamples; ++j) {
    const float e = m.sigma_t_mean[j] > 0 ? std::exp(-m.sigma_t_mean[j] * d) : 1.0f;
    pdf[j] = scatter ? m.sigma_t_mean[j] * e : e;
    p += lanes[j] / total * pdf[j];
  }
  for (int j = 0; j < kSpectralSamples; ++j) lanes[j] = p > 0 ? lanes[j] / total * pdf[j] / p : 0.0f;
  for (int c = 0; c < channels; ++c)
    for (int j = 0; j < kSpectralSamples; ++j) {
      const float T = m.sigma_t[c][j] > 0 ? std::exp(-m.sigma_t[c][j] * d) : 1.0f;
      const float f = scatter ? m.sigma_s[c][j] * T : T;
      beta[c][j] = p > 0 ? beta[c][j] * f / p : 0.0f;
    }
  *t = d;
  return scatter;
}

}  // namespace prism::render
