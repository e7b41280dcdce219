/* The 3D FE's pseudo-arc-length continuation (mf_model_options.arc_length): the strip's callbacks
 * for the shared driver (engine/continuation.h), as the 2D FE's (engine/fe/fe_arc.c).
 *
 * The unknowns u are the free displacement DoFs; in the mixed form the pressures are eliminated
 * at every state (p = p(u)), so g(u, B) is the free gradient of the reduced energy, and its
 * tangent is solved through the saddle system [K B^T; B -M_K] with a zero pressure right-hand side
 * (its u part is the reduced tangent's solve). The stability count is the negative pivots less the
 * n_p of the pressure block. The Zeeman energy is linear in B and nothing else depends on it, so
 * dg/dB = (g(B + 1 T) - g(B - 1 T)) / 2 is exact up to rounding. <u1, u2> = u1.u2 / (n_u H^2), H
 * the strip's thickness (an arc unit is the thickness in RMS displacement). The corrector moves no
 * DoF by more than a quarter of the mean element size per iteration; a step in which the end face
 * or a patch turns by more than 0.2 rad is halved. No smallest eigenvalue (NaN), as in the sweep.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"
#include "../continuation.h"

#include <math.h>
#include <string.h>

#define FE3D_ARC_MAX_TURN 0.2   /* rad: the largest rotation of a patch or the end face per arc step */

typedef struct {
  mf_fe3d *fe;
  double su2;     /* n_u H^2 */
  double *R, *Rabs, *Rp, *Rm;  /* [n_state] the last eval's gradient and contributions; at B +- 1 T */
  double *b;      /* [n_sys] a solve's right-hand side padded with the pressures' zeros */
  double *fold;   /* [n_creases] scratch */
  int bad;        /* the last eval met an inverted element */
} arc3;

static void a_axpy(void *ctx, double *x, double a, const double *du) {
  const mf_fe3d *fe = ((arc3 *)ctx)->fe;
  for (int k = 0; k < fe->n_free; ++k) x[fe->fdof[k]] += a * du[k];
}

static void a_diff(void *ctx, const double *x, const double *y, double *d) {
  const mf_fe3d *fe = ((arc3 *)ctx)->fe;
  for (int k = 0; k < fe->n_free; ++k) d[k] = x[fe->fdof[k]] - y[fe->fdof[k]];
}

static double a_sdot(void *ctx, const double *u, const double *v) {
  const arc3 *a = ctx;
  double s = 0.0;
  for (int k = 0; k < a->fe->n_free; ++k) s += u[k] * v[k];
  return s / a->su2;
}

/* g = the free gradient and the energy at (x, B), the tangent assembled; an inverted element gives
 * a residual of NaN (the driver rejects the step) */
static int a_eval(void *ctx, const double *x, double B, double *g, double *E) {
  arc3 *a = ctx;
  mf_fe3d *fe = a->fe;
  double Et = NAN;
  int rc = fe3d_assemble(fe, B, x, &Et, a->R, a->Rabs, 1);
  if (rc && rc != FE3D_INVERTED) return rc;
  a->bad = rc != 0;
  for (int k = 0; k < fe->n_free; ++k) g[k] = a->bad ? NAN : a->R[fe->fdof[k]];
  *E = a->bad ? NAN : Et;
  return 0;
}

/* Newton's test (fe3d_solve.c) on g with the contributions of the last eval */
static int a_small(void *ctx, const double *g, double B) {
  arc3 *a = ctx;
  mf_fe3d *fe = a->fe;
  (void)B;
  memset(a->Rp, 0, (size_t)fe->n_state * sizeof *a->Rp);
  for (int k = 0; k < fe->n_free; ++k) a->Rp[fe->fdof[k]] = g[k];
  double res = fe3d_scaled_residual(fe, a->Rp, a->Rabs);
  if (!isfinite(res)) return -1;
  return res <= fe->opt.tol;
}

/* the unshifted tangent: its negative pivots less the pressure block's */
static int a_factor(void *ctx, int *neg) {
  arc3 *a = ctx;
  mf_fe3d *fe = a->fe;
  int n = 0, nz = 0;
  if (a->bad) return 1;
  double t0 = mf_clock_seconds();
  int rc = mf_sparse_factor(fe->K, 0.0);
  fe->st.factorizations++;
  fe->st.t_factor += mf_clock_seconds() - t0;
  if (rc == MF_ERR_MEMORY) MF_FAIL(MF_ERR_MEMORY, "3D FE arc-length: out of memory in the factorisation");
  if (rc) return 1;
  mf_sparse_inertia(fe->K, &n, &nz);
  if (nz > 0) return 1;
  *neg = n - fe->n_p;
  return 0;
}

static int a_solve(void *ctx, double *b) {
  arc3 *a = ctx;
  mf_fe3d *fe = a->fe;
  memcpy(a->b, b, (size_t)fe->n_free * sizeof *b);
  for (int k = fe->n_free; k < fe->n_sys; ++k) a->b[k] = 0.0;
  double t0 = mf_clock_seconds();
  int rc = mf_sparse_solve(fe->K, 1, a->b, fe->n_sys);
  fe->st.t_solve += mf_clock_seconds() - t0;
  memcpy(b, a->b, (size_t)fe->n_free * sizeof *b);
  return rc;
}

/* the free gradient of the Zeeman energy at unit field (the tangent's values and factor kept) */
static int a_dgdB(void *ctx, const double *x, double B, double *gB) {
  arc3 *a = ctx;
  mf_fe3d *fe = a->fe;
  double E;
  MF_CHECK(fe3d_assemble(fe, B + 1.0, x, &E, a->Rp, NULL, 0) == 0 && fe3d_assemble(fe, B - 1.0, x, &E, a->Rm, NULL, 0) == 0,
           MF_ERR_SOLVER, "3D FE arc-length: an element is inverted at B = %.6g mT", B * 1e3);
  for (int k = 0; k < fe->n_free; ++k) gB[k] = 0.5 * (a->Rp[fe->fdof[k]] - a->Rm[fe->fdof[k]]);
  return 0;
}

/* at most a quarter of the mean element size on any DoF per corrector iteration */
static double a_cap(void *ctx, const double *du) {
  const mf_fe3d *fe = ((arc3 *)ctx)->fe;
  double cap = 0.25 * fe->h_ref, dmax = 0.0;
  for (int k = 0; k < fe->n_free; ++k) dmax = fmax(dmax, fabs(du[k]));
  return dmax > cap ? cap / dmax : 1.0;
}

/* neither the end face nor a crease turned by more than FE3D_ARC_MAX_TURN from the step's start */
static int a_step_ok(void *ctx, const double *x0, const double *aux0, const double *x1) {
  arc3 *a = ctx;
  const mf_fe3d *fe = a->fe;
  double tip[2], t0, t1;
  (void)aux0;
  fe3d_tip(fe, x0, tip, &t0);
  fe3d_tip(fe, x1, tip, &t1);
  double dmax = fabs(remainder(t1 - t0, 2.0 * MF_PI));
  if (fe->n_creases > 0) {
    double *f0 = a->fold, *f1 = a->fold + fe->n_creases;
    fe3d_fold(fe, x0, f0);
    fe3d_fold(fe, x1, f1);
    for (int k = 0; k < fe->n_creases; ++k) dmax = fmax(dmax, fabs(remainder(f1[k] - f0[k], 2.0 * MF_PI)));
  }
  return !(dmax > FE3D_ARC_MAX_TURN);
}

static int a_row(void *ctx, mf_result *r, int row, const double *x, const double *aux, double min_eig) {
  arc3 *a = ctx;
  const mf_fe3d *fe = a->fe;
  double tip[2], ang;
  (void)aux;
  (void)min_eig;
  fe3d_tip(fe, x, tip, &ang);
  r->tip[2 * row] = tip[0];
  r->tip[2 * row + 1] = tip[1];
  r->tip_angle[row] = ang;
  if (fe->n_creases > 0) fe3d_fold(fe, x, r->fold + (size_t)row * fe->n_creases);
  memcpy(r->state + (size_t)row * fe->n_state, x, (size_t)fe->n_state * sizeof *x);
  r->min_eig[row] = NAN;
  if (fe->has_force) {                                                     /* the reaction at the row's field */
    double E;
    MF_CHECK(fe3d_assemble(a->fe, r->B[row], x, &E, a->Rp, NULL, 0) == 0, MF_ERR_SOLVER,
             "3D FE arc-length: the state at B = %.6g mT is inverted", r->B[row] * 1e3);
    fe3d_supports_row(fe, r, row, a->Rp);
  }
  return 0;
}

static void arc_problem(arc3 *a, mf_cont_problem *pb) {
  const mf_fe3d *fe = a->fe;
  memset(pb, 0, sizeof *pb);
  pb->name = "3D FE strip";
  pb->n = fe->n_free;
  pb->nx = fe->n_state;
  pb->ctx = a;
  pb->axpy = a_axpy;
  pb->diff = a_diff;
  pb->sdot = a_sdot;
  pb->eval = a_eval;
  pb->small = a_small;
  pb->factor = a_factor;
  pb->solve = a_solve;
  pb->dgdB = a_dgdB;
  pb->cap = a_cap;
  pb->step_ok = a_step_ok;
  pb->row = a_row;
  pb->n_creases = fe->n_creases;
  pb->n_state = fe->n_state;
  pb->has_force = fe->has_force;
  pb->force_component = fe->force_comp;
  pb->arc_step = fe->opt.arc_step;
  pb->max_steps = fe->opt.arc_max_steps;
  pb->max_cutbacks = fe->opt.max_cutbacks;
  pb->max_iter = fe->opt.max_iter;
}

/* n_u H^2: the free DoFs and the solid's extent through the thickness (y) */
static double state_scale(const mf_fe3d *fe) {
  double ymin = INFINITY, ymax = -INFINITY;
  for (int i = 0; i < fe->n_nodes; ++i) {
    ymin = fmin(ymin, fe->X[3 * i + 1]);
    ymax = fmax(ymax, fe->X[3 * i + 1]);
  }
  double H = ymax - ymin;
  return (H > 0 ? H * H : 1.0) * (fe->n_free > 0 ? fe->n_free : 1);
}

int fe3d_arc_solve(mf_fe3d *fe, const double *Bs, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  int err = 0;
  mf_result *r0 = NULL;
  double *pool = NULL, Bzero = 0.0;
  arc3 a;
  mf_cont_problem pb;
  memset(&a, 0, sizeof a);
  MF_CHECK(fe && Bs && n > 0 && out, MF_ERR_USAGE, "3D FE arc-length: no fields");
  *out = NULL;
  MF_CALL(mf_cont_check_sweep(Bs, n));
  double B0 = Bs[0], B1 = Bs[n - 1];
  fe->opt.arc_length = 0;                              /* the rest state by the field continuation */
  err = mf_fe3d_solve(fe, B0 == 0.0 ? Bs : &Bzero, 1, NULL, NULL, &r0);
  fe->opt.arc_length = 1;
  if (err) {
    if (B0 == 0.0) *out = r0;
    else mf_result_destroy(&r0);
    return err;
  }
  size_t ns = (size_t)fe->n_state;
  a.fe = fe;
  a.su2 = state_scale(fe);
  MF_MALLOC_GOTO(pool, 4 * ns + (size_t)fe->n_sys + 2 * (size_t)fe->n_creases + 1, double);
  a.R = pool;
  a.Rabs = a.R + ns;
  a.Rp = a.Rabs + ns;
  a.Rm = a.Rp + ns;
  a.b = a.Rm + ns;
  a.fold = a.b + fe->n_sys;
  arc_problem(&a, &pb);
  mf_cont_start s = {r0->state, NULL, 0.0, r0->iterations[0], r0->event[0] == MF_EVENT_SNAP ? MF_EVENT_SNAP : MF_EVENT_NONE};
  err = mf_cont_solve(&pb, &s, B0, B1, progress, ctx, out);
done:
  fe->load = 1.0;
  mf_result_destroy(&r0);
  mf_free(pool);
  return err;
}
