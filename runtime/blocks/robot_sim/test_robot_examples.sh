#!/usr/bin/env bash
# test_robot_examples.sh: the robot examples (examples/robot) in the real
# runtime. -validate and -flatten accept them; robot_cart.usc + deploy.usc
# (a SCHED_FIFO ptrig at 1 kHz) runs the 6-DOF arm through its waypoints:
# the end-effector pose read back with `ubx-mq read` passes each waypoint
# within tolerance, in order, and ends at the last; robot_basic.usc alone
# (with a test deployment) holds the planar arm still at its initial pose.
# Runs in its own namespaces (lib.sh of the launcher tests).
set -euo pipefail
. "$UBX_ROOT/runtime/tests/launcher/lib.sh"
cd "$UBX_ROOT/examples/robot" # model paths are relative to the working directory

for files in robot_basic.usc robot_cart.usc robot_cart.usc,deploy.usc; do
  launch -validate -c "$files"
  expect_rc 0 "-validate $files"
  [ "$OUT" = "$files: valid" ] || fail "-validate $files printed '$OUT'"
done
launch -flatten -c robot_cart.usc,deploy.usc
expect_rc 0 "-flatten robot_cart.usc,deploy.usc"
case "$OUT" in *'"name":"basic/kin"'*'"model":"models/arm6.urdf"'*) ;;
  *) fail "-flatten: no overridden model for basic/kin: $OUT" ;; esac

# Wrong joint counts are caught before anything runs: ports of different
# lengths (from the catalog's len_config), a count outside 1..16.
bad() {
  printf 'return bd.system { subsystems = { r = bd.load("%s/robot_cart.usc") },\n  configurations = { %s } }\n' \
    "$PWD" "$1" >"$TMP/bad.usc"
  launch -validate -c "$TMP/bad.usc"
  expect_rc 1 "-validate $1"
  case "$ERR" in *"$2"*) ;; *) fail "-validate $1: $ERR" ;; esac
}
bad '{ name = "r/basic/kin", config = { num_joints = 5 } }' \
  "'r/basic/kin.cmd_jntvel' is double[5] but 'r/basic/robot_drv.cmd_jntvel' is double[6]"
bad '{ name = "r/basic/kin", config = { num_joints = 17 } }, { name = "r/basic/robot_drv", config = { num_joints = 17 } }' \
  "config 'num_joints': 17, expected 1..16"

# poses FILE: the pose lines ubx-mq printed, as "x y z qx qy qz qw".
poses() { tr -d '[]' <"$1" | tr ',' ' '; }

# The waypoints of robot_cart.usc (position, quaternion) and the checks of
# a pose stream on stdin ("x y z qx qy qz qw" lines). A waypoint counts as
# passed by a pose within 5 mm and 0.05 rad of it (the generator moves on
# at 1 mm and 0.01 rad; the margin is for the poses a slow reader loses to
# the full queue: the arm spends ~0.2 s within it). mode "held": only the
# last pose, within 1 mm and 0.01 rad of the last waypoint; mode "all":
# every waypoint passed, in order, and the last pose held.
check_poses() {
  awk -v mode="$1" '
  function angle(a, i,   d) {  # between the quaternion of pose a and that of waypoint i
    d = a[4] * W[i, 4] + a[5] * W[i, 5] + a[6] * W[i, 6] + a[7] * W[i, 7]
    if (d < 0) d = -d
    if (d > 1) d = 1
    return 2 * atan2(sqrt(1 - d * d), d)
  }
  function dist(a, i) { return sqrt((a[1] - W[i, 1])^2 + (a[2] - W[i, 2])^2 + (a[3] - W[i, 3])^2) }
  BEGIN {
    split("0.45 0.15 0.35 0.70710678 0.70710678 0 0", w0); split("0.45 -0.15 0.35 0.5 0.86602540 0 0", w1)
    split("0.5 0 0.45 0.70710678 0.70710678 0 0", w2)
    for (k = 1; k <= 7; k++) { W[0, k] = w0[k]; W[1, k] = w1[k]; W[2, k] = w2[k] }
    next_wp = 0; n = 0
  }
  NF == 7 {
    for (k = 1; k <= 7; k++) p[k] = $k
    if (next_wp < 3 && dist(p, next_wp) <= 0.005 && angle(p, next_wp) <= 0.05) passed[next_wp++] = NR
    n = NR
  }
  END {
    if (n == 0) { print "no pose read"; exit 1 }
    if (mode == "all" && next_wp < 3) { printf "passed %d of 3 waypoints; last pose %s %s %s\n", next_wp, p[1], p[2], p[3]; exit 1 }
    if (dist(p, 2) > 0.001 || angle(p, 2) > 0.01) { printf "last pose %s %s %s not at the last waypoint\n", p[1], p[2], p[3]; exit 1 }
    if (mode == "all") printf "waypoints passed at poses %d, %d, %d of %d\n", passed[0], passed[1], passed[2], n
  }'
}

# robot_cart: every pose read while it runs, until the generator says it
# is done (its `done` port, exported by a test-only file) and a pose read
# after that is held at the last waypoint; then SIGTERM, and the reader
# drains what the queue still holds. Each wait is for that event, with a
# generous bound: a loaded machine makes the run slower, never wrong.
printf 'return bd.system { imports = { "mqueue" },\n  connections = { { src = "cart_tj.done", type = "ubx/mqueue" } } }\n' \
  >"$TMP/export_done.usc"
"$LAUNCH" -c "robot_cart.usc,deploy.usc,$TMP/export_done.usc" >"$TMP/cart.out" 2>"$TMP/cart.err" &
BG=$!
wait_for "/dev/mqueue/ubx:double:7:basic%2Fkin.msr_ee_pose" || fail "no pose queue; stderr: $(cat "$TMP/cart.err")"
wait_for "/dev/mqueue/ubx:int:1:cart_tj.done" || fail "no done queue; stderr: $(cat "$TMP/cart.err")"
"$MQ" read basic/kin.msr_ee_pose >"$TMP/poses.txt" 2>"$TMP/mq.err" &
READER=$!
"$MQ" read cart_tj.done >"$TMP/done.txt" 2>>"$TMP/mq.err" &
DONE_READER=$!
wait_until 120 grep -qx 1 "$TMP/done.txt" ||
  fail "robot_cart: the generator is not done after 120 s; $(wc -l <"$TMP/poses.txt") poses read; stderr: $(cat "$TMP/cart.err")"
held() { tail -n 2 "$TMP/poses.txt" | head -n 1 | poses /dev/stdin | check_poses held >/dev/null; }
wait_until 60 held || fail "robot_cart: done, but no pose read at the last waypoint: $(tail -n 2 "$TMP/poses.txt")"
kill -TERM "$BG"
set +e
wait "$BG"
rc=$?
set -e
[ "$rc" -eq 0 ] || fail "robot_cart: exit $rc after SIGTERM; stderr: $(cat "$TMP/cart.err")"
# the owner is gone: each reader ends once its queue is empty
wait_until 60 eval '! kill -0 "$READER" 2>/dev/null && ! kill -0 "$DONE_READER" 2>/dev/null' ||
  fail "robot_cart: ubx-mq read did not end after the launcher; $(cat "$TMP/mq.err")"
wait "$READER" "$DONE_READER" || true
poses "$TMP/poses.txt" | check_poses all ||
  fail "robot_cart: the end effector did not go through the waypoints (stderr: $(cat "$TMP/cart.err"))"

# robot_basic alone: nothing commands a twist, the arm holds still at
# init_jntpos (0.3, 0.6, 0.4): link angles 0.3, 0.9, 1.3, so
# x = 0.5 cos 0.3 + 0.4 cos 0.9 + 0.2 cos 1.3 = 0.779812,
# y = 0.5 sin 0.3 + 0.4 sin 0.9 + 0.2 sin 1.3 = 0.653803, z = 0.1,
# yaw 1.3: q = (0, 0, sin 0.65, cos 0.65) = (0, 0, 0.605186, 0.796084).
cat >"$TMP/deploy_basic.usc" <<'USC'
return bd.system {
  imports = { "ptrig", "mqueue" },
  blocks = { { name = "ptrig", type = "ubx/ptrig" } },
  configurations = { { name = "ptrig", config = { period = { sec = 0, usec = 1000 },
    chain0 = { { b = "#trig" } } } } },
  connections = { { src = "kin.msr_ee_pose", type = "ubx/mqueue" } },
}
USC
"$LAUNCH" -c "robot_basic.usc,$TMP/deploy_basic.usc" >"$TMP/basic.out" 2>"$TMP/basic.err" &
BG=$!
wait_for "/dev/mqueue/ubx:double:7:kin.msr_ee_pose" || fail "no basic pose queue; stderr: $(cat "$TMP/basic.err")"
timeout 60 "$MQ" read kin.msr_ee_pose -n 20 >"$TMP/basic.txt" || fail "ubx-mq read kin.msr_ee_pose failed"
kill -TERM "$BG"
wait "$BG" || fail "robot_basic: exit $? after SIGTERM; stderr: $(cat "$TMP/basic.err")"
poses "$TMP/basic.txt" | awk '
  { split("0.779812 0.653803 0.1 0 0 0.605186 0.796084", e)
    for (k = 1; k <= 7; k++) if ((($k - e[k]) > 1e-5) || ((e[k] - $k) > 1e-5)) { print "pose " NR ": " $0; exit 1 } }' ||
  fail "robot_basic: the arm is not at its initial pose"
echo "robot examples ok"
