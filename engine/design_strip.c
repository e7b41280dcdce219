/* The strip designer (docs/design.md): projected Levenberg-Marquardt on patch starts and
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
    if (mf_mek_sens_factor(m, c->Bs[s], r->state + (size_t)s * (size_t)n, lam + (size_t)s * MF_MAX_CON, S) != 0)
      MF_FAIL_GOTO(MF_ERR_SOLVER, "design: %s", mf_error_last()->msg);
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

/* ---------------------------------------------------------------- Levenberg-Marquardt */

typedef struct {
  double L_mm, w_mm, lmin_mm, lmax_mm;
  mf_design_lincon C;
  const mf_design_options *o;
  int iterations;
} lmctx;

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

/* ---------------------------------------------------------------- setup */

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

/* One strip design (mf_design_strip): the problem (c), the optimiser's constraints (L), the
 * starts, the final design's model and the result being built; strip_done frees it. */
typedef struct {
  const mf_pattern *p;
  dctx c;
  lmctx L;
  mf_design_options o;
  mf_design_target *ts;            /* the targets sorted (c.t); a label conflict's tol made INFINITY */
  mf_crease *cr;                   /* [nc] the input's creases */
  int nc;
  double Lmm;                      /* mm: the strip's length */
  double w, lmin, lmax;            /* m: the narrowest crease, the shortest and longest patch */
  mf_design_result *R;
  double *y, *ybest, *x, *fold;    /* [nv] mm: a start, the best design; [nv] m: the input; [nt] rad */
  int *signs, ncand;               /* the polarity candidates [ncand * MAX_PATCHES] */
  cand *cands;                     /* [ncand] ranked by their cost at the start layout */
  double best;                     /* the best design's cost (deg^2) */
  int best_sign[MAX_PATCHES], best_face[MAX_PATCHES];
  mf_model *m;                     /* the final design's model and sweep */
  mf_result *res;
  double *J, *gv;                  /* [nt * nv] deg/mm, [nt] deg: the final design's sensitivities, residuals */
  int *isact, *isblk;              /* [L.C.m]: active rows, rows that hold a target back */
} strip_run;

static int strip_done(strip_run *s, int err) {
  mf_design_result_destroy(&s->R);
  mf_result_destroy(&s->res);
  mf_model_destroy(&s->m);
  mf_design_lincon_free(&s->L.C);
  mf_free(s->cands);
  mf_free(s->cr);
  mf_free(s->ts);
  mf_free(s->y);
  mf_free(s->ybest);
  mf_free(s->x);
  mf_free(s->fold);
  mf_free(s->J);
  mf_free(s->gv);
  mf_free(s->isact);
  mf_free(s->isblk);
  mf_free(s->signs);
  ctx_free(&s->c);
  return err;
}

/* The options completed, the problem's context, the bounds of the layout and its constraints. */
static int strip_setup(strip_run *s, const mf_pattern *p, const mf_design_target *t, int nt, const mf_design_options *opt) {
  mf_design_options *o = &s->o;
  dctx *c = &s->c;
  lmctx *L = &s->L;
  s->p = p;
  if (opt) *o = *opt; else mf_design_options_default(o);
  if (o->tol <= 0) o->tol = 0.001 / RAD2DEG;
  if (o->accept <= 0) o->accept = 0.2 / RAD2DEG;
  if (o->max_iter <= 0) o->max_iter = 80;
  if (o->max_starts <= 0) o->max_starts = 4;
  MF_CALL(ctx_init(c, p, t, nt, o->model.max_iter ? &o->model : NULL, &s->ts));
  int np = c->np;
  const mf_strip *st = mf_pattern_strip(p);
  s->Lmm = st->length * 1e3;
  MF_CALL(mf_pattern_creases(p, &s->cr, &s->nc));
  double wmin = INFINITY, lshort = INFINITY, llong = 0.0;
  for (int k = 0; k < s->nc; ++k) wmin = fmin(wmin, s->cr[k].length);
  for (int i = 0; i < np; ++i) { lshort = fmin(lshort, c->patch0[i].length); llong = fmax(llong, c->patch0[i].length); }
  s->w = o->min_crease >= 0 ? o->min_crease : fmax(wmin, MF_MIN_CREASE_DEFAULT);
  s->lmin = o->len_min > 0 ? o->len_min : 0.5 * lshort;
  s->lmax = o->len_max > 0 ? o->len_max : fmin(1.5 * llong, st->length);
  MF_CHECK(s->lmin <= s->lmax, MF_ERR_INPUT, "--length %g:%g mm: the minimum exceeds the maximum", s->lmin * 1e3,
           s->lmax * 1e3);
  L->o = o;
  L->L_mm = s->Lmm; L->w_mm = s->w * 1e3; L->lmin_mm = s->lmin * 1e3; L->lmax_mm = s->lmax * 1e3;
  MF_CALL(lincon_build(np, s->Lmm, L->w_mm, L->lmin_mm, L->lmax_mm, &L->C));
  return 0;
}

/* The result's arrays; with the labels kept, the targets against a label (never pulled). */
static int strip_result(strip_run *s) {
  int err = 0, nt = s->c.nt, np = s->c.np, nv = s->c.nv;
  mf_design_target *ts = s->ts;
  mf_design_result *R;
  MF_MALLOC_GOTO(s->R, 1, mf_design_result);
  R = s->R;
  R->n_targets = nt;
  R->n_patches = np;
  R->n_vars = nv;
  R->min_crease = s->w; R->len_min = s->lmin; R->len_max = s->lmax;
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
  R->relabelled = mf_calloc((size_t)s->nc + 1, sizeof *R->relabelled);
  MF_CHECK_GOTO(R->label_conflict && R->relabelled, MF_ERR_MEMORY, "out of memory for %d targets", nt);
  /* kept M/V labels (no MF_DESIGN_FREE_LABELS): a target of the other sense is not designed for */
  if (!(s->o.free & MF_DESIGN_FREE_LABELS)) {
    int sense[4096];
    MF_CHECK_GOTO(nt <= 4096, MF_ERR_INPUT, "%s: %d targets; design handles at most 4096", mf_pattern_source(s->p), nt);
    for (int j = 0; j < nt; ++j) {
      const mf_crease_label *l = mf_pattern_find_crease_label(s->p, ts[j].crease);
      sense[j] = !l ? 0 : l->assignment == MF_ASSIGN_VALLEY ? 1 : l->assignment == MF_ASSIGN_MOUNTAIN ? -1 : 0;
    }
    R->n_label_conflicts = mf_design_label_conflicts(ts, nt, sense, R->label_conflict);
    for (int j = 0; j < nt; ++j)
      if (R->label_conflict[j]) ts[j].tol = INFINITY;                /* never pulls: not designed for */
  }
done:
  return err;
}

/* The input's folds as written, and the start layout: the input made feasible (R->x0). */
static int strip_start(strip_run *s) {
  int err = 0, rc, np = s->c.np, nv = s->c.nv, nt = s->c.nt;
  mf_design_result *R = s->R;
  const lmctx *L = &s->L;
  MF_MALLOC_GOTO(s->y, nv, double);
  MF_MALLOC_GOTO(s->ybest, nv, double);
  MF_MALLOC_GOTO(s->x, nv, double);
  MF_MALLOC_GOTO(s->fold, nt, double);
  for (int i = 0; i < np; ++i) {
    snprintf(R->var_name[2 * i], 32, "at%d", i + 1);
    snprintf(R->var_name[2 * i + 1], 32, "len%d", i + 1);
    s->x[2 * i] = s->c.patch0[i].at;
    s->x[2 * i + 1] = s->c.patch0[i].length;
  }
  rc = evaluate(&s->c, s->x, R->initial, NULL, NULL);
  if (rc == MF_ERR_SOLVER) { mf_error_clear(); for (int j = 0; j < nt; ++j) R->initial[j] = NAN; }
  else MF_CALL_GOTO(rc);
  for (int v = 0; v < nv; ++v) s->y[v] = s->x[v] * 1e3;
  MF_CALL_GOTO(project_feasible(np, s->y, s->Lmm, L->w_mm, L->lmin_mm, L->lmax_mm, mf_pattern_source(s->p)));
  for (int v = 0; v < nv; ++v) R->x0[v] = s->y[v] * 1e-3;
done:
  return err;
}

/* Polarity candidates ranked by their cost at the start layout; an LM run from the best few
 * (o.max_starts): s->best, s->best_sign, s->ybest; c.sign left at the best. */
static int strip_polarity_starts(strip_run *s) {
  int err = 0, rc, np = s->c.np, nv = s->c.nv, nt = s->c.nt;
  dctx *c = &s->c;
  const mf_design_options *o = &s->o;
  mf_design_result *R = s->R;
  s->ncand = 1;
  MF_CALL_GOTO(mf_design_polarity_candidates(np, (o->free & MF_DESIGN_FREE_POLARITY) != 0, &s->signs, &s->ncand));
  MF_MALLOC_GOTO(s->cands, s->ncand, cand);
  cand *cands = s->cands;
  for (int k = 0; k < s->ncand; ++k) {
    memcpy(cands[k].sign, s->signs + k * MAX_PATCHES, sizeof cands[k].sign);
    memcpy(c->sign, cands[k].sign, sizeof c->sign);
    rc = evaluate(c, R->x0, s->fold, NULL, NULL);
    if (rc == MF_ERR_SOLVER) { mf_error_clear(); cands[k].cost = INFINITY; continue; }
    MF_CALL_GOTO(rc);
    cands[k].cost = mf_design_cost(nt, s->fold, c->t, NULL) * (k == 0 ? 1.0 - 1e-9 : 1.0);  /* ties: keep the input */
  }
  qsort(cands, (size_t)s->ncand, sizeof *cands, cmp_cand);
  s->best = INFINITY;
  for (int i = 0; i < np; ++i) { s->best_sign[i] = 1; s->best_face[i] = c->face[i]; }
  memcpy(s->ybest, s->y, (size_t)nv * sizeof *s->y);
  int nstart = s->ncand < o->max_starts ? s->ncand : o->max_starts;
  for (int k = 0; k < nstart; ++k) {
    if (!isfinite(cands[k].cost) && k > 0) break;
    memcpy(c->sign, cands[k].sign, sizeof c->sign);
    for (int v = 0; v < nv; ++v) s->y[v] = R->x0[v] * 1e3;
    double cost;
    MF_CALL_GOTO(lm_run(c, &s->L, s->y, &cost));
    R->starts++;
    if (cost < s->best) {
      s->best = cost;
      memcpy(s->best_sign, c->sign, sizeof s->best_sign);
      memcpy(s->ybest, s->y, (size_t)nv * sizeof *s->y);
    }
    if (sqrt(2.0 * s->best) < o->tol * RAD2DEG) break;
  }
  memcpy(c->sign, s->best_sign, sizeof c->sign);
done:
  return err;
}

/* With MF_DESIGN_FREE_FACE: each patch moved to the other face in turn, kept when the LM from the
 * best design does better; s->best_face the faces kept. */
static int strip_face_flips(strip_run *s) {
  int np = s->c.np, nv = s->c.nv;
  dctx *c = &s->c;
  const mf_design_options *o = &s->o;
  if (o->free & MF_DESIGN_FREE_FACE) {
    for (int i = 0; i < np && mf_design_max_abs(1, &s->best) > 0; ++i) {
      if (sqrt(2.0 * s->best) <= o->tol * RAD2DEG) break;
      c->face[i] = 1 - c->face[i];
      memcpy(s->y, s->ybest, (size_t)nv * sizeof *s->y);
      double cost;
      MF_CALL(lm_run(c, &s->L, s->y, &cost));
      s->R->starts++;
      if (cost < s->best * (1 - 1e-6)) { s->best = cost; memcpy(s->ybest, s->y, (size_t)nv * sizeof *s->y); }
      else c->face[i] = 1 - c->face[i];
    }
  }
  memcpy(s->best_face, c->face, sizeof s->best_face);
  return 0;
}

/* The final design, rounded to the fabrication precision: its folds, sensitivities, polarities
 * and faces. */
static int strip_final(strip_run *s) {
  int nt = s->c.nt, nv = s->c.nv, np = s->c.np;
  dctx *c = &s->c;
  mf_design_result *R = s->R;
  MF_CHECK(isfinite(s->best), MF_ERR_SOLVER, "%s: no equilibrium could be followed to %g mT for any start design",
           mf_pattern_source(s->p), c->t[nt - 1].B * 1e3);
  for (int v = 0; v < nv; ++v) { R->x[v] = s->ybest[v] * 1e-3; }
  MF_CALL(evaluate(c, R->x, R->achieved, NULL, NULL));
  R->max_error_unrounded = 0.0;
  for (int j = 0; j < nt; ++j)
    R->max_error_unrounded = fmax(R->max_error_unrounded, mf_design_error(&c->t[j], R->achieved[j]));
  R->precision = s->o.precision > 0 ? s->o.precision : 0.0;
  if (R->precision > 0) {
    double mpu = 1e-3;
    mf_pattern_units(s->p, &mpu);
    if (!round_feasible(&s->L.C, nv, R->precision, mpu, R->x)) R->precision = 0.0;
    else MF_CALL(polish_on_grid(c, &s->L.C, mpu, R->precision, R->x, s->fold));
    for (int v = 0; v < nv; ++v) s->ybest[v] = R->x[v] * 1e3;
  }
  MF_CALL(evaluate(c, R->x, R->achieved, &s->m, &s->res));
  MF_CALL(mf_design_finish(R, ift_jacobian(c, R->x, s->m, s->res, R->sens), c->t, nt, nv, s->o.accept));
  for (int i = 0; i < np; ++i) {
    R->flipped[i] = s->best_sign[i] < 0;
    R->face[i] = s->best_face[i];
    R->face_changed[i] = s->best_face[i] != (int)c->patch0[i].face;
  }
  return 0;
}

/* The active constraints, those that hold a target back, and R->blocking: why the targets are
 * not reached. */
static int strip_blocking(strip_run *s) {
  int err = 0, nt = s->c.nt, nv = s->c.nv, m = s->L.C.m;
  const mf_design_lincon *C = &s->L.C;
  const lmctx *L = &s->L;
  const mf_design_options *o = &s->o;
  mf_design_result *R = s->R;
  MF_MALLOC_GOTO(R->active, m, phrase160);
  MF_MALLOC_GOTO(R->active_blocks, m, int);
  MF_MALLOC_GOTO(s->J, (size_t)nt * (size_t)nv, double);
  MF_MALLOC_GOTO(s->gv, nt, double);
  MF_MALLOC_GOTO(s->isact, m, int);
  MF_MALLOC_GOTO(s->isblk, m, int);
  for (int k = 0; k < nt * nv; ++k) s->J[k] = R->sens[k] * RAD2DEG * 1e-3;
  mf_design_cost(nt, R->achieved, s->c.t, s->gv);                      /* residuals: soft bands, kept labels */
  MF_CALL_GOTO(mf_design_blocking(C, nt, s->J, s->gv, s->ybest, 1e-7 * s->Lmm, R->reached, s->isact, s->isblk));
  int nblock = 0;
  for (int i = 0; i < m; ++i) {
    if (!s->isact[i]) continue;
    con_phrase(C, i, L->w_mm, L->lmin_mm, L->lmax_mm, R->active[R->n_active], 160);
    R->active_blocks[R->n_active] = s->isblk[i];
    nblock += s->isblk[i];
    R->n_active++;
  }
  if (!R->reached) {
    R->blocking[0] = '\0';
    if (mf_design_wrong_sense(R, s->c.t, nt, o->free, R->blocking, sizeof R->blocking)) {
      /* the sign is the cause: a layout constraint cannot be what holds it back */
    } else if (R->max_error <= o->accept) {
      snprintf(R->blocking, sizeof R->blocking, "%s", R->n_label_conflicts == nt ? "no target is left to design for"
                                                                                : "every target the labels allow is reached");
    } else if (nblock) {
      mf_design_blocking_phrase(R);
    } else {
      snprintf(R->blocking, sizeof R->blocking,
               "no layout constraint is active: the field and moments cannot produce these folds with %s",
               (o->free & MF_DESIGN_FREE_POLARITY) ? "any polarity tried" : "the input's polarities");
    }
  }
done:
  return err;
}

/* The designed pattern, checked by `magfold simulate`'s sweep and by the finer MEK. */
static int strip_checks(strip_run *s) {
  int rc, nt = s->c.nt;
  dctx *c = &s->c;
  const mf_design_options *o = &s->o;
  mf_design_result *R = s->R;
  R->iterations = s->L.iterations;
  R->evaluations = c->evaluations;
  MF_CALL(output_pattern(c, R->x, R->achieved, (o->free & MF_DESIGN_FREE_LABELS) != 0, R, &R->pattern));
  MF_CALL(mf_design_simulate_check(R->pattern, &c->mo, c->t, nt, s->fold));
  R->simulate_max_diff = 0.0;
  for (int j = 0; j < nt; ++j) R->simulate_max_diff = fmax(R->simulate_max_diff, fabs(s->fold[j] - R->achieved[j]));
  R->verify_sub = o->verify_sub;
  R->verify_max_diff = NAN;
  for (int j = 0; j < nt; ++j) R->verify[j] = NAN;
  if (o->verify_sub > 0) {
    rc = mf_design_verify_fine(R->pattern, c->t, nt, &c->mo, o->verify_sub, R->verify);
    if (rc == MF_ERR_SOLVER) mf_error_clear();
    else MF_CALL(rc);
    if (rc == 0) {
      R->verify_max_diff = 0.0;
      for (int j = 0; j < nt; ++j) R->verify_max_diff = fmax(R->verify_max_diff, fabs(R->verify[j] - R->achieved[j]));
    }
  }
  return 0;
}

int mf_design_strip(const mf_pattern *p, const mf_design_target *t, int nt, const mf_design_options *opt,
                    mf_design_result **out) {
  int err = 0;
  strip_run s;
  memset(&s, 0, sizeof s);
  *out = NULL;
  MF_CALL_GOTO(strip_setup(&s, p, t, nt, opt));
  MF_CALL_GOTO(strip_result(&s));
  MF_CALL_GOTO(strip_start(&s));
  MF_CALL_GOTO(strip_polarity_starts(&s));
  MF_CALL_GOTO(strip_face_flips(&s));
  MF_CALL_GOTO(strip_final(&s));
  MF_CALL_GOTO(strip_blocking(&s));
  MF_CALL_GOTO(strip_checks(&s));
  *out = s.R;
  s.R = NULL;
done:
  return strip_done(&s, err);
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
