#pragma once
// The PNG preview's display transform (the EXR stays linear, unscaled):
//   display = tone_curve(linear × 2^exposure × auto)   then the sRGB curve,
// with auto = key / L̄ when auto-exposure is on (the default): L̄ the
// log-average luminance exp(mean(ln(δ + Y))) (Reinhard et al. 2002,
// δ = 1e-4), key = 0.18, so the subject's log-average lands on middle grey
// whatever the light's units (a 500 W lamp or a 1-nit sky).
// The pixels averaged are the subject's (issue 29): those whose camera ray
// hit geometry when a coverage mask is given (integrator/coverage.h), and
// of those only the ones with Y > 0 — the black of a hidden environment,
// of --no-env or of an alpha cut-out is no part of the exposure, so a
// product on black is exposed as on a grey world instead of blown out by
// the ln(δ) of its background. Non-finite pixels are skipped; when no
// pixel qualifies, L̄ = 1 (unscaled). Tone curves: `clip` (clamp to [0, 1]) or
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
  // Per pixel, non-zero where the camera ray hit geometry; empty: every
  // pixel is a candidate for the exposure key.
  std::vector<unsigned char> key_mask;
  float exposure = 0;  // stops, on top of auto-exposure
  ToneCurve curve = ToneCurve::Clip;
};

constexpr float kAutoExposureKey = 0.18f;

// Narkowicz's ACES fit of x (linear, before the × 0.6 of his fit).
inline float aces_fit(float x) {
  x *= 0.6f;
  return (x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f);
}

// Parses "clip" | "aces" | "agx" | "pbr-neutral" (prism::Error otherwise).
ToneCurve parse_tone_curve(const std::string& name);

// Log-average luminance of linear sRGB pixels (3 floats each) over the
// pixels with Y > 0 and, when `mask` is not empty, mask[i] != 0 (all
// pixels with Y > 0 when none of the mask's does).
double log_average_luminance(const std::vector<float>& rgb, const std::vector<unsigned char>& mask = {});
// The linear scale before the tone curve.
float preview_scale(const std::vector<float>& rgb, const PreviewSettings& s);
// Linear sRGB → display-linear values in [0, 1] (before the sRGB curve).
std::vector<float> tonemap_preview(const std::vector<float>& rgb, const PreviewSettings& s);

}  // namespace prism::render
