// K-fold cross-validation (issue 35, uplift/cross_validation.h): with K = 2
// on half the ColorChecker the split, the fits and the scores are reproduced
// by hand from the documented rule.
#include <doctest/doctest.h>

#include <numeric>

#include "uplift/builtin_cubes.h"
#include "uplift/builtin_data.h"
#include "uplift/colorimetry.h"
#include "uplift/cross_validation.h"
#include "common/error.h"
#include "uplift/evaluation.h"
#include "uplift/illuminant.h"
#include "uplift/moment_fit.h"

using namespace prism;

TEST_CASE("cross-validation, K = 2: the split, the fits and the scores reproduced by hand") {
  // Every other patch (12 spectra, 6 per fold): each fit seeds its
  // constraints, the cost of this case (4 fits; minutes under ASan with 24).
  const SpectraTable all = parse_spectra_csv(*builtin::find_file("reflectances/colorchecker_n_ohta.csv"), "cc",
                                             SpectrumKind::Reflectance);
  SpectraTable cc;
  cc.wavelengths = all.wavelengths;
  for (size_t c = 0; c < all.names.size(); c += 2) {
    cc.names.push_back(all.names[c]);
    cc.columns.push_back(all.columns[c]);
  }
  const size_t n = cc.names.size();
  const uint64_t seed = 35;
  // The split, by the rule in the header: SplitMix64 from the seed,
  // Fisher-Yates from the end, shuffled position p goes to fold p mod 2.
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t(0));
  uint64_t state = seed;
  for (size_t i = n - 1; i > 0; --i) {
    state += 0x9e3779b97f4a7c15ULL;
    uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    std::swap(order[i], order[z % (i + 1)]);
  }
  std::vector<int> by_hand(n);
  for (size_t p = 0; p < n; ++p) by_hand[order[p]] = int(p % 2);
  const std::vector<int> folds = cross_validation_folds(n, 2, seed);
  CHECK(folds == by_hand);
  CHECK(std::count(folds.begin(), folds.end(), 0) == 6);
  CHECK(cross_validation_folds(n, 2, seed + 1) != folds);  // the seed matters

  // The fits and the scores: a 4^3 cube per fold on the other fold's
  // spectra, every spectrum of the held-out fold scored under 3 illuminants;
  // and the built-in sigmoid cube as a fixed candidate.
  const std::vector<std::string> ils = {"D65", "FL11", "A"};
  MomentFitOptions o;
  o.res = 4;
  o.constraints_source = "cc";
  CvCandidate fitted{"moment", o, nullptr, {}};
  CvCandidate fixed;
  fixed.label = "sigmoid";
  fixed.cube = load_uplifter("builtin-sigmoid-srgb");
  fixed.header = decode_cube(std::string(builtin_cube("builtin-sigmoid-srgb")->data(),
                                         builtin_cube("builtin-sigmoid-srgb")->size()),
                             "builtin-sigmoid-srgb")
                     .header;
  const std::vector<CvScores> got = cross_validate(cc, folds, 2, {fitted, fixed}, ils);
  REQUIRE(got.size() == 2);
  CHECK(got[0].fits == 2);
  CHECK(got[1].fits == 0);
  const SpectrumToRgb d65(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  double checked = 0;
  for (int f = 0; f < 2; ++f) {
    MomentFitOptions of = o;
    for (size_t c = 0; c < n; ++c)
      if (folds[c] != f) {
        of.constraints.names.push_back(cc.names[c]);
        of.constraints.columns.push_back(cc.columns[c]);
      }
    of.constraints.wavelengths = cc.wavelengths;
    const MomentCube cube = fit_moment_cube(of);
    for (size_t c = 0; c < n; ++c) {
      if (folds[c] != f) continue;
      GridSpectrum s = cc.spectrum(c).on_grid();
      for (double& v : s) v = std::clamp(v, 0.0, 1.0);
      const Vec3 rgb = d65.rgb(s);
      const GridSpectrum up = uplift_on_grid(cube, rgb), ups = uplift_on_grid(*fixed.cube, rgb);
      for (size_t i = 0; i < ils.size(); ++i) {
        const Colorimeter cm(illuminant(ils[i]));
        const Vec3 lab = xyz_to_lab(cm.xyz(s), cm.white());
        CHECK(got[0].delta_e[c * ils.size() + i] == ciede2000(lab, xyz_to_lab(cm.xyz(up), cm.white())));
        CHECK(got[1].delta_e[c * ils.size() + i] == ciede2000(lab, xyz_to_lab(cm.xyz(ups), cm.white())));
        checked += 1;
      }
    }
  }
  CHECK(checked == double(n * ils.size()));
  // A held-out spectrum is not a constraint of the cube that scores it: its
  // round trip is not the (near-zero) one of a seeded constraint.
  double mean = 0;
  for (double d : got[0].delta_e) mean += d / got[0].delta_e.size();
  MESSAGE("ColorChecker (12 patches) 2-fold, 4^3: held-out mean ΔE00 " << mean);
  CHECK(mean > 0.2);
}

TEST_CASE("cross-validation refuses fold counts outside 2..n with one line") {
  CHECK_THROWS_AS(cross_validation_folds(5, 1, 0), Error);
  CHECK_THROWS_AS(cross_validation_folds(5, 6, 0), Error);
  CHECK(cross_validation_folds(5, 5, 0).size() == 5);
}
