// The hero wavelength's number stratified over a pixel's samples
// (renderer/base/wavelength_sequence.h): uniform over pixels at every
// sample index (chi-square), one point per stratum in every aligned block
// of 2^m samples, the hero lane from the sampler's own number, and the
// variance it removes from a white surface's XYZ (unbiased).
#include <doctest/doctest.h>

#include <random>

#include "renderer/base/wavelength_distribution.h"
#include "renderer/base/wavelength_sequence.h"
#include "renderer/film/film.h"
#include "test_support.h"
#include "uplift/illuminant.h"

using namespace prism;
using namespace prism::render;

TEST_CASE("stratified wavelengths: u is uniform over pixels at every sample index (chi-square)") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  for (const uint32_t k : {0u, 1u, 2u, 7u, 100u, 65535u}) {
    const int bins = 256, pixels = 256 * 200;
    std::vector<double> observed(bins, 0.0), expected(bins, double(pixels) / bins);
    for (int p = 0; p < pixels; ++p) {
      const float u = stratified_wavelength_u(wavelength_scramble(5, uint64_t(p)), k, U(rng));
      REQUIRE(u >= 0.0f);
      REQUIRE(u < 1.0f);
      observed[size_t(std::min(int(u * bins), bins - 1))] += 1;
    }
    const auto pooled = test::pooled_chi_square(observed, expected);
    INFO("k " << k << ": chi2 " << pooled.chi2 << " dof " << pooled.dof);
    CHECK(pooled.dof > 200);
    CHECK(pooled.chi2 < test::chi2_quantile(pooled.dof, 4.0));
  }
}

TEST_CASE("stratified wavelengths: every aligned block of 2^m samples of a pixel fills the 2^m strata once") {
  for (uint64_t pixel : {0ull, 1ull, 77ull, 123456ull})
    for (int m = 1; m <= 10; ++m)
      for (uint32_t block : {0u, 1u, 5u}) {
        const uint32_t n = 1u << m, s = wavelength_scramble(9, pixel);
        std::vector<int> hit(n, 0);
        for (uint32_t k = block * n; k < (block + 1) * n; ++k) {
          // the wavelength set depends on 4u mod 1 only
          const float u = stratified_wavelength_u(s, k, 0.6f);
          hit[size_t(std::min(uint32_t(std::fmod(4.0 * double(u), 1.0) * n), n - 1))]++;
        }
        int bad = 0;
        for (int h : hit) bad += h != 1;
        INFO("pixel " << pixel << " m " << m << " block " << block);
        CHECK(bad == 0);
      }
  // The quadrant (the hero lane) is the sampler's number's.
  for (float r : {0.0f, 0.2f, 0.3f, 0.6f, 0.99f})
    CHECK(int(stratified_wavelength_u(wavelength_scramble(1, 2), 3, r) * 4) == int(r * 4));
}

TEST_CASE("stratified wavelengths: a white surface's XYZ under FL11, unbiased, with far less variance per pixel") {
  const Illuminant il = illuminant("FL11");
  const EmissionSpectrum e(il);
  const WavelengthDistribution d({&e});
  // 16 samples a pixel, 4000 pixels: the pixel means' relative variance,
  // stratified against independent u, and the mean over all.
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const int pixels = 4000, spp = 16;
  double var_s = 0, var_i = 0;
  Vec3 all_s{0, 0, 0}, all_i{0, 0, 0};
  std::vector<Vec3> means_s, means_i;
  for (int p = 0; p < pixels; ++p) {
    Vec3 ms{0, 0, 0}, mi{0, 0, 0};
    const uint32_t s = wavelength_scramble(2, uint64_t(p));
    for (int k = 0; k < spp; ++k) {
      for (int pass = 0; pass < 2; ++pass) {
        const Wavelengths wl = d.sample(pass == 0 ? stratified_wavelength_u(s, uint32_t(k), U(rng)) : U(rng));
        Spectral E;
        for (int j = 0; j < kSpectralSamples; ++j) E[j] = e.at(wl.lambda[j]);
        const Vec3 v = xyz_of_sample(E, wl);
        for (int c = 0; c < 3; ++c) (pass == 0 ? ms : mi)[c] += v[c] / spp;
      }
    }
    means_s.push_back(ms), means_i.push_back(mi);
    for (int c = 0; c < 3; ++c) all_s[c] += ms[c] / pixels, all_i[c] += mi[c] / pixels;
  }
  for (int p = 0; p < pixels; ++p)
    for (int c = 0; c < 3; ++c) {
      var_s += std::pow(means_s[size_t(p)][c] / all_s[c] - 1, 2) / pixels;
      var_i += std::pow(means_i[size_t(p)][c] / all_i[c] - 1, 2) / pixels;
    }
  // Unbiased: both means agree, and Y of the unit-luminance FL11 is 1.
  for (int c = 0; c < 3; ++c) CHECK(all_s[c] == doctest::Approx(all_i[c]).epsilon(0.003));
  CHECK(all_s[1] == doctest::Approx(1.0).epsilon(0.002));
  INFO("relative variance of a 16-sample pixel: stratified " << var_s << ", independent " << var_i);
  CHECK(var_s < 0.1 * var_i);
}
