// The learned fill (issue 35, uplift/MOMENT_CUBE.md "The learned fill"):
// on an atlas drawn from a known 3-dimensional spectral basis it recovers
// held-out spectra that the recalculation cannot; constraints stay exact,
// lookups continuous across every face, spectra in [0, 1], every filled
// point's colour within the max ΔE.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "sanitized.h"
#include "uplift/colorimetry.h"
#include "uplift/evaluation.h"
#include "uplift/gamut.h"
#include "uplift/illuminant.h"
#include "uplift/lattice.h"
#include "uplift/moment_fit.h"
#include "uplift/moment_point_fit.h"
#include "uplift/moments.h"
#include "uplift/rgb_space.h"
#include "uplift/spectra_csv.h"

using namespace prism;

namespace {

// Spectra a0 + a1 g(450, 55) + a2 g(610, 65) on 380..780 nm in 5 nm steps
// (g: Gaussian bump at centre, width): a known 3-dimensional linear model.
// Coefficients uniform in [0.05, 0.3] x [0, 0.55] x [0, 0.55], so every
// spectrum lies in [0.05, 0.9].
SpectraTable basis_atlas(int n, unsigned seed) {
  SpectraTable t;
  for (int l = 380; l <= 780; l += 5) t.wavelengths.push_back(l);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < n; ++k) {
    const double a0 = 0.05 + 0.25 * u(rng), a1 = 0.55 * u(rng), a2 = 0.55 * u(rng);
    std::vector<double> s;
    for (double l : t.wavelengths)
      s.push_back(a0 + a1 * std::exp(-std::pow((l - 450) / 55, 2)) + a2 * std::exp(-std::pow((l - 610) / 65, 2)));
    t.columns.push_back(std::move(s));
    t.names.push_back("basis" + std::to_string(k));
  }
  return t;
}

// 11^3: on a 6^3 lattice the cells (~20 ΔE*ab) are too coarse for any fill
// to matter much (learned RMS 0.020 against 0.056); at 11^3 and 16^3 the
// learned fill is within 0.003 RMS.
// Under AddressSanitizer (tools/setup.sh's second stage) the two fixture
// cubes seed 20 constraints, not 60: seeding is the fixture's cost (about
// 0.07 s a constraint in release, minutes in all under ASan), and the
// invariants the other cases check do not depend on the count. The
// held-out recovery case, whose bounds are for 60, runs in the release
// stage only (tests/CMakeLists.txt).
constexpr int kTrain = test::kSanitized ? 20 : 60;
constexpr int kHeldOut = 40, kRes = 11;

MomentCube fit_basis(FillMethod fill) {
  MomentFitOptions o;
  o.res = kRes;
  o.fill = fill;
  o.constraints = basis_atlas(kTrain, 35);
  return fit_moment_cube(o);
}
const MomentCube& learned_cube() {
  static const MomentCube c = fit_basis(FillMethod::Learned);
  return c;
}
const MomentCube& recalc_cube() {
  static const MomentCube c = fit_basis(FillMethod::Recalculation);
  return c;
}

struct Recovery {
  double rms = 0, worst_sample = 0, mean_de = 0;
};
// Held-out spectra (same model, other draws) through a cube: RMS and worst
// sample difference on the 1 nm grid, mean ΔE00 over the 24 Table 1
// illuminants.
Recovery recovery(const MomentCube& cube) {
  const SpectraTable held = basis_atlas(kTrain + kHeldOut, 35);  // the first kTrain are the training set
  SpectraTable test;
  test.wavelengths = held.wavelengths;
  for (int c = kTrain; c < kTrain + kHeldOut; ++c) {
    test.names.push_back(held.names[size_t(c)]);
    test.columns.push_back(held.columns[size_t(c)]);
  }
  const SpectrumToRgb to_rgb(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  Recovery r;
  double sq = 0;
  for (size_t c = 0; c < test.names.size(); ++c) {
    const GridSpectrum s = test.spectrum(c).on_grid();
    const GridSpectrum up = uplift_on_grid(cube, to_rgb.rgb(s));
    for (int i = 0; i < kGridCount; ++i) {
      sq += (up[i] - s[i]) * (up[i] - s[i]);
      r.worst_sample = std::max(r.worst_sample, std::abs(up[i] - s[i]));
    }
  }
  r.rms = std::sqrt(sq / (test.names.size() * kGridCount));
  const std::vector<RoundTrip> rt = round_trips(cube, cube.header(), test, std::vector<bool>(test.names.size(), true),
                                                split_illuminant_list("table1"));
  for (const RoundTrip& x : rt) r.mean_de += x.delta_e / rt.size();
  return r;
}

}  // namespace

TEST_CASE("learned fill: held-out spectra of a 3-dimensional basis atlas are recovered, the recalculation's are not") {
  const Recovery l = recovery(learned_cube()), c = recovery(recalc_cube());
  MESSAGE("3-basis atlas, " << kTrain << " constraints, " << kHeldOut << " held out, " << kRes
                            << "^3: learned fill RMS " << l.rms << ", worst sample " << l.worst_sample
                            << ", Table 1 mean ΔE00 " << l.mean_de << "; recalculation RMS " << c.rms
                            << ", worst sample " << c.worst_sample << ", mean ΔE00 " << c.mean_de);
  // The learned basis (8 binary16 coefficients in the 16-byte record):
  // measured RMS 0.0023, ΔE00 0.028 against the recalculation's 0.032 /
  // 0.160 (4 moments in the record: RMS 0.0103, ΔE00 0.037; 8 moments in
  // tabulated rows: RMS < 0.006, ΔE00 0.033).
  CHECK(l.rms < 0.006);  // 4 moments (0.0103) would fail
  CHECK(l.mean_de < 0.05);
  CHECK(c.rms > 2.5 * l.rms);
  CHECK(c.mean_de > 3 * l.mean_de);
}

TEST_CASE("learned fill: learned points are 16-byte records, so the cube is no larger than the recalculation's") {
  // Issue 35: size and lookup cost must not grow. A learned point's 8
  // basis coefficients live in the dense record (MOMENT_CUBE.md, "The
  // learned basis"), not in a tabulated row; the learned cube then loads
  // as many bytes as the recalculation's, give or take the basis table and
  // the rows of the few points that fell back to moments.
  const MomentCube& l = learned_cube();
  const MomentCube& c = recalc_cube();
  size_t basis_points = 0, moment_fill = 0;
  for (size_t p = 0; p < l.point_count(); ++p)
    for (const MomentRep* r = l.reps_begin(p); r != l.reps_end(p); ++r) {
      basis_points += r->id == kNoConstraint && r->basis();
      moment_fill += r->id == kNoConstraint && !r->basis();
    }
  MESSAGE("3-basis 11^3: learned cube " << l.memory_bytes() << " bytes (" << basis_points << " basis points, "
                                        << moment_fill << " moment fallbacks), recalculation " << c.memory_bytes()
                                        << " bytes");
  CHECK(!l.basis().empty());
  CHECK(basis_points > 1000);
  CHECK(moment_fill < basis_points / 20);
  CHECK(double(l.memory_bytes()) <= 1.05 * double(c.memory_bytes()));
}

TEST_CASE("learned fill: constraints exact, [0, 1], every filled point's colour within the max ΔE") {
  const MomentCube& cube = learned_cube();
  const SpectrumToRgb to_rgb(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const Vec3& white = to_rgb.colorimeter().white();
  // Constraints: the lookup at each seeded RGB is its stored representation.
  double worst_seed = 0;
  size_t seeded = 0;
  for (size_t c = 0; c < cube.constraint_names().size(); ++c) {
    const SeedRep* s = cube.seed(c);
    if (!s) continue;
    ++seeded;
    for (int i = 0; i < kGridCount; i += 4) {
      float lambda[4], cosp[4], got[4], own[4];
      for (int j = 0; j < 4; ++j) lambda[j] = float(grid_lambda(std::min(i + j, kGridCount - 1)));
      cube.reflectance(s->rgb, lambda, got);
      cos_phase4(lambda, cosp);
      evaluate_lagrange4_cos(cube.seed_lagrange(*s), s->count, cosp, own);
      for (int j = 0; j < 4; ++j) worst_seed = std::max(worst_seed, double(std::abs(got[j] - std::clamp(own[j], 0.0f, 1.0f))));
    }
  }
  CHECK(seeded == size_t(kTrain));
  CHECK(worst_seed < 1e-5);
  // Every top lattice point and every fine point that holds only a fill
  // representation: its spectrum (the lookup there) within max ΔE of its
  // RGB, inside [0, 1]. (Gamut-mapped points aim at their mapped colour:
  // none in sRGB under D65 for these cubes, checked.)
  const ReflectanceGamut gamut(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const Lattice lattice{kRes};
  double worst_de = 0;
  size_t filled = 0, learned_points = 0;
  for (size_t p = 0; p < lattice.size(); ++p) {
    bool fill_only = true;
    for (const MomentRep* r = cube.reps_begin(p); r != cube.reps_end(p); ++r) {
      fill_only &= r->id == kNoConstraint;
      learned_points += r->id == kNoConstraint && r->basis();
    }
    const Vec3 rgb = lattice.rgb(p);
    const GridSpectrum s = uplift_on_grid(cube, rgb);
    for (double v : s) {
      REQUIRE(v >= 0.0);
      REQUIRE(v <= 1.0);
    }
    if (!fill_only || !gamut.contains(rgb)) continue;
    ++filled;
    worst_de = std::max(worst_de, ciede2000(xyz_to_lab(to_rgb.rgb_to_xyz(rgb), white),
                                            xyz_to_lab(to_rgb.colorimeter().xyz(s), white)));
  }
  // Random lookups stay in [0, 1] as well.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    const float rgb[3] = {u(rng), u(rng), u(rng)}, lambda[4] = {380.5f, 455.f, 590.f, 779.f};
    float out[4];
    cube.reflectance(rgb, lambda, out);
    for (float v : out) {
      REQUIRE(v >= 0.0f);
      REQUIRE(v <= 1.0f);
    }
  }
  MESSAGE("learned 3-basis cube: " << seeded << " seeds, worst seed difference " << worst_seed << "; " << filled
                                   << " filled top points (" << learned_points << " in the learned basis), worst ΔE00 "
                                   << worst_de << " (max ΔE " << cube.header().max_delta_e << ")");
  CHECK(learned_points > 0);
  CHECK(worst_de <= cube.header().max_delta_e);
}

TEST_CASE("learned fill: lookups are continuous across every face, coarse/fine faces included") {
  const MomentCube& cube = learned_cube();
  const float lambda[4] = {433.3f, 512.7f, 587.1f, 655.9f};
  const int res = cube.header().res;
  const float kEps = 2.5e-7f;
  double worst = 0;
  size_t probes = 0;
  auto probe = [&](float a[3], int axis, float x) {
    float b[3];
    std::memcpy(b, a, sizeof b);
    a[axis] = x - kEps;
    b[axis] = x + kEps;
    float oa[4], ob[4];
    cube.reflectance(a, lambda, oa);
    cube.reflectance(b, lambda, ob);
    ++probes;
    for (int i = 0; i < 4; ++i) worst = std::max(worst, double(std::abs(oa[i] - ob[i])));
  };
  const double top = 1.0 / (res - 1);
  for (const TreeLeaf& l : cube.tree().leaves()) {
    const uint32_t vr = uint32_t(res - 1);
    const uint32_t vc[3] = {l.voxel % vr, (l.voxel / vr) % vr, l.voxel / (vr * vr)};
    double lo[3];
    const double size = top * l.size / kKeyUnit;
    for (int a = 0; a < 3; ++a) lo[a] = top * (vc[a] + double(l.lo[a]) / kKeyUnit);
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        const float x = float(lo[axis] + side * size);
        if (x <= kEps || x >= 1 - kEps) continue;
        for (int u = 0; u < 4; ++u)
          for (int v = 0; v < 4; ++v) {
            float p[3];
            p[(axis + 1) % 3] = float(lo[(axis + 1) % 3] + size * (u + 0.5) / 4);
            p[(axis + 2) % 3] = float(lo[(axis + 2) % 3] + size * (v + 0.5) / 4);
            probe(p, axis, x);
          }
      }
  }
  for (int face = 1; face < res - 1; ++face)
    for (float u = 0.013f; u < 1.0f; u += 0.019f)
      for (float v = 0.021f; v < 1.0f; v += 0.023f)
        for (int axis = 0; axis < 3; ++axis) {
          float p[3] = {u, v, 0.5f * (u + v)};
          probe(p, axis, float(face * top));
        }
  MESSAGE("learned 3-basis cube: " << cube.tree().leaves().size() << " octree leaves; worst jump across a face "
                                   << worst << " over " << probes << " probe pairs");
  CHECK(cube.tree().leaves().size() > 0);  // the coarse/fine faces are tested too
  CHECK(worst < 1e-3);
}

TEST_CASE("learned fill: k and the bandwidth chosen by leave-one-out, reproduced by hand") {
  // The first 30 CES-99 spectra (a 3-basis set would score 0: the linear
  // model predicts it exactly). The selection's score of the
  // fixed pair (k = 8, b = 0.5) against a leave-one-out done by hand: a
  // prior built without constraint j, predicting j at its RGB, scored by
  // the mean ΔE00 under A, FL2, FL7, FL11. (By hand the linear model is
  // refitted without j; the selection keeps the whole set's: close, not
  // equal.) A selection that let a constraint predict itself would score
  // ~0.
  const SpectraTable t = read_spectra_csv(PRISM_SOURCE_DIR "/uplift/data/reflectances/cie_ces99.csv",
                                          SpectrumKind::Reflectance);
  const SpectrumToRgb to_rgb(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  std::vector<GridSpectrum> spectra;
  std::vector<Vec3> rgb;
  for (size_t c = 0; c < 30; ++c) {
    spectra.push_back(t.spectrum(c).on_grid());
    for (double& v : spectra.back()) v = std::clamp(v, 0.0, 1.0);
    rgb.push_back(to_rgb.rgb(spectra.back()));
  }
  const LearnedPrior chosen(to_rgb, spectra, rgb);
  const double loo = chosen.loo_delta_e(), fixed = chosen.loo_delta_e_fixed();
  std::vector<Colorimeter> cms;
  for (const char* n : {"A", "FL2", "FL7", "FL11"}) cms.emplace_back(illuminant(n));
  double hand = 0;
  for (size_t j = 0; j < spectra.size(); ++j) {
    std::vector<GridSpectrum> s = spectra;
    std::vector<Vec3> r = rgb;
    s.erase(s.begin() + std::ptrdiff_t(j));
    r.erase(r.begin() + std::ptrdiff_t(j));
    LearnedPriorOptions o;
    o.neighbours = 8;
    o.bandwidth = 0.5;
    const LearnedPrior without(to_rgb, s, r, o);
    const GridSpectrum p = without.predict(rgb[j]).spectrum;
    for (const Colorimeter& cm : cms)
      hand += ciede2000(xyz_to_lab(cm.xyz(p), cm.white()), xyz_to_lab(cm.xyz(spectra[j]), cm.white())) /
              double(cms.size() * spectra.size());
  }
  MESSAGE("CES-99, 30 constraints: chosen k = " << chosen.neighbours() << ", bandwidth " << chosen.bandwidth()
                                                 << ", leave-one-out " << loo << "; k = 8 / 0.5: " << fixed
                                                 << ", by hand " << hand);
  CHECK(loo <= fixed);
  CHECK(fixed == doctest::Approx(hand).epsilon(0.15));
  CHECK(hand > 0.05);
  // The chosen pair is what predict() uses: the same as a prior given it.
  LearnedPriorOptions o;
  o.neighbours = chosen.neighbours();
  o.bandwidth = chosen.bandwidth();
  const LearnedPrior given(to_rgb, spectra, rgb, o);
  CHECK(std::isnan(given.loo_delta_e()));
  const Vec3 probe = {0.3, 0.25, 0.2};
  const GridSpectrum a = chosen.predict(probe).spectrum, b = given.predict(probe).spectrum;
  for (int i = 0; i < kGridCount; ++i) REQUIRE(a[i] == b[i]);
}

TEST_CASE("learned fill: a learned-basis cube survives its file (format 4) bit for bit") {
  const MomentCube& cube = learned_cube();
  const MomentCube back = MomentCube::decode(cube.encode(), "learned.cube");
  CHECK(back.file_version() == kCubeFormatVersion);
  REQUIRE(!back.basis().empty());
  CHECK(back.basis().table() == cube.basis().table());
  CHECK(back.memory_bytes() == cube.memory_bytes());
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  size_t differ = 0;
  for (int i = 0; i < 4000; ++i) {
    const float rgb[3] = {u(rng), u(rng), u(rng)};
    const float lambda[4] = {360.0f + 470.0f * u(rng), 360.0f + 470.0f * u(rng), 360.0f + 470.0f * u(rng),
                             360.0f + 470.0f * u(rng)};
    float a[4], b[4];
    cube.reflectance(rgb, lambda, a);
    back.reflectance(rgb, lambda, b);
    differ += std::memcmp(a, b, sizeof a) != 0;
  }
  CHECK(differ == 0);
}

TEST_CASE("learned fill: colours between the lattice points round-trip under D65") {
  // A lookup between lattice points blends its corners' spectra, each
  // clamped to [0, 1] on its own; the blend then has the blended colour
  // (the RGB of a lattice-linear interpolation). Blending the basis
  // coefficients first and clamping the blend (cheaper) moved colours
  // where a corner's unclamped spectrum leaves [0, 1]: measured on the
  // CES-99 32³ cube, max ΔE00 4.3 over 10,000 random colours.
  const MomentCube& cube = learned_cube();
  const SpectrumToRgb to_rgb(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const ReflectanceGamut gamut(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const Vec3& white = to_rgb.colorimeter().white();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0, sum = 0;
  size_t n = 0;
  while (n < 1500) {
    const Vec3 rgb = {u(rng), u(rng), u(rng)};
    if (!gamut.contains(rgb)) continue;
    const GridSpectrum s = uplift_on_grid(cube, rgb);
    const double de = ciede2000(xyz_to_lab(to_rgb.rgb_to_xyz(rgb), white), xyz_to_lab(to_rgb.colorimeter().xyz(s), white));
    worst = std::max(worst, de);
    sum += de;
    ++n;
  }
  MESSAGE("learned 3-basis cube, " << n << " random in-gamut sRGB colours under D65: mean ΔE00 " << sum / n
                                   << ", worst " << worst);
  CHECK(sum / n < 0.01);
  CHECK(worst < 0.2);
}

TEST_CASE("learned fill: the reach is chosen by leave-one-out; 0 (the recalculation) where neighbours predict worse") {
  // Two sets, each scored by the selection against the recalculation's
  // own spectrum at each colour (the colour-only 3-moment fit):
  // * spectra that ARE that fit at random colours: the recalculation is
  //   exact there and any share of the neighbours' prediction costs, so
  //   the choice must be 0 (decline);
  // * the 3-basis atlas: the prediction is exact (linear model), so the
  //   more of it the better: the largest candidate reach.
  using namespace moment_fit_detail;
  const RgbSpace& space = rgb_space(RgbSpaceId::SRGB);
  const Illuminant d65 = illuminant("D65");
  const SpectrumToRgb to_rgb(space, d65);
  const SigmoidPointFitter sigmoid_fitter(space, d65, cie1931());
  const FitContext ctx(to_rgb);
  const RecalculationFn recalc = [&](const Vec3& t, const GridSpectrum& prior) {
    return averaged_spectrum({fill_fit(ctx, sigmoid_fitter, t, prior)});
  };
  std::vector<GridSpectrum> smooth;
  std::vector<Vec3> smooth_rgb;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.1, 0.8);
  GridSpectrum grey;
  grey.fill(0.4);
  while (smooth.size() < 24) {
    const Vec3 t = {u(rng), u(rng), u(rng)};
    const GridSpectrum s = recalc(t, grey);
    smooth.push_back(s);
    smooth_rgb.push_back(to_rgb.rgb(s));
  }
  const LearnedPrior declines(to_rgb, smooth, smooth_rgb, {}, cie1931(), recalc);
  const SpectraTable atlas = basis_atlas(kTrain, 35);
  std::vector<GridSpectrum> basis;
  std::vector<Vec3> basis_rgb;
  for (size_t c = 0; c < atlas.names.size(); ++c) {
    basis.push_back(atlas.spectrum(c).on_grid());
    basis_rgb.push_back(to_rgb.rgb(basis.back()));
  }
  const LearnedPrior takes(to_rgb, basis, basis_rgb, {}, cie1931(), recalc);
  MESSAGE("3-moment set: reach " << declines.reach() << " (leave-one-out " << declines.loo_reach_delta_e()
                                 << ", recalculation " << declines.loo_recalc_delta_e() << "); 3-basis atlas: reach "
                                 << takes.reach() << " (" << takes.loo_reach_delta_e() << " against "
                                 << takes.loo_recalc_delta_e() << ")");
  CHECK(declines.declined());
  CHECK(declines.reach() == 0);
  CHECK(declines.predict(smooth_rgb[0]).confidence == 0);
  CHECK(declines.loo_recalc_delta_e() < 0.01);
  CHECK(!takes.declined());
  CHECK(takes.reach() == std::end(kLooReaches)[-1]);
  CHECK(takes.loo_reach_delta_e() < 0.5 * takes.loo_recalc_delta_e());
  // Without the recalculation to score against, the reach stays the fixed one.
  const LearnedPrior fixed(to_rgb, basis, basis_rgb);
  CHECK(fixed.reach() == kDefaultReach);
  CHECK(std::isnan(fixed.loo_recalc_delta_e()));
}
