#pragma once
// SIGINT / SIGTERM as a request to stop rendering: while an
// InterruptHandler lives, the first such signal only sets a flag (the
// render finishes its current pass, writes what it has and exits non-zero);
// the handler resets itself, so a second signal terminates as usual.
#include <atomic>

namespace prism::render {

class InterruptHandler {
 public:
  InterruptHandler();
  ~InterruptHandler();
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

  // Set from the signal handler (lock-free).
  static const std::atomic<bool>& requested();
  // The signal received (0: none): SIGINT or SIGTERM.
  static int signal_number();
  static const char* signal_name();
  // For tests: behave as if `sig` had arrived.
  static void raise_for_test(int sig);
  static void clear();
};

}  // namespace prism::render
