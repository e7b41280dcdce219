/* FE equilibria: Newton-Raphson with a residual line search, load stepping with automatic
 * cut-back and growth (gravity and prescribed displacement ramped first at B = 0, then the
 * field sweep), the observables of every converged row (docs/architecture.md).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe_internal.h"
#include "../cont_step.h"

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
      if (*neg_out < 0 && fe_factor(fe, neg_out)) *neg_out = -1;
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

typedef struct {
  double *x, *xs;
  int iters, event;
  double last_res;
  int unstable;      /* the current state has negative modes */
  int neg;           /* negative pivots of the last Newton factorisation of the accepted state */
  double *xp, Bp;    /* previous accepted field state and its field, for the secant predictor */
  int has_prev;
} fstate;

/* continue from `from` to `to` (field B, or the load factor at B = Bfix) with cut-back/growth */
static int continue_to(mf_fe *fe, fstate *s, int is_load, double from, double to, double Bfix, double hmin) {
  /* The load ramp (gravity, prescribed displacement) starts with half the load: from the
   * unstressed state the tangent lacks the geometric stiffness of the tension the load builds
   * up, and on a hanging strip (accordion4, gravity along it) the full linearised step
   * overshoots the bending about five-fold (17 mm vs 3.7 mm at the tip); full-step Newton then
   * oscillates until the stagnation test cuts the step back to half anyway (12 iterations). */
  double pos = from, h = is_load ? 0.5 * (to - from) : to - from;
  char why[160] = "";
  for (long trial = 0; pos != to; ++trial) {
    if (trial == MF_CONT_MAX_TRIALS)
      MF_FAIL(MF_ERR_SOLVER, "FE: continuation from %s = %.6g to %.6g%s stopped at %.6g after %d trial steps",
              is_load ? "load factor" : "B", is_load ? from : from * 1e3, is_load ? to : to * 1e3,
              is_load ? "" : " mT", is_load ? pos : pos * 1e3, MF_CONT_MAX_TRIALS);
    double step = h;
    double next = mf_cont_next(pos, to, from, &step);
    if (is_load) fe->load = next;
    int it = 0, it0 = 0;
    double res = 0.0;
    int neg = -1, rc = -1;
    if (!is_load && s->has_prev && pos != s->Bp) {
      /* secant predictor from the last two accepted field states; on failure, from the state */
      double c = (next - pos) / (pos - s->Bp);
      for (int i = 0; i < fe->n_state; ++i) s->xs[i] = s->x[i] + c * (s->x[i] - s->xp[i]);
      rc = newton(fe, next, s->xs, &it0, &res, &neg, why, sizeof why);
      if (rc == MF_ERR_MEMORY) MF_FAIL(MF_ERR_MEMORY, "FE: out of memory");
    }
    if (rc != 0) {
      memcpy(s->xs, s->x, (size_t)fe->n_state * sizeof *s->x);
      neg = -1;
      rc = newton(fe, is_load ? Bfix : next, s->xs, &it, &res, &neg, why, sizeof why);
    }
    it += it0;
    int unstable = neg >= 0 && neg - fe->n_p > 0;
    /* a step that lands on an unstable equilibrium from a stable one is too long: the stable
     * branch (an imperfect bifurcation) is followed by cutting back; at the smallest step the
     * state is accepted and flagged (a fold: snap) */
    if (rc == 0 && unstable && !s->unstable && fabs(step) > hmin) {
      rc = -1;
      snprintf(why, sizeof why, "the step left the stable branch");
    } else if (rc == 0 && unstable && !s->unstable) s->event = MF_EVENT_SNAP;
    s->iters += it;
    s->last_res = res;
    fe->st.load_steps++;
    if (rc == MF_ERR_MEMORY) MF_FAIL(MF_ERR_MEMORY, "FE: out of memory");
    if (rc == 0) {
      if (!is_load) {
        memcpy(s->xp, s->x, (size_t)fe->n_state * sizeof *s->x);
        s->Bp = pos;
        s->has_prev = 1;
      }
      memcpy(s->x, s->xs, (size_t)fe->n_state * sizeof *s->x);
      s->unstable = unstable;
      s->neg = neg;
      pos = next;
      h = 2.0 * step;
      if (fabs(h) > fabs(to - from)) h = to - from;
      continue;
    }
    fe->st.cutbacks++;
    if (fabs(step) <= hmin) {
      if (is_load) fe->load = pos;
      MF_FAIL(MF_ERR_SOLVER, "FE: no equilibrium found past %s = %.6g%s: %s (scaled residual %.2e after %d cut-backs)",
              is_load ? "load factor" : "B", is_load ? pos : pos * 1e3, is_load ? "" : " mT", why, res,
              fe->opt.max_cutbacks);
    }
    h = 0.5 * step;
  }
  return 0;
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

static int record_row(mf_fe *fe, mf_result *r, int row, double B, fstate *s, double *theta) {
  const double *x = s->x;
  if (fe_row_observables(fe, r, row, B, x, theta)) return -1;
  /* stability at the recorded state (fe_stability.c); without the eigenvalue, the inertia of the
   * last Newton factorisation (n_p negative pivots are -C) when there was one */
  r->min_eig[row] = NAN;
  if (fe->opt.min_eig || s->neg < 0) {
    int nn = -1;
    if (mf_fe_stability(fe, B, x, fe->opt.min_eig, &nn, &r->min_eig[row], NULL))
      nn = s->neg >= 0 ? s->neg - fe->n_p : -1;                /* singular here (a fold point): Newton's */
    r->n_negative[row] = nn;
  } else
    r->n_negative[row] = s->neg - fe->n_p;
  r->iterations[row] = s->iters;
  if (r->n_negative[row] > 0) s->event = MF_EVENT_UNSTABLE;
  r->event[row] = s->event;
  if (s->event != MF_EVENT_NONE && r->lost_stability_row < 0) r->lost_stability_row = row;
  r->n_rows = row + 1;
  if (fe->mss) fe_mss_row(fe, row);
  return 0;
}

int mf_fe_solve(mf_fe *fe, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  if (fe->opt.arc_length) return fe_arc_solve(fe, B, n, progress, ctx, out);
  int err = 0;
  mf_result *r = NULL;
  fstate s = {NULL, NULL, 0, 0, 0.0, 0, -1, NULL, 0.0, 0};
  double *theta = NULL;
  MF_CHECK(out != NULL && (n == 0 || B != NULL) && n >= 0, MF_ERR_USAGE, "mf_model_solve: bad arguments");
  *out = NULL;
  for (int i = 0; i < n; ++i) MF_CHECK(isfinite(B[i]), MF_ERR_INPUT, "field value %d is not finite", i + 1);
  MF_CALL_GOTO(mf_result_create(n, fe->n_creases, fe->n_state, fe->has_force, fe->force_comp, &r));
  MF_MALLOC_GOTO(s.x, fe->n_state, double);
  MF_MALLOC_GOTO(s.xs, fe->n_state, double);
  MF_MALLOC_GOTO(s.xp, fe->n_state, double);
  MF_MALLOC_GOTO(theta, fe->n_seg, double);
  if (fe->t33)
    for (long i = 0; i < (long)fe->n_elem * FE_NQ; ++i) fe->t33[i] = 1.0;
  if (fe->mss) fe_mss_begin(fe);
  int maxcut = fe->opt.max_cutbacks > 0 ? fe->opt.max_cutbacks : 16;
  double bscale = 0.0;
  for (int i = 0; i < n; ++i) bscale = fmax(bscale, fabs(B[i]));
  double hminB = fmax(bscale, 1e-3) * ldexp(1.0, -maxcut);
  int need_ramp = fe->g > 0;
  for (int i = 0; i < fe->n_state; ++i)
    if (fe->fix[i] == FE_PRESCRIBED && fe->presc[i] != 0.0) need_ramp = 1;
  if (need_ramp) {
    fe->load = 0.0;
    err = continue_to(fe, &s, 1, 0.0, 1.0, 0.0, ldexp(1.0, -maxcut));
    if (err) goto done;
  }
  fe->load = 1.0;
  double Bcur = 0.0;
  for (int row = 0; row < n; ++row) {
    s.iters = 0;
    s.event = MF_EVENT_NONE;
    err = continue_to(fe, &s, 0, Bcur, B[row], 0.0, hminB);
    if (err) goto done;
    Bcur = B[row];
    if (record_row(fe, r, row, Bcur, &s, theta))
      MF_FAIL_GOTO(MF_ERR_SOLVER, "FE: the state at B = %.6g mT is inverted", Bcur * 1e3);
    if (progress && progress(ctx, row + 1, n))
      MF_FAIL_GOTO(MF_ERR_SOLVER, "stopped by the caller after %d of %d fields", row + 1, n);
  }
done:
  fe->load = 1.0;
  mf_free(s.x);
  mf_free(s.xs);
  mf_free(s.xp);
  mf_free(theta);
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
