#pragma once
// RGB spaces from primaries and white chromaticities: sRGB (IEC 61966-2-1,
// D65) and Adobe Wide Gamut RGB ("wRGB", D50, gamma 563/256). Matrices are
// derived, not copied; Bradford adapts between whites.
#include <string>

#include "uplift/colorimetry.h"
#include "uplift/vec3.h"

namespace prism {

enum class RgbSpaceId : unsigned char { SRGB = 0, WRGB = 1 };

struct RgbSpace {
  RgbSpaceId id;
  const char* name;          // "srgb" / "wrgb"
  const char* white_name;    // the CIE illuminant of its white: "D65" / "D50"
  double primaries[3][2];    // xy of R, G, B
  double white[2];           // xy of the white
  Mat3 rgb_to_xyz, xyz_to_rgb;

  Vec3 white_xyz() const { return xyY_to_xyz({white[0], white[1], 1.0}); }
  // Transfer functions: encoded (texture / preview) <-> linear.
  double decode(double v) const;
  double encode(double v) const;
};

// The RGB -> XYZ matrix of primaries p (xy chromaticities) and white w:
// columns the primaries' XYZ at Y = 1, scaled so that they sum to the white.
Mat3 matrix_from_primaries(const double p[3][2], const double w[2]);

const RgbSpace& rgb_space(RgbSpaceId id);
// "srgb" or "wrgb" (case-insensitive); throws prism::Error otherwise.
const RgbSpace& rgb_space(const std::string& name);

// Bradford chromatic adaptation from one white (XYZ) to another.
Mat3 bradford(const Vec3& from_white, const Vec3& to_white);

// The linear map from a reflectance on the grid to linear RGB of `space`
// under `illuminant`: XYZ under the illuminant, Bradford-adapted from the
// illuminant's white to the space's white. The perfect white maps to exactly
// (1, 1, 1), so a flat spectrum of value v gives (v, v, v).
class SpectrumToRgb {
 public:
  SpectrumToRgb(const RgbSpace& space, const Illuminant& illuminant, const Observer& observer = cie1931());
  Vec3 rgb(const double* reflectance_grid) const;
  Vec3 rgb(const GridSpectrum& r) const { return rgb(r.data()); }
  const std::array<GridSpectrum, 3>& weights() const { return w_; }
  const Colorimeter& colorimeter() const { return colorimeter_; }
  // RGB -> XYZ under the illuminant (the inverse of the linear part).
  Vec3 rgb_to_xyz(const Vec3& rgb) const { return to_xyz_ * rgb; }
  Vec3 xyz_to_rgb(const Vec3& xyz) const { return to_rgb_ * xyz; }

 private:
  Colorimeter colorimeter_;
  Mat3 to_rgb_, to_xyz_;
  std::array<GridSpectrum, 3> w_;
};

}  // namespace prism
