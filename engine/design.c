/* The design optimizer (docs/design.md): projected Levenberg-Marquardt on patch starts and
 * lengths, fold-angle Jacobian by the implicit-function theorem on the MEK equilibrium,
 * multi-start over polarities and faces, verification by a finer MEK.
 *
 * Notation: x = (at_1, len_1, ..., at_n, len_n) in m (the optimizer works in mm, residuals
 * in degrees, so that the damping is well scaled); theta(x) the equilibrium reached by
 * continuation from zero field through the sweep up to each target field. At a converged
 * state grad_theta Pi(theta, x) = 0, hence
 *   H dtheta/dx = - d(grad_theta Pi)/dx           (implicit-function theorem)
 * with H the analytic banded Hessian and the mixed derivative a central difference of the
 * analytic gradient between models rebuilt at x +- h e_v with the state held fixed (no
 * re-solve; truncation O(h^2), h = 1e-5 L).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_design.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design_internal.h"
#include "mek_internal.h"

#define RAD2DEG MF_DESIGN_RAD2DEG
#define MAX_PATCHES MF_DESIGN_MAX_PATCHES

typedef char name32[32];
typedef char phrase160[160];

void mf_design_options_default(mf_design_options *o) {
  memset(o, 0, sizeof *o);
  o->min_crease = -1.0;
  o->tol = 0.001 / RAD2DEG;
  o->accept = 0.2 / RAD2DEG;
  o->max_iter = 80;
  o->max_starts = 4;
  o->verify_sub = 8;
  o->precision = 1e-5;
  mf_model_options_default(&o->model);
}

void mf_assign_options_default(mf_assign_options *o) {
  memset(o, 0, sizeof *o);
  o->material = -1;
  o->margin = 1.0 / RAD2DEG;
  o->precision = 1e-5;
  mf_model_options_default(&o->model);
}

void mf_design_result_destroy(mf_design_result **pr) {
  if (!pr || !*pr) return;
  mf_design_result *r = *pr;
  mf_free(r->targets);
  mf_free(r->initial);
  mf_free(r->achieved);
  mf_free(r->verify);
  mf_free(r->var_name);
  mf_free(r->x0);
  mf_free(r->x);
  mf_free(r->sens);
  mf_free(r->flipped);
  mf_free(r->face);
  mf_free(r->face_changed);
  mf_free(r->active);
  mf_free(r->active_blocks);
  mf_free(r->var_patch);
  mf_free(r->var_kind);
  mf_free(r->position_fixed);
  mf_free(r->label_conflict);
  mf_free(r->relabelled);
  mf_pattern_destroy(&r->pattern);
  mf_free(r);
  *pr = NULL;
}

/* ---------------------------------------------------------------- context */

typedef struct {
  const mf_pattern *base;
  mf_model_options mo;
  int np, nv, nt, nB;
  mf_patch patch0[MAX_PATCHES];     /* the input patches (material, thickness, direction) */
  int sign[MAX_PATCHES];            /* polarity relative to the input */
  int face[MAX_PATCHES];
  const mf_design_target *t;        /* sorted by B then crease */
  double *Bs;                       /* [nB] the sweep solved: pattern fields up to max target, and the targets */
  int *trow;                        /* [nt] row of each target in the sweep */
  double h;                         /* m: step of the mixed derivative */
  int evaluations;
} dctx;

static int cmp_target(const void *a, const void *b) {
  const mf_design_target *x = (const mf_design_target *)a, *y = (const mf_design_target *)b;
  if (x->B != y->B) return x->B < y->B ? -1 : 1;
  return x->crease - y->crease;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* 1 when the pattern's field values increase (a plain sweep up) */
static int field_monotone(const mf_field *f) {
  for (int i = 1; i < f->n_values; ++i)
    if (!(f->values[i] > f->values[i - 1])) return 0;
  return 1;
}

/* Sweep = sorted union of the pattern's field values in (0, Bmax] (when they increase) and the
 * target fields (t sorted); trow[j] = row of target j. */
int mf_design_sweep(const mf_field *f, const mf_design_target *t, int nt, double **Bs_out, int *nB, int **trow_out) {
  int err = 0;
  double *Bs = NULL;
  int *trow = NULL;
  double Bmax = t[nt - 1].B;
  int cap = nt + (field_monotone(f) ? f->n_values : 0), n = 0;
  MF_MALLOC_GOTO(Bs, cap, double);
  MF_MALLOC_GOTO(trow, nt, int);
  if (field_monotone(f))
    for (int i = 0; i < f->n_values; ++i)
      if (f->values[i] > 0 && f->values[i] < Bmax * (1 - 1e-12)) Bs[n++] = f->values[i];
  for (int j = 0; j < nt; ++j) Bs[n++] = t[j].B;
  qsort(Bs, (size_t)n, sizeof(double), cmp_double);
  int u = 0;
  for (int i = 0; i < n; ++i)
    if (u == 0 || Bs[i] - Bs[u - 1] > 1e-12 * Bmax) Bs[u++] = Bs[i];
  *nB = u;
  for (int j = 0; j < nt; ++j) {
    int best = 0;
    for (int i = 1; i < u; ++i)
      if (fabs(Bs[i] - t[j].B) < fabs(Bs[best] - t[j].B)) best = i;
    trow[j] = best;
  }
  *Bs_out = Bs;
  *trow_out = trow;
  Bs = NULL;
  trow = NULL;
done:
  mf_free(Bs);
  mf_free(trow);
  return err;
}

static int build_sweep(dctx *c) { return mf_design_sweep(mf_pattern_field(c->base), c->t, c->nt, &c->Bs, &c->nB, &c->trow); }

/* The pattern with patches at x (m), the context's polarities and faces. */
static int make_pattern(const dctx *c, const double *x, mf_pattern **out) {
  int err = 0;
  mf_pattern *p = NULL;
  MF_CALL_GOTO(mf_pattern_clone(c->base, &p));
  MF_CALL_GOTO(mf_pattern_clear_patches(p));
  for (int i = 0; i < c->np; ++i) {
    mf_patch q = c->patch0[i];
    q.at = x[2 * i];
    q.length = x[2 * i + 1];
    q.magnetization[0] *= c->sign[i];
    q.magnetization[1] *= c->sign[i];
    q.face = (mf_face)c->face[i];
    MF_CALL_GOTO(mf_pattern_add_patch(p, &q));
  }
  *out = p;
  p = NULL;
done:
  mf_pattern_destroy(&p);
  return err;
}

static double fold_of(const mf_model *model, const double *state, int crease) {
  const mf_mek *m = mf_mek_of(model);
  const mf_spring *s = &m->springs[crease - 1];
  return var_of(state, s->b) - var_of(state, s->a);
}

/* Solve the sweep for design x; fold[nt] (rad). The model and result are returned when asked. */
static int evaluate(dctx *c, const double *x, double *fold, mf_model **mout, mf_result **rout) {
  int err = 0;
  mf_pattern *p = NULL;
  mf_model *m = NULL;
  mf_result *r = NULL;
  c->evaluations++;
  MF_CALL_GOTO(make_pattern(c, x, &p));
  MF_CALL_GOTO(mf_model_create(p, &c->mo, &m));
  MF_CALL_GOTO(mf_model_solve(m, c->Bs, c->nB, NULL, NULL, &r));
  for (int j = 0; j < c->nt; ++j) fold[j] = fold_of(m, r->state + (size_t)c->trow[j] * (size_t)mf_model_n_state(m), c->t[j].crease);
  if (mout) { *mout = m; m = NULL; }
  if (rout) { *rout = r; r = NULL; }
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
  return err;
}

/* IFT Jacobian J [nt * nv] (rad/m) at the solved state of (m, r) for design x. */
static int ift_jacobian(dctx *c, const double *x, mf_model *model, const mf_result *r, double *J) {
  mf_mek *m = mf_mek_of(model), *mp = NULL;
  MF_CHECK(m != NULL, MF_ERR_INTERNAL, "design: the strip designer needs the MEK");
  int err = 0, n = m->n_var, nv = c->nv, nc = m->n_con;
  double *dg = NULL, *g = NULL, *xp = NULL, *Jc = NULL, *lam = NULL, *dc = NULL;
  mf_pattern *p = NULL;
  mf_model *mpm = NULL;
  MF_MALLOC_GOTO(dg, (size_t)nv * (size_t)c->nB * (size_t)n, double);
  MF_MALLOC_GOTO(dc, (size_t)nv * (size_t)c->nB * MF_MAX_CON, double);
  MF_MALLOC_GOTO(lam, (size_t)c->nB * MF_MAX_CON, double);
  MF_MALLOC_GOTO(g, n, double);
  MF_MALLOC_GOTO(Jc, (size_t)MF_MAX_CON * (size_t)n, double);
  MF_MALLOC_GOTO(xp, nv, double);
  for (int s = 0; s < c->nB; ++s)                                          /* end-clamp multipliers */
    MF_CALL_GOTO(mf_mek_multipliers(m, c->Bs[s], r->state + (size_t)s * (size_t)n, lam + (size_t)s * MF_MAX_CON));
  for (int v = 0; v < nv; ++v) {
    for (int sg = -1; sg <= 1; sg += 2) {
      memcpy(xp, x, (size_t)nv * sizeof *xp);
      xp[v] += sg * c->h;
      MF_CALL_GOTO(make_pattern(c, xp, &p));
      MF_CALL_GOTO(mf_model_create(p, &c->mo, &mpm));
      mp = mf_mek_of(mpm);
      MF_CHECK_GOTO(mp && mp->n_var == n && mp->n_con == nc, MF_ERR_INTERNAL,
                    "design: perturbed model has %d unknowns and %d constraints, not %d and %d", mp->n_var, mp->n_con, n, nc);
      for (int s = 0; s < c->nB; ++s) {
        const double *xs = r->state + (size_t)s * (size_t)n, *ls = lam + (size_t)s * MF_MAX_CON;
        double *d = dg + ((size_t)v * (size_t)c->nB + (size_t)s) * (size_t)n, cv[MF_MAX_CON];
        double *e = dc + ((size_t)v * (size_t)c->nB + (size_t)s) * MF_MAX_CON;
        mf_mek_eval_energy(mp, c->Bs[s], xs, MF_PART_ALL, NULL, g, NULL);
        if (nc) mf_mek_eval_constraints(mp, xs, NULL, cv, Jc, NULL);
        for (int i = 0; i < n; ++i) {
          double gi = g[i];
          for (int k = 0; k < nc; ++k) gi += Jc[(size_t)k * n + i] * ls[k];   /* grad Pi + J^T lam */
          d[i] += sg * gi / (2.0 * c->h);                                   /* b = d(...)/dx_v */
        }
        for (int k = 0; k < nc; ++k) e[k] += sg * cv[k] / (2.0 * c->h);     /* dc/dx_v */
      }
      mf_model_destroy(&mpm);
      mf_pattern_destroy(&p);
    }
  }
  for (int s = 0; s < c->nB; ++s) {
    int used = 0;
    for (int j = 0; j < c->nt; ++j) used |= c->trow[j] == s;
    if (!used) continue;
    double S[MF_MAX_CON * MF_MAX_CON];
    if (mf_mek_sens_factor(m, c->Bs[s], r->state + (size_t)s * (size_t)n, lam + (size_t)s * MF_MAX_CON, S) != 0) {
      err = mf_error_set(MF_ERR_SOLVER, __FILE__, __LINE__, __func__, "design: %s", mf_error_last()->msg);
      goto done;
    }
    for (int v = 0; v < nv; ++v) {
      double *d = dg + ((size_t)v * (size_t)c->nB + (size_t)s) * (size_t)n;
      MF_CALL_GOTO(mf_mek_sens_solve(m, S, d, dc + ((size_t)v * (size_t)c->nB + (size_t)s) * MF_MAX_CON));  /* dx/dx_v */
      for (int j = 0; j < c->nt; ++j)
        if (c->trow[j] == s) {
          const mf_spring *sp = &m->springs[c->t[j].crease - 1];
          J[j * nv + v] = var_of(d, sp->b) - var_of(d, sp->a);              /* dfold = dx_b - dx_a */
        }
    }
  }
done:
  mf_model_destroy(&mpm);
  mf_pattern_destroy(&p);
  mf_free(dg);
  mf_free(dc);
  mf_free(lam);
  mf_free(g);
  mf_free(Jc);
  mf_free(xp);
  return err;
}

/* ---------------------------------------------------------------- constraints */

/* rows: kind 0 crease width (who = crease), 1 end, 2 len min, 3 len max (who = patch); y in mm */

int mf_design_lincon_alloc(mf_design_lincon *C, int cap, int nv) {
  int err = 0;
  memset(C, 0, sizeof *C);
  C->cap = cap > 0 ? cap : 1;
  C->nv = nv;
  C->A = mf_calloc((size_t)C->cap * (size_t)(nv > 0 ? nv : 1), sizeof *C->A);
  C->b = mf_calloc((size_t)C->cap, sizeof *C->b);
  C->kind = mf_calloc((size_t)C->cap, sizeof *C->kind);
  C->who = mf_calloc((size_t)C->cap, sizeof *C->who);
  MF_CHECK_GOTO(C->A && C->b && C->kind && C->who, MF_ERR_MEMORY, "out of memory for %d design constraints", cap);
done:
  if (err) mf_design_lincon_free(C);
  return err;
}

void mf_design_lincon_free(mf_design_lincon *C) {
  mf_free(C->A);
  mf_free(C->b);
  mf_free(C->kind);
  mf_free(C->who);
  memset(C, 0, sizeof *C);
}

double mf_design_lincon_slack(const mf_design_lincon *C, int i, const double *y) {
  double s = C->b[i];
  for (int v = 0; v < C->nv; ++v) s -= C->A[i * C->nv + v] * y[v];
  return s;
}

static int lincon_build(int np, double L_mm, double w_mm, double lmin_mm, double lmax_mm, mf_design_lincon *C) {
  int nv = 2 * np;
  MF_CALL(mf_design_lincon_alloc(C, np + 1 + 2 * np, nv));
  int k = 0;
  for (int i = 0; i < np; ++i, ++k) {          /* crease i+1 width: at_i - end_(i-1) >= w */
    C->A[k * nv + 2 * i] = -1.0;
    if (i > 0) { C->A[k * nv + 2 * (i - 1)] = 1.0; C->A[k * nv + 2 * (i - 1) + 1] = 1.0; }
    C->b[k] = -w_mm;
    C->kind[k] = 0; C->who[k] = i + 1;
  }
  C->A[k * nv + 2 * (np - 1)] = 1.0;           /* the last patch ends inside the strip */
  C->A[k * nv + 2 * (np - 1) + 1] = 1.0;
  C->b[k] = L_mm;
  C->kind[k] = 1; C->who[k] = np;
  k++;
  for (int i = 0; i < np; ++i) {
    C->A[k * nv + 2 * i + 1] = -1.0; C->b[k] = -lmin_mm; C->kind[k] = 2; C->who[k] = i + 1; k++;
    C->A[k * nv + 2 * i + 1] = 1.0; C->b[k] = lmax_mm; C->kind[k] = 3; C->who[k] = i + 1; k++;
  }
  C->m = k;
  return 0;
}

static void con_phrase(const mf_design_lincon *C, int i, double w_mm, double lmin, double lmax, char *buf, size_t n) {
  switch (C->kind[i]) {
    case 0: snprintf(buf, n, "crease %d at the minimum width %.4g mm", C->who[i], w_mm); break;
    case 1: snprintf(buf, n, "patch %d reaches the free end of the strip", C->who[i]); break;
    case 2: snprintf(buf, n, "patch %d at the minimum length %.4g mm", C->who[i], lmin); break;
    default: snprintf(buf, n, "patch %d at the maximum length %.4g mm", C->who[i], lmax); break;
  }
}

/* ---------------------------------------------------------------- the QP of one LM step */

/* Returns 0 (d possibly only improved) or an error (design_internal.h). */
int mf_design_qp(int n, const double *G, const double *g, int m, const double *A, const double *s, double *d) {
  int err = 0, nw = 0;
  int *W = NULL, *inW = NULL;
  double *K = NULL, *rhs = NULL, *p = NULL;
  MF_MALLOC_GOTO(W, m, int);
  MF_MALLOC_GOTO(inW, m, int);
  MF_MALLOC_GOTO(K, (size_t)(n + m) * (size_t)(n + m), double);
  MF_MALLOC_GOTO(rhs, n + m, double);
  MF_MALLOC_GOTO(p, n, double);
  memset(d, 0, (size_t)n * sizeof *d);
  for (int it = 0; it < 4 * (n + m) + 20; ++it) {
    int N = n + nw;
    memset(K, 0, (size_t)N * (size_t)N * sizeof *K);
    for (int i = 0; i < n; ++i) {
      double q = g[i];
      for (int j = 0; j < n; ++j) { K[i * N + j] = G[i * n + j]; q += G[i * n + j] * d[j]; }
      rhs[i] = -q;                                                   /* -(G d + g) */
    }
    for (int a = 0; a < nw; ++a) {
      for (int j = 0; j < n; ++j) { K[(n + a) * N + j] = A[W[a] * n + j]; K[j * N + n + a] = A[W[a] * n + j]; }
      rhs[n + a] = 0.0;
    }
    if (mf_dense_solve(N, K, rhs) != 0) break;                       /* degenerate working set: keep d */
    double pn = 0.0, dn = 0.0;
    for (int i = 0; i < n; ++i) { p[i] = rhs[i]; pn = fmax(pn, fabs(p[i])); dn = fmax(dn, fabs(d[i])); }
    if (pn <= 1e-13 * (1.0 + dn)) {
      int worst = -1;
      double lmin = -1e-14;
      for (int a = 0; a < nw; ++a)
        if (rhs[n + a] < lmin) { lmin = rhs[n + a]; worst = a; }
      if (worst < 0) break;                                          /* KKT point: multipliers >= 0 */
      inW[W[worst]] = 0;
      W[worst] = W[--nw];
      continue;
    }
    double alpha = 1.0;
    int block = -1;
    for (int i = 0; i < m; ++i) {
      if (inW[i]) continue;
      double ap = 0.0, ad = 0.0;
      for (int j = 0; j < n; ++j) { ap += A[i * n + j] * p[j]; ad += A[i * n + j] * d[j]; }
      if (ap > 1e-15) {
        double room = fmax(s[i] - ad, 0.0) / ap;
        if (room < alpha) { alpha = room; block = i; }
      }
    }
    for (int j = 0; j < n; ++j) d[j] += alpha * p[j];
    if (block >= 0) { W[nw++] = block; inW[block] = 1; }
  }
done:
  mf_free(W);
  mf_free(inW);
  mf_free(K);
  mf_free(rhs);
  mf_free(p);
  return err;
}

/* ---------------------------------------------------------------- Levenberg-Marquardt */

typedef struct {
  double L_mm, w_mm, lmin_mm, lmax_mm;
  mf_design_lincon C;
  const mf_design_options *o;
  int iterations;
} lmctx;

double mf_design_residual(const mf_design_target *t, double fold) {
  double d = fold - t->angle;
  if (isinf(t->tol)) return 0.0;                                     /* not designed for */
  if (!(t->tol > 0)) return d * RAD2DEG;
  if (fabs(d) <= t->tol) return MF_DESIGN_SOFT_WEIGHT * d * RAD2DEG; /* a soft target: a gentle pull inside its band, */
  return copysign(MF_DESIGN_SOFT_WEIGHT * t->tol + MF_DESIGN_SOFT_WALL * (fabs(d) - t->tol), d) * RAD2DEG; /* a wall */
}

double mf_design_error(const mf_design_target *t, double fold) {
  double d = fold - t->angle;
  if (isinf(t->tol)) return 0.0;
  if (!(t->tol > 0)) return fabs(d);
  return fabs(d) <= t->tol ? 0.0 : fabs(d) - t->tol;
}

double mf_design_cost(int nt, const double *fold, const mf_design_target *t, double *r_deg) {
  double c = 0.0;
  for (int j = 0; j < nt; ++j) {
    double r = mf_design_residual(&t[j], fold[j]);
    if (r_deg) r_deg[j] = r;
    c += 0.5 * r * r;
  }
  return c;
}

double mf_design_max_abs(int n, const double *v) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) m = fmax(m, fabs(v[i]));
  return m;
}

int mf_design_lm_run(const mf_design_lm *L, double *y, double *cost) {
  int err = 0, nv = L->nv, nt = L->nt, rc;
  double *fold = NULL, *r = NULL, *J = NULL, *G = NULL, *g = NULL, *d = NULL, *s = NULL, *yt = NULL, *rt = NULL;
  void *st = NULL, *stt = NULL;
  MF_MALLOC_GOTO(fold, nt, double);
  MF_MALLOC_GOTO(r, nt, double);
  MF_MALLOC_GOTO(rt, nt, double);
  MF_MALLOC_GOTO(J, (size_t)nt * (size_t)nv, double);
  MF_MALLOC_GOTO(G, (size_t)nv * (size_t)nv, double);
  MF_MALLOC_GOTO(g, nv, double);
  MF_MALLOC_GOTO(d, nv, double);
  MF_MALLOC_GOTO(s, L->C->m > 0 ? L->C->m : 1, double);
  MF_MALLOC_GOTO(yt, nv, double);
  *cost = INFINITY;
  rc = L->eval(L->ctx, y, fold, &st);
  if (rc == MF_ERR_SOLVER) { mf_error_clear(); goto done; }
  MF_CALL_GOTO(rc);
  *cost = mf_design_cost(nt, fold, L->t, r);
  double mu = -1.0;
  int need_J = 1, stall = 0;
  for (int it = 0; it < L->max_iter; ++it) {
    if (mf_design_max_abs(nt, r) <= L->tol_deg) break;
    if (need_J) {
      rc = L->jac(L->ctx, y, st, J);
      if (rc == MF_ERR_SOLVER) { mf_error_clear(); break; }
      MF_CALL_GOTO(rc);
      need_J = 0;
      for (int j = 0; j < nt; ++j) {                                     /* d r_j / d fold_j */
        double tj = L->t[j].tol;                                         /* inside the band: |r| <= w tol */
        double w = isinf(tj) ? 0.0 : !(tj > 0) ? 1.0
                   : fabs(r[j]) <= MF_DESIGN_SOFT_WEIGHT * tj * RAD2DEG * (1 + 1e-12) ? MF_DESIGN_SOFT_WEIGHT : MF_DESIGN_SOFT_WALL;
        if (w != 1.0)
          for (int a = 0; a < nv; ++a) J[j * nv + a] *= w;
      }
    }
    double dmax = 0.0;
    for (int a = 0; a < nv; ++a) {
      g[a] = 0.0;
      for (int j = 0; j < nt; ++j) g[a] += J[j * nv + a] * r[j];
      for (int b = 0; b < nv; ++b) {
        double v = 0.0;
        for (int j = 0; j < nt; ++j) v += J[j * nv + a] * J[j * nv + b];
        G[a * nv + b] = v;
      }
      dmax = fmax(dmax, G[a * nv + a]);
    }
    if (mu < 0) mu = 1e-3 * (dmax > 0 ? dmax : 1.0);
    for (int a = 0; a < nv; ++a) G[a * nv + a] += mu;     /* zero columns (no sensitivity) stay damped */
    for (int i = 0; i < L->C->m; ++i) s[i] = fmax(mf_design_lincon_slack(L->C, i, y), 0.0);
    MF_CALL_GOTO(mf_design_qp(nv, G, g, L->C->m, L->C->A, s, d));
    double dn = mf_design_max_abs(nv, d);
    if (dn > L->cap) for (int a = 0; a < nv; ++a) d[a] *= L->cap / dn;
    if (dn < 1e-10) break;                                               /* constrained stationary point */
    for (int a = 0; a < nv; ++a) yt[a] = y[a] + d[a];
    rc = L->eval(L->ctx, yt, fold, &stt);
    double ct = INFINITY;
    if (rc == 0) ct = mf_design_cost(nt, fold, L->t, rt);
    else if (rc == MF_ERR_SOLVER) mf_error_clear();
    else { err = rc; goto done; }
    if (L->iterations) (*L->iterations)++;
    if (L->progress) L->progress(L->pctx, L->iterations ? *L->iterations : it + 1, 0);
    if (ct < *cost) {
      stall = (*cost - ct) < 1e-12 * *cost ? stall + 1 : 0;
      *cost = ct;
      memcpy(y, yt, (size_t)nv * sizeof *y);
      memcpy(r, rt, (size_t)nt * sizeof *r);
      L->drop(&st);
      st = stt;
      stt = NULL;
      need_J = 1;
      mu = fmax(mu * 0.3, 1e-12 * (dmax > 0 ? dmax : 1.0));
      if (stall >= 3) break;
    } else {
      L->drop(&stt);
      mu *= 4.0;
      if (mu > 1e10 * (dmax > 0 ? dmax : 1.0)) break;
    }
  }
done:
  L->drop(&st);
  L->drop(&stt);
  mf_free(fold);
  mf_free(r);
  mf_free(rt);
  mf_free(J);
  mf_free(G);
  mf_free(g);
  mf_free(d);
  mf_free(s);
  mf_free(yt);
  return err;
}

void mf_design_state_drop(void **st) {
  mf_design_state *s = (mf_design_state *)*st;
  if (!s) return;
  mf_model_destroy(&s->m);
  mf_result_destroy(&s->r);
  mf_free(s);
  *st = NULL;
}

size_t mf_design_blocking_phrase(mf_design_result *R) {
  size_t used = (size_t)snprintf(R->blocking, sizeof R->blocking, "blocked by: ");
  int first = 1;
  for (int i = 0; i < R->n_active && used < sizeof R->blocking; ++i)
    if (R->active_blocks[i]) {
      used += (size_t)snprintf(R->blocking + used, sizeof R->blocking - used, "%s%s", first ? "" : "; ", R->active[i]);
      first = 0;
    }
  return used;
}

/* the strip's callbacks: y in mm, the state a solved model and its sweep */
typedef mf_design_state strip_state;
#define strip_drop mf_design_state_drop

static int strip_eval(void *ctx, const double *y, double *fold, void **st) {
  int err = 0;
  dctx *c = (dctx *)ctx;
  double x[2 * MAX_PATCHES];
  strip_state *s = NULL;
  for (int v = 0; v < c->nv; ++v) x[v] = y[v] * 1e-3;
  MF_MALLOC_GOTO(s, 1, strip_state);
  s->m = NULL;
  s->r = NULL;
  MF_CALL_GOTO(evaluate(c, x, fold, &s->m, &s->r));
  *st = s;
  s = NULL;
done:
  if (s) { void *v = s; strip_drop(&v); }
  return err;
}

static int strip_jac(void *ctx, const double *y, void *st, double *J) {
  dctx *c = (dctx *)ctx;
  strip_state *s = (strip_state *)st;
  double x[2 * MAX_PATCHES];
  for (int v = 0; v < c->nv; ++v) x[v] = y[v] * 1e-3;
  MF_CALL(ift_jacobian(c, x, s->m, s->r, J));
  for (int k = 0; k < c->nt * c->nv; ++k) J[k] *= RAD2DEG * 1e-3;          /* rad/m -> deg/mm */
  return 0;
}

/* One LM run from y (mm, feasible; updated). */
static int lm_run(dctx *c, lmctx *L, double *y, double *cost) {
  mf_design_lm lm;
  memset(&lm, 0, sizeof lm);
  lm.nv = c->nv;
  lm.nt = c->nt;
  lm.t = c->t;
  lm.C = &L->C;
  lm.cap = 0.1 * L->L_mm;
  lm.tol_deg = L->o->tol * RAD2DEG;
  lm.max_iter = L->o->max_iter;
  lm.eval = strip_eval;
  lm.jac = strip_jac;
  lm.drop = strip_drop;
  lm.ctx = c;
  lm.progress = L->o->progress;
  lm.pctx = L->o->ctx;
  lm.iterations = &L->iterations;
  return mf_design_lm_run(&lm, y, cost);
}

int mf_design_blocking(const mf_design_lincon *C, int nt, const double *J, const double *r, const double *y,
                       double act_tol, int reached, int *active, int *blocks) {
  int err = 0, nv = C->nv;
  double *G = NULL, *gv = NULL, *Jc = NULL;
  MF_MALLOC_GOTO(G, (size_t)nv * (size_t)nv, double);
  MF_MALLOC_GOTO(gv, nv, double);
  MF_MALLOC_GOTO(Jc, (size_t)nt * (size_t)nv, double);
  for (int k = 0; k < nt * nv; ++k) Jc[k] = isfinite(J[k]) ? J[k] : 0.0;
  double dmax = 0.0;
  for (int a = 0; a < nv; ++a) {
    gv[a] = 0.0;
    for (int j = 0; j < nt; ++j) gv[a] -= Jc[j * nv + a] * r[j];
    for (int b = 0; b < nv; ++b) {
      double s = 0.0;
      for (int j = 0; j < nt; ++j) s += Jc[j * nv + a] * Jc[j * nv + b];
      G[a * nv + b] = s;
    }
    dmax = fmax(dmax, G[a * nv + a]);
  }
  for (int a = 0; a < nv; ++a) G[a * nv + a] += 1e-9 * (dmax > 0 ? dmax : 1.0);
  if (mf_dense_solve(nv, G, gv) != 0) memset(gv, 0, (size_t)nv * sizeof *gv);    /* gv: the min-norm GN step */
  double dn = mf_design_max_abs(nv, gv);
  for (int i = 0; i < C->m; ++i) {
    active[i] = mf_design_lincon_slack(C, i, y) <= act_tol;
    double ad = 0.0;
    for (int v = 0; v < nv; ++v) ad += C->A[i * nv + v] * gv[v];
    blocks[i] = active[i] && !reached && ad > 1e-9 * (1.0 + dn);
  }
done:
  mf_free(G);
  mf_free(gv);
  mf_free(Jc);
  return err;
}

int mf_design_polarity_candidates(int np, int free_polarity, int **sign, int *n) {
  int err = 0, nc = 1;
  *sign = NULL;
  if (free_polarity && np <= 10) nc = 1 << np;
  else if (free_polarity) nc = 1 + np;                               /* single flips */
  MF_MALLOC_GOTO(*sign, (size_t)nc * MAX_PATCHES, int);
  for (int k = 0; k < nc; ++k)
    for (int i = 0; i < MAX_PATCHES; ++i)
      (*sign)[k * MAX_PATCHES + i] = i >= np ? 1 : np <= 10 ? (((k >> i) & 1) ? -1 : 1) : (k == i + 1 ? -1 : 1);
  *n = nc;
done:
  return err;
}

/* ---------------------------------------------------------------- setup helpers */

int mf_design_sort_targets(const mf_pattern *p, const mf_design_target *t, int nt, int nc, const char *what,
                           mf_design_target **sorted) {
  *sorted = NULL;
  for (int j = 0; j < nt; ++j) {
    MF_CHECK(t[j].crease >= 1 && t[j].crease <= nc, MF_ERR_INPUT, "%s: target fold%d: the %s has %d crease%s",
             mf_pattern_source(p), t[j].crease, what, nc, nc == 1 ? "" : "s");
    MF_CHECK(isfinite(t[j].B) && t[j].B > 0, MF_ERR_INPUT,
             "%s: target fold%d at %g mT: the field must be positive (reverse the pattern's field direction instead)",
             mf_pattern_source(p), t[j].crease, t[j].B * 1e3);
    MF_CHECK(isfinite(t[j].angle) && fabs(t[j].angle) < MF_PI, MF_ERR_INPUT,
             "%s: target fold%d = %g deg must lie strictly between -180 and 180 deg", mf_pattern_source(p), t[j].crease,
             t[j].angle * RAD2DEG);
    for (int i = 0; i < j; ++i)
      MF_CHECK(!(t[i].crease == t[j].crease && fabs(t[i].B - t[j].B) <= 1e-12), MF_ERR_INPUT,
               "%s: target fold%d at %g mT is given twice", mf_pattern_source(p), t[j].crease, t[j].B * 1e3);
  }
  *sorted = mf_malloc((size_t)nt * sizeof **sorted);
  MF_CHECK(*sorted != NULL, MF_ERR_MEMORY, "out of memory for %d targets", nt);
  memcpy(*sorted, t, (size_t)nt * sizeof **sorted);
  qsort(*sorted, (size_t)nt, sizeof **sorted, cmp_target);
  return 0;
}

/* Common checks and the context of a pattern whose patches are the design. */
static int ctx_init(dctx *c, const mf_pattern *p, const mf_design_target *t, int nt, const mf_model_options *mo,
                    mf_design_target **sorted) {
  int err = 0, nc = 0;
  mf_crease *cr = NULL;
  memset(c, 0, sizeof *c);
  *sorted = NULL;
  const mf_strip *st = mf_pattern_strip(p);
  MF_CHECK(st != NULL, MF_ERR_INPUT, "%s: the pattern has no strip", mf_pattern_source(p));
  MF_CHECK(mf_pattern_supports(p)->clamp_start, MF_ERR_INPUT,
           "%s: design needs the strip clamped at its start (<clamp at=\"start\"/>)", mf_pattern_source(p));
  c->np = mf_pattern_n_patches(p);
  MF_CHECK(c->np >= 1, MF_ERR_INPUT, "%s: the strip has no patches to move (use --from-assignment for a bare strip)",
           mf_pattern_source(p));
  MF_CHECK(c->np <= MAX_PATCHES, MF_ERR_INPUT, "%s: %d patches; design handles at most %d", mf_pattern_source(p), c->np,
           MAX_PATCHES);
  MF_CHECK(nt >= 1 && t != NULL, MF_ERR_INPUT, "%s: no targets: give --target or <crease target=...> labels",
           mf_pattern_source(p));
  MF_CALL_GOTO(mf_pattern_creases(p, &cr, &nc));
  MF_CALL_GOTO(mf_design_sort_targets(p, t, nt, nc, "strip", sorted));
  c->base = p;
  if (mo) c->mo = *mo; else mf_model_options_default(&c->mo);
  if (c->mo.max_iter == 0) mf_model_options_default(&c->mo);
  c->mo.min_eig = 0;
  c->nv = 2 * c->np;
  c->nt = nt;
  for (int i = 0; i < c->np; ++i) {
    c->patch0[i] = *mf_pattern_patch(p, i);
    c->sign[i] = 1;
    c->face[i] = (int)c->patch0[i].face;
  }
  c->t = *sorted;
  c->h = 1e-5 * st->length;
  MF_CALL_GOTO(build_sweep(c));
done:
  mf_free(cr);
  if (err) { mf_free(*sorted); *sorted = NULL; mf_free(c->Bs); mf_free(c->trow); c->Bs = NULL; c->trow = NULL; }
  return err;
}

static void ctx_free(dctx *c) {
  mf_free(c->Bs);
  mf_free(c->trow);
  c->Bs = NULL;
  c->trow = NULL;
}

int mf_design_sensitivity(const mf_pattern *p, const mf_design_target *t, int nt, const mf_model_options *mo,
                          double *fold, double *J) {
  int err = 0;
  dctx c;
  mf_design_target *ts = NULL;
  double *x = NULL, *fs = NULL, *Js = NULL;
  mf_model *m = NULL;
  mf_result *r = NULL;
  MF_CHECK(p && t && fold, MF_ERR_USAGE, "mf_design_sensitivity: NULL argument");
  MF_CALL(ctx_init(&c, p, t, nt, mo, &ts));
  MF_MALLOC_GOTO(x, c.nv, double);
  MF_MALLOC_GOTO(fs, nt, double);
  MF_MALLOC_GOTO(Js, (size_t)nt * (size_t)c.nv, double);
  for (int i = 0; i < c.np; ++i) { x[2 * i] = c.patch0[i].at; x[2 * i + 1] = c.patch0[i].length; }
  MF_CALL_GOTO(evaluate(&c, x, fs, &m, &r));
  if (J) MF_CALL_GOTO(ift_jacobian(&c, x, m, r, Js));
  /* back to the caller's target order */
  for (int j = 0; j < nt; ++j)
    for (int k = 0; k < nt; ++k)
      if (ts[k].crease == t[j].crease && ts[k].B == t[j].B) {
        fold[j] = fs[k];
        if (J) memcpy(J + (size_t)j * (size_t)c.nv, Js + (size_t)k * (size_t)c.nv, (size_t)c.nv * sizeof *J);
      }
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_free(x);
  mf_free(fs);
  mf_free(Js);
  mf_free(ts);
  ctx_free(&c);
  return err;
}

/* ---------------------------------------------------------------- finer MEK */

int mf_design_verify_fine(const mf_pattern *p, const mf_design_target *t, int nt, const mf_model_options *mo,
                          int n_sub, double *fold) {
  int err = 0, nc = 0, np = mf_pattern_n_patches(p), ihinge = 0;
  mf_crease *cr = NULL;
  mf_pattern *q = NULL;
  mf_model *m = NULL;
  mf_result *r = NULL;
  double *Bs = NULL;
  mf_model_options opt;
  MF_CHECK(p && t && fold && nt > 0, MF_ERR_USAGE, "mf_design_verify_fine: bad arguments");
  MF_CHECK(n_sub >= 1 && n_sub <= 64, MF_ERR_USAGE, "mf_design_verify_fine: %d sub-links per crease (1 to 64)", n_sub);
  if (mo) opt = *mo; else mf_model_options_default(&opt);
  opt.min_eig = 0;
  MF_CALL_GOTO(mf_pattern_creases(p, &cr, &nc));
  MF_CALL_GOTO(mf_pattern_clone(p, &q));
  /* a massless, non-magnetic hinge material for the joints between sub-links */
  mf_material hm;
  memset(&hm, 0, sizeof hm);
  snprintf(hm.id, sizeof hm.id, "design-verify-hinge");
  hm.model = MF_MAT_LINEAR_ELASTIC;
  hm.E = 1.0;
  hm.nu = 0.3;
  MF_CALL_GOTO(mf_pattern_add_material(q, &hm, &ihinge));
  double eps = 1e-9 * mf_pattern_strip(p)->length;
  for (int k = 0; k < nc; ++k) {
    for (int j = 1; j < n_sub; ++j) {
      mf_patch h;
      memset(&h, 0, sizeof h);
      h.at = cr[k].x0 + (cr[k].x1 - cr[k].x0) * j / n_sub;
      h.length = eps;
      h.thickness = eps;
      h.face = MF_FACE_TOP;
      h.material = ihinge;
      h.magnetization[0] = 1.0;
      MF_CALL_GOTO(mf_pattern_add_patch(q, &h));
    }
  }
  /* effects with a location: renumber (crease k -> its n_sub sub-creases; patch i -> i n_sub) */
  MF_CALL_GOTO(mf_pattern_clear_effects(q));
  for (int i = 0; i < mf_pattern_n_effects(p); ++i) {
    mf_effect e = *mf_pattern_effect(p, i);
    if (mf_effect_find(e.name) && mf_effect_find(e.name)->id == MF_EFFECT_CREASE_STIFFNESS) {
      int k = e.location;
      for (int j = 1; j <= n_sub; ++j) {
        e.location = (k - 1) * n_sub + j;
        MF_CALL_GOTO(mf_pattern_add_effect(q, &e));
      }
      continue;
    }
    if (mf_effect_find(e.name) && mf_effect_find(e.name)->id == MF_EFFECT_PATCH_MAGNETIZATION) e.location *= n_sub;
    MF_CALL_GOTO(mf_pattern_add_effect(q, &e));
  }
  MF_CHECK_GOTO(mf_pattern_n_patches(q) == np + nc * (n_sub - 1), MF_ERR_INTERNAL, "finer MEK: %d patches, expected %d",
                mf_pattern_n_patches(q), np + nc * (n_sub - 1));
  MF_CALL_GOTO(mf_model_create(q, &opt, &m));
  mf_mek_of(m)->fx.beta *= (double)n_sub * n_sub;  /* sum_j 1/4 (n k) beta' (D/n)^4 = 1/4 k beta D^4 */
  {
    dctx c;
    mf_design_target *ts = NULL;
    MF_CALL_GOTO(ctx_init(&c, p, t, nt, mo, &ts));
    err = mf_model_solve(m, c.Bs, c.nB, NULL, NULL, &r);
    if (!err)
      for (int jt = 0; jt < nt; ++jt) {
        int row = -1;
        for (int s = 0; s < c.nB; ++s)
          if (fabs(c.Bs[s] - t[jt].B) <= 1e-12 * fabs(t[jt].B)) row = s;
        double f = 0.0;
        for (int j = 1; j <= n_sub; ++j)
          f += fold_of(m, r->state + (size_t)row * (size_t)mf_model_n_state(m), (t[jt].crease - 1) * n_sub + j);
        fold[jt] = f;
      }
    mf_free(ts);
    ctx_free(&c);
  }
done:
  mf_free(Bs);
  mf_free(cr);
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&q);
  return err;
}

/* ---------------------------------------------------------------- output pattern */

/* A copy of p without its crease labels (the model has no label setter). */
static int copy_without_labels(const mf_pattern *p, mf_pattern **out) {
  int err = 0;
  mf_pattern *q = NULL;
  double mpu = 1e-3, g[2];
  int gl = 0;
  MF_CALL_GOTO(mf_pattern_create(&q));
  MF_CALL_GOTO(mf_pattern_set_source(q, mf_pattern_source(p)));
  MF_CALL_GOTO(mf_pattern_set_name(q, mf_pattern_name(p)));
  const char *u = mf_pattern_units(p, &mpu);
  MF_CALL_GOTO(mf_pattern_set_units(q, u, mpu));
  for (int i = 0; i < mf_pattern_n_materials(p); ++i) MF_CALL_GOTO(mf_pattern_add_material(q, mf_pattern_material(p, i), NULL));
  MF_CALL_GOTO(mf_pattern_set_strip(q, mf_pattern_strip(p)));
  for (int i = 0; i < mf_pattern_n_patches(p); ++i) MF_CALL_GOTO(mf_pattern_add_patch(q, mf_pattern_patch(p, i)));
  MF_CALL_GOTO(mf_pattern_set_supports(q, mf_pattern_supports(p)));
  const mf_field *f = mf_pattern_field(p);
  MF_CALL_GOTO(mf_pattern_set_field(q, f->direction, f->values, f->n_values, f->line));
  if (mf_pattern_gravity(p, g, &gl)) MF_CALL_GOTO(mf_pattern_set_gravity(q, g, gl));
  for (int i = 0; i < mf_pattern_n_effects(p); ++i) MF_CALL_GOTO(mf_pattern_add_effect(q, mf_pattern_effect(p, i)));
  *out = q;
  q = NULL;
done:
  mf_pattern_destroy(&q);
  return err;
}

/* Every target field made a row of `magfold simulate` (the field values extended when needed). */
int mf_design_add_target_fields(mf_pattern *q, const mf_design_target *t, int nt) {
  int err = 0, missing = 0, n = 0;
  double *vals = NULL;
  const mf_field *f = mf_pattern_field(q);
  for (int j = 0; j < nt; ++j) {
    int found = 0;
    for (int i = 0; i < f->n_values; ++i) found |= fabs(f->values[i] - t[j].B) <= 1e-12 * t[j].B;
    missing += !found;
  }
  if (!missing) return 0;
  MF_MALLOC_GOTO(vals, f->n_values + nt, double);
  if (field_monotone(f)) for (int i = 0; i < f->n_values; ++i) vals[n++] = f->values[i];
  for (int j = 0; j < nt; ++j) vals[n++] = t[j].B;
  qsort(vals, (size_t)n, sizeof(double), cmp_double);
  int u = 0;
  for (int i = 0; i < n; ++i)
    if (u == 0 || vals[i] - vals[u - 1] > 1e-12 * fabs(vals[n - 1])) vals[u++] = vals[i];
  if (mf_pattern_sheet(q)) {
    double dir3[3] = {f->direction3[0], f->direction3[1], f->direction3[2]};
    MF_CALL_GOTO(mf_pattern_set_field3(q, dir3, vals, u, f->line));
  } else {
    double dir[2] = {f->direction[0], f->direction[1]};
    MF_CALL_GOTO(mf_pattern_set_field(q, dir, vals, u, f->line));
  }
done:
  mf_free(vals);
  return err;
}

/* The designed pattern: patches at x; labels kept unless relabel (then a targeted crease takes the
 * M/V sense it folds to, each change of a label listed in R->relabelled); each targeted crease's
 * target with its field (none for a soft target or one against a kept label); field values
 * including every target field. */
static int output_pattern(dctx *c, const double *x, const double *achieved, int relabel, mf_design_result *R,
                          mf_pattern **out) {
  int err = 0, nc = 0;
  mf_pattern *d = NULL, *q = NULL;
  mf_crease *cr = NULL;
  MF_CALL_GOTO(make_pattern(c, x, &d));
  MF_CALL_GOTO(copy_without_labels(d, &q));
  MF_CALL_GOTO(mf_pattern_creases(q, &cr, &nc));
  static const char *const an[] = {"none", "valley", "mountain", "flat"};
  for (int k = 1; k <= nc; ++k) {
    const mf_crease_label *old = mf_pattern_find_crease_label(c->base, k);
    int last = -1;
    for (int j = 0; j < c->nt; ++j)
      if (c->t[j].crease == k) last = j;
    if (!old && last < 0) continue;
    mf_crease_label l;
    memset(&l, 0, sizeof l);
    if (old) l = *old;
    l.index = k;
    l.target = old ? old->target : NAN;
    if (last >= 0 && (R->label_conflict[last] || c->t[last].tol > 0)) last = -1;  /* a kept label, a soft target:
                                                                                      the old target stays */
    if (last >= 0) {
      mf_assignment was = l.assignment;
      if (relabel && fabs(achieved[last]) >= 1e-3)                     /* --free labels: the sense it folds */
        l.assignment = achieved[last] > 0 ? MF_ASSIGN_VALLEY : MF_ASSIGN_MOUNTAIN;
      if (was != MF_ASSIGN_NONE && was != l.assignment)
        snprintf(R->relabelled[R->n_relabelled++], 64, "crease %d: %s -> %s", k, an[was], an[l.assignment]);
      l.target = c->t[last].angle;                                      /* the target at the largest field, */
      l.target_field = c->t[last].B;                                    /* with that field */
    }
    if (l.assignment == MF_ASSIGN_NONE && isnan(l.target)) continue;
    MF_CALL_GOTO(mf_pattern_add_crease_label(q, &l));
  }
  MF_CALL_GOTO(mf_design_add_target_fields(q, c->t, c->nt));
  *out = q;
  q = NULL;
done:
  mf_free(cr);
  mf_pattern_destroy(&d);
  mf_pattern_destroy(&q);
  return err;
}

/* Folds at the targets when the pattern is simulated as `magfold simulate` does: the pattern's
 * own field values from rest, rows picked by field. */
int mf_design_finish(mf_design_result *R, int rc_sens, const mf_design_target *t, int nt, int nv, double accept) {
  if (rc_sens == MF_ERR_SOLVER) {                            /* at a fold point: no sensitivity */
    mf_error_clear();
    for (int k = 0; k < nt * nv; ++k) R->sens[k] = NAN;
  } else if (rc_sens) return rc_sens;
  R->max_error = 0.0;
  for (int j = 0; j < nt; ++j) R->max_error = fmax(R->max_error, mf_design_error(&t[j], R->achieved[j]));
  R->reached = R->max_error <= accept && R->n_label_conflicts == 0;
  return 0;
}

double mf_design_round(double x, double prec, double mpu) {
  if (!(prec > 0) || !(mpu > 0) || !isfinite(x)) return x;
  double step = prec / mpu;                                          /* in the file's units */
  int nd = 0;
  while (nd < 12 && fabs(step * pow(10.0, nd) - nearbyint(step * pow(10.0, nd))) > 1e-9 * step * pow(10.0, nd)) nd++;
  char b[64];
  snprintf(b, sizeof b, "%.*f", nd, nearbyint(x / prec) * step);     /* the decimals the file will hold */
  double v = strtod(b, NULL);
  return (v == 0.0 ? 0.0 : v) * mpu;                                 /* as the reader scales them; no -0 */
}

int mf_design_label_conflicts(const mf_design_target *t, int nt, const int *sense, int *conflict) {
  int n = 0;
  for (int j = 0; j < nt; ++j) {
    int s = sense[j];
    conflict[j] = (s > 0 && t[j].angle < 0) || (s < 0 && t[j].angle > 0);
    n += conflict[j];
  }
  return n;
}

int mf_design_wrong_sense(mf_design_result *R, const mf_design_target *t, int nt, unsigned free_bits, char *buf,
                          size_t n) {
  int k = -1;
  for (int j = 0; j < nt; ++j)
    if (!R->label_conflict[j] && !(t[j].tol > 0) && R->achieved[j] * t[j].angle < 0 &&
        fabs(R->achieved[j] - t[j].angle) > 0)
      if (k < 0 || fabs(R->achieved[j] - t[j].angle) > fabs(R->achieved[k] - t[k].angle)) k = j;
  if (k < 0) return 0;
  if (free_bits & MF_DESIGN_FREE_POLARITY)
    snprintf(buf, n, "fold%d folds %+.3f deg at %g mT but its target is %+.3f deg: no polarity tried folds it that way",
             t[k].crease, R->achieved[k] * RAD2DEG, t[k].B * 1e3, t[k].angle * RAD2DEG);
  else
    snprintf(buf, n, "fold%d folds %+.3f deg at %g mT but its target is %+.3f deg: the wrong sign for the current "
             "polarity (no place or length of the patches reverses it); try --free polarity", t[k].crease,
             R->achieved[k] * RAD2DEG, t[k].B * 1e3, t[k].angle * RAD2DEG);
  return 1;
}

int mf_design_simulate_check(const mf_pattern *p, const mf_model_options *mo, const mf_design_target *t, int nt,
                             double *fold) {
  int err = 0;
  mf_model *m = NULL;
  mf_result *r = NULL;
  const mf_field *f = mf_pattern_field(p);
  MF_CALL_GOTO(mf_model_create(p, mo, &m));
  MF_CALL_GOTO(mf_model_solve(m, f->values, f->n_values, NULL, NULL, &r));
  for (int j = 0; j < nt; ++j) {
    int row = -1;
    for (int i = 0; i < r->n_rows && row < 0; ++i)
      if (fabs(r->B[i] - t[j].B) <= 1e-12 * t[j].B) row = i;
    MF_CHECK_GOTO(row >= 0, MF_ERR_INTERNAL, "design: field %g mT missing from the output sweep", t[j].B * 1e3);
    fold[j] = r->fold[row * r->n_creases + t[j].crease - 1];
  }
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  return err;
}

/* ---------------------------------------------------------------- the driver */

/* x (m, [nv]) rounded to multiples of prec (mpu: the file's m per unit) keeping the linear
 * constraints C (rows over y = x in mm): a coordinate whose rounding breaks a row is rounded the
 * other way. Returns 1; 0 when no such choice is found (the continuous design stays). */
static int round_feasible(const mf_design_lincon *C, int nv, double prec, double mpu, double *x) {
  double y[2 * MAX_PATCHES], x0[2 * MAX_PATCHES];
  memcpy(x0, x, (size_t)nv * sizeof *x);
  for (int v = 0; v < nv; ++v) x[v] = mf_design_round(x0[v], prec, mpu);
  for (int pass = 0; pass < 4 * nv + 4; ++pass) {
    int bad = -1;
    for (int v = 0; v < nv; ++v) y[v] = x[v] * 1e3;
    for (int i = 0; i < C->m && bad < 0; ++i)
      if (mf_design_lincon_slack(C, i, y) < -1e-9 * (1.0 + fabs(C->b[i]))) bad = i;
    if (bad < 0) return 1;
    int moved = 0;
    for (int v = 0; v < nv && !moved; ++v) {                        /* the row's variables, moved a step its way */
      double a = C->A[bad * C->nv + v];
      if (a == 0.0) continue;
      double down = a > 0 ? 1.0 : -1.0, t = x[v] - down * prec;
      double cand = mf_design_round(t, prec, mpu);
      if (fabs(cand - x0[v]) < 1.5 * prec) { x[v] = cand; moved = 1; }
    }
    if (!moved) break;
  }
  memcpy(x, x0, (size_t)nv * sizeof *x);
  return 0;
}

/* The rounded design x (m, on the grid of prec) improved on the grid: each start and length tried one
 * step either way, kept when the cost drops and the constraints hold, until no step helps (at most
 * 4 passes; a few sweeps per variable). fold [nt] workspace. */
static int polish_on_grid(dctx *c, const mf_design_lincon *C, double mpu, double prec, double *x, double *fold) {
  int nv = c->nv, rc;
  double y[2 * MAX_PATCHES], cost;
  rc = evaluate(c, x, fold, NULL, NULL);
  if (rc == MF_ERR_SOLVER) { mf_error_clear(); return 0; }
  MF_CALL(rc);
  cost = mf_design_cost(c->nt, fold, c->t, NULL);
  for (int pass = 0; pass < 4; ++pass) {
    int improved = 0;
    for (int v = 0; v < nv; ++v)
      for (int sg = -1; sg <= 1; sg += 2) {
        double keep = x[v];
        x[v] = mf_design_round(keep + sg * prec, prec, mpu);
        int ok = 1;
        for (int u = 0; u < nv; ++u) y[u] = x[u] * 1e3;
        for (int i = 0; i < C->m && ok; ++i) ok = mf_design_lincon_slack(C, i, y) >= -1e-9 * (1.0 + fabs(C->b[i]));
        double ct = INFINITY;
        if (ok) {
          rc = evaluate(c, x, fold, NULL, NULL);
          if (rc == MF_ERR_SOLVER) mf_error_clear();
          else MF_CALL(rc);
          if (rc == 0) ct = mf_design_cost(c->nt, fold, c->t, NULL);
        }
        if (ct < cost * (1 - 1e-12)) { cost = ct; improved = 1; }
        else x[v] = keep;
      }
    if (!improved) break;
  }
  return 0;
}

/* Make y (mm) feasible: lengths clipped, total shrunk to fit, creases pushed apart. */
static int project_feasible(int np, double *y, double L, double w, double lmin, double lmax, const char *src) {
  double need = np * (w + lmin);
  MF_CHECK(need <= L * (1 + 1e-12), MF_ERR_INPUT,
           "%s: %d patches of at least %g mm with creases of at least %g mm need %g mm; the strip is %g mm", src, np, lmin, w,
           need, L);
  double tot = np * w;
  for (int i = 0; i < np; ++i) { y[2 * i + 1] = fmin(fmax(y[2 * i + 1], lmin), lmax); tot += y[2 * i + 1]; }
  if (tot > L) {
    double excess = 0.0;
    for (int i = 0; i < np; ++i) excess += y[2 * i + 1] - lmin;
    double f = excess > 0 ? fmax(0.0, 1.0 - (tot - L) / excess) * (1 - 1e-12) : 0.0;
    for (int i = 0; i < np; ++i) y[2 * i + 1] = lmin + (y[2 * i + 1] - lmin) * f;
  }
  double prev = 0.0;
  for (int i = 0; i < np; ++i) { y[2 * i] = fmax(y[2 * i], prev + w); prev = y[2 * i] + y[2 * i + 1]; }
  double next = L;
  for (int i = np - 1; i >= 0; --i) { y[2 * i] = fmin(y[2 * i], next - y[2 * i + 1]); next = y[2 * i] - w; }
  return 0;
}

typedef struct { double cost; int sign[MAX_PATCHES]; } cand;

static int cmp_cand(const void *a, const void *b) {
  double x = ((const cand *)a)->cost, y = ((const cand *)b)->cost;
  return x < y ? -1 : x > y;
}

int mf_design(const mf_pattern *p, const mf_design_target *t, int nt, const mf_design_options *opt,
              mf_design_result **out) {
  int err = 0, nc = 0;
  dctx c;
  lmctx L;
  mf_design_options o;
  mf_design_target *ts = NULL;
  mf_design_result *R = NULL;
  mf_crease *cr = NULL;
  cand *cands = NULL;
  double *y = NULL, *ybest = NULL, *x = NULL, *fold = NULL, *J = NULL, *gv = NULL;
  int *isact = NULL, *isblk = NULL, *signs = NULL;
  mf_model *m = NULL;
  mf_result *res = NULL;
  int best_sign[MAX_PATCHES], best_face[MAX_PATCHES];
  memset(&c, 0, sizeof c);
  memset(&L, 0, sizeof L);
  MF_CHECK(p && out, MF_ERR_USAGE, "mf_design: NULL argument");
  *out = NULL;
  if (mf_pattern_sheet(p)) return mf_design_sheet(p, t, nt, opt, out);
  if (opt) o = *opt; else mf_design_options_default(&o);
  if (o.tol <= 0) o.tol = 0.001 / RAD2DEG;
  if (o.accept <= 0) o.accept = 0.2 / RAD2DEG;
  if (o.max_iter <= 0) o.max_iter = 80;
  if (o.max_starts <= 0) o.max_starts = 4;
  MF_CALL_GOTO(ctx_init(&c, p, t, nt, o.model.max_iter ? &o.model : NULL, &ts));
  int np = c.np, nv = c.nv;
  const mf_strip *st = mf_pattern_strip(p);
  double Lmm = st->length * 1e3;
  /* bounds */
  MF_CALL_GOTO(mf_pattern_creases(p, &cr, &nc));
  double wmin = INFINITY, lshort = INFINITY, llong = 0.0;
  for (int k = 0; k < nc; ++k) wmin = fmin(wmin, cr[k].length);
  for (int i = 0; i < np; ++i) { lshort = fmin(lshort, c.patch0[i].length); llong = fmax(llong, c.patch0[i].length); }
  double w = o.min_crease >= 0 ? o.min_crease : fmax(wmin, MF_MIN_CREASE_DEFAULT);
  double lmin = o.len_min > 0 ? o.len_min : 0.5 * lshort;
  double lmax = o.len_max > 0 ? o.len_max : fmin(1.5 * llong, st->length);
  MF_CHECK_GOTO(lmin <= lmax, MF_ERR_INPUT, "--length %g:%g mm: the minimum exceeds the maximum", lmin * 1e3, lmax * 1e3);
  L.o = &o;
  L.L_mm = Lmm; L.w_mm = w * 1e3; L.lmin_mm = lmin * 1e3; L.lmax_mm = lmax * 1e3;
  MF_CALL_GOTO(lincon_build(np, Lmm, L.w_mm, L.lmin_mm, L.lmax_mm, &L.C));

  MF_MALLOC_GOTO(R, 1, mf_design_result);
  R->n_targets = nt;
  R->n_patches = np;
  R->n_vars = nv;
  R->min_crease = w; R->len_min = lmin; R->len_max = lmax;
  MF_MALLOC_GOTO(R->targets, nt, mf_design_target);
  memcpy(R->targets, ts, (size_t)nt * sizeof *ts);
  MF_MALLOC_GOTO(R->initial, nt, double);
  MF_MALLOC_GOTO(R->achieved, nt, double);
  MF_MALLOC_GOTO(R->verify, nt, double);
  MF_MALLOC_GOTO(R->var_name, nv, name32);
  MF_MALLOC_GOTO(R->x0, nv, double);
  MF_MALLOC_GOTO(R->x, nv, double);
  MF_MALLOC_GOTO(R->sens, (size_t)nt * (size_t)nv, double);
  MF_MALLOC_GOTO(R->flipped, np, int);
  MF_MALLOC_GOTO(R->face, np, int);
  MF_MALLOC_GOTO(R->face_changed, np, int);
  R->label_conflict = mf_calloc((size_t)nt, sizeof *R->label_conflict);
  R->relabelled = mf_calloc((size_t)nc + 1, sizeof *R->relabelled);
  MF_CHECK_GOTO(R->label_conflict && R->relabelled, MF_ERR_MEMORY, "out of memory for %d targets", nt);
  /* kept M/V labels (no MF_DESIGN_FREE_LABELS): a target of the other sense is not designed for */
  if (!(o.free & MF_DESIGN_FREE_LABELS)) {
    int sense[4096];
    MF_CHECK_GOTO(nt <= 4096, MF_ERR_INPUT, "%s: %d targets; design handles at most 4096", mf_pattern_source(p), nt);
    for (int j = 0; j < nt; ++j) {
      const mf_crease_label *l = mf_pattern_find_crease_label(p, ts[j].crease);
      sense[j] = !l ? 0 : l->assignment == MF_ASSIGN_VALLEY ? 1 : l->assignment == MF_ASSIGN_MOUNTAIN ? -1 : 0;
    }
    R->n_label_conflicts = mf_design_label_conflicts(ts, nt, sense, R->label_conflict);
    for (int j = 0; j < nt; ++j)
      if (R->label_conflict[j]) ts[j].tol = INFINITY;                /* never pulls: not designed for */
  }
  MF_MALLOC_GOTO(y, nv, double);
  MF_MALLOC_GOTO(ybest, nv, double);
  MF_MALLOC_GOTO(x, nv, double);
  MF_MALLOC_GOTO(fold, nt, double);
  for (int i = 0; i < np; ++i) {
    snprintf(R->var_name[2 * i], 32, "at%d", i + 1);
    snprintf(R->var_name[2 * i + 1], 32, "len%d", i + 1);
    x[2 * i] = c.patch0[i].at;
    x[2 * i + 1] = c.patch0[i].length;
  }
  /* the input as written */
  int rc = evaluate(&c, x, R->initial, NULL, NULL);
  if (rc == MF_ERR_SOLVER) { mf_error_clear(); for (int j = 0; j < nt; ++j) R->initial[j] = NAN; }
  else MF_CALL_GOTO(rc);
  for (int v = 0; v < nv; ++v) y[v] = x[v] * 1e3;
  MF_CALL_GOTO(project_feasible(np, y, Lmm, L.w_mm, L.lmin_mm, L.lmax_mm, mf_pattern_source(p)));
  for (int v = 0; v < nv; ++v) R->x0[v] = y[v] * 1e-3;

  /* polarity candidates, ranked by the cost at the start layout */
  int ncand = 1;
  MF_CALL_GOTO(mf_design_polarity_candidates(np, (o.free & MF_DESIGN_FREE_POLARITY) != 0, &signs, &ncand));
  MF_MALLOC_GOTO(cands, ncand, cand);
  for (int k = 0; k < ncand; ++k) {
    memcpy(cands[k].sign, signs + k * MAX_PATCHES, sizeof cands[k].sign);
    memcpy(c.sign, cands[k].sign, sizeof c.sign);
    rc = evaluate(&c, R->x0, fold, NULL, NULL);
    if (rc == MF_ERR_SOLVER) { mf_error_clear(); cands[k].cost = INFINITY; continue; }
    MF_CALL_GOTO(rc);
    cands[k].cost = mf_design_cost(nt, fold, c.t, NULL) * (k == 0 ? 1.0 - 1e-9 : 1.0);  /* ties: keep the input */
  }
  qsort(cands, (size_t)ncand, sizeof *cands, cmp_cand);
  double best = INFINITY;
  for (int i = 0; i < np; ++i) { best_sign[i] = 1; best_face[i] = c.face[i]; }
  memcpy(ybest, y, (size_t)nv * sizeof *y);
  int nstart = ncand < o.max_starts ? ncand : o.max_starts;
  for (int k = 0; k < nstart; ++k) {
    if (!isfinite(cands[k].cost) && k > 0) break;
    memcpy(c.sign, cands[k].sign, sizeof c.sign);
    for (int v = 0; v < nv; ++v) y[v] = R->x0[v] * 1e3;
    double cost;
    MF_CALL_GOTO(lm_run(&c, &L, y, &cost));
    R->starts++;
    if (cost < best) {
      best = cost;
      memcpy(best_sign, c.sign, sizeof best_sign);
      memcpy(ybest, y, (size_t)nv * sizeof *y);
    }
    if (sqrt(2.0 * best) < o.tol * RAD2DEG) break;
  }
  memcpy(c.sign, best_sign, sizeof c.sign);
  /* faces: one flip at a time, kept when it helps */
  if (o.free & MF_DESIGN_FREE_FACE) {
    for (int i = 0; i < np && mf_design_max_abs(1, &best) > 0; ++i) {
      if (sqrt(2.0 * best) <= o.tol * RAD2DEG) break;
      c.face[i] = 1 - c.face[i];
      memcpy(y, ybest, (size_t)nv * sizeof *y);
      double cost;
      MF_CALL_GOTO(lm_run(&c, &L, y, &cost));
      R->starts++;
      if (cost < best * (1 - 1e-6)) { best = cost; memcpy(ybest, y, (size_t)nv * sizeof *y); }
      else c.face[i] = 1 - c.face[i];
    }
  }
  memcpy(best_face, c.face, sizeof best_face);
  MF_CHECK_GOTO(isfinite(best), MF_ERR_SOLVER, "%s: no equilibrium could be followed to %g mT for any start design",
                mf_pattern_source(p), c.t[nt - 1].B * 1e3);

  /* the final design, rounded to the fabrication precision: folds, sensitivities, constraints */
  for (int v = 0; v < nv; ++v) { R->x[v] = ybest[v] * 1e-3; }
  MF_CALL_GOTO(evaluate(&c, R->x, R->achieved, NULL, NULL));
  R->max_error_unrounded = 0.0;
  for (int j = 0; j < nt; ++j)
    R->max_error_unrounded = fmax(R->max_error_unrounded, mf_design_error(&c.t[j], R->achieved[j]));
  R->precision = o.precision > 0 ? o.precision : 0.0;
  if (R->precision > 0) {
    double mpu = 1e-3;
    mf_pattern_units(p, &mpu);
    if (!round_feasible(&L.C, nv, R->precision, mpu, R->x)) R->precision = 0.0;
    else MF_CALL_GOTO(polish_on_grid(&c, &L.C, mpu, R->precision, R->x, fold));
    for (int v = 0; v < nv; ++v) ybest[v] = R->x[v] * 1e3;
  }
  MF_CALL_GOTO(evaluate(&c, R->x, R->achieved, &m, &res));
  MF_CALL_GOTO(mf_design_finish(R, ift_jacobian(&c, R->x, m, res, R->sens), c.t, nt, nv, o.accept));
  for (int i = 0; i < np; ++i) {
    R->flipped[i] = best_sign[i] < 0;
    R->face[i] = best_face[i];
    R->face_changed[i] = best_face[i] != (int)c.patch0[i].face;
  }
  MF_MALLOC_GOTO(R->active, L.C.m, phrase160);
  MF_MALLOC_GOTO(R->active_blocks, L.C.m, int);
  /* which active constraints hold the targets back */
  MF_MALLOC_GOTO(J, (size_t)nt * (size_t)nv, double);
  MF_MALLOC_GOTO(gv, nt, double);
  MF_MALLOC_GOTO(isact, L.C.m, int);
  MF_MALLOC_GOTO(isblk, L.C.m, int);
  for (int k = 0; k < nt * nv; ++k) J[k] = R->sens[k] * RAD2DEG * 1e-3;
  mf_design_cost(nt, R->achieved, c.t, gv);                            /* residuals: soft bands, kept labels */
  MF_CALL_GOTO(mf_design_blocking(&L.C, nt, J, gv, ybest, 1e-7 * Lmm, R->reached, isact, isblk));
  int nblock = 0;
  for (int i = 0; i < L.C.m; ++i) {
    if (!isact[i]) continue;
    con_phrase(&L.C, i, L.w_mm, L.lmin_mm, L.lmax_mm, R->active[R->n_active], 160);
    R->active_blocks[R->n_active] = isblk[i];
    nblock += isblk[i];
    R->n_active++;
  }
  if (!R->reached) {
    R->blocking[0] = '\0';
    if (mf_design_wrong_sense(R, c.t, nt, o.free, R->blocking, sizeof R->blocking)) {
      /* the sign is the cause: a layout constraint cannot be what holds it back */
    } else if (R->max_error <= o.accept) {
      snprintf(R->blocking, sizeof R->blocking, "%s", R->n_label_conflicts == nt ? "no target is left to design for"
                                                                                : "every target the labels allow is reached");
    } else if (nblock) {
      mf_design_blocking_phrase(R);
    } else {
      snprintf(R->blocking, sizeof R->blocking,
               "no layout constraint is active: the field and moments cannot produce these folds with %s",
               (o.free & MF_DESIGN_FREE_POLARITY) ? "any polarity tried" : "the input's polarities");
    }
  }
  R->iterations = L.iterations;
  R->evaluations = c.evaluations;
  MF_CALL_GOTO(output_pattern(&c, R->x, R->achieved, (o.free & MF_DESIGN_FREE_LABELS) != 0, R, &R->pattern));
  MF_CALL_GOTO(mf_design_simulate_check(R->pattern, &c.mo, c.t, nt, fold));
  R->simulate_max_diff = 0.0;
  for (int j = 0; j < nt; ++j) R->simulate_max_diff = fmax(R->simulate_max_diff, fabs(fold[j] - R->achieved[j]));
  R->verify_sub = o.verify_sub;
  R->verify_max_diff = NAN;
  for (int j = 0; j < nt; ++j) R->verify[j] = NAN;
  if (o.verify_sub > 0) {
    rc = mf_design_verify_fine(R->pattern, c.t, nt, &c.mo, o.verify_sub, R->verify);
    if (rc == MF_ERR_SOLVER) mf_error_clear();
    else MF_CALL_GOTO(rc);
    if (rc == 0) {
      R->verify_max_diff = 0.0;
      for (int j = 0; j < nt; ++j) R->verify_max_diff = fmax(R->verify_max_diff, fabs(R->verify[j] - R->achieved[j]));
    }
  }
  *out = R;
  R = NULL;
done:
  mf_design_result_destroy(&R);
  mf_result_destroy(&res);
  mf_model_destroy(&m);
  mf_design_lincon_free(&L.C);
  mf_free(cands);
  mf_free(cr);
  mf_free(ts);
  mf_free(y);
  mf_free(ybest);
  mf_free(x);
  mf_free(fold);
  mf_free(J);
  mf_free(gv);
  mf_free(isact);
  mf_free(isblk);
  mf_free(signs);
  ctx_free(&c);
  return err;
}

/* ---------------------------------------------------------------- crease layout -> patches */

int mf_design_from_assignment(const mf_pattern *strip, const mf_design_crease *cl, int n, const mf_assign_options *opt,
                              mf_pattern **out, double *fold_out, int *all_match) {
  int err = 0, mat = -1;
  mf_pattern *base = NULL, *q = NULL, *bestp = NULL;
  mf_model *m = NULL;
  mf_result *r = NULL;
  double *fold = NULL;
  mf_assign_options o;
  MF_CHECK(strip && cl && out && n >= 1, MF_ERR_USAGE, "mf_design_from_assignment: bad arguments");
  *out = NULL;
  if (all_match) *all_match = 0;
  if (opt) o = *opt; else mf_assign_options_default(&o);
  if (o.model.max_iter == 0) mf_model_options_default(&o.model);
  o.model.min_eig = 0;
  const char *src = mf_pattern_source(strip);
  const mf_strip *st = mf_pattern_strip(strip);
  MF_CHECK(st != NULL, MF_ERR_INPUT, "%s: the pattern has no strip", src);
  MF_CHECK(mf_pattern_n_patches(strip) == 0, MF_ERR_INPUT,
           "%s: --from-assignment takes a strip without patches (this one has %d); use plain design", src,
           mf_pattern_n_patches(strip));
  MF_CHECK(!mf_pattern_supports(strip)->clamp_end && !mf_pattern_supports(strip)->displace, MF_ERR_INPUT,
           "%s: --from-assignment supports a strip clamped at the start with a free end", src);
  MF_CHECK(n <= 14, MF_ERR_INPUT, "%s: %d creases; --from-assignment tries every polarity and handles at most 14", src, n);
  MF_CHECK(isfinite(o.B) && o.B > 0, MF_ERR_INPUT, "%s: --from-assignment needs a positive --field (got %g mT)", src,
           o.B * 1e3);
  mat = o.material;
  if (mat < 0)
    for (int i = 0; i < mf_pattern_n_materials(strip) && mat < 0; ++i)
      if (mf_pattern_material(strip, i)->remanence > 0) mat = i;
  MF_CHECK(mat >= 0 && mat < mf_pattern_n_materials(strip) && mf_pattern_material(strip, mat)->remanence > 0,
           MF_ERR_INPUT, "%s: --from-assignment needs a magnetic <material> (with remanence) for the patches", src);
  for (int k = 0; k < n; ++k) {
    MF_CHECK(cl[k].index == k + 1, MF_ERR_INPUT, "%s: crease %d is listed as index %d: give creases 1, 2, ... in order",
             src, k + 1, cl[k].index);
    MF_CHECK(cl[k].width > 0 && cl[k].at >= 0, MF_ERR_INPUT, "%s: <crease index=\"%d\"> at=%g width=%g mm: need at >= 0, width > 0",
             src, k + 1, cl[k].at * 1e3, cl[k].width * 1e3);
    double end = k + 1 < n ? cl[k + 1].at : st->length;
    MF_CHECK(cl[k].at + cl[k].width < end, MF_ERR_INPUT,
             "%s: <crease index=\"%d\"> ends at %g mm, leaving no room for a patch before %g mm", src, k + 1,
             (cl[k].at + cl[k].width) * 1e3, end * 1e3);
  }
  double th = o.patch_thickness > 0 ? o.patch_thickness : st->thickness, mpu = 1e-3;
  mf_pattern_units(strip, &mpu);
  const double *bd = mf_pattern_field(strip)->direction;
  double e[2] = {bd[1], -bd[0] + 0.0};                    /* perpendicular to the field: largest torque at rest */
  MF_CALL_GOTO(copy_without_labels(strip, &base));
  for (int k = 0; k < n; ++k) {
    mf_crease_label l;
    memset(&l, 0, sizeof l);
    l.index = k + 1;
    l.assignment = cl[k].assignment;
    l.target = cl[k].target;
    if (l.assignment != MF_ASSIGN_NONE || !isnan(l.target)) MF_CALL_GOTO(mf_pattern_add_crease_label(base, &l));
  }
  MF_MALLOC_GOTO(fold, n, double);
  double best = -INFINITY;
  for (int combo = 0; combo < (1 << n); ++combo) {
    MF_CALL_GOTO(mf_pattern_clone(base, &q));
    for (int k = 0; k < n; ++k) {
      mf_patch pa;
      memset(&pa, 0, sizeof pa);
      double end = k + 1 < n ? cl[k + 1].at : st->length;
      pa.at = mf_design_round(cl[k].at + cl[k].width, o.precision, mpu);    /* no 11.999999999999996 */
      pa.length = mf_design_round(end - pa.at, o.precision, mpu);
      if (pa.at + pa.length > end + 1e-9 * st->length)                     /* rounded past the next crease */
        pa.length = mf_design_round(end - pa.at - o.precision, o.precision, mpu);
      pa.thickness = th;
      pa.face = MF_FACE_TOP;
      pa.material = mat;
      double sg = ((combo >> k) & 1) ? -1.0 : 1.0;
      pa.magnetization[0] = sg * e[0] + 0.0;               /* no -0 */
      pa.magnetization[1] = sg * e[1] + 0.0;
      MF_CALL_GOTO(mf_pattern_add_patch(q, &pa));
    }
    double Bs[1] = {o.B};
    MF_CALL_GOTO(mf_model_create(q, &o.model, &m));
    int rc = mf_model_solve(m, Bs, 1, NULL, NULL, &r);
    if (rc == 0) {
      /* score: smallest signed margin over the labelled creases (targets count by their sign) */
      double score = INFINITY, dev = 0.0;
      for (int k = 0; k < n; ++k) {
        double f = r->fold[k];
        int want = cl[k].assignment == MF_ASSIGN_VALLEY ? 1 : cl[k].assignment == MF_ASSIGN_MOUNTAIN ? -1 : 0;
        if (!want && !isnan(cl[k].target)) want = cl[k].target > 0 ? 1 : -1;
        if (want) score = fmin(score, want * f);
        if (!isnan(cl[k].target)) dev += fabs(f - cl[k].target);
      }
      if (!isfinite(score)) score = 0.0;
      score -= 1e-3 * dev;                                 /* among equal margins, nearer the targets */
      if (score > best) {
        best = score;
        mf_pattern_destroy(&bestp);
        bestp = q;
        q = NULL;
        for (int k = 0; k < n; ++k) fold[k] = r->fold[k];
      }
    } else if (rc == MF_ERR_SOLVER) mf_error_clear();
    else { err = rc; goto done; }
    mf_result_destroy(&r);
    mf_model_destroy(&m);
    mf_pattern_destroy(&q);
  }
  MF_CHECK_GOTO(bestp != NULL, MF_ERR_SOLVER, "%s: no polarity combination has an equilibrium at %g mT", src, o.B * 1e3);
  if (all_match) {
    int ok = 1;
    for (int k = 0; k < n; ++k) {
      int want = cl[k].assignment == MF_ASSIGN_VALLEY ? 1 : cl[k].assignment == MF_ASSIGN_MOUNTAIN ? -1 : 0;
      if (!want && !isnan(cl[k].target)) want = cl[k].target > 0 ? 1 : -1;
      if (want && want * fold[k] < o.margin) ok = 0;
    }
    *all_match = ok;
  }
  if (fold_out) memcpy(fold_out, fold, (size_t)n * sizeof *fold_out);
  *out = bestp;
  bestp = NULL;
done:
  mf_free(fold);
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&q);
  mf_pattern_destroy(&bestp);
  mf_pattern_destroy(&base);
  return err;
}
