/* The 3D P2 tetrahedron's convergence rates by a manufactured solution (fe3d.mms).
 *
 * Linear elasticity (the kernel's linear law, W = mu (eps:eps - tr(eps)^2/3) + K/2 tr(eps)^2, i.e.
 * lambda = K - 2 mu / 3) on a box 4 x 1 x 1 (unit-free: mm and MPa) meshed by gmsh at element
 * sizes 0.5, 0.25, 0.125 (not nested), the exact field
 *     u = e (v + grad phi),  v = (sin ky sin kz, sin kz sin kx, sin kx sin ky),  phi = sin kx sin ky sin kz / k
 * (v divergence-free with Lap v = -2 k^2 v; Lap grad phi = -3 k^2 grad phi), so the body force is
 *     f = -div sigma = e k^2 [2 mu v + 3 (2 mu + lambda) grad phi],
 * every boundary node held at the exact u, the stiffness from fe3d_element (the law's tangent is
 * constant), the load by the element rule. Errors by the same rule against the exact field:
 * ||u - u_h||_L2 and |u - u_h|_H1. Expected for P2: rates 3 and 2; asserted within 0.3 and 0.2
 * of them between the two finest meshes (gmsh's meshes are not nested, so a rate is an estimate
 * from the mean element size (volume / elements)^(1/3): on the coarser pair it reads 3.63 and
 * 2.30), and the L2 error falling at every refinement. Measured: 3.10 and 2.07 (48 516 DoFs).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe3d/fe3d_internal.h"
#include "mf_mesh3d.h"
#include "mf_pattern.h"
#include "sparse.h"
#include "build_pattern.h"
#include "test_util.h"

static const double E_ = 1e3, NU = 0.3, EPS = 1e-2, KW = 2.0;   /* Pa, -, mm, 1/mm: u ~ 1e-2 mm */

typedef struct { double mu, lam; } lame;

/* exact displacement u [3] and its gradient G [9] (G_ij = du_i/dx_j) at x [3] (mm) */
static void exact(const double *x, double u[3], double G[9]) {
  double k = KW, s[3], c[3];
  for (int i = 0; i < 3; ++i) { s[i] = sin(k * x[i]); c[i] = cos(k * x[i]); }
  double v[3] = {s[1] * s[2], s[2] * s[0], s[0] * s[1]};
  double gp[3] = {c[0] * s[1] * s[2], s[0] * c[1] * s[2], s[0] * s[1] * c[2]};  /* grad phi */
  for (int i = 0; i < 3; ++i) u[i] = EPS * (v[i] + gp[i]);
  if (!G) return;
  double Gv[9] = {0, k * c[1] * s[2], k * s[1] * c[2], k * s[2] * c[0], 0, k * c[2] * s[0], k * c[0] * s[1], k * s[0] * c[1], 0};
  double H[9] = {-k * s[0] * s[1] * s[2], k * c[0] * c[1] * s[2], k * c[0] * s[1] * c[2],
                 k * c[0] * c[1] * s[2], -k * s[0] * s[1] * s[2], k * s[0] * c[1] * c[2],
                 k * c[0] * s[1] * c[2], k * s[0] * c[1] * c[2], -k * s[0] * s[1] * s[2]};  /* Hessian of phi */
  for (int i = 0; i < 9; ++i) G[i] = EPS * (Gv[i] + H[i]);
}

/* the body force f [3] (N/mm^3 in these units) at x */
static void body_force(const lame *l, const double *x, double f[3]) {
  double k = KW, s[3], c[3];
  for (int i = 0; i < 3; ++i) { s[i] = sin(k * x[i]); c[i] = cos(k * x[i]); }
  double v[3] = {s[1] * s[2], s[2] * s[0], s[0] * s[1]};
  double gp[3] = {c[0] * s[1] * s[2], s[0] * c[1] * s[2], s[0] * s[1] * c[2]};
  for (int i = 0; i < 3; ++i) f[i] = EPS * k * k * (2 * l->mu * v[i] + 3 * (2 * l->mu + l->lam) * gp[i]);
}

typedef struct { double h, l2, h1; int dofs; } mms_row;

/* the element's nodes X [10][3] */
static void element_nodes(const mf_mesh3d_data *v, int e, double X[FE3D_NN][3]) {
  for (int a = 0; a < FE3D_NN; ++a)
    for (int c = 0; c < 3; ++c) X[a][c] = v->xyz[3 * v->elem_node[10 * e + a] + c];
}

/* solve on mesh v; errors into row */
static int solve_mms(const mf_mesh3d_data *v, const fe3d_material *m, const lame *l, mms_row *row) {
  int n = 3 * v->n_nodes, nf = 0, rc = 0;
  int *fixed = calloc((size_t)v->n_nodes, sizeof *fixed), *map = malloc((size_t)n * sizeof *map);
  int *ptr = malloc((size_t)v->n_elements * sizeof *ptr), *len = malloc((size_t)v->n_elements * sizeof *len);
  int *edof = malloc(30 * (size_t)v->n_elements * sizeof *edof);
  double *ub = calloc((size_t)n, sizeof *ub), *F = NULL;
  mf_sparse *K = NULL;
  double q[FE3D_NQ][4], B0[3] = {0, 0, 0}, g0[3] = {0, 0, 0};
  fe3d_quadrature(q);
  int gs = -1;
  for (int k = 0; k < v->n_groups; ++k)
    if (strcmp(v->group_name[k], "surface") == 0) gs = k;
  for (int f = 0; f < v->n_faces; ++f)
    if (v->face_group[f] == gs)
      for (int j = 0; j < 6; ++j) fixed[v->face_node[6 * f + j]] = 1;
  for (int i = 0; i < v->n_nodes; ++i) {
    double u[3];
    exact(v->xyz + 3 * i, u, NULL);
    for (int c = 0; c < 3; ++c) {
      map[3 * i + c] = fixed[i] ? -1 : nf++;
      if (fixed[i]) ub[3 * i + c] = u[c];
    }
  }
  F = calloc((size_t)(nf > 0 ? nf : 1), sizeof *F);
  for (int e = 0; e < v->n_elements; ++e) {
    ptr[e] = 30 * e;
    len[e] = 30;
    for (int a = 0; a < 10; ++a)
      for (int c = 0; c < 3; ++c) edof[30 * e + 3 * a + c] = map[3 * v->elem_node[10 * e + a] + c];
  }
  rc = mf_sparse_create_pattern(nf, v->n_elements, ptr, len, edof, MF_SPARSE_LLT_FIRST, "MMS stiffness", &K);
  if (rc) goto done;
  mf_sparse_zero(K);
  for (int e = 0; e < v->n_elements && !rc; ++e) {
    double X[FE3D_NN][3], Ke[FE3D_NU * FE3D_NU], Fe[FE3D_NU];
    element_nodes(v, e, X);
    rc = fe3d_element(m, (const double(*)[3])X, (const double(*)[3])X, B0, 0, g0, NULL, NULL, Ke);
    memset(Fe, 0, sizeof Fe);
    for (int iq = 0; iq < FE3D_NQ && !rc; ++iq) {                    /* Fe_a = int N_a f dV */
      double N[FE3D_NN], dNr[FE3D_NN][3], dNX[FE3D_NN][3], det, x[3] = {0, 0, 0}, f[3];
      fe3d_p2_shape(q[iq], N, dNr);
      fe3d_reference_gradients(FE3D_NN, (const double(*)[3])X, (const double(*)[3])dNr, dNX, &det);
      for (int a = 0; a < FE3D_NN; ++a)
        for (int c = 0; c < 3; ++c) x[c] += N[a] * X[a][c];
      body_force(l, x, f);
      for (int a = 0; a < FE3D_NN; ++a)
        for (int c = 0; c < 3; ++c) Fe[3 * a + c] += N[a] * f[c] * q[iq][3] * det;
    }
    for (int i = 0; i < 30; ++i) {                                   /* F_f -= K_fd u_d */
      int gi = edof[30 * e + i];
      if (gi < 0) continue;
      F[gi] += Fe[i];
      for (int j = 0; j < 30; ++j) {
        int a = j / 3, c = j % 3, node = v->elem_node[10 * e + a];
        if (map[3 * node + c] < 0) F[gi] -= Ke[30 * i + j] * ub[3 * node + c];
      }
    }
    mf_sparse_add_element(K, e, Ke, FE3D_NU);
  }
  if (!rc) rc = mf_sparse_factor(K, 0.0);
  if (!rc) rc = mf_sparse_solve(K, 1, F, nf);
  if (rc) goto done;
  for (int i = 0; i < v->n_nodes; ++i)
    for (int c = 0; c < 3; ++c)
      if (map[3 * i + c] >= 0) ub[3 * i + c] = F[map[3 * i + c]];
  double l2 = 0, h1 = 0, vol = 0;
  for (int e = 0; e < v->n_elements; ++e) {                          /* the errors by the element rule */
    double X[FE3D_NN][3];
    element_nodes(v, e, X);
    for (int iq = 0; iq < FE3D_NQ; ++iq) {
      double N[FE3D_NN], dNr[FE3D_NN][3], dNX[FE3D_NN][3], det, x[3] = {0, 0, 0}, uh[3] = {0, 0, 0}, Gh[9] = {0};
      double ue[3], Ge[9];
      fe3d_p2_shape(q[iq], N, dNr);
      fe3d_reference_gradients(FE3D_NN, (const double(*)[3])X, (const double(*)[3])dNr, dNX, &det);
      for (int a = 0; a < FE3D_NN; ++a) {
        const double *ua = ub + 3 * v->elem_node[10 * e + a];
        for (int c = 0; c < 3; ++c) {
          x[c] += N[a] * X[a][c];
          uh[c] += N[a] * ua[c];
          for (int d = 0; d < 3; ++d) Gh[3 * c + d] += ua[c] * dNX[a][d];
        }
      }
      exact(x, ue, Ge);
      double w = q[iq][3] * det;
      for (int c = 0; c < 3; ++c) l2 += w * (uh[c] - ue[c]) * (uh[c] - ue[c]);
      for (int c = 0; c < 9; ++c) h1 += w * (Gh[c] - Ge[c]) * (Gh[c] - Ge[c]);
      vol += w;
    }
  }
  row->l2 = sqrt(l2);
  row->h1 = sqrt(h1);
  row->h = cbrt(vol / v->n_elements);
  row->dofs = n;
done:
  mf_sparse_destroy(&K);
  free(fixed); free(map); free(ptr); free(len); free(edof); free(ub); free(F);
  return rc;
}

int main(void) {
  double md[2] = {1, 0}, fd[2] = {0, 1}, sizes[3] = {0.5, 0.25, 0.125};
  /* the box in mm (the kernel is unit-free: lengths in mm, moduli in N/mm^2 = MPa here) */
  mf_pattern *p = build_bare_strip(MF_MAT_LINEAR_ELASTIC, E_, NU, 0.0, md, 4.0, 1.0, 1.0, fd);
  fe3d_material m;
  memset(&m, 0, sizeof m);
  m.model = FE3D_MAT_LIN;
  m.G = E_ / (2 * (1 + NU));
  m.K = E_ / (3 * (1 - 2 * NU));
  lame l = {m.G, m.K - 2 * m.G / 3};
  mms_row rows[3];
  int ok = 1;
  for (int s = 0; s < 3 && ok; ++s) {
    mf_mesh3d *mesh = NULL;
    mf_mesh3d_options mo;
    mf_mesh3d_options_default(&mo);
    mo.h = sizes[s];
    int rc = mf_mesh3d_build(p, &mo, &mesh, NULL);
    CHECK(rc == 0, "mesh at size %g: %s", sizes[s], mf_error_last()->msg);
    if (rc == 0) {
      mf_mesh3d_data v;
      mf_mesh3d_view(mesh, &v);
      rc = solve_mms(&v, &m, &l, &rows[s]);
      CHECK(rc == 0, "solve at size %g: %s", sizes[s], mf_error_last()->msg);
    }
    ok = rc == 0;
    mf_mesh3d_destroy(&mesh);
  }
  if (ok) {
    printf("mms: P2 tetrahedra, linear elasticity, u = e (v + grad phi), k = %g/mm\n", KW);
    printf("  mesh size  mean h (mm)   DoFs      ||e||_L2     |e|_H1     rate L2  rate H1\n");
    for (int s = 0; s < 3; ++s) {
      double r2 = s ? log(rows[s - 1].l2 / rows[s].l2) / log(rows[s - 1].h / rows[s].h) : NAN;
      double r1 = s ? log(rows[s - 1].h1 / rows[s].h1) / log(rows[s - 1].h / rows[s].h) : NAN;
      printf("  %6.3f     %8.4f    %7d   %.4e   %.4e   %5.2f    %5.2f\n", sizes[s], rows[s].h, rows[s].dofs, rows[s].l2,
             rows[s].h1, r2, r1);
      if (s) CHECK(rows[s].l2 < rows[s - 1].l2, "L2 error falls at refinement %d", s);
    }
    printf("  expected rates: 3 (L2), 2 (H1)\n");
    double r2 = log(rows[1].l2 / rows[2].l2) / log(rows[1].h / rows[2].h);
    double r1 = log(rows[1].h1 / rows[2].h1) / log(rows[1].h / rows[2].h);
    CHECK(fabs(r2 - 3.0) < 0.3, "L2 rate %.2f (expected 3)", r2);
    CHECK(fabs(r1 - 2.0) < 0.2, "H1 rate %.2f (expected 2)", r1);
  }
  mf_pattern_destroy(&p);
  return TEST_DONE();
}
