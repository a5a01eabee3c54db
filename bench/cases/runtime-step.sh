#!/usr/bin/env bash
# runtime-step.sh: the cost of one block step: ubx/trig stepping N
# ubx/cconst blocks (type double, port out unconnected), each once per
# cycle, for N = 10, 30, 100, 300, 1,000, 3,000. Its reference, measured
# in the same process right before or after it (alternating) in every
# round: a plain C loop calling N function pointers that each write 8
# bytes (runtime/blocks/trig/bench/step_ref.c), the floor of "step N
# blocks". ROUNDS rounds (default 7) per N, pinned to one CPU; a round
# takes the fastest of 15 short alternating runs of each side (other tasks
# only ever add time: on a loaded machine single runs varied 5x);
# ratio_to_fn_loop_N is the median of the rounds' ours / reference (ns per
# cycle), with the spread (target: <= 1.5 at every N).
# Instructions come from callgrind counting only the stepping loop
# (--toggle-collect=bench_cycles): the same trig with 0 blocks is
# subtracted, so that only the per-block cost remains:
#   per block step = (instr(100 blocks) - instr(0 blocks)) / 100 / cycles
# (target <= 20), and the reference's per call the same way.
# Prints JSON lines; takes the build directory as $1.
set -euo pipefail
build="$(cd "${1:-$(dirname "$0")/../../build}" && pwd)"
here="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=../lib.sh
source "$here/lib.sh"
bin="$build/bench/trig_step_bench"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
rounds="${ROUNDS:-7}"
cpu=$(($(nproc) > 1 ? 1 : 0))
B=runtime-step

field() { awk -v k="$1" '$1 == k { print $2 }' "$2"; }

# instr FN N: instructions inside FN with N blocks, and the cycles run.
instr() {
  local fn="$1" n="$2" out="$tmp/cg.$1.$2"
  timeout 300 valgrind --tool=callgrind --toggle-collect="$fn" --callgrind-out-file="$out" \
    "$bin" "$n" 2000 >"$tmp/run.$n" 2>"$tmp/vg.$n" ||
    { echo "runtime-step: valgrind run with $n blocks failed:" >&2; cat "$tmp/vg.$n" >&2; exit 1; }
  echo "$(awk '/^(summary|totals):/ { print $2; exit }' "$out") $(field cycles_total "$tmp/run.$n")"
}

read -r ir_n cyc_n < <(instr bench_cycles 100)
read -r ir_0 cyc_0 < <(instr bench_cycles 0)
read -r ref_n _ < <(instr bench_ref_cycles 100)
read -r ref_0 _ < <(instr bench_ref_cycles 0)
row $B instr_per_block_step "$(awk -v a="$ir_n" -v b="$ir_0" -v c="$cyc_n" 'BEGIN { printf "%.2f", (a - b) / c / 100 }')" \
  instr "none: callgrind, trig + 100 cconst minus trig + 0 (target <= 20); the fn-pointer loop: instr_per_call_fn_loop"
row $B instr_per_call_fn_loop "$(awk -v a="$ref_n" -v b="$ref_0" -v c="$cyc_n" 'BEGIN { printf "%.2f", (a - b) / c / 100 }')" \
  instr "none: callgrind, the reference loop of 100 function pointers minus 0"
row $B instr_per_cycle_0_blocks "$(awk -v b="$ir_0" -v c="$cyc_0" 'BEGIN { printf "%.1f", b / c }')" instr \
  "none: a trig with an empty chain, per cycle"

for n in 10 30 100 300 1000 3000; do
  cycles=$((4000000 / n))
  timeout 300 taskset -c "$cpu" "$bin" "$n" "$cycles" "$rounds" >"$tmp/nat.$n" 2>"$tmp/err.$n" ||
    { echo "runtime-step: run with $n blocks failed:" >&2; cat "$tmp/err.$n" >&2; exit 1; }
  ours="$(awk -v n="$n" '$1 == "round" { printf "%.4g ", $4 / n }' "$tmp/nat.$n")"
  ref="$(awk -v n="$n" '$1 == "round" { printf "%.4g ", $6 / n }' "$tmp/nat.$n")"
  ratios="$(awk '$1 == "round" { printf "%.4g ", $4 / $6 }' "$tmp/nat.$n")"
  # shellcheck disable=SC2086
  row $B "ns_per_block_step_$n" "$(median $ours)" ns "none: ns per cycle / $n (its reference: ns_per_call_fn_loop_$n)" "$ours"
  # shellcheck disable=SC2086
  row $B "ns_per_call_fn_loop_$n" "$(median $ref)" ns "none: the reference loop, ns per cycle / $n" "$ref"
  # shellcheck disable=SC2086
  row $B "ratio_to_fn_loop_$n" "$(median $ratios)" ratio \
    "a C loop calling $n function pointers that each write 8 bytes, same process, same round (target <= 1.5)" "$ratios"
done
load_row $B
