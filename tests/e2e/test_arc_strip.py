#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""simulate --arc-length on a strip: patterns/snap-strip.xml traced through its two limit points.

The limit fields and angles printed are checked against the strip's equilibrium curve written
here from the model statement (docs/physics.md): the crease (rest length Lc, bending stiffness
k = E I / Lc, axial strain s with energy 1/2 E A Lc s^2), the rigid patch of length ell at the
angle t (the fold), the moment m along the patch, the field B along +y, gravity along -y on the
crease's mass at its chord's midpoint and on the patch's and the substrate's masses at their
centres; the end held at x = L - d gives s(t) in closed form, leaving one degree of freedom:
  Pi(t; B) = 1/2 k t^2 + 1/2 E A Lc s(t)^2 - m B sin t + g sum m_q y_q(t),
  B(t) = P'(t) / (m cos t) on the equilibrium curve (P: Pi at B = 0, P' by the complex step);
the limit points are the extrema of B(t). Then the FE energy method on the same pattern (its own
limit fields, against its own field continuation) and the Maxwell-stress method's refusal.
usage: test_arc_strip.py MAGFOLD SOURCE_DIR WORKDIR"""
import cmath
import csv
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check, run = T.check, T.run
pat = os.path.join(T.src, "patterns", "snap-strip.xml")

# patterns/snap-strip.xml in SI units
L, Lc, ell, d, h, w, hp = 30e-3, 10e-3, 20e-3, 0.2e-3, 1e-3, 10e-3, 1e-3
E, rho_s, rho_p, M, g = 1e6, 1040.0, 2354.0, 60000.0, 9.81
k, Ks, m = E * w * h ** 3 / 12 / Lc, E * w * h * Lc, M * ell * hp * w
m_crease, m_patch, m_sub = rho_s * w * h * Lc, rho_p * ell * hp * w, rho_s * w * h * ell


def sinc(u):
    return 1 - u * u / 6 if abs(u) < 1e-8 else cmath.sin(u) / u


def strain(t):
    """s(t) on the end constraint Lc (1 + s) sin(t)/t + ell cos(t) = L - d"""
    return (L - d - ell * cmath.cos(t)) / (Lc * sinc(t)) - 1


def energy0(t):
    """Pi at B = 0 on the constraint (complex t for the complex step)"""
    s = strain(t)
    chord = Lc * (1 + s) * sinc(t / 2)
    cy = chord * cmath.sin(t / 2)                                # the crease's chord, y
    y_patch = cy + 0.5 * ell * cmath.sin(t) + 0.5 * (h + hp) * cmath.cos(t)  # centre, top face
    y_sub = cy + 0.5 * ell * cmath.sin(t)
    grav = g * (m_crease * 0.5 * cy + m_patch * y_patch + m_sub * y_sub)
    return 0.5 * k * t * t + 0.5 * Ks * s * s + grav


def B_of(t):
    dP = energy0(complex(t, 1e-30)).imag / 1e-30
    return dP / (m * math.cos(t))


def extrema(a, b, step):
    out = []
    ts = [a + i * step for i in range(int((b - a) / step) + 1)]
    Bs = [B_of(t) for t in ts]
    for i in range(1, len(ts) - 1):
        if (Bs[i] - Bs[i - 1]) * (Bs[i + 1] - Bs[i]) < 0:
            lo, hi = ts[i - 1], ts[i + 1]
            for _ in range(200):                                # golden section on +-B
                sgn = 1 if Bs[i] > Bs[i - 1] else -1
                x1, x2 = hi - 0.618034 * (hi - lo), lo + 0.618034 * (hi - lo)
                if sgn * B_of(x1) > sgn * B_of(x2):
                    hi = x2
                else:
                    lo = x1
            t = 0.5 * (lo + hi)
            out.append((B_of(t) * 1e3, math.degrees(t)))
    return out


ext = extrema(-0.3, 0.3, 1e-4)
rc, so, se = run("simulate", pat, "--arc-length", "-o", "snap-strip-arc.csv", "-q")
check(rc == 0, f"snap-strip --arc-length exits 0 ({rc}: {se})")
lims = re.findall(r"^limit point \d at B = (\S+) mT .*fold1 (\S+) deg$", so, re.M)
got = [(float(b), float(t)) for b, t in lims]
print("landscape: limit points (B mT, fold deg) %s; printed %s" % ([(round(b, 6), round(t, 5)) for b, t in ext], got))
check(len(ext) == 2 and len(got) == 2, f"two limit points printed ({len(got)}) and two extrema of B(t) ({len(ext)})")
if len(ext) == 2 and len(got) == 2:
    # printed with 6 significant digits (%.6g mT) and 4 decimals (deg): rounding only
    check(all(abs(a[0] / b[0] - 1) < 1e-5 for a, b in zip(got, ext)), f"limit fields {got} vs the landscape's {ext}")
    check(all(abs(a[1] - b[1]) < 1e-3 for a, b in zip(got, ext)), f"limit angles {got} vs the landscape's {ext}")
    check(ext[0][0] > 0 > ext[1][0], "the snap up at a positive field, the snap back at a negative one")
m_pts = re.search(r"^arc-length path: (\d+) points in path order, 2 limit points, (\d+) unstable points$", so, re.M)
check(m_pts is not None, "the path's summary line: " + so[-300:])
path = os.path.join(T.work, "snap-strip-arc.csv")
if rc == 0 and os.path.exists(path):
    with open(path) as f:
        lines = f.read().splitlines()
    check(lines[0].startswith("#") and "arc-length path: rows in path order" in lines[0], "the CSV says it is a path: " + lines[0])
    rows = list(csv.reader(l for l in lines if not l.startswith("#")))
    head, body = rows[0], [[float(x) for x in r] for r in rows[1:]]
    check(head == ["B_mT", "fold1_deg", "tip_x_mm", "tip_y_mm", "tip_angle_deg", "disp_mm", "force_mN"], f"columns {head}")
    Bs = [r[0] for r in body]
    check(m_pts is not None and len(body) == int(m_pts.group(1)), f"{len(body)} CSV rows, one per path point")
    check(Bs[0] == 0 and Bs[-1] == 40, f"the path runs from 0 to 40 mT ({Bs[0]}, {Bs[-1]})")
    back = sum(1 for a, b in zip(Bs, Bs[1:]) if b < a)
    check(back >= 5 and min(Bs) < -10, f"the rows go back in field past the first limit point ({back} steps, down to {min(Bs)} mT)")
    for b, t in got:                                            # the limit points are rows of their own
        check(any(abs(r[0] / b - 1) < 1e-5 and abs(r[1] - t) < 1e-3 for r in body), f"a CSV row at the limit point {b} mT")
    check(all(abs(r[2] - 29.8) < 1e-8 for r in body), "the end stays at x = 29.8 mm on every row")

# The FE energy method through the same driver (fe.arc checks the path itself); 16 nodes/mm^2 as
# there. Its limit fields are the FE's own: checked against the FE's field continuation, which
# must stay on the lower branch up to the first limit field and be past the snap one step later.
fe = ("--engine", "fe", "--dof-density", "16")
rc, so, se = run("simulate", pat, "--arc-length", *fe, "-o", "snap-strip-fe-arc.csv", "-q")
check(rc == 0, f"snap-strip --arc-length --engine fe exits 0 ({rc}: {se})")
lims = [(float(b), float(t)) for b, t in re.findall(r"^limit point \d at B = (\S+) mT .*fold1 (\S+) deg$", so, re.M)]
print("FE: limit points (B mT, fold deg) %s" % lims)
check(len(lims) == 2 and lims[0][0] > lims[1][0] and lims[0][1] < lims[1][1],
      f"FE: two limit points, the snap up at the higher field and the lower fold ({lims})")
check(re.search(r"^arc-length path: \d+ points in path order, 2 limit points, \d+ unstable points$", so, re.M) is not None,
      "FE: the path's summary line: " + so[-300:])
path = os.path.join(T.work, "snap-strip-fe-arc.csv")
if rc == 0 and os.path.exists(path) and len(lims) == 2:
    with open(path) as f:
        body = [[float(x) for x in r] for r in list(csv.reader(l for l in f if not l.startswith("#")))[1:]]
    check(body[0][0] == 0 and body[-1][0] == 40, f"FE: the path runs from 0 to 40 mT ({body[0][0]}, {body[-1][0]})")
    for b, t in lims:
        check(any(abs(r[0] / b - 1) < 1e-5 and abs(r[1] - t) < 1e-3 for r in body), f"FE: a CSV row at the limit point {b} mT")
    check(all(abs(r[2] - 29.8) < 1e-8 for r in body), "FE: the end stays at x = 29.8 mm on every row")
    rc, so, se = run("simulate", pat, *fe, "--field", "0:40:0.25", "-o", "snap-strip-fe-sweep.csv", "-q")
    with open(os.path.join(T.work, "snap-strip-fe-sweep.csv")) as f:
        sweep = [[float(x) for x in r] for r in list(csv.reader(l for l in f if not l.startswith("#")))[1:]]
    (B1, t1), (B2, t2) = lims
    below = [r for r in sweep if r[0] < B1]
    past = [r for r in sweep if r[0] >= B1]
    check(rc == 0 and all(r[1] < t1 for r in below) and past and past[0][0] - B1 <= 0.25 and past[0][1] > t2,
          f"FE field continuation: the lower branch up to {B1} mT, past the snap at {past[0][:2] if past else None}")
    check(abs(sweep[-1][1] - body[-1][1]) < 1e-6, f"FE: the sweep and the path agree at 40 mT ({sweep[-1][1]}, {body[-1][1]} deg)")
rc, so, se = run("simulate", pat, "--arc-length", "--engine", "fe", "--method", "mss")
check(rc == 2 and "no consistent tangent in B" in se, f"--engine fe --method mss refuses --arc-length with exit 2 ({rc}: {se})")
sys.exit(T.done())
