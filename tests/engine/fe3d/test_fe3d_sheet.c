/* The 3D FE engine of sheets (`--engine fe` on a crease pattern; engine/fe3d/fe3d_sheet.c)
 * against the bar-and-hinge engine and the closed form of a single magnetic hinge.
 *
 *   facade  the engine chosen for a sheet with --engine fe, its views (vertices, fields of
 *           wedges with the crease regions, the summary), the fold angle's sign (valley
 *           positive, as the bar-and-hinge engine), what it refuses (unit)
 *   flap    patterns/flap-sheet.xml: the hinge law k_eff rho = m B cos(rho) over 1 - 5 mT (the
 *           moment turning with its panel), the bar-and-hinge engine on the closed form
 *           k = L D / w, and the 3D hinge's stiffness against k for crease widths 2 and 4 mm:
 *           softer by the rotation of the strip's roots in the panels, a share that halves as
 *           the width doubles (slow)
 *
 * The root rotation: a thin strip (thickness t_c) bonded to a thicker block turns at its root
 * by about c M / (E' t_c^2) per unit length under a bending moment M (c ~ 5 for a strip
 * built into an elastic half-plane), while the strip itself turns by M w / D = 12 M w / (E' t_c^3).
 * With two roots the hinge is softer than L D / w by a share ~ 2 c t_c / (12 w): 8 % for the
 * 2 mm strip of the flap (t_c = 0.2 mm), 4 % for a 4 mm one. The bar-and-hinge model has no
 * roots: its hinge is L D / w exactly.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_engine.h"
#include "mf_io.h"
#include "mf_pattern.h"
#include "mf_sheet.h"
#include "test_util.h"

static const char *src_dir = MF_SOURCE_DIR;
#define DEG (180.0 / 3.14159265358979323846)

/* the flap's text with its crease strip `w` mm wide (the patch starting at the strip's edge),
 * `extra` replacing "<fix face=\"0\"/>" when given, written to path and read */
static mf_pattern *flap_variant(double w, const char *extra, const char *mat, const char *path) {
  char file[4096], *text = NULL;
  snprintf(file, sizeof file, "%s/patterns/flap-sheet.xml", src_dir);
  FILE *f = fopen(file, "rb");
  if (!f) return NULL;
  text = calloc(1 << 16, 1);
  size_t n = fread(text, 1, (1 << 16) - 1, f);
  fclose(f);
  text[n] = '\0';
  char out[1 << 16], *o = out;
  const char *s = text;
  char wbuf[64], pbuf[96];
  snprintf(wbuf, sizeof wbuf, "crease-width=\"%g\"", w);
  snprintf(pbuf, sizeof pbuf, "points=\"%g 2 19 2 19 8 %g 8\"", 10 + 0.5 * w, 10 + 0.5 * w);
  struct { const char *from, *to; } rep[4] = {{"crease-width=\"2\"", wbuf},
                                              {"points=\"11 2 19 2 19 8 11 8\"", pbuf},
                                              {"<fix face=\"0\"/>", extra},
                                              {"nu=\"0.45\" density=\"1000\"", mat}};
  while (*s) {
    int done = 0;
    for (int k = 0; k < 4 && !done; ++k) {
      size_t l = strlen(rep[k].from);
      if (rep[k].to && strncmp(s, rep[k].from, l) == 0) {
        o += sprintf(o, "%s", rep[k].to);
        s += l;
        done = 1;
      }
    }
    if (!done) *o++ = *s++;
  }
  *o = '\0';
  free(text);
  f = fopen(path, "wb");
  if (!f) return NULL;
  fputs(out, f);
  fclose(f);
  mf_pattern *p = NULL;
  if (mf_pattern_read(path, &p) != 0) printf("read %s: %s\n", path, mf_error_last()->msg);
  return p;
}

static mf_model *model_of(const mf_pattern *p, mf_engine_kind engine, double size, int layers) {
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = engine;
  o.fe3d_size = size;
  o.fe_layers = layers;
  mf_model *m = NULL;
  if (mf_model_create(p, &o, &m) != 0) return NULL;
  return m;
}

/* ---------------------------------------------------------------- facade */

static void test_facade(void) {
  mf_pattern *p = flap_variant(4, NULL, NULL, "fe3d_sheet_flap4.xml");
  CHECK(p != NULL, "flap pattern");
  if (!p) return;
  mf_model *m = model_of(p, MF_ENGINE_FE, 2e-3, 1), *bh = model_of(p, MF_ENGINE_MEK, 0, 0);
  mf_result *r = NULL, *rb = NULL;
  CHECK(m && bh, "models: %s", mf_error_last()->msg);
  if (!m || !bh) goto done;
  CHECK(strcmp(mf_model_engine_title(m), "FE 3D") == 0 && mf_model_is_sheet(m) && mf_model_options_of(m)->dim == 3,
        "--engine fe on a sheet: the 3D FE of sheets (title %s)", mf_model_engine_title(m));
  CHECK(mf_model_n_creases(m) == 1 && mf_model_sheet_n_vertices(m) == 6, "creases %d, vertices %d", mf_model_n_creases(m),
        mf_model_sheet_n_vertices(m));
  double B[2] = {0.0, 0.1e-3};
  int rc = mf_model_solve(m, B, 2, NULL, NULL, &r);
  CHECK(rc == 0 && r && r->n_rows == 2, "solve: %s", mf_error_last()->msg);
  rc = rc ? rc : mf_model_solve(bh, B, 2, NULL, NULL, &rb);
  if (rc || !r || !rb) goto done;
  printf("facade: B = 0.1 mT: fold %.4f deg (3D FE), %.4f deg (bar and hinge); %d Newton iterations\n", r->fold[1] * DEG,
         rb->fold[1] * DEG, r->iterations[1]);
  CHECK(r->fold[0] == 0.0 || fabs(r->fold[0]) < 1e-12, "rest: fold %.3g", r->fold[0]);
  /* valley positive in both engines; the 3D hinge within 10 % of the bar-and-hinge one (the
   * roots' rotation, test flap) */
  CHECK(r->fold[1] > 0 && rb->fold[1] > 0 && fabs(r->fold[1] / rb->fold[1] - 1) < 0.10, "fold %.4g vs %.4g deg",
        r->fold[1] * DEG, rb->fold[1] * DEG);
  CHECK(isnan(r->tip[0]), "a sheet has no tip");
  /* the vertices: at rest at the pattern's positions, the mid-surface at z = 0 */
  double xyz[18], xy[2];
  CHECK(mf_model_sheet_coords(m, r, 0, xyz) == 0, "sheet coords: %s", mf_error_last()->msg);
  double dv = 0;
  for (int v = 0; v < 6; ++v) {
    mf_sheet_vertex(mf_pattern_sheet(p), v, xy);
    dv = fmax(dv, fmax(fabs(xyz[3 * v] - xy[0]), fmax(fabs(xyz[3 * v + 1] - xy[1]), fabs(xyz[3 * v + 2]))));
  }
  CHECK(dv < 1e-12, "rest vertices off the pattern's by %.3g m", dv);
  /* the fields: wedges, the crease strip as region -1, the fixed panel's nodes */
  mf_fe3d_fields f;
  memset(&f, 0, sizeof f);
  CHECK(mf_model_fields3d(m, r, 1, &f) == 0, "fields: %s", mf_error_last()->msg);
  int ncrease = 0, npatch = 0, nfixed = 0;
  for (int e = 0; e < f.n_elements; ++e) { ncrease += f.region[e] == -1; npatch += f.region[e] == 1; }
  for (int i = 0; i < f.n_nodes; ++i) nfixed += f.fixed[i];
  printf("facade: %d wedges (%d in the crease strip, %d in the patch), %d fixed nodes\n", f.n_elements, ncrease, npatch, nfixed);
  CHECK(f.nodes_per_element == 18 && f.sheet == 1 && ncrease > 0 && npatch > 0 && nfixed > 0, "fields of wedges");
  mf_fe3d_fields_free(&f);
  char line[512];
  CHECK(mf_model_summary(m, line, sizeof line) == 0 && strstr(line, "WEDGE18"), "summary: %s", line);
done:
  mf_result_destroy(&r);
  mf_result_destroy(&rb);
  mf_model_destroy(&m);
  mf_model_destroy(&bh);
  mf_pattern_destroy(&p);
  /* refused: a sheet held at one vertex (it would float); a material the displacement form locks on */
  p = flap_variant(4, "<fix vertex=\"a\"/>", NULL, "fe3d_sheet_float.xml");
  m = p ? model_of(p, MF_ENGINE_FE, 2e-3, 1) : NULL;
  CHECK(p && !m && strstr(mf_error_last()->msg, "float"), "one pinned vertex: %s", mf_error_last()->msg);
  mf_pattern_destroy(&p);
  p = flap_variant(4, NULL, "nu=\"0.49\" density=\"1000\"", "fe3d_sheet_nu49.xml");
  m = p ? model_of(p, MF_ENGINE_FE, 2e-3, 1) : NULL;
  CHECK(p && !m && strstr(mf_error_last()->msg, "mixed"), "nu = 0.49: %s", mf_error_last()->msg);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- flap */

/* k_eff = m B cos(rho) / rho: the hinge stiffness a row implies (N m / rad) */
static double k_of(double m, double B, double rho) { return m * B * cos(rho) / rho; }
/* the closed form's fold: the root of k rho = m B cos(rho) (Newton from rho = 0) */
static double rho_of(double m, double B, double k) {
  double r = 0.0, c = m * B / k;
  for (int i = 0; i < 50; ++i) r -= (r - c * cos(r)) / (1.0 + c * sin(r));
  return r;
}

static void test_flap(void) {
  const double E = 1e6, nu = 0.45, tc = 0.2e-3, L = 10e-3, M = 1e5, tp = 0.3e-3;
  double widths[2] = {2e-3, 4e-3}, dev[2] = {0, 0};
  for (int iw = 0; iw < 2; ++iw) {
    double w = widths[iw];
    char path[64];
    snprintf(path, sizeof path, "fe3d_sheet_flap_%g.xml", w * 1e3);
    mf_pattern *p = flap_variant(w * 1e3, NULL, NULL, path);
    CHECK(p != NULL, "flap %g mm", w * 1e3);
    if (!p) continue;
    double k = mf_sheet_fold_stiffness(L, w, tc, E, nu);
    double mm = M * (19e-3 - (10e-3 + 0.5 * w)) * 6e-3 * tp;        /* the patch's moment, A m^2 */
    mf_model *fe = model_of(p, MF_ENGINE_FE, 0, 0), *bh = model_of(p, MF_ENGINE_MEK, 0, 0);
    mf_result *r = NULL, *rb = NULL;
    double B[4] = {0.25e-3, 1e-3, 3e-3, 5e-3};
    int nB = iw == 0 ? 4 : 1;
    CHECK(fe && bh, "models: %s", mf_error_last()->msg);
    int rc = fe && bh ? mf_model_solve(fe, B, nB, NULL, NULL, &r) : -1;
    CHECK(rc == 0 && r && r->n_rows == nB, "3D FE solve: %s", mf_error_last()->msg);
    rc = rc ? rc : mf_model_solve(bh, B, nB, NULL, NULL, &rb);
    if (rc == 0 && r && rb) {
      double kfe = k_of(mm, B[0], r->fold[0]), kbh = k_of(mm, B[0], rb->fold[0]);
      dev[iw] = kfe / k - 1;
      printf("flap w = %g mm: k = L D / w = %.4e N m/rad; at %.2f mT: 3D FE fold %.4f deg (k_eff %.4e, %+.2f %%), bar and hinge "
             "%.4f deg (%+.2f %%)\n",
             w * 1e3, k, B[0] * 1e3, r->fold[0] * DEG, kfe, 100 * dev[iw], rb->fold[0] * DEG, 100 * (kbh / k - 1));
      CHECK(fabs(kbh / k - 1) < 0.01, "bar and hinge vs L D / w: %+.3f %%", 100 * (kbh / k - 1));
      if (iw == 0) {
        /* the hinge law at large rotation: k_eff from every row the same (the patch's moment turns
         * with its panel; the strip bends at constant curvature under the pure couple) */
        double kmin = INFINITY, kmax = 0;
        for (int i = 1; i < nB; ++i) {
          double ki = k_of(mm, B[i], r->fold[i]);
          kmin = fmin(kmin, ki);
          kmax = fmax(kmax, ki);
          printf("flap w = 2 mm, %.0f mT: 3D FE fold %.3f deg (k_eff %.4e; the closed form with the k_eff of 0.25 mT %.3f "
                 "deg), bar and hinge %.3f deg (the closed form with L D / w %.3f deg)\n",
                 B[i] * 1e3, r->fold[i] * DEG, ki, rho_of(mm, B[i], kfe) * DEG, rb->fold[i] * DEG, rho_of(mm, B[i], k) * DEG);
        }
        printf("flap w = 2 mm: k_eff over 1 - 5 mT within %.2f %% of each other (%d Newton iterations in all)\n",
               100 * (kmax / kmin - 1), r->iterations[0] + r->iterations[1] + r->iterations[2] + r->iterations[3]);
        CHECK(kmax / kmin - 1 < 0.03, "the hinge law over 1 - 5 mT: k_eff spread %.2f %%", 100 * (kmax / kmin - 1));
      }
    }
    mf_result_destroy(&r);
    mf_result_destroy(&rb);
    mf_model_destroy(&fe);
    mf_model_destroy(&bh);
    mf_pattern_destroy(&p);
  }
  /* softer than L D / w by the roots' rotation, ~ 2 c t_c / (12 w) with c ~ 5: the share halves
   * as w doubles (the element size follows w: across = 4 elements) */
  printf("flap: 3D hinge vs L D / w: %+.2f %% (w = 2 mm), %+.2f %% (4 mm); ratio %.2f (roots: 2); c = %.2f, %.2f\n",
         100 * dev[0], 100 * dev[1], dev[0] / dev[1], -dev[0] * 12 * widths[0] / (2 * tc), -dev[1] * 12 * widths[1] / (2 * tc));
  CHECK(dev[0] < 0 && dev[1] < 0 && dev[0] / dev[1] > 1.5 && dev[0] / dev[1] < 3.0, "root share %.4f, %.4f", dev[0], dev[1]);
  for (int iw = 0; iw < 2; ++iw) {
    double c = -dev[iw] * 12 * widths[iw] / (2 * tc);
    CHECK(c > 3.0 && c < 7.0, "w = %g mm: root factor c = %.2f (a half-plane's ~5)", widths[iw] * 1e3, c);
  }
}

int main(int argc, char **argv) {
  const char *which = argc > 1 ? argv[1] : "all";
  if (!strcmp(which, "facade") || !strcmp(which, "all")) test_facade();
  if (!strcmp(which, "flap") || !strcmp(which, "all")) test_flap();
  return TEST_DONE();
}
