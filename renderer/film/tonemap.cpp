#include "renderer/film/tonemap.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "renderer/film/tonemap_agx.h"
#include "renderer/film/tonemap_pbr_neutral.h"

namespace prism::render {

ToneCurve parse_tone_curve(const std::string& name) {
  if (name == "clip") return ToneCurve::Clip;
  if (name == "aces") return ToneCurve::Aces;
  if (name == "agx") return ToneCurve::Agx;
  if (name == "pbr-neutral") return ToneCurve::PbrNeutral;
  throw Error("--tonemap: '" + name + "' is not one of clip, aces, agx, pbr-neutral");
}

double log_average_luminance(const std::vector<float>& rgb, const std::vector<unsigned char>& mask) {
  constexpr double kDelta = 1e-4;
  const bool masked = !mask.empty() && mask.size() * 3 == rgb.size();
  double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i + 2 < rgb.size(); i += 3) {
    if (masked && !mask[i / 3]) continue;
    const double y = 0.2126 * rgb[i] + 0.7152 * rgb[i + 1] + 0.0722 * rgb[i + 2];
    if (!std::isfinite(y) || !(y > 0)) continue;
    sum += std::log(kDelta + y);
    ++n;
  }
  // Nothing of the subject lit (or nothing hit: an environment alone):
  // the key of the whole image.
  if (masked && n == 0) return log_average_luminance(rgb);
  return n ? std::exp(sum / double(n)) : 1.0;
}

float preview_scale(const std::vector<float>& rgb, const PreviewSettings& s) {
  double scale = std::exp2(double(s.exposure));
  if (s.auto_exposure) scale *= kAutoExposureKey / log_average_luminance(rgb, s.key_mask);
  return std::isfinite(scale) ? float(scale) : 1.0f;
}

std::vector<float> tonemap_preview(const std::vector<float>& rgb, const PreviewSettings& s) {
  const float scale = preview_scale(rgb, s);
  std::vector<float> out(rgb.size());
  if (s.curve == ToneCurve::Agx || s.curve == ToneCurve::PbrNeutral) {
    // Curves of the whole pixel (hue-keeping): exposure first, then the curve.
    for (size_t i = 0; i + 2 < rgb.size(); i += 3) {
      float x[3];
      for (int k = 0; k < 3; ++k) x[k] = rgb[i + size_t(k)] * scale;
      (s.curve == ToneCurve::Agx ? agx_display : pbr_neutral_display)(x, &out[i]);
    }
    return out;
  }
  for (size_t i = 0; i < rgb.size(); ++i) {
    float x = rgb[i] * scale;
    if (!std::isfinite(x) || x < 0) x = 0;
    if (s.curve == ToneCurve::Aces) x = aces_fit(x);
    out[i] = std::clamp(x, 0.0f, 1.0f);
  }
  return out;
}

}  // namespace prism::render
