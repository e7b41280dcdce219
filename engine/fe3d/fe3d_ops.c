/* The 3D FE engine behind mf_model (`--engine fe --dim 3`): the strip meshed in 10-node
 * tetrahedra (pattern/mf_mesh3d.h), solved by mf_fe3d (fe3d_model.c, fe3d_solve.c), its views
 * (fe3d_observe.c). docs/fe3d.md.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"
#include "../mf_engine_impl.h"

#include <stdio.h>
#include <string.h>

/* the engine's state: the solver, its mesh's element size, the model's pattern (valid for the
 * engine's lifetime) */
typedef struct {
  mf_fe3d *fe;
  const mf_pattern *p;
  double h;             /* m: the mesher's element size */
  double mesh_seconds;
  int air_elements;     /* the Maxwell-stress method's air (0: the energy method) */
} fe3d_engine;

/* the Maxwell-stress method's air box: its margin around the straight strip on every side, in strip
 * lengths (mf_mesh3d_options.air); --air-box RX (mf_model_options.fe_air_box[0]) sets the box's
 * length to RX strip lengths, the margin (RX - 1) / 2 on every side */
#define FE3D_MSS_AIR 2.0   /* a cantilever bending to 90 deg squeezes the air of a 1 L margin (docs/mss.md) */

/* strips with a clamped start (the end free, clamped or displaced), the energy method (a field sweep or an
 * arc-length path) */
/* the 2D FE's options, which a 3D model cannot take (body: "the strip" or "a sheet") */
static int accepts_3d(const mf_pattern *p, const mf_model_options *o, const char *body, char *why, size_t n) {
  const char *src = mf_pattern_source(p), *what = NULL;
  if (o->fe_method == MF_FE_MSS && mf_pattern_sheet(p)) what = "--method mss takes strips (a sheet's 3D FE uses the energy method)";
  else if (o->fe_method == MF_FE_MSS && o->arc_length) what = "--method mss has no arc-length continuation";
  else if (o->fe_plane_stress) what = "--plane is a 2D section's assumption";
  else if (o->fe_mesh) what = "a 2D mesh cannot be given to the 3D FE engine";
  if (what) snprintf(why, n, "%s: %s; in 3D %s is meshed as a solid", src, what, body);
  return what == NULL;
}

static int fe3d_accepts(const mf_pattern *p, const mf_model_options *o, char *why, size_t n) {
  const char *src = mf_pattern_source(p);
  if (mf_pattern_sheet(p)) {
    snprintf(why, n, "%s: a sheet's 3D FE is the engine fe3d-sheet (--engine fe)", src);
    return 0;
  }
  if (!accepts_3d(p, o, "the strip", why, n)) return 0;
  if (!mf_pattern_supports(p)->clamp_start) {
    snprintf(why, n, "%s: the 3D FE engine takes a strip clamped at its start", src);
    return 0;
  }
  return 1;
}

static int fe3d_ops_create(const mf_model *m, void **impl) {
  int err = 0;
  fe3d_engine *en = NULL;
  mf_mesh3d *mesh = NULL;
  mf_mesh3d_options mo;
  mf_mesh3d_info info;
  mf_fe3d_options fo;
  MF_MALLOC_GOTO(en, 1, fe3d_engine);
  mf_mesh3d_options_default(&mo);
  mo.layers = m->opt.fe_layers > 0 ? m->opt.fe_layers : MF_FE3D_LAYERS;
  if (m->opt.fe3d_size > 0) mo.h = m->opt.fe3d_size;
  int mss = m->opt.fe_method == MF_FE_MSS;
  if (mss) mo.air = m->opt.fe_air_box[0] > 1 ? 0.5 * (m->opt.fe_air_box[0] - 1.0) : FE3D_MSS_AIR;   /* box length / L */
  MF_CALL_GOTO(mf_mesh3d_build(m->pattern, &mo, &mesh, &info));
  mf_fe3d_options_default(&fo);
  fo.follow = m->opt.fe_follow != 0;
  fo.arc_length = m->opt.arc_length != 0;
  fo.arc_step = m->opt.arc_step;
  fo.arc_max_steps = m->opt.arc_max_steps;
  if (mss) {                                     /* the structure's part of the mesh; the whole for the field */
    mf_mesh3d *sub = NULL;
    int *nfull = NULL, *efull = NULL;
    MF_CALL_GOTO(fe3d_mss_split(mesh, &sub, &nfull, &efull));
    err = mf_fe3d_create(m->pattern, sub, &fo, &en->fe);
    mf_mesh3d_destroy(&sub);
    if (err) { mf_free(nfull); mf_free(efull); goto done; }
    MF_CALL_GOTO(fe3d_mss_create(en->fe, m->pattern, mesh, nfull, efull, &m->opt));
    en->air_elements = info.air_elements;
  } else
    MF_CALL_GOTO(mf_fe3d_create(m->pattern, mesh, &fo, &en->fe));
  en->p = m->pattern;
  en->h = info.h;
  en->mesh_seconds = info.seconds;
  *impl = en;
  en = NULL;
done:
  mf_mesh3d_destroy(&mesh);
  if (en) mf_free(en);
  return err;
}

static void fe3d_ops_destroy(void **impl) {
  fe3d_engine *en = *impl;
  if (!en) return;
  mf_fe3d_destroy(&en->fe);
  mf_free(en);
  *impl = NULL;
}

static int fe3d_ops_solve(void *impl, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  return mf_fe3d_solve(((fe3d_engine *)impl)->fe, B, n, progress, ctx, out);
}
static int fe3d_ops_n_creases(const void *impl) { return mf_fe3d_n_creases(((const fe3d_engine *)impl)->fe); }
static int fe3d_ops_n_state(const void *impl) { return mf_fe3d_n_state(((const fe3d_engine *)impl)->fe); }
static int fe3d_ops_has_force(const void *impl) { return ((const fe3d_engine *)impl)->fe->has_force; }
static int fe3d_ops_get_param(const void *impl, const mf_param_ref *p, double *value) {
  return mf_fe3d_get_param(((const fe3d_engine *)impl)->fe, p, value);
}
static int fe3d_ops_set_param(void *impl, const mf_param_ref *p, double value) {
  return mf_fe3d_set_param(((fe3d_engine *)impl)->fe, p, value);
}
static int fe3d_ops_shape(const void *impl, const mf_result *r, int row, mf_shape *out) {
  const fe3d_engine *en = impl;
  return mf_fe3d_shape(en->fe, en->p, r, row, out);
}
static int fe3d_ops_fields(const void *impl, const mf_result *r, int row, mf_fe3d_fields *out) {
  return mf_fe3d_get_fields(((const fe3d_engine *)impl)->fe, r, row, out);
}

static int fe3d_ops_summary(const void *impl, char *line, size_t n) {
  const fe3d_engine *en = impl;
  mf_fe3d_stats s;
  mf_fe3d_get_stats(en->fe, &s);
  char form[64];
  if (s.pressure_dofs > 0) snprintf(form, sizeof form, "mixed u-p, %ld pressures", s.pressure_dofs);
  else snprintf(form, sizeof form, "displacement form");
  snprintf(line, n, "3D FE: %d %s elements (h = %.3g mm, meshed in %.2f s), %ld DoFs (%ld free; %s); %ld Newton "
           "iterations, %ld factorizations (%ld shifted); assembly %.2f s, factorization %.2f s, solves %.2f s; L has %.3g "
           "nonzeros, %.3g flops, CHOLMOD peak %.0f MB",
           s.n_elem, mf_pattern_sheet(en->p) ? "WEDGE18" : "TET10", 1e3 * en->h, en->mesh_seconds, s.dofs, s.free_dofs, form, s.newton_iters, s.factorizations, s.shifted,
           s.t_assemble, s.t_factor, s.t_solve, (double)s.nnz_L, s.flops, s.cholmod_peak_bytes / 1048576.0);
  if (en->fe->mss) {
    mf_fe3d_mss_stats ms;
    fe3d_mss_get_stats(en->fe, &ms);
    size_t l = strlen(line);
    snprintf(line + l, n > l ? n - l : 0, "; MSS: %d air elements, self-field %g, %ld staggered iterations in %d equilibria (max %d), "
             "%s, %d field solves on %d nodes, field %.2f s, mechanics %.2f s",
             en->air_elements, ms.self, ms.staggered_iters, ms.equilibria, ms.max_staggered,
             ms.aitken ? "Aitken's relaxation" : ms.restarts ? "quasi-Newton (restarted)" : "quasi-Newton", ms.field_solves,
             ms.field_nodes, ms.t_field, ms.t_mech);
  }
  return 0;
}

const mf_engine_ops mf_fe3d_ops = {
    .name = "fe3d",
    .label = "fe --dim 3",
    .title = "FE 3D",
    .accepts = fe3d_accepts,
    .effects = MF_EFFECT_BIT(MF_EFFECT_GRAVITY) | MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) |
               MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION) | MF_EFFECT_BIT(MF_EFFECT_SELF_FIELD),
    .always_on = MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) | MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION) |
                 MF_EFFECT_BIT(MF_EFFECT_SELF_FIELD),
    .create = fe3d_ops_create,
    .destroy = fe3d_ops_destroy,
    .solve = fe3d_ops_solve,
    .n_creases = fe3d_ops_n_creases,
    .n_state = fe3d_ops_n_state,
    .has_force = fe3d_ops_has_force,
    .get_param = fe3d_ops_get_param,
    .set_param = fe3d_ops_set_param,
    .shape = fe3d_ops_shape,
    .fields3d = fe3d_ops_fields,
    .summary = fe3d_ops_summary,
};

/* ---------------------------------------------------------------- sheets: `--engine fe` on a crease pattern */

static int fe3d_sheet_accepts(const mf_pattern *p, const mf_model_options *o, char *why, size_t n) {
  const char *src = mf_pattern_source(p);
  if (!mf_pattern_sheet(p)) {
    snprintf(why, n, "%s: the 3D FE engine of sheets takes a pattern with a <sheet>", src);
    return 0;
  }
  return accepts_3d(p, o, "a sheet", why, n);
}

static int fe3d_ops_coords(const void *impl, const mf_result *r, int row, double *xyz) {
  const fe3d_engine *en = impl;
  MF_CHECK(r->n_state == en->fe->n_state, MF_ERR_USAGE, "mf_model_sheet_coords: the result has %d unknowns per row, the model %d",
           r->n_state, en->fe->n_state);
  fe3d_sheet_vertices(en->fe, r->state + (size_t)row * (size_t)r->n_state, xyz);
  return 0;
}
static int fe3d_ops_n_vertices(const void *impl) { return ((const fe3d_engine *)impl)->fe->n_vert; }
static const struct mf_sheet *fe3d_ops_sheet(const void *impl) { return mf_pattern_sheet(((const fe3d_engine *)impl)->p); }

const mf_engine_ops mf_fe3d_sheet_ops = {
    .name = "fe3d-sheet",
    .label = "fe (a sheet)",
    .title = "FE 3D",
    .accepts = fe3d_sheet_accepts,
    .effects = MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) | MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION),
    .always_on = MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) | MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION),
    .create = fe3d_ops_create,
    .destroy = fe3d_ops_destroy,
    .solve = fe3d_ops_solve,
    .n_creases = fe3d_ops_n_creases,
    .n_state = fe3d_ops_n_state,
    .has_force = fe3d_ops_has_force,
    .get_param = fe3d_ops_get_param,
    .set_param = fe3d_ops_set_param,
    .sheet_coords = fe3d_ops_coords,
    .n_vertices = fe3d_ops_n_vertices,
    .sheet = fe3d_ops_sheet,
    .fields3d = fe3d_ops_fields,
    .summary = fe3d_ops_summary,
};
