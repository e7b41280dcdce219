/* Maxwell-surface-stress method: the paper's three structures with the energy
 * method beside, the air-box study, the field solve's share and staggered iterations.
 * Usage: bench_mss [SOURCE_DIR]   (run by hand; minutes on the shared machine)
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fe/mf_fe.h"
#include "mf_engine.h"
#include "mf_io.h"

static const char *src = MF_SOURCE_DIR;

static double cpu(void) { return (double)clock() / CLOCKS_PER_SEC; }

typedef struct {
  int method;
  double self, box[2];
} run_opt;

static mf_result *run(const char *name, const run_opt *ro, const double *B, int n, double *secs, mf_fe_mss_info *info) {
  char path[4096];
  snprintf(path, sizeof path, "%s/patterns/%s", src, name);
  mf_pattern *p = NULL;
  mf_model *m = NULL;
  mf_result *r = NULL;
  if (mf_pattern_read(path, &p)) { printf("%s: %s\n", name, mf_error_last()->msg); return NULL; }
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;
  o.fe_method = ro->method;
  o.fe_air_box[0] = ro->box[0];
  o.fe_air_box[1] = ro->box[1];
  double t0 = cpu();
  int err = mf_model_create(p, &o, &m);
  if (!err && ro->method == MF_FE_MSS) err = mf_model_set_param(m, "self-field", ro->self);
  if (!err) err = mf_model_solve(m, B, n, NULL, NULL, &r);
  *secs = cpu() - t0;
  if (err) printf("  %s (method %d, self %g): %s\n", name, ro->method, ro->self, mf_error_last()->msg);
  static int iters_copy[256];                                               /* the model owns row_iters */
  if (info && ro->method == MF_FE_MSS && m && mf_fe_mss_stats(mf_model_fe(m), info) == 0) {
    for (int i = 0; i < info->n_rows && i < 256; ++i) iters_copy[i] = info->row_iters[i];
    info->row_iters = iters_copy;
  }
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
  return r;
}

static void accordion2(void) {
  double B[10];
  for (int i = 0; i < 10; ++i) B[i] = 5e-3 * i;
  run_opt oz = {MF_FE_ZEEMAN, 0, {0, 0}}, o0 = {MF_FE_MSS, 0.0, {0, 0}}, o1 = {MF_FE_MSS, 1.0, {0, 0}};
  double tz, t0, t1;
  mf_fe_mss_info i1;
  mf_result *rz = run("accordion2.xml", &oz, B, 10, &tz, NULL), *r0 = run("accordion2.xml", &o0, B, 10, &t0, NULL),
            *r1 = run("accordion2.xml", &o1, B, 10, &t1, &i1);
  printf("\n## two-segment accordion: axial reaction force (mN) vs field, both ends clamped\n\n");
  printf("| B (mT) | energy method | MSS, self-field 0 | MSS, full | fold 2 energy / MSS (deg) |\n|---|---|---|---|---|\n");
  for (int i = 0; rz && r0 && r1 && i < 10 && i < r1->n_rows; ++i)
    printf("| %.0f | %.3f | %.3f | %.3f | %.2f / %.2f |\n", B[i] * 1e3, rz->force[2 * i] * 1e3, r0->force[2 * i] * 1e3,
           r1->force[2 * i] * 1e3, rz->fold[i * 3 + 1] * 180 / MF_PI, r1->fold[i * 3 + 1] * 180 / MF_PI);
  printf("\nCPU: energy method %.2f s, MSS %.2f s (field %.2f s, %ld staggered iterations, %d field solves on %ld nodes)\n", tz,
         t1, i1.t_field, i1.staggered_iters, i1.field_solves, i1.field_nodes);
  /* air-box study: the reaction force at 45 mT */
  printf("\n## air-box study: two-segment accordion, reaction at 45 mT (MSS, full)\n\n| box (x L, x h) | F (mN) | change vs default |\n|---|---|---|\n");
  double Bs[1] = {45e-3}, Fd = NAN;
  double boxes[4][2] = {{0, 0}, {6, 28}, {8, 37}, {12, 56}};
  for (int k = 0; k < 4; ++k) {
    run_opt ob = {MF_FE_MSS, 1.0, {boxes[k][0], boxes[k][1]}};
    double t;
    mf_result *r = run("accordion2.xml", &ob, Bs, 1, &t, NULL);
    if (!r) continue;
    double F = r->force[0] * 1e3;
    if (k == 0) Fd = F;
    printf("| %s%g, %g | %.4f | %+.2f %% |\n", k == 0 ? "default " : "", k == 0 ? 4.0 : boxes[k][0],
           k == 0 ? 2.5 * 52 / 2.8 : boxes[k][1], F, 100 * (F - Fd) / fabs(Fd));
    mf_result_destroy(&r);
  }
  mf_result_destroy(&rz);
  mf_result_destroy(&r0);
  mf_result_destroy(&r1);
}

static void accordion4(void) {
  double B[11];
  for (int i = 0; i < 11; ++i) B[i] = 20e-3 * i;
  run_opt oz = {MF_FE_ZEEMAN, 0, {0, 0}}, o1 = {MF_FE_MSS, 1.0, {0, 0}};
  double tz, t1;
  mf_fe_mss_info i1;
  mf_result *rz = run("accordion4.xml", &oz, B, 11, &tz, NULL), *r1 = run("accordion4.xml", &o1, B, 11, &t1, &i1);
  printf("\n## four-segment accordion: fold angles (deg) to 200 mT, Table 3 density\n\n");
  printf("| B (mT) | energy method folds 1-4 | MSS folds 1-4 | mean |fold| energy / MSS | staggered its |\n|---|---|---|---|---|\n");
  for (int i = 0; rz && r1 && i < r1->n_rows; ++i) {
    double mz = 0, m1 = 0;
    for (int k = 0; k < 4; ++k) { mz += fabs(rz->fold[i * 4 + k]) / 4; m1 += fabs(r1->fold[i * 4 + k]) / 4; }
    printf("| %.0f | %.1f, %.1f, %.1f, %.1f | %.1f, %.1f, %.1f, %.1f | %.2f / %.2f | %d |\n", B[i] * 1e3,
           rz->fold[i * 4] * 180 / MF_PI, rz->fold[i * 4 + 1] * 180 / MF_PI, rz->fold[i * 4 + 2] * 180 / MF_PI,
           rz->fold[i * 4 + 3] * 180 / MF_PI, r1->fold[i * 4] * 180 / MF_PI, r1->fold[i * 4 + 1] * 180 / MF_PI,
           r1->fold[i * 4 + 2] * 180 / MF_PI, r1->fold[i * 4 + 3] * 180 / MF_PI, mz * 180 / MF_PI, m1 * 180 / MF_PI,
           i < i1.n_rows ? i1.row_iters[i] : -1);
  }
  printf("\nCPU: energy method %.2f s; MSS sweep %.2f s, of which field (mesh motion, magnetostatics, forces) %.2f s = %.0f %% of the "
         "coupled steps; %ld staggered iterations in %d equilibria (max %d per equilibrium); %d field solves on %ld nodes\n",
         tz, t1, i1.t_field, 100 * i1.t_field / (i1.t_field + i1.t_mech), i1.staggered_iters, i1.equilibria,
         i1.max_staggered, i1.field_solves, i1.field_nodes);
  mf_result_destroy(&rz);
  mf_result_destroy(&r1);
}

static void cantilever(void) {
  double B[9];
  for (int i = 0; i < 9; ++i) B[i] = 5e-3 * i;
  run_opt oz = {MF_FE_ZEEMAN, 0, {0, 0}}, o1 = {MF_FE_MSS, 1.0, {0, 0}};
  double tz, t1;
  mf_result *rz = run("cantilever.xml", &oz, B, 9, &tz, NULL), *r1 = run("cantilever.xml", &o1, B, 9, &t1, NULL);
  printf("\n## cantilever (tip held 5 mm across): transverse reaction force (mN) vs field\n\n| B (mT) | energy method | MSS |\n|---|---|---|\n");
  for (int i = 0; rz && r1 && i < r1->n_rows; ++i)
    printf("| %.0f | %.2f | %.2f |\n", B[i] * 1e3, rz->force[2 * i + 1] * 1e3, r1->force[2 * i + 1] * 1e3);
  printf("\nCPU: energy method %.2f s, MSS %.2f s\n", tz, t1);
  mf_result_destroy(&rz);
  mf_result_destroy(&r1);
}

int main(int argc, char **argv) {
  if (argc > 1) src = argv[1];
  const char *only = argc > 2 ? argv[2] : NULL;
  if (!only || strcmp(only, "accordion2") == 0) accordion2();
  if (!only || strcmp(only, "accordion4") == 0) accordion4();
  if (!only || strcmp(only, "cantilever") == 0) cantilever();
  return 0;
}
