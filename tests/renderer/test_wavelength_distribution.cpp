// Light-driven hero wavelengths (renderer/base/wavelength_distribution.h):
// the sampled histogram against the density the sampler reports
// (chi-square, every lane), unbiased colorimetry under spiky illuminants,
// the variance it is there to remove, and compare passes' fixed distribution.
#include <doctest/doctest.h>

#include <cstring>
#include <random>

#include "renderer/base/wavelength_distribution.h"
#include "renderer/film/film.h"
#include "test_support.h"
#include "uplift/colorimetry.h"
#include "uplift/illuminant.h"
#include "uplift/uplifter.h"

using namespace prism;
using namespace prism::render;

namespace {

struct Emitters {
  std::vector<Illuminant> il;
  std::vector<EmissionSpectrum> em;
  std::vector<const EmissionSpectrum*> ptr;
  explicit Emitters(const std::vector<std::string>& names) {
    for (const std::string& n : names) il.push_back(illuminant(n));
    for (const Illuminant& i : il) em.emplace_back(i);
    for (const EmissionSpectrum& e : em) ptr.push_back(&e);
  }
};

// ∫ pdf over [a, b) by the midpoint rule (pdf is piecewise constant on
// cells far wider than the step, so this is exact to ~1e-6).
double mass(const WavelengthDistribution& d, double a, double b) {
  const int n = int((b - a) * 512);
  double m = 0;
  for (int i = 0; i < n; ++i) m += d.pdf(float(a + (i + 0.5) * (b - a) / n));
  return m * (b - a) / n;
}

// XYZ of the unit illuminant e through a distribution: the mean over
// stratified u of the film's estimator, and its per-sample relative variance.
struct Estimate {
  Vec3 xyz{0, 0, 0};
  // Σ_c Var(c) / mean(c)² over X, Y, Z of one sample (the 4 lanes), and
  // the same with second moments.
  double rel_var = 0, rel_m2 = 0;
};
template <class Sample>
Estimate estimate(const EmissionSpectrum& e, Sample sample, int n = 20000) {
  Estimate r;
  Vec3 s2{0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const Wavelengths wl = sample((float(i) + 0.5f) / float(n));
    Spectral E;
    for (int j = 0; j < kSpectralSamples; ++j) E[j] = e.at(wl.lambda[j]);
    const Vec3 v = xyz_of_sample(E, wl);
    for (int c = 0; c < 3; ++c) r.xyz[c] += v[c] / n;
    for (int c = 0; c < 3; ++c) s2[c] += v[c] * v[c] / n;
  }
  for (int c = 0; c < 3; ++c) {
    r.rel_m2 += s2[c] / (r.xyz[c] * r.xyz[c]);
    r.rel_var += s2[c] / (r.xyz[c] * r.xyz[c]) - 1;
  }
  return r;
}

const std::vector<std::vector<std::string>> kSets = {{"D65"}, {"A"}, {"FL11"}, {"LED-B1"}, {"D65", "FL11", "HP2"}};

}  // namespace

TEST_CASE("light-driven wavelengths: every lane's histogram matches the reported pdf (chi-square)") {
  for (const auto& names : kSets) {
    Emitters e(names);
    const WavelengthDistribution d(e.ptr);
    INFO("illuminants " << names[0] << (names.size() > 1 ? " +" : ""));
    CHECK(mass(d, kLambdaMin, kLambdaMax) == doctest::Approx(1.0).epsilon(1e-4));
    // 1 nm bins, 400k independent u per lane.
    const int bins = int(kLambdaRange);
    std::vector<double> expected(static_cast<size_t>(bins));
    for (int b = 0; b < bins; ++b) expected[size_t(b)] = mass(d, kLambdaMin + b, kLambdaMin + b + 1);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<float> U(0.0f, 1.0f);
    const int n = 400000;
    std::vector<std::vector<double>> observed(kSpectralSamples, std::vector<double>(size_t(bins), 0.0));
    int pdf_mismatch = 0;
    for (int i = 0; i < n; ++i) {
      const Wavelengths wl = d.sample(U(rng));
      for (int j = 0; j < kSpectralSamples; ++j) {
        REQUIRE(wl.lambda[j] >= kLambdaMin);
        REQUIRE(wl.lambda[j] <= kLambdaMax);
        // The pdf a lane carries is the density at its wavelength.
        pdf_mismatch += std::abs(wl.pdf[j] - d.pdf(wl.lambda[j])) > 1e-5f * wl.pdf[j];
        observed[size_t(j)][size_t(std::min(int(wl.lambda[j] - kLambdaMin), bins - 1))] += 1;
      }
    }
    CHECK(pdf_mismatch < n / 1000);  // a λ rounded onto a cell's edge (~1e-4 of lanes) reads its neighbour
    for (int j = 0; j < kSpectralSamples; ++j) {
      std::vector<double> exp_n(expected);
      for (double& x : exp_n) x *= n;
      // Not a structured binding: clang 14 refuses them inside doctest's
      // INFO, which captures by lambda.
      const auto pooled = test::pooled_chi_square(observed[size_t(j)], exp_n);
      const double chi2 = pooled.chi2;
      const int dof = pooled.dof;
      INFO("lane " << j << ": chi2 " << chi2 << " dof " << dof);
      CHECK(dof > 100);
      CHECK(chi2 < test::chi2_quantile(dof, 4.0));
    }
  }
}

TEST_CASE("light-driven wavelengths: the film's estimator gives every illuminant's white, alone and in a mixture") {
  const Observer& o = cie1931();
  for (const auto& names : kSets) {
    Emitters e(names);
    const WavelengthDistribution d(e.ptr);
    for (size_t k = 0; k < names.size(); ++k) {
      Vec3 white{0, 0, 0};
      for (int i = 0; i < kGridCount; ++i) {
        const double v = e.em[k].at(float(grid_lambda(i)));
        white[0] += v * o.x[size_t(i)], white[1] += v * o.y[size_t(i)], white[2] += v * o.z[size_t(i)];
      }
      const Estimate r = estimate(e.em[k], [&](float u) { return d.sample(u); });
      INFO(names[k] << " in a set of " << names.size());
      for (int c = 0; c < 3; ++c) CHECK(r.xyz[c] == doctest::Approx(white[c]).epsilon(0.002));
    }
  }
}

TEST_CASE("light-driven wavelengths: a spiky illuminant's white is estimated with far less variance") {
  // The fixed visual distribution against the light-driven one: the relative
  // variance of one sample's (4 stratified lanes) X, Y, Z of a white
  // surface, summed.
  for (const char* name : {"FL11", "LED-B1", "D65", "A"}) {
    Emitters one({name});
    const WavelengthDistribution alone(one.ptr);
    const double fixed = estimate(one.em[0], [](float u) { return Wavelengths::sample(u); }).rel_var;
    const Estimate light = estimate(one.em[0], [&](float u) { return alone.sample(u); });
    MESSAGE(std::string(name) << ": relative variance of a sample's XYZ, fixed " << fixed << ", light-driven "
                              << light.rel_var);
    if (std::string(name) == "FL11" || std::string(name) == "LED-B1") CHECK(light.rel_var < fixed / 4);
    CHECK(light.rel_var < fixed);
  }
}

TEST_CASE("light-driven wavelengths: a compare pass of several illuminants draws the fixed distribution, bit for bit") {
  Emitters pass({"D65", "FL11", "HP2"});
  const WavelengthDistribution d(pass.ptr);
  for (int i = 0; i < 1000; ++i) {
    const float u = (float(i) + 0.5f) / 1000.0f;
    const Wavelengths a = d.sample(u), b = Wavelengths::sample(u);
    CHECK(std::memcmp(&a, &b, sizeof a) == 0);
  }
}
