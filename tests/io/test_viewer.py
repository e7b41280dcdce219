#!/usr/bin/env python3
"""The 3D viewer page (simulate --html, io/html_view.c, io/viewer/view.html) in a real browser:
headless chromium with software WebGL loads each generated page without errors, draws a picture
that is not blank and shows the mountain and valley colours, and a later step (#step=last) draws
another picture; the colour maps (edge strain, bending energy per crease, von Mises stress, |B| on
the section of a Maxwell-stress model) carry the values of the independent outputs. Also: the page is self-contained (no network), and the output options refuse a
wrong extension. Skipped (exit 77) when no chromium is installed (scripts/packages-viewer.txt).
usage: test_viewer.py MAGFOLD SOURCE_DIR WORKDIR"""
import base64
import collections
import json
import math
import os
import re
import select
import shutil
import struct
import subprocess
import sys
import time
import zlib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
src, work = T.src, T.work
check, run = T.check, T.run

browser = os.environ.get("MF_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
if not browser:
    print("SKIP: no chromium (scripts/setup.sh installs it from scripts/packages-viewer.txt)")
    sys.exit(77)

W, H = 900, 640


class Browser:
    """Headless chromium driven over the DevTools protocol on a pipe (--remote-debugging-pipe: the
    browser reads NUL-terminated JSON on fd 3 and answers on fd 4): one browser for every page."""

    def __init__(self):
        to_b, self.w = os.pipe()
        self.r, from_b = os.pipe()

        def fds():   # via fresh descriptors: a pipe that is already fd 3 or 4 would keep its close-on-exec
            a, b = os.dup(to_b), os.dup(from_b)
            os.dup2(a, 3)
            os.dup2(b, 4)
        prof = os.path.join(work, "profile")
        self.p = subprocess.Popen([browser, "--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
                                   "--enable-unsafe-swiftshader", "--hide-scrollbars", "--no-first-run",
                                   "--disable-extensions", "--mute-audio", f"--user-data-dir={prof}",
                                   "--remote-debugging-pipe", "about:blank"],
                                  preexec_fn=fds, close_fds=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_b)
        os.close(from_b)
        self.buf, self.next_id, self.events, self.session = b"", 0, [], None
        tid = self.call("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.call("Target.attachToTarget", targetId=tid, flatten=True)["sessionId"]
        for m in ("Page.enable", "Runtime.enable", "Log.enable"):
            self.call(m)
        self.call("Emulation.setDeviceMetricsOverride", width=W, height=H, deviceScaleFactor=1, mobile=False)

    def _read(self, deadline):
        while b"\0" not in self.buf:
            left = deadline - time.time()
            if left <= 0 or not select.select([self.r], [], [], left)[0]:
                raise TimeoutError("the browser did not answer")
            chunk = os.read(self.r, 1 << 20)
            if not chunk:
                raise EOFError("the browser closed its pipe")
            self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method, timeout=60, **params):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params}
        if self.session:
            msg["sessionId"] = self.session
        os.write(self.w, json.dumps(msg).encode() + b"\0")
        deadline = time.time() + timeout
        while True:
            m = self._read(deadline)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_event(self, method, timeout=60):
        deadline = time.time() + timeout
        while True:
            for i, m in enumerate(self.events):
                if m.get("method") == method:
                    return self.events.pop(i)
            self.events.append(self._read(deadline))

    def load(self, url):
        """Open url afresh; returns the console errors and warnings, uncaught exceptions and error log entries."""
        self.call("Page.navigate", url="about:blank")
        self.wait_event("Page.loadEventFired")
        self.events = []
        self.call("Page.navigate", url=url)
        self.wait_event("Page.loadEventFired")
        self.call("Runtime.evaluate", expression="new Promise(r => requestAnimationFrame(() => setTimeout(r, 50)))",
                  awaitPromise=True)
        bad = []
        for m in self.events:
            p = m.get("params", {})
            if m.get("method") == "Runtime.exceptionThrown":
                bad.append(p.get("exceptionDetails", {}).get("text", "exception"))
            elif m.get("method") == "Runtime.consoleAPICalled" and p.get("type") in ("error", "warning", "assert"):
                bad.append(" ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
            elif m.get("method") == "Log.entryAdded" and p.get("entry", {}).get("level") in ("error", "warning"):
                text = p["entry"].get("text", "")
                # ANGLE's notice that a read-back of the picture (the screenshot) stalled the pipeline
                if "GL Driver Message (OpenGL, Performance" not in text:
                    bad.append(text)
        return bad

    def eval(self, expr):
        return self.call("Runtime.evaluate", expression=expr, returnByValue=True)["result"].get("value")

    def screenshot(self, path):
        data = self.call("Page.captureScreenshot", format="png", optimizeForSpeed=True)["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def close(self):
        try:
            self.call("Browser.close", timeout=10)
        except Exception:
            pass
        try:
            self.p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.p.kill()


def read_png(path):
    """8-bit RGB or RGBA PNG, not interlaced, into rows of RGB bytes (the standard library only)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, inter = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and inter == 0, (depth, ctype, inter)
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, prev, rows = zlib.decompress(idat), w * bpp, bytes(w * bpp), []
    for y in range(h):
        f, line = raw[y * (stride + 1)], raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)]
        if f == 2:
            line = bytes((x + u) & 255 for x, u in zip(line, prev))
        elif f != 0:
            line = bytearray(line)
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b, c = prev[i], prev[i - bpp] if i >= bpp else 0
                if f == 1: line[i] = (line[i] + a) & 255
                elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
                elif f == 4:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
            line = bytes(line)
        prev = line
        rows.append(line if bpp == 3 else bytes(b for i, b in enumerate(line) if i % 4 != 3))
    return rows


def pixels(row):
    return zip(row[0::3], row[1::3], row[2::3])


def near(px, rgb, tol=12):
    return all(abs(px[k] - rgb[k]) <= tol for k in range(3))


MOUNTAIN, VALLEY = (0xd6, 0x27, 0x28), (0x1f, 0x5f, 0xbf)   # io/sheet_plot.c's crease colours


def stats(rows, top=50):
    """Below the page's bar (top px), outside the fold-angle plot (the bottom right 300 x 220 px, in the
    series colours, one of them the mountain red): the fraction of non-white pixels, the mountain and
    valley pixels."""
    hist = collections.Counter()
    for y, row in enumerate(rows[top:], top):
        hist.update(list(pixels(row))[:W - 300] if y >= H - 220 else pixels(row))
    n = sum(hist.values())
    ink = sum(c for px, c in hist.items() if not near(px, (255, 255, 255), 6))
    m = sum(c for px, c in hist.items() if near(px, MOUNTAIN))
    v = sum(c for px, c in hist.items() if near(px, VALLEY))
    return ink / n, m, v


def differ(a, b, top=50):
    """Pixels below the bar that differ by more than 24 in a channel."""
    return sum(1 for ra, rb in zip(a[top:], b[top:]) if ra != rb
               for pa, pb in zip(pixels(ra), pixels(rb)) if pa != pb and not near(pa, pb, 24))


def page(name, pattern, *opts, mv=True):
    """Write NAME.html with simulate and check it in the browser; returns its size in bytes."""
    html = os.path.join(work, name + ".html")
    if os.path.exists(html):
        os.remove(html)
    rc, so, se = run("simulate", pattern, "--html", html, "-q", *opts)
    check(rc == 0 and os.path.exists(html), f"{name}: simulate --html exits 0 ({rc}, {se!r})")
    if rc != 0:
        return 0
    text = open(html, encoding="utf-8").read()
    check(f"wrote {html} (3D viewer," in so, f"{name}: says what it wrote: {so[-200:]!r}")
    # self-contained: no external script, style, image or fetch
    ext = re.findall(r"""(?:src|href)\s*=\s*["'](?!#|data:)[^"']+|https?://(?!www\.w3\.org)|fetch\(|XMLHttpRequest""", text)
    check(not ext, f"{name}: the page loads nothing from outside: {ext[:3]}")
    url = "file://" + html
    t0 = time.time()
    shots, nf = {}, 0
    for tag, frag in (("first", "#step=1"), ("last", "#step=last")):
        bad = B.load(url + frag)
        status = B.eval("document.getElementById('status').textContent") or "(no status element)"
        check(status.startswith("ok "), f"{name} {frag}: the page ran to its end: {status!r}")
        check(not bad, f"{name} {frag}: no console errors or warnings: {bad[:3]}")
        nf = int(re.search(r"steps=(\d+)", status).group(1)) if status.startswith("ok ") else 0
        want = 1 if tag == "first" else nf
        check(f"step={want} " in status, f"{name}: {frag} shows step {want}: {status!r}")
        png = os.path.join(work, f"{name}-{tag}.png")
        B.screenshot(png)
        shots[tag] = read_png(png)
    print(f"{name}: {len(text)} bytes, {nf} steps, browser {time.time() - t0:.1f} s")
    if len(shots) == 2:
        a, b = shots["first"], shots["last"]
        ink, m, v = stats(b)
        check(0.01 < ink < 0.9, f"{name}: the last step's picture is neither blank nor full: {ink:.3f} of the pixels drawn")
        if mv:
            check(m >= 20 and v >= 20, f"{name}: mountain and valley colours drawn: {m} and {v} pixels")
        diff = differ(a, b)
        check(diff > 0.002 * W * H, f"{name}: the first and the last step differ: {diff} pixels")
    return len(text)


B = Browser()
sizes = {}
sizes["miura"] = page("miura", os.path.join(src, "patterns", "miura-sheet.xml"))
sizes["accordion"] = page("accordion", os.path.join(src, "patterns", "accordion4.xml"))
sizes["accordion-fe"] = page("accordion-fe", os.path.join(src, "patterns", "accordion4.xml"), "--engine", "fe",
                             "--field", "0:200:100", "--dof-density", "1")


def scene(html):
    """The page's data: the JSON between the data script's tags, and every step's vertices (m)."""
    text = open(html, encoding="utf-8").read()
    d = json.loads(re.search(r'<script id="mf-data" type="application/json">(.*?)</script>', text, re.S).group(1))
    q = base64.b64decode(d["pos"])
    nw = d["nv"] - d["mirror"]
    box = d["box"]
    vals = struct.unpack(f"<{len(q) // 2}H", q)
    steps = [[[box[k] + vals[3 * (s * nw + i) + k] / 65535 * box[3 + k] for k in range(3)] for i in range(nw)]
             for s in range(d["nf"])]
    return d, steps


# round trip: the page's vertices of every step against the FOLD frames of the same run (an
# independent writer, io/fold.c; mm, printed to 6 significant digits) within the 16-bit step
# of the bounding box; the fields and fold angles against the CSV
miura = os.path.join(src, "patterns", "miura-sheet.xml")
rc, so, se = run("simulate", miura, "--html", "rt.html", "--fold", "rt.fold", "-o", "rt.csv", "-q")
check(rc == 0, f"--html with --fold and -o: {rc} {se!r}")
if rc == 0:
    d, steps = scene(os.path.join(work, "rt.html"))
    frames = json.load(open(os.path.join(work, "rt.fold")))["file_frames"]
    nvs = len(frames[0]["vertices_coords"])
    q = max(d["box"][3:]) / 65535
    err = max(abs(steps[s][i][k] - 1e-3 * frames[s]["vertices_coords"][i][k])
              for s in range(len(frames)) for i in range(nvs) for k in range(3))
    check(d["nf"] == len(frames) and err <= 0.5 * q + 1e-6 * max(d["box"][3:]),
          f"the page's vertices = the FOLD frames' ({d['nf']} / {len(frames)} steps): {err:.3g} m, step {q:.3g} m")
    rows = [l.split(",") for l in open(os.path.join(work, "rt.csv")) if l[0].isdigit() or l[0] == "-"]
    nc = d["nc"]
    e_b = max(abs(float(r[0]) - b) for r, b in zip(rows, d["B_mT"]))
    e_f = max(abs(float(r[1 + k]) - d["fold_deg"][nc * s + k]) for s, r in enumerate(rows) for k in range(nc))
    check(len(rows) == d["nf"] and e_b < 1e-4 and e_f < 1e-3, f"the page's B and folds = the CSV's: {e_b:.2g} mT, {e_f:.2g} deg")
    print(f"round trip: {d['nf']} steps, vertices within {err:.2g} m (16-bit step {q:.2g} m), folds within {e_f:.2g} deg")
    # the edge strain colours: recomputed here from the FOLD frames (mm to 6 digits: the strain to
    # about 1e-3 %) on the page's own triangles of the sheet's vertices
    fold = json.load(open(os.path.join(work, "rt.fold")))
    ref = fold["vertices_coords"]
    ib = base64.b64decode(d["tri"])
    tri = struct.unpack(f"<{len(ib) // d['indexBytes']}{'H' if d['indexBytes'] == 2 else 'I'}", ib)
    tris = [tri[3 * t:3 * t + 3] for t in range(d["nt"]) if max(tri[3 * t:3 * t + 3]) < nvs]
    sc = d["scalar"]
    sq = struct.unpack(f"<{len(base64.b64decode(sc['data'])) // 2}H", base64.b64decode(sc["data"]))
    worst = 0.0
    for k, fr in enumerate(frames):
        x, acc = fr["vertices_coords"], [[0.0, 0] for _ in range(nvs)]
        for t in tris:
            for j in range(3):
                a, b = t[j], t[(j + 1) % 3]
                e = 100 * (math.dist(x[a], x[b]) / math.dist(ref[a][:2], ref[b][:2]) - 1)
                for v in (a, b):
                    acc[v][0] += e
                    acc[v][1] += 1
        for i in range(nvs):
            got = sc["lo"] + sq[k * d["nv"] + i] / 65535 * (sc["hi"] - sc["lo"])
            worst = max(worst, abs(got - acc[i][0] / max(acc[i][1], 1)))
    check(sc["name"] == "edge strain" and worst < 2e-3,
          f"the page's edge strain = the one of the FOLD frames: {worst:.2g} % (range {sc['lo']:.3g} .. {sc['hi']:.3g} %)")
    print(f"edge strain: {sc['lo']:.3g} .. {sc['hi']:.3g} %, the page's within {worst:.2g} % of the FOLD frames'")


# the bending energy per crease (sheets): the page's energy of the flap's one crease at every step
# = 1/2 k rho^2 recomputed here from the CSV's fold angle (rho0 = 0: the sheet engine's creases rest
# flat) and the page's stiffness k (mf_model_crease_stiffness); k against the closed form of
# patterns/flap-sheet.xml's comment, k = L D / w = 4.180e-6 N m/rad (4 digits: the rounding is at
# most 1.2e-4 relative, so 1e-3 relative is a check of the formula, not of the rounding); the
# energies are printed to 6 digits (5e-6 relative), the CSV's folds to 8 decimals of a degree: 1e-5
flap = os.path.join(src, "patterns", "flap-sheet.xml")
rc, so, se = run("simulate", flap, "--html", "be.html", "-o", "be.csv", "-q")
check(rc == 0, f"--html with -o, flap sheet: {rc} {se!r}")
if rc == 0:
    d, _ = scene(os.path.join(work, "be.html"))
    ce = d.get("creaseEnergy") or {"k_Nm": [0], "E_J": [], "lineCrease": [], "unit": "", "hi_J": 0}
    k = ce["k_Nm"][0]
    check(d["nc"] == 1 and abs(k / 4.180e-6 - 1) < 1e-3, f"the flap's crease stiffness = L D / w: {k:.5g} N m/rad (4.180e-6)")
    rows = [l.split(",") for l in open(os.path.join(work, "be.csv")) if l[0].isdigit() or l[0] == "-"]
    worst = max((abs(ce["E_J"][s] - 0.5 * k * math.radians(float(r[1])) ** 2) / max(ce["hi_J"], 1e-300)
                 for s, r in enumerate(rows)), default=1.0)
    check(len(rows) == d["nf"] and len(ce["E_J"]) == d["nf"] and worst < 1e-5,
          f"the page's bending energy = 1/2 k rho^2 of the CSV's folds: {worst:.2g} of the largest {ce['hi_J']:.4g} J")
    check(ce["unit"] == "uJ" and sum(1 for c in ce["lineCrease"] if c == 1) >= 1,
          f"the energy in uJ on the crease's edges: {ce['unit']!r}, {sum(1 for c in ce['lineCrease'] if c)} edges")
    print(f"bending energy: k {k:.5g} N m/rad, last step {ce['E_J'][-1]:.4g} J, within {worst:.2g} of 1/2 k rho^2")
    bad = B.load("file://" + os.path.join(work, "be.html") + "#step=last&colour=energy&view=top")
    status = B.eval("document.getElementById('status').textContent") or ""
    leg = B.eval("document.getElementById('legend').textContent") or ""
    check(status.startswith("ok ") and not bad, f"the energy colours: the page runs without errors: {status!r} {bad[:3]}")
    check("bending energy per crease" in leg and "uJ" in leg, f"the energy colour bar says what and its unit: {leg!r}")
    png = os.path.join(work, "be-last.png")
    B.screenshot(png)
    rows_px = read_png(png)
    top = sum(1 for row in rows_px[50:H - 60] for px in pixels(row) if near(px, (0xfd, 0xe7, 0x25), 24))
    check(top >= 20, f"the crease at its largest energy drawn in the colour map's top colour: {top} pixels")


# the MEK strip's creases: the page's stiffness of each crease against E I / L from the pattern's
# numbers (patterns/accordion4.xml: E = 6 (C10 + C01) = 564 kPa, I = w t^3 / 12 of 15 x 3.18 mm,
# L = 9.53 mm, the clamp's half crease 4.765 mm; printed to 6 digits: 1e-5), the energies 1/2 k
# theta^2 of the page's own fold angles (printed to 6 digits), and the crease at its largest drawn
# in the top colour
d, _ = scene(os.path.join(work, "accordion.html"))
ce = d.get("creaseEnergy") or {"k_Nm": [], "E_J": [], "hi_J": 0, "lineCrease": []}
I = 0.015 * 3.18e-3 ** 3 / 12
want = [564e3 * I / L for L in (4.765e-3, 9.53e-3, 9.53e-3, 9.53e-3)]
ek = max((abs(k / w - 1) for k, w in zip(ce["k_Nm"], want)), default=1.0)
check(len(ce["k_Nm"]) == 4 and ek < 1e-5, f"the MEK accordion's crease stiffness = E I / L: {ce['k_Nm']} ({ek:.2g})")
nc = d["nc"]
worst = max((abs(ce["E_J"][nc * s + k] - 0.5 * ce["k_Nm"][k] * math.radians(d["fold_deg"][nc * s + k]) ** 2)
             / max(ce["hi_J"], 1e-300) for s in range(d["nf"]) for k in range(nc)), default=1.0)
check(len(ce["E_J"]) == nc * d["nf"] and worst < 1e-4 and sorted(set(ce["lineCrease"])) == [1, 2, 3, 4],
      f"the MEK page's energies = 1/2 k theta^2 of its folds: {worst:.2g} of the largest; creases on edges {sorted(set(ce['lineCrease']))}")
print(f"MEK crease energy: k {ce['k_Nm'][0]:.5g}, {ce['k_Nm'][1]:.5g} N m/rad (E I / L within {ek:.2g}), largest {ce['hi_J']:.4g} J")
bad = B.load("file://" + os.path.join(work, "accordion.html") + "#step=last&colour=energy")
status = B.eval("document.getElementById('status').textContent") or ""
leg = B.eval("document.getElementById('legend').textContent") or ""
check(status.startswith("ok ") and not bad and "bending energy per crease" in leg and "mJ" in leg,
      f"the MEK page's energy colours run clean, the bar says what: {status!r} {bad[:3]} {leg!r}")
png = os.path.join(work, "acc-energy.png")
B.screenshot(png)
top = sum(1 for row in read_png(png)[50:H - 60] for px in pixels(row) if near(px, (0xfd, 0xe7, 0x25), 24))
check(top >= 20, f"the MEK crease at its largest energy drawn in the top colour: {top} pixels")


# an arc-length path through two limit points (patterns/snap-strip.xml, MEK): the page marks a step
# unstable exactly where the path runs back in B (a load-controlled fold: the branch between the
# limit points is unstable), except within one step of a limit point (dB/ds ~ 0 there), and draws
# those segments of the fold-vs-field plot dashed
snap = os.path.join(src, "patterns", "snap-strip.xml")
rc, so, se = run("simulate", snap, "--arc-length", "--html", "snap.html", "-o", "snap.csv", "-q")
check(rc == 0, f"--arc-length --html: {rc} {se!r}")
if rc == 0:
    d, _ = scene(os.path.join(work, "snap.html"))
    U = d.get("unstable") or []
    Bs = [float(l.split(",")[0]) for l in open(os.path.join(work, "snap.csv")) if l[0].isdigit() or l[0] == "-"]
    back = [i > 0 and Bs[i] < Bs[i - 1] for i in range(len(Bs))]
    turns = [i for i in range(1, len(Bs)) if back[i] != back[i - 1]]
    wrong = [i for i in range(len(Bs)) if bool(U[i] if i < len(U) else 0) != back[i] and min(abs(i - t) for t in turns) > 1]
    check(len(U) == len(Bs) == d["nf"] and len(turns) == 2 and sum(U) > 5 and not wrong,
          f"the unstable steps are the path's backward run between its 2 limit points: {sum(U)} of {len(U)}, turns {turns}, wrong {wrong[:5]}")
    bad = B.load("file://" + os.path.join(work, "snap.html") + "#step=25")
    dashed = int(B.eval("document.getElementById('path').getAttribute('data-dashed') || 0") or 0)
    info = B.eval("document.getElementById('info').textContent") or ""
    check(not bad and dashed > 0 and "unstable" in info, f"the path plot dashes {dashed} unstable segments, step 25 says unstable: {info!r} {bad[:3]}")
    print(f"arc-length path: {len(U)} steps, {sum(U)} unstable (limit points at steps {turns}), {dashed} dashed segments")


def vtu_array(path, name):
    """The numbers of DataArray `name` of an ASCII VTU file."""
    text = open(path).read()
    m = re.search(r'<DataArray[^>]*Name="%s"[^>]*>([^<]*)</DataArray>' % name, text)
    return [float(x) for x in m.group(1).split()]


# the 2D FE's von Mises colours: the page's values (16-bit steps of their range over the steps)
# against the von Mises stress of the VTU's nodal Cauchy stress (io/fe_vtu.c) at the mesh's corner
# nodes, computed here
rc, so, se = run("simulate", os.path.join(src, "patterns", "accordion4.xml"), "--engine", "fe", "--field", "0:200:200",
                 "--dof-density", "1", "--html", "vm.html", "--vtu", "vm-vtu", "-q")
check(rc == 0, f"--html with --vtu, 2D FE: {rc} {se!r}")
if rc == 0:
    d, _ = scene(os.path.join(work, "vm.html"))
    sc = d["scalar"]
    nw = d["nv"] - d["mirror"]
    q = struct.unpack(f"<{len(base64.b64decode(sc['data'])) // 2}H", base64.b64decode(sc["data"]))
    worst = 0.0
    for k in range(d["nf"]):
        vtu = os.path.join(work, "vm-vtu", f"step_{k:04d}.vtu")
        conn, sig = vtu_array(vtu, "connectivity"), vtu_array(vtu, "cauchy_stress")
        corners = sorted({int(conn[6 * e + j]) for e in range(len(conn) // 6) for j in range(3)})
        def vm(n):
            t = sig[9 * n:9 * n + 9]
            return math.sqrt(0.5 * ((t[0] - t[4]) ** 2 + (t[4] - t[8]) ** 2 + (t[8] - t[0]) ** 2)
                             + 3 * (t[1] ** 2 + t[5] ** 2 + t[2] ** 2)) / 1e3
        want = sorted(vm(n) for n in corners)
        got = sorted(sc["lo"] + v / 65535 * (sc["hi"] - sc["lo"]) for v in q[k * nw:(k + 1) * nw])
        check(len(want) == len(got), f"step {k + 1}: {len(got)} values for {len(want)} corner nodes")
        worst = max([worst] + [abs(a - b) for a, b in zip(want, got)])
    tol = (sc["hi"] - sc["lo"]) / 65535 + 1e-5 * sc["hi"]
    check(worst <= tol, f"the page's von Mises stress = the VTU's within {worst:.3g} kPa (16-bit step {tol:.3g})")
    print(f"von Mises: {sc['lo']:.3g} .. {sc['hi']:.3g} kPa, the page's values within {worst:.2g} kPa of the VTU's")


# the Maxwell-stress method's |B| on the section z = 0: the page's section against the field VTU
# (io/plot_field.c, nodal mean B) of the same run, node by node (matched by position within the
# 16-bit steps), within the 16-bit step of the colour bar; and the physics: 25 mm and more from the
# strip the section shows the applied 200 mT (the four patches' own field there, a 2D dipole
# mu0 M l t / (2 pi r^2), is below 1 mT), within 2 %
rc, so, se = run("simulate", os.path.join(src, "patterns", "accordion4.xml"), "--engine", "fe", "--method", "mss",
                 "--field", "0:200:100", "--dof-density", "1", "--html", "mss.html", "--vtu", "mss-vtu", "-q")
check(rc == 0, f"--html with --vtu, MSS: {rc} {se!r}")
if rc == 0:
    d, steps = scene(os.path.join(work, "mss.html"))
    S = d.get("section") or {}
    check(S.get("unit") == "mT" and S.get("nv", 0) > 100, f"the MSS page has a |B| section: {S.get('nv')} vertices")
    if S.get("nv", 0) > 100:
        nv, top, sb = S["nv"], S["top"], S["box"]
        sp = struct.unpack(f"<{len(base64.b64decode(S['pos'])) // 2}H", base64.b64decode(S["pos"]))
        sq = struct.unpack(f"<{len(base64.b64decode(S['data'])) // 2}H", base64.b64decode(S["data"]))
        qs = max(sb[3:]) / 65535
        def sec_xy(k, i):
            return [sb[c] + sp[2 * (nv * k + i) + c] / 65535 * sb[3 + c] for c in range(2)]
        worst, unmatched = 0.0, 0
        for k in range(d["nf"]):
            vtu = os.path.join(work, "mss-vtu", f"field_{k:04d}.vtu")
            text = open(vtu).read()
            pts = [float(x) for x in re.search(r"<Points><DataArray[^>]*>([^<]*)<", text).group(1).split()]
            Bv = vtu_array(vtu, "B")
            cell = 4 * qs
            grid = collections.defaultdict(list)
            for n in range(len(pts) // 3):
                grid[(int(pts[3 * n] // cell), int(pts[3 * n + 1] // cell))].append(n)
            for i in range(nv):
                x, y = sec_xy(k, i)
                best, bn = 2 * qs, -1
                for gx in (-1, 0, 1):
                    for gy in (-1, 0, 1):
                        for n in grid.get((int(x // cell) + gx, int(y // cell) + gy), ()):
                            dd = math.hypot(pts[3 * n] - x, pts[3 * n + 1] - y)
                            if dd < best:
                                best, bn = dd, n
                if bn < 0:
                    unmatched += 1
                    continue
                want = min(1e3 * math.hypot(Bv[3 * bn], Bv[3 * bn + 1]), top)
                worst = max(worst, abs(sq[nv * k + i] / 65535 * top - want))
        check(unmatched == 0, f"every section vertex is a node of the field VTU: {unmatched} not")
        check(worst <= top / 65535 + 1e-6 * top, f"the page's |B| = the field VTU's within {worst:.3g} mT (16-bit step {top / 65535:.2g})")
        # far from the strip (its first step's box: the sheet is flat, folds under 1 deg), the last step
        xs = [p[0] for p in steps[0]]
        ys = [p[1] for p in steps[0]]
        far = [i for i in range(nv) if math.hypot(max(min(xs) - sec_xy(0, i)[0], 0, sec_xy(0, i)[0] - max(xs)),
                                                  max(min(ys) - sec_xy(0, i)[1], 0, sec_xy(0, i)[1] - max(ys))) >= 0.025]
        dev = max((abs(sq[nv * (d["nf"] - 1) + i] / 65535 * top / d["B_mT"][-1] - 1) for i in far), default=1.0)
        check(len(far) >= 10 and dev < 0.02, f"25 mm and more from the strip the section shows the applied field: "
              f"{len(far)} vertices within {100 * dev:.2f} % of {d['B_mT'][-1]:.0f} mT")
        print(f"MSS section: {nv} vertices, {S['nt']} triangles, |B| to {top:.4g} mT, within {worst:.2g} mT of the VTU; "
              f"far field within {100 * dev:.2f} % of the applied ({len(far)} vertices)")
        # in the browser: with the field colours the side view is mostly the ramp's colour of the
        # applied field (the air), at the first step (no applied field) it is not there, and without
        # the field colours the section is not drawn
        ramp = [tuple(int(c[1 + 2 * j:3 + 2 * j], 16) for j in range(3)) for c in S["ramp"]]
        t = d["B_mT"][-1] / top
        i0, f0 = (0, 2 * t) if t < 0.5 else (1, 2 * t - 1)
        air = tuple(round(ramp[i0][j] + f0 * (ramp[i0 + 1][j] - ramp[i0][j])) for j in range(3))
        share = {}
        for frag in ("#step=last&colour=field&view=side", "#step=1&colour=field&view=side", "#step=last&view=side"):
            bad = B.load("file://" + os.path.join(work, "mss.html") + frag)
            status = B.eval("document.getElementById('status').textContent") or ""
            check(status.startswith("ok ") and not bad, f"MSS {frag}: the page runs clean: {status!r} {bad[:3]}")
            png = os.path.join(work, "mss-shot.png")
            B.screenshot(png)
            rows_px = read_png(png)
            n_air = sum(1 for row in rows_px[50:H - 240] for px in pixels(row) if near(px, air, 10))
            share[frag] = n_air / ((H - 290) * W)
        leg = B.eval("document.getElementById('legend').textContent") or ""
        a, b, c = share.values()
        check(a > 0.25 and b < 0.01 and c < 0.01,
              f"the applied field's colour {air} covers {a:.3f} of the picture with the field colours, {b:.4f} at 0 mT, {c:.4f} without")
        B.load("file://" + os.path.join(work, "mss.html") + "#step=last&colour=field")
        leg = B.eval("document.getElementById('legend').textContent") or ""
        check("|B| on the section" in leg and "mT" in leg, f"the |B| colour bar says what and its unit: {leg!r}")
        print(f"MSS section in the browser: the applied field's colour on {a:.3f} of the picture (0 mT: {b:.4f}, regions: {c:.4f})")


def silhouette(rows, x0, x1, y0, y1):
    """The set of (x, y) inside the drawn strip in the box [x0, x1) x [y0, y1): the pixels of a
    patch or a crease (saturated) or of the substrate (mid grey), with everything they enclose (the
    pixels not reachable from the box's border through other pixels: arrows drawn on a patch)."""
    def ink(px):
        hi, lo = max(px), min(px)
        return (hi - lo > 60 and hi > 90) or (hi - lo <= 25 and 140 <= (hi + lo) / 2 <= 205)
    w, h = x1 - x0, y1 - y0
    inside = [[ink(px) for px in list(pixels(rows[y]))[x0:x1]] for y in range(y0, y1)]
    seen = [[False] * w for _ in range(h)]
    todo = [(x, y) for x in range(w) for y in (0, h - 1)] + [(x, y) for y in range(h) for x in (0, w - 1)]
    while todo:
        x, y = todo.pop()
        if seen[y][x] or inside[y][x]:
            continue
        seen[y][x] = True
        for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            if 0 <= x + dx < w and 0 <= y + dy < h and not seen[y + dy][x + dx]:
                todo.append((x + dx, y + dy))
    fill = {(x, y) for y in range(h) for x in range(w) if not seen[y][x]}
    # an opening by a 5 x 5 square drops what is thinner than the strip's band: antialiased text,
    # hatching (the picture's clamp), the edges of the support marks
    r = [(dx, dy) for dx in range(-2, 3) for dy in range(-2, 3)]
    core = {(x, y) for x, y in fill if all((x + dx, y + dy) in fill for dx, dy in r)}
    return {(x + dx, y + dy) for x, y in core for dx, dy in r}


def overlap(a, b, grid=300):
    """Intersection over union of two silhouettes, each moved and scaled (uniformly) so that its
    bounding box starts at 0 and is `grid` cells wide; and each one's height / width."""
    def norm(s):
        xs, ys = [p[0] for p in s], [p[1] for p in s]
        bx, by, bw = min(xs), min(ys), max(xs) - min(xs) + 1
        return {(int((x - bx) * grid / bw), int((y - by) * grid / bw)) for x, y in s}, (max(ys) - by + 1) / bw
    (na, ra), (nb, rb) = norm(a), norm(b)
    return len(na & nb) / len(na | nb), ra, rb


# the accordion at 200 mT: the viewer's side view against the strip picture (mf_plot_shapes) of
# the same row; both in the strip frame (x right, y up)
pat = os.path.join(src, "patterns", "accordion4.xml")
shape_png = os.path.join(work, "accordion-200.png")
rc, so, se = run("simulate", pat, "--shape", shape_png, "--at", "200", "-q")
check(rc == 0, f"simulate --shape at 200 mT: {rc} {se!r}")
bad = B.load("file://" + os.path.join(work, "accordion.html") + "#step=last&view=side")
check(not bad and "B = 200.00 mT" in (B.eval("document.getElementById('info').textContent") or ""),
      f"the accordion's last step is 200 mT: {bad}")
view_png = os.path.join(work, "accordion-side.png")
B.eval("document.getElementById('path').style.display = 'none'")   # the fold-angle plot over the scene
B.screenshot(view_png)
if rc == 0:
    ref = read_png(shape_png)
    # the picture's drawing: below the title, above the magnetization key, left of the legend;
    # the page's: below the bar, above the legend, left of the triad and the field arrows
    s_ref = silhouette(ref, 0, len(ref[0]) // 3 - 250, 70, len(ref) - 60)
    s_view = silhouette(read_png(view_png), 0, W - 200, 70, H - 40)
    iou, r_ref, r_view = overlap(s_ref, s_view)
    print(f"accordion at 200 mT: silhouette overlap {iou:.3f} (height / width {r_ref:.3f} picture, {r_view:.3f} viewer)")
    check(iou >= 0.90, f"the viewer's side view of the accordion at 200 mT overlaps the strip picture: {iou:.3f}")

# the FE pages colour by the von Mises stress too (#colour=scalar): they run clean, the legend says so
for name in ("accordion-fe",):
    bad = B.load("file://" + os.path.join(work, name + ".html") + "#step=last&colour=scalar")
    status = B.eval("document.getElementById('status').textContent") or ""
    legend = B.eval("document.getElementById('legend').textContent") or ""
    check(status.startswith("ok ") and not bad and "von Mises stress" in legend and "kPa" in legend,
          f"{name} #colour=scalar: {status!r} {bad[:3]} {legend!r}")

# the 3D FE: a short clamped magnetic rod (8 x 1 x 2 mm) in one layer of tetrahedra, its surface
rod = T.write("rod.xml", """<pattern version="1" name="short rod" units="mm">
  <material id="m" model="neo-hookean" E="900000" nu="0.3" remanence="100000" density="1000"/>
  <strip length="8" thickness="1" width="2" material="m" magnetization="1 0"><clamp at="start"/></strip>
  <field direction="0 1" sweep="0 10 10"/>
</pattern>
""")
sizes["rod-fe3d"] = page("rod-fe3d", rod, "--engine", "fe", "--dim", "3", "--layers", "1", mv=False)
bad = B.load("file://" + os.path.join(work, "rod-fe3d.html") + "#step=last&colour=scalar")
check(not bad and (B.eval("document.getElementById('status').textContent") or "").startswith("ok "),
      f"rod-fe3d #colour=scalar runs clean: {bad[:3]}")
# a small page: the Miura sheet's 21 steps stay well under 200 kB
check(0 < sizes["miura"] < 200_000, f"the Miura sheet's page is {sizes['miura']} bytes")

B.close()
# the option's output kind: .html only, checked before solving
rc, so, se = run("simulate", os.path.join(src, "patterns", "accordion4.xml"), "--html", os.path.join(work, "v.png"))
check(rc != 0 and "--html" in se and ".html" in se, f"--html with a .png name is refused: {rc} {se!r}")
sys.exit(T.done())
