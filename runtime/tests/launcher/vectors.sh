#!/usr/bin/env bash
# vectors.sh: the conformance vectors (shared-schema/vectors/NAME/, layout in
# docs/composition-rules.md section 10): `ubx-launch -flatten -c ARGS` run in
# the vector directory (with the options in `flags`, when there is one) must
# print expected.json byte for byte, or fail with
# exit 1 and the first stderr line equal to expected-error.txt.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
vectors="$UBX_ROOT/shared-schema/vectors"
[ -d "$vectors" ] || fail "no conformance vectors at $vectors"
failures=0
count=0
for dir in "$vectors"/*/; do
  name="$(basename "$dir")"
  args="$(case_args "$dir")"
  # A vector checked against a catalog of its own (not the runtime's) is
  # for compose() alone: the launcher always uses the real modules.
  if [ -f "$dir/catalog" ] && [ "$(head -n1 "$dir/catalog")" != "../../../examples/catalog.json" ]; then
    echo "skip: $name (own catalog $(head -n1 "$dir/catalog"))"
    continue
  fi
  count=$((count + 1))
  flags=""
  [ -f "$dir/flags" ] && flags="$(head -n1 "$dir/flags")"
  # shellcheck disable=SC2086
  cd "$dir"; launch -flatten $flags -c "$args"; cd - >/dev/null
  if [ -f "$dir/expected.json" ]; then
    if [ "$RC" -ne 0 ]; then
      printf 'FAIL: %s: exit %d, expected 0; stderr:\n%s\n' "$name" "$RC" "$ERR" >&2
      failures=$((failures + 1))
    elif ! cmp -s "$TMP/out" "$dir/expected.json"; then
      echo "FAIL: $name: flat model differs from expected.json:" >&2
      diff <(tr ',' '\n' <"$dir/expected.json") <(tr ',' '\n' <"$TMP/out") | head -20 >&2 || true
      failures=$((failures + 1))
    fi
  elif [ -f "$dir/expected-error.txt" ]; then
    want="$(head -n1 "$dir/expected-error.txt")"
    got="$(printf '%s\n' "$ERR" | head -n1)"
    if [ "$RC" -ne 1 ] || [ "$got" != "$want" ]; then
      printf 'FAIL: %s: exit %d\n  got:      %s\n  expected: %s\n' "$name" "$RC" "$got" "$want" >&2
      failures=$((failures + 1))
    fi
  else
    echo "FAIL: $name: neither expected.json nor expected-error.txt" >&2
    failures=$((failures + 1))
  fi
done
[ "$count" -gt 0 ] || fail "no vectors under $vectors"
[ "$failures" -eq 0 ] || fail "$failures of $count vectors failed"
echo "vectors: $count ok"

# Vectors whose system must also run as the checks accept it: node
# configurations as length and type configs of connected ports ("&name"
# shapes the ports by its value, as the launcher sets it). `-t 0` creates,
# configures, connects, starts and stops everything.
for name in catalog-node-config-len catalog-node-config-type-name; do
  dir="$vectors/$name"
  [ -f "$dir/expected.json" ] || fail "$name: no such ok vector"
  cd "$dir"; launch -t 0 -c "$(case_args "$dir")"; cd - >/dev/null
  [ "$RC" -eq 0 ] || fail "$name: ubx-launch -t 0 exit $RC, expected 0; stderr:
$ERR"
  echo "runs: $name"
done
