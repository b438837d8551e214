// Issue 32, the film/job-level colour options: the AgX and Khronos PBR
// Neutral preview curves against their published reference values, the
// --output-space matrices (an ACEScg EXR round-trips to the sRGB one), and
// --white-balance ILLUMINANT (a white patch under FL11 comes out neutral).
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfFrameBuffer.h>
#include <ImfStringAttribute.h>
#include <doctest/doctest.h>

#include <stb_image.h>

#include <cmath>
#include <filesystem>

#include "renderer/film/ocio_view.h"
#include "renderer/film/output_space.h"
#include "renderer/film/tonemap.h"
#include "renderer/film/tonemap_agx.h"
#include "renderer/film/tonemap_pbr_neutral.h"
#include "renderer/job/render_job.h"
#include "common/error.h"
#include "test_support.h"
#include "uplift/illuminant.h"
#include "uplift/rgb_space.h"

using namespace prism;
using namespace prism::render;

namespace {

// R, G, B of an EXR as float (Imf::Rgba would round to half).
std::vector<float> read_rgb(const std::string& path, int& w, int& h) {
  Imf::InputFile f(path.c_str());
  const auto dw = f.header().dataWindow();
  w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
  std::vector<float> rgb(size_t(w) * size_t(h) * 3);
  Imf::FrameBuffer fb;
  for (int k = 0; k < 3; ++k)
    fb.insert(std::string(1, "RGB"[k]), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgb.data() + k), 3 * sizeof(float),
                                                   3 * sizeof(float) * size_t(w)));
  f.setFrameBuffer(fb);
  f.readPixels(dw.min.y, dw.max.y);
  return rgb;
}

std::string exr_string(const std::string& path, const char* key) {
  Imf::InputFile f(path.c_str());
  const auto* a = f.header().findTypedAttribute<Imf::StringAttribute>(key);
  return a ? a->value() : "";
}

// A white (base colour 1) quad facing the camera under the uniform
// environment of the illuminant.
RenderJob white_patch_job(const test::TempDir& dir, const test::SmoothUplifter& up) {
  RenderJob job;
  job.scene_path = dir.write(
      "white.gltf",
      test::gltf_json(test::quad(1), R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"roughnessFactor":1}})"));
  job.look_from_set = job.look_at_set = true;
  job.look_from = {0, 3, 0}, job.look_at = {0, 0, 0}, job.up = {0, 0, -1};
  job.yfov = 0.3f;
  job.settings.width = 8, job.settings.height = 8, job.settings.spp = 8;
  job.settings.max_depth = 1;
  job.settings.threads = 2;
  job.uplifter_override = &up;
  job.png = false;
  return job;
}

}  // namespace

TEST_CASE("Khronos PBR Neutral maps the specification's reference values") {
  // Values of the specification's formulas (KhronosGroup/ToneMapping,
  // PBR_Neutral) evaluated in double: below the compression start only the
  // black offset (x − 6.25x² under 0.08, else 0.04) is subtracted; above,
  // the peak follows 1 − d²/(peak + d − 0.76) and the colour desaturates.
  struct Case {
    float in[3], out[3];
  } cases[] = {
      {{0.18f, 0.18f, 0.18f}, {0.14f, 0.14f, 0.14f}},
      {{0.05f, 0.05f, 0.05f}, {0.015625f, 0.015625f, 0.015625f}},
      {{0.5f, 0.2f, 0.1f}, {0.46f, 0.16f, 0.06f}},
      {{1, 1, 1}, {0.8690909f, 0.8690909f, 0.8690909f}},
      {{1, 0.5f, 0.2f}, {0.8690909f, 0.4225289f, 0.1545917f}},
      {{4, 2, 1}, {0.9832558f, 0.6399514f, 0.4682992f}},
      {{100, 100, 100}, {0.9994208f, 0.9994208f, 0.9994208f}},
      {{0, 0, 0}, {0, 0, 0}},
  };
  for (const Case& c : cases) {
    float out[3];
    pbr_neutral_display(c.in, out);
    for (int k = 0; k < 3; ++k) CHECK(out[k] == doctest::Approx(c.out[k]).epsilon(2e-6));
  }
  // Continuous where compression starts (peak 0.76 after the offset).
  float a[3], b[3];
  const float below[3] = {0.7999f, 0.3f, 0.3f}, above[3] = {0.8001f, 0.3f, 0.3f};
  pbr_neutral_display(below, a);
  pbr_neutral_display(above, b);
  CHECK(std::abs(a[0] - b[0]) < 1e-3f);
}

TEST_CASE("AgX: the sigmoid is Blender's (published constants), middle grey stays 0.18, 16.5 stops span black to white") {
  // The Blender-matching closed form (allenwp/AgX-GLSL-Shaders, from
  // EaryChow/AgX_LUT_Gen) writes the sigmoid with fitted constants:
  //   y = y_pivot + 2.4 (x − x_pivot) / (1 + c |b + a x|^1.5)^(1/1.5)
  // with (a, b) = (−58.3373…, 35.3560…) below the pivot and (46.1411…,
  // −27.9643…) above. prism derives its scales from the curve's parameters;
  // both must agree.
  const double xp = 0.60606060606060606061, yp = 0.48943708957387834110, c = 0.019613086908021587964;
  auto published = [&](double x) {
    const double a = x < xp ? -58.33732197712189689 : 46.1410501578363761;
    const double b = x < xp ? 35.355952713407210237 : -27.96427282293113701;
    return yp + 2.4 * (x - xp) / std::pow(1.0 + c * std::pow(std::abs(b + a * x), 1.5), 1.0 / 1.5);
  };
  for (int i = 0; i <= 100; ++i) {
    const double x = i / 100.0;
    CHECK(agx_sigmoid(x) == doctest::Approx(published(x)).epsilon(1e-9));
  }
  CHECK(std::abs(agx_sigmoid(0.0)) < 1e-9);
  CHECK(agx_sigmoid(1.0) == doctest::Approx(1.0).epsilon(1e-9));
  // Greys stay grey; 0.18 maps to 0.18 (display-linear, sRGB code 118).
  float out[3];
  const float grey[3] = {0.18f, 0.18f, 0.18f};
  agx_display(grey, out);
  for (float v : out) CHECK(v == doctest::Approx(0.18f).epsilon(1e-4));
  const float top[3] = {0.18f * 90.5097f, 0.18f * 90.5097f, 0.18f * 90.5097f};  // 6.5 stops up
  agx_display(top, out);
  for (float v : out) CHECK(v == doctest::Approx(1.0f).epsilon(1e-4));
  const float bottom[3] = {0.18f / 1024, 0.18f / 1024, 0.18f / 1024};  // 10 stops down
  agx_display(bottom, out);
  for (float v : out) CHECK(v < 1e-6f);
  // A saturated highlight goes towards white (the inset), not to a clipped primary.
  const float red[3] = {40, 0, 0};
  agx_display(red, out);
  CHECK(out[1] > 0.3f);
  CHECK(out[0] > out[1]);
  CHECK(parse_tone_curve("agx") == ToneCurve::Agx);
  CHECK(parse_tone_curve("pbr-neutral") == ToneCurve::PbrNeutral);
  CHECK_THROWS_AS(parse_tone_curve("filmic"), Error);
}

TEST_CASE("--output-space: matrices from primaries; an ACEScg EXR round-trips to the sRGB one") {
  // The derived sRGB matrix is the uplift library's.
  const OutputSpace& srgb = output_space("srgb");
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      CHECK(srgb.rgb_to_xyz[size_t(r)][size_t(k)] == doctest::Approx(rgb_space(RgbSpaceId::SRGB).rgb_to_xyz[size_t(r)][size_t(k)]));
  // ACEScg (AP1): the published AP1 → XYZ matrix (S-2014-004).
  const OutputSpace& ap1 = output_space("ACEScg");
  CHECK(ap1.rgb_to_xyz[0][0] == doctest::Approx(0.6624541811).epsilon(1e-6));
  CHECK(ap1.rgb_to_xyz[1][1] == doctest::Approx(0.6740817658).epsilon(1e-6));
  CHECK(ap1.rgb_to_xyz[2][2] == doctest::Approx(1.0103391003).epsilon(1e-6));
  CHECK_THROWS_AS(output_space("prophoto"), Error);

  test::TempDir dir("outspace");
  test::SmoothUplifter up;
  RenderJob job = white_patch_job(dir, up);
  job.scene_path = dir.write("sphere.gltf", test::gltf_json(test::uv_sphere(1, 32, 16),
                                                          R"({"pbrMetallicRoughness":{"baseColorFactor":[0.8,0.3,0.1,1]}})"));
  job.look_from = {0, 0, 4}, job.up = {0, 1, 0}, job.yfov = 0.7f;
  job.settings.width = 16, job.settings.height = 12;
  job.output = (dir.path / "srgb.exr").string();
  run_render_job(job);
  job.output_space = "acescg";
  job.output = (dir.path / "acescg.exr").string();
  run_render_job(job);
  CHECK(exr_string(job.output, "prism:output_space") == "acescg");
  int w = 0, h = 0;
  const std::vector<float> a = read_rgb((dir.path / "srgb.exr").string(), w, h), b = read_rgb(job.output, w, h);
  // ACEScg → XYZ (D60) → Bradford to D65 → sRGB.
  using prism::operator*;
  const Mat3 back = srgb.xyz_to_rgb * bradford(ap1.white_xyz(), d65_white_xyz()) * ap1.rgb_to_xyz;
  double worst = 0, peak = 0;
  for (size_t i = 0; i < a.size(); i += 3) {
    const Vec3 v = back * Vec3{b[i], b[i + 1], b[i + 2]};
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, std::abs(v[size_t(k)] - a[i + size_t(k)]));
      peak = std::max(peak, double(std::abs(a[i + size_t(k)])));
    }
  }
  INFO("worst " << worst << " of peak " << peak);
  CHECK(peak > 0.05);
  CHECK(worst <= 4e-7 * std::max(1.0, peak));  // float rounding of two 3x3 products
}

TEST_CASE("--white-balance FL11 makes a white patch under FL11 neutral; the header records it") {
  // The film of a white diffuser under FL11 (what the render converges to:
  // XYZ = FL11's white, Y = 1), written the way prism render writes it.
  test::TempDir dir("wb");
  RenderJob job;
  job.illuminant = "FL11";
  job.settings.width = 4, job.settings.height = 2;
  job.png = false;
  Film film(4, 2);
  const Vec3 fl11 = Colorimeter(illuminant("FL11")).white();
  for (size_t i = 0; i < film.xyz.size(); ++i) film.xyz[i] = float(fl11[i % 3]);
  job.output = (dir.path / "raw.exr").string();
  write_film_outputs(job, film, 1);
  job.white_balance = true;
  job.white_balance_from = "FL11";
  job.output = (dir.path / "wb.exr").string();
  write_film_outputs(job, film, 1);
  int w = 0, h = 0;
  const std::vector<float> raw = read_rgb((dir.path / "raw.exr").string(), w, h), wb = read_rgb(job.output, w, h);
  INFO("raw " << raw[0] << " " << raw[1] << " " << raw[2] << ", balanced " << wb[0] << " " << wb[1] << " " << wb[2]);
  // Unbalanced, FL11's white is far from neutral in sRGB; balanced, (1, 1, 1)
  // to float rounding.
  CHECK(std::abs(raw[0] - raw[2]) > 0.1f);
  for (int k = 0; k < 3; ++k) CHECK(wb[size_t(k)] == doctest::Approx(1.0f).epsilon(1e-5));
  CHECK(exr_string(job.output, "prism:white_balance") == "FL11 -> srgb white (Bradford)");
  CHECK(exr_string(job.output, "prism:illuminant") == "FL11");
  CHECK(exr_string((dir.path / "raw.exr").string(), "prism:white_balance").empty());
  // Into ACEScg the balanced white is (1, 1, 1) too (adapted to the ACES white).
  job.output_space = "acescg";
  job.output = (dir.path / "wb-acescg.exr").string();
  write_film_outputs(job, film, 1);
  const std::vector<float> ap1 = read_rgb(job.output, w, h);
  for (int k = 0; k < 3; ++k) CHECK(ap1[size_t(k)] == doctest::Approx(1.0f).epsilon(1e-5));
  // Balancing from another illuminant leaves a cast.
  job.output_space.clear();
  job.white_balance_from = "A";
  job.output = (dir.path / "a.exr").string();
  write_film_outputs(job, film, 1);
  const std::vector<float> a = read_rgb(job.output, w, h);
  CHECK(std::abs(a[0] - a[2]) > 0.1f);
}

namespace {

std::vector<unsigned char> read_png(const std::string& path) {
  int w = 0, h = 0, n = 0;
  unsigned char* p = stbi_load(path.c_str(), &w, &h, &n, 3);
  REQUIRE(p);
  std::vector<unsigned char> v(p, p + size_t(w) * size_t(h) * 3);
  stbi_image_free(p);
  return v;
}

int max_code_difference(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  int d = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max(d, std::abs(int(a[i]) - int(b[i])));
  return a.size() == b.size() ? d : 256;
}

// The preview of a small sphere through --ocio-config, and with --tonemap clip.
struct OcioCase {
  test::TempDir dir{"ocio"};
  test::SmoothUplifter up;
  RenderJob job;
  OcioCase() {
    job.scene_path = dir.write("sphere.gltf", test::gltf_json(test::uv_sphere(1, 32, 16),
                                                            R"({"pbrMetallicRoughness":{"baseColorFactor":[0.8,0.3,0.1,1]}})"));
    job.settings.width = 24, job.settings.height = 16, job.settings.spp = 4;
    job.settings.threads = 2;
    job.uplifter_override = &up;
    job.exposure = 1;  // some pixels above 1: the clip must agree too
    job.output = (dir.path / "clip.exr").string();
    run_render_job(job);
  }
  std::vector<unsigned char> through(const std::string& config, const std::string& view) {
    RenderJob j = job;
    j.ocio_config = config, j.ocio_view = view;
    j.output = (dir.path / ("ocio-" + view + ".exr")).string();
    run_render_job(j);
    return read_png((dir.path / ("ocio-" + view + ".png")).string());
  }
  std::vector<unsigned char> clip() { return read_png((dir.path / "clip.png").string()); }
};

}  // namespace

TEST_CASE("--ocio-config: the shipped tiny config's Standard view is prism's clip + sRGB preview") {
  OcioCase c;
  const std::string config = std::string(PRISM_SOURCE_DIR) + "/tests/data/ocio/tiny.ocio";
  CHECK(max_code_difference(c.through(config, "Standard"), c.clip()) <= 1);
  // Raw is linear: another image (the comparison can fail).
  CHECK(max_code_difference(c.through(config, "Raw"), c.clip()) > 20);
  CHECK_THROWS_WITH_AS(OcioView(config, "sRGB", "Filmic"), doctest::Contains("has no view 'Filmic'"), Error);
  CHECK_THROWS_WITH_AS(OcioView(config, "P3", ""), doctest::Contains("no display 'P3'"), Error);
}

TEST_CASE("--ocio-config: Blender's own config (Standard as prism's sRGB preview; Filmic another image)") {
  // Blender's datafiles (Debian's blender-data; CI installs blender): the
  // test fails, not skips, without them.
  std::string config;
  for (const char* p : {"/usr/share/blender/datafiles/colormanagement/config.ocio"})
    if (std::filesystem::exists(p)) config = p;
  if (config.empty())
    for (const auto& e : std::filesystem::directory_iterator("/usr/share/blender", std::filesystem::directory_options::skip_permission_denied))
      if (std::filesystem::exists(e.path() / "datafiles/colormanagement/config.ocio"))
        config = (e.path() / "datafiles/colormanagement/config.ocio").string();
  REQUIRE_MESSAGE(!config.empty(), "Blender's config.ocio is not installed (/usr/share/blender/*/datafiles/colormanagement)");
  OcioCase c;
  CHECK(OcioView(config, "sRGB", "Standard").input_role() == "aces_interchange");
  CHECK(max_code_difference(c.through(config, "Standard"), c.clip()) <= 2);
  CHECK(max_code_difference(c.through(config, "Filmic"), c.clip()) > 10);
}
