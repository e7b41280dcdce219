/* The 3D finite-element solver of a strip (docs/fe3d.md, "Solver"): a small interface for tests
 * and for the integration into mf_model (not done here).
 *
 * A model is a strip pattern and its 3D mesh (pattern/mf_mesh3d.h, P2 tetrahedra): per-element
 * materials (region "substrate": the strip's material, "mae:<i>": patch i's; the 2D FE engine's
 * conversion of E, nu or C10, C01, K), the remanence along the patch's (or the monolithic strip's)
 * magnetization (mx, my, 0), the "clamp" face's nodes fixed (or a beam clamp), an end support on
 * the "end" face's nodes (a clamped end: all fixed; a displaced end: the given components
 * prescribed, ramped with the load; fe3d_supports.c), every other node free. The state is the displacement u [3 n_nodes] (m), node-major. Mixed u-p form by default
 * (Taylor-Hood P2/P1, the vertex pressures eliminated exactly at each state, so the total energy
 * is the reduced L(u, p(u))) or the displacement form. Equilibria by Newton on the total energy with a
 * backtracking line search (steps cut back on inverted elements, shifted Newton on an indefinite
 * tangent), the field sweep by the shared driver (engine/continuation.h).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_FE3D_H
#define MF_FE3D_H

#include "mf_private.h"

#include "mf_effects.h"
#include "mf_engine.h"
#include "mf_shape.h"
#include "mf_mesh3d.h"
#include "mf_pattern.h"

typedef struct mf_fe3d mf_fe3d;

/** Options of mf_fe3d_create; mf_fe3d_options_default fills them. */
typedef struct {
  double tol;        /**< scaled residual of convergence (default 1e-9, at least 1e-12): max over free
                          DoFs of |R_i| over (the largest sum over elements of |R_e,i| at a free
                          DoF + 1e-5 G h^2), G the smallest shear modulus, h (volume/elements)^1/3 */
  int max_iter;      /**< Newton iterations per equilibrium (default 40) */
  int follow;        /**< Zeeman energy -(R M).B (1) instead of -(F M).B (0, default) */
  int max_cutbacks;  /**< the smallest field step is 2^-max_cutbacks of the largest field (default 16) */
  int mixed;         /**< 1: Taylor-Hood u-p form (P2 displacement, P1 vertex pressure, perturbed
                          Lagrangian, pressures eliminated at each state); 0: displacement form;
                          -1 (default): mixed when a material's K / G exceeds 30 (nu > 0.484) */
  int arc_length;    /**< 1: pseudo-arc-length continuation from the first field to the last (rows in path
                          order, through limit points; engine/continuation.h); 0 (default): the sweep */
  double arc_step;   /**< first arc step (RMS displacement / thickness with B / span; 0: 0.02) */
  int arc_max_steps; /**< arc steps before the path stops short (0: 2000) */
  int beam_clamp;    /**< 0 (default): the "clamp" face fixed; 1: a beam clamp: u_x = 0 on the face,
                          u_y = 0 on its bottom edge (y = min), u_z = 0 at the node of that edge
                          nearest the face's mid-width (the section free to contract) */
} mf_fe3d_options;

void mf_fe3d_options_default(mf_fe3d_options *o);

/** Counts and timings (s, wall clock) since the model was made. */
typedef struct {
  long dofs, free_dofs, pressure_dofs, nnz_K, nnz_L; /* pressure_dofs: 0 in displacement form */
  int n_elem;
  long newton_iters, factorizations, shifted, line_cuts, trials, cutbacks;
  double t_assemble, t_factor, t_solve;
  /* the tangent's factorizations (CHOLMOD, engine/sparse.h MF_SPARSE_LLT_FIRST): fill, flops and
   * peak memory of the chosen ordering; supernodal LL^T completed / stopped at a pivot <= 0;
   * simplicial LDL^T (the inertia of an indefinite tangent) */
  double lnz, flops, cholmod_peak_bytes;
  int ordering;      /**< CHOLMOD_AMD 2, CHOLMOD_METIS 3, CHOLMOD_NESDIS 4 */
  long n_llt, n_llt_failed, n_ldl;
  double t_analyze;  /**< s: the symbolic analyses (ordering included), once per model */
} mf_fe3d_stats;

/** Counts and timings of the Maxwell-stress method's solves (totals since the model was made). */
typedef struct {
  long staggered_iters;  /**< mechanics solves of the staggered iteration */
  int max_staggered;     /**< most staggered iterations of one equilibrium */
  int equilibria;        /**< equilibria attempted (field steps and retries) */
  int field_solves;
  int field_nodes;       /**< nodes of the field mesh (structure and air) */
  int restarts;          /**< the quasi-Newton's restarts on stagnation */
  int aitken;            /**< 1: Aitken's relaxation, 0: the quasi-Newton (mf_model_options.fe_mss_accel) */
  double self;           /**< the self-field factor */
  double t_field, t_mech;/**< s: mesh motion, magnetostatics and forces; the mechanics */
} mf_fe3d_mss_stats;

/** A 3D model of strip pattern p on mesh (TET10 elements; the mesh is copied, the pattern is
 *  read and not kept). MF_ERR_INPUT for a pattern without a strip or a clamp at its start, a mesh
 *  that is not TET10, lacks a "clamp" or "end" group, has a region other than "substrate" and
 *  "mae:<i>" of the pattern's patches, or an inverted reference element. *out: mf_fe3d_destroy.
 *  o may be NULL (defaults). */
int mf_fe3d_create(const mf_pattern *p, const mf_mesh3d *mesh, const mf_fe3d_options *o, mf_fe3d **out);
/** Free the model and set *fe to NULL; safe on NULL. */
void mf_fe3d_destroy(mf_fe3d **fe);

/** Sweep the fields B[0..n-1] (T, along the pattern's field direction (dx, dy, 0)) from the rest
 *  state. *out (mf_result_destroy): per row the field, the energy (J), tip = the end face's
 *  area-weighted centroid relative to the clamp face's reference centroid (x, y in m; (L, 0) at
 *  rest), tip_angle = the rotation of the end face about z (rad), state = u [3 n_nodes], the
 *  Newton iterations and the number of negative pivots of the last unshifted tangent (n_negative,
 *  -1 when unknown; mixed form: less the n_p pivots of the pressure block); with an end support
 *  (has_force) the reaction force BY the strip ON the support (N) and the prescribed displacement
 *  (m). On MF_ERR_SOLVER *out holds the converged rows. */
int mf_fe3d_solve(mf_fe3d *fe, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out);

/** Total energy E (J) and gradient g [3 n_nodes] (N; fixed DoFs included, may be NULL) at field B
 *  (T) and displacement u [3 n_nodes] (mixed form: the reduced energy L(u, p(u)), the pressures
 *  eliminated). FE3D_INVERTED (16) when an element inverts. */
int mf_fe3d_energy(mf_fe3d *fe, double B, const double *u, double *E, double *g);

/** The model's parameters (mf_model_get_param's "E", "M", "g" and the effects', resolved by the
 *  facade); as the 2D FE engine: E scales the substrate's moduli, M every remanence by a common
 *  factor. */
int mf_fe3d_get_param(const mf_fe3d *fe, const mf_param_ref *p, double *value);
int mf_fe3d_set_param(mf_fe3d *fe, const mf_param_ref *p, double value);

/** The shape view of row `row` (pictures): the substrate's mid-line at z = 0, the patches'
 *  corners and arrows in the section z = 0, in the 2D engines' frame (relative to the start's
 *  mid-thickness). p: the model's pattern. *out: mf_shape_free. */
int mf_fe3d_shape(const mf_fe3d *fe, const mf_pattern *p, const mf_result *r, int row, mf_shape *out);
/** Fields of row `row` for VTU (mf_fe3d_fields in mf_engine.h). */
int mf_fe3d_get_fields(const mf_fe3d *fe, const mf_result *r, int row, mf_fe3d_fields *out);
/** Number of creases with a fold observable (the pattern's creases when it has patches, else 0). */
int mf_fe3d_n_creases(const mf_fe3d *fe);

/** Number of state doubles (3 n_nodes). */
int mf_fe3d_n_state(const mf_fe3d *fe);
void mf_fe3d_get_stats(const mf_fe3d *fe, mf_fe3d_stats *s);

#endif
