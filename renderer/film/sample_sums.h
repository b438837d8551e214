#pragma once
// Exact per-pixel sample sums. Each sample's XYZ is rounded once to a
// fixed-point integer (2^-40 resolution, 128-bit) and added: integer
// addition is associative, so the sum over samples [0, N) is the same
// number however the range is cut into passes, checkpoints or machines,
// and in whatever order the pieces are added. That is what makes a merge
// of sample ranges bitwise identical to one render (docs/split-renders.md,
// "Why the merge is exact"). The rounding (< 1e-12 per sample) is far below what a
// float film holds.
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>
#if defined(__x86_64__)
#include <emmintrin.h>
#endif

#include "uplift/vec3.h"

namespace prism::render {

using SampleSum = __int128;

constexpr double kSumScale = 1099511627776.0;  // 2^40
// Values are clamped to |v| < 2^46 (7e13, far above any radiance), so
// |v · 2^40| < 2^86 and 2^31 samples of it (an int spp) stay below 2^117.
constexpr double kSumLimit = 70368744177664.0;  // 2^46

inline SampleSum to_fixed(double v) {
  // |v| < 2^22 (every ordinary sample, NaN excluded): |v · 2^40| < 2^62
  // fits in int64, so one round-to-nearest-even conversion gives the
  // integer nearbyint gives, without the libm call (it saves and restores
  // the FP environment) and libgcc's double -> 128-bit conversion.
  if (__builtin_expect(std::abs(v) < 4194304.0, 1)) {
#if defined(__x86_64__)
    return SampleSum(_mm_cvtsd_si64(_mm_set_sd(v * kSumScale)));
#else
    return SampleSum(int64_t(std::nearbyint(v * kSumScale)));
#endif
  }
  if (!(std::abs(v) < kSumLimit)) v = std::isnan(v) ? 0.0 : std::copysign(kSumLimit, v);
  return SampleSum(std::nearbyint(v * kSumScale));  // exact product: a power of two
}
inline double from_fixed(SampleSum s) { return double(s) / kSumScale; }

// 3 sums per pixel (X, Y, Z), row-major, top row first.
struct SampleSums {
  int width = 0, height = 0;
  std::vector<SampleSum> xyz;
  // The exact sums of coverage (film alpha), one per pixel; empty: no alpha.
  std::vector<SampleSum> alpha;
  // With a shadow catcher (docs/compositing.md): 3 per pixel, the samples
  // that saw the catcher and their lit and shadowed light; empty: none.
  std::vector<SampleSum> catcher;
  SampleSums() = default;
  SampleSums(int w, int h) : width(w), height(h), xyz(size_t(w) * size_t(h) * 3, 0) {}
  SampleSums(int w, int h, std::vector<SampleSum>&& sums) : width(w), height(h), xyz(std::move(sums)) {}
  void add(size_t pixel, const Vec3& v) {
    for (int c = 0; c < 3; ++c) xyz[pixel * 3 + size_t(c)] += to_fixed(v[size_t(c)]);
  }
  void add(const SampleSums& o) {
    for (size_t i = 0; i < xyz.size(); ++i) xyz[i] += o.xyz[i];
    for (size_t i = 0; i < alpha.size() && i < o.alpha.size(); ++i) alpha[i] += o.alpha[i];
    for (size_t i = 0; i < catcher.size() && i < o.catcher.size(); ++i) catcher[i] += o.catcher[i];
  }
  size_t bytes() const { return (xyz.size() + alpha.size() + catcher.size()) * sizeof(SampleSum); }
};

}  // namespace prism::render
