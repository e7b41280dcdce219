/* magfold design optimizer (docs/design.md): move patches so that chosen fold angles are reached
 * at chosen fields.
 *
 * Design variables: each patch's start `at` and `length` (continuous), optionally each
 * patch's polarity (its moment flipped as a whole) and face (discrete, by multi-start).
 * Constraints (linear): patches inside the strip, in order, every crease at least
 * min_crease wide, lengths in [len_min, len_max].
 * Method: projected Levenberg-Marquardt (each step a small convex QP with the linear
 * constraints, solved by a primal active-set method); the Jacobian of the fold angles by
 * the implicit-function theorem on the MEK equilibrium, dx/dp = -H^-1 d(grad Pi)/dp, with
 * x the equilibrium reached by continuation from zero field (mf_model_solve).
 * Sheets (a pattern with a <sheet>, engine/design_sheet.c): per patch its translation within
 * its face, its polarity and optionally its in-plane magnetization turn (mf_design_result's
 * sheet fields; docs/sheet.md "Design on sheets"); the same LM and QP, the Jacobian by the IFT
 * on the bar-and-hinge equilibrium.
 * The engine does no I/O and never prints. All quantities SI (m, T, rad).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_DESIGN_H
#define MF_DESIGN_H

#include "mf_core.h"
#include "mf_engine.h"
#include "mf_pattern.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One target: fold angle of crease `crease` (1-based) at field B. */
typedef struct {
  int crease;     /**< 1-based (docs/architecture.md) */
  double B;       /**< T, along the pattern's field direction */
  double angle;   /**< rad, valley positive */
  double tol;     /**< rad: a soft target, met anywhere in angle +- tol (the residual is the distance
                       beyond it); 0: an exact target */
} mf_design_target;

enum { MF_DESIGN_FREE_POLARITY = 1, MF_DESIGN_FREE_FACE = 2,
       MF_DESIGN_FREE_DIRECTION = 4, /**< sheets: the in-plane direction of each patch's magnetization */
       MF_DESIGN_FREE_LABELS = 8     /**< a targeted crease may be relabelled M <-> V to the sense it folds;
                                          without it every M/V label is kept and a target of the other
                                          sense is not designed for (mf_design_result.label_conflict) */ };

typedef struct {
  double min_crease;   /**< m; < 0: the narrowest crease of the input (at least 0.1 mm) */
  double len_min, len_max; /**< m; <= 0: 0.5 x the shortest / 1.5 x the longest input patch */
  unsigned free;       /**< MF_DESIGN_FREE_* bits */
  double tol;          /**< rad: stop when every target is this close (default 0.001 deg) */
  double accept;       /**< rad: a target counts as reached within this (default 0.2 deg) */
  int max_iter;        /**< LM iterations per start (default 80) */
  int max_starts;      /**< LM runs over polarity candidates (default 4) */
  int verify_sub;      /**< sub-links per crease of the finer verification MEK (default 8; 0: none) */
  mf_model_options model; /**< MEK options (mf_model_options_default when zeroed) */
  mf_progress_fn progress; /**< called after each LM iteration (done = iterations so far) */
  void *ctx;
  double margin;       /**< sheets, m: clearance of a patch from its face's edges beyond the half
                            width of a crease (the compliant strip stays bare); default 0 */
  double precision;    /**< m: fabrication precision; the designed positions (strips: starts and lengths;
                            sheets: the translations dx, dy) are rounded to multiples of it and the design's
                            figures are those of the rounded design (default 1e-5 = 0.01 mm; <= 0: none) */
} mf_design_options;

void mf_design_options_default(mf_design_options *o);

/** Result of a design. Arrays owned by the result (mf_design_result_destroy). */
typedef struct {
  int n_targets;
  mf_design_target *targets; /**< [n_targets] copy, sorted by field then crease */
  double *initial;     /**< [n_targets] rad: folds of the input design */
  double *achieved;    /**< [n_targets] rad: folds of the designed pattern (rounded to `precision`) */
  double *verify;      /**< [n_targets] rad: folds by the finer MEK (NaN when not run) */
  int reached;         /**< 1 when every target is met within accept (a soft one: within its band + accept)
                            and none contradicts a kept label */
  double max_error;    /**< rad: the largest error of the rounded design over the targets designed for (a
                            soft target's: beyond its band) */
  double verify_max_diff, simulate_max_diff; /**< rad: finer MEK vs design; full-sweep simulate vs design */
  int verify_sub;
  int n_patches;
  int n_vars;          /**< 2 n_patches: at_1, length_1, at_2, ... */
  char (*var_name)[32];/**< "at1", "len1", ... */
  double *x0, *x;      /**< [n_vars] m: input (projected into the feasible set) and designed */
  double *sens;        /**< [n_targets * n_vars] rad/m: d achieved_t / d x_v at the design */
  int *flipped;        /**< [n_patches] 1 when the polarity was flipped */
  int *face;           /**< [n_patches] designed face (mf_face) */
  int *face_changed;   /**< [n_patches] */
  int n_active;
  char (*active)[160]; /**< active constraints, one phrase each */
  int *active_blocks;  /**< [n_active] 1 when the constraint holds a target back */
  char blocking[640];  /**< when not reached: what blocks it */
  int *label_conflict; /**< [n_targets] 1: the target's sense contradicts its crease's kept M/V label; it is
                            not designed for and counts as not reached (without MF_DESIGN_FREE_LABELS) */
  int n_label_conflicts;
  int n_relabelled;
  char (*relabelled)[64]; /**< [n_relabelled] "crease 1: M -> V" for every crease whose label the written
                               pattern changes (with MF_DESIGN_FREE_LABELS) */
  double precision;    /**< m: positions rounded to this (0: not rounded) */
  double max_error_unrounded; /**< rad: the largest error of the continuous optimum before rounding */
  double min_crease, len_min, len_max; /**< m: the bounds used */
  int iterations, evaluations, starts;
  mf_pattern *pattern; /**< the designed pattern (labels updated) */
  /* sheets (a pattern with a <sheet>; docs/sheet.md "Design on sheets"): the variables are, per
   * patch, its translation dx, dy (m) within its face and, with MF_DESIGN_FREE_DIRECTION, the
   * in-plane turn phi (rad) of its magnetization, all relative to the input (x0 = 0); face[i]
   * is the 0-based sheet face; sens in rad/m and rad/rad. NULL / 0 for strips. */
  int sheet;
  int *var_patch;      /**< [n_vars] 0-based patch of each variable */
  int *var_kind;       /**< [n_vars] 0 dx, 1 dy, 2 phi */
  int *position_fixed; /**< [n_patches] the patch keeps its place: 1 its face is not convex, 2 it has no
                            room in its face (less than 1e-4 of the sheet's size either way along x and y) */
  double margin;       /**< m: the clearance beyond the crease half widths */
} mf_design_result;

void mf_design_result_destroy(mf_design_result **r);

/** Design the patches of pattern p (a strip: an open chain, clamp at the start, free end; or a
 *  sheet: see mf_design_result's sheet fields) so that the targets are reached. *out is allocated also when the targets are not reached (closest
 *  design found, reached = 0); on a hard error *out is NULL. */
int mf_design(const mf_pattern *p, const mf_design_target *t, int nt, const mf_design_options *o,
              mf_design_result **out);

/** Fold angles at the targets and their sensitivities to x = (at_1, len_1, ...) (m) by the
 *  implicit-function theorem. fold [nt] (rad); J [nt * 2 np] (rad/m, row-major) may be NULL.
 *  The patches of p are the design; mo may be NULL. */
int mf_design_sensitivity(const mf_pattern *p, const mf_design_target *t, int nt, const mf_model_options *mo,
                          double *fold, double *J);

/** Sheets: folds at the targets [nt] (rad) and their sensitivities J [nt * nvar] (row-major,
 *  may be NULL) at the input design to the sheet design variables, per patch in order
 *  dx, dy (rad/m) and, when with_direction, phi (rad/rad): implicit-function theorem on the
 *  bar-and-hinge equilibrium, nvar = (2 + with_direction) n_patches. mo may be NULL. */
int mf_design_sheet_sensitivity(const mf_pattern *p, const mf_design_target *t, int nt, const mf_model_options *mo,
                                int with_direction, double *fold, double *J);

/** Folds at the targets by a finer MEK: every crease split into n_sub sub-links (joined by
 *  massless non-magnetic hinges), effects from the pattern's <effects> (hinge-stiffening
 *  scaled by n_sub^2 so that a uniformly bent crease has the same energy). fold [nt], rad. */
int mf_design_verify_fine(const mf_pattern *p, const mf_design_target *t, int nt, const mf_model_options *mo,
                          int n_sub, double *fold);

/** A crease given by position on a strip without patches (design --from-assignment). */
typedef struct {
  int index;              /**< 1-based */
  double at, width;       /**< m */
  mf_assignment assignment;
  double target;          /**< rad; NaN = none */
} mf_design_crease;

typedef struct {
  double B;               /**< T: field at which the M/V sequence must appear */
  double patch_thickness; /**< m; <= 0: the strip's thickness */
  int material;           /**< patch material index; < 0: the first magnetic material */
  double margin;          /**< rad: smallest |fold| that counts as folded (default 1 deg) */
  mf_model_options model;
  double precision;       /**< m: patch starts and lengths rounded to it (default 1e-5 = 0.01 mm; <= 0: none) */
} mf_assign_options;

void mf_assign_options_default(mf_assign_options *o);

/** Patches and polarities that realise a mountain/valley sequence: patch i fills the bare
 *  strip between crease i and crease i+1 (the last to the free end), its remanence
 *  perpendicular to the field, one sign per patch chosen over every combination
 *  (n <= 14) so that every labelled crease folds the right way at o->B with the largest
 *  smallest margin. Crease labels (assignment, target) are copied to *out.
 *  fold [n] (may be NULL) receives the folds at o->B; *all_match = 1 when every labelled
 *  crease folds as assigned by at least o->margin. */
int mf_design_from_assignment(const mf_pattern *strip, const mf_design_crease *c, int n, const mf_assign_options *o,
                              mf_pattern **out, double *fold, int *all_match);

#ifdef __cplusplus
}
#endif
#endif
