#!/usr/bin/env bash
# runtime-step.sh: the cost of one block step: ubx/trig stepping 100
# ubx/cconst blocks (type double, port out unconnected), each once per
# cycle. Instructions come from callgrind counting only the stepping loop
# (--toggle-collect=bench_cycles); nanoseconds from a native run (best of
# 3: the machine is shared). The baseline is the same trig with 0 blocks in
# the same run, subtracted so that only the per-block cost remains:
#   per block step = (cost(100 blocks) - cost(0 blocks)) / 100 / cycles.
# Prints JSON lines; takes the build directory as $1.
set -euo pipefail
build="$(cd "${1:-$(dirname "$0")/../../build}" && pwd)"
bin="$build/bench/trig_step_bench"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
blocks=100

row() { printf '{"bench":"runtime-step","metric":"%s","value":%s,"unit":"%s"}\n' "$1" "$2" "$3"; }
field() { awk -v k="$1" '$1 == k { print $2 }' "$2"; }

# Instructions inside bench_cycles for n blocks, and the cycles it ran.
instr() {
  local n="$1" out="$tmp/cg.$1"
  timeout 300 valgrind --tool=callgrind --toggle-collect=bench_cycles --callgrind-out-file="$out" \
    "$bin" "$n" 2000 >"$tmp/run.$n" 2>"$tmp/vg.$n" ||
    { echo "runtime-step: valgrind run with $n blocks failed:" >&2; cat "$tmp/vg.$n" >&2; exit 1; }
  echo "$(awk '/^(summary|totals):/ { print $2; exit }' "$out") $(field cycles_total "$tmp/run.$n")"
}

# Best (lowest) ns per cycle of 3 native runs with n blocks.
ns_cycle() {
  local n="$1" best=""
  for _ in 1 2 3; do
    timeout 120 "$bin" "$n" 200000 >"$tmp/nat.$n" 2>"$tmp/err.$n" ||
      { echo "runtime-step: run with $n blocks failed:" >&2; cat "$tmp/err.$n" >&2; exit 1; }
    v="$(field ns_per_cycle "$tmp/nat.$n")"
    best="$(awk -v a="$v" -v b="$best" 'BEGIN { print (b == "" || a < b) ? a : b }')"
  done
  echo "$best"
}

read -r ir_n cyc_n < <(instr "$blocks")
read -r ir_0 cyc_0 < <(instr 0)
ns_n="$(ns_cycle "$blocks")"
ns_0="$(ns_cycle 0)"

row instr_per_block_step "$(awk -v a="$ir_n" -v b="$ir_0" -v c="$cyc_n" -v n="$blocks" \
  'BEGIN { printf "%.1f", (a - b) / c / n }')" instr
row instr_per_cycle_0_blocks "$(awk -v b="$ir_0" -v c="$cyc_0" 'BEGIN { printf "%.1f", b / c }')" instr
row ns_per_block_step "$(awk -v a="$ns_n" -v b="$ns_0" -v n="$blocks" \
  'BEGIN { printf "%.3f", (a - b) / n }')" ns
row ns_per_cycle_0_blocks "$ns_0" ns
