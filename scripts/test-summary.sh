#!/usr/bin/env bash
# The end of `make test`: what ran, what failed, what was skipped and why,
# and which tests a missing tool left out at configure time, read from the
# suites' logs (build/test-logs/<suite>.log) and the build folders'
# tests-left-out.txt. Under CI (CI set, and not "false" or "0") a skipped
# test or a test left out is a failure: coverage never vanishes silently.
#   test-summary.sh LOG_DIR BUILD_DIR...
set -uo pipefail
logs=$1
shift
ci=0
case "${CI:-}" in '' | false | 0) ;; *) ci=1 ;; esac

plain() { sed 's/\x1b\[[0-9;]*m//g' "$1" 2>/dev/null; }
num() { grep -oE "[0-9]+ $1" <<<"$2" | head -1 | grep -oE '^[0-9]+' || echo 0; }

skipped_total=0
printf '\n== make test summary ==\n'
for log in "$logs"/*.log; do
  [ -f "$log" ] || continue
  suite=$(basename "$log" .log)
  text=$(plain "$log")
  line=""
  skipped=0
  if grep -q 'tests passed' <<<"$text"; then # CTest
    total=$(grep -oE 'out of [0-9]+' <<<"$text" | tail -1 | grep -oE '[0-9]+')
    failed=$(grep -oE '[0-9]+ tests failed' <<<"$text" | tail -1 | grep -oE '^[0-9]+')
    skipped=$(grep -cE '\*\*\*(Skipped|Not Run)' <<<"$text")
    line="${total:-0} tests, ${failed:-0} failed, $skipped skipped"
    grep -E '\*\*\*(Skipped|Not Run)' <<<"$text" | sed 's/^/    skipped: /'
  elif grep -qE '^ +Tests +[0-9]' <<<"$text"; then # Vitest
    tests=$(grep -E '^ +Tests +[0-9]' <<<"$text" | tail -1)
    skipped=$(num skipped "$tests")
    line="$(num passed "$tests") passed, $(num failed "$tests") failed, $skipped skipped"
  elif grep -qE '^ +[0-9]+ (passed|failed|skipped)' <<<"$text"; then # Playwright
    tail=$(grep -E '^ +[0-9]+ (passed|failed|skipped|flaky|did not run)' <<<"$text")
    skipped=$(num skipped "$tail")
    line="$(num passed "$tail") passed, $(num failed "$tail") failed, $skipped skipped"
    grep -E '^ +- +[0-9]+ ' <<<"$text" | sed 's/^ */    skipped: /'
  elif grep -q '^mutation sample:' <<<"$text"; then # mutation/sample.sh
    line=$(grep '^mutation sample:' <<<"$text" | tail -1 | sed 's/^mutation sample: //')
  else
    line="ran"
  fi
  status=ok
  grep -qx "$suite: FAILED" "$logs/failed.txt" 2>/dev/null && status=FAILED
  printf '  %-20s %-7s %s\n' "$suite" "$status" "$line"
  skipped_total=$((skipped_total + skipped))
done

left=0
for b in "$@"; do
  f="$b/tests-left-out.txt"
  if [ ! -f "$f" ]; then
    printf '  %s: no tests-left-out.txt (not configured?)\n' "$b"
    left=$((left + 1))
  elif [ -s "$f" ]; then
    sed "s|^|  left out in $b: |" "$f"
    left=$((left + $(wc -l <"$f")))
  fi
done
[ "$left" -eq 0 ] && printf '  left out at configure time: none\n'

if [ "$ci" -eq 1 ] && [ $((skipped_total + left)) -gt 0 ]; then
  printf 'FAIL: under CI=%s, %d skipped and %d left out count as failures\n' "$CI" "$skipped_total" "$left"
  exit 1
fi
exit 0
