#!/usr/bin/env bash
# bench/bench_mismatch.sh [PRISM] [TEXTURE] [THREADS]: the metamer mismatch
# map of every distinct colour of a texture (default: DamagedHelmet's base
# colour, 2048x2048) under D65 -> FL11, as docs/measurements/metamer-mismatch.md
# records it: wall and CPU time (the CPU time is what transfers to idle cores
# on a shared machine), the distinct colours and the summary table.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
prism="${1:-$root/build/bin/prism}"
texture="${2:-$root/../shared/models/DamagedHelmet/Default_albedo.jpg}"
threads="${3:-2}"
out="$(mktemp -d "${TMPDIR:-/tmp}/prism_bench_mismatch.XXXXXX")"
trap 'rm -rf "$out"' EXIT
/usr/bin/time -f "wall %e s, CPU %U s user + %S s system, peak %M KB" \
  nice -n 10 "$prism" mismatch --texture "$texture" --from D65 --to FL11 --threads "$threads" -o "$out/maps"
