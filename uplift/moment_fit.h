#pragma once
// Fitting the constrained moment cube (paper Sec. 3.3-3.6; docs/DESIGN.md,
// "The constrained moment cube"):
// seeding with measured constraints, filling outwards with 3-coefficient
// representations, gamut mapping for wide gamut. See uplift/MOMENT_CUBE.md.
#include <functional>
#include <string>

#include "uplift/learned_prior.h"
#include "uplift/moment_cube.h"
#include "uplift/moments.h"
#include "uplift/spectra_csv.h"

namespace prism {

// How unconstrained points get their spectra (uplift/MOMENT_CUBE.md, §4 and
// "The learned fill"). Recalculation: the paper's coefficient recalculation
// of the neighbours' spectra, 3 moments, i.e. the spectrum is fixed by the
// colour (generic and smooth). Learned: near the constraints, the spectrum
// their linear model and kernel regression predict (uplift/learned_prior.h),
// stored in the cube's learned basis (or with learned_moments moments); far
// from them, as Recalculation.
enum class FillMethod { Recalculation, Learned };
const char* fill_name(FillMethod f);

struct MomentFitOptions {
  RgbSpaceId space = RgbSpaceId::SRGB;
  int res = 32;
  std::string illuminant;  // empty: the space's white
  // Issue 34: the observer the lattice RGBs, the colour residuals and the
  // gamut are computed under (observer(): a built-in name or an x,y,z CSV;
  // "": CIE 1931 2°); a non-default one is recorded in the settings
  // ("observer=NAME"), as the sigmoid fit does. The storage rule's FL11
  // criterion stays CIE 1931 (it measures the stored shape, not a colour).
  std::string observer;
  double max_delta_e = 0.1;
  // The coefficient-count rule (uplift/constraint_moments.h) grows |c| from
  // 4 up to max_coefficients (the paper stops at 21) until the FL11 round
  // trip is <= max_delta_e and no 5 nm sample is off by more than
  // max_sample_error.
  int max_coefficients = kMaxCoefficients;
  double max_sample_error = 0.01;
  // Adaptive: top voxels that would hold several constraints are refined
  // by an octree until each constraint owns a cell. Uniform: the paper's
  // lattice; all but the first of constraints sharing a voxel are dropped.
  CubeStructure structure = CubeStructure::Adaptive;
  // Constraints whose RGBs (under the fitting illuminant) differ by at most
  // this much in every component are metamers: only one is seeded.
  double metamer_tolerance = 1e-5;
  // Of metamers (or, uniform, of constraints sharing a voxel) the one named
  // here is kept; otherwise the first in the file.
  std::vector<std::string> keep;
  FillMethod fill = FillMethod::Recalculation;
  LearnedPriorOptions learned;
  // 0: learned points (and every other dense point) store 8 binary16
  // coefficients of the cube's learned basis (uplift/learned_basis.h);
  // 3..64: that many moments (4 fit the record, more are tabulated rows).
  int learned_moments = 0;
  SpectraTable constraints;  // may have no columns: an unconstrained cube
  std::string constraints_source = "constraints";
};

struct MomentFitReport {
  size_t points = 0, seeded_constraints = 0, seeded_corners = 0, failed_corners = 0, polished_corners = 0;
  double worst_corner_delta_e = 0;
  size_t filled_points = 0, gamut_mapped = 0, insufficient_moments = 0;
  std::vector<std::string> collisions, outside, metamers;  // human-readable lines, by name
  size_t refined_voxels = 0, fine_points = 0, hanging_points = 0, filled_fine_points = 0;
  std::vector<size_t> cells_per_depth;
  double seconds_seeding = 0, seconds_fitting = 0, seconds_gamut = 0, seconds_total = 0;
  // Fill fits against their (gamut-mapped) targets: the worst ΔE00, how
  // many stay above 0.1, how many needed more than 3 moments.
  double worst_fill_delta_e = 0;
  size_t fill_above_0_1 = 0, fill_more_moments = 0;
  // Learned fill: points that took the learned spectrum, and how many of
  // them fell back to the recalculation (colour not reached).
  size_t learned_points = 0, learned_fallbacks = 0;
  // Learned-basis storage: points far from the constraints stored in the
  // basis, and how many of T_1..T_7 the constraints gave (the rest cosines).
  size_t learned_far_points = 0;
  int learned_directions = 0;
  // The prior's k and bandwidth, and (chosen by leave-one-out) the winning
  // and the fixed (k = 8, 0.5) pair's leave-one-out mean ΔE00; NaN if fixed.
  int learned_neighbours = 0;
  double learned_bandwidth = 0, learned_loo_de = 0, learned_loo_de_fixed = 0;
  // The reach in use (0: leave-one-out declined, the cube is the
  // recalculation's) and the leave-one-out scores of it and of reach 0.
  double learned_reach = 0, learned_loo_reach_de = 0, learned_loo_recalc_de = 0;
  std::string summary() const;
};

using MomentProgressFn = std::function<void(size_t done, size_t total)>;

MomentCube fit_moment_cube(const MomentFitOptions& options, MomentFitReport* report = nullptr,
                           const MomentProgressFn& progress = nullptr);

}  // namespace prism
