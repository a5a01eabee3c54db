#!/usr/bin/env bash
# file_paths.sh: an input file a config names (the kinematics' model) is
# taken from the folder of the usc file that set it (composition-rules
# 4.9): a subsystem with a relative model path, mounted from a system in
# another folder (by a relative bd.load and through UBX_USC_PATH) and
# launched from a third working directory, validates and runs; a model
# that is not there fails -validate at the line that set it.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
mkdir -p "$TMP/lib/arm/models" "$TMP/sys" "$TMP/run"
cp "$UBX_ROOT/examples/robot/models/planar3.urdf" "$TMP/lib/arm/models/"
cat >"$TMP/lib/arm/arm.usc" <<'USC'
-- a reusable arm: its model beside it
return bd.system {
  imports = { "stdtypes", "trig", "lfds_cyclic", "robot_sim", "kinematics" },
  blocks = { { name = "drv", type = "ubx/robot_sim" }, { name = "kin", type = "ubx/kinematics" },
             { name = "trig", type = "ubx/trig" } },
  configurations = {
    { name = "drv", config = { num_joints = 3, init_jntpos = { 0.3, 0.6, 0.4 } } },
    { name = "kin", config = {
        num_joints = 3,
        model = "models/planar3.urdf" } },
    { name = "trig", config = { chain0 = { { b = "#drv" }, { b = "#kin" } } } },
  },
  connections = {
    { src = "drv.msr_jntpos", tgt = "kin.msr_jntpos" },
    { src = "drv.msr_jntvel", tgt = "kin.msr_jntvel" },
    { src = "kin.cmd_jntvel", tgt = "drv.cmd_jntvel" },
  },
}
USC
cat >"$TMP/sys/system.usc" <<'USC'
return bd.system {
  subsystems = { near = bd.load("../lib/arm/arm.usc"), far = bd.load("arm/arm.usc") },
  blocks = { { name = "trig", type = "ubx/trig" } },
  imports = { "trig" },
  configurations = { { name = "trig", config = { chain0 = { { b = "#near/trig" }, { b = "#far/trig" } } } } },
}
USC
cd "$TMP/run"
export UBX_USC_PATH="$TMP/lib"
launch -validate -c ../sys/system.usc
expect_rc 0 "-validate from a third folder"
launch -flatten -c ../sys/system.usc
expect_rc 0 "-flatten"
# relative where the file was reached relatively, as reached through UBX_USC_PATH otherwise
case "$OUT" in *'"model":"../lib/arm/models/planar3.urdf"'*) ;; *) fail "near's model not resolved: $OUT" ;; esac
case "$OUT" in *"\"model\":\"$TMP/lib/arm/models/planar3.urdf\""*) ;; *) fail "far's model not resolved: $OUT" ;; esac
launch -t 1 -c ../sys/system.usc -a 'name=p1,type=ubx/ptrig,tgt=trig,config={period={sec=0,usec=10000}}'
expect_rc 0 "running from a third folder"
# the model read at init: each kinematics logged nothing against it
case "$ERR" in *"cannot open"*) fail "a model was not found: $ERR" ;; esac

# a model the subsystem's folder does not hold: -validate names the value's line
rm "$TMP/lib/arm/models/planar3.urdf"
launch -validate -c ../sys/system.usc
expect_rc 1 "-validate without the model"
first="$(printf '%s\n' "$ERR" | head -n1)"
# (far/kin comes first in the flat model's order)
[ "$first" = "$TMP/lib/arm/arm.usc:10: block 'far/kin' (ubx/kinematics): config 'model': cannot read file '$TMP/lib/arm/models/planar3.urdf'" ] ||
  fail "missing model reported as: $first"
case "$ERR" in *"../lib/arm/arm.usc:10: block 'near/kin' (ubx/kinematics): config 'model': cannot read file '../lib/arm/models/planar3.urdf'"*) ;;
  *) fail "near's missing model not reported: $ERR" ;; esac
echo "file paths: ok"
