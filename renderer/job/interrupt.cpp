#include "renderer/job/interrupt.h"

#include <csignal>

namespace prism::render {

namespace {

std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "signal handlers need lock-free atomics");

struct sigaction g_old_int, g_old_term;

extern "C" void on_signal(int sig) {
  g_signal.store(sig);
  g_requested.store(true);
}

}  // namespace

InterruptHandler::InterruptHandler() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // a second signal gets the default action
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

InterruptHandler::~InterruptHandler() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
}

const std::atomic<bool>& InterruptHandler::requested() { return g_requested; }
int InterruptHandler::signal_number() { return g_signal.load(); }
const char* InterruptHandler::signal_name() {
  switch (g_signal.load()) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}
void InterruptHandler::raise_for_test(int sig) { on_signal(sig); }
void InterruptHandler::clear() {
  g_requested.store(false);
  g_signal.store(0);
}

}  // namespace prism::render
