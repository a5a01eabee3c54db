#!/usr/bin/env bash
# The system tests under load: the ones that run real threads, processes
# and an emulated guest (robot, example, ptrig, launch and qemu tests, by
# CTest name) RUNS times in a row (default 10) while `stress-ng --cpu N`
# (default 2: every core of the 2-core machines we run on) keeps the CPUs
# busy beside them. They wait for events, not for times, so a loaded
# machine makes them slower, never red. Prints one line per run and the
# pass count; exits 1 unless every run passed. Each failing run's CTest
# output is kept in BUILD/stress-logs/run-K.log.
#   stress-tests.sh BUILD_DIR            (make stress-test)
#   STRESS_RUNS=3 STRESS_CPUS=4 STRESS_TESTS='ptrig|robot' stress-tests.sh build
set -uo pipefail
build="${1:?usage: stress-tests.sh BUILD_DIR}"
runs="${STRESS_RUNS:-10}"
cpus="${STRESS_CPUS:-2}"
tests="${STRESS_TESTS:-robot|example|ptrig|launch|qemu}"
jobs="${STRESS_JOBS:-2}"
command -v stress-ng >/dev/null || {
  echo "stress-tests: stress-ng is not installed (make setup installs it)" >&2
  exit 1
}
[ -f "$build/CTestTestfile.cmake" ] || {
  echo "stress-tests: $build is not a configured build folder (make build)" >&2
  exit 1
}
logs="$build/stress-logs"
mkdir -p "$logs"
rm -f "$logs"/run-*.log

# stress-ng in a session of its own, so that its workers end with it
setsid stress-ng --cpu "$cpus" --quiet >"$logs/stress-ng.log" 2>&1 &
stress=$!
trap 'kill -TERM -- -"$stress" 2>/dev/null; wait "$stress" 2>/dev/null' EXIT

n_tests=$(cd "$build" && ctest -N -R "$tests" | sed -n 's/^Total Tests: //p')
[ "${n_tests:-0}" -gt 0 ] || {
  echo "stress-tests: no test matches '$tests'" >&2
  exit 1
}
echo "stress-tests: $n_tests tests matching '$tests', $runs runs, ctest -j $jobs, beside stress-ng --cpu $cpus"
passed=0
for k in $(seq 1 "$runs"); do
  start=$SECONDS
  if (cd "$build" && ctest -R "$tests" -j "$jobs" --output-on-failure) >"$logs/run-$k.log" 2>&1; then
    passed=$((passed + 1))
    echo "run $k: passed ($((SECONDS - start)) s, load $(cut -d' ' -f1 /proc/loadavg))"
    rm -f "$logs/run-$k.log"
  else
    echo "run $k: FAILED ($((SECONDS - start)) s): $(grep -E '^\s+[0-9]+ - ' "$logs/run-$k.log" | tr -s ' ' | tr '\n' ';') see $logs/run-$k.log"
  fi
done
kill -0 "$stress" 2>/dev/null || {
  echo "stress-tests: stress-ng ended early: $(cat "$logs/stress-ng.log")" >&2
  exit 1
}
echo "stress-tests: $passed of $runs runs passed"
[ "$passed" -eq "$runs" ]
