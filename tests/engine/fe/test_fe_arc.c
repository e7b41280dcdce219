/* Pseudo-arc-length continuation with the FE engine (energy method) on patterns/snap-strip.xml:
 * a single hinge with its free end held 0.2 mm closer to the clamp (y and rotation free),
 * gravity along -y, the field along +y. Usage: test_fe_arc [SOURCE_DIR [alloc]]
 *
 * The FE path from 0 to 40 mT (plane strain, P2/P1, 16 nodes/mm^2: 1 910 DoFs, ~1.5 s) is checked
 *   a. every row an FE equilibrium: the stored state re-evaluated by mf_fe_energy's gradient
 *      meets Newton's residual test (fe_solve.c: the largest free |g| over the largest sum of
 *      |contributions| plus a floor, displacements and pressures apart), the Dirichlet values in place;
 *   b. exactly two MF_EVENT_LIMIT rows, a maximum then a minimum of B along the path (dB/ds changes
 *      sign), the FE tangent singular there to the step tolerance: the smallest eigenvalue (the
 *      FE's condensed min_eig) changes sign across the row and is ~0 on it; the rows between the
 *      two limit points have n_negative = 1 (the FE's count), the others 0;
 *   c. ordinary FE field continuation (0.25 mT steps) by a different algorithm: up from 0 it
 *      stays on the lower branch below the first limit field and is on the upper branch (or
 *      flags MF_EVENT_SNAP, or stops) at the first field step past it; down from 40 mT the same
 *      at the second limit field; at 40 mT it lands on the path's end point;
 *   d. the FE's limit fields against the MEK's (unit.mek_arc: 27.684 and -10.605 mT): two models
 *      of the crease, asserted only as far as argued at the check;
 *   e. the Maxwell-stress method refuses --arc-length (no consistent tangent in B).
 * Usage test_fe_arc SOURCE_DIR alloc: every allocation of the solve made to fail in turn.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe/fe_internal.h"
#include "fe/mf_fe.h"
#include "mf_engine.h"
#include "mf_io.h"
#include "test_util.h"

#define DEG (180.0 / MF_PI)
#define DENSITY 16.0   /* nodes / mm^2 */
#define SWEEP_STEP 0.25e-3

static const char *src_dir = MF_SOURCE_DIR;

static mf_model *make(const mf_pattern *p, int fe, int arc) {
  mf_model_options o;
  mf_model *m = NULL;
  mf_model_options_default(&o);
  if (fe) {
    o.engine = MF_ENGINE_FE;
    o.fe_dof_density = DENSITY;
  }
  o.arc_length = arc;
  CHECK(mf_model_create(p, &o, &m) == 0, "model (%s%s): %s", fe ? "FE" : "MEK", arc ? ", arc-length" : "",
        mf_error_last()->msg);
  return m;
}

/* the MF_EVENT_LIMIT rows (at most max); returns their count */
static int limit_rows(const mf_result *r, int *lim, int max) {
  int n = 0;
  for (int i = 0; i < r->n_rows; ++i)
    if (r->event[i] == MF_EVENT_LIMIT) {
      if (n < max) lim[n] = i;
      n++;
    }
  return n;
}

/* a. every row's state is an FE equilibrium at its field: Newton's residual test re-evaluated */
static void check_equilibria(mf_fe *fe, const mf_result *r) {
  size_t ns = (size_t)fe->n_state;
  double *g = calloc(ns, sizeof *g), *R = calloc(ns, sizeof *R), *Ra = calloc(ns, sizeof *Ra);
  double tol = fmax(fe->opt.tol, FE_TOL_MIN), worst = 0.0, worst_f = 0.0, worst_E = 0.0, worst_bc = 0.0;
  double fu = 1e-5 * fe->G_ref * fe->width * fe->h_ref, fp = 1e-5 * fe->width * fe->h_ref * fe->h_ref;
  int bad = 0;
  for (int i = 0; i < r->n_rows && g && R && Ra; ++i) {
    const double *x = r->state + (size_t)i * ns;
    double E = NAN;
    if (mf_fe_energy(fe, r->B[i], x, &E, g, NULL) || fe_assemble(fe, r->B[i], x, NULL, R, Ra, 0)) { bad++; continue; }
    double ru = 0.0, au = 0.0, rp = 0.0, ap = 0.0;                /* Newton's test: largest |g| over largest Rabs */
    for (int k = 0; k < fe->n_free; ++k) {
      int d = fe->fdof[k];
      if (d < 2 * fe->n_nodes) { ru = fmax(ru, fabs(g[d])); au = fmax(au, Ra[d]); }
      else { rp = fmax(rp, fabs(g[d])); ap = fmax(ap, Ra[d]); }
    }
    worst = fmax(worst, fmax(ru / (au + fu), rp / (ap + fp)));
    worst_f = fmax(worst_f, ru / (fe->G_ref * fe->width * fe->h_ref));
    worst_E = fmax(worst_E, fabs(E - r->energy[i]) / fmax(fabs(E), 1e-300));
    for (int d = 0; d < fe->n_state; ++d)
      if (fe->fix[d] != FE_FREE) worst_bc = fmax(worst_bc, fabs(x[d] - (fe->fix[d] == FE_PRESCRIBED ? fe->presc[d] : 0.0)));
  }
  printf("a. %d rows: worst scaled residual %.2e (tolerance %.0e), worst |g_u| / (G w h) %.2e, energy vs the row's %.1e, "
         "Dirichlet values %.1e m\n", r->n_rows, worst, tol, worst_f, worst_E, worst_bc);
  CHECK(g && R && Ra && bad == 0, "a. every row's state evaluates (%d inverted)", bad);
  CHECK(worst <= tol, "a. every row an equilibrium: scaled residual %.3e > %.0e", worst, tol);
  CHECK(worst_E < 1e-12, "a. the rows' energy is Pi at the state: %.2e", worst_E);
  CHECK(worst_bc == 0.0, "a. the Dirichlet values in place: %.2e m", worst_bc);
  free(g);
  free(R);
  free(Ra);
}

/* b. the limit rows: a turning point of B with a singular tangent; the stability counts */
static int check_limits(const mf_result *r, int *lim) {
  int n = r->n_rows, nl = limit_rows(r, lim, 4);
  CHECK(nl == 2, "b. two limit points on the FE path: %d", nl);
  if (nl != 2) return 0;
  double lmax = 0.0;
  for (int i = 0; i < n; ++i)
    if (isfinite(r->min_eig[i])) lmax = fmax(lmax, fabs(r->min_eig[i]));
  for (int j = 0; j < 2; ++j) {
    int i = lim[j];
    CHECK(i > 0 && i + 1 < n, "b. limit %d is an inner row (%d of %d)", j + 1, i, n);
    if (!(i > 0 && i + 1 < n)) return 0;
    double d0 = r->B[i] - r->B[i - 1], d1 = r->B[i + 1] - r->B[i];
    double e0 = r->min_eig[i - 1], e = r->min_eig[i], e1 = r->min_eig[i + 1];
    printf("b. limit %d (row %d) at B = %.6f mT, fold %.5f deg: dB before/after %+.3e/%+.3e mT, min_eig before/at/after "
           "%+.4g/%+.3e/%+.4g (max |min_eig| on the path %.4g), n_negative before/after %d/%d\n",
           j + 1, i, r->B[i] * 1e3, r->fold[i] * DEG, d0 * 1e3, d1 * 1e3, e0, e, e1, lmax, r->n_negative[i - 1],
           r->n_negative[i + 1]);
    /* the first limit a maximum of B (the snap up), the second a minimum (the snap back) */
    CHECK(j == 0 ? d0 > 0 && d1 < 0 : d0 < 0 && d1 > 0, "b. limit %d: dB/ds changes sign (%g, %g)", j + 1, d0, d1);
    CHECK(e0 * e1 < 0, "b. limit %d: min_eig changes sign across the row (%g, %g)", j + 1, e0, e1);
    /* the regula falsi ends at |dB/ds| <= 1e-10 of the span, where min_eig (linear in s through the
     * fold, like dB/ds) is ~1e-10 of its change over a step: 1e-7 of the path's largest is loose */
    CHECK(fabs(e) <= 1e-7 * lmax, "b. limit %d: the tangent singular to the step tolerance: min_eig %g (path max %g)", j + 1, e,
          lmax);
  }
  int bad_in = 0, bad_out = 0, in = 0, dec = 0;
  for (int i = 0; i < n; ++i) {
    if (i == lim[0] || i == lim[1]) continue;
    if (i > lim[0] && i < lim[1]) {
      in++;
      bad_in += r->n_negative[i] != 1;
      dec += r->B[i] < r->B[i - 1];
    } else bad_out += r->n_negative[i] != 0;
  }
  printf("b. %d rows, %d between the limit points (B decreasing on %d of them)\n", n, in, dec);
  CHECK(in >= 3 && bad_in == 0, "b. the %d rows between the limit points have n_negative = 1: %d not", in, bad_in);
  CHECK(bad_out == 0, "b. the rows outside the limit points have n_negative = 0: %d not", bad_out);
  CHECK(dec == in, "b. B decreases along the unstable branch: %d of %d rows", dec, in);
  return 1;
}

/* c. field continuation up from 0 and down from 40 mT jumps one field step past each limit point:
 * fields Bs[0..nB-1]; the branch of a row told by its fold (lower branch below the first limit's
 * fold, upper above the second's). Returns the sweep's fold at 40 mT (NaN if not reached). */
static double check_sweep(const mf_pattern *p, const double *Bl, const double *fl, int down) {
  int nB = (int)lround(40e-3 / SWEEP_STEP) + 1;
  double *Bs = malloc((size_t)nB * sizeof *Bs), f40 = NAN, t0 = mf_clock_seconds();
  mf_model *m = make(p, 1, 0);
  mf_result *r = NULL;
  if (!Bs || !m) goto done;
  for (int i = 0; i < nB; ++i) Bs[i] = (down ? nB - 1 - i : i) * SWEEP_STEP;
  int rc = mf_model_solve(m, Bs, nB, NULL, NULL, &r);
  int nr = r ? r->n_rows : 0;
  /* the limit met: the snap up past Bl[0] going up, the snap back past Bl[1] going down */
  double Bj = down ? Bl[1] : Bl[0];
  int jump = -1, early = 0;
  for (int i = 0; i < nr; ++i) {
    int before = down ? r->B[i] > Bj : r->B[i] < Bj;
    int on_start = down ? r->fold[i] > fl[1] : r->fold[i] < fl[0];  /* the branch the sweep starts on */
    int on_other = down ? r->fold[i] < fl[0] : r->fold[i] > fl[1];
    if (before) early += !on_start;
    else if (jump < 0) jump = i;
    if (!before && i == jump)
      CHECK(on_other || r->event[i] == MF_EVENT_SNAP, "c. %s sweep: the first row past the limit (%.4f mT, fold %.4f deg) "
            "is on the other branch or a snap", down ? "down" : "up", r->B[i] * 1e3, r->fold[i] * DEG);
    if (r->B[i] == 40e-3) f40 = r->fold[i];
  }
  int stopped = rc != 0 && jump < 0 && nr > 0 && fabs(Bs[nr] - Bj) <= SWEEP_STEP && (down ? Bs[nr] <= Bj : Bs[nr] >= Bj);
  printf("c. field continuation %s in %.2f mT steps (%.1f s): %d rows, %s; rows before the limit off their branch: %d\n",
         down ? "40 -> 0 mT" : "0 -> 40 mT", SWEEP_STEP * 1e3, mf_clock_seconds() - t0, nr,
         jump >= 0 ? "jumps" : stopped ? "stops" : "no jump", early);
  if (jump >= 0)
    printf("   the jump: %.4f mT (fold %.4f deg, event %d) after %.4f mT (fold %.4f deg); the arc path's limit %.6f mT\n",
           r->B[jump] * 1e3, r->fold[jump] * DEG, r->event[jump], r->B[jump - 1] * 1e3, r->fold[jump - 1] * DEG, Bj * 1e3);
  CHECK(jump >= 0 || stopped, "c. %s sweep jumps (or stops) past the limit at %.4f mT: rc %d, %d rows", down ? "down" : "up",
        Bj * 1e3, rc, nr);
  CHECK(jump < 0 || fabs(r->B[jump] - Bj) <= SWEEP_STEP + 1e-12, "c. the jump within one field step of the limit");
  CHECK(early == 0, "c. %s sweep: %d rows before the limit off the starting branch", down ? "down" : "up", early);
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  free(Bs);
  return f40;
}

/* the mean y displacement (m) of the substrate's nodes at x = X (the crease/patch joint) */
static double joint_y(const mf_fe *fe, const double *x, double X) {
  double s = 0.0;
  int n = 0;
  for (int i = 0; i < fe->n_nodes; ++i)
    if (fabs(fe->X[2 * i] - X) < 1e-9 && fe->X[2 * i + 1] <= 0.5e-3 + 1e-12) {
      s += x[2 * i + 1];
      n++;
    }
  return n ? s / n : NAN;
}

static void test_snap_strip(void) {
  char path[4096];
  snprintf(path, sizeof path, "%s/patterns/snap-strip.xml", src_dir);
  mf_pattern *p = NULL;
  mf_model *m = NULL, *mk = NULL, *ms = NULL;
  mf_result *r = NULL, *rk = NULL;
  CHECK(mf_pattern_read(path, &p) == 0, "snap-strip: %s", mf_error_last()->msg);
  if (!p) return;
  const double Bs[2] = {0.0, 40e-3};
  m = make(p, 1, 1);
  if (!m) goto done;
  mf_fe *fe = mf_model_fe(m);
  double t0 = mf_clock_seconds();
  int rc = mf_model_solve(m, Bs, 2, NULL, NULL, &r);
  double t_arc = mf_clock_seconds() - t0;
  CHECK(rc == 0 && r && r->n_rows > 10, "FE arc-length solve: %s", rc ? mf_error_last()->msg : "");
  if (!r || rc) goto done;
  printf("FE path: %d DoFs (%d free, %d pressures), %d rows from %.1f to %.1f mT in %.2f s\n", fe->n_state, fe->n_free,
         fe->n_p, r->n_rows, r->B[0] * 1e3, r->B[r->n_rows - 1] * 1e3, t_arc);
  CHECK(r->B[0] == 0.0 && r->B[r->n_rows - 1] == Bs[1], "the path runs from 0 to 40 mT");
  check_equilibria(fe, r);
  int lim[4];
  if (!check_limits(r, lim)) goto done;
  double Bl[2] = {r->B[lim[0]], r->B[lim[1]]}, fl[2] = {r->fold[lim[0]], r->fold[lim[1]]};
  /* c. */
  double f_up = check_sweep(p, Bl, fl, 0);
  check_sweep(p, Bl, fl, 1);
  double f_end = r->fold[r->n_rows - 1];
  printf("c. at 40 mT: field continuation fold %.9f deg, the arc path's %.9f deg\n", f_up * DEG, f_end * DEG);
  CHECK(fabs(f_up - f_end) < 1e-6 / DEG, "c. the two algorithms land on the same equilibrium at 40 mT: %.3e deg apart",
        (f_up - f_end) * DEG);
  /* d. the MEK's path on the same pattern */
  mk = make(p, 0, 1);
  if (!mk) goto done;
  t0 = mf_clock_seconds();
  CHECK(mf_model_solve(mk, Bs, 2, NULL, NULL, &rk) == 0, "MEK arc-length solve: %s", mf_error_last()->msg);
  double t_mek = mf_clock_seconds() - t0;
  int limk[4];
  if (!rk || limit_rows(rk, limk, 4) != 2) {
    CHECK(0, "d. the MEK's path has two limit points");
    goto done;
  }
  double Bk[2] = {rk->B[limk[0]], rk->B[limk[1]]};
  printf("d. limit fields (mT): FE %.4f, %.4f (fold %.3f, %.3f deg); MEK %.4f, %.4f (fold %.3f, %.3f deg; %.2f s); "
         "relative difference %+.1f %%, %+.1f %%; hysteresis width FE %.3f mT, MEK %.3f mT\n",
         Bl[0] * 1e3, Bl[1] * 1e3, fl[0] * DEG, fl[1] * DEG, Bk[0] * 1e3, Bk[1] * 1e3, rk->fold[limk[0]] * DEG,
         rk->fold[limk[1]] * DEG, t_mek, 100 * (Bl[0] / Bk[0] - 1), 100 * (Bl[1] / Bk[1] - 1), (Bl[0] - Bl[1]) * 1e3,
         (Bk[0] - Bk[1]) * 1e3);
  /* Why they differ. The MEK's crease is one circular arc tangent to a rigid patch: its joint with
   * the patch rises with the patch's angle (y_j = Lc (1 + s)(1 - cos t)/t), so between the wells
   * the strip passes the straight state, compressed 2 % along the crease: a high barrier. The
   * continuum crease is clamped at x = 0 and can take an S shape: across the FE's unstable branch
   * the joint sits on the other side of the axis from where the patch's angle points, and the
   * chord shortens by the 0.2 mm without compressing the strip. So the FE's wells are shallower
   * and its hysteresis narrower. Asserted: the S shape (the joint's y against the sign of the
   * fold at the middle row of the unstable branch, where the MEK has them alike); the snap up at
   * a positive field in both, the FE's below the MEK's and above a quarter of it; the FE's
   * hysteresis narrower. The snap back is not bounded: in the MEK it needs a reversed field,
   * in the FE it does not (both measured below). */
  int mid = (lim[0] + lim[1]) / 2;
  double yj = joint_y(fe, r->state + (size_t)mid * fe->n_state, 10e-3);
  printf("d. the FE's unstable branch, row %d: B %.4f mT, fold %.4f deg, the joint (x = 10 mm) at y %+.4f mm "
         "(the MEK's arc: %+.4f mm)\n", mid, r->B[mid] * 1e3, r->fold[mid] * DEG, yj * 1e3,
         10 * (1 - cos(r->fold[mid])) / r->fold[mid]);
  CHECK(isfinite(yj) && yj * r->fold[mid] < 0, "d. the FE crease S-shaped on the unstable branch: joint y %g m, fold %g", yj,
        r->fold[mid]);
  CHECK(Bl[0] > 0 && Bk[0] > 0 && Bl[0] < Bk[0] && Bl[0] > 0.25 * Bk[0],
        "d. the snap-up field: FE %.4f mT in (0.25, 1) x the MEK's %.4f mT", Bl[0] * 1e3, Bk[0] * 1e3);
  CHECK(Bl[0] - Bl[1] < Bk[0] - Bk[1], "d. the FE's hysteresis narrower than the MEK's");
  /* e. the Maxwell-stress method has no consistent tangent in B */
  {
    mf_model_options o;
    mf_model_options_default(&o);
    o.engine = MF_ENGINE_FE;
    o.fe_method = MF_FE_MSS;
    o.arc_length = 1;
    rc = mf_model_create(p, &o, &ms);
    CHECK(rc == MF_ERR_INPUT && ms == NULL && strstr(mf_error_last()->msg, "no consistent tangent in B"),
          "e. --method mss refuses --arc-length: %d \"%s\"", rc, mf_error_last()->msg);
  }
done:
  mf_result_destroy(&r);
  mf_result_destroy(&rk);
  mf_model_destroy(&m);
  mf_model_destroy(&mk);
  mf_model_destroy(&ms);
  mf_pattern_destroy(&p);
}

/* the same rows to the bit: fields, folds, smallest eigenvalues, counts and events */
static int same_rows(const mf_result *a, const mf_result *b) {
  if (!a || !b || a->n_rows != b->n_rows || a->n_creases != b->n_creases) return 0;
  for (int i = 0; i < a->n_rows; ++i) {
    if (a->B[i] != b->B[i] || a->n_negative[i] != b->n_negative[i] || a->event[i] != b->event[i]) return 0;
    if (memcmp(&a->min_eig[i], &b->min_eig[i], sizeof a->min_eig[i]) != 0) return 0;
    for (int k = 0; k < a->n_creases; ++k)
      if (a->fold[i * a->n_creases + k] != b->fold[i * b->n_creases + k]) return 0;
  }
  return 1;
}

/* every allocation of an FE arc-length solve (after the model's creation) made to fail in turn,
 * on a coarse mesh (1 node/mm^2): MF_ERR_MEMORY or the same rows, nothing leaks */
static void test_alloc_failures(void) {
  char path[4096];
  snprintf(path, sizeof path, "%s/patterns/snap-strip.xml", src_dir);
  mf_pattern *p = NULL;
  const double Bs[2] = {0.0, 40e-3};
  CHECK(mf_pattern_read(path, &p) == 0, "snap-strip: %s", mf_error_last()->msg);
  if (!p) return;
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;
  o.fe_dof_density = 1.0;
  o.arc_length = 1;
  mf_model *m = NULL;
  mf_result *r = NULL;
  double t0 = mf_clock_seconds();
  long live_before = mf_alloc_live();
  CHECK(mf_model_create(p, &o, &m) == 0, "coarse model: %s", mf_error_last()->msg);
  mf_result *r0 = NULL;
  int rows = 0, failures = 0, same = 0, bad = 0;
  long calls = 0;
  if (m) {
    CHECK(mf_model_solve(m, Bs, 2, NULL, NULL, &r0) == 0 && r0, "coarse FE arc-length solve: %s", mf_error_last()->msg);
    rows = r0 ? r0->n_rows : 0;
    long c0 = mf_alloc_count();
    CHECK(mf_model_solve(m, Bs, 2, NULL, NULL, &r) == 0 && same_rows(r, r0), "a second solve: the same rows");
    calls = mf_alloc_count() - c0;                     /* allocations of a solve (none fails here) */
    mf_result_destroy(&r);
  }
  /* A failure either ends the solve with MF_ERR_MEMORY or is absorbed where the field sweep absorbs
   * it (its smallest eigenvalue of the rest state, which the path recomputes): the same rows. The
   * model keeps CHOLMOD's factor between solves, and a failed factorisation may free its numeric
   * part early, so the leak check is on the model's destruction at the end (live blocks back to
   * what they were before it was created). CHOLMOD allocates through the library's hook: about 10^3
   * allocations per solve; every one is made to fail with MF_ALLOC_ALL=1 in the environment, else
   * every stride-th of them (stride = calls / 300, at least 1), still from the first. */
  long stride = getenv("MF_ALLOC_ALL") ? 1 : calls / 300 > 1 ? calls / 300 : 1, tried = 0;
  for (long k = 1; k <= calls && m; k += stride, ++tried) {
    mf_alloc_fail_after(k);
    int err = mf_model_solve(m, Bs, 2, NULL, NULL, &r);
    mf_alloc_fail_after(0);
    if (err == MF_ERR_MEMORY) failures++;
    else if (err == 0 && same_rows(r, r0)) same++;
    else if (bad++ < 3) printf("allocation %ld of %ld: error %d (%s)\n", k, calls, err, mf_error_last()->msg);
    mf_result_destroy(&r);
  }
  mf_result_destroy(&r0);
  mf_model_destroy(&m);
  long leaked = mf_alloc_live() - live_before;
  printf("allocation failures: %ld of the %ld allocations of a solve of %d rows made to fail (stride %ld): %d MF_ERR_MEMORY, "
         "%d the same rows, %d other, %ld blocks leaked (%.1f s)\n", tried, calls, rows, stride, failures, same, bad, leaked,
         mf_clock_seconds() - t0);
  CHECK(calls > 0 && bad == 0 && leaked == 0 && failures + same == tried && failures > same,
        "allocation failures: %d MF_ERR_MEMORY and %d the same rows of %ld, %d bad, %ld blocks leaked", failures, same, tried,
        bad, leaked);
  mf_result_destroy(&r0);
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
}

int main(int argc, char **argv) {
  if (argc > 1) src_dir = argv[1];
  if (argc > 2 && strcmp(argv[2], "alloc") == 0) test_alloc_failures();
  else test_snap_strip();
  return TEST_DONE();
}
