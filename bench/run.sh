#!/usr/bin/env bash
# Runs every benchmark and writes bench/results.json: a JSON list of
# {"bench","metric","value","unit","reference"} (and, for a median of
# rounds, "rounds" and "spread" [low, high]; bench/README.md). A benchmark
# is an executable bench/cases/*.sh that prints one such JSON object per
# line on stdout; it is given the build directory as its first argument.
# "reference" says what the figure is compared with, measured in the same
# run (or that it is an absolute figure); a row without one gets
# "not stated by the case" and a warning.
# CASES="editor-page ..." (case names): only those run, and the rows they
# print replace the rows of the same benches in bench/results.json.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../build}"
out="$here/results.json"
tmp="$(mktemp)"
trap 'rm -f "$tmp"' EXIT

shopt -s nullglob
for case in "$here"/cases/*.sh; do
  if [ -n "${CASES:-}" ] && ! [[ " $CASES " == *" $(basename "$case" .sh) "* ]]; then continue; fi
  echo "bench: $(basename "$case")" >&2
  if ! bash "$case" "$build" >>"$tmp"; then
    echo "bench: $(basename "$case") failed" >&2
    exit 1
  fi
done

node -e '
const fs = require("fs");
const lines = fs.readFileSync(process.argv[1], "utf8").split("\n").filter((l) => l.trim() !== "");
const rows = lines.map((l, i) => {
  const r = JSON.parse(l);
  for (const k of ["bench", "metric", "value", "unit"]) {
    if (!(k in r)) throw new Error(`bench row ${i + 1}: missing "${k}": ${l}`);
  }
  if (!("reference" in r)) {
    console.error(`bench: ${r.bench} ${r.metric}: no reference stated`);
    r.reference = "not stated by the case";
  }
  return r;
});
// Only some cases run: the other benches keep their rows.
const ran = new Set(rows.map((r) => r.bench));
const kept = process.argv[3] !== "" && fs.existsSync(process.argv[2]) ? JSON.parse(fs.readFileSync(process.argv[2], "utf8")).filter((r) => !ran.has(r.bench)) : [];
fs.writeFileSync(process.argv[2], JSON.stringify([...kept, ...rows], null, 2) + "\n");
for (const r of rows) {
  const spread = r.spread ? ` (${r.rounds} rounds, ${r.spread[0]}..${r.spread[1]})` : "";
  console.log(`${r.bench}  ${r.metric} = ${r.value} ${r.unit}${spread}  [vs ${r.reference}]`);
}
' "$tmp" "$out" "${CASES:-}"
echo "bench: wrote $out" >&2
