#!/usr/bin/env bash
# bad.sh: the bad-input corpus (runtime/tests/bad/CASE/). Each case must make
# ubx-launch exit 1 (not crash) with the exact first stderr line stored in
# CASE/expected.txt, within BAD_SECONDS, leaving nothing in /dev/shm or
# /dev/mqueue, both when launching (-t 0) and with -validate; a case
# with a file `launch-only` fails only when launching (init/start errors
# that -validate cannot see, since it runs no hook). `args` holds the -c
# list (default system.usc), `flags` more options (e.g. -werror); a case
# with a `setup` script runs in a copy of its directory, after the script (files git cannot hold: a FIFO, a large or generated file). A
# case with a file `signal` (a signal name, e.g. TERM) gets that signal
# once its usc printed `ready` (the first stderr line), and its expected
# line is the second one. Cases without `setup` run in place.
set -eEuo pipefail
# A command failing under set -e ends the script: name it (it once ended
# after 1.9 s with no message, beside stress-ng).
# (only under set -e: the launches run with set +e and fail on purpose)
trap 'rc=$?; [[ $- != *e* ]] || echo "bad.sh: line $LINENO: \"$BASH_COMMAND\" exited $rc" >&2' ERR
. "$(dirname "$0")/lib.sh"
corpus="$UBX_ROOT/runtime/tests/bad"
BAD_SECONDS=60
failures=0
count=0

# Runs ubx-launch in the case copy $1 with the remaining arguments until
# it printed `ready`, sends it signal $SIG, waits for its end; sets RC, ERR.
launch_signalled() {
  local dir="$1" pid i
  shift
  set +e
  rm -f "$TMP/err" # the previous run's `ready` must not count
  (cd "$dir" && exec timeout -k 5 "$BAD_SECONDS" "$LAUNCH" "$@") >"$TMP/out" 2>"$TMP/err" &
  pid=$!
  wait_until "$BAD_SECONDS" grep -q '^ready$' "$TMP/err" 2>/dev/null
  # $pid is timeout's; the launcher is its child
  kill -"$SIG" "$(pgrep -P "$pid")" 2>/dev/null || true
  wait "$pid"
  RC=$?
  set -e
  ERR="$(cat "$TMP/err")"
}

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
    work="$dir"
    if [ -f "$dir/setup" ]; then
      work="$TMP/case-$name"
      rm -rf "$work"
      cp -r "$dir" "$work"
      (cd "$work" && bash ./setup)
    fi
    start=$SECONDS
    if [ -f "$dir/signal" ]; then
      SIG="$(head -n1 "$dir/signal")"
      # shellcheck disable=SC2086
      launch_signalled "$work" $mode $flags -c "$args"
      got="$(printf '%s\n' "$ERR" | sed -n 2p)"
    else
      # shellcheck disable=SC2086
      cd "$work"; BAD_TIMEOUT=$BAD_SECONDS launch $mode $flags -c "$args"; cd - >/dev/null
      got="$(printf '%s\n' "$ERR" | head -n1)"
    fi
    left="$(leftovers)"
    if [ "$RC" -eq 124 ] || [ $((SECONDS - start)) -ge "$BAD_SECONDS" ]; then
      echo "FAIL: $name ($mode): took $BAD_SECONDS s or more" >&2
      failures=$((failures + 1))
    elif [ "$RC" -ne 1 ]; then
      echo "FAIL: $name ($mode): exit $RC, expected 1; stderr:" >&2
      printf '%s\n' "$ERR" | head -c 4000 >&2
      failures=$((failures + 1))
    elif [ "$got" != "$want" ]; then
      printf 'FAIL: %s (%s): first error line\n  got:      %s\n  expected: %s\n' "$name" "$mode" "$got" "$want" >&2
      failures=$((failures + 1))
    elif [ -n "$left" ]; then
      printf 'FAIL: %s (%s): left behind: %s\n' "$name" "$mode" "$left" >&2
      failures=$((failures + 1))
    fi
    rm -rf /dev/shm/* /dev/mqueue/* "$TMP/case-$name"
  done
done
[ "$count" -gt 0 ] || fail "no cases under $corpus"
[ "$failures" -eq 0 ] || fail "$failures of $count bad-input runs failed"
echo "bad corpus: $count runs ok"
