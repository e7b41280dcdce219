/* Picture of FE states with cairo (`simulate --engine fe --plot`): the deformed P2
 * triangles at the chosen fields, one panel per field on a common scale (regions coloured,
 * magnetization arrows of every patch in its deformed direction, the undeformed outline
 * faint, the field value and direction), and below them the fold angles against the field
 * with the chosen fields marked. PNG or SVG by the extension; written atomically.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_fe_io.h"

#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mf_io.h"
#include "plot_util.h"

#define FIG_W 1400.0
#define PAD 24.0
#define FOLD_H 430.0  /* height of the fold-angle panel */
#define MAX_FOLDS 10  /* fold series drawn */
#define FE_ROD_BINS 8 /* magnetization arrows along a magnetic substrate */

typedef struct { double s, ox, oy, cx, cy; } fe_view; /* screen = o + s (x - c), y up */

static double VX(const fe_view *v, double x) { return v->ox + v->s * (x - v->cx); }
static double VY(const fe_view *v, double y) { return v->oy - v->s * (y - v->cy); }

/* fill of element e: its written magnetization direction (grey where not magnetic), the rule of
 * every picture (mf_plot_mag_colour) */
static mf_rgb elem_colour(const mf_fe_fields *f, int e) {
  return f->mref ? mf_plot_mag_colour(f->mref[2 * e], f->mref[2 * e + 1]) : mf_plot_nonmagnetic();
}

/* outline of element e through its six nodes (corner, mid-side, corner, ...): the P2
 * edges drawn as two chords each; deformed (def = 1) or reference */
static void elem_path(cairo_t *cr, const fe_view *v, const mf_fe_fields *f, int e, int def) {
  static const int ord[6] = {0, 3, 1, 4, 2, 5}; /* VTK quadratic triangle: corners 0-2, mid-sides 3-5 */
  for (int k = 0; k < 6; ++k) {
    int n = f->conn[6 * e + ord[k]];
    double x = f->xy[2 * n] + (def ? f->u[2 * n] : 0.0), y = f->xy[2 * n + 1] + (def ? f->u[2 * n + 1] : 0.0);
    if (k == 0) cairo_move_to(cr, VX(v, x), VY(v, y));
    else cairo_line_to(cr, VX(v, x), VY(v, y));
  }
  cairo_close_path(cr);
}

/* bounding box [x0, y0, x1, y1] of the reference and deformed nodes */
static void fields_bbox(const mf_fe_fields *f, double *bb) {
  for (int n = 0; n < f->n_nodes; ++n) {
    double X = f->xy[2 * n], Y = f->xy[2 * n + 1], x = X + f->u[2 * n], y = Y + f->u[2 * n + 1];
    bb[0] = fmin(bb[0], fmin(X, x)); bb[1] = fmin(bb[1], fmin(Y, y));
    bb[2] = fmax(bb[2], fmax(X, x)); bb[3] = fmax(bb[3], fmax(Y, y));
  }
}

/* The reference region, filled faint (one path, so shared edges are not darkened twice). */
static void draw_reference_fill(cairo_t *cr, const fe_view *v, const mf_fe_fields *f) {
  for (int e = 0; e < f->n_elements; ++e) elem_path(cr, v, f, e, 0);
  cairo_set_source_rgba(cr, 0.55, 0.55, 0.6, 0.10);
  cairo_fill(cr);
}

/* Boundary of the mesh, reference (def = 0, dashed) or deformed: the element edges that belong
 * to one element only, found with an open-addressing hash of the corner pairs. */
static int draw_outline(cairo_t *cr, const fe_view *v, const mf_fe_fields *f, int def, double lw, double alpha) {
  int err = 0, ne = 3 * f->n_elements, cap = 1;
  long *key = NULL;
  int *cnt = NULL;
  while (cap < 2 * ne) cap *= 2;
  MF_MALLOC_GOTO(key, cap, long);
  MF_MALLOC_GOTO(cnt, cap, int);
  for (int i = 0; i < cap; ++i) { key[i] = -1; cnt[i] = 0; }
  for (int pass = 0; pass < 2; ++pass)
    for (int e = 0; e < f->n_elements; ++e)
      for (int k = 0; k < 3; ++k) {
        int a = f->conn[6 * e + k], b = f->conn[6 * e + (k + 1) % 3], m = f->conn[6 * e + 3 + k];
        long kk = a < b ? (long)a * f->n_nodes + b : (long)b * f->n_nodes + a;
        unsigned long h = ((unsigned long)kk * 2654435761ul) & (unsigned long)(cap - 1);
        while (key[h] != -1 && key[h] != kk) h = (h + 1) & (unsigned long)(cap - 1);
        if (pass == 0) { key[h] = kk; cnt[h]++; continue; }
        if (cnt[h] != 1) continue;
        const int nn[3] = {a, m, b};
        for (int j = 0; j < 3; ++j) {
          int n = nn[j];
          double x = f->xy[2 * n] + (def ? f->u[2 * n] : 0.0), y = f->xy[2 * n + 1] + (def ? f->u[2 * n + 1] : 0.0);
          if (j == 0) cairo_move_to(cr, VX(v, x), VY(v, y));
          else cairo_line_to(cr, VX(v, x), VY(v, y));
        }
      }
  double dash[2] = {5.0, 4.0};
  cairo_set_dash(cr, dash, def ? 0 : 2, 0.0);
  cairo_set_source_rgba(cr, 0.1, 0.1, 0.15, alpha);
  cairo_set_line_width(cr, lw);
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0.0);
done:
  mf_free(key);
  mf_free(cnt);
  return err;
}

/* the clamps and end supports: a hatched wall on each group of fixed nodes (start and end
 * face, told apart by the reference x), at the deformed face */
static void draw_supports(cairo_t *cr, const fe_view *v, const mf_fe_fields *f) {
  if (!f->fixed) return;
  double x0 = INFINITY, x1 = -INFINITY;
  for (int n = 0; n < f->n_nodes; ++n) { x0 = fmin(x0, f->xy[2 * n]); x1 = fmax(x1, f->xy[2 * n]); }
  for (int side = 0; side < 2; ++side) {
    double sx = 0, sy = 0, ylo = INFINITY, yhi = -INFINITY, cnt = 0;
    for (int n = 0; n < f->n_nodes; ++n) {
      if (!f->fixed[n] || (f->xy[2 * n] > 0.5 * (x0 + x1)) != side) continue;
      double y = f->xy[2 * n + 1] + f->u[2 * n + 1];
      sx += f->xy[2 * n] + f->u[2 * n]; sy += y; cnt += 1;
      ylo = fmin(ylo, y); yhi = fmax(yhi, y);
    }
    if (cnt == 0) continue;
    double hh = fmax(0.5 * v->s * (yhi - ylo) + 4, 8);
    mf_plot_clamp(cr, VX(v, sx / cnt), VY(v, sy / cnt), side ? 1.0 : -1.0, 0.0, hh);
  }
}

/* one FE state in a panel: faint reference, coloured deformed triangles, boundary, arrows */
static int draw_state(cairo_t *cr, const fe_view *v, const mf_fe_fields *f, int n_regions) {
  int err = 0;
  double *acc = NULL;
  cairo_save(cr);
  draw_reference_fill(cr, v, f);
  MF_CALL_GOTO(draw_outline(cr, v, f, 0, 1.0, 0.35));
  double lw = v->s * 1e-3 > 6 ? 0.4 : 0.25;
  for (int e = 0; e < f->n_elements; ++e) {
    elem_path(cr, v, f, e, 1);
    mf_plot_set_rgb(cr, elem_colour(f, e));
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 0.2, 0.2, 0.25, 0.45);
    cairo_set_line_width(cr, lw);
    cairo_stroke(cr);
  }
  MF_CALL_GOTO(draw_outline(cr, v, f, 1, 1.4, 0.9));
  draw_supports(cr, v, f);
  /* magnetization arrows: per patch the mean current direction at its nodes, at its deformed
   * centroid; a magnetic substrate (monolithic rod) in FE_ROD_BINS pieces along x */
  {
    int ng = n_regions + 1 + FE_ROD_BINS;
    double x0 = INFINITY, x1 = -INFINITY;
    for (int n = 0; n < f->n_nodes; ++n) { x0 = fmin(x0, f->xy[2 * n]); x1 = fmax(x1, f->xy[2 * n]); }
    MF_MALLOC_GOTO(acc, 5 * ng, double); /* sum x, y, mx, my, count */
    memset(acc, 0, (size_t)(5 * ng) * sizeof *acc);
    for (int e = 0; e < f->n_elements; ++e) {
      int r = f->region[e], g = r;
      if (r < 0 || r > n_regions) continue;
      if (r == 0) {
        int c0 = f->conn[6 * e];
        if (f->mdir[2 * c0] == 0.0 && f->mdir[2 * c0 + 1] == 0.0) continue;   /* not magnetic */
        int b = (int)floor(FE_ROD_BINS * (f->xy[2 * c0] - x0) / (x1 - x0 + 1e-300));
        g = n_regions + 1 + (b < 0 ? 0 : b >= FE_ROD_BINS ? FE_ROD_BINS - 1 : b);
      }
      for (int k = 0; k < 6; ++k) {
        int n = f->conn[6 * e + k];
        acc[5 * g] += f->xy[2 * n] + f->u[2 * n];
        acc[5 * g + 1] += f->xy[2 * n + 1] + f->u[2 * n + 1];
        acc[5 * g + 2] += f->mdir[2 * n];
        acc[5 * g + 3] += f->mdir[2 * n + 1];
        acc[5 * g + 4] += 1.0;
      }
    }
    for (int g = 1; g < ng; ++g) {
      double c = acc[5 * g + 4], mx = acc[5 * g + 2], my = acc[5 * g + 3], L = hypot(mx, my);
      if (!(c > 0) || !(L > 0)) continue;
      double x = VX(v, acc[5 * g] / c), y = VY(v, acc[5 * g + 1] / c), len = 34.0;
      mx /= L; my /= L;
      double ax0 = x - 0.5 * len * mx, ay0 = y + 0.5 * len * my, ax1 = x + 0.5 * len * mx, ay1 = y - 0.5 * len * my;
      cairo_set_source_rgb(cr, 1, 1, 1);
      mf_plot_arrow(cr, ax0, ay0, ax1, ay1, 5.0, 13.0, 1);
      cairo_set_source_rgb(cr, 0.07, 0.07, 0.07);
      mf_plot_arrow(cr, ax0, ay0, ax1, ay1, 2.2, 10.5, 1);
    }
  }
done:
  cairo_restore(cr);
  mf_free(acc);
  return err;
}

/* fold angles (or the tip angle of a strip without creases) against field from the table sim (and the recording rec as points), the chosen
 * fields marked by vertical lines */
static void draw_folds(cairo_t *cr, double L, double T, double R, double Bt, const mf_table *sim, const mf_table *rec,
                       const double *Bmark, int nmark) {
  const mf_table *tabs[2] = {sim, rec};
  int cols[2][MAX_FOLDS], bcol[2] = {-1, -1}, nf = 0;
  double xlo = INFINITY, xhi = -INFINITY, ylo = 0.0, yhi = 0.0, xs, ys;
  char buf[64];
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < MAX_FOLDS; ++k) cols[t][k] = -1;
  for (int t = 0; t < 2; ++t) {
    if (!tabs[t]) continue;
    bcol[t] = mf_table_col(tabs[t], "B_mT");
    for (int j = 0; j < tabs[t]->n_cols; ++j) {
      int k = mf_plot_fold_number(tabs[t]->names[j]);
      if (k >= 1 && k <= MAX_FOLDS) { cols[t][k - 1] = j; nf = k > nf ? k : nf; }
    }
  }
  int n_all = 0;                                               /* folds in the tables, drawn or not */
  for (int t = 0; t < 2; ++t)
    for (int j = 0; tabs[t] && j < tabs[t]->n_cols; ++j) {
      int k = mf_plot_fold_number(tabs[t]->names[j]);
      if (k > n_all) n_all = k;
    }
  int tip = nf == 0; /* no creases (a rod): the tip angle instead */
  for (int t = 0; tip && t < 2; ++t)
    if (tabs[t] && (cols[t][0] = mf_table_col(tabs[t], "tip_angle_deg")) >= 0) nf = 1;
  for (int t = 0; t < 2; ++t)
    for (int i = 0; tabs[t] && bcol[t] >= 0 && i < tabs[t]->n_rows; ++i) {
      double b = mf_table_get(tabs[t], i, bcol[t]);
      if (!isfinite(b)) continue;
      xlo = fmin(xlo, b); xhi = fmax(xhi, b);
      for (int k = 0; k < nf; ++k) {
        if (cols[t][k] < 0) continue;
        double y = mf_table_get(tabs[t], i, cols[t][k]);
        if (isfinite(y)) { ylo = fmin(ylo, y); yhi = fmax(yhi, y); }
      }
    }
  if (!isfinite(xlo)) { xlo = 0; xhi = 1; }
  mf_plot_nice_axis(&xlo, &xhi, &xs, 8);
  mf_plot_nice_axis(&ylo, &yhi, &ys, 7);
#define FX(b) (L + ((b) - xlo) / (xhi - xlo) * (R - L))
#define FY(a) (Bt - ((a) - ylo) / (yhi - ylo) * (Bt - T))
  cairo_set_line_width(cr, 1);
  cairo_set_source_rgb(cr, 0.91, 0.91, 0.91);
  for (double q = xlo; q <= xhi + 1e-9 * xs; q += xs) { cairo_move_to(cr, round(FX(q)) + 0.5, T); cairo_line_to(cr, round(FX(q)) + 0.5, Bt); }
  for (double q = ylo; q <= yhi + 1e-9 * ys; q += ys) { cairo_move_to(cr, L, round(FY(q)) + 0.5); cairo_line_to(cr, R, round(FY(q)) + 0.5); }
  cairo_stroke(cr);
  if (ylo < 0 && yhi > 0) {
    cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
    cairo_move_to(cr, L, round(FY(0.0)) + 0.5); cairo_line_to(cr, R, round(FY(0.0)) + 0.5);
    cairo_stroke(cr);
  }
  double dash[2] = {6.0, 5.0};
  cairo_set_dash(cr, dash, 2, 0.0);
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  for (int i = 0; i < nmark; ++i) {
    double b = Bmark[i] * 1e3;
    if (b < xlo || b > xhi) continue;
    cairo_move_to(cr, FX(b), T); cairo_line_to(cr, FX(b), Bt);
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0.0);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, L + 0.5, T + 0.5, R - L - 1, Bt - T - 1);
  cairo_stroke(cr);
  mf_plot_font(cr, 15, 0, 0);
  for (double q = xlo; q <= xhi + 1e-9 * xs; q += xs) {
    mf_plot_tick_label(buf, sizeof buf, q, xs);
    mf_plot_text(cr, FX(q), Bt + 8, buf, 0.5, 0.0);
  }
  for (double q = ylo; q <= yhi + 1e-9 * ys; q += ys) {
    mf_plot_tick_label(buf, sizeof buf, q, ys);
    mf_plot_text(cr, L - 8, FY(q), buf, 1.0, 0.5);
  }
  mf_plot_font(cr, 17, 0, 0);
  mf_plot_text(cr, 0.5 * (L + R), Bt + 44, "applied field B (mT)", 0.5, 0.5);
  cairo_save(cr);
  cairo_translate(cr, L - 62, 0.5 * (T + Bt));
  cairo_rotate(cr, -0.5 * MF_PI);
  mf_plot_text(cr, 0, 0, tip ? "tip angle (\xC2\xB0)" : "fold angle (\xC2\xB0)", 0.5, 0.5);
  cairo_restore(cr);
  int any_m = 0;
  for (int k = 0; k < nf; ++k) {
    mf_rgb c = mf_plot_palette(k);
    double big = 0.0, mdash[2] = {9.0, 6.0};                    /* a mountain (largest fold negative): dashed */
    for (int t = 0; !tip && t < 2; ++t)
      for (int i = 0; tabs[t] && cols[t][k] >= 0 && i < tabs[t]->n_rows; ++i) {
        double a = mf_table_get(tabs[t], i, cols[t][k]);
        if (isfinite(a) && fabs(a) > fabs(big)) big = a;
      }
    int mountain = big < 0;
    any_m |= mountain;
    if (cols[0][k] >= 0 && bcol[0] >= 0) {
      int first = 1;
      mf_plot_set_rgb(cr, c);
      cairo_set_line_width(cr, 2.6);
      cairo_set_dash(cr, mdash, mountain ? 2 : 0, 0.0);
      for (int i = 0; i < sim->n_rows; ++i) {
        double b = mf_table_get(sim, i, bcol[0]), a = mf_table_get(sim, i, cols[0][k]);
        if (!isfinite(b) || !isfinite(a)) { first = 1; continue; }
        if (first) cairo_move_to(cr, FX(b), FY(a)); else cairo_line_to(cr, FX(b), FY(a));
        first = 0;
      }
      cairo_stroke(cr);
      cairo_set_dash(cr, NULL, 0, 0.0);
    }
    if (rec && cols[1][k] >= 0 && bcol[1] >= 0)
      for (int i = 0; i < rec->n_rows; ++i) {
        double b = mf_table_get(rec, i, bcol[1]), a = mf_table_get(rec, i, cols[1][k]);
        if (isfinite(b) && isfinite(a)) mf_plot_marker(cr, FX(b), FY(a), 5.0, c);
      }
    /* legend inside the frame, top left */
    double ly = T + 20 + 24 * k;
    mf_plot_set_rgb(cr, c);
    cairo_set_line_width(cr, 3);
    cairo_set_dash(cr, mdash, mountain ? 2 : 0, 0.0);
    cairo_move_to(cr, L + 14, ly); cairo_line_to(cr, L + 44, ly);
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0.0);
    if (tip) snprintf(buf, sizeof buf, "tip angle");
    else snprintf(buf, sizeof buf, "fold %d", k + 1);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    mf_plot_text(cr, L + 52, ly, buf, 0.0, 0.5);
  }
  int any_rec = 0, extra = 0;
  for (int k = 0; rec && k < nf; ++k) any_rec |= cols[1][k] >= 0;
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  if (any_m) mf_plot_text(cr, L + 14, T + 20 + 24 * (nf + extra++), "dashed: mountain (\xE2\x88\x92)", 0.0, 0.5);
  if (!tip && n_all > nf) {                                    /* say which folds the panel shows */
    snprintf(buf, sizeof buf, "folds 1-%d of %d drawn", nf, n_all);
    mf_plot_text(cr, L + 14, T + 20 + 24 * (nf + extra++), buf, 0.0, 0.5);
    mf_plot_note("folds shown of");
  }
  if (any_rec) {
    double ly = T + 20 + 24 * (nf + extra);
    mf_plot_marker(cr, L + 29, ly, 5.0, mf_rgb_hex(0x555555));
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    mf_plot_text(cr, L + 52, ly, "recording", 0.0, 0.5);
  }
#undef FX
#undef FY
}

int mf_plot_fe(const mf_fe_fields *f, int n, const double *field_dir, const mf_table *sim, const mf_table *rec,
               const char *title, const char *path) {
  int err = 0, n_regions = 0, best_cols = 1;
  mf_canvas c;
  double bb[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY}, Bmark[64];
  char buf[128];
  memset(&c, 0, sizeof c);
  MF_CHECK(f && n > 0 && path, MF_ERR_USAGE, "mf_plot_fe: no states or no path");
  MF_CHECK(mf_canvas_ext_is(path, "svg") || mf_canvas_ext_is(path, "png"), MF_ERR_USAGE,
           "%s: cannot tell the picture type; use a .png or .svg name", path);
  for (int i = 0; i < n; ++i) {
    MF_CHECK(f[i].n_elements > 0 && f[i].xy && f[i].u && f[i].conn && f[i].region && f[i].mdir, MF_ERR_USAGE,
             "%s: FE state %d has no mesh to draw", path, i + 1);
    fields_bbox(&f[i], bb);
    for (int e = 0; e < f[i].n_elements; ++e) n_regions = f[i].region[e] > n_regions ? f[i].region[e] : n_regions;
    if (i < 64) Bmark[i] = f[i].B;
  }
  MF_CHECK(isfinite(bb[0]) && isfinite(bb[3]) && bb[2] > bb[0], MF_ERR_USAGE, "%s: the FE states have no finite extent", path);
  double bw = bb[2] - bb[0], bh = bb[3] - bb[1], aw = FIG_W - 2 * PAD, head = 96.0, lab = 34.0;
  /* panel grid: the number of columns that gives the largest common scale within a drawing
   * area of at most aw x 900 px */
  double best_s = 0.0;
  for (int nc = 1; nc <= n; ++nc) {
    int nr = (n + nc - 1) / nc;
    double pw = (aw - (nc - 1) * PAD) / nc, ph = 900.0 / nr - lab - PAD;
    double s = fmin(pw / (1.08 * bw), ph / (1.08 * bh));
    if (s > best_s * 1.0001) { best_s = s; best_cols = nc; }
  }
  int ncol = best_cols, nrow = (n + ncol - 1) / ncol;
  double pw = (aw - (ncol - 1) * PAD) / ncol, ph = 1.08 * bh * best_s + lab;
  double H = head + nrow * (ph + PAD) + (sim ? FOLD_H : 40.0);
  MF_CALL_GOTO(mf_canvas_open(&c, path, FIG_W, round(H), 0));
  cairo_t *cr = c.cr;
  mf_plot_font(cr, 24, 1, 0);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  snprintf(buf, sizeof buf, "%s \xE2\x80\x94 FE deformed mesh", title ? title : "FE");
  mf_plot_text(cr, FIG_W / 2, 34, buf, 0.5, 0.5);
  for (int i = 0; i < n; ++i) {
    int r = i / ncol, q = i % ncol;
    double px = PAD + q * (pw + PAD), py = head + r * (ph + PAD);
    fe_view v;
    v.s = best_s;
    v.cx = 0.5 * (bb[0] + bb[2]);
    v.cy = 0.5 * (bb[1] + bb[3]);
    v.ox = px + 0.5 * pw;
    v.oy = py + lab + 0.5 * (ph - lab);
    cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, px + 0.5, py + lab + 0.5, pw - 1, ph - lab - 1);
    cairo_stroke(cr);
    MF_CALL_GOTO(draw_state(cr, &v, &f[i], n_regions));
    snprintf(buf, sizeof buf, "B = %.4g mT", f[i].B * 1e3);
    mf_plot_font(cr, 18, 1, 0);
    cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    mf_plot_text(cr, px + 4, py + 0.5 * lab, buf, 0.0, 0.5);
    if (field_dir && hypot(field_dir[0], field_dir[1]) > 0) {
      double d = hypot(field_dir[0], field_dir[1]), dx = field_dir[0] / d, dy = field_dir[1] / d;
      double ax = px + 8 + mf_plot_text_width(cr, buf) + 30, ay = py + 0.5 * lab;
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      mf_plot_arrow(cr, ax - 14 * dx, ay + 14 * dy, ax + 14 * dx, ay - 14 * dy, 2.6, 9, 1);
    }
  }
  { /* key and scale bar */
    double ky = head - 30, kx = PAD;
    mf_plot_font(cr, 15, 0, 0);
    mf_plot_set_rgb(cr, mf_plot_nonmagnetic());
    cairo_rectangle(cr, kx, ky - 7, 22, 14);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    mf_plot_text(cr, kx + 28, ky, "not magnetic", 0.0, 0.5);
    kx += 28 + mf_plot_text_width(cr, "not magnetic") + 22;
    if (f[0].mref) kx = mf_plot_mag_key(cr, kx, ky, 15, f[0].mref, f[0].n_elements);
    mf_plot_font(cr, 15, 0, 0);
    cairo_set_source_rgba(cr, 0.35, 0.35, 0.4, 0.8);
    double dash[2] = {5.0, 4.0};
    cairo_set_dash(cr, dash, 2, 0.0);
    cairo_set_line_width(cr, 1.2);
    cairo_move_to(cr, kx, ky); cairo_line_to(cr, kx + 26, ky);
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0.0);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    mf_plot_text(cr, kx + 32, ky, "undeformed; arrows: current M direction", 0.0, 0.5);
    mf_plot_scale_bar(cr, FIG_W - PAD, ky, best_s, 0.25 * pw, 15);
    mf_plot_gravity(cr, FIG_W - PAD - 0.25 * pw - 130, ky, 40, f[0].gravity, 16);
  }
  if (sim) {
    double T = head + nrow * (ph + PAD) + 20;
    draw_folds(cr, 110, T, FIG_W - 40, T + FOLD_H - 90, sim, rec, Bmark, n < 64 ? n : 64);
  }
done:
  if (c.f || c.surface) {
    int e = mf_canvas_close(&c, path, err == 0);
    if (!err) err = e;
  }
  return err;
}

int mf_plot_fe_rows(const mf_model *m, const mf_result *r, const int *rows, int n, const double *field_dir,
                    const mf_table *sim, const mf_table *rec, const char *title, const char *path) {
  int err = 0, nf = 0;
  mf_fe_fields f[16];
  memset(f, 0, sizeof f);
  MF_CHECK(m && r && rows && n >= 1 && n <= 16, MF_ERR_USAGE, "mf_plot_fe_rows: %d rows (1 to 16)", n);
  for (int i = 0; i < n; ++i) {
    MF_CALL_GOTO(mf_model_fields(m, r, rows[i], &f[i]));
    nf++;
  }
  MF_CALL_GOTO(mf_plot_fe(f, n, field_dir, sim, rec, title, path));
done:
  for (int i = 0; i < nf; ++i) mf_fe_fields_free(&f[i]);
  return err;
}
