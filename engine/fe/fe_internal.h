/* FE engine internals shared by the engine/fe sources.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_FE_INTERNAL_H
#define MF_FE_INTERNAL_H

#include "mf_private.h"

#include "mf_engine_impl.h"
#include "mf_fe.h"
#include "sparse.h"

#define FE_NQ 6      /* quadrature points per triangle (degree 4) */
#define FE_NU 12     /* displacement DoFs per element */
#define FE_ND 15     /* + 3 pressure DoFs */

enum { FE_FREE = 0, FE_CLAMP = 1, FE_PRESCRIBED = 2 };

struct mf_fe {
  mf_model_options opt;
  mf_pattern *pattern;
  mf_mesh *mesh;
  int n_nodes, n_elem;
  const double *X;          /* [2 n_nodes] reference positions (the mesh's) */
  int *en;                  /* [6 n_elem] nodes (gmsh/VTK order) */
  int *emat;                /* [n_elem] material: 0 substrate, 1 + i patch i */
  int n_mat;
  fe_material *mat0, *mat;  /* as written / with the current parameters */
  double *gw;               /* [n_elem FE_NQ] w detJ (m^2) */
  double *dN;               /* [n_elem FE_NQ 12] dN_i/dX_b */
  double *t33;              /* [n_elem FE_NQ] plane-stress thickness stretch (NULL in plane strain) */
  int mixed, plane_stress, follow;
  int n_p;                  /* pressure DoFs (corner nodes), 0 in displacement form */
  int *pidx;                /* [n_nodes] pressure index or -1 */
  int n_state;              /* 2 n_nodes + n_p */
  int *fix;                 /* [n_state] FE_FREE / FE_CLAMP / FE_PRESCRIBED */
  double *presc;            /* [n_state] full prescribed value (m) of FE_PRESCRIBED DoFs */
  int n_free;
  int *fmap;                /* [n_state] free index or -1 */
  int *fdof;                /* [n_free] state index */
  double width;             /* m: out-of-plane depth */
  double field_dir[2];
  double gravity[2];        /* m/s^2 as written */
  double g0, g;             /* gravity magnitude as written / current */
  double E0, E;             /* substrate modulus as written / current */
  double Mscale;            /* remanence scale (1 = as written) */
  double M0;                /* remanence of the first magnetic material */
  double load;              /* load factor of gravity and prescribed displacement */
  double G_ref, h_ref, A_struct; /* scales: smallest shear modulus, mean element size, area */
  mf_sparse *K;             /* the free-free tangent (elements: fe_element_dofs' free indices) and its LDL^T */
  /* observables */
  int n_creases, n_seg;
  int *eseg;                /* [n_elem] segment (patch) or -1 */
  int *crease_a, *crease_b; /* [n_creases] segments before/after (-1: a support) */
  int n_end;                /* nodes of the end face */
  int *end_nodes;
  int tip_e[3];             /* nodes of the end edge holding y = 0 (ends, midpoint) */
  double tip_s;             /* its local coordinate of y = 0, in [-1, 1] */
  int end_bot, end_top;     /* lowest and highest node of the end face */
  int has_tip;
  int has_force, force_comp;
  double k_ref;             /* N m/rad at E0: the stiffest crease's E I / L (a bare strip: its own), the
                               scale of the reported smallest eigenvalue (fe_stability.c) */
  mf_fe_body_fn body;       /* test hook: body force */
  void *body_ctx;
  /* workspace */
  double *R, *Rabs, *dx, *xt, *rt, *Rt;
  mf_fe_stats st;
  /* effect catalog (fe_effects.c) */
  int *ecrease;             /* [n_elem] crease (0-based) of a bare substrate element, or -1 */
  double *crease_factor;    /* [n_cfac] modulus factors of the creases */
  int n_cfac;
  double *mat_mfac;         /* [n_mat] remanence factors (patch-magnetization) */
  int fx_gravity;           /* the gravity effect: g and g_angle replace the pattern's vector */
  double g_angle;           /* rad */
  /* Maxwell surface stress method (fe_mss.c) */
  struct fe_mss *mss;       /* NULL with the energy method */
  const double *f_ext;      /* [2 n_nodes] external nodal forces (N), frozen per staggered iteration, or NULL */
  int *elem_full;           /* [n_elem] element of the mesh (with air) */
};

#define FE_TOL_MIN 1e-9    /* scaled residual: |R_i| against the sum of |contributions| to R_i */

/** Newton's residual test: the largest |R| over the free displacement DoFs divided by their largest
 *  Rabs plus a floor, the same for the pressure DoFs, the larger of the two; R and Rabs [n_state]
 *  (fe_assemble's gradient and sum of |contributions|). Converged at max(opt.tol, FE_TOL_MIN). */
double fe_scaled_residual(const mf_fe *fe, const double *R, const double *Rabs);
/** The observables of row `row` of r at state x [n_state] and field B (T), as the field sweep
 *  records them: B, fold angles (the segments' rotations unwrapped against theta [n_seg], the
 *  previous row's, and stored there), tip, tip angle, reaction force, disp, multiplier, energy,
 *  state; fe->R holds the gradient at x afterwards. -1 on an inverted element. */
int fe_row_observables(mf_fe *fe, mf_result *r, int row, double B, const double *x, double *theta);
/** Pseudo-arc-length continuation of the sweep's first field to its last (opt.arc_length, the
 *  energy method; fe_arc.c): as mf_fe_solve, the rows in path order. */
int fe_arc_solve(mf_fe *fe, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out);

/** Newton on the mechanics alone (the Zeeman term, external forces f_ext) at field B from x
 *  (in place); why: the reason on failure. 0, MF_NOT_CONVERGED, MF_ERR_MEMORY. */
int fe_newton_mech(mf_fe *fe, double B, double *x, int *iters, double *res, int *neg_out, char *why, size_t nwhy);
/** MSS: set up (magnetostatics on the mesh with air, mesh motion); free. */
/* effect catalog (fe_effects.c) */
int fe_effects_create(mf_fe *fe);
void fe_effects_destroy(mf_fe *fe);
/** get or set an effect parameter (resolved and checked by the facade), in the catalog's units */
int fe_effects_param(mf_fe *fe, const mf_effect_ref *r, double *get, const double *set);
/** material of element e with the effect factors applied (tmp: storage when they differ from 1) */
const fe_material *fe_element_material(const mf_fe *fe, int e, fe_material *tmp);
/** body-force acceleration (m/s^2) at the current load factor */
void fe_gravity_vector(const mf_fe *fe, double gv[2]);

int fe_mss_create(mf_fe *fe);
void fe_mss_destroy(mf_fe *fe);
/** MSS: the staggered equilibrium at field B from x (same contract as fe_newton_mech). */
int fe_mss_newton(mf_fe *fe, double B, double *x, int *iters, double *res, int *neg_out, char *why, size_t nwhy);
/** MSS: a row of the sweep was recorded (staggered iterations are attributed to it). */
void fe_mss_row(mf_fe *fe, int row);
/** Start of a sweep: the air mesh motion back to the reference mesh, statistics zeroed (a
 *  model solved again, as by a fit, starts where a fresh one does). */
void fe_mss_begin(mf_fe *fe);
/** The public field view and statistics of an MSS model (mf_model_field_view, _field_stats). */
int fe_mss_field_view(void *impl, const mf_result *r, int row, mf_field_view *out);
int fe_mss_field_stats(const void *impl, mf_field_stats *out);
/** Get or set the self-field factor s (MF_ERR_INPUT without the Maxwell-stress method). */
int fe_mss_param(mf_fe *fe, double *get, const double *set);

/** Element kernel: energy, gradient Re [FE_ND] and tangent Ke [FE_ND^2] (any may be NULL;
 *  Rabs: sum of |contributions| per DoF, for scales). Returns -1 on an inverted element. */
int fe_element(mf_fe *fe, int e, const double Bv[2], const double *x, double *Ee, double *Re, double *Rabs,
               double *Ke);
/** Global DoFs (state indices) of element e: [FE_ND], -1 for absent pressure DoFs. */
void fe_element_dofs(const mf_fe *fe, int e, int *dofs);
/** Assemble Pi, the full gradient R [n_state], Rabs and (want_K) the free-free tangent in K.
 *  Returns -1 on an inverted element. */
int fe_assemble(mf_fe *fe, double B, const double *x, double *E, double *R, double *Rabs, int want_K);
/** Build K on the current free map: its pattern, scatter map and symbolic factorization
 *  (a K already there is replaced). */
int fe_sparse_setup(mf_fe *fe);
/** Factorize K (numeric LDL^T); *neg receives the number of negative pivots. 0; MF_ERR_MEMORY;
 *  MF_SINGULAR when a pivot is zero or not finite (sparse.h). */
int fe_factor(mf_fe *fe, int *neg);
/** Solve K y = b in place (b [n_free]) with the last factorization. 0 or MF_ERR_MEMORY. */
int fe_backsolve(mf_fe *fe, double *b);
void fe_sparse_free(mf_fe *fe);

/** Gradient g [n_state] (rad/m; zero on pressure DoFs) of the mean rotation of segment s
 *  (fe_segment_rotation) at state x; s = -1: of the end face's rotation (fe_tip). */
void fe_rotation_grad(const mf_fe *fe, int s, const double *x, double *g);

/** P2 shape functions at (xi, eta) of the reference triangle: N [6], dN [6][2]. */
void fe_p2_shape(double xi, double eta, double N[6], double dN[12]);
extern const double fe_qp[FE_NQ][3]; /* xi, eta, weight (reference area 1/2 included) */

/** Mean rotation of segment s (rad, in (-pi, pi]) at state x. */
double fe_segment_rotation(const mf_fe *fe, int s, const double *x);
/** Tip position (m, relative to the start's mid-thickness point) and end-face rotation. */
void fe_tip(const mf_fe *fe, const double *x, double tip[2], double *angle);

#endif
