/* mf_residuals and mf_fit (engine/fit.c) on the MEK, without the command line.
 * 1. mf_residuals on hand-made tables: which columns and rows count, known offsets give known
 *    residuals, _sd columns divide them (and set the weighted flag), row-count mismatch refused.
 * 2. A recording synthesized from patterns/accordion4.xml at a known E (mf_model_solve +
 *    mf_result_to_table): its residuals against the model's prediction vanish, an offset shows.
 * 3. mf_fit recovers E from a start 1.5 E away; on noisy recordings its sigma equals
 *    sqrt(s^2 (J^T J)^-1) from a Jacobian by finite differences computed here, and shrinks
 *    like 1/sqrt(n) when every field is recorded twice.
 * 4. at_bound: g fitted on patterns/bottom-face.xml to a recording whose gravity points the
 *    other way lands on its lower bound 0 and is flagged.
 * 5. mf_model_predict solves the distinct fields as one sorted sweep: on accordion4 (one stable
 *    branch) an up-and-down recording, a shuffled one and one through negative fields predict
 *    what continuation in the recorded order (mf_model_solve) gives, to the solver's tolerance;
 *    and on a rod through its buckling field.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_engine.h"
#include "mf_io.h"
#include "test_util.h"

#define NB 9                                   /* fields of a synthesized recording: 0 to 40 mT */

static mf_pattern *read_pattern(const char *name) {
  char path[1024];
  mf_pattern *p = NULL;
  snprintf(path, sizeof path, "%s/patterns/%s", MF_SOURCE_DIR, name);
  if (mf_pattern_read(path, &p) != 0) printf("cannot read %s: %s\n", path, mf_error_last()->msg);
  return p;
}

static mf_model *make_model(const mf_pattern *p) {
  mf_model_options o;
  mf_model *m = NULL;
  mf_model_options_default(&o);
  if (!p || mf_model_create(p, &o, &m) != 0) printf("cannot create the model: %s\n", mf_error_last()->msg);
  return m;
}

/* a table from rows of values (row-major, nrows x ncols) */
static mf_table *make_table(int ncols, const char *const *names, int nrows, const double *v) {
  mf_table *t = NULL;
  if (mf_table_create(ncols, names, &t) != 0) return NULL;
  for (int i = 0; i < nrows; ++i) mf_table_add_row(t, v + i * ncols, 0);
  return t;
}

/* the fields of a recording, each `times` times in a row */
static int sweep_fields(int times, double *B) {
  int n = 0;
  for (int i = 0; i < NB; ++i)
    for (int k = 0; k < times; ++k) B[n++] = 5e-3 * i;
  return n;
}

/* the model's result at fields B[0..n-1] as a recording table, *out: mf_table_destroy */
static int synthesize(mf_model *m, const double *B, int n, mf_table **out) {
  mf_result *r = NULL;
  int err = mf_model_solve(m, B, n, NULL, NULL, &r);
  if (!err) err = mf_result_to_table(r, out);
  mf_result_destroy(&r);
  return err;
}

/* Gaussian deviates (Box-Muller on a fixed linear congruential sequence) */
static double gauss(unsigned *seed) {
  double u[2];
  for (int k = 0; k < 2; ++k) {
    *seed = *seed * 1103515245u + 12345u;
    u[k] = (((*seed >> 8) & 0xFFFFFF) + 0.5) / 16777216.0;
  }
  return sqrt(-2.0 * log(u[0])) * cos(6.283185307179586 * u[1]);
}

/* keep B_mT and the fold columns of t, with Gaussian noise of sd deg on the folds */
static mf_table *noisy_folds(const mf_table *t, double sd, unsigned seed) {
  const char *names[32];
  int cols[32], nc = 0;
  for (int j = 0; j < t->n_cols && nc < 32; ++j)
    if (strcmp(t->names[j], "B_mT") == 0 || strncmp(t->names[j], "fold", 4) == 0) {
      names[nc] = t->names[j];
      cols[nc++] = j;
    }
  mf_table *o = NULL;
  if (mf_table_create(nc, names, &o) != 0) return NULL;
  for (int i = 0; i < t->n_rows; ++i) {
    double row[32];
    for (int c = 0; c < nc; ++c) row[c] = mf_table_get(t, i, cols[c]) + (c > 0 ? sd * gauss(&seed) : 0.0);
    mf_table_add_row(o, row, 0);
  }
  return o;
}

/* ---- 1. residuals on hand-made tables ---- */

static void test_residuals_tables(void) {
  static const char *pn[4] = {"B_mT", "fold1_deg", "fold2_deg", "tip_x_mm"};
  static const double pv[3 * 4] = {0, 1, 2, 30, 10, 11, 12, 31, 20, 21, 22, 32};
  /* fold1 recorded 0.5 below the prediction, fold2 0.25 above (one cell empty); force_mN
   * is not predicted and temp_C not an observable: neither counts, nor does B_mT */
  static const char *rn[5] = {"B_mT", "fold1_deg", "fold2_deg", "force_mN", "temp_C"};
  const double rv[3 * 5] = {0, 0.5, 2.25, 7, 20, 10, 10.5, NAN, 7, 20, 20, 20.5, 22.25, 7, 20};
  mf_table *pred = make_table(4, pn, 3, pv), *rec = make_table(5, rn, 3, rv), *rec_sd = NULL, *short_rec = NULL;
  double r[8];
  int col[8], row[8], n = -1, w = -1, n0 = -1;
  CHECK(mf_residuals(pred, rec, r, col, row, &n, &w) == 0, "mf_residuals: %s", mf_error_last()->msg);
  CHECK(n == 5 && w == 0, "residuals: n %d (expected 5: 3 of fold1, 2 of fold2), weighted %d", n, w);
  static const double want_r[5] = {0.5, 0.5, 0.5, -0.25, -0.25};
  static const int want_col[5] = {1, 1, 1, 2, 2}, want_row[5] = {0, 1, 2, 0, 2};
  for (int i = 0; i < 5 && n == 5; ++i)
    CHECK(fabs(r[i] - want_r[i]) < 1e-12 && col[i] == want_col[i] && row[i] == want_row[i],
          "residual %d: %g at column %d row %d (expected %g, %d, %d)", i, r[i], col[i], row[i], want_r[i], want_col[i],
          want_row[i]);
  CHECK(mf_residuals(pred, rec, NULL, NULL, NULL, &n0, NULL) == 0 && n0 == 5, "counting only (r NULL): %d", n0);

  /* sd columns: fold1 divided by 0.25 and 0.5, an empty sd weighs 1; an sd <= 0 weighs 1 too */
  static const char *sn[5] = {"B_mT", "fold1_deg", "fold1_deg_sd", "fold2_deg", "fold2_deg_sd"};
  const double sv[3 * 5] = {0, 0.5, 0.25, 2.25, 0, 10, 10.5, 0.5, NAN, 0, 20, 20.5, NAN, 22.25, 0};
  rec_sd = make_table(5, sn, 3, sv);
  CHECK(mf_residuals(pred, rec_sd, r, col, NULL, &n, &w) == 0 && n == 5 && w == 1, "with sd: n %d weighted %d", n, w);
  static const double want_w[5] = {2.0, 1.0, 0.5, -0.25, -0.25};
  for (int i = 0; i < 5 && n == 5; ++i)
    CHECK(fabs(r[i] - want_w[i]) < 1e-12, "weighted residual %d: %g (expected %g)", i, r[i], want_w[i]);
  CHECK(n == 5 && col[0] == 1 && col[3] == 3, "weighted: residual columns %d, %d (expected 1, 3)", col[0], col[3]);

  short_rec = make_table(5, rn, 2, rv);
  CHECK(mf_residuals(pred, short_rec, r, NULL, NULL, &n, NULL) == MF_ERR_USAGE, "3 predicted rows, 2 recorded: refused");
  mf_table_destroy(&pred);
  mf_table_destroy(&rec);
  mf_table_destroy(&rec_sd);
  mf_table_destroy(&short_rec);
}

/* ---- 2. residuals of a synthesized recording ---- */

static void test_residuals_synthesized(mf_model *m, const mf_table *rec) {
  mf_table *pred = NULL;
  int n = 0, w = 1, nr = rec->n_rows, nobs = rec->n_cols - 1;     /* every column but B_mT */
  double *r = malloc((size_t)nr * (size_t)nobs * sizeof *r), big = 0.0;
  CHECK(mf_model_predict(m, rec, &pred) == 0, "predict: %s", mf_error_last()->msg);
  CHECK(pred && mf_residuals(pred, rec, r, NULL, NULL, &n, &w) == 0 && n == nr * nobs && w == 0,
        "synthesized: %d residuals (expected %d x %d), weighted %d", n, nr, nobs, w);
  for (int i = 0; i < n; ++i) big = fmax(big, fabs(r[i]));
  CHECK(big < 1e-9, "the model's own recording: largest residual %.3g (expected 0: same solves)", big);

  /* every fold recorded 0.1 deg high: residuals -0.1 on the folds, 0 elsewhere */
  const char *names[64];
  for (int j = 0; j < rec->n_cols && j < 64; ++j) names[j] = rec->names[j];
  mf_table *off = make_table(rec->n_cols, names, rec->n_rows, rec->data);
  for (int i = 0; off && i < nr; ++i)
    for (int j = 0; j < rec->n_cols; ++j)
      if (strncmp(rec->names[j], "fold", 4) == 0) off->data[i * off->n_cols + j] += 0.1;
  int *col = malloc((size_t)nr * (size_t)nobs * sizeof *col), bad = 0;
  CHECK(off && pred && mf_residuals(pred, off, r, col, NULL, &n, NULL) == 0 && n == nr * nobs, "offset: %d residuals", n);
  for (int i = 0; i < n; ++i) {
    double want = strncmp(off->names[col[i]], "fold", 4) == 0 ? -0.1 : 0.0;
    bad += !(fabs(r[i] - want) < 1e-9);
  }
  CHECK(bad == 0, "folds recorded 0.1 deg high: %d residuals differ from -0.1 (folds) / 0 (tip)", bad);
  free(col);
  free(r);
  mf_table_destroy(&off);
  mf_table_destroy(&pred);
}

/* ---- 3. fitting E ---- */

/* mf_fit of one parameter from `start`, the result (NULL on failure) */
static mf_fit_result *fit1(mf_model *m, const mf_table *rec, const char *param, double start) {
  const char *names[1] = {param};
  mf_fit_result *f = NULL;
  mf_model_set_param(m, param, start);
  int err = mf_fit(m, rec, names, 1, NULL, &f);
  CHECK(err == 0 && f, "fit %s: %s", param, err ? mf_error_last()->msg : "");
  return f;
}

static void test_fit_exact(mf_model *m, const mf_table *rec, double E) {
  mf_fit_result *f = fit1(m, rec, "E", 1.5 * E);
  double Em = NAN;
  if (!f) return;
  mf_model_get_param(m, "E", &Em);
  /* The recording is the model's own output: at the true E every residual is the solver's
   * round-off (Newton stops at a scaled gradient of 1e-11, folds to ~1e-9 deg), while dfold/dE
   * is ~10 deg per unit relative change of E: E is determined to ~1e-10, asserted to 1e-7. */
  CHECK(fabs(f->value[0] / E - 1.0) < 1e-7, "E from 1.5 E: %.12g, true %.12g (relative %.2g)", f->value[0], E,
        f->value[0] / E - 1.0);
  CHECK(f->rms < 1e-6 && f->rms_start > 1.0, "rms %.3g after the fit (%.3g at the start)", f->rms, f->rms_start);
  CHECK(f->n_points == rec->n_rows * (rec->n_cols - 1) && f->weighted == 0, "%d points, weighted %d", f->n_points,
        f->weighted);
  CHECK(f->at_bound[0] == 0, "E is inside its bounds (0, inf): at_bound %d", f->at_bound[0]);
  CHECK(Em == f->value[0], "the model is left at the fitted E: %.12g vs %.12g", Em, f->value[0]);
  CHECK(f->prediction && f->prediction->n_rows == rec->n_rows, "the fitted prediction has the recording's rows");
  printf("E fit: %.12g from %.12g (relative error %.2g), %d iterations, %d evaluations\n", f->value[0], 1.5 * E,
         f->value[0] / E - 1.0, f->iterations, f->evaluations);
  mf_fit_result_destroy(&f);
}

/* sqrt(s^2 / (J^T J)) for parameter E at the model's current value: J by central differences
 * of the residuals (step h E), s^2 = |r|^2 / (n - 1) at that E; NAN on failure */
static double sigma_by_hand(mf_model *m, const mf_table *rec, double h) {
  double E, s2 = 0.0, jtj = 0.0;
  int n = 0, ok = 1;
  mf_model_get_param(m, "E", &E);
  double *r[3] = {NULL, NULL, NULL};
  for (int k = 0; k < 3 && ok; ++k) {                            /* E, E (1 + h), E (1 - h) */
    mf_table *pred = NULL;
    mf_model_set_param(m, "E", E * (k == 0 ? 1.0 : k == 1 ? 1.0 + h : 1.0 - h));
    r[k] = malloc((size_t)rec->n_rows * (size_t)rec->n_cols * sizeof(double));
    ok = mf_model_predict(m, rec, &pred) == 0 && mf_residuals(pred, rec, r[k], NULL, NULL, &n, NULL) == 0;
    mf_table_destroy(&pred);
  }
  mf_model_set_param(m, "E", E);
  for (int i = 0; ok && i < n; ++i) {
    double J = (r[1][i] - r[2][i]) / (2.0 * h * E);
    s2 += r[0][i] * r[0][i];
    jtj += J * J;
  }
  for (int k = 0; k < 3; ++k) free(r[k]);
  return ok ? sqrt(s2 / (n - 1) / jtj) : NAN;
}

static void test_fit_sigma(mf_model *m, double E) {
  double B[2 * NB], sig[2], s[2], val[2];
  for (int pass = 0; pass < 2; ++pass) {                        /* each field once, then twice */
    mf_table *clean = NULL, *rec = NULL;
    int n = sweep_fields(pass + 1, B);
    mf_model_set_param(m, "E", E);
    CHECK(synthesize(m, B, n, &clean) == 0, "synthesize %d rows: %s", n, mf_error_last()->msg);
    rec = clean ? noisy_folds(clean, 0.05, 11u + (unsigned)pass) : NULL;
    mf_fit_result *f = rec ? fit1(m, rec, "E", 1.5 * E) : NULL;
    sig[pass] = f ? f->sigma[0] : NAN;
    val[pass] = f ? f->value[0] : NAN;
    s[pass] = f ? sqrt(f->rss / (f->n_points - 1)) : NAN;
    /* the fit's sigma is sqrt(s^2 (J^T J)^-1) with its own central differences (step 1e-5 E);
     * this one steps 1e-4 E: truncation ~h^2 = 1e-8, solver noise ~1e-9 deg / (h 10 deg) = 1e-6
     * of J: 1e-5 */
    double mine = f ? sigma_by_hand(m, rec, 1e-4) : NAN;
    CHECK(fabs(mine / sig[pass] - 1.0) < 1e-5, "%d rows: sigma %.6g, by hand sqrt(s^2/(J^T J)) %.6g", n, sig[pass], mine);
    /* 0.05 deg of noise moves E by a few sigma at most */
    CHECK(fabs(val[pass] - E) < 5.0 * sig[pass], "%d noisy rows: E %.6g, true %.6g, sigma %.3g", n, val[pass], E,
          sig[pass]);
    CHECK(fabs(s[pass] / 0.05 - 1.0) < 0.35, "%d rows: residual sd %.4g deg for noise of 0.05 deg", n, s[pass]);
    printf("%2d rows: E %.8g +- %.4g (by hand: relative difference %.1e), residual sd %.5f deg\n", n, val[pass],
           sig[pass], mine / sig[pass] - 1.0, s[pass]);
    mf_fit_result_destroy(&f);
    mf_table_destroy(&rec);
    mf_table_destroy(&clean);
  }
  /* twice the rows: J^T J doubles, so sigma falls by sqrt(2) times the ratio of the two
   * residual sds; what remains is J's change between the two fitted E (a few sigma, ~1e-3) */
  double ratio = sig[1] / sig[0], want = s[1] / s[0] / sqrt(2.0);
  CHECK(fabs(ratio / want - 1.0) < 1e-2, "sigma(2n)/sigma(n) = %.5f, expected (s2n/sn)/sqrt(2) = %.5f", ratio, want);
  printf("sigma(2n)/sigma(n) = %.5f, (s2n/sn)/sqrt(2) = %.5f\n", ratio, want);
  CHECK(ratio > 0.5 && ratio < 0.95, "sigma(2n)/sigma(n) = %.4f, 1/sqrt(2) = 0.7071 (within the sds' scatter)", ratio);
}

/* ---- 4. a parameter on its bound ---- */

static void test_at_bound(void) {
  mf_pattern *p = read_pattern("bottom-face.xml"), *up = NULL;
  double g[2] = {0, 0}, B[NB];
  mf_model *m = make_model(p), *mu = NULL;
  mf_table *rec = NULL;
  /* the recording: the same strip with its gravity reversed (the optimum of g >= 0 is below 0) */
  if (p && mf_pattern_gravity(p, g, NULL) && mf_pattern_clone(p, &up) == 0) {
    g[0] = -g[0];
    g[1] = -g[1];
    mf_pattern_set_gravity(up, g, 0);
    mu = make_model(up);
  }
  int n = sweep_fields(1, B);
  CHECK(mu && synthesize(mu, B, n, &rec) == 0, "synthesize the reversed-gravity recording: %s", mf_error_last()->msg);
  mf_fit_result *f = (m && rec) ? fit1(m, rec, "g", 9.81) : NULL;
  if (f) {
    CHECK(f->at_bound[0] == 1 && f->value[0] >= 0.0 && f->value[0] < 1e-3 && f->lo[0] == 0.0,
          "g on a reversed-gravity recording: %.3g m/s^2 (bounds %g..%g), at_bound %d", f->value[0], f->lo[0], f->hi[0],
          f->at_bound[0]);
    CHECK(f->ci_lo[0] == f->lo[0], "the interval of a value on its bound starts at the bound: %g", f->ci_lo[0]);
    printf("g on its bound: %.3g m/s^2, at_bound %d, %d iterations\n", f->value[0], f->at_bound[0], f->iterations);
  }
  mf_fit_result_destroy(&f);
  mf_table_destroy(&rec);
  mf_model_destroy(&m);
  mf_model_destroy(&mu);
  mf_pattern_destroy(&p);
  mf_pattern_destroy(&up);
}

/* ---- 5. the sorted sweep against continuation in the recorded order ---- */

/* a recording of fields B [n] (T): the B_mT column only (mf_model_predict reads no other) */
static mf_table *field_table(const double *B, int n) {
  const char *names[] = {"B_mT"};
  mf_table *t = NULL;
  if (mf_table_create(1, names, &t) != 0) return NULL;
  for (int i = 0; i < n; ++i) {
    double v = B[i] * 1e3;
    mf_table_add_row(t, &v, i + 2);
  }
  return t;
}

/* largest |difference| (deg, mm) of the fold and tip columns of the prediction and of the recorded-order
 * solve at B [n]; -1 when either fails */
static double predict_vs_path(mf_model *m, const double *B, int n) {
  mf_table *rec = field_table(B, n), *pred = NULL, *path = NULL;
  double worst = -1;
  if (rec && mf_model_predict(m, rec, &pred) == 0 && synthesize(m, B, n, &path) == 0 && pred->n_rows == n &&
      path->n_rows == n && pred->n_cols == path->n_cols) {
    worst = 0;
    for (int j = 0; j < pred->n_cols; ++j)
      if (strncmp(pred->names[j], "fold", 4) == 0 || strncmp(pred->names[j], "tip_", 4) == 0)
        for (int i = 0; i < n; ++i) worst = fmax(worst, fabs(mf_table_get(pred, i, j) - mf_table_get(path, i, j)));
  } else printf("predict or solve failed: %s\n", mf_error_last()->msg);
  mf_table_destroy(&rec);
  mf_table_destroy(&pred);
  mf_table_destroy(&path);
  return worst;
}

static void test_sorted_sweep(mf_model *m) {
  enum { N = 200 };
  double B[N];
  unsigned seed = 7;
  int n = 0;
  for (int k = 0; k <= 25; ++k) B[n++] = 4e-3 * k;                  /* 0 -> 100 mT -> 0, 4 mT steps */
  for (int k = 24; k >= 0; --k) B[n++] = 4e-3 * k;
  double d_updown = predict_vs_path(m, B, n);
  for (int i = 0; i < N; ++i) {                                       /* 200 fields in 0..60 mT, at random */
    seed = seed * 1103515245u + 12345u;
    B[i] = 0.5e-3 * (double)((seed >> 8) % 121);
  }
  double d_shuffled = predict_vs_path(m, B, N);
  for (int i = 0; i < N; ++i) B[i] = -30e-3 + 60e-3 * fabs(sin(0.37 * i)) * (i % 2 ? 1 : -1) * 0.5 + 15e-3;
  double d_negative = predict_vs_path(m, B, N);
  /* the continuation's scaled residual tolerance is 1e-11: states agree to ~1e-8 rad */
  CHECK(d_updown >= 0 && d_updown < 1e-6, "51-row up-and-down recording: sorted sweep vs recorded order %.3g deg", d_updown);
  CHECK(d_shuffled >= 0 && d_shuffled < 1e-6, "200 shuffled fields: sorted sweep vs recorded order %.3g deg", d_shuffled);
  CHECK(d_negative >= 0 && d_negative < 1e-6, "200 fields either side of 0: sorted sweep vs recorded order %.3g deg",
        d_negative);
  printf("sorted sweep vs recorded order: %.3g, %.3g, %.3g deg\n", d_updown, d_shuffled, d_negative);

  /* the Zhao rod in an antiparallel field buckles near 3 mT (a supercritical pitchfork: the
   * stable branch stays smooth, so the sorted sweep applies); next to the buckling field the
   * stiffness is small and the states agree less closely (5.9e-6 mm measured) */
  mf_pattern *p = read_pattern("zhao2019-rod-reversal.xml");
  mf_model *ms = make_model(p);
  n = 0;
  for (int k = 0; k <= 40; k += 2) B[n++] = 1e-3 * k;
  for (int k = 38; k >= -20; k -= 2) B[n++] = 1e-3 * k;
  for (int k = -18; k <= 10; k += 2) B[n++] = 1e-3 * k;
  double d_path = ms ? predict_vs_path(ms, B, n) : -1;
  CHECK(d_path >= 0 && d_path < 2e-5, "the buckling rod 0 -> 40 -> -20 -> 10 mT: sorted sweep vs recorded order "
        "%.3g (mm, deg)", d_path);
  mf_model_destroy(&ms);
  mf_pattern_destroy(&p);
}

int main(void) {
  test_residuals_tables();
  mf_pattern *p = read_pattern("accordion4.xml");
  mf_model *m = make_model(p);
  mf_table *rec = NULL;
  double E = NAN, B[NB];
  if (m) {
    mf_model_get_param(m, "E", &E);
    CHECK(synthesize(m, B, sweep_fields(1, B), &rec) == 0, "synthesize: %s", mf_error_last()->msg);
  }
  if (rec) {
    test_residuals_synthesized(m, rec);
    test_fit_exact(m, rec, E);
    test_fit_sigma(m, E);
    test_sorted_sweep(m);
  }
  test_at_bound();
  mf_table_destroy(&rec);
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
  return TEST_DONE();
}
