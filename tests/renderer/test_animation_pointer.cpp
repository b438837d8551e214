// KHR_animation_pointer and playing every animation (issue 33): an animated
// base colour and an animated sun intensity give the image their closed
// form a(t) I(t) / π (also under --lighting-mode standard), an animated yfov
// its closed form, two animations (camera + light) both move, --animation
// picks a subset, conflicts name the winner, unrendered pointers warn once.
#include <doctest/doctest.h>

#include <cmath>

#include "common/error.h"
#include "gltf_writer.h"
#include "renderer/film/partial_exr.h"
#include "renderer/gltf/loader.h"
#include "renderer/job/render_job.h"
#include "renderer/scene/animation.h"
#include "renderer/scene/animation_pointer.h"
#include "test_render_job.h"
#include "test_support.h"

using namespace prism::render;
using prism::test::GltfWriter;

namespace {

std::string n(int i) { return std::to_string(i); }

// A quad facing +z (Lambertian: specularFactor 0) under a sun travelling
// along −z, seen head-on from (0, 0, 3). Animation "colour" takes the base
// colour from 1 to 0.2 over [0, 1]; animation "light" the sun from 1 to 5 lux
// over [0, 2]; "zoom" yfov from 0.5 to 1 over [0, 1]; the pointer to the
// occlusion strength is one prism does not render.
std::string pointer_gltf() {
  GltfWriter g;
  const int pos = g.floats({-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0}, "VEC3", true);
  const int nrm = g.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
  const int idx = g.uints({0, 1, 2, 0, 2, 3});
  const int t1 = g.floats({0, 1}, "SCALAR", true, 1), t2 = g.floats({0, 2}, "SCALAR", true, 1);
  const int colour = g.floats({1, 1, 1, 1, 0.2f, 0.2f, 0.2f, 1}, "VEC4");
  const int lux = g.floats({1, 5}, "SCALAR"), fov = g.floats({0.5f, 1.0f}, "SCALAR");
  const int offset = g.floats({0, 0, 0.5f, 0.25f}, "VEC2");
  auto ptr = [](const std::string& p) {
    return R"({"path":"pointer","extensions":{"KHR_animation_pointer":{"pointer":")" + p + R"("}}})";
  };
  return g.json(
      R"("scene":0,"scenes":[{"nodes":[0,1,2]}],)"
      R"("extensionsUsed":["KHR_lights_punctual","KHR_materials_specular","KHR_animation_pointer","KHR_texture_transform"],)"
      R"("extensions":{"KHR_lights_punctual":{"lights":[{"type":"directional","intensity":1}]}},)"
      R"("cameras":[{"type":"perspective","perspective":{"yfov":0.5,"aspectRatio":1,"znear":0.01}}],)"
      R"("nodes":[{"mesh":0},{"camera":0,"translation":[0,0,3]},{"extensions":{"KHR_lights_punctual":{"light":0}}}],)"
      R"("materials":[{"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0},)"
      R"("extensions":{"KHR_materials_specular":{"specularFactor":0}}}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":)" + n(pos) + R"(,"NORMAL":)" + n(nrm) +
      R"(},"indices":)" + n(idx) + R"(,"material":0}]}],)"
      R"("animations":[)"
      R"({"name":"colour","samplers":[{"input":)" + n(t1) + R"(,"output":)" + n(colour) + R"(},{"input":)" + n(t1) +
      R"(,"output":)" + n(lux) + R"(},{"input":)" + n(t1) + R"(,"output":)" + n(offset) + R"(}],"channels":[{"sampler":0,"target":)" +
      ptr("/materials/0/pbrMetallicRoughness/baseColorFactor") + R"(},{"sampler":1,"target":)" +
      ptr("/materials/0/occlusionTexture/strength") + R"(},{"sampler":2,"target":)" +
      ptr("/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/offset") + R"(}]},)"
      R"({"name":"light","samplers":[{"input":)" + n(t2) + R"(,"output":)" + n(lux) +
      R"(}],"channels":[{"sampler":0,"target":)" + ptr("/extensions/KHR_lights_punctual/lights/0/intensity") + R"(}]},)"
      R"({"name":"zoom","samplers":[{"input":)" + n(t1) + R"(,"output":)" + n(fov) +
      R"(}],"channels":[{"sampler":0,"target":)" + ptr("/cameras/0/perspective/yfov") + R"(}]}])");
}

// Mean Y over the middle 8x8 pixels of a 16x16 film.
double centre_y(const Film& f) {
  double s = 0;
  for (int y = 4; y < 12; ++y)
    for (int x = 4; x < 12; ++x) s += f.pixel(x, y)[1];
  return s / 64;
}

}  // namespace

TEST_CASE("JSON pointers match the table's patterns and nothing else") {
  int index = -1;
  const int k = match_pointer("/materials/12/pbrMetallicRoughness/baseColorFactor", index);
  REQUIRE(k >= 0);
  CHECK(index == 12);
  CHECK(std::string(pointer_targets()[size_t(k)].pattern) == "/materials/{}/pbrMetallicRoughness/baseColorFactor");
  CHECK(match_pointer("/materials/012/pbrMetallicRoughness/baseColorFactor", index) < 0);  // leading zero
  CHECK(match_pointer("/materials/1/pbrMetallicRoughness/baseColorFactorX", index) < 0);
  CHECK(match_pointer("/materials//pbrMetallicRoughness/baseColorFactor", index) < 0);
  CHECK(match_pointer("/materials/1/occlusionTexture/strength", index) < 0);  // not rendered
  CHECK(match_pointer("/extensions/KHR_lights_punctual/lights/3/spot/outerConeAngle", index) >= 0);
  CHECK(index == 3);
  CHECK(match_pointer("/nodes/0/extensions/KHR_node_visibility/visible", index) >= 0);
}

TEST_CASE("animated pointers: base colour, texture transform, light intensity and yfov take their closed forms") {
  prism::test::TempDir dir("pointer");
  const std::string path = dir.write("pointer.gltf", pointer_gltf());
  Scene s = load_gltf(path);
  REQUIRE(s.animations.size() == 3);
  // The pointer prism does not render: one warning naming it.
  int warned = 0;
  for (const std::string& w : s.warnings) warned += w.find("/materials/0/occlusionTexture/strength") != std::string::npos;
  CHECK(warned == 1);
  CHECK(s.animations[0].channels.size() == 2);
  const std::vector<int> all = choose_animations(s, {});
  CHECK(all == std::vector<int>{0, 1, 2});
  for (double t : {0.0, 0.5, 1.0, 1.5}) {
    pose_scene(s, all, t);
    INFO("t = " << t);
    const double a = 1 - 0.8 * std::min(t, 1.0), I = 1 + 2 * t, fov = 0.5 + 0.5 * std::min(t, 1.0);
    CHECK(s.materials[0].base_color[0] == doctest::Approx(a));
    CHECK(s.materials[0].base_color[3] == 1);
    CHECK(s.lights[0].intensity == doctest::Approx(I));
    CHECK(s.cameras[0].yfov == doctest::Approx(fov));
    const TextureTransform& tt = s.materials[0].base_color_texture.transform;
    CHECK(tt.m[2] == doctest::Approx(0.5 * std::min(t, 1.0)));
    CHECK(tt.m[5] == doctest::Approx(0.25 * std::min(t, 1.0)));
  }
  // The image: a Lambertian quad of albedo a under E = I lux facing it has
  // Y = a I / π (the illuminant's SPD has unit luminance); under
  // --lighting-mode standard the lamp is I / 683 (docs/lighting.md).
  prism::test::SmoothUplifter up;
  for (const char* mode : {"photometric", "standard"}) {
    const double unit = std::string(mode) == "standard" ? 1.0 / 683 : 1.0;
    for (double t : {0.0, 0.5, 1.5}) {
      RenderJob job = prism::test::animation_test_job(path, 16, 16, 64, up, t, (dir.path / "out.exr").string());
      job.lighting_mode = mode;
      job.animations = {"colour", "light"};  // yfov fixed at 0.5: the quad fills the middle
      const double want = (1 - 0.8 * std::min(t, 1.0)) * (1 + 2 * t) * unit / M_PI;
      const double got = centre_y(run_render_job(job).film);
      INFO(mode << " t = " << t << ": Y " << got << ", closed form " << want);
      CHECK(got == doctest::Approx(want).epsilon(0.03));
    }
  }
}

TEST_CASE("an animated yfov frames the quad as its closed form says") {
  // The quad's half height 1 at distance 3 covers tan⁻¹(1/3) / tan(yfov/2)
  // of the image height; the quad emits, the environment is off.
  prism::test::TempDir dir("yfov");
  std::string gltf = pointer_gltf();
  const std::string from = R"("extensions":{"KHR_materials_specular":{"specularFactor":0}}})";
  const size_t at = gltf.find(from);
  REQUIRE(at != std::string::npos);
  gltf.replace(at, from.size(), from.substr(0, from.size() - 1) + R"(,"emissiveFactor":[1,1,1]})");
  const std::string path = dir.write("yfov.gltf", gltf);
  prism::test::SmoothUplifter up;
  for (double t : {0.0, 0.4, 1.0}) {
    RenderJob job = prism::test::animation_test_job(path, 64, 64, 4, up, t, (dir.path / "out.exr").string());
    job.environment = false;
    job.animations = {"zoom"};
    const Film f = run_render_job(job).film;
    int rows = 0;
    for (int y = 0; y < 64; ++y) rows += f.pixel(32, y)[1] > 0.5f;
    const double fov = 0.5 + 0.5 * std::min(t, 1.0);
    const double want = std::min(1.0, (1.0 / 3.0) / std::tan(fov / 2)) * 64;
    INFO("t = " << t << ": " << rows << " rows covered, closed form " << want);
    CHECK(std::abs(rows - want) <= 1.5);
  }
}

namespace {

// Blender's export of two animated objects: "CameraAction" moves the camera
// from x = 0 to 2, "LightAction" the light from y = 0 to 3, over 1 s;
// "Clash" moves the camera to x = -5 (a conflict with CameraAction).
std::string two_actions_gltf() {
  GltfWriter g;
  const int pos = g.floats({-1, -1, 0, 1, -1, 0, 1, 1, 0}, "VEC3", true);
  const int idx = g.uints({0, 1, 2});
  const int t = g.floats({0, 1}, "SCALAR", true, 1);
  const int cam = g.floats({0, 0, 5, 2, 0, 5}, "VEC3"), light = g.floats({0, 0, 2, 0, 3, 2}, "VEC3");
  const int clash = g.floats({0, 0, 5, -5, 0, 5}, "VEC3");
  auto anim = [&](const char* name, int out, int node) {
    return std::string(R"({"name":")") + name + R"(","samplers":[{"input":)" + n(t) + R"(,"output":)" + n(out) +
           R"(}],"channels":[{"sampler":0,"target":{"node":)" + n(node) + R"(,"path":"translation"}}]})";
  };
  return g.json(R"("scene":0,"scenes":[{"nodes":[0,1,2]}],)"
                R"("extensionsUsed":["KHR_lights_punctual"],)"
                R"("extensions":{"KHR_lights_punctual":{"lights":[{"type":"point","intensity":10}]}},)"
                R"("cameras":[{"type":"perspective","perspective":{"yfov":0.8,"znear":0.01}}],)"
                R"("nodes":[{"mesh":0},{"camera":0,"translation":[0,0,5]},{"translation":[0,0,2],"extensions":{"KHR_lights_punctual":{"light":0}}}],)"
                R"("meshes":[{"primitives":[{"attributes":{"POSITION":)" + n(pos) + R"(},"indices":)" + n(idx) + R"(}]}],)"
                R"("animations":[)" + anim("CameraAction", cam, 1) + "," + anim("LightAction", light, 2) + "," +
                anim("Clash", clash, 1) + "]");
}

}  // namespace

TEST_CASE("every animation plays on one timeline; --animation picks a subset; conflicts: the first listed wins") {
  prism::test::TempDir dir("two_actions");
  Scene s = load_gltf(dir.write("two.gltf", two_actions_gltf()));
  REQUIRE(s.animations.size() == 3);
  auto camera_x = [&] { return s.cameras[0].to_world.point({0, 0, 0}).x; };
  // Default: all three; CameraAction (listed before Clash) wins the camera.
  pose_scene(s, choose_animations(s, {}), 0.5);
  CHECK(camera_x() == doctest::Approx(1.0));
  CHECK(s.lights[0].position.y == doctest::Approx(1.5));
  const auto conflicts = animation_conflicts(s, choose_animations(s, {}));
  REQUIRE(conflicts.size() == 1);
  CHECK(conflicts[0].find("'CameraAction'") != std::string::npos);
  CHECK(conflicts[0].find("'Clash'") != std::string::npos);
  CHECK(conflicts[0].find("/nodes/1/translation") != std::string::npos);
  CHECK(conflicts[0].find("0 'CameraAction' (listed first) wins") != std::string::npos);
  // A subset: only the light moves.
  pose_scene(s, choose_animations(s, {"LightAction"}), 1.0);
  CHECK(camera_x() == doctest::Approx(0.0));
  CHECK(s.lights[0].position.y == doctest::Approx(3.0));
  // Listed first wins: Clash before CameraAction.
  pose_scene(s, choose_animations(s, {"Clash", "0"}), 1.0);
  CHECK(camera_x() == doctest::Approx(-5.0));
  CHECK(animation_conflicts(s, choose_animations(s, {"LightAction"})).empty());
  CHECK_THROWS_AS(choose_animations(s, {"Walk"}), prism::Error);
  // Duplicates are dropped, order kept.
  CHECK(choose_animations(s, {"1", "LightAction", "0"}) == std::vector<int>{1, 0});
}

TEST_CASE("a farm frame of every animation: sample ranges merge to the whole frame; another --animation set records other options") {
  prism::test::TempDir dir("two_actions_split");
  prism::test::SmoothUplifter up;
  RenderJob job = prism::test::animation_test_job(dir.write("two.gltf", two_actions_gltf()), 24, 16, 6, up, 0.75,
                                                  (dir.path / "whole.exr").string());
  const Film whole = run_render_job(job).film;
  std::vector<std::string> parts;
  for (auto [a, b] : {std::pair{0, 2}, {2, 6}}) {
    RenderJob part = job;
    part.sample_begin = a, part.sample_end = b;
    part.output = (dir.path / ("part" + std::to_string(a) + ".exr")).string();
    run_render_job(part);
    parts.push_back(part.output);
  }
  CHECK(merge_partials(parts, 2).xyz == whole.xyz);
  // A part that played only the light's animation is another image: its
  // recorded options differ, which `prism merge` refuses (tools/cmd_merge.cpp).
  RenderJob other = job;
  other.animations = {"LightAction"};
  other.sample_begin = 2, other.sample_end = 6;
  other.output = (dir.path / "other.exr").string();
  run_render_job(other);
  const std::string all = read_partial_header(parts[0]).options, light = read_partial_header(other.output).options;
  CHECK(all.find("animation=;") != std::string::npos);
  CHECK(light.find("animation=LightAction;") != std::string::npos);
  CHECK(all != light);
}
