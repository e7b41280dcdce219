#!/usr/bin/env python3
"""bench/fe3d_panel_modes.py on a VTU with known motions: two panels (hexahedral blocks of nodes,
region 0) on either side of a crease strip (region -1) along a direction at 30 deg in the sheet;
panel b turned against panel a by a fold f about the crease and a twist w about the crease's
in-plane normal, both panels then moved by a common rotation and translation, panel b's nodes
bent a little out of its rigid motion. The script must give f and w back (rotation vectors: the
composition R(e, f) R(t, w) has rotation vector ~ (f, w) for small w, to O(f w)), and the bent
panel's misfit (rms of the added bending displacement).
Usage: test_panel_modes.py SCRIPT WORKDIR"""
import math
import os
import subprocess
import sys

script, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)


def rot(axis, a):
    n = math.sqrt(sum(v * v for v in axis))
    x, y, z = (v / n for v in axis)
    c, s, C = math.cos(a), math.sin(a), 1 - math.cos(a)
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C]]


def mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def app(R, v):
    return [sum(R[i][k] * v[k] for k in range(3)) for i in range(3)]


def rotvec(R):
    th = math.acos(max(-1.0, min(1.0, 0.5 * (R[0][0] + R[1][1] + R[2][2] - 1))))
    f = 0.5 * th / math.sin(th)
    return [f * (R[2][1] - R[1][2]), f * (R[0][2] - R[2][0]), f * (R[1][0] - R[0][1])]


g = math.radians(30)
e, t = [math.cos(g), math.sin(g), 0.0], [-math.sin(g), math.cos(g), 0.0]
L, W, T, w_strip = 10e-3, 8e-3, 1e-3, 2e-3
fold, twist, bend = math.radians(25.0), math.radians(3.0), 5e-6          # bend: m, the misfit put in
Rb = mul(rot(e, fold), rot(t, twist))                                     # b against a, in a's frame
Rg = rot([0.3, -0.2, 0.93], math.radians(17.0))                           # the common motion
tg = [1e-3, -2e-3, 4e-3]


def frame(s, u, z):
    """reference point at s along the crease, u across it (from its centre line), height z"""
    return [s * e[0] + u * t[0], s * e[1] + u * t[1], z]


ref, cur, cells, reg = [], [], [], []
pivot = frame(0.0, 0.5 * w_strip, 0.5 * T)                                # b turns about its edge's mid-line
misfit = []
def block(u0, u1, side):
    """a block of 4 x 4 x 2 nodes split into 9 x 1 hexahedra-like cells (8 nodes each)"""
    idx = {}
    ns, nu, nz = 4, 4, 2
    for i in range(ns):
        for j in range(nu):
            for k in range(nz):
                s, u, z = L * i / (ns - 1), u0 + (u1 - u0) * j / (nu - 1), T * k / (nz - 1)
                X = frame(s, u, z)
                if side == "b":
                    d = [X[c] - pivot[c] for c in range(3)]
                    x = [pivot[c] + v for c, v in enumerate(app(Rb, d))]
                    ub = bend * math.sin(math.pi * i / (ns - 1)) * (1 if k else -1)   # a bend off the rigid motion
                    x[2] += ub
                    misfit.append(ub)
                elif side == "a":
                    x = X[:]
                else:                                                                  # the strip: anything
                    x = X[:]
                x = [v + tg[c] for c, v in enumerate(app(Rg, x))]
                idx[i, j, k] = len(ref)
                ref.append(X)
                cur.append(x)
    for i in range(ns - 1):
        for j in range(nu - 1):
            cells.append([idx[i + a, j + b, k] for k in range(nz) for b in (0, 1) for a in (0, 1)])
            reg.append(0 if side in "ab" else -1)
    return idx


ia = block(-0.5 * w_strip - W, -0.5 * w_strip, "a")
ib = block(0.5 * w_strip, 0.5 * w_strip + W, "b")
istrip = block(-0.5 * w_strip, 0.5 * w_strip, "s")
# the strip shares the panels' edge nodes: its cells are re-pointed to them
edge_a = {(i, k): ia[i, 3, k] for i in range(4) for k in range(2)}
edge_b = {(i, k): ib[i, 0, k] for i in range(4) for k in range(2)}
remap = {}
for (i, j, k), v in istrip.items():
    if j == 0: remap[v] = edge_a[i, k]
    if j == 3: remap[v] = edge_b[i, k]
cells = [[remap.get(v, v) for v in c] for c in cells]

path = os.path.join(work, "modes.vtu")
with open(path, "w") as f:
    f.write('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid"><UnstructuredGrid><Piece>\n')
    f.write('<Points><DataArray type="Float64" Name="reference" NumberOfComponents="3" format="ascii">\n')
    f.write("\n".join("%.17g %.17g %.17g" % tuple(p) for p in ref) + "\n</DataArray></Points>\n")
    f.write('<Cells><DataArray type="Int32" Name="connectivity" format="ascii">\n')
    f.write(" ".join(str(v) for c in cells for v in c) + "\n</DataArray>\n")
    f.write('<DataArray type="Int32" Name="offsets" format="ascii">\n')
    f.write(" ".join(str(8 * (i + 1)) for i in range(len(cells))) + "\n</DataArray></Cells>\n")
    f.write('<PointData><DataArray type="Float64" Name="displacement" NumberOfComponents="3" format="ascii">\n')
    f.write("\n".join("%.17g %.17g %.17g" % tuple(x[c] - X[c] for c in range(3)) for X, x in zip(ref, cur)))
    f.write("\n</DataArray></PointData>\n<CellData><DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n")
    f.write(" ".join(str(r) for r in reg) + "\n</DataArray></CellData>\n</Piece></UnstructuredGrid></VTKFile>\n")

out = subprocess.run([sys.executable, script, path], capture_output=True, text=True)
print(out.stdout, out.stderr)
if out.returncode != 0:
    sys.exit("FAIL: the script exited %d" % out.returncode)
line = [l for l in out.stdout.splitlines() if l.startswith("crease  1")][0]
nums = [float(v.rstrip(",")) for v in line.split("deg:")[1].replace("about the crease", "").replace("twist", "")
        .replace("in-plane", "").split()]
about, tw, inplane = nums
phi = rotvec(Rb)                                  # the exact rotation vector of the composition
want = [abs(sum(p * q for p, q in zip(phi, e))), abs(sum(p * q for p, q in zip(phi, t))), phi[2]]
got = [math.radians(v) for v in (about, tw, inplane)]
fails = 0
# the bend (5 um on 8 - 10 mm) turns the best fit by ~ bend / L ~ 5e-4 rad: the tolerance 2e-3 rad
# (0.11 deg) is that with room; the printout has 3 decimals of a degree (1e-5 rad)
for name, g_, w_ in zip(("about the crease", "twist", "in-plane"), got, want):
    ok = abs(g_ - w_) <= 2e-3
    fails += not ok
    print("%-16s %9.5f deg, exact %9.5f deg  %s" % (name, math.degrees(g_), math.degrees(w_), "ok" if ok else "FAIL"))
rms_put = math.sqrt(sum(m * m for m in misfit) / len(misfit))
panel_lines = [l for l in out.stdout.splitlines() if l.startswith("panel")]
rms = sorted(float(l.split("(rms)")[1].split()[0]) * 1e-3 for l in panel_lines)
# panel a is rigid (0); b carries the bend: its rigid fit can only lower the rms below what was added
# (the printout has 4 decimals of a mm: rounding 5e-8 m)
ok = rms[0] < 1e-9 and 0.3 * rms_put <= rms[1] <= rms_put + 5e-8
fails += not ok
print("misfit: rigid panel %.2e m, bent panel %.3e m (bend added: rms %.3e m)  %s" % (rms[0], rms[1], rms_put, "ok" if ok else "FAIL"))
print("%d passed, %d failed" % (4 - fails, fails))
sys.exit(1 if fails else 0)
