#!/usr/bin/env bash
# Many-light benchmark (issue 14), run from the repository root after a
# Release build:  bench/bench_lights.sh [build/bin] [repeats]
# 1. Time per sample of the floor lit by an emissive sphere of 262144
#    triangles against the same sphere of 480, light BVH and power
#    selection, interleaved runs, fastest of N, 320x180, 32 spp, 2 threads.
#    Wall: the render step (the summary line). CPU: the fastest process CPU
#    time of the 32-spp runs minus the fastest of 8-spp runs (load and BVH
#    builds cancel), scaled to 32 spp. The "dark" rows render the same spheres without emission under
#    the uniform environment: no many-light sampling, so their ratio is the
#    geometry's own share (Embree traversal, shading of the hit triangles).
# 2. Noise on 64 small far-apart lights: mean CIEDE2000 (4x4 blocks) of a
#    16-spp render against a 1024-spp BVH reference, BVH vs power selection.
set -eu
bin="${1:-build/bin}"
reps="${2:-3}"
scenes=/tmp/prism-light-scenes
python3 bench/make_light_scenes.py "$scenes" >/dev/null
cam=(--look-from 0,3,6 --look-at 0,0.5,0 --yfov 0.8 --threads 2 --res 320x180)
declare -A best cpu32 cpu8
TIMEFORMAT='%U %S'
# run KEY SCENE SPP ARGS...: prints "render_wall cpu"
run() {
  local s=$1 spp=$2
  shift 2
  local out t
  out=$( { time "$bin/prism" render "$scenes/$s.gltf" -o /tmp/bench_lights.exr "${cam[@]}" --spp "$spp" "$@" 2>&1 >/dev/null; } 2>&1)
  t=$(echo "$out" | sed -n 's/.* spp in \([0-9.]*\) s.*/\1/p')
  echo "$t $(echo "$out" | tail -1 | awk '{print $1 + $2}')"
}
keep_min() {  # keep_min ARRAY KEY VALUE
  local -n arr=$1
  if [ -z "${arr[$2]:-}" ] || awk "BEGIN{exit !($3 < ${arr[$2]})}"; then arr[$2]=$3; fi
}
for r in $(seq "$reps"); do
  for n in 480 262k; do
    for ls in bvh power dark; do
      if [ $ls = dark ]; then s=dark_$n; args=(); else s=sphere_$n; args=(--no-env --light-sampler $ls); fi
      read -r w32 c32 < <(run $s 32 "${args[@]}")
      read -r _ c8 < <(run $s 8 "${args[@]}")
      keep_min best "$n/$ls" "$w32"
      keep_min cpu32 "$n/$ls" "$c32"
      keep_min cpu8 "$n/$ls" "$c8"
    done
  done
done
declare -A cpu
for k in "${!best[@]}"; do cpu[$k]=$(awk "BEGIN{print (${cpu32[$k]} - ${cpu8[$k]}) * 32 / 24}"); done
samples=$((320 * 180 * 32))
echo "| sphere (320x180, 32 spp, 2 threads, fastest of $reps) | render wall s | cpu s (per 32 spp) | cpu us per sample | 262k / 480 wall | 262k / 480 cpu |"
echo "| --- | --- | --- | --- | --- | --- |"
for ls in bvh power dark; do
  for n in 480 262k; do
    what="emissive, $ls"
    [ $ls = dark ] && what="not emissive, uniform environment"
    t=${best[$n/$ls]} c=${cpu[$n/$ls]}
    rw=$(awk "BEGIN{printf \"%.2f\", ${best[262k/$ls]} / ${best[480/$ls]}}")
    rc=$(awk "BEGIN{printf \"%.2f\", ${cpu[262k/$ls]} / ${cpu[480/$ls]}}")
    printf "| %s, %s | %s | %.2f | %.3f | %s | %s |\n" "$n" "$what" "$t" "$c" "$(awk "BEGIN{print $c * 1e6 / $samples}")" \
      "$([ $n = 262k ] && echo "$rw")" "$([ $n = 262k ] && echo "$rc")"
  done
done
many=(--look-from 0,14,14 --look-at 0,0,0 --yfov 0.9 --no-env --threads 2 --res 256x144 --max-depth 1)
"$bin/prism" render "$scenes/many_lights.gltf" -o /tmp/bench_many_ref.exr "${many[@]}" --spp 1024 --seed 9 2>/dev/null
echo
echo "| 64 far-apart lights, 16 spp vs 1024-spp reference | mean CIEDE2000 |"
echo "| --- | --- |"
for ls in bvh power; do
  "$bin/prism" render "$scenes/many_lights.gltf" -o /tmp/bench_many_$ls.exr "${many[@]}" --spp 16 --light-sampler $ls 2>/dev/null
  de=$("$bin/bench_compare_exr" /tmp/bench_many_$ls.exr /tmp/bench_many_ref.exr | sed -n 's/.*blocks: \([0-9.]*\) .*/\1/p')
  echo "| $ls | $de |"
done
