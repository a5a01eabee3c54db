#!/usr/bin/env bash
# examples.sh: runs each flat example (system.usc + deploy.usc, a real
# SCHED_FIFO ptrig) and reads what it computed back through `ubx-mq read`:
# the PID loop's ramp rises by its slope each cycle and the plant moves
# towards it; the random chain's last block stays in its node-configured
# range [100, 199]. Each example then stops on SIGTERM with exit 0.
set -euo pipefail
. "$(dirname "$0")/lib.sh"

has_data() { [ -e "/dev/mqueue/$1" ] && ! grep -q '^QSIZE:0 ' "/dev/mqueue/$1"; }

# Runs an example in the background until its first queue has data.
run_example() {
  local ex="$1" queue="$2"
  "$LAUNCH" -c "$EXAMPLES/$ex/system.usc,$EXAMPLES/$ex/deploy.usc" >"$TMP/$ex.out" 2>"$TMP/$ex.err" &
  BG=$!
  wait_until 60 has_data "$queue" || fail "$ex: no data in $queue; stderr: $(cat "$TMP/$ex.err")"
}

stop_example() {
  local ex="$1" rc
  kill -TERM "$BG"
  set +e
  wait "$BG"
  rc=$?
  set -e
  [ "$rc" -eq 0 ] || fail "$ex: exit $rc after SIGTERM; stderr: $(cat "$TMP/$ex.err")"
}

# read_values MQ_ID N: N values, one per line (ubx-mq prints JSON numbers);
# it waits for them (the bound is for a run that never writes).
read_values() {
  timeout 60 "$MQ" read "$1" -n "$2" || fail "ubx-mq read $1 failed"
}

run_example pid "ubx:double:1:plant.out"
mapfile -t sp < <(read_values setpoint.out 3)
mapfile -t plant < <(read_values plant.out 5)
stop_example pid
[ "${#sp[@]}" -eq 3 ] && [ "${#plant[@]}" -eq 5 ] || fail "pid: short reads: ${sp[*]} / ${plant[*]}"
awk -v a="${sp[0]}" -v b="${sp[1]}" -v c="${sp[2]}" 'BEGIN {
  d1 = b - a; d2 = c - b
  exit !(d1 > 0.0099 && d1 < 0.0101 && d2 > 0.0099 && d2 < 0.0101) }' ||
  fail "pid: setpoint does not rise by the slope 0.01: ${sp[*]}"
awk -v a="${plant[0]}" -v e="${plant[4]}" 'BEGIN { exit !(e > a && e < 2) }' ||
  fail "pid: plant does not follow the setpoint: ${plant[*]}"

run_example random "ubx:unsigned+int:1:rnd3.rnd"
mapfile -t rnd < <(read_values rnd3.rnd 5)
stop_example random
[ "${#rnd[@]}" -eq 5 ] || fail "random: short read: ${rnd[*]}"
for v in "${rnd[@]}"; do
  [ "$v" -ge 100 ] && [ "$v" -le 199 ] || fail "random: rnd3 value $v outside [100, 199]"
done
echo "examples ok: setpoint ${sp[*]}; plant ${plant[*]}; rnd3 ${rnd[*]}"
