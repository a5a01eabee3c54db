# lib.sh: what the install tests share (sourced). CTest sets UBX_ROOT (the
# checkout) and UBX_BUILD (the build tree) and runs each test through
# runtime/tests/isolated.sh (own namespaces, /dev/mqueue mounted fresh).
set -euo pipefail
: "${UBX_ROOT:?}" "${UBX_BUILD:?}"
[ -n "${UBX_TEST_ISOLATED:-}" ] || exec bash "$UBX_ROOT/runtime/tests/isolated.sh" bash "$0" "$@"
TMP="$(mktemp -d /tmp/ubx-install-test.XXXXXX)"
# --one-file-system: a test's mounts under $TMP (test_deb.sh's root) stay.
trap 'rm -rf --one-file-system "$TMP"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# install_to DIR [stay]: cmake --install of the build tree into DIR, then
# moved to DIR.moved, so that nothing can depend on the path it was
# installed to (with `stay`, not moved: the systemd unit names its prefix).
# Sets P to the prefix.
install_to() {
  cmake --install "$UBX_BUILD" --prefix "$1" >"$TMP/install.log" 2>&1 || fail "cmake --install: $(cat "$TMP/install.log")"
  P="$1"
  if [ "${2:-}" != stay ]; then
    mv "$1" "$1.moved"
    P="$1.moved"
  fi
}

# hide_trees: empty tmpfs over the checkout and the build tree (this test's
# mount namespace only): from here on no file of either can be used. The
# running shell keeps its script open.
hide_trees() {
  local d
  for d in "$UBX_BUILD" "$UBX_ROOT"; do # the build tree first: it may be inside the checkout
    mount -t tmpfs -o size=1m,mode=0555 none "$d" || fail "cannot hide $d"
  done
  [ ! -e "$UBX_ROOT/runtime" ] && [ ! -e "$UBX_BUILD/bin" ] || fail "the trees are still visible"
}

# robot_moves RUN...: runs the robot example (robot_cart.usc with its
# deploy.usc, 3 s) with `RUN ubx-launch ...` and reads the end-effector pose
# back with `RUN ubx-mq ...` (RUN: a command prefix giving the programs'
# directory and folder, e.g. a chroot); checks that the end effector moved
# more than 5 cm and that the run stopped cleanly.
robot_moves() {
  "$@" ubx-launch -c robot_cart.usc,deploy.usc -t 3 >"$TMP/robot.out" 2>"$TMP/robot.err" &
  local bg=$! i
  for i in $(seq 100); do
    "$@" ubx-mq list 2>/dev/null | grep -q "basic%2Fkin.msr_ee_pose" && break
    kill -0 "$bg" 2>/dev/null || break
    sleep 0.05
  done
  timeout 5 "$@" ubx-mq read basic/kin.msr_ee_pose -n 400 >"$TMP/poses.txt" 2>"$TMP/mq.err" ||
    fail "ubx-mq read: $(cat "$TMP/mq.err"); ubx-launch: $(cat "$TMP/robot.err")"
  wait "$bg" || fail "robot_cart: exit $?; stderr: $(cat "$TMP/robot.err")"
  tr -d '[]' <"$TMP/poses.txt" | tr ',' ' ' | awk '
    NR == 1 { x0 = $1; y0 = $2; z0 = $3 }
    { x = $1; y = $2; z = $3; n = NR }
    END {
      d = sqrt((x - x0)^2 + (y - y0)^2 + (z - z0)^2)
      printf "robot: %d poses, the end effector moved %.3f m (to %.3f %.3f %.3f)\n", n, d, x, y, z
      exit !(n >= 100 && d > 0.05)
    }' || fail "the end effector did not move"
}
