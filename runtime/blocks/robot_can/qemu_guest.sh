# qemu_guest.sh: the guest side of the robot_can qemu test (busybox sh, as root, run by qemu-run.sh).
# usage: sh qemu_guest.sh BUILD_DIR SOURCE_DIR EXAMPLE_DIR (examples/robot-can)
# Exits 0 when every check passed; the first failing check prints FAIL and exits 1.
B="$1"
S="$2"
E="$3"
LAUNCH="$B/bin/ubx-launch"
MQ="$B/bin/ubx-mq"
T="$B/tests"

fail() {
  echo "FAIL: $*"
  for f in /tmp/sim.log /tmp/sim2.log /tmp/sim6.log /tmp/launch.out; do [ -f "$f" ] && { echo "--- $f"; cat "$f"; }; done
  exit 1
}

# The newest value of a one-message queue: the second of two reads (the first
# may have waited in the queue since it emptied last).
latest() {
  timeout 30 "$MQ" read "$1" -n 2 | tail -n 1
}

uptime_s() { cut -d' ' -f1 /proc/uptime; }

# Waits until queue $1 shows the value $2: an event, with a bound (60 s of
# the guest's uptime) only for a run where it never comes; TCG on a loaded
# host makes the guest slow, not wrong.
wait_value() {
  end=$(($(uptime_s | cut -d. -f1) + 60))
  while [ "$(uptime_s | cut -d. -f1)" -lt "$end" ]; do
    [ "$(latest "$1")" = "$2" ] && return 0
    # a launcher that ended will not write it: say so at once
    [ -z "${L:-}" ] || kill -0 "$L" 2>/dev/null || fail "ubx-launch ended while waiting for $1 = $2"
    sleep 0.1
  done
  fail "$1 is $(latest "$1"), expected $2 (60 s)"
}

# start_sim LOG IFACE NODE...: joint_sim in the background (pid in SIM),
# once its socket is bound (it says so), so that no NMT start is missed.
start_sim() {
  log="$1"
  shift
  "$T/joint_sim" "$@" >"$log" 2>&1 &
  SIM=$!
  i=0
  until grep -q "nodes on" "$log"; do
    [ "$i" -lt 1200 ] || fail "joint_sim did not start: $(cat "$log")"
    sleep 0.05
    i=$((i + 1))
  done
}

ip link add dev vcan0 type vcan && ip link set up vcan0 || fail "cannot create vcan0"
ip link add dev vcan_down type vcan || fail "cannot create vcan_down"

# 1. config and interface errors, with a real SocketCAN
"$T/test_robot_can" || fail "test_robot_can"

# 1b. non-finite commands, controller error frames, EMCY (the test program
# plays both nodes: nothing else may be on vcan0 yet)
"$T/test_robot_can_faults" vcan0 || fail "test_robot_can_faults"

# 2. the step path against the motor controllers
start_sim /tmp/sim.log vcan0 1 2
"$T/test_robot_can_steppath" vcan0 || fail "test_robot_can_steppath"
grep -q "node 1 stopped" /tmp/sim.log || fail "the driver's stop sent no NMT stop"

# 3. a launched system: positions follow the commanded velocity
"$LAUNCH" -c "$S/qemu_system.usc" >/tmp/launch.out 2>&1 &
L=$!
wait_value drv.status "[0,0]"
[ "$(latest drv.msr_jntvel)" = "[0.5,-1]" ] || fail "msr_jntvel $(latest drv.msr_jntvel), expected [0.5,-1]"
p1="$(latest drv.msr_jntpos)"
# Counts, not time: wait until joint 1 has moved 1.5 rad from p1 (3 s of
# the simulator's clock at 0.5 rad/s; the bound, 120 s of guest uptime, is
# only for a run where it never moves), then joint 2 must have moved
# -2 times as far: both integrate the same interval, up to the few cycles
# by which the two nodes' last answers differ (15 %).
moved() {
  p2="$(latest drv.msr_jntpos)"
  echo "$p1 $p2" | tr -d '[]' | tr ',' ' ' | awk '{ exit !($3 - $1 >= 1.5) }'
}
end=$(($(uptime_s | cut -d. -f1) + 120))
until moved; do
  [ "$(uptime_s | cut -d. -f1)" -lt "$end" ] || fail "joint 1 did not move 1.5 rad in 120 s: $p1 -> $p2"
  sleep 0.1
done
echo "positions: $p1 -> $p2"
echo "$p1 $p2" | tr -d '[]' | tr ',' ' ' | awk '{
  d0 = $3 - $1; d1 = $4 - $2
  if (!(d0 > 0 && d1 < 0 && d1 / d0 > -2.3 && d1 / d0 < -1.7)) exit 1
}' || fail "positions do not follow the commanded velocity [0.5,-1]: $p1 -> $p2"

# 4. the simulator stops answering: stale, and zero velocity commanded
kill -TERM "$SIM"
wait "$SIM"
wait_value drv.status "[1,1]"
candump -n 4 -T 10000 vcan0,201:7FF,202:7FF >/tmp/rpdo.log || fail "candump"
[ "$(grep -c '\[4\]  00 00 00 00' /tmp/rpdo.log)" -eq 4 ] || fail "stale joints not commanded zero: $(cat /tmp/rpdo.log)"

# 5. controllers that come back (rebooted: pre-operational) are started
# again by the running driver; SIGTERM stops them; then a fault by EMCY on
# node 1 and its reset, and the interface going down under the driver
start_sim /tmp/sim2.log vcan0 1 2
wait_value drv.status "[0,0]"
grep -q "node 1 started" /tmp/sim2.log || fail "no NMT start again: $(cat /tmp/sim2.log)"
kill -TERM "$L"
wait "$L" || fail "ubx-launch exited $? on SIGTERM"
[ "$(grep -c stopped /tmp/sim2.log)" -eq 2 ] || fail "no NMT stop on shutdown: $(cat /tmp/sim2.log)"
"$LAUNCH" -c "$S/qemu_system.usc" >>/tmp/launch.out 2>&1 &
L=$!
wait_value drv.status "[0,0]"
cansend vcan0 081#1000 || fail cansend
wait_value drv.status "[2,0]"
cansend vcan0 081#0000 || fail cansend
wait_value drv.status "[0,0]"
# the controller's error frames (CAN_ERR_FLAG 0x20000000 in an 8-digit id):
# bus-off faults every joint until the restart
cansend vcan0 20000040#0000000000000000 || fail "cansend bus-off"
wait_value drv.status "[2,2]"
cansend vcan0 20000100#0000000000000000 || fail "cansend restarted"
wait_value drv.status "[0,0]"
ip link set down vcan0
wait_value drv.status "[2,2]"
ip link set up vcan0
wait_value drv.status "[0,0]"
kill -TERM "$L"
wait "$L" || fail "ubx-launch exited $? on SIGTERM"
kill -TERM "$SIM"
wait "$SIM"

# 6. examples/robot-can as it is, on a vcan named can0 with six nodes
ip link add dev can0 type vcan && ip link set up can0 || fail "cannot create can0"
start_sim /tmp/sim6.log can0 1 2 3 4 5 6
"$LAUNCH" -c "$E/system.usc,$E/deploy.usc" >/tmp/launch.out 2>&1 &
L=$!
wait_value drv.status "[0,0,0,0,0,0]"
# no command on its queue: the watchdog holds every joint at zero velocity
[ "$(latest drv.msr_jntvel)" = "[0,0,0,0,0,0]" ] || fail "example: msr_jntvel $(latest drv.msr_jntvel)"
kill -TERM "$L"
wait "$L" || fail "example: ubx-launch exited $? on SIGTERM"
kill -TERM "$SIM"
wait "$SIM"
[ "$(grep -c stopped /tmp/sim6.log)" -eq 6 ] || fail "example: not every node got NMT stop: $(cat /tmp/sim6.log)"

# 7. a missing and a down interface: a clear error, exit 1, nothing started
for case in "can7:config interface: no network interface 'can7'" \
            "vcan_down:config interface: 'vcan_down' is down (ip link set up vcan_down)"; do
  ifname="${case%%:*}"
  want="${case#*:}"
  sed "s/\"vcan0\"/\"$ifname\"/" "$S/qemu_system.usc" >/tmp/bad.usc
  "$LAUNCH" -c /tmp/bad.usc >/tmp/bad.out 2>&1
  rc=$?
  [ "$rc" -eq 1 ] || fail "interface $ifname: ubx-launch exited $rc, expected 1: $(cat /tmp/bad.out)"
  grep -qF "block 'drv' (ubx/robot_can): init failed: $want" /tmp/bad.out ||
    fail "interface $ifname: expected \"$want\" for block drv: $(cat /tmp/bad.out)"
  ls /dev/mqueue | grep -q . && fail "interface $ifname: queues left behind: $(ls /dev/mqueue)"
done
echo "robot_can qemu: ok"
exit 0
