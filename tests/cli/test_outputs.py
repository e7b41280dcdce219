#!/usr/bin/env python3
"""Every output path is checked before any computation: extension, folder, writability.
usage: test_outputs.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
src, work = T.src, T.work
check, run, write = T.check, T.run, T.write
pat = os.path.join(src, "patterns", "accordion4.xml")
hinge = os.path.join(src, "patterns", "single-hinge.xml")
sheet = os.path.join(src, "patterns", "miura-sheet.xml")
rec = write("rec.csv", "B_mT,fold1_deg,fold2_deg,fold3_deg,fold4_deg\n0,0,0,0,0\n100,10,-30,20,-50\n200,20,-50,50,-80\n")


def w(name):
    return os.path.join(work, name)


# 1. the case: an FE sweep asked for a .jpg picture fails at once and writes nothing
t0 = time.time()
rc, so, se = run("simulate", pat, "--engine", "fe", "-o", w("fe.csv"), "--plot", "x.jpg")
check(rc == 1 and se == 'magfold: --plot x.jpg: unknown extension ".jpg"; a picture is PNG or SVG: use a .png or .svg name '
      "(magfold simulate --help)\n", f"simulate --engine fe --plot x.jpg: exit {rc}, {se!r}")
check(not os.path.exists(w("fe.csv")), "nothing computed, nothing written (the CSV of the sweep is absent)")
check(time.time() - t0 < 10, f"refused before computing ({time.time() - t0:.1f} s)")

# 2. every output flag of every verb, a wrong extension: exit 1 naming the option
PIC = "a picture is PNG or SVG: use a .png or .svg name"
cases = [
    ("simulate", [pat, "-o", "r.txt"], "-o r.txt", ".txt", "a table is written as CSV: use a .csv name"),
    ("simulate", [pat, "--shape", "s.jpg"], "--shape s.jpg", ".jpg", PIC),
    ("simulate", [pat, "--plot-folds", "p.gif"], "--plot-folds p.gif", ".gif", PIC),
    ("simulate", [sheet, "--fold", "f.json"], "--fold f.json", ".json", "FOLD frames: use a .fold name"),
    ("simulate", [pat, "--html", "v.png"], "--html v.png", ".png", "the 3D viewer is an HTML page: use a .html name"),
    ("mesh", [pat, "-o", "m.vtk"], "-o m.vtk", ".vtk", "a gmsh mesh: use a .msh name"),
    ("mesh", [pat, "--vtu", "m.msh"], "--vtu m.msh", ".msh", "a VTU mesh: use a .vtu name"),
    ("mesh", [pat, "--plot", "m.jpg"], "--plot m.jpg", ".jpg", PIC),
    ("fit", [pat, rec, "--param", "E", "-o", "f.csv"], "-o f.csv", ".csv", "a pattern is written as XML: use a .xml name"),
    ("fit", [pat, rec, "--param", "E", "--plot", "f.pdf"], "--plot f.pdf", ".pdf", PIC),
    ("diagnose", [pat, rec, "--report", "r.txt"], "--report r.txt", ".txt", "a report is JSON: use a .json name"),
    ("diagnose", [pat, rec, "--plot", "d.jpg"], "--plot d.jpg", ".jpg", PIC),
    ("synth", [pat, "-o", "s.xml"], "-o s.xml", ".xml", "a table is written as CSV: use a .csv name"),
    ("design", [pat, "--target", "fold1=20", "--field", "100", "-o", "d.csv"], "-o d.csv", ".csv",
     "a pattern is written as XML: use a .xml name"),
    ("design", [pat, "--target", "fold1=20", "--field", "100", "--plot", "d.jpg"], "--plot d.jpg", ".jpg", PIC),
    ("convert", [pat, "-o", "c.txt"], "-o c.txt", ".txt", "a pattern is XML, FOLD or SVG: use a .xml, .fold or .svg name"),
]
for verb, args, what, ext, why in cases:
    rc, so, se = run(verb, *args)
    exp = f'magfold: {what}: unknown extension "{ext}"; {why} (magfold {verb} --help)\n'
    check(rc == 1 and se == exp and so == "", f"{verb} {what}: exit {rc}, {se!r} (expected {exp!r})")
rc, so, se = run("simulate", pat, "-o", "results")
check(rc == 1 and "-o results: no extension; a table is written as CSV" in se, f"no extension: {rc} {se!r}")

# 3. a missing folder is made; one that cannot be is exit 2 before computing
rc, so, se = run("simulate", hinge, "-o", w("new/sub/r.csv"), "--plot", w("new/pics/f.svg"))
check(rc == 0 and os.path.exists(w("new/sub/r.csv")) and os.path.exists(w("new/pics/f.svg")), f"folders made: {rc} {se!r}")
write("afile", "x")
rc, so, se = run("simulate", hinge, "-o", w("afile/r.csv"))
check(rc == 2 and se == f"magfold: -o {w('afile/r.csv')}: {w('afile')} is a file, not a folder\n"[len("magfold: "):],
      f"a folder that is a file: exit {rc}, {se!r}")
os.makedirs(w("adir.csv"), exist_ok=True)
rc, so, se = run("simulate", hinge, "-o", w("adir.csv"))
check(rc == 2 and "adir.csv: is a folder; give a file name" in se, f"an output that is a folder: exit {rc}, {se!r}")
rc, so, se = run("simulate", sheet, "--field", "0:10:10", "--vtu", w("afile"))
check(rc == 2 and "is a file, not a folder" in se, f"--vtu on a file: exit {rc}, {se!r}")
rc, so, se = run("simulate", hinge, "--plot", "same.png", "--shape", "same.png")
check(rc == 1 and "--shape same.png: the same file as --plot" in se, f"two outputs, one file: exit {rc}, {se!r}")
rc, so, se = run("simulate", hinge, "--vtu", w("vtu-strip"))
check(rc == 1 and "--vtu needs --engine fe or a sheet pattern" in se and not os.path.exists(w("vtu-strip")),
      f"--vtu refused on a MEK strip without making the folder: {rc} {se!r}")
if os.getuid() != 0:                                # root writes anywhere
    os.makedirs(w("ro"), exist_ok=True)
    os.chmod(w("ro"), 0o555)
    rc, so, se = run("simulate", hinge, "-o", w("ro/r.csv"))
    check(rc == 2 and "cannot write in the folder" in se, f"read-only folder: exit {rc}, {se!r}")
    os.chmod(w("ro"), 0o755)

# 4. an input is still never overwritten, and that is said before anything else
before = open(pat).read()
rc, so, se = run("simulate", pat, "-o", pat)
check(rc == 2 and "refusing to overwrite an input file" in se and open(pat).read() == before, f"input as output: {rc} {se!r}")

# 5. demo --out NEWDIR makes the folder
rc, so, se = run("demo", "--out", w("demo/out"))
check(rc == 0 and all(os.path.exists(w("demo/out/" + f)) for f in ("demo-results.csv", "demo-folds.png", "demo-shape.png")),
      f"demo --out NEWDIR: exit {rc}, {se!r}")
rc, so, se = run("demo", "--out", w("afile"))
check(rc == 2 and "is a file, not a folder" in se, f"demo --out FILE: exit {rc}, {se!r}")

sys.exit(T.done())
