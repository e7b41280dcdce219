/* magfold engines behind one model interface (docs/architecture.md):
 *   pattern + parameters + list of fields  ->  predicted observables.
 * fit, diagnose and design talk to this interface only.
 * The engine does no I/O and never prints.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_ENGINE_H
#define MF_ENGINE_H

#include "mf_core.h"
#include "mf_effects.h"
#include "mf_pattern.h"
#include "mf_shape.h"
#include "mf_table.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { MF_ENGINE_MEK = 0, MF_ENGINE_FE = 1 } mf_engine_kind;

/** Options of a model. Zero-initialise and set what you need (mf_model_options_default). */
typedef struct {
  mf_engine_kind engine;
  const char *engine_name; /**< a registered engine by name (mf_engine_count); NULL: chosen from
                                `engine`, fe_method and the pattern (a sheet: "sheet") */
  int links;          /**< MEK: rigid links of a monolithic magnetic strip (default 100) */
  double tol;         /**< scaled gradient tolerance of Newton (default 1e-11) */
  int max_iter;       /**< Newton iterations per field step (default 100) */
  int max_cutbacks;   /**< field-step halvings before giving up (default 12) */
  double max_step_rad;/**< MEK: largest rotation change per continuation sub-step (default 0.2) */
  int min_eig;        /**< 1: compute the smallest Hessian eigenvalue of every row (default);
                           0: only count the negative ones (fitting does not need more) */
  /* FE engine; zero = default */
  int fe_plane_stress;     /**< FE: 1 = plane stress (displacement form), 0 = plane strain (default) */
  int fe_follow;           /**< FE: magnetization follows 0 = the stretch, -(F M~).B (default); 1 = the
                                rotation, -(R M~).B */
  int fe_displacement;     /**< FE: 1 = plain P2 displacement elements; 0 = mixed P2/P1 (default) */
  int fe_small_strain;     /**< FE: 1 = linear-elastic materials use the small-strain energy (for
                                verification at small strain); 0 (default) = they are modelled as
                                neo-Hookean with the same E and nu, objective at large rotation */
  double fe_dof_density;   /**< FE: mesh nodes per mm^2 (0 = the MAE-composites paper's Table 3 default) */
  const struct mf_mesh *fe_mesh; /**< FE: a mesh to use (copied) instead of meshing the pattern */
  /* FE magnetic method; zero = default */
  int fe_method;           /**< FE: MF_FE_ZEEMAN (default: the energy method, a body couple, no air) or
                                MF_FE_MSS (magnetostatics in an air box, Maxwell-stress forces) */
  double fe_mss_tol;       /**< FE MSS: relative change of the magnetic forces that ends the staggered
                                iteration of a field step (default 1e-4) */
  double fe_mss_relax;     /**< FE MSS: first relaxation factor of the staggered iteration, then
                                Aitken's (default 1) */
  int fe_mss_max_iter;     /**< FE MSS: staggered iterations per field step (default 60) */
  int fe_mss_accel;        /**< FE MSS in 3D: the staggered iteration's accelerator, MF_MSS_ACCEL_IQN
                                (default: least-squares quasi-Newton, engine/iqn.c) or
                                MF_MSS_ACCEL_AITKEN (Aitken's relaxation, the 2D method's) */
  int fe_layers;           /**< FE MSS: elements through the thinnest part (substrate or patch) when the
                                density's mesh has fewer: the structure in structured layers
                                (mf_mesh_options.layers); 0 = default (MF_FE_MSS_LAYERS when
                                fe_dof_density is 0, none when it is given), < 0 = none */
  double fe_air_box[2];    /**< FE MSS: air box / strip length and / thickness (0: Table 3, but at
                                least 3 strip lengths along x and 2.5 along y: room to bend) */
  /* strips (MEK, FE energy method) and sheets: pseudo-arc-length continuation; zero = off / default */
  int arc_length;          /**< 1 = trace the equilibrium path in (state, B) by pseudo-arc-length
                                continuation from the sweep's first field to its last, through limit
                                points; the rows are the path's points in path order (B may go back
                                and forth). The FE's Maxwell-stress method refuses it (MF_ERR_INPUT) */
  double arc_step;         /**< first arc step in the scaled norm (sheets: RMS vertex displacement /
                                sheet size; strips: RMS rotation / 1 rad, FE: RMS displacement / strip
                                thickness; and B / sweep span; default 0.02); adapted from there */
  int arc_max_steps;       /**< arc steps before the path stops short of the end (default 2000) */
  /* FE dimension; zero = default */
  int dim;                 /**< FE: 2 = a section in plane strain / stress (default, also 0), 3 = the strip as
                                a solid in 10-node tetrahedra (docs/fe3d.md; the energy method) */
  double fe3d_size;        /**< FE 3D: element size (m); 0 = the thinnest layer / fe_layers (2 when 0) */
  int no_contact;          /**< sheets: 1 = faces may pass through each other; 0 (default) = contact at the
                                sheet's thickness (docs/sheet.md, "Contact") */
} mf_model_options;

enum { MF_FE_ZEEMAN = 0, MF_FE_MSS = 1 };
enum { MF_MSS_ACCEL_IQN = 0, MF_MSS_ACCEL_AITKEN = 1 };

void mf_model_options_default(mf_model_options *o);
/** The options of the same FE model on a mesh 2x finer in each direction, for discretisation-error
 *  estimates (simulate --mesh-error, diagnose's mesh guard): 2D 4x the nodes per mm^2 (of o's
 *  density or the pattern's default) and twice the layers of an MSS mesh; 3D half the element
 *  size (twice the layers). *density (nodes/mm^2, 2D) and *layers: what was set, 0 otherwise.
 *  1 when such a mesh is defined, 0 when not (not FE, a mesh given, no density known). */
int mf_model_options_finer(const mf_pattern *p, const mf_model_options *o, mf_model_options *fine, double *density,
                           int *layers);

/** The FE Maxwell-stress default mesh: P2 elements through the thinnest part (docs/mss.md). */
#define MF_FE_MSS_LAYERS 4
/** The 3D FE engine's default elements through the thinnest layer (mf_model_options.fe_layers 0). */
#define MF_FE3D_LAYERS 2

/** Progress callback: done of total field steps; return non-zero to stop. */
typedef int (*mf_progress_fn)(void *ctx, int done, int total);

/** Results of a field sweep. Angles in rad, lengths in m, forces in N, fields in T.
 *  All arrays are owned by the result (mf_result_destroy). Row r is field B[r]. */
/** Events on the way to a row of a sweep. */
enum {
  MF_EVENT_NONE = 0,
  MF_EVENT_SNAP = 1,        /**< the stable branch ended (fold point): the state jumped */
  MF_EVENT_BIFURCATION = 2, /**< the continued state became unstable; the stable branch was followed */
  MF_EVENT_UNSTABLE = 3,    /**< the state reported is an unstable equilibrium */
  MF_EVENT_LIMIT = 4,       /**< arc-length: this row is a limit point of the path (dB/ds = 0: the field
                                 turns back; under a field sweep the state snaps here) */
  MF_EVENT_BRANCH = 5       /**< arc-length: the count of negative Hessian eigenvalues changed since the
                                 previous row without a limit point: a bifurcation point lies between */
};

typedef struct {
  int n_rows;        /**< rows solved (on a solver failure: the converged rows) */
  int n_requested;   /**< rows asked for */
  int n_creases;
  int n_state;       /**< unknowns per state */
  int has_force;     /**< 1 when a reaction force is an observable */
  int force_component; /**< 0 = x, 1 = y (of <measure>) */
  double *B;         /**< [n_rows] field magnitude along the pattern's field direction */
  double *fold;      /**< [n_rows * n_creases] fold angles (docs/architecture.md) */
  double *tip;       /**< [2 n_rows] free-end mid-thickness point relative to the start */
  double *tip_angle; /**< [n_rows] rotation of the free end */
  double *force;     /**< [2 n_rows] reaction force exerted BY the structure ON the end support */
  double *disp;      /**< [2 n_rows] prescribed end displacement (NaN components when free) */
  double *energy;    /**< [n_rows] total potential energy, J */
  double *min_eig;   /**< [n_rows] smallest eigenvalue of the (reduced) Hessian, scaled by the
                          largest crease stiffness (N m/rad); < 0: unstable */
  int *n_negative;   /**< [n_rows] number of negative eigenvalues */
  int *iterations;   /**< [n_rows] Newton iterations spent */
  double *state;     /**< [n_rows * n_state] converged unknowns */
  double *multiplier;/**< [n_rows * 2] Lagrange multipliers of the end constraints (0 if none) */
  int *event;        /**< [n_rows] MF_EVENT_*: what happened on the way to this row */
  int lost_stability_row; /**< first row where a stable branch was lost, -1 if never */
} mf_result;

/** Allocate a result of n rows for an engine (rows filled by the engine; n_rows starts at 0).
 *  *out: mf_result_destroy. */
int mf_result_create(int n, int n_creases, int n_state, int has_force, int force_component, mf_result **out);
void mf_result_destroy(mf_result **r);
/** The result as a table in the recording format (docs/recording-format.md): B_mT, fold<k>_deg, tip_x_mm,
 *  tip_y_mm, tip_angle_deg, [disp_mm, force_mN]. *out: mf_table_destroy. */
int mf_result_to_table(const mf_result *r, mf_table **out);

typedef struct mf_model mf_model;

/** Bind an engine to a validated pattern (copied; the caller keeps its own). */
int mf_model_create(const mf_pattern *p, const mf_model_options *opt, mf_model **out);
void mf_model_destroy(mf_model **m);

/** Solve the sweep B[0..n-1] (T, along the pattern's field direction), continuing from the
 *  rest state through each field in turn (sub-stepping as needed). On a solver failure
 *  returns MF_ERR_SOLVER with *out holding the converged rows (n_rows < n_requested) and
 *  a message naming the field and the reason. progress may be NULL; when it returns non-zero
 *  the sweep ends early without an error (n_rows < n). */
int mf_model_solve(mf_model *m, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out);

/** Geometry of a solved state (row of a result of this model). */
int mf_model_shape(const mf_model *m, const mf_result *r, int row, mf_shape *out);

/** Rotational stiffness of crease k (1-based) at rest, N m/rad: the MEK's E I / L, the sheet
 *  engine's L E t_c^3 / (12 (1 - nu^2) w) (with crease-stiffness factors); MF_ERR_USAGE for the FE or a k
 *  out of range. */
int mf_model_crease_stiffness(const mf_model *m, int k, double *stiffness);
/** Rest angle rho0 of crease k (1-based), rad: its hinge energy is 1/2 k (rho - rho0)^2 with k of
 *  mf_model_crease_stiffness and rho the fold angle of mf_result fold[]. The sheet engine's and the
 *  MEK's creases rest flat (0); MF_ERR_USAGE for an engine without hinge springs (FE) or a k out of
 *  range. */
int mf_model_crease_rest(const mf_model *m, int k, double *rest);

/** Number of creases, and the number of unknowns of a state. */
int mf_model_n_creases(const mf_model *m);
int mf_model_n_state(const mf_model *m);
/** 1 when the model predicts a reaction force (force_mN, disp_mm): supports at both ends. */
int mf_model_has_force(const mf_model *m);

/* ---- parameters (the vector the fit and design act on) ----
 * "E": substrate Young's modulus (Pa; Mooney-Rivlin: scales C10 and C01 together);
 * "M": remanence of every magnetic material (A/m), by a common scale;
 * "g": gravity magnitude (m/s^2). The effect catalog adds the names of its parameters. */
int mf_model_get_param(const mf_model *m, const char *name, double *value);
int mf_model_set_param(mf_model *m, const char *name, double value);
/** 1 when the model's engine implements catalog effect `name` (docs/physics.md: the MEK all but
 *  self-field; the FE gravity, crease-stiffness, patch-magnetization, self-field with --method
 *  mss), else 0. diagnose tries only these. */
int mf_model_has_effect(const mf_model *m, const char *name);

/** The engine's title for reports ("MEK", "FE", "FE (Maxwell stress)", "sheet", ...). */
const char *mf_model_engine_title(const mf_model *m);
/** The options the model was created with. */
const mf_model_options *mf_model_options_of(const mf_model *m);
/** Compute each row's smallest Hessian eigenvalue (1) or only count the negative ones (0, what a
 *  fit needs); returns the previous setting. */
int mf_model_set_spectra(mf_model *m, int on);

/** The registered engines: their number, and for engine i its name (as engine_name), how a user
 *  selects it (e.g. "fe --method mss"), its report title and the catalog effects it implements.
 *  Any output pointer may be NULL. MF_ERR_USAGE for i out of range. */
int mf_engine_count(void);
int mf_engine_info(int i, const char **name, const char **label, const char **title, mf_effect_set *effects);

/* ---- predictions and fitting (docs/physics.md) ---- */

/** Predict the recording: the model at the recording's B_mT values, a table in the recording
 *  format with one row per recording row. The rows differ only in their field, so the distinct
 *  fields are solved as one sorted sweep on each side of zero (continuation from the rest state
 *  outwards; a repeated field is solved once). When that sweep leaves a stable branch (a snap, a
 *  bifurcation, an unstable row) or fails, the equilibrium depends on the path and the rows are
 *  continued in their recorded order instead. On a solver failure returns MF_ERR_SOLVER. */
int mf_model_predict(mf_model *m, const mf_table *rec, mf_table **out);
/** mf_model_predict with progress (done and total in solved fields; may be NULL): for long
 *  recordings. */
int mf_model_predict_progress(mf_model *m, const mf_table *rec, mf_progress_fn progress, void *ctx, mf_table **out);

/** Check a recording against what the model predicts, before any solve: every column is B_mT,
 *  an observable of the model (fold<k>_deg for k up to its creases, tip_x_mm, tip_y_mm,
 *  tip_angle_deg on strips, force_mN and disp_mm with a two-end support), the "_sd" of one
 *  present, or a column of the user's own that magfold does not know (ignored); every
 *  standard deviation of an observed value is positive and finite (and present: a row is
 *  weighted only as a whole); every value is of a plausible size (|B| <= 1e5 mT, angles
 *  <= 36000 deg, lengths <= 1e6 mm, forces <= 1e9 mN; sd >= 1e-9 of the column's unit).
 *  MF_ERR_INPUT with "FILE:LINE: ..." (the table's source and lines) on the first problem. */
int mf_recording_check(const mf_model *m, const mf_table *rec);

/** Weighted residuals (prediction - recording) / sd over every observable column present in
 *  both tables (fold<k>_deg, tip_x_mm, tip_y_mm, tip_angle_deg, force_mN) and every row with
 *  a value. sd from the "<column>_sd" column when present and > 0, else 1 (the column's own
 *  unit). r may be NULL to count; *n receives the count; col[i] (may be NULL) the column of
 *  residual i in `rec`, row[i] its row. *weighted = 1 when any _sd column was used. */
int mf_residuals(const mf_table *pred, const mf_table *rec, double *r, int *col, int *row, int *n, int *weighted);

typedef struct {
  int max_iter;       /**< Levenberg-Marquardt iterations (default 60) */
  double tol;         /**< relative cost change to stop (default 1e-10) */
  int n_starts;       /**< starting points tried per parameter set (default 1) */
  mf_progress_fn progress; /**< called after each iteration (done = iterations, total = 0); may be NULL */
  void *ctx;          /**< passed to progress */
} mf_fit_options;

void mf_fit_options_default(mf_fit_options *o);

/** Result of a least-squares fit. Arrays have n_params entries (corr: n_params^2). */
typedef struct {
  int n_params;
  char (*names)[64];
  double *value;      /**< fitted values in the parameter's unit */
  double *sigma;      /**< standard errors (from J^T W J, scaled by the residual variance when
                           the recording has no _sd columns) */
  double *lo, *hi;    /**< bounds used */
  double *ci_lo, *ci_hi; /**< 95 % intervals, inside the bounds: +-1.96 sigma on log(p - lo) for
                              p > lo (log(hi - p) for p < hi, logit between two bounds), mapped
                              back; +-1.96 sigma on p itself when unbounded */
  int *at_bound;      /**< 1 when the value sits on a bound */
  double *corr;       /**< correlation matrix */
  int n_points;       /**< residuals */
  int weighted;
  double rms;         /**< sqrt(mean r^2) of the residuals (units of the observables, or sd) */
  double rss;         /**< sum r^2 */
  double bic;         /**< n ln(rss/n) + p ln n (unweighted), or rss + p ln n (weighted) */
  double rms_start;   /**< rms before fitting */
  int iterations, evaluations;
  mf_table *prediction; /**< the fitted model's prediction of the recording's rows */
} mf_fit_result;

void mf_fit_result_destroy(mf_fit_result **r);

/** Fit parameters `params[0..np-1]` (names as mf_model_set_param) of the model to the
 *  recording by bounded Levenberg-Marquardt, from the model's current values. The model is
 *  left at the fitted values. */
int mf_fit(mf_model *m, const mf_table *rec, const char *const *params, int np, const mf_fit_options *opt,
           mf_fit_result **out);

/** Write fitted parameter values into a pattern: "E" sets the substrate modulus (Mooney-Rivlin:
 *  C10 and C01 scaled together), "M" scales every remanence, "g" the gravity magnitude, effect
 *  parameters set (or add) the effect in the pattern's <effects>. */
int mf_pattern_apply_params(mf_pattern *p, const char *const *names, const double *values, int n);


/* ---- diagnosis: which physics did the model leave out? (docs/physics.md) ---- */

/** A candidate explanation: the baseline plus one catalog effect (at one location). */
typedef struct {
  char effect[64];      /**< catalog name */
  int location;         /**< crease or patch number, 0 when not located */
  int n_params;         /**< effect parameters (the baseline scale is refitted too) */
  char pname[2][64];    /**< full parameter names, e.g. "crease-stiffness:3" */
  double value[2], sigma[2];
  double baseline_value;/**< the refitted baseline parameter */
  double rms, bic, delta_bic;  /**< delta_bic = bic - baseline bic (< 0: better) */
  int on_bound;         /**< a parameter sits on a physical bound */
  int failed;           /**< the fit did not converge / the model had no solution */
  double holdout_rms;   /**< rms at the held-out rows after fitting the others (NaN: not computed) */
  int rejected;         /**< not eligible for the verdict (reason says why) */
  char reason[160];
  mf_table *prediction; /**< prediction at the recording's rows */
} mf_candidate;

/** One effect of a verdict (or of the closest partial explanation): a catalog effect at a
 *  location with the values of the joint fit of the whole model. */
typedef struct {
  char effect[64];      /**< catalog name */
  int location;         /**< crease or patch number, 0 when not located */
  int n_params;
  char pname[2][64];    /**< full parameter names, e.g. "crease-stiffness:3" */
  double value[2], sigma[2];
} mf_diag_effect;

/** Effects a combined verdict may hold (forward selection stops there). */
#define MF_DIAG_MAX_EFFECTS 3

typedef struct {
  const char *baseline_param; /**< the one scale parameter of the baseline (default "E") */
  double min_delta_bic;       /**< clear margin: a verdict needs delta_bic below -this (default 10) */
  double noise;               /**< known noise in the observables' units; 0: estimate it */
  const char *only;           /**< comma-separated catalog names: try only these (NULL: every effect
                                   the engine implements) */
  mf_progress_fn progress;    /**< called after each candidate (may be NULL) */
  void *ctx;
} mf_diagnose_options;

void mf_diagnose_options_default(mf_diagnose_options *o);

typedef struct {
  int n_points;
  double noise;               /**< estimated (or given) noise */
  int noise_estimated;        /**< 1: from the data's third differences, 0: from _sd or given */
  double noise_dof;           /**< degrees of freedom of the noise estimate (its variance that of
                                   noise^2 chi2(nu) / nu); INFINITY for a stated noise */
  char baseline_param[16];
  double baseline_value, baseline_sigma, baseline_rms, baseline_bic;
  mf_table *baseline_prediction;
  int n_obs;                  /**< observables in the recording */
  char (*obs_names)[48];
  double *obs_rms;            /**< baseline rms per observable */
  double field_range[2];      /**< mT: where the baseline misses by more than twice the noise */
  char where[256];            /**< e.g. "creases 2-3, grows with field" */
  int n_candidates;
  mf_candidate *candidates;   /**< sorted best (lowest BIC) first */
  int verdict;                /**< index of the single candidate of the verdict's first effect, -1 for
                                   none and unexplained (the verdict's effects: effects[]) */
  int runner_up;              /**< an eligible candidate within 2 of the winner's BIC (the data
                                   cannot tell them apart), -1 when the verdict is clear */
  double rms_before, rms_after;
  int n_holdout;              /**< recording rows held out (every third; 0 when fewer than 9 rows) */
  double baseline_holdout_rms;/**< the baseline's rms at those rows, fitted on the others (NaN: none) */
  mf_pattern *baseline_pattern; /**< the pattern the baseline ran on (owned): the input, or with
                                     --method mss the input with self-field 0 */
  char explanation[1024];
  /* the best model: the baseline plus up to MF_DIAG_MAX_EFFECTS effects (forward selection
   * by BIC with the hold-out check, then backward elimination), all parameters fitted jointly */
  char rms_units[8];          /**< units of the rms and the noise: "deg", "mm", "mN" (unweighted;
                                   "deg" whenever an angle is recorded) or "sd" (weighted by _sd) */
  int n_effects;              /**< effects of the verdict: 0 for none and for unexplained */
  mf_diag_effect effects[MF_DIAG_MAX_EFFECTS]; /**< in the order forward selection added them */
  int n_model;                /**< effects of the best model (the verdict's, or the closest's) */
  mf_diag_effect model[MF_DIAG_MAX_EFFECTS];
  double model_baseline_value;/**< the baseline parameter refitted with the best model */
  double model_rms, model_bic;/**< the best model's rms and BIC (the baseline's when n_model = 0) */
  mf_table *model_prediction; /**< the best model's prediction (owned; NULL when n_model = 0) */
  int unexplained;            /**< 1: the best model still misses clearly; no cause is named */
  double chi2, chi2_limit;    /**< rss / noise^2 of the best model, and n_dof + 3 sqrt(2 n_dof) */
  double rms_limit;           /**< the rms above which the best model misses by its size alone: the
                                   noise times the 0.998 quantile of the rms ratio of pure noise (from
                                   n_dof and noise_dof), at least 1.25 */
  double runs_z;              /**< Wald-Wolfowitz runs test of the best model's residual signs along
                                   B, pooled over the observables (z < -3: structured residual) */
  char residual_where[256];   /**< where the best model's residual sits */
  double residual_range[2];   /**< mT: where it exceeds twice the noise (NaN: nowhere) */
  int model_form_suspect;     /**< 1: the MEK's rigid-link idealisation may explain the miss */
  double model_form_gap;      /**< rms gap between the MEK and the FE (energy method) on the fitted
                                   baseline, less its part along the baseline parameter's direction
                                   (rms units); NaN when not run: the FE runs only when effects are
                                   named or the residual suggests a model-form error; on a mesh of
                                   a quarter of the default nodes when that screen settled it */
  double model_form_fe_rms;   /**< the FE baseline's rms against the recording, refitted to first
                                   order (rms units); NaN when not run */
  int model_form_fe_explains; /**< 1: that FE baseline fits about as well as the MEK with its effects */
  int tentative;              /**< 1: effects named, but the best model's rms is beyond 1.5 times an
                                   estimated noise (what would be a miss against a well-known one)
                                   and within rms_limit: the data cannot tell whether it fits */
  int unexplained_by;         /**< why unexplained: 1 the best model misses (chi2), 2 its effects are
                                   within the MEK's model-form error, 3 within the discretisation error */
  double explained_fraction;  /**< rms change of the prediction made by the effects / rms of the
                                   recorded observables (NaN without effects) */
  double discretisation_error;/**< FE: rms difference (rms units) of the fitted baseline on a mesh
                                   2x finer in each direction; NaN when not estimated */
  double fine_dof_density;    /**< the finer mesh's nodes per mm^2 (0 when not estimated) */
  int fine_layers;            /**< the finer mesh's elements through the thinnest part (MSS; 0: none) */
  char advice[512];           /**< what to measure or change next ("" when nothing to say) */
  int n_alt;                  /**< effects of the closest rival of the verdict's model (a model
                                   within delta BIC min_delta_bic of it; 0: none that close) */
  mf_diag_effect alt[MF_DIAG_MAX_EFFECTS];
  double alt_delta_bic;       /**< the rival's BIC - the verdict model's BIC (>= 0) */
} mf_diagnosis;

void mf_diagnosis_destroy(mf_diagnosis **d);

/** Diagnose a recording against a pattern: fit the baseline, locate the mismatch, fit every
 *  catalog effect (every location for located ones) on top, rank by BIC, reject fits on a
 *  bound or within noise, check the eligible ones on held-out rows (every third row of a
 *  recording of 9 or more: fitted on the rest, they must predict those better than the
 *  baseline does). From the winner, forward selection adds effects (all parameters refitted
 *  jointly, up to MF_DIAG_MAX_EFFECTS) and backward elimination drops those that no longer
 *  earn their place; the best model is tested against the noise (chi2, runs test) and, for
 *  the MEK, against its own model-form error, for the FE against the mesh's discretisation
 *  error (one extra solve on a mesh 2x finer). The verdict: the effects, "none", or
 *  unexplained with the closest partial explanation (docs/diagnosis.md). */
int mf_diagnose(const mf_pattern *p, const mf_model_options *mo, const mf_table *rec, const mf_diagnose_options *opt,
                mf_diagnosis **out);

/* ---- FE fields for VTU output ---- */

/** Fields of one solved FE state on the P2 mesh. Arrays owned by the struct: mf_fe_fields_free. */
typedef struct {
  int n_nodes, n_elements;  /**< elements are P2 triangles, 6 nodes (VTK quadratic triangle order) */
  double *xy;          /**< [2 n_nodes] reference positions, m */
  double *u;           /**< [2 n_nodes] displacements, m */
  double *p;           /**< [n_nodes] pressure, Pa (mixed form: P1 field; else -tr(sigma)/3) */
  double *sigma;       /**< [9 n_nodes] Cauchy stress (row-major 3x3, nodal averages), Pa */
  double *mdir;        /**< [2 n_nodes] current magnetization direction (0 where not magnetic) */
  double *mref;        /**< [2 n_elements] written (reference) magnetization direction, unit (0 0 where not
                            magnetic): what the pictures colour by */
  int *fixed;          /**< [n_nodes] 1 clamped, 2 moved by a prescribed end displacement, 0 free */
  double gravity[2];   /**< m/s^2: the body-force acceleration acting (0 0 without gravity) */
  int *conn;           /**< [6 n_elements] */
  int *region;         /**< [n_elements] 0 substrate, i = patch i */
  double B;            /**< T */
} mf_fe_fields;

/** Fields of row `row` of a result of an FE model; MF_ERR_USAGE for an MEK model. */
int mf_model_fields(const mf_model *m, const mf_result *r, int row, mf_fe_fields *out);
/** Free the arrays of fields and zero the struct; safe on a zeroed struct. */
void mf_fe_fields_free(mf_fe_fields *f);

/** Fields of one solved state of a 3D FE model (a strip's 10-node tetrahedra or a sheet's 18-node
 *  wedges). Arrays owned by the struct: mf_fe3d_fields_free. */
typedef struct {
  int n_nodes, n_elements;
  int nodes_per_element; /**< 10: VTK_QUADRATIC_TETRA (24); 18: VTK_BIQUADRATIC_QUADRATIC_WEDGE (32) */
  int sheet;           /**< 0: a strip's frame (x along the strip, y through it, z across); 1: a sheet's
                            (x, y in the flat sheet, z the normal of its top face) */
  double *xyz;         /**< [3 n_nodes] reference positions, m */
  double *u;           /**< [3 n_nodes] displacements, m */
  int *conn;           /**< [nodes_per_element n_elements] nodes in the VTK cell's order */
  int *region;         /**< [n_elements] 0 substrate (a sheet's panels), i = patch i, -k a sheet's crease k */
  double *sigma;       /**< [9 n_elements] elastic Cauchy stress P F^T / J (row-major 3x3), the mean over
                            each element's quadrature points, Pa */
  double *mref;        /**< [3 n_elements] written (reference) magnetization direction, unit (0 where not magnetic) */
  double *mdir;        /**< [3 n_elements] current direction F M / |F M| at the element's centroid (0 where not magnetic) */
  int *fixed;          /**< [n_nodes] 1 clamped, 0 free */
  double field_dir[3]; /**< unit direction of the applied field */
  double gravity[3];   /**< m/s^2: the body-force acceleration acting */
  double B;            /**< T */
} mf_fe3d_fields;

/** Fields of row `row` of a result of a 3D FE model; MF_ERR_USAGE for any other model. */
int mf_model_fields3d(const mf_model *m, const mf_result *r, int row, mf_fe3d_fields *out);
/** Free the arrays of f and zero it; safe on a zeroed struct. */
void mf_fe3d_fields_free(mf_fe3d_fields *f);
/** One line about the model's discretisation and solver work so far, for reports (the 3D FE's
 *  mesh, DoFs, Newton iterations and factorizations); MF_ERR_USAGE when the engine has none. */
int mf_model_summary(const mf_model *m, char *line, size_t n);

/* ---- the magnetic field of a Maxwell-stress model (pictures, VTU) ---- */

/** The field of one solved row on the mesh of structure and air, as data: node positions of the
 *  moved mesh xy [2 n_nodes] (m), the potential A [n_nodes] (A_z, T m), the Maxwell nodal forces
 *  force [2 n_nodes] (N), the magnetization m
 *  [2 n_elem n_qp] (A/m, at the engine's quadrature points), structure [n_elem] (the FE element
 *  of the structure, -1 for air), the P2 connectivity (elem_node from elem_start[e], VTK order),
 *  the interface edges between magnetization classes (mid, normal, traction: [2 n_interface]
 *  each; m, unit, Pa), the mesh itself (reference positions) and the row's field. Everything is
 *  owned by the model and valid until its next solve or view. */
typedef struct {
  int n_nodes, n_elem, n_qp;
  const double *xy, *A, *force, *m;
  const int *structure, *elem_node, *elem_start;
  int n_interface;
  const double *mid, *normal, *traction;
  const struct mf_mesh *mesh;
  double B;                  /**< T, along field_dir */
  double field_dir[2], width;/**< the pattern's field direction; the strip's width (m) */
  double self;               /**< the self-field factor */
  const void *solver;        /**< for mf_field_view_B */
} mf_field_view;

/** The field of row `row` of a result of this model; MF_ERR_USAGE when its engine computes no
 *  magnetic field (all but the FE's Maxwell-stress method). */
int mf_model_field_view(mf_model *m, const mf_result *r, int row, mf_field_view *out);
/** B (T) at local point (xi, eta) of element e of the view's mesh, and the point's position x
 *  (m; may be NULL). MF_ERR_INPUT when e is out of range. */
int mf_field_view_B(const mf_field_view *v, int e, double xi, double eta, double B[2], double x[2]);

/** Counts and timings of a Maxwell-stress model's solves (totals since creation). */
typedef struct {
  long staggered_iters;    /**< mechanics solves of the staggered iteration */
  int max_staggered;       /**< most staggered iterations of one equilibrium */
  int equilibria;          /**< equilibria attempted (field sub-steps and retries) */
  int n_rows;              /**< rows of the last sweep */
  const int *row_iters;    /**< [n_rows] staggered iterations spent on the way to each row */
  double t_field;          /**< s: mesh motion, magnetostatics and forces */
  double t_mech;           /**< s: the mechanics solves */
  int field_solves;
  long field_nodes;
  double self;             /**< the self-field factor */
} mf_field_stats;

/** The statistics of the field solves; MF_ERR_USAGE as mf_model_field_view. */
int mf_model_field_stats(const mf_model *m, mf_field_stats *out);

/* ---- sheets: the bar-and-hinge engine ---- */

/** 1 when the model is a sheet's (mf_model_create on a pattern with a sheet). */
int mf_model_is_sheet(const mf_model *m);
/** Number of sheet vertices (0 for a strip model). */
int mf_model_sheet_n_vertices(const mf_model *m);
/** 3D positions (m) of every sheet vertex in row `row` of a result of this sheet model, in the
 *  sheet's frame (flat sheet in x-y, z the top-face normal): xyz [3 n_vertices], caller-owned.
 *  MF_ERR_USAGE for a strip model. */
int mf_model_sheet_coords(const mf_model *m, const mf_result *r, int row, double *xyz);
/** The faces' contact in row `row` of a result of this sheet model: *n_pairs the active pairs
 *  (vertex-triangle and edge-edge within the barrier's reach), *force the sum of their normal
 *  forces (N); 0 and 0 with contact off. MF_ERR_USAGE for a strip model. */
int mf_model_sheet_contact(const mf_model *m, const mf_result *r, int row, int *n_pairs, double *force);
/** The model's sheet (triangulated; owned by the model), or NULL for a strip model. */
const struct mf_sheet *mf_model_sheet(const mf_model *m);

/* ---- MEK internals exposed for tests and benchmarks ---- */

/** Total potential energy, gradient [n] and Hessian [n*n] (row-major; NULL to skip) at state
 *  x [n] and field B (T); for the free unknowns (angles, stretches) of the chain. */
int mf_mek_energy(mf_model *m, double B, const double *x, double *energy, double *grad, double *hess);

#ifdef __cplusplus
}
#endif
#endif
