#!/usr/bin/env python3
"""mss.diagnose_default: a recording made by the Maxwell-stress FE at the *default* mesh,
diagnosed on a coarse one, gets an honest verdict.

issue 15's case: the README's self-field example named `self-field` only when the recording
was synthesized on the diagnosis's own coarse mesh (0.5 nodes/mm^2); synthesized at the
default density it named `gravity` (rms 0.40 deg against 0.065) with the self-field factor on
its bound -- the coarse mesh's discretisation error reported as a sample's physics. Here the
four-segment accordion is synthesized by the full MSS (self-field 1) at the default mesh, folds
and tip, noise 0.05 deg / 0.02 mm (stated to diagnose), and diagnosed with --engine fe --method
mss --dof-density 0.5 --try self-field,gravity. Expected: no effect named as a cause: the
verdict is unexplained (the best model misses the noise, or the mesh guard refuses an effect
within the discretisation error), `gravity` is not the closest explanation, the
discretisation error is reported and the text names no cause. Measured (2026-12-23): unexplained,
closest self-field (factor 3.7 +- 0.56, rms 0.245 deg against 0.05; chi2 1010 > 67; runs z
-4.1), discretisation error 1.19 deg; 106 s CPU.

    argv: MAGFOLD SOURCE_DIR WORKDIR
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "common"))
import clitest  # noqa: E402

t = clitest.Harness(sys.argv)
P = os.path.join(t.src, "patterns", "accordion4.xml")
MSS = ["--engine", "fe", "--method", "mss"]
code, out, err = t.run("synth", P, *MSS, "--field", "0:200:40", "--noise", "0.05", "--noise-mm", "0.02",
                       "--columns", "all", "--effect", "self-field=1", "-q", "-o", "rec_default.csv")
t.check(code == 0, "synth at the default mesh exits 0: " + err)
code, out, err = t.run("diagnose", P, "rec_default.csv", *MSS, "--dof-density", "0.5", "--try", "self-field,gravity",
                       "--noise", "0.05", "--report", "default.json", "-q")
t.check(code == 0, f"diagnose exits 0: {err}")
print(out)
try:
    with open(os.path.join(t.work, "default.json")) as f:
        rep = json.load(f)
except (OSError, ValueError) as e:
    t.check(False, f"report: {e}")
    sys.exit(t.done())
v = rep["verdict"]
t.check(v["effect"] == "unexplained" and v["unexplained"] and not v["effects"],
        f"verdict unexplained, no effect named as a cause (got {v['effect']}, effects {v['effects']})")
t.check(not (v.get("closest") and v["closest"]["effect"] == "gravity"),
        f"gravity is not the closest explanation (closest {v.get('closest')})")
t.check(rep.get("discretisation_error") is not None and rep["discretisation_error"] > 0,
        f"the discretisation error is reported ({rep.get('discretisation_error')})")
t.check("the cause is" not in v["explanation"].lower() and v["explanation"].startswith("unexplained"),
        f"the text names no cause: {v['explanation'][:200]}")
sys.exit(t.done())
