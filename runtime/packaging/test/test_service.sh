#!/usr/bin/env bash
# test_service.sh: the systemd unit ubx@.service of a temporary install
# passes systemd-analyze verify (no warning either), and what it runs,
# ubx-service, runs a system folder as the unit does: system.usc with its
# deploy*.usc, ubx-launch -mlockall (the memory is locked), stopped by
# SIGTERM with exit 0; failures in a row make the next start wait longer.
. "$(dirname "$0")/lib.sh"
command -v systemd-analyze >/dev/null || fail "systemd-analyze not found (make setup installs systemd)"
install_to "$TMP/prefix" stay
unit="$P/lib/systemd/system/ubx@.service"
[ -f "$unit" ] || fail "no $unit"
grep -q "^ExecStart=$P/lib/ubx/ubx-service /etc/ubx/%i\$" "$unit" || fail "ExecStart does not name the prefix installed to: $(grep ExecStart "$unit")"
for key in LimitRTPRIO=99 LimitMEMLOCK=infinity Restart=on-failure KillSignal=SIGTERM StandardError=journal; do
  grep -qx "$key" "$unit" || fail "$unit: no $key"
done
mkdir "$TMP/units"
cp "$unit" "$TMP/units/ubx@robot.service"
out="$(cd "$TMP/units" && systemd-analyze verify ./ubx@robot.service 2>&1)" || fail "systemd-analyze verify: $out"
[ -z "$out" ] || fail "systemd-analyze verify warns: $out"

# /etc/ubx/robot as a user would make it: the robot example, robot_cart.usc
# as system.usc, its deploy.usc beside it.
hide_trees
etc="$TMP/etc/robot"
mkdir -p "$TMP/etc" && cp -r "$P/share/doc/ubx/examples/robot" "$etc"
mv "$etc/robot_cart.usc" "$etc/system.usc"
export RUNTIME_DIRECTORY="$TMP/run"
mkdir -p "$RUNTIME_DIRECTORY"
UBX_ARGS=-mlockall "$P/lib/ubx/ubx-service" "$etc" >"$TMP/svc.out" 2>"$TMP/svc.err" &
bg=$!
for _ in $(seq 100); do
  "$P/bin/ubx-mq" list 2>/dev/null | grep -q "msr_ee_pose" && break
  kill -0 "$bg" 2>/dev/null || fail "ubx-service exited: $(cat "$TMP/svc.err")"
  sleep 0.05
done
grep -q "ubx-launch -mlockall -c system.usc,deploy.usc" "$TMP/svc.err" || fail "ubx-service did not run system.usc,deploy.usc: $(cat "$TMP/svc.err")"
locked="$(awk '/^VmLck:/ {print $2}' "/proc/$bg/status")"
[ "${locked:-0}" -gt 0 ] || fail "-mlockall: VmLck is ${locked:-?} kB"
kill -TERM "$bg"
wait "$bg" || fail "ubx-service: exit $? after SIGTERM: $(cat "$TMP/svc.err")"
echo "ok   ubx-service ran system.usc,deploy.usc with ${locked} kB locked, stopped by SIGTERM"

# The back-off: two failed runs (ExecStopPost with SERVICE_RESULT), then a
# start waits 2 s; a clean stop resets the count.
SERVICE_RESULT=exit-code "$P/lib/ubx/ubx-service" -stopped "$etc"
SERVICE_RESULT=exit-code "$P/lib/ubx/ubx-service" -stopped "$etc"
[ "$(cat "$RUNTIME_DIRECTORY/failures")" = 2 ] || fail "failures not counted"
UBX_ARGS=-validate "$P/lib/ubx/ubx-service" "$etc" >/dev/null 2>"$TMP/svc.err" || fail "-validate: $(cat "$TMP/svc.err")"
grep -q "2 failure(s) in a row: starting in 2 s" "$TMP/svc.err" || fail "no back-off: $(cat "$TMP/svc.err")"
SERVICE_RESULT=success "$P/lib/ubx/ubx-service" -stopped "$etc"
[ ! -e "$RUNTIME_DIRECTORY/failures" ] || fail "a clean stop did not reset the count"
# A folder without system.usc: the reason, exit 1.
mkdir "$TMP/etc/empty"
err="$("$P/lib/ubx/ubx-service" "$TMP/etc/empty" 2>&1)" && fail "an empty folder started"
case "$err" in *"$TMP/etc/empty/system.usc: no such file"*) ;; *) fail "empty folder: $err" ;; esac
echo "ok   back-off and errors"
