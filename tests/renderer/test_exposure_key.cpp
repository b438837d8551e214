// The preview's exposure key (issue 29): auto-exposure averages the
// subject's pixels (camera rays that hit geometry, Y > 0), so a product on
// a black or hidden background is exposed as on a grey world instead of
// being blown out by the background's ln(δ).
#include <doctest/doctest.h>
#include <stb/stb_image.h>

#include <cmath>

#include "renderer/film/tonemap.h"
#include "renderer/job/render_job.h"
#include "test_support.h"

using namespace prism;
using namespace prism::render;

namespace {

double srgb_to_linear(unsigned char c) {
  const double v = c / 255.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

struct Png {
  int w = 0, h = 0;
  std::vector<unsigned char> px;
};
Png read_png(const std::string& path) {
  Png p;
  int n = 0;
  unsigned char* d = stbi_load(path.c_str(), &p.w, &p.h, &n, 3);
  REQUIRE(d != nullptr);
  p.px.assign(d, d + size_t(p.w) * p.h * 3);
  stbi_image_free(d);
  return p;
}

// Mean display luminance of `img` over the pixels that are not black in `mask`.
double subject_luminance(const Png& mask, const Png& img) {
  double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i + 2 < mask.px.size(); i += 3) {
    if (!mask.px[i] && !mask.px[i + 1] && !mask.px[i + 2]) continue;
    sum += 0.2126 * srgb_to_linear(img.px[i]) + 0.7152 * srgb_to_linear(img.px[i + 1]) + 0.0722 * srgb_to_linear(img.px[i + 2]);
    ++n;
  }
  REQUIRE(n > 0);
  return sum / double(n);
}

}  // namespace

TEST_CASE("exposure key: zero pixels and pixels outside the mask do not count") {
  // Half the pixels Y = 0.5, half black: the key is the lit half's.
  std::vector<float> rgb;
  for (int i = 0; i < 50; ++i) rgb.insert(rgb.end(), {0.5f, 0.5f, 0.5f});
  for (int i = 0; i < 50; ++i) rgb.insert(rgb.end(), {0.0f, 0.0f, 0.0f});
  CHECK(log_average_luminance(rgb) == doctest::Approx(0.5).epsilon(1e-3));
  // A bright background outside the mask does not count either.
  std::vector<float> lit = rgb;
  for (size_t i = 150; i < 300; ++i) lit[i] = 4.0f;
  std::vector<unsigned char> mask(100, 0);
  for (int i = 0; i < 50; ++i) mask[size_t(i)] = 1;
  CHECK(log_average_luminance(lit, mask) == doctest::Approx(0.5).epsilon(1e-3));
  // A mask with nothing lit in it: the whole image's key.
  std::vector<unsigned char> empty(100, 0);
  empty[99] = 1;
  CHECK(log_average_luminance(rgb, empty) == doctest::Approx(0.5).epsilon(1e-3));
  // All black: unscaled.
  CHECK(log_average_luminance(std::vector<float>(30, 0.0f)) == 1.0);
}

TEST_CASE("exposure key: a sphere on a hidden environment is exposed as on the grey world (within 0.5 stop)") {
  test::TempDir dir("exposure_key");
  test::SmoothUplifter up;
  RenderJob job;
  job.scene_path = dir.write("sphere.gltf", test::gltf_json(test::uv_sphere(1, 48, 24),
                                                            R"({"pbrMetallicRoughness":{"baseColorFactor":[0.6,0.5,0.4,1],"metallicFactor":0,"roughnessFactor":0.5}})"));
  job.settings.width = 64, job.settings.height = 36;  // 16:9, so the sphere leaves a background
  job.settings.spp = 8;
  job.settings.max_depth = 3;
  job.settings.threads = 2;
  job.uplifter_override = &up;
  job.output = (dir.path / "grey.exr").string();
  run_render_job(job);
  RenderJob hidden = job;
  hidden.env_hidden = true;
  hidden.output = (dir.path / "hidden.exr").string();
  run_render_job(hidden);
  const Png grey = read_png((dir.path / "grey.png").string()), black = read_png((dir.path / "hidden.png").string());
  const double stops = std::log2(subject_luminance(black, black) / subject_luminance(black, grey));
  INFO("hidden - grey: " << stops << " stops");
  CHECK(std::abs(stops) < 0.5);
}
