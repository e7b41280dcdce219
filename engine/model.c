/* The model facade: one interface over every engine (mf_engine.h), dispatching through the
 * engine's ops table (mf_engine_impl.h). The facade owns what all engines share: the pattern and
 * options, the choice of engine, parameter names and the effect catalog's bounds and locations,
 * so an engine only builds, solves and stores.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_engine_impl.h"
#include "mf_mesh.h"
#include "mf_sheet.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void mf_model_options_default(mf_model_options *o) {
  memset(o, 0, sizeof *o);
  o->engine = MF_ENGINE_MEK;
  o->links = 100;
  o->tol = 1e-11;
  o->max_iter = 100;
  o->max_cutbacks = 16;
  o->max_step_rad = 0.2;
  o->min_eig = 1;
}

int mf_model_options_finer(const mf_pattern *p, const mf_model_options *o, mf_model_options *fine, double *density,
                           int *layers) {
  *density = 0.0;
  *layers = 0;
  if (!o || o->engine != MF_ENGINE_FE || o->fe_mesh) return 0;
  *fine = *o;
  if (o->dim == 3) {                        /* the solid: half the element size, or twice the layers */
    if (o->fe3d_size > 0) fine->fe3d_size = 0.5 * o->fe3d_size;
    else *layers = fine->fe_layers = 2 * (o->fe_layers > 0 ? o->fe_layers : MF_FE3D_LAYERS);
    return 1;
  }
  double base = o->fe_dof_density;
  if (!(base > 0)) mf_mesh_defaults(p, 0, &base, NULL);
  if (!(base > 0)) return 0;
  *density = fine->fe_dof_density = 4.0 * base;
  /* an MSS mesh in layers through the thinnest part (the default, or asked for): twice the layers */
  int l = o->fe_layers > 0 ? o->fe_layers : o->fe_layers == 0 && !(o->fe_dof_density > 0) ? MF_FE_MSS_LAYERS : 0;
  if (o->fe_method == MF_FE_MSS && l > 0) *layers = fine->fe_layers = 2 * l;
  return 1;
}

/* ---------------------------------------------------------------- the registry */

#define MAX_ENGINES 16

static const mf_engine_ops *registry[MAX_ENGINES];
static int n_registered;

static void register_builtins(void) {
  if (n_registered) return;
  registry[n_registered++] = &mf_mek_ops;
  registry[n_registered++] = &mf_fe_ops;
  registry[n_registered++] = &mf_fe_mss_ops;
  registry[n_registered++] = &mf_fe3d_ops;
  registry[n_registered++] = &mf_fe3d_sheet_ops;
  registry[n_registered++] = &mf_sheet_ops;
}

const mf_engine_ops *mf_engine_find(const char *name) {
  register_builtins();
  for (int i = 0; name && i < n_registered; ++i)
    if (strcmp(registry[i]->name, name) == 0) return registry[i];
  return NULL;
}

int mf_engine_register(const mf_engine_ops *ops) {
  MF_CHECK(ops && ops->name && ops->create && ops->destroy && ops->solve && ops->n_creases && ops->n_state &&
               ops->has_force && ops->get_param && ops->set_param,
           MF_ERR_USAGE, "mf_engine_register: an engine needs a name and create, destroy, solve, n_creases, n_state, "
           "has_force, get_param and set_param");
  MF_CHECK(!mf_engine_find(ops->name), MF_ERR_USAGE, "mf_engine_register: an engine \"%s\" is registered already",
           ops->name);
  MF_CHECK(n_registered < MAX_ENGINES, MF_ERR_USAGE, "mf_engine_register: at most %d engines", MAX_ENGINES);
  registry[n_registered++] = ops;
  return 0;
}

int mf_engine_count(void) {
  register_builtins();
  return n_registered;
}

int mf_engine_info(int i, const char **name, const char **label, const char **title, mf_effect_set *effects) {
  register_builtins();
  MF_CHECK(i >= 0 && i < n_registered, MF_ERR_USAGE, "mf_engine_info: engine %d of %d", i, n_registered);
  if (name) *name = registry[i]->name;
  if (label) *label = registry[i]->label ? registry[i]->label : registry[i]->name;
  if (title) *title = registry[i]->title ? registry[i]->title : registry[i]->name;
  if (effects) *effects = registry[i]->effects;
  return 0;
}

void *mf_model_impl(const mf_model *m, const mf_engine_ops *ops) { return m && m->ops == ops ? m->impl : NULL; }

/* the engine the options and the pattern ask for */
static int select_engine(const mf_pattern *p, const mf_model_options *o, const mf_engine_ops **out) {
  const char *name = o->engine_name;
  if (!name) {
    if (o->engine == MF_ENGINE_FE && mf_pattern_sheet(p)) name = "fe3d-sheet";   /* a sheet's FE is 3D */
    else if (o->engine == MF_ENGINE_FE && o->dim == 3) name = "fe3d";
    else if (o->engine == MF_ENGINE_FE) name = o->fe_method == MF_FE_MSS ? "fe-mss" : "fe";
    else if (o->engine == MF_ENGINE_MEK) name = mf_pattern_sheet(p) ? "sheet" : "mek";
    else MF_FAIL(MF_ERR_INPUT, "engine %d is not available in this build", (int)o->engine);
  }
  *out = mf_engine_find(name);
  MF_CHECK(*out != NULL, MF_ERR_INPUT, "engine \"%s\" is not available in this build", name);
  char why[256] = "";
  if ((*out)->accepts && !(*out)->accepts(p, o, why, sizeof why))
    MF_FAIL(MF_ERR_INPUT, "%s", why[0] ? why : "the engine does not take this pattern");
  return 0;
}

/* ", "-separated names of the effects in set s */
static void effect_names(mf_effect_set s, char *buf, size_t n) {
  size_t at = 0;
  buf[0] = '\0';
  for (int i = 0; i < MF_N_EFFECTS && at < n; ++i)
    if (s & MF_EFFECT_BIT(i))
      at += (size_t)snprintf(buf + at, n - at, "%s%s", at ? ", " : "", mf_effect_get((mf_effect_id)i)->name);
  if (!buf[0]) snprintf(buf, n, "none");
}

/* creases or patches a location may name */
static int location_count(const mf_model *m, mf_location_kind kind) {
  if (kind == MF_LOC_CREASE) return m->ops->n_creases(m->impl);
  const struct mf_sheet *sh = mf_pattern_sheet(m->pattern);
  return sh ? mf_sheet_n_patches(sh) : mf_pattern_n_patches(m->pattern);
}

static const char *body_name(const mf_model *m) { return mf_pattern_sheet(m->pattern) ? "sheet" : "strip"; }

/* every <effect> of the pattern: implemented by the engine, its values within the catalog's bounds */
static int check_pattern_effects(const mf_pattern *p, const mf_engine_ops *ops) {
  const char *src = mf_pattern_source(p);
  for (int i = 0; i < mf_pattern_n_effects(p); ++i) {
    const mf_effect *e = mf_pattern_effect(p, i);
    const mf_effect_info *info = mf_effect_find(e->name);
    MF_CHECK(info != NULL, MF_ERR_INPUT, "%s:%d: <effect name=\"%s\"> is not in the catalog", src, e->line, e->name);
    if (!(ops->effects & MF_EFFECT_BIT(info->id))) {
      char has[512];
      effect_names(ops->effects, has, sizeof has);
      MF_FAIL(MF_ERR_INPUT, "%s:%d: <effect name=\"%s\"> is not implemented in the %s engine (it has %s)%s%s", src, e->line,
              e->name, ops->title ? ops->title : ops->name, has, info->needs ? "; use " : "", info->needs ? info->needs : "");
    }
    for (int k = 0; k < info->n_params; ++k) {
      double v = mf_effect_value(info, e->params, e->n_params, k);
      MF_CHECK(mf_effect_in_bounds(info, k, v), MF_ERR_INPUT,
               "%s:%d: <effect name=\"%s\"> %s = %g lies outside its physical range [%g, %g]%s%s", src, e->line, e->name,
               info->param[k], v, info->lo[k], info->hi[k], info->unit[k][0] ? " " : "", info->unit[k]);
    }
  }
  return 0;
}

/* located effects name an existing crease or patch (the counts are the engine's) */
static int check_pattern_locations(const mf_model *m) {
  const char *src = mf_pattern_source(m->pattern);
  for (int i = 0; i < mf_pattern_n_effects(m->pattern); ++i) {
    const mf_effect *e = mf_pattern_effect(m->pattern, i);
    const mf_effect_info *info = mf_effect_find(e->name);
    if (!info->located) continue;
    int n = location_count(m, info->located);
    MF_CHECK(e->location >= 1 && e->location <= n, MF_ERR_INPUT, "%s:%d: <effect name=\"%s:%d\"> names no %s (the %s has %d)",
             src, e->line, e->name, e->location, info->located == MF_LOC_CREASE ? "crease" : "patch", body_name(m), n);
  }
  return 0;
}

int mf_model_create(const mf_pattern *p, const mf_model_options *opt, mf_model **out) {
  int err = 0;
  mf_model *m = NULL;
  const mf_engine_ops *ops = NULL;
  MF_CHECK(p && out, MF_ERR_USAGE, "mf_model_create: NULL argument");
  *out = NULL;
  MF_MALLOC_GOTO(m, 1, mf_model);
  memset(m, 0, sizeof *m);
  if (opt) m->opt = *opt; else mf_model_options_default(&m->opt);
  m->mesh = m->opt.fe_mesh;
  m->opt.fe_mesh = NULL;
  MF_CALL_GOTO(select_engine(p, &m->opt, &ops));
  if (ops->fields3d) m->opt.dim = 3;                                      /* a sheet's FE is 3D without --dim 3 */
  MF_CALL_GOTO(check_pattern_effects(p, ops));
  MF_CALL_GOTO(mf_pattern_clone(p, &m->pattern));
  MF_CALL_GOTO(ops->create(m, &m->impl));
  m->ops = ops;
  m->mesh = NULL;
  MF_CALL_GOTO(check_pattern_locations(m));
  *out = m;
  m = NULL;
done:
  if (m && !m->ops && m->impl) ops->destroy(&m->impl);
  mf_model_destroy(&m);
  return err;
}

void mf_model_destroy(mf_model **pm) {
  if (!pm || !*pm) return;
  mf_model *m = *pm;
  if (m->ops && m->impl) m->ops->destroy(&m->impl);
  mf_pattern_destroy(&m->pattern);
  mf_free(m);
  *pm = NULL;
}

/* ---------------------------------------------------------------- dispatch */

int mf_model_solve(mf_model *m, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  MF_CHECK(m && out && n >= 0 && (n == 0 || B), MF_ERR_USAGE, "mf_model_solve: bad arguments");
  *out = NULL;
  for (int i = 0; i < n; ++i) MF_CHECK(isfinite(B[i]), MF_ERR_INPUT, "field value %d is not finite", i + 1);
  return m->ops->solve(m->impl, B, n, progress, ctx, out);
}

int mf_model_n_creases(const mf_model *m) { return m->ops->n_creases(m->impl); }
int mf_model_n_state(const mf_model *m) { return m->ops->n_state(m->impl); }
int mf_model_has_force(const mf_model *m) { return m->ops->has_force(m->impl); }
const char *mf_model_engine_title(const mf_model *m) { return m->ops->title ? m->ops->title : m->ops->name; }
const mf_model_options *mf_model_options_of(const mf_model *m) { return &m->opt; }

int mf_model_set_spectra(mf_model *m, int on) {
  int was = m->opt.min_eig;
  m->opt.min_eig = on;
  if (m->ops->set_spectra) m->ops->set_spectra(m->impl, on);
  return was;
}

int mf_model_has_effect(const mf_model *m, const char *name) {
  const mf_effect_info *info = m && name ? mf_effect_find(name) : NULL;
  return info && (m->ops->effects & MF_EFFECT_BIT(info->id)) != 0;
}

int mf_model_shape(const mf_model *m, const mf_result *r, int row, mf_shape *out) {
  MF_CHECK(m && r && out && row >= 0 && row < r->n_rows, MF_ERR_USAGE, "mf_model_shape: row %d of %d", row,
           r ? r->n_rows : 0);
  MF_CHECK(m->ops->shape != NULL, MF_ERR_USAGE, "mf_model_shape: the %s engine has no strip shape%s",
           mf_model_engine_title(m), m->ops->sheet_coords ? " (mf_model_sheet_coords)" : "");
  return m->ops->shape(m->impl, r, row, out);
}

/* crease k (1-based) is one of the model's */
static int crease_of_model(const mf_model *m, int k) {
  int nc = mf_model_n_creases(m);
  MF_CHECK(k >= 1 && k <= nc, MF_ERR_USAGE, "crease %d: the model has %d crease%s", k, nc, nc == 1 ? "" : "s");
  return 0;
}

int mf_model_crease_stiffness(const mf_model *m, int k, double *stiffness) {
  MF_CHECK(m && stiffness, MF_ERR_USAGE, "mf_model_crease_stiffness: NULL argument");
  MF_CHECK(m->ops->crease_stiffness != NULL, MF_ERR_USAGE,
           "crease stiffness: the %s engine has no hinge springs (its creases are elements)", mf_model_engine_title(m));
  MF_CALL(crease_of_model(m, k));
  return m->ops->crease_stiffness(m->impl, k, stiffness);
}

int mf_model_crease_rest(const mf_model *m, int k, double *rest) {
  MF_CHECK(m && rest, MF_ERR_USAGE, "mf_model_crease_rest: NULL argument");
  MF_CHECK(m->ops->crease_rest != NULL, MF_ERR_USAGE,
           "crease rest angle: the %s engine has no hinge springs with a rest angle", mf_model_engine_title(m));
  MF_CALL(crease_of_model(m, k));
  return m->ops->crease_rest(m->impl, k, rest);
}

int mf_model_fields(const mf_model *m, const mf_result *r, int row, mf_fe_fields *out) {
  MF_CHECK(m && out, MF_ERR_USAGE, "mf_model_fields: NULL argument");
  MF_CHECK(m->ops->fields != NULL, MF_ERR_USAGE, "mf_model_fields: fields exist for the FE engine only");
  return m->ops->fields(m->impl, r, row, out);
}

int mf_model_fields3d(const mf_model *m, const mf_result *r, int row, mf_fe3d_fields *out) {
  MF_CHECK(m && out, MF_ERR_USAGE, "mf_model_fields3d: NULL argument");
  MF_CHECK(m->ops->fields3d != NULL, MF_ERR_USAGE, "mf_model_fields3d: fields exist for the 3D FE engine only");
  return m->ops->fields3d(m->impl, r, row, out);
}

int mf_model_summary(const mf_model *m, char *line, size_t n) {
  MF_CHECK(m && line && n > 0, MF_ERR_USAGE, "mf_model_summary: NULL argument");
  MF_CHECK(m->ops->summary != NULL, MF_ERR_USAGE, "mf_model_summary: the %s engine has no summary", m->ops->name);
  return m->ops->summary(m->impl, line, n);
}

int mf_model_is_sheet(const mf_model *m) { return m && m->ops->sheet_coords ? 1 : 0; }
int mf_model_sheet_n_vertices(const mf_model *m) { return m && m->ops->n_vertices ? m->ops->n_vertices(m->impl) : 0; }
const struct mf_sheet *mf_model_sheet(const mf_model *m) { return m && m->ops->sheet ? m->ops->sheet(m->impl) : NULL; }

int mf_model_sheet_coords(const mf_model *m, const mf_result *r, int row, double *xyz) {
  MF_CHECK(m && m->ops->sheet_coords, MF_ERR_USAGE, "mf_model_sheet_coords: not a sheet model");
  MF_CHECK(r && xyz && row >= 0 && row < r->n_rows, MF_ERR_USAGE, "mf_model_sheet_coords: row %d of %d", row,
           r ? r->n_rows : 0);
  return m->ops->sheet_coords(m->impl, r, row, xyz);
}

int mf_model_sheet_contact(const mf_model *m, const mf_result *r, int row, int *n_pairs, double *force) {
  MF_CHECK(m && m->ops->sheet_contact, MF_ERR_USAGE, "mf_model_sheet_contact: not a sheet model");
  MF_CHECK(r && n_pairs && force && row >= 0 && row < r->n_rows, MF_ERR_USAGE, "mf_model_sheet_contact: row %d of %d",
           row, r ? r->n_rows : 0);
  return m->ops->sheet_contact(m->impl, r, row, n_pairs, force);
}

/* ---------------------------------------------------------------- parameters */

/* 1 when the pattern has an <effect> entry for this (name, location) */
static int pattern_has_effect(const mf_pattern *p, const mf_effect_info *info, int loc) {
  for (int i = 0; i < mf_pattern_n_effects(p); ++i) {
    const mf_effect *e = mf_pattern_effect(p, i);
    if (strcmp(e->name, info->name) == 0 && (!info->located || e->location == loc)) return 1;
  }
  return 0;
}

/* the facade's checks of an effect parameter: implemented, switched on, location in range */
static int check_effect_param(const mf_model *m, const char *name, const mf_effect_ref *r) {
  const mf_effect_info *info = r->info;
  MF_CHECK(m->ops->effects & MF_EFFECT_BIT(info->id), MF_ERR_INPUT, "parameter %s: the effect %s is not available in the "
           "%s engine%s%s%s", name, info->name, mf_model_engine_title(m), info->needs ? " (use " : "",
           info->needs ? info->needs : "", info->needs ? ")" : "");
  MF_CHECK((m->ops->always_on & MF_EFFECT_BIT(info->id)) || pattern_has_effect(m->pattern, info, r->location),
           MF_ERR_INPUT, "parameter %s: the effect %s is not switched on in this model (add it to <effects>)", name,
           info->name);
  if (info->located) {
    int n = location_count(m, info->located);
    int crease = info->located == MF_LOC_CREASE;
    MF_CHECK(r->location <= n, MF_ERR_INPUT, "parameter %s: the %s has %d %s%s", name, body_name(m), n,
             crease ? "crease" : "patch", n == 1 ? "" : (crease ? "s" : "es"));
  }
  return 0;
}

int mf_model_get_param(const mf_model *m, const char *name, double *value) {
  mf_param_ref p;
  MF_CHECK(m && name && value, MF_ERR_USAGE, "mf_model_get_param: NULL argument");
  MF_CALL(mf_param_parse(name, &p));
  if (p.base == MF_PARAM_NONE) MF_CALL(check_effect_param(m, name, &p.effect));
  return m->ops->get_param(m->impl, &p, value);
}

int mf_model_set_param(mf_model *m, const char *name, double value) {
  mf_param_ref p;
  MF_CHECK(m && name, MF_ERR_USAGE, "mf_model_set_param: NULL name");
  MF_CALL(mf_param_parse(name, &p));
  MF_CHECK(isfinite(value), MF_ERR_INPUT, "parameter %s = %g is not finite", name, value);
  if (p.base == MF_PARAM_E) MF_CHECK(value > 0, MF_ERR_INPUT, "parameter E = %g Pa must be positive", value);
  if (p.base == MF_PARAM_G) MF_CHECK(value >= 0, MF_ERR_INPUT, "parameter g = %g m/s^2 must be >= 0", value);
  if (p.base == MF_PARAM_NONE) {
    const mf_effect_info *info = p.effect.info;
    int k = p.effect.param;
    MF_CALL(check_effect_param(m, name, &p.effect));
    MF_CHECK(mf_effect_in_bounds(info, k, value), MF_ERR_INPUT, "parameter %s = %g lies outside [%g, %g]%s%s", name, value,
             info->lo[k], info->hi[k], info->unit[k][0] ? " " : "", info->unit[k]);
  }
  return m->ops->set_param(m->impl, &p, value);
}

int mf_model_field_view(mf_model *m, const mf_result *r, int row, mf_field_view *out) {
  MF_CHECK(m && r && out, MF_ERR_USAGE, "mf_model_field_view: NULL argument");
  MF_CHECK(m->ops->field_view != NULL, MF_ERR_USAGE, "mf_model_field_view: the %s engine computes no magnetic field "
           "(the FE's --method mss does)", mf_model_engine_title(m));
  MF_CHECK(row >= 0 && row < r->n_rows, MF_ERR_USAGE, "mf_model_field_view: row %d of %d", row, r->n_rows);
  return m->ops->field_view(m->impl, r, row, out);
}

int mf_model_field_stats(const mf_model *m, mf_field_stats *out) {
  MF_CHECK(m && out, MF_ERR_USAGE, "mf_model_field_stats: NULL argument");
  MF_CHECK(m->ops->field_stats != NULL, MF_ERR_USAGE, "mf_model_field_stats: the %s engine computes no magnetic field",
           mf_model_engine_title(m));
  return m->ops->field_stats(m->impl, out);
}
