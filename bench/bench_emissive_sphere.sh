#!/usr/bin/env bash
# bench_emissive_sphere.sh [PRISM] [ROUNDS] [BASE]: the many-emissive-triangles
# target of issue 30 on the scene Blender's glTF exporter writes
# (bench/blender/emissive_sphere.py: a double-sided UV sphere of 512
# segments x 256 rings, 261k triangles, Emission Strength 1, over a grey
# floor, the camera seeing it), against the same sphere of 16 segments.
# Per threads (1, 2) and spp (16, 64, 256): the CPU time per sample of
# the render step, (user + sys of a render at that spp − the same at 1 spp,
# which holds the load and the BVH builds) / the samples between, the
# fastest of ROUNDS (3) rounds with scenes (and builds) interleaved, and the
# ratio 512 / 16 (target <= 1.3). CPU time, not wall: on the shared VM the
# wall time of a render moved 2x between rounds; the CPU time moves far
# less. Each spp renders about 3.7 million samples (640x360 at 16 spp,
# 320x180 at 64, 160x90 at 256) so that the load's variance stays small
# beside the render's. With BASE (another prism build) its rows run in the
# same rounds, interleaved. The scenes are written once to
# /tmp/prism-emissive-sphere (Debian's blender).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
prism=${1:-$here/build/bin/prism}
rounds=${2:-3}
base=${3:-}
dir=/tmp/prism-emissive-sphere
mkdir -p "$dir"
for n in 512 16; do
  [ -f "$dir/sphere_$n.gltf" ] ||
    blender -b --factory-startup -noaudio -P "$here/bench/blender/emissive_sphere.py" -- "$dir/sphere_$n.gltf" "$n" >/dev/null 2>&1 ||
    { echo "bench_emissive_sphere.sh: blender could not write $dir/sphere_$n.gltf" >&2; exit 1; }
done
declare -A best
builds=(new)
[ -n "$base" ] && builds+=(base)
cpu() {  # exe scene res spp threads -> user+sys seconds
  /usr/bin/time -f "%U %S" "$1" render "$dir/sphere_$2.gltf" -o "$dir/out.exr" --res "$3" --spp "$4" --threads "$5" \
    --no-png 2>&1 >/dev/null | tail -1 | awk '{print $1 + $2}'
}
declare -A resof=([16]=640x360 [64]=320x180 [256]=160x90)
echo "| build | threads | spp | 16 segments us/sample | 512 segments us/sample | 512 / 16 |"
echo "|---|---|---|---|---|---|"
for threads in 1 2; do
  for spp in 16 64 256; do
    r=${resof[$spp]}
    for ((round = 0; round < rounds; ++round)); do
      for b in "${builds[@]}"; do
        exe=$prism
        [ "$b" = base ] && exe=$base
        for n in 16 512; do
          t1=$(cpu "$exe" "$n" "$r" 1 "$threads")
          tn=$(cpu "$exe" "$n" "$r" "$spp" "$threads")
          [ -n "$t1" ] && [ -n "$tn" ] || { echo "bench_emissive_sphere.sh: $exe failed on sphere_$n" >&2; exit 1; }
          t=$(awk "BEGIN{print $tn - $t1}")
          k=$b/$threads/$spp/$n
          if [ -z "${best[$k]:-}" ] || awk "BEGIN{exit !($t < ${best[$k]})}"; then best[$k]=$t; fi
        done
      done
    done
    px=$((${r%x*} * ${r#*x} * (spp - 1)))
    for b in "${builds[@]}"; do
      awk -v a="${best[$b/$threads/$spp/16]}" -v c="${best[$b/$threads/$spp/512]}" -v px="$px" -v th="$threads" -v spp="$spp" \
        -v b="$b" 'BEGIN{printf "| %s | %d | %d | %.3f | %.3f | %.2f |\n", b, th, spp, a / px * 1e6, c / px * 1e6, c / a}'
    done
  done
done
