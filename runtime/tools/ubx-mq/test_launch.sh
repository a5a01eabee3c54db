#!/usr/bin/env bash
# test_launch.sh: ubx-mq against a system run by ubx-launch: a value written
# into an imported queue comes back saturated from an exported one.
#   test_launch.sh UBX_LAUNCH UBX_MQ [microblx]
# With `microblx`, the node runs with UBX_MQ_NAMING=microblx: its queues
# have microblx's names (docs/mqueue.md), and ubx-mq finds them alike.
# The queue ids carry this shell's pid, so that concurrent runs (build/ and
# build-asan/) do not meet. Waits are bounded loops on readiness, not timing
# assertions.
set -u
launch=$1 mq=$2 naming=${3:-ubx}
id_in="lt$$.in" id_out="lt$$.out"
if [ "$naming" = microblx ]; then
  export UBX_MQ_NAMING=microblx
  # md5("double") = e8cd7da078a86726031ad64f35f5a6c0
  q_in="/ubx_e8cd7da078a86726031ad64f35f5a6c0_2_$id_in" q_out="/ubx_e8cd7da078a86726031ad64f35f5a6c0_2_$id_out"
else
  q_in="/ubx:double:2:$id_in" q_out="/ubx:double:2:$id_out"
fi
dir=$(mktemp -d)
trap 'kill "$lpid" 2>/dev/null; wait "$lpid" 2>/dev/null; rm -rf "$dir"' EXIT

fail() { echo "test_launch.sh: $*" >&2; exit 1; }

# the mqueue file system, for `ubx-mq list` and mq_id lookup: CTest runs
# this test through runtime/tests/isolated.sh, which mounts a fresh one
grep -q " /dev/mqueue mqueue " /proc/mounts ||
  fail "no mqueue file system at /dev/mqueue: run it through runtime/tests/isolated.sh"

cat > "$dir/system.usc" <<USC
local bd = require("blockdiagram")
return bd.system {
  imports = { "stdtypes", "ptrig", "mqueue", "saturation_double" },
  blocks = {
    { name = "sat", type = "ubx/saturation_double" },
    { name = "ptrig", type = "ubx/ptrig" },
  },
  configurations = {
    { name = "sat", config = { data_len = 2, lower_limits = -1, upper_limits = 1 } },
    { name = "ptrig", config = { period = { sec = 0, usec = 10000 }, chain0 = { { b = "#sat" } } } },
  },
  connections = {
    { tgt = "sat.in", type = "ubx/mqueue", config = { mq_id = "$id_in" } },
    { src = "sat.out", type = "ubx/mqueue", config = { mq_id = "$id_out" } },
  },
}
USC

"$launch" -c "$dir/system.usc" > "$dir/launch.log" 2>&1 &
lpid=$!

# ready when both queues exist (at most 60 s: a bound for a run that never
# gets there, not a timing; the launcher runs until the trap stops it)
end=$((SECONDS + 60))
while [ "$SECONDS" -lt "$end" ]; do
  "$mq" list 2>/dev/null | grep -q "$q_out" &&
    "$mq" list 2>/dev/null | grep -q "$q_in" && break
  kill -0 "$lpid" 2>/dev/null || { cat "$dir/launch.log" >&2; fail "ubx-launch exited early"; }
  sleep 0.1
done
"$mq" list | grep "$q_in" | grep -q " double " || { cat "$dir/launch.log" >&2; fail "queues never appeared"; }

"$mq" write "$id_in" '[3.5, -0.25]' || fail "write failed"
got=$(timeout 60 "$mq" read "$id_out" -n 1) || fail "read failed"
[ "$got" = "[1,-0.25]" ] || fail "expected [1,-0.25], got '$got'"

# a wrong value is refused, naming the queue
err=$("$mq" write "$id_in" '{"x": 1}' 2>&1) && fail "write of an object into doubles succeeded"
case $err in *"$q_in"*) ;; *) fail "error does not name the queue: $err" ;; esac
# a number beyond a double (inf once read) is refused, unless asked for
err=$("$mq" write "$id_in" '[1e999, 0]' 2>&1) && fail "write of 1e999 succeeded"
case $err in *"value[0]: 1e999 is beyond double (not finite; --allow-nonfinite writes it)"*) ;; *) fail "write 1e999: $err" ;; esac
"$mq" write "$id_in" '[-1e999, 0.5]' --allow-nonfinite || fail "write of -1e999 --allow-nonfinite failed"
got=$(timeout 60 "$mq" read "$id_out" -n 1) || fail "read failed"
[ "$got" = "[-1,0.5]" ] || fail "expected [-1,0.5] (-inf saturated), got '$got'"
# the full name works as well as the mq_id
"$mq" write "$q_in" '[0.5, 2]' || fail "write by the full name $q_in failed"
got=$(timeout 60 "$mq" read "$q_out" -n 1) || fail "read by the full name failed"
[ "$got" = "[0.5,1]" ] || fail "expected [0.5,1], got '$got'"
echo "ok"
