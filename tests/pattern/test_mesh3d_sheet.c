/* 3D meshes of sheets (pattern/mesh3d_sheet.c, mf_mesh3d_build_sheet), checked by the test's own
 * geometry (corner coordinates of the straight, extruded wedges; no element kernel):
 *  1. a single-crease flap (20 x 10 mm, crease 2 mm wide, panels 0.5 mm, crease 0.075 mm, a patch
 *     reaching into the crease strip): every region's volume is its analytic area times its
 *     thickness, the crease slab spans exactly (t -+ t_c)/2, each wedge is positively oriented with
 *     its edge and face nodes at their midpoints; the mesh conforms: every element face is outside
 *     or shared by exactly two elements with all 9 (or 6) nodes equal, the outside faces are the
 *     "surface" group and their area is the solid's; the crease/panel bond and the patch/panel
 *     bond have the analytic areas; the node levels follow the layer rule (and its override); the
 *     fixed face's group is its panel's bottom;
 *  2. patterns/miura-sheet.xml (4 x 4): panels + strips partition the sheet (volumes against the
 *     faces' areas), every patch's volume is its polygon's area times its thickness, conformity;
 *  3. refusals: order 1, a face narrower than its crease strips.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_mesh3d.h"
#include "mf_mesh_io.h"
#include "mf_pattern.h"
#include "mf_sheet.h"
#include "mf_sheet_io.h"
#include "test_util.h"

static const int wedge_edges[9][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {0, 3}, {1, 4}, {2, 5}};
static const int wedge_quads[3][4] = {{0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
/* the five faces as node lists (the element's own numbering, VTK_BIQUADRATIC_QUADRATIC_WEDGE) */
static const int faces[5][9] = {{0, 2, 1, 8, 7, 6, -1, -1, -1}, {3, 4, 5, 9, 10, 11, -1, -1, -1},
                                {0, 1, 4, 3, 6, 13, 9, 12, 15}, {1, 2, 5, 4, 7, 14, 10, 13, 16},
                                {2, 0, 3, 5, 8, 12, 11, 14, 17}};

static const double *P(const mf_mesh3d_data *d, int n) { return d->xyz + 3 * (size_t)n; }
static const int *EN(const mf_mesh3d_data *d, int e) { return d->elem_node + 18 * (size_t)e; }

/* a wedge's volume: base area x height (an extruded prism: top over bottom, vertical edges) */
static double wedge_volume(const mf_mesh3d_data *d, int e) {
  const int *q = EN(d, e);
  const double *a = P(d, q[0]), *b = P(d, q[1]), *c = P(d, q[2]);
  double A = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  return A * (P(d, q[3])[2] - a[2]);
}

/* planar polygon area (x, y of the face nodes; faces are planar: horizontal or vertical) */
static double face_area(const mf_mesh3d_data *d, const int *q, int nc) {
  double n[3] = {0, 0, 0};
  for (int i = 0; i < nc; ++i) {
    const double *a = P(d, q[i]), *b = P(d, q[(i + 1) % nc]);
    n[0] += a[1] * b[2] - a[2] * b[1];
    n[1] += a[2] * b[0] - a[0] * b[2];
    n[2] += a[0] * b[1] - a[1] * b[0];
  }
  return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

static double region_volume(const mf_mesh3d_data *d, int r) {
  double V = 0.0;
  for (int e = 0; e < d->n_elements; ++e)
    if (d->elem_region[e] == r) V += wedge_volume(d, e);
  return V;
}

/* orientation, straightness, midside and centre nodes; the worst offset (m) */
static double check_elements(const mf_mesh3d_data *d, double *vmin) {
  double worst = 0.0;
  *vmin = INFINITY;
  for (int e = 0; e < d->n_elements; ++e) {
    const int *q = EN(d, e);
    *vmin = fmin(*vmin, wedge_volume(d, e));
    for (int k = 0; k < 3; ++k)                                       /* top over bottom */
      for (int i = 0; i < 2; ++i) worst = fmax(worst, fabs(P(d, q[3 + k])[i] - P(d, q[k])[i]));
    for (int s = 0; s < 9; ++s)
      for (int i = 0; i < 3; ++i)
        worst = fmax(worst, fabs(P(d, q[6 + s])[i] - 0.5 * (P(d, q[wedge_edges[s][0]])[i] + P(d, q[wedge_edges[s][1]])[i])));
    for (int f = 0; f < 3; ++f)
      for (int i = 0; i < 3; ++i) {
        double c = 0.0;
        for (int k = 0; k < 4; ++k) c += 0.25 * P(d, q[wedge_quads[f][k]])[i];
        worst = fmax(worst, fabs(P(d, q[15 + f])[i] - c));
      }
  }
  return worst;
}

typedef struct { int key[9], n, elem, face; } frec;

static int cmp_frec(const void *a, const void *b) {
  const frec *x = (const frec *)a, *y = (const frec *)b;
  for (int k = 0; k < 9; ++k)
    if (x->key[k] != y->key[k]) return x->key[k] < y->key[k] ? -1 : 1;
  return 0;
}

static int cmp_int(const void *a, const void *b) { return *(const int *)a - *(const int *)b; }

/* every face as the sorted list of ALL its nodes (so that two faces match only when every corner,
 * edge and centre node is shared); counts per multiplicity; bonded areas between region classes
 * (prefix of the region name) returned in bond[3]: crease-panel, mae-panel, crease-crease */
typedef struct { int outside, shared, more, surface; double outside_area, surface_area, bond[3]; } conformity;

static int region_class(const mf_mesh3d_data *d, int e) {
  const char *n = d->region_name[d->elem_region[e]];
  return !strncmp(n, "panel:", 6) ? 0 : !strncmp(n, "crease:", 7) ? 1 : 2;
}

static conformity check_conformity(const mf_mesh3d_data *d, int g_surface) {
  conformity c;
  memset(&c, 0, sizeof c);
  size_t nr = 5 * (size_t)d->n_elements;
  frec *r = calloc(nr, sizeof *r);
  for (int e = 0; e < d->n_elements; ++e)
    for (int k = 0; k < 5; ++k) {
      frec *f = &r[5 * (size_t)e + k];
      f->n = k < 2 ? 6 : 9;
      for (int a = 0; a < 9; ++a) f->key[a] = a < f->n ? EN(d, e)[faces[k][a]] : -1;
      qsort(f->key, (size_t)f->n, sizeof(int), cmp_int);
      f->elem = e;
      f->face = k;
    }
  qsort(r, nr, sizeof *r, cmp_frec);
  for (size_t i = 0; i < nr;) {
    size_t m = i + 1;
    while (m < nr && cmp_frec(&r[i], &r[m]) == 0) ++m;
    int q[4], nc = r[i].n == 6 ? 3 : 4;
    for (int a = 0; a < nc; ++a) q[a] = EN(d, r[i].elem)[faces[r[i].face][a]];
    double A = face_area(d, q, nc);
    if (m - i == 1) { ++c.outside; c.outside_area += A; }
    else if (m - i == 2) {
      ++c.shared;
      int a = region_class(d, r[i].elem), b = region_class(d, r[i + 1].elem);
      if ((a == 0 && b == 1) || (a == 1 && b == 0)) c.bond[0] += A;
      if ((a == 0 && b == 2) || (a == 2 && b == 0)) c.bond[1] += A;
      if (a == 1 && b == 1 && d->elem_region[r[i].elem] != d->elem_region[r[i + 1].elem]) c.bond[2] += A;
    } else ++c.more;
    i = m;
  }
  for (int f = 0; f < d->n_faces; ++f)
    if (d->face_group[f] == g_surface) {
      const int *q = d->face_node + 9 * (size_t)f;
      ++c.surface;
      c.surface_area += face_area(d, q, q[6] < 0 ? 3 : 4);
    }
  free(r);
  return c;
}

static double group_area(const mf_mesh3d_data *d, int g) {
  double A = 0.0;
  for (int f = 0; f < d->n_faces; ++f)
    if (d->face_group[f] == g) {
      const int *q = d->face_node + 9 * (size_t)f;
      A += face_area(d, q, q[6] < 0 ? 3 : 4);
    }
  return A;
}

/* z range of region r's nodes */
static void region_z(const mf_mesh3d_data *d, int r, double *z0, double *z1) {
  *z0 = INFINITY; *z1 = -INFINITY;
  for (int e = 0; e < d->n_elements; ++e)
    if (d->elem_region[e] == r)
      for (int a = 0; a < 18; ++a) { *z0 = fmin(*z0, P(d, EN(d, e)[a])[2]); *z1 = fmax(*z1, P(d, EN(d, e)[a])[2]); }
}

static int distinct_z(const mf_mesh3d_data *d) {
  double *z = malloc(sizeof(double) * (size_t)d->n_nodes);
  int n = 0;
  for (int i = 0; i < d->n_nodes; ++i) z[i] = d->xyz[3 * i + 2];
  for (int i = 0; i < d->n_nodes; ++i) {
    int seen = 0;
    for (int k = 0; k < n && !seen; ++k) seen = fabs(z[k] - z[i]) < 1e-12;
    if (!seen) z[n++] = z[i];
  }
  free(z);
  return n;
}

/* ---------------------------------------------------------------- 1. the flap */

static const char *flap_xml =
    "<?xml version=\"1.0\"?>\n<pattern version=\"1\" name=\"flap\" units=\"mm\">\n"
    "  <material id=\"s\" model=\"neo-hookean\" E=\"1e6\" nu=\"0.45\" density=\"1000\"/>\n"
    "  <material id=\"mae\" model=\"neo-hookean\" E=\"1e6\" nu=\"0.45\" density=\"2000\" remanence=\"1e5\"/>\n"
    "  <sheet thickness=\"0.5\" material=\"s\" crease-width=\"2\">\n"
    "    <vertex id=\"a\" x=\"0\" y=\"0\"/> <vertex id=\"b\" x=\"10\" y=\"0\"/> <vertex id=\"c\" x=\"20\" y=\"0\"/>\n"
    "    <vertex id=\"d\" x=\"20\" y=\"10\"/> <vertex id=\"e\" x=\"10\" y=\"10\"/> <vertex id=\"f\" x=\"0\" y=\"10\"/>\n"
    "    <crease from=\"a\" to=\"b\" assignment=\"B\"/> <crease from=\"b\" to=\"c\" assignment=\"B\"/>\n"
    "    <crease from=\"c\" to=\"d\" assignment=\"B\"/> <crease from=\"d\" to=\"e\" assignment=\"B\"/>\n"
    "    <crease from=\"e\" to=\"f\" assignment=\"B\"/> <crease from=\"f\" to=\"a\" assignment=\"B\"/>\n"
    "    <crease from=\"b\" to=\"e\" assignment=\"V\"/>\n"
    "    <patch points=\"10.5 2 19 2 19 8 10.5 8\" thickness=\"0.3\" material=\"mae\" magnetization=\"1 0 0\"/>\n"
    "    <fix face=\"0\"/>\n"
    "  </sheet>\n  <field direction=\"0 0 1\" sweep=\"0 10 5\"/>\n</pattern>\n";

static mf_pattern *read_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  mf_pattern *p = NULL;
  CHECK(f != NULL, "write %s", path);
  if (!f) return NULL;
  fputs(text, f);
  fclose(f);
  CHECK(mf_pattern_read_any(path, &p) == 0, "read %s: %s", path, mf_error_last()->msg);
  return p;
}

static void test_flap(void) {
  mf_pattern *p = read_text("mesh3d_sheet_flap.xml", flap_xml);
  mf_mesh3d *m = NULL;
  mf_mesh3d_info info;
  if (!p) return;
  const mf_sheet *s = mf_pattern_sheet(p);
  int face0 = mf_sheet_locate_point(s, 5e-3, 5e-3);                   /* the face at x < 10 mm */
  double t0 = mf_clock_seconds();
  int rc = mf_mesh3d_build(p, NULL, &m, &info);
  CHECK(rc == 0 && m, "flap mesh: %s", mf_error_last()->msg);
  if (rc) goto done;
  mf_mesh3d_data d;
  mf_mesh3d_view(m, &d);
  CHECK(d.type == MF_ELEM3_WEDGE18 && d.nodes_per_element == 18 && d.nodes_per_face == 9, "wedge mesh");
  const double t = 0.5e-3, tc = 0.075e-3, tp = 0.3e-3, mm2 = 1e-6;
  /* analytic areas: panels 9 x 10 mm, strip 2 x 10 mm, patch clipped at the strip's edge x = 11 mm */
  char name[32];
  snprintf(name, sizeof name, "panel:%d", face0);
  int rp0 = mf_mesh3d_find_region(m, name), rp1 = mf_mesh3d_find_region(m, face0 ? "panel:0" : "panel:1");
  int rc1 = mf_mesh3d_find_region(m, "crease:1"), rm1 = mf_mesh3d_find_region(m, "mae:1");
  CHECK(rp0 >= 0 && rp1 >= 0 && rc1 >= 0 && rm1 >= 0, "regions panel:0, panel:1, crease:1, mae:1");
  if (rp0 < 0 || rp1 < 0 || rc1 < 0 || rm1 < 0) goto done;
  double ev[4] = {fabs(region_volume(&d, rp0) / (90 * mm2 * t) - 1), fabs(region_volume(&d, rp1) / (90 * mm2 * t) - 1),
                  fabs(region_volume(&d, rc1) / (20 * mm2 * tc) - 1), fabs(region_volume(&d, rm1) / (48 * mm2 * tp) - 1)};
  double z0, z1, zp0, zp1, zm0, zm1, vmin, off = check_elements(&d, &vmin);
  region_z(&d, rc1, &z0, &z1);
  region_z(&d, rp1, &zp0, &zp1);
  region_z(&d, rm1, &zm0, &zm1);
  printf("flap: %d wedges, %d nodes, %d levels, sizes %.3f / %.3f mm, %.2f s; volume / (area x thickness) - 1: "
         "panels %.1e %.1e, crease %.1e, patch %.1e; crease slab z %.6f .. %.6f mm (expected %.6f .. %.6f); smallest "
         "wedge %.3e mm^3; worst midside / straightness offset %.1e mm\n",
         d.n_elements, d.n_nodes, info.levels, info.h * 1e3, info.h_crease * 1e3, mf_clock_seconds() - t0, ev[0], ev[1],
         ev[2], ev[3], z0 * 1e3, z1 * 1e3, 0.5 * (t - tc) * 1e3, 0.5 * (t + tc) * 1e3, vmin * 1e9, off * 1e3);
  for (int k = 0; k < 4; ++k) CHECK(ev[k] < 1e-10, "region volume %d off by %.3g", k, ev[k]);
  CHECK(fabs(z0 - 0.5 * (t - tc)) < 1e-15 && fabs(z1 - 0.5 * (t + tc)) < 1e-15, "crease slab z %g .. %g", z0, z1);
  CHECK(fabs(zp0) < 1e-15 && fabs(zp1 - t) < 1e-15 && fabs(zm0 - t) < 1e-15 && fabs(zm1 - t - tp) < 1e-15,
        "panel z %g .. %g, patch %g .. %g", zp0, zp1, zm0, zm1);
  CHECK(vmin > 0, "every wedge positively oriented (smallest %g)", vmin);
  CHECK(off < 1e-15, "straight wedges, nodes at midpoints: %g", off);
  /* the layer rule: slab bounds 0, 0.2125, 0.2875, 0.5, 0.8 mm; t / layers = 0.25 mm: 1 + 1 + 1 + 2 layers */
  CHECK(info.levels == 11 && distinct_z(&d) == 11, "levels %d (%d distinct z), expected 11", info.levels, distinct_z(&d));
  /* conformity and the bonds */
  conformity c = check_conformity(&d, mf_mesh3d_find_group(m, "surface"));
  double A_out = (180 + 132 + 48 + 28 * 0.3 + 40 + 2 * 10 * (0.5 - 0.075) + 28 * 0.5 * 2 + 2 * 2 * 0.075) * mm2;
  printf("flap conformity: %d outside faces (%d in \"surface\"), %d shared, %d by more; outside area %.6f mm^2 (solid "
         "%.6f), crease-panel bond %.6f mm^2 (2 x 10 x 0.075 = 1.5), patch-panel bond %.6f mm^2 (48)\n",
         c.outside, c.surface, c.shared, c.more, c.outside_area / mm2, A_out / mm2, c.bond[0] / mm2, c.bond[1] / mm2);
  CHECK(c.more == 0 && c.outside == c.surface, "faces: %d outside vs %d surface, %d by more", c.outside, c.surface, c.more);
  CHECK(fabs(c.outside_area / A_out - 1) < 1e-10 && fabs(c.surface_area / A_out - 1) < 1e-10,
        "outside area %.9g, surface %.9g vs %.9g", c.outside_area, c.surface_area, A_out);
  CHECK(fabs(c.bond[0] / (1.5 * mm2) - 1) < 1e-10, "crease-panel bond %.9g mm^2", c.bond[0] / mm2);
  CHECK(fabs(c.bond[1] / (48 * mm2) - 1) < 1e-10, "patch-panel bond %.9g mm^2", c.bond[1] / mm2);
  int gfix = mf_mesh3d_find_group(m, "fix:face:0"), gsup = mf_mesh3d_find_group(m, "support");
  CHECK(gfix >= 0 && gsup >= 0 && fabs(group_area(&d, gfix) / (90 * mm2) - 1) < 1e-10,
        "fix:face:0 is the bottom of panel 0 (%g mm^2)", gfix >= 0 ? group_area(&d, gfix) / mm2 : 0.0);
  /* in-plane sizes: the crease's triangles near h_crease = w / 4 = 0.5 mm */
  {
    double sum = 0.0, lmax = 0.0;
    int n = 0;
    for (int e = 0; e < d.n_elements; ++e)
      if (d.elem_region[e] == rc1)
        for (int k = 0; k < 3; ++k) {
          const double *a = P(&d, EN(&d, e)[k]), *b = P(&d, EN(&d, e)[(k + 1) % 3]);
          double l = hypot(b[0] - a[0], b[1] - a[1]);
          sum += l; lmax = fmax(lmax, l); ++n;
        }
    printf("flap crease triangles: mean edge %.3f mm, longest %.3f mm (h_crease %.3f mm)\n", sum / n * 1e3, lmax * 1e3,
           info.h_crease * 1e3);
    CHECK(info.h_crease == 0.5e-3 && sum / n < 1.5 * info.h_crease && sum / n > 0.5 * info.h_crease,
          "crease edges %g vs %g", sum / n, info.h_crease);
  }
  /* the override: 4 layers per panel thickness -> 2 + 1 + 2 + 3 layers, 17 levels */
  {
    mf_mesh3d *m4 = NULL;
    mf_mesh3d_options o;
    mf_mesh3d_info i4;
    mf_mesh3d_options_default(&o);
    o.layers = 4;
    o.h = 2e-3;
    CHECK(mf_mesh3d_build(p, &o, &m4, &i4) == 0, "flap, 4 layers: %s", mf_error_last()->msg);
    if (m4) {
      mf_mesh3d_data d4;
      mf_mesh3d_view(m4, &d4);
      conformity c4 = check_conformity(&d4, mf_mesh3d_find_group(m4, "surface"));
      printf("flap, layers 4, h 2 mm: %d levels, %d wedges; crease-panel bond %.6f mm^2, outside area %.6f mm^2\n",
             i4.levels, d4.n_elements, c4.bond[0] / mm2, c4.outside_area / mm2);
      CHECK(i4.levels == 17 && distinct_z(&d4) == 17 && i4.h == 2e-3, "levels %d, h %g", i4.levels, i4.h);
      CHECK(c4.more == 0 && fabs(c4.bond[0] / (1.5 * mm2) - 1) < 1e-10 && fabs(c4.outside_area / A_out - 1) < 1e-10,
            "4 layers: conformity");
      mf_mesh3d_destroy(&m4);
    }
  }
  /* the VTU: every cell VTK_BIQUADRATIC_QUADRATIC_WEDGE */
  CHECK(mf_mesh3d_write_vtu(m, "mesh3d_sheet_flap.vtu") == 0, "vtu: %s", mf_error_last()->msg);
done:
  mf_mesh3d_destroy(&m);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- 2. Miura */

static void test_miura(const char *src) {
  char path[4096];
  mf_pattern *p = NULL;
  mf_mesh3d *m = NULL;
  mf_mesh3d_info info;
  snprintf(path, sizeof path, "%s/patterns/miura-sheet.xml", src);
  CHECK(mf_pattern_read_any(path, &p) == 0, "read %s: %s", path, mf_error_last()->msg);
  if (!p) return;
  const mf_sheet *s = mf_pattern_sheet(p);
  double t0 = mf_clock_seconds();
  CHECK(mf_mesh3d_build(p, NULL, &m, &info) == 0, "miura mesh: %s", mf_error_last()->msg);
  if (!m) goto done;
  mf_mesh3d_data d;
  mf_mesh3d_view(m, &d);
  double t = mf_sheet_thickness(s), A_sheet = 0.0, A_panels = 0.0, A_strips = 0.0, ep = 0.0, vmin;
  for (int f = 0; f < mf_sheet_n_faces(s); ++f) {
    double A;
    mf_sheet_face_area(s, f, &A, NULL);
    A_sheet += A;
  }
  for (int r = 0; r < d.n_regions; ++r) {
    const char *n = d.region_name[r];
    double V = region_volume(&d, r);
    if (!strncmp(n, "panel:", 6)) A_panels += V / t;
    else if (!strncmp(n, "crease:", 7)) {
      int k = atoi(n + 7);
      A_strips += V / mf_sheet_edge_thickness(s, mf_sheet_crease_edge(s, k));
    } else {                                                          /* the patches lie inside their shrunk panels */
      const mf_sheet_patch *q = mf_sheet_patch_get(s, atoi(n + 4) - 1);
      double A = 0.0;
      for (int i = 0; i < q->n; ++i) {
        const double *a = q->xy[i], *b = q->xy[(i + 1) % q->n];
        A += 0.5 * (a[0] * b[1] - a[1] * b[0]);
      }
      ep = fmax(ep, fabs(V / (fabs(A) * q->thickness) - 1));
    }
  }
  double off = check_elements(&d, &vmin), epart = fabs((A_panels + A_strips) / A_sheet - 1);
  conformity c = check_conformity(&d, mf_mesh3d_find_group(m, "surface"));
  printf("miura 4x4: %d wedges, %d nodes (%ld DoFs), %d levels, %.2f s; (panels + strips) / faces' area - 1 = %.1e "
         "(strips %.3f mm^2 of %.3f); patches' volume vs polygon x thickness %.1e; smallest wedge %.3e mm^3; offsets "
         "%.1e mm; %d outside = %d surface, %d shared, %d by more, crease-panel bond %.4f mm^2, crease-crease %.4f mm^2\n",
         d.n_elements, d.n_nodes, 3L * d.n_nodes, info.levels, mf_clock_seconds() - t0, epart, A_strips * 1e6,
         A_sheet * 1e6, ep, vmin * 1e9, off * 1e3, c.outside, c.surface, c.shared, c.more, c.bond[0] * 1e6, c.bond[2] * 1e6);
  CHECK(epart < 1e-10, "panels and strips partition the sheet: %.3g", epart);
  CHECK(ep < 1e-10, "patch volumes: %.3g", ep);
  CHECK(vmin > 0 && off < 1e-15, "orientation %g, straightness %g", vmin, off);
  CHECK(c.more == 0 && c.outside == c.surface && fabs(c.outside_area / c.surface_area - 1) < 1e-12, "conformity");
  CHECK(c.bond[0] > 0 && c.bond[2] > 0, "creases bonded to panels and to each other at the vertices");
  CHECK(mf_mesh3d_find_group(m, "support") >= 0 && mf_mesh3d_find_group(m, "fix:vertex:v0_0") >= 0, "support groups");
done:
  mf_mesh3d_destroy(&m);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- 3. refusals */

static void test_refusals(const char *src) {
  char path[4096];
  mf_pattern *p = NULL;
  mf_mesh3d *m = NULL;
  mf_mesh3d_options o;
  snprintf(path, sizeof path, "%s/patterns/miura-sheet.xml", src);
  CHECK(mf_pattern_read_any(path, &p) == 0, "read %s", path);
  if (p) {
    mf_mesh3d_options_default(&o);
    o.order = 1;
    CHECK(mf_mesh3d_build(p, &o, &m, NULL) == MF_ERR_USAGE && !m, "order 1 refused for a sheet: %s", mf_error_last()->msg);
    mf_pattern_destroy(&p);
  }
  /* the accordion as a sheet: its clamp face is exactly the half-strip of its first crease */
  snprintf(path, sizeof path, "%s/patterns/accordion4-sheet.xml", src);
  CHECK(mf_pattern_read_any(path, &p) == 0, "read %s", path);
  if (p) {
    int rc = mf_mesh3d_build(p, NULL, &m, NULL);
    CHECK(rc == MF_ERR_INPUT && !m && strstr(mf_error_last()->msg, "no wider than the half-strips"), "rc %d: %s", rc,
          mf_error_last()->msg);
    mf_pattern_destroy(&p);
  }
  mf_error_clear();
}

int main(int argc, char **argv) {
  const char *src = argc > 1 ? argv[1] : ".";
  test_flap();
  test_miura(src);
  test_refusals(src);
  return TEST_DONE();
}
