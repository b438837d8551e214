#pragma once
// AgX, the display transform Blender 4 ships as its default view (Troy
// Sobotka's AgX as reworked by Eary Chow for Blender), in closed form
// (docs/display-transforms.md, "AgX"):
//   1. linear sRGB, negatives clipped, → linear Rec.2020 → the "inset"
//      matrix (primaries pulled towards white, so that bright saturated
//      colours desaturate on the way to white instead of clipping);
//   2. log2 encoding over 16.5 stops, from 10 stops below to 6.5 above
//      middle grey 0.18, to [0, 1];
//   3. the sigmoid: a line of slope 2.4 through the pivot (x = 10/16.5,
//      y = 0.18^(1/2.4)) bent into (0, 0) and (1, 1) by the tunable curve
//      x / (1 + |x|^p)^(1/p) with p = 1.5 on both sides;
//   4. the 2.4 power back to display-linear, the "outset" matrix and
//      Rec.2020 → linear sRGB.
// Middle grey stays 0.18 and greys stay grey (every matrix maps white to
// white). Blender's look-up table adds a low-side gamut compensation that
// this form omits (negatives are clipped instead).
namespace prism::render {

// Linear sRGB (scene-referred) → display-linear sRGB in [0, 1].
void agx_display(const float rgb[3], float out[3]);

// The sigmoid of step 3 on a log-encoded value in [0, 1] (for tests).
double agx_sigmoid(double x);

}  // namespace prism::render
