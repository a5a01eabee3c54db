#!/usr/bin/env bash
# launch-time.sh: whole-process launch time and peak RSS of ubx-launch
# (load, flatten, check, instantiate, configure, connect, init, start, stop:
# `ubx-launch -t 0`) for generated compositions of about 100, 1,000 and
# 10,000 ubx/math_double blocks nested 3 and 8 levels deep (about as many
# connections, each a ubx/lfds_cyclic iblock). Prints JSON lines; the
# baseline is the 100-block run of the same depth in this run:
# ratio_per_block_10000_vs_100 = (t10000 / b10000) / (t100 / b100).
# time_flatten_only is `ubx-launch -flatten` (load, flatten, modules, check,
# JSON out): the part of the launch that is the composition layer's;
# peak_rss_flatten_only is its peak RSS (the rest of peak_rss is the
# instantiation's: the core's blocks and the launcher's Lua data).
# Each figure is the best of 3 runs (the machine is shared).
set -euo pipefail
build="${1:-$(dirname "$0")/../../build}"
build="$(cd "$build" && pwd)"
here="$(cd "$(dirname "$0")/.." && pwd)"
launch="$build/bin/ubx-launch"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

row() { printf '{"bench":"launch-time","metric":"%s","value":%s,"unit":"%s"}\n' "$1" "$2" "$3"; }

# best_of_3 ARGS...: runs `ubx-launch ARGS -c $dir/level1.usc` three times
# and prints the best wall time (ms, from ns around the whole process) and
# the best peak RSS (KB, from time(1)).
best_of_3() {
  local best_ms="" best_kb="" t0 t1 ms kb
  for _ in 1 2 3; do
    t0="$(date +%s%N)"
    /usr/bin/time -f "%M" -o "$tmp/time" "$launch" "$@" -c "$dir/level1.usc" >/dev/null 2>"$tmp/err" ||
      { echo "launch-time: ubx-launch $* failed on $n blocks, depth $depth:" >&2; cat "$tmp/err" >&2; exit 1; }
    t1="$(date +%s%N)"
    read -r kb <"$tmp/time"
    ms="$(( (t1 - t0) / 1000000 ))"
    if [ -z "$best_ms" ] || [ "$ms" -lt "$best_ms" ]; then best_ms="$ms"; fi
    if [ -z "$best_kb" ] || [ "$kb" -lt "$best_kb" ]; then best_kb="$kb"; fi
  done
  echo "$best_ms $best_kb"
}

for depth in 3 8; do
  declare -A per_block=()
  for n in 100 1000 10000; do
    dir="$tmp/n${n}d${depth}"
    mkdir -p "$dir"
    read -r blocks conns < <(luajit "$here/gen-launch-system.lua" "$n" "$depth" "$dir")
    res="$(best_of_3 -t 0)" || exit 1
    read -r best_ms best_kb <<<"$res"
    # the same load, flatten and check without instantiating (-flatten):
    # what the composition layer costs, apart from the core and launcher
    res="$(best_of_3 -flatten)" || exit 1
    read -r best_flat best_flat_kb <<<"$res"
    row "time_${n}_depth${depth}" "$best_ms" "ms"
    row "time_flatten_only_${n}_depth${depth}" "$best_flat" "ms"
    row "peak_rss_${n}_depth${depth}" "$(awk -v k="$best_kb" 'BEGIN { printf "%.1f", k / 1024 }')" "MB"
    row "peak_rss_flatten_only_${n}_depth${depth}" "$(awk -v k="$best_flat_kb" 'BEGIN { printf "%.1f", k / 1024 }')" "MB"
    row "blocks_${n}_depth${depth}" "$blocks" "blocks"
    row "connections_${n}_depth${depth}" "$conns" "connections"
    per_block[$n]="$(awk -v t="$best_ms" -v b="$blocks" 'BEGIN { printf "%.6f", t / b }')"
  done
  row "ratio_per_block_10000_vs_100_depth${depth}" \
    "$(awk -v a="${per_block[10000]}" -v b="${per_block[100]}" 'BEGIN { printf "%.2f", a / b }')" "ratio"
  unset per_block
done
