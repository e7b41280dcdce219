#!/usr/bin/env python3
"""Progress on everything long: with stderr on a terminal (a pseudo-terminal here) simulate,
fit, diagnose, design and mesh show what they do, k/N or k, the elapsed time and, where the
end is known, an estimate of what is left; with -q, or with stderr not a terminal, nothing.
usage: test_progress.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import pty
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check, run = T.check, T.run
acc4 = os.path.join(T.src, "patterns", "accordion4.xml")


def on_terminal(*args):
    """Run magfold with stderr on a pseudo-terminal: (exit code, what the terminal showed)."""
    master, slave = pty.openpty()
    p = subprocess.Popen([T.magfold, *args], cwd=T.work, stdout=subprocess.DEVNULL, stderr=slave, stdin=subprocess.DEVNULL)
    os.close(slave)
    shown = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:
            break
        if not chunk:
            break
        shown += chunk
    os.close(master)
    return p.wait(timeout=600), shown.decode(errors="replace")


rc, so, se = run("synth", acc4, "--effect", "gravity=9.81,90", "--noise", "0.3", "--field", "0:100:20", "-o", "rec.csv")
check(rc == 0, f"synth ({se.strip()})")
cases = [
    (["simulate", acc4, "--engine", "fe", "--field", "0:40:10"], r"field \(FE\) (\d+)/5 \((\d+\.\d) s(, about [\d.]+ s left)?\)"),
    (["fit", acc4, "rec.csv", "--param", "E"], r"LM iteration (\d+) \((\d+\.\d) s\)"),
    (["diagnose", acc4, "rec.csv", "--try", "gravity,crease-stiffness"], r"candidate fits (\d+)/(\d+) \((\d+\.\d) s"),
    (["design", acc4, "--target", "fold1=10", "--field", "60"], r"design iteration (\d+) \((\d+\.\d) s\)"),
    (["mesh", acc4, "-o", "m.msh"], r"meshing pass \(of at most\) (\d)/5 \((\d+\.\d) s"),
]
for args, pattern in cases:
    rc, shown = on_terminal(*args)
    check(rc in (0, 4) and re.search(pattern, shown) is not None, f"{args[0]} on a terminal shows /{pattern}/ (exit {rc}: {shown[-300:]!r})")
    rc, shown = on_terminal(*args, "-q")
    check(rc in (0, 4) and "\r" not in shown, f"{args[0]} -q on a terminal shows no progress ({shown[-200:]!r})")
    rc, so, se = run(*args)
    check(rc in (0, 4) and "\r" not in se, f"{args[0]} with stderr not a terminal shows no progress ({se[-200:]!r})")
# the estimate: a sweep of known length says what is left
rc, shown = on_terminal("simulate", acc4, "--engine", "fe", "--field", "0:100:5")
check(re.search(r"field \(FE\) \d+/21 \([\d.]+ s, about [\d.]+ s left\)", shown) is not None, f"the FE sweep estimates what is left ({shown[-200:]!r})")

sys.exit(T.done())
