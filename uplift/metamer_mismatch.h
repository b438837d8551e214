#pragma once
// The metamer mismatch volume (METAMER_MISMATCH.md): given the colour x of a
// surface under a "from" illuminant, the set of colours under a "to"
// illuminant of every reflectance r on the 1 nm grid with 0 ≤ r ≤ 1 and
// Φ_from r = x. It is convex (a linear image of a polytope); its boundary is
// sampled by spherical sampling (Mackiewicz, Rivertz & Finlayson 2019): for
// each direction u, the support point Φ_to r* where r* solves the linear
// program  max u·(M Φ_to r)  s.t.  Φ_from r = x, 0 ≤ r ≤ 1  (bounded simplex,
// uplift/bounded_lp.h). M is the linear part of CIELAB under "to", so the
// directions are spread perceptually.
#include <vector>

#include "uplift/colorimetry.h"
#include "uplift/vec3.h"

namespace prism {

struct MismatchVolume {
  bool realisable = false;     // false: no reflectance in [0, 1] has colour x under "from"
  std::vector<Vec3> boundary;  // XYZ under "to" (perfect white Y = 1), one per direction
  Vec3 centre_xyz{};           // mean of the support points: the Steiner point's estimate
  Vec3 centre_lab{};           // CIELAB of the centre, relative to the "to" white
  double extent_de00 = 0;      // the largest ΔE00 from the centre to a support point
};

class MetamerMismatch {
 public:
  // from / to: the colour signal maps (observer × illuminant, Y of the
  // perfect white = 1). directions ≥ 4. knot_step (nm, dividing 470): the
  // reflectances are linear between knots every knot_step nm from 360 to
  // 830 (5: the CIE tables' own interval; 1: every reflectance on the
  // 1 nm grid, ~25× slower).
  MetamerMismatch(const Colorimeter& from, const Colorimeter& to, int directions, int knot_step = 5);

  MismatchVolume volume(const Vec3& xyz_from) const;
  // The largest t ≥ 0 such that centre + t (p − centre) is in the volume
  // (an LP over r and t: exact, no sampling). p is inside iff t ≥ 1; the
  // boundary point along the ray from the centre through p is
  // centre + t (p − centre). NaN when the centre is not in the volume
  // (x not realisable). t is capped at kMaxDepth.
  double ray_depth(const Vec3& xyz_from, const Vec3& centre, const Vec3& p) const;
  static constexpr double kMaxDepth = 1e3;

  // Whether p lies in the convex hull of `points` (an LP over convex
  // weights; tolerance 1e-9 of the points' scale).
  static bool hull_contains(const std::vector<Vec3>& points, const Vec3& p);
  // The point of that hull nearest to p in the L1 norm (an LP with slacks):
  // p itself when inside. The sampled hull is an inner approximation of the
  // volume, so a colour inside the volume may sit a sliver outside it.
  static Vec3 hull_nearest(const std::vector<Vec3>& points, const Vec3& p);

  const std::vector<Vec3>& directions() const { return dirs_; }
  const Colorimeter& to() const { return to_; }
  int knots() const { return knots_; }

 private:
  Vec3 to_xyz(const double* r) const;

  Colorimeter from_, to_;
  int knots_;
  std::vector<double> from_w_, to_w_;       // 3 × knots: the colour of each knot's hat function
  std::vector<Vec3> dirs_;                   // unit vectors in linear-Lab space
  std::vector<std::vector<double>> costs_;  // per direction: (Mᵀu)·Φ_to per knot
};

// Directions on the unit sphere by the generalised spiral of Saff &
// Kuijlaars (1997): quasi-uniform, consecutive points adjacent (so each LP
// warm-starts from a near optimum).
std::vector<Vec3> spiral_directions(int n);

}  // namespace prism
