#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "uplift/builtin_data.h"
#include "uplift/fast_math.h"
#include "uplift/moments.h"
#include "uplift/spectra_csv.h"

using namespace prism;

namespace {

std::vector<SampledSpectrum> reflectance_set(const char* file) {
  const SpectraTable t = parse_spectra_csv(*builtin::find_file(file), file, SpectrumKind::Reflectance);
  std::vector<SampledSpectrum> out;
  for (size_t i = 0; i < t.names.size(); ++i) out.push_back(t.spectrum(i));
  return out;
}

// Moments of a reconstruction, integrated finely (piecewise linear through
// 20001 samples of the reconstructed signal).
std::vector<double> moments_of_reconstruction(const std::vector<double>& lagrange, int count) {
  const int n = 20001;
  std::vector<double> l(n), v(n);
  for (int i = 0; i < n; ++i) {
    l[i] = kLambdaMin + kLambdaRange * i / (n - 1);
    v[i] = evaluate_lagrange(lagrange.data(), static_cast<int>(lagrange.size()), phase_of(l[i]));
  }
  return trigonometric_moments(SampledSpectrum(l, v, Extrapolation::Hold), count);
}

}  // namespace

TEST_CASE("moment consistency: a reconstruction has the moments it was built from") {
  double worst = 0;
  for (const char* file : {"reflectances/colorchecker_n_ohta.csv", "reflectances/cie_ces99.csv"}) {
    for (const SampledSpectrum& s : reflectance_set(file)) {
      for (int count : {3, 8, 21}) {
        const std::vector<double> c = trigonometric_moments(s, count);
        const std::vector<double> back = moments_of_reconstruction(prepare_lagrange(c.data(), count), count);
        for (int j = 0; j < count; ++j) worst = std::max(worst, std::abs(back[j] - c[j]));
      }
    }
  }
  MESSAGE("worst moment mismatch: " << worst);
  CHECK(worst < 1e-6);
}

TEST_CASE("the Lagrange form equals the Herglotz form to 1e-6") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.14159265358979, 0.0);
  double worst = 0;
  for (const SampledSpectrum& s : reflectance_set("reflectances/cie_ces99.csv")) {
    for (int count : {2, 3, 5, 8, 13, 21, 32}) {
      const std::vector<double> c = trigonometric_moments(s, count);
      const HerglotzForm h = prepare_herglotz(c.data(), count);
      const std::vector<double> a = lagrange_multipliers(h);
      for (int k = 0; k < 50; ++k) {
        const double phi = u(rng);
        worst = std::max(worst, std::abs(evaluate_herglotz(h, phi) -
                                         evaluate_lagrange(a.data(), count, phi)));
      }
    }
  }
  MESSAGE("worst Herglotz/Lagrange difference: " << worst);
  CHECK(worst < 1e-6);
}

TEST_CASE("a constant spectrum reconstructs exactly constant") {
  for (double v : {0.001, 0.18, 0.5, 0.9, 0.999}) {
    GridSpectrum g;
    g.fill(v);
    for (int count : {1, 3, 8, 21}) {
      const std::vector<double> c = trigonometric_moments(g, count);
      CHECK(c[0] == doctest::Approx(v).epsilon(1e-12));
      for (int j = 1; j < count; ++j) CHECK(std::abs(c[j]) < 1e-12);
      const GridSpectrum r = reconstruct_on_grid(prepare_lagrange(c.data(), count));
      for (double x : r) CHECK(std::abs(x - v) < 1e-9);
    }
  }
}

TEST_CASE("random valid moment vectors reconstruct inside [0, 1], also in float") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::uniform_int_distribution<int> knots(2, 40);
  double worst_float = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = knots(rng);
    std::vector<double> l(n), v(n);
    for (int i = 0; i < n; ++i) {
      l[i] = kLambdaMin + kLambdaRange * i / (n - 1);
      // Extremes included: hard 0 and 1 plateaus are the hardest case.
      const double r = u01(rng);
      v[i] = r < 0.15 ? 0.0 : r > 0.85 ? 1.0 : u01(rng);
    }
    const int count = 1 + trial % 24;
    const std::vector<double> c = trigonometric_moments(SampledSpectrum(l, v, Extrapolation::Hold), count);
    const std::vector<double> a = prepare_lagrange(c.data(), count);
    std::vector<float> af(a.begin(), a.end());
    for (int i = 0; i < kGridCount; i += 3) {
      const double phi = phase_of(grid_lambda(i));
      const double g = evaluate_lagrange(a.data(), count, phi);
      REQUIRE(std::isfinite(g));
      CHECK(g >= 0.0);
      CHECK(g <= 1.0);
      float lam[4] = {float(grid_lambda(i)), float(grid_lambda(i)), float(grid_lambda(i)), float(grid_lambda(i))};
      float out[4];
      evaluate_lagrange4(af.data(), count, lam, out);
      CHECK(out[0] >= 0.0f);
      CHECK(out[0] <= 1.0f);
      worst_float = std::max(worst_float, std::abs(double(out[0]) - g));
    }
  }
  MESSAGE("worst float-vs-double evaluation difference: " << worst_float);
  // The random signals include hard 0/1 plateaus (huge multipliers, the
  // worst case for float); measured spectra stay far below this.
  CHECK(worst_float < 1e-3);
}

TEST_CASE("invalid moment vectors are rejected with a clear error") {
  // |c_1| larger than any signal in [0, 1] allows.
  const double bad[3] = {0.5, 0.9, 0.0};
  CHECK_THROWS_AS(prepare_lagrange(bad, 3), InvalidMoments);
  const double nan[2] = {0.5, std::nan("")};
  CHECK_THROWS_AS(prepare_lagrange(nan, 2), InvalidMoments);
  CHECK_THROWS_AS(prepare_lagrange(bad, 0), InvalidMoments);
  // c_0 outside (0, 1) is clamped: black and white stay usable.
  const double black[1] = {0.0};
  CHECK(evaluate_lagrange(prepare_lagrange(black, 1).data(), 1, -1.0) < 1e-6);
}

TEST_CASE("fast float atan and cosine match the library functions") {
  double worst_atan = 0, worst_cos = 0;
  for (double x = -200; x <= 200; x += 0.013)
    worst_atan = std::max(worst_atan, std::abs(double(fast::atan(float(x))) - std::atan(x)));
  for (double l = kLambdaMin; l <= kLambdaMax; l += 0.1)
    worst_cos = std::max(worst_cos, std::abs(double(fast::cos_phase(float(l))) - std::cos(phase_of(l))));
  CHECK(worst_atan < 3e-7);
  CHECK(worst_cos < 5e-7);
}

TEST_CASE("coefficient-count rule: smallest count from 4 meeting max ΔE under FL11, else 21 flagged") {
  // Bounded MESE is not a projection: the FL11 error is not monotone in the
  // count, so the rule takes the first count that meets the bound.
  std::map<int, int> histogram;
  double worst = 0;
  int insufficient = 0, total = 0;
  for (const char* file : {"reflectances/colorchecker_n_ohta.csv", "reflectances/cie_ces99.csv",
                           "reflectances/cornell_box.csv"}) {
    for (const SampledSpectrum& s : reflectance_set(file)) {
      const CoefficientChoice ch = choose_coefficient_count(s.on_grid(), 0.1);
      CHECK(ch.count >= 4);
      CHECK(ch.count <= 21);
      CHECK(static_cast<int>(ch.moments.size()) == ch.count);
      CHECK(ch.sufficient == (ch.delta_e <= 0.1));
      if (ch.sufficient) {
        // No smaller count met the bound.
        for (int n = 4; n < ch.count; ++n) {
          const CoefficientChoice fixed = choose_coefficient_count(s.on_grid(), 0.1, n, n);
          CHECK_FALSE(fixed.sufficient);
        }
      } else {
        CHECK(ch.count == 21);
        ++insufficient;
      }
      ++total;
      worst = std::max(worst, ch.delta_e);
      ++histogram[ch.sufficient ? ch.count : 99];
    }
  }
  std::string dist;
  for (auto [n, k] : histogram)
    dist += (n == 99 ? std::string(" >21:") : " |c|=" + std::to_string(n) + ":") + std::to_string(k);
  MESSAGE("coefficient counts:" << dist << "; " << insufficient << " of " << total
          << " need more than 21; worst FL11 ΔE00 at 21: " << worst);
  // Measured: most spectra meet 0.1 by 21 coefficients; those that do not
  // are reported (see uplift/MOMENTS.md). Guard against regressions.
  CHECK(insufficient * 2 < total);
}
