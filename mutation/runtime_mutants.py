#!/usr/bin/env python3
"""Mutation testing of the runtime's C and Lua (runtime/src, runtime/blocks,
runtime/lua) with the operators of operators.py, one mutant at a time.

Each mutant runs in a mount namespace (in_overlay.sh) over a snapshot of
the work tree and its build folder: the mutated file is written there, the
build folder is rebuilt incrementally and the tests that cover the mutated
line run, fastest first, until one fails. Which tests: for C, the coverage
map of coverage_map.py (the tests that ran the line; for a line gcov does
not count, such as a block's config table, the tests that ran the file);
without a map, or for Lua, the tests of the area's rule (AREA_TESTS).
Results go to build-mut/results/AREA.jsonl, one line per mutant, so a run
can be split in slices and resumed; report.py summarises them.

  runtime_mutants.py run AREA [--sample N] [--seed S] [--slice K/M]
                     [--build DIR] [--map FILE|none] [--results FILE]
                     [--retest-survivors]
  runtime_mutants.py list AREA"""
import argparse
import glob
import hashlib
import json
import linecache
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(__file__))
from operators import mutants_of  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
HERE = os.path.join(ROOT, "mutation")
MUT = os.path.join(ROOT, "build-mut")
TARGETS = {"src": 75.0, "blocks": 75.0, "lua": None}
EQUIVALENT = os.path.join(HERE, "equivalent.txt")
# Tests never run for a mutant: the qemu guest runs its own build, the
# packaging tests install and package the whole runtime (minutes each).
NEVER = re.compile(r"^(robot_can_qemu|packaging_.*|lua51_.*)$")


# Left out of the blocks' mutants: their tests run only in the qemu guest
# (robot_can_qemu: a vcan bus, the simulated joints), whose own build of the
# runtime a mutant's build does not reach, in minutes per run. can_pdo.c,
# tested on the host (test_can_pdo), stays in.
QEMU_ONLY = ("runtime/blocks/robot_can/robot_can.c", "runtime/blocks/robot_can/joint_sim.c")


def area_files(area):
    if area == "src":
        files = glob.glob(os.path.join(ROOT, "runtime/src/*.c"))
        files = [f for f in files if not re.search(r"/(test_[^/]*|testutil|bench_[^/]*|ffi_layout)\.c$", f)]
    elif area == "blocks":
        files = glob.glob(os.path.join(ROOT, "runtime/blocks/*/*.c"))
        files = [f for f in files if not re.search(r"/(test_[^/]*|blocktest|fuzz_[^/]*|bench_[^/]*)\.c$", f)
                 and os.path.relpath(f, ROOT) not in QEMU_ONLY]
    elif area == "lua":
        files = glob.glob(os.path.join(ROOT, "runtime/lua/*.lua")) + glob.glob(os.path.join(ROOT, "runtime/lua/*/*.lua"))
        files = [f for f in files if "/tests/" not in f]
    else:
        raise SystemExit(f"runtime_mutants: unknown area {area!r} (src, blocks or lua)")
    return sorted(os.path.relpath(f, ROOT) for f in files)


def area_tests(area, file, all_tests):
    """The tests of the area's rule (no coverage map, or Lua): a block's own
    tests (the CMake folder it is in; for common/ every block's), the core's
    unit tests, or the tests of the Lua layer and the launcher."""
    if area == "blocks":
        # A folder without a CMakeLists.txt (common/) serves every block.
        own_dir = os.path.join(ROOT, os.path.dirname(file), "CMakeLists.txt")
        lists = [own_dir] if os.path.exists(own_dir) else glob.glob(os.path.join(ROOT, "runtime/blocks/*/CMakeLists.txt"))
        own = set()
        for cm in lists:
            own.update(re.findall(r"(?:ubx_add_c_test|add_test)\(\s*(?:NAME\s+)?(\w+)", open(cm).read()))
        return [t for t in all_tests if t in own]
    if area == "src":
        core = {os.path.basename(f)[:-2] for f in glob.glob(os.path.join(ROOT, "runtime/src/test_*.c"))}
        return [t for t in all_tests if t in core]
    # Lua: its own tests and the launcher's (the examples, the C unit tests
    # and the tools' tests run Lua only on the way to what they test).
    return [t for t in all_tests if t.startswith(("lua_", "launch_"))]


def load_equivalent():
    """id -> (line text, reason) from equivalent.txt: ID<TAB>TEXT<TAB>REASON."""
    out = {}
    if os.path.exists(EQUIVALENT):
        for line in open(EQUIVALENT):
            if line.strip() and not line.startswith("#"):
                mid, text, reason = line.rstrip("\n").split("\t", 2)
                out[mid] = (text, reason)
    return out


def mutants(area):
    equivalent, out = load_equivalent(), []
    for f in area_files(area):
        text = open(os.path.join(ROOT, f)).read()
        lines = text.splitlines()
        for m in mutants_of(f, text):
            eq = equivalent.get(m.id)
            if eq and eq[0] == lines[m.line - 1].strip():
                continue  # equivalent, with its reason in equivalent.txt
            out.append(m)
    return out


def select(area, all_mutants, sample, seed, slice_):
    """The mutants to run, in order. With a sample: all of them in a seeded
    random order; cmd_run stops when `sample` of them have counted (built
    and run), so a sample of N is N mutants that say something."""
    chosen = all_mutants
    if sample:
        # Ordered by a seeded hash of what the mutant is (file, line text,
        # column, change), not of its place in the list: a change elsewhere
        # leaves the sample as it was.
        def key(m):
            text = linecache.getline(os.path.join(ROOT, m.file), m.line).strip()
            return hashlib.sha256(f"{seed}|{m.file}|{text}|{m.col}|{m.op}|{m.new}".encode()).hexdigest()

        chosen = sorted(all_mutants, key=key)
    if slice_:
        k, n = (int(x) for x in slice_.split("/"))
        chosen = [m for i, m in enumerate(chosen) if i % n == k - 1]
    return chosen


def snapshot(build):
    """A copy of the work tree's sources and of the build folder, the lower
    layer of every mutant's overlay: edits made in the work tree while a
    run goes on do not reach it."""
    # Outside the work tree: overlayfs refuses a layer inside another.
    snap = tempfile.mkdtemp(prefix="ubx-mutation-snap.")
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT, check=True,
                           capture_output=True).stdout.split(b"\0")
    tar = subprocess.Popen(["tar", "-C", ROOT, "--null", "--ignore-failed-read", "-T", "-", "-cf", "-"],
                           stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    untar = subprocess.Popen(["tar", "-C", snap, "-xf", "-"], stdin=tar.stdout)
    tar.stdin.write(b"\0".join(f for f in files if f))
    tar.stdin.close()
    tar.stdout.close()
    untar.wait()
    tar.wait()
    rel = os.path.relpath(build, ROOT)
    subprocess.run(["cp", "-a", build, os.path.join(snap, rel)], check=True)
    return snap


def ctest_names(build):
    out = subprocess.run(["ctest", "--show-only=json-v1"], cwd=build, check=True, capture_output=True, text=True)
    return [t["name"] for t in json.loads(out.stdout)["tests"] if not NEVER.match(t["name"])]


def tests_for(area, m, cov, all_tests):
    if cov and area != "lua":
        per_line = cov["lines"].get(m.file, {}).get(str(m.line))
        if per_line is None and m.line not in set(cov.get("counted", {}).get(m.file, ())):
            per_line = cov["files"].get(m.file, [])
        chosen = [t for t in (per_line or []) if t in all_tests]
        # A test of the area's rule that failed in the coverage run has no
        # coverage data: it runs for every mutant it could kill.
        chosen += [t for t in area_tests(area, m.file, all_tests) if t in cov.get("failed", ()) and t not in chosen]
    else:
        chosen = area_tests(area, m.file, all_tests)
    times = cov["tests"] if cov else {}
    return sorted(chosen, key=lambda t: (times.get(t, 10.0), t))


def build_targets(build, file):
    """What a change of file makes ninja rebuild, no further: its objects and
    what links them, through static libraries (libubx, a module, a test program), or the files made
    from it (the Lua byte code). Programs linking libubx load it at run
    time: they are not relinked. None without ninja (the whole build)."""
    if not os.path.exists(os.path.join(build, "build.ninja")):
        return None

    def outputs(node):
        r = subprocess.run(["ninja", "-C", build, "-t", "query", node], capture_output=True, text=True)
        text = r.stdout.split("outputs:", 1)
        return [ln.strip() for ln in text[1].splitlines() if ln.strip()] if len(text) == 2 else []

    # Objects and static libraries lead on to what links them; a shared
    # library, a module, a program or a generated file is a target.
    targets, todo = set(), outputs(os.path.join(ROOT, file))
    while todo:
        out = todo.pop()
        if out.endswith((".o", ".a")):
            todo += outputs(out)
        elif not (out == "all" or out.endswith("/all")):  # a folder's every target: not needed
            targets.add(out)
    return sorted(targets)


RUNNING = []  # the mutant's namespace being run


def stop(*_):
    """SIGTERM: the running mutant's namespace goes (unshare --kill-child
    takes its processes along), then cmd_run's finally removes the snapshot."""
    for p in RUNNING:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    sys.exit(143)


def run_mutant(m, tests, build, snap, times, targets):
    lines = open(os.path.join(ROOT, m.file)).read().splitlines(keepends=True)
    with tempfile.NamedTemporaryFile("w", suffix=os.path.splitext(m.file)[1], delete=False) as f:
        f.writelines(m.apply(lines))
        mutant_path = f.name
    limit = int(max(20, 3 * max([times.get(t, 10.0) for t in tests] or [10.0])))
    budget = 600 + sum(limit + 15 for _ in tests)
    env = dict(os.environ, MUTANT_TARGETS=" ".join(targets) if targets else "")
    scratch = tempfile.mkdtemp(prefix="ubx-mutant.")
    # isolated.sh: PID, IPC and mount namespaces with a fresh /dev/shm and
    # /dev/mqueue, so a test killed at its limit leaves no log ring or queue
    # on the host (a later run would find it and say so).
    cmd = ["bash", os.path.join(ROOT, "runtime/tests/isolated.sh"),
           "bash", os.path.join(HERE, "in_overlay.sh"), ROOT, snap, scratch,
           "bash", os.path.join(HERE, "mutant_job.sh"), m.file, mutant_path, build, str(limit)] + tests
    start = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
                         env=env)
    RUNNING[:] = [p]
    try:
        out, _ = p.communicate(timeout=budget)
        status = {0: "survived", 10: "killed", 11: "timeout", 12: "build-error"}.get(p.returncode, "error")
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, 9)
        out, _ = p.communicate()
        status = "timeout"
    os.unlink(mutant_path)
    os.rmdir(scratch)  # the tmpfs on it went with the namespace
    return status, out.strip().splitlines()[-1:] if out.strip() else [], time.monotonic() - start


def cmd_run(a):
    build = os.path.abspath(a.build)
    results = a.results or os.path.join(MUT, "results", f"{a.area}.jsonl")
    os.makedirs(os.path.dirname(results), exist_ok=True)
    done = {}
    if os.path.exists(results):
        done = {r["id"]: r["status"] for r in map(json.loads, filter(str.strip, open(results)))}
    cov = json.load(open(a.map)) if a.map != "none" and os.path.exists(a.map) else None
    if a.map != "none" and not cov:
        print(f"runtime_mutants: no coverage map at {a.map}: the area's test rule selects", file=sys.stderr)
    all_tests = ctest_names(build)
    order = select(a.area, mutants(a.area), a.sample, a.seed, a.slice)
    if a.retest_survivors:
        # Survivors (and uncovered ones) again, with the tests and the
        # coverage map as they are now (the last record of
        # a mutant is the one reports read).
        retest = [m for m in order if done.get(m.id) in ("survived", "no-coverage")]
        for m in retest:
            del done[m.id]
        order = retest
        a.sample = 0
    counted = sum(done.get(m.id) in COUNTED for m in order)
    todo = [m for m in order if m.id not in done]
    if a.sample:
        todo = todo if counted < a.sample else []
    print(f"runtime_mutants: {a.area}: {len(todo) if not a.sample else max(0, a.sample - counted)} mutants to run "
          f"({len(done)} already in {os.path.relpath(results, ROOT)})", flush=True)
    if not todo:
        return 0
    a.counted_before = counted if a.sample else 0
    # The snapshot's build must be the sources' own: a stale test program
    # would judge the mutants with older tests.
    subprocess.run(["cmake", "--build", build], check=True, stdout=subprocess.DEVNULL)
    snap = snapshot(build)
    started = time.monotonic()
    signal.signal(signal.SIGTERM, stop)
    try:
        run_all(a, todo, cov, all_tests, build, snap, results)
    finally:
        shutil.rmtree(snap, ignore_errors=True)
    print(f"runtime_mutants: {a.area}: done in {time.monotonic() - started:.0f} s")
    return 0


def run_all(a, todo, cov, all_tests, build, snap, results):
    targets, counted = {}, a.counted_before
    with open(results, "a") as out:
        for i, m in enumerate(todo, 1):
            if a.sample and counted >= a.sample:
                break
            tests = tests_for(a.area, m, cov, all_tests)
            if not tests:
                status, detail, took = "no-coverage", [], 0.0
            else:
                if m.file not in targets:
                    targets[m.file] = build_targets(build, m.file)
                status, detail, took = run_mutant(m, tests, build, snap, cov["tests"] if cov else {}, targets[m.file])
            rec = {"id": m.id, "file": m.file, "line": m.line, "op": m.op, "old": m.old, "new": m.new,
                   "status": status, "detail": detail, "tests": len(tests), "seconds": round(took, 1)}
            counted += status in COUNTED
            out.write(json.dumps(rec) + "\n")
            out.flush()
            print(f"[{i}] {status:11} {m.id} {m.old.strip()!r} -> {m.new.strip()!r} ({took:.0f} s)", flush=True)


COUNTED = ("killed", "timeout", "survived", "no-coverage")


def latest(recs):
    """One record per mutant: its last (a re-test replaces the first)."""
    return list({r["id"]: r for r in recs}.values())


def score(recs):
    counted = [r for r in recs if r["status"] in COUNTED]
    detected = sum(r["status"] in ("killed", "timeout") for r in counted)
    return (100.0 * detected / len(counted) if counted else 0.0), detected, len(counted)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("area")
    r.add_argument("--sample", type=int, default=0)
    r.add_argument("--seed", type=int, default=13)
    r.add_argument("--slice")
    r.add_argument("--build", default=os.path.join(ROOT, "build"))
    r.add_argument("--map", default=os.path.join(ROOT, "build-cov", "mutation-map.json"))
    r.add_argument("--results")
    r.add_argument("--retest-survivors", action="store_true")
    ls = sub.add_parser("list")
    ls.add_argument("area")
    a = p.parse_args()
    if a.cmd == "run":
        return cmd_run(a)
    for m in mutants(a.area):
        print(f"{m.id}\t{m.old.strip()!r} -> {m.new.strip()!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
