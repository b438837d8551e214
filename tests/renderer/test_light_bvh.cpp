// Many-light selection (issue 14): the light BVH's probabilities sum to 1
// and match its sampling (chi-square); on far-apart lights it has less noise
// than selection by power.
#include <doctest/doctest.h>

#include <random>

#include "renderer/lights/light_bvh.h"
#include "renderer/lights/light_set.h"
#include "test_support.h"
#include "uplift/illuminant.h"

using namespace prism;
using namespace prism::render;

namespace {

std::vector<LightBounds> random_lights(std::mt19937& rng, std::vector<int>& group) {
  std::uniform_real_distribution<float> U(-1, 1), P(0.01f, 10);
  std::vector<LightBounds> out;
  for (int i = 0; i < 400; ++i) {
    LightBounds b;
    const Vec3f c{4 * U(rng), 2 * U(rng), 4 * U(rng)};
    if (i < 8) {  // point and spot lights
      b.bounds.extend(c);
      b.cos_theta_o = i < 5 ? -1.0f : 0.9f;
      b.w = normalize({U(rng), U(rng), U(rng)});
      b.cos_theta_e = i < 5 ? 0.0f : 0.8f;
      group.push_back(-1);
    } else {  // small triangles in clusters of 24 (one group each)
      for (int k = 0; k < 3; ++k) b.bounds.extend(c + Vec3f{0.05f * U(rng), 0.05f * U(rng), 0.05f * U(rng)});
      b.w = normalize({U(rng), U(rng), U(rng)});
      b.two_sided = i % 7 == 0;
      group.push_back(i / 24);
    }
    b.phi = i == 17 ? 0.0f : P(rng);  // one black light: not in the tree
    out.push_back(b);
  }
  return out;
}

// A dense emissive sphere (radius 0.5 at the origin) of `count` small
// triangles of one group, powers varying 10× (as an emissive texture would).
std::vector<LightBounds> dense_sphere(std::mt19937& rng, int count, std::vector<int>& group) {
  std::uniform_real_distribution<float> U(-1, 1), P(0.1f, 1);
  std::vector<LightBounds> out;
  for (int i = 0; i < count; ++i) {
    Vec3f d{U(rng), U(rng), U(rng)};
    while (dot(d, d) > 1 || dot(d, d) < 1e-4f) d = {U(rng), U(rng), U(rng)};
    d = normalize(d);
    LightBounds b;
    for (int k = 0; k < 3; ++k) b.bounds.extend(d * 0.5f + Vec3f{0.004f * U(rng), 0.004f * U(rng), 0.004f * U(rng)});
    b.w = d;
    b.phi = P(rng);
    out.push_back(b);
    group.push_back(0);
  }
  return out;
}

// Checks at `receivers` random points that the pmfs sum to 1, that
// sample() reports pmf(), and (at every 8th receiver) a chi-square of
// sampled frequencies against pmf(). Returns the receivers tested by chi-square.
int check_selection(const LightBvh& bvh, size_t lights, std::mt19937& rng, int receivers, float scale) {
  std::uniform_real_distribution<float> U(-1, 1), U01(0, 1);
  int tested = 0;
  for (int r = 0; r < receivers; ++r) {
    const Vec3f p{scale * 5 * U(rng), scale * 3 * U(rng), scale * 5 * U(rng)};
    const Vec3f n = r % 5 == 0 ? Vec3f{0, 0, 0} : normalize({U(rng), U(rng), U(rng)});
    double sum = 0;
    std::vector<double> pmf(lights);
    for (size_t i = 0; i < lights; ++i) sum += pmf[i] = bvh.pmf(p, n, int(i));
    float dummy = 0;
    if (sum == 0) {
      CHECK(bvh.sample(p, n, 0.5f, dummy) == -1);
      continue;
    }
    INFO("receiver " << r);
    REQUIRE(sum == doctest::Approx(1.0).epsilon(1e-4));
    if (r % 8 != 1) continue;
    // Chi-square of 200k samples against pmf.
    const int N = 200000;
    std::vector<double> count(lights, 0.0);
    for (int k = 0; k < N; ++k) {
      float q = 0;
      const int l = bvh.sample(p, n, U01(rng), q);
      REQUIRE(l >= 0);
      REQUIRE(q == doctest::Approx(pmf[size_t(l)]).epsilon(1e-4));
      count[size_t(l)] += 1;
    }
    std::vector<double> expected(lights);
    for (size_t i = 0; i < expected.size(); ++i) expected[i] = pmf[i] * N;
    const auto [chi2, dof] = test::pooled_chi_square(count, expected);
    INFO("chi2 " << chi2 << " dof " << dof);
    CHECK(chi2 < test::chi2_quantile(dof, 4.75));
    ++tested;
  }
  return tested;
}

}  // namespace

TEST_CASE("light BVH: clusters of a dense mesh (alias tables in the leaves) keep the pmf exact") {
  std::mt19937 rng(5);
  std::vector<int> group;
  const int count = 12000;  // leaves of up to 12000 / 64 = 187 triangles
  const std::vector<LightBounds> lights = dense_sphere(rng, count, group);
  const LightBvh bvh(lights, group);
  // Far fewer nodes and levels than with leaves of 8 (~3000 nodes, 12 levels).
  CHECK(bvh.node_count() < 2 * size_t(count) / 100);
  CHECK(bvh.depth() <= 9);
  CHECK(check_selection(bvh, lights.size(), rng, 24, 0.4f) >= 2);
}

TEST_CASE("light BVH: a 4-wide node chooses its children in proportion to their importance") {
  // Four lights of their own (point, spot, one- and two-sided triangle):
  // one wide node of four leaf lanes, so each light's pmf is its importance
  // over the sum of all four (the SSE lanes against the scalar bound).
  std::mt19937 rng(41);
  std::vector<int> group;
  std::vector<LightBounds> all = random_lights(rng, group);
  std::vector<LightBounds> lights = {all[0], all[6], all[9], all[14]};
  REQUIRE(lights[3].two_sided);
  const LightBvh bvh(lights, {-1, -1, -1, -1});
  REQUIRE(bvh.node_count() == 1);
  std::uniform_real_distribution<float> U(-1, 1);
  int compared = 0;
  for (int r = 0; r < 200; ++r) {
    const Vec3f p{5 * U(rng), 3 * U(rng), 5 * U(rng)};
    const Vec3f n = r % 4 == 0 ? Vec3f{0, 0, 0} : normalize({U(rng), U(rng), U(rng)});
    double imp[4], sum = 0;
    for (int i = 0; i < 4; ++i) sum += imp[i] = lights[size_t(i)].importance(p, n);
    if (!(sum > 0)) {
      for (int i = 0; i < 4; ++i) CHECK(bvh.pmf(p, n, i) == 0);
      continue;
    }
    for (int i = 0; i < 4; ++i) CHECK(bvh.pmf(p, n, i) == doctest::Approx(imp[i] / sum).epsilon(1e-5));
    ++compared;
  }
  CHECK(compared > 100);
}

TEST_CASE("light BVH: selection probabilities sum to 1 and match the sampled frequencies (chi-square)") {
  std::mt19937 rng(23);
  std::vector<int> group;
  const std::vector<LightBounds> lights = random_lights(rng, group);
  const LightBvh bvh(lights, group);
  std::uniform_real_distribution<float> U(-1, 1), U01(0, 1);
  CHECK(bvh.pmf({0, 0, 0}, {0, 1, 0}, 17) == 0);
  int tested = 0;
  for (int r = 0; r < 40; ++r) {
    const Vec3f p{5 * U(rng), 3 * U(rng), 5 * U(rng)};
    const Vec3f n = r % 5 == 0 ? Vec3f{0, 0, 0} : normalize({U(rng), U(rng), U(rng)});
    double sum = 0;
    std::vector<double> pmf(lights.size());
    for (size_t i = 0; i < lights.size(); ++i) sum += pmf[i] = bvh.pmf(p, n, int(i));
    float dummy = 0;
    if (sum == 0) {
      CHECK(bvh.sample(p, n, 0.5f, dummy) == -1);
      continue;
    }
    INFO("receiver " << r);
    REQUIRE(sum == doctest::Approx(1.0).epsilon(1e-4));
    if (r % 8 != 1) continue;
    // Chi-square of 200k samples against pmf.
    const int N = 200000;
    std::vector<double> count(lights.size(), 0.0);
    for (int k = 0; k < N; ++k) {
      float q = 0;
      const int l = bvh.sample(p, n, U01(rng), q);
      REQUIRE(l >= 0);
      REQUIRE(q == doctest::Approx(pmf[size_t(l)]).epsilon(1e-4));
      count[size_t(l)] += 1;
    }
    std::vector<double> expected(lights.size());
    for (size_t i = 0; i < expected.size(); ++i) expected[i] = pmf[i] * N;
    const auto [chi2, dof] = test::pooled_chi_square(count, expected);
    INFO("chi2 " << chi2 << " dof " << dof);
    CHECK(chi2 < test::chi2_quantile(dof, 4.75));
    ++tested;
  }
  CHECK(tested >= 3);
}

namespace {

// 64 small emissive quads (one mesh each, facing down) 2.5 m apart over
// 20 × 20 m at height 0.3, brightness varying 100×.
Scene many_lights() {
  Scene s;
  for (int k = 0; k < 64; ++k) {
    const float x = -8.75f + 2.5f * float(k % 8), z = -8.75f + 2.5f * float(k / 8), h = 0.1f;
    Mesh m;
    MeshPrimitive p;
    p.positions = {{x - h, 0.3f, z - h}, {x - h, 0.3f, z + h}, {x + h, 0.3f, z + h}, {x + h, 0.3f, z - h}};
    p.indices = {0, 3, 2, 0, 2, 1};  // front face down
    p.material = k;
    m.primitives.push_back(p);
    s.meshes.push_back(m);
    Material mat;
    const float strength = std::pow(100.0f, float((k * 37) % 64) / 63.0f);
    mat.emissive[0] = mat.emissive[1] = mat.emissive[2] = strength;
    s.materials.push_back(mat);
    Instance inst;
    inst.mesh = k;
    inst.set_transform(Mat4());
    s.instances.push_back(inst);
  }
  return s;
}

}  // namespace

TEST_CASE("light BVH: less noise than selection by power on far-apart lights, same mean") {
  const Scene scene = many_lights();
  test::SmoothUplifter up;
  const Illuminant il = illuminant("D65");
  const EmissionSpectrum emission(il);
  const SpectralContext ctx{&up, &emission};
  const LightSet bvh(scene, ctx, false, 0, nullptr, false, LightSelection::Bvh);
  const LightSet power(scene, ctx, false, 0, nullptr, false, LightSelection::Power);
  REQUIRE(bvh.triangle_count() == 128);
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> U(0, 1);
  const Vec3f n{0, 1, 0};
  double var_ratio_sum = 0;
  const int receivers = 12, N = 4000;
  for (int r = 0; r < receivers; ++r) {
    const Vec3f p{-9 + 18 * U(rng), 0, -9 + 18 * U(rng)};
    double mean[2] = {0, 0}, m2[2] = {0, 0};
    for (int s = 0; s < 2; ++s) {
      const LightSet& lights = s == 0 ? bvh : power;
      for (int k = 0; k < N; ++k) {
        const Wavelengths wl = Wavelengths::sample(U(rng));
        Spectral E;
        for (int j = 0; j < kSpectralSamples; ++j) E[j] = emission.at(wl.lambda[j]);
        LightSample ls;
        double y = 0;  // irradiance / E (no occluders)
        if (lights.sample(p, n, wl, E, U(rng), U(rng), U(rng), ls) && dot(ls.wi, n) > 0)
          y = double((ls.Li[0] + ls.Li[1] + ls.Li[2] + ls.Li[3]) / (E[0] + E[1] + E[2] + E[3])) *
              dot(ls.wi, n) / ls.pdf;
        mean[s] += y / N, m2[s] += y * y / N;
      }
    }
    const double var_b = m2[0] - mean[0] * mean[0], var_p = m2[1] - mean[1] * mean[1];
    INFO("receiver " << r << " mean bvh " << mean[0] << " power " << mean[1]);
    CHECK(std::abs(mean[0] - mean[1]) < 4 * std::sqrt((var_b + var_p) / N));
    var_ratio_sum += var_b / var_p;
  }
  const double ratio = var_ratio_sum / receivers;
  MESSAGE("many lights: mean variance BVH / power = " << ratio);
  CHECK(ratio < 0.5);
}
