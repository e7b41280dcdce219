/* 3D magnetostatics in an air box: the reduced scalar potential on quadratic tetrahedra
 * (formulation in mf_fe3d_mag.h and docs/mss.md, "3D magnetostatics").
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_mag_internal.h"

#include <math.h>
#include <string.h>

int mf_fe3d_mag_n_qp(void) { return FE3D_NQ; }

void mf_fe3d_mag_qp(int q, double xi[3]) {
  double r[FE3D_NQ][4];
  fe3d_quadrature(r);
  for (int i = 0; i < 3; ++i) xi[i] = r[q][i];
}

/* the element's node positions xe [10][3] on configuration x [3 n] */
static void elem_nodes(const mf_fe3d_mag *ms, const double *x, int e, double xe[FE3D_NN][3]) {
  const int *en = ms->en + FE3D_NN * e;
  for (int a = 0; a < FE3D_NN; ++a)
    for (int i = 0; i < 3; ++i) xe[a][i] = x[3 * en[a] + i];
}

/* shape values N [10], gradients g [10][3] (current) and det J at local point xi of element e on
 * configuration x; -1 when det J <= 0 */
static int elem_geom(const mf_fe3d_mag *ms, const double *x, int e, const double xi[3], double N[FE3D_NN],
                     double g[FE3D_NN][3], double *det) {
  double xe[FE3D_NN][3], dNr[FE3D_NN][3];
  elem_nodes(ms, x, e, xe);
  fe3d_p2_shape(xi, N, dNr);
  return fe3d_reference_gradients(FE3D_NN, (const double(*)[3])xe, (const double(*)[3])dNr, g, det);
}

/* ---------------------------------------------------------------- creation */

/* the bounding box and the free map (every node on a box face is prescribed) */
static int mag_box(mf_fe3d_mag *ms) {
  int n = ms->n_nodes;
  for (int i = 0; i < 3; ++i) ms->box[i] = ms->box[3 + i] = ms->X[i];
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 3; ++i) {
      ms->box[i] = fmin(ms->box[i], ms->X[3 * k + i]);
      ms->box[3 + i] = fmax(ms->box[3 + i], ms->X[3 * k + i]);
    }
  double ext = fmax(ms->box[3] - ms->box[0], fmax(ms->box[4] - ms->box[1], ms->box[5] - ms->box[2]));
  double tol = 1e-9 * ext;
  ms->n_free = 0;
  for (int k = 0; k < n; ++k) {
    int on = 0;
    for (int i = 0; i < 3; ++i)
      on |= fabs(ms->X[3 * k + i] - ms->box[i]) < tol || fabs(ms->X[3 * k + i] - ms->box[3 + i]) < tol;
    ms->fmap[k] = on ? -1 : ms->n_free++;
  }
  MF_CHECK(ms->n_free > 0, MF_ERR_INPUT, "3D magnetostatics: every node of the mesh lies on its bounding box");
  return 0;
}

int fe3d_mag_pattern(mf_fe3d_mag *ms, const int *fmap, int nf, const char *name, mf_sparse **out) {
  int err = 0, ne = ms->n_elem;
  int *ptr = NULL, *len = NULL, *fd = NULL;
  MF_MALLOC_GOTO(ptr, ne, int);
  MF_MALLOC_GOTO(len, ne, int);
  MF_MALLOC_GOTO(fd, (size_t)ne * FE3D_NN, int);
  for (int e = 0; e < ne; ++e) {
    ptr[e] = FE3D_NN * e;
    len[e] = FE3D_NN;
    for (int a = 0; a < FE3D_NN; ++a) fd[FE3D_NN * e + a] = fmap[ms->en[FE3D_NN * e + a]];
  }
  MF_CALL_GOTO(mf_sparse_create_pattern(nf, ne, ptr, len, fd, MF_SPARSE_SPD, name, out));
  ms->st.analyses++;
done:
  mf_free(ptr);
  mf_free(len);
  mf_free(fd);
  return err;
}

/* every reference element positive at every quadrature point */
static int mag_check_reference(const mf_fe3d_mag *ms) {
  for (int e = 0; e < ms->n_elem; ++e)
    for (int q = 0; q < FE3D_NQ; ++q) {
      double N[FE3D_NN], g[FE3D_NN][3], det;
      const int *en = ms->en + FE3D_NN * e;
      MF_CHECK(elem_geom(ms, ms->X, e, ms->q[q], N, g, &det) == 0, MF_ERR_INPUT,
               "3D magnetostatics: reference element %d has det J = %.3g mm^3 at quadrature point %d (near (%.4g, %.4g, "
               "%.4g) mm): inverted or too strongly curved",
               e + 1, det * 1e9, q, 1e3 * ms->X[3 * en[0]], 1e3 * ms->X[3 * en[0] + 1], 1e3 * ms->X[3 * en[0] + 2]);
    }
  return 0;
}

int mf_fe3d_mag_create(const mf_mesh3d *mesh, mf_fe3d_mag_bc bc, mf_fe3d_mag **out) {
  int err = 0;
  mf_fe3d_mag *ms = NULL;
  MF_CHECK(mesh && out, MF_ERR_USAGE, "mf_fe3d_mag_create: NULL argument");
  MF_CHECK(bc == MF_FE3D_MAG_BC_ZERO || bc == MF_FE3D_MAG_BC_DIPOLE, MF_ERR_USAGE,
           "mf_fe3d_mag_create: boundary condition %d is neither ZERO (0) nor DIPOLE (1)", (int)bc);
  *out = NULL;
  mf_mesh3d_data v;
  mf_mesh3d_view(mesh, &v);
  MF_CHECK(v.type == MF_ELEM3_TET10, MF_ERR_INPUT,
           "3D magnetostatics: the mesh has elements of type %d; only quadratic tetrahedra (TET10) are supported", v.type);
  MF_CHECK(v.n_nodes > 0 && v.n_elements > 0, MF_ERR_INPUT, "3D magnetostatics: the mesh is empty");
  MF_MALLOC_GOTO(ms, 1, mf_fe3d_mag);
  ms->bc = bc;
  ms->n_nodes = v.n_nodes;
  ms->n_elem = v.n_elements;
  int n = v.n_nodes, ne = v.n_elements;
  fe3d_quadrature(ms->q);
  MF_MALLOC_GOTO(ms->X, 3 * (size_t)n, double);
  MF_MALLOC_GOTO(ms->x, 3 * (size_t)n, double);
  memcpy(ms->X, v.xyz, 3 * (size_t)n * sizeof(double));
  memcpy(ms->x, v.xyz, 3 * (size_t)n * sizeof(double));
  MF_MALLOC_GOTO(ms->en, (size_t)ne * FE3D_NN, int);
  memcpy(ms->en, v.elem_node, (size_t)ne * FE3D_NN * sizeof(int));
  MF_MALLOC_GOTO(ms->fmap, n, int);
  MF_MALLOC_GOTO(ms->phi, n, double);
  MF_MALLOC_GOTO(ms->m, 3 * (size_t)ne * FE3D_NQ, double);
  MF_MALLOC_GOTO(ms->mel, 3 * (size_t)ne, double);
  MF_CALL_GOTO(mag_check_reference(ms));
  MF_CALL_GOTO(mag_box(ms));
  MF_MALLOC_GOTO(ms->rhs, ms->n_free, double);
  MF_CALL_GOTO(fe3d_mag_pattern(ms, ms->fmap, ms->n_free, "3D magnetostatic matrix", &ms->K));
  ms->st.n_nodes = n;
  ms->st.n_free = ms->n_free;
  ms->st.n_elem = ne;
  *out = ms;
  ms = NULL;
done:
  mf_fe3d_mag_destroy(&ms);
  return err;
}

void mf_fe3d_mag_destroy(mf_fe3d_mag **pms) {
  if (!pms || !*pms) return;
  mf_fe3d_mag *ms = *pms;
  mf_sparse_destroy(&ms->K);
  mf_sparse_destroy(&ms->xK);
  mf_free(ms->xfixed); mf_free(ms->xfmap); mf_free(ms->xb); mf_free(ms->xw);
  mf_free(ms->X); mf_free(ms->x); mf_free(ms->en); mf_free(ms->fmap); mf_free(ms->phi); mf_free(ms->rhs);
  mf_free(ms->m); mf_free(ms->mel);
  mf_free(ms);
  *pms = NULL;
}

/* ---------------------------------------------------------------- the solve */

/* the magnetization into ms->m, its element means, the total moment and the centre */
static int mag_moment(mf_fe3d_mag *ms, const double *m) {
  int ne = ms->n_elem;
  double wsum = 0.0, c[3] = {0, 0, 0};
  size_t nm = 3 * (size_t)ne * FE3D_NQ;
  if (m) memcpy(ms->m, m, nm * sizeof(double));
  else memset(ms->m, 0, nm * sizeof(double));
  memset(ms->moment, 0, sizeof ms->moment);
  for (int e = 0; e < ne; ++e) {
    double vol = 0.0, me[3] = {0, 0, 0};
    for (int q = 0; q < FE3D_NQ; ++q) {
      double N[FE3D_NN], g[FE3D_NN][3], det, xq[3] = {0, 0, 0};
      const int *en = ms->en + FE3D_NN * e;
      MF_CHECK(elem_geom(ms, ms->x, e, ms->q[q], N, g, &det) == 0, MF_ERR_SOLVER,
               "3D magnetostatics: element %d is inverted in the configuration (det J = %.3g mm^3 near (%.4g, %.4g, "
               "%.4g) mm)",
               e + 1, det * 1e9, 1e3 * ms->x[3 * en[0]], 1e3 * ms->x[3 * en[0] + 1], 1e3 * ms->x[3 * en[0] + 2]);
      const double *mq = ms->m + 3 * ((size_t)e * FE3D_NQ + (size_t)q);
      double w = ms->q[q][3] * det, a = sqrt(mq[0] * mq[0] + mq[1] * mq[1] + mq[2] * mq[2]);
      MF_CHECK(isfinite(a), MF_ERR_USAGE, "mf_fe3d_mag_solve: magnetization of element %d at point %d is not finite",
               e + 1, q);
      for (int b = 0; b < FE3D_NN; ++b)
        for (int i = 0; i < 3; ++i) xq[i] += N[b] * ms->x[3 * en[b] + i];
      vol += w;
      for (int i = 0; i < 3; ++i) { me[i] += mq[i] * w; c[i] += a * w * xq[i]; }
      wsum += a * w;
    }
    for (int i = 0; i < 3; ++i) { ms->moment[i] += me[i]; ms->mel[3 * e + i] = me[i] / vol; }
  }
  for (int i = 0; i < 3; ++i) ms->centre[i] = wsum > 0 ? c[i] / wsum : 0.5 * (ms->box[i] + ms->box[3 + i]);
  return 0;
}

/* the potential on the box: 0, or the dipole of the total moment at the centre */
static void mag_boundary(mf_fe3d_mag *ms) {
  for (int k = 0; k < ms->n_nodes; ++k) {
    ms->phi[k] = 0.0;
    if (ms->fmap[k] >= 0 || ms->bc != MF_FE3D_MAG_BC_DIPOLE) continue;
    double r[3], r2 = 0.0, mr = 0.0;
    for (int i = 0; i < 3; ++i) {
      r[i] = ms->x[3 * k + i] - ms->centre[i];
      r2 += r[i] * r[i];
      mr += ms->moment[i] * r[i];
    }
    ms->phi[k] = mr / (4.0 * MF_PI * r2 * sqrt(r2));                       /* phi = m.r / (4 pi r^3) */
  }
}

/* K and the right-hand side (int grad w . M, less the Dirichlet lift) */
static void mag_assemble(mf_fe3d_mag *ms) {
  mf_sparse_zero(ms->K);
  memset(ms->rhs, 0, (size_t)ms->n_free * sizeof(double));
  for (int e = 0; e < ms->n_elem; ++e) {
    const int *en = ms->en + FE3D_NN * e;
    double Ke[FE3D_NN * FE3D_NN], fe[FE3D_NN];
    memset(Ke, 0, sizeof Ke);
    memset(fe, 0, sizeof fe);
    for (int q = 0; q < FE3D_NQ; ++q) {
      double N[FE3D_NN], g[FE3D_NN][3], det;
      elem_geom(ms, ms->x, e, ms->q[q], N, g, &det);                       /* positive: mag_moment checked it */
      double w = ms->q[q][3] * det;
      const double *mq = ms->m + 3 * ((size_t)e * FE3D_NQ + (size_t)q);
      for (int a = 0; a < FE3D_NN; ++a) {
        for (int b = 0; b < FE3D_NN; ++b)
          Ke[a * FE3D_NN + b] += (g[a][0] * g[b][0] + g[a][1] * g[b][1] + g[a][2] * g[b][2]) * w; /* grad N.grad N */
        fe[a] += (g[a][0] * mq[0] + g[a][1] * mq[1] + g[a][2] * mq[2]) * w;                      /* grad N.M */
      }
    }
    for (int a = 0; a < FE3D_NN; ++a) {
      int fa = ms->fmap[en[a]];
      if (fa < 0) continue;
      double r = fe[a];
      for (int b = 0; b < FE3D_NN; ++b)
        if (ms->fmap[en[b]] < 0) r -= Ke[a * FE3D_NN + b] * ms->phi[en[b]];                    /* Dirichlet lift */
      ms->rhs[fa] += r;
    }
    mf_sparse_add_element(ms->K, e, Ke, FE3D_NN);
  }
}

int mf_fe3d_mag_solve(mf_fe3d_mag *ms, const double *xyz, const double *m, const double Ba[3]) {
  MF_CHECK(ms && Ba && isfinite(Ba[0]) && isfinite(Ba[1]) && isfinite(Ba[2]), MF_ERR_USAGE,
           "mf_fe3d_mag_solve: bad arguments");
  int n = ms->n_nodes, neg, zero;
  double t0 = mf_clock_seconds();
  ms->solved = 0;
  memcpy(ms->x, xyz ? xyz : ms->X, 3 * (size_t)n * sizeof(double));
  memcpy(ms->Ba, Ba, sizeof ms->Ba);
  MF_CALL(mag_moment(ms, m));
  mag_boundary(ms);
  mag_assemble(ms);
  double t1 = mf_clock_seconds();
  ms->st.t_assemble += t1 - t0;
  MF_CALL(mf_sparse_factor(ms->K, 0.0));
  mf_sparse_inertia(ms->K, &neg, &zero);
  MF_CHECK(neg == 0 && zero == 0, MF_ERR_SOLVER,
           "3D magnetostatics: the matrix is not positive definite (%d negative, %d zero pivots)", neg, zero);
  double t2 = mf_clock_seconds();
  ms->st.t_factor += t2 - t1;
  MF_CALL(mf_sparse_solve(ms->K, 1, ms->rhs, ms->n_free));                 /* rhs := the free potentials */
  for (int k = 0; k < n; ++k)
    if (ms->fmap[k] >= 0) ms->phi[k] = ms->rhs[ms->fmap[k]];
  ms->st.nnz_L = mf_sparse_nnz_L(ms->K);
  ms->st.t_solve += mf_clock_seconds() - t2;
  ms->st.solves++;
  ms->solved = 1;
  return 0;
}

const double *mf_fe3d_mag_potential(const mf_fe3d_mag *ms) { return ms->phi; }
void mf_fe3d_mag_get_stats(const mf_fe3d_mag *ms, mf_fe3d_mag_stats *s) { *s = ms->st; }

/* ---------------------------------------------------------------- fields */

/* H, B and x at local point xi of element e with magnetization M [3] there */
static int field_at(const mf_fe3d_mag *ms, int e, const double xi[3], const double M[3], double H[3], double B[3],
                    double x[3]) {
  double N[FE3D_NN], g[FE3D_NN][3], det, h[3], p[3] = {0, 0, 0};
  if (elem_geom(ms, ms->x, e, xi, N, g, &det)) return -1;
  const int *en = ms->en + FE3D_NN * e;
  for (int i = 0; i < 3; ++i) h[i] = ms->Ba[i] / MF_MU0;                   /* H = H_a - grad phi */
  for (int a = 0; a < FE3D_NN; ++a)
    for (int i = 0; i < 3; ++i) {
      h[i] -= ms->phi[en[a]] * g[a][i];
      p[i] += N[a] * ms->x[3 * en[a] + i];
    }
  for (int i = 0; i < 3; ++i) {
    if (H) H[i] = h[i];
    if (B) B[i] = MF_MU0 * (h[i] + M[i]);                                  /* B = mu0 (H + M) */
    if (x) x[i] = p[i];
  }
  return 0;
}

int mf_fe3d_mag_field_qp(const mf_fe3d_mag *ms, int e, int q, double H[3], double B[3], double x[3]) {
  if (!ms || !ms->solved || e < 0 || e >= ms->n_elem || q < 0 || q >= FE3D_NQ) return -1;
  return field_at(ms, e, ms->q[q], ms->m + 3 * ((size_t)e * FE3D_NQ + (size_t)q), H, B, x);
}

int mf_fe3d_mag_field(const mf_fe3d_mag *ms, int e, const double xi[3], double H[3], double B[3], double x[3]) {
  if (!ms || !ms->solved || e < 0 || e >= ms->n_elem) return -1;
  return field_at(ms, e, xi, ms->mel + 3 * e, H, B, x);
}

/* barycentric coordinates L [4] of x in the straight tetrahedron of element e's corners; -1 if flat */
static int corner_bary(const mf_fe3d_mag *ms, int e, const double x[3], double L[4]) {
  const int *en = ms->en + FE3D_NN * e;
  const double *p0 = ms->x + 3 * en[0];
  double A[9], r[3];
  for (int j = 0; j < 3; ++j) {
    const double *pj = ms->x + 3 * en[j + 1];
    for (int i = 0; i < 3; ++i) A[3 * i + j] = pj[i] - p0[i];
  }
  for (int i = 0; i < 3; ++i) r[i] = x[i] - p0[i];
  double d = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) + A[2] * (A[3] * A[7] - A[4] * A[6]);
  if (d == 0.0) return -1;
  double s[3];
  for (int j = 0; j < 3; ++j) {                                            /* Cramer: column j replaced by r */
    double C[9];
    memcpy(C, A, sizeof C);
    for (int i = 0; i < 3; ++i) C[3 * i + j] = r[i];
    s[j] = (C[0] * (C[4] * C[8] - C[5] * C[7]) - C[1] * (C[3] * C[8] - C[5] * C[6]) + C[2] * (C[3] * C[7] - C[4] * C[6])) / d;
  }
  L[1] = s[0]; L[2] = s[1]; L[3] = s[2];
  L[0] = 1.0 - s[0] - s[1] - s[2];
  return 0;
}

/* Newton on the isoparametric map x(xi) = x from xi (a few steps); 0 when it converged */
static int newton_local(const mf_fe3d_mag *ms, int e, const double x[3], double xi[3]) {
  double xe[FE3D_NN][3];
  elem_nodes(ms, ms->x, e, xe);
  for (int it = 0; it < 8; ++it) {
    double N[FE3D_NN], dNr[FE3D_NN][3], J[9] = {0}, r[3] = {x[0], x[1], x[2]};
    fe3d_p2_shape(xi, N, dNr);
    for (int a = 0; a < FE3D_NN; ++a)
      for (int i = 0; i < 3; ++i) {
        r[i] -= N[a] * xe[a][i];
        for (int b = 0; b < 3; ++b) J[3 * i + b] += xe[a][i] * dNr[a][b];
      }
    double d = J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) + J[2] * (J[3] * J[7] - J[4] * J[6]);
    if (!(fabs(d) > 0)) return -1;
    double dx[3];
    for (int j = 0; j < 3; ++j) {
      double C[9];
      memcpy(C, J, sizeof C);
      for (int i = 0; i < 3; ++i) C[3 * i + j] = r[i];
      dx[j] = (C[0] * (C[4] * C[8] - C[5] * C[7]) - C[1] * (C[3] * C[8] - C[5] * C[6]) + C[2] * (C[3] * C[7] - C[4] * C[6])) / d;
    }
    for (int j = 0; j < 3; ++j) xi[j] += dx[j];
    if (fabs(dx[0]) + fabs(dx[1]) + fabs(dx[2]) < 1e-13) return 0;
  }
  return -1;
}

int mf_fe3d_mag_locate(const mf_fe3d_mag *ms, const double x[3], double xi[3]) {
  const double eps = 1e-10, loose = 0.05;
  for (int e = 0; e < ms->n_elem; ++e) {
    double L[4];
    if (corner_bary(ms, e, x, L)) continue;
    if (fmin(fmin(L[0], L[1]), fmin(L[2], L[3])) < -loose) continue;     /* far from this element */
    double t[3] = {L[1], L[2], L[3]};
    if (newton_local(ms, e, x, t)) continue;
    if (t[0] >= -eps && t[1] >= -eps && t[2] >= -eps && t[0] + t[1] + t[2] <= 1 + eps) {
      memcpy(xi, t, sizeof t);
      return e;
    }
  }
  return -1;
}

int mf_fe3d_mag_average(const mf_fe3d_mag *ms, const int *emask, double H[3], double B[3], double *vol) {
  MF_CHECK(ms, MF_ERR_USAGE, "mf_fe3d_mag_average: NULL solver");
  MF_CHECK(ms->solved, MF_ERR_USAGE, "mf_fe3d_mag_average: no solved field");
  double sh[3] = {0, 0, 0}, sb[3] = {0, 0, 0}, sv = 0.0;
  for (int e = 0; e < ms->n_elem; ++e) {
    if (emask && !emask[e]) continue;
    for (int q = 0; q < FE3D_NQ; ++q) {
      double N[FE3D_NN], g[FE3D_NN][3], det, h[3], b[3];
      elem_geom(ms, ms->x, e, ms->q[q], N, g, &det);
      mf_fe3d_mag_field_qp(ms, e, q, h, b, NULL);
      double w = ms->q[q][3] * det;
      sv += w;
      for (int i = 0; i < 3; ++i) { sh[i] += h[i] * w; sb[i] += b[i] * w; }
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (H) H[i] = sv > 0 ? sh[i] / sv : 0.0;
    if (B) B[i] = sv > 0 ? sb[i] / sv : 0.0;
  }
  if (vol) *vol = sv;
  return 0;
}

/* ---------------------------------------------------------------- the Maxwell stress */

int mf_fe3d_mag_maxwell_forces(const mf_fe3d_mag *ms, const int *emask, double self, double *f) {
  MF_CHECK(ms && f, MF_ERR_USAGE, "mf_fe3d_mag_maxwell_forces: NULL argument");
  MF_CHECK(ms->solved, MF_ERR_USAGE, "mf_fe3d_mag_maxwell_forces: no solved field");
  const double *Ba = ms->Ba;
  for (int e = 0; e < ms->n_elem; ++e) {
    if (emask && !emask[e]) continue;
    const int *en = ms->en + FE3D_NN * e;
    for (int q = 0; q < FE3D_NQ; ++q) {
      double N[FE3D_NN], g[FE3D_NN][3], det, B[3], S[9];
      MF_CHECK(elem_geom(ms, ms->x, e, ms->q[q], N, g, &det) == 0, MF_ERR_SOLVER, "3D Maxwell stress: element %d is inverted",
               e + 1);
      mf_fe3d_mag_field_qp(ms, e, q, NULL, B, NULL);
      double b[3] = {B[0] - Ba[0], B[1] - Ba[1], B[2] - Ba[2]};
      double ab = Ba[0] * b[0] + Ba[1] * b[1] + Ba[2] * b[2], bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
      for (int i = 0; i < 3; ++i)                                          /* mu0 (sigma_s - sigma(B_a)) */
        for (int j = 0; j < 3; ++j)
          S[3 * i + j] = Ba[i] * b[j] + b[i] * Ba[j] + self * b[i] * b[j] - (i == j ? ab + 0.5 * self * bb : 0.0);
      double w = ms->q[q][3] * det / MF_MU0;
      for (int a = 0; a < FE3D_NN; ++a)
        for (int i = 0; i < 3; ++i)                                        /* f_a = - int sigma grad N_a */
          f[3 * en[a] + i] -= (S[3 * i] * g[a][0] + S[3 * i + 1] * g[a][1] + S[3 * i + 2] * g[a][2]) * w;
    }
  }
  return 0;
}
