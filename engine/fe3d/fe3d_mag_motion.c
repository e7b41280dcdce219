/* Mesh motion of the air of a 3D magnetostatic mesh (mf_fe3d_mag.h): the harmonic extension of
 * the structure's displacement into the air, its adjoint (the Maxwell forces of the air nodes
 * carried to the structure) and the updated-Lagrangian rebase; the 3D counterpart of the 2D
 * extension (engine/fe/fe_magnetostatics.c), the same Jacobian-based stiffening.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_mag_internal.h"

#include <math.h>
#include <string.h>

/* Jacobian-based stiffening (Stein, Tezduyar and Benney 2003): weight (V_ref / V_e)^chi; chi = 2
 * keeps the small elements at the structure nearly rigid */
#define MOTION_CHI 2.0

/* shape gradients g [10][3] and det J at quadrature point q of element e on the base geometry */
static int base_geom(const mf_fe3d_mag *ms, int e, int q, double g[FE3D_NN][3], double *det) {
  double xe[FE3D_NN][3], N[FE3D_NN], dNr[FE3D_NN][3];
  const int *en = ms->en + FE3D_NN * e;
  for (int a = 0; a < FE3D_NN; ++a)
    for (int i = 0; i < 3; ++i) xe[a][i] = ms->xb[3 * en[a] + i];
  fe3d_p2_shape(ms->q[q], N, dNr);
  return fe3d_reference_gradients(FE3D_NN, (const double(*)[3])xe, (const double(*)[3])dNr, g, det);
}

/* K_e of the unweighted Laplacian of element e on the base geometry and its volume; -1 when inverted */
static int motion_element(const mf_fe3d_mag *ms, int e, double Ke[FE3D_NN * FE3D_NN], double *vol) {
  memset(Ke, 0, FE3D_NN * FE3D_NN * sizeof *Ke);
  *vol = 0.0;
  for (int q = 0; q < FE3D_NQ; ++q) {
    double g[FE3D_NN][3], det;
    if (base_geom(ms, e, q, g, &det)) return -1;
    double w = ms->q[q][3] * det;
    *vol += w;
    for (int a = 0; a < FE3D_NN; ++a)
      for (int b = 0; b < FE3D_NN; ++b) Ke[a * FE3D_NN + b] += (g[a][0] * g[b][0] + g[a][1] * g[b][1] + g[a][2] * g[b][2]) * w;
  }
  return 0;
}

/* assemble and factorize the weighted Laplacian on the moving nodes, on the base geometry */
static int motion_factor(mf_fe3d_mag *ms) {
  int neg, zero;
  mf_sparse_zero(ms->xK);
  for (int e = 0; e < ms->n_elem; ++e) {
    double Ke[FE3D_NN * FE3D_NN], vol;
    MF_CHECK(motion_element(ms, e, Ke, &vol) == 0, MF_ERR_SOLVER, "mesh motion: element %d of the base configuration is inverted",
             e + 1);
    ms->xw[e] = pow(ms->vref / vol, MOTION_CHI);
    for (int k = 0; k < FE3D_NN * FE3D_NN; ++k) Ke[k] *= ms->xw[e];
    mf_sparse_add_element(ms->xK, e, Ke, FE3D_NN);
  }
  MF_CALL(mf_sparse_factor(ms->xK, 0.0));
  mf_sparse_inertia(ms->xK, &neg, &zero);
  MF_CHECK(neg == 0 && zero == 0, MF_ERR_INTERNAL, "mesh motion: the Laplacian is not positive definite (%d negative, %d zero pivots)",
           neg, zero);
  ms->xdirty = 0;
  return 0;
}

/* The coupling K_mf of the moving nodes to the fixed ones, element by element; free_v [3 xn_free]
 * (x, then y, then z by moving index), node_v [3 n_nodes]. transpose 0: free_v -= K_mf (node_v -
 * (xb - X)) at the fixed nodes (the increment from the base); 1: node_v -= K_mf^T free_v there. */
static void motion_coupling(const mf_fe3d_mag *ms, int transpose, double *free_v, double *node_v) {
  size_t nf = (size_t)ms->xn_free;
  for (int e = 0; e < ms->n_elem; ++e) {
    const int *en = ms->en + FE3D_NN * e;
    int any_f = 0, any_x = 0;
    for (int a = 0; a < FE3D_NN; ++a) { any_f |= ms->xfmap[en[a]] >= 0; any_x |= ms->xfixed[en[a]] != 0; }
    if (!any_f || !any_x) continue;
    double Ke[FE3D_NN * FE3D_NN], vol;
    if (motion_element(ms, e, Ke, &vol)) continue;                          /* motion_factor refused it */
    for (int a = 0; a < FE3D_NN; ++a) {
      int fa = ms->xfmap[en[a]];
      if (fa < 0) continue;
      for (int c = 0; c < FE3D_NN; ++c) {
        int nc = en[c];
        if (ms->xfmap[nc] >= 0 || !ms->xfixed[nc]) continue;
        double k = Ke[a * FE3D_NN + c] * ms->xw[e];
        for (int d = 0; d < 3; ++d) {
          size_t i = (size_t)d * nf + (size_t)fa;
          int j = 3 * nc + d;
          if (transpose) node_v[j] -= k * free_v[i];
          else free_v[i] -= k * (node_v[j] - (ms->xb[j] - ms->X[j]));
        }
      }
    }
  }
}

/* the moving nodes (neither fixed nor on the box), the base geometry and the pattern, once */
static int motion_setup(mf_fe3d_mag *ms, const char *fixed) {
  int err = 0, n = ms->n_nodes, ne = ms->n_elem;
  ms->vref = (ms->box[3] - ms->box[0]) * (ms->box[4] - ms->box[1]) * (ms->box[5] - ms->box[2]) / ne;
  MF_MALLOC_GOTO(ms->xfmap, n, int);
  MF_MALLOC_GOTO(ms->xfixed, n, char);
  MF_MALLOC_GOTO(ms->xb, 3 * (size_t)n, double);
  MF_MALLOC_GOTO(ms->xw, ne, double);
  memcpy(ms->xfixed, fixed, (size_t)n);
  memcpy(ms->xb, ms->X, 3 * (size_t)n * sizeof(double));
  ms->xn_free = 0;
  for (int i = 0; i < n; ++i) ms->xfmap[i] = (fixed[i] || ms->fmap[i] < 0) ? -1 : ms->xn_free++;
  if (ms->xn_free == 0) goto done;
  MF_CALL_GOTO(fe3d_mag_pattern(ms, ms->xfmap, ms->xn_free, "3D mesh-motion Laplacian", &ms->xK));
  ms->xdirty = 1;
done:
  return err;
}

int mf_fe3d_mag_extend(mf_fe3d_mag *ms, const char *fixed, double *u) {
  int err = 0, n;
  double *b = NULL;
  MF_CHECK(ms && fixed && u, MF_ERR_USAGE, "mf_fe3d_mag_extend: NULL argument");
  n = ms->n_nodes;
  if (!ms->xfixed) MF_CALL(motion_setup(ms, fixed));
  else
    for (int i = 0; i < n; ++i)
      MF_CHECK(!fixed[i] == !ms->xfixed[i], MF_ERR_USAGE, "mf_fe3d_mag_extend: the fixed set changed (node %d)", i + 1);
  for (int i = 0; i < n; ++i)                                               /* the box stays */
    if (ms->fmap[i] < 0 && !fixed[i]) u[3 * i] = u[3 * i + 1] = u[3 * i + 2] = 0.0;
  if (ms->xn_free == 0) return 0;
  if (ms->xdirty) MF_CALL(motion_factor(ms));
  size_t nf = (size_t)ms->xn_free;
  MF_MALLOC_GOTO(b, 3 * nf, double);                                        /* three right-hand sides */
  motion_coupling(ms, 0, b, u);
  MF_CALL_GOTO(mf_sparse_solve(ms->xK, 3, b, ms->xn_free));
  for (int i = 0; i < n; ++i)
    if (ms->xfmap[i] >= 0)
      for (int d = 0; d < 3; ++d) u[3 * i + d] = ms->xb[3 * i + d] - ms->X[3 * i + d] + b[(size_t)d * nf + (size_t)ms->xfmap[i]];
done:
  mf_free(b);
  return err;
}

int mf_fe3d_mag_extend_adjoint(mf_fe3d_mag *ms, double *f) {
  int err = 0;
  double *z = NULL;
  MF_CHECK(ms && f, MF_ERR_USAGE, "mf_fe3d_mag_extend_adjoint: NULL argument");
  MF_CHECK(ms->xfixed != NULL, MF_ERR_USAGE, "mf_fe3d_mag_extend_adjoint: no extension yet (mf_fe3d_mag_extend first)");
  if (ms->xn_free == 0) return 0;
  if (ms->xdirty) MF_CALL(motion_factor(ms));
  size_t nf = (size_t)ms->xn_free;
  MF_MALLOC_GOTO(z, 3 * nf, double);
  for (int i = 0; i < ms->n_nodes; ++i)                                     /* z = K_mm^-1 f_m (K symmetric) */
    if (ms->xfmap[i] >= 0)
      for (int d = 0; d < 3; ++d) z[(size_t)d * nf + (size_t)ms->xfmap[i]] = f[3 * i + d];
  MF_CALL_GOTO(mf_sparse_solve(ms->xK, 3, z, ms->xn_free));
  motion_coupling(ms, 1, z, f);                                             /* f_s -= K_sm z: E = -K_mm^-1 K_ms */
done:
  mf_free(z);
  return err;
}

int mf_fe3d_mag_motion_rebase(mf_fe3d_mag *ms, const double *u) {
  MF_CHECK(ms && u, MF_ERR_USAGE, "mf_fe3d_mag_motion_rebase: NULL argument");
  if (!ms->xb) return 0;                                                    /* no extension yet */
  for (int i = 0; i < 3 * ms->n_nodes; ++i) ms->xb[i] = ms->X[i] + u[i];
  ms->xdirty = 1;
  return 0;
}
