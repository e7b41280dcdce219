/* The sheet engine's pseudo-arc-length continuation (mf_model_options.arc_length; docs/sheet.md,
 * "Arc-length continuation"): Keller's (1977) pseudo-arclength method, bordered solves on the
 * sparse LDL^T of the Hessian.
 *
 * The path z(s) = (u(s), B(s)) of equilibria g(u, B) = 0 (u: the free vertex coordinates, g the
 * gradient of the total potential) is followed from the sweep's first field to its last by
 *   predictor  z_p = z_0 + ds t_0, t the unit tangent: H t_u + g_B t_B = 0, <t, t> = 1, oriented
 *              along the last secant (the first one towards the end field);
 *   corrector  Newton on g(u, B) = 0, <t_0, z - z_p> = 0 (the hyperplane through z_p normal to t_0):
 *                [ H            g_B      ] [du]     [ g ]
 *                [ t_u^T / su^2 t_B / sB^2] [dB] = -[ c ],   c = <t_0, z - z_p>,
 *              by block elimination: H a = -g, H b = g_B (one factorisation, two solves),
 *              dB = -(c + t_u.a / su^2) / (t_B / sB^2 - t_u.b / su^2), du = a - dB b.
 * <z1, z2> = u1.u2 / su^2 + B1 B2 / sB^2 with su = L_ref sqrt(n_free / 3) (an arc unit is the sheet
 * size in RMS vertex displacement) and sB = |B_end - B_start| (or the sweep span in field).
 * g_B = dg/dB is the Zeeman gradient at unit field (the potential is linear in B).
 * The step adapts to the corrector's iterations and to the largest hinge rotation per step
 * (max_step_rad). A limit point is where t_B changes sign; it is located by Illinois regula falsi
 * on t_B(s) and reported as a row of its own (MF_EVENT_LIMIT). A change in the number of negative
 * pivots of D (the inertia of H) without a limit point hints at a bifurcation: it is bracketed by
 * bisection on s to 1e-7 of the step and the first point past it is a row (MF_EVENT_BRANCH).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bh_internal.h"

typedef struct {
  double *x;     /* [N] positions, m */
  double B;      /* T */
  double *tu;    /* [nf] unit tangent, state part (m per arc unit) */
  double tB;     /* unit tangent, field part (T per arc unit) */
  double *rref;  /* [n_hinges] angle-unwrapping references at x */
  int neg;       /* negative pivots of D (-1: H singular) */
  double lam;    /* smallest eigenvalue of H when neg == 0, else NaN */
  double E;      /* total potential, J */
  int iters;     /* corrector iterations spent on this point */
} arc_pt;

typedef struct {
  mf_bh *bh;
  int N, nf, nh;
  double su2, sB2;
  double *gfull, *gf, *gB, *a, *b, *v, *xp;
} arc_ws;

/* g_B [nf]: the free gradient of the Zeeman energy at unit field */
static void field_gradient(arc_ws *w, const double *x) {
  mf_bh *bh = w->bh;
  bh_sink s;
  memset(&s, 0, sizeof s);
  s.g = w->gfull;
  s.zeeman_only = 1;
  memset(w->gfull, 0, (size_t)w->N * sizeof *w->gfull);
  bh_assemble(bh, 1.0, x, NULL, &s);
  for (int i = 0; i < w->N; ++i)
    if (bh->fmap[i] >= 0) w->gB[bh->fmap[i]] = w->gfull[i];
}

/* <(u1, B1), (u2, B2)>, u1 and u2 free-indexed [nf] */
static double sdot_free(const arc_ws *w, const double *u1, double B1, const double *u2, double B2) {
  double s = 0.0;
  for (int i = 0; i < w->nf; ++i) s += u1[i] * u2[i];
  return s / w->su2 + B1 * B2 / w->sB2;
}

/* the free part of x - y into d [nf] */
static void free_diff(const arc_ws *w, const double *x, const double *y, double *d) {
  for (int i = 0; i < w->N; ++i)
    if (w->bh->fmap[i] >= 0) d[w->bh->fmap[i]] = x[i] - y[i];
}

/* Inertia, smallest eigenvalue, energy and the unit tangent at p, oriented so that <t, dir> > 0
 * (dir_u free-indexed [nf]). A singular H leaves the tangent along dir. */
static int point_tangent(arc_ws *w, arc_pt *p, const double *dir_u, double dir_B) {
  mf_bh *bh = w->bh;
  int neg = 0;
  bh_solve_assemble(bh, p->B, p->x, &p->E, w->gfull, w->gf, 1);
  p->lam = NAN;
  if (bh_solve_factor(bh, 0.0, &neg) != 0) {
    double n = sqrt(sdot_free(w, dir_u, dir_B, dir_u, dir_B));
    for (int i = 0; i < w->nf; ++i) p->tu[i] = dir_u[i] / n;
    p->tB = dir_B / n;
    p->neg = -1;
    return 0;
  }
  p->neg = neg;
  if (neg == 0 && bh->opt.min_eig) p->lam = bh_solve_min_eig(bh, w->v);
  field_gradient(w, p->x);
  memcpy(w->b, w->gB, (size_t)w->nf * sizeof *w->b);
  MF_CALL(bh_solve_backsolve(bh, w->b));                 /* H b = g_B: du/dB = -b */
  for (int i = 0; i < w->nf; ++i) p->tu[i] = -w->b[i];
  p->tB = 1.0;
  double n = sqrt(sdot_free(w, p->tu, p->tB, p->tu, p->tB));
  double sg = sdot_free(w, p->tu, p->tB, dir_u, dir_B) < 0.0 ? -1.0 : 1.0;
  for (int i = 0; i < w->nf; ++i) p->tu[i] *= sg / n;
  p->tB *= sg / n;
  return 0;
}

/* Newton on g = 0, <(wu, wB), z - (xp, Bp)> = 0 from p (x, B set, bh->rho_ref tracking x).
 * Returns 0 converged, 1 not, < 0 on an error. */
static int corrector(arc_ws *w, arc_pt *p, const double *wu, double wB, double Bp, int *iters) {
  mf_bh *bh = w->bh;
  int nf = w->nf, N = w->N, max_it = bh->opt.max_iter < 40 ? bh->opt.max_iter : 40;
  double cap = 0.25 * bh->L_min, capB = 0.25 * sqrt(w->sB2);
  *iters = 0;
  for (int it = 0;; ++it) {
    double E;
    bh_solve_assemble(bh, p->B, p->x, &E, w->gfull, w->gf, 1);
    double gmax = 0.0, c = 0.0;
    for (int i = 0; i < nf; ++i) gmax = fmax(gmax, fabs(w->gf[i]));
    for (int i = 0; i < N; ++i)
      if (bh->fmap[i] >= 0) c += wu[bh->fmap[i]] * (p->x[i] - w->xp[i]);
    c = c / w->su2 + wB * (p->B - Bp) / w->sB2;       /* constraint residual */
    if (!isfinite(gmax) || !isfinite(c)) return 1;
    if (gmax <= bh_solve_force_scale(bh, p->B) && fabs(c) <= 1e-12) return 0;
    if (it >= max_it) return 1;
    int neg;
    if (bh_solve_factor(bh, 0.0, &neg) != 0) return 1;
    for (int i = 0; i < nf; ++i) w->a[i] = -w->gf[i];
    MF_CALL(bh_solve_backsolve(bh, w->a));             /* H a = -g */
    field_gradient(w, p->x);
    memcpy(w->b, w->gB, (size_t)nf * sizeof *w->b);
    MF_CALL(bh_solve_backsolve(bh, w->b));             /* H b = g_B */
    double ta = 0.0, tb = 0.0;
    for (int i = 0; i < nf; ++i) { ta += wu[i] * w->a[i]; tb += wu[i] * w->b[i]; }
    double den = wB / w->sB2 - tb / w->su2;
    if (!isfinite(den) || den == 0.0) return 1;
    double dB = -(c + ta / w->su2) / den, dmax = 0.0;
    for (int i = 0; i < nf; ++i) { w->a[i] -= dB * w->b[i]; dmax = fmax(dmax, fabs(w->a[i])); }  /* du */
    double alpha = dmax > cap ? cap / dmax : 1.0;
    if (fabs(alpha * dB) > capB) alpha = capB / fabs(dB);
    for (int i = 0; i < N; ++i)
      if (bh->fmap[i] >= 0) p->x[i] += alpha * w->a[bh->fmap[i]];
    p->B += alpha * dB;
    for (int h = 0; h < bh->n_hinges; ++h) bh->rho_ref[h] = bh_hinge_angle(bh, p->x, h);
    bh->st.newton++;
    (*iters)++;
  }
}

/* One arc step of length ds from p0 into p1 (tangent not computed). 0 done, 1 rejected. */
static int arc_step(arc_ws *w, const arc_pt *p0, double ds, arc_pt *p1) {
  mf_bh *bh = w->bh;
  memcpy(p1->x, p0->x, (size_t)w->N * sizeof *p1->x);
  for (int i = 0; i < w->N; ++i)
    if (bh->fmap[i] >= 0) p1->x[i] += ds * p0->tu[bh->fmap[i]];
  p1->B = p0->B + ds * p0->tB;
  memcpy(w->xp, p1->x, (size_t)w->N * sizeof *w->xp);
  memcpy(bh->rho_ref, p0->rref, (size_t)w->nh * sizeof *bh->rho_ref);
  for (int h = 0; h < bh->n_hinges; ++h) bh->rho_ref[h] = bh_hinge_angle(bh, p1->x, h);
  int it = 0, rc = corrector(w, p1, p0->tu, p0->tB, p1->B, &it);
  p1->iters = it;
  if (rc) return rc;
  double dmax = 0.0;
  for (int h = 0; h < w->nh; ++h) dmax = fmax(dmax, fabs(bh->rho_ref[h] - p0->rref[h]));
  if (dmax > bh->opt.max_step_rad) return 1;
  memcpy(p1->rref, bh->rho_ref, (size_t)w->nh * sizeof *p1->rref);
  return 0;
}

/* the tangent at p1 oriented along the secant from p0 */
static int tangent_from(arc_ws *w, const arc_pt *p0, arc_pt *p1) {
  free_diff(w, p1->x, p0->x, w->xp);  /* xp is free after the corrector */
  return point_tangent(w, p1, w->xp, p1->B - p0->B);
}

static int result_reserve(mf_result *r, int *cap, int need) {
  if (need <= *cap) return 0;
  int nc = *cap;
  while (nc < need) nc *= 2;
  size_t n = (size_t)nc, ncr = (size_t)(r->n_creases > 0 ? r->n_creases : 1), ns = (size_t)r->n_state;
#define GROW(f, cnt)                                                      \
  do {                                                                    \
    void *q_ = mf_realloc(r->f, (cnt) * sizeof *r->f);                    \
    MF_CHECK(q_ != NULL, MF_ERR_MEMORY, "out of memory for %d path rows", nc); \
    r->f = q_;                                                            \
  } while (0)
  GROW(B, n); GROW(fold, n * ncr); GROW(tip, 2 * n); GROW(tip_angle, n); GROW(force, 2 * n);
  GROW(disp, 2 * n); GROW(energy, n); GROW(min_eig, n); GROW(n_negative, n); GROW(iterations, n);
  GROW(state, n * ns); GROW(multiplier, 2 * n); GROW(event, n);
#undef GROW
  *cap = nc;
  return 0;
}

static int append_row(arc_ws *w, mf_result *r, int *cap, const arc_pt *p, int event) {
  mf_bh *bh = w->bh;
  MF_CALL(result_reserve(r, cap, r->n_rows + 1));
  int row = r->n_rows, nc = bh->n_creases;
  r->B[row] = p->B;
  for (int k = 0; k < nc; ++k) r->fold[row * nc + k] = bh->crease_hinge[k] >= 0 ? p->rref[bh->crease_hinge[k]] : 0.0;
  r->tip[2 * row] = r->tip[2 * row + 1] = NAN;
  r->tip_angle[row] = NAN;
  r->force[2 * row] = r->force[2 * row + 1] = NAN;
  r->disp[2 * row] = r->disp[2 * row + 1] = NAN;
  r->multiplier[2 * row] = r->multiplier[2 * row + 1] = 0.0;
  memcpy(r->state + (size_t)row * (size_t)w->N, p->x, (size_t)w->N * sizeof *p->x);
  r->energy[row] = p->E;
  double ks = (bh->E / bh->E0) * bh->kf_max / (bh->L_ref * bh->L_ref);
  r->min_eig[row] = isfinite(p->lam) && ks > 0 ? p->lam / ks : NAN;
  r->n_negative[row] = p->neg < 0 ? 1 : p->neg;
  if (event == MF_EVENT_NONE && p->neg != 0) event = MF_EVENT_UNSTABLE;
  r->event[row] = event;
  r->iterations[row] = p->iters;
  if ((event != MF_EVENT_NONE) && r->lost_stability_row < 0) r->lost_stability_row = row;
  r->n_rows = row + 1;
  return 0;
}

static void pt_copy(const arc_ws *w, arc_pt *d, const arc_pt *s) {
  memcpy(d->x, s->x, (size_t)w->N * sizeof *d->x);
  memcpy(d->tu, s->tu, (size_t)w->nf * sizeof *d->tu);
  memcpy(d->rref, s->rref, (size_t)w->nh * sizeof *d->rref);
  d->B = s->B; d->tB = s->tB; d->neg = s->neg; d->lam = s->lam; d->E = s->E; d->iters = s->iters;
}

static void pt_swap(arc_pt *a, arc_pt *b) {
  arc_pt t = *a;
  *a = *b;
  *b = t;
}

/* The limit point between p0 (s = 0) and p1 (s = ds) where t_B changes sign, into q, by Illinois
 * regula falsi on t_B(s) along steps from p0 (tmp: workspace). q: the evaluated point with the
 * smallest |t_B| (p0 or p1 if no step between converged). */
static int locate_limit(arc_ws *w, const arc_pt *p0, const arc_pt *p1, double ds, arc_pt *q, arc_pt *tmp) {
  double sl = 0.0, sh = ds, fl = p0->tB, fh = p1->tB, sB = sqrt(w->sB2), best = INFINITY;
  int side = 0;
  pt_copy(w, q, fabs(p0->tB) < fabs(p1->tB) ? p0 : p1);
  for (int it = 0; it < 60; ++it) {
    double s = (sl * fh - sh * fl) / (fh - fl);
    if (!(s > sl && s < sh)) s = 0.5 * (sl + sh);
    int rc = arc_step(w, p0, s, tmp);
    if (rc < 0) return rc;
    if (rc) break;
    MF_CALL(tangent_from(w, p0, tmp));
    double f = tmp->tB;
    if (fabs(f) < best) { best = fabs(f); pt_copy(w, q, tmp); }
    if (fabs(f) / sB <= 1e-10 || (sh - sl) <= 1e-12 * ds) break;
    if ((f > 0) == (fl > 0)) {
      sl = s; fl = f;
      if (side == -1) fh *= 0.5;
      side = -1;
    } else {
      sh = s; fh = f;
      if (side == 1) fl *= 0.5;
      side = 1;
    }
  }
  return 0;
}

/* A change of inertia between p0 (s = 0) and p1 (s = ds) without a limit point: bisection on s for
 * the first point past it (negative pivots differ from p0's), into q (p1 if no step between
 * converged); tmp: workspace. */
static int locate_branch(arc_ws *w, const arc_pt *p0, const arc_pt *p1, double ds, arc_pt *q, arc_pt *tmp) {
  double sl = 0.0, sh = ds;
  pt_copy(w, q, p1);
  while (sh - sl > 1e-7 * ds) {
    double s = 0.5 * (sl + sh);
    int rc = arc_step(w, p0, s, tmp);
    if (rc < 0) return rc;
    if (rc) break;
    MF_CALL(tangent_from(w, p0, tmp));
    if (tmp->neg == p0->neg) sl = s;
    else { sh = s; pt_copy(w, q, tmp); }
  }
  return 0;
}

/* Trace the path from P[0] (a converged point: x, B, rref) to the field B1, appending the points
 * to r (from P[0] on) when r is not NULL; without r the landed end point is left in P[0]. *steps
 * counts the arc steps (up to max_steps). P[1..4] are workspace points. */
static int trace(arc_ws *w, arc_pt *P, double B1, mf_result *r, int *cap, int first_event, int max_steps,
                 mf_progress_fn progress, void *ctx, int *steps) {
  int err = 0, finished = 0;
  mf_bh *bh = w->bh;
  int N = w->N, nf = w->nf;
  arc_pt *p0 = &P[0], *p1 = &P[1], *pl = &P[2], *pe = &P[3];
  double dirB = B1 > p0->B ? 1.0 : -1.0;
  w->sB2 = (B1 - p0->B) * (B1 - p0->B);
  memset(w->xp, 0, (size_t)nf * sizeof *w->xp);
  MF_CALL(point_tangent(w, p0, w->xp, dirB));  /* the first tangent: towards the end field */
  if (r) MF_CALL(append_row(w, r, cap, p0, first_event));
  double ds0 = bh->opt.arc_step > 0 ? bh->opt.arc_step : 0.02;
  double ds = ds0, ds_max = 4.0 * ds0, ds_min = ldexp(ds0, -bh->opt.max_cutbacks - 4);
  while (*steps < max_steps && !finished) {
    int rc = arc_step(w, p0, ds, p1);
    if (rc < 0) return rc;
    if (rc) {
      ds *= 0.5;
      if (ds < ds_min)
        return mf_error_set(MF_ERR_SOLVER, __FILE__, __LINE__, __func__,
                            "sheet arc-length: the corrector did not converge from B = %g mT (arc step %.3g below the "
                            "smallest %.3g)", p0->B * 1e3, ds, ds_min);
      continue;
    }
    (*steps)++;
    MF_CALL(tangent_from(w, p0, p1));
    int lim = p0->tB * p1->tB < 0.0;
    if (lim) MF_CALL(locate_limit(w, p0, p1, ds, pl, pe));
    /* the inertia changes by one at a limit point; any other change hints at a bifurcation */
    int ev1 = MF_EVENT_NONE, branch = p0->neg >= 0 && p1->neg >= 0 && abs(p1->neg - p0->neg) != lim;
    if (branch && !lim) MF_CALL(locate_branch(w, p0, p1, ds, pl, pe));
    else if (branch) ev1 = MF_EVENT_BRANCH;
    const arc_pt *cand[2];
    int cev[2], ncand = 0;
    if (lim) { cand[ncand] = pl; cev[ncand++] = MF_EVENT_LIMIT; }
    else if (branch) { cand[ncand] = pl; cev[ncand++] = MF_EVENT_BRANCH; }
    cand[ncand] = p1; cev[ncand++] = ev1;
    const arc_pt *prev = p0;
    for (int c = 0; c < ncand && !finished; ++c) {
      if ((cand[c]->B - B1) * dirB >= 0.0) {  /* the end field is reached between prev and cand: land on it */
        double th = (B1 - prev->B) / (cand[c]->B - prev->B);
        for (int i = 0; i < N; ++i) pe->x[i] = prev->x[i] + th * (cand[c]->x[i] - prev->x[i]);
        pe->B = B1;
        memcpy(bh->rho_ref, prev->rref, (size_t)w->nh * sizeof *bh->rho_ref);
        for (int h = 0; h < bh->n_hinges; ++h) bh->rho_ref[h] = bh_hinge_angle(bh, pe->x, h);
        double *zero = P[4].tu;
        memset(zero, 0, (size_t)nf * sizeof *zero);
        int it = 0;
        rc = corrector(w, pe, zero, 1.0, B1, &it);
        if (rc < 0) return rc;
        if (rc)
          return mf_error_set(MF_ERR_SOLVER, __FILE__, __LINE__, __func__,
                              "sheet arc-length: Newton did not converge at the end field %g mT", B1 * 1e3);
        pe->iters = it;
        memcpy(pe->rref, bh->rho_ref, (size_t)w->nh * sizeof *pe->rref);
        MF_CALL(tangent_from(w, prev, pe));
        if (r) MF_CALL(append_row(w, r, cap, pe, cev[c] == MF_EVENT_BRANCH ? MF_EVENT_BRANCH : MF_EVENT_NONE));
        else pt_copy(w, p0, pe);
        finished = 1;
        break;
      }
      if (r) MF_CALL(append_row(w, r, cap, cand[c], cev[c]));
      prev = cand[c];
    }
    if (finished) break;
    if (p1->iters <= 3) ds = fmin(1.5 * ds, ds_max);
    else if (p1->iters >= 8) ds *= 0.7;
    pt_swap(p0, p1);
    if (progress && progress(ctx, *steps, max_steps)) break;
  }
  if (!r && !finished)
    return mf_error_set(MF_ERR_SOLVER, __FILE__, __LINE__, __func__,
                        "sheet arc-length: the path from the rest state did not reach the first field %g mT in %d steps",
                        B1 * 1e3, max_steps);
  return err;
}

int bh_arc_solve(mf_bh *bh, const double *Bs, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  int err = 0, cap = 64, steps = 0;
  mf_result *r = NULL, *r0 = NULL;
  arc_ws w;
  arc_pt P[5];
  double *pool = NULL;
  memset(&w, 0, sizeof w);
  memset(P, 0, sizeof P);
  MF_CHECK(bh && Bs && n > 0 && out, MF_ERR_USAGE, "arc-length continuation: no fields");
  *out = NULL;
  for (int i = 0; i < n; ++i) MF_CHECK(isfinite(Bs[i]), MF_ERR_INPUT, "field %d is not finite", i + 1);
  double B0 = Bs[0], B1 = Bs[n - 1], Bzero = 0.0;
  MF_CHECK(B1 != B0, MF_ERR_INPUT,
           "arc-length continuation runs from the sweep's first field to its last: both are %g mT", B0 * 1e3);
  double t_start = bh_now();
  /* the path's first point: the rest state at B = 0 (field continuation: Newton from the flat
   * sheet), then, when the sweep starts elsewhere, the path from it to B0 (its first crossing) */
  err = bh_field_solve(bh, B0 == 0.0 ? Bs : &Bzero, 1, &r0);
  if (err) { if (B0 == 0.0) *out = r0; else mf_result_destroy(&r0); return err; }
  int N = 3 * bh->nv, nf = bh->n_free, nh = bh->n_hinges > 0 ? bh->n_hinges : 1;
  w.bh = bh; w.N = N; w.nf = nf; w.nh = bh->n_hinges;
  w.su2 = bh->L_ref * bh->L_ref * fmax(1.0, nf / 3.0);
  size_t per = (size_t)N + (size_t)nf + (size_t)nh;
  MF_MALLOC_GOTO(pool, 5 * per + 2 * (size_t)N + 6 * (size_t)nf, double);
  for (int k = 0; k < 5; ++k) {
    P[k].x = pool + (size_t)k * per;
    P[k].tu = P[k].x + N;
    P[k].rref = P[k].tu + nf;
  }
  w.gfull = pool + 5 * per;
  w.xp = w.gfull + N;
  w.gf = w.xp + N;
  w.gB = w.gf + nf;
  w.a = w.gB + nf;
  w.b = w.a + nf;
  w.v = w.b + nf;  /* [2 nf] */
  memcpy(P[0].x, r0->state, (size_t)N * sizeof *P[0].x);
  P[0].B = 0.0;
  memcpy(P[0].rref, bh->rho_ref, (size_t)w.nh * sizeof *P[0].rref);
  P[0].iters = r0->iterations[0];
  int max_steps = bh->opt.arc_max_steps > 0 ? bh->opt.arc_max_steps : 2000;
  if (B0 != 0.0) {
    MF_CALL_GOTO(trace(&w, P, B0, NULL, NULL, MF_EVENT_NONE, max_steps, NULL, NULL, &steps));
    P[0].iters = 0;
    steps = 0;
  }
  MF_CALL_GOTO(mf_result_create(cap, bh->n_creases, N, 0, 1, &r));
  r->n_requested = 0;
  r->n_rows = 0;
  err = trace(&w, P, B1, r, &cap, B0 == 0.0 && r0->event[0] == MF_EVENT_SNAP ? MF_EVENT_SNAP : MF_EVENT_NONE, max_steps,
              progress, ctx, &steps);
  r->n_requested = err ? r->n_rows + 1 : r->n_rows;
done:
  bh->st.t_total = bh_now() - t_start;
  mf_result_destroy(&r0);
  mf_free(pool);
  if (r && (r->n_rows > 0 || err == 0)) *out = r;
  else mf_result_destroy(&r);
  return err;
}
