#pragma once
// A camera's fitted camera-RGB -> XYZ matrix (issue 34): least squares over
// the built-in measured atlas (ColorChecker, Ohta, and the 99 CIE 224 CES
// spectra) under one illuminant, with its residual in CIEDE2000 (CIE 1931
// 2°, relative to the illuminant's white).
#include <string>

#include "uplift/colorimetry.h"
#include "uplift/vec3.h"

namespace prism {

struct CameraFit {
  Mat3 camera_to_xyz{};
  double mean_de00 = 0, max_de00 = 0;
  int spectra = 0;
  // "m00 m01 m02 m10 ... m22 (least squares over N atlas spectra under IL: mean / max ΔE00 …)"
  std::string describe(const std::string& illuminant) const;
};

// camera: three sensitivities (Observer::camera). Minimises
// Σ |M c_i − x_i|² over the atlas (c: camera RGB normalised so that the
// perfect white's second channel is 1, as Colorimeter does; x: CIE 1931 XYZ,
// white Y = 1) by the normal equations.
CameraFit fit_camera_to_xyz(const Observer& camera, const Illuminant& illuminant);

}  // namespace prism
