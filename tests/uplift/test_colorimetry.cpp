#include <doctest/doctest.h>

#include <cmath>
#include <sstream>

#include "uplift/builtin_data.h"
#include "uplift/colorimetry.h"
#include "common/error.h"
#include "uplift/rgb_space.h"
#include "uplift/spectra_csv.h"

using namespace prism;

TEST_CASE("CIEDE2000 matches every Sharma-Wu-Dalal pair to 1e-4") {
  const std::string* text = builtin::find_file("ciede2000_sharma2005_pairs.csv");
  REQUIRE(text != nullptr);
  std::istringstream in(*text);
  std::string line;
  int pairs = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'L') continue;
    double v[7];
    char comma;
    std::istringstream row(line);
    row >> v[0];
    for (int i = 1; i < 7; ++i) row >> comma >> v[i];
    const double de = ciede2000({v[0], v[1], v[2]}, {v[3], v[4], v[5]});
    CHECK(std::abs(de - v[6]) < 1e-4);
    // CIEDE2000 is symmetric in its arguments.
    CHECK(std::abs(ciede2000({v[3], v[4], v[5]}, {v[0], v[1], v[2]}) - v[6]) < 1e-4);
    ++pairs;
  }
  CHECK(pairs == 33);  // every data row of the file
}

TEST_CASE("the perfect white has Y = 1 and Lab (100, 0, 0) under every built-in illuminant") {
  GridSpectrum white;
  white.fill(1.0);
  for (const std::string& name : builtin_illuminant_names()) {
    CAPTURE(name);
    const Colorimeter cm(illuminant(name));
    const Vec3 xyz = cm.xyz(white);
    CHECK(xyz[1] == doctest::Approx(1.0).epsilon(1e-12));
    const Vec3 lab = xyz_to_lab(xyz, cm.white());
    CHECK(std::abs(lab[0] - 100.0) < 1e-9);
    CHECK(std::abs(lab[1]) < 1e-9);
    CHECK(std::abs(lab[2]) < 1e-9);
  }
}

TEST_CASE("illuminant names are case-insensitive; unknown names are rejected") {
  CHECK(illuminant("d65").name == "D65");
  CHECK(illuminant("fl11").name == "FL11");
  CHECK(illuminant("led-b1").name == "LED-B1");
  CHECK(illuminant("Hp2").name == "HP2");
  CHECK_THROWS_WITH_AS(illuminant("D66"), doctest::Contains("unknown illuminant 'D66'"), Error);
  CHECK(table1_illuminant_names().size() == 24);
}

TEST_CASE("sRGB matrix matches IEC 61966-2-1 to 1e-4") {
  const Mat3 published = {{{0.4124, 0.3576, 0.1805}, {0.2126, 0.7152, 0.0722},
                           {0.0193, 0.1192, 0.9505}}};
  const RgbSpace& s = rgb_space(RgbSpaceId::SRGB);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) CHECK(std::abs(s.rgb_to_xyz[r][c] - published[r][c]) < 1e-4);
}

TEST_CASE("both RGB spaces round-trip XYZ -> RGB -> XYZ to 1e-12") {
  for (RgbSpaceId id : {RgbSpaceId::SRGB, RgbSpaceId::WRGB}) {
    const RgbSpace& s = rgb_space(id);
    for (Vec3 xyz : {Vec3{0.2, 0.3, 0.4}, Vec3{0.95, 1.0, 1.09}, Vec3{0.01, 0.002, 0.5}}) {
      const Vec3 back = s.rgb_to_xyz * (s.xyz_to_rgb * xyz);
      for (int k = 0; k < 3; ++k) CHECK(std::abs(back[k] - xyz[k]) < 1e-12);
    }
    // The white maps to (1, 1, 1).
    const Vec3 w = s.xyz_to_rgb * s.white_xyz();
    for (int k = 0; k < 3; ++k) CHECK(std::abs(w[k] - 1.0) < 1e-12);
  }
}

TEST_CASE("transfer functions invert each other") {
  for (RgbSpaceId id : {RgbSpaceId::SRGB, RgbSpaceId::WRGB}) {
    const RgbSpace& s = rgb_space(id);
    for (double v : {0.0, 0.001, 0.04, 0.2, 0.5, 0.9, 1.0})
      CHECK(s.decode(s.encode(v)) == doctest::Approx(v).epsilon(1e-12));
  }
  CHECK(rgb_space(RgbSpaceId::SRGB).decode(0.5) == doctest::Approx(0.21404114).epsilon(1e-7));
  CHECK(rgb_space(RgbSpaceId::WRGB).decode(0.5) == doctest::Approx(std::pow(0.5, 563.0 / 256.0)));
}

TEST_CASE("a flat spectrum maps to equal RGB under any illuminant (Bradford to the space white)") {
  GridSpectrum g;
  g.fill(0.37);
  for (const char* il : {"D65", "A", "FL11", "HP2", "D50"})
    for (RgbSpaceId id : {RgbSpaceId::SRGB, RgbSpaceId::WRGB}) {
      const Vec3 rgb = SpectrumToRgb(rgb_space(id), illuminant(il)).rgb(g);
      for (int k = 0; k < 3; ++k) CHECK(std::abs(rgb[k] - 0.37) < 1e-12);
    }
}

TEST_CASE("Bradford maps the source white to the destination white") {
  const Vec3 a = xyY_to_xyz({0.44757, 0.40745, 1.0}), d65 = xyY_to_xyz({0.3127, 0.3290, 1.0});
  const Vec3 w = bradford(a, d65) * a;
  for (int k = 0; k < 3; ++k) CHECK(std::abs(w[k] - d65[k]) < 1e-12);
}
