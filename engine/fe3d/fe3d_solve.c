/* 3D FE equilibria: Newton on the total energy with a backtracking (Armijo) line search, shifted
 * Newton on an indefinite tangent, steps cut back on inverted elements; the field sweep by the
 * shared driver (engine/continuation.h); the rows' observables.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"
#include "../continuation.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The floor of the scaled residual (as the 2D engine's FE_RES_FLOOR): relative to an element's
 * natural force G h^2. Near the rest state the stress terms cancel and their rounding is ~1e-16
 * of that scale; below strains of ~1e-5 the floor takes over. */
#define FE3D_RES_FLOOR 1e-5
#define FE3D_ARMIJO 1e-4      /* sufficient decrease: E(u + a du) <= E(u) + c a R.du */
#define FE3D_LS_MAX 30        /* halvings of the step before Newton gives up */
#define FE3D_SHIFTS 30        /* shift increases (x 10 each) before the tangent counts as singular */
/* Newton iterations after which a residual above FE3D_STALL_RES means the field step is too long.
 * From the straight rod, the first Newton steps overshoot (the linearised rotation stretches the
 * fibres, membrane forces ~ (L/h)^2 times the load) and the residual falls slowly but steadily for
 * 15-25 iterations: at 15 the rod's sweep cut its first step back three times (166 iterations in
 * all), at 25 not once (124; both with the secant predictor and the monotone line search). */
#define FE3D_STALL_ITER 25
#define FE3D_STALL_RES 1e-3
/* Non-monotone acceptance (Grippo, Lampariello, Lucidi, SIAM J. Numer. Anal. 23 (1986) 707, their
 * M = 10): a trial is measured against the largest energy and the largest scaled residual of the
 * last 10 iterates instead of the current ones. On the rod (fe3d.rod, F-based) the monotone tests
 * (M = 1) took 75 Newton iterations, the residual's alone non-monotone 64 (M = 5) and 62 (M = 10),
 * both 57 (M = 10): the first steps of a rotating rod raise energy and residual before Newton's
 * quadratic phase (FEniCS's full steps, bench/fenics/compare3d.sh: 45). */
#define FE3D_NONMONO 10

/* max over free DoFs of |R_i|, relative to the largest sum of |element contributions| to a free
 * DoF plus the floor: the imbalance against the largest internal force of the mesh. (Per DoF,
 * |R_i| / Rabs_i would be dominated by the rounding of the element residuals, themselves sums of
 * cancelling quadrature-point terms, where a DoF's elements are nearly unstressed.) */
double fe3d_scaled_residual(const mf_fe3d *fe, const double *R, const double *Rabs) {
  double floor = FE3D_RES_FLOOR * fe->G_ref * fe->h_ref * fe->h_ref, r = 0.0, a = 0.0;
  for (int k = 0; k < fe->n_free; ++k) {
    int i = fe->fdof[k];
    r = fmax(r, fabs(R[i]));
    a = fmax(a, Rabs[i]);
  }
  return r / (a + floor);
}

/* The shift search on the assembled tangent: K + s I factored by LL^T alone (only "positive
 * definite or not" matters there) with s ten-fold until it is, from a tenth of the last shift that
 * worked (1e-8 of the largest diagonal entry the first time): successive iterates need similar
 * shifts, and starting from the smallest one each time cost 5-6 factorizations per shifted step on
 * the rod. 0, 1 (no shift helped), MF_ERR_MEMORY. */
static int shift_search(mf_fe3d *fe) {
  const int *Ap, *Ai;
  const double *Ax = mf_sparse_values(fe->K);
  mf_sparse_pattern(fe->K, &Ap, &Ai);
  double dmax = 0.0;
  for (int j = 0; j < fe->n_free; ++j)
    if (Ap[j + 1] > Ap[j] && Ai[Ap[j + 1] - 1] == j) dmax = fmax(dmax, fabs(Ax[Ap[j + 1] - 1]));  /* rows sorted: diagonal last */
  double s = fmax(1e-8 * dmax, 0.1 * fe->shift);
  int pd = 0;
  for (int k = 0; k < FE3D_SHIFTS && !pd; ++k, s *= 10.0) {
    MF_CALL(mf_sparse_factor_posdef(fe->K, s, &pd));
    fe->st.factorizations++;
  }
  fe->st.shifted++;
  if (!pd) return 1;
  fe->shift = s / 10.0;                                                    /* the shift that worked */
  return 0;
}

/* Factor the tangent (supernodal LL^T; the simplicial LDL^T for its inertia when LL^T meets a
 * pivot <= 0, engine/sparse.h MF_SPARSE_LLT_FIRST; small systems LDL^T alone); when it is not
 * positive definite, the shift search. *neg: the negative pivots of the unshifted tangent (0 after
 * a complete LL^T; -1 when it broke down). 0, 1 (no shift helped), MF_ERR_MEMORY. */
static int factor_shifted(mf_fe3d *fe, int *neg) {
  double t0 = mf_clock_seconds();
  int rc = 0, nz = 0;
  MF_CALL(mf_sparse_factor(fe->K, 0.0));
  fe->st.factorizations++;
  mf_sparse_inertia(fe->K, neg, &nz);
  if (nz > 0) *neg = -1;
  if (*neg != 0) rc = shift_search(fe);
  fe->st.t_factor += mf_clock_seconds() - t0;
  return rc;
}

/* du = -K^-1 R with the factorization held */
static int newton_direction(mf_fe3d *fe) {
  for (int k = 0; k < fe->n_free; ++k) fe->du[k] = -fe->R[fe->fdof[k]];
  for (int k = fe->n_free; k < fe->n_sys; ++k) fe->du[k] = 0.0;          /* mixed: dL/dp = 0, p eliminated */
  double t0 = mf_clock_seconds();
  int rc = mf_sparse_solve(fe->K, 1, fe->du, fe->n_sys);
  fe->st.t_solve += mf_clock_seconds() - t0;
  return rc;
}

int fe3d_load_response(mf_fe3d *fe, const double *f, double *out) {
  for (int k = 0; k < fe->n_free; ++k) fe->du[k] = f[fe->fdof[k]];
  for (int k = fe->n_free; k < fe->n_sys; ++k) fe->du[k] = 0.0;
  MF_CALL(mf_sparse_solve(fe->K, 1, fe->du, fe->n_sys));
  double m = 0.0;
  for (int k = 0; k < fe->n_free; ++k) m = fmax(m, fabs(fe->du[k]));  /* the free DoFs are displacements */
  *out = m;
  return 0;
}

/* The line search along du from u (energy fe->E, residual fe->R; Eref and res the reference energy
 * and scaled residual, FE3D_NONMONO): the first of 1, 1/2, 1/4, ... whose trial does not invert an
 * element and either has an energy sufficiently below Eref (Armijo: Eref + c a R.du) or a scaled
 * residual below res. The second test is what converges
 * Newton's last steps: there the energy change is below its rounding (W = C10 (I1~ - 3) + ...
 * loses ~1e-16 of C10 per point to cancellation, far more than the change ~ R.du near the
 * solution), while the residual is computed without that cancellation. The full step is
 * evaluated with its tangent (normally it is taken and becomes the next iterate); shorter trials
 * without it, *tangent_ok = 0 then. On success the trial (state, E, R, Rabs) is the iterate.
 * 0, 1 when no step was found, or an error code. */
static int line_search(mf_fe3d *fe, double B, double *u, double res, double Eref, int *tangent_ok) {
  double slope = 0.0;
  for (int k = 0; k < fe->n_free; ++k) slope += fe->R[fe->fdof[k]] * fe->du[k];
  double alpha = 1.0;
  for (int ls = 0; ls < FE3D_LS_MAX; ++ls, alpha *= 0.5) {
    memcpy(fe->ut, u, (size_t)fe->n_state * sizeof *u);
    for (int k = 0; k < fe->n_free; ++k) fe->ut[fe->fdof[k]] += alpha * fe->du[k];
    int rc = fe3d_assemble(fe, B, fe->ut, &fe->Et, fe->Rt, fe->Rabst, ls == 0);
    if (rc == FE3D_INVERTED) { fe->st.line_cuts++; continue; }
    if (rc) return rc;
    double dE = fe->Et - Eref, rt = fe3d_scaled_residual(fe, fe->Rt, fe->Rabst);
    int ok = isfinite(dE) && isfinite(rt) && (dE <= FE3D_ARMIJO * alpha * slope || rt < res);
    if (ok) {
      memcpy(u, fe->ut, (size_t)fe->n_state * sizeof *u);
      memcpy(fe->R, fe->Rt, (size_t)fe->n_state * sizeof *fe->R);
      memcpy(fe->Rabs, fe->Rabst, (size_t)fe->n_state * sizeof *fe->Rabs);
      fe->E = fe->Et;
      *tangent_ok = ls == 0;
      return 0;
    }
    fe->st.line_cuts++;
  }
  return 1;
}

int fe3d_newton(mf_fe3d *fe, double B, double *u, int *iters, double *res, int *neg, char *why, size_t nwhy) {
  fe3d_supports_apply(fe, u);                                              /* the clamps, the prescribed end */
  *iters = 0;
  *neg = -1;
  int rc = fe3d_assemble(fe, B, u, &fe->E, fe->R, fe->Rabs, 1);
  if (rc == FE3D_INVERTED) { snprintf(why, nwhy, "an element of the start is inverted"); return MF_NOT_CONVERGED; }
  if (rc) return rc;
  int tangent_ok = 1;
  double hist[FE3D_NONMONO] = {0}, ehist[FE3D_NONMONO] = {0};
  for (int it = 0;; ++it) {
    *res = fe3d_scaled_residual(fe, fe->R, fe->Rabs);
    *iters = it;
    hist[it % FE3D_NONMONO] = *res;
    ehist[it % FE3D_NONMONO] = fe->E;
    double ref = 0.0, eref = -INFINITY;                                    /* the largest of the last residuals, energies */
    for (int k = 0; k < FE3D_NONMONO && k <= it; ++k) { ref = fmax(ref, hist[k]); eref = fmax(eref, ehist[k]); }
    if (!isfinite(*res)) { snprintf(why, nwhy, "the residual is not finite"); return MF_NOT_CONVERGED; }
    if (*res <= fe->opt.tol) {
      if (*neg < 0) {                                                      /* the inertia of the converged state */
        int f = fe->n_p ? fe3d_mixed_factor(fe, neg) : factor_shifted(fe, neg);
        if (f < 0) return f;
      }
      return 0;
    }
    if (it >= fe->opt.max_iter) { snprintf(why, nwhy, "no convergence in %d Newton iterations", it); return MF_NOT_CONVERGED; }
    if (it >= FE3D_STALL_ITER && *res > FE3D_STALL_RES) {
      snprintf(why, nwhy, "Newton stagnated (scaled residual %.2e after %d iterations)", *res, it);
      return MF_NOT_CONVERGED;
    }
    if (!tangent_ok) {                                                     /* the iterate came from a shortened step */
      rc = fe3d_assemble(fe, B, u, &fe->E, fe->R, fe->Rabs, 1);
      if (rc == FE3D_INVERTED) MF_FAIL(MF_ERR_INTERNAL, "3D FE: an accepted iterate at B = %g T is inverted", B);
      if (rc) return rc;
    }
    int f = fe->n_p ? fe3d_mixed_factor(fe, neg) : factor_shifted(fe, neg);
    if (f < 0) return f;
    if (f) { snprintf(why, nwhy, "the tangent stays singular under shifts"); return MF_NOT_CONVERGED; }
    MF_CALL(newton_direction(fe));
    fe->st.newton_iters++;
    rc = line_search(fe, B, u, ref, eref, &tangent_ok);
    if (rc == 1) { snprintf(why, nwhy, "the line search found no descent (inverted elements or energy increase)"); return MF_NOT_CONVERGED; }
    if (rc) return rc;
  }
}

/* ---- the sweep ---- */

typedef struct {
  mf_fe3d *fe;
  int neg, trial_neg, unstable;
} sweep3;

static void set_load(void *ctx, double t) { ((sweep3 *)ctx)->fe->load = t; }

static int sweep_equilibrate(void *ctx, double B, double *x, int *iters, double *res, char *why, size_t nwhy) {
  sweep3 *c = ctx;
  c->trial_neg = -1;
  int rc = c->fe->mss ? fe3d_mss_equilibrate(c->fe, B, x, iters, res, &c->trial_neg, why, nwhy)
                      : fe3d_newton(c->fe, B, x, iters, res, &c->trial_neg, why, nwhy);
  if (rc == MF_ERR_MEMORY) MF_FAIL(MF_ERR_MEMORY, "3D FE: out of memory");
  return rc;
}

/* a step from a stable state to an unstable one is cut back (the stable branch of an imperfect
 * bifurcation); at the smallest step it is taken and flagged (a snap), as the 2D engine does */
static int sweep_judge(void *ctx, const double *x0, const double *x1, int tiny, char *why, size_t nwhy) {
  sweep3 *c = ctx;
  (void)x0;
  (void)x1;
  if (!(c->trial_neg > 0) || c->unstable) return MF_STEP_ACCEPT;
  if (tiny) return MF_STEP_SNAP;
  snprintf(why, nwhy, "the step left the stable branch");
  return MF_STEP_REJECT;
}

static void sweep_accept(void *ctx) {
  sweep3 *c = ctx;
  c->neg = c->trial_neg;
  c->unstable = c->trial_neg > 0;
}

static int sweep_row(void *ctx, mf_result *r, int row, double B, double *x, int iters, int event) {
  sweep3 *c = ctx;
  mf_fe3d *fe = c->fe;
  double E, tip[2], ang;
  int rc = fe3d_assemble(fe, B, x, &E, fe->Rt, NULL, 0);
  if (rc == FE3D_INVERTED) MF_FAIL(MF_ERR_SOLVER, "3D FE: the state at B = %.6g mT is inverted", B * 1e3);
  if (rc) return rc;
  fe3d_tip(fe, x, tip, &ang);
  r->B[row] = B;
  r->energy[row] = E;
  if (fe->has_force) fe3d_supports_row(fe, r, row, fe->Rt);
  r->tip[2 * row] = tip[0];
  r->tip[2 * row + 1] = tip[1];
  r->tip_angle[row] = ang;
  if (fe->n_creases > 0) fe3d_fold(fe, x, r->fold + (size_t)row * fe->n_creases);
  r->min_eig[row] = NAN;
  r->n_negative[row] = c->neg;
  r->iterations[row] = iters;
  if (c->neg > 0) event = MF_EVENT_UNSTABLE;
  r->event[row] = event;
  if (event != MF_EVENT_NONE && r->lost_stability_row < 0) r->lost_stability_row = row;
  memcpy(r->state + (size_t)row * fe->n_state, x, (size_t)fe->n_state * sizeof *x);
  r->n_rows = row + 1;
  return 0;
}

/* The 2D FE engine's sweep policy (engine/fe/fe_solve.c, sweep_problem) but each field started
 * from the last converged state, not the secant predictor: a non-converged trial retried, steps
 * doubling after each accepted one, gravity ramped first starting with half of it. The secant's
 * linear extrapolation of a rotating rod overshoots (fe3d.rod, Lambda 2 -> 5 -> 10: 43 and 38 Newton
 * iterations, most of them shifted steps on the indefinite tangent of the overshoot); from the
 * state the whole sweep took 75 iterations instead of 124 (monotone line search) and no shift. */
static void sweep_problem(sweep3 *c, const double *B, int n, mf_sweep_problem *pb) {
  mf_fe3d *fe = c->fe;
  memset(pb, 0, sizeof *pb);
  pb->name = "3D FE";
  pb->nx = fe->n_state;
  pb->ctx = c;
  pb->set_load = set_load;
  double g[3];
  fe->load = 1.0;
  fe3d_gravity_vector(fe, g);
  pb->ramp = g[0] != 0.0 || g[1] != 0.0 || g[2] != 0.0 || fe3d_supports_ramped(fe);
  pb->equilibrate = sweep_equilibrate;
  pb->judge = sweep_judge;
  pb->trial_accept = sweep_accept;
  pb->row = sweep_row;
  pb->secant = 0;                                                          /* see above */
  pb->grow_after_cut = 1;
  pb->load_first = 0.5;
  double bscale = 0.0;
  for (int i = 0; i < n; ++i) bscale = fmax(bscale, fabs(B[i]));
  pb->hmin_field = fmax(bscale, 1e-3) * ldexp(1.0, -fe->opt.max_cutbacks);
  pb->hmin_load = ldexp(1.0, -fe->opt.max_cutbacks);
}

int mf_fe3d_solve(mf_fe3d *fe, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  int err = 0;
  mf_result *r = NULL;
  double *x = NULL;
  sweep3 c = {fe, -1, -1, 0};
  mf_sweep_problem pb;
  mf_sweep_stats st = {0, 0, 0};
  MF_CHECK(fe && out && n >= 0 && (n == 0 || B), MF_ERR_USAGE, "mf_fe3d_solve: bad arguments");
  *out = NULL;
  MF_CHECK(!(fe->opt.arc_length && fe->mss), MF_ERR_INPUT, "--method mss: arc-length continuation is not available");
  if (fe->opt.arc_length) return fe3d_arc_solve(fe, B, n, progress, ctx, out);
  MF_CALL_GOTO(mf_result_create(n, fe->n_creases, fe->n_state, fe->has_force, fe->force_comp, &r));
  MF_MALLOC_GOTO(x, fe->n_state, double);                                /* the rest state */
  if (fe->mss) fe3d_mss_begin(fe);
  sweep_problem(&c, B, n, &pb);
  err = mf_cont_sweep(&pb, x, B, n, progress, ctx, r, &st);
  fe->st.trials += st.trials;
  fe->st.cutbacks += st.cutbacks;
done:
  fe->load = 1.0;
  mf_free(x);
  if (out) *out = r;
  else mf_result_destroy(&r);
  return err;
}
