#!/usr/bin/env bash
# Cost per sample of issue 32's camera and film options against the plain
# render, in rotated rounds (docs/benchmarking.md): DamagedHelmet, the same
# seed and samples, variants `plain`, `lens` (a thin lens too small to blur,
# f/100000: the lens code's own cost on the same image), `dof` (--aperture
# 2.8 --focus-distance 3: also the blur's effect on what rays hit),
# `alpha` (--transparent), `ground` (--ground). Prints
# per round the render seconds of each variant (the summary line's "in S
# s", rendering only) and the median ratio to `plain`.
#   bench/bench_lens_alpha.sh [PRISM] [ROUNDS] [RES] [SPP]
set -euo pipefail
P=${1:-build/bin/prism}; R=${2:-5}; RES=${3:-320x180}; SPP=${4:-32}
S=tests/data/models/DamagedHelmet/DamagedHelmet.gltf
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
declare -A opts=([plain]="" [lens]="--aperture 100000 --focus-distance 3" [dof]="--aperture 2.8 --focus-distance 3" [alpha]="--transparent" [ground]="--ground")
names=(plain lens dof alpha ground)
declare -A all
for ((r = 0; r < R; r++)); do
  line="round $r:"
  for ((k = 0; k < ${#names[@]}; k++)); do
    n=${names[$(((k + r) % ${#names[@]}))]}
    # shellcheck disable=SC2086
    s=$("$P" render "$S" -o "$out/$n.exr" --res "$RES" --spp "$SPP" --threads 2 --no-png ${opts[$n]} 2>&1 |
        sed -n 's/.* in \([0-9.]*\) s:.*/\1/p' | tail -1)
    all[$n]="${all[$n]:-} $s"
    line="$line $n $s"
  done
  echo "$line"
done
median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
p=$(echo "${all[plain]}" | median)
printf '%-8s %10s %8s\n' variant "median s" "x plain"
for n in "${names[@]}"; do
  m=$(echo "${all[$n]}" | median)
  printf '%-8s %10s %8.3f\n' "$n" "$m" "$(echo "$m / $p" | bc -l)"
done
