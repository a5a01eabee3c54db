#!/usr/bin/env bash
# run-watching.sh BIN DIR SECONDS MQ_ID FILES: runs `ubx-launch -c FILES -t
# SECONDS` with DIR as working directory and reads the message queue MQ_ID
# with ubx-mq while it runs, as a user watching a robot PC would. Prints
# `first JSON` (the first sample the system wrote), `last JSON` (one of the
# last ones) and `status N` (the launcher's exit status). Meant to run in
# runtime/tests/isolated.sh (its own /dev/mqueue, nothing left behind).
set -u
bin=$1 dir=$2 seconds=$3 mq=$4 files=$5
cd "$dir" || exit 2
"$bin/ubx-launch" -c "$files" -t "$seconds" >launch.out 2>launch.err &
pid=$!
# The queue exists once the system has started (or the launcher ended without it).
until "$bin/ubx-mq" list 2>/dev/null | grep -qF "$mq"; do
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.02
done
# A queue holds the oldest samples not read yet (a full one drops new ones): one read takes the first written.
# The limits are upper bounds for a loaded machine (a read returns as soon as it has its samples).
first=$(timeout 10 "$bin/ubx-mq" read "$mq" -n 1 2>/dev/null)
last=
while kill -0 "$pid" 2>/dev/null; do
  # Draining more than the queue holds ends on the newest samples.
  s=$(timeout 2 "$bin/ubx-mq" read "$mq" -n 40 2>/dev/null | tail -n 1)
  [ -n "$s" ] && last=$s
done
wait "$pid"
status=$?
echo "first $first"
echo "last $last"
echo "status $status"
[ "$status" -eq 0 ] || cat launch.err >&2
