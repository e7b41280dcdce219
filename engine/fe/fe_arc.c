/* The FE's pseudo-arc-length continuation (mf_model_options.arc_length, the energy method;
 * docs/fe.md, "Arc-length continuation"): the FE's callbacks for the continuation driver
 * (engine/continuation.h).
 *
 * The unknowns u are the free DoFs (displacements and, in the mixed P2/P1 form, the corner
 * pressures); a stored state is the full state [n_state] with the Dirichlet values (clamps and
 * the prescribed end displacement at full load) in place. g(u, B) is the free gradient of Pi, the
 * tangent its Hessian, the free-free tangent of Newton (the sparse kernel's LDL^T). The
 * stability count is the FE's: the negative pivots less the n_p of the pressure block -C
 * (fe_stability.c). The Zeeman energy -(F M~).B or -(R M~).B is linear in B and nothing else
 * depends on it, so dg/dB = (g(B + 1 T) - g(B - 1 T)) / 2 is exact up to rounding.
 * Prescribed end displacements are Dirichlet conditions, not multipliers: the tangent needs no
 * bordering of its own. <u1, u2> = u1.u2 / (n_u L^2) over the n_u free displacement DoFs, L the
 * strip's length (an arc unit is the strip's length in RMS displacement; the pressures do not
 * enter the norm). The corrector moves no displacement DoF by more than a quarter of the mean
 * element size per iteration; a step in which a segment (a bare strip: the end face) turns by
 * more than max_step_rad is halved. Rows are the field sweep's (fe_row_observables).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe_internal.h"
#include "../continuation.h"

#include <math.h>
#include <string.h>

typedef struct {
  mf_fe *fe;
  int nf;
  double su2;     /* n_u H^2 */
  double *R;      /* [n_state] the gradient of the last eval */
  double *Rabs;   /* [n_state] its sum of |contributions| */
  double *Rp;     /* [n_state] the gradient at B + 1 T, then the residual scattered for small */
  double *Rm;     /* [n_state] the gradient at B - 1 T */
  double *theta;  /* [n_seg] the last row's segment rotations (unwrapping) */
  int bad;        /* the last eval met an inverted element */
  int err;        /* an error of min_eig (which returns a value), returned by the next dgdB or row */
} arc_ctx;

static void fa_axpy(void *ctx, double *x, double a, const double *du) {
  const mf_fe *fe = ((arc_ctx *)ctx)->fe;
  for (int k = 0; k < fe->n_free; ++k) x[fe->fdof[k]] += a * du[k];
}

static void fa_diff(void *ctx, const double *x, const double *y, double *d) {
  const mf_fe *fe = ((arc_ctx *)ctx)->fe;
  for (int k = 0; k < fe->n_free; ++k) d[k] = x[fe->fdof[k]] - y[fe->fdof[k]];
}

/* the displacements only: the pressures are not part of the path's length */
static double fa_sdot(void *ctx, const double *u, const double *v) {
  const arc_ctx *a = ctx;
  const mf_fe *fe = a->fe;
  int nu2 = 2 * fe->n_nodes;
  double s = 0.0;
  for (int k = 0; k < fe->n_free; ++k)
    if (fe->fdof[k] < nu2) s += u[k] * v[k];
  return s / a->su2;
}

/* g = the free gradient and Pi at (x, B), the tangent assembled; an inverted element gives a
 * residual of NaN (the driver rejects the step) */
static int fa_eval(void *ctx, const double *x, double B, double *g, double *E) {
  arc_ctx *a = ctx;
  mf_fe *fe = a->fe;
  double Et = NAN;
  a->bad = fe_assemble(fe, B, x, &Et, a->R, a->Rabs, 1) != 0;
  for (int k = 0; k < fe->n_free; ++k) g[k] = a->bad ? NAN : a->R[fe->fdof[k]];
  *E = a->bad ? NAN : Et;
  return 0;
}

/* Newton's test (fe_solve.c) on g with the contributions of the last eval */
static int fa_small(void *ctx, const double *g, double B) {
  arc_ctx *a = ctx;
  mf_fe *fe = a->fe;
  (void)B;
  memset(a->Rp, 0, (size_t)fe->n_state * sizeof *a->Rp);
  for (int k = 0; k < fe->n_free; ++k) a->Rp[fe->fdof[k]] = g[k];
  double res = fe_scaled_residual(fe, a->Rp, a->Rabs);
  if (!isfinite(res)) return -1;
  return res <= fmax(fe->opt.tol, FE_TOL_MIN);
}

static int fa_factor(void *ctx, int *neg) {
  arc_ctx *a = ctx;
  mf_fe *fe = a->fe;
  int n = 0;
  if (a->bad) return 1;
  int rc = fe_factor(fe, &n);
  if (rc == MF_ERR_MEMORY) MF_FAIL(MF_ERR_MEMORY, "FE arc-length: out of memory in the factorisation");
  if (rc) return 1;
  *neg = n - fe->n_p;                                  /* n_p negative pivots are -C */
  return 0;
}

static int fa_solve(void *ctx, double *b) { return fe_backsolve(((arc_ctx *)ctx)->fe, b); }

/* the free gradient of the Zeeman energy at unit field (the tangent's values and factor kept) */
static int fa_dgdB(void *ctx, const double *x, double B, double *gB) {
  arc_ctx *a = ctx;
  mf_fe *fe = a->fe;
  if (a->err) return a->err;
  MF_CHECK(fe_assemble(fe, B + 1.0, x, NULL, a->Rp, NULL, 0) == 0 && fe_assemble(fe, B - 1.0, x, NULL, a->Rm, NULL, 0) == 0,
           MF_ERR_SOLVER, "FE arc-length: an element is inverted at B = %.6g mT", B * 1e3);
  for (int k = 0; k < fe->n_free; ++k) {
    int i = fe->fdof[k];
    gB[k] = 0.5 * (a->Rp[i] - a->Rm[i]);
  }
  return 0;
}

/* the field sweep's smallest eigenvalue (fe_stability.c), which factors the tangent at (x, B)
 * again; NaN when it cannot be told (as in the sweep), out of memory kept for the next callback */
static double fa_min_eig(void *ctx, const double *x, double B, int neg) {
  arc_ctx *a = ctx;
  int nn = -1;
  double me = NAN;
  (void)neg;
  if (!a->fe->opt.min_eig) return NAN;
  int rc = mf_fe_stability(a->fe, B, x, 1, &nn, &me, NULL);
  if (rc == MF_ERR_MEMORY) a->err = rc;
  return rc ? NAN : me;
}

/* at most a quarter of the mean element size on any displacement DoF per corrector iteration */
static double fa_cap(void *ctx, const double *du) {
  const mf_fe *fe = ((arc_ctx *)ctx)->fe;
  int nu2 = 2 * fe->n_nodes;
  double cap = 0.25 * fe->h_ref, dmax = 0.0;
  for (int k = 0; k < fe->n_free; ++k)
    if (fe->fdof[k] < nu2) dmax = fmax(dmax, fabs(du[k]));
  return dmax > cap ? cap / dmax : 1.0;
}

/* the rotation (rad) of segment s, or of the end face for a bare strip (s = -1) */
static double rotation(const mf_fe *fe, int s, const double *x) {
  double tip[2], ang;
  if (s >= 0) return fe_segment_rotation(fe, s, x);
  fe_tip(fe, x, tip, &ang);
  return ang;
}

/* no segment turned by more than max_step_rad from the step's start */
static int fa_step_ok(void *ctx, const double *x0, const double *aux0, const double *x1) {
  const mf_fe *fe = ((arc_ctx *)ctx)->fe;
  int ns = fe->n_seg > 0 ? fe->n_seg : 1;
  double dmax = 0.0;
  (void)aux0;
  for (int s = 0; s < ns; ++s) {
    int seg = fe->n_seg > 0 ? s : -1;
    double d = remainder(rotation(fe, seg, x1) - rotation(fe, seg, x0), 2.0 * MF_PI);
    dmax = fmax(dmax, fabs(d));
  }
  return !(dmax > fe->opt.max_step_rad);
}

/* the field sweep's columns of a row (fe_row_observables), the driver's smallest eigenvalue */
static int fa_row(void *ctx, mf_result *r, int row, const double *x, const double *aux, double min_eig) {
  arc_ctx *a = ctx;
  double B = r->B[row];
  (void)aux;
  if (a->err) return a->err;
  MF_CHECK(fe_row_observables(a->fe, r, row, B, x, a->theta) == 0, MF_ERR_SOLVER,
           "FE: the state at B = %.6g mT is inverted", B * 1e3);
  r->min_eig[row] = min_eig;
  return 0;
}

static void strip_problem(arc_ctx *a, mf_cont_problem *pb) {
  const mf_fe *fe = a->fe;
  memset(pb, 0, sizeof *pb);
  pb->name = "FE strip";
  pb->n = fe->n_free;
  pb->nx = fe->n_state;
  pb->ctx = a;
  pb->axpy = fa_axpy;
  pb->diff = fa_diff;
  pb->sdot = fa_sdot;
  pb->eval = fa_eval;
  pb->small = fa_small;
  pb->factor = fa_factor;
  pb->solve = fa_solve;
  pb->dgdB = fa_dgdB;
  pb->min_eig = fa_min_eig;
  pb->cap = fa_cap;
  pb->step_ok = fa_step_ok;
  pb->row = fa_row;
  pb->n_creases = fe->n_creases;
  pb->n_state = fe->n_state;
  pb->has_force = fe->has_force;
  pb->force_component = fe->force_comp;
  pb->arc_step = fe->opt.arc_step;
  pb->max_steps = fe->opt.arc_max_steps;
  pb->max_cutbacks = fe->opt.max_cutbacks > 0 ? fe->opt.max_cutbacks : 16;
  pb->max_iter = fe->opt.max_iter;
}

/* n_u H^2: the free displacement DoFs and the strip's thickness H (the extent of the reference
 * mesh across the strip, patches included) */
static double state_scale(const mf_fe *fe) {
  double ymin = INFINITY, ymax = -INFINITY;
  int nu = 0;
  for (int i = 0; i < fe->n_nodes; ++i) {
    ymin = fmin(ymin, fe->X[2 * i + 1]);
    ymax = fmax(ymax, fe->X[2 * i + 1]);
  }
  for (int k = 0; k < fe->n_free; ++k) nu += fe->fdof[k] < 2 * fe->n_nodes;
  double H = ymax - ymin;
  return (H > 0 ? H * H : 1.0) * (nu > 0 ? nu : 1);
}

/* the path's first point: the rest state at B = 0 (or at B0 = 0) by the field continuation,
 * the load ramp (gravity, prescribed end displacement) included */
static int rest_state(mf_fe *fe, const double *Bs, mf_result **r0) {
  double Bzero = 0.0;
  fe->opt.arc_length = 0;
  int err = mf_fe_solve(fe, Bs[0] == 0.0 ? Bs : &Bzero, 1, NULL, NULL, r0);
  fe->opt.arc_length = 1;
  return err;
}

int fe_arc_solve(mf_fe *fe, const double *Bs, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  int err = 0;
  mf_result *r0 = NULL;
  arc_ctx a;
  mf_cont_problem pb;
  double *pool = NULL;
  memset(&a, 0, sizeof a);
  MF_CHECK(fe && Bs && n > 0 && out, MF_ERR_USAGE, "arc-length continuation: no fields");
  *out = NULL;
  MF_CHECK(!fe->mss, MF_ERR_INPUT, "FE arc-length: the Maxwell-stress method has no consistent tangent in B");
  MF_CALL(mf_cont_check_sweep(Bs, n));
  double B0 = Bs[0], B1 = Bs[n - 1];
  err = rest_state(fe, Bs, &r0);
  if (err) { if (B0 == 0.0) *out = r0; else mf_result_destroy(&r0); return err; }
  size_t ns = (size_t)fe->n_state;
  a.fe = fe;
  a.nf = fe->n_free;
  a.su2 = state_scale(fe);
  MF_MALLOC_GOTO(pool, 4 * ns + (size_t)fe->n_seg + 1, double);
  a.R = pool;
  a.Rabs = a.R + ns;
  a.Rp = a.Rabs + ns;
  a.Rm = a.Rp + ns;
  a.theta = a.Rm + ns;
  strip_problem(&a, &pb);
  mf_cont_start s = {r0->state, NULL, 0.0, r0->iterations[0],
                     r0->event[0] == MF_EVENT_SNAP ? MF_EVENT_SNAP : MF_EVENT_NONE};
  err = mf_cont_solve(&pb, &s, B0, B1, progress, ctx, out);
done:
  fe->load = 1.0;
  mf_result_destroy(&r0);
  mf_free(pool);
  return err;
}
