#!/usr/bin/env bash
# core-blocks.sh: the core's set-up paths without Lua (runtime/src/
# bench_core_blocks.c): N ubx/math_double blocks chained through N
# ubx/lfds_cyclic iblocks, for N = 100, 1,000 and 10,000: create,
# configure, connect, ubx_block_get, init, ubx_block_rm of each iblock,
# node destroy, in ns per block pair, and the core's heap per pair after
# connecting. ROUNDS rounds (default 5), each running every N once,
# interleaved; values are medians with the spread. The reference is N = 100
# of the same round: ratio_<phase>_10000_vs_100 is the median of the
# rounds' per-pair cost at 10,000 over that at 100 (1 when the phase stays
# constant per block; the quadratic lookups this replaced gave ~100 and
# more).
# Prints JSON lines; takes the build directory as $1.
set -euo pipefail
build="$(cd "${1:-$(dirname "$0")/../../build}" && pwd)"
here="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=../lib.sh
source "$here/lib.sh"
bin="$build/tests/bench_core_blocks"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
rounds="${ROUNDS:-5}"
phases="create configure connect get init rm_iblock destroy"
B=core-blocks

for r in $(seq 1 "$rounds"); do
  for n in 100 1000 10000; do
    timeout 120 "$bin" "$n" >"$tmp/run.$n.$r" 2>"$tmp/err" ||
      { echo "core-blocks: bench_core_blocks $n failed:" >&2; cat "$tmp/err" >&2; exit 1; }
  done
done
# values N KEY: KEY's value in every round of N
values() { awk -v k="$2" '$1 == k { printf "%s ", $2 }' "$tmp"/run."$1".*; }
for n in 100 1000 10000; do
  for p in $phases; do
    v="$(values "$n" "$p")"
    # shellcheck disable=SC2086
    row $B "${p}_${n}" "$(median $v)" "ns/block" "none: per block pair (its reference: ${p}_100)" "$v"
  done
  v="$(values "$n" heap_bytes)"
  # shellcheck disable=SC2086
  row $B "heap_per_block_${n}" "$(median $v)" "bytes" "none: the core's heap per block pair after connecting" "$v"
done
for p in $phases; do
  r="$(for i in $(seq 1 "$rounds"); do
    paste -d ' ' <(awk -v k="$p" '$1 == k { print $2 }' "$tmp/run.10000.$i") <(awk -v k="$p" '$1 == k { print $2 }' "$tmp/run.100.$i")
  done | awk '{ printf "%.4g ", $1 / ($2 > 0 ? $2 : 1) }')"
  # shellcheck disable=SC2086
  row $B "ratio_${p}_10000_vs_100" "$(median $r)" ratio "the same phase per pair at N = 100, same round" "$r"
done
load_row $B
