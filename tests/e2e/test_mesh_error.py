#!/usr/bin/env python3
"""simulate --mesh-error (docs/cli.md): the discretisation-error estimate it prints is the largest
difference of the tip between the sweep and the same sweep on a mesh 2x finer, checked against
that second sweep run by hand and compared row by row from the two CSV files:
  1. 2D FE (the energy method) at --dof-density 20: the finer mesh is --dof-density 80;
  2. 3D FE (the energy method) at --layers 1: the finer mesh is --layers 2;
  3. 2D FE Maxwell stress at --layers 2 (the layers doubled with the density);
  4. refused as a usage error (exit 1) without --engine fe and with --arc-length.
usage: test_mesh_error.py MAGFOLD SOURCE_DIR WORKDIR"""
import csv
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
ROD = os.path.join(T.src, "tests", "engine", "fe3d", "rod-mss.xml")   # 8 x 1 x 2 mm, M along, field across
FIELDS = ["--field", "0:10:5"]


def tips(path):
    with open(os.path.join(T.work, path)) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head, body = rows[0], rows[1:]
    ix, iy = head.index("tip_x_mm"), head.index("tip_y_mm")
    return [(float(r[ix]), float(r[iy])) for r in body]


def case(name, coarse, fine):
    code, out, err = T.run("simulate", ROD, *FIELDS, *coarse, "--mesh-error", "-q", "-o", name + "-coarse.csv")
    T.check(code == 0, f"{name}: simulate --mesh-error exits 0 ({code}): {err}")
    m = re.search(r"Discretisation error estimate \(the sweep again on a mesh 2x finer, ([^)]*)\): tip up to (\S+) mm", out)
    T.check(m is not None, f"{name}: the estimate is printed: {out[-400:]}")
    if not m:
        return
    code, out2, err = T.run("simulate", ROD, *FIELDS, *fine, "-q", "-o", name + "-fine.csv")
    T.check(code == 0, f"{name}: the finer sweep by hand exits 0: {err}")
    a, b = tips(name + "-coarse.csv"), tips(name + "-fine.csv")
    want = max(math.hypot(p[0] - q[0], p[1] - q[1]) for p, q in zip(a, b))
    got = float(m.group(2))
    print(f"{name}: mesh {m.group(1)}: printed {got:.3g} mm, by hand {want:.4g} mm")
    # printed to 3 significant digits; the CSVs hold 10
    T.check(want > 0 and abs(got - want) <= 5e-3 * want + 1e-12, f"{name}: printed {got} mm, by hand {want} mm")


case("2d", ["--engine", "fe", "--dof-density", "20"], ["--engine", "fe", "--dof-density", "80"])
case("3d", ["--engine", "fe", "--dim", "3", "--layers", "1"], ["--engine", "fe", "--dim", "3", "--layers", "2"])
case("2d-mss", ["--engine", "fe", "--method", "mss", "--dof-density", "20", "--layers", "2"],
     ["--engine", "fe", "--method", "mss", "--dof-density", "80", "--layers", "4"])

code, _, err = T.run("simulate", ROD, "--mesh-error")
T.check(code == 1 and "--mesh-error needs --engine fe" in err, f"MEK refused with exit 1 ({code}): {err}")
code, _, err = T.run("simulate", ROD, "--engine", "fe", "--arc-length", "--mesh-error")
T.check(code == 1 and "--arc-length" in err, f"--arc-length refused with exit 1 ({code}): {err}")
sys.exit(T.done())
