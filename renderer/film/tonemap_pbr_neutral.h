#pragma once
// The Khronos PBR Neutral tone mapper (KhronosGroup/ToneMapping,
// PBR_Neutral; docs/display-transforms.md, "Khronos PBR Neutral"): linear
// Rec.709 in, display-linear Rec.709 in [0, 1] out. Colours whose largest
// component (after a small black offset) is below 0.76 pass unchanged, so
// a base colour under unit light reads as itself; above, the peak is
// compressed towards 1 along a hyperbola and the colour desaturated towards
// the new peak by an amount that grows with the compression. Hue is kept:
// it works on the pixel, not per channel.
namespace prism::render {

void pbr_neutral_display(const float rgb[3], float out[3]);

}  // namespace prism::render
