#!/usr/bin/env bash
# core-blocks.sh: the core's set-up paths without Lua (runtime/src/
# bench_core_blocks.c): N ubx/math_double blocks chained through N
# ubx/lfds_cyclic iblocks, for N = 100, 1,000 and 10,000: create,
# configure, connect, ubx_block_get, init, ubx_block_rm of each iblock,
# node destroy, in ns per block pair (best of 3: the machine is shared),
# and the core's heap per pair after connecting. The baseline is N = 100 of
# the same run: ratio_<phase>_10000_vs_100 is the per-pair cost at 10,000
# over that at 100 (1 when the phase stays constant per block; the
# quadratic lookups this replaced gave ~100 and more).
# Prints JSON lines; takes the build directory as $1.
set -euo pipefail
build="$(cd "${1:-$(dirname "$0")/../../build}" && pwd)"
bin="$build/tests/bench_core_blocks"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
phases="create configure connect get init rm_iblock destroy"

row() { printf '{"bench":"core-blocks","metric":"%s","value":%s,"unit":"%s"}\n' "$1" "$2" "$3"; }

for n in 100 1000 10000; do
  for r in 1 2 3; do
    timeout 120 "$bin" "$n" >"$tmp/run.$n.$r" 2>"$tmp/err" ||
      { echo "core-blocks: bench_core_blocks $n failed:" >&2; cat "$tmp/err" >&2; exit 1; }
  done
  # the lowest of the three runs, per phase
  cat "$tmp"/run."$n".* | awk '{ if (!($1 in m) || $2 < m[$1]) m[$1] = $2 } END { for (k in m) print k, m[k] }' >"$tmp/best.$n"
  for p in $phases; do
    row "${p}_${n}" "$(awk -v k="$p" '$1 == k { print $2 }' "$tmp/best.$n")" "ns/block"
  done
  row "heap_per_block_${n}" "$(awk '$1 == "heap_bytes" { print $2 }' "$tmp/best.$n")" "bytes"
done
for p in $phases; do
  row "ratio_${p}_10000_vs_100" "$(awk -v k="$p" '$1 == k { a = $2 } END { print a }' "$tmp/best.10000" |
    awk -v b="$(awk -v k="$p" '$1 == k { print $2 }' "$tmp/best.100")" '{ printf "%.2f", $1 / (b > 0 ? b : 1) }')" "ratio"
done
