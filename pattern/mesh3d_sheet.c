/* 3D meshes of sheets (mf_mesh3d.h, docs/fe3d.md "The mesh of a sheet"): the flat layout
 * triangulated in 2D with every crease's strip as its own region, then extruded layer by layer
 * into 18-node wedges.
 *
 * Layout (plain C, this file): each face is shrunk by half the width of each of its creases
 * (its corners the intersections of the offset edge lines; boundary edges are not offset). A
 * crease's strip is the polygon between the two shrunk faces' edges, closed at each end by the
 * crease's vertex: at an interior vertex the junction between the shrunk faces' corners is split
 * among its creases by the segments from the vertex to those corners (each strip ends in a point
 * at the vertex), so every crease owns the material next to it and no region of its own is needed
 * for the junction. Patches are polygons on their face's shrunk panel (a part that lies over a
 * crease strip is left out: the strip stays bare, as in the bar-and-hinge model).
 *
 * 2D mesh (gmsh's OpenCASCADE kernel, in a child process as every mesher here): the panels, strips
 * and patches as plane surfaces, fragmented so that shared segments become one curve (the mesh
 * conforms), meshed in P2 triangles (straight edges) of size h_crease within half the widest
 * crease width of any strip's curve and growing at 0.3 per unit distance to h_panel.
 *
 * Extrusion: one set of z levels for the whole sheet: the panels in 0 <= z <= t, each crease's slab
 * centred on their mid-surface, (t - t_c)/2 <= z <= (t + t_c)/2, patches on top, t <= z <= t +
 * t_patch. Every slab bound is a level; each gap between bounds is cut into ceil(gap / (t / layers))
 * quadratic layers, with a midside level in each. A region spans all levels of its z range, so two
 * regions meeting side by side share every level of their common range: the panel's side face is
 * bonded to the crease slab's side face node for node, free above and below it.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mesh_internal.h"
#include "gmsh_dl.h"
#include "mf_mesh3d.h"
#include "mf_sheet.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MMS 1e3            /* gmsh works in mm */
#define GROWTH 0.3         /* element size growth per unit distance from the creases */

typedef double xy_t[2];

typedef struct {
  int n;
  double (*xy)[2];         /* m, counter-clockwise */
} poly_t;

/* the layout and the results of one run; sheet_job_free releases it */
typedef struct {
  const mf_pattern *p;
  const mf_sheet *s;
  mf_mesh3d_options o;
  int nf, ne, np;          /* faces, creases, patches */
  poly_t *panel;           /* [nf] shrunk faces */
  poly_t *strip;           /* [ne] crease strips */
  int *strip_edge;         /* [ne] sheet edge of crease k (k + 1 the crease number) */
  double *z0, *z1;         /* [ne] the crease slabs' bounds (m) */
  poly_t *patch;           /* [np] */
  double t, h_panel, h_crease, w_max, t_thin;
  double *Z;               /* [nz] levels (m) */
  int nz;
  /* gmsh's 2D mesh */
  int n2;                  /* 2D nodes */
  double *xy2;             /* [2 n2] m */
  int nt;                  /* P2 triangles */
  int *tri;                /* [6 nt] */
  int *treg;               /* [nt] panel f (>= 0) or crease -(k + 1) */
  int *tpatch;             /* [nt] patch or -1 */
  int nsurf;
} sheet_job;

static const char *src_of(const mf_pattern *p) { return mf_pattern_source(p) ? mf_pattern_source(p) : "pattern"; }

static void poly_free(poly_t *a, int n) {
  for (int i = 0; a && i < n; ++i) mf_free(a[i].xy);
  mf_free(a);
}

static void sheet_job_free(sheet_job *j) {
  poly_free(j->panel, j->nf);
  poly_free(j->strip, j->ne);
  poly_free(j->patch, j->np);
  mf_free(j->strip_edge); mf_free(j->z0); mf_free(j->z1); mf_free(j->Z);
  mf_free(j->xy2); mf_free(j->tri); mf_free(j->treg); mf_free(j->tpatch);
}

static double cross2(const double a[2], const double b[2], const double c[2]) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

static double poly_area(const poly_t *q) {
  double A = 0.0;
  for (int i = 0; i < q->n; ++i) {
    const double *a = q->xy[i], *b = q->xy[(i + 1) % q->n];
    A += 0.5 * (a[0] * b[1] - a[1] * b[0]);
  }
  return A;
}

/* point in polygon (crossing number), or within tol of its boundary */
static int poly_contains(const poly_t *q, const double p[2], double tol) {
  int in = 0;
  for (int i = 0, k = q->n - 1; i < q->n; k = i++) {
    const double *a = q->xy[k], *b = q->xy[i];
    double ex = b[0] - a[0], ey = b[1] - a[1], l2 = ex * ex + ey * ey;
    double s = l2 > 0 ? ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / l2 : 0.0;
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    double dx = a[0] + s * ex - p[0], dy = a[1] + s * ey - p[1];
    if (dx * dx + dy * dy <= tol * tol) return 1;
    if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * ex) in = !in;
  }
  return in;
}

/* half the width of edge e when it is a crease (M, V, F, U), 0 on the boundary; cuts refused */
static int edge_offset(const sheet_job *j, int e, double *d) {
  const mf_sheet_edge *E = mf_sheet_edge_get(j->s, e);
  MF_CHECK(E->kind != MF_EDGE_CUT, MF_ERR_INPUT, "%s:%d: <crease> %d is a cut; the 3D mesh of a sheet does not split "
           "cuts yet", src_of(j->p), E->line, e + 1);
  *d = mf_edge_kind_folds(E->kind) ? 0.5 * mf_sheet_edge_width(j->s, e) : 0.0;
  return 0;
}

/* the sheet edge joining vertices a and b, or -1 */
static int edge_between(const mf_sheet *s, int a, int b) {
  for (int e = 0; e < mf_sheet_n_edges(s); ++e) {
    const mf_sheet_edge *E = mf_sheet_edge_get(s, e);
    if ((E->v[0] == a && E->v[1] == b) || (E->v[0] == b && E->v[1] == a)) return e;
  }
  return -1;
}

/* face f shrunk by its creases' half widths: corner k the intersection of the offset lines of
 * the edges (k-1, k) and (k, k+1); faces must be convex */
static int shrink_face(sheet_job *j, int f) {
  int err = 0, n;
  const int *v;
  double *d = NULL, (*P)[2] = NULL;
  mf_sheet_face(j->s, f, &v, &n);
  MF_MALLOC_GOTO(d, n, double);
  MF_MALLOC_GOTO(P, n, xy_t);
  for (int k = 0; k < n; ++k) {
    mf_sheet_vertex(j->s, v[k], P[k]);
    int e = edge_between(j->s, v[k], v[(k + 1) % n]);
    MF_CHECK_GOTO(e >= 0, MF_ERR_INTERNAL, "face %d: no edge between its vertices %d and %d", f, v[k], v[(k + 1) % n]);
    MF_CALL_GOTO(edge_offset(j, e, &d[k]));
  }
  poly_t *q = &j->panel[f];
  MF_MALLOC_GOTO(q->xy, n, xy_t);
  q->n = n;
  for (int k = 0; k < n; ++k) {
    int km = (k + n - 1) % n, kp = (k + 1) % n;
    double a[2] = {P[k][0] - P[km][0], P[k][1] - P[km][1]}, b[2] = {P[kp][0] - P[k][0], P[kp][1] - P[k][1]};
    double la = hypot(a[0], a[1]), lb = hypot(b[0], b[1]);
    double na[2] = {-a[1] / la, a[0] / la}, nb[2] = {-b[1] / lb, b[0] / lb};   /* inward normals (CCW face) */
    double det = na[0] * nb[1] - na[1] * nb[0];
    MF_CHECK_GOTO(cross2(P[km], P[k], P[kp]) > -1e-12 * la * lb, MF_ERR_INPUT, "%s: face %d is not convex at its "
                  "vertex %s; the 3D mesh of a sheet takes convex faces", src_of(j->p), f,
                  mf_sheet_vertex_id(j->s, v[k]));
    if (fabs(det) < 1e-9) {                                          /* collinear edges: one offset line */
      MF_CHECK_GOTO(fabs(d[km] - d[k]) <= 1e-9 * (la + lb), MF_ERR_INPUT, "%s: face %d: creases of different widths "
                    "meet in a straight line at vertex %s", src_of(j->p), f, mf_sheet_vertex_id(j->s, v[k]));
      q->xy[k][0] = P[k][0] + d[k] * nb[0];
      q->xy[k][1] = P[k][1] + d[k] * nb[1];
    } else {                                                         /* na.x = na.P + da, nb.x = nb.P + db */
      double ra = na[0] * P[k][0] + na[1] * P[k][1] + d[km], rb = nb[0] * P[k][0] + nb[1] * P[k][1] + d[k];
      q->xy[k][0] = (ra * nb[1] - rb * na[1]) / det;
      q->xy[k][1] = (na[0] * rb - nb[0] * ra) / det;
    }
  }
  for (int k = 0; k < n; ++k) {                                      /* every shrunk edge keeps its direction */
    int kp = (k + 1) % n;
    double a = (q->xy[kp][0] - q->xy[k][0]) * (P[kp][0] - P[k][0]) + (q->xy[kp][1] - q->xy[k][1]) * (P[kp][1] - P[k][1]);
    MF_CHECK_GOTO(a > 1e-12 * (P[kp][0] - P[k][0]) * (P[kp][0] - P[k][0]) + 1e-12 * (P[kp][1] - P[k][1]) * (P[kp][1] - P[k][1]),
                  MF_ERR_INPUT, "%s: face %d is no wider than the half-strips of its creases: its edge %s-%s "
                  "shrinks to nothing; narrower creases or a wider face", src_of(j->p), f,
                  mf_sheet_vertex_id(j->s, v[k]), mf_sheet_vertex_id(j->s, v[kp]));
  }
done:
  mf_free(d);
  mf_free(P);
  return err;
}

/* index in face f of the corner at vertex v */
static int corner_of(const mf_sheet *s, int f, int v) {
  int n;
  const int *fv;
  mf_sheet_face(s, f, &fv, &n);
  for (int k = 0; k < n; ++k)
    if (fv[k] == v) return k;
  return -1;
}

/* crease k's strip: a, B's corner at a, B's corner at b, b, A's corner at b, A's corner at a (A on
 * the left of a -> b) */
static int make_strip(sheet_job *j, int k) {
  int e = j->strip_edge[k], A, B;
  const mf_sheet_edge *E = mf_sheet_edge_get(j->s, e);
  MF_CALL(mf_sheet_edge_faces(j->s, e, &A, &B));
  MF_CHECK(A >= 0 && B >= 0, MF_ERR_INPUT, "%s:%d: crease %d has a face on one side only", src_of(j->p), E->line, k + 1);
  int a = E->v[0], b = E->v[1];
  int Aa = corner_of(j->s, A, a), Ab = corner_of(j->s, A, b), Ba = corner_of(j->s, B, a), Bb = corner_of(j->s, B, b);
  poly_t *q = &j->strip[k];
  q->xy = (double (*)[2])mf_malloc(6 * sizeof *q->xy);
  MF_CHECK(q->xy != NULL, MF_ERR_MEMORY, "mesh3d: out of memory");
  q->n = 6;
  mf_sheet_vertex(j->s, a, q->xy[0]);
  memcpy(q->xy[1], j->panel[B].xy[Ba], sizeof q->xy[1]);
  memcpy(q->xy[2], j->panel[B].xy[Bb], sizeof q->xy[2]);
  mf_sheet_vertex(j->s, b, q->xy[3]);
  memcpy(q->xy[4], j->panel[A].xy[Ab], sizeof q->xy[4]);
  memcpy(q->xy[5], j->panel[A].xy[Aa], sizeof q->xy[5]);
  MF_CHECK(poly_area(q) > 0, MF_ERR_INPUT, "%s:%d: crease %d: its strip is degenerate", src_of(j->p), E->line, k + 1);
  double tc = mf_sheet_edge_thickness(j->s, e);
  j->z0[k] = 0.5 * (j->t - tc);
  j->z1[k] = 0.5 * (j->t + tc);
  j->w_max = fmax(j->w_max, mf_sheet_edge_width(j->s, e));
  j->t_thin = fmin(j->t_thin, tc);
  return 0;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* the z levels: every slab bound, each gap cut into ceil(gap / (t / layers)) layers, midside levels */
static int make_levels(sheet_job *j) {
  int err = 0, nb = 0;
  double *b = NULL, tol = 1e-9 * j->t, target = j->t / j->o.layers;
  MF_MALLOC_GOTO(b, 2 + 2 * (size_t)j->ne + (size_t)j->np, double);
  b[nb++] = 0.0;
  b[nb++] = j->t;
  for (int k = 0; k < j->ne; ++k) { b[nb++] = j->z0[k]; b[nb++] = j->z1[k]; }
  for (int i = 0; i < j->np; ++i) b[nb++] = j->t + mf_sheet_patch_get(j->s, i)->thickness;
  qsort(b, (size_t)nb, sizeof *b, cmp_double);
  int nu = 0;
  for (int i = 0; i < nb; ++i)
    if (nu == 0 || b[i] > b[nu - 1] + tol) b[nu++] = b[i];
  int nl = 0;
  for (int i = 0; i + 1 < nu; ++i) nl += (int)ceil((b[i + 1] - b[i]) / target - 1e-9);
  j->nz = 2 * nl + 1;
  MF_MALLOC_GOTO(j->Z, j->nz, double);
  int l = 0;
  for (int i = 0; i + 1 < nu; ++i) {
    int n = (int)ceil((b[i + 1] - b[i]) / target - 1e-9);
    for (int s = 0; s < 2 * n; ++s) j->Z[l++] = b[i] + (b[i + 1] - b[i]) * s / (2.0 * n);
  }
  j->Z[l] = b[nu - 1];
done:
  mf_free(b);
  return err;
}

/* the level index of height z (a slab bound) */
static int level_of(const sheet_job *j, double z) {
  int best = 0;
  for (int l = 0; l < j->nz; l += 2)
    if (fabs(j->Z[l] - z) < fabs(j->Z[best] - z)) best = l;
  return best;
}

/* patch i as a counter-clockwise polygon */
static int make_patch(sheet_job *j, int i) {
  const mf_sheet_patch *P = mf_sheet_patch_get(j->s, i);
  MF_CHECK(P->face >= 0 && P->thickness > 0, MF_ERR_INPUT, "%s:%d: patch %d lies on no face or has no thickness",
           src_of(j->p), P->line, i + 1);
  poly_t *q = &j->patch[i];
  q->xy = (double (*)[2])mf_malloc((size_t)P->n * sizeof *q->xy);
  MF_CHECK(q->xy != NULL, MF_ERR_MEMORY, "mesh3d: out of memory");
  q->n = P->n;
  memcpy(q->xy, P->xy, (size_t)P->n * sizeof *q->xy);
  if (poly_area(q) < 0)
    for (int a = 0, b = q->n - 1; a < b; ++a, --b) {
      double t0 = q->xy[a][0], t1 = q->xy[a][1];
      q->xy[a][0] = q->xy[b][0]; q->xy[a][1] = q->xy[b][1];
      q->xy[b][0] = t0; q->xy[b][1] = t1;
    }
  return 0;
}

static int make_layout(sheet_job *j) {
  int err = 0;
  j->nf = mf_sheet_n_faces(j->s);
  j->ne = mf_sheet_n_creases(j->s);
  j->np = mf_sheet_n_patches(j->s);
  j->t = mf_sheet_thickness(j->s);
  j->t_thin = j->t;
  MF_CHECK(j->nf > 0 && j->t > 0, MF_ERR_INPUT, "%s: the sheet has no faces or no thickness", src_of(j->p));
  MF_MALLOC_GOTO(j->panel, j->nf, poly_t);
  MF_MALLOC_GOTO(j->strip, j->ne > 0 ? j->ne : 1, poly_t);
  MF_MALLOC_GOTO(j->patch, j->np > 0 ? j->np : 1, poly_t);
  MF_MALLOC_GOTO(j->strip_edge, j->ne + 1, int);
  MF_MALLOC_GOTO(j->z0, j->ne + 1, double);
  MF_MALLOC_GOTO(j->z1, j->ne + 1, double);
  for (int f = 0; f < j->nf; ++f) MF_CALL_GOTO(shrink_face(j, f));
  for (int k = 0; k < j->ne; ++k) {
    j->strip_edge[k] = mf_sheet_crease_edge(j->s, k + 1);
    MF_CALL_GOTO(make_strip(j, k));
  }
  for (int i = 0; i < j->np; ++i) MF_CALL_GOTO(make_patch(j, i));
  MF_CALL_GOTO(make_levels(j));
done:
  return err;
}

/* ---------------------------------------------------------------- gmsh, in the child */

static const mf_gmsh_api *gs_;
#define GS(name) gs_->name
#define GS_OK(call)                                                                                       \
  do {                                                                                                    \
    int ierr_ = 0;                                                                                        \
    call;                                                                                                 \
    if (ierr_) {                                                                                          \
      char why_[1024];                                                                                    \
      MF_FAIL_GOTO(MF_ERR_INTERNAL, "gmsh failed in %.60s: %s", #call, mf_gmsh_last_error(gs_, why_, sizeof why_)); \
    }                                                                                                     \
  } while (0)
#define IERRS (&ierr_)

/* one polygon as an OpenCASCADE plane surface; *tag */
static int occ_polygon(const poly_t *q, int *tag) {
  int err = 0, *pt = NULL, *ln = NULL, loop;
  MF_MALLOC_GOTO(pt, q->n, int);
  MF_MALLOC_GOTO(ln, q->n, int);
  for (int i = 0; i < q->n; ++i) GS_OK(pt[i] = GS(ModelOccAddPoint)(q->xy[i][0] * MMS, q->xy[i][1] * MMS, 0, 0, -1, IERRS));
  for (int i = 0; i < q->n; ++i) GS_OK(ln[i] = GS(ModelOccAddLine)(pt[i], pt[(i + 1) % q->n], -1, IERRS));
  GS_OK(loop = GS(ModelOccAddCurveLoop)(ln, (size_t)q->n, -1, IERRS));
  GS_OK(*tag = GS(ModelOccAddPlaneSurface)(&loop, 1, -1, IERRS));
done:
  mf_free(pt);
  mf_free(ln);
  return err;
}

/* every polygon, fragmented into conforming surfaces */
static int gs_geometry(sheet_job *j) {
  int err = 0, n = j->nf + j->ne + j->np, *dt = NULL, *out = NULL, **map = NULL;
  size_t nout = 0, *map_n = NULL, map_nn = 0;
  MF_MALLOC_GOTO(dt, 2 * (size_t)n, int);
  int k = 0;
  for (int f = 0; f < j->nf; ++f, ++k) { dt[2 * k] = 2; MF_CALL_GOTO(occ_polygon(&j->panel[f], &dt[2 * k + 1])); }
  for (int c = 0; c < j->ne; ++c, ++k) { dt[2 * k] = 2; MF_CALL_GOTO(occ_polygon(&j->strip[c], &dt[2 * k + 1])); }
  for (int i = 0; i < j->np; ++i, ++k) { dt[2 * k] = 2; MF_CALL_GOTO(occ_polygon(&j->patch[i], &dt[2 * k + 1])); }
  if (n > 1)
    GS_OK(GS(ModelOccFragment)(dt, 2, dt + 2, 2 * (size_t)(n - 1), &out, &nout, &map, &map_n, &map_nn, -1, 1, 1, IERRS));
  GS_OK(GS(ModelOccSynchronize)(IERRS));
  j->nsurf = (int)(nout / 2);
done:
  if (out) GS(Free)(out);
  for (size_t q = 0; map && q < map_nn; ++q) GS(Free)(map[q]);
  if (map) GS(Free)(map);
  if (map_n) GS(Free)(map_n);
  mf_free(dt);
  return err;
}

/* the size field: h_crease on and near the strips' curves, growing to h_panel */
static int gs_sizes(sheet_job *j) {
  int err = 0, *dt = NULL, nc = 0, fd, ft;
  size_t n = 0;
  double *crv = NULL, tol = 1e-6 * j->t;
  GS_OK(GS(ModelGetEntities)(&dt, &n, 1, IERRS));
  MF_MALLOC_GOTO(crv, n / 2 + 1, double);
  for (size_t c = 0; c < n / 2; ++c) {
    double lo[3], hi[3];
    GS_OK(GS(ModelGetBoundingBox)(1, dt[2 * c + 1], &lo[0], &lo[1], &lo[2], &hi[0], &hi[1], &hi[2], IERRS));
    double mid[2] = {0.5 * (lo[0] + hi[0]) / MMS, 0.5 * (lo[1] + hi[1]) / MMS};   /* straight segments */
    for (int k = 0; k < j->ne; ++k)
      if (poly_contains(&j->strip[k], mid, tol)) { crv[nc++] = dt[2 * c + 1]; break; }
  }
  GS_OK(GS(OptionSetNumber)("Mesh.MeshSizeMin", j->h_crease * MMS, IERRS));
  GS_OK(GS(OptionSetNumber)("Mesh.MeshSizeMax", j->h_panel * MMS, IERRS));
  GS_OK(GS(OptionSetNumber)("Mesh.MeshSizeFromPoints", 0, IERRS));
  GS_OK(GS(OptionSetNumber)("Mesh.MeshSizeFromCurvature", 0, IERRS));
  GS_OK(GS(OptionSetNumber)("Mesh.MeshSizeExtendFromBoundary", 0, IERRS));
  if (nc > 0 && j->h_crease < j->h_panel) {
    GS_OK(fd = GS(ModelMeshFieldAdd)("Distance", -1, IERRS));
    GS_OK(GS(ModelMeshFieldSetNumbers)(fd, "CurvesList", crv, (size_t)nc, IERRS));
    GS_OK(GS(ModelMeshFieldSetNumber)(fd, "NumPointsPerCurve", 50, IERRS));
    GS_OK(ft = GS(ModelMeshFieldAdd)("Threshold", -1, IERRS));
    GS_OK(GS(ModelMeshFieldSetNumber)(ft, "InField", fd, IERRS));
    GS_OK(GS(ModelMeshFieldSetNumber)(ft, "LcMin", j->h_crease * MMS, IERRS));
    GS_OK(GS(ModelMeshFieldSetNumber)(ft, "LcMax", j->h_panel * MMS, IERRS));
    GS_OK(GS(ModelMeshFieldSetNumber)(ft, "DistMin", 0.5 * j->w_max * MMS, IERRS));
    GS_OK(GS(ModelMeshFieldSetNumber)(ft, "DistMax", (0.5 * j->w_max + (j->h_panel - j->h_crease) / GROWTH) * MMS, IERRS));
    GS_OK(GS(ModelMeshFieldSetAsBackgroundMesh)(ft, IERRS));
  }
  GS_OK(GS(OptionSetNumber)("Mesh.Algorithm", 6, IERRS));           /* Frontal-Delaunay */
  GS_OK(GS(OptionSetNumber)("Mesh.SecondOrderLinear", 1, IERRS));   /* straight edges */
  GS_OK(GS(ModelMeshGenerate)(2, IERRS));
  GS_OK(GS(ModelMeshSetOrder)(2, IERRS));
done:
  if (dt) GS(Free)(dt);
  mf_free(crv);
  return err;
}

/* which region triangle t (centroid c) belongs to */
static int classify(sheet_job *j, int t, const double c[2]) {
  j->treg[t] = INT_MIN;
  j->tpatch[t] = -1;
  for (int k = 0; k < j->ne && j->treg[t] == INT_MIN; ++k)
    if (poly_contains(&j->strip[k], c, 0.0)) j->treg[t] = -(k + 1);
  for (int f = 0; f < j->nf && j->treg[t] == INT_MIN; ++f)
    if (poly_contains(&j->panel[f], c, 0.0)) j->treg[t] = f;
  MF_CHECK(j->treg[t] != INT_MIN, MF_ERR_INTERNAL, "mesh3d: 2D triangle at (%g, %g) mm in no panel or crease strip",
           c[0] * MMS, c[1] * MMS);
  for (int i = 0; i < j->np && j->treg[t] >= 0; ++i)
    if (mf_sheet_patch_get(j->s, i)->face == j->treg[t] && poly_contains(&j->patch[i], c, 0.0)) j->tpatch[t] = i;
  return 0;
}

/* the 2D P2 mesh: nodes, triangles counter-clockwise, their regions */
static int gs_collect(sheet_job *j) {
  int err = 0, *node_of = NULL;
  size_t *nt = NULL, nnt = 0, *et = NULL, net = 0, *ent = NULL, nent = 0, ncoord = 0, npc = 0, max_tag = 0;
  double *coord = NULL, *pc = NULL;
  GS_OK(GS(ModelMeshGetNodes)(&nt, &nnt, &coord, &ncoord, &pc, &npc, -1, -1, 0, 0, IERRS));
  for (size_t k = 0; k < nnt; ++k) max_tag = nt[k] > max_tag ? nt[k] : max_tag;
  MF_MALLOC_GOTO(node_of, max_tag + 1, int);
  for (size_t k = 0; k <= max_tag; ++k) node_of[k] = -1;
  j->n2 = (int)nnt;
  MF_MALLOC_GOTO(j->xy2, 2 * nnt, double);
  for (size_t k = 0; k < nnt; ++k) {
    node_of[nt[k]] = (int)k;
    j->xy2[2 * k] = coord[3 * k] / MMS;
    j->xy2[2 * k + 1] = coord[3 * k + 1] / MMS;
  }
  GS_OK(GS(ModelMeshGetElementsByType)(9, &et, &net, &ent, &nent, -1, 0, 1, IERRS));   /* TRI6 */
  j->nt = (int)net;
  MF_MALLOC_GOTO(j->tri, 6 * net, int);
  MF_MALLOC_GOTO(j->treg, net, int);
  MF_MALLOC_GOTO(j->tpatch, net, int);
  for (int t = 0; t < j->nt; ++t) {
    int *q = j->tri + 6 * t;
    for (int a = 0; a < 6; ++a) {
      size_t g = ent[6 * (size_t)t + (size_t)a];
      MF_CHECK_GOTO(g <= max_tag && node_of[g] >= 0, MF_ERR_INTERNAL, "mesh3d: gmsh triangle with unknown node %zu", g);
      q[a] = node_of[g];
    }
    const double *A = j->xy2 + 2 * q[0], *B = j->xy2 + 2 * q[1], *C = j->xy2 + 2 * q[2];
    if (cross2(A, B, C) < 0) {                                       /* (0 2 1), edges 2-0, 1-2, 0-1 */
      int r[6] = {q[0], q[2], q[1], q[5], q[4], q[3]};
      memcpy(q, r, sizeof r);
    }
    double c[2] = {(A[0] + B[0] + C[0]) / 3.0, (A[1] + B[1] + C[1]) / 3.0};
    MF_CALL_GOTO(classify(j, t, c));
  }
done:
  if (nt) GS(Free)(nt);
  if (coord) GS(Free)(coord);
  if (pc) GS(Free)(pc);
  if (et) GS(Free)(et);
  if (ent) GS(Free)(ent);
  mf_free(node_of);
  return err;
}

/* ---------------------------------------------------------------- the extrusion */

/* the wedge's nodes as (triangle node, level within the layer): the element kernel's order
 * (VTK_BIQUADRATIC_QUADRATIC_WEDGE, engine/fe3d/fe3d_internal.h) */
static const int wtri[18] = {0, 1, 2, 0, 1, 2, 3, 4, 5, 3, 4, 5, 0, 1, 2, 3, 4, 5};
static const int wline[18] = {0, 0, 0, 2, 2, 2, 0, 0, 0, 2, 2, 2, 1, 1, 1, 1, 1, 1};

/* wedge faces, outward, as (corners, edge nodes, centre): TRI6 in 6 slots, QUAD9 in 9 */
static const int wface[5][9] = {{0, 2, 1, 8, 7, 6, -1, -1, -1},     /* bottom */
                                {3, 4, 5, 9, 10, 11, -1, -1, -1},   /* top */
                                {0, 1, 4, 3, 6, 13, 9, 12, 15},
                                {1, 2, 5, 4, 7, 14, 10, 13, 16},
                                {2, 0, 3, 5, 8, 12, 11, 14, 17}};

typedef struct {
  int key[4];   /* sorted corners (-1 first for triangles) */
  int elem, face;
} face_rec;

static int cmp_face(const void *a, const void *b) {
  const face_rec *x = (const face_rec *)a, *y = (const face_rec *)b;
  for (int k = 0; k < 4; ++k)
    if (x->key[k] != y->key[k]) return x->key[k] < y->key[k] ? -1 : 1;
  return 0;
}

static void sort4(int *k) {
  for (int a = 1; a < 4; ++a)
    for (int b = a; b > 0 && k[b - 1] > k[b]; --b) { int t = k[b]; k[b] = k[b - 1]; k[b - 1] = t; }
}

/* what the extrusion builds */
typedef struct {
  int *lo, *hi, *base;     /* [n2] level range and first 3D node of each 2D node's column */
  int nn, ne;
  double *xyz;
  int *en, *er;
  int nfc, capf;
  int *fn, *fg;
  char **rname, **gname;
  int nr, ng;
} ext_t;

static void ext_free(ext_t *x) {
  mf_free(x->lo); mf_free(x->hi); mf_free(x->base); mf_free(x->xyz); mf_free(x->en); mf_free(x->er);
  mf_free(x->fn); mf_free(x->fg);
  for (int i = 0; x->rname && i < x->nr; ++i) mf_free(x->rname[i]);
  for (int i = 0; x->gname && i < x->ng; ++i) mf_free(x->gname[i]);
  mf_free(x->rname); mf_free(x->gname);
}

/* the level ranges of triangle t: its slab [*a0, *a1] and its patch's [*b0, *b1] (b0 > b1: none) */
static void tri_levels(const sheet_job *j, int t, int *a0, int *a1, int *b0, int *b1) {
  int r = j->treg[t];
  if (r >= 0) { *a0 = 0; *a1 = level_of(j, j->t); }
  else { *a0 = level_of(j, j->z0[-r - 1]); *a1 = level_of(j, j->z1[-r - 1]); }
  *b0 = 1; *b1 = 0;
  if (j->tpatch[t] >= 0) { *b0 = level_of(j, j->t); *b1 = level_of(j, j->t + mf_sheet_patch_get(j->s, j->tpatch[t])->thickness); }
}

/* the node columns: each 2D node spans the union of its triangles' ranges (contiguous: the crease
 * slabs are nested about the mid-surface, patches sit on the panels) */
static int ext_nodes(const sheet_job *j, ext_t *x) {
  int err = 0;
  MF_MALLOC_GOTO(x->lo, j->n2, int);
  MF_MALLOC_GOTO(x->hi, j->n2, int);
  MF_MALLOC_GOTO(x->base, j->n2, int);
  for (int n = 0; n < j->n2; ++n) { x->lo[n] = INT_MAX; x->hi[n] = -1; }
  for (int t = 0; t < j->nt; ++t) {
    int a0, a1, b0, b1;
    tri_levels(j, t, &a0, &a1, &b0, &b1);
    if (b0 <= b1) a1 = b1 > a1 ? b1 : a1;
    for (int a = 0; a < 6; ++a) {
      int n = j->tri[6 * t + a];
      x->lo[n] = a0 < x->lo[n] ? a0 : x->lo[n];
      x->hi[n] = a1 > x->hi[n] ? a1 : x->hi[n];
    }
  }
  x->nn = 0;
  for (int n = 0; n < j->n2; ++n) {
    MF_CHECK_GOTO(x->hi[n] >= x->lo[n], MF_ERR_INTERNAL, "mesh3d: 2D node %d in no triangle", n);
    x->base[n] = x->nn;
    x->nn += x->hi[n] - x->lo[n] + 1;
  }
  MF_MALLOC_GOTO(x->xyz, 3 * (size_t)x->nn, double);
  for (int n = 0; n < j->n2; ++n)
    for (int l = x->lo[n]; l <= x->hi[n]; ++l) {
      double *p = x->xyz + 3 * (size_t)(x->base[n] + l - x->lo[n]);
      p[0] = j->xy2[2 * n]; p[1] = j->xy2[2 * n + 1]; p[2] = j->Z[l];
    }
done:
  return err;
}

static int node_at(const ext_t *x, int n2, int l) { return x->base[n2] + l - x->lo[n2]; }

/* the wedges of triangle t between levels l0 and l1 (even), region r, appended */
static void ext_block(const sheet_job *j, ext_t *x, int t, int l0, int l1, int r) {
  for (int L = l0; L + 2 <= l1; L += 2) {
    int *en = x->en + 18 * (size_t)x->ne;
    for (int a = 0; a < 18; ++a) en[a] = node_at(x, j->tri[6 * t + wtri[a]], L + wline[a]);
    x->er[x->ne++] = r;
  }
}

/* regions: panel:<f> (0-based faces, as <fix face>), crease:<k> (1-based, as fold<k>), mae:<i> (1-based) */
static int ext_elements(const sheet_job *j, ext_t *x) {
  int err = 0, cap = 0;
  for (int t = 0; t < j->nt; ++t) {
    int a0, a1, b0, b1;
    tri_levels(j, t, &a0, &a1, &b0, &b1);
    cap += (a1 - a0) / 2 + (b0 <= b1 ? (b1 - b0) / 2 : 0);
  }
  MF_MALLOC_GOTO(x->en, 18 * (size_t)cap + 1, int);
  MF_MALLOC_GOTO(x->er, (size_t)cap + 1, int);
  for (int t = 0; t < j->nt; ++t) {
    int a0, a1, b0, b1, r = j->treg[t];
    tri_levels(j, t, &a0, &a1, &b0, &b1);
    ext_block(j, x, t, a0, a1, r >= 0 ? r : j->nf + (-r - 1));
    if (b0 <= b1) ext_block(j, x, t, b0, b1, j->nf + j->ne + j->tpatch[t]);
  }
  x->nr = j->nf + j->ne + j->np;
  MF_MALLOC_GOTO(x->rname, (size_t)x->nr + 1, char *);
  for (int i = 0; i < x->nr; ++i) {
    char buf[48];
    if (i < j->nf) snprintf(buf, sizeof buf, "panel:%d", i);
    else if (i < j->nf + j->ne) snprintf(buf, sizeof buf, "crease:%d", i - j->nf + 1);
    else snprintf(buf, sizeof buf, "mae:%d", i - j->nf - j->ne + 1);
    MF_CHECK_GOTO((x->rname[i] = mf_strdup(buf)) != NULL, MF_ERR_MEMORY, "mesh3d: out of memory");
  }
done:
  return err;
}

static int add_group(ext_t *x, const char *name, int *g) {
  for (int i = 0; i < x->ng; ++i)
    if (strcmp(x->gname[i], name) == 0) { *g = i; return 0; }
  char **ng = (char **)mf_realloc(x->gname, (size_t)(x->ng + 1) * sizeof *ng);
  MF_CHECK(ng != NULL, MF_ERR_MEMORY, "mesh3d: out of memory");
  x->gname = ng;
  MF_CHECK((x->gname[x->ng] = mf_strdup(name)) != NULL, MF_ERR_MEMORY, "mesh3d: out of memory");
  *g = x->ng++;
  return 0;
}

/* face k of element e into group g */
static int add_face(ext_t *x, int e, int k, int g) {
  if (x->nfc == x->capf) {
    int nc = 2 * x->capf + 256;
    int *a = (int *)mf_realloc(x->fn, 9 * (size_t)nc * sizeof(int));
    MF_CHECK(a != NULL, MF_ERR_MEMORY, "mesh3d: out of memory");
    x->fn = a;
    int *b = (int *)mf_realloc(x->fg, (size_t)nc * sizeof(int));
    MF_CHECK(b != NULL, MF_ERR_MEMORY, "mesh3d: out of memory");
    x->fg = b;
    x->capf = nc;
  }
  for (int a = 0; a < 9; ++a) x->fn[9 * (size_t)x->nfc + a] = wface[k][a] < 0 ? -1 : x->en[18 * (size_t)e + wface[k][a]];
  x->fg[x->nfc++] = g;
  return 0;
}

/* 2D node at the sheet's vertex v, or -1 */
static int node2_at(const sheet_job *j, int v) {
  double p[2], best = INFINITY;
  int n = -1;
  mf_sheet_vertex(j->s, v, p);
  for (int k = 0; k < j->n2; ++k) {
    double d = hypot(j->xy2[2 * k] - p[0], j->xy2[2 * k + 1] - p[1]);
    if (d < best) { best = d; n = k; }
  }
  return best < 1e-6 * j->t ? n : -1;
}

/* outside faces (shared by no second element): "surface"; on the supports: "support" and
 * "fix:face:<f>" (the panel's bottom faces), "fix:vertex:<v>" (the outside faces touching the
 * column of nodes at the vertex) */
static int ext_faces(const sheet_job *j, ext_t *x) {
  int err = 0, gs, gsup = -1, *col = NULL;
  face_rec *fr = NULL;
  size_t nrec = 5 * (size_t)x->ne;
  MF_MALLOC_GOTO(fr, nrec + 1, face_rec);
  for (int e = 0; e < x->ne; ++e)
    for (int k = 0; k < 5; ++k) {
      face_rec *r = &fr[5 * (size_t)e + k];
      for (int a = 0; a < 4; ++a) r->key[a] = (k < 2 && a == 3) ? -1 : x->en[18 * (size_t)e + wface[k][a]];
      sort4(r->key);
      r->elem = e;
      r->face = k;
    }
  qsort(fr, nrec, sizeof *fr, cmp_face);
  MF_CALL_GOTO(add_group(x, "surface", &gs));
  int nfix_f = mf_sheet_n_fixed_faces(j->s), nfix_v = mf_sheet_n_fixed_vertices(j->s);
  if (nfix_f + nfix_v > 0) MF_CALL_GOTO(add_group(x, "support", &gsup));
  MF_MALLOC_GOTO(col, (size_t)x->nn + 1, int);                       /* 1 + fixed vertex k on a column node */
  for (int k = 0; k < nfix_v; ++k) {
    int v = mf_sheet_fixed_vertex(j->s, k, NULL), n = node2_at(j, v);
    MF_CHECK_GOTO(n >= 0, MF_ERR_INTERNAL, "mesh3d: fixed vertex %d is no node of the 2D mesh", v);
    for (int l = x->lo[n]; l <= x->hi[n]; ++l) col[node_at(x, n, l)] = 1 + k;
  }
  for (size_t i = 0; i < nrec;) {
    size_t m = i + 1;
    while (m < nrec && cmp_face(&fr[i], &fr[m]) == 0) ++m;
    MF_CHECK_GOTO(m - i <= 2, MF_ERR_INTERNAL, "mesh3d: an element face shared by %zu elements", m - i);
    if (m - i == 1) {
      int e = fr[i].elem, k = fr[i].face, g;
      char name[64];
      MF_CALL_GOTO(add_face(x, e, k, gs));
      int r = x->er[e], fixed_face = 0;
      for (int q = 0; q < nfix_f; ++q) fixed_face |= k == 0 && r == mf_sheet_fixed_face(j->s, q, NULL);
      if (fixed_face) {
        snprintf(name, sizeof name, "fix:face:%d", r);
        MF_CALL_GOTO(add_group(x, name, &g));
        MF_CALL_GOTO(add_face(x, e, k, g));
      }
      int vk = 0;
      for (int a = 0; a < 9 && wface[k][a] >= 0 && !vk; ++a) vk = col[x->en[18 * (size_t)e + wface[k][a]]];
      if (vk) {
        int v = mf_sheet_fixed_vertex(j->s, vk - 1, NULL);
        snprintf(name, sizeof name, "fix:vertex:%s", mf_sheet_vertex_id(j->s, v)[0] ? mf_sheet_vertex_id(j->s, v) : "?");
        MF_CALL_GOTO(add_group(x, name, &g));
        MF_CALL_GOTO(add_face(x, e, k, g));
      }
      if (fixed_face || vk) MF_CALL_GOTO(add_face(x, e, k, gsup));
    }
    i = m;
  }
done:
  mf_free(fr);
  mf_free(col);
  return err;
}

static int ext_make(sheet_job *j, mf_mesh3d **out) {
  int err = 0;
  ext_t x;
  memset(&x, 0, sizeof x);
  MF_CALL_GOTO(ext_nodes(j, &x));
  MF_CALL_GOTO(ext_elements(j, &x));
  MF_CALL_GOTO(ext_faces(j, &x));
  mf_mesh3d_data d;
  memset(&d, 0, sizeof d);
  d.n_nodes = x.nn;
  d.xyz = x.xyz;
  d.type = MF_ELEM3_WEDGE18;
  d.nodes_per_element = 18;
  d.n_elements = x.ne;
  d.elem_node = x.en;
  d.elem_region = x.er;
  d.n_regions = x.nr;
  d.region_name = (const char *const *)x.rname;
  d.nodes_per_face = 9;
  d.n_faces = x.nfc;
  d.face_node = x.fn;
  d.face_group = x.fg;
  d.n_groups = x.ng;
  d.group_name = (const char *const *)x.gname;
  MF_CALL_GOTO(mf_mesh3d_create(&d, out));
done:
  ext_free(&x);
  return err;
}

/* the gmsh part and the extrusion (in the meshing process) */
static int generate_sheet(void *arg, mf_mesh3d **out, mf_mesh3d_info *info) {
  sheet_job *j = (sheet_job *)arg;
  int err = 0, up = 0, ierr = 0;
  MF_CALL_GOTO(mf_gmsh_load(&gs_));
  GS(Initialize)(0, NULL, 0, &ierr);
  MF_CHECK_GOTO(!ierr, MF_ERR_INTERNAL, "mesh3d: gmsh could not be initialised");
  up = 1;
  GS_OK(GS(OptionSetNumber)("General.Terminal", 0, IERRS));
  GS_OK(GS(OptionSetNumber)("General.Verbosity", 1, IERRS));
  GS_OK(GS(LoggerStart)(IERRS));
  GS_OK(GS(ModelAdd)("magfold-sheet3d", IERRS));
  MF_CALL_GOTO(gs_geometry(j));
  MF_CALL_GOTO(gs_sizes(j));
  MF_CALL_GOTO(gs_collect(j));
  MF_CALL_GOTO(ext_make(j, out));
  info->volumes = j->nsurf;
done:
  if (up) {
    int e2 = 0;
    GS(LoggerStop)(&e2);
    GS(Finalize)(&e2);
  }
  return err;
}

int mf_mesh3d_build_sheet(const mf_pattern *p, const mf_mesh3d_options *opt, mf_mesh3d **out, mf_mesh3d_info *info) {
  int err = 0;
  sheet_job j;
  mf_mesh3d_info got;
  double t0 = mf_clock_seconds();
  memset(&j, 0, sizeof j);
  memset(&got, 0, sizeof got);
  MF_CHECK(p && out, MF_ERR_USAGE, "mf_mesh3d_build_sheet: no pattern or output pointer");
  *out = NULL;
  j.p = p;
  j.s = mf_pattern_sheet(p);
  MF_CHECK(j.s != NULL, MF_ERR_INPUT, "%s: the pattern has no <sheet>", src_of(p));
  if (opt) j.o = *opt; else mf_mesh3d_options_default(&j.o);
  MF_CHECK(j.o.order == 0 || j.o.order == 2, MF_ERR_USAGE, "mesh3d: a sheet is meshed in quadratic wedges (order 2), "
           "not order %d", j.o.order);
  j.o.order = 2;
  if (j.o.layers <= 0) j.o.layers = 2;
  if (j.o.across <= 0) j.o.across = 4;
  MF_CALL_GOTO(make_layout(&j));
  double w_min = INFINITY, area = 0.0, area_c = 0.0;
  for (int k = 0; k < j.ne; ++k) {
    w_min = fmin(w_min, mf_sheet_edge_width(j.s, j.strip_edge[k]));
    area_c += poly_area(&j.strip[k]);
  }
  for (int f = 0; f < j.nf; ++f) area += poly_area(&j.panel[f]);
  j.h_panel = j.o.h > 0 ? j.o.h : 2.0 * j.t;                         /* in-plane: twice the panel thickness */
  j.h_crease = j.ne > 0 ? fmin(j.h_panel, w_min / j.o.across) : j.h_panel;
  /* about 2.3 triangles per h^2, times the layers of each region */
  double est = 2.3 * (area / (j.h_panel * j.h_panel) + area_c / (j.h_crease * j.h_crease)) * (j.nz - 1) / 2.0;
  MF_CHECK_GOTO(est < 2e6, MF_ERR_INPUT, "%s: a 3D mesh of the sheet at %g mm (%g mm in the creases) would have about "
                "%.3g wedges; a larger size", src_of(p), j.h_panel * 1e3, j.h_crease * 1e3, est);
  mf_isolated_job3 iso = {generate_sheet, &j};
  char what[512];
  snprintf(what, sizeof what, "%s: the 3D mesh of the sheet (%g mm, %g mm in the creases; about %.3g wedges)", src_of(p),
           j.h_panel * 1e3, j.h_crease * 1e3, est);
  MF_CALL_GOTO(mf_mesh3d_isolated(&iso, what, out, &got));
  if (info) {
    *info = got;
    info->h = j.h_panel;
    info->h_crease = j.h_crease;
    info->thinnest = j.t_thin;
    info->levels = j.nz;
  }
done:
  if (info) info->seconds = mf_clock_seconds() - t0;
  sheet_job_free(&j);
  return err;
}
