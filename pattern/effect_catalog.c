/* The effect catalog as data (pattern/mf_effects.h): the only place an effect's name, location,
 * parameters, units and physical bounds are written, and the one parser of
 * "NAME[:LOC][.PARAM][=V[,V]]".
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_effects.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const mf_effect_info catalog[MF_N_EFFECTS] = {
    [MF_EFFECT_GRAVITY] = {MF_EFFECT_GRAVITY, "gravity", MF_LOC_NONE, 2, {"g", "angle"}, {"m/s^2", "deg"},
                           {0.0, -360.0}, {100.0, 360.0}, {9.81, 0.0}, {0.0, 0.0},
                           "the self-weight of patches and substrate bends the strip", NULL},
    [MF_EFFECT_INDUCED_MAGNETIZATION] = {MF_EFFECT_INDUCED_MAGNETIZATION, "induced-magnetization", MF_LOC_NONE, 1,
                                         {"chi", NULL}, {"", NULL}, {0.0, 0}, {50.0, 0}, {0.5, 0}, {0.0, 0},
                                         "the field induces extra magnetization along the easy axis, so the torque grows "
                                         "faster than linearly with field", "--engine mek"},
    [MF_EFFECT_HINGE_STIFFENING] = {MF_EFFECT_HINGE_STIFFENING, "hinge-stiffening", MF_LOC_NONE, 1, {"beta", NULL},
                                    {"1/rad^2", NULL}, {0.0, 0}, {100.0, 0}, {0.5, 0}, {0.0, 0},
                                    "the creases stiffen at large fold angles (nonlinear elasticity of the hinge)",
                                    "--engine mek"},
    [MF_EFFECT_PARTICLE_ROTATION] = {MF_EFFECT_PARTICLE_ROTATION, "particle-rotation", MF_LOC_NONE, 1, {"kappa", NULL},
                                     {"Pa", NULL}, {1.0, 0}, {1e9, 0}, {2e3, 0}, {INFINITY, 0},
                                     "particles turn inside the matrix, so the magnetization lags its segment and the "
                                     "torque transfer saturates", "--engine mek"},
    [MF_EFFECT_FIELD_GRADIENT] = {MF_EFFECT_FIELD_GRADIENT, "field-gradient", MF_LOC_NONE, 1, {"g", NULL}, {"1/m", NULL},
                                  {-1e3, 0}, {1e3, 0}, {1.0, 0}, {0.0, 0},
                                  "the applied field varies along the strip, so patches see different fields",
                                  "--engine mek"},
    [MF_EFFECT_PATCH_INTERACTION] = {MF_EFFECT_PATCH_INTERACTION, "patch-interaction", MF_LOC_NONE, 1, {"scale", NULL},
                                     {"", NULL}, {0.0, 0}, {1e4, 0}, {1.0, 0}, {0.0, 0},
                                     "the patches' own fields pull and twist their neighbours (dipole-dipole "
                                     "interaction)", "--engine mek"},
    [MF_EFFECT_SELF_FIELD] = {MF_EFFECT_SELF_FIELD, "self-field", MF_LOC_NONE, 1, {"factor", NULL}, {"", NULL}, {0.0, 0},
                              {10.0, 0}, {1.0, 0}, {0.0, 0},
                              "the magnets' own field acts on them (demagnetization, forces between the patches): the "
                              "full Maxwell stress, left out by the energy method (FE, --method mss; 2D or --dim 3)",
                              "--engine fe --method mss"},
    [MF_EFFECT_CREASE_STIFFNESS] = {MF_EFFECT_CREASE_STIFFNESS, "crease-stiffness", MF_LOC_CREASE, 1, {"factor", NULL},
                                    {"", NULL}, {0.001, 0}, {100.0, 0}, {1.0, 0}, {1.0, 0},
                                    "one crease is stiffer or softer than the rest (adhesive in the gap, a cut, a "
                                    "different thickness)", NULL},
    [MF_EFFECT_PATCH_MAGNETIZATION] = {MF_EFFECT_PATCH_MAGNETIZATION, "patch-magnetization", MF_LOC_PATCH, 1,
                                       {"factor", NULL}, {"", NULL}, {0.0, 0}, {10.0, 0}, {1.0, 0}, {1.0, 0},
                                       "one patch is weaker or stronger than the rest (partly demagnetized, misaligned, a "
                                       "different batch)", NULL},
};

void mf_effect_catalog(const mf_effect_info **list, int *n) {
  *list = catalog;
  *n = MF_N_EFFECTS;
}

const mf_effect_info *mf_effect_get(mf_effect_id id) {
  return (int)id >= 0 && id < MF_N_EFFECTS ? &catalog[id] : NULL;
}

static const mf_effect_info *find_n(const char *name, size_t len) {
  for (int i = 0; i < MF_N_EFFECTS; ++i)
    if (strlen(catalog[i].name) == len && strncmp(catalog[i].name, name, len) == 0) return &catalog[i];
  return NULL;
}

const mf_effect_info *mf_effect_find(const char *name) { return name ? find_n(name, strlen(name)) : NULL; }

double mf_effect_value(const mf_effect_info *info, const double *values, int n, int k) {
  if (k < n) return values[k];
  return k == 0 ? info->start[0] : info->neutral[k];
}

int mf_effect_in_bounds(const mf_effect_info *info, int k, double v) {
  return k >= 0 && k < info->n_params && v >= info->lo[k] && v <= info->hi[k];
}

/* a positive integer in [s, e) without sign or leading zero, at most 10^9 */
static int parse_location(const char *s, const char *e, int *out) {
  if (s >= e || *s < '1' || *s > '9' || e - s > 10) return -1;
  long v = 0;
  for (const char *c = s; c < e; ++c) {
    if (*c < '0' || *c > '9') return -1;
    v = 10 * v + (*c - '0');
  }
  if (v > 1000000000L) return -1;
  *out = (int)v;
  return 0;
}

/* "V[,V]": one or two finite numbers in [s, e) */
static int parse_values(const char *s, const char *e, double *v, int *n) {
  *n = 0;
  while (s < e && *n < 2) {
    const char *comma = memchr(s, ',', (size_t)(e - s));
    const char *stop = comma ? comma : e;
    char buf[64];
    if (stop == s || stop - s >= (long)sizeof buf) return -1;
    memcpy(buf, s, (size_t)(stop - s));
    buf[stop - s] = '\0';
    char *end;
    v[*n] = strtod(buf, &end);
    if (*end != '\0' || !isfinite(v[*n])) return -1;
    (*n)++;
    s = comma ? comma + 1 : e;
    if (comma && s == e) return -1;                  /* a trailing comma */
  }
  return s < e ? -1 : 0;
}

mf_effect_parse_status mf_effect_parse(const char *text, size_t len, unsigned flags, mf_effect_ref *ref) {
  memset(ref, 0, sizeof *ref);
  const char *s = text, *e = text + len;
  const char *eq = (flags & (MF_EFFECT_ALLOW_VALUE | MF_EFFECT_NEED_VALUE)) ? memchr(s, '=', len) : NULL;
  const char *name_end = eq ? eq : e;
  size_t nb = strcspn(s, ":.=");
  if (nb > (size_t)(name_end - s)) nb = (size_t)(name_end - s);
  ref->name_len = nb;
  if (nb == 0) return MF_EFFECT_PARSE_EMPTY;
  ref->info = find_n(s, nb);
  if (!ref->info) return MF_EFFECT_PARSE_UNKNOWN;
  const char *c = s + nb;
  if (c < name_end && *c == ':') {
    const char *stop = c + 1;
    while (stop < name_end && *stop != '.') stop++;
    if (!ref->info->located) return MF_EFFECT_PARSE_NO_LOC;
    if (parse_location(c + 1, stop, &ref->location)) return MF_EFFECT_PARSE_BAD_LOC;
    c = stop;
  } else if (ref->info->located)
    return MF_EFFECT_PARSE_NEEDS_LOC;
  if (c < name_end && *c == '.') {
    if (!(flags & MF_EFFECT_ALLOW_PARAM)) return MF_EFFECT_PARSE_BAD_PARAM;
    size_t pl = (size_t)(name_end - c - 1);
    ref->param = -1;
    for (int k = 0; k < ref->info->n_params; ++k)
      if (strlen(ref->info->param[k]) == pl && strncmp(ref->info->param[k], c + 1, pl) == 0) ref->param = k;
    if (ref->param < 0) { ref->param = 0; return MF_EFFECT_PARSE_BAD_PARAM; }
    ref->has_param = 1;
    c = name_end;
  }
  if (c != name_end) return MF_EFFECT_PARSE_BAD_LOC;
  if (!eq) return (flags & MF_EFFECT_NEED_VALUE) ? MF_EFFECT_PARSE_NO_VALUE : MF_EFFECT_PARSE_OK;
  if (parse_values(eq + 1, e, ref->values, &ref->n_values) || ref->n_values > ref->info->n_params)
    return MF_EFFECT_PARSE_BAD_VALUE;
  return MF_EFFECT_PARSE_OK;
}

int mf_param_parse(const char *name, mf_param_ref *out) {
  MF_CHECK(name && out, MF_ERR_USAGE, "mf_param_parse: NULL argument");
  memset(out, 0, sizeof *out);
  out->base = MF_PARAM_NONE;
  if (strcmp(name, "E") == 0) { out->base = MF_PARAM_E; return 0; }
  if (strcmp(name, "M") == 0) { out->base = MF_PARAM_M; return 0; }
  if (strcmp(name, "g") == 0) { out->base = MF_PARAM_G; return 0; }
  mf_effect_ref *r = &out->effect;
  switch (mf_effect_parse(name, strlen(name), MF_EFFECT_ALLOW_PARAM, r)) {
  case MF_EFFECT_PARSE_OK: return 0;
  case MF_EFFECT_PARSE_BAD_PARAM:
    MF_FAIL(MF_ERR_INPUT, "effect %s has no parameter \"%s\" (it has %s%s%s)", r->info->name, name + strcspn(name, ".") + 1,
            r->info->param[0], r->info->n_params > 1 ? ", " : "", r->info->n_params > 1 ? r->info->param[1] : "");
  case MF_EFFECT_PARSE_NEEDS_LOC: MF_FAIL(MF_ERR_INPUT, "parameter %s: give the location, e.g. NAME:2", name);
  case MF_EFFECT_PARSE_NO_LOC: MF_FAIL(MF_ERR_INPUT, "parameter %s: this effect has no location", name);
  case MF_EFFECT_PARSE_BAD_LOC:
    MF_FAIL(MF_ERR_INPUT, "parameter %s: the location after ':' must be a positive integer", name);
  default: MF_FAIL(MF_ERR_INPUT, "unknown parameter \"%s\" (E, M, g or an effect of the catalog)", name);
  }
}

int mf_param_bounds(const char *name, double *lo, double *hi) {
  mf_param_ref p;
  MF_CALL(mf_param_parse(name, &p));
  if (p.base == MF_PARAM_E || p.base == MF_PARAM_M) { *lo = 0.0; *hi = INFINITY; return 0; }
  if (p.base == MF_PARAM_G) { *lo = 0.0; *hi = 100.0; return 0; }
  *lo = p.effect.info->lo[p.effect.param];
  *hi = p.effect.info->hi[p.effect.param];
  return 0;
}
