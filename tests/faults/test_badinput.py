#!/usr/bin/env python3
"""Bad input is one line FILE:LINE and exit 2, found before any computation: degenerate or
out-of-scale geometry, extreme coordinates (FOLD, SVG), recordings with nothing to compare or
with lone-CR line ends, and meshes that cannot fit in memory (an estimate refuses them).
usage: test_badinput.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check, run, write = T.check, T.run, T.write
acc4 = os.path.join(T.src, "patterns", "accordion4.xml")
MB = 1 << 20


def one_line(rc, se, prefix, words, what):
    lines = se.strip().splitlines()
    check(rc == 2 and len(lines) == 1 and lines[0].startswith(prefix) and words in lines[0],
          f"{what}: exit 2 and one line '{prefix}...{words}...' (got {rc}: {se.strip()!r})")


# a strip of 1e-9 mm: refused at its line, by every verb that reads it
tiny = write("tiny.xml", '<?xml version="1.0"?>\n<pattern version="1" units="mm">\n'
             '  <material id="pdms" model="neo-hookean" E="5e5" nu="0.49"/>\n'
             '  <strip length="1e-9" thickness="1e-9" width="1e-9" material="pdms">\n    <clamp at="start"/>\n'
             '  </strip>\n</pattern>\n')
for verb in (["simulate", tiny, "--engine", "fe", "--field", "0:10:10"], ["mesh", tiny, "-o", "t.msh"], ["info", tiny]):
    rc, so, se = run(*verb, timeout=60)
    one_line(rc, se, f"{tiny}:4: <strip> length=", "a size must be between 1 um and 100 m", f"{verb[0]} of a 1e-9 mm strip")

# extreme coordinates: refused before the exact kernel sees them
big = write("big.fold", '{\n "file_spec": 1.1,\n "vertices_coords": [[0,0],[1e308,0],[1e308,1e308],[0,1]],\n'
            ' "edges_vertices": [[0,1],[1,2],[2,3],[3,0]],\n "edges_assignment": ["B","B","B","B"]\n}\n')
rc, so, se = run("info", big)
one_line(rc, se, f"{big}:3: a vertex at", "beyond 10 km of the origin", "FOLD with 1e308 coordinates")
svg = write("big.svg", '<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">\n'
            '<line x1="0" y1="0" x2="1e300" y2="0" stroke="#000"/>\n<line x1="1e300" y1="0" x2="1e300" y2="1e300" stroke="#000"/>\n'
            '<line x1="1e300" y1="1e300" x2="0" y2="0" stroke="#000"/>\n</svg>\n')
rc, so, se = run("info", svg)
one_line(rc, se, f"{svg}:2: a vertex at", "beyond 10 km of the origin", "SVG with 1e300 coordinates")
# a FOLD without a magfold sheet element names its first line, never line 0
few = write("few.fold", '{\n "file_spec": 1.1,\n "vertices_coords": [[0,0],[1,0]],\n "edges_vertices": [[0,1]]\n}\n')
rc, so, se = run("info", few)
check(rc == 2 and ":0:" not in se and se.startswith(f"{few}:"), f"a FOLD error names a line >= 1 ({se.strip()!r})")

# recordings: nothing the model predicts; lone CR line ends read as lines
rec = write("nothing.csv", "B_mT,temperature_C\n0,21\n10,22\n20,23\n")
rc, so, se = run("fit", acc4, rec, "--param", "E")
one_line(rc, se, f"{rec}:1: ", "no column the model can compare with", "a recording with no observable")
with open(os.path.join(T.work, "cr.csv"), "w", newline="") as f:
    f.write("B_mT,fold1_deg\r0,-0.7\r10,0.6\r20,2.0\r")
rc, so, se = run("fit", acc4, "cr.csv", "--param", "E")
check(rc == 0 and "3 observations" in so, f"a CR-only recording reads as 3 rows ({rc}: {so[:100]!r} {se.strip()!r})")

# memory: a mesh that cannot fit is refused at once, with the estimate and the way out
# (a sanitizer reserves terabytes of address space: there only the machine's memory binds)
cases = ((None, 90000),) if os.environ.get("MF_TEST_SANITIZED") else ((1000, 10000), (350, 100))
for limit, density in cases:
    t0 = time.monotonic()
    rc, so, se = run("simulate", acc4, "--engine", "fe", "--dof-density", str(density), "--field", "0:10:10",
                     timeout=120, address_space=limit * MB if limit else None)
    dt = time.monotonic() - t0
    one_line(rc, se, f"{acc4}: the FE model at {density} nodes/mm^2 would have about", "lower --dof-density",
             f"FE at {density} nodes/mm^2 under {limit or 'no'} MB")
    check(dt < 10, f"refused before meshing ({dt:.1f} s)")

sys.exit(T.done())
