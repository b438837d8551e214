#!/usr/bin/env bash
# Out-of-gamut and negative RGB to `prism query`: clamped per component (README
# "Lookup clamps"), never an error or a crash. The spectra of the rows of
# hostile/rgb/out_of_gamut.csv must equal those of their clamped copies.
#   query_clamps.sh PRISM HOSTILE_DIR CUBE
set -eu
prism="$1"; dir="$2"; cube="$3"
cd "$dir"
a=$("$prism" query --cube "$cube" --rgb rgb/out_of_gamut.csv | cut -d, -f4-)
b=$("$prism" query --cube "$cube" --rgb rgb/out_of_gamut_clamped.csv | cut -d, -f4-)
rows=$(printf '%s\n' "$a" | wc -l)
[ "$rows" = 5 ] || { echo "FAIL: expected a header and 4 rows, got $rows lines"; exit 1; }
if [ "$a" != "$b" ]; then
  echo "FAIL: out-of-gamut rows do not uplift like their clamped copies ($cube)"
  diff <(printf '%s\n' "$a") <(printf '%s\n' "$b") | head -20
  exit 1
fi
echo "ok: $cube clamps out-of-gamut and negative RGB"
