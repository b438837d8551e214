// Benchmark for cubes (issue 4): round-trip accuracy of 10,000 random sRGB
// colours through the built-in 64^3 sigmoid cube under D65 with coefficient
// and spectral interpolation, and nanoseconds per 4-wavelength lookup.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "uplift/colorimetry.h"
#include "uplift/evaluation.h"
#include "uplift/sigmoid_cube.h"
#include "uplift/uplifter.h"

using namespace prism;

int main() {
  const SpectrumToRgb to_rgb(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const Vec3& white = to_rgb.colorimeter().white();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> colours(10000);
  for (Vec3& c : colours) c = {u(rng), u(rng), u(rng)};
  std::printf("%-28s %10s %10s %10s %14s\n", "cube / interpolation", "mean ΔE", "p99 ΔE", "max ΔE", "ns per lookup");
  for (const char* name : {"builtin-sigmoid-srgb", "builtin-moment-srgb"}) {
    for (Interpolation mode : {Interpolation::Coefficients, Interpolation::Spectra}) {
      if (std::string(name).find("moment") != std::string::npos && mode == Interpolation::Coefficients) continue;
      const auto cube = load_uplifter(name, mode);
      std::vector<double> de;
      for (const Vec3& c : colours) {
        const GridSpectrum s = uplift_on_grid(*cube, c);
        de.push_back(ciede2000(xyz_to_lab(to_rgb.rgb_to_xyz(c), white), xyz_to_lab(to_rgb.colorimeter().xyz(s), white)));
      }
      std::sort(de.begin(), de.end());
      double mean = 0;
      for (double d : de) mean += d / de.size();
      // Lookup speed: best of 5 passes over the colours.
      std::vector<std::array<float, 3>> f(colours.size());
      for (size_t i = 0; i < colours.size(); ++i) f[i] = {float(colours[i][0]), float(colours[i][1]), float(colours[i][2])};
      const float lambda[4] = {412.3f, 529.8f, 647.3f, 764.8f};
      volatile float sink = 0;
      double best = 1e30;
      for (int pass = 0; pass < 5; ++pass) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int rep = 0; rep < 20; ++rep)
          for (const auto& c : f) {
            float out[4];
            cube->reflectance(c.data(), lambda, out);
            sink = sink + out[0];
          }
        best = std::min(best, std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
                                  (20.0 * f.size()));
      }
      std::printf("%-28s %10.4f %10.4f %10.4f %14.1f\n",
                  (std::string(name) + (mode == Interpolation::Coefficients ? " coeff" : " spectral")).c_str(), mean,
                  de[de.size() * 99 / 100], de.back(), best);
    }
  }
  std::printf("\n10,000 uniform random linear sRGB colours, round trip under D65 (the cubes' fitting illuminant).\n");
  return 0;
}
