#!/usr/bin/env python3
"""End-to-end tests of the magfold command line: exit codes, messages, outputs.
usage: test_cli.py MAGFOLD SOURCE_DIR WORKDIR"""
import csv
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
magfold, src, work = T.magfold, T.src, T.work
check, run, write = T.check, T.run, T.write


def read_csv(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    return rows[0], [[float(x) if x else float("nan") for x in r] for r in rows[1:]]


pat = os.path.join(src, "patterns", "accordion4.xml")

# 1. simulate writes the recording format; fit on its own output gives a zero residual
out = os.path.join(work, "a4.csv")
rc, so, se = run("simulate", pat, "-o", out, "--plot", "a4.png", "--shape", "a4-shape.png", "--at", "0,100,200")
check(rc == 0, f"simulate exit 0 (got {rc}: {se})")
hdr, rows = read_csv(out)
check(hdr[:5] == ["B_mT", "fold1_deg", "fold2_deg", "fold3_deg", "fold4_deg"], f"result header {hdr}")
check(len(rows) == 21, f"21 result rows (got {len(rows)})")
check(os.path.getsize(os.path.join(work, "a4.png")) > 10000, "fold plot written")
check(os.path.getsize(os.path.join(work, "a4-shape.png")) > 10000, "shape picture written")
check(not [f for f in os.listdir(work) if ".tmp." in f], "no temporary files left")
rc, so, se = run("fit", pat, out, "--param", "E")
check(rc == 0, f"fit exit 0 ({se})")
m = re.search(r"rms ([0-9.e+-]+) -> ([0-9.e+-]+)", so)
check(m is not None and float(m.group(2)) < 1e-6, f"round trip: simulate -> CSV -> fit gives rms {m.group(2) if m else '?'} (< 1e-6 deg)")
m = re.search(r"^\s+E\s+([0-9.e+-]+)", so, re.M)
check(m is not None and abs(float(m.group(1)) / 564000 - 1) < 1e-6, f"round trip recovers E = 564 kPa ({m.group(1) if m else '?'})")

# 2. bad input: exit 2, one line naming file and line
bad = write("bad.xml", '<?xml version="1.0"?>\n<pattern version="1" units="mm">\n'
            '  <material id="pdms" model="neo-hookean" E="5e5" nu="0.49"/>\n'
            '  <material id="mae" model="neo-hookean" E="1e6" nu="0.49" remanence="4e4"/>\n'
            '  <strip length="50" thickness="2" width="10" material="pdms">\n    <clamp at="start"/>\n'
            '    <patch at="60" length="10" thickness="1" material="mae" magnetization="1 0"/>\n'
            '  </strip>\n</pattern>\n')
rc, so, se = run("simulate", bad)
check(rc == 2, f"bad pattern exit 2 (got {rc})")
lines = se.strip().splitlines()
check(len(lines) == 1 and lines[0].startswith(bad + ":7: <patch>"), f"one line naming file:7 and <patch>: {se!r}")
rc, so, se = run("info", os.path.join(work, "missing.xml"))
check(rc == 2 and "missing.xml" in se, f"missing file exit 2 ({rc}, {se!r})")
rc, so, se = run("frobnicate")
check(rc == 1, f"unknown verb exit 1 (got {rc})")
rc, so, se = run("simulate", pat, "--field", "0:abc:1")
check(rc == 1, f"bad --field exit 1 (got {rc})")
rec = write("rec.csv", "B_mT,fold1_deg\n0,0\n10,x\n")
rc, so, se = run("fit", pat, rec, "--param", "E")
check(rc == 2 and "rec.csv:3:" in se, f"bad recording exit 2 with file:line ({rc}, {se!r})")

# 3. inputs are never overwritten
before = open(pat).read()
rc, so, se = run("simulate", pat, "-o", pat)
check(rc == 2 and "refusing to overwrite" in se and open(pat).read() == before, f"output = input refused ({rc}, {se!r})")

# 4. solver failure: exit 3, a message saying where, the converged rows kept
rod = write("rod.xml", '<?xml version="1.0"?>\n<pattern version="1" units="mm">\n'
            '  <material id="mae" model="neo-hookean" E="1e6" nu="0.49" remanence="6e4"/>\n'
            '  <strip length="40" thickness="1" width="5" material="mae" magnetization="1 0">\n'
            '    <clamp at="start"/>\n    <displace at="end" x="5"/>\n  </strip>\n'
            '  <field direction="0 1" sweep="0 10 1"/>\n</pattern>\n')
out3 = os.path.join(work, "rod.csv")
if os.path.exists(out3):
    os.unlink(out3)
rc, so, se = run("simulate", rod, "-o", out3, "--links", "20")
check(rc == 3, f"unreachable end displacement: exit 3 (got {rc})")
check("solver failure" in se and "load factor" in se, f"the message says where: {se!r}")
# nothing converged: no file (a header alone would be a CSV that magfold refuses as a recording)
check(not os.path.exists(out3) and "nothing was written to" in se, f"no header-only CSV when no row converged ({se!r})")

# 5. check: the label lint
lab = write("label.xml", open(pat).read().replace('<crease index="1" assignment="valley"/>',
                                                   '<crease index="1" assignment="mountain"/>'))
rc, so, se = run("check", lab)
check(rc == 0 and "crease 1 is labelled mountain but the patch polarities fold it valley" in so,
      f"check names a wrong label: {so!r}")

# 6. synth and diagnose end to end
r = os.path.join(work, "syn.csv")
rc, so, se = run("synth", pat, "--effect", "crease-stiffness:2=2.5", "--noise", "0.4", "--seed", "3",
                 "--field", "0:150:15", "-o", r)
check(rc == 0, f"synth exit 0 ({se})")
# the noise is estimated from the recording's own 11 rows (0.251 deg for the true 0.4): the
# correct model's rms 0.418 is within what pure noise reaches against so uncertain an estimate
rc, so, se = run("diagnose", pat, r, "--report", "rep.json", "--plot", "diag.png")
check(rc == 0 and "Verdict: crease-stiffness at crease 2" in so, f"diagnose names crease-stiffness:2: {so[-400:]!r}")
check(os.path.getsize(os.path.join(work, "diag.png")) > 10000, "diagnosis plot written")

# 7. fit with the FE engine (plane stress) agrees with the MEK on the Zhao cantilever
zp, zr = os.path.join(src, "patterns", "zhao2019-rod.xml"), os.path.join(src, "docs", "data", "zhao2019_perpendicular.csv")
vals = {}
for eng in (["--engine", "mek"], ["--engine", "fe", "--plane", "stress"]):
    rc, so, se = run("fit", zp, zr, "--param", "M", *eng)
    m = re.search(r"^\s+M\s+([0-9.e+-]+)", so, re.M)
    check(rc == 0 and m is not None, f"fit {' '.join(eng)} exit 0 ({se})")
    vals[eng[1]] = float(m.group(1)) if m else float("nan")
check(abs(vals["fe"] / vals["mek"] - 1) < 0.01, f"FE plane-stress M {vals['fe']} within 1 % of the MEK's {vals['mek']}")

# 8. simulate --engine fe --plot: the deformed-mesh picture, --at chooses the panels
def png_size(name):
    with open(os.path.join(work, name), "rb") as f:
        head = f.read(24)
    return (int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")) if head[:4] == b"\x89PNG" else (0, 0)


rc, so, se = run("simulate", zp, "--engine", "fe", "--plane", "stress", "--plot", "rod-fe.png", "-q")
check(rc == 0 and "wrote rod-fe.png" in so, f"simulate --engine fe --plot exit 0 ({se})")
w4, h4 = png_size("rod-fe.png")
rc, so, se = run("simulate", zp, "--engine", "fe", "--plane", "stress", "--plot", "rod-fe2.png", "--at", "0,50", "-q")
w2, h2 = png_size("rod-fe2.png")
check(rc == 0 and w4 == w2 == 1400 and 0 < h2 < h4, f"FE plot: 4 default panels {w4}x{h4}, --at 0,50 two panels {w2}x{h2}")
rc, so, se = run("simulate", zp, "--engine", "fe", "--plane", "stress", "--plot", "rod-fe.svg", "-q")
check(rc == 0 and os.path.getsize(os.path.join(work, "rod-fe.svg")) > 10000, f"FE plot as SVG ({se})")
rc, so, se = run("simulate", zp, "--engine", "fe", "--plot", "rod-fe.gif", "-q")
check(rc == 1 and 'rod-fe.gif: unknown extension ".gif"; a picture is PNG or SVG: use a .png or .svg name' in se, f"FE plot .gif: usage error, exit 1 as the MEK plot ({rc}, {se!r})")

# 9. design --verify fe: the designed pattern through the FE; on accordion4 the FE and the MEK
# agree to a few per cent (docs/fe.md: plane-strain E' and the compliant FE creases nearly cancel)
rc, so, se = run("design", pat, "--target", "fold4=-50", "--field", "100", "--verify", "fe", "-q")
m = re.search(r"^fold4\s+100\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)$", so, re.M)
check(rc == 0 and "FE check" in so and m is not None, f"design --verify fe exit 0 with an FE table ({se}{so[-300:]})")
if m:
    tgt, mek, fe = float(m.group(1)), float(m.group(2)), float(m.group(3))
    check(abs(mek - tgt) < 0.2 and abs(fe / mek - 1) < 0.05, f"design --verify fe: target {tgt}, MEK {mek}, FE {fe} (within 5 %)")

sys.exit(T.done())
