#!/usr/bin/env bash
# eval / fit / cube-info command-line cases (issues 29 and 35), each a ctest
# entry: cases.sh CASE PRISM REPO_DIR WORK_DIR
set -u
case_name="$1"; prism="$2"; repo="$3"; work="$4"
mkdir -p "$work"
cc="$repo/uplift/data/reflectances/colorchecker_n_ohta.csv"
ces="$repo/uplift/data/reflectances/cie_ces99.csv"
fail() { echo "FAIL ($case_name): $*"; exit 1; }

case "$case_name" in
heldout_summary)
  # Spectra that are not constraints of a cube are evaluated, not "0 of N":
  # CES-99 through the ColorChecker cube and the sigmoid cube, the same 99
  # spectra (and the same 9 outside the sRGB cube) for both.
  out=$("$prism" eval --constraints "$ces" --cube builtin-moment-srgb --cube builtin-sigmoid-srgb --illuminants D65,FL11 --json) ||
    fail "eval exited $?"
  python3 - "$out" <<'PY' || exit 1
import json, sys
d = json.loads(sys.argv[1])["cubes"]
m, s = d
err = []
for c in d:
    if c.get("evaluated") != 99: err.append(f"{c['cube']}: {c.get('evaluated')} evaluated")
    if c["overall"]["round_trips"] != 198: err.append(f"{c['cube']}: {c['overall']['round_trips']} round trips")
    if c.get("outside_cube") != 9: err.append(f"{c['cube']}: {c.get('outside_cube')} outside the cube")
    if not c["overall"]["mean"] > 0.1: err.append(f"{c['cube']}: mean {c['overall']['mean']}")
if m.get("held_out") != 99 or m.get("seeded") != 0: err.append(f"moment cube: seeded {m.get('seeded')}, held out {m.get('held_out')}")
if err: print("FAIL (heldout_summary): " + "; ".join(err)); sys.exit(1)
PY
  txt=$("$prism" eval --constraints "$ces" --cube builtin-moment-srgb --illuminants D65) || fail "eval exited $?"
  grep -q "99 spectra evaluated: 0 seeded, 0 constraints not seeded (metamer, collision), 99 not constraints of this cube (held out); 9 outside the cube" <<<"$txt" ||
    fail "summary line missing: $(grep evaluated <<<"$txt")"
  ;;
seeded_summary)
  # The ColorChecker through its own cube: 23 seeded, cyan outside; the
  # summary still covers all 24, the seeded ones on their own line.
  txt=$("$prism" eval --constraints "$cc" --cube builtin-moment-srgb --cube builtin-sigmoid-srgb --illuminants D65) || fail "eval exited $?"
  [ "$(grep -c '(24 round trips)' <<<"$txt")" = 2 ] || fail "both cubes must be summarised over 24 round trips"
  grep -q "24 spectra evaluated: 23 seeded, 0 constraints not seeded (metamer, collision), 0 not constraints of this cube (held out); 1 outside the cube" <<<"$txt" ||
    fail "moment counts: $(grep evaluated <<<"$txt")"
  grep -q "24 spectra evaluated (the cube has no constraints); 1 outside the cube" <<<"$txt" || fail "sigmoid counts"
  grep -q "seeded only .*(23 round trips)" <<<"$txt" || fail "no seeded-only line"
  ;;
illuminant_names)
  # -i, --illuminant and --illuminants are one option.
  a=$("$prism" eval --constraints "$cc" --cube builtin-sigmoid-srgb -i D65,A --csv) || fail "-i refused"
  b=$("$prism" eval --constraints "$cc" --cube builtin-sigmoid-srgb --illuminant D65,A --csv) || fail "--illuminant refused"
  c=$("$prism" eval --constraints "$cc" --cube builtin-sigmoid-srgb --illuminants D65,A --csv) || fail "--illuminants refused"
  [ "$a" = "$b" ] && [ "$b" = "$c" ] || fail "the three spellings differ"
  [ "$(wc -l <<<"$a")" = 49 ] || fail "expected 48 rows and a header"
  ;;
fit_aliases)
  # --lattice is fit's name; --res still works with exactly one warning line;
  # --max-storage-de likewise replaces --max-de; --threads 0 is all cores.
  "$prism" fit --model sigmoid --lattice 3 -o "$work/a.cube" >/dev/null 2>"$work/a.err" || fail "--lattice refused"
  [ -s "$work/a.err" ] && fail "--lattice warned: $(cat "$work/a.err")"
  "$prism" fit --model sigmoid --res 3 -o "$work/b.cube" >/dev/null 2>"$work/b.err" || fail "--res refused"
  [ "$(cat "$work/b.err")" = "prism: warning: --res is deprecated for fit; use --lattice" ] || fail "--res warning: $(cat "$work/b.err")"
  cmp -s "$work/a.cube" "$work/b.cube" || fail "--res and --lattice give different cubes"
  "$prism" fit --model sigmoid --lattice 3 --threads 0 -o "$work/c.cube" >/dev/null 2>&1 || fail "--threads 0 refused"
  cmp -s "$work/a.cube" "$work/c.cube" || fail "--threads 0 gives another cube"
  corn="$repo/uplift/data/reflectances/cornell_box.csv"
  "$prism" fit --model moment --constraints "$corn" --lattice 2 --max-storage-de 0.2 -o "$work/m1.cube" >/dev/null 2>"$work/m1.err" || fail "--max-storage-de refused"
  [ -s "$work/m1.err" ] && fail "--max-storage-de warned"
  "$prism" fit --model moment --constraints "$corn" --lattice 2 --max-de 0.2 -o "$work/m2.cube" >/dev/null 2>"$work/m2.err" || fail "--max-de refused"
  [ "$(cat "$work/m2.err")" = "prism: warning: --max-de is deprecated for fit; use --max-storage-de" ] || fail "--max-de warning: $(cat "$work/m2.err")"
  cmp -s "$work/m1.cube" "$work/m2.cube" || fail "--max-de and --max-storage-de give different cubes"
  "$prism" cube-info "$work/m1.cube" | grep -q "^max ΔE:      0.2" || fail "max ΔE not 0.2"
  ;;
cube_info_seeded)
  # cube-info lists the seeded constraints by name (README), and the others
  # with their reason.
  txt=$("$prism" cube-info builtin-moment-srgb) || fail "cube-info exited $?"
  grep -q "^seeded:      dark skin, light skin, blue sky" <<<"$txt" || fail "no list of seeded constraints"
  grep -q "^not seeded:  cyan (outside the cube)" <<<"$txt" || fail "cyan not listed as outside"
  ;;
cross_validate)
  # 2 folds of the Cornell box's 3 walls at 3^3, the learned fill and the
  # sigmoid cube: every spectrum scored once, the same bytes from 1 and 2
  # threads; the summary names both fills' candidates and the run time.
  corn="$repo/uplift/data/reflectances/cornell_box.csv"
  a=$("$prism" eval --constraints "$corn" --cross-validate 2 --lattice 3 --fill learned --cube builtin-sigmoid-srgb -i D65,FL11 --csv --threads 1) || fail "exit $?"
  b=$("$prism" eval --constraints "$corn" --cross-validate 2 --lattice 3 --fill learned --cube builtin-sigmoid-srgb -i D65,FL11 --csv --threads 2) || fail "exit $?"
  [ "$(grep -c . <<<"$(cut -d, -f5 <<<"$a" | sort -u)")" -gt 6 ] || fail "scores look constant"
  [ "$a" = "$b" ] || fail "1 and 2 threads differ"
  [ "$(head -1 <<<"$a")" = "candidate,constraint,fold,illuminant,delta_e00" ] || fail "header"
  [ "$(wc -l <<<"$a")" = $((1 + 2 * 3 * 2)) ] || fail "expected 2 candidates x 3 spectra x 2 illuminants"
  [ "$(cut -d, -f3 <<<"$a" | tail -n +2 | sort | uniq -c | awk '{print $1}' | tr '\n' ' ')" = "8 4 " ] || fail "folds not 2/1"
  txt=$("$prism" eval --constraints "$corn" --cross-validate 2 --lattice 2 --fill recalc,learned -i D65) || fail "exit $?"
  grep -q "^run time [0-9.]* s wall" <<<"$txt" || fail "no run time"
  grep -q "fill=learned: 2 fits" <<<"$txt" || fail "no learned candidate"
  grep -q "fill=recalc: 2 fits" <<<"$txt" || fail "no recalc candidate"
  ;;
*) fail "unknown case" ;;
esac
echo "ok: $case_name"
