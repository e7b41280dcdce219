/* Diagnosis beyond one effect: several effects at once (forward selection with joint refits,
 * backward elimination), whether the best model explains the recording (chi-square, runs test:
 * "unexplained"), the model-form and mesh guards, and what to measure next (docs/diagnosis.md).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "diagnose_internal.h"
#include "mf_mesh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- several effects: forward selection, backward elimination ---- */

/* A model: the baseline plus n effects, every parameter fitted jointly. */
typedef struct {
  int n;
  const mf_effect_info *info[MF_DIAG_MAX_EFFECTS];
  int loc[MF_DIAG_MAX_EFFECTS];
  double v[MF_DIAG_MAX_EFFECTS][2], sg[MF_DIAG_MAX_EFFECTS][2];
  double E;                 /* the baseline parameter */
  double rms, bic, holdout;
  int on_bound, failed;
  mf_table *pred;           /* owned */
} combo;

static void effect_pnames(const mf_effect_info *info, int loc, char names[2][64]) {
  for (int k = 0; k < info->n_params; ++k) {
    if (loc) snprintf(names[k], 64, "%s:%d%s%s", info->name, loc, k ? "." : "", k ? info->param[k] : "");
    else snprintf(names[k], 64, "%s%s%s", info->name, k ? "." : "", k ? info->param[k] : "");
  }
}

/* the names and current values of a model's parameters: the baseline's first */
static int combo_params(const combo *cb, const char *bparam, char names[][64], const char **nptr, double *vals) {
  int np = 0;
  snprintf(names[np], 64, "%s", bparam);
  vals[np++] = cb->E;
  for (int e = 0; e < cb->n; ++e) {
    char pn[2][64];
    effect_pnames(cb->info[e], cb->loc[e], pn);
    for (int k = 0; k < cb->info[e]->n_params; ++k) {
      snprintf(names[np], 64, "%s", pn[k]);
      vals[np++] = cb->v[e][k];
    }
  }
  for (int k = 0; k < np; ++k) nptr[k] = names[k];
  return np;
}

/* the model's pattern: self-field is run on the pattern as written, the rest on the baseline's */
static int combo_pattern(const mf_pattern *p, const mf_pattern *pb, const combo *cb, mf_pattern **out) {
  int err = 0, sf = 0;
  for (int e = 0; e < cb->n; ++e) sf |= cb->info[e]->id == MF_EFFECT_SELF_FIELD;
  MF_CALL(mf_pattern_clone(sf ? p : pb, out));
  for (int e = 0; e < cb->n && !err; ++e) {
    mf_effect ef;
    memset(&ef, 0, sizeof ef);
    snprintf(ef.name, sizeof ef.name, "%s", cb->info[e]->name);
    ef.location = cb->loc[e];
    ef.n_params = cb->info[e]->n_params;
    for (int k = 0; k < ef.n_params; ++k) ef.params[k] = cb->v[e][k];
    err = mf_pattern_add_effect(*out, &ef);
  }
  if (err) mf_pattern_destroy(out);
  return err;
}

#define COMBO_MAX_PARAMS (1 + 2 * MF_DIAG_MAX_EFFECTS)

/* one joint fit of every parameter of cb from its current values (a warm start); the result
 * replaces them. A fit without equilibrium marks cb failed (MF_ERR_MEMORY is passed on). */
static int fit_combo_once(const mf_pattern *p, const mf_pattern *pb, const mf_model_options *mo, const mf_table *rec,
                          const char *bparam, combo *cb) {
  int err = 0;
  char names[COMBO_MAX_PARAMS][64];
  const char *nptr[COMBO_MAX_PARAMS];
  double v[COMBO_MAX_PARAMS];
  mf_pattern *q = NULL;
  mf_model *m = NULL;
  mf_fit_result *fr = NULL;
  int np = combo_params(cb, bparam, names, nptr, v);
  cb->failed = 1;
  MF_CALL_GOTO(combo_pattern(p, pb, cb, &q));
  MF_CALL_GOTO(mf_model_create(q, mo, &m));
  for (int k = 0; k < np; ++k) MF_CALL_GOTO(mf_model_set_param(m, nptr[k], v[k]));
  if (mf_fit(m, rec, nptr, np, NULL, &fr) != 0) {
    if (mf_error_last()->code == MF_ERR_MEMORY) err = MF_ERR_MEMORY;
    goto done;
  }
  cb->failed = cb->on_bound = 0;
  cb->E = fr->value[0];
  for (int e = 0, k0 = 1; e < cb->n; k0 += cb->info[e]->n_params, ++e)
    for (int k = 0; k < cb->info[e]->n_params; ++k) {
      cb->v[e][k] = fr->value[k0 + k];
      cb->sg[e][k] = fr->sigma[k0 + k];
      if (fr->at_bound[k0 + k] && !(cb->info[e]->id == MF_EFFECT_GRAVITY && k == 1)) cb->on_bound = 1;
    }
  cb->rms = fr->rms;
  cb->bic = fr->bic;
  cb->holdout = NAN;
  mf_table_destroy(&cb->pred);
  cb->pred = fr->prediction;
  fr->prediction = NULL;
done:
  mf_fit_result_destroy(&fr);
  mf_model_destroy(&m);
  mf_pattern_destroy(&q);
  return err;
}

/* the joint fit; when it finds no equilibrium from the warm start, once more with the last
 * effect at its catalog start */
static int fit_combo(const mf_pattern *p, const mf_pattern *pb, const mf_model_options *mo, const mf_table *rec,
                     const char *bparam, combo *cb) {
  combo save = *cb;
  save.pred = NULL;
  MF_CALL(fit_combo_once(p, pb, mo, rec, bparam, cb));
  if (!cb->failed || cb->n == 0) return 0;
  mf_table *keep = cb->pred;
  *cb = save;
  cb->pred = keep;
  for (int k = 0; k < cb->info[cb->n - 1]->n_params; ++k) cb->v[cb->n - 1][k] = cb->info[cb->n - 1]->start[k];
  return fit_combo_once(p, pb, mo, rec, bparam, cb);
}

static int combo_holdout(const mf_pattern *p, const mf_pattern *pb, const mf_model_options *mo, const mf_table *rec,
                         const mf_table *train, const char *bparam, combo *cb) {
  char names[COMBO_MAX_PARAMS][64];
  const char *nptr[COMBO_MAX_PARAMS];
  double v[COMBO_MAX_PARAMS];
  mf_pattern *q = NULL;
  int np = combo_params(cb, bparam, names, nptr, v);
  MF_CALL(combo_pattern(p, pb, cb, &q));
  int err = diag_holdout_rms(q, mo, rec, train, nptr, v, np, &cb->holdout);
  mf_pattern_destroy(&q);
  return err;
}

static void combo_clear(combo *cb) { mf_table_destroy(&cb->pred); }

static int combo_has(const combo *cb, const mf_candidate *c) {
  for (int e = 0; e < cb->n; ++e)
    if (strcmp(cb->info[e]->name, c->effect) == 0 && cb->loc[e] == c->location) return 1;
  return 0;
}

static int same_effects(const combo *a, const combo *b) {
  if (a->n != b->n) return 0;
  for (int i = 0; i < a->n; ++i) {
    int found = 0;
    for (int j = 0; j < b->n; ++j) found |= a->info[i] == b->info[j] && a->loc[i] == b->loc[j];
    if (!found) return 0;
  }
  return 1;
}

/* The single-effect candidates a second or third effect is drawn from. The first effect masks
 * the second in the single-effect ranking (in `synth accordion4 --effect crease-stiffness:1=2
 * --effect hinge-stiffening=2` the true crease-stiffness:1 ranks 10th of 14 alone, with a
 * positive delta BIC), so the MEK (a joint fit takes ~50 ms) tries every candidate that found
 * an equilibrium: K = all. The FE takes minutes per fit: K = 2, the best two by BIC. */
static int second_effect_limit(const mf_model_options *mo) { return mo && mo->engine == MF_ENGINE_FE ? 2 : 1 << 20; }

/* Forward selection from the single-effect verdict: add the candidate whose joint fit lowers
 * BIC most, provided it clears the margin (delta BIC < -min_delta_bic), sits on no bound,
 * improves the rms by a quarter of the noise and predicts the held-out rows better than the
 * current model by a quarter of the noise; up to MF_DIAG_MAX_EFFECTS effects. */
static void keep_rival(combo *rival, const combo *t) {
  if (rival->n == 0 || t->bic < rival->bic) {
    *rival = *t;
    rival->pred = NULL;
  }
}

static int forward_selection(const mf_diagnosis *d, const mf_pattern *p, const mf_pattern *pb, const mf_model_options *mo,
                             const mf_table *rec, const mf_table *train, const mf_diagnose_options *o, combo *cur,
                             combo *rival) {
  int err = 0, K = second_effect_limit(mo);
  combo *trial = NULL;
  int *order = NULL;
  MF_MALLOC_GOTO(trial, d->n_candidates + 1, combo);
  MF_MALLOC_GOTO(order, d->n_candidates + 1, int);
  double margin = d->noise > 0 ? 0.25 * d->noise : 0.0;
  while (cur->n < MF_DIAG_MAX_EFFECTS) {
    int nt = 0;
    for (int i = 0, tried = 0; i < d->n_candidates && tried < K; ++i) {
      const mf_candidate *c = &d->candidates[i];
      const mf_effect_info *info = mf_effect_find(c->effect);
      if (c->failed || combo_has(cur, c)) continue;
      int dup = 0;                                   /* an unlocated effect enters once */
      for (int e = 0; e < cur->n; ++e) dup |= !info->located && cur->info[e] == info;
      if (dup) continue;
      tried++;
      combo *t = &trial[nt];
      *t = *cur;
      t->pred = NULL;
      t->info[t->n] = info;
      t->loc[t->n] = c->location;
      for (int k = 0; k < info->n_params; ++k) t->v[t->n][k] = c->value[k];   /* warm: its single fit */
      t->n++;
      MF_CALL_GOTO(fit_combo(p, pb, mo, rec, o->baseline_param, t));
      if (!t->failed) { order[nt] = nt; nt++; } else combo_clear(t);
    }
    for (int i = 1; i < nt; ++i)                     /* by BIC */
      for (int j = i; j > 0 && trial[order[j]].bic < trial[order[j - 1]].bic; --j) { int x = order[j]; order[j] = order[j - 1]; order[j - 1] = x; }
    int pick = -1;
    for (int i = 0, checked = 0; i < nt && checked < 3 && pick < 0; ++i) {
      combo *t = &trial[order[i]];
      if (t->on_bound) continue;
      if (t->bic - cur->bic > -o->min_delta_bic) break;           /* sorted: no later one clears it */
      if (d->noise > 0 && cur->rms - t->rms < margin) continue;
      checked++;
      if (train && isfinite(cur->holdout)) {
        MF_CALL_GOTO(combo_holdout(p, pb, mo, rec, train, o->baseline_param, t));
        if (!isfinite(t->holdout) || t->holdout > cur->holdout - margin) continue;
      }
      pick = order[i];
    }
    for (int i = 0; pick >= 0 && i < nt; ++i)       /* the best other addition: a rival model */
      if (order[i] != pick && !trial[order[i]].on_bound) { keep_rival(rival, &trial[order[i]]); break; }
    if (pick >= 0) {
      combo_clear(cur);
      *cur = trial[pick];
      trial[pick].pred = NULL;
    }
    for (int i = 0; i < nt; ++i) combo_clear(&trial[i]);
    if (pick < 0) break;
  }
done:
  for (int i = 0; i < d->n_candidates + 1 && trial; ++i) combo_clear(&trial[i]);
  mf_free(trial);
  mf_free(order);
  return err;
}

/* Backward elimination: drop the effect whose removal costs least, while that cost is below the
 * margin (the effect does not earn min_delta_bic in the presence of the others). */
static int backward_elimination(const mf_pattern *p, const mf_pattern *pb, const mf_model_options *mo, const mf_table *rec,
                                const mf_diagnose_options *o, combo *cur) {
  int err = 0;
  while (cur->n >= 2) {
    combo best;
    memset(&best, 0, sizeof best);
    best.failed = 1;
    for (int j = 0; j < cur->n; ++j) {
      combo t = *cur;
      t.pred = NULL;
      for (int e = j; e + 1 < t.n; ++e) {
        t.info[e] = t.info[e + 1];
        t.loc[e] = t.loc[e + 1];
        memcpy(t.v[e], t.v[e + 1], sizeof t.v[e]);
      }
      t.n--;
      MF_CALL_GOTO(fit_combo(p, pb, mo, rec, o->baseline_param, &t));
      if (!t.failed && !t.on_bound && (best.failed || t.bic < best.bic)) { combo_clear(&best); best = t; }
      else combo_clear(&t);
    }
    if (best.failed || best.bic - cur->bic >= o->min_delta_bic) { combo_clear(&best); break; }
    combo_clear(cur);
    *cur = best;
  }
done:
  return err;
}

static void combo_to_effects(const combo *cb, mf_diag_effect *out) {
  for (int e = 0; e < cb->n; ++e) {
    mf_diag_effect *x = &out[e];
    memset(x, 0, sizeof *x);
    snprintf(x->effect, sizeof x->effect, "%s", cb->info[e]->name);
    x->location = cb->loc[e];
    x->n_params = cb->info[e]->n_params;
    effect_pnames(cb->info[e], cb->loc[e], x->pname);
    for (int k = 0; k < x->n_params; ++k) { x->value[k] = cb->v[e][k]; x->sigma[k] = cb->sg[e][k]; }
  }
}

/* ---- is the best model good enough? ---- */

/* residuals of prediction `pred` against rec: *r, *col, *row (owned by the caller), *n */
static int residuals_of(const mf_table *pred, const mf_table *rec, double **r, int **col, int **row, int *n) {
  int err = 0;
  *r = NULL; *col = NULL; *row = NULL;
  MF_CALL(mf_residuals(pred, rec, NULL, NULL, NULL, n, NULL));
  MF_MALLOC_GOTO(*r, *n + 1, double);
  MF_MALLOC_GOTO(*col, *n + 1, int);
  MF_MALLOC_GOTO(*row, *n + 1, int);
  MF_CALL_GOTO(mf_residuals(pred, rec, *r, *col, *row, n, NULL));
done:
  if (err) { mf_free(*r); mf_free(*col); mf_free(*row); *r = NULL; *col = NULL; *row = NULL; }
  return err;
}

/* Wald-Wolfowitz runs test of the residual signs along B, per observable, pooled:
 * z = sum (R - mu) / sqrt(sum var), mu = 2 n+ n- / n + 1, var = (mu - 1)(mu - 2) / (n - 1).
 * Too few runs (z < -3, one-sided p ~ 0.001) means a smooth, structured residual. */
static double runs_test(const mf_table *rec, const double *r, const int *col, const int *row, int n) {
  int cb = mf_table_col(rec, "B_mT");
  double num = 0.0, var = 0.0;
  int *idx = (int *)mf_malloc((size_t)(n + 1) * sizeof(int));
  if (!idx) return NAN;
  for (int c = 0; c < rec->n_cols; ++c) {
    int m = 0;
    for (int i = 0; i < n; ++i) if (col[i] == c) idx[m++] = i;
    if (m < 4) continue;
    for (int i = 1; i < m; ++i)
      for (int j = i; j > 0 && mf_table_get(rec, row[idx[j]], cb) < mf_table_get(rec, row[idx[j - 1]], cb); --j) {
        int t = idx[j]; idx[j] = idx[j - 1]; idx[j - 1] = t;
      }
    int np = 0, nm = 0, runs = 0, last = 0;
    for (int i = 0; i < m; ++i) {
      double x = r[idx[i]];
      int sg = x > 0 ? 1 : x < 0 ? -1 : 0;
      if (!sg) continue;
      if (sg > 0) np++; else nm++;
      if (sg != last) runs++;
      last = sg;
    }
    int nn = np + nm;
    if (np == 0 || nm == 0 || nn < 4) { if (nn >= 4) { num += 1.0 - (nn / 2.0 + 1.0); var += (nn / 2.0) * (nn / 2.0 - 1) / (nn - 1); } continue; }
    double mu = 2.0 * np * nm / nn + 1.0;
    num += runs - mu;
    var += (mu - 1.0) * (mu - 2.0) / (nn - 1.0);
  }
  mf_free(idx);
  return var > 0 ? num / sqrt(var) : NAN;
}

/* per-observable rms of residuals r, in the order of d->obs_names */
static void obs_rms_of(const mf_diagnosis *d, const mf_table *rec, const double *r, const int *col, int n, double *out) {
  for (int k = 0; k < d->n_obs; ++k) {
    int c = mf_table_col(rec, d->obs_names[k]), cnt = 0;
    double ss = 0.0;
    for (int i = 0; i < n; ++i) if (col[i] == c) { ss += r[i] * r[i]; cnt++; }
    out[k] = cnt ? sqrt(ss / cnt) : 0.0;
  }
}

static int table_copy(const mf_table *t, mf_table **out) {
  int err = 0;
  const char **names = NULL;
  *out = NULL;
  MF_MALLOC_GOTO(names, t->n_cols, const char *);
  for (int j = 0; j < t->n_cols; ++j) names[j] = t->names[j];
  MF_CALL_GOTO(mf_table_create(t->n_cols, names, out));
  for (int i = 0; i < t->n_rows; ++i) MF_CALL_GOTO(mf_table_add_row(*out, t->data + (size_t)i * (size_t)t->n_cols, 0));
done:
  if (err) mf_table_destroy(out);
  mf_free(names);
  return err;
}

/* the observables' units: "sd" when weighted, else "deg" when an angle is recorded, "mm" for
 * tip positions only, "mN" for a force only */
void diag_units_of(mf_diagnosis *d, int weighted) {
  int deg = 0, mm = 0;
  for (int k = 0; k < d->n_obs; ++k) {
    deg |= strstr(d->obs_names[k], "_deg") != NULL;
    mm |= strstr(d->obs_names[k], "_mm") != NULL;
  }
  snprintf(d->rms_units, sizeof d->rms_units, "%s", weighted ? "sd" : deg ? "deg" : mm ? "mm" : "mN");
}

/* The 0.998 quantile of F(n1, n2) (n2 = INFINITY: chi2(n1) / n1), Paulson's approximation
 * (Wilson-Hilferty on both chi-squares; against 20000 draws: 6.45 for 6.39 at (42, 10), 3.02
 * for 3.18 at (42, 26), 1.75 for 1.75 at (240, 80), 1.75 for 1.73 at (42, inf); it
 * overestimates below n2 ~ 8). INFINITY when n2 is too small for any limit. */
static double f_quantile_998(double n1, double n2) {
  const double z = 2.878;
  double p = 2.0 / (9.0 * n1), q = isfinite(n2) ? 2.0 / (9.0 * n2) : 0.0, a = 1.0 - q, b = 1.0 - p;
  double A = a * a - z * z * q, disc = a * a * b * b - A * (b * b - z * z * p);
  if (A <= 0.0 || disc < 0.0) return INFINITY;
  double u = (a * b + sqrt(disc)) / A;
  return u * u * u;
}

/* The rms above which a model of np_model parameters misses by its size alone: under pure
 * noise rss / (n_dof noise^2) of its residual over the noise estimate's is F(n_dof, noise_dof)
 * (a stated noise: chi2(n_dof) / n_dof), so the limit is noise sqrt(F_0.998 n_dof / n); at
 * least 1.25 noise (a stated noise is trusted to 25 %). */
static double rms_limit_of(const mf_diagnosis *d, int np_model) {
  double ndof = (double)(d->n_points - np_model);
  if (!(d->noise > 0) || ndof < 1.0) return INFINITY;
  double f = f_quantile_998(ndof, d->noise_dof > 0 ? d->noise_dof : INFINITY);
  return d->noise * fmax(1.25, sqrt(f * ndof / d->n_points));
}

/* The rms beyond which a model would miss against a well-known noise of the estimate's size:
 * 1.5 times an estimated noise (the noise's scatter left out), 1.25 times a stated one. */
static double rms_tentative_of(const mf_diagnosis *d) { return (d->noise_estimated ? 1.5 : 1.25) * d->noise; }

/* the chi2 test of assess_model on an rms alone (no residual structure), at the stricter of its
 * two limits: the search for a better model goes on while a fit is only tentative */
static int fits_noise(const mf_diagnosis *d, double rms, int np_model) {
  if (!(d->noise > 0) || d->n_points <= np_model) return 1;
  double ndof = (double)(d->n_points - np_model), chi2 = rms * rms * d->n_points / (d->noise * d->noise);
  return chi2 <= ndof + 3.0 * sqrt(2.0 * ndof) || rms <= fmin(rms_limit_of(d, np_model), rms_tentative_of(d));
}

/* Does the best model (prediction pred, np_model parameters) still miss clearly?
 * chi2 = rss / noise^2 against its distribution for pure noise, chi2(n_dof) with mean n_dof and
 * sd sqrt(2 n_dof): a miss needs chi2 > n_dof + 3 sqrt(2 n_dof) (p ~ 0.002 for the n here) and
 * either rms above rms_limit_of (the same test with the noise estimate's own scatter: an
 * estimate from the 32 third differences of 11 rows of 4 folds has nu = 11 and the limit is
 * 2.3 times it) or a strongly structured residual (runs z < -4), which does not depend on the
 * noise's size. Between 1.5 times an estimated noise and that limit the model is tentative: a
 * miss against a well-known noise, no evidence of one against this estimate. */
static int assess_model(mf_diagnosis *d, const mf_table *rec, const mf_table *pred, int np_model, double *res_obs_rms) {
  int err = 0, n = 0, *col = NULL, *row = NULL;
  double *r = NULL;
  d->chi2 = d->chi2_limit = d->runs_z = d->rms_limit = NAN;
  d->tentative = 0;
  d->residual_range[0] = d->residual_range[1] = NAN;
  snprintf(d->residual_where, sizeof d->residual_where, "nowhere beyond noise");
  MF_CALL_GOTO(residuals_of(pred, rec, &r, &col, &row, &n));
  double rss = 0.0;
  for (int i = 0; i < n; ++i) rss += r[i] * r[i];
  obs_rms_of(d, rec, r, col, n, res_obs_rms);
  diag_locate(d, rec, r, row, n, res_obs_rms, d->residual_where, sizeof d->residual_where, d->residual_range);
  d->runs_z = runs_test(rec, r, col, row, n);
  if (d->noise > 0 && n > np_model) {
    double ndof = (double)(n - np_model), rms = sqrt(rss / n);
    d->chi2 = rss / (d->noise * d->noise);
    d->chi2_limit = ndof + 3.0 * sqrt(2.0 * ndof);
    d->rms_limit = rms_limit_of(d, np_model);
    int structured = isfinite(d->runs_z) && d->runs_z < -4.0;
    d->unexplained = d->chi2 > d->chi2_limit && (rms > d->rms_limit || structured);
    d->tentative = !d->unexplained && d->chi2 > d->chi2_limit && rms > rms_tentative_of(d);
    d->unexplained_by = d->unexplained ? 1 : 0;
  }
done:
  mf_free(r);
  mf_free(col);
  mf_free(row);
  return err;
}

/* rms of (model - baseline) over rms of the recorded observables about their means, in the
 * residuals' units: how large a part of the response the effects change */
static int explained_fraction(mf_diagnosis *d, const mf_table *rec, const mf_table *pred) {
  int err = 0, n0 = 0, n1 = 0, *c0 = NULL, *w0 = NULL, *c1 = NULL, *w1 = NULL;
  double *r0 = NULL, *r1 = NULL, *mean = NULL;
  int *cnt = NULL;
  d->explained_fraction = NAN;
  MF_CALL_GOTO(residuals_of(d->baseline_prediction, rec, &r0, &c0, &w0, &n0));
  MF_CALL_GOTO(residuals_of(pred, rec, &r1, &c1, &w1, &n1));
  if (n0 != n1 || n0 == 0) goto done;
  MF_MALLOC_GOTO(mean, rec->n_cols, double);
  MF_MALLOC_GOTO(cnt, rec->n_cols, int);
  double dss = 0.0, sss = 0.0;
  /* recorded value / sd = baseline prediction / sd - residual; the signal about each
   * observable's mean, in the residuals' units */
  for (int i = 0; i < n0; ++i) {
    double v = mf_table_get(rec, w0[i], c0[i]);
    char sdn[64];
    snprintf(sdn, sizeof sdn, "%s_sd", rec->names[c0[i]]);
    int cs = strcmp(d->rms_units, "sd") == 0 ? mf_table_col(rec, sdn) : -1;
    double y = cs >= 0 ? v / mf_table_get(rec, w0[i], cs) : v;
    r0[i] = r1[i] - r0[i];                      /* model - baseline */
    dss += r0[i] * r0[i];
    r1[i] = y;
    mean[c0[i]] += y;
    cnt[c0[i]]++;
  }
  for (int i = 0; i < n0; ++i) {
    double y = r1[i] - mean[c0[i]] / cnt[c0[i]];
    sss += y * y;
  }
  if (sss > 0) d->explained_fraction = sqrt(dss / sss);
done:
  mf_free(r0); mf_free(c0); mf_free(w0);
  mf_free(r1); mf_free(c1); mf_free(w1);
  mf_free(mean); mf_free(cnt);
  return err;
}

/* ---- guards ---- */

/* The model-form check of the MEK (rigid links joined by elastic hinges): a recording made by a
 * richer model leaves a smooth residual on every crease (runs z < -3 and each fold's residual
 * rms above half the largest), or is "explained" by an effect that changes the prediction by
 * less than the MEK's own idealisation error. That error (the MEK-FE gap of mek_fe_gap below,
 * over the rms of the recorded response about its mean) measured 1.4-2.3 % on accordion4,
 * zigzag6 and acc3 and 15 % on the doubly clamped accordion2 (docs/diagnosis.md); an effect
 * that changes the prediction by less than MF_MODEL_FORM_FRACTION of the response is not told
 * apart from it. The single-effect suite's effects change it by 8.6 % or more. */
#define MF_MODEL_FORM_FRACTION 0.03

static int is_mek(const mf_model_options *mo, const mf_pattern *p) {
  return (!mo || (mo->engine == MF_ENGINE_MEK && !mo->engine_name)) && !mf_pattern_sheet(p);
}

/* one forward prediction of the pattern with the baseline parameter at value (engine options
 * fo); *ok 0 when the engine cannot run it (not an error) */
static int predict_at(const mf_diagnosis *d, const mf_pattern *pb, const mf_model_options *fo, double value,
                      const mf_table *rec, mf_table **out, int *ok) {
  mf_model *m = NULL;
  *out = NULL;
  *ok = mf_model_create(pb, fo, &m) == 0 && mf_model_set_param(m, d->baseline_param, value) == 0 &&
        mf_model_predict(m, rec, out) == 0;
  int err = !*ok && mf_error_last()->code == MF_ERR_MEMORY ? MF_ERR_MEMORY : 0;
  mf_model_destroy(&m);
  if (!*ok) mf_table_destroy(out);
  return err;
}

/* r less its least-squares projection on v [n]; returns the rms of what is left */
static double rms_without(const double *r, const double *v, int n) {
  double rv = 0.0, vv = 0.0, ss = 0.0;
  for (int i = 0; i < n; ++i) { rv += r[i] * v[i]; vv += v[i] * v[i]; }
  double a = vv > 0 ? rv / vv : 0.0;
  for (int i = 0; i < n; ++i) ss += (r[i] - a * v[i]) * (r[i] - a * v[i]);
  return n > 0 ? sqrt(ss / n) : NAN;
}

/* The MEK against the FE (energy method, default mesh) on the fitted baseline. The MEK at 1.01
 * times its fitted baseline value gives the direction v a refit moves the prediction; the FE at
 * the MEK's value gives the gap (rms of FE - MEK less its part along v) and, with v, a first
 * estimate of the FE's own baseline value (the two engines' values differ by up to 40 %: the
 * doubly clamped accordion2); a second FE solve there, less its part along the secant of the two
 * FE solves, is the FE baseline refitted (*fe_rms). Both in the residuals' units; NaN when the
 * FE cannot run the pattern. The FE mesh: density_scale times the default nodes per mm^2. The
 * second FE solve only when the FE refitted could come within fe_rms_of_interest. */
static int mek_fe_gap(const mf_diagnosis *d, const mf_pattern *pb, const mf_model_options *mo, const mf_table *rec,
                      double density_scale, double fe_rms_of_interest, double *gap, double *fe_rms) {
  int err = 0, ok = 0, n0 = 0, n1 = 0, n2 = 0, n3 = 0;
  int *c0 = NULL, *w0 = NULL, *c1 = NULL, *w1 = NULL, *c2 = NULL, *w2 = NULL, *c3 = NULL, *w3 = NULL;
  double *r0 = NULL, *r1 = NULL, *r2 = NULL, *r3 = NULL;
  mf_table *fe = NULL, *fe2 = NULL, *mek = NULL;
  mf_model_options fo, mk;
  if (mo) fo = *mo; else mf_model_options_default(&fo);
  mk = fo;
  fo.engine = MF_ENGINE_FE;
  fo.engine_name = NULL;
  fo.fe_method = MF_FE_ZEEMAN;
  fo.min_eig = 0;
  if (density_scale != 1.0 && !fo.fe_mesh) {
    double base = fo.fe_dof_density;
    if (!(base > 0)) mf_mesh_defaults(pb, 0, &base, NULL);
    fo.fe_dof_density = density_scale * base;
  }
  *gap = *fe_rms = NAN;
  MF_CALL_GOTO(predict_at(d, pb, &fo, d->baseline_value, rec, &fe, &ok));
  if (ok) MF_CALL_GOTO(predict_at(d, pb, &mk, 1.01 * d->baseline_value, rec, &mek, &ok));
  if (!ok) goto done;
  MF_CALL_GOTO(residuals_of(d->baseline_prediction, rec, &r0, &c0, &w0, &n0));   /* MEK - rec */
  MF_CALL_GOTO(residuals_of(fe, rec, &r1, &c1, &w1, &n1));                       /* FE - rec */
  MF_CALL_GOTO(residuals_of(mek, rec, &r2, &c2, &w2, &n2));                      /* MEK(1.01) - rec */
  if (n0 != n1 || n0 != n2 || n0 == 0) goto done;
  double rv = 0.0, vv = 0.0;
  for (int i = 0; i < n0; ++i) {
    r2[i] -= r0[i];                        /* v = MEK(1.01 value) - MEK */
    rv += r1[i] * r2[i];
    vv += r2[i] * r2[i];
  }
  for (int i = 0; i < n0; ++i) r0[i] = r1[i] - r0[i];    /* FE - MEK */
  *gap = rms_without(r0, r2, n0);
  /* the MEK's baseline residual is orthogonal to v (it is fitted), so to first order in the
   * refit's change the FE refitted cannot come closer than baseline rms - gap; the change can be
   * large (accordion2: 40 %, gap 1.11, the refit at 0.09 below the bound's 0.25, 1.14 gaps below
   * the baseline), so no second solve only when baseline rms - 2 gap is beyond interest */
  if (!(d->baseline_rms - 2.0 * *gap <= fe_rms_of_interest)) goto done;
  /* the FE's value to first order: FE + a v fits best, a in steps of 1 % (at most a factor 2) */
  double a = vv > 0 ? fmax(-70.0, fmin(70.0, -rv / vv)) : 0.0, value2 = d->baseline_value * pow(1.01, a);
  MF_CALL_GOTO(predict_at(d, pb, &fo, value2, rec, &fe2, &ok));
  if (!ok) goto done;
  MF_CALL_GOTO(residuals_of(fe2, rec, &r3, &c3, &w3, &n3));                      /* FE(value2) - rec */
  if (n3 != n0) goto done;
  for (int i = 0; i < n0; ++i) r1[i] = r3[i] - r1[i];    /* the secant */
  *fe_rms = rms_without(r3, r1, n0);
done:
  mf_table_destroy(&fe);
  mf_table_destroy(&fe2);
  mf_table_destroy(&mek);
  mf_free(r0); mf_free(c0); mf_free(w0);
  mf_free(r1); mf_free(c1); mf_free(w1);
  mf_free(r2); mf_free(c2); mf_free(w2);
  mf_free(r3); mf_free(c3); mf_free(w3);
  return err;
}

/* The MEK's model-form suspicion. Signs: a smooth residual (runs z < -3) on at least two
 * thirds of the observables at over half the largest observable's rms when the best model
 * misses; effects that change the prediction by less than MF_MODEL_FORM_FRACTION of the
 * response; or any effect named at all. Then the FE weighs it: the suspicion stands when the
 * MEK-FE gap is at least half the baseline's mismatch beyond the noise, sqrt(rms^2 - noise^2),
 * after the first two signs (or when the FE cannot run the pattern), and when the FE baseline
 * alone, refitted, fits the recording about as well as the MEK with its effects (within 1.25
 * times its rms: the effects stand in for the rigid-link idealisation) after any named effect.
 * The last one is first screened on a mesh of a quarter of the default nodes: the FE refitted
 * does not come closer than baseline rms - 2 gap (mek_fe_gap), and 1.5 coarse gaps bound the
 * gap (the coarse mesh's gap errs by 0.07 deg on accordion4's 0.2). */
static int model_form_check(mf_diagnosis *d, const mf_model_options *mo, const mf_pattern *pb, const mf_table *rec,
                            const double *res_obs_rms) {
  d->model_form_suspect = 0;
  d->model_form_fe_explains = 0;
  d->model_form_gap = d->model_form_fe_rms = NAN;
  if (!is_mek(mo, pb) || !(d->noise > 0)) return 0;
  double worst = 0.0;
  int nf = 0, big = 0;
  for (int k = 0; k < d->n_obs; ++k) worst = fmax(worst, res_obs_rms[k]);
  for (int k = 0; k < d->n_obs; ++k) {
    nf++;
    big += res_obs_rms[k] > 0.5 * worst;
  }
  int smooth_everywhere = d->unexplained && nf > 0 && 3 * big >= 2 * nf && isfinite(d->runs_z) && d->runs_z < -3.0;
  int tiny = d->n_effects > 0 && isfinite(d->explained_fraction) && d->explained_fraction < MF_MODEL_FORM_FRACTION;
  if (!smooth_everywhere && !tiny && d->n_effects == 0) return 0;
  double of_interest = d->n_effects > 0 ? 1.25 * d->model_rms : -INFINITY, fe_rms = NAN;
  if (!smooth_everywhere && !tiny) {                       /* named effects alone: screen */
    double coarse = NAN;
    MF_CALL(mek_fe_gap(d, pb, mo, rec, 0.25, -INFINITY, &coarse, &fe_rms));
    d->model_form_gap = coarse;
    if (!isfinite(coarse) || d->baseline_rms - 3.0 * coarse > of_interest) return 0;
  }
  MF_CALL(mek_fe_gap(d, pb, mo, rec, 1.0, of_interest, &d->model_form_gap, &d->model_form_fe_rms));
  double excess = sqrt(fmax(d->baseline_rms * d->baseline_rms - d->noise * d->noise, 0.0));
  if (smooth_everywhere || tiny)
    d->model_form_suspect = !isfinite(d->model_form_gap) || d->model_form_gap >= 0.5 * excess;
  if (d->n_effects > 0 && isfinite(d->model_form_fe_rms) && d->model_form_fe_rms <= of_interest) {
    d->model_form_fe_explains = 1;
    d->model_form_suspect = 1;
  }
  return 0;
}

/* The discretisation error of an FE baseline: the fitted baseline once more on the finer mesh of
 * mf_model_options_finer, the rms difference of the two predictions in the residuals' units. One forward
 * solve; NaN when that mesh cannot be made or solved. */
static int mesh_guard(mf_diagnosis *d, const mf_pattern *pb, const mf_model_options *mo, const mf_table *rec) {
  int err = 0, n0 = 0, n1 = 0, *c0 = NULL, *w0 = NULL, *c1 = NULL, *w1 = NULL;
  double *r0 = NULL, *r1 = NULL;
  mf_model *m = NULL;
  mf_table *fine = NULL;
  mf_model_options fo;
  d->discretisation_error = NAN;
  d->fine_dof_density = 0.0;
  d->fine_layers = 0;
  if (!mf_model_options_finer(pb, mo, &fo, &d->fine_dof_density, &d->fine_layers)) return 0;
  if (mf_model_create(pb, &fo, &m) != 0 || mf_model_set_param(m, d->baseline_param, d->baseline_value) != 0 ||
      mf_model_predict(m, rec, &fine) != 0) {
    if (mf_error_last()->code == MF_ERR_MEMORY) err = MF_ERR_MEMORY;
    goto done;
  }
  MF_CALL_GOTO(residuals_of(d->baseline_prediction, rec, &r0, &c0, &w0, &n0));
  MF_CALL_GOTO(residuals_of(fine, rec, &r1, &c1, &w1, &n1));
  if (n0 == n1 && n0 > 0) {
    double ss = 0.0;
    for (int i = 0; i < n0; ++i) ss += (r1[i] - r0[i]) * (r1[i] - r0[i]);
    d->discretisation_error = sqrt(ss / n0);
  }
done:
  mf_model_destroy(&m);
  mf_table_destroy(&fine);
  mf_free(r0); mf_free(c0); mf_free(w0);
  mf_free(r1); mf_free(c1); mf_free(w1);
  return err;
}

/* ---- what to measure next ---- */

/* model cb's response at fields B [nB] (T); gravity reversed when flip_g */
static int combo_solve(const mf_pattern *p, const mf_pattern *pb, const mf_model_options *mo, const char *bparam,
                       const combo *cb, const double *B, int nB, int flip_g, mf_table **out) {
  int err = 0;
  char names[COMBO_MAX_PARAMS][64];
  const char *nptr[COMBO_MAX_PARAMS];
  double v[COMBO_MAX_PARAMS];
  mf_pattern *q = NULL;
  mf_model *m = NULL;
  mf_result *r = NULL;
  *out = NULL;
  combo turned = *cb;                     /* turned over: a gravity effect's direction too */
  turned.pred = NULL;
  for (int e = 0; flip_g && e < turned.n; ++e)
    if (turned.info[e]->id == MF_EFFECT_GRAVITY) turned.v[e][1] = fmod(turned.v[e][1] + 180.0, 360.0);
  cb = &turned;
  int np = combo_params(cb, bparam, names, nptr, v);
  MF_CALL_GOTO(combo_pattern(p, pb, cb, &q));
  if (flip_g) {
    double g[2];
    int line = 0;
    if (mf_pattern_gravity(q, g, &line)) {
      g[0] = -g[0];
      g[1] = -g[1];
      MF_CALL_GOTO(mf_pattern_set_gravity(q, g, line));
    }
  }
  MF_CALL_GOTO(mf_model_create(q, mo, &m));
  for (int k = 0; k < np; ++k) MF_CALL_GOTO(mf_model_set_param(m, nptr[k], v[k]));
  err = mf_model_solve(m, B, nB, NULL, NULL, &r);
  if (!err) err = mf_result_to_table(r, out);
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&q);
  return err;
}

/* largest difference of two responses over the recorded observables: *obs, *B_mT, *diff */
static double largest_difference(const mf_diagnosis *d, const mf_table *a, const mf_table *b, int *obs, double *B_mT) {
  double best = -1.0;
  int cba = mf_table_col(a, "B_mT");
  for (int k = 0; k < d->n_obs; ++k) {
    int ca = mf_table_col(a, d->obs_names[k]), cb = mf_table_col(b, d->obs_names[k]);
    if (ca < 0 || cb < 0) continue;
    for (int i = 0; i < a->n_rows && i < b->n_rows; ++i) {
      double x = fabs(mf_table_get(a, i, ca) - mf_table_get(b, i, cb));
      if (isfinite(x) && x > best) { best = x; *obs = k; *B_mT = cba >= 0 ? mf_table_get(a, i, cba) : NAN; }
    }
  }
  return best;
}

static const char *obs_words(const char *name, char *buf, size_t nbuf) {
  int k;
  if (sscanf(name, "fold%d_deg", &k) == 1) snprintf(buf, nbuf, "fold %d", k);
  else snprintf(buf, nbuf, "%s", name);
  return buf;
}

/* Two explanations within delta BIC 10: predict both fitted models where the recording was not
 * made (the field to 1.5x its largest value, the field reversed, gravity reversed: the strip
 * turned over) and name the measurement where they differ most. */
static int measurement_advice(mf_diagnosis *d, const mf_pattern *p, const mf_pattern *pb, const mf_model_options *mo,
                              const mf_table *rec, const combo *best, const combo *alt, const char *alt_name) {
  int err = 0, cbc = mf_table_col(rec, "B_mT");
  mf_table *ta = NULL, *tb = NULL;
  double Bmax = 0.0, sgn = 1.0;
  for (int i = 0; i < rec->n_rows; ++i) {
    double B = mf_table_get(rec, i, cbc);
    if (fabs(B) > Bmax) { Bmax = fabs(B); sgn = B < 0 ? -1.0 : 1.0; }
  }
  if (!(Bmax > 0)) return 0;
  enum { NB = 16 };
  double Bx[NB], Br[NB];
  for (int i = 0; i < NB; ++i) {
    Bx[i] = sgn * 1.5 * Bmax * 1e-3 * i / (NB - 1);
    Br[i] = -sgn * Bmax * 1e-3 * i / (NB - 1);
  }
  double gv[2];
  int has_g = mf_pattern_gravity(p, gv, NULL) && hypot(gv[0], gv[1]) > 0;
  for (int e = 0; e < best->n; ++e) has_g |= best->info[e]->id == MF_EFFECT_GRAVITY;
  for (int e = 0; e < alt->n; ++e) has_g |= alt->info[e]->id == MF_EFFECT_GRAVITY;
  double diff[3] = {-1, -1, -1}, at[3] = {NAN, NAN, NAN};
  int obs[3] = {0, 0, 0};
  for (int w = 0; w < 3; ++w) {
    if (w == 2 && !has_g) continue;
    const double *B = w == 0 ? Bx : w == 1 ? Br : Bx;
    int nB = w == 2 ? (int)(NB * 2 / 3) + 1 : NB;      /* turned over: up to the recorded field */
    int e1 = combo_solve(p, pb, mo, d->baseline_param, best, B, nB, w == 2, &ta);
    int e2 = e1 ? e1 : combo_solve(p, pb, mo, d->baseline_param, alt, B, nB, w == 2, &tb);
    if (e1 == MF_ERR_MEMORY || e2 == MF_ERR_MEMORY) { err = MF_ERR_MEMORY; goto done; }
    if (!e1 && !e2) diff[w] = largest_difference(d, ta, tb, &obs[w], &at[w]);
    mf_table_destroy(&ta);
    mf_table_destroy(&tb);
  }
  int w = 0;
  for (int k = 1; k < 3; ++k) if (diff[k] > diff[w]) w = k;
  if (diff[w] < 0) goto done;
  char ob[64];
  const char *unit = strstr(d->obs_names[obs[w]], "_deg") ? "deg" : strstr(d->obs_names[obs[w]], "_mm") ? "mm" : "mN";
  obs_words(d->obs_names[obs[w]], ob, sizeof ob);
  const char *how[3] = {"record %s at %.0f mT (beyond the recorded %.0f mT)", "reverse the field: record %s at %.0f mT",
                        "turn the strip over (gravity reversed) and record %s at %.0f mT"};
  char what[160];
  snprintf(what, sizeof what, how[w], ob, at[w], sgn * Bmax);
  snprintf(d->advice, sizeof d->advice, "To tell the verdict from %s: %s; the two fitted models differ by %.3g %s there "
           "(largest of: field to 1.5x %.0f mT %.3g, field reversed %.3g, gravity reversed %s%.3g %s).", alt_name, what,
           diff[w], unit, Bmax, fmax(diff[0], 0), fmax(diff[1], 0), has_g ? "" : "n/a ", fmax(diff[2], 0), unit);
done:
  mf_table_destroy(&ta);
  mf_table_destroy(&tb);
  return err;
}

static void combo_from_candidate(const mf_candidate *c, combo *cb) {
  memset(cb, 0, sizeof *cb);
  cb->n = 1;
  cb->info[0] = mf_effect_find(c->effect);
  cb->loc[0] = c->location;
  for (int k = 0; k < c->n_params; ++k) { cb->v[0][k] = c->value[k]; cb->sg[0][k] = c->sigma[k]; }
  cb->E = c->baseline_value;
  cb->rms = c->rms;
  cb->bic = c->bic;
  cb->holdout = c->holdout_rms;
  cb->on_bound = c->on_bound;
}

static void effects_words(const mf_diag_effect *e, int n, char *buf, size_t nbuf) {
  size_t len = 0;
  buf[0] = 0;
  for (int i = 0; i < n && len + 2 < nbuf; ++i) {
    const mf_effect_info *info = mf_effect_find(e[i].effect);
    len += (size_t)snprintf(buf + len, nbuf - len, "%s%s", i ? (i + 1 == n ? " and " : ", ") : "", e[i].effect);
    if (e[i].location && len + 2 < nbuf)
      len += (size_t)snprintf(buf + len, nbuf - len, " at %s %d", info->located == MF_LOC_CREASE ? "crease" : "patch", e[i].location);
    for (int k = 0; k < e[i].n_params && len + 2 < nbuf; ++k)
      len += (size_t)snprintf(buf + len, nbuf - len, "%s%s = %.3g +- %.2g%s%s", k ? ", " : " (", info->param[k], e[i].value[k],
                              e[i].sigma[k], info->unit[k][0] ? " " : "", info->unit[k]);
    if (e[i].n_params && len + 2 < nbuf) len += (size_t)snprintf(buf + len, nbuf - len, ")");
  }
}

/* a named verdict whose fit the data cannot confirm: say so, and what would decide */
static void explain_tentative(mf_diagnosis *d) {
  size_t len = strlen(d->explanation);
  int w = snprintf(d->explanation + len, sizeof d->explanation - len,
                   " Tentative: the rms left, %.3g %s, is %.2f times the noise estimated from the recording, a miss "
                   "against a noise known that well, but within what an estimate from so few points scatters to "
                   "(limit %.3g): other physics may be at work.", d->rms_after, d->rms_units, d->rms_after / d->noise,
                   d->rms_limit);
  if (w >= (int)(sizeof d->explanation - len)) d->explanation[sizeof d->explanation - 1] = '\0';
  if (!d->advice[0])
    snprintf(d->advice, sizeof d->advice, "State the noise of the measurement (--noise, or _sd columns) or record more "
             "fields to tell a fit from a miss.");
}

/* the explanation of an unexplained or combined verdict (the single-effect and none texts are
 * diag_explain's) */
static void explain_more(mf_diagnosis *d) {
  char eff[400];
  if (d->unexplained) {
    char cl[512] = "";
    if (d->n_model > 0) {
      effects_words(d->model, d->n_model, eff, sizeof eff);
      snprintf(cl, sizeof cl, " The closest partial explanation, %s, leaves rms %.3g.", eff, d->model_rms);
    }
    char why[256];
    if (d->unexplained_by == 2 && d->model_form_fe_explains)
      snprintf(why, sizeof why, "the FE without any effect fits it about as well (rms %.3g %s, the MEK with its effects "
               "%.3g): the effects stand in for the MEK's rigid-link idealisation (MEK-FE gap rms %.3g %s)",
               d->model_form_fe_rms, d->rms_units, d->model_rms, d->model_form_gap, d->rms_units);
    else if (d->unexplained_by == 2)
      snprintf(why, sizeof why, "its effects change the prediction by only %.1f %% of the response, within the MEK's "
               "own idealisation error (the MEK-FE gap on this pattern: rms %.3g %s)", 100.0 * d->explained_fraction,
               d->model_form_gap, d->rms_units);
    else if (d->unexplained_by == 3)
      snprintf(why, sizeof why, "its improvement of the rms (%.3g %s) is smaller than the mesh's discretisation error "
               "(%.3g %s)", d->baseline_rms - d->model_rms, d->rms_units, d->discretisation_error, d->rms_units);
    else
      snprintf(why, sizeof why, "the best model still misses it (rms %.3g %s against noise %.3g%s, limit %.3g; chi2 %.0f > "
               "%.0f for pure noise; runs z %.1f)", d->model_rms, d->rms_units, d->noise,
               d->noise_estimated ? ", estimated" : "", d->rms_limit, d->chi2, d->chi2_limit, d->runs_z);
    int len = snprintf(d->explanation, sizeof d->explanation,
                       "unexplained: no effect of the catalog, alone or combined, explains the recording with confidence: "
                       "%s. Where the residual sits: %s.%s%s", why, d->residual_where, cl,
                       d->model_form_suspect ? " The MEK's rigid-link idealisation may be the cause: rerun with --engine fe."
                                             : "");
    if (len >= (int)sizeof d->explanation) d->explanation[sizeof d->explanation - 1] = '\0';  /* cut, still a string */
    return;
  }
  if (d->n_effects < 2) {
    if (d->model_form_suspect && d->n_effects == 1) {
      size_t len = strlen(d->explanation);
      snprintf(d->explanation + len, sizeof d->explanation - len, " The MEK's rigid-link idealisation may be the cause: rerun "
               "with --engine fe.");
    }
  } else {
    effects_words(d->effects, d->n_effects, eff, sizeof eff);
    snprintf(d->explanation, sizeof d->explanation,
             "%d effects together: %s (with %s = %.4g, every parameter fitted jointly). The rms falls from %.3g to %.3g %s "
             "(noise %.3g); delta BIC %.1f against the baseline.%s", d->n_effects, eff, d->baseline_param,
             d->model_baseline_value, d->rms_before, d->rms_after, d->rms_units, d->noise, d->model_bic - d->baseline_bic,
             d->model_form_suspect ? " The MEK's rigid-link idealisation may be the cause: rerun with --engine fe." : "");
  }
  if (d->tentative && d->n_effects > 0) explain_tentative(d);
}

/* Two explanations within delta BIC 10 of each other: which measurement tells them apart
 * (the rival: a combined verdict's best other model, else the best other eligible single
 * candidate). */
static int advise_rival(mf_diagnosis *d, const mf_pattern *p, const mf_pattern *pb, const mf_model_options *mo,
                        const mf_table *rec, const mf_diagnose_options *o, const combo *rivalp) {
  int err = 0;
  combo alt, rival = *rivalp;
  memset(&alt, 0, sizeof alt);
  rival.pred = NULL;
  combo best;
  memset(&best, 0, sizeof best);
  best.n = d->n_effects;
  for (int e = 0; e < d->n_effects; ++e) {
    best.info[e] = mf_effect_find(d->effects[e].effect);
    best.loc[e] = d->effects[e].location;
    memcpy(best.v[e], d->effects[e].value, sizeof best.v[e]);
  }
  best.E = d->model_baseline_value;
  if (d->n_effects > 1 && rival.n > 0 && !same_effects(&rival, &best) && rival.bic - d->model_bic < o->min_delta_bic) {
    d->n_alt = rival.n;
    combo_to_effects(&rival, d->alt);
    d->alt_delta_bic = rival.bic - d->model_bic;
    char nm[256];
    effects_words(d->alt, d->n_alt, nm, sizeof nm);
    size_t len = strlen(nm);
    snprintf(nm + len, sizeof nm - len, " (delta BIC %.1f)", d->alt_delta_bic);
    MF_CALL_GOTO(measurement_advice(d, p, pb, mo, rec, &best, &rival, nm));
    len = strlen(d->explanation);
    snprintf(d->explanation + len, sizeof d->explanation - len, " Not clearly distinguishable from %s.", nm);
  }
  if (d->n_effects > 0 && !d->advice[0]) {
    for (int i = 0; i < d->n_candidates; ++i) {
      const mf_candidate *c = &d->candidates[i];
      if (c->rejected) continue;
      int in = 0;
      for (int e = 0; e < d->n_effects; ++e) in |= strcmp(d->effects[e].effect, c->effect) == 0 && d->effects[e].location == c->location;
      if (in || c->bic - d->model_bic >= o->min_delta_bic) continue;
      combo_from_candidate(c, &alt);
      d->n_alt = 1;
      combo_to_effects(&alt, d->alt);
      d->alt_delta_bic = c->bic - d->model_bic;
      char nm[96];
      snprintf(nm, sizeof nm, "%s%s%.0d (delta BIC %.1f)", c->effect, c->location ? ":" : "", c->location, c->bic - d->model_bic);
      MF_CALL_GOTO(measurement_advice(d, p, pb, mo, rec, &best, &alt, nm));
      break;
    }
  }
done:
  return err;
}

/* The verdict beyond the single-effect ranking: forward selection and backward elimination
 * from the single winner, the best model's adequacy (chi2, runs), the model-form and mesh
 * guards, the measurement advice. */
int diag_verdict_model(mf_diagnosis *d, const mf_pattern *p, const mf_pattern *pb, const mf_model_options *mo,
                         const mf_table *rec, const mf_diagnose_options *o) {
  int err = 0;
  combo cur, alt, rival;
  memset(&cur, 0, sizeof cur);
  memset(&alt, 0, sizeof alt);
  memset(&rival, 0, sizeof rival);
  mf_table *train = NULL;
  double *res_obs = NULL;
  const mf_table *mpred = d->baseline_prediction;
  MF_MALLOC_GOTO(res_obs, d->n_obs + 1, double);
  if (rec->n_rows >= 9) MF_CALL_GOTO(diag_training_rows(rec, &train));
  d->model_baseline_value = d->baseline_value;
  d->model_rms = d->baseline_rms;
  d->model_bic = d->baseline_bic;
  int best_partial = -1;
  if (d->verdict >= 0) {
    /* greedy selection from the single winner can get stuck on it when the winner is the
     * best single stand-in for two effects (acc3.xml with crease-stiffness:1 and hinge-
     * stiffening: particle-rotation wins alone); so it starts from each of the best
     * n_starts eligible candidates and keeps the model of lowest BIC */
    int n_starts = mo && mo->engine == MF_ENGINE_FE ? 1 : 3;
    for (int i = d->verdict, started = 0; i < d->n_candidates && started < n_starts; ++i) {
      const mf_candidate *c = &d->candidates[i];
      if (c->rejected) continue;
      started++;
      combo_clear(&alt);
      combo_from_candidate(c, &alt);
      MF_CALL_GOTO(table_copy(c->prediction, &alt.pred));
      MF_CALL_GOTO(forward_selection(d, p, pb, mo, rec, isfinite(alt.holdout) ? train : NULL, o, &alt, &rival));
      MF_CALL_GOTO(backward_elimination(p, pb, mo, rec, o, &alt));
      if (cur.n == 0 || alt.bic < cur.bic) {
        if (cur.n > 0) keep_rival(&rival, &cur);
        combo_clear(&cur);
        cur = alt;
        alt.pred = NULL;
      } else if (!same_effects(&alt, &cur)) keep_rival(&rival, &alt);
      int npm = 1;
      for (int e = 0; e < cur.n; ++e) npm += cur.info[e]->n_params;
      if (fits_noise(d, cur.rms, npm)) break;     /* it fits at the noise: no other start needed */
    }
    combo_clear(&alt);
    memset(&alt, 0, sizeof alt);
  } else {                         /* the closest partial explanation: the best single fit */
    for (int i = 0; i < d->n_candidates && best_partial < 0; ++i)
      if (!d->candidates[i].failed && d->candidates[i].delta_bic < 0) best_partial = i;
    if (best_partial >= 0) {
      combo_from_candidate(&d->candidates[best_partial], &cur);
      MF_CALL_GOTO(table_copy(d->candidates[best_partial].prediction, &cur.pred));
    }
  }
  int np_model = 1;
  if (cur.n > 0) {
    d->n_model = cur.n;
    combo_to_effects(&cur, d->model);
    d->model_baseline_value = cur.E;
    d->model_rms = cur.rms;
    d->model_bic = cur.bic;
    d->model_prediction = cur.pred;
    cur.pred = NULL;
    mpred = d->model_prediction;
    for (int e = 0; e < cur.n; ++e) np_model += cur.info[e]->n_params;
  }
  MF_CALL_GOTO(assess_model(d, rec, mpred, np_model, res_obs));
  if (d->verdict >= 0 && !d->unexplained) {
    d->n_effects = d->n_model;
    memcpy(d->effects, d->model, sizeof d->effects);
    d->rms_after = d->model_rms;
    for (int i = 0; i < d->n_candidates; ++i)      /* the single candidate of the first effect */
      if (strcmp(d->candidates[i].effect, d->effects[0].effect) == 0 && d->candidates[i].location == d->effects[0].location) {
        d->verdict = i;
        break;
      }
  }
  if (d->n_model > 0) MF_CALL_GOTO(explained_fraction(d, rec, mpred));
  /* the mesh guard: an improvement below the discretisation error is not a finding */
  MF_CALL_GOTO(mesh_guard(d, pb, mo, rec));
  if (d->n_effects > 0 && isfinite(d->discretisation_error) && d->baseline_rms - d->model_rms < d->discretisation_error) {
    d->unexplained = 1;
    d->unexplained_by = 3;
    d->n_effects = 0;
    char fine[96];
    if (d->fine_layers > 0)
      snprintf(fine, sizeof fine, "%.3g nodes/mm^2 with %d elements through the thinnest part", d->fine_dof_density,
               d->fine_layers);
    else snprintf(fine, sizeof fine, "--dof-density %.3g", d->fine_dof_density);
    snprintf(d->advice, sizeof d->advice, "The named physics improves the rms by %.3g %s, less than the discretisation error "
             "of the mesh (%.3g %s): refine the mesh (%s).", d->baseline_rms - d->model_rms, d->rms_units,
             d->discretisation_error, d->rms_units, fine);
  }
  MF_CALL_GOTO(model_form_check(d, mo, pb, rec, res_obs));
  if (d->model_form_suspect && d->n_effects > 0 &&
      (d->model_form_fe_explains || d->explained_fraction < MF_MODEL_FORM_FRACTION)) {
    d->unexplained = 1;        /* not a sample defect: the change is within the MEK's own error */
    d->unexplained_by = 2;
    d->n_effects = 0;
  }
  if (d->unexplained) {
    d->rms_after = d->model_rms;
    d->runner_up = -1;
    if (d->n_effects == 0 && d->verdict >= 0) d->verdict = -1;
    if (d->model_form_suspect && !d->advice[0])
      snprintf(d->advice, sizeof d->advice, "The MEK's rigid-link idealisation may be the cause: rerun with --engine fe.");
  }
  explain_more(d);
  MF_CALL_GOTO(advise_rival(d, p, pb, mo, rec, o, &rival));
done:
  combo_clear(&cur);
  combo_clear(&alt);
  mf_table_destroy(&train);
  mf_free(res_obs);
  return err;
}

