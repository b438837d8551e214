// prism diff A B: how far apart two renders are, the way this project
// states it against peers: both images are averaged over B×B-pixel blocks
// (default 4, which removes most per-pixel noise), converted to CIELAB
// (white of image A, Y = 1 for a white diffuser) and compared with
// CIEDE2000. When B's white differs from A's and either was written
// white-adapted (`--output-space`, e.g. an ACEScg EXR, D60, against an sRGB
// one), B is Bradford-adapted to A's white first, undoing the adaptation
// it was written with. Prints mean, 95th percentile and max; --max-mean makes it a
// check (exit 1 when exceeded).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "renderer/film/image_read.h"
#include "tools/commands.h"
#include "uplift/colorimetry.h"
#include "uplift/rgb_space.h"
#include "common/error.h"

namespace prism::cli {

void add_diff_command(CLI::App& app) {
  struct Options {
    std::string a, b;
    int block = 4;
    double max_mean = -1, exposure_b = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("diff", "CIEDE2000 between two images (EXR or PNG) over pixel blocks");
  sub->add_option("a", opt->a, "first image (.exr linear, or sRGB .png/.jpg)")->required();
  sub->add_option("b", opt->b, "second image")->required();
  sub->add_option("--block", opt->block, "block size in pixels (means over B×B blocks)")->capture_default_str();
  sub->add_option("--exposure-b", opt->exposure_b, "scale the second image by 2^stops first")->capture_default_str();
  sub->add_option("--max-mean", opt->max_mean, "exit with 1 when the mean ΔE00 exceeds this");
  sub->callback([opt] {
    const render::LinearImage a = render::read_linear_image(opt->a), b = render::read_linear_image(opt->b);
    if (a.width != b.width || a.height != b.height)
      throw Error(opt->b + ": " + std::to_string(b.width) + "x" + std::to_string(b.height) + " pixels, " + opt->a +
                  " has " + std::to_string(a.width) + "x" + std::to_string(a.height));
    if (opt->block < 1 || opt->block > std::min(a.width, a.height)) throw Error("--block: must be in [1, image size]");
    const int B = opt->block, bw = a.width / B, bh = a.height / B;
    const double sb = std::exp2(opt->exposure_b);
    const Vec3 white{a.white_xyz[0], a.white_xyz[1], a.white_xyz[2]};
    const Vec3 white_b{b.white_xyz[0], b.white_xyz[1], b.white_xyz[2]};
    Mat3 adapt_b = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    if ((a.white_adapted || b.white_adapted) &&
        (std::abs(white_b[0] - white[0]) > 1e-6 || std::abs(white_b[2] - white[2]) > 1e-6))
      adapt_b = bradford(white_b, white);
    auto block_lab = [&](const render::LinearImage& im, int bx, int by, double scale) {
      double rgb[3] = {0, 0, 0};
      for (int y = by * B; y < (by + 1) * B; ++y)
        for (int x = bx * B; x < (bx + 1) * B; ++x)
          for (int c = 0; c < 3; ++c) rgb[c] += im.rgb[3 * (size_t(y) * size_t(im.width) + size_t(x)) + size_t(c)];
      Vec3 xyz{0, 0, 0};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) xyz[r] += im.to_xyz[size_t(r * 3 + c)] * rgb[c] * scale / double(B * B);
      if (&im == &b) xyz = adapt_b * xyz;
      return xyz_to_lab(xyz, white);
    };
    std::vector<double> de;
    de.reserve(size_t(bw) * size_t(bh));
    for (int by = 0; by < bh; ++by)
      for (int bx = 0; bx < bw; ++bx) de.push_back(ciede2000(block_lab(a, bx, by, 1.0), block_lab(b, bx, by, sb)));
    double mean = 0;
    for (double d : de) mean += d;
    mean /= double(de.size());
    std::vector<double> sorted = de;
    std::sort(sorted.begin(), sorted.end());
    const double p95 = sorted[std::min(sorted.size() - 1, size_t(0.95 * double(sorted.size())))];
    std::printf("blocks %dx%d of %dx%d px: mean %.4f, p95 %.4f, max %.4f CIEDE2000\n", bw, bh, B, B, mean, p95,
                sorted.back());
    if (opt->max_mean >= 0 && mean > opt->max_mean) {
      char buf[96];
      std::snprintf(buf, sizeof buf, ": mean CIEDE2000 %.4f exceeds --max-mean %.4f", mean, opt->max_mean);
      throw Error(opt->b + " vs " + opt->a + buf);
    }
  });
}

}  // namespace prism::cli
