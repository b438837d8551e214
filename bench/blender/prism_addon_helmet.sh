#!/usr/bin/env bash
# F12 through the Blender add-on against the prism CLI at the same settings
# (DamagedHelmet 640x360 16 spp, camera and white world as
# prism_addon_helmet.py), rotated rounds, one table:
#   bench/blender/prism_addon_helmet.sh [BUILD_DIR] [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${1:-build}; ROUNDS=${2:-3}
MODEL=tests/data/models/DamagedHelmet/DamagedHelmet.gltf
OUT=$(mktemp -d)
cli() {
  local t0 t1; t0=$(date +%s.%N)
  "$BUILD/bin/prism" render $MODEL -o "$OUT/cli.exr" --no-png --res 640x360 --spp 16 --max-depth 5 \
    --look-from 0,0,3.2 --look-at 0,0,0 --yfov 0.4 --env-strength 1 >/dev/null 2>&1
  t1=$(date +%s.%N); echo "$t1 - $t0" | bc
}
addon() {
  blender -b --factory-startup -noaudio -P bench/blender/prism_addon_helmet.py -- $MODEL "$BUILD/bin/prism" 1 2>&1 |
    sed -n 's/^prism-addon: F12 \([0-9.]*\) s/\1/p'
}
declare -a C A
for r in $(seq 1 "$ROUNDS"); do
  if (( r % 2 )); then C+=("$(cli)"); A+=("$(addon)"); else A+=("$(addon)"); C+=("$(cli)"); fi
done
med() { printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
c=$(med "${C[@]}"); a=$(med "${A[@]}")
printf '%-28s %8s   %s\n' "" seconds rounds
printf '%-28s %8.2f   %s\n' "prism render (process)" "$c" "${C[*]}"
printf '%-28s %8.2f   %s\n' "Blender F12 (add-on)" "$a" "${A[*]}"
printf 'ratio F12 / CLI: %.3f\n' "$(echo "$a / $c" | bc -l)"
rm -rf "$OUT"
