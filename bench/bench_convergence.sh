#!/usr/bin/env bash
# bench_convergence.sh [PRISM]: convergence of the integrators (issue 30),
# run from the repository root after a Release build; nice it on a shared
# machine. Two parts, both against a reference of the same integrand (same
# scene, resolution, depth, illuminant; another seed):
#
# 1. Equal time. Per scene and method (INTEGRATORS: path, path+adaptive,
#    bdpt, bdpt+adaptive) a render of BUDGET seconds (--time-limit, --spp
#    1000000), ROUNDS rounds with the methods' order rotated each round; the
#    relative RMSE each reached (bench/relative_rmse.cpp: "global",
#    "per-pixel", and "caustic", the global form inside the scene's caustic
#    rectangle, scenes/convergence/regions.json: the error of the caustic's
#    light, which fireflies in its dark surround would swamp in the
#    per-pixel form), the mean over
#    rounds, and its ratio to path's. Adaptive rows add --noise-threshold
#    T = 0.7 x the per-pixel RMSE of a path probe of BUDGET s, at most 0.02
#    (below what fixed sampling reaches in BUDGET, so the render runs to the
#    time limit with its samples allocated for that error; the cap keeps a
#    caustic scene's firefly-ridden per-pixel error from ending the render
#    at the first pass).
#    A method the build refuses (probed once with its options on a 4x4
#    render: `--integrator bdpt` before BDPT is merged, or bdpt with
#    --noise-threshold) prints one row "not available" and the reason; a
#    render that fails mid-run prints "failed" and its message; nothing is
#    skipped silently.
#    Reference: REF_SPP = 32 x the spp the reference integrator reached in
#    one BUDGET render, rendered once (kept in CACHE when set). Its
#    integrator: path, except bdpt for the caustic scenes (prism,
#    sphere-lamp, sphere-point, liquid) when this build has it: a 32x path
#    reference of a caustic still carries 1/sqrt(32) = 0.18 of path's own
#    error, too close to the 0.2x bdpt target to resolve it, and path never
#    renders the point light's caustic at all. Without bdpt those scenes
#    fall back to path, and the row says so.
# 2. Time to 1% (T1 scenes, default "helmet cornell"): fixed-spp path
#    (spp swept) and path + adaptive (T swept: 0.014, 0.01, 0.007, the
#    per-pixel relative RMSE it aims at, with a high --spp), ROUNDS2 rounds
#    (default 2, the order reversed every other round), the time each needs
#    for 1% per-pixel relative RMSE, interpolated
#    log-log between the two renders that bracket it, and the ratio (target
#    <= 0.6), from wall seconds and from CPU seconds (the process's user +
#    sys minus a 1-spp render's: on a shared machine the robust one). Its reference is 32x the spp fixed sampling needs for 1%
#    (helmet 49152, Cornell 98304 spp). Resolutions RES2_HELMET (32x18) and
#    RES2_CORNELL (16x16): a quarter of the pixels of the 2026-12-21
#    measurement (64x36, 32x32), to keep the default run near 10 minutes.
#
# Env: SCENES (part 1; default "prism liquid sphere-lamp sphere-point
# helmet-sky helmet-hdri cornell"; "none" skips part 1, and says so), INTEGRATORS, BUDGET (s, 1), ROUNDS (2),
# T1 ("helmet cornell"; "none" skips part 2, and says so), INTEGRATOR2
# (part 2's integrator for both its fixed and adaptive renders: path, the
# default, or bdpt; the reference stays path), DEPTH (scene's
# own or 5 for the helmet), THREADS (2), CACHE (a folder keeping the
# references between runs; default: none, a temporary folder).
# Times are the render's own seconds from its summary line (no load).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
prism=${1:-$here/build/bin/prism}
rmse=$(dirname "$prism")/bench_relative_rmse
threads=${THREADS:-2}
budget=${BUDGET:-1}
rounds=${ROUNDS:-2}
integrators=${INTEGRATORS:-path path+adaptive bdpt bdpt+adaptive}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cache=${CACHE:-$dir}
mkdir -p "$cache"
conv=$here/scenes/convergence
helmet=$here/tests/data/models/DamagedHelmet/DamagedHelmet.gltf

# scene: glTF, resolution, extra options
declare -A path res opts
path[prism]=$here/scenes/materials/prism-spectrum.gltf;  res[prism]=64x36;       opts[prism]=""
path[liquid]=$conv/liquid-glass-lamp.gltf;               res[liquid]=64x36;      opts[liquid]=""
path[sphere-lamp]=$conv/glass-sphere-lamp.gltf;          res[sphere-lamp]=64x36; opts[sphere-lamp]=""
path[sphere-point]=$conv/glass-sphere-point.gltf;        res[sphere-point]=64x36; opts[sphere-point]=""
path[helmet-sky]=$helmet;                                res[helmet-sky]=64x36;  opts[helmet-sky]="--max-depth 5"
path[helmet-hdri]=$helmet;                               res[helmet-hdri]=64x36; opts[helmet-hdri]="--max-depth 5 --env-map $conv/city.exr"
path[cornell]=$here/scenes/cornell-box/cornell-box.gltf; res[cornell]=32x32;     opts[cornell]="--max-depth 5"
caustic_scenes=" prism liquid sphere-lamp sphere-point "

region() {  # scene -> "x0,y0,x1,y1" or empty
  python3 -c 'import json, sys
r = json.load(open(sys.argv[1])).get(sys.argv[2])
print(",".join(str(v) for v in r["rect"]) if r else "")' "$conv/regions.json" "$1"
}
seconds() { sed -n 's/.* in \([0-9.]*\) s[:,].*/\1/p' | tail -1; }
# integrator_args METHOD -> the options of that method ("" for path: a build
# without --integrator renders path by default)
integrator_args() {
  case $1 in
    path | path+adaptive) echo "" ;;
    bdpt | bdpt+adaptive) echo "--integrator bdpt" ;;
    *) echo "bench_convergence.sh: unknown method '$1'" >&2; exit 2 ;;
  esac
}
declare -A refused
method_args() {  # METHOD -> its options for a probe (adaptive: a threshold too)
  local args
  args=$(integrator_args "$1")
  [[ $1 == *+adaptive ]] && args="$args --noise-threshold 0.5 --min-spp 1"
  echo "$args"
}
available() {  # METHOD: 0 when this build renders it; the reason in refused[METHOD]
  local args
  if [ -z "${refused[$1]+x}" ]; then
    args=$(method_args "$1")
    # shellcheck disable=SC2086
    if msg=$("$prism" render "${path[cornell]}" -o "$dir/probe.exr" --res 4x4 --spp 1 --no-png $args 2>&1); then
      refused[$1]=""
    else
      refused[$1]=$(head -1 <<<"$msg")
    fi
  fi
  [ -z "${refused[$1]}" ]
}
# render SCENE OUT.exr ARGS... -> the summary line
render() {
  local name=$1 out=$2
  shift 2
  # shellcheck disable=SC2086
  "$prism" render "${path[$name]}" -o "$out" --res "${res[$name]}" --threads "$threads" --no-png ${opts[$name]} "$@" 2>&1 | tail -1
}
spp_of() { sed -n 's/.* at \([0-9]*\) spp.*/\1/p; s/.*mean \([0-9.]*\),.*/\1/p' | tail -1; }

part1=${SCENES:-prism liquid sphere-lamp sphere-point helmet-sky helmet-hdri cornell}
[ "$part1" = none ] && part1="" && echo "# part 1 (equal time) not run: SCENES=none"
[ -n "$part1" ] && echo "# part 1: equal time, $budget s per render, $rounds rounds (methods rotated), $threads threads"
[ -n "$part1" ] && printf "%-12s %-14s %-7s %-8s %8s %9s %9s %9s %7s %7s %s\n" scene method T seconds spp global \
  per-pixel caustic "pp/path" "ca/path" reference
methods=($integrators)
for name in $part1; do
  [ -n "${path[$name]:-}" ] || { echo "bench_convergence.sh: unknown scene '$name'" >&2; exit 2; }
  box=$(region "$name")
  refint=path
  note=""
  if [[ $caustic_scenes == *" $name "* ]]; then
    if available bdpt; then refint=bdpt; else note=" (bdpt not available: path reference, see the header)"; fi
  fi
  refargs=$(integrator_args "$refint")
  # a path render of BUDGET s: the adaptive threshold, and the reference's
  # spp when path is the reference integrator
  probe=$(render "$name" "$dir/probe-path.exr" --spp 1000000 --time-limit "$budget" --seed 7)
  probe_spp=$(spp_of <<<"$probe")
  # shellcheck disable=SC2086
  [ "$refint" = path ] || probe_spp=$(render "$name" "$dir/probe.exr" --spp 1000000 --time-limit "$budget" --seed 7 $refargs | spp_of)
  ref_spp=$((32 * probe_spp))
  old=$(ls "$cache"/ref-"$name"-"${res[$name]}"-"$refint"-*.exr 2>/dev/null | head -1 || true)
  if [ -n "$old" ]; then
    refexr=$old ref_spp=${old##*-} ref_spp=${ref_spp%.exr}
  else
    refexr=$cache/ref-$name-${res[$name]}-$refint-$ref_spp.exr
    # shellcheck disable=SC2086
    render "$name" "$refexr" --spp "$ref_spp" --seed 999 $refargs >/dev/null
  fi
  read -r _ p0 < <("$rmse" "$dir/probe-path.exr" "$refexr")
  thr=$(awk "BEGIN{t = 0.7 * $p0; printf \"%.4f\", t < 0.02 ? t : 0.02}")
  declare -A sum_g=() sum_p=() sum_c=() sum_t=() sum_n=() done_rounds=() failed=()
  k=${#methods[@]}
  for ((round = 0; round < rounds; ++round)); do
    for ((i = 0; i < k; ++i)); do
      m=${methods[$(((i + round) % k))]}
      available "$m" || continue
      args=$(integrator_args "$m")
      [[ $m == *+adaptive ]] && args="$args --noise-threshold $thr"
      # shellcheck disable=SC2086
      if ! line=$(render "$name" "$dir/m.exr" --spp 1000000 --time-limit "$budget" --seed $((1 + round)) $args); then
        failed[$m]="${failed[$m]:-}round $round: $line; "
        continue
      fi
      read -r g p c < <("$rmse" "$dir/m.exr" "$refexr" ${box:+--region "$box"})
      sum_g[$m]=$(awk "BEGIN{print ${sum_g[$m]:-0} + $g}")
      sum_p[$m]=$(awk "BEGIN{print ${sum_p[$m]:-0} + $p}")
      sum_c[$m]=$(awk "BEGIN{print ${sum_c[$m]:-0} + ${c:-0}}")
      sum_t[$m]=$(awk "BEGIN{print ${sum_t[$m]:-0} + $(seconds <<<"$line")}")
      sum_n[$m]=$(awk "BEGIN{print ${sum_n[$m]:-0} + $(spp_of <<<"$line")}")
      done_rounds[$m]=$((${done_rounds[$m]:-0} + 1))
    done
  done
  for m in "${methods[@]}"; do
    if ! available "$m"; then
      printf "%-12s %-14s not available: %s\n" "$name" "$m" "${refused[$m]}"
      continue
    fi
    [ -z "${failed[$m]:-}" ] || printf "%-12s %-14s failed: %s\n" "$name" "$m" "${failed[$m]}"
    n=${done_rounds[$m]:-0}
    [ "$n" -gt 0 ] || { printf "%-12s %-14s no round ran\n" "$name" "$m"; continue; }
    awk -v s="$name" -v m="$m" -v n="$n" -v t="${sum_t[$m]}" -v spp="${sum_n[$m]}" -v g="${sum_g[$m]}" \
      -v p="${sum_p[$m]}" -v c="${sum_c[$m]}" -v p0="${sum_p[path]:-0}" -v c0="${sum_c[path]:-0}" \
      -v n0="${done_rounds[path]:-1}" -v box="$box" -v ref="$refint $ref_spp spp$note" -v thr="$thr" 'BEGIN{
        pp = p0 > 0 ? sprintf("%.2f", (p / n) / (p0 / n0)) : "-"
        ca = (box != "" && c0 > 0) ? sprintf("%.2f", (c / n) / (c0 / n0)) : "-"
        cs = box != "" ? sprintf("%.4f", c / n) : "-"
        tt = m ~ /adaptive/ ? thr : "-"
        printf "%-12s %-14s %-7s %-8.2f %8.0f %9.4f %9.4f %9s %7s %7s %s\n", s, m, tt, t / n, spp / n, g / n, p / n, cs, pp, ca, ref }'
  done
  unset sum_g sum_p sum_c sum_t sum_n done_rounds failed
done

# part 2: time to 1% per-pixel relative RMSE, fixed-spp path against path + adaptive
t1=${T1:-helmet cornell}
if [ "$t1" = none ]; then
  echo "# part 2 (time to 1%) not run: T1=none"
  exit 0
fi
declare -A fixed ref2 adaptive
path[helmet]=$helmet; res[helmet]=${RES2_HELMET:-32x18}; opts[helmet]="--max-depth 5"
fixed[helmet]="512 1024 2048"; ref2[helmet]=49152; adaptive[helmet]="16384:0.014 16384:0.01 16384:0.007"
res[cornell]=${RES2_CORNELL:-16x16}
fixed[cornell]="2048 4096 8192"; ref2[cornell]=98304; adaptive[cornell]="65536:0.014 65536:0.01 65536:0.007"
rounds2=${ROUNDS2:-2}
integrator2=${INTEGRATOR2:-path}
args2=$(integrator_args "$integrator2")
echo "# part 2: time to 1% per-pixel relative RMSE, $integrator2: fixed spp against adaptive ($threads threads, $rounds2 rounds, order reversed every other round; seconds and cpu-s: means over rounds)"
printf "%-8s %-9s %-16s %9s %9s %10s %10s %9s\n" scene method setting seconds cpu-s global per-pixel mean-spp
for name in $t1; do
  refexr=$cache/ref2-$name-${res[$name]}-${ref2[$name]}.exr
  [ -f "$refexr" ] || render "$name" "$refexr" --spp "${ref2[$name]}" --seed 999 >/dev/null
  rows=()
  # fixed and adaptive settings interleaved; odd rounds run them in reverse
  settings=()
  set -- ${fixed[$name]}
  for a in ${adaptive[$name]}; do settings+=("fixed:$1" "adaptive:$a"); shift; done
  # CPU seconds of the render step: the process's user + sys minus that of
  # a 1-spp render (load, BVH, textures). Wall seconds of the render step
  # swung 10x between runs on the shared VM; CPU time far less (an
  # adaptive render's passes wait at each pass's end when a thread is
  # descheduled: wall time, not work).
  cpu_of() { /usr/bin/time -f "CPU %U %S" "$@" 2>&1 >/dev/null | sed -n 's/^CPU \([0-9.]*\) \([0-9.]*\)$/\1 \2/p' | awk '{print $1 + $2}'; }
  declare -A tsum=() csum=() result=()
  for ((round = 0; round < rounds2; ++round)); do
    # the 1-spp baseline, once per round (the load changes between rounds)
    # shellcheck disable=SC2086
    cpu1=$(cpu_of "$prism" render "${path[$name]}" -o "$dir/f.exr" --res "${res[$name]}" --threads "$threads" --no-png $args2 \
      ${opts[$name]} --spp 1 --seed 1)
    order=("${settings[@]}")
    if ((round % 2 == 1)); then
      order=()
      for ((i = ${#settings[@]} - 1; i >= 0; --i)); do order+=("${settings[$i]}"); done
    fi
    for s in "${order[@]}"; do
      kind=${s%%:*} v=${s#*:}
      if [ "$kind" = fixed ]; then
        args=(--spp "$v")
        mean=$v
      else
        max=${v%%:*} thr=${v##*:}
        args=(--spp "$max" --noise-threshold "$thr")
      fi
      # shellcheck disable=SC2086
      out=$( { /usr/bin/time -f "CPU %U %S" "$prism" render "${path[$name]}" -o "$dir/f.exr" --res "${res[$name]}" \
        --threads "$threads" --no-png ${opts[$name]} $args2 "${args[@]}" --seed 1; } 2>&1)
      line=$(grep '^prism: rendered' <<<"$out" | tail -1)
      [ "$kind" = fixed ] || mean=$(sed -n 's/.*mean \([0-9.]*\),.*/\1/p' <<<"$line")
      t=$(seconds <<<"$line")
      c=$(sed -n 's/^CPU \([0-9.]*\) \([0-9.]*\)$/\1 \2/p' <<<"$out" | awk -v b="$cpu1" '{printf "%.3f", $1 + $2 - b}')
      read -r g p < <("$rmse" "$dir/f.exr" "$refexr")
      tsum[$s]=$(awk "BEGIN{print ${tsum[$s]:-0} + $t}")
      csum[$s]=$(awk "BEGIN{print ${csum[$s]:-0} + $c}")
      result[$s]="$g $p $mean"  # exact functions of the seed: the same every round
    done
  done
  for s in "${settings[@]}"; do
    kind=${s%%:*} v=${s#*:}
    if [ "$kind" = fixed ]; then label="spp $v"; else label="max ${v%%:*} T ${v##*:}"; fi
    read -r g p mean <<<"${result[$s]}"
    t=$(awk "BEGIN{printf \"%.2f\", ${tsum[$s]} / $rounds2}")
    c=$(awk "BEGIN{printf \"%.2f\", ${csum[$s]} / $rounds2}")
    printf "%-8s %-9s %-16s %9s %9s %10s %10s %9s\n" "$name" "$kind" "$label" "$t" "$c" "$g" "$p" "$mean"
    rows+=("$kind $t $c $p")
  done
  unset tsum csum result
  printf '%s\n' "${rows[@]}" | python3 -c '
import math, sys
pts = {}
for line in sys.stdin:
    m, t, c, e = line.split()
    pts.setdefault(m, []).append((float(t), float(c), float(e)))
def time_at(points, target=0.01):
    points = sorted(points, key=lambda p: -p[1])  # decreasing error
    for (t0, e0), (t1, e1) in zip(points, points[1:]):
        if e0 >= target >= e1 and e0 > e1:
            a = (math.log(e0) - math.log(target)) / (math.log(e0) - math.log(e1))
            return math.exp(math.log(t0) + a * (math.log(t1) - math.log(t0)))
    # outside the bracket: extrapolate from the closest point with error ~ t^-1/2
    t, e = min(points, key=lambda p: abs(math.log(p[1] / target)))
    return t * (e / target) ** 2
for k, what in ((0, "wall"), (1, "CPU")):
    tf = time_at([(p[k], p[2]) for p in pts["fixed"]])
    ta = time_at([(p[k], p[2]) for p in pts["adaptive"]])
    print("%s: %s time to 1%% per-pixel relative RMSE: fixed %.2f s, adaptive %.2f s, ratio %.2f (target <= 0.6)" %
          (sys.argv[1], what, tf, ta, ta / tf))
' "$name"
done
