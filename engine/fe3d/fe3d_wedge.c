/* The 18-node (biquadratic-quadratic) wedge: the P2 triangle times the quadratic line, in
 * VTK_BIQUADRATIC_QUADRATIC_WEDGE's node order (fe3d_internal.h), and its rule.
 *
 * Shape functions: N_a(xi, eta, zeta) = T_t(a)(xi, eta) l_l(a)(zeta), T the P2 triangle's
 * (L_i (2 L_i - 1) at the vertices, 4 L_i L_j on the edges; L0 = 1 - xi - eta, L1 = xi,
 * L2 = eta), l the quadratic Lagrange polynomials on 0, 1/2, 1.
 *
 * Quadrature: what the patch test needs on a curved (isoparametric) wedge. dX/dxi and dX/deta
 * are of degree 1 in (xi, eta) and 2 in zeta, dX/dzeta of degree 2 and 1; det(dX/dxi) and
 * det * dN/dX (the cofactor columns times dN/dxi) are of degree 4 in (xi, eta) and 5 in zeta.
 * Dunavant's symmetric 6-point rule (D. A. Dunavant, "High degree efficient symmetrical Gaussian
 * quadrature rules for the triangle", Int. J. Numer. Meth. Eng. 21 (1985) 1129-1148, the degree-4
 * rule; positive weights, points inside) times 3-point Gauss-Legendre (degree 5) integrates both
 * exactly: 18 points. The test checks every monomial against its exact integral.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"

#include <string.h>

const int fe3d_wedge_tri[FE3D_WN] = {0, 1, 2, 0, 1, 2, 3, 4, 5, 3, 4, 5, 0, 1, 2, 3, 4, 5};
const int fe3d_wedge_line[FE3D_WN] = {0, 0, 0, 2, 2, 2, 0, 0, 0, 2, 2, 2, 1, 1, 1, 1, 1, 1};
const double fe3d_wedge_ref_nodes[FE3D_WN][3] = {
    {0, 0, 0},     {1, 0, 0},     {0, 1, 0},     {0, 0, 1},     {1, 0, 1},     {0, 1, 1},
    {0.5, 0, 0},   {0.5, 0.5, 0}, {0, 0.5, 0},   {0.5, 0, 1},   {0.5, 0.5, 1}, {0, 0.5, 1},
    {0, 0, 0.5},   {1, 0, 0.5},   {0, 1, 0.5},   {0.5, 0, 0.5}, {0.5, 0.5, 0.5}, {0, 0.5, 0.5}};

/* the P2 triangle: T [6], dT [6][2] at (xi, eta) */
static void tri_p2(double xi, double eta, double T[6], double dT[6][2]) {
  static const int edge[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  static const double dL[3][2] = {{-1, -1}, {1, 0}, {0, 1}};
  double L[3] = {1.0 - xi - eta, xi, eta};
  for (int i = 0; i < 3; ++i) {
    T[i] = L[i] * (2.0 * L[i] - 1.0);
    for (int b = 0; b < 2; ++b) dT[i][b] = (4.0 * L[i] - 1.0) * dL[i][b];
  }
  for (int e = 0; e < 3; ++e) {
    int i = edge[e][0], j = edge[e][1];
    T[3 + e] = 4.0 * L[i] * L[j];
    for (int b = 0; b < 2; ++b) dT[3 + e][b] = 4.0 * (L[j] * dL[i][b] + L[i] * dL[j][b]);
  }
}

void fe3d_wedge_shape(const double xi[3], double N[FE3D_WN], double dN[FE3D_WN][3]) {
  double T[6], dT[6][2], z = xi[2];
  double l[3] = {(1.0 - z) * (1.0 - 2.0 * z), 4.0 * z * (1.0 - z), z * (2.0 * z - 1.0)};
  double dl[3] = {4.0 * z - 3.0, 4.0 - 8.0 * z, 4.0 * z - 1.0};
  tri_p2(xi[0], xi[1], T, dT);
  for (int a = 0; a < FE3D_WN; ++a) {
    int t = fe3d_wedge_tri[a], k = fe3d_wedge_line[a];
    N[a] = T[t] * l[k];
    dN[a][0] = dT[t][0] * l[k];
    dN[a][1] = dT[t][1] * l[k];
    dN[a][2] = T[t] * dl[k];
  }
}

void fe3d_wedge_quadrature(double q[FE3D_WQ][4]) {
  /* Dunavant 1985, degree 4: weights (of the unit-area triangle) and the orbits (a, a, 1 - 2a) */
  static const double tw[2] = {0.223381589678011, 0.109951743655322};
  static const double ta[2] = {0.445948490915965, 0.091576213509771};
  double tp[FE3D_WQT][3], zx[FE3D_WQL], zw[FE3D_WQL];
  for (int o = 0; o < 2; ++o) {
    double a = ta[o], b = 1.0 - 2.0 * a;
    double pts[3][2] = {{a, a}, {b, a}, {a, b}};
    for (int k = 0; k < 3; ++k) {
      tp[3 * o + k][0] = pts[k][0];
      tp[3 * o + k][1] = pts[k][1];
      tp[3 * o + k][2] = 0.5 * tw[o];                                      /* area 1/2 */
    }
  }
  fe3d_gauss_legendre(FE3D_WQL, zx, zw);
  for (int i = 0; i < FE3D_WQT; ++i)
    for (int k = 0; k < FE3D_WQL; ++k) {
      double *r = q[FE3D_WQL * i + k];
      r[0] = tp[i][0]; r[1] = tp[i][1]; r[2] = zx[k]; r[3] = tp[i][2] * zw[k];
    }
}

int fe3d_wedge_element(const fe3d_material *m, const double X[FE3D_WN][3], const double x[FE3D_WN][3],
                       const double B[3], int follow, const double g[3], double *E, double R[FE3D_WU],
                       double K[FE3D_WU * FE3D_WU]) {
  double q[FE3D_WQ][4];
  fe3d_wedge_quadrature(q);
  if (E) *E = 0.0;
  if (R) memset(R, 0, FE3D_WU * sizeof *R);
  if (K) memset(K, 0, FE3D_WU * FE3D_WU * sizeof *K);
  for (int iq = 0; iq < FE3D_WQ; ++iq) {
    double N[FE3D_WN], dNr[FE3D_WN][3], dNX[FE3D_WN][3], det;
    fe3d_wedge_shape(q[iq], N, dNr);
    if (fe3d_reference_gradients(FE3D_WN, X, (const double (*)[3])dNr, dNX, &det))
      MF_FAIL(MF_ERR_INPUT, "3D wedge: reference Jacobian det %g <= 0 at point %d (inverted or degenerate mesh)", det,
              iq);
    int st = fe3d_point(m, FE3D_WN, N, (const double (*)[3])dNX, x, q[iq][3] * det, B, follow, g, E, R, K);
    if (st) return st;
  }
  if (K) fe3d_mirror_tangent(FE3D_WN, K);
  return 0;
}
