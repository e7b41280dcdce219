/* The mixed u-p form of the 3D solver: Taylor-Hood tetrahedra (P2 displacement, continuous P1
 * pressure at the vertices), perturbed Lagrangian
 *   L(u, p) = sum_e int [W_iso(F) + p theta - p^2/(2K) + W_zeeman - rho g.x] dV,  theta = J - 1.
 * L is concave and quadratic in p: dL/dp = Theta(u) - M_K p with Theta_c = int N_c theta dV and
 * M_K = int N_c N_d / K dV (positive definite, constant). The pressures are eliminated exactly at
 * every state, p(u) = M_K^-1 Theta(u), so the solver minimises the reduced energy
 * Pi(u) = L(u, p(u)) with the displacement form's Newton, line search and shifts unchanged:
 * dPi/du = dL/du at p(u) (dL/dp = 0 there), and the Newton step of Pi is the u part of the
 * saddle-point solve [K_uu B^T; B -M_K] (du, dp) = (-R_u, 0), whose Schur complement
 * K_uu + B^T M_K^-1 B is Pi's Hessian. The saddle matrix is quasi-definite when K_uu is positive
 * definite, so CHOLMOD's simplicial LDL^T without pivoting factors it; by Haynsworth's inertia
 * theorem it has n_p + (negative eigenvalues of Pi's Hessian) negative pivots.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"

#include <math.h>
#include <string.h>

#define FE3D_MIXED_SHIFTS 30  /* shift increases (x 10 each) before the tangent counts as singular */

/* the P1 pressure shape functions (the barycentrics) at a reference point */
static void p1_shape(const double xi[3], double L[FE3D_NPV]) {
  L[0] = 1.0 - xi[0] - xi[1] - xi[2];
  L[1] = xi[0];
  L[2] = xi[1];
  L[3] = xi[2];
}

/* the coupling and pressure blocks of the Hessian at a point: K_(a i) c += dtheta_ij dN_a,j N_c w
 * (and its transpose), K_cd -= N_c N_d / K w */
static void add_mixed_blocks(const double dth[9], const double dNX[FE3D_NN][3], const double Lp[FE3D_NPV], double Kb,
                             double w, double *K) {
  for (int a = 0; a < FE3D_NN; ++a)
    for (int i = 0; i < 3; ++i) {
      double gi = (dth[3 * i] * dNX[a][0] + dth[3 * i + 1] * dNX[a][1] + dth[3 * i + 2] * dNX[a][2]) * w;
      for (int c = 0; c < FE3D_NPV; ++c) {
        K[(3 * a + i) * FE3D_NM + FE3D_NU + c] += gi * Lp[c];
        K[(FE3D_NU + c) * FE3D_NM + 3 * a + i] += gi * Lp[c];
      }
    }
  for (int c = 0; c < FE3D_NPV; ++c)
    for (int d = 0; d < FE3D_NPV; ++d) K[(FE3D_NU + c) * FE3D_NM + FE3D_NU + d] -= Lp[c] * Lp[d] / Kb * w;
}

int fe3d_element_mixed(const fe3d_material *m, const double X[FE3D_NN][3], const double x[FE3D_NN][3],
                       const double p[FE3D_NPV], const double B[3], int follow, const double g[3], double *E,
                       double R[FE3D_NM], double K[FE3D_NM * FE3D_NM]) {
  double q[FE3D_NQ][4];
  fe3d_quadrature(q);
  if (E) *E = 0.0;
  if (R) memset(R, 0, FE3D_NM * sizeof *R);
  if (K) memset(K, 0, FE3D_NM * FE3D_NM * sizeof *K);
  for (int iq = 0; iq < FE3D_NQ; ++iq) {
    double N[FE3D_NN], dNr[FE3D_NN][3], dNX[FE3D_NN][3], Lp[FE3D_NPV], det;
    fe3d_p2_shape(q[iq], N, dNr);
    p1_shape(q[iq], Lp);
    if (fe3d_reference_gradients(FE3D_NN, X, (const double(*)[3])dNr, dNX, &det))
      MF_FAIL(MF_ERR_INPUT, "3D mixed element: reference Jacobian det %g <= 0 at point %d (inverted or degenerate mesh)",
              det, iq);
    double w = q[iq][3] * det, F[9] = {0}, xq[3] = {0, 0, 0}, pq = 0.0;
    for (int a = 0; a < FE3D_NN; ++a)
      for (int i = 0; i < 3; ++i) {
        xq[i] += N[a] * x[a][i];
        for (int j = 0; j < 3; ++j) F[3 * i + j] += x[a][i] * dNX[a][j];   /* F = x (x) grad N */
      }
    for (int c = 0; c < FE3D_NPV; ++c) pq += Lp[c] * p[c];                 /* p = N_c p_c */
    double W, P[9], A[81], th, dth[9];
    int st = fe3d_material_eval(m, F, pq, FE3D_VOL_MIXED, &W, P, K ? A : NULL, &th, dth);
    if (!st) st = fe3d_magnetic(F, m->M, B, follow, &W, P, K ? A : NULL);
    if (st) return st;
    W -= m->rho * (g[0] * xq[0] + g[1] * xq[1] + g[2] * xq[2]);             /* - rho g . x */
    if (E) *E += W * w;
    if (R) {
      for (int a = 0; a < FE3D_NN; ++a)
        for (int i = 0; i < 3; ++i)                                         /* R_u += (B^T P - N rho g) w */
          R[3 * a + i] += (P[3 * i] * dNX[a][0] + P[3 * i + 1] * dNX[a][1] + P[3 * i + 2] * dNX[a][2] -
                           m->rho * g[i] * N[a]) * w;
      for (int c = 0; c < FE3D_NPV; ++c) R[FE3D_NU + c] += Lp[c] * (th - pq / m->K) * w; /* R_p += N (theta - p/K) w */
    }
    if (K) {
      fe3d_add_tangent(A, dNX, w, K, FE3D_NM);
      add_mixed_blocks(dth, dNX, Lp, m->K, w, K);
    }
  }
  return 0;
}

/* the element's M_K block int N_c N_d / K dV [16] */
static int pressure_mass(const fe3d_material *m, const double X[FE3D_NN][3], double Me[FE3D_NPV * FE3D_NPV]) {
  double q[FE3D_NQ][4];
  fe3d_quadrature(q);
  memset(Me, 0, FE3D_NPV * FE3D_NPV * sizeof *Me);
  for (int iq = 0; iq < FE3D_NQ; ++iq) {
    double N[FE3D_NN], dNr[FE3D_NN][3], dNX[FE3D_NN][3], Lp[FE3D_NPV], det;
    fe3d_p2_shape(q[iq], N, dNr);
    p1_shape(q[iq], Lp);
    if (fe3d_reference_gradients(FE3D_NN, X, (const double(*)[3])dNr, dNX, &det))
      MF_FAIL(MF_ERR_INPUT, "3D mixed element: reference Jacobian det %g <= 0 at point %d", det, iq);
    for (int c = 0; c < FE3D_NPV; ++c)
      for (int d = 0; d < FE3D_NPV; ++d) Me[FE3D_NPV * c + d] += Lp[c] * Lp[d] / m->K * q[iq][3] * det;
  }
  return 0;
}

static void element_nodes(const mf_fe3d *fe, int e, const double *u, double X[FE3D_NN][3], double x[FE3D_NN][3]) {
  const int *n = fe->en + 10 * e;
  for (int a = 0; a < FE3D_NN; ++a)
    for (int c = 0; c < 3; ++c) {
      X[a][c] = fe->X[3 * n[a] + c];
      x[a][c] = X[a][c] + (u ? u[3 * n[a] + c] : 0.0);
    }
}

/* M_K = int N_c N_d / K dV over the mesh (K of each element's material, the effects' factors
 * included), assembled and factored; again whenever a parameter changes a bulk modulus */
static int mass_assemble(mf_fe3d *fe) {
  mf_sparse_zero(fe->Mk);
  for (int e = 0; e < fe->n_elem; ++e) {
    double X[FE3D_NN][3], x[FE3D_NN][3], Me[FE3D_NPV * FE3D_NPV];
    fe3d_material tmp;
    element_nodes(fe, e, NULL, X, x);
    MF_CALL(pressure_mass(fe3d_element_material(fe, e, &tmp), (const double(*)[3])X, Me));
    mf_sparse_add_element(fe->Mk, e, Me, FE3D_NPV);
  }
  MF_CALL(mf_sparse_factor(fe->Mk, 0.0));
  int neg = 0, nz = 0;
  mf_sparse_inertia(fe->Mk, &neg, &nz);
  MF_CHECK(neg == 0 && nz == 0, MF_ERR_INPUT, "3D FE: the pressure mass matrix is not positive definite (%d, %d)", neg, nz);
  fe->mk_stale = 0;
  return 0;
}

/* the pattern of M_K over the vertex pressures (one symbolic analysis), then M_K itself */
static int mass_setup(mf_fe3d *fe) {
  int err = 0, *ptr = NULL, *len = NULL, *pd = NULL;
  MF_MALLOC_GOTO(ptr, fe->n_elem, int);
  MF_MALLOC_GOTO(len, fe->n_elem, int);
  MF_MALLOC_GOTO(pd, FE3D_NPV * (size_t)fe->n_elem, int);
  for (int e = 0; e < fe->n_elem; ++e) {
    ptr[e] = FE3D_NPV * e;
    len[e] = FE3D_NPV;
    for (int c = 0; c < FE3D_NPV; ++c) pd[FE3D_NPV * e + c] = fe->pidx[fe->en[10 * e + c]];
  }
  MF_CALL_GOTO(mf_sparse_create_pattern(fe->n_p, fe->n_elem, ptr, len, pd, MF_SPARSE_SPD, "3D FE pressure mass", &fe->Mk));
  MF_CALL_GOTO(mass_assemble(fe));
done:
  mf_free(ptr);
  mf_free(len);
  mf_free(pd);
  return err;
}

int fe3d_mixed_setup(mf_fe3d *fe) {
  int err = 0, *ptr = NULL, *len = NULL;
  MF_MALLOC_GOTO(fe->pidx, fe->n_nodes, int);
  for (int i = 0; i < fe->n_nodes; ++i) fe->pidx[i] = -1;
  for (int e = 0; e < fe->n_elem; ++e)                                    /* the vertices, in element order */
    for (int c = 0; c < FE3D_NPV; ++c)
      if (fe->pidx[fe->en[10 * e + c]] < 0) fe->pidx[fe->en[10 * e + c]] = fe->n_p++;
  fe->n_sys = fe->n_free + fe->n_p;
  MF_MALLOC_GOTO(fe->medof, FE3D_NM * (size_t)fe->n_elem, int);
  MF_MALLOC_GOTO(ptr, fe->n_elem, int);
  MF_MALLOC_GOTO(len, fe->n_elem, int);
  for (int e = 0; e < fe->n_elem; ++e) {
    int *d = fe->medof + FE3D_NM * (size_t)e;
    for (int a = 0; a < FE3D_NN; ++a)
      for (int c = 0; c < 3; ++c) d[3 * a + c] = fe->fmap[3 * fe->en[10 * e + a] + c];
    for (int c = 0; c < FE3D_NPV; ++c) d[FE3D_NU + c] = fe->n_free + fe->pidx[fe->en[10 * e + c]];
    ptr[e] = FE3D_NM * e;
    len[e] = FE3D_NM;
  }
  MF_CALL_GOTO(mf_sparse_create_pattern(fe->n_sys, fe->n_elem, ptr, len, fe->medof, MF_SPARSE_LDL, "3D FE mixed tangent",
                                        &fe->K));
  fe->st.nnz_K = mf_sparse_nnz(fe->K);
  MF_MALLOC_GOTO(fe->p, fe->n_p, double);
  MF_CALL_GOTO(mass_setup(fe));
done:
  mf_free(ptr);
  mf_free(len);
  return err;
}

/* the pressures of state u: p = M_K^-1 Theta(u), Theta_c = int N_c theta dV (dL/dp at p = 0) */
static int eliminate_pressure(mf_fe3d *fe, const double *Bv, const double *g, const double *u) {
  static const double p0[FE3D_NPV] = {0, 0, 0, 0};
  memset(fe->p, 0, (size_t)fe->n_p * sizeof *fe->p);
  for (int e = 0; e < fe->n_elem; ++e) {
    double X[FE3D_NN][3], x[FE3D_NN][3], Re[FE3D_NM];
    element_nodes(fe, e, u, X, x);
    fe3d_material tmp;
    int rc = fe3d_element_mixed(fe3d_element_material(fe, e, &tmp), (const double(*)[3])X, (const double(*)[3])x, p0, Bv,
                                fe->opt.follow, g, NULL, Re, NULL);
    if (rc) return rc;
    for (int c = 0; c < FE3D_NPV; ++c) fe->p[fe->pidx[fe->en[10 * e + c]]] += Re[FE3D_NU + c];
  }
  return mf_sparse_solve(fe->Mk, 1, fe->p, fe->n_p);
}

int fe3d_mixed_assemble(mf_fe3d *fe, double B, const double *u, double *E, double *R, double *Rabs, int tangent) {
  double t0 = mf_clock_seconds();
  double Bv[3] = {B * fe->field_dir[0], B * fe->field_dir[1], B * fe->field_dir[2]};
  double g[3], Ke[FE3D_NM * FE3D_NM];
  fe3d_gravity_vector(fe, g);
  if (fe->mk_stale) MF_CALL(mass_assemble(fe));
  *E = 0.0;
  memset(R, 0, (size_t)fe->n_state * sizeof *R);
  if (Rabs) memset(Rabs, 0, (size_t)fe->n_state * sizeof *Rabs);
  int rc = eliminate_pressure(fe, Bv, g, u);
  if (tangent) mf_sparse_zero(fe->K);
  for (int e = 0; e < fe->n_elem && !rc; ++e) {
    const int *n = fe->en + 10 * e;
    double X[FE3D_NN][3], x[FE3D_NN][3], Re[FE3D_NM], pe[FE3D_NPV], Ee = 0.0;
    element_nodes(fe, e, u, X, x);
    for (int c = 0; c < FE3D_NPV; ++c) pe[c] = fe->p[fe->pidx[n[c]]];
    fe3d_material tmp;
    rc = fe3d_element_mixed(fe3d_element_material(fe, e, &tmp), (const double(*)[3])X, (const double(*)[3])x, pe, Bv,
                            fe->opt.follow, g, &Ee, Re, tangent ? Ke : NULL);
    if (rc) break;
    *E += Ee;
    for (int a = 0; a < FE3D_NN; ++a)
      for (int c = 0; c < 3; ++c) {
        R[3 * n[a] + c] += Re[3 * a + c];
        if (Rabs) Rabs[3 * n[a] + c] += fabs(Re[3 * a + c]);
      }
    if (tangent) mf_sparse_add_element(fe->K, e, Ke, FE3D_NM);
  }
  fe->st.t_assemble += mf_clock_seconds() - t0;
  return rc;
}

/* add s to the displacement block's diagonal (columns < n_free; rows sorted: the diagonal last) */
static void shift_displacements(mf_fe3d *fe, double s) {
  const int *Ap, *Ai;
  double *Ax = mf_sparse_values(fe->K);
  mf_sparse_pattern(fe->K, &Ap, &Ai);
  for (int j = 0; j < fe->n_free; ++j)
    if (Ap[j + 1] > Ap[j] && Ai[Ap[j + 1] - 1] == j) Ax[Ap[j + 1] - 1] += s;
}

int fe3d_mixed_factor(mf_fe3d *fe, int *neg) {
  double t0 = mf_clock_seconds();
  int rc = 0, n = 0, nz = 0;
  MF_CALL(mf_sparse_factor(fe->K, 0.0));
  fe->st.factorizations++;
  mf_sparse_inertia(fe->K, &n, &nz);
  *neg = nz > 0 ? -1 : n - fe->n_p;                                        /* n_p negative pivots are -M_K */
  if (*neg != 0) {
    const int *Ap, *Ai;
    const double *Ax = mf_sparse_values(fe->K);
    mf_sparse_pattern(fe->K, &Ap, &Ai);
    double dmax = 0.0, added = 0.0, s;
    for (int j = 0; j < fe->n_free; ++j)
      if (Ap[j + 1] > Ap[j] && Ai[Ap[j + 1] - 1] == j) dmax = fmax(dmax, fabs(Ax[Ap[j + 1] - 1]));
    s = fmax(1e-8 * dmax, 0.1 * fe->shift);
    int n2 = -1, z2 = 1, k = 0;
    for (; k < FE3D_MIXED_SHIFTS && (n2 != fe->n_p || z2 != 0); ++k, s *= 10.0) {
      shift_displacements(fe, s - added);                                  /* K_uu + s I, -M_K kept */
      added = s;
      rc = mf_sparse_factor(fe->K, 0.0);
      if (rc) break;
      fe->st.factorizations++;
      mf_sparse_inertia(fe->K, &n2, &z2);
    }
    shift_displacements(fe, -added);
    if (rc) return rc;
    fe->st.shifted++;
    if (n2 != fe->n_p || z2 != 0) rc = 1;
    else fe->shift = s / 10.0;
  }
  fe->st.t_factor += mf_clock_seconds() - t0;
  return rc;
}
