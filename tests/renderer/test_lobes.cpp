// The lobes of the glTF BSDF composition (issue 13): the thin film against
// the closed-form Airy formula, chi-square of every new lobe's sampling
// against its pdf (over the whole sphere: transmission included),
// reciprocity of the reflection lobes, Monte Carlo albedo <= 1.
#include <doctest/doctest.h>

#include <complex>
#include <vector>

#include "renderer/bsdf/gltf_bsdf.h"
#include "renderer/bsdf/thin_film.h"
#include "renderer/scene/optics_catalogue.h"
#include "renderer/base/sampler.h"
#include "test_support.h"

using namespace prism::render;

namespace {

Vec3f wo_of(float cos_o) { return {std::sqrt(1 - cos_o * cos_o), 0, cos_o}; }

struct Named {
  const char* name;
  BsdfParams p;
  float cos_o;
};

BsdfParams glass(float roughness, float eta, bool thin = false) {
  BsdfParams p;
  p.metallic = 0, p.roughness = roughness, p.transmission = 1, p.thin_walled = thin, p.eta = Spectral(eta);
  return p;
}

std::vector<Named> configurations() {
  std::vector<Named> v;
  v.push_back({"rough glass entering", glass(0.5f, 1.5f), 0.7f});
  v.push_back({"rough glass leaving", glass(0.6f, 1.0f / 1.5f), 0.9f});
  v.push_back({"rough thin-walled glass", glass(0.5f, 1.5f, true), 0.5f});
  {
    BsdfParams p = glass(0.5f, 1.5f);
    p.transmission = 0.5f;  // half glass, half opaque dielectric
    p.base = Spectral(0.8f, 0.6f, 0.4f, 0.2f);
    v.push_back({"half transmissive", p, 0.6f});
  }
  {
    BsdfParams p;
    p.metallic = 0, p.roughness = 0.5f, p.base = Spectral(0.5f), p.sheen = Spectral(0.9f), p.sheen_max = 0.9f, p.sheen_roughness = 0.5f;
    v.push_back({"sheen over diffuse", p, 0.5f});
  }
  {
    BsdfParams p;
    p.metallic = 0, p.roughness = 0.8f, p.base = Spectral(0.7f), p.clearcoat = 1, p.clearcoat_roughness = 0.3f;
    v.push_back({"clearcoat over diffuse", p, 0.8f});
  }
  {
    BsdfParams p;
    p.metallic = 0, p.roughness = 0.8f, p.base = Spectral(0.7f), p.clearcoat = 1, p.clearcoat_roughness = 0.4f;
    p.clearcoat_normal = normalize(Vec3f{0.2f, 0.1f, 1});
    v.push_back({"clearcoat with its own normal", p, 0.8f});
  }
  {
    BsdfParams p;
    p.metallic = 0, p.roughness = 0.6f, p.base = Spectral(0.9f), p.diffuse_transmission = 0.6f,
    p.diffuse_transmission_color = Spectral(0.8f, 0.7f, 0.6f, 0.5f);
    v.push_back({"diffuse transmission", p, 0.4f});
  }
  {
    BsdfParams p;
    p.metallic = 1, p.roughness = 0.4f, p.anisotropy = 0.8f;
    v.push_back({"anisotropic metal", p, 0.6f});
  }
  {
    BsdfParams p;
    p.metallic = 1, p.roughness = 0.4f, p.conductor = true;
    for (int j = 0; j < 4; ++j) conductor_ior(find_conductor("Au"), 450.0f + 80.0f * float(j), p.conductor_eta[j], p.conductor_k[j]);
    v.push_back({"gold (measured eta, k)", p, 0.5f});
  }
  {
    BsdfParams p;
    p.metallic = 0.5f, p.roughness = 0.5f, p.base = Spectral(0.6f), p.iridescence = 1, p.film_ior = 1.8f, p.film_thickness = 350;
    p.lambda = Spectral(420, 500, 580, 660);
    v.push_back({"iridescent film", p, 0.7f});
  }
  {
    BsdfParams p;
    p.metallic = 0, p.roughness = 0.5f, p.base = Spectral(0.5f), p.tinted = true, p.specular_color = Spectral(1, 0.5f, 0.2f, 1),
    p.specular_color_max = 1, p.ior = 1.8f;
    v.push_back({"specular colour and IOR", p, 0.4f});
  }
  return v;
}

}  // namespace

TEST_CASE("thin film: Airy reflectance at normal and 45 degrees, 5 wavelengths, matches the closed form within 1%") {
  // Closed form for a dielectric film on a dielectric base (real
  // amplitudes; Born & Wolf 1.6 (58)): per polarisation
  //   R = (r12² + r23² + 2 r12 r23 cos 2δ) / (1 + r12² r23² + 2 r12 r23 cos 2δ).
  struct Film {
    double n2, n3, d;
  };
  for (const Film f : {Film{1.33, 1.0, 350}, Film{1.8, 1.5, 300}, Film{1.3, 1.5, 520}})
    for (double theta : {0.0, 45.0})
      for (double lambda : {420.0, 480.0, 540.0, 600.0, 660.0}) {
        const double c1 = std::cos(theta * M_PI / 180), s1 = std::sin(theta * M_PI / 180);
        const double c2 = std::sqrt(1 - s1 * s1 / (f.n2 * f.n2)), c3 = std::sqrt(1 - s1 * s1 / (f.n3 * f.n3));
        const double delta = 2 * M_PI * f.n2 * f.d * c2 / lambda;
        auto airy = [&](double r12, double r23) {
          const double c = std::cos(2 * delta);
          return (r12 * r12 + r23 * r23 + 2 * r12 * r23 * c) / (1 + r12 * r12 * r23 * r23 + 2 * r12 * r23 * c);
        };
        const double rs = airy((c1 - f.n2 * c2) / (c1 + f.n2 * c2), (f.n2 * c2 - f.n3 * c3) / (f.n2 * c2 + f.n3 * c3));
        const double rp = airy((f.n2 * c1 - c2) / (f.n2 * c1 + c2), (f.n3 * c2 - f.n2 * c3) / (f.n3 * c2 + f.n2 * c3));
        const double expected = 0.5 * (rs + rp);
        const float got = thin_film_reflectance(float(c1), float(lambda), float(f.n2), float(f.d), float(f.n3), 0);
        INFO("film " << f.n2 << " on " << f.n3 << " d " << f.d << " theta " << theta << " lambda " << lambda);
        CHECK(got == doctest::Approx(expected).epsilon(0.01).scale(0));
        // Through the BSDF: a smooth thin-walled iridescent glass reflects
        // exactly the film's reflectance (its delta reflection's weight).
        BsdfParams p = glass(0, float(f.n3), true);
        // The other lanes carry their own wavelengths (the film's colour is
        // per lane even where the glass does not disperse).
        p.iridescence = 1, p.film_ior = float(f.n2), p.film_thickness = float(f.d), p.lambda = Spectral(float(lambda));
        p.lambda[1] = 455, p.lambda[2] = 585, p.lambda[3] = 700;
        const GltfBsdf b(p);
        const Vec3f wo = wo_of(float(c1));
        const auto s = b.sample(wo, 0.0f, 0.5f, 0.5f);
        REQUIRE(s);
        REQUIRE(s->delta);
        REQUIRE(s->wi.z > 0);
        CHECK(s->f[0] * s->wi.z == doctest::Approx(expected).epsilon(0.01).scale(0));
        for (int j = 1; j < kSpectralSamples; ++j)
          CHECK(s->f[j] * s->wi.z ==
                doctest::Approx(thin_film_reflectance(float(c1), p.lambda[j], float(f.n2), float(f.d), float(f.n3), 0))
                    .epsilon(0.01)
                    .scale(0));
      }
  // Zero thickness: the base's own Fresnel.
  for (float c : {1.0f, 0.7f, 0.3f})
    CHECK(thin_film_reflectance(c, 500, 1.4f, 0, 1.5f, 0) == doctest::Approx(fresnel_dielectric(c, 1.5f)).epsilon(1e-4).scale(0));
}

namespace {

// Reflectance of one lossless film (index n2, thickness d nm) on a base of
// complex index n3 = η + i k, from the outside (index 1), by the
// characteristic-matrix method (Born & Wolf §1.6.2, eqs. 1.6 (35), (56);
// time dependence e^{−iωt}, so absorption is +i k): a different route from
// thin_film.cpp's summed Airy series, in double. Per polarisation the tilted
// admittances are Y = n cos θ (s) and n / cos θ (p); the film's matrix is
// [[cos δ, −i sin δ / Y2], [−i Y2 sin δ, cos δ]] with δ = 2π n2 d cos θ2 / λ, and
// r = (Y1 B − C) / (Y1 B + C), (B, C) = M (1, Y3).
double film_on_base_matrix(double cos1, double lambda, double n2, double d, std::complex<double> n3) {
  using C = std::complex<double>;
  const double s1sq = 1 - cos1 * cos1;
  const double cos2 = std::sqrt(1 - s1sq / (n2 * n2));
  const C cos3 = std::sqrt(C(1) - C(s1sq) / (n3 * n3));
  const double delta = 2 * M_PI * n2 * d * cos2 / lambda;
  double R = 0;
  for (const bool s : {true, false}) {
    const C y1 = s ? C(cos1) : C(1 / cos1), y2 = s ? C(n2 * cos2) : C(n2 / cos2), y3 = s ? n3 * cos3 : n3 / cos3;
    const C i(0, 1);
    const C m11 = std::cos(delta), m12 = -i * std::sin(delta) / y2, m21 = -i * y2 * std::sin(delta), m22 = std::cos(delta);
    const C b = m11 + m12 * y3, c = m21 + m22 * y3;
    R += 0.5 * std::norm((y1 * b - c) / (y1 * b + c));
  }
  return R;
}

}  // namespace

TEST_CASE("thin film on a metal base: the complex-IOR Airy reflectance matches the characteristic-matrix method") {
  // Per-wavelength η + i k of gold and of aluminium (rounded from the
  // usual tables; any conductor serves: the two methods are compared).
  struct Metal {
    const char* name;
    double lambda[5], eta[5], k[5];
  };
  const Metal metals[] = {
      {"gold", {420, 480, 540, 600, 660}, {1.46, 1.24, 0.47, 0.25, 0.17}, {1.95, 1.80, 2.40, 3.00, 3.60}},
      {"aluminium", {420, 480, 540, 600, 660}, {0.52, 0.68, 0.91, 1.20, 1.60}, {5.0, 5.7, 6.4, 7.2, 7.9}},
  };
  struct Film {
    double n2, d;
  };
  int checked = 0;
  double worst = 0;
  for (const Metal& m : metals)
    for (const Film f : {Film{1.33, 0}, Film{1.33, 250}, Film{1.8, 420}, Film{1.5, 800}})
      for (double theta : {0.0, 35.0, 70.0})
        for (int w = 0; w < 5; ++w) {
          const double c1 = std::cos(theta * M_PI / 180);
          const double want = film_on_base_matrix(c1, m.lambda[w], f.n2, f.d, {m.eta[w], m.k[w]});
          const float got = thin_film_reflectance(float(c1), float(m.lambda[w]), float(f.n2), float(f.d), float(m.eta[w]),
                                                  float(m.k[w]));
          INFO(std::string(m.name) << " film " << f.n2 << " d " << f.d << " theta " << theta << " lambda " << m.lambda[w]);
          CHECK(got == doctest::Approx(want).epsilon(0.003).scale(0));
          worst = std::max(worst, std::abs(got / want - 1));
          ++checked;
        }
  // d = 0 is the bare metal, whose Fresnel fresnel_conductor computes on its own.
  for (const Metal& m : metals)
    for (double theta : {0.0, 35.0, 70.0}) {
      const double c1 = std::cos(theta * M_PI / 180);
      CHECK(fresnel_conductor(float(c1), float(m.eta[2]), float(m.k[2])) ==
            doctest::Approx(film_on_base_matrix(c1, m.lambda[2], 1.4, 0, {m.eta[2], m.k[2]})).epsilon(0.003).scale(0));
    }
  MESSAGE(checked << " film-on-metal reflectances against the matrix method: worst relative error " << worst);
  // Through the BSDF: an iridescent prism:conductor metal at the smallest
  // roughness (the microfacet lobe is then a near-mirror: v·h = cos θ, the
  // masking term 1) weighs its sampled reflection by the film's reflectance
  // on the metal, each lane at its own wavelength and η + i k.
  for (const Metal& m : metals)
    for (double theta : {0.0, 50.0}) {
      BsdfParams p;
      p.base = Spectral(1.0f), p.metallic = 1, p.roughness = 0;
      p.conductor = true;
      p.iridescence = 1, p.film_ior = 1.33f, p.film_thickness = 380;
      for (int j = 0; j < kSpectralSamples; ++j) {
        p.lambda[j] = float(m.lambda[j + 1]);
        p.conductor_eta[j] = float(m.eta[j + 1]), p.conductor_k[j] = float(m.k[j + 1]);
      }
      const GltfBsdf b(p);
      const float c1 = float(std::cos(theta * M_PI / 180));
      const auto smp = b.sample(wo_of(c1), 0.0f, 0.5f, 0.5f);
      INFO(std::string(m.name) << " theta " << theta);
      REQUIRE(smp);
      REQUIRE(smp->pdf > 0);
      for (int j = 0; j < kSpectralSamples; ++j)
        CHECK(smp->f[j] * smp->wi.z / (smp->delta ? 1.0f : smp->pdf) ==
              doctest::Approx(film_on_base_matrix(c1, m.lambda[j + 1], 1.33, 380, {m.eta[j + 1], m.k[j + 1]}))
                  .epsilon(0.01)
                  .scale(0));
    }
}

TEST_CASE("every new lobe's sampling matches its pdf (chi-square over the sphere)") {
  constexpr int kTheta = 32, kPhi = 32;  // cos θ in [-1, 1]
  for (const Named& cfg : configurations()) {
    const GltfBsdf bsdf(cfg.p);
    const Vec3f wo = wo_of(cfg.cos_o);
    const int n = 300000;
    std::vector<double> observed(kTheta * kPhi + 1, 0.0);
    PixelSampler rng(11, 1, 0);
    for (int i = 0; i < n; ++i) {
      const auto s = bsdf.sample(wo, rng.next(), rng.next(), rng.next());
      if (!s) {
        observed.back() += 1;
        continue;
      }
      REQUIRE(!s->delta);
      const int bt = std::clamp(int((s->wi.z + 1) * 0.5f * kTheta), 0, kTheta - 1);
      float phi = std::atan2(s->wi.y, s->wi.x);
      if (phi < 0) phi += 2 * kPi;
      const int bp = std::min(kPhi - 1, int(phi / (2 * kPi) * kPhi));
      observed[size_t(bt * kPhi + bp)] += 1;
    }
    std::vector<double> expected(kTheta * kPhi + 1, 0.0);
    constexpr int kSub = 12;
    double total = 0;
    for (int bt = 0; bt < kTheta; ++bt)
      for (int bp = 0; bp < kPhi; ++bp) {
        double acc = 0;
        for (int i = 0; i < kSub; ++i)
          for (int j = 0; j < kSub; ++j) {
            const double ct = -1 + 2 * (bt + (i + 0.5) / kSub) / kTheta;
            const double ph = (bp + (j + 0.5) / kSub) / kPhi * 2 * M_PI;
            const double st = std::sqrt(std::max(0.0, 1 - ct * ct));
            acc += bsdf.pdf(wo, {float(st * std::cos(ph)), float(st * std::sin(ph)), float(ct)});
          }
        const double mass = acc / (kSub * kSub) * (2.0 / kTheta) * (2 * M_PI / kPhi);
        expected[size_t(bt * kPhi + bp)] = mass * n;
        total += mass;
      }
    expected.back() = std::max(0.0, 1.0 - total) * n;
    const prism::test::ChiSquare cs = prism::test::pooled_chi_square(observed, expected);
    const double chi2 = cs.chi2;
    const int dof = cs.dof;
    INFO(std::string(cfg.name) << ": chi2 " << chi2 << " dof " << dof << " pdf mass " << total);
    CHECK(total <= 1.0 + 1e-2);
    CHECK(chi2 < prism::test::chi2_quantile(dof, 4.0));
  }
}

TEST_CASE("new lobes: MC albedo <= 1, sample() agrees with eval() and pdf()") {
  for (const Named& cfg : configurations()) {
    const GltfBsdf bsdf(cfg.p);
    const Vec3f wo = wo_of(cfg.cos_o);
    PixelSampler rng(7, 0, 0);
    const int n = 200000;
    double sum[4] = {0, 0, 0, 0}, sum2 = 0;
    for (int i = 0; i < n; ++i) {
      const auto s = bsdf.sample(wo, rng.next(), rng.next(), rng.next());
      if (!s) continue;
      // Transmitted radiance carries 1/η²; energy is f |cos| η² there.
      const float eta2 = s->wi.z < 0 && !cfg.p.thin_walled && cfg.p.transmission > 0 ? cfg.p.eta[0] * cfg.p.eta[0] : 1.0f;
      for (int j = 0; j < 4; ++j) sum[j] += double(s->f[j]) * std::abs(s->wi.z) / s->pdf * eta2;
      sum2 += std::pow(double(s->f[0]) * std::abs(s->wi.z) / s->pdf * eta2, 2);
      if (i % 50 == 0) {
        CHECK(s->pdf == doctest::Approx(bsdf.pdf(wo, s->wi)).epsilon(1e-4).scale(0));
        const Spectral f = bsdf.eval(wo, s->wi);
        for (int j = 0; j < 4; ++j) CHECK(s->f[j] == doctest::Approx(f[j]).epsilon(1e-4).scale(0));
      }
    }
    const double sigma = std::sqrt(std::max(0.0, sum2 / n - (sum[0] / n) * (sum[0] / n)) / n);
    for (int j = 0; j < 4; ++j) {
      INFO(std::string(cfg.name) << " lane " << j << " albedo " << sum[j] / n);
      CHECK(sum[j] / n <= 1.0 + 4 * sigma + 2e-3);
      CHECK(sum[j] / n > 0.05);
    }
  }
}

TEST_CASE("reflection lobes are reciprocal: f(wo, wi) = f(wi, wo)") {
  std::vector<Named> lobes;
  for (const Named& c : configurations()) {
    const std::string n = c.name;
    if (n == "anisotropic metal" || n == "gold (measured eta, k)" || n == "rough glass entering") lobes.push_back(c);
  }
  {
    BsdfParams p;
    p.metallic = 1, p.roughness = 0.4f, p.base = Spectral(0.9f, 0.7f, 0.5f, 0.3f), p.iridescence = 1, p.film_ior = 1.5f,
    p.film_thickness = 400, p.lambda = Spectral(420, 500, 580, 660);
    lobes.push_back({"iridescent metal", p, 0});
  }
  PixelSampler rng(3, 0, 0);
  for (const Named& c : lobes) {
    const GltfBsdf a(c.p), b(c.p);  // two objects: each caches its own wo
    for (int i = 0; i < 500; ++i) {
      const Vec3f wo = sample_cosine_hemisphere(rng.next(), rng.next()), wi = sample_cosine_hemisphere(rng.next(), rng.next());
      const Spectral f1 = a.eval(wo, wi), f2 = b.eval(wi, wo);
      for (int j = 0; j < 4; ++j) {
        INFO(std::string(c.name));
        CHECK(f1[j] == doctest::Approx(f2[j]).epsilon(1e-4).scale(0));
      }
    }
  }
  // The sheen lobe alone.
  const SheenLobe sheen(0.4f);
  for (int i = 0; i < 500; ++i) {
    const Vec3f wo = sample_cosine_hemisphere(rng.next(), rng.next()), wi = sample_cosine_hemisphere(rng.next(), rng.next());
    CHECK(sheen.eval(wo, wi) == doctest::Approx(sheen.eval(wi, wo)).epsilon(1e-5).scale(0));
  }
  // Its tabulated albedo is its integral.
  for (float mu : {0.2f, 0.5f, 0.9f}) {
    double sum = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const Vec3f wi = sample_cosine_hemisphere(rng.next(), rng.next());
      sum += sheen.eval(wo_of(mu), wi) * kPi;
    }
    CHECK(sheen.albedo(mu) == doctest::Approx(sum / n).epsilon(0.02).scale(0));
  }
}

TEST_CASE("a BSDF with extensions copies, moves and assigns: every copy evaluates the same, the shared lobes live as long as one holder") {
  // The extension block is shared between copies with a count of its own
  // (gltf_bsdf.h); the sanitizer stage sees a count that frees too early or never.
  BsdfParams p;
  p.metallic = 0, p.roughness = 0.6f, p.base = Spectral(0.7f, 0.5f, 0.3f, 0.2f), p.clearcoat = 1, p.clearcoat_roughness = 0.3f;
  p.sheen = Spectral(0.5f), p.sheen_max = 0.5f, p.sheen_roughness = 0.4f;
  const Vec3f wo = wo_of(0.7f), wi = normalize(Vec3f{-0.3f, 0.2f, 0.8f});
  const Spectral f0 = GltfBsdf(p).eval(wo, wi);
  REQUIRE(f0.max() > 0);
  auto same = [&](const GltfBsdf& b) {
    const Spectral f = b.eval(wo, wi);
    for (int j = 0; j < kSpectralSamples; ++j) CHECK(f[j] == f0[j]);
  };
  std::vector<GltfBsdf> many;
  {
    const GltfBsdf original(p);
    GltfBsdf copy(original);
    same(copy);
    for (int i = 0; i < 20; ++i) many.push_back(copy);  // copies and moves on regrowth
    GltfBsdf moved(std::move(copy));
    same(moved);
    GltfBsdf assigned(Spectral(0.2f), 0, 1);
    assigned = moved;
    same(assigned);
    assigned = assigned;  // self-assignment keeps it
    same(assigned);
    GltfBsdf core(Spectral(0.2f), 0, 1);
    core = std::move(assigned);
    same(core);
  }
  // The holders above are gone; the vector's copies still hold the lobes.
  for (const GltfBsdf& b : many) same(b);
  many.erase(many.begin(), many.begin() + 10);
  for (const GltfBsdf& b : many) same(b);
}
