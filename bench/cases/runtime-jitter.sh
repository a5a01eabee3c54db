#!/usr/bin/env bash
# runtime-jitter.sh: wake-up lateness of a ubx/ptrig thread at 1 kHz
# (SCHED_FIFO priority 80, CPU 1, memory locked), against cyclictest
# (rt-tests) with the same period, policy, priority and CPU (one thread,
# clock_nanosleep). ROUNDS rounds (default 5) of LOOPS cycles each (default
# 3,000: 3 s), each round running ptrig then cyclictest (which goes first
# alternates), so that both see the same load; a single round's ratio was
# anywhere between 0.3 and 2.0 on a loaded machine. Both hold
# /dev/cpu_dma_latency at 0 while they run. Lateness of cycle k = its step
# time - (first step + k x period), in us. Reports the medians over the
# rounds of p50/p99/max of both, and p99_ratio_to_cyclictest, the median of
# the rounds' p99 / p99 of cyclictest, with the spread. Needs root (or
# CAP_SYS_NICE) for SCHED_FIFO. Prints JSON lines; takes the build dir as $1.
set -euo pipefail
build="$(cd "${1:-$(dirname "$0")/../../build}" && pwd)"
here="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=../lib.sh
source "$here/lib.sh"
bin="$build/bench/ptrig_jitter_bench"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cpu=$(($(nproc) > 1 ? 1 : 0))
loops="${LOOPS:-3000}" prio=80 period_us=1000 rounds="${ROUNDS:-5}"
B=runtime-jitter

field() { awk -v k="$1" '$1 == k { print $2 }' "$2"; }

command -v cyclictest >/dev/null || { echo "runtime-jitter: cyclictest (rt-tests) not installed" >&2; exit 1; }

run_ptrig() {
  timeout 60 "$bin" "$period_us" "$loops" "$prio" "$cpu" >"$tmp/ptrig" 2>"$tmp/err" ||
    { echo "runtime-jitter: ptrig run failed:" >&2; cat "$tmp/err" >&2; exit 1; }
  echo "$(field p50_us "$tmp/ptrig") $(field p99_us "$tmp/ptrig") $(field max_us "$tmp/ptrig")" >>"$tmp/ptrig.rounds"
}

# Histogram in 1 us buckets up to 10 ms; p50/p99 from it, max as reported.
run_cyclictest() {
  timeout 60 cyclictest -q -m -p "$prio" --policy=fifo -a "$cpu" -t 1 -i "$period_us" -l "$loops" -h 10000 \
    >"$tmp/ct" 2>"$tmp/err" ||
    { echo "runtime-jitter: cyclictest failed:" >&2; cat "$tmp/err" >&2; exit 1; }
  awk '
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
    }' "$tmp/ct" >>"$tmp/ct.rounds"
}

for r in $(seq 1 "$rounds"); do
  if [ $((r % 2)) -eq 1 ]; then run_ptrig; run_cyclictest; else run_cyclictest; run_ptrig; fi
done

col() { awk -v c="$1" '{ printf "%s ", $c }' "$2"; }
i=1
for q in p50 p99 max; do
  v="$(col $i "$tmp/ptrig.rounds")" c="$(col $i "$tmp/ct.rounds")"
  # shellcheck disable=SC2086
  row $B "ptrig_$q" "$(median $v)" us "none: ptrig's lateness (its reference: cyclictest_$q)" "$v"
  # shellcheck disable=SC2086
  row $B "cyclictest_$q" "$(median $c)" us "none: cyclictest's lateness, same rounds" "$c"
  i=$((i + 1))
done
# cyclictest's buckets are whole us: its p99 is at least 1 for the ratio.
ratios="$(paste -d ' ' <(awk '{ print $2 }' "$tmp/ptrig.rounds") <(awk '{ print $2 }' "$tmp/ct.rounds") |
  awk '{ b = $2 < 1 ? 1 : $2; printf "%.4g ", $1 / b }')"
# shellcheck disable=SC2086
row $B p99_ratio_to_cyclictest "$(median $ratios)" ratio \
  "cyclictest, same period, policy, priority and CPU, same round" "$ratios"
load_row $B
