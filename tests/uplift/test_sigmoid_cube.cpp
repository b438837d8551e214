#include <doctest/doctest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <cstring>

#include "common/error.h"
#include "uplift/gamut.h"
#include "uplift/lattice.h"
#include "uplift/sigmoid_fit.h"
#include "object_colour_solid.h"

using namespace prism;

namespace {
const SigmoidCube& cube16() {
  static const SigmoidCube c = [] {
    SigmoidFitOptions o;
    o.res = 16;
    return fit_sigmoid_cube(o);
  }();
  return c;
}
}  // namespace

TEST_CASE("every lattice point of a 16^3 sRGB sigmoid cube round-trips within ΔE00 0.01") {
  const SigmoidCube& cube = cube16();
  const SigmoidPointFitter fitter(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const Lattice lattice{16};
  double worst = 0;
  for (size_t i = 0; i < lattice.size(); ++i) {
    const float* c = cube.coefficients(i);
    const double cd[3] = {c[0], c[1], c[2]};
    worst = std::max(worst, fitter.delta_e(lattice.rgb(i), cd));
  }
  MESSAGE("worst lattice round trip ΔE00: " << worst);
  CHECK(worst <= 0.01);
}

TEST_CASE("greys are exactly flat and every lookup stays inside [0, 1]") {
  SigmoidCube cube = cube16();
  const float lambda[4] = {380.0f, 480.5f, 600.25f, 829.0f};
  for (Interpolation mode : {Interpolation::Coefficients, Interpolation::Spectra}) {
    cube.set_interpolation(mode);
    for (float v : {0.0f, 0.01f, 0.18f, 0.5f, 0.77f, 1.0f}) {
      const float rgb[3] = {v, v, v};
      float out[4];
      cube.reflectance(rgb, lambda, out);
      for (float o : out) CHECK(o == v);
    }
    for (float r = -0.5f; r <= 1.5f; r += 0.13f)
      for (float g = -0.2f; g <= 1.2f; g += 0.17f)
        for (float b = 0.0f; b <= 1.0f; b += 0.19f) {
          const float rgb[3] = {r, g, b};
          float out[4];
          cube.reflectance(rgb, lambda, out);
          for (float o : out) {
            CHECK(o >= 0.0f);
            CHECK(o <= 1.0f);
          }
        }
    const float nan_rgb[3] = {std::nanf(""), 0.5f, 0.2f};
    float out[4];
    cube.reflectance(nan_rgb, lambda, out);
    for (float o : out) CHECK(std::isfinite(o));
  }
}

TEST_CASE("the same cube bytes from 1 and 2 threads") {
  SigmoidFitOptions o;
  o.res = 8;
  o.space = RgbSpaceId::WRGB;
  std::string one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = fit_sigmoid_cube(o).encode();
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = fit_sigmoid_cube(o).encode();
  }
  CHECK(one == two);
}

TEST_CASE("the wRGB cube maps exactly the lattice points outside the object-colour solid; the sRGB cube has none") {
  // The reference count is object_colour_solid.h's (a box-constrained least
  // squares and its dual certificate), not gamut.cpp's facet slabs: the
  // fitter must map every point that solver proves outside and none it
  // proves inside, per point (through ReflectanceGamut::contains, which the
  // fitter asks) and in total.
  SigmoidFitStats s1, s2;
  SigmoidFitOptions o;
  o.res = 9;
  fit_sigmoid_cube(o, &s1);
  o.space = RgbSpaceId::WRGB;
  fit_sigmoid_cube(o, &s2);
  size_t outside[2] = {0, 0}, undecided[2] = {0, 0};
  for (int sp = 0; sp < 2; ++sp) {
    const RgbSpace& space = rgb_space(sp == 0 ? RgbSpaceId::SRGB : RgbSpaceId::WRGB);
    const Illuminant il = illuminant(sp == 0 ? "D65" : "D50");
    const test::ObjectColourSolid solid(SpectrumToRgb(space, il));
    const ReflectanceGamut g(space, il);
    const Lattice lattice{9};
    for (size_t i = 0; i < lattice.size(); ++i) {
      const Vec3 rgb = lattice.rgb(i);
      const test::ObjectColourSolid::Side side = solid.side(rgb);
      outside[sp] += side == test::ObjectColourSolid::Side::Outside;
      undecided[sp] += side == test::ObjectColourSolid::Side::Undecided;
      if (side == test::ObjectColourSolid::Side::Undecided)
        MESSAGE("undecided: ", std::string(space.name), " (", rgb[0], ", ", rgb[1], ", ", rgb[2], "), contains ", g.contains(rgb));
      if (side != test::ObjectColourSolid::Side::Undecided)
        CHECK_MESSAGE(g.contains(rgb) == (side == test::ObjectColourSolid::Side::Inside), space.name, " (", rgb[0], ", ", rgb[1],
                      ", ", rgb[2], ")");
    }
  }
  MESSAGE("gamut-mapped: sRGB " << s1.gamut_mapped << ", wRGB " << s2.gamut_mapped << " of " << s2.points
                                << "; outside by the least squares: sRGB " << outside[0] << " (+" << undecided[0]
                                << " undecided), wRGB " << outside[1] << " (+" << undecided[1] << " undecided)");
  CHECK(s1.gamut_mapped >= outside[0]);
  CHECK(s1.gamut_mapped <= outside[0] + undecided[0]);
  CHECK(s2.gamut_mapped >= outside[1]);
  CHECK(s2.gamut_mapped <= outside[1] + undecided[1]);
  CHECK(outside[1] > 0);
  // Undecided (measured): black and white, vertices of the solid, in both
  // spaces; in wRGB also (0, 0, 0.125) and (1, 1, 0.875), within 1e-5 of
  // its surface. So the wRGB count is pinned to 254-258 (the fitter: 256).
  CHECK(undecided[0] <= 2);
  CHECK(undecided[1] <= 4);
  const ReflectanceGamut g(rgb_space(RgbSpaceId::WRGB), illuminant("D50"));
  const Vec3 m = g.map_into({0.0, 1.0, 0.0}, 4);
  CHECK(g.contains(m));
  CHECK(m[1] > m[0]);  // hue kept: still green
}

TEST_CASE("malformed cube files are rejected, each with its own message") {
  const std::string good = cube16().encode();
  auto error_of = [](const std::string& bytes) {
    try {
      SigmoidCube::decode(bytes, "c.cube");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error_of(good).empty());
  CHECK(error_of("") == "c.cube: not a prism cube file (bad magic)");
  CHECK(error_of("PRISM") == "c.cube: truncated: shorter than the 8-byte magic");
  CHECK(error_of("<html><body>not a cube</body></html>") == "c.cube: not a prism cube file (bad magic)");
  CHECK(error_of(good.substr(0, good.size() / 2)).find("c.cube: truncated: payload of") == 0);
  CHECK(error_of(good.substr(0, good.size() - 3)) == "c.cube: truncated: the checksum is missing");
  std::string corrupt = good;
  corrupt[corrupt.size() / 2] ^= 0x20;
  CHECK(error_of(corrupt) == "c.cube: checksum mismatch: the file is corrupted");
  std::string version = good;
  version[8] = 9;
  CHECK(error_of(version) == "c.cube: cube format version 9, this build reads versions 2..4");
  std::string res = good;
  const uint32_t huge = 100000;
  std::memcpy(&res[16], &huge, 4);
  CHECK(error_of(res) == "c.cube: resolution 100000 outside 2..256");
  std::string model = good;
  model[12] = 2;  // claims moment: the checksum no longer matches, caught first
  CHECK(error_of(model) == "c.cube: checksum mismatch: the file is corrupted");
  CubeHeader h = cube16().header();
  h.model = CubeModel::Moment;
  CHECK(error_of(encode_cube(h, "")) == "c.cube: is a moment cube, expected a sigmoid cube");
  h.model = CubeModel::Sigmoid;
  CHECK(error_of(encode_cube(h, "abc")).find("c.cube: sigmoid payload of 3 bytes") == 0);
}
