#!/usr/bin/env bash
# fuzz_run.sh: runs one libFuzzer harness for $UBX_FUZZ_SECONDS (default 20)
# from its seed corpus (runtime/cmake/UbxFuzz.cmake).
#   fuzz_run.sh HARNESS CORPUS_DIR
# The corpus in the repository is only read: new inputs go to a temporary
# directory, removed afterwards. Every input of the corpus runs first, so a
# crash found once and added there is a regression test from then on. On a
# crash the input is kept and its path printed, with what to do with it.
set -euo pipefail
harness="$1" corpus="$2"
seconds="${UBX_FUZZ_SECONDS:-20}"
[ -d "$corpus" ] || { echo "FAIL: no seed corpus $corpus" >&2; exit 1; }
work="$(mktemp -d /tmp/ubx-fuzz.XXXXXX)"
mkdir "$work/new"
set +e
"$harness" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/" "$work/new" "$corpus" 2>"$work/log"
rc=$?
set -e
if [ "$rc" -ne 0 ]; then
  tail -n 60 "$work/log" >&2
  for f in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
    [ -e "$f" ] || continue
    echo "FAIL: $(basename "$harness") found $f: fix the cause, then copy it into $corpus/ (git add) as a regression input" >&2
  done
  exit 1
fi
grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$work/log" || true
rm -rf "$work"
