// The C++ side of bench/bench_python.py: N RGBs (uniform in [0, 1]^3, read
// from a raw float32 file the script writes, or generated) uplifted at the
// wavelengths of `prism query --wavelengths 360:830:5` through uplift_at
// (the lookup of `prism query` and of the Python module's Cube.query),
// single-threaded and on all cores, into an output allocated and touched
// before timing ("warm") and into one allocated inside the timed region
// and first touched by the lookups ("fresh": what a function returning a
// new array, such as Cube.query without out=, must pay in page faults).
// Prints one line per mode:
//   bench_query: warm|fresh threads T: S s, L lookups/s (lookups = RGBs x wavelengths)
//   bench_query [CUBE] [RGB.f32] [ROUNDS]
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "uplift/evaluation.h"
#include "uplift/uplifter.h"

int main(int argc, char** argv) {
  const std::string cube = argc > 1 ? argv[1] : "builtin-moment-srgb";
  std::vector<float> rgb;
  if (argc > 2) {
    std::ifstream f(argv[2], std::ios::binary | std::ios::ate);
    rgb.resize(size_t(f.tellg()) / sizeof(float));
    f.seekg(0);
    f.read(reinterpret_cast<char*>(rgb.data()), std::streamsize(rgb.size() * sizeof(float)));
  } else {
    std::mt19937 g(1);
    std::uniform_real_distribution<float> u(0, 1);
    rgb.resize(3000000);
    for (float& v : rgb) v = u(g);
  }
  const int rounds = argc > 3 ? std::stoi(argv[3]) : 3;
  const auto up = prism::load_uplifter(cube);
  std::vector<float> lambdas;
  for (int i = 0; i <= 94; ++i) lambdas.push_back(float(360.0 + i * 5.0));
  const size_t n = rgb.size() / 3, m = lambdas.size();
  std::vector<float> warm(n * m);
  for (int r = 0; r < rounds; ++r)
    for (bool fresh : {false, true})
      for (int threads : {1, 0}) {
        std::unique_ptr<tbb::global_control> limit;
        if (threads) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
        const auto t0 = std::chrono::steady_clock::now();
        // new float[]: uninitialised, as numpy's empty(); the lookups touch it first.
        std::unique_ptr<float[]> fresh_out(fresh ? new float[n * m] : nullptr);
        float* out = fresh ? fresh_out.get() : warm.data();
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& b) {
          for (size_t i = b.begin(); i != b.end(); ++i) prism::uplift_at(*up, &rgb[3 * i], lambdas.data(), m, out + m * i);
        });
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("bench_query: %s threads %s: %.3f s, %.4g lookups/s\n", fresh ? "fresh" : "warm", threads ? "1" : "all",
                    s, double(n * m) / s);
      }
  return 0;
}
