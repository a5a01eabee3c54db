#!/usr/bin/env bash
# runtime-jitter.sh: wake-up lateness of a ubx/ptrig thread at 1 kHz for
# 10 s (SCHED_FIFO priority 80, CPU 1, memory locked), beside cyclictest
# (rt-tests) with the same period, policy, priority and CPU, run right
# after it in the same run (one thread, clock_nanosleep, 10,000 loops).
# Both hold /dev/cpu_dma_latency at 0 while they run.
# Lateness of cycle k = its step time - (first step + k x period), in µs.
# Reports p50/p99/max of both and p99 / p99_cyclictest. Needs root (or
# CAP_SYS_NICE) for SCHED_FIFO. Prints JSON lines; takes the build dir as $1.
set -euo pipefail
build="$(cd "${1:-$(dirname "$0")/../../build}" && pwd)"
bin="$build/bench/ptrig_jitter_bench"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cpu=$(( $(nproc) > 1 ? 1 : 0 ))
loops=10000 prio=80 period_us=1000

row() { printf '{"bench":"runtime-jitter","metric":"%s","value":%s,"unit":"%s"}\n' "$1" "$2" "$3"; }
field() { awk -v k="$1" '$1 == k { print $2 }' "$2"; }

command -v cyclictest >/dev/null || { echo "runtime-jitter: cyclictest (rt-tests) not installed" >&2; exit 1; }

timeout 60 "$bin" "$period_us" "$loops" "$prio" "$cpu" >"$tmp/ptrig" 2>"$tmp/err" ||
  { echo "runtime-jitter: ptrig run failed:" >&2; cat "$tmp/err" >&2; exit 1; }

# Histogram in 1 µs buckets up to 10 ms; p50/p99 from it, max as reported.
timeout 60 cyclictest -q -m -p "$prio" --policy=fifo -a "$cpu" -t 1 -i "$period_us" -l "$loops" -h 10000 \
  >"$tmp/ct" 2>"$tmp/err" ||
  { echo "runtime-jitter: cyclictest failed:" >&2; cat "$tmp/err" >&2; exit 1; }
read -r ct_p50 ct_p99 ct_max < <(awk '
  /^[0-9]+[ \t]+[0-9]+/ { n[$1 + 0] = $2 + 0; total += $2 }
  /^# Histogram Overflows/ { total += $4 }
  /^# Max Latencies/ { max = $4 + 0 }
  END {
    acc = 0; p50 = ""; p99 = ""
    for (i = 0; i <= 10000; i++) {
      acc += n[i]
      if (p50 == "" && acc >= total * 0.50) p50 = i
      if (p99 == "" && acc >= total * 0.99) p99 = i
    }
    if (p99 == "") p99 = max
    print p50, p99, max
  }' "$tmp/ct")

p99="$(field p99_us "$tmp/ptrig")"
row ptrig_p50 "$(field p50_us "$tmp/ptrig")" us
row ptrig_p99 "$p99" us
row ptrig_max "$(field max_us "$tmp/ptrig")" us
row cyclictest_p50 "$ct_p50" us
row cyclictest_p99 "$ct_p99" us
row cyclictest_max "$ct_max" us
# cyclictest's buckets are whole µs: its p99 is at least 1 for the ratio.
row p99_ratio_to_cyclictest "$(awk -v a="$p99" -v b="$ct_p99" 'BEGIN { if (b < 1) b = 1; printf "%.3f", a / b }')" ratio
