// The metamer mismatch volume (uplift/METAMER_MISMATCH.md) and the bounded
// simplex under it.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "uplift/bounded_lp.h"
#include "uplift/builtin_data.h"
#include "uplift/metamer_mismatch.h"
#include "uplift/rgb_space.h"
#include "uplift/spectra_csv.h"

using namespace prism;

namespace {

#ifndef kHullDirections
#define kHullDirections 256
#endif
uint64_t splitmix(uint64_t& s) {
  uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double uniform(uint64_t& s) { return double(splitmix(s) >> 11) * 0x1.0p-53; }

// Fractional knapsack max c·x s.t. a·x = b, 0 ≤ x ≤ 1 with a > 0: greedy by
// c/a, the last item fractional (the LP's closed form, Dantzig 1957).
double knapsack(const std::vector<double>& c, const std::vector<double>& a, double b) {
  std::vector<int> order(c.size());
  for (size_t i = 0; i < c.size(); ++i) order[i] = int(i);
  std::sort(order.begin(), order.end(), [&](int i, int j) { return c[i] / a[i] > c[j] / a[j]; });
  // Equality: every item is in [0, 1] and the weights must sum to b, so the
  // greedy fills by ratio.
  double left = b, v = 0;
  for (int i : order) {
    const double take = std::min(1.0, left / a[size_t(i)]);
    v += take * c[size_t(i)];
    left -= take * a[size_t(i)];
    if (left <= 0) break;
  }
  return v;
}

SpectraTable atlas(const char* file) {
  return parse_spectra_csv(*builtin::find_file(file), file, SpectrumKind::Reflectance);
}

// Held-out smooth reflectances: a base plus three Gaussian bumps of random
// centre, width and sign, clamped to [0, 1] (deterministic seed), sampled
// every 5 nm and linearly interpolated, as measured spectra are.
std::vector<GridSpectrum> generated_spectra(int count, uint64_t seed) {
  std::vector<GridSpectrum> out;
  for (int n = 0; n < count; ++n) {
    GridSpectrum g;
    const double base = uniform(seed) * 0.6;
    double c[3], w[3], h[3];
    for (int k = 0; k < 3; ++k) {
      c[k] = 380 + 400 * uniform(seed);
      w[k] = 15 + 80 * uniform(seed);
      h[k] = (uniform(seed) - 0.3) * 0.9;
    }
    auto at = [&](double lambda) {
      double v = base;
      for (int k = 0; k < 3; ++k) v += h[k] * std::exp(-0.5 * std::pow((lambda - c[k]) / w[k], 2));
      return std::clamp(v, 0.0, 1.0);
    };
    for (int i = 0; i < kGridCount; ++i) {
      const int k0 = i / 5 * 5;
      const double t = (i - k0) / 5.0;
      g[size_t(i)] = (1 - t) * at(grid_lambda(k0)) + (t > 0 ? t * at(grid_lambda(k0 + 5)) : 0.0);
    }
    out.push_back(g);
  }
  return out;
}

// x under "from" of a reflectance, through its RGB as `prism mismatch --rgb`
// would be given it (linear sRGB under D65, then back to XYZ).
Vec3 from_xyz_via_rgb(const SpectrumToRgb& s2r, const GridSpectrum& g) { return s2r.rgb_to_xyz(s2r.rgb(g)); }

}  // namespace

TEST_CASE("bounded simplex: fractional knapsacks match their greedy closed form") {
  uint64_t seed = 7;
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 5 + int(uniform(seed) * 60);
    std::vector<double> c(static_cast<size_t>(n)), a(static_cast<size_t>(n));
    double total = 0;
    for (int j = 0; j < n; ++j) {
      c[size_t(j)] = uniform(seed) * 2 - 0.5;
      a[size_t(j)] = 0.05 + uniform(seed);
      total += a[size_t(j)];
    }
    const double b = total * (0.05 + 0.9 * uniform(seed));
    BoundedLp lp(1, n, a.data(), &b, std::vector<double>(size_t(n), 0.0), std::vector<double>(size_t(n), 1.0));
    REQUIRE(lp.find_feasible());
    REQUIRE(lp.maximise(c.data()));
    CAPTURE(trial);
    CHECK(lp.objective(c.data()) == doctest::Approx(knapsack(c, a, b)).epsilon(1e-9));
    double s = 0;
    for (int j = 0; j < n; ++j) {
      CHECK(lp.x()[size_t(j)] >= -1e-12);
      CHECK(lp.x()[size_t(j)] <= 1 + 1e-12);
      s += a[size_t(j)] * lp.x()[size_t(j)];
    }
    CHECK(s == doctest::Approx(b).epsilon(1e-9));
  }
  // Infeasible: the weights cannot reach b.
  const double a[3] = {1, 1, 1}, b = 3.5;
  BoundedLp lp(1, 3, a, &b, {0, 0, 0}, {1, 1, 1});
  CHECK_FALSE(lp.find_feasible());
}

TEST_CASE("mismatch: D65 -> D65 collapses to the colour itself") {
  const Colorimeter d65(illuminant("D65"));
  const MetamerMismatch mm(d65, d65, 64);
  const SpectraTable cc = atlas("reflectances/colorchecker_n_ohta.csv");
  for (size_t c = 0; c < cc.names.size(); c += 5) {
    const Vec3 x = d65.xyz(cc.spectrum(c).on_grid());
    const MismatchVolume v = mm.volume(x);
    REQUIRE(v.realisable);
    REQUIRE(v.boundary.size() == 64);
    const Vec3 lab = xyz_to_lab(x, d65.white());
    CHECK(v.extent_de00 < 1e-6);
    CHECK(ciede2000(v.centre_lab, lab) < 1e-6);
  }
}

TEST_CASE("mismatch: D65 -> A: a mid grey mismatches most, the volume shrinks to a point at the object-colour solid's surface") {
  // Logvinenko, Funt & Godau (2014): the metamer set of a colour on the
  // boundary of the object-colour solid is one optimal reflectance, so its
  // mismatch volume is a point; it is largest inside. Saturated colours,
  // near that boundary, mismatch less than a mid grey (the issue expected
  // the opposite; the theory and these figures disagree with it).
  const Colorimeter d65(illuminant("D65")), a(illuminant("A"));
  const MetamerMismatch mm(d65, a, 64);
  const SpectrumToRgb s2r(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  auto extent = [&](Vec3 rgb) {
    const MismatchVolume v = mm.volume(s2r.rgb_to_xyz(rgb));
    REQUIRE(v.realisable);
    return v.extent_de00;
  };
  const double grey = extent({0.18, 0.18, 0.18}), red = extent({0.7, 0.05, 0.05}), blue = extent({0.03, 0.05, 0.6});
  const double white = extent({0.999, 0.999, 0.999}), black = extent({1e-5, 1e-5, 1e-5});
  MESSAGE("extent (ΔE00) grey " << grey << " red " << red << " blue " << blue << " white " << white << " black " << black);
  CHECK(grey > 5.0);  // D65 -> A mismatches: never a point
  CHECK(red < grey);
  CHECK(blue < grey);
  CHECK(white < 0.05 * grey);
  CHECK(black < 0.05 * grey);
}

TEST_CASE("mismatch: every atlas and generated spectrum lies in the volume of its own RGB") {
  const Illuminant d65il = illuminant("D65");
  const Colorimeter d65(d65il);
  const SpectrumToRgb s2r(rgb_space(RgbSpaceId::SRGB), d65il);
  std::vector<GridSpectrum> spectra = generated_spectra(40, 2026);
  for (const char* f : {"reflectances/colorchecker_n_ohta.csv", "reflectances/cie_ces99.csv"}) {
    const SpectraTable t = atlas(f);
    for (size_t c = 0; c < t.names.size(); ++c) spectra.push_back(t.spectrum(c).on_grid());
  }
  for (const std::string to_name : {"FL11", "A"}) {
    const Colorimeter to(illuminant(to_name));
    const MetamerMismatch mm(d65, to, kHullDirections);
    int inside = 0, near = 0, deep = 0, tested = 0;
    double worst = 0;
    for (const GridSpectrum& g : spectra) {
      if (*std::max_element(g.begin(), g.end()) > 1.0) continue;  // not a reflectance in [0, 1]
      ++tested;
      const Vec3 x = from_xyz_via_rgb(s2r, g);
      const MismatchVolume v = mm.volume(x);
      REQUIRE(v.realisable);
      const Vec3 p = to.xyz(g);
      // The hull of the support points is an inner approximation: a colour
      // of the volume may sit a sliver outside it, never perceptibly.
      const Vec3 q = MetamerMismatch::hull_nearest(v.boundary, p);
      const double sliver = ciede2000(xyz_to_lab(p, to.white()), xyz_to_lab(q, to.white()));
      worst = std::max(worst, sliver);
      inside += MetamerMismatch::hull_contains(v.boundary, p);
      near += sliver < 0.1;
      deep += mm.ray_depth(x, v.centre_xyz, p) >= 1.0 - 1e-9;
    }
    CAPTURE(to_name);
    CHECK(tested >= 160);
    MESSAGE(to_name << ": " << inside << " of " << tested << " inside the hull of " << kHullDirections
                    << " support points, the rest at most " << worst << " ΔE00 outside it");
    CHECK(deep == tested);    // the exact volume: 100%
    CHECK(near == tested);    // the boundary points' hull, to 0.1 ΔE00
    CHECK(inside >= tested * 9 / 10);
  }
}

TEST_CASE("mismatch: ray depth is exact on the boundary and beyond it") {
  const Colorimeter d65(illuminant("D65")), fl11(illuminant("FL11"));
  const MetamerMismatch mm(d65, fl11, 64);
  const SpectrumToRgb s2r(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const Vec3 x = s2r.rgb_to_xyz({0.2, 0.4, 0.1});
  const MismatchVolume v = mm.volume(x);
  REQUIRE(v.realisable);
  for (size_t k = 0; k < v.boundary.size(); k += 9) {
    // A support point is on the boundary: its depth is 1; pushed out by 10%
    // from the centre it is 1/1.1.
    const Vec3& b = v.boundary[k];
    Vec3 out;
    for (int i = 0; i < 3; ++i) out[size_t(i)] = v.centre_xyz[size_t(i)] + 1.1 * (b[size_t(i)] - v.centre_xyz[size_t(i)]);
    CHECK(mm.ray_depth(x, v.centre_xyz, b) == doctest::Approx(1.0).epsilon(1e-6));
    CHECK(mm.ray_depth(x, v.centre_xyz, out) == doctest::Approx(1.0 / 1.1).epsilon(1e-6));
    CHECK_FALSE(MetamerMismatch::hull_contains(v.boundary, out));
  }
  // Outside the object colours: no reflectance has this colour.
  CHECK_FALSE(mm.volume({0.9, 0.02, 0.9}).realisable);
}
