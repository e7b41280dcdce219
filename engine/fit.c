/* Predictions of recordings and bounded Levenberg-Marquardt fitting (docs/physics.md).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_engine.h"
#include "mf_linalg.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mf_fit_options_default(mf_fit_options *o) {
  o->max_iter = 60;
  o->tol = 1e-10;
  o->n_starts = 1;
  o->progress = NULL;
  o->ctx = NULL;
}

/* A recording's fields as one sweep: the distinct values of B[0..n-1] (T) on each side of zero,
 * from zero outwards (up: 0 <= u[0] < u[1] < ...; down: 0 > d[0] > d[1] > ...), and for each row
 * its field's place: which[i] = k for up[k], -1 - k for down[k]. */
typedef struct {
  double *up, *down;
  int n_up, n_down;
  int *which;
} field_sweep;

static int cmp_field(const void *a, const void *b) {
  double x = **(const double *const *)a, y = **(const double *const *)b;
  return x < y ? -1 : x > y;
}

static void field_sweep_free(field_sweep *s) {
  mf_free(s->up);
  mf_free(s->down);
  mf_free(s->which);
  memset(s, 0, sizeof *s);
}

static int field_sweep_make(const double *B, int n, field_sweep *s) {
  int err = 0, nu = 0, nd = 0;
  const double **ord = NULL;
  memset(s, 0, sizeof *s);
  MF_MALLOC_GOTO(ord, n, const double *);
  MF_MALLOC_GOTO(s->up, n, double);
  MF_MALLOC_GOTO(s->down, n, double);
  MF_MALLOC_GOTO(s->which, n, int);
  for (int i = 0; i < n; ++i) ord[i] = &B[i];
  qsort(ord, (size_t)n, sizeof *ord, cmp_field);                  /* by field, ascending */
  for (int k = 0; k < n; ++k) {                                    /* up: 0 and above, ascending */
    double b = *ord[k];
    if (b < 0) continue;
    if (nu == 0 || b != s->up[nu - 1]) s->up[nu++] = b;
    s->which[ord[k] - B] = nu - 1;
  }
  for (int k = n - 1; k >= 0; --k) {                               /* down: below 0, descending */
    double b = *ord[k];
    if (b >= 0) continue;
    if (nd == 0 || b != s->down[nd - 1]) s->down[nd++] = b;
    s->which[ord[k] - B] = -nd;
  }
  s->n_up = nu;
  s->n_down = nd;
done:
  mf_free(ord);
  if (err) field_sweep_free(s);
  return err;
}

/* 1 when every row of r was reached along one stable branch (no snap, bifurcation or unstable
 * row): the equilibrium at each of its fields is then the one continuation from zero reaches
 * in any order of the fields. */
static int result_smooth(const mf_result *r) {
  if (r->lost_stability_row >= 0) return 0;
  for (int i = 0; i < r->n_rows; ++i)
    if (r->event && r->event[i] != MF_EVENT_NONE) return 0;
  return 1;
}

typedef struct {
  mf_progress_fn fn;
  void *ctx;
  int done, total;
} predict_progress;

/* the progress of one of the sweeps, as rows of the whole prediction */
static int sweep_progress(void *ctx, int done, int total) {
  predict_progress *p = (predict_progress *)ctx;
  (void)total;
  return p->fn ? p->fn(p->ctx, p->done + done, p->total) : 0;
}

/* Solve the sorted sweeps of s; *smooth: both reached their fields along a stable branch. The
 * tables have the rows of s->up and s->down (NULL when empty). */
static int solve_sorted(mf_model *m, const field_sweep *s, predict_progress *pp, mf_table **tu, mf_table **td,
                        int *smooth) {
  int err = 0;
  mf_result *r = NULL;
  *smooth = 1;
  *tu = *td = NULL;
  if (s->n_up) {
    MF_CALL_GOTO(mf_model_solve(m, s->up, s->n_up, pp->fn ? sweep_progress : NULL, pp, &r));
    MF_CHECK_GOTO(r->n_rows == s->n_up, MF_ERR_USAGE, "the prediction was cancelled after %d of %d fields", r->n_rows,
                  s->n_up);
    *smooth = result_smooth(r);
    MF_CALL_GOTO(mf_result_to_table(r, tu));
    mf_result_destroy(&r);
    pp->done += s->n_up;
  }
  if (s->n_down && *smooth) {
    MF_CALL_GOTO(mf_model_solve(m, s->down, s->n_down, pp->fn ? sweep_progress : NULL, pp, &r));
    MF_CHECK_GOTO(r->n_rows == s->n_down, MF_ERR_USAGE, "the prediction was cancelled after %d of %d fields",
                  pp->done + r->n_rows, pp->total);
    *smooth = result_smooth(r);
    MF_CALL_GOTO(mf_result_to_table(r, td));
  }
done:
  mf_result_destroy(&r);
  return err;
}

/* The prediction with a row per recording row, from the sorted sweeps' tables. */
static int expand_rows(const field_sweep *s, const mf_table *tu, const mf_table *td, int n, mf_table **out) {
  int err = 0;
  const mf_table *any = tu ? tu : td;
  const char **names = NULL;
  mf_table *t = NULL;
  MF_MALLOC_GOTO(names, any->n_cols, const char *);
  for (int j = 0; j < any->n_cols; ++j) names[j] = any->names[j];
  MF_CALL_GOTO(mf_table_create(any->n_cols, names, &t));
  size_t nc = (size_t)t->n_cols;
  MF_MALLOC_GOTO(t->data, (size_t)n * nc, double);                 /* every row at once */
  t->row_line = (int *)mf_calloc((size_t)n, sizeof *t->row_line);
  MF_CHECK_GOTO(t->row_line != NULL, MF_ERR_MEMORY, "out of memory for a prediction of %d rows", n);
  t->cap_rows = n;
  for (int i = 0; i < n; ++i) {
    int k = s->which[i];
    const mf_table *from = k >= 0 ? tu : td;
    memcpy(t->data + (size_t)i * nc, from->data + (size_t)(k >= 0 ? k : -1 - k) * nc, nc * sizeof *t->data);
  }
  t->n_rows = n;
  *out = t;
  t = NULL;
done:
  mf_table_destroy(&t);
  mf_free(names);
  return err;
}

int mf_model_predict_progress(mf_model *m, const mf_table *rec, mf_progress_fn progress, void *ctx, mf_table **out) {
  int err = 0, cb = mf_table_col(rec, "B_mT"), smooth = 0;
  double *B = NULL;
  mf_result *r = NULL;
  mf_table *tu = NULL, *td = NULL;
  field_sweep s = {NULL, NULL, 0, 0, NULL};
  predict_progress pp = {progress, ctx, 0, 0};
  *out = NULL;
  MF_CHECK(cb >= 0, MF_ERR_INPUT, "the recording has no B_mT column");
  MF_CHECK(!mf_model_options_of(m)->arc_length, MF_ERR_INPUT, "predictions at a recording's fields need field continuation: the "
           "arc-length path has rows of its own (switch arc_length off to fit, diagnose or design)");
  MF_MALLOC_GOTO(B, rec->n_rows, double);
  for (int i = 0; i < rec->n_rows; ++i) {
    B[i] = mf_table_get(rec, i, cb) * 1e-3;
    MF_CHECK_GOTO(isfinite(B[i]), MF_ERR_INPUT, "recording row %d (line %d): B_mT is empty", i + 1, rec->row_line[i]);
  }
  if (rec->n_rows > 0) MF_CALL_GOTO(field_sweep_make(B, rec->n_rows, &s));
  pp.total = s.n_up + s.n_down;
  if (rec->n_rows > 0) {
    int e = solve_sorted(m, &s, &pp, &tu, &td, &smooth);
    if (e && e != MF_ERR_SOLVER) { err = e; goto done; }        /* out of memory, cancelled: not the path's */
    if (!e && smooth) {
      MF_CALL_GOTO(expand_rows(&s, tu, td, rec->n_rows, out));
      goto done;
    }
  }
  /* a snap, a lost stability or a failure on the sorted sweep: the branch depends on the path,
   * so the rows are continued in their recorded order */
  pp.done = 0;
  pp.total = rec->n_rows;
  MF_CALL_GOTO(mf_model_solve(m, B, rec->n_rows, progress ? sweep_progress : NULL, &pp, &r));
  MF_CALL_GOTO(mf_result_to_table(r, out));
done:
  mf_table_destroy(&tu);
  mf_table_destroy(&td);
  field_sweep_free(&s);
  mf_result_destroy(&r);
  mf_free(B);
  return err;
}

int mf_model_predict(mf_model *m, const mf_table *rec, mf_table **out) {
  return mf_model_predict_progress(m, rec, NULL, NULL, out);
}

static int is_observable(const char *name) {
  int k;
  char tail[8];
  if (strcmp(name, "tip_x_mm") == 0 || strcmp(name, "tip_y_mm") == 0 || strcmp(name, "tip_angle_deg") == 0 ||
      strcmp(name, "force_mN") == 0)
    return 1;
  return sscanf(name, "fold%d_de%1[g]", &k, tail) == 2 && k >= 1 && strlen(name) < 16;
}

/* Largest plausible magnitude of a value of column `name` (base name, no _sd), and its unit. */
static double plausible_max(const char *name, const char **unit) {
  size_t n = strlen(name);
  *unit = "";
  if (strcmp(name, "B_mT") == 0) { *unit = " mT"; return 1e5; }                       /* 100 T: beyond any magnet */
  if (n > 4 && strcmp(name + n - 4, "_deg") == 0) { *unit = " deg"; return 36000.0; }  /* a hundred turns */
  if (n > 3 && strcmp(name + n - 3, "_mm") == 0) { *unit = " mm"; return 1e6; }        /* a kilometre */
  if (n > 3 && strcmp(name + n - 3, "_mN") == 0) { *unit = " mN"; return 1e9; }        /* a thousand tonnes */
  return INFINITY;
}

/* Why the model does not predict observable `name`, or NULL when it does. */
static const char *not_predicted(const mf_model *m, const char *name, char *why, size_t nwhy) {
  int k, nc = mf_model_n_creases(m), sheet = mf_model_is_sheet(m);
  char tail[8];
  if (sscanf(name, "fold%d_de%1[g]", &k, tail) == 2) {
    if (k <= nc) return NULL;
    if (nc == 0) snprintf(why, nwhy, "the pattern has no creases");
    else if (nc == 1) snprintf(why, nwhy, "the pattern has 1 crease (fold1_deg)");
    else snprintf(why, nwhy, "the pattern has %d creases (fold1_deg to fold%d_deg)", nc, nc);
    return why;
  }
  if (strncmp(name, "tip_", 4) == 0) {
    if (!sheet) return NULL;
    snprintf(why, nwhy, "a sheet has no tip (its observables are the fold angles)");
    return why;
  }
  if (strcmp(name, "force_mN") == 0 || strcmp(name, "disp_mm") == 0) {
    if (mf_model_has_force(m)) return NULL;
    snprintf(why, nwhy, "the pattern has no support at both ends, so no reaction force or end displacement");
    return why;
  }
  return NULL;
}

/* whether column j has a value in any row (an all-empty column observes nothing: simulate's own
 * output for a sheet carries the strip's tip columns empty) */
static int column_observed(const mf_table *rec, int j) {
  for (int i = 0; i < rec->n_rows; ++i)
    if (isfinite(mf_table_get(rec, i, j))) return 1;
  return 0;
}

int mf_recording_check(const mf_model *m, const mf_table *rec) {
  const char *file = rec->source[0] ? rec->source : "recording";
  int hl = rec->header_line, n_obs = 0;
  char why[160];
  for (int j = 0; j < rec->n_cols; ++j) n_obs += is_observable(rec->names[j]) && column_observed(rec, j);
  MF_CHECK(n_obs > 0, MF_ERR_INPUT, "%s:%d: no column the model can compare with (fold<k>_deg, tip_x_mm, tip_y_mm, "
           "tip_angle_deg, force_mN)", file, hl);
  for (int j = 0; j < rec->n_cols; ++j) {
    const char *name = rec->names[j];
    char base[MF_COLNAME_MAX];
    size_t n = strlen(name);
    int sd = n > 3 && strcmp(name + n - 3, "_sd") == 0;
    snprintf(base, sizeof base, "%.*s", (int)(sd ? n - 3 : n), name);
    int jb = sd ? mf_table_col(rec, base) : j;
    if (sd && is_observable(base)) {
      MF_CHECK(jb >= 0, MF_ERR_INPUT, "%s:%d: column \"%s\" is the standard deviation of \"%s\", which the recording "
               "does not have", file, hl, name, base);
    }
    if (!sd && is_observable(name) && column_observed(rec, j)) {
      const char *no = not_predicted(m, name, why, sizeof why);
      MF_CHECK(!no, MF_ERR_INPUT, "%s:%d: column \"%s\": %s", file, hl, name, no);
    }
    if (!(sd ? is_observable(base) : is_observable(name) || strcmp(name, "B_mT") == 0)) continue;
    const char *unit;
    double big = plausible_max(base, &unit);
    for (int i = 0; i < rec->n_rows; ++i) {
      double v = mf_table_get(rec, i, j);
      int line = rec->row_line[i];
      if (!sd) {
        MF_CHECK(!(fabs(v) > big), MF_ERR_INPUT, "%s:%d: column \"%s\": %g is not a plausible value (|value| > %g%s)",
                 file, line, name, v, big, unit);
        continue;
      }
      if (!isfinite(mf_table_get(rec, i, jb))) continue;                    /* nothing observed: no weight */
      MF_CHECK(isfinite(v), MF_ERR_INPUT, "%s:%d: column \"%s\" is empty where \"%s\" has a value: a standard "
               "deviation is needed for every observation (or none in the column)", file, line, name, base);
      MF_CHECK(v > 0, MF_ERR_INPUT, "%s:%d: column \"%s\": %g is not a standard deviation (it must be positive)", file,
               line, name, v);
      MF_CHECK(v >= 1e-9, MF_ERR_INPUT, "%s:%d: column \"%s\": %g is below any measurement's uncertainty (at least "
               "1e-9 in the column's unit)", file, line, name, v);
      MF_CHECK(v <= big, MF_ERR_INPUT, "%s:%d: column \"%s\": %g is not a plausible standard deviation (> %g%s)",
               file, line, name, v, big, unit);
    }
  }
  return 0;
}

int mf_residuals(const mf_table *pred, const mf_table *rec, double *r, int *col, int *row, int *n, int *weighted) {
  int cnt = 0, w = 0;
  MF_CHECK(pred->n_rows == rec->n_rows, MF_ERR_USAGE, "prediction has %d rows, the recording %d", pred->n_rows,
           rec->n_rows);
  for (int j = 0; j < rec->n_cols; ++j) {
    if (!is_observable(rec->names[j])) continue;
    int jp = mf_table_col(pred, rec->names[j]);
    if (jp < 0) continue;
    char sdname[MF_COLNAME_MAX + 4];
    snprintf(sdname, sizeof sdname, "%s_sd", rec->names[j]);
    int js = mf_table_col(rec, sdname);
    for (int i = 0; i < rec->n_rows; ++i) {
      double y = mf_table_get(rec, i, j), yp = mf_table_get(pred, i, jp);
      if (!isfinite(y) || !isfinite(yp)) continue;
      double sd = 1.0;
      if (js >= 0 && isfinite(mf_table_get(rec, i, js)) && mf_table_get(rec, i, js) > 0) { sd = mf_table_get(rec, i, js); w = 1; }
      if (r) r[cnt] = (yp - y) / sd;
      if (col) col[cnt] = j;
      if (row) row[cnt] = i;
      cnt++;
    }
  }
  *n = cnt;
  if (weighted) *weighted = w;
  return 0;
}


void mf_fit_result_destroy(mf_fit_result **pr) {
  if (!pr || !*pr) return;
  mf_fit_result *r = *pr;
  mf_free(r->names);
  mf_free(r->value);
  mf_free(r->sigma);
  mf_free(r->lo);
  mf_free(r->hi);
  mf_free(r->ci_lo);
  mf_free(r->ci_hi);
  mf_free(r->at_bound);
  mf_free(r->corr);
  mf_table_destroy(&r->prediction);
  mf_free(r);
  *pr = NULL;
}

typedef struct {
  mf_model *m;
  const mf_table *rec;
  const char *const *names;
  int np, n;          /* parameters, residuals */
  double *scale;      /* parameter scales: p = u * scale */
  int evals;
  int err;            /* an error that is not the model's (memory, internal): ends the fit */
} fit_ctx;

/* A failed evaluation: a solver failure or a parameter the model refuses is an infinite cost
 * (the step is rejected); anything else (out of memory) is kept in c->err and ends the fit, so
 * that it never turns into a different fit. */
static double eval_failed(fit_ctx *c, int err) {
  if (err != MF_ERR_SOLVER && err != MF_ERR_INPUT && !c->err) c->err = err;
  return INFINITY;
}

/* r(u): residuals at scaled parameters u; returns 0.5 |r|^2 or INFINITY on a solver failure */
static double eval_cost(fit_ctx *c, const double *u, double *r) {
  mf_table *pred = NULL;
  int n = 0;
  int err = 0;
  c->evals++;
  if (c->err) return INFINITY;
  for (int j = 0; j < c->np; ++j)
    if ((err = mf_model_set_param(c->m, c->names[j], u[j] * c->scale[j])) != 0) return eval_failed(c, err);
  if ((err = mf_model_predict(c->m, c->rec, &pred)) != 0) { mf_table_destroy(&pred); return eval_failed(c, err); }
  err = mf_residuals(pred, c->rec, r, NULL, NULL, &n, NULL);
  mf_table_destroy(&pred);
  if (err) return eval_failed(c, err);
  if (n != c->n) return INFINITY;
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += r[i] * r[i];
  return isfinite(s) ? 0.5 * s : INFINITY;
}

/* central-difference Jacobian J [n x np] (one-sided at a bound) */
static int jacobian(fit_ctx *c, const double *u, const double *lo, const double *hi, double *J, double *rp, double *rm,
                    double *ut) {
  int n = c->n, np = c->np;
  memcpy(ut, u, (size_t)np * sizeof *ut);
  for (int j = 0; j < np; ++j) {
    double h = 1e-5 * fmax(fabs(u[j]), 1e-2), up = u[j] + h, um = u[j] - h;
    if (up > hi[j]) up = u[j];
    if (um < lo[j]) um = u[j];
    if (up == um) return -1;
    ut[j] = up;
    double cp = eval_cost(c, ut, rp);
    ut[j] = um;
    double cm = eval_cost(c, ut, rm);
    ut[j] = u[j];
    if (!isfinite(cp) || !isfinite(cm)) return -1;
    for (int i = 0; i < n; ++i) J[(size_t)i * np + j] = (rp[i] - rm[i]) / (up - um);
  }
  return 0;
}

/* 95 % interval of p = v +- sigma that stays inside [lo, hi]: the normal interval of a
 * transformed parameter t with the whole real line as its range (delta method, sigma_t =
 * sigma |dt/dp|), mapped back. t = log(p - lo) for a lower bound alone (a modulus: the interval
 * is v * exp(+-1.96 sigma / v), never below 0), log(hi - p) for an upper bound alone, and
 * logit((p - lo) / (hi - lo)) between two. For sigma << the distance to the bounds it is
 * v +- 1.96 sigma. On a bound the interval is one-sided: [lo, v + 1.96 sigma]. */
static void interval95(double v, double sigma, double lo, double hi, double *clo, double *chi) {
  const double z = 1.96;
  int has_lo = isfinite(lo), has_hi = isfinite(hi);
  if (!isfinite(sigma)) { *clo = has_lo ? lo : -INFINITY; *chi = has_hi ? hi : INFINITY; return; }
  if ((has_lo && v <= lo) || (has_hi && v >= hi)) {
    *clo = fmax(v - z * sigma, has_lo ? lo : -INFINITY);
    *chi = fmin(v + z * sigma, has_hi ? hi : INFINITY);
    return;
  }
  if (has_lo && has_hi) {                                       /* t = log((p - lo) / (hi - p)) */
    double t = log((v - lo) / (hi - v)), st = sigma * (hi - lo) / ((v - lo) * (hi - v));
    *clo = lo + (hi - lo) / (1.0 + exp(-(t - z * st)));
    *chi = lo + (hi - lo) / (1.0 + exp(-(t + z * st)));
  } else if (has_lo) {                                          /* t = log(p - lo) */
    double d = v - lo;
    *clo = lo + d * exp(-z * sigma / d);
    *chi = lo + d * exp(z * sigma / d);
  } else if (has_hi) {                                          /* t = log(hi - p) */
    double d = hi - v;
    *clo = hi - d * exp(z * sigma / d);
    *chi = hi - d * exp(-z * sigma / d);
  } else {
    *clo = v - z * sigma;
    *chi = v + z * sigma;
  }
}

/* end the fit with an evaluation's error that is not the model's */
#define FIT_FATAL(c)          \
  do {                        \
    if ((c).err) {            \
      err = (c).err;          \
      goto done;              \
    }                         \
  } while (0)

int mf_fit(mf_model *m, const mf_table *rec, const char *const *params, int np, const mf_fit_options *opt,
           mf_fit_result **out) {
  int err = 0, n = 0, weighted = 0;
  mf_fit_options o;
  mf_fit_result *res = NULL;
  mf_table *pred = NULL;
  double *u = NULL, *ut = NULL, *lo = NULL, *hi = NULL, *r = NULL, *rt = NULL, *J = NULL, *rp = NULL, *rm = NULL;
  double *A = NULL, *A2 = NULL, *gr = NULL, *d = NULL, *scale = NULL;
  fit_ctx c;
  if (opt) o = *opt; else mf_fit_options_default(&o);
  MF_CHECK(out && np >= 1 && np <= 16, MF_ERR_USAGE, "mf_fit: %d parameters (1 to 16)", np);
  *out = NULL;
  /* residual count at the start */
  MF_CALL_GOTO(mf_model_predict(m, rec, &pred));
  MF_CALL_GOTO(mf_residuals(pred, rec, NULL, NULL, NULL, &n, &weighted));
  mf_table_destroy(&pred);
  MF_CHECK_GOTO(n > np, MF_ERR_INPUT, "the recording has %d usable observations for %d parameters: nothing to fit "
                "(its columns must match the model's: fold<k>_deg, tip_x_mm, tip_y_mm, tip_angle_deg, force_mN)", n, np);
  MF_MALLOC_GOTO(u, np, double); MF_MALLOC_GOTO(ut, np, double); MF_MALLOC_GOTO(lo, np, double);
  MF_MALLOC_GOTO(hi, np, double); MF_MALLOC_GOTO(scale, np, double); MF_MALLOC_GOTO(gr, np, double);
  MF_MALLOC_GOTO(d, np, double); MF_MALLOC_GOTO(A, np * np, double); MF_MALLOC_GOTO(A2, np * np, double);
  MF_MALLOC_GOTO(r, n, double); MF_MALLOC_GOTO(rt, n, double); MF_MALLOC_GOTO(rp, n, double);
  MF_MALLOC_GOTO(rm, n, double); MF_MALLOC_GOTO(J, (size_t)n * (size_t)np, double);
  for (int j = 0; j < np; ++j) {
    double v;
    MF_CALL_GOTO(mf_model_get_param(m, params[j], &v));
    MF_CALL_GOTO(mf_param_bounds(params[j], &lo[j], &hi[j]));
    scale[j] = fabs(v) > 0 ? fabs(v) : 1.0;
    if (!isfinite(scale[j])) scale[j] = 1.0;
    u[j] = v / scale[j];
    lo[j] /= scale[j];
    hi[j] /= scale[j];
  }
  c.m = m; c.rec = rec; c.names = params; c.np = np; c.n = n; c.scale = scale; c.evals = 0; c.err = 0;
  int keep_min_eig = mf_model_set_spectra(m, 0);      /* the fit needs states, not spectra */
  double cost = eval_cost(&c, u, r), cost0 = cost, lambda = 1e-3;
  FIT_FATAL(c);
  MF_CHECK_GOTO(isfinite(cost), MF_ERR_SOLVER, "the model has no solution at the starting parameters: %s",
                mf_error_last()->msg);
  int it = 0, need_jac = 1;
  for (it = 0; it < o.max_iter; ++it) {
    if (o.progress) o.progress(o.ctx, it, 0);
    if (need_jac) {
      int jac_err = jacobian(&c, u, lo, hi, J, rp, rm, ut);
      FIT_FATAL(c);
      if (jac_err != 0) break;
      for (int a = 0; a < np; ++a) {
        gr[a] = 0.0;
        for (int i = 0; i < n; ++i) gr[a] += J[(size_t)i * np + a] * r[i];          /* J^T r */
        for (int b = 0; b < np; ++b) {
          double s = 0.0;
          for (int i = 0; i < n; ++i) s += J[(size_t)i * np + a] * J[(size_t)i * np + b];  /* J^T J */
          A[a * np + b] = s;
        }
      }
      need_jac = 0;
    }
    for (int a = 0; a < np * np; ++a) A2[a] = A[a];
    for (int a = 0; a < np; ++a) { A2[a * np + a] += lambda * (A[a * np + a] + 1e-12); d[a] = -gr[a]; }
    if (mf_dense_solve(np, A2, d) != 0) { lambda *= 10; continue; }
    double dmax = 0.0;
    for (int a = 0; a < np; ++a) {
      ut[a] = fmin(fmax(u[a] + d[a], lo[a]), hi[a]);                            /* projected step */
      dmax = fmax(dmax, fabs(ut[a] - u[a]) / fmax(fabs(u[a]), 1e-3));
    }
    double ct = eval_cost(&c, ut, rt);
    FIT_FATAL(c);
    if (ct < cost) {
      double drop = cost - ct;
      memcpy(u, ut, (size_t)np * sizeof *u);
      memcpy(r, rt, (size_t)n * sizeof *r);
      cost = ct;
      lambda = fmax(lambda / 3.0, 1e-12);
      need_jac = 1;
      if (drop <= o.tol * cost || dmax < 1e-10) { ++it; break; }
    } else {
      lambda *= 4.0;
      if (lambda > 1e12 || dmax < 1e-12) break;
    }
  }
  /* final state, statistics */
  cost = eval_cost(&c, u, r);
  FIT_FATAL(c);
  MF_CHECK_GOTO(isfinite(cost), MF_ERR_SOLVER, "the model has no solution at the fitted parameters");
  MF_MALLOC_GOTO(res, 1, mf_fit_result);
  res->n_params = np;
  res->names = (char (*)[64])mf_calloc((size_t)np, 64);
  MF_CHECK_GOTO(res->names != NULL, MF_ERR_MEMORY, "out of memory");
  MF_MALLOC_GOTO(res->value, np, double); MF_MALLOC_GOTO(res->sigma, np, double);
  MF_MALLOC_GOTO(res->lo, np, double); MF_MALLOC_GOTO(res->hi, np, double);
  MF_MALLOC_GOTO(res->ci_lo, np, double); MF_MALLOC_GOTO(res->ci_hi, np, double);
  MF_MALLOC_GOTO(res->at_bound, np, int); MF_MALLOC_GOTO(res->corr, np * np, double);
  res->n_points = n;
  res->weighted = weighted;
  res->rss = 2.0 * cost;
  res->rms = sqrt(res->rss / n);
  res->rms_start = sqrt(2.0 * cost0 / n);
  res->bic = (weighted ? res->rss : n * log(fmax(res->rss, 1e-300) / n)) + np * log((double)n);
  res->iterations = it;
  int jac_ok = jacobian(&c, u, lo, hi, J, rp, rm, ut) == 0;
  FIT_FATAL(c);
  cost = eval_cost(&c, u, r);   /* leave the model at the fitted values */
  FIT_FATAL(c);
  double s2 = (!weighted && n > np) ? res->rss / (n - np) : 1.0;
  for (int a = 0; a < np; ++a)
    for (int b = 0; b < np; ++b) {
      double s = 0.0;
      for (int i = 0; jac_ok && i < n; ++i) s += J[(size_t)i * np + a] * J[(size_t)i * np + b];
      A[a * np + b] = s;
    }
  for (int a = 0; a < np; ++a) {                                                 /* C = (J^T J)^-1 s2 */
    for (int b = 0; b < np * np; ++b) A2[b] = A[b];
    for (int b = 0; b < np; ++b) d[b] = a == b ? 1.0 : 0.0;
    int sing = !jac_ok || mf_dense_solve(np, A2, d) != 0;
    for (int b = 0; b < np; ++b) res->corr[b * np + a] = sing ? NAN : d[b] * s2;
  }
  for (int a = 0; a < np; ++a) {
    snprintf(res->names[a], 64, "%s", params[a]);
    res->value[a] = u[a] * scale[a];
    res->sigma[a] = sqrt(fabs(res->corr[a * np + a])) * scale[a];
    res->lo[a] = lo[a] * scale[a];
    res->hi[a] = hi[a] * scale[a];
    double tolb = 1e-4 * fmax(fabs(u[a]), 1e-2);
    res->at_bound[a] = (u[a] - lo[a] <= tolb) || (hi[a] - u[a] <= tolb);
    interval95(res->value[a], res->sigma[a], res->lo[a], res->hi[a], &res->ci_lo[a], &res->ci_hi[a]);
  }
  for (int a = 0; a < np; ++a)
    for (int b = 0; b < np; ++b)
      if (a != b) res->corr[a * np + b] /= sqrt(fabs(res->corr[a * np + a] * res->corr[b * np + b]));
  for (int a = 0; a < np; ++a) res->corr[a * np + a] = 1.0;
  res->evaluations = c.evals;
  mf_model_set_spectra(m, keep_min_eig);
  MF_CALL_GOTO(mf_model_predict(m, rec, &res->prediction));
  *out = res;
  res = NULL;
done:
  mf_fit_result_destroy(&res);
  mf_table_destroy(&pred);
  mf_free(u); mf_free(ut); mf_free(lo); mf_free(hi); mf_free(scale); mf_free(gr); mf_free(d);
  mf_free(A); mf_free(A2); mf_free(r); mf_free(rt); mf_free(rp); mf_free(rm); mf_free(J);
  return err;
}

static int apply_effect(mf_pattern *p, const char *name, double value) {
  mf_param_ref ref;
  MF_CALL(mf_param_parse(name, &ref));
  MF_CHECK(ref.base == MF_PARAM_NONE, MF_ERR_INPUT, "parameter %s is not an effect's", name);
  const mf_effect_info *info = ref.effect.info;
  const char *base = info->name;
  int loc = ref.effect.location, k = ref.effect.param;
  int ne = mf_pattern_n_effects(p), found = -1;
  mf_effect *all = (mf_effect *)mf_malloc((size_t)(ne + 1) * sizeof *all);
  MF_CHECK(all != NULL, MF_ERR_MEMORY, "out of memory");
  for (int i = 0; i < ne; ++i) {
    all[i] = *mf_pattern_effect(p, i);
    if (strcmp(all[i].name, base) == 0 && all[i].location == loc) found = i;
  }
  if (found < 0) {
    found = ne++;
    memset(&all[found], 0, sizeof all[found]);
    snprintf(all[found].name, sizeof all[found].name, "%s", base);
    all[found].location = loc;
  }
  if (all[found].n_params <= k) {                     /* the values the engine used for those not written */
    for (int j = all[found].n_params; j < info->n_params; ++j)
      all[found].params[j] = mf_effect_value(info, all[found].params, all[found].n_params, j);
    all[found].n_params = info->n_params;
  }
  all[found].params[k] = value;
  int err = mf_pattern_clear_effects(p);
  for (int i = 0; !err && i < ne; ++i) err = mf_pattern_add_effect(p, &all[i]);
  mf_free(all);
  return err;
}

int mf_pattern_apply_params(mf_pattern *p, const char *const *names, const double *values, int n) {
  for (int j = 0; j < n; ++j) {
    const char *nm = names[j];
    double v = values[j];
    if (strcmp(nm, "E") == 0) {
      const mf_strip *s = mf_pattern_strip(p);
      const mf_sheet *sh = mf_pattern_sheet(p);
      MF_CHECK(s != NULL || sh != NULL, MF_ERR_INPUT, "the pattern has no strip or sheet");
      int imat = s ? s->material : mf_sheet_material(sh);
      mf_material mat = *mf_pattern_material(p, imat);
      double E0 = mf_material_youngs(&mat);
      if (mat.model == MF_MAT_MOONEY_RIVLIN) { mat.C10 *= v / E0; mat.C01 *= v / E0; }
      else mat.E = v;
      MF_CALL(mf_pattern_set_material(p, imat, &mat));
    } else if (strcmp(nm, "M") == 0) {
      double M0 = 0.0;
      for (int i = 0; i < mf_pattern_n_materials(p) && M0 == 0.0; ++i) M0 = mf_pattern_material(p, i)->remanence;
      MF_CHECK(M0 > 0, MF_ERR_INPUT, "parameter M: the pattern has no magnetic material");
      for (int i = 0; i < mf_pattern_n_materials(p); ++i) {
        mf_material mat = *mf_pattern_material(p, i);
        mat.remanence *= v / M0;
        MF_CALL(mf_pattern_set_material(p, i, &mat));
      }
    } else if (strcmp(nm, "g") == 0) {
      double g[2];
      int line;
      if (mf_pattern_gravity(p, g, &line)) {
        double gn = hypot(g[0], g[1]);
        g[0] *= v / gn;
        g[1] *= v / gn;
        MF_CALL(mf_pattern_set_gravity(p, g, line));
      } else MF_CALL(apply_effect(p, mf_effect_get(MF_EFFECT_GRAVITY)->name, v));
    } else MF_CALL(apply_effect(p, nm, v));
  }
  return 0;
}
