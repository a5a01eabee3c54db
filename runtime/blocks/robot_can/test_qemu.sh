#!/usr/bin/env bash
# test_qemu.sh: ubx/robot_can against a real SocketCAN (vcan) in a qemu guest: the
# host side. Puts the build's launcher, libraries, modules, Lua code (its
# share/ubx/lua) and test programs into the guest and runs qemu_guest.sh
# there (docs/robot-can.md). CTest sets UBX_BUILD and UBX_QEMU_RUN.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
example="$(cd "$here/../../../examples/robot-can" && pwd)"
files=(
  "$UBX_BUILD/bin/ubx-launch" "$UBX_BUILD/bin/ubx-mq" "$UBX_BUILD/lib" "$UBX_BUILD/share"
  "$UBX_BUILD/tests/test_robot_can" "$UBX_BUILD/tests/test_robot_can_steppath" "$UBX_BUILD/tests/test_robot_can_faults" "$UBX_BUILD/tests/joint_sim"
  "$here/qemu_system.usc" "$example" "$(command -v candump)" "$(command -v cansend)"
)
args=()
for f in "${files[@]}"; do args+=(-f "$f"); done
exec bash "$UBX_QEMU_RUN" "${args[@]}" -m vcan -m can_raw -t 900 -- "$here/qemu_guest.sh" "$UBX_BUILD" "$here" "$example"
