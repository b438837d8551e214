#pragma once
// Long jobs (rendering, fitting) from Python: the work runs on its own
// thread with the GIL released, while the calling thread wakes every 50 ms
// to take the GIL, pass the fraction done to the user's progress callback,
// poll a StopToken and let Python see signals (Ctrl-C). The work itself
// never touches Python objects.
#include <atomic>
#include <functional>

#include "python/module.h"

namespace prism::python {

// A stop request another Python thread can set (prism.StopToken).
struct StopToken {
  std::atomic<bool> flag{false};
};

struct BackgroundJob {
  std::function<void()> work;
  const std::atomic<double>* fraction = nullptr;  // read for `progress`
  py::object progress = py::none();               // callable(fraction) -> None or bool
  std::atomic<bool>* stop = nullptr;              // set to stop the work (nullptr: it cannot stop)
  const StopToken* token = nullptr;               // the caller's token (sets *stop)
};

// Runs the job; rethrows its exception. Returns true when Ctrl-C (a
// KeyboardInterrupt) stopped it, which is then cleared: the work returned
// what it had. A progress callback that returns False sets *stop too; one
// that raises stops the work and its exception is re-raised. When the work
// cannot stop, a Ctrl-C is re-raised after it finishes.
bool run_in_background(const BackgroundJob& job);

}  // namespace prism::python
