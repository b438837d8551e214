#!/usr/bin/env bash
# bench_split.sh [PRISM] [RES] [PARTS]: the costs of split renders (issue 16)
# on DamagedHelmet, printed as a table.
#   * per-part overhead: wall time of a whole `prism render --samples` process
#     (start, scene load, BVH, cube, film, partial EXR, exit) minus its
#     rendering, from parts of 1 and 3 samples (fastest of 3 each): overhead =
#     t(1) - (t(3) - t(1)) / 2; and its share of a part
#     rendering 64 spp;
#   * merge: PARTS partial EXRs of 1 sample each, merged (fastest of 3, the
#     parts in the page cache, as after a first read from a shared folder).
# Defaults: build/bin/prism, 1920x1080, 16 parts. Run it on an idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
prism=${1:-build/bin/prism}
res=${2:-1920x1080}
parts=${3:-16}
scene=tests/data/models/DamagedHelmet/DamagedHelmet.gltf
cam=(--look-from 0,0,3.2 --look-at 0,0,0 --yfov 0.4)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

wall() {  # fastest wall seconds of 3 runs of "$@"
  local best=""
  for _ in 1 2 3; do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>&1
    t1=$(date +%s.%N)
    best=$(python3 -c "import sys; a=float(sys.argv[1]); b=sys.argv[2]; print(a if not b or a < float(b) else b)" \
      "$(python3 -c "print($t1 - $t0)")" "$best")
  done
  echo "$best"
}

t1=$(wall "$prism" render "$scene" -o "$dir/a.exr" --res "$res" --spp 64 --samples 0:1 "${cam[@]}")
t3=$(wall "$prism" render "$scene" -o "$dir/b.exr" --res "$res" --spp 64 --samples 0:3 "${cam[@]}")
for ((i = 0; i < parts; ++i)); do
  "$prism" render "$scene" -o "$dir/p$i.exr" --res "$res" --spp "$parts" --samples "$i:$((i + 1))" "${cam[@]}" 2>/dev/null
done
sync  # the parts' write-back would otherwise compete with the merge's reads
tm=$(wall "$prism" merge "$dir"/p*.exr -o "$dir/merged.exr")
"$prism" render "$scene" -o "$dir/whole.exr" --res "$res" --spp "$parts" "${cam[@]}" 2>/dev/null
same=$(cmp -s "$dir/merged.exr" "$dir/whole.exr" && echo "bitwise identical" || echo "DIFFERENT")
part_mb=$(du -m "$dir/p0.exr" | cut -f1)
python3 - "$t1" "$t3" "$tm" "$parts" "$res" "$same" "$part_mb" <<'PY'
import sys
t1, t3, tm = (float(v) for v in sys.argv[1:4])
parts, res, same, mb = int(sys.argv[4]), sys.argv[5], sys.argv[6], sys.argv[7]
per_spp = (t3 - t1) / 2
overhead = t1 - per_spp
print(f"| DamagedHelmet {res} | value |")
print("| --- | --- |")
print(f"| part of 1 sample / 3 samples, wall | {t1:.2f} s / {t3:.2f} s |")
print(f"| render, per spp | {per_spp:.2f} s |")
print(f"| per-part overhead (process, load, BVH, cube, partial EXR) | {overhead:.2f} s |")
print(f"| overhead / a 64-spp part (target <= 2%) | {100 * overhead / (64 * per_spp):.1f}% |")
print(f"| partial EXR of 1 sample | {mb} MB |")
print(f"| merge of {parts} parts (EXR + PNG; target <= 2 s) | {tm:.2f} s, {same} to the whole render |")
PY
