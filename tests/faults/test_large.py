#!/usr/bin/env python3
"""Large valid inputs work end to end: a strip with 10,000 patches (10,000 creases: one before each patch) solves,
writes its 10,004-column result, and that result reads back as a recording (a fit of E on
it recovers the pattern's E).
usage: test_large.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check, run, write = T.check, T.run, T.write

n = 10000
body = ['<?xml version="1.0" encoding="UTF-8"?>', '<pattern version="1" name="ten thousand patches" units="mm">',
        '  <material id="substrate" model="linear-elastic" E="1000000" nu="0.49" density="1040"/>',
        '  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2354" remanence="60000"/>',
        f'  <strip length="{3 * n}" thickness="1.0" width="10" material="substrate">', '    <clamp at="start"/>']
body += [f'    <patch at="{3 * i + 1}" length="2" thickness="1.0" material="mae" magnetization="1 0"/>' for i in range(n)]
body += ['  </strip>', '  <field direction="0 1"/>', '</pattern>']
pat = write("many.xml", "\n".join(body) + "\n")

rc, so, se = run("check", pat, timeout=300)
check(rc == 0, f"check accepts a 10,000-patch strip ({rc}: {se.strip()[-200:]})")
rc, so, se = run("simulate", pat, "--field", "0:1:1", "-o", "many.csv", timeout=300)
check(rc == 0, f"simulate solves and writes it ({rc}: {se.strip()[-200:]})")
if rc == 0:
    with open(os.path.join(T.work, "many.csv")) as f:
        header = [ln for ln in f if not ln.startswith("#")][0].strip().split(",")
    folds = sum(h.startswith("fold") for h in header)
    check(folds == n, f"the result has a column per crease: {n} (got {folds} of {len(header)} columns)")
    rc, so, se = run("fit", pat, "many.csv", "--param", "E", timeout=600)
    m = re.search(r"^\s+E\s+([0-9.e+-]+)", so, re.M)
    check(rc == 0 and m and abs(float(m.group(1)) / 1e6 - 1) < 1e-6, f"the result reads back as a recording: fit recovers E = 1 MPa ({rc}: {se.strip()[-200:]})")

sys.exit(T.done())
