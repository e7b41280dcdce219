#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Fails when a tracked file refers to a path outside the repository.

A clone of magfold must build, test and read its documentation with nothing beside it,
so no tracked file may name
  * the parent folder's `shared` directory (`../shared`, `shared/data`, ...), or
  * an absolute path of a machine (`/<word>/<word>...`, `~/...`, `C:\\...`),
except the system paths in ALLOWED below, each of which is the same on every Debian
machine magfold supports.

    check_paths.py [ROOT]      scan the files `git ls-files` lists in ROOT (every file
                               under ROOT when ROOT is not a git work tree)
    check_paths.py --self-test check that the scanner flags what it must and only that
Exit status 0 when no file refers to a path outside the repository.
"""
import os
import re
import subprocess
import sys

# What legitimately stays absolute: each entry is a regular expression matched at the
# start of an absolute path found in a file.
ALLOWED = [
    r"/usr/bin/env\b",            # shebang lines
    r"/bin/sh\b",                 # shebang lines
    r"/usr/bin/python3\b",        # bench/fenics: Debian's python with python3-dolfin
    r"/usr/lib/\$\{",             # CMake: /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/...
    r"/dev/null\b",
    r"/proc/self/exe\b",          # cli/main.c: where the running binary is
    r"/tmp/[\w.+-]*XXXXXX",       # mktemp templates
]
ALLOWED_RE = [re.compile(a) for a in ALLOWED]

# ../shared, or the shared folder's own subfolders and files named without it
SHARED_RE = re.compile(r"\.\./shared\b|(?<![\w.-])shared/(?:data|seed|reference|hooks|DESIGN\.md|STYLE\.md|README\.md)")
# an absolute path: a slash not preceded by a word character, a dot, a closing brace or
# parenthesis, a colon or another slash (so not a relative path, a CMake variable's
# tail, a ratio or a URL), then two or more path components
ABS_RE = re.compile(r"(?<![\w.~:/\\})\]>-])/[A-Za-z_][\w.+-]*/[\w.+${}-]+")
HOME_RE = re.compile(r"(?<![\w.-])~/[\w.-]+")
WIN_RE = re.compile(r"(?<![\w%\\])[A-Z]:\\\\?[A-Za-z][\w.-]*\\")   # C:\dir\...


def scan_text(text):
    """Yields (line number, what) for every reference to a path outside the repository."""
    for n, line in enumerate(text.splitlines(), 1):
        for m in SHARED_RE.finditer(line):
            yield n, m.group(0)
        for m in ABS_RE.finditer(line):
            if not any(a.match(line, m.start()) for a in ALLOWED_RE):
                yield n, m.group(0)
        for r in (HOME_RE, WIN_RE):
            for m in r.finditer(line):
                yield n, m.group(0)


def tracked_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True,
                             capture_output=True).stdout
        return [f for f in out.decode().split("\0") if f]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if x != ".git" and not x.startswith("build")]
            files += [os.path.relpath(os.path.join(d, x), root) for x in names]
        return files


def self_test():
    must = ["see ../shared/reference/x.csv", "read \"/work/shared/data/a.csv\"",
            "in shared/data/README.md", "/home/user/magfold/patterns", "cd /root/p",
            "~/magfold/build", "C:\\magfold\\build", "/opt/data/x.csv",
            "snprintf(p, n, \"%s/../shared/r.csv\", dir)"]
    ok = ["#!/usr/bin/env python3", "#!/bin/sh", ">/dev/null 2>&1", "readlink(\"/proc/self/exe\")",
          "${CMAKE_SOURCE_DIR}/tests/unit", "$(PROJECT)/docs/data/a.csv", "docs/data/README.md",
          "https://github.com/owner/repo/tree/main", "E / (1 - nu^2)", "1/N^2, kg/m^3, mT/s",
          "\"/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/openblas-serial\"", "mktemp -d /tmp/x.XXXXXX",
          "a shared machine", "the shared edges", "(F/L)/2", "printf(\"%s:\\n\", s)"]
    bad = 0
    for s in must:
        if not list(scan_text(s)):
            print("FAIL  not flagged: %r" % s)
            bad += 1
    for s in ok:
        hits = list(scan_text(s))
        if hits:
            print("FAIL  flagged %r in %r" % (hits[0][1], s))
            bad += 1
    print("%d of %d self-test cases wrong" % (bad, len(must) + len(ok)))
    return 1 if bad else 0


def main(argv):
    if len(argv) > 1 and argv[1] == "--self-test":
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    files = tracked_files(root)
    bad = 0
    for f in files:
        try:
            with open(os.path.join(root, f), "rb") as h:
                data = h.read()
        except OSError:
            continue
        if b"\0" in data[:8192]:
            continue                                   # binary (images)
        for n, what in scan_text(data.decode("utf-8", "replace")):
            print("%s:%d: refers to a path outside the repository: %s" % (f, n, what))
            bad += 1
    print("%d file(s) scanned, %d reference(s) to paths outside the repository" % (len(files), bad))
    return 1 if bad or not files else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
