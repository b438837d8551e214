#pragma once
// A progress bar on stderr, drawn only when stderr is a terminal, with ETA.
#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace prism::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label)
      : label_(std::move(label)), tty_(::isatty(2) != 0), start_(std::chrono::steady_clock::now()) {}
  ~ProgressBar() { finish(); }

  void update(size_t done, size_t total) {
    if (!tty_ || total == 0) return;
    const double f = double(done) / double(total);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = f > 0 ? elapsed * (1 - f) / f : 0;
    const int width = 30, filled = static_cast<int>(f * width);
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] %5.1f%%  %6.1fs elapsed  ETA %6.1fs ", label_.c_str(), bar.c_str(),
                 100 * f, elapsed, eta);
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  std::string label_;
  bool tty_, drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace prism::cli
