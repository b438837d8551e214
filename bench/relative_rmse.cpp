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
// With --pixel-errors LIMIT instead of --region: a second line, the
// distribution of each pixel's own error (the per-pixel form's RMS over
// R, G, B): "P50 P90 P99 MAX SHARE_ABOVE_LIMIT" (adaptive sampling's
// kPixelCap · T, docs/measurements/adaptive-sampling.md), and a third,
// that of each 3×3 patch's RMS error: "P99 MAX SHARE_ABOVE_LIMIT".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "renderer/lights/environment_map.h"

int main(int argc, char** argv) {
  double box[4] = {0, 0, 1, 1};
  const bool region = argc == 5 && std::string(argv[3]) == "--region" &&
                      std::sscanf(argv[4], "%lf,%lf,%lf,%lf", &box[0], &box[1], &box[2], &box[3]) == 4;
  const bool pixel_errors = argc == 5 && std::string(argv[3]) == "--pixel-errors";
  if (argc != 3 && !region && !pixel_errors) {
    std::fprintf(stderr, "usage: bench_relative_rmse IMAGE.exr REFERENCE.exr [--region X0,Y0,X1,Y1 | --pixel-errors LIMIT]\n");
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
    if (pixel_errors) {
      const double limit = std::atof(argv[4]);
      std::vector<double> e(n / 3, 0.0);
      for (size_t i = 0; i < n; ++i) {
        const double d = (double(a.rgb[i]) - double(r.rgb[i])) / std::max(double(r.rgb[i]), 0.05 * mean[i % 3] + 1e-30);
        e[i / 3] += d * d / 3;
      }
      // and of each 3×3 patch's (RMS over its pixels): grain is seen as a patch
      const int w = a.width, h = a.height;
      std::vector<double> patch(e.size(), 0.0);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          double sum = 0;
          int k = 0;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
              if (x + dx >= 0 && y + dy >= 0 && x + dx < w && y + dy < h) sum += e[size_t((y + dy) * w + x + dx)], ++k;
          patch[size_t(y * w + x)] = std::sqrt(sum / k);
        }
      size_t above = 0, patch_above = 0;
      for (double& v : e) v = std::sqrt(v), above += v > limit;
      for (double v : patch) patch_above += v > limit;
      std::sort(e.begin(), e.end());
      std::sort(patch.begin(), patch.end());
      const auto q = [](const std::vector<double>& v, double f) { return v[std::min(v.size() - 1, size_t(f * double(v.size())))]; };
      std::printf("\n%.6f %.6f %.6f %.6f %.6f", q(e, 0.5), q(e, 0.9), q(e, 0.99), e.back(), double(above) / double(e.size()));
      std::printf("\n%.6f %.6f %.6f", q(patch, 0.99), patch.back(), double(patch_above) / double(patch.size()));
    }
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
