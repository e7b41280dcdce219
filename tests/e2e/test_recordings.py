#!/usr/bin/env python3
"""Recordings are read strictly: what the pattern cannot predict, a wrong separator, and
standard deviations or values that no measurement has are refused with FILE:LINE (exit 2);
confidence intervals stay inside the parameters' physical bounds.
usage: test_recordings.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check, run, write = T.check, T.run, T.write
acc4 = os.path.join(T.src, "patterns", "accordion4.xml")      # four creases, free end
acc2 = os.path.join(T.src, "patterns", "accordion2.xml")      # clamped at both ends: a force

bad = [  # (recording text, the line the message must name, words it must contain)
    ("B_mT,fold5_deg\n0,1\n10,2\n20,3\n", 1, 'column "fold5_deg": the pattern has 4 creases (fold1_deg to fold4_deg)'),
    ("B_mT,force_mN\n0,1\n10,2\n20,3\n", 1, 'column "force_mN": the pattern has no support at both ends'),
    ("B_mT;fold1_deg\n0;1\n", 1, "the separator is ';': magfold reads comma-separated values"),
    ("B_mT\tfold1_deg\n0\t1\n", 1, "the separator is a tab: magfold reads comma-separated values"),
    ("B_mT,fold1_deg,fold1_deg_sd\n0,1,0.5\n10,2,-0.5\n20,3,1\n", 3, '"fold1_deg_sd": -0.5 is not a standard deviation'),
    ("B_mT,fold1_deg,fold1_deg_sd\n0,1,0\n10,2,1\n20,3,1\n", 2, '"fold1_deg_sd": 0 is not a standard deviation'),
    ("B_mT,fold1_deg,fold1_deg_sd\n0,1,\n10,2,1\n20,3,1\n", 2, '"fold1_deg_sd" is empty where "fold1_deg" has a value'),
    ("B_mT,fold1_deg,fold1_deg_sd\n0,1,1e-300\n10,2,1\n20,3,1\n", 2, "below any measurement's uncertainty"),
    ("B_mT,fold1_deg\n0,1\n10,-1e308\n20,3\n", 3, '"fold1_deg": -1e+308 is not a plausible value (|value| > 36000 deg)'),
    ("B_mT,fold1_deg\n0,1\n1e9,2\n20,3\n", 3, '"B_mT": 1e+09 is not a plausible value (|value| > 100000 mT)'),
    ("B_mT,fold2_deg_sd\n0,1\n10,2\n20,3\n", 1, '"fold2_deg_sd" is the standard deviation of "fold2_deg", which the recording does not have'),
]
for k, (text, line, words) in enumerate(bad):
    path = write(f"bad{k}.csv", text)
    for verb in (["fit", acc4, path, "--param", "E"], ["diagnose", acc4, path], ["simulate", acc4, "--compare", path]):
        rc, so, se = run(*verb, timeout=120)
        lines = se.strip().splitlines()
        ok = rc == 2 and len(lines) == 1 and lines[0].startswith(f"{path}:{line}: ") and words in lines[0]
        check(ok, f"{verb[0]} on {text.splitlines()[0]!r}...: exit 2 and one line '{path}:{line}: ...{words}...' (got {rc}: {se.strip()!r})")

# what the pattern does predict is accepted: force on a two-end strip, a column of the user's own
rc, so, se = run("simulate", acc2, "-o", "a2.csv", timeout=120)
rc, so, se = run("fit", acc2, "a2.csv", "--param", "E", timeout=120)
check(rc == 0, f"force_mN and disp_mm of a strip clamped at both ends are observables (exit {rc}: {se.strip()})")
path = write("own.csv", "B_mT,fold1_deg,temperature_C\n0,-0.7,21\n10,0.8,21\n20,2.3,22\n")
rc, so, se = run("fit", acc4, path, "--param", "E", timeout=120)
check(rc == 0, f"a column of the user's own is ignored (exit {rc}: {se.strip()})")

# a modulus' interval does not go negative even when the fit hardly fixes it (sigma ~ E):
# +-1.96 sigma on log E, i.e. E exp(+-1.96 sigma / E)
rc, so, se = run("synth", acc4, "--noise", "6", "--seed", "3", "--field", "0:10:5", "-o", "weak.csv", timeout=120)
rc, so, se = run("fit", acc4, "weak.csv", "--param", "E", timeout=120)
m = re.search(r"^\s+E\s+(\S+)\s+(\S+)\s+\[\s*(\S+),\s*(\S+)\]", so, re.M)
check(m is not None, f"fit prints E with an interval ({so!r})")
if m:
    E, s, lo, hi = (float(x) for x in m.groups())
    check(1.96 * s > E, f"the case is one where E - 1.96 sigma < 0 (E {E:g}, sigma {s:g})")
    check(0 < lo < E < hi, f"the interval [{lo:g}, {hi:g}] is positive and holds E = {E:g}")
    # sigma is printed to 3 digits: the exponent 1.96 s/E (~1.7) carries up to 1.7 x 1.7e-3 of rounding
    check(abs(lo / (E * pow(2.718281828459045, -1.96 * s / E)) - 1) < 5e-3, f"lower end E exp(-1.96 s/E) ({lo:g})")

sys.exit(T.done())
