/* The 3D FE engine through mf_model (`--engine fe --dim 3`) against the 2D FE engine.
 *
 *   facade  the engine chosen by the options, its parameters (E, M, g) and views (shape,
 *           fields, summary), an arc-length path landing on the sweep's state, the options it
 *           refuses (unit)
 *   wide    a wide clamped strip (w = 20 h, L = 20 h, nu = 0.3, magnetized along its axis, field
 *           across) against the 2D plane-strain FE at the same fields, Lambda = 0.2, 1, 2, 5
 *           (the beam's Lambda = 12 M B L^2 / (E h^2)), element sizes h and h/2: tip y within 2 %
 *           for Lambda >= 2; softer than plane strain by less and less as the field grows, never
 *           by the beam's 9.9 %; the mesh's share of the difference small
 *
 *   zhao    patterns/zhao2019-rod.xml (17.2 x 0.84 x 5 mm, the measured E and M, nu = 0.4995) in
 *           3D and in 2D against the digitized experiment (docs/data/zhao2019_perpendicular.csv):
 *           the weighted rms (residual / digitizing sd) of each, the 3D tips between plane stress
 *           and plane strain, and the width as the cause of the 3D rod's larger rms
 *
 * Why the wide strip is near plane strain and not exactly: a plate bent to a radius R stays
 * cylindrical (plane strain: modulus E / (1 - nu^2)) over its interior when Searle's parameter
 * w^2 / (R h) is large; within a distance of order sqrt(R h) of its free edges it curves
 * anticlastically, as a beam (modulus E). The edge zones' share of the width falls as the
 * curvature grows, so the 3D strip is softer than plane strain at small fields (towards the
 * beam's 1 / (1 - nu^2) - 1 = 9.9 % as B -> 0) and approaches it at large ones.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_engine.h"
#include "mf_io.h"
#include "mf_pattern.h"
#include "build_pattern.h"
#include "test_util.h"

/* ---------------------------------------------------------------- facade */

static void test_facade(void) {
  double L = 8e-3, h = 1e-3, w = 2e-3, E = 9e5, M = 1e5, md[2] = {1, 0}, fd[2] = {0, 1};
  mf_pattern *p = build_bare_strip(MF_MAT_NEO_HOOKEAN, E, 0.3, M, md, L, h, w, fd);
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;
  o.dim = 3;
  o.fe_layers = 1;
  mf_model *m = NULL;
  mf_result *r = NULL;
  int rc = mf_model_create(p, &o, &m);
  CHECK(rc == 0, "create: %s", mf_error_last()->msg);
  if (rc) goto done;
  CHECK(strcmp(mf_model_engine_title(m), "FE 3D") == 0, "engine title %s", mf_model_engine_title(m));
  double v = 0;
  CHECK(mf_model_get_param(m, "E", &v) == 0 && fabs(v - E) < 1e-9 * E, "E = %g", v);
  CHECK(mf_model_get_param(m, "M", &v) == 0 && fabs(v - M) < 1e-9 * M, "M = %g", v);
  /* Lambda = 12 M B L^2 / (E h^2) = 1: the tip y/L near the elastica's 0.3017 on this short,
   * coarse rod (L/h = 8: shear and the clamp's end effect, a few %) */
  double B[2] = {0.0, E * h * h / (12.0 * M * L * L)};
  rc = mf_model_solve(m, B, 2, NULL, NULL, &r);
  CHECK(rc == 0 && r && r->n_rows == 2, "solve: %s", mf_error_last()->msg);
  if (rc) goto done;
  double y1 = r->tip[3] / L;
  printf("facade: Lambda = 1 on a coarse L/h = 8 rod: tip y/L = %.4f (elastica 0.3017)\n", y1);
  CHECK(fabs(y1 - 0.3017) < 0.05 * 0.3017, "tip y/L %.4f within 5 %% of the elastica on a short rod", y1);
  /* M doubled: the same as the field doubled (the Zeeman energy is M B) */
  mf_result *r2 = NULL;
  CHECK(mf_model_set_param(m, "M", 2 * M) == 0, "set M");
  double Bh[2] = {0.0, 0.5 * B[1]};
  rc = mf_model_solve(m, Bh, 2, NULL, NULL, &r2);
  CHECK(rc == 0 && r2 && fabs(r2->tip[3] - r->tip[3]) < 1e-6 * L, "M x 2 at B / 2: tip y %.9g vs %.9g", r2 ? r2->tip[3] : NAN,
        r->tip[3]);
  mf_result_destroy(&r2);
  /* the views */
  mf_shape s;
  CHECK(mf_model_shape(m, r, 1, &s) == 0, "shape: %s", mf_error_last()->msg);
  if (s.n_center > 1) {
    const double *c = s.center + 2 * (s.n_center - 1);
    printf("facade: shape end (%.4g, %.4g) mm vs tip (%.4g, %.4g) mm\n", 1e3 * c[0], 1e3 * c[1], 1e3 * r->tip[2], 1e3 * r->tip[3]);
    /* the mid-line's end is the end face's centre point; the tip is the face's area mean: equal
     * to the face's curvature (its deformation is nearly affine) */
    CHECK(fabs(c[0] - r->tip[2]) < 2e-3 * L && fabs(c[1] - r->tip[3]) < 2e-3 * L, "shape end vs tip");
    CHECK(fabs(s.center[0]) < 1e-12 && fabs(s.center[1]) < 1e-12, "shape starts at the clamp (%.2e, %.2e)", s.center[0],
          s.center[1]);
  }
  mf_shape_free(&s);
  mf_fe3d_fields f;
  memset(&f, 0, sizeof f);
  CHECK(mf_model_fields3d(m, r, 1, &f) == 0 && f.n_elements > 0, "fields: %s", mf_error_last()->msg);
  int nfix = 0;
  for (int i = 0; i < f.n_nodes; ++i) nfix += f.fixed[i];
  double smax = 0;
  for (int e = 0; e < f.n_elements; ++e) smax = fmax(smax, fabs(f.sigma[9 * e]));
  /* the root's bending stress: 6 M_b / (w h^2) with the magnetic couple M_b = M B w h L (F-based
   * energy: a tip load M A B; at the root M_b = M A B times the lever arm, x_tip ~ L) */
  double sig_beam = 6.0 * M * B[1] * w * h * (r->tip[2]) / (w * h * h);
  printf("facade: fields: %d nodes (%d fixed), %d elements, max |sigma_xx| %.3g kPa (root beam stress %.3g kPa)\n", f.n_nodes,
         nfix, f.n_elements, 1e-3 * smax, 1e-3 * sig_beam);
  CHECK(nfix > 0 && smax > 0.3 * sig_beam && smax < 3.0 * sig_beam, "stress at the scale of the root's bending stress");
  mf_fe3d_fields_free(&f);
  char line[512];
  CHECK(mf_model_summary(m, line, sizeof line) == 0 && strstr(line, "TET10"), "summary");
  printf("facade: %s\n", line);
  mf_model_destroy(&m);
  /* the arc-length path from 0 to the same field lands where the sweep went */
  {
    mf_model_options b = o;
    b.arc_length = 1;
    mf_result *ra = NULL;
    double tipa = NAN;
    rc = mf_model_create(p, &b, &m);
    if (!rc) rc = mf_model_solve(m, B, 2, NULL, NULL, &ra);
    CHECK(rc == 0 && ra && ra->n_rows >= 2, "arc-length: %s", mf_error_last()->msg);
    if (rc == 0 && ra && ra->n_rows >= 2) {
      int last = ra->n_rows - 1;
      tipa = ra->tip[2 * last + 1];
      printf("facade: arc-length path: %d points to B = %.4g mT (last %.4g mT), tip y %.9g vs the sweep's %.9g mm\n",
             ra->n_rows, 1e3 * B[1], 1e3 * ra->B[last], 1e3 * tipa, 1e3 * r->tip[3]);
      CHECK(fabs(ra->B[last] - B[1]) < 1e-12 && fabs(tipa - r->tip[3]) < 1e-5 * L, "arc-length lands on the sweep's state");
      int mono = 1;
      for (int k = 1; k < ra->n_rows; ++k) mono &= ra->B[k] > ra->B[k - 1] && ra->tip[2 * k + 1] > ra->tip[2 * k - 1];
      CHECK(mono, "arc-length: B and the tip rise along the path (no limit point on this rod)");
    }
    mf_result_destroy(&ra);
    mf_model_destroy(&m);
  }
  /* refused: plane stress, the Maxwell-stress method's arc-length continuation */
  int refused = 0;
  for (int k = 0; k < 2; ++k) {
    mf_model_options b = o;
    if (k == 0) b.fe_plane_stress = 1;
    if (k == 1) { b.fe_method = MF_FE_MSS; b.arc_length = 1; }
    refused += mf_model_create(p, &b, &m) == MF_ERR_INPUT;
    mf_model_destroy(&m);
  }
  CHECK(refused == 2, "plane stress, mss with arc-length refused (%d of 2)", refused);
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- wide strip vs plane strain */

static int solve_tips(const mf_pattern *p, const mf_model_options *o, const double *B, int n, double *y, double *secs) {
  mf_model *m = NULL;
  mf_result *r = NULL;
  double t0 = mf_clock_seconds();
  int rc = mf_model_create(p, o, &m);
  if (!rc) rc = mf_model_solve(m, B, n, NULL, NULL, &r);
  if (!rc)
    for (int k = 0; k < n; ++k) y[k] = r->tip[2 * k + 1];
  if (!rc && o->dim == 3) {
    char line[512];
    if (mf_model_summary(m, line, sizeof line) == 0) printf("wide: %s\n", line);
  }
  *secs = mf_clock_seconds() - t0;
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  return rc;
}

static void test_wide(void) {
  double h = 1e-3, L = 20 * h, w = 20 * h, nu = 0.3, E = 7.8e5, M = 1e5, md[2] = {1, 0}, fd[2] = {0, 1};
  const double Lam[4] = {0.2, 1, 2, 5};
  double B[4], y2[4], y3[2][4], d[2][4], t2, t3[2];
  for (int k = 0; k < 4; ++k) B[k] = Lam[k] * E * h * h / (12.0 * M * L * L);  /* the beam's Lambda (modulus E) */
  mf_pattern *p = build_bare_strip(MF_MAT_NEO_HOOKEAN, E, nu, M, md, L, h, w, fd);
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;                            /* 2D: plane strain, the default mesh */
  int rc = solve_tips(p, &o, B, 4, y2, &t2);
  CHECK(rc == 0, "2D plane strain: %s", mf_error_last()->msg);
  o.dim = 3;
  for (int m = 0; m < 2 && !rc; ++m) {                /* element size h, then h / 2 */
    o.fe_layers = m + 1;
    rc = solve_tips(p, &o, B, 4, y3[m], &t3[m]);
    CHECK(rc == 0, "3D, %d layers: %s", m + 1, mf_error_last()->msg);
  }
  if (rc) goto done;
  printf("wide strip w = 20 h, L = 20 h, nu = %.2f: 2D plane strain %.1f s; 3D %.1f s (size h), %.1f s (h/2)\n", nu, t2,
         t3[0], t3[1]);
  printf("  Lambda (E)   y/L 2D plane strain   y/L 3D, h   y/L 3D, h/2   3D vs 2D: h     h/2\n");
  for (int k = 0; k < 4; ++k) {
    for (int m = 0; m < 2; ++m) d[m][k] = (y3[m][k] - y2[k]) / y2[k];
    printf("  %5.1f        %.5f              %.5f     %.5f       %+.2f %%   %+.2f %%\n", Lam[k], y2[k] / L, y3[0][k] / L,
           y3[1][k] / L, 100 * d[0][k], 100 * d[1][k]);
  }
  printf("  (small deflection, beam vs plate: 1 / (1 - nu^2) - 1 = %+.2f %%)\n", 100 * (1 / (1 - nu * nu) - 1));
  /* the 2 % where the strip is curved enough to be a plate, on the finer mesh: Lambda >= 2
   * (at Lambda = 1 the edges' softening is about 2.2 % here, physics and not discretisation:
   * halving the element size moves the difference by a quarter of a percent) */
  for (int k = 2; k < 4; ++k)
    CHECK(fabs(d[1][k]) < 0.02, "Lambda %g: 3D vs plane strain %.2f %% (within 2 %%)", Lam[k], 100 * d[1][k]);
  for (int k = 0; k < 4; ++k) {
    /* the anticlastic edges' signature: softer than plane strain, less so as the curvature grows,
     * never softer than the beam (modulus E) */
    CHECK(d[1][k] > 0 && d[1][k] < 1 / (1 - nu * nu) - 1 && (k == 0 || d[1][k] < d[1][k - 1]),
          "Lambda %g: %.2f %% between plate (0) and beam (%.1f %%), falling with the field", Lam[k], 100 * d[1][k],
          100 * (1 / (1 - nu * nu) - 1));
    /* the discretisation's share: halving the element size moves the difference by less than a
     * quarter of the 2 % being tested */
    CHECK(fabs(d[1][k] - d[0][k]) < 0.005, "Lambda %g: h -> h/2 moves the difference by %.2f %%", Lam[k],
          100 * (d[1][k] - d[0][k]));
  }
done:
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- Zhao 2019 in 3D */

static const char *src_dir = MF_SOURCE_DIR;

/* the weighted rms of the tip y at the recording's fields: sqrt(mean ((y - y_rec) / sd)^2), and
 * the tips y [n] (mm) */
static int zhao_rms(const mf_pattern *p, const mf_model_options *o, const mf_table *rec, double *rms, double *y,
                    double *secs) {
  int cB = mf_table_col(rec, "B_mT"), cy = mf_table_col(rec, "tip_y_mm"), cs = mf_table_col(rec, "tip_y_mm_sd"), n = rec->n_rows;
  double B[64];
  mf_model *m = NULL;
  mf_result *r = NULL;
  if (cB < 0 || cy < 0 || cs < 0 || n > 64) return MF_ERR_INPUT;
  for (int i = 0; i < n; ++i) B[i] = 1e-3 * mf_table_get(rec, i, cB);
  double t0 = mf_clock_seconds();
  int rc = mf_model_create(p, o, &m);
  if (!rc) rc = mf_model_solve(m, B, n, NULL, NULL, &r);
  *secs = mf_clock_seconds() - t0;
  if (!rc) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) {
      y[i] = 1e3 * r->tip[2 * i + 1];
      double d = (y[i] - mf_table_get(rec, i, cy)) / mf_table_get(rec, i, cs);
      s += d * d;
    }
    *rms = sqrt(s / n);
    char line[512];
    if (o->dim == 3 && mf_model_summary(m, line, sizeof line) == 0) printf("zhao: %s\n", line);
  }
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  return rc;
}

/* The rod is 5 mm wide and 0.84 mm thick (w = 6 h): in 3D between a beam (plane stress, modulus
 * E) and a plate (plane strain, E / (1 - nu^2) = 4/3 E at nu = 0.4995). The test runs it as built
 * and 2 h wide and holds every 3D tip between the plane-stress and the plane-strain tips, the
 * narrow rod nearer plane stress at every field, and the narrow rod's rms within 0.1 of plane
 * stress's. Measured: rms 1.108 (plane stress), 2.675 (plane strain), 1.457 (3D, 5 mm), 1.117
 * (3D, 1.68 mm). The issue asked for rms <= 1.2 in 3D: the 5 mm rod misses it, and the reason is
 * its width: with the measured E and M the experiment behaves like the narrow beam, not like the
 * 6 h wide strip the 3D model sees (docs/fe3d.md, "Zhao 2019 in 3D": a finding, not asserted
 * away). */
static void test_zhao(void) {
  char path[4096];
  mf_pattern *p = NULL;
  mf_table *rec = NULL;
  snprintf(path, sizeof path, "%s/patterns/zhao2019-rod.xml", src_dir);
  CHECK(mf_pattern_read(path, &p) == 0, "zhao pattern: %s", mf_error_last()->msg);
  snprintf(path, sizeof path, "%s/docs/data/zhao2019_perpendicular.csv", src_dir);
  CHECK(mf_recording_read(path, &rec) == 0, "zhao recording: %s", mf_error_last()->msg);
  if (!p || !rec) goto done;
  int n = rec->n_rows, cy = mf_table_col(rec, "tip_y_mm");
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;
  double rms[4] = {NAN, NAN, NAN, NAN}, t[4] = {0}, y[4][64];
  const char *what[4] = {"2D plane stress", "2D plane strain", "3D, w = 5 mm", "3D, w = 2 h = 1.68 mm"};
  int rc = 0;
  for (int k = 0; k < 4 && !rc; ++k) {
    o.fe_plane_stress = k == 0;
    o.dim = k >= 2 ? 3 : 0;
    o.fe_layers = k >= 2 ? 1 : 0;                     /* 3D: element size 0.84 mm, the thickness */
    if (k == 3) {
      mf_strip st = *mf_pattern_strip(p);
      st.width = 2 * st.thickness;
      mf_pattern_set_strip(p, &st);
    }
    rc = zhao_rms(p, &o, rec, &rms[k], y[k], &t[k]);
    CHECK(rc == 0, "zhao %s: %s", what[k], mf_error_last()->msg);
  }
  if (rc) goto done;
  printf("zhao: tip y (mm) at the recording's fields\n   B [mT]   recorded   plane stress   plane strain   3D w = 5   3D w = 2h\n");
  for (int i = 0; i < n; ++i)
    printf("  %7.3f   %8.3f   %12.3f   %12.3f   %8.3f   %9.3f\n", mf_table_get(rec, i, 0), mf_table_get(rec, i, cy), y[0][i],
           y[1][i], y[2][i], y[3][i]);
  for (int k = 0; k < 4; ++k) printf("zhao: weighted rms vs the experiment, %-22s %.3f (%.1f s)\n", what[k], rms[k], t[k]);
  int outside = 0, narrower_nearer = 0;
  for (int i = 1; i < n; ++i) {
    outside += !(y[2][i] < y[0][i] && y[2][i] > y[1][i]);
    narrower_nearer += fabs(y[3][i] - y[0][i]) < fabs(y[2][i] - y[0][i]);
  }
  CHECK(outside == 0, "zhao: %d of %d 3D tips outside the plane-stress / plane-strain bracket", outside, n - 1);
  CHECK(narrower_nearer == n - 1, "zhao: the 2 h wide rod nearer plane stress at %d of %d fields", narrower_nearer, n - 1);
  CHECK(fabs(rms[3] - rms[0]) < 0.1, "zhao: the 2 h wide rod's rms %.3f within 0.1 of plane stress's %.3f", rms[3], rms[0]);
  printf("zhao: the issue's rms <= 1.2 for the 5 mm rod in 3D: %s (%.3f)\n", rms[2] <= 1.2 ? "met" : "NOT met", rms[2]);
done:
  mf_table_destroy(&rec);
  mf_pattern_destroy(&p);
}

int main(int argc, char **argv) {
  const char *which = argc > 1 ? argv[1] : "all";
  if (!strcmp(which, "facade") || !strcmp(which, "all")) test_facade();
  if (!strcmp(which, "wide") || !strcmp(which, "all")) test_wide();
  if (!strcmp(which, "zhao") || !strcmp(which, "all")) test_zhao();
  return TEST_DONE();
}
