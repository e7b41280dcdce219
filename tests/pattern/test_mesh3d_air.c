/* The air box around a 3D strip mesh (pattern/mesh3d.c, mf_mesh3d_options.air), checked by the
 * test's own geometry (the boxes rebuilt from the pattern, not from the mesh):
 *  1. the Zhao 2019 rod in air of margin L: every region's volume is its box's, the air's the air
 *     box's less the structure's; straight TET10 (midside nodes at the midpoints, positive
 *     volumes); conformity: every element face is shared by two elements or is a "box" triangle
 *     on the box's boundary, every "surface" triangle is the face of exactly one air and one
 *     structure element, "clamp" and "end" lie on x = 0 and x = L with the area t w; the element
 *     sizes follow the rule (h in the structure, about h + grading d in the air);
 *  2. bottom-face.xml (patches on both faces, so the box reaches below y = 0), coarse: the same;
 *  3. without air the meshes are those of main (node, element and face counts at the default
 *     options, gmsh 4.8.4), and the air's other options change nothing while air = 0;
 *  4. bad air options and an air box for a sheet are refused.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_mesh3d.h"
#include "mf_pattern.h"
#include "mf_sheet_io.h"
#include "test_util.h"

/* signed volume of the tetrahedron (a, b, c, d): (b - a) . ((c - a) x (d - a)) / 6 */
static double tet_volume(const double *a, const double *b, const double *c, const double *d) {
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; ++k) { u[k] = b[k] - a[k]; v[k] = c[k] - a[k]; w[k] = d[k] - a[k]; }
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0;
}

static double tri_area(const double *a, const double *b, const double *c) {
  double u[3], v[3];
  for (int k = 0; k < 3; ++k) { u[k] = b[k] - a[k]; v[k] = c[k] - a[k]; }
  double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

static mf_pattern *read_pattern(const char *src, const char *name) {
  char path[4096];
  mf_pattern *p = NULL;
  snprintf(path, sizeof path, "%s/patterns/%s", src, name);
  CHECK(mf_pattern_read_any(path, &p) == 0, "read %s: %s", path, mf_error_last()->msg);
  return p;
}

/* ---------------------------------------------------------------- the geometry, from the pattern */

#define MAXBOX 16

typedef struct {
  int n;                 /* boxes: the substrate, then the patches */
  double b[MAXBOX][6];   /* x0 y0 z0 x1 y1 z1 (m) */
  double air[6];         /* the air box */
  double L, t, w;
} geom;

static double box_volume(const double *b) { return (b[3] - b[0]) * (b[4] - b[1]) * (b[5] - b[2]); }
static double box_area(const double *b) {
  double a = b[3] - b[0], c = b[4] - b[1], e = b[5] - b[2];
  return 2 * (a * c + a * e + c * e);
}

static int make_geom(const mf_pattern *p, double air, geom *g) {
  const mf_strip *st = mf_pattern_strip(p);
  g->L = st->length; g->t = st->thickness; g->w = st->width;
  g->n = 1 + mf_pattern_n_patches(p);
  if (g->n > MAXBOX) return -1;
  double b0[6] = {0, 0, -0.5 * g->w, g->L, g->t, 0.5 * g->w};
  memcpy(g->b[0], b0, sizeof b0);
  for (int i = 1; i < g->n; ++i) {
    const mf_patch *q = mf_pattern_patch(p, i - 1);
    double y0 = q->face == MF_FACE_TOP ? g->t : -q->thickness;
    double bi[6] = {q->at, y0, -0.5 * g->w, q->at + q->length, y0 + q->thickness, 0.5 * g->w};
    memcpy(g->b[i], bi, sizeof bi);
  }
  for (int k = 0; k < 3; ++k) {
    double lo = g->b[0][k], hi = g->b[0][3 + k];
    for (int i = 1; i < g->n; ++i) { lo = fmin(lo, g->b[i][k]); hi = fmax(hi, g->b[i][3 + k]); }
    g->air[k] = lo - air * g->L;
    g->air[3 + k] = hi + air * g->L;
  }
  return 0;
}

/* distance from x to the nearest structure box (the distance to the structure) */
static double dist_structure(const geom *g, const double *x) {
  double dmin = INFINITY;
  for (int i = 0; i < g->n; ++i) {
    double s = 0.0;
    for (int k = 0; k < 3; ++k) {
      double e = fmax(0.0, fmax(g->b[i][k] - x[k], x[k] - g->b[i][3 + k]));
      s += e * e;
    }
    dmin = fmin(dmin, sqrt(s));
  }
  return dmin;
}

/* the plane of the air box (0 .. 5) holding all of the face's nodes, or -1 */
static int box_plane(const geom *g, const mf_mesh3d_data *d, const int *q) {
  double tol = 1e-9 * g->L;
  for (int pl = 0; pl < 6; ++pl) {
    int all = 1;
    for (int c = 0; c < d->nodes_per_face && all; ++c) all = fabs(d->xyz[3 * q[c] + pl % 3] - g->air[pl]) < tol;
    if (all) return pl;
  }
  return -1;
}

/* ---------------------------------------------------------------- element faces */

typedef struct { int v[3]; int air; } face_key;

static int cmp_face(const void *a, const void *b) {
  const face_key *x = a, *y = b;
  for (int k = 0; k < 3; ++k)
    if (x->v[k] != y->v[k]) return x->v[k] < y->v[k] ? -1 : 1;
  return 0;
}

static void sort3(int *v) {
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2 - i; ++j)
      if (v[j] > v[j + 1]) { int t = v[j]; v[j] = v[j + 1]; v[j + 1] = t; }
}

/* the element faces [4 n_elements], sorted; *nk their number */
static face_key *element_faces(const mf_mesh3d_data *d, int r_air, size_t *nk) {
  static const int fv[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  *nk = 4 * (size_t)d->n_elements;
  face_key *k = malloc(*nk * sizeof *k);
  if (!k) return NULL;
  for (int e = 0; e < d->n_elements; ++e)
    for (int f = 0; f < 4; ++f) {
      face_key *q = k + 4 * (size_t)e + f;
      for (int c = 0; c < 3; ++c) q->v[c] = d->elem_node[(size_t)d->nodes_per_element * (size_t)e + (size_t)fv[f][c]];
      sort3(q->v);
      q->air = d->elem_region[e] == r_air;
    }
  qsort(k, *nk, sizeof *k, cmp_face);
  return k;
}

/* the element faces matching the triangle q: *n_air air and *n_struct structure elements */
static void match_face(const face_key *k, size_t nk, const int *q, int *n_air, int *n_struct) {
  face_key t;
  for (int c = 0; c < 3; ++c) t.v[c] = q[c];
  sort3(t.v);
  *n_air = *n_struct = 0;
  const face_key *hit = bsearch(&t, k, nk, sizeof *k, cmp_face);
  if (!hit) return;
  while (hit > k && cmp_face(hit - 1, &t) == 0) --hit;
  for (; hit < k + nk && cmp_face(hit, &t) == 0; ++hit) {
    if (hit->air) ++*n_air;
    else ++*n_struct;
  }
}

/* ---------------------------------------------------------------- the checks */

/* region volumes against the boxes; straight, positive elements */
static void check_volumes(const mf_mesh3d *m, const mf_mesh3d_data *d, const geom *g, int r_air) {
  static const int ed[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};
  double *V = calloc((size_t)d->n_regions, sizeof *V), vmin = INFINITY, mid_err = 0.0;
  if (!V) return;
  for (int e = 0; e < d->n_elements; ++e) {
    const int *q = d->elem_node + 10 * (size_t)e;
    double v = tet_volume(d->xyz + 3 * q[0], d->xyz + 3 * q[1], d->xyz + 3 * q[2], d->xyz + 3 * q[3]);
    V[d->elem_region[e]] += v;
    vmin = fmin(vmin, v / pow(g->L, 3));
    for (int k = 0; k < 6; ++k)
      for (int c = 0; c < 3; ++c)
        mid_err = fmax(mid_err, fabs(d->xyz[3 * q[4 + k] + c] - 0.5 * (d->xyz[3 * q[ed[k][0]] + c] + d->xyz[3 * q[ed[k][1]] + c])));
  }
  double worst = 0.0, Vs = 0.0, Vs_mesh = 0.0;
  for (int i = 0; i < g->n; ++i) {
    char name[32];
    if (i == 0) snprintf(name, sizeof name, "substrate");
    else snprintf(name, sizeof name, "mae:%d", i);
    int r = mf_mesh3d_find_region(m, name);
    CHECK(r == i, "region %s at %d, not %d", name, r, i);
    if (r < 0) continue;
    worst = fmax(worst, fabs(V[r] / box_volume(g->b[i]) - 1));
    Vs += box_volume(g->b[i]);
    Vs_mesh += V[r];
  }
  double Va = box_volume(g->air) - Vs, air_err = fabs(V[r_air] / Va - 1);
  printf("  volumes: structure %.9g mm^3 (boxes %.9g; worst region %.2e), air %.9g mm^3 (box - structure %.9g; %.2e); "
         "smallest tet %.2e L^3; midside nodes off by %.1e mm\n", Vs_mesh * 1e9, Vs * 1e9, worst, V[r_air] * 1e9, Va * 1e9,
         air_err, vmin, mid_err * 1e3);
  CHECK(worst < 1e-10, "structure regions' volumes off their boxes' by %g", worst);
  CHECK(air_err < 1e-9, "air volume %.12g vs box - structure %.12g", V[r_air], Va);
  CHECK(vmin > 0, "a tetrahedron of volume %g L^3 (not positive)", vmin);
  CHECK(mid_err < 1e-9 * g->L, "midside nodes off their edges' midpoints by %g m (not straight)", mid_err);
  free(V);
}

/* every element face shared by two elements or a "box" triangle on the box; "surface" between one
 * air and one structure element; clamp / end on x = 0 / L with area t w */
static void check_faces(const mf_mesh3d *m, const mf_mesh3d_data *d, const geom *g, int r_air) {
  size_t nk = 0;
  face_key *k = element_faces(d, r_air, &nk);
  int gs = mf_mesh3d_find_group(m, "surface"), gb = mf_mesh3d_find_group(m, "box");
  int gc = mf_mesh3d_find_group(m, "clamp"), ge = mf_mesh3d_find_group(m, "end");
  CHECK(k && gs >= 0 && gb >= 0 && gc >= 0 && ge >= 0, "groups surface %d, box %d, clamp %d, end %d", gs, gb, gc, ge);
  if (!k || gs < 0 || gb < 0 || gc < 0 || ge < 0) { free(k); return; }
  int once = 0, more = 0;
  for (size_t i = 0; i < nk;) {
    size_t j = i;
    while (j < nk && cmp_face(k + i, k + j) == 0) ++j;
    once += j - i == 1;
    more += j - i > 2;
    i = j;
  }
  int n_box = 0, box_off = 0, box_bad = 0, n_surf = 0, surf_bad = 0, ce_bad = 0;
  double A_box = 0, A_surf = 0, A_clamp = 0, A_end = 0;
  for (int f = 0; f < d->n_faces; ++f) {
    const int *q = d->face_node + 6 * (size_t)f;
    double A = tri_area(d->xyz + 3 * q[0], d->xyz + 3 * q[1], d->xyz + 3 * q[2]);
    int na, ns;
    match_face(k, nk, q, &na, &ns);
    if (d->face_group[f] == gb) {
      n_box++;
      A_box += A;
      box_off += box_plane(g, d, q) < 0;
      box_bad += !(na == 1 && ns == 0);
    } else if (d->face_group[f] == gs) {
      n_surf++;
      A_surf += A;
      surf_bad += !(na == 1 && ns == 1);
    } else if (d->face_group[f] == gc || d->face_group[f] == ge) {
      double x = d->face_group[f] == gc ? 0.0 : g->L;
      for (int c = 0; c < 6; ++c) ce_bad += fabs(d->xyz[3 * q[c]] - x) > 1e-9 * g->L || d->xyz[3 * q[c] + 1] < -1e-9 * g->L ||
                                             d->xyz[3 * q[c] + 1] > g->t * (1 + 1e-9);
      ce_bad += !(na == 1 && ns == 1);
      if (d->face_group[f] == gc) A_clamp += A; else A_end += A;
    }
  }
  /* the structure's outside: the boxes' faces less both sides of every patch's footprint (the
   * patches here touch the substrate only) */
  double A_struct = 0.0;
  for (int i = 0; i < g->n; ++i) A_struct += box_area(g->b[i]) - (i > 0 ? 2 * (g->b[i][3] - g->b[i][0]) * g->w : 0.0);
  printf("  faces: %d element faces on one element only, %d shared by more than two; \"box\" %d triangles (%d off the box, %d not "
         "one air element's), area %.9g mm^2 (box %.9g); \"surface\" %d triangles (%d not one air and one structure "
         "element's), area %.9g mm^2 (structure %.9g); clamp %.6g, end %.6g mm^2 (t w %.6g), %d bad\n", once, more, n_box,
         box_off, box_bad, A_box * 1e6, box_area(g->air) * 1e6, n_surf, surf_bad, A_surf * 1e6, A_struct * 1e6,
         A_clamp * 1e6, A_end * 1e6, g->t * g->w * 1e6, ce_bad);
  CHECK(more == 0 && once == n_box && box_off == 0 && box_bad == 0, "not conforming or box faces wrong: %d by more than two, "
        "%d on one element vs %d box triangles, %d off the box, %d not an air element's", more, once, n_box, box_off, box_bad);
  CHECK(surf_bad == 0 && n_surf > 0, "%d of %d surface triangles not between one air and one structure element", surf_bad, n_surf);
  CHECK(fabs(A_box / box_area(g->air) - 1) < 1e-10 && fabs(A_surf / A_struct - 1) < 1e-10, "areas: box %.12g of %.12g, "
        "surface %.12g of %.12g", A_box, box_area(g->air), A_surf, A_struct);
  CHECK(ce_bad == 0 && fabs(A_clamp / (g->t * g->w) - 1) < 1e-10 && fabs(A_end / (g->t * g->w) - 1) < 1e-10,
        "clamp %g / end %g of t w %g, %d bad nodes or neighbours", A_clamp, A_end, g->t * g->w, ce_bad);
  free(k);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* mean edge length per element against the asked size: h in the structure, min(h + grading d,
 * h_max) in the air (d: the centroid's distance to the structure); quartiles printed */
static void check_sizes(const mf_mesh3d_data *d, const geom *g, int r_air, double h, double grading, double h_max) {
  static const int ed[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};
  double *ra = malloc((size_t)d->n_elements * sizeof *ra), *rs = malloc((size_t)d->n_elements * sizeof *rs);
  int na = 0, ns = 0;
  if (!ra || !rs) { free(ra); free(rs); return; }
  for (int e = 0; e < d->n_elements; ++e) {
    const int *q = d->elem_node + 10 * (size_t)e;
    double l = 0.0, c[3] = {0, 0, 0};
    for (int k = 0; k < 6; ++k) {
      double s = 0.0;
      for (int i = 0; i < 3; ++i) { double u = d->xyz[3 * q[ed[k][1]] + i] - d->xyz[3 * q[ed[k][0]] + i]; s += u * u; }
      l += sqrt(s) / 6;
    }
    for (int a = 0; a < 4; ++a)
      for (int i = 0; i < 3; ++i) c[i] += 0.25 * d->xyz[3 * q[a] + i];
    if (d->elem_region[e] == r_air) ra[na++] = l / fmin(h + grading * dist_structure(g, c), h_max);
    else rs[ns++] = l / h;
  }
  qsort(ra, (size_t)na, sizeof *ra, cmp_double);
  qsort(rs, (size_t)ns, sizeof *rs, cmp_double);
  printf("  mean edge / asked size: structure %d elements, quartiles %.3f %.3f %.3f; air %d elements, quartiles %.3f %.3f "
         "%.3f\n", ns, rs[ns / 4], rs[ns / 2], rs[3 * ns / 4], na, ra[na / 4], ra[na / 2], ra[3 * na / 4]);
  /* as test_mesh3d.c's rule for the mean edge against h */
  CHECK(rs[ns / 2] > 0.5 && rs[ns / 2] < 1.5 && ra[na / 2] > 0.5 && ra[na / 2] < 1.5,
        "median edge / size: structure %g, air %g", rs[ns / 2], ra[na / 2]);
  free(ra);
  free(rs);
}

/* mesh the pattern in air, check it all; *ne the element count */
static void check_in_air(const char *src, const char *name, double air, double h_factor) {
  mf_pattern *p = read_pattern(src, name);
  mf_mesh3d *m = NULL;
  mf_mesh3d_info info;
  geom g;
  if (!p) return;
  CHECK(make_geom(p, air, &g) == 0, "%s: too many patches", name);
  mf_mesh3d_options o;
  mf_mesh3d_options_default(&o);
  o.air = air;
  if (h_factor > 0) o.h = h_factor * g.t;
  int rc = mf_mesh3d_build(p, &o, &m, &info);
  CHECK(rc == 0 && m, "%s in air: %s", name, mf_error_last()->msg);
  if (!m) goto done;
  mf_mesh3d_data d;
  mf_mesh3d_view(m, &d);
  int r_air = mf_mesh3d_find_region(m, "air"), n_air = 0;
  for (int e = 0; e < d.n_elements; ++e) n_air += d.elem_region[e] == r_air;
  printf("%s, air margin %g L (box %.4g x %.4g x %.4g mm): %d nodes, %d TET10 (%d in the air), %d faces, %d volumes; h %.4g "
         "mm, in the air up to %.4g mm (%.2f s)\n", name, air, (g.air[3] - g.air[0]) * 1e3, (g.air[4] - g.air[1]) * 1e3,
         (g.air[5] - g.air[2]) * 1e3, d.n_nodes, d.n_elements, n_air, d.n_faces, info.volumes, info.h * 1e3,
         info.air_h_max * 1e3, info.seconds);
  CHECK(d.type == MF_ELEM3_TET10 && r_air == d.n_regions - 1 && d.n_regions == g.n + 1,
        "type %d, air region %d of %d regions", d.type, r_air, d.n_regions);
  CHECK(info.air_elements == n_air && n_air > 0, "info: %d air elements, the mesh %d", info.air_elements, n_air);
  CHECK(fabs(info.air_h_max - 0.5 * g.L) < 1e-15, "default largest size L / 2 = %g, got %g", 0.5 * g.L, info.air_h_max);
  if (r_air == d.n_regions - 1 && d.type == MF_ELEM3_TET10) {
    check_volumes(m, &d, &g, r_air);
    check_faces(m, &d, &g, r_air);
    check_sizes(&d, &g, r_air, info.h, 0.4, info.air_h_max);
  }
done:
  mf_mesh3d_destroy(&m);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- 3. without air */

static int same_mesh(const mf_mesh3d_data *a, const mf_mesh3d_data *b) {
  if (a->n_nodes != b->n_nodes || a->n_elements != b->n_elements || a->n_faces != b->n_faces ||
      a->n_regions != b->n_regions || a->n_groups != b->n_groups)
    return 0;
  return memcmp(a->xyz, b->xyz, 3 * sizeof(double) * (size_t)a->n_nodes) == 0 &&
         memcmp(a->elem_node, b->elem_node, sizeof(int) * (size_t)a->n_elements * (size_t)a->nodes_per_element) == 0 &&
         memcmp(a->elem_region, b->elem_region, sizeof(int) * (size_t)a->n_elements) == 0 &&
         memcmp(a->face_node, b->face_node, sizeof(int) * (size_t)a->n_faces * (size_t)a->nodes_per_face) == 0 &&
         memcmp(a->face_group, b->face_group, sizeof(int) * (size_t)a->n_faces) == 0;
}

/* counts measured on main (commit 359660f, gmsh 4.8.4) at the default options */
static void test_no_air(const char *src, const char *name, int nodes, int elements, int faces) {
  mf_pattern *p = read_pattern(src, name);
  mf_mesh3d *m = NULL, *m2 = NULL;
  if (!p) return;
  mf_mesh3d_options o;
  mf_mesh3d_options_default(&o);
  o.air_grading = 0.9;   /* no effect without air */
  o.air_h_max = 1e-3;
  int rc = mf_mesh3d_build(p, NULL, &m, NULL), rc2 = mf_mesh3d_build(p, &o, &m2, NULL);
  CHECK(rc == 0 && rc2 == 0 && m && m2, "%s without air: %s", name, mf_error_last()->msg);
  if (m && m2) {
    mf_mesh3d_data d, d2;
    mf_mesh3d_view(m, &d);
    mf_mesh3d_view(m2, &d2);
    printf("%s without air: %d nodes, %d elements, %d faces (main: %d, %d, %d); with the air's other options set: %s\n",
           name, d.n_nodes, d.n_elements, d.n_faces, nodes, elements, faces, same_mesh(&d, &d2) ? "the same" : "DIFFERENT");
    CHECK(d.n_nodes == nodes && d.n_elements == elements && d.n_faces == faces, "%s: counts differ from main's", name);
    CHECK(same_mesh(&d, &d2), "%s: air_grading / air_h_max changed the mesh without air", name);
    CHECK(mf_mesh3d_find_region(m, "air") < 0 && mf_mesh3d_find_group(m, "box") < 0, "%s: air without air", name);
  }
  mf_mesh3d_destroy(&m);
  mf_mesh3d_destroy(&m2);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- 4. refusals */

static void test_refusals(const char *src) {
  mf_pattern *p = read_pattern(src, "zhao2019-rod.xml");
  mf_mesh3d *m = NULL;
  mf_mesh3d_options o;
  if (p) {
    mf_mesh3d_options_default(&o);
    o.air = -1;
    CHECK(mf_mesh3d_build(p, &o, &m, NULL) == MF_ERR_USAGE && !m, "air -1 refused: %s", mf_error_last()->msg);
    o.air = NAN;
    CHECK(mf_mesh3d_build(p, &o, &m, NULL) == MF_ERR_USAGE && !m, "air NaN refused: %s", mf_error_last()->msg);
    o.air = 1;
    o.air_grading = -0.4;
    CHECK(mf_mesh3d_build(p, &o, &m, NULL) == MF_ERR_USAGE && !m, "grading -0.4 refused: %s", mf_error_last()->msg);
    o.air_grading = 0;
    o.air = 0.01;   /* a margin of 0.17 mm, below h = 0.42 mm */
    CHECK(mf_mesh3d_build(p, &o, &m, NULL) == MF_ERR_INPUT && !m, "a margin below h refused: %s", mf_error_last()->msg);
    o.air = 5;
    o.air_h_max = 1e-6;   /* below h: h_max = h, the air as fine as the rod (about 5e8 tetrahedra) */
    CHECK(mf_mesh3d_build(p, &o, &m, NULL) == MF_ERR_INPUT && !m, "a too fine air refused: %s", mf_error_last()->msg);
    mf_pattern_destroy(&p);
  }
  p = read_pattern(src, "miura-sheet.xml");
  if (p) {
    mf_mesh3d_options_default(&o);
    o.air = 1;
    CHECK(mf_mesh3d_build(p, &o, &m, NULL) == MF_ERR_USAGE && !m, "air for a sheet refused: %s", mf_error_last()->msg);
    mf_pattern_destroy(&p);
  }
}

int main(int argc, char **argv) {
  const char *src = argc > 1 ? argv[1] : ".";
  check_in_air(src, "zhao2019-rod.xml", 1.0, 0);
  check_in_air(src, "bottom-face.xml", 0.5, 1.0);
  test_no_air(src, "zhao2019-rod.xml", 10355, 5616, 2868);
  test_no_air(src, "accordion4.xml", 24927, 14593, 6614);
  test_refusals(src);
  return TEST_DONE();
}
