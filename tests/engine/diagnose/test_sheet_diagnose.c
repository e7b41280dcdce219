/* Diagnosis on a sheet (fit/diagnose work on sheets through the model interface).
 * The shipped accordion written as a sheet; a recording made by the sheet engine with crease 2
 * stiffer by 2.5 (plus 0.3 deg of seeded noise) must be diagnosed as crease-stiffness at crease
 * 2, and the clean recording of the pattern as written as "none" (no false alarm). A pattern
 * asking the sheet engine for an effect it lacks is refused, not silently ignored.
 * Usage: test_sheet_diagnose SOURCE_DIR
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_engine.h"
#include "mf_io.h"
#include "test_util.h"

/* the sheet model's prediction at the pattern's fields, crease 2 scaled by f2, with noise */
static mf_table *recording(const mf_pattern *p, double f2, double noise_deg, unsigned seed) {
  mf_model *m = NULL;
  mf_result *r = NULL;
  mf_table *t = NULL;
  mf_model_options o;
  mf_model_options_default(&o);
  if (mf_model_create(p, &o, &m)) return NULL;
  if (f2 != 1.0) mf_model_set_param(m, "crease-stiffness:2", f2);
  const mf_field *f = mf_pattern_field(p);
  if (mf_model_solve(m, f->values, f->n_values, NULL, NULL, &r) == 0) mf_result_to_table(r, &t);
  srand(seed);
  for (int c = 0; t && c < t->n_cols; ++c) {
    if (strncmp(t->names[c], "fold", 4) != 0) continue;
    for (int i = 0; i < t->n_rows; ++i) {
      double u1 = (rand() + 1.0) / (RAND_MAX + 2.0), u2 = (rand() + 1.0) / (RAND_MAX + 2.0);
      double z = sqrt(-2 * log(u1)) * cos(2 * MF_PI * u2);                /* Box-Muller */
      t->data[i * t->n_cols + c] += noise_deg * z;
    }
  }
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  return t;
}

int main(int argc, char **argv) {
  const char *src = argc > 1 ? argv[1] : ".";
  char path[4096];
  snprintf(path, sizeof path, "%s/patterns/accordion4-sheet.xml", src);
  mf_pattern *p = NULL;
  CHECK(mf_pattern_read(path, &p) == 0, "read %s: %s", path, mf_error_last()->msg);
  if (!p) return TEST_DONE();
  mf_model_options o;
  mf_model_options_default(&o);
  mf_diagnose_options d;
  mf_diagnose_options_default(&d);
  d.baseline_param = "M";

  /* 1. crease 2 stiffer by 2.5 */
  mf_table *rec = recording(p, 2.5, 0.3, 7);
  CHECK(rec != NULL, "synthetic recording: %s", mf_error_last()->msg);
  mf_diagnosis *dg = NULL;
  int rc = rec ? mf_diagnose(p, &o, rec, &d, &dg) : -1;
  CHECK(rc == 0, "diagnose: %s", mf_error_last()->msg);
  if (dg) {
    const mf_candidate *v = dg->verdict >= 0 ? &dg->candidates[dg->verdict] : NULL;
    printf("stiff crease 2: %d candidates; baseline rms %.3f deg; verdict %s:%d = %.3f +- %.3f, rms %.3f deg, dBIC %.1f\n",
           dg->n_candidates, dg->baseline_rms, v ? v->effect : "none", v ? v->location : 0, v ? v->value[0] : 0.0,
           v ? v->sigma[0] : 0.0, v ? v->rms : 0.0, v ? v->delta_bic : 0.0);
    CHECK(dg->n_candidates == 8, "4 crease + 4 patch candidates on the sheet (got %d)", dg->n_candidates);
    CHECK(v && strcmp(v->effect, "crease-stiffness") == 0 && v->location == 2, "verdict crease-stiffness:2");
    /* the factor is recovered within 4 standard errors (noise 0.3 deg on 4 x 21 folds) */
    CHECK(v && fabs(v->value[0] - 2.5) < 4 * v->sigma[0] + 1e-3, "factor %.3f vs 2.5", v ? v->value[0] : 0.0);
    CHECK(v && v->rms < 0.45, "rms after %.3f deg, near the 0.3 deg noise", v ? v->rms : 0.0);
  }
  mf_diagnosis_destroy(&dg);
  mf_table_destroy(&rec);

  /* 2. the pattern as written: no false alarm */
  rec = recording(p, 1.0, 0.3, 11);
  rc = rec ? mf_diagnose(p, &o, rec, &d, &dg) : -1;
  CHECK(rc == 0, "diagnose (clean): %s", mf_error_last()->msg);
  if (dg) {
    printf("as written: verdict %s (baseline rms %.3f deg)\n",
           dg->verdict >= 0 ? dg->candidates[dg->verdict].effect : "none", dg->baseline_rms);
    CHECK(dg->verdict < 0, "no effect named for a recording of the pattern itself");
  }
  mf_diagnosis_destroy(&dg);
  mf_table_destroy(&rec);

  /* 3. an effect the sheet engine lacks is refused, one it has is applied */
  mf_pattern *q = NULL;
  mf_pattern_clone(p, &q);
  mf_effect e;
  memset(&e, 0, sizeof e);
  snprintf(e.name, sizeof e.name, "induced-magnetization");
  e.params[0] = 0.1;
  e.n_params = 1;
  e.line = 42;
  mf_pattern_add_effect(q, &e);
  mf_model *m = NULL;
  rc = mf_model_create(q, &o, &m);
  CHECK(rc == MF_ERR_INPUT && strstr(mf_error_last()->msg, ":42: <effect name=\"induced-magnetization\"> is not implemented"),
        "unsupported effect refused: %s", mf_error_last()->msg);
  mf_model_destroy(&m);
  mf_pattern_clear_effects(q);
  snprintf(e.name, sizeof e.name, "crease-stiffness");
  e.location = 3;
  e.params[0] = 1.7;
  mf_pattern_add_effect(q, &e);
  double v = 0;
  CHECK(mf_model_create(q, &o, &m) == 0 && mf_model_get_param(m, "crease-stiffness:3", &v) == 0 && v == 1.7,
        "<effect crease-stiffness at 3> applied: factor %g", v);
  mf_model_destroy(&m);
  mf_pattern_destroy(&q);
  mf_pattern_destroy(&p);
  return TEST_DONE();
}
