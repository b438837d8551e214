#!/usr/bin/env bash
# Cost of the default --max-depth (issue 29): DamagedHelmet (uniform
# environment, Russian roulette as always) at depth 5 and 12 in rotated
# rounds, render seconds and Msamples/s from prism's summary line.
#   bench/max_depth_cost.sh [PRISM] [ROUNDS] [RES] [SPP]
set -euo pipefail
P=${1:-build/bin/prism}; ROUNDS=${2:-5}; RES=${3:-320x180}; SPP=${4:-32}
SCENE=${SCENE:-tests/data/models/DamagedHelmet/DamagedHelmet.gltf}
out=$(mktemp -d /tmp/prism_depth.XXXXXX)
trap 'rm -rf "$out"' EXIT
printf "%-6s %-6s %10s %12s %10s\n" round depth seconds Msamples/s Mrays/s
for r in $(seq 1 "$ROUNDS"); do
  order="5 12"; [ $((r % 2)) = 0 ] && order="12 5"
  for d in $order; do
    line=$("$P" render "$SCENE" --res "$RES" --spp "$SPP" --max-depth "$d" --threads 2 -o "$out/d$d.exr" 2>&1 | grep rendered)
    s=$(echo "$line" | sed -E 's/.* in ([0-9.]+) s:.*/\1/')
    ms=$(echo "$line" | sed -E 's/.*: ([0-9.]+) Msamples\/s.*/\1/')
    mr=$(echo "$line" | sed -E 's/.*, ([0-9.]+) Mrays\/s.*/\1/')
    printf "%-6s %-6s %10s %12s %10s\n" "$r" "$d" "$s" "$ms" "$mr"
  done
done
