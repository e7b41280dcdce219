#!/usr/bin/python3
"""The same FE problem as magfold's FE engine, in legacy FEniCS (DOLFIN 2019.2), for bench/fenics.

usage: /usr/bin/python3 fe_problem.py NAME.problem NAME.fenics

Reads a problem written by `bench_fe --export DIR` (the mesh's corner nodes and triangles,
materials, fixed displacement DoFs, gravity, field direction and the sweep) and solves it with
the formulation of docs/fe.md: plane strain, P2 displacements / continuous P1 pressure
(Taylor-Hood, perturbed Lagrangian), Mooney-Rivlin / neo-Hookean with the isochoric split and
the 3D invariants of F = diag(F2, 1),

    Pi = w int [ W_dev(F) + p (J - 1) - p^2 / (2 K) - (F M) . B - rho g . u ] dA,

residual and Jacobian by UFL differentiation, degree-4 quadrature (magfold: 6-point degree 4),
Newton with UMFPACK (DOLFIN's NewtonSolver, full steps), each field started from the previous
converged state, a failed step halved. Load path as magfold's: gravity in two steps (1/2, 1) at
B = 0, then the fields. Observables as magfold's: fold k = theta_b - theta_a with theta_i the
Procrustes rotation of segment i, tip angle = rotation of the end face.
Writes NAME.fenics: dofs, Newton iterations, wall and CPU time of the sweep, and per field
B, the folds (deg) and the tip angle (deg).
"""
import math
import sys
import time

import dolfin as df

df.set_log_level(df.LogLevel.WARNING)
df.parameters["form_compiler"]["cpp_optimize"] = True
df.parameters["form_compiler"]["cpp_optimize_flags"] = "-O2"


def read_problem(path):
    with open(path) as f:
        lines = [ln for ln in f.read().splitlines() if ln and not ln.startswith("#")]
    it = iter(lines)
    P = {}
    while True:
        try:
            ln = next(it)
        except StopIteration:
            break
        key, *rest = ln.split()
        if key in ("width", "thickness", "length"):
            P[key] = float(rest[0])
        elif key in ("gravity", "field_dir"):
            P[key] = [float(v) for v in rest]
        elif key == "fields":
            P["fields"] = [float(v) for v in rest[1:]]
        elif key == "materials":
            P["materials"] = [[float(v) for v in next(it).split()] for _ in range(int(rest[0]))]
        elif key == "nodes":
            P["xy"] = [tuple(float(v) for v in next(it).split()) for _ in range(int(rest[0]))]
        elif key == "elements":
            P["elements"] = [[int(v) for v in next(it).split()] for _ in range(int(rest[0]))]
        elif key == "fixed":
            P["fixed"] = [int(next(it)) for _ in range(int(rest[0]))]
    return P


def build_mesh(P):
    corners = sorted({n for e in P["elements"] for n in e[:3]})
    vid = {n: i for i, n in enumerate(corners)}
    mesh = df.Mesh()
    ed = df.MeshEditor()
    ed.open(mesh, "triangle", 2, 2)
    ed.init_vertices(len(corners))
    for n in corners:
        ed.add_vertex(vid[n], df.Point(*P["xy"][n]))
    ed.init_cells(len(P["elements"]))
    for c, e in enumerate(P["elements"]):
        ed.add_cell(c, [vid[e[0]], vid[e[1]], vid[e[2]]])
    ed.close()
    mat = df.MeshFunction("size_t", mesh, 2, 0)
    seg = df.MeshFunction("size_t", mesh, 2, 0)
    for c, e in enumerate(P["elements"]):   # cells keep the order of add_cell
        mat[c] = e[6]
        seg[c] = e[7] + 1                   # 0: no segment
    return mesh, mat, seg


def cellwise(mesh, mat, values):
    V0 = df.FunctionSpace(mesh, "DG", 0)
    f = df.Function(V0)
    dm = V0.dofmap()
    arr = f.vector().get_local()
    for c in range(mesh.num_cells()):
        arr[dm.cell_dofs(c)[0]] = values[mat[c]]
    f.vector().set_local(arr)
    f.vector().apply("insert")
    return f


def main():
    src, out = sys.argv[1], sys.argv[2]
    P = read_problem(src)
    mesh, mat, seg = build_mesh(P)
    xs = [P["xy"][n][0] for n in range(len(P["xy"]))]
    # the fixed DoFs of magfold's problem are the clamp at x = 0, both components
    fixed = set(P["fixed"])
    xmin = min(xs)
    atx0 = {n for e in P["elements"] for n in e[:6] if abs(P["xy"][n][0] - xmin) < 1e-12}
    assert fixed == {2 * n + c for n in atx0 for c in (0, 1)}, "fixed DoFs are not the x = 0 clamp"

    Ve = df.VectorElement("CG", mesh.ufl_cell(), 2)
    Qe = df.FiniteElement("CG", mesh.ufl_cell(), 1)
    W = df.FunctionSpace(mesh, df.MixedElement([Ve, Qe]))
    bc = df.DirichletBC(W.sub(0), df.Constant((0.0, 0.0)), "on_boundary && near(x[0], %r, 1e-12)" % xmin)
    nbc = len(bc.get_boundary_values())
    assert nbc == len(fixed), "DirichletBC fixes %d DoFs, magfold %d" % (nbc, len(fixed))

    m = P["materials"]
    C10 = cellwise(mesh, mat, [q[1] for q in m])
    C01 = cellwise(mesh, mat, [q[2] for q in m])
    K = cellwise(mesh, mat, [q[3] for q in m])
    rho = cellwise(mesh, mat, [q[4] for q in m])
    Mv = df.as_vector([cellwise(mesh, mat, [q[5] for q in m]), cellwise(mesh, mat, [q[6] for q in m])])
    Bv = df.Constant((0.0, 0.0))
    gv = df.Constant((0.0, 0.0))
    w = P["width"]

    wf = df.Function(W)
    u, p = df.split(wf)
    F = df.Identity(2) + df.grad(u)
    C = F.T * F
    J = df.det(F)
    I1 = df.tr(C) + 1.0
    I2 = 0.5 * (I1 ** 2 - (df.tr(C * C) + 1.0))
    Wdev = C10 * (J ** (-2.0 / 3.0) * I1 - 3.0) + C01 * (J ** (-4.0 / 3.0) * I2 - 3.0)
    dxq = df.dx(metadata={"quadrature_degree": 4})
    Pi = w * (Wdev + p * (J - 1.0) - p ** 2 / (2.0 * K) - df.dot(F * Mv, Bv) - rho * df.dot(gv, u)) * dxq
    R = df.derivative(Pi, wf, df.TestFunction(W))
    Jac = df.derivative(R, wf, df.TrialFunction(W))
    problem = df.NonlinearVariationalProblem(R, wf, bc, Jac)
    solver = df.NonlinearVariationalSolver(problem)
    prm = solver.parameters["newton_solver"]
    prm["linear_solver"] = "umfpack"
    prm["relative_tolerance"] = 1e-9
    prm["absolute_tolerance"] = 1e-12
    prm["maximum_iterations"] = 40
    prm["error_on_nonconvergence"] = False

    # observables
    X = df.SpatialCoordinate(mesh)
    dseg = df.Measure("dx", domain=mesh, subdomain_data=seg, metadata={"quadrature_degree": 4})
    nseg = max(e[7] for e in P["elements"]) + 1
    L = P["length"]
    end = [n for e in P["elements"] for n in e[:6] if abs(P["xy"][n][0] - L) < 1e-12]
    bot = min(end, key=lambda n: P["xy"][n][1])
    top = max(end, key=lambda n: P["xy"][n][1])

    def rotation(s):
        f = [df.assemble(q * dseg(s + 1)) for q in (df.Constant(1.0) + 0 * X[0], X[0], X[1], u[0], u[1],
                                                    X[0] * u[1] - X[1] * u[0], df.dot(X, u), df.dot(X, X))]
        A, X0, X1, U0, U1, XxU, XdU, XdX = f
        cross = XxU - (X0 * U1 - X1 * U0) / A
        dot = (XdX - (X0 * X0 + X1 * X1) / A) + XdU - (X0 * U0 + X1 * U1) / A
        return math.atan2(cross, dot)

    def tip_angle():
        ub = wf.sub(0, deepcopy=False)(df.Point(*P["xy"][bot]))
        ut = wf.sub(0, deepcopy=False)(df.Point(*P["xy"][top]))
        dx = P["xy"][top][0] + ut[0] - P["xy"][bot][0] - ub[0]
        dy = P["xy"][top][1] + ut[1] - P["xy"][bot][1] - ub[1]
        return math.atan2(-dx, dy)

    # compile the forms before timing (FFC's JIT cache makes later runs start fast anyway)
    tj = time.time()
    df.assemble(R)
    df.assemble(Jac)
    t_jit = time.time() - tj

    iters = 0
    wsave = df.Function(W)

    def solve_to(set_load, a, b):
        nonlocal iters
        pos, h = a, b - a
        while pos < b - 1e-15 * abs(b):
            step = min(h, b - pos)
            wsave.assign(wf)
            set_load(pos + step)
            n, ok = solver.solve()
            iters += n
            if ok:
                pos += step
                h = min(2 * step, b - a)
            else:
                wf.assign(wsave)
                h = 0.5 * step
                if h < 1e-6 * (b - a):
                    raise RuntimeError("no convergence at %g" % pos)

    g = P["gravity"]
    d = P["field_dir"]
    t0, c0 = time.time(), time.process_time()
    rows = []
    theta_prev = [0.0] * nseg
    tip_prev = 0.0
    if any(g):
        def set_g(lam):
            gv.assign(df.Constant((lam * g[0], lam * g[1])))
        solve_to(set_g, 0.0, 0.5)
        solve_to(set_g, 0.5, 1.0)
    Bcur = 0.0
    for B in P["fields"]:
        if B != Bcur:
            def set_B(b):
                Bv.assign(df.Constant((b * d[0], b * d[1])))
            solve_to(set_B, Bcur, B)
            Bcur = B
        th = []
        for s in range(nseg):
            t = rotation(s)
            while t - theta_prev[s] > math.pi:
                t -= 2 * math.pi
            while t - theta_prev[s] < -math.pi:
                t += 2 * math.pi
            th.append(t)
        theta_prev = th
        folds = [th[0]] + [th[k] - th[k - 1] for k in range(1, nseg)] if nseg > 0 else []
        ta = tip_angle()
        while ta - tip_prev > math.pi:
            ta -= 2 * math.pi
        while ta - tip_prev < -math.pi:
            ta += 2 * math.pi
        tip_prev = ta
        rows.append([B] + [math.degrees(f) for f in folds] + [math.degrees(ta)])
    t1, c1 = time.time(), time.process_time()
    with open(out, "w") as f:
        f.write("dofs %d\nnewton %d\nwall %.4f\ncpu %.4f\njit %.3f\nrows %d %d\n" % (W.dim(), iters, t1 - t0, c1 - c0,
                                                                                    t_jit, len(rows), nseg))
        for r in rows:
            f.write(" ".join("%.10g" % v for v in r) + "\n")
    print("%s: %d DoFs, %d Newton iterations, %.2f s wall, %.2f s CPU (form compilation %.1f s, not counted)"
          % (src, W.dim(), iters, t1 - t0, c1 - c0, t_jit))


if __name__ == "__main__":
    main()
