#!/usr/bin/env bash
# make mutation: the mutation runs and their report (mutation/report.txt,
# mutation/report.json; docs/testing.md says how to read them).
#   MUTATION_AREAS   which areas (default: shared-schema editor-store src blocks lua)
#   MUTATION_SAMPLE  C/Lua: a seeded random sample of N mutants per area (default 0: all)
#   MUTATION_SEED    the sample's seed (default 13)
#   MUTATION_SLICE   C/Lua: K/M runs every M-th mutant from the K-th (a run in slices)
#   MUTATION_MUTATE  TypeScript: Stryker's --mutate (files or file:lines), default the whole area
# Results are kept (build-mut/results/*.jsonl, Stryker's incremental files):
# slices and runs after a change test only what is not done yet; remove
# build-mut/ to start over. The whole of it is hours on 2 cores: run it in
# slices (docs/testing.md has the measured durations).
set -euo pipefail
cd "$(dirname "$0")/.."
areas=${MUTATION_AREAS:-"shared-schema editor-store src blocks lua"}
sample=${MUTATION_SAMPLE:-0}
seed=${MUTATION_SEED:-13}
mkdir -p build-mut/results build-mut/stryker

stryker() { # AREA PACKAGE_DIR
  local extra=()
  [ -n "${MUTATION_MUTATE:-}" ] && extra=(--mutate "$MUTATION_MUTATE")
  start=$(date +%s)
  (cd "$2" && npx stryker run "../mutation/stryker/$1.config.mjs" "${extra[@]}")
  echo "mutation: $1 took $(($(date +%s) - start)) s"
}

for area in $areas; do
  case $area in
    shared-schema) stryker shared-schema shared-schema ;;
    editor-store) stryker editor-store editor ;;
    src | blocks | lua)
      if [ "$area" != lua ] && [ ! -f build-cov/mutation-map.json ] ||
        [ -n "$(find runtime -newer build-cov/mutation-map.json -name '*.c' -print -quit 2>/dev/null)" ]; then
        COVERAGE_PARTS=build bash coverage/run.sh
        python3 mutation/coverage_map.py build-cov build-cov/mutation-map.json
      fi
      slice=()
      [ -n "${MUTATION_SLICE:-}" ] && slice=(--slice "$MUTATION_SLICE")
      python3 mutation/runtime_mutants.py run "$area" --sample "$sample" --seed "$seed" "${slice[@]}"
      ;;
    *) echo "mutation: unknown area $area" >&2; exit 2 ;;
  esac
done
python3 mutation/report.py
