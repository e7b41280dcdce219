"""magfold design on sheets (docs/sheet.md "Design on sheets"), end to end.

1. tests/engine/design/data/design-flaps.xml (gravity on): targets the input misses by 1 and 0.4 deg are
   reached by moving the patches; the written pattern is simulated independently (a full
   `magfold simulate` sweep from rest) and its folds at the target field must equal the
   design's claimed folds to 0.001 deg (the report prints 3 decimals: rounding 0.0005 deg, the
   CSV 10 digits; same engine, same fields from rest: the rest is Newton's 1e-11 tolerance) and
   the targets within the 0.2 deg acceptance. The patches stay in their faces with the crease
   clearance (the written pattern is re-read and checked here by geometry).
2. A target of the opposite sign (fold2 = +10 deg where the input folds -17.3 deg) needs a
   polarity flip: without --free polarity it is not reached (and the report says so), with it
   the designer finds the flip, checked by simulate; on the shipped Miura sheet (no gravity:
   places change nothing) fold1 = +11 deg (input -16.1; the closest to +10 is 10.9) with --free polarity,direction.
   Labels: a target of the other sense than its crease's M/V label is not designed for unless
   --free labels (reported, exit 4, the label kept, `check` clean); with --free labels every
   relabelled crease is listed. Written targets carry their field (target-field).
3. Bad input: exit 2 (or 1 for usage) with a message naming the file (and line for patches).
4. Positions rounded to --precision (0.01 mm): the written vertices carry at most 2 decimals
   and the report's figures are the rounded design's (simulate agrees to 0.001 deg).
Usage: test_sheet_design_cli.py MAGFOLD SOURCE_DIR WORKDIR"""
import csv
import os
import re
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "common"))
import clitest  # noqa: E402

t = clitest.Harness(sys.argv)
flaps = os.path.join(t.src, "tests", "engine", "design", "data", "design-flaps.xml")
miura = os.path.join(t.src, "patterns", "miura-sheet.xml")


def report_rows(out):
    """{(crease, B): (target, before, achieved)} from the report's target table."""
    rows = {}
    for line in out.splitlines():
        m = re.match(r"^fold(\d+)\s+([-\d.e]+)\s+([-\d.]+)\s+([-\d.na]+)\s+([-\d.]+)\s+[-\d.]+\s*$", line)
        if m:
            rows[(int(m.group(1)), float(m.group(2)))] = (float(m.group(3)), float(m.group(4)), float(m.group(5)))
    return rows


def simulate_folds(path, csvname):
    """{(crease, B): fold} of `magfold simulate PATH` (the written pattern's own sweep)."""
    code, out, err = t.run("simulate", path, "-o", csvname, "-q")
    t.check(code == 0, "simulate %s exits 0 (%d): %s" % (path, code, err))
    res = {}
    if code != 0:
        return res
    with open(os.path.join(t.work, csvname)) as f:
        rows = list(csv.reader(l for l in f if not l.startswith("#")))
    head = rows[0]
    for r in rows[1:]:
        B = float(r[0])
        for i, h in enumerate(head):
            m = re.match(r"fold(\d+)_deg", h)
            if m:
                res[(int(m.group(1)), B)] = float(r[i])
    return res


def check_design(name, args, expect_flip=None):
    """Run a design, check 'reached', simulate the written pattern, compare. Returns stdout."""
    out_xml = name + ".xml"
    code, out, err = t.run("design", *args, "-o", out_xml, "-q")
    # the written numbers are rounded to the 0.01 mm fabrication precision: no 4.999999999999997
    written = ""
    if os.path.exists(os.path.join(t.work, out_xml)):
        with open(os.path.join(t.work, out_xml)) as f:
            written = f.read()
    long_numbers = re.findall(r'points="[^"]*\d\.\d{7,}[^"]*"', written)          # the inputs hold at most 6 decimals
    t.check(not long_numbers, "%s: written patch vertices rounded (no float noise): %s" % (name, long_numbers[:1]))
    t.check("positions rounded to 0.01 mm" in out, "%s: the report says the positions are rounded\n%s" % (name, out))
    t.check(code == 0, "%s: design exits 0 (%d): %s" % (name, code, err))
    t.check("reached: every target within 0.2 deg" in out, "%s: reached\n%s" % (name, out))
    rows = report_rows(out)
    t.check(len(rows) > 0, "%s: target table parsed" % name)
    sim = simulate_folds(os.path.join(t.work, out_xml), name + ".csv")
    for (k, B), (target, before, achieved) in rows.items():
        s = sim.get((k, B))
        t.check(s is not None, "%s: simulate has fold%d at %g mT" % (name, k, B))
        if s is None:
            continue
        print("%s: fold%d@%g target %.3f before %.3f design %.3f simulate %.6f" % (name, k, B, target, before, achieved, s))
        t.check(abs(s - achieved) <= 0.001, "%s: simulate %.6f vs the design's %.3f deg" % (name, s, achieved))
        t.check(abs(s - target) <= 0.2, "%s: simulate %.4f within 0.2 deg of the target %.3f" % (name, s, target))
        t.check(abs(before - target) > 0.3, "%s: the input missed fold%d (%.3f vs %.3f)" % (name, k, before, target))
    if expect_flip is not None:
        pl = [l.split() for l in out.splitlines() if re.match(r"^\d+\s+\d+\s+[-\d.]+\s+[-\d.]+\s+[-\d.]+\s+(kept|flipped)", l)]
        flipped = [int(p[0]) for p in pl if p[5] == "flipped"]
        t.check(expect_flip in flipped, "%s: patch %d flipped (flipped: %s)" % (name, expect_flip, flipped))
    t.check(not [f for f in os.listdir(t.work) if f.startswith(out_xml) and f != out_xml],
            "%s: no temporary file left beside %s" % (name, out_xml))
    return out


# 1. places (gravity): the input folds -20.334 / -17.276 deg at 40 mT
out = check_design("flaps", [flaps, "--target", "@40:fold1=-21.3,fold2=-17.7", "--plot", "flaps.png"])
png = os.path.join(t.work, "flaps.png")
t.check(os.path.exists(png) and os.path.getsize(png) > 10000, "--plot: the designed sheet rendered")
t.check("active constraints: none" in out, "flaps: an interior design (no constraint active)")
# the written patches keep 1 mm (half the crease width) from the creases x = 20, 40 and stay in 0..60 x 0..12
root = ET.parse(os.path.join(t.work, "flaps.xml")).getroot()
moved = 0.0
for i, p in enumerate(root.iter("patch")):
    xy = [float(v) for v in p.get("points").split()]
    xs, ys = xy[0::2], xy[1::2]
    lo, hi = (21, 39) if i == 0 else (41, 60)
    t.check(min(xs) >= lo - 1e-6 and max(xs) <= hi + 1e-6 and min(ys) >= -1e-6 and max(ys) <= 12 + 1e-6,
            "patch %d inside its face with the crease clearance: x %.4f..%.4f y %.4f..%.4f" % (i + 1, min(xs), max(xs), min(ys), max(ys)))
    moved = max(moved, abs(min(xs) - (26 if i == 0 else 46)))
t.check(moved > 0.5, "the design moved a patch (%.3f mm)" % moved)
# the moved patches sit on the 0.01 mm fabrication grid (the input's vertices are whole mm)
for p in root.iter("patch"):
    bad = [v for v in p.get("points").split() if re.search(r"\.\d{3,}", v)]
    t.check(not bad, "flaps.xml: patch vertices on the 0.01 mm grid: %s" % p.get("points"))
code, out, err = t.run("design", flaps, "--target", "@40:fold1=-21.3,fold2=-17.7", "--precision", "0.5", "-o", "flaps-05.xml", "-q")
t.check(code in (0, 4) and "positions rounded to 0.5 mm" in out, "--precision 0.5 (%d): %s%s" % (code, out, err))
for p in (ET.parse(os.path.join(t.work, "flaps-05.xml")).getroot().iter("patch") if code in (0, 4) else []):
    vals = [float(v) for v in p.get("points").split()]
    t.check(all(abs(v * 2 - round(v * 2)) < 1e-9 for v in vals), "--precision 0.5: vertices on the 0.5 mm grid: %s" % vals)
crease_a1 = [c for c in root.iter("crease") if c.get("from") == "a1" and c.get("to") == "b1"]
t.check(crease_a1 and crease_a1[0].get("assignment") == "M" and crease_a1[0].get("target") == "-21.3"
        and crease_a1[0].get("target-field") == "40",
        "crease 1 keeps its label (M), with its target and the field it is for: %s"
        % (crease_a1[0].attrib if crease_a1 else None))
# designing the written pattern again reads its targets at their own field (no --field)
code, out, err = t.run("design", "flaps.xml", "-q")
rows = report_rows(out)
t.check(code == 0 and sorted(rows.keys()) == [(1, 40.0), (2, 40.0)], "targets read back at target-field (%d): %s %s"
        % (code, rows, err))

# 2. polarity: fold2 = +10 deg needs patch 2 flipped (crease 2 is labelled M: --free labels lets it fold V)
code, out, err = t.run("design", flaps, "--target", "@40:fold2=10", "--free", "labels", "-q")
t.check(code == 4 and "NOT REACHED" in out and "the wrong sign for the current polarity" in out
        and "try --free polarity" in out,
        "fold2 = +10 without --free polarity: exit 4, the report names the polarity and suggests --free polarity (%d)\n%s%s"
        % (code, out, err))
out = check_design("flaps-flip", [flaps, "--target", "@40:fold2=10", "--free", "polarity,labels"], expect_flip=2)
t.check("relabelled (--free labels): crease 2 (a2-b2): M -> V" in out, "flaps-flip: the relabelled crease listed\n" + out)
# labels kept by default: on the Miura sheet fold1 = +10 deg on a mountain crease cannot be met; the label stays
# (check finds no Maekawa failure), the report says why, exit 4
code, out, err = t.run("design", miura, "--target", "@100:fold1=10", "--free", "polarity,direction", "-o", "miura-kept.xml",
                       "-q")
t.check(code == 4 and "cannot be met: fold1 at 100 mT = +10.000 deg is a valley fold but crease 1 is labelled mountain" in out
        and "--free labels relabels it" in out and "NOT REACHED: 1 target against its crease's label" in out,
        "miura fold1 = +10 with labels kept: exit 4 and the reason (%d)\n%s%s" % (code, out, err))
code, out, err = t.run("check", os.path.join(t.work, "miura-kept.xml"))
t.check(code == 0 and "Maekawa" not in out and " 0 warnings" in out, "miura-kept.xml: check clean (%d)\n%s" % (code, out))
out = check_design("miura-flip", [miura, "--target", "@100:fold1=11", "--free", "polarity,direction,labels"], expect_flip=2)
t.check("relabelled (--free labels): crease 1 (v0_1-v1_1): M -> V" in out, "miura-flip: the relabelled crease listed\n" + out)

# 3. bad input
with open(flaps) as f:
    text = f.read()
PATCH1_LINE = 1 + text[:text.index('points="26 3')].count("\n")
bad = [
    (["--target", "@40:fold3=10"], 2, r"design-flaps\.xml: target fold3: the sheet has 2 creases"),
    (["--target", "@40:fold1=190"], 2, r"design-flaps\.xml: target fold1 = 190 deg must lie strictly between"),
    (["--target", "@40:fold1=10", "--length", "5:10"], 2, r"design-flaps\.xml: --length applies to strips"),
    (["--target", "@40:fold1=10", "--verify", "mek"], 2, r"design-flaps\.xml: --verify mek applies to strips"),
    (["--target", "@40:fold1=10", "--margin", "-1"], 1, r"--margin -1: expected a clearance >= 0"),
    (["--target", "@40:fold1=10", "--margin", "3.5"], 2, r"design-flaps\.xml:%d: <patch> 1 is 3 mm from the boundary "
     r"(a1-a2|b2-b1) of its face 1; design keeps patches 3\.5 mm away" % PATCH1_LINE),
    (["--from-assignment", "--field", "40"], 2, r"design-flaps\.xml: --from-assignment applies to strips"),
    (["--field", "40"], 1, r"no --target given and no <crease \.\.\. target=\.\.\.> on the sheet"),
]
for args, want, msg in bad:
    code, out, err = t.run("design", flaps, *args)
    t.check(code == want and re.search(msg, err), "design %s: exit %d (got %d), message /%s/: %s" % (" ".join(args), want, code, msg, err.strip()))
# a patch inside a crease's compliant strip, two patches overlapping, --free direction on a strip
inside = t.write("flaps-inside.xml", text.replace('points="26 3 34 3 34 9 26 9"', 'points="20.5 3 28.5 3 28.5 9 20.5 9"'))
code, out, err = t.run("design", inside, "--target", "@40:fold1=10")
t.check(code == 2 and re.search(r"flaps-inside\.xml:%d: <patch> 1 is 0\.5 mm from the crease (a1-b1|b1-a1) of its face 1; "
                                r"design keeps patches 1 mm away" % PATCH1_LINE, err),
        "a patch in a crease strip: exit 2 with file:line (%d): %s" % (code, err.strip()))
overlap = t.write("flaps-overlap.xml", text.replace('<patch points="46 3', '<patch points="30 4 33 4 33 8 30 8" thickness="1" '
                                                    'material="mae" magnetization="0 1 0"/>\n    <patch points="46 3'))
code, out, err = t.run("design", overlap, "--target", "@40:fold1=10")
t.check(code == 2 and re.search(r"flaps-overlap\.xml:\d+: <patch> 2 overlaps patch 1 \(line \d+\) on face 1", err),
        "overlapping patches: exit 2 with file:line (%d): %s" % (code, err.strip()))
code, out, err = t.run("design", os.path.join(t.src, "patterns", "accordion4.xml"), "--target", "@100:fold1=20",
                       "--free", "direction")
t.check(code == 1 and "--free direction applies to sheets" in err, "--free direction on a strip: exit 1 (%d): %s" % (code, err.strip()))
# targets from the sheet's <crease target=...> at --field
labelled = t.write("flaps-labelled.xml", text.replace('<crease from="a1" to="b1" assignment="M"/>',
                                                      '<crease from="a1" to="b1" assignment="M" target="-21.4"/>'))
code, out, err = t.run("design", labelled, "--field", "40", "-q")
rows = report_rows(out)
t.check(code == 0 and list(rows.keys()) == [(1, 40.0)] and rows[(1, 40.0)][0] == -21.4 and "reached" in out,
        "targets from <crease target=>: %s %s" % (rows, err))
# --free face: with one patch, on panel 1, fold2 = +11 deg needs it on panel 2 (the designer
# reaches fold1, fold2 = -5.2, +11 there); without --free face it is not reached
one = t.write("one.xml", re.sub(r'    <patch points="46 3.*\n', "", text))
code, out, err = t.run("design", one, "--target", "@40:fold1=-5.2,fold2=11", "--free", "labels", "-q")
t.check(code == 4 and "NOT REACHED" in out, "one patch, fold2 = +11 without --free face: not reached (%d)\n%s%s" % (code, out, err))
out = check_design("one-face", [one, "--target", "@40:fold1=-5.2,fold2=11", "--free", "face,labels"])
t.check(re.search(r"^1\s+2\s", out, re.M) and "moved from face 1" in out, "the patch moved to face 2:\n" + out)

# a patch on a non-convex (L-shaped) face keeps its place; the flap's patch still moves
lshape = t.write("lshape.xml", """<?xml version="1.0" encoding="UTF-8"?>
<pattern version="1" name="L and flap" units="mm">
  <material id="pdms" model="linear-elastic" E="1e6" nu="0.45" density="1000"/>
  <material id="mae" model="linear-elastic" E="1e6" nu="0.45" density="4000" remanence="50000"/>
  <sheet thickness="0.8" material="pdms" crease-width="2" crease-thickness="0.8">
    <vertex id="o" x="0" y="0"/> <vertex id="a" x="20" y="0"/> <vertex id="b" x="20" y="10"/>
    <vertex id="c" x="10" y="10"/> <vertex id="d" x="10" y="20"/> <vertex id="e" x="0" y="20"/>
    <vertex id="f" x="40" y="0"/> <vertex id="g" x="40" y="10"/>
    <crease from="o" to="a" assignment="B"/> <crease from="b" to="c" assignment="B"/>
    <crease from="c" to="d" assignment="B"/> <crease from="d" to="e" assignment="B"/>
    <crease from="e" to="o" assignment="B"/> <crease from="a" to="f" assignment="B"/>
    <crease from="f" to="g" assignment="B"/> <crease from="g" to="b" assignment="B"/>
    <crease from="a" to="b" assignment="V"/>
    <patch points="2 2 8 2 8 8 2 8" thickness="1" material="mae" magnetization="1 0 0"/>
    <patch points="26 2 34 2 34 8 26 8" thickness="1" material="mae" magnetization="1 0 0"/>
    <fix vertex="o"/> <fix vertex="e"/> <fix vertex="d"/>
  </sheet>
  <field direction="0 0 1" sweep="0 40 10"/>
  <gravity vector="0 0 -9.81"/>
</pattern>
""")
code, out, err = t.run("simulate", lshape, "-q")
f40 = [float(l.split()[1]) for l in out.splitlines() if l.split() and l.split()[0] == "40.00"]
t.check(code == 0 and len(f40) == 1, "L-shaped sheet simulates (%d): %s" % (code, err))
if f40:
    code, out, err = t.run("design", lshape, "--target", "@40:fold1=%.3f" % (f40[0] + 0.5), "-q")
    pl = {l.split()[0]: l for l in out.splitlines() if re.match(r"^[12]\s+\d+\s", l)}
    t.check(code == 0 and "reached" in out and "face not convex: place kept" in pl.get("1", "")
            and "place kept" not in pl.get("2", "") and "dx1" not in out and "dx2" in out,
            "a patch on a non-convex face keeps its place, the other moves (%d):\n%s%s" % (code, out, err))
sys.exit(t.done())
