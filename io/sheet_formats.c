/* Crease-pattern formats by extension, and templates for imported crease patterns
 * (mf_sheet_io.h; docs/sheet-format.md).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_io.h"
#include "mf_sheet_io.h"

#include <ctype.h>
#include <math.h>
#include <string.h>

static int ends_with(const char *s, const char *ext) {
  size_t n = strlen(s), m = strlen(ext);
  if (n <= m) return 0;
  for (size_t i = 0; i < m; ++i)
    if (tolower((unsigned char)s[n - m + i]) != ext[i]) return 0;
  return 1;
}

mf_pattern_format mf_pattern_format_of(const char *path) {
  if (!path) return MF_FORMAT_UNKNOWN;
  if (ends_with(path, ".xml")) return MF_FORMAT_XML;
  if (ends_with(path, ".fold")) return MF_FORMAT_FOLD;
  if (ends_with(path, ".svg")) return MF_FORMAT_SVG;
  return MF_FORMAT_UNKNOWN;
}

int mf_pattern_read_any(const char *path, mf_pattern **out) {
  switch (mf_pattern_format_of(path)) {
    case MF_FORMAT_FOLD: return mf_fold_read(path, out);
    case MF_FORMAT_SVG: return mf_svg_read(path, out);
    default: return mf_pattern_read(path, out);
  }
}

int mf_pattern_write_any(const mf_pattern *p, const char *path) {
  switch (mf_pattern_format_of(path)) {
    case MF_FORMAT_FOLD: return mf_fold_write(p, path);
    case MF_FORMAT_SVG: return mf_svg_write(p, path);
    case MF_FORMAT_XML: return mf_pattern_write(p, path);
    default:
      MF_FAIL(MF_ERR_USAGE, "%s: unknown extension (expected .xml, .fold or .svg)", path);
  }
}

int mf_sheet_apply_template(mf_pattern **pp, const mf_pattern *t) {
  int err = 0;
  mf_pattern *q = NULL;
  mf_sheet *s = NULL;
  MF_CHECK(pp && *pp && t, MF_ERR_USAGE, "mf_sheet_apply_template: NULL argument");
  const mf_pattern *p = *pp;
  const mf_sheet *ps = mf_pattern_sheet(p), *ts = mf_pattern_sheet(t);
  MF_CHECK(ps != NULL, MF_ERR_USAGE, "%s: a template applies to a sheet (this pattern is a strip)", mf_pattern_source(p));
  double mpu;
  const char *units = mf_pattern_units(p, &mpu);
  MF_CALL_GOTO(mf_pattern_create(&q));
  MF_CALL_GOTO(mf_pattern_set_source(q, mf_pattern_source(p)));
  MF_CALL_GOTO(mf_pattern_set_name(q, mf_pattern_name(t)[0] ? mf_pattern_name(t) : mf_pattern_name(p)));
  MF_CALL_GOTO(mf_pattern_set_units(q, units, mpu));
  for (int i = 0; i < mf_pattern_n_materials(t); ++i) MF_CALL_GOTO(mf_pattern_add_material(q, mf_pattern_material(t, i), NULL));
  /* the crease geometry of p, the rest of t */
  MF_CALL_GOTO(mf_sheet_create(&s));
  for (int i = 0; i < mf_sheet_n_vertices(ps); ++i) {
    double xy[2];
    MF_CALL_GOTO(mf_sheet_vertex(ps, i, xy));
    MF_CALL_GOTO(mf_sheet_add_vertex(s, xy[0], xy[1], mf_sheet_vertex_id(ps, i), mf_sheet_vertex_line(ps, i), NULL));
  }
  for (int i = 0; i < mf_sheet_n_edges(ps); ++i) MF_CALL_GOTO(mf_sheet_add_edge(s, mf_sheet_edge_get(ps, i), NULL));
  for (int k = 0; k < mf_sheet_n_fixed_vertices(ps); ++k) {
    int line = 0, v = mf_sheet_fixed_vertex(ps, k, &line);
    MF_CALL_GOTO(mf_sheet_fix_vertex(s, v, line));
  }
  if (ts) {
    MF_CALL_GOTO(mf_sheet_set_substrate(s, mf_sheet_thickness(ts), mf_sheet_material(ts), mf_sheet_line(ts)));
    MF_CALL_GOTO(mf_sheet_set_crease_width(s, mf_sheet_crease_width(ts)));
    for (int i = 0; i < mf_sheet_n_patches(ts); ++i) {
      mf_sheet_patch c = *mf_sheet_patch_get(ts, i);
      c.face = -1; /* located on the new faces */
      MF_CALL_GOTO(mf_sheet_add_patch(s, &c, NULL));
    }
  } else {
    const mf_strip *st = mf_pattern_strip(t);
    MF_CHECK_GOTO(st != NULL, MF_ERR_INPUT, "%s: the template has no strip or sheet", mf_pattern_source(t));
    MF_CALL_GOTO(mf_sheet_set_substrate(s, st->thickness, st->material, st->line));
    MF_CALL_GOTO(mf_sheet_set_crease_width(s, mf_sheet_crease_width(ps)));
  }
  MF_CALL_GOTO(mf_pattern_set_sheet(q, &s));
  const mf_field *f = mf_pattern_field(t);
  double d3[3] = {f->direction3[0], f->direction3[1], f->direction3[2]};
  if (!ts && f->direction3[0] == 0 && f->direction3[1] == 1 && f->direction3[2] == 0 && f->n_values == 0) d3[1] = 0, d3[2] = 1;
  MF_CALL_GOTO(mf_pattern_set_field3(q, d3, f->values, f->n_values, f->line));
  double g[3];
  int gline = 0;
  if (mf_pattern_gravity3(t, g, &gline)) MF_CALL_GOTO(mf_pattern_set_gravity3(q, g, gline));
  for (int i = 0; i < mf_pattern_n_effects(t); ++i) MF_CALL_GOTO(mf_pattern_add_effect(q, mf_pattern_effect(t, i)));
  MF_CALL_GOTO(mf_sheet_build(mf_pattern_sheet_mutable(q), mf_pattern_source(t)));
  MF_CALL_GOTO(mf_pattern_validate(q, MF_MIN_CREASE_DEFAULT));
  mf_pattern_destroy(pp);
  *pp = q;
  q = NULL;
done:
  mf_sheet_destroy(&s);
  mf_pattern_destroy(&q);
  return err;
}

/* ---- the drawing tolerance of imports ---- */

static double snap_abs, snap_rel; /* set by the command line before reading (mf_sheet_import_set_snap) */

int mf_sheet_import_set_snap(double abs_m, double rel) {
  MF_CHECK(isfinite(abs_m) && abs_m >= 0 && isfinite(rel) && rel >= 0 && rel < 1, MF_ERR_USAGE,
           "snap tolerance %g m / %g of the diagonal must be >= 0 (and the fraction < 1)", abs_m, rel);
  snap_abs = abs_m;
  snap_rel = rel;
  return 0;
}

double mf_sheet_import_snap(double diag) {
  if (snap_abs > 0) return snap_abs;
  return (snap_rel > 0 ? snap_rel : MF_SHEET_SNAP_REL) * diag;
}
