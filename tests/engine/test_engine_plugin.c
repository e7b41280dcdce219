/* A fourth engine through the ops table, in this file only: the one-hinge analytic model.
 *
 * A strip clamped at its start, one crease of rotational stiffness k = f_c E I / L (the MEK's,
 * f_c the crease-stiffness factor), one rigid patch of moment m = f_p M V along its easy axis e
 * (written in the patch frame) in a uniform field B d. With theta the fold angle,
 *   Pi(theta) = 1/2 k theta^2 - B d . R(theta) m e - 1/2 (chi V / mu0) (B d . R(theta) e)^2,
 * the last term the catalog's induced-magnetization. Equilibria solve Pi'(theta) = 0 by
 * Newton from the previous field's angle (continuation along the sweep).
 *
 * What this shows: the engine is registered by one call, and simulate (mf_model_solve), fit and
 * diagnose run on it through the facade; the facade enforces the catalog's bounds for it. And
 * it is checked against an engine it did not produce: on patterns/single-hinge.xml the MEK
 * solves the same energy, so the fold angles agree to the Newton tolerance.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_engine_impl.h"
#include "mf_io.h"
#include "test_util.h"

typedef struct {
  const mf_pattern *p;
  double k0, E0, E;      /* N m/rad at E0; Pa */
  double m0, M0, M;      /* A m^2 at M0; A/m */
  double e[2], d[2];     /* easy axis (patch frame), field direction */
  double V, chi, fc, fp; /* patch volume; effect values */
  int spectra;
} hinge1;

static int h1_accepts(const mf_pattern *p, const mf_model_options *o, char *why, size_t n) {
  (void)o;
  if (!mf_pattern_sheet(p) && mf_pattern_n_patches(p) == 1 && mf_pattern_supports(p)->clamp_start &&
      !mf_pattern_supports(p)->clamp_end)
    return 1;
  snprintf(why, n, "%s: hinge1 takes a strip clamped at its start with one patch", mf_pattern_source(p));
  return 0;
}

static int h1_create(const mf_model *m, void **impl) {
  const mf_pattern *p = m->pattern;
  mf_crease *cr = NULL;
  int nc = 0;
  MF_CALL(mf_pattern_creases(p, &cr, &nc));
  hinge1 *h = calloc(1, sizeof *h);
  if (!h || nc < 1) { free(h); mf_free(cr); MF_FAIL(MF_ERR_INPUT, "hinge1: no crease"); }
  const mf_patch *q = mf_pattern_patch(p, 0);
  const mf_strip *st = mf_pattern_strip(p);
  h->p = p;
  h->k0 = cr[0].stiffness;
  h->E0 = h->E = mf_material_youngs(mf_pattern_material(p, st->material));
  h->M0 = h->M = mf_pattern_material(p, q->material)->remanence;
  h->V = q->length * q->thickness * st->width;
  h->m0 = h->M0 * h->V;
  memcpy(h->e, q->magnetization, sizeof h->e);
  memcpy(h->d, mf_pattern_field(p)->direction, sizeof h->d);
  h->fc = h->fp = 1.0;
  h->spectra = m->opt.min_eig;
  for (int i = 0; i < mf_pattern_n_effects(p); ++i) {
    const mf_effect *e = mf_pattern_effect(p, i);
    const mf_effect_info *info = mf_effect_find(e->name);
    double v = mf_effect_value(info, e->params, e->n_params, 0);
    if (info->id == MF_EFFECT_INDUCED_MAGNETIZATION) h->chi = v;
    if (info->id == MF_EFFECT_CREASE_STIFFNESS) h->fc = v;
    if (info->id == MF_EFFECT_PATCH_MAGNETIZATION) h->fp = v;
  }
  mf_free(cr);
  *impl = h;
  return 0;
}

static void h1_destroy(void **impl) {
  free(*impl);
  *impl = NULL;
}

/* Pi, Pi', Pi'' at theta and field B */
static void h1_energy(const hinge1 *h, double B, double t, double *P, double *P1, double *P2) {
  double k = h->fc * h->k0 * h->E / h->E0, m = h->fp * h->m0 * h->M / h->M0, c = 0.5 * h->chi * h->V / MF_MU0;
  double ct = cos(t), s = sin(t);
  double re[2] = {ct * h->e[0] - s * h->e[1], s * h->e[0] + ct * h->e[1]}, rp[2] = {-re[1], re[0]};
  double u = B * (h->d[0] * re[0] + h->d[1] * re[1]), u1 = B * (h->d[0] * rp[0] + h->d[1] * rp[1]);  /* u'' = -u */
  *P = 0.5 * k * t * t - m * u - c * u * u;
  *P1 = k * t - m * u1 - 2.0 * c * u * u1;
  *P2 = k + m * u - 2.0 * c * (u1 * u1 - u * u);
}

static int h1_solve(void *impl, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  hinge1 *h = impl;
  mf_result *r = NULL;
  MF_CALL(mf_result_create(n, 1, 1, 0, 1, &r));
  double t = 0.0, k = h->fc * h->k0 * h->E / h->E0;
  for (int row = 0; row < n; ++row) {
    double P, P1, P2;
    int it = 0;
    for (h1_energy(h, B[row], t, &P, &P1, &P2); fabs(P1) > 1e-13 * k && it < 100; ++it) {
      double dt = -P1 / (P2 > 0 ? P2 : k);          /* a positive curvature: downhill */
      if (fabs(dt) > 0.2) dt = copysign(0.2, dt);
      t += dt;
      h1_energy(h, B[row], t, &P, &P1, &P2);
    }
    if (it == 100) { *out = r; MF_FAIL(MF_ERR_SOLVER, "hinge1: no equilibrium at %g mT", B[row] * 1e3); }
    const mf_strip *st = mf_pattern_strip(h->p);
    const mf_patch *q = mf_pattern_patch(h->p, 0);
    double L = q->at, sc = fabs(t) < 1e-8 ? 1.0 : sin(0.5 * t) / (0.5 * t), lp = st->length - q->at;
    r->B[row] = B[row];
    r->fold[row] = t;
    r->tip[2 * row] = L * sc * cos(0.5 * t) + lp * cos(t);
    r->tip[2 * row + 1] = L * sc * sin(0.5 * t) + lp * sin(t);
    r->tip_angle[row] = t;
    r->energy[row] = P;
    r->min_eig[row] = h->spectra ? P2 / k : NAN;
    r->n_negative[row] = P2 < 0;
    r->iterations[row] = it;
    r->state[row] = t;
    r->n_rows = row + 1;
    if (progress && progress(ctx, row + 1, n)) break;
  }
  *out = r;
  return 0;
}

static int h1_n_creases(const void *impl) { (void)impl; return 1; }
static int h1_n_state(const void *impl) { (void)impl; return 1; }
static int h1_has_force(const void *impl) { (void)impl; return 0; }
static void h1_set_spectra(void *impl, int on) { ((hinge1 *)impl)->spectra = on; }

static double *h1_slot(hinge1 *h, const mf_param_ref *p) {
  if (p->base == MF_PARAM_E) return &h->E;
  if (p->base == MF_PARAM_M) return &h->M;
  if (p->base != MF_PARAM_NONE) return NULL;
  switch (p->effect.info->id) {
  case MF_EFFECT_INDUCED_MAGNETIZATION: return &h->chi;
  case MF_EFFECT_CREASE_STIFFNESS: return &h->fc;
  case MF_EFFECT_PATCH_MAGNETIZATION: return &h->fp;
  default: return NULL;
  }
}

static int h1_get(const void *impl, const mf_param_ref *p, double *v) {
  double *s = h1_slot((hinge1 *)(size_t)impl, p);
  MF_CHECK(s != NULL, MF_ERR_INPUT, "hinge1: no such parameter");
  *v = *s;
  return 0;
}

static int h1_set(void *impl, const mf_param_ref *p, double v) {
  double *s = h1_slot(impl, p);
  MF_CHECK(s != NULL, MF_ERR_INPUT, "hinge1: no such parameter");
  *s = v;
  return 0;
}

static const mf_engine_ops hinge1_ops = {
    .name = "hinge1",
    .title = "one-hinge analytic",
    .effects = MF_EFFECT_BIT(MF_EFFECT_INDUCED_MAGNETIZATION) | MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) |
               MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION),
    .always_on = MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) | MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION),
    .accepts = h1_accepts,
    .create = h1_create,
    .destroy = h1_destroy,
    .solve = h1_solve,
    .n_creases = h1_n_creases,
    .n_state = h1_n_state,
    .has_force = h1_has_force,
    .get_param = h1_get,
    .set_param = h1_set,
    .set_spectra = h1_set_spectra,
};

/* ---------------------------------------------------------------- the checks */

static double sweep[21];

static int solve_table(const mf_pattern *p, const mf_model_options *o, mf_table **t, mf_result **keep) {
  mf_model *m = NULL;
  mf_result *r = NULL;
  int rc = mf_model_create(p, o, &m);
  if (!rc) rc = mf_model_solve(m, sweep, 21, NULL, NULL, &r);
  if (!rc && t) rc = mf_result_to_table(r, t);
  if (keep) *keep = r; else mf_result_destroy(&r);
  mf_model_destroy(&m);
  return rc;
}

/* simulate: the registered engine against the MEK on the same one-hinge strip */
static void check_against_mek(const mf_pattern *p) {
  mf_model_options oh, om;
  mf_model_options_default(&oh);
  mf_model_options_default(&om);
  oh.engine_name = "hinge1";
  mf_result *rh = NULL, *rm = NULL;
  CHECK(solve_table(p, &oh, NULL, &rh) == 0, "hinge1 solve: %s", mf_error_last()->msg);
  CHECK(solve_table(p, &om, NULL, &rm) == 0, "MEK solve: %s", mf_error_last()->msg);
  double d = 0.0, dt = 0.0;
  for (int i = 0; rh && rm && i < 21 && i < rh->n_rows && i < rm->n_rows; ++i) {
    d = fmax(d, fabs(rh->fold[i] - rm->fold[i]));
    dt = fmax(dt, hypot(rh->tip[2 * i] - rm->tip[2 * i], rh->tip[2 * i + 1] - rm->tip[2 * i + 1]));
  }
  /* both solve k theta = m B cos theta to a scaled gradient of 1e-11 or better: angles agree to ~1e-10 rad */
  CHECK(rh && rm && rh->n_rows == 21 && rm->n_rows == 21 && d < 1e-9, "fold angles hinge1 vs MEK: max %.2e rad", d);
  CHECK(dt < 1e-9, "tips hinge1 vs MEK: max %.2e m", dt);
  /* the closed form of patterns/single-hinge.xml: theta = 1.44 cos theta at 10 mT */
  if (rh) CHECK(fabs(rh->fold[4] - 0.897700) < 5e-6, "10 mT: %.6f rad, the closed form 0.897700", rh->fold[4]);
  printf("hinge1 vs MEK on single-hinge.xml: fold %.2e rad, tip %.2e m (21 fields)\n", d, dt);
  mf_result_destroy(&rh);
  mf_result_destroy(&rm);
}

/* fit: E recovered from a recording the engine made */
static void check_fit(const mf_pattern *p) {
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine_name = "hinge1";
  mf_table *rec = NULL;
  mf_model *m = NULL;
  mf_fit_result *fr = NULL;
  CHECK(solve_table(p, &o, &rec, NULL) == 0, "recording: %s", mf_error_last()->msg);
  CHECK(mf_model_create(p, &o, &m) == 0 && mf_model_set_param(m, "E", 1.5e6) == 0, "model at E = 1.5 MPa");
  mf_fit_options fo;
  mf_fit_options_default(&fo);
  const char *names[1] = {"E"};
  int rc = mf_fit(m, rec, names, 1, &fo, &fr);
  CHECK(rc == 0 && fabs(fr->value[0] / 1e6 - 1.0) < 1e-6, "fit E: %.9g Pa (1e6 written)", rc ? NAN : fr->value[0]);
  CHECK(mf_model_set_param(m, "crease-stiffness:1", 0.0005) == MF_ERR_INPUT, "the facade's bounds hold for hinge1 too");
  CHECK(mf_model_set_param(m, "hinge-stiffening", 0.1) == MF_ERR_INPUT &&
            strstr(mf_error_last()->msg, "not available in the one-hinge analytic engine"),
        "an effect hinge1 lacks: %s", mf_error_last()->msg);
  mf_fit_result_destroy(&fr);
  mf_model_destroy(&m);
  mf_table_destroy(&rec);
}

/* (0, 1) from a 64-bit LCG (Knuth's MMIX constants) */
static double uniform(unsigned long *s) {
  *s = *s * 6364136223846793005UL + 1442695040888963407UL;
  return ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
}

/* diagnose: a recording with induced magnetization is explained by it */
static void check_diagnose(const mf_pattern *p) {
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine_name = "hinge1";
  mf_pattern *q = NULL;
  mf_table *rec = NULL;
  mf_diagnosis *d = NULL;
  mf_pattern_clone(p, &q);
  mf_effect e;
  memset(&e, 0, sizeof e);
  snprintf(e.name, sizeof e.name, "%s", mf_effect_get(MF_EFFECT_INDUCED_MAGNETIZATION)->name);
  e.params[0] = 0.3;
  e.n_params = 1;
  mf_pattern_add_effect(q, &e);
  CHECK(solve_table(q, &o, &rec, NULL) == 0, "recording with chi = 0.3: %s", mf_error_last()->msg);
  unsigned long seed = 7u;                              /* 0.05 deg of noise on the fold angle */
  int c = rec ? mf_table_col(rec, "fold1_deg") : -1;
  for (int i = 0; rec && i < rec->n_rows; ++i) {
    double u1 = uniform(&seed), u2 = uniform(&seed);
    rec->data[i * rec->n_cols + c] += 0.05 * sqrt(-2.0 * log(u1)) * cos(2.0 * MF_PI * u2);
  }
  mf_diagnose_options dop;
  mf_diagnose_options_default(&dop);
  int rc = mf_diagnose(p, &o, rec, &dop, &d);
  CHECK(rc == 0, "diagnose on hinge1: %s", mf_error_last()->msg);
  if (!rc) {
    const mf_candidate *w = d->verdict >= 0 ? &d->candidates[d->verdict] : NULL;
    CHECK(w && strcmp(w->effect, mf_effect_get(MF_EFFECT_INDUCED_MAGNETIZATION)->name) == 0 &&
              fabs(w->value[0] - 0.3) < 4.0 * w->sigma[0] + 0.01,
          "verdict %s = %g +- %g (0.3 written)", w ? w->effect : "none", w ? w->value[0] : NAN, w ? w->sigma[0] : NAN);
    printf("hinge1 diagnose: %d candidates, verdict %s, baseline rms %.3g -> %.3g\n", d->n_candidates,
           w ? w->effect : "none", d->rms_before, d->rms_after);
  }
  mf_diagnosis_destroy(&d);
  mf_table_destroy(&rec);
  mf_pattern_destroy(&q);
}

int main(void) {
  char path[4096];
  snprintf(path, sizeof path, "%s/patterns/single-hinge.xml", MF_SOURCE_DIR);
  for (int i = 0; i < 21; ++i) sweep[i] = 2.5e-3 * i;
  CHECK(mf_engine_register(&hinge1_ops) == 0, "register: %s", mf_error_last()->msg);
  CHECK(mf_engine_register(&hinge1_ops) == MF_ERR_USAGE, "a name registers once");
  int found = 0;
  for (int i = 0; i < mf_engine_count(); ++i) {
    const char *name;
    mf_engine_info(i, &name, NULL, NULL, NULL);
    found |= strcmp(name, "hinge1") == 0;
  }
  CHECK(found, "hinge1 is listed among %d engines", mf_engine_count());
  mf_pattern *p = NULL;
  CHECK(mf_pattern_read(path, &p) == 0, "read %s: %s", path, mf_error_last()->msg);
  if (p) {
    check_against_mek(p);
    check_fit(p);
    check_diagnose(p);
  }
  mf_pattern_destroy(&p);
  return TEST_DONE();
}
