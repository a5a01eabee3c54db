#!/usr/bin/env bash
# lifecycle.sh: ubx-launch's options and life cycle on the PID example: -h,
# -version, bad options, -t, -nostart, SIGTERM and SIGINT handling, -a, -s,
# -flatten, and a start failure that must leave nothing running. Queues of
# ubx/mqueue (files under /dev/mqueue, unlinked on cleanup) show what ran:
# their QSIZE is 0 until a started block writes.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
pid_sys="$EXAMPLES/pid/system.usc"
pid_dep="$EXAMPLES/pid/deploy.usc"
plant_q="/dev/mqueue/ubx:double:1:plant.out"

qsize() { sed -n 's/^QSIZE:\([0-9]*\).*/\1/p' "$1"; }

no_queues_left() {
  if compgen -G "/dev/mqueue/ubx:*:setpoint.out" >/dev/null || [ -e "$plant_q" ]; then
    fail "$1: queues left behind: $(ls /dev/mqueue)"
  fi
}

# Starts ubx-launch in the background (sets BG), waits for the plant queue.
start_bg() {
  "$LAUNCH" "$@" >"$TMP/bg.out" 2>"$TMP/bg.err" &
  BG=$!
  wait_for "$plant_q" || { kill -KILL "$BG" 2>/dev/null; fail "no queue $plant_q; stderr: $(cat "$TMP/bg.err")"; }
}

has_data() { [ "$(qsize "$plant_q")" -gt 0 ]; }

# Waits until the queue has messages (a running ptrig writes them).
wait_data() {
  wait_until 60 has_data || fail "$1: no data in $plant_q"
}

stop_bg() {
  local sig="$1" rc
  kill "-$sig" "$BG"
  set +e
  wait "$BG"
  rc=$?
  set -e
  [ "$rc" -eq 0 ] || fail "SIG$sig: exit $rc, expected 0; stderr: $(cat "$TMP/bg.err")"
}

launch -h
expect_rc 0 "-h"
case "$OUT" in *"usage: ubx-launch"*) ;; *) fail "-h prints no usage" ;; esac

launch -version
expect_rc 0 "-version"
case "$OUT" in "ubx-launch "[0-9]*) ;; *) fail "-version printed '$OUT'" ;; esac

launch -bogus
expect_rc 1 "-bogus"
[ "$(printf '%s\n' "$ERR" | head -n1)" = "ubx-launch: unknown option '-bogus'" ] || fail "-bogus: $ERR"

launch -t
expect_rc 1 "-t without a value"
launch -t 0
expect_rc 1 "no -c"
launch -t x -c "$pid_sys"
expect_rc 1 "-t x"
launch -check nosuch -c "$pid_sys"
expect_rc 1 "-check nosuch"

# -t 0: everything is created, started and stopped at once.
launch -t 0 -c "$pid_sys,$pid_dep"
expect_rc 0 "-t 0"
no_queues_left "-t 0"

# -t 1: runs, then stops by itself.
launch -t 1 -c "$pid_sys,$pid_dep"
expect_rc 0 "-t 1"
no_queues_left "-t 1"

# SIGTERM and SIGINT stop a running system, which then cleans up.
for sig in TERM INT; do
  start_bg -c "$pid_sys,$pid_dep"
  wait_data "SIG$sig"
  stop_bg "$sig"
  no_queues_left "SIG$sig"
done

# -nostart: blocks are initialised (the queue exists) but nothing runs.
start_bg -nostart -c "$pid_sys,$pid_dep"
sleep 0.3
[ "$(qsize "$plant_q")" -eq 0 ] || fail "-nostart: data was written"
stop_bg TERM
no_queues_left "-nostart"

# -a: the shorthand adds the ptrig that deploy.usc would.
start_bg -c "$pid_sys" -a 'name=p1,type=ubx/ptrig,tgt=trig,config={period={sec=0,usec=5000}}'
wait_data "-a"
stop_bg TERM

# A start failure (the ptrig, started last) stops what had started.
cd "$UBX_ROOT/runtime/tests/bad/start_fails"
launch -c "$(cat args)"
cd - >/dev/null
expect_rc 1 "start failure"
case "$ERR" in *"block 'ptrig' (ubx/ptrig): start failed"*) ;; *) fail "start failure: $ERR" ;; esac
no_queues_left "start failure"

# -s copies the log ring to stderr: ubx/mqueue reports its dropped writes
# (nobody reads the queues) when it stops; without -s stderr stays empty.
launch -s -t 0.5 -c "$pid_sys,$pid_dep"
expect_rc 0 "-s"
case "$ERR" in *"WARN setpoint.out->ubx/mqueue: "*"writes dropped"*) ;; *) fail "-s: no log lines: $ERR" ;; esac
# -loglevel 3 (ERR) drops that warning before it reaches the ring.
launch -s -loglevel 3 -t 0.5 -c "$pid_sys,$pid_dep"
expect_rc 0 "-s -loglevel 3"
case "$ERR" in *"writes dropped"*) fail "-loglevel 3 still logs warnings: $ERR" ;; esac
launch -loglevel 8 -c "$pid_sys"
expect_rc 1 "-loglevel 8"
launch -t 0.5 -c "$pid_sys,$pid_dep"
expect_rc 0 "without -s"
[ -z "$ERR" ] || fail "without -s, stderr: $ERR"

# After an error the log follows the error line: the block's own reason.
cd "$UBX_ROOT/runtime/tests/bad/init_fails"
launch -t 0 -c system.usc
cd - >/dev/null
expect_rc 1 "init failure"
case "$ERR" in *"ERR f: config waypoints: pose 0 (values 0..6) has a quaternion of length 0"*) ;; *) fail "init failure: no log: $ERR" ;; esac

# -flatten prints the canonical flat model: one line of JSON.
launch -flatten -c "$pid_sys,$pid_dep"
expect_rc 0 "-flatten"
[ "$(wc -l <"$TMP/out")" -eq 1 ] || fail "-flatten: not one line"
case "$OUT" in '{"blocks":[{"from":"","name":"actuator","type":"ubx/saturation_double"}'*'"version":1}') ;;
  *) fail "-flatten printed: $OUT" ;; esac
echo "lifecycle ok"
