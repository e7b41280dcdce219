/* The pieces both designers share (design_internal.h): the sorted targets and their sweep, the
 * linear constraints, the convex QP of one projected Levenberg-Marquardt step and the LM loop
 * over the designer's evaluation and Jacobian callbacks, the "what holds a target back"
 * analysis, the polarity start candidates, and the figures of a final design (rounding, label
 * conflicts, wrong senses, the simulate check).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design_internal.h"
#include "mf_linalg.h"

#define RAD2DEG MF_DESIGN_RAD2DEG
#define MAX_PATCHES MF_DESIGN_MAX_PATCHES

/* ---------------------------------------------------------------- targets and their sweep */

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

/* ---------------------------------------------------------------- constraints */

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

/* ---------------------------------------------------------------- what holds a target back, starts */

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

/* ---------------------------------------------------------------- the final design */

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

/* Folds at the targets when the pattern is simulated as `magfold simulate` does: the pattern's
 * own field values from rest, rows picked by field. */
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
