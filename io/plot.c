/* Pictures with cairo: fold angle vs field, and deformed strips. PNG or SVG by the
 * extension of the output path; written through mf_atomic_open, so never half-written.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_io.h"

#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_util.h"

#define FIG_W 1200.0
#define FIG_H 800.0

/* ================================================================ drawing helpers */


/* ================================================================ fold plot */

typedef struct {
  int k;              /* crease number, 0 for tip/force series */
  char name[MF_COLNAME_MAX];
  char label[64];
  int sc, ssd, rc, rsd; /* columns in sim / rec (value, _sd), -1 when absent */
  int mountain;       /* a fold that goes negative (mountain): drawn dashed */
} series;

static int series_cmp(const void *a, const void *b) {
  const series *x = (const series *)a, *y = (const series *)b;
  return (x->k > y->k) - (x->k < y->k);
}

static mf_rgb series_colour(int i, int n) {
  if (n <= 10) return mf_plot_palette(i);
  return mf_plot_hsl(240.0 - 300.0 * i / (n - 1), 0.7, 0.45); /* many creases: a gradient along the strip */
}

static void add_series(series *s, int *n, const mf_table *sim, const mf_table *rec, const char *name, int k,
                       const char *label) {
  for (int i = 0; i < *n; ++i)
    if (strcmp(s[i].name, name) == 0) return;
  series *e = &s[*n];
  memset(e, 0, sizeof *e);
  e->k = k;
  snprintf(e->name, sizeof e->name, "%s", name);
  snprintf(e->label, sizeof e->label, "%s", label);
  e->sc = sim ? mf_table_col(sim, name) : -1;
  e->ssd = mf_plot_sd_col(sim, name);
  e->rc = rec ? mf_table_col(rec, name) : -1;
  e->rsd = mf_plot_sd_col(rec, name);
  if (e->sc >= 0 || e->rc >= 0) ++*n;
}

int mf_plot_folds(const mf_table *sim, const mf_table *rec, const char *title, const char *path) {
  return mf_plot_folds_path(sim, rec, NULL, title, path);
}

int mf_plot_folds_path(const mf_table *sim, const mf_table *rec, const int *n_negative, const char *title,
                       const char *path) {
  int err = 0, ns = 0, cap = 0, mode = 0; /* mode 0 folds, 1 tip, 2 force, 3 tip angle */
  series *s = NULL;
  mf_canvas c;
  cairo_t *cr;
  const mf_table *tabs[2] = {sim, rec};
  int bcol[2] = {-1, -1};
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY, xstep, ystep;
  double L = 105, T = 78, R, B = FIG_H - 88, legend_w = 0;
  int any_limit = 0;
  char buf[128];
  static const char *ylabel[] = {"fold angle (\xC2\xB0)", "tip position (mm)", "reaction force (mN)",
                                 "tip angle (\xC2\xB0)"};
  memset(&c, 0, sizeof c);
  MF_CHECK(sim || rec, MF_ERR_USAGE, "%s: mf_plot_folds: nothing to plot (no tables)", path ? path : "(null)");
  for (int t = 0; t < 2; ++t) {
    if (!tabs[t]) continue;
    bcol[t] = mf_table_col(tabs[t], "B_mT");
    MF_CHECK(bcol[t] >= 0, MF_ERR_INPUT, "%s: the %s table has no B_mT column", path ? path : "(null)",
             t ? "recording" : "simulation");
    cap += tabs[t]->n_cols;
  }
  MF_MALLOC_GOTO(s, cap + 4, series);
  for (int t = 0; t < 2; ++t)
    for (int j = 0; tabs[t] && j < tabs[t]->n_cols; ++j) {
      int k = mf_plot_fold_number(tabs[t]->names[j]);
      if (k) {
        snprintf(buf, sizeof buf, "fold %d", k);
        add_series(s, &ns, sim, rec, tabs[t]->names[j], k, buf);
      }
    }
  if (!ns) {
    mode = 1;
    add_series(s, &ns, sim, rec, "tip_x_mm", 1, "tip x");
    add_series(s, &ns, sim, rec, "tip_y_mm", 2, "tip y");
  }
  if (!ns) { mode = 2; add_series(s, &ns, sim, rec, "force_mN", 1, "force"); }
  if (!ns) { mode = 3; add_series(s, &ns, sim, rec, "tip_angle_deg", 1, "tip angle"); }
  MF_CHECK_GOTO(ns > 0, MF_ERR_INPUT, "%s: no fold<k>_deg, tip_x_mm, tip_y_mm, force_mN or tip_angle_deg column to plot",
                path);
  qsort(s, (size_t)ns, sizeof *s, series_cmp);
  /* mountain or valley: the sign of the fold's largest magnitude (the table carries no labels) */
  for (int q = 0; mode == 0 && q < ns; ++q) {
    double big = 0.0;
    for (int t = 0; t < 2; ++t) {
      int col = t ? s[q].rc : s[q].sc;
      for (int i = 0; tabs[t] && col >= 0 && i < tabs[t]->n_rows; ++i) {
        double v = mf_table_get(tabs[t], i, col);
        if (isfinite(v) && fabs(v) > fabs(big)) big = v;
      }
    }
    s[q].mountain = big < 0;
    if (s[q].mountain) {
      snprintf(buf, sizeof buf, "dashed %s", s[q].label);
      mf_plot_note(buf);
    }
  }

  /* data ranges */
  for (int t = 0; t < 2; ++t) {
    const mf_table *tb = tabs[t];
    for (int i = 0; tb && i < tb->n_rows; ++i) {
      double b = mf_table_get(tb, i, bcol[t]);
      if (!isfinite(b)) continue;
      xlo = fmin(xlo, b); xhi = fmax(xhi, b);
      for (int q = 0; q < ns; ++q) {
        int col = t ? s[q].rc : s[q].sc, sd = t ? s[q].rsd : s[q].ssd;
        double v, e = 0;
        if (col < 0) continue;
        v = mf_table_get(tb, i, col);
        if (!isfinite(v)) continue;
        if (sd >= 0 && isfinite(mf_table_get(tb, i, sd))) e = fabs(mf_table_get(tb, i, sd));
        ylo = fmin(ylo, v - e); yhi = fmax(yhi, v + e);
      }
    }
  }
  if (!isfinite(xlo)) { xlo = 0; xhi = 1; }
  if (!isfinite(ylo)) { ylo = 0; yhi = 1; }
  if (mode == 0) { ylo = fmin(ylo, 0); yhi = fmax(yhi, 0); } /* the flat state is the reference */
  {
    double pad = 0.04 * (yhi - ylo), lo = ylo - pad, hi = yhi + pad;
    ylo = (ylo >= 0 && lo < 0) ? 0 : lo; /* padding must not cross zero */
    yhi = (yhi <= 0 && hi > 0) ? 0 : hi;
  }
  mf_plot_nice_axis(&xlo, &xhi, &xstep, 7);
  mf_plot_nice_axis(&ylo, &yhi, &ystep, 7);

  MF_CALL_GOTO(mf_canvas_open(&c, path, FIG_W, FIG_H, 0));
  cr = c.cr;

  /* legend width decides the plot width */
  mf_plot_font(cr, 17, 0, 0);
  for (int q = 0; q < ns && q < 16; ++q) legend_w = fmax(legend_w, mf_plot_text_width(cr, s[q].label));
  legend_w = fmax(legend_w, mf_plot_text_width(cr, "simulation"));
  legend_w += 80;
  legend_w = fmax(legend_w, mf_plot_text_width(cr, "dashed: mountain (\xE2\x88\x92)") + 30);
  if (ns > 20) legend_w = fmax(legend_w, mf_plot_text_width(cr, "19 of 999 listed, all drawn") + 30);
  R = FIG_W - legend_w - 45;

#define XS(v) (L + ((v) - xlo) / (xhi - xlo) * (R - L))
#define YS(v) (B - ((v) - ylo) / (yhi - ylo) * (B - T))
  /* grid, zero line, frame, ticks */
  mf_plot_axes ax = {L, T, R, B, xlo, xhi, xstep, ylo, yhi, ystep};
  mf_plot_axes_draw(cr, &ax);
  if (mode == 0) {
    mf_plot_font(cr, 15, 0, 1);
    cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
    if (yhi > 0) mf_plot_text(cr, L + 12, T + 14, "valley (+)", 0, 0.5);
    if (ylo < 0) mf_plot_text(cr, L + 12, B - 14, "mountain (\xE2\x88\x92)", 0, 0.5);
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  mf_plot_font(cr, 19, 0, 0);
  mf_plot_text(cr, 0.5 * (L + R), B + 56, "applied field B (mT)", 0.5, 0.5);
  cairo_save(cr);
  cairo_translate(cr, 30, 0.5 * (T + B));
  cairo_rotate(cr, -MF_PI / 2);
  mf_plot_text(cr, 0, 0, ylabel[mode], 0.5, 0.5);
  cairo_restore(cr);
  mf_plot_font(cr, 24, 1, 0);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  mf_plot_text(cr, 0.5 * (L + R), 38,
               title ? title : (mode == 0 ? "fold angles vs applied field" : "response vs applied field"), 0.5, 0.5);

  /* data, clipped to the frame */
  cairo_save(cr);
  cairo_rectangle(cr, L, T, R - L, B - T);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (int q = 0; sim && q < ns; ++q) {
    int pen = 0;
    if (s[q].sc < 0) continue;
    if (s[q].ssd >= 0) { /* a band of +-sd about the simulated curve is rare; draw it lightly */
      mf_rgb lc = mf_rgb_mix(series_colour(q, ns), mf_rgb_hex(0xffffff), 0.75);
      for (int i = 0; i < sim->n_rows; ++i) {
        double b = mf_table_get(sim, i, bcol[0]), v = mf_table_get(sim, i, s[q].sc), e = mf_table_get(sim, i, s[q].ssd);
        if (!isfinite(b) || !isfinite(v) || !isfinite(e)) continue;
        mf_plot_set_rgb(cr, lc);
        cairo_set_line_width(cr, 6);
        cairo_move_to(cr, XS(b), YS(v - e)); cairo_line_to(cr, XS(b), YS(v + e));
        cairo_stroke(cr);
      }
    }
    /* stable stretches: solid (valley) or dashed (mountain); unstable ones (either end unstable): dotted, light */
    double px = 0, py = 0;
    int style = -1;
    for (int i = 0; i < sim->n_rows; ++i) {
      double b = mf_table_get(sim, i, bcol[0]), v = mf_table_get(sim, i, s[q].sc);
      if (!isfinite(b) || !isfinite(v)) { pen = 0; continue; }
      if (pen) {
        int st = n_negative && (n_negative[i] > 0 || n_negative[i - 1] > 0);
        if (st != style) {
          if (style >= 0) cairo_stroke(cr);
          double dash[2] = {9.0, 6.0}, dot[2] = {1.5, 5.0};
          if (st) {
            mf_plot_set_rgb(cr, mf_rgb_mix(series_colour(q, ns), mf_rgb_hex(0xffffff), 0.35));
            cairo_set_line_width(cr, 2.0);
            cairo_set_dash(cr, dot, 2, 0.0);
            mf_plot_note("unstable branch");
          } else {
            mf_plot_set_rgb(cr, series_colour(q, ns));
            cairo_set_line_width(cr, 2.6);
            cairo_set_dash(cr, dash, s[q].mountain ? 2 : 0, 0.0);
          }
          style = st;
          cairo_move_to(cr, px, py);
        }
        cairo_line_to(cr, XS(b), YS(v));
      }
      px = XS(b);
      py = YS(v);
      pen = 1;
    }
    if (style >= 0) cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0.0);
    /* limit points: B turns back along the path */
    for (int i = 1; i + 1 < sim->n_rows; ++i) {
      double b0 = mf_table_get(sim, i - 1, bcol[0]), b = mf_table_get(sim, i, bcol[0]), b1 = mf_table_get(sim, i + 1, bcol[0]);
      double v = mf_table_get(sim, i, s[q].sc);
      if (!isfinite(b0) || !isfinite(b) || !isfinite(b1) || !isfinite(v) || !((b - b0) * (b1 - b) < 0)) continue;
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_new_path(cr);
      cairo_arc(cr, XS(b), YS(v), 6.5, 0, 2 * MF_PI);
      cairo_fill_preserve(cr);
      mf_plot_set_rgb(cr, series_colour(q, ns));
      cairo_set_line_width(cr, 2.2);
      cairo_stroke(cr);
      any_limit = 1;
      mf_plot_note("limit point");
    }
  }
  cairo_restore(cr); /* the markers lie inside the axis ranges: unclipped, so none is cut in half */
  for (int q = 0; rec && q < ns; ++q) {
    int bsd = mf_table_col(rec, "B_mT_sd");
    mf_rgb col = series_colour(q, ns);
    if (s[q].rc < 0) continue;
    for (int i = 0; i < rec->n_rows; ++i) {
      double b = mf_table_get(rec, i, bcol[1]), v = mf_table_get(rec, i, s[q].rc), x, y;
      if (!isfinite(b) || !isfinite(v)) continue;
      x = XS(b); y = YS(v);
      mf_plot_set_rgb(cr, mf_rgb_mix(col, mf_rgb_hex(0x000000), 0.2));
      cairo_set_line_width(cr, 1.4);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      if (s[q].rsd >= 0 && isfinite(mf_table_get(rec, i, s[q].rsd))) {
        double e = fabs(mf_table_get(rec, i, s[q].rsd));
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
      mf_plot_marker(cr, x, y, 5.2, col);
    }
  }
#undef XS
#undef YS

  { /* legend */
    int shown = ns, both = sim && rec;
    double lx = R + 22, ly = T, row = 27, h;
    int any_sim = 0, any_rec = 0;
    for (int q = 0; q < ns; ++q) { any_sim |= s[q].sc >= 0; any_rec |= s[q].rc >= 0; }
    both = both && any_sim && any_rec;
    int any_m = 0, any_u = strstr(mf_plot_notes(), "unstable branch") != NULL;
    for (int q = 0; q < ns; ++q) any_m |= s[q].mountain;
    if (shown > 20) shown = 19;
    int extra = any_m + any_u + any_limit;
    h = row * (shown + (shown < ns) + extra + (both ? 2.6 : 0)) + 18;
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_rectangle(cr, lx, ly, legend_w, h);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    mf_plot_font(cr, 17, 0, 0);
    for (int e = 0; e < shown; ++e) { /* too many to list: evenly spaced ones, first and last included */
      int q = shown < ns ? (int)lround((double)e * (ns - 1) / (shown - 1)) : e;
      double y = ly + 9 + row * (e + 0.5);
      mf_rgb col = series_colour(q, ns);
      if (s[q].sc >= 0) {
        double dash[2] = {9.0, 6.0};
        mf_plot_set_rgb(cr, col);
        cairo_set_line_width(cr, 2.6);
        cairo_set_dash(cr, dash, s[q].mountain ? 2 : 0, 0.0);
        cairo_move_to(cr, lx + 12, y); cairo_line_to(cr, lx + 50, y);
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0.0);
      }
      snprintf(buf, sizeof buf, "legend %s", s[q].label);
      mf_plot_note(buf);
      if (s[q].rc >= 0) mf_plot_marker(cr, lx + 31, y, 5.2, col);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      mf_plot_text(cr, lx + 62, y, s[q].label, 0, 0.5);
    }
    if (shown < ns) {
      snprintf(buf, sizeof buf, "%d of %d listed, all drawn", shown, ns);
      cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
      mf_plot_text(cr, lx + 12, ly + 9 + row * (shown + 0.5), buf, 0, 0.5);
    }
    {
      int r0 = shown + (shown < ns);
      cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
      if (any_m) mf_plot_text(cr, lx + 12, ly + 9 + row * (r0++ + 0.5), "dashed: mountain (\xE2\x88\x92)", 0, 0.5);
      if (any_u) {
        double y = ly + 9 + row * (r0++ + 0.5), dot[2] = {1.5, 5.0};
        cairo_set_line_width(cr, 2.0);
        cairo_set_dash(cr, dot, 2, 0.0);
        cairo_move_to(cr, lx + 12, y); cairo_line_to(cr, lx + 50, y);
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0.0);
        mf_plot_text(cr, lx + 62, y, "unstable", 0, 0.5);
      }
      if (any_limit) {
        double y = ly + 9 + row * (r0++ + 0.5);
        cairo_set_line_width(cr, 2.2);
        cairo_new_path(cr);
        cairo_arc(cr, lx + 31, y, 6.5, 0, 2 * MF_PI);
        cairo_stroke(cr);
        mf_plot_text(cr, lx + 62, y, "limit point", 0, 0.5);
      }
    }
    if (both) {
      double y = ly + 9 + row * (shown + (shown < ns) + extra + 0.9);
      mf_rgb g = mf_rgb_hex(0x444444);
      cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
      cairo_move_to(cr, lx + 10, y - row * 0.45); cairo_line_to(cr, lx + legend_w - 10, y - row * 0.45);
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
      mf_plot_set_rgb(cr, g);
      cairo_set_line_width(cr, 2.6);
      cairo_move_to(cr, lx + 12, y + 0.1 * row); cairo_line_to(cr, lx + 50, y + 0.1 * row);
      cairo_stroke(cr);
      mf_plot_text(cr, lx + 62, y + 0.1 * row, "simulation", 0, 0.5);
      mf_plot_marker(cr, lx + 31, y + 1.1 * row, 5.2, g);
      mf_plot_set_rgb(cr, g);
      mf_plot_text(cr, lx + 62, y + 1.1 * row, "recording", 0, 0.5);
    }
  }

done:
  if (c.f || c.surface) {
    int e = mf_canvas_close(&c, path, err == 0);
    if (!err) err = e;
  }
  mf_free(s);
  return err;
}

/* ================================================================ shapes */

typedef struct { double s, ox, oy, bx, by; } xform; /* screen = o + s * (mm - b), y up */

static void map(const xform *t, double x_m, double y_m, double *X, double *Y) {
  *X = t->ox + t->s * (1e3 * x_m - t->bx);
  *Y = t->oy - t->s * (1e3 * y_m - t->by);
}

static void bbox_add(double *bb, double x, double y) {
  if (!isfinite(x) || !isfinite(y)) return;
  bb[0] = fmin(bb[0], x); bb[1] = fmin(bb[1], y);
  bb[2] = fmax(bb[2], x); bb[3] = fmax(bb[3], y);
}

static double strip_length_m(const mf_shape *sh) {
  double L = 0;
  for (int i = 1; i < sh->n_center; ++i)
    L += hypot(sh->center[2 * i] - sh->center[2 * i - 2], sh->center[2 * i + 1] - sh->center[2 * i - 1]);
  return L;
}

/* Clamp block at the start (m): rectangle behind centre[0] against the first segment. */
/* the block of the clamp at the start (at_end = 0) or of the end support (at_end = 1) */
static void clamp_geometry(const mf_shape *sh, double Ls, int at_end, double q[8]) {
  int i0 = at_end ? sh->n_center - 1 : 0, i1 = at_end ? sh->n_center - 2 : 1;
  double x0 = sh->center[2 * i0], y0 = sh->center[2 * i0 + 1], dx = at_end ? -1 : 1, dy = 0, w, h;
  if (sh->n_center > 1) {
    double ex = sh->center[2 * i1] - x0, ey = sh->center[2 * i1 + 1] - y0, n = hypot(ex, ey);
    if (n > 0) { dx = ex / n; dy = ey / n; }
  }
  w = 0.05 * Ls;
  h = fmax(3.5 * sh->thickness, 0.08 * Ls);
  /* corners: front-bottom, front-top, back-top, back-bottom */
  q[0] = x0 + dy * h / 2;           q[1] = y0 - dx * h / 2;
  q[2] = x0 - dy * h / 2;           q[3] = y0 + dx * h / 2;
  q[4] = q[2] - dx * w;             q[5] = q[3] - dy * w;
  q[6] = q[0] - dx * w;             q[7] = q[1] - dy * w;
}

/* Typical magnetization arrow length (m). */
static double arrow_length_m(const mf_shape *sh, double Ls) {
  double best = 0;
  for (int p = 0; p < sh->n_patches; ++p) {
    const double *c = sh->patch_corners + 8 * p;
    double e = 0;
    for (int k = 0; k < 4; ++k)
      e = fmax(e, hypot(c[2 * ((k + 1) % 4)] - c[2 * k], c[2 * ((k + 1) % 4) + 1] - c[2 * k + 1]));
    best = p == 0 ? e : fmin(best, e);
  }
  if (best > 0) return 0.55 * best;
  if (sh->n_arrows > 1) {
    double d = 0;
    for (int i = 1; i < sh->n_arrows; ++i)
      d += hypot(sh->arrow_base[2 * i] - sh->arrow_base[2 * i - 2], sh->arrow_base[2 * i + 1] - sh->arrow_base[2 * i - 1]);
    return 0.6 * d / (sh->n_arrows - 1);
  }
  return 0.12 * Ls;
}

static void shape_bbox(const mf_shape *sh, double Ls, double La, double *bb) {
  double q[8], r = sh->thickness / 2;
  for (int i = 0; i < sh->n_center; ++i) {
    bbox_add(bb, 1e3 * (sh->center[2 * i] - r), 1e3 * (sh->center[2 * i + 1] - r));
    bbox_add(bb, 1e3 * (sh->center[2 * i] + r), 1e3 * (sh->center[2 * i + 1] + r));
  }
  for (int k = 0; k < 4 * sh->n_patches; ++k) bbox_add(bb, 1e3 * sh->patch_corners[2 * k], 1e3 * sh->patch_corners[2 * k + 1]);
  for (int a = 0; a < sh->n_arrows; ++a)
    for (int sg = -1; sg <= 1; sg += 2)
      bbox_add(bb, 1e3 * (sh->arrow_base[2 * a] + sg * 0.5 * La * sh->arrow_dir[2 * a]),
               1e3 * (sh->arrow_base[2 * a + 1] + sg * 0.5 * La * sh->arrow_dir[2 * a + 1]));
  if (sh->n_center > 0) {
    for (int e = 0; e <= sh->end_support; ++e) {
      clamp_geometry(sh, Ls, e, q);
      for (int k = 0; k < 4; ++k) bbox_add(bb, 1e3 * q[2 * k], 1e3 * q[2 * k + 1]);
    }
  }
}

static void draw_clamp(cairo_t *cr, const xform *t, const mf_shape *sh, double Ls, int at_end, double fade) {
  double q[8], X[4], Y[4], x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
  clamp_geometry(sh, Ls, at_end, q);
  mf_plot_note(at_end ? "end support" : "clamp");
  for (int k = 0; k < 4; ++k) {
    map(t, q[2 * k], q[2 * k + 1], &X[k], &Y[k]);
    x0 = fmin(x0, X[k]); x1 = fmax(x1, X[k]); y0 = fmin(y0, Y[k]); y1 = fmax(y1, Y[k]);
  }
  cairo_save(cr);
  cairo_move_to(cr, X[0], Y[0]);
  for (int k = 1; k < 4; ++k) cairo_line_to(cr, X[k], Y[k]);
  cairo_close_path(cr);
  mf_plot_set_rgb(cr, mf_rgb_mix(mf_rgb_hex(0xffffff), mf_rgb_hex(0xd9d9d9), fade));
  cairo_fill_preserve(cr);
  cairo_clip_preserve(cr);
  mf_plot_set_rgb(cr, mf_rgb_mix(mf_rgb_hex(0xffffff), mf_rgb_hex(0x555555), fade));
  cairo_set_line_width(cr, 1.3);
  for (double d = -(y1 - y0); d < (x1 - x0) + (y1 - y0); d += 9) { /* 45-degree hatch */
    cairo_move_to(cr, x0 + d, y1);
    cairo_line_to(cr, x0 + d + (y1 - y0), y0);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
  mf_plot_set_rgb(cr, mf_rgb_mix(mf_rgb_hex(0xffffff), mf_rgb_hex(0x222222), fade));
  cairo_set_line_width(cr, 1.5);
  cairo_move_to(cr, X[0], Y[0]);
  for (int k = 1; k < 4; ++k) cairo_line_to(cr, X[k], Y[k]);
  cairo_close_path(cr);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 3); /* the clamping face */
  cairo_move_to(cr, X[0], Y[0]);
  cairo_line_to(cr, X[1], Y[1]);
  cairo_stroke(cr);
}

/* Substrate band: the mid-line offset by +-thickness/2 along the vertex normals (mitred,
 * the mitre limited so that a sharp kink does not spike). */
static void band_path(cairo_t *cr, const xform *t, const mf_shape *sh, double *work) {
  int n = sh->n_center;
  double h = sh->thickness / 2;
  for (int i = 0; i < n; ++i) {
    double nx = 0, ny = 0, sx = 0, sy = 0;
    for (int sgm = i - 1; sgm <= i; ++sgm) {
      double dx, dy, L;
      if (sgm < 0 || sgm + 1 >= n) continue;
      dx = sh->center[2 * sgm + 2] - sh->center[2 * sgm];
      dy = sh->center[2 * sgm + 3] - sh->center[2 * sgm + 1];
      L = hypot(dx, dy);
      if (L <= 0) continue;
      nx += -dy / L; ny += dx / L;
      sx = -dy / L; sy = dx / L;
    }
    {
      double L = hypot(nx, ny), c;
      if (L < 1e-12) { nx = sx; ny = sy; L = hypot(nx, ny); }
      if (L < 1e-12) { nx = 0; ny = 1; L = 1; }
      nx /= L; ny /= L;
      c = nx * sx + ny * sy;
      c = c < 0.5 ? 0.5 : c;
      work[2 * i] = nx * h / c;
      work[2 * i + 1] = ny * h / c;
    }
  }
  for (int i = 0; i < n; ++i) {
    double X, Y;
    map(t, sh->center[2 * i] + work[2 * i], sh->center[2 * i + 1] + work[2 * i + 1], &X, &Y);
    if (i) cairo_line_to(cr, X, Y); else cairo_move_to(cr, X, Y);
  }
  for (int i = n - 1; i >= 0; --i) {
    double X, Y;
    map(t, sh->center[2 * i] - work[2 * i], sh->center[2 * i + 1] - work[2 * i + 1], &X, &Y);
    cairo_line_to(cr, X, Y);
  }
  cairo_close_path(cr);
}

static mf_rgb strip_colour(const mf_shape *sh) {
  return mf_rgb_mix(mf_plot_mag_colour(sh->n_patches ? sh->patch_ref_dir[0] : 1, sh->n_patches ? sh->patch_ref_dir[1] : 0),
                    mf_rgb_hex(0xffffff), 0.2);
}

/* One state. fade in (0, 1]: 1 full colour, smaller values lighter. */
static void draw_state(cairo_t *cr, const xform *t, const mf_shape *sh, double La, double fade, int arrows,
                       double *work) {
  mf_rgb white = mf_rgb_hex(0xffffff);
  mf_rgb band = sh->magnetic_strip ? strip_colour(sh) : mf_rgb_hex(0xbdbdbd);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (sh->n_center >= 2) {
    band_path(cr, t, sh, work);
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    mf_plot_set_rgb(cr, mf_rgb_mix(white, band, fade));
    cairo_fill_preserve(cr);
    mf_plot_set_rgb(cr, mf_rgb_mix(white, mf_rgb_hex(0x5a5a5a), fade));
    cairo_set_line_width(cr, 1.2);
    cairo_stroke(cr);
  }
  for (int p = 0; p < sh->n_patches; ++p) {
    const double *q = sh->patch_corners + 8 * p;
    mf_rgb col = mf_plot_mag_colour(sh->patch_ref_dir[2 * p], sh->patch_ref_dir[2 * p + 1]);
    for (int k = 0; k < 4; ++k) {
      double X, Y;
      map(t, q[2 * k], q[2 * k + 1], &X, &Y);
      if (k) cairo_line_to(cr, X, Y); else cairo_move_to(cr, X, Y);
    }
    cairo_close_path(cr);
    mf_plot_set_rgb(cr, mf_rgb_mix(white, col, fade));
    cairo_fill_preserve(cr);
    mf_plot_set_rgb(cr, mf_rgb_mix(white, mf_rgb_mix(col, mf_rgb_hex(0x000000), 0.45), fade));
    cairo_set_line_width(cr, 1.3);
    cairo_stroke(cr);
  }
  if (!arrows) return;
  for (int a = 0; a < sh->n_arrows; ++a) {
    double bx = sh->arrow_base[2 * a], by = sh->arrow_base[2 * a + 1];
    double dx = sh->arrow_dir[2 * a], dy = sh->arrow_dir[2 * a + 1], L = hypot(dx, dy), X0, Y0, X1, Y1, hs;
    if (!(L > 0)) continue;
    dx /= L; dy /= L;
    map(t, bx - 0.5 * La * dx, by - 0.5 * La * dy, &X0, &Y0);
    map(t, bx + 0.5 * La * dx, by + 0.5 * La * dy, &X1, &Y1);
    hs = fmin(14.0, 0.35 * hypot(X1 - X0, Y1 - Y0));
    mf_plot_set_rgb(cr, mf_rgb_mix(white, white, fade)); /* white halo so that the arrow reads on any colour */
    mf_plot_arrow(cr, X0, Y0, X1, Y1, 5.0, hs + 2.5, 1);
    mf_plot_set_rgb(cr, mf_rgb_mix(white, mf_rgb_hex(0x111111), fade));
    mf_plot_arrow(cr, X0, Y0, X1, Y1, 2.2, hs, 1);
  }
}

static void field_label(char *buf, size_t cap, double B_T) {
  snprintf(buf, cap, "B = %.4g mT", 1e3 * B_T);
}

/* Field arrow of screen length len starting near (x, y), pointing along (dx, dy) (y up). */
static void field_arrow(cairo_t *cr, double cx, double cy, double len, const double *dir, mf_rgb col) {
  double dx = dir[0], dy = dir[1], L = hypot(dx, dy);
  if (!(L > 0)) { dx = 0; dy = 1; L = 1; }
  dx /= L; dy /= L;
  mf_plot_set_rgb(cr, col);
  mf_plot_arrow(cr, cx - 0.5 * len * dx, cy + 0.5 * len * dy, cx + 0.5 * len * dx, cy - 0.5 * len * dy, 3.2, 13, 1);
}

static void scale_bar(cairo_t *cr, double s_px_per_mm, double x_right, double y, double max_px) {
  double mm = mf_plot_nice_num(fmax(max_px / s_px_per_mm, 1e-9), 1), px;
  char buf[64];
  mf_plot_note("scale bar");
  while (mm * s_px_per_mm > max_px) mm = mm / (mm / pow(10, floor(log10(mm))) > 1.5 ? 2.0 : 2.5); /* 5 -> 2 -> 1 */
  px = mm * s_px_per_mm;
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  cairo_set_line_width(cr, 4);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_move_to(cr, x_right - px, y); cairo_line_to(cr, x_right, y);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1.6);
  cairo_move_to(cr, x_right - px, y - 7); cairo_line_to(cr, x_right - px, y + 7);
  cairo_move_to(cr, x_right, y - 7); cairo_line_to(cr, x_right, y + 7);
  cairo_stroke(cr);
  snprintf(buf, sizeof buf, "%g mm", mm);
  mf_plot_font(cr, 17, 0, 0);
  mf_plot_text(cr, x_right - px / 2, y - 17, buf, 0.5, 0.5);
}

static int same_direction(const mf_shape *a, const mf_shape *b) {
  double na = hypot(a->field_dir[0], a->field_dir[1]), nb = hypot(b->field_dir[0], b->field_dir[1]);
  if (!(na > 0) || !(nb > 0)) return na == nb;
  return (a->field_dir[0] * b->field_dir[0] + a->field_dir[1] * b->field_dir[1]) / (na * nb) > 0.9999;
}

/* Legend swatch of one state: a piece of band with a patch on it, in the state's shade. */
static void state_swatch(cairo_t *cr, const mf_shape *sh, double x, double y, double fade) {
  mf_rgb white = mf_rgb_hex(0xffffff), band = sh->magnetic_strip ? strip_colour(sh) : mf_rgb_hex(0xbdbdbd);
  cairo_rectangle(cr, x, y - 2, 40, 7);
  mf_plot_set_rgb(cr, mf_rgb_mix(white, band, fade));
  cairo_fill_preserve(cr);
  mf_plot_set_rgb(cr, mf_rgb_mix(white, mf_rgb_hex(0x5a5a5a), fade));
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  if (sh->n_patches) {
    cairo_rectangle(cr, x + 9, y - 8, 22, 6);
    mf_plot_set_rgb(cr, mf_rgb_mix(white, mf_plot_mag_colour(sh->patch_ref_dir[0], sh->patch_ref_dir[1]), fade));
    cairo_fill(cr);
  }
}

int mf_plot_shapes(const mf_shape *shapes, int n, const char *title, const char *path) {
  int err = 0, maxc = 0, same = 1;
  int *order = NULL;
  double *work = NULL;
  mf_canvas c;
  cairo_t *cr;
  double bb[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY}, Ls = 0, La = 0;
  double top = 92, left = 50, right = FIG_W - 50, legend_w = 0, row = 28, lx, ly, bw, bh, s, H, bottom;
  double legend_h;
  xform t;
  char buf[128];
  memset(&c, 0, sizeof c);
  MF_CHECK(shapes && n > 0, MF_ERR_USAGE, "%s: mf_plot_shapes: no shapes to draw", path ? path : "(null)");
  for (int i = 0; i < n; ++i) {
    const mf_shape *sh = &shapes[i];
    MF_CHECK(sh->n_center >= 1 && sh->center, MF_ERR_USAGE, "%s: shape %d has no centre line", path ? path : "(null)",
             i + 1);
    MF_CHECK(sh->n_patches == 0 || (sh->patch_corners && sh->patch_ref_dir), MF_ERR_USAGE,
             "%s: shape %d: %d patches without corners or directions", path ? path : "(null)", i + 1, sh->n_patches);
    MF_CHECK(sh->n_arrows == 0 || (sh->arrow_base && sh->arrow_dir), MF_ERR_USAGE,
             "%s: shape %d: %d arrows without bases or directions", path ? path : "(null)", i + 1, sh->n_arrows);
    MF_CHECK(isfinite(sh->thickness) && sh->thickness >= 0, MF_ERR_USAGE, "%s: shape %d: thickness %g",
             path ? path : "(null)", i + 1, sh->thickness);
    if (sh->n_center > maxc) maxc = sh->n_center;
    Ls = fmax(Ls, strip_length_m(sh));
    if (i) same &= same_direction(&shapes[0], sh);
  }
  if (!(Ls > 0)) Ls = fmax(shapes[0].thickness, 1e-3);
  La = arrow_length_m(&shapes[0], Ls);
  MF_MALLOC_GOTO(order, n, int);
  MF_MALLOC_GOTO(work, 2 * maxc, double);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = 1; i < n; ++i) /* by field, insertion sort (n is small) */
    for (int j = i; j > 0 && shapes[order[j]].B < shapes[order[j - 1]].B; --j) {
      int x = order[j]; order[j] = order[j - 1]; order[j - 1] = x;
    }
  for (int i = 0; i < n; ++i) shape_bbox(&shapes[i], Ls, La, bb);
  MF_CHECK_GOTO(isfinite(bb[0]) && isfinite(bb[3]), MF_ERR_USAGE, "%s: the shapes have no finite coordinates", path);
  {
    double pad = 0.03 * fmax(bb[2] - bb[0], bb[3] - bb[1]) + 1e-9;
    bb[0] -= pad; bb[1] -= pad; bb[2] += pad; bb[3] += pad;
  }
  bw = bb[2] - bb[0];
  bh = bb[3] - bb[1];

  /* All states overlaid in one frame with equal aspect, fading from light (low B) to dark
   * (high B); the figure is as tall as the drawing needs (at most FIG_H). The legend sits
   * to the right, outside the drawing. */
  {
    cairo_surface_t *probe = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 8, 8);
    cairo_t *pc = cairo_create(probe);
    mf_plot_font(pc, 17, 0, 0);
    for (int i = 0; i < n; ++i) {
      field_label(buf, sizeof buf, shapes[i].B);
      legend_w = fmax(legend_w, mf_plot_text_width(pc, buf));
    }
    cairo_destroy(pc);
    cairo_surface_destroy(probe);
  }
  legend_w += same ? 62 : 98;
  lx = right - legend_w;
  legend_h = (same ? 60 : 0) + (hypot(shapes[0].gravity[0], shapes[0].gravity[1]) > 0 ? 50 : 0) + row * (n < 24 ? n : 24);
  s = (lx - 30 - left) / bw;
  H = top + fmax(s * bh, legend_h) + 80;
  if (H > FIG_H) { H = FIG_H; s = fmin(s, (H - top - 80) / bh); }
  if (H < 520) H = 520;
  bottom = H - 80;

  MF_CALL_GOTO(mf_canvas_open(&c, path, FIG_W, round(H), 0));
  cr = c.cr;
  mf_plot_font(cr, 24, 1, 0);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  mf_plot_text(cr, FIG_W / 2, 40, title ? title : "deformed strip", 0.5, 0.5);

  t.s = s; t.bx = bb[0]; t.by = bb[1];
  t.ox = left + 0.5 * (lx - 30 - left - s * bw);
  t.oy = top + 0.5 * (bottom - top + s * bh);
  draw_clamp(cr, &t, &shapes[order[0]], Ls, 0, 1.0);
  for (int q = 0; q < n; ++q) {
    double fade = n == 1 ? 1.0 : 0.3 + 0.7 * q / (n - 1);
    draw_state(cr, &t, &shapes[order[q]], La, fade, q == n - 1 || n <= 4, work);
  }
  for (int q = 0; q < n; ++q)                                  /* the end support of every state (it may move) */
    if (shapes[order[q]].end_support) draw_clamp(cr, &t, &shapes[order[q]], Ls, 1, n == 1 ? 1.0 : 0.3 + 0.7 * q / (n - 1));

  /* legend: field direction, then one swatch per state */
  ly = top;
  if (same) {
    mf_plot_font(cr, 17, 1, 0);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    field_arrow(cr, lx + 20, ly + 24, 44, shapes[0].field_dir, mf_rgb_hex(0x1a1a1a));
    mf_plot_text(cr, lx + 48, ly + 24, "field B", 0, 0.5);
    ly += 64;
  }
  if (hypot(shapes[0].gravity[0], shapes[0].gravity[1]) > 0) {
    mf_plot_gravity(cr, lx + 20, ly + 10, 40, shapes[0].gravity, 17);
    mf_plot_font(cr, 17, 1, 0);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    mf_plot_text(cr, lx + 48, ly + 10, "gravity", 0, 0.5);
    ly += 50;
  }
  mf_plot_font(cr, 17, 0, 0);
  for (int q = 0; q < n && q < 24; ++q) {
    int k = n <= 24 ? q : (int)lround((double)q * (n - 1) / 23.0);
    const mf_shape *sh = &shapes[order[k]];
    double fade = n == 1 ? 1.0 : 0.3 + 0.7 * k / (n - 1), y = ly + row * q, x = lx;
    if (!same) {
      field_arrow(cr, x + 14, y, 24, sh->field_dir, mf_rgb_mix(mf_rgb_hex(0xffffff), mf_rgb_hex(0x1a1a1a), fade));
      x += 36;
    }
    state_swatch(cr, sh, x, y, fade);
    field_label(buf, sizeof buf, sh->B);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    mf_plot_text(cr, x + 50, y, buf, 0, 0.5);
  }
  scale_bar(cr, s, lx - 40, bottom + 40, 0.22 * (lx - left));
  mf_plot_mag_key(cr, left, bottom + 40, 15, shapes[0].patch_ref_dir, shapes[0].n_patches);

done:
  if (c.f || c.surface) {
    int e = mf_canvas_close(&c, path, err == 0);
    if (!err) err = e;
  }
  mf_free(order);
  mf_free(work);
  return err;
}
