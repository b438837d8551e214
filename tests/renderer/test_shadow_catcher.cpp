// Issue 32, the shadow catcher: a sphere's shadow on --ground under a
// directional light against its closed form (the ellipse of area
// π r² / cos θ, fully dark inside, clear outside), the catcher's own light
// never in the image, and the glTF extras flag.
#include <doctest/doctest.h>

#include <cmath>

#include "renderer/gltf/loader.h"
#include "renderer/job/render_job.h"
#include "test_support.h"

using namespace prism;
using namespace prism::render;

TEST_CASE("shadow catcher: a sphere's shadow under a directional light has the closed-form ellipse") {
  test::TempDir dir("catcher");
  test::SmoothUplifter up;
  // A sphere of radius r = 0.5 centred 2 m above the ground; a directional
  // light travelling along (sin θ, −cos θ, 0), θ = 45° (the node's
  // rotation turns −Z onto it). The shadow is an ellipse centred at
  // x = 2 tan θ = 2 with semi-axes r / cos θ (along x) and r.
  const std::string nodes =
      R"([{"mesh":0,"translation":[0,2,0],"children":[1]},)"
      R"({"rotation":[-0.5,-0.5,0,0.70710678],"extensions":{"KHR_lights_punctual":{"light":0}}}])";
  const std::string extra =
      R"("extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":{"lights":[{"type":"directional","intensity":3}]}})";
  RenderJob job;
  job.scene_path = dir.write("s.gltf", test::gltf_json(test::uv_sphere(0.5f, 96, 48),
                                                     R"({"pbrMetallicRoughness":{"baseColorFactor":[0.7,0.7,0.7,1]}})",
                                                     extra, nodes));
  job.ground = true;
  job.ground_height = 0;
  // Straight down from 60 m onto x = 2: the ground plane is 60 m away at
  // every pixel, 6 m across the image.
  job.look_from_set = job.look_at_set = true;
  job.look_from = {2, 60, 0}, job.look_at = {2, 0, 0}, job.up = {0, 0, -1};
  job.yfov = 2 * std::atan(0.05f);
  job.settings.width = job.settings.height = 96;
  job.settings.spp = 16;
  job.settings.max_depth = 2;
  job.settings.threads = 2;
  job.uplifter_override = &up;
  job.png = false;
  const RenderOutcome out = run_render_job(job);
  const Film& f = out.film;
  REQUIRE(f.alpha.size() == 96 * 96);
  const double px = 6.0 / 96;  // metres per pixel on the ground
  // The sphere's own image lies left of x = 0.6 m (column 25); sum the
  // shadow right of x = 1 m.
  double area = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 32; x < 96; ++x) area += f.alpha[size_t(y) * 96 + size_t(x)] * px * px;
  const double expected = M_PI * 0.25 / std::cos(M_PI / 4);
  INFO("shadow area " << area << " m², closed form " << expected);
  CHECK(area == doctest::Approx(expected).epsilon(0.02));
  CHECK(f.alpha[48 * 96 + 48] == 1.0f);  // the ellipse's centre: no light at all
  CHECK(f.alpha[48 * 96 + 90] == 0.0f);  // beyond it: the catcher is clear
  CHECK(f.alpha[10 * 96 + 10] == 0.0f);
  CHECK(f.alpha[48 * 96 + 16] == 1.0f);  // the sphere itself covers its pixels
  // The catcher shows no light of its own (RGB premultiplied: 0 where only it is seen).
  CHECK(f.xyz[3 * (48 * 96 + 90) + 1] == 0.0f);
  CHECK(f.xyz[3 * (48 * 96 + 48) + 1] == 0.0f);
  CHECK(f.xyz[3 * (48 * 96 + 16) + 1] > 0.0f);
}

TEST_CASE("shadow catcher: the material extras flag prism:shadow_catcher") {
  test::TempDir dir("catcher_extras");
  const std::string path = dir.write(
      "q.gltf", test::gltf_json(test::quad(1), R"({"extras":{"prism:shadow_catcher":true}})"));
  const Scene s = load_gltf(path, {});
  REQUIRE(s.materials.size() == 1);
  CHECK(s.materials[0].shadow_catcher);
  const std::string node = dir.write(
      "n.gltf", test::gltf_json(test::quad(1), R"({"name":"plain"})", "", R"([{"mesh":0,"extras":{"prism:shadow_catcher":true}}])"));
  CHECK(load_gltf(node, {}).materials[0].shadow_catcher);
  const std::string plain = dir.write("p.gltf", test::gltf_json(test::quad(1), R"({"name":"plain"})"));
  CHECK_FALSE(load_gltf(plain, {}).materials[0].shadow_catcher);
}
