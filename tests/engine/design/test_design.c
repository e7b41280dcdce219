/* Design optimizer: targets reached on several strips, recovery of a known layout from a
 * perturbed start, an infeasible target, IFT sensitivities vs finite differences of re-solved
 * equilibria, crease layouts from M/V assignments, the finer-MEK verification.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "build_pattern.h"
#include "mf_design.h"
#include "mf_design_io.h"
#include "mf_engine.h"
#include "mf_io.h"
#include "test_util.h"

#define DEG (MF_PI / 180.0)
#define TOL_REACH (0.2 * DEG)

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static mf_pattern *shipped(const char *name) {
  char path[1024];
  mf_pattern *p = NULL;
  snprintf(path, sizeof path, "%s/patterns/%s", MF_SOURCE_DIR, name);
  if (mf_pattern_read(path, &p) != 0) printf("cannot read %s: %s\n", path, mf_error_last()->msg);
  return p;
}

/* a 3-patch strip without gravity, different proportions from the shipped ones */
static strip_spec three_patch(void) {
  strip_spec s;
  memset(&s, 0, sizeof s);
  s.length = 60e-3; s.thickness = 0.8e-3; s.width = 8e-3;
  s.E_sub = 800e3; s.rho_sub = 1050; s.E_mae = 1.45e6; s.rho_mae = 2400; s.M = 80000;
  s.n = 3;
  double at[3] = {3e-3, 21e-3, 39e-3}, len[3] = {14e-3, 14e-3, 14e-3};
  for (int i = 0; i < 3; ++i) {
    s.at[i] = at[i]; s.len[i] = len[i]; s.thick[i] = 0.8e-3;
    s.mdir[i][0] = (i % 2) ? -1.0 : 1.0;
  }
  s.field_dir[1] = 1.0;
  return s;
}

/* every constraint of the result holds */
static int layout_ok(const mf_design_result *R, const mf_pattern *p) {
  double L = mf_pattern_strip(p)->length, prev = 0.0, tol = 1e-9 * L;
  for (int i = 0; i < R->n_patches; ++i) {
    double a = R->x[2 * i], l = R->x[2 * i + 1];
    if (a - prev < R->min_crease - tol) return 0;
    if (l < R->len_min - tol || l > R->len_max + tol) return 0;
    prev = a + l;
  }
  return prev <= L + tol;
}

/* design and check every target, the constraints and the simulate cross-check */
static void design_case(const char *what, mf_pattern *p, const mf_design_target *t, int nt, unsigned free_bits,
                        double *seconds) {
  mf_design_options o;
  mf_design_result *R = NULL;
  mf_design_options_default(&o);
  o.free = free_bits;
  double t0 = now();
  int rc = mf_design(p, t, nt, &o, &R);
  double dt = now() - t0;
  if (seconds) *seconds = dt;
  CHECK(rc == 0 && R, "%s: design failed: %s", what, mf_error_last()->msg);
  if (!R) return;
  CHECK(R->reached, "%s: not reached (max error %.4f deg; %s)", what, R->max_error / DEG, R->blocking);
  CHECK(R->max_error <= TOL_REACH, "%s: max error %.4f deg > 0.2 deg", what, R->max_error / DEG);
  CHECK(layout_ok(R, p), "%s: the design violates a layout constraint", what);
  CHECK(R->simulate_max_diff < 1e-6 * DEG, "%s: the written pattern simulates %.3g deg away from the design", what,
        R->simulate_max_diff / DEG);
  printf("%-34s %2d targets: max error %.5f deg, finer MEK diff %.4f deg, %d LM its, %d sweeps, %.3f s\n", what, nt,
         R->max_error / DEG, R->verify_max_diff / DEG, R->iterations, R->evaluations, dt);
  for (int j = 0; j < R->n_targets; ++j)
    printf("    fold%d @ %5.1f mT: target %8.3f  before %8.3f  achieved %8.3f deg\n", R->targets[j].crease,
           R->targets[j].B * 1e3, R->targets[j].angle / DEG, R->initial[j] / DEG, R->achieved[j] / DEG);
  mf_design_result_destroy(&R);
}

static void set_targets(mf_design_target *t, int n, const int *crease, const double *deg, double B_mT) {
  for (int j = 0; j < n; ++j) { t[j].crease = crease[j]; t[j].angle = deg[j] * DEG; t[j].B = B_mT * 1e-3; t[j].tol = 0; }
}

static void test_five_strips(void) {
  mf_design_target t[8];
  /* 1. the MAE-composites paper's four-segment accordion (gravity along the strip) */
  mf_pattern *p = shipped("accordion4.xml");
  { int c[4] = {1, 2, 3, 4}; double d[4] = {30, -40, 25, -30}; set_targets(t, 4, c, d, 100); }
  if (p) design_case("accordion4 @100 mT", p, t, 4, 0, NULL);
  mf_pattern_destroy(&p);
  /* 2. six-crease zigzag */
  p = shipped("zigzag6.xml");
  { int c[6] = {1, 2, 3, 4, 5, 6}; double d[6] = {20, -30, 30, -30, 30, -45}; set_targets(t, 6, c, d, 60); }
  if (p) design_case("zigzag6 @60 mT", p, t, 6, 0, NULL);
  mf_pattern_destroy(&p);
  /* 3. top and bottom patches under self-weight (gravity across the strip) */
  p = shipped("bottom-face.xml");
  { int c[2] = {1, 2}; double d[2] = {-8, -55}; set_targets(t, 2, c, d, 150); }
  if (p) design_case("bottom-face @150 mT", p, t, 2, 0, NULL);
  mf_pattern_destroy(&p);
  /* 4. single hinge: one fold of the cantilever patch */
  p = shipped("single-hinge.xml");
  { int c[1] = {1}; double d[1] = {28}; set_targets(t, 1, c, d, 5); }
  if (p) design_case("single-hinge @5 mT", p, t, 1, 0, NULL);
  mf_pattern_destroy(&p);
  /* 5. a strip built in code, never seen by the shipped files: 3 patches, no gravity */
  strip_spec s = three_patch();
  p = build_strip(&s);
  { int c[3] = {1, 2, 3}; double d[3] = {25, -35, 40}; set_targets(t, 3, c, d, 20); }
  design_case("3-patch strip @20 mT", p, t, 3, 0, NULL);
  /* 6. a schedule of two fields on the same strip: folds of another layout at 10 and 30 mT */
  t[0].crease = 2; t[0].B = 10e-3;
  t[1].crease = 2; t[1].B = 30e-3;
  t[2].crease = 3; t[2].B = 30e-3;
  strip_spec o2 = s;
  o2.at[1] += 2e-3; o2.len[1] -= 3e-3; o2.len[2] -= 4e-3; o2.at[0] += 1e-3;
  mf_pattern *other = build_strip(&o2);
  double f[3];
  mf_design_sensitivity(other, t, 3, NULL, f, NULL);
  for (int j = 0; j < 3; ++j) t[j].angle = f[j];
  design_case("3-patch strip schedule 10/30 mT", p, t, 3, 0, NULL);
  mf_pattern_destroy(&other);
  mf_pattern_destroy(&p);
}

/* targets = the folds of a known layout; start from a perturbed one */
static void test_recover(void) {
  strip_spec s = three_patch();
  mf_pattern *known = build_strip(&s);
  mf_design_target t[3];
  double fold[3];
  for (int j = 0; j < 3; ++j) { t[j].crease = j + 1; t[j].B = 25e-3; t[j].angle = 0; t[j].tol = 0; }
  int rc = mf_design_sensitivity(known, t, 3, NULL, fold, NULL);
  CHECK(rc == 0, "recover: known layout solves: %s", mf_error_last()->msg);
  for (int j = 0; j < 3; ++j) t[j].angle = fold[j];
  strip_spec q = s;
  q.at[0] += 1.5e-3; q.len[0] -= 2.0e-3; q.at[1] -= 1.0e-3; q.len[1] += 2.5e-3; q.at[2] += 2.0e-3; q.len[2] -= 3.0e-3;
  mf_pattern *pert = build_strip(&q);
  mf_design_options o;
  mf_design_result *R = NULL;
  mf_design_options_default(&o);
  rc = mf_design(pert, t, 3, &o, &R);
  CHECK(rc == 0 && R && R->reached, "recover: design from a perturbed start");
  if (R) {
    double dx = 0.0, dx0 = 0.0;
    for (int i = 0; i < 3; ++i) {
      dx = fmax(dx, fmax(fabs(R->x[2 * i] - s.at[i]), fabs(R->x[2 * i + 1] - s.len[i])));
      dx0 = fmax(dx0, fmax(fabs(R->x0[2 * i] - s.at[i]), fabs(R->x0[2 * i + 1] - s.len[i])));
    }
    CHECK(R->max_error <= TOL_REACH, "recover: max error %.4f deg", R->max_error / DEG);
    printf("recover known layout: targets %.3f %.3f %.3f deg; perturbed start %.3f %.3f %.3f; achieved %.4f %.4f %.4f; "
           "max error %.5f deg; layout distance %.3f mm (start %.3f mm; the problem has 6 unknowns for 3 targets)\n",
           t[0].angle / DEG, t[1].angle / DEG, t[2].angle / DEG, R->initial[0] / DEG, R->initial[1] / DEG,
           R->initial[2] / DEG, R->achieved[0] / DEG, R->achieved[1] / DEG, R->achieved[2] / DEG, R->max_error / DEG,
           dx * 1e3, dx0 * 1e3);
  }
  mf_design_result_destroy(&R);
  mf_pattern_destroy(&known);
  mf_pattern_destroy(&pert);
}

/* 120 deg at 10 mT from one 10-30 mm patch cannot be reached: reported, closest returned */
static void test_infeasible(void) {
  mf_pattern *p = shipped("single-hinge.xml");
  if (!p) { CHECK(0, "single-hinge.xml"); return; }
  mf_design_target t = {1, 10e-3, 120 * DEG, 0};
  mf_design_options o;
  mf_design_result *R = NULL;
  mf_design_options_default(&o);
  int rc = mf_design(p, &t, 1, &o, &R);
  CHECK(rc == 0 && R, "infeasible: returns the closest design: %s", mf_error_last()->msg);
  if (R) {
    CHECK(!R->reached, "infeasible: flagged as not reached");
    CHECK(strstr(R->blocking, "free end") != NULL, "infeasible: blocking constraint named (got \"%s\")", R->blocking);
    CHECK(R->achieved[0] > R->initial[0], "infeasible: the closest design improves on the input (%.2f > %.2f deg)",
          R->achieved[0] / DEG, R->initial[0] / DEG);
    CHECK(layout_ok(R, p), "infeasible: constraints hold");
    printf("infeasible: target 120 deg at 10 mT, achieved %.3f deg (input %.3f); %s\n", R->achieved[0] / DEG,
           R->initial[0] / DEG, R->blocking);
  }
  mf_design_result_destroy(&R);
  /* a fold of the wrong sense with fixed polarities: the polarity is named as the cause (no layout
   * constraint blamed); the crease is labelled valley, so its label is freed here */
  mf_design_target w = {1, 10e-3, -40 * DEG, 0};
  o.free = MF_DESIGN_FREE_LABELS;
  rc = mf_design(p, &w, 1, &o, &R);
  CHECK(rc == 0 && R && !R->reached && strstr(R->blocking, "the wrong sign for the current polarity") &&
            strstr(R->blocking, "try --free polarity") && !strstr(R->blocking, "blocked by"),
        "wrong sense, polarity fixed: not reached, the polarity named (\"%s\")", R ? R->blocking : "");
  if (R) printf("wrong sense: achieved %.3f deg; %s\n", R->achieved[0] / DEG, R->blocking);
  mf_design_result_destroy(&R);
  o.free = MF_DESIGN_FREE_POLARITY | MF_DESIGN_FREE_LABELS;
  rc = mf_design(p, &w, 1, &o, &R);
  CHECK(rc == 0 && R && R->reached && R->flipped[0], "wrong sense, --free polarity: reached by flipping the patch");
  if (R) {
    const mf_crease_label *l = mf_pattern_find_crease_label(R->pattern, 1);
    CHECK(R->n_relabelled == 1 && strcmp(R->relabelled[0], "crease 1: valley -> mountain") == 0 && l &&
              l->assignment == MF_ASSIGN_MOUNTAIN && fabs(l->target_field - 10e-3) < 1e-15,
          "--free labels: crease 1 relabelled and listed (%d: %s)", R->n_relabelled, R->n_relabelled ? R->relabelled[0] : "");
  }
  mf_design_result_destroy(&R);
  /* labels kept (the default): the mountain target on the valley crease is not designed for */
  o.free = MF_DESIGN_FREE_POLARITY;
  rc = mf_design(p, &w, 1, &o, &R);
  CHECK(rc == 0 && R && !R->reached && R->n_label_conflicts == 1 && R->label_conflict[0] == 1 && !R->flipped[0] &&
            R->n_relabelled == 0, "labels kept: the target against the label is not designed for, no flip, no relabel");
  if (R) {
    const mf_crease_label *l = mf_pattern_find_crease_label(R->pattern, 1);
    CHECK(l && l->assignment == MF_ASSIGN_VALLEY && isnan(l->target), "labels kept: crease 1 stays valley without the target");
  }
  mf_design_result_destroy(&R);
  mf_pattern_destroy(&p);
}

/* positions rounded to the fabrication precision, the figures those of the rounded design; a soft
 * target is met anywhere in its band */
static void test_precision_soft(void) {
  mf_pattern *p = shipped("accordion4.xml");
  if (!p) { CHECK(0, "accordion4.xml"); return; }
  mf_design_target t[4];
  { int c[4] = {1, 2, 3, 4}; double d[4] = {30, -40, 25, -30}; set_targets(t, 4, c, d, 100); }
  for (int k = 0; k < 3; ++k) {
    double prec = k == 0 ? 1e-5 : k == 1 ? 1e-4 : 0.0;
    mf_design_options o;
    mf_design_result *R = NULL;
    mf_design_options_default(&o);
    CHECK(k > 0 || o.precision == 1e-5, "default precision 0.01 mm (%g)", o.precision);
    o.precision = prec;
    int rc = mf_design(p, t, 4, &o, &R);
    CHECK(rc == 0 && R && R->reached, "precision %g mm: reached", prec * 1e3);
    if (!R) continue;
    int on_grid = 1;
    for (int v = 0; v < R->n_vars && prec > 0; ++v) {
      double n = R->x[v] / prec;
      on_grid &= fabs(n - nearbyint(n)) < 1e-9 && R->x[v] == mf_pattern_patch(R->pattern, v / 2)->at * (v % 2 == 0) +
                                                              mf_pattern_patch(R->pattern, v / 2)->length * (v % 2 == 1);
    }
    CHECK(on_grid, "precision %g mm: every start and length on the grid, as written", prec * 1e3);
    double fold[4];
    rc = mf_design_sensitivity(R->pattern, R->targets, 4, NULL, fold, NULL);
    double d = 0.0;
    for (int j = 0; j < 4; ++j) d = fmax(d, fabs(fold[j] - R->achieved[j]));
    CHECK(rc == 0 && d < 1e-9, "precision %g mm: the achieved folds are the written design's (%.2g deg)", prec * 1e3, d / DEG);
    CHECK(prec > 0 ? R->precision == prec : R->precision == 0 && R->max_error == R->max_error_unrounded,
          "precision %g mm reported", prec * 1e3);
    printf("precision %g mm: largest error %.5f deg (%.5f deg before rounding)\n", prec * 1e3, R->max_error / DEG,
           R->max_error_unrounded / DEG);
    mf_design_result_destroy(&R);
  }
  /* a soft target: fold2 anywhere in -40 +- 5 deg (the input folds -33.42: outside); inside the band it
   * still pulls gently towards -40, so with freedom to spare the design ends near it */
  {
    mf_design_target s[2];
    { int c[2] = {1, 2}; double d[2] = {30, -40}; set_targets(s, 2, c, d, 100); }
    s[1].tol = 5 * DEG;
    mf_design_options o;
    mf_design_result *R = NULL;
    mf_design_options_default(&o);
    int rc = mf_design(p, s, 2, &o, &R);
    CHECK(rc == 0 && R && R->reached, "soft target: reached");
    if (R) {
      CHECK(fabs(R->achieved[1] + 40 * DEG) <= 5.2 * DEG && fabs(R->achieved[0] - 30 * DEG) <= 0.2 * DEG,
            "soft target: fold2 %.3f in -40 +- 5, fold1 %.3f at 30", R->achieved[1] / DEG, R->achieved[0] / DEG);
      printf("soft target fold2 = -40 +- 5 deg: achieved %.3f (fold1 %.3f)\n", R->achieved[1] / DEG, R->achieved[0] / DEG);
    }
    mf_design_result_destroy(&R);
  }
  mf_pattern_destroy(&p);
}

/* free polarity: all patches start with the same polarity, targets alternate */
static void test_free_polarity(void) {
  strip_spec s = three_patch();
  for (int i = 0; i < 3; ++i) s.mdir[i][0] = 1.0;
  mf_pattern *p = build_strip(&s);
  mf_design_target t[3];
  { int c[3] = {1, 2, 3}; double d[3] = {25, -35, 40}; set_targets(t, 3, c, d, 20); }
  design_case("3-patch, polarities free", p, t, 3, MF_DESIGN_FREE_POLARITY, NULL);
  mf_pattern_destroy(&p);
  /* faces free under gravity across the strip */
  p = shipped("bottom-face.xml");
  { int c[2] = {1, 2}; double d[2] = {-10, -50}; set_targets(t, 2, c, d, 150); }
  if (p) design_case("bottom-face, polarity+face free", p, t, 2, MF_DESIGN_FREE_POLARITY | MF_DESIGN_FREE_FACE, NULL);
  mf_pattern_destroy(&p);
}

/* IFT sensitivities against central differences of re-solved equilibria */
static void gradient_check(const char *what, mf_pattern *p, const mf_design_target *t, int nt) {
  int np = mf_pattern_n_patches(p), nv = 2 * np;
  double *J = calloc((size_t)(nt * nv), sizeof *J), *fp = calloc((size_t)nt, sizeof *fp), *fm = calloc((size_t)nt, sizeof *fm);
  double f0[16];
  int rc = mf_design_sensitivity(p, t, nt, NULL, f0, J);
  CHECK(rc == 0, "%s: sensitivity: %s", what, mf_error_last()->msg);
  double worst = 0.0, scale = 0.0, h = 1e-6 * mf_pattern_strip(p)->length;
  for (int k = 0; k < nt * nv; ++k) scale = fmax(scale, fabs(J[k]));
  for (int v = 0; v < nv && rc == 0; ++v) {
    mf_pattern *q = NULL;
    for (int sg = -1; sg <= 1; sg += 2) {
      mf_pattern_clone(p, &q);
      mf_patch pa = *mf_pattern_patch(p, v / 2);
      if (v % 2 == 0) pa.at += sg * h; else pa.length += sg * h;
      mf_pattern_set_patch(q, v / 2, &pa);
      rc |= mf_design_sensitivity(q, t, nt, NULL, sg > 0 ? fp : fm, NULL);
      mf_pattern_destroy(&q);
    }
    for (int j = 0; j < nt; ++j) {
      double fd = (fp[j] - fm[j]) / (2 * h);
      worst = fmax(worst, fabs(fd - J[j * nv + v]));
    }
  }
  double rel = worst / scale;
  CHECK(rc == 0 && rel < 1e-4, "%s: IFT vs central FD of re-solved equilibria: max rel. diff %.2e (tol 1e-4)", what, rel);
  printf("gradient check %-28s %2d x %2d entries: max |IFT - FD| = %.3e deg/mm, largest entry %.3f deg/mm, rel %.2e "
         "(tol 1e-4)\n", what, nt, nv, worst / DEG * 1e-3, scale / DEG * 1e-3, rel);
  free(J);
  free(fp);
  free(fm);
}

static void test_gradients(void) {
  mf_design_target t[8];
  mf_pattern *p = shipped("accordion4.xml");
  { int c[4] = {1, 2, 3, 4}; double d[4] = {0, 0, 0, 0}; set_targets(t, 4, c, d, 100); }
  t[0].B = 40e-3;
  if (p) gradient_check("accordion4 (gravity)", p, t, 4);
  mf_pattern_destroy(&p);
  p = shipped("zigzag6.xml");
  { int c[6] = {1, 2, 3, 4, 5, 6}; double d[6] = {0}; set_targets(t, 6, c, d, 60); }
  if (p) gradient_check("zigzag6", p, t, 6);
  /* with effects: hinge stiffening, induced magnetization, a softer crease, a weaker patch */
  mf_effect e;
  memset(&e, 0, sizeof e);
  strcpy(e.name, "hinge-stiffening"); e.params[0] = 0.8; e.n_params = 1; mf_pattern_add_effect(p, &e);
  strcpy(e.name, "induced-magnetization"); e.params[0] = 0.3; mf_pattern_add_effect(p, &e);
  strcpy(e.name, "crease-stiffness"); e.location = 3; e.params[0] = 0.7; mf_pattern_add_effect(p, &e);
  strcpy(e.name, "patch-magnetization"); e.location = 2; e.params[0] = 1.2; mf_pattern_add_effect(p, &e);
  if (p) gradient_check("zigzag6 + 4 effects", p, t, 6);
  mf_pattern_destroy(&p);
  p = shipped("bottom-face.xml");
  { int c[2] = {1, 2}; double d[2] = {0}; set_targets(t, 2, c, d, 150); }
  if (p) gradient_check("bottom-face (gravity across)", p, t, 2);
  mf_pattern_destroy(&p);
  /* both ends clamped (a closed chain): the constrained implicit-function theorem, the KKT
   * system [K J^T; J 0] with the end multipliers (engine/mek_solve.c) */
  p = shipped("accordion2.xml");
  { int c[3] = {1, 2, 3}; double d[3] = {0}; set_targets(t, 3, c, d, 40); }
  t[2].B = 20e-3;
  if (p) gradient_check("accordion2 (both ends clamped)", p, t, 3);
  mf_pattern_destroy(&p);
}

/* design on a strip clamped at both ends: targets made by a known layout of accordion2,
 * reached from the shipped one */
static void test_closed_chain(void) {
  mf_pattern *known = shipped("accordion2.xml"), *start = shipped("accordion2.xml");
  if (!known || !start) return;
  for (int i = 0; i < 2; ++i) {
    mf_patch pa = *mf_pattern_patch(known, i);
    pa.at += (i ? -1.5e-3 : 1.0e-3);
    pa.length += (i ? 3.0e-3 : -2.0e-3);
    mf_pattern_set_patch(known, i, &pa);
  }
  mf_design_target t[2] = {{1, 40e-3, 0.0, 0}, {2, 40e-3, 0.0, 0}};
  double fold[2];
  int rc = mf_design_sensitivity(known, t, 2, NULL, fold, NULL);
  CHECK(rc == 0, "closed chain: the known layout solves: %s", mf_error_last()->msg);
  for (int j = 0; j < 2; ++j) t[j].angle = fold[j];
  design_case("accordion2 (both ends clamped)", start, t, 2, 0, NULL);
  mf_pattern_destroy(&known);
  mf_pattern_destroy(&start);
}

/* the finer MEK: no distributed load on a crease -> the same arcs; gravity -> a small difference */
static void test_verify_fine(void) {
  strip_spec s = three_patch();
  mf_pattern *p = build_strip(&s);
  mf_design_target t[3];
  double a[3], b[3];
  { int c[3] = {1, 2, 3}; double d[3] = {0}; set_targets(t, 3, c, d, 20); }
  mf_design_sensitivity(p, t, 3, NULL, a, NULL);
  int rc = mf_design_verify_fine(p, t, 3, NULL, 8, b);
  double d = 0.0;
  for (int j = 0; j < 3; ++j) d = fmax(d, fabs(a[j] - b[j]));
  CHECK(rc == 0 && d < 1e-4 * DEG, "finer MEK without gravity: same folds (diff %.3g deg, tol 1e-4 deg)", d / DEG);
  mf_pattern_destroy(&p);
  p = shipped("accordion4.xml");
  { int c[4] = {1, 2, 3, 4}; double dd[4] = {0}; set_targets(t, 4 > 3 ? 3 : 3, c, dd, 100); }
  mf_design_target t4[4];
  { int c[4] = {1, 2, 3, 4}; double dd[4] = {0}; set_targets(t4, 4, c, dd, 100); }
  double a4[4], b4[4], b16[4];
  mf_design_sensitivity(p, t4, 4, NULL, a4, NULL);
  rc = mf_design_verify_fine(p, t4, 4, NULL, 8, b4);
  rc |= mf_design_verify_fine(p, t4, 4, NULL, 16, b16);
  double d8 = 0.0, d16 = 0.0;
  for (int j = 0; j < 4; ++j) { d8 = fmax(d8, fabs(a4[j] - b4[j])); d16 = fmax(d16, fabs(b16[j] - b4[j])); }
  CHECK(rc == 0 && d8 < 0.5 * DEG && d16 < d8, "finer MEK on accordion4: diff %.4f deg (8 sub-links), 8 vs 16: %.4f deg",
        d8 / DEG, d16 / DEG);
  printf("finer MEK: 3-patch no gravity diff %.2e deg; accordion4 @100 mT: MEK vs 8 sub-links %.4f deg, 8 vs 16 %.4f deg\n",
         d / DEG, d8 / DEG, d16 / DEG);
  mf_pattern_destroy(&p);
}

static const char layout_xml[] =
    "<?xml version=\"1.0\"?>\n"
    "<pattern version=\"1\" name=\"layout\" units=\"mm\">\n"
    "  <material id=\"pdms\" model=\"neo-hookean\" E=\"1200000\" nu=\"0.49\" density=\"1040\"/>\n"
    "  <material id=\"mae\" model=\"neo-hookean\" E=\"1450000\" nu=\"0.49\" density=\"2354\" remanence=\"60000\"/>\n"
    "  <strip length=\"80\" thickness=\"1.0\" width=\"10\" material=\"pdms\">\n"
    "    <clamp at=\"start\"/>\n"
    "    <crease index=\"1\" at=\"0\" width=\"3\" assignment=\"valley\"/>\n"
    "    <crease index=\"2\" at=\"15\" width=\"4\" assignment=\"mountain\"/>\n"
    "    <crease index=\"3\" at=\"31\" width=\"4\" assignment=\"valley\"/>\n"
    "    <crease index=\"4\" at=\"47\" width=\"4\" assignment=\"mountain\" target=\"-20\"/>\n"
    "  </strip>\n"
    "  <field direction=\"0 1\" sweep=\"0 60 5\"/>\n"
    "</pattern>\n";

static void test_from_assignment(void) {
  mf_pattern *p = NULL, *q = NULL;
  mf_layout_crease *lay = NULL;
  int n = 0;
  int rc = mf_pattern_read_layout_memory(layout_xml, strlen(layout_xml), "layout.xml", &p, &lay, &n);
  CHECK(rc == 0 && n == 4, "layout read: %s", mf_error_last()->msg);
  if (rc) return;
  CHECK(fabs(lay[2].at - 31e-3) < 1e-12 && fabs(lay[2].width - 4e-3) < 1e-12 && lay[2].assignment == MF_ASSIGN_VALLEY,
        "layout crease 3 in SI");
  mf_design_crease c[4];
  for (int k = 0; k < n; ++k) {
    c[k].index = lay[k].index; c[k].at = lay[k].at; c[k].width = lay[k].width;
    c[k].assignment = lay[k].assignment; c[k].target = lay[k].target;
  }
  mf_assign_options ao;
  mf_assign_options_default(&ao);
  ao.B = 40e-3;
  double fold[4];
  int match = 0;
  rc = mf_design_from_assignment(p, c, n, &ao, &q, fold, &match);
  CHECK(rc == 0 && q && mf_pattern_n_patches(q) == 4, "from assignment: 4 patches proposed");
  CHECK(match, "from assignment: V M V M realised (folds %.2f %.2f %.2f %.2f deg)", fold[0] / DEG, fold[1] / DEG,
        fold[2] / DEG, fold[3] / DEG);
  if (q) {
    printf("from assignment V M V M at 40 mT: folds %.2f %.2f %.2f %.2f deg, polarities", fold[0] / DEG, fold[1] / DEG,
           fold[2] / DEG, fold[3] / DEG);
    for (int i = 0; i < 4; ++i) printf(" %+g", mf_pattern_patch(q, i)->magnetization[0]);
    printf("\n");
    /* then the target of crease 4 while keeping the senses */
    mf_design_target t[4];
    for (int k = 0; k < 4; ++k) { t[k].crease = k + 1; t[k].B = 40e-3; t[k].angle = k == 3 ? -20 * DEG : fold[k]; t[k].tol = 0; }
    design_case("layout V M V M, fold4 = -20 deg", q, t, 4, 0, NULL);
  }
  mf_pattern_destroy(&q);
  mf_pattern_destroy(&p);
  mf_free(lay);
  /* bad layouts: positioned creases out of order, on a patched strip */
  const char *bad = strstr(layout_xml, "at=\"31\"");
  char buf[2048];
  snprintf(buf, sizeof buf, "%.*s%s%s", (int)(bad - layout_xml), layout_xml, "at=\"10\"", bad + 7);
  rc = mf_pattern_read_layout_memory(buf, strlen(buf), "bad.xml", &p, &lay, &n);
  CHECK(rc == MF_ERR_INPUT && strstr(mf_error_last()->msg, "bad.xml:9: <crease> index=\"3\" at=10 mm starts before crease 2 ends"),
        "overlapping layout refused: %s", mf_error_last()->msg);
  mf_pattern_destroy(&p);
  mf_free(lay);
}

static void test_bad_input(void) {
  mf_pattern *p = shipped("accordion2.xml");
  mf_design_target t = {1, 20e-3, 10 * DEG, 0};
  mf_design_result *R = NULL;
  if (p) {                                                   /* clamped at the end only */
    mf_supports sup = *mf_pattern_supports(p);
    sup.clamp_start = 0;
    mf_pattern_set_supports(p, &sup);
  }
  int rc = p ? mf_design(p, &t, 1, NULL, &R) : -99;
  CHECK(rc == MF_ERR_INPUT && strstr(mf_error_last()->msg, "clamped at its start"), "no start clamp refused: %s",
        mf_error_last()->msg);
  mf_pattern_destroy(&p);
  p = shipped("zigzag6.xml");
  t.crease = 9;
  rc = p ? mf_design(p, &t, 1, NULL, &R) : -99;
  CHECK(rc == MF_ERR_INPUT && strstr(mf_error_last()->msg, "target fold9: the strip has 6 creases"), "fold9 refused: %s",
        mf_error_last()->msg);
  mf_design_options o;
  mf_design_options_default(&o);
  o.min_crease = 12e-3;
  t.crease = 1;
  rc = p ? mf_design(p, &t, 1, &o, &R) : -99;
  mf_design_result_destroy(&R);
  CHECK(rc == MF_ERR_INPUT && strstr(mf_error_last()->msg, "need"), "layout that cannot fit refused: %s", mf_error_last()->msg);
  mf_pattern_destroy(&p);
  /* allocation failures: clean error, nothing leaked */
  strip_spec s = three_patch();
  p = build_strip(&s);
  mf_design_target tt[2] = {{1, 20e-3, 25 * DEG, 0}, {3, 20e-3, 40 * DEG, 0}};
  long live0 = mf_alloc_live();
  int ok = 1, n_inj = 0;
  for (long k = 1; k < 4000; k += 37) {
    mf_design_options_default(&o);
    o.verify_sub = 2;
    mf_alloc_fail_after(k);
    rc = mf_design(p, tt, 2, &o, &R);
    mf_alloc_fail_after(0);
    if (rc == 0) { mf_design_result_destroy(&R); break; }
    n_inj++;
    if (rc != MF_ERR_MEMORY || R != NULL) ok = 0;
  }
  CHECK(ok && n_inj > 10, "allocation failures give MF_ERR_MEMORY (%d injections)", n_inj);
  CHECK(mf_alloc_live() == live0, "no leak after allocation failures (%ld live blocks, %ld before)", mf_alloc_live(), live0);
  mf_pattern_destroy(&p);
}

int main(void) {
  test_five_strips();
  test_recover();
  test_infeasible();
  test_free_polarity();
  test_precision_soft();
  test_gradients();
  test_closed_chain();
  test_verify_fine();
  test_from_assignment();
  test_bad_input();
  return TEST_DONE();
}
