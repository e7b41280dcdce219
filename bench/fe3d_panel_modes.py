#!/usr/bin/env python3
"""How the panels of a sheet solved in 3D move against each other, from one VTU step of
`magfold simulate SHEET --engine fe --vtu DIR` (docs/fe3d.md, "A Miura vertex and a 3 x 3 Miura
sheet").

Each panel (a connected set of the sheet material's cells that are not crease strips) is fitted
by the rigid motion closest to its nodes' displacements (Horn 1987, J. Opt. Soc. Am. A 4:629: the
rotation is the top eigenvector of a 4 x 4 quaternion matrix); the rms distance of the nodes from
that motion says how much the panel itself deforms. For each crease, the two panels' relative
rotation R_a^T R_b, as a rotation vector in the flat sheet's frame, is split along the crease
(the fold), along the crease's in-plane normal (twist, printed as a magnitude: the panels turning against each other
about an axis across the crease, which a line hinge of zero width cannot do) and along the
sheet's normal (in-plane shear).

Usage: fe3d_panel_modes.py STEP.vtu   (plain python3, no packages)
SPDX-License-Identifier: GPL-3.0-or-later"""
import math
import re
import sys


def read_vtu(path):
    txt = open(path).read()

    def arr(name, conv):
        m = re.search(r'Name="%s"[^>]*>(.*?)</DataArray>' % name, txt, re.S)
        if not m:
            sys.exit("%s: no DataArray %s (not a VTU of magfold's 3D FE)" % (path, name))
        return [conv(v) for v in m.group(1).split()]

    X = arr("reference", float)
    U = arr("displacement", float)
    conn, off, reg = arr("connectivity", int), arr("offsets", int), arr("region", int)
    cells, start = [], 0
    for o in off:
        cells.append(conn[start:o])
        start = o
    n = len(X) // 3
    ref = [X[3 * i:3 * i + 3] for i in range(n)]
    cur = [[X[3 * i + c] + U[3 * i + c] for c in range(3)] for i in range(n)]
    return ref, cur, cells, reg


def panels_of(cells, reg):
    """connected components (by shared nodes) of the cells of region 0, the sheet material"""
    parent = {}

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for c, r in zip(cells, reg):
        if r != 0:
            continue
        for v in c:
            parent.setdefault(v, v)
        r0 = find(c[0])
        for v in c[1:]:
            rv = find(v)
            if rv != r0:
                parent[rv] = r0
    groups = {}
    for v in parent:
        groups.setdefault(find(v), []).append(v)
    return [sorted(g) for g in groups.values()]


def jacobi_top(A):
    """eigenvector of the largest eigenvalue of a symmetric 4 x 4 matrix (cyclic Jacobi)"""
    A = [row[:] for row in A]
    V = [[float(i == j) for j in range(4)] for i in range(4)]
    for _ in range(50):
        off = sum(A[i][j] ** 2 for i in range(4) for j in range(4) if i != j)
        if off < 1e-30 * max(1e-300, sum(A[i][i] ** 2 for i in range(4))):
            break
        for p in range(3):
            for q in range(p + 1, 4):
                if abs(A[p][q]) < 1e-300:
                    continue
                th = 0.5 * math.atan2(2 * A[p][q], A[q][q] - A[p][p])
                c, s = math.cos(th), math.sin(th)
                for k in range(4):
                    akp, akq = A[k][p], A[k][q]
                    A[k][p], A[k][q] = c * akp - s * akq, s * akp + c * akq
                for k in range(4):
                    apk, aqk = A[p][k], A[q][k]
                    A[p][k], A[q][k] = c * apk - s * aqk, s * apk + c * aqk
                for k in range(4):
                    vkp, vkq = V[k][p], V[k][q]
                    V[k][p], V[k][q] = c * vkp - s * vkq, s * vkp + c * vkq
    i = max(range(4), key=lambda k: A[k][k])
    return [V[k][i] for k in range(4)]


def rigid_fit(P, Q):
    """rotation R (3 x 3) and rms misfit of the rigid motion closest to P -> Q (Horn)"""
    n = len(P)
    pc = [sum(p[c] for p in P) / n for c in range(3)]
    qc = [sum(q[c] for q in Q) / n for c in range(3)]
    S = [[0.0] * 3 for _ in range(3)]
    for p, q in zip(P, Q):
        a = [p[c] - pc[c] for c in range(3)]
        b = [q[c] - qc[c] for c in range(3)]
        for i in range(3):
            for j in range(3):
                S[i][j] += a[i] * b[j]
    (xx, xy, xz), (yx, yy, yz), (zx, zy, zz) = S
    N = [[xx + yy + zz, yz - zy, zx - xz, xy - yx],
         [yz - zy, xx - yy - zz, xy + yx, zx + xz],
         [zx - xz, xy + yx, -xx + yy - zz, yz + zy],
         [xy - yx, zx + xz, yz + zy, -xx - yy + zz]]
    w, x, y, z = jacobi_top(N)
    R = [[w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
         [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
         [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z]]
    ss = 0.0
    for p, q in zip(P, Q):
        a = [p[c] - pc[c] for c in range(3)]
        for i in range(3):
            ss += (q[i] - qc[i] - sum(R[i][j] * a[j] for j in range(3))) ** 2
    return R, math.sqrt(ss / n)


def rotation_vector(R):
    c = max(-1.0, min(1.0, 0.5 * (R[0][0] + R[1][1] + R[2][2] - 1)))
    th = math.acos(c)
    v = [R[2][1] - R[1][2], R[0][2] - R[2][0], R[1][0] - R[0][1]]
    f = 0.5 if th < 1e-12 else 0.5 * th / math.sin(th)
    return [f * a for a in v]


def crease_direction(pts):
    """the in-plane principal axis of a crease strip's nodes (its length)"""
    n = len(pts)
    mx, my = sum(p[0] for p in pts) / n, sum(p[1] for p in pts) / n
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    syy = sum((p[1] - my) ** 2 for p in pts)
    sxy = sum((p[0] - mx) * (p[1] - my) for p in pts)
    a = 0.5 * math.atan2(2 * sxy, sxx - syy)
    return [math.cos(a), math.sin(a), 0.0]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.split("\n\n")[-1].split("\n")[0])
    ref, cur, cells, reg = read_vtu(sys.argv[1])
    panels = panels_of(cells, reg)
    panels.sort(key=lambda g: (round(sum(ref[v][1] for v in g) / len(g) * 1e3), sum(ref[v][0] for v in g) / len(g)))
    owner, fits = {}, []
    for i, g in enumerate(panels):
        R, rms = rigid_fit([ref[v] for v in g], [cur[v] for v in g])
        fits.append(R)
        for v in g:
            owner[v] = i
        cx = sum(ref[v][0] for v in g) / len(g) * 1e3
        cy = sum(ref[v][1] for v in g) / len(g) * 1e3
        print("panel %d at (%.1f, %.1f) mm: %d nodes, distance from a rigid motion (rms) %.4f mm" % (i, cx, cy, len(g), 1e3 * rms))
    deg = 180 / math.pi
    for k in sorted({r for r in reg if r < 0}, reverse=True):
        nodes = sorted({v for c, r in zip(cells, reg) if r == k for v in c})
        touch = sorted({owner[v] for v in nodes if v in owner})
        if len(touch) != 2:
            print("crease %d: borders panels %s (not two)" % (-k, touch))
            continue
        a, b = touch
        Ra, Rb = fits[a], fits[b]
        Rrel = [[sum(Ra[m][i] * Rb[m][j] for m in range(3)) for j in range(3)] for i in range(3)]
        phi = rotation_vector(Rrel)
        e = crease_direction([ref[v] for v in nodes])
        t = [-e[1], e[0], 0.0]
        along = sum(p * q for p, q in zip(phi, e))
        across = sum(p * q for p, q in zip(phi, t))
        print("crease %2d (panels %d, %d): relative rotation %7.3f deg: about the crease %7.3f, twist %7.3f, in-plane %7.3f"
              % (-k, a, b, deg * math.sqrt(sum(p * p for p in phi)), deg * abs(along), deg * abs(across), deg * phi[2]))


if __name__ == "__main__":
    main()
