#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""sheet.svg_scale: reading an SVG crease pattern costs about n log n in its segments, and the
graph comes out as counted by hand on generated grids.

1. An n x n grid of 1 mm squares, every grid line drawn as n unit pieces in one <path> per
   colour (black boundary, odd lines red, even lines blue): (n+1)^2 vertices, 2n(n+1) edges
   (4n B, 2n per interior line), n^2 faces of 1 mm^2. n = 224: 100,800 segments, read by
   `magfold convert` in under 10 s (measured 2.9 to 3.9 s; before, 56.5 s), and the
   time for 4x the segments (n = 112 -> 224) at most 10x (n log n gives about 4.5x, n^2 16x).
2. k horizontal and k vertical chords of a square, each one segment: the arrangement splits them
   at their k^2 crossings: 4 + 4k + k^2 vertices, 4(k + 1) + 2k(k + 1) edges, (k + 1)^2 faces.
3. The grid of 1. with each horizontal line one segment (T-junctions on long creases): the same
   counts.

    test_svg_scale.py MAGFOLD SOURCE_DIR WORKDIR
"""
import os
import re
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

t = clitest.Harness(sys.argv)


def grid_svg(path, n, long_rows=False):
    def pieces(cond):
        d = []
        for i in range(n + 1):
            if cond(i):
                if long_rows:  # horizontal line i as one segment: the pieces' ends lie on it (T-junctions)
                    d.append("M0,%dL%d,%d" % (i, n, i))
                for j in range(n):
                    if not long_rows:
                        d.append("M%d,%dL%d,%d" % (j, i, j + 1, i))  # horizontal line i, piece j
                    d.append("M%d,%dL%d,%d" % (i, j, i, j + 1))  # vertical line i, piece j
        return "".join(d)
    with open(path, "w") as f:
        f.write('<svg xmlns="http://www.w3.org/2000/svg" width="%dmm" height="%dmm" viewBox="0 0 %d %d">\n' % (n, n, n, n))
        f.write('<path stroke="#000" fill="none" d="%s"/>\n' % pieces(lambda i: i in (0, n)))
        f.write('<path stroke="#f00" fill="none" d="%s"/>\n' % pieces(lambda i: 0 < i < n and i % 2 == 1))
        f.write('<path stroke="#00f" fill="none" d="%s"/>\n' % pieces(lambda i: 0 < i < n and i % 2 == 0))
        f.write('</svg>\n')


def chords_svg(path, k):
    L = k + 1
    with open(path, "w") as f:
        f.write('<svg xmlns="http://www.w3.org/2000/svg" width="%dmm" height="%dmm" viewBox="0 0 %d %d">\n' % (L, L, L, L))
        f.write('<rect x="0" y="0" width="%d" height="%d" stroke="#000" fill="none"/>\n' % (L, L))
        for i in range(1, k + 1):
            f.write('<line x1="0" y1="%d" x2="%d" y2="%d" stroke="#f00"/>\n' % (i, L, i))
            f.write('<line x1="%d" y1="0" x2="%d" y2="%d" stroke="#00f"/>\n' % (i, i, L))
        f.write('</svg>\n')


def counts(out):
    m = re.search(r"(\d+) vertices, (\d+) edges, (\d+) creases, (\d+) faces", out)
    return tuple(int(x) for x in m.groups()) if m else None


def convert(path):
    out_path = path[:-4] + ".fold"
    t0 = time.monotonic()
    code, out, err = t.run("convert", path, "-o", out_path)
    return code, out + err, time.monotonic() - t0


times = {}
for n in (112, 224):
    path = os.path.join(t.work, "grid%d.svg" % n)
    grid_svg(path, n)
    code, out, dt = convert(path)
    times[n] = dt
    want = ((n + 1) ** 2, 2 * n * (n + 1), 2 * n * (n + 1) - 4 * n, n * n)
    t.check(code == 0 and counts(out) == want, "grid %d (%d segments): V, E, creases, F %s, by hand %s (%s)" % (
        n, 2 * n * (n + 1), counts(out), want, out.strip()[:200]))
    print("grid n = %d, %d segments: convert %.2f s" % (n, 2 * n * (n + 1), dt))
if os.environ.get("MF_TEST_SANITIZED"):
    print("sanitized build: the 10 s bound on 100,800 segments is the release build's, not checked here")
else:
    t.check(times[224] < 10, "100,800 segments read in %.1f s (at most 10 s)" % times[224])
t.check(times[224] < 10 * times[112], "4x the segments took %.1fx the time (n log n: about 4.5x; at most 10x)" % (
    times[224] / times[112]))
code, out, err = t.run("info", os.path.join(t.work, "grid112.svg"))
n = 112
t.check(code == 0 and "%d boundary, %d mountain, %d valley" % (4 * n, 2 * n * (n // 2), 2 * n * (n // 2 - 1)) in out and
        "%d faces (area %d mm^2)" % (n * n, n * n) in out, "grid 112: B, M, V and the faces' area by hand (%s)" % err.strip())

# 3. the same grid with every horizontal line one segment: n (n + 1) vertical pieces end on the
# interiors of n + 1 long lines (the arrangement splits them there); the same counts
n = 160
path = os.path.join(t.work, "rows%d.svg" % n)
grid_svg(path, n, long_rows=True)
code, out, dt = convert(path)
want = ((n + 1) ** 2, 2 * n * (n + 1), 2 * n * (n + 1) - 4 * n, n * n)
t.check(code == 0 and counts(out) == want, "grid %d with long rows (%d segments): V, E, creases, F %s, by hand %s (%s)" % (
    n, n * (n + 1) + n + 1, counts(out), want, out.strip()[:200]))
print("grid n = %d with long rows, %d segments: convert %.2f s" % (n, n * (n + 1) + n + 1, dt))

k = 120
path = os.path.join(t.work, "chords%d.svg" % k)
chords_svg(path, k)
code, out, dt = convert(path)
want = (4 + 4 * k + k * k, 4 * (k + 1) + 2 * k * (k + 1), 2 * k * (k + 1), (k + 1) ** 2)
t.check(code == 0 and counts(out) == want, "%d chords, %d crossings: V, E, creases, F %s, by hand %s (%s)" % (
    2 * k, k * k, counts(out), want, out.strip()[:200]))
print("%d chords (%d crossings): convert %.2f s" % (2 * k, k * k, dt))
sys.exit(t.done())
