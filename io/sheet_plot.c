/* Pictures of folded sheets: axonometric projection, faces shaded by their normal in
 * painter's order, creases coloured by assignment, patches with their magnetization arrows, an
 * axis triad and the field arrow; one panel per state. Geometry only.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_sheet_io.h"
#include "plot_util.h"

#define CELL_W 440.0
#define CELL_H 400.0
#define TITLE_H 36.0
#define MAX_PANELS 12

typedef struct { double ex[3], ey[3], ed[3]; } view;

/* the closed path of a projected triangle P (page units) offset by (ox, oy) */
static void triangle_path(cairo_t *cr, double ox, double oy, const double P[3][2]) {
  cairo_move_to(cr, ox + P[0][0], oy + P[0][1]);
  cairo_line_to(cr, ox + P[1][0], oy + P[1][1]);
  cairo_line_to(cr, ox + P[2][0], oy + P[2][1]);
  cairo_close_path(cr);
}

static void make_view(view *v) {
  double az = -60.0 * MF_PI / 180.0, el = 32.0 * MF_PI / 180.0;
  v->ed[0] = cos(el) * cos(az); v->ed[1] = cos(el) * sin(az); v->ed[2] = sin(el);  /* towards the viewer */
  v->ex[0] = -sin(az); v->ex[1] = cos(az); v->ex[2] = 0.0;
  v->ey[0] = -sin(el) * cos(az); v->ey[1] = -sin(el) * sin(az); v->ey[2] = cos(el);
}
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross3(const double *a, const double *b, double *c) {
  c[0] = a[1] * b[2] - a[2] * b[1]; c[1] = a[2] * b[0] - a[0] * b[2]; c[2] = a[0] * b[1] - a[1] * b[0];
}

typedef struct { double depth; int t; } tri_order;
static int cmp_depth(const void *a, const void *b) {
  double x = ((const tri_order *)a)->depth, y = ((const tri_order *)b)->depth;
  return (x > y) - (x < y);
}

/* barycentric coordinates of flat point p in flat triangle (a, b, c) */
static void bary(const double *a, const double *b, const double *c, const double *p, double w[3]) {
  double d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  w[1] = ((p[0] - a[0]) * (c[1] - a[1]) - (p[1] - a[1]) * (c[0] - a[0])) / d;
  w[2] = ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])) / d;
  w[0] = 1.0 - w[1] - w[2];
}

typedef struct {
  const mf_sheet *s;
  const int *tri, *tf;
  int nt, nv;
  double *X;   /* [2 nv] flat */
  int *edge_of;  /* not used: edges looked up per triangle side */
  view v;
  double scale, cx, cy;  /* device = (cx + scale u, cy - scale w) */
} ctx_t;

static void project(const ctx_t *c, const double *p, double *dx, double *dy) {
  *dx = c->cx + c->scale * dot3(p, c->v.ex);
  *dy = c->cy - c->scale * dot3(p, c->v.ey);
}

static int find_edge(const mf_sheet *s, int a, int b) {
  int ne = mf_sheet_n_edges(s);
  for (int e = 0; e < ne; ++e) {
    const mf_sheet_edge *E = mf_sheet_edge_get(s, e);
    if ((E->v[0] == a && E->v[1] == b) || (E->v[0] == b && E->v[1] == a)) return e;
  }
  return -1;
}

static mf_rgb edge_colour(mf_edge_kind k, double *width) {
  *width = 2.2;
  switch (k) {
    case MF_EDGE_MOUNTAIN: return mf_rgb_hex(0xd62728);
    case MF_EDGE_VALLEY: return mf_rgb_hex(0x1f5fbf);
    case MF_EDGE_FLAT: case MF_EDGE_UNASSIGNED: *width = 1.6; return mf_rgb_hex(0x7f7f7f);
    case MF_EDGE_CUT: *width = 1.6; return mf_rgb_hex(0x2ca02c);
    default: *width = 1.4; return mf_rgb_hex(0x202020);
  }
}

static void arrow(cairo_t *cr, double x0, double y0, double x1, double y1, mf_rgb col, double lw) {
  double dx = x1 - x0, dy = y1 - y0, L = hypot(dx, dy);
  mf_plot_set_rgb(cr, col);
  cairo_set_line_width(cr, lw);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
  if (L < 1e-9) return;
  double ux = dx / L, uy = dy / L, h = fmin(9.0, 0.45 * L);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - h * ux + 0.5 * h * uy, y1 - h * uy - 0.5 * h * ux);
  cairo_line_to(cr, x1 - h * ux - 0.5 * h * uy, y1 - h * uy + 0.5 * h * ux);
  cairo_close_path(cr);
  cairo_fill(cr);
}

/* the face's reference (largest) triangle */
static int face_ref_tri(const ctx_t *c, int f) {
  int best = -1;
  double ba = -1.0;
  for (int t = 0; t < c->nt; ++t) {
    if (c->tf[t] != f) continue;
    const int *v = c->tri + 3 * t;
    double a = fabs((c->X[2 * v[1]] - c->X[2 * v[0]]) * (c->X[2 * v[2] + 1] - c->X[2 * v[0] + 1]) -
                    (c->X[2 * v[1] + 1] - c->X[2 * v[0] + 1]) * (c->X[2 * v[2]] - c->X[2 * v[0]]));
    if (a > ba) { ba = a; best = t; }
  }
  return best;
}

static void draw_panel(ctx_t *c, cairo_t *cr, const double *x, double B, const double fdir[3], double ox, double oy,
                       tri_order *ord) {
  const mf_sheet *s = c->s;
  const double light[3] = {-0.35, -0.45, 0.82};
  /* painter's order: far triangles first */
  for (int t = 0; t < c->nt; ++t) {
    const int *v = c->tri + 3 * t;
    double d = 0;
    for (int k = 0; k < 3; ++k) d += dot3(x + 3 * v[k], c->v.ed);
    ord[t].depth = d / 3.0;
    ord[t].t = t;
  }
  qsort(ord, (size_t)c->nt, sizeof *ord, cmp_depth);
  mf_rgb top = mf_rgb_hex(0xbcd3ea), bottom = mf_rgb_hex(0xe3c9a0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (int q = 0; q < c->nt; ++q) {
    int t = ord[q].t;
    const int *v = c->tri + 3 * t;
    double a[3], b[3], n[3], P[3][2];
    for (int k = 0; k < 3; ++k) { a[k] = x[3 * v[1] + k] - x[3 * v[0] + k]; b[k] = x[3 * v[2] + k] - x[3 * v[0] + k]; }
    cross3(a, b, n);
    double nn = sqrt(dot3(n, n));
    if (nn > 0) for (int k = 0; k < 3; ++k) n[k] /= nn;
    int front = dot3(n, c->v.ed) >= 0;        /* the top side faces the viewer */
    double lam = fabs(dot3(n, light)) / sqrt(dot3(light, light));
    mf_rgb col = mf_rgb_mix(mf_rgb_hex(0x303030), front ? top : bottom, 0.45 + 0.55 * lam);
    for (int k = 0; k < 3; ++k) project(c, x + 3 * v[k], &P[k][0], &P[k][1]);
    cairo_new_path(cr);
    triangle_path(cr, ox, oy, P);
    mf_plot_set_rgb(cr, col);
    cairo_fill_preserve(cr);
    cairo_set_line_width(cr, 0.6);
    mf_plot_set_rgb(cr, mf_rgb_mix(col, mf_rgb_hex(0x000000), 0.12));
    cairo_stroke(cr);
    /* patches on this triangle's face, clipped to the triangle, mapped affinely (on the top side) */
    for (int pi = 0; pi < mf_sheet_n_patches(s); ++pi) {
      const mf_sheet_patch *pq = mf_sheet_patch_get(s, pi);
      if (pq->face != c->tf[t]) continue;
      cairo_save(cr);
      triangle_path(cr, ox, oy, P);
      cairo_clip(cr);
      for (int j = 0; j < pq->n; ++j) {
        double w[3], p3[3] = {0, 0, 0}, dx, dy;
        bary(c->X + 2 * v[0], c->X + 2 * v[1], c->X + 2 * v[2], pq->xy[j], w);
        for (int k = 0; k < 3; ++k)
          for (int z = 0; z < 3; ++z) p3[z] += w[k] * x[3 * v[k] + z];
        project(c, p3, &dx, &dy);
        if (j == 0) cairo_move_to(cr, ox + dx, oy + dy);
        else cairo_line_to(cr, ox + dx, oy + dy);
      }
      cairo_close_path(cr);
      mf_plot_set_rgb(cr, mf_rgb_mix(mf_plot_mag_colour3(pq->magnetization), col, front ? 0.15 : 0.6));
      cairo_fill(cr);
      cairo_restore(cr);
    }
    /* a fixed face: hatched */
    int held = 0;                                              /* a fixed face, or a triangle of fixed vertices */
    for (int k = 0; k < mf_sheet_n_fixed_faces(s) && !held; ++k) held = mf_sheet_fixed_face(s, k, NULL) == c->tf[t];
    if (!held) {
      int nfix = 0;
      for (int k = 0; k < mf_sheet_n_fixed_vertices(s); ++k) {
        int fv = mf_sheet_fixed_vertex(s, k, NULL);
        nfix += fv == v[0] || fv == v[1] || fv == v[2];
      }
      held = nfix >= 3;
    }
    if (held) {
      double bx0 = fmin(P[0][0], fmin(P[1][0], P[2][0])), bx1 = fmax(P[0][0], fmax(P[1][0], P[2][0]));
      double by0 = fmin(P[0][1], fmin(P[1][1], P[2][1])), by1 = fmax(P[0][1], fmax(P[1][1], P[2][1]));
      cairo_save(cr);
      triangle_path(cr, ox, oy, P);
      cairo_clip(cr);
      cairo_set_source_rgba(cr, 0.15, 0.15, 0.18, 0.75);
      cairo_set_line_width(cr, 1.0);
      double hw = by1 - by0;                                   /* 45-degree hatch every 6 px, in page coordinates */
      for (double d = floor((ox + bx0 - hw) / 6) * 6; d < ox + bx1; d += 6) {
        cairo_move_to(cr, d, oy + by1);
        cairo_line_to(cr, d + hw, oy + by0);
      }
      cairo_stroke(cr);
      cairo_restore(cr);
      mf_plot_note("fixed face");
    }
    /* sheet edges along this triangle's sides */
    for (int k = 0; k < 3; ++k) {
      int e = find_edge(s, v[k], v[(k + 1) % 3]);
      if (e < 0) continue;
      double lw;
      mf_rgb ec = edge_colour(mf_sheet_edge_get(s, e)->kind, &lw);
      mf_plot_set_rgb(cr, ec);
      cairo_set_line_width(cr, lw);
      cairo_move_to(cr, ox + P[k][0], oy + P[k][1]);
      cairo_line_to(cr, ox + P[(k + 1) % 3][0], oy + P[(k + 1) % 3][1]);
      cairo_stroke(cr);
    }
  }
  /* magnetization arrows: m~ turned by the face triad, from the patch centroid */
  double Ls = 0.0;
  for (int i = 0; i < c->nv; ++i) Ls = fmax(Ls, hypot(c->X[2 * i], c->X[2 * i + 1]));
  for (int pi = 0; pi < mf_sheet_n_patches(s); ++pi) {
    const mf_sheet_patch *pq = mf_sheet_patch_get(s, pi);
    int t = face_ref_tri(c, pq->face);
    if (t < 0) continue;
    const int *v = c->tri + 3 * t;
    double cen[2] = {0, 0}, area = 0;
    for (int j = 0; j < pq->n; ++j) {
      int k = (j + 1) % pq->n;
      double cr2 = pq->xy[j][0] * pq->xy[k][1] - pq->xy[k][0] * pq->xy[j][1];
      area += cr2;
      cen[0] += (pq->xy[j][0] + pq->xy[k][0]) * cr2;
      cen[1] += (pq->xy[j][1] + pq->xy[k][1]) * cr2;
    }
    if (area == 0) continue;
    cen[0] /= 3 * area; cen[1] /= 3 * area;
    double w[3], p3[3] = {0, 0, 0};
    bary(c->X + 2 * v[0], c->X + 2 * v[1], c->X + 2 * v[2], cen, w);
    for (int k = 0; k < 3; ++k)
      for (int z = 0; z < 3; ++z) p3[z] += w[k] * x[3 * v[k] + z];
    /* triads: reference e_i (flat), deformed t_i */
    double E1[3] = {c->X[2 * v[1]] - c->X[2 * v[0]], c->X[2 * v[1] + 1] - c->X[2 * v[0] + 1], 0}, E3[3] = {0, 0, 1}, E2[3];
    double l = sqrt(dot3(E1, E1));
    for (int z = 0; z < 3; ++z) E1[z] /= l;
    cross3(E3, E1, E2);
    double T1[3], T2[3], T3[3], vv[3];
    for (int z = 0; z < 3; ++z) { T1[z] = x[3 * v[1] + z] - x[3 * v[0] + z]; vv[z] = x[3 * v[2] + z] - x[3 * v[0] + z]; }
    cross3(T1, vv, T3);
    l = sqrt(dot3(T1, T1));
    for (int z = 0; z < 3; ++z) T1[z] /= l;
    l = sqrt(dot3(T3, T3));
    for (int z = 0; z < 3; ++z) T3[z] /= l;
    cross3(T3, T1, T2);
    double m[3];
    double c1 = dot3(pq->magnetization, E1), c2 = dot3(pq->magnetization, E2), c3 = dot3(pq->magnetization, E3);
    double len = fmax(0.9 * sqrt(fabs(area) / 2), 0.08 * Ls);
    for (int z = 0; z < 3; ++z) m[z] = p3[z] + len * (c1 * T1[z] + c2 * T2[z] + c3 * T3[z]);
    double x0, y0, x1, y1;
    project(c, p3, &x0, &y0);
    project(c, m, &x1, &y1);
    arrow(cr, ox + x0, oy + y0, ox + x1, oy + y1, mf_rgb_hex(0xe07b00), 2.2);
  }
  /* axis triad (bottom left) and field arrow (top right) */
  const double ax[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const char *an[3] = {"x", "y", "z"};
  double tx = ox + 40, ty = oy + CELL_H - 40;
  mf_plot_font(cr, 12, 0, 1);
  for (int k = 0; k < 3; ++k) {
    double u = 26 * dot3(ax[k], c->v.ex), w2 = 26 * dot3(ax[k], c->v.ey);
    arrow(cr, tx, ty, tx + u, ty - w2, mf_rgb_hex(0x404040), 1.3);
    mf_plot_text(cr, tx + 1.3 * u, ty - 1.3 * w2, an[k], 0.5, 0.5);
  }
  double fx = ox + CELL_W - 60, fy = oy + 70;
  double u = 30 * dot3(fdir, c->v.ex), w2 = 30 * dot3(fdir, c->v.ey);
  arrow(cr, fx - u, fy + w2, fx + u, fy - w2, mf_rgb_hex(0x7b2cbf), 2.6);
  char buf[64];
  snprintf(buf, sizeof buf, "B = %.4g mT", B * 1e3);
  mf_plot_minus(buf, sizeof buf);
  mf_plot_font(cr, 13, 1, 0);
  mf_plot_set_rgb(cr, mf_rgb_hex(0x202020));
  mf_plot_text(cr, ox + 14, oy + 22, buf, 0.0, 0.5);
}

int mf_plot_sheet(const mf_sheet *s, const double *const *xyz, const double *B, int n, const double fdir[3],
                  const char *title, const char *path) {
  return mf_plot_sheet_g(s, xyz, B, n, fdir, NULL, title, path);
}

int mf_plot_sheet_g(const mf_sheet *s, const double *const *xyz, const double *B, int n, const double fdir[3],
                    const double *g, const char *title, const char *path) {
  int err = 0;
  mf_canvas cv;
  memset(&cv, 0, sizeof cv);
  ctx_t c;
  memset(&c, 0, sizeof c);
  tri_order *ord = NULL;
  MF_CHECK(s && xyz && B && fdir && path, MF_ERR_USAGE, "mf_plot_sheet: NULL argument");
  MF_CHECK(n >= 1 && n <= MAX_PANELS, MF_ERR_USAGE, "mf_plot_sheet: %d states (1 to %d)", n, MAX_PANELS);
  MF_CHECK(mf_canvas_ext_is(path, "png") || mf_canvas_ext_is(path, "svg"), MF_ERR_USAGE,
           "%s: a sheet picture is .png or .svg", path);
  c.s = s;
  mf_sheet_triangles(s, &c.tri, &c.tf, &c.nt);
  MF_CHECK(c.nt > 0, MF_ERR_USAGE, "mf_plot_sheet: the sheet is not triangulated");
  c.nv = mf_sheet_n_vertices(s);
  make_view(&c.v);
  MF_MALLOC_GOTO(c.X, 2 * (size_t)c.nv, double);
  MF_MALLOC_GOTO(ord, c.nt, tri_order);
  for (int i = 0; i < c.nv; ++i) mf_sheet_vertex(s, i, c.X + 2 * i);
  /* a common scale: the bounding box of every state's projection */
  double ulo = INFINITY, uhi = -INFINITY, wlo = INFINITY, whi = -INFINITY;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < c.nv; ++i) {
      double u = dot3(xyz[k] + 3 * i, c.v.ex), w = dot3(xyz[k] + 3 * i, c.v.ey);
      ulo = fmin(ulo, u); uhi = fmax(uhi, u); wlo = fmin(wlo, w); whi = fmax(whi, w);
    }
  double span = fmax(uhi - ulo, whi - wlo);
  MF_CHECK_GOTO(isfinite(span) && span > 0, MF_ERR_USAGE, "mf_plot_sheet: the states have no extent");
  c.scale = fmin((CELL_W - 60) / (uhi - ulo > 0 ? uhi - ulo : span), (CELL_H - 100) / (whi - wlo > 0 ? whi - wlo : span));
  int cols = n < 4 ? n : 4, rows = (n + cols - 1) / cols;
  MF_CALL_GOTO(mf_canvas_open(&cv, path, cols * CELL_W, TITLE_H + rows * CELL_H + 26, 0));
  cairo_t *cr = cv.cr;
  mf_plot_font(cr, 15, 1, 0);
  mf_plot_set_rgb(cr, mf_rgb_hex(0x202020));
  mf_plot_text(cr, 14, TITLE_H * 0.55, title && *title ? title : "folded sheet", 0.0, 0.5);
  for (int k = 0; k < n; ++k) {
    double ox = (k % cols) * CELL_W, oy = TITLE_H + (k / cols) * CELL_H;
    c.cx = 0.5 * CELL_W - c.scale * 0.5 * (ulo + uhi);
    c.cy = 0.5 * CELL_H + 15 + c.scale * 0.5 * (wlo + whi);
    draw_panel(&c, cr, xyz[k], B[k], fdir, ox, oy, ord);
    if (g && sqrt(dot3(g, g)) > 0) {                           /* gravity, projected like the field arrow */
      double gn = sqrt(dot3(g, g)), gd[2] = {dot3(g, c.v.ex) / gn, dot3(g, c.v.ey) / gn};
      if (hypot(gd[0], gd[1]) > 1e-6) mf_plot_gravity(cr, ox + CELL_W - 130, oy + 70, 60 * hypot(gd[0], gd[1]), gd, 14);
      else {
        mf_plot_font(cr, 12, 1, 1);
        cairo_set_source_rgb(cr, 0.1, 0.45, 0.2);
        mf_plot_text(cr, ox + CELL_W - 130, oy + 70, "g along the view", 0.5, 0.5);
        mf_plot_note("gravity");
      }
    }
  }
  /* legend */
  double ly = TITLE_H + rows * CELL_H + 12, lx = 14;
  const struct { mf_edge_kind k; const char *name; } leg[4] = {
      {MF_EDGE_MOUNTAIN, "mountain"}, {MF_EDGE_VALLEY, "valley"}, {MF_EDGE_UNASSIGNED, "flat / unassigned"}, {MF_EDGE_BOUNDARY, "boundary"}};
  mf_plot_font(cr, 12, 0, 0);
  for (int i = 0; i < 4; ++i) {
    double lw;
    mf_plot_set_rgb(cr, edge_colour(leg[i].k, &lw));
    cairo_set_line_width(cr, lw + 0.6);
    cairo_move_to(cr, lx, ly);
    cairo_line_to(cr, lx + 24, ly);
    cairo_stroke(cr);
    mf_plot_set_rgb(cr, mf_rgb_hex(0x202020));
    mf_plot_text(cr, lx + 30, ly, leg[i].name, 0.0, 0.5);
    lx += 44 + mf_plot_text_width(cr, leg[i].name);
  }
  arrow(cr, lx, ly, lx + 24, ly, mf_rgb_hex(0xe07b00), 2.2);
  mf_plot_set_rgb(cr, mf_rgb_hex(0x202020));
  mf_plot_text(cr, lx + 30, ly, "patch magnetization", 0.0, 0.5);
  lx += 44 + mf_plot_text_width(cr, "patch magnetization");
  arrow(cr, lx, ly, lx + 24, ly, mf_rgb_hex(0x7b2cbf), 2.6);
  mf_plot_set_rgb(cr, mf_rgb_hex(0x202020));
  mf_plot_text(cr, lx + 30, ly, "field", 0.0, 0.5);
  lx += 44 + mf_plot_text_width(cr, "field");
  if (strstr(mf_plot_notes(), "fixed face")) {
    cairo_set_source_rgba(cr, 0.15, 0.15, 0.18, 0.75);
    cairo_set_line_width(cr, 1.0);
    for (int k = 0; k < 4; ++k) { cairo_move_to(cr, lx + 6 * k, ly + 6); cairo_line_to(cr, lx + 6 * k + 12, ly - 6); }
    cairo_stroke(cr);
    mf_plot_set_rgb(cr, mf_rgb_hex(0x202020));
    mf_plot_text(cr, lx + 36, ly, "fixed face", 0.0, 0.5);
    lx += 50 + mf_plot_text_width(cr, "fixed face");
  }
  {
    int np = mf_sheet_n_patches(s);
    double md[3 * 8];
    int nd = 0;
    for (int i = 0; i < np && nd < 8; ++i) {
      const mf_sheet_patch *pq = mf_sheet_patch_get(s, i);
      md[3 * nd] = pq->magnetization[0]; md[3 * nd + 1] = pq->magnetization[1]; md[3 * nd + 2] = pq->magnetization[2];
      ++nd;
    }
    if (nd) mf_plot_mag_key3(cr, lx, ly, 12, md, nd);
  }
  mf_plot_scale_bar(cr, cols * CELL_W - 14, TITLE_H * 0.55, c.scale, 0.18 * CELL_W, 12);
done:
  if (cv.cr || cv.f) {
    int e2 = mf_canvas_close(&cv, path, !err);
    if (!err) err = e2;
  }
  mf_free(c.X);
  mf_free(ord);
  return err;
}
