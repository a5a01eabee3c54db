#!/usr/bin/env bash
# mlockall.sh: -mlockall locks the launcher's memory before init (VmLck of
# the running process > 0), and without the privilege to lock (no
# CAP_IPC_LOCK, memlock limit 0) it exits 1 with the reason, starting
# nothing.
. "$(dirname "$0")/lib.sh"
set -e
sys="$EXAMPLES/pid/system.usc"
"$LAUNCH" -mlockall -c "$sys" >"$TMP/out" 2>"$TMP/err" & # runs until the SIGTERM below
bg=$!
wait_for "/dev/mqueue/ubx:double:1:plant.out" || fail "the system did not start: $(cat "$TMP/err")"
locked="$(awk '/^VmLck:/ {print $2}' "/proc/$bg/status")"
kill -TERM "$bg"
wait "$bg" || fail "-mlockall: exit $? after SIGTERM: $(cat "$TMP/err")"
[ "${locked:-0}" -gt 0 ] || fail "-mlockall: VmLck is ${locked:-?} kB"

command -v setpriv >/dev/null || fail "setpriv not found (make setup installs util-linux)"
set +e
(ulimit -l 0 && exec setpriv --inh-caps=-ipc_lock --bounding-set=-ipc_lock "$LAUNCH" -mlockall -c "$sys" -t 10) >"$TMP/out" 2>"$TMP/err"
RC=$?
set -e
ERR="$(cat "$TMP/err")"
expect_rc 1 "-mlockall without the privilege"
case "$ERR" in *"ubx-launch: -mlockall: cannot lock the memory: "*"memlock limit"*) ;; *) fail "-mlockall refused: $ERR" ;; esac
[ -z "$(ls /dev/mqueue)" ] || fail "-mlockall refused, but queues were made: $(ls /dev/mqueue)"
echo "mlockall ok (${locked} kB locked)"
