/* The model's parameters and the effect catalog (docs/physics.md) in the 3D FE engine: the same
 * three effects as the 2D FE engine, with the same meaning.
 *   gravity                g and its direction angle in the x-y plane: the body force
 *                          rho g (cos a, sin a, 0) replaces the pattern's <gravity> vector
 *   crease-stiffness:k     factor on the moduli (C10, C01, G, K: nu kept) of the bare substrate
 *                          elements of crease k (centroid between its two patches)
 *   patch-magnetization:i  factor on the remanence of patch i
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* a strip's crease elements: the bare substrate (no patch above or under) between crease k's ends */
static int strip_crease_elements(mf_fe3d *fe, const mf_pattern *p) {
  int err = 0, nc = 0;
  mf_crease *cr = NULL;
  MF_CALL_GOTO(mf_pattern_creases(p, &cr, &nc));
  fe->n_cfac = nc;
  MF_MALLOC_GOTO(fe->ecrease, fe->n_elem, int);
  for (int e = 0; e < fe->n_elem; ++e) {
    fe->ecrease[e] = -1;
    if (fe->emat[e] != 0 || fe->eseg[e] >= 0) continue;                 /* patches and the substrate under them */
    const int *n = fe->en + 10 * e;
    double xc = 0.25 * (fe->X[3 * n[0]] + fe->X[3 * n[1]] + fe->X[3 * n[2]] + fe->X[3 * n[3]]);
    for (int k = 0; k < nc; ++k)
      if (xc > cr[k].x0 && xc < cr[k].x1) fe->ecrease[e] = k;
  }
done:
  mf_free(cr);
  return err;
}

int fe3d_effects_create(mf_fe3d *fe, const mf_pattern *p) {
  int err = 0;
  if (!fe->is_sheet) MF_CALL_GOTO(strip_crease_elements(fe, p));          /* a sheet's: fe3d_sheet_regions */
  int nc = fe->n_cfac;
  MF_MALLOC_GOTO(fe->crease_factor, nc > 0 ? nc : 1, double);
  MF_MALLOC_GOTO(fe->mat_mfac, fe->n_mat, double);
  for (int k = 0; k < nc; ++k) fe->crease_factor[k] = 1.0;
  for (int i = 0; i < fe->n_mat; ++i) fe->mat_mfac[i] = 1.0;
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
    default: break;                       /* not in the engine's ops: the facade refuses it */
    }
  }
done:
  return err;
}

void fe3d_effects_destroy(mf_fe3d *fe) {
  mf_free(fe->crease_factor);
  mf_free(fe->mat_mfac);
  mf_free(fe->ecrease);
  fe->crease_factor = fe->mat_mfac = NULL;
  fe->ecrease = NULL;
}

const fe3d_material *fe3d_element_material(const mf_fe3d *fe, int e, fe3d_material *tmp) {
  const fe3d_material *m = &fe->mat[fe->emat[e]];
  double f = fe->ecrease && fe->ecrease[e] >= 0 ? fe->crease_factor[fe->ecrease[e]] : 1.0;
  double s = fe->Mscale * (fe->mat_mfac ? fe->mat_mfac[fe->emat[e]] : 1.0);
  if (f == 1.0 && s == 1.0) return m;
  *tmp = *m;
  tmp->C10 *= f; tmp->C01 *= f; tmp->G *= f; tmp->K *= f;                  /* nu kept */
  for (int c = 0; c < 3; ++c) tmp->M[c] *= s;
  return tmp;
}

void fe3d_gravity_vector(const mf_fe3d *fe, double g[3]) {
  if (fe->fx_gravity) {
    g[0] = fe->load * fe->g * cos(fe->g_angle);
    g[1] = fe->load * fe->g * sin(fe->g_angle);
    g[2] = 0.0;
  } else {
    double s = fe->g0 > 0 ? fe->g / fe->g0 : 0.0;
    for (int c = 0; c < 3; ++c) g[c] = fe->load * fe->gravity[c] * s;
  }
}

/* the storage of an effect parameter (resolved and checked by the facade) and the factor from
 * the catalog's unit to it */
static double *effect_slot(mf_fe3d *fe, const mf_effect_ref *r, double *scale) {
  *scale = 1.0;
  switch (r->info->id) {
  case MF_EFFECT_GRAVITY:
    if (r->param == 1) { *scale = MF_PI / 180.0; return &fe->g_angle; }   /* the angle in degrees */
    return &fe->g;
  case MF_EFFECT_CREASE_STIFFNESS: return &fe->crease_factor[r->location - 1];
  case MF_EFFECT_PATCH_MAGNETIZATION: return &fe->mat_mfac[r->location];
  case MF_EFFECT_SELF_FIELD: return fe3d_mss_self(fe);             /* NULL with the energy method */
  default: return NULL;
  }
}

static void scale_material(fe3d_material *m, const fe3d_material *m0, double s) {
  m->C10 = s * m0->C10;
  m->C01 = s * m0->C01;
  m->G = s * m0->G;
  m->K = s * m0->K;
}

int mf_fe3d_get_param(const mf_fe3d *fe, const mf_param_ref *p, double *value) {
  MF_CHECK(p->base != MF_PARAM_NONE || p->effect.info->id != MF_EFFECT_SELF_FIELD || fe->mss, MF_ERR_INPUT,
           "parameter self-field needs the Maxwell-stress method (--engine fe --dim 3 --method mss)");
  switch (p->base) {
  case MF_PARAM_E: *value = fe->E_young; return 0;
  case MF_PARAM_M: *value = fe->M0 * fe->Mscale; return 0;
  case MF_PARAM_G: *value = fe->g; return 0;
  default: {
    double scale, *slot = effect_slot((mf_fe3d *)(uintptr_t)fe, &p->effect, &scale);
    MF_CHECK(slot != NULL, MF_ERR_INTERNAL, "parameter of %s: not a 3D FE effect", p->effect.info->name);
    *value = *slot / scale;
    return 0;
  }
  }
}

int mf_fe3d_set_param(mf_fe3d *fe, const mf_param_ref *p, double value) {
  MF_CHECK(p->base != MF_PARAM_NONE || p->effect.info->id != MF_EFFECT_SELF_FIELD || fe->mss, MF_ERR_INPUT,
           "parameter self-field needs the Maxwell-stress method (--engine fe --dim 3 --method mss)");
  switch (p->base) {
  case MF_PARAM_E:
    fe->E_young = value;
    scale_material(&fe->mat[0], &fe->mat0[0], value / fe->E0);
    fe->mk_stale = 1;
    return 0;
  case MF_PARAM_M:
    MF_CHECK(fe->M0 > 0, MF_ERR_INPUT, "parameter M: the pattern has no magnetic material");
    fe->Mscale = value / fe->M0;
    return 0;
  case MF_PARAM_G: fe->g = value; return 0;
  default: {
    double scale, *slot = effect_slot(fe, &p->effect, &scale);
    MF_CHECK(slot != NULL, MF_ERR_INTERNAL, "parameter of %s: not a 3D FE effect", p->effect.info->name);
    *slot = value * scale;
    fe->mk_stale |= p->effect.info->id == MF_EFFECT_CREASE_STIFFNESS;   /* moduli: K as well */
    return 0;
  }
  }
}
