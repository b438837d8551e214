#pragma once
// The moment representation of a measured constraint: the coefficient-count
// rule of the paper (Sec. 3.2) with two changes (uplift/MOMENT_CUBE.md):
// a second criterion on the spectral shape, and a higher default limit.
//
// The rule: the smallest |c| in [first, last] whose exact trigonometric
// moments reconstruct the spectrum with an FL11 round trip <= max ΔE00 and
// a largest deviation over the 5 nm samples <= max_sample_error. If none
// does, the best |c| found is kept (FL11 ΔE + 10 x deviation) and
// `sufficient` is false.
#include <vector>

#include "uplift/spectrum.h"

namespace prism {

struct ConstraintMoments {
  int count = 0;               // |c|
  double delta_e = 0;          // FL11 round-trip ΔE00
  double max_sample_error = 0; // largest |reconstruction - spectrum| over 5 nm samples
  bool sufficient = true;
  std::vector<double> moments, lagrange;
};

struct ConstraintMomentOptions {
  double max_delta_e = 0.1;
  double max_sample_error = 0.01;
  int first = 4, last = 64;
};

// `g` is clamped to [0, 1] first.
ConstraintMoments represent_constraint(const GridSpectrum& g, const ConstraintMomentOptions& o);

}  // namespace prism
