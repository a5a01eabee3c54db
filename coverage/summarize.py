#!/usr/bin/env python3
"""Reads the coverage reports of coverage/run.sh (gcovr's JSON summaries of
the C areas, Vitest's json-summary of the TypeScript areas) and writes
OUT/summary.json and OUT/summary.txt: lines and branches per area, the
least covered files, and for the areas with a target whether it is met.
Exit status 1 when a target is missed.
  summarize.py REPORT_DIR OUT_DIR"""
import json
import os
import sys

# Issue 13's targets: lines and branches, in percent.
TARGETS = {"runtime/src": (90.0, 80.0), "shared-schema/src": (90.0, 80.0)}
AREAS = [  # area, report file, kind
    ("runtime/src", "c-src.json", "gcovr"),
    ("runtime/blocks", "c-blocks.json", "gcovr"),
    ("shared-schema/src", "ts-shared-schema/coverage-summary.json", "v8"),
    ("editor/src/store", "ts-editor-store/coverage-summary.json", "v8"),
]
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def pct(covered, total):
    return round(100.0 * covered / total, 2) if total else 100.0


def read_gcovr(path):
    data = json.load(open(path))
    files = [(f["filename"], f["line_covered"], f["line_total"], f["branch_covered"], f["branch_total"])
             for f in data["files"]]
    return data["line_covered"], data["line_total"], data["branch_covered"], data["branch_total"], files


def read_v8(path):
    data = json.load(open(path))
    t = data.pop("total")
    files = [(os.path.relpath(name, ROOT), f["lines"]["covered"], f["lines"]["total"],
              f["branches"]["covered"], f["branches"]["total"]) for name, f in data.items()]
    return t["lines"]["covered"], t["lines"]["total"], t["branches"]["covered"], t["branches"]["total"], files


def main():
    reports, out = sys.argv[1], sys.argv[2]
    summary, lines, missed = {}, [], 0
    for area, report, kind in AREAS:
        path = os.path.join(reports, report)
        if not os.path.exists(path):
            lines.append(f"{area}: no report ({report} not written: that part was not run)")
            continue
        lc, lt, bc, bt, files = (read_gcovr if kind == "gcovr" else read_v8)(path)
        entry = {"lines": {"covered": lc, "total": lt, "percent": pct(lc, lt)},
                 "branches": {"covered": bc, "total": bt, "percent": pct(bc, bt)}}
        text = f"{area}: lines {pct(lc, lt):.1f} % ({lc}/{lt}), branches {pct(bc, bt):.1f} % ({bc}/{bt})"
        if area in TARGETS:
            tl, tb = TARGETS[area]
            met = pct(lc, lt) >= tl and pct(bc, bt) >= tb
            missed += not met
            entry["target"] = {"lines": tl, "branches": tb, "met": met}
            text += f"  target >= {tl:.0f} % lines, >= {tb:.0f} % branches: {'met' if met else 'MISSED'}"
        lines.append(text)
        worst = sorted(files, key=lambda f: (pct(f[1], f[2]), f[0]))[:8]
        lines.extend(f"    {name}: lines {pct(c, t):.1f} % ({c}/{t}), branches {pct(b, bt_):.1f} %"
                     for name, c, t, b, bt_ in worst)
        entry["least_covered"] = [{"file": n, "lines_percent": pct(c, t), "branches_percent": pct(b, bt_)}
                                  for n, c, t, b, bt_ in worst]
        summary[area] = entry
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2, sort_keys=True)
        f.write("\n")
    with open(os.path.join(out, "summary.txt"), "w") as f:
        f.write("Coverage (make coverage; least covered files under each area)\n")
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
