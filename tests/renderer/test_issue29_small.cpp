// Smaller items of issue 29: the contact sheet's row labels fit, and an
// HDRI's ringing around zero (every Blender studio light) is no warning.
#include <doctest/doctest.h>
#include <stb/stb_image.h>

#include "renderer/film/image_io.h"
#include "renderer/job/compare_sheet.h"
#include "renderer/lights/environment_map.h"
#include "test_support.h"

using namespace prism;
using namespace prism::render;

TEST_CASE("contact sheet: the row label column is as wide as its longest label") {
  test::TempDir dir("sheet_labels");
  const int w = 8, h = 8;
  std::vector<std::vector<SheetCell>> rows = {{{std::vector<unsigned char>(w * h * 3, 128), "moment"}}};
  auto width_of = [&](const std::string& label) {
    const std::string path = (dir.path / "sheet.png").string();
    write_sheet_png(path, w, h, rows, {label}, "t", 3);
    int pw = 0, ph = 0, n = 0;
    REQUIRE(stbi_info(path.c_str(), &pw, &ph, &n));
    return pw;
  };
  const int short_label = width_of("D65");
  const int long_label = width_of("cornell_box_light.csv");
  // 21 glyphs of stb_easy_font at scale 2: ~230 px against ~90; the
  // old fixed 90 px column cut it to "cornell_".
  CHECK(long_label - short_label >= 100);
}

TEST_CASE("environment map: tiny negative texels are noise (no warning), large ones a defect") {
  test::TempDir dir("env_negative");
  const int w = 16, h = 8;
  std::vector<float> rgb(size_t(w) * h * 3, 0.5f);
  rgb[3] = -0.003f;  // -0.6% of the mean: ringing, as in Blender's studio lights
  const std::string ringing = (dir.path / "ringing.exr").string();
  write_exr(ringing, w, h, rgb, srgb_chromaticities(), false);
  std::vector<std::string> warnings;
  const EnvironmentImage a = read_environment_image(ringing, warnings);
  CHECK(warnings.empty());
  CHECK(a.rgb[3] == 0.0f);
  rgb[3] = -0.3f;  // -60% of the mean: not noise
  const std::string broken = (dir.path / "broken.exr").string();
  write_exr(broken, w, h, rgb, srgb_chromaticities(), false);
  const EnvironmentImage b = read_environment_image(broken, warnings);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("1 non-finite or negative texel components") != std::string::npos);
  CHECK(b.rgb[3] == 0.0f);
}
