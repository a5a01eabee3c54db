#!/usr/bin/env bash
# test_deb.sh: `make package`'s Debian packages (CPack, built here into a
# temporary folder) installed into a clean root made of the packages' files
# and the system libraries their programs link, nothing else: the Depends
# of the runtime package name the package of every library its ELF files
# need (no hidden dependency), the -dev package has the headers, ubx.pc and
# the CMake package, and the robot example of /usr/share/doc/ubx/examples
# runs in that root (no file of the build tree or the checkout exists there).
. "$(dirname "$0")/lib.sh"
cpack --config "$UBX_BUILD/CPackConfig.cmake" -B "$TMP/pkgs" >"$TMP/cpack.log" 2>&1 || fail "cpack: $(cat "$TMP/cpack.log")"
deb="$(ls "$TMP"/pkgs/ubx_*.deb)" && dev="$(ls "$TMP"/pkgs/ubx-dev_*.deb)" || fail "cpack made no ubx and ubx-dev packages: $(ls "$TMP/pkgs")"
depends="$(dpkg-deb -f "$deb" Depends)"
[ "$(dpkg-deb -f "$dev" Depends)" = "ubx (= $(dpkg-deb -f "$deb" Version))" ] || fail "ubx-dev Depends: $(dpkg-deb -f "$dev" Depends)"
# the listings are read whole first: grep -q ending a pipe early would make
# dpkg-deb die of SIGPIPE, which pipefail reports as a missing file
dpkg-deb -c "$dev" | awk '{print $6}' >"$TMP/dev.list"
dpkg-deb -c "$deb" | awk '{print $6}' >"$TMP/deb.list"
for f in ./usr/include/ubx/ubx.h ./usr/include/ubx/block.h ./usr/lib/libubx.so ./usr/lib/pkgconfig/ubx.pc ./usr/lib/cmake/ubx/ubxConfig.cmake; do
  grep -qx "$f" "$TMP/dev.list" || fail "ubx-dev has no $f"
done
for f in ./usr/bin/ubx-launch ./usr/bin/ubx-mq ./usr/bin/ubx-log ./usr/bin/ubx-modinfo ./usr/bin/ubx-genblock ./usr/lib/libubx.so.0 \
  ./usr/lib/ubx/modules/robot_sim.so ./usr/share/ubx/lua/ubx/launcher.lua ./usr/lib/systemd/system/ubx@.service \
  ./usr/share/doc/ubx/examples/robot/robot_cart.usc ./usr/share/ubx/catalog.json; do
  grep -qx "$f" "$TMP/deb.list" || fail "ubx has no $f"
done

root="$TMP/root"
dpkg-deb -x "$deb" "$root"
# The libraries the ELF files need, from the host, each from a package that
# the Depends name (libubx.so.0 is the package's own).
put() { mkdir -p "$root$(dirname "$1")" && cp -L "$1" "$root$1"; }
while IFS= read -r -d '' elf; do
  [ "$(head -c 4 "$elf" | od -An -c | tr -d ' ')" = "177ELF" ] || continue
  for lib in $(readelf -d "$elf" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    [ "$lib" = libubx.so.0 ] && continue
    path="$(ldd "$elf" | awk -v l="$lib" '$1 == l {print $3}')"
    [ -n "$path" ] || fail "$elf needs $lib, which the host does not have"
    pkg="$(dpkg -S "$(readlink -f "$path")" 2>/dev/null | head -n1 | cut -d: -f1)" || true
    [ -n "$pkg" ] || pkg="$(dpkg -S "$path" 2>/dev/null | head -n1 | cut -d: -f1)"
    case ", $depends" in *", $pkg "* | *"| $pkg "* | *", $pkg" | *"| $pkg") ;;
      *) fail "${elf#"$root"} needs $lib of package '$pkg', not in Depends: $depends" ;; esac
  done
  ldd "$elf" | awk '/=> \// {print $3} /^[[:space:]]*\/[^ ]*ld-linux/ {print $1}' | while read -r lib; do
    [ -e "$root$lib" ] || put "$lib"
  done
done < <(find "$root" -type f -print0)
echo "ok   Depends: $depends"

# The root as a process sees it: its own /proc (ubx-launch finds itself
# through /proc/self/exe), /dev/mqueue, /dev/shm, /dev/null, /tmp.
mkdir -p "$root"/{proc,dev/mqueue,dev/shm,tmp}
trap 'umount "$root/proc" "$root/dev/mqueue" "$root/dev/shm" "$root/dev/null" 2>/dev/null; rm -rf --one-file-system "$TMP"' EXIT
: >"$root/dev/null"
mount -t proc proc "$root/proc"
mount -t mqueue none "$root/dev/mqueue"
mount -t tmpfs none "$root/dev/shm"
mount --bind /dev/null "$root/dev/null"
hide_trees
# A command run with the root as / (a prefix, not a function: robot_moves
# runs it under timeout).
in_root=(env -i PATH=/usr/bin unshare --root="$root" --wd=/usr/share/doc/ubx/examples/robot)
out="$("${in_root[@]}" ubx-launch -version 2>&1)" || fail "ubx-launch does not run in the root: $out"
out="$("${in_root[@]}" ubx-modinfo -json robot_sim 2>&1)" && [[ "$out" == *'"type": "ubx/robot_sim"'* ]] || fail "ubx-modinfo robot_sim in the root: $out"
robot_moves "${in_root[@]}"
echo "ok   the robot example ran in a root of the package and its Depends"
