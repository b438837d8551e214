// Refuses to start prism on a CPU without the instruction set it was
// compiled for (CMakeLists.txt, PRISM_ARCH): one line and exit code 1
// instead of an illegal-instruction crash somewhere in a render, e.g. on an
// older node of a render farm. Runs before any static initialiser (priority
// 101) and is itself compiled for the generic x86-64 (tools/CMakeLists.txt),
// so nothing before the test needs the newer instructions.
#include <cstdio>
#include <cstdlib>

#ifdef PRISM_CPU_LEVEL
namespace {
[[gnu::constructor(101)]] void require_cpu_level() {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports(PRISM_CPU_LEVEL)) {
    std::fputs("prism: this build is compiled for " PRISM_CPU_LEVEL
               ", whose instructions this CPU lacks; rebuild with cmake -DPRISM_ARCH=x86-64\n",
               stderr);
    std::exit(1);
  }
}
}  // namespace
#endif
