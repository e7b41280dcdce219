/* FE equilibria: Newton-Raphson with a residual line search, load stepping with automatic
 * cut-back and growth (gravity and prescribed displacement ramped first at B = 0, then the
 * field sweep), the observables of every converged row (docs/architecture.md).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe_internal.h"
#include "../continuation.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define FE_MAX_NEWTON 40
#define FE_STALL_ITER 12   /* Newton iterations after which a residual above FE_STALL_RES means stagnation */
#define FE_STALL_RES 1e-3
#define FE_MERIT_GROWTH 1e12 /* largest accepted growth of the squared scaled residual in one step */
#define FE_CHORD_RES 1e-5  /* below this scaled residual, Newton steps reuse the last factorisation ... */
#define FE_CHORD_RATE 0.05 /* ... as long as each such step reduces the residual by this factor */

/* The floor of the scaled residual, relative to an element's natural force G w h (u) and
 * volume w h^2 (p). Near the reference state the stress terms cancel (F - F^-T, det F - 1):
 * their rounding error is ~1e-16 of that scale whatever the strain, so a relative test of
 * 1e-9 can only be met where the contributions exceed ~1e-7 of it. Below strains of 1e-5
 * (an unloaded strip coming back from a bent state, B -> 0) the floor takes over: a residual
 * of FE_TOL_MIN x 1e-5 = 1e-14 of the element's force is rounding, not imbalance. */
#define FE_RES_FLOOR 1e-5

/* residual test: max of |R| / (sum |contributions| + floor) over free u and p DoFs */
double fe_scaled_residual(const mf_fe *fe, const double *R, const double *Rabs) {
  double ru = 0, au = 0, rp = 0, ap = 0, nu2 = 2 * (double)fe->n_nodes;
  for (int k = 0; k < fe->n_free; ++k) {
    int i = fe->fdof[k];
    if (i < nu2) { ru = fmax(ru, fabs(R[i])); au = fmax(au, Rabs[i]); }
    else { rp = fmax(rp, fabs(R[i])); ap = fmax(ap, Rabs[i]); }
  }
  double fu = FE_RES_FLOOR * fe->G_ref * fe->width * fe->h_ref, fp = FE_RES_FLOOR * fe->width * fe->h_ref * fe->h_ref;
  return fmax(ru / (au + fu), rp / (ap + fp));
}

/* line-search merit: sum (R_i / s_i)^2, s = G w h (u) or w h^2 (p) */
static double merit(const mf_fe *fe, const double *R) {
  double su = 1.0 / (fe->G_ref * fe->width * fe->h_ref), sp = 1.0 / (fe->width * fe->h_ref * fe->h_ref), m = 0.0;
  int nu2 = 2 * fe->n_nodes;
  for (int k = 0; k < fe->n_free; ++k) {
    int i = fe->fdof[k];
    double r = R[i] * (i < nu2 ? su : sp);
    m += r * r;
  }
  return m;
}

static void apply_dirichlet(const mf_fe *fe, double *x) {
  for (int i = 0; i < fe->n_state; ++i) {
    if (fe->fix[i] == FE_CLAMP) x[i] = 0.0;
    else if (fe->fix[i] == FE_PRESCRIBED) x[i] = fe->load * fe->presc[i];
  }
}

/* Newton at field B from x (in place). why: reason on failure. */
int fe_newton_mech(mf_fe *fe, double B, double *x, int *iters, double *res, int *neg_out, char *why, size_t nwhy) {
  double tol = fmax(fe->opt.tol, FE_TOL_MIN);
  int maxit = fe->opt.max_iter > 0 && fe->opt.max_iter < FE_MAX_NEWTON ? fe->opt.max_iter : FE_MAX_NEWTON;
  apply_dirichlet(fe, x);
  *iters = 0;
  *neg_out = -1;
  int have = 0;                                    /* R, Rabs and the tangent are at x (from the line search) */
  int factored = 0;                                /* a factorisation of this Newton run is in fe->K */
  int chord = 0;                                   /* the last step used an older factorisation */
  double res_prev = INFINITY;
  for (int it = 0; it <= maxit; ++it) {
    if (!have && fe_assemble(fe, B, x, NULL, fe->R, fe->Rabs, 1)) {
      snprintf(why, nwhy, "an element inverted");
      return MF_NOT_CONVERGED;
    }
    have = 0;
    *res = fe_scaled_residual(fe, fe->R, fe->Rabs);
    if (!isfinite(*res)) { snprintf(why, nwhy, "the residual is not finite"); return MF_NOT_CONVERGED; }
    if (*res <= tol) {
      *iters = it;
      /* inertia: from the last Newton factorisation (at an iterate at most a few converged steps
       * away), or a factorisation here when the start already satisfied the tolerance */
      if (*neg_out < 0) {
        int rf = fe_factor(fe, neg_out);
        if (rf == MF_ERR_MEMORY) { snprintf(why, nwhy, "out of memory in the factorisation"); return MF_ERR_MEMORY; }
        if (rf) *neg_out = -1;
      }
      return 0;
    }
    if (it == maxit) break;
    /* stagnation: Newton that converges here is in its quadratic phase within a few iterations;
     * far from it after FE_STALL_ITER iterations, the step is cut back instead of iterating on */
    if (it >= FE_STALL_ITER && *res > FE_STALL_RES) {
      snprintf(why, nwhy, "Newton stagnated (scaled residual %.2e after %d iterations)", *res, it);
      *iters = it;
      return MF_NOT_CONVERGED;
    }
    /* Near the solution the tangent changes little from one iterate to the next: a step with the
     * factorisation of an earlier iterate (a chord / modified-Newton step) contracts the residual
     * by about the relative change of the tangent, i.e. by the size of the last step. It is taken
     * when the residual is already small and, after a chord step, only while the contraction stays
     * below FE_CHORD_RATE; otherwise a new factorisation (full Newton). The converged state and the
     * tolerance are those of full Newton. */
    int reuse = factored && *res <= FE_CHORD_RES && (!chord || *res <= FE_CHORD_RATE * res_prev);
    if (!reuse) {
      int neg;
      int rc = fe_factor(fe, &neg);
      if (rc == MF_ERR_MEMORY) { snprintf(why, nwhy, "out of memory in the factorisation"); return MF_ERR_MEMORY; }
      if (rc) { snprintf(why, nwhy, "the tangent is singular"); return MF_NOT_CONVERGED; }
      *neg_out = neg;
      factored = 1;
    }
    chord = reuse;
    res_prev = *res;
    for (int k = 0; k < fe->n_free; ++k) fe->dx[k] = -fe->R[fe->fdof[k]];
    if (fe_backsolve(fe, fe->dx)) { snprintf(why, nwhy, "out of memory in the solve"); return MF_ERR_MEMORY; }
    fe->st.newton_iters++;
    double m0 = merit(fe, fe->R), alpha = 1.0;
    int ok = 0;
    for (int ls = 0; ls < 14; ++ls, alpha *= 0.5) {
      memcpy(fe->xt, x, (size_t)fe->n_state * sizeof *x);
      for (int k = 0; k < fe->n_free; ++k) fe->xt[fe->fdof[k]] += alpha * fe->dx[k];
      /* the trial is assembled with its tangent: an accepted trial is the next iterate */
      if (fe_assemble(fe, B, fe->xt, NULL, fe->Rt, fe->Rabs, 1)) continue;   /* inverted: shorter step */
      double mt = merit(fe, fe->Rt);
      /* Full Newton steps unless an element inverts or the residual explodes: a slender strip's
       * residual norm grows on the way (membrane forces of the linearized bending step) while
       * Newton converges; divergence is caught by the iteration limit and the load cut-back. */
      if (isfinite(mt) && mt <= FE_MERIT_GROWTH * m0) { ok = 1; break; }
    }
    if (!ok) {
      snprintf(why, nwhy, "the Newton step diverged (inverted elements or residual growth beyond 1e6)");
      *iters = it + 1;
      return MF_NOT_CONVERGED;
    }
    memcpy(x, fe->xt, (size_t)fe->n_state * sizeof *x);
    memcpy(fe->R, fe->Rt, (size_t)fe->n_state * sizeof *fe->R);
    have = 1;
  }
  *iters = maxit;
  snprintf(why, nwhy, "no convergence in %d Newton iterations", maxit);
  return MF_NOT_CONVERGED;
}

/* an equilibrium: the mechanics alone (energy method), or the staggered MSS iteration */
static int newton(mf_fe *fe, double B, double *x, int *iters, double *res, int *neg_out, char *why, size_t nwhy) {
  if (fe->mss) return fe_mss_newton(fe, B, x, iters, res, neg_out, why, nwhy);
  return fe_newton_mech(fe, B, x, iters, res, neg_out, why, nwhy);
}

/* The sweep's context: the model, the stability of the state and of the last trial, and the
 * segment rotations the rows unwrap against. */
typedef struct {
  mf_fe *fe;
  int unstable;      /* the state has negative modes */
  int neg;           /* negative pivots of the last Newton factorisation of the state (-1: none) */
  int trial_neg;     /* the same for the last trial */
  double *theta;     /* [n_seg] */
} fsweep;

static void set_load(void *ctx, double t) { ((fsweep *)ctx)->fe->load = t; }

static int sweep_equilibrate(void *ctx, double B, double *x, int *iters, double *res, char *why, size_t nwhy) {
  fsweep *c = ctx;
  c->trial_neg = -1;
  int rc = newton(c->fe, B, x, iters, res, &c->trial_neg, why, nwhy);
  if (rc == MF_ERR_MEMORY) MF_FAIL(MF_ERR_MEMORY, "FE: out of memory");
  return rc;
}

/* A step that lands on an unstable equilibrium from a stable one is too long: the stable branch
 * (an imperfect bifurcation) is followed by cutting back; at the smallest step the state is
 * accepted and flagged (a fold: snap). */
static int sweep_judge(void *ctx, const double *x0, const double *x1, int tiny, char *why, size_t nwhy) {
  fsweep *c = ctx;
  (void)x0;
  (void)x1;
  int unstable = c->trial_neg >= 0 && c->trial_neg - c->fe->n_p > 0;
  if (!unstable || c->unstable) return MF_STEP_ACCEPT;
  if (tiny) return MF_STEP_SNAP;
  snprintf(why, nwhy, "the step left the stable branch");
  return MF_STEP_REJECT;
}

static void sweep_accept(void *ctx) {
  fsweep *c = ctx;
  c->neg = c->trial_neg;
  c->unstable = c->trial_neg >= 0 && c->trial_neg - c->fe->n_p > 0;
}

static double unwrap(double a, double ref) {
  while (a - ref > MF_PI) a -= 2.0 * MF_PI;
  while (a - ref < -MF_PI) a += 2.0 * MF_PI;
  return a;
}

int fe_row_observables(mf_fe *fe, mf_result *r, int row, double B, const double *x, double *theta) {
  double E;
  if (fe_assemble(fe, B, x, &E, fe->R, NULL, 0)) return -1;
  r->B[row] = B;
  for (int i = 0; i < fe->n_seg; ++i) {
    double prev = row > 0 ? theta[i] : 0.0;
    theta[i] = unwrap(fe_segment_rotation(fe, i, x), prev);
  }
  for (int k = 0; k < fe->n_creases; ++k) {
    double ta = fe->crease_a[k] >= 0 ? theta[fe->crease_a[k]] : 0.0, tb = fe->crease_b[k] >= 0 ? theta[fe->crease_b[k]] : 0.0;
    r->fold[row * fe->n_creases + k] = tb - ta;
  }
  double tip[2], ang;
  fe_tip(fe, x, tip, &ang);
  r->tip[2 * row] = tip[0];
  r->tip[2 * row + 1] = tip[1];
  r->tip_angle[row] = unwrap(ang, row > 0 ? r->tip_angle[row - 1] : 0.0);
  const mf_supports *sup = mf_pattern_supports(fe->pattern);
  for (int c = 0; c < 2; ++c) {
    double f = 0.0;
    int any = 0;
    for (int j = 0; j < fe->n_end; ++j) {
      int i = 2 * fe->end_nodes[j] + c;
      if (fe->fix[i] == FE_PRESCRIBED) { f -= fe->R[i]; any = 1; }     /* force BY the structure ON the support */
    }
    r->force[2 * row + c] = any ? f : NAN;
    r->multiplier[2 * row + c] = any ? f : 0.0;
    r->disp[2 * row + c] = any ? (sup->displace && sup->displace_has[c] ? fe->load * sup->displace_value[c] : 0.0) : NAN;
  }
  r->energy[row] = E;
  memcpy(r->state + (size_t)row * fe->n_state, x, (size_t)fe->n_state * sizeof *x);
  return 0;
}


/* The row at field B: observables, stability (fe_stability.c; without the eigenvalue, the
 * inertia of the last Newton factorisation, whose n_p negative pivots are -C), MSS data. */
static int sweep_row(void *ctx, mf_result *r, int row, double B, double *x, int iters, int event) {
  fsweep *c = ctx;
  mf_fe *fe = c->fe;
  if (fe_row_observables(fe, r, row, B, x, c->theta))
    MF_FAIL(MF_ERR_SOLVER, "FE: the state at B = %.6g mT is inverted", B * 1e3);
  r->min_eig[row] = NAN;
  if (fe->opt.min_eig || c->neg < 0) {
    int nn = -1, rs = mf_fe_stability(fe, B, x, fe->opt.min_eig, &nn, &r->min_eig[row], NULL);
    if (rs == MF_ERR_MEMORY) return rs;
    if (rs) nn = c->neg >= 0 ? c->neg - fe->n_p : -1;          /* singular here (a fold point): Newton's */
    r->n_negative[row] = nn;
  } else
    r->n_negative[row] = c->neg - fe->n_p;
  r->iterations[row] = iters;
  if (r->n_negative[row] > 0) event = MF_EVENT_UNSTABLE;
  r->event[row] = event;
  if (event != MF_EVENT_NONE && r->lost_stability_row < 0) r->lost_stability_row = row;
  r->n_rows = row + 1;
  if (fe->mss) fe_mss_row(fe, row);
  return 0;
}

/* The FE's sweep policy: field steps predicted by the secant of the last two states (a
 * continuum strip's states move smoothly and full-step Newton from the old state needs more
 * iterations), a non-converged predicted trial retried from the state, steps doubling after each
 * accepted one. The load ramp (gravity, prescribed displacement) starts with half the load: from
 * the unstressed state the tangent lacks the geometric stiffness of the tension the load builds
 * up, and on a hanging strip (accordion4, gravity along it) the full linearised step overshoots
 * the bending about five-fold (17 mm vs 3.7 mm at the tip); full-step Newton then oscillates
 * until the stagnation test cuts the step back to half anyway (12 iterations). */
static void sweep_problem(fsweep *c, const double *B, int n, mf_sweep_problem *pb) {
  mf_fe *fe = c->fe;
  memset(pb, 0, sizeof *pb);
  pb->name = "FE";
  pb->nx = fe->n_state;
  pb->ctx = c;
  pb->set_load = set_load;
  pb->ramp = fe->g > 0;
  for (int i = 0; i < fe->n_state; ++i)
    if (fe->fix[i] == FE_PRESCRIBED && fe->presc[i] != 0.0) pb->ramp = 1;
  pb->equilibrate = sweep_equilibrate;
  pb->judge = sweep_judge;
  pb->trial_accept = sweep_accept;
  pb->row = sweep_row;
  pb->secant = 1;
  pb->grow_after_cut = 1;
  pb->load_first = 0.5;
  int maxcut = fe->opt.max_cutbacks > 0 ? fe->opt.max_cutbacks : 16;
  double bscale = 0.0;
  for (int i = 0; i < n; ++i) bscale = fmax(bscale, fabs(B[i]));
  pb->hmin_field = fmax(bscale, 1e-3) * ldexp(1.0, -maxcut);
  pb->hmin_load = ldexp(1.0, -maxcut);
}

int mf_fe_solve(mf_fe *fe, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  if (fe->opt.arc_length) return fe_arc_solve(fe, B, n, progress, ctx, out);
  int err = 0;
  mf_result *r = NULL;
  fsweep c = {fe, 0, -1, -1, NULL};
  mf_sweep_problem pb;
  mf_sweep_stats st = {0, 0, 0};
  double *x = NULL;
  MF_CHECK(out != NULL && (n == 0 || B != NULL) && n >= 0, MF_ERR_USAGE, "mf_model_solve: bad arguments");
  *out = NULL;
  MF_CALL_GOTO(mf_result_create(n, fe->n_creases, fe->n_state, fe->has_force, fe->force_comp, &r));
  MF_MALLOC_GOTO(x, fe->n_state, double);               /* the reference configuration */
  MF_MALLOC_GOTO(c.theta, fe->n_seg, double);
  if (fe->t33)
    for (long i = 0; i < (long)fe->n_elem * FE_NQ; ++i) fe->t33[i] = 1.0;
  if (fe->mss) fe_mss_begin(fe);
  sweep_problem(&c, B, n, &pb);
  err = mf_cont_sweep(&pb, x, B, n, progress, ctx, r, &st);
  fe->st.load_steps += (int)st.trials;
  fe->st.cutbacks += (int)st.cutbacks;
done:
  fe->load = 1.0;
  mf_free(x);
  mf_free(c.theta);
  *out = r;
  return err;
}

void mf_fe_set_min_eig(mf_fe *fe, int on) { fe->opt.min_eig = on; }

int mf_fe_energy(mf_fe *fe, double B, const double *x, double *E, double *g, double *K) {
  if (fe_assemble(fe, B, x, E, g, NULL, K != NULL)) return -1;
  if (K) {
    int nf = fe->n_free;
    const int *Ap, *Ai;
    const double *Ax = mf_sparse_values(fe->K);
    mf_sparse_pattern(fe->K, &Ap, &Ai);
    memset(K, 0, (size_t)nf * (size_t)nf * sizeof *K);
    for (int j = 0; j < nf; ++j)
      for (int p = Ap[j]; p < Ap[j + 1]; ++p) {
        K[(size_t)Ai[p] * nf + j] = Ax[p];
        K[(size_t)j * nf + Ai[p]] = Ax[p];
      }
  }
  return 0;
}
