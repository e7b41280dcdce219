#!/usr/bin/env python3
"""magfold design end to end: the designed pattern simulates to the targets (0.2 deg), on the
shipped accordion and on strips the optimizer has never seen; exit codes and messages.
Also (issue 13, "design never surprises"): positions rounded to --precision (0.01 mm) with the
figures of the rounded design; written targets carry their field (target-field) and `check`
compares them there; exit 4 when a target is not reached, the true cause named (the wrong sign
for the current polarity); M/V labels kept unless --free labels; --from-assignment keeps the
other folds as soft targets (+-2 deg).
usage: test_design_cli.py MAGFOLD SOURCE_DIR WORKDIR"""
import csv
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
magfold, src, work = T.magfold, T.src, T.work
check, run, write = T.check, T.run, T.write


def simulate_folds(pattern, B_mT):
    out = os.path.join(work, "sim.csv")
    rc, so, se = run("simulate", pattern, "-o", out, "-q")
    check(rc == 0, "simulate %s: rc %d %s" % (pattern, rc, se))
    with open(out) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    head, data = rows[0], rows[1:]
    for r in data:
        if abs(float(r[0]) - B_mT) < 1e-9:
            return {h: float(v) for h, v in zip(head, r) if v}
    check(False, "%s: no row at %g mT" % (pattern, B_mT))
    return {}


def design_and_check(name, pattern, targets, B_mT, extra=()):
    out = os.path.join(work, name + "-designed.xml")
    plot = os.path.join(work, name + ".png")
    spec = ",".join("fold%d=%g" % kv for kv in targets.items())
    rc, so, se = run("design", pattern, "--target", spec, "--field", str(B_mT), "-o", out, "--plot", plot, *extra)
    check(rc == 0 and "reached: every target within 0.2 deg" in so, "%s: design rc %d\n%s%s" % (name, rc, so, se))
    check(os.path.exists(plot) and os.path.getsize(plot) > 1000, name + ": plot written")
    if rc != 0:
        return
    row = simulate_folds(out, B_mT)
    worst = max(abs(row.get("fold%d_deg" % k, 1e9) - v) for k, v in targets.items())
    check(worst <= 0.2, "%s: simulate of the designed pattern misses a target by %.4f deg" % (name, worst))
    print("%-24s magfold simulate of the design: largest |fold - target| = %.5f deg" % (name, worst))
    # rounded to the fabrication precision: every written start and length a multiple of 0.01 mm
    # (in the file's units), and the report's achieved angles are those of the rounded design
    check("positions rounded to 0.01 mm" in so, name + ": the report says the positions are rounded")
    text = open(out).read()
    mm = 10.0 if 'units="cm"' in text else 1.0
    for a in re.findall(r'<patch at="([^"]+)" length="([^"]+)"', text):
        for v in a:
            check(abs(float(v) * mm * 100 - round(float(v) * mm * 100)) < 1e-6 and len(v) <= 8,
                  "%s: written position %s on the 0.01 mm grid" % (name, v))
    for k, v in targets.items():
        m = re.search(r"^fold%d\s+\S+\s+\S+\s+\S+\s+(\S+)" % k, so, re.M)
        check(m and abs(float(m.group(1)) - row["fold%d_deg" % k]) <= 0.001,
              "%s: reported fold%d %s is the rounded design's (simulate %.5f)" % (name, k, m.group(1) if m else None,
                                                                                 row.get("fold%d_deg" % k, 0)))
    # targets written with their field; check compares them there (no note about its own targets)
    check(all('target-field="%g"' % B_mT in l for l in text.splitlines() if "target=" in l),
          name + ": written targets carry target-field=\"%g\"" % B_mT)
    rc, co, ce = run("check", out)
    check(rc == 0 and "note: crease" not in co, "%s: check on the designed pattern is quiet about its targets:\n%s" % (name, co))


acc4 = os.path.join(src, "patterns", "accordion4.xml")
design_and_check("accordion4", acc4, {1: 30, 2: -40, 3: 25, 4: -30}, 100)
design_and_check("accordion4-50mT", acc4, {2: -25, 4: -20}, 50)
design_and_check("zigzag6", os.path.join(src, "patterns", "zigzag6.xml"), {1: 20, 2: -30, 3: 30, 4: -30, 5: 30, 6: -45}, 60)

# a strip the optimizer has never seen: cm, a bottom patch, field tilted, gravity oblique, target field not in the sweep
unseen = write("unseen.xml", """<?xml version="1.0"?>
<pattern version="1" name="unseen five-patch strip" units="cm">
  <material id="sil" model="mooney-rivlin" C10="120000" C01="30000" density="1070"/>
  <material id="ndfeb" model="neo-hookean" E="2000000" nu="0.45" density="3300" remanence="90000"/>
  <strip length="9" thickness="0.15" width="1.2" material="sil">
    <clamp at="start"/>
    <patch at="0.4" length="1.2" thickness="0.1" face="top" material="ndfeb" magnetization="1 0"/>
    <patch at="2.1" length="1.2" thickness="0.1" face="bottom" material="ndfeb" magnetization="-1 0"/>
    <patch at="3.8" length="1.2" thickness="0.1" face="top" material="ndfeb" magnetization="1 0"/>
    <patch at="5.5" length="1.2" thickness="0.1" face="top" material="ndfeb" magnetization="-1 0"/>
    <patch at="7.2" length="1.2" thickness="0.1" face="top" material="ndfeb" magnetization="1 0"/>
  </strip>
  <field direction="0.3 1" sweep="0 40 4"/>
  <gravity vector="9.81 -1"/>
</pattern>
""")
design_and_check("unseen", unseen, {1: 6, 2: -18, 3: 16, 4: -14, 5: 18}, 22)

# a schedule of two fields
out = os.path.join(work, "schedule.xml")
rc, so, se = run("design", acc4, "--target", "@40:fold2=-16", "--target", "@80:fold2=-31,fold4=-40", "-o", out)
check(rc == 0 and "reached" in so, "schedule: rc %d\n%s%s" % (rc, so, se))
if rc == 0:
    r40, r80 = simulate_folds(out, 40), simulate_folds(out, 80)
    worst = max(abs(r40["fold2_deg"] + 16), abs(r80["fold2_deg"] + 31), abs(r80["fold4_deg"] + 40))
    check(worst <= 0.2, "schedule: simulate misses by %.4f deg" % worst)
    print("%-24s magfold simulate of the design: largest |fold - target| = %.5f deg" % ("schedule 40/80 mT", worst))

# targets from the pattern's <crease target=...> labels
labelled = write("labelled.xml", open(acc4).read().replace(
    '<crease index="2" assignment="mountain"/>', '<crease index="2" assignment="mountain" target="-35"/>'))
rc, so, se = run("design", labelled, "--field", "100", "-o", os.path.join(work, "labelled-out.xml"))
check(rc == 0 and "reached" in so and "fold2" in so, "targets from labels: rc %d %s%s" % (rc, so, se))

# infeasible: exit 4, a clear "not reached" line naming the constraint, the closest design written
hinge = os.path.join(src, "patterns", "single-hinge.xml")
inf = os.path.join(work, "infeasible.xml")
rc, so, se = run("design", hinge, "--target", "fold1=120", "--field", "10", "-o", inf)
check(rc == 4 and "NOT REACHED" in so and "free end" in so and os.path.exists(inf), "infeasible: rc %d\n%s%s" % (rc, so, se))
# the wrong sign for the current polarity is named as the cause (not a length bound), --free polarity suggested
bare = write("hinge-unlabelled.xml", open(hinge).read().replace('<crease index="1" assignment="valley"/>', ''))
rc, so, se = run("design", bare, "--target", "fold1=-40", "--field", "10")
check(rc == 4 and "NOT REACHED" in so and "the wrong sign for the current polarity" in so and "try --free polarity" in so
      and "blocked by" not in so, "wrong sign: exit 4 and the polarity named as the cause: rc %d\n%s%s" % (rc, so, se))
rc, so, se = run("design", bare, "--target", "fold1=-40", "--field", "10", "--free", "polarity")
check(rc == 0 and "reached: every target" in so, "wrong sign, --free polarity: reached: rc %d\n%s%s" % (rc, so, se))
# labels are kept: a mountain target on the valley crease is not designed for, said so, exit 4, the label written
# unchanged; with --free labels the crease is relabelled and listed
kept = os.path.join(work, "hinge-kept.xml")
rc, so, se = run("design", hinge, "--target", "fold1=-40", "--field", "10", "--free", "polarity", "-o", kept)
check(rc == 4 and "cannot be met: fold1 at 10 mT = -40.000 deg is a mountain fold but crease 1 is labelled valley" in so
      and '<crease index="1" assignment="valley"/>' in open(kept).read(), "label kept: rc %d\n%s%s" % (rc, so, se))
relab = os.path.join(work, "hinge-relabelled.xml")
rc, so, se = run("design", hinge, "--target", "fold1=-40", "--field", "10", "--free", "polarity,labels", "-o", relab)
check(rc == 0 and "relabelled (--free labels): crease 1: valley -> mountain" in so
      and 'assignment="mountain" target="-40" target-field="10"' in open(relab).read(),
      "--free labels: relabelled and listed: rc %d\n%s%s" % (rc, so, se))
# --precision: 0.1 mm; bad values refused
p01 = os.path.join(work, "precision01.xml")
rc, so, se = run("design", acc4, "--target", "fold2=-25,fold4=-20", "--field", "50", "--precision", "0.1", "-o", p01)
check(rc == 0 and "positions rounded to 0.1 mm" in so, "--precision 0.1: rc %d\n%s%s" % (rc, so, se))
if rc == 0:
    for a in re.findall(r'<patch at="([^"]+)" length="([^"]+)"', open(p01).read()):
        check(all(abs(float(v) * 10 - round(float(v) * 10)) < 1e-9 and len(v) <= 6 for v in a), "--precision 0.1: %s" % (a,))
rc, so, se = run("design", acc4, "--target", "fold2=-25", "--field", "50", "--precision", "-1")
check(rc == 1 and "--precision -1: expected a fabrication precision in mm" in se, "--precision -1: rc %d %s" % (rc, se))

# crease layout -> patches
lay = write("layout.xml", """<?xml version="1.0"?>
<pattern version="1" name="layout" units="mm">
  <material id="pdms" model="neo-hookean" E="1200000" nu="0.49" density="1040"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2354" remanence="60000"/>
  <strip length="80" thickness="1.0" width="10" material="pdms">
    <clamp at="start"/>
    <crease index="1" at="0" width="3" assignment="valley"/>
    <crease index="2" at="15" width="4" assignment="mountain"/>
    <crease index="3" at="31" width="4" assignment="valley"/>
    <crease index="4" at="47" width="4" assignment="mountain"/>
  </strip>
  <field direction="0 1" sweep="0 60 5"/>
</pattern>
""")
lay_out = os.path.join(work, "layout-out.xml")
rc, so, se = run("design", lay, "--from-assignment", "--field", "40", "-o", lay_out)
check(rc == 0 and "M/V sequence realised" in so, "from-assignment: rc %d\n%s%s" % (rc, so, se))
# then a target for crease 4: the other creases keep their folds as soft targets (+-2 deg), not exact ones
polfold = {int(m.group(1)): float(m.group(2)) for m in re.finditer(r"^fold(\d+)\s+[\d.]+\s+[\d.]+\s+\w+\s+([-\d.]+)$", so, re.M)}
lay4 = os.path.join(work, "layout-fold4.xml")
rc, so, se = run("design", lay, "--from-assignment", "--field", "40", "--target", "fold4=-20", "-o", lay4)
check(rc == 0 and "reached: every target" in so and "keep their folds within +-2.0 deg: soft targets" in so
      and re.search(r"^fold1\s+40\s+[-\d.]+\+-2\s", so, re.M), "from-assignment soft targets: rc %d\n%s%s" % (rc, so, se))
if rc == 0:
    row = simulate_folds(lay4, 40)
    check(abs(row["fold4_deg"] + 20) <= 0.2, "from-assignment: fold4 %.3f" % row["fold4_deg"])
    for k in (1, 2, 3):
        check(abs(row["fold%d_deg" % k] - polfold[k]) <= 2.0 + 0.2,
              "from-assignment: fold%d %.3f kept within 2 deg of %.3f" % (k, row["fold%d_deg" % k], polfold[k]))
    check(len(re.findall(r"target=", open(lay4).read())) == 1, "from-assignment: only the asked target is written")
if rc == 0:
    # the proposed patches fill the bare strip between the creases, written as the decimals of the layout
    # (not 11.999999999999996) and without -0 in the magnetizations
    text = open(lay_out).read()
    check(re.findall(r'<patch at="([^"]+)" length="([^"]+)"', text) == [("3", "12"), ("19", "12"), ("35", "12"), ("51", "29")]
          and "-0" not in text, "from-assignment: patches written as the layout's decimals:\n" + text)
    row = simulate_folds(lay_out, 40)
    signs = [1, -1, 1, -1]
    check(all(s * row["fold%d_deg" % (k + 1)] > 1 for k, s in enumerate(signs)), "from-assignment: V M V M in simulate %s" % row)

# usage and bad input
rc, so, se = run("design", acc4, "--target", "fold1=30", "--field", "50", "--verify", "fem")
check(rc == 1 and "--verify fem: expected mek or fe" in se, "--verify fem: rc %d %s" % (rc, se))
rc, so, se = run("design", acc4, "--target", "fold1=30", "--field", "50", "-o", acc4)
check(rc == 2 and "refusing to overwrite an input file" in se, "overwrite refused: rc %d %s" % (rc, se))
rc, so, se = run("design", acc4, "--target", "fold9=30", "--field", "50")
check(rc == 2 and "fold9" in se, "fold9: rc %d %s" % (rc, se))
rc, so, se = run("design", acc4, "--target", "fold1=thirty", "--field", "50")
check(rc == 1, "bad target syntax: rc %d %s" % (rc, se))
# a closed chain (both ends clamped): designed, and the written pattern simulates to the achieved folds
a2_out = os.path.join(work, "a2-out.xml")
rc, so, se = run("design", os.path.join(src, "patterns", "accordion2.xml"), "--target", "fold1=6,fold2=-12", "--field", "40",
                 "-o", a2_out)
check(rc == 0 and "reached: every target" in so, "closed chain designed: rc %d\n%s%s" % (rc, so, se))
if rc == 0:
    row = simulate_folds(a2_out, 40)
    check(abs(row["fold1_deg"] - 6) < 0.2 and abs(row["fold2_deg"] + 12) < 0.2, "closed chain simulates to its targets: %s" % row)
# a strip with no start clamp
noclamp = write("noclamp.xml", open(os.path.join(src, "patterns", "accordion2.xml")).read().replace('<clamp at="start"/>', ''))
rc, so, se = run("design", noclamp, "--target", "fold1=10", "--field", "20")
check(rc == 2 and 'needs <clamp at="start"/>' in se, "no start clamp: rc %d %s" % (rc, se))

sys.exit(T.done())
