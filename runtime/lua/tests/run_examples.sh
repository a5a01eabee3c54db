#!/usr/bin/env bash
# Runs the composition examples in the real runtime (ubx-launch with
# deploy.usc and a test-only file exporting some ports to mqueues) and reads
# the values back with ubx-mq: the overrides that flattening resolved are
# the ones the blocks run with (random ranges), and the pipelines built from
# removed or computed-schedule subsystems produce data.
#   UBX_LAUNCH=... UBX_MQ=... UBX_MODULES=... run_examples.sh
set -euo pipefail
: "${UBX_LAUNCH:?}" "${UBX_MQ:?}" "${UBX_MODULES:?}"
here="$(cd "$(dirname "$0")" && pwd)"
examples="$here/../../../examples/composition"
tmp="$(mktemp -d)"
pid=""
cleanup() {
  if [ -n "$pid" ]; then kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
tag="comp$$"

# queue_listed ID: ubx-mq lists a queue of that mq_id.
queue_listed() { "$UBX_MQ" list 2>/dev/null | grep -q "$1"; }

# run EXAMPLE "PORT MIN MAX" ...: exports each PORT to a queue, runs the
# example with deploy.usc until SIGTERM, reads 5 values of each and checks
# MIN <= v <= MAX. Each wait is for an event (the queue listed, 5 values
# read) with a generous bound: a loaded machine makes it slower, not wrong.
run() {
  local example="$1"; shift
  local conns="" i=0 spec port
  for spec in "$@"; do
    read -r port _ _ <<<"$spec"
    conns="$conns { src = \"$port\", type = \"ubx/mqueue\", config = { mq_id = \"${tag}_$i\" } },"
    i=$((i + 1))
  done
  printf 'return bd.system { imports = { "mqueue" }, connections = { %s } }\n' "$conns" >"$tmp/export.usc"
  "$UBX_LAUNCH" -c "$examples/$example.usc,$examples/deploy.usc,$tmp/export.usc" \
    >"$tmp/out" 2>"$tmp/err" &
  pid=$!
  i=0
  for spec in "$@"; do
    local lo hi n=0 v
    read -r port lo hi <<<"$spec"
    local end=$((SECONDS + 60))
    until queue_listed "${tag}_$i"; do
      [ "$SECONDS" -lt "$end" ] || fail "$example: no queue ${tag}_$i for $port after 60 s; stderr: $(cat "$tmp/err")"
      sleep 0.05
    done
    while read -r v; do
      awk -v v="$v" -v lo="$lo" -v hi="$hi" 'BEGIN { exit !(v >= lo && v <= hi) }' \
        || fail "$example: $port gave $v, expected [$lo, $hi]; stderr: $(cat "$tmp/err")"
      n=$((n + 1))
    done < <(timeout 60 "$UBX_MQ" read "${tag}_$i" -n 5 || true)
    [ "$n" -eq 5 ] || fail "$example: $port gave $n values, expected 5; stderr: $(cat "$tmp/err")"
    i=$((i + 1))
  done
  kill -TERM "$pid"
  local rc=0
  wait "$pid" || rc=$?
  pid=""
  [ "$rc" -eq 0 ] || fail "$example: exit $rc after SIGTERM; stderr: $(cat "$tmp/err")"
  echo "ok   $example"
}

# link4's range is overridden by the root
run rndchain "link4/rnd.rnd 0 10" "link1/rnd.rnd 1 1024"
# root beats mid (left/b), mid beats the leaf (right/b), the leaf's own (right/a)
run deep_composition "left/b/rnd.rnd 100 199" "right/b/rnd.rnd 200 299" "right/a/rnd.rnd 0 3" "left/rnd.rnd 10 19"
# the pipeline without its debug tap still runs; the saturation holds
run removal "pipe/sat.out -0.5 0.5"
# the computed schedules step the stages: sin of something stays in [-1, 1]
run computed_schedule "second/f.y -1 1"
