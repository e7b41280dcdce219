#!/usr/bin/env python3
"""Meshing under a virtual-memory limit (ulimit -v): never a signal, always one clear line.

gmsh runs in a child process (pattern/mesh_isolate.c): an allocation failing inside gmsh
(std::bad_alloc out of its OpenMP region is std::terminate, SIGABRT) kills the child, and magfold
says so and exits 3 ("out of memory ... lower --dof-density"). The memory estimate refuses the
meshes it knows cannot fit (exit 2, the estimate and the limit). Finer interface and crease
refinements (--interface-factor / --crease-factor 0.05) need about 16 kB per structure node at
their first pass (1.06 GB peak for 66,469 nodes, measured), beyond the estimate's 1 kB: those
runs reach gmsh and fail there, which is what this test makes happen.
usage: test_meshmem.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check, run = T.check, T.run
acc4 = os.path.join(T.src, "patterns", "accordion4.xml")
MB = 1 << 20
outcomes = {}

cases = [(limit, ["--dof-density", "100", "--interface-factor", "0.05", "--crease-factor", "0.05"])
         for limit in (150, 200, 250, 300)]
cases += [(limit, ["--dof-density", "200"]) for limit in (250, 300, 330, 360)]
for limit, opts in cases:
    out = os.path.join(T.work, "m.msh")
    if os.path.exists(out):
        os.unlink(out)
    rc, so, se = run("mesh", acc4, "-o", "m.msh", *opts, timeout=120, address_space=limit * MB)
    lines = se.strip().splitlines()
    what = f"mesh {' '.join(opts)} under {limit} MB"
    check(isinstance(rc, int) and rc >= 0, f"{what}: an exit, not a signal or a time-out (got {rc}: {se.strip()[-300:]})")
    if rc == 0:
        check(os.path.exists(out) and "wrote" in so, f"{what}: exit 0 writes the mesh")
    else:
        clean = len(lines) == 1 and "lower --dof-density" in lines[0] and (
            (rc == 2 and "would have about" in lines[0]) or (rc == 3 and "out of memory" in lines[0]))
        check(clean, f"{what}: exit 2 (the estimate) or 3 (out of memory in gmsh), one line saying to lower "
                     f"--dof-density (got {rc}: {se.strip()[-400:]!r})")
        check(not os.path.exists(out), f"{what}: no mesh file after a failure")
    check(not [f for f in os.listdir(T.work) if ".tmp." in f], f"{what}: no temporary files")
    outcomes[rc] = outcomes.get(rc, 0) + 1
print("exit codes over the sweep:", dict(sorted(outcomes.items(), key=str)))
check(outcomes.get(3, 0) >= 1, "at least one run failed inside gmsh (the path this test is for)")

sys.exit(T.done())
