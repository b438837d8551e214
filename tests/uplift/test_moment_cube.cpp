#include <doctest/doctest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>

#include "uplift/builtin_cubes.h"
#include "uplift/builtin_data.h"
#include "uplift/colorimetry.h"
#include "common/error.h"
#include "uplift/evaluation.h"
#include "uplift/gamut.h"
#include "uplift/illuminant.h"
#include "uplift/rgb_space.h"
#include "uplift/lattice.h"
#include "uplift/moment_fit.h"
#include "object_colour_solid.h"

using namespace prism;

namespace {

SpectraTable colorchecker() {
  return parse_spectra_csv(*builtin::find_file("reflectances/colorchecker_n_ohta.csv"), "cc.csv",
                           SpectrumKind::Reflectance);
}

const MomentCube& colorchecker_seeded_cube() {
  static const MomentCube c = [] {
    MomentFitOptions o;
    o.res = 16;
    o.constraints = colorchecker();
    return fit_moment_cube(o);
  }();
  return c;
}

}  // namespace

TEST_CASE("a cube with no constraints reproduces its RGB under the fitting illuminant and stays in [0, 1]") {
  MomentFitOptions o;
  o.res = 8;
  MomentFitReport rep;
  const MomentCube cube = fit_moment_cube(o, &rep);
  const SpectrumToRgb to_rgb(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const Lattice lattice{8};
  std::vector<double> de;
  for (size_t i = 0; i < lattice.size(); ++i) {
    const Vec3 rgb = lattice.rgb(i);
    const GridSpectrum s = uplift_on_grid(cube, rgb);
    for (double v : s) {
      CHECK(v >= 0.0);
      CHECK(v <= 1.0);
    }
    const Vec3& w = to_rgb.colorimeter().white();
    de.push_back(ciede2000(xyz_to_lab(to_rgb.rgb_to_xyz(rgb), w), xyz_to_lab(to_rgb.colorimeter().xyz(s), w)));
  }
  std::sort(de.begin(), de.end());
  MESSAGE("unconstrained 8^3: median lattice ΔE00 " << de[de.size() / 2] << ", 95th "
                                                    << de[de.size() * 95 / 100] << ", max " << de.back());
  CHECK(de.back() <= 0.01);
}

TEST_CASE("seeded ColorChecker constraints come back as their spectra (built-in 32^3 cube)") {
  const std::string_view* bytes = builtin_cube("builtin-moment-srgb");
  REQUIRE(bytes != nullptr);
  const MomentCube cube = MomentCube::decode(std::string(*bytes), "builtin-moment-srgb");
  const SpectraTable t = colorchecker();
  const SpectrumToRgb to_rgb(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const Colorimeter fl11(illuminant("FL11"));
  int seeded = 0, within_fl11 = 0, within_sample = 0;
  double worst_sample = 0;
  for (size_t c = 0; c < t.names.size(); ++c) {
    if (cube.constraint_status()[c] != ConstraintStatus::Seeded) continue;
    ++seeded;
    GridSpectrum s = t.spectrum(c).on_grid();
    const GridSpectrum up = uplift_on_grid(cube, to_rgb.rgb(s));
    double worst = 0;
    for (int i = 20; i <= 420; i += 5) worst = std::max(worst, std::abs(up[i] - s[i]));
    worst_sample = std::max(worst_sample, worst);
    within_sample += worst <= 0.02;
    within_fl11 += ciede2000(xyz_to_lab(fl11.xyz(s), fl11.white()), xyz_to_lab(fl11.xyz(up), fl11.white())) <= 0.1;
  }
  MESSAGE(seeded << " seeded; " << within_sample << " within 0.02 per 5 nm sample (worst " << worst_sample
                 << "); " << within_fl11 << " within FL11 ΔE00 0.1");
  CHECK(seeded == 23);  // cyan lies outside the sRGB cube
  CHECK(within_sample == 23);
  CHECK(within_fl11 == 23);
}

TEST_CASE("lookups are continuous across voxel faces") {
  // Across faces between unseeded voxels the corners' averaged spectra are
  // shared; at the faces of a seeded voxel the seed blend weight is 0, so
  // the seeded side sees the same averages (uplift/MOMENT_CUBE.md). Both
  // cubes: every interior face of the 16^3 lattice, ε = 1e-5 either side.
  MomentFitOptions o;
  o.res = 16;
  static const MomentCube unconstrained = fit_moment_cube(o);
  for (const MomentCube* cube_ptr : {&unconstrained, &colorchecker_seeded_cube()}) {
  const MomentCube& cube = *cube_ptr;
  const float lambda[4] = {420, 510, 580, 650};
  double worst = 0;
  for (int face = 1; face < 15; ++face) {
    const float x = face / 15.0f;
    for (float u = 0.03f; u < 1.0f; u += 0.07f)
      for (float v = 0.05f; v < 1.0f; v += 0.09f)
        for (int axis = 0; axis < 3; ++axis) {
          float a[3] = {u, v, u * v}, b[3];
          a[axis] = x - 1e-5f;
          std::memcpy(b, a, sizeof a);
          b[axis] = x + 1e-5f;
          float oa[4], ob[4];
          cube.reflectance(a, lambda, oa);
          cube.reflectance(b, lambda, ob);
          for (int i = 0; i < 4; ++i) worst = std::max(worst, double(std::abs(oa[i] - ob[i])));
        }
  }
  MESSAGE("worst jump across a face, " << std::string(cube_ptr == &unconstrained ? "unconstrained" : "ColorChecker-seeded")
                                        << " 16^3: " << worst);
  CHECK(worst < 1e-3);
  }
}

TEST_CASE("moment cube files round-trip and reject damage") {
  const MomentCube& cube = colorchecker_seeded_cube();
  const std::string bytes = cube.encode();
  const MomentCube back = MomentCube::decode(bytes, "m.cube");
  CHECK(back.encode() == bytes);
  CHECK(back.constraint_names() == cube.constraint_names());
  CHECK_THROWS_WITH_AS(MomentCube::decode(bytes.substr(0, 100), "m.cube"), doctest::Contains("truncated"), Error);
  std::string bad = bytes;
  bad[bad.size() / 3] ^= 1;
  CHECK_THROWS_WITH_AS(MomentCube::decode(bad, "m.cube"), "m.cube: checksum mismatch: the file is corrupted", Error);
  CubeHeader h = cube.header();
  ByteWriter w;
  w.u32(0);   // no constraints
  w.u8(0);    // uniform
  w.u8(0);    // no octree depth
  w.u32(0);   // no refined voxels
  w.u8(0);    // no learned basis (format 4)
  w.u64(uint64_t(1) << 40);  // an enormous representation count
  CHECK_THROWS_WITH_AS(MomentCube::decode(encode_cube(h, w.str()), "m.cube"),
                       doctest::Contains("more than the file holds"), Error);
  h.model = CubeModel::Sigmoid;
  CHECK_THROWS_WITH_AS(MomentCube::decode(encode_cube(h, ""), "m.cube"),
                       "m.cube: is a sigmoid cube, expected a moment cube", Error);
}

TEST_CASE("the wRGB moment cube gamut-maps out-of-gamut points to the paper's node clipping, computed here") {
  // Every lattice point outside the object-colour solid: its uplift is in
  // [0, 1] and has the colour Algorithm 1 of the paper (Sec. 3.6.1) gives
  // it: the segment from the cube centre to the request bisected depth =
  // ceil(log2(res − 1)) times, the last point inside kept. Here the
  // bisection is run on object_colour_solid.h's membership (a least squares
  // on the box, not gamut.cpp's slabs), and the uplift must reproduce that
  // point's CIELAB (under D50, the fitting illuminant) within ΔE00 1 and,
  // where it has a hue (chroma > 5), its hue within 1 degree (measured: 0.43
  // and 0.31; the moments of a mapped point are recalculated, not fitted to
  // a 0.1 constraint). The hue change
  // from the request itself is the clipping's, reported (measured: mean
  // 1.7, worst 18.7 degrees, the wRGB red primary (1, 0, 0) -> (0.81, 0.19,
  // 0.19), CIELAB hue 36.6 -> 17.9).
  MomentFitOptions o;
  o.res = 8;
  o.space = RgbSpaceId::WRGB;
  MomentFitReport rep;
  const MomentCube cube = fit_moment_cube(o, &rep);
  const RgbSpace& space = rgb_space(RgbSpaceId::WRGB);
  const Illuminant d50 = illuminant("D50");
  const ReflectanceGamut gamut(space, d50);
  const SpectrumToRgb to_rgb(space, d50);
  const test::ObjectColourSolid solid(to_rgb);
  const Vec3& white = to_rgb.colorimeter().white();
  const Lattice lattice{8};
  const int depth = int(std::ceil(std::log2(8.0 - 1)));
  using Side = test::ObjectColourSolid::Side;
  size_t outside = 0, undecided = 0;
  double worst_hue = 0, sum_hue = 0, worst_de = 0, worst_dh = 0;
  size_t hued = 0;
  bool in_range = true;
  for (size_t i = 0; i < lattice.size(); ++i) {
    const Vec3 rgb = lattice.rgb(i);
    if (gamut.contains(rgb)) continue;
    ++outside;
    const GridSpectrum s = uplift_on_grid(cube, rgb);
    for (double v : s) in_range = in_range && v >= 0.0 && v <= 1.0;
    // Algorithm 1 on the independent membership.
    Vec3 inner{0.5, 0.5, 0.5}, outer = rgb, mapped = inner;
    bool decided = solid.side(rgb) == Side::Outside;
    for (int d = 0; d <= depth && decided; ++d) {
      const Vec3 mid{(inner[0] + outer[0]) / 2, (inner[1] + outer[1]) / 2, (inner[2] + outer[2]) / 2};
      const Side side = solid.side(mid);
      decided = side != Side::Undecided;
      if (d < depth)
        (side == Side::Inside ? inner : outer) = mid;
      else
        mapped = side == Side::Inside ? mid : inner;
    }
    if (!decided) {
      ++undecided;
      continue;
    }
    const Vec3 want = xyz_to_lab(to_rgb.rgb_to_xyz(mapped), white);
    const Vec3 got = xyz_to_lab(to_rgb.colorimeter().xyz(s), white);
    const double de = ciede2000(want, got);
    worst_de = std::max(worst_de, de);
    CHECK_MESSAGE(de <= 1.0, "(", rgb[0], ", ", rgb[1], ", ", rgb[2], ") mapped to (", mapped[0], ", ", mapped[1], ", ", mapped[2],
                  "): dE00 ", de);
    const Vec3 asked = xyz_to_lab(to_rgb.rgb_to_xyz(rgb), white);
    auto hue_diff = [](const Vec3& x, const Vec3& y) {
      const double dh = std::abs(std::atan2(x[2], x[1]) - std::atan2(y[2], y[1])) * 180 / M_PI;
      return std::min(dh, 360 - dh);
    };
    if (std::hypot(want[1], want[2]) > 5) {
      const double dh = hue_diff(want, got);
      worst_dh = std::max(worst_dh, dh);
      CHECK_MESSAGE(dh <= 1.0, "(", rgb[0], ", ", rgb[1], ", ", rgb[2], "): hue ", dh, " degrees from the clipped point's");
    }
    if (std::hypot(asked[1], asked[2]) < 5) continue;
    const double dh = hue_diff(asked, got);
    worst_hue = std::max(worst_hue, dh);
    sum_hue += dh;
    ++hued;
  }
  MESSAGE("wRGB 8^3: " << rep.gamut_mapped << " of " << rep.points << " gamut-mapped; against the clipped point: worst dE00 "
                       << worst_de << ", worst hue " << worst_dh << " degrees (" << undecided
                       << " left undecided); hue from the request: worst " << worst_hue << ", mean "
                       << sum_hue / std::max<size_t>(hued, 1) << " degrees over " << hued << " points with chroma > 5");
  CHECK(rep.gamut_mapped == outside);
  CHECK(outside > 0);
  CHECK(undecided * 20 <= outside);
  CHECK(in_range);
}

TEST_CASE("a seeded constraint must own the voxel of its RGB") {
  CubeHeader h;
  h.model = CubeModel::Moment;
  h.space = RgbSpaceId::SRGB;
  h.res = 2;
  h.max_delta_e = 0.1;
  h.illuminant = "D65";
  const std::vector<double> m = {0.5, 0.0, 0.0};
  const std::vector<double> a = prepare_lagrange(m.data(), 3);
  // Corners carry no constraint id, yet the constraint claims to be seeded.
  MomentCube::Builder b(h, {"patch"}, {ConstraintStatus::Seeded});
  for (int p = 0; p < 8; ++p) {
    b.add(kNoConstraint, m, a);
    b.end_point();
  }
  const float rgb[3] = {0.5f, 0.5f, 0.5f};
  b.add_seed(0, rgb, m, a);
  CHECK_THROWS_WITH_AS(b.finish(), "the fitted cube: seeded constraint 'patch' does not own the cell of its RGB",
                       Error);
}

TEST_CASE("the seed blend returns a constraint's stored representation at its RGB") {
  const MomentCube& cube = colorchecker_seeded_cube();
  const SpectraTable t = colorchecker();
  const float lambda[4] = {405, 487, 556, 693};
  float cosp[4];
  cos_phase4(lambda, cosp);
  double worst = 0;
  for (size_t c = 0; c < t.names.size(); ++c) {
    const SeedRep* s = cube.seed(c);
    if (!s) continue;
    float got[4], own[4];
    cube.reflectance(s->rgb, lambda, got);
    evaluate_lagrange4_cos(cube.seed_lagrange(*s), s->count, cosp, own);
    for (int i = 0; i < 4; ++i) worst = std::max(worst, double(std::abs(got[i] - own[i])));
  }
  MESSAGE("worst difference to the stored representation: " << worst);
  CHECK(worst < 1e-5);
}

TEST_CASE("a seeded moment cube is the same bytes from 1 and 2 threads") {
  MomentFitOptions o;
  o.res = 8;
  o.constraints = colorchecker();
  std::string one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = fit_moment_cube(o).encode();
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = fit_moment_cube(o).encode();
  }
  CHECK(one == two);
}
