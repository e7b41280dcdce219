/* Inverse design's module-private header (engine/): the pieces both designers share, in
 * design_lm.c (the sorted targets and their sweep, linear constraints, the convex QP of one
 * projected Levenberg-Marquardt step, the LM loop itself over caller-supplied evaluation and
 * Jacobian callbacks, the "what holds a target back" analysis, the polarity start candidates,
 * the figures of a final design), and the two designers mf_design (design.c) chooses between:
 * the strip's (design_strip.c) and the sheet's (design_sheet.c).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_DESIGN_INTERNAL_H
#define MF_DESIGN_INTERNAL_H

#include "mf_private.h"

#include "mf_design.h"

#define MF_DESIGN_RAD2DEG (180.0 / MF_PI)
#define MF_DESIGN_MAX_PATCHES 64

/** Linear constraints A y <= b over nv optimizer variables; kind/who describe each row for
 *  the report (meaning chosen by the designer). */
typedef struct {
  int m, nv, cap;
  double *A, *b;   /**< [cap * nv], [cap] */
  int *kind, *who; /**< [cap] */
} mf_design_lincon;

/** Room for cap rows over nv variables (rows zeroed, m = 0). */
int mf_design_lincon_alloc(mf_design_lincon *C, int cap, int nv);
void mf_design_lincon_free(mf_design_lincon *C);
/** b_i - A_i y. */
double mf_design_lincon_slack(const mf_design_lincon *C, int i, const double *y);

/** min 1/2 d'Gd + g'd  s.t.  A d <= s (s >= 0: slacks at d = 0), primal active set from d = 0.
 *  G [n * n], A [m * n] row-major; d [n] out. */
int mf_design_qp(int n, const double *G, const double *g, int m, const double *A, const double *s, double *d);

/** Weights of a soft target relative to an exact one: inside its band it still pulls towards its
 *  angle (so a design that can keep it exactly does), but an exact target wins there; beyond the
 *  band it counts as much as an exact target (a stiffer wall, 3 or 10, stalls the LM at the kink
 *  and, 0.1, lets a kept crease flip its sense: docs/design.md). */
#define MF_DESIGN_SOFT_WEIGHT 0.1
#define MF_DESIGN_SOFT_WALL 1.0
/** The LM residual of one target in degrees: fold - angle; for a soft target (tol > 0) w (fold -
 *  angle) inside angle +- tol, continued with slope MF_DESIGN_SOFT_WALL beyond (w =
 *  MF_DESIGN_SOFT_WEIGHT); INFINITY tol: 0 (not designed for). */
double mf_design_residual(const mf_design_target *t, double fold);
/** The error of one target (rad, >= 0): |fold - angle|; a soft target's distance beyond its band. */
double mf_design_error(const mf_design_target *t, double fold);
/** x (m) rounded to a multiple of prec (m) as the file will hold it: the decimals of prec in the
 *  file's units (mpu m per unit) parsed back and scaled (no 4.999999999999997); x when prec <= 0. */
double mf_design_round(double x, double prec, double mpu);
/** conflict[j] = 1 when target j's sign contradicts sense[j] (+1 valley label, -1 mountain, 0 none);
 *  returns their number. */
int mf_design_label_conflicts(const mf_design_target *t, int nt, const int *sense, int *conflict);
/** When an exact target (not a label conflict) folds with the opposite sign: a phrase naming the worst
 *  such target and what to do into buf; returns 1, else 0. */
int mf_design_wrong_sense(mf_design_result *R, const mf_design_target *t, int nt, unsigned free_bits, char *buf,
                          size_t n);

/** 1/2 sum r^2 with r = mf_design_residual in degrees; r_deg [nt] may be NULL. */
double mf_design_cost(int nt, const double *fold, const mf_design_target *t, double *r_deg);
double mf_design_max_abs(int n, const double *v);

/** One projected LM run (the designer's problem behind callbacks). y is in optimizer units
 *  (mm for lengths), the residuals in degrees. eval: folds [nt] (rad) at y and an opaque
 *  state for jac (MF_ERR_SOLVER: no equilibrium there); jac: J [nt * nv] in deg per unit at
 *  the state of y; drop frees a state (safe on NULL). */
typedef struct {
  int nv, nt;
  const mf_design_target *t;
  const mf_design_lincon *C;
  double cap;       /**< largest step (max norm, optimizer units) */
  double tol_deg;   /**< stop when every |r| is below */
  int max_iter;
  int (*eval)(void *ctx, const double *y, double *fold, void **state);
  int (*jac)(void *ctx, const double *y, void *state, double *J);
  void (*drop)(void **state);
  void *ctx;
  mf_progress_fn progress;
  void *pctx;
  int *iterations;  /**< incremented per trial step */
} mf_design_lm;

/** From a feasible y (updated to the best point found); *cost = 1/2 sum r^2 (deg^2), INFINITY
 *  when the start has no equilibrium. */
int mf_design_lm_run(const mf_design_lm *L, double *y, double *cost);

/** Which active rows of C (slack <= act_tol at y) the min-norm Gauss-Newton step d = argmin
 *  |J d + r| pushes against when the targets are not reached. J [nt * nv] deg per unit (NaN
 *  read as 0), r [nt] deg. active[i] = 1 for active rows, blocks[i] = 1 when it holds a
 *  target back (only when reached == 0). Arrays [C->m]. */
int mf_design_blocking(const mf_design_lincon *C, int nt, const double *J, const double *r, const double *y,
                       double act_tol, int reached, int *active, int *blocks);

/** Polarity start candidates: every sign vector when np <= 10, else the input and each single
 *  flip; *n of them into sign [n * MF_DESIGN_MAX_PATCHES] (+-1), *sign allocated here
 *  (mf_free). Without polarity freedom: the input only. */
int mf_design_polarity_candidates(int np, int free_polarity, int **sign, int *n);

/** Targets checked against nc creases (what: "strip" or "sheet" for the message), copied and
 *  sorted by field then crease into *sorted (mf_free). */
int mf_design_sort_targets(const mf_pattern *p, const mf_design_target *t, int nt, int nc, const char *what,
                           mf_design_target **sorted);
/** The sweep solved for sorted targets t: the pattern's increasing field values below the
 *  largest target field and every target field; trow [nt] = row of each target. *Bs, *trow:
 *  mf_free. */
int mf_design_sweep(const mf_field *f, const mf_design_target *t, int nt, double **Bs, int *nB, int **trow);
/** Extend q's field values so that every target field is a row of `magfold simulate`. */
int mf_design_add_target_fields(mf_pattern *q, const mf_design_target *t, int nt);
/** Folds at the targets [nt] when p is simulated as `magfold simulate` does (its own field
 *  values from rest). */
int mf_design_simulate_check(const mf_pattern *p, const mf_model_options *mo, const mf_design_target *t, int nt,
                             double *fold);

/** The final design's figures: R->sens [nt * nv] NaN when the sensitivity failed on a solver
 *  error (rc_sens == MF_ERR_SOLVER; cleared), R->max_error and R->reached from R->achieved and
 *  the targets. Returns rc_sens when it is another error, else 0. */
int mf_design_finish(mf_design_result *R, int rc_sens, const mf_design_target *t, int nt, int nv, double accept);

/** An LM state of either designer: a solved model and its sweep; drop frees it (safe on NULL). */
typedef struct { mf_model *m; mf_result *r; } mf_design_state;
void mf_design_state_drop(void **st);

/** R->blocking = "blocked by: <phrase>; <phrase>" over the active constraints that hold a target
 *  back (R->active, R->active_blocks); returns the characters written. */
size_t mf_design_blocking_phrase(mf_design_result *R);

/** The strip designer (design_strip.c), called by mf_design for a pattern with a strip. */
int mf_design_strip(const mf_pattern *p, const mf_design_target *t, int nt, const mf_design_options *o,
                    mf_design_result **out);
/** The sheet designer (design_sheet.c), called by mf_design for a pattern with a sheet. */
int mf_design_sheet(const mf_pattern *p, const mf_design_target *t, int nt, const mf_design_options *o,
                    mf_design_result **out);

#endif
