#!/usr/bin/env bash
# test_out_of_tree.sh: the example block examples/out-of-tree-block built
# against a temporary install, once with find_package(ubx) (CMake) and once
# with pkg-config (its Makefile), outside the checkout and with the checkout
# and the build tree hidden; each loaded by the installed ubx-launch through
# UBX_MODULES (0.75 through the dead band of 0.5 reads back as 0.25) and
# listed by the installed ubx-modinfo -json.
. "$(dirname "$0")/lib.sh"
install_to "$TMP/prefix"
cp -r "$UBX_ROOT/examples/out-of-tree-block" "$TMP/src"
hide_trees
export PATH="$P/bin:$PATH"
unset UBX_MODULES UBX_LUA_DIR UBX_CDEF

# runs_in DIR: the example system with the module of DIR, read back.
runs_in() {
  local dir="$1" out
  UBX_MODULES="$dir" ubx-modinfo -json stdtypes deadband >"$TMP/catalog.json" || fail "ubx-modinfo -json deadband ($dir)"
  grep -q '"type": "ext/deadband"' "$TMP/catalog.json" || fail "ubx-modinfo: no ext/deadband: $(cat "$TMP/catalog.json")"
  (cd "$TMP/src" && UBX_MODULES="$dir" exec ubx-launch -c system.usc,deploy.usc -t 10) >"$TMP/run.out" 2>"$TMP/run.err" &
  local bg=$! i
  for i in $(seq 100); do
    ubx-mq list 2>/dev/null | grep -q "db.out" && break
    kill -0 "$bg" 2>/dev/null || fail "ubx-launch exited: $(cat "$TMP/run.err")"
    sleep 0.05
  done
  out="$(timeout 5 ubx-mq read db.out -n 3 | tail -n 1)" || fail "ubx-mq read db.out: $(cat "$TMP/run.err")"
  kill -TERM "$bg"
  wait "$bg" || fail "ubx-launch: exit $? after SIGTERM: $(cat "$TMP/run.err")"
  [ "$out" = 0.25 ] || fail "db.out is '$out', expected 0.25"
  echo "ok   $dir: ext/deadband listed, db.out = $out"
}

# find_package(ubx) with the install on CMAKE_PREFIX_PATH.
cmake -S "$TMP/src" -B "$TMP/cmake-build" -DCMAKE_PREFIX_PATH="$P" >"$TMP/cmake.log" 2>&1 || fail "cmake: $(cat "$TMP/cmake.log")"
cmake --build "$TMP/cmake-build" >>"$TMP/cmake.log" 2>&1 || fail "cmake --build: $(cat "$TMP/cmake.log")"
runs_in "$TMP/cmake-build/modules"

# pkg-config with the install's ubx.pc.
[ "$(PKG_CONFIG_PATH="$P/lib/pkgconfig" pkg-config --modversion ubx)" = "$(ubx-launch -version | awk '{print $2}')" ] ||
  fail "ubx.pc's version is not ubx-launch's"
cp -r "$TMP/src" "$TMP/make-build"
PKG_CONFIG_PATH="$P/lib/pkgconfig" make -C "$TMP/make-build" >"$TMP/make.log" 2>&1 || fail "make: $(cat "$TMP/make.log")"
runs_in "$TMP/make-build"
