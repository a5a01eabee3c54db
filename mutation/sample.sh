#!/usr/bin/env bash
# make test-mutation-sample (a suite of make test): a fixed sample of
# mutants per area, drawn with a fixed seed, run the way make mutation runs
# them, in a few minutes. It fails when an area's sampled score is below its
# target (mutation/report.py's targets), and ends with one line per area and
# "mutation sample: ..." for make test's summary.
# C: N mutants of runtime/src and of runtime/blocks over the build/ that make
# test built, tested by each area's rule (a block's own tests, the core's
# unit tests: no coverage build here); TypeScript: Stryker on N code lines
# of shared-schema/src and of editor/src/store (mutation/ts_sample.py), with
# the tests beside the sampled files. Both rules select fewer tests than
# make mutation does: the sample's score is a lower bound of the area's.
#   MUTATION_SAMPLE_C (default 12), MUTATION_SAMPLE_TS (default 6 lines),
#   MUTATION_SEED (default 13)
set -uo pipefail
cd "$(dirname "$0")/.."
n_c=${MUTATION_SAMPLE_C:-12}
n_ts=${MUTATION_SAMPLE_TS:-6}
seed=${MUTATION_SEED:-13}
out=build/mutation-sample
rm -rf "$out"
mkdir -p "$out/results"
start=$(date +%s)
status=0

for area in src blocks; do
  python3 mutation/runtime_mutants.py run "$area" --sample "$n_c" --seed "$seed" --map none \
    --results "$out/results/$area.jsonl" || { echo "mutation sample: runtime/$area did not run" >&2; status=1; }
done
for area in shared-schema editor-store; do
  ranges=$(python3 mutation/ts_sample.py "$area" "$n_ts" "$seed")
  # The tests beside the sampled files (the whole package's when none):
  # Stryker's first run, of every test it selects, is most of the time.
  MUTATION_TESTS=$(python3 mutation/ts_sample.py "$area" "$n_ts" "$seed" tests) \
    MUTATION_STRYKER_OUT="$out/stryker" MUTATION_INCREMENTAL=0 \
    npx stryker run "mutation/stryker/$area.config.mjs" --mutate "$ranges" --reporters json,clear-text \
    >"$out/$area.log" 2>&1 || { tail -20 "$out/$area.log"; echo "mutation sample: Stryker failed on $area" >&2; status=1; }
done

python3 mutation/report.py --mut-dir "$out" --out-dir "$out" --fail-below || status=1
echo "mutation sample: $(python3 mutation/report.py --mut-dir "$out" --out-dir "$out" --one-line)" \
  "in $(($(date +%s) - start)) s"
exit $status
