#!/usr/bin/env python3
"""Help on every verb, the effect catalog, and specific messages for bad option values.
usage: test_help.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
src, work = T.src, T.work
check, run, write = T.check, T.run, T.write
pat = os.path.join(src, "patterns", "accordion4.xml")
hinge = os.path.join(src, "patterns", "single-hinge.xml")

# 1. every verb of cli/main.c's table: VERB --help, VERB -h, help VERB, VERB ARGS --help
main_c = open(os.path.join(src, "cli", "main.c")).read()
table = main_c[main_c.index("verbs[] = {"):]
table = table[:table.index("};")]
verbs = re.findall(r'\{"([a-z]+)", cmd_', table)
check(len(verbs) >= 11 and "convert" in verbs and "help" in verbs, f"the verb table of cli/main.c: {verbs}")
for v in verbs:
    rc, so, se = run(v, "--help")
    check(rc == 0 and so.startswith(f"usage: magfold {v}") and se == "", f"{v} --help: exit {rc}, {so[:60]!r} {se!r}")
    rc2, so2, se2 = run(v, "-h")
    check(rc2 == 0 and so2 == so, f"{v} -h = {v} --help (exit {rc2}, {se2!r})")
    rc3, so3, se3 = run("help", v)
    check(rc3 == 0 and so3 == so, f"help {v} = {v} --help (exit {rc3}, {se3!r})")
    rc4, so4, se4 = run(v, pat, "--help")
    check(rc4 == 0 and so4 == so, f"{v} PATTERN --help = {v} --help (exit {rc4}, {se4!r})")
rc, so, se = run("help")
check(rc == 0 and all(re.search(rf"^  {v}\b", so, re.M) for v in verbs), f"help lists every verb: {so!r}")
rc, so, se = run("help", "frobnicate")
check(rc == 1 and se == "magfold: help frobnicate: no such topic; the topics are the verbs and effects (magfold help --help)\n",
      f"help of an unknown topic: exit {rc}, {se!r}")

# 2. help effects: every catalog entry of pattern/effect_catalog.c, with location, parameters,
#    units, neutral value, bounds and engines
cat = open(os.path.join(src, "pattern", "effect_catalog.c")).read()
names = re.findall(r'^\s*\[MF_EFFECT_[A-Z_]+\] = \{MF_EFFECT_[A-Z_]+, "([a-z-]+)", MF_LOC_', cat, re.M)
check(len(names) >= 9, f"catalog names parsed from pattern/effect_catalog.c: {names}")
rc, so, se = run("help", "effects")
check(rc == 0 and se == "", f"help effects: exit {rc}, {se!r}")
blocks = {}
for b in so.split("\n\n")[1:]:
    head = b.split("\n", 1)[0]
    blocks[head.split()[0]] = b
check(sorted(blocks) == sorted(names), f"help effects lists every catalog effect: {sorted(blocks)} vs {sorted(names)}")
want = {
    "gravity": ("none", [("g", "m/s^2", "0", "[0, 100]"), ("angle", "deg", "0", "[-360, 360]")], "mek, fe, fe --method mss, fe --dim 3"),
    "crease-stiffness": ("crease", [("factor", "-", "1", "[0.001, 100]")], "mek, fe, fe --method mss, fe --dim 3, fe (a sheet), sheet"),
    "patch-magnetization": ("patch", [("factor", "-", "1", "[0, 10]")], "mek, fe, fe --dim 3, fe (a sheet), sheet"),
    "self-field": ("none", [("factor", "-", "0", "[0, 10]")], "fe --method mss, fe --dim 3"),
    "particle-rotation": ("none", [("kappa", "Pa", "inf", "[1, 1e+09]")], "mek"),
    "hinge-stiffening": ("none", [("beta", "1/rad^2", "0", "[0, 100]")], "mek"),
}
for name, (loc, params, engines) in want.items():
    b = blocks.get(name, "")
    check(f"(location: {loc}" in b, f"{name}: location {loc}: {b!r}")
    for p, unit, neutral, bounds in params:
        check(re.search(rf"^  {re.escape(p)}\s+{re.escape(unit)}\s+{re.escape(neutral)}\s+{re.escape(bounds)}\s", b, re.M),
              f"{name}: parameter {p} [{unit}] neutral {neutral} bounds {bounds}: {b!r}")
    check(f"  engines: {engines}\n" in b + "\n", f"{name}: engines {engines}: {b!r}")

# 3. every help topic a message points to exists
topics = set()
for d in ("cli", "engine", "io", "pattern", "core"):
    for root, _, files in os.walk(os.path.join(src, d)):
        for f in files:
            if f.endswith((".c", ".h", ".cpp")):
                text = open(os.path.join(root, f), errors="replace").read()
                topics |= {("help", t) for t in re.findall(r"magfold help ([a-z]+)", text)}
                topics |= {(t, "--help") for t in re.findall(r"magfold ([a-z]+) --help", text)}
check(("help", "effects") in topics, f"the messages name help effects: {topics}")
for t in sorted(topics):
    rc, so, se = run(*t)
    check(rc == 0 and so and not se, f"the help topic 'magfold {' '.join(t)}' named in a message exists (exit {rc}, {se!r})")

# 4. usage errors point to the verb's help
rc, so, se = run("simulate", pat, "--frobnicate")
check(rc == 1 and se == "magfold: simulate: unknown option --frobnicate (magfold simulate --help)\n", f"unknown option: {rc} {se!r}")

# 5. --field FROM:TO:STEP: the one parser, a message for each mistake; descending sweeps are valid
for verb in ("simulate", "synth"):
    extra = ["-o", os.path.join(work, "s.csv")] if verb == "synth" else []
    for spec, msg in [
        ("30:0:2", "FROM > TO with a positive STEP never reaches TO; a descending sweep has STEP < 0 (30:0:-2)"),
        ("0:30:-2", "FROM < TO with a negative STEP never reaches TO; an ascending sweep has STEP > 0 (0:30:2)"),
        ("0:200:0.001", "200001 fields; at most 100000 (a larger STEP)"),
        ("0:60:0", "STEP must be nonzero (> 0 from a lower to a higher field, < 0 down)"),
        ("0:abc:1", "expected FROM:TO:STEP in mT; \"abc\" is not a number"),
        ("0:60", "expected FROM:TO:STEP in mT (three numbers)"),
    ]:
        rc, so, se = run(verb, pat, "--field", spec, *extra)
        exp = f"magfold: --field {spec}: {msg} (magfold {verb} --help)\n"
        check(rc == 1 and se == exp, f"{verb} --field {spec}: exit {rc}, {se!r} (expected {exp!r})")
rc, so, se = run("simulate", hinge, "--field", "80:10:-70")
rows = [l.split() for l in so.splitlines() if re.match(r"\s+\d", l)]
check(rc == 0 and [r[0] for r in rows] == ["80.00", "10.00"], f"a descending sweep 80:10:-70 is valid: {rc} {so!r} {se!r}")

# 6. enumerated values are refused unless allowed, naming the value
rec = write("rec.csv", "B_mT,fold1_deg\n0,0\n10,1\n")
for verb, args in [("fit", [pat, rec, "--param", "E"]), ("diagnose", [pat, rec]), ("synth", [pat, "-o", "x.csv"])]:
    rc, so, se = run(verb, *args, "--plane", "strian")
    check(rc == 1 and se == f"magfold: --plane strian: expected strain or stress (magfold {verb} --help)\n",
          f"{verb} --plane strian refused: {rc} {se!r}")
    rc, so, se = run(verb, *args, "--method", "maxwell")
    check(rc == 1 and se == f"magfold: --method maxwell: expected zeeman or mss (with --engine fe) (magfold {verb} --help)\n",
          f"{verb} --method maxwell refused: {rc} {se!r}")
rc, so, se = run("simulate", pat, "--plane", "strian", "--engine", "fe")
check(rc == 1 and "--plane strian: expected strain or stress" in se, f"simulate --plane strian: {rc} {se!r}")

# 7. convert: usage errors exit 1, bad files exit 2, like every verb
rc, so, se = run("convert")
check(rc == 1 and se == "magfold: convert: needs an input and -o OUT (magfold convert --help)\n", f"convert alone: {rc} {se!r}")
rc, so, se = run("convert", pat, "--frobnicate")
check(rc == 1 and se == "magfold: convert: unknown option \"--frobnicate\" (magfold convert --help)\n", f"convert option: {rc} {se!r}")
rc, so, se = run("convert", pat, "-o")
check(rc == 1 and "-o needs a file name" in se, f"convert -o without a name: {rc} {se!r}")
rc, so, se = run("convert", pat, "-o", "x.txt")
check(rc == 1 and "-o x.txt: unknown extension \".txt\"" in se, f"convert to .txt: {rc} {se!r}")
rc, so, se = run("convert", os.path.join(work, "missing.svg"), "-o", "x.xml")
check(rc == 2 and "missing.svg" in se, f"convert of a missing file: exit 2 ({rc}, {se!r})")
rc, so, se = run("convert", pat, "-o", "x.fold")
check(rc == 2 and "is a strip pattern; only sheets convert to FOLD or SVG" in se, f"convert of a strip to FOLD: exit 2 ({rc}, {se!r})")
bad = write("bad.svg", "<svg xmlns='http://www.w3.org/2000/svg'><line x1='0' y1='0' x2='1'")
rc, so, se = run("convert", bad, "-o", "x.xml")
check(rc == 2, f"convert of a broken SVG: exit 2 ({rc}, {se!r})")

sys.exit(T.done())
