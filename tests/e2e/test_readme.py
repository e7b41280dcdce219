#!/usr/bin/env python3
"""The README is tested: every command its tour shows runs here, in order, and every output
line it quotes appears in what the command printed, in the same order and to the digits shown.
"..." in a quoted line stands for any text; times (a number followed by " s" or " ms", and
the percentages of a time) vary from run to run and are compared as "<time>". A README that goes stale fails this test.
usage: test_readme.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import re
import shlex
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check = T.check
src, work = T.src, T.work
build = os.path.dirname(os.path.abspath(T.magfold))
for d in ("patterns", "docs", "tests"):           # the README's relative paths, from the work folder
    link = os.path.join(work, d)
    if not os.path.lexists(link):
        os.symlink(os.path.join(src, d), link)

TIME = re.compile(r"\d+(\.\d+)? (s|ms)\b|\(\d+ %\)")   # times, and shares of a time


def blocks(text):
    """(commands, quoted output lines) of each code block of the tour that runs magfold."""
    out, bodies, cur = [], [], None
    for ln in text.split("\n"):
        if ln.startswith("```"):
            if cur is None:
                cur = []
            else:
                bodies.append(cur)
                cur = None
        elif cur is not None:
            cur.append(ln)
    for lines in bodies:
        if not lines:
            continue
        if lines[0].startswith("magfold demo:"):   # the demo's output, shown without its prompt
            lines = ["$ magfold demo"] + lines
        if not lines[0].startswith("$ "):
            continue
        if not any(ln.startswith(("$ magfold ", "$ build/bench/")) for ln in lines):
            continue
        out.append(lines)
    return out


def matcher(line):
    parts = [re.escape(TIME.sub("<time>", p)) for p in line.rstrip().split("...")]
    return re.compile(r"\s*" + ".*".join(parts).strip() + r"\s*$") if line.strip() != "..." else None


def run_block(lines):
    printed, commands = [], []
    for ln in lines:
        if not ln.startswith("$ "):
            continue
        args = shlex.split(ln[2:])
        if args[0] == "magfold":
            args[0] = T.magfold
        elif args[0].startswith("build/"):
            args[0] = os.path.join(build, args[0][len("build/"):])
        if "miura-patched.xml" in args and not os.path.exists(os.path.join(work, "miura-patched.xml")):
            # the README's "patches added in the XML": the edit tests/e2e/test_miura_svg.py makes
            subprocess.run([sys.executable, os.path.join(src, "tests", "e2e", "test_miura_svg.py"), T.magfold, src, work],
                           capture_output=True, text=True)
        p = subprocess.run(args, cwd=work, capture_output=True, text=True, timeout=1800)
        commands.append((ln, p.returncode))
        printed += (p.stdout + p.stderr).splitlines()
    return commands, [TIME.sub("<time>", x.rstrip()) for x in printed]


with open(os.path.join(src, "README.md")) as f:
    readme = f.read()
n_quoted = 0
for lines in blocks(readme):
    commands, printed = run_block(lines)
    for cmd, rc in commands:
        check(rc in (0, 4) if "design" in cmd else rc == 0, f"README command exits 0: {cmd} (got {rc})")
    at = 0
    for ln in lines:
        if ln.startswith("$ ") or not ln.strip():
            continue
        m = matcher(ln)
        if m is None:
            continue
        n_quoted += 1
        # a quoted line that starts with "..." continues the line quoted before it (a long
        # printed line shown in pieces): it may match that same printed line
        start = max(at - 1, 0) if ln.lstrip().startswith("...") else at
        k = next((i for i in range(start, len(printed)) if m.match(printed[i])), None)
        check(k is not None, f"README line printed by '{commands[-1][0]}':\n    {ln}\n  not found in order in:\n    "
                             + "\n    ".join(printed[at:at + 12]))
        if k is not None:
            at = k + 1
print(f"{n_quoted} quoted output lines checked")
check(n_quoted >= 50, f"the tour's quoted lines were found ({n_quoted}; the README quotes over 50)")
sys.exit(T.done())
