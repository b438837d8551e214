#pragma once
// Round-trip evaluation of a cube against measured spectra (docs/DESIGN.md,
// "Colorimetry"):
// a constraint's RGB under the cube's fitting illuminant is uplifted, and
// CIEDE2000 between the measured and the uplifted spectrum is taken under
// each evaluation illuminant (the paper's Table 1).
#include <string>
#include <vector>

#include "uplift/cube_file.h"
#include "uplift/spectra_csv.h"
#include "uplift/uplifter.h"

namespace prism {

// The uplifted spectrum of an RGB on the 1 nm grid.
GridSpectrum uplift_on_grid(const Uplifter& u, const Vec3& rgb);

// The uplifted reflectance of one RGB at `count` wavelengths (`prism query`
// and the Python module's Cube.query): lookups of 4 wavelengths at a time,
// the last group padded with the last wavelength.
void uplift_at(const Uplifter& u, const float rgb[3], const float* lambdas, size_t count, float* out);

struct RoundTrip {
  std::string constraint, illuminant;
  bool seeded = true;
  double delta_e = 0;
};

// `seeded[c]` says whether constraint c counts (false: listed, excluded).
// The uplift is of each spectrum's RGB under the cube's fitting illuminant
// (CIE 1931, as the cube was fitted); ΔE00 is scored for `observer`.
std::vector<RoundTrip> round_trips(const Uplifter& cube, const CubeHeader& header,
                                   const SpectraTable& constraints, const std::vector<bool>& seeded,
                                   const std::vector<std::string>& illuminants, const Observer& observer = cie1931());

}  // namespace prism
