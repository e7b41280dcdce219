#!/usr/bin/env python3
"""Continuation reaches every field exactly, in either direction, from any row order.

A field sweep is a continuation from one solved field to the next. Descending sweeps
(--field 80:10:-70), recordings whose rows are not sorted, and a fit or diagnosis that
re-solves them must finish, with each row the equilibrium at its own field: compared with a
solve at that field alone (the strips here have one stable branch over these fields, so the
equilibrium does not depend on the path; agreement to 1e-5 deg, the solvers' tolerance being
far below).
usage: test_continuation.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import random
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check, run, write = T.check, T.run, T.write
HANG = 120  # seconds: each run here takes well under 10 s when it works
acc4 = os.path.join(T.src, "patterns", "accordion4.xml")
hinge = os.path.join(T.src, "patterns", "single-hinge.xml")


def rows_of(path):
    with open(path) as f:
        lines = [ln for ln in f.read().splitlines() if ln and not ln.startswith("#")]
    return lines[0].split(","), [[float(x) if x else float("nan") for x in ln.split(",")] for ln in lines[1:]]


def sweep(pattern, field, name, *extra):
    out = os.path.join(T.work, name)
    rc, so, se = run("simulate", pattern, "--field", field, "-o", out, *extra, timeout=HANG)
    check(rc == 0, f"simulate {os.path.basename(pattern)} --field {field} {' '.join(extra)} ends with exit 0 (got {rc}: {se.strip()[-200:]})")
    return rows_of(out)[1] if rc == 0 else []


def alone(pattern, B, *extra):
    rows = sweep(pattern, f"{B}:{B}:1", f"alone-{B}.csv", *extra)
    return rows[0] if rows else None


# 1. descending sweeps, MEK and FE: the rows at the asked fields, each the equilibrium there
for pattern, field, want, extra in [(acc4, "80:10:-70", [80, 10], []),
                                    (acc4, "80:0:-10", [80, 70, 60, 50, 40, 30, 20, 10, 0], []),
                                    (acc4, "0.1:0.03:-0.07", [0.1, 0.03], []),
                                    (hinge, "10:0:-5", [10, 5, 0], ["--engine", "fe"])]:
    rows = sweep(pattern, field, "desc.csv", *extra)
    got = [r[0] for r in rows]
    check(got == want, f"{field}{' FE' if extra else ''}: rows at {want} mT exactly (got {got})")
    for r in rows[:: max(1, len(rows) // 3)]:
        ref = alone(pattern, r[0], *extra)
        if ref:
            d = max(abs(a - b) for a, b in zip(r[1:], ref[1:]) if a == a and b == b)
            check(d < 1e-5, f"{field}{' FE' if extra else ''}: the row at {r[0]} mT is the equilibrium there (largest difference {d:.2e} vs a solve alone)")

# 2. recordings out of order: fit and diagnose finish and do not depend on the order
rc, so, se = run("synth", acc4, "--effect", "gravity=9.81,90", "--noise", "0.3", "--field", "0:100:10", "-o", "rec.csv", timeout=HANG)
check(rc == 0, f"synth exit 0 ({se})")
with open(os.path.join(T.work, "rec.csv")) as f:
    lines = f.read().splitlines()
head = [ln for ln in lines if ln.startswith("#") or ln.startswith("B_mT")]
body = [ln for ln in lines if ln not in head]
check(len(body) == 11, f"an 11-row recording ({len(body)})")


def fitted_E(name):
    rc, so, se = run("fit", acc4, name, "--param", "E", timeout=HANG)
    check(rc == 0, f"fit on {name} exits 0 (got {rc}: {se.strip()[-200:]})")
    m = re.search(r"^\s+E\s+([0-9.e+-]+)", so, re.M)
    return float(m.group(1)) if m else float("nan")


E_sorted = fitted_E("rec.csv")
rng = random.Random(2026)
for k in range(8):
    order = body[:]
    rng.shuffle(order)
    write(f"shuffled{k}.csv", "\n".join(head + order) + "\n")
    E = fitted_E(f"shuffled{k}.csv")
    check(abs(E / E_sorted - 1) < 1e-6, f"order {k}: fit gives E = {E:.7g} as on the sorted rows ({E_sorted:.7g})")

write("two.csv", "\n".join(head + [ln for ln in body if ln.split(",")[0] in ("80", "10")][::-1]) + "\n")
check(fitted_E("two.csv") > 0, "fit on rows at 80 then 10 mT finishes")

for k in range(2):
    rc, so, se = run("diagnose", acc4, f"shuffled{k}.csv", "--try", "gravity,crease-stiffness", timeout=4 * HANG)
    check(rc == 0 and "Verdict: gravity" in so, f"diagnose on shuffled rows {k} ends with the gravity verdict (exit {rc}: {se.strip()[-200:]})")

sys.exit(T.done())
