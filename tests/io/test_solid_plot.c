/* The picture of 3D FE states (io/solid_plot.c, `simulate --engine fe --dim 3 --plot`): a short
 * clamped rod (L/h = 8, one layer of 10-node tetrahedra) magnetized along +x in a field along +y,
 * straight at B = 0 and bent up at Lambda = 12 M B L^2 / (E h^2) = 1. Checked: PNG and SVG written
 * (signature, <svg), the key (one direction, +x), the marks (clamp, scale bar; gravity only when it
 * acts), the key of two patches, the surface drawn (its area the box's 2 (L h + L w + h w)), states on two
 * meshes refused, each allocation failing in turn cleanly, and in
 * the pixels read back: the rod is drawn, level at B = 0 and with its tip above the clamp's level
 * when bent, by the rise the solved tip gives in the view (x at full length, y at cos 30 deg).
 * The PNGs are left in the output folder to be looked at.
 * A sheet (`sheet`): the single-crease flap meshed in 18-node wedges (mf_mesh3d_build_sheet), its
 * fields filled by hand (the flap folded down by 60 degrees: the crease strip bent to an arc, the
 * rest rotated rigidly; regions panel 0, crease -k, patch i; panel 0's bottom fixed). Checked: the
 * outer surface the picture draws (triangles, quadrilaterals, area) against the mesh's "surface"
 * group and the area by hand; the VTU read back by libxml2 (counts, every cell of type 32,
 * offsets); PNG and SVG written, the key, the marks (support, no clamp; gravity when it acts), a
 * 12-node element refused; the patch's pixels folded / flat against the ratio of its box's
 * projected areas in the documented view, also with the flap mirrored in y (wedges of the other
 * orientation); each allocation failing in turn cleanly.
 * Usage: test_solid_plot OUT_DIR [strip|sheet]   (default both)
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <cairo.h>
#include <libxml/parser.h>
#include <libxml/tree.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "build_pattern.h"
#include "mf_engine.h"
#include "mf_fe_io.h"
#include "mf_mesh3d.h"
#include "mf_sheet_io.h"
#include "plot_util.h"
#include "test_util.h"

static int file_starts(const char *path, const char *sig, size_t n, const char *contains) {
  FILE *f = fopen(path, "rb");
  char buf[4096];
  if (!f) return 0;
  size_t got = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[got] = 0;
  if (sig && (got < n || memcmp(buf, sig, n) != 0)) return 0;
  return contains ? strstr(buf, contains) != NULL : 1;
}

/* The rod's pixels in a one-panel picture: below the title and key rows, reddish (the colour of M
 * along +x, shaded). The mean device y of those in the leftmost and rightmost tenth of their x
 * extent; returns the count. */
typedef struct { int n; double x0, x1, y_left, y_right; } rod_pixels;

static int is_rod(const unsigned char *p) {                   /* cairo ARGB32: B G R A in memory (little endian) */
  double b = p[0] / 255.0, g = p[1] / 255.0, r = p[2] / 255.0;
  return r - fmax(g, b) > 0.15;
}

static rod_pixels find_rod(const char *png) {
  rod_pixels rp = {0, INFINITY, -INFINITY, 0, 0};
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) { cairo_surface_destroy(s); return rp; }
  cairo_surface_flush(s);
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s), st = cairo_image_surface_get_stride(s);
  const unsigned char *d = cairo_image_surface_get_data(s);
  for (int y = 100; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (is_rod(d + (size_t)y * st + 4 * x)) { rp.n++; rp.x0 = fmin(rp.x0, x); rp.x1 = fmax(rp.x1, x); }
  double band = 0.1 * (rp.x1 - rp.x0), sl = 0, sr = 0, nl = 0, nr = 0;
  for (int y = 100; rp.n && y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!is_rod(d + (size_t)y * st + 4 * x)) continue;
      if (x <= rp.x0 + band) { sl += y; nl += 1; }
      if (x >= rp.x1 - band) { sr += y; nr += 1; }
    }
  rp.y_left = nl > 0 ? sl / nl : NAN;
  rp.y_right = nr > 0 ? sr / nr : NAN;
  cairo_surface_destroy(s);
  return rp;
}

/* The rise of the rod in the view from its deformed nodes: (mean w of the nodes in the rightmost
 * tenth of their u extent - the leftmost tenth's) / the u extent, u = x, w = y cos 30 - z sin 30. */
static double node_rise(const mf_model *m, const mf_result *r, int row) {
  mf_fe3d_fields f;
  memset(&f, 0, sizeof f);
  if (mf_model_fields3d(m, r, row, &f)) return NAN;
  double c = cos(30.0 * MF_PI / 180.0), s = sin(30.0 * MF_PI / 180.0), u0 = INFINITY, u1 = -INFINITY;
  for (int i = 0; i < f.n_nodes; ++i) { double u = f.xyz[3 * i] + f.u[3 * i]; u0 = fmin(u0, u); u1 = fmax(u1, u); }
  double band = 0.1 * (u1 - u0), sl = 0, sr = 0, nl = 0, nr = 0;
  for (int i = 0; i < f.n_nodes; ++i) {
    const double *X = f.xyz + 3 * i, *U = f.u + 3 * i;
    double u = X[0] + U[0], w = (X[1] + U[1]) * c - (X[2] + U[2]) * s;
    if (u <= u0 + band) { sl += w; nl += 1; }
    if (u >= u1 - band) { sr += w; nr += 1; }
  }
  mf_fe3d_fields_free(&f);
  return (sr / nr - sl / nl) / (u1 - u0);
}

/* ================================================================ a sheet in 18-node wedges */

/* A single-crease flap (20 x 10 mm, crease x = 10 mm, 2 mm wide, t = 0.5 mm, t_c = 0.075 mm; a
 * 0.3 mm patch M along +x on the flap, clipped to x >= 11 mm by the strip; panel 0 fixed): the mesh
 * of tests/pattern/test_mesh3d_sheet.c, whose outside area is 445.2 mm^2 by hand. */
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
    "    <crease from=\"b\" to=\"e\" assignment=\"M\"/>\n"
    "    <patch points=\"10.5 2 19 2 19 8 10.5 8\" thickness=\"0.3\" material=\"mae\" magnetization=\"1 0 0\"/>\n"
    "    <fix face=\"0\"/>\n"
    "  </sheet>\n  <field direction=\"0 0 1\" sweep=\"0 10 5\"/>\n</pattern>\n";

#define FLAP_X0 9e-3      /* the crease strip, m */
#define FLAP_W 2e-3
#define FLAP_T 0.5e-3

/* The flap folded by theta (rad, negative: down, about the crease line y at x = 10 mm on the
 * mid-surface): the strip bent to a circular arc of its mid-surface, the rest beyond x = 11 mm the
 * rigid rotation that continues it; x [3] to X [3]; R [9] the flap's rotation when x is beyond. */
static void flap_fold(const double *x, double theta, double *X) {
  double zm = 0.5 * FLAP_T, s = fmin(x[0], FLAP_X0 + FLAP_W) - FLAP_X0;
  if (s <= 0 || theta == 0.0) { memcpy(X, x, 3 * sizeof *X); return; }
  double R = FLAP_W / theta, phi = theta * s / FLAP_W, beyond = fmax(0.0, x[0] - FLAP_X0 - FLAP_W);
  X[0] = FLAP_X0 + R * sin(phi) - (x[2] - zm) * sin(phi) + beyond * cos(theta);
  X[1] = x[1];
  X[2] = zm + R * (1 - cos(phi)) + (x[2] - zm) * cos(phi) + beyond * sin(theta);
}

/* The fields of the flap's mesh m by hand: the reference from the mesh, u by flap_fold, regions
 * panel:<f> -> 0, crease:<k> -> -k, mae:<i> -> i, the patch's M (+x) turned with the flap, panel
 * 0's bottom ("fix:face:0") fixed. */
static int flap_fields(const mf_mesh3d *m, double theta, mf_fe3d_fields *f) {
  mf_mesh3d_data d;
  mf_mesh3d_view(m, &d);
  memset(f, 0, sizeof *f);
  int nn = d.n_nodes, ne = d.n_elements, gfix = mf_mesh3d_find_group(m, "fix:face:0");
  f->n_nodes = nn; f->n_elements = ne; f->nodes_per_element = 18; f->sheet = 1;
  f->xyz = mf_calloc(3 * (size_t)nn, sizeof(double)); f->u = mf_calloc(3 * (size_t)nn, sizeof(double));
  f->conn = mf_calloc(18 * (size_t)ne, sizeof(int)); f->region = mf_calloc((size_t)ne, sizeof(int));
  f->sigma = mf_calloc(9 * (size_t)ne, sizeof(double)); f->mref = mf_calloc(3 * (size_t)ne, sizeof(double));
  f->mdir = mf_calloc(3 * (size_t)ne, sizeof(double)); f->fixed = mf_calloc((size_t)nn, sizeof(int));
  if (!f->xyz || !f->u || !f->conn || !f->region || !f->sigma || !f->mref || !f->mdir || !f->fixed || gfix < 0 ||
      d.type != MF_ELEM3_WEDGE18)
    return -1;
  memcpy(f->xyz, d.xyz, 3 * (size_t)nn * sizeof(double));
  memcpy(f->conn, d.elem_node, 18 * (size_t)ne * sizeof(int));
  for (int i = 0; i < nn; ++i) {
    double X[3];
    flap_fold(d.xyz + 3 * i, theta, X);
    for (int k = 0; k < 3; ++k) f->u[3 * i + k] = X[k] - d.xyz[3 * i + k];
  }
  for (int e = 0; e < ne; ++e) {
    const char *n = d.region_name[d.elem_region[e]];
    f->region[e] = !strncmp(n, "panel:", 6) ? 0 : !strncmp(n, "crease:", 7) ? -atoi(n + 7) : atoi(n + 4);
    if (strncmp(n, "mae:", 4)) continue;
    f->mref[3 * e] = 1.0;
    f->mdir[3 * e] = cos(theta); f->mdir[3 * e + 2] = sin(theta);   /* the patch lies beyond the strip */
  }
  for (int q = 0; q < d.n_faces; ++q)
    if (d.face_group[q] == gfix)
      for (int a = 0; a < 9; ++a)
        if (d.face_node[9 * (size_t)q + a] >= 0) f->fixed[d.face_node[9 * (size_t)q + a]] = 1;
  f->field_dir[2] = 1.0;
  f->B = 5e-3;
  return 0;
}

/* the surface group of the mesh: counts of its triangles and quadrilaterals, its area (plane
 * polygons of the corners; the wedges are straight) */
static void group_surface(const mf_mesh3d *m, int *nt, int *nq, double *A) {
  mf_mesh3d_data d;
  mf_mesh3d_view(m, &d);
  int g = mf_mesh3d_find_group(m, "surface");
  *nt = *nq = 0;
  *A = 0.0;
  for (int q = 0; q < d.n_faces; ++q) {
    if (d.face_group[q] != g) continue;
    const int *c = d.face_node + 9 * (size_t)q;
    int nc = c[6] < 0 ? 3 : 4;
    double n[3] = {0, 0, 0};
    for (int i = 0; i < nc; ++i) {
      const double *a = d.xyz + 3 * c[i], *b = d.xyz + 3 * c[(i + 1) % nc];
      n[0] += a[1] * b[2] - a[2] * b[1]; n[1] += a[2] * b[0] - a[0] * b[2]; n[2] += a[0] * b[1] - a[1] * b[0];
    }
    *A += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (nc == 3) ++*nt; else ++*nq;
  }
}

/* The VTU read back by libxml2 (well-formed XML): the piece's counts, the cells' types (how many
 * 32), the connectivity's length and the last offset. */
typedef struct { int points, cells, n_type32, n_other, n_conn, last_offset, parsed; } vtu_counts;

/* the integers of a text: how many, the last, how many equal want */
static void count_ints(const char *p, int *count, int *last, int want, int *n_want) {
  *count = 0;
  for (;;) {
    char *end;
    long v = strtol(p, &end, 10);
    if (end == p) break;
    ++*count;
    if (last) *last = (int)v;
    if (n_want && v == want) ++*n_want;
    p = end;
  }
}

static void vtu_walk(xmlNode *n, vtu_counts *c) {
  for (; n; n = n->next) {
    if (n->type != XML_ELEMENT_NODE) continue;
    xmlChar *a = xmlGetProp(n, (const xmlChar *)"Name");
    if (!strcmp((const char *)n->name, "Piece")) {
      xmlChar *np = xmlGetProp(n, (const xmlChar *)"NumberOfPoints"), *nc = xmlGetProp(n, (const xmlChar *)"NumberOfCells");
      c->points = np ? atoi((const char *)np) : -1;
      c->cells = nc ? atoi((const char *)nc) : -1;
      xmlFree(np);
      xmlFree(nc);
    } else if (a && !strcmp((const char *)n->name, "DataArray")) {
      xmlChar *t = xmlNodeGetContent(n);
      int cnt = 0, last = 0;
      if (!strcmp((const char *)a, "types")) {
        count_ints((const char *)t, &cnt, NULL, 32, &c->n_type32);
        c->n_other = cnt - c->n_type32;
      }
      if (!strcmp((const char *)a, "connectivity")) count_ints((const char *)t, &c->n_conn, NULL, 0, NULL);
      if (!strcmp((const char *)a, "offsets")) { count_ints((const char *)t, &cnt, &last, 0, NULL); c->last_offset = last; }
      xmlFree(t);
    }
    xmlFree(a);
    vtu_walk(n->children, c);
  }
}

static vtu_counts read_vtu(const char *path) {
  vtu_counts c;
  memset(&c, 0, sizeof c);
  c.points = c.cells = -1;
  xmlDoc *doc = xmlReadFile(path, NULL, XML_PARSE_NONET);
  xmlNode *root = doc ? xmlDocGetRootElement(doc) : NULL;
  c.parsed = root && !strcmp((const char *)root->name, "VTKFile");
  if (root) vtu_walk(root, &c);
  xmlFreeDoc(doc);
  return c;
}

/* reddish pixels (the patch, M along +x) of a picture, split in two by the larger of the splits
 * at the middle column and the middle of the panel rows: the counts in the first and the second
 * state's panel */
static void patch_pixels(const char *png, long count[2]) {
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  long cx[2] = {0, 0}, cy[2] = {0, 0};
  count[0] = count[1] = 0;
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) { cairo_surface_destroy(s); return; }
  cairo_surface_flush(s);
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s), st = cairo_image_surface_get_stride(s);
  const unsigned char *d = cairo_image_surface_get_data(s);
  for (int y = 100; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (is_rod(d + (size_t)y * st + 4 * x)) { cx[x >= w / 2]++; cy[y >= (h + 96) / 2]++; }
  int by_x = (cx[0] < cx[1] ? cx[0] : cx[1]) > (cy[0] < cy[1] ? cy[0] : cy[1]);
  count[0] = by_x ? cx[0] : cy[0];
  count[1] = by_x ? cx[1] : cy[1];
  cairo_surface_destroy(s);
}

/* The patch's projected area (m^2) in the view looking along ed: a convex box (8 x 6 x 0.3 mm,
 * its bottom bonded) turned by theta about y, the sum of A max(0, n . ed) over its faces. */
static double patch_projected(double theta, const double ed[3]) {
  const double a = 8e-3, b = 6e-3, h = 0.3e-3;
  const double n[5][3] = {{-sin(theta), 0, cos(theta)}, {cos(theta), 0, sin(theta)}, {-cos(theta), 0, -sin(theta)},
                          {0, 1, 0}, {0, -1, 0}};
  const double A[5] = {a * b, b * h, b * h, a * h, a * h};
  double P = 0.0;
  for (int i = 0; i < 5; ++i) P += A[i] * fmax(0.0, n[i][0] * ed[0] + n[i][1] * ed[1] + n[i][2] * ed[2]);
  return P;
}

static void test_sheet(const char *out) {
  char xml[4096], vtu[4096], png[4096], svg[4096];
  mf_pattern *p = NULL;
  mf_mesh3d *m = NULL;
  mf_fe3d_fields f[2];
  const double theta = -60.0 * MF_PI / 180.0, mm2 = 1e-6;
  memset(f, 0, sizeof f);
  snprintf(xml, sizeof xml, "%s/solid_flap.xml", out);
  FILE *q = fopen(xml, "w");
  CHECK(q != NULL, "write %s", xml);
  if (!q) return;
  fputs(flap_xml, q);
  fclose(q);
  CHECK(mf_pattern_read_any(xml, &p) == 0, "read %s: %s", xml, mf_error_last()->msg);
  if (!p) return;
  double t0 = mf_clock_seconds();
  CHECK(mf_mesh3d_build_sheet(p, NULL, &m, NULL) == 0, "flap mesh: %s", mf_error_last()->msg);
  if (!m) goto done;
  CHECK(flap_fields(m, 0.0, &f[0]) == 0 && flap_fields(m, theta, &f[1]) == 0, "flap fields");
  if (!f[1].fixed) goto done;
  int nfix = 0, ncrease = 0;
  for (int i = 0; i < f[0].n_nodes; ++i) nfix += f[0].fixed[i];
  for (int e = 0; e < f[0].n_elements; ++e) ncrease += f[0].region[e] < 0;
  printf("flap: %d wedges, %d nodes (%d fixed), %d in the crease strip; mesh %.2f s\n", f[0].n_elements,
         f[0].n_nodes, nfix, ncrease, mf_clock_seconds() - t0);
  CHECK(nfix > 0 && ncrease > 0, "fixed nodes %d, crease wedges %d", nfix, ncrease);
  /* the outer surface the picture draws against the mesh's "surface" group and the hand count */
  {
    int nt = 0, nq = 0, gt = 0, gq = 0;
    double A = 0, gA = 0;
    double A_hand = (180 + 132 + 48 + 28 * 0.3 + 40 + 2 * 10 * (0.5 - 0.075) + 28 * 0.5 * 2 + 2 * 2 * 0.075) * mm2;
    CHECK(mf_plot_fe3d_surface(&f[0], &nt, &nq, &A) == 0, "surface: %s", mf_error_last()->msg);
    group_surface(m, &gt, &gq, &gA);
    printf("flap surface: %d TRI6 + %d QUAD9 faces, %.9f mm^2; the mesh's \"surface\" group %d + %d, %.9f mm^2; by "
           "hand %.6f mm^2\n", nt, nq, A / mm2, gt, gq, gA / mm2, A_hand / mm2);
    CHECK(nt == gt && nq == gq, "boundary faces %d + %d vs the surface group's %d + %d", nt, nq, gt, gq);
    CHECK(fabs(A / gA - 1) < 1e-12 && fabs(A / A_hand - 1) < 1e-10, "area %.12g vs group %.12g, hand %.12g", A, gA, A_hand);
  }
  /* the VTU of the folded state read back */
  snprintf(vtu, sizeof vtu, "%s/solid_flap.vtu", out);
  CHECK(mf_fe3d_write_vtu(&f[1], vtu) == 0, "vtu: %s", mf_error_last()->msg);
  vtu_counts vc = read_vtu(vtu);
  printf("flap VTU (parsed by libxml2: %s): %d points, %d cells, %d of type 32 (%d other), %d connectivity "
         "entries, last offset %d\n",
         vc.parsed ? "yes" : "no", vc.points, vc.cells, vc.n_type32, vc.n_other, vc.n_conn, vc.last_offset);
  CHECK(vc.points == f[1].n_nodes && vc.cells == f[1].n_elements && vc.n_type32 == vc.cells && vc.n_other == 0 &&
        vc.n_conn == 18 * vc.cells && vc.last_offset == 18 * vc.cells && vc.parsed, "VTU read back");
  f[1].nodes_per_element = 12;
  CHECK(mf_fe3d_write_vtu(&f[1], vtu) == MF_ERR_USAGE && strstr(mf_error_last()->msg, "12 nodes per element"),
        "12 nodes per element refused: %s", mf_error_last()->msg);
  CHECK(mf_plot_fe3d(&f[1], 1, "flap", "solid_flap_bad.png") == MF_ERR_USAGE, "12 nodes per element: picture refused");
  f[1].nodes_per_element = 18;
  /* the pictures: flat and folded on one scale */
  snprintf(png, sizeof png, "%s/solid_flap.png", out);
  snprintf(svg, sizeof svg, "%s/solid_flap.svg", out);
  mf_plot_notes_reset();
  t0 = mf_clock_seconds();
  CHECK(mf_plot_fe3d(f, 2, "flap, flat and folded by hand", png) == 0, "flap PNG: %s", mf_error_last()->msg);
  double tp = mf_clock_seconds() - t0, key[16];
  int nk = mf_plot_last_key(key, 8);
  CHECK(file_starts(png, "\x89PNG\r\n\x1a\n", 8, NULL), "%s is not a PNG", png);
  CHECK(nk == 1 && key[0] > 0.999, "flap key: %d directions, expected +x", nk);
  CHECK(strstr(mf_plot_notes(), "support") && strstr(mf_plot_notes(), "scale bar") && !strstr(mf_plot_notes(), "clamp"),
        "flap marks: %s", mf_plot_notes());
  CHECK(mf_plot_fe3d(f, 2, "flap", svg) == 0 && file_starts(svg, NULL, 0, "<svg"), "flap SVG: %s", mf_error_last()->msg);
  /* the patch's pixels: folded / flat against the box's projected areas in the documented view
   * (azimuth -60, elevation 32 degrees). Budget: its dark edges (1.3 px over a perimeter of about
   * 30 mm at about 24 px/mm, 5 % of it, nearly alike in both states) and the arrow over it (1.5 %) */
  long px[2];
  patch_pixels(png, px);
  double az = -60.0 * MF_PI / 180.0, el = 32.0 * MF_PI / 180.0;
  double ed[3] = {cos(el) * cos(az), cos(el) * sin(az), sin(el)};
  double want = patch_projected(theta, ed) / patch_projected(0.0, ed), got = (double)px[1] / (double)px[0];
  printf("flap picture (%.2f s): patch pixels flat %ld, folded %ld: ratio %.4f (the box's projected areas: %.4f); marks "
         "\"%s\"\n", tp, px[0], px[1], got, want, mf_plot_notes());
  CHECK(px[0] > 2000 && px[1] > 2000, "patch pixels %ld, %ld", px[0], px[1]);
  CHECK(fabs(got / want - 1) < 0.05, "patch pixels folded / flat %.4f, projected areas %.4f", got, want);
  /* gravity (along -z) marked when it acts */
  f[1].gravity[2] = -9.81;
  snprintf(png, sizeof png, "%s/solid_flap_g.png", out);
  mf_plot_notes_reset();
  CHECK(mf_plot_fe3d(&f[1], 1, "flap with g", png) == 0 && strstr(mf_plot_notes(), "gravity"), "flap gravity: %s",
        mf_plot_notes());
  f[1].gravity[2] = 0.0;
  /* the flap mirrored in y (every wedge then of the other orientation, its faces turned outwards
   * by the picture): the same projected areas in the mirrored view, so the same ratio */
  {
    long pm[2];
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < f[k].n_nodes; ++i) f[k].xyz[3 * i + 1] = -f[k].xyz[3 * i + 1];
    double edm[3] = {ed[0], -ed[1], ed[2]}, wm = patch_projected(theta, edm) / patch_projected(0.0, edm), gm;
    snprintf(png, sizeof png, "%s/solid_flap_mirror.png", out);
    CHECK(mf_plot_fe3d(f, 2, "flap mirrored in y", png) == 0, "mirrored flap: %s", mf_error_last()->msg);
    patch_pixels(png, pm);
    gm = (double)pm[1] / (double)pm[0];
    printf("flap mirrored in y: patch pixels flat %ld, folded %ld: ratio %.4f (projected areas %.4f)\n", pm[0], pm[1],
           gm, wm);
    CHECK(pm[0] > 2000 && pm[1] > 2000 && fabs(gm / wm - 1) < 0.05, "mirrored: pixels %ld, %ld, ratio %.4f vs %.4f",
          pm[0], pm[1], gm, wm);
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < f[k].n_nodes; ++i) f[k].xyz[3 * i + 1] = -f[k].xyz[3 * i + 1];
  }
  /* each allocation of the sheet's picture failing in turn: MF_ERR_MEMORY, nothing leaked, no file */
  {
    long live = mf_alloc_live();
    int n = 1, e = 0, clean = 1;
    snprintf(png, sizeof png, "%s/solid_flap_fault.png", out);
    for (; n < 100; ++n) {
      remove(png);
      mf_alloc_fail_after(n);
      e = mf_plot_fe3d(f, 1, "faults", png);
      mf_alloc_fail_after(0);
      if (!e) break;
      FILE *r = fopen(png, "rb");
      if (e != MF_ERR_MEMORY || mf_alloc_live() != live || r) clean = 0;
      if (r) fclose(r);
    }
    printf("flap picture, allocation failures: %d allocations, each refused in turn: %s\n", n - 1,
           clean ? "clean" : "NOT clean");
    CHECK(!e && n > 1 && clean, "allocation failures: %d, clean %d, last %s", n - 1, clean, mf_error_name(e));
  }
done:
  mf_fe3d_fields_free(&f[0]);
  mf_fe3d_fields_free(&f[1]);
  mf_mesh3d_destroy(&m);
  mf_pattern_destroy(&p);
}

static void test_strip(const char *out) {
  double L = 8e-3, h = 1e-3, w = 2e-3, E = 9e5, M = 1e5, md[2] = {1, 0}, fd[2] = {0, 1};
  char png[4096], svg[4096], one[2][4096];
  mf_pattern *p = build_bare_strip(MF_MAT_NEO_HOOKEAN, E, 0.3, M, md, L, h, w, fd);
  mf_model *m = NULL;
  mf_result *r = NULL;
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;
  o.dim = 3;
  o.fe_layers = 1;
  double B[2] = {0.0, E * h * h / (12.0 * M * L * L)};          /* Lambda = 0, 1 */
  int rc = p ? mf_model_create(p, &o, &m) : -1;
  CHECK(rc == 0, "create: %s", mf_error_last()->msg);
  if (rc == 0) rc = mf_model_solve(m, B, 2, NULL, NULL, &r);
  CHECK(rc == 0 && r && r->n_rows == 2, "solve: %s", mf_error_last()->msg);
  if (rc || !r || r->n_rows != 2) goto done;
  int rows[2] = {0, 1};
  snprintf(png, sizeof png, "%s/solid_rod.png", out);
  snprintf(svg, sizeof svg, "%s/solid_rod.svg", out);
  mf_plot_notes_reset();
  CHECK(mf_plot_fe3d_rows(m, r, rows, 2, "rod L/h = 8", png) == 0, "PNG: %s", mf_error_last()->msg);
  double key[16];
  int nk = mf_plot_last_key(key, 8);
  printf("two panels: key of %d direction(s), marks \"%s\"\n", nk, mf_plot_notes());
  CHECK(nk == 1 && key[0] > 0.999, "key: %d directions, expected +x only", nk);
  CHECK(strstr(mf_plot_notes(), "clamp") && strstr(mf_plot_notes(), "scale bar"), "marks: %s", mf_plot_notes());
  CHECK(!strstr(mf_plot_notes(), "gravity"), "gravity drawn without gravity: %s", mf_plot_notes());
  CHECK(file_starts(png, "\x89PNG\r\n\x1a\n", 8, NULL), "%s is not a PNG", png);
  CHECK(mf_plot_fe3d_rows(m, r, rows, 2, "rod L/h = 8", svg) == 0, "SVG: %s", mf_error_last()->msg);
  CHECK(file_starts(svg, NULL, 0, "<svg"), "%s has no <svg", svg);
  CHECK(mf_plot_fe3d_rows(m, r, rows, 2, "rod", "rod.pdf") != 0, "a .pdf name is refused");
  /* the pixels of each state alone */
  rod_pixels rp[2];
  for (int k = 0; k < 2; ++k) {
    snprintf(one[k], sizeof one[k], "%s/solid_rod_%d.png", out, k);
    CHECK(mf_plot_fe3d_rows(m, r, rows + k, 1, "rod", one[k]) == 0, "panel %d: %s", k, mf_error_last()->msg);
    rp[k] = find_rod(one[k]);
  }
  /* what the view should show, from the solved nodes: x at full length across, y cos 30 - z sin 30
   * up; the same left and right tenths of the drawn length */
  double want[2];
  for (int k = 0; k < 2; ++k) want[k] = node_rise(m, r, k);
  for (int k = 0; k < 2; ++k) {
    double ext = rp[k].x1 - rp[k].x0, rise = rp[k].y_left - rp[k].y_right;
    printf("B = %.3g mT: %d rod pixels over %.0f px, tip above the clamp end by %.1f px (%.3f of the length; "
           "the solved nodes: %.3f)\n", 1e3 * B[k], rp[k].n, ext, rise, rise / ext, want[k]);
    CHECK(rp[k].n > 2000, "panel %d: only %d rod pixels", k, rp[k].n);
    if (k == 0) CHECK(fabs(rise) < 0.01 * ext, "straight rod drawn sloping: %.1f px over %.0f", rise, ext);
    else CHECK(rise > 0 && fabs(rise / ext - want[k]) < 0.05 * want[k], "bent rod: rise %.3f of the length, the nodes %.3f",
               rise / ext, want[k]);
  }
  CHECK(rp[0].x1 - rp[0].x0 > rp[1].x1 - rp[1].x0, "the bent rod is not drawn shorter than the straight one");
  /* gravity marked when it acts (the fields of row 1 with g set); two meshes refused */
  {
    mf_fe3d_fields f[2];
    memset(f, 0, sizeof f);
    CHECK(mf_model_fields3d(m, r, 1, &f[0]) == 0 && mf_model_fields3d(m, r, 1, &f[1]) == 0, "fields: %s",
          mf_error_last()->msg);
    {                                                          /* the surface drawn: the box's 2 (L h + L w + h w) */
      int nt = 0, nq = 0;
      double A = 0, box = 2 * (L * h + L * w + h * w);
      CHECK(mf_plot_fe3d_surface(&f[0], &nt, &nq, &A) == 0, "rod surface: %s", mf_error_last()->msg);
      printf("rod surface: %d TRI6 faces, %d QUAD9, %.9f mm^2 (the box: %.6f mm^2)\n", nt, nq, A * 1e6, box * 1e6);
      CHECK(nt > 0 && nq == 0 && fabs(A / box - 1) < 1e-12, "rod surface %.12g m^2 vs %.12g", A, box);
    }
    f[0].gravity[1] = -9.81;
    snprintf(png, sizeof png, "%s/solid_rod_g.png", out);
    mf_plot_notes_reset();
    CHECK(mf_plot_fe3d(f, 1, "rod with g", png) == 0, "gravity picture: %s", mf_error_last()->msg);
    CHECK(strstr(mf_plot_notes(), "gravity") != NULL, "gravity not drawn: %s", mf_plot_notes());
    /* patches: the elements of centroid x in (L/4, L/2) made patch 1 (M along -x), beyond 3L/4
     * patch 2 (+x), the rest not magnetic: the key lists the two directions */
    for (int e = 0; e < f[0].n_elements; ++e) {
      double xc = 0;
      for (int k = 0; k < 4; ++k) xc += 0.25 * f[0].xyz[3 * f[0].conn[10 * e + k]];
      int reg = xc > 0.25 * L && xc < 0.5 * L ? 1 : xc > 0.75 * L ? 2 : 0;
      f[0].region[e] = reg;
      for (int k = 0; k < 3; ++k) {
        f[0].mref[3 * e + k] = reg == 0 ? 0.0 : (reg == 1 ? -1.0 : 1.0) * f[1].mref[3 * e + k];
        f[0].mdir[3 * e + k] = reg == 0 ? 0.0 : (reg == 1 ? -1.0 : 1.0) * f[1].mdir[3 * e + k];
      }
    }
    snprintf(png, sizeof png, "%s/solid_rod_patches.png", out);
    CHECK(mf_plot_fe3d(f, 1, "two patches", png) == 0, "patches: %s", mf_error_last()->msg);
    nk = mf_plot_last_key(key, 8);
    CHECK(nk == 2 && ((key[0] < -0.999 && key[2] > 0.999) || (key[0] > 0.999 && key[2] < -0.999)),
          "patches: key of %d directions, expected -x and +x", nk);
    f[1].n_elements -= 1;
    CHECK(mf_plot_fe3d(f, 2, "two meshes", png) == MF_ERR_USAGE && strstr(mf_error_last()->msg, "another mesh"),
          "two meshes: %s", mf_error_last()->msg);
    f[1].n_elements += 1;
    /* each allocation of the picture made to fail in turn: MF_ERR_MEMORY, nothing leaked, no file */
    long live = mf_alloc_live();
    int n = 1, e = 0, clean = 1;
    snprintf(png, sizeof png, "%s/solid_rod_fault.png", out);
    for (; n < 100; ++n) {
      remove(png);
      mf_alloc_fail_after(n);
      e = mf_plot_fe3d(f, 2, "faults", png);
      mf_alloc_fail_after(0);
      if (!e) break;
      FILE *q = fopen(png, "rb");
      if (e != MF_ERR_MEMORY || mf_alloc_live() != live || q) clean = 0;
      if (q) fclose(q);
    }
    printf("allocation failures: %d allocations, each refused in turn: %s\n", n - 1, clean ? "clean" : "NOT clean");
    CHECK(!e && n > 1 && clean, "allocation failures: %d, clean %d, last %s", n - 1, clean, mf_error_name(e));
    mf_fe3d_fields_free(&f[0]);
    mf_fe3d_fields_free(&f[1]);
  }
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
}

int main(int argc, char **argv) {
  const char *out = argc > 1 ? argv[1] : ".", *which = argc > 2 ? argv[2] : "all";
  if (!strcmp(which, "strip") || !strcmp(which, "all")) test_strip(out);
  if (!strcmp(which, "sheet") || !strcmp(which, "all")) test_sheet(out);
  return TEST_DONE();
}
