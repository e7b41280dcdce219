#!/usr/bin/env python3
"""magfold under a virtual-memory limit (ulimit -v): a clean exit, never a hang or a crash.

--version and a small MEK simulate must succeed at every limit (magfold maps about 95 MB of
shared libraries at start; gmsh's ~100 MB are loaded only when a mesh is made). A small FE
run either succeeds, is refused up front by the memory estimate (exit 2), or exits 3 with one
"out of memory" line: never a signal or a time-out.
usage: test_memlimit.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check, run = T.check, T.run
hinge = os.path.join(T.src, "patterns", "single-hinge.xml")
MB = 1 << 20

for limit in (150, 250, 350, 1000):
    rc, so, se = run("--version", timeout=30, address_space=limit * MB)
    check(rc == 0 and so.startswith("magfold "), f"--version under {limit} MB: exit 0 (got {rc}: {se.strip()[:200]})")
    rc, so, se = run("simulate", hinge, "--field", "0:20:10", "-o", f"mek{limit}.csv", timeout=60, address_space=limit * MB)
    check(rc == 0 and os.path.exists(os.path.join(T.work, f"mek{limit}.csv")),
          f"MEK simulate under {limit} MB: exit 0 and the CSV (got {rc}: {se.strip()[:200]})")
    rc, so, se = run("simulate", hinge, "--engine", "fe", "--field", "0:10:5", "-o", f"fe{limit}.csv", timeout=300,
                     address_space=limit * MB)
    lines = se.strip().splitlines()
    clean = (rc == 0 or (rc == 3 and len(lines) >= 1 and "out of memory" in lines[-1])
             or (rc == 2 and len(lines) == 1 and "lower --dof-density" in lines[0]))
    check(clean, f"FE simulate under {limit} MB: exit 0, exit 2 refusing with the memory estimate, or exit 3 saying "
                 f"out of memory (got {rc}: {se.strip()[-300:]})")
    if limit >= 250:
        check(rc == 0, f"FE simulate of a single hinge fits in {limit} MB (got {rc})")

# pictures under a tightening limit: either the complete picture (the same bytes as without a
# limit) and exit 0, or exit 3 "out of memory" and no picture that lost curves: never "wrote"
# over a partial picture. A picture is refused before drawing when less than 8 MB are left
# (io/plot_util.c: libraries that crash instead of failing below that). The range brackets where cairo's allocations start to fail (about 101-105 MB
# here, with ~95 MB of libraries mapped; below that the loader itself cannot start magfold,
# exit 127); every limit in it must be clean.
acc4 = os.path.join(T.src, "patterns", "accordion4.xml")
rc, so, se = run("simulate", acc4, "--field", "0:200:20", "--plot", "full.png", "--shape", "full-shape.png")
with open(os.path.join(T.work, "full.png"), "rb") as f:
    full = f.read()
outcomes = {"written": 0, "refused": 0}
for limit in range(90, 132, 2):
    png = os.path.join(T.work, "lim.png")
    if os.path.exists(png):
        os.unlink(png)
    rc, so, se = run("simulate", acc4, "--field", "0:200:20", "--plot", "lim.png", "--shape", "lim-shape.png",
                     timeout=60, address_space=limit * MB)
    if rc == 0:
        with open(png, "rb") as f:
            check(f.read() == full and "wrote lim.png" in so, f"plot under {limit} MB: exit 0 with the complete picture")
        outcomes["written"] += 1
    else:
        lines = se.strip().splitlines()
        # the fold plot may be complete when the shape picture after it is refused: then it is
        # the full picture (written before the failure, as converged rows are), never a part
        partial = os.path.exists(png) and open(png, "rb").read() != full
        check(rc in (3, 127) and not partial and (rc == 127 or "out of memory" in lines[-1]),
              f"plot under {limit} MB: exit 3 'out of memory' and no partial picture (got {rc}: {se.strip()[-200:]})")
        outcomes["refused"] += 1
    check(not [f for f in os.listdir(T.work) if ".tmp." in f], f"plot under {limit} MB: no temporary files")
print(f"pictures under 90-130 MB: {outcomes['written']} complete, {outcomes['refused']} refused")

sys.exit(T.done())
