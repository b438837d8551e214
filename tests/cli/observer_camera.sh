#!/usr/bin/env bash
# Issue 34: a camera CSV whose three sensitivities equal the CIE 1931
# functions renders the default image bit for bit (the exact 128-bit sample
# sums of a partial render, and the whole render's pixels), its EXR says it
# is camera RGB, and another observer gives another image (the check can fail).
#   observer_camera.sh PRISM SCENE CMF_CSV
set -euo pipefail
prism="$1"; scene="$2"; cmf="$3"
out="$(mktemp -d "${TMPDIR:-/tmp}/prism_observer.XXXXXX")"
trap 'rm -rf "$out"' EXIT
grep -v '^#' "$cmf" | sed '1s/.*/wavelength_nm,r,g,b/' > "$out/camera.csv"
opts=(--res 24x16 --spp 4 --threads 2)
"$prism" render "$scene" "${opts[@]}" --samples 0:4 --xyz -o "$out/p_default.exr" 2>/dev/null
"$prism" render "$scene" "${opts[@]}" --samples 0:4 --observer "$out/camera.csv" -o "$out/p_camera.exr" 2>/dev/null
cmp "$out/p_default.exr" "$out/p_camera.exr" || { echo "FAIL: the camera's sample sums differ from the default's"; exit 1; }
"$prism" render "$scene" "${opts[@]}" --xyz -o "$out/default.exr" 2>/dev/null
"$prism" render "$scene" "${opts[@]}" --observer "$out/camera.csv" -o "$out/camera.exr" 2>"$out/camera.log"
grep -q "prism:camera_rgb" "$out/camera.exr" || { echo "FAIL: the camera EXR does not say it is camera RGB"; exit 1; }
grep -q "cubes are fitted for the CIE 1931" "$out/camera.log" || { echo "FAIL: no warning about the cubes' observer"; exit 1; }
"$prism" diff "$out/default.exr" "$out/camera.exr" --block 1 --max-mean 0 >/dev/null || { echo "FAIL: camera pixels differ"; exit 1; }
"$prism" render "$scene" "${opts[@]}" --samples 0:4 --xyz --observer cie1964-10 -o "$out/p_10.exr" 2>/dev/null
if cmp -s "$out/p_default.exr" "$out/p_10.exr"; then echo "FAIL: the 10° observer gives the 2° image"; exit 1; fi
echo "ok"
