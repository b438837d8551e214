// bench_relative_rmse IMAGE.exr REFERENCE.exr: the relative RMSE of IMAGE
// against REFERENCE (bench/bench_convergence.sh), two ways, over every
// pixel and R, G, B:
//   global     sqrt(Σ (a − r)² / Σ r²)             (bright pixels weigh most)
//   per-pixel  sqrt(mean ((a − r) / max(r, 0.05 r̄))²)  (r̄: the channel's image mean;
//              the error adaptive sampling's threshold bounds, docs/adaptive-sampling.md)
// Prints "GLOBAL PER_PIXEL".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "renderer/lights/environment_map.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bench_relative_rmse IMAGE.exr REFERENCE.exr\n");
    return 2;
  }
  try {
    std::vector<std::string> warnings;
    const auto a = prism::render::read_environment_image(argv[1], warnings);
    const auto r = prism::render::read_environment_image(argv[2], warnings);
    if (a.width != r.width || a.height != r.height) {
      std::fprintf(stderr, "bench_relative_rmse: %s and %s differ in size\n", argv[1], argv[2]);
      return 2;
    }
    double num = 0, den = 0, mean[3] = {0, 0, 0}, rel = 0;
    const size_t n = a.rgb.size();
    for (size_t i = 0; i < n; ++i) {
      const double d = double(a.rgb[i]) - double(r.rgb[i]);
      num += d * d;
      den += double(r.rgb[i]) * double(r.rgb[i]);
      mean[i % 3] += double(r.rgb[i]) / double(n / 3);
    }
    for (size_t i = 0; i < n; ++i) {
      const double d = (double(a.rgb[i]) - double(r.rgb[i])) / std::max(double(r.rgb[i]), 0.05 * mean[i % 3] + 1e-30);
      rel += d * d / double(n);
    }
    std::printf("%.6f %.6f\n", den > 0 ? std::sqrt(num / den) : 0.0, std::sqrt(rel));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_relative_rmse: %s\n", e.what());
    return 2;
  }
  return 0;
}
