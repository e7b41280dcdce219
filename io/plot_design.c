/* Before/after picture of a design: the input and the designed strip side by side, each at
 * rest and at the target fields, on one common scale. PNG or SVG, written atomically.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_design_io.h"
#include "plot_util.h"
#include "mf_io.h"

#include <cairo-svg.h>
#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define PW 1500.0
#define FONT "sans"

typedef struct { double r, g, b; } col;

static cairo_status_t write_fn(void *closure, const unsigned char *data, unsigned int length) {
  return fwrite(data, 1, length, (FILE *)closure) == length ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

static int has_ext(const char *path, const char *ext) {
  const char *dot = strrchr(path, '.');
  const char *slash = strrchr(path, '/');
  if (!dot || (slash && slash > dot)) return 0;
  for (++dot; *dot && *ext; ++dot, ++ext) {
    char c = (*dot >= 'A' && *dot <= 'Z') ? (char)(*dot - 'A' + 'a') : *dot;
    if (c != *ext) return 0;
  }
  return !*dot && !*ext;
}

/* hue from the reference magnetization direction: +x red, -x blue, +y green, -y orange */
static col polarity(double dx, double dy) {
  double h = atan2(dy, dx) * 180.0 / MF_PI;
  if (h < 0) h += 360.0;
  static const col stops[5] = {{0.84, 0.19, 0.15}, {0.20, 0.63, 0.17}, {0.17, 0.35, 0.80}, {0.93, 0.55, 0.10}, {0.84, 0.19, 0.15}};
  int i = (int)(h / 90.0);
  if (i > 3) i = 3;
  double t = h / 90.0 - i;
  col c = {stops[i].r + (stops[i + 1].r - stops[i].r) * t, stops[i].g + (stops[i + 1].g - stops[i].g) * t,
           stops[i].b + (stops[i + 1].b - stops[i].b) * t};
  return c;
}

static col fade_to_white(col c, double f) {
  col o = {1 - (1 - c.r) * f, 1 - (1 - c.g) * f, 1 - (1 - c.b) * f};
  return o;
}

typedef struct { double s, ox, oy, bx, by; } tf;

static void P(const tf *t, double x, double y, double *X, double *Y) {
  *X = t->ox + (x - t->bx) * t->s;
  *Y = t->oy - (y - t->by) * t->s;
}

static void bbox_of(const mf_shape *sh, double *bb) {
  for (int i = 0; i < sh->n_center; ++i) {
    bb[0] = fmin(bb[0], sh->center[2 * i]); bb[1] = fmin(bb[1], sh->center[2 * i + 1]);
    bb[2] = fmax(bb[2], sh->center[2 * i]); bb[3] = fmax(bb[3], sh->center[2 * i + 1]);
  }
  for (int i = 0; i < 4 * sh->n_patches; ++i) {
    bb[0] = fmin(bb[0], sh->patch_corners[2 * i]); bb[1] = fmin(bb[1], sh->patch_corners[2 * i + 1]);
    bb[2] = fmax(bb[2], sh->patch_corners[2 * i]); bb[3] = fmax(bb[3], sh->patch_corners[2 * i + 1]);
  }
}

/* the design figure's arrows: head size from the line width */
static void arrow(cairo_t *cr, double x0, double y0, double x1, double y1, double lw) {
  mf_plot_arrow(cr, x0, y0, x1, y1, lw, 3.2 * lw + 4, 0);
}

static void draw_shape(cairo_t *cr, const tf *t, const mf_shape *sh, double f, int arrows) {
  double X, Y;
  col sub = fade_to_white((col){0.45, 0.45, 0.47}, f);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_line_width(cr, fmax(sh->thickness * t->s, 1.5));
  cairo_set_source_rgb(cr, sub.r, sub.g, sub.b);
  for (int i = 0; i < sh->n_center; ++i) {
    P(t, sh->center[2 * i], sh->center[2 * i + 1], &X, &Y);
    if (i == 0) cairo_move_to(cr, X, Y); else cairo_line_to(cr, X, Y);
  }
  cairo_stroke(cr);
  for (int i = 0; i < sh->n_patches; ++i) {
    const double *q = sh->patch_corners + 8 * i;
    for (int j = 0; j < 4; ++j) {
      P(t, q[2 * j], q[2 * j + 1], &X, &Y);
      if (j == 0) cairo_move_to(cr, X, Y); else cairo_line_to(cr, X, Y);
    }
    cairo_close_path(cr);
    col c = fade_to_white(polarity(sh->patch_ref_dir[2 * i], sh->patch_ref_dir[2 * i + 1]), f);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_fill_preserve(cr);
    col e = fade_to_white((col){0.1, 0.1, 0.1}, f);
    cairo_set_source_rgb(cr, e.r, e.g, e.b);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  if (!arrows) return;
  for (int i = 0; i < sh->n_arrows; ++i) {
    double len = 26.0, bx, by;
    P(t, sh->arrow_base[2 * i], sh->arrow_base[2 * i + 1], &bx, &by);
    double dx = sh->arrow_dir[2 * i], dy = -sh->arrow_dir[2 * i + 1];
    cairo_set_source_rgb(cr, 1, 1, 1);
    arrow(cr, bx - dx * len * 0.5, by - dy * len * 0.5, bx + dx * len * 0.5, by + dy * len * 0.5, 3.5);
    cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
    arrow(cr, bx - dx * len * 0.5, by - dy * len * 0.5, bx + dx * len * 0.5, by + dy * len * 0.5, 1.8);
  }
}

static void text_at(cairo_t *cr, double x, double y, const char *s, double ax) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s, &e);
  cairo_move_to(cr, x - ax * e.x_advance, y);
  cairo_show_text(cr, s);
}

static void draw_clamp(cairo_t *cr, const tf *t, double th_m) {
  double X, Y, h = fmax(3.0 * th_m * t->s, 24.0), w = 10.0;
  P(t, 0.0, 0.0, &X, &Y);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_rectangle(cr, X - w, Y - h / 2, w, h);
  cairo_fill(cr);
  cairo_set_line_width(cr, 1.0);
  for (double yy = Y - h / 2; yy < Y + h / 2; yy += 6) {
    cairo_move_to(cr, X - w, yy);
    cairo_line_to(cr, X - w - 6, yy + 6);
  }
  cairo_stroke(cr);
}

int mf_plot_design(const mf_shape *before, const mf_shape *after, int n, const char *const *nb, const char *const *na,
                   int n_notes, const char *title, const char *path) {
  int err = 0, svg;
  FILE *f = NULL;
  char *tmp = NULL;
  cairo_surface_t *surf = NULL;
  cairo_t *cr = NULL;
  double bb[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
  MF_CHECK(before && after && n >= 1 && path, MF_ERR_USAGE, "mf_plot_design: nothing to draw");
  svg = has_ext(path, "svg");
  MF_CHECK(svg || has_ext(path, "png"), MF_ERR_USAGE, "%s: cannot tell the picture type; use a .png or .svg name", path);
  for (int i = 0; i < n; ++i) {
    MF_CHECK(before[i].n_center > 0 && after[i].n_center > 0, MF_ERR_USAGE, "%s: state %d has no centre line", path, i + 1);
    bbox_of(&before[i], bb);
    bbox_of(&after[i], bb);
  }
  double span = fmax(bb[2] - bb[0], bb[3] - bb[1]);
  for (int k = 0; k < 4; ++k) bb[k] += (k < 2 ? -1 : 1) * 0.04 * span;
  bb[0] = fmin(bb[0], -0.06 * span);
  double panel_w = (PW - 120) / 2, top = 130, bw = bb[2] - bb[0], bh = bb[3] - bb[1];
  double s = panel_w / bw;
  if (s * bh > 620) s = 620 / bh;
  double draw_h = s * bh, notes_h = 30.0 * (n_notes > 0 ? n_notes : 0) + 20;
  double H = top + draw_h + 50 + notes_h + 60;
  MF_CALL_GOTO(mf_atomic_open(path, &f, &tmp));
  surf = svg ? cairo_svg_surface_create_for_stream(write_fn, f, PW, H) : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)PW, (int)H);
  MF_CHECK_GOTO(cairo_surface_status(surf) == CAIRO_STATUS_SUCCESS, MF_ERR_MEMORY, "%s: cannot draw", path);
  cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, FONT, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 26);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  text_at(cr, PW / 2, 44, title ? title : "design: before and after", 0.5);
  /* legend: states and field */
  cairo_select_font_face(cr, FONT, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 17);
  {
    double lx = 60, ly = 84;
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    double fx = before[0].field_dir[0], fy = before[0].field_dir[1];
    arrow(cr, lx + 14 - 14 * fx, ly + 14 * fy, lx + 14 + 14 * fx, ly - 14 * fy, 2.4);
    text_at(cr, lx + 40, ly + 6, "field B", 0);
    lx += 140;
    for (int i = 0; i < n; ++i) {
      double fd = n == 1 ? 1.0 : 0.3 + 0.7 * i / (n - 1);
      col c = fade_to_white((col){0.45, 0.45, 0.47}, fd);
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_rectangle(cr, lx, ly - 6, 34, 10);
      cairo_fill(cr);
      char buf[64];
      if (before[i].B == 0) snprintf(buf, sizeof buf, "rest (0 mT)");
      else snprintf(buf, sizeof buf, "%g mT", before[i].B * 1e3);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      text_at(cr, lx + 42, ly + 6, buf, 0);
      cairo_text_extents_t e;
      cairo_text_extents(cr, buf, &e);
      lx += 42 + e.x_advance + 30;
    }
    col cp = polarity(1, 0), cm = polarity(-1, 0);
    cairo_set_source_rgb(cr, cp.r, cp.g, cp.b);
    cairo_rectangle(cr, lx, ly - 8, 20, 14);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text_at(cr, lx + 26, ly + 6, "remanence +x", 0);
    {
      cairo_text_extents_t e;
      cairo_text_extents(cr, "remanence +x", &e);
      lx += 26 + e.x_advance + 30;
    }
    cairo_set_source_rgb(cr, cm.r, cm.g, cm.b);
    cairo_rectangle(cr, lx, ly - 8, 20, 14);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text_at(cr, lx + 26, ly + 6, "remanence -x", 0);
  }
  for (int side = 0; side < 2; ++side) {
    const mf_shape *sh = side ? after : before;
    const char *const *notes = side ? na : nb;
    double x0 = 40 + side * (panel_w + 40);
    tf t = {s, x0 + 0.5 * (panel_w - s * bw), top + 20 + draw_h, bb[0], bb[1]};
    cairo_set_source_rgb(cr, 0.96, 0.96, 0.97);
    cairo_rectangle(cr, x0 - 10, top - 10, panel_w + 20, draw_h + 50);
    cairo_fill(cr);
    cairo_select_font_face(cr, FONT, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(cr, 20);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text_at(cr, x0, top + 14, side ? "after: designed" : "before: input", 0);
    draw_clamp(cr, &t, sh[0].thickness);
    for (int i = 0; i < n; ++i) draw_shape(cr, &t, &sh[i], n == 1 ? 1.0 : 0.3 + 0.7 * i / (n - 1), i == n - 1);
    /* scale bar: 10 mm */
    double Xs, Ys;
    P(&t, bb[2], bb[1], &Xs, &Ys);
    double bar = 10e-3 * s;
    if (bar > 0.4 * panel_w) bar = 1e-3 * s;
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, Xs - bar - 8, Ys + 18);
    cairo_line_to(cr, Xs - 8, Ys + 18);
    cairo_stroke(cr);
    cairo_select_font_face(cr, FONT, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 15);
    text_at(cr, Xs - 8 - bar / 2, Ys + 12, bar > 5e-3 * s ? "10 mm" : "1 mm", 0.5);
    cairo_set_font_size(cr, 17);
    for (int j = 0; j < n_notes; ++j)
      if (notes && notes[j]) {
        char buf[256];
        snprintf(buf, sizeof buf, "%s", notes[j]);
        text_at(cr, x0, top + draw_h + 75 + 30.0 * j, buf, 0);
      }
  }
done:
  if (cr) {
    if (!err && cairo_status(cr) != CAIRO_STATUS_SUCCESS)
      err = MF_ERROR(cairo_status(cr) == CAIRO_STATUS_NO_MEMORY ? MF_ERR_MEMORY : MF_ERR_INTERNAL,
                     "%s: cannot draw: %s", path, cairo_status_to_string(cairo_status(cr)));
    cairo_destroy(cr);
  }
  if (surf) {
    if (!err) {
      cairo_status_t st;
      if (svg) { cairo_surface_finish(surf); st = cairo_surface_status(surf); }
      else st = cairo_surface_write_to_png_stream(surf, write_fn, f);
      if (st != CAIRO_STATUS_SUCCESS)
        err = MF_ERROR(MF_ERR_IO, "%s: cannot write the picture: %s", path, cairo_status_to_string(st));
    }
    cairo_surface_destroy(surf);
  }
  if (f) {
    int e = mf_atomic_close(f, tmp, path, err == 0);
    if (!err) err = e;
  }
  return err;
}
