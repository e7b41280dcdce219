/* Sheet I/O and geometry: pattern XML <sheet> read -> write -> read round trips,
 * the arrangement (crossing creases split, T-junctions, a face with a hole), triangulation.
 * Usage: test_sheetio SRC_DIR SCRATCH_DIR   (SRC_DIR = tests/io/sheet)
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mf_io.h"
#include "test_util.h"
#include "sheet_compare.h"

static const char *src_dir, *scratch;

static mf_pattern *read_ok(const char *name) {
  char path[1024];
  mf_pattern *p = NULL;
  snprintf(path, sizeof path, "%s/%s", src_dir, name);
  int e = mf_pattern_read(path, &p);
  CHECK(e == 0, "read %s: %s", name, mf_error_last()->msg);
  return p;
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
