#!/usr/bin/env bash
# make coverage: line and branch coverage of the runtime's C (gcovr over a
# --coverage build in build-cov, running the CTest suite) and of the
# TypeScript (Vitest's v8 coverage of shared-schema/src and
# editor/src/store), then coverage/summarize.py writes coverage/summary.txt
# and coverage/summary.json and says whether each target is met.
# The HTML and full reports stay in build-cov/ (not committed).
#   coverage/run.sh            everything
#   COVERAGE_PARTS="c" ...     only the C part (or "ts"; "build": only build build-cov)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
cov=$root/build-cov
parts=${COVERAGE_PARTS:-"c ts"}
mkdir -p "$cov/reports"

# Tests whose code does not run in this build's processes (the qemu guest
# runs its own build of the runtime): left out of the coverage run.
ctest_exclude='^robot_can_qemu$'

if [[ " $parts " == *" c "* || " $parts " == *" build "* ]]; then
  gen=""
  command -v ninja >/dev/null && gen="-G Ninja"
  if [ ! -f "$cov/CMakeCache.txt" ]; then
    cmake -S runtime -B "$cov" $gen -DCMAKE_BUILD_TYPE=Debug -DUBX_REQUIRE_ALL_TESTS=ON \
      -DCMAKE_C_FLAGS="--coverage -fprofile-update=atomic -O0" -DCMAKE_EXE_LINKER_FLAGS=--coverage \
      -DCMAKE_SHARED_LINKER_FLAGS=--coverage -DCMAKE_MODULE_LINKER_FLAGS=--coverage >/dev/null
  fi
  cmake -S runtime -B "$cov" -DUBX_C_TEST_TIMEOUT=600 >/dev/null
  cmake --build "$cov" -j "$(nproc)"
  # What a renamed or removed target left (its objects, their notes files)
  # would be read as sources that no longer build.
  if [ -f "$cov/build.ninja" ]; then ninja -C "$cov" -t cleandead >/dev/null; fi
  find "$cov" -name '*.gcno' | while read -r g; do [ -f "${g%.gcno}.o" ] || rm -f "$g"; done
fi
[ "$parts" = build ] && exit 0

if [[ " $parts " == *" c "* ]]; then
  find "$cov" -name '*.gcda' -delete
  start=$(date +%s)
  # A failing test still leaves its coverage: the figures are reported,
  # and the failure is said (CTest's own output) and fails the target.
  ctest_status=0
  (cd "$cov" && ctest -j "$(nproc)" -E "$ctest_exclude" --output-on-failure) >"$cov/reports/ctest.log" 2>&1 ||
    ctest_status=$?
  tail -3 "$cov/reports/ctest.log"
  echo "coverage: CTest under --coverage took $(($(date +%s) - start)) s"
  for area in src blocks; do
    gcovr -r "$root" --object-directory "$cov" --filter "runtime/$area/" \
      --exclude '.*/test_[^/]*\.c$' --exclude '.*/testutil\.c$' --exclude 'runtime/src/testmod/' \
      --exclude '.*/blocktest\.c$' --exclude '.*/bench[^/]*' --exclude '.*/fuzz[^/]*' \
      --exclude 'runtime/src/ffi_layout\.c$' \
      --exclude-unreachable-branches --exclude-directories '.*/CompilerIdC.*' \
      --json-summary "$cov/reports/c-$area.json" --txt "$cov/reports/c-$area.txt" \
      --html-details "$cov/reports/c-$area.html" >/dev/null
  done
  [ "$ctest_status" -eq 0 ] || echo "coverage: CTest failed under --coverage (build-cov/reports/ctest.log)"
fi

if [[ " $parts " == *" ts "* ]]; then
  v8() { # DIR INCLUDE NAME
    (cd "$1" && npx vitest run --coverage.enabled --coverage.provider=v8 \
      --coverage.include="$2" --coverage.exclude='**/*.test.ts' --coverage.exclude='**/*.test.tsx' \
      --coverage.reporter=json-summary --coverage.reporter=html --coverage.reporter=text-summary --coverage.reportOnFailure \
      --coverage.reportsDirectory="$cov/reports/ts-$3") >"$cov/reports/ts-$3.log" 2>&1 ||
      { tail -20 "$cov/reports/ts-$3.log"; echo "coverage: the $3 tests failed"; ts_status=1; }
    grep -A5 'Coverage summary' "$cov/reports/ts-$3.log" | sed 's/\x1b\[[0-9;]*m//g' || true
  }
  v8 shared-schema 'src/**/*.ts' shared-schema
  v8 editor 'src/store/**/*.ts' editor-store
fi

summary_status=0
python3 coverage/summarize.py "$cov/reports" coverage || summary_status=$?
[ "${ctest_status:-0}" -eq 0 ] && [ "${ts_status:-0}" -eq 0 ] && [ "$summary_status" -eq 0 ]
