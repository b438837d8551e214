#!/usr/bin/env bash
# The main job on the built-in defaults (run by `tools/setup.sh demo`).
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p out
echo "== ColorChecker (N. Ohta) under D65, FL11 and HP2: XYZ, Lab, linear sRGB/wRGB"
build/bin/prism spectrum uplift/data/reflectances/colorchecker_n_ohta.csv --illuminant D65,FL11,HP2 \
  --csv > out/colorchecker.csv
head -n 5 out/colorchecker.csv
echo "... written to out/colorchecker.csv"
