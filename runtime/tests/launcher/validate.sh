#!/usr/bin/env bash
# validate.sh: -validate accepts the examples (with and without their
# deployment), starts nothing, and checks dynamic configs for real (blocks
# are created in preinit and configured, so chain1 exists only after
# num_chains = 2, and cconst's value must match its type_name).
set -euo pipefail
. "$(dirname "$0")/lib.sh"
for ex in pid random; do
  for files in "$EXAMPLES/$ex/system.usc" "$EXAMPLES/$ex/system.usc,$EXAMPLES/$ex/deploy.usc"; do
    launch -validate -c "$files"
    expect_rc 0 "-validate $files"
    [ "$OUT" = "$files: valid" ] || fail "-validate $files printed '$OUT'"
  done
done
# Nothing was initialised: ubx/mqueue creates its queue only in init.
if compgen -G "/dev/mqueue/ubx:*:plant.out" >/dev/null; then fail "-validate created a queue"; fi

cd "$TMP"
dyn() {
  cat >"$1.usc" <<USC
local bd = require("blockdiagram")
return bd.system {
  imports = { "stdtypes", "trig", "cconst", "random" },
  blocks = { { name = "trig", type = "ubx/trig" }, { name = "k", type = "ubx/cconst" },
             { name = "rnd", type = "ubx/random" } },
  configurations = {
    { name = "rnd", config = { min_max_config = { min = 1, max = 2 } } },
    { name = "k", config = $2 },
    { name = "trig", config = $3 },
  },
}
USC
}
dyn good '{ type_name = "double", data_len = 2, value = { 1.5, 2 } }' \
  '{ num_chains = 2, chain0 = { { b = "#k" } }, chain1 = { { b = "#rnd", every = 2, measure = 1 } } }'
launch -validate -c good.usc
expect_rc 0 "dynamic configs"

dyn nochain '{ type_name = "double", value = 1 }' '{ chain1 = { { b = "#k" } } }'
launch -validate -c nochain.usc
expect_rc 1 "chain1 without num_chains"
case "$ERR" in *chain1*) ;; *) fail "chain1 without num_chains: $ERR" ;; esac

dyn badvalue '{ type_name = "int", value = 1.5 }' '{ chain0 = { { b = "#k" } } }'
launch -validate -c badvalue.usc
expect_rc 1 "cconst int value 1.5"
case "$ERR" in *value*) ;; *) fail "cconst int value 1.5: $ERR" ;; esac

dyn toolong '{ type_name = "double", data_len = 1, value = { 1, 2 } }' '{ chain0 = { { b = "#k" } } }'
launch -validate -c toolong.usc
expect_rc 1 "cconst value longer than data_len"
# -check passes extra checks to bd.check: unconnected ports are warnings,
# errors with -werror.
launch -validate -check unconn_inports,unconn_outports -c "$EXAMPLES/pid/system.usc"
expect_rc 0 "-check unconn_*"
case "$ERR" in *"warning: block 'trig' (ubx/trig): output port 'tstats' is not connected"*) ;;
  *) fail "-check unconn_outports: $ERR" ;; esac
launch -validate -werror -check unconn_outports -c "$EXAMPLES/pid/system.usc"
expect_rc 1 "-check unconn_outports -werror"
# A block no trigger steps: a warning, exit 0 (valid); an error with -werror.
cat >unstepped.usc <<'USC'
local bd = require("blockdiagram")
return bd.system {
  imports = { "stdtypes", "trig", "pid" },
  blocks = { { name = "trig", type = "ubx/trig" }, { name = "controller", type = "ubx/pid" } },
}
USC
launch -validate -c unstepped.usc
expect_rc 0 "unstepped block"
[ "$OUT" = "unstepped.usc: valid" ] || fail "unstepped block: printed '$OUT'"
[ "$ERR" = "unstepped.usc:4: warning: block 'controller' (ubx/pid) is stepped by no trigger: no chain reached from a top-level trigger steps it" ] ||
  fail "unstepped block: $ERR"
launch -validate -werror -c unstepped.usc
expect_rc 1 "unstepped block -werror"
# -check composable: the composable example stays clean; an active block
# in the checked file is reported (it used to pass without a word).
launch -validate -check composable -c "$EXAMPLES/pid/system.usc"
expect_rc 0 "-check composable pid"
[ -z "$ERR" ] || fail "-check composable pid: $ERR"
cat >sub.usc <<'USC'
local bd = require("blockdiagram")
return bd.system {
  imports = { "stdtypes", "trig", "ptrig", "pid" },
  blocks = { { name = "trig", type = "ubx/trig" }, { name = "thread", type = "ubx/ptrig" },
             { name = "controller", type = "ubx/pid" } },
  configurations = {
    { name = "trig", config = { chain0 = { { b = "#controller" } } } },
    { name = "thread", config = { period = { sec = 0, usec = 1000 }, chain0 = { { b = "#trig" } } } },
  },
}
USC
launch -validate -c sub.usc
expect_rc 0 "a ptrig without -check composable"
[ -z "$ERR" ] || fail "a ptrig without -check composable: $ERR"
launch -validate -check composable -c sub.usc
expect_rc 0 "-check composable sub.usc"
[ "$ERR" = "sub.usc:4: warning: block 'thread' (ubx/ptrig) is active but declared in the composition; bind it at deploy time instead, so that the system stays composable" ] ||
  fail "-check composable sub.usc: $ERR"
launch -validate -werror -check composable -c sub.usc
expect_rc 1 "-check composable -werror sub.usc"
echo "validate ok"
