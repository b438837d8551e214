#!/usr/bin/env bash
# Issue 34: a camera CSV whose three sensitivities equal the CIE 1931
# functions renders the default image bit for bit (the exact 128-bit sample
# sums of a partial render, and the whole render's pixels), its EXR says it
# is camera RGB, partial renders record the observer (prism merge refuses
# parts of different observers), and another observer gives another image (the check can fail).
#   observer_camera.sh PRISM SCENE CMF_CSV
set -euo pipefail
prism="$1"; scene="$2"; cmf="$3"
out="$(mktemp -d "${TMPDIR:-/tmp}/prism_observer.XXXXXX")"
trap 'rm -rf "$out"' EXIT
grep -v '^#' "$cmf" | sed '1s/.*/wavelength_nm,r,g,b/' > "$out/camera.csv"
opts=(--res 24x16 --spp 4 --threads 2)
"$prism" render "$scene" "${opts[@]}" --samples 0:2 --xyz -o "$out/p_default.exr" 2>/dev/null
"$prism" render "$scene" "${opts[@]}" --samples 2:4 --xyz --observer CIE1931-2 -o "$out/p_named.exr" 2>/dev/null
"$prism" render "$scene" "${opts[@]}" --samples 0:2 --observer "$out/camera.csv" -o "$out/p_camera.exr" 2>/dev/null
"$prism" render "$scene" "${opts[@]}" --samples 2:4 --observer "$out/camera.csv" -o "$out/p_camera2.exr" 2>/dev/null
"$prism" render "$scene" "${opts[@]}" --samples 2:4 --xyz --observer cie1964-10 -o "$out/p_10.exr" 2>/dev/null
# Partials record their observer: parts of different observers are refused
# (their sums are bitwise equal here, which is exactly why the record matters),
# the default named or not merges, and a camera's parts merge to its render.
"$prism" merge "$out/p_default.exr" "$out/p_named.exr" -o "$out/m_default.exr" 2>/dev/null ||
  { echo "FAIL: --observer cie1931-2 parts do not merge with default parts"; exit 1; }
for bad in p_camera.exr p_10.exr; do
  first="$out/p_default.exr"; [ "$bad" = p_camera.exr ] && first="$out/p_named.exr"
  if "$prism" merge "$first" "$out/$bad" -o "$out/m_bad.exr" 2>"$out/merge.log"; then
    echo "FAIL: parts of different observers merged ($bad)"; exit 1; fi
  grep -q "different options: .observer=" "$out/merge.log" || { echo "FAIL: merge error does not name the observer:"; cat "$out/merge.log"; exit 1; }
  [ ! -e "$out/m_bad.exr" ] || { echo "FAIL: a refused merge wrote output"; exit 1; }
done
"$prism" merge "$out/p_camera.exr" "$out/p_camera2.exr" -o "$out/m_camera.exr" 2>/dev/null
grep -q "prism:camera_rgb" "$out/m_camera.exr" || { echo "FAIL: the merged camera EXR does not say it is camera RGB"; exit 1; }
"$prism" diff "$out/m_default.exr" "$out/m_camera.exr" --block 1 --max-mean 0 >/dev/null || { echo "FAIL: merged camera pixels differ"; exit 1; }
"$prism" render "$scene" "${opts[@]}" --xyz -o "$out/default.exr" 2>/dev/null
"$prism" render "$scene" "${opts[@]}" --observer "$out/camera.csv" -o "$out/camera.exr" 2>"$out/camera.log"
grep -q "prism:camera_rgb" "$out/camera.exr" || { echo "FAIL: the camera EXR does not say it is camera RGB"; exit 1; }
grep -q "the cube is fitted for the cie1931-2 observer, the render integrates" "$out/camera.log" || { echo "FAIL: no warning about the cubes' observer"; exit 1; }
"$prism" diff "$out/default.exr" "$out/camera.exr" --block 1 --max-mean 0 >/dev/null || { echo "FAIL: camera pixels differ"; exit 1; }
"$prism" render "$scene" "${opts[@]}" --xyz --observer cie1964-10 -o "$out/ten.exr" 2>/dev/null
if "$prism" diff "$out/default.exr" "$out/ten.exr" --block 1 --max-mean 0 >/dev/null; then echo "FAIL: the 10° observer gives the 2° image"; exit 1; fi
echo "ok"
