/* Pseudo-arc-length continuation of a strip (the MEK through engine/continuation.c) against the
 * MEK's own energy landscape.
 *
 * The strip (patterns/snap-strip.xml): clamped at x = 0, a 10 mm crease, a rigid 20 mm patch
 * magnetized along the strip, the end held at x = L - d (d = 0.2 mm; y and the rotation free),
 * gravity along -y, the field along +y. The MEK's unknowns are the crease's axial strain s and the
 * patch's angle theta; the end constraint
 *   x_tip = Lc (1 + s) sin(theta) / theta + ell cos(theta) = L - d
 * leaves one degree of freedom: s(theta) in closed form. The crease's stretch makes the
 * compressed strip a double well in theta (the straight strip is 0.2 mm too long), gravity
 * selects the lower well at B = 0, the field tilts the wells: an S-shaped equilibrium path with a
 * maximum of B (the snap up) and a minimum (the snap back, at a negative field).
 *
 * The landscape: Pi_red(theta; B) = Pi(s(theta), theta; B) with Pi from mf_mek_energy. Its slope
 * D = dPi/dtheta + dPi/ds s'(theta) (the energy's gradient and the closed-form s') is linear in
 * B, so the equilibria are B(theta) = -D(theta; 0) / (D(theta; 1 T) - D(theta; 0)); a fold point
 * is where D = 0 and dD/dtheta = 0 (two equilibria merge): found by bisection on dD/dtheta at
 * B = B(theta) from a grid bracket. Checked:
 *   1. two MF_EVENT_LIMIT rows, at the landscape's fold fields and angles;
 *   2. the rows between them unstable (n_negative = 1), the others stable, and every row's
 *      stability the sign of the landscape's curvature there;
 *   3. every row on the landscape's equilibrium curve, s consistent with the constraint;
 *   4. at fields from 5 to 35 mT, the path crosses each field as often as the landscape has
 *      equilibria there (3 between the folds, 1 above);
 *   5. the FE engine's Maxwell-stress method refuses --arc-length on a strip (the energy method
 *      traces it: fe.arc);
 *   6. allocation failures injected one by one leave no leak.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "build_pattern.h"
#include "mf_engine.h"
#include "test_util.h"

#define MM 1e-3
#define DEG (MF_PI / 180.0)

typedef struct {
  mf_model *m;
  double L, Lc, ell, d;
} land;

/* theta / sin(theta) and its derivative */
static void th_over_sin(double th, double *f, double *f1) {
  if (fabs(th) < 1e-4) {
    double t2 = th * th;
    *f = 1.0 + t2 / 6.0 + 7.0 * t2 * t2 / 360.0;
    *f1 = th / 3.0 + 7.0 * th * t2 / 90.0;
  } else {
    double s = sin(th), c = cos(th);
    *f = th / s;
    *f1 = (s - th * c) / (s * s);
  }
}

/* the crease strain s(theta) on the constraint and ds/dtheta */
static void strain(const land *l, double th, double *s, double *s1) {
  double f, f1, N = l->L - l->d - l->ell * cos(th), N1 = l->ell * sin(th);
  th_over_sin(th, &f, &f1);
  *s = N * f / l->Lc - 1.0;
  *s1 = (N1 * f + N * f1) / l->Lc;
}

/* dPi_red/dtheta at (theta, B) */
static double slope(const land *l, double th, double B) {
  double s, s1, g[2];
  strain(l, th, &s, &s1);
  double x[2] = {s, th};
  mf_mek_energy(l->m, B, x, NULL, g, NULL);
  return g[1] + g[0] * s1;
}

/* the equilibrium field at theta (the slope is linear in B) */
static double eq_field(const land *l, double th) {
  double D0 = slope(l, th, 0.0), D1 = slope(l, th, 1.0);
  return -D0 / (D1 - D0);
}

/* d2Pi_red/dtheta2 at (theta, B), central differences of the slope */
static double curvature(const land *l, double th, double B) {
  const double h = 1e-6;
  return (slope(l, th + h, B) - slope(l, th - h, B)) / (2.0 * h);
}

/* the landscape's curvature on its equilibrium curve: zero at a fold point */
static double fold_fn(const land *l, double th) { return curvature(l, th, eq_field(l, th)); }

/* fold points in [a, b] (grid step h, then bisection): angles th[], fields B[]; returns the count */
static int landscape_folds(const land *l, double a, double b, double h, double *th, double *B, int max) {
  int n = 0;
  double x0 = a, f0 = fold_fn(l, a);
  for (double x1 = a + h; x1 <= b && n < max; x1 += h) {
    double f1 = fold_fn(l, x1);
    if (f0 * f1 < 0) {
      double lo = x0, hi = x1, flo = f0;
      for (int it = 0; it < 100 && hi - lo > 1e-15; ++it) {
        double mid = 0.5 * (lo + hi), fm = fold_fn(l, mid);
        if ((fm < 0) == (flo < 0)) { lo = mid; flo = fm; } else hi = mid;
      }
      th[n] = 0.5 * (lo + hi);
      B[n] = eq_field(l, th[n]);
      n++;
    }
    x0 = x1;
    f0 = f1;
  }
  return n;
}

/* equilibria at field B on the grid (sign changes of the slope) */
static int landscape_equilibria(const land *l, double B, double a, double b, double h) {
  int n = 0;
  double f0 = slope(l, a, B);
  for (double x = a + h; x <= b; x += h) {
    double f1 = slope(l, x, B);
    if (f0 * f1 < 0) n++;
    f0 = f1;
  }
  return n;
}

static mf_pattern *snap_strip(void) {
  strip_spec s;
  memset(&s, 0, sizeof s);
  s.length = 30 * MM; s.thickness = 1 * MM; s.width = 10 * MM;
  s.E_sub = 1e6; s.rho_sub = 1040;
  s.E_mae = 1.45e6; s.rho_mae = 2354; s.M = 60000;
  s.n = 1; s.at[0] = 10 * MM; s.len[0] = 20 * MM; s.thick[0] = 1 * MM; s.mdir[0][0] = 1;
  s.field_dir[1] = 1;
  s.gravity = 1; s.g[1] = -9.81;
  s.displace = 1; s.displace_has[0] = 1; s.displace_value[0] = -0.2 * MM;
  return build_strip(&s);
}

static void test_snap(void) {
  mf_pattern *p = snap_strip();
  mf_model *m = NULL, *mf = NULL;
  mf_result *r = NULL;
  CHECK(p != NULL, "build the strip");
  if (!p) return;
  mf_model_options o;
  mf_model_options_default(&o);
  o.arc_length = 1;
  CHECK(mf_model_create(p, &o, &m) == 0, "model: %s", mf_error_last()->msg);
  if (!m) goto done;
  CHECK(mf_model_n_state(m) == 2, "two unknowns (strain, angle): %d", mf_model_n_state(m));
  land l = {m, 30 * MM, 10 * MM, 20 * MM, 0.2 * MM};
  /* the landscape's fold points */
  double lth[4], lB[4];
  int nl = landscape_folds(&l, -0.3, 0.3, 1e-4, lth, lB, 4);
  for (int i = 0; i < nl; ++i) printf("landscape: fold %d at B = %.9f mT, theta = %.7f deg\n", i + 1, lB[i] * 1e3, lth[i] / DEG);
  CHECK(nl == 2 && lth[0] < 0 && lth[1] > 0 && lB[0] > 0 && lB[1] < lB[0], "two folds: a maximum of B at theta < 0, a minimum at theta > 0");
  if (nl != 2) goto done;

  /* the arc-length path from 0 to 40 mT */
  const double Bs[2] = {0.0, 40e-3};
  CHECK(mf_model_solve(m, Bs, 2, NULL, NULL, &r) == 0, "arc-length solve: %s", mf_error_last()->msg);
  if (!r) goto done;
  int n = r->n_rows, lim[4], nlim = 0, branch = 0, back = 0;
  CHECK(n > 20 && r->B[n - 1] == Bs[1], "path of %d rows ends at 40 mT: %.9g mT", n, r->B[n - 1] * 1e3);
  for (int i = 0; i < n; ++i) {
    if (r->event[i] == MF_EVENT_LIMIT && nlim < 4) lim[nlim++] = i;
    if (r->event[i] == MF_EVENT_BRANCH) branch++;
    if (i > 0 && r->B[i] < r->B[i - 1]) back++;
  }
  CHECK(nlim == 2 && branch == 0, "two limit points (%d), no bifurcation hint (%d)", nlim, branch);
  CHECK(back >= 5, "the path goes back in field between the limit points: %d steps", back);
  if (nlim != 2) goto done;
  /* 1. the limit rows at the landscape's folds. Every path point is converged to a scaled
   * residual of 1e-11: a residual torque up to 1e-11 x the force scale (k + |B| m + g mass L =
   * 7.9e-4 N m at 40 mT) on each of the two unknowns, i.e. a reduced slope up to 1.35 x that (|s'|
   * <= 0.35 on the path), over dD/dB = -m cos(theta) (m = 0.012 A m^2): the point is within
   * dB_tol = 9e-13 T of the equilibrium curve B(theta). The regula falsi ends at |dB/ds| <= 1e-10 of
   * the span, where B(s) is stationary to far below that; so the limit field is within 2 dB_tol of
   * the fold's (2e-10 relative at the smaller, 10.6 mT), and the limit angle, B being flat in theta
   * there, within sqrt(4 dB_tol / |B''|) of the fold's (B'' from the landscape) */
  const double dB_tol = 9e-13;
  double worst_lB = 0, worst_lth = 0, tol_th = INFINITY;
  for (int j = 0; j < 2; ++j) {
    int i = lim[j];
    const double h = 1e-3;
    double B2 = (eq_field(&l, lth[j] + h) - 2 * lB[j] + eq_field(&l, lth[j] - h)) / (h * h);
    double th = r->fold[i], eB = fabs(r->B[i] - lB[j]), et = fabs(th - lth[j]);
    tol_th = fmin(tol_th, sqrt(4 * dB_tol / fabs(B2)));
    printf("path: limit %d at B = %.9f mT (landscape %.9f: error %.1e mT), theta = %.7f deg (landscape %.7f: error %.1e rad); "
           "B'' = %.3g T/rad^2\n", j + 1, r->B[i] * 1e3, lB[j] * 1e3, eB * 1e3, th / DEG, lth[j] / DEG, et, B2);
    worst_lB = fmax(worst_lB, eB);
    worst_lth = fmax(worst_lth, et);
  }
  CHECK(worst_lB < 2 * dB_tol, "limit fields at the landscape's folds: worst error %.2e mT (tolerance %.1e)", worst_lB * 1e3,
        2 * dB_tol * 1e3);
  CHECK(worst_lth < tol_th, "limit angles at the landscape's folds: worst %.2e rad (tolerance %.1e)", worst_lth, tol_th);
  /* 2. and 3. stability and position of every row */
  int bad_between = 0, bad_outside = 0, bad_curv = 0, between = 0;
  double worst_B = 0, worst_s = 0;
  for (int i = 0; i < n; ++i) {
    double th = r->fold[i], s, s1;
    strain(&l, th, &s, &s1);
    worst_s = fmax(worst_s, fabs(r->state[2 * i] - s));
    worst_B = fmax(worst_B, fabs(r->B[i] - eq_field(&l, th)));
    if (i == lim[0] || i == lim[1]) continue;
    if (i > lim[0] && i < lim[1]) { between++; bad_between += r->n_negative[i] != 1; }
    else bad_outside += r->n_negative[i] != 0;
    bad_curv += (curvature(&l, th, r->B[i]) < 0) != (r->n_negative[i] == 1);
  }
  printf("path: %d rows, %d between the limit points; worst |B - B(theta)| %.2e mT, worst |s - s(theta)| %.2e\n", n, between,
         worst_B * 1e3, worst_s);
  CHECK(between >= 5 && bad_between == 0, "the %d rows between the limit points unstable (n_negative = 1): %d not", between,
        bad_between);
  CHECK(bad_outside == 0, "the rows outside the limit points stable: %d not", bad_outside);
  CHECK(bad_curv == 0, "every row's stability is the sign of the landscape's curvature: %d differ", bad_curv);
  CHECK(worst_B < dB_tol, "every row on the landscape's equilibrium curve: %.2e mT (tolerance %.1e)", worst_B * 1e3, dB_tol * 1e3);
  /* the constraint residual: 1e-11 of the length, 3e-13 m, over dx_tip/ds = Lc = 10 mm */
  CHECK(worst_s < 5e-11, "every row's strain on the end constraint: %.2e", worst_s);
  /* 4. crossings of the path vs equilibria of the landscape */
  const double Bt[5] = {5e-3, 15e-3, 25e-3, 30e-3, 35e-3};
  for (int k = 0; k < 5; ++k) {
    int cross = 0, neq = landscape_equilibria(&l, Bt[k], -0.5, 0.5, 1e-4);
    for (int i = 0; i + 1 < n; ++i) cross += (r->B[i] - Bt[k]) * (r->B[i + 1] - Bt[k]) < 0;
    printf("B = %4.1f mT: the landscape has %d equilibria, the path crosses %d times\n", Bt[k] * 1e3, neq, cross);
    CHECK(neq == cross && neq == (Bt[k] < lB[0] ? 3 : 1), "B = %g mT: %d equilibria, %d crossings", Bt[k] * 1e3, neq, cross);
  }
  /* 5. the FE's Maxwell-stress method refuses it (the energy method traces it: fe.arc) */
  o.engine = MF_ENGINE_FE;
  o.fe_method = MF_FE_MSS;
  int rc = mf_model_create(p, &o, &mf);
  CHECK(rc == MF_ERR_INPUT && mf == NULL && strstr(mf_error_last()->msg, "FE engine"), "the FE (--method mss) refuses --arc-length: %d \"%s\"", rc,
        mf_error_last()->msg);
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_model_destroy(&mf);
  mf_pattern_destroy(&p);
}

/* every allocation of a strip's arc-length solve (model creation included; steps of 0.002 so the
 * result grows past its first 64 rows) made to fail in turn: MF_ERR_MEMORY, nothing leaks */
static void test_alloc_failures(void) {
  mf_pattern *p = snap_strip();
  const double Bs[2] = {0.0, 40e-3};
  CHECK(p != NULL, "build the strip");
  if (!p) return;
  mf_model_options o;
  mf_model_options_default(&o);
  o.arc_length = 1;
  o.arc_step = 0.002;
  long live0 = mf_alloc_live();
  int failures = 0, ok = 0, bad = 0, rows = 0;
  for (long k = 1; k < 2000 && !ok; ++k) {
    mf_model *m = NULL;
    mf_result *r = NULL;
    mf_alloc_fail_after(k);
    int err = mf_model_create(p, &o, &m);
    if (!err) err = mf_model_solve(m, Bs, 2, NULL, NULL, &r);
    mf_alloc_fail_after(0);
    if (err == 0) { ok = 1; rows = r ? r->n_rows : 0; }
    else if (err == MF_ERR_MEMORY) failures++;
    else bad++;
    mf_result_destroy(&r);
    mf_model_destroy(&m);
    if (mf_alloc_live() != live0) { bad++; break; }
  }
  printf("allocation failures: %d injected, then a clean solve of %d rows\n", failures, rows);
  CHECK(ok && bad == 0 && rows > 64, "allocation failures: %d injected, all clean (MF_ERR_MEMORY, no leak); bad %d; rows %d",
        failures, bad, rows);
  mf_pattern_destroy(&p);
}

int main(void) {
  test_snap();
  test_alloc_failures();
  return TEST_DONE();
}
