#!/usr/bin/env bash
# A/B timing of two prism render commands on a noisy machine:
#   bench/bench_ab.sh ROUNDS A-ARGS... ::: B-ARGS...
# e.g.
#   bench/bench_ab.sh 4 /tmp/old/prism render scene.gltf --spp 16 \
#       ::: build/bin/prism render scene.gltf --spp 16
# A and B run at the same time, pinned to one core each (taskset), with
# --threads 1 and --no-png added; the cores swap every round. Host noise
# (other VMs, frequency) then hits both alike, and swapping cancels the
# cores' own difference (up to 20% on the 2-core development VM), which
# back-to-back runs cannot. Prints each round's render-step seconds (the
# summary line's "in S s") and the geometric mean of B/A over the rounds
# (use an even number). Each command writes its own /tmp EXR.
set -eu
rounds=$1
shift
a=() b=()
while [ $# -gt 0 ] && [ "$1" != ":::" ]; do a+=("$1"); shift; done
[ $# -gt 0 ] || { echo "bench_ab.sh: missing ':::' between the two commands" >&2; exit 2; }
shift
b=("$@")
[ ${#a[@]} -gt 0 ] && [ ${#b[@]} -gt 0 ] || { echo "bench_ab.sh: two commands are needed" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
step() { sed -n 's/.* spp in \([0-9.]*\) s.*/\1/p'; }
ta=() tb=()
for r in $(seq "$rounds"); do
  if [ $((r % 2)) = 1 ]; then ca=0 cb=1; else ca=1 cb=0; fi
  taskset -c $ca "${a[@]}" -o "$dir/a.exr" --threads 1 --no-png 2>&1 | step > "$dir/ta" &
  taskset -c $cb "${b[@]}" -o "$dir/b.exr" --threads 1 --no-png 2>&1 | step > "$dir/tb" &
  wait
  [ -s "$dir/ta" ] && [ -s "$dir/tb" ] || { echo "bench_ab.sh: a render failed (run it alone to see why)" >&2; exit 1; }
  ta+=("$(cat "$dir/ta")") tb+=("$(cat "$dir/tb")")
  echo "round $r: A on core $ca ${ta[-1]} s, B on core $cb ${tb[-1]} s"
done
python3 - "${ta[*]}" "${tb[*]}" <<'EOF'
import math, sys
a = [float(x) for x in sys.argv[1].split()]
b = [float(x) for x in sys.argv[2].split()]
g = math.exp(sum(math.log(y / x) for x, y in zip(a, b)) / len(a))
print(f"| rounds | A fastest s | B fastest s | B / A (geometric mean) |")
print(f"| --- | --- | --- | --- |")
print(f"| {len(a)} | {min(a):.2f} | {min(b):.2f} | {g:.3f} |")
EOF
