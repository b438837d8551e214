#!/usr/bin/env bash
# Issue 32: a render with film alpha, a shadow catcher and depth of field
# split into sample ranges merges to the whole render bit for bit (EXR with
# its A channel, and the RGBA PNG), through the real executable.
#   split_alpha.sh PRISM SCENE
set -euo pipefail
prism="$1"; scene="$2"
out="$(mktemp -d "${TMPDIR:-/tmp}/prism_split_alpha.XXXXXX")"
trap 'rm -rf "$out"' EXIT
opts=(--res 24x16 --ground --aperture 2 --focus-distance 3)
"$prism" render "$scene" -o "$out/whole.exr" --spp 5 --threads 2 "${opts[@]}" 2>/dev/null
"$prism" render "$scene" -o "$out/p0.exr" --spp 5 --samples 0:2 --threads 2 "${opts[@]}" 2>/dev/null
"$prism" render "$scene" -o "$out/p1.exr" --spp 5 --samples 2:5 --threads 1 "${opts[@]}" 2>/dev/null
"$prism" merge "$out/p0.exr" "$out/p1.exr" -o "$out/merged.exr" 2>/dev/null
cmp "$out/whole.exr" "$out/merged.exr" || { echo "FAIL: merged EXR differs from the whole render"; exit 1; }
cmp "$out/whole.png" "$out/merged.png" || { echo "FAIL: merged PNG differs"; exit 1; }
# A missing part gives another image (the comparison can fail).
"$prism" render "$scene" -o "$out/q0.exr" --spp 2 --samples 0:2 "${opts[@]}" 2>/dev/null
"$prism" merge "$out/q0.exr" -o "$out/short.exr" 2>/dev/null
if cmp -s "$out/whole.exr" "$out/short.exr"; then echo "FAIL: a 2-sample image equals the 5-sample one"; exit 1; fi
echo "ok: split render with alpha, catcher and lens merges bit for bit"
