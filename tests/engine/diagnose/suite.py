#!/usr/bin/env python3
"""Diagnosis on concealed data (docs/diagnosis.md, docs/physics.md).

Cases are drawn at random from a fixed seed: a strip geometry (3-6 creases, lengths and
spacings, moduli, remanence), a field range, a noise level (0.3-1 deg) and an effect with a
magnitude (and a location for located effects). `magfold synth` writes the recording with the
effect switched on; `magfold diagnose` gets the pattern WITHOUT the effect and must name it
(and its location). Control cases have no effect and must give `none`.

Each effect case must matter: if the baseline's rms is below 3x the noise, the magnitude is
raised (x1.6, up to 6 times) and the case regenerated; the final magnitude is what the table
shows. Passing: >= 90 % of the effect cases named correctly and no false alarm.

usage: suite.py MAGFOLD WORKDIR [--cases N] [--controls N] [--seed S] [--table FILE]
"""
import json
import math
import os
import random
import subprocess
import sys

EFFECTS = ["gravity", "induced-magnetization", "hinge-stiffening", "particle-rotation",
           "field-gradient", "patch-interaction", "crease-stiffness", "patch-magnetization"]


def geometry(rng):
    n = rng.randint(3, 6)
    h = rng.uniform(1.0, 3.0)            # substrate thickness, mm
    w = rng.uniform(8.0, 15.0)           # width, mm
    lp = [rng.uniform(8.0, 20.0) for _ in range(n)]
    lc = [rng.uniform(3.0, 10.0) for _ in range(n)]
    flap = rng.uniform(0.0, 5.0)
    hp = rng.uniform(1.0, 3.0)
    E = rng.uniform(0.3e6, 2.0e6)
    M = rng.uniform(30e3, 80e3)
    x, patches = 0.0, []
    for i in range(n):
        x += lc[i]
        patches.append((x, lp[i], hp, "1 0" if i % 2 == 0 else "-1 0"))
        x += lp[i]
    length = x + flap
    # a field range that folds the strip by tens of degrees: the torque m B against k
    EI = E * w * h ** 3 / 12.0 * 1e-12                 # N m^2
    k = EI / (min(lc) * 1e-3)
    m = M * lp[0] * hp * w * 1e-9
    b_scale = k / m                                    # T per radian, roughly
    bmax = min(max(rng.uniform(0.4, 1.0) * b_scale * 1e3, 20.0), 300.0)   # mT
    return dict(n=n, h=h, w=w, patches=patches, length=length, E=E, M=M, bmax=bmax)


def write_pattern(g, path):
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             '<pattern version="1" name="suite strip" units="mm">',
             f'  <material id="sub" model="neo-hookean" E="{g["E"]:.6g}" nu="0.49" density="1050"/>',
             f'  <material id="mae" model="neo-hookean" E="1.5e6" nu="0.49" density="2400" remanence="{g["M"]:.6g}"/>',
             f'  <strip length="{g["length"]:.6g}" thickness="{g["h"]:.6g}" width="{g["w"]:.6g}" material="sub">',
             '    <clamp at="start"/>']
    for (at, lp, hp, md) in g["patches"]:
        lines.append(f'    <patch at="{at:.6g}" length="{lp:.6g}" thickness="{hp:.6g}" face="top" material="mae" magnetization="{md}"/>')
    lines += ['  </strip>',
              f'  <field direction="0 1" sweep="0 {g["bmax"]:.6g} {g["bmax"] / 10:.6g}"/>',
              '</pattern>', '']
    with open(path, "w") as f:
        f.write("\n".join(lines))


def draw_effect(rng, name, g):
    """(effect argument for synth, location or None, magnitude description)"""
    n = g["n"]
    if name == "gravity":
        return f"gravity={rng.uniform(5, 20):.4g},{rng.uniform(0, 360):.4g}", None
    if name == "induced-magnetization":
        return f"induced-magnetization={rng.uniform(0.5, 3):.4g}", None
    if name == "hinge-stiffening":
        return f"hinge-stiffening={rng.uniform(0.5, 4):.4g}", None
    if name == "particle-rotation":
        lag = rng.uniform(0.1, 0.4)
        kappa = g["M"] * g["bmax"] * 1e-3 / lag
        return f"particle-rotation={kappa:.4g}", None
    if name == "field-gradient":
        s = rng.choice([-1, 1]) * rng.uniform(3, 10)
        return f"field-gradient={s:.4g}", None
    if name == "patch-interaction":
        return f"patch-interaction={rng.uniform(20, 100):.4g}", None
    if name == "crease-stiffness":
        k = rng.randint(1, n)
        f = rng.uniform(1.6, 3.0) if rng.random() < 0.5 else rng.uniform(0.3, 0.6)
        return f"crease-stiffness:{k}={f:.4g}", k
    if name == "patch-magnetization":
        i = rng.randint(1, n)
        f = rng.uniform(1.4, 2.0) if rng.random() < 0.5 else rng.uniform(0.3, 0.7)
        return f"patch-magnetization:{i}={f:.4g}", i
    raise ValueError(name)


def strengthen(arg, name):
    """raise an effect's magnitude by 1.6 (towards more effect)"""
    head, vals = arg.split("=")
    v = [float(x) for x in vals.split(",")]
    if name == "particle-rotation":
        v[0] /= 1.6                      # a softer matrix lags more
    elif name in ("crease-stiffness", "patch-magnetization"):
        v[0] = v[0] * 1.6 if v[0] > 1 else v[0] / 1.6
    else:
        v[0] *= 1.6
    return head + "=" + ",".join(f"{x:.4g}" for x in v)


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} -> exit {p.returncode}: {p.stderr.strip()}")
    return p.stdout


def one_case(magfold, work, idx, rng, effect):
    """a case whose effect matters (baseline rms >= 3x noise): up to 3 geometries"""
    for tries in range(3):
        r = draw_case(magfold, work, idx, rng, effect)
        if r["matters"]:
            break
    return r


def draw_case(magfold, work, idx, rng, effect):
    g = geometry(rng)
    noise = rng.uniform(0.3, 1.0)
    pat = os.path.join(work, f"case{idx:02d}.xml")
    rec = os.path.join(work, f"case{idx:02d}.csv")
    rep = os.path.join(work, f"case{idx:02d}.json")
    write_pattern(g, pat)
    arg, loc = draw_effect(rng, effect, g) if effect else (None, None)
    seed = rng.randint(1, 10 ** 6)
    for attempt in range(7):
        cmd = [magfold, "synth", pat, "--noise", f"{noise:.4g}", "--seed", str(seed), "-o", rec, "--quiet"]
        if arg:
            cmd += ["--effect", arg]
        try:
            run(cmd)
        except RuntimeError as e:        # an effect so strong that the strip snaps: soften the field
            if arg and attempt < 6:
                g["bmax"] *= 0.7
                write_pattern(g, pat)
                continue
            raise
        run([magfold, "diagnose", pat, rec, "--report", rep, "--quiet"])
        with open(rep) as f:
            r = json.load(f)
        if not arg or r["baseline"]["rms"] >= 3.0 * noise or attempt == 6:
            break
        arg = strengthen(arg, effect)
    got = r["verdict"]["effect"]
    got_loc = r["verdict"]["location"]
    if effect:
        ok = got == effect and (loc is None or got_loc == loc)
    else:
        ok = got == "none"
    # the verdict predicts the held-out rows (every third, fitted on the rest) better than the
    # baseline does: the report carries both numbers (recordings here have 11 or more rows)
    if got != "none":
        win = [c for c in r["candidates"] if c["effect"] == got and c["location"] == got_loc][0]
        bho, cho = r["baseline"]["holdout_rms"], win["holdout_rms"]
        if r["n_holdout_rows"] < 3 or bho is None or cho is None or not cho < bho:
            print(f"case {idx}: hold-out check missing or failed: baseline {bho}, verdict {cho}")
            ok = False
    return dict(idx=idx, effect=effect or "none", arg=arg or "-", loc=loc, n=g["n"], noise=noise,
                bmax=g["bmax"], got=got, got_loc=got_loc, ok=ok, base_rms=r["baseline"]["rms"],
                after=r["verdict"]["rms_after"], noise_est=r["noise_deg"], matters=(not arg) or r["baseline"]["rms"] >= 3 * noise)


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        print(__doc__)
        return 1
    magfold, work = args[0], args[1]
    n_cases, n_controls, seed, table = 32, 8, 20261214, None
    i = 2
    while i < len(args):
        if args[i] == "--cases": n_cases = int(args[i + 1]); i += 2
        elif args[i] == "--controls": n_controls = int(args[i + 1]); i += 2
        elif args[i] == "--seed": seed = int(args[i + 1]); i += 2
        elif args[i] == "--table": table = args[i + 1]; i += 2
        else: print("unknown argument", args[i]); return 1
    os.makedirs(work, exist_ok=True)
    rng = random.Random(seed)
    plan = [EFFECTS[k % len(EFFECTS)] for k in range(n_cases)] + [None] * n_controls
    rng.shuffle(plan)
    rows = []
    for idx, eff in enumerate(plan):
        rows.append(one_case(magfold, work, idx, rng, eff))
        r = rows[-1]
        print(f"case {idx:2d} {r['effect']:22s} {r['arg']:32s} n={r['n']} noise={r['noise']:.2f} "
              f"B<={r['bmax']:.0f} mT  -> {r['got']}{':' + str(r['got_loc']) if r['got_loc'] else ''} "
              f"(rms {r['base_rms']:.2f} -> {r['after']:.2f}) {'ok' if r['ok'] else 'WRONG'}", flush=True)
    eff_rows = [r for r in rows if r["effect"] != "none"]
    ctl_rows = [r for r in rows if r["effect"] == "none"]
    n_ok = sum(r["ok"] for r in eff_rows)
    n_false = sum(not r["ok"] for r in ctl_rows)
    score = n_ok / len(eff_rows) if eff_rows else 1.0
    weak = sum(not r["matters"] for r in eff_rows)
    print(f"\nscore: {n_ok}/{len(eff_rows)} effect cases named correctly ({100 * score:.0f} %), "
          f"{n_false}/{len(ctl_rows)} false alarms on controls; {weak} effect cases stayed below 3x noise")
    if table:
        with open(table, "w") as f:
            f.write("| case | effect (synth) | creases | noise (deg) | B max (mT) | baseline rms | verdict | rms after | |\n")
            f.write("|---|---|---|---|---|---|---|---|---|\n")
            for r in rows:
                v = r["got"] + (f":{r['got_loc']}" if r["got_loc"] else "")
                f.write(f"| {r['idx']} | `{r['arg']}` | {r['n']} | {r['noise']:.2f} | {r['bmax']:.0f} | "
                        f"{r['base_rms']:.2f} | {v} | {r['after']:.2f} | {'ok' if r['ok'] else '**wrong**'} |\n")
    passed = score >= 0.9 and n_false == 0
    print("suite " + ("PASSED" if score >= 0.9 and n_false == 0 else "FAILED") + " (needs >= 90 % and no false alarm)")
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
