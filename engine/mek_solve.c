/* MEK equilibria: Newton with a line search for one state, continuation along a sweep,
 * stability from the inertia of the (reduced) Hessian.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mek_internal.h"
#include "continuation.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct {
  double *g, *dx, *xt, *z, *gt, *J, *Y, *Jt;  /* workspace views */
} nwork;

static void work_views(mf_mek *m, nwork *w) {
  int n = m->n_var;
  double *p = m->work;
  w->g = p; p += n;
  w->dx = p; p += n;
  w->xt = p; p += n;
  w->z = p; p += n;
  w->gt = p; p += n;
  w->J = p; p += (size_t)MF_MAX_CON * n;
  w->Y = p; p += (size_t)MF_MAX_CON * n;
  w->Jt = p;
}

/* Scale of generalized forces at field B: what a residual is small against. */
static double force_scale(const mf_mek *m, double B) {
  double s = m->k_max * m->E / m->E0, mm = 0.0, mass = 0.0;
  for (int i = 0; i < m->n_magnets; ++i) mm += hypot(m->magnets[i].m_ref[0], m->magnets[i].m_ref[1]);
  for (int q = 0; q < m->n_points; ++q) mass += m->points[q].mass;
  s += fabs(B) * m->M * mm + m->g * mass * m->length;
  return s > 0 ? s : 1.0;
}

/* Factor H + shift I and solve the KKT system for the Newton step.
 * Returns the number of negative eigenvalues of the (reduced) shifted Hessian, -1 on breakdown. */
static int kkt_factor_solve(mf_mek *m, nwork *w, double shift, const double *c, double *dx, double *newlam) {
  int n = m->n_var, nc = m->n_con;
  int neg = mf_band_ldlt(&m->H, shift, &m->F);
  if (neg < 0) return -1;
  memcpy(w->z, w->g, (size_t)n * sizeof(double));
  mf_band_ldlt_solve(&m->F, w->z);                             /* z = H^-1 g */
  if (nc == 0) {
    for (int i = 0; i < n; ++i) dx[i] = -w->z[i];
    return neg;
  }
  double S[MF_MAX_CON * MF_MAX_CON] = {0}, rhs[MF_MAX_CON] = {0}, Sc[MF_MAX_CON * MF_MAX_CON], ev[MF_MAX_CON];
  for (int i = 0; i < nc; ++i) {
    double *Yi = w->Y + (size_t)i * n;
    memcpy(Yi, w->J + (size_t)i * n, (size_t)n * sizeof(double));
    mf_band_ldlt_solve(&m->F, Yi);                             /* Y_i = H^-1 J_i^T */
  }
  for (int i = 0; i < nc; ++i) {
    const double *Ji = w->J + (size_t)i * n;
    double jz = 0.0;
    for (int k = 0; k < n; ++k) jz += Ji[k] * w->z[k];
    rhs[i] = c[i] - jz;                                        /* S lam = c - J H^-1 g */
    for (int j = 0; j < nc; ++j) {
      double s = 0.0;
      const double *Yj = w->Y + (size_t)j * n;
      for (int k = 0; k < n; ++k) s += Ji[k] * Yj[k];
      S[i * nc + j] = s;
    }
  }
  memcpy(Sc, S, sizeof S);
  mf_sym_eigen(nc, Sc, ev);
  int pos = 0;
  for (int i = 0; i < nc; ++i) pos += ev[i] > 0;
  memcpy(Sc, S, sizeof S);
  if (mf_dense_solve(nc, Sc, rhs) != 0) return -1;
  for (int i = 0; i < n; ++i) {
    double s = w->z[i];
    for (int j = 0; j < nc; ++j) s += rhs[j] * w->Y[(size_t)j * n + i];
    dx[i] = -s;                                                /* dx = -H^-1 (g + J^T lam) */
  }
  for (int j = 0; j < nc; ++j) newlam[j] = rhs[j];
  return neg + pos - nc;                                       /* inertia of the reduced Hessian */
}

/* Assemble g = grad Pi, H = Hess Pi + sum lam Hess c, c, J at x. Returns the energy. */
static double assemble(mf_mek *m, nwork *w, double B, const double *x, const double *lam, double *c) {
  double E = 0.0;
  mf_band_zero(&m->H);
  mf_mek_eval_energy(m, B, x, MF_PART_ALL, &E, w->g, &m->H);
  if (m->n_con) mf_mek_eval_constraints(m, x, lam, c, w->J, &m->H);
  return E;
}

/* KKT residual (scaled): max of |grad Pi + J^T lam| / fscale and |c| / length */
static double residual(const mf_mek *m, const double *g, const double *J, const double *lam, const double *c,
                       double fscale) {
  int n = m->n_var;
  double r = 0.0;
  for (int i = 0; i < n; ++i) {
    double v = g[i];
    for (int j = 0; j < m->n_con; ++j) v += J[(size_t)j * n + i] * lam[j];
    if (fabs(v) > r) r = fabs(v);
  }
  r /= fscale;
  for (int j = 0; j < m->n_con; ++j)
    if (fabs(c[j]) / m->length > r) r = fabs(c[j]) / m->length;
  return r;
}

/* Newton for the equilibrium at field B from x (updated in place, with lam). */
static int newton(mf_mek *m, double B, double *x, double *lam, int *iters, double *resid) {
  nwork w;
  int n = m->n_var, nc = m->n_con;
  double c[MF_MAX_CON] = {0}, ct[MF_MAX_CON] = {0}, newlam[MF_MAX_CON] = {0}, lt[MF_MAX_CON];
  double fscale = force_scale(m, B), kscale = m->k_max * m->E / m->E0;
  work_views(m, &w);
  *iters = 0;
  for (int it = 0; it <= m->opt.max_iter; ++it) {
    double E = assemble(m, &w, B, x, lam, c);
    double r = residual(m, w.g, w.J, lam, c, fscale);
    *resid = r;
    if (!isfinite(r)) return MF_ERR_SOLVER;
    if (r <= m->opt.tol) { *iters = it; return 0; }
    if (it == m->opt.max_iter) break;
    double shift = 0.0;
    int neg = -1;
    for (int tries = 0; tries < 60; ++tries) {                 /* make the (reduced) Hessian positive */
      neg = kkt_factor_solve(m, &w, shift, c, w.dx, newlam);
      if (neg == 0) break;
      shift = shift > 0 ? 4.0 * shift : 1e-10 * kscale;
    }
    if (neg != 0) return MF_ERR_SOLVER;
    double dmax = 0.0;
    for (int i = 0; i < n; ++i) dmax = fmax(dmax, fabs(w.dx[i]));
    double alpha = dmax > 0.5 ? 0.5 / dmax : 1.0;              /* at most 0.5 rad per iteration */
    double slope = 0.0;
    for (int i = 0; i < n; ++i) slope += w.g[i] * w.dx[i];
    int accepted = 0;
    for (int ls = 0; ls < 40; ++ls) {
      for (int i = 0; i < n; ++i) w.xt[i] = x[i] + alpha * w.dx[i];
      for (int j = 0; j < nc; ++j) lt[j] = lam[j] + alpha * (newlam[j] - lam[j]);
      if (nc == 0) {
        double Et = 0.0;
        mf_mek_eval_energy(m, B, w.xt, MF_PART_ALL, &Et, NULL, NULL);
        if (Et <= E + 1e-4 * alpha * slope || fabs(Et - E) <= 1e-15 * fabs(E) + 1e-300) accepted = 1;  /* Armijo */
      } else {
        mf_mek_eval_energy(m, B, w.xt, MF_PART_ALL, NULL, w.gt, NULL);
        mf_mek_eval_constraints(m, w.xt, NULL, ct, w.Jt, NULL);
        double rt = residual(m, w.gt, w.Jt, lt, ct, fscale);
        if (rt <= (1.0 - 1e-4 * alpha) * r || rt <= m->opt.tol) accepted = 1;
      }
      if (accepted) break;
      alpha *= 0.5;
    }
    if (!accepted) return MF_ERR_SOLVER;
    memcpy(x, w.xt, (size_t)n * sizeof *x);
    memcpy(lam, lt, (size_t)nc * sizeof *lam);
  }
  *iters = m->opt.max_iter;
  return MF_ERR_SOLVER;
}

/* Number of eigenvalues of the (reduced) Hessian below sigma, at the assembled H. */
static int count_below(mf_mek *m, nwork *w, double sigma) {
  double c[MF_MAX_CON] = {0}, nl[MF_MAX_CON];
  int neg = kkt_factor_solve(m, w, -sigma, c, w->dx, nl);
  if (neg < 0) neg = kkt_factor_solve(m, w, -sigma * (1 + 1e-12) - 1e-300, c, w->dx, nl);
  return neg;
}

/* Stability at a converged state: negative count and the smallest eigenvalue (bisection). */
static void stability(mf_mek *m, double B, const double *x, const double *lam, int *n_neg, double *min_eig) {
  nwork w;
  double c[MF_MAX_CON];
  work_views(m, &w);
  assemble(m, &w, B, x, lam, c);
  *n_neg = count_below(m, &w, 0.0);
  if (!m->opt.min_eig) { *min_eig = NAN; return; }
  double lo, hi;
  mf_band_gershgorin(&m->H, &lo, &hi);
  double tolb = 1e-10 * fmax(fabs(lo), fabs(hi)) + 1e-300;
  lo -= tolb;
  for (int it = 0; it < 200 && hi - lo > tolb; ++it) {
    double mid = 0.5 * (lo + hi);
    int k = count_below(m, &w, mid);
    if (k >= 1) hi = mid; else lo = mid;
  }
  *min_eig = 0.5 * (lo + hi) / (m->k_max * m->E / m->E0);
}

/* Unit eigenvector of the smallest eigenvalue (sigma just below it) by inverse iteration. */
static void lowest_mode(mf_mek *m, double sigma, double *v) {
  int n = m->n_var;
  if (mf_band_ldlt(&m->H, -sigma, &m->F) < 0) { for (int i = 0; i < n; ++i) v[i] = 1.0; return; }
  for (int i = 0; i < n; ++i) v[i] = 1.0 + 0.01 * (double)i / n;
  for (int it = 0; it < 30; ++it) {
    mf_band_ldlt_solve(&m->F, v);
    double nv = 0.0;
    for (int i = 0; i < n; ++i) nv = fmax(nv, fabs(v[i]));
    if (!(nv > 0) || !isfinite(nv)) break;
    for (int i = 0; i < n; ++i) v[i] /= nv;
  }
}

static double max_diff(int n, const double *a, const double *b) {
  double d = 0.0;
  for (int i = 0; i < n; ++i) d = fmax(d, fabs(a[i] - b[i]));
  return d;
}

/* The sweep's context: the model, the loads at full scale and scratch states. A sweep state is
 * the n_var unknowns followed by the n_con multipliers of the end constraints. */
typedef struct {
  mf_mek *m;
  double target_full[MF_MAX_CON];  /* the constraint targets at load factor 1 */
  double g_full;                   /* m/s^2: gravity at load factor 1 */
  double *xs, *xb;                 /* [n_var] scratch states of leave_saddle */
} msweep;

/* Set the load factor t in [0, 1] of gravity and prescribed displacement. */
static void set_load(void *ctx, double t) {
  msweep *c = ctx;
  mf_mek *m = c->m;
  for (int j = 0; j < m->n_con; ++j) {
    double rest = m->con_comp[j] == 0 ? m->length : 0.0;
    m->con_target[j] = rest + t * (c->target_full[j] - rest);
  }
  m->g = t * c->g_full;
}

static int sweep_equilibrate(void *ctx, double B, double *x, int *iters, double *res, char *why, size_t nwhy) {
  msweep *c = ctx;
  if (newton(c->m, B, x, x + c->m->n_var, iters, res) == 0) return 0;
  snprintf(why, nwhy, "Newton did not converge");
  return MF_NOT_CONVERGED;
}

/* A converged step may turn no variable by more than max_step_rad; at the smallest step a
 * larger turn is the strip snapping to another branch. */
static int sweep_judge(void *ctx, const double *x0, const double *x1, int tiny, char *why, size_t nwhy) {
  msweep *c = ctx;
  double jump = max_diff(c->m->n_var, x1, x0);
  if (jump <= c->m->opt.max_step_rad) return MF_STEP_ACCEPT;
  if (tiny) return MF_STEP_SNAP;
  snprintf(why, nwhy, "a variable turned by %.3g rad in one step", jump);
  return MF_STEP_REJECT;
}

/* If the state is unstable and unconstrained, step off along the lowest mode and minimise. */
static void leave_saddle(msweep *c, double *x, const double *lam, double B, int *iters, int *event) {
  mf_mek *m = c->m;
  int n = m->n_var, nneg;
  double me;
  stability(m, B, x, lam, &nneg, &me);
  if (nneg == 0) return;
  *event = MF_EVENT_UNSTABLE;
  if (m->n_con > 0) return;
  double kscale = m->k_max * m->E / m->E0;
  nwork w;
  double cc[MF_MAX_CON];
  work_views(m, &w);
  assemble(m, &w, B, x, lam, cc);
  double *v = w.gt;
  lowest_mode(m, me * kscale - 1e-6 * kscale, v);
  double best_E = INFINITY;
  for (int sign = 1; sign >= -1; sign -= 2) {
    double l2[MF_MAX_CON] = {0}, res;
    int it;
    for (int i = 0; i < n; ++i) c->xs[i] = x[i] + sign * 1e-2 * v[i];
    if (newton(m, B, c->xs, l2, &it, &res) != 0) continue;
    *iters += it;
    int nn;
    double me2, E;
    stability(m, B, c->xs, l2, &nn, &me2);
    mf_mek_eval_energy(m, B, c->xs, MF_PART_ALL, &E, NULL, NULL);
    if (nn == 0 && E < best_E - 1e-14 * fabs(E)) {
      best_E = E;
      memcpy(c->xb, c->xs, (size_t)n * sizeof(double));
    }
  }
  if (isfinite(best_E)) {
    memcpy(x, c->xb, (size_t)n * sizeof(double));
    *event = MF_EVENT_BIFURCATION;
  }
}

/* The columns of row `row` of r for the state x [n_var] with multipliers lam [n_con] and the end
 * targets at full load: folds, tip, support forces and displacements, multipliers, the state
 * (field continuation and arc-length alike). */
void mf_mek_row_columns(const mf_mek *m, mf_result *r, int row, const double *x, const double *lam, const double *target) {
  int n = m->n_var;
  for (int k = 0; k < m->n_creases; ++k)
    r->fold[row * m->n_creases + k] = var_of(x, m->springs[k].b) - var_of(x, m->springs[k].a);
  double tip[2] = {0, 0};
  mf_mek_tip(m, x, tip);
  r->tip[2 * row] = tip[0];
  r->tip[2 * row + 1] = tip[1];
  r->tip_angle[row] = var_of(x, m->tip_var);
  r->force[2 * row] = r->force[2 * row + 1] = NAN;
  r->disp[2 * row] = r->disp[2 * row + 1] = NAN;
  r->multiplier[2 * row] = r->multiplier[2 * row + 1] = 0.0;
  for (int j = 0; j < m->n_con; ++j) {
    int cpt = m->con_comp[j];
    r->force[2 * row + cpt] = lam[j];               /* force by the structure on the support */
    r->disp[2 * row + cpt] = target[j] - (cpt == 0 ? m->length : 0.0);
    r->multiplier[2 * row + j] = lam[j];
  }
  memcpy(r->state + (size_t)row * n, x, (size_t)n * sizeof(double));
}

/* The row at field B: off a saddle first, then folds, tip, support forces, energy, stability. */
static int sweep_row(void *ctx, mf_result *r, int row, double B, double *x, int iters, int event) {
  msweep *c = ctx;
  mf_mek *m = c->m;
  const double *lam = x + m->n_var;
  leave_saddle(c, x, lam, B, &iters, &event);
  r->B[row] = B;
  mf_mek_row_columns(m, r, row, x, lam, c->target_full);
  mf_mek_eval_energy(m, B, x, MF_PART_ALL, &r->energy[row], NULL, NULL);
  stability(m, B, x, lam, &r->n_negative[row], &r->min_eig[row]);
  r->iterations[row] = iters;
  r->event[row] = event;
  if (event != MF_EVENT_NONE && r->lost_stability_row < 0) r->lost_stability_row = row;
  r->n_rows = row + 1;
  return 0;
}

/* The MEK's sweep policy: Newton from the last state (no predictor: the line-searched Newton
 * minimises the energy and finds the branch the strip is on from there), a row's first step the
 * whole way to its field, steps doubling after each accepted one. */
static void sweep_problem(msweep *c, const double *B, int n, mf_sweep_problem *pb) {
  mf_mek *m = c->m;
  memset(pb, 0, sizeof *pb);
  pb->name = "strip";
  pb->nx = m->n_var + m->n_con;
  pb->ctx = c;
  pb->set_load = set_load;
  pb->ramp = c->g_full > 0;
  for (int j = 0; j < m->n_con; ++j)
    if (c->target_full[j] != (m->con_comp[j] == 0 ? m->length : 0.0)) pb->ramp = 1;
  pb->equilibrate = sweep_equilibrate;
  pb->judge = sweep_judge;
  pb->row = sweep_row;
  pb->grow_after_cut = 1;
  double bscale = 0.0;
  for (int i = 0; i < n; ++i) bscale = fmax(bscale, fabs(B[i]));
  pb->hmin_field = fmax(bscale, 1e-3) * ldexp(1.0, -m->opt.max_cutbacks);
  pb->hmin_load = ldexp(1.0, -m->opt.max_cutbacks);
}

int mf_mek_solve(void *impl, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  mf_mek *m = impl;
  if (m->opt.arc_length) return mf_mek_arc_solve(m, B, n, progress, ctx, out);
  int err = 0;
  mf_result *r = NULL;
  msweep c;
  mf_sweep_problem pb;
  double *x = NULL;
  memset(&c, 0, sizeof c);
  MF_CHECK(out != NULL && (n == 0 || B != NULL) && n >= 0, MF_ERR_USAGE, "mf_model_solve: bad arguments");
  *out = NULL;
  c.m = m;
  memcpy(c.target_full, m->con_target, sizeof c.target_full);
  c.g_full = m->g;
  MF_CALL_GOTO(mf_result_create(n, m->n_creases, m->n_var, m->has_force, m->force_comp, &r));
  MF_MALLOC_GOTO(x, m->n_var + m->n_con, double);   /* the rest state, multipliers 0 */
  MF_MALLOC_GOTO(c.xs, m->n_var, double);
  MF_MALLOC_GOTO(c.xb, m->n_var, double);
  sweep_problem(&c, B, n, &pb);
  err = mf_cont_sweep(&pb, x, B, n, progress, ctx, r, NULL);
done:
  mf_free(x);
  mf_free(c.xs);
  mf_free(c.xb);
  *out = r;   /* also on failure: the converged rows */
  return err;
}

/* the pieces the arc-length continuation (mek_arc.c) shares */
double mf_mek_force_scale(const mf_mek *m, double B) { return force_scale(m, B); }
void mf_mek_stability(mf_mek *m, double B, const double *x, const double *lam, int *n_neg, double *min_eig) {
  stability(m, B, x, lam, n_neg, min_eig);
}

/* ---------------------------------------------------------------- sensitivities */

int mf_mek_multipliers(mf_mek *m, double B, const double *x, double *lam) {
  int n = m->n_var, nc = m->n_con;
  nwork w;
  work_views(m, &w);
  double c[MF_MAX_CON], A[MF_MAX_CON * MF_MAX_CON] = {0}, rhs[MF_MAX_CON] = {0};
  for (int j = 0; j < nc; ++j) lam[j] = 0.0;
  if (nc == 0) return 0;
  mf_mek_eval_energy(m, B, x, MF_PART_ALL, NULL, w.g, NULL);
  mf_mek_eval_constraints(m, x, NULL, c, w.J, NULL);
  for (int i = 0; i < nc; ++i) {                               /* (J J^T) lam = -J g: least squares */
    const double *Ji = w.J + (size_t)i * n;
    for (int k = 0; k < n; ++k) rhs[i] -= Ji[k] * w.g[k];
    for (int j = 0; j < nc; ++j) {
      const double *Jj = w.J + (size_t)j * n;
      for (int k = 0; k < n; ++k) A[i * nc + j] += Ji[k] * Jj[k];
    }
  }
  MF_CHECK(mf_dense_solve(nc, A, rhs) == 0, MF_ERR_SOLVER, "the end constraints are dependent at this state");
  for (int j = 0; j < nc; ++j) lam[j] = rhs[j];
  return 0;
}

int mf_mek_sens_factor(mf_mek *m, double B, const double *x, const double *lam, double *S) {
  int n = m->n_var, nc = m->n_con;
  nwork w;
  work_views(m, &w);
  double c[MF_MAX_CON];
  mf_band_zero(&m->H);
  mf_mek_eval_energy(m, B, x, MF_PART_ALL, NULL, w.g, &m->H);
  if (nc) mf_mek_eval_constraints(m, x, lam, c, w.J, &m->H);   /* K = Hess Pi + sum lam Hess c */
  MF_CHECK(mf_band_ldlt(&m->H, 0.0, &m->F) >= 0, MF_ERR_SOLVER,
           "singular Hessian at B = %g mT (a fold point): no sensitivity", B * 1e3);
  for (int i = 0; i < nc; ++i) {
    double *Yi = w.Y + (size_t)i * n;
    memcpy(Yi, w.J + (size_t)i * n, (size_t)n * sizeof(double));
    mf_band_ldlt_solve(&m->F, Yi);                             /* Y_i = K^-1 J_i^T */
  }
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j < nc; ++j) {
      double s = 0.0;
      for (int k = 0; k < n; ++k) s += w.J[(size_t)i * n + k] * w.Y[(size_t)j * n + k];
      S[i * nc + j] = s;                                       /* S = J K^-1 J^T */
    }
  return 0;
}

int mf_mek_sens_solve(mf_mek *m, const double *S, double *d, const double *dc) {
  int n = m->n_var, nc = m->n_con;
  nwork w;
  work_views(m, &w);
  mf_band_ldlt_solve(&m->F, d);                                /* z = K^-1 b */
  if (nc == 0) {
    for (int i = 0; i < n; ++i) d[i] = -d[i];                  /* dx = -z */
    return 0;
  }
  double Sc[MF_MAX_CON * MF_MAX_CON], r[MF_MAX_CON];
  for (int i = 0; i < nc; ++i) {
    double jz = 0.0;
    for (int k = 0; k < n; ++k) jz += w.J[(size_t)i * n + k] * d[k];
    r[i] = (dc ? dc[i] : 0.0) - jz;                            /* S dlam = dc - J z */
  }
  memcpy(Sc, S, (size_t)(nc * nc) * sizeof *Sc);
  MF_CHECK(mf_dense_solve(nc, Sc, r) == 0, MF_ERR_SOLVER, "the end constraints are dependent at this state");
  for (int k = 0; k < n; ++k) {
    double s = d[k];
    for (int j = 0; j < nc; ++j) s += w.Y[(size_t)j * n + k] * r[j];
    d[k] = -s;                                                 /* dx = -z - Y dlam */
  }
  return 0;
}
