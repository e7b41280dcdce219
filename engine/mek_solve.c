/* MEK equilibria: Newton with a line search for one state, continuation along a sweep,
 * stability from the inertia of the (reduced) Hessian.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mek_internal.h"
#include "cont_step.h"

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

typedef struct {
  double *x, *lam;   /* current state */
  double *xs;        /* scratch state */
  double *xb;        /* best state found off a saddle */
  int iters;         /* Newton iterations spent */
  int event;         /* MF_EVENT_* seen */
  double last_resid;
} cstate;

/* Set the load factor t in [0, 1] of gravity and prescribed displacement. */
static void set_load(mf_mek *m, double t, const double *target_full, double g_full) {
  for (int j = 0; j < m->n_con; ++j) {
    double rest = m->con_comp[j] == 0 ? m->length : 0.0;
    m->con_target[j] = rest + t * (target_full[j] - rest);
  }
  m->g = t * g_full;
}

/* Continue the state from parameter value `from` to `to` (field in T when load == NULL,
 * else the load factor at B = Bfix) with adaptive sub-steps. */
static int continue_to(mf_mek *m, cstate *s, int is_load, double from, double to, double Bfix,
                       const double *target_full, double g_full, double hmin) {
  int n = m->n_var, nc = m->n_con;
  double pos = from, h = to - from, lam_s[MF_MAX_CON];
  double max_step = m->opt.max_step_rad;
  for (long trial = 0; pos != to; ++trial) {
    if (trial == MF_CONT_MAX_TRIALS)
      MF_FAIL(MF_ERR_SOLVER, "continuation from %s = %.6g to %.6g%s stopped at %.6g after %d trial steps",
              is_load ? "load factor" : "B", is_load ? from : from * 1e3, is_load ? to : to * 1e3, is_load ? "" : " mT",
              is_load ? pos : pos * 1e3, MF_CONT_MAX_TRIALS);
    double step = h;
    double next = mf_cont_next(pos, to, from, &step);
    memcpy(s->xs, s->x, (size_t)n * sizeof(double));
    memcpy(lam_s, s->lam, (size_t)nc * sizeof(double));
    if (is_load) set_load(m, next, target_full, g_full);
    double B = is_load ? Bfix : next;
    int it = 0;
    double res = 0.0;
    int rc = newton(m, B, s->xs, lam_s, &it, &res);
    s->iters += it;
    s->last_resid = res;
    double jump = max_diff(n, s->xs, s->x);
    int tiny = fabs(step) <= hmin;
    if (rc == 0 && (jump <= max_step || tiny)) {
      if (jump > max_step) s->event = MF_EVENT_SNAP;
      memcpy(s->x, s->xs, (size_t)n * sizeof(double));
      memcpy(s->lam, lam_s, (size_t)nc * sizeof(double));
      pos = next;
      h = 2.0 * step;
      if (fabs(h) > fabs(to - from)) h = to - from;
      continue;
    }
    if (tiny) {
      if (is_load) set_load(m, pos, target_full, g_full);
      MF_FAIL(MF_ERR_SOLVER, "no equilibrium found past %s = %.6g%s (Newton %s, scaled residual %.2e)",
              is_load ? "load factor" : "B", is_load ? pos : pos * 1e3, is_load ? "" : " mT",
              rc ? "diverged" : "converged but jumped", res);
    }
    h = 0.5 * step;
  }
  return 0;
}

/* If the state is unstable and unconstrained, step off along the lowest mode and minimise. */
static void leave_saddle(mf_mek *m, cstate *s, double B) {
  int n = m->n_var, nneg;
  double me;
  stability(m, B, s->x, s->lam, &nneg, &me);
  if (nneg == 0) return;
  s->event = MF_EVENT_UNSTABLE;
  if (m->n_con > 0) return;
  double kscale = m->k_max * m->E / m->E0;
  nwork w;
  double c[MF_MAX_CON];
  work_views(m, &w);
  assemble(m, &w, B, s->x, s->lam, c);
  double *v = w.gt;
  lowest_mode(m, me * kscale - 1e-6 * kscale, v);
  double best_E = INFINITY;
  for (int sign = 1; sign >= -1; sign -= 2) {
    double lam[MF_MAX_CON] = {0}, res;
    int it;
    for (int i = 0; i < n; ++i) s->xs[i] = s->x[i] + sign * 1e-2 * v[i];
    if (newton(m, B, s->xs, lam, &it, &res) != 0) continue;
    s->iters += it;
    int nn;
    double me2, E;
    stability(m, B, s->xs, lam, &nn, &me2);
    mf_mek_eval_energy(m, B, s->xs, MF_PART_ALL, &E, NULL, NULL);
    if (nn == 0 && E < best_E - 1e-14 * fabs(E)) {
      best_E = E;
      memcpy(s->xb, s->xs, (size_t)n * sizeof(double));
    }
  }
  if (isfinite(best_E)) {
    memcpy(s->x, s->xb, (size_t)n * sizeof(double));
    s->event = MF_EVENT_BIFURCATION;
  }
}

static void record_row(mf_mek *m, mf_result *r, int row, double B, const cstate *s, const double *target_full) {
  int n = m->n_var;
  r->B[row] = B;
  for (int k = 0; k < m->n_creases; ++k) {
    const mf_spring *sp = &m->springs[k];
    r->fold[row * m->n_creases + k] = var_of(s->x, sp->b) - var_of(s->x, sp->a);
  }
  double tip[2] = {0, 0};
  mf_mek_tip(m, s->x, tip);
  r->tip[2 * row] = tip[0];
  r->tip[2 * row + 1] = tip[1];
  r->tip_angle[row] = var_of(s->x, m->tip_var);
  r->force[2 * row] = r->force[2 * row + 1] = NAN;
  r->disp[2 * row] = r->disp[2 * row + 1] = NAN;
  r->multiplier[2 * row] = r->multiplier[2 * row + 1] = 0.0;
  for (int j = 0; j < m->n_con; ++j) {
    int cpt = m->con_comp[j];
    r->force[2 * row + cpt] = s->lam[j];            /* force by the structure on the support */
    r->disp[2 * row + cpt] = target_full[j] - (cpt == 0 ? m->length : 0.0);
    r->multiplier[2 * row + j] = s->lam[j];
  }
  mf_mek_eval_energy(m, B, s->x, MF_PART_ALL, &r->energy[row], NULL, NULL);
  stability(m, B, s->x, s->lam, &r->n_negative[row], &r->min_eig[row]);
  r->iterations[row] = s->iters;
  r->event[row] = s->event;
  if (s->event != MF_EVENT_NONE && r->lost_stability_row < 0) r->lost_stability_row = row;
  memcpy(r->state + (size_t)row * n, s->x, (size_t)n * sizeof(double));
  r->n_rows = row + 1;
}

int mf_mek_solve(void *impl, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  mf_mek *m = impl;
  if (m->opt.arc_length) return mf_mek_arc_solve(m, B, n, progress, ctx, out);
  int err = 0, nv = m->n_var;
  mf_result *r = NULL;
  cstate s = {NULL, NULL, NULL, NULL, 0, 0, 0.0};
  double lam[MF_MAX_CON] = {0}, target_full[MF_MAX_CON];
  double g_full = m->g;
  MF_CHECK(out != NULL && (n == 0 || B != NULL) && n >= 0, MF_ERR_USAGE, "mf_model_solve: bad arguments");
  *out = NULL;
  for (int i = 0; i < n; ++i) MF_CHECK(isfinite(B[i]), MF_ERR_INPUT, "field value %d is not finite", i + 1);
  memcpy(target_full, m->con_target, sizeof target_full);
  MF_CALL_GOTO(mf_result_create(n, m->n_creases, m->n_var, m->has_force, m->force_comp, &r));
  MF_MALLOC_GOTO(s.x, nv, double);
  MF_MALLOC_GOTO(s.xs, nv, double);
  MF_MALLOC_GOTO(s.xb, nv, double);
  s.lam = lam;
  double bscale = 0.0;
  for (int i = 0; i < n; ++i) bscale = fmax(bscale, fabs(B[i]));
  double hminB = fmax(bscale, 1e-3) * ldexp(1.0, -m->opt.max_cutbacks);
  int need_ramp = g_full > 0;
  for (int j = 0; j < m->n_con; ++j)
    if (target_full[j] != (m->con_comp[j] == 0 ? m->length : 0.0)) need_ramp = 1;
  double Bcur = 0.0;
  if (need_ramp) {
    set_load(m, 0.0, target_full, g_full);
    err = continue_to(m, &s, 1, 0.0, 1.0, 0.0, target_full, g_full, ldexp(1.0, -m->opt.max_cutbacks));
    if (err) goto done;
  }
  set_load(m, 1.0, target_full, g_full);
  for (int row = 0; row < n; ++row) {
    s.iters = 0;
    s.event = MF_EVENT_NONE;
    err = continue_to(m, &s, 0, Bcur, B[row], 0.0, target_full, g_full, hminB);
    if (err) goto done;
    Bcur = B[row];
    leave_saddle(m, &s, Bcur);
    record_row(m, r, row, Bcur, &s, target_full);
    if (progress && progress(ctx, row + 1, n))
      MF_FAIL_GOTO(MF_ERR_SOLVER, "stopped by the caller after %d of %d fields", row + 1, n);
  }
done:
  set_load(m, 1.0, target_full, g_full);
  mf_free(s.x);
  mf_free(s.xs);
  mf_free(s.xb);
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
