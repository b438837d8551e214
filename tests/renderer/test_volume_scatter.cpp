// KHR_materials_volume_scatter (renderer/shading/random_walk.h): the
// Henyey–Greenstein sampler against its mean cosine and density, the
// random walk's slab reflectance and transmittance against an analog
// (one wavelength at a time, rejection-sampled phase) walk written here,
// the furnace (a non-absorbing volume loses no energy, per lane), and the
// same through the path tracer: a scattering sphere in the white furnace.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "renderer/gltf/loader.h"
#include "renderer/integrator/path_integrator.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/lights/light_set.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/mesh_topology.h"
#include "renderer/scene/ray_tracer.h"
#include "renderer/shading/random_walk.h"
#include "d65_rig.h"
#include "test_support.h"
#include "uplift/illuminant.h"

using namespace prism;
using namespace prism::render;

namespace {

struct Tally {
  double r[4] = {0, 0, 0, 0}, t[4] = {0, 0, 0, 0}, r2[4] = {0, 0, 0, 0}, t2[4] = {0, 0, 0, 0};
  int n = 0;
  void add(bool reflected, const Spectral& w) {
    for (int j = 0; j < 4; ++j) {
      (reflected ? r : t)[j] += w[j];
      (reflected ? r2 : t2)[j] += double(w[j]) * w[j];
    }
  }
  double mean(const double* s, int j) const { return s[j] / n; }
  double err(const double* s, const double* s2, int j) const {
    const double m = s[j] / n;
    return std::sqrt(std::max(0.0, s2[j] / n - m * m) / n);
  }
};

// The slab z in [0, d], infinite in x and y, index-matched (no boundary
// reflection); light enters at z = 0 along +z. The walk under test: all 4
// lanes along one path, weighted by sample_free_flight.
Tally walk_slab(const ScatteringMedium& m, float d, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  Tally tally;
  tally.n = n;
  for (int i = 0; i < n; ++i) {
    Spectral beta[1] = {Spectral(1)}, lanes(0.25f);
    Vec3f p{0, 0, 0}, dir{0, 0, 1};
    for (int step = 0; step < 100000; ++step) {
      const float ts = dir.z > 0 ? (d - p.z) / dir.z : dir.z < 0 ? -p.z / dir.z : INFINITY;
      float t = 0;
      if (!sample_free_flight(m, 1, ts, U(rng), U(rng), lanes, beta, &t)) {
        tally.add(dir.z < 0, beta[0]);
        break;
      }
      p = p + dir * t;
      dir = sample_hg(dir, m.g, U(rng), U(rng));
    }
  }
  return tally;
}

// The reference: one wavelength, analog (distance from σ_t, survival with
// probability ρ, the phase by rejection from its density).
void analog_slab(float sigma_t, float albedo, float g, float d, int n, uint32_t seed, double& R, double& T) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double pmax = (1 - g * g) / std::pow(1 + g * g - 2 * std::abs(g), 1.5);
  R = T = 0;
  for (int i = 0; i < n; ++i) {
    double z = 0, mz = 1;  // position, direction cosine with +z
    for (;;) {
      const double t = -std::log(1 - U(rng)) / sigma_t;
      const double zn = z + mz * t;
      if (zn >= d) { T += 1; break; }
      if (zn <= 0) { R += 1; break; }
      z = zn;
      if (U(rng) >= albedo) break;  // absorbed
      double mu;
      for (;;) {
        mu = 2 * U(rng) - 1;
        if (U(rng) * pmax <= (1 - g * g) / std::pow(1 + g * g - 2 * g * mu, 1.5)) break;
      }
      const double phi = 2 * M_PI * U(rng);
      mz = mz * mu + std::sqrt(std::max(0.0, 1 - mz * mz)) * std::sqrt(std::max(0.0, 1 - mu * mu)) * std::cos(phi);
    }
  }
  R /= n, T /= n;
}

ScatteringMedium medium(const Spectral& sigma_t, const Spectral& albedo, float g) {
  ScatteringMedium m;
  m.sigma_t[0] = sigma_t;
  m.sigma_t_mean = sigma_t;
  m.sigma_s[0] = sigma_t * albedo;
  m.g = g;
  return m;
}

}  // namespace

TEST_CASE("Henyey-Greenstein: sampled directions have mean cosine g and the phase's density") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const Vec3f d = normalize(Vec3f{0.3f, -0.5f, 0.8f});
  for (float g : {-0.6f, 0.0f, 0.75f}) {
    const int n = 200000, bins = 20;
    std::vector<double> hist(bins, 0);
    double mean = 0;
    for (int i = 0; i < n; ++i) {
      const float mu = dot(d, sample_hg(d, g, U(rng), U(rng)));
      mean += mu / n;
      hist[size_t(std::min(bins - 1, int((mu + 1) * 0.5f * bins)))] += 1;
    }
    INFO("g " << g);
    CHECK(mean == doctest::Approx(g).epsilon(0).scale(1).epsilon(0.007));
    double chi2 = 0;
    for (int b = 0; b < bins; ++b) {
      // expected: n ∫ 2π p(μ) dμ over the bin (midpoint rule on 16 sub-steps)
      double e = 0;
      for (int k = 0; k < 16; ++k) {
        const double mu = -1 + 2.0 * (b + (k + 0.5) / 16) / bins;
        e += 2 * M_PI * hg_phase(float(mu), g) * (2.0 / bins / 16);
      }
      e *= n;
      chi2 += (hist[size_t(b)] - e) * (hist[size_t(b)] - e) / e;
    }
    CHECK(chi2 < test::chi2_quantile(bins - 1, 4.0));
  }
}

TEST_CASE("albedo inversion: 0 and 1 are fixed points, monotone, forward anisotropy raises it") {
  CHECK(single_scatter_albedo(0, 0) == 0.0f);
  CHECK(single_scatter_albedo(1, 0) == doctest::Approx(1.0).epsilon(1e-5));
  float prev = 0;
  for (float a = 0.05f; a <= 1.0f; a += 0.05f) {
    const float r = single_scatter_albedo(a, 0);
    CHECK(r >= prev);
    CHECK(r >= a);  // one scattering event keeps more than many
    prev = r;
  }
  CHECK(single_scatter_albedo(0.5f, 0.5f) > single_scatter_albedo(0.5f, 0.0f));  // forward scattering goes deeper
}

TEST_CASE("random walk: slab reflectance and transmittance per lane match an analog walk at each wavelength") {
  const Spectral sigma_t(2.0f, 4.0f, 1.0f, 3.0f), albedo(0.9f, 0.6f, 0.99f, 0.3f);
  const float g = 0.5f, d = 0.8f;
  const Tally w = walk_slab(medium(sigma_t, albedo, g), d, 200000, 11);
  for (int j = 0; j < 4; ++j) {
    double R, T;
    analog_slab(sigma_t[j], albedo[j], g, d, 200000, 100 + j, R, T);
    const double eR = std::sqrt(R * (1 - R) / 200000), eT = std::sqrt(T * (1 - T) / 200000);
    INFO("lane " << j << ": walk R " << w.mean(w.r, j) << " T " << w.mean(w.t, j) << ", analog R " << R << " T " << T);
    CHECK(std::abs(w.mean(w.r, j) - R) < 4.5 * std::hypot(w.err(w.r, w.r2, j), eR) + 1e-4);
    CHECK(std::abs(w.mean(w.t, j) - T) < 4.5 * std::hypot(w.err(w.t, w.t2, j), eT) + 1e-4);
  }
  // thin optical depth: single scattering dominates; unscattered transmission e^{-σ_t d} is a lower bound
  for (int j = 0; j < 4; ++j) CHECK(w.mean(w.t, j) > std::exp(-sigma_t[j] * d));
}

TEST_CASE("random walk furnace: a non-absorbing slab reflects and transmits all light, in every lane") {
  const Spectral sigma_t(0.5f, 2.0f, 6.0f, 1.0f);
  const Tally w = walk_slab(medium(sigma_t, Spectral(1.0f), -0.3f), 1.0f, 100000, 3);
  for (int j = 0; j < 4; ++j) {
    const double total = w.mean(w.r, j) + w.mean(w.t, j);
    const double err = std::hypot(w.err(w.r, w.r2, j), w.err(w.t, w.t2, j));
    INFO("lane " << j << ": R + T = " << total << " +- " << err);
    CHECK(std::abs(total - 1) < 5 * err + 2e-3);
  }
}

namespace {

struct SphereRig : test::D65Spectra {
  Scene scene;
  std::unique_ptr<RayTracer> tracer;
  std::unique_ptr<LightSet> lights;
  std::unique_ptr<PathIntegrator> integrator;
};

// The mean over the sphere's pixels of Y against the environment's Y.
double sphere_furnace(bool scatter, const float multiscatter[3], int spp, bool diffuse = false) {
  test::TempDir dir("volume_scatter_furnace");
  const std::string path = dir.write(
      "s.gltf", test::gltf_json(test::uv_sphere(1, 96, 48),
                                R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"roughnessFactor":0}})"));
  SphereRig rig;
  rig.scene = load_gltf(path);
  for (Material& m : rig.scene.materials) {
    m.transmission = diffuse ? 0.0f : 1.0f, m.thin_walled = false, m.roughness = 0, m.ior = 1.33f;
    if (diffuse) m.diffuse_transmission = 1, m.metallic = 0, m.roughness = 0.5f;  // KHR_materials_diffuse_transmission entry
    m.attenuation_distance = 0.5f;
    const float c[3] = {0.2f, 0.45f, 0.8f};  // extinction differs per wavelength
    for (int k = 0; k < 3; ++k) m.attenuation_color[k] = c[k], m.multiscatter_color[k] = multiscatter[k];
    m.volume_scatter = scatter;
    m.scatter_anisotropy = 0.4f;
  }
  mark_open_volumes(rig.scene);
  rig.tracer = std::make_unique<RayTracer>(rig.scene);
  rig.lights = std::make_unique<LightSet>(rig.scene, rig.ctx, true, 1.0f);
  rig.integrator = std::make_unique<PathIntegrator>(rig.scene, *rig.tracer, *rig.lights, rig.ctx, 64);
  RenderSettings s;
  s.width = s.height = 10;
  s.spp = spp;
  const Camera cam(frame_bounds(rig.scene.bounds, 1.0f), s.width, s.height);
  RenderStats stats;
  const Film film = render_image(*rig.integrator, cam, s, stats);
  double sum = 0, ref = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      Hit h;
      if (!rig.tracer->intersect(cam.generate(float(x) + 0.5f, float(y) + 0.5f), h)) continue;
      test::add_furnace_reference_y(ref, rig.emission, s, x, y);
      sum += film.pixel(x, y)[1];
    }
  return sum / ref;
}

}  // namespace

TEST_CASE("path tracer furnace: a non-absorbing scattering sphere behind a dielectric stays at the environment") {
  const float white[3] = {1, 1, 1};
  const double r = sphere_furnace(true, white, 256);
  MESSAGE("scattering sphere (multiscatter white, sigma_t from (0.2, 0.45, 0.8) at 0.5): furnace " << r);
  CHECK(r == doctest::Approx(1.0).epsilon(0.02).scale(0));
  // The same extinction as pure absorption loses most of the light: the
  // scattering above is what keeps it.
  const double a = sphere_furnace(false, white, 64);
  MESSAGE("the same extinction absorbing only: " << a);
  CHECK(a < 0.7);
  // Entered through KHR_materials_diffuse_transmission instead (the
  // boundary of the Cycles peer): its lobes keep energy only approximately
  // (the diffuse weight 1 - F(wo) averaged), so the bound is looser.
  const double dt = sphere_furnace(true, white, 128, true);
  MESSAGE("the same medium behind diffuse transmission: " << dt);
  CHECK(dt > 0.9);
  CHECK(dt < 1.02);
}
