/* The picture of 3D FE states (io/solid_plot.c, `simulate --engine fe --dim 3 --plot`): a short
 * clamped rod (L/h = 8, one layer of 10-node tetrahedra) magnetized along +x in a field along +y,
 * straight at B = 0 and bent up at Lambda = 12 M B L^2 / (E h^2) = 1. Checked: PNG and SVG written
 * (signature, <svg), the key (one direction, +x), the marks (clamp, scale bar; gravity only when it
 * acts), the key of two patches, states on two meshes refused, each allocation failing in turn cleanly, and in
 * the pixels read back: the rod is drawn, level at B = 0 and with its tip above the clamp's level
 * when bent, by the rise the solved tip gives in the view (x at full length, y at cos 30 deg).
 * The PNGs are left in the output folder to be looked at.
 * Usage: test_solid_plot OUT_DIR
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "build_pattern.h"
#include "mf_engine.h"
#include "mf_fe_io.h"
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

int main(int argc, char **argv) {
  const char *out = argc > 1 ? argv[1] : ".";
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
  return TEST_DONE();
}
