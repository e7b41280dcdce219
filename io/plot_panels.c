/* Comparison panels: a recording (points with sd bars) against several model tables
 * (lines), one panel per observable, sharing the field axis and one legend strip.
 * Look (fonts, colours, ticks, markers) as io/plot.c, through the helpers of plot_util.h.
 * PNG or SVG by the extension of the output path; written atomically.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_io.h"

#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_util.h"

#define FIG_W 1400.0

/* ================================================================ axes */

/* Axis of a small panel: the step 1, 2 or 5 x 10^k with 4..max_ticks ticks whose frame
 * wastes the least room (a coarse step can leave most of an outer interval empty). */
static void panel_axis(double *lo, double *hi, double *step, int max_ticks) {
  static const double mult[] = {1, 2, 5};
  double r, base, best = -INFINITY, blo = 0, bhi = 0, bstep = 0;
  if (!(*hi > *lo)) {
    mf_plot_nice_axis(lo, hi, step, 6);
    return;
  }
  r = *hi - *lo;
  base = pow(10, floor(log10(r)) - 2);
  for (int e = 0; e < 4; ++e, base *= 10)
    for (int m = 0; m < 3; ++m) {
      double s = mult[m] * base, a = floor(*lo / s + 1e-9) * s, b = ceil(*hi / s - 1e-9) * s;
      int n = (int)lround((b - a) / s) + 1;
      double score = r / (b - a) - 0.025 * n;
      if (n < 4 || n > max_ticks || !(score > best)) continue;
      best = score; blo = a; bhi = b; bstep = s;
    }
  if (bstep > 0) { *lo = blo; *hi = bhi; *step = bstep; }
  else mf_plot_nice_axis(lo, hi, step, 6);
}

/* ================================================================ panels */

/* Models: the palette of io/plot.c (mf_plot_palette: blue, red, green, ...), each with its own dash. */
static void model_dash(cairo_t *cr, int i) {
  static const double dashed[] = {11, 6}, dashdot[] = {12, 5, 2.5, 5}, dotted[] = {2.5, 5}, longd[] = {20, 6};
  cairo_set_line_cap(cr, (i % 5) == 3 ? CAIRO_LINE_CAP_ROUND : CAIRO_LINE_CAP_BUTT);
  switch (i % 5) {
    case 0: cairo_set_dash(cr, NULL, 0, 0); cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND); break;
    case 1: cairo_set_dash(cr, dashed, 2, 0); break;
    case 2: cairo_set_dash(cr, dashdot, 4, 0); break;
    case 3: cairo_set_dash(cr, dotted, 2, 0); break;
    default: cairo_set_dash(cr, longd, 2, 0); break;
  }
}

static const unsigned REC_COLOUR = 0x262626;
#define MODEL_LW 2.6
#define MARKER_R 5.2

typedef struct {
  int order;                   /* sort key: folds by number, then tip_x, tip_y, tip_angle, force */
  char name[MF_COLNAME_MAX];
  char heading[64], ylabel[64];
  int rc, rsd;                 /* recording column and its _sd, -1 when absent */
  int is_fold;
} panel;

static int panel_cmp(const void *a, const void *b) {
  const panel *x = (const panel *)a, *y = (const panel *)b;
  return (x->order > y->order) - (x->order < y->order);
}

/* Describe column `name` as a panel; 0 when it is not an observable. */
static int panel_kind(const char *name, panel *p) {
  static const struct { const char *name, *heading, *ylabel; } fixed[] = {
      {"tip_x_mm", "tip x", "tip x (mm)"},
      {"tip_y_mm", "tip y", "tip y (mm)"},
      {"tip_angle_deg", "tip angle", "tip angle (\xC2\xB0)"},
      {"force_mN", "reaction force", "force (mN)"}};
  int k = mf_plot_fold_number(name);
  memset(p, 0, sizeof *p);
  snprintf(p->name, sizeof p->name, "%s", name);
  if (k) {
    p->order = k;
    p->is_fold = 1;
    snprintf(p->heading, sizeof p->heading, "fold %d", k);
    snprintf(p->ylabel, sizeof p->ylabel, "fold angle (\xC2\xB0)");
    return 1;
  }
  for (int i = 0; i < 4; ++i)
    if (strcmp(name, fixed[i].name) == 0) {
      p->order = 1000000 + i;
      snprintf(p->heading, sizeof p->heading, "%s", fixed[i].heading);
      snprintf(p->ylabel, sizeof p->ylabel, "%s", fixed[i].ylabel);
      return 1;
    }
  return 0;
}

static const char *model_label(const char *const *labels, int i, char *buf, size_t cap) {
  if (labels && labels[i] && *labels[i]) return labels[i];
  snprintf(buf, cap, "model %d", i + 1);
  return buf;
}

static const char *legend_text(const char *const *labels, int e, int any_sd, char *buf, size_t cap) {
  if (e == 0) return any_sd ? "recording (\xC2\xB1 sd)" : "recording";
  return model_label(labels, e - 1, buf, cap);
}

#define LEGEND_SAMPLE 46.0
#define LEGEND_GAP 34.0

static double legend_entry_width(cairo_t *cr, const char *const *labels, int e, int any_sd) {
  char buf[64];
  return LEGEND_SAMPLE + 10 + mf_plot_text_width(cr, legend_text(labels, e, any_sd, buf, sizeof buf));
}

/* Draw entries [first, last) centred on one row at height y. */
static void legend_row(cairo_t *cr, const char *const *labels, int any_sd, int first, int last, double width,
                       double y) {
  char buf[64];
  double x = 0.5 * (FIG_W - width);
  for (int e = first; e < last; ++e) {
    double we = legend_entry_width(cr, labels, e, any_sd);
    if (e == 0) {
      double xm = x + LEGEND_SAMPLE / 2;
      mf_plot_set_rgb(cr, mf_rgb_hex(REC_COLOUR));
      if (any_sd) {
        cairo_set_line_width(cr, 1.4);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
        cairo_move_to(cr, xm, y - 10); cairo_line_to(cr, xm, y + 10);
        cairo_move_to(cr, xm - 4, y - 10); cairo_line_to(cr, xm + 4, y - 10);
        cairo_move_to(cr, xm - 4, y + 10); cairo_line_to(cr, xm + 4, y + 10);
        cairo_stroke(cr);
      }
      mf_plot_marker(cr, xm, y, MARKER_R, mf_rgb_hex(REC_COLOUR));
    } else {
      mf_plot_set_rgb(cr, mf_plot_palette(e - 1));
      cairo_set_line_width(cr, MODEL_LW);
      model_dash(cr, e - 1);
      cairo_move_to(cr, x, y); cairo_line_to(cr, x + LEGEND_SAMPLE, y);
      cairo_stroke(cr);
      cairo_set_dash(cr, NULL, 0, 0);
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    mf_plot_text(cr, x + LEGEND_SAMPLE + 10, y, legend_text(labels, e, any_sd, buf, sizeof buf), 0, 0.5);
    x += we + LEGEND_GAP;
  }
}

/* Legend strip: the recording, then the models, in rows of at most FIG_W - 120 centred
 * from y0 down; returns the number of rows (draw = 0 only measures). */
static int legend_strip(cairo_t *cr, const char *const *labels, int n_models, int any_sd, double y0, double row,
                        int draw) {
  int rows = 0, first = 0, n = n_models + 1;
  double width = 0, maxw = FIG_W - 120;
  mf_plot_font(cr, 17, 0, 0);
  for (int e = 0; e < n; ++e) {
    double we = legend_entry_width(cr, labels, e, any_sd);
    if (e > first && width + LEGEND_GAP + we > maxw) {
      if (draw) legend_row(cr, labels, any_sd, first, e, width, y0 + row * (rows + 0.5));
      ++rows;
      first = e;
      width = 0;
    }
    width += (e > first ? LEGEND_GAP : 0) + we;
  }
  if (draw) legend_row(cr, labels, any_sd, first, n, width, y0 + row * (rows + 0.5));
  return rows + 1;
}

int mf_plot_panels(const mf_table *rec, const mf_table *const *models, const char *const *labels, int n_models,
                   const char *title, const char *path) {
  int err = 0, np = 0, rb, bsd, ncols, nrows, any_sd = 0, legend_rows = 1;
  panel *p = NULL;
  int *mcol = NULL, *mb = NULL; /* [np * n_models] model column per panel; [n_models] B_mT */
  mf_canvas c;
  cairo_t *cr;
  double xlo = INFINITY, xhi = -INFINITY, xstep;
  double pw, ph, top, H, legend_row = 30;
  char buf[128];
  memset(&c, 0, sizeof c);
  MF_CHECK(path && *path, MF_ERR_USAGE, "mf_plot_panels: no output path");
  MF_CHECK(mf_canvas_ext_is(path, "svg") || mf_canvas_ext_is(path, "png"), MF_ERR_USAGE,
           "%s: cannot tell the picture type; use a .png or .svg name", path);
  MF_CHECK(rec != NULL, MF_ERR_USAGE, "%s: mf_plot_panels: no recording", path);
  MF_CHECK(n_models >= 0 && (n_models == 0 || models), MF_ERR_USAGE, "%s: mf_plot_panels: %d models but no model array",
           path, n_models);
  rb = mf_table_col(rec, "B_mT");
  MF_CHECK(rb >= 0, MF_ERR_INPUT, "%s: the recording has no B_mT column", path);
  bsd = mf_table_col(rec, "B_mT_sd");
  MF_MALLOC_GOTO(mb, n_models, int);
  for (int m = 0; m < n_models; ++m) {
    MF_CHECK_GOTO(models[m] != NULL, MF_ERR_USAGE, "%s: mf_plot_panels: model %d (%s) is NULL", path, m + 1,
                  model_label(labels, m, buf, sizeof buf));
    mb[m] = mf_table_col(models[m], "B_mT");
    MF_CHECK_GOTO(mb[m] >= 0, MF_ERR_INPUT, "%s: model %d (%s) has no B_mT column", path, m + 1,
                  model_label(labels, m, buf, sizeof buf));
  }

  /* panels: observables of the recording with at least one finite value at a finite field */
  MF_MALLOC_GOTO(p, rec->n_cols, panel);
  for (int j = 0; j < rec->n_cols; ++j) {
    int finite = 0;
    if (!panel_kind(rec->names[j], &p[np])) continue;
    for (int i = 0; i < rec->n_rows && !finite; ++i)
      finite = isfinite(mf_table_get(rec, i, j)) && isfinite(mf_table_get(rec, i, rb));
    if (!finite) continue;
    p[np].rc = j;
    p[np].rsd = mf_plot_sd_col(rec, rec->names[j]);
    ++np;
  }
  MF_CHECK_GOTO(np > 0, MF_ERR_INPUT,
                "%s: the recording has no fold<k>_deg, tip_x_mm, tip_y_mm, tip_angle_deg or force_mN column with a "
                "finite value",
                path);
  qsort(p, (size_t)np, sizeof *p, panel_cmp);
  MF_MALLOC_GOTO(mcol, np * n_models, int);
  for (int q = 0; q < np; ++q) {
    for (int m = 0; m < n_models; ++m) mcol[q * n_models + m] = mf_table_col(models[m], p[q].name);
    if (p[q].rsd >= 0)
      for (int i = 0; i < rec->n_rows; ++i) any_sd |= isfinite(mf_table_get(rec, i, p[q].rsd));
  }

  /* one field axis for all panels */
  for (int i = 0; i < rec->n_rows; ++i) {
    double b = mf_table_get(rec, i, rb), e = 0;
    if (!isfinite(b)) continue;
    if (bsd >= 0 && isfinite(mf_table_get(rec, i, bsd))) e = fabs(mf_table_get(rec, i, bsd));
    xlo = fmin(xlo, b - e); xhi = fmax(xhi, b + e);
  }
  for (int m = 0; m < n_models; ++m)
    for (int i = 0; i < models[m]->n_rows; ++i) {
      double b = mf_table_get(models[m], i, mb[m]);
      if (isfinite(b)) { xlo = fmin(xlo, b); xhi = fmax(xhi, b); }
    }
  if (xlo >= 0 && xhi > 0 && xlo < 0.25 * xhi) xlo = 0; /* a field sweep from (near) zero starts the axis at 0 */
  mf_plot_nice_axis(&xlo, &xhi, &xstep, 7);

  /* layout: title, legend strip, a grid of panels */
  ncols = np == 1 ? 1 : 2;
  nrows = (np + ncols - 1) / ncols;
  pw = FIG_W / ncols;
  ph = np == 1 ? 620 : 430;
  {
    cairo_surface_t *probe = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 8, 8);
    cairo_t *pc = cairo_create(probe);
    legend_rows = legend_strip(pc, labels, n_models, any_sd, 0, legend_row, 0);
    cairo_destroy(pc);
    cairo_surface_destroy(probe);
  }
  top = 70 + legend_rows * legend_row + 14;
  H = top + nrows * ph + 10;

  MF_CALL_GOTO(mf_canvas_open(&c, path, FIG_W, round(H), 0));
  cr = c.cr;
  mf_plot_font(cr, 24, 1, 0);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  mf_plot_text(cr, FIG_W / 2, 36, title ? title : "recording and models", 0.5, 0.5);
  legend_strip(cr, labels, n_models, any_sd, 62, legend_row, 1);
  cairo_set_source_rgb(cr, 0.8, 0.8, 0.8); /* rule under the legend */
  cairo_set_line_width(cr, 1);
  cairo_move_to(cr, 60, round(top - 8) + 0.5); cairo_line_to(cr, FIG_W - 60, round(top - 8) + 0.5);
  cairo_stroke(cr);

  for (int q = 0; q < np; ++q) {
    const panel *P = &p[q];
    int col = q % ncols, row = q / ncols, last_in_column = q + ncols >= np;
    double ox = col * pw, oy = top + row * ph;
    double L = ox + 100, R = ox + pw - 34, T = oy + 44, B = oy + ph - (last_in_column ? 84 : 50);
    double ylo = INFINITY, yhi = -INFINITY, ystep;

    for (int i = 0; i < rec->n_rows; ++i) {
      double b = mf_table_get(rec, i, rb), v = mf_table_get(rec, i, P->rc), e = 0;
      if (!isfinite(b) || !isfinite(v)) continue;
      if (P->rsd >= 0 && isfinite(mf_table_get(rec, i, P->rsd))) e = fabs(mf_table_get(rec, i, P->rsd));
      ylo = fmin(ylo, v - e); yhi = fmax(yhi, v + e);
    }
    for (int m = 0; m < n_models; ++m) {
      int mc = mcol[q * n_models + m];
      for (int i = 0; mc >= 0 && i < models[m]->n_rows; ++i) {
        double b = mf_table_get(models[m], i, mb[m]), v = mf_table_get(models[m], i, mc);
        if (isfinite(b) && isfinite(v)) { ylo = fmin(ylo, v); yhi = fmax(yhi, v); }
      }
    }
    if (P->is_fold) { ylo = fmin(ylo, 0); yhi = fmax(yhi, 0); } /* the flat state is the reference */
    {
      double pad = 0.03 * (yhi - ylo), lo = ylo - pad, hi = yhi + pad;
      ylo = (ylo >= 0 && lo < 0) ? 0 : lo; /* padding must not cross zero */
      yhi = (yhi <= 0 && hi > 0) ? 0 : hi;
    }
    panel_axis(&ylo, &yhi, &ystep, 9);

#define XS(v) (L + ((v) - xlo) / (xhi - xlo) * (R - L))
#define YS(v) (B - ((v) - ylo) / (yhi - ylo) * (B - T))
    /* grid, zero line, frame, ticks */
    mf_plot_axes ax = {L, T, R, B, xlo, xhi, xstep, ylo, yhi, ystep};
    mf_plot_axes_draw(cr, &ax);
    mf_plot_font(cr, 19, 0, 0);
    if (last_in_column) mf_plot_text(cr, 0.5 * (L + R), B + 56, "applied field B (mT)", 0.5, 0.5);
    cairo_save(cr);
    cairo_translate(cr, ox + 30, 0.5 * (T + B));
    cairo_rotate(cr, -MF_PI / 2);
    mf_plot_text(cr, 0, 0, P->ylabel, 0.5, 0.5);
    cairo_restore(cr);
    mf_plot_font(cr, 19, 1, 0); /* panel letter and heading */
    cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    if (np <= 26) {
      snprintf(buf, sizeof buf, "(%c)", 'a' + q);
      mf_plot_text(cr, L, T - 18, buf, 0, 0.5);
      mf_plot_font(cr, 19, 0, 0);
      mf_plot_text(cr, L + mf_plot_text_width(cr, buf) + 10, T - 18, P->heading, 0, 0.5);
    } else {
      mf_plot_text(cr, L, T - 18, P->heading, 0, 0.5);
    }

    /* models, clipped to the frame */
    cairo_save(cr);
    cairo_rectangle(cr, L, T, R - L, B - T);
    cairo_clip(cr);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (int m = 0; m < n_models; ++m) {
      int mc = mcol[q * n_models + m], pen = 0, npts = 0;
      const mf_table *t = models[m];
      if (mc < 0) continue; /* this model does not predict this observable */
      mf_plot_set_rgb(cr, mf_plot_palette(m));
      cairo_set_line_width(cr, MODEL_LW);
      model_dash(cr, m);
      for (int i = 0; i < t->n_rows; ++i) {
        double b = mf_table_get(t, i, mb[m]), v = mf_table_get(t, i, mc);
        if (!isfinite(b) || !isfinite(v)) { pen = 0; continue; }
        if (pen) cairo_line_to(cr, XS(b), YS(v)); else cairo_move_to(cr, XS(b), YS(v));
        pen = 1;
        ++npts;
      }
      cairo_stroke(cr);
      cairo_set_dash(cr, NULL, 0, 0);
      if (npts == 1) /* a single state: a line of one point is invisible, show it as a small square */
        for (int i = 0; i < t->n_rows; ++i) {
          double b = mf_table_get(t, i, mb[m]), v = mf_table_get(t, i, mc);
          if (!isfinite(b) || !isfinite(v)) continue;
          cairo_rectangle(cr, XS(b) - 4, YS(v) - 4, 8, 8);
          cairo_fill(cr);
        }
    }
    cairo_restore(cr);

    /* the recording on top, unclipped (all points lie inside the axis ranges) */
    for (int i = 0; i < rec->n_rows; ++i) {
      double b = mf_table_get(rec, i, rb), v = mf_table_get(rec, i, P->rc), x, y;
      mf_rgb rc = mf_rgb_hex(REC_COLOUR);
      if (!isfinite(b) || !isfinite(v)) continue;
      x = XS(b); y = YS(v);
      mf_plot_set_rgb(cr, rc);
      cairo_set_line_width(cr, 1.4);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      if (P->rsd >= 0 && isfinite(mf_table_get(rec, i, P->rsd))) {
        double e = fabs(mf_table_get(rec, i, P->rsd));
        cairo_move_to(cr, x, YS(v - e)); cairo_line_to(cr, x, YS(v + e));
        cairo_move_to(cr, x - 4, YS(v - e)); cairo_line_to(cr, x + 4, YS(v - e));
        cairo_move_to(cr, x - 4, YS(v + e)); cairo_line_to(cr, x + 4, YS(v + e));
        cairo_stroke(cr);
      }
      if (bsd >= 0 && isfinite(mf_table_get(rec, i, bsd))) {
        double e = fabs(mf_table_get(rec, i, bsd));
        cairo_move_to(cr, XS(b - e), y); cairo_line_to(cr, XS(b + e), y);
        cairo_stroke(cr);
      }
      mf_plot_marker(cr, x, y, MARKER_R, rc);
    }
#undef XS
#undef YS
  }

done:
  if (c.f || c.surface) {
    int e = mf_canvas_close(&c, path, err == 0);
    if (!err) err = e;
  }
  mf_free(p);
  mf_free(mcol);
  mf_free(mb);
  return err;
}
