#!/usr/bin/env python3
"""A seeded sample of code lines of a TypeScript area, as Stryker's
--mutate ranges (file:LINE-LINE, comma-separated): the CI sample
(sample.sh) tests the mutants Stryker makes on those lines. Lines that are
blank, comments, imports or type declarations are not drawn (Stryker makes
no mutant there).
  ts_sample.py AREA N SEED           the ranges
  ts_sample.py AREA N SEED tests     the test files beside the sampled
                                     files (relative to the package; for
                                     MUTATION_TESTS), empty when none"""
import glob
import hashlib
import linecache
import os
import re
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
AREAS = {"shared-schema": "shared-schema/src", "editor-store": "editor/src/store"}
PACKAGES = {"shared-schema": "shared-schema", "editor-store": "editor"}
SKIP = re.compile(r"^\s*($|//|/\*|\*|import |export (type|interface) |type |interface |[}\])]+[;,]?$)")


def code_lines(area):
    out = []
    for path in sorted(glob.glob(os.path.join(ROOT, AREAS[area], "**", "*.ts"), recursive=True)):
        if path.endswith(".test.ts") or path.endswith(".lua.ts"):
            continue
        rel = os.path.relpath(path, ROOT)
        for no, line in enumerate(open(path), 1):
            if not SKIP.match(line):
                out.append((rel, no))
    return out


def main():
    area, n, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    lines = code_lines(area)
    # The lines with the smallest seeded hashes of their file and text: an
    # edit elsewhere (lines moved, others added) leaves the sample as it was.
    def key(fl):
        text = linecache.getline(os.path.join(ROOT, fl[0]), fl[1]).strip()
        return hashlib.sha256(f"{seed}|{fl[0]}|{text}".encode()).hexdigest()

    chosen = sorted(sorted(lines, key=key)[:n])
    if sys.argv[4:] == ["tests"]:
        beside = sorted({f[:-3] + ".test.ts" for f, _ in chosen if os.path.exists(os.path.join(ROOT, f[:-3] + ".test.ts"))})
        print(",".join(os.path.relpath(t, PACKAGES[area]) for t in beside))
    else:
        print(",".join(f"{f}:{ln}-{ln}" for f, ln in chosen))


if __name__ == "__main__":
    main()
