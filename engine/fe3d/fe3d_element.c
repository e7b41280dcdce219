/* The P2 tetrahedron in displacement form: energy, residual and tangent of the hyperelastic
 * (or linear) material, the Zeeman energy and gravity, by the degree-4 rule (fe3d_shape.c).
 *   E = sum_q [W(F) + W_zeeman(F) - rho g.x] w_q det(dX/dxi)
 *   R_(a i) = sum_q [P_ij dN_a/dX_j - rho g_i N_a] w_q det
 *   K_(a i)(b k) = sum_q A_ijkl dN_a/dX_j dN_b/dX_l w_q det
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"

#include <math.h>
#include <string.h>

int fe3d_reference_gradients(const double X[FE3D_NN][3], const double dNr[FE3D_NN][3], double dNX[FE3D_NN][3],
                               double *det) {
  double J0[9] = {0}, Ji[9];
  for (int a = 0; a < FE3D_NN; ++a)
    for (int i = 0; i < 3; ++i)
      for (int b = 0; b < 3; ++b) J0[3 * i + b] += X[a][i] * dNr[a][b];    /* dX_i/dxi_b */
  Ji[0] = J0[4] * J0[8] - J0[5] * J0[7]; Ji[1] = J0[2] * J0[7] - J0[1] * J0[8]; Ji[2] = J0[1] * J0[5] - J0[2] * J0[4];
  Ji[3] = J0[5] * J0[6] - J0[3] * J0[8]; Ji[4] = J0[0] * J0[8] - J0[2] * J0[6]; Ji[5] = J0[2] * J0[3] - J0[0] * J0[5];
  Ji[6] = J0[3] * J0[7] - J0[4] * J0[6]; Ji[7] = J0[1] * J0[6] - J0[0] * J0[7]; Ji[8] = J0[0] * J0[4] - J0[1] * J0[3];
  double d = J0[0] * Ji[0] + J0[1] * Ji[3] + J0[2] * Ji[6];
  *det = d;
  if (!(d > 0.0)) return -1;
  for (int a = 0; a < FE3D_NN; ++a)
    for (int j = 0; j < 3; ++j)                                             /* dN/dX_j = dN/dxi_b (J0^-1)_bj */
      dNX[a][j] = (dNr[a][0] * Ji[j] + dNr[a][1] * Ji[3 + j] + dNr[a][2] * Ji[6 + j]) / d;
  return 0;
}

void fe3d_add_tangent(const double A[81], const double dNX[FE3D_NN][3], double w, double *K, int ld) {
  for (int a = 0; a < FE3D_NN; ++a)
    for (int i = 0; i < 3; ++i) {
      double Ab[3][3];                                                      /* (A_ij.. dN_a,j)_(k l) */
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) {
          const double *Ar = A + 9 * (3 * i) + 3 * k + l;
          Ab[k][l] = (Ar[0] * dNX[a][0] + Ar[9] * dNX[a][1] + Ar[18] * dNX[a][2]) * w;
        }
      double *row = K + (size_t)(3 * a + i) * (size_t)ld;
      for (int b = 0; b < FE3D_NN; ++b)
        for (int k = 0; k < 3; ++k)
          row[3 * b + k] += Ab[k][0] * dNX[b][0] + Ab[k][1] * dNX[b][1] + Ab[k][2] * dNX[b][2];
    }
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
    if (fe3d_reference_gradients(X, dNr, dNX, &det))
      MF_FAIL(MF_ERR_INPUT, "3D element: reference Jacobian det %g <= 0 at point %d (inverted or degenerate mesh)",
              det, iq);
    double w = q[iq][3] * det, F[9] = {0}, xq[3] = {0, 0, 0};
    for (int a = 0; a < FE3D_NN; ++a)
      for (int i = 0; i < 3; ++i) {
        xq[i] += N[a] * x[a][i];
        for (int j = 0; j < 3; ++j) F[3 * i + j] += x[a][i] * dNX[a][j];   /* F = x (x) grad N */
      }
    double W, P[9], A[81];
    int st = fe3d_material_eval(m, F, 0.0, FE3D_VOL_DISP, &W, P, K ? A : NULL, NULL, NULL);
    if (!st) st = fe3d_magnetic(F, m->M, B, follow, &W, P, K ? A : NULL);
    if (st) return st;
    W -= m->rho * (g[0] * xq[0] + g[1] * xq[1] + g[2] * xq[2]);             /* - rho g . x */
    if (E) *E += W * w;
    if (R)
      for (int a = 0; a < FE3D_NN; ++a)
        for (int i = 0; i < 3; ++i)                                         /* R += (B^T P - N rho g) w */
          R[3 * a + i] += (P[3 * i] * dNX[a][0] + P[3 * i + 1] * dNX[a][1] + P[3 * i + 2] * dNX[a][2] -
                           m->rho * g[i] * N[a]) * w;
    if (K) fe3d_add_tangent(A, dNX, w, K, FE3D_NU);
  }
  return 0;
}
