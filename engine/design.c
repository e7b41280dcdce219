/* The public entry points of inverse design (mf_design.h): the options' defaults, the result,
 * and mf_design, which hands a strip to the strip designer (design_strip.c) and a sheet to the
 * sheet designer (design_sheet.c).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_design.h"

#include <string.h>

#include "design_internal.h"

#define RAD2DEG MF_DESIGN_RAD2DEG

void mf_design_options_default(mf_design_options *o) {
  memset(o, 0, sizeof *o);
  o->min_crease = -1.0;
  o->tol = 0.001 / RAD2DEG;
  o->accept = 0.2 / RAD2DEG;
  o->max_iter = 80;
  o->max_starts = 4;
  o->verify_sub = 8;
  o->precision = 1e-5;
  mf_model_options_default(&o->model);
}

void mf_assign_options_default(mf_assign_options *o) {
  memset(o, 0, sizeof *o);
  o->material = -1;
  o->margin = 1.0 / RAD2DEG;
  o->precision = 1e-5;
  mf_model_options_default(&o->model);
}

void mf_design_result_destroy(mf_design_result **pr) {
  if (!pr || !*pr) return;
  mf_design_result *r = *pr;
  mf_free(r->targets);
  mf_free(r->initial);
  mf_free(r->achieved);
  mf_free(r->verify);
  mf_free(r->var_name);
  mf_free(r->x0);
  mf_free(r->x);
  mf_free(r->sens);
  mf_free(r->flipped);
  mf_free(r->face);
  mf_free(r->face_changed);
  mf_free(r->active);
  mf_free(r->active_blocks);
  mf_free(r->var_patch);
  mf_free(r->var_kind);
  mf_free(r->position_fixed);
  mf_free(r->label_conflict);
  mf_free(r->relabelled);
  mf_pattern_destroy(&r->pattern);
  mf_free(r);
  *pr = NULL;
}

int mf_design(const mf_pattern *p, const mf_design_target *t, int nt, const mf_design_options *opt,
              mf_design_result **out) {
  MF_CHECK(p && out, MF_ERR_USAGE, "mf_design: NULL argument");
  *out = NULL;
  if (mf_pattern_sheet(p)) return mf_design_sheet(p, t, nt, opt, out);
  return mf_design_strip(p, t, nt, opt, out);
}
