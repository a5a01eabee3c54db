#!/usr/bin/env bash
# runtime-ring.sh: ubx/lfds_cyclic throughput (M samples/s) with 8-byte and
# 1 KiB samples (buffer_len 1024): write+read in one thread, and a producer
# and a consumer thread on CPUs 0 and 1 (lossless: the producer stays half a
# ring ahead at most; and free-running, with the fraction dropped). The
# reference, measured in the same process in every round, is a memcpy loop
# moving the same bytes the same way (into a slot of a ring-sized array and
# out again). ROUNDS rounds (default 5) per sample size; a ratio is the
# median of the rounds' ring / memcpy, with the spread. The program runs
# its threads SCHED_FIFO 1 (pinned to CPUs 1 and 0) where allowed, so that
# other tasks do not preempt a spinning pair.
# Prints JSON lines; takes the build directory as $1.
set -euo pipefail
build="$(cd "${1:-$(dirname "$0")/../../build}" && pwd)"
here="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=../lib.sh
source "$here/lib.sh"
bin="$build/bench/lfds_ring_bench"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
rounds="${ROUNDS:-5}"
B=runtime-ring

# values NAME: the value of NAME in every round, space-separated
values() { awk -v k="$1" '$1 == k { printf "%s ", $2 }' "$tmp"/run.*; }
# ratios NAME: per round, NAME / memcpy
ratios() { for f in "$tmp"/run.*; do awk -v k="$1" '$1 == "memcpy" { m = $2 } $1 == k { v = $2 } END { printf "%.4g ", v / m }' "$f"; done; }

for spec in "8B 8 4000000" "1KiB 1024 500000"; do
  read -r label bytes samples <<<"$spec"
  rm -f "$tmp"/run.*
  for i in $(seq 1 "$rounds"); do
    timeout 120 "$bin" "$bytes" 1024 "$samples" >"$tmp/run.$i" 2>"$tmp/err" ||
      { echo "runtime-ring: $label run failed:" >&2; cat "$tmp/err" >&2; exit 1; }
  done
  v="$(values memcpy)"
  # shellcheck disable=SC2086
  row $B "memcpy_${label}" "$(median $v)" "M samples/s" "none: the reference, memcpy into a ring-sized array and out" "$v"
  for m in one_thread two_threads two_threads_free; do
    v="$(values "$m")" r="$(ratios "$m")"
    # shellcheck disable=SC2086
    row $B "${m}_${label}" "$(median $v)" "M samples/s" "none: ring throughput (its reference: memcpy_${label})" "$v"
    # shellcheck disable=SC2086
    row $B "${m}_${label}_ratio_to_memcpy" "$(median $r)" ratio "the memcpy loop moving the same bytes, same process, same round" "$r"
  done
  v="$(values dropped)"
  # shellcheck disable=SC2086
  row $B "two_threads_free_${label}_dropped" "$(median $v)" fraction "none: samples the free-running producer overwrote" "$v"
done
load_row $B
