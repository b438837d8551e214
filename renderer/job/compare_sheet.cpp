#include "renderer/job/compare_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <stb/stb_easy_font.h>
#include <stb/stb_image_write.h>

#include "renderer/film/tonemap.h"
#include "uplift/colorimetry.h"
#include "common/error.h"
#include "renderer/film/tonemap_agx.h"
#include "renderer/film/tonemap_pbr_neutral.h"
#include "uplift/rgb_space.h"
#include "uplift/spectra_csv.h"

namespace prism::render {

// prism::operator* (Mat3, Vec3 of uplift/) by name: in a unity unit the
// renderer's own operator* (base/math.h) would hide it.
using prism::operator*;

std::vector<float> delta_e_map(const XyzImage& a, const XyzImage& b, const Vec3& white) {
  const size_t n = size_t(a.width) * a.height;
  std::vector<float> de(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3 xa = {a.xyz[3 * i], a.xyz[3 * i + 1], a.xyz[3 * i + 2]};
    const Vec3 xb = {b.xyz[3 * i], b.xyz[3 * i + 1], b.xyz[3 * i + 2]};
    de[i] = static_cast<float>(ciede2000(xyz_to_lab(xa, white), xyz_to_lab(xb, white)));
  }
  return de;
}

DeltaEStats delta_e_stats(std::vector<float> m) {
  DeltaEStats s;
  if (m.empty()) return s;
  double sum = 0;
  for (float v : m) sum += v;
  s.mean = sum / m.size();
  std::sort(m.begin(), m.end());
  s.p95 = m[std::min(m.size() - 1, static_cast<size_t>(0.95 * m.size()))];
  s.max = m.back();
  return s;
}

std::vector<unsigned char> display_srgb(const XyzImage& img, const Vec3& il_white, bool wb, double scale,
                                        ToneCurve curve) {
  const RgbSpace& srgb = rgb_space(RgbSpaceId::SRGB);
  const Mat3 adapt = wb ? bradford(il_white, srgb.white_xyz()) : Mat3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const Mat3 m = srgb.xyz_to_rgb * adapt;
  const size_t n = size_t(img.width) * img.height;
  std::vector<unsigned char> out(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3 rgb = m * Vec3{img.xyz[3 * i] * scale, img.xyz[3 * i + 1] * scale, img.xyz[3 * i + 2] * scale};
    if (curve == ToneCurve::Agx || curve == ToneCurve::PbrNeutral) {
      // The curves of the whole pixel, as the render's preview applies them.
      const float x[3] = {float(rgb[0]), float(rgb[1]), float(rgb[2])};
      float d[3];
      (curve == ToneCurve::Agx ? agx_display : pbr_neutral_display)(x, d);
      for (int k = 0; k < 3; ++k)
        out[3 * i + k] = static_cast<unsigned char>(std::lround(255.0 * std::clamp(srgb.encode(d[k]), 0.0, 1.0)));
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      double v = std::max(0.0, rgb[k]);
      if (curve == ToneCurve::Aces) v = aces_fit(float(v));
      out[3 * i + k] = static_cast<unsigned char>(std::lround(255.0 * std::clamp(srgb.encode(v), 0.0, 1.0)));
    }
  }
  return out;
}

std::vector<unsigned char> colour_map(const std::vector<float>& de, double max_de) {
  // Black -> blue -> cyan -> green -> yellow -> red.
  static const float stops[6][3] = {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
  std::vector<unsigned char> out(3 * de.size());
  for (size_t i = 0; i < de.size(); ++i) {
    const float t = std::clamp(static_cast<float>(de[i] / max_de), 0.0f, 1.0f) * 5.0f;
    const int k = std::min(4, static_cast<int>(t));
    const float f = t - k;
    for (int c = 0; c < 3; ++c)
      out[3 * i + c] = static_cast<unsigned char>(std::lround(255 * (stops[k][c] * (1 - f) + stops[k + 1][c] * f)));
  }
  return out;
}

namespace {

struct Canvas {
  int w, h;
  std::vector<unsigned char> px;
  Canvas(int w_, int h_) : w(w_), h(h_), px(size_t(w_) * h_ * 3, 255) {}
  void rect(int x0, int y0, int x1, int y1, const unsigned char c[3]) {
    for (int y = std::max(0, y0); y < std::min(h, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(w, x1); ++x) std::memcpy(&px[3 * (size_t(y) * w + x)], c, 3);
  }
  void blit(int x0, int y0, int bw, int bh, const std::vector<unsigned char>& src) {
    for (int y = 0; y < bh; ++y)
      for (int x = 0; x < bw; ++x) {
        const int cx = x0 + x, cy = y0 + y;
        if (cx < 0 || cy < 0 || cx >= w || cy >= h) continue;
        std::memcpy(&px[3 * (size_t(cy) * w + cx)], &src[3 * (size_t(y) * bw + x)], 3);
      }
  }
  // stb_easy_font quads, scaled by `s` (its glyphs are ~7 px tall).
  void text(int x, int y, const std::string& s, int scale) {
    static char buffer[200000];
    std::string t = s;
    const int quads = stb_easy_font_print(0, 0, t.data(), nullptr, buffer, sizeof buffer);
    const unsigned char black[3] = {0, 0, 0};
    for (int q = 0; q < quads; ++q) {
      const float* v = reinterpret_cast<const float*>(buffer + q * 4 * 16);
      // 4 vertices of 16 bytes each: x, y, z, colour.
      const float qx0 = v[0], qy0 = v[1], qx1 = v[8], qy1 = v[9];
      rect(x + int(qx0 * scale), y + int(qy0 * scale), x + int(qx1 * scale), y + int(qy1 * scale), black);
    }
  }
};

}  // namespace

void write_sheet_png(const std::string& path, int w, int h, const std::vector<std::vector<SheetCell>>& rows,
                     const std::vector<std::string>& row_labels, const std::string& title, double max_de) {
  size_t cols = 0;
  for (const auto& r : rows) cols = std::max(cols, r.size());
  // The row labels' column: 90 px, wider when a label needs it (an
  // illuminant CSV's file name: "cornell_box_light.csv" was cut to "cornell_").
  int left = 90;
  for (const std::string& l : row_labels) {
    std::string t = l;
    left = std::max(left, 8 + 2 * stb_easy_font_width(t.data()) + 8);
  }
  const int label_h = 22, top = 34, gap = 6, scale_h = 46;
  const int width = left + int(cols) * (w + gap) + gap;
  const int height = top + int(rows.size()) * (h + label_h + gap) + scale_h;
  Canvas c(width, height);
  c.text(8, 8, title, 2);
  for (size_t r = 0; r < rows.size(); ++r) {
    const int y = top + int(r) * (h + label_h + gap);
    c.text(8, y + label_h + h / 2 - 7, row_labels[r], 2);
    for (size_t k = 0; k < rows[r].size(); ++k) {
      const int x = left + int(k) * (w + gap);
      c.text(x, y + 4, rows[r][k].label, 2);
      if (!rows[r][k].rgb.empty()) c.blit(x, y + label_h, w, h, rows[r][k].rgb);
    }
  }
  // The ΔE colour scale.
  const int sy = height - scale_h + 8, sx = left, sw = std::min(400, width - left - 20);
  std::vector<float> ramp(sw);
  for (int i = 0; i < sw; ++i) ramp[i] = static_cast<float>(max_de * i / (sw - 1));
  const std::vector<unsigned char> bar = colour_map(ramp, max_de);
  for (int y = 0; y < 14; ++y) c.blit(sx, sy + y, sw, 1, bar);
  char buf[64];
  c.text(8, sy, "dE00", 2);
  c.text(sx, sy + 18, "0", 2);
  std::snprintf(buf, sizeof buf, "%g", max_de);
  c.text(sx + sw - 8 * int(std::strlen(buf)), sy + 18, buf, 2);
  // Through a temporary file and a rename: never a half-written sheet.
  const std::string tmp = path + ".tmp-sheet";
  if (!stbi_write_png(tmp.c_str(), width, height, 3, c.px.data(), width * 3)) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot write the PNG");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot rename the finished PNG into place");
  }
}

}  // namespace prism::render
