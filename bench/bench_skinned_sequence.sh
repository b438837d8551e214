#!/bin/bash
# Per-frame cost of a skinned, shape-keyed sequence against a static frame of
# the same scene (issue 33's target: <= 1.2x at 64 spp, the scene loaded once).
#   bench/bench_skinned_sequence.sh PRISM SCENE.gltf [ROUNDS] [RES] [SPP] [FRAMES]
# SCENE: e.g. the character of bench/blender/blender_animation.py (rings=200
# segments=256: 51k vertices, 102k triangles). Per round, rotated: a
# one-frame sequence (--frames 0:1, wall time T1; its "load" figure L is the
# scene load) and a FRAMES-frame one (wall time TN), both --fps 24. A static
# frame costs T1 - L (BVH build, lights, render, outputs); a frame of the
# sequence (TN - T1) / (FRAMES - 1) (re-pose, re-skin, refit, lights, camera,
# render, outputs). Also the summary lines' own split of a sequence frame.
set -euo pipefail
prism=$1 scene=$2 rounds=${3:-3} res=${4:-320x240} spp=${5:-64} frames=${6:-6}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
now() { date +%s.%N; }
printf "%-6s %12s %12s %12s %10s\n" round static_s seq_frame_s load_s ratio
for r in $(seq 1 "$rounds"); do
  t0=$(now)
  "$prism" render "$scene" -o "$tmp/a.exr" --frames 0:1 --fps 24 --res "$res" --spp "$spp" --no-png 2> "$tmp/one.log"
  t1=$(now)
  "$prism" render "$scene" -o "$tmp/b.exr" --frames "0:$frames" --fps 24 --res "$res" --spp "$spp" --no-png 2> "$tmp/seq.log"
  t2=$(now)
  python3 - "$r" "$t0" "$t1" "$t2" "$frames" "$tmp/one.log" "$tmp/seq.log" <<'PY' | tee -a "$tmp/rows"
import re, sys
r, t0, t1, t2, n = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
line = [l for l in open(sys.argv[6]) if "rendered " in l][0]
load = float(re.search(r"load ([0-9.]+) s", line).group(1))
static = (t1 - t0) - load
frame = ((t2 - t1) - (t1 - t0)) / (n - 1)
print("%-6s %12.3f %12.3f %12.3f %10.3f" % (r, static, frame, load, frame / static))
PY
done
python3 - "$tmp/rows" "$tmp/seq.log" <<'PY'
import re, sys
rows = [l.split() for l in open(sys.argv[1])]
s = sum(float(x[1]) for x in rows) / len(rows)
q = sum(float(x[2]) for x in rows) / len(rows)
print("mean static frame %.3f s, mean sequence frame %.3f s: ratio %.3f (target <= 1.2)" % (s, q, q / s))
lines = [l for l in open(sys.argv[2]) if "rendered " in l][1:]
split = [[float(re.search(p, l).group(1)) for p in (r" in ([0-9.]+) s:", r"load ([0-9.]+) s", r"BVH ([0-9.]+) s")] for l in lines]
if split:
    print("last round, a sequence frame after the first (summary lines): render %.3f s, pose %.3f s, refit + lights %.3f s"
          % tuple(sum(x[i] for x in split) / len(split) for i in range(3)))
PY
