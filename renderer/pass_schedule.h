#pragma once
// How many samples per pixel the next pass of the image loop renders.
//
// A render's image depends only on the samples rendered, not on how they
// are split into passes (the sums are exact integers, sample_sums.h), so
// the schedule is free to trade two costs:
//  * every pass visits each pixel again, and by then the texels and BVH
//    nodes of its first hit have left the cache (a pass covers the whole
//    image): DamagedHelmet at 48 spp renders 5.4% faster in one pass of 48
//    than in six of 8 (renderer/README.md, "Pass schedule");
//  * the loop stops, checkpoints and checks its time budget only between
//    passes, so a long pass makes all three coarse.
// As pbrt-v4's image-tile integrator does with its waves, passes start
// small and double, here from kMinSamples (the first pass, which measures
// the time per sample) up to kMaxSamples, a remainder of no more than one
// such pass joins the pass before it, and no pass lasts longer than
// predicted to fit: kMaxSeconds (how long a stop request may wait), the
// time left of a budget, the time to the next checkpoint.
#include <algorithm>
#include <cmath>

namespace prism::render {

struct PassSchedule {
  static constexpr int kMinSamples = 8;
  static constexpr int kMaxSamples = 64;
  static constexpr double kMaxSeconds = 5.0;

  // What is known before a pass.
  struct State {
    int last = 0;                   // samples of the previous pass (0: this is the first)
    double seconds_per_sample = 0;  // the previous pass's seconds / its samples
    int remaining = 0;              // samples still to render
    double budget_left = INFINITY;  // seconds left of a time limit
    double to_checkpoint = INFINITY;  // seconds until the next checkpoint is due
  };

  // The next pass's samples per pixel; 0: stop (nothing remains, or not
  // one more sample fits the budget). The first pass ignores the budget:
  // a render always has at least one pass.
  static int next(const State& s) {
    if (s.remaining <= 0) return 0;
    int n = s.last <= 0 ? kMinSamples : std::min(2 * s.last, kMaxSamples);
    // A remainder of at most one more such pass joins this one: a short
    // last pass would pay a whole visit of every pixel for few samples
    // (16 spp: one pass of 16, not 8 + 8).
    if (s.remaining <= 2 * n) n = s.remaining;
    if (s.last > 0 && s.seconds_per_sample > 0) {
      const auto fits = [&](double seconds) { return int(std::min(seconds / s.seconds_per_sample, 1e9)); };
      // Latency and checkpoints: shorter passes, but never below the
      // first pass's size (below it, a pass loses more to the cold cache
      // than it gains in responsiveness).
      n = std::min(n, std::max(kMinSamples, fits(kMaxSeconds)));
      n = std::min(n, std::max(kMinSamples, fits(s.to_checkpoint)));
      // The budget: as many samples as fit, down to one.
      if (std::isfinite(s.budget_left)) n = std::min(n, fits(std::max(0.0, s.budget_left)));
    }
    return std::max(0, std::min(n, s.remaining));
  }
};

}  // namespace prism::render
