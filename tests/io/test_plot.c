/* Plots: fold-angle curves and deformed strips rendered to PNG and SVG from hand-made
 * tables and shapes (a four-patch accordion with alternating polarity at three fields, a
 * magnetic cantilever at six); the files must exist, be PNG / SVG, and not be blank.
 * Usage: test_plot WORK_DIR   (pictures are left in WORK_DIR/plots for a look)
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include <cairo.h>
#include <dirent.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "mf_io.h"
#include "test_files.h"

static char dir[4096];

/* PNG: magic bytes, loads, size about 1200x800, at least `colours` distinct pixel values
 * and at least 2% of the pixels not white. */
static int check_png(const char *path, int colours, char *why, size_t cap) {
  unsigned char magic[8] = {0};
  static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  FILE *f = fopen(path, "rb");
  cairo_surface_t *s;
  int w, h, stride, distinct = 0, nonwhite = 0;
  uint32_t seen[64];
  if (!f) { snprintf(why, cap, "%s missing", path); return 0; }
  if (fread(magic, 1, 8, f) != 8 || memcmp(magic, png, 8) != 0) { fclose(f); snprintf(why, cap, "not PNG"); return 0; }
  fclose(f);
  s = cairo_image_surface_create_from_png(path);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    snprintf(why, cap, "cairo cannot load it: %s", cairo_status_to_string(cairo_surface_status(s)));
    cairo_surface_destroy(s);
    return 0;
  }
  w = cairo_image_surface_get_width(s);
  h = cairo_image_surface_get_height(s);
  stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < h; ++y) {
    const uint32_t *row = (const uint32_t *)(const void *)(cairo_image_surface_get_data(s) + y * stride);
    for (int x = 0; x < w; ++x) {
      uint32_t p = row[x] & 0xffffffu;
      int k;
      if (p != 0xffffffu) ++nonwhite;
      for (k = 0; k < distinct; ++k)
        if (seen[k] == p) break;
      if (k == distinct && distinct < 64) seen[distinct++] = p;
    }
  }
  cairo_surface_destroy(s);
  snprintf(why, cap, "%dx%d, %d+ colours, %.1f%% non-white", w, h, distinct, 100.0 * nonwhite / ((double)w * h));
  return w >= 1000 && h >= 400 && distinct >= colours && nonwhite > 0.02 * w * h;
}

static int check_svg(const char *path, char *why, size_t cap) {
  FILE *f = fopen(path, "rb");
  char buf[4096];
  size_t n;
  long size;
  if (!f) { snprintf(why, cap, "%s missing", path); return 0; }
  n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fseek(f, 0, SEEK_END);
  size = ftell(f);
  fclose(f);
  snprintf(why, cap, "%ld bytes", size);
  return strstr(buf, "<svg") && strstr(buf, "http://www.w3.org/2000/svg") && size > 5000;
}

/* ---------------------------------------------------------------- hand-made data */

/* Fold angles of a 4-patch accordion: alternating, growing with B and saturating. */
static mf_table *fold_table(int recording) {
  const char *sim_names[] = {"B_mT", "fold1_deg", "fold2_deg", "fold3_deg", "fold4_deg"};
  const char *rec_names[] = {"B_mT", "fold1_deg", "fold1_deg_sd", "fold2_deg", "fold2_deg_sd", "fold3_deg", "fold4_deg"};
  mf_table *t = NULL;
  int nc = recording ? 7 : 5;
  if (mf_table_create(nc, recording ? rec_names : sim_names, &t)) return NULL;
  for (int i = 0; i <= (recording ? 10 : 40); ++i) {
    double B = recording ? 20.0 * i : 5.0 * i, a = 70.0 * tanh(B / 80.0), v[7];
    double f[4] = {a, -1.8 * a, 1.6 * a, -1.2 * a};
    if (recording)
      for (int k = 0; k < 4; ++k) f[k] *= 0.9 + 0.05 * sin(3.0 * i + k);
    v[0] = B;
    if (recording) {
      v[1] = f[0]; v[2] = 2.5; v[3] = f[1]; v[4] = 3.5 + 0.02 * B; v[5] = i == 4 ? NAN : f[2]; v[6] = f[3];
    } else {
      for (int k = 0; k < 4; ++k) v[k + 1] = f[k];
    }
    if (mf_table_add_row(t, v, 0)) { mf_table_destroy(&t); return NULL; }
  }
  return t;
}

static mf_table *tip_table(int recording) {
  const char *names[] = {"B_mT", "tip_x_mm", "tip_y_mm", "tip_y_mm_sd"};
  mf_table *t = NULL;
  if (mf_table_create(recording ? 4 : 3, names, &t)) return NULL;
  for (int i = 0; i <= (recording ? 8 : 32); ++i) {
    double B = recording ? 12.5 * i : 3.125 * i, phi = 1.3 * tanh(B / 40.0);
    double v[4] = {B, 40.0 * sin(phi) / phi, 40.0 * (1 - cos(phi)) / phi, 0.8};
    if (i == 0) v[1] = 40, v[2] = 0;
    if (recording) v[2] *= 1.05;
    if (mf_table_add_row(t, v, 0)) { mf_table_destroy(&t); return NULL; }
  }
  return t;
}

typedef struct { double *c; int n, cap; } poly;

static void poly_add(poly *p, double x, double y) {
  if (p->n == p->cap) { p->cap = p->cap ? 2 * p->cap : 64; p->c = realloc(p->c, (size_t)p->cap * 2 * sizeof *p->c); }
  p->c[2 * p->n] = x; p->c[2 * p->n + 1] = y; p->n++;
}

static double *dup_array(const double *a, int n) {
  double *d = mf_malloc((size_t)n * sizeof *d);
  memcpy(d, a, (size_t)n * sizeof *d);
  return d;
}

/* A four-segment accordion (the paper's geometry, mm): first crease 4.765, patches 20.3
 * with 9.53 creases, substrate 3.18, patches 3.18 on top, magnetization +x, -x, +x, -x;
 * segment rotations theta_i = +a, -a, +a, -a (the creases bend as circular arcs). */
static void accordion(mf_shape *s, double a_deg, double B_T) {
  const double h = 3.18e-3, tp = 3.18e-3, Lp = 20.3e-3, Lc1 = 4.765e-3, Lc = 9.53e-3, tail = 4.765e-3;
  double th[5], x = 0, y = 0, prev = 0, corners[32], ref[8], base[8], mdir[8];
  poly p = {0};
  const double a = a_deg * MF_PI / 180.0;
  for (int i = 0; i < 4; ++i) th[i] = (i % 2 ? -1 : 1) * a;
  poly_add(&p, 0, 0);
  for (int i = 0; i < 4; ++i) {
    double Lcr = i ? Lc : Lc1;
    for (int k = 1; k <= 12; ++k) { /* crease: a circular arc from prev to th[i] */
      double t0 = prev + (th[i] - prev) * (k - 0.5) / 12.0, ds = Lcr / 12.0;
      x += ds * cos(t0); y += ds * sin(t0);
      poly_add(&p, x, y);
    }
    {
      double dx = cos(th[i]), dy = sin(th[i]), nx = -dy, ny = dx, x1 = x + Lp * dx, y1 = y + Lp * dy;
      double q[8] = {x + nx * h / 2, y + ny * h / 2, x1 + nx * h / 2, y1 + ny * h / 2,
                     x1 + nx * (h / 2 + tp), y1 + ny * (h / 2 + tp), x + nx * (h / 2 + tp), y + ny * (h / 2 + tp)};
      double m = i % 2 ? -1 : 1;
      memcpy(corners + 8 * i, q, sizeof q);
      ref[2 * i] = m; ref[2 * i + 1] = 0;
      base[2 * i] = 0.5 * (x + x1) + nx * (h / 2 + tp / 2);
      base[2 * i + 1] = 0.5 * (y + y1) + ny * (h / 2 + tp / 2);
      mdir[2 * i] = m * dx; mdir[2 * i + 1] = m * dy;
      x = x1; y = y1;
      poly_add(&p, x, y);
    }
    prev = th[i];
  }
  x += tail * cos(prev); y += tail * sin(prev);
  poly_add(&p, x, y);
  memset(s, 0, sizeof *s);
  s->n_center = p.n;
  s->center = dup_array(p.c, 2 * p.n);
  s->thickness = h;
  s->n_patches = 4;
  s->patch_corners = dup_array(corners, 32);
  s->patch_ref_dir = dup_array(ref, 8);
  s->n_arrows = 4;
  s->arrow_base = dup_array(base, 8);
  s->arrow_dir = dup_array(mdir, 8);
  s->field_dir[0] = 0; s->field_dir[1] = 1;
  s->B = B_T;
  free(p.c);
}

/* A monolithic MAE cantilever (40 x 1 mm, magnetized along +x) bent into an arc of end
 * rotation phi, field along +y. */
static void cantilever(mf_shape *s, double phi, double B_T) {
  const double L = 40e-3, h = 1e-3;
  const int n = 41, na = 5;
  double *c = mf_malloc(2 * n * sizeof *c), *ab = mf_malloc(2 * na * sizeof *ab), *ad = mf_malloc(2 * na * sizeof *ad);
  for (int i = 0; i < n; ++i) {
    double sv = L * i / (n - 1), th = phi * (sv / L) * (2 - sv / L); /* clamped: zero slope at the start */
    if (i == 0) { c[0] = 0; c[1] = 0; continue; }
    {
      double s0 = L * (i - 1) / (n - 1), thm = phi * ((s0 + sv) / 2 / L) * (2 - (s0 + sv) / 2 / L);
      c[2 * i] = c[2 * i - 2] + (sv - s0) * cos(thm);
      c[2 * i + 1] = c[2 * i - 1] + (sv - s0) * sin(thm);
    }
    (void)th;
  }
  for (int a = 0; a < na; ++a) {
    int i = (int)lround((a + 0.5) * (n - 1) / na);
    double sv = L * i / (n - 1), th = phi * (sv / L) * (2 - sv / L);
    ab[2 * a] = c[2 * i]; ab[2 * a + 1] = c[2 * i + 1];
    ad[2 * a] = cos(th); ad[2 * a + 1] = sin(th);
  }
  memset(s, 0, sizeof *s);
  s->n_center = n; s->center = c; s->thickness = h; s->magnetic_strip = 1;
  s->n_arrows = na; s->arrow_base = ab; s->arrow_dir = ad;
  s->field_dir[0] = 0; s->field_dir[1] = 1; s->B = B_T;
}

/* ---------------------------------------------------------------- tests */

static void test_folds(void) {
  int ok = 1;
  char p[4200], why[200];
  mf_table *sim = fold_table(0), *rec = fold_table(1);
  long live = mf_alloc_live();
  path_join(p, sizeof p, dir, "folds.png");
  EXPECT(mf_plot_folds(sim, rec, "four-segment accordion: simulation and recording", p) == 0, "%s",
         mf_error_last()->msg);
  EXPECT(check_png(p, 12, why, sizeof why), "folds.png: %s", why);
  printf("  folds.png: %s\n", why);
  path_join(p, sizeof p, dir, "folds.svg");
  EXPECT(mf_plot_folds(sim, rec, "four-segment accordion: simulation and recording", p) == 0, "%s",
         mf_error_last()->msg);
  EXPECT(check_svg(p, why, sizeof why), "folds.svg: %s", why);
  path_join(p, sizeof p, dir, "folds_sim_only.png");
  EXPECT(mf_plot_folds(sim, NULL, NULL, p) == 0, "sim only: %s", mf_error_last()->msg);
  EXPECT(check_png(p, 8, why, sizeof why), "folds_sim_only.png: %s", why);
  path_join(p, sizeof p, dir, "folds_rec_only.png");
  EXPECT(mf_plot_folds(NULL, rec, "recording only", p) == 0, "rec only: %s", mf_error_last()->msg);
  EXPECT(check_png(p, 8, why, sizeof why), "folds_rec_only.png: %s", why);
  EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
  EXPECT(mf_alloc_live() == live, "leak");
  mf_table_destroy(&sim);
  mf_table_destroy(&rec);
  report("plot folds: PNG + SVG, simulation lines, recording markers with sd bars, legend", ok);
}

static void test_tips(void) {
  int ok = 1;
  char p[4200], why[200];
  mf_table *sim = tip_table(0), *rec = tip_table(1);
  path_join(p, sizeof p, dir, "tip.png");
  EXPECT(mf_plot_folds(sim, rec, "MAE cantilever: tip position", p) == 0, "%s", mf_error_last()->msg);
  EXPECT(check_png(p, 8, why, sizeof why), "tip.png: %s", why);
  mf_table_destroy(&sim);
  mf_table_destroy(&rec);
  report("plot without fold columns falls back to tip_x_mm / tip_y_mm", ok);
}

/* 30 creases (gradient colours, a shortened legend) and a one-row table (degenerate range). */
static void test_many_and_degenerate(void) {
  int ok = 1;
  char p[4200], why[200], names[31][MF_COLNAME_MAX];
  const char *ptr[31];
  mf_table *t = NULL, *one = NULL;
  mf_shape s;
  for (int j = 0; j < 31; ++j) {
    if (j) snprintf(names[j], sizeof names[j], "fold%d_deg", j); else snprintf(names[j], sizeof names[j], "B_mT");
    ptr[j] = names[j];
  }
  mf_table_create(31, ptr, &t);
  for (int i = 0; i <= 20; ++i) {
    double v[31];
    v[0] = 10.0 * i;
    for (int k = 1; k < 31; ++k) v[k] = (k % 2 ? 1 : -1) * (10.0 + 2.0 * k) * tanh(v[0] / 60.0);
    mf_table_add_row(t, v, 0);
  }
  mf_table_create(2, ptr, &one);
  {
    double v[2] = {50, 12};
    mf_table_add_row(one, v, 0);
  }
  path_join(p, sizeof p, dir, "folds_many.png");
  EXPECT(mf_plot_folds(t, NULL, "30 creases", p) == 0, "%s", mf_error_last()->msg);
  EXPECT(check_png(p, 16, why, sizeof why), "folds_many.png: %s", why);
  path_join(p, sizeof p, dir, "folds_one_row.png");
  EXPECT(mf_plot_folds(one, one, NULL, p) == 0, "%s", mf_error_last()->msg);
  EXPECT(check_png(p, 4, why, sizeof why), "folds_one_row.png: %s", why);
  accordion(&s, 40, 0.04);
  s.n_arrows = 0;
  path_join(p, sizeof p, dir, "shape_no_arrows.png");
  EXPECT(mf_plot_shapes(&s, 1, NULL, p) == 0, "%s", mf_error_last()->msg);
  EXPECT(check_png(p, 8, why, sizeof why), "shape_no_arrows.png: %s", why);
  mf_shape_free(&s);
  mf_table_destroy(&t);
  mf_table_destroy(&one);
  report("plot 30 creases, a one-row table, a shape without arrows", ok);
}

static void test_shapes(void) {
  int ok = 1;
  char p[4200], why[200];
  mf_shape s[3], cs[6];
  const double ang[3] = {0, 25, 55}, Bs[3] = {0, 0.025, 0.05};
  for (int i = 0; i < 3; ++i) accordion(&s[i], ang[i], Bs[i]);
  for (int i = 0; i < 6; ++i) cantilever(&cs[i], 1.4 * i / 5.0, 0.01 * i);
  path_join(p, sizeof p, dir, "accordion.png");
  EXPECT(mf_plot_shapes(s, 3, "four-segment accordion, alternating polarity", p) == 0, "%s", mf_error_last()->msg);
  EXPECT(check_png(p, 16, why, sizeof why), "accordion.png: %s", why);
  printf("  accordion.png: %s\n", why);
  path_join(p, sizeof p, dir, "accordion.svg");
  EXPECT(mf_plot_shapes(s, 3, "four-segment accordion, alternating polarity", p) == 0, "%s", mf_error_last()->msg);
  EXPECT(check_svg(p, why, sizeof why), "accordion.svg: %s", why);
  path_join(p, sizeof p, dir, "accordion_one.png");
  EXPECT(mf_plot_shapes(&s[2], 1, NULL, p) == 0, "%s", mf_error_last()->msg);
  EXPECT(check_png(p, 16, why, sizeof why), "accordion_one.png: %s", why);
  path_join(p, sizeof p, dir, "cantilever.png");
  EXPECT(mf_plot_shapes(cs, 6, "MAE cantilever in a transverse field", p) == 0, "%s", mf_error_last()->msg);
  EXPECT(check_png(p, 16, why, sizeof why), "cantilever.png: %s", why);
  path_join(p, sizeof p, dir, "cantilever.svg");
  EXPECT(mf_plot_shapes(cs, 6, "MAE cantilever in a transverse field", p) == 0, "%s", mf_error_last()->msg);
  EXPECT(check_svg(p, why, sizeof why), "cantilever.svg: %s", why);
  EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
  for (int i = 0; i < 3; ++i) mf_shape_free(&s[i]);
  for (int i = 0; i < 6; ++i) mf_shape_free(&cs[i]);
  report("plot shapes: accordion (4 patches, 3 fields) and cantilever (6 fields) overlaid, PNG + SVG", ok);
}

static void test_errors(void) {
  int ok = 1;
  char p[4200];
  struct stat st;
  mf_table *sim = fold_table(0);
  const char *names[] = {"B_mT", "other"};
  mf_table *none = NULL;
  double v[2] = {0, 1};
  mf_shape s;
  mf_table_create(2, names, &none);
  mf_table_add_row(none, v, 0);
  path_join(p, sizeof p, dir, "folds.jpg");
  EXPECT(mf_plot_folds(sim, NULL, NULL, p) == MF_ERR_USAGE && stat(p, &st) != 0, "jpg accepted");
  EXPECT(strstr(mf_error_last()->msg, "use a .png or .svg name") != NULL, "message \"%s\"", mf_error_last()->msg);
  path_join(p, sizeof p, dir, "none.png");
  EXPECT(mf_plot_folds(none, NULL, NULL, p) == MF_ERR_INPUT && stat(p, &st) != 0, "nothing to plot accepted");
  EXPECT(strstr(mf_error_last()->msg, "no fold<k>_deg, tip_x_mm") != NULL, "message \"%s\"", mf_error_last()->msg);
  path_join(p, sizeof p, dir, "no-such-dir/x.png");
  EXPECT(mf_plot_folds(sim, NULL, NULL, p) == MF_ERR_IO, "missing directory: %s", mf_error_last()->msg);
  accordion(&s, 30, 0.03);
  path_join(p, sizeof p, dir, "no-such-dir/x.svg");
  EXPECT(mf_plot_shapes(&s, 1, NULL, p) == MF_ERR_IO, "missing directory: %s", mf_error_last()->msg);
  EXPECT(mf_plot_shapes(&s, 0, NULL, p) == MF_ERR_USAGE, "zero shapes accepted");
  EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
  mf_shape_free(&s);
  mf_table_destroy(&sim);
  mf_table_destroy(&none);
  report("plot errors: unknown extension, nothing to plot, unwritable path, no shapes", ok);
}

static void test_alloc_failures(void) {
  int ok = 1, err = -1, n;
  char p[4200];
  mf_table *sim = fold_table(0), *rec = fold_table(1);
  mf_shape s[3];
  long live;
  for (int i = 0; i < 3; ++i) accordion(&s[i], 20.0 * i, 0.02 * i);
  live = mf_alloc_live();
  path_join(p, sizeof p, dir, "alloc_folds.png");
  for (n = 1; n < 100; ++n) {
    mf_alloc_fail_after(n);
    err = mf_plot_folds(sim, rec, NULL, p);
    mf_alloc_fail_after(0);
    if (!err) break;
    EXPECT(err == MF_ERR_MEMORY, "folds n=%d: %s", n, mf_error_last()->msg);
    EXPECT(mf_alloc_live() == live, "folds n=%d: leak", n);
  }
  EXPECT(!err, "folds never succeeded");
  path_join(p, sizeof p, dir, "alloc_shapes.svg");
  for (n = 1; n < 100; ++n) {
    mf_alloc_fail_after(n);
    err = mf_plot_shapes(s, 3, NULL, p);
    mf_alloc_fail_after(0);
    if (!err) break;
    EXPECT(err == MF_ERR_MEMORY, "shapes n=%d: %s", n, mf_error_last()->msg);
    EXPECT(mf_alloc_live() == live, "shapes n=%d: leak", n);
  }
  EXPECT(!err, "shapes never succeeded");
  EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
  for (int i = 0; i < 3; ++i) mf_shape_free(&s[i]);
  mf_table_destroy(&sim);
  mf_table_destroy(&rec);
  report("plot allocation-failure injection: MF_ERR_MEMORY, no leak, no temp file", ok);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s WORK_DIR\n", argv[0]);
    return 2;
  }
  snprintf(dir, sizeof dir, "%s/plots", argv[1]);
  mkdir(dir, 0755);
  test_folds();
  test_tips();
  test_many_and_degenerate();
  test_shapes();
  test_errors();
  test_alloc_failures();
  cairo_debug_reset_static_data();
  printf("pictures in %s\n", dir);
  return report_done();
}
