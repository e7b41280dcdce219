/* The effect catalog (docs/physics.md) in the FE engine: the effects with a clean continuum meaning.
 *   gravity                g and its direction angle: the body force rho g (cos a, sin a)
 *                          replaces the pattern's <gravity> vector (as the MEK's effect)
 *   crease-stiffness:k     factor on the moduli (C10, C01, G, K: nu kept) of the bare substrate
 *                          elements of crease k (centroid between its two patches)
 *   patch-magnetization:i  factor on the remanence of patch i (energy method)
 *   self-field             the Maxwell-stress method's own (fe_mss.c, --method mss)
 * The others (induced magnetization, hinge stiffening, particle rotation, field gradient, patch
 * interaction) are refused with a message; mf_fe_has_effect tells diagnose which to try.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int mf_fe_has_effect(const mf_fe *fe, const char *name) {   /* the catalog says which (the MSS magnetization is its own) */
  const mf_effect_info *info = mf_effect_find(name);
  return info && (info->engines & (fe->mss ? MF_EFFECT_IN_FE_MSS : MF_EFFECT_IN_FE)) != 0;
}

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
    double v0 = ef->n_params > 0 ? ef->params[0] : info->start[0];
    if (strcmp(ef->name, "self-field") == 0) {
      MF_CHECK_GOTO(fe->mss != NULL, MF_ERR_INPUT, "%s:%d: <effect name=\"self-field\"> needs --method mss",
                    mf_pattern_source(p), ef->line);
    } else if (strcmp(ef->name, "gravity") == 0) {
      fe->fx_gravity = 1;
      fe->g = fe->g0 = v0;
      fe->g_angle = (ef->n_params > 1 ? ef->params[1] : info->neutral[1]) * MF_PI / 180.0;
    } else if (strcmp(ef->name, "crease-stiffness") == 0) {
      MF_CHECK_GOTO(ef->location >= 1 && ef->location <= nc, MF_ERR_INPUT,
                    "%s:%d: <effect name=\"crease-stiffness:%d\"> names no crease (the strip has %d)", mf_pattern_source(p),
                    ef->line, ef->location, nc);
      fe->crease_factor[ef->location - 1] = v0;
    } else if (strcmp(ef->name, "patch-magnetization") == 0) {
      MF_CHECK_GOTO(fe->mss == NULL, MF_ERR_INPUT, "%s:%d: <effect name=\"patch-magnetization\"> is not available with "
                    "--method mss", mf_pattern_source(p), ef->line);
      MF_CHECK_GOTO(ef->location >= 1 && ef->location < fe->n_mat, MF_ERR_INPUT,
                    "%s:%d: <effect name=\"patch-magnetization:%d\"> names no patch (the strip has %d)",
                    mf_pattern_source(p), ef->line, ef->location, fe->n_mat - 1);
      fe->mat_mfac[ef->location] = v0;
    } else {
      err = mf_error_set(MF_ERR_INPUT, __FILE__, __LINE__, __func__,
                         "%s:%d: <effect name=\"%s\"> is not implemented in the FE engine (it has gravity, "
                         "crease-stiffness, patch-magnetization and, with --method mss, self-field); use --engine mek",
                         mf_pattern_source(p), ef->line, ef->name);
      goto done;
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

/* "NAME[:LOC][.PARAM]" of the effects above: get or set; 1 when name is not one of them */
int fe_effects_param(mf_fe *fe, const char *name, double *get, const double *set) {
  char base[64] = "", param[32] = "";
  int loc = 0;
  size_t lb = strcspn(name, ":.");
  if (lb == 0 || lb >= sizeof base) return 1;
  memcpy(base, name, lb);
  base[lb] = '\0';
  const char *rest = name + lb;
  if (*rest == ':') {
    char *end;
    long v = strtol(rest + 1, &end, 10);
    if (end == rest + 1 || v < 1 || v > 100000) return 1;
    loc = (int)v;
    rest = end;
  }
  if (*rest == '.') {
    if (strlen(rest + 1) >= sizeof param) return 1;
    strcpy(param, rest + 1);
  } else if (*rest) return 1;
  const mf_effect_info *info = mf_effect_find(base);
  if (!info || strcmp(base, "self-field") == 0) return 1;
  MF_CHECK(mf_fe_has_effect(fe, base), MF_ERR_INPUT, "parameter %s: the effect %s is not available in the FE engine", name,
           base);
  int k = 0;
  if (param[0]) {
    k = -1;
    for (int j = 0; j < info->n_params; ++j)
      if (strcmp(param, info->param[j]) == 0) k = j;
    MF_CHECK(k >= 0, MF_ERR_INPUT, "effect %s has no parameter \"%s\"", base, param);
  }
  MF_CHECK((info->located != MF_LOC_NONE) == (loc > 0), MF_ERR_INPUT, "parameter %s: %s", name,
           info->located ? "give the location, e.g. NAME:2" : "this effect has no location");
  double *slot = NULL, scale = 1.0;
  if (strcmp(base, "gravity") == 0) {
    MF_CHECK(fe->fx_gravity, MF_ERR_INPUT, "parameter %s: the effect gravity is not switched on in this model (add it to "
             "<effects>)", name);
    slot = k == 0 ? &fe->g : &fe->g_angle;
    if (k == 1) scale = MF_PI / 180.0;                                    /* the angle in degrees */
  } else if (strcmp(base, "crease-stiffness") == 0) {
    MF_CHECK(loc <= fe->n_cfac, MF_ERR_INPUT, "parameter %s: the strip has %d crease%s", name, fe->n_cfac, fe->n_cfac == 1 ? "" : "s");
    slot = &fe->crease_factor[loc - 1];
  } else {
    MF_CHECK(loc < fe->n_mat, MF_ERR_INPUT, "parameter %s: the strip has %d patch%s", name, fe->n_mat - 1,
             fe->n_mat == 2 ? "" : "es");
    slot = &fe->mat_mfac[loc];
  }
  if (get) *get = *slot / scale;
  if (set) {
    MF_CHECK(*set >= info->lo[k] && *set <= info->hi[k], MF_ERR_INPUT, "parameter %s = %g lies outside [%g, %g]%s%s", name,
             *set, info->lo[k], info->hi[k], info->unit[k][0] ? " " : "", info->unit[k]);
    *slot = *set * scale;
  }
  return 0;
}
