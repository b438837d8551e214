// Bidirectional path tracing (renderer/integrator/bdpt_integrator.h, issue
// 30): it agrees with the path tracer within noise (a z-test per 8×8 block
// over independent seeds, with the power to see a 2% bias) on the scenes
// the issue lists; each strategy alone (MIS weight 1) is unbiased; a point
// light behind a glass ball focuses to the irradiance a brute-force trace
// of the ball predicts; light tracing's splats are bitwise the same for 1
// and 2 threads and for a 2-part split. ctest: test_bdpt (label reference).
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <map>

#include "renderer/gltf/loader.h"
#include "renderer/integrator/bdpt_integrator.h"
#include "renderer/integrator/bdpt_subpath_rate.h"
#include "renderer/integrator/path_integrator.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/lights/environment_map.h"
#include "renderer/lights/light_set.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/camera_importance.h"
#include "renderer/scene/ray_tracer.h"
#include "renderer/shading/material.h"
#include "d65_rig.h"
#include "test_support.h"
#include "uplift/illuminant.h"
#include "uplift/uplifter.h"

using namespace prism;
using namespace prism::render;

namespace {

// A primitive from a TestMesh.
MeshPrimitive primitive(const test::TestMesh& t, int material, Vec3f offset = {0, 0, 0}) {
  MeshPrimitive p;
  for (size_t i = 0; i < t.positions.size(); i += 3) {
    p.positions.push_back({t.positions[i] + offset.x, t.positions[i + 1] + offset.y, t.positions[i + 2] + offset.z});
    p.normals.push_back({t.normals[i], t.normals[i + 1], t.normals[i + 2]});
  }
  p.indices = t.indices;
  p.material = material;
  return p;
}

void add_mesh(Scene& scene, std::vector<MeshPrimitive> prims) {
  Mesh m;
  m.primitives = std::move(prims);
  for (const MeshPrimitive& p : m.primitives)
    for (const Vec3f& v : p.positions) m.bounds.extend(v);
  scene.meshes.push_back(m);
  Instance in;
  in.mesh = int(scene.meshes.size() - 1);
  in.set_transform(Mat4{});
  scene.instances.push_back(in);
  scene.bounds.extend(m.bounds);
}

Material diffuse(float r, float g, float b) {
  Material m;
  m.base_color[0] = r, m.base_color[1] = g, m.base_color[2] = b;
  m.metallic = 0;
  m.roughness = 1;
  return m;
}

Material glass(float ior, float roughness = 0) {
  Material m;
  m.metallic = 0;
  m.roughness = roughness;
  m.transmission = 1;
  m.thin_walled = false;
  m.ior = ior;
  return m;
}

struct Rig : test::D65Spectra {
  Scene scene;
  std::unique_ptr<RayTracer> tracer;
  std::unique_ptr<EnvironmentMap> env_map;
  std::unique_ptr<LightSet> lights;
  std::unique_ptr<MultiChannelPathIntegrator> path;
  std::unique_ptr<BdptIntegrator> bdpt;
  std::unique_ptr<Camera> camera;
  CameraDesc camera_desc;
  ThinLens lens;  // a pinhole unless set before build()
  RenderSettings settings;
  void build(bool environment, float env_strength, const CameraDesc& cam, int size, int depth) {
    tracer = std::make_unique<RayTracer>(scene);
    lights = std::make_unique<LightSet>(scene, ctx, environment, env_strength, env_map.get());
    path = std::make_unique<MultiChannelPathIntegrator>(
        scene, *tracer, std::vector<MultiChannelPathIntegrator::Channel>{{ctx, lights.get()}},
        std::vector<const EmissionSpectrum*>{&emission}, depth);
    settings.width = settings.height = size;
    settings.max_depth = depth;
    camera = std::make_unique<Camera>(cam, size, size, lens);
    camera_desc = cam;
    const CameraImportance imp(cam, size, size, lens);
    REQUIRE(imp.supported());
    bdpt = std::make_unique<BdptIntegrator>(scene, *tracer, *lights, ctx, env_map.get(), imp, depth);
    // Every light-subpath strategy at full rate, so that these tests judge
    // them as strongly on diffuse scenes as on glass; the sparse rate a
    // diffuse scene gets by default has its own test.
    bdpt->set_light_rate(1);
  }
  template <class I>
  Film render(const I& integrator, int spp, uint64_t seed, int threads = 0) const {
    RenderSettings s = settings;
    s.spp = spp;
    s.seed = seed;
    s.threads = threads;
    RenderStats stats;
    PassReport report;
    return std::move(render_passes(integrator, *camera, s, PassControl{}, stats, report)[0]);
  }
};

// Per 8×8 block, the mean Y over `rounds` seeds of each integrator; z of
// their difference from the seed-to-seed spread. Fails on any |z| ≥ 4, and
// when a 2% bias of a block would not give z ≥ 6 (the power: such a bias
// fails the test with probability ~98%).
struct Agreement {
  double worst_z = 0, worst_power = 1e30;
  int blocks = 0;
};
using RenderFn = std::function<Film(int spp, uint64_t seed)>;
// power: the z a 2% bias of the dimmest block must reach at least.
// block: the block's side (8; n: the whole image).
Agreement agree_fn(const RenderFn& fa, const RenderFn& fb, int n, int spp_a, int spp_b, int rounds, double power = 6,
                   int block = 8) {
  const int bs = block, nb = n / bs;
  std::vector<std::vector<double>> a(size_t(nb * nb)), b(size_t(nb * nb));
  for (int r = 0; r < rounds; ++r) {
    const Film fa_ = fa(spp_a, 1000 + uint64_t(r));
    const Film fb_ = fb(spp_b, 2000 + uint64_t(r));
    for (int by = 0; by < nb; ++by)
      for (int bx = 0; bx < nb; ++bx) {
        double sa = 0, sb = 0;
        for (int y = by * bs; y < (by + 1) * bs; ++y)
          for (int x = bx * bs; x < (bx + 1) * bs; ++x) sa += fa_.pixel(x, y)[1], sb += fb_.pixel(x, y)[1];
        a[size_t(by * nb + bx)].push_back(sa / (bs * bs));
        b[size_t(by * nb + bx)].push_back(sb / (bs * bs));
      }
  }
  Agreement out;
  double brightest = 0;
  for (const auto& v : a) brightest = std::max(brightest, v.empty() ? 0.0 : v[0]);
  for (size_t k = 0; k < a.size(); ++k) {
    auto stats = [&](const std::vector<double>& v, double& mean, double& var_of_mean) {
      mean = 0;
      for (double x : v) mean += x / double(v.size());
      double ss = 0;
      for (double x : v) ss += (x - mean) * (x - mean);
      var_of_mean = ss / double(v.size() - 1) / double(v.size());
    };
    double ma, va, mb, vb;
    stats(a[k], ma, va);
    stats(b[k], mb, vb);
    if (!(ma > 1e-4) || ma < 0.05 * brightest) continue;  // a (nearly) black block
    const double se = std::sqrt(va + vb);
    const double z = (mb - ma) / se;
    INFO("block " << k << ": reference " << ma << " ± " << std::sqrt(va) << ", bdpt " << mb << " ± " << std::sqrt(vb)
                  << ", z " << z);
    CHECK(std::abs(z) < 4);
    out.worst_z = std::max(out.worst_z, std::abs(z));
    out.worst_power = std::min(out.worst_power, 0.02 * ma / se);
    ++out.blocks;
  }
  CHECK(out.blocks > 0);
  CHECK(out.worst_power > power);
  MESSAGE("blocks " << out.blocks << ", worst |z| " << out.worst_z << ", 2% bias would give z >= " << out.worst_power);
  return out;
}

// Per 8×8 block, the mean Y over `rounds` seeds of each integrator; z of
// their difference from the seed-to-seed spread. Fails on any |z| ≥ 4, and
// when a 2% bias of a block would not give z ≥ 6 (the power: such a bias
// fails the test with probability ~98%).
Agreement agree(const Rig& rig, int spp_path, int spp_bdpt, int rounds, double power = 6) {
  return agree_fn([&](int spp, uint64_t seed) { return rig.render(*rig.path, spp, seed); },
                  [&](int spp, uint64_t seed) { return rig.render(*rig.bdpt, spp, seed); }, rig.settings.width,
                  spp_path, spp_bdpt, rounds, power);
}

CameraDesc camera_at(Vec3f from, Vec3f at, float yfov = 0.7f) { return look_at_camera(from, at, {0, 1, 0}, yfov); }

}  // namespace

TEST_CASE("bdpt: the Cornell box agrees with the path tracer") {
  Rig rig;
  rig.scene = load_gltf(std::string(PRISM_SOURCE_DIR) + "/scenes/cornell-box/cornell-box.gltf");
  // The lower half of the box: the lamp itself out of view (its pixels'
  // edge jitter is noise that says nothing about transport).
  // One 8×8 block of the back wall, floor and boxes (its small lamp makes
  // the path tracer noisy: 2% would cost 12× more).
  rig.build(false, 0, camera_at({0.2744f, 0.2744f, 1.0f}, {0.2744f, 0.15f, 0.0f}, 0.3f), 8, 5);
  agree(rig, 1536, 512, 8, 4);
}

namespace {

// A spot light above floor_and_box's scene, aimed past the box.
PunctualLight spot_over_box() {
  PunctualLight spot;
  spot.type = LightType::Spot;
  spot.position = {0.3f, 2.0f, 0.4f};
  spot.direction = normalize(Vec3f{-0.3f, -1, -0.3f});
  spot.cos_inner = std::cos(0.35f);
  spot.cos_outer = std::cos(0.6f);
  spot.intensity = 3;
  return spot;
}

// A grey diffuse floor (y = 0) and, optionally, a diffuse box on it.
void floor_and_box(Scene& scene, bool box, float lift = 0) {
  scene.materials.push_back(diffuse(0.5f, 0.5f, 0.5f));
  scene.materials.push_back(diffuse(0.7f, 0.3f, 0.2f));
  std::vector<MeshPrimitive> prims{primitive(test::quad(3), 0)};
  if (box) {
    test::TestMesh b;
    auto face = [&](std::initializer_list<Vec3f> poly) {
      const std::vector<Vec3f> p(poly);
      const Vec3f n = normalize(cross(p[1] - p[0], p[2] - p[0]));
      const uint32_t base = uint32_t(b.positions.size() / 3);
      for (const Vec3f& v : p) {
        b.positions.insert(b.positions.end(), {v.x, v.y, v.z});
        b.normals.insert(b.normals.end(), {n.x, n.y, n.z});
      }
      b.indices.insert(b.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    };
    const float x0 = -0.9f, x1 = -0.3f, y0 = lift, y1 = 0.6f + lift, z0 = -0.5f, z1 = 0.1f;
    face({{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}});
    face({{x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}});
    face({{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}});
    face({{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}});
    face({{x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}});
    // Closed: a single-sided surface seen from behind is invisible, which
    // light (from the lamp) and importance (from the camera) would meet
    // differently, so the two integrators agree only on closed meshes.
    face({{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}});
    prims.push_back(primitive(b, 1));
  }
  add_mesh(scene, prims);
}

}  // namespace

TEST_CASE("bdpt: the white furnace stays uniform and agrees with the path tracer") {
  Rig rig;
  Material white = diffuse(1, 1, 1);
  white.specular = 0;
  rig.scene.materials.push_back(white);
  add_mesh(rig.scene, {primitive(test::uv_sphere(1, 64, 32), 0)});
  rig.build(true, 1.0f, camera_at({0, 0, 3.2f}, {0, 0, 0}, 0.5f), 16, 6);
  const Film f = rig.render(*rig.bdpt, 64, 7);
  // Every pixel sees radiance 1 (Y of the unit-luminance illuminant), to
  // the depth limit's loss (albedo 1, 6 bounces: RR keeps it unbiased,
  // the cut-off loses nothing measurable here).
  double mean = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) mean += f.pixel(x, y)[1] / 256;
  CHECK(std::abs(mean - 1) < 0.01);
  agree(rig, 64, 32, 8);
}

TEST_CASE("bdpt: a glass sphere on a floor under a uniform sky agrees with the path tracer") {
  Rig rig;
  floor_and_box(rig.scene, false);
  rig.scene.materials.push_back(glass(1.5f));
  add_mesh(rig.scene, {primitive(test::uv_sphere(0.5f, 96, 48), 2, {0, 0.5f, 0})});
  rig.build(true, 1.0f, camera_at({0, 1.0f, 2.2f}, {0, 0.3f, 0}, 0.6f), 16, 8);
  agree(rig, 128, 64, 8);
}

TEST_CASE("bdpt: liquid in glass (scenes/materials/liquid-glass.gltf) agrees with the path tracer") {
  Rig rig;
  rig.scene = load_gltf(std::string(PRISM_SOURCE_DIR) + "/scenes/materials/liquid-glass.gltf");
  REQUIRE(!rig.scene.cameras.empty());
  rig.build(true, 1.0f, rig.scene.cameras[0], 16, 10);
  agree(rig, 128, 384, 8);
}

TEST_CASE("bdpt: a spot light agrees with the path tracer") {
  Rig rig;
  floor_and_box(rig.scene, true);
  rig.scene.lights.push_back(spot_over_box());
  rig.build(false, 0, camera_at({0.4f, 1.6f, 2.0f}, {-0.3f, 0.2f, -0.2f}, 0.6f), 16, 5);
  agree(rig, 128, 384, 8);
}

TEST_CASE("bdpt: a normal-mapped floor under a sun and a sky agrees with the path tracer") {
  Rig rig;
  floor_and_box(rig.scene, true);
  // A normal map of tilted facets (4×4 texels, nearest: hard slopes).
  Image im;
  im.width = im.height = 4;
  im.bits = 8;
  for (int i = 0; i < 256; ++i) im.lut_rgb.push_back(float(i) / 255), im.lut_alpha.push_back(float(i) / 255);
  const uint8_t texels[4][3] = {{200, 128, 230}, {56, 128, 230}, {128, 200, 230}, {128, 56, 230}};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const uint8_t* t = texels[(x + 2 * y) % 4];
      im.codes8.insert(im.codes8.end(), {t[0], t[1], t[2], 255});
    }
  rig.scene.images.push_back(im);
  Material& floor = rig.scene.materials[0];
  floor.normal_texture.image = 0;
  floor.normal_texture.nearest = true;
  floor.roughness = 0.4f;  // a glossy lobe, so the shading frame matters
  MeshPrimitive& p = rig.scene.meshes[0].primitives[0];
  for (const Vec3f& v : p.positions) {
    p.uv[0].push_back({v.x * 2, v.z * 2});
    p.tangents.push_back({1, 0, 0, 1});
  }
  PunctualLight sun;
  sun.type = LightType::Directional;
  sun.direction = normalize(Vec3f{0.4f, -1, -0.5f});
  sun.intensity = 2;
  rig.scene.lights.push_back(sun);
  rig.build(true, 0.5f, camera_at({0.5f, 1.5f, 2.0f}, {-0.2f, 0, -0.3f}, 0.7f), 16, 5);
  agree(rig, 256, 128, 8);
}

TEST_CASE("bdpt: an environment map with a sun agrees with the path tracer") {
  Rig rig;
  floor_and_box(rig.scene, true);
  Material metal;
  metal.base_color[0] = 0.9f, metal.base_color[1] = 0.8f, metal.base_color[2] = 0.6f;
  metal.metallic = 1;
  metal.roughness = 0.6f;
  rig.scene.materials.push_back(metal);
  add_mesh(rig.scene, {primitive(test::uv_sphere(0.35f, 64, 32), 2, {0.4f, 0.35f, 0.1f})});
  EnvironmentImage env;
  env.width = 32, env.height = 16;
  for (int y = 0; y < env.height; ++y)
    for (int x = 0; x < env.width; ++x) {
      const bool sun = (x == 5 || x == 6) && (y == 4 || y == 5);  // 4 texels
      const float sky = y < 8 ? 0.6f : 0.2f;
      env.rgb.insert(env.rgb.end(), {sun ? 40.0f : sky, sun ? 38.0f : sky * 1.1f, sun ? 35.0f : sky * 1.3f});
    }
  rig.env_map = std::make_unique<EnvironmentMap>(env, 1.0f, 0.0f);
  rig.build(true, 1.0f, camera_at({0.3f, 1.4f, 2.2f}, {-0.1f, 0.2f, -0.2f}, 0.7f), 16, 5);
  // Light subpaths from a map spend most of their samples off-screen: a
  // 2% bias here costs bdpt 16× the samples of the other scenes; this
  // catches 3% (z ≥ 6) and 2% half the time.
  agree(rig, 320, 640, 8, 4);
}


namespace {

// A glass ball (radius 0.5, centre (0, 1, 0)) over the grey floor, lit by a
// spot light at `lamp` aimed at the ball's centre, its cone just wider than
// the ball (a point light whose light all goes at the ball).
struct BallRig : Rig {
  Vec3f lamp{-1.6f, 2.6f, 0.2f}, centre{0, 1, 0};
  float radius = 0.5f, ior = 1.5f, cone = 0;
  explicit BallRig(int size, int depth, Vec3f look_at, float yfov, int slices = 256) {
    floor_and_box(scene, false);
    scene.materials[0].specular = 0;  // a Lambertian floor: radiance 0.5 E / π
    scene.materials.push_back(glass(ior));
    add_mesh(scene, {primitive(test::uv_sphere(radius, slices, slices / 2), 2, centre)});
    PunctualLight spot;
    spot.type = LightType::Spot;
    spot.position = lamp;
    spot.direction = normalize(centre - lamp);
    cone = std::asin(radius / length(centre - lamp)) + 0.02f;
    spot.cos_outer = std::cos(cone);
    spot.cos_inner = std::cos(cone - 1e-4f);
    spot.intensity = 1;
    scene.lights.push_back(spot);
    const Vec3f from{look_at.x, 4.0f, look_at.z + 1e-3f};
    build(false, 0, camera_at(from, look_at, yfov), size, depth);
  }
};

}  // namespace

TEST_CASE("bdpt: light tracing's splats are bitwise the same for 1 and 2 threads and a 2-part split") {
  BallRig rig(16, 6, {0.9f, 0, -0.1f}, 0.5f, 64);
  RenderSettings s = rig.settings;
  s.spp = 16;
  s.seed = 3;
  auto sums_of = [&](int threads, int first, int end) {
    RenderSettings r = s;
    r.threads = threads;
    r.first_sample = first;
    r.spp = end;
    std::vector<SampleSums> sums;
    PassControl control;
    control.sums = &sums;
    RenderStats stats;
    PassReport report;
    render_passes(*rig.bdpt, *rig.camera, r, control, stats, report);
    REQUIRE(sums.size() == 1);
    return sums[0];
  };
  for (const float rate : {1.0f, 0.3f}) {  // also with sparse light subpaths
    INFO("light subpath rate " << rate);
    rig.bdpt->set_light_rate(rate);
    const SampleSums one = sums_of(1, 0, 16), two = sums_of(2, 0, 16);
    SampleSums split = sums_of(2, 0, 5);
    split.add(sums_of(1, 5, 16));
    CHECK(one.xyz == two.xyz);
    CHECK(one.xyz == split.xyz);
  }
  rig.bdpt->set_light_rate(1);
  // compare's form (bdpt_lanes.h): two lanes (D65 and A), proxy sampling,
  // each lane's splats into its own film: the same integers too.
  const Illuminant a = illuminant("A");
  const EmissionSpectrum ea{a};
  const CameraImportance imp(rig.camera_desc, 16, 16);
  const BdptIntegrator lanes(rig.scene, *rig.tracer, {{rig.ctx, rig.lights.get()}}, {&rig.emission, &ea}, nullptr, imp,
                             6, true);
  auto lane_sums = [&](int threads, int first, int end) {
    RenderSettings r = s;
    r.threads = threads, r.first_sample = first, r.spp = end;
    std::vector<SampleSums> sums;
    PassControl control;
    control.sums = &sums;
    RenderStats stats;
    PassReport report;
    render_passes(lanes, *rig.camera, r, control, stats, report);
    REQUIRE(sums.size() == 2);
    return sums;
  };
  const std::vector<SampleSums> l1 = lane_sums(1, 0, 16), l2 = lane_sums(2, 0, 16);
  std::vector<SampleSums> lsplit = lane_sums(2, 0, 5);
  const std::vector<SampleSums> rest = lane_sums(1, 5, 16);
  for (size_t i = 0; i < 2; ++i) {
    lsplit[i].add(rest[i]);
    CHECK(l1[i].xyz == l2[i].xyz);
    CHECK(l1[i].xyz == lsplit[i].xyz);
  }
  CHECK(l1[0].xyz != l1[1].xyz);
  {
    // The same with a dispersive ball: the light subpaths split per wavelength.
    BallRig disp(16, 6, {0.9f, 0, -0.1f}, 0.5f, 64);
    disp.scene.materials[2].dispersion = 20.0f / 12.0f;
    disp.build(false, 0, disp.camera_desc, 16, 6);
    auto sums_disp = [&](int threads, int first, int end) {
      RenderSettings r = s;
      r.threads = threads;
      r.first_sample = first;
      r.spp = end;
      std::vector<SampleSums> sums;
      PassControl control;
      control.sums = &sums;
      RenderStats stats;
      PassReport report;
      render_passes(*disp.bdpt, *disp.camera, r, control, stats, report);
      REQUIRE(sums.size() == 1);
      return sums[0];
    };
    const SampleSums d1 = sums_disp(1, 0, 16), d2 = sums_disp(2, 0, 16);
    SampleSums dsplit = sums_disp(2, 0, 5);
    dsplit.add(sums_disp(1, 5, 16));
    CHECK(d1.xyz == d2.xyz);
    CHECK(d1.xyz == dsplit.xyz);
    CHECK(d1.xyz != sums_of(1, 0, 16).xyz);  // the dispersion changed the image
  }
  // The splats are there: t = 1 alone gives a non-black image here.
  rig.bdpt->only_strategy(2, 1);
  const Film f = rig.render(*rig.bdpt, 4, 1);
  double y = 0;
  for (size_t i = 1; i < f.xyz.size(); i += 3) y += f.xyz[i];
  CHECK(y > 0);
}

namespace {

// Brute force: the irradiance the ball focuses onto the floor (y = 0), a
// deterministic trace of an analytic sphere with the exact Fresnel factor
// (every branch of reflection and refraction to 6 interactions, weighted),
// binned on a grid of cells; plus the lamp's direct light where the ball
// does not shadow. Returns E(x, z) in lux per cell (intensity 1 cd).
struct Irradiance {
  float x0, z0, cell;
  int n;
  std::vector<double> e;
  double at(float x, float z) const {
    const int i = int((x - x0) / cell), j = int((z - z0) / cell);
    if (i < 0 || j < 0 || i >= n || j >= n) return 0;
    return e[size_t(j) * size_t(n) + size_t(i)];
  }
};

float fresnel(float cos_i, float eta) {  // eta = n_t / n_i
  const float s2 = (1 - cos_i * cos_i) / (eta * eta);
  if (s2 >= 1) return 1;
  const float ct = std::sqrt(1 - s2);
  const float rs = (cos_i - eta * ct) / (cos_i + eta * ct), rp = (eta * cos_i - ct) / (eta * cos_i + ct);
  return 0.5f * (rs * rs + rp * rp);
}

void trace_ball(const BallRig& b, Vec3f o, Vec3f d, double w, bool inside, int depth, Irradiance& out) {
  if (depth > 6) return;
  // Sphere intersection.
  const Vec3f oc = o - b.centre;
  const float bq = dot(oc, d), c = dot(oc, oc) - b.radius * b.radius;
  const float disc = bq * bq - c;
  float t = -1;
  if (disc > 0) {
    const float sq = std::sqrt(disc);
    t = inside ? -bq + sq : -bq - sq;
    if (t < 1e-5f) t = inside ? -1 : -bq + sq;
  }
  if (t < 1e-5f) {
    if (inside || d.y >= 0) return;
    const float tf = -o.y / d.y;  // the floor
    const Vec3f p = o + d * tf;
    const int i = int((p.x - out.x0) / out.cell), j = int((p.z - out.z0) / out.cell);
    if (i >= 0 && j >= 0 && i < out.n && j < out.n) out.e[size_t(j) * size_t(out.n) + size_t(i)] += w;
    return;
  }
  const Vec3f p = o + d * t;
  Vec3f n = normalize(p - b.centre);
  if (inside) n = -n;
  const float cos_i = -dot(d, n);
  const float eta = inside ? 1.0f / b.ior : b.ior;
  const float F = fresnel(cos_i, eta);
  const Vec3f r = d + n * (2 * cos_i);
  trace_ball(b, p, r, w * F, inside, depth + 1, out);
  if (F < 1) {
    const float s2 = (1 - cos_i * cos_i) / (eta * eta);
    const Vec3f tr = normalize(d / eta + n * (cos_i / eta - std::sqrt(1 - s2)));
    trace_ball(b, p, tr, w * (1 - F), !inside, depth + 1, out);
  }
}

Irradiance brute_force(const BallRig& b, float x0, float z0, float size, int cells, int rays_side) {
  Irradiance out{x0, z0, size / float(cells), cells, std::vector<double>(size_t(cells) * size_t(cells), 0.0)};
  // Directions uniform in the spot's cone (solid angle 2π(1 − cos θ)), a
  // stratified grid of rays_side² (each carries intensity × dω of flux).
  const Frame f = Frame::from_normal(normalize(b.centre - b.lamp));
  const double omega = 2 * M_PI * (1 - std::cos(double(b.cone)));
  const double flux = omega / double(rays_side) / double(rays_side);
  for (int i = 0; i < rays_side; ++i)
    for (int j = 0; j < rays_side; ++j) {
      const float u1 = (float(i) + 0.5f) / float(rays_side), u2 = (float(j) + 0.5f) / float(rays_side);
      const float z = 1 - u1 * (1 - std::cos(b.cone)), s = std::sqrt(std::max(0.0f, 1 - z * z)), ph = 2 * float(M_PI) * u2;
      const Vec3f d = f.to_world({s * std::cos(ph), s * std::sin(ph), z});
      trace_ball(b, b.lamp, d, flux, false, 0, out);
    }
  const double area = double(out.cell) * double(out.cell);
  for (double& v : out.e) v /= area;
  return out;
}

}  // namespace

TEST_CASE("bdpt: a point light behind a glass ball focuses the irradiance a brute-force trace predicts") {
  // The camera looks straight down at the floor where the ball throws its
  // caustic (about x = 1); the ball itself is outside the view.
  const Vec3f target{1.0f, 0, -0.1f};
  BallRig rig(24, 8, target, 0.16f);
  const float half = 4.0f * std::tan(0.08f) * 1.05f;  // the view's half width on the floor, with margin
  const Irradiance ref = brute_force(rig, target.x - half, target.z - half, 2 * half, 192, 1400);
  {
    double total = 0;
    for (double v : ref.e) total += v;
    MESSAGE("binned " << total * double(ref.cell) * double(ref.cell) << " lm of " << 2 * M_PI * (1 - std::cos(double(rig.cone))));
  }
  const Film f = rig.render(*rig.bdpt, 256, 11);
  const Film p = rig.render(*rig.path, 16, 11);
  const int n = rig.settings.width;
  double sum_bdpt = 0, sum_ref = 0, sum_path = 0;
  int checked = 0;
  for (int by = 0; by < n / 8; ++by)
    for (int bx = 0; bx < n / 8; ++bx) {
      double b = 0, r = 0;
      for (int y = by * 8; y < by * 8 + 8; ++y)
        for (int x = bx * 8; x < bx * 8 + 8; ++x) {
          b += f.pixel(x, y)[1] / 64;
          sum_path += p.pixel(x, y)[1];
          // The reference radiance of the floor (albedo 0.5): 0.5 E / π,
          // E averaged over the pixel's footprint (4×4 rays).
          double e = 0;
          for (int k = 0; k < 16; ++k) {
            const Ray ray = rig.camera->generate(float(x) + (float(k % 4) + 0.5f) / 4, float(y) + (float(k / 4) + 0.5f) / 4);
            const float t = -ray.o.y / ray.d.y;
            e += ref.at(ray.o.x + ray.d.x * t, ray.o.z + ray.d.z * t) / 16;
          }
          r += 0.5 * e / M_PI / 64;
        }
      sum_bdpt += b, sum_ref += r;
      if (r < 0.02 * (sum_ref / double(by * (n / 8) + bx + 1))) continue;
      ++checked;
      INFO("block " << bx << "," << by << ": bdpt " << b << ", brute force " << r);
      CHECK(std::abs(b / r - 1) < 0.05);
    }
  MESSAGE("caustic: bdpt " << sum_bdpt << ", brute force " << sum_ref << ", path tracer " << sum_path);
  CHECK(checked >= 4);
  CHECK(std::abs(sum_bdpt / sum_ref - 1) < 0.03);
  // The path tracer cannot find the focused light (a delta light through
  // a delta interface): it sees only light that reaches the floor first.
  CHECK(sum_path < 0.02 * sum_ref);
}

// Over the whole image (unweighted strategies are noisy; each is also
// checked with MIS against the path tracer per block by the tests above).
// The power: a 2% bias of a strategy of depth 1 gives z ≥ 6, a 13% bias of
// one of depth 2.
TEST_CASE("bdpt: every strategy (s, t) alone, unweighted, is unbiased") {
  // A floor, a box and a square lamp facing down: every strategy can
  // sample every path (no delta vertices), so each one alone estimates the
  // light of its path length, which the path tracer gives as the difference
  // of two depth limits on the same random numbers. The box floats: an
  // unweighted connection between two surfaces meeting at a corner has
  // unbounded variance (G ~ 1/d²), no test could judge its mean.
  Rig rig;
  floor_and_box(rig.scene, true, 0.25f);
  Material lamp = diffuse(0, 0, 0);
  lamp.emissive[0] = lamp.emissive[1] = lamp.emissive[2] = 1;
  rig.scene.materials.push_back(lamp);
  test::TestMesh q = test::quad(1.5f);
  for (size_t i = 0; i < q.normals.size(); i += 3) q.normals[i + 1] = -1;
  for (size_t i = 0; i < q.indices.size(); i += 3) std::swap(q.indices[i + 1], q.indices[i + 2]);
  add_mesh(rig.scene, {primitive(q, 2, {0.1f, 1.4f, 0})});
  rig.build(false, 0, camera_at({0.4f, 1.3f, 2.2f}, {-0.2f, 0.3f, -0.2f}, 0.8f), 16, 2);
  RenderSettings s = rig.settings;
  auto path_depth = [&](int depth, int spp, uint64_t seed) {
    RenderSettings r = s;
    r.max_depth = depth;
    r.spp = spp;
    r.seed = seed;
    const MultiChannelPathIntegrator pt(rig.scene, *rig.tracer,
                                        std::vector<MultiChannelPathIntegrator::Channel>{{rig.ctx, rig.lights.get()}},
                                        std::vector<const EmissionSpectrum*>{&rig.emission}, depth);
    RenderStats stats;
    PassReport report;
    return std::move(render_passes(pt, *rig.camera, r, PassControl{}, stats, report)[0]);
  };
  for (int depth = 1; depth <= 2; ++depth)
    for (int t = 1; t <= depth + 2; ++t) {
      const int sl = depth + 2 - t;
      if (sl == 1 && t == 1) continue;
      INFO("strategy s=" << sl << " t=" << t);
      MESSAGE("strategy s=" << sl << " t=" << t);
      const CameraImportance imp(rig.camera_desc, 16, 16);
      BdptIntegrator one(rig.scene, *rig.tracer, *rig.lights, rig.ctx, nullptr, imp, depth);
      one.only_strategy(sl, t);
      one.set_light_rate(1);
      agree_fn(
          [&](int spp, uint64_t seed) {
            Film hi = path_depth(depth, spp, seed), lo = path_depth(depth - 1, spp, seed);
            for (size_t i = 0; i < hi.xyz.size(); ++i) hi.xyz[i] -= lo.xyz[i];
            return hi;
          },
          [&](int spp, uint64_t seed) { return rig.render(one, spp, seed); }, 16, depth == 1 ? 256 : 192,
          depth == 1 ? 256 : 192, 8, depth == 1 ? 6 : 0.8, 16);
    }
}

namespace {

// A closed axis-aligned box (outward normals).
test::TestMesh closed_box(Vec3f lo, Vec3f hi) {
  test::TestMesh b;
  auto face = [&](std::initializer_list<Vec3f> poly) {
    const std::vector<Vec3f> p(poly);
    const Vec3f n = normalize(cross(p[1] - p[0], p[2] - p[0]));
    const uint32_t base = uint32_t(b.positions.size() / 3);
    for (const Vec3f& v : p) {
      b.positions.insert(b.positions.end(), {v.x, v.y, v.z});
      b.normals.insert(b.normals.end(), {n.x, n.y, n.z});
    }
    b.indices.insert(b.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  };
  const float x0 = lo.x, y0 = lo.y, z0 = lo.z, x1 = hi.x, y1 = hi.y, z1 = hi.z;
  face({{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}});
  face({{x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}});
  face({{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}});
  face({{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}});
  face({{x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}});
  face({{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}});
  return b;
}

}  // namespace

TEST_CASE("bdpt: white furnace with white diffuse boxes inside a glass block") {
  // Lossless everything under a uniform sky: the radiance inside the glass
  // is n² that outside, the boxes reflect it and the camera sees the sky's
  // radiance everywhere (depth 60: Russian roulette, not the limit, ends
  // the paths trapped by total internal reflection).
  Rig rig;
  Material white = diffuse(1, 1, 1);
  white.specular = 0;
  rig.scene.materials = {glass(1.5f), white};
  add_mesh(rig.scene, {primitive(closed_box({-0.6f, -0.6f, -0.6f}, {0.6f, 0.6f, 0.6f}), 0),
                       primitive(closed_box({-0.45f, -0.5f, -0.45f}, {0.45f, -0.4f, 0.45f}), 1),
                       primitive(closed_box({-0.2f, -0.4f, -0.2f}, {0.15f, 0.0f, 0.15f}), 1)});
  rig.build(true, 1.0f, camera_at({0.8f, 1.2f, 2.2f}, {0, -0.2f, 0}, 0.45f), 16, 60);
  const Film f = rig.render(*rig.bdpt, 64, 5);
  double mean = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) mean += f.pixel(x, y)[1] / 256;
  MESSAGE("furnace mean " << mean);
  CHECK(std::abs(mean - 1) < 0.02);
}

// Aimed emission (bdpt_lights.h): with a glass ball in the scene, light
// subpaths leave a lamp through a mixture of its cosine lobe and cones
// at the ball's cells. The mixture's density (pdf_direction) must be the
// one sample_Le draws from: its integral over the sphere is 1, and the
// estimator E[g(w) / pdf(w)] over sampled directions is the integral of g.
TEST_CASE("bdpt: aimed light subpaths: pdf_direction is the density sample_Le draws from") {
  Rig rig;
  floor_and_box(rig.scene, false);
  rig.scene.materials.push_back(glass(1.5f));
  add_mesh(rig.scene, {primitive(test::uv_sphere(0.3f, 32, 16), 2, {0.2f, 0.3f, 0})});
  PunctualLight point;
  point.type = LightType::Point;
  point.position = {-0.4f, 1.2f, 0.3f};
  point.intensity = 1;
  rig.scene.lights.push_back(point);
  Material lamp = diffuse(0, 0, 0);
  lamp.emissive[0] = lamp.emissive[1] = lamp.emissive[2] = 1;
  rig.scene.materials.push_back(lamp);
  test::TestMesh q = test::quad(0.1f);
  for (size_t i = 0; i < q.normals.size(); i += 3) q.normals[i + 1] = -1;
  for (size_t i = 0; i < q.indices.size(); i += 3) std::swap(q.indices[i + 1], q.indices[i + 2]);
  // Far enough that the ball is a small target for both (the aimed share
  // is chosen per light from geometry: both must aim, with shares other
  // than kAimMax, so that a pdf with another share than sample_Le's fails).
  add_mesh(rig.scene, {primitive(q, 3, {1.2f, 1.8f, -0.4f})});
  rig.tracer = std::make_unique<RayTracer>(rig.scene);
  rig.lights = std::make_unique<LightSet>(rig.scene, rig.ctx, false, 0.0f, nullptr);
  const BdptLights lights(rig.scene, *rig.lights, rig.ctx, nullptr);
  REQUIRE(lights.aims());
  Wavelengths wl;
  for (int j = 0; j < kSpectralSamples; ++j) wl.lambda[j] = 450 + 50 * float(j), wl.pdf[j] = 1;
  const Spectral E(1);
  // Both kinds of light: the point light and the lamp's first triangle.
  int kinds_seen = 0;
  for (float u0 : {0.0f, 0.999f}) {
    BdptLights::Ref r;
    float pmf = 0;
    REQUIRE(lights.choose(u0, r, pmf));
    BdptLights::Point pt;
    REQUIRE(lights.sample_point(r, 0.3f, 0.4f, wl, E, pt));
    INFO("light kind " << int(r.kind) << ": aimed share " << lights.aim_share(r));
    REQUIRE(lights.aim_share(r) > 0.1f);
    REQUIRE(lights.aim_share(r) < 0.45f);
    // ∫ pdf dω by uniform directions (stratified in z and φ).
    double integral = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) {
        const float z = 1 - 2 * (float(i) + 0.5f) / n, s = std::sqrt(1 - z * z), phi = 2 * float(M_PI) * (float(k) + 0.5f) / n;
        integral += double(lights.pdf_direction(r, pt, {s * std::cos(phi), s * std::sin(phi), z})) * 4 * M_PI / (n * n);
      }
    INFO("light kind " << int(r.kind) << ": integral of the direction pdf " << integral);
    CHECK(std::abs(integral - 1) < 0.01);
    // The solid angle of the ball seen from the light, by sampled
    // directions: E[1{hits the ball} / pdf] against its exact value.
    const Vec3f c{0.2f, 0.3f, 0};
    const float d = length(c - pt.p), omega = 2 * float(M_PI) * (1 - std::sqrt(1 - 0.09f / (d * d)));
    double est = 0, est2 = 0;
    const int m = 200000;
    for (int i = 0; i < m; ++i) {
      PixelSampler sampler(7, uint32_t(i), 0);
      BdptLights::Point p2;
      Vec3f dir;
      float pdf = 0;
      double v = 0;
      const float u1 = 0.3f, u2 = 0.4f;
      const float u3 = sampler.next(), u4 = sampler.next(), u5 = sampler.next(), u6 = sampler.next();
      if (lights.sample_Le(r, u1, u2, u3, u4, u5, u6, wl, E, p2, dir, pdf)) {
        const Vec3f oc = pt.p - c;
        const float b = dot(oc, dir), disc = b * b - (dot(oc, oc) - 0.09f);
        if (disc > 0 && -b - std::sqrt(disc) > 0) v = 1.0 / double(pdf);
        // Directions a single-sided lamp does not emit into have Le = 0:
        // only the emitting hemisphere counts.
      }
      est += v / m, est2 += v * v / m;
    }
    // A single-sided lamp facing down sees the ball only through its front
    // hemisphere; the ball is below it, so the whole cone counts.
    const double se = std::sqrt((est2 - est * est) / m);
    INFO("light kind " << int(r.kind) << ": solid angle " << est << " ± " << se << ", exact " << omega);
    CHECK(std::abs(est - omega) < 4 * se + 1e-4);
    kinds_seen |= r.kind == BdptLights::kPunctual ? 1 : r.kind == BdptLights::kTriangle ? 2 : 4;
  }
  CHECK(kinds_seen == 3);
}

// The aimed share is chosen per light from geometry (bdpt_lights.h): a
// point light far from a small ball aims (almost) the full kAimMax, one
// whose own emission already sends a large share at a ball close below it
// does not aim at all, and a spot light aimed away from the ball (no
// aimed direction inside its cone) does not either.
TEST_CASE("bdpt: aimed share per light: small distant targets aim, covering ones do not") {
  auto share_of = [](const Vec3f& light, float ball_r, bool spot_away) {
    Rig rig;
    floor_and_box(rig.scene, false);
    rig.scene.materials.push_back(glass(1.5f));
    add_mesh(rig.scene, {primitive(test::uv_sphere(ball_r, 32, 16), 2, {0, 0.35f, 0})});
    PunctualLight L;
    L.type = spot_away ? LightType::Spot : LightType::Point;
    L.position = light;
    L.direction = {0, 1, 0};  // spots: up, away from the ball below
    L.cos_inner = 0.95f, L.cos_outer = 0.9f;
    L.intensity = 1;
    rig.scene.lights.push_back(L);
    rig.tracer = std::make_unique<RayTracer>(rig.scene);
    rig.lights = std::make_unique<LightSet>(rig.scene, rig.ctx, false, 0.0f, nullptr);
    const BdptLights lights(rig.scene, *rig.lights, rig.ctx, nullptr);
    BdptLights::Ref r;
    float pmf = 0;
    REQUIRE(lights.choose(0.5f, r, pmf));
    REQUIRE(r.kind == BdptLights::kPunctual);
    return std::pair<float, bool>(lights.aim_share(r), lights.aims());
  };
  const auto far_small = share_of({-2.5f, 2.5f, 0}, 0.1f, false);
  INFO("far, small ball: share " << far_small.first);
  CHECK(far_small.first > 0.45f);
  CHECK(far_small.first <= 0.5f);
  CHECK(far_small.second);
  const auto close_big = share_of({0, 1.0f, 0}, 0.35f, false);
  INFO("close above a big ball: share " << close_big.first);
  CHECK(close_big.first == 0.0f);
  CHECK_FALSE(close_big.second);
  const auto away = share_of({-2.5f, 2.5f, 0}, 0.1f, true);
  INFO("spot pointing away: share " << away.first);
  CHECK(away.first == 0.0f);
}

TEST_CASE("bdpt: a small lamp over a glass ball (aimed light subpaths) agrees with the path tracer") {
  Rig rig;
  floor_and_box(rig.scene, false);
  rig.scene.materials.push_back(glass(1.5f));
  add_mesh(rig.scene, {primitive(test::uv_sphere(0.35f, 48, 24), 2, {0, 0.35f, 0})});
  Material lamp = diffuse(0, 0, 0);
  lamp.emissive[0] = lamp.emissive[1] = lamp.emissive[2] = 4;
  rig.scene.materials.push_back(lamp);
  test::TestMesh q = test::quad(0.25f);
  for (size_t i = 0; i < q.normals.size(); i += 3) q.normals[i + 1] = -1;
  for (size_t i = 0; i < q.indices.size(); i += 3) std::swap(q.indices[i + 1], q.indices[i + 2]);
  // Facing down beside the ball, below its top: part of the aimed cones
  // lies behind the lamp, and those light subpaths do not start (which
  // must not take the s = 1 strategies with them).
  // Far enough that the ball is a small target, so the lamp aims (its
  // share is chosen from geometry).
  add_mesh(rig.scene, {primitive(q, 3, {-1.5f, 0.6f, 0.1f})});
  rig.build(false, 0, camera_at({0.3f, 1.2f, 1.6f}, {0.1f, 0.1f, -0.1f}, 0.7f), 16, 8);
  {
    const BdptLights lights(rig.scene, *rig.lights, rig.ctx, nullptr);
    BdptLights::Ref r;
    float pmf = 0;
    REQUIRE(lights.choose(0.25f, r, pmf));
    INFO("the lamp's aimed share " << lights.aim_share(r));
    REQUIRE(lights.aim_share(r) > 0.1f);
  }
  // The whole image as one block (the caustic and the ball's shadow are
  // noisy for both): a 2% bias gives z >= 2.5, a 3.5% bias z >= 4.
  agree_fn([&](int spp, uint64_t seed) { return rig.render(*rig.path, spp, seed); },
           [&](int spp, uint64_t seed) { return rig.render(*rig.bdpt, spp, seed); }, 16, 1024, 256, 8, 2.5, 16);
}


// Aimed light subpaths through the visibility the light has (bdpt_aim.h):
// a point light behind a black wall with a narrow slit, a glass block
// behind the slit. The light's cells are split where the wall hides part
// of them, the mixture's pdf integrates to 1, and E[1 / pdf] over
// sample_Le's directions is the 4π the light emits into (any density
// other than the one sampled gives another value). The share is kAimMax:
// the rest of the light's emission reaches only black walls.
TEST_CASE("bdpt: aimed light subpaths through a slit: the visibility-weighted pdf is the density sampled") {
  Rig rig;
  Material black = diffuse(0, 0, 0);
  black.specular = 0;
  rig.scene.materials = {black, glass(1.5f)};
  // The wall x = 0 (thickness 0.02) with a slit |y| < 0.02; the block behind it.
  add_mesh(rig.scene, {primitive(closed_box({-0.01f, 0.02f, -1}, {0.01f, 1, 1}), 0),
                       primitive(closed_box({-0.01f, -1, -1}, {0.01f, -0.02f, 1}), 0),
                       primitive(closed_box({0.2f, -0.3f, -0.5f}, {0.5f, 0.3f, 0.5f}), 1)});
  PunctualLight point;
  point.type = LightType::Point;
  point.position = {-0.4f, 0, 0};
  point.intensity = 1;
  rig.scene.lights.push_back(point);
  rig.tracer = std::make_unique<RayTracer>(rig.scene);
  rig.lights = std::make_unique<LightSet>(rig.scene, rig.ctx, false, 0.0f, nullptr);
  const BdptLights lights(rig.scene, *rig.lights, rig.ctx, nullptr, rig.tracer.get());
  REQUIRE(lights.aims());
  BdptLights::Ref r;
  float pmf = 0;
  REQUIRE(lights.choose(0.5f, r, pmf));
  const BdptLights::Aim aim = lights.aim_of(r);
  REQUIRE(aim.group >= 0);
  const auto& leaves = lights.aim_targets().leaves(aim.group);
  float smallest = 1e9f, largest = 0;
  for (const auto& l : leaves) smallest = std::min(smallest, l.r), largest = std::max(largest, l.r);
  INFO("share " << aim.share << ", leaves " << leaves.size() << ", radii " << smallest << " .. " << largest);
  CHECK(aim.share == doctest::Approx(0.5f).epsilon(0.02));
  CHECK(smallest < 0.5f * largest);  // split where the wall hides part of a cell
  Wavelengths wl;
  for (int j = 0; j < kSpectralSamples; ++j) wl.lambda[j] = 450 + 50 * float(j), wl.pdf[j] = 1;
  const Spectral E(1);
  BdptLights::Point pt;
  REQUIRE(lights.sample_point(r, 0.3f, 0.4f, wl, E, pt));
  // ∫ pdf dω, midpoint rule in (z, φ) fine enough for the smallest cones.
  double integral = 0;
  const int n = 1200;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const float z = 1 - 2 * (float(i) + 0.5f) / n, s = std::sqrt(1 - z * z), phi = 2 * float(M_PI) * (float(k) + 0.5f) / n;
      integral += double(lights.pdf_direction(r, pt, {s * std::cos(phi), s * std::sin(phi), z})) * 4 * M_PI / (double(n) * n);
    }
  INFO("integral of the direction pdf " << integral);
  CHECK(std::abs(integral - 1) < 0.01);
  // E[1 / pdf] = 4π, and the share of sampled directions reaching the glass.
  double est = 0, est2 = 0;
  int through = 0;
  const int m = 100000;
  for (int i = 0; i < m; ++i) {
    PixelSampler sampler(11, uint32_t(i), 0);
    BdptLights::Point p2;
    Vec3f dir;
    float pdf = 0;
    double v = 0;
    const float u3 = sampler.next(), u4 = sampler.next(), u5 = sampler.next(), u6 = sampler.next();
    if (lights.sample_Le(r, 0.3f, 0.4f, u3, u4, u5, u6, wl, E, p2, dir, pdf)) {
      v = 1.0 / double(pdf);
      Ray ray;
      ray.o = p2.p, ray.d = dir;
      Hit hit;
      if (rig.tracer->intersect(ray, hit) && hit.primitive == 2) ++through;
    }
    est += v / m, est2 += v * v / m;
  }
  const double se = std::sqrt((est2 - est * est) / m);
  INFO("E[1/pdf] " << est << " ± " << se << " against 4π; through the slit " << double(through) / m);
  CHECK(std::abs(est - 4 * M_PI) < 4 * se + 1e-3);
  CHECK(double(through) / m > 0.2);  // own emission alone: ~1%
}

// A dispersive glass ball (KHR_materials_dispersion) beside a point light:
// light subpaths that refract into it split into one continuation per
// wavelength for light tracing (bdpt_integrator.h), which carries the
// caustic on the floor. Its light-tracing image agrees per 8×8 block with
// bdpt's without the split (lane 0 counted 4×, as tested against the path
// tracer above).
TEST_CASE("bdpt: split light subpaths after a dispersive refraction agree with bdpt without them") {
  Rig rig;
  floor_and_box(rig.scene, false);
  Material flint = glass(1.7f);
  flint.dispersion = 20.0f / 12.0f;
  rig.scene.materials.push_back(flint);
  add_mesh(rig.scene, {primitive(test::uv_sphere(0.35f, 48, 24), 2, {0, 0.35f, 0})});
  // A point light low beside the ball: the caustic falls on the floor
  // beyond it, in view, and only light tracing renders it.
  PunctualLight point;
  point.type = LightType::Point;
  point.position = {-1.0f, 0.8f, 0};
  point.intensity = 2;
  rig.scene.lights.push_back(point);
  rig.build(false, 0, camera_at({1.5f, 1.2f, 1.2f}, {0.6f, 0, 0}, 0.6f), 16, 8);
  auto bdpt = [&](bool split) {
    return [&rig, split](int spp, uint64_t seed) {
      rig.bdpt->split_dispersion(split);
      Film f = rig.render(*rig.bdpt, spp, seed);
      rig.bdpt->split_dispersion(true);
      return f;
    };
  };
  // The split's own variance is ~1/7 of the 4× lane's here, so the power
  // is the reference's: a 2% bias gives z >= 1, an 8% one z >= 4 (a split
  // that follows λ_0's choice at the ball counts each lane's refraction
  // with λ_0's probability: 7% dark, z = -6 at half these samples).
  agree_fn(bdpt(false), bdpt(true), 16, 128, 128, 8, 1.0);
}

// Depth of field (camera_importance.h): light tracing connects to points of
// the aperture (a hexagon here), the camera subpaths start on it; both must
// carry the thin lens's importance. A spot light and a sky over a floor
// and a box, focused behind the box with a wide aperture (strong blur).
TEST_CASE("bdpt: a thin-lens camera (depth of field) agrees with the path tracer") {
  Rig rig;
  floor_and_box(rig.scene, true);
  rig.scene.lights.push_back(spot_over_box());
  rig.lens.radius = 0.2f;
  rig.lens.focus_distance = 1.0f;
  rig.lens.blades = 6;
  rig.lens.rotation = 0.3f;
  rig.build(true, 0.3f, camera_at({0.4f, 1.6f, 2.0f}, {-0.3f, 0.2f, -0.2f}, 0.6f), 16, 5);
  REQUIRE(rig.camera->has_lens());
  // 4×4 blocks: splats landing in the wrong pixels would move light
  // between them.
  agree_fn([&](int spp, uint64_t seed) { return rig.render(*rig.path, spp, seed); },
           [&](int spp, uint64_t seed) { return rig.render(*rig.bdpt, spp, seed); }, 16, 256, 512, 8, 5, 4);
}

// compare's lanes (bdpt_lanes.h): two channels (the smooth test uplifter
// and the built-in sigmoid cube) × two illuminants (D65, A) on one set of
// subpaths, sampled by the proxy BSDF, against the path tracer's
// multi-channel form with the same lanes, per 8×8 block of Y and of Z (the
// illuminants differ most in the blue). A spot light and a coloured box:
// light tracing carries the floor's lit patch.
TEST_CASE("bdpt: compare's lanes (2 channels x 2 illuminants, proxy sampling) each agree with the path tracer") {
  Rig rig;
  floor_and_box(rig.scene, true);
  rig.scene.lights.push_back(spot_over_box());
  rig.build(false, 0, camera_at({0.4f, 1.6f, 2.0f}, {-0.3f, 0.2f, -0.2f}, 0.6f), 16, 5);
  const auto sigmoid = load_uplifter("builtin-sigmoid-srgb", Interpolation::Spectra);
  const SpectralContext ctx1{sigmoid.get(), &rig.emission};
  const LightSet lights1(rig.scene, ctx1, false, 0, nullptr);
  const Illuminant a = illuminant("A");
  const EmissionSpectrum ea{a};
  const std::vector<const EmissionSpectrum*> ils{&rig.emission, &ea};
  const MultiChannelPathIntegrator path(rig.scene, *rig.tracer, {{rig.ctx, rig.lights.get()}, {ctx1, &lights1}}, ils, 5,
                                        true);
  const CameraImportance imp(rig.camera_desc, 16, 16);
  const BdptIntegrator bdpt(rig.scene, *rig.tracer, {{rig.ctx, rig.lights.get()}, {ctx1, &lights1}}, ils, nullptr, imp,
                            5, true);
  // Every render gives all 4 lanes' films: keep them per (spp, seed).
  std::map<std::pair<int, uint64_t>, std::vector<Film>> path_films, bdpt_films;
  auto films = [&](auto& integrator, auto& cache, int spp, uint64_t seed) -> const std::vector<Film>& {
    auto& f = cache[{spp, seed}];
    if (f.empty()) {
      RenderSettings s = rig.settings;
      s.spp = spp, s.seed = seed;
      RenderStats stats;
      PassReport report;
      f = render_passes(integrator, *rig.camera, s, PassControl{}, stats, report);
    }
    return f;
  };
  // Lane `lane`'s film with component `comp` in Y's place (agree_fn judges Y).
  auto lane = [](const std::vector<Film>& f, int lane, int comp) {
    Film out = f[size_t(lane)];
    for (size_t p = 0; p < out.xyz.size(); p += 3) out.xyz[p + 1] = f[size_t(lane)].xyz[p + size_t(comp)];
    return out;
  };
  for (int l = 0; l < 4; ++l)
    for (int comp : {1, 2}) {
      INFO("lane " << l << " (channel " << l / 2 << ", illuminant " << l % 2 << "), component " << comp);
      agree_fn([&](int spp, uint64_t seed) { return lane(films(path, path_films, spp, seed), l, comp); },
               [&](int spp, uint64_t seed) { return lane(films(bdpt, bdpt_films, spp, seed), l, comp); }, 16, 96, 256,
               8, 4);
    }
}

// Sparse light subpaths (bdpt_subpath_rate.h): where no material focuses
// light, a light subpath is traced with probability q per camera sample and
// its strategies count 1/q, their MIS weights with q in their pdfs. The
// rule picks q from the materials; a spot light over a diffuse floor and
// box (light tracing carries much of the floor's direct light) at q = 0.25
// agrees with the path tracer per 8×8 block.
TEST_CASE("bdpt: sparse light subpaths (rate q < 1) agree with the path tracer") {
  Rig rig;
  floor_and_box(rig.scene, true);
  rig.scene.lights.push_back(spot_over_box());
  CHECK(light_subpath_rate(rig.scene) == kSparseRate);
  {
    Scene with = rig.scene;
    Material metal = diffuse(0.9f, 0.9f, 0.9f);
    metal.metallic = 1, metal.roughness = 0.2f;
    with.materials.push_back(metal);
    CHECK(light_subpath_rate(with) == 1.0f);  // a smooth metal
    with.materials.back() = glass(1.5f);
    CHECK(light_subpath_rate(with) == 1.0f);  // smooth glass
    with.materials.back().roughness = 0.5f;
    CHECK(light_subpath_rate(with) == kSparseRate);  // frosted glass
  }
  rig.build(false, 0, camera_at({0.4f, 1.6f, 2.0f}, {-0.3f, 0.2f, -0.2f}, 0.6f), 16, 5);
  rig.bdpt->set_light_rate(0.25f);
  agree(rig, 128, 384, 8);
}
