/* Sheet formats and geometry: FOLD and SVG round trips, FOLD frames, the
 * arrangement cases (T-junction, hole, snapping, overlap, slit), flat-foldability lints on
 * the shipped Miura crease pattern and on vertices that do not fold flat, the bad FOLD and
 * SVG corpora with exact messages.
 * Usage: test_formats SRC_DIR SCRATCH_DIR PATTERNS_DIR
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_read.h"
#include "mf_io.h"
#include "mf_sheet_io.h"
#include "test_util.h"
#include "sheet_compare.h"

static const char *src_dir, *scratch, *patterns;

static mf_pattern *read_path(const char *path) {
  mf_pattern *p = NULL;
  int e = mf_pattern_read_any(path, &p);
  CHECK(e == 0, "read %s: %s", path, mf_error_last()->msg);
  return p;
}

static mf_pattern *read_src(const char *name) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", src_dir, name);
  return read_path(path);
}

static mf_pattern *read_xml_text(const char *xml) {
  mf_pattern *p = NULL;
  int e = mf_pattern_read_memory(xml, strlen(xml), "case.xml", &p);
  CHECK(e == 0, "case.xml: %s", mf_error_last()->msg);
  return p;
}

/* ---- FOLD ---- */

static void fold_round_trip(mf_pattern *p, const char *tag) {
  char path[1024], why[64] = "";
  mf_pattern *q = NULL;
  snprintf(path, sizeof path, "%s/rt-%s.fold", scratch, tag);
  CHECK(mf_fold_write(p, path) == 0, "%s: write FOLD: %s", tag, mf_error_last()->msg);
  CHECK(mf_fold_read(path, &q) == 0, "%s: read FOLD back: %s", tag, mf_error_last()->msg);
  if (q) CHECK(same_pattern(p, q, why, sizeof why), "%s: FOLD round trip differs in %s", tag, why);
  /* XML -> FOLD -> XML -> compare */
  char xml[1024];
  mf_pattern *r = NULL;
  snprintf(xml, sizeof xml, "%s/rt-%s.xml", scratch, tag);
  if (q) {
    CHECK(mf_pattern_write(q, xml) == 0 && mf_pattern_read(xml, &r) == 0, "%s: FOLD -> XML: %s", tag, mf_error_last()->msg);
    if (r) CHECK(same_pattern(p, r, why, sizeof why), "%s: XML -> FOLD -> XML differs in %s", tag, why);
  }
  mf_pattern_destroy(&q);
  mf_pattern_destroy(&r);
}

/* frames: two folded states; the file parses, has the frames, and reads back as the pattern */
static void test_frames(void) {
  mf_pattern *p = read_src("square.xml"), *q = NULL;
  if (!p) return;
  const mf_sheet *s = mf_pattern_sheet(p);
  int nv = mf_sheet_n_vertices(s), nc = mf_sheet_n_creases(s);
  double B[2] = {0.0, 0.01}, xyz[2 * 3 * 5], fold[2 * 4];
  for (int t = 0; t < 2; ++t) {
    for (int i = 0; i < nv; ++i) {
      double xy[2];
      mf_sheet_vertex(s, i, xy);
      xyz[t * 3 * nv + 3 * i] = xy[0];
      xyz[t * 3 * nv + 3 * i + 1] = xy[1];
      xyz[t * 3 * nv + 3 * i + 2] = t * 1e-3 * i;
    }
    for (int k = 0; k < nc; ++k) fold[t * nc + k] = t * 0.1 * (k + 1);
  }
  char path[1024];
  snprintf(path, sizeof path, "%s/frames.fold", scratch);
  CHECK(mf_fold_write_frames(path, p, 2, B, xyz, fold) == 0, "write frames: %s", mf_error_last()->msg);
  size_t len = 0;
  FILE *f = fopen(path, "rb");
  char *buf = NULL;
  if (f) {
    buf = malloc(1 << 20);
    len = fread(buf, 1, 1 << 20, f);
    fclose(f);
  }
  mf_jdoc d;
  if (buf && mf_jdoc_parse(buf, len, path, &d) == 0) {
    int fr = mf_jdoc_member(&d, 0, "file_frames", NULL);
    CHECK(fr >= 0 && d.v[fr].type == MF_JARR && d.v[fr].n == 2, "file_frames: 2 frames");
    if (fr >= 0 && d.v[fr].n == 2) {
      int f1 = d.v[d.v[fr].first].next;
      int title = mf_jdoc_member(&d, f1, "frame_title", NULL), vc = mf_jdoc_member(&d, f1, "vertices_coords", NULL);
      int fa = mf_jdoc_member(&d, f1, "edges_foldAngle", NULL);
      CHECK(title >= 0 && strcmp(mf_jdoc_str(&d, title), "B = 10 mT") == 0, "frame title \"%s\"", title >= 0 ? mf_jdoc_str(&d, title) : "");
      CHECK(vc >= 0 && d.v[vc].n == nv && d.v[d.v[vc].first].n == 3, "frame vertices_coords: %d 3D points", nv);
      /* the last vertex's z = 1e-3 * 4 m = 4 mm; crease 1 (edge 4) folded 0.1 rad = 5.7296 deg */
      int last = d.v[vc].first;
      while (d.v[last].next >= 0) last = d.v[last].next;
      int z = d.v[d.v[d.v[last].first].next].next;
      CHECK(fabs(d.v[z].num - 4.0) < 1e-9, "frame z of vertex 4: %g mm (expected 4)", d.v[z].num);
      int e = d.v[fa].first;
      for (int k = 0; k < 4; ++k) e = d.v[e].next;
      CHECK(fabs(d.v[e].num - 0.1 * 180 / MF_PI) < 1e-8, "frame fold angle of crease 1: %g deg", d.v[e].num);
    }
    mf_jdoc_free(&d);
  } else {
    CHECK(0, "frames file does not parse: %s", mf_error_last()->msg);
  }
  free(buf);
  char why[64] = "";
  CHECK(mf_fold_read(path, &q) == 0, "read frames file: %s", mf_error_last()->msg);
  if (q) CHECK(same_pattern(p, q, why, sizeof why), "frames file key frame differs in %s", why);
  mf_pattern_destroy(&q);
  mf_pattern_destroy(&p);
}

/* a FOLD file from another tool: no magfold keys, defaults, foldAngle as targets */
static void test_foreign_fold(void) {
  const char *txt = "{\"file_spec\": 1.1, \"frame_unit\": \"cm\",\n"
                    " \"vertices_coords\": [[0,0],[2,0],[2,2],[0,2]],\n"
                    " \"edges_vertices\": [[0,1],[1,2],[2,3],[3,0],[0,2]],\n"
                    " \"edges_assignment\": [\"B\",\"B\",\"B\",\"B\",\"V\"],\n"
                    " \"edges_foldAngle\": [0,0,0,0,90], \"faces_vertices\": [[0,1,2],[0,2,3]]}\n";
  mf_pattern *p = NULL;
  int e = mf_fold_read_memory(txt, strlen(txt), "foreign.fold", &p);
  CHECK(e == 0, "foreign FOLD: %s", mf_error_last()->msg);
  if (!p) return;
  const mf_sheet *s = mf_pattern_sheet(p);
  double xy[2];
  mf_sheet_vertex(s, 2, xy);
  CHECK(xy[0] == 0.02 && xy[1] == 0.02, "cm: vertex 2 at (%g, %g) m", xy[0], xy[1]);
  CHECK(mf_sheet_n_faces(s) == 2 && mf_sheet_n_creases(s) == 1 && fabs(mf_sheet_edge_get(s, 4)->target - MF_PI / 2) < 1e-15,
        "faces %d, target %g", mf_sheet_n_faces(s), mf_sheet_edge_get(s, 4)->target);
  const mf_material *m = mf_pattern_material(p, mf_sheet_material(s));
  CHECK(m && strcmp(m->id, "pdms") == 0 && mf_sheet_thickness(s) == 1e-3 && mf_sheet_crease_width(s) == 1e-3,
        "import defaults");
  CHECK(mf_pattern_field(p)->direction3[2] == 1.0, "default field along +z");
  mf_pattern_destroy(&p);
}

/* ---- SVG ---- */

static void test_miura(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/miura-cp.svg", patterns);
  mf_pattern *p = read_path(path), *q = NULL;
  if (!p) return;
  const mf_sheet *s = mf_pattern_sheet(p);
  int count[6] = {0};
  for (int e = 0; e < mf_sheet_n_edges(s); ++e) count[mf_sheet_edge_get(s, e)->kind]++;
  CHECK(mf_sheet_n_vertices(s) == 25 && mf_sheet_n_edges(s) == 40 && mf_sheet_n_faces(s) == 16,
        "Miura: %d vertices, %d edges, %d faces (expected 25, 40, 16)", mf_sheet_n_vertices(s), mf_sheet_n_edges(s),
        mf_sheet_n_faces(s));
  CHECK(count[MF_EDGE_BOUNDARY] == 16 && count[MF_EDGE_MOUNTAIN] + count[MF_EDGE_VALLEY] == 24, "Miura: B %d, M %d, V %d",
        count[MF_EDGE_BOUNDARY], count[MF_EDGE_MOUNTAIN], count[MF_EDGE_VALLEY]);
  /* 88 x 80 mm: the 4 x 4 parallelogram cells 20 x 20 (offset 8) cover 80 x 80 = 6400 mm^2 */
  double area = 0;
  for (int f = 0; f < mf_sheet_n_faces(s); ++f) {
    double a;
    mf_sheet_face_area(s, f, &a, NULL);
    area += a;
    CHECK(fabs(a - 400e-6) < 1e-15, "Miura face %d: %g m^2 (expected 4e-4)", f, a);
  }
  CHECK(fabs(area - 6400e-6) < 1e-14, "Miura area %g", area);
  int interior = 0;
  for (int v = 0; v < mf_sheet_n_vertices(s); ++v) {
    mf_sheet_flat_lint l;
    CHECK(mf_sheet_vertex_lint(s, v, &l) == 0, "lint");
    if (!l.interior) continue;
    ++interior;
    /* exact coordinates (multiples of 4 mm): the alternating sums are pi to rounding, 1e-12 rad */
    CHECK(l.n_folding == 4 && l.kawasaki < 1e-12 && abs(l.n_m - l.n_v) == 2,
          "Miura vertex %d: degree %d, Kawasaki %.3g rad, M %d V %d", v, l.n_folding, l.kawasaki, l.n_m, l.n_v);
  }
  CHECK(interior == 9, "Miura: %d interior vertices (expected 9)", interior);
  /* SVG round trip: same topology, coordinates to 1e-15 m (decimal printing of mm) */
  snprintf(path, sizeof path, "%s/miura-rt.svg", scratch);
  CHECK(mf_svg_write(p, path) == 0, "write SVG: %s", mf_error_last()->msg);
  q = read_path(path);
  if (q) {
    const mf_sheet *t = mf_pattern_sheet(q);
    int ok = mf_sheet_n_vertices(t) == mf_sheet_n_vertices(s) && mf_sheet_n_edges(t) == mf_sheet_n_edges(s) &&
             mf_sheet_n_faces(t) == mf_sheet_n_faces(s);
    for (int i = 0; ok && i < mf_sheet_n_vertices(s); ++i) {
      double a[2], b[2];
      mf_sheet_vertex(s, i, a);
      mf_sheet_vertex(t, i, b);
      ok = fabs(a[0] - b[0]) < 1e-15 && fabs(a[1] - b[1]) < 1e-15;
    }
    for (int e = 0; ok && e < mf_sheet_n_edges(s); ++e) {
      const mf_sheet_edge *a = mf_sheet_edge_get(s, e), *b = mf_sheet_edge_get(t, e);
      ok = a->v[0] == b->v[0] && a->v[1] == b->v[1] && a->kind == b->kind;
    }
    CHECK(ok, "SVG round trip of the Miura differs");
  }
  fold_round_trip(p, "miura");
  mf_pattern_destroy(&q);
  mf_pattern_destroy(&p);
}

/* transforms, groups, style, opacity, path commands */
static void test_svg_features(void) {
  const char *svg =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"20mm\" height=\"20mm\" viewBox=\"0 0 10 10\">\n"
      " <g transform=\"translate(10 0) scale(-1 1)\" style=\"stroke: #000\">\n"
      "  <path d=\"M0 0 h10 v10 H0 z\"/>\n"
      " </g>\n"
      " <g transform=\"rotate(90 5 5)\">\n"
      "  <line x1=\"0\" y1=\"5\" x2=\"10\" y2=\"5\" stroke=\"rgb(0,0,255)\" stroke-opacity=\"0.5\"/>\n"
      " </g>\n"
      " <polyline points=\"0,0 10,10\" style=\"stroke:red;stroke-opacity:0.25\" fill=\"none\"/>\n"
      " <text x=\"1\" y=\"1\">label</text>\n"
      " <rect x=\"2\" y=\"2\" width=\"1\" height=\"1\" fill=\"#888\" stroke=\"none\"/>\n"
      "</svg>\n";
  mf_pattern *p = NULL;
  int e = mf_svg_read_memory(svg, strlen(svg), "f.svg", &p);
  CHECK(e == 0, "svg features: %s", mf_error_last()->msg);
  if (!p) return;
  const mf_sheet *s = mf_pattern_sheet(p);
  /* 1 user unit = 2 mm: a 20 mm square; the rotated valley runs vertically x = 10 mm; the
     diagonal mountain crosses it at the centre: 4 boundary + 2 + 2 pieces, 4 faces */
  /* the valley's ends split the top and bottom boundary edges: 6 boundary pieces */
  CHECK(mf_sheet_n_edges(s) == 10 && mf_sheet_n_faces(s) == 4, "svg features: %d edges, %d faces (expected 10, 4)",
        mf_sheet_n_edges(s), mf_sheet_n_faces(s));
  int nv = 0, nm = 0;
  for (int k = 0; k < mf_sheet_n_edges(s); ++k) {
    const mf_sheet_edge *g = mf_sheet_edge_get(s, k);
    double a[2], b[2];
    mf_sheet_vertex(s, g->v[0], a);
    mf_sheet_vertex(s, g->v[1], b);
    if (g->kind == MF_EDGE_VALLEY) {
      ++nv;
      CHECK(fabs(a[0] - 0.01) < 1e-15 && fabs(b[0] - 0.01) < 1e-15 && fabs(g->target - MF_PI / 2) < 1e-15,
            "valley at x = %g, %g m, target %g", a[0], b[0], g->target);
    }
    if (g->kind == MF_EDGE_MOUNTAIN) {
      ++nm;
      CHECK(fabs(g->target + MF_PI / 4) < 1e-15, "mountain target %g (expected -pi/4)", g->target);
    }
  }
  CHECK(nv == 2 && nm == 2, "valley pieces %d, mountain pieces %d", nv, nm);
  /* the diagonal cuts each half (200 mm^2) into a quarter and three quarters: 50 and 150 mm^2 */
  int small = 0, big = 0;
  for (int f = 0; f < mf_sheet_n_faces(s); ++f) {
    double a;
    mf_sheet_face_area(s, f, &a, NULL);
    small += fabs(a - 50e-6) < 1e-18;
    big += fabs(a - 150e-6) < 1e-18;
  }
  CHECK(small == 2 && big == 2, "svg features: face areas (%d of 50 mm^2, %d of 150 mm^2; expected 2 and 2)", small, big);
  mf_pattern_destroy(&p);
}

/* ---- arrangement cases ---- */

#define HEAD "<pattern version=\"1\" units=\"mm\"><material id=\"s\" model=\"neo-hookean\" E=\"1e6\"/>" \
             "<sheet thickness=\"1\" material=\"s\" crease-width=\"1\">"
#define SQUARE "<vertex id=\"a\" x=\"0\" y=\"0\"/><vertex id=\"b\" x=\"20\" y=\"0\"/><vertex id=\"c\" x=\"20\" y=\"20\"/>" \
               "<vertex id=\"d\" x=\"0\" y=\"20\"/><crease from=\"a\" to=\"b\" assignment=\"B\"/>" \
               "<crease from=\"b\" to=\"c\" assignment=\"B\"/><crease from=\"c\" to=\"d\" assignment=\"B\"/>" \
               "<crease from=\"d\" to=\"a\" assignment=\"B\"/>"
#define TAIL "</sheet></pattern>"

static void cover(const mf_sheet *s, const char *what) {
  const int *t, *tf;
  int nt, nf = mf_sheet_n_faces(s);
  mf_sheet_triangles(s, &t, &tf, &nt);
  double sum[16] = {0};
  for (int k = 0; k < nt; ++k) {
    double p[3][2];
    for (int j = 0; j < 3; ++j) mf_sheet_vertex(s, t[3 * k + j], p[j]);
    double a = 0.5 * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
    CHECK(a > 0, "%s: triangle %d not CCW", what, k);
    if (tf[k] >= 0 && tf[k] < 16) sum[tf[k]] += a;
  }
  for (int f = 0; f < nf && f < 16; ++f) {
    double a;
    mf_sheet_face_area(s, f, &a, NULL);
    CHECK(fabs(sum[f] - a) <= 1e-12 * a, "%s: face %d area %g vs triangles %g", what, f, a, sum[f]);
  }
}

static void test_arrangements(void) {
  /* T-junction: a valley from the middle of the bottom edge to the middle of the top edge */
  mf_pattern *p = read_xml_text(HEAD SQUARE "<vertex id=\"m\" x=\"10\" y=\"0\"/><vertex id=\"n\" x=\"10\" y=\"20\"/>"
                                            "<crease from=\"m\" to=\"n\" assignment=\"V\"/>" TAIL);
  if (p) {
    const mf_sheet *s = mf_pattern_sheet(p);
    CHECK(mf_sheet_n_edges(s) == 7 && mf_sheet_n_faces(s) == 2 && mf_sheet_n_vertices(s) == 6,
          "T-junction: %d edges, %d faces (expected 7, 2)", mf_sheet_n_edges(s), mf_sheet_n_faces(s));
    int l, r;
    mf_sheet_edge_faces(s, 6, &l, &r);
    CHECK(l >= 0 && r >= 0 && l != r, "T-junction: the crease between faces %d and %d", l, r);
    cover(s, "T-junction");
    mf_pattern_destroy(&p);
  }
  /* a face with a hole: a boundary square inside the sheet */
  p = read_xml_text(HEAD SQUARE "<vertex id=\"e\" x=\"5\" y=\"5\"/><vertex id=\"f\" x=\"15\" y=\"5\"/>"
                                "<vertex id=\"g\" x=\"15\" y=\"15\"/><vertex id=\"h\" x=\"5\" y=\"15\"/>"
                                "<crease from=\"e\" to=\"f\" assignment=\"B\"/><crease from=\"f\" to=\"g\" assignment=\"B\"/>"
                                "<crease from=\"g\" to=\"h\" assignment=\"B\"/><crease from=\"h\" to=\"e\" assignment=\"B\"/>"
                                "<patch points=\"1 1 4 1 4 4\" thickness=\"1\" material=\"s\" magnetization=\"0 0 1\"/>" TAIL);
  if (p) {
    const mf_sheet *s = mf_pattern_sheet(p);
    double a;
    mf_sheet_face_area(s, 0, &a, NULL);
    CHECK(mf_sheet_n_faces(s) == 1 && fabs(a - 300e-6) < 1e-18, "hole: %d faces, area %g (expected 1, 3e-4)",
          mf_sheet_n_faces(s), a);
    CHECK(mf_sheet_locate_point(s, 10e-3, 10e-3) == -1 && mf_sheet_locate_point(s, 2e-3, 10e-3) == 0,
          "hole: the hole is on no face");
    cover(s, "hole");
    mf_pattern_destroy(&p);
  }
  /* snapping: a crease ending 1e-12 mm above the bottom edge lands on it */
  p = read_xml_text(HEAD SQUARE "<vertex id=\"m\" x=\"10\" y=\"1e-12\"/><vertex id=\"n\" x=\"10\" y=\"20\"/>"
                                "<crease from=\"m\" to=\"n\" assignment=\"M\"/>" TAIL);
  if (p) {
    const mf_sheet *s = mf_pattern_sheet(p);
    CHECK(mf_sheet_n_faces(s) == 2 && mf_sheet_n_edges(s) == 7, "snap: %d faces, %d edges (expected 2, 7)",
          mf_sheet_n_faces(s), mf_sheet_n_edges(s));
    cover(s, "snap");
    mf_pattern_destroy(&p);
  }
  /* overlapping valleys on y = 10 (0..15 and 5..20) merge into three pieces */
  p = read_xml_text(HEAD SQUARE "<vertex id=\"p\" x=\"0\" y=\"10\"/><vertex id=\"q\" x=\"15\" y=\"10\"/>"
                                "<vertex id=\"r\" x=\"5\" y=\"10\"/><vertex id=\"t\" x=\"20\" y=\"10\"/>"
                                "<crease from=\"p\" to=\"q\" assignment=\"V\"/><crease from=\"r\" to=\"t\" assignment=\"V\"/>" TAIL);
  if (p) {
    const mf_sheet *s = mf_pattern_sheet(p);
    CHECK(mf_sheet_n_creases(s) == 3 && mf_sheet_n_faces(s) == 2, "overlap: %d creases, %d faces (expected 3, 2)",
          mf_sheet_n_creases(s), mf_sheet_n_faces(s));
    cover(s, "overlap");
    mf_pattern_destroy(&p);
  }
  /* a slit: a crease inside the face touching nothing */
  p = read_xml_text(HEAD SQUARE "<vertex id=\"p\" x=\"5\" y=\"10\"/><vertex id=\"q\" x=\"15\" y=\"10\"/>"
                                "<crease from=\"p\" to=\"q\" assignment=\"U\"/>" TAIL);
  if (p) {
    const mf_sheet *s = mf_pattern_sheet(p);
    int l, r;
    mf_sheet_edge_faces(s, 4, &l, &r);
    double a;
    mf_sheet_face_area(s, 0, &a, NULL);
    CHECK(mf_sheet_n_faces(s) == 1 && l == 0 && r == 0 && fabs(a - 400e-6) < 1e-18, "slit: faces %d, sides %d %d, area %g",
          mf_sheet_n_faces(s), l, r, a);
    cover(s, "slit");
    mf_pattern_destroy(&p);
  }
}

/* ---- lints ---- */

static void lint_case(const char *centre, const char *k1, const char *k2, const char *k3, const char *k4, double *kaw,
                      int *maek) {
  char xml[4096];
  snprintf(xml, sizeof xml,
           HEAD SQUARE "<vertex id=\"o\" %s/><vertex id=\"s\" x=\"10\" y=\"0\"/><vertex id=\"e\" x=\"20\" y=\"10\"/>"
                       "<vertex id=\"n\" x=\"10\" y=\"20\"/><vertex id=\"w\" x=\"0\" y=\"10\"/>"
                       "<crease from=\"o\" to=\"s\" assignment=\"%s\"/><crease from=\"o\" to=\"e\" assignment=\"%s\"/>"
                       "<crease from=\"o\" to=\"n\" assignment=\"%s\"/><crease from=\"o\" to=\"w\" assignment=\"%s\"/>" TAIL,
           centre, k1, k2, k3, k4);
  mf_pattern *p = read_xml_text(xml);
  *kaw = NAN;
  *maek = -1;
  if (!p) return;
  const mf_sheet *s = mf_pattern_sheet(p);
  int o = mf_sheet_find_vertex(s, "o"), interior = 0;
  for (int v = 0; v < mf_sheet_n_vertices(s); ++v) {
    mf_sheet_flat_lint l;
    mf_sheet_vertex_lint(s, v, &l);
    if (!l.interior) continue;
    ++interior;
    CHECK(v == o, "only the centre is interior (got %d)", v);
    *kaw = l.kawasaki * 180 / MF_PI;
    *maek = abs(l.n_m - l.n_v);
  }
  CHECK(interior == 1, "one interior vertex (got %d)", interior);
  mf_pattern_destroy(&p);
}

static void test_lints(void) {
  double k;
  int m;
  /* flat-foldable: right angles, 3 M 1 V */
  lint_case("x=\"10\" y=\"10\"", "M", "M", "M", "V", &k, &m);
  CHECK(k < 1e-12 && m == 2, "flat-foldable vertex: Kawasaki %g deg, |M-V| %d", k, m);
  /* moved to (12, 10) the vertex stays symmetric about y = 10: Kawasaki still holds */
  lint_case("x=\"12\" y=\"10\"", "M", "M", "M", "V", &k, &m);
  CHECK(k < 1e-12, "Kawasaki at (12, 10) (mirror symmetric): %g deg (expected 0)", k);
  /* moved to (13, 12): the directions to S (10,0), E (20,10), N (10,20), W (0,10), in this
     angular order, give the sectors S->E, E->N, N->W, W->S; Kawasaki's defect is
     |S->E + N->W - 180 deg|, computed independently here with atan2 */
  lint_case("x=\"13\" y=\"12\"", "M", "M", "M", "V", &k, &m);
  double aS = atan2(-12, -3), aE = atan2(-2, 7), aN = atan2(8, -3), aW = atan2(-2, -13) + 2 * MF_PI;
  double expect = fabs((aE - aS) + (aW - aN) - MF_PI) * 180 / MF_PI;
  CHECK(fabs(k - expect) < 1e-9 && k > 1, "Kawasaki at (13, 12): %.12g deg (expected %.12g)", k, expect);
  /* Maekawa broken: 2 M 2 V */
  lint_case("x=\"10\" y=\"10\"", "M", "V", "M", "V", &k, &m);
  CHECK(k < 1e-12 && m == 0, "2 M 2 V: |M-V| = %d (expected 0)", m);
}

/* ---- bad corpora ---- */

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static void bad_corpus(void) {
  char dir[1024];
  snprintf(dir, sizeof dir, "%s/bad", src_dir);
  DIR *d = opendir(dir);
  CHECK(d != NULL, "no %s", dir);
  if (!d) return;
  char *names[256];
  int n = 0;
  struct dirent *de;
  while ((de = readdir(d)) && n < 256) {
    size_t l = strlen(de->d_name);
    if ((l > 5 && strcmp(de->d_name + l - 5, ".fold") == 0) || (l > 4 && strcmp(de->d_name + l - 4, ".svg") == 0))
      names[n++] = strdup(de->d_name);
  }
  closedir(d);
  qsort(names, (size_t)n, sizeof *names, cmp_str);
  for (int i = 0; i < n; ++i) {
    char path[1400], epath[1400], expected[1200] = "";
    snprintf(path, sizeof path, "bad/%s", names[i]);
    snprintf(epath, sizeof epath, "%s/bad/%.*s.expected", src_dir, (int)(strrchr(names[i], '.') - names[i]), names[i]);
    FILE *f = fopen(epath, "r");
    CHECK(f != NULL, "%s: no .expected file", path);
    if (f) {
      if (!fgets(expected, sizeof expected, f)) expected[0] = '\0';
      fclose(f);
      expected[strcspn(expected, "\n")] = '\0';
    }
    char full[2600];
    snprintf(full, sizeof full, "%s/%s", src_dir, path);
    FILE *in = fopen(full, "rb");
    char *buf = malloc(1 << 16);
    size_t len = in ? fread(buf, 1, 1 << 16, in) : 0;
    if (in) fclose(in);
    mf_pattern *p = NULL;
    long live = mf_alloc_live();
    int e = strstr(names[i], ".fold") ? mf_fold_read_memory(buf, len, path, &p) : mf_svg_read_memory(buf, len, path, &p);
    CHECK(e == MF_ERR_INPUT && strcmp(mf_error_last()->msg, expected) == 0, "%s:\n   expected \"%s\"\n   got      \"%s\"", path,
          expected, mf_error_last()->msg);
    mf_pattern_destroy(&p);
    CHECK(mf_alloc_live() == live, "%s: leak", path);
    free(buf);
    free(names[i]);
  }
  printf("bad FOLD/SVG corpus: %d files\n", n);
}

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: test_formats SRC_DIR SCRATCH_DIR PATTERNS_DIR\n");
    return 2;
  }
  src_dir = argv[1];
  scratch = argv[2];
  patterns = argv[3];
  mf_pattern *p = read_src("square.xml");
  if (p) fold_round_trip(p, "square");
  mf_pattern_destroy(&p);
  test_frames();
  test_foreign_fold();
  test_miura();
  test_svg_features();
  test_arrangements();
  test_lints();
  bad_corpus();
  return TEST_DONE();
}
