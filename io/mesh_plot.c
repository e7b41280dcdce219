/* Picture of a mesh with cairo: regions coloured, element edges drawn; three panels (the
 * whole model, the structure, a zoom on a crease) so the elements stay visible.
 * PNG or SVG by the extension; written atomically.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_mesh_io.h"

#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mf_io.h"
#include "plot_util.h"

#define W 1600.0
#define MARGIN 20.0

/* the written magnetization direction of region `name` (0 0: not magnetic); -1 when not known */
static int region_mdir(const char *name, const double *mdir, int n_mdir, double d[2]) {
  int i = -1;
  d[0] = d[1] = 0.0;
  if (strcmp(name, "substrate") == 0) i = 0;
  else if (sscanf(name, "mae:%d", &i) != 1) return 0;
  if (!mdir || i < 0 || i >= n_mdir) return i > 0 ? -1 : 0;
  d[0] = mdir[2 * i];
  d[1] = mdir[2 * i + 1];
  return 0;
}

static mf_rgb region_colour(const char *name, const double *mdir, int n_mdir, int *is_air) {
  double d[2];
  *is_air = 0;
  if (strcmp(name, "air") == 0) { *is_air = 1; return mf_rgb_hex(0xe4edf5); }
  if (region_mdir(name, mdir, n_mdir, d) < 0) return mf_rgb_hex(0xb07cc6);   /* magnetic, direction not given */
  return mf_plot_mag_colour(d[0], d[1]);
}

int mf_pattern_mag_dirs(const mf_pattern *p, double **out, int *n) {
  int np = mf_pattern_n_patches(p);
  const mf_strip *st = mf_pattern_strip(p);
  *out = NULL;
  *n = 0;
  if (!st) return 0;                                           /* not a strip: no directions */
  double *d = mf_calloc((size_t)(2 * (np + 1)), sizeof *d);
  MF_CHECK(d != NULL, MF_ERR_MEMORY, "out of memory");
  const mf_material *sm = mf_pattern_material(p, st->material);
  if (np == 0 && sm && sm->remanence > 0) { d[0] = st->magnetization[0]; d[1] = st->magnetization[1]; }
  for (int i = 0; i < np; ++i) {
    const mf_patch *q = mf_pattern_patch(p, i);
    const mf_material *pm = mf_pattern_material(p, q->material);
    if (pm && pm->remanence > 0) { d[2 * (i + 1)] = q->magnetization[0]; d[2 * (i + 1) + 1] = q->magnetization[1]; }
  }
  *out = d;
  *n = np + 1;
  return 0;
}

typedef struct {
  double px, py, pw, ph;   /* panel in pixels */
  double wx0, wy0, wx1, wy1; /* window in m */
  double s, ox, oy;        /* pixel = o + s * (x - wx0), y flipped */
} view;

static void view_fit(view *v) {
  double sx = v->pw / (v->wx1 - v->wx0), sy = v->ph / (v->wy1 - v->wy0);
  v->s = sx < sy ? sx : sy;
  v->ox = v->px + 0.5 * (v->pw - v->s * (v->wx1 - v->wx0));
  v->oy = v->py + 0.5 * (v->ph + v->s * (v->wy1 - v->wy0));
}
static double X(const view *v, double x) { return v->ox + v->s * (x - v->wx0); }
static double Y(const view *v, double y) { return v->oy - v->s * (y - v->wy0); }

/* Element outline through its corners (edges are straight). */
static void elem_path(cairo_t *cr, const view *v, const mf_mesh_data *d, int e) {
  const int *c = d->elem_node + d->elem_start[e];
  int nc = mf_elem_n_corners(d->elem_type[e]);
  for (int i = 0; i < nc; ++i) {
    const double *p = d->xy + 2 * c[i];
    if (i == 0) cairo_move_to(cr, X(v, p[0]), Y(v, p[1]));
    else cairo_line_to(cr, X(v, p[0]), Y(v, p[1]));
  }
  cairo_close_path(cr);
}

static void draw_panel(cairo_t *cr, const view *v, const mf_mesh_data *d, const double *mdir, int n_mdir,
                       int end_support, const char *label, int midpoints) {
  cairo_save(cr);
  cairo_rectangle(cr, v->px, v->py, v->pw, v->ph);
  cairo_clip(cr);
  double line = v->s * 1e-3 > 40 ? 0.9 : v->s * 1e-3 > 8 ? 0.5 : 0.3;
  for (int pass = 0; pass < 2; ++pass) /* air first, structure on top */
    for (int e = 0; e < d->n_elements; ++e) {
      int air;
      mf_rgb c = region_colour(d->region_name[d->elem_region[e]], mdir, n_mdir, &air);
      if (air != (pass == 0)) continue;
      const int *n = d->elem_node + d->elem_start[e];
      double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
      for (int k = 0; k < mf_elem_n_corners(d->elem_type[e]); ++k) {
        const double *p = d->xy + 2 * n[k];
        bx0 = fmin(bx0, p[0]); bx1 = fmax(bx1, p[0]); by0 = fmin(by0, p[1]); by1 = fmax(by1, p[1]);
      }
      if (bx1 < v->wx0 || bx0 > v->wx1 || by1 < v->wy0 || by0 > v->wy1) continue;
      elem_path(cr, v, d, e);
      mf_plot_set_rgb(cr, c);
      cairo_fill_preserve(cr);
      cairo_set_source_rgba(cr, 0.15, 0.15, 0.2, air ? 0.55 : 0.8);
      cairo_set_line_width(cr, line);
      cairo_stroke(cr);
      if (midpoints && mf_elem_n_nodes(d->elem_type[e]) > mf_elem_n_corners(d->elem_type[e])) {
        cairo_set_source_rgba(cr, 0.1, 0.1, 0.1, 0.7);
        for (int k = mf_elem_n_corners(d->elem_type[e]); k < mf_elem_n_nodes(d->elem_type[e]); ++k) {
          const double *p = d->xy + 2 * n[k];
          cairo_arc(cr, X(v, p[0]), Y(v, p[1]), 1.3, 0, 2 * MF_PI);
          cairo_fill(cr);
        }
      }
    }
  /* interfaces and supports */
  for (int i = 0; i < d->n_edges; ++i) {
    const char *g = d->group_name[d->edge_group[i]];
    int itf = strncmp(g, "interface:", 10) == 0, sup = strcmp(g, "clamp") == 0 || (end_support && strcmp(g, "end") == 0);
    if (sup) mf_plot_note(strcmp(g, "clamp") == 0 ? "clamp" : "end support");
    if (!itf && !sup) continue;
    const double *a = d->xy + 2 * d->edge_node[3 * i], *b = d->xy + 2 * d->edge_node[3 * i + 1];
    cairo_move_to(cr, X(v, a[0]), Y(v, a[1]));
    cairo_line_to(cr, X(v, b[0]), Y(v, b[1]));
    if (sup) cairo_set_source_rgb(cr, 0.1, 0.6, 0.2); else cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    cairo_set_line_width(cr, sup ? 3 * line + 1 : 2 * line + 0.3);
    cairo_stroke(cr);
  }
  cairo_restore(cr);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, v->px + 0.5, v->py + 0.5, v->pw - 1, v->ph - 1);
  cairo_stroke(cr);
  /* label and scale bar */
  cairo_set_font_size(cr, 14);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, v->px + 6, v->py - 6);
  cairo_show_text(cr, label);
  double span = (v->wx1 - v->wx0) * 1e3, bar = pow(10, floor(log10(span / 4)));
  if (bar * 5 < span / 4) bar *= 5; else if (bar * 2 < span / 4) bar *= 2;
  double bx = v->px + v->pw - 20 - bar * 1e-3 * v->s, by = v->py + v->ph - 12;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 3);
  cairo_move_to(cr, bx, by);
  cairo_line_to(cr, bx + bar * 1e-3 * v->s, by);
  cairo_stroke(cr);
  char buf[64];
  snprintf(buf, sizeof buf, "%g mm", bar);
  cairo_set_font_size(cr, 12);
  cairo_move_to(cr, bx, by - 5);
  cairo_show_text(cr, buf);
}

int mf_mesh_plot(const mf_mesh *m, const double *mdir, int n_mdir, int end_support, const char *title, const char *path) {
  int err = 0;
  mf_canvas cv;
  cairo_t *cr = NULL;
  mf_mesh_data d;
  memset(&cv, 0, sizeof cv);
  MF_CHECK(m && path, MF_ERR_USAGE, "mf_mesh_plot: no mesh or path");
  MF_CHECK(mf_canvas_ext_is(path, "svg") || mf_canvas_ext_is(path, "png"), MF_ERR_USAGE,
           "%s: cannot tell the picture type; use a .png or .svg name", path);
  mf_mesh_view(m, &d);
  MF_CHECK(d.n_elements > 0, MF_ERR_INPUT, "%s: the mesh has no elements to draw", path);
  /* bounding boxes of the model and of the structure */
  double mx0 = 1e300, mx1 = -1e300, my0 = 1e300, my1 = -1e300, sx0 = 1e300, sx1 = -1e300, sy0 = 1e300, sy1 = -1e300;
  for (int e = 0; e < d.n_elements; ++e) {
    int air = strcmp(d.region_name[d.elem_region[e]], "air") == 0;
    for (int k = d.elem_start[e]; k < d.elem_start[e + 1]; ++k) {
      const double *p = d.xy + 2 * d.elem_node[k];
      mx0 = fmin(mx0, p[0]); mx1 = fmax(mx1, p[0]); my0 = fmin(my0, p[1]); my1 = fmax(my1, p[1]);
      if (!air) { sx0 = fmin(sx0, p[0]); sx1 = fmax(sx1, p[0]); sy0 = fmin(sy0, p[1]); sy1 = fmax(sy1, p[1]); }
    }
  }
  if (sx0 > sx1) { sx0 = mx0; sx1 = mx1; sy0 = my0; sy1 = my1; }
  double sh = sy1 - sy0, sw = sx1 - sx0;
  /* zoom: centred on crease 2 (between the first two patches), else crease 1, else the start */
  double zc = sx0 + fmin(sw, 4 * sh) / 2;
  const char *zname = "start of the structure";
  for (int pass = 0; pass < 2; ++pass) {
    int pc = mf_mesh_find_piece(m, pass == 0 ? "crease:2" : "crease:1");
    if (pc < 0) continue;
    double a = 1e300, b = -1e300;
    for (int e = 0; e < d.n_elements; ++e)
      if (d.elem_piece[e] == pc)
        for (int k = d.elem_start[e]; k < d.elem_start[e + 1]; ++k) {
          a = fmin(a, d.xy[2 * d.elem_node[k]]);
          b = fmax(b, d.xy[2 * d.elem_node[k]]);
        }
    if (a <= b) { zc = 0.5 * (a + b); zname = pass == 0 ? "crease 2" : "crease 1"; break; }
  }
  double zh = sh * 1.6, zw = zh * 4;
  if (zw > sw + sh) zw = sw + sh;
  if (zc - zw / 2 < sx0 - 0.5 * sh) zc = sx0 - 0.5 * sh + zw / 2; /* keep the zoom on the model */
  if (zc + zw / 2 > sx1 + 0.5 * sh) zc = sx1 + 0.5 * sh - zw / 2;
  double pw = W - 2 * MARGIN;
  view v1 = {MARGIN, 0, pw, 0, mx0, my0, mx1, my1, 0, 0, 0};
  v1.ph = fmin(360, pw * (my1 - my0) / (mx1 - mx0));
  view v2 = {MARGIN, 0, pw, 0, sx0 - 0.03 * sw, sy0 - 0.5 * sh, sx1 + 0.03 * sw, sy1 + 0.5 * sh, 0, 0, 0};
  v2.ph = fmin(300, pw * (v2.wy1 - v2.wy0) / (v2.wx1 - v2.wx0));
  view v3 = {MARGIN, 0, pw, 0, zc - zw / 2, sy0 - 0.3 * sh, zc + zw / 2, sy1 + 0.3 * sh, 0, 0, 0};
  v3.ph = fmin(560, pw * (v3.wy1 - v3.wy0) / (v3.wx1 - v3.wx0));
  double top = title ? 56 : 30;
  v1.py = top;
  v2.py = v1.py + v1.ph + 34;
  v3.py = v2.py + v2.ph + 34;
  double H = v3.py + v3.ph + 40;
  view_fit(&v1);
  view_fit(&v2);
  view_fit(&v3);

  MF_CALL_GOTO(mf_canvas_open(&cv, path, W, H, MF_CANVAS_PLAIN));
  cr = cv.cr;
  if (title) {
    cairo_set_font_size(cr, 18);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, MARGIN, 28);
    cairo_show_text(cr, title);
  }
  char l1[160], l2[160], l3[200];
  snprintf(l1, sizeof l1, "whole model: %.1f x %.1f mm, %d elements, %d nodes", (mx1 - mx0) * 1e3, (my1 - my0) * 1e3,
           d.n_elements, d.n_nodes);
  snprintf(l2, sizeof l2, "structure: %.1f x %.2f mm", sw * 1e3, sh * 1e3);
  snprintf(l3, sizeof l3, "zoom on %s (dots: mid-side nodes; black: magnetic interfaces; green: supports)", zname);
  draw_panel(cr, &v1, &d, mdir, n_mdir, end_support, l1, 0);
  draw_panel(cr, &v2, &d, mdir, n_mdir, end_support, l2, 0);
  draw_panel(cr, &v3, &d, mdir, n_mdir, end_support, l3, 1);
  /* legend: air, non-magnetic material, the magnetization key of every picture */
  {
    double lx = MARGIN, ly = H - 14;
    int has_air = 0, has_plain = 0, has_unknown = 0;
    double dirs[2 * 64];
    int nd = 0;
    for (int r = 0; r < d.n_regions; ++r) {
      double dd[2];
      if (strcmp(d.region_name[r], "air") == 0) { has_air = 1; continue; }
      if (region_mdir(d.region_name[r], mdir, n_mdir, dd) < 0) { has_unknown = 1; continue; }
      if (dd[0] == 0.0 && dd[1] == 0.0) has_plain = 1;
      else if (nd < 64) { dirs[2 * nd] = dd[0]; dirs[2 * nd + 1] = dd[1]; ++nd; }
    }
    const char *lbl[3] = {"air", "not magnetic", "magnetic (direction not given)"};
    mf_rgb col[3] = {mf_rgb_hex(0xe4edf5), mf_plot_nonmagnetic(), mf_rgb_hex(0xb07cc6)};
    int on[3] = {has_air, has_plain, has_unknown};
    mf_plot_font(cr, 13, 0, 0);
    for (int k = 0; k < 3; ++k) {
      if (!on[k]) continue;
      cairo_rectangle(cr, lx, ly - 7, 20, 14);
      mf_plot_set_rgb(cr, col[k]);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
      mf_plot_text(cr, lx + 26, ly, lbl[k], 0, 0.5);
      lx += 26 + mf_plot_text_width(cr, lbl[k]) + 20;
    }
    mf_plot_mag_key(cr, lx, ly, 13, dirs, nd);
  }
  cairo_status_t st = cairo_status(cr); /* drawing errors: MF_ERR_IO here (mf_canvas_close says MF_ERR_INTERNAL) */
  MF_CHECK_GOTO(st == CAIRO_STATUS_SUCCESS, MF_ERR_IO, "%s: cannot write the picture: %s", path, cairo_status_to_string(st));
done:
  if (cv.f || cv.surface) {
    int e = mf_canvas_close(&cv, path, err == 0);
    if (!err) err = e;
  }
  return err;
}
