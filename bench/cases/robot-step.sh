#!/usr/bin/env bash
# robot-step.sh: the per-step cost of the robot set's blocks, stepped
# through the core (ubx_cblock_step) with constant inputs from ubx/iconst
# and outputs into ubx/lfds_cyclic buffers (runtime/blocks/robot_sim/
# bench_robot_step.c): ubx/kinematics on the 6-DOF arm of examples/robot
# (FK, Jacobian, 6 x 6 damped least squares every step), ubx/cart_trajgen
# (the profile towards a waypoint) and ubx/robot_sim (6 joints). The
# baseline, measured in the same run, is ubx/math_double (sin of one
# value, iconst in, lfds_cyclic out): ratio_<block>_vs_math_double is how
# many of its steps one robot block step costs. ROUNDS runs (default 5,
# each 200,000 steps per block, every block in each): the median of the
# runs' ns per step and of their per-run ratios, with the spread.
# Prints JSON lines; takes the build directory as $1.
set -euo pipefail
build="$(cd "${1:-$(dirname "$0")/../../build}" && pwd)"
here="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=../lib.sh
source "$here/lib.sh"
bin="$build/bench/bench_robot_step"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
rounds="${ROUNDS:-5}"
blocks="math_double kinematics cart_trajgen robot_sim"
B=robot-step

[ -x "$bin" ] || { echo "robot-step: $bin not built (needs iconst, math_double, kinematics, cart_trajgen, robot_sim)" >&2; exit 1; }
for r in $(seq 1 "$rounds"); do
  timeout 120 "$bin" 200000 >"$tmp/run.$r" 2>"$tmp/err" ||
    { echo "robot-step: bench_robot_step failed:" >&2; cat "$tmp/err" >&2; exit 1; }
done
values() { awk -v k="$1" '$1 == k { printf "%s ", $2 }' "$tmp"/run.*; }
ratios() { for f in "$tmp"/run.*; do awk -v k="$1" '$1 == "math_double" { m = $2 } $1 == k { v = $2 } END { printf "%.4g ", v / (m > 0 ? m : 1) }' "$f"; done; }
for b in $blocks; do
  v="$(values "$b")"
  # shellcheck disable=SC2086
  row $B "${b}_step" "$(median $v)" "ns/step" "none: ns per step through ubx_cblock_step (its reference: math_double_step)" "$v"
done
for b in kinematics cart_trajgen robot_sim; do
  r="$(ratios "$b")"
  # shellcheck disable=SC2086
  row $B "ratio_${b}_vs_math_double" "$(median $r)" ratio "ubx/math_double stepped the same way, same run" "$r"
done
load_row $B
