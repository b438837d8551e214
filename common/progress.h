#pragma once
// A progress bar with ETA on stderr, drawn only when stderr is a terminal
// (logs and pipes stay clean). Thread-safe: advance() may be called from
// any worker; drawing is rate-limited.
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace prism::render {

class ProgressBar {
 public:
  ProgressBar(bool enabled, int total, std::string label);
  ~ProgressBar() { finish(); }
  void advance(int done);
  void finish();
  static bool stderr_is_terminal();

 private:
  bool enabled_;
  int total_;
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<int64_t> last_draw_ms_{-1000};
  std::mutex mutex_;
  bool finished_ = false;
};

}  // namespace prism::render
