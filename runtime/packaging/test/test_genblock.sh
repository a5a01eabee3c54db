#!/usr/bin/env bash
# test_genblock.sh: ubx-genblock's output for two specifications (a command
# line; the microblx-style model runtime/tools/ubx-genblock/models/
# rate_limiter.lua) built against a temporary install with the checkout and
# the build tree hidden, as generated: each builds, passes its own test and
# runs in the installed ubx-launch (-validate, then -t 1). Bad input is
# refused with the cause and writes nothing.
. "$(dirname "$0")/lib.sh"
install_to "$TMP/prefix"
cp "$UBX_ROOT/runtime/tools/ubx-genblock/models/rate_limiter.lua" "$TMP/"
hide_trees
export PATH="$P/bin:$PATH"
unset UBX_MODULES UBX_LUA_DIR UBX_CDEF

# builds DIR NAME: configure, build and test the generated folder, then run
# its usc with the module.
builds() {
  local dir="$1" name="$2"
  cmake -S "$dir" -B "$dir/build" -DCMAKE_PREFIX_PATH="$P" >"$TMP/$name.cmake.log" 2>&1 || fail "cmake $name: $(cat "$TMP/$name.cmake.log")"
  cmake --build "$dir/build" >>"$TMP/$name.cmake.log" 2>&1 || fail "build $name: $(cat "$TMP/$name.cmake.log")"
  (cd "$dir/build" && ctest -V) >"$TMP/$name.ctest.log" 2>&1 || fail "ctest $name: $(cat "$TMP/$name.ctest.log")"
  grep -q "ok test_$name" "$TMP/$name.ctest.log" || fail "test_$name did not run: $(cat "$TMP/$name.ctest.log")"
  (cd "$dir" && UBX_MODULES=build/modules ubx-launch -validate -c "$name.usc") >"$TMP/$name.run" 2>&1 || fail "-validate $name: $(cat "$TMP/$name.run")"
  (cd "$dir" && UBX_MODULES=build/modules ubx-launch -c "$name.usc" -t 1) >"$TMP/$name.run" 2>&1 || fail "-t 1 $name: $(cat "$TMP/$name.run")"
  UBX_MODULES="$dir/build/modules" ubx-modinfo -json stdtypes "$name" >"$TMP/$name.json" || fail "ubx-modinfo $name"
  echo "ok   $name: built, tested, launched"
}

# 1: the command line
ubx-genblock mygain --ports "x:in:double:3,y:out:double:3,z:inout:int32_t" \
  --configs "gain:double:3,label:char,enabled:bool" -d "$TMP/mygain" >"$TMP/gen1.log" 2>&1 || fail "ubx-genblock mygain: $(cat "$TMP/gen1.log")"
for f in mygain.c test_mygain.c CMakeLists.txt mygain.usc; do [ -s "$TMP/mygain/$f" ] || fail "no $f"; done
builds "$TMP/mygain" mygain
grep -q '"type": "ext/mygain"' "$TMP/mygain.json" || fail "ext/mygain not listed"

# 2: the model file (microblx's syntax)
(cd "$TMP" && ubx-genblock -m rate_limiter.lua) >"$TMP/gen2.log" 2>&1 || fail "ubx-genblock -m: $(cat "$TMP/gen2.log")"
builds "$TMP/rate_limiter" rate_limiter
grep -q '"name": "max_rate"' "$TMP/rate_limiter.json" || fail "rate_limiter's configs not listed"

# bad input: exit 1, the cause, nothing written
refused() {
  local want="$1" out
  shift
  out=$(cd "$TMP" && ubx-genblock "$@" -d "$TMP/bad" 2>&1) && fail "accepted: $*"
  [ $? -eq 1 ] || fail "exit status not 1: $*"
  case $out in *"$want"*) ;; *) fail "ubx-genblock $*: expected '$want', got: $out" ;; esac
  [ ! -e "$TMP/bad" ] || fail "wrote $TMP/bad for: $*"
}
refused "block name \"9x\": a C identifier expected" 9x
refused "direction \"sideways\" (expected in, out or inout)" b --ports "p:sideways:double"
refused "unknown type \"dobule\"" b --ports "p:in:dobule"
refused "p is declared twice" b --ports "p:in:double,p:out:double"
refused "a whole number 1..65536 expected" b --ports "p:in:double:0"
refused "unknown option --port" b --port "p:in:double"
printf 'return block { name = "m", ports = { { name = "p", in_type_name = "struct x" } } }\n' >"$TMP/bad1.lua"
refused 'bad1.lua: $.ports[0].type_name: unknown type "struct x"' -m bad1.lua
printf '{ "name": "m", "configurations": [ { "name": "c", "type_name": "double", "lenght": 2 } ] }\n' >"$TMP/bad2.json"
refused "bad2.json: \$.configurations[0].lenght: unknown key 'lenght'" -m bad2.json
printf 'return block { name = "m",\n oops = }\n' >"$TMP/bad3.lua"
refused "bad3.lua:2:" -m bad3.lua
# an existing folder is not overwritten without --force
out=$(ubx-genblock mygain -d "$TMP/mygain" 2>&1) && fail "overwrote $TMP/mygain"
case $out in *"give --force"*) ;; *) fail "existing folder: $out" ;; esac
echo "ok"
