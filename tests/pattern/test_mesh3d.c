/* 3D meshes of strips (pattern/mesh3d.c, mf_mesh3d.h), checked by the test's own geometry:
 *  1. the Zhao 2019 rod (one box): the tetrahedra fill it (volumes sum to L h w, every one
 *     positively oriented), the midside nodes sit at their edges' midpoints in gmsh's order,
 *     the groups' areas are the box's faces, the element size follows the rule;
 *  2. the four-segment accordion (a substrate and four bonded patches): each region's volume is
 *     its box's, each interface's area is its patch's footprint, and the mesh conforms: every
 *     element face is either shared by exactly two elements or on the outside, and the outside
 *     faces are exactly the "surface" group;
 *  3. a sheet is meshed by the sheet mesher (in wedges); bad options are refused.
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

static double group_area(const mf_mesh3d_data *d, int g) {
  double A = 0.0;
  for (int f = 0; f < d->n_faces; ++f) {
    if (d->face_group[f] != g) continue;
    const int *q = d->face_node + (size_t)f * (size_t)d->nodes_per_face;
    A += tri_area(d->xyz + 3 * q[0], d->xyz + 3 * q[1], d->xyz + 3 * q[2]);
  }
  return A;
}

static double region_volume(const mf_mesh3d_data *d, int r, double *vmin) {
  double V = 0.0;
  for (int e = 0; e < d->n_elements; ++e) {
    const int *q = d->elem_node + (size_t)e * (size_t)d->nodes_per_element;
    double v = tet_volume(d->xyz + 3 * q[0], d->xyz + 3 * q[1], d->xyz + 3 * q[2], d->xyz + 3 * q[3]);
    if (vmin) *vmin = fmin(*vmin, v);
    if (r < 0 || d->elem_region[e] == r) V += v;
  }
  return V;
}

static mf_pattern *read_pattern(const char *src, const char *name) {
  char path[4096];
  mf_pattern *p = NULL;
  snprintf(path, sizeof path, "%s/patterns/%s", src, name);
  CHECK(mf_pattern_read_any(path, &p) == 0, "read %s: %s", path, mf_error_last()->msg);
  return p;
}

/* ---------------------------------------------------------------- 1. one box */

static void test_rod(const char *src) {
  mf_pattern *p = read_pattern(src, "zhao2019-rod.xml");
  mf_mesh3d *m = NULL;
  mf_mesh3d_info info;
  if (!p) return;
  const mf_strip *st = mf_pattern_strip(p);
  double L = st->length, h = st->thickness, w = st->width;
  int rc = mf_mesh3d_build(p, NULL, &m, &info);
  CHECK(rc == 0 && m, "rod mesh: %s", mf_error_last()->msg);
  if (!m) goto done;
  mf_mesh3d_data d;
  mf_mesh3d_view(m, &d);
  double vmin = INFINITY, V = region_volume(&d, -1, &vmin);
  printf("rod %g x %g x %g mm: %d nodes, %d TET10, %d faces, h %.4g mm (%.2f s); volume error %.2e, smallest tet %.3g "
         "mm^3\n", L * 1e3, h * 1e3, w * 1e3, d.n_nodes, d.n_elements, d.n_faces, info.h * 1e3, info.seconds,
         V / (L * h * w) - 1.0, vmin * 1e9);
  CHECK(d.type == MF_ELEM3_TET10 && d.nodes_per_element == 10, "element type %d", d.type);
  CHECK(fabs(V / (L * h * w) - 1.0) < 1e-10 && vmin > 0, "volume %.12g of %.12g, smallest %g", V, L * h * w, vmin);
  CHECK(fabs(info.h - h / 2) < 1e-15, "the size rule: h = thickness / 2 = %g, got %g", h / 2, info.h);
  /* midside nodes in gmsh's order: 4 (0,1), 5 (1,2), 6 (2,0), 7 (3,0), 8 (3,2), 9 (3,1) */
  static const int ed[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};
  double mid_err = 0.0, lsum = 0.0;
  for (int e = 0; e < d.n_elements; ++e) {
    const int *q = d.elem_node + 10 * (size_t)e;
    for (int k = 0; k < 6; ++k) {
      const double *a = d.xyz + 3 * q[ed[k][0]], *b = d.xyz + 3 * q[ed[k][1]], *c = d.xyz + 3 * q[4 + k];
      double l2 = 0.0;
      for (int c3 = 0; c3 < 3; ++c3) {
        mid_err = fmax(mid_err, fabs(c[c3] - 0.5 * (a[c3] + b[c3])));
        l2 += (b[c3] - a[c3]) * (b[c3] - a[c3]);
      }
      lsum += sqrt(l2);
    }
  }
  double lmean = lsum / (6.0 * d.n_elements);
  printf("  midside nodes off their edges' midpoints by at most %.2e mm; mean edge %.4g mm (h %.4g mm)\n", mid_err * 1e3,
         lmean * 1e3, info.h * 1e3);
  CHECK(mid_err < 1e-9 * L, "midside nodes off by %g m", mid_err);
  CHECK(lmean > 0.5 * info.h && lmean < 1.5 * info.h, "mean edge %g vs h %g", lmean, info.h);
  int gc = mf_mesh3d_find_group(m, "clamp"), ge = mf_mesh3d_find_group(m, "end"), gs = mf_mesh3d_find_group(m, "surface");
  CHECK(gc >= 0 && ge >= 0 && gs >= 0, "groups clamp %d, end %d, surface %d", gc, ge, gs);
  if (gc >= 0 && ge >= 0 && gs >= 0) {
    double Ac = group_area(&d, gc), Ae = group_area(&d, ge), As = group_area(&d, gs), Ab = 2 * (L * h + L * w + h * w);
    printf("  areas: clamp %.6g, end %.6g (h w %.6g), surface %.6g (box %.6g) mm^2\n", Ac * 1e6, Ae * 1e6, h * w * 1e6,
           As * 1e6, Ab * 1e6);
    CHECK(fabs(Ac / (h * w) - 1) < 1e-10 && fabs(Ae / (h * w) - 1) < 1e-10 && fabs(As / Ab - 1) < 1e-10,
          "areas clamp %g, end %g, surface %g", Ac, Ae, As);
  }
done:
  mf_mesh3d_destroy(&m);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- 2. bonded patches */

typedef struct { int v[3]; int n; int g; } face_key;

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

/* the element faces once each with their multiplicity, and the "surface" triangles matched */
static void check_conforming(const mf_mesh3d_data *d, int g_surface) {
  static const int fv[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  size_t nk = 4 * (size_t)d->n_elements;
  face_key *k = malloc(nk * sizeof *k);
  if (!k) return;
  for (int e = 0; e < d->n_elements; ++e)
    for (int f = 0; f < 4; ++f) {
      face_key *q = k + 4 * (size_t)e + f;
      for (int c = 0; c < 3; ++c) q->v[c] = d->elem_node[10 * (size_t)e + fv[f][c]];
      sort3(q->v);
    }
  qsort(k, nk, sizeof *k, cmp_face);
  int once = 0, twice = 0, more = 0, unmatched = 0, surface = 0;
  for (size_t i = 0; i < nk;) {
    size_t j = i;
    while (j < nk && cmp_face(k + i, k + j) == 0) ++j;
    if (j - i == 1) {   /* on the outside: must be a "surface" triangle */
      once++;
      int found = 0;
      for (int f = 0; f < d->n_faces && !found; ++f) {
        if (d->face_group[f] != g_surface) continue;
        face_key t;
        for (int c = 0; c < 3; ++c) t.v[c] = d->face_node[6 * (size_t)f + c];
        sort3(t.v);
        found = cmp_face(&t, k + i) == 0;
      }
      unmatched += !found;
    } else if (j - i == 2) twice++;
    else more++;
    i = j;
  }
  for (int f = 0; f < d->n_faces; ++f) surface += d->face_group[f] == g_surface;
  printf("  element faces: %d outside, %d shared by two, %d by more; outside faces not in \"surface\": %d; \"surface\" "
         "triangles %d\n", once, twice, more, unmatched, surface);
  CHECK(more == 0 && unmatched == 0 && once == surface, "not conforming: %d faces shared by more than two, %d outside "
        "faces unmatched, %d outside vs %d surface triangles", more, unmatched, once, surface);
  free(k);
}

static void test_accordion(const char *src) {
  mf_pattern *p = read_pattern(src, "accordion4.xml");
  mf_mesh3d *m = NULL;
  mf_mesh3d_info info;
  if (!p) return;
  const mf_strip *st = mf_pattern_strip(p);
  double L = st->length, h = st->thickness, w = st->width;
  mf_mesh3d_options o;
  mf_mesh3d_options_default(&o);
  o.h = 2.0 * h;   /* coarse: the checks are exact at any size */
  int rc = mf_mesh3d_build(p, &o, &m, &info);
  CHECK(rc == 0 && m, "accordion mesh: %s", mf_error_last()->msg);
  if (!m) goto done;
  mf_mesh3d_data d;
  mf_mesh3d_view(m, &d);
  printf("accordion4: %d nodes, %d TET10, %d faces, %d volumes, h %.4g mm (%.2f s)\n", d.n_nodes, d.n_elements, d.n_faces,
         info.volumes, info.h * 1e3, info.seconds);
  double worst = 0.0;
  int r0 = mf_mesh3d_find_region(m, "substrate");
  CHECK(r0 >= 0 && d.n_regions == 1 + mf_pattern_n_patches(p), "regions: %d (substrate %d)", d.n_regions, r0);
  if (r0 >= 0) worst = fmax(worst, fabs(region_volume(&d, r0, NULL) / (L * h * w) - 1));
  for (int i = 0; i < mf_pattern_n_patches(p); ++i) {
    const mf_patch *q = mf_pattern_patch(p, i);
    char name[32];
    snprintf(name, sizeof name, "mae:%d", i + 1);
    int r = mf_mesh3d_find_region(m, name);
    snprintf(name, sizeof name, "interface:%d", i + 1);
    int g = mf_mesh3d_find_group(m, name);
    CHECK(r >= 0 && g >= 0, "patch %d: region %d, interface group %d", i + 1, r, g);
    if (r < 0 || g < 0) continue;
    double V = region_volume(&d, r, NULL), A = group_area(&d, g);
    worst = fmax(worst, fmax(fabs(V / (q->length * q->thickness * w) - 1), fabs(A / (q->length * w) - 1)));
  }
  printf("  region volumes and interface areas against the boxes: largest relative error %.2e\n", worst);
  CHECK(worst < 1e-10, "volumes / interface areas off by %g", worst);
  check_conforming(&d, mf_mesh3d_find_group(m, "surface"));
done:
  mf_mesh3d_destroy(&m);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- 3. refusals */

static void test_refusals(const char *src) {
  mf_pattern *p = read_pattern(src, "miura-sheet.xml");
  mf_mesh3d *m = NULL;
  if (p) {
    int rc = mf_mesh3d_build(p, NULL, &m, NULL);   /* a sheet goes to mf_mesh3d_build_sheet (test_mesh3d_sheet.c) */
    mf_mesh3d_data d;
    if (m) mf_mesh3d_view(m, &d);
    CHECK(rc == 0 && m && d.type == MF_ELEM3_WEDGE18, "a sheet: rc %d: %s", rc, mf_error_last()->msg);
    mf_mesh3d_destroy(&m);
    mf_pattern_destroy(&p);
  }
  p = read_pattern(src, "zhao2019-rod.xml");
  if (p) {
    mf_mesh3d_options o;
    mf_mesh3d_options_default(&o);
    o.order = 3;
    CHECK(mf_mesh3d_build(p, &o, &m, NULL) == MF_ERR_USAGE && !m, "order 3 refused: %s", mf_error_last()->msg);
    o.order = 2;
    o.h = 1e-6;   /* 1 um elements in a 17 mm rod */
    CHECK(mf_mesh3d_build(p, &o, &m, NULL) == MF_ERR_INPUT && !m, "a too fine mesh refused: %s", mf_error_last()->msg);
    mf_pattern_destroy(&p);
  }
}

int main(int argc, char **argv) {
  const char *src = argc > 1 ? argv[1] : ".";
  test_rod(src);
  test_accordion(src);
  test_refusals(src);
  return TEST_DONE();
}
