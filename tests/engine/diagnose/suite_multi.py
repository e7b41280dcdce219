#!/usr/bin/env python3
"""Diagnosis on harder concealed data: several effects at once, physics outside the catalog,
controls (docs/diagnosis.md, "The multi-effect suite"; the single-effect suite is suite.py).

All cases are drawn from one fixed seed (20261223, chosen before any result was seen) with
suite.py's strip geometry (3-6 creases, alternating polarities, 11 fields from 0 up to a
maximum set by the strip's stiffness-to-moment ratio) and noise 0.3-1 deg. `magfold diagnose`
always gets the plain pattern (no effect, the stated field direction, the stated geometry).

Classes
  two    two distinct catalog effects drawn at random, each with suite.py's random location
         and magnitude, synthesized together (`magfold synth --effect A --effect B`);
  three  three distinct catalog effects, likewise;
  ooc    out of the catalog, synthesized from a modified copy of the pattern:
         field-direction  the field turned by 5-20 deg from the stated direction;
         drift            the remanence drifts between the up sweep (M) and the down sweep
                          that follows it (M(1-d), d 5-20 %), the rows in time order;
         clamp            the clamp rotates elastically: an extra soft crease at the clamp
                          followed by a 1 mm non-magnetic holder (the first crease keeps its
                          stiffness), the recorded fold 1 measured from the rigid clamp;
         patch-offset     one patch sits 1-3 mm from its stated place (raised, when it does
                          not matter, up to the room its creases leave);
  control no effect.

Every effect must matter: each effect alone must move the baseline rms (`magfold fit
--param E`) to >= 3x the noise, otherwise its magnitude is raised by 1.6 (up to 6 times,
suite.py's rule); the combination must too. An out-of-catalog deviation is raised the same
way within its range. A case that still does not matter is redrawn (up to 3 geometries).

Two of the out-of-catalog kinds have an exact catalog equivalent on fold recordings in a
uniform field without gravity (every load is a pure torque, so the bending moment between
two patches does not depend on where they sit): an elastic clamp acts on the fold angles
exactly like crease-stiffness:1 with factor 1/(1 + k1/k_clamp), and a patch moved by d acts
exactly like crease-stiffness at the creases on either side with factors w/(w +- d) (checked
with `magfold synth`: the fold angles agree to 1e-9 deg for the moved patch, to 0.01 deg for
the clamp with its 1 mm holder). For those, naming exactly that equivalent with the rms at
the noise (<= 2x) is a correct answer, not a false cause.

Per class: "all" (every concealed effect named, with its location, nothing else), "subset"
(some named, nothing wrong), "unexplained" (verdict unexplained), "tentative" (out of the
catalog: effects named with verdict.tentative, i.e. said in the verdict not to be confirmed by
the data), "none" (nothing found), "wrong" (an effect or location named that was not concealed).

Goals (issue 15): two-effect cases "all" in >= 80 %; no wrong effect claimed with rms > 2x
noise (two and three effects; a tentative claim counts as a claim); out-of-catalog never a
confident single cause (verdict unexplained, tentative or the model form flagged, or the exact
equivalent above); controls: no false
alarm (verdict none, nothing flagged). The exit status is non-zero when a goal is missed.

The report is read in the verdict.effects form (verdict.unexplained, verdict.closest,
verdict.model_form_suspect, top-level noise) and, for older reports, in the single-effect
form (verdict.effect, verdict.location, verdict.rms_after, noise_deg).

Like suite.py, diagnose estimates the noise itself; --known-noise passes the true noise
(`diagnose --noise`) instead, to tell the noise estimate's share in the misses. "rms > 2x
noise" always compares with the true noise of the synthesis.

usage: suite_multi.py MAGFOLD WORKDIR [--two N] [--three N] [--ooc N] [--controls N]
                      [--seed S] [--table FILE] [--known-noise]
"""
import json
import math
import os
import random
import re
import subprocess
import sys
import time

sys.dont_write_bytecode = True          # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import suite  # noqa: E402  (geometry, effect draws and strengthening shared with suite.py)

EFFECTS = suite.EFFECTS
OOC_KINDS = ["field-direction", "drift", "clamp", "patch-offset"]
SEED = 20261223


# ---- patterns ----

def write_pattern(g, path, direction=(0.0, 1.0), patches=None, remanence=None, effects=()):
    """suite.py's strip, optionally with another field direction, other patches
    (at, length, thickness, magnetization), another remanence and <effects>"""
    pts = g["patches"] if patches is None else patches
    M = g["M"] if remanence is None else remanence
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             '<pattern version="1" name="suite strip" units="mm">',
             f'  <material id="sub" model="neo-hookean" E="{g["E"]:.6g}" nu="0.49" density="1050"/>',
             f'  <material id="mae" model="neo-hookean" E="1.5e6" nu="0.49" density="2400" remanence="{M:.6g}"/>',
             f'  <strip length="{g["length"]:.6g}" thickness="{g["h"]:.6g}" width="{g["w"]:.6g}" material="sub">',
             '    <clamp at="start"/>']
    for (at, lp, hp, md) in pts:
        lines.append(f'    <patch at="{at:.6g}" length="{lp:.6g}" thickness="{hp:.6g}" face="top" material="mae" magnetization="{md}"/>')
    lines.append('  </strip>')
    if effects:
        lines.append('  <effects>')
        for name, value in effects:
            lines.append(f'    <effect name="{name}" value="{value:.6g}"/>')
        lines.append('  </effects>')
    lines += [f'  <field direction="{direction[0]:.6g} {direction[1]:.6g}" sweep="0 {g["bmax"]:.6g} {g["bmax"] / 10:.6g}"/>',
              '</pattern>', '']
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, path)


def read_csv(path):
    with open(path) as f:
        lines = [l.strip() for l in f if l.strip() and not l.startswith("#")]
    return lines[0].split(","), [[float(x) for x in l.split(",")] for l in lines[1:]]


def write_csv(path, header, rows):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(f"{x:.10g}" for x in r) + "\n")
    os.replace(tmp, path)


def add_noise(rows, noise, rng):
    """Gaussian noise on every column but B_mT (the first)"""
    return [[r[0]] + [x + rng.gauss(0.0, noise) for x in r[1:]] for r in rows]


# ---- running magfold ----

run = suite.run


def synth(magfold, pat, rec, noise, seed, effects=()):
    cmd = [magfold, "synth", pat, "--noise", f"{noise:.4g}", "--seed", str(seed), "-o", rec, "--quiet"]
    for e in effects:
        cmd += ["--effect", e]
    run(cmd)


def baseline_rms(magfold, pat, rec):
    """the rms of the pattern as written with E fitted: diagnose's baseline, cheaply"""
    out = run([magfold, "fit", pat, rec, "--param", "E", "--quiet"])
    m = re.search(r"rms\s+\S+\s+->\s+(\S+)", out)
    if not m:
        raise RuntimeError(f"fit printed no rms: {out}")
    return float(m.group(1))


def diagnose(magfold, pat, rec, rep, noise=None):
    """the report and the CPU seconds the diagnosis took; noise: tell diagnose the noise"""
    t0 = os.times()
    cmd = [magfold, "diagnose", pat, rec, "--report", rep, "--quiet"]
    if noise is not None:
        cmd += ["--noise", f"{noise:.6g}"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    t1 = os.times()
    if p.returncode != 0:
        raise RuntimeError(f"diagnose {rec} -> exit {p.returncode}: {p.stderr.strip()}")
    with open(rep) as f:
        return json.load(f), (t1.children_user - t0.children_user) + (t1.children_system - t0.children_system)


# ---- reading a report (new verdict.effects form, older single-effect form) ----

def read_verdict(r):
    v = r["verdict"]
    unexplained = bool(v.get("unexplained", v.get("effect") == "unexplained"))
    if "effects" in v and isinstance(v["effects"], list):
        named = [(e["effect"], e.get("location")) for e in v["effects"]]
    elif v.get("effect") in (None, "none", "unexplained"):
        named = []
    else:
        named = [(v["effect"], v.get("location"))]
    if unexplained:
        named = []
    closest = v.get("closest")
    if "rms_after" in v and v["rms_after"] is not None:
        rms = v["rms_after"]
    elif unexplained and closest and closest.get("rms") is not None:
        rms = closest["rms"]
    elif v.get("rms") is not None:
        rms = v["rms"]
    else:
        rms = r["baseline"]["rms"]
    noise = r.get("noise", r.get("noise_deg"))
    return dict(named=named, unexplained=unexplained, flagged=bool(v.get("model_form_suspect", False)),
                tentative=bool(v.get("tentative", False)) and bool(named),
                rms=rms, noise=noise, base_rms=r["baseline"]["rms"],
                closest=closest_label(closest))


def closest_label(closest):
    """the closest partial explanation of an unexplained verdict: one effect or several"""
    if not closest:
        return None
    if isinstance(closest.get("effects"), list) and closest["effects"]:
        return label([(e["effect"], e.get("location")) for e in closest["effects"]])
    return label([(closest["effect"], closest.get("location"))]) if closest.get("effect") else None


def label(named):
    return "+".join(f"{e}:{l}" if l else e for e, l in named) or "none"


# ---- the cases ----

def strengthen_to_matter(magfold, g, pat, rec, noise, seed, arg, name):
    """raise one effect until, alone, the baseline misses by >= 3x noise (<= 6 times); a
    magnitude the strip does not survive (no equilibrium) stops the raising at the last one"""
    synth(magfold, pat, rec, noise, seed, [arg])
    rms = baseline_rms(magfold, pat, rec)
    for _ in range(6):
        if rms >= 3.0 * noise:
            return arg, True
        new = suite.strengthen(arg, name)
        try:
            synth(magfold, pat, rec, noise, seed, [new])
        except RuntimeError:
            return arg, False
        arg, rms = new, baseline_rms(magfold, pat, rec)
    return arg, rms >= 3.0 * noise


def try_multi(magfold, g, pat, rec, noise, seed, names, draws):
    """the strengthened arguments and whether every effect matters; softens the field when
    the strip snaps (suite.py's rule); None when no field range works"""
    for attempt in range(7):
        write_pattern(g, pat)
        try:
            args, matters = [], True
            for nm, (arg, _) in zip(names, draws):
                a, ok = strengthen_to_matter(magfold, g, pat, rec, noise, seed, arg, nm)
                args.append(a)
                matters = matters and ok
            synth(magfold, pat, rec, noise, seed, args)
            return args, matters and baseline_rms(magfold, pat, rec) >= 3.0 * noise
        except RuntimeError:
            g["bmax"] *= 0.7
    return None


def multi_case(magfold, work, idx, rng, names):
    """several catalog effects at once, each of which matters alone, and together; up to 3
    geometries for one that matters, more (up to 10) while the strip cannot carry the effects"""
    stem = os.path.join(work, f"case{idx:02d}")
    pat, rec = stem + ".xml", stem + ".csv"
    best = None
    for k in range(10):
        g = suite.geometry(rng)
        noise = rng.uniform(0.3, 1.0)
        draws = [suite.draw_effect(rng, nm, g) for nm in names]
        seed = rng.randint(1, 10 ** 6)
        got = try_multi(magfold, g, pat, rec, noise, seed, names, draws)
        if got is None:
            continue
        best = (g, noise, draws, got[0], got[1])
        if got[1] or k >= 2:
            break
    if best is None:
        raise RuntimeError(f"case {idx}: no strip carries {names}")
    g, noise, draws, args, matters = best
    truth = [(nm, loc) for nm, (_, loc) in zip(names, draws)]
    return dict(g=g, noise=noise, pat=pat, rec=rec, truth=truth, desc=" ".join(args), matters=matters,
                equivalent=None)


def ooc_synth(magfold, g, kind, mag, pat_syn, rec, noise, seed, nrng):
    """synthesize one out-of-catalog recording with deviation `mag`; returns its description
    and the exact catalog equivalent (a list of (effect, location)) or None"""
    n = g["n"]
    if kind == "field-direction":
        a = math.radians(mag)
        write_pattern(g, pat_syn, direction=(math.sin(a), math.cos(a)))
        synth(magfold, pat_syn, rec, noise, seed)
        return f"field turned {mag:+.1f} deg", None
    if kind == "drift":
        write_pattern(g, pat_syn)
        synth(magfold, pat_syn, rec[:-4] + "-up.csv", 0.0, seed)
        write_pattern(g, pat_syn, remanence=g["M"] * (1.0 - mag))
        synth(magfold, pat_syn, rec[:-4] + "-down.csv", 0.0, seed)
        head, up = read_csv(rec[:-4] + "-up.csv")
        _, down = read_csv(rec[:-4] + "-down.csv")
        rows = up + list(reversed(down))[1:]           # up 0..Bmax at M, then down at M(1-d)
        write_csv(rec, head, add_noise(rows, noise, nrng))
        return f"M drifts -{100 * mag:.0f} % between up and down sweep", None
    if kind == "clamp":
        # extra crease [0, 0.5] at the clamp, a 1 mm holder, the first crease from 1.5 mm on
        w1 = g["patches"][0][0]
        hold = (0.5, 1.0, g["patches"][0][2], "1 0")
        k_factor = 0.5 / (w1 * mag)      # the clamp's stiffness is k1 / mag
        eff = [("patch-magnetization:1", 0.0), ("crease-stiffness:1", k_factor),
               ("crease-stiffness:2", (w1 - 1.5) / w1)]
        write_pattern(g, pat_syn, patches=[hold] + g["patches"], effects=eff)
        synth(magfold, pat_syn, rec[:-4] + "-raw.csv", 0.0, seed)
        head, raw = read_csv(rec[:-4] + "-raw.csv")
        # fold k of the plain pattern is fold k+1 of the copy; fold 1 is measured from the clamp
        rows = [[r[0], r[1] + r[2]] + r[3:] for r in raw]
        write_csv(rec, head[:-1], add_noise(rows, noise, nrng))
        return f"clamp rotates, k_clamp = k1/{mag:.2f}", [("crease-stiffness", 1)]
    if kind == "patch-offset":
        j, d = mag
        pts = list(g["patches"])
        at, lp, hp, md = pts[j - 1]
        pts[j - 1] = (at + d, lp, hp, md)
        write_pattern(g, pat_syn, patches=pts)
        synth(magfold, pat_syn, rec, noise, seed)
        eq = [("crease-stiffness", j)] + ([("crease-stiffness", j + 1)] if j < n else [])
        return f"patch {j} moved {d:+.2f} mm", eq
    raise ValueError(kind)


def offset_room(g, j):
    """how far patch j may move each way keeping 0.5 mm creases and the strip's end"""
    pts = g["patches"]
    at, lp = pts[j - 1][0], pts[j - 1][1]
    before = at - (pts[j - 2][0] + pts[j - 2][1] if j > 1 else 0.0) - 0.5
    after = (pts[j][0] if j < len(pts) else g["length"]) - (at + lp) - 0.5
    return before, after


def draw_ooc(rng, kind, g):
    if kind == "field-direction":
        return rng.choice([-1, 1]) * rng.uniform(5.0, 20.0)
    if kind == "drift":
        return rng.uniform(0.05, 0.20)
    if kind == "clamp":
        return rng.uniform(0.3, 1.0)      # k1 / k_clamp: the clamp turns 30-100 % as much as crease 1
    j = rng.randint(1, g["n"])
    return (j, rng.choice([-1, 1]) * rng.uniform(1.0, 3.0))


def raise_ooc(kind, mag, g):
    """x1.6 within the kind's range; None when it cannot grow"""
    if kind == "field-direction":
        new = math.copysign(min(abs(mag) * 1.6, 20.0), mag)
    elif kind == "drift":
        new = min(mag * 1.6, 0.4)
    elif kind == "clamp":
        new = min(mag * 1.6, 3.0)
    else:
        j, d = mag
        before, after = offset_room(g, j)
        room = after if d > 0 else before
        new = (j, math.copysign(min(abs(d) * 1.6, max(room, 0.0)), d))
        return None if abs(new[1]) <= abs(d) else new
    return None if new == mag else new


def ooc_case(magfold, work, idx, rng, kind):
    stem = os.path.join(work, f"case{idx:02d}")
    pat, rec, pat_syn = stem + ".xml", stem + ".csv", stem + "-synth.xml"
    for _ in range(3):
        g = suite.geometry(rng)
        noise = rng.uniform(0.3, 1.0)
        seed = rng.randint(1, 10 ** 6)
        mag = draw_ooc(rng, kind, g)
        if kind == "patch-offset":       # keep the move inside the room the strip has
            before, after = offset_room(g, mag[0])
            room = after if mag[1] > 0 else before
            mag = (mag[0], math.copysign(min(abs(mag[1]), max(room, 0.0)), mag[1]))
        write_pattern(g, pat)
        matters = False
        while True:
            nrng = random.Random(seed)
            try:
                desc, eq = ooc_synth(magfold, g, kind, mag, pat_syn, rec, noise, seed, nrng)
            except RuntimeError:         # the strip snaps: soften the field (suite.py's rule)
                if g["bmax"] < 5.0:
                    raise
                g["bmax"] *= 0.7
                write_pattern(g, pat)
                continue
            if baseline_rms(magfold, pat, rec) >= 3.0 * noise:
                matters = True
                break
            mag = raise_ooc(kind, mag, g)
            if mag is None:
                break
        if matters:
            break
    return dict(g=g, noise=noise, pat=pat, rec=rec, truth=[], desc=desc, matters=matters, equivalent=eq)


def control_case(magfold, work, idx, rng):
    stem = os.path.join(work, f"case{idx:02d}")
    pat, rec = stem + ".xml", stem + ".csv"
    g = suite.geometry(rng)
    noise = rng.uniform(0.3, 1.0)
    seed = rng.randint(1, 10 ** 6)
    write_pattern(g, pat)
    synth(magfold, pat, rec, noise, seed)
    return dict(g=g, noise=noise, pat=pat, rec=rec, truth=[], desc="-", matters=True, equivalent=None)


# ---- judging ----

def classify(cls, c, v):
    """(category, ok for the class's goal, wrong claimed with rms > 2x noise)"""
    named, truth = set(v["named"]), set(c["truth"])
    loud = v["rms"] > 2.0 * c["noise"]
    if cls == "control":
        if v["unexplained"]:
            return "unexplained", False, False
        cat = "none" if not named else "wrong"
        return cat, cat == "none" and not v["flagged"], False
    if cls == "ooc":
        if v["unexplained"]:
            return "unexplained", True, False
        if not named:
            return "none", v["flagged"], False
        if v["tentative"]:                 # named, and said not to be confirmed by the data
            return "tentative", True, False
        eq = set(c["equivalent"] or [])
        if eq and named <= eq:
            cat = "equivalent" if named == eq else "equivalent subset"
            return cat, v["flagged"] or not loud, False
        return "wrong", v["flagged"], False
    if v["unexplained"]:
        return "unexplained", False, False
    if named - truth:
        return "wrong", False, loud
    if named == truth:
        return "all", True, False
    return ("subset" if named else "none"), False, False


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        print(__doc__)
        return 1
    magfold, work = args[0], args[1]
    n_two, n_three, n_ooc, n_ctl, seed, table, known_noise = 15, 5, 8, 8, SEED, None, False
    i = 2
    while i < len(args):
        if args[i] == "--two": n_two = int(args[i + 1]); i += 2
        elif args[i] == "--three": n_three = int(args[i + 1]); i += 2
        elif args[i] == "--ooc": n_ooc = int(args[i + 1]); i += 2
        elif args[i] == "--controls": n_ctl = int(args[i + 1]); i += 2
        elif args[i] == "--seed": seed = int(args[i + 1]); i += 2
        elif args[i] == "--table": table = args[i + 1]; i += 2
        elif args[i] == "--known-noise": known_noise = True; i += 1
        else: print("unknown argument", args[i]); return 1
    os.makedirs(work, exist_ok=True)
    rng = random.Random(seed)
    plan = ([("two", None)] * n_two + [("three", None)] * n_three +
            [("ooc", OOC_KINDS[k % len(OOC_KINDS)]) for k in range(n_ooc)] + [("control", None)] * n_ctl)
    rng.shuffle(plan)
    rows, t_all = [], time.time()
    for idx, (cls, kind) in enumerate(plan):
        if cls == "two":
            c = multi_case(magfold, work, idx, rng, rng.sample(EFFECTS, 2))
        elif cls == "three":
            c = multi_case(magfold, work, idx, rng, rng.sample(EFFECTS, 3))
        elif cls == "ooc":
            c = ooc_case(magfold, work, idx, rng, kind)
        else:
            c = control_case(magfold, work, idx, rng)
        r, dt = diagnose(magfold, c["pat"], c["rec"], os.path.join(work, f"case{idx:02d}.json"),
                         c["noise"] if known_noise else None)
        v = read_verdict(r)
        cat, ok, bad = classify(cls, c, v)
        row = dict(idx=idx, cls=cls, kind=kind or "", desc=c["desc"], n=c["g"]["n"], noise=c["noise"],
                   bmax=c["g"]["bmax"], truth=label(c["truth"]), got=("unexplained" if v["unexplained"] else label(v["named"])),
                   flagged=v["flagged"], tentative=v["tentative"], closest=v["closest"], base=v["base_rms"], rms=v["rms"], noise_est=v["noise"],
                   cat=cat, ok=ok, bad=bad, matters=c["matters"], dt=dt)
        rows.append(row)
        print(f"case {idx:2d} {cls:7s} {row['desc'][:60]:60s} n={row['n']} noise={row['noise']:.2f} B<={row['bmax']:.0f} "
              f"-> {row['got']}{' [model form flagged]' if row['flagged'] else ''}{' [tentative]' if row['tentative'] else ''} (rms {row['base']:.2f} -> {row['rms']:.2f}) "
              f"{cat}{'' if row['matters'] else ' (below 3x noise)'} {dt:.1f} s", flush=True)
    wall = time.time() - t_all

    def of(cls):
        return [r for r in rows if r["cls"] == cls]
    two, three, ooc, ctl = of("two"), of("three"), of("ooc"), of("control")
    cats = ["all", "subset", "unexplained", "tentative", "none", "wrong", "equivalent", "equivalent subset"]
    summary = []
    for name, rs in (("two effects", two), ("three effects", three), ("out of catalog", ooc), ("controls", ctl)):
        counts = {k: sum(r["cat"] == k for r in rs) for k in cats}
        summary.append((name, len(rs), counts, sum(r["ok"] for r in rs), sum(r["bad"] for r in rs),
                        sum(r["flagged"] for r in rs), sum(r["dt"] for r in rs) / max(len(rs), 1),
                        max([r["dt"] for r in rs] or [0.0])))
    n_all2 = sum(r["cat"] == "all" for r in two)
    rate2 = n_all2 / len(two) if two else 1.0
    n_bad = sum(r["bad"] for r in two + three)
    n_ooc_fail = sum(not r["ok"] for r in ooc)
    n_alarm = sum(not r["ok"] for r in ctl)
    weak = sum(not r["matters"] for r in rows)
    goals = [("two-effect cases all named >= 80 %", rate2 >= 0.8, f"{n_all2}/{len(two)} ({100 * rate2:.0f} %)"),
             ("no wrong effect claimed with rms > 2x noise", n_bad == 0, f"{n_bad}"),
             ("out-of-catalog never a confident single cause", n_ooc_fail == 0, f"{n_ooc_fail} of {len(ooc)} failed"),
             ("controls: no false alarm", n_alarm == 0, f"{n_alarm} of {len(ctl)}")]
    print(f"\n{len(rows)} cases in {wall:.0f} s wall ({sum(r['dt'] for r in rows):.0f} s CPU in diagnose); "
          f"{weak} stayed below 3x noise")
    for name, n, counts, nok, nbad, nflag, tmean, tmax in summary:
        print(f"{name:15s} {n:2d}: " + ", ".join(f"{k} {v}" for k, v in counts.items() if v) +
              f"; model form flagged {nflag}; diagnose {tmean:.1f} s mean, {tmax:.1f} s max")
    for g, ok, what in goals:
        print(f"  {'met ' if ok else 'MISS'} {g}: {what}")
    if table:
        with open(table + ".tmp", "w") as f:
            f.write("| class | cases | all named | subset | unexplained | tentative | none | wrong (rms > 2x noise) | exact equivalent | model form flagged | right (class rule) | diagnose CPU s (mean / max) |\n")
            f.write("|---|---|---|---|---|---|---|---|---|---|---|---|\n")
            for name, n, c, nok, nbad, nflag, tmean, tmax in summary:
                f.write(f"| {name} | {n} | {c['all']} | {c['subset']} | {c['unexplained']} | {c['tentative']} | {c['none']} | "
                        f"{c['wrong']} ({nbad}) | {c['equivalent'] + c['equivalent subset']} | {nflag} | {nok}/{n} | {tmean:.1f} / {tmax:.1f} |\n")
            f.write("\n| case | class | concealed (synth) | creases | noise (deg) | B max (mT) | baseline rms | verdict | rms after | result | CPU s |\n")
            f.write("|---|---|---|---|---|---|---|---|---|---|---|\n")
            for r in rows:
                v = r["got"] + (" (model form flagged)" if r["flagged"] else "") + (" (tentative)" if r["tentative"] else "")
                if r["got"] == "unexplained" and r["closest"]:
                    v += f", closest {r['closest']}"
                res = r["cat"] + ("" if r["ok"] or r["cls"] in ("two", "three") else " **fails goal**")
                if r["bad"]:
                    res = "**wrong, rms > 2x noise**"
                if not r["matters"]:
                    res += " (below 3x noise)"
                truth = f"`{r['desc']}`" if r["cls"] != "ooc" else f"{r['kind']}: {r['desc']}"
                f.write(f"| {r['idx']} | {r['cls']} | {truth} | {r['n']} | {r['noise']:.2f} | {r['bmax']:.0f} | "
                        f"{r['base']:.2f} | {v} | {r['rms']:.2f} | {res} | {r['dt']:.1f} |\n")
        os.replace(table + ".tmp", table)
    passed = all(ok for _, ok, _ in goals)
    print("suite_multi " + ("PASSED" if passed else "FAILED"))
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
