/* The effect catalog (docs/physics.md) in the FE engine: the effects with a clean continuum meaning.
 *   gravity                g and its direction angle: the body force rho g (cos a, sin a)
 *                          replaces the pattern's <gravity> vector (as the MEK's effect)
 *   crease-stiffness:k     factor on the moduli (C10, C01, G, K: nu kept) of the bare substrate
 *                          elements of crease k (centroid between its two patches)
 *   patch-magnetization:i  factor on the remanence of patch i (energy method)
 *   self-field             the Maxwell-stress method's own (fe_mss.c, --method mss)
 * The others (induced magnetization, hinge stiffening, particle rotation, field gradient, patch
 * interaction) are not in the FE's ops (mf_fe_ops.effects): the facade refuses them.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int fe_effects_create(mf_fe *fe) {
  int err = 0, nc = 0;
  mf_crease *cr = NULL;
  const mf_pattern *p = fe->pattern;
  MF_CALL_GOTO(mf_pattern_creases(p, &cr, &nc));
  fe->n_cfac = nc;
  MF_MALLOC_GOTO(fe->crease_factor, nc > 0 ? nc : 1, double);
  MF_MALLOC_GOTO(fe->mat_mfac, fe->n_mat, double);
  MF_MALLOC_GOTO(fe->ecrease, fe->n_elem, int);
  for (int k = 0; k < nc; ++k) fe->crease_factor[k] = 1.0;
  for (int i = 0; i < fe->n_mat; ++i) fe->mat_mfac[i] = 1.0;
  for (int e = 0; e < fe->n_elem; ++e) {
    fe->ecrease[e] = -1;
    if (fe->emat[e] != 0 || fe->eseg[e] >= 0) continue;               /* patches and the substrate under them */
    const int *n = fe->en + 6 * e;
    double xc = (fe->X[2 * n[0]] + fe->X[2 * n[1]] + fe->X[2 * n[2]]) / 3.0;
    for (int k = 0; k < nc; ++k)
      if (xc > cr[k].x0 && xc < cr[k].x1) fe->ecrease[e] = k;
  }
  for (int i = 0; i < mf_pattern_n_effects(p); ++i) {
    const mf_effect *ef = mf_pattern_effect(p, i);
    const mf_effect_info *info = mf_effect_find(ef->name);
    MF_CHECK_GOTO(info != NULL, MF_ERR_INPUT, "%s:%d: unknown effect \"%s\"", mf_pattern_source(p), ef->line, ef->name);
    double v0 = mf_effect_value(info, ef->params, ef->n_params, 0);
    switch (info->id) {
    case MF_EFFECT_GRAVITY:
      fe->fx_gravity = 1;
      fe->g = fe->g0 = v0;
      fe->g_angle = mf_effect_value(info, ef->params, ef->n_params, 1) * MF_PI / 180.0;
      break;
    case MF_EFFECT_CREASE_STIFFNESS:
      if (ef->location >= 1 && ef->location <= nc) fe->crease_factor[ef->location - 1] = v0;
      break;
    case MF_EFFECT_PATCH_MAGNETIZATION:
      if (ef->location >= 1 && ef->location < fe->n_mat) fe->mat_mfac[ef->location] = v0;
      break;
    default: break;          /* self-field: fe_mss.c; the rest is not in the FE's ops (the facade refuses it) */
    }
  }
done:
  mf_free(cr);
  return err;
}

void fe_effects_destroy(mf_fe *fe) {
  mf_free(fe->crease_factor);
  mf_free(fe->mat_mfac);
  mf_free(fe->ecrease);
  fe->crease_factor = fe->mat_mfac = NULL;
  fe->ecrease = NULL;
}

const fe_material *fe_element_material(const mf_fe *fe, int e, fe_material *tmp) {
  const fe_material *m = &fe->mat[fe->emat[e]];
  double f = fe->ecrease && fe->ecrease[e] >= 0 ? fe->crease_factor[fe->ecrease[e]] : 1.0;
  double s = fe->mat_mfac ? fe->mat_mfac[fe->emat[e]] : 1.0;
  if (f == 1.0 && s == 1.0) return m;
  *tmp = *m;
  tmp->C10 *= f; tmp->C01 *= f; tmp->G *= f; tmp->K *= f;                  /* nu kept */
  tmp->M[0] *= s; tmp->M[1] *= s;
  return tmp;
}

void fe_gravity_vector(const mf_fe *fe, double gv[2]) {
  if (fe->fx_gravity) {
    gv[0] = fe->load * fe->g * cos(fe->g_angle);
    gv[1] = fe->load * fe->g * sin(fe->g_angle);
  } else {
    double s = fe->g0 > 0 ? fe->g / fe->g0 : 0.0;
    gv[0] = fe->load * fe->gravity[0] * s;
    gv[1] = fe->load * fe->gravity[1] * s;
  }
}

/* the storage of an effect parameter (resolved and checked by the facade) and the factor from
 * the catalog's unit to it; NULL for self-field (fe_mss.c) */
static double *effect_slot(mf_fe *fe, const mf_effect_ref *r, double *scale) {
  *scale = 1.0;
  switch (r->info->id) {
  case MF_EFFECT_GRAVITY:
    if (r->param == 1) { *scale = MF_PI / 180.0; return &fe->g_angle; }   /* the angle in degrees */
    return &fe->g;
  case MF_EFFECT_CREASE_STIFFNESS: return &fe->crease_factor[r->location - 1];
  case MF_EFFECT_PATCH_MAGNETIZATION: return &fe->mat_mfac[r->location];
  default: return NULL;
  }
}

int fe_effects_param(mf_fe *fe, const mf_effect_ref *r, double *get, const double *set) {
  if (r->info->id == MF_EFFECT_SELF_FIELD) return fe_mss_param(fe, get, set);
  double scale;
  double *slot = effect_slot(fe, r, &scale);
  MF_CHECK(slot != NULL, MF_ERR_INTERNAL, "parameter of %s: not an FE effect", r->info->name);
  if (get) *get = *slot / scale;
  if (set) *slot = *set * scale;
  return 0;
}
