#!/usr/bin/env bash
# faults.sh: ubx-launch and ubx-mq when things go wrong around a running
# system (docs/launcher.md "Signals", docs/mqueue.md "Ownership"): SIGHUP
# and SIGPIPE clean up like SIGTERM; a second instance of a system is
# refused with the PID that owns its queues, and its exit removes nothing
# of the first; after a SIGKILL the log ring and the queues stay, ubx-mq
# read of such a queue ends instead of waiting for ever, the next start
# removes them (-flatten and -validate leave them); ubx-mq write refuses non-finite numbers unless told;
# forged queue names with huge element counts are not ours.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
pid_sys="$EXAMPLES/pid/system.usc"
pid_dep="$EXAMPLES/pid/deploy.usc"
plant_q="/dev/mqueue/ubx:double:1:plant.out"

nothing_left() {
  local left
  left="$(leftovers)"
  [ -z "$left" ] || fail "$1: left behind: $left"
}

# Starts the PID example in the background (sets BG), waits for its queue.
start_bg() {
  "$LAUNCH" -c "$pid_sys,$pid_dep" "$@" >"$TMP/bg.out" 2>"$TMP/bg.err" &
  BG=$!
  wait_for "$plant_q" || { kill -KILL "$BG" 2>/dev/null; fail "no queue $plant_q; stderr: $(cat "$TMP/bg.err")"; }
}

# Runs a command; sets RC and ERR (its stderr; stdout is dropped).
capture() {
  set +e
  ERR="$("$@" 2>&1 >/dev/null)"
  RC=$?
  set -e
}

# Fails unless ERR contains the text $1 ($2: what was run).
expect_err() {
  case "$ERR" in *"$1"*) ;; *) fail "$2: expected '$1' in: $ERR" ;; esac
}

wait_bg() {
  set +e
  wait "$BG"
  BG_RC=$?
  set -e
}

# SIGHUP and SIGPIPE (a closed terminal, a reader of -s that went away):
# stop and clean up like SIGTERM (exit 0, nothing left).
for sig in HUP PIPE; do
  start_bg
  kill "-$sig" "$BG"
  wait_bg
  [ "$BG_RC" -eq 0 ] || fail "SIG$sig: exit $BG_RC; stderr: $(cat "$TMP/bg.err")"
  nothing_left "SIG$sig"
done

# Two instances: the second is refused, naming the owner's PID; the first
# keeps running and keeps its queues.
start_bg
first=$BG
launch -t 1 -c "$pid_sys,$pid_dep"
expect_rc 1 "the second instance"
expect_err "is owned by the running process $first (another instance of this system?)" "second instance"
kill -0 "$first" || fail "the first instance ended"
"$MQ" list | grep -q " $first  /ubx:double:1:plant.out" || fail "ubx-mq list does not name the owner $first: $("$MQ" list)"
[ -e "$plant_q" ] || fail "the second instance removed the first's queue"
timeout 60 "$MQ" read plant.out -n 2 >/dev/null || fail "the first's queue gives no data"

# ubx-mq write: 1e999 is not written into a controller input
# (--allow-nonfinite: tools/ubx-mq/test_launch.sh).
capture "$MQ" write setpoint.out 1e999
expect_rc 1 "write 1e999"
expect_err "1e999 is beyond double (not finite; --allow-nonfinite writes it)" "write 1e999"

# SIGKILL: the ring and the queues stay. A read of such a queue drains it
# and ends (exit 1) instead of blocking for ever.
kill -KILL "$first"
wait "$first" 2>/dev/null || true
[ -e "$plant_q" ] || fail "SIGKILL: no queue left (the test needs one)"
"$MQ" list | grep -q " none  /ubx:double:1:plant.out" || fail "ubx-mq list shows an owner of the stale queue: $("$MQ" list)"
compgen -G "/dev/shm/ubx-log-*" >/dev/null || fail "SIGKILL: no log ring left (the test needs one)"
capture timeout 60 "$MQ" read plant.out -n 30
expect_rc 1 "read of a stale queue (124: it blocked)"
expect_err "no running process owns the queue any more" "read of a stale queue"

# The next start removes what the killed one left, and says so.
launch -t 0 -s -c "$pid_sys,$pid_dep"
expect_rc 0 "the start after a SIGKILL"
expect_err "removed the log ring /ubx-log-ubx-launch of PID $first, which is no longer running" "start after SIGKILL"
expect_err "removed queue /ubx:double:1:plant.out, left by an instance that is no longer running" "start after SIGKILL"
nothing_left "the start after a SIGKILL"

# -flatten and -validate start nothing: they leave a dead node's ring (here
# a copy of one under another node's name, so that their own node's ring,
# which replaces a stale one of its name, is not it) and say nothing of it;
# the next start that runs a node removes it.
start_bg
kill -KILL "$BG"
wait "$BG" 2>/dev/null || true
cp /dev/shm/ubx-log-ubx-launch /dev/shm/ubx-log-elsewhere
for mode in -flatten -validate; do
  capture "$LAUNCH" $mode -c "$pid_sys,$pid_dep"
  expect_rc 0 "$mode beside a dead node's ring"
  [ -z "$ERR" ] || fail "$mode beside a dead node's ring printed: $ERR"
  [ -e /dev/shm/ubx-log-elsewhere ] || fail "$mode removed a dead node's ring"
done
launch -t 0 -s -c "$pid_sys,$pid_dep"
expect_rc 0 "the start after -flatten and -validate"
expect_err "removed the log ring /ubx-log-elsewhere of PID $BG, which is no longer running" "the start after -flatten and -validate"
nothing_left "the start after -flatten and -validate"

# A forged name whose element count would overflow a size: not ours.
capture "$MQ" read '/ubx:double:2305843009213693952:x' -n 1
expect_rc 1 "forged name"
expect_err "not a ubx queue name" "forged name"

echo "faults: ok"
