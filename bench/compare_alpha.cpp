// bench_compare_alpha A.exr B.exr: mean, 95th percentile and max |Δα|
// between the A channels of two OpenEXR images (issue 32's alpha target
// against the Cycles peer bench/blender/blender_catcher_dof.py: mean ≤ 0.02).
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  if (argc != 3) {
    std::fprintf(stderr, "usage: bench_compare_alpha A.exr B.exr\n");
    return 2;
  }
  try {
    int wa, ha, wb, hb;
    const std::vector<float> a = alpha(argv[1], wa, ha), b = alpha(argv[2], wb, hb);
    if (wa != wb || ha != hb) throw std::runtime_error("the images differ in size");
    std::vector<double> d(a.size());
    double mean = 0;
    for (size_t i = 0; i < a.size(); ++i) mean += d[i] = std::abs(double(a[i]) - double(b[i]));
    mean /= double(d.size());
    std::sort(d.begin(), d.end());
    std::printf("alpha %dx%d: mean |dalpha| %.4f, p95 %.4f, max %.4f\n", wa, ha, mean, d[size_t(0.95 * double(d.size()))],
                d.back());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_compare_alpha: %s\n", e.what());
    return 1;
  }
}
