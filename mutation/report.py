#!/usr/bin/env python3
"""mutation/report.txt and mutation/report.json from what the mutation runs
left in build-mut/: Stryker's JSON reports (shared-schema, editor-store)
and runtime_mutants.py's results (src, blocks, lua). Each area: its score
(detected over detected + survived + no coverage), the target and whether
it is met, the counts, and every surviving mutant (file:line, operator).
  report.py [--mut-dir DIR] [--out-dir DIR] [--fail-below] [--one-line]
  (defaults: build-mut/, mutation/). --fail-below: exit 1 when an area run
  is below its target; --one-line: print only one line, every area's score."""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
import runtime_mutants  # noqa: E402
import stryker_report  # noqa: E402

ROOT = runtime_mutants.ROOT
MUT = runtime_mutants.MUT


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--out-dir", default=os.path.join(ROOT, "mutation"))
    p.add_argument("--mut-dir", default=MUT)
    p.add_argument("--fail-below", action="store_true")
    p.add_argument("--one-line", action="store_true")
    a = p.parse_args()
    mut = os.path.abspath(a.mut_dir)
    summary, text = {}, []
    for area in ("shared-schema", "editor-store"):
        report = os.path.join(mut, "stryker", f"{area}.json")
        if not os.path.exists(report):
            text.append(f"{area}: not run (no {os.path.relpath(report, ROOT)})")
            continue
        s, survivors = stryker_report.summarize(area, report)
        summary[area] = s
        verdict = f"  target >= {s['target']:.0f} %: {'met' if s['met'] else 'MISSED'}"
        text.append(f"{area}: score {s['score']:.1f} % ({s['detected']}/{s['counted']} detected){verdict}")
        text.append("    " + ", ".join(f"{k} {v}" for k, v in sorted(s["counts"].items())))
        text.extend("    " + line for line in survivors)
    for area in ("src", "blocks", "lua"):
        path = os.path.join(mut, "results", f"{area}.jsonl")
        if not os.path.exists(path):
            text.append(f"runtime/{area}: not run (no {os.path.relpath(path, ROOT)})")
            continue
        current = runtime_mutants.mutants(area)
        # Only mutants of the area as it is: a file left out since, or a
        # mutant listed as equivalent since, does not count.
        ids = {m.id for m in current}
        recs = [r for r in runtime_mutants.latest([json.loads(line) for line in open(path) if line.strip()]) if r["id"] in ids]
        s, detected, n = runtime_mutants.score(recs)
        total = len(current)
        target = runtime_mutants.TARGETS[area]
        counts = {}
        for r in recs:
            counts[r["status"]] = counts.get(r["status"], 0) + 1
        met = None if target is None else s >= target
        summary[f"runtime/{area}"] = {"score": round(s, 2), "detected": detected, "counted": n, "run": len(recs),
                                      "mutants": total, "counts": counts, "target": target, "met": met,
                                      "seconds": round(sum(r["seconds"] for r in recs))}
        verdict = "" if target is None else f"  target >= {target:.0f} %: {'met' if met else 'MISSED'}"
        sampled = "" if len(recs) >= total else f" (a seeded random sample: {len(recs)} of {total} mutants)"
        text.append(f"runtime/{area}: score {s:.1f} % ({detected}/{n} detected){sampled}{verdict}")
        if area == "blocks":
            text.append("    left out (tested only in the qemu guest): " + ", ".join(runtime_mutants.QEMU_ONLY))
        text.append("    " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
                    + f"; {sum(r['seconds'] for r in recs):.0f} s of mutant runs")
        for r in sorted(recs, key=lambda r: (r["file"], r["line"])):
            if r["status"] in ("survived", "no-coverage"):
                text.append(f"    {r['status']}: {r['file']}:{r['line']} {r['op']} "
                            f"{r['old'].strip()!r} -> {r['new'].strip()!r}"[:200])
    os.makedirs(a.out_dir, exist_ok=True)
    with open(os.path.join(a.out_dir, "report.txt"), "w") as f:
        f.write("Mutation testing (make mutation; docs/testing.md)\n" + "\n".join(text) + "\n")
    with open(os.path.join(a.out_dir, "report.json"), "w") as f:
        json.dump(summary, f, indent=2, sort_keys=True)
        f.write("\n")
    if a.one_line:
        print(", ".join(f"{k} {v['score']:.0f} % ({v['detected']}/{v['counted']})"
                        + ("" if v["met"] is None else " met" if v["met"] else " MISSED") for k, v in summary.items()))
    else:
        for line in text:
            if not line.startswith("    "):
                print(line)
    missed = [k for k, v in summary.items() if v["met"] is False]
    return 1 if a.fail_below and missed else 0


if __name__ == "__main__":
    sys.exit(main())
