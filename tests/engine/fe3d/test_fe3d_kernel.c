/* 3D FE kernel tests (engine/fe3d/). Usage: test_fe3d_kernel GROUP
 *   shape      P2 tetrahedron: partition of unity, Kronecker property, derivatives vs FD, VTK order
 *   quadrature the 14-point rule: positive weights, points inside, every monomial of degree <= 5 exact,
 *              degree 6 not; the collapsed 36-point rule (the generator) to degree 4
 *   material   P vs FD of W, A vs FD of P (hyperelastic NH/MR, linear, mixed and displacement
 *              forms), Zeeman (F- and R-based), J -> 0 and inverted F, small-strain limit
 *   element    residual vs FD of the energy, tangent vs FD of the residual, objectivity
 *   patch      structured box (hexahedra into 6 tets, shared P2 nodes, curved interior elements)
 *              under x = F0 X: interior residual, total energy, Zeeman energy
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe3d/fe3d_internal.h"
#include "test_util.h"

static unsigned long rng = 2026;
static double urand(void) { /* uniform in [0, 1) */
  rng = rng * 6364136223846793005UL + 1442695040888963407UL;
  return (double)(rng >> 11) / 9007199254740992.0;
}

static double det3(const double F[9]) {
  return F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) + F[2] * (F[3] * F[7] - F[4] * F[6]);
}

/* a rotation of angle t about the unit axis n (Rodrigues) */
static void rotation(const double n0[3], double t, double Q[9]) {
  double l = sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]), n[3] = {n0[0] / l, n0[1] / l, n0[2] / l};
  double c = cos(t), s = sin(t);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Q[3 * i + j] = (i == j ? c : 0.0) + (1 - c) * n[i] * n[j];
  Q[1] -= s * n[2]; Q[2] += s * n[1]; Q[3] += s * n[2]; Q[5] -= s * n[0]; Q[6] -= s * n[1]; Q[7] += s * n[0];
}

static void matmul(const double A[9], const double B[9], double C[9]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

static void mat_init(fe3d_material m[3]) {
  memset(m, 0, 3 * sizeof *m);
  m[0].model = FE3D_MAT_NH; m[0].C10 = 0.5e5; m[0].G = 1e5; m[0].K = 2e6; m[0].rho = 1200;
  m[1].model = FE3D_MAT_MR; m[1].C10 = 6e4; m[1].C01 = 3e4; m[1].G = 1.8e5; m[1].K = 5e6; m[1].rho = 1100;
  m[2].model = FE3D_MAT_LIN; m[2].G = 1e5; m[2].K = 3e5; m[2].rho = 1000;
}

static const double Fgen[9] = {1.12, 0.21, -0.08, -0.15, 0.93, 0.17, 0.05, -0.11, 1.07}; /* a general F, det 1.13 */

/* ---------------------------------------------------------------- shape */

static void test_shape(void) {
  double eu = 0.0, ek = 0.0, ed = 0.0, eg = 0.0, h = 1e-6;
  for (int t = 0; t < 50; ++t) {                                    /* random points of the tetrahedron */
    double xi[3] = {urand(), urand(), urand()}, N[10], dN[10][3], s = 0.0, g[3] = {0, 0, 0};
    fe3d_p2_shape(xi, N, dN);
    for (int a = 0; a < 10; ++a) {
      s += N[a];
      for (int b = 0; b < 3; ++b) g[b] += dN[a][b];
    }
    eu = fmax(eu, fabs(s - 1.0));
    for (int b = 0; b < 3; ++b) eg = fmax(eg, fabs(g[b]));
    for (int b = 0; b < 3; ++b) {                                   /* central differences, O(h^2) = 0 for quadratics */
      double xp[3] = {xi[0], xi[1], xi[2]}, xm[3] = {xi[0], xi[1], xi[2]}, Np[10], Nm[10], d[10][3];
      xp[b] += h; xm[b] -= h;
      fe3d_p2_shape(xp, Np, d);
      fe3d_p2_shape(xm, Nm, d);
      for (int a = 0; a < 10; ++a) ed = fmax(ed, fabs((Np[a] - Nm[a]) / (2 * h) - dN[a][b]));
    }
  }
  for (int n = 0; n < 10; ++n) {                                    /* N_a(node n) = delta_an */
    double N[10], dN[10][3];
    fe3d_p2_shape(fe3d_ref_nodes[n], N, dN);
    for (int a = 0; a < 10; ++a) ek = fmax(ek, fabs(N[a] - (a == n ? 1.0 : 0.0)));
  }
  printf("shape: |sum N - 1| %.2e, |sum dN| %.2e, Kronecker %.2e, |dN - FD| %.2e\n", eu, eg, ek, ed);
  CHECK(eu < 1e-14 && eg < 1e-13, "partition of unity: %.3g %.3g", eu, eg);
  CHECK(ek < 1e-15, "Kronecker property: %.3g", ek);
  CHECK(ed < 1e-8, "derivatives vs central differences (exact for quadratics up to round-off 1e-16/h): %.3g", ed);
  /* edge nodes sit at the midpoints of their edges, gmsh order; VTK swaps 8 and 9 */
  for (int e = 0; e < 6; ++e)
    for (int b = 0; b < 3; ++b) {
      double mid = 0.5 * (fe3d_ref_nodes[fe3d_edge[e][0]][b] + fe3d_ref_nodes[fe3d_edge[e][1]][b]);
      CHECK(fe3d_ref_nodes[4 + e][b] == mid, "edge node %d not at the midpoint of its edge", 4 + e);
    }
  static const int vtk_edges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}; /* VTK_QUADRATIC_TETRA */
  for (int e = 0; e < 6; ++e) {
    int g = fe3d_vtk_from_gmsh[4 + e], a = fe3d_edge[g - 4][0], b = fe3d_edge[g - 4][1];
    int ok = (a == vtk_edges[e][0] && b == vtk_edges[e][1]) || (a == vtk_edges[e][1] && b == vtk_edges[e][0]);
    CHECK(ok, "VTK node %d: gmsh node %d is edge %d-%d", 4 + e, g, a, b);
  }
}

/* ---------------------------------------------------------------- quadrature */

static double factorial(int n) { double f = 1.0; for (int k = 2; k <= n; ++k) f *= k; return f; }

/* largest relative error over the monomials of total degree d */
static double monomial_error(const double (*q)[4], int nq, int d) {
  double e = 0.0;
  for (int a = 0; a <= d; ++a)
    for (int b = 0; a + b <= d; ++b) {
      int c = d - a - b;
      double s = 0.0, exact = factorial(a) * factorial(b) * factorial(c) / factorial(a + b + c + 3);
      for (int k = 0; k < nq; ++k) s += q[k][3] * pow(q[k][0], a) * pow(q[k][1], b) * pow(q[k][2], c);
      e = fmax(e, fabs(s - exact) / exact);
    }
  return e;
}

/* min weight, |sum w - 1/6| and whether every point is strictly inside the tetrahedron */
static void rule_bounds(const double (*q)[4], int nq, double *wmin, double *wsum_err, int *inside) {
  double wsum = 0.0;
  *wmin = 1.0;
  *inside = 1;
  for (int k = 0; k < nq; ++k) {
    *wmin = fmin(*wmin, q[k][3]);
    wsum += q[k][3];
    if (!(q[k][0] > 0 && q[k][1] > 0 && q[k][2] > 0 && q[k][0] + q[k][1] + q[k][2] < 1)) *inside = 0;
  }
  *wsum_err = fabs(wsum - 1.0 / 6.0);
}

/* a rule claimed exact to degree deg: every monomial up to deg exact, degree deg + 1 not */
static void check_rule_degree(const char *name, const double (*q)[4], int nq, int deg) {
  double wmin, werr, emax = 0.0;
  int inside;
  rule_bounds(q, nq, &wmin, &werr, &inside);
  for (int d = 0; d <= deg; ++d) emax = fmax(emax, monomial_error(q, nq, d));
  double enext = monomial_error(q, nq, deg + 1);
  printf("quadrature, %s: %d points, min weight %.3e, |sum w - 1/6| %.2e, degree <= %d max rel error %.2e, degree %d %.2e\n",
         name, nq, wmin, werr, deg, emax, deg + 1, enext);
  CHECK(wmin > 0.0 && inside, "%s: weights positive (%g) and points inside", name, wmin);
  CHECK(emax < 1e-13, "%s: degree <= %d monomials: rel error %.3g", name, deg, emax);
  CHECK(enext > 1e-8, "%s: not exact at degree %d (%.3g): the stated degree is the true one", name, deg + 1, enext);
}

static void test_quadrature(void) {
  double q[FE3D_NQ][4], qc[FE3D_NQ_COLLAPSED][4];
  fe3d_quadrature(q);
  check_rule_degree("element rule", (const double (*)[4])q, FE3D_NQ, 5);
  fe3d_tet_rule(FE3D_QU, FE3D_QV, FE3D_QW, qc);
  check_rule_degree("collapsed 4x3x3", (const double (*)[4])qc, FE3D_NQ_COLLAPSED, 4);
  /* the generator at other sizes: 5 x 5 x 5 is exact to degree 8 (2 5 - 1 >= d + 2) */
  static double q5[125][4];
  fe3d_tet_rule(5, 5, 5, q5);
  double e8 = 0.0;
  for (int d = 0; d <= 7; ++d) e8 = fmax(e8, monomial_error((const double (*)[4])q5, 125, d));
  CHECK(e8 < 1e-12, "5x5x5 rule, degree <= 7: %.3g", e8);
  double xg[FE3D_GL_MAX], wg[FE3D_GL_MAX], eg = 0.0;
  fe3d_gauss_legendre(FE3D_GL_MAX, xg, wg);
  for (int p = 0; p <= 2 * FE3D_GL_MAX - 1; ++p) {              /* int_0^1 x^p = 1/(p+1) */
    double s = 0.0;
    for (int k = 0; k < FE3D_GL_MAX; ++k) s += wg[k] * pow(xg[k], p);
    eg = fmax(eg, fabs(s * (p + 1) - 1.0));
  }
  printf("quadrature generator: 5x5x5 rule degree <= 7 max rel error %.2e; %d-point Gauss-Legendre degree <= %d %.2e\n",
         e8, FE3D_GL_MAX, 2 * FE3D_GL_MAX - 1, eg);
  CHECK(eg < 1e-13, "Gauss-Legendre %d points, degree <= %d: %.3g", FE3D_GL_MAX, 2 * FE3D_GL_MAX - 1, eg);
}

/* ---------------------------------------------------------------- material */

/* the largest |P - FD(W)| / |P| and |A - FD(P)| / |A| at F; also the asymmetry of A */
typedef struct { double eP, eA, asym, eth; } fd_err;

static fd_err material_fd(const fe3d_material *m, const double F[9], double p, int vol, int magnetic, int follow,
                          const double M[3], const double B[3]) {
  fd_err r = {0, 0, 0, 0};
  double W = 0, P[9], A[81], th, dth[9], h = 1e-6, sP = 0, sA = 0;
  memset(P, 0, sizeof P); memset(A, 0, sizeof A);
  if (magnetic) {
    W = 0.0;
    fe3d_magnetic(F, M, B, follow, &W, P, A);
  } else
    fe3d_material_eval(m, F, p, vol, &W, P, A, &th, dth);
  for (int k = 0; k < 9; ++k) {
    double Fp[9], Fm[9], Wp = 0, Wm = 0, Pp[9], Pm[9], thp = 0, thm = 0, d9[9];
    memcpy(Fp, F, sizeof Fp); memcpy(Fm, F, sizeof Fm);
    Fp[k] += h; Fm[k] -= h;
    memset(Pp, 0, sizeof Pp); memset(Pm, 0, sizeof Pm);
    if (magnetic) {
      fe3d_magnetic(Fp, M, B, follow, &Wp, Pp, NULL);
      fe3d_magnetic(Fm, M, B, follow, &Wm, Pm, NULL);
    } else {
      fe3d_material_eval(m, Fp, p, vol, &Wp, Pp, NULL, &thp, d9);
      fe3d_material_eval(m, Fm, p, vol, &Wm, Pm, NULL, &thm, d9);
    }
    r.eP = fmax(r.eP, fabs((Wp - Wm) / (2 * h) - P[k]));
    sP = fmax(sP, fabs(P[k]));
    if (!magnetic && vol == FE3D_VOL_MIXED) r.eth = fmax(r.eth, fabs((thp - thm) / (2 * h) - dth[k]));
    for (int l = 0; l < 9; ++l) {
      r.eA = fmax(r.eA, fabs((Pp[l] - Pm[l]) / (2 * h) - A[9 * l + k]));
      sA = fmax(sA, fabs(A[9 * l + k]));
      r.asym = fmax(r.asym, fabs(A[9 * l + k] - A[9 * k + l]));
    }
  }
  r.eP /= fmax(sP, 1e-300);
  r.eA = sA > 0 ? r.eA / sA : r.eA;
  r.asym = sA > 0 ? r.asym / sA : r.asym;
  return r;
}

static void test_material(void) {
  fe3d_material m[3];
  mat_init(m);
  static const char *name[3] = {"neo-Hookean", "Mooney-Rivlin", "linear"};
  /* central differences with h = 1e-6 on O(1) entries of F: truncation h^2 |W'''| ~ 1e-12 and
   * round-off eps |W| / h ~ 1e-10 relative: 1e-6 (P) and 1e-5 (A) are far above both and far
   * below the size of any wrong term */
  for (int im = 0; im < 3; ++im)
    for (int vol = 0; vol < 2; ++vol) {
      fd_err e = material_fd(&m[im], Fgen, 3e4, vol, 0, 0, NULL, NULL);
      printf("material %-13s %s: |P-FD|/|P| %.2e  |A-FD|/|A| %.2e  asym %.1e\n", name[im],
             vol == FE3D_VOL_MIXED ? "mixed" : "disp ", e.eP, e.eA, e.asym);
      CHECK(e.eP < 1e-6, "%s vol %d: P vs FD of W: %.3g", name[im], vol, e.eP);
      CHECK(e.eA < 1e-5, "%s vol %d: A vs FD of P: %.3g", name[im], vol, e.eA);
      CHECK(e.asym < 1e-13, "%s vol %d: A symmetric: %.3g", name[im], vol, e.asym);
      if (vol == FE3D_VOL_MIXED) CHECK(e.eth < 1e-8, "%s: dtheta vs FD: %.3g", name[im], e.eth);
    }
  /* near J -> 0: a strongly compressed F (J = 1e-3) still evaluates, derivatives still consistent */
  double Fc[9] = {0.1, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.1}, W, P[9], A[81];
  for (int im = 0; im < 2; ++im) {
    CHECK(fe3d_material_eval(&m[im], Fc, 0, FE3D_VOL_DISP, &W, P, A, NULL, NULL) == 0, "J = 1e-3 evaluates");
    CHECK(isfinite(W) && W > 0, "J = 1e-3: W = %g", W);
  }
  /* ... and at a compressed general F (J = 0.4^3 det Fgen = 0.072) P and A still match FD */
  double Fs[9];
  for (int k = 0; k < 9; ++k) Fs[k] = 0.4 * Fgen[k];
  for (int im = 0; im < 2; ++im) {
    fd_err e = material_fd(&m[im], Fs, 0, FE3D_VOL_DISP, 0, 0, NULL, NULL);
    printf("material %-13s J = %.3f: |P-FD|/|P| %.2e  |A-FD|/|A| %.2e\n", name[im], det3(Fs), e.eP, e.eA);
    CHECK(e.eP < 1e-6 && e.eA < 1e-5, "%s at J = %.3g: %.3g %.3g", name[im], det3(Fs), e.eP, e.eA);
  }
  /* J = 0 and J < 0: the inverted status, for each hyperelastic law; the linear law has no such limit */
  double F0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 0}, Fi[9] = {1, 0, 0, 0, 1, 0, 0, 0, -0.2};
  for (int im = 0; im < 2; ++im) {
    CHECK(fe3d_material_eval(&m[im], F0, 0, FE3D_VOL_DISP, &W, P, A, NULL, NULL) == FE3D_INVERTED, "J = 0 refused");
    CHECK(fe3d_material_eval(&m[im], Fi, 0, FE3D_VOL_DISP, &W, P, A, NULL, NULL) == FE3D_INVERTED, "J < 0 refused");
  }
  CHECK(fe3d_material_eval(&m[2], Fi, 0, FE3D_VOL_DISP, &W, P, A, NULL, NULL) == 0, "linear: any F");
  /* small-strain limit: the hyperelastic tangent at F = I is the linear one with mu = 2 (C10 + C01) */
  for (int im = 0; im < 2; ++im) {
    double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, Al[81], Pl[9], dA = 0, sA = 0, sP = 0;
    fe3d_material lin = m[im];
    lin.model = FE3D_MAT_LIN;
    lin.G = 2.0 * (m[im].C10 + m[im].C01);
    fe3d_material_eval(&m[im], I, 0, FE3D_VOL_DISP, &W, P, A, NULL, NULL);
    fe3d_material_eval(&lin, I, 0, FE3D_VOL_DISP, &W, Pl, Al, NULL, NULL);
    for (int k = 0; k < 81; ++k) { dA = fmax(dA, fabs(A[k] - Al[k])); sA = fmax(sA, fabs(Al[k])); }
    for (int k = 0; k < 9; ++k) sP = fmax(sP, fabs(P[k]));
    printf("small strain %s: |A(I) - A_lin| / |A_lin| %.2e, |P(I)| %.1e Pa\n", name[im], dA / sA, sP);
    CHECK(dA < 1e-12 * sA, "%s: tangent at F = I vs linear (mu %g, K %g): %.3g", name[im], lin.G, lin.K, dA / sA);
    CHECK(sP < 1e-9 * m[im].K, "%s: stress-free at F = I: %.3g", name[im], sP);
  }
}

static void test_magnetic(void) {
  double M[3] = {3e4, -1e4, 2e4}, B[3] = {0.02, 0.05, -0.03};
  fe3d_material dummy;
  memset(&dummy, 0, sizeof dummy);
  for (int follow = 0; follow < 2; ++follow) {
    fd_err e = material_fd(&dummy, Fgen, 0, 0, 1, follow, M, B);
    printf("Zeeman %s: |P-FD|/|P| %.2e  |A-FD|/|A| %.2e  asym %.1e\n", follow ? "-(R M).B" : "-(F M).B", e.eP, e.eA,
           e.asym);
    CHECK(e.eP < 1e-6, "Zeeman follow %d: P vs FD: %.3g", follow, e.eP);
    CHECK(e.eA < 1e-5, "Zeeman follow %d: A vs FD: %.3g", follow, e.eA);
    CHECK(e.asym < 1e-10, "Zeeman follow %d: A symmetric: %.3g", follow, e.asym);
  }
  /* the rotation variant where U has repeated eigenvalues: a pure rotation, and a rotation times
   * a stretch with two equal principal stretches (the formula divides by tr U - s_k only) */
  {
    double Q[9], n[3] = {0.2, 0.9, -0.4}, S2[9] = {1.1, 0, 0, 0, 1.1, 0, 0, 0, 0.9}, QS[9], S2r[9], Qt[9];
    rotation(n, 0.9, Q);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Qt[3 * i + j] = Q[3 * j + i];
    matmul(S2, Qt, QS);                                              /* stretch along turned axes: Q S2 Q^T */
    matmul(Q, QS, S2r);
    matmul(Q, S2r, QS);                                              /* F = Q (Q S2 Q^T) */
    fd_err e1 = material_fd(&dummy, Q, 0, 0, 1, 1, M, B), e2 = material_fd(&dummy, QS, 0, 0, 1, 1, M, B);
    printf("Zeeman -(R M).B at F = Q: P %.2e A %.2e; at F = Q U, U with a double eigenvalue: P %.2e A %.2e\n", e1.eP,
           e1.eA, e2.eP, e2.eA);
    CHECK(e1.eP < 1e-6 && e1.eA < 1e-5, "follow at a rotation: %.3g %.3g", e1.eP, e1.eA);
    CHECK(e2.eP < 1e-6 && e2.eA < 1e-5, "follow at a double stretch: %.3g %.3g", e2.eP, e2.eA);
  }
  /* the F-based tangent is zero; the energy is -(F M).B */
  double W = 0, P[9] = {0}, A[81] = {0}, FM[3];
  fe3d_magnetic(Fgen, M, B, 0, &W, P, A);
  double an = 0;
  for (int k = 0; k < 81; ++k) an = fmax(an, fabs(A[k]));
  for (int i = 0; i < 3; ++i) FM[i] = Fgen[3 * i] * M[0] + Fgen[3 * i + 1] * M[1] + Fgen[3 * i + 2] * M[2];
  CHECK(an == 0.0 && fabs(W + FM[0] * B[0] + FM[1] * B[1] + FM[2] * B[2]) < 1e-14 * fabs(W), "-(F M).B");
  /* polar decomposition: R orthogonal with det 1, U symmetric, F = R U; pure rotation Q U0 gives Q */
  double R[9], U[9], RU[9], eo = 0, ef = 0, eu = 0;
  CHECK(fe3d_polar(Fgen, R, U, NULL, NULL) == 0, "polar");
  matmul(R, U, RU);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += R[3 * k + i] * R[3 * k + j];
      eo = fmax(eo, fabs(s - (i == j)));
      ef = fmax(ef, fabs(RU[3 * i + j] - Fgen[3 * i + j]));
      eu = fmax(eu, fabs(U[3 * i + j] - U[3 * j + i]));
    }
  printf("polar: |R^T R - I| %.1e, |R U - F| %.1e, det R - 1 %.1e\n", eo, ef, det3(R) - 1.0);
  CHECK(eo < 1e-14 && ef < 1e-14 && eu < 1e-14 && fabs(det3(R) - 1.0) < 1e-14, "polar: %g %g %g", eo, ef, eu);
  double Q[9], n[3] = {0.3, -0.5, 0.8}, U0[9] = {1.2, 0.1, 0.0, 0.1, 0.9, -0.05, 0.0, -0.05, 1.1}, Fq[9], Rq[9], eq = 0;
  rotation(n, 0.7, Q);
  matmul(Q, U0, Fq);
  fe3d_polar(Fq, Rq, NULL, NULL, NULL);
  for (int k = 0; k < 9; ++k) eq = fmax(eq, fabs(Rq[k] - Q[k]));
  CHECK(eq < 1e-14, "polar of Q U: R = Q (%.3g)", eq);
  double Fi[9] = {1, 0, 0, 0, 1, 0, 0, 0, -1};
  CHECK(fe3d_magnetic(Fi, M, B, 1, &W, P, A) == FE3D_INVERTED, "follow: det F < 0 refused");
}

/* ---------------------------------------------------------------- element */

/* a curved P2 tetrahedron: a skewed straight one with its edge nodes moved off the midpoints */
static void element_nodes(double X[10][3]) {
  static const double V[4][3] = {{0.0, 0.0, 0.0}, {1.1e-3, 0.1e-3, -0.05e-3}, {0.2e-3, 0.9e-3, 0.1e-3},
                                 {0.15e-3, 0.2e-3, 1.2e-3}};
  for (int a = 0; a < 4; ++a) memcpy(X[a], V[a], sizeof V[a]);
  for (int e = 0; e < 6; ++e)
    for (int b = 0; b < 3; ++b)
      X[4 + e][b] = 0.5 * (V[fe3d_edge[e][0]][b] + V[fe3d_edge[e][1]][b]) + 0.04e-3 * (urand() - 0.5);
}

static void deform(const double X[10][3], double x[10][3], double amp) {
  for (int a = 0; a < 10; ++a)
    for (int i = 0; i < 3; ++i) {
      x[a][i] = 0.3e-3 * (i == 0);
      for (int j = 0; j < 3; ++j) x[a][i] += Fgen[3 * i + j] * X[a][j];
      x[a][i] += amp * (urand() - 0.5);
    }
}

/* eigenvalues lam [n] of the symmetric a [n n] (destroyed): cyclic Jacobi, n <= 30 */
static void sym_eigenvalues(int n, double *a, double *lam) {
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0.0, dia = 0.0;
    for (int i = 0; i < n; ++i) {
      dia += a[i * n + i] * a[i * n + i];
      for (int j = i + 1; j < n; ++j) off += a[i * n + j] * a[i * n + j];
    }
    if (off <= 1e-32 * dia) break;
    for (int p = 0; p < n - 1; ++p)
      for (int q = p + 1; q < n; ++q) {
        double apq = a[p * n + q];
        if (apq == 0.0) continue;
        double th = 0.5 * (a[q * n + q] - a[p * n + p]) / apq;
        double t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0)), c = 1.0 / sqrt(t * t + 1.0), sn = t * c;
        for (int k = 0; k < n; ++k) {
          double akp = a[k * n + p], akq = a[k * n + q];
          a[k * n + p] = c * akp - sn * akq;
          a[k * n + q] = sn * akp + c * akq;
        }
        for (int k = 0; k < n; ++k) {
          double apk = a[p * n + k], aqk = a[q * n + k];
          a[p * n + k] = c * apk - sn * aqk;
          a[q * n + k] = sn * apk + c * aqk;
        }
      }
  }
  for (int i = 0; i < n; ++i) lam[i] = a[i * n + i];
}

/* the six rigid modes at positions x [10][3]: K u = 0 (relative to |K| |u|), and the spectrum of K:
 * the number of eigenvalues below 1e-10 of the largest (6 when the rule leaves no spurious
 * zero-energy mode) and the smallest other one relative to the largest */
static void rigid_modes(const double K[900], const double x[10][3], double *eres, int *nzero, double *gap) {
  double kmax = 0.0, c[3] = {0, 0, 0};
  for (int k = 0; k < 900; ++k) kmax = fmax(kmax, fabs(K[k]));
  for (int a = 0; a < 10; ++a)
    for (int i = 0; i < 3; ++i) c[i] += 0.1 * x[a][i];
  *eres = 0.0;
  for (int mode = 0; mode < 6; ++mode) {
    double u[30], ku, un = 0.0, rmax = 0.0;
    for (int a = 0; a < 10; ++a) {
      double r[3] = {x[a][0] - c[0], x[a][1] - c[1], x[a][2] - c[2]}, w[3] = {0, 0, 0};
      if (mode < 3) { u[3 * a] = u[3 * a + 1] = u[3 * a + 2] = 0.0; u[3 * a + mode] = 1.0; continue; }
      w[mode - 3] = 1.0;                                             /* u = w x (x - c) */
      u[3 * a] = w[1] * r[2] - w[2] * r[1];
      u[3 * a + 1] = w[2] * r[0] - w[0] * r[2];
      u[3 * a + 2] = w[0] * r[1] - w[1] * r[0];
    }
    for (int k = 0; k < 30; ++k) un = fmax(un, fabs(u[k]));
    for (int k = 0; k < 30; ++k) {
      ku = 0.0;
      for (int l = 0; l < 30; ++l) ku += K[30 * k + l] * u[l];
      rmax = fmax(rmax, fabs(ku));
    }
    *eres = fmax(*eres, rmax / (kmax * un));
  }
  double a[900], lam[30], lmax = 0.0, lmin = INFINITY;
  memcpy(a, K, sizeof a);
  sym_eigenvalues(30, a, lam);
  for (int k = 0; k < 30; ++k) lmax = fmax(lmax, fabs(lam[k]));
  *nzero = 0;
  for (int k = 0; k < 30; ++k) {
    if (fabs(lam[k]) < 1e-10 * lmax) ++*nzero;
    else lmin = fmin(lmin, lam[k]);
  }
  *gap = lmin / lmax;
}

static void test_element(void) {
  fe3d_material m[3];
  mat_init(m);
  double X[10][3], x[10][3], B[3] = {0.02, -0.04, 0.03}, g[3] = {0.0, -9.81, 2.0};
  element_nodes(X);
  deform(X, x, 0.05e-3);
  static const char *name[4] = {"neo-Hookean", "Mooney-Rivlin", "linear", "Zeeman alone"};
  /* im = 3: the rotation-following Zeeman term alone (no elastic energy, no gravity), so that its
   * element tangent is not hidden under the elastic one */
  for (int im = 0; im < 4; ++im)
    for (int follow = (im == 3); follow < 2; ++follow) {
      fe3d_material mm = m[im < 3 ? im : 0];
      if (im == 3) { mm.C10 = 0.0; mm.K = 0.0; mm.rho = 0.0; }
      mm.M[0] = 8e4; mm.M[1] = -3e4; mm.M[2] = 5e4;
      double E, R[30], K[900], h = 1e-9, eR = 0, sR = 0, eK = 0, sK = 0, asym = 0;
      int rc = fe3d_element(&mm, (const double (*)[3])X, (const double (*)[3])x, B, follow, g, &E, R, K);
      CHECK(rc == 0, "element eval: %d", rc);
      for (int k = 0; k < 30; ++k) {                                /* h = 1e-9 m on 1e-3 m elements */
        double xp[10][3], xm[10][3], Ep, Em, Rp[30], Rm[30];
        memcpy(xp, x, sizeof xp); memcpy(xm, x, sizeof xm);
        xp[k / 3][k % 3] += h; xm[k / 3][k % 3] -= h;
        fe3d_element(&mm, (const double (*)[3])X, (const double (*)[3])xp, B, follow, g, &Ep, Rp, NULL);
        fe3d_element(&mm, (const double (*)[3])X, (const double (*)[3])xm, B, follow, g, &Em, Rm, NULL);
        eR = fmax(eR, fabs((Ep - Em) / (2 * h) - R[k]));
        sR = fmax(sR, fabs(R[k]));
        for (int l = 0; l < 30; ++l) {
          eK = fmax(eK, fabs((Rp[l] - Rm[l]) / (2 * h) - K[30 * l + k]));
          sK = fmax(sK, fabs(K[30 * l + k]));
          asym = fmax(asym, fabs(K[30 * l + k] - K[30 * k + l]));
        }
      }
      printf("element %-13s %s: |R-FD|/|R| %.2e  |K-FD|/|K| %.2e  asym %.1e\n", name[im],
             follow ? "R-Zeeman" : "F-Zeeman", eR / sR, eK / sK, asym / sK);
      /* the same central-difference budget as the material (h / size = 1e-6) */
      CHECK(eR < 1e-6 * sR, "%s follow %d: residual vs FD of energy: %.3g", name[im], follow, eR / sR);
      CHECK(eK < 1e-5 * sK, "%s follow %d: tangent vs FD of residual: %.3g", name[im], follow, eK / sK);
      CHECK(asym < 1e-12 * sK, "%s follow %d: tangent symmetric: %.3g", name[im], follow, asym / sK);
    }
  /* rigid modes of the tangent: linear law at x = X, neo-Hookean at a rigid rotation x = Q X
   * (stress-free, so the tangent's null space is the six rotated rigid modes) */
  {
    double Q[9], n[3] = {-0.3, 0.5, 0.6}, xq[10][3], K[900], eres, gap, zero[3] = {0, 0, 0};
    int nz;
    rotation(n, 0.8, Q);
    for (int a = 0; a < 10; ++a)
      for (int i = 0; i < 3; ++i) xq[a][i] = Q[3 * i] * X[a][0] + Q[3 * i + 1] * X[a][1] + Q[3 * i + 2] * X[a][2];
    for (int c = 0; c < 2; ++c) {
      const double (*xs)[3] = c == 0 ? (const double (*)[3])X : (const double (*)[3])xq;
      fe3d_element(&m[c == 0 ? 2 : 0], (const double (*)[3])X, xs, zero, 0, zero, NULL, NULL, K);
      rigid_modes(K, xs, &eres, &nz, &gap);
      printf("rigid modes, %s: |K u_rigid| / (|K| |u|) %.1e, %d zero eigenvalues of 30, smallest other / largest %.2e\n",
             c == 0 ? "linear at x = X" : "neo-Hookean at x = Q X", eres, nz, gap);
      CHECK(eres < 1e-12, "rigid modes in the null space of K: %.3g", eres);
      CHECK(nz == 6 && gap > 0.0, "K has exactly 6 zero eigenvalues (%d) and is positive otherwise (%.3g)", nz, gap);
    }
  }
  /* cost of one element with its tangent (a figure for the solver to come; not checked) */
  {
    double E, R[30], K[900], t0 = mf_clock_seconds();
    int reps = 2000;
    for (int r = 0; r < reps; ++r)
      fe3d_element(&m[1], (const double (*)[3])X, (const double (*)[3])x, B, 1, g, &E, R, K);
    printf("element cost: %.1f us per Mooney-Rivlin + R-Zeeman element with tangent (%d points)\n",
           1e6 * (mf_clock_seconds() - t0) / reps, FE3D_NQ);
  }
  /* objectivity: a rigid rotation (and translation) of x leaves the elastic energy unchanged; the
   * Zeeman energies are unchanged when B turns with the body */
  double Q[9], n[3] = {0.4, 0.7, -0.2};
  rotation(n, 1.3, Q);
  double xr[10][3], QB[3], zero[3] = {0, 0, 0}, eo = 0, ez = 0;
  for (int a = 0; a < 10; ++a)
    for (int i = 0; i < 3; ++i) xr[a][i] = Q[3 * i] * x[a][0] + Q[3 * i + 1] * x[a][1] + Q[3 * i + 2] * x[a][2] + 1e-3;
  for (int i = 0; i < 3; ++i) QB[i] = Q[3 * i] * B[0] + Q[3 * i + 1] * B[1] + Q[3 * i + 2] * B[2];
  for (int im = 0; im < 2; ++im) {
    double E0, E1;
    fe3d_element(&m[im], (const double (*)[3])X, (const double (*)[3])x, zero, 0, zero, &E0, NULL, NULL);
    fe3d_element(&m[im], (const double (*)[3])X, (const double (*)[3])xr, zero, 0, zero, &E1, NULL, NULL);
    eo = fmax(eo, fabs(E1 - E0) / fabs(E0));
    for (int follow = 0; follow < 2; ++follow) {
      fe3d_material mz;
      memset(&mz, 0, sizeof mz);
      mz.model = FE3D_MAT_NH; mz.K = 0; mz.C10 = 0;                 /* Zeeman alone */
      mz.M[0] = 8e4; mz.M[1] = -3e4; mz.M[2] = 5e4;
      fe3d_element(&mz, (const double (*)[3])X, (const double (*)[3])x, B, follow, zero, &E0, NULL, NULL);
      fe3d_element(&mz, (const double (*)[3])X, (const double (*)[3])xr, QB, follow, zero, &E1, NULL, NULL);
      ez = fmax(ez, fabs(E1 - E0) / fabs(E0));
    }
  }
  printf("objectivity: elastic |dE|/E %.1e, Zeeman with B turned %.1e\n", eo, ez);
  CHECK(eo < 1e-12, "elastic energy under a rigid rotation: %.3g", eo);
  CHECK(ez < 1e-12, "Zeeman energy with the body and B rotated: %.3g", ez);
  /* an inverted current element and an inverted reference element */
  double xi[10][3], E;
  memcpy(xi, X, sizeof xi);
  for (int a = 0; a < 10; ++a) xi[a][2] = -X[a][2];
  CHECK(fe3d_element(&m[0], (const double (*)[3])X, (const double (*)[3])xi, B, 0, g, &E, NULL, NULL) == FE3D_INVERTED,
        "inverted current element");
  CHECK(fe3d_element(&m[0], (const double (*)[3])xi, (const double (*)[3])X, B, 0, g, &E, NULL, NULL) == MF_ERR_INPUT,
        "inverted reference element");
  mf_error_clear();
}

/* ---------------------------------------------------------------- patch */

/* a box [0,L]^3 of n^3 hexahedra, each cut into the 6 tetrahedra of the Kuhn (Freudenthal)
 * triangulation along its (0,0,0)-(1,1,1) diagonal, the same in every cell, so that faces match.
 * P2 nodes live on the doubled grid (2n+1)^3: vertices at even, edge midpoints at odd indices. */
typedef struct {
  int n, nn, ne;
  double *X;     /* [3 nn] */
  int *en;       /* [10 ne] gmsh order */
  int *interior; /* [nn] */
} box_mesh;

static int grid_id(int m, int i, int j, int k) { return (k * m + j) * m + i; }

static void box_build(box_mesh *b, int n, double L) {
  int m = 2 * n + 1;
  b->n = n; b->nn = m * m * m; b->ne = 6 * n * n * n;
  b->X = malloc(sizeof(double) * 3 * (size_t)b->nn);
  b->en = malloc(sizeof(int) * 10 * (size_t)b->ne);
  b->interior = malloc(sizeof(int) * (size_t)b->nn);
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        int id = grid_id(m, i, j, k);
        b->X[3 * id] = L * i / (m - 1); b->X[3 * id + 1] = L * j / (m - 1); b->X[3 * id + 2] = L * k / (m - 1);
        b->interior[id] = i > 0 && j > 0 && k > 0 && i < m - 1 && j < m - 1 && k < m - 1;
      }
  static const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  int e = 0;
  for (int ck = 0; ck < n; ++ck)
    for (int cj = 0; cj < n; ++cj)
      for (int ci = 0; ci < n; ++ci)
        for (int p = 0; p < 6; ++p, ++e) {
          int v[4][3], c[3] = {2 * ci, 2 * cj, 2 * ck};
          for (int s = 0; s < 4; ++s) {                             /* path 0 -> e_p0 -> e_p0 + e_p1 -> (1,1,1) */
            for (int d = 0; d < 3; ++d) v[s][d] = c[d];
            for (int t = 0; t < s; ++t) v[s][perm[p][t]] += 2;
          }
          double a[3], bb[3], cc[3];
          for (int d = 0; d < 3; ++d) { a[d] = v[1][d] - v[0][d]; bb[d] = v[2][d] - v[0][d]; cc[d] = v[3][d] - v[0][d]; }
          double vol = a[0] * (bb[1] * cc[2] - bb[2] * cc[1]) - a[1] * (bb[0] * cc[2] - bb[2] * cc[0]) +
                       a[2] * (bb[0] * cc[1] - bb[1] * cc[0]);
          if (vol < 0) { int t[3]; memcpy(t, v[2], sizeof t); memcpy(v[2], v[3], sizeof t); memcpy(v[3], t, sizeof t); }
          int *en = b->en + 10 * e;
          for (int s = 0; s < 4; ++s) en[s] = grid_id(m, v[s][0], v[s][1], v[s][2]);
          for (int s = 0; s < 6; ++s) {
            const int *p0 = v[fe3d_edge[s][0]], *p1 = v[fe3d_edge[s][1]];
            en[4 + s] = grid_id(m, (p0[0] + p1[0]) / 2, (p0[1] + p1[1]) / 2, (p0[2] + p1[2]) / 2);
          }
        }
}

static void box_free(box_mesh *b) { free(b->X); free(b->en); free(b->interior); }

/* gravity alone on the box under x = F0 X: the relative error of the energy against
 * -rho g . F0 int X dV = -rho g . F0 (L/2, L/2, L/2) L^3 */
static double box_gravity_error(const box_mesh *b, const double F0[9], double L) {
  fe3d_material mg;
  memset(&mg, 0, sizeof mg);
  mg.model = FE3D_MAT_NH; mg.rho = 1200.0;
  double gv[3] = {0.5, -9.81, 1.5}, zero[3] = {0, 0, 0}, Eg = 0.0, c[3], F0c[3];
  for (int e = 0; e < b->ne; ++e) {
    double Xe[10][3], xe[10][3], Ee;
    for (int a = 0; a < 10; ++a)
      for (int i = 0; i < 3; ++i) Xe[a][i] = b->X[3 * b->en[10 * e + a] + i];
    for (int a = 0; a < 10; ++a)
      for (int i = 0; i < 3; ++i) xe[a][i] = F0[3 * i] * Xe[a][0] + F0[3 * i + 1] * Xe[a][1] + F0[3 * i + 2] * Xe[a][2];
    fe3d_element(&mg, (const double (*)[3])Xe, (const double (*)[3])xe, zero, 0, gv, &Ee, NULL, NULL);
    Eg += Ee;
  }
  for (int i = 0; i < 3; ++i) c[i] = 0.5 * L;
  for (int i = 0; i < 3; ++i) F0c[i] = F0[3 * i] * c[0] + F0[3 * i + 1] * c[1] + F0[3 * i + 2] * c[2];
  double ex = -mg.rho * (gv[0] * F0c[0] + gv[1] * F0c[1] + gv[2] * F0c[2]) * L * L * L;
  return fabs(Eg - ex) / fabs(ex);
}

/* int X dV over the box by the rule q [nq] (isoparametric map): the largest relative error of a
 * component against L^4 / 2 */
static double box_first_moment_error(const box_mesh *b, const double (*q)[4], int nq, double L) {
  double S[3] = {0, 0, 0}, e = 0.0;
  for (int el = 0; el < b->ne; ++el)
    for (int iq = 0; iq < nq; ++iq) {
      double N[10], dN[10][3], J0[9] = {0}, Xq[3] = {0, 0, 0};
      fe3d_p2_shape(q[iq], N, dN);
      for (int a = 0; a < 10; ++a)
        for (int i = 0; i < 3; ++i) {
          double Xa = b->X[3 * b->en[10 * el + a] + i];
          Xq[i] += N[a] * Xa;
          for (int j = 0; j < 3; ++j) J0[3 * i + j] += Xa * dN[a][j];
        }
      for (int i = 0; i < 3; ++i) S[i] += q[iq][3] * det3(J0) * Xq[i];
    }
  for (int i = 0; i < 3; ++i) e = fmax(e, fabs(S[i] / (0.5 * L * L * L * L) - 1.0));
  return e;
}

static void test_patch(void) {
  box_mesh b;
  double L = 2e-3;
  box_build(&b, 2, L);
  /* every grid node used, every element positive */
  int *used = calloc((size_t)b.nn, sizeof(int)), nused = 0, n_int = 0;
  for (int k = 0; k < 10 * b.ne; ++k) used[b.en[k]] = 1;
  for (int k = 0; k < b.nn; ++k) { nused += used[k]; n_int += b.interior[k]; }
  CHECK(nused == b.nn, "box: %d of %d nodes used", nused, b.nn);
  free(used);
  /* gravity: exact on the straight-sided box (X det J0 of degree 1); on the curved one below X is
   * quadratic in xi and det J0 cubic, degree 5: exact by the degree-5 rule as well */
  const double F0[9] = {1.08, 0.12, -0.05, -0.09, 0.96, 0.07, 0.04, -0.06, 1.03};
  double eg_straight = box_gravity_error(&b, F0, L);
  CHECK(eg_straight < 1e-12, "gravity energy of the straight box: rel %.3g", eg_straight);
  /* curved interior elements: interior nodes moved at random by 8% of the node spacing */
  double hs = L / (2 * b.n);
  for (int k = 0; k < b.nn; ++k)
    if (b.interior[k])
      for (int d = 0; d < 3; ++d) b.X[3 * k + d] += 0.08 * hs * (2 * urand() - 1);
  fe3d_material m[3];
  mat_init(m);
  static const char *name[3] = {"neo-Hookean", "Mooney-Rivlin", "linear"};
  double eg_curved = box_gravity_error(&b, F0, L);
  printf("patch gravity: -rho g.F0 int X dV: rel error %.1e straight-sided, %.1e curved (degree-5 integrand)\n",
         eg_straight, eg_curved);
  CHECK(eg_curved < 1e-12, "gravity energy of the curved box (degree 5, the rule's degree): rel %.3g", eg_curved);
  /* int X dV on the curved box by the element's rule and by the 5x5x5 rule (degree 7): both exact */
  {
    static double q5[125][4];
    double q4[FE3D_NQ][4];
    fe3d_tet_rule(5, 5, 5, q5);
    fe3d_quadrature(q4);
    double e4 = box_first_moment_error(&b, (const double (*)[4])q4, FE3D_NQ, L);
    double e7 = box_first_moment_error(&b, (const double (*)[4])q5, 125, L);
    printf("patch int X dV on the curved box: rel error %.1e (the element's rule), %.1e (125-point rule)\n", e4, e7);
    CHECK(e7 < 1e-13, "int X dV on the curved box by the degree-7 rule: %.3g", e7);
    CHECK(e4 < 1e-13, "int X dV on the curved box by the element's rule: %.3g", e4);
  }
  double M[3] = {6e4, 2e4, -4e4}, B[3] = {0.03, -0.02, 0.05}, zero[3] = {0, 0, 0};
  double *R = calloc((size_t)(3 * b.nn), sizeof(double));
  for (int im = 0; im < 3; ++im)
    for (int follow = 0; follow < 2; ++follow) {
      fe3d_material mm = m[im];
      memcpy(mm.M, M, sizeof M);
      memset(R, 0, sizeof(double) * 3 * (size_t)b.nn);
      double Et = 0.0, Vt = 0.0;
      int rc = 0;
      for (int e = 0; e < b.ne; ++e) {
        double Xe[10][3], xe[10][3], Ee, Re[30];
        for (int a = 0; a < 10; ++a)
          for (int i = 0; i < 3; ++i) {
            Xe[a][i] = b.X[3 * b.en[10 * e + a] + i];
          }
        for (int a = 0; a < 10; ++a)
          for (int i = 0; i < 3; ++i) xe[a][i] = F0[3 * i] * Xe[a][0] + F0[3 * i + 1] * Xe[a][1] + F0[3 * i + 2] * Xe[a][2];
        rc |= fe3d_element(&mm, (const double (*)[3])Xe, (const double (*)[3])xe, B, follow, zero, &Ee, Re, NULL);
        Et += Ee;
        double q[FE3D_NQ][4];
        fe3d_quadrature(q);
        for (int iq = 0; iq < FE3D_NQ; ++iq) {                        /* volume by the same rule (det J0 is cubic) */
          double N[10], dN[10][3], J0[9] = {0};
          fe3d_p2_shape(q[iq], N, dN);
          for (int a = 0; a < 10; ++a)
            for (int i = 0; i < 3; ++i)
              for (int j = 0; j < 3; ++j) J0[3 * i + j] += Xe[a][i] * dN[a][j];
          Vt += q[iq][3] * det3(J0);
        }
        for (int a = 0; a < 10; ++a)
          for (int i = 0; i < 3; ++i) R[3 * b.en[10 * e + a] + i] += Re[3 * a + i];
      }
      CHECK(rc == 0, "patch: element failed");
      double rin = 0.0, rbd = 0.0;
      for (int k = 0; k < b.nn; ++k)
        for (int i = 0; i < 3; ++i) {
          if (b.interior[k]) rin = fmax(rin, fabs(R[3 * k + i]));
          else rbd = fmax(rbd, fabs(R[3 * k + i]));
        }
      double W, P[9], Wz = 0.0, Pz[9] = {0};
      fe3d_material_eval(&m[im], F0, 0, FE3D_VOL_DISP, &W, P, NULL, NULL, NULL);
      fe3d_magnetic(F0, M, B, follow, &Wz, Pz, NULL);
      double Eex = (W + Wz) * L * L * L;
      printf("patch %-13s %s: %d elements, %d interior nodes: max|R_int|/max|R_bdry| %.2e, |E - (W + W_z) V|/E %.2e,"
             " |V - L^3|/L^3 %.1e\n", name[im], follow ? "R-Zeeman" : "F-Zeeman", b.ne, n_int, rin / rbd,
             fabs(Et - Eex) / fabs(Eex), fabs(Vt - L * L * L) / (L * L * L));
      CHECK(rin < 1e-12 * rbd, "%s follow %d: interior residual %.3g against boundary %.3g", name[im], follow, rin, rbd);
      CHECK(fabs(Et - Eex) < 1e-12 * fabs(Eex), "%s follow %d: energy %.15g vs W(F0) V %.15g", name[im], follow, Et, Eex);
      CHECK(fabs(Vt - L * L * L) < 1e-13 * L * L * L, "box volume %.15g vs %.15g", Vt, L * L * L);
    }
  /* the Zeeman energy alone: -(F0 M).B V */
  for (int follow = 0; follow < 2; ++follow) {
    fe3d_material mz;
    memset(&mz, 0, sizeof mz);
    mz.model = FE3D_MAT_NH;
    memcpy(mz.M, M, sizeof M);
    double Ez = 0.0, ex;
    for (int e = 0; e < b.ne; ++e) {
      double Xe[10][3], xe[10][3], Ee;
      for (int a = 0; a < 10; ++a)
        for (int i = 0; i < 3; ++i) Xe[a][i] = b.X[3 * b.en[10 * e + a] + i];
      for (int a = 0; a < 10; ++a)
        for (int i = 0; i < 3; ++i) xe[a][i] = F0[3 * i] * Xe[a][0] + F0[3 * i + 1] * Xe[a][1] + F0[3 * i + 2] * Xe[a][2];
      fe3d_element(&mz, (const double (*)[3])Xe, (const double (*)[3])xe, B, follow, zero, &Ee, NULL, NULL);
      Ez += Ee;
    }
    double V = L * L * L, RM[3];
    if (follow) {
      double Rr[9];
      fe3d_polar(F0, Rr, NULL, NULL, NULL);
      for (int i = 0; i < 3; ++i) RM[i] = Rr[3 * i] * M[0] + Rr[3 * i + 1] * M[1] + Rr[3 * i + 2] * M[2];
    } else
      for (int i = 0; i < 3; ++i) RM[i] = F0[3 * i] * M[0] + F0[3 * i + 1] * M[1] + F0[3 * i + 2] * M[2];
    ex = -(RM[0] * B[0] + RM[1] * B[1] + RM[2] * B[2]) * V;
    printf("patch Zeeman %s: E %.12e J, closed form %.12e J, rel %.1e\n", follow ? "-(R0 M).B V" : "-(F0 M).B V", Ez,
           ex, fabs(Ez - ex) / fabs(ex));
    CHECK(fabs(Ez - ex) < 1e-12 * fabs(ex), "Zeeman of the box, follow %d: %.15g vs %.15g", follow, Ez, ex);
  }
  free(R);
  box_free(&b);
}

/* ---------------------------------------------------------------- the mixed element */

/* The Taylor-Hood element (fe3d_element_mixed): R = (dL/dx, dL/dp) vs central differences of L,
 * the 34 x 34 Hessian vs central differences of R, each block against its own size; the pressure
 * block -int N N / K; the patch test on the curved box with the exact pressure p = K theta(F0) at
 * every vertex (interior displacement residual and every pressure residual zero, L = W(F0) V). */
static void test_mixed(void) {
  fe3d_material m[3];
  mat_init(m);
  double X[10][3], x[10][3], B[3] = {0.02, -0.04, 0.03}, g[3] = {0.0, -9.81, 2.0};
  element_nodes(X);
  deform(X, x, 0.05e-3);
  static const char *name[3] = {"neo-Hookean", "Mooney-Rivlin", "linear"};
  for (int im = 0; im < 3; ++im)
    for (int follow = 0; follow < 2; ++follow) {
      fe3d_material mm = m[im];
      mm.M[0] = 8e4; mm.M[1] = -3e4; mm.M[2] = 5e4;
      double pv[4], E, R[FE3D_NM], K[FE3D_NM * FE3D_NM], eR[2] = {0, 0}, sR[2] = {0, 0}, eK[3] = {0, 0, 0},
             sK[3] = {0, 0, 0}, asym = 0, ps = 0.05 * mm.K;
      for (int c = 0; c < 4; ++c) pv[c] = ps * (2 * urand() - 1);              /* pressures ~ K theta, theta ~ 0.05 */
      int rc = fe3d_element_mixed(&mm, (const double (*)[3])X, (const double (*)[3])x, pv, B, follow, g, &E, R, K);
      CHECK(rc == 0, "mixed element eval: %d", rc);
      for (int k = 0; k < FE3D_NM; ++k) {
        double xp[10][3], xm[10][3], pp[4], pm[4], Ep, Em, Rp[FE3D_NM], Rm[FE3D_NM];
        double h = k < FE3D_NU ? 1e-9 : 1e-6 * ps;                              /* 1e-6 of the variable's size */
        memcpy(xp, x, sizeof xp); memcpy(xm, x, sizeof xm); memcpy(pp, pv, sizeof pp); memcpy(pm, pv, sizeof pm);
        if (k < FE3D_NU) { xp[k / 3][k % 3] += h; xm[k / 3][k % 3] -= h; }
        else { pp[k - FE3D_NU] += h; pm[k - FE3D_NU] -= h; }
        fe3d_element_mixed(&mm, (const double (*)[3])X, (const double (*)[3])xp, pp, B, follow, g, &Ep, Rp, NULL);
        fe3d_element_mixed(&mm, (const double (*)[3])X, (const double (*)[3])xm, pm, B, follow, g, &Em, Rm, NULL);
        int bk = k >= FE3D_NU;
        eR[bk] = fmax(eR[bk], fabs((Ep - Em) / (2 * h) - R[k]));
        sR[bk] = fmax(sR[bk], fabs(R[k]));
        for (int l = 0; l < FE3D_NM; ++l) {
          int bl = l >= FE3D_NU, blk = bk + bl;                                  /* 0 uu, 1 up, 2 pp */
          eK[blk] = fmax(eK[blk], fabs((Rp[l] - Rm[l]) / (2 * h) - K[FE3D_NM * l + k]));
          sK[blk] = fmax(sK[blk], fabs(K[FE3D_NM * l + k]));
          asym = fmax(asym, fabs(K[FE3D_NM * l + k] - K[FE3D_NM * k + l]) / fmax(sK[blk], 1e-300));
        }
      }
      printf("mixed element %-13s %s: |R-FD|/|R| u %.2e p %.2e; |K-FD|/|K| uu %.2e up %.2e pp %.2e; asym %.1e\n", name[im],
             follow ? "R-Zeeman" : "F-Zeeman", eR[0] / sR[0], eR[1] / sR[1], eK[0] / sK[0], eK[1] / sK[1], eK[2] / sK[2], asym);
      for (int b = 0; b < 2; ++b) CHECK(eR[b] < 1e-6 * sR[b], "%s follow %d: mixed residual block %d vs FD: %.3g", name[im], follow, b, eR[b] / sR[b]);
      for (int b = 0; b < 3; ++b) CHECK(eK[b] < 1e-5 * sK[b], "%s follow %d: mixed tangent block %d vs FD: %.3g", name[im], follow, b, eK[b] / sK[b]);
      CHECK(asym < 1e-12, "%s follow %d: mixed tangent symmetric: %.3g", name[im], follow, asym);
      /* the pressure block is -int N_c N_d / K: on this element, -V/(20 K) (1 + delta_cd) when straight;
       * here its sum is -V/K (partition of unity), V from the displacement residual's rule */
      double spp = 0.0, V = 0.0, q[FE3D_NQ][4];
      for (int c = 0; c < 4; ++c)
        for (int d = 0; d < 4; ++d) spp += K[FE3D_NM * (FE3D_NU + c) + FE3D_NU + d];
      fe3d_quadrature(q);
      for (int iq = 0; iq < FE3D_NQ; ++iq) {
        double N[10], dN[10][3], J0[9] = {0};
        fe3d_p2_shape(q[iq], N, dN);
        for (int a = 0; a < 10; ++a)
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) J0[3 * i + j] += X[a][i] * dN[a][j];
        V += q[iq][3] * det3(J0);
      }
      CHECK(fabs(spp + V / mm.K) < 1e-12 * V / mm.K, "pressure block sum %.6g vs -V/K %.6g", spp, -V / mm.K);
    }
  /* patch test on the curved box */
  box_mesh b;
  double L = 2e-3;
  box_build(&b, 2, L);
  double hs = L / (2 * b.n);
  for (int k = 0; k < b.nn; ++k)
    if (b.interior[k])
      for (int d = 0; d < 3; ++d) b.X[3 * k + d] += 0.08 * hs * (2 * urand() - 1);
  const double F0[9] = {1.08, 0.12, -0.05, -0.09, 0.96, 0.07, 0.04, -0.06, 1.03};
  double M[3] = {6e4, 2e4, -4e4}, zero[3] = {0, 0, 0};
  double *R = calloc((size_t)(3 * b.nn), sizeof(double)), *Rp = calloc((size_t)b.nn, sizeof(double));
  for (int im = 0; im < 3; ++im) {
    fe3d_material mm = m[im];
    memcpy(mm.M, M, sizeof M);
    double W, P[9], th, dth[9];
    fe3d_material_eval(&mm, F0, 0.0, FE3D_VOL_MIXED, &W, P, NULL, &th, dth);
    double pex = mm.K * th, pv[4] = {pex, pex, pex, pex}, Et = 0.0;
    memset(R, 0, sizeof(double) * 3 * (size_t)b.nn);
    memset(Rp, 0, sizeof(double) * (size_t)b.nn);
    int rc = 0;
    for (int e = 0; e < b.ne; ++e) {
      double Xe[10][3], xe[10][3], Ee, Re[FE3D_NM];
      for (int a = 0; a < 10; ++a)
        for (int i = 0; i < 3; ++i) Xe[a][i] = b.X[3 * b.en[10 * e + a] + i];
      for (int a = 0; a < 10; ++a)
        for (int i = 0; i < 3; ++i) xe[a][i] = F0[3 * i] * Xe[a][0] + F0[3 * i + 1] * Xe[a][1] + F0[3 * i + 2] * Xe[a][2];
      rc |= fe3d_element_mixed(&mm, (const double (*)[3])Xe, (const double (*)[3])xe, pv, B, 0, zero, &Ee, Re, NULL);
      Et += Ee;
      for (int a = 0; a < 10; ++a)
        for (int i = 0; i < 3; ++i) R[3 * b.en[10 * e + a] + i] += Re[3 * a + i];
      for (int c = 0; c < 4; ++c) Rp[b.en[10 * e + c]] += Re[FE3D_NU + c];
    }
    CHECK(rc == 0, "mixed patch: element failed");
    double rin = 0.0, rbd = 0.0, rp = 0.0, Wd, Pd[9], Wz = 0.0;
    for (int k = 0; k < b.nn; ++k) {
      rp = fmax(rp, fabs(Rp[k]));
      for (int i = 0; i < 3; ++i) {
        if (b.interior[k]) rin = fmax(rin, fabs(R[3 * k + i]));
        else rbd = fmax(rbd, fabs(R[3 * k + i]));
      }
    }
    fe3d_material_eval(&mm, F0, 0, FE3D_VOL_DISP, &Wd, Pd, NULL, NULL, NULL);
    fe3d_magnetic(F0, M, B, 0, &Wz, NULL, NULL);
    double V = L * L * L, Eex = (Wd + Wz) * V, rps = fabs(th) * V / b.ne;      /* a pressure residual's scale */
    printf("mixed patch %-13s: p = K theta(F0) = %.6g Pa at every vertex: max|R_u,int|/max|R_u,bdry| %.2e, max|R_p| / "
           "(|theta| V/elements) %.2e, |L - W_disp(F0) V|/E %.2e\n", name[im], pex, rin / rbd, rp / rps, fabs(Et - Eex) / fabs(Eex));
    CHECK(rin < 1e-12 * rbd, "%s: mixed interior residual %.3g against boundary %.3g", name[im], rin, rbd);
    CHECK(rp < 1e-12 * rps, "%s: pressure residual %.3g against %.3g", name[im], rp, rps);
    CHECK(fabs(Et - Eex) < 1e-12 * fabs(Eex), "%s: mixed energy %.15g vs W(F0) V %.15g", name[im], Et, Eex);
  }
  free(R);
  free(Rp);
  box_free(&b);
}

int main(int argc, char **argv) {
  const char *g = argc > 1 ? argv[1] : "all";
  int all = !strcmp(g, "all");
  /* each group starts the generator afresh: its figures are the same alone (ctest) or in "all" */
  if (all || !strcmp(g, "shape")) { rng = 2026; test_shape(); }
  if (all || !strcmp(g, "quadrature")) { rng = 2026; test_quadrature(); }
  if (all || !strcmp(g, "material")) { rng = 2026; test_material(); test_magnetic(); }
  if (all || !strcmp(g, "element")) { rng = 2026; test_element(); }
  if (all || !strcmp(g, "patch")) { rng = 2026; test_patch(); }
  if (all || !strcmp(g, "mixed")) { rng = 2026; test_mixed(); }
  return TEST_DONE();
}
