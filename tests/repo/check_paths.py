#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Fails when a tracked file refers to a path outside the repository.

A clone of magfold must build, test and read its documentation with nothing beside it,
so no tracked file may name
  * the `shared` folder beside the repository (up one level, or its subfolders data,
    seed, reference and hooks), or
  * an absolute path of a machine (a slash and two or more components, a home-relative
    path, a Windows drive path),
except the system paths in ALLOWED below, each of which is the same on every Debian
machine magfold supports. Lines of this file that hold the patterns and the self-test's
examples end with the marker EXAMPLE and are not scanned; nothing else is exempt.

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
SELF = "tests/repo/check_paths.py"
EXAMPLE = "# path" + "-check: example"
ALLOWED = [
    r"/usr/bin/env\b",            # shebang lines  # path-check: example
    r"/bin/sh\b",                 # shebang lines  # path-check: example
    r"/usr/bin/python3\b",        # bench/fenics: Debian's python with python3-dolfin  # path-check: example
    r"/usr/lib/\$\{",             # CMake: /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/...  # path-check: example
    r"/dev/(null|stdout|stderr|stdin|fd)\b",  # kernel interfaces, the same everywhere  # path-check: example
    r"/proc/(self|meminfo)\b",    # /proc/self/exe, /proc/self/status, /proc/meminfo  # path-check: example
    r"/tmp/[\w.+-]*XXXXXX",       # mktemp templates  # path-check: example
]
ALLOWED_RE = [re.compile(a) for a in ALLOWED]

# ../shared, or the shared folder's own subfolders and files named without it  # path-check: example
SHARED_RE = re.compile(r"\.\./shared\b|(?<![\w.-])shared/(?:data|seed|reference|hooks|DESIGN\.md|STYLE\.md|README\.md)")  # path-check: example
# an absolute path: a slash not preceded by a word character, a dot, a closing brace or
# parenthesis, a colon or another slash (so not a relative path, a CMake variable's
# tail, a ratio or a URL), then two or more path components
ABS_RE = re.compile(r"(?<![\w.~:/\\})\]>-])/[A-Za-z_][\w.+-]*/[\w.+${}-]+")  # path-check: example
HOME_RE = re.compile(r"(?<![\w.-])~/[\w.-]+")  # path-check: example
WIN_RE = re.compile(r"(?<![\w%\\])[A-Z]:\\\\?[A-Za-z][\w.-]*\\")  # path-check: example


def scan_text(text, examples=False):
    """Yields (line number, what) for every reference to a path outside the repository;
    with examples, lines that end with the EXAMPLE marker are skipped."""
    for n, line in enumerate(text.splitlines(), 1):
        if examples and line.endswith(EXAMPLE):
            continue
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
    must = [
        "see ../shared/reference/x.csv",  # path-check: example
        "read \"/work/shared/data/a.csv\"",  # path-check: example
        "in shared/data/README.md",  # path-check: example
        "/home/user/magfold/patterns",  # path-check: example
        "cd /root/p",  # path-check: example
        "~/magfold/build",  # path-check: example
        "C:\\magfold\\build",  # path-check: example
        "/opt/data/x.csv",  # path-check: example
        "snprintf(p, n, \"%s/../shared/r.csv\", dir)",  # path-check: example
    ]
    ok = [
        "#!/usr/bin/env python3",  # path-check: example
        "#!/bin/sh",  # path-check: example
        ">/dev/null 2>&1",  # path-check: example
        "readlink(\"/proc/self/exe\")",  # path-check: example
        "-o /dev/stdout",  # path-check: example
        "fopen(\"/proc/meminfo\")",  # path-check: example
        "${CMAKE_SOURCE_DIR}/tests/common",  # path-check: example
        "$(PROJECT)/docs/data/a.csv",  # path-check: example
        "docs/data/README.md",  # path-check: example
        "https://github.com/owner/repo/tree/main",  # path-check: example
        "E / (1 - nu^2)",  # path-check: example
        "1/N^2, kg/m^3, mT/s",  # path-check: example
        "\"/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/openblas-serial\"",  # path-check: example
        "mktemp -d /tmp/x.XXXXXX",  # path-check: example
        "a shared machine",  # path-check: example
        "the shared edges",  # path-check: example
        "(F/L)/2",  # path-check: example
        "printf(\"%s:\\n\", s)",  # path-check: example
    ]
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
        for n, what in scan_text(data.decode("utf-8", "replace"), f == SELF):
            print("%s:%d: refers to a path outside the repository: %s" % (f, n, what))
            bad += 1
    print("%d file(s) scanned, %d reference(s) to paths outside the repository" % (len(files), bad))
    return 1 if bad or not files else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
