#!/usr/bin/env bash
# One hostile-input case through the real prism executable:
#   run_case.sh PRISM HOSTILE_DIR EXPECTED_EXIT EXPECTED_TEXT ARGS...
# Runs `PRISM ARGS...` in HOSTILE_DIR ({out} in ARGS is a fresh empty
# folder) and asserts: the exit code; for failures exactly one line on
# stderr, "prism: " + a message containing EXPECTED_TEXT (which names the
# file; several pieces may be joined by " && "; at most 1024 bytes), nothing on stdout and nothing left in {out}; for successes that
# EXPECTED_TEXT appears on stdout or stderr (an empty EXPECTED_TEXT: no
# check). Sanitizer reports or "internal error" always fail.
set -u
prism="$1"; dir="$2"; want_rc="$3"; want="$4"; shift 4
out="$(mktemp -d "${TMPDIR:-/tmp}/prism_hostile.XXXXXX")"
trap 'rm -rf "$out"' EXIT
args=()
for a in "$@"; do args+=("${a//\{out\}/$out}"); done
cd "$dir" || exit 2
"$prism" "${args[@]}" >"$out.stdout" 2>"$out.stderr"
rc=$?
fail() {
  echo "FAIL: $*"
  echo "--- command: prism ${args[*]} (in $dir)"
  echo "--- exit code: $rc"
  echo "--- stderr:"; head -c 4000 "$out.stderr"
  echo "--- stdout:"; head -c 2000 "$out.stdout"
  rm -f "$out.stdout" "$out.stderr"
  exit 1
}
if grep -qE "AddressSanitizer|LeakSanitizer|runtime error:|internal error" "$out.stderr"; then fail "sanitizer report or internal error"; fi
[ "$rc" = "$want_rc" ] || fail "exit code $rc, expected $want_rc"
if [ "$want_rc" != 0 ]; then
  lines=$(wc -l <"$out.stderr")
  [ "$lines" = 1 ] || fail "stderr has $lines lines, expected exactly one"
  head -c 7 "$out.stderr" | grep -q "^prism: " || fail "stderr does not start with 'prism: '"
  # One readable line: a message that quotes a data URI's payload is not.
  bytes=$(wc -c <"$out.stderr")
  [ "$bytes" -le 1024 ] || fail "the error line is $bytes bytes long (limit 1024)"
  # EXPECTED_TEXT may hold several pieces separated by " && " (cases.txt
  # cannot hold square brackets: CMake list syntax).
  rest="$want"
  while [ -n "$rest" ]; do
    piece="${rest%% && *}"
    [ "$piece" = "$rest" ] && rest="" || rest="${rest#* && }"
    grep -qF -- "$piece" "$out.stderr" || fail "stderr lacks the expected text: $piece"
  done
  [ ! -s "$out.stdout" ] || fail "stdout is not empty (partial output)"
  left=$(ls -A "$out")
  [ -z "$left" ] || fail "files left in the output folder: $left"
else
  [ -z "$want" ] || cat "$out.stdout" "$out.stderr" | grep -qF -- "$want" || fail "output lacks the expected text: $want"
fi
echo "ok: prism ${args[*]}"
echo "    $(head -c 300 "$out.stderr")"
rm -f "$out.stdout" "$out.stderr"
exit 0
