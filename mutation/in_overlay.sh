#!/usr/bin/env bash
# in_overlay.sh ROOT LOWER SCRATCH COMMAND...: runs COMMAND in a mount namespace of
# its own where ROOT is an overlay: LOWER (a snapshot of the work tree and
# its build folder) over ROOT itself, with the writable layer on a tmpfs.
# A mutant written there, the objects its build makes and whatever its
# tests write vanish with the namespace; nothing outside sees them.
# runtime_mutants.py starts it under runtime/tests/isolated.sh (its own PID,
# IPC and mount namespaces, a fresh /dev/shm and /dev/mqueue).
# SCRATCH: an empty folder for the tmpfs (runtime_mutants.py makes it and
# removes it after, also when the namespace was killed).
set -euo pipefail
root=$1 lower=$2 scratch=$3
shift 3
mount -t tmpfs -o size=2g tmpfs "$scratch"
mkdir "$scratch/upper" "$scratch/work"
mount -t overlay overlay -o "lowerdir=$lower:$root,upperdir=$scratch/upper,workdir=$scratch/work" "$root"
cd "$root"
status=0
"$@" || status=$?
cd /
umount -l "$root" "$scratch" 2>/dev/null || true
exit $status
