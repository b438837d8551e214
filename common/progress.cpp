#include "common/progress.h"

#include <unistd.h>

#include <cstdio>

namespace prism {

bool ProgressBar::stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(bool enabled, int64_t total, std::string label)
    : enabled_(enabled && stderr_is_terminal()),
      total_(total),
      label_(std::move(label)),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::advance(int64_t done) {
  const int64_t total = total_.load();
  if (!enabled_ || total <= 0) return;
  const auto now = std::chrono::steady_clock::now();
  const int64_t ms = std::chrono::duration_cast<std::chrono::milliseconds>(now - start_).count();
  int64_t last = last_draw_ms_.load();
  if (done < total && ms - last < 200) return;
  if (!last_draw_ms_.compare_exchange_strong(last, ms) && done < total) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  const double frac = double(done) / double(total);
  const int width = 30, fill = int(frac * width);
  const double elapsed = double(ms) / 1000.0;
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%  elapsed %.0fs  ETA %.0fs ", label_.c_str(), fill,
               "==============================", width - fill, "", int(frac * 100), elapsed, eta);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  std::fprintf(stderr, "\r%*s\r", 80, "");
  std::fflush(stderr);
}

}  // namespace prism
