#include "uplift/rgb_space.h"

#include <cctype>
#include <cmath>

#include "common/error.h"

namespace prism {

Mat3 matrix_from_primaries(const double p[3][2], const double w[2]) {
  // Columns: XYZ of each primary at Y = 1, scaled so that they sum to white.
  Mat3 m;
  for (int c = 0; c < 3; ++c) {
    const Vec3 xyz = xyY_to_xyz({p[c][0], p[c][1], 1.0});
    for (int r = 0; r < 3; ++r) m[r][c] = xyz[r];
  }
  const Vec3 s = inverse(m) * xyY_to_xyz({w[0], w[1], 1.0});
  return m * diagonal(s);
}

namespace {

RgbSpace make(RgbSpaceId id, const char* name, const char* white_name,
              std::array<double, 6> p, std::array<double, 2> w) {
  RgbSpace s{};
  s.id = id;
  s.name = name;
  s.white_name = white_name;
  for (int i = 0; i < 3; ++i) {
    s.primaries[i][0] = p[2 * i];
    s.primaries[i][1] = p[2 * i + 1];
  }
  s.white[0] = w[0];
  s.white[1] = w[1];
  s.rgb_to_xyz = matrix_from_primaries(s.primaries, s.white);
  s.xyz_to_rgb = inverse(s.rgb_to_xyz);
  return s;
}

}  // namespace

double RgbSpace::decode(double v) const {
  const double a = std::abs(v), sign = v < 0 ? -1.0 : 1.0;
  if (id == RgbSpaceId::SRGB)
    return sign * (a <= 0.04045 ? a / 12.92 : std::pow((a + 0.055) / 1.055, 2.4));
  return sign * std::pow(a, 563.0 / 256.0);
}

double RgbSpace::encode(double v) const {
  const double a = std::abs(v), sign = v < 0 ? -1.0 : 1.0;
  if (id == RgbSpaceId::SRGB)
    return sign * (a <= 0.0031308 ? a * 12.92 : 1.055 * std::pow(a, 1.0 / 2.4) - 0.055);
  return sign * std::pow(a, 256.0 / 563.0);
}

const RgbSpace& rgb_space(RgbSpaceId id) {
  static const RgbSpace srgb = make(RgbSpaceId::SRGB, "srgb", "D65",
                                    {0.64, 0.33, 0.30, 0.60, 0.15, 0.06}, {0.3127, 0.3290});
  static const RgbSpace wrgb = make(RgbSpaceId::WRGB, "wrgb", "D50",
                                    {0.7347, 0.2653, 0.1152, 0.8264, 0.1566, 0.0177},
                                    {0.3457, 0.3585});
  return id == RgbSpaceId::SRGB ? srgb : wrgb;
}

const RgbSpace& rgb_space(const std::string& name) {
  std::string n;
  for (char c : name) n += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (n == "srgb") return rgb_space(RgbSpaceId::SRGB);
  if (n == "wrgb" || n == "widegamut" || n == "adobe-wide-gamut")
    return rgb_space(RgbSpaceId::WRGB);
  throw Error("unknown RGB space '" + name + "' (expected srgb or wrgb)");
}

Mat3 bradford(const Vec3& from, const Vec3& to) {
  static const Mat3 B = {{{0.8951, 0.2664, -0.1614},
                          {-0.7502, 1.7135, 0.0367},
                          {0.0389, -0.0685, 1.0296}}};
  static const Mat3 Binv = inverse(B);
  const Vec3 f = B * from, t = B * to;
  return Binv * diagonal({t[0] / f[0], t[1] / f[1], t[2] / f[2]}) * B;
}

SpectrumToRgb::SpectrumToRgb(const RgbSpace& space, const Illuminant& il, const Observer& observer)
    : colorimeter_(il, observer) {
  to_rgb_ = space.xyz_to_rgb * bradford(colorimeter_.white(), space.white_xyz());
  to_xyz_ = inverse(to_rgb_);
  for (int i = 0; i < kGridCount; ++i) {
    const Vec3 x = {colorimeter_.weights()[0][i], colorimeter_.weights()[1][i],
                    colorimeter_.weights()[2][i]};
    const Vec3 r = to_rgb_ * x;
    for (int k = 0; k < 3; ++k) w_[k][i] = r[k];
  }
}

Vec3 SpectrumToRgb::rgb(const double* r) const {
  Vec3 v{0, 0, 0};
  for (int i = 0; i < kGridCount; ++i) {
    v[0] += w_[0][i] * r[i];
    v[1] += w_[1][i] * r[i];
    v[2] += w_[2][i] * r[i];
  }
  return v;
}

}  // namespace prism
