// The learned basis of learned-fill cubes (issue 35; uplift/learned_basis.h):
// binary16 conversion, and the fit with its quantisation: every code keeps
// its target colour within 0.01 ΔE00 (the learned fill's tolerance), its
// spectrum in [0, 1], h_6 even (the lookup's flag bit), greys flat and exact;
// rounding the 8 coefficients without the re-solve does not keep the colour.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "uplift/colorimetry.h"
#include "uplift/illuminant.h"
#include "uplift/learned_basis.h"
#include "uplift/rgb_space.h"
#include "uplift/spectra_csv.h"

using namespace prism;

TEST_CASE("learned basis: binary16 conversion is exact, rounds to nearest even and saturates") {
  size_t finite = 0;
  for (uint32_t h = 0; h < 0x10000u; ++h) {
    if ((h & 0x7C00u) == 0x7C00u) continue;  // inf / NaN: never stored
    ++finite;
    const float f = half_to_float(uint16_t(h));
    REQUIRE(std::isfinite(f));
    // Every finite pattern survives the round trip (−0 included).
    REQUIRE(float_to_half(f) == uint16_t(h));
  }
  CHECK(finite == 63488);
  CHECK(half_to_float(0x3C00) == 1.0f);
  CHECK(half_to_float(0x0001) == std::ldexp(1.0f, -24));  // the smallest subnormal
  CHECK(float_to_half(1.0 + std::ldexp(1.0, -11)) == 0x3C00);      // tie: to even
  CHECK(float_to_half(1.0 + 3 * std::ldexp(1.0, -11)) == 0x3C02);  // tie: to even
  CHECK(float_to_half(1.0 + 1.1 * std::ldexp(1.0, -11)) == 0x3C01);
  CHECK(float_to_half(1e9) == 0x7BFF);
  CHECK(float_to_half(-1e9) == 0xFBFF);
}

TEST_CASE("learned basis: codes keep the colour within 0.01 ΔE00 and [0, 1]; greys are flat; no re-solve, no colour") {
  const SpectraTable t = read_spectra_csv(PRISM_SOURCE_DIR "/uplift/data/reflectances/cie_ces99.csv",
                                          SpectrumKind::Reflectance);
  const SpectrumToRgb to_rgb(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const Vec3& white = to_rgb.colorimeter().white();
  // Learned from the first 50 spectra; fitted to the other 49 (held out:
  // their own spectra as aims, at their own colours) and to 100 pseudo-
  // random colours with a flat aim (far from any constraint).
  std::vector<GridSpectrum> train, test;
  for (size_t c = 0; c < t.names.size(); ++c) {
    GridSpectrum g = t.spectrum(c).on_grid();
    for (double& v : g) v = std::clamp(v, 0.0, 1.0);
    (c < 50 ? train : test).push_back(g);
  }
  const LearnedBasis basis = LearnedBasis::learn(train, 32);
  REQUIRE(!basis.empty());
  CHECK(basis.learned_directions() == 7);
  std::vector<std::pair<Vec3, GridSpectrum>> jobs;
  for (const GridSpectrum& g : test) {
    const Vec3 rgb = to_rgb.rgb(g);
    if (rgb[0] >= 0 && rgb[1] >= 0 && rgb[2] >= 0 && rgb[0] <= 1 && rgb[1] <= 1 && rgb[2] <= 1) jobs.push_back({rgb, g});
  }
  uint32_t state = 12345;
  auto next = [&]() {
    state = state * 1664525u + 1013904223u;
    return 0.1 + 0.8 * double(state >> 8) / double(1u << 24);
  };
  for (int i = 0; i < 100; ++i) {
    const Vec3 rgb = {next(), next(), next()};
    GridSpectrum flat;
    flat.fill((rgb[0] + rgb[1] + rgb[2]) / 3);
    jobs.push_back({rgb, flat});
  }
  double worst = 0, worst_unrounded_order = 0;
  size_t above = 0, above_plain = 0, odd_h6 = 0, fitted = 0;
  for (const auto& [rgb, aim] : jobs) {
    const LearnedBasis::Result r = basis.fit(to_rgb, rgb, aim);
    REQUIRE(r.ok);
    ++fitted;
    const GridSpectrum s = basis.spectrum(r.code);
    for (double v : s) {
      REQUIRE(v >= 0.0);
      REQUIRE(v <= 1.0);
    }
    // The reported ΔE is the spectrum's, as the lookup reads it.
    const double de = ciede2000(xyz_to_lab(to_rgb.rgb_to_xyz(rgb), white), xyz_to_lab(to_rgb.colorimeter().xyz(s), white));
    CHECK(de == doctest::Approx(r.delta_e).epsilon(1e-9));
    worst = std::max(worst, de);
    above += de > 0.01;
    odd_h6 += r.code[6] & 1u;
    // The broken variant: all 8 rounded at once after the fit.
    const LearnedBasis::Result p = basis.fit(to_rgb, rgb, aim, false);
    worst_unrounded_order = std::max(worst_unrounded_order, p.delta_e);
    above_plain += p.delta_e > 0.01;
  }
  MESSAGE(fitted << " codes (CES-99 basis, 7 learned directions): worst ΔE00 " << worst << ", " << above
                 << " above 0.01; rounded at once without the re-solve: worst " << worst_unrounded_order << ", "
                 << above_plain << " above 0.01");
  CHECK(fitted > 130);
  CHECK(above == 0);
  CHECK(worst <= 0.01);
  CHECK(odd_h6 == 0);
  // Measured 0.04: the re-solve is what keeps the colour.
  CHECK(worst_unrounded_order > 0.01);
  // Greys: flat, and the lattice's greys i / 31 exact in float.
  for (int i = 0; i <= 31; ++i) {
    const double v = i / 31.0;
    const GridSpectrum s = basis.spectrum(basis.flat(v));
    for (double x : s) REQUIRE(x == s[0]);
    CHECK(std::abs(s[0] - v) < 1e-6);
  }
}
