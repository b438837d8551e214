#pragma once
// CIE 1931 2° colorimetry on the 1 nm grid (docs/DESIGN.md, "Colorimetry"):
//   X = Σ R S x̄ / Σ S ȳ   (a perfect white has Y = 1),
// CIELAB relative to the perfect white under the same illuminant, CIEDE2000
// after Sharma, Wu & Dalal (2005).
#include "uplift/illuminant.h"
#include "uplift/spectrum.h"
#include "uplift/vec3.h"

namespace prism {

// The colour matching functions x̄, ȳ, z̄ on the 1 nm grid.
struct Observer {
  GridSpectrum x, y, z;
};
const Observer& cie1931();

// Linear map from a reflectance on the grid to XYZ under one illuminant.
class Colorimeter {
 public:
  explicit Colorimeter(const Illuminant& illuminant);
  Colorimeter(const GridSpectrum& illuminant_grid);

  Vec3 xyz(const GridSpectrum& reflectance) const;
  Vec3 xyz(const double* reflectance_grid) const;
  const Vec3& white() const { return white_; }  // XYZ of the perfect white
  // weights[k][i]: contribution of grid sample i to X (k=0), Y, Z.
  const std::array<GridSpectrum, 3>& weights() const { return w_; }

 private:
  std::array<GridSpectrum, 3> w_;
  Vec3 white_{};
};

Vec3 xyz_to_xyY(const Vec3& xyz);
Vec3 xyY_to_xyz(const Vec3& xyY);
Vec3 xyz_to_lab(const Vec3& xyz, const Vec3& white);
double ciede2000(const Vec3& lab1, const Vec3& lab2);

}  // namespace prism
