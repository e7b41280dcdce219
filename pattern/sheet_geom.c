/* Sheet geometry (mf_sheet.h, "geometry"): the arrangement of the crease segments, the faces
 * of the sheet, their triangulation, patch location.
 *
 * mf_sheet_build:
 *  1. Every edge becomes a segment of an exact planar arrangement (pattern/mf_geom.h, CGAL
 *     Epeck, with the kernel's snapping: vertices closer than 1e-9 of the sheet's size merge,
 *     a vertex that close to an edge lands on it). Edges that cross, overlap or touch another
 *     edge's interior (T-junctions) are split there; the new vertices are appended after the
 *     sheet's own (whose indices never change) and named v<index>. Vertices of the
 *     arrangement closer than the merge distance (twice the snap, or an imported drawing's
 *     tolerance, mf_sheet_snap) are one: crossings of nearly concurrent creases, and exact
 *     crossings that round to one double; pieces whose ends became one are dropped, sliver
 *     faces too. The pieces of an edge
 *     replace it in place, in order along it, so crease numbers shift only when a crease is
 *     split. Overlapping edges of different assignments are refused.
 *  2. Faces, when the sheet has none: the bounded faces of the arrangement that lie inside
 *     the sheet — crossing a boundary (B) edge toggles inside/outside, any other edge does
 *     not (a breadth-first walk from the unbounded face), so a boundary loop inside the
 *     sheet bounds a hole. Without any B edge every bounded face is inside. A face with
 *     holes is stored as one loop: each hole (clockwise) is joined to the outer loop by a
 *     bridge from the outer loop's first vertex traversed there and back, which leaves the
 *     shoelace area, the centroid and the winding-number point test exact. A crease that
 *     ends inside a face (a slit) appears in its loop there and back, and so does a crease
 *     with the face on both sides that joins two parts of its boundary (the boundary and an
 *     island of creases): the loop follows it there and back. Faces are put in a
 *     canonical order (by smallest vertex, then its successor), each loop starting at its
 *     smallest vertex, so that building again from the written file gives the same faces.
 *     With faces given (<face>, FOLD faces_vertices) the faces are kept, and an edge that
 *     the arrangement would split is refused.
 *  3. Triangles: a constrained Delaunay triangulation of the vertices with every edge (and
 *     every given face's sides) as a constraint, no new vertices; each triangle takes the
 *     face on whose side (left of the directed loop edge) it lies, spread to neighbours across
 *     unconstrained sides; triangles outside every face are dropped. The triangle areas of
 *     each face must add up to its area (rel. 1e-9), which catches overlapping given faces.
 *  4. Patches with face -1 are located by containment (mf_sheet_locate_patches).
 *
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_geom.h"
#include "mf_sheet.h"
#include "pt_grid.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- a small open-addressing map from an ordered vertex pair to an int ---- */

typedef struct {
  long long *key; /* a * 2^31 + b, -1 = empty */
  int *val;
  size_t cap;     /* power of two */
} pair_map;

static int pm_init(pair_map *m, size_t n) {
  m->cap = 16;
  while (m->cap < 2 * n + 16) m->cap *= 2;
  m->key = (long long *)mf_malloc(m->cap * sizeof *m->key);
  m->val = (int *)mf_malloc(m->cap * sizeof *m->val);
  MF_CHECK(m->key && m->val, MF_ERR_MEMORY, "out of memory for a vertex-pair table of %zu entries", m->cap);
  for (size_t i = 0; i < m->cap; ++i) m->key[i] = -1;
  return 0;
}

static void pm_free(pair_map *m) {
  mf_free(m->key);
  mf_free(m->val);
  m->key = NULL;
  m->val = NULL;
}

static size_t pm_slot(const pair_map *m, long long k) {
  unsigned long long h = (unsigned long long)k * 0x9E3779B97F4A7C15ull;
  size_t i = (size_t)(h >> 20) & (m->cap - 1);
  while (m->key[i] != -1 && m->key[i] != k) i = (i + 1) & (m->cap - 1);
  return i;
}

static long long pm_key(int a, int b) { return (long long)a * 2147483648LL + b; }

/* insert (a, b) -> v when absent; *old receives the existing value (or v) */
static void pm_put(pair_map *m, int a, int b, int v, int *old) {
  size_t i = pm_slot(m, pm_key(a, b));
  if (m->key[i] == -1) {
    m->key[i] = pm_key(a, b);
    m->val[i] = v;
  }
  if (old) *old = m->val[i];
}

static int pm_get(const pair_map *m, int a, int b) {
  size_t i = pm_slot(m, pm_key(a, b));
  return m->key[i] == -1 ? -1 : m->val[i];
}

/* ---- helpers ---- */

static void edge_what(const mf_sheet *s, const char *src, int e, char *buf, size_t n) {
  const mf_sheet_edge *g = mf_sheet_edge_get(s, e);
  if (g->line > 0) snprintf(buf, n, "%s:%d: <crease>", src, g->line);
  else snprintf(buf, n, "%s: edge %d", src, e);
}

static void where(const char *src, int line, const char *elem, char *buf, size_t n) {
  if (line > 0) snprintf(buf, n, "%s:%d: %s", src, line, elem);
  else snprintf(buf, n, "%s: %s", src, elem);
}

typedef struct {
  int piece_v[2];
  double t;        /* midpoint parameter along the original edge */
  int orig;
  int pe;          /* the partition edge */
} piece;

static int cmp_piece(const void *a, const void *b) {
  const piece *p = (const piece *)a, *q = (const piece *)b;
  if (p->orig != q->orig) return p->orig < q->orig ? -1 : 1;
  return p->t < q->t ? -1 : (p->t > q->t ? 1 : 0);
}

typedef struct {
  int m, next; /* smallest vertex of the outer loop and its successor */
  int f;
} face_key;

static int cmp_face_key(const void *a, const void *b) {
  const face_key *p = (const face_key *)a, *q = (const face_key *)b;
  if (p->m != q->m) return p->m < q->m ? -1 : 1;
  if (p->next != q->next) return p->next < q->next ? -1 : 1;
  return p->f < q->f ? -1 : (p->f > q->f);
}

/* ---- the build ---- */

static int cmp_xy(const void *a, const void *b) {
  const double *p = (const double *)a, *q = (const double *)b;
  if (p[0] != q[0]) return p[0] < q[0] ? -1 : 1;
  return (p[1] > q[1]) - (p[1] < q[1]);
}

/* Two vertices at the same position (exactly, as doubles: distinct points of an exact
 * arrangement can round to one) cannot both be triangulated: say which, in the file's names. */
static int distinct_points(const mf_sheet *s, const char *src, const double *xy, const int *vertex, int n) {
  int err = 0;
  double *t = NULL;
  MF_MALLOC_GOTO(t, 3 * (size_t)n, double);
  for (int i = 0; i < n; ++i) { t[3 * i] = xy[2 * i]; t[3 * i + 1] = xy[2 * i + 1]; t[3 * i + 2] = vertex[i]; }
  qsort(t, (size_t)n, 3 * sizeof *t, cmp_xy);
  for (int i = 1; i < n; ++i)
    if (t[3 * i] == t[3 * i - 3] && t[3 * i + 1] == t[3 * i - 2])
      MF_FAIL_GOTO(MF_ERR_INPUT,
                   "%s: vertices %s and %s lie at the same point (%.9g, %.9g) mm%s: merge them or move one", src,
                   mf_sheet_vertex_id(s, (int)t[3 * i - 1]), mf_sheet_vertex_id(s, (int)t[3 * i + 2]), 1e3 * t[3 * i],
                   1e3 * t[3 * i + 1], " (two crease ends or crossings closer than the precision of a double)");
done:
  mf_free(t);
  return err;
}

#define SHEET_COORD_MAX 1e4 /* m */

/* the line that names the sheet: its element, or the file's first line when the file is the
 * sheet (FOLD, SVG) */
static int sheet_line(const mf_sheet *s) { return mf_sheet_line(s) > 0 ? mf_sheet_line(s) : 1; }

/* The workspace of one mf_sheet_build; build_done frees it. */
typedef struct {
  mf_sheet *s;
  const char *src;
  int nv0, ne0, given_faces;     /* the sheet's own vertices and edges; faces given in the file */
  double size, snap;             /* m: the sheet's diagonal, the arrangement's snap distance */
  int *okind, *oline;            /* [ne0] the original edges' kinds and lines */
  mf_geom *g;
  mf_geom_partition *P;          /* the arrangement */
  int *vmap, *owner;             /* [P->n_vertices] sheet vertex of a partition vertex; [nv0] the reverse */
  piece *pieces;                 /* [P->n_edges] */
  mf_sheet_edge *edges;          /* [P->n_edges] */
  int *inside, *queue;           /* faces from the arrangement: [nf + 1] inside / outside, the walk's queue */
  int *fe_start, *fe;            /* [nf + 2], [2 P->n_edges]: the partition edges around each face (f + 1) */
  int *edge_pe;                  /* [P->n_edges]: the partition edge of each sheet edge */
  int *loopbuf, *fverts;         /* loop vertices, a face's bridged loop */
  int *sl_start, *sl;            /* [P->n_vertices + 1], [2 slits]: the slits at each partition vertex */
  int *sl_seen, *sl_to, *sl_queue, sl_stamp; /* [P->n_vertices] the search along slits (slit_path) */
  face_key *keys;                /* [faces inside] */
  pair_map dirmap, conmap, trimap; /* directed face sides -> face, constraints, directed triangle sides -> triangle */
  int *used, *seg, nseg;         /* [nv] vertex on an edge or face; [2 nseg] constraint segments */
  int *cdt_index, *cdt_vertex;   /* [nv] sheet vertex -> triangulation vertex and back */
  double *cxy;                   /* [2 ncdt] the triangulation's points */
  int ncdt;
  int *tri, *tri_face, nt;       /* [3 nt] the triangles, [nt] their faces (-1 outside) */
  int *keep_tri, *keep_face;     /* the triangles inside a face */
  double *farea;                 /* [nf] the area each face's triangles cover */
} build_ws;

static int build_done(build_ws *w, int err) {
  mf_geom_free_partition(&w->P);
  mf_geom_destroy(&w->g);
  pm_free(&w->dirmap);
  pm_free(&w->conmap);
  pm_free(&w->trimap);
  mf_free(w->vmap); mf_free(w->owner); mf_free(w->inside); mf_free(w->queue); mf_free(w->loopbuf);
  mf_free(w->fverts); mf_free(w->tri); mf_free(w->tri_face); mf_free(w->keep_tri); mf_free(w->keep_face);
  mf_free(w->seg); mf_free(w->used); mf_free(w->cdt_index); mf_free(w->cdt_vertex); mf_free(w->cxy); mf_free(w->farea);
  mf_free(w->fe_start); mf_free(w->fe); mf_free(w->edge_pe);
  mf_free(w->sl_start); mf_free(w->sl); mf_free(w->sl_seen); mf_free(w->sl_to); mf_free(w->sl_queue);
  mf_free(w->pieces); mf_free(w->edges); mf_free(w->keys); mf_free(w->okind); mf_free(w->oline);
  return err;
}

/* The sheet's vertices checked (finite, of a sane scale), its size and the snap distance. */
static int build_scale(build_ws *w) {
  const mf_sheet *s = w->s;
  const char *src = w->src;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int i = 0; i < w->nv0; ++i) {
    double p[2];
    mf_sheet_vertex(s, i, p);
    MF_CHECK(isfinite(p[0]) && isfinite(p[1]), MF_ERR_INPUT, "%s:%d: <vertex> coordinates must be finite numbers", src,
             mf_sheet_vertex_line(s, i));
    /* the exact kernel's snap rounding and the mesher need coordinates of a sane scale */
    MF_CHECK(fabs(p[0]) <= SHEET_COORD_MAX && fabs(p[1]) <= SHEET_COORD_MAX, MF_ERR_INPUT,
             "%s:%d: a vertex at (%g, %g) m lies beyond %g km of the origin: no sheet is that large (is the unit right?)",
             src, mf_sheet_vertex_line(s, i), p[0], p[1], SHEET_COORD_MAX / 1e3);
    for (int k = 0; k < 2; ++k) { lo[k] = fmin(lo[k], p[k]); hi[k] = fmax(hi[k], p[k]); }
  }
  w->size = hypot(hi[0] - lo[0], hi[1] - lo[1]);
  MF_CHECK(w->size > 0, MF_ERR_INPUT, "%s:%d: <sheet> all its vertices coincide", src, sheet_line(s));
  w->snap = 1e-9 * w->size;
  return 0;
}

/* 1. Every edge a segment of the exact arrangement (w->P). */
static int build_arrangement(build_ws *w) {
  int err = 0, nv0 = w->nv0, ne0 = w->ne0;
  const mf_sheet *s = w->s;
  const char *src = w->src;
  char what[400];
  MF_MALLOC_GOTO(w->okind, ne0, int);
  MF_MALLOC_GOTO(w->oline, ne0, int);
  for (int e = 0; e < ne0; ++e) {
    w->okind[e] = (int)mf_sheet_edge_get(s, e)->kind;
    w->oline[e] = mf_sheet_edge_get(s, e)->line;
  }
  MF_CALL_GOTO(mf_geom_create(w->snap, &w->g));
  for (int e = 0; e < ne0; ++e) {
    const mf_sheet_edge *ed = mf_sheet_edge_get(s, e);
    MF_CHECK_GOTO(ed->v[0] >= 0 && ed->v[0] < nv0 && ed->v[1] >= 0 && ed->v[1] < nv0, MF_ERR_INPUT,
                  "%s:%d: <crease> names a vertex the sheet does not have (%d vertices)", src, ed->line, nv0);
    double a[2], b[2], xy[4];
    mf_sheet_vertex(s, ed->v[0], a);
    mf_sheet_vertex(s, ed->v[1], b);
    xy[0] = a[0]; xy[1] = a[1]; xy[2] = b[0]; xy[3] = b[1];
    edge_what(s, src, e, what, sizeof what);
    int c = 0;
    MF_CALL_GOTO(mf_geom_add_segment(w->g, xy, e, what, &c));
    MF_CHECK_GOTO(c == e, MF_ERR_INTERNAL, "geometry: curve %d for edge %d", c, e);
  }
  MF_CALL_GOTO(mf_geom_build(w->g, &w->P));
done:
  return err;
}

/* A name for vertex j in messages: its id, else v<j>. */
static const char *vertex_name(const mf_sheet *s, int j, char *buf, size_t n) {
  const char *id = mf_sheet_vertex_id(s, j);
  if (id[0]) return id;
  snprintf(buf, n, "v%d", j);
  return buf;
}

static int root_of(int *p, int i) {
  while (p[i] != i) {
    p[i] = p[p[i]];
    i = p[i];
  }
  return i;
}

/* Partition vertices closer than tol are one (clu[i], a representative): crossings of
 * nearly concurrent creases, and exact crossings that round to one double. */
static int cluster_partition(const mf_geom_partition *P, double tol, int *clu) {
  int err = 0, n = P->n_vertices;
  mf_ptgrid g = {0};
  for (int i = 0; i < n; ++i) clu[i] = i;
  MF_CALL_GOTO(mf_ptgrid_create(&g, P->xy, n, tol)); /* a point within tol: in the 3 x 3 cells around */
  for (int a = 0; a < n; ++a) {
    long long cx, cy;
    mf_ptgrid_cell(&g, P->xy[2 * a], P->xy[2 * a + 1], &cx, &cy);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (int b = mf_ptgrid_first(&g, cx + dx, cy + dy); b >= 0 && b < a; b = mf_ptgrid_next(&g, b, cx + dx, cy + dy))
          if (hypot(P->xy[2 * a] - P->xy[2 * b], P->xy[2 * a + 1] - P->xy[2 * b + 1]) <= tol) {
            int ra = root_of(clu, a), rb = root_of(clu, b);
            if (ra != rb) clu[ra > rb ? ra : rb] = ra < rb ? ra : rb;
          }
  }
  for (int i = 0; i < n; ++i) clu[i] = root_of(clu, i);
done:
  mf_ptgrid_free(&g);
  return err;
}

/* The sheet's own vertices within 2 snap of partition vertex i: the two lowest-numbered
 * (*first, *second; -1 when none), from a grid of the originals (g, coordinates oxy). */
static void originals_at(const mf_ptgrid *g, const double *oxy, double x, double y, double r, int *first, int *second) {
  long long cx, cy;
  *first = *second = -1;
  mf_ptgrid_cell(g, x, y, &cx, &cy);
  for (long long dx = -1; dx <= 1; ++dx)
    for (long long dy = -1; dy <= 1; ++dy)
      for (int j = mf_ptgrid_first(g, cx + dx, cy + dy); j >= 0; j = mf_ptgrid_next(g, j, cx + dx, cy + dy)) {
        if (hypot(oxy[2 * j] - x, oxy[2 * j + 1] - y) > r) continue;
        if (*first < 0 || j < *first) {
          *second = *first;
          *first = j;
        } else if (*second < 0 || j < *second) {
          *second = j;
        }
      }
}

/* Partition vertices -> sheet vertices (originals keep their index, new ones appended and
 * named v<index>); every vertex named and on an edge. Partition vertices within the merge
 * distance (the drawing tolerance of an imported sheet, else twice the snap) are one sheet
 * vertex; two original vertices may not become one. */
static int build_vertices(build_ws *w) {
  int err = 0, nv0 = w->nv0, n_new = 0;
  mf_sheet *s = w->s;
  const mf_geom_partition *P = w->P;
  const char *src = w->src;
  char n1[64], n2[64];
  int *orig = NULL, *clu = NULL;
  double *oxy = NULL;
  mf_ptgrid og = {0};
  double tol = fmax(2 * w->snap, mf_sheet_snap_get(s).tol);
  MF_MALLOC_GOTO(w->vmap, P->n_vertices, int);
  MF_MALLOC_GOTO(w->owner, nv0, int);
  MF_MALLOC_GOTO(orig, P->n_vertices > 0 ? P->n_vertices : 1, int);
  MF_MALLOC_GOTO(clu, P->n_vertices > 0 ? P->n_vertices : 1, int);
  int *vmap = w->vmap, *owner = w->owner;
  for (int j = 0; j < nv0; ++j) /* every vertex gets a name (v<index>), so that every format round-trips it */
    if (!mf_sheet_vertex_id(s, j)[0]) {
      char id[64];
      snprintf(id, sizeof id, "v%d", j);
      for (int t = 0; mf_sheet_find_vertex(s, id) >= 0; ++t) snprintf(id, sizeof id, "v%d_%d", j, t);
      MF_CALL_GOTO(mf_sheet_set_vertex_id(s, j, id));
    }
  for (int i = 0; i < nv0; ++i) owner[i] = -1;
  MF_MALLOC_GOTO(oxy, 2 * (size_t)nv0, double);
  for (int j = 0; j < nv0; ++j) mf_sheet_vertex(s, j, oxy + 2 * j);
  MF_CALL_GOTO(mf_ptgrid_create(&og, oxy, nv0, 2 * w->snap));
  for (int i = 0; i < P->n_vertices; ++i) { /* the original at each partition vertex */
    int j, j0;
    vmap[i] = -1;
    originals_at(&og, oxy, P->xy[2 * i], P->xy[2 * i + 1], 2 * w->snap, &j0, &j);
    orig[i] = j0;
    if (j >= 0) { /* two originals at one point: the second named, as a scan in order meets it */
      const double *p = oxy + 2 * j, *q = oxy + 2 * j0;
      double d = hypot(p[0] - q[0], p[1] - q[1]);
      char how[80];
      if (d == 0) snprintf(how, sizeof how, "lies at the same point as");
      else snprintf(how, sizeof how, "lies within %.3g mm of", 1e3 * d);
      MF_FAIL_GOTO(MF_ERR_INPUT, "%s:%d: <vertex id=\"%s\"> at (%.6g, %.6g) mm %s <vertex id=\"%s\"> (line %d), closer than "
                   "the geometry's precision %.3g mm: merge the two", src, mf_sheet_vertex_line(s, j),
                   vertex_name(s, j, n1, sizeof n1), 1e3 * p[0], 1e3 * p[1], how, vertex_name(s, j0, n2, sizeof n2),
                   mf_sheet_vertex_line(s, j0), 2e3 * w->snap);
    }
  }
  MF_CALL_GOTO(cluster_partition(P, tol, clu));
  for (int i = 0; i < P->n_vertices; ++i) { /* each cluster's original */
    if (orig[i] < 0) continue;
    int r = clu[i];
    if (vmap[r] >= 0 && vmap[r] != orig[i]) {
      double p[2], q[2];
      mf_sheet_vertex(s, orig[i], p);
      mf_sheet_vertex(s, vmap[r], q);
      MF_FAIL_GOTO(MF_ERR_INPUT, "%s:%d: <vertex id=\"%s\"> at (%.6g, %.6g) mm and <vertex id=\"%s\"> (line %d) at (%.6g, %.6g) "
                   "mm are joined by crossings closer than the tolerance %.3g mm: move them apart or give a smaller --snap",
                   src, mf_sheet_vertex_line(s, orig[i]), vertex_name(s, orig[i], n1, sizeof n1), 1e3 * p[0], 1e3 * p[1],
                   vertex_name(s, vmap[r], n2, sizeof n2), mf_sheet_vertex_line(s, vmap[r]), 1e3 * q[0], 1e3 * q[1],
                   1e3 * tol);
    }
    vmap[r] = orig[i];
  }
  for (int i = 0; i < P->n_vertices; ++i) {
    int r = clu[i];
    if (vmap[r] < 0) { /* a new vertex (a crossing) at the cluster's first point */
      char id[64];
      int k = nv0 + n_new;
      snprintf(id, sizeof id, "v%d", k);
      for (int t = 0; mf_sheet_find_vertex(s, id) >= 0; ++t) snprintf(id, sizeof id, "v%d_%d", k, t);
      MF_CALL_GOTO(mf_sheet_add_vertex(s, P->xy[2 * r], P->xy[2 * r + 1], id, 0, &vmap[r]));
      ++n_new;
    }
    vmap[i] = vmap[r];
    if (orig[i] >= 0) owner[orig[i]] = i;
  }
  for (int j = 0; j < nv0; ++j)
    MF_CHECK_GOTO(owner[j] >= 0, MF_ERR_INPUT, "%s:%d: <vertex id=\"%s\"> is on no edge; every vertex must end a crease or a "
                  "boundary edge", src, mf_sheet_vertex_line(s, j), mf_sheet_vertex_id(s, j));
done:
  mf_ptgrid_free(&og);
  mf_free(oxy);
  mf_free(orig);
  mf_free(clu);
  return err;
}

/* The edges: the pieces of the originals, in order along each (overlapping edges must agree;
 * with faces given every edge comes back whole); set on the sheet when its faces are computed. */
static int build_edges(build_ws *w) {
  int err = 0;
  mf_sheet *s = w->s;
  const mf_geom_partition *P = w->P;
  const char *src = w->src;
  const int *vmap = w->vmap;
  char what[400];
  pair_map pairs = {NULL, NULL, 0};
  int ne = 0;
  MF_MALLOC_GOTO(w->pieces, P->n_edges, piece);
  piece *pieces = w->pieces;
  for (int pe = 0; pe < P->n_edges; ++pe) {
    int s0 = P->edge_src_start[pe], s1 = P->edge_src_start[pe + 1];
    MF_CHECK_GOTO(s1 > s0, MF_ERR_INTERNAL, "geometry: partition edge %d has no source", pe);
    int o = P->edge_src[s0]; /* ascending: the first edge of the file */
    const mf_sheet_edge *eo = mf_sheet_edge_get(s, o);
    for (int k = s0 + 1; k < s1; ++k) {
      const mf_sheet_edge *eq = mf_sheet_edge_get(s, P->edge_src[k]);
      if (eq->kind != eo->kind) {
        edge_what(s, src, P->edge_src[k], what, sizeof what);
        MF_FAIL_GOTO(MF_ERR_INPUT,
                     "%s overlaps the edge of line %d, which has assignment %c, not %c: overlapping edges must agree",
                     what, eo->line, mf_edge_kind_letter(eo->kind), mf_edge_kind_letter(eq->kind));
      }
      MF_CHECK_GOTO(!w->given_faces, MF_ERR_INPUT, "%s:%d: <crease> overlaps the edge of line %d (with faces given, edges "
                    "must meet only at vertices)", src, eq->line, eo->line);
    }
    double a[2], b[2], pa[2], pb[2];
    mf_sheet_vertex(s, eo->v[0], a);
    mf_sheet_vertex(s, eo->v[1], b);
    int va = P->edge_v[2 * pe], vb = P->edge_v[2 * pe + 1];
    pa[0] = P->xy[2 * va]; pa[1] = P->xy[2 * va + 1];
    pb[0] = P->xy[2 * vb]; pb[1] = P->xy[2 * vb + 1];
    double d[2] = {b[0] - a[0], b[1] - a[1]};
    double ta = (pa[0] - a[0]) * d[0] + (pa[1] - a[1]) * d[1], tb = (pb[0] - a[0]) * d[0] + (pb[1] - a[1]) * d[1];
    pieces[pe].orig = o;
    pieces[pe].pe = pe;
    pieces[pe].t = 0.5 * (ta + tb);
    pieces[pe].piece_v[0] = ta <= tb ? vmap[va] : vmap[vb];
    pieces[pe].piece_v[1] = ta <= tb ? vmap[vb] : vmap[va];
  }
  qsort(pieces, (size_t)P->n_edges, sizeof *pieces, cmp_piece);
  if (w->given_faces) /* every edge must come back whole */
    for (int k = 0; k + 1 < P->n_edges; ++k)
      if (pieces[k].orig == pieces[k + 1].orig) {
        double x[2];
        mf_sheet_vertex(s, pieces[k].piece_v[1], x);
        edge_what(s, src, pieces[k].orig, what, sizeof what);
        MF_FAIL_GOTO(MF_ERR_INPUT, "%s is crossed or touched by another edge at (%g, %g) m; with <face> elements "
                     "given, edges must meet only at their end vertices (leave the faces out to have them computed)",
                     what, x[0], x[1]);
      }
  MF_MALLOC_GOTO(w->edges, P->n_edges, mf_sheet_edge);
  MF_MALLOC_GOTO(w->edge_pe, P->n_edges, int);
  MF_CALL_GOTO(pm_init(&pairs, (size_t)P->n_edges));
  for (int k = 0; k < P->n_edges; ++k) {
    int a = pieces[k].piece_v[0], b = pieces[k].piece_v[1], old;
    if (a == b) continue; /* its ends merged: shorter than the merge distance */
    pm_put(&pairs, a < b ? a : b, a < b ? b : a, pieces[k].orig, &old);
    if (old != pieces[k].orig) { /* two pieces merged into one: they must agree */
      const mf_sheet_edge *eo = mf_sheet_edge_get(s, old), *eq = mf_sheet_edge_get(s, pieces[k].orig);
      if (eo->kind != eq->kind) {
        edge_what(s, src, pieces[k].orig, what, sizeof what);
        MF_FAIL_GOTO(MF_ERR_INPUT, "%s and the edge of line %d become one between %s and %s when crossings closer than "
                     "%.3g mm merge, but one is %c and the other %c: move them apart or give a smaller --snap", what,
                     eo->line, mf_sheet_vertex_id(s, a), mf_sheet_vertex_id(s, b),
                     1e3 * fmax(2 * w->snap, mf_sheet_snap_get(s).tol), mf_edge_kind_letter(eq->kind),
                     mf_edge_kind_letter(eo->kind));
      }
      continue;
    }
    w->edges[ne] = *mf_sheet_edge_get(s, pieces[k].orig);
    w->edges[ne].v[0] = a;
    w->edges[ne].v[1] = b;
    w->edge_pe[ne] = pieces[k].pe;
    ++ne;
  }
  if (!w->given_faces) MF_CALL_GOTO(mf_sheet_set_edges(s, w->edges, ne));
done:
  pm_free(&pairs);
  return err;
}

/* The slits of the arrangement (edges with one face on both sides) at each partition vertex
 * (w->sl_start, w->sl) and the workspace of slit_path. */
static int build_slits(build_ws *w) {
  int err = 0;
  const mf_geom_partition *P = w->P;
  int nv = P->n_vertices;
  MF_MALLOC_GOTO(w->sl_start, nv + 1, int);
  MF_MALLOC_GOTO(w->sl_seen, nv, int);
  MF_MALLOC_GOTO(w->sl_to, nv, int);
  MF_MALLOC_GOTO(w->sl_queue, nv, int);
  for (int pe = 0; pe < P->n_edges; ++pe)
    if (P->edge_face[2 * pe] == P->edge_face[2 * pe + 1]) {
      ++w->sl_start[P->edge_v[2 * pe] + 1];
      ++w->sl_start[P->edge_v[2 * pe + 1] + 1];
    }
  for (int v = 0; v < nv; ++v) w->sl_start[v + 1] += w->sl_start[v];
  MF_MALLOC_GOTO(w->sl, w->sl_start[nv] + 1, int);
  memcpy(w->sl_queue, w->sl_start, (size_t)nv * sizeof(int)); /* the next free slot of each vertex */
  for (int pe = 0; pe < P->n_edges; ++pe)
    if (P->edge_face[2 * pe] == P->edge_face[2 * pe + 1]) {
      w->sl[w->sl_queue[P->edge_v[2 * pe]]++] = pe;
      w->sl[w->sl_queue[P->edge_v[2 * pe + 1]]++] = pe;
    }
done:
  return err;
}

/* The path from partition vertex a to b along the slits of face f (a breadth-first search
 * from b; the slits of one face form a forest, so the path is unique): its vertices from a
 * on, b left out, appended to out at *n. 0, or MF_ERR_INTERNAL when there is none. */
static int slit_path(build_ws *w, int f, int a, int b, int *out, int *n) {
  const mf_geom_partition *P = w->P;
  int qh = 0, qt = 0, stamp = ++w->sl_stamp;
  w->sl_seen[b] = stamp;
  w->sl_to[b] = -1;
  w->sl_queue[qt++] = b;
  while (qh < qt && w->sl_seen[a] != stamp) {
    int v = w->sl_queue[qh++];
    for (int k = w->sl_start[v]; k < w->sl_start[v + 1]; ++k) {
      int pe = w->sl[k], u = P->edge_v[2 * pe] == v ? P->edge_v[2 * pe + 1] : P->edge_v[2 * pe];
      if (P->edge_face[2 * pe] != f || w->sl_seen[u] == stamp) continue;
      w->sl_seen[u] = stamp;
      w->sl_to[u] = v; /* one step nearer b */
      w->sl_queue[qt++] = u;
    }
  }
  MF_CHECK(w->sl_seen[a] == stamp, MF_ERR_INTERNAL, "face %d: its boundary jumps from vertex %d to %d, which no slit "
           "joins", f, a, b);
  for (int v = a; v != b; v = w->sl_to[v]) out[(*n)++] = v;
  return 0;
}

/* The sheet vertices around signed loop l of partition face f, mapped through w->vmap, into
 * out (*n). The kernel leaves slits out of the loops; where a slit joins two parts of the
 * face's boundary (a crease from the boundary to an island of creases) the loop jumps, and
 * the path along the slits is put back, there and back like a bridge. */
static int loop_vertices(build_ws *w, int f, int l, int *out, int *n_out) {
  int err = 0, n = 0;
  const mf_geom_partition *P = w->P;
  const int *vmap = w->vmap;
  int k0 = P->loop_start[l], k1 = P->loop_start[l + 1];
  for (int k = k0; k < k1; ++k) {
    int se = P->loop_edge[k], e = (se > 0 ? se : -se) - 1;
    int sn = P->loop_edge[k + 1 < k1 ? k + 1 : k0], en = (sn > 0 ? sn : -sn) - 1;
    int to = P->edge_v[2 * e + (se > 0 ? 1 : 0)], next = P->edge_v[2 * en + (sn > 0 ? 0 : 1)];
    int m = n;
    out[m++] = P->edge_v[2 * e + (se > 0 ? 0 : 1)];
    if (to != next) MF_CALL_GOTO(slit_path(w, f, to, next, out, &m));
    for (int i = n; i < m; ++i) { /* merged vertices appear once */
      int v = vmap[out[i]];
      if (n == 0 || out[n - 1] != v) out[n++] = v;
    }
  }
  while (n > 1 && out[n - 1] == out[0]) --n;
  /* a spike x, b, x (a sliver whose two sides merged into one edge) is cut off: x, ... */
  for (int changed = 1; changed && n >= 3;) {
    changed = 0;
    for (int i = 0; i < n && n >= 3; ++i)
      if (out[i] == out[(i + 2) % n]) {
        int a = (i + 1) % n, b = (i + 2) % n; /* remove positions a and b */
        int k = 0;
        for (int j = 0; j < n; ++j)
          if (j != a && j != b) out[k++] = out[j];
        n = k;
        while (n > 1 && out[n - 1] == out[0]) --n;
        changed = 1;
        break;
      }
  }
done:
  *n_out = n;
  return err;
}

/* The position in out[n] from which a loop starts: its smallest vertex, then the smallest
 * successor (a vertex on a slit that joins two parts of the boundary appears twice). */
static int loop_first(const int *out, int n) {
  int m = 0;
  for (int i = 1; i < n; ++i)
    if (out[i] < out[m] || (out[i] == out[m] && out[(i + 1) % n] < out[(m + 1) % n])) m = i;
  return m;
}

/* The partition edges around each face (index f + 1; 0 the unbounded face), slits included
 * once: w->fe_start[nf + 2], w->fe. */
static int build_face_edges(build_ws *w) {
  int err = 0;
  const mf_geom_partition *P = w->P;
  int nf = P->n_faces, ne = P->n_edges;
  MF_MALLOC_GOTO(w->fe_start, nf + 2, int);
  MF_MALLOC_GOTO(w->fe, 2 * ne + 1, int);
  for (int pe = 0; pe < ne; ++pe) {
    int l = P->edge_face[2 * pe] + 1, r = P->edge_face[2 * pe + 1] + 1;
    ++w->fe_start[l + 1];
    if (r != l) ++w->fe_start[r + 1];
  }
  for (int f = 0; f <= nf; ++f) w->fe_start[f + 1] += w->fe_start[f];
  MF_MALLOC_GOTO(w->queue, nf + 1, int);
  memcpy(w->queue, w->fe_start, (size_t)(nf + 1) * sizeof(int)); /* the next free slot of each face */
  for (int pe = 0; pe < ne; ++pe) {
    int l = P->edge_face[2 * pe] + 1, r = P->edge_face[2 * pe + 1] + 1;
    w->fe[w->queue[l]++] = pe;
    if (r != l) w->fe[w->queue[r]++] = pe;
  }
done:
  return err;
}

/* The B-toggle walk from the outside (w->inside); *contradiction receives the first partition
 * edge across which a region came out both inside and outside, or -1. */
static void inside_by_toggle(build_ws *w, int *contradiction) {
  const mf_geom_partition *P = w->P;
  const int *okind = w->okind;
  int *inside = w->inside, *queue = w->queue, qh = 0, qt = 0;
  *contradiction = -1;
  inside[0] = 0;
  queue[qt++] = 0;
  while (qh < qt) {
    int f = queue[qh++];
    for (int k = w->fe_start[f]; k < w->fe_start[f + 1]; ++k) {
      int pe = w->fe[k], l = P->edge_face[2 * pe] + 1, r = P->edge_face[2 * pe + 1] + 1;
      if (l == r) continue;
      int o = l == f ? r : l;
      int b = okind[P->edge_src[P->edge_src_start[pe]]] == MF_EDGE_BOUNDARY;
      int want = b ? !inside[f] : inside[f];
      if (inside[o] < 0) {
        inside[o] = want;
        queue[qt++] = o;
      } else if (inside[o] != want) {
        *contradiction = pe;
        return;
      }
    }
  }
}

/* Origami Simulator's faces (js/pattern.js, removeBorderFaces): every bounded face with at least
 * one side that is not B; a B edge with such a face on both sides is read as unassigned (U): in
 * Origami Simulator it joins the two faces with no fold stiffness, a hinge, not a boundary.
 * Taken only when every crease then has the sheet on both sides (*ok); else the drawing stays
 * refused. */
static int inside_by_sides(build_ws *w, int *ok) {
  const mf_geom_partition *P = w->P;
  const int *okind = w->okind;
  int nf = P->n_faces, n_u = 0;
  w->inside[0] = 0;
  for (int f = 1; f <= nf; ++f) {
    w->inside[f] = 0;
    for (int k = w->fe_start[f]; k < w->fe_start[f + 1] && !w->inside[f]; ++k)
      w->inside[f] = okind[P->edge_src[P->edge_src_start[w->fe[k]]]] != MF_EDGE_BOUNDARY;
  }
  *ok = 1;
  for (int pe = 0; pe < P->n_edges && *ok; ++pe) {
    int l = P->edge_face[2 * pe] + 1, r = P->edge_face[2 * pe + 1] + 1;
    if (mf_edge_kind_folds((mf_edge_kind)okind[P->edge_src[P->edge_src_start[pe]]]) && w->inside[l] != w->inside[r])
      *ok = 0;
  }
  if (!*ok) return 0;
  int ne = mf_sheet_n_edges(w->s);
  for (int e = 0; e < ne; ++e) {
    w->edges[e] = *mf_sheet_edge_get(w->s, e);
    int pe = w->edge_pe[e], l = P->edge_face[2 * pe] + 1, r = P->edge_face[2 * pe + 1] + 1;
    if (w->edges[e].kind == MF_EDGE_BOUNDARY && l != r && w->inside[l] == 1 && w->inside[r] == 1) {
      w->edges[e].kind = MF_EDGE_UNASSIGNED;
      ++n_u;
    }
  }
  if (n_u == 0) return 0;
  MF_CALL(mf_sheet_set_edges(w->s, w->edges, ne));
  mf_sheet_snap_set_b_inside(w->s, n_u);
  return 0;
}

/* 2a. Which faces of the arrangement lie inside the sheet (w->inside, index f + 1; 0 the
 * unbounded face): a walk from the outside in which a B edge toggles; without B edges every
 * bounded face. An imported drawing whose B edges do not close into loops gets Origami
 * Simulator's faces when every crease has the sheet on both sides (inside_by_sides). */
static int build_inside(build_ws *w) {
  int err = 0;
  const mf_geom_partition *P = w->P;
  const int *okind = w->okind;
  int nf = P->n_faces, any_b = 0, bad = -1;
  char what[400];
  MF_MALLOC_GOTO(w->inside, nf + 1, int);
  MF_CALL_GOTO(build_face_edges(w));
  int *inside = w->inside;
  for (int pe = 0; pe < P->n_edges; ++pe) any_b |= okind[P->edge_src[P->edge_src_start[pe]]] == MF_EDGE_BOUNDARY;
  for (int f = 0; f <= nf; ++f) inside[f] = any_b ? -1 : (f > 0);
  if (any_b) inside_by_toggle(w, &bad);
  int sides_ok = 0;
  if (bad >= 0 && mf_sheet_snap_get(w->s).tol > 0) MF_CALL_GOTO(inside_by_sides(w, &sides_ok));
  if (bad >= 0 && !sides_ok) {
    int oe = P->edge_src[P->edge_src_start[bad]];
    if (w->oline[oe] > 0) snprintf(what, sizeof what, "%s:%d: <crease>", w->src, w->oline[oe]);
    else snprintf(what, sizeof what, "%s: edge %d", w->src, oe);
    MF_FAIL_GOTO(MF_ERR_INPUT, "%s: the boundary (B) edges do not close into loops around the sheet: a region "
                 "is both inside and outside here", what);
  }
done:
  return err;
}

/* 2b. The faces inside as the sheet's faces: each loop from its smallest vertex, holes and slits
 * bridged, in the canonical order. */
static int build_faces(build_ws *w) {
  int err = 0;
  mf_sheet *s = w->s;
  const mf_geom_partition *P = w->P;
  const int *vmap = w->vmap, *inside = w->inside;
  int nf = P->n_faces, total = 0, nin = 0;
  for (int f = 0; f < nf; ++f)
    if (inside[f + 1] == 1) {
      ++nin;
      for (int l = P->face_loop_start[f]; l < P->face_loop_start[f + 1]; ++l)
        total += P->loop_start[l + 1] - P->loop_start[l] + 2;
    }
  /* a slit: 4 entries bridged from the anchor, and at most 2 on the paths put back into loops */
  for (int pe = 0; pe < P->n_edges; ++pe) total += 6 * (P->edge_face[2 * pe] == P->edge_face[2 * pe + 1]);
  MF_CHECK_GOTO(nin > 0, MF_ERR_INPUT, "%s:%d: <sheet> its edges enclose no face", w->src, sheet_line(s));
  MF_CALL_GOTO(build_slits(w));
  MF_MALLOC_GOTO(w->loopbuf, total + 1, int);
  MF_MALLOC_GOTO(w->fverts, total + 1, int);
  MF_MALLOC_GOTO(w->keys, nin, face_key);
  int *loopbuf = w->loopbuf, *fverts = w->fverts;
  face_key *keys = w->keys;
  int nk = 0;
  for (int f = 0; f < nf; ++f) {
    if (inside[f + 1] != 1) continue;
    int l0 = P->face_loop_start[f], n;
    MF_CALL_GOTO(loop_vertices(w, f, l0, loopbuf, &n));
    if (n < 3) continue; /* a sliver between crossings that merged */
    int m = loop_first(loopbuf, n);
    keys[nk].m = loopbuf[m];
    keys[nk].next = loopbuf[(m + 1) % n];
    keys[nk].f = f;
    ++nk;
  }
  qsort(keys, (size_t)nk, sizeof *keys, cmp_face_key);
  MF_CALL_GOTO(mf_sheet_clear_faces(s));
  for (int k = 0; k < nk; ++k) {
    int f = keys[k].f, l0 = P->face_loop_start[f];
    int n, m, nfv = 0;
    MF_CALL_GOTO(loop_vertices(w, f, l0, loopbuf, &n));
    m = loop_first(loopbuf, n);
    for (int i = 0; i < n; ++i) fverts[nfv++] = loopbuf[(m + i) % n];
    int anchor = fverts[0];
    for (int l = l0 + 1; l < P->face_loop_start[f + 1]; ++l) { /* a hole: ... anchor, h0 ... hk, h0, (anchor) */
      int nh;
      MF_CALL_GOTO(loop_vertices(w, f, l, loopbuf, &nh));
      if (nh < 3) continue;
      fverts[nfv++] = anchor;
      for (int i = 0; i < nh; ++i) fverts[nfv++] = loopbuf[i];
      fverts[nfv++] = loopbuf[0];
    }
    for (int j = w->fe_start[f + 1]; j < w->fe_start[f + 2]; ++j) { /* a slit (the kernel leaves it out of the loops): ... anchor, p, q, p, (anchor) */
      int pe = w->fe[j];
      if (P->edge_face[2 * pe] == f && P->edge_face[2 * pe + 1] == f) {
        fverts[nfv++] = anchor;
        fverts[nfv++] = vmap[P->edge_v[2 * pe]];
        fverts[nfv++] = vmap[P->edge_v[2 * pe + 1]];
        fverts[nfv++] = vmap[P->edge_v[2 * pe]];
      }
    }
    /* mf_sheet_add_face stores CCW; the outer loop is CCW and the bridged holes keep the sign */
    MF_CALL_GOTO(mf_sheet_add_face(s, fverts, nfv, 0, NULL));
  }
done:
  return err;
}

/* 3a. The triangulation's constraints: every edge, and the sides of given faces but for bridges
 * and slits (w->seg over sheet vertices); each face's directed sides (w->dirmap; two faces along
 * one side the same way overlap). */
static int build_constraints(build_ws *w) {
  int err = 0, nseg = 0;
  const mf_sheet *s = w->s;
  pair_map loc = {NULL, NULL, 0}; /* the directed sides of one face */
  char what[400];
  int nv = mf_sheet_n_vertices(s), nf = mf_sheet_n_faces(s), ne = mf_sheet_n_edges(s);
  int nfv_total = 0;
  for (int f = 0; f < nf; ++f) {
    const int *v;
    int n;
    mf_sheet_face(s, f, &v, &n);
    nfv_total += n;
  }
  MF_CALL_GOTO(pm_init(&w->dirmap, (size_t)nfv_total));
  MF_CALL_GOTO(pm_init(&w->conmap, (size_t)(ne + nfv_total)));
  MF_MALLOC_GOTO(w->used, nv, int);
  MF_MALLOC_GOTO(w->seg, 2 * (ne + nfv_total), int);
  int *used = w->used, *seg = w->seg;
  for (int e = 0; e < ne; ++e) {
    const mf_sheet_edge *ed = mf_sheet_edge_get(s, e);
    int a = ed->v[0] < ed->v[1] ? ed->v[0] : ed->v[1], b = ed->v[0] < ed->v[1] ? ed->v[1] : ed->v[0], old;
    pm_put(&w->conmap, a, b, 1, &old);
    seg[2 * nseg] = a;
    seg[2 * nseg + 1] = b;
    ++nseg;
    used[a] = used[b] = 1;
  }
  for (int f = 0; f < nf; ++f) {
    const int *v;
    int n;
    mf_sheet_face(s, f, &v, &n);
    pm_free(&loc);
    MF_CALL_GOTO(pm_init(&loc, (size_t)n));
    for (int i = 0; i < n; ++i) pm_put(&loc, v[i], v[(i + 1) % n], 1, NULL);
    for (int i = 0; i < n; ++i) {
      int a = v[i], b = v[(i + 1) % n], old;
      if (a == b) continue;
      used[a] = 1;
      if (pm_get(&loc, b, a) >= 0) continue; /* a bridge or a slit, run both ways: not a side with the face on its left */
      pm_put(&w->dirmap, a, b, f, &old);
      if (old != f) {
        if (w->given_faces) {
          where(w->src, mf_sheet_face_line(s, f), "<face>", what, sizeof what);
          MF_FAIL_GOTO(MF_ERR_INPUT, "%s overlaps the face of line %d (both run along the side %s-%s the same way)", what,
                       mf_sheet_face_line(s, old), mf_sheet_vertex_id(s, a), mf_sheet_vertex_id(s, b));
        }
        MF_FAIL_GOTO(MF_ERR_INPUT, "%s: faces %d and %d computed from the edges both run along the side %s-%s the same "
                     "way: the crossings near there do not give a planar partition at the tolerance %.3g mm (try a "
                     "smaller --snap)", w->src, old, f, mf_sheet_vertex_id(s, a), mf_sheet_vertex_id(s, b),
                     1e3 * fmax(2 * w->snap, mf_sheet_snap_get(s).tol));
      }
    }
  }
  if (w->given_faces) /* the sides of given faces are constraints, except bridges and slits (run both ways in one loop) */
    for (int f = 0; f < nf; ++f) {
      const int *v;
      int n, old;
      mf_sheet_face(s, f, &v, &n);
      pm_free(&loc);
      MF_CALL_GOTO(pm_init(&loc, (size_t)n));
      for (int i = 0; i < n; ++i) pm_put(&loc, v[i], v[(i + 1) % n], 1, NULL);
      for (int i = 0; i < n; ++i) {
        int a = v[i], b = v[(i + 1) % n];
        if (a == b || pm_get(&loc, b, a) >= 0) continue;
        int lo2 = a < b ? a : b, hi2 = a < b ? b : a;
        if (pm_get(&w->conmap, lo2, hi2) >= 0) continue;
        pm_put(&w->conmap, lo2, hi2, 1, &old);
        seg[2 * nseg] = lo2;
        seg[2 * nseg + 1] = hi2;
        ++nseg;
      }
    }
done:
  pm_free(&loc);
  w->nseg = nseg;
  return err;
}

/* 3b. The constrained Delaunay triangulation of the vertices in use (w->tri over sheet vertices). */
static int build_triangulation(build_ws *w) {
  int err = 0, ncdt = 0;
  const mf_sheet *s = w->s;
  int nv = mf_sheet_n_vertices(s);
  MF_MALLOC_GOTO(w->cdt_index, nv, int);
  MF_MALLOC_GOTO(w->cdt_vertex, nv, int);
  MF_MALLOC_GOTO(w->cxy, 2 * nv, double);
  for (int i = 0; i < nv; ++i) {
    w->cdt_index[i] = -1;
    if (!w->used[i]) continue;
    double p[2];
    mf_sheet_vertex(s, i, p);
    w->cdt_index[i] = ncdt;
    w->cdt_vertex[ncdt] = i;
    w->cxy[2 * ncdt] = p[0];
    w->cxy[2 * ncdt + 1] = p[1];
    ++ncdt;
  }
  w->ncdt = ncdt;
  for (int k = 0; k < 2 * w->nseg; ++k) w->seg[k] = w->cdt_index[w->seg[k]];
  MF_CALL_GOTO(distinct_points(s, w->src, w->cxy, w->cdt_vertex, ncdt));
  err = mf_geom_triangulate(w->cxy, ncdt, w->seg, w->nseg, &w->tri, &w->nt);
  if (err == MF_ERR_INPUT) {                          /* in the file's terms */
    char msg[1024];
    memcpy(msg, mf_error_last()->msg, sizeof msg);
    msg[sizeof msg - 1] = '\0';
    err = MF_ERROR(MF_ERR_INPUT, "%s: the sheet cannot be triangulated (%s): creases that cross must meet at a vertex",
                   w->src, msg);
  }
  if (err) goto done;
  for (int k = 0; k < 3 * w->nt; ++k) w->tri[k] = w->cdt_vertex[w->tri[k]];
done:
  return err;
}

/* 3c. Each triangle's face: the face on whose side of a directed face side it lies, spread to
 * neighbours across unconstrained sides (w->tri_face, -1: outside every face). */
static int build_triangle_faces(build_ws *w) {
  int err = 0, nt = w->nt;
  const mf_sheet *s = w->s;
  const int *tri = w->tri;
  char what[400], w2[400];
  MF_CALL_GOTO(pm_init(&w->trimap, (size_t)(3 * nt)));
  MF_MALLOC_GOTO(w->tri_face, nt, int);
  mf_free(w->queue);
  w->queue = NULL;
  MF_MALLOC_GOTO(w->queue, nt, int);
  int *tri_face = w->tri_face, *queue = w->queue;
  int qh = 0, qt = 0;
  for (int t = 0; t < nt; ++t) {
    tri_face[t] = -1;
    for (int k = 0; k < 3; ++k) pm_put(&w->trimap, tri[3 * t + k], tri[3 * t + (k + 1) % 3], t, NULL);
  }
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      int f = pm_get(&w->dirmap, tri[3 * t + k], tri[3 * t + (k + 1) % 3]);
      if (f < 0) continue;
      if (tri_face[t] < 0) {
        tri_face[t] = f;
        queue[qt++] = t;
      } else if (tri_face[t] != f) {
        where(w->src, mf_sheet_face_line(s, f), "<face>", what, sizeof what);
        where(w->src, mf_sheet_face_line(s, tri_face[t]), "<face>", w2, sizeof w2);
        MF_FAIL_GOTO(MF_ERR_INPUT, "%s overlaps %s: the faces must tile the sheet without overlapping", what, w2);
      }
    }
  while (qh < qt) { /* spread across unconstrained sides */
    int t = queue[qh++];
    for (int k = 0; k < 3; ++k) {
      int a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
      if (pm_get(&w->conmap, a < b ? a : b, a < b ? b : a) >= 0) continue;
      int u = pm_get(&w->trimap, b, a);
      if (u < 0) continue;
      if (tri_face[u] < 0) {
        tri_face[u] = tri_face[t];
        queue[qt++] = u;
      } else if (tri_face[u] != tri_face[t]) {
        where(w->src, mf_sheet_face_line(s, tri_face[t]), "<face>", what, sizeof what);
        where(w->src, mf_sheet_face_line(s, tri_face[u]), "<face>", w2, sizeof w2);
        MF_FAIL_GOTO(MF_ERR_INPUT,
                     "%s and %s are not separated by edges: give the edges between faces as <crease> elements", what,
                     w2);
      }
    }
  }
done:
  return err;
}

/* 3d. The triangles inside a face set on the sheet, once the triangles of each face add up to
 * its area. */
static int build_keep_triangles(build_ws *w) {
  int err = 0, nt = w->nt, nk = 0;
  mf_sheet *s = w->s;
  const int *tri = w->tri, *tri_face = w->tri_face;
  int nf = mf_sheet_n_faces(s);
  char what[400];
  MF_MALLOC_GOTO(w->keep_tri, 3 * nt, int);
  MF_MALLOC_GOTO(w->keep_face, nt, int);
  MF_MALLOC_GOTO(w->farea, nf, double);
  double *farea = w->farea;
  for (int t = 0; t < nt; ++t) {
    if (tri_face[t] < 0) continue;
    double p[3][2];
    for (int k = 0; k < 3; ++k) mf_sheet_vertex(s, tri[3 * t + k], p[k]);
    farea[tri_face[t]] += 0.5 * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
    for (int k = 0; k < 3; ++k) w->keep_tri[3 * nk + k] = tri[3 * t + k];
    w->keep_face[nk++] = tri_face[t];
  }
  for (int f = 0; f < nf; ++f) {
    double a = 0;
    mf_sheet_face_area(s, f, &a, NULL);
    if (!(fabs(farea[f] - a) <= 1e-9 * fabs(a) + 1e-12 * w->size * w->size)) {
      where(w->src, mf_sheet_face_line(s, f), w->given_faces ? "<face>" : "face", what, sizeof what);
      MF_FAIL_GOTO(MF_ERR_INPUT, "%s %d: its triangles cover %g m^2 but it has area %g m^2: faces overlap or leave "
                   "gaps, or an edge crosses a face", what, f, farea[f], a);
    }
  }
  MF_CALL_GOTO(mf_sheet_set_triangles(s, w->keep_tri, w->keep_face, nk));
done:
  return err;
}

/* 4. The patches' faces checked, those without one located. */
static int build_patches(build_ws *w) {
  mf_sheet *s = w->s;
  int nf = mf_sheet_n_faces(s);
  for (int i = 0; i < mf_sheet_n_patches(s); ++i) {
    const mf_sheet_patch *q = mf_sheet_patch_get(s, i);
    MF_CHECK(q->face < nf, MF_ERR_INPUT, "%s:%d: <patch> face=\"%d\" names no face (the sheet has %d, numbered 0 to %d)",
             w->src, q->line, q->face, nf, nf - 1);
  }
  return mf_sheet_locate_patches(s, w->src);
}

int mf_sheet_build(mf_sheet *s, const char *source) {
  int err = 0;
  build_ws w;
  memset(&w, 0, sizeof w);
  MF_CHECK(s != NULL, MF_ERR_USAGE, "mf_sheet_build: no sheet");
  w.s = s;
  w.src = source ? source : "";
  w.nv0 = mf_sheet_n_vertices(s);
  w.ne0 = mf_sheet_n_edges(s);
  w.given_faces = mf_sheet_n_faces(s) > 0;
  MF_CHECK(w.nv0 >= 3, MF_ERR_INPUT, "%s:%d: <sheet> has %d vertices; a sheet needs at least 3", w.src, sheet_line(s), w.nv0);
  MF_CHECK(w.ne0 >= 3, MF_ERR_INPUT, "%s:%d: <sheet> has %d edges; a sheet needs at least its boundary", w.src,
           sheet_line(s), w.ne0);
  MF_CALL_GOTO(build_scale(&w));
  MF_CALL_GOTO(build_arrangement(&w));
  MF_CALL_GOTO(build_vertices(&w));
  MF_CALL_GOTO(build_edges(&w));
  if (!w.given_faces) {
    MF_CALL_GOTO(build_inside(&w));
    MF_CALL_GOTO(build_faces(&w));
  }
  MF_CALL_GOTO(build_constraints(&w));
  MF_CALL_GOTO(build_triangulation(&w));
  MF_CALL_GOTO(build_triangle_faces(&w));
  MF_CALL_GOTO(build_keep_triangles(&w));
  MF_CALL_GOTO(build_patches(&w));
done:
  return build_done(&w, err);
}
