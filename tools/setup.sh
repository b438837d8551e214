#!/usr/bin/env bash
# Sets prism up on a Debian 12 machine (as root) and runs one job:
#   tools/setup.sh demo   install what is missing, build, run the main job
#   tools/setup.sh test   install what is missing, build, run the whole suite, then
#                         the unit and hostile-input tests under ASan + UBSan
# Idempotent: packages already present are not reinstalled, builds are
# incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES="cmake g++ make pkg-config libembree-dev nlohmann-json3-dev libstb-dev
libopenexr-dev libimath-dev libceres-dev libeigen3-dev libtbb-dev doctest-dev libcli11-dev
libbenchmark-dev libxxhash-dev libdraco-dev libmeshoptimizer-dev libwebp-dev libopencolorio-dev zlib1g-dev python3 slurm-wlm munge
ninja-build pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib"
# The Blender add-on's test (ctest label blender) needs Blender itself:
# installed for `test` only (about 170 packages; docs/measurements/ci-timing.md).
[ "${1:-demo}" = test ] && PACKAGES="$PACKAGES blender"

missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "Installing:$missing"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends $missing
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

case "${1:-demo}" in
  test)
    (cd build && ctest --output-on-failure -j "$JOBS")
    # Then the unit suites (incl. the glTF loader tests) and the hostile-input
    # suite again under AddressSanitizer + UndefinedBehaviorSanitizer. The
    # built-in cubes are taken from build/ (same tree) instead of being
    # refitted under the sanitizers; -O1 without debug info and a unity build
    # of the libraries and the prism tool (12 sources per unit: the headers
    # and templates are compiled once per unit, not once per file; the test
    # files stay separate) keep this build within the CI budget. The asan
    # preset builds with -g, file by file, for debugging.
    # shellcheck disable=SC2046
    cmake $(generator build-asan) -S . -B build-asan -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -Wno-subobject-linkage" -DCMAKE_C_FLAGS=-O1 \
      -DPRISM_SANITIZE=ON -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=12 \
      -DPRISM_BUILD_BENCHMARKS=OFF -DPRISM_PREBUILT_CUBES="$PWD/build/cubes" >/dev/null
    cmake --build build-asan -j "$JOBS" --target test_uplift test_renderer prism
    (cd build-asan && \
      ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1 \
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --output-on-failure -j "$JOBS" -L "unit|hostile")
    ;;
  demo)
    exec tools/demo.sh
    ;;
  *)
    echo "usage: tools/setup.sh demo|test" >&2
    exit 2
    ;;
esac
