/* Diagnosis: fit the baseline, locate the mismatch, try every effect of the catalog on top,
 * rank by BIC and name the physics that was left out (docs/physics.md).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "diagnose_internal.h"
#include "mf_mesh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mf_diagnose_options_default(mf_diagnose_options *o) {
  memset(o, 0, sizeof *o);
  o->baseline_param = "E";
  o->min_delta_bic = 10.0;
}

void mf_diagnosis_destroy(mf_diagnosis **pd) {
  if (!pd || !*pd) return;
  mf_diagnosis *d = *pd;
  mf_table_destroy(&d->baseline_prediction);
  mf_table_destroy(&d->model_prediction);
  for (int i = 0; i < d->n_candidates; ++i) mf_table_destroy(&d->candidates[i].prediction);
  mf_free(d->candidates);
  mf_free(d->obs_names);
  mf_free(d->obs_rms);
  mf_pattern_destroy(&d->baseline_pattern);
  mf_free(d);
  *pd = NULL;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The rows in the order the noise is estimated along, as runs: ord [< 2n] the rows, run_end [*n_runs]
 * one past each run's last entry. The recording's own order when it is a few monotone sweeps
 * (up, down, up again: each run at least 4 rows, and together at least three quarters of
 * the rows), so that a hysteresis loop or a change between sweeps (a drift in time) is not
 * taken for noise; else one run of all rows sorted by B. */
static void noise_order(const mf_table *rec, int cb, int *ord, int *run_end, int *n_runs) {
  int n = rec->n_rows, k = 0, covered = 0, start = 0;
  for (int i = 0; i < n; ++i) ord[i] = i;
  *n_runs = 0;
  for (int i = 1; i <= n; ++i) {                           /* maximal strictly monotone runs */
    double d0 = i - start >= 2 ? mf_table_get(rec, start + 1, cb) - mf_table_get(rec, start, cb) : 0.0;
    double d = i < n ? mf_table_get(rec, i, cb) - mf_table_get(rec, i - 1, cb) : 0.0;
    int goes_on = i < n && d != 0.0 && (i - start < 2 || d * d0 > 0.0);
    if (goes_on) continue;
    int len = i - start;
    if (len >= 4) {                                        /* rows start .. i-1 */
      for (int j = start; j < i; ++j) ord[k++] = j;
      run_end[(*n_runs)++] = k;
      covered += len;
    }
    start = i < n && d != 0.0 ? i - 1 : i;               /* a turning row starts the next run */
  }
  if (*n_runs > 0 && 4 * covered >= 3 * n) return;
  for (int i = 0; i < n; ++i) ord[i] = i;
  for (int i = 1; i < n; ++i)                              /* rows by B (insertion sort, stable) */
    for (int j = i; j > 0 && mf_table_get(rec, ord[j], cb) < mf_table_get(rec, ord[j - 1], cb); --j) {
      int t = ord[j]; ord[j] = ord[j - 1]; ord[j - 1] = t;
    }
  run_end[0] = n;
  *n_runs = 1;
}

/* Noise from third differences along B of each observable column, within each run of
 * noise_order. For white noise D3 y ~ N(0, 20 sigma^2). A first scale from the median,
 * s0 = med|D3| / 0.6745, rejects the differences beyond 2.5 s0 (a few rows where the response
 * turns sharply: a snap, the onset of a fold); the rest give sigma^2 = mean(D3^2) / (20 c),
 * c = 0.9113 the variance of a unit normal truncated at 2.5. Measured on pure noise (4000
 * draws each, 16 to 228 differences): unbiased to 0.7 %, its variance that of a chi-square
 * with nu = 0.35 m degrees of freedom for m differences (the overlapping differences are
 * correlated: 0.43 m at best) against 0.24 m for the median alone. *m_out: the differences. */
static double estimate_noise(const mf_table *rec, int *m_out) {
  int cb = mf_table_col(rec, "B_mT"), n = rec->n_rows, cnt = 0, n_runs = 0;
  double *d = (double *)mf_malloc((size_t)(n * rec->n_cols + 1) * sizeof(double));
  int *ord = (int *)mf_malloc((size_t)(2 * n + 1) * sizeof(int));   /* a turning row is in two runs */
  int *run_end = (int *)mf_malloc((size_t)(n + 1) * sizeof(int));
  double *y = (double *)mf_malloc((size_t)(n + 1) * sizeof(double));
  double sigma = 0.0;
  *m_out = 0;
  if (!d || !ord || !run_end || !y) goto done;
  noise_order(rec, cb, ord, run_end, &n_runs);
  int have_deg = 0;
  for (int c = 0; c < rec->n_cols; ++c)
    if (strstr(rec->names[c], "_deg") && !strstr(rec->names[c], "_sd")) have_deg = 1;
  for (int c = 0; c < rec->n_cols; ++c) {
    const char *nm = rec->names[c];
    if (c == cb || strstr(nm, "_sd") || (strncmp(nm, "fold", 4) != 0 && strncmp(nm, "tip_", 4) != 0 && strcmp(nm, "force_mN") != 0))
      continue;
    if (have_deg && !strstr(nm, "_deg")) continue;     /* noise in degrees when angles are recorded */
    for (int q = 0, from = 0; q < n_runs; from = run_end[q++]) {
      int m = 0;
      for (int i = from; i < run_end[q]; ++i) {
        double v = mf_table_get(rec, ord[i], c);
        if (isfinite(v)) y[m++] = v;
      }
      for (int i = 0; i + 3 < m; ++i) d[cnt++] = fabs(y[i + 3] - 3 * y[i + 2] + 3 * y[i + 1] - y[i]);
    }
  }
  if (cnt >= 3) {
    qsort(d, (size_t)cnt, sizeof *d, cmp_double);
    double cut = 2.5 * d[cnt / 2] / 0.6745, ss = 0.0;
    int kept = 0;
    for (int i = 0; i < cnt && d[i] <= cut; ++i, ++kept) ss += d[i] * d[i];
    sigma = kept > 0 ? sqrt(ss / (kept * 20.0 * 0.9113)) : 0.0;
    *m_out = cnt;
  }
done:
  mf_free(d);
  mf_free(ord);
  mf_free(run_end);
  mf_free(y);
  return sigma;
}

/* noise from _sd columns: their median */
static double sd_noise(const mf_table *rec) {
  double s[4096];
  int cnt = 0;
  for (int c = 0; c < rec->n_cols; ++c)
    if (strstr(rec->names[c], "_sd"))
      for (int i = 0; i < rec->n_rows && cnt < 4096; ++i)
        if (isfinite(mf_table_get(rec, i, c)) && mf_table_get(rec, i, c) > 0) s[cnt++] = mf_table_get(rec, i, c);
  if (cnt == 0) return 0.0;
  qsort(s, (size_t)cnt, sizeof *s, cmp_double);
  return s[cnt / 2];
}

/* fit the given parameters from several starts; keep the best */
static int fit_multistart(const mf_pattern *p, const mf_model_options *mo, const mf_table *rec, const char *const *names,
                          int np, const double *starts, int n_starts, double E_start, const char *bparam,
                          mf_fit_result **best) {
  int err = 0;
  double nominal = NAN;
  *best = NULL;
  {                                                      /* the pattern's own value of the baseline parameter */
    mf_model *m0 = NULL;
    if (mf_model_create(p, mo, &m0) == 0) mf_model_get_param(m0, bparam, &nominal);
    mf_model_destroy(&m0);
  }
  /* when the baseline had to move its parameter far (it was compensating for the missing
   * physics), also start the candidate from the pattern's value */
  int n_base = (isfinite(nominal) && nominal > 0 && (E_start > 3 * nominal || E_start < nominal / 3)) ? 2 : 1;
  for (int s = 0; s < n_starts * n_base; ++s) {
    mf_model *m = NULL;
    mf_fit_result *fr = NULL;
    double b0 = s < n_starts ? E_start : nominal;
    err = mf_model_create(p, mo, &m);
    if (!err) err = mf_model_set_param(m, bparam, b0);
    for (int j = 1; !err && j < np; ++j) err = mf_model_set_param(m, names[j], starts[(s % n_starts) * 2 + (j - 1)]);
    if (!err) err = mf_fit(m, rec, names, np, NULL, &fr);
    mf_model_destroy(&m);
    if (err == MF_ERR_MEMORY) return err;
    if (err) { err = 0; continue; }
    if (!*best || fr->rss < (*best)->rss) { mf_fit_result_destroy(best); *best = fr; }
    else mf_fit_result_destroy(&fr);
  }
  return *best ? 0 : MF_ERR_SOLVER;
}

/* starting points for an effect's parameters (pairs: param 0, param 1) */
static int effect_starts(const mf_effect_info *info, const mf_pattern *p, const mf_table *rec, double *st) {
  const mf_strip *s = mf_pattern_strip(p);
  int cb = mf_table_col(rec, "B_mT");
  double Bmax = 0.0, Mmax = 0.0;
  for (int i = 0; i < rec->n_rows; ++i) Bmax = fmax(Bmax, fabs(mf_table_get(rec, i, cb)) * 1e-3);
  for (int i = 0; i < mf_pattern_n_materials(p); ++i) Mmax = fmax(Mmax, mf_pattern_material(p, i)->remanence);
  if (info->id == MF_EFFECT_GRAVITY) {
    for (int k = 0; k < 4; ++k) { st[2 * k] = 9.81; st[2 * k + 1] = 90.0 * k; }
    return 4;
  }
  if (info->id == MF_EFFECT_PARTICLE_ROTATION) {
    double k0 = Mmax * fmax(Bmax, 1e-3) / 0.3;             /* a lag of about 0.3 rad at the top field */
    st[0] = fmin(fmax(k0, 2.0), 1e8);
    st[2] = fmin(fmax(5.0 * k0, 2.0), 1e8);
    return 2;
  }
  if (info->id == MF_EFFECT_FIELD_GRADIENT) {
    double L = s ? s->length : 0.1;                        /* a strip's length (sheets: 0.1 m) */
    st[0] = 2.0 / L;
    st[2] = -2.0 / L;
    return 2;
  }
  if (info->id == MF_EFFECT_SELF_FIELD) {             /* the full Maxwell stress, and half of it */
    st[0] = 1.0;
    st[2] = 0.5;
    return 2;
  }
  if (info->located) {
    st[0] = 0.7;
    st[2] = 1.5;
    return 2;
  }
  st[0] = info->start[0];
  st[2] = 4.0 * info->start[0];
  return 2;
}

/* describe where residuals r miss (obs_rms: their rms per observable, in d's order): the
 * creases and the field range (range: where they exceed twice the noise) */
void diag_locate(const mf_diagnosis *d, const mf_table *rec, const double *r, const int *row, int n, const double *obs_rms,
                   char *where, size_t nwhere, double range[2]) {
  int cb = mf_table_col(rec, "B_mT");
  double Bmin = INFINITY, Bmax = -INFINITY;
  for (int i = 0; i < rec->n_rows; ++i) {
    Bmin = fmin(Bmin, mf_table_get(rec, i, cb));
    Bmax = fmax(Bmax, mf_table_get(rec, i, cb));
  }
  double thr = fmax(2.0 * d->noise, 1e-12), lo = INFINITY, hi = -INFINITY, rmax = 0.0;
  double band_ss[3] = {0, 0, 0};
  int band_n[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    double B = mf_table_get(rec, row[i], cb);
    rmax = fmax(rmax, fabs(r[i]));
    if (fabs(r[i]) > thr) { lo = fmin(lo, B); hi = fmax(hi, B); }
    int b = Bmax > Bmin ? (int)fmin(2.0, floor(3.0 * (B - Bmin) / (Bmax - Bmin + 1e-300))) : 0;
    band_ss[b] += r[i] * r[i];
    band_n[b]++;
  }
  range[0] = isfinite(lo) ? lo : NAN;
  range[1] = isfinite(hi) ? hi : NAN;
  /* which creases */
  int fold_cols[256], nf = 0, big[256], nb = 0;
  double worst = 0.0;
  for (int k = 0; k < d->n_obs; ++k) worst = fmax(worst, obs_rms[k]);
  for (int k = 0; k < d->n_obs && nf < 256; ++k) {
    int c;
    if (sscanf(d->obs_names[k], "fold%d_deg", &c) == 1) {
      fold_cols[nf++] = c;
      if (obs_rms[k] > 0.5 * worst && obs_rms[k] > thr / 2) big[nb++] = c;
    }
  }
  char who[128] = "";
  if (nf > 0 && nb == 1) snprintf(who, sizeof who, "only crease %d", big[0]);
  else if (nf > 0 && nb == nf) snprintf(who, sizeof who, "all creases (1-%d)", fold_cols[nf - 1]);
  else if (nb > 1) {
    int contiguous = 1;
    for (int i = 1; i < nb; ++i) contiguous &= big[i] == big[i - 1] + 1;
    if (contiguous) snprintf(who, sizeof who, "creases %d-%d", big[0], big[nb - 1]);
    else {
      size_t len = (size_t)snprintf(who, sizeof who, "creases");
      for (int i = 0; i < nb && len + 8 < sizeof who; ++i) len += (size_t)snprintf(who + len, sizeof who - len, "%s%d", i ? "," : " ", big[i]);
    }
  } else if (d->n_obs > 0) {
    int kk = 0;
    for (int k = 1; k < d->n_obs; ++k) if (obs_rms[k] > obs_rms[kk]) kk = k;
    snprintf(who, sizeof who, "mostly %s", d->obs_names[kk]);
  }
  double rl = band_n[0] ? sqrt(band_ss[0] / band_n[0]) : 0, rh = band_n[2] ? sqrt(band_ss[2] / band_n[2]) : 0;
  const char *trend = "spread over the field range";
  if (rh > 2.0 * rl && rh > thr / 2) trend = "grows with field";
  else if (rl > 2.0 * rh && rl > thr / 2) trend = "largest at low field";
  /* at zero field? */
  for (int i = 0; i < n; ++i)
    if (fabs(mf_table_get(rec, row[i], cb)) < 1e-9 && fabs(r[i]) > thr) { trend = "present at zero field"; break; }
  if (rmax <= thr) snprintf(where, nwhere, "nowhere beyond noise");
  else snprintf(where, nwhere, "%s, %s", who, trend);
}

int diag_observables(mf_diagnosis *d, const mf_table *rec, const double *r, const int *col, int n) {
  int err = 0;
  double *ss = NULL;
  int *cnt = NULL;
  d->obs_names = (char (*)[48])mf_calloc((size_t)rec->n_cols, 48);
  MF_CHECK_GOTO(d->obs_names != NULL, MF_ERR_MEMORY, "out of memory");
  MF_MALLOC_GOTO(d->obs_rms, rec->n_cols, double);
  MF_MALLOC_GOTO(ss, rec->n_cols, double);
  MF_MALLOC_GOTO(cnt, rec->n_cols, int);
  for (int i = 0; i < n; ++i) { ss[col[i]] += r[i] * r[i]; cnt[col[i]]++; }
  for (int c = 0; c < rec->n_cols; ++c)
    if (cnt[c] > 0) {
      snprintf(d->obs_names[d->n_obs], 48, "%s", rec->names[c]);
      d->obs_rms[d->n_obs++] = sqrt(ss[c] / cnt[c]);
    }
done:
  mf_free(ss);
  mf_free(cnt);
  return err;
}

static int cmp_candidate(const void *a, const void *b) {
  const mf_candidate *x = (const mf_candidate *)a, *y = (const mf_candidate *)b;
  if (x->failed != y->failed) return x->failed - y->failed;
  return (x->bic > y->bic) - (x->bic < y->bic);
}

static int try_candidate(const mf_pattern *p, const mf_model_options *mo, const mf_table *rec, const mf_diagnose_options *o,
                         const mf_diagnosis *d, const mf_effect_info *info, int loc, mf_candidate *c) {
  int err = 0, np = 1 + info->n_params;
  mf_pattern *q = NULL;
  mf_fit_result *fr = NULL;
  char names[3][64];
  const char *nptr[3];
  double starts[16];
  memset(c, 0, sizeof *c);
  snprintf(c->effect, sizeof c->effect, "%s", info->name);
  c->location = loc;
  c->n_params = info->n_params;
  snprintf(names[0], 64, "%s", o->baseline_param);
  for (int k = 0; k < info->n_params; ++k) {
    if (loc) snprintf(names[1 + k], 64, "%s:%d%s%s", info->name, loc, k ? "." : "", k ? info->param[k] : "");
    else snprintf(names[1 + k], 64, "%s%s%s", info->name, k ? "." : "", k ? info->param[k] : "");
    snprintf(c->pname[k], 64, "%s", names[1 + k]);
  }
  for (int k = 0; k < np; ++k) nptr[k] = names[k];
  MF_CALL_GOTO(mf_pattern_clone(p, &q));
  mf_effect e;
  memset(&e, 0, sizeof e);
  snprintf(e.name, sizeof e.name, "%s", info->name);
  e.location = loc;
  e.params[0] = info->start[0];
  e.params[1] = info->n_params > 1 ? info->start[1] : 0.0;
  e.n_params = info->n_params;
  MF_CALL_GOTO(mf_pattern_add_effect(q, &e));
  int ns = effect_starts(info, p, rec, starts);
  err = fit_multistart(q, mo, rec, nptr, np, starts, ns, d->baseline_value, o->baseline_param, &fr);
  if (err == MF_ERR_MEMORY) goto done;
  if (err) {
    err = 0;
    c->failed = c->rejected = 1;
    c->rms = c->bic = c->delta_bic = INFINITY;
    snprintf(c->reason, sizeof c->reason, "the fit found no equilibrium at some field");
    goto done;
  }
  c->baseline_value = fr->value[0];
  for (int k = 0; k < info->n_params; ++k) {
    c->value[k] = fr->value[1 + k];
    c->sigma[k] = fr->sigma[1 + k];
    if (fr->at_bound[1 + k] && !(info->id == MF_EFFECT_GRAVITY && k == 1)) c->on_bound = 1;
  }
  c->rms = fr->rms;
  c->bic = fr->bic;
  c->delta_bic = fr->bic - d->baseline_bic;
  c->prediction = fr->prediction;
  fr->prediction = NULL;
  if (c->on_bound) { c->rejected = 1; snprintf(c->reason, sizeof c->reason, "a parameter sits on its physical bound"); }
  else if (c->delta_bic > -o->min_delta_bic) {
    c->rejected = 1;
    snprintf(c->reason, sizeof c->reason, "no clear improvement (delta BIC %.1f > -%g)", c->delta_bic, o->min_delta_bic);
  } else if (d->noise > 0 && d->baseline_rms - c->rms < 0.25 * d->noise) {
    c->rejected = 1;
    snprintf(c->reason, sizeof c->reason, "improves the rms by less than a quarter of the noise");
  }
done:
  mf_fit_result_destroy(&fr);
  mf_pattern_destroy(&q);
  return err;
}

/* 1 when `name` is in the comma-separated list (NULL: every name) */
static int in_list(const char *list, const char *name) {
  if (!list) return 1;
  size_t n = strlen(name);
  for (const char *c = list; *c;) {
    size_t len = strcspn(c, ",");
    if (len == n && strncmp(c, name, n) == 0) return 1;
    c += len;
    if (*c == ',') c++;
  }
  return 0;
}

static int effect_on(const mf_pattern *p, const char *name, int loc) {
  for (int i = 0; i < mf_pattern_n_effects(p); ++i)
    if (strcmp(mf_pattern_effect(p, i)->name, name) == 0 && mf_pattern_effect(p, i)->location == loc) return 1;
  return 0;
}

void diag_explain(mf_diagnosis *d, const mf_diagnose_options *o) {
  if (d->verdict < 0) {
    const char *why = d->baseline_rms <= 1.5 * d->noise
                          ? "the baseline already fits within the noise"
                          : "no effect of the catalog improves the fit by a clear margin";
    snprintf(d->explanation, sizeof d->explanation,
             "none: %s (baseline rms %.3g, noise %.3g%s). The pattern as written, with %s = %.4g, explains the recording.",
             why, d->baseline_rms, d->noise, d->noise_estimated ? ", estimated from the data" : "", d->baseline_param,
             d->baseline_value);
    return;
  }
  const mf_candidate *c = &d->candidates[d->verdict];
  const mf_effect_info *info = mf_effect_find(c->effect);
  char loc[48] = "";
  if (c->location) snprintf(loc, sizeof loc, " at %s %d", info->located == MF_LOC_CREASE ? "crease" : "patch", c->location);
  char vals[160] = "";
  size_t len = 0;
  for (int k = 0; k < c->n_params; ++k)
    len += (size_t)snprintf(vals + len, sizeof vals - len, "%s%s = %.3g +- %.2g%s%s", k ? ", " : "", info->param[k],
                            c->value[k], c->sigma[k], info->unit[k][0] ? " " : "", info->unit[k]);
  char tie[256] = "";
  if (d->runner_up >= 0) {
    const mf_candidate *t = &d->candidates[d->runner_up];
    snprintf(tie, sizeof tie, " Not clearly distinguishable from %s%s%.0d (BIC %.1f higher only): record more (a wider "
             "field range, the field reversed, the strip turned) to tell them apart.", t->effect, t->location ? ":" : "",
             t->location, t->bic - c->bic);
  }
  snprintf(d->explanation, sizeof d->explanation,
           "%s%s: %s. Fitted %s (with %s = %.4g). The rms falls from %.3g to %.3g (noise %.3g); "
           "delta BIC %.1f against the baseline.%s",
           c->effect, loc, info->physics, vals, o->baseline_param, c->baseline_value, d->rms_before, d->rms_after, d->noise,
           c->delta_bic, tie);
}

/* ---- hold-out: every third row of the recording (rows 2, 5, 8, ... in its order) ---- */

static int is_held(int row) { return row % 3 == 2; }

/* the recording without its held-out rows */
int diag_training_rows(const mf_table *rec, mf_table **out) {
  int err = 0;
  const char **names = NULL;
  MF_MALLOC_GOTO(names, rec->n_cols, const char *);
  for (int j = 0; j < rec->n_cols; ++j) names[j] = rec->names[j];
  err = mf_table_create(rec->n_cols, names, out);
done:
  mf_free(names);
  if (err) return err;
  (*out)->header_line = rec->header_line;
  memcpy((*out)->source, rec->source, sizeof rec->source);
  for (int i = 0; i < rec->n_rows; ++i)
    if (!is_held(i)) MF_CALL(mf_table_add_row(*out, rec->data + (size_t)i * (size_t)rec->n_cols, rec->row_line[i]));
  return 0;
}

/* Fit parameters names [np] of pattern q (from the values v [np]) on the training rows, then
 * the rms of the residuals at the held-out rows of rec; NaN when the fit or the prediction has
 * no solution (MF_ERR_MEMORY is passed on). */
int diag_holdout_rms(const mf_pattern *q, const mf_model_options *mo, const mf_table *rec, const mf_table *train,
                       const char *const *names, const double *v, int np, double *out) {
  int err = 0, n = 0;
  mf_model *m = NULL;
  mf_fit_result *fr = NULL;
  mf_table *pred = NULL;
  double *r = NULL;
  int *row = NULL;
  *out = NAN;
  MF_CALL_GOTO(mf_model_create(q, mo, &m));
  for (int k = 0; k < np; ++k) MF_CALL_GOTO(mf_model_set_param(m, names[k], v[k]));
  if (mf_fit(m, train, names, np, NULL, &fr) != 0) goto solver;
  for (int k = 0; k < np; ++k) MF_CALL_GOTO(mf_model_set_param(m, names[k], fr->value[k]));
  if (mf_model_predict(m, rec, &pred) != 0) goto solver;
  MF_CALL_GOTO(mf_residuals(pred, rec, NULL, NULL, NULL, &n, NULL));
  MF_MALLOC_GOTO(r, n, double);
  MF_MALLOC_GOTO(row, n, int);
  MF_CALL_GOTO(mf_residuals(pred, rec, r, NULL, row, &n, NULL));
  double ss = 0.0;
  int cnt = 0;
  for (int i = 0; i < n; ++i)
    if (is_held(row[i])) { ss += r[i] * r[i]; cnt++; }
  if (cnt > 0) *out = sqrt(ss / cnt);
  goto done;
solver:
  if (mf_error_last()->code == MF_ERR_MEMORY) err = MF_ERR_MEMORY;
done:
  mf_fit_result_destroy(&fr);
  mf_table_destroy(&pred);
  mf_model_destroy(&m);
  mf_free(r);
  mf_free(row);
  return err;
}

/* a candidate's pattern: p with its effect at the fitted values */
static int candidate_pattern(const mf_pattern *p, const mf_candidate *c, mf_pattern **out) {
  const mf_effect_info *info = mf_effect_find(c->effect);
  mf_effect e;
  memset(&e, 0, sizeof e);
  snprintf(e.name, sizeof e.name, "%s", c->effect);
  e.location = c->location;
  e.n_params = info->n_params;
  for (int k = 0; k < info->n_params; ++k) e.params[k] = c->value[k];
  MF_CALL(mf_pattern_clone(p, out));
  int err = mf_pattern_add_effect(*out, &e);
  if (err) mf_pattern_destroy(out);
  return err;
}

/* Hold-out check of the baseline and of the eligible candidates (the first `limit` of them by
 * BIC; all when limit <= 0): an eligible candidate must predict the held-out rows better than
 * the baseline, by a quarter of the noise. */
static int holdout_check(mf_diagnosis *d, const mf_pattern *p, const mf_pattern *pb, const mf_model_options *mo,
                         const mf_table *rec, const mf_diagnose_options *o, int limit) {
  int err = 0;
  mf_table *train = NULL;
  mf_pattern *q = NULL;
  d->baseline_holdout_rms = NAN;
  for (int i = 0; i < d->n_candidates; ++i) d->candidates[i].holdout_rms = NAN;
  if (rec->n_rows < 9) return 0;                                  /* too few rows to spare a third */
  d->n_holdout = rec->n_rows / 3;
  MF_CALL_GOTO(diag_training_rows(rec, &train));
  const char *bn[1] = {o->baseline_param};
  MF_CALL_GOTO(diag_holdout_rms(pb, mo, rec, train, bn, &d->baseline_value, 1, &d->baseline_holdout_rms));
  if (!isfinite(d->baseline_holdout_rms)) goto done;
  for (int i = 0, tried = 0; i < d->n_candidates && (limit <= 0 || tried < limit); ++i) {
    mf_candidate *c = &d->candidates[i];
    if (c->rejected) continue;
    tried++;
    const char *names[3] = {o->baseline_param, c->pname[0], c->pname[1]};
    double v[3] = {c->baseline_value, c->value[0], c->value[1]};
    MF_CALL_GOTO(candidate_pattern(mf_effect_find(c->effect)->id == MF_EFFECT_SELF_FIELD ? p : pb, c, &q));
    MF_CALL_GOTO(diag_holdout_rms(q, mo, rec, train, names, v, 1 + c->n_params, &c->holdout_rms));
    mf_pattern_destroy(&q);
    double margin = d->noise > 0 ? 0.25 * d->noise : 0.0;
    if (!isfinite(c->holdout_rms) || c->holdout_rms > d->baseline_holdout_rms - margin) {
      c->rejected = 1;
      snprintf(c->reason, sizeof c->reason, "fitted without every third row, it predicts those no better than the "
               "baseline (%.3g vs %.3g)", c->holdout_rms, d->baseline_holdout_rms);
    }
  }
done:
  mf_table_destroy(&train);
  mf_pattern_destroy(&q);
  return err;
}

/* The Maxwell-stress method runs the full stress (self-field factor 1) unless the pattern
 * says otherwise; the diagnosis's baseline is the catalog's neutral, s = 0: the interaction
 * of the magnetization with the applied field only, the energy method's physics
 * (docs/mss.md). *out = a copy of p with <effect name="self-field" value="0"/>, or NULL
 * when p is used as it is (not an MSS model, or the pattern sets the self-field itself). */
static int neutral_self_field(const mf_pattern *p, const mf_model_options *mo, mf_pattern **out) {
  *out = NULL;
  if (!mo || mo->engine != MF_ENGINE_FE || mo->fe_method != MF_FE_MSS || effect_on(p, mf_effect_get(MF_EFFECT_SELF_FIELD)->name, 0)) return 0;
  mf_effect e;
  memset(&e, 0, sizeof e);
  snprintf(e.name, sizeof e.name, "%s", mf_effect_get(MF_EFFECT_SELF_FIELD)->name);
  e.n_params = 1;
  e.params[0] = 0.0;
  MF_CALL(mf_pattern_clone(p, out));
  int err = mf_pattern_add_effect(*out, &e);
  if (err) mf_pattern_destroy(out);
  return err;
}

int mf_diagnose(const mf_pattern *p, const mf_model_options *mo, const mf_table *rec, const mf_diagnose_options *opt,
                mf_diagnosis **out) {
  int err = 0, n = 0, weighted = 0, ncand = 0, total = 0;
  mf_diagnose_options o;
  mf_diagnosis *d = NULL;
  mf_model *m = NULL;
  mf_fit_result *fr = NULL;
  double *r = NULL;
  int *col = NULL, *row = NULL;
  mf_crease *cr = NULL;
  int nc = 0;
  mf_pattern *pn = NULL;
  if (opt) o = *opt; else mf_diagnose_options_default(&o);
  if (!o.baseline_param) o.baseline_param = "E";
  MF_CHECK(out != NULL, MF_ERR_USAGE, "mf_diagnose: out is NULL");
  *out = NULL;
  MF_CALL_GOTO(neutral_self_field(p, mo, &pn));
  const mf_pattern *pb = pn ? pn : p;              /* the baseline's pattern */
  MF_MALLOC_GOTO(d, 1, mf_diagnosis);
  d->verdict = -1;
  snprintf(d->baseline_param, sizeof d->baseline_param, "%s", o.baseline_param);
  /* 1. baseline */
  MF_CALL_GOTO(mf_model_create(pb, mo, &m));
  const char *bp[1] = {o.baseline_param};
  MF_CALL_GOTO(mf_fit(m, rec, bp, 1, NULL, &fr));
  d->baseline_value = fr->value[0];
  d->baseline_sigma = fr->sigma[0];
  d->baseline_rms = d->rms_before = d->rms_after = fr->rms;
  d->baseline_bic = fr->bic;
  d->n_points = fr->n_points;
  d->baseline_prediction = fr->prediction;
  fr->prediction = NULL;
  weighted = fr->weighted;
  /* noise */
  d->noise_dof = INFINITY;                 /* a stated noise is taken as exact */
  if (o.noise > 0) d->noise = o.noise;
  else if (weighted) d->noise = 1.0;        /* residuals are in units of sd */
  else {
    int m_diff = 0;
    d->noise = estimate_noise(rec, &m_diff);
    d->noise_estimated = 1;
    d->noise_dof = 0.35 * m_diff;
  }
  if (!weighted && sd_noise(rec) > 0 && o.noise <= 0) {
    d->noise = sd_noise(rec);
    d->noise_estimated = 0;
    d->noise_dof = INFINITY;
  }
  /* 2. locate */
  MF_CALL_GOTO(mf_residuals(d->baseline_prediction, rec, NULL, NULL, NULL, &n, NULL));
  MF_MALLOC_GOTO(r, n, double);
  MF_MALLOC_GOTO(col, n, int);
  MF_MALLOC_GOTO(row, n, int);
  MF_CALL_GOTO(mf_residuals(d->baseline_prediction, rec, r, col, row, &n, NULL));
  MF_CALL_GOTO(diag_observables(d, rec, r, col, n));
  diag_locate(d, rec, r, row, n, d->obs_rms, d->where, sizeof d->where, d->field_range);
  /* 3. candidates */
  const mf_effect_info *cat;
  int ncat;
  mf_effect_catalog(&cat, &ncat);
  int np;
  if (mf_pattern_sheet(p)) {                         /* sheets: creases and patches of the sheet */
    nc = mf_model_n_creases(m);
    np = mf_sheet_n_patches(mf_pattern_sheet(p));
  } else {
    MF_CALL_GOTO(mf_pattern_creases(p, &cr, &nc));
    np = mf_pattern_n_patches(p);
  }
  for (const char *c = o.only; c && *c;) {                        /* names in the list exist */
    size_t len = strcspn(c, ",");
    char nm[64];
    snprintf(nm, sizeof nm, "%.*s", (int)(len < 63 ? len : 63), c);
    MF_CHECK_GOTO(len > 0 && len < 63 && mf_effect_find(nm), MF_ERR_INPUT, "unknown effect \"%s\" in the list of effects to try", nm);
    const mf_effect_info *ni = mf_effect_find(nm);
    MF_CHECK_GOTO(mf_model_has_effect(m, nm), MF_ERR_INPUT, "effect \"%s\" is not implemented by this engine%s%s%s", nm,
                  ni->needs ? " (it needs " : "", ni->needs ? ni->needs : "", ni->needs ? ")" : "");
    c += len;
    if (*c == ',') c++;
  }
  for (int i = 0; i < ncat; ++i) {
    if (!mf_model_has_effect(m, cat[i].name) || !in_list(o.only, cat[i].name)) continue;  /* not in this engine / not asked */
    if (cat[i].located == MF_LOC_CREASE) total += nc;
    else if (cat[i].located == MF_LOC_PATCH) total += np;
    else total++;
  }
  MF_MALLOC_GOTO(d->candidates, total, mf_candidate);
  for (int i = 0; i < ncat; ++i) {
    if (!mf_model_has_effect(m, cat[i].name) || !in_list(o.only, cat[i].name)) continue;
    int nl = cat[i].located == MF_LOC_CREASE ? nc : cat[i].located == MF_LOC_PATCH ? np : 1;
    for (int l = 0; l < nl; ++l) {
      int loc = cat[i].located ? l + 1 : 0;
      if (effect_on(p, cat[i].name, loc)) continue;
      if (cat[i].id == MF_EFFECT_PATCH_INTERACTION && np < 2) continue;
      /* self-field is tried on the pattern as written (the baseline holds it at 0) */
      const mf_pattern *pc = cat[i].id == MF_EFFECT_SELF_FIELD ? p : pb;
      MF_CALL_GOTO(try_candidate(pc, mo, rec, &o, d, &cat[i], loc, &d->candidates[ncand]));
      ncand++;
      d->n_candidates = ncand;
      if (o.progress) o.progress(o.ctx, ncand, total);
    }
  }
  qsort(d->candidates, (size_t)ncand, sizeof *d->candidates, cmp_candidate);
  /* 4. hold-out: the MEK checks every eligible candidate, the FE (minutes per fit) the best two */
  MF_CALL_GOTO(holdout_check(d, p, pb, mo, rec, &o, mo && mo->engine == MF_ENGINE_FE ? 2 : 0));
  /* 5. verdict */
  int mismatch = d->noise <= 0 || d->baseline_rms > 1.5 * d->noise;
  for (int i = 0; i < ncand && mismatch; ++i)
    if (!d->candidates[i].rejected) { d->verdict = i; break; }
  d->runner_up = -1;
  if (d->verdict >= 0) {
    d->rms_after = d->candidates[d->verdict].rms;
    for (int i = d->verdict + 1; i < ncand; ++i)
      if (!d->candidates[i].rejected && d->candidates[i].bic - d->candidates[d->verdict].bic < 2.0) {
        d->runner_up = i;
        break;
      }
  }
  diag_units_of(d, weighted);
  diag_explain(d, &o);
  /* 6. several effects, adequacy, guards, advice */
  MF_CALL_GOTO(diag_verdict_model(d, p, pb, mo, rec, &o));
  MF_CALL_GOTO(mf_pattern_clone(pb, &d->baseline_pattern));
  *out = d;
  d = NULL;
done:
  mf_diagnosis_destroy(&d);
  mf_fit_result_destroy(&fr);
  mf_model_destroy(&m);
  mf_free(r);
  mf_free(col);
  mf_free(row);
  mf_free(cr);
  mf_pattern_destroy(&pn);
  return err;
}
