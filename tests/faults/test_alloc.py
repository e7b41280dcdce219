#!/usr/bin/env python3
"""Every allocation of a run fails in turn (the mf_malloc hook through MF_TEST_ALLOC_FAIL=n, cli/main.c):
the run either completes with every picture the same bytes as without a failure, or exits 3
"out of memory" with no picture that lost anything: a picture reported as written ("wrote X")
is complete, and none is left partial or as a temporary file. Never a signal.
usage: test_alloc.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check = T.check
acc4 = os.path.join(T.src, "patterns", "accordion4.xml")
rec = T.write("rec.csv", "B_mT,fold1_deg,fold2_deg\n0,-0.7,-0.9\n20,2.1,-8.2\n40,4.8,-15.3\n60,7.9,-21.6\n80,10.7,-27.8\n")


def run(args, env):
    old = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        return T.run(*args, timeout=60)
    finally:
        for k, v in old.items():
            if v is None:
                del os.environ[k]
            else:
                os.environ[k] = v


def clear(pics):
    for p in pics:
        if os.path.exists(os.path.join(T.work, p)):
            os.unlink(os.path.join(T.work, p))


def read(p):
    with open(os.path.join(T.work, p), "rb") as f:
        return f.read()


# (arguments, pictures, stride): a fit makes about 1,100 allocations, most of them the same ones
# once per model evaluation: every 7th of them, and every one of its last 40 (the picture's)
commands = [
    (["simulate", acc4, "--field", "0:200:20", "--plot", "folds.png", "--shape", "shape.png", "--plot-folds", "f.svg"],
     ["folds.png", "shape.png", "f.svg"], 1),
    (["fit", acc4, "rec.csv", "--param", "E", "--plot", "fit.png"], ["fit.png"], 7),
    # the 3D viewer page of a strip (every 5th allocation, every one of the last 40) and of a sheet
    # (stride 0: only the page's own allocations, the run's last ones; a failure inside the sheet's
    # solve keeps the rows converged so far, and their page is another one)
    (["simulate", acc4, "--field", "0:200:20", "--html", "view.html"], ["view.html"], 5),
    (["simulate", os.path.join(T.src, "patterns", "miura-sheet.xml"), "--html", "miura.html"], ["miura.html"], 0),
]
totals = {"runs": 0, "complete": 0, "refused": 0}
for args, pics, stride in commands:
    clear(pics)
    rc, so, se = run(args, {"MF_TEST_ALLOC_COUNT": "1"})
    m = re.search(r"allocations: (\d+)", se)
    check(rc == 0 and m, f"{args[0]}: the run without a failure ({rc}: {se.strip()[-200:]})")
    if not m:
        continue
    n_alloc = int(m.group(1))
    full = {p: read(p) for p in pics}
    if stride:
        todo = set(range(1, n_alloc + 2, stride)) | set(range(max(1, n_alloc - 40), n_alloc + 2))
    else:                                            # the allocations the last option (2 arguments) adds
        rc0, so0, se0 = run(args[:-2], {"MF_TEST_ALLOC_COUNT": "1"})
        m0 = re.search(r"allocations: (\d+)", se0)
        check(rc0 == 0 and m0, f"{args[0]}: the run without {args[-2]} ({rc0})")
        todo = set(range(int(m0.group(1)) + 1, n_alloc + 2)) if m0 else set()
    for n in sorted(todo):
        clear(pics)
        rc, so, se = run(args, {"MF_TEST_ALLOC_FAIL": str(n)})
        what = f"{args[0]} with allocation {n} of {n_alloc} failing"
        totals["runs"] += 1
        check(isinstance(rc, int) and rc >= 0, f"{what}: an exit, not a signal or a time-out ({rc})")
        lines = se.strip().splitlines()
        if rc == 0:
            totals["complete"] += 1
            for p in pics:
                ok = os.path.exists(os.path.join(T.work, p)) and read(p) == full[p] and f"wrote {p}" in so
                check(ok, f"{what}: exit 0, so {p} is written and complete")
        else:
            totals["refused"] += 1
            check(rc == 3 and lines and "out of memory" in lines[-1],
                  f"{what}: exit 3 with 'out of memory' last (got {rc}: {se.strip()[-300:]!r})")
            for p in pics:
                there = os.path.exists(os.path.join(T.work, p))
                check(not there or read(p) == full[p], f"{what}: {p} is complete or absent")
                check(f"wrote {p}" not in so or (there and read(p) == full[p]), f"{what}: 'wrote {p}' only for a complete picture")
        check(not [f for f in os.listdir(T.work) if ".tmp." in f], f"{what}: no temporary files")
print(f"allocation failures: {totals['runs']} runs, {totals['complete']} complete, {totals['refused']} refused")

sys.exit(T.done())
