#!/usr/bin/env bash
# Refits the three small good_*.cube inputs of the hostile suite (after a
# change of the cube format), then rewrites every derived file:
#   tests/cli/hostile/make_good_cubes.sh [BUILD_DIR]   (default: build)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
prism="$(cd "$here/../../.." && pwd)/${1:-build}/bin/prism"
cd "$here/cube"
"$prism" fit --model sigmoid --space srgb --lattice 2 -o good_sigmoid_srgb.cube >/dev/null
"$prism" fit --model sigmoid --space wrgb --lattice 2 -o good_sigmoid_wrgb.cube >/dev/null
cp "$here/../../../uplift/data/reflectances/cornell_box.csv" cornell_box.csv
"$prism" fit --model moment --constraints cornell_box.csv --lattice 2 -o good_moment_srgb.cube >/dev/null
rm cornell_box.csv
cd "$here" && python3 make_hostile.py
