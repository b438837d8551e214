#include "renderer/bsdf/thin_film.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include "renderer/base/math.h"

namespace prism::render {

float thin_film_reflectance(float cos1, float lambda_nm, float n_film, float thickness_nm, float base_eta,
                            float base_k) {
  using C = std::complex<float>;
  cos1 = std::clamp(cos1, 0.0f, 1.0f);
  const float s2 = 1.0f - cos1 * cos1;  // sin² θ1 (outside IOR 1)
  const float c2sq = 1.0f - s2 / (n_film * n_film);
  if (c2sq <= 0) return 1.0f;  // total internal reflection at the film (n_film < 1)
  const float cos2 = std::sqrt(c2sq);
  const C n3(base_eta, base_k);
  const C cos3 = std::sqrt(C(1.0f) - C(s2) / (n3 * n3));
  // Interface amplitudes, the same convention at both interfaces.
  const float r12s = (cos1 - n_film * cos2) / (cos1 + n_film * cos2);
  const float r12p = (n_film * cos1 - cos2) / (n_film * cos1 + cos2);
  const C r23s = (n_film * cos2 - n3 * cos3) / (n_film * cos2 + n3 * cos3);
  const C r23p = (n3 * cos2 - n_film * cos3) / (n3 * cos2 + n_film * cos3);
  const float delta = 2.0f * kPi * n_film * thickness_nm * cos2 / lambda_nm;
  const C phase = std::polar(1.0f, 2.0f * delta);
  const C rs = (r12s + r23s * phase) / (1.0f + r12s * r23s * phase);
  const C rp = (r12p + r23p * phase) / (1.0f + r12p * r23p * phase);
  return std::min(1.0f, 0.5f * (std::norm(rs) + std::norm(rp)));
}

}  // namespace prism::render
