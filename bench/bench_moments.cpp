// Benchmark for moment-based spectra (issue 3): nanoseconds per
// 4-wavelength evaluation with the cached Lagrange form, with preparation
// on every call (as the paper's renderer did), and of the sigmoid model;
// microseconds per preparation. Prints a table.
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "uplift/builtin_data.h"
#include "uplift/moments.h"
#include "uplift/sigmoid.h"
#include "uplift/spectra_csv.h"

using namespace prism;
using Clock = std::chrono::steady_clock;

namespace {

volatile float g_sink;

template <class F>
double ns_per_call(F&& f, int iterations) {
  // Warm up, then take the best of 5 runs (least disturbed by the OS).
  for (int i = 0; i < iterations / 10 + 1; ++i) f(i);
  double best = 1e30;
  for (int run = 0; run < 5; ++run) {
    const auto t0 = Clock::now();
    for (int i = 0; i < iterations; ++i) f(i);
    const double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    best = std::min(best, ns / iterations);
  }
  return best;
}

}  // namespace

int main() {
  const SpectraTable t = parse_spectra_csv(*builtin::find_file("reflectances/cie_ces99.csv"),
                                           "cie_ces99.csv", SpectrumKind::Reflectance);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> ul(360.0f, 830.0f);
  std::vector<std::array<float, 4>> lambdas(1024);
  for (auto& l : lambdas) {
    const float h = ul(rng);
    for (int j = 0; j < 4; ++j) l[j] = 360.0f + std::fmod(h - 360.0f + j * 117.5f, 470.0f);
  }
  const float sig[3] = {-2.1f, 1.7f, 0.3f};
  const double sigmoid_ns = ns_per_call(
      [&](int i) {
        float out[4];
        evaluate_sigmoid4(sig, lambdas[i & 1023].data(), out);
        g_sink = out[0] + out[3];
      },
      2000000);

  std::printf("%-5s %14s %18s %22s %10s %15s %12s\n", "|c|", "cached ns/4λ", "cached+cos ns/4λ",
              "prepare-every-call ns", "speed-up", "sigmoid ns/4λ", "prepare µs");
  for (int count : {3, 4, 8, 16, 21}) {
    std::vector<std::vector<double>> moments;
    std::vector<std::vector<float>> cached;
    for (size_t s = 0; s < t.names.size(); ++s) {
      moments.push_back(trigonometric_moments(t.spectrum(s), count));
      const std::vector<double> a = prepare_lagrange(moments.back().data(), count);
      cached.emplace_back(a.begin(), a.end());
    }
    // Spectrum per iteration from a table, so no modulo sits in the loop.
    std::vector<const float*> spectrum_of(1024);
    for (int i = 0; i < 1024; ++i) spectrum_of[i] = cached[i % moments.size()].data();
    const size_t n = moments.size();
    const double cached_ns = ns_per_call(
        [&](int i) {
          float out[4];
          evaluate_lagrange4(spectrum_of[i & 1023], count, lambdas[i & 1023].data(), out);
          g_sink = out[0] + out[3];
        },
        1000000);
    std::vector<std::array<float, 4>> cosines(1024);
    for (int i = 0; i < 1024; ++i) cos_phase4(lambdas[i].data(), cosines[i].data());
    const double packet_ns = ns_per_call(
        [&](int i) {
          float out[4];
          evaluate_lagrange4_cos(spectrum_of[i & 1023], count, cosines[i & 1023].data(), out);
          g_sink = out[0] + out[3];
        },
        1000000);
    const double uncached_ns = ns_per_call(
        [&](int i) {
          // The paper's way: exponential moments and Levinson at every
          // lookup, then the Herglotz transform per wavelength.
          const HerglotzForm h = prepare_herglotz(moments[i % n].data(), count);
          float acc = 0;
          for (int j = 0; j < 4; ++j)
            acc += static_cast<float>(evaluate_herglotz(h, phase_of(double(lambdas[i & 1023][j]))));
          g_sink = acc;
        },
        100000);
    const double prep_ns = ns_per_call(
        [&](int i) {
          const std::vector<double> a = prepare_lagrange(moments[i % n].data(), count);
          g_sink = static_cast<float>(a[0]);
        },
        20000);
    std::printf("%-5d %14.1f %18.1f %22.1f %9.1fx %15.1f %12.2f\n", count, packet_ns, cached_ns,
                uncached_ns, uncached_ns / cached_ns, sigmoid_ns, prep_ns / 1000.0);
  }
  std::printf("\ncached = Lagrange multipliers (float, 4 lanes) with cos(phase) of the packet computed once per\n"
              "camera sample, as the renderer does; cached+cos = the same computing cos(phase) per call;\n"
              "speed-up = prepare-every-call / cached+cos; prepare-every-call = exponential moments +\n"
              "Levinson + Herglotz transform per lookup (double); sigmoid = JH19 sigma(c0 t^2 + c1 t + c2).\n");
  return 0;
}
