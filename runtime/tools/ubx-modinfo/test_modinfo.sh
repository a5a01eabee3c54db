#!/usr/bin/env bash
# test_modinfo.sh: ubx-modinfo against the core's test module.
# usage: test_modinfo.sh UBX_MODINFO TESTMOD_SO GOLDEN_JSON
set -u
bin=$1 testmod=$2 golden=$3
fail() { echo "FAIL: $*" >&2; exit 1; }

out=$("$bin" -json "$testmod") || fail "-json $testmod exited $?"
[ "$out"$'\n' = "$(cat "$golden")"$'\n' ] || fail "-json $testmod differs from $golden"

text=$("$bin" "$testmod") || fail "text output exited $?"
grep -q '^test/cblock (cblock) \[' <<<"$text" || fail "text output lacks test/cblock"
grep -q 'config extra<n>: int \[0..1\], n from num_extra' <<<"$text" || fail "text output lacks count_config"

err=$("$bin" -json no_such_module 2>&1 >/dev/null) && fail "an unknown module exited 0"
grep -q "module 'no_such_module'" <<<"$err" || fail "error does not name the module: $err"
"$bin" -bogus >/dev/null 2>&1 && fail "an unknown option exited 0"
"$bin" -json stdtypes | grep -q '"name": "struct ubx_tstat"' || fail "stdtypes lacks struct ubx_tstat"
exit 0
