#!/usr/bin/env bash
# Every shipped scene rendered at prism's default options (issue 29: "the
# shipped scenes all render at default options as their README or extras
# intend"): `prism render SCENE -o OUT.png`, nothing else, except the wRGB
# rainbow's space (README: --space wrgb; the built-in wRGB cube is sigmoid).
#   bench/first_user_renders.sh [PRISM] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
P=${1:-build/bin/prism}; OUT=${2:-docs/measurements/first-user}
mkdir -p "$OUT"
LOG=$(mktemp -d /tmp/prism_first_user.XXXXXX)
render() {  # name scene [options]
  local name=$1 scene=$2; shift 2
  local t0=$(date +%s.%N)
  "$P" render "$scene" -o "$OUT/$name.png" "$@" 2>"$LOG/$name.log" || { echo "$name: FAILED: $(tail -1 "$LOG/$name.log")"; return; }
  printf "%-24s %6.1f s  %s\n" "$name" "$(echo "$(date +%s.%N) - $t0" | bc)" "$(grep -o 'rendered [0-9x]* at [0-9]* spp' "$LOG/$name.log")"
}
render default scenes/default/default.gltf
render booth-materials scenes/colorchecker-booth/materials.gltf
render booth-texture scenes/colorchecker-booth/texture.gltf
render cornell-box scenes/cornell-box/cornell-box.gltf -i cornell_box_light
render rainbow-srgb scenes/rainbow/rainbow-srgb.gltf
render rainbow-wrgb scenes/rainbow/rainbow-wrgb.gltf --space wrgb --uplift sigmoid
render helmet tests/data/models/DamagedHelmet/DamagedHelmet.gltf
for s in scenes/materials/*.gltf; do render "$(basename "$s" .gltf)" "$s"; done
