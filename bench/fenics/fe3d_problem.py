#!/usr/bin/python3
"""The rod of magfold's fe3d.rod in legacy FEniCS (DOLFIN 2019.2), for bench/fenics/compare3d.sh.

usage: /usr/bin/python3 fe3d_problem.py DIR/rod3d.problem DIR/rod3d.fenics [mumps|umfpack]

Reads the problem written by `bench_fe3d export DIR`: the corner mesh of magfold's TET10 mesh
(gmsh's second order with straight edges, so P2 on these tetrahedra is magfold's space), the
neo-Hookean material (C10, K), the remanence M along x, the fields B along y and, per field, the
scale of magfold's convergence test at its converged state. Formulation as magfold's
(docs/fe3d.md): displacement form,

    Pi = int [ C10 (J^-2/3 I1 - 3) + K/2 (J - 1)^2 - (F M) . B ] dV,

P2 displacements, degree-5 quadrature (magfold: its 14-point degree-5 rule), residual and
Jacobian by UFL differentiation, the face x = 0 clamped. Newton with full steps from the previous
field's state, LU by MUMPS (default) or UMFPACK through PETSc, stopping at magfold's criterion:
max over free DoFs |R_i| <= tol x scale (scale = magfold's max_i sum_e |R_e,i| + 1e-5 G h^2 at
the converged state, written by bench_fe3d). A field step that does not converge in 40
iterations (or gives a non-finite residual) is halved. Observables: the end face's mean
displacement (magfold's tip point is the same functional: TRI6 weights, exact for P2).
Writes DIR/rod3d.fenics: dofs, Newton iterations, wall and CPU time of the sweep (form compilation
excluded, done before), and per field B, tip x/L, y/L.
"""
import math
import sys
import time

import dolfin as df

df.set_log_level(df.LogLevel.WARNING)
df.parameters["form_compiler"]["cpp_optimize"] = True
df.parameters["form_compiler"]["cpp_optimize_flags"] = "-O2"
df.parameters["form_compiler"]["quadrature_degree"] = 5


def read_problem(path):
    P = {}
    with open(path) as f:
        lines = [ln for ln in f.read().splitlines() if ln and not ln.startswith("#")]
    it = iter(lines)
    for ln in it:
        key, *rest = ln.split()
        if key in ("length", "thickness", "width", "tol"):
            P[key] = float(rest[0])
        elif key == "material":
            P["C10"], P["K"], P["M"] = (float(v) for v in rest)
        elif key == "fields":
            P["fields"] = [tuple(float(v) for v in next(it).split()) for _ in range(int(rest[0]))]
        elif key == "vertices":
            P["xyz"] = [tuple(float(v) for v in next(it).split()) for _ in range(int(rest[0]))]
        elif key == "tetrahedra":
            P["tets"] = [tuple(int(v) for v in next(it).split()) for _ in range(int(rest[0]))]
    return P


def build_mesh(P):
    mesh = df.Mesh()
    ed = df.MeshEditor()
    ed.open(mesh, "tetrahedron", 3, 3)
    ed.init_vertices(len(P["xyz"]))
    ed.init_cells(len(P["tets"]))
    for i, x in enumerate(P["xyz"]):
        ed.add_vertex(i, list(x))
    for c, t in enumerate(P["tets"]):
        ed.add_cell(c, list(t))
    ed.close()
    return mesh


def main():
    P = read_problem(sys.argv[1])
    lu = sys.argv[3] if len(sys.argv) > 3 else "mumps"
    L = P["length"]
    mesh = build_mesh(P)
    V = df.VectorFunctionSpace(mesh, "CG", 2)
    u, du, v = df.Function(V), df.TrialFunction(V), df.TestFunction(V)
    bc = df.DirichletBC(V, df.Constant((0, 0, 0)), "on_boundary && near(x[0], 0.0, 1e-9)")
    ends = df.MeshFunction("size_t", mesh, 2, 0)
    df.CompiledSubDomain("on_boundary && near(x[0], L, 1e-9)", L=L).mark(ends, 1)
    ds = df.Measure("ds", domain=mesh, subdomain_data=ends)
    Bc = df.Constant(0.0)
    C10, K = df.Constant(P["C10"]), df.Constant(P["K"])
    Mv = df.Constant((P["M"], 0.0, 0.0))
    F = df.Identity(3) + df.grad(u)
    J = df.det(F)
    I1 = df.tr(F.T * F)
    W = C10 * (J ** (-2.0 / 3.0) * I1 - 3) + K / 2 * (J - 1) ** 2 - df.dot(F * Mv, df.as_vector((0.0, Bc, 0.0)))
    Pi = W * df.dx
    R = df.derivative(Pi, u, v)
    Jac = df.derivative(R, u, du)
    bc0 = df.DirichletBC(bc)
    bc0.homogenize()
    solver = df.PETScLUSolver(lu)
    A, b = df.PETScMatrix(), df.PETScVector()
    area = df.assemble(df.Constant(1.0) * ds(1))
    tol = P["tol"]

    def newton(scale):
        """Newton at the current field from u; iterations, or None (then u is restored)"""
        u0 = u.vector().copy()
        for it in range(41):
            ta = time.process_time()
            df.assemble_system(Jac, -R, [bc0], A_tensor=A, b_tensor=b)
            cost[0] += time.process_time() - ta
            r = b.norm("linf")
            if not math.isfinite(r):
                break
            if r <= tol * scale:
                return it
            if it == 40:
                break
            ts = time.process_time()
            solver.solve(A, dU.vector(), b)
            cost[1] += time.process_time() - ts
            u.vector().axpy(1.0, dU.vector())
        u.vector()[:] = u0
        return None

    dU = df.Function(V)
    cost = [0.0, 0.0]  # CPU s in assemble_system, in the LU solves (factorisation included)
    # form compilation (JIT) before the clock starts
    tj = time.time()
    df.assemble_system(Jac, -R, [bc0], A_tensor=A, b_tensor=b)
    df.assemble(u[0] * ds(1))
    t_jit = time.time() - tj
    t0, c0 = time.time(), time.process_time()
    its, rows, Bcur, per_row = 0, [], 0.0, []
    for B, scale in P["fields"]:
        step, n_row, halvings = B - Bcur, 0, 0
        while Bcur < B:
            Bt = min(B, Bcur + step)
            Bc.assign(Bt)
            n = newton(scale)
            if n is None:
                step /= 2
                halvings += 1
                if step < 1e-6 * B:
                    raise RuntimeError("no convergence towards B = %g" % B)
                continue
            its += n
            n_row += n
            Bcur = Bt
        per_row.append("%d%s" % (n_row, " (%d halvings)" % halvings if halvings else ""))
        tip = [df.assemble(u[k] * ds(1)) / area for k in range(2)]
        rows.append((B, (L + tip[0]) / L, tip[1] / L))  # magfold's tip: (L, 0) + the mean displacement
    t1, c1 = time.time(), time.process_time()
    with open(sys.argv[2], "w") as f:
        f.write("dofs %d\nnewton %d\nwall %.4f\ncpu %.4f\nlu %s\nrows %d\n" % (V.dim(), its, t1 - t0, c1 - c0, lu, len(rows)))
        for r in rows:
            f.write("%.9g %.9g %.9g\n" % r)
    print("FEniCS (%s): %d DoFs, %d Newton iterations (per field: %s), %.2f s wall, %.2f s CPU (assembly %.2f, LU %.2f; "
          "form compilation %.1f s, not counted)" % (lu, V.dim(), its, ", ".join(per_row), t1 - t0, c1 - c0, cost[0],
                                                      cost[1], t_jit))


if __name__ == "__main__":
    main()
