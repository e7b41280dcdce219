#!/usr/bin/env python3
"""Issue 13 sections 6 and 7 through the CLI: the FE's stability column at 0 mT, simulate --at
naming the fields it drew, the table's note on crease columns not shown.
Usage: test_pictures_cli.py MAGFOLD SOURCE_DIR WORK_DIR"""
import math, os, subprocess, sys

magfold, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(work, exist_ok=True)
fails = 0


def run(*args):
    p = subprocess.run([magfold, *args], cwd=work, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def check(ok, what):
    global fails
    print(("ok   " if ok else "FAIL ") + what)
    fails += not ok


hinge = os.path.join(src, "patterns", "single-hinge.xml")

# 6: the flat unloaded single hinge is stable in the FE, with a finite positive scaled eigenvalue
rc, so, se = run("simulate", hinge, "--engine", "fe", "--field", "0:10:5")
rows = [l.split() for l in so.splitlines() if l.strip() and l.split()[0].replace(".", "").isdigit()]
check(rc == 0 and len(rows) == 3, f"FE sweep of 3 fields: rc {rc}, {len(rows)} rows ({se.strip()})")
for r in rows:
    v = float(r[4]) if len(r) > 4 else math.nan
    check("UNSTABLE" not in r and math.isfinite(v) and v > 0, f"B = {r[0]} mT: stability {r[4:]} (finite, > 0, stable)")

# 7: --at names the fields it drew when they differ from those asked for; silent when they agree
rc, so, se = run("simulate", hinge, "--field", "0:10:5", "--shape", "s.png", "--at", "0,4,10")
check(rc == 0 and "--at 0,4,10: drew B = 0, 5, 10 mT (the nearest solved fields)" in so, f"--at 0,4,10 named: {so!r}")
rc, so, se = run("simulate", hinge, "--field", "0:10:5", "--shape", "s.png", "--at", "0,5")
check(rc == 0 and "drew B" not in so, "--at 0,5 (solved fields): no note")

# 7: the table never refers to a CSV that was not written (nine creases: one not shown)
patches = "\n".join(f'    <patch at="{2 + 10 * i}" length="8" thickness="1" face="top" material="mae" magnetization="{1 if i % 2 == 0 else -1} 0"/>'
                    for i in range(9))
xml = f'''<?xml version="1.0" encoding="UTF-8"?>
<pattern version="1" name="nine creases" units="mm">
  <material id="substrate" model="linear-elastic" E="1000000" nu="0.49" density="1040"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2354" remanence="60000"/>
  <strip length="90" thickness="1.0" width="10" material="substrate">
    <clamp at="start"/>
{patches}
  </strip>
  <field direction="0 1" sweep="0 4 2"/>
</pattern>
'''
with open(os.path.join(work, "nine.xml"), "w") as f:
    f.write(xml)
rc, so, se = run("simulate", "nine.xml")
check(rc == 0 and "(crease 9 not shown: -o FILE.csv writes every crease)" in so and "in the CSV" not in so,
      f"no -o: the note names no CSV ({se.strip()}) {so[-200:]!r}")
rc, so, se = run("simulate", "nine.xml", "-o", "nine.csv")
check(rc == 0 and "(crease 9: in nine.csv)" in so and os.path.exists(os.path.join(work, "nine.csv")),
      f"-o nine.csv: the note names it {so[-200:]!r}")

print(f"{fails} failed")
sys.exit(1 if fails else 0)
