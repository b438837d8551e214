#!/usr/bin/env bash
# Sets prism up on a Debian 12 machine (as root) and runs one job:
#   tools/setup.sh demo   install what is missing, build, run the main job
#   tools/setup.sh test   install what is missing (and chromium, for the HTML
#                         report's browser test), build, run the whole suite,
#                         then the unit and hostile-input tests under ASan +
#                         UBSan and each libFuzzer target for a short budget
# Idempotent: packages already present are not reinstalled, builds are
# incremental.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-demo}"

# clang-14 + libclang-rt-14-dev: the sanitizer stage of `test` (ASan, UBSan
# and libFuzzer in one tree).
PACKAGES="cmake g++ make pkg-config libembree-dev nlohmann-json3-dev libstb-dev
libopenexr-dev libimath-dev libceres-dev libeigen3-dev libtbb-dev doctest-dev libcli11-dev
libbenchmark-dev libxxhash-dev libdraco-dev libmeshoptimizer-dev libwebp-dev libopencolorio-dev zlib1g-dev python3 slurm-wlm munge
ninja-build pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
clang-14 libclang-rt-14-dev"
# The Blender add-on's test (ctest label blender) needs Blender itself:
# installed for `test` only (about 170 packages; docs/measurements/ci-timing.md).
[ "${1:-demo}" = test ] && PACKAGES="$PACKAGES blender"

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=""
for p in $PACKAGES; do
  installed "$p" || missing="$missing $p"
done
# The browser test (ctest label html) needs chromium: ~100 packages, about
# 4 minutes of download and unpacking, so it installs in the background
# while the trees build and the release tests wait for it.
browser=""
if [ "$mode" = test ] && ! installed chromium; then browser=chromium; fi
export DEBIAN_FRONTEND=noninteractive
if [ -n "$missing$browser" ]; then apt-get update -qq; fi
if [ -n "$missing" ]; then
  echo "Installing:$missing"
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends $missing
fi
browser_pid=""
if [ -n "$browser" ]; then
  chromium_log="${TMPDIR:-/tmp}/prism-chromium-install.log"
  echo "Installing chromium in the background (log: $chromium_log)"
  apt-get install -y -qq --no-install-recommends chromium >"$chromium_log" 2>&1 &
  browser_pid=$!
fi

JOBS=$(nproc)
# Ninja for new build trees: it compiles a target's sources while the
# libraries it links are still building, and builds several targets at once
# (the Makefile generator serialises both), which cut a clean build of both
# trees from ~11 to ~8.5 min on 2 cores. A tree configured earlier keeps its
# generator (CMake refuses to switch it).
generator() { [ -f "$1/CMakeCache.txt" ] || echo "-GNinja"; }
# shellcheck disable=SC2046
cmake $(generator build) -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$JOBS"

case "$mode" in
  test)
    if [ -n "$browser_pid" ] && ! wait "$browser_pid"; then
      echo "tools/setup.sh: installing chromium failed ($chromium_log):" >&2
      tail -20 "$chromium_log" >&2
      exit 1
    fi
    (cd build && ctest --output-on-failure -j "$JOBS")
    # Then, in one clang-14 tree, the unit suites (incl. the glTF loader
    # tests) and the hostile-input suite under AddressSanitizer +
    # UndefinedBehaviorSanitizer, and the libFuzzer targets (ctest label
    # fuzz: each runs PRISM_FUZZ_SECONDS from its seed corpus, and any
    # crash, sanitizer report, leak, timeout or foreign exception fails it).
    # The built-in cubes are taken from build/ (same tree) instead of being
    # refitted under the sanitizers; -O1 without debug info and a unity build
    # of the libraries and the prism tool (12 sources per unit: the headers
    # and templates are compiled once per unit, not once per file; the test
    # files stay separate) keep this build within the CI budget. One tree
    # for both instead of gcc's ASan tree plus a fuzz tree: the libraries
    # compile once (docs/measurements/ci-sanitizers.md). The asan preset
    # (gcc) and the fuzz preset build with -g, file by file, for debugging.
    # shellcheck disable=SC2046
    cmake $(generator build-sanitize) -S . -B build-sanitize -DCMAKE_BUILD_TYPE=None \
      -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS=-O1 -DCMAKE_C_FLAGS=-O1 \
      -DPRISM_SANITIZE=ON -DPRISM_FUZZ=ON -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=12 \
      -DPRISM_BUILD_BENCHMARKS=OFF -DPRISM_PREBUILT_CUBES="$PWD/build/cubes" >/dev/null
    cmake --build build-sanitize -j "$JOBS" --target test_uplift test_renderer prism \
      fuzz_gltf fuzz_spectra_csv fuzz_cube fuzz_partial_exr fuzz_spectral_exr fuzz_env_map
    (cd build-sanitize && \
      ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1 \
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --output-on-failure -j "$JOBS" -L "unit|hostile|fuzz")
    ;;
  demo)
    exec tools/demo.sh
    ;;
  *)
    echo "usage: tools/setup.sh demo|test" >&2
    exit 2
    ;;
esac
