// Issue 32, film alpha (--transparent): coverage is 1 on an object and 0 on
// the background, a glass sphere in front of the background has the alpha
// its transmittance gives, the EXR holds premultiplied RGBA and the PNG
// RGBA, and alpha is an exact sum like XYZ: split renders merge to it bit
// for bit.
#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "renderer/film/partial_exr.h"
#include "renderer/job/render_job.h"
#include "test_support.h"

using namespace prism;
using namespace prism::render;

namespace {

RenderJob sphere_job(const test::TempDir& dir, const test::SmoothUplifter& up, const std::string& material,
                     const std::string& extra = "") {
  RenderJob job;
  job.scene_path = dir.write("sphere.gltf", test::gltf_json(test::uv_sphere(1, 64, 32), material, extra));
  job.look_from_set = job.look_at_set = true;
  job.look_from = {0, 0, 5}, job.look_at = {0, 0, 0};
  job.yfov = 0.6f;
  job.settings.width = 32, job.settings.height = 32;
  job.settings.spp = 16;
  job.settings.max_depth = 8;
  job.settings.threads = 2;
  job.uplifter_override = &up;
  job.transparent = true;
  job.png = false;
  return job;
}

double mean_alpha(const Film& f, int x0, int y0, int x1, int y1) {
  double a = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) a += f.alpha[size_t(y) * size_t(f.width) + size_t(x)];
  return a / double((x1 - x0) * (y1 - y0));
}

}  // namespace

TEST_CASE("--transparent: alpha 1 on an opaque object, 0 on the background; RGBA EXR and PNG") {
  test::TempDir dir("alpha");
  test::SmoothUplifter up;
  RenderJob job = sphere_job(dir, up, R"({"pbrMetallicRoughness":{"baseColorFactor":[0.7,0.7,0.7,1],"metallicFactor":0}})");
  job.output = (dir.path / "a.exr").string();
  job.png = true;
  const RenderOutcome out = run_render_job(job);
  REQUIRE(out.film.alpha.size() == 32 * 32);
  CHECK(mean_alpha(out.film, 12, 12, 20, 20) == 1.0);  // inside the sphere's disk
  CHECK(out.film.alpha[0] == 0.0f);                    // the corners see the background
  CHECK(out.film.alpha[32 * 32 - 1] == 0.0f);
  CHECK(out.film.xyz[0] == 0.0f);  // and nothing of it: premultiplied, the environment unseen
  CHECK(out.film.xyz[3 * (16 * 32 + 16) + 1] > 0.05f);  // yet it lights the sphere
  Imf::InputFile f(job.output.c_str());
  CHECK(f.header().channels().findChannel("A") != nullptr);
  std::ifstream png((dir.path / "a.png").string(), std::ios::binary);
  char head[26] = {};
  png.read(head, 26);
  CHECK(head[25] == 6);  // colour type RGBA
  // Without --transparent, no alpha and the environment is seen.
  job.transparent = false;
  job.output = (dir.path / "b.exr").string();
  const RenderOutcome opaque = run_render_job(job);
  CHECK(opaque.film.alpha.empty());
  CHECK(opaque.film.xyz[1] > 0.5f);
}

TEST_CASE("--transparent: a glass sphere in front of the background has the alpha of its transmittance") {
  test::TempDir dir("alpha_glass");
  test::SmoothUplifter up;
  RenderJob job = sphere_job(
      dir, up,
      R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"roughnessFactor":0},)"
      R"("extensions":{"KHR_materials_transmission":{"transmissionFactor":1},"KHR_materials_volume":{"thicknessFactor":1},)"
      R"("KHR_materials_ior":{"ior":1.5}}})",
      R"("extensionsUsed":["KHR_materials_transmission","KHR_materials_volume","KHR_materials_ior"])");
  job.yfov = 0.2f;  // the central pixels see the sphere within ~6° of normal incidence
  job.settings.spp = 128;
  const RenderOutcome out = run_render_job(job);
  // Straight through the centre: two interfaces at normal incidence, each
  // transmitting 1 − ((n − 1)/(n + 1))² = 0.96; paths that reflect inside
  // are not see-through. Alpha = 1 − 0.96² = 0.0784.
  const double a = mean_alpha(out.film, 12, 12, 20, 20);
  INFO("alpha at the centre " << a);
  CHECK(a == doctest::Approx(0.0784).epsilon(0.12));
  CHECK(a > 0.06);
  CHECK(a < 0.1);
}

TEST_CASE("--transparent: alpha is an exact sum, split renders merge to it bit for bit") {
  test::TempDir dir("alpha_split");
  test::SmoothUplifter up;
  RenderJob job = sphere_job(dir, up, R"({"pbrMetallicRoughness":{"baseColorFactor":[0.7,0.7,0.7,1],"metallicFactor":0}})");
  job.settings.spp = 9;
  job.output = (dir.path / "whole.exr").string();
  const RenderOutcome whole = run_render_job(job);
  std::vector<std::string> parts;
  for (auto [a, b] : {std::pair{0, 4}, {4, 9}}) {
    RenderJob part = job;
    part.sample_begin = a, part.sample_end = b;
    part.output = (dir.path / ("part" + std::to_string(a) + ".exr")).string();
    run_render_job(part);
    parts.push_back(part.output);
  }
  const Film merged = merge_partials(parts, 2);
  REQUIRE(merged.alpha.size() == whole.film.alpha.size());
  CHECK(std::memcmp(merged.alpha.data(), whole.film.alpha.data(), merged.alpha.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(merged.xyz.data(), whole.film.xyz.data(), merged.xyz.size() * sizeof(float)) == 0);
  // Alpha is not all ones or zeros at the silhouette: the check can fail.
  bool partial = false;
  for (float v : whole.film.alpha) partial |= v > 0 && v < 1;
  CHECK(partial);
}
