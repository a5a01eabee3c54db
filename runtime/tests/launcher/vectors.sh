#!/usr/bin/env bash
# vectors.sh: the conformance vectors (shared-schema/vectors/NAME/, layout in
# docs/composition-rules.md section 11): `ubx-launch -flatten -c ARGS` run in
# the vector directory (with the options in `flags`, when there is one) must
# print expected.json byte for byte, or fail with exit 1 and its error lines
# on stderr equal to expected-error.txt; either way its warning lines,
# sorted, equal expected-warnings.txt (absent: none). A vector with neither
# expected file, or both, fails.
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
  bad=0
  flags=""
  [ -f "$dir/flags" ] && flags="$(head -n1 "$dir/flags")"
  # shellcheck disable=SC2086
  cd "$dir"; launch -flatten $flags -c "$args"; cd - >/dev/null
  # stderr: the error lines (in the order printed), then the warning lines
  printf '%s\n' "$ERR" | grep -v -e ': warning: ' -e '^warning: ' -e '^$' >"$TMP/errors" || true
  printf '%s\n' "$ERR" | grep -e ': warning: ' -e '^warning: ' | LC_ALL=C sort >"$TMP/warnings" || true
  wanted_warnings=/dev/null
  [ -f "$dir/expected-warnings.txt" ] && wanted_warnings="$dir/expected-warnings.txt"
  if [ -f "$dir/expected.json" ] && [ -f "$dir/expected-error.txt" ]; then
    echo "FAIL: $name: both expected.json and expected-error.txt" >&2
    bad=1
  elif [ -f "$dir/expected.json" ]; then
    if [ "$RC" -ne 0 ]; then
      printf 'FAIL: %s: exit %d, expected 0; stderr:\n%s\n' "$name" "$RC" "$ERR" >&2
      bad=1
    elif ! cmp -s "$TMP/out" "$dir/expected.json"; then
      echo "FAIL: $name: flat model differs from expected.json:" >&2
      diff <(tr ',' '\n' <"$dir/expected.json") <(tr ',' '\n' <"$TMP/out") | head -20 >&2 || true
      bad=1
    fi
  elif [ -f "$dir/expected-error.txt" ]; then
    if [ "$RC" -ne 1 ] || ! cmp -s "$TMP/errors" "$dir/expected-error.txt"; then
      printf 'FAIL: %s: exit %d; error lines differ from expected-error.txt:\n' "$name" "$RC" >&2
      diff "$dir/expected-error.txt" "$TMP/errors" >&2 || true
      bad=1
    fi
  else
    echo "FAIL: $name: neither expected.json nor expected-error.txt" >&2
    bad=1
  fi
  if ! LC_ALL=C sort "$wanted_warnings" | cmp -s - "$TMP/warnings"; then
    echo "FAIL: $name: warning lines differ from ${wanted_warnings#"$dir/"}:" >&2
    diff <(LC_ALL=C sort "$wanted_warnings") "$TMP/warnings" >&2 || true
    bad=1
  fi
  failures=$((failures + bad))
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
