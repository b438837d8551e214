// bench_relative_rmse IMAGE.exr REFERENCE.exr: the relative RMSE of IMAGE
// against REFERENCE (bench/bench_convergence.sh), two ways, over every
// pixel and R, G, B:
//   global     sqrt(Σ (a − r)² / Σ r²)             (bright pixels weigh most)
//   per-pixel  sqrt(mean ((a − r) / max(r, 0.05 r̄))²)  (r̄: the channel's image mean;
//              the error adaptive sampling's threshold bounds, docs/adaptive-sampling.md)
//   region     with --region X0,Y0,X1,Y1 (fractions of the image, x right,
//              y down; a pixel counts when its centre is inside): the
//              global form over that rectangle only (the caustic regions of
//              scenes/convergence/regions.json: the error of the caustic's
//              light; the per-pixel form would be the fireflies' in its
//              dark surround)
// Prints "GLOBAL PER_PIXEL" or "GLOBAL PER_PIXEL REGION".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "renderer/lights/environment_map.h"

int main(int argc, char** argv) {
  double box[4] = {0, 0, 1, 1};
  const bool region = argc == 5 && std::string(argv[3]) == "--region" &&
                      std::sscanf(argv[4], "%lf,%lf,%lf,%lf", &box[0], &box[1], &box[2], &box[3]) == 4;
  if (argc != 3 && !region) {
    std::fprintf(stderr, "usage: bench_relative_rmse IMAGE.exr REFERENCE.exr [--region X0,Y0,X1,Y1]\n");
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
    std::printf("%.6f %.6f", den > 0 ? std::sqrt(num / den) : 0.0, std::sqrt(rel));
    if (region) {
      const auto inside = [&](size_t i) {
        const size_t p = i / 3;
        const double x = (double(p % size_t(a.width)) + 0.5) / a.width, y = (double(p / size_t(a.width)) + 0.5) / a.height;
        return x >= box[0] && x < box[2] && y >= box[1] && y < box[3];
      };
      double rnum = 0, rden = 0;
      size_t count = 0;
      for (size_t i = 0; i < n; ++i)
        if (inside(i)) {
          const double d = double(a.rgb[i]) - double(r.rgb[i]);
          rnum += d * d, rden += double(r.rgb[i]) * double(r.rgb[i]), count += i % 3 == 0;
        }
      if (count == 0) {
        std::fprintf(stderr, "\nbench_relative_rmse: the region %s holds no pixel centre\n", argv[4]);
        return 2;
      }
      std::printf(" %.6f", rden > 0 ? std::sqrt(rnum / rden) : 0.0);
    }
    std::printf("\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_relative_rmse: %s\n", e.what());
    return 2;
  }
  return 0;
}
