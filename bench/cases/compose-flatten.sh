#!/usr/bin/env bash
# Flattening time and peak memory (bd.flatten, LuaJIT) for generated
# compositions of about 100, 1,000 and 10,000 blocks with about as many
# connections, nested 3 and 8 levels deep, with dataflow schedules at every
# level; and the time per block at 10,000 relative to 100 and to 1,000
# (1 is linear growth; the small cases also fit in the CPU caches, which
# the 10,000-block heap of ~40 MB live does not). Prints JSON lines
# {"bench","metric","value","unit"}. Also per size: the first flatten of the
# process (what a launch pays), the bytes one flatten allocates, and
# bd.check (test catalog) and bd.to_json of the flat model.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
lua_dir="$here/../../runtime/lua"
luajit="${LUAJIT:-luajit}"

for depth in 3 8; do
  declare -A per_block=()
  for n in 100 1000 10000; do
    runs=5
    [ "$n" -ge 10000 ] && runs=3
    read -r ms first blocks conns peak alloc check json < <("$luajit" "$here/compose-flatten.lua" "$lua_dir" "$n" "$depth" "$runs")
    printf '{"bench":"compose-flatten","metric":"flatten_%s_blocks_depth%s","value":%s,"unit":"ms","reference":"none: best of the runs in one process (per-block ratios: time_per_block_*)"}\n' "$n" "$depth" "$ms"
    printf '{"bench":"compose-flatten","metric":"flatten_first_%s_blocks_depth%s","value":%s,"unit":"ms","reference":"none: the first flatten of the process (what a launch pays)"}\n' "$n" "$depth" "$first"
    printf '{"bench":"compose-flatten","metric":"peak_rss_%s_blocks_depth%s","value":%s,"unit":"kB","reference":"none: peak RSS of the luajit process"}\n' "$n" "$depth" "$peak"
    printf '{"bench":"compose-flatten","metric":"allocated_%s_blocks_depth%s","value":%s,"unit":"kB","reference":"none: bytes one flatten allocates"}\n' "$n" "$depth" "$alloc"
    printf '{"bench":"compose-flatten","metric":"check_%s_blocks_depth%s","value":%s,"unit":"ms","reference":"none: bd.check against the test catalog"}\n' "$n" "$depth" "$check"
    printf '{"bench":"compose-flatten","metric":"to_json_%s_blocks_depth%s","value":%s,"unit":"ms","reference":"none: bd.to_json of the flat model"}\n' "$n" "$depth" "$json"
    printf '{"bench":"compose-flatten","metric":"size_%s_blocks_depth%s","value":%s,"unit":"blocks (%s connections)","reference":"none: the generated size"}\n' "$n" "$depth" "$blocks" "$conns"
    per_block[$n]="$(awk -v ms="$ms" -v b="$blocks" 'BEGIN { printf "%.6f", ms / b }')"
  done
  for base in 100 1000; do
    ratio="$(awk -v a="${per_block[10000]}" -v b="${per_block[$base]}" 'BEGIN { printf "%.3f", a / b }')"
    printf '{"bench":"compose-flatten","metric":"time_per_block_10000_vs_%s_depth%s","value":%s,"unit":"ratio","reference":"flatten time per block at %s blocks, same run"}\n' "$base" "$depth" "$ratio" "$base"
  done
  unset per_block
done
