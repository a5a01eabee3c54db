#!/usr/bin/env bash
# qemu-run.sh: runs a shell script as root in a throw-away qemu guest booted from the
# installed Debian kernel, with the host files and kernel modules it needs; the
# guest's verdict is this script's exit status (docs/robot-can.md, "The qemu harness").
#
# usage: qemu-run.sh [-f PATH]... [-m MODULE]... [-t SECONDS] [-a auto|kvm|tcg]
#                    [-k VMLINUZ] -- SCRIPT [ARG...]
#   -f PATH    put PATH (a file, or a directory with everything under it,
#              links followed) into the guest at the same absolute path
#              (anywhere but /proc, /sys, /dev); every ELF file among them
#              brings the shared libraries ldd names (with the dynamic loader)
#   -m MODULE  load the kernel module (modprobe's name: vcan, can_raw) and
#              what it depends on, from /lib/modules/<kernel version>
#   -t SECONDS hard limit for the whole boot and run (default 60)
#   -a ACCEL   auto (default, or $UBX_QEMU_ACCEL): KVM when /dev/kvm is usable
#              and the guest reaches its init within 6 s, else TCG (a failed
#              KVM is remembered until the host reboots: see kvm_failed)
#   -k FILE    kernel image (default: the newest /boot/vmlinuz-* that has a
#              /lib/modules/<version>)
# SCRIPT runs under busybox sh in the guest (/bin holds busybox's applets;
# /proc, /sys, /dev, /dev/shm and /dev/mqueue are mounted, /tmp is a writable
# directory of the guest's root, which is in RAM already; lo is up);
# its output goes to the serial console, which this script prints. When it
# exits, the guest's init prints "qemu-run: result N" and powers off; this
# script exits N. Without that line (a hang past -t, a kernel panic) it
# exits 124 with the console shown: the verdict only ever comes from the guest.
set -euo pipefail

files=()
modules=()
limit=60
accel="${UBX_QEMU_ACCEL:-auto}"
kernel=""
while [ $# -gt 0 ]; do
  case "$1" in
    -f) files+=("$2"); shift 2 ;;
    -m) modules+=("$2"); shift 2 ;;
    -t) limit="$2"; shift 2 ;;
    -a) accel="$2"; shift 2 ;;
    -k) kernel="$2"; shift 2 ;;
    --) shift; break ;;
    *) echo "qemu-run: unknown option $1 (usage: see the head of $0)" >&2; exit 2 ;;
  esac
done
[ $# -ge 1 ] || { echo "qemu-run: no guest script given" >&2; exit 2; }
script="$1"
shift

die() { echo "qemu-run: $*" >&2; exit 2; }
command -v qemu-system-x86_64 >/dev/null || die "qemu-system-x86_64 not found (make setup installs qemu-system-x86)"
busybox=/bin/busybox
[ -x "$busybox" ] && "$busybox" --list | grep -qx ip || die "no busybox with ip at $busybox (make setup installs busybox-static)"
if [ -z "$kernel" ]; then
  for k in $(ls -1v /boot/vmlinuz-* 2>/dev/null | tac); do
    if [ -d "/lib/modules/${k#/boot/vmlinuz-}" ]; then kernel="$k"; break; fi
  done
fi
[ -n "$kernel" ] && [ -r "$kernel" ] || die "no kernel image with modules in /boot (make setup installs linux-image-amd64)"
kver="${kernel#/boot/vmlinuz-}"

work="$(mktemp -d /tmp/qemu-run.XXXXXX)"
qemu_pid=""
cleanup() {
  if [ -n "$qemu_pid" ]; then kill "$qemu_pid" 2>/dev/null || true; wait "$qemu_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
root="$work/root"
mkdir -p "$root"/{bin,dev,proc,sys,tmp,etc,lib/modules}

# Copies host file $1 to the same path in the guest (the content, not a
# symbolic link: /lib and /lib64 are links on a merged-/usr host).
put() {
  local dst="$root$1"
  [ -e "$dst" ] && return 0
  mkdir -p "$(dirname "$dst")"
  cp -L "$1" "$dst"
}

# A file and, for an ELF object, the libraries it links.
put_with_libs() {
  put "$1"
  if [ "$(head -c 4 "$1" | od -An -c | tr -d ' ')" = "177ELF" ]; then
    ldd "$1" 2>/dev/null | awk '/=> \//{print $3} /^[[:space:]]*\/[^ ]*ld-linux/{print $1}' |
      while read -r lib; do put "$lib"; done
  fi
}

cp "$busybox" "$root/bin/busybox"
for f in "${files[@]}"; do
  [ -e "$f" ] || die "-f $f: no such file or directory"
  case "$f" in /*) ;; *) die "-f $f: give an absolute path (it is the path in the guest too)" ;; esac
  # The guest mounts its own file systems on these: files put there would be
  # hidden. Anywhere else (a checkout under /tmp too) is the guest's root.
  case "$f" in /proc/* | /sys/* | /dev/*) die "-f $f: under /proc, /sys or /dev, which the guest mounts over" ;; esac
  if [ -d "$f" ]; then
    # -L: a linked directory (the build tree's share/ubx/lua) brings its files
    while IFS= read -r -d '' x; do put_with_libs "$x"; done < <(find -L "$f" -type f -print0)
  else
    put_with_libs "$f"
  fi
done

# Modules in dependency order, as modprobe would insert them.
: >"$root/etc/modules"
for m in "${modules[@]}"; do
  modprobe --show-depends -S "$kver" "$m" >"$work/deps" 2>&1 || die "module $m for kernel $kver: $(cat "$work/deps")"
  while read -r cmd ko _; do
    [ "$cmd" = insmod ] || continue
    name="$(basename "$ko")"
    if [ ! -e "$root/lib/modules/$name" ]; then
      cp "$ko" "$root/lib/modules/$name"
      echo "$name" >>"$root/etc/modules"
    fi
  done <"$work/deps"
done

cp "$script" "$root/job.sh"
{
  printf '%q ' "$@"
  echo
} >"$root/job.args"
cat >"$root/init" <<'EOF'
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin:/sbin:/usr/bin:/usr/sbin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mkdir -p /dev/shm /dev/mqueue
mount -t tmpfs shm /dev/shm
mount -t mqueue mqueue /dev/mqueue
chmod 1777 /tmp
echo "qemu-run: init"
while read -r ko; do insmod "/lib/modules/$ko" || echo "qemu-run: insmod $ko failed"; done </etc/modules
ip link set up lo
cd /
eval "sh /job.sh $(cat /job.args)"
echo "qemu-run: result $?"
poweroff -f
EOF
chmod +x "$root/init"
(cd "$root" && find . -print0 | cpio --null -o -H newc --quiet) >"$work/initrd"

# Boots the guest with accelerator $1; waits at most $2 s for the init
# marker (0: no such wait) and the whole limit for the result. Returns 0
# with the result read, 1 when the init marker did not come in time.
boot() {
  local acc="$1" probe="$2" log="$work/console" i
  local -a accel_args=(-accel tcg)
  [ "$acc" = kvm ] && accel_args=(-enable-kvm -cpu host)
  : >"$log"
  # no_timer_check: on a loaded host TCG runs the guest so slowly that the
  # kernel's IO-APIC timer check fails and panics ("IO-APIC + timer doesn't
  # work!"); the emulated timer works, only the check's timing does not.
  # tsc=reliable: for the same reason the clocksource watchdog may mark the
  # TSC unstable mid-run and switch to a clocksource the vDSO cannot read;
  # clock_gettime then becomes a system call, which the step-path test's
  # seccomp filter traps (syscall 228, seen beside stress-ng).
  qemu-system-x86_64 "${accel_args[@]}" -m 512M -smp 1 -nographic -no-reboot -net none \
    -kernel "$kernel" -initrd "$work/initrd" \
    -append "console=ttyS0 panic=-1 quiet loglevel=3 mitigations=off no_timer_check tsc=reliable rdinit=/init" </dev/null >"$log" 2>&1 &
  qemu_pid=$!
  for ((i = 0; i < limit * 10; i++)); do
    if ! kill -0 "$qemu_pid" 2>/dev/null; then break; fi
    if [ "$probe" -gt 0 ] && [ "$i" -ge $((probe * 10)) ] && ! grep -qa "qemu-run: init" "$log"; then
      kill "$qemu_pid" 2>/dev/null || true
      wait "$qemu_pid" 2>/dev/null || true
      qemu_pid=""
      return 1
    fi
    grep -qa "qemu-run: result" "$log" && sleep 0.5 && break
    sleep 0.1
  done
  if kill -0 "$qemu_pid" 2>/dev/null; then kill "$qemu_pid" 2>/dev/null || true; fi
  wait "$qemu_pid" 2>/dev/null || true
  qemu_pid=""
  return 0
}

# A KVM that failed once stays failed until the host reboots (nested
# virtualisation is the host's property): remembered per boot and kernel,
# so only the first run of a boot pays the probe.
kvm_failed="${TMPDIR:-/tmp}/qemu-run-kvm-failed-$(cat /proc/sys/kernel/random/boot_id 2>/dev/null)-$kver"
case "$accel" in
  auto)
    if [ -r /dev/kvm ] && [ -w /dev/kvm ] && [ ! -e "$kvm_failed" ] && boot kvm 6; then
      used=kvm
    else
      if [ -e "$kvm_failed" ]; then
        echo "qemu-run: KVM failed earlier in this host boot ($kvm_failed); using TCG" >&2
      elif [ -w /dev/kvm ]; then
        echo "qemu-run: KVM did not bring the guest to its init in 6 s; using TCG (remembered in $kvm_failed)" >&2
        : >"$kvm_failed"
      fi
      boot tcg 0
      used=tcg
    fi ;;
  kvm) boot kvm 0; used=kvm ;;
  tcg) boot tcg 0; used=tcg ;;
  *) die "-a $accel: expected auto, kvm or tcg" ;;
esac

# The console without the firmware's screen-control sequences.
sed -e 's/\x1b\[[0-9;?]*[a-zA-Z]//g' -e 's/\x1bc//g' "$work/console" | tr -d '\r'
result="$(grep -a -o 'qemu-run: result [0-9]*' "$work/console" | tail -n1 | awk '{print $3}' || true)"
if [ -z "$result" ]; then
  echo "qemu-run: no result from the guest ($used, kernel $kver, limit ${limit} s)" >&2
  exit 124
fi
echo "qemu-run: guest ($used, kernel $kver) exited $result" >&2
exit "$result"
