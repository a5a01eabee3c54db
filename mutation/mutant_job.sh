#!/usr/bin/env bash
# mutant_job.sh FILE MUTANT BUILD LIMIT TEST...: inside in_overlay.sh,
# puts the mutated copy MUTANT in place of FILE, builds BUILD (ninja makes
# only what depends on FILE directly) and runs the tests one by one (the order
# given: fastest first), each with LIMIT seconds, stopping at the first
# that fails. Exit: 0 survived, 10 killed, 11 timed out, 12 build failed
# (codes no set-up failure gives: runtime_mutants.py counts anything else
# as an error, never as a kill).
set -uo pipefail
file=$1 mutant=$2 build=$3 limit=$4
shift 4
cp "$mutant" "$file"
# MUTANT_TARGETS: what depends on FILE directly (runtime_mutants.py asks
# ninja); empty: the whole build.
if [ -n "${MUTANT_TARGETS:-}" ]; then
  # shellcheck disable=SC2086 # a list of ninja targets
  build_cmd=(ninja -C "$build" $MUTANT_TARGETS)
else
  build_cmd=(cmake --build "$build" -j 1)
fi
if ! out=$("${build_cmd[@]}" 2>&1); then
  echo "build failed: $(grep -m1 -E 'error:' <<<"$out" || grep -m1 -E 'error' <<<"$out")"
  exit 12
fi
for t in "$@"; do
  out=$(cd "$build" && timeout -k 5 "$((limit + 10))" ctest -R "^$t\$" --timeout "$limit" 2>&1)
  rc=$?
  if [ $rc -eq 124 ] || [ $rc -eq 137 ] || grep -q '\*\*\*Timeout' <<<"$out"; then
    echo "timeout: $t"
    exit 11
  fi
  if [ $rc -ne 0 ] || ! grep -q '100% tests passed' <<<"$out"; then
    echo "killed by: $t"
    exit 10
  fi
done
echo "survived: ${*}"
exit 0
