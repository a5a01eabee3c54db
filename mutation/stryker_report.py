#!/usr/bin/env python3
"""The score of a Stryker run (its JSON report, the mutation-testing-report
schema) the way runtime_mutants.py counts: detected (Killed, Timeout) over
detected + Survived + NoCoverage; Ignored (static code), CompileError and
RuntimeError are not counted, nor a mutant listed in equivalent.txt.
  stryker_report.py AREA REPORT.json [--lines]
prints a summary as JSON on stdout (with --lines, the survivors too)."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from runtime_mutants import ROOT, load_equivalent  # noqa: E402

TARGETS = {"shared-schema": 85.0, "editor-store": 85.0}
COUNTED = {"Killed", "Timeout", "Survived", "NoCoverage"}


def summarize(area, report):
    data = json.load(open(report))
    equivalent = load_equivalent()
    counts, survivors, excluded = {}, [], 0
    for name, f in sorted(data["files"].items()):
        # Stryker runs from the root (mutation/stryker/shared.mjs): names are root-relative.
        rel = os.path.relpath(os.path.join(ROOT, name), ROOT)
        lines = f["source"].splitlines()
        for m in f["mutants"]:
            start = m["location"]["start"]
            mid = f"{rel}:{start['line']}:{start['column']}:{m['mutatorName']}"
            eq = equivalent.get(mid)
            if eq and eq[0] == lines[start["line"] - 1].strip():
                excluded += 1
                continue
            counts[m["status"]] = counts.get(m["status"], 0) + 1
            if m["status"] in ("Survived", "NoCoverage"):
                survivors.append(f"{m['status']}: {rel}:{start['line']} {m['mutatorName']} -> {m.get('replacement', '')!r}"[:200])
    detected = counts.get("Killed", 0) + counts.get("Timeout", 0)
    counted = sum(v for k, v in counts.items() if k in COUNTED)
    score = 100.0 * detected / counted if counted else 0.0
    target = TARGETS.get(area)
    return {"score": round(score, 2), "detected": detected, "counted": counted, "counts": counts,
            "equivalent_excluded": excluded, "target": target,
            "met": None if target is None else score >= target}, survivors


def main():
    area, report = sys.argv[1:3]
    summary, survivors = summarize(area, report)
    if "--lines" in sys.argv:
        summary["survivors"] = survivors
    json.dump(summary, sys.stdout, indent=2, sort_keys=True)
    print()


if __name__ == "__main__":
    main()
