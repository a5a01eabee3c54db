# lib.sh: helpers shared by the launcher tests (sourced, not run).
# CTest sets UBX_BUILD (the build tree), UBX_ROOT (the repository) and
# UBX_MODULES; every test runs ubx-launch from the build tree.
set -u

# Every launcher test runs in its own PID, IPC and mount namespaces with
# /dev/mqueue and /dev/shm mounted fresh (runtime/tests/isolated.sh): its
# message queues cannot clash with another test or a running system, and
# when the test ends the kernel ends every process it left, so nothing
# outlives it. /proc is the namespace's own (LeakSanitizer reads it).
if [ -z "${UBX_TEST_ISOLATED:-}" ]; then
  exec bash "$UBX_ROOT/runtime/tests/isolated.sh" bash "$0" "$@"
fi

LAUNCH="$UBX_BUILD/bin/ubx-launch"
MQ="$UBX_BUILD/bin/ubx-mq"
EXAMPLES="$UBX_ROOT/examples/flat"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# Runs ubx-launch with a guard timeout; sets RC, OUT (stdout) and ERR (stderr).
launch() {
  set +e
  timeout -k 5 "${BAD_TIMEOUT:-60}" "$LAUNCH" "$@" >"$TMP/out" 2>"$TMP/err"
  RC=$?
  set -e
  OUT="$(cat "$TMP/out")"
  ERR="$(cat "$TMP/err")"
}

# What a run left in /dev/shm and /dev/mqueue (empty when nothing).
leftovers() {
  ls -A /dev/shm /dev/mqueue 2>/dev/null | grep -v -e '^/dev/' -e '^$' || true
}

# The -c list of a case or vector directory: its `args` file, else system.usc.
case_args() {
  if [ -f "$1/args" ]; then head -n1 "$1/args"; else echo system.usc; fi
}

expect_rc() {
  local want="$1"
  shift
  [ "$RC" -eq "$want" ] || fail "$* exited $RC, expected $want; stderr:
$ERR"
}

# wait_until SECONDS CMD...: runs CMD every 0.05 s until it succeeds;
# returns 1 when SECONDS of wall-clock time pass first. The bound is
# generous on purpose (a loaded 2-core machine): a test waits for an event,
# never for a time, and the bound only ends a run whose event never comes.
wait_until() {
  local end=$((SECONDS + $1))
  shift
  until "$@"; do
    [ "$SECONDS" -lt "$end" ] || return 1
    sleep 0.05
  done
}

# Waits (at most 60 s) until a file matching the glob exists.
wait_for() {
  # shellcheck disable=SC2086
  wait_until 60 compgen -G "$1"
}
