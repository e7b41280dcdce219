#!/bin/sh
# magfold's FE engine and legacy FEniCS (DOLFIN 2019.2, bench/fenics/setup.sh) side by side on
# the same two problems, same meshes, same formulation (docs/fe.md "FEniCS side by side"):
#   accordion4  the four-segment accordion, Table 3 density, gravity then 21 fields 0..200 mT
#   rod         slender hard-magnetic rod L/h = 30 (as fe.elastica, phi = 90 deg) to Lambda = 10
# usage: bench/fenics/compare.sh [BUILD_DIR] [WORK_DIR]    (one core each, run one after the other)
set -e
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
build=${1:-$src/build}
work=${2:-$(mktemp -d /tmp/magfold-fenics.XXXXXX)}
mkdir -p "$work"
py=/usr/bin/python3   # Debian's python with python3-dolfin, not a pyenv one on PATH
$py -c "import dolfin" 2>/dev/null || { echo "compare.sh: python3-dolfin missing: run bench/fenics/setup.sh" >&2; exit 2; }
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
echo "machine load: $(uptime | sed 's/.*load average: //')"
"$build/bench/bench_fe" --export "$work" "$src"
for p in accordion4 rod; do
  $py "$here/fe_problem.py" "$work/$p.problem" "$work/$p.fenics"
done
echo "machine load: $(uptime | sed 's/.*load average: //')"
$py - "$work" <<'PY'
import sys
work = sys.argv[1]
def read(path):
    d, rows = {}, []
    with open(path) as f:
        for ln in f:
            t = ln.split()
            if t[0] == "rows":
                n = int(t[1])
                rows = [[float(v) for v in next(f).split()] for _ in range(n)]
                break
            d[t[0]] = float(t[1])
    return d, rows
print()
print("| problem | code | DoFs | Newton its | wall (s) | CPU (s) | largest difference |")
print("|---|---|---|---|---|---|---|")
for p, what in (("accordion4", "fold angles"), ("rod", "tip angle")):
    a, ra = read(f"{work}/{p}.magfold")
    b, rb = read(f"{work}/{p}.fenics")
    diff = max(abs(x - y) for r1, r2 in zip(ra, rb) for x, y in zip(r1[1:], r2[1:]))
    print(f"| {p} | magfold | {int(a['dofs'])} | {int(a['newton'])} ({int(a['factorizations'])} factorisations) | {a['wall']:.2f} | {a['cpu']:.2f} | |")
    print(f"| {p} | FEniCS | {int(b['dofs'])} | {int(b['newton'])} | {b['wall']:.2f} | {b['cpu']:.2f} | {what}: {diff:.2e} deg |")
    print(f"| {p} | ratio | | | {b['wall'] / a['wall']:.1f}x | {b['cpu'] / a['cpu']:.1f}x | |")
print()
for p in ("accordion4", "rod"):
    a, ra = read(f"{work}/{p}.magfold")
    b, rb = read(f"{work}/{p}.fenics")
    print(p, "(B mT: magfold / FEniCS, deg)")
    for r1, r2 in zip(ra, rb):
        if p == "accordion4" and round(r1[0] * 1e3) % 50:
            continue
        print("  %7.3f  " % (r1[0] * 1e3) + "  ".join("%9.4f / %9.4f" % (x, y) for x, y in zip(r1[1:], r2[1:])))
PY
