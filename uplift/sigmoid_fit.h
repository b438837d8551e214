#pragma once
// Fitting a sigmoid cube (JH19 with the paper's gamut mapping, Sec. 3.7):
// Levenberg-Marquardt (ceres::TinySolver, analytic Jacobian) on the CIELAB
// difference between the target RGB and the RGB of the sigmoid spectrum
// under the fitting illuminant, propagated outwards from the cube centre in
// breadth-first layers (each point starts from its inward neighbours'
// average), parallel within a layer, so the result is the same for any
// thread count.
#include <functional>
#include <string>

#include "uplift/sigmoid_cube.h"

namespace prism {

using ProgressFn = std::function<void(size_t done, size_t total)>;

struct SigmoidFitOptions {
  RgbSpaceId space = RgbSpaceId::SRGB;
  int res = 64;
  std::string illuminant;  // empty: the space's white (D65 / D50)
  // Issue 34: the observer the fit's RGB and CIELAB are computed under
  // (observer(): a built-in name or an x,y,z CSV; "" : CIE 1931 2°); the
  // cube records a non-default one in its settings ("observer=NAME").
  std::string observer;
};

struct SigmoidFitStats {
  size_t points = 0, gamut_mapped = 0;
  double seconds = 0, cpu_seconds = 0;
  double worst_delta_e = 0;  // worst in-gamut fit (ΔE00 under the fitting illuminant)
};

SigmoidCube fit_sigmoid_cube(const SigmoidFitOptions& options, SigmoidFitStats* stats = nullptr,
                             const ProgressFn& progress = nullptr);

// One point: fits coefficients (normalised-t form) for a linear RGB target,
// starting from `c`. Returns the final ΔE00 under the fitting illuminant.
class SigmoidPointFitter {
 public:
  SigmoidPointFitter(const RgbSpace& space, const Illuminant& illuminant, const Observer& observer = cie1931());
  double fit(const Vec3& rgb, double c[3]) const;
  Vec3 rgb_of(const double c[3]) const;
  double delta_e(const Vec3& rgb, const double c[3]) const;

 private:
  SpectrumToRgb to_rgb_;
  std::array<double, kGridCount> t_;
};

}  // namespace prism
