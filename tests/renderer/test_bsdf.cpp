// The metallic-roughness BSDF: energy conservation and agreement of its
// sampling routine with its pdf (chi-square over a (cos θ, φ) grid).
#include <doctest/doctest.h>

#include <vector>

#include "renderer/bsdf/gltf_bsdf.h"
#include "renderer/base/sampler.h"
#include "test_support.h"

using namespace prism::render;

namespace {

struct Config {
  float base, metallic, roughness, specular, cos_o;
};

const Config kConfigs[] = {
    {1.0f, 0.0f, 1.0f, 0.0f, 0.7f},  // pure Lambertian
    {1.0f, 0.0f, 0.5f, 1.0f, 0.9f},  // white dielectric
    {1.0f, 0.0f, 0.1f, 1.0f, 0.3f},  // glossy dielectric, grazing
    {1.0f, 1.0f, 0.3f, 1.0f, 0.6f},  // white metal
    {0.8f, 1.0f, 0.05f, 1.0f, 0.95f},  // near-mirror metal
    {0.5f, 0.5f, 0.7f, 1.0f, 0.2f},
};

Vec3f wo_of(float cos_o) { return {std::sqrt(1 - cos_o * cos_o), 0, cos_o}; }

}  // namespace

TEST_CASE("each BSDF configuration conserves energy (MC albedo <= 1)") {
  for (const Config& c : kConfigs) {
    const GltfBsdf bsdf(Spectral(c.base), c.metallic, c.roughness, c.specular);
    const Vec3f wo = wo_of(c.cos_o);
    PixelSampler rng(7, 0, 0);
    const int n = 200000;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
      const auto s = bsdf.sample(wo, rng.next(), rng.next(), rng.next());
      const double v = s ? double(s->f[0]) * s->wi.z / s->pdf : 0.0;
      sum += v, sum2 += v * v;
    }
    const double mean = sum / n, sigma = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
    INFO("base " << c.base << " metallic " << c.metallic << " roughness " << c.roughness << " albedo " << mean);
    CHECK(mean <= 1.0 + 3 * sigma + 1e-3);
    CHECK(mean > 0.3);
    if (c.specular == 0 && c.metallic == 0) CHECK(mean == doctest::Approx(c.base).epsilon(1e-3));
  }
}

TEST_CASE("each BSDF configuration's MC albedo equals its quadrature (two-sided)") {
  // The albedo ∫ f cos θ dω by a deterministic midpoint rule over
  // (cos θ, φ) in the upper hemisphere (eval() only; 1024 × 1024 cells),
  // against the MC estimate through sample() (its weight f cos / pdf): the
  // two agree within 4σ of the MC and the quadrature's own error, for
  // lobes wide enough (roughness ≥ 0.3) for the grid to resolve them.
  for (const Config& c : kConfigs) {
    if (c.roughness < 0.3f) continue;
    const GltfBsdf bsdf(Spectral(c.base), c.metallic, c.roughness, c.specular);
    const Vec3f wo = wo_of(c.cos_o);
    const int m = 1024;
    double quad = 0;
    for (int i = 0; i < m; ++i) {
      const double mu = (i + 0.5) / m, st = std::sqrt(1 - mu * mu);
      for (int k = 0; k < m; ++k) {
        const double phi = 2 * M_PI * (k + 0.5) / m;
        const Vec3f wi{float(st * std::cos(phi)), float(st * std::sin(phi)), float(mu)};
        quad += double(bsdf.eval(wo, wi)[0]) * mu;
      }
    }
    quad *= 2 * M_PI / (double(m) * m);  // dω = dμ dφ
    PixelSampler rng(9, 0, 0);
    const int n = 400000;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
      const auto s = bsdf.sample(wo, rng.next(), rng.next(), rng.next());
      const double v = s && s->wi.z > 0 ? double(s->f[0]) * s->wi.z / s->pdf : 0.0;
      sum += v, sum2 += v * v;
    }
    const double mean = sum / n, sigma = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
    INFO("base " << c.base << " metallic " << c.metallic << " roughness " << c.roughness << " cos_o " << c.cos_o
                 << ": MC " << mean << " +- " << sigma << ", quadrature " << quad);
    CHECK(std::abs(mean - quad) < 4 * sigma + 5e-4);
    CHECK(sigma < 0.001);  // powered: the window is under 0.5% of the albedo
  }
}

// Lobes narrow enough to fall inside one bin make the bin-integration of
// the pdf inaccurate, so this test uses moderate roughness.
const Config kChi2Configs[] = {
    {1.0f, 0.0f, 1.0f, 0.0f, 0.7f}, {1.0f, 0.0f, 0.5f, 1.0f, 0.9f}, {1.0f, 0.0f, 0.3f, 1.0f, 0.3f},
    {1.0f, 1.0f, 0.3f, 1.0f, 0.6f}, {0.8f, 1.0f, 0.6f, 1.0f, 0.95f}, {0.5f, 0.5f, 0.7f, 1.0f, 0.2f},
};

TEST_CASE("BSDF sampling matches its pdf (chi-square)") {
  constexpr int kTheta = 16, kPhi = 32;
  for (const Config& c : kChi2Configs) {
    const GltfBsdf bsdf(Spectral(c.base), c.metallic, c.roughness, c.specular);
    const Vec3f wo = wo_of(c.cos_o);
    // Observed counts; bin by cos θ (uniform) and φ.
    const int n = 300000;
    std::vector<double> observed(kTheta * kPhi + 1, 0.0);
    PixelSampler rng(11, 1, 0);
    for (int i = 0; i < n; ++i) {
      const auto s = bsdf.sample(wo, rng.next(), rng.next(), rng.next());
      if (!s) {
        observed.back() += 1;
        continue;
      }
      const int bt = std::min(kTheta - 1, int(s->wi.z * kTheta));
      float phi = std::atan2(s->wi.y, s->wi.x);
      if (phi < 0) phi += 2 * kPi;
      const int bp = std::min(kPhi - 1, int(phi / (2 * kPi) * kPhi));
      observed[size_t(bt * kPhi + bp)] += 1;
    }
    // Expected counts: integrate the pdf over each bin (dω = d cosθ dφ).
    std::vector<double> expected(kTheta * kPhi + 1, 0.0);
    constexpr int kSub = 16;
    double total = 0;
    for (int bt = 0; bt < kTheta; ++bt)
      for (int bp = 0; bp < kPhi; ++bp) {
        double acc = 0;
        for (int i = 0; i < kSub; ++i)
          for (int j = 0; j < kSub; ++j) {
            const double ct = (bt + (i + 0.5) / kSub) / kTheta;
            const double ph = (bp + (j + 0.5) / kSub) / kPhi * 2 * M_PI;
            const double st = std::sqrt(std::max(0.0, 1 - ct * ct));
            acc += bsdf.pdf(wo, {float(st * std::cos(ph)), float(st * std::sin(ph)), float(ct)});
          }
        const double mass = acc / (kSub * kSub) * (1.0 / kTheta) * (2 * M_PI / kPhi);
        expected[size_t(bt * kPhi + bp)] = mass * n;
        total += mass;
      }
    expected.back() = std::max(0.0, 1.0 - total) * n;
    // Pool bins with small expectations, as the test requires.
    const prism::test::ChiSquare cs = prism::test::pooled_chi_square(observed, expected);
    const double chi2 = cs.chi2;
    const int dof = cs.dof;
    INFO("roughness " << c.roughness << " metallic " << c.metallic << " chi2 " << chi2 << " dof " << dof
                      << " pdf mass " << total);
    CHECK(total <= 1.0 + 1e-2);
    CHECK(chi2 < prism::test::chi2_quantile(dof, 4.0));  // ~3e-5 false-alarm rate
  }
}

TEST_CASE("eval_pdf gives exactly eval and pdf; sample's value and pdf are theirs") {
  PixelSampler rng(7, 0, 0);
  for (const Config& c : kConfigs) {
    const GltfBsdf bsdf(Spectral(c.base, 0.5f * c.base, 0.2f, 0.9f), c.metallic, c.roughness, c.specular);
    const Vec3f wo = wo_of(c.cos_o);
    for (int i = 0; i < 2000; ++i) {
      const float z = 2 * rng.next() - 1, phi = 2 * kPi * rng.next();
      const float r = std::sqrt(std::max(0.0f, 1 - z * z));
      const Vec3f wi{r * std::cos(phi), r * std::sin(phi), z};
      float p = -1;
      const Spectral f = bsdf.eval_pdf(wo, wi, p);
      const Spectral f2 = bsdf.eval(wo, wi);
      CHECK(p == bsdf.pdf(wo, wi));
      for (int j = 0; j < kSpectralSamples; ++j) CHECK(f[j] == f2[j]);
      if (const auto s = bsdf.sample(wo, rng.next(), rng.next(), rng.next())) {
        CHECK(s->pdf == bsdf.pdf(wo, s->wi));
        const Spectral fs = bsdf.eval(wo, s->wi);
        for (int j = 0; j < kSpectralSamples; ++j) CHECK(s->f[j] == fs[j]);
      }
    }
  }
}
