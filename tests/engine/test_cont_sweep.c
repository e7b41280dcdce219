/* The continuation driver's field sweep (engine/cont_sweep.c) on a problem with a closed form:
 * one unknown x with the energy  Pi = x^4/4 - x^2/2 - (B + f t) x,  equilibria  g = x^3 - x - c = 0,
 * c = B + f t (a field B and a dead load f ramped by the load factor t). From x = -1 at rest the
 * lower branch exists while c < c* = 2 / (3 sqrt 3) = 0.3849; past it the state must snap to
 * the upper branch, and on the way back it stays there (hysteresis) until c < -c*. The roots of
 * the cubic (trigonometric / Cardano formulas) are what every row is checked against.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "continuation.h"
#include "test_util.h"

#define F_LOAD 0.1           /* the dead load at t = 1 */
#define C_STAR 0.38490017945975050  /* 2 / (3 sqrt 3) */

typedef struct {
  double t;                  /* load factor */
  double refuse_above;       /* T: equilibrate fails above this field (INFINITY: never) */
  int newton_calls, stop_after;
} toy;

/* the lowest (which = -1) or highest (+1) real root of x^3 - x - c */
static double root(double c, int which) {
  if (27.0 * c * c < 4.0) {                   /* three real roots: x_k = 2/sqrt3 cos(phi/3 - 2 pi k/3) */
    double phi = acos(c * 1.5 * sqrt(3.0));
    double r0 = 2.0 / sqrt(3.0) * cos(phi / 3.0), r2 = 2.0 / sqrt(3.0) * cos(phi / 3.0 - 4.0 * MF_PI / 3.0);
    return which > 0 ? r0 : r2;
  }
  double s = sqrt(c * c / 4.0 - 1.0 / 27.0);  /* one real root (Cardano) */
  return cbrt(c / 2.0 + s) + cbrt(c / 2.0 - s);
}

static double energy(double x, double c) { return 0.25 * x * x * x * x - 0.5 * x * x - c * x; }

static void set_load(void *ctx, double t) { ((toy *)ctx)->t = t; }

static int equilibrate(void *ctx, double B, double *x, int *iters, double *res, char *why, size_t nwhy) {
  toy *T = ctx;
  double c = B + F_LOAD * T->t;
  T->newton_calls++;
  *iters = 0;
  if (B > T->refuse_above) { snprintf(why, nwhy, "refused by the test"); *res = 1.0; return MF_NOT_CONVERGED; }
  /* Newton on g with the curvature kept positive (a minimiser, like the engines': it leaves an
   * unstable state for a well) and backtracking on the energy */
  for (int it = 0; it < 100; ++it) {
    double g = x[0] * x[0] * x[0] - x[0] - c, dg = fmax(3.0 * x[0] * x[0] - 1.0, 1e-6);
    *res = fabs(g);
    if (*res <= 1e-13) { *iters = it; return 0; }
    double dx = -g / dg, a = 1.0, P0 = energy(x[0], c);
    while (a > 1e-8 && energy(x[0] + a * dx, c) > P0 - 1e-4 * a * g * g / dg) a *= 0.5;
    x[0] += a * dx;
  }
  snprintf(why, nwhy, "Newton did not converge");
  return MF_NOT_CONVERGED;
}

/* a step may move x by 0.3 at most; past that, only the smallest step may (a snap) */
static int judge(void *ctx, const double *x0, const double *x1, int tiny, char *why, size_t nwhy) {
  (void)ctx;
  if (fabs(x1[0] - x0[0]) <= 0.3) return MF_STEP_ACCEPT;
  if (tiny) return MF_STEP_SNAP;
  snprintf(why, nwhy, "jump");
  return MF_STEP_REJECT;
}

static int row(void *ctx, mf_result *r, int k, double B, double *x, int iters, int event) {
  (void)ctx;
  r->B[k] = B;
  r->fold[k] = x[0];
  r->iterations[k] = iters;
  r->event[k] = event;
  r->n_rows = k + 1;
  return 0;
}

static int stop(void *ctx, int done, int total) {
  (void)total;
  return done >= ((toy *)ctx)->stop_after;
}

static void problem(toy *T, int secant, int ramp, mf_sweep_problem *pb) {
  memset(pb, 0, sizeof *pb);
  pb->name = "toy";
  pb->nx = 1;
  pb->ctx = T;
  pb->set_load = set_load;
  pb->ramp = ramp;
  pb->equilibrate = equilibrate;
  pb->judge = judge;
  pb->row = row;
  pb->secant = secant;
  pb->grow_after_cut = 1;
  pb->hmin_field = 1e-6;
  pb->hmin_load = 1e-6;
}

/* every row on the branch it must be on: lower until c passes c*, then upper (upward), and
 * after the turn at the top the upper branch all the way down (c stays above -c*) */
static void check_rows(const mf_result *r, const double *B, int n, const char *what) {
  int snapped = 0, n_snap = 0, bad_land = 0;
  double err = 0.0;
  for (int k = 0; k < n; ++k) {
    double c = B[k] + F_LOAD;
    if (!snapped && c > C_STAR) snapped = 1;
    if (r->event[k] == MF_EVENT_SNAP) n_snap++;
    if (snapped && k > 0 && B[k - 1] + F_LOAD <= C_STAR && c > C_STAR)
      CHECK(r->event[k] == MF_EVENT_SNAP, "%s: row %d (B %.3f, first past c*) flagged as a snap (event %d)", what, k, B[k],
            r->event[k]);
    err = fmax(err, fabs(r->fold[k] - root(c, snapped ? 1 : -1)));
    bad_land += r->B[k] != B[k];
  }
  CHECK(r->n_rows == n, "%s: all %d rows (%d)", what, n, r->n_rows);
  CHECK(err < 1e-10, "%s: every row on its branch's closed-form root (max error %.2e)", what, err);
  CHECK(n_snap == 1, "%s: exactly one snap row (%d)", what, n_snap);
  CHECK(bad_land == 0, "%s: every row lands on its field exactly (%d do not)", what, bad_land);
}

int main(void) {
  /* up to 0.5 and back down to 0 in steps of 0.05 (21 rows) */
  double B[21];
  int n = 21;
  for (int k = 0; k < n; ++k) B[k] = 0.05 * (k <= 10 ? k : 20 - k);
  for (int secant = 0; secant <= 1; ++secant) {
    toy T = {0.0, INFINITY, 0, 0};
    mf_sweep_problem pb;
    mf_sweep_stats st;
    mf_result *r = NULL;
    double x = -1.0;
    problem(&T, secant, 1, &pb);
    CHECK(mf_result_create(n, 1, 1, 0, 1, &r) == 0, "result");
    int rc = mf_cont_sweep(&pb, &x, B, n, NULL, NULL, r, &st);
    CHECK(rc == 0, "secant %d: the sweep succeeds (%d: %s)", secant, rc, mf_error_last()->msg);
    check_rows(r, B, n, secant ? "secant predictor" : "no predictor");
    CHECK(T.t == 1.0, "the load stays applied after the sweep (t = %g)", T.t);
    CHECK(st.cutbacks > 0 && st.accepted > n, "the snap needed cut-backs (%ld) and sub-steps (%ld accepted)", st.cutbacks,
          st.accepted);
    printf("secant %d: %ld trials, %ld accepted, %ld cut back, %d Newton runs\n", secant, st.trials, st.accepted,
           st.cutbacks, T.newton_calls);
    mf_result_destroy(&r);
  }

  /* a descending sweep from rest ends (no hang) and follows the lower branch: c falls */
  {
    double Bd[6] = {0.0, -0.01, -0.1, -0.3, -0.35, -1.0};
    toy T = {0.0, INFINITY, 0, 0};
    mf_sweep_problem pb;
    mf_result *r = NULL;
    double x = -1.0, err = 0.0;
    problem(&T, 1, 0, &pb);
    pb.set_load = NULL;                       /* no dead load: c = B */
    mf_result_create(6, 1, 1, 0, 1, &r);
    int rc = mf_cont_sweep(&pb, &x, Bd, 6, NULL, NULL, r, NULL);
    for (int k = 0; k < r->n_rows; ++k) err = fmax(err, fabs(r->fold[k] - root(Bd[k], -1)));
    CHECK(rc == 0 && r->n_rows == 6 && err < 1e-10, "descending sweep: 6 rows on the lower branch (rc %d, %d rows, %.2e)", rc,
          r->n_rows, err);
    mf_result_destroy(&r);
  }

  /* a progress callback returning non-zero ends the sweep early without an error */
  {
    toy T = {0.0, INFINITY, 0, 3};
    mf_sweep_problem pb;
    mf_result *r = NULL;
    double x = -1.0;
    problem(&T, 1, 1, &pb);
    mf_result_create(n, 1, 1, 0, 1, &r);
    int rc = mf_cont_sweep(&pb, &x, B, n, stop, &T, r, NULL);
    CHECK(rc == 0 && r->n_rows == 3, "stopped by progress: rc %d, %d rows (3)", rc, r->n_rows);
    mf_result_destroy(&r);
  }

  /* no equilibrium past 0.2: MF_ERR_SOLVER, the converged rows kept, the message names the place */
  {
    toy T = {0.0, 0.2, 0, 0};
    mf_sweep_problem pb;
    mf_result *r = NULL;
    double x = -1.0;
    problem(&T, 1, 1, &pb);
    mf_result_create(n, 1, 1, 0, 1, &r);
    int rc = mf_cont_sweep(&pb, &x, B, n, NULL, NULL, r, NULL);
    const char *msg = mf_error_last()->msg;
    CHECK(rc == MF_ERR_SOLVER && r->n_rows == 5, "failure past 0.2: MF_ERR_SOLVER with rows 0-0.2 (rc %d, %d rows)", rc,
          r->n_rows);
    CHECK(strstr(msg, "past B = 200 mT") && strstr(msg, "field 6 of 21") && strstr(msg, "refused by the test"),
          "the message says where and why: %s", msg);
    CHECK(fabs(x - root(0.2 + F_LOAD, -1)) < 1e-10, "the last converged state is kept (x %.12f)", x);
    mf_result_destroy(&r);
  }

  /* bad input: a non-finite field */
  {
    toy T = {0.0, INFINITY, 0, 0};
    mf_sweep_problem pb;
    mf_result *r = NULL;
    double x = -1.0, Bn[2] = {0.0, NAN};
    problem(&T, 0, 0, &pb);
    mf_result_create(2, 1, 1, 0, 1, &r);
    CHECK(mf_cont_sweep(&pb, &x, Bn, 2, NULL, NULL, r, NULL) == MF_ERR_INPUT, "a NaN field is bad input");
    mf_result_destroy(&r);
  }
  return TEST_DONE();
}
