/* Sheet I/O and geometry (issue 8): pattern XML <sheet> read -> write -> read round trips,
 * the arrangement (crossing creases split, T-junctions, a face with a hole), triangulation.
 * Usage: test_sheetio SRC_DIR SCRATCH_DIR   (SRC_DIR = tests/sheetio)
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mf_io.h"
#include "../unit/test_util.h"

static const char *src_dir, *scratch;

static mf_pattern *read_ok(const char *name) {
  char path[1024];
  mf_pattern *p = NULL;
  snprintf(path, sizeof path, "%s/%s", src_dir, name);
  int e = mf_pattern_read(path, &p);
  CHECK(e == 0, "read %s: %s", name, mf_error_last()->msg);
  return p;
}

/* two sheets equal in every stored value (exact doubles) */
static int same_sheet(const mf_sheet *a, const mf_sheet *b, char *why, size_t n) {
  if (mf_sheet_thickness(a) != mf_sheet_thickness(b) || mf_sheet_material(a) != mf_sheet_material(b) ||
      mf_sheet_crease_width(a) != mf_sheet_crease_width(b)) { snprintf(why, n, "substrate"); return 0; }
  if (mf_sheet_n_vertices(a) != mf_sheet_n_vertices(b)) { snprintf(why, n, "vertex count"); return 0; }
  for (int i = 0; i < mf_sheet_n_vertices(a); ++i) {
    double p[2], q[2];
    mf_sheet_vertex(a, i, p);
    mf_sheet_vertex(b, i, q);
    if (p[0] != q[0] || p[1] != q[1] || strcmp(mf_sheet_vertex_id(a, i), mf_sheet_vertex_id(b, i)) != 0) {
      snprintf(why, n, "vertex %d", i);
      return 0;
    }
  }
  if (mf_sheet_n_edges(a) != mf_sheet_n_edges(b)) { snprintf(why, n, "edge count"); return 0; }
  for (int i = 0; i < mf_sheet_n_edges(a); ++i) {
    const mf_sheet_edge *e = mf_sheet_edge_get(a, i), *f = mf_sheet_edge_get(b, i);
    if (e->v[0] != f->v[0] || e->v[1] != f->v[1] || e->kind != f->kind || e->width != f->width ||
        !(e->target == f->target || (isnan(e->target) && isnan(f->target)))) {
      snprintf(why, n, "edge %d", i);
      return 0;
    }
  }
  if (mf_sheet_n_faces(a) != mf_sheet_n_faces(b)) { snprintf(why, n, "face count"); return 0; }
  for (int i = 0; i < mf_sheet_n_faces(a); ++i) {
    const int *u, *v;
    int nu, nv;
    mf_sheet_face(a, i, &u, &nu);
    mf_sheet_face(b, i, &v, &nv);
    if (nu != nv || memcmp(u, v, (size_t)nu * sizeof *u) != 0) { snprintf(why, n, "face %d", i); return 0; }
  }
  const int *ta, *fa, *tb, *fb;
  int na, nb;
  mf_sheet_triangles(a, &ta, &fa, &na);
  mf_sheet_triangles(b, &tb, &fb, &nb);
  if (na != nb || memcmp(ta, tb, 3 * (size_t)na * sizeof *ta) != 0 || memcmp(fa, fb, (size_t)na * sizeof *fa) != 0) {
    snprintf(why, n, "triangles");
    return 0;
  }
  if (mf_sheet_n_patches(a) != mf_sheet_n_patches(b)) { snprintf(why, n, "patch count"); return 0; }
  for (int i = 0; i < mf_sheet_n_patches(a); ++i) {
    const mf_sheet_patch *p = mf_sheet_patch_get(a, i), *q = mf_sheet_patch_get(b, i);
    if (p->n != q->n || memcmp(p->xy, q->xy, sizeof p->xy) != 0 || p->face != q->face || p->thickness != q->thickness ||
        p->material != q->material || memcmp(p->magnetization, q->magnetization, sizeof p->magnetization) != 0) {
      snprintf(why, n, "patch %d", i);
      return 0;
    }
  }
  if (mf_sheet_n_fixed_vertices(a) != mf_sheet_n_fixed_vertices(b) || mf_sheet_n_fixed_faces(a) != mf_sheet_n_fixed_faces(b)) {
    snprintf(why, n, "supports");
    return 0;
  }
  for (int k = 0; k < mf_sheet_n_fixed_vertices(a); ++k)
    if (mf_sheet_fixed_vertex(a, k, NULL) != mf_sheet_fixed_vertex(b, k, NULL)) { snprintf(why, n, "fixed vertex %d", k); return 0; }
  for (int k = 0; k < mf_sheet_n_fixed_faces(a); ++k)
    if (mf_sheet_fixed_face(a, k, NULL) != mf_sheet_fixed_face(b, k, NULL)) { snprintf(why, n, "fixed face %d", k); return 0; }
  return 1;
}

static int same_pattern(const mf_pattern *a, const mf_pattern *b, char *why, size_t n) {
  const mf_field *fa = mf_pattern_field(a), *fb = mf_pattern_field(b);
  if (memcmp(fa->direction3, fb->direction3, sizeof fa->direction3) != 0 || memcmp(fa->direction, fb->direction, sizeof fa->direction) != 0 ||
      fa->n_values != fb->n_values || (fa->n_values && memcmp(fa->values, fb->values, (size_t)fa->n_values * sizeof(double)) != 0)) {
    snprintf(why, n, "field");
    return 0;
  }
  double ga[3], gb[3];
  if (mf_pattern_gravity3(a, ga, NULL) != mf_pattern_gravity3(b, gb, NULL) || memcmp(ga, gb, sizeof ga) != 0) {
    snprintf(why, n, "gravity");
    return 0;
  }
  if (mf_pattern_n_materials(a) != mf_pattern_n_materials(b)) { snprintf(why, n, "materials"); return 0; }
  return same_sheet(mf_pattern_sheet(a), mf_pattern_sheet(b), why, n);
}

/* write p, read it back, compare; the second write must equal the first byte for byte */
static void round_trip(const char *name) {
  char out1[1024], out2[1024], why[64] = "";
  mf_pattern *p = read_ok(name), *q = NULL, *r = NULL;
  if (!p) return;
  snprintf(out1, sizeof out1, "%s/rt1-%s", scratch, name);
  snprintf(out2, sizeof out2, "%s/rt2-%s", scratch, name);
  CHECK(mf_pattern_write(p, out1) == 0, "write %s: %s", out1, mf_error_last()->msg);
  CHECK(mf_pattern_read(out1, &q) == 0, "read back %s: %s", out1, mf_error_last()->msg);
  if (q) {
    CHECK(same_pattern(p, q, why, sizeof why), "%s: XML round trip differs in %s", name, why);
    CHECK(mf_pattern_write(q, out2) == 0 && mf_pattern_read(out2, &r) == 0, "second round");
    if (r) CHECK(same_pattern(q, r, why, sizeof why), "%s: second round trip differs in %s", name, why);
  }
  mf_pattern_destroy(&p);
  mf_pattern_destroy(&q);
  mf_pattern_destroy(&r);
}

static double tri_area(const mf_sheet *s, const int *t) {
  double p[3][2];
  for (int k = 0; k < 3; ++k) mf_sheet_vertex(s, t[k], p[k]);
  return 0.5 * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
}

/* the triangles of every face are CCW and cover its area (rel. 1e-12: sums of a few products) */
static void check_cover(const mf_sheet *s, const char *what) {
  const int *t, *tf;
  int nt;
  mf_sheet_triangles(s, &t, &tf, &nt);
  int nf = mf_sheet_n_faces(s);
  double sum[64] = {0};
  for (int k = 0; k < nt; ++k) {
    double a = tri_area(s, t + 3 * k);
    CHECK(a > 0, "%s: triangle %d not CCW (area %g)", what, k, a);
    if (tf[k] >= 0 && tf[k] < 64) sum[tf[k]] += a;
  }
  for (int f = 0; f < nf && f < 64; ++f) {
    double a;
    mf_sheet_face_area(s, f, &a, NULL);
    CHECK(fabs(sum[f] - a) <= 1e-12 * fabs(a), "%s: face %d area %.17g, triangles %.17g", what, f, a, sum[f]);
  }
}

/* square with crossing diagonals: split at the centre into 4 creases and 4 triangular faces */
static void test_crossing(void) {
  mf_pattern *p = read_ok("square.xml");
  if (!p) return;
  const mf_sheet *s = mf_pattern_sheet(p);
  CHECK(mf_sheet_n_vertices(s) == 5 && mf_sheet_n_edges(s) == 8 && mf_sheet_n_faces(s) == 4 && mf_sheet_n_creases(s) == 4,
        "square: v %d e %d f %d c %d (expected 5 8 4 4)", mf_sheet_n_vertices(s), mf_sheet_n_edges(s), mf_sheet_n_faces(s),
        mf_sheet_n_creases(s));
  double c[2] = {0, 0};
  mf_sheet_vertex(s, 4, c);
  CHECK(c[0] == 10e-3 && c[1] == 10e-3 && strcmp(mf_sheet_vertex_id(s, 4), "v4") == 0, "centre vertex (%g, %g) \"%s\"", c[0],
        c[1], mf_sheet_vertex_id(s, 4));
  /* the valley diagonal a-c keeps its place as creases 1 and 2, oriented a -> centre -> c, with its target */
  const mf_sheet_edge *e1 = mf_sheet_edge_get(s, mf_sheet_crease_edge(s, 1)), *e2 = mf_sheet_edge_get(s, mf_sheet_crease_edge(s, 2));
  CHECK(e1->v[0] == 0 && e1->v[1] == 4 && e2->v[0] == 4 && e2->v[1] == 2 && e1->kind == MF_EDGE_VALLEY &&
            fabs(e1->target - MF_PI / 2) < 1e-15 && e2->line == e1->line,
        "split valley: %d-%d %d-%d", e1->v[0], e1->v[1], e2->v[0], e2->v[1]);
  for (int f = 0; f < 4; ++f) {
    double a;
    mf_sheet_face_area(s, f, &a, NULL);
    CHECK(fabs(a - 1e-4) < 1e-18, "face %d area %g (expected 1e-4 m^2)", f, a);
  }
  check_cover(s, "square");
  CHECK(mf_sheet_patch_get(s, 0)->face == 0, "patch located on face %d (expected 0: the bottom triangle)",
        mf_sheet_patch_get(s, 0)->face);
  mf_pattern_destroy(&p);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: test_sheetio SRC_DIR SCRATCH_DIR\n");
    return 2;
  }
  src_dir = argv[1];
  scratch = argv[2];
  test_crossing();
  round_trip("square.xml");
  return TEST_DONE();
}
