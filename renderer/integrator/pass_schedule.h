#pragma once
// How many samples per pixel the next pass of the image loop renders.
//
// A render's image depends only on the samples rendered, not on how they
// are split into passes (the sums are exact integers, sample_sums.h), so
// pass sizes are chosen for speed and for how often the loop can stop,
// checkpoint and check its time budget (only between passes).
//
// The size, kPassSamples, was measured on DamagedHelmet
// (docs/measurements/performance.md, "session 9, longer passes"). Every pass visits each pixel again, with its first
// hit's texels and BVH nodes cold by then, and while another process loads
// the machine longer passes win (16 spp in one pass: 0.952 of the time of
// 8 + 8). On an otherwise idle machine, which is what bench_render and most
// renders see, they lose instead (16 spp in one pass 1.013-1.027 of 8 + 8;
// 64 spp in passes of 16 / 32 / 64: 0.995 / 1.037 / 1.106, 2 threads), for
// a reason not found. So passes stay at 8 samples. A time budget is filled
// to the sample: after the first pass, a pass renders only as many samples
// as fit the time left at the previous pass's rate.
#include <algorithm>
#include <cmath>

namespace prism::render {

struct PassSchedule {
  static constexpr int kPassSamples = 8;

  // What is known before a pass.
  struct State {
    double seconds_per_sample = 0;  // the previous pass's seconds / its samples (0: no pass yet)
    int remaining = 0;              // samples still to render
    double budget_left = INFINITY;  // seconds left of a time limit
    // Samples of an untimed pass: kPassSamples, more in an adaptive render
    // with few pixels left (render_loop.cpp).
    int pass_samples = kPassSamples;
  };

  // The next pass's samples per pixel; 0: stop (nothing remains, or not
  // one more sample fits the budget). The first pass ignores the budget:
  // a render always has at least one pass.
  static int next(const State& s) {
    if (s.remaining <= 0) return 0;
    int n = std::min(s.remaining, s.pass_samples);
    if (s.seconds_per_sample > 0 && std::isfinite(s.budget_left))
      n = std::min(n, int(std::min(std::max(0.0, s.budget_left) / s.seconds_per_sample, 1e9)));
    return n;
  }
};

}  // namespace prism::render
