/* Diagnosis benchmark: 4 creases x 11 fields with the whole effect catalog (target: < 2 s
 * on one core). The recording is synthesised in code: hinge stiffening, 0.5 deg noise.
 * Then two effects at once (hinge stiffening and crease 1 twice as stiff, 0.4 deg noise,
 * 21 fields to 200 mT): the combined verdict's forward selection (target: < 10 s).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _DEFAULT_SOURCE /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "build_pattern.h"
#include "mf_engine.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* the 4-crease accordion's fold angles at B [n] (T) with effects e [ne], Gaussian noise (deg) */
static mf_table *record(const mf_pattern *p, const mf_effect *e, int ne, const double *B, int n, double noise, unsigned seed) {
  mf_pattern *q = NULL;
  mf_model *m = NULL;
  mf_result *r = NULL;
  mf_table *rec = NULL, *folds = NULL;
  mf_pattern_clone(p, &q);
  for (int i = 0; i < ne; ++i) mf_pattern_add_effect(q, &e[i]);
  if (mf_model_create(q, NULL, &m) || mf_model_solve(m, B, n, NULL, NULL, &r) || mf_result_to_table(r, &rec)) {
    printf("synthesis failed: %s\n", mf_error_last()->msg);
    goto done;
  }
  for (int i = 0; i < rec->n_rows; ++i)
    for (int k = 1; k <= 4; ++k) {                     /* Box-Muller */
      seed = seed * 1103515245u + 12345u; double u1 = ((seed >> 8) + 0.5) / 16777216.0;
      seed = seed * 1103515245u + 12345u; double u2 = ((seed >> 8) + 0.5) / 16777216.0;
      rec->data[i * rec->n_cols + k] += noise * sqrt(-2 * log(u1)) * cos(2 * MF_PI * u2);
    }
  const char *names[5] = {"B_mT", "fold1_deg", "fold2_deg", "fold3_deg", "fold4_deg"};
  mf_table_create(5, names, &folds);
  for (int i = 0; i < rec->n_rows; ++i) mf_table_add_row(folds, rec->data + i * rec->n_cols, 0);
done:
  mf_table_destroy(&rec);
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&q);
  return folds;
}

static int two_effects(const mf_pattern *p) {
  mf_effect e[2];
  memset(e, 0, sizeof e);
  strcpy(e[0].name, "hinge-stiffening");
  e[0].params[0] = 2.0;
  e[0].n_params = 1;
  strcpy(e[1].name, "crease-stiffness");
  e[1].location = 1;
  e[1].params[0] = 2.0;
  e[1].n_params = 1;
  double B[21];
  for (int i = 0; i < 21; ++i) B[i] = 0.01 * i;
  mf_table *folds = record(p, e, 2, B, 21, 0.4, 11);
  if (!folds) return 1;
  double best = INFINITY;
  mf_diagnosis *d = NULL;
  for (int rep = 0; rep < 3; ++rep) {
    mf_diagnosis_destroy(&d);
    double t0 = now();
    if (mf_diagnose(p, NULL, folds, NULL, &d)) { printf("diagnose failed: %s\n", mf_error_last()->msg); return 1; }
    best = fmin(best, now() - t0);
  }
  printf("diagnose, two effects, 4 creases x 21 fields (forward selection from the best 3 single candidates): %.3f s "
         "(best of 3, one core; target < 10 s)\n", best);
  printf("verdict:");
  for (int i = 0; i < d->n_effects; ++i) printf(" %s%s%.0d = %.3g", d->effects[i].effect, d->effects[i].location ? ":" : "",
                                                d->effects[i].location, d->effects[i].value[0]);
  if (d->n_effects == 0) printf(" %s", d->unexplained ? "unexplained" : "none");
  printf(" (true: hinge-stiffening = 2, crease-stiffness:1 = 2; rms %.3f -> %.3f deg, noise estimate %.3f deg)\n",
         d->rms_before, d->rms_after, d->noise);
  if (d->n_alt > 0) {
    printf("not clearly distinguishable from:");
    for (int i = 0; i < d->n_alt; ++i) printf(" %s%s%.0d = %.3g", d->alt[i].effect, d->alt[i].location ? ":" : "",
                                              d->alt[i].location, d->alt[i].value[0]);
    printf(" (delta BIC %.1f)\n", d->alt_delta_bic);
  }
  if (d->advice[0]) printf("advice: %s\n", d->advice);
  mf_diagnosis_destroy(&d);
  mf_table_destroy(&folds);
  return 0;
}

int main(void) {
  strip_spec s;
  memset(&s, 0, sizeof s);
  s.length = 119e-3; s.thickness = 3.18e-3; s.width = 15e-3; s.E_sub = 564e3; s.rho_sub = 1050;
  s.M = 35000; s.rho_mae = 2354; s.n = 4; s.field_dir[1] = 1; s.gravity = 1; s.g[0] = 9.81;
  for (int i = 0; i < 4; ++i) {
    s.at[i] = 4.765e-3 + i * 29.83e-3; s.len[i] = 20.3e-3; s.thick[i] = 3.18e-3; s.mdir[i][0] = (i % 2) ? -1 : 1;
  }
  mf_pattern *p = build_strip(&s), *q = NULL;
  mf_pattern_clone(p, &q);
  mf_effect e;
  memset(&e, 0, sizeof e);
  strcpy(e.name, "hinge-stiffening");
  e.params[0] = 2.0;
  e.n_params = 1;
  mf_pattern_add_effect(q, &e);
  double B[11];
  for (int i = 0; i < 11; ++i) B[i] = 0.01 * i;
  mf_model *m = NULL;
  mf_result *r = NULL;
  mf_table *rec = NULL;
  if (mf_model_create(q, NULL, &m) || mf_model_solve(m, B, 11, NULL, NULL, &r) || mf_result_to_table(r, &rec)) {
    printf("synthesis failed: %s\n", mf_error_last()->msg);
    return 1;
  }
  unsigned seed = 7;
  for (int i = 0; i < rec->n_rows; ++i)
    for (int k = 1; k <= 4; ++k) {                     /* Box-Muller, 0.5 deg */
      seed = seed * 1103515245u + 12345u; double u1 = ((seed >> 8) + 0.5) / 16777216.0;
      seed = seed * 1103515245u + 12345u; double u2 = ((seed >> 8) + 0.5) / 16777216.0;
      rec->data[i * rec->n_cols + k] += 0.5 * sqrt(-2 * log(u1)) * cos(2 * MF_PI * u2);
    }
  /* keep only B and the folds, as a lab records */
  const char *names[5] = {"B_mT", "fold1_deg", "fold2_deg", "fold3_deg", "fold4_deg"};
  mf_table *folds = NULL;
  mf_table_create(5, names, &folds);
  for (int i = 0; i < rec->n_rows; ++i) mf_table_add_row(folds, rec->data + i * rec->n_cols, 0);
  double best = INFINITY;
  mf_diagnosis *d = NULL;
  for (int rep = 0; rep < 3; ++rep) {
    mf_diagnosis_destroy(&d);
    double t0 = now();
    if (mf_diagnose(p, NULL, folds, NULL, &d)) { printf("diagnose failed: %s\n", mf_error_last()->msg); return 1; }
    best = fmin(best, now() - t0);
  }
  printf("diagnose, 4 creases x 11 fields, %d candidates (whole catalog, every location): %.3f s (best of 3, one core)\n",
         d->n_candidates, best);
  printf("verdict: %s (rms %.3f -> %.3f deg, noise estimate %.3f deg)\n",
         d->verdict >= 0 ? d->candidates[d->verdict].effect : "none", d->rms_before, d->rms_after, d->noise);
  mf_diagnosis_destroy(&d);
  mf_table_destroy(&folds);
  if (two_effects(p)) return 1;
  mf_table_destroy(&rec);
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&q);
  mf_pattern_destroy(&p);
  return 0;
}
