/* Pseudo-arc-length continuation of an engine's equilibrium path (private to the library).
 *
 * An engine describes its problem by callbacks: the residual g(x, B) of its n unknowns, the
 * tangent (Jacobian of g) at (x, B) factored and solved with, the inertia of the factor, dg/dB,
 * the scaled inner product of states. The driver (continuation.c) follows the path
 * z(s) = (x(s), B(s)) of g = 0 by Keller's pseudo-arclength method: predictor along the unit
 * tangent, corrector Newton on the bordered system solved by block elimination (one
 * factorisation, two solves), step adaptation, limit points (Illinois regula falsi on dB/ds,
 * MF_EVENT_LIMIT rows), bifurcation hints (an inertia change without a limit point,
 * MF_EVENT_BRANCH rows), the step bound, progress and cancellation. docs/sheet.md, "Arc-length
 * continuation", and docs/physics.md, "Arc-length continuation of strips".
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_CONTINUATION_H
#define MF_CONTINUATION_H

#include "mf_private.h"

#include "mf_engine.h"

/** An engine's equilibrium problem. A stored state is nx doubles (the n unknowns and whatever
 *  the engine keeps beside them, e.g. fixed coordinates); the driver forms linear combinations
 *  of stored states (the landing on the end field interpolates two of them). Unknown-space
 *  vectors (increments, tangents, residuals) have n entries. Callbacks returning int return 0
 *  on success or an MF_ERR_* code (with the error set), unless said otherwise. */
typedef struct {
  const char *name;   /**< the engine's word for its structure ("sheet", "strip"): starts messages */
  int n, nx, naux;    /**< unknowns; doubles per stored state (>= n); per-point tracked data (may be 0) */
  void *ctx;          /**< passed to every callback */
  /** x [nx] += a du (du [n]). */
  void (*axpy)(void *ctx, double *x, double a, const double *du);
  /** d [n] = the unknowns of x - y (x, y [nx]). */
  void (*diff)(void *ctx, const double *x, const double *y, double *d);
  /** The state part of the scaled inner product, u.v / s_u^2 (u, v [n]); the driver adds
   *  B1 B2 / s_B^2 with s_B the span of the trace in field. */
  double (*sdot)(void *ctx, const double *u, const double *v);
  /** The residual g [n] and the energy *E (J) at (x, B); assembles the tangent that factor
   *  factors. */
  int (*eval)(void *ctx, const double *x, double B, double *g, double *E);
  /** 1 when the residual g [n] at field B is within the engine's tolerance, 0 when not, -1 when
   *  it is not finite. */
  int (*small)(void *ctx, const double *g, double B);
  /** Factor the tangent of the last eval: 0 with *neg the negative eigenvalues of the (reduced)
   *  stiffness, 1 when singular, < 0 on an error. */
  int (*factor)(void *ctx, int *neg);
  /** b [n] := T^-1 b with the last factor. */
  int (*solve)(void *ctx, double *b);
  /** gB [n] = dg/dB at (x, B). */
  int (*dgdB)(void *ctx, const double *x, double B, double *gB);
  /** Optional: the smallest eigenvalue at (x, B), just factored with neg negative eigenvalues,
   *  as the engine reports it (NaN: none); must leave the factor of the tangent at (x, B). */
  double (*min_eig)(void *ctx, const double *x, double B, int neg);
  /** Optional: the fraction (<= 1) of the corrector's update du [n] to take (a step cap). */
  double (*cap)(void *ctx, const double *du);
  /** Optional tracking (angle-unwrapping references): load makes aux [naux] the engine's
   *  references, accept lets them follow the state x (after a predictor or a landing,
   *  iterate = 0; after a corrector update, iterate = 1), store copies them into aux. */
  void (*load)(void *ctx, const double *aux);
  void (*accept)(void *ctx, const double *x, int iterate);
  void (*store)(void *ctx, double *aux);
  /** Optional per-step limit: 1 when the converged x1 [nx] (with the engine's references
   *  following it) is close enough to the step's start x0 (references aux0), 0 to halve the step. */
  int (*step_ok)(void *ctx, const double *x0, const double *aux0, const double *x1);
  /** The engine's columns of row `row` of r for the point x (references aux) with smallest
   *  eigenvalue min_eig (from the min_eig callback): folds, tip, force, disp, multiplier, state,
   *  min_eig. The driver writes B, energy, n_negative, event, iterations. */
  int (*row)(void *ctx, mf_result *r, int row, const double *x, const double *aux, double min_eig);
  int n_creases, n_state, has_force, force_component;  /**< the result's shape */
  double arc_step;    /**< first arc step in the scaled norm (0: 0.02) */
  int max_steps;      /**< arc steps before the path stops (0: 2000) */
  int max_cutbacks;   /**< the smallest step is 2^-(max_cutbacks + 4) of the first */
  int max_iter;       /**< corrector iterations (at most 40 are used) */
} mf_cont_problem;

/** The path's first point: a converged equilibrium at field B (normally the rest state at 0). */
typedef struct {
  const double *x;    /**< [nx] */
  const double *aux;  /**< [naux] the references at x (NULL when naux is 0) */
  double B;           /**< T */
  int iters;          /**< Newton iterations spent on it (its row's count) */
  int event;          /**< the event of its row when it is the first row */
} mf_cont_start;

/** Trace the path from the start to B1, first (without rows) from the start to B0 when B0 is
 *  not the start's field: the rows are the path's points from B0 to B1 in path order.
 *  *out: the rows (mf_result_destroy), also the converged ones on MF_ERR_SOLVER (n_requested =
 *  n_rows + 1 then); a progress callback returning non-zero ends the path early without an
 *  error. */
/** The sweep B[0..n-1] (T) an arc-length trace is asked for: n >= 1, every value finite, the first
 *  and last fields different (the path runs from one to the other). MF_ERR_INPUT otherwise. For
 *  the adapters, before they solve the path's first point. */
int mf_cont_check_sweep(const double *B, int n);
int mf_cont_solve(const mf_cont_problem *pb, const mf_cont_start *start, double B0, double B1, mf_progress_fn progress,
                  void *pctx, mf_result **out);

#endif
