// Transmission through the integrator (issue 13): glass in the white
// furnace (smooth: uniform within 1%; rough: against a microfacet random walk
// and the lobe against its closed form, both written here; dispersive:
// still unbiased with the hero-only weights), Beer–Lambert absorption of a
// slab per wavelength, and a prism's exit directions per wavelength
// against Snell's law with the Abbe-number IOR. Scenes are synthetic glTF
// meshes whose materials get their extension fields set in C++ (the glTF
// loader's job), so these tests check the renderer alone.
#include <doctest/doctest.h>

#include <functional>

#include "renderer/bsdf/dielectric.h"
#include "renderer/base/sampler.h"

#include "renderer/scene/camera.h"
#include "renderer/scene/ray_tracer.h"
#include "renderer/gltf/loader.h"
#include "renderer/integrator/path_integrator.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/lights/light_set.h"
#include "renderer/shading/material.h"
#include "renderer/scene/mesh_topology.h"
#include "renderer/scene/optics_catalogue.h"
#include "d65_rig.h"
#include "test_support.h"
#include "uplift/illuminant.h"

using namespace prism;
using namespace prism::render;

namespace {

struct Rig : test::D65Spectra {
  Scene scene;
  std::unique_ptr<RayTracer> tracer;
  std::unique_ptr<LightSet> lights;
  std::unique_ptr<PathIntegrator> integrator;
  Rig(const std::string& path, const std::function<void(Material&)>& set, int depth) {
    scene = load_gltf(path);
    for (Material& m : scene.materials) set(m);
    mark_open_volumes(scene);  // the loader's rule for the materials as set here
    build(true, depth);
  }
  // A scene built in the test; environment: the uniform one of luminance 1.
  Rig(Scene s, bool environment, int depth) : scene(std::move(s)) { build(environment, depth); }

 private:
  void build(bool environment, int depth) {
    tracer = std::make_unique<RayTracer>(scene);
    lights = std::make_unique<LightSet>(scene, ctx, environment, 1.0f);
    integrator = std::make_unique<PathIntegrator>(scene, *tracer, *lights, ctx, depth);
  }
};

const std::string kPlain = R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"roughnessFactor":0}})";

// A mesh of flat polygons (vertices counter-clockwise seen from outside).
void add_face(test::TestMesh& m, std::initializer_list<Vec3f> poly) {
  const std::vector<Vec3f> p(poly);
  const Vec3f n = normalize(cross(p[1] - p[0], p[2] - p[0]));
  const uint32_t base = uint32_t(m.positions.size() / 3);
  for (const Vec3f& v : p) {
    m.positions.insert(m.positions.end(), {v.x, v.y, v.z});
    m.normals.insert(m.normals.end(), {n.x, n.y, n.z});
  }
  for (uint32_t i = 1; i + 1 < p.size(); ++i) m.indices.insert(m.indices.end(), {base, base + i, base + i + 1});
}

test::TestMesh box(Vec3f lo, Vec3f hi) {
  test::TestMesh m;
  const float x0 = lo.x, y0 = lo.y, z0 = lo.z, x1 = hi.x, y1 = hi.y, z1 = hi.z;
  add_face(m, {{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}});  // +z
  add_face(m, {{x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}});  // -z
  add_face(m, {{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}});  // +x
  add_face(m, {{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}});  // -x
  add_face(m, {{x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}});  // +y
  add_face(m, {{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}});  // -y
  return m;
}

// Mean over the image (pixels whose camera ray hits the object) of the
// film's Y against the environment's Y through the same wavelength samples.
struct FurnaceResult {
  double ratio = 0, worst = 0;
};
FurnaceResult furnace(Rig& rig, int spp, bool per_pixel_check, int size = 16) {
  RenderSettings s;
  s.width = s.height = size;
  s.spp = spp;
  const Camera cam(frame_bounds(rig.scene.bounds, 1.0f), s.width, s.height);
  RenderStats stats;
  const Film film = render_image(*rig.integrator, cam, s, stats);
  double sum = 0, ref_sum = 0, worst = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      Hit h;
      if (!rig.tracer->intersect(cam.generate(float(x) + 0.5f, float(y) + 0.5f), h)) continue;
      double ref = 0;
      test::add_furnace_reference_y(ref, rig.emission, s, x, y);
      const double v = film.pixel(x, y)[1];
      sum += v, ref_sum += ref;
      if (per_pixel_check) worst = std::max(worst, std::abs(v / ref - 1));
    }
  return {sum / ref_sum, worst};
}

}  // namespace

TEST_CASE("white furnace: a smooth glass sphere stays uniform within 1%") {
  test::TempDir dir("glass_furnace");
  const std::string path = dir.write("s.gltf", test::gltf_json(test::uv_sphere(1, 128, 64), kPlain));
  Rig rig(path, [](Material& m) { m.transmission = 1, m.thin_walled = false, m.roughness = 0; }, 32);
  // Each sample is exact but for Russian roulette's noise (and the
  // faceted silhouette), hence many samples per pixel.
  const FurnaceResult r = furnace(rig, 1024, true, 12);
  INFO("mean ratio " << r.ratio << " worst pixel " << r.worst);
  CHECK(r.ratio == doctest::Approx(1.0).epsilon(0.01).scale(0));
  CHECK(r.worst < 0.01);
}

TEST_CASE("white furnace: a thin-walled smooth glass sphere (a bubble) and a dispersive one stay uniform") {
  test::TempDir dir("glass_furnace2");
  const std::string path = dir.write("s.gltf", test::gltf_json(test::uv_sphere(1, 128, 64), kPlain));
  {
    Rig rig(path, [](Material& m) { m.transmission = 1, m.roughness = 0, m.iridescence = 1, m.ior = 1.0f; }, 32);
    const FurnaceResult r = furnace(rig, 64, true);
    // The film's reflectance differs per wavelength, so lanes carry
    // different weights: uniform in expectation, noisier per pixel.
    INFO("thin walled: mean ratio " << r.ratio << " worst pixel " << r.worst);
    CHECK(r.ratio == doctest::Approx(1.0).epsilon(0.01).scale(0));
    CHECK(r.worst < 0.05);
  }
  {
    // Dispersion: the hero continues alone with weight 4 at each refraction
    // (without the 4 the sphere would darken to ~1/4).
    Rig rig(path, [](Material& m) { m.transmission = 1, m.thin_walled = false, m.roughness = 0, m.dielectric = find_dielectric("F2"); }, 32);
    const FurnaceResult r = furnace(rig, 256, false);
    INFO("dispersive: mean ratio " << r.ratio);
    CHECK(r.ratio == doctest::Approx(1.0).epsilon(0.02).scale(0));
  }
}

namespace {

// The rough dielectric interface's closed form, written here from the
// papers and not from renderer/bsdf/: GGX D (Walter et al. 2007, eq. 33),
// Smith Λ of GGX, the height-correlated masking-shadowing
// G2 = 1/(1 + Λ(wo) + Λ(wi)) (Heitz 2014), the exact unpolarised Fresnel
// factor. Per microfacet normal h seen from wo, a share F(wo·h) reflects to
// 2(wo·h)h − wo and 1 − F refracts (Snell); the ray leaves unmasked with
// probability G2/G1(wo). The albedo of f|cos| over directions is then an
// integral over h alone, with no Jacobian:
//   A(wo) = ∫ D_wo(h) G2/G1 [F 1{reflected up} + (1 − F) 1{refracted down} / η²] dh,
// D_wo(h) = G1(wo) (wo·h)+ D(h) / wo.z the visible normals, η = η below /
// η above, and 1/η² the radiance a refraction carries (the smooth limit:
// (1 − F)/η²). The h integral runs over ξ = ∫ D cos θ_h (GGX's CDF:
// tan²θ_h = α² ξ/(1 − ξ)) substituted ξ = 1 − t² (smooth at grazing h),
// and φ_h: D(h) dω_h = dξ dφ / (2π cos θ_h).
struct RoughDielectric {
  double alpha, eta;
  double lambda(double cos_t) const {
    const double t2 = (1 - cos_t * cos_t) / (cos_t * cos_t);
    return 0.5 * (-1 + std::sqrt(1 + alpha * alpha * t2));
  }
  static double fresnel(double ci, double eta) {
    const double s2t = (1 - ci * ci) / (eta * eta);
    if (s2t >= 1) return 1;
    const double ct = std::sqrt(1 - s2t);
    const double rs = (ci - eta * ct) / (ci + eta * ct), rp = (eta * ci - ct) / (eta * ci + ct);
    return 0.5 * (rs * rs + rp * rp);
  }
  // {reflected, transmitted} parts of A(wo), wo = (sin, 0, cos_o).
  std::pair<double, double> albedo(double cos_o, int m) const {
    const double so = std::sqrt(1 - cos_o * cos_o), lo = lambda(cos_o);
    double r = 0, t = 0;
    for (int i = 0; i < m; ++i) {
      const double tt = (i + 0.5) / m, xi = 1 - tt * tt, dxi = 2 * tt / m;
      const double tan2 = alpha * alpha * xi / (1 - xi), ch = 1 / std::sqrt(1 + tan2), sh = std::sqrt(1 - ch * ch);
      for (int k = 0; k < m; ++k) {
        const double phi = 2 * M_PI * (k + 0.5) / m;
        const double hx = sh * std::cos(phi), hy = sh * std::sin(phi), hz = ch;
        const double c = so * hx + cos_o * hz;  // wo·h
        if (c <= 0) continue;
        const double w = c / (cos_o * ch) * dxi / m;  // D_wo/G1 dω_h, the G1 cancelled by G2/G1
        const double F = fresnel(c, eta);
        const double rz = 2 * c * hz - cos_o;  // reflected
        if (rz > 0) r += w * F / (1 + lo + lambda(rz));
        const double s2t = (1 - c * c) / (eta * eta);
        if (s2t < 1) {
          const double ct = std::sqrt(1 - s2t);
          const double tz = -cos_o / eta + hz * (c / eta - ct);  // refracted
          if (tz < 0) t += w * (1 - F) / (1 + lo + lambda(-tz)) / (eta * eta);
        }
      }
    }
    return {r, t};
  }
};

}  // namespace

TEST_CASE("rough dielectric: the lobe's albedo (eval by quadrature, sample by MC) equals the Walter/Heitz closed form integrated here") {
  // Both sides of the interface (η = 1.5 from outside, 1/1.5 from inside,
  // where total internal reflection and the loss of single scattering are
  // largest), roughness 0.3 and 0.6, three angles. eval() is integrated over
  // the sphere of wi by a midpoint rule in (cos θ, φ), 512² per hemisphere;
  // sample()'s weights f|cos|/pdf are averaged over 2·10⁵ draws.
  for (const float rough : {0.3f, 0.6f})
    for (const float eta : {1.5f, 1.0f / 1.5f})
      for (const float cos_o : {0.95f, 0.6f, 0.25f}) {
        const float alpha = rough * rough;
        const GgxDistribution ggx = GgxDistribution::isotropic(alpha);
        DielectricLobe::Params p;
        p.eta = Spectral(eta);
        const DielectricLobe lobe(p, ggx, false);
        const Vec3f wo{std::sqrt(1 - cos_o * cos_o), 0, cos_o};
        const float lo = ggx.lambda(wo);
        // Not a structured binding: doctest's INFO captures it in a lambda, which clang 14 refuses.
        const std::pair<double, double> want_rt = RoughDielectric{alpha, eta}.albedo(cos_o, 512);
        const double want_r = want_rt.first, want_t = want_rt.second;
        const double want = want_r + want_t;
        const int m = 512;
        double quad_r = 0, quad_t = 0;
        for (int i = 0; i < m; ++i) {
          const double mu = (i + 0.5) / m, st = std::sqrt(1 - mu * mu);
          for (int k = 0; k < m; ++k) {
            const double phi = 2 * M_PI * (k + 0.5) / m;
            const float x = float(st * std::cos(phi)), y = float(st * std::sin(phi));
            quad_r += double(lobe.eval(wo, {x, y, float(mu)}, lo)[0]) * mu;
            quad_t += double(lobe.eval(wo, {x, y, -float(mu)}, lo)[0]) * mu;
          }
        }
        quad_r *= 2 * M_PI / (double(m) * m), quad_t *= 2 * M_PI / (double(m) * m);
        PixelSampler rng(11, 0, 0);
        const int n = 200000;
        double sum = 0, sum2 = 0;
        for (int i = 0; i < n; ++i) {
          BsdfSample bs;
          const float u0 = rng.next(), u1 = rng.next(), u2 = rng.next();
          const double v = lobe.sample(wo, u0, u1, u2, lo, bs) ? double(bs.f[0]) * std::abs(bs.wi.z) / bs.pdf : 0.0;
          sum += v, sum2 += v * v;
        }
        const double mc = sum / n, sigma = std::sqrt(std::max(0.0, sum2 / n - mc * mc) / n);
        INFO("roughness " << rough << " eta " << eta << " cos_o " << cos_o << ": closed form R " << want_r << " T " << want_t
                          << ", eval quadrature R " << quad_r << " T " << quad_t << ", sample MC " << mc << " +- " << sigma);
        CHECK(std::abs(quad_r - want_r) < 0.002 * want + 1e-4);
        CHECK(std::abs(quad_t - want_t) < 0.002 * want + 1e-4);
        CHECK(std::abs(mc - want) < 4 * sigma + 5e-4);
        CHECK(4 * sigma < 0.01 * want);  // powered for a 1% error
      }
}

namespace {

// The furnace of a rough glass unit sphere by a random walk written here:
// the analytic sphere, the camera's own rays (uniform jitter in the pixel,
// the film's box filter), and at each hit the microfacet model of
// RoughDielectric in energy form: h drawn from the visible normals D_wo
// (Heitz 2018's construction, written out), reflect with probability
// F(wo·h), else refract, the weight G2/G1(wo) (unmasked); a ray that
// leaves the sphere sees the environment (1), one that misses it too. Up to
// `depth` interactions, as the renderer. In a closed sphere the radiance
// factors 1/η² in and η² out cancel, so the energy walk is the radiance one.
struct WalkResult {
  double mean, se;
};
WalkResult rough_sphere_furnace(const Camera& cam, int size, int spp, double alpha, double eta_out, int depth,
                                const std::function<bool(int, int)>& pixel_used) {
  const RoughDielectric out{alpha, eta_out}, in{alpha, 1 / eta_out};
  PixelSampler rng(21, 0, 0);
  double sum = 0, sum2 = 0;
  long n = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      if (!pixel_used(x, y)) continue;
      for (int k = 0; k < spp; ++k, ++n) {
        const Ray ray = cam.generate(float(x) + rng.next(), float(y) + rng.next());
        double o[3] = {ray.o.x, ray.o.y, ray.o.z}, d[3] = {ray.d.x, ray.d.y, ray.d.z};
        const double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (double& v : d) v /= dl;
        const double bq = o[0] * d[0] + o[1] * d[1] + o[2] * d[2], cq = o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - 1;
        if (bq * bq - cq <= 0 || -bq - std::sqrt(bq * bq - cq) <= 0) {
          sum += 1, sum2 += 1;  // misses: the environment
          continue;
        }
        double p[3], t = -bq - std::sqrt(bq * bq - cq), w = 1;
        for (int i = 0; i < 3; ++i) p[i] = o[i] + t * d[i];
        bool escaped = false;
        for (int bounce = 0; bounce < depth && w > 0; ++bounce) {
          // The local frame: n towards wo's side.
          const double pd = p[0] * d[0] + p[1] * d[1] + p[2] * d[2];
          const bool inside = pd > 0;
          const RoughDielectric& m = inside ? in : out;
          double nz[3] = {p[0], p[1], p[2]};
          if (inside)
            for (double& v : nz) v = -v;
          double tx[3] = {1, 0, 0};
          if (std::abs(nz[0]) > 0.9) tx[0] = 0, tx[1] = 1;
          const double tn = tx[0] * nz[0] + tx[1] * nz[1] + tx[2] * nz[2];
          for (int i = 0; i < 3; ++i) tx[i] -= tn * nz[i];
          const double tl = std::sqrt(tx[0] * tx[0] + tx[1] * tx[1] + tx[2] * tx[2]);
          for (double& v : tx) v /= tl;
          const double ty[3] = {nz[1] * tx[2] - nz[2] * tx[1], nz[2] * tx[0] - nz[0] * tx[2], nz[0] * tx[1] - nz[1] * tx[0]};
          const double wo[3] = {-(d[0] * tx[0] + d[1] * tx[1] + d[2] * tx[2]), -(d[0] * ty[0] + d[1] * ty[1] + d[2] * ty[2]),
                                -(d[0] * nz[0] + d[1] * nz[1] + d[2] * nz[2])};
          // A visible normal (Heitz 2018), written out in double.
          const double a = m.alpha, u = rng.next();
          double vh[3] = {a * wo[0], a * wo[1], wo[2]};
          const double vl = std::sqrt(vh[0] * vh[0] + vh[1] * vh[1] + vh[2] * vh[2]);
          for (double& v : vh) v /= vl;
          const double lensq = vh[0] * vh[0] + vh[1] * vh[1];
          const double t1[3] = {lensq > 0 ? -vh[1] / std::sqrt(lensq) : 1, lensq > 0 ? vh[0] / std::sqrt(lensq) : 0, 0};
          const double t2[3] = {vh[1] * t1[2] - vh[2] * t1[1], vh[2] * t1[0] - vh[0] * t1[2], vh[0] * t1[1] - vh[1] * t1[0]};
          const double rr = std::sqrt(rng.next()), ph = 2 * M_PI * rng.next(), q1 = rr * std::cos(ph);
          const double sv = 0.5 * (1 + vh[2]), q2 = (1 - sv) * std::sqrt(1 - q1 * q1) + sv * rr * std::sin(ph);
          const double q3 = std::sqrt(std::max(0.0, 1 - q1 * q1 - q2 * q2));
          double h[3];
          for (int i = 0; i < 3; ++i) h[i] = q1 * t1[i] + q2 * t2[i] + q3 * vh[i];
          h[0] *= a, h[1] *= a, h[2] = std::max(1e-9, h[2]);
          const double hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
          for (double& v : h) v /= hl;
          const double c = wo[0] * h[0] + wo[1] * h[1] + wo[2] * h[2];
          if (c <= 0) break;
          const double F = RoughDielectric::fresnel(c, m.eta);
          double wi[3];
          if (u < F) {
            for (int i = 0; i < 3; ++i) wi[i] = 2 * c * h[i] - wo[i];
            if (wi[2] <= 0) break;
          } else {
            const double s2t = (1 - c * c) / (m.eta * m.eta), ct = std::sqrt(1 - s2t);
            for (int i = 0; i < 3; ++i) wi[i] = -wo[i] / m.eta + h[i] * (c / m.eta - ct);
            if (wi[2] >= 0) break;
          }
          w *= (1 + m.lambda(wo[2])) / (1 + m.lambda(wo[2]) + m.lambda(std::abs(wi[2])));  // G2/G1: unmasked
          for (int i = 0; i < 3; ++i) d[i] = wi[0] * tx[i] + wi[1] * ty[i] + wi[2] * nz[i];
          // Leaving the sphere: reflected outside or refracted from inside.
          if ((u < F) != inside) {
            escaped = true;
            break;
          }
          const double tt = -2 * (p[0] * d[0] + p[1] * d[1] + p[2] * d[2]);
          for (int i = 0; i < 3; ++i) p[i] += tt * d[i];
          const double pl = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
          for (double& v : p) v /= pl;
        }
        if (escaped) sum += w, sum2 += w * w;
      }
    }
  const double mean = sum / double(n);
  return {mean, std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean) / double(n))};
}

}  // namespace

TEST_CASE("white furnace: a rough glass sphere loses what the closed-form microfacet walk written here loses") {
  // Two-sided against rough_sphere_furnace (independent of renderer/bsdf,
  // renderer/integrator and Embree): single-scattering GGX loses energy at
  // every interaction, most from inside, where rough microfacets turn total
  // internal reflection into loss.
  test::TempDir dir("rough_furnace");
  const std::string path = dir.write("s.gltf", test::gltf_json(test::uv_sphere(1, 128, 64), kPlain));
  for (float r : {0.3f, 0.6f}) {
    Rig rig(path, [r](Material& m) { m.transmission = 1, m.thin_walled = false, m.roughness = r; }, 32);
    const FurnaceResult res = furnace(rig, 256, false);
    const Camera cam(frame_bounds(rig.scene.bounds, 1.0f), 16, 16);
    const WalkResult want = rough_sphere_furnace(cam, 16, 2048, double(r) * r, 1.5, 32, [&](int x, int y) {
      Hit h;
      return rig.tracer->intersect(cam.generate(float(x) + 0.5f, float(y) + 0.5f), h);
    });
    MESSAGE("rough glass sphere, roughness " << r << ": furnace mean " << res.ratio << ", closed-form walk " << want.mean
                                              << " +- " << want.se);
    CHECK(res.ratio <= 1.01);  // never gains energy
    // The render's noise is about the walk's at the same paths (128 spp:
    // about 3 se of the walk's 1024), plus the mesh's facets: within 1%
    // (measured: +0.1% at roughness 0.3, +0.45% at 0.6 with 512 spp).
    CHECK(std::abs(res.ratio - want.mean) < 0.01);
    CHECK(want.se < 0.0015);
  }
}

TEST_CASE("a slab transmits exp(-sigma_a d) per wavelength, sigma_a from the uplifted attenuation colour") {
  test::TempDir dir("slab");
  const float d = 0.37f, dist = 0.25f;
  const float color[3] = {0.9f, 0.5f, 0.2f};
  const std::string path = dir.write("slab.gltf", test::gltf_json(box({-5, -5, 0}, {5, 5, d}), kPlain));
  Rig rig(path,
          [&](Material& m) {
            m.transmission = 1, m.thin_walled = false, m.roughness = 0, m.ior = 1.0f;  // no Fresnel, no bending
            m.attenuation_distance = dist;
            for (int c = 0; c < 3; ++c) m.attenuation_color[c] = color[c];
          },
          8);
  for (float lambda : {420.0f, 480.0f, 540.0f, 600.0f, 660.0f}) {
    Wavelengths wl = Wavelengths::sample(0.3f);
    for (int j = 0; j < kSpectralSamples; ++j) wl.lambda[j] = lambda + 10.0f * float(j);
    Spectral T;
    rig.up.reflectance(color, wl.lambda, T.v.data());
    Ray ray;
    ray.o = {0.1f, 0.2f, 3.0f};
    ray.d = {0, 0, -1};
    PixelSampler sampler(5, 0, 0);
    uint64_t rays = 0;
    const Spectral L = rig.integrator->radiance(ray, wl, sampler, rays);
    for (int j = 0; j < kSpectralSamples; ++j) {
      const double expected = rig.emission.at(wl.lambda[j]) * std::exp(std::log(T[j]) / dist * d);
      INFO("lambda " << wl.lambda[j] << " T " << T[j]);
      CHECK(L[j] == doctest::Approx(expected).epsilon(0.01).scale(0));
    }
  }
}

// KHR_materials_volume's thickness (issue 13): a closed mesh gives the
// path length (thicknessFactor only switches the volume on), an open mesh
// cannot be entered and left, so it is the extension's thin-walled
// approximation: exp(-sigma_a t / cos theta_t) per crossing with t =
// thicknessFactor x texture G in mesh units (scaled by the node).
TEST_CASE("KHR_materials_volume thickness: closed meshes use the geometry, open ones the thin-walled approximation") {
  test::TempDir dir("thickness");
  const float dist = 0.25f, color[3] = {0.9f, 0.5f, 0.2f};
  auto material = [&](float thickness) {
    return std::string(R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"roughnessFactor":0},)") +
           R"("extensions":{"KHR_materials_transmission":{"transmissionFactor":1},"KHR_materials_ior":{"ior":1.0},)" +
           R"("KHR_materials_volume":{"thicknessFactor":)" + std::to_string(thickness) +
           R"(,"attenuationDistance":0.25,"attenuationColor":[0.9,0.5,0.2]}}})";
  };
  // What reaches the camera along ray (o, d) from the white environment, against E T^(len / dist).
  auto check = [&](Rig& rig, Vec3f o, Vec3f d, float len) {
    Wavelengths wl = Wavelengths::sample(0.3f);
    for (int j = 0; j < kSpectralSamples; ++j) wl.lambda[j] = 430.0f + 70.0f * float(j);
    Spectral T;
    rig.up.reflectance(color, wl.lambda, T.v.data());
    Ray ray;
    ray.o = o, ray.d = normalize(d);
    PixelSampler sampler(5, 0, 0);
    uint64_t rays = 0;
    const Spectral L = rig.integrator->radiance(ray, wl, sampler, rays);
    for (int j = 0; j < kSpectralSamples; ++j) {
      INFO("lambda " << wl.lambda[j] << " path " << len);
      CHECK(L[j] == doctest::Approx(rig.emission.at(wl.lambda[j]) * std::pow(double(T[j]), len / dist)).epsilon(0.01).scale(0));
    }
  };
  auto keep = [](Material&) {};
  SUBCASE("closed slab: the geometry's 0.37, not thicknessFactor 5") {
    Rig rig(dir.write("slab.gltf", test::gltf_json(box({-5, -5, 0}, {5, 5, 0.37f}), material(5.0f))), keep, 8);
    CHECK_FALSE(rig.scene.meshes[0].primitives[0].open_volume);
    check(rig, {0.1f, 0.2f, 3}, {0, 0, -1}, 0.37f);
  }
  SUBCASE("closed slab with thicknessFactor 0: thin walled, nothing absorbed") {
    Rig rig(dir.write("thin.gltf", test::gltf_json(box({-5, -5, 0}, {5, 5, 0.37f}), material(0.0f))), keep, 8);
    check(rig, {0.1f, 0.2f, 3}, {0, 0, -1}, 0.0f);
  }
  SUBCASE("open quad: thicknessFactor along the normal, / cos theta at 60 degrees, x node scale") {
    const std::string q = test::gltf_json(test::quad(5), material(0.3f));
    Rig rig(dir.write("quad.gltf", q), keep, 8);
    CHECK(rig.scene.meshes[0].primitives[0].open_volume);
    check(rig, {0.1f, 2, 0.2f}, {0, -1, 0}, 0.3f);
    check(rig, {0.1f, 2, 0.2f}, {std::sqrt(3.0f), -1, 0}, 0.6f);  // ior 1: theta_t = theta_i = 60 degrees
    Rig scaled(dir.write("quad2.gltf", test::gltf_json(test::quad(5), material(0.3f), "", R"([{"mesh":0,"scale":[1,2,1]}])")),
               keep, 8);
    check(scaled, {0.1f, 2, 0.2f}, {0, -1, 0}, 0.6f);
  }
  SUBCASE("open quad with a thickness texture: factor x G") {
    Rig rig(dir.write("quadt.gltf", test::gltf_json(test::quad(5), material(0.3f))), keep, 8);
    Image img;
    img.width = img.height = 1;
    img.codes8 = {0, 128, 0, 255};
    for (int i = 0; i < 256; ++i) img.lut_rgb.push_back(float(i) / 255), img.lut_alpha.push_back(float(i) / 255);
    rig.scene.images.push_back(img);
    rig.scene.materials[0].thickness_texture.image = int(rig.scene.images.size()) - 1;
    check(rig, {0.1f, 2, 0.2f}, {0, -1, 0}, 0.3f * 128.0f / 255.0f);
  }
}

TEST_CASE("a prism's exit direction per wavelength follows Snell's law with the Abbe IOR (within 0.1 degrees)") {
  test::TempDir dir("prism");
  // Apex angle 60°: a triangle (-1,0) (1,0) (0,√3) in xy, extruded along z.
  const float s3 = std::sqrt(3.0f), L = 2;
  test::TestMesh m;
  const Vec3f a0{-1, 0, -L}, b0{1, 0, -L}, c0{0, s3, -L}, a1{-1, 0, L}, b1{1, 0, L}, c1{0, s3, L};
  add_face(m, {a0, c0, b0});      // -z cap
  add_face(m, {a1, b1, c1});      // +z cap
  add_face(m, {a0, a1, c1, c0});  // left face
  add_face(m, {b0, c0, c1, b1});  // right face
  add_face(m, {a0, b0, b1, a1});  // bottom
  const std::string path = dir.write("prism.gltf", test::gltf_json(m, kPlain));
  const float ior = 1.5f, abbe = 40.0f;
  Rig rig(path, [&](Material& mm) { mm.transmission = 1, mm.thin_walled = false, mm.roughness = 0, mm.ior = ior, mm.dispersion = 20.0f / abbe; }, 8);
  const Material& mat = rig.scene.materials[0];
  // A horizontal-ish beam (20° up) onto the left face's middle.
  const Vec3f d0 = normalize(Vec3f{std::cos(0.349066f), std::sin(0.349066f), 0});
  const Vec3f target{-0.5f, 0.5f * s3, 0};
  Vec3f exits[5];
  int idx = 0;
  for (float lambda : {420.0f, 480.0f, 540.0f, 600.0f, 660.0f}) {
    Wavelengths wl = Wavelengths::sample(0.3f);
    for (int j = 0; j < kSpectralSamples; ++j) wl.lambda[j] = lambda + 50.0f * float(j);
    const Spectral E = unit_emission(rig.ctx, wl);
    Ray ray;
    ray.o = target - d0 * 2.5f;
    ray.d = d0;
    Spectral n_medium(1);
    for (int crossing = 0; crossing < 2; ++crossing) {
      Hit h;
      REQUIRE(rig.tracer->intersect(ray, h));
      const SurfacePoint sp = surface_point(rig.scene, h.instance, h.primitive, h.triangle, h.u, h.v);
      const Vec3f wo = -ray.d;
      const bool front = dot(sp.ng, wo) >= 0;
      REQUIRE(front == (crossing == 0));
      const Spectral n = material_ior(mat, wl);
      Spectral eta;
      for (int j = 0; j < kSpectralSamples; ++j) eta[j] = front ? n[j] : 1.0f / n[j];
      const ShadingPoint sh = shade(rig.scene, rig.ctx, sp, wo, wl, E, &eta);
      const auto bs = sh.bsdf.sample(sh.frame.to_local(wo), 0.99999f, 0.5f, 0.5f);  // the refraction
      REQUIRE(bs);
      CHECK(bs->delta);
      CHECK(bs->dispersive);
      REQUIRE(bs->wi.z < 0);
      ray.o = sp.p + ray.d * 1e-4f;
      ray.d = sh.frame.to_world(bs->wi);
      ray.o = sp.p + ray.d * 1e-4f;
    }
    // Snell's law in vector form, in double, with the extension's formula.
    const double nl = ior + (ior - 1.0) / abbe * (523655.0 / (double(lambda) * lambda) - 1.5168);
    auto snell = [](std::array<double, 2> d, std::array<double, 2> n, double eta) {  // n against d, eta = n1/n2
      const double c = -(d[0] * n[0] + d[1] * n[1]);
      const double k = 1 - eta * eta * (1 - c * c);
      const double t = eta * c - std::sqrt(k);
      return std::array<double, 2>{eta * d[0] + t * n[0], eta * d[1] + t * n[1]};
    };
    const std::array<double, 2> n_left{-std::sqrt(3.0) / 2, 0.5}, n_right{std::sqrt(3.0) / 2, 0.5};
    const auto inside = snell({std::cos(0.349066), std::sin(0.349066)}, n_left, 1.0 / nl);
    const auto out = snell(inside, {-n_right[0], -n_right[1]}, nl);
    const double dotp = (out[0] * ray.d.x + out[1] * ray.d.y) / std::hypot(out[0], out[1]);
    const double angle = std::acos(std::min(1.0, dotp)) * 180.0 / M_PI;
    INFO("lambda " << lambda << " n " << nl << " angle to Snell " << angle << " deg");
    CHECK(std::abs(ray.d.z) < 1e-5f);
    CHECK(angle < 0.1);
    exits[idx++] = ray.d;
  }
  // And the spectrum is spread: 420 nm leaves well away from 660 nm.
  CHECK(std::acos(dot(exits[0], exits[4])) * 180 / M_PI > 0.5);
}

namespace {
// A primitive from a TestMesh (optionally turned inside out).
MeshPrimitive primitive(const test::TestMesh& t, int material, bool inside_out) {
  MeshPrimitive p;
  for (size_t i = 0; i < t.positions.size(); i += 3) {
    p.positions.push_back({t.positions[i], t.positions[i + 1], t.positions[i + 2]});
    const float s = inside_out ? -1.0f : 1.0f;
    p.normals.push_back({s * t.normals[i], s * t.normals[i + 1], s * t.normals[i + 2]});
  }
  for (size_t i = 0; i < t.indices.size(); i += 3) {
    p.indices.insert(p.indices.end(), {t.indices[i], inside_out ? t.indices[i + 2] : t.indices[i + 1],
                                       inside_out ? t.indices[i + 1] : t.indices[i + 2]});
  }
  p.material = material;
  return p;
}

// The nested-media tests' mesh: a glass slab (material 0) z in [0, 0.3]
// and a liquid slab (material 1) z in [0.28, 0.72] overlapping it, plus
// with `lamp` a thin emitter slab (material 2) at z = -1; one instance.
void add_slabs(Scene& scene, bool lamp) {
  Mesh m;
  m.primitives.push_back(primitive(box({-5, -5, 0}, {5, 5, 0.3f}), 0, false));
  m.primitives.push_back(primitive(box({-4, -4, 0.28f}, {4, 4, 0.72f}), 1, false));
  if (lamp) m.primitives.push_back(primitive(box({-8, -8, -1.01f}, {8, 8, -1}), 2, false));
  for (const MeshPrimitive& p : m.primitives)
    for (const Vec3f& v : p.positions) m.bounds.extend(v);
  scene.meshes.push_back(m);
  Instance in;
  in.mesh = 0;
  in.set_transform(Mat4{});
  scene.instances.push_back(in);
  scene.bounds = m.bounds;
}
}  // namespace

TEST_CASE("nested media: liquid overlapping a glass, the medium entered last wins") {
  // Glass: a slab z in [0, 0.3]; liquid: z in [0.28, 0.72], overlapping the
  // glass by 0.02. IOR 1 everywhere (no Fresnel, no bending), so a ray
  // along -z sees only absorption: liquid over [0.72, 0.3], then glass
  // over [0.3, 0] — the overlap belongs to the glass, entered last (first
  // entered wins would give it to the liquid; popping the top medium at the
  // liquid's back face would give [0.28, 0] to the liquid). Three real
  // interfaces, so no Russian roulette: one sample is exact.
  Scene scene;
  Material glass, liquid;
  for (Material* m : {&glass, &liquid}) m->metallic = 0, m->roughness = 0, m->transmission = 1, m->thin_walled = false, m->ior = 1;
  glass.attenuation_distance = 1, glass.attenuation_color[0] = 0.9f, glass.attenuation_color[1] = 0.8f, glass.attenuation_color[2] = 0.7f;
  liquid.attenuation_distance = 0.5f, liquid.attenuation_color[0] = 0.8f, liquid.attenuation_color[1] = 0.3f, liquid.attenuation_color[2] = 0.1f;
  scene.materials = {glass, liquid};
  add_slabs(scene, false);
  Rig rig(std::move(scene), true, 16);
  Wavelengths wl = Wavelengths::sample(0.3f);
  for (int j = 0; j < kSpectralSamples; ++j) wl.lambda[j] = 430.0f + 70.0f * float(j);
  Spectral Tg, Tl;
  rig.up.reflectance(glass.attenuation_color, wl.lambda, Tg.v.data());
  rig.up.reflectance(liquid.attenuation_color, wl.lambda, Tl.v.data());
  Ray ray;
  ray.o = {0.2f, 0.1f, 3};
  ray.d = {0, 0, -1};
  PixelSampler sampler(1, 0, 0);
  uint64_t rays = 0;
  const Spectral L = rig.integrator->radiance(ray, wl, sampler, rays);
  for (int j = 0; j < kSpectralSamples; ++j) {
    const double expected = rig.emission.at(wl.lambda[j]) * std::exp(std::log(Tg[j]) / 1.0 * 0.30 + std::log(Tl[j]) / 0.5 * 0.42);
    INFO("lambda " << wl.lambda[j]);
    CHECK(L[j] == doctest::Approx(expected).epsilon(0.005).scale(0));
  }
}

TEST_CASE("nested media: the glass/liquid interface reflects with the IOR ratio, not as two air interfaces") {
  // Smooth, non-absorbing slabs along z, seen at normal incidence from above
  // against an emitter at z = -1 (no environment): liquid (1.333) over
  // z in [0.28, 0.72] overlapping glass (1.5) over [0, 0.3]. By the media
  // rule the ray crosses air/liquid, liquid/glass (R = ((1.5 - 1.333) /
  // 2.833)^2 = 0.35%) and glass/air; treating every surface against air
  // (as Cycles does) adds a liquid/air and an air/glass interface (2% and
  // 4% more reflection). The transmittance of the stack, inter-reflections
  // included (incoherent), is 0.9381 by the rule and 0.8889 against air;
  // 16384 paths estimate it within 0.2% (1 sigma), the check is 1%.
  Scene scene;
  Material glass, liquid, lamp;
  for (Material* m : {&glass, &liquid}) m->metallic = 0, m->roughness = 0, m->transmission = 1, m->thin_walled = false;
  glass.ior = 1.5f, liquid.ior = 1.333f;
  lamp.base_color[0] = lamp.base_color[1] = lamp.base_color[2] = 0, lamp.metallic = 0, lamp.roughness = 1;
  lamp.emissive[0] = lamp.emissive[1] = lamp.emissive[2] = 1;
  scene.materials = {glass, liquid, lamp};
  add_slabs(scene, true);
  Rig rig(std::move(scene), false, 64);
  // Incoherent transmittance of lossless interfaces (relative IORs, top to
  // bottom): each one adds T' = T t / (1 - R r), R = 1 - T the stack's
  // reflectance (the same from either side when nothing is absorbed).
  auto stack = [](std::initializer_list<double> etas) {
    double T = 1;
    for (double e : etas) {
      const double r = (e - 1) * (e - 1) / ((e + 1) * (e + 1));
      T = T * (1 - r) / (1 - (1 - T) * r);
    }
    return T;
  };
  const double rule = stack({1.333, 1.5 / 1.333, 1.5}), air = stack({1.333, 1.333, 1.5, 1.5});
  CHECK(rule == doctest::Approx(0.9381).epsilon(0.001));
  CHECK(air == doctest::Approx(0.8889).epsilon(0.001));
  Wavelengths wl = Wavelengths::sample(0.3f);
  for (int j = 0; j < kSpectralSamples; ++j) wl.lambda[j] = 430.0f + 70.0f * float(j);
  uint64_t rays = 0;
  Ray direct;  // beside the slabs, straight onto the emitter: its radiance
  direct.o = {6.5f, 6.5f, 3};
  direct.d = {0, 0, -1};
  PixelSampler s0(1, 0, 0);
  const Spectral Le = rig.integrator->radiance(direct, wl, s0, rays);
  const int n = 16384;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    Ray ray;
    ray.o = {0.2f, 0.1f, 3};
    ray.d = {0, 0, -1};
    PixelSampler sampler(7, 0, uint32_t(k));
    const Spectral L = rig.integrator->radiance(ray, wl, sampler, rays);
    for (int j = 0; j < kSpectralSamples; ++j) sum += L[j] / Le[j] / kSpectralSamples;
  }
  const double T = sum / n;
  INFO("transmittance " << T << ", by the rule " << rule << ", against air " << air);
  CHECK(T == doctest::Approx(rule).epsilon(0.01));
}

TEST_CASE("KHR_materials_unlit: the base colour is emitted under the illuminant, nothing scatters") {
  test::TempDir dir("unlit");
  const std::string path = dir.write("q.gltf", test::gltf_json(test::quad(5), kPlain));
  Rig rig(path, [](Material& m) { m.unlit = true, m.base_color[0] = m.base_color[1] = m.base_color[2] = 0.5f; }, 5);
  for (int k = 0; k < 16; ++k) {
    PixelSampler sampler(9, uint64_t(k), 0);
    const Wavelengths wl = Wavelengths::sample(sampler.next());
    Ray ray;
    ray.o = {0.1f * float(k % 4), 2, 0.1f * float(k / 4)};
    ray.d = normalize(Vec3f{0.1f, -1, 0.2f});
    uint64_t rays = 0;
    const Spectral L = rig.integrator->radiance(ray, wl, sampler, rays);
    for (int j = 0; j < kSpectralSamples; ++j) {
      const double e = 0.5 * rig.emission.at(wl.lambda[j]);
      CHECK(std::abs(L[j] - e) <= 1e-5 * e + 1e-12);
    }
  }
}

TEST_CASE("an opaque scene renders bitwise the same through the path code for transmissive scenes") {
  // MultiChannelPathIntegrator traces a scene with no transmitting material by an
  // instantiation without the media and interface bookkeeping (integrator.h).
  // An unused glass material switches the full one on: the same image.
  test::TempDir dir("opaque_paths");
  // Emissive, so that the inside of the closed room is lit.
  const std::string grey =
      R"({"pbrMetallicRoughness":{"baseColorFactor":[0.7,0.5,0.3,1],"metallicFactor":0.3,"roughnessFactor":0.4},)"
      R"("emissiveFactor":[0.2,0.2,0.2]})";
  // A sphere in a closed room whose walls face inwards (the camera outside
  // sees through the near walls' culled backs): paths bounce between them,
  // past the depth where Russian roulette starts.
  test::TestMesh m = test::uv_sphere(1, 32, 16);
  test::TestMesh room = box({-3, -3, -3}, {3, 3, 3});
  for (size_t t = 0; t < room.indices.size(); t += 3) std::swap(room.indices[t + 1], room.indices[t + 2]);
  for (float& n : room.normals) n = -n;
  const uint32_t base = uint32_t(m.positions.size() / 3);
  m.positions.insert(m.positions.end(), room.positions.begin(), room.positions.end());
  m.normals.insert(m.normals.end(), room.normals.begin(), room.normals.end());
  for (uint32_t i : room.indices) m.indices.push_back(base + i);
  const std::string path = dir.write("room.gltf", test::gltf_json(m, grey));
  auto render = [&](bool with_glass) {
    Scene scene = load_gltf(path);
    if (with_glass) {
      Material glass;
      glass.transmission = 1;
      scene.materials.push_back(glass);
    }
    Rig rig(std::move(scene), true, 5);
    RenderSettings s;
    s.width = 24, s.height = 16, s.spp = 8;
    const Camera cam(frame_bounds(rig.scene.bounds, 1.0f), s.width, s.height);
    RenderStats stats;
    return render_image(*rig.integrator, cam, s, stats);
  };
  const Film opaque = render(false), full = render(true);
  REQUIRE(opaque.xyz.size() == full.xyz.size());
  double sum = 0;
  for (float v : opaque.xyz) sum += v;
  CHECK(sum > 0);
  CHECK(std::memcmp(opaque.xyz.data(), full.xyz.data(), opaque.xyz.size() * sizeof(float)) == 0);
}
