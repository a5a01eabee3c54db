#!/usr/bin/env bash
# make demo: runs the PID example headless for a few seconds (ubx-launch with
# its deploy-time ptrig) and shows what it does, read from the outside through
# the mqueues the example exports (ubx-mq), as a user would watch a robot PC;
# then the robot example (a simulated 6-DOF arm, its kinematics and a
# cartesian trajectory through waypoints) and where its end effector goes.
#   demo.sh BUILD_DIR [SECONDS]
set -euo pipefail
build="$1" seconds="${2:-3}"
cd "$(dirname "$0")/.."
export UBX_MODULES="$build/lib/ubx/modules"

# ubx-mq finds the queues through the mqueue file system: on a fresh
# machine it is not mounted yet (root mounts it, as a robot PC's set-up would).
if ! grep -q " /dev/mqueue mqueue " /proc/mounts; then
  if [ "$(id -u)" -eq 0 ] && mkdir -p /dev/mqueue && mount -t mqueue none /dev/mqueue; then
    echo "demo: mounted the mqueue file system at /dev/mqueue (ubx-mq reads the queues there)"
  else
    echo "demo: the mqueue file system is not mounted; ubx-mq needs it: mount -t mqueue none /dev/mqueue" >&2
    exit 1
  fi
fi

echo "demo: ubx-launch -t $seconds -c examples/flat/pid/system.usc,examples/flat/pid/deploy.usc"
"$build/bin/ubx-launch" -t "$seconds" -c examples/flat/pid/system.usc,examples/flat/pid/deploy.usc &
pid=$!
trap 'kill "$pid" 2>/dev/null || true' EXIT

# wait (bounded) until the exported queues exist, then sample them
for _ in $(seq 50); do
  "$build/bin/ubx-mq" list 2>/dev/null | grep -q "plant.out" && break
  sleep 0.1
done
# A queue holds the oldest samples its reader has not taken (a full queue
# drops new ones), so each sample drains a queue and shows the newest value.
newest() { timeout 1 "$build/bin/ubx-mq" read "$1" -n 10 2>/dev/null | tail -n 1; }
for _ in 1 2 3 4 5; do
  sp=$(newest setpoint.out) y=$(newest plant.out) u=$(newest actuator.out)
  printf 'demo: setpoint %-22s plant output %-22s actuator %s\n' "$sp" "$y" "$u"
  sleep 0.4
done
wait "$pid"
trap - EXIT
echo "demo: stopped cleanly (exit 0)"

# The robot: model paths are relative to the example's folder.
echo "demo: (cd examples/robot; ubx-launch -t 4 -c robot_cart.usc,deploy.usc)"
(cd examples/robot && exec "$build/bin/ubx-launch" -t 4 -c robot_cart.usc,deploy.usc) &
pid=$!
trap 'kill "$pid" 2>/dev/null || true' EXIT
for _ in $(seq 50); do
  "$build/bin/ubx-mq" list 2>/dev/null | grep -q "msr_ee_pose" && break
  sleep 0.1
done
for _ in 1 2 3 4 5 6; do
  pose=$(timeout 1 "$build/bin/ubx-mq" read basic/kin.msr_ee_pose -n 100 2>/dev/null | tail -n 1)
  echo "$pose" | tr -d '[]' | awk -F, '{ printf "demo: end effector at x %.3f y %.3f z %.3f m\n", $1, $2, $3 }'
  sleep 0.5
done
wait "$pid"
trap - EXIT
echo "demo: the arm stopped cleanly (exit 0)"
