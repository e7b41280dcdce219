#!/usr/bin/env python3
"""Meshing under a virtual-memory limit (ulimit -v): never a signal, always one clear line.

gmsh runs in a child process (pattern/mesh_isolate.c): an allocation failing inside gmsh
(std::bad_alloc out of its OpenMP region is std::terminate, SIGABRT) kills the child, and magfold
says so and exits 3 ("out of memory ... lower --dof-density"). The memory estimate refuses the
meshes it knows cannot fit (exit 2, the estimate and the limit), fine interface and crease
refinements included (their first pass needs about 0.2 (0.5 / f)^2 kB per structure node,
measured; the estimate takes 0.5 (0.5 / f)^2 kB). To reach gmsh's failure, the runs with
--interface-factor / --crease-factor 0.05 skip the estimate (MF_TEST_NO_MESH_ESTIMATE=1,
cli/main.c); one run without the switch shows the estimate refusing the same mesh.
usage: test_meshmem.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check = T.check


def run(*args, env=None, **kw):
    old = {k: os.environ.get(k) for k in (env or {})}
    os.environ.update(env or {})
    try:
        return T.run(*args, **kw)
    finally:
        for k, v in old.items():
            if v is None:
                del os.environ[k]
            else:
                os.environ[k] = v

acc4 = os.path.join(T.src, "patterns", "accordion4.xml")
MB = 1 << 20
outcomes = {}
died = 0

fine = ["--dof-density", "100", "--interface-factor", "0.05", "--crease-factor", "0.05"]
skip = {"MF_TEST_NO_MESH_ESTIMATE": "1"}
cases = [(limit, fine, skip) for limit in (150, 200, 250, 300)]
cases += [(limit, ["--dof-density", "200"], None) for limit in (250, 300, 330, 360)]
for limit, opts, env in cases:
    out = os.path.join(T.work, "m.msh")
    if os.path.exists(out):
        os.unlink(out)
    rc, so, se = run("mesh", acc4, "-o", "m.msh", *opts, env=env, timeout=120, address_space=limit * MB)
    lines = se.strip().splitlines()
    what = f"mesh {' '.join(opts)} under {limit} MB"
    check(isinstance(rc, int) and rc >= 0, f"{what}: an exit, not a signal or a time-out (got {rc}: {se.strip()[-300:]})")
    if rc == 0:
        check(os.path.exists(out) and "wrote" in so, f"{what}: exit 0 writes the mesh")
    else:
        one = lines[0] if len(lines) == 1 else ""
        clean = ((rc == 2 and "would have about" in one and "lower --dof-density" in one)
                 or (rc == 3 and "out of memory" in one and "gmsh died" in one and "lower --dof-density" in one)
                 or (rc == 3 and "out of memory" in one and "gmsh" in one and "could not be loaded" in one))
        check(clean, f"{what}: one line, exit 2 (the estimate: lower --dof-density) or 3 (out of memory: gmsh died, lower "
                     f"--dof-density; or gmsh could not be loaded) (got {rc}: {se.strip()[-400:]!r})")
        check(not os.path.exists(out), f"{what}: no mesh file after a failure")
    check(not [f for f in os.listdir(T.work) if ".tmp." in f], f"{what}: no temporary files")
    outcomes[rc] = outcomes.get(rc, 0) + 1
    died += rc == 3 and "gmsh died" in se
print("exit codes over the sweep:", dict(sorted(outcomes.items(), key=str)))
check(died >= 1, "at least one run failed inside gmsh (the path this test is for)")

# the estimate knows what the fine refinements cost: refused at once, with the estimate and the limit
rc, so, se = run("mesh", acc4, "-o", "m.msh", *fine, timeout=60, address_space=1000 * MB)
lines = se.strip().splitlines()
check(rc == 2 and len(lines) == 1 and "would have about 6.37e+04 structure nodes" in lines[0] and "ulimit -v" in lines[0]
      and "lower --dof-density" in lines[0], f"interface and crease factors 0.05 under 1000 MB: refused by the estimate "
      f"({rc}: {se.strip()!r})")

sys.exit(T.done())
