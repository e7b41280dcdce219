#!/bin/sh
# magfold's 3D FE engine and legacy FEniCS (DOLFIN 2019.2, bench/fenics/setup.sh) on the rod of
# fe3d.rod (L/h = 40, w = 2 h, nu = 0.3, P2 tetrahedra on the same mesh, F-based Zeeman energy,
# Lambda = 1, 2, 5, 10; docs/fe3d.md "FEniCS side by side"), one after the other on one core each.
# usage: bench/fenics/compare3d.sh [BUILD_DIR] [WORK_DIR]
set -e
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
build=${1:-$src/build}
work=${2:-$(mktemp -d /tmp/magfold-fenics3d.XXXXXX)}
mkdir -p "$work"
py=/usr/bin/python3   # Debian's python with python3-dolfin
$py -c "import dolfin" 2>/dev/null || { echo "compare3d.sh: python3-dolfin missing: run bench/fenics/setup.sh" >&2; exit 2; }
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
echo "machine load: $(uptime | sed 's/.*load average: //')"
"$build/bench/bench_fe3d" export "$work"
for lu in mumps umfpack; do
  $py "$here/fe3d_problem.py" "$work/rod3d.problem" "$work/rod3d.$lu" $lu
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
                rows = [[float(v) for v in next(f).split()] for _ in range(int(t[1]))]
                break
            d[t[0]] = t[1]
    return d, rows
a, ra = read(f"{work}/rod3d.magfold")
print()
print("| code | DoFs | Newton its | sweep wall (s) | sweep CPU (s) | largest tip difference (x/L, y/L) |")
print("|---|---|---|---|---|---|")
print(f"| magfold | {a['dofs']} | {a['newton']} ({a['factorizations']} factorisations) | {float(a['wall']):.2f} | {float(a['cpu']):.2f} | |")
for lu in ("mumps", "umfpack"):
    b, rb = read(f"{work}/rod3d.{lu}")
    dx = max(abs(r1[1] - r2[1]) for r1, r2 in zip(ra, rb))
    dy = max(abs(r1[2] - r2[2]) for r1, r2 in zip(ra, rb))
    print(f"| FEniCS, {lu} | {b['dofs']} | {b['newton']} | {float(b['wall']):.2f} | {float(b['cpu']):.2f} | {dx:.1e}, {dy:.1e} |")
    print(f"| ratio FEniCS / magfold | | | {float(b['wall']) / float(a['wall']):.1f}x | {float(b['cpu']) / float(a['cpu']):.1f}x | |")
print()
print("B (mT): tip x/L, y/L  magfold | FEniCS mumps | FEniCS umfpack")
rm = read(f"{work}/rod3d.mumps")[1]
ru = read(f"{work}/rod3d.umfpack")[1]
for r1, r2, r3 in zip(ra, rm, ru):
    print("  %7.4f  %.6f %.6f | %.6f %.6f | %.6f %.6f" % (r1[0] * 1e3, r1[1], r1[2], r2[1], r2[2], r3[1], r3[2]))
PY
