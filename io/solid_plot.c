/* Picture of 3D FE states with cairo (`simulate --engine fe --dim 3 --plot`): the deformed solid
 * of 10-node tetrahedra (a strip, seen with the bending plane x-y facing the viewer, tilted about
 * x to show the top face and the width) or of 18-node wedges (a sheet, seen from above as
 * io/sheet_plot.c sees it), one panel per state on a common scale. The outer surface is the set of
 * element faces that belong to one element only; each 6-node boundary triangle is drawn as four
 * flat triangles through its mid-side nodes (a 9-node quadrilateral as eight, through its edge
 * nodes and centre), Lambert-shaded and painted far to near. Fill: the written magnetization
 * direction by the colour rule of every picture, a sheet's crease strips a darker grey; the box
 * edges of the solid (the faces' sharp edges) drawn dark, region borders lighter, the undeformed
 * ones faint and dashed; a strip's clamps as hatched walls, a sheet's fixed nodes on hatched
 * blocks; the field, gravity, a scale bar and the magnetization key.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_fe_io.h"

#include <cairo.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_util.h"

#define FIG_W 1400.0
#define PAD 24.0
#define HEAD 96.0        /* title and key row */
#define LAB 34.0         /* a panel's label row */
#define MAX_PANELS 12
#define MARGIN_X 70.0    /* px each side of the drawing in a panel: the axis triad */
#define MARGIN_Y 30.0
#define ROD_BINS 8       /* magnetization arrows along a magnetic substrate */
#define SHARP_COS 0.866  /* faces meeting at more than 30 degrees: a box edge of the solid */

/* ================================================================ the outer surface */

/* A boundary face: nc = 3 corners (a 6-node triangle: mid-side nodes 3 (0-1), 4 (1-2), 5 (2-0)) or
 * 4 (a 9-node quadrilateral of a wedge: mid-side 4 (0-1) .. 7 (3-0), centre 8), ordered so that
 * the face's normal points out of the solid; its element; which sides are edges of the solid (1)
 * or borders of a region (2). */
typedef struct {
  int n[9];
  int nc;
  int e;
  unsigned char sharp[4];
} bface;

typedef struct {
  bface *f;
  int nf;
} surface;

/* VTK quadratic tetrahedron: the mid-side node of corners i, j; the faces (corners, opposite) */
static const int TET_MID[4][4] = {{-1, 4, 6, 7}, {4, -1, 5, 8}, {6, 5, -1, 9}, {7, 8, 9, -1}};
static const int TET_FACE[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {1, 2, 3, 0}, {0, 2, 3, 1}};
/* VTK biquadratic-quadratic wedge (bottom 0 1 2 counter-clockwise from above, top 3 4 5): its five
 * faces as bface slots, outwards for a positively oriented wedge (the two triangles, then the
 * quadrilaterals (0 1 4 3) (1 2 5 4) (2 0 3 5) with their edge nodes and centres) */
static const int WEDGE_FACE[5][9] = {{0, 2, 1, 8, 7, 6, -1, -1, -1}, {3, 4, 5, 9, 10, 11, -1, -1, -1},
                                     {0, 1, 4, 3, 6, 13, 9, 12, 15}, {1, 2, 5, 4, 7, 14, 10, 13, 16},
                                     {2, 0, 3, 5, 8, 12, 11, 14, 17}};
/* the four flat triangles of a 6-node triangle, and which parent side each of their sides lies on */
static const int SUB[4][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}};
static const int SUB_SIDE[4][3] = {{0, -1, 2}, {0, 1, -1}, {-1, 1, 2}, {-1, -1, -1}};
/* the eight flat triangles of a 9-node quadrilateral (corner k, its side's midpoint, the centre;
 * corner k, the centre, the previous side's midpoint) and their sides on the parent's */
static const int QSUB[8][3] = {{0, 4, 8}, {0, 8, 7}, {1, 5, 8}, {1, 8, 4}, {2, 6, 8}, {2, 8, 5}, {3, 7, 8}, {3, 8, 6}};
static const int QSUB_SIDE[8][3] = {{0, -1, -1}, {-1, -1, 3}, {1, -1, -1}, {-1, -1, 0},
                                    {2, -1, -1}, {-1, -1, 1}, {3, -1, -1}, {-1, -1, 2}};

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross3(const double *a, const double *b, double *c) {
  c[0] = a[1] * b[2] - a[2] * b[1]; c[1] = a[2] * b[0] - a[0] * b[2]; c[2] = a[0] * b[1] - a[1] * b[0];
}
static void normalize3(double *a) {
  double l = sqrt(dot3(a, a));
  if (l > 0) for (int k = 0; k < 3; ++k) a[k] /= l;
}
/* unit normal of the flat triangle (a, b, c) of positions x [3 n] */
static void tri_normal(const double *x, int a, int b, int c, double *nrm) {
  double p[3], q[3];
  for (int k = 0; k < 3; ++k) { p[k] = x[3 * b + k] - x[3 * a + k]; q[k] = x[3 * c + k] - x[3 * a + k]; }
  cross3(p, q, nrm);
  normalize3(nrm);
}
/* unit normal of a boundary face at positions x: its corner triangle, or a quadrilateral's
 * diagonals' cross product */
static void face_normal(const double *x, const bface *b, double *nrm) {
  if (b->nc == 3) { tri_normal(x, b->n[0], b->n[1], b->n[2], nrm); return; }
  double p[3], q[3];
  for (int k = 0; k < 3; ++k) {
    p[k] = x[3 * b->n[2] + k] - x[3 * b->n[0] + k];
    q[k] = x[3 * b->n[3] + k] - x[3 * b->n[1] + k];
  }
  cross3(p, q, nrm);
  normalize3(nrm);
}
/* the flat triangles of a face (4 or 8) and their sides on the face's */
static int face_subs(const bface *b, const int (**sub)[3], const int (**side)[3]) {
  if (b->nc == 3) { *sub = SUB; *side = SUB_SIDE; return 4; }
  *sub = QSUB; *side = QSUB_SIDE;
  return 8;
}
/* the flat triangles of every face of s */
static int surface_nsub(const surface *s) {
  int n = 0;
  for (int i = 0; i < s->nf; ++i) n += s->f[i].nc == 3 ? 4 : 8;
  return n;
}

static int elem_faces(const mf_fe3d_fields *f) { return f->nodes_per_element == 18 ? 5 : 4; }

static void sort_ints(int *v, int n) {
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && v[j - 1] > v[j]; --j) { int t = v[j]; v[j] = v[j - 1]; v[j - 1] = t; }
}

static unsigned long hash_ints(const int *v, int n) {
  uint64_t h = 1469598103934665603ull;                         /* FNV-1a over the node numbers */
  for (int i = 0; i < n; ++i) { h ^= (uint64_t)(uint32_t)v[i]; h *= 1099511628211ull; }
  return (unsigned long)(h ^ (h >> 29));
}

/* the boundary face of tetrahedron e's local face lf, its corners turned to face outwards in the
 * reference configuration (the opposite corner on the inner side) */
static void face_make_tet(const mf_fe3d_fields *f, int e, int lf, bface *b) {
  const int *c = f->conn + 10 * e, *F = TET_FACE[lf];
  int l0 = F[0], l1 = F[1], l2 = F[2];
  double nrm[3], d[3];
  tri_normal(f->xyz, c[l0], c[l1], c[l2], nrm);
  for (int k = 0; k < 3; ++k) d[k] = f->xyz[3 * c[F[3]] + k] - f->xyz[3 * c[l0] + k];
  if (dot3(nrm, d) > 0) { int t = l1; l1 = l2; l2 = t; }
  b->n[0] = c[l0]; b->n[1] = c[l1]; b->n[2] = c[l2];
  b->n[3] = c[TET_MID[l0][l1]]; b->n[4] = c[TET_MID[l1][l2]]; b->n[5] = c[TET_MID[l2][l0]];
  b->nc = 3;
  b->e = e;
  memset(b->sharp, 0, sizeof b->sharp);
}

/* the boundary face of wedge e's local face lf, turned outwards in the reference configuration
 * (the wedge's corner centroid on the inner side; reversed for a wedge of the other orientation) */
static void face_make_wedge(const mf_fe3d_fields *f, int e, int lf, bface *b) {
  const int *c = f->conn + 18 * (size_t)e, *F = WEDGE_FACE[lf];
  int nc = lf < 2 ? 3 : 4;
  double nrm[3], d[3];
  for (int a = 0; a < 9; ++a) b->n[a] = F[a] < 0 ? -1 : c[F[a]];
  b->nc = nc;
  b->e = e;
  memset(b->sharp, 0, sizeof b->sharp);
  face_normal(f->xyz, b, nrm);
  for (int k = 0; k < 3; ++k) {                                /* the corner centroid - the face's corner 0 */
    d[k] = -f->xyz[3 * b->n[0] + k];
    for (int a = 0; a < 6; ++a) d[k] += f->xyz[3 * c[a] + k] / 6.0;
  }
  if (dot3(nrm, d) <= 0) return;
  int r[9];                                                    /* corners 0, nc-1, .., 1; sides reversed */
  memcpy(r, b->n, sizeof r);
  for (int k = 1; k < nc; ++k) b->n[k] = r[nc - k];
  for (int k = 0; k < nc; ++k) b->n[nc + k] = r[nc + nc - 1 - k];
}

/* element e's local face lf: its sorted corners in key [4] (-1 after a triangle's three); the
 * number of corners */
static int face_key(const mf_fe3d_fields *f, int e, int lf, int *key) {
  int npe = f->nodes_per_element, nc = npe == 18 && lf >= 2 ? 4 : 3;
  const int *c = f->conn + (size_t)npe * e;
  for (int k = 0; k < 4; ++k) key[k] = k >= nc ? -1 : npe == 18 ? c[WEDGE_FACE[lf][k]] : c[TET_FACE[lf][k]];
  sort_ints(key, nc);
  return nc;
}

/* The faces of one element only: every element face counted in an open-addressing table of its
 * sorted corners (key [4 cap], count, first owner nfe e + lf). */
static int surface_faces(const mf_fe3d_fields *f, surface *s) {
  int err = 0, nfe = elem_faces(f), nt = nfe * f->n_elements, cap = 1, nb = 0;
  int *key = NULL, *cnt = NULL, *own = NULL;
  while (cap < 2 * nt) cap *= 2;
  MF_MALLOC_GOTO(key, 4 * (size_t)cap, int);
  MF_MALLOC_GOTO(cnt, cap, int);
  MF_MALLOC_GOTO(own, cap, int);
  for (int i = 0; i < cap; ++i) cnt[i] = 0;
  for (int t = 0; t < nt; ++t) {
    int v[4], nc = face_key(f, t / nfe, t % nfe, v);
    unsigned long h = hash_ints(v, nc) & (unsigned long)(cap - 1);
    while (cnt[h] && memcmp(key + 4 * h, v, sizeof v) != 0) h = (h + 1) & (unsigned long)(cap - 1);
    if (!cnt[h]) { memcpy(key + 4 * h, v, sizeof v); own[h] = t; }
    nb += cnt[h] == 0 ? 1 : cnt[h] == 1 ? -1 : 0;
    cnt[h]++;
  }
  MF_CHECK_GOTO(nb > 0, MF_ERR_USAGE, "3D picture: the mesh of %d elements has no boundary faces", f->n_elements);
  MF_MALLOC_GOTO(s->f, nb, bface);
  for (int h = 0; h < cap; ++h) {
    if (cnt[h] != 1) continue;
    if (nfe == 4) face_make_tet(f, own[h] / 4, own[h] % 4, &s->f[s->nf++]);
    else face_make_wedge(f, own[h] / nfe, own[h] % nfe, &s->f[s->nf++]);
  }
done:
  mf_free(key);
  mf_free(cnt);
  mf_free(own);
  return err;
}

/* The sharp sides of the boundary faces (1): a side whose two faces' reference normals differ by
 * more than 30 degrees (or with one face only); else 2 where the two faces' elements lie in
 * different regions (a patch's border). Sides hashed by their sorted corner pair. */
static int surface_sharp(const mf_fe3d_fields *f, surface *s) {
  int err = 0, ns = 0, cap = 1;
  int *key = NULL, *side = NULL, *cnt = NULL;
  double *nrm = NULL;
  for (int i = 0; i < s->nf; ++i) ns += s->f[i].nc;
  while (cap < 2 * ns) cap *= 2;
  MF_MALLOC_GOTO(key, 2 * (size_t)cap, int);
  MF_MALLOC_GOTO(side, 2 * (size_t)cap, int);
  MF_MALLOC_GOTO(cnt, cap, int);
  MF_MALLOC_GOTO(nrm, 3 * (size_t)s->nf, double);
  for (int i = 0; i < cap; ++i) cnt[i] = 0;
  for (int i = 0; i < s->nf; ++i) face_normal(f->xyz, &s->f[i], nrm + 3 * i);
  for (int q = 0; q < 4 * s->nf; ++q) {                        /* side q % 4 of face q / 4 */
    const bface *b = &s->f[q / 4];
    if (q % 4 >= b->nc) continue;
    int a = b->n[q % 4], c = b->n[(q % 4 + 1) % b->nc], v[2] = {a < c ? a : c, a < c ? c : a};
    unsigned long h = hash_ints(v, 2) & (unsigned long)(cap - 1);
    while (cnt[h] && (key[2 * h] != v[0] || key[2 * h + 1] != v[1])) h = (h + 1) & (unsigned long)(cap - 1);
    if (!cnt[h]) { key[2 * h] = v[0]; key[2 * h + 1] = v[1]; }
    if (cnt[h] < 2) side[2 * h + cnt[h]] = q;
    cnt[h]++;
  }
  for (int h = 0; h < cap; ++h) {
    if (!cnt[h]) continue;
    int q0 = side[2 * h], q1 = cnt[h] >= 2 ? side[2 * h + 1] : -1;
    int sharp = q1 < 0 || cnt[h] > 2 || dot3(nrm + 3 * (q0 / 4), nrm + 3 * (q1 / 4)) < SHARP_COS;
    if (!sharp && f->region[s->f[q0 / 4].e] != f->region[s->f[q1 / 4].e]) sharp = 2;   /* a region's border */
    s->f[q0 / 4].sharp[q0 % 4] = (unsigned char)sharp;
    if (q1 >= 0) s->f[q1 / 4].sharp[q1 % 4] = (unsigned char)sharp;
  }
done:
  mf_free(key);
  mf_free(side);
  mf_free(cnt);
  mf_free(nrm);
  return err;
}

/* ================================================================ the view */

/* Orthographic view: device = (ox + s (p.ex - cu), oy - s (p.ey - cw)); ed points to the viewer. */
typedef struct {
  double ex[3], ey[3], ed[3];
  double s, cu, cw, ox, oy;
} view3;

/* A strip: the bending plane x-y facing the viewer, tilted 30 degrees about x so that the top face
 * and the width z show: x across the page at full length, y up at cos 30 = 0.87 of it. A sheet
 * (z up): the folded sheet's view of io/sheet_plot.c, from above at 32 degrees elevation, azimuth
 * -60 degrees (the viewer on the +x, -y side). */
static void view_make(view3 *v, int sheet) {
  if (sheet) {
    double az = -60.0 * MF_PI / 180.0, el = 32.0 * MF_PI / 180.0;
    v->ed[0] = cos(el) * cos(az); v->ed[1] = cos(el) * sin(az); v->ed[2] = sin(el);
    v->ex[0] = -sin(az); v->ex[1] = cos(az); v->ex[2] = 0.0;
    v->ey[0] = -sin(el) * cos(az); v->ey[1] = -sin(el) * sin(az); v->ey[2] = cos(el);
    return;
  }
  double el = 30.0 * MF_PI / 180.0;
  v->ex[0] = 1.0; v->ex[1] = 0.0; v->ex[2] = 0.0;
  v->ey[0] = 0.0; v->ey[1] = cos(el); v->ey[2] = -sin(el);
  v->ed[0] = 0.0; v->ed[1] = sin(el); v->ed[2] = cos(el);
}
static void view_xy(const view3 *v, const double *p, double *x, double *y) {
  *x = v->ox + v->s * (dot3(p, v->ex) - v->cu);
  *y = v->oy - v->s * (dot3(p, v->ey) - v->cw);
}
/* a direction d [3] on the page (y up), scaled by its share in the picture plane */
static void view_dir(const view3 *v, const double *d, double *px, double *py) {
  double n = sqrt(dot3(d, d));
  *px = n > 0 ? dot3(d, v->ex) / n : 0.0;
  *py = n > 0 ? dot3(d, v->ey) / n : 0.0;
}

/* deformed positions X [3 n] of a state */
static void state_positions(const mf_fe3d_fields *f, double *X) {
  for (int i = 0; i < 3 * f->n_nodes; ++i) X[i] = f->xyz[i] + f->u[i];
}

/* ================================================================ drawing */

typedef struct {
  float depth;
  int face;
  int sub;
} subtri;

static int cmp_depth(const void *a, const void *b) {
  float x = ((const subtri *)a)->depth, y = ((const subtri *)b)->depth;
  return (x > y) - (x < y);
}

/* a sheet's crease strip where not magnetic: the substrate's grey a shade darker and cooler */
static mf_rgb crease_grey(void) { return mf_rgb_mix(mf_plot_nonmagnetic(), mf_rgb_hex(0x7f7f8c), 0.3); }

static mf_rgb elem_colour(const mf_fe3d_fields *f, int e) {
  const double *m = f->mref ? f->mref + 3 * e : NULL;
  if (m && dot3(m, m) > 0) return mf_plot_mag_colour3(m);
  return f->region[e] < 0 ? crease_grey() : mf_plot_nonmagnetic();
}

/* side k of a face through its mid-side node (a path; positions X) */
static void face_side_path(cairo_t *cr, const view3 *v, const double *X, const bface *b, int k, int move) {
  double x, y;
  view_xy(v, X + 3 * b->n[k], &x, &y);
  if (move) cairo_move_to(cr, x, y); else cairo_line_to(cr, x, y);
  view_xy(v, X + 3 * b->n[b->nc + k], &x, &y);
  cairo_line_to(cr, x, y);
  view_xy(v, X + 3 * b->n[(k + 1) % b->nc], &x, &y);
  cairo_line_to(cr, x, y);
}

/* The undeformed solid's sharp edges, faint and dashed, in one stroke (hidden ones too). */
static void draw_reference_edges(cairo_t *cr, const view3 *v, const surface *s, const double *xyz) {
  cairo_new_path(cr);
  for (int i = 0; i < s->nf; ++i)
    for (int k = 0; k < s->f[i].nc; ++k)
      if (s->f[i].sharp[k] == 1) face_side_path(cr, v, xyz, &s->f[i], k, 1);
  double dash[2] = {5.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0.0);
  cairo_set_source_rgba(cr, 0.2, 0.2, 0.28, 0.45);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0.0);
}

/* The front-facing flat triangles of the surface at positions X, far first, into t
 * [surface_nsub]; returns how many. */
static int surface_order(const view3 *v, const surface *s, const double *X, subtri *t) {
  int n = 0;
  for (int i = 0; i < s->nf; ++i) {
    const int (*sub)[3], (*sd)[3];
    int ns = face_subs(&s->f[i], &sub, &sd);
    for (int q = 0; q < ns; ++q) {
      const int *c = sub[q];
      int a = s->f[i].n[c[0]], b = s->f[i].n[c[1]], d = s->f[i].n[c[2]];
      double nrm[3], mid[3];
      tri_normal(X, a, b, d, nrm);
      if (dot3(nrm, v->ed) <= 0) continue;                     /* facing away: hidden on a closed surface */
      for (int k = 0; k < 3; ++k) mid[k] = (X[3 * a + k] + X[3 * b + k] + X[3 * d + k]) / 3.0;
      t[n].depth = (float)dot3(mid, v->ed);
      t[n].face = i;
      t[n].sub = q;
      ++n;
    }
  }
  qsort(t, (size_t)n, sizeof *t, cmp_depth);
  return n;
}

/* one flat triangle: Lambert-shaded fill (stroked in its own colour to close the seams), the
 * faint element sides and the dark sharp edges on it */
static void draw_subtri(cairo_t *cr, const view3 *v, const mf_fe3d_fields *f, const surface *s, const double *X,
                        const subtri *t) {
  const bface *b = &s->f[t->face];
  const int (*sub)[3], (*sd)[3];
  face_subs(b, &sub, &sd);
  const int *c = sub[t->sub];
  double nrm[3], light[3], P[3][2];
  for (int k = 0; k < 3; ++k) light[k] = -0.45 * v->ex[k] + 0.65 * v->ey[k] + 0.62 * v->ed[k];
  normalize3(light);
  tri_normal(X, b->n[c[0]], b->n[c[1]], b->n[c[2]], nrm);
  double lam = fmax(0.0, dot3(nrm, light));
  mf_rgb col = mf_rgb_mix(mf_rgb_hex(0x1a1a22), elem_colour(f, b->e), 0.42 + 0.58 * lam);
  for (int k = 0; k < 3; ++k) view_xy(v, X + 3 * b->n[c[k]], &P[k][0], &P[k][1]);
  cairo_move_to(cr, P[0][0], P[0][1]);
  cairo_line_to(cr, P[1][0], P[1][1]);
  cairo_line_to(cr, P[2][0], P[2][1]);
  cairo_close_path(cr);
  mf_plot_set_rgb(cr, col);
  cairo_fill_preserve(cr);
  cairo_set_line_width(cr, 0.6);
  cairo_stroke(cr);
  for (int k = 0; k < 3; ++k) {
    int side = sd[t->sub][k];
    if (side < 0) continue;
    cairo_move_to(cr, P[k][0], P[k][1]);
    cairo_line_to(cr, P[(k + 1) % 3][0], P[(k + 1) % 3][1]);
    if (b->sharp[side] == 1) { cairo_set_source_rgba(cr, 0.1, 0.1, 0.15, 0.95); cairo_set_line_width(cr, 1.3); }
    else if (b->sharp[side] == 2) { cairo_set_source_rgba(cr, 0.1, 0.1, 0.15, 0.6); cairo_set_line_width(cr, 0.9); }
    else { cairo_set_source_rgba(cr, 0.1, 0.1, 0.15, 0.13); cairo_set_line_width(cr, 0.5); }
    cairo_stroke(cr);
  }
}

/* hatching of the current path (kept as the clip) every 6 px at 45 degrees over box bb */
static void hatch_clip(cairo_t *cr, const double bb[4]) {
  cairo_clip(cr);
  cairo_set_source_rgba(cr, 0.15, 0.15, 0.18, 0.8);
  cairo_set_line_width(cr, 1.0);
  double hw = bb[3] - bb[1];
  for (double d = floor((bb[0] - hw) / 6) * 6; d < bb[2]; d += 6) {
    cairo_move_to(cr, d, bb[3]);
    cairo_line_to(cr, d + hw, bb[1]);
  }
  cairo_stroke(cr);
  cairo_reset_clip(cr);
}

/* one face of a box: corners Q [4][3]; filled by its shade, outlined, hatched */
static void draw_quad(cairo_t *cr, const view3 *v, const double Q[4][3], double grey) {
  double bb[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
  cairo_new_path(cr);
  for (int k = 0; k < 4; ++k) {
    double px, py;
    view_xy(v, Q[k], &px, &py);
    if (k == 0) cairo_move_to(cr, px, py); else cairo_line_to(cr, px, py);
    bb[0] = fmin(bb[0], px); bb[1] = fmin(bb[1], py); bb[2] = fmax(bb[2], px); bb[3] = fmax(bb[3], py);
  }
  cairo_close_path(cr);
  cairo_set_source_rgb(cr, grey, grey, grey + 0.03);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.28);
  cairo_set_line_width(cr, 1.4);
  cairo_stroke_preserve(cr);
  hatch_clip(cr, bb);
}

/* The wall block of a clamp against the fixed nodes of one end (side 0: the start, the smaller
 * reference x; 1: the end) at positions X, larger than their extent in y and z: corners b0, b1.
 * 0 when that end holds no fixed node. */
static int clamp_box(const mf_fe3d_fields *f, const double *X, int side, double b0[3], double b1[3]) {
  double x0 = INFINITY, x1 = -INFINITY, lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  if (!f->fixed) return 0;
  for (int n = 0; n < f->n_nodes; ++n) { x0 = fmin(x0, f->xyz[3 * n]); x1 = fmax(x1, f->xyz[3 * n]); }
  int cnt = 0;
  for (int n = 0; n < f->n_nodes; ++n) {
    if (!f->fixed[n] || (f->xyz[3 * n] > 0.5 * (x0 + x1)) != side) continue;
    for (int k = 0; k < 3; ++k) { lo[k] = fmin(lo[k], X[3 * n + k]); hi[k] = fmax(hi[k], X[3 * n + k]); }
    ++cnt;
  }
  if (!cnt) return 0;
  double pad = 0.35 * fmax(hi[1] - lo[1], hi[2] - lo[2]), xc = 0.5 * (lo[0] + hi[0]), out = side ? 1.0 : -1.0;
  b0[0] = fmin(xc, xc + 1.6 * out * pad); b0[1] = lo[1] - pad; b0[2] = lo[2] - pad;
  b1[0] = fmax(xc, xc + 1.6 * out * pad); b1[1] = hi[1] + pad; b1[2] = hi[2] + pad;
  return 1;
}

/* The faces of the block b0 .. b1 that face the viewer, hatched; those normal to axis up lighter. */
static void draw_block(cairo_t *cr, const view3 *v, const double b0[3], const double b1[3], int up) {
  cairo_save(cr);
  for (int ax = 0; ax < 3; ++ax)                               /* the faces normal to axis ax */
    for (int sg = 0; sg < 2; ++sg) {
      if ((sg ? 1.0 : -1.0) * v->ed[ax] <= 1e-9) continue;     /* facing away */
      int a1 = (ax + 1) % 3, a2 = (ax + 2) % 3;
      double Q[4][3];
      for (int k = 0; k < 4; ++k) {
        Q[k][ax] = sg ? b1[ax] : b0[ax];
        Q[k][a1] = (k == 1 || k == 2) ? b1[a1] : b0[a1];
        Q[k][a2] = (k >= 2) ? b1[a2] : b0[a2];
      }
      draw_quad(cr, v, Q, ax == up ? 0.9 : 0.78);
    }
  cairo_restore(cr);
}

/* A clamp: its wall block, drawn before the solid. */
static void draw_clamp(cairo_t *cr, const view3 *v, const mf_fe3d_fields *f, const double *X, int side) {
  double b0[3], b1[3];
  if (!clamp_box(f, X, side, b0, b1)) return;
  draw_block(cr, v, b0, b1, 1);
  mf_plot_note("clamp");
}

/* ================================================================ a sheet's supports */

/* A sheet's supports: ws [2 n_nodes] and box [6 n_nodes] workspace, pad (m) the blocks' margin. */
typedef struct {
  int *ws;
  double *box;
  double pad;
} supports;

static int uf_root(int *par, int i) {
  while (par[i] != i) { par[i] = par[par[i]]; i = par[i]; }   /* path halving */
  return i;
}

/* The fixed nodes of a sheet joined into groups through the elements they share (a fixed panel's
 * bottom, a vertex's column of nodes), each group's extent at positions X (lo [3], hi [3]) into
 * sp->box [6 group]; the number of groups (0 without fixed nodes). */
static int support_groups(const mf_fe3d_fields *f, const double *X, const supports *sp) {
  int *par = sp->ws, *grp = sp->ws + f->n_nodes, ng = 0, npe = f->nodes_per_element;
  double *box = sp->box;
  if (!f->fixed) return 0;
  for (int i = 0; i < f->n_nodes; ++i) { par[i] = f->fixed[i] ? i : -1; grp[i] = -1; }
  for (int e = 0; e < f->n_elements; ++e) {
    int r0 = -1;
    for (int a = 0; a < npe; ++a) {
      int nd = f->conn[(size_t)npe * e + a];
      if (par[nd] < 0) continue;
      int r = uf_root(par, nd);
      if (r0 < 0) r0 = r;
      else if (r != r0) par[r] = r0;
    }
  }
  for (int i = 0; i < f->n_nodes; ++i) {
    if (par[i] < 0) continue;
    int r = uf_root(par, i);
    if (grp[r] < 0) {
      grp[r] = ng++;
      for (int k = 0; k < 3; ++k) { box[6 * grp[r] + k] = INFINITY; box[6 * grp[r] + 3 + k] = -INFINITY; }
    }
    double *b = box + 6 * grp[r];
    for (int k = 0; k < 3; ++k) { b[k] = fmin(b[k], X[3 * i + k]); b[3 + k] = fmax(b[3 + k], X[3 * i + k]); }
  }
  return ng;
}

/* the support block under a group of extent b [6]: its plan widened by pad, pad deep below the
 * group's lowest node */
static void support_block(const double *b, double pad, double b0[3], double b1[3]) {
  b0[0] = b[0] - pad; b0[1] = b[1] - pad; b0[2] = b[2] - pad;
  b1[0] = b[3] + pad; b1[1] = b[4] + pad; b1[2] = b[2];
}

/* A sheet's supports as hatched blocks under their fixed nodes, drawn before the solid. */
static void draw_supports(cairo_t *cr, const view3 *v, const mf_fe3d_fields *f, const double *X, const supports *sp) {
  int ng = support_groups(f, X, sp);
  for (int g = 0; g < ng; ++g) {
    double b0[3], b1[3];
    support_block(sp->box + 6 * g, sp->pad, b0, b1);
    draw_block(cr, v, b0, b1, 2);
  }
  if (ng) mf_plot_note("support");
}

/* Magnetization arrows: per patch the mean current direction of its elements, drawn on the front
 * face (the reference z largest) at the mean deformed position of the patch's corners there (its
 * elements' centroids when it has none there; a sheet's patch: its wedges' top corners); a
 * magnetic substrate in ROD_BINS pieces along x.
 * acc [8 (nreg + 1 + ROD_BINS)]: position (3), direction (3), count, front-face count per group. */
static void draw_mag_arrows(cairo_t *cr, const view3 *v, const mf_fe3d_fields *f, const double *X, int nreg, double *acc) {
  int ng = nreg + 1 + ROD_BINS;
  double x0 = INFINITY, x1 = -INFINITY, zf = -INFINITY;
  for (int n = 0; n < f->n_nodes; ++n) { x0 = fmin(x0, f->xyz[3 * n]); x1 = fmax(x1, f->xyz[3 * n]); zf = fmax(zf, f->xyz[3 * n + 2]); }
  double tol = 1e-9 * (x1 - x0);
  memset(acc, 0, (size_t)(8 * ng) * sizeof *acc);
  for (int pass = 0; pass < 2; ++pass)                         /* 0: front-face corners; 1: centroids where none */
    for (int e = 0; e < f->n_elements; ++e) {
      const double *md = f->mdir + 3 * e;
      int r = f->region[e], g = r, c0 = f->conn[(size_t)f->nodes_per_element * e];
      if (r < 0 || r > nreg || dot3(md, md) == 0.0) continue;
      if (r == 0) {
        int b = (int)floor(ROD_BINS * (f->xyz[3 * c0] - x0) / (x1 - x0 + 1e-300));
        g = nreg + 1 + (b < 0 ? 0 : b >= ROD_BINS ? ROD_BINS - 1 : b);
      }
      if (pass == 1 && acc[8 * g + 7] > 0) continue;            /* drawn on the front face */
      int got = 0, k0 = f->sheet ? 3 : 0, k1 = f->sheet ? 6 : 4;
      for (int k = k0; k < k1; ++k) {
        int nd = f->conn[(size_t)f->nodes_per_element * e + k];
        if (pass == 0 && !f->sheet && f->xyz[3 * nd + 2] < zf - tol) continue;
        for (int z = 0; z < 3; ++z) acc[8 * g + z] += X[3 * nd + z];
        ++got;
      }
      if (!got) continue;
      for (int z = 0; z < 3; ++z) acc[8 * g + 3 + z] += got * md[z];
      acc[8 * g + 6] += got;
      if (pass == 0) acc[8 * g + 7] += got;
    }
  for (int g = 1; g < ng; ++g) {
    double c = acc[8 * g + 6], p[3], mx, my, x, y, len = 34.0;
    if (!(c > 0)) continue;
    for (int z = 0; z < 3; ++z) p[z] = acc[8 * g + z] / c;
    view_dir(v, acc + 8 * g + 3, &mx, &my);
    view_xy(v, p, &x, &y);
    double ax0 = x - 0.5 * len * mx, ay0 = y + 0.5 * len * my, ax1 = x + 0.5 * len * mx, ay1 = y - 0.5 * len * my;
    cairo_set_source_rgb(cr, 1, 1, 1);
    mf_plot_arrow(cr, ax0, ay0, ax1, ay1, 5.0, 13.0, 1);
    cairo_set_source_rgb(cr, 0.07, 0.07, 0.07);
    mf_plot_arrow(cr, ax0, ay0, ax1, ay1, 2.2, 10.5, 1);
  }
}

/* the axes x, y, z from (x, y) as the view shows them */
static void draw_triad(cairo_t *cr, const view3 *v, double x, double y) {
  static const double ax[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  static const char *name[3] = {"x", "y", "z"};
  mf_plot_font(cr, 13, 0, 1);
  for (int k = 0; k < 3; ++k) {
    double u = 28 * dot3(ax[k], v->ex), w = 28 * dot3(ax[k], v->ey);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    mf_plot_arrow(cr, x, y, x + u, y - w, 1.4, 7, 0);
    mf_plot_text(cr, x + 1.35 * u, y - 1.35 * w, name[k], 0.5, 0.5);
  }
}

/* the panel's label: the field value and the field direction as the view shows it */
static void draw_label(cairo_t *cr, const view3 *v, const mf_fe3d_fields *f, double px, double py) {
  char buf[64];
  double dx, dy;
  snprintf(buf, sizeof buf, "B = %.4g mT", f->B * 1e3);
  mf_plot_minus(buf, sizeof buf);
  mf_plot_font(cr, 18, 1, 0);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  mf_plot_text(cr, px + 4, py + 0.5 * LAB, buf, 0.0, 0.5);
  double ax = px + 8 + mf_plot_text_width(cr, buf) + 30, ay = py + 0.5 * LAB;
  view_dir(v, f->field_dir, &dx, &dy);
  if (hypot(dx, dy) > 0.2) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    mf_plot_arrow(cr, ax - 14 * dx, ay + 14 * dy, ax + 14 * dx, ay - 14 * dy, 2.6, 9, 1);
  } else if (dot3(f->field_dir, f->field_dir) > 0) {
    mf_plot_font(cr, 14, 0, 1);
    mf_plot_text(cr, ax - 14, ay, "field along the view", 0.0, 0.5);
  }
}

/* One state in its panel: the undeformed edges, the walls, the painted surface, the arrows. */
static void draw_state(cairo_t *cr, const view3 *v, const mf_fe3d_fields *f, const surface *s, double *X,
                       subtri *t, int nreg, double *acc, const supports *sp) {
  cairo_save(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  draw_reference_edges(cr, v, s, f->xyz);
  state_positions(f, X);
  if (sp) draw_supports(cr, v, f, X, sp);
  else for (int side = 0; side < 2 && f->fixed; ++side) draw_clamp(cr, v, f, X, side);
  int n = surface_order(v, s, X, t);
  for (int i = 0; i < n; ++i) draw_subtri(cr, v, f, s, X, &t[i]);
  if (f->mdir && f->region) draw_mag_arrows(cr, v, f, X, nreg, acc);
  cairo_restore(cr);
}

static void bbox_add(const view3 *v, const double *p, double *bb) {
  double u = dot3(p, v->ex), w = dot3(p, v->ey);
  bb[0] = fmin(bb[0], u); bb[1] = fmin(bb[1], w); bb[2] = fmax(bb[2], u); bb[3] = fmax(bb[3], w);
}

static void bbox_block(const view3 *v, const double b[2][3], double *bb) {
  for (int k = 0; k < 8; ++k) {
    double p[3] = {b[k & 1][0], b[(k >> 1) & 1][1], b[(k >> 2) & 1][2]};
    bbox_add(v, p, bb);
  }
}

/* the bounding box [u0, w0, u1, w1] in the view of every state's reference and deformed nodes and
 * clamp walls (a sheet's support blocks, sp != NULL); X [3 n_nodes] is workspace */
static void view_bbox(const view3 *v, const mf_fe3d_fields *f, int n, double *X, const supports *sp, double *bb) {
  for (int i = 0; i < n; ++i) {
    state_positions(&f[i], X);
    for (int j = 0; j < f[i].n_nodes; ++j) { bbox_add(v, f[i].xyz + 3 * j, bb); bbox_add(v, X + 3 * j, bb); }
    for (int g = 0, ng = sp ? support_groups(&f[i], X, sp) : 0; g < ng; ++g) {
      double b[2][3];
      support_block(sp->box + 6 * g, sp->pad, b[0], b[1]);
      bbox_block(v, (const double(*)[3])b, bb);
    }
    for (int side = 0; side < 2 && !sp; ++side) {
      double b[2][3];
      if (!clamp_box(&f[i], X, side, b[0], b[1])) continue;
      for (int k = 0; k < 8; ++k) {
        double p[3] = {b[k & 1][0], b[(k >> 1) & 1][1], b[(k >> 2) & 1][2]};
        bbox_add(v, p, bb);
      }
    }
  }
}

/* The panel grid with the largest common scale within FIG_W x 900 px: columns, scale (px / m). */
static int layout(const double *bb, int n, double *scale) {
  double bw = bb[2] - bb[0], bh = bb[3] - bb[1], aw = FIG_W - 2 * PAD, best = 0.0;
  int cols = 1;
  for (int nc = 1; nc <= n; ++nc) {
    int nr = (n + nc - 1) / nc;
    double pw = (aw - (nc - 1) * PAD) / nc, ph = 900.0 / nr - LAB - PAD;
    double s = fmin((pw - 2 * MARGIN_X) / bw, (ph - 2 * MARGIN_Y) / (bh + 1e-300));
    if (s > best * 1.0001) { best = s; cols = nc; }
  }
  *scale = best;
  return cols;
}

/* The key row: non-magnetic fill, the written directions, the undeformed outline, the arrows;
 * the gravity arrow as the view shows it and the scale bar (true along x). */
static void draw_key(cairo_t *cr, const view3 *v, const mf_fe3d_fields *f, double pw) {
  double ky = HEAD - 30, kx = PAD, gx, gy;
  int plain = 0, crease = 0;                                   /* non-magnetic elements: substrate, crease strips */
  for (int e = 0; e < f->n_elements; ++e) {
    if (f->mref && dot3(f->mref + 3 * e, f->mref + 3 * e) != 0.0) continue;
    if (f->region[e] < 0) crease = 1; else plain = 1;
  }
  mf_plot_font(cr, 15, 0, 0);
  for (int k = 0; k < 2; ++k) {
    const char *what = k == 0 ? "not magnetic" : "crease strip";
    if (!(k == 0 ? plain : crease)) continue;
    mf_plot_set_rgb(cr, k == 0 ? mf_plot_nonmagnetic() : crease_grey());
    cairo_rectangle(cr, kx, ky - 7, 22, 14);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    mf_plot_text(cr, kx + 28, ky, what, 0.0, 0.5);
    kx += 28 + mf_plot_text_width(cr, what) + 22;
  }
  if (f->mref) kx = mf_plot_mag_key3(cr, kx, ky, 15, f->mref, f->n_elements);
  mf_plot_font(cr, 15, 0, 0);
  cairo_set_source_rgba(cr, 0.2, 0.2, 0.28, 0.6);
  double dash[2] = {5.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0.0);
  cairo_set_line_width(cr, 1.2);
  cairo_move_to(cr, kx, ky); cairo_line_to(cr, kx + 26, ky);
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0.0);
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  /* the outline's label, shortened when a long magnetization key leaves no room before the scale
   * bar (its length and its label, about 70 px, at the right) */
  const char *outline[3] = {"undeformed; arrows: current M direction", "undeformed; arrows: M now", "undeformed"};
  double room = FIG_W - PAD - fmin(0.25 * pw, 220.0) - 70 - (kx + 32);
  int lab = 0;
  while (lab < 2 && mf_plot_text_width(cr, outline[lab]) > room) ++lab;
  mf_plot_text(cr, kx + 32, ky, outline[lab], 0.0, 0.5);
  mf_plot_scale_bar(cr, FIG_W - PAD, ky, v->s, fmin(0.25 * pw, 220.0), 15);
  view_dir(v, f->gravity, &gx, &gy);
  if (hypot(gx, gy) > 0.2) mf_plot_gravity(cr, FIG_W - PAD - fmin(0.25 * pw, 220.0) - 110, ky, 40, (double[2]){gx, gy}, 16);
  else if (dot3(f->gravity, f->gravity) > 0) {
    mf_plot_font(cr, 14, 1, 1);
    cairo_set_source_rgb(cr, 0.1, 0.45, 0.2);
    mf_plot_text(cr, FIG_W - PAD - fmin(0.25 * pw, 220.0) - 110, ky, "g along the view", 0.5, 0.5);
    mf_plot_note("gravity");
  }
}

/* A sheet's support workspace for f (*sp = s), the blocks' margin 4 % of the sheet's reference
 * extent in its plane. */
static int supports_make(const mf_fe3d_fields *f, supports *s, supports **sp) {
  int err = 0;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int i = 0; i < f->n_nodes; ++i)
    for (int k = 0; k < 2; ++k) { lo[k] = fmin(lo[k], f->xyz[3 * i + k]); hi[k] = fmax(hi[k], f->xyz[3 * i + k]); }
  s->pad = 0.04 * fmax(hi[0] - lo[0], hi[1] - lo[1]);
  MF_MALLOC_GOTO(s->ws, 2 * (size_t)f->n_nodes, int);
  MF_MALLOC_GOTO(s->box, 6 * (size_t)f->n_nodes, double);
  *sp = s;
done:
  return err;
}

/* states f [n] on one mesh: nothing to draw or meshes that differ is a usage error */
static int check_states(const mf_fe3d_fields *f, int n, const char *path, int *nreg) {
  *nreg = 0;
  for (int i = 0; i < n; ++i) {
    MF_CHECK(f[i].n_elements > 0 && f[i].xyz && f[i].u && f[i].conn && f[i].region, MF_ERR_USAGE,
             "%s: 3D FE state %d has no mesh to draw", path, i + 1);
    MF_CHECK(f[i].nodes_per_element == 10 || f[i].nodes_per_element == 18, MF_ERR_USAGE,
             "%s: 3D FE state %d has %d nodes per element (10-node tetrahedra or 18-node wedges)", path, i + 1,
             f[i].nodes_per_element);
    MF_CHECK(f[i].n_elements == f[0].n_elements && f[i].n_nodes == f[0].n_nodes &&
             f[i].nodes_per_element == f[0].nodes_per_element && f[i].sheet == f[0].sheet, MF_ERR_USAGE,
             "%s: 3D FE state %d has another mesh (%d elements, state 1 %d)", path, i + 1, f[i].n_elements, f[0].n_elements);
    for (int e = 0; e < f[i].n_elements; ++e) *nreg = f[i].region[e] > *nreg ? f[i].region[e] : *nreg;
  }
  return 0;
}

int mf_plot_fe3d(const mf_fe3d_fields *f, int n, const char *title, const char *path) {
  int err = 0, nreg = 0;
  mf_canvas c;
  surface s = {NULL, 0};
  double *X = NULL, *acc = NULL, bb[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
  subtri *t = NULL;
  supports sup = {NULL, NULL, 0.0}, *sp = NULL;
  char buf[160];
  view3 v;
  memset(&c, 0, sizeof c);
  MF_CHECK(f && path && n >= 1 && n <= MAX_PANELS, MF_ERR_USAGE, "mf_plot_fe3d: %d states (1 to %d) or no path", n,
           MAX_PANELS);
  MF_CHECK(mf_canvas_ext_is(path, "svg") || mf_canvas_ext_is(path, "png"), MF_ERR_USAGE,
           "%s: cannot tell the picture type; use a .png or .svg name", path);
  MF_CALL(check_states(f, n, path, &nreg));
  view_make(&v, f[0].sheet);
  MF_MALLOC_GOTO(X, 3 * (size_t)f[0].n_nodes, double);
  if (f[0].sheet) MF_CALL_GOTO(supports_make(&f[0], &sup, &sp));
  view_bbox(&v, f, n, X, sp, bb);
  MF_CHECK_GOTO(isfinite(bb[0]) && isfinite(bb[3]) && bb[2] > bb[0] && bb[3] > bb[1], MF_ERR_USAGE,
                "%s: the 3D FE states have no finite extent", path);
  MF_CALL_GOTO(surface_faces(&f[0], &s));
  MF_CALL_GOTO(surface_sharp(&f[0], &s));
  MF_MALLOC_GOTO(t, surface_nsub(&s), subtri);
  MF_MALLOC_GOTO(acc, 8 * (size_t)(nreg + 1 + ROD_BINS), double);
  int ncol = layout(bb, n, &v.s), nrow = (n + ncol - 1) / ncol;
  double pw = (FIG_W - 2 * PAD - (ncol - 1) * PAD) / ncol, ph = (bb[3] - bb[1]) * v.s + 2 * MARGIN_Y + LAB;
  MF_CALL_GOTO(mf_canvas_open(&c, path, FIG_W, round(HEAD + nrow * (ph + PAD) + 10), 0));
  cairo_t *cr = c.cr;
  mf_plot_font(cr, 24, 1, 0);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  snprintf(buf, sizeof buf, "%s \xE2\x80\x94 FE 3D deformed %s", title && *title ? title : "FE 3D",
           f[0].sheet ? "sheet" : "solid");
  mf_plot_text(cr, FIG_W / 2, 34, buf, 0.5, 0.5);
  v.cu = 0.5 * (bb[0] + bb[2]);
  v.cw = 0.5 * (bb[1] + bb[3]);
  for (int i = 0; i < n; ++i) {
    double px = PAD + (i % ncol) * (pw + PAD), py = HEAD + (i / ncol) * (ph + PAD);
    v.ox = px + 0.5 * pw;
    v.oy = py + LAB + 0.5 * (ph - LAB);
    cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, px + 0.5, py + LAB + 0.5, pw - 1, ph - LAB - 1);
    cairo_stroke(cr);
    draw_state(cr, &v, &f[i], &s, X, t, nreg, acc, sp);
    draw_label(cr, &v, &f[i], px, py);
    draw_triad(cr, &v, px + 26, py + ph - 34);
  }
  draw_key(cr, &v, &f[0], pw);
done:
  if (c.f || c.surface) {
    int e = mf_canvas_close(&c, path, err == 0);
    if (!err) err = e;
  }
  mf_free(s.f);
  mf_free(sup.ws);
  mf_free(sup.box);
  mf_free(X);
  mf_free(t);
  mf_free(acc);
  return err;
}

int mf_plot_fe3d_surface(const mf_fe3d_fields *f, int *n_tri, int *n_quad, double *area) {
  int err = 0, nreg = 0, nt = 0, nq = 0;
  double A = 0.0;
  surface s = {NULL, 0};
  MF_CHECK(f, MF_ERR_USAGE, "mf_plot_fe3d_surface: NULL fields");
  MF_CALL(check_states(f, 1, "mf_plot_fe3d_surface", &nreg));
  MF_CALL_GOTO(surface_faces(f, &s));
  for (int i = 0; i < s.nf; ++i) {
    const int (*sub)[3], (*sd)[3];
    int ns = face_subs(&s.f[i], &sub, &sd);
    if (s.f[i].nc == 3) ++nt; else ++nq;
    for (int q = 0; q < ns; ++q) {                             /* |(b - a) x (c - a)| / 2 of each flat triangle */
      const double *a = f->xyz + 3 * s.f[i].n[sub[q][0]], *b = f->xyz + 3 * s.f[i].n[sub[q][1]];
      const double *c = f->xyz + 3 * s.f[i].n[sub[q][2]];
      double p[3], r[3], x[3];
      for (int k = 0; k < 3; ++k) { p[k] = b[k] - a[k]; r[k] = c[k] - a[k]; }
      cross3(p, r, x);
      A += 0.5 * sqrt(dot3(x, x));
    }
  }
  if (n_tri) *n_tri = nt;
  if (n_quad) *n_quad = nq;
  if (area) *area = A;
done:
  mf_free(s.f);
  return err;
}

int mf_fe3d_surface_triangles(const mf_fe3d_fields *f, int **tri, int **elem, unsigned char **sharp, int *n) {
  int err = 0, nreg = 0, t = 0;
  surface s = {NULL, 0};
  MF_CHECK(f && tri && elem && sharp && n, MF_ERR_USAGE, "mf_fe3d_surface_triangles: NULL argument");
  *tri = *elem = NULL;
  *sharp = NULL;
  *n = 0;
  MF_CALL(check_states(f, 1, "mf_fe3d_surface_triangles", &nreg));
  MF_CALL_GOTO(surface_faces(f, &s));
  MF_CALL_GOTO(surface_sharp(f, &s));
  int ns = surface_nsub(&s);
  MF_MALLOC_GOTO(*tri, 3 * (size_t)ns, int);
  MF_MALLOC_GOTO(*elem, ns, int);
  MF_MALLOC_GOTO(*sharp, 3 * (size_t)ns, unsigned char);
  for (int i = 0; i < s.nf; ++i) {
    const bface *b = &s.f[i];
    const int (*sub)[3], (*sd)[3];
    int m = face_subs(b, &sub, &sd);
    for (int q = 0; q < m; ++q, ++t) {
      for (int j = 0; j < 3; ++j) {
        (*tri)[3 * t + j] = b->n[sub[q][j]];
        (*sharp)[3 * t + j] = sd[q][j] >= 0 ? b->sharp[sd[q][j]] : 0;
      }
      (*elem)[t] = b->e;
    }
  }
  *n = t;
done:
  mf_free(s.f);
  if (err) {
    mf_free(*tri);
    mf_free(*elem);
    mf_free(*sharp);
    *tri = *elem = NULL;
    *sharp = NULL;
  }
  return err;
}

int mf_plot_fe3d_rows(const mf_model *m, const mf_result *r, const int *rows, int n, const char *title, const char *path) {
  int err = 0, nf = 0;
  mf_fe3d_fields f[MAX_PANELS];
  memset(f, 0, sizeof f);
  MF_CHECK(m && r && rows && n >= 1 && n <= MAX_PANELS, MF_ERR_USAGE, "mf_plot_fe3d_rows: %d rows (1 to %d)", n, MAX_PANELS);
  for (int i = 0; i < n; ++i) {
    MF_CALL_GOTO(mf_model_fields3d(m, r, rows[i], &f[i]));
    nf++;
  }
  MF_CALL_GOTO(mf_plot_fe3d(f, n, title, path));
done:
  for (int i = 0; i < nf; ++i) mf_fe3d_fields_free(&f[i]);
  return err;
}
