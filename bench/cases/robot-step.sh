#!/usr/bin/env bash
# robot-step.sh: the per-step cost of the robot set's blocks, stepped
# through the core (ubx_cblock_step) with constant inputs from ubx/iconst
# and outputs into ubx/lfds_cyclic buffers (runtime/blocks/robot_sim/
# bench_robot_step.c): ubx/kinematics on the 6-DOF arm of examples/robot
# (FK, Jacobian, 6 x 6 damped least squares every step), ubx/cart_trajgen
# (the profile towards a waypoint) and ubx/robot_sim (6 joints). The
# baseline, measured in the same run, is ubx/math_double (sin of one
# value, iconst in, lfds_cyclic out): ratio_<block>_vs_math_double is how
# many of its steps one robot block step costs. ns per step: best of 3
# runs (the machine is shared), each 200,000 steps per block.
# Prints JSON lines; takes the build directory as $1.
set -euo pipefail
build="$(cd "${1:-$(dirname "$0")/../../build}" && pwd)"
bin="$build/bench/bench_robot_step"
export UBX_MODULES="$build/lib/ubx/modules"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
blocks="math_double kinematics cart_trajgen robot_sim"

row() { printf '{"bench":"robot-step","metric":"%s","value":%s,"unit":"%s"}\n' "$1" "$2" "$3"; }

[ -x "$bin" ] || { echo "robot-step: $bin not built (needs iconst, math_double, kinematics, cart_trajgen, robot_sim)" >&2; exit 1; }
for r in 1 2 3; do
  timeout 120 "$bin" 200000 >"$tmp/run.$r" 2>"$tmp/err" ||
    { echo "robot-step: bench_robot_step failed:" >&2; cat "$tmp/err" >&2; exit 1; }
done
# the lowest of the three runs, per block
cat "$tmp"/run.* | awk '{ if (!($1 in m) || $2 < m[$1]) m[$1] = $2 } END { for (k in m) print k, m[k] }' >"$tmp/best"
best() { awk -v k="$1" '$1 == k { print $2 }' "$tmp/best"; }
base="$(best math_double)"
for b in $blocks; do
  row "${b}_step" "$(best "$b")" "ns/step"
done
for b in kinematics cart_trajgen robot_sim; do
  row "ratio_${b}_vs_math_double" "$(awk -v a="$(best "$b")" -v b="$base" 'BEGIN { printf "%.2f", a / (b > 0 ? b : 1) }')" "ratio"
done
