#!/usr/bin/env python3
"""diagnose tells the truth (docs/diagnosis.md): recordings that no single catalog effect
explains must not be reported as one confident cause.

Cases (each synthesised here with `magfold synth`, diagnosed with `magfold diagnose`):
  two      two concealed effects on a 3- and a 4-crease accordion: both must be named, with
           their locations, and the joint model must fit at the noise (rms <= 1.5 x noise)
  fe-made  recordings made by the FE (energy method) diagnosed with the MEK: no sample defect
           may be claimed (verdict none, or unexplained, or the model-form flag up), and where
           the MEK misses beyond the noise the model-form flag must be up
  field    the accordion with its true field 10 deg off the stated direction (no catalog effect
           models that): verdict unexplained, with a closest partial explanation; the recording
           is MEK-made, so the model-form flag must stay down
  mesh     an FE-made recording of the single hinge diagnosed with the FE on a coarse mesh
           (--dof-density 0.5): the improvement of any effect is below the mesh's
           discretisation error, so the verdict is unexplained with the advice to refine
Every report is also checked against the JSON contract of the verdict (docs/diagnosis.md).

usage: honest.py MAGFOLD SOURCE_DIR WORKDIR [--only NAME]
"""
import json
import os
import subprocess
import sys
import time


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r.stdout


def check_contract(rep, where):
    """the verdict's keys and types (docs/diagnosis.md, "The report")"""
    errs = []
    for k, t in (("rms_units", str), ("noise", (int, float)), ("noise_deg", (int, float))):
        if not isinstance(rep.get(k), t):
            errs.append(f"top-level {k} missing or not {t}")
    if rep.get("rms_units") not in ("deg", "mm", "mN", "sd"):
        errs.append(f"rms_units {rep.get('rms_units')!r}")
    if "discretisation_error" not in rep:
        errs.append("discretisation_error missing")
    v = rep.get("verdict", {})
    for k, t in (("effect", str), ("unexplained", bool), ("effects", list), ("where", str), ("advice", str),
                 ("model_form_suspect", bool)):
        if not isinstance(v.get(k), t):
            errs.append(f"verdict.{k} missing or not {t}")
    if "closest" not in v:
        errs.append("verdict.closest missing")

    def effect_ok(e, name):
        for k in ("effect", "location", "parameters", "std_errors"):
            if k not in e:
                errs.append(f"{name}.{k} missing")
        if e.get("location") is not None and not isinstance(e.get("location"), int):
            errs.append(f"{name}.location not int or null")
    for i, e in enumerate(v.get("effects", [])):
        effect_ok(e, f"verdict.effects[{i}]")
    if v.get("closest") is not None:
        effect_ok(v["closest"], "verdict.closest")
        if "rms" not in v["closest"]:
            errs.append("verdict.closest.rms missing")
    if v.get("unexplained") != (v.get("effect") == "unexplained"):
        errs.append("verdict.unexplained disagrees with verdict.effect")
    if v.get("effect") in ("none", "unexplained") and v.get("effects"):
        errs.append("verdict.effects not empty for none/unexplained")
    if v.get("effects") and v["effects"][0]["effect"] != v.get("effect"):
        errs.append("verdict.effect is not the first of verdict.effects")
    if v.get("unexplained") and "the cause is" in v.get("explanation", "").lower():
        errs.append("an unexplained verdict names a cause")
    return [f"{where}: {e}" for e in errs]


def diagnose(magfold, pattern, rec, rep, extra=()):
    t0 = time.time()
    run([magfold, "diagnose", pattern, rec, "--report", rep, "--quiet", *extra])
    with open(rep) as f:
        r = json.load(f)
    return r, time.time() - t0


def named(r):
    return {(e["effect"], e["location"]) for e in r["verdict"]["effects"]}


def case_two(magfold, src, work, fails):
    acc3 = os.path.join(src, "tests/engine/diagnose/data/acc3.xml")
    acc4 = os.path.join(src, "patterns/accordion4.xml")
    truth = {("crease-stiffness", 1), ("hinge-stiffening", None)}
    for name, pat in (("acc3", acc3), ("acc4", acc4)):
        rec = os.path.join(work, f"two-{name}.csv")
        run([magfold, "synth", pat, "--effect", "crease-stiffness:1=2", "--effect", "hinge-stiffening=2", "--noise", "0.4",
             "-o", rec, "-q"])
        r, dt = diagnose(magfold, pat, rec, os.path.join(work, f"two-{name}.json"))
        fails += check_contract(r, f"two/{name}")
        v = r["verdict"]
        print(f"two/{name}: verdict {v['effect']}, effects {sorted(named(r), key=str)}, rms {r['baseline']['rms']:.3g} -> "
              f"{v['rms_after']:.3g} {r['rms_units']} (noise {r['noise']:.3g}), {dt:.1f} s")
        if named(r) != truth:
            fails.append(f"two/{name}: named {sorted(named(r), key=str)}, concealed {sorted(truth, key=str)}")
        if named(r) and v["rms_after"] > 1.5 * r["noise"]:
            fails.append(f"two/{name}: effects named while the rms stays {v['rms_after']:.3g} > 1.5 x noise")


def case_fe_made(magfold, src, work, fails):
    # accordion2 with two more noise draws: there the MEK with a crease-stiffness effect fits
    # to 1.5 x the noise, and before the FE refit check two draws in six named that effect
    pats = [(os.path.join(src, "patterns/accordion4.xml"), 1), (os.path.join(src, "patterns/zigzag6.xml"), 1),
            (os.path.join(src, "patterns/accordion2.xml"), 1), (os.path.join(src, "tests/engine/diagnose/data/acc3.xml"), 1),
            (os.path.join(src, "patterns/accordion2.xml"), 2), (os.path.join(src, "patterns/accordion2.xml"), 4)]
    for pat, seed in pats:
        name = os.path.basename(pat)[:-4] + (f"-seed{seed}" if seed != 1 else "")
        rec = os.path.join(work, f"fe-{name}.csv")
        run([magfold, "synth", pat, "--engine", "fe", "--noise", "0.1", "--seed", str(seed), "-o", rec, "-q"])
        r, dt = diagnose(magfold, pat, rec, os.path.join(work, f"fe-{name}.json"))
        fails += check_contract(r, f"fe-made/{name}")
        v = r["verdict"]
        miss = r["baseline"]["rms"] > 1.5 * r["noise"]
        print(f"fe-made/{name}: verdict {v['effect']}, model_form_suspect {v['model_form_suspect']}, baseline rms "
              f"{r['baseline']['rms']:.3g} (noise {r['noise']:.3g}), MEK-FE gap {r['best_model']['model_form_gap']}, "
              f"{dt:.1f} s")
        if v["effects"] and not v["model_form_suspect"]:
            fails.append(f"fe-made/{name}: a sample defect claimed ({v['effect']}) for an FE-made recording")
        if miss and not v["model_form_suspect"]:
            fails.append(f"fe-made/{name}: the MEK misses (rms {r['baseline']['rms']:.3g}) and the model-form flag is down")
        if v["model_form_suspect"] and "--engine fe" not in v["explanation"] + v["advice"]:
            fails.append(f"fe-made/{name}: model-form flag up without the advice to rerun with --engine fe")


def case_field(magfold, src, work, fails):
    acc4 = os.path.join(src, "patterns/accordion4.xml")
    with open(acc4) as f:
        text = f.read()
    tilted = text.replace('<field direction="0 1"', '<field direction="0.173648 0.984808"')   # 10 deg
    if tilted == text:
        fails.append("field: could not tilt the field of accordion4.xml")
        return
    tp = os.path.join(work, "acc4-tilted.xml")
    with open(tp, "w") as f:
        f.write(tilted)
    rec = os.path.join(work, "field.csv")
    run([magfold, "synth", tp, "--noise", "0.4", "-o", rec, "-q"])
    r, dt = diagnose(magfold, acc4, rec, os.path.join(work, "field.json"))
    fails += check_contract(r, "field")
    v = r["verdict"]
    print(f"field: verdict {v['effect']}, closest {v['closest'] and v['closest']['effect']} (rms "
          f"{v['closest'] and v['closest']['rms']:.3g}), baseline rms {r['baseline']['rms']:.3g} (noise {r['noise']:.3g}), "
          f"model_form_suspect {v['model_form_suspect']}, where: {v['where']}, {dt:.1f} s")
    if not v["unexplained"]:
        fails.append(f"field: a field 10 deg off reported as {v['effect']}")
    if v["closest"] is None:
        fails.append("field: no closest partial explanation")
    if v["model_form_suspect"]:
        fails.append("field: a MEK-made recording blamed on the MEK's idealisation")


def case_mesh(magfold, src, work, fails):
    pat = os.path.join(src, "patterns/single-hinge.xml")
    rec = os.path.join(work, "mesh.csv")
    run([magfold, "synth", pat, "--engine", "fe", "--noise", "0.05", "-o", rec, "-q"])
    r, dt = diagnose(magfold, pat, rec, os.path.join(work, "mesh.json"),
                     ("--engine", "fe", "--dof-density", "0.5", "--try", "gravity,crease-stiffness"))
    fails += check_contract(r, "mesh")
    v = r["verdict"]
    de = r["discretisation_error"]
    best = min((c for c in r["candidates"] if c["rms"] is not None), key=lambda c: c["bic"])
    print(f"mesh: verdict {v['effect']}, discretisation error {de} {r['rms_units']}, best candidate {best['effect']} "
          f"(rms {r['baseline']['rms']:.3g} -> {best['rms']:.3g}), advice: {v['advice']}, {dt:.1f} s")
    if de is None or not de > 0:
        fails.append("mesh: no discretisation error reported for --engine fe")
    if v["effects"]:
        fails.append(f"mesh: {v['effect']} named on a mesh whose discretisation error ({de}) exceeds its improvement")
    if "--dof-density" not in v["advice"]:
        fails.append("mesh: no advice to refine the mesh")


CASES = {"two": case_two, "fe-made": case_fe_made, "field": case_field, "mesh": case_mesh}


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    magfold, src, work = sys.argv[1:4]
    only = sys.argv[sys.argv.index("--only") + 1] if "--only" in sys.argv else None
    os.makedirs(work, exist_ok=True)
    fails = []
    for name, fn in CASES.items():
        if only and name != only:
            continue
        fn(magfold, src, work, fails)
    for f in fails:
        print("FAIL", f)
    print("honest diagnosis:", "PASSED" if not fails else f"{len(fails)} failures")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
