// Many-light selection (issue 14): the light BVH's probabilities sum to 1
// and match its sampling (chi-square); on far-apart lights it has less noise
// than selection by power.
#include <doctest/doctest.h>

#include <array>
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
    const test::ChiSquare cs = test::pooled_chi_square(count, expected);
    const double chi2 = cs.chi2;
    const int dof = cs.dof;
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
    const test::ChiSquare cs = test::pooled_chi_square(count, expected);
    const double chi2 = cs.chi2;
    const int dof = cs.dof;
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

namespace {

// A light for the brute-force check: a point light (omnidirectional) or a
// small triangle of known vertices, and its LightBounds as LightSet builds
// them (renderer/lights/light_set.cpp: a triangle's bounds hold its
// vertices, w its normal, cos_theta_o 1, cos_theta_e 0).
struct KnownLight {
  bool point = false, two_sided = false;
  Vec3f v[3];
  Vec3f normal;
};

// Whether light l sends any light to a receiver at p with normal n (n = 0:
// every direction), exactly: a point light when it is above the receiver's
// tangent plane; a planar triangle when p is on its emitting side and some
// vertex is above the tangent plane (the height over the plane is linear
// on the triangle, so its maximum is at a vertex). A relative margin keeps
// grazing configurations out of the comparison.
bool contributes(const KnownLight& l, const Vec3f& p, const Vec3f& n) {
  const float eps = 1e-3f;
  auto above = [&](const Vec3f& q) {
    const Vec3f d = q - p;
    return dot(n, n) == 0 || dot(d, n) > eps * std::sqrt(dot(d, d));
  };
  if (l.point) return above(l.v[0]);
  const Vec3f centroid = (l.v[0] + l.v[1] + l.v[2]) * (1.0f / 3.0f);
  const Vec3f to_p = p - centroid;
  const float side = dot(to_p, l.normal) / std::sqrt(dot(to_p, to_p));
  if (!(l.two_sided ? std::abs(side) > eps : side > eps)) return false;
  return above(l.v[0]) || above(l.v[1]) || above(l.v[2]);
}

}  // namespace

TEST_CASE("light BVH: every light that reaches a receiver has a non-zero probability there (brute force)") {
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> U(-1, 1), P(0.01f, 10);
  std::vector<KnownLight> known;
  std::vector<LightBounds> bounds;
  std::vector<int> group;
  for (int i = 0; i < 600; ++i) {
    KnownLight k;
    LightBounds b;
    const Vec3f c{6 * U(rng), 3 * U(rng), 6 * U(rng)};
    if (i < 40) {
      k.point = true;
      k.v[0] = c;
      b.bounds.extend(c);
      b.cos_theta_o = -1;
      b.cos_theta_e = 0;
      group.push_back(-1);
    } else {
      // Clusters of 20 triangles (a mesh each), sizes 1 cm to 40 cm.
      const float size = 0.01f + 0.2f * (U(rng) + 1);
      for (int j = 0; j < 3; ++j) k.v[j] = c + Vec3f{size * U(rng), size * U(rng), size * U(rng)};
      const Vec3f cr = cross(k.v[1] - k.v[0], k.v[2] - k.v[0]);
      if (!(dot(cr, cr) > 1e-12f)) continue;
      k.normal = normalize(cr);
      k.two_sided = i % 5 == 0;
      for (const Vec3f& v : k.v) b.bounds.extend(v);
      b.w = k.normal;
      b.cos_theta_o = 1;
      b.cos_theta_e = 0;
      b.two_sided = k.two_sided;
      group.push_back(i / 20);
    }
    b.phi = P(rng);
    known.push_back(k);
    bounds.push_back(b);
  }
  const LightBvh bvh(bounds, group);
  int receivers = 0, pairs = 0, contributing = 0, missed = 0;
  for (int r = 0; r < 400; ++r) {
    // Inside and around the lights' box, some points far outside it.
    const float s = r % 10 == 0 ? 6.0f : 1.3f;
    const Vec3f p{s * 6 * U(rng), s * 3 * U(rng), s * 6 * U(rng)};
    const Vec3f n = r % 7 == 0 ? Vec3f{0, 0, 0} : normalize({U(rng), U(rng), U(rng)});
    ++receivers;
    for (size_t i = 0; i < known.size(); ++i) {
      ++pairs;
      if (!contributes(known[i], p, n)) continue;
      ++contributing;
      if (!(bvh.pmf(p, n, int(i)) > 0)) {
        if (missed < 5) MESSAGE("receiver " << r << " light " << i << ": contributes, pmf 0");
        ++missed;
      }
    }
  }
  MESSAGE(receivers << " receivers x " << known.size() << " lights: " << contributing << " contributing pairs of "
                    << pairs << ", " << missed << " with pmf 0");
  CHECK(contributing > pairs / 4);
  CHECK(missed == 0);
}

namespace {

// ∫ cos θ dω over a planar polygon seen from p (normal n), the polygon
// entirely above p's tangent plane: Lambert's formula, ½ Σ β_i (n · u_i)
// over the edges, β_i the angle the edge subtends at p and u_i the unit
// normal of the plane through p and the edge (Arvo 1995, eq. 5). In double,
// with β from atan2: a far quad's edge subtends ~10⁻⁴ rad, which float's
// acos of a dot product near 1 cannot resolve.
double projected_solid_angle(const std::vector<Vec3f>& poly, const Vec3f& p, const Vec3f& n) {
  using D3 = std::array<double, 3>;
  auto sub = [](const Vec3f& a, const Vec3f& b) { return D3{double(a.x) - b.x, double(a.y) - b.y, double(a.z) - b.z}; };
  auto dotd = [](const D3& a, const D3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto crossd = [](const D3& a, const D3& b) {
    return D3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  const D3 nd{n.x, n.y, n.z};
  double sum = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const D3 a = sub(poly[i], p), b = sub(poly[(i + 1) % poly.size()], p), c = crossd(a, b);
    const double lc = std::sqrt(dotd(c, c));
    if (lc == 0) continue;
    sum += std::atan2(lc, dotd(a, b)) * dotd(nd, c) / lc;
  }
  return std::abs(sum) / 2;
}

}  // namespace

TEST_CASE("light BVH: the irradiance estimate matches quadrature within 1% at 2.5 x 10^5 samples") {
  const Scene scene = many_lights();
  test::SmoothUplifter up;  // white (1, 1, 1) uplifts to exactly 1
  const Illuminant il = illuminant("D65");
  const EmissionSpectrum emission(il);
  const SpectralContext ctx{&up, &emission};
  const LightSet bvh(scene, ctx, false, 0, nullptr, false, LightSelection::Bvh);
  std::mt19937 rng(37);
  std::uniform_real_distribution<float> U(0, 1);
  const Vec3f n{0, 1, 0};
  // 2.5·10⁵ samples: the estimate's σ is below 0.25% of the mean at every
  // receiver (checked), so the 1% window is at least 4σ.
  const int receivers = 8, N = 250000;
  double worst = 0;
  for (int r = 0; r < receivers; ++r) {
    const Vec3f p{-9 + 18 * U(rng), 0, -9 + 18 * U(rng)};
    // Quadrature: every quad's strength × its projected solid angle.
    double want = 0;
    for (size_t k = 0; k < scene.meshes.size(); ++k) {
      const MeshPrimitive& q = scene.meshes[k].primitives[0];
      want += double(scene.materials[k].emissive[0]) * projected_solid_angle(q.positions, p, n);
    }
    double mean = 0, m2 = 0;
    for (int k = 0; k < N; ++k) {
      const Wavelengths wl = Wavelengths::sample(U(rng));
      Spectral E;
      for (int j = 0; j < kSpectralSamples; ++j) E[j] = emission.at(wl.lambda[j]);
      LightSample ls;
      double y = 0;  // irradiance / E (no occluders)
      if (bvh.sample(p, n, wl, E, U(rng), U(rng), U(rng), ls) && dot(ls.wi, n) > 0)
        y = double((ls.Li[0] + ls.Li[1] + ls.Li[2] + ls.Li[3]) / (E[0] + E[1] + E[2] + E[3])) * dot(ls.wi, n) /
            ls.pdf;
      mean += y / N, m2 += y * y / N;
    }
    const double sigma = std::sqrt((m2 - mean * mean) / N);
    INFO("receiver " << r << " at (" << p.x << ", " << p.z << "): estimate " << mean << " +- " << sigma
                     << ", quadrature " << want);
    CHECK(sigma < 0.0025 * want);  // the 1% window is at least 4 sigma wide
    CHECK(std::abs(mean / want - 1) < 0.01);
    worst = std::max(worst, std::abs(mean / want - 1));
  }
  MESSAGE("BVH irradiance against quadrature, 8 receivers x 2.5x10^5 samples: worst " << 100 * worst << "%");
}
