/* Geometry kernel, meshing and mesh I/O tests (label "mesh").
 * Usage: test_mesh SOURCE_DIR WORK_DIR
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gmshc.h>

#include "mf_geom.h"
#include "mf_io.h"
#include "mf_mesh.h"
#include "mf_mesh_io.h"
#include "build_pattern.h"
#include "test_util.h"


static const char *src_dir = ".", *work_dir = ".";

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(b), 1e-300); }

/* ---------------------------------------------------------------- patterns in code */

typedef struct {
  double L, h;
  int n;
  double at[8], len[8], t[8];
  int bottom[8];
  int monolithic;
} spec;

/* the strip of a spec through the shared builder (tests/common/build_pattern.h) */
static mf_pattern *make_strip(const spec *s) {
  strip_spec b;
  memset(&b, 0, sizeof b);
  b.length = s->L;
  b.thickness = s->h;
  b.width = 0.01;
  b.E_sub = 5e5;
  b.E_mae = 1.45e6;
  b.M = s->monolithic ? 55000 : 35000;
  b.monolithic = s->monolithic;
  b.strip_mdir[1] = 1;
  b.n = s->n;
  for (int i = 0; i < s->n; ++i) {
    b.at[i] = s->at[i];
    b.len[i] = s->len[i];
    b.thick[i] = s->t[i];
    b.face[i] = s->bottom[i];
    b.mdir[i][0] = i % 2 ? -1 : 1;
  }
  b.field_dir[1] = 1;
  mf_pattern *p = build_strip(&b);
  if (p) {
    mf_pattern_set_source(p, "test.xml");
    mf_pattern_set_name(p, "test strip");
  }
  return p;
}

/* ---------------------------------------------------------------- geometry kernel */

static void add_rect(mf_geom *g, double x0, double y0, double x1, double y1, int label, const char *what) {
  double xy[8] = {x0, y0, x1, y0, x1, y1, x0, y1};
  int e = mf_geom_add_polygon(g, xy, 4, label, what, NULL);
  CHECK(e == 0, "add %s: %s", what, mf_error_last()->msg);
}

static void test_geom(void) {
  mf_geom *g = NULL;
  mf_geom_partition *p = NULL;
  /* two overlapping squares: A only, A and B, B only */
  CHECK(mf_geom_create(1e-12, &g) == 0, "create");
  add_rect(g, 0, 0, 2, 2, 7, "A");
  add_rect(g, 1, 1, 3, 3, 9, "B");
  CHECK(mf_geom_build(g, &p) == 0, "build overlap: %s", mf_error_last()->msg);
  if (p) {
    CHECK(p->n_faces == 3, "overlapping squares: %d faces, expected 3", p->n_faces);
    double total = 0;
    int both = 0;
    for (int f = 0; f < p->n_faces; ++f) {
      total += p->face_area[f];
      int nc = p->face_cover_start[f + 1] - p->face_cover_start[f];
      if (nc == 2) { both++; CHECK(p->face_label[f] == 9 && fabs(p->face_area[f] - 1) < 1e-15, "A and B: label %d area %g", p->face_label[f], p->face_area[f]); }
      else CHECK(nc == 1 && fabs(p->face_area[f] - 3) < 1e-15, "single cover area %g", p->face_area[f]);
    }
    CHECK(both == 1 && fabs(total - 7) < 1e-14, "overlap: %d doubly covered, total area %g", both, total);
  }
  mf_geom_free_partition(&p);
  CHECK(p == NULL, "free sets NULL");
  mf_geom_destroy(&g);
  CHECK(g == NULL, "destroy sets NULL");

  /* a square with a hole, given clockwise */
  mf_geom_create(0, &g);
  double outer_cw[8] = {0, 0, 0, 4, 4, 4, 4, 0};
  CHECK(mf_geom_add_polygon(g, outer_cw, 4, 1, "outer", NULL) == 0, "outer");
  add_rect(g, 1, 1, 2, 2, 2, "inner");
  CHECK(mf_geom_build(g, &p) == 0, "build hole: %s", mf_error_last()->msg);
  if (p) {
    CHECK(p->n_faces == 2, "hole: %d faces", p->n_faces);
    for (int f = 0; f < p->n_faces; ++f) {
      int nl = p->face_loop_start[f + 1] - p->face_loop_start[f];
      if (p->face_label[f] == 1) CHECK(nl == 2 && fabs(p->face_area[f] - 15) < 1e-14, "ring: %d loops, area %g", nl, p->face_area[f]);
      else CHECK(p->face_label[f] == 2 && nl == 1 && fabs(p->face_area[f] - 1) < 1e-15, "hole face label %d", p->face_label[f]);
    }
  }
  mf_geom_free_partition(&p);
  mf_geom_destroy(&g);

  /* a segment cuts a square in two; its edges carry the segment as a source */
  mf_geom_create(0, &g);
  add_rect(g, 0, 0, 1, 1, 0, "square");
  double cut[4] = {0.25, -1, 0.25, 2};
  int cid = -1;
  CHECK(mf_geom_add_segment(g, cut, 5, "crease line", &cid) == 0 && cid == 4, "segment id %d", cid);
  CHECK(mf_geom_curve_polygon(g, cid) == -1 && mf_geom_curve_label(g, cid) == 5, "segment label");
  CHECK(mf_geom_build(g, &p) == 0, "build cut: %s", mf_error_last()->msg);
  if (p) {
    int inside = 0;
    for (int f = 0; f < p->n_faces; ++f) inside += p->face_label[f] == 0;
    CHECK(inside == 2, "cut square: %d faces labelled, expected 2", inside);
    int seg_edges = 0;
    for (int e = 0; e < p->n_edges; ++e)
      for (int k = p->edge_src_start[e]; k < p->edge_src_start[e + 1]; ++k) seg_edges += p->edge_src[k] == cid;
    CHECK(seg_edges == 3, "segment split into %d edges, expected 3", seg_edges);
  }
  mf_geom_free_partition(&p);
  mf_geom_destroy(&g);

  /* touching end to end: one shared edge with a face on each side */
  mf_geom_create(1e-12, &g);
  add_rect(g, 0, 0, 1, 1, 0, "left");
  add_rect(g, 1, 0, 2, 1, 1, "right");
  CHECK(mf_geom_build(g, &p) == 0, "build touching");
  if (p) {
    int shared = 0;
    for (int e = 0; e < p->n_edges; ++e)
      if (p->edge_face[2 * e] >= 0 && p->edge_face[2 * e + 1] >= 0) shared++;
    CHECK(p->n_faces == 2 && shared == 1, "touching: %d faces, %d shared edges", p->n_faces, shared);
  }
  mf_geom_free_partition(&p);
  mf_geom_destroy(&g);

  /* nearly flush (1e-13 beyond): snapped, no sliver */
  mf_geom_create(1e-9, &g);
  add_rect(g, 0, 0, 1, 1, 0, "strip");
  add_rect(g, 0.5, 1, 1 + 1e-13, 1.5, 1, "patch");
  CHECK(mf_geom_build(g, &p) == 0, "build flush");
  if (p) {
    CHECK(p->n_faces == 2, "nearly flush: %d faces, expected 2 (no sliver)", p->n_faces);
    double xmax = 0;
    for (int v = 0; v < p->n_vertices; ++v) xmax = fmax(xmax, p->xy[2 * v]);
    CHECK(xmax == 1, "flush vertex snapped to 1 (got %.17g)", xmax);
  }
  mf_geom_free_partition(&p);
  mf_geom_destroy(&g);

  /* a bow tie is refused */
  mf_geom_create(0, &g);
  double bow[8] = {0, 0, 1, 1, 1, 0, 0, 1};
  mf_geom_add_polygon(g, bow, 4, 0, "bow tie", NULL);
  int e = mf_geom_build(g, &p);
  CHECK(e == MF_ERR_INPUT && strstr(mf_error_last()->msg, "bow tie: polygon boundary intersects itself"), "bow tie: %d %s", e,
        mf_error_last()->msg);
  CHECK(p == NULL, "no partition on failure");
  mf_geom_destroy(&g);
}

/* ---------------------------------------------------------------- mesh checks */

typedef struct { int a, b, e; } hedge;
static int cmp_hedge(const void *x, const void *y) {
  const hedge *p = (const hedge *)x, *q = (const hedge *)y;
  if (p->a != q->a) return (p->a > q->a) - (p->a < q->a);
  return (p->b > q->b) - (p->b < q->b);
}

/* Conformity and interfaces: every element edge is shared by 1 (outer boundary) or 2
 * elements; every edge of an interface group by exactly two elements of different regions,
 * one of them the group's patch. Returns the number of problems. */
static int check_topology(const mf_mesh *m, int with_air) {
  mf_mesh_data d;
  mf_mesh_view(m, &d);
  int bad = 0, ne = 0;
  hedge *h = (hedge *)malloc(sizeof(hedge) * (size_t)(4 * d.n_elements + 1));
  for (int e = 0; e < d.n_elements; ++e) {
    int nc = mf_elem_n_corners(d.elem_type[e]);
    const int *c = d.elem_node + d.elem_start[e];
    for (int k = 0; k < nc; ++k) {
      int a = c[k], b = c[(k + 1) % nc];
      h[ne].a = a < b ? a : b;
      h[ne].b = a < b ? b : a;
      h[ne++].e = e;
    }
  }
  qsort(h, (size_t)ne, sizeof(hedge), cmp_hedge);
  int outer = 0;
  for (int i = 0; i < ne;) {
    int j = i;
    while (j < ne && h[j].a == h[i].a && h[j].b == h[i].b) j++;
    if (j - i > 2) bad++;
    if (j - i == 1) outer++;
    i = j;
  }
  for (int k = 0; k < d.n_edges; ++k) {
    const char *g = d.group_name[d.edge_group[k]];
    if (strncmp(g, "interface:", 10) != 0) continue;
    char want[48];
    snprintf(want, sizeof want, "mae:%s", g + 10);
    int wr = mf_mesh_find_region(m, want);
    if (strcmp(g + 10, "substrate") == 0) wr = mf_mesh_find_region(m, "substrate");
    hedge key = {d.edge_node[3 * k] < d.edge_node[3 * k + 1] ? d.edge_node[3 * k] : d.edge_node[3 * k + 1],
                 d.edge_node[3 * k] < d.edge_node[3 * k + 1] ? d.edge_node[3 * k + 1] : d.edge_node[3 * k], 0};
    hedge *f = (hedge *)bsearch(&key, h, (size_t)ne, sizeof(hedge), cmp_hedge);
    if (!f) { bad++; continue; }
    while (f > h && cmp_hedge(f - 1, &key) == 0) f--;
    int cnt = 0, r[3] = {-1, -1, -1};
    for (; f < h + ne && cmp_hedge(f, &key) == 0; ++f) { if (cnt < 3) r[cnt] = d.elem_region[f->e]; cnt++; }
    if (with_air) {
      if (cnt != 2 || r[0] == r[1] || (r[0] != wr && r[1] != wr)) bad++;
    } else if (!(cnt == 1 && r[0] == wr) && !(cnt == 2 && r[0] != r[1] && (r[0] == wr || r[1] == wr))) {
      bad++;
    }
  }
  /* with air, every element edge on the outside is in a group air:*, clamp or end (the
   * strip may reach the box sides, as the cantilever's default box does) */
  if (with_air) {
    hedge *gb = (hedge *)malloc(sizeof(hedge) * (size_t)(d.n_edges + 1));
    int n = 0, missing = 0;
    for (int k = 0; k < d.n_edges; ++k) {
      const char *g = d.group_name[d.edge_group[k]];
      if (strncmp(g, "air:", 4) && strcmp(g, "clamp") && strcmp(g, "end")) continue;
      int a = d.edge_node[3 * k], b = d.edge_node[3 * k + 1];
      gb[n].a = a < b ? a : b;
      gb[n].b = a < b ? b : a;
      gb[n++].e = 0;
    }
    qsort(gb, (size_t)n, sizeof(hedge), cmp_hedge);
    for (int i = 0; i < ne;) {
      int j = i;
      while (j < ne && h[j].a == h[i].a && h[j].b == h[i].b) j++;
      if (j - i == 1 && !bsearch(&h[i], gb, (size_t)n, sizeof(hedge), cmp_hedge)) missing++;
      i = j;
    }
    free(gb);
    if (missing) { printf("  %d outer element edges in no box / clamp / end group (of %d)\n", missing, outer); bad++; }
  }
  free(h);
  return bad;
}

static double region_area(const mf_mesh *m, const char *name) {
  int r = mf_mesh_find_region(m, name);
  mf_mesh_data d;
  mf_mesh_view(m, &d);
  double a = 0;
  for (int e = 0; e < d.n_elements; ++e)
    if (d.elem_region[e] == r) a += mf_mesh_element_area(m, e);
  return a;
}

/* nodes per mm^2 in the elements of one piece */
static double piece_density(const mf_mesh *m, const char *piece) {
  int pc = mf_mesh_find_piece(m, piece);
  mf_mesh_data d;
  mf_mesh_view(m, &d);
  char *used = (char *)calloc((size_t)d.n_nodes + 1, 1);
  double a = 0;
  int n = 0;
  for (int e = 0; e < d.n_elements; ++e) {
    if (d.elem_piece[e] != pc) continue;
    a += mf_mesh_element_area(m, e);
    for (int k = d.elem_start[e]; k < d.elem_start[e + 1]; ++k) used[d.elem_node[k]] = 1;
  }
  for (int i = 0; i < d.n_nodes; ++i) n += used[i];
  free(used);
  return a > 0 ? n / (a * 1e6) : 0;
}

static void test_areas_and_topology(const char *what, const mf_pattern *p, const mf_mesh_options *o) {
  mf_mesh *m = NULL;
  mf_mesh_info info;
  int e = mf_mesh_build(p, o, &m, &info);
  CHECK(e == 0, "%s: mesh: %s", what, mf_error_last()->msg);
  if (e) return;
  const mf_strip *st = mf_pattern_strip(p);
  double sub = st->length * st->thickness, mae_total = 0;
  for (int i = 0; i < mf_pattern_n_patches(p); ++i) {
    const mf_patch *q = mf_pattern_patch(p, i);
    char nm[32];
    snprintf(nm, sizeof nm, "mae:%d", i + 1);
    double a = q->length * q->thickness;
    mae_total += a;
    CHECK(rel(region_area(m, nm), a) < 1e-9, "%s: %s area %.15g, expected %.15g", what, nm, region_area(m, nm), a);
  }
  CHECK(rel(region_area(m, "substrate"), sub) < 1e-9, "%s: substrate area %.15g, expected %.15g", what,
        region_area(m, "substrate"), sub);
  if (!o->no_air) {
    double box = (info.box[2] - info.box[0]) * (info.box[3] - info.box[1]);
    double air = box - sub - mae_total;
    CHECK(rel(region_area(m, "air"), air) < 1e-9, "%s: air area %.15g, expected %.15g", what, region_area(m, "air"), air);
  } else {
    CHECK(region_area(m, "air") == 0, "%s: --no-air mesh has air", what);
  }
  mf_mesh_data d;
  mf_mesh_view(m, &d);
  int neg = 0, badreg = 0;
  for (int k = 0; k < d.n_elements; ++k) {
    neg += mf_mesh_element_area(m, k) <= 0;
    badreg += d.elem_region[k] < 0 || d.elem_region[k] >= d.n_regions;
  }
  CHECK(neg == 0 && badreg == 0, "%s: %d inverted elements, %d without a region", what, neg, badreg);
  int topo = check_topology(m, !o->no_air);
  CHECK(topo == 0, "%s: %d conformity / interface problems", what, topo);
  mf_mesh_stats s;
  mf_mesh_quality(m, &s);
  CHECK(s.q_min > 0.3 && s.min_angle_deg > 20, "%s: quality min %g, angle %g", what, s.q_min, s.min_angle_deg);
  const char *groups[] = {"clamp", "end", "air:left", "air:right", "air:top", "air:bottom"};
  for (int k = 0; k < 6; ++k)
    if (!o->no_air || k < 2) CHECK(mf_mesh_find_group(m, groups[k]) >= 0, "%s: no group %s", what, groups[k]);
  printf("  %s: %d elements, %d nodes, density %.2f/mm^2 (target %.1f), q_min %.3f, %.2f s\n", what, d.n_elements,
         d.n_nodes, info.achieved_density, info.dof_density, s.q_min, info.seconds);
  mf_mesh_destroy(&m);
}

static void test_meshing(void) {
  mf_mesh_options o;
  mf_mesh_options_default(&o);
  /* the shipped paper structures at Table 3 density */
  const char *names[] = {"cantilever.xml", "accordion2.xml", "accordion4.xml"};
  for (int i = 0; i < 3; ++i) {
    char path[1024];
    snprintf(path, sizeof path, "%s/patterns/%s", src_dir, names[i]);
    mf_pattern *p = NULL;
    int e = mf_pattern_read(path, &p);
    CHECK(e == 0, "read %s: %s", path, mf_error_last()->msg);
    if (e) continue;
    test_areas_and_topology(names[i], p, &o);
    if (i == 2) {
      mf_mesh_options q = o;
      q.quads = 1;
      test_areas_and_topology("accordion4.xml --quads", p, &q);
      mf_mesh_options na = o;
      na.no_air = 1;
      na.order = 1;
      test_areas_and_topology("accordion4.xml --no-air --order 1", p, &na);
    }
    mf_pattern_destroy(&p);
  }
  /* patches on both faces, flush with both ends, touching end to end */
  spec s = {0.03, 0.002, 4, {0, 0.01, 0.0199999999999999, 0.012}, {0.01, 0.0100000000000001, 0.0100000000000001, 0.018},
            {0.002, 0.002, 0.001, 0.0015}, {0, 0, 0, 1}, 0};
  mf_pattern *p = make_strip(&s);
  o.dof_density = 4;
  test_areas_and_topology("flush + touching + bottom", p, &o);
  {
    mf_mesh *m = NULL;
    if (mf_mesh_build(p, &o, &m, NULL) == 0) {
      /* mae:1 and mae:2 touch: their shared edges are in both interface groups */
      mf_mesh_data d;
      mf_mesh_view(m, &d);
      int g1 = mf_mesh_find_group(m, "interface:1"), g2 = mf_mesh_find_group(m, "interface:2"), shared = 0;
      for (int i = 0; i < d.n_edges; ++i)
        if (d.edge_group[i] == g1)
          for (int j = 0; j < d.n_edges; ++j)
            if (d.edge_group[j] == g2 && ((d.edge_node[3 * i] == d.edge_node[3 * j] && d.edge_node[3 * i + 1] == d.edge_node[3 * j + 1]) ||
                                          (d.edge_node[3 * i] == d.edge_node[3 * j + 1] && d.edge_node[3 * i + 1] == d.edge_node[3 * j])))
              shared++;
      CHECK(shared >= 1, "touching patches share %d interface edges", shared);
      /* the flush end: no node beyond the strip end, no tiny edge */
      double xmax = 0;
      for (int i = 0; i < d.n_nodes; ++i)
        if (d.elem_region[0] >= 0) xmax = fmax(xmax, d.xy[2 * i]);
      mf_mesh_stats st;
      mf_mesh_quality(m, &st);
      CHECK(st.min_angle_deg > 20, "flush patch: smallest angle %g (a sliver?)", st.min_angle_deg);
      mf_mesh_destroy(&m);
    }
  }
  mf_pattern_destroy(&p);
  /* monolithic magnetic strip: interface:substrate */
  spec c = {0.05, 0.005, 0, {0}, {0}, {0}, {0}, 1};
  p = make_strip(&c);
  {
    mf_mesh *m = NULL;
    mf_mesh_options oc;
    mf_mesh_options_default(&oc);
    CHECK(mf_mesh_build(p, &oc, &m, NULL) == 0, "monolithic: %s", mf_error_last()->msg);
    CHECK(mf_mesh_find_group(m, "interface:substrate") >= 0, "monolithic strip has interface:substrate");
    if (m) CHECK(check_topology(m, 1) == 0, "monolithic topology");
    mf_mesh_destroy(&m);
  }
  mf_pattern_destroy(&p);
}

static void test_refinement(void) {
  spec s = {0.04, 0.002, 2, {0.005, 0.025}, {0.01, 0.01}, {0.002, 0.002}, {0, 0}, 0};
  mf_pattern *p = make_strip(&s);
  mf_mesh_options o;
  mf_mesh_options_default(&o);
  o.dof_density = 6;
  o.crease_factor = 1;
  o.interface_factor = 1;
  mf_mesh *flat = NULL, *fine = NULL, *dense = NULL;
  mf_mesh_info i1, i2, i3;
  CHECK(mf_mesh_build(p, &o, &flat, &i1) == 0, "uniform: %s", mf_error_last()->msg);
  o.crease_factor = 0.5;
  CHECK(mf_mesh_build(p, &o, &fine, &i2) == 0, "crease refined: %s", mf_error_last()->msg);
  o.dof_density = 24;
  CHECK(mf_mesh_build(p, &o, &dense, &i3) == 0, "dense: %s", mf_error_last()->msg);
  if (flat && fine && dense) {
    double c0 = piece_density(flat, "crease:2"), c1 = piece_density(fine, "crease:2");
    double u0 = piece_density(flat, "under:1"), u1 = piece_density(fine, "under:1");
    printf("  crease:2 density %.2f -> %.2f per mm^2 (crease factor 1 -> 0.5); under:1 %.2f / %.2f\n", c0, c1, u0, u1);
    /* the structure's mean density is calibrated, so refinement moves nodes into the crease */
    CHECK(c1 > 1.5 * c0, "crease refinement raises the crease density: %g -> %g", c0, c1);
    CHECK(c1 / u1 > 1.6 * (c0 / u0), "refined crease vs segment: %g / %g, uniform %g / %g", c1, u1, c0, u0);
    CHECK(fabs(i1.achieved_density / 6 - 1) < 0.1 && fabs(i2.achieved_density / 6 - 1) < 0.1 &&
              fabs(i3.achieved_density / 24 - 1) < 0.1,
          "calibrated densities %g, %g (target 6), %g (target 24)", i1.achieved_density, i2.achieved_density, i3.achieved_density);
    CHECK(mf_mesh_n_nodes(dense) > 2 * mf_mesh_n_nodes(fine), "4x density: %d vs %d nodes", mf_mesh_n_nodes(dense),
          mf_mesh_n_nodes(fine));
  }
  mf_mesh_destroy(&flat);
  mf_mesh_destroy(&fine);
  mf_mesh_destroy(&dense);
  mf_pattern_destroy(&p);
}

static void expect_bad(const char *what, const spec *s, const char *needle) {
  mf_pattern *p = make_strip(s);
  mf_mesh *m = NULL;
  mf_mesh_options o;
  mf_mesh_options_default(&o);
  o.dof_density = 2;
  int e = mf_mesh_build(p, &o, &m, NULL);
  const char *msg = mf_error_last()->msg;
  CHECK(e == MF_ERR_INPUT && strstr(msg, needle) && strncmp(msg, "test.xml:", 9) == 0, "%s: code %d, message \"%s\"", what, e, msg);
  CHECK(m == NULL, "%s: no mesh on failure", what);
  if (e) printf("  %s -> %s\n", what, msg);
  mf_mesh_destroy(&m);
  mf_pattern_destroy(&p);
}

static void test_bad_geometry(void) {
  spec longer = {0.02, 0.002, 1, {0.005}, {0.02}, {0.002}, {0}, 0};
  expect_bad("patch longer than the strip", &longer, "past the strip end at 20 mm");
  spec overlap = {0.04, 0.002, 2, {0.005, 0.01}, {0.01, 0.01}, {0.002, 0.002}, {0, 0}, 0};
  expect_bad("overlapping patches", &overlap, "overlaps <patch> 1");
  spec before = {0.04, 0.002, 1, {-0.001}, {0.01}, {0.002}, {0}, 0};
  expect_bad("patch before the start", &before, "before the strip start");
  /* overlapping on different faces is fine */
  spec faces = {0.04, 0.002, 2, {0.005, 0.01}, {0.01, 0.01}, {0.002, 0.002}, {0, 1}, 0};
  mf_pattern *p = make_strip(&faces);
  mf_mesh *m = NULL;
  mf_mesh_options o;
  mf_mesh_options_default(&o);
  o.dof_density = 3;
  CHECK(mf_mesh_build(p, &o, &m, NULL) == 0, "patches on opposite faces: %s", mf_error_last()->msg);
  mf_mesh_destroy(&m);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- round trip */

typedef struct { int g, a, b, c; } redge;
static int cmp_redge(const void *x, const void *y) { return memcmp(x, y, sizeof(redge)); }

static int same_mesh(const mf_mesh *A, const mf_mesh *B, double scale) {
  mf_mesh_data a, b;
  mf_mesh_view(A, &a);
  mf_mesh_view(B, &b);
  int bad = 0;
  if (a.n_nodes != b.n_nodes || a.n_elements != b.n_elements || a.n_regions != b.n_regions || a.n_pieces != b.n_pieces ||
      a.n_groups != b.n_groups || a.n_edges != b.n_edges) {
    printf("  counts differ: nodes %d/%d elements %d/%d edges %d/%d\n", a.n_nodes, b.n_nodes, a.n_elements, b.n_elements,
           a.n_edges, b.n_edges);
    return 1;
  }
  double dmax = 0;
  for (int i = 0; i < 2 * a.n_nodes; ++i) dmax = fmax(dmax, fabs(a.xy[i] - b.xy[i]));
  if (dmax > 1e-15 * scale) { printf("  coordinates differ by %g\n", dmax); bad++; }
  for (int e = 0; e < a.n_elements; ++e) {
    if (a.elem_type[e] != b.elem_type[e] || a.elem_start[e + 1] != b.elem_start[e + 1] ||
        strcmp(a.region_name[a.elem_region[e]], b.region_name[b.elem_region[e]]) != 0 ||
        (a.elem_piece[e] >= 0) != (b.elem_piece[e] >= 0) ||
        (a.elem_piece[e] >= 0 && strcmp(a.piece_name[a.elem_piece[e]], b.piece_name[b.elem_piece[e]]) != 0)) {
      bad++;
      continue;
    }
    for (int k = a.elem_start[e]; k < a.elem_start[e + 1]; ++k) bad += a.elem_node[k] != b.elem_node[k];
  }
  redge *ea = (redge *)malloc(sizeof(redge) * (size_t)(a.n_edges + 1)), *eb = (redge *)malloc(sizeof(redge) * (size_t)(b.n_edges + 1));
  for (int i = 0; i < a.n_edges; ++i) {
    int gb = -1;
    for (int g = 0; g < b.n_groups; ++g)
      if (strcmp(b.group_name[g], a.group_name[a.edge_group[i]]) == 0) gb = g;
    ea[i] = (redge){gb, a.edge_node[3 * i], a.edge_node[3 * i + 1], a.edge_node[3 * i + 2]};
    eb[i] = (redge){b.edge_group[i], b.edge_node[3 * i], b.edge_node[3 * i + 1], b.edge_node[3 * i + 2]};
  }
  qsort(ea, (size_t)a.n_edges, sizeof(redge), cmp_redge);
  qsort(eb, (size_t)b.n_edges, sizeof(redge), cmp_redge);
  if (a.n_edges && memcmp(ea, eb, sizeof(redge) * (size_t)a.n_edges) != 0) { printf("  boundary edges differ\n"); bad++; }
  free(ea);
  free(eb);
  return bad;
}

static void test_roundtrip(void) {
  char path[1024], msh[1200], msh2[1200], vtu[1200], png[1200];
  snprintf(path, sizeof path, "%s/patterns/accordion2.xml", src_dir);
  mf_pattern *p = NULL;
  CHECK(mf_pattern_read(path, &p) == 0, "read accordion2: %s", mf_error_last()->msg);
  for (int quads = 0; quads < 2 && p; ++quads) {
    mf_mesh_options o;
    mf_mesh_options_default(&o);
    o.quads = quads;
    mf_mesh *m = NULL, *r = NULL, *r2 = NULL;
    CHECK(mf_mesh_build(p, &o, &m, NULL) == 0, "mesh: %s", mf_error_last()->msg);
    snprintf(msh, sizeof msh, "%s/rt%d.msh", work_dir, quads);
    snprintf(msh2, sizeof msh2, "%s/rt%d-again.msh", work_dir, quads);
    snprintf(vtu, sizeof vtu, "%s/rt%d.vtu", work_dir, quads);
    snprintf(png, sizeof png, "%s/rt%d.png", work_dir, quads);
    CHECK(mf_mesh_write_msh(m, msh) == 0, "write msh: %s", mf_error_last()->msg);
    CHECK(mf_mesh_read_msh(msh, &r) == 0, "read msh: %s", mf_error_last()->msg);
    if (m && r) CHECK(same_mesh(m, r, 0.2) == 0, "msh round trip (quads %d) changes the mesh", quads);
    /* written again from the read mesh: read back equal too */
    CHECK(r && mf_mesh_write_msh(r, msh2) == 0 && mf_mesh_read_msh(msh2, &r2) == 0, "second round trip");
    if (r && r2) CHECK(same_mesh(r, r2, 0.2) == 0, "second round trip changes the mesh");
    CHECK(mf_mesh_write_vtu(m, vtu) == 0, "write vtu: %s", mf_error_last()->msg);
    CHECK(mf_mesh_plot(m, NULL, 0, 0, "round trip", png) == 0, "plot: %s", mf_error_last()->msg);
    /* gmsh itself opens our file and sees the same elements */
    if (m) {
      int ierr = 0;
      gmshInitialize(0, NULL, 0, &ierr);
      gmshOptionSetNumber("General.Terminal", 0, &ierr);
      gmshOpen(msh, &ierr);
      CHECK(ierr == 0, "gmsh opens %s", msh);
      size_t *tags = NULL, ntags = 0, *nt = NULL, nnt = 0;
      int type = quads ? 10 : 9;
      gmshModelMeshGetElementsByType(type, &tags, &ntags, &nt, &nnt, -1, 0, 1, &ierr);
      CHECK(ierr == 0 && (int)ntags == mf_mesh_n_elements(m), "gmsh reads %zu elements of type %d, expected %d", ntags, type,
            mf_mesh_n_elements(m));
      gmshFree(tags);
      gmshFree(nt);
      gmshFinalize(&ierr);
    }
    mf_mesh_destroy(&m);
    mf_mesh_destroy(&r);
    mf_mesh_destroy(&r2);
  }
  mf_pattern_destroy(&p);
}

static void expect_bad_msh(const char *text, const char *needle) {
  mf_mesh *m = NULL;
  int e = mf_mesh_read_msh_memory(text, strlen(text), "bad.msh", &m);
  CHECK(e == MF_ERR_INPUT && strstr(mf_error_last()->msg, needle), "bad msh: code %d, \"%s\", expected \"%s\"", e,
        mf_error_last()->msg, needle);
  mf_mesh_destroy(&m);
}

static const char tiny[] =
    "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n2 1 \"substrate\"\n1 2 \"clamp\"\n$EndPhysicalNames\n"
    "$Entities\n0 1 1 0\n1 0 0 0 0 0 0 1 2 0\n1 0 0 0 1 1 0 1 1 0\n$EndEntities\n"
    "$Nodes\n1 4 1 4\n2 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n$EndNodes\n"
    "$Elements\n2 3 1 3\n2 1 2 2\n1 1 2 3\n2 1 3 4\n1 1 1 1\n3 4 1\n$EndElements\n";

static void test_msh_reader(void) {
  mf_mesh *m = NULL;
  CHECK(mf_mesh_read_msh_memory(tiny, strlen(tiny), "tiny.msh", &m) == 0, "tiny: %s", mf_error_last()->msg);
  if (m) {
    mf_mesh_data d;
    mf_mesh_view(m, &d);
    CHECK(d.n_nodes == 4 && d.n_elements == 2 && d.n_edges == 1 && d.n_groups == 1 && strcmp(d.group_name[0], "clamp") == 0,
          "tiny counts");
    CHECK(fabs(mf_mesh_element_area(m, 0) - 0.5e-6) < 1e-20, "tiny area %g (mm in the file)", mf_mesh_element_area(m, 0));
  }
  mf_mesh_destroy(&m);
  expect_bad_msh("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", "bad.msh:2: MSH format version 2.2 is not supported");
  expect_bad_msh("$MeshFormat\n4.1 1 8\n$EndMeshFormat\n", "binary MSH is not supported");
  {
    char buf[2048];
    snprintf(buf, sizeof buf, "%s", tiny);
    char *q = strstr(buf, "1 1 2 3\n");
    memcpy(q, "1 1 2 9\n", 8);
    expect_bad_msh(buf, "bad.msh:29: element 1 refers to node 9, which $Nodes does not have");
    snprintf(buf, sizeof buf, "%s", tiny);
    q = strstr(buf, "2 1 \"substrate\"");
    memcpy(q, "2 1 \"cheese\"   ", 15);
    expect_bad_msh(buf, "surface 1 is in 0 region groups");
    snprintf(buf, sizeof buf, "%s", tiny);
    buf[strlen(buf) - 20] = '\0';
    expect_bad_msh(buf, "unexpected end of file");
  }
  /* allocation failures: clean error, nothing leaked */
  int leaks = 0, failures = 0;
  for (long n = 1; n < 60; ++n) {
    long live = mf_alloc_live();
    mf_alloc_fail_after(n);
    int e = mf_mesh_read_msh_memory(tiny, strlen(tiny), "tiny.msh", &m);
    mf_alloc_fail_after(0);
    if (e) { failures++; if (e != MF_ERR_MEMORY) printf("  alloc %ld: code %d %s\n", n, e, mf_error_last()->msg); }
    mf_mesh_destroy(&m);
    if (mf_alloc_live() != live) leaks++;
  }
  CHECK(leaks == 0 && failures > 10, "allocation failures in the reader: %d leaks, %d failed reads", leaks, failures);
}

/* structure nodes of m (used by a substrate or mae element), x y pairs sorted */
static int cmp_xy(const void *a, const void *b) {
  const double *u = a, *v = b;
  return u[0] < v[0] ? -1 : u[0] > v[0] ? 1 : u[1] < v[1] ? -1 : u[1] > v[1];
}

/* the structure's nodes whose mirror image about y = 0 is not a structure node (tol, m) */
static int mirror_misses(const mf_mesh *m, double tol) {
  mf_mesh_data d;
  mf_mesh_view(m, &d);
  int air = mf_mesh_find_region(m, "air"), n = 0, miss = 0;
  char *in = calloc((size_t)d.n_nodes, 1);
  double *xy = malloc(2 * (size_t)d.n_nodes * sizeof *xy);
  for (int e = 0; e < d.n_elements; ++e)
    if (d.elem_region[e] != air)
      for (int k = d.elem_start[e]; k < d.elem_start[e + 1]; ++k) in[d.elem_node[k]] = 1;
  for (int i = 0; i < d.n_nodes; ++i)
    if (in[i]) { xy[2 * n] = d.xy[2 * i]; xy[2 * n + 1] = d.xy[2 * i + 1]; n++; }
  qsort(xy, (size_t)n, 2 * sizeof *xy, cmp_xy);
  for (int i = 0; i < n; ++i) {
    int lo = 0, hi = n - 1, found = 0;
    double q[2] = {xy[2 * i], -xy[2 * i + 1]};
    while (lo <= hi && !found) {                               /* nodes with |dx| <= tol are neighbours */
      int mid = (lo + hi) / 2;
      if (xy[2 * mid] < q[0] - tol) lo = mid + 1;
      else if (xy[2 * mid] > q[0] + tol) hi = mid - 1;
      else {
        for (int j = mid; j >= 0 && xy[2 * j] >= q[0] - tol && !found; --j) found = fabs(xy[2 * j + 1] - q[1]) <= tol;
        for (int j = mid; j < n && xy[2 * j] <= q[0] + tol && !found; ++j) found = fabs(xy[2 * j + 1] - q[1]) <= tol;
        break;
      }
    }
    miss += !found;
  }
  free(in);
  free(xy);
  return miss;
}

/* edges of group `name` */
static int group_edges(const mf_mesh *m, const char *name) {
  mf_mesh_data d;
  mf_mesh_view(m, &d);
  int g = mf_mesh_find_group(m, name), n = 0;
  for (int e = 0; e < d.n_edges; ++e) n += d.edge_group[e] == g;
  return n;
}

/* mf_mesh_options.layers: a thin strip meshed in structured layers (N elements through it, the
 * structure mirror-symmetric about its mid-plane, areas and conformity as always); patches of
 * different thickness end to end (faces that are not rectangles of 4 edges) still conform; a
 * structure whose interface size already resolves its thinnest part is meshed as without. */
static void test_layers(void) {
  char path[1024];
  mf_pattern *p = NULL;
  snprintf(path, sizeof path, "%s/patterns/zhao2019-rod.xml", src_dir);
  CHECK(mf_pattern_read(path, &p) == 0, "read %s: %s", path, mf_error_last()->msg);
  if (!p) return;
  mf_mesh_options o;
  mf_mesh_options_default(&o);
  o.layers = 4;
  test_areas_and_topology("zhao2019-rod.xml, 4 layers", p, &o);
  mf_mesh *m = NULL;
  mf_mesh_info info;
  CHECK(mf_mesh_build(p, &o, &m, &info) == 0, "zhao2019-rod, 4 layers: %s", mf_error_last()->msg);
  if (m) {
    double h = mf_pattern_strip(p)->thickness;
    CHECK(info.layers == 4 && fabs(info.h_layer - h / 4) < 1e-12, "layers %d of %g m, expected 4 of %g", info.layers,
          info.h_layer, h / 4);
    CHECK(group_edges(m, "clamp") == 4 && group_edges(m, "end") == 4, "clamp %d, end %d edges, expected 4",
          group_edges(m, "clamp"), group_edges(m, "end"));
    int miss = mirror_misses(m, 1e-9 * mf_pattern_strip(p)->length);
    CHECK(miss == 0, "4 layers: %d structure nodes without a mirror image about the mid-plane", miss);
  }
  mf_mesh_destroy(&m);
  mf_pattern_destroy(&p);
  spec s = {0.03, 0.002, 4, {0, 0.01, 0.0199999999999999, 0.012}, {0.01, 0.0100000000000001, 0.0100000000000001, 0.018},
            {0.002, 0.002, 0.001, 0.0015}, {0, 0, 0, 1}, 0};
  p = make_strip(&s);
  o.dof_density = 4;
  o.layers = 2;
  test_areas_and_topology("flush + touching + bottom, 2 layers", p, &o);
  mf_pattern_destroy(&p);
  snprintf(path, sizeof path, "%s/patterns/accordion2.xml", src_dir);
  CHECK(mf_pattern_read(path, &p) == 0, "read %s: %s", path, mf_error_last()->msg);
  if (!p) return;
  mf_mesh *m0 = NULL;
  mf_mesh_options_default(&o);
  int e0 = mf_mesh_build(p, &o, &m0, NULL);
  o.layers = 4;
  int e1 = mf_mesh_build(p, &o, &m, &info);
  CHECK(!e0 && !e1 && info.layers == 0 && mf_mesh_n_nodes(m) == mf_mesh_n_nodes(m0),
        "accordion2 (interface size below 2.8 mm / 4): layered %d, %d nodes against %d", info.layers, mf_mesh_n_nodes(m),
        mf_mesh_n_nodes(m0));
  mf_mesh_destroy(&m);
  mf_mesh_destroy(&m0);
  mf_pattern_destroy(&p);
}

int main(int argc, char **argv) {
  if (argc > 1) src_dir = argv[1];
  if (argc > 2) work_dir = argv[2];
  test_geom();
  test_msh_reader();
  test_bad_geometry();
  test_refinement();
  test_meshing();
  test_layers();
  test_roundtrip();
  return TEST_DONE();
}
