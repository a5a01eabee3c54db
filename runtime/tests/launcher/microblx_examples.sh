#!/usr/bin/env bash
# microblx_examples.sh: runs the microblx-style systems of examples/microblx
# (microblx's usc syntax, a ptrig of their own) and reads what their blocks
# wrote back through `ubx-mq read`: a queue that is full drops new writes,
# so its first values are the blocks' first outputs. Each system then stops
# on SIGTERM with exit 0.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
DIR="$UBX_ROOT/examples/microblx"

# start USC QUEUE: runs USC in the background until QUEUE has data; its
# first value is taken and kept in FIRST.
start() {
  local usc="$1" queue="$2" i
  "$LAUNCH" -c "$DIR/$usc" >"$TMP/out" 2>"$TMP/err" &
  BG=$!
  for i in $(seq 1 400); do
    if "$MQ" list 2>/dev/null | grep -q "^$queue "; then
      FIRST="$(timeout 10 "$MQ" read "$queue" -n 1 2>/dev/null || true)"
      [ -z "$FIRST" ] || return 0
    fi
    kill -0 "$BG" 2>/dev/null || fail "$usc exited early; stderr: $(cat "$TMP/err")"
    sleep 0.05
  done
  fail "$usc: no data in $queue; stderr: $(cat "$TMP/err")"
}

stop() {
  local usc="$1" rc
  kill -TERM "$BG"
  set +e
  wait "$BG"
  rc=$?
  set -e
  [ "$rc" -eq 0 ] || fail "$usc: exit $rc after SIGTERM; stderr: $(cat "$TMP/err")"
}

# expect USC QUEUE "V1 V2 ...": the queue's next values are exactly these.
expect() {
  local usc="$1" queue="$2" want="$3" got
  got="$(timeout 10 "$MQ" read "$queue" -n "$(wc -w <<<"$want")" | tr '\n' ' ' | sed 's/ $//')"
  [ "$got" = "$want" ] || fail "$usc: $queue gave '$got', expected '$want'"
}

# Ramps of every type; the integer ones wrap around modulo 2^N.
start ramps.usc sat_int64.out
[ "$FIRST" = 0 ] || fail "ramps.usc: sat_int64.out began with '$FIRST', expected 0"
expect ramps.usc ramp_float.out "0 0.25 0.5 0.75"
expect ramps.usc ramp_double.out "[0,10] [0.5,9.5] [1,9]"
expect ramps.usc ramp_int8.out "120 125 -126 -121"
expect ramps.usc ramp_int16.out "-32768 -31768 -30768"
expect ramps.usc ramp_int32.out "-5 -4 -3 -2"
expect ramps.usc ramp_int64.out "0 1000000000000 2000000000000"
expect ramps.usc ramp_uint8.out "3 2 1 0 255 254"
expect ramps.usc ramp_uint16.out "65530 65531 65532 65533 65534 65535 0 1"
expect ramps.usc ramp_uint32.out "0 7 14"
expect ramps.usc ramp_uint64.out "0 3 6"
expect ramps.usc sat_float.out "0 0.25 0.5"
expect ramps.usc sat_double.out "[0,10] [0.5,9.5] [1,9]"
expect ramps.usc sat_int32.out "-3 -3 -3 -2 -1 0 1 2"
expect ramps.usc sat_int64.out "1000000000000 2000000000000 3000000000000 4000000000000 5000000000000 5000000000000"
stop ramps.usc
echo "ok   ramps.usc"

# microblx's threshold chain: sin(0.05 k) rises above 0.8, then falls
# back; the events come in that order, the falling one later.
start threshold.usc thres.event
case "$FIRST" in '{"dir":1,"ts":{"sec":'*) ;; *) fail "threshold.usc: first event '$FIRST', expected dir 1" ;; esac
got="$(timeout 10 "$MQ" read thres.event -n 1)"
case "$got" in '{"dir":0,"ts":{"sec":'*) ;; *) fail "threshold.usc: second event '$got', expected dir 0" ;; esac
stop threshold.usc
echo "ok   threshold.usc"

# A simple_fifo between a ramp and a saturation passes every value in order.
start fifo.usc sat.out
[ "$FIRST" = 2 ] || fail "fifo.usc: sat.out began with '$FIRST', expected 2"
expect fifo.usc sat.out "2 2 3 4 5 5 5"
expect fifo.usc ramp.out "0 1 2 3 4 5 6 7"
stop fifo.usc
echo "ok   fifo.usc"

# A luablock: Lua sent to exec_str runs in the block (0 back), a failing
# piece says 1, and a step that raises leaves the block (and the process)
# running: exec_str still answers, and SIGTERM stops it with exit 0.
"$LAUNCH" -c "$DIR/luablock.usc" -s >"$TMP/out" 2>"$TMP/err" &
BG=$!
for i in $(seq 1 400); do
  "$MQ" list 2>/dev/null | grep -q "^lb.result " && break
  kill -0 "$BG" 2>/dev/null || fail "luablock.usc exited early; stderr: $(cat "$TMP/err")"
  sleep 0.05
done
lua_exec() {
  "$MQ" write lb.code "$1" || fail "luablock.usc: ubx-mq write $1 failed"
  timeout 10 "$MQ" read lb.result -n 1
}
[ "$(lua_exec '"assert(steps > 0)"')" = 0 ] || fail "luablock.usc: the Lua step did not run; $(cat "$TMP/err")"
[ "$(lua_exec '"error(\"no\")"')" = 1 ] || fail "luablock.usc: a failing exec_str did not say 1"
[ "$(lua_exec '"function step(b) error(\"boom\") end"')" = 0 ] || fail "luablock.usc: redefining step failed"
[ "$(lua_exec '"n_then = steps"')" = 0 ] || fail "luablock.usc: exec_str after a failed step"
[ "$(lua_exec '"assert(steps == n_then)"')" = 0 ] || fail "luablock.usc: the step ran in the error state"
stop luablock.usc
grep -q "Lua step: exec_str:1: boom; error state" "$TMP/out" "$TMP/err" ||
  fail "luablock.usc: the step's error was not logged; $(cat "$TMP/out" "$TMP/err")"
echo "ok   luablock.usc"

# The C++ block: 21 from the iconst, times 2; its first demo holds one input.
start cppdemo.usc cpp.bar
[ "$FIRST" = 42 ] || fail "cppdemo.usc: cpp.bar began with '$FIRST', expected 42"
expect cppdemo.usc cpp.bar "42 42"
got="$(timeout 10 "$MQ" read cpp.demo -n 1)"
case "$got" in '{"id":"cpp","data":[21,0,'*) ;; *) fail "cppdemo.usc: cpp.demo gave '${got:0:80}'" ;; esac
stop cppdemo.usc
echo "ok   cppdemo.usc"
