#include "renderer/film/tonemap_pbr_neutral.h"

#include <algorithm>
#include <cmath>

namespace prism::render {

void pbr_neutral_display(const float rgb[3], float out[3]) {
  // The specification's constants: compression starts at 0.8 − 0.04 (the
  // peak a white base colour reaches after the offset); desaturation 0.15.
  constexpr float kStart = 0.8f - 0.04f, kDesaturation = 0.15f;
  float c[3];
  for (int k = 0; k < 3; ++k) c[k] = std::isfinite(rgb[k]) ? std::max(rgb[k], 0.0f) : 0.0f;
  // The black offset: 0.04 (Fresnel's grazing floor), eased in quadratically
  // near black so that dark colours keep their contrast.
  const float lo = std::min({c[0], c[1], c[2]});
  const float offset = lo < 0.08f ? lo - 6.25f * lo * lo : 0.04f;
  for (float& v : c) v -= offset;
  const float peak = std::max({c[0], c[1], c[2]});
  if (peak < kStart) {
    for (int k = 0; k < 3; ++k) out[k] = std::clamp(c[k], 0.0f, 1.0f);
    return;
  }
  const float d = 1.0f - kStart;
  const float new_peak = 1.0f - d * d / (peak + d - kStart);
  const float g = 1.0f - 1.0f / (kDesaturation * (peak - new_peak) + 1.0f);
  for (int k = 0; k < 3; ++k) {
    const float scaled = c[k] * (new_peak / peak);
    out[k] = std::clamp(scaled + (new_peak - scaled) * g, 0.0f, 1.0f);
  }
}

}  // namespace prism::render
