#!/usr/bin/env bash
# isolated.sh: runs a test command in its own PID, IPC and mount namespaces
# with a fresh mqueue file system at /dev/mqueue and a fresh tmpfs at
# /dev/shm, so that the test needs nothing from the machine or from another
# test (nothing mounted before, no queue or log ring of an earlier run) and
# leaves nothing behind: when the command ends, the kernel ends every process
# it left, and the mounts go with the namespace.
#   isolated.sh COMMAND [ARG...]
# CTest runs every test that uses message queues or shared memory through
# it (UBX_ISOLATED in runtime/cmake/UbxModule.cmake); a test can also be run
# by hand this way. It needs root (CAP_SYS_ADMIN) and a kernel with
# namespaces and the mqueue file system: without them it fails naming what
# is missing (exit 1), never skips.
set -euo pipefail
[ $# -ge 1 ] || { echo "isolated.sh: no command given" >&2; exit 2; }

fail() {
  echo "FAIL: test set-up (runtime/tests/isolated.sh): $*" >&2
  exit 1
}

# UBX_ISOLATED_INSIDE marks only this script's own re-run inside the new
# namespaces; a call from inside another isolation (a test run under the
# mutation driver's) makes namespaces of its own again, nested.
# UBX_TEST_ISOLATED tells the test scripts (launcher/lib.sh) that they
# already run isolated.
if [ -z "${UBX_ISOLATED_INSIDE:-}" ]; then
  grep -qw mqueue /proc/filesystems ||
    fail "the kernel has no mqueue file system (CONFIG_POSIX_MQUEUE); the message-queue tests need it"
  command -v unshare >/dev/null || fail "unshare not found (make setup installs util-linux)"
  [ "$(id -u)" -eq 0 ] ||
    fail "needs root to mount /dev/mqueue and /dev/shm in private namespaces (running as uid $(id -u))"
  # --kill-child: when CTest ends unshare (a timeout), the namespace's init
  # and so every process of the test go with it.
  exec unshare --ipc --mount --pid --fork --kill-child --mount-proc --propagation private \
    env UBX_ISOLATED_INSIDE=1 UBX_TEST_ISOLATED=1 bash "$0" "$@"
fi
unset UBX_ISOLATED_INSIDE

# Inside the namespaces (PID 1 is this shell, which reaps what the test
# leaves): the mount points may not exist on a fresh machine.
mkdir -p /dev/mqueue /dev/shm || fail "cannot create /dev/mqueue or /dev/shm"
mount -t mqueue none /dev/mqueue || fail "cannot mount the mqueue file system at /dev/mqueue"
mount -t tmpfs -o mode=1777 none /dev/shm || fail "cannot mount a tmpfs at /dev/shm"
set +e
"$@"
rc=$?
exit "$rc"
