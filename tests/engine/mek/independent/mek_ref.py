#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Independent reference implementation of magfold's MEK model (docs/physics.md).

Written from the model statement only, without looking at the C engine, to cross-check
it.  Pure Python 3, standard library only.

    mek_ref.py PATTERN.xml [-o OUT.csv] [--links N] [--field FROM:TO:STEP]
    mek_ref.py --classify PATTERN.xml        # prints "open", "closed" or "sheet"

Output: the CSV of `magfold simulate` (docs/recording-format.md): B_mT, fold<k>_deg, tip_x_mm, tip_y_mm,
tip_angle_deg.  Closed chains (clamp at the end, prescribed displacement) are out of scope:
the program exits with status 3 for them.

Method (deliberately different from the C engine's analytic Newton):
  * the energy is written as a sum of local terms, each depending on one angle or on two
    neighbouring angles (gravity is redistributed by "mass downstream of a piece", so the
    Hessian is exactly tridiagonal);
  * first derivatives of every local term by the complex-step method (exact to rounding),
    second derivatives by central differences of complex-step first derivatives;
  * damped Newton (Levenberg shift until the tridiagonal LDL^T pivots are positive,
    backtracking line search on the energy), converged to a scaled gradient of 1e-13;
  * continuation from the flat state at zero field through the sweep, with adaptive
    field sub-steps limiting the largest angle change per sub-step to 0.05 rad.
A literal energy (positions walked along the chain, masses summed at their centres) is
kept as well: check_ref.py verifies the decomposition against it.
"""
import argparse
import cmath
import math
import sys
import xml.etree.ElementTree as ET

UNITS = {"mm": 1e-3, "m": 1.0, "cm": 1e-2, "um": 1e-6, "\u00b5m": 1e-6, "micron": 1e-6,
         "in": 0.0254, "inch": 0.0254}
CSTEP = 1e-30     # complex step
FSTEP = 1e-5      # real step for the second derivatives (rad)


class PatternError(Exception):
    pass


# ----------------------------------------------------------------------------- parsing

def _floats(text, n, what):
    try:
        v = [float(t) for t in text.replace(",", " ").split()]
    except (AttributeError, ValueError):
        raise PatternError("%s: expected %d numbers, got %r" % (what, n, text))
    if n is not None and len(v) != n:
        raise PatternError("%s: expected %d numbers, got %r" % (what, n, text))
    return v


def _unit(v, what):
    n = math.hypot(v[0], v[1])
    if n == 0:
        raise PatternError("%s: zero vector" % what)
    return (v[0] / n, v[1] / n)


def _attr(el, name, default=None, required=False):
    v = el.get(name)
    if v is None:
        if required:
            raise PatternError("<%s> needs attribute %s" % (el.tag, name))
        return default
    return v


class Material:
    def __init__(self, el):
        self.id = _attr(el, "id", required=True)
        self.model = _attr(el, "model", required=True)
        if self.model in ("neo-hookean", "linear-elastic"):
            self.E = float(_attr(el, "E", required=True))
        elif self.model == "mooney-rivlin":
            # small-strain Young's modulus of an incompressible Mooney-Rivlin solid:
            # shear modulus 2(C10+C01), E = 3 G = 6 (C10 + C01)
            self.E = 6.0 * (float(_attr(el, "C10", required=True)) +
                            float(_attr(el, "C01", required=True)))
        else:
            raise PatternError("material %s: unknown model %r" % (self.id, self.model))
        self.density = float(_attr(el, "density", "0"))
        self.remanence = float(_attr(el, "remanence", "0"))


def is_sheet(path):
    """True for a <sheet> pattern: a crease pattern in 3D, outside the strip MEK's scope."""
    return ET.parse(path).getroot().find("sheet") is not None


class Pattern:
    """The parts of a version-1 strip pattern the MEK needs, in SI units."""

    def __init__(self, path):
        self.path = path
        root = ET.parse(path).getroot()
        if root.tag != "pattern":
            raise PatternError("root element is <%s>, expected <pattern>" % root.tag)
        if root.get("version", "1") != "1":
            raise PatternError("pattern version %s not supported" % root.get("version"))
        units = root.get("units", "mm")
        if units not in UNITS:
            raise PatternError("unknown units %r" % units)
        u = UNITS[units]
        self.name = root.get("name", "")
        self.materials = {}
        for el in root.findall("material"):
            m = Material(el)
            self.materials[m.id] = m
        strip = root.find("strip")
        if strip is None:
            raise PatternError("no <strip>")
        self.L = float(_attr(strip, "length", required=True)) * u
        self.h = float(_attr(strip, "thickness", required=True)) * u
        self.w = float(_attr(strip, "width", required=True)) * u
        self.mat = self.materials[_attr(strip, "material", required=True)]
        mag = strip.get("magnetization")
        self.strip_mag = _unit(_floats(mag, 2, "strip magnetization"), "strip magnetization") \
            if mag is not None else None
        self.clamp_start = any(c.get("at") == "start" for c in strip.findall("clamp"))
        self.clamp_end = any(c.get("at") == "end" for c in strip.findall("clamp"))
        self.displace = strip.find("displace") is not None or root.find("displace") is not None
        self.patches = []
        for el in strip.findall("patch"):
            pm = self.materials[_attr(el, "material", required=True)]
            face = el.get("face", "top")
            if face not in ("top", "bottom"):
                raise PatternError("patch face %r" % face)
            self.patches.append(dict(
                at=float(_attr(el, "at", required=True)) * u,
                len=float(_attr(el, "length", required=True)) * u,
                t=float(_attr(el, "thickness", required=True)) * u,
                face=face, mat=pm,
                e=_unit(_floats(_attr(el, "magnetization", required=True), 2,
                                "patch magnetization"), "patch magnetization")))
        self.patches.sort(key=lambda p: p["at"])
        field = root.find("field")
        if field is None:
            raise PatternError("no <field>")
        self.d = _unit(_floats(_attr(field, "direction", required=True), 2, "field direction"),
                       "field direction")
        if field.get("values") is not None:
            self.fields_mT = _floats(field.get("values"), None, "field values")
        else:
            f0, f1, st = _floats(_attr(field, "sweep", required=True), 3, "field sweep")
            self.fields_mT = sweep(f0, f1, st)
        grav = root.find("gravity")
        self.g = tuple(_floats(grav.get("vector"), 2, "gravity vector")) if grav is not None \
            else (0.0, 0.0)
        self.monolithic = self.mat.remanence != 0.0 and not self.patches

    def closed(self):
        return self.clamp_end or self.displace


def sweep(f0, f1, step):
    if step == 0:
        raise PatternError("field sweep step 0")
    step = abs(step) if f1 >= f0 else -abs(step)
    n = int(math.floor((f1 - f0) / step + 1e-9)) + 1
    return [f0 + i * step for i in range(n)]


# ----------------------------------------------------------------------------- geometry

def sinc(x):
    if abs(x) < 1e-4:
        x2 = x * x
        return 1.0 - x2 / 6.0 + x2 * x2 / 120.0
    return cmath.sin(x) / x if isinstance(x, complex) else math.sin(x) / x


def chord(L, a, b):
    """Chord of a circular arc of length L whose tangent turns from a to b."""
    s = L * sinc(0.5 * (b - a))
    m = 0.5 * (a + b)
    return (s * cmath.cos(m), s * cmath.sin(m))


def unitv(t):
    return (cmath.cos(t), cmath.sin(t))


def rot(t, v):
    c, s = cmath.cos(t), cmath.sin(t)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1])


# ----------------------------------------------------------------------------- the chain

class Chain:
    """Energy of the MEK chain as a sum of local terms.

    self.terms: list of (indices, f) with indices a tuple of one or two unknown indices
    (or an empty-start crease whose left angle is the clamp's 0) and f taking the angles
    of those unknowns (complex-safe)."""

    def __init__(self, pat, links=100):
        if pat.closed():
            raise PatternError("closed chain (clamp at the end or prescribed displacement)")
        if not pat.clamp_start:
            raise PatternError("open chain without a start clamp")
        self.pat = pat
        self.terms = []
        self.B = 0.0
        if pat.monolithic:
            self._build_rod(pat, links)
        else:
            self._build_patched(pat)

    # -- patterned strip
    def _build_patched(self, pat):
        P = pat.patches
        if not P:
            raise PatternError("strip with neither patches nor remanence")
        E, w, hs, rs = pat.mat.E, pat.w, pat.h, pat.mat.density
        EI = E * w * hs ** 3 / 12.0
        n = len(P)
        self.n = n
        creases = []          # (x0, x1)
        x = 0.0
        for p in P:
            if p["at"] < x - 1e-12:
                raise PatternError("patches overlap")
            creases.append((x, p["at"]))
            x = p["at"] + p["len"]
        if x > pat.L + 1e-12:
            raise PatternError("last patch beyond the strip end")
        flap = pat.L - x
        self.creases = [(a, b, b - a, EI / (b - a)) for a, b in creases]
        for a, b, Lk, kk in self.creases:
            if Lk <= 0:
                raise PatternError("zero-length crease at x = %g m" % a)
        self.kmax = max(c[3] for c in self.creases)
        self.seglen = [p["len"] + (flap if i == n - 1 else 0.0) for i, p in enumerate(P)]
        # masses
        mc = [rs * w * hs * c[2] for c in self.creases]
        ms = [rs * w * hs * self.seglen[i] for i in range(n)]
        mp = [p["mat"].density * w * p["t"] * p["len"] for p in P]
        self.mc, self.ms, self.mp = mc, ms, mp
        total = sum(mc) + sum(ms) + sum(mp)
        # mass downstream of the END of crease k / segment i (everything after that point)
        down_c, down_s = [0.0] * n, [0.0] * n
        acc = total
        for i in range(n):
            acc -= mc[i]
            down_c[i] = acc             # after crease i: segments >= i, creases > i
            acc -= ms[i] + mp[i]
            down_s[i] = acc             # after segment i
        gx, gy = pat.g
        self.g = (gx, gy)
        d = pat.d
        for k in range(n):
            Lk, kk = self.creases[k][2], self.creases[k][3]
            W = 0.5 * mc[k] + down_c[k]
            if k == 0:
                def f(b, Lk=Lk, kk=kk, W=W):
                    c = chord(Lk, 0.0, b)
                    return 0.5 * kk * b * b - W * (gx * c[0] + gy * c[1])
                self.terms.append(((0,), f))
            else:
                def f(a, b, Lk=Lk, kk=kk, W=W):
                    c = chord(Lk, a, b)
                    return 0.5 * kk * (b - a) ** 2 - W * (gx * c[0] + gy * c[1])
                self.terms.append(((k - 1, k), f))
        for i, p in enumerate(P):
            mom = p["len"] * p["t"] * w * p["mat"].remanence
            ex, ey = p["e"]
            ell = self.seglen[i]
            off = 0.5 * (hs + p["t"]) * (1.0 if p["face"] == "top" else -1.0)
            Wd, msi, mpi, lp = down_s[i], ms[i], mp[i], p["len"]

            def f(t, mom=mom, ex=ex, ey=ey, ell=ell, off=off, Wd=Wd, msi=msi, mpi=mpi, lp=lp):
                m = rot(t, (ex, ey))
                emag = -mom * self.B * (m[0] * d[0] + m[1] * d[1])
                u = unitv(t)
                cs = rot(t, (0.5 * ell, 0.0))
                cp = rot(t, (0.5 * lp, off))
                rx = Wd * ell * u[0] + msi * cs[0] + mpi * cp[0]
                ry = Wd * ell * u[1] + msi * cs[1] + mpi * cp[1]
                return emag - (gx * rx + gy * ry)
            self.terms.append(((i,), f))

    # -- monolithic magnetic rod
    def _build_rod(self, pat, N):
        if pat.strip_mag is None:
            raise PatternError("monolithic magnetic strip without magnetization")
        E, w, t, L = pat.mat.E, pat.w, pat.h, pat.L
        EI = E * w * t ** 3 / 12.0
        hl = L / N
        self.n = N
        self.hl = hl
        self.kmax = 2.0 * EI / hl
        self.creases = []
        mom = pat.mat.remanence * w * t * hl
        ml = pat.mat.density * w * t * hl
        gx, gy = pat.g
        self.g = (gx, gy)
        d = pat.d
        ex, ey = pat.strip_mag
        k1, kj = 2.0 * EI / hl, EI / hl

        def f0(b):
            return 0.5 * k1 * b * b
        self.terms.append(((0,), f0))
        for j in range(1, N):
            def f(a, b):
                return 0.5 * kj * (b - a) ** 2
            self.terms.append(((j - 1, j), f))
        for j in range(N):
            W = ml * (0.5 + (N - 1 - j))      # own half plus every link after it

            def f(th, W=W):
                m = rot(th, (ex, ey))
                u = unitv(th)
                return -mom * self.B * (m[0] * d[0] + m[1] * d[1]) - W * hl * (gx * u[0] + gy * u[1])
            self.terms.append(((j,), f))
        self.rod_link_mass = ml
        self.rod_moment = mom
        self.rod_k = (k1, kj)

    # -- energy, gradient, tridiagonal Hessian
    def energy(self, th):
        e = 0.0
        for idx, f in self.terms:
            e += f(*[th[i] for i in idx]).real
        return e

    def derivs(self, th):
        n = self.n
        g = [0.0] * n
        dg = [0.0] * n
        off = [0.0] * max(n - 1, 0)
        for idx, f in self.terms:
            x = [th[i] for i in idx]
            m = len(x)

            def grad(xx):
                out = []
                for a in range(m):
                    z = [complex(v) for v in xx]
                    z[a] += 1j * CSTEP
                    out.append(f(*z).imag / CSTEP)
                return out
            g0 = grad(x)
            H = [[0.0] * m for _ in range(m)]
            for b in range(m):
                xp = list(x); xp[b] += FSTEP
                xm = list(x); xm[b] -= FSTEP
                gp, gm = grad(xp), grad(xm)
                for a in range(m):
                    H[a][b] = (gp[a] - gm[a]) / (2 * FSTEP)
            for a in range(m):
                g[idx[a]] += g0[a]
                dg[idx[a]] += H[a][a]
            if m == 2:
                i0, i1 = idx
                assert i1 == i0 + 1
                off[i0] += 0.5 * (H[0][1] + H[1][0])
        return g, dg, off

    # -- literal energy, for the self-check of the decomposition
    def literal_energy(self, th):
        pat = self.pat
        gx, gy = self.g
        d = pat.d
        e_el = e_mag = e_g = 0.0
        if pat.monolithic:
            k1, kj = self.rod_k
            e_el = 0.5 * k1 * th[0] ** 2 + sum(0.5 * kj * (th[j] - th[j - 1]) ** 2
                                               for j in range(1, self.n))
            ex, ey = pat.strip_mag
            px = py = 0.0
            for j in range(self.n):
                c, s = math.cos(th[j]), math.sin(th[j])
                mx, my = c * ex - s * ey, s * ex + c * ey
                e_mag -= self.rod_moment * self.B * (mx * d[0] + my * d[1])
                cx, cy = px + 0.5 * self.hl * c, py + 0.5 * self.hl * s
                e_g -= self.rod_link_mass * (gx * cx + gy * cy)
                px += self.hl * c
                py += self.hl * s
            return e_el + e_mag + e_g
        P = pat.patches
        hs = pat.h
        px = py = 0.0
        prev = 0.0
        for i in range(self.n):
            Lk, kk = self.creases[i][2], self.creases[i][3]
            e_el += 0.5 * kk * (th[i] - prev) ** 2
            c = chord(Lk, prev, th[i])
            cx, cy = c[0].real, c[1].real
            e_g -= self.mc[i] * (gx * (px + 0.5 * cx) + gy * (py + 0.5 * cy))
            px += cx
            py += cy
            t = th[i]
            ct, st = math.cos(t), math.sin(t)
            p = P[i]
            ex, ey = p["e"]
            mx, my = ct * ex - st * ey, st * ex + ct * ey
            e_mag -= p["len"] * p["t"] * pat.w * p["mat"].remanence * self.B * (mx * d[0] + my * d[1])
            ell = self.seglen[i]
            e_g -= self.ms[i] * (gx * (px + 0.5 * ell * ct) + gy * (py + 0.5 * ell * st))
            off = 0.5 * (hs + p["t"]) * (1.0 if p["face"] == "top" else -1.0)
            qx = px + ct * 0.5 * p["len"] - st * off
            qy = py + st * 0.5 * p["len"] + ct * off
            e_g -= self.mp[i] * (gx * qx + gy * qy)
            px += ell * ct
            py += ell * st
            prev = t
        return e_el + e_mag + e_g

    # -- observables
    def observe(self, th):
        pat = self.pat
        if pat.monolithic:
            x = sum(self.hl * math.cos(t) for t in th)
            y = sum(self.hl * math.sin(t) for t in th)
            return [], x, y, th[-1]
        folds = []
        px = py = 0.0
        prev = 0.0
        for i in range(self.n):
            folds.append(th[i] - prev)
            c = chord(self.creases[i][2], prev, th[i])
            px += c[0].real
            py += c[1].real
            px += self.seglen[i] * math.cos(th[i])
            py += self.seglen[i] * math.sin(th[i])
            prev = th[i]
        return folds, px, py, th[-1]


# ----------------------------------------------------------------------------- solver

def ldlt_tridiag(dg, off, lam):
    """LDL^T of the tridiagonal matrix (diag dg + lam, off-diagonal off).
    Returns (D, Lsub) or None when a pivot is not positive."""
    n = len(dg)
    D = [0.0] * n
    Ls = [0.0] * max(n - 1, 0)
    D[0] = dg[0] + lam
    if not D[0] > 0:
        return None
    for i in range(1, n):
        Ls[i - 1] = off[i - 1] / D[i - 1]
        D[i] = dg[i] + lam - Ls[i - 1] * off[i - 1]
        if not D[i] > 0:
            return None
    return D, Ls


def ldlt_solve(fac, rhs):
    D, Ls = fac
    n = len(D)
    y = list(rhs)
    for i in range(1, n):
        y[i] -= Ls[i - 1] * y[i - 1]
    for i in range(n):
        y[i] /= D[i]
    for i in range(n - 2, -1, -1):
        y[i] -= Ls[i] * y[i + 1]
    return y


class SolveError(Exception):
    pass


def newton(ch, th0, tol=1e-13, max_iter=200):
    """Damped Newton to a local minimum near th0. Returns (theta, iterations)."""
    th = list(th0)
    scale = ch.kmax
    E0 = ch.energy(th)
    for it in range(max_iter):
        g, dg, off = ch.derivs(th)
        gn = max(abs(v) for v in g)
        fac = ldlt_tridiag(dg, off, 0.0)
        if gn <= tol * scale and fac is not None:
            return th, it
        lam = 0.0
        if fac is None:
            lam = 1e-8 * scale
            while True:
                fac = ldlt_tridiag(dg, off, lam)
                if fac is not None:
                    break
                lam *= 4.0
                if lam > 1e12 * scale:
                    raise SolveError("cannot regularise the Hessian")
        p = ldlt_solve(fac, [-v for v in g])
        pn = max(abs(v) for v in p)
        if pn > 0.3:
            p = [v * 0.3 / pn for v in p]
            pn = 0.3
        slope = sum(a * b for a, b in zip(g, p))
        if lam == 0.0 and pn < 1e-4:
            th = [a + b for a, b in zip(th, p)]      # quadratic regime: full step
            E0 = ch.energy(th)
            continue
        alpha = 1.0
        while True:
            tn = [a + alpha * b for a, b in zip(th, p)]
            En = ch.energy(tn)
            if En <= E0 + 1e-4 * alpha * slope or alpha < 1e-12:
                break
            alpha *= 0.5
        if alpha < 1e-12:
            # energy differences at rounding level: accept the Newton step if it is tiny
            if pn < 1e-8:
                th = [a + b for a, b in zip(th, p)]
                E0 = ch.energy(th)
                continue
            raise SolveError("line search failed (|g| = %g)" % gn)
        th, E0 = tn, En
    raise SolveError("Newton did not converge in %d iterations" % max_iter)


def solve_sweep(ch, fields_T, max_dtheta=0.05, log=None):
    """Continuation from the flat state at zero field through fields_T in order."""
    th = [0.0] * ch.n
    ch.B = 0.0
    th, _ = newton(ch, th)
    Bcur = 0.0
    out = []
    for Bt in fields_T:
        span = abs(Bt - Bcur)
        dB = Bt - Bcur
        while Bcur != Bt:
            step = dB if abs(dB) < abs(Bt - Bcur) else Bt - Bcur
            Bn = Bt if abs(Bt - (Bcur + step)) < 1e-15 else Bcur + step
            ch.B = Bn
            try:
                tn, _ = newton(ch, th)
                jump = max(abs(a - b) for a, b in zip(tn, th))
                ok = True
            except SolveError:
                ok, jump = False, float("inf")
            if ok and (jump <= max_dtheta or abs(step) < 1e-9 * max(span, 1e-3)):
                if jump > max_dtheta and log:
                    log("jump of %.3g rad at B = %.6g mT (snap-through?)" % (jump, Bn * 1e3))
                th, Bcur = tn, Bn
                if jump < 0.25 * max_dtheta:
                    dB = 2 * step
                else:
                    dB = step
            else:
                if abs(step) < 1e-12:
                    raise SolveError("continuation stalled at B = %g T" % Bcur)
                dB = 0.5 * step
        out.append((Bt, list(th)))
    return out


# ----------------------------------------------------------------------------- main

def run(path, links=100, field=None):
    pat = Pattern(path)
    ch = Chain(pat, links)
    fields = pat.fields_mT if field is None else field
    res = solve_sweep(ch, [b * 1e-3 for b in fields],
                      log=lambda s: sys.stderr.write("mek_ref: %s\n" % s))
    rows = []
    for (B, th), BmT in zip(res, fields):
        folds, x, y, ang = ch.observe(th)
        rows.append((BmT, [math.degrees(f) for f in folds], x * 1e3, y * 1e3, math.degrees(ang)))
    return pat, ch, rows


def write_csv(rows, nfold, out):
    hdr = ["B_mT"] + ["fold%d_deg" % (k + 1) for k in range(nfold)] + \
        ["tip_x_mm", "tip_y_mm", "tip_angle_deg"]
    out.write(",".join(hdr) + "\n")
    for BmT, folds, x, y, a in rows:
        vals = [BmT] + folds + [x, y, a]
        out.write(",".join("%.12g" % v for v in vals) + "\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("pattern")
    ap.add_argument("-o", "--output")
    ap.add_argument("--links", type=int, default=100)
    ap.add_argument("--field", help="FROM:TO:STEP (mT), overrides the pattern's sweep")
    ap.add_argument("--classify", action="store_true",
                    help='print "open" or "closed" and exit')
    a = ap.parse_args(argv)
    try:
        if a.classify and is_sheet(a.pattern):
            print("sheet")  # not registered for comparison
            return 0
        pat = Pattern(a.pattern)
        if a.classify:
            print("closed" if pat.closed() else "open")
            return 0
        if pat.closed():
            sys.stderr.write("mek_ref: %s: closed chain, not in the reference's scope\n" % a.pattern)
            return 3
        field = None
        if a.field:
            f0, f1, st = (float(v) for v in a.field.split(":"))
            field = sweep(f0, f1, st)
        pat, ch, rows = run(a.pattern, a.links, field)
    except (PatternError, ET.ParseError, KeyError) as e:
        sys.stderr.write("mek_ref: %s: %s\n" % (a.pattern, e))
        return 2
    except SolveError as e:
        sys.stderr.write("mek_ref: %s: solver failure: %s\n" % (a.pattern, e))
        return 3
    nfold = 0 if pat.monolithic else ch.n
    if a.output:
        with open(a.output, "w") as f:
            write_csv(rows, nfold, f)
    else:
        write_csv(rows, nfold, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
