// Light transport: white furnace, an analytic Lambertian plane (both under
// a smooth, a spiky and a narrow-band illuminant: the wavelengths are drawn
// from the illuminant, base/wavelength_distribution.h), and bitwise
// determinism across thread counts.
#include <doctest/doctest.h>

#include "renderer/base/wavelength_sequence.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/ray_tracer.h"
#include "renderer/gltf/loader.h"
#include "renderer/integrator/path_integrator.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/lights/light_set.h"
#include "renderer/shading/material.h"
#include <regex>

#include "test_support.h"
#include "uplift/colorimetry.h"
#include "uplift/illuminant.h"

using namespace prism;
using namespace prism::render;

namespace {

struct Rig {
  Scene scene;
  test::SmoothUplifter up;
  Illuminant il;
  EmissionSpectrum emission;
  std::unique_ptr<RayTracer> tracer;
  std::unique_ptr<LightSet> lights;
  std::unique_ptr<PathIntegrator> integrator;
  Rig(const std::string& path, bool env, int depth, const std::string& illuminant_name = "D65")
      : il(illuminant(illuminant_name)), emission(il) {
    scene = load_gltf(path);
    tracer = std::make_unique<RayTracer>(scene);
    const SpectralContext ctx{&up, &emission};
    lights = std::make_unique<LightSet>(scene, ctx, env, 1.0f);
    integrator = std::make_unique<PathIntegrator>(scene, *tracer, *lights, ctx, depth);
  }
};

const std::string kWhiteLambert =
    R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"roughnessFactor":1},)"
    R"("extensions":{"KHR_materials_specular":{"specularFactor":0}}})";

// The illuminants the transport cases run under: daylight, incandescent
// (smooth, red-heavy), a tri-band fluorescent (spikes) and a blue-pumped LED.
const char* const kIlluminants[] = {"D65", "A", "FL11", "LED-B1"};

}  // namespace

TEST_CASE("white furnace: a white diffuse sphere vanishes in a uniform environment") {
  test::TempDir dir("furnace");
  const std::string path = dir.write("furnace.gltf", test::gltf_json(test::uv_sphere(1, 256, 128), kWhiteLambert));
  for (const char* il : kIlluminants) {
  INFO("illuminant " << il);
  Rig rig(path, true, 5, il);
  RenderSettings s;
  s.width = s.height = 24;
  s.spp = 64;
  const Camera cam(frame_bounds(rig.scene.bounds, 1.0f), s.width, s.height);
  // Every sample at every wavelength equals the environment radiance.
  int hits = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x)
      for (int k = 0; k < 4; ++k) {
        PixelSampler sampler(1, uint64_t(y * s.width + x), uint32_t(k));
        const float ul = sampler.next();
        const Wavelengths wl = rig.integrator->multi().wavelengths().sample(ul);
        const Ray ray = cam.generate(float(x) + 0.5f, float(y) + 0.5f);
        Hit h;
        hits += rig.tracer->intersect(ray, h);
        uint64_t rays = 0;
        const Spectral L = rig.integrator->radiance(ray, wl, sampler, rays);
        for (int j = 0; j < kSpectralSamples; ++j)
          REQUIRE(L[j] == doctest::Approx(rig.emission.at(wl.lambda[j])).epsilon(0.01));
      }
  CHECK(hits > s.width * s.height / 4);
  // And the rendered image equals, pixel by pixel, the environment seen
  // through the same wavelength samples.
  RenderStats stats;
  const Film film = render_image(*rig.integrator, cam, s, stats);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      Vec3 ref{0, 0, 0};
      for (int k = 0; k < s.spp; ++k) {
        const uint64_t pixel = uint64_t(y) * uint64_t(s.width) + uint64_t(x);
        PixelSampler sampler(s.seed, pixel, uint32_t(k));
        sampler.start_dimension(0);
        sampler.next(), sampler.next();
        // camera_sample's wavelengths: stratified over the pixel's samples
        // (base/wavelength_sequence.h), the hero lane from the third number.
        const Wavelengths wl = rig.integrator->multi().wavelengths().sample(
            stratified_wavelength_u(wavelength_scramble(s.seed, pixel), uint32_t(k), sampler.next()));
        Spectral E;
        for (int j = 0; j < kSpectralSamples; ++j) E[j] = rig.emission.at(wl.lambda[j]);
        const Vec3 xyz = xyz_of_sample(E, wl);
        for (int c = 0; c < 3; ++c) ref[c] += xyz[c] / s.spp;
      }
      INFO("pixel " << x << "," << y);
      for (int c = 0; c < 3; ++c) REQUIRE(film.pixel(x, y)[c] == doctest::Approx(ref[c]).epsilon(0.01));
    }
  // The image's mean is the illuminant's white: the wavelength estimator
  // (light-driven pdf) is unbiased under this illuminant.
  Vec3 white{0, 0, 0}, mean{0, 0, 0};
  const Observer& o = cie1931();
  for (int i = 0; i < kGridCount; ++i) {
    const double e = rig.emission.at(float(grid_lambda(i)));
    white[0] += e * o.x[size_t(i)], white[1] += e * o.y[size_t(i)], white[2] += e * o.z[size_t(i)];
  }
  for (size_t i = 0; i < film.xyz.size(); ++i) mean[i % 3] += film.xyz[i] / double(s.width * s.height);
  for (int c = 0; c < 3; ++c) CHECK(mean[c] == doctest::Approx(white[c]).epsilon(0.01));
  }
}

TEST_CASE("a Lambertian plane under a directional light has the analytic radiance") {
  test::TempDir dir("plane");
  const float albedo = 0.5f, lux = 3.0f, theta = 0.5f;  // light 0.5 rad from the normal
  // The light points along -Z of its node: rotate -Z into (−sinθ, −cosθ, 0)·(-1)…
  // i.e. towards the plane from above.
  const float ang = -(float(M_PI) / 2 - theta);  // about +Z: -Z -> direction in the xy plane
  (void)ang;
  // Build the rotation quaternion taking (0,0,-1) to d = (sinθ, -cosθ, 0).
  const Vec3f from{0, 0, -1}, to{std::sin(theta), -std::cos(theta), 0};
  const Vec3f axis = normalize(cross(from, to));
  const float half = 0.5f * std::acos(dot(from, to));
  char nodes[512];
  std::snprintf(nodes, sizeof nodes,
                R"([{"mesh":0},{"rotation":[%.9f,%.9f,%.9f,%.9f],"extensions":{"KHR_lights_punctual":{"light":0}}}])",
                axis.x * std::sin(half), axis.y * std::sin(half), axis.z * std::sin(half), std::cos(half));
  std::string json = test::gltf_json(
      test::quad(10),
      R"({"pbrMetallicRoughness":{"baseColorFactor":[0.5,0.5,0.5,1],"metallicFactor":0,"roughnessFactor":1},)"
      R"("extensions":{"KHR_materials_specular":{"specularFactor":0}}})",
      R"("extensionsUsed":["KHR_lights_punctual","KHR_materials_specular"],"extensions":{"KHR_lights_punctual":{"lights":[{"type":"directional","intensity":3.0}]}})",
      nodes);
  json = std::regex_replace(json, std::regex(R"("scenes":\[\{"nodes":\[0\]\}\])"), R"("scenes":[{"nodes":[0,1]}])");
  const std::string path = dir.write("plane.gltf", json);
  for (const char* il : kIlluminants) {
  INFO("illuminant " << il);
  Rig rig(path, false, 5, il);
  REQUIRE(rig.scene.lights.size() == 1);
  CHECK(rig.scene.lights[0].direction.y == doctest::Approx(-std::cos(theta)).epsilon(1e-4));
  CameraDesc cd;
  cd.projection = Projection::Orthographic;
  cd.ymag = 2;
  cd.to_world = Mat4::translation(0, 5, 0) * Mat4::rotation(-std::sin(M_PI / 4), 0, 0, std::cos(M_PI / 4));
  const Camera cam(cd, 8, 8);
  for (int k = 0; k < 64; ++k) {
    PixelSampler sampler(3, uint64_t(k), 0);
    const Wavelengths wl = rig.integrator->multi().wavelengths().sample(sampler.next());
    const Ray ray = cam.generate(0.5f + float(k % 8), 0.5f + float(k / 8));
    uint64_t rays = 0;
    const Spectral L = rig.integrator->radiance(ray, wl, sampler, rays);
    for (int j = 0; j < kSpectralSamples; ++j) {
      const float expected = albedo / kPi * lux * std::cos(theta) * rig.emission.at(wl.lambda[j]);
      REQUIRE(L[j] == doctest::Approx(expected).epsilon(0.01));
    }
  }
  }
}

TEST_CASE("same seed gives a bitwise identical image with 1 and 2 threads") {
  const std::string path = std::string(PRISM_SOURCE_DIR) + "/tests/data/models/BoxTextured-glTF/BoxTextured.gltf";
  Rig rig(path, true, 4);
  RenderSettings s;
  s.width = 48, s.height = 32, s.spp = 4, s.seed = 42;
  const Camera cam(frame_bounds(rig.scene.bounds, 1.5f), s.width, s.height);
  RenderStats st;
  s.threads = 1;
  const Film a = render_image(*rig.integrator, cam, s, st);
  s.threads = 2;
  const Film b = render_image(*rig.integrator, cam, s, st);
  REQUIRE(a.xyz.size() == b.xyz.size());
  CHECK(std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(float)) == 0);
  s.seed = 43;
  const Film c = render_image(*rig.integrator, cam, s, st);
  CHECK(std::memcmp(a.xyz.data(), c.xyz.data(), a.xyz.size() * sizeof(float)) != 0);
}

TEST_CASE("hero wavelengths: both samplers estimate the luminance of the unit illuminant") {
  const Illuminant il = illuminant("FL11");
  const EmissionSpectrum em(il);
  for (bool uniform : {false, true}) {
    double y = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const float u = (float(i) + 0.5f) / float(n);
      const Wavelengths wl = uniform ? Wavelengths::sample_uniform(u) : Wavelengths::sample(u);
      Spectral E;
      for (int j = 0; j < kSpectralSamples; ++j) {
        CHECK(wl.lambda[j] >= kLambdaMin);
        CHECK(wl.lambda[j] <= kLambdaMax);
        E[j] = em.at(wl.lambda[j]);
      }
      y += xyz_of_sample(E, wl)[1] / n;
    }
    INFO("uniform " << uniform);
    CHECK(y == doctest::Approx(1.0).epsilon(0.005));
  }
}

TEST_CASE("hero wavelengths: sample() draws warp()'s wavelengths with warp_pdf()'s density") {
  for (int i = 0; i < 100000; ++i) {
    const float u = (float(i) + 0.5f) / 100000.0f;
    const Wavelengths wl = Wavelengths::sample(u);
    for (int j = 0; j < kSpectralSamples; ++j) {
      float uj = u + float(j) / kSpectralSamples;
      if (uj >= 1.0f) uj -= 1.0f;
      const float l = Wavelengths::warp(uj);
      INFO("u " << uj);
      CHECK(std::abs(wl.lambda[j] - l) < 1e-3f);
      CHECK(wl.pdf[j] == doctest::Approx(Wavelengths::warp_pdf(l)).epsilon(1e-5));
    }
  }
}
