#!/usr/bin/env bash
# bench_convergence.sh [PRISM]: relative RMSE against render time of fixed-spp
# path tracing and path tracing + adaptive sampling (--noise-threshold,
# issue 30), on DamagedHelmet under the uniform D65 sky and on the Cornell
# box, against a reference of 32x the spp fixed sampling needs for 1%
# (the same integrand: same scene, depth, illuminant; another seed).
# Prints one row per render (time = the render's own seconds from its
# summary line, no load), then per scene the time each method needs for 1%
# per-pixel relative RMSE, interpolated log-log between the two renders that
# bracket it, and their ratio. Metrics: bench/relative_rmse.cpp.
# Adaptive renders run at one threshold T (0.007, below the 1% target: a
# stopped pixel's relative error is about T) with the maximum spp swept as
# fixed renders sweep spp: what a user sets (--spp as for a fixed render,
# T to stop the pixels that are already good), so adaptive can only save.
# Env: SCENES="helmet cornell", DEPTH (5), THREADS (2), CACHE (a folder
# keeping the references between runs; default: none).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
prism=${1:-$here/build/bin/prism}
rmse=$(dirname "$prism")/bench_relative_rmse
depth=${DEPTH:-5}
threads=${THREADS:-2}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# scene: path, resolution, fixed spp list, reference spp, adaptive "max:T" list
declare -A path res fixed ref adaptive
path[helmet]=$here/tests/data/models/DamagedHelmet/DamagedHelmet.gltf
res[helmet]=64x36
fixed[helmet]="512 1024 2048"
ref[helmet]=49152
adaptive[helmet]="512:0.007 1024:0.007 2048:0.007"
path[cornell]=$here/scenes/cornell-box/cornell-box.gltf
res[cornell]=32x32
fixed[cornell]="1024 2048 4096"
ref[cornell]=98304
adaptive[cornell]="1024:0.007 2048:0.007 4096:0.007"

render() {  # out.exr spp [args...] -> prints seconds
  local out=$1 spp=$2
  shift 2
  "$prism" render "$scene" -o "$out" --res "$r" --spp "$spp" --max-depth "$depth" --threads "$threads" --no-png "$@" 2>&1 |
    sed -n 's/.* in \([0-9.]*\) s[:,].*/\1/p' | tail -1
}

printf "%-8s %-9s %-16s %9s %10s %10s %9s\n" scene method setting seconds global per-pixel mean-spp
for name in ${SCENES:-helmet cornell}; do
  scene=${path[$name]}
  r=${res[$name]}
  refexr=${CACHE:-$dir}/ref-$name-${r}-${ref[$name]}-d$depth.exr
  [ -f "$refexr" ] || render "$refexr" "${ref[$name]}" --seed 999 >/dev/null
  rows=()
  for n in ${fixed[$name]}; do
    t=$(render "$dir/f.exr" "$n" --seed 1)
    read -r g p < <("$rmse" "$dir/f.exr" "$refexr")
    printf "%-8s %-9s %-16s %9s %10s %10s %9s\n" "$name" fixed "spp $n" "$t" "$g" "$p" "$n"
    rows+=("fixed $t $p")
  done
  for a in ${adaptive[$name]}; do
    max=${a%%:*} thr=${a##*:}
    line=$("$prism" render "$scene" -o "$dir/a.exr" --res "$r" --spp "$max" --noise-threshold "$thr" --max-depth "$depth" \
             --threads "$threads" --no-png --seed 1 2>&1 | tail -1)
    t=$(sed -n 's/.* in \([0-9.]*\) s[:,].*/\1/p' <<<"$line")
    mean=$(sed -n 's/.*mean \([0-9.]*\),.*/\1/p' <<<"$line")
    read -r g p < <("$rmse" "$dir/a.exr" "$refexr")
    printf "%-8s %-9s %-16s %9s %10s %10s %9s\n" "$name" adaptive "max $max T $thr" "$t" "$g" "$p" "$mean"
    rows+=("adaptive $t $p")
  done
  printf '%s\n' "${rows[@]}" | python3 -c '
import math, sys
pts = {}
for line in sys.stdin:
    m, t, e = line.split()
    pts.setdefault(m, []).append((float(t), float(e)))
def time_at(points, target=0.01):
    points = sorted(points, key=lambda p: -p[1])  # decreasing error
    for (t0, e0), (t1, e1) in zip(points, points[1:]):
        if e0 >= target >= e1 and e0 > e1:
            a = (math.log(e0) - math.log(target)) / (math.log(e0) - math.log(e1))
            return math.exp(math.log(t0) + a * (math.log(t1) - math.log(t0)))
    # outside the bracket: extrapolate from the closest point with error ~ t^-1/2
    t, e = min(points, key=lambda p: abs(math.log(p[1] / target)))
    return t * (e / target) ** 2
tf, ta = time_at(pts["fixed"]), time_at(pts["adaptive"])
print("%s: time to 1%% per-pixel relative RMSE: fixed %.2f s, adaptive %.2f s, ratio %.2f" % (sys.argv[1], tf, ta, ta / tf))
' "$name"
done
