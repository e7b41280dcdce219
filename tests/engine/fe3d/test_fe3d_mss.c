/* The Maxwell-stress method in 3D (engine/fe3d/fe3d_mss.c, docs/mss.md "Maxwell stress in 3D"):
 *
 *   applied  self-field 0 (the applied field's interaction with the magnetization only) against the
 *            energy method on the same structure mesh, a clamped rod (h = 1 mm, w = 2 mm, nu = 0.3,
 *            M along it, the field across) in the linear range (tip / L ~ 1 %). The two load the rod
 *            with the same couple m x B_a but distribute it differently: the energy method's -(F M).B
 *            as a shear traction M B on the end faces (its Piola stress B (x) M), the Maxwell stress
 *            as the Amperian surface currents' axial tractions -+ M B on the top and bottom faces, a
 *            distributed couple without shear. So the energy method's tip deflection is larger by the
 *            shear deflection of a tip-loaded cantilever, E h^2 / (4 kappa G L^2) of the bending one
 *            (Timoshenko, kappa = 10 (1 + nu) / (12 + 11 nu)): asserted within 0.5 % at L/h = 16,
 *            the difference scaling as (h/L)^2 (its ratio between L/h = 8 and 16 is 4 within 10 %),
 *            and of Timoshenko's size within 25 % (the full clamp restrains the section's warping,
 *            which lowers the shear deflection), at two meshes (one and two layers) alike;
 *   self     the full stress on the bent rod: the self-field's part of the nodal forces (self-field 1
 *            less 0) is internal, its net force and torque below 1 % of its own scale (sum |f| and
 *            sum |x| |f|); and the full method solves, its tip below the applied-field-only one (as in
 *            2D, where the self-field also lowers the deflection; measured 6.4 % at L/h 8).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe3d/fe3d_internal.h"
#include "mf_mesh3d.h"
#include "mf_pattern.h"
#include "build_pattern.h"
#include "test_util.h"

static const double H_ = 1e-3, W_ = 2e-3, E_ = 9e5, NU_ = 0.3, M_ = 1e5;

/* a clamped rod L/h long in its air box (margin one length), split: the energy model a, the
 * Maxwell-stress model b (self-field factor self) on the same structure mesh */
static int rod_models(double LH, int layers, double self, int accel, mf_pattern **p, mf_fe3d **a, mf_fe3d **b, int *n_air) {
  double md[2] = {1, 0}, fd[2] = {0, 1};
  mf_model_options o;
  memset(&o, 0, sizeof o);                         /* zero: the defaults */
  o.fe_mss_accel = accel;
  mf_mesh3d *full = NULL, *sub = NULL;
  mf_mesh3d_options mo;
  mf_mesh3d_info info;
  int *nf = NULL, *ef = NULL, rc;
  *p = build_bare_strip(MF_MAT_NEO_HOOKEAN, E_, NU_, M_, md, LH * H_, H_, W_, fd);
  if (!*p) return MF_ERR_MEMORY;
  mf_mesh3d_options_default(&mo);
  mo.layers = layers;
  mo.air = 1.0;
  rc = mf_mesh3d_build(*p, &mo, &full, &info);
  if (!rc) rc = fe3d_mss_split(full, &sub, &nf, &ef);
  if (!rc) rc = mf_fe3d_create(*p, sub, NULL, a);
  if (!rc) rc = mf_fe3d_create(*p, sub, NULL, b);
  if (!rc) { rc = fe3d_mss_create(*b, *p, full, nf, ef, &o); nf = ef = NULL; }
  if (!rc) *fe3d_mss_self(*b) = self;
  *n_air = info.air_elements;
  free(nf);
  free(ef);
  mf_mesh3d_destroy(&sub);
  mf_mesh3d_destroy(&full);
  return rc;
}

/* the tip deflections (m) of both models at B [n]; 0 or an error */
static int tips(mf_fe3d *a, mf_fe3d *b, const double *B, int n, double *ya, double *yb, mf_result **rb_out) {
  mf_result *ra = NULL, *rb = NULL;
  int rc = mf_fe3d_solve(a, B, n, NULL, NULL, &ra);
  if (!rc) rc = mf_fe3d_solve(b, B, n, NULL, NULL, &rb);
  for (int i = 0; !rc && i < n; ++i) { ya[i] = ra->tip[2 * i + 1]; yb[i] = rb->tip[2 * i + 1]; }
  mf_result_destroy(&ra);
  if (rb_out) *rb_out = rb;
  else mf_result_destroy(&rb);
  return rc;
}

static void run_applied(void) {
  double kappa = 10 * (1 + NU_) / (12 + 11 * NU_), G = E_ / (2 * (1 + NU_)), LHs[2] = {8, 16};
  printf("self-field 0 vs the energy method, clamped rod h = 1 mm, w = 2 mm, nu = 0.3 (tip / L ~ 1 %%)\n"
         "  layers  L/h  TET10  air   energy tip (mm)  MSS tip (mm)  energy / MSS - 1  Timoshenko E h^2/(4 kappa G L^2)\n");
  for (int layers = 1; layers <= 2; ++layers) {
    double d[2] = {NAN, NAN};
    for (int k = 0; k < 2; ++k) {
      double LH = LHs[k], L = LH * H_;
      /* a field that bends the rod to about 1 % of its length: beta = 12 M B L^2 / (E h^2) = 0.02 */
      double B[2] = {0.0, 0.02 * E_ * H_ * H_ / (12 * M_ * L * L)}, ya[2], yb[2];
      mf_pattern *p = NULL;
      mf_fe3d *a = NULL, *b = NULL;
      int n_air = 0, rc = rod_models(LH, layers, 0.0, MF_MSS_ACCEL_IQN, &p, &a, &b, &n_air);
      if (!rc) rc = tips(a, b, B, 2, ya, yb, NULL);
      CHECK(rc == 0, "L/h %g, %d layers: %s", LH, layers, mf_error_last()->msg);
      if (!rc) {
        d[k] = ya[1] / yb[1] - 1;
        double tim = E_ * H_ * H_ / (4 * kappa * G * L * L);
        printf("  %d       %4.0f  %5d  %5d  %.6f         %.6f      %.4f %%          %.4f %%\n", layers, LH, a->n_elem, n_air,
               1e3 * ya[1], 1e3 * yb[1], 100 * d[k], 100 * tim);
        CHECK(fabs(ya[1] / L - 0.01) < 0.005, "L/h %g: the linear range (tip / L = %.4f)", LH, ya[1] / L);
        CHECK(fabs(d[k] / tim - 1) < 0.25, "L/h %g, %d layers: the difference %.4f %% is Timoshenko's shear deflection %.4f %% "
              "within 25 %%", LH, layers, 100 * d[k], 100 * tim);
        if (LH == 16) CHECK(fabs(d[k]) < 0.005, "L/h 16, %d layers: MSS (self-field 0) within 0.5 %% of the energy method (%.3f %%)",
                            layers, 100 * d[k]);
      }
      mf_fe3d_destroy(&a);
      mf_fe3d_destroy(&b);
      mf_pattern_destroy(&p);
    }
    printf("  %d layer(s): the difference falls by %.3f from L/h 8 to 16 ((h/L)^2: 4)\n", layers, d[0] / d[1]);
    CHECK(fabs(d[0] / d[1] / 4 - 1) < 0.1, "%d layers: the difference scales as (h/L)^2 (ratio %.3f, 4 within 10 %%)", layers,
          d[0] / d[1]);
  }
}

/* the full-stress sweep with Aitken's relaxation instead of the quasi-Newton: the same equilibria
 * (both stop when the forces' last change would move the structure by 1e-4 of its largest
 * displacement: the tips agree to a few times that; asserted 0.5 %), in more iterations */
static void accelerators(double LH) {
  double L = LH * H_, B0 = E_ * H_ * H_ / (12 * M_ * L * L), B[6] = {0, 0.3 * B0, 0.6 * B0, 0.9 * B0, 1.2 * B0, 1.5 * B0};
  double y[2][6], ya[6];
  long its[2] = {0, 0};
  int accel[2] = {MF_MSS_ACCEL_IQN, MF_MSS_ACCEL_AITKEN}, rc = 0;
  for (int m = 0; m < 2 && !rc; ++m) {
    mf_pattern *p = NULL;
    mf_fe3d *a = NULL, *b = NULL;
    mf_fe3d_mss_stats st;
    int n_air = 0;
    rc = rod_models(LH, 1, 1.0, accel[m], &p, &a, &b, &n_air);
    if (!rc) rc = tips(a, b, B, 6, ya, y[m], NULL);
    CHECK(rc == 0, "full MSS, accelerator %d: %s", accel[m], mf_error_last()->msg);
    fe3d_mss_get_stats(b, &st);
    its[m] = st.staggered_iters;
    mf_fe3d_destroy(&a);
    mf_fe3d_destroy(&b);
    mf_pattern_destroy(&p);
  }
  if (rc) return;
  double d = 0.0;
  for (int i = 1; i < 6; ++i) d = fmax(d, fabs(y[1][i] / y[0][i] - 1));
  printf("accelerators, L/h 8 rod swept to tip / L = %.2f in 5 steps: quasi-Newton %ld staggered iterations, Aitken %ld; "
         "tips differ by %.2e at most\n", y[0][5] / L, its[0], its[1], d);
  CHECK(d < 5e-3, "the same equilibria: the tips differ by %.3f %% (0.5 %%)", 100 * d);
  CHECK(its[0] < its[1], "the quasi-Newton takes fewer staggered iterations: %ld vs %ld", its[0], its[1]);
}

/* The air motion's base and the equilibrium. At one bent state the forces with the air's motion
 * based on that state and on the undeformed mesh differ (the air elements' share of the magnet's
 * surface traction, handed back by the base-dependent adjoint), by about the same fraction of |f|
 * on both meshes: the nodal force vector is no measure of convergence (the stop test is the
 * response). The equilibrium re-found from the other base moves by a discretisation error that
 * falls with the mesh: 4.8e-3 of the largest displacement with one layer, 7.9e-4 with two
 * (measured; O(h^2) expected of quadratic elements, asserted a fall by 4 at least). Fills the
 * nodal difference d and the move du / |u|. */
static int rebase_move(double LH, int layers, double *d, double *move) {
  double L = LH * H_, B0 = E_ * H_ * H_ / (12 * M_ * L * L), B[6] = {0, 0.3 * B0, 0.6 * B0, 0.9 * B0, 1.2 * B0, 1.5 * B0};
  mf_pattern *p = NULL;
  mf_fe3d *a = NULL, *b = NULL;
  mf_result *r = NULL;
  double *u = NULL, *f1 = NULL, *f2 = NULL;
  int n_air = 0, rc = rod_models(LH, layers, 1.0, MF_MSS_ACCEL_IQN, &p, &a, &b, &n_air);
  if (!rc) rc = mf_fe3d_solve(b, B, 6, NULL, NULL, &r);
  if (rc) goto done;
  int n = b->n_state, its = 0, neg = 0;
  double res = 0.0, t = 0.0, du = 0.0, um = 0.0;
  char why[512] = "";
  u = calloc((size_t)n, sizeof *u);
  f1 = calloc((size_t)n, sizeof *f1);
  f2 = calloc((size_t)n, sizeof *f2);
  memcpy(u, r->state + 5 * (size_t)n, (size_t)n * sizeof *u);
  rc = fe3d_mss_forces(b, B[5], u, f1);
  fe3d_mss_begin(b);                                /* the air's motion from the undeformed mesh */
  if (!rc) rc = fe3d_mss_forces(b, B[5], u, f2);
  if (!rc) rc = fe3d_mss_equilibrate(b, B[5], u, &its, &res, &neg, why, sizeof why);
  if (rc) goto done;
  *d = 0.0;
  for (int i = 0; i < n; ++i) { *d += (f1[i] - f2[i]) * (f1[i] - f2[i]); t += f1[i] * f1[i]; }
  *d = sqrt(*d / t);
  for (int k = 0; k < b->n_free; ++k) {
    int i = b->fdof[k];
    du = fmax(du, fabs(u[i] - r->state[5 * (size_t)n + i]));
    um = fmax(um, fabs(u[i]));
  }
  *move = du / um;
  printf("%d layer(s), tip / L = %.2f: the forces at one state from two air-motion bases differ by %.2e of |f|; the "
         "equilibrium re-found from the undeformed base moved by %.2e of the largest displacement\n", layers,
         r->tip[2 * 5 + 1] / L, *d, *move);
done:
  free(u);
  free(f1);
  free(f2);
  mf_result_destroy(&r);
  mf_fe3d_destroy(&a);
  mf_fe3d_destroy(&b);
  mf_pattern_destroy(&p);
  return rc;
}

static void rebase_invariance(double LH) {
  double d[2] = {NAN, NAN}, mv[2] = {NAN, NAN};
  int rc = rebase_move(LH, 1, &d[0], &mv[0]);
  if (!rc) rc = rebase_move(LH, 2, &d[1], &mv[1]);
  CHECK(rc == 0, "rebase: %s", mf_error_last()->msg);
  if (rc) return;
  CHECK(d[0] > 1e-3 && d[1] > 1e-3 && fabs(d[1] / d[0] - 1) < 0.5, "the nodal forces' base dependence does not fall with the "
        "mesh: %.2e, %.2e (measured 5.1e-3, 5.4e-3)", d[0], d[1]);
  CHECK(mv[0] / mv[1] > 4.0, "the equilibrium's does: %.2e -> %.2e, a factor %.1f (O(h^2): 4)", mv[0], mv[1], mv[0] / mv[1]);
}

static void run_self(void) {
  double LH = 8, L = LH * H_, B[2] = {0.0, 0.3 * E_ * H_ * H_ / (12 * M_ * L * L)}, ya[2], y1[2], y0[2];
  mf_pattern *p = NULL;
  mf_fe3d *a = NULL, *b = NULL;
  mf_result *r = NULL;
  int n_air = 0, rc = rod_models(LH, 1, 1.0, MF_MSS_ACCEL_IQN, &p, &a, &b, &n_air);
  if (!rc) rc = tips(a, b, B, 2, ya, y1, &r);
  CHECK(rc == 0, "full MSS: %s", mf_error_last()->msg);
  if (rc) goto done;
  mf_fe3d_mss_stats st;
  fe3d_mss_get_stats(b, &st);
  /* the bent state of the full method: the self part of its nodal forces */
  int n = b->n_state;
  double *u = r->state + (size_t)n, *f1 = calloc((size_t)n, sizeof *f1), *f0 = calloc((size_t)n, sizeof *f0);
  rc = fe3d_mss_forces(b, B[1], u, f1);
  *fe3d_mss_self(b) = 0.0;
  if (!rc) rc = fe3d_mss_forces(b, B[1], u, f0);
  CHECK(rc == 0, "forces: %s", mf_error_last()->msg);
  double F[3] = {0, 0, 0}, T[3] = {0, 0, 0}, sf = 0, st_ = 0;
  for (int i = 0; !rc && i < b->n_nodes; ++i) {
    double x[3], d[3];
    for (int c = 0; c < 3; ++c) { x[c] = b->X[3 * i + c] + u[3 * i + c]; d[c] = f1[3 * i + c] - f0[3 * i + c]; F[c] += d[c]; }
    T[0] += x[1] * d[2] - x[2] * d[1];
    T[1] += x[2] * d[0] - x[0] * d[2];
    T[2] += x[0] * d[1] - x[1] * d[0];
    double dn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    sf += dn;
    st_ += dn * sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  }
  double eF = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]) / sf, eT = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]) / st_;
  printf("the rod bent by the full stress (L/h 8, tip / L = %.3f; %ld staggered iterations in %d equilibria, %d field solves): "
         "its self-field forces: net force %.2e of sum |f|, net torque %.2e of sum |x| |f| (sum |f| = %.3g mN)\n",
         y1[1] / L, st.staggered_iters, st.equilibria, st.field_solves, eF, eT, 1e3 * sf);
  CHECK(!rc && eF < 0.01 && eT < 0.01, "the self-field's forces are internal: net force %.3g, torque %.3g (1 %%)", eF, eT);
  free(f1);
  free(f0);
  /* the applied-field-only run on the same models: the full tip is smaller */
  mf_result_destroy(&r);
  rc = tips(a, b, B, 2, ya, y0, NULL);
  CHECK(rc == 0 && y1[1] < y0[1], "the self-field lowers the deflection: tip %.4f mm (full) < %.4f mm (applied only)", 1e3 * y1[1],
        1e3 * y0[1]);
  printf("tip: energy method %.4f mm, MSS applied only %.4f mm, MSS full %.4f mm (%.2f %% less)\n", 1e3 * ya[1], 1e3 * y0[1],
         1e3 * y1[1], 100 * (1 - y1[1] / y0[1]));
  accelerators(LH);
done:
  mf_result_destroy(&r);
  mf_fe3d_destroy(&a);
  mf_fe3d_destroy(&b);
  mf_pattern_destroy(&p);
}

int main(int argc, char **argv) {
  const char *what = argc > 1 ? argv[1] : "applied";
  if (strcmp(what, "applied") == 0) run_applied();
  else if (strcmp(what, "self") == 0) run_self();
  else if (strcmp(what, "rebase") == 0) rebase_invariance(8);
  else CHECK(0, "unknown test %s", what);
  return TEST_DONE();
}
