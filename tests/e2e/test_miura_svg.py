#!/usr/bin/env python3
"""The designer's way with a sheet, end to end: a Miura crease pattern drawn as SVG (patterns/miura-cp.svg,
Origami Simulator colours) is converted to a pattern file, MAE patches and a field are added in
the XML, and the sheet folds in the field; the folded frames are written as FOLD (for origami
viewers) and VTU (ParaView), and both are read back and checked.
usage: test_miura_svg.py MAGFOLD SOURCE_DIR WORKDIR"""
import json
import math
import os
import re
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
svg = os.path.join(T.src, "patterns", "miura-cp.svg")

# 1. SVG -> pattern XML
code, out, err = T.run("convert", svg, "-o", "miura.xml")
T.check(code == 0, "convert exits 0: " + err)
text = open(os.path.join(T.work, "miura.xml")).read()
verts = {m.group(1): (float(m.group(2)), float(m.group(3)))
         for m in re.finditer(r'<vertex id="(\w+)" x="([-\d.e+]+)" y="([-\d.e+]+)"/>', text)}
T.check(len(verts) == 25, "25 vertices from the 4 x 4 Miura SVG (got %d)" % len(verts))

# 2. patches added in the XML: the middle half of every panel (i, j), magnetized in-plane along
#    (-(-1)^i, (-1)^(i+j)) (the direction that rises in the Miura mode, as patterns/miura-sheet.xml),
#    a field along z, panel (0, 0) held.
def corner(i, j):
    return (20.0 * i + (8.0 if j % 2 else 0.0), 20.0 * j)

patches, fixed = [], []
for j in range(4):
    for i in range(4):
        c = [corner(i, j), corner(i + 1, j), corner(i + 1, j + 1), corner(i, j + 1)]
        cx, cy = sum(p[0] for p in c) / 4, sum(p[1] for p in c) / 4
        pts = " ".join("%.4f %.4f" % (cx + 0.5 * (p[0] - cx), cy + 0.5 * (p[1] - cy)) for p in c)
        mx, my = -(-1) ** i, (-1) ** (i + j)
        patches.append('    <patch points="%s" thickness="1.5" material="mae" magnetization="%d %d 0"/>' % (pts, mx, my))
ids = {v: k for k, v in verts.items()}
for p in [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)]:
    fixed.append('    <fix vertex="%s"/>' % ids[p])
text = text.replace("</sheet>", "\n".join(patches + fixed) + "\n  </sheet>")
text = re.sub(r"<material id=\"pdms\"[^>]*/>",
              '<material id="pdms" model="linear-elastic" E="1e6" nu="0.45" density="1000"/>\n'
              '  <material id="mae" model="linear-elastic" E="1e6" nu="0.45" density="2000" remanence="100000"/>', text)
# the SVG carries no thickness: thin the substrate and widen the creases (soft folds), thick
# patches (stiff panels), so that the sheet folds at its creases rather than bending its panels
text = re.sub(r'<sheet thickness="[^"]*" material="pdms" crease-width="[^"]*">',
              '<sheet thickness="0.5" material="pdms" crease-width="2">', text)
text = re.sub(r"<field [^>]*/>", '<field direction="0 0 1" sweep="0 20 2"/>', text)
T.write("miura-patched.xml", text)

# 3. fold it: CSV, FOLD frames, VTU
code, out, err = T.run("simulate", "miura-patched.xml", "-o", "miura.csv", "--fold", "miura.fold", "--vtu", "vtu",
                       "--plot", "miura.png", "-q")
T.check(code == 0, "simulate exits 0: " + err)
fold = json.load(open(os.path.join(T.work, "miura.fold")))
frames = fold.get("file_frames", [])
T.check(len(frames) == 11, "11 folded frames (0 to 20 mT), got %d" % len(frames))
last = frames[-1] if frames else {}
xyz = last.get("vertices_coords", [])
T.check(len(xyz) == 25 and all(len(v) == 3 for v in xyz), "3D coordinates of the 25 vertices in the last frame")
zmax = max(abs(v[2]) for v in xyz) if xyz else 0.0
T.check(zmax > 5.0, "the sheet folds out of plane at 20 mT: max |z| = %.3g mm (> 5 mm)" % zmax)
angles = [a for a, s in zip(last.get("edges_foldAngle", []), fold["edges_assignment"]) if s in "MV"]
T.check(len(angles) == 24 and max(abs(a) for a in angles) > 20.0,
        "24 creases, the largest fold %.3g deg (> 20 deg)" % (max(abs(a) for a in angles) if angles else 0))
# every crease folds with the sign of its M/V assignment or every one against it (the Miura mode
# either way up): the folded state is a Miura fold, not a random crumple
signs = [(a > 0) == (s == "V") for a, s in zip(last.get("edges_foldAngle", []), fold["edges_assignment"])
         if s in "MV" and abs(a) > 1.0]
T.check(len(signs) >= 20 and (all(signs) or not any(signs)),
        "M/V pattern of the folded frame consistent with the SVG's assignment (%d of %d agree)" % (sum(signs), len(signs)))
# the folds grow with the field (the height of a Miura need not: it falls again as it folds flat)
def mean_fold(f):
    a = [abs(x) for x, k in zip(f["edges_foldAngle"], fold["edges_assignment"]) if k in "MV"]
    return sum(a) / len(a)
m_by_frame = [mean_fold(f) for f in frames]
T.check(all(b > a for a, b in zip(m_by_frame, m_by_frame[1:])), "mean |fold| grows with the field: %s deg" %
        ", ".join("%.1f" % z for z in m_by_frame))
# VTU: a ParaView collection with 11 steps, each a readable VTU
pvd = ET.parse(os.path.join(T.work, "vtu", "steps.pvd")).getroot()
sets = pvd.findall(".//DataSet")
T.check(len(sets) == 11, "steps.pvd lists 11 steps (got %d)" % len(sets))
if sets:
    vtu = ET.parse(os.path.join(T.work, "vtu", sets[-1].get("file"))).getroot()
    piece = vtu.find(".//Piece")
    T.check(piece is not None and int(piece.get("NumberOfPoints")) >= 25, "last VTU step has the sheet's points")
T.check(os.path.getsize(os.path.join(T.work, "miura.png")) > 10000, "a picture of the folded sheet")
print("mean |fold| per frame (deg):", ", ".join("%.1f" % z for z in m_by_frame))
sys.exit(T.done())
