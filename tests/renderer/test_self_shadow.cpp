// Shadow rays that skip their emitter's own geometry (issue 14's dense
// emitters): which meshes can never shadow their own light
// (mesh_topology.h), and that a skipped shadow ray is never one the emitter
// would have blocked.
#include <doctest/doctest.h>

#include <random>

#include "renderer/scene/ray_tracer.h"
#include "renderer/lights/light_set.h"
#include "renderer/scene/mesh_topology.h"
#include "test_support.h"
#include "uplift/illuminant.h"

using namespace prism;
using namespace prism::render;

namespace {

MeshPrimitive primitive(const test::TestMesh& m, Vec3f offset = {0, 0, 0}, bool flip = false) {
  MeshPrimitive p;
  for (size_t i = 0; i + 2 < m.positions.size(); i += 3)
    p.positions.push_back(Vec3f{m.positions[i], m.positions[i + 1], m.positions[i + 2]} + offset);
  p.indices = m.indices;
  if (flip)
    for (size_t t = 0; t + 2 < p.indices.size(); t += 3) std::swap(p.indices[t + 1], p.indices[t + 2]);
  return p;
}

SelfShadow classify(const MeshPrimitive& p) { return self_shadow({&p}); }

// An emissive mesh (material 0, one-sided unless double_sided) alone.
Scene emitter_scene(const MeshPrimitive& p, bool double_sided) {
  Scene s;
  Mesh m;
  m.primitives.push_back(p);
  m.primitives.back().material = 0;
  s.meshes.push_back(m);
  Material mat;
  mat.emissive[0] = mat.emissive[1] = mat.emissive[2] = 1;
  mat.double_sided = double_sided;
  s.materials.push_back(mat);
  Instance inst;
  inst.mesh = 0;
  inst.set_transform(Mat4());
  s.instances.push_back(inst);
  mark_self_shadowing(s);
  return s;
}

}  // namespace

TEST_CASE("self-shadowing: planar and closed convex meshes cannot shadow their own light, others can") {
  const test::TestMesh sphere = test::uv_sphere(1, 24, 12);  // poles and seam welded
  const SelfShadow out = classify(primitive(sphere));
  CHECK((out == SelfShadow::NeverFacingOut || out == SelfShadow::NeverFacingIn));
  const SelfShadow flipped = classify(primitive(sphere, {0, 0, 0}, true));
  CHECK((flipped == SelfShadow::NeverFacingOut || flipped == SelfShadow::NeverFacingIn));
  CHECK(flipped != out);
  CHECK(classify(primitive(test::quad(1))) == SelfShadow::Never);

  // A dent (one equator vertex pulled in): reflex edges.
  test::TestMesh dented = sphere;
  const size_t v = size_t(6 * 25 + 5);  // stack 6 of 12, slice 5
  for (int c = 0; c < 3; ++c) dented.positions[3 * v + size_t(c)] *= 0.7f;
  CHECK(classify(primitive(dented)) == SelfShadow::Possible);
  // Open: the upper half only.
  test::TestMesh half = sphere;
  half.indices.resize(half.indices.size() / 2);
  CHECK(classify(primitive(half)) == SelfShadow::Possible);
  // Two separate spheres in one primitive: closed and locally convex, not convex.
  MeshPrimitive two = primitive(sphere);
  const MeshPrimitive other = primitive(sphere, {3, 0, 0});
  const uint32_t base = uint32_t(two.positions.size());
  two.positions.insert(two.positions.end(), other.positions.begin(), other.positions.end());
  for (uint32_t i : other.indices) two.indices.push_back(base + i);
  CHECK(classify(two) == SelfShadow::Possible);
  // Half the triangles reversed: not consistently oriented.
  MeshPrimitive mixed = primitive(sphere);
  for (size_t t = 0; t + 2 < mixed.indices.size() / 2; t += 3) std::swap(mixed.indices[t + 1], mixed.indices[t + 2]);
  CHECK(classify(mixed) == SelfShadow::Possible);
}

TEST_CASE("self-shadowing: a shadow ray that skips its convex emitter is one the emitter would not block") {
  const test::TestMesh sphere = test::uv_sphere(0.5f, 64, 40);  // 5120 triangles: >= kMinShadowSkipTriangles
  test::SmoothUplifter up;
  const Illuminant il = illuminant("D65");
  const EmissionSpectrum emission(il);
  const SpectralContext ctx{&up, &emission};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> U(0, 1);
  for (const bool flip : {false, true})
    for (const bool double_sided : {false, true}) {
      const Scene scene = emitter_scene(primitive(sphere, {0, 0, 0}, flip), double_sided);
      REQUIRE(scene.instances[0].shadow_bit != 0);
      const RayTracer tracer(scene);
      const LightSet lights(scene, ctx, false, 0);
      int skipped = 0, tested = 0, unexpected = 0, rejected = 0;
      INFO("flip " << flip << " double-sided " << double_sided << " self-shadow " << int(scene.meshes[0].self_shadow));
      for (int k = 0; k < 4000; ++k) {
        const Vec3f p{4 * U(rng) - 2, 4 * U(rng) - 2, 4 * U(rng) - 2};
        if (length(p) < 0.55f) continue;
        const Wavelengths wl = Wavelengths::sample(U(rng));
        Spectral E;
        for (int j = 0; j < kSpectralSamples; ++j) E[j] = emission.at(wl.lambda[j]);
        LightSample ls;
        if (!lights.sample(p, {0, 0, 0}, wl, E, U(rng), U(rng), U(rng), ls)) {
          ++rejected;
          continue;
        }
        Ray shadow;
        shadow.o = p, shadow.d = ls.wi, shadow.tmax = ls.distance * (1 - 1e-3f);
        ++tested;
        if (ls.shadow_mask == ~0u) {
          // Kept: a sample on the far side: the back of a two-sided sphere,
          // which the near side blocks, or the inward front of a flipped
          // one-sided one, seen through the near side's culled back.
          // (On a two-sided sphere a sample just past the silhouette is
          // blocked beyond the shadow ray's end: a few in a thousand.)
          if (tracer.occluded(shadow) != double_sided) ++unexpected;
          continue;
        }
        ++skipped;
        CHECK(ls.shadow_mask == ~scene.instances[0].shadow_bit);
        CHECK_FALSE(tracer.occluded(shadow));  // unmasked: the sphere does not block it
        shadow.mask = ls.shadow_mask;
        shadow.tmax = INFINITY;  // masked, not even the far side
        CHECK_FALSE(tracer.occluded(shadow));
      }
      CHECK(tested + rejected > 2000);
      CHECK(unexpected <= tested / 200);
      if (!double_sided) {
        CHECK(tested > 2000);
        CHECK(skipped == (flip ? 0 : tested));  // one-sided: every sample faces out, or none does
      } else {
        // The far side from outside the body's bounds is rejected before a
        // shadow ray (sample_triangle: the near side would block it), so the
        // rays left are the near cap's, skipping the sphere, and the far
        // side's from points inside the bounds.
        CHECK(rejected > tested / 2);
        CHECK(skipped > tested * 3 / 4);
      }
    }
  // A dented emitter keeps every shadow ray.
  test::TestMesh dented = sphere;
  for (int c = 0; c < 3; ++c) dented.positions[3 * size_t(20 * 65 + 5) + size_t(c)] *= 0.7f;
  const Scene scene = emitter_scene(primitive(dented), false);
  CHECK(scene.instances[0].shadow_bit == 0);
  const LightSet lights(scene, ctx, false, 0);
  for (int k = 0; k < 200; ++k) {
    const Wavelengths wl = Wavelengths::sample(U(rng));
    Spectral E(1.0f);
    LightSample ls;
    if (lights.sample({0, 2, 0}, {0, 0, 0}, wl, E, U(rng), U(rng), U(rng), ls)) CHECK(ls.shadow_mask == ~0u);
  }
}

// A double-sided, opaque, closed convex emitter with the viewer outside
// (LightSet's viewer, light_set.h): its triangles enter the light BVH
// one-sided, facing out. From outside it then draws fewer triangles whose
// inner side faces the receiver, and its NEE irradiance stays what the
// two-sided BVH estimates (both unbiased; occlusion traced).
TEST_CASE("self-shadowing: a double-sided convex emitter seen from outside is sampled facing out, unbiased") {
  const test::TestMesh sphere = test::uv_sphere(0.5f, 64, 40);
  test::SmoothUplifter up;
  const Illuminant il = illuminant("D65");
  const EmissionSpectrum emission(il);
  const SpectralContext ctx{&up, &emission};
  for (const bool flip : {false, true}) {
    const Scene scene = emitter_scene(primitive(sphere, {0, 0, 0}, flip), true);
    const RayTracer tracer(scene);
    const Vec3f viewer{0, 0, 3};
    const LightSet two_sided(scene, ctx, false, 0);
    const LightSet outward(scene, ctx, false, 0, nullptr, false, LightSelection::Bvh, &viewer);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> U(0, 1);
    for (const Vec3f p : {Vec3f{0, -1.5f, 0}, Vec3f{1.2f, 0.3f, -0.8f}, Vec3f{0.2f, 2.5f, 0.4f}}) {
      const Vec3f n = normalize(-p);
      INFO("flip " << flip << " self-shadow " << int(scene.meshes[0].self_shadow) << " receiver " << p.x << "," << p.y
                   << "," << p.z);
      // The pmf of triangles whose inner side faces p.
      auto hidden_share = [&](const LightSet& l) {
        double share = 0;
        for (size_t i = 0; i < l.bvh_light_count(); ++i) {
          const size_t t = i * 3;
          const MeshPrimitive& m = scene.meshes[0].primitives[0];
          const Vec3f a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
          const Vec3f ng = cross(b - a, c - a);
          const bool inner_faces_p = (dot(ng, p - a) < 0) != flip;
          if (inner_faces_p) share += l.bvh_light_pmf(p, n, int(i));
        }
        return share;
      };
      const double h2 = hidden_share(two_sided), h1 = hidden_share(outward);
      INFO("pmf behind the body: two-sided " << h2 << ", outward " << h1);
      CHECK(h2 > 0.45);
      CHECK(h1 < h2);  // (the BVH's orientation cones are wide near its root: a far receiver gains little)
      // NEE irradiance, mean and standard error, both ways.
      auto irradiance = [&](const LightSet& l, double& se) {
        const int N = 20000;
        double s = 0, s2 = 0;
        for (int k = 0; k < N; ++k) {
          const Wavelengths wl = Wavelengths::sample(U(rng));
          Spectral E;
          for (int j = 0; j < kSpectralSamples; ++j) E[j] = emission.at(wl.lambda[j]);
          LightSample ls;
          double v = 0;
          if (l.sample(p, n, wl, E, U(rng), U(rng), U(rng), ls)) {
            Ray shadow;
            shadow.o = p, shadow.d = ls.wi, shadow.tmax = ls.distance * (1 - 1e-4f);
            shadow.mask = ls.shadow_mask;
            if (!tracer.occluded(shadow))
              v = double(ls.Li.average()) * std::max(0.0, double(dot(ls.wi, n))) / double(ls.pdf);
          }
          s += v, s2 += v * v;
        }
        const double mean = s / N;
        se = std::sqrt(std::max(0.0, s2 / N - mean * mean) / N);
        return mean;
      };
      double se2 = 0, se1 = 0;
      const double e2 = irradiance(two_sided, se2), e1 = irradiance(outward, se1);
      INFO("two-sided " << e2 << " +- " << se2 << ", outward " << e1 << " +- " << se1);
      CHECK(e1 > 0);
      CHECK(std::abs(e1 - e2) < 4 * std::sqrt(se1 * se1 + se2 * se2));
    }
    // The viewer inside the body: two-sided as before (its inner side is seen).
    const Vec3f centre{0, 0, 0};
    const LightSet inside(scene, ctx, false, 0, nullptr, false, LightSelection::Bvh, &centre);
    double sum = 0;
    for (size_t i = 0; i < inside.bvh_light_count(); ++i) sum += inside.bvh_light_pmf({0.1f, 0, 0}, {1, 0, 0}, int(i));
    CHECK(sum == doctest::Approx(1.0).epsilon(1e-3));
  }
}
