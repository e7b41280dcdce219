/* The P2 tetrahedron in displacement form: energy, residual and tangent of the hyperelastic
 * (or linear) material, the Zeeman energy and gravity, by the element's rule (fe3d_shape.c, degree 5).
 *   E = sum_q [W(F) + W_zeeman(F) - rho g.x] w_q det(dX/dxi)
 *   R_(a i) = sum_q [P_ij dN_a/dX_j - rho g_i N_a] w_q det
 *   K_(a i)(b k) = sum_q A_ijkl dN_a/dX_j dN_b/dX_l w_q det
 * The per-point work (fe3d_reference_gradients, fe3d_point) is shared with the 18-node wedge
 * (fe3d_wedge.c): an element is its shape functions, its rule and this loop.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"

#include <math.h>
#include <string.h>

int fe3d_reference_gradients(int nn, const double (*X)[3], const double (*dNr)[3], double (*dNX)[3], double *det) {
  double J0[9] = {0}, Ji[9];
  for (int a = 0; a < nn; ++a)
    for (int i = 0; i < 3; ++i)
      for (int b = 0; b < 3; ++b) J0[3 * i + b] += X[a][i] * dNr[a][b];    /* dX_i/dxi_b */
  Ji[0] = J0[4] * J0[8] - J0[5] * J0[7]; Ji[1] = J0[2] * J0[7] - J0[1] * J0[8]; Ji[2] = J0[1] * J0[5] - J0[2] * J0[4];
  Ji[3] = J0[5] * J0[6] - J0[3] * J0[8]; Ji[4] = J0[0] * J0[8] - J0[2] * J0[6]; Ji[5] = J0[2] * J0[3] - J0[0] * J0[5];
  Ji[6] = J0[3] * J0[7] - J0[4] * J0[6]; Ji[7] = J0[1] * J0[6] - J0[0] * J0[7]; Ji[8] = J0[0] * J0[4] - J0[1] * J0[3];
  double d = J0[0] * Ji[0] + J0[1] * Ji[3] + J0[2] * Ji[6];
  *det = d;
  if (!(d > 0.0)) return -1;
  for (int a = 0; a < nn; ++a)
    for (int j = 0; j < 3; ++j)                                             /* dN/dX_j = dN/dxi_b (J0^-1)_bj */
      dNX[a][j] = (dNr[a][0] * Ji[j] + dNr[a][1] * Ji[3 + j] + dNr[a][2] * Ji[6 + j]) / d;
  return 0;
}

/* K += B^T A B w: K_(a i)(b k) += A_ijkl dN_a,j dN_b,l w (K is (3 nn) x (3 nn), leading dimension
 * ld), every block or (upper) the blocks b >= a only: K is symmetric (A has the major symmetry
 * A_ijkl = A_klij) and fe3d_mirror_tangent fills the rest once per element */
static void tangent_blocks(int nn, const double A[81], const double (*dNX)[3], double w, double *K, int ld, int upper) {
  for (int a = 0; a < nn; ++a)
    for (int i = 0; i < 3; ++i) {
      double Ab[3][3];                                                      /* (A_ij.. dN_a,j)_(k l) */
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) {
          const double *Ar = A + 9 * (3 * i) + 3 * k + l;
          Ab[k][l] = (Ar[0] * dNX[a][0] + Ar[9] * dNX[a][1] + Ar[18] * dNX[a][2]) * w;
        }
      double *row = K + (size_t)(3 * a + i) * (size_t)ld;
      for (int b = upper ? a : 0; b < nn; ++b)
        for (int k = 0; k < 3; ++k)
          row[3 * b + k] += Ab[k][0] * dNX[b][0] + Ab[k][1] * dNX[b][1] + Ab[k][2] * dNX[b][2];
    }
}

void fe3d_add_tangent(const double A[81], const double dNX[FE3D_NN][3], double w, double *K, int ld) {
  tangent_blocks(FE3D_NN, A, (const double(*)[3])dNX, w, K, ld, 0);
}

void fe3d_mirror_tangent(int nn, double *K) {
  const int nu = 3 * nn;
  for (int r = 0; r < nu; ++r)
    for (int c = 3 * (r / 3 + 1); c < nu; ++c) K[(size_t)c * nu + r] = K[(size_t)r * nu + c];
}

int fe3d_point(const fe3d_material *m, int nn, const double *N, const double (*dNX)[3], const double (*x)[3], double w,
               const double B[3], int follow, const double g[3], double *E, double *R, double *K) {
  double F[9] = {0}, xq[3] = {0, 0, 0};
  for (int a = 0; a < nn; ++a)
    for (int i = 0; i < 3; ++i) {
      xq[i] += N[a] * x[a][i];
      for (int j = 0; j < 3; ++j) F[3 * i + j] += x[a][i] * dNX[a][j];     /* F = x (x) grad N */
    }
  double W, P[9], A[81];
  int st = fe3d_material_eval(m, F, 0.0, FE3D_VOL_DISP, &W, P, K ? A : NULL, NULL, NULL);
  if (!st) st = fe3d_magnetic(F, m->M, B, follow, &W, P, K ? A : NULL);
  if (st) return st;
  W -= m->rho * (g[0] * xq[0] + g[1] * xq[1] + g[2] * xq[2]);               /* - rho g . x */
  if (E) *E += W * w;
  if (R)
    for (int a = 0; a < nn; ++a)
      for (int i = 0; i < 3; ++i)                                           /* R += (B^T P - N rho g) w */
        R[3 * a + i] += (P[3 * i] * dNX[a][0] + P[3 * i + 1] * dNX[a][1] + P[3 * i + 2] * dNX[a][2] -
                         m->rho * g[i] * N[a]) * w;
  if (K) tangent_blocks(nn, A, dNX, w, K, 3 * nn, 1);
  return 0;
}

int fe3d_element(const fe3d_material *m, const double X[FE3D_NN][3], const double x[FE3D_NN][3], const double B[3],
                 int follow, const double g[3], double *E, double R[FE3D_NU], double K[FE3D_NU * FE3D_NU]) {
  double q[FE3D_NQ][4];
  fe3d_quadrature(q);
  if (E) *E = 0.0;
  if (R) memset(R, 0, FE3D_NU * sizeof *R);
  if (K) memset(K, 0, FE3D_NU * FE3D_NU * sizeof *K);
  for (int iq = 0; iq < FE3D_NQ; ++iq) {
    double N[FE3D_NN], dNr[FE3D_NN][3], dNX[FE3D_NN][3], det;
    fe3d_p2_shape(q[iq], N, dNr);
    if (fe3d_reference_gradients(FE3D_NN, X, (const double (*)[3])dNr, dNX, &det))
      MF_FAIL(MF_ERR_INPUT, "3D element: reference Jacobian det %g <= 0 at point %d (inverted or degenerate mesh)",
              det, iq);
    int st = fe3d_point(m, FE3D_NN, N, (const double (*)[3])dNX, x, q[iq][3] * det, B, follow, g, E, R, K);
    if (st) return st;
  }
  if (K) fe3d_mirror_tangent(FE3D_NN, K);
  return 0;
}
