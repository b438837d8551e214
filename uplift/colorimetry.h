#pragma once
// CIE 1931 2° colorimetry on the 1 nm grid (docs/DESIGN.md, "Colorimetry"):
//   X = Σ R S x̄ / Σ S ȳ   (a perfect white has Y = 1),
// CIELAB relative to the perfect white under the same illuminant, CIEDE2000
// after Sharma, Wu & Dalal (2005).
#include "uplift/illuminant.h"
#include "uplift/spectrum.h"
#include "uplift/vec3.h"

namespace prism {

// The colour matching functions x̄, ȳ, z̄ on the 1 nm grid, or a camera's
// three spectral sensitivities (then "XYZ" is camera RGB).
struct Observer {
  GridSpectrum x, y, z;
  std::string name = "cie1931-2";
  bool camera = false;  // columns not named x, y, z: a camera's r, g, b
};
const Observer& cie1931();

// The built-in observers (uplift/data/observers/, tabulated from Argyll CMS
// by tools/observers/make_observers.sh): "cie1931-2" (the default),
// "cie1964-10", "cie2006-2", "cie2006-10" (the CIE 2006 LMS-based XYZ
// functions, CIE 170-2, Argyll's "2012" observers); or a spectra CSV with
// exactly three sensitivity columns (wavelength_nm,x,y,z for an observer,
// any other three names for a camera). prism::Error with one line otherwise.
Observer observer(const std::string& name_or_path);
std::vector<std::string> builtin_observer_names();

// Linear map from a reflectance on the grid to XYZ under one illuminant.
class Colorimeter {
 public:
  explicit Colorimeter(const Illuminant& illuminant, const Observer& observer = cie1931());
  Colorimeter(const GridSpectrum& illuminant_grid, const Observer& observer = cie1931());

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
