#!/usr/bin/env python3
"""mss.diagnose: `diagnose --engine fe --method mss` tells a
recording that needs the magnets' own field (self-field) from one that needs gravity.

Two recordings of the four-segment accordion are synthesized by the Maxwell-stress FE at a
coarse mesh (0.5 nodes/mm^2, the same mesh as the diagnosis: the test is of the diagnosis,
not of the mesh convergence of the self-field, docs/mss.md), folds and tip, noise 0.05 deg and
0.02 mm (an optical tracker's resolution on a 120 mm structure):
  A  the full Maxwell stress (self-field factor 1), no extra gravity;
  B  the energy method's physics (self-field 0) plus a gravity effect of 0.5 m/s^2 at 90 deg.
Both are diagnosed against the pattern as written (baseline: self-field 0, E fitted) with the
candidates self-field and gravity. Expected: A -> self-field with its factor within 4 sigma of
1 and gravity clearly worse; B -> gravity with the magnitude within 4 sigma of 0.5 m/s^2 (the
pattern's own gravity stays; the effect adds a second vector) and self-field rejected.
diagnose's mesh guard compares the baseline with a mesh 2x finer; where the improvement is
below that discretisation error the verdict is unexplained with the expected effect as the
closest explanation and the advice to refine, which this test accepts (measured on A: 0.035
deg of improvement against 1.22 deg of discretisation error).
The recordings' noise is stated (--noise 0.05, the synthesized noise): the self-field's effect
left after E is refitted is small here (baseline rms 0.080 deg on A), below the noise diagnose
estimates from these 42 rows (0.20 deg, 4 times the true 0.05: the estimator's known bias), which
would read A as "none"; with the noise known, A's verdict is the guarded self-field.

    argv: MAGFOLD SOURCE_DIR WORKDIR
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "common"))
import clitest  # noqa: E402

t = clitest.Harness(sys.argv)
P = os.path.join(t.src, "patterns", "accordion4.xml")
FE = ["--engine", "fe", "--method", "mss", "--dof-density", "0.5"]
SYN = ["--field", "0:200:40", "--noise", "0.05", "--noise-mm", "0.02", "--columns", "all", "-q"]

code, out, err = t.run("synth", P, *FE, *SYN, "--effect", "self-field=1", "-o", "rec_self.csv")
t.check(code == 0, "synth with self-field=1 exits 0: " + err)
code, out, err = t.run("synth", P, *FE, *SYN, "--effect", "self-field=0", "--effect", "gravity=0.5,90", "-o", "rec_grav.csv")
t.check(code == 0, "synth with gravity=0.5,90 exits 0: " + err)


def diagnose(rec, report):
    code, out, err = t.run("diagnose", P, rec, *FE, "--try", "self-field,gravity", "--noise", "0.05", "--report", report,
                           "-q")
    t.check(code == 0, f"diagnose {rec} exits 0: {err}")
    print(out)
    try:
        with open(os.path.join(t.work, report)) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        t.check(False, f"report {report}: {e}")
        return None


def cand(rep, name):
    for c in rep["candidates"]:
        if c["effect"] == name:
            return c
    return None


def named_or_mesh_guarded(rep, name, what):
    """the verdict names `name`, or (the mesh guard of docs/diagnosis.md: the recordings are made
    on this same coarse mesh, whose discretisation error the guard cannot tell from physics)
    it is unexplained with `name` as the closest explanation and the advice to refine"""
    v = rep["verdict"]
    if v["effect"] == name:
        return True
    guarded = (v["unexplained"] and v["closest"] and v["closest"]["effect"] == name and "--dof-density" in v["advice"]
               and rep.get("discretisation_error") is not None)
    t.check(guarded, f"{what}: verdict {v['effect']} (expected {name}, or unexplained by the mesh guard with "
            f"{name} closest)")
    if guarded:
        print(f"{what}: mesh guard: discretisation error {rep['discretisation_error']:.3g}, advice: {v['advice']}")
    return guarded


a = diagnose("rec_self.csv", "self.json")
if a:
    t.check(a["engine"] == "fe" and a.get("method") == "mss", "report names the engine and method")
    v = a["verdict"]
    ok = named_or_mesh_guarded(a, "self-field", "recording A")
    sf, gr = cand(a, "self-field"), cand(a, "gravity")
    if sf and ok:
        s, ds = sf["parameters"]["self-field"], sf["sigma"]["self-field"]
        t.check(abs(s - 1.0) < 4 * ds + 0.02, f"recording A: factor {s:.4f} +- {ds:.4f} (true 1)")
    if sf and gr:
        # a clear margin between the two explanations, not a coin toss (measured: dBIC gap 134)
        t.check(gr["bic"] - sf["bic"] > 20, f"recording A: gravity BIC {gr['bic']:.1f} vs self-field {sf['bic']:.1f}")

b = diagnose("rec_grav.csv", "grav.json")
if b:
    v = b["verdict"]
    ok = named_or_mesh_guarded(b, "gravity", "recording B")
    gr, sf = cand(b, "gravity"), cand(b, "self-field")
    if gr and ok:
        g, dg = gr["parameters"]["gravity"], gr["sigma"]["gravity"]
        t.check(abs(g - 0.5) < 4 * dg + 0.01, f"recording B: gravity {g:.3f} +- {dg:.3f} m/s^2 (true 0.5)")
    if sf:
        t.check(sf["rejected"] or sf["bic"] - gr["bic"] > 20,
                f"recording B: self-field not a rival (BIC {sf['bic']:.1f} vs gravity {gr['bic']:.1f})")

# an effect the engine lacks, asked for by name: a clear error, exit 2
code, out, err = t.run("diagnose", P, "rec_self.csv", "--engine", "fe", "--try", "self-field", "-q")
t.check(code == 2 and "needs --engine fe --method mss" in err, f"self-field without mss: exit {code}, {err.strip()}")
code, out, err = t.run("diagnose", P, "rec_self.csv", "--try", "no-such-effect", "-q")
t.check(code == 2 and "no-such-effect" in err, f"unknown effect in --try: exit {code}, {err.strip()}")
sys.exit(t.done())
