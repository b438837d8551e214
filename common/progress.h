#pragma once
// The progress bar of every long job (rendering, fitting): a bar with the
// elapsed time and an ETA on stderr, drawn only when stderr is a terminal,
// so logs and pipes stay clean. Thread-safe: advance() may be called from
// any worker; drawing is rate-limited to 5 Hz.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace prism {

class ProgressBar {
 public:
  // enabled: the caller's wish (e.g. not for a timed render); the bar is
  // drawn only if stderr is also a terminal. total: the units of work.
  ProgressBar(bool enabled, int64_t total, std::string label);
  // A bar whose total is given with each update() (the fitters report
  // done/total through a callback).
  explicit ProgressBar(std::string label) : ProgressBar(true, 0, std::move(label)) {}
  ~ProgressBar() { finish(); }
  void advance(int64_t done);
  void update(size_t done, size_t total) {
    total_.store(int64_t(total));
    advance(int64_t(done));
  }
  // Clears the bar's line (the caller prints its summary after it).
  void finish();
  static bool stderr_is_terminal();

 private:
  bool enabled_;
  std::atomic<int64_t> total_;
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<int64_t> last_draw_ms_{-1000};
  std::mutex mutex_;
  bool finished_ = false;
};

}  // namespace prism
