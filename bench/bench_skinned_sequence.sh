#!/bin/bash
# Per-frame cost of a skinned, shape-keyed sequence against a static frame of
# the same scene (issue 33's target: <= 1.2x at 64 spp, the scene loaded once).
#   bench/bench_skinned_sequence.sh PRISM SCENE.gltf [ROUNDS] [RES] [SPP] [FRAMES]
# SCENE: e.g. the character of bench/blender/blender_animation.py (rings=200
# segments=256: 51k vertices, 102k triangles). Per round, rotated: one static
# render at t = 0.5 (--frame-time; its cost is the render plus the BVH and
# lights build, load excluded) and one sequence --frames 0:FRAMES (--fps 24;
# a frame after the first costs its render plus the re-pose, re-skinning,
# refit, lights and camera: the "load" and "BVH" figures of its summary line).
# Prints a table of seconds per frame and the ratio.
set -euo pipefail
prism=$1 scene=$2 rounds=${3:-3} res=${4:-320x240} spp=${5:-64} frames=${6:-6}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cost() {  # sum of render + load + BVH seconds of the summary lines, per line
  python3 -c '
import re, sys
skip = int(sys.argv[1])
rows = [l for l in sys.stdin if l.startswith("prism: rendered")]
for l in rows[skip:]:
    r = float(re.search(r" in ([0-9.]+) s", l).group(1))
    load = float(re.search(r"load ([0-9.]+) s", l).group(1))
    bvh = float(re.search(r"BVH ([0-9.]+) s", l).group(1))
    print("%.4f %.4f %.4f" % (r, load if skip else 0.0, bvh))
' "$1"
}
printf "%-6s %-10s %10s %10s %10s %10s\n" round kind render pose+load bvh+lights total
for r in $(seq 1 "$rounds"); do
  "$prism" render "$scene" -o "$tmp/s.exr" --frame-time 0.5 --res "$res" --spp "$spp" --no-png 2>&1 | cost 0 > "$tmp/static"
  "$prism" render "$scene" -o "$tmp/q.exr" --frames "0:$frames" --fps 24 --res "$res" --spp "$spp" --no-png 2>&1 | cost 1 > "$tmp/seq"
  read -r a b c < "$tmp/static"
  printf "%-6s %-10s %10.3f %10.3f %10.3f %10.3f\n" "$r" static "$a" "$b" "$c" "$(python3 -c "print($a+$b+$c)")"
  python3 - "$r" "$tmp/seq" <<'PY'
import sys
rows = [tuple(map(float, l.split())) for l in open(sys.argv[2])]
n = len(rows)
a, b, c = (sum(x[i] for x in rows) / n for i in range(3))
print("%-6s %-10s %10.3f %10.3f %10.3f %10.3f" % (sys.argv[1], "seq/frame", a, b, c, a + b + c))
PY
  cat "$tmp/static" >> "$tmp/all_static"
  cat "$tmp/seq" >> "$tmp/all_seq"
done
python3 - "$tmp/all_static" "$tmp/all_seq" <<'PY'
import sys
def mean_total(p):
    rows = [sum(map(float, l.split())) for l in open(p)]
    return sum(rows) / len(rows)
s, q = mean_total(sys.argv[1]), mean_total(sys.argv[2])
print("mean static frame %.3f s, mean sequence frame %.3f s: ratio %.3f (target <= 1.2)" % (s, q, q / s))
PY
