#include "renderer/film/output_space.h"

#include <cctype>
#include <cmath>

#include "common/error.h"
#include "uplift/colorimetry.h"
#include "uplift/rgb_space.h"

namespace prism::render {

using prism::operator*;

namespace {

OutputSpace make(const char* name, double rx, double ry, double gx, double gy, double bx, double by, double wx,
                 double wy) {
  OutputSpace s{};
  s.name = name;
  s.primaries[0][0] = rx, s.primaries[0][1] = ry;
  s.primaries[1][0] = gx, s.primaries[1][1] = gy;
  s.primaries[2][0] = bx, s.primaries[2][1] = by;
  s.white[0] = wx, s.white[1] = wy;
  s.rgb_to_xyz = matrix_from_primaries(s.primaries, s.white);
  s.xyz_to_rgb = inverse(s.rgb_to_xyz);
  return s;
}

OutputSpace make_xyz() {
  OutputSpace s{};
  s.name = "xyz";
  s.primaries[0][0] = 1, s.primaries[1][1] = 1;
  s.white[0] = s.white[1] = 1.0 / 3;
  s.xyz = true;
  s.rgb_to_xyz = s.xyz_to_rgb = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  return s;
}

// Primaries and whites: IEC 61966-2-1 (sRGB), Adobe Wide Gamut RGB, ACEScg
// (Academy S-2014-004: AP1 and the ACES white 0.32168, 0.33767),
// ITU-R BT.2020, Display P3 (SMPTE EG 432-1 primaries, D65).
const OutputSpace kSpaces[] = {
    make("srgb", 0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127, 0.3290),
    make("wrgb", 0.7347, 0.2653, 0.1152, 0.8264, 0.1566, 0.0177, 0.3457, 0.3585),
    make("acescg", 0.713, 0.293, 0.165, 0.830, 0.128, 0.044, 0.32168, 0.33767),
    make("rec2020", 0.708, 0.292, 0.170, 0.797, 0.131, 0.046, 0.3127, 0.3290),
    make("display-p3", 0.680, 0.320, 0.265, 0.690, 0.150, 0.060, 0.3127, 0.3290),
    make_xyz(),
};

}  // namespace

Vec3 OutputSpace::white_xyz() const { return xyY_to_xyz({white[0], white[1], 1.0}); }

Chromaticities OutputSpace::chromaticities() const {
  Chromaticities c;
  for (int k = 0; k < 2; ++k) {
    c.red[k] = float(primaries[0][k]), c.green[k] = float(primaries[1][k]), c.blue[k] = float(primaries[2][k]);
    c.white[k] = float(white[k]);
  }
  return c;
}

const OutputSpace& output_space(const std::string& name) {
  std::string n = name;
  for (char& ch : n) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  for (const OutputSpace& s : kSpaces)
    if (n == s.name) return s;
  throw Error("--output-space: '" + name + "' is not one of srgb, wrgb, acescg, rec2020, display-p3, xyz");
}

Vec3 d65_white_xyz() { return xyY_to_xyz({0.3127, 0.3290, 1.0}); }

Mat3 output_space_matrix(const OutputSpace& space, const Vec3& from_white) {
  const Vec3 from{from_white[0] / from_white[1], 1.0, from_white[2] / from_white[1]};
  const Vec3 to = space.white_xyz();
  const double fx = from[0] / (from[0] + 1 + from[2]), fy = 1 / (from[0] + 1 + from[2]);
  Mat3 m = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  if (std::abs(fx - space.white[0]) > 1e-9 || std::abs(fy - space.white[1]) > 1e-9) m = bradford(from, to);
  return space.xyz_to_rgb * m;
}

}  // namespace prism::render
