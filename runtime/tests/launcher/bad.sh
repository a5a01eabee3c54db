#!/usr/bin/env bash
# bad.sh: the bad-input corpus (runtime/tests/bad/CASE/). Each case must make
# ubx-launch exit 1 (not crash) with the exact first stderr line stored in
# CASE/expected.txt, both when launching (-t 0) and with -validate; a case
# with a file `launch-only` fails only when launching (init/start errors
# that -validate cannot see, since it runs no hook). `args` holds the -c
# list (default system.usc), `flags` more options (e.g. -werror); the case
# directory is the working directory.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
corpus="$UBX_ROOT/runtime/tests/bad"
failures=0
count=0
for dir in "$corpus"/*/; do
  name="$(basename "$dir")"
  args="$(case_args "$dir")"
  flags=""
  [ -f "$dir/flags" ] && flags="$(head -n1 "$dir/flags")"
  want="$(head -n1 "$dir/expected.txt")"
  modes=("-t 0" "-validate")
  [ -f "$dir/launch-only" ] && modes=("-t 0")
  for mode in "${modes[@]}"; do
    count=$((count + 1))
    # shellcheck disable=SC2086
    cd "$dir"; launch $mode $flags -c "$args"; cd - >/dev/null
    got="$(printf '%s\n' "$ERR" | head -n1)"
    if [ "$RC" -ne 1 ]; then
      echo "FAIL: $name ($mode): exit $RC, expected 1; stderr:" >&2
      printf '%s\n' "$ERR" >&2
      failures=$((failures + 1))
    elif [ "$got" != "$want" ]; then
      printf 'FAIL: %s (%s): first error line\n  got:      %s\n  expected: %s\n' "$name" "$mode" "$got" "$want" >&2
      failures=$((failures + 1))
    fi
  done
done
[ "$count" -gt 0 ] || fail "no cases under $corpus"
[ "$failures" -eq 0 ] || fail "$failures of $count bad-input runs failed"
echo "bad corpus: $count runs ok"
