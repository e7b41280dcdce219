/* The 18-node wedge of the 3D FE kernel (engine/fe3d/fe3d_wedge.c). Usage: test_fe3d_wedge GROUP
 *   shape      partition of unity, Kronecker property, derivatives vs FD, VTK's node positions
 *   quadrature positive weights, every monomial xi^a eta^b zeta^c (a + b <= 4, c <= 5) exact
 *   element    residual vs FD of the energy, tangent vs FD of the residual, rigid modes and the
 *              spectrum (no spurious zero-energy mode), inverted elements
 *   patch      a block of wedges (hexahedra cut in two, shared nodes, curved interior elements)
 *              under x = F0 X: interior residual, total energy, volume, Zeeman and gravity energy
 *   sheet      the same on the 3D mesh of patterns/miura-sheet.xml (pattern/mesh3d_sheet.c): the
 *              mesher's node order is the kernel's, every reference Jacobian positive, the
 *              residual of a homogeneous deformation zero at every node off the outside
 *   crease     the fold stiffness of a thin crease slab between two thick panels (linear law,
 *              panels prescribed: one fixed, one turned by a small angle about the crease's
 *              centre line): against L D / w (nu = 0: pure bending is in the element's space,
 *              so the energy is exact; nu = 0.45: the 3D end effects, printed and bounded)
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe3d/fe3d_internal.h"
#include "mf_mesh3d.h"
#include "mf_sheet_io.h"
#include "test_util.h"

#define NW FE3D_WN
#define NU FE3D_WU

static unsigned long rng = 2026;
static double urand(void) { /* uniform in [0, 1) */
  rng = rng * 6364136223846793005UL + 1442695040888963407UL;
  return (double)(rng >> 11) / 9007199254740992.0;
}

static double factorial(int n) { double f = 1.0; for (int k = 2; k <= n; ++k) f *= k; return f; }

static void mat_init(fe3d_material m[3]) {
  memset(m, 0, 3 * sizeof *m);
  m[0].model = FE3D_MAT_NH; m[0].C10 = 0.5e5; m[0].G = 1e5; m[0].K = 2e6; m[0].rho = 1200;
  m[1].model = FE3D_MAT_MR; m[1].C10 = 6e4; m[1].C01 = 3e4; m[1].G = 1.8e5; m[1].K = 5e6; m[1].rho = 1100;
  m[2].model = FE3D_MAT_LIN; m[2].G = 1e5; m[2].K = 3e5; m[2].rho = 1000;
}

static const double Fgen[9] = {1.12, 0.21, -0.08, -0.15, 0.93, 0.17, 0.05, -0.11, 1.07}; /* det 1.13 */

static void rotation(const double n0[3], double t, double Q[9]) {
  double l = sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]), n[3] = {n0[0] / l, n0[1] / l, n0[2] / l};
  double c = cos(t), s = sin(t);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Q[3 * i + j] = (i == j ? c : 0.0) + (1 - c) * n[i] * n[j];
  Q[1] -= s * n[2]; Q[2] += s * n[1]; Q[3] += s * n[2]; Q[5] -= s * n[0]; Q[6] -= s * n[1]; Q[7] += s * n[0];
}

/* ---------------------------------------------------------------- shape */

static void test_shape(void) {
  double eu = 0.0, ek = 0.0, ed = 0.0, eg = 0.0, h = 1e-6;
  for (int t = 0; t < 50; ++t) {
    double u = urand(), v = urand() * (1.0 - u);
    double xi[3] = {u, v, urand()}, N[NW], dN[NW][3], s = 0.0, g[3] = {0, 0, 0};
    fe3d_wedge_shape(xi, N, dN);
    for (int a = 0; a < NW; ++a) {
      s += N[a];
      for (int b = 0; b < 3; ++b) g[b] += dN[a][b];
    }
    eu = fmax(eu, fabs(s - 1.0));
    for (int b = 0; b < 3; ++b) eg = fmax(eg, fabs(g[b]));
    for (int b = 0; b < 3; ++b) {                                   /* central differences: exact for quadratics */
      double xp[3] = {xi[0], xi[1], xi[2]}, xm[3] = {xi[0], xi[1], xi[2]}, Np[NW], Nm[NW], d[NW][3];
      xp[b] += h; xm[b] -= h;
      fe3d_wedge_shape(xp, Np, d);
      fe3d_wedge_shape(xm, Nm, d);
      for (int a = 0; a < NW; ++a) ed = fmax(ed, fabs((Np[a] - Nm[a]) / (2 * h) - dN[a][b]));
    }
  }
  for (int n = 0; n < NW; ++n) {
    double N[NW], dN[NW][3];
    fe3d_wedge_shape(fe3d_wedge_ref_nodes[n], N, dN);
    for (int a = 0; a < NW; ++a) ek = fmax(ek, fabs(N[a] - (a == n ? 1.0 : 0.0)));
  }
  printf("wedge shape: |sum N - 1| %.2e, |sum dN| %.2e, Kronecker %.2e, |dN - FD| %.2e\n", eu, eg, ek, ed);
  CHECK(eu < 1e-14 && eg < 1e-13, "partition of unity: %.3g %.3g", eu, eg);
  CHECK(ek < 1e-15, "Kronecker property: %.3g", ek);
  CHECK(ed < 1e-8, "derivatives vs central differences: %.3g", ed);
  /* VTK_BIQUADRATIC_QUADRATIC_WEDGE: the edge nodes at the midpoints of (0,1) (1,2) (2,0) (3,4) (4,5)
   * (5,3) (0,3) (1,4) (2,5), the face centres of (0,1,4,3) (1,2,5,4) (2,0,3,5) (vtkBiQuadraticQuadraticWedge.h) */
  static const int edges[9][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {0, 3}, {1, 4}, {2, 5}};
  static const int faces[3][4] = {{0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
  for (int e = 0; e < 9; ++e)
    for (int b = 0; b < 3; ++b)
      CHECK(fe3d_wedge_ref_nodes[6 + e][b] ==
                0.5 * (fe3d_wedge_ref_nodes[edges[e][0]][b] + fe3d_wedge_ref_nodes[edges[e][1]][b]),
            "node %d not at the midpoint of VTK's edge %d-%d", 6 + e, edges[e][0], edges[e][1]);
  for (int f = 0; f < 3; ++f)
    for (int b = 0; b < 3; ++b) {
      double c = 0.0;
      for (int k = 0; k < 4; ++k) c += 0.25 * fe3d_wedge_ref_nodes[faces[f][k]][b];
      CHECK(fe3d_wedge_ref_nodes[15 + f][b] == c, "node %d not at the centre of VTK's face %d", 15 + f, f);
    }
  /* the bottom triangle counter-clockwise seen from the top (+zeta): a positive volume */
  CHECK(fe3d_wedge_ref_nodes[3][2] == 1.0 && fe3d_wedge_ref_nodes[1][0] == 1.0 && fe3d_wedge_ref_nodes[2][1] == 1.0,
        "reference corners");
}

/* ---------------------------------------------------------------- quadrature */

static double monomial(const double (*q)[4], int a, int b, int c) {
  double s = 0.0;
  for (int k = 0; k < FE3D_WQ; ++k) s += q[k][3] * pow(q[k][0], a) * pow(q[k][1], b) * pow(q[k][2], c);
  return s;
}

static void test_quadrature(void) {
  double q[FE3D_WQ][4], wmin = 1.0, wsum = 0.0, emax = 0.0, e5 = 0.0, e6 = 0.0;
  int inside = 1;
  fe3d_wedge_quadrature(q);
  for (int k = 0; k < FE3D_WQ; ++k) {
    wmin = fmin(wmin, q[k][3]);
    wsum += q[k][3];
    if (!(q[k][0] > 0 && q[k][1] > 0 && q[k][0] + q[k][1] < 1 && q[k][2] > 0 && q[k][2] < 1)) inside = 0;
  }
  for (int a = 0; a <= 5; ++a)                                       /* int_T xi^a eta^b = a! b! / (a+b+2)! */
    for (int b = 0; a + b <= 5; ++b)
      for (int c = 0; c <= 6; ++c) {
        double ex = factorial(a) * factorial(b) / factorial(a + b + 2) / (c + 1.0);
        double e = fabs(monomial((const double (*)[4])q, a, b, c) - ex) / ex;
        if (a + b <= 4 && c <= 5) emax = fmax(emax, e);
        else if (a + b == 5) e5 = fmax(e5, e);
        else if (c == 6) e6 = fmax(e6, e);
      }
  printf("wedge quadrature: %d points, min weight %.3e, |sum w - 1/2| %.1e, all inside %d; degree (4, 5) max rel "
         "error %.1e; triangle degree 5 %.1e, zeta^6 %.1e (not exact, as expected)\n",
         FE3D_WQ, wmin, fabs(wsum - 0.5), inside, emax, e5, e6);
  CHECK(wmin > 0 && inside, "positive weights, points inside");
  CHECK(fabs(wsum - 0.5) < 1e-14, "weights sum to the volume 1/2: %.3g", wsum - 0.5);
  /* the rule's 15 printed digits (Dunavant's table) bound the exactness at ~1e-15 */
  CHECK(emax < 1e-14, "monomials of degree (4, 5) exact: %.3g", emax);
  CHECK(e5 > 1e-6 && e6 > 1e-6, "the claimed degrees are the true ones: %.3g %.3g", e5, e6);
}

/* ---------------------------------------------------------------- element */

/* a curved wedge: a skewed straight one (an affine map of the reference) with its non-corner nodes
 * moved off their straight positions */
static void element_nodes(double X[NW][3]) {
  static const double A[9] = {1.1e-3, 0.2e-3, 0.1e-3, 0.1e-3, 0.9e-3, -0.05e-3, -0.05e-3, 0.1e-3, 0.4e-3};
  for (int a = 0; a < NW; ++a) {
    const double *r = fe3d_wedge_ref_nodes[a];
    for (int i = 0; i < 3; ++i) X[a][i] = A[3 * i] * r[0] + A[3 * i + 1] * r[1] + A[3 * i + 2] * r[2];
    if (a >= 6)
      for (int i = 0; i < 3; ++i) X[a][i] += 0.02e-3 * (urand() - 0.5);
  }
}

static void deform(const double X[NW][3], double x[NW][3], double amp) {
  for (int a = 0; a < NW; ++a)
    for (int i = 0; i < 3; ++i) {
      x[a][i] = 0.3e-3 * (i == 0);
      for (int j = 0; j < 3; ++j) x[a][i] += Fgen[3 * i + j] * X[a][j];
      x[a][i] += amp * (urand() - 0.5);
    }
}

/* eigenvalues lam [n] of the symmetric a [n n] (destroyed): cyclic Jacobi */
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

/* rigid modes at x: |K u| / (|K| |u|), the zero eigenvalues (below 1e-10 of the largest), the gap */
static void rigid_modes(const double *K, const double x[NW][3], double *eres, int *nzero, double *gap) {
  double kmax = 0.0, c[3] = {0, 0, 0};
  for (int k = 0; k < NU * NU; ++k) kmax = fmax(kmax, fabs(K[k]));
  for (int a = 0; a < NW; ++a)
    for (int i = 0; i < 3; ++i) c[i] += x[a][i] / NW;
  *eres = 0.0;
  for (int mode = 0; mode < 6; ++mode) {
    double u[NU], un = 0.0, rmax = 0.0;
    for (int a = 0; a < NW; ++a) {
      double r[3] = {x[a][0] - c[0], x[a][1] - c[1], x[a][2] - c[2]}, w[3] = {0, 0, 0};
      if (mode < 3) { u[3 * a] = u[3 * a + 1] = u[3 * a + 2] = 0.0; u[3 * a + mode] = 1.0; continue; }
      w[mode - 3] = 1.0;                                             /* u = w x (x - c) */
      u[3 * a] = w[1] * r[2] - w[2] * r[1];
      u[3 * a + 1] = w[2] * r[0] - w[0] * r[2];
      u[3 * a + 2] = w[0] * r[1] - w[1] * r[0];
    }
    for (int k = 0; k < NU; ++k) un = fmax(un, fabs(u[k]));
    for (int k = 0; k < NU; ++k) {
      double ku = 0.0;
      for (int l = 0; l < NU; ++l) ku += K[NU * k + l] * u[l];
      rmax = fmax(rmax, fabs(ku));
    }
    *eres = fmax(*eres, rmax / (kmax * un));
  }
  static double a[NU * NU];
  double lam[NU], lmax = 0.0, lmin = INFINITY;
  memcpy(a, K, sizeof a);
  sym_eigenvalues(NU, a, lam);
  for (int k = 0; k < NU; ++k) lmax = fmax(lmax, fabs(lam[k]));
  *nzero = 0;
  for (int k = 0; k < NU; ++k) {
    if (fabs(lam[k]) < 1e-10 * lmax) ++*nzero;
    else lmin = fmin(lmin, lam[k]);
  }
  *gap = lmin / lmax;
}

static void test_element(void) {
  fe3d_material m[3];
  mat_init(m);
  double X[NW][3], x[NW][3], B[3] = {0.02, -0.04, 0.03}, g[3] = {0.0, -9.81, 2.0};
  static double K[NU * NU];
  element_nodes(X);
  deform(X, x, 0.03e-3);
  static const char *name[4] = {"neo-Hookean", "Mooney-Rivlin", "linear", "Zeeman alone"};
  for (int im = 0; im < 4; ++im)
    for (int follow = (im == 3); follow < 2; ++follow) {
      fe3d_material mm = m[im < 3 ? im : 0];
      if (im == 3) { mm.C10 = 0.0; mm.K = 0.0; mm.rho = 0.0; }
      mm.M[0] = 8e4; mm.M[1] = -3e4; mm.M[2] = 5e4;
      double E, R[NU], h = 1e-9, eR = 0, sR = 0, eK = 0, sK = 0, asym = 0;
      int rc = fe3d_wedge_element(&mm, (const double (*)[3])X, (const double (*)[3])x, B, follow, g, &E, R, K);
      CHECK(rc == 0, "wedge eval: %d", rc);
      for (int k = 0; k < NU; ++k) {                                /* h = 1e-9 m on 1e-3 m elements */
        double xp[NW][3], xm[NW][3], Ep, Em, Rp[NU], Rm[NU];
        memcpy(xp, x, sizeof xp); memcpy(xm, x, sizeof xm);
        xp[k / 3][k % 3] += h; xm[k / 3][k % 3] -= h;
        fe3d_wedge_element(&mm, (const double (*)[3])X, (const double (*)[3])xp, B, follow, g, &Ep, Rp, NULL);
        fe3d_wedge_element(&mm, (const double (*)[3])X, (const double (*)[3])xm, B, follow, g, &Em, Rm, NULL);
        eR = fmax(eR, fabs((Ep - Em) / (2 * h) - R[k]));
        sR = fmax(sR, fabs(R[k]));
        for (int l = 0; l < NU; ++l) {
          eK = fmax(eK, fabs((Rp[l] - Rm[l]) / (2 * h) - K[NU * l + k]));
          sK = fmax(sK, fabs(K[NU * l + k]));
          asym = fmax(asym, fabs(K[NU * l + k] - K[NU * k + l]));
        }
      }
      printf("wedge %-13s %s: |R-FD|/|R| %.2e  |K-FD|/|K| %.2e  asym %.1e\n", name[im], follow ? "R-Zeeman" : "F-Zeeman",
             eR / sR, eK / sK, asym / sK);
      CHECK(eR < 1e-6 * sR, "%s follow %d: residual vs FD of energy: %.3g", name[im], follow, eR / sR);
      CHECK(eK < 1e-5 * sK, "%s follow %d: tangent vs FD of residual: %.3g", name[im], follow, eK / sK);
      CHECK(asym < 1e-12 * sK, "%s follow %d: tangent symmetric: %.3g", name[im], follow, asym / sK);
    }
  /* rigid modes and the spectrum: linear law at x = X, neo-Hookean at a rigid rotation x = Q X */
  {
    double Q[9], n[3] = {-0.3, 0.5, 0.6}, xq[NW][3], eres, gap, zero[3] = {0, 0, 0};
    int nz;
    rotation(n, 0.8, Q);
    for (int a = 0; a < NW; ++a)
      for (int i = 0; i < 3; ++i) xq[a][i] = Q[3 * i] * X[a][0] + Q[3 * i + 1] * X[a][1] + Q[3 * i + 2] * X[a][2];
    for (int c = 0; c < 2; ++c) {
      const double (*xs)[3] = c == 0 ? (const double (*)[3])X : (const double (*)[3])xq;
      fe3d_wedge_element(&m[c == 0 ? 2 : 0], (const double (*)[3])X, xs, zero, 0, zero, NULL, NULL, K);
      rigid_modes(K, xs, &eres, &nz, &gap);
      printf("wedge rigid modes, %s: |K u_rigid| / (|K| |u|) %.1e, %d zero eigenvalues of %d, smallest other / largest "
             "%.2e\n", c == 0 ? "linear at x = X" : "neo-Hookean at x = Q X", eres, nz, NU, gap);
      CHECK(eres < 1e-12, "rigid modes in the null space of K: %.3g", eres);
      CHECK(nz == 6 && gap > 0.0, "K has exactly 6 zero eigenvalues (%d) and is positive otherwise (%.3g)", nz, gap);
    }
  }
  {
    double E, R[NU], t0 = mf_clock_seconds();
    int reps = 2000;
    for (int r = 0; r < reps; ++r)
      fe3d_wedge_element(&m[1], (const double (*)[3])X, (const double (*)[3])x, B, 1, g, &E, R, K);
    printf("wedge cost: %.1f us per Mooney-Rivlin + R-Zeeman wedge with tangent (%d points)\n",
           1e6 * (mf_clock_seconds() - t0) / reps, FE3D_WQ);
  }
  double xi[NW][3], E;
  memcpy(xi, X, sizeof xi);
  for (int a = 0; a < NW; ++a) xi[a][2] = -X[a][2];
  CHECK(fe3d_wedge_element(&m[0], (const double (*)[3])X, (const double (*)[3])xi, B, 0, g, &E, NULL, NULL) ==
            FE3D_INVERTED, "inverted current wedge");
  CHECK(fe3d_wedge_element(&m[0], (const double (*)[3])xi, (const double (*)[3])X, B, 0, g, &E, NULL, NULL) ==
            MF_ERR_INPUT, "inverted reference wedge");
  mf_error_clear();
}

/* ---------------------------------------------------------------- patch */

/* a box [0,L]^3 of n^3 hexahedra, each cut into two wedges by the in-plane diagonal (0,0)-(1,1),
 * nodes on the doubled grid (2n+1)^3 (the diagonal's midpoint is the cell's in-plane centre) */
typedef struct {
  int n, nn, ne;
  double *X;
  int *en;       /* [18 ne] */
  int *interior;
} wbox;

static int gid(int m, int i, int j, int k) { return (k * m + j) * m + i; }

static void wbox_build(wbox *b, int n, double L) {
  int m = 2 * n + 1;
  b->n = n; b->nn = m * m * m; b->ne = 2 * n * n * n;
  b->X = malloc(sizeof(double) * 3 * (size_t)b->nn);
  b->en = malloc(sizeof(int) * NW * (size_t)b->ne);
  b->interior = malloc(sizeof(int) * (size_t)b->nn);
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        int id = gid(m, i, j, k);
        b->X[3 * id] = L * i / (m - 1); b->X[3 * id + 1] = L * j / (m - 1); b->X[3 * id + 2] = L * k / (m - 1);
        b->interior[id] = i > 0 && j > 0 && k > 0 && i < m - 1 && j < m - 1 && k < m - 1;
      }
  static const int tri[2][3][2] = {{{0, 0}, {2, 0}, {2, 2}}, {{0, 0}, {2, 2}, {0, 2}}};   /* counter-clockwise */
  static const int edge[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  int e = 0;
  for (int ck = 0; ck < n; ++ck)
    for (int cj = 0; cj < n; ++cj)
      for (int ci = 0; ci < n; ++ci)
        for (int t = 0; t < 2; ++t, ++e) {
          int p[6][2];                                               /* the P2 triangle's nodes */
          for (int s = 0; s < 3; ++s) { p[s][0] = 2 * ci + tri[t][s][0]; p[s][1] = 2 * cj + tri[t][s][1]; }
          for (int s = 0; s < 3; ++s)
            for (int d = 0; d < 2; ++d) p[3 + s][d] = (p[edge[s][0]][d] + p[edge[s][1]][d]) / 2;
          for (int a = 0; a < NW; ++a) {
            const int *q = p[fe3d_wedge_tri[a]];
            b->en[NW * e + a] = gid(m, q[0], q[1], 2 * ck + fe3d_wedge_line[a]);
          }
        }
}

static void wbox_free(wbox *b) { free(b->X); free(b->en); free(b->interior); }

static void gather(const wbox *b, int e, const double F0[9], double Xe[NW][3], double xe[NW][3]) {
  for (int a = 0; a < NW; ++a)
    for (int i = 0; i < 3; ++i) Xe[a][i] = b->X[3 * b->en[NW * e + a] + i];
  for (int a = 0; a < NW; ++a)
    for (int i = 0; i < 3; ++i) xe[a][i] = F0[3 * i] * Xe[a][0] + F0[3 * i + 1] * Xe[a][1] + F0[3 * i + 2] * Xe[a][2];
}

/* gravity alone under x = F0 X: relative error against -rho g . F0 (L/2, L/2, L/2) L^3 */
static double wbox_gravity_error(const wbox *b, const double F0[9], double L) {
  fe3d_material mg;
  memset(&mg, 0, sizeof mg);
  mg.model = FE3D_MAT_NH; mg.rho = 1200.0;
  double gv[3] = {0.5, -9.81, 1.5}, zero[3] = {0, 0, 0}, Eg = 0.0, F0c[3];
  for (int e = 0; e < b->ne; ++e) {
    double Xe[NW][3], xe[NW][3], Ee;
    gather(b, e, F0, Xe, xe);
    fe3d_wedge_element(&mg, (const double (*)[3])Xe, (const double (*)[3])xe, zero, 0, gv, &Ee, NULL, NULL);
    Eg += Ee;
  }
  for (int i = 0; i < 3; ++i) F0c[i] = 0.5 * L * (F0[3 * i] + F0[3 * i + 1] + F0[3 * i + 2]);
  double ex = -mg.rho * (gv[0] * F0c[0] + gv[1] * F0c[1] + gv[2] * F0c[2]) * L * L * L;
  return fabs(Eg - ex) / fabs(ex);
}

static void test_patch(void) {
  wbox b;
  double L = 2e-3;
  wbox_build(&b, 2, L);
  int *used = calloc((size_t)b.nn, sizeof(int)), nused = 0, n_int = 0;
  for (int k = 0; k < NW * b.ne; ++k) used[b.en[k]] = 1;
  for (int k = 0; k < b.nn; ++k) { nused += used[k]; n_int += b.interior[k]; }
  CHECK(nused == b.nn, "box: %d of %d nodes used", nused, b.nn);
  free(used);
  const double F0[9] = {1.08, 0.12, -0.05, -0.09, 0.96, 0.07, 0.04, -0.06, 1.03};
  double eg_straight = wbox_gravity_error(&b, F0, L);
  CHECK(eg_straight < 1e-12, "gravity energy of the straight box: rel %.3g", eg_straight);
  double hs = L / (2 * b.n);
  for (int k = 0; k < b.nn; ++k)
    if (b.interior[k])
      for (int d = 0; d < 3; ++d) b.X[3 * k + d] += 0.08 * hs * (2 * urand() - 1);
  printf("wedge patch gravity: rel error %.1e straight-sided, %.1e curved (X det J0 beyond the rule's degree there)\n",
         eg_straight, wbox_gravity_error(&b, F0, L));
  fe3d_material m[3];
  mat_init(m);
  static const char *name[3] = {"neo-Hookean", "Mooney-Rivlin", "linear"};
  double M[3] = {6e4, 2e4, -4e4}, B[3] = {0.03, -0.02, 0.05}, zero[3] = {0, 0, 0};
  double *R = calloc((size_t)(3 * b.nn), sizeof(double));
  double q[FE3D_WQ][4];
  fe3d_wedge_quadrature(q);
  for (int im = 0; im < 3; ++im)
    for (int follow = 0; follow < 2; ++follow) {
      fe3d_material mm = m[im];
      memcpy(mm.M, M, sizeof M);
      memset(R, 0, sizeof(double) * 3 * (size_t)b.nn);
      double Et = 0.0, Vt = 0.0;
      int rc = 0;
      for (int e = 0; e < b.ne; ++e) {
        double Xe[NW][3], xe[NW][3], Ee, Re[NU];
        gather(&b, e, F0, Xe, xe);
        rc |= fe3d_wedge_element(&mm, (const double (*)[3])Xe, (const double (*)[3])xe, B, follow, zero, &Ee, Re, NULL);
        Et += Ee;
        for (int iq = 0; iq < FE3D_WQ; ++iq) {                      /* volume by the same rule */
          double N[NW], dN[NW][3], dNX[NW][3], det;
          fe3d_wedge_shape(q[iq], N, dN);
          fe3d_reference_gradients(NW, (const double (*)[3])Xe, (const double (*)[3])dN, dNX, &det);
          Vt += q[iq][3] * det;
        }
        for (int a = 0; a < NW; ++a)
          for (int i = 0; i < 3; ++i) R[3 * b.en[NW * e + a] + i] += Re[3 * a + i];
      }
      CHECK(rc == 0, "wedge patch: element failed");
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
      printf("wedge patch %-13s %s: %d wedges, %d interior nodes: max|R_int|/max|R_bdry| %.2e, |E - (W + W_z) V|/E "
             "%.2e, |V - L^3|/L^3 %.1e\n", name[im], follow ? "R-Zeeman" : "F-Zeeman", b.ne, n_int, rin / rbd,
             fabs(Et - Eex) / fabs(Eex), fabs(Vt - L * L * L) / (L * L * L));
      CHECK(rin < 1e-12 * rbd, "%s follow %d: interior residual %.3g against boundary %.3g", name[im], follow, rin, rbd);
      CHECK(fabs(Et - Eex) < 1e-12 * fabs(Eex), "%s follow %d: energy %.15g vs W(F0) V %.15g", name[im], follow, Et, Eex);
      CHECK(fabs(Vt - L * L * L) < 1e-13 * L * L * L, "box volume %.15g vs %.15g", Vt, L * L * L);
    }
  free(R);
  wbox_free(&b);
}

/* ---------------------------------------------------------------- the sheet's mesh */

static void test_sheet(void) {
  char path[4096];
  mf_pattern *p = NULL;
  mf_mesh3d *m = NULL;
  snprintf(path, sizeof path, "%s/patterns/miura-sheet.xml", MF_SOURCE_DIR);
  CHECK(mf_pattern_read_any(path, &p) == 0, "read %s: %s", path, mf_error_last()->msg);
  if (!p) return;
  CHECK(mf_mesh3d_build(p, NULL, &m, NULL) == 0, "mesh: %s", mf_error_last()->msg);
  if (!m) { mf_pattern_destroy(&p); return; }
  mf_mesh3d_data d;
  mf_mesh3d_view(m, &d);
  CHECK(d.type == MF_ELEM3_WEDGE18, "wedges");
  fe3d_material ms[3];
  mat_init(ms);
  fe3d_material mm = ms[0];                                          /* neo-Hookean, one material everywhere */
  mm.M[0] = 6e4; mm.M[1] = 2e4; mm.M[2] = -4e4;
  const double F0[9] = {1.08, 0.12, -0.05, -0.09, 0.96, 0.07, 0.04, -0.06, 1.03};
  double B[3] = {0.03, -0.02, 0.05}, zero[3] = {0, 0, 0}, Et = 0.0, Vt = 0.0, q[FE3D_WQ][4], dmin = INFINITY;
  double *R = calloc(3 * (size_t)d.n_nodes, sizeof(double));
  int *outside = calloc((size_t)d.n_nodes, sizeof(int)), rc = 0, g = mf_mesh3d_find_group(m, "surface");
  fe3d_wedge_quadrature(q);
  for (int f = 0; f < d.n_faces; ++f)
    if (d.face_group[f] == g)
      for (int a = 0; a < 9; ++a)
        if (d.face_node[9 * f + a] >= 0) outside[d.face_node[9 * f + a]] = 1;
  double t0 = mf_clock_seconds();
  for (int e = 0; e < d.n_elements; ++e) {
    double Xe[NW][3], xe[NW][3], Ee, Re[NU];
    const int *en = d.elem_node + 18 * (size_t)e;
    for (int a = 0; a < NW; ++a)
      for (int i = 0; i < 3; ++i) Xe[a][i] = d.xyz[3 * en[a] + i];
    for (int a = 0; a < NW; ++a)
      for (int i = 0; i < 3; ++i) xe[a][i] = F0[3 * i] * Xe[a][0] + F0[3 * i + 1] * Xe[a][1] + F0[3 * i + 2] * Xe[a][2];
    rc |= fe3d_wedge_element(&mm, (const double (*)[3])Xe, (const double (*)[3])xe, B, 1, zero, &Ee, Re, NULL);
    Et += Ee;
    for (int iq = 0; iq < FE3D_WQ; ++iq) {
      double N[NW], dN[NW][3], dNX[NW][3], det;
      fe3d_wedge_shape(q[iq], N, dN);
      fe3d_reference_gradients(NW, (const double (*)[3])Xe, (const double (*)[3])dN, dNX, &det);
      Vt += q[iq][3] * det;
      dmin = fmin(dmin, det);
    }
    for (int a = 0; a < NW; ++a)
      for (int i = 0; i < 3; ++i) R[3 * en[a] + i] += Re[3 * a + i];
  }
  double secs = mf_clock_seconds() - t0, rin = 0.0, rbd = 0.0, W, P[9], Wz = 0.0;
  int nin = 0;
  for (int k = 0; k < d.n_nodes; ++k) {
    nin += !outside[k];
    for (int i = 0; i < 3; ++i) {
      if (outside[k]) rbd = fmax(rbd, fabs(R[3 * k + i]));
      else rin = fmax(rin, fabs(R[3 * k + i]));
    }
  }
  fe3d_material_eval(&mm, F0, 0, FE3D_VOL_DISP, &W, P, NULL, NULL, NULL);
  fe3d_magnetic(F0, mm.M, B, 1, &Wz, P, NULL);
  double eE = fabs(Et / ((W + Wz) * Vt) - 1);
  printf("sheet (Miura 4x4): %d wedges, %d nodes (%d inside): smallest det dX/dxi %.3e mm^3, volume %.6f mm^3; "
         "x = F0 X: max|R_inside| / max|R_outside| %.2e, |E / ((W + W_z) V) - 1| %.1e; %.2f s for the energies and "
         "residuals of all wedges\n", d.n_elements, d.n_nodes, nin, dmin * 1e9, Vt * 1e9, rin / rbd, eE, secs);
  CHECK(rc == 0 && dmin > 0, "every wedge of the sheet evaluates (rc %d, det %g)", rc, dmin);
  CHECK(nin > 0 && rin < 1e-12 * rbd, "homogeneous state on the sheet: inside residual %.3g vs %.3g", rin, rbd);
  CHECK(eE < 1e-12, "energy of the homogeneous state: %.3g", eE);
  free(R);
  free(outside);
  mf_mesh3d_destroy(&m);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- a crease's fold stiffness */

static const char *flap_xml =
    "<?xml version=\"1.0\"?>\n<pattern version=\"1\" name=\"flap\" units=\"mm\">\n"
    "  <material id=\"s\" model=\"neo-hookean\" E=\"1e6\" nu=\"0.45\" density=\"1000\"/>\n"
    "  <sheet thickness=\"0.5\" material=\"s\" crease-width=\"2\">\n"
    "    <vertex id=\"a\" x=\"0\" y=\"0\"/> <vertex id=\"b\" x=\"10\" y=\"0\"/> <vertex id=\"c\" x=\"20\" y=\"0\"/>\n"
    "    <vertex id=\"d\" x=\"20\" y=\"10\"/> <vertex id=\"e\" x=\"10\" y=\"10\"/> <vertex id=\"f\" x=\"0\" y=\"10\"/>\n"
    "    <crease from=\"a\" to=\"b\" assignment=\"B\"/> <crease from=\"b\" to=\"c\" assignment=\"B\"/>\n"
    "    <crease from=\"c\" to=\"d\" assignment=\"B\"/> <crease from=\"d\" to=\"e\" assignment=\"B\"/>\n"
    "    <crease from=\"e\" to=\"f\" assignment=\"B\"/> <crease from=\"f\" to=\"a\" assignment=\"B\"/>\n"
    "    <crease from=\"b\" to=\"e\" assignment=\"V\"/>\n"
    "  </sheet>\n  <field direction=\"0 0 1\" sweep=\"0 10 5\"/>\n</pattern>\n";

/* Cholesky of the SPD a [n n] in place (lower); 0 or -1 */
static int cholesky(int n, double *a) {
  for (int j = 0; j < n; ++j) {
    double d = a[(size_t)j * n + j];
    for (int k = 0; k < j; ++k) d -= a[(size_t)j * n + k] * a[(size_t)j * n + k];
    if (!(d > 0)) return -1;
    d = sqrt(d);
    a[(size_t)j * n + j] = d;
    for (int i = j + 1; i < n; ++i) {
      double v = a[(size_t)i * n + j];
      for (int k = 0; k < j; ++k) v -= a[(size_t)i * n + k] * a[(size_t)j * n + k];
      a[(size_t)i * n + j] = v / d;
    }
  }
  return 0;
}

static void chol_solve(int n, const double *L, double *b) {
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < i; ++k) b[i] -= L[(size_t)i * n + k] * b[k];
    b[i] /= L[(size_t)i * n + i];
  }
  for (int i = n - 1; i >= 0; --i) {
    for (int k = i + 1; k < n; ++k) b[i] -= L[(size_t)k * n + i] * b[k];
    b[i] /= L[(size_t)i * n + i];
  }
}

/* the fold stiffness k (N m/rad) of crease:1 of mesh m with Poisson ratio nu, E = 1 MPa: every
 * node of a panel element prescribed (panel x < 10 mm fixed, the other turned by theta about the
 * line x = 10 mm, z = t/2), the slab's own nodes free; k = 2 E_total / theta^2 */
static double fold_stiffness(const mf_mesh3d *m, double nu, int *nfree) {
  mf_mesh3d_data d;
  mf_mesh3d_view(m, &d);
  fe3d_material mat;
  memset(&mat, 0, sizeof mat);
  mat.model = FE3D_MAT_LIN;
  double E = 1e6, theta = 1e-3, zero[3] = {0, 0, 0}, t = 0.5e-3;
  mat.G = E / (2 * (1 + nu));
  mat.K = E / (3 * (1 - 2 * nu));
  int rc = mf_mesh3d_find_region(m, "crease:1"), nn = d.n_nodes;
  int *fidx = malloc(sizeof(int) * (size_t)nn), *presc = calloc((size_t)nn, sizeof(int)), nf = 0;
  double *u = calloc(3 * (size_t)nn, sizeof(double));
  for (int e = 0; e < d.n_elements; ++e)
    if (d.elem_region[e] != rc)
      for (int a = 0; a < NW; ++a) presc[d.elem_node[18 * (size_t)e + a]] = 1;
  for (int k = 0; k < nn; ++k) {
    fidx[k] = presc[k] ? -1 : nf++;
    const double *X = d.xyz + 3 * k;
    if (presc[k] && X[0] > 10e-3) {                                  /* u = theta e_y x (X - c) */
      u[3 * k] = theta * (X[2] - 0.5 * t);
      u[3 * k + 2] = -theta * (X[0] - 10e-3);
    }
  }
  int n = 3 * nf;
  double *A = calloc((size_t)n * (size_t)n, sizeof(double)), *b = calloc((size_t)n, sizeof(double));
  static double K[NU * NU];
  for (int e = 0; e < d.n_elements; ++e) {
    if (d.elem_region[e] != rc) continue;
    double Xe[NW][3];
    const int *en = d.elem_node + 18 * (size_t)e;
    for (int a = 0; a < NW; ++a)
      for (int i = 0; i < 3; ++i) Xe[a][i] = d.xyz[3 * en[a] + i];
    fe3d_wedge_element(&mat, (const double (*)[3])Xe, (const double (*)[3])Xe, zero, 0, zero, NULL, NULL, K);
    for (int p = 0; p < NU; ++p) {
      int fp = fidx[en[p / 3]];
      if (fp < 0) continue;
      for (int q = 0; q < NU; ++q) {
        int fq = fidx[en[q / 3]];
        if (fq >= 0) A[(size_t)(3 * fp + p % 3) * n + 3 * fq + q % 3] += K[NU * p + q];
        else b[3 * fp + p % 3] -= K[NU * p + q] * u[3 * en[q / 3] + q % 3];   /* - K_fp u_p */
      }
    }
  }
  double k = NAN;
  if (cholesky(n, A) == 0) {
    chol_solve(n, A, b);
    for (int i = 0; i < nn; ++i)
      if (fidx[i] >= 0)
        for (int c = 0; c < 3; ++c) u[3 * i + c] = b[3 * fidx[i] + c];
    double Et = 0.0;                                                 /* the energy by the kernel at X + u */
    for (int e = 0; e < d.n_elements; ++e) {
      if (d.elem_region[e] != rc) continue;
      double Xe[NW][3], xe[NW][3], Ee;
      const int *en = d.elem_node + 18 * (size_t)e;
      for (int a = 0; a < NW; ++a)
        for (int i = 0; i < 3; ++i) { Xe[a][i] = d.xyz[3 * en[a] + i]; xe[a][i] = Xe[a][i] + u[3 * en[a] + i]; }
      fe3d_wedge_element(&mat, (const double (*)[3])Xe, (const double (*)[3])xe, zero, 0, zero, &Ee, NULL, NULL);
      Et += Ee;
    }
    k = 2 * Et / (theta * theta);
  }
  *nfree = n;
  free(A); free(b); free(u); free(fidx); free(presc);
  return k;
}

static void test_crease(void) {
  const char *path = "fe3d_wedge_flap.xml";
  FILE *f = fopen(path, "w");
  mf_pattern *p = NULL;
  CHECK(f != NULL, "write %s", path);
  if (!f) return;
  fputs(flap_xml, f);
  fclose(f);
  CHECK(mf_pattern_read_any(path, &p) == 0, "read %s: %s", path, mf_error_last()->msg);
  if (!p) return;
  const double L = 10e-3, w = 2e-3, tc = 0.075e-3, E = 1e6;
  /* MF_LAYERS, MF_ACROSS (environment): one mesh of those options instead (a study, nothing asserted at nu > 0) */
  const char *el = getenv("MF_LAYERS"), *ea = getenv("MF_ACROSS");
  int study = el || ea;
  double k45[2] = {0, 0};
  for (int pass = 0; pass < (study ? 1 : 2); ++pass) {
    mf_mesh3d *m = NULL;
    mf_mesh3d_options o;
    mf_mesh3d_options_default(&o);
    if (pass) o.across = 2;                                          /* 1 mm triangles in the strip, not 0.5 mm */
    if (study) { o.layers = el ? atoi(el) : 0; o.across = ea ? atoi(ea) : 0; }
    CHECK(mf_mesh3d_build(p, &o, &m, NULL) == 0, "flap mesh: %s", mf_error_last()->msg);
    if (!m) break;
    for (int inu = 0; inu < 2; ++inu) {
      double nu = inu ? 0.45 : 0.0, D = E * tc * tc * tc / (12 * (1 - nu * nu)), kth = L * D / w, t0 = mf_clock_seconds();
      int n;
      double k = fold_stiffness(m, nu, &n);
      printf("crease fold stiffness, %s, nu = %.2f: %d free DoFs, k %.6e N m/rad vs L D / w %.6e: %+.2e (%.2f s)\n",
             study ? "study" : pass ? "across 2" : "default mesh (across 4)", nu, n, k, kth, k / kth - 1,
             mf_clock_seconds() - t0);
      if (inu) k45[pass] = k / kth;
      if (inu == 0)   /* pure bending is a quadratic field: exact on any mesh of straight wedges */
        CHECK(fabs(k / kth - 1) < 1e-8, "nu = 0: k / (L D / w) - 1 = %.3g", k / kth - 1);
      else if (!study && pass == 0) /* the free ends (anticlastic, at most 1 - nu^2 softer over ~w of L) and
                                     * the clamped sections' Poisson restraint (stiffer) */
        CHECK(fabs(k / kth - 1) < 0.1, "nu = 0.45: k / (L D / w) - 1 = %.3g", k / kth - 1);
    }
    mf_mesh3d_destroy(&m);
  }
  /* the coarser strip is stiffer (the clamps' boundary layer, of the slab's thickness, unresolved) */
  if (!study) CHECK(k45[1] > k45[0], "nu = 0.45: across 2 (%.4f) stiffer than across 4 (%.4f)", k45[1], k45[0]);
  mf_pattern_destroy(&p);
}

int main(int argc, char **argv) {
  const char *g = argc > 1 ? argv[1] : "all";
  int all = !strcmp(g, "all");
  if (all || !strcmp(g, "shape")) { rng = 2026; test_shape(); }
  if (all || !strcmp(g, "quadrature")) { rng = 2026; test_quadrature(); }
  if (all || !strcmp(g, "element")) { rng = 2026; test_element(); }
  if (all || !strcmp(g, "patch")) { rng = 2026; test_patch(); }
  if (all || !strcmp(g, "sheet")) { rng = 2026; test_sheet(); }
  if (all || !strcmp(g, "crease")) { rng = 2026; test_crease(); }
  return TEST_DONE();
}
