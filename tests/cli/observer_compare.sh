#!/usr/bin/env bash
# Issue 34: prism compare --observer. An x,y,z CSV of the CIE 1931 functions
# with x̄ doubled gives the default's ΔE table; the 10° observer gives another
# (films and whites under it) and the table, JSON and sheet title name it;
# a camera (no CIELAB) is refused before the folder is made.
#   observer_compare.sh PRISM SCENE CMF_CSV
set -euo pipefail
prism="$1"; scene="$2"; cmf="$3"
out="$(mktemp -d "${TMPDIR:-/tmp}/prism_obs_compare.XXXXXX")"
trap 'rm -rf "$out"' EXIT
# x̄ doubled (exact in binary): X and the white's Xn double, X/Xn and so
# Lab and ΔE stay bit for bit, but only if the whites use the observer too.
grep -v '^#' "$cmf" | awk -F, 'NR == 1 { print "wavelength_nm,x,y,z"; next } { printf "%s,%.17g,%s,%s\n", $1, 2 * $2, $3, $4 }' > "$out/xyz1931.csv"
grep -v '^#' "$cmf" | sed '1s/.*/wavelength_nm,r,g,b/' > "$out/camera.csv"
opts=(--res 24x16 --spp 4 --threads 2 --channels moment,sigmoid -i D65,A)
"$prism" compare "$scene" "${opts[@]}" -o "$out/default" >"$out/default.txt" 2>/dev/null
"$prism" compare "$scene" "${opts[@]}" --observer "$out/xyz1931.csv" -o "$out/csv" >"$out/csv.txt" 2>/dev/null
"$prism" compare "$scene" "${opts[@]}" --observer cie1964-10 -o "$out/ten" >"$out/ten.txt" 2>"$out/ten.log"
cmp "$out/default/table.csv" "$out/csv/table.csv" || { echo "FAIL: the 1931 (2 x̄) CSV observer's ΔE differ from the default's"; exit 1; }
if cmp -s "$out/default/table.csv" "$out/ten/table.csv"; then echo "FAIL: the 10° observer gives the 2° ΔE table"; exit 1; fi
grep -q "observer cie1964-10" "$out/ten.txt" || { echo "FAIL: the table does not name the observer"; cat "$out/ten.txt"; exit 1; }
grep -q '"observer": "cie1964-10"' "$out/ten/table.json" || { echo "FAIL: table.json does not name the observer"; exit 1; }
if grep -q "observer" "$out/default.txt" "$out/default/table.json"; then echo "FAIL: the default names an observer"; exit 1; fi
grep -q "channel moment: the cube is fitted for the cie1931-2 observer, compare integrates cie1964-10" "$out/ten.log" || { echo "FAIL: no warning about the cubes' observer"; exit 1; }
if "$prism" compare "$scene" "${opts[@]}" --observer "$out/camera.csv" -o "$out/cam" 2>"$out/cam.log"; then
  echo "FAIL: compare accepted a camera"; exit 1; fi
grep -q "compare needs an observer" "$out/cam.log" || { echo "FAIL: camera error:"; cat "$out/cam.log"; exit 1; }
[ ! -e "$out/cam" ] || { echo "FAIL: a refused compare made its folder"; exit 1; }
echo "ok"
