// glTF animation: channel interpolation against closed forms, and a posed
// scene re-placing its instance, camera and BVH.
#include <doctest/doctest.h>

#include <cmath>

#include "renderer/lights/light_set.h"
#include "renderer/scene/animation.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/ray_tracer.h"
#include "renderer/gltf/loader.h"
#include "common/error.h"
#include "test_support.h"
#include "uplift/illuminant.h"

using namespace prism::render;

namespace {

AnimationChannel channel(AnimationChannel::Path path, AnimationChannel::Interpolation interp,
                         std::vector<float> times, std::vector<float> values) {
  AnimationChannel c;
  c.node = 0;
  c.path = path;
  c.interpolation = interp;
  c.times = std::move(times);
  c.values = std::move(values);
  return c;
}

}  // namespace

TEST_CASE("animation channels interpolate as the glTF spec defines") {
  using P = AnimationChannel::Path;
  using I = AnimationChannel::Interpolation;
  double v[4];
  SUBCASE("LINEAR translation, clamped outside the keys") {
    const auto c = channel(P::Translation, I::Linear, {1, 3}, {0, 0, 0, 2, 4, -6});
    sample_channel(c, 2.5, v);
    CHECK(v[0] == doctest::Approx(1.5));
    CHECK(v[1] == doctest::Approx(3.0));
    CHECK(v[2] == doctest::Approx(-4.5));
    sample_channel(c, 0.0, v);
    CHECK(v[0] == 0);
    sample_channel(c, 9.0, v);
    CHECK(v[0] == doctest::Approx(2));
  }
  SUBCASE("STEP holds the previous key") {
    const auto c = channel(P::Scale, I::Step, {0, 1, 2}, {1, 1, 1, 2, 2, 2, 3, 3, 3});
    sample_channel(c, 1.99, v);
    CHECK(v[0] == 2);
    sample_channel(c, 2.0, v);
    CHECK(v[0] == 3);
  }
  SUBCASE("LINEAR rotation is a slerp on the shorter arc") {
    // 0 and 90 degrees about +Y; the second key written as -q (same rotation).
    const float s = std::sin(float(M_PI) / 4), co = std::cos(float(M_PI) / 4);
    const auto c = channel(P::Rotation, I::Linear, {0, 1}, {0, 0, 0, 1, 0, -s, 0, -co});
    sample_channel(c, 0.5, v);
    CHECK(std::abs(v[1]) == doctest::Approx(std::sin(M_PI / 8)).epsilon(1e-6));
    CHECK(std::abs(v[3]) == doctest::Approx(std::cos(M_PI / 8)).epsilon(1e-6));
    CHECK(v[1] * v[3] > 0);  // 45 degrees, not the long way round (-135)
  }
  SUBCASE("CUBICSPLINE is the Hermite form with the stored tangents") {
    // keys at t = 0 and 2: values 0 and 1, out-tangent of key 0 = 3, in-tangent of key 1 = -1
    // p(s) = (2s³−3s²+1)·0 + td(s³−2s²+s)·3 + (−2s³+3s²)·1 + td(s³−s²)·(−1), td = 2
    const auto c = channel(P::Translation, I::CubicSpline, {0, 2},
                           {9, 9, 9, 0, 0, 0, 3, 3, 3, -1, -1, -1, 1, 1, 1, 9, 9, 9});
    for (double t : {0.3, 1.0, 1.7}) {
      const double s = t / 2, s2 = s * s, s3 = s2 * s;
      const double want = 2 * (s3 - 2 * s2 + s) * 3 + (-2 * s3 + 3 * s2) + 2 * (s3 - s2) * -1;
      sample_channel(c, t, v);
      CHECK(v[0] == doctest::Approx(want));
    }
  }
}

TEST_CASE("a posed scene moves its animated instance (never baked) by the channel's rotation") {
  const std::string path = std::string(PRISM_SOURCE_DIR) + "/tests/data/gltf-conformance/animation_node.gltf";
  Scene scene = load_gltf(path);
  REQUIRE(scene.animations.size() == 1);
  CHECK(find_animation(scene, "spin") == 0);
  CHECK(find_animation(scene, "0") == 0);
  CHECK_THROWS_AS(find_animation(scene, "walk"), prism::Error);
  REQUIRE(scene.instances.size() == 1);
  CHECK(scene.instances[0].animated);
  const AnimationChannel& ch = scene.animations[0].channels[0];
  RayTracer tracer(scene);
  for (double t : {0.0, 0.5, 1.0}) {
    pose_scene(scene, 0, t);
    tracer.update_transforms();
    double q[4];
    sample_channel(ch, t, q);
    // The instance's matrix is the channel's rotation.
    const Mat4 want = Mat4::rotation(q[0], q[1], q[2], q[3]);
    for (int k = 0; k < 16; ++k) CHECK(scene.instances[0].to_world.m[k] == doctest::Approx(want.m[k]).epsilon(1e-9));
  }
}

TEST_CASE("an animated point light and camera move along their lines: the light's irradiance and the camera's rays match the closed forms") {
  // Node 0 places a 1 cd point light, node 1 a perspective camera; one
  // animation moves the light LINEARly from (-1, 1, 0) at t = 0 to (1, 1, 0)
  // at t = 2, and the camera from (0, 0.5, 5) to (0, 0.5, 1) (looking down
  // -z). Posed at t, the light is at (t - 1, 1, 0): at the receiver
  // (0, 0, 0) facing up, E = I cos θ / r² = 1 / r³ with r² = (t - 1)² + 1
  // (times the unit-luminance E(λ), divided out below).
  Scene s;
  s.nodes.resize(2);
  s.roots = {0, 1};
  PunctualLight light;
  light.node = 0;
  s.lights.push_back(light);
  CameraDesc cam;
  cam.node = 1;
  cam.placed = true;
  cam.yfov = 0.7f;
  s.cameras.push_back(cam);
  Animation a;
  a.name = "line";
  a.channels.push_back(channel(AnimationChannel::Path::Translation, AnimationChannel::Interpolation::Linear, {0, 2},
                               {-1, 1, 0, 1, 1, 0}));
  AnimationChannel c = channel(AnimationChannel::Path::Translation, AnimationChannel::Interpolation::Linear, {0, 2},
                               {0, 0.5f, 5, 0, 0.5f, 1});
  c.node = 1;
  a.channels.push_back(c);
  a.start = 0, a.end = 2;
  s.animations.push_back(a);
  prism::test::SmoothUplifter up;
  const prism::Illuminant il = prism::illuminant("D65");
  const prism::EmissionSpectrum emission(il);
  const SpectralContext ctx{&up, &emission};
  for (double t : {0.0, 0.3, 1.0, 1.7, 2.0, 2.5}) {
    pose_scene(s, 0, t);
    const double tc = std::min(t, 2.0);  // after the last key: clamped
    INFO("t = " << t);
    CHECK(s.lights[0].position.x == doctest::Approx(tc - 1).epsilon(1e-6));
    CHECK(s.lights[0].position.y == doctest::Approx(1).epsilon(1e-6));
    CHECK(s.lights[0].position.z == doctest::Approx(0).epsilon(1e-6).scale(1));
    // The light as the renderer samples it after a re-pose (the sequence
    // rebuilds the lights per frame: run_render_sequence).
    const LightSet lights(s, ctx, false, 0, nullptr, false, LightSelection::Bvh);
    const Wavelengths wl = Wavelengths::sample(0.37f);
    Spectral E;
    for (int j = 0; j < kSpectralSamples; ++j) E[j] = emission.at(wl.lambda[j]);
    LightSample ls;
    const Vec3f n{0, 1, 0};
    REQUIRE(lights.sample({0, 0, 0}, n, wl, E, 0.5f, 0.5f, 0.5f, ls));
    const double irradiance = double((ls.Li[0] + ls.Li[1] + ls.Li[2] + ls.Li[3]) / (E[0] + E[1] + E[2] + E[3])) *
                              dot(ls.wi, n) / ls.pdf;
    const double r2 = (tc - 1) * (tc - 1) + 1;
    CHECK(irradiance == doctest::Approx(1 / (r2 * std::sqrt(r2))).epsilon(1e-4));
    // The camera: every ray starts at (0, 0.5, 5 - 2t), the centre one
    // straight down -z, a corner one at the yfov's closed-form angle.
    const Camera camera(s.cameras[0], 64, 64);
    const Ray centre = camera.generate(32, 32), corner = camera.generate(32, 0);
    CHECK(centre.o.x == doctest::Approx(0).scale(1));
    CHECK(centre.o.y == doctest::Approx(0.5).epsilon(1e-6));
    CHECK(centre.o.z == doctest::Approx(5 - 2 * tc).epsilon(1e-6));
    CHECK(corner.o.z == doctest::Approx(5 - 2 * tc).epsilon(1e-6));
    const Vec3f dc = normalize(centre.d), dk = normalize(corner.d);
    CHECK(dc.z == doctest::Approx(-1).epsilon(1e-5));
    CHECK(std::acos(double(dot(dc, dk))) == doctest::Approx(0.35).epsilon(1e-4));  // yfov / 2
  }
}
