#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Cross-check `magfold simulate` (MEK engine) against the independent reference.

    compare.py --magfold PATH/TO/magfold PATTERN.xml [--workdir DIR] [--links N]
               [--angle-tol 0.05] [--tip-tol 1e-3]

Runs `magfold simulate PATTERN -o DIR/<name>.magfold.csv`, solves the same pattern with
mek_ref.py, and compares every fold angle and the tip angle (degrees) and the tip
position (mm) row by row.  Prints the largest difference of each column and where it
occurs; exits 0 when everything agrees within the tolerances, 1 when not, 2 when
magfold fails or its output cannot be read, 77 when the pattern is a closed chain
(not in the reference's scope).
"""
import argparse
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import mek_ref  # noqa: E402

SKIP = 77


def read_csv(path):
    hdr, rows = None, []
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            cells = [c.strip() for c in s.split(",")]
            if hdr is None:
                hdr = cells
                continue
            row = {}
            for h, c in zip(hdr, cells):
                row[h] = float(c) if c != "" else float("nan")
            rows.append(row)
    if hdr is None:
        raise ValueError("%s: no header" % path)
    return hdr, rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("pattern")
    ap.add_argument("--magfold", required=True)
    ap.add_argument("--workdir", default=".")
    ap.add_argument("--links", type=int, default=100)
    ap.add_argument("--angle-tol", type=float, default=0.05, help="degrees")
    ap.add_argument("--tip-tol", type=float, default=1e-3, help="mm")
    a = ap.parse_args(argv)

    name = os.path.splitext(os.path.basename(a.pattern))[0]
    pat = mek_ref.Pattern(a.pattern)
    if pat.closed():
        print("%s: closed chain (clamp at the end or prescribed displacement): skipped" % name)
        return SKIP

    os.makedirs(a.workdir, exist_ok=True)
    out_c = os.path.join(a.workdir, name + ".magfold.csv")
    out_r = os.path.join(a.workdir, name + ".ref.csv")
    if os.path.exists(out_c):
        os.remove(out_c)
    cmd = [a.magfold, "simulate", a.pattern, "-o", out_c]
    if a.links != 100:
        cmd += ["--links", str(a.links)]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    if p.returncode != 0:
        print("%s: `%s` exited with %d\n%s%s" % (name, " ".join(cmd), p.returncode, p.stdout, p.stderr))
        return 2
    try:
        hdr_c, rows_c = read_csv(out_c)
    except (OSError, ValueError) as e:
        print("%s: cannot read magfold output: %s" % (name, e))
        return 2

    _, ch, rows = mek_ref.run(a.pattern, a.links)
    nfold = 0 if pat.monolithic else ch.n
    with open(out_r, "w") as f:
        mek_ref.write_csv(rows, nfold, f)
    hdr_r, rows_r = read_csv(out_r)

    fails = []
    missing = [h for h in hdr_r if h not in hdr_c]
    if missing:
        fails.append("magfold output lacks columns %s (has %s)" % (missing, hdr_c))
    extra_folds = [h for h in hdr_c if h.startswith("fold") and h.endswith("_deg") and h not in hdr_r]
    if extra_folds:
        fails.append("magfold output has fold columns the reference does not: %s" % extra_folds)
    if len(rows_c) != len(rows_r):
        fails.append("row count: magfold %d, reference %d" % (len(rows_c), len(rows_r)))

    print("%s: %d rows, %d creases%s; tolerances %.3g deg, %.3g mm"
          % (name, len(rows_r), nfold, " (rod, %d links)" % a.links if pat.monolithic else "",
             a.angle_tol, a.tip_tol))
    cols = [h for h in hdr_r if h != "B_mT" and h in hdr_c]
    worst = {h: (0.0, None, None, None) for h in cols}
    nrows = min(len(rows_c), len(rows_r))
    for i in range(nrows):
        rc, rr = rows_c[i], rows_r[i]
        if abs(rc["B_mT"] - rr["B_mT"]) > 1e-9 * max(1.0, abs(rr["B_mT"])):
            fails.append("row %d: B_mT magfold %.12g, reference %.12g" % (i + 1, rc["B_mT"], rr["B_mT"]))
            continue
        for h in cols:
            d = abs(rc[h] - rr[h])
            if math.isnan(d):
                d = float("inf")
            if d > worst[h][0] or worst[h][1] is None:
                worst[h] = (d, rr["B_mT"], rc[h], rr[h])
    for h in cols:
        d, B, vc, vr = worst[h]
        tol = a.tip_tol if h in ("tip_x_mm", "tip_y_mm") else a.angle_tol
        bad = not (d <= tol)
        print("  %-14s max |diff| %.3e at B = %s mT (magfold %.10g, reference %.10g)%s"
              % (h, d, "%g" % B if B is not None else "-", vc if vc is not None else float("nan"),
                 vr if vr is not None else float("nan"), "  FAIL" if bad else ""))
        if bad:
            fails.append("%s differs by %.3e at B = %g mT: magfold %.10g, reference %.10g"
                         % (h, d, B, vc, vr))
    if fails:
        print("%s: DISAGREE" % name)
        for f in fails:
            print("  " + f)
        return 1
    print("%s: agree" % name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
