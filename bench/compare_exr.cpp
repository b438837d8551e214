// bench_compare_exr A.exr B.exr [--block N]: mean CIEDE2000 between two
// linear sRGB-primaries OpenEXR images (prism against the Cycles peer of
// bench/blender/blender_envmap.py), over N×N-pixel block means (default 4).
// Lab white: D65 with Y_n = L̄_B / 0.18, L̄_B the log-average luminance of B
// (the exposure prism's auto-exposed preview would show B at), so ΔE is
// judged at the image's display brightness. Also prints the ratio of mean
// luminances (the balance) and the mean per-channel ratios.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "renderer/lights/environment_map.h"
#include "uplift/colorimetry.h"

namespace {

struct Image {
  int w = 0, h = 0;
  std::vector<double> rgb;
};

// Float R, G, B through the environment-map reader (half would overflow
// above 65504); non-finite or negative values count as 0.
Image read(const char* path) {
  std::vector<std::string> warnings;
  const prism::render::EnvironmentImage e = prism::render::read_environment_image(path, warnings);
  Image im;
  im.w = e.width, im.h = e.height;
  im.rgb.assign(e.rgb.begin(), e.rgb.end());
  return im;
}

prism::Vec3 to_xyz(const double* c) {
  return {0.4124564 * c[0] + 0.3575761 * c[1] + 0.1804375 * c[2],
          0.2126729 * c[0] + 0.7151522 * c[1] + 0.0721750 * c[2],
          0.0193339 * c[0] + 0.1191920 * c[1] + 0.9503041 * c[2]};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_compare_exr A.exr B.exr [--block N]\n");
    return 2;
  }
  int block = 4;
  for (int i = 3; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--block")) block = std::max(1, std::atoi(argv[i + 1]));
  try {
    const Image a = read(argv[1]), b = read(argv[2]);
    if (a.w != b.w || a.h != b.h) {
      std::fprintf(stderr, "bench_compare_exr: sizes differ (%dx%d vs %dx%d)\n", a.w, a.h, b.w, b.h);
      return 2;
    }
    double logsum = 0, ya = 0, yb = 0, ca[3] = {0, 0, 0}, cb[3] = {0, 0, 0};
    const size_t n = size_t(a.w) * size_t(a.h);
    for (size_t i = 0; i < n; ++i) {
      const double y = to_xyz(&b.rgb[i * 3])[1];
      logsum += std::log(1e-4 + std::max(0.0, y));
      ya += to_xyz(&a.rgb[i * 3])[1], yb += y;
      for (int c = 0; c < 3; ++c) ca[c] += a.rgb[i * 3 + c], cb[c] += b.rgb[i * 3 + c];
    }
    const double yn = std::exp(logsum / double(n)) / 0.18;
    const prism::Vec3 white{0.95047 * yn, 1.0 * yn, 1.08883 * yn};
    double sum = 0, worst = 0;
    size_t blocks = 0;
    for (int by = 0; by + block <= a.h; by += block)
      for (int bx = 0; bx + block <= a.w; bx += block) {
        double ma[3] = {0, 0, 0}, mb[3] = {0, 0, 0};
        for (int y = by; y < by + block; ++y)
          for (int x = bx; x < bx + block; ++x)
            for (int c = 0; c < 3; ++c) {
              ma[c] += a.rgb[(size_t(y) * size_t(a.w) + size_t(x)) * 3 + size_t(c)] / (block * block);
              mb[c] += b.rgb[(size_t(y) * size_t(a.w) + size_t(x)) * 3 + size_t(c)] / (block * block);
            }
        const double de = prism::ciede2000(prism::xyz_to_lab(to_xyz(ma), white), prism::xyz_to_lab(to_xyz(mb), white));
        sum += de, worst = std::max(worst, de), ++blocks;
      }
    std::printf("mean CIEDE2000 over %dx%d blocks: %.3f (max %.2f, %zu blocks); luminance ratio A/B %.4f; "
                "R G B ratios %.4f %.4f %.4f\n",
                block, block, sum / double(blocks), worst, blocks, ya / yb, ca[0] / cb[0], ca[1] / cb[1],
                ca[2] / cb[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_compare_exr: %s\n", e.what());
    return 2;
  }
  return 0;
}
