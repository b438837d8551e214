#pragma once
// The PNG preview's display transform (the EXR stays linear, unscaled):
//   display = tone_curve(linear × 2^exposure × auto)   then the sRGB curve,
// with auto = key / L̄ when auto-exposure is on (the default): L̄ the
// log-average luminance exp(mean(ln(δ + Y))) over the pixels (Reinhard et
// al. 2002, δ = 1e-4, non-finite pixels skipped), key = 0.18, so the
// image's log-average lands on middle grey whatever the light's units
// (a 500 W lamp or a 1-nit sky). Tone curves: `clip` (clamp to [0, 1]) or
// `aces` (Narkowicz's 2015 fit of the ACES RRT + sRGB ODT, input × 0.6 as
// in his fit, applied per channel), `agx` (Blender's AgX view, tonemap_agx.h)
// or `pbr-neutral` (Khronos PBR Neutral, tonemap_pbr_neutral.h); the last
// two work on the pixel, not per channel.
#include <string>
#include <vector>

namespace prism::render {

enum class ToneCurve { Clip, Aces, Agx, PbrNeutral };

struct PreviewSettings {
  bool auto_exposure = true;
  float exposure = 0;  // stops, on top of auto-exposure
  ToneCurve curve = ToneCurve::Clip;
};

constexpr float kAutoExposureKey = 0.18f;

// Parses "clip" | "aces" | "agx" | "pbr-neutral" (prism::Error otherwise).
ToneCurve parse_tone_curve(const std::string& name);

// Log-average luminance of linear sRGB pixels (3 floats each).
double log_average_luminance(const std::vector<float>& rgb);
// The linear scale before the tone curve.
float preview_scale(const std::vector<float>& rgb, const PreviewSettings& s);
// Linear sRGB → display-linear values in [0, 1] (before the sRGB curve).
std::vector<float> tonemap_preview(const std::vector<float>& rgb, const PreviewSettings& s);

}  // namespace prism::render
