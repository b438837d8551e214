// bench_compare_alpha A.exr B.exr [BLOCK]: mean, 95th percentile and max
// |Δα| between the A channels of two OpenEXR images, per pixel and over the
// means of BLOCK×BLOCK-pixel blocks (default 4, as `prism diff` compares
// colour; it removes most per-pixel noise). Issue 32's alpha target against
// the Cycles peer bench/blender/blender_catcher_dof.py: mean ≤ 0.02.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

namespace {

std::vector<float> alpha(const char* path, int& w, int& h) {
  Imf::InputFile f(path);
  const auto dw = f.header().dataWindow();
  w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
  if (!f.header().channels().findChannel("A")) throw std::runtime_error(std::string(path) + ": no A channel");
  std::vector<float> a(size_t(w) * size_t(h));
  Imf::FrameBuffer fb;
  fb.insert("A", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(a.data()) - (dw.min.x + size_t(dw.min.y) * size_t(w)) * sizeof(float),
                            sizeof(float), sizeof(float) * size_t(w)));
  f.setFrameBuffer(fb);
  f.readPixels(dw.min.y, dw.max.y);
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: bench_compare_alpha A.exr B.exr [BLOCK]\n");
    return 2;
  }
  try {
    int wa, ha, wb, hb;
    const std::vector<float> a = alpha(argv[1], wa, ha), b = alpha(argv[2], wb, hb);
    if (wa != wb || ha != hb) throw std::runtime_error("the images differ in size");
    auto report = [&](const char* what, const std::vector<double>& a, const std::vector<double>& b) {
      std::vector<double> d(a.size());
      double mean = 0;
      for (size_t i = 0; i < a.size(); ++i) mean += d[i] = std::abs(a[i] - b[i]);
      mean /= double(d.size());
      std::sort(d.begin(), d.end());
      std::printf("alpha %s: mean |dalpha| %.4f, p95 %.4f, max %.4f\n", what, mean, d[size_t(0.95 * double(d.size()))],
                  d.back());
    };
    const int B = argc == 4 ? std::max(1, std::atoi(argv[3])) : 4;
    auto blocks = [&](const std::vector<float>& v) {
      std::vector<double> out;
      for (int by = 0; by + B <= ha; by += B)
        for (int bx = 0; bx + B <= wa; bx += B) {
          double s = 0;
          for (int y = by; y < by + B; ++y)
            for (int x = bx; x < bx + B; ++x) s += v[size_t(y) * size_t(wa) + size_t(x)];
          out.push_back(s / (B * B));
        }
      return out;
    };
    char what[64];
    std::snprintf(what, sizeof what, "%dx%d pixels", wa, ha);
    report(what, std::vector<double>(a.begin(), a.end()), std::vector<double>(b.begin(), b.end()));
    std::snprintf(what, sizeof what, "%dx%d blocks", B, B);
    report(what, blocks(a), blocks(b));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_compare_alpha: %s\n", e.what());
    return 1;
  }
}
