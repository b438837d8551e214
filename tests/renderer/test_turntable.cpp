// Issue 32, turntables: the orbit turns the camera about the axis through
// the scene's bounds centre, and every frame of a --turntable sequence
// (one load) equals the single render of that orbit angle bit for bit
// (what a farm task, --turntable-frame, renders).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "renderer/job/render_job.h"
#include "renderer/scene/camera.h"
#include "test_support.h"

using namespace prism;
using namespace prism::render;

TEST_CASE("orbit_camera turns the camera about the axis through the centre") {
  const CameraDesc c = look_at_camera({0, 1, 5}, {0, 1, 0}, {0, 1, 0}, 0.5f);
  const Camera half(orbit_camera(c, {0, 1, 0}, {0, 1, 0}, float(M_PI)), 8, 8);
  CHECK(half.origin().x == doctest::Approx(0).epsilon(1e-5));
  CHECK(half.origin().y == doctest::Approx(1));
  CHECK(half.origin().z == doctest::Approx(-5));
  CHECK(half.forward().z == doctest::Approx(1));  // still looking at the centre
  const Camera quarter(orbit_camera(c, {0, 1, 0}, {0, 1, 0}, float(M_PI / 2)), 8, 8);
  CHECK(quarter.origin().x == doctest::Approx(5));  // counter-clockwise seen from +y
  CHECK(quarter.forward().x == doctest::Approx(-1));
}

TEST_CASE("a --turntable sequence: each frame equals the single render of its angle") {
  test::TempDir dir("turntable");
  test::SmoothUplifter up;
  RenderJob job;
  // An off-centre box of spheres is not rotation-symmetric: frames differ.
  job.scene_path = dir.write("s.gltf", test::gltf_json(test::uv_sphere(1, 24, 12),
                                                     R"({"pbrMetallicRoughness":{"baseColorFactor":[0.7,0.4,0.2,1]}})", "",
                                                     R"([{"mesh":0,"scale":[1.5,0.6,0.8]}])"));
  job.settings.width = 24, job.settings.height = 16, job.settings.spp = 3;
  job.settings.threads = 2;
  job.uplifter_override = &up;
  job.png = false;
  std::vector<FrameRequest> frames;
  for (int f = 0; f < 3; ++f)
    frames.push_back({NAN, (dir.path / ("t." + std::to_string(f) + ".exr")).string(), float(2 * M_PI * f / 3)});
  std::vector<Film> films;
  run_render_sequence(job, frames, [&](size_t, const RenderOutcome& out) { films.push_back(out.film); });
  REQUIRE(films.size() == 3);
  for (int f = 0; f < 3; ++f) {
    RenderJob one = job;
    one.orbit = frames[size_t(f)].orbit;
    one.output = (dir.path / "one.exr").string();
    const Film single = run_render_job(one).film;
    CHECK(std::memcmp(single.xyz.data(), films[size_t(f)].xyz.data(), single.xyz.size() * sizeof(float)) == 0);
  }
  CHECK(std::memcmp(films[0].xyz.data(), films[1].xyz.data(), films[0].xyz.size() * sizeof(float)) != 0);
}
