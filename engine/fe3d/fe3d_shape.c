/* The 10-node tetrahedron (gmsh node order) and its quadrature.
 *
 * Node order (gmsh MSH element type 11, "Tetrahedron10", the reference manual's node-ordering
 * section): vertices 0 (0,0,0), 1 (1,0,0), 2 (0,1,0), 3 (0,0,1); edge nodes 4 (0-1), 5 (1-2),
 * 6 (2-0), 7 (3-0), 8 (3-2), 9 (3-1). VTK_QUADRATIC_TETRA takes the edges (0-1) (1-2) (2-0)
 * (0-3) (1-3) (2-3): its nodes 8 and 9 are gmsh's 9 and 8.
 *
 * Quadrature. The element's rule is the symmetric 14-point rule of degree 5 (F. D. Witherden,
 * P. E. Vincent, "On the identification of symmetric quadrature rules for finite element
 * methods", Comput. Math. Appl. 69 (2015) 1232-1241; the same points as Walkington's (2000)
 * 14-point rule): in barycentric coordinates two S31 orbits (a, a, a, 1 - 3a), 4 points each,
 * and one S22 orbit (b, b, 1/2 - b, 1/2 - b), 6 points. Its six parameters (a1, w1, a2, w2, b,
 * w3) solve the six moment equations of the S4-invariant polynomials of degree <= 5 (degrees
 * 0, 2, 3, 4, 4, 5); the digits below are the published values refined by Gauss-Newton on all
 * 56 monomial moments of degree <= 5 in 40-digit arithmetic (residual 3e-42), which reproduced
 * them to their 16 digits. Weights positive, points inside (1 - 3 a2 = 0.067 is the smallest
 * coordinate). fe3d.quadrature checks every monomial of degree <= 5 and that degree 6 is not exact.
 *
 * The generator: the collapsed (Duffy) product of Gauss-Legendre rules. With x = u,
 * y = (1 - u) v, z = (1 - u)(1 - v) w the monomial x^a y^b z^c dV becomes
 * u^a (1-u)^(b+c+2) v^b (1-v)^(c+1) w^c du dv dw: degrees a+b+c+2 in u, b+c+1 in v, c in w.
 * Gauss-Legendre with 4, 3, 3 points (exact to 7, 5, 5) integrates total degree 4 exactly with
 * 36 positive weights (the element's rule before; kept for the tests as an independent rule).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"

#include <math.h>

const int fe3d_edge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};
const int fe3d_vtk_from_gmsh[FE3D_NN] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 8};
const double fe3d_ref_nodes[FE3D_NN][3] = {{0, 0, 0},     {1, 0, 0},     {0, 1, 0},   {0, 0, 1},   {0.5, 0, 0},
                                           {0.5, 0.5, 0}, {0, 0.5, 0},   {0, 0, 0.5}, {0, 0.5, 0.5}, {0.5, 0, 0.5}};

void fe3d_p2_shape(const double xi[3], double N[FE3D_NN], double dN[FE3D_NN][3]) {
  double L[4] = {1.0 - xi[0] - xi[1] - xi[2], xi[0], xi[1], xi[2]};
  static const double dL[4][3] = {{-1, -1, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 4; ++a) {
    N[a] = L[a] * (2.0 * L[a] - 1.0);                                       /* L (2L - 1) */
    for (int b = 0; b < 3; ++b) dN[a][b] = (4.0 * L[a] - 1.0) * dL[a][b];
  }
  for (int e = 0; e < 6; ++e) {
    int i = fe3d_edge[e][0], j = fe3d_edge[e][1];
    N[4 + e] = 4.0 * L[i] * L[j];                                           /* 4 Li Lj */
    for (int b = 0; b < 3; ++b) dN[4 + e][b] = 4.0 * (L[j] * dL[i][b] + L[i] * dL[j][b]);
  }
}

/* P_n(t) and P_n'(t) by the three-term recurrence (|t| < 1) */
static void legendre(int n, double t, double *p, double *dp) {
  double p0 = 1.0, p1 = t;
  for (int k = 2; k <= n; ++k) {                                            /* k P_k = (2k-1) t P_k-1 - (k-1) P_k-2 */
    double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
    p0 = p1; p1 = p2;
  }
  *p = p1;
  *dp = n * (t * p1 - p0) / (t * t - 1.0);
}

void fe3d_gauss_legendre(int n, double *x, double *w) {
  for (int i = 0; i < n; ++i) {
    double t = cos(MF_PI * (i + 0.75) / (n + 0.5)), p, dp;                  /* root guess on [-1, 1] */
    for (int it = 0; it < 100; ++it) {
      legendre(n, t, &p, &dp);
      double dt = p / dp;
      t -= dt;
      if (fabs(dt) < 1e-16) break;
    }
    legendre(n, t, &p, &dp);
    x[i] = 0.5 * (1.0 - t);                                                 /* map to [0, 1] */
    w[i] = 1.0 / ((1.0 - t * t) * dp * dp);                                 /* 2/((1-t^2) P'^2), halved */
  }
}

void fe3d_tet_rule(int nu, int nv, int nw, double (*q)[4]) {
  double xu[FE3D_GL_MAX], wu[FE3D_GL_MAX], xv[FE3D_GL_MAX], wv[FE3D_GL_MAX], xw[FE3D_GL_MAX], ww[FE3D_GL_MAX];
  fe3d_gauss_legendre(nu, xu, wu);
  fe3d_gauss_legendre(nv, xv, wv);
  fe3d_gauss_legendre(nw, xw, ww);
  int k = 0;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j)
      for (int l = 0; l < nw; ++l, ++k) {
        double u = xu[i], v = xv[j], t = xw[l];
        q[k][0] = u;
        q[k][1] = (1.0 - u) * v;
        q[k][2] = (1.0 - u) * (1.0 - v) * t;
        q[k][3] = wu[i] * wv[j] * ww[l] * (1.0 - u) * (1.0 - u) * (1.0 - v); /* Duffy Jacobian */
      }
}

/* the orbits of the 14-point rule: (a, weight) of S31, (b, weight) of S22; weights sum to 1/6 */
#define TET14_A1 0.09273525031089122640232391
#define TET14_W1 0.01224884051939365825728503
#define TET14_A2 0.3108859192633006097973457
#define TET14_W2 0.01878132095300264179986428
#define TET14_B 0.04550370412564964949188053
#define TET14_W3 0.007091003462846911073011571

/* barycentric L [4] -> (xi, eta, zeta) = (L1, L2, L3) and the weight */
static void put_point(double q[4], const double L[4], double w) {
  q[0] = L[1];
  q[1] = L[2];
  q[2] = L[3];
  q[3] = w;
}

void fe3d_quadrature(double q[FE3D_NQ][4]) {
  static const double a[2] = {TET14_A1, TET14_A2}, w[2] = {TET14_W1, TET14_W2};
  int k = 0;
  for (int o = 0; o < 2; ++o)                                               /* S31: one coordinate 1 - 3a */
    for (int i = 0; i < 4; ++i, ++k) {
      double L[4] = {a[o], a[o], a[o], a[o]};
      L[i] = 1.0 - 3.0 * a[o];
      put_point(q[k], L, w[o]);
    }
  for (int i = 0; i < 4; ++i)                                               /* S22: coordinates i, j are 1/2 - b */
    for (int j = i + 1; j < 4; ++j, ++k) {
      double L[4] = {TET14_B, TET14_B, TET14_B, TET14_B};
      L[i] = L[j] = 0.5 - TET14_B;
      put_point(q[k], L, TET14_W3);
    }
}
