/* The finite-element engine (docs/fe.md): module-private interface.
 *
 * 2D finite-deformation hyperelasticity on P2 triangles, plane strain (default) or plane
 * stress; mixed P2/P1 Taylor-Hood displacement-pressure form (perturbed Lagrangian
 *   Pi(u, p) = w_z int [ W_dev(F) + p theta(F) - p^2 / (2 K) - (F M~) . B_a - rho g . u ] dA,
 * theta = J - 1, or tr eps for the linear material) or plain P2 displacements
 * (W_dev + K/2 theta^2). w_z: the strip's out-of-plane width, so that energies are J and
 * forces N as in the MEK. The Zeeman energy density -(F M~) . B_a is linear in F: it adds
 * a first Piola stress -B_a (x) M~ and nothing to the tangent; the rotation-based variant
 * -(R M~) . B_a (R the polar rotation of F) adds a symmetric tangent of its own.
 *
 * The tangent is symmetric (the Hessian of Pi); Dirichlet DoFs are eliminated by rows
 * and columns; the system is quasi-definite at stable states ([A B^T; B -C], A > 0, C > 0)
 * and is factorized by CHOLMOD's simplicial LDL^T without pivoting, symbolic analysis once
 * per mesh. The inertia of D gives the number of unstable modes.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_FE_H
#define MF_FE_H

#include "mf_private.h"

#include "mf_engine.h"
#include "mf_mesh.h"

typedef struct mf_fe mf_fe;

/* ---- materials at a point ---- */

enum { FE_MAT_NH = 0, FE_MAT_MR = 1, FE_MAT_LIN = 2 };
enum { FE_VOL_MIXED = 0, FE_VOL_DISP = 1 };

typedef struct {
  int model;        /**< FE_MAT_* */
  double C10, C01;  /**< Pa: W_dev = C10 (I1~ - 3) + C01 (I2~ - 3); neo-Hookean C10 = G/2, C01 = 0 */
  double G;         /**< Pa: small-strain shear modulus (linear: mu) */
  double K;         /**< Pa: bulk modulus */
  double rho;       /**< kg/m^3 */
  double M[2];      /**< A/m: referential remanence vector (0 when not magnetic) */
} fe_material;

/** Energy density and derivatives at a point: f = (F11, F12, F21, F22), plane strain
 *  (F33 = 1) or plane stress (*t33 solved here for S33 = 0, starting from its value).
 *  vol: FE_VOL_MIXED adds p theta - p^2/(2K) and returns theta, dtheta/df; FE_VOL_DISP adds
 *  K/2 theta^2. Returns W, S = dW/df [4], D = d2W/df2 [16] (may be NULL), S33 = dW/dF33 (may be NULL). 0, or -1 when
 *  J <= 0 (inverted) or the plane-stress condition has no solution. Magnetic terms are not
 *  included (fe_magnetic). */
int fe_material_eval(const fe_material *m, const double f[4], double p, int vol, int plane_stress, double *t33,
                     double *W, double S[4], double D[16], double *theta, double dtheta[4], double *S33);

/** Zeeman energy density of remanence M~ [2] (A/m) in field B [2] (T): follow = 0: -(F M~).B,
 *  1: -(R M~).B. Adds to W, S [4], D [16] (any may be NULL). Returns -1 when F has no polar
 *  rotation (F11 + F22 = F21 - F12 = 0). */
int fe_magnetic(const double f[4], const double M[2], const double B[2], int follow, double *W, double S[4],
                double D[16]);

/* ---- the FE model ---- */

/** Build an FE model of a validated strip pattern. mesh: NULL to mesh the pattern with
 *  mf_mesh_build (no air; opt->fe_dof_density), else a mesh to copy (regions "substrate",
 *  "mae:<i>"; groups "clamp", "end"). *out: mf_fe_destroy. */
int mf_fe_create(const mf_pattern *p, const mf_model_options *opt, const mf_mesh *mesh, mf_fe **out);
void mf_fe_destroy(mf_fe **fe);

int mf_fe_solve(mf_fe *fe, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out);
int mf_fe_shape(const mf_fe *fe, const mf_result *r, int row, mf_shape *out);
int mf_fe_n_creases(const mf_fe *fe);
int mf_fe_has_force(const mf_fe *fe);
int mf_fe_n_state(const mf_fe *fe);
int mf_fe_get_fields(const mf_fe *fe, const mf_result *r, int row, mf_fe_fields *out);

/** Total potential Pi (J) and its gradient g [n_state] at field B (T, along the pattern's
 *  direction) and full state x [n_state] (u of every node, then p of every corner node);
 *  tangent K (dense, n_free x n_free row-major, the free DoFs in their order; NULL to skip;
 *  for tests on small meshes). Returns -1 on an inverted element. */
int mf_fe_energy(mf_fe *fe, double B, const double *x, double *E, double *g, double *K);
/** Stability at state x [n_state] and field B (T): *n_neg the number of unstable modes (negative
 *  LDL^T pivots of the free-free tangent less the n_p of the pressure block); want_eig: also
 *  *min_eig, the smallest eigenvalue of the tangent condensed onto the segments' rotations (a
 *  bare strip: the end face's), divided by the stiffest crease's E I / L, as the MEK reports it
 *  (fe_stability.c; NaN when it cannot be told); mode [n_state] (may be NULL): its mode, with
 *  unit rotation vector. Leaves the factorization of this tangent in the model. */
int mf_fe_stability(mf_fe *fe, double B, const double *x, int want_eig, int *n_neg, double *min_eig, double *mode);
/** Whether solves compute the smallest eigenvalue of every row (the model options' min_eig). */
void mf_fe_set_min_eig(mf_fe *fe, int on);
/** Free DoFs: their number, and the state index of each (idx [n_free], may be NULL). */
int mf_fe_free_dofs(const mf_fe *fe, int *idx);
/** Mesh of the model (owned by it). */
const mf_mesh *mf_fe_mesh(const mf_fe *fe);
/** Structure elements of the model, to hand the same problem to another code (bench/fenics):
 *  *n_elem; conn [6 n_elem] mesh node indices (VTK order), mat [n_elem] material (0 substrate,
 *  i patch i), seg [n_elem] segment of the fold observables (-1: none). Owned by the model. */
void mf_fe_elements(const mf_fe *fe, int *n_elem, const int **conn, const int **mat, const int **seg);
/** Material i (0 substrate, i patch i) as used by the model (moduli scaled by the parameters).
 *  MF_ERR_USAGE for an i out of range. */
int mf_fe_material_get(const mf_fe *fe, int i, fe_material *out);

/* ---- hooks for verification tests (manufactured solutions) ---- */

/** Body force per reference volume f(X) (N/m^3), scaled by the load factor; NULL to remove. */
typedef void (*mf_fe_body_fn)(void *ctx, const double X[2], double f[2]);
void mf_fe_set_body_force(mf_fe *fe, mf_fe_body_fn fn, void *ctx);
/** Replace the Dirichlet conditions: fixed [n_state] (1 = prescribed), values [n_state] (m);
 *  rebuilds the DoF maps and the symbolic factorization. */
int mf_fe_set_dirichlet(mf_fe *fe, const int *fixed, const double *values);
/** L2 norm of u_h - u_exact over the structure (m^2 ... i.e. sqrt(int |e|^2 dA), m^2), and of u_exact. */
typedef void (*mf_fe_exact_fn)(void *ctx, const double X[2], double u[2]);
void mf_fe_l2_error(const mf_fe *fe, const double *x, mf_fe_exact_fn fn, void *ctx, double *err, double *norm);

/** Timings and counts of the last solve (for benchmarks). */
typedef struct {
  long dofs, free_dofs, nnz_K, nnz_L;
  int newton_iters, factorizations, load_steps, cutbacks;
  double t_assemble, t_factor, t_solve, t_analyze; /**< s, totals */
} mf_fe_stats;
void mf_fe_get_stats(const mf_fe *fe, mf_fe_stats *s);
/** The FE engine of a model (NULL for an MEK model). */
mf_fe *mf_model_fe(const mf_model *m);

/* ---- the Maxwell surface stress method (--method mss; docs/mss.md) ---- */

/** Counts and timings of an MSS model's solves (the public mf_field_stats). */
typedef mf_field_stats mf_fe_mss_info;
int mf_fe_mss_stats(const mf_fe *fe, mf_fe_mss_info *s);

struct mf_ms;
/** The field of a solved row: the magnetostatic solver holding it (B anywhere through
 *  mf_ms_field, interface tractions through mf_ms_interface_tractions), node positions of
 *  the moved mesh xy [2 n_nodes] (m), the Maxwell nodal forces force [2 n_nodes] (N, on the
 *  structure), the magnetization m [2 n_elem nq] (A/m), structure [n_elem] (FE element or
 *  -1 for air) and the connectivity of every element. Everything is owned by the model and
 *  valid until its next solve or view. */
typedef struct {
  const struct mf_ms *ms;
  int n_nodes, n_elem;
  const double *xy, *force, *m;
  const int *structure;
  const int *elem_node, *elem_start;
  double B, field_dir[2], width, self;
} mf_fe_mss_view;
int mf_fe_mss_state(mf_fe *fe, const mf_result *r, int row, mf_fe_mss_view *out);

/** A structured P2 mesh of the rectangle [0, L] x [-h/2, h/2] (nx by ny cells, each cut in
 *  two triangles along alternating diagonals), region "substrate", groups "clamp" (x = 0)
 *  and "end" (x = L). For tests and benchmarks. */
int mf_fe_rect_mesh(double L, double h, int nx, int ny, mf_mesh **out);

#endif
