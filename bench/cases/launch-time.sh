#!/usr/bin/env bash
# launch-time.sh: whole-process launch of ubx-launch (load, flatten, check,
# instantiate, configure, connect, init, start, stop, destroy: `-t 0`) for
# hierarchical systems of about 1,000, 2,000, 4,000, 8,000 and 10,000
# blocks (bench/gen-launch-system.lua: 5x5x5 nested subsystems per 1,000,
# a trig per system, the connections in each leaf, one deep override, a
# node configuration). Per size: wall time and CPU time (user + system)
# of the process, its peak RSS, and the same for `-flatten` (load,
# flatten, check, JSON out: the composition layer alone).
# ROUNDS rounds (default 5), each running every size once, interleaved, so
# that a change of the machine's load hits all sizes alike. Values are the
# median over the rounds with the spread; time_per_block_10000_vs_1000 is
# the median of the rounds' (t10000 / blocks10000) / (t1000 / blocks1000):
# 1 is linear growth. Prints JSON lines; takes the build directory as $1.
set -euo pipefail
build="$(cd "${1:-$(dirname "$0")/../../build}" && pwd)"
here="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=../lib.sh
source "$here/lib.sh"
launch="$build/bin/ubx-launch"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
rounds="${ROUNDS:-5}"
sizes="1000 2000 4000 8000 10000"
B=launch-time

# run_once SIZE WHAT: runs ubx-launch (WHAT launch: -t 0, flatten_only:
# -flatten) on the system of SIZE and appends "wall_ms cpu_ms rss_kb" to
# $tmp/WHAT.SIZE.
run_once() {
  local n="$1" what="$2" t0 t1 cpu kb mode=(-t 0)
  [ "$what" = flatten_only ] && mode=(-flatten)
  t0="$(date +%s%N)"
  # times: the subshell's children (the launch), user and system, in ms
  cpu="$( (/usr/bin/time -f "%M" -o "$tmp/rss" "$launch" "${mode[@]}" -c "$tmp/$n/root.usc" >/dev/null 2>"$tmp/err" ||
    { echo "launch-time: ubx-launch ${mode[*]} failed on $n blocks:" >&2; cat "$tmp/err" >&2; exit 1; }
    times) | awk 'NR == 2 { split($1, u, /[ms]/); split($2, s, /[ms]/); printf "%.1f", (u[1] * 60 + u[2] + s[1] * 60 + s[2]) * 1000 }')" ||
    exit 1
  t1="$(date +%s%N)"
  read -r kb <"$tmp/rss"
  echo "$(( (t1 - t0) / 1000 )) $cpu $kb" | awk '{ printf "%.2f %s %s\n", $1 / 1000, $2, $3 }' >>"$tmp/$what.$n"
}

for n in $sizes; do
  mkdir -p "$tmp/$n"
  read -r blocks conns systems < <(luajit "$here/gen-launch-system.lua" "$n" "$tmp/$n")
  echo "$blocks $conns $systems" >"$tmp/$n/size"
done
for _ in $(seq 1 "$rounds"); do
  for n in $sizes; do
    run_once "$n" launch
    run_once "$n" flatten_only
  done
done

col() { awk -v c="$1" '{ printf "%s ", $c }' "$2"; }
for n in $sizes; do
  read -r blocks conns systems <"$tmp/$n/size"
  for what in launch flatten_only; do
    wall="$(col 1 "$tmp/$what.$n")" cpu="$(col 2 "$tmp/$what.$n")" rss="$(col 3 "$tmp/$what.$n")"
    # shellcheck disable=SC2086
    row $B "${what}_wall_${n}" "$(median $wall)" ms "none: whole-process wall time (target at 1,000: < 40 ms, at 10,000: < 350 ms)" "$wall"
    # shellcheck disable=SC2086
    row $B "${what}_cpu_${n}" "$(median $cpu)" ms "none: user + system CPU time of the process" "$cpu"
    # shellcheck disable=SC2086
    row $B "${what}_peak_rss_${n}" "$(median $rss)" kB "none: peak RSS of the process (target at 1,000: < 8 MB)" "$rss"
  done
  row $B "blocks_${n}" "$blocks" blocks "none: math_double and trig blocks ($conns connections, $systems systems)"
done
# per round: time per block at 10,000 over that at 1,000
read -r b1 _ <"$tmp/1000/size"
read -r b10 _ <"$tmp/10000/size"
for what in wall cpu; do
  c=1
  [ "$what" = cpu ] && c=2
  ratios="$(paste -d ' ' <(awk -v c=$c '{ print $c }' "$tmp/launch.10000") <(awk -v c=$c '{ print $c }' "$tmp/launch.1000") |
    awk -v b1="$b1" -v b10="$b10" '{ printf "%.4g ", ($1 / b10) / ($2 / b1) }')"
  # shellcheck disable=SC2086
  row $B "time_per_block_10000_vs_1000_${what}" "$(median $ratios)" ratio \
    "launch ${what} time per block at 1,000 blocks, same round (target <= 1.2)" "$ratios"
done
load_row $B
