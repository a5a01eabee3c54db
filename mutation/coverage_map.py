#!/usr/bin/env python3
"""Which CTest test runs which line of the runtime's C: each test of the
--coverage build (build-cov, coverage/run.sh configures it) runs alone with
its coverage data written to a folder of its own (GCOV_PREFIX), and gcov's
JSON says which lines ran. The map selects the tests a mutant on a line
needs (runtime_mutants.py); it also keeps each test's duration, for the
order (fastest first) and the time limits.
  coverage_map.py BUILD_COV OUT.json
Output: {"tests": {name: seconds}, "lines": {file: {line: [test...]}},
"files": {file: [test...]}, "counted": {file: [line...]}} with paths relative to the repository root."""
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
# Tests whose code does not run in this build's processes (the qemu guest).
EXCLUDED = {"robot_can_qemu"}
SOURCES = ("runtime/src/", "runtime/blocks/")


def test_names(build):
    out = subprocess.run(["ctest", "--show-only=json-v1"], cwd=build, check=True, capture_output=True, text=True)
    return [t["name"] for t in json.loads(out.stdout)["tests"] if t["name"] not in EXCLUDED]


def run_one(build, name, tmp, counted):
    prefix = os.path.join(tmp, name)
    env = dict(os.environ, GCOV_PREFIX=prefix, GCOV_PREFIX_STRIP="0")
    start = time.monotonic()
    r = subprocess.run(["ctest", "-R", f"^{name}$", "--output-on-failure"], cwd=build, env=env,
                       capture_output=True, text=True)
    took = time.monotonic() - start
    if r.returncode != 0:
        print(f"coverage_map: {name} failed in the coverage build:\n{r.stdout[-2000:]}", file=sys.stderr)
    return name, took, r.returncode == 0, lines_run(build, prefix, counted)


def lines_run(build, prefix, counted):
    """{file: set(lines)} executed, from the .gcda files under prefix;
    counted gets every line gcov counts (run or not)."""
    ran = {}
    tree = prefix + build
    for dirpath, _, files in os.walk(tree):
        for f in files:
            if not f.endswith(".gcda"):
                continue
            objdir = os.path.join(build, os.path.relpath(dirpath, tree))
            gcno = os.path.join(objdir, f[:-5] + ".gcno")
            if not os.path.exists(gcno):
                continue
            os.symlink(gcno, os.path.join(dirpath, f[:-5] + ".gcno"))
            r = subprocess.run(["gcov", "--json-format", "--stdout", os.path.join(dirpath, f)], cwd=dirpath,
                               capture_output=True, text=True)
            for doc in r.stdout.splitlines():
                if not doc.startswith("{"):
                    continue
                for src in json.loads(doc).get("files", []):
                    path = os.path.relpath(os.path.normpath(os.path.join(build, src["file"])), ROOT)
                    if not path.startswith(SOURCES):
                        continue
                    counted.setdefault(path, set()).update(ln["line_number"] for ln in src["lines"])
                    hit = {ln["line_number"] for ln in src["lines"] if ln["count"] > 0}
                    if hit:
                        ran.setdefault(path, set()).update(hit)
    return ran


def main():
    build, out = os.path.abspath(sys.argv[1]), sys.argv[2]
    tmp = tempfile.mkdtemp(prefix="ubx-covmap-")
    tests, lines, files, failed, counted = {}, {}, {}, [], {}
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=int(os.environ.get("MUTATION_JOBS", "2"))) as pool:
            for name, took, ok, ran in pool.map(lambda n: run_one(build, n, tmp, counted), test_names(build)):
                print(f"coverage_map: {name} {took:.1f} s{'' if ok else ' FAILED'}", flush=True)
                tests[name] = round(took, 2)
                if not ok:
                    failed.append(name)
                    continue  # a failing test kills nothing: it is not selected
                for path, hit in ran.items():
                    files.setdefault(path, []).append(name)
                    per = lines.setdefault(path, {})
                    for ln in hit:
                        per.setdefault(str(ln), []).append(name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    with open(out, "w") as f:
        json.dump({"tests": tests, "failed": failed, "lines": lines, "files": files,
                   "counted": {k: sorted(v) for k, v in counted.items()}}, f, sort_keys=True)
    print(f"coverage_map: {len(tests)} tests, {len(files)} files -> {out}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
