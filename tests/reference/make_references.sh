#!/usr/bin/env bash
# Re-renders the committed references tests/reference/refs/*.exr at
# @reference-spp (cases.txt) with the current prism (64 seeds x 64 spp per
# case; about 5 minutes on 2 cores). Usage (from anywhere):
#   tests/reference/make_references.sh [BUILD_DIR] [CASE...]
# BUILD_DIR defaults to build-tests (configured and built here if needed).
# The scenes are committed; after editing scenes/make_scenes.py run it first.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build-tests}"
shift || true
[ -f "$build/CMakeCache.txt" ] || cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j 2 --target prism prism_reftest  # incremental: the current sources
time "$build/bin/prism_reftest" make --prism "$build/bin/prism" --dir "$root/tests/reference" "$@"
echo "References written to $root/tests/reference/refs/; check them with:"
echo "  (cd $build && ctest -L reference --output-on-failure)"
