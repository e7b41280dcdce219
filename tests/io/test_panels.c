/* Comparison panels from hand-made tables: a noisy recording of a three-crease accordion
 * (fold1..fold3 and tip_y_mm with _sd columns, a NaN cell, an all-NaN fold4 column, an
 * ignored column) against a "baseline" and an "augmented" model at finer fields; PNG and
 * SVG; layout by the number of panels; models missing a column; a single row; no models;
 * error cases; allocation-failure injection.
 * Usage: test_panels WORK_DIR   (pictures are left in WORK_DIR/panels for a look)
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include <cairo.h>
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "mf_io.h"
#include "test_files.h"

static char dir[4096];

static int msg_has(const char *s) { return strstr(mf_error_last()->msg, s) != NULL; }

/* What a PNG holds: size, distinct colours (up to 64), non-white share, pixels close to a colour. */
typedef struct {
  int w, h, distinct;
  double nonwhite;
  long near[2];
} png_info;

static int near_rgb(uint32_t p, uint32_t c) {
  int dr = (int)((p >> 16) & 255) - (int)((c >> 16) & 255), dg = (int)((p >> 8) & 255) - (int)((c >> 8) & 255),
      db = (int)(p & 255) - (int)(c & 255);
  return dr * dr + dg * dg + db * db < 3 * 20 * 20;
}

static int read_png(const char *path, png_info *in, char *why, size_t cap) {
  unsigned char magic[8] = {0};
  static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const uint32_t probe[2] = {0x1f77b4, 0xd62728}; /* first and second model colour */
  FILE *f = fopen(path, "rb");
  cairo_surface_t *s;
  uint32_t seen[64];
  int stride;
  memset(in, 0, sizeof *in);
  if (!f) { snprintf(why, cap, "%s missing", path); return 0; }
  if (fread(magic, 1, 8, f) != 8 || memcmp(magic, png, 8) != 0) { fclose(f); snprintf(why, cap, "not PNG"); return 0; }
  fclose(f);
  s = cairo_image_surface_create_from_png(path);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    snprintf(why, cap, "cairo cannot load it: %s", cairo_status_to_string(cairo_surface_status(s)));
    cairo_surface_destroy(s);
    return 0;
  }
  in->w = cairo_image_surface_get_width(s);
  in->h = cairo_image_surface_get_height(s);
  stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < in->h; ++y) {
    const uint32_t *row = (const uint32_t *)(const void *)(cairo_image_surface_get_data(s) + y * stride);
    for (int x = 0; x < in->w; ++x) {
      uint32_t p = row[x] & 0xffffffu;
      int k;
      if (p != 0xffffffu) in->nonwhite += 1;
      for (int c = 0; c < 2; ++c) in->near[c] += near_rgb(p, probe[c]);
      for (k = 0; k < in->distinct; ++k)
        if (seen[k] == p) break;
      if (k == in->distinct && in->distinct < 64) seen[in->distinct++] = p;
    }
  }
  in->nonwhite /= (double)in->w * in->h;
  cairo_surface_destroy(s);
  snprintf(why, cap, "%dx%d, %d+ colours, %.1f%% non-white, %ld blue / %ld red px", in->w, in->h, in->distinct,
           100.0 * in->nonwhite, in->near[0], in->near[1]);
  return 1;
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

/* "True" response of a three-crease accordion: folds saturate with B, alternating sign;
 * the tip rises. The augmented model is close to it, the baseline saturates too early. */
static double truth(int k, double B, double sat, double amp) {
  static const double a[3] = {62, -48, 35};
  return amp * a[k] * tanh(B / sat);
}

static double tip_y(double B, double sat, double amp) { return amp * 18.0 * (1 - exp(-B / sat)); }

static mf_table *recording(void) {
  const char *names[] = {"B_mT",      "fold1_deg",    "fold1_deg_sd", "fold2_deg", "fold2_deg_sd", "fold3_deg",
                         "fold4_deg", "temperature_C", "tip_y_mm",    "tip_y_mm_sd"};
  mf_table *t = NULL;
  if (mf_table_create(10, names, &t)) return NULL;
  for (int i = 0; i <= 12; ++i) {
    double B = 7.5 * i, n1 = sin(2.7 * i + 0.3), n2 = cos(1.9 * i), n3 = sin(4.1 * i + 1);
    double v[10] = {B,
                    truth(0, B, 35, 1) + 2.2 * n1,
                    1.6 + 0.02 * B,
                    truth(1, B, 35, 1) + 2.0 * n2,
                    2.0,
                    truth(2, B, 35, 1) + 1.5 * n3,
                    NAN,
                    21.5,
                    tip_y(B, 30, 1) + 0.6 * n2,
                    0.5 + 0.01 * B};
    if (i == 5) v[5] = NAN;  /* a missing fold3 cell */
    if (i == 8) v[3] = NAN;  /* a missing fold2 cell with an sd */
    if (mf_table_add_row(t, v, 0)) { mf_table_destroy(&t); return NULL; }
  }
  return t;
}

/* Model tables at 2 mT steps; the augmented one is the truth, the baseline saturates early
 * and lower. with_tip = 0 leaves out tip_y_mm; columns are in another order than the recording's. */
static mf_table *model(int augmented, int with_tip) {
  const char *names[] = {"fold3_deg", "B_mT", "fold2_deg", "fold1_deg", "energy_J", "tip_y_mm"};
  mf_table *t = NULL;
  if (mf_table_create(with_tip ? 6 : 5, names, &t)) return NULL;
  for (int i = 0; i <= 45; ++i) {
    double B = 2.0 * i, sat = augmented ? 35 : 22, amp = augmented ? 1 : 0.82;
    double v[6] = {truth(2, B, sat, amp), B, truth(1, B, sat, amp), truth(0, B, sat, amp), 1e-6 * B * B,
                   tip_y(B, augmented ? 30 : 20, amp)};
    if (mf_table_add_row(t, v, 0)) { mf_table_destroy(&t); return NULL; }
  }
  return t;
}

/* ---------------------------------------------------------------- tests */

static void test_figure(void) {
  int ok = 1;
  char p[4200], why[300];
  png_info in;
  mf_table *rec = recording(), *base = model(0, 1), *aug = model(1, 1);
  const mf_table *ms[2] = {base, aug};
  const char *labels[2] = {"baseline (E fitted)", "augmented (E fitted, with gravity)"};
  long live = mf_alloc_live();
  path_join(p, sizeof p, dir, "panels.png");
  EXPECT(mf_plot_panels(rec, ms, labels, 2, "three-crease accordion: data, baseline and augmented model", p) == 0,
         "%s", mf_error_last()->msg);
  EXPECT(read_png(p, &in, why, sizeof why), "panels.png: %s", why);
  printf("  panels.png: %s\n", why);
  EXPECT(in.w >= 1300 && in.w <= 1500, "width %d", in.w);
  EXPECT(in.h > 700 && in.h < 1300, "4 panels in 2 rows: height %d", in.h);
  EXPECT(in.distinct >= 32 && in.nonwhite > 0.03, "looks blank: %s", why);
  EXPECT(in.near[0] > 2000 && in.near[1] > 2000, "model lines missing: %s", why);
  path_join(p, sizeof p, dir, "panels.svg");
  EXPECT(mf_plot_panels(rec, ms, labels, 2, "three-crease accordion: data, baseline and augmented model", p) == 0,
         "%s", mf_error_last()->msg);
  EXPECT(check_svg(p, why, sizeof why), "panels.svg: %s", why);
  path_join(p, sizeof p, dir, "PANELS_UPPER.PNG");
  EXPECT(mf_plot_panels(rec, ms, labels, 2, NULL, p) == 0, "upper-case extension: %s", mf_error_last()->msg);
  EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
  EXPECT(mf_alloc_live() == live, "leak: %ld blocks", mf_alloc_live() - live);
  mf_table_destroy(&rec);
  mf_table_destroy(&base);
  mf_table_destroy(&aug);
  report("panels: recording vs baseline and augmented model, PNG + SVG, both model colours drawn", ok);
}

/* Height follows the panel count: an all-NaN column makes no panel, a fifth one adds a row. */
static void test_layout(void) {
  int ok = 1, h4, h5, h1;
  char p[4200], why[300];
  png_info in;
  mf_table *rec = recording(), *aug = model(1, 1), *five = NULL, *one = NULL;
  const mf_table *ms[1] = {aug};
  const char *n5[] = {"B_mT", "fold1_deg", "fold2_deg", "fold3_deg", "tip_y_mm", "force_mN"};
  const char *n1[] = {"B_mT", "tip_y_mm"};
  mf_table_create(6, n5, &five);
  mf_table_create(2, n1, &one);
  for (int i = 0; i < rec->n_rows; ++i) {
    double B = mf_table_get(rec, i, 0);
    double v[6] = {B, mf_table_get(rec, i, 1), mf_table_get(rec, i, 3), mf_table_get(rec, i, 5),
                   mf_table_get(rec, i, 8), 0.03 * B};
    double w[2] = {B, v[4]};
    mf_table_add_row(five, v, 0);
    mf_table_add_row(one, w, 0);
  }
  path_join(p, sizeof p, dir, "layout4.png");
  EXPECT(mf_plot_panels(rec, ms, NULL, 1, NULL, p) == 0, "%s", mf_error_last()->msg);
  EXPECT(read_png(p, &in, why, sizeof why), "%s", why);
  h4 = in.h;
  path_join(p, sizeof p, dir, "layout5.png");
  EXPECT(mf_plot_panels(five, ms, NULL, 1, "five observables, force not in the model", p) == 0, "%s",
         mf_error_last()->msg);
  EXPECT(read_png(p, &in, why, sizeof why), "%s", why);
  h5 = in.h;
  path_join(p, sizeof p, dir, "layout1.png");
  EXPECT(mf_plot_panels(one, ms, NULL, 1, "one observable", p) == 0, "%s", mf_error_last()->msg);
  EXPECT(read_png(p, &in, why, sizeof why), "%s", why);
  h1 = in.h;
  printf("  heights: 1 panel %d, 4 panels %d, 5 panels %d\n", h1, h4, h5);
  EXPECT(h5 > h4 + 300, "a fifth panel adds a row: %d vs %d", h5, h4);
  EXPECT(h1 < h4 && h1 > 500, "one panel: %d", h1);
  mf_table_destroy(&rec);
  mf_table_destroy(&aug);
  mf_table_destroy(&five);
  mf_table_destroy(&one);
  report("panels: fold4 all NaN makes no panel; one panel per row pair; single panel full width", ok);
}

static void test_edge_cases(void) {
  int ok = 1;
  char p[4200], why[300];
  png_info in;
  mf_table *rec = recording(), *base = model(0, 0), *aug = model(1, 1), *row1 = NULL, *m1 = NULL;
  const mf_table *ms[2] = {base, aug};
  const char *labels[2] = {"baseline without tip", NULL};
  const char *names[] = {"B_mT", "fold1_deg", "fold1_deg_sd"};
  long live;
  mf_table_create(3, names, &row1);
  mf_table_create(2, names, &m1);
  {
    double v[3] = {40, 25, 3};
    mf_table_add_row(row1, v, 0);
    mf_table_add_row(m1, v, 0);
  }
  live = mf_alloc_live();
  path_join(p, sizeof p, dir, "no_models.png");
  EXPECT(mf_plot_panels(rec, NULL, NULL, 0, "recording only", p) == 0, "no models: %s", mf_error_last()->msg);
  EXPECT(read_png(p, &in, why, sizeof why), "%s", why);
  EXPECT(in.near[0] < 50 && in.near[1] < 50 && in.distinct >= 16, "no models: %s", why);
  path_join(p, sizeof p, dir, "missing_column.png");
  EXPECT(mf_plot_panels(rec, ms, labels, 2, "baseline without tip_y_mm, second label NULL", p) == 0, "%s",
         mf_error_last()->msg);
  EXPECT(read_png(p, &in, why, sizeof why) && in.near[0] > 1000, "%s", why);
  path_join(p, sizeof p, dir, "one_row.png");
  EXPECT(mf_plot_panels(row1, ms, labels, 2, "a single row", p) == 0, "single row: %s", mf_error_last()->msg);
  EXPECT(read_png(p, &in, why, sizeof why) && in.distinct >= 16, "%s", why);
  {
    const mf_table *one[1] = {m1};
    path_join(p, sizeof p, dir, "one_row_model.svg");
    EXPECT(mf_plot_panels(row1, one, NULL, 1, NULL, p) == 0, "single-row model: %s", mf_error_last()->msg);
    EXPECT(check_svg(p, why, sizeof why), "%s", why);
  }
  EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
  EXPECT(mf_alloc_live() == live, "leak: %ld blocks", mf_alloc_live() - live);
  mf_table_destroy(&rec);
  mf_table_destroy(&base);
  mf_table_destroy(&aug);
  mf_table_destroy(&row1);
  mf_table_destroy(&m1);
  report("panels: no models, a model missing a column, NULL label, a single row, a one-row model", ok);
}

/* Six models with long labels: the legend strip wraps to a second row, dashes cycle. */
static void test_many_models(void) {
  int ok = 1;
  char p[4200], why[300], lab[6][80];
  png_info in, in2;
  mf_table *rec = recording(), *ms[6];
  const mf_table *cms[6];
  const char *labels[6];
  for (int m = 0; m < 6; ++m) {
    const char *n[] = {"B_mT", "fold1_deg", "fold2_deg", "tip_y_mm"};
    ms[m] = NULL;
    mf_table_create(4, n, &ms[m]);
    for (int i = 0; i <= 30; ++i) {
      double B = 3.0 * i, amp = 0.75 + 0.06 * m, sat = 20 + 4 * m;
      double v[4] = {B, truth(0, B, sat, amp), truth(1, B, sat, amp), tip_y(B, sat, amp)};
      mf_table_add_row(ms[m], v, 0);
    }
    snprintf(lab[m], sizeof lab[m], "variant %d: shear lag %d, with gravity and %s", m + 1, m, m % 2 ? "drag" : "no drag");
    cms[m] = ms[m];
    labels[m] = lab[m];
  }
  path_join(p, sizeof p, dir, "six_models.png");
  EXPECT(mf_plot_panels(rec, cms, labels, 6, "six model variants", p) == 0, "%s", mf_error_last()->msg);
  EXPECT(read_png(p, &in, why, sizeof why), "%s", why);
  path_join(p, sizeof p, dir, "two_models.png");
  EXPECT(mf_plot_panels(rec, cms, labels, 2, "two model variants", p) == 0, "%s", mf_error_last()->msg);
  EXPECT(read_png(p, &in2, why, sizeof why), "%s", why);
  EXPECT(in.h > in2.h, "a wrapped legend adds height: %d vs %d", in.h, in2.h);
  mf_table_destroy(&rec);
  for (int m = 0; m < 6; ++m) mf_table_destroy(&ms[m]);
  report("panels: six models with long labels, the legend wraps", ok);
}

static void test_errors(void) {
  int ok = 1, rc;
  char p[4200];
  mf_table *rec = recording(), *aug = model(1, 1), *noB = NULL, *noobs = NULL, *allnan = NULL;
  const char *nb[] = {"fold1_deg"}, *no[] = {"B_mT", "disp_mm", "fold1_deg_sd"}, *an[] = {"B_mT", "fold2_deg"};
  const mf_table *ms[2] = {aug, NULL};
  const char *labels[2] = {"augmented", "broken"};
  long live;
  double v[3] = {1, NAN, 2};
  mf_table_create(1, nb, &noB);
  mf_table_create(3, no, &noobs);
  mf_table_create(2, an, &allnan);
  mf_table_add_row(noB, v, 0);
  mf_table_add_row(noobs, v, 0);
  mf_table_add_row(allnan, v, 0);
  live = mf_alloc_live();
  path_join(p, sizeof p, dir, "err.png");
  remove(p);

  rc = mf_plot_panels(rec, ms, labels, 1, NULL, "panels.pdf");
  EXPECT(rc == MF_ERR_USAGE && msg_has("panels.pdf: cannot tell the picture type; use a .png or .svg name"),
         "extension: %d \"%s\"", rc, mf_error_last()->msg);
  rc = mf_plot_panels(rec, ms, labels, 1, NULL, NULL);
  EXPECT(rc == MF_ERR_USAGE && msg_has("no output path"), "no path: %d \"%s\"", rc, mf_error_last()->msg);
  rc = mf_plot_panels(NULL, ms, labels, 1, NULL, p);
  EXPECT(rc == MF_ERR_USAGE && msg_has("no recording"), "no recording: %d \"%s\"", rc, mf_error_last()->msg);
  rc = mf_plot_panels(rec, NULL, labels, 1, NULL, p);
  EXPECT(rc == MF_ERR_USAGE && msg_has("1 models but no model array"), "no models: %d \"%s\"", rc,
         mf_error_last()->msg);
  rc = mf_plot_panels(rec, ms, labels, -1, NULL, p);
  EXPECT(rc == MF_ERR_USAGE, "negative count: %d \"%s\"", rc, mf_error_last()->msg);
  rc = mf_plot_panels(rec, ms, labels, 2, NULL, p);
  EXPECT(rc == MF_ERR_USAGE && msg_has("model 2 (broken) is NULL"), "NULL model: %d \"%s\"", rc,
         mf_error_last()->msg);
  rc = mf_plot_panels(noB, ms, labels, 1, NULL, p);
  EXPECT(rc == MF_ERR_INPUT && msg_has("the recording has no B_mT column"), "rec without B: %d \"%s\"", rc,
         mf_error_last()->msg);
  {
    const mf_table *bad[1] = {noB};
    rc = mf_plot_panels(rec, bad, NULL, 1, NULL, p);
    EXPECT(rc == MF_ERR_INPUT && msg_has("model 1 (model 1) has no B_mT column"), "model without B: %d \"%s\"", rc,
           mf_error_last()->msg);
  }
  rc = mf_plot_panels(noobs, ms, labels, 1, NULL, p);
  EXPECT(rc == MF_ERR_INPUT && msg_has("the recording has no fold<k>_deg, tip_x_mm, tip_y_mm, tip_angle_deg or "
                                       "force_mN column with a finite value"),
         "no observables: %d \"%s\"", rc, mf_error_last()->msg);
  rc = mf_plot_panels(allnan, ms, labels, 1, NULL, p);
  EXPECT(rc == MF_ERR_INPUT && msg_has("with a finite value"), "all NaN: %d \"%s\"", rc, mf_error_last()->msg);
  EXPECT(!file_exists(p), "a file was written on error");
  {
    char q[4200];
    path_join(q, sizeof q, dir, "no/such/dir/p.png");
    rc = mf_plot_panels(rec, ms, labels, 1, NULL, q);
    EXPECT(rc == MF_ERR_IO && msg_has("cannot write"), "missing directory: %d \"%s\"", rc, mf_error_last()->msg);
  }
  EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
  EXPECT(mf_alloc_live() == live, "leak: %ld blocks", mf_alloc_live() - live);
  mf_table_destroy(&rec);
  mf_table_destroy(&aug);
  mf_table_destroy(&noB);
  mf_table_destroy(&noobs);
  mf_table_destroy(&allnan);
  report("panels errors: extension, NULL arguments, missing B_mT, no observable, missing directory", ok);
}

static void test_alloc_failures(void) {
  int ok = 1, err = -1, n;
  char p[4200];
  mf_table *rec = recording(), *base = model(0, 1), *aug = model(1, 0);
  const mf_table *ms[2] = {base, aug};
  const char *labels[2] = {"baseline", "augmented"};
  long live = mf_alloc_live();
  path_join(p, sizeof p, dir, "alloc.png");
  for (n = 1; n < 100; ++n) {
    remove(p);
    mf_alloc_fail_after(n);
    err = mf_plot_panels(rec, ms, labels, 2, NULL, p);
    mf_alloc_fail_after(0);
    EXPECT(mf_alloc_live() == live, "n=%d: leak of %ld blocks", n, mf_alloc_live() - live);
    if (!err) break;
    EXPECT(err == MF_ERR_MEMORY, "n=%d: %d %s", n, err, mf_error_last()->msg);
    EXPECT(!file_exists(p), "n=%d: file written after a failure", n);
  }
  EXPECT(!err, "never succeeded");
  EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
  printf("  succeeded from n=%d\n", n);
  mf_table_destroy(&rec);
  mf_table_destroy(&base);
  mf_table_destroy(&aug);
  report("panels: allocation-failure injection -> MF_ERR_MEMORY, no leak, no file", ok);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s WORK_DIR\n", argv[0]);
    return 2;
  }
  snprintf(dir, sizeof dir, "%s/panels", argv[1]);
  mkdir(dir, 0755);
  test_figure();
  test_layout();
  test_edge_cases();
  test_many_models();
  test_errors();
  test_alloc_failures();
  cairo_debug_reset_static_data();
  printf("pictures in %s\n", dir);
  return report_done();
}
