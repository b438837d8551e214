#pragma once
// The picture side of `prism compare`: CIEDE2000 maps between XYZ images,
// their statistics, display encoding with per-illuminant white balance, and
// the labelled contact sheet (rows: illuminants; columns: channels, then
// ΔE maps against the reference channel, with a colour scale).
#include <string>
#include <vector>

#include "renderer/film/tonemap.h"
#include "uplift/vec3.h"

namespace prism::render {

struct XyzImage {
  int width = 0, height = 0;
  std::vector<float> xyz;  // 3 per pixel, row-major, top row first
};

struct DeltaEStats {
  double mean = 0, p95 = 0, max = 0;
};

// ΔE00 per pixel, CIELAB relative to `white` (XYZ of the scene white).
std::vector<float> delta_e_map(const XyzImage& a, const XyzImage& b, const Vec3& white);
DeltaEStats delta_e_stats(std::vector<float> map);

// 8-bit sRGB of an XYZ image: Bradford from `illuminant_white` to D65 when
// white balancing, scaled so that `white` (after adaptation) maps to 1;
// curve: the preview's tone curve (film/tonemap.h) before the sRGB curve.
std::vector<unsigned char> display_srgb(const XyzImage& img, const Vec3& illuminant_white, bool white_balance,
                                        double exposure_scale, ToneCurve curve = ToneCurve::Clip);
// ΔE map as colours: 0 black, through blue, green, yellow, to red at max_de.
std::vector<unsigned char> colour_map(const std::vector<float>& de, double max_de);

struct SheetCell {
  std::vector<unsigned char> rgb;  // width*height*3, empty: blank cell
  std::string label;
};

// rows x cols cells of w x h pixels with labels above, a title row and a
// ΔE colour scale (0..max_de) at the bottom; PNG written atomically.
void write_sheet_png(const std::string& path, int w, int h, const std::vector<std::vector<SheetCell>>& rows,
                     const std::vector<std::string>& row_labels, const std::string& title, double max_de);

}  // namespace prism::render
