#include "uplift/constraint_moments.h"

#include <algorithm>
#include <cmath>

#include "uplift/colorimetry.h"
#include "uplift/illuminant.h"
#include "uplift/moments.h"

namespace prism {
namespace {

const Colorimeter& fl11() {
  static const Colorimeter c(illuminant("FL11"));
  return c;
}

struct Candidate {
  std::vector<double> moments, lagrange;
  double delta_e = 1e9, max_err = 1e9;
  bool ok = false;
  // Which insufficient candidate to keep: colour first, shape second.
  double score() const { return delta_e + 10 * max_err; }
};

Candidate measure(const GridSpectrum& g, const Vec3& lab, int n) {
  Candidate c;
  c.moments = trigonometric_moments(g, n);
  try {
    c.lagrange = prepare_lagrange(c.moments.data(), n);
  } catch (const InvalidMoments&) {
    return c;
  }
  const GridSpectrum r = reconstruct_on_grid(c.lagrange);
  c.delta_e = ciede2000(lab, xyz_to_lab(fl11().xyz(r), fl11().white()));
  c.max_err = 0;
  for (int i = 0; i < kGridCount; i += 5) c.max_err = std::max(c.max_err, std::abs(r[i] - g[i]));
  c.ok = true;
  return c;
}

}  // namespace

ConstraintMoments represent_constraint(const GridSpectrum& input, const ConstraintMomentOptions& o) {
  GridSpectrum g;
  for (int i = 0; i < kGridCount; ++i) g[i] = std::clamp(input[i], 0.0, 1.0);
  const Vec3 lab = xyz_to_lab(fl11().xyz(g), fl11().white());
  ConstraintMoments out;
  Candidate best;
  out.sufficient = false;
  for (int n = o.first; n <= o.last; ++n) {
    Candidate c = measure(g, lab, n);
    if (!c.ok) continue;
    const bool pass = c.delta_e <= o.max_delta_e && c.max_err <= o.max_sample_error;
    if (pass || !best.ok || c.score() < best.score()) {
      best = std::move(c);
      out.count = n;
    }
    if (pass) {
      out.sufficient = true;
      break;
    }
  }
  out.delta_e = best.delta_e;
  out.max_sample_error = best.max_err;
  out.moments = std::move(best.moments);
  out.lagrange = std::move(best.lagrange);
  return out;
}

}  // namespace prism
