#!/usr/bin/env bash
# test_install.sh: cmake --install into a temporary prefix, moved elsewhere
# and run with the checkout and the build tree hidden: ubx-launch finds its
# Lua code, FFI header and modules relative to itself, libubx has its soname,
# UBX_MODULES still adds a directory, the tools run, and the robot example
# from share/doc/ubx/examples moves its end effector.
. "$(dirname "$0")/lib.sh"
install_to "$TMP/prefix"

# Everything the build tree holds that an install must not need.
hide_trees
export PATH="$P/bin:$PATH"
unset UBX_MODULES UBX_LUA_DIR UBX_CDEF

[ "$(readelf -d "$P/lib/libubx.so.0" | sed -n 's/.*soname: \[\(.*\)\]/\1/p')" = libubx.so.0 ] || fail "libubx.so.0 has no soname libubx.so.0"
[ "$(readlink "$P/lib/libubx.so")" = libubx.so.0 ] || fail "libubx.so does not link to libubx.so.0"
out="$(ubx-launch -version)" || fail "ubx-launch -version: $out"
ubx-modinfo -json random >"$TMP/random.json" || fail "ubx-modinfo -json random"
grep -q '"ubx/random"' "$TMP/random.json" || fail "ubx-modinfo: no ubx/random"
[ -s "$P/share/ubx/catalog.json" ] || fail "no catalog in share/ubx"

cd "$P/share/doc/ubx/examples/robot"
robot_moves env
ubx-launch -validate -c ../flat/pid/system.usc,../flat/pid/deploy.usc >/dev/null || fail "-validate pid"

# UBX_MODULES adds a directory in front: a copy of a module found there
# first, the installed ones still found.
mkdir -p "$TMP/extra" && cp "$P/lib/ubx/modules/random.so" "$TMP/extra/random.so"
UBX_MODULES="$TMP/extra" ubx-modinfo -json random >/dev/null || fail "UBX_MODULES: random"
UBX_MODULES="$TMP/extra" ubx-modinfo -json pid >/dev/null || fail "UBX_MODULES: the installed pid"
# A missing module names where it looked: the install's, not the build's.
printf 'return bd.system { imports = { "nosuchmod" } }\n' >"$TMP/nosuch.usc"
err="$(ubx-launch -validate -c "$TMP/nosuch.usc" 2>&1)" && fail "nosuchmod accepted"
case "$err" in *"$P/lib/ubx/modules"*) ;; *) fail "the module error does not name $P/lib/ubx/modules: $err" ;; esac
echo "install ok ($P)"
