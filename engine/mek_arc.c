/* The MEK's pseudo-arc-length continuation (mf_model_options.arc_length; docs/physics.md,
 * "Arc-length continuation of strips"): the strip's callbacks for the continuation driver
 * (engine/continuation.h).
 *
 * The unknowns are z = (x, lam): the chain's variables x [n_var] (angles, crease stretches,
 * particle lags) and the multipliers lam [n_con] of the end constraints c(x) = 0. The residual is
 * the KKT system G = (grad Pi + J^T lam, c), its tangent the saddle-point matrix
 *   T = [K J^T; J 0],  K = Hess Pi + sum lam_i Hess c_i,  J = dc/dx,
 * factored by block elimination on the banded LDL^T of K: Y = K^-1 J^T, S = J Y, and
 * T^-1 (r1, r2) = (z - Y l, l) with z = K^-1 r1, l = S^-1 (J z - r2). The stability count is the
 * inertia of the reduced Hessian (K on the null space of J): neg(K) + pos(S) - n_con, as for the
 * field continuation's rows (mek_solve.c). dG/dB = (d grad Pi / dB, 0): the magnetic terms are at
 * most quadratic in B (Zeeman and gradient linear, induced magnetization quadratic), so the central
 * difference over +-1 T is exact up to rounding. <z1, z2> = x1.x2 / max(1, n_var) rad^2 (an arc
 * unit is one radian of RMS rotation; the multipliers do not enter the norm). The corrector turns
 * no variable by more than 0.5 rad per iteration (as Newton does); a step that turns one by more
 * than max_step_rad is halved.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <string.h>

#include "continuation.h"
#include "mek_internal.h"

typedef struct {
  mf_mek *m;
  int nv, nc;
  double su2;
  double target[MF_MAX_CON];     /* the end constraints' targets at full load */
  double S[MF_MAX_CON * MF_MAX_CON];
  double *g;                     /* [nv] grad Pi at the last eval */
  double *J, *Y;                 /* [nc nv] dc/dx and K^-1 J^T */
  double *gp, *gm;               /* [nv] the magnetic gradient at B +- 1 T */
  double *zs;                    /* [nv + nc] a residual not kept */
} arc_ctx;

static void mk_axpy(void *ctx, double *x, double a, const double *du) {
  int n = ((arc_ctx *)ctx)->nv + ((arc_ctx *)ctx)->nc;
  for (int i = 0; i < n; ++i) x[i] += a * du[i];
}

static void mk_diff(void *ctx, const double *x, const double *y, double *d) {
  int n = ((arc_ctx *)ctx)->nv + ((arc_ctx *)ctx)->nc;
  for (int i = 0; i < n; ++i) d[i] = x[i] - y[i];
}

/* the chain's variables only: the multipliers are not part of the path's length */
static double mk_sdot(void *ctx, const double *u, const double *v) {
  const arc_ctx *a = ctx;
  double s = 0.0;
  for (int i = 0; i < a->nv; ++i) s += u[i] * v[i];
  return s / a->su2;
}

/* G = (grad Pi + J^T lam, c) and Pi at (z, B); K and J assembled for mk_factor */
static int mk_eval(void *ctx, const double *z, double B, double *G, double *E) {
  arc_ctx *a = ctx;
  mf_mek *m = a->m;
  int nv = a->nv, nc = a->nc;
  const double *lam = z + nv;
  double c[MF_MAX_CON] = {0};
  mf_band_zero(&m->H);
  mf_mek_eval_energy(m, B, z, MF_PART_ALL, E, a->g, &m->H);
  if (nc) mf_mek_eval_constraints(m, z, lam, c, a->J, &m->H);
  for (int i = 0; i < nv; ++i) {
    double v = a->g[i];
    for (int j = 0; j < nc; ++j) v += a->J[(size_t)j * nv + i] * lam[j];
    G[i] = v;
  }
  for (int j = 0; j < nc; ++j) G[nv + j] = c[j];
  return 0;
}

/* Newton's test (mek_solve.c): max |grad Pi + J^T lam| / force scale and |c| / length <= tol */
static int mk_small(void *ctx, const double *G, double B) {
  const arc_ctx *a = ctx;
  const mf_mek *m = a->m;
  double rf = 0.0, rc = 0.0;
  for (int i = 0; i < a->nv; ++i) {
    if (!isfinite(G[i])) return -1;
    rf = fmax(rf, fabs(G[i]));
  }
  for (int j = 0; j < a->nc; ++j) {
    if (!isfinite(G[a->nv + j])) return -1;
    rc = fmax(rc, fabs(G[a->nv + j]));
  }
  return fmax(rf / mf_mek_force_scale(m, B), rc / m->length) <= m->opt.tol;
}

/* LDL^T of K, Y = K^-1 J^T, S = J Y; *neg: the reduced Hessian's negative eigenvalues */
static int mk_factor(void *ctx, int *neg) {
  arc_ctx *a = ctx;
  mf_mek *m = a->m;
  int nv = a->nv, nc = a->nc;
  int k = mf_band_ldlt(&m->H, 0.0, &m->F);
  if (k < 0) return 1;
  if (nc == 0) { *neg = k; return 0; }
  for (int i = 0; i < nc; ++i) {
    double *Yi = a->Y + (size_t)i * nv;
    memcpy(Yi, a->J + (size_t)i * nv, (size_t)nv * sizeof *Yi);
    mf_band_ldlt_solve(&m->F, Yi);
  }
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j < nc; ++j) {
      double s = 0.0;
      for (int q = 0; q < nv; ++q) s += a->J[(size_t)i * nv + q] * a->Y[(size_t)j * nv + q];
      a->S[i * nc + j] = s;
    }
  double Sc[MF_MAX_CON * MF_MAX_CON], ev[MF_MAX_CON];
  memcpy(Sc, a->S, sizeof Sc);
  mf_sym_eigen(nc, Sc, ev);
  int pos = 0;
  for (int i = 0; i < nc; ++i) {
    if (ev[i] == 0.0 || !isfinite(ev[i])) return 1;
    pos += ev[i] > 0;
  }
  *neg = k + pos - nc;
  return 0;
}

/* b = (r1, r2) := T^-1 b */
static int mk_solve(void *ctx, double *b) {
  arc_ctx *a = ctx;
  int nv = a->nv, nc = a->nc;
  mf_band_ldlt_solve(&a->m->F, b);                       /* z = K^-1 r1 */
  if (nc == 0) return 0;
  double l[MF_MAX_CON], Sc[MF_MAX_CON * MF_MAX_CON];
  for (int j = 0; j < nc; ++j) {
    double s = 0.0;
    for (int q = 0; q < nv; ++q) s += a->J[(size_t)j * nv + q] * b[q];
    l[j] = s - b[nv + j];                                /* S l = J z - r2 */
  }
  memcpy(Sc, a->S, sizeof Sc);
  MF_CHECK(mf_dense_solve(nc, Sc, l) == 0, MF_ERR_SOLVER, "strip arc-length: the end constraints are dependent");
  for (int q = 0; q < nv; ++q)
    for (int j = 0; j < nc; ++j) b[q] -= a->Y[(size_t)j * nv + q] * l[j];
  for (int j = 0; j < nc; ++j) b[nv + j] = l[j];
  return 0;
}

static int mk_dgdB(void *ctx, const double *z, double B, double *gB) {
  arc_ctx *a = ctx;
  mf_mek_eval_energy(a->m, B + 1.0, z, MF_PART_MAGNETIC, NULL, a->gp, NULL);
  mf_mek_eval_energy(a->m, B - 1.0, z, MF_PART_MAGNETIC, NULL, a->gm, NULL);
  for (int i = 0; i < a->nv; ++i) gB[i] = 0.5 * (a->gp[i] - a->gm[i]);
  for (int j = 0; j < a->nc; ++j) gB[a->nv + j] = 0.0;
  return 0;
}

/* the field continuation's smallest eigenvalue (bisection on the inertia); then the tangent at
 * (z, B) is factored again for the driver */
static double mk_min_eig(void *ctx, const double *z, double B, int neg) {
  arc_ctx *a = ctx;
  double me = NAN, E;
  int nn, k;
  (void)neg;
  if (!a->m->opt.min_eig) return NAN;
  mf_mek_stability(a->m, B, z, z + a->nv, &nn, &me);
  mk_eval(ctx, z, B, a->zs, &E);
  if (mk_factor(ctx, &k) != 0) return NAN;
  return me;
}

/* at most 0.5 rad on any variable per corrector iteration */
static double mk_cap(void *ctx, const double *du) {
  const arc_ctx *a = ctx;
  double dmax = 0.0;
  for (int i = 0; i < a->nv; ++i) dmax = fmax(dmax, fabs(du[i]));
  return dmax > 0.5 ? 0.5 / dmax : 1.0;
}

static int mk_step_ok(void *ctx, const double *x0, const double *aux0, const double *x1) {
  const arc_ctx *a = ctx;
  double dmax = 0.0;
  (void)aux0;
  for (int i = 0; i < a->nv; ++i) dmax = fmax(dmax, fabs(x1[i] - x0[i]));
  return !(dmax > a->m->opt.max_step_rad);
}

/* the columns of a row, as the field sweep writes them (mf_mek_row_columns) */
static int mk_row(void *ctx, mf_result *r, int row, const double *z, const double *aux, double min_eig) {
  const arc_ctx *a = ctx;
  (void)aux;
  mf_mek_row_columns(a->m, r, row, z, z + a->nv, a->target);
  r->min_eig[row] = min_eig;
  return 0;
}

static void strip_problem(arc_ctx *a, mf_cont_problem *pb) {
  const mf_mek *m = a->m;
  memset(pb, 0, sizeof *pb);
  pb->name = "strip";
  pb->n = pb->nx = a->nv + a->nc;
  pb->ctx = a;
  pb->axpy = mk_axpy;
  pb->diff = mk_diff;
  pb->sdot = mk_sdot;
  pb->eval = mk_eval;
  pb->small = mk_small;
  pb->factor = mk_factor;
  pb->solve = mk_solve;
  pb->dgdB = mk_dgdB;
  pb->min_eig = mk_min_eig;
  pb->cap = mk_cap;
  pb->step_ok = mk_step_ok;
  pb->row = mk_row;
  pb->n_creases = m->n_creases;
  pb->n_state = a->nv;
  pb->has_force = m->has_force;
  pb->force_component = m->force_comp;
  pb->arc_step = m->opt.arc_step;
  pb->max_steps = m->opt.arc_max_steps;
  pb->max_cutbacks = m->opt.max_cutbacks;
  pb->max_iter = m->opt.max_iter;
}

/* the path's first point: the rest state at B = 0 (or at B0 = 0) by the field continuation */
static int rest_state(mf_mek *m, const double *Bs, mf_result **r0) {
  double Bzero = 0.0;
  m->opt.arc_length = 0;
  int err = mf_mek_solve(m, Bs[0] == 0.0 ? Bs : &Bzero, 1, NULL, NULL, r0);
  m->opt.arc_length = 1;
  return err;
}

int mf_mek_arc_solve(mf_mek *m, const double *Bs, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  int err = 0;
  mf_result *r0 = NULL;
  arc_ctx a;
  mf_cont_problem pb;
  double *pool = NULL;
  memset(&a, 0, sizeof a);
  MF_CHECK(m && Bs && n > 0 && out, MF_ERR_USAGE, "arc-length continuation: no fields");
  *out = NULL;
  MF_CALL(mf_cont_check_sweep(Bs, n));
  double B0 = Bs[0], B1 = Bs[n - 1];
  err = rest_state(m, Bs, &r0);
  if (err) { if (B0 == 0.0) *out = r0; else mf_result_destroy(&r0); return err; }
  a.m = m;
  a.nv = m->n_var;
  a.nc = m->n_con;
  a.su2 = fmax(1.0, (double)a.nv);
  memcpy(a.target, m->con_target, sizeof a.target);
  size_t nv = (size_t)a.nv, nz = nv + (size_t)a.nc;
  MF_MALLOC_GOTO(pool, 3 * nv + 2 * (size_t)MF_MAX_CON * nv + 2 * nz, double);
  a.g = pool;
  a.gp = a.g + nv;
  a.gm = a.gp + nv;
  a.J = a.gm + nv;
  a.Y = a.J + (size_t)MF_MAX_CON * nv;
  a.zs = a.Y + (size_t)MF_MAX_CON * nv;
  double *z0 = a.zs + nz;
  memcpy(z0, r0->state, nv * sizeof *z0);
  for (int j = 0; j < a.nc; ++j) z0[a.nv + j] = r0->multiplier[j];
  strip_problem(&a, &pb);
  int ev0 = r0->event[0];
  mf_cont_start s = {z0, NULL, 0.0, r0->iterations[0],
                     ev0 == MF_EVENT_SNAP || ev0 == MF_EVENT_BIFURCATION ? ev0 : MF_EVENT_NONE};
  err = mf_cont_solve(&pb, &s, B0, B1, progress, ctx, out);
done:
  mf_result_destroy(&r0);
  mf_free(pool);
  return err;
}
