#!/usr/bin/env bash
# runtime-ring.sh: ubx/lfds_cyclic throughput (M samples/s) with 8-byte and
# 1 KiB samples (buffer_len 1024): write+read in one thread, and a producer
# and a consumer thread on CPUs 0 and 1 (lossless: the producer stays half a
# ring ahead at most; and free-running, with the fraction dropped). The
# baseline, measured in the same run, is a memcpy loop moving the same bytes
# the same way (into a slot of a ring-sized array and out again); ratios are
# ring / memcpy. Each figure is the best of 3 runs (the machine is shared);
# the program runs its threads SCHED_FIFO 1 (pinned to CPUs 1 and 0) where
# allowed, so that other tasks do not preempt a spinning pair.
# Prints JSON lines; takes the build directory as $1.
set -euo pipefail
build="$(cd "${1:-$(dirname "$0")/../../build}" && pwd)"
bin="$build/bench/lfds_ring_bench"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

row() { printf '{"bench":"runtime-ring","metric":"%s","value":%s,"unit":"%s"}\n' "$1" "$2" "$3"; }

# best NAME: the highest value of NAME over the runs in $tmp/run.*
best() { awk -v k="$1" '$1 == k && ($2 > m || m == "") { m = $2 } END { print m }' "$tmp"/run.*; }
lowest() { awk -v k="$1" '$1 == k && ($2 < m || m == "") { m = $2 } END { print m }' "$tmp"/run.*; }

for spec in "8B 8 4000000" "1KiB 1024 500000"; do
  read -r label bytes samples <<<"$spec"
  rm -f "$tmp"/run.*
  for i in 1 2 3; do
    timeout 120 "$bin" "$bytes" 1024 "$samples" >"$tmp/run.$i" 2>"$tmp/err" ||
      { echo "runtime-ring: $label run failed:" >&2; cat "$tmp/err" >&2; exit 1; }
  done
  memcpy="$(best memcpy)"
  row "memcpy_${label}" "$memcpy" "M samples/s"
  for m in one_thread two_threads two_threads_free; do
    v="$(best "$m")"
    row "${m}_${label}" "$v" "M samples/s"
    row "${m}_${label}_ratio_to_memcpy" "$(awk -v a="$v" -v b="$memcpy" 'BEGIN { printf "%.3f", a / b }')" ratio
  done
  row "two_threads_free_${label}_dropped" "$(lowest dropped)" fraction
done
