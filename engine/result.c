/* Results of a sweep, as arrays and as a table in the recording format (docs/recording-format.md).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_engine.h"

#include <math.h>
#include <stdio.h>

void mf_result_destroy(mf_result **pr) {
  if (!pr || !*pr) return;
  mf_result *r = *pr;
  mf_free(r->B);
  mf_free(r->fold);
  mf_free(r->tip);
  mf_free(r->tip_angle);
  mf_free(r->force);
  mf_free(r->disp);
  mf_free(r->energy);
  mf_free(r->min_eig);
  mf_free(r->n_negative);
  mf_free(r->iterations);
  mf_free(r->state);
  mf_free(r->multiplier);
  mf_free(r->event);
  mf_free(r);
  *pr = NULL;
}

int mf_result_create(int n, int n_creases, int n_state, int has_force, int force_component, mf_result **out) {
  int err = 0;
  mf_result *r = NULL;
  MF_CHECK(out && n >= 0 && n_creases >= 0 && n_state >= 0, MF_ERR_USAGE, "mf_result_create: bad sizes");
  MF_MALLOC_GOTO(r, 1, mf_result);
  r->n_requested = n;
  r->n_creases = n_creases;
  r->n_state = n_state;
  r->has_force = has_force;
  r->force_component = force_component;
  r->lost_stability_row = -1;
  MF_MALLOC_GOTO(r->B, n, double);
  MF_MALLOC_GOTO(r->fold, (size_t)n * (size_t)(n_creases > 0 ? n_creases : 1), double);
  MF_MALLOC_GOTO(r->tip, 2 * n, double);
  MF_MALLOC_GOTO(r->tip_angle, n, double);
  MF_MALLOC_GOTO(r->force, 2 * n, double);
  MF_MALLOC_GOTO(r->disp, 2 * n, double);
  MF_MALLOC_GOTO(r->energy, n, double);
  MF_MALLOC_GOTO(r->min_eig, n, double);
  MF_MALLOC_GOTO(r->n_negative, n, int);
  MF_MALLOC_GOTO(r->iterations, n, int);
  MF_MALLOC_GOTO(r->state, (size_t)n * (size_t)n_state, double);
  MF_MALLOC_GOTO(r->multiplier, 2 * n, double);
  MF_MALLOC_GOTO(r->event, n, int);
  *out = r;
  return 0;
done:
  mf_result_destroy(&r);
  return err;
}

#define RAD2DEG (180.0 / MF_PI)

typedef char colname[MF_COLNAME_MAX];

int mf_result_to_table(const mf_result *r, mf_table **out) {
  int err = 0, nc = r->n_creases, ncol = 0;
  colname *names = NULL;
  const char **ptrs = NULL;
  double *row = NULL;
  mf_table *t = NULL;
  int ncols_max = nc + 8;
  MF_MALLOC_GOTO(names, ncols_max, colname);
  MF_MALLOC_GOTO(ptrs, ncols_max, const char *);
  MF_MALLOC_GOTO(row, ncols_max, double);
  snprintf(names[ncol++], MF_COLNAME_MAX, "B_mT");
  for (int k = 0; k < nc; ++k) snprintf(names[ncol++], MF_COLNAME_MAX, "fold%d_deg", k + 1);
  snprintf(names[ncol++], MF_COLNAME_MAX, "tip_x_mm");
  snprintf(names[ncol++], MF_COLNAME_MAX, "tip_y_mm");
  snprintf(names[ncol++], MF_COLNAME_MAX, "tip_angle_deg");
  if (r->has_force) {
    snprintf(names[ncol++], MF_COLNAME_MAX, "disp_mm");
    snprintf(names[ncol++], MF_COLNAME_MAX, "force_mN");
  }
  for (int j = 0; j < ncol; ++j) ptrs[j] = names[j];
  MF_CALL_GOTO(mf_table_create(ncol, ptrs, &t));
  for (int i = 0; i < r->n_rows; ++i) {
    int j = 0;
    row[j++] = r->B[i] * 1e3;
    for (int k = 0; k < nc; ++k) row[j++] = r->fold[i * nc + k] * RAD2DEG;
    row[j++] = r->tip[2 * i] * 1e3;
    row[j++] = r->tip[2 * i + 1] * 1e3;
    row[j++] = r->tip_angle[i] * RAD2DEG;
    if (r->has_force) {
      row[j++] = r->disp[2 * i + r->force_component] * 1e3;
      row[j++] = r->force[2 * i + r->force_component] * 1e3;
    }
    MF_CALL_GOTO(mf_table_add_row(t, row, 0));
  }
  *out = t;
  t = NULL;
done:
  mf_table_destroy(&t);
  mf_free(names);
  mf_free(ptrs);
  mf_free(row);
  return err;
}
