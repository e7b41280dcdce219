#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Checks of the independent MEK reference (mek_ref.py) against closed forms, before it
is trusted to judge the C engine.

  1. single hinge (patterns/single-hinge.xml): k theta = m B cos(theta), solved here by
     bisection, and the tip from the arc chord plus the rigid patch;
  2. the energy decomposition (local terms, gravity by mass downstream) equals the
     literal energy (positions walked along the chain) at random states, for every
     shipped open-chain pattern, and the complex-step gradient equals a central
     difference of the literal energy;
  3. every solved state of every shipped open-chain pattern is a stationary point of the
     literal energy, with a positive definite Hessian;
  4. the discrete rod (patterns/mae-rod.xml) against the hard-magnetic elastica
     theta'' + Lambda sin(phi - theta) = 0, theta(0) = 0, theta'(1) = 0: the elastica is
     solved here by shooting (RK4), checked against docs/data/hard_magnetic_elastica.csv
     to the table's printed digits, and the rod's tip-angle error must fall like 1/N^2.

    check_ref.py [--patterns DIR] [--reference FILE]
Exit status 0 when all checks pass.
"""
import argparse
import math
import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import mek_ref  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, "..", "..", "..", ".."))
FAIL = []


def check(cond, msg):
    print(("ok    " if cond else "FAIL  ") + msg)
    if not cond:
        FAIL.append(msg)


# ----------------------------------------------------------------------------- 1

def bisect(f, a, b, tol=1e-15):
    fa = f(a)
    for _ in range(200):
        m = 0.5 * (a + b)
        fm = f(m)
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
        if b - a < tol:
            break
    return 0.5 * (a + b)


def check_single_hinge(pdir):
    path = os.path.join(pdir, "single-hinge.xml")
    pat, ch, rows = mek_ref.run(path)
    p = pat.patches[0]
    L = p["at"]                                # the crease [0, at]
    k = pat.mat.E * pat.w * pat.h ** 3 / 12.0 / L
    m = p["len"] * p["t"] * pat.w * p["mat"].remanence
    ell = pat.L - p["at"]
    worst_a = worst_x = 0.0
    for BmT, folds, x, y, ang in rows:
        B = BmT * 1e-3
        th = bisect(lambda t: k * t - m * B * math.cos(t), 0.0, math.pi / 2)
        s = L * (math.sin(th / 2) / (th / 2) if th else 1.0)
        tx = s * math.cos(th / 2) + ell * math.cos(th)
        ty = s * math.sin(th / 2) + ell * math.sin(th)
        worst_a = max(worst_a, abs(folds[0] - math.degrees(th)), abs(ang - math.degrees(th)))
        worst_x = max(worst_x, abs(x - tx * 1e3), abs(y - ty * 1e3))
    B10 = 10e-3
    th10 = bisect(lambda t: k * t - m * B10 * math.cos(t), 0.0, math.pi / 2)
    print("      single hinge: m/k = %.6g rad/T; at 10 mT theta = %.6f deg (closed form)"
          % (m / k, math.degrees(th10)))
    check(worst_a < 1e-9, "single hinge: fold angle vs k theta = m B cos theta, max |d| = %.2e deg"
          % worst_a)
    check(worst_x < 1e-9, "single hinge: tip vs arc chord + patch, max |d| = %.2e mm" % worst_x)


# ----------------------------------------------------------------------------- 2, 3

def open_patterns(pdir):
    out = []
    for f in sorted(os.listdir(pdir)):
        if f.endswith(".xml"):
            if mek_ref.is_sheet(os.path.join(pdir, f)):
                continue  # sheets are the bar-and-hinge engine's
            pat = mek_ref.Pattern(os.path.join(pdir, f))
            if not pat.closed():
                out.append(os.path.join(pdir, f))
    return out


def check_decomposition(paths):
    rnd = random.Random(12345)
    for path in paths:
        name = os.path.basename(path)
        pat = mek_ref.Pattern(path)
        ch = mek_ref.Chain(pat, links=20 if pat.monolithic else 100)
        worst_e = worst_g = 0.0
        for trial in range(5):
            ch.B = rnd.uniform(0.0, 0.1)
            th = [rnd.uniform(-1.5, 1.5) for _ in range(ch.n)]
            e1, e2 = ch.energy(th), ch.literal_energy(th)
            scale = ch.kmax
            worst_e = max(worst_e, abs(e1 - e2) / scale)
            g, _, _ = ch.derivs(th)
            h = 1e-6
            for i in range(ch.n):
                tp = list(th); tp[i] += h
                tm = list(th); tm[i] -= h
                fd = (ch.literal_energy(tp) - ch.literal_energy(tm)) / (2 * h)
                worst_g = max(worst_g, abs(fd - g[i]) / scale)
        check(worst_e < 1e-12, "%s: local-term energy = literal energy (max |d|/k = %.1e)"
              % (name, worst_e))
        check(worst_g < 1e-7, "%s: complex-step gradient = FD of literal energy (max |d|/k = %.1e)"
              % (name, worst_g))


def check_stationary(paths):
    for path in paths:
        name = os.path.basename(path)
        pat = mek_ref.Pattern(path)
        ch = mek_ref.Chain(pat)
        res = mek_ref.solve_sweep(ch, [b * 1e-3 for b in pat.fields_mT])
        worst = 0.0
        pd = True
        for B, th in res:
            ch.B = B
            h = 1e-6
            for i in range(ch.n):
                tp = list(th); tp[i] += h
                tm = list(th); tm[i] -= h
                fd = (ch.literal_energy(tp) - ch.literal_energy(tm)) / (2 * h)
                worst = max(worst, abs(fd) / ch.kmax)
            _, dg, off = ch.derivs(th)
            if mek_ref.ldlt_tridiag(dg, off, 0.0) is None:
                pd = False
        check(worst < 1e-8 and pd,
              "%s: every solved state is a minimum of the literal energy (max |dE/dtheta|/k = %.1e rad, Hessian PD: %s)"
              % (name, worst, pd))


# ----------------------------------------------------------------------------- 4

def _shoot(Lam, phi, k0, n):
    """RK4 from s = 0 with theta = 0, theta' = k0: returns (theta'(1), theta(1), x(1), y(1))."""
    h = 1.0 / n
    t, w, x, y = 0.0, k0, 0.0, 0.0
    for _ in range(n):
        t1, w1 = w, -Lam * math.sin(phi - t)
        t2, w2 = w + 0.5 * h * w1, -Lam * math.sin(phi - (t + 0.5 * h * t1))
        t3, w3 = w + 0.5 * h * w2, -Lam * math.sin(phi - (t + 0.5 * h * t2))
        t4, w4 = w + h * w3, -Lam * math.sin(phi - (t + h * t3))
        # x' = cos theta, y' = sin theta on the same stages
        x += h / 6 * (math.cos(t) + 2 * math.cos(t + 0.5 * h * t1) +
                      2 * math.cos(t + 0.5 * h * t2) + math.cos(t + h * t3))
        y += h / 6 * (math.sin(t) + 2 * math.sin(t + 0.5 * h * t1) +
                      2 * math.sin(t + 0.5 * h * t2) + math.sin(t + h * t3))
        t += h / 6 * (t1 + 2 * t2 + 2 * t3 + t4)
        w += h / 6 * (w1 + 2 * w2 + 2 * w3 + w4)
    return w, t, x, y


_ELASTICA_CACHE = {}


def elastica(Lam, phi, n=4000):
    """Hard-magnetic elastica by shooting on theta'(0), continued in Lambda from 0 (the
    branch followed from the straight rod): returns (tip angle rad, x/L, y/L)."""
    key = (Lam, phi, n)
    if key in _ELASTICA_CACHE:
        return _ELASTICA_CACHE[key]
    k0 = 0.0
    steps = max(1, int(math.ceil(Lam / 0.25)))
    for j in range(1, steps + 1):
        lam = Lam * j / steps
        for _ in range(50):                       # Newton with a difference derivative
            f = _shoot(lam, phi, k0, 500 if j < steps else n)[0]
            dk = 1e-7 * max(1.0, abs(k0))
            fp = _shoot(lam, phi, k0 + dk, 500 if j < steps else n)[0]
            step = -f * dk / (fp - f)
            k0 += step
            if abs(step) < 1e-13 * max(1.0, abs(k0)):
                break
    _, t, x, y = _shoot(Lam, phi, k0, n)
    _ELASTICA_CACHE[key] = (t, x, y)
    return t, x, y


def read_reference(path):
    rows = []
    with open(path) as f:
        hdr = None
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            if hdr is None:
                hdr = line.split(",")
                continue
            rows.append(dict(zip(hdr, (float(v) for v in line.split(",")))))
    return rows


def check_elastica(pdir, refpath):
    ref = read_reference(refpath) if refpath else []
    print("      elastica reference: %s" % (refpath or "none"))
    worst = [0.0, 0.0]
    for r in ref:
        if r["phi_deg"] not in (45.0, 90.0, 135.0):
            continue
        t, x, y = elastica(r["Lambda"], math.radians(r["phi_deg"]))
        worst[0] = max(worst[0], abs(math.degrees(t) - r["tip_angle_deg"]))
        worst[1] = max(worst[1], abs(x - r["x_over_L"]), abs(y - r["y_over_L"]))
    check(not ref or (worst[0] <= 1.5e-3 and worst[1] <= 1.5e-4),
          "shooting elastica = reference table (phi 45/90/135): max |d angle| = %.1e deg, "
          "max |d x/L, y/L| = %.1e" % (worst[0], worst[1]))

    path = os.path.join(pdir, "mae-rod.xml")
    pat = mek_ref.Pattern(path)
    lam_per_T = 12 * pat.mat.remanence * pat.L ** 2 / (pat.mat.E * pat.h ** 2)
    print("      mae-rod: Lambda = %.6g per mT" % (lam_per_T * 1e-3))
    lams = [0.5, 1.0, 2.0, 3.0, 5.0, 10.0]
    exact = {lam: elastica(lam, math.pi / 2) for lam in lams}
    errs = {}
    for N in (25, 50, 100, 200):
        ch = mek_ref.Chain(pat, links=N)
        fields = [lam / lam_per_T for lam in lams]
        res = mek_ref.solve_sweep(ch, fields)
        e_ang = e_pos = 0.0
        for lam, (B, th) in zip(lams, res):
            _, x, y, a = ch.observe(th)
            t, xe, ye = exact[lam]
            e_ang = max(e_ang, abs(a - t))
            e_pos = max(e_pos, abs(x / pat.L - xe), abs(y / pat.L - ye))
        errs[N] = (e_ang, e_pos)
        print("      mae-rod N = %3d: max tip-angle error %.3e deg, max tip error %.3e L"
              % (N, math.degrees(e_ang), e_pos))
    for N in (50, 100, 200):
        ra = errs[N // 2][0] / errs[N][0]
        rp = errs[N // 2][1] / errs[N][1]
        check(3.6 < ra < 4.4 and 3.6 < rp < 4.4,
              "mae-rod: error ratio N=%d -> %d: tip angle %.3f, tip position %.3f (1/N^2 -> 4)"
              % (N // 2, N, ra, rp))
    ch = mek_ref.Chain(pat, links=100)
    t90 = [r for r in ref if r["phi_deg"] == 90.0 and r["Lambda"] <= 10.0]
    res = mek_ref.solve_sweep(ch, [r["Lambda"] / lam_per_T for r in t90])
    wa = wp = 0.0
    for r, (B, th) in zip(t90, res):
        _, x, y, a = ch.observe(th)
        wa = max(wa, abs(math.degrees(a) - r["tip_angle_deg"]))
        wp = max(wp, abs(x / pat.L - r["x_over_L"]), abs(y / pat.L - r["y_over_L"]))
    check(not t90 or (wa < 0.01 and wp < 2e-4),
          "mae-rod N = 100 vs reference table (phi 90, Lambda 0.5..10): max |d tip angle| = "
          "%.2e deg, max |d x/L, y/L| = %.1e" % (wa, wp))
    check(math.degrees(errs[100][0]) < 0.01,
          "mae-rod N = 100: tip angle within 0.01 deg of the elastica (%.2e deg)"
          % math.degrees(errs[100][0]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--patterns", default=os.path.join(ROOT, "patterns"))
    ap.add_argument("--reference", default=os.path.join(ROOT, "docs", "data", "hard_magnetic_elastica.csv"))
    a = ap.parse_args()
    check(os.path.exists(a.reference), "elastica table %s exists" % a.reference)
    check_single_hinge(a.patterns)
    paths = open_patterns(a.patterns)
    check_decomposition(paths)
    check_stationary(paths)
    check_elastica(a.patterns, a.reference if os.path.exists(a.reference) else None)
    print("%d failure(s)" % len(FAIL))
    return 1 if FAIL else 0


if __name__ == "__main__":
    sys.exit(main())
