/* MEK engine internals (module-private). The chain is a path of pieces from the start
 * support to the free end; every energy is a sum of local terms on that path.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_MEK_INTERNAL_H
#define MF_MEK_INTERNAL_H

#include "mf_private.h"

#include "mf_engine_impl.h"
#include "mf_linalg.h"

#define MF_MAX_CON 2

typedef enum { PIECE_RIGID = 0, PIECE_ARC = 1 } mf_piece_kind;

/** A piece of the mid-line path. Variable indices -1 mean "fixed at 0". */
typedef struct {
  mf_piece_kind kind;
  int a, b, s;   /**< rigid: angle a; arc: angles a (before), b (after), stretch s */
  double L;      /**< m: rigid length, or rest length of the arc */
} mf_piece;

/** A point carried by the body of angle `a` at local offset d from the start of piece
 *  `piece` (rigid), or the midpoint of the chord of arc piece `piece`. */
typedef struct {
  int piece, on_arc, a;
  double d[2];
  double mass;   /**< kg */
} mf_point;

/** A permanent moment on the body of angle a: m = Mscale * factor * m_ref rotated by
 *  theta_a + psi (psi: the particles' lag, an unknown with the particle-rotation effect). */
typedef struct {
  int a, psi;       /**< angle variable of its body; lag variable or -1 */
  double m_ref[2];  /**< A m^2 at the pattern's remanence */
  double e[2];      /**< unit easy axis in the body frame */
  double vol;       /**< m^3 */
  double len;       /**< m, extent along the body (for sub-dipoles) */
  int patch;        /**< 0-based patch, or -1 for a rod link */
  int point;        /**< index of its centre among the points (for positions) */
} mf_magnet;

/** Effects of the catalog (docs/physics.md) switched on in the model, with their values. */
typedef struct {
  int gravity, induced, stiffening, rotation, gradient, interaction;
  double g_angle;        /**< rad: direction of gravity (effect), from +x counterclockwise */
  double chi;            /**< induced magnetization susceptibility (1) */
  double beta;           /**< hinge stiffening (1/rad^2) */
  double kappa;          /**< particle-rotation stiffness (Pa) */
  double grad;           /**< field gradient (1/m) about the strip's middle */
  double inter;          /**< patch-interaction scale (1 = physical) */
  double *crease_factor; /**< [n_creases] stiffness factors (1 = as written) */
  double *patch_factor;  /**< [n_patches] magnetization factors */
  int n_crease_factor, n_patch_factor;
  int located_crease, located_patch; /**< which located effects were switched on (bit sets not needed: lists) */
} mf_effects;

typedef struct { int a, b; double k; } mf_spring;       /**< 1/2 k (x_b - x_a)^2 (k at E0) */
typedef struct { int s; double k; } mf_stretch;         /**< 1/2 k s^2, k = E A L (at E0) */

typedef struct mf_mek mf_mek;

/** The MEK engine's state (mf_model's impl when its ops are mf_mek_ops). */
struct mf_mek {
  mf_model_options opt;
  const mf_pattern *pattern; /**< the model's (borrowed) */
  int rod;                 /**< monolithic magnetic strip */
  int n_var, n_ang;
  int band;                /**< Hessian bandwidth */
  mf_piece *pieces; int n_pieces;
  mf_point *points; int n_points;
  mf_magnet *magnets; int n_magnets;
  mf_spring *springs; int n_springs;
  mf_stretch *stretches; int n_stretches;
  int n_creases;           /**< the first n_creases springs are the pattern's creases */
  int tip_var;             /**< variable of the end rotation, -1 when fixed */
  int n_con;               /**< tip position constraints (0..2) */
  int con_comp[MF_MAX_CON];
  double con_target[MF_MAX_CON];
  int has_force, force_comp;
  double field_dir[2];
  double gravity[2];
  double E0, E, M0, M, g0, g; /**< reference and current values of the parameters */
  mf_effects fx;
  double length;
  /* per-piece gravity weights, rebuilt when g or masses change */
  double *piece_w;         /**< [n_pieces] downstream mass (+ half of arc-midpoint masses) */
  double k_max;            /**< largest spring stiffness at E0 (for scaling) */
  /* workspace */
  mf_band H, F;
  double *work;            /**< [ (6 + 2 MF_MAX_CON) n_var ] */
  double *fx_work;         /**< non-local effects: node positions, Jacobians, weights */
};

enum { MF_PART_ELASTIC = 1, MF_PART_MAGNETIC = 2, MF_PART_GRAVITY = 4, MF_PART_ALL = 7 };

/** Pi, grad Pi and Hess Pi (added to H; zero it first) at field B (T) and state x, for the
 *  energy parts selected; E, g, H may be NULL. */
void mf_mek_eval_energy(const mf_mek *m, double B, const double *x, unsigned parts, double *E, double *g, mf_band *H);
/** Tip constraints c [n_con], Jacobian J [n_con * n_var] and sum lam_i Hess c_i added to H. */
void mf_mek_eval_constraints(const mf_mek *m, const double *x, const double *lam, double *c, double *J, mf_band *H);

/* Sensitivities of a converged equilibrium (design, implicit-function theorem). With end
 * constraints c(x) = 0 the equilibrium is g + J^T lam = 0, and for a change dp of a parameter
 *   [K J^T; J 0] [dx; dlam] = -[b; dc],  K = Hess Pi + sum lam Hess c,
 *   b = d(g + J^T lam)/dp, dc = dc/dp;  dx = -z - Y S^-1 (dc - J z), z = K^-1 b, Y = K^-1 J^T,
 *   S = J K^-1 J^T (without constraints: dx = -K^-1 b). */
/** Multipliers lam [n_con] of a converged state x at field B (least squares of g + J^T lam = 0). */
int mf_mek_multipliers(mf_mek *m, double B, const double *x, double *lam);
/** Factor K at (B, x, lam) into m->F, keep J and Y in the model's workspace, S [n_con^2] out.
 *  Valid until the model is assembled or solved again. */
int mf_mek_sens_factor(mf_mek *m, double B, const double *x, const double *lam, double *S);
/** d [n_var]: b in, dx/dp out (after mf_mek_sens_factor); dc [n_con] may be NULL (0). */
int mf_mek_sens_solve(mf_mek *m, const double *S, double *d, const double *dc);

/* mek_arc.c: pseudo-arc-length continuation (mf_model_options.arc_length), and the pieces of
 * mek_solve.c it uses */
int mf_mek_arc_solve(mf_mek *m, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out);
/** Newton's scale of generalized forces at field B (what a residual is small against). */
double mf_mek_force_scale(const mf_mek *m, double B);
/** Negative eigenvalues and the smallest one (scaled by the largest crease stiffness; NaN
 *  without opt.min_eig) of the (reduced) Hessian at a converged (x, lam); uses m->H and m->F. */
void mf_mek_stability(mf_mek *m, double B, const double *x, const double *lam, int *n_neg, double *min_eig);
/** The columns of row `row` of r for the state x [n_var] with the end multipliers lam [n_con]
 *  and the end targets at full load target [n_con]: folds, tip, support forces, imposed end
 *  displacements, multipliers, the state. */
void mf_mek_row_columns(const mf_mek *m, mf_result *r, int row, const double *x, const double *lam, const double *target);

/** Read the pattern's <effects> into m->fx (before the chain is built). */
int mf_mek_effects_configure(mf_mek *m);
/** Effect energy terms (all but gravity and the remanent Zeeman term, which eval_energy has). */
void mf_mek_eval_effects(const mf_mek *m, double B, const double *x, double *E, double *g, mf_band *H);
/** Get or set an effect parameter (resolved and checked by the facade), in the catalog's units. */
int mf_mek_effect_param(mf_mek *m, const mf_effect_ref *r, double *get, const double *set);
/** Add w . R(var a + var b) d (b may be -1) to E, g, H. */
void mf_mek_add_rot(int a, int b, const double d[2], const double *x, const double w[2], double *E, double *g, mf_band *H);
/** Add w . v(piece) */
void mf_mek_add_piece(const mf_piece *p, const double *x, const double w[2], double *E, double *g, mf_band *H);

static inline double var_of(const double *x, int i) { return i >= 0 ? x[i] : 0.0; }
/** Tip position (m) of state x. */
void mf_mek_tip(const mf_mek *m, const double *x, double tip[2]);

/** The MEK state of a model, or NULL when the model runs another engine. */
mf_mek *mf_mek_of(const mf_model *model);

/* the ops (engine/mek_solve.c, mek_shape.c) */
int mf_mek_solve(void *impl, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out);
int mf_mek_shape(const void *impl, const mf_result *r, int row, mf_shape *out);

#endif
