"""magfold simulate on the shipped sheet patterns: exit codes, the CSV in the recording
format (fold<k>_deg per crease, empty tip), the picture, VTU + .pvd; accordion4-sheet.xml
against the strip accordion's MEK folds without gravity is in sheet.accordion (C).
Usage: test_sheet_cli.py MAGFOLD SOURCE_DIR WORKDIR"""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "common"))
import clitest  # noqa: E402

t = clitest.Harness(sys.argv)
pat = lambda n: os.path.join(t.src, "patterns", n)

for name, ncrease in (("miura-sheet.xml", 24), ("waterbomb.xml", 8), ("accordion4-sheet.xml", 4)):
    base = name[:-4]
    code, out, err = t.run("simulate", pat(name), "-o", base + ".csv", "--plot", base + ".png", "--vtu", base + "-vtu", "-q")
    t.check(code == 0, "%s: simulate exits 0 (%d): %s" % (name, code, err))
    if code != 0:
        continue
    with open(os.path.join(t.work, base + ".csv")) as f:
        rows = [r for r in csv.reader(l for l in f if not l.startswith("#"))]
    head, body = rows[0], rows[1:]
    folds = [h for h in head if h.startswith("fold") and h.endswith("_deg")]
    t.check(len(folds) == ncrease, "%s: %d fold columns (expected %d)" % (name, len(folds), ncrease))
    t.check(len(body) >= 10, "%s: %d rows" % (name, len(body)))
    last = [float(v) for v in (body[-1][head.index(c)] for c in folds)]
    t.check(max(abs(v) for v in last) > 10, "%s: the sheet folds (largest |fold| %.1f deg at the last field)" % (name, max(abs(v) for v in last)))
    t.check(os.path.getsize(os.path.join(t.work, base + ".png")) > 10000, "%s: picture" % name)
    t.check(os.path.exists(os.path.join(t.work, base + "-vtu", "steps.pvd")), "%s: steps.pvd" % name)

# accordion4-sheet: the folds' signs follow the assignments V M V M
code, out, err = t.run("simulate", pat("accordion4-sheet.xml"), "-q")
t.check(code == 0, "accordion4-sheet table: " + err)
lines = [l.split() for l in out.splitlines() if l.strip() and l.split()[0] == "200.00"]
t.check(len(lines) == 1 and [math.copysign(1, float(v)) for v in lines[0][1:5]] == [1, -1, 1, -1],
        "accordion4-sheet at 200 mT folds V M V M: %s" % lines)
# --engine fe on a sheet is its 3D solid (tests/engine/fe3d/test_fe3d_sheet.c); what it cannot take is refused
# before any solve: the 2D Maxwell-stress method, and a sheet whose 3D mesh would leave a face without a panel
code, out, err = t.run("simulate", pat("waterbomb.xml"), "--engine", "fe", "--method", "mss")
t.check(code == 2 and "mss" in err and "sheet" in err, "--engine fe --method mss on a sheet: exit 2 (%d): %s" % (code, err))
code, out, err = t.run("simulate", pat("accordion4-sheet.xml"), "--engine", "fe")
t.check(code == 2 and "face" in err, "--engine fe on accordion4-sheet (a face narrower than its creases' half-strips): "
        "exit 2 naming the face (%d): %s" % (code, err))
# --arc-length: the snap-through fold (tests/engine/sheet/data/snap-fold.xml) traced through both limit points
snap = os.path.join(t.src, "tests", "engine", "sheet", "data", "snap-fold.xml")
code, out, err = t.run("simulate", snap, "--arc-length", "-o", "snap-arc.csv", "--plot-folds", "snap-arc.png", "-q")
t.check(code == 0, "snap-fold --arc-length exits 0 (%d): %s" % (code, err))
if code == 0:
    # the rigid flap's closed form: B(rho) = (k rho + W cos rho) / (m sin(g - rho))
    k0 = 0.01 * 1e6 * 0.5e-3 ** 3 / (12 * 2e-3)
    W = 9.81 * (1000 * 0.5e-3 * 40e-6 * 8e-3 / 3 + 2000 * 8e-9 * 11e-3 / 3)
    k, m, g = 0.009588829090909091 * k0, 1e5 * 8e-9, math.radians(118)
    Bf = lambda r: (k * r + W * math.cos(r)) / (m * math.sin(g - r))
    rs = [math.radians(-61 + 0.0001 * i) for i in range(int(180 / 0.0001))]
    ext = []
    for i in range(1, len(rs) - 1):
        if rs[i] < g - 1e-3 and (Bf(rs[i]) - Bf(rs[i - 1])) * (Bf(rs[i + 1]) - Bf(rs[i])) < 0:
            ext.append(Bf(rs[i]) * 1e3)
    lims = [l for l in out.splitlines() if l.startswith("limit point")]
    got = [float(l.split("B = ")[1].split()[0]) for l in lims]
    t.check(len(got) == 2 and len(ext) == 2 and all(abs(a / b - 1) < 2e-4 for a, b in zip(got, ext)),
            "snap-fold: limit points at %s mT, closed form %s mT (bars' compliance ~7e-5)" % (got, ext))
    with open(os.path.join(t.work, "snap-arc.csv")) as f:
        rows = [r for r in csv.reader(l for l in f if not l.startswith("#"))]
    Bs = [float(r[0]) for r in rows[1:]]
    t.check(any(b < a for a, b in zip(Bs, Bs[1:])) and abs(Bs[-1] - 3.0) < 1e-12,
            "snap-fold: the CSV rows in path order go back in field and end at 3 mT (%d rows)" % len(Bs))
    t.check(os.path.getsize(os.path.join(t.work, "snap-arc.png")) > 10000, "snap-fold: the path picture (--plot-folds)")
code, out, err = t.run("simulate", pat("accordion4.xml"), "--arc-length", "--engine", "fe", "--method", "mss")
t.check(code == 2 and "FE engine" in err, "the FE (--method mss) refuses --arc-length on a strip with exit 2 (%d): %s" % (code, err))
code, out, err = t.run("simulate", pat("miura-sheet.xml"), "--arc-step", "0.05")
t.check(code == 1 and "--arc-length" in err, "--arc-step without --arc-length: usage error (%d): %s" % (code, err))
# contact: the Z-fold (tests/engine/sheet/data/zfold.xml) stops at the thickness-limited fold
# 180 - asin(t / W) = 176.417 deg (t = 0.5 mm, W = 8 mm); with --no-contact it passes it
zf = os.path.join(t.src, "tests", "engine", "sheet", "data", "zfold.xml")
lim = 180 - math.degrees(math.asin(0.5 / 8))
for flag, inside in (([], True), (["--no-contact"], False)):
    code, out, err = t.run("simulate", zf, "-q", *flag)
    t.check(code == 0, "zfold %s exits 0 (%d): %s" % (flag, code, err))
    last = [l.split() for l in out.splitlines() if l.strip() and l.split()[0] == "1000.00"]
    f1, f2 = (float(last[0][1]), float(last[0][2])) if len(last) == 1 else (float("nan"),) * 2
    ok = abs(f1) <= lim and abs(f2) <= lim and min(abs(f1), abs(f2)) > lim - 1 if inside else min(abs(f1), abs(f2)) > lim + 1
    t.check(ok, "zfold %s at 1 T: folds %.3f, %.3f deg (limit %.3f)" % (flag, f1, f2, lim))
# simulate's CSV of a sheet is a recording that fit takes back (its empty tip columns observe
# nothing); the flap with M halved, fitted to the file's folds, gets the file's M back (Gauss-Newton
# on an exact model: 1e-6 of M); a value in a tip column is refused (a sheet has no tip)
flap = pat("flap-sheet.xml")
code, out, err = t.run("simulate", flap, "--field", "0:2:0.5", "-o", "flap.csv", "-q")
t.check(code == 0, "flap: simulate exits 0 (%d): %s" % (code, err))
with open(flap) as f:
    half = f.read().replace('remanence="1e5"', 'remanence="5e4"')
with open(os.path.join(t.work, "flap-half.xml"), "w") as f:
    f.write(half)
code, out, err = t.run("fit", os.path.join(t.work, "flap-half.xml"), "flap.csv", "--param", "M", "-o", "flap-fit.xml", "-q")
t.check(code == 0, "fit of the flap's own CSV exits 0 (%d): %s" % (code, err))
if code == 0:
    with open(os.path.join(t.work, "flap-fit.xml")) as f:
        fitted = f.read()
    import re
    m = re.search(r'id="mae"[^>]*remanence="([0-9.eE+-]+)"', fitted)
    got = float(m.group(1)) if m else float("nan")
    t.check(abs(got / 1e5 - 1) < 1e-6, "fitted M %.8g A/m vs 1e5 (the file's)" % got)
with open(os.path.join(t.work, "flap.csv")) as f:
    lines = f.read().splitlines()
rows = [i for i, l in enumerate(lines) if l and not l.startswith("#")]
head = lines[rows[0]].split(",")
row = lines[rows[2]].split(",")
row[head.index("tip_x_mm")] = "3.0"
lines[rows[2]] = ",".join(row)
with open(os.path.join(t.work, "flap-tip.csv"), "w") as f:
    f.write("\n".join(lines) + "\n")
code, out, err = t.run("fit", flap, "flap-tip.csv", "--param", "M", "-q")
t.check(code == 2 and "no tip" in err and "flap-tip.csv:" in err, "a tip value in a sheet's recording: exit 2 (%d): %s" % (code, err))
sys.exit(t.done())
