/* magfold fit, magfold diagnose, magfold synth: recordings against simulation.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _DEFAULT_SOURCE /* isatty */
#include "cli.h"
#include "mf_sheet_io.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
  const char *pattern, *recording, *out, *plot, *report, *params, *baseline, *field, *columns, *only;
  const char *effects[32];
  int n_effects, seed, quiet;
  cli_model_args model;  /* --engine, --plane, --method, --dof-density, --links */
  double noise, noise_mm, noise_mN, given_noise;
} rec_args;

static int parse_rec_args(const char *verb, int argc, char **argv, int need_rec, rec_args *a) {
  memset(a, 0, sizeof *a);
  cli_model_args_init(&a->model, CLI_MODEL_RECORDING);
  a->seed = 1;
  for (int i = 1; i < argc; ++i) {
    const char *s = argv[i];
    const char **dst = NULL;
    double *num = NULL;
    int rc;
    if (cli_model_arg(&a->model, argc, argv, &i, &rc)) {
      if (rc) return rc;
      continue;
    }
    if (strcmp(s, "-o") == 0) dst = &a->out;
    else if (strcmp(s, "--plot") == 0) dst = &a->plot;
    else if (strcmp(s, "--report") == 0) dst = &a->report;
    else if (strcmp(s, "--param") == 0) dst = &a->params;
    else if (strcmp(s, "--baseline") == 0) dst = &a->baseline;
    else if (strcmp(s, "--field") == 0) dst = &a->field;
    else if (strcmp(s, "--columns") == 0) dst = &a->columns;
    else if (strcmp(s, "--try") == 0 && strcmp(verb, "diagnose") == 0) dst = &a->only;
    else if (strcmp(s, "--noise") == 0) num = strcmp(verb, "diagnose") == 0 ? &a->given_noise : &a->noise;
    else if (strcmp(s, "--noise-mm") == 0) num = &a->noise_mm;
    else if (strcmp(s, "--noise-mN") == 0) num = &a->noise_mN;
    else if (strcmp(s, "--quiet") == 0 || strcmp(s, "-q") == 0) { a->quiet = 1; continue; }
    else if (strcmp(s, "--effect") == 0) {
      if (i + 1 >= argc) return cli_usage_error("--effect needs NAME[=VALUE[,VALUE]]");
      if (a->n_effects == 32) return cli_usage_error("at most 32 --effect options");
      a->effects[a->n_effects++] = argv[++i];
      continue;
    } else if (strcmp(s, "--seed") == 0) {
      if (i + 1 >= argc) return cli_usage_error("--seed needs a whole number");
      char *end;
      long v = strtol(argv[++i], &end, 10);
      if (*end || v < 0 || v > 1000000000) return cli_usage_error("--seed %s: expected a whole number", argv[i]);
      a->seed = (int)v;
      continue;
    } else if (s[0] == '-' && s[1]) return cli_usage_error("%s: unknown option %s", verb, s);
    else if (!a->pattern) { a->pattern = s; continue; }
    else if (need_rec && !a->recording) { a->recording = s; continue; }
    else return cli_usage_error("%s: unexpected argument \"%s\"", verb, s);
    if (i + 1 >= argc) return cli_usage_error("%s needs a value", s);
    if (dst) *dst = argv[++i];
    if (num) {
      char *end;
      *num = strtod(argv[++i], &end);
      if (*end || !(*num >= 0) || !isfinite(*num)) return cli_usage_error("%s %s: expected a number >= 0", s, argv[i]);
    }
  }
  if (!a->pattern || (need_rec && !a->recording))
    return cli_usage_error("usage: magfold %s PATTERN%s ...", verb, need_rec ? " RECORDING" : "");
  int rc = cli_model_check(&a->model);
  if (rc) return rc;
  int diag = strcmp(verb, "diagnose") == 0, synth = strcmp(verb, "synth") == 0;   /* no output silently ignored */
  if (a->report && !diag) return cli_usage_error("%s: --report is diagnose's (this verb writes -o)", verb);
  if (a->out && diag) return cli_usage_error("diagnose writes --report FILE.json, not -o");
  if (a->plot && synth) return cli_usage_error("synth writes no picture (--plot is simulate's, fit's and diagnose's)");
  return 0;
}

/* "MEK", "FE plane-strain", "FE plane-stress, Maxwell stress", "FE 3D", ... */
static const char *engine_name(const rec_args *a, const mf_pattern *p) {
  const cli_model_args *m = &a->model;
  if (!m->fe) return p && mf_pattern_sheet(p) ? "sheet" : "MEK";
  if (m->dim == 3) return m->mss ? "FE 3D, Maxwell stress" : "FE 3D";
  if (m->mss) return m->plane_stress ? "FE plane-stress, Maxwell stress" : "FE plane-strain, Maxwell stress";
  return m->plane_stress ? "FE plane-stress" : "FE plane-strain";
}

/* a fine, sorted field grid over the recording's range, for smooth model lines in plots */
static int fine_table(const mf_table *rec, mf_table **out) {
  int cb = mf_table_col(rec, "B_mT");
  double lo = 0.0, hi = 0.0;
  for (int i = 0; i < rec->n_rows; ++i) { lo = fmin(lo, mf_table_get(rec, i, cb)); hi = fmax(hi, mf_table_get(rec, i, cb)); }
  const char *names[1] = {"B_mT"};
  MF_CALL(mf_table_create(1, names, out));
  for (int i = 0; i <= 100; ++i) {
    double B = lo + (hi - lo) * i / 100.0;
    MF_CALL(mf_table_add_row(*out, &B, 0));
  }
  return 0;
}

/* the model's prediction on the fine grid */
static int smooth_prediction(const mf_pattern *p, const mf_model_options *mo, const char *const *names, const double *vals,
                             int n, const mf_table *rec, mf_table **out) {
  int err = 0;
  mf_model *m = NULL;
  mf_table *grid = NULL;
  *out = NULL;
  MF_CALL_GOTO(mf_model_create(p, mo, &m));
  for (int j = 0; j < n; ++j) MF_CALL_GOTO(mf_model_set_param(m, names[j], vals[j]));
  MF_CALL_GOTO(fine_table(rec, &grid));
  MF_CALL_GOTO(mf_model_predict(m, grid, out));
done:
  mf_table_destroy(&grid);
  mf_model_destroy(&m);
  return err;
}

static int split_params(const char *s, char names[][64], int max) {
  int n = 0;
  const char *c = s;
  while (*c && n < max) {
    size_t len = strcspn(c, ",");
    if (len == 0 || len >= 64) return -1;
    memcpy(names[n], c, len);
    names[n][len] = '\0';
    n++;
    c += len;
    if (*c == ',') c++;
  }
  return n;
}

/* Read a recording and check it against what the pattern's model predicts, before any solve.
 * The columns a model predicts depend on the pattern only (creases, supports, strip or sheet),
 * so the check uses the MEK model, which is cheap to build whatever engine will solve. */
int cli_read_recording(const char *path, const mf_pattern *p, mf_table **out) {
  int err = 0;
  mf_table *rec = NULL;
  mf_model *m = NULL;
  mf_model_options mo;
  mf_model_options_default(&mo);
  MF_CALL_GOTO(mf_recording_read(path, &rec));
  MF_CALL_GOTO(mf_model_create(p, &mo, &m));
  MF_CALL_GOTO(mf_recording_check(m, rec));
  *out = rec;
  rec = NULL;
done:
  mf_model_destroy(&m);
  mf_table_destroy(&rec);
  return err;
}

/* ---- fit ---- */

int cmd_fit(int argc, char **argv) {
  rec_args a;
  int rc = parse_rec_args("fit", argc, argv, 1, &a), err = 0;
  if (rc) return rc;
  if (!a.params) return cli_usage_error("fit needs --param E|M|g|<effect parameter>[,...]");
  mf_pattern *p = NULL, *fitted = NULL;
  mf_table *rec = NULL, *fine = NULL;
  mf_model *m = NULL;
  mf_fit_result *fr = NULL;
  char names[16][64];
  const char *nptr[16];
  int np = split_params(a.params, names, 16);
  if (np <= 0) return cli_usage_error("--param %s: expected NAME[,NAME...]", a.params);
  for (int j = 0; j < np; ++j) nptr[j] = names[j];
  const char *inputs[3] = {a.pattern, a.recording, NULL};
  const cli_output outs[] = {{"-o", a.out, CLI_OUT_XML}, {"--plot", a.plot, CLI_OUT_PICTURE}};
  MF_CALL_GOTO(cli_check_outputs(outs, 2, inputs));
  MF_CALL_GOTO(mf_pattern_read(a.pattern, &p));
  MF_CALL_GOTO(cli_read_recording(a.recording, p, &rec));
  mf_model_options mo;
  cli_model_options(&a.model, &mo);
  MF_CALL_GOTO(mf_pattern_clone(p, &fitted));
  /* effect parameters not yet in the pattern are switched on at their catalog start */
  for (int j = 0; j < np; ++j)
    if (strcmp(names[j], "E") && strcmp(names[j], "M") && strcmp(names[j], "g")) {
      mf_model *probe = NULL;
      double v;
      int have = mf_model_create(fitted, &mo, &probe) == 0 && mf_model_get_param(probe, names[j], &v) == 0;
      mf_model_destroy(&probe);
      if (!have) {
        double lo, hi;
        MF_CALL_GOTO(mf_param_bounds(names[j], &lo, &hi));
        mf_param_ref ref;
        MF_CALL_GOTO(mf_param_parse(names[j], &ref));
        double start = ref.base == MF_PARAM_NONE ? ref.effect.info->start[0] : 1.0;
        const char *one[1] = {names[j]};
        MF_CALL_GOTO(mf_pattern_apply_params(fitted, one, &start, 1));
      }
    }
  MF_CALL_GOTO(mf_model_create(fitted, &mo, &m));
  mf_fit_options fo;
  mf_fit_options_default(&fo);
  cli_progress pg;
  cli_progress_begin(&pg, "LM iteration", a.quiet);
  if (pg.on) { fo.progress = cli_progress_update; fo.ctx = &pg; }
  err = mf_fit(m, rec, nptr, np, &fo, &fr);
  cli_progress_end(&pg);
  MF_CALL_GOTO(err);
  printf("fit of %s to %s: %d observations, %s\n", a.pattern, a.recording, fr->n_points,
         fr->weighted ? "weighted by the _sd columns" : "unweighted (no _sd columns)");
  printf("\n  %-28s %14s %14s %24s\n", "parameter", "value", "std. error", "95% interval");
  for (int j = 0; j < np; ++j) {
    printf("  %-28s %14.6g %14.3g   [%10.5g, %10.5g]%s\n", fr->names[j], fr->value[j], fr->sigma[j],
           fr->ci_lo[j], fr->ci_hi[j], fr->at_bound[j] ? "  AT BOUND" : "");
  }
  if (np > 1) {
    printf("\n  correlation\n");
    for (int i = 0; i < np; ++i) {
      printf("  %-28s", fr->names[i]);
      for (int j = 0; j < np; ++j) printf(" %7.3f", fr->corr[i * np + j]);
      printf("\n");
    }
  }
  printf("\n  rms %.4g -> %.4g (%d iterations, %d model evaluations), BIC %.2f\n", fr->rms_start, fr->rms,
         fr->iterations, fr->evaluations, fr->bic);
  MF_CALL_GOTO(mf_pattern_apply_params(fitted, nptr, fr->value, np));
  if (a.out) {
    MF_CALL_GOTO(mf_pattern_write(fitted, a.out));
    printf("wrote %s\n", a.out);
  }
  if (a.plot) {
    MF_CALL_GOTO(smooth_prediction(fitted, &mo, NULL, NULL, 0, rec, &fine));
    const mf_table *models[1] = {fine};
    const char *labels[1] = {"fit"};
    char title[256];
    snprintf(title, sizeof title, "%s: fit of %s", mf_pattern_name(p), a.params);
    MF_CALL_GOTO(mf_plot_panels(rec, models, labels, 1, title, a.plot));
    printf("wrote %s\n", a.plot);
  }
done:
  mf_fit_result_destroy(&fr);
  mf_model_destroy(&m);
  mf_table_destroy(&rec);
  mf_table_destroy(&fine);
  mf_pattern_destroy(&fitted);
  mf_pattern_destroy(&p);
  return err ? cli_fail(err) : 0;
}

/* ---- diagnose ---- */

/* one effect of a verdict as {effect, location, parameters, std_errors}; inside an object
 * already begun when key is given (the closest: all of the closest model's effects under
 * "effects" too, and its rms) */
static int write_effect_fields(mf_json *j, const mf_diag_effect *e) {
  MF_CALL(mf_json_string(j, "effect", e->effect));
  if (e->location) MF_CALL(mf_json_int(j, "location", e->location));
  else MF_CALL(mf_json_null(j, "location"));
  MF_CALL(mf_json_begin_object(j, "parameters"));
  for (int k = 0; k < e->n_params; ++k) MF_CALL(mf_json_number(j, e->pname[k], e->value[k]));
  MF_CALL(mf_json_end(j));
  MF_CALL(mf_json_begin_object(j, "std_errors"));
  for (int k = 0; k < e->n_params; ++k) MF_CALL(mf_json_number(j, e->pname[k], e->sigma[k]));
  return mf_json_end(j);
}

static int write_effect(mf_json *j, const mf_diag_effect *e, const char *key, double rms) {
  if (key) {
    MF_CALL(write_effect_fields(j, e));
    return mf_json_number(j, "rms", rms);
  }
  MF_CALL(mf_json_begin_object(j, NULL));
  MF_CALL(write_effect_fields(j, e));
  return mf_json_end(j);
}

static int write_report(const mf_diagnosis *d, const rec_args *a, const char *path) {
  mf_json *j = NULL;
  int err = 0;
  MF_CALL(mf_json_open(path, &j));
  MF_CALL_GOTO(mf_json_begin_object(j, NULL));
  MF_CALL_GOTO(mf_json_string(j, "engine", a->model.fe ? "fe" : mf_pattern_sheet(d->baseline_pattern) ? "sheet" : "mek"));
  if (a->model.fe) MF_CALL_GOTO(mf_json_string(j, "method", a->model.mss ? "mss" : "zeeman"));
  MF_CALL_GOTO(mf_json_int(j, "n_points", d->n_points));
  MF_CALL_GOTO(mf_json_string(j, "rms_units", d->rms_units));
  MF_CALL_GOTO(mf_json_number(j, "noise", d->noise));
  MF_CALL_GOTO(mf_json_number(j, "noise_deg", d->noise));   /* deprecated alias of "noise" */
  MF_CALL_GOTO(mf_json_bool(j, "noise_estimated", d->noise_estimated));
  MF_CALL_GOTO(mf_json_number(j, "noise_dof", d->noise_dof));
  MF_CALL_GOTO(mf_json_begin_object(j, "baseline"));
  MF_CALL_GOTO(mf_json_begin_object(j, "parameters"));
  MF_CALL_GOTO(mf_json_number(j, d->baseline_param, d->baseline_value));
  MF_CALL_GOTO(mf_json_end(j));
  MF_CALL_GOTO(mf_json_number(j, "sigma", d->baseline_sigma));
  MF_CALL_GOTO(mf_json_number(j, "rms", d->baseline_rms));
  MF_CALL_GOTO(mf_json_number(j, "bic", d->baseline_bic));
  MF_CALL_GOTO(mf_json_number(j, "holdout_rms", d->baseline_holdout_rms));
  MF_CALL_GOTO(mf_json_end(j));
  MF_CALL_GOTO(mf_json_int(j, "n_holdout_rows", d->n_holdout));
  MF_CALL_GOTO(mf_json_begin_object(j, "mismatch"));
  MF_CALL_GOTO(mf_json_begin_object(j, "by_observable"));
  for (int k = 0; k < d->n_obs; ++k) MF_CALL_GOTO(mf_json_number(j, d->obs_names[k], d->obs_rms[k]));
  MF_CALL_GOTO(mf_json_end(j));
  MF_CALL_GOTO(mf_json_begin_array(j, "field_range_mT"));
  MF_CALL_GOTO(mf_json_number(j, NULL, d->field_range[0]));
  MF_CALL_GOTO(mf_json_number(j, NULL, d->field_range[1]));
  MF_CALL_GOTO(mf_json_end(j));
  MF_CALL_GOTO(mf_json_string(j, "where", d->where));
  MF_CALL_GOTO(mf_json_end(j));
  MF_CALL_GOTO(mf_json_begin_array(j, "candidates"));
  for (int i = 0; i < d->n_candidates; ++i) {
    const mf_candidate *c = &d->candidates[i];
    MF_CALL_GOTO(mf_json_begin_object(j, NULL));
    MF_CALL_GOTO(mf_json_string(j, "effect", c->effect));
    if (c->location) MF_CALL_GOTO(mf_json_int(j, "location", c->location));
    else MF_CALL_GOTO(mf_json_null(j, "location"));
    MF_CALL_GOTO(mf_json_begin_object(j, "parameters"));
    for (int k = 0; k < c->n_params; ++k) MF_CALL_GOTO(mf_json_number(j, c->pname[k], c->value[k]));
    MF_CALL_GOTO(mf_json_number(j, d->baseline_param, c->baseline_value));
    MF_CALL_GOTO(mf_json_end(j));
    MF_CALL_GOTO(mf_json_begin_object(j, "sigma"));
    for (int k = 0; k < c->n_params; ++k) MF_CALL_GOTO(mf_json_number(j, c->pname[k], c->sigma[k]));
    MF_CALL_GOTO(mf_json_end(j));
    MF_CALL_GOTO(mf_json_number(j, "rms", c->rms));
    MF_CALL_GOTO(mf_json_number(j, "bic", c->bic));
    MF_CALL_GOTO(mf_json_number(j, "delta_bic", c->delta_bic));
    MF_CALL_GOTO(mf_json_number(j, "holdout_rms", c->holdout_rms));
    MF_CALL_GOTO(mf_json_bool(j, "rejected", c->rejected));
    MF_CALL_GOTO(mf_json_string(j, "reason", c->reason));
    MF_CALL_GOTO(mf_json_end(j));
  }
  MF_CALL_GOTO(mf_json_end(j));
  MF_CALL_GOTO(mf_json_begin_object(j, "best_model"));
  MF_CALL_GOTO(mf_json_begin_array(j, "effects"));
  for (int e = 0; e < d->n_model; ++e) MF_CALL_GOTO(write_effect(j, &d->model[e], NULL, NAN));
  MF_CALL_GOTO(mf_json_end(j));
  MF_CALL_GOTO(mf_json_number(j, d->baseline_param, d->model_baseline_value));
  MF_CALL_GOTO(mf_json_number(j, "rms", d->model_rms));
  MF_CALL_GOTO(mf_json_number(j, "bic", d->model_bic));
  MF_CALL_GOTO(mf_json_number(j, "chi2", d->chi2));
  MF_CALL_GOTO(mf_json_number(j, "chi2_limit", d->chi2_limit));
  MF_CALL_GOTO(mf_json_number(j, "rms_limit", d->rms_limit));
  MF_CALL_GOTO(mf_json_number(j, "runs_z", d->runs_z));
  MF_CALL_GOTO(mf_json_number(j, "explained_fraction", d->explained_fraction));
  MF_CALL_GOTO(mf_json_number(j, "model_form_gap", d->model_form_gap));
  MF_CALL_GOTO(mf_json_number(j, "model_form_fe_rms", d->model_form_fe_rms));
  MF_CALL_GOTO(mf_json_bool(j, "model_form_fe_explains", d->model_form_fe_explains));
  MF_CALL_GOTO(mf_json_string(j, "residual_where", d->residual_where));
  MF_CALL_GOTO(mf_json_begin_array(j, "residual_field_range_mT"));
  MF_CALL_GOTO(mf_json_number(j, NULL, d->residual_range[0]));
  MF_CALL_GOTO(mf_json_number(j, NULL, d->residual_range[1]));
  MF_CALL_GOTO(mf_json_end(j));
  MF_CALL_GOTO(mf_json_end(j));
  MF_CALL_GOTO(mf_json_number(j, "discretisation_error", d->discretisation_error));
  if (d->fine_dof_density > 0) MF_CALL_GOTO(mf_json_number(j, "discretisation_dof_density", d->fine_dof_density));
  if (d->fine_layers > 0) MF_CALL_GOTO(mf_json_int(j, "discretisation_layers", d->fine_layers));
  MF_CALL_GOTO(mf_json_begin_object(j, "verdict"));
  const mf_diag_effect *v = d->n_effects > 0 ? &d->effects[0] : NULL;
  MF_CALL_GOTO(mf_json_string(j, "effect", v ? v->effect : d->unexplained ? "unexplained" : "none"));
  MF_CALL_GOTO(mf_json_bool(j, "unexplained", d->unexplained));
  MF_CALL_GOTO(mf_json_bool(j, "tentative", d->tentative && d->n_effects > 0));
  if (v && v->location) MF_CALL_GOTO(mf_json_int(j, "location", v->location));
  else MF_CALL_GOTO(mf_json_null(j, "location"));
  if (v) {
    MF_CALL_GOTO(mf_json_begin_object(j, "parameters"));
    for (int k = 0; k < v->n_params; ++k) MF_CALL_GOTO(mf_json_number(j, v->pname[k], v->value[k]));
    MF_CALL_GOTO(mf_json_end(j));
  }
  MF_CALL_GOTO(mf_json_begin_array(j, "effects"));
  for (int e = 0; e < d->n_effects; ++e) MF_CALL_GOTO(write_effect(j, &d->effects[e], NULL, NAN));
  MF_CALL_GOTO(mf_json_end(j));
  if (d->unexplained && d->n_model > 0) {
    MF_CALL_GOTO(mf_json_begin_object(j, "closest"));
    MF_CALL_GOTO(write_effect(j, &d->model[0], "closest", d->model_rms));
    MF_CALL_GOTO(mf_json_begin_array(j, "effects"));        /* all of the closest model's effects */
    for (int e = 0; e < d->n_model; ++e) MF_CALL_GOTO(write_effect(j, &d->model[e], NULL, NAN));
    MF_CALL_GOTO(mf_json_end(j));
    MF_CALL_GOTO(mf_json_end(j));
  } else MF_CALL_GOTO(mf_json_null(j, "closest"));
  if (d->n_alt > 0 && d->n_effects > 0) {                   /* a rival within delta BIC 10 */
    MF_CALL_GOTO(mf_json_begin_object(j, "alternative"));
    MF_CALL_GOTO(mf_json_begin_array(j, "effects"));
    for (int e = 0; e < d->n_alt; ++e) MF_CALL_GOTO(write_effect(j, &d->alt[e], NULL, NAN));
    MF_CALL_GOTO(mf_json_end(j));
    MF_CALL_GOTO(mf_json_number(j, "delta_bic", d->alt_delta_bic));
    MF_CALL_GOTO(mf_json_end(j));
  } else MF_CALL_GOTO(mf_json_null(j, "alternative"));
  MF_CALL_GOTO(mf_json_string(j, "where", d->unexplained ? d->residual_where : d->where));
  MF_CALL_GOTO(mf_json_string(j, "advice", d->advice));
  MF_CALL_GOTO(mf_json_bool(j, "model_form_suspect", d->model_form_suspect));
  if (d->runner_up >= 0 && d->verdict >= 0) {
    MF_CALL_GOTO(mf_json_string(j, "not_distinguishable_from", d->candidates[d->runner_up].effect));
    MF_CALL_GOTO(mf_json_number(j, "runner_up_delta_bic", d->candidates[d->runner_up].bic - d->candidates[d->verdict].bic));
  }
  MF_CALL_GOTO(mf_json_number(j, "rms_before", d->rms_before));
  MF_CALL_GOTO(mf_json_number(j, "rms_after", d->rms_after));
  MF_CALL_GOTO(mf_json_string(j, "explanation", d->explanation));
  MF_CALL_GOTO(mf_json_end(j));
  MF_CALL_GOTO(mf_json_end(j));
  return mf_json_close(&j, 1);
done:
  mf_json_close(&j, 0);
  return err;
}

int cmd_diagnose(int argc, char **argv) {
  rec_args a;
  int rc = parse_rec_args("diagnose", argc, argv, 1, &a), err = 0;
  if (rc) return rc;
  mf_pattern *p = NULL, *aug = NULL;
  mf_table *rec = NULL, *fine_base = NULL, *fine_aug = NULL;
  mf_diagnosis *d = NULL;
  const char *inputs[3] = {a.pattern, a.recording, NULL};
  const cli_output outs[] = {{"--report", a.report, CLI_OUT_JSON}, {"--plot", a.plot, CLI_OUT_PICTURE}};
  if (a.baseline && strcmp(a.baseline, "E") && strcmp(a.baseline, "M"))
    return cli_usage_error("--baseline %s: expected E or M", a.baseline);
  MF_CALL_GOTO(cli_check_outputs(outs, 2, inputs));
  MF_CALL_GOTO(mf_pattern_read(a.pattern, &p));
  MF_CALL_GOTO(cli_read_recording(a.recording, p, &rec));
  mf_model_options mo;
  cli_model_options(&a.model, &mo);
  mf_diagnose_options o;
  mf_diagnose_options_default(&o);
  if (a.baseline) o.baseline_param = a.baseline;
  o.noise = a.given_noise;
  o.only = a.only;
  cli_progress pg;
  cli_progress_begin(&pg, "candidate fits", a.quiet);
  if (pg.on) { o.progress = cli_progress_update; o.ctx = &pg; }
  err = mf_diagnose(p, &mo, rec, &o, &d);
  cli_progress_end(&pg);
  MF_CALL_GOTO(err);
  printf("diagnosis of %s against %s (%s engine, %d observations)\n\n", a.recording, a.pattern, engine_name(&a, p),
         d->n_points);
  printf("Baseline: the pattern as written with %s fitted (%.4g +- %.2g) misses the recording by rms %.3g %s; "
         "the noise is %.3g %s (%s).\n", d->baseline_param, d->baseline_value, d->baseline_sigma, d->baseline_rms,
         d->rms_units, d->noise, d->rms_units,
         d->noise_estimated ? "estimated from the data" : strcmp(d->rms_units, "sd") == 0 ? "residuals weighted by the _sd columns" : "from the _sd columns or --noise");
  if (isfinite(d->discretisation_error) && d->fine_dof_density > 0)
    printf("Discretisation error of the baseline (the same fit on a mesh 2x finer, %.3g nodes/mm^2%s): rms %.3g %s.\n",
           d->fine_dof_density, d->fine_layers > 0 ? ", twice the layers" : "", d->discretisation_error, d->rms_units);
  else if (isfinite(d->discretisation_error))                     /* 3D: half the element size */
    printf("Discretisation error of the baseline (the same fit with half the element size%s): rms %.3g %s.\n",
           d->fine_layers > 0 ? ", twice the layers" : "", d->discretisation_error, d->rms_units);
  if (d->baseline_rms > 1.5 * d->noise)
    printf("The mismatch: %s, between %.4g and %.4g mT.\n", d->where, d->field_range[0], d->field_range[1]);
  else
    printf("The baseline fits within the noise.\n");
  if (d->n_holdout > 0)
    printf("Held out: every third row (%d), the rest fitted: the baseline predicts them with rms %.3g.\n", d->n_holdout,
           d->baseline_holdout_rms);
  printf("\n  %-26s %9s %10s %10s %9s  %s\n", "candidate", "rms", "BIC", "dBIC", "held-out", "");
  for (int i = 0; i < d->n_candidates && i < 10; ++i) {
    const mf_candidate *c = &d->candidates[i];
    char nm[80], ho[32] = "-";
    if (c->location) snprintf(nm, sizeof nm, "%s:%d", c->effect, c->location);
    else snprintf(nm, sizeof nm, "%s", c->effect);
    if (isfinite(c->holdout_rms)) snprintf(ho, sizeof ho, "%.4g", c->holdout_rms);
    printf("  %-26s %9.4g %10.2f %10.2f %9s  %s\n", nm, c->rms, c->bic, c->delta_bic, ho,
           c->rejected ? c->reason : "eligible");
  }
  if (d->n_candidates > 10) printf("  (%d more in the report)\n", d->n_candidates - 10);
  if (d->n_model > 1 || d->unexplained) {
    printf("\n  best model (%s):", d->unexplained ? "the closest partial explanation" : "effects fitted jointly");
    for (int e = 0; e < d->n_model; ++e) printf(" %s%s%.0d", d->model[e].effect, d->model[e].location ? ":" : "", d->model[e].location);
    if (d->n_model == 0) printf(" none");
    printf("; rms %.4g %s (limit %.3g), chi2 %.1f (limit %.1f), runs z %.2f\n", d->model_rms, d->rms_units, d->rms_limit,
           d->chi2, d->chi2_limit, d->runs_z);
  }
  printf("\nVerdict: %s\n", d->explanation);
  if (d->advice[0]) printf("Advice: %s\n", d->advice);
  if (a.report) {
    MF_CALL_GOTO(write_report(d, &a, a.report));
    printf("wrote %s\n", a.report);
  }
  if (a.plot) {
    const char *bn[1] = {d->baseline_param};
    MF_CALL_GOTO(smooth_prediction(d->baseline_pattern, &mo, bn, &d->baseline_value, 1, rec, &fine_base));
    const mf_table *models[2] = {fine_base, NULL};
    char lab0[96], lab1[128];
    snprintf(lab0, sizeof lab0, "baseline (%s fitted)", d->baseline_param);
    const char *labels[2] = {lab0, lab1};
    int nm = 1;
    if (d->n_model > 0) {                     /* the verdict's model, or the closest partial explanation */
      const char *names[1 + 2 * MF_DIAG_MAX_EFFECTS];
      double vals[1 + 2 * MF_DIAG_MAX_EFFECTS];
      int np = 0;
      size_t len = (size_t)snprintf(lab1, sizeof lab1, "%s", d->unexplained ? "closest:" : "with");
      names[np] = d->baseline_param;
      vals[np++] = d->model_baseline_value;
      for (int e = 0; e < d->n_model; ++e) {
        const mf_diag_effect *x = &d->model[e];
        for (int k = 0; k < x->n_params; ++k) { names[np] = x->pname[k]; vals[np++] = x->value[k]; }
        if (len < sizeof lab1)
          len += (size_t)snprintf(lab1 + len, sizeof lab1 - len, " %s%s%.0d", x->effect, x->location ? ":" : "", x->location);
      }
      MF_CALL_GOTO(mf_pattern_clone(d->baseline_pattern, &aug));   /* self-field: its 0 becomes the fitted s */
      MF_CALL_GOTO(mf_pattern_apply_params(aug, names + 1, vals + 1, np - 1));
      MF_CALL_GOTO(smooth_prediction(aug, &mo, names, vals, 1, rec, &fine_aug));
      models[1] = fine_aug;
      nm = 2;
    }
    char title[256];
    size_t tl = (size_t)snprintf(title, sizeof title, "diagnosis:");
    for (int e = 0; e < d->n_effects && tl < sizeof title; ++e) /* every named effect, as the text names them */
      tl += (size_t)snprintf(title + tl, sizeof title - tl, "%s %s%s%.0d", e ? " +" : "", d->effects[e].effect,
                             d->effects[e].location ? ":" : "", d->effects[e].location);
    if (tl < sizeof title)
      snprintf(title + tl, sizeof title - tl, "%s", d->n_effects > 0 ? (d->tentative ? " (tentative: the data cannot tell "
                                                                                       "a fit from a miss)" : "")
                                                                     : d->unexplained ? " unexplained" : " none");
    MF_CALL_GOTO(mf_plot_panels(rec, models, labels, nm, title, a.plot));
    printf("wrote %s\n", a.plot);
  }
done:
  mf_diagnosis_destroy(&d);
  mf_table_destroy(&rec);
  mf_table_destroy(&fine_base);
  mf_table_destroy(&fine_aug);
  mf_pattern_destroy(&aug);
  mf_pattern_destroy(&p);
  return err ? cli_fail(err) : 0;
}

/* ---- synth ---- */

static uint64_t rng_state;
static double urand(void) {                              /* splitmix64 */
  uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return ((double)(z >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void) { return sqrt(-2.0 * log(urand())) * cos(2.0 * MF_PI * urand()); }  /* Box-Muller */

/* --effect NAME[:LOC]=V[,V]: the one parser of synth's effects; every part is checked against
 * the catalog and the pattern before anything is computed */
/* the creases or patches a located effect may name in p */
static int location_count(const mf_pattern *p, mf_location_kind kind, int *count) {
  const mf_sheet *sh = mf_pattern_sheet(p);
  *count = 0;
  if (kind == MF_LOC_PATCH) *count = sh ? mf_sheet_n_patches(sh) : mf_pattern_n_patches(p);
  else if (sh) *count = mf_sheet_n_creases(sh);
  else {
    mf_crease *cr = NULL;
    MF_CALL(mf_pattern_creases(p, &cr, count));
    mf_free(cr);
  }
  return 0;
}

static int add_effect_arg(mf_pattern *p, const char *arg) {
  const char *eq = strchr(arg, '=');
  size_t len = eq ? (size_t)(eq - arg) : strlen(arg);
  char name[96];
  MF_CHECK(len > 0 && len < sizeof name, MF_ERR_USAGE, "--effect %s: expected NAME[:LOC]=V[,V]", arg);
  snprintf(name, sizeof name, "%.*s", (int)len, arg);
  mf_effect_ref ref;
  mf_effect_parse_status st = mf_effect_parse(name, len, 0, &ref);
  const mf_effect_info *info = ref.info;
  const char *base = info ? info->name : name;
  const char *what = info && info->located == MF_LOC_CREASE ? "crease" : "patch";
  const char *letter = info && info->located == MF_LOC_CREASE ? "K" : "I";
  switch (st) {
  case MF_EFFECT_PARSE_OK: break;
  case MF_EFFECT_PARSE_NO_LOC:
    MF_FAIL(MF_ERR_USAGE, "--effect %s: %s has no location: %s=V%s", arg, base, base, info->n_params > 1 ? "[,V]" : "");
  case MF_EFFECT_PARSE_NEEDS_LOC: MF_FAIL(MF_ERR_USAGE, "--effect %s: %s needs a %s: %s:%s=V", arg, base, what, base, letter);
  case MF_EFFECT_PARSE_BAD_LOC:
  case MF_EFFECT_PARSE_BAD_PARAM:
    if (info && info->located)
      MF_FAIL(MF_ERR_USAGE, "--effect %s: \"%s\" is not a %s number (1, 2, ...): %s:%s=V", arg, name + ref.name_len + 1,
              what, base, letter);
    if (info) MF_FAIL(MF_ERR_USAGE, "--effect %s: %s has no location: %s=V%s", arg, base, base, info->n_params > 1 ? "[,V]" : "");
    /* fall through */
  default:
    MF_FAIL(MF_ERR_USAGE, "--effect %s: unknown effect \"%.*s\" (see magfold help effects)", arg,
            (int)strcspn(name, ":."), name);
  }
  if (info->located) {
    int count;
    MF_CALL(location_count(p, info->located, &count));
    MF_CHECK(ref.location <= count, MF_ERR_USAGE, "--effect %s: %s has %d %s%s", arg, mf_pattern_source(p), count, what,
             count == 1 ? "" : info->located == MF_LOC_CREASE ? "s" : "es");
  }
  MF_CHECK(eq && eq[1], MF_ERR_USAGE, "--effect %s: no value; give its %s: %s=V%s (%s = %g is neutral)", arg,
           info->param[0], name, info->n_params > 1 ? "[,V]" : "", info->param[0], info->neutral[0]);
  double vals[2] = {info->start[0], info->n_params > 1 ? info->neutral[1] : 0.0};
  const char *c = eq + 1;
  for (int k = 0; k < info->n_params && *c; ++k) {
    char *end;
    vals[k] = strtod(c, &end);
    MF_CHECK(end != c && (*end == '\0' || *end == ',') && isfinite(vals[k]), MF_ERR_USAGE,
             "--effect %s: \"%s\" is not a number", arg, c);
    MF_CHECK(vals[k] >= info->lo[k] && vals[k] <= info->hi[k], MF_ERR_USAGE,
             "--effect %s: %s = %g lies outside its physical bounds [%g, %g]%s%s", arg, info->param[k], vals[k], info->lo[k],
             info->hi[k], info->unit[k][0] ? " " : "", info->unit[k]);
    c = *end ? end + 1 : end;
  }
  MF_CHECK(*c == '\0', MF_ERR_USAGE, "--effect %s: %s takes %d value%s", arg, base, info->n_params,
           info->n_params > 1 ? "s" : "");
  for (int k = 0; k < info->n_params; ++k) {
    char full[128];
    snprintf(full, sizeof full, "%s%s%s", name, k ? "." : "", k ? info->param[k] : "");
    const char *one[1] = {full};
    MF_CALL(mf_pattern_apply_params(p, one, &vals[k], 1));
  }
  return 0;
}

/* The columns a lab would record: the folds (default when there are creases), or the tip
 * (a rod), or everything. */
static int select_columns(const mf_table *full, const char *which, mf_table **out) {
  int has_fold = mf_table_col(full, "fold1_deg") >= 0;
  const char *w = which ? which : (has_fold ? "folds" : "tip");
  const char *names[512];
  int idx[512], n = 0;
  for (int j = 0; j < full->n_cols && n < 512; ++j) {
    const char *nm = full->names[j];
    int keep = strcmp(nm, "B_mT") == 0 || strcmp(w, "all") == 0 ||
               (strcmp(w, "folds") == 0 && strncmp(nm, "fold", 4) == 0) ||
               (strcmp(w, "tip") == 0 && strncmp(nm, "tip_", 4) == 0) ||
               strcmp(nm, "disp_mm") == 0 || strcmp(nm, "force_mN") == 0;
    if (keep) { idx[n] = j; names[n++] = nm; }
  }
  MF_CALL(mf_table_create(n, names, out));
  double row[512];
  for (int i = 0; i < full->n_rows; ++i) {
    for (int k = 0; k < n; ++k) row[k] = mf_table_get(full, i, idx[k]);
    MF_CALL(mf_table_add_row(*out, row, 0));
  }
  return 0;
}

int cmd_synth(int argc, char **argv) {
  rec_args a;
  int rc = parse_rec_args("synth", argc, argv, 0, &a), err = 0;
  if (rc) return rc;
  if (!a.out) return cli_usage_error("synth needs -o RECORDING.csv");
  mf_pattern *p = NULL;
  mf_model *m = NULL;
  mf_result *r = NULL;
  mf_table *t = NULL, *full = NULL;
  double *B = NULL;
  int nB = 0;
  const char *inputs[2] = {a.pattern, NULL};
  if (a.columns && strcmp(a.columns, "all") && strcmp(a.columns, "folds") && strcmp(a.columns, "tip"))
    return cli_usage_error("--columns %s: expected folds, tip or all", a.columns);
  const cli_output outs[] = {{"-o", a.out, CLI_OUT_CSV}};
  if (a.field) MF_CALL_GOTO(cli_parse_sweep("--field", a.field, &B, &nB));
  MF_CALL_GOTO(cli_check_outputs(outs, 1, inputs));
  MF_CALL_GOTO(mf_pattern_read(a.pattern, &p));
  for (int i = 0; i < a.n_effects; ++i) MF_CALL_GOTO(add_effect_arg(p, a.effects[i]));
  if (!a.field) {
    const mf_field *f = mf_pattern_field(p);
    MF_CHECK_GOTO(f->n_values > 0, MF_ERR_INPUT, "%s: the pattern has no <field> values; give --field", a.pattern);
    nB = f->n_values;
    MF_MALLOC_GOTO(B, nB, double);
    memcpy(B, f->values, (size_t)nB * sizeof *B);
  }
  mf_model_options mo;
  cli_model_options(&a.model, &mo);
  MF_CALL_GOTO(mf_model_create(p, &mo, &m));
  MF_CALL_GOTO(mf_model_solve(m, B, nB, NULL, NULL, &r));
  MF_CALL_GOTO(mf_result_to_table(r, &full));
  MF_CALL_GOTO(select_columns(full, a.columns, &t));
  rng_state = (uint64_t)a.seed * 0x2545F4914F6CDD1Dull + 1;
  for (int j = 0; j < t->n_cols; ++j) {
    const char *nm = t->names[j];
    double s = 0.0;
    if (strstr(nm, "_deg")) s = a.noise;
    else if (strstr(nm, "tip_") && strstr(nm, "_mm")) s = a.noise_mm;
    else if (strcmp(nm, "force_mN") == 0) s = a.noise_mN;
    if (s > 0)
      for (int i = 0; i < t->n_rows; ++i) t->data[i * t->n_cols + j] += s * gauss();
  }
  char comment[1024];
  size_t len = (size_t)snprintf(comment, sizeof comment, "magfold synth %s (%s engine), seed %d, noise %g deg %g mm %g mN; effects:",
                                a.pattern, engine_name(&a, p), a.seed, a.noise, a.noise_mm, a.noise_mN);
  for (int i = 0; i < a.n_effects && len < sizeof comment - 64; ++i)
    len += (size_t)snprintf(comment + len, sizeof comment - len, " %s", a.effects[i]);
  if (a.n_effects == 0) snprintf(comment + len, sizeof comment - len, " none");
  MF_CALL_GOTO(mf_table_write_csv(t, comment, a.out));
  if (!a.quiet) printf("wrote %s (%d rows, %d columns)\n", a.out, t->n_rows, t->n_cols);
done:
  mf_free(B);
  mf_table_destroy(&t);
  mf_table_destroy(&full);
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
  return err ? cli_fail(err) : 0;
}
