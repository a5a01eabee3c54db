# qemu_guest.sh: the guest side of the robot_can qemu test (busybox sh, as root, run by qemu-run.sh).
# usage: sh qemu_guest.sh BUILD_DIR SOURCE_DIR
# Exits 0 when every check passed; the first failing check prints FAIL and exits 1.
B="$1"
S="$2"
LAUNCH="$B/bin/ubx-launch"
MQ="$B/bin/ubx-mq"
T="$B/tests"

fail() {
  echo "FAIL: $*"
  for f in /tmp/sim.log /tmp/launch.out; do [ -f "$f" ] && { echo "--- $f"; cat "$f"; }; done
  exit 1
}

# The newest value of a one-message queue: the second of two reads (the first
# may have waited in the queue since it emptied last).
latest() {
  timeout 5 "$MQ" read "$1" -n 2 | tail -n 1
}

# Waits (at most ~5 s) until queue $1 shows the value $2.
wait_value() {
  i=0
  while [ "$i" -lt 50 ]; do
    [ "$(latest "$1")" = "$2" ] && return 0
    sleep 0.1
    i=$((i + 1))
  done
  fail "$1 is $(latest "$1"), expected $2"
}

uptime_s() { cut -d' ' -f1 /proc/uptime; }

ip link add dev vcan0 type vcan && ip link set up vcan0 || fail "cannot create vcan0"
ip link add dev vcan_down type vcan || fail "cannot create vcan_down"

# 1. config and interface errors, with a real SocketCAN
"$T/test_robot_can" || fail "test_robot_can"

# 2. the step path against the motor controllers
"$T/joint_sim" vcan0 1 2 >/tmp/sim.log 2>&1 &
SIM=$!
"$T/test_robot_can_steppath" vcan0 || fail "test_robot_can_steppath"
grep -q "node 1 stopped" /tmp/sim.log || fail "the driver's stop sent no NMT stop"

# 3. a launched system: positions follow the commanded velocity
"$LAUNCH" -c "$S/qemu_system.usc" >/tmp/launch.out 2>&1 &
L=$!
wait_value drv.status "[0,0]"
[ "$(latest drv.msr_jntvel)" = "[0.5,-1]" ] || fail "msr_jntvel $(latest drv.msr_jntvel), expected [0.5,-1]"
p1="$(latest drv.msr_jntpos)"
t1="$(uptime_s)"
sleep 1
p2="$(latest drv.msr_jntpos)"
t2="$(uptime_s)"
echo "positions: $p1 at $t1 s, $p2 at $t2 s"
echo "$p1 $p2 $t1 $t2" | tr -d '[]' | tr ',' ' ' | awk '{
  d0 = $3 - $1; d1 = $4 - $2; dt = $6 - $5
  # both joints integrate over the same interval: their ratio is the
  # commands ratio (-1.0 / 0.5) up to a count; the rate is loosely 0.5 rad/s
  if (!(d0 > 0 && d1 < 0 && d1 / d0 > -2.1 && d1 / d0 < -1.9 && d0 / dt > 0.25 && d0 / dt < 1.0)) exit 1
}' || fail "positions do not follow the commanded velocity [0.5,-1]: $p1 -> $p2 in $t1..$t2 s"

# 4. the simulator stops answering: stale, and zero velocity commanded
kill -TERM "$SIM"
wait "$SIM"
wait_value drv.status "[1,1]"
candump -n 4 -T 1000 vcan0,201:7FF,202:7FF >/tmp/rpdo.log || fail "candump"
[ "$(grep -c '\[4\]  00 00 00 00' /tmp/rpdo.log)" -eq 4 ] || fail "stale joints not commanded zero: $(cat /tmp/rpdo.log)"

# 5. back, then a fault by EMCY on node 1 and its reset
"$T/joint_sim" vcan0 1 2 >>/tmp/sim.log 2>&1 &
SIM=$!
kill -TERM "$L"
wait "$L" || fail "ubx-launch exited $? on SIGTERM"
grep -q "node 2 stopped" /tmp/sim.log || fail "no NMT stop on shutdown"
"$LAUNCH" -c "$S/qemu_system.usc" >>/tmp/launch.out 2>&1 &
L=$!
wait_value drv.status "[0,0]"
cansend vcan0 081#1000 || fail cansend
wait_value drv.status "[2,0]"
cansend vcan0 081#0000 || fail cansend
wait_value drv.status "[0,0]"
kill -TERM "$L"
wait "$L" || fail "ubx-launch exited $? on SIGTERM"
kill -TERM "$SIM"
wait "$SIM"

# 6. a missing and a down interface: a clear error, exit 1, nothing started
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
