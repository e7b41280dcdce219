/* 3D finite elements: the element kernel (10-node tetrahedron, quadrature, materials, Zeeman
 * energy, gravity) and the strip solver's model (mf_fe3d.h). Private to the library and its
 * white-box tests; the mesh is pattern/mf_mesh3d.h; mf_model and the CLI do not reach the solver
 * yet (docs/fe3d.md).
 *
 * Conventions: a 3x3 tensor T is stored row-major, T[3 i + j] = T_ij; the first Piola stress
 * P_ij = dW/dF_ij; the tangent A[(3 i + j) 9 + 3 k + l] = d2W/dF_ij dF_kl. Element vectors are
 * node-major, R[3 a + i] (node a, component i); the tangent K[(3 a + i) 30 + 3 b + k].
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_FE3D_INTERNAL_H
#define MF_FE3D_INTERNAL_H

#include "mf_private.h"

#include "mf_core.h"

#define FE3D_NN 10               /* nodes of the quadratic tetrahedron */
#define FE3D_NU 30               /* displacement DoFs per element */
#define FE3D_NQ 14               /* points of the element's rule (symmetric, degree 5) */
#define FE3D_QU 4                /* the collapsed degree-4 rule (fe3d_tet_rule(4, 3, 3), 36 points): */
#define FE3D_QV 3                /*   Gauss-Legendre points along the collapsed x, y, z directions; */
#define FE3D_QW 3                /*   kept as an independent, generated check of the rule above */
#define FE3D_NQ_COLLAPSED (FE3D_QU * FE3D_QV * FE3D_QW)
#define FE3D_NPV 4               /* pressure DoFs per element of the mixed form (P1, the vertices) */
#define FE3D_NM (FE3D_NU + FE3D_NPV) /* DoFs of the mixed element: [u (30), p (4)] */
#define FE3D_GL_MAX 16           /* largest Gauss-Legendre rule fe3d_gauss_legendre makes */

/** Status (positive, like mf_status) of a material or element evaluation: J = det F <= 0 or not
 *  finite at a point (an inverted element: the caller cuts its step back). */
enum { FE3D_INVERTED = 16 };

enum { FE3D_MAT_NH = 0, FE3D_MAT_MR = 1, FE3D_MAT_LIN = 2 }; /* the 2D engine's FE_MAT_* values */
enum { FE3D_VOL_MIXED = 0, FE3D_VOL_DISP = 1 };              /* the 2D engine's FE_VOL_* values */

typedef struct {
  int model;        /* FE3D_MAT_* */
  double C10, C01;  /* Pa: W_iso = C10 (J^-2/3 I1 - 3) + C01 (J^-4/3 I2 - 3); neo-Hookean: C01 = 0 */
  double G;         /* Pa: shear modulus of the linear law (mu) */
  double K;         /* Pa: bulk modulus */
  double rho;       /* kg/m^3: reference density */
  double M[3];      /* A/m: remanent magnetization in the reference configuration */
} fe3d_material;

/** gmsh's MSH order of the 10-node tetrahedron (element type 11): vertices 0-3, then the edge
 *  nodes 4 (0-1), 5 (1-2), 6 (2-0), 7 (3-0), 8 (3-2), 9 (3-1). */
extern const int fe3d_edge[6][2];
/** VTK_QUADRATIC_TETRA (24) orders its edges (0-1), (1-2), (2-0), (0-3), (1-3), (2-3): VTK node
 *  i is gmsh node fe3d_vtk_from_gmsh[i] (nodes 8 and 9 swap). */
extern const int fe3d_vtk_from_gmsh[FE3D_NN];
/** Reference coordinates (xi, eta, zeta) of the 10 nodes, unit tetrahedron (0,0,0) (1,0,0)
 *  (0,1,0) (0,0,1). */
extern const double fe3d_ref_nodes[FE3D_NN][3];

/** P2 shape functions at xi [3] of the reference tetrahedron: N [10], dN [10][3] = dN_a/dxi_b. */
void fe3d_p2_shape(const double xi[3], double N[FE3D_NN], double dN[FE3D_NN][3]);

/** Gauss-Legendre nodes x [n] and weights w [n] on [0, 1] (Newton on the Legendre recurrence),
 *  1 <= n <= FE3D_GL_MAX; exact for polynomials of degree 2 n - 1. */
void fe3d_gauss_legendre(int n, double *x, double *w);
/** Collapsed (Duffy / Stroud conical) product rule on the unit tetrahedron with nu x nv x nw
 *  Gauss-Legendre points: x = u, y = (1 - u) v, z = (1 - u)(1 - v) w, weight w_u w_v w_w
 *  (1 - u)^2 (1 - v), all positive, summing to 1/6. q [nu nv nw][4] = (xi, eta, zeta, weight).
 *  Exact for total degree d when 2 nu - 1 >= d + 2, 2 nv - 1 >= d + 1, 2 nw - 1 >= d. */
void fe3d_tet_rule(int nu, int nv, int nw, double (*q)[4]);
/** The element's rule: the symmetric 14-point rule of degree 5 (Witherden & Vincent 2015; orbits
 *  S31, S31, S22 of the barycentric coordinates; fe3d_shape.c), positive weights summing to 1/6,
 *  every point inside. q [FE3D_NQ][4] = (xi, eta, zeta, weight). */
void fe3d_quadrature(double q[FE3D_NQ][4]);

/** Energy density (J/m^3, per reference volume) of material m at F [9], first Piola stress
 *  P [9] and tangent A [81] (A may be NULL). vol = FE3D_VOL_DISP: K/2 theta^2; FE3D_VOL_MIXED:
 *  p theta - p^2/(2K) with pressure p (Pa), and theta, dtheta [9] = dtheta/dF returned (may be
 *  NULL). theta = J - 1 (hyperelastic), tr(sym F - I) (linear). Magnetic terms: fe3d_magnetic.
 *  0 or FE3D_INVERTED (hyperelastic: J <= 0). */
int fe3d_material_eval(const fe3d_material *m, const double F[9], double p, int vol, double *W, double P[9],
                       double A[81], double *theta, double dtheta[9]);

/** Zeeman energy density of remanence M [3] (A/m, reference) in the applied field B [3] (T),
 *  ADDED to W, P [9], A [81] (any may be NULL): follow = 0: -(F M).B (A unchanged: linear in F);
 *  follow = 1: -(R M).B, F = R U the polar decomposition (exact tangent). 0, or FE3D_INVERTED
 *  when follow = 1 and det F <= 0 (no rotation). */
int fe3d_magnetic(const double F[9], const double M[3], const double B[3], int follow, double *W, double P[9],
                  double A[81]);

/** Polar decomposition F = R U of F [9] with det F > 0: R [9] a rotation, U [9] symmetric
 *  positive definite, also its eigenvalues s [3] and eigenvectors Q [9] (columns), U = Q diag(s)
 *  Q^T (any output but R may be NULL). 0 or FE3D_INVERTED. */
int fe3d_polar(const double F[9], double R[9], double U[9], double s[3], double Q[9]);

/** One P2 tetrahedron in displacement form: reference nodes X [10][3] (m), current positions
 *  x [10][3] (m), material m (m->M the remanence), applied field B [3] (T; follow as in
 *  fe3d_magnetic), gravity g [3] (m/s^2; energy -rho g.x per reference volume). Returns the
 *  energy E (J), residual R [30] = dE/dx (N) and tangent K [900] (N/m); any may be NULL.
 *  0; FE3D_INVERTED (current J <= 0 at a point); MF_ERR_INPUT when the reference element has
 *  det dX/dxi <= 0 at a point. */
int fe3d_element(const fe3d_material *m, const double X[FE3D_NN][3], const double x[FE3D_NN][3], const double B[3],
                 int follow, const double g[3], double *E, double R[FE3D_NU], double K[FE3D_NU * FE3D_NU]);

/* ---- the shared per-point work of an element (fe3d_element.c) ---- */

/** dN/dX [nn][3] and det(dX/dxi) at a point from the reference positions X [nn][3] and the
 *  reference derivatives dNr [nn][3]; -1 (dNX not set) when det <= 0. */
int fe3d_reference_gradients(int nn, const double (*X)[3], const double (*dNr)[3], double (*dNX)[3], double *det);
/** One quadrature point of an nn-node element: shape values N [nn], gradients dNX [nn][3],
 *  current positions x [nn][3], weight w = w_q det (m^3). ADDS the point's energy to *E, its
 *  residual to R [3 nn] and tangent's upper blocks to K [(3 nn)^2] (any may be NULL; fe3d_mirror_tangent completes K), with the law, Zeeman
 *  term and gravity of fe3d_element. 0 or FE3D_INVERTED. */
int fe3d_point(const fe3d_material *m, int nn, const double *N, const double (*dNX)[3], const double (*x)[3], double w,
               const double B[3], int follow, const double g[3], double *E, double *R, double *K);
/** fe3d_point adds the tangent's blocks (a, b) with b >= a only: this copies them to (b, a) once
 *  the element's points are summed. K [(3 nn)^2]. */
void fe3d_mirror_tangent(int nn, double *K);

/* ---- the 18-node wedge (fe3d_wedge.c) ---- */

#define FE3D_WN 18               /* nodes of the biquadratic-quadratic wedge */
#define FE3D_WU 54               /* displacement DoFs per wedge */
#define FE3D_WQT 6               /* points of the triangle rule (Dunavant, degree 4) */
#define FE3D_WQL 3               /* Gauss-Legendre points through the thickness (degree 5) */
#define FE3D_WQ (FE3D_WQT * FE3D_WQL) /* 18 points */

/** Node order of the wedge: VTK_BIQUADRATIC_QUADRATIC_WEDGE (32) as VTK builds it: the bottom
 *  triangle 0 1 2 (counter-clockwise seen from the top, zeta = 0), the top 3 4 5 (zeta = 1), the
 *  edge nodes 6 (0-1) 7 (1-2) 8 (2-0) 9 (3-4) 10 (4-5) 11 (5-3) 12 (0-3) 13 (1-4) 14 (2-5), the
 *  quadrilateral faces' centres 15 (0 1 4 3) 16 (1 2 5 4) 17 (2 0 3 5). Node a is the product of
 *  the P2 triangle's function fe3d_wedge_tri[a] (0-2 vertices, 3-5 edges 0-1, 1-2, 2-0) and the
 *  quadratic line's fe3d_wedge_line[a] (0: zeta = 0, 1: zeta = 1/2, 2: zeta = 1). */
extern const int fe3d_wedge_tri[FE3D_WN];
extern const int fe3d_wedge_line[FE3D_WN];
/** Reference coordinates (xi, eta, zeta) of the 18 nodes: the triangle (0,0) (1,0) (0,1) times
 *  0 <= zeta <= 1. */
extern const double fe3d_wedge_ref_nodes[FE3D_WN][3];
/** Shape functions at xi [3] of the reference wedge: N [18], dN [18][3] = dN_a/dxi_b. */
void fe3d_wedge_shape(const double xi[3], double N[FE3D_WN], double dN[FE3D_WN][3]);
/** The wedge's rule: Dunavant's 6-point degree-4 triangle rule times 3-point Gauss-Legendre in
 *  zeta (degree 5), positive weights summing to 1/2. q [18][4] = (xi, eta, zeta, weight). */
void fe3d_wedge_quadrature(double q[FE3D_WQ][4]);
/** One 18-node wedge in displacement form, as fe3d_element: X, x [18][3] (m), E (J), R [54] (N),
 *  K [54 x 54] (N/m), any output may be NULL. 0; FE3D_INVERTED; MF_ERR_INPUT when the reference
 *  element has det dX/dxi <= 0 at a point. */
int fe3d_wedge_element(const fe3d_material *m, const double X[FE3D_WN][3], const double x[FE3D_WN][3],
                       const double B[3], int follow, const double g[3], double *E, double R[FE3D_WU],
                       double K[FE3D_WU * FE3D_WU]);

/** K += B^T A B w, K_(a i)(b k) += A_ijkl dN_a,j dN_b,l w, every block, into the leading 30 x 30
 *  block of K (row-major, leading dimension ld). */
void fe3d_add_tangent(const double A[81], const double dNX[FE3D_NN][3], double w, double *K, int ld);
/** The mixed (Taylor-Hood P2/P1) tetrahedron, perturbed Lagrangian: with the vertex pressures
 *  p [4] (Pa) interpolated linearly, L = sum_q [W_iso(F) + p theta - p^2/(2K) + W_zeeman - rho g.x]
 *  w_q det. Returns L (J), R [34] = (dL/dx [30] (N), dL/dp [4] = int N_c (theta - p/K) dV (m^3))
 *  and the full symmetric Hessian K [34 x 34] (row-major; the pressure block is -int N_c N_d / K,
 *  negative definite); any may be NULL. Arguments and statuses as fe3d_element. */
int fe3d_element_mixed(const fe3d_material *m, const double X[FE3D_NN][3], const double x[FE3D_NN][3],
                       const double p[FE3D_NPV], const double B[3], int follow, const double g[3], double *E,
                       double R[FE3D_NM], double K[FE3D_NM * FE3D_NM]);

/* ---- the solver (fe3d_model.c: the model and its assembly; fe3d_solve.c: Newton and the sweep) ---- */

#include "mf_fe3d.h"
#include "../sparse.h"

typedef struct fe3d_mss fe3d_mss;

struct mf_fe3d {
  mf_fe3d_options opt;
  mf_mesh3d *mesh;             /* the model's copy */
  int nn, nu;                  /* nodes, displacement DoFs per element: 10, 30 (TET10) or 18, 54 (WEDGE18) */
  int n_nodes, n_elem, n_state, n_free;
  int n_sys;                   /* order of the tangent: n_free (+ n_p in the mixed form) */
  const double *X;             /* [3 n_nodes] reference positions (the mesh's) */
  int *en;                     /* [nn n_elem] element nodes (gmsh's order; wedges VTK's) */
  int *emat;                   /* [n_elem] material: 0 substrate, i patch i */
  int n_mat;
  fe3d_material *mat;          /* [n_mat] */
  double field_dir[3];         /* unit, (dx, dy, 0) */
  double gravity[3];           /* m/s^2 */
  double load;                 /* the gravity's load factor (the sweep's ramp) */
  double G_ref, h_ref;         /* Pa, m: smallest shear modulus, (volume / elements)^(1/3) */
  int *fmap;                   /* [n_state] free index or -1 (fixed) */
  int *fdof;                   /* [n_free] state index of each free DoF */
  int *edof;                   /* [nu n_elem] free index of each element DoF (-1: fixed) */
  mf_sparse *K;                /* the free-free tangent (mixed: [K_uu B^T; B -M_K], n_sys) */
  /* the mixed form (fe3d_mixed.c): vertex pressures, eliminated exactly at each state */
  int n_p;                     /* pressure DoFs (the elements' vertices), 0 in displacement form */
  int *pidx;                   /* [n_nodes] pressure index or -1 */
  int *medof;                  /* [34 n_elem] system index of each mixed element DoF (-1: fixed) */
  mf_sparse *Mk;               /* int N_c N_d / K over the mesh (n_p), factored once */
  double *p;                   /* [n_p] Pa: the pressures of the last assembled state */
  double *R, *Rabs, *Rt, *Rabst, *ut, *du;  /* workspace: [n_state] x 5, [n_sys] */
  double shift;                /* N/m: the last shift that made the tangent positive definite */
  double E, Et;                /* J: the energy at the iterate, at the trial */
  /* observables: the end face's and the clamp face's area weights per node */
  int n_end;
  int *end_node;               /* [n_end] */
  double *end_w;               /* [n_end] weights summing to 1 (the face's area-weighted mean) */
  int *end_side;               /* [n_end] 1 above the face's reference centroid in y, -1 below, 0 on */
  double clamp_c[3];           /* reference centroid of the clamp face (m) */
  double end_ref_angle;        /* reference angle of the end face's top-minus-bottom vector */
  /* parameters (mf_model's "E", "M", "g") and the effect catalog (fe3d_effects.c) */
  fe3d_material *mat0;         /* [n_mat] the materials as read (mat = mat0 scaled by E / E0) */
  double E0, E_young;          /* Pa: the substrate's Young's modulus, as read and now */
  double M0, Mscale;           /* A/m: the first magnetic material's remanence; common factor */
  double g0, g, g_angle;       /* m/s^2 as read, now; the gravity effect's direction (rad) */
  int fx_gravity;              /* 1: the gravity effect (g, g_angle) replaces the pattern's vector */
  int n_cfac;                  /* the pattern's creases */
  double *crease_factor;       /* [n_cfac] factor on the moduli of crease k's bare substrate */
  double *mat_mfac;            /* [n_mat] factor on material i's remanence */
  int *ecrease;                /* [n_elem] crease of a bare substrate element, -1 */
  int mk_stale;                /* mixed form: a bulk modulus changed since M_K was factored */
  /* fold observables: segment of each element (patch i and the substrate under it: i), creases */
  int *eseg;                   /* [n_elem] segment, -1 (bare substrate) */
  int n_creases;               /* creases between two patches (0 without patches) */
  int *crease_a, *crease_b;    /* [n_creases] the segments left and right of crease k */
  double thickness;            /* m: the substrate's */
  mf_fe3d_stats st;
  /* end supports (fe3d_supports.c): the "end" face's fixed components and their values */
  int end_fix[3];              /* 1: component c of every end face node is fixed */
  double end_val[3];           /* m: its prescribed value at full load (0 for a clamp's) */
  int n_sup;                   /* the end face's nodes (every node of its faces), 0 without support */
  int *sup_node;               /* [n_sup] */
  double *presc;               /* [n_state] value of each fixed DoF at full load (m); NULL: all 0 */
  int has_force, force_comp;   /* a reaction at the end (x or y fixed); its measured component */
  /* a sheet (fe3d_sheet.c): panels, the creases' faces, the vertices' nodes */
  int is_sheet;
  int n_faces;                 /* the sheet's faces, each one panel region */
  int *panel_ptr, *panel_node; /* [n_faces + 1], [panel_ptr[n_faces]]: the nodes of panel f */
  int *crease_face;            /* [2 n_creases] the faces left and right of crease k (a -> b), -1 none */
  int *crease_vert;            /* [2 n_creases] the vertices a, b of crease k */
  int n_vert;
  int *vert_node;              /* [n_vert] the node at vertex v on the mid-surface */
  /* the Maxwell-stress method (fe3d_mss.c; NULL: the energy method): no Zeeman couple, the
   * magnetic load the nodal forces f_ext held fixed in each mechanics solve */
  fe3d_mss *mss;
  const double *f_ext;         /* [n_state] N (NULL: none): energy - f.u, residual - f */
};

/* ---- the Maxwell-stress method (fe3d_mss.c) ---- */

/** The structure of a mesh with an air region (TET10; region "air", group "box"): *sub the mesh
 *  of the other elements (nodes renumbered, the regions and groups but "air" and "box", the faces
 *  of the structure), node_full [sub's nodes] and elem_full [sub's elements] their indices in
 *  full (mf_malloc'ed; the caller owns them). MF_ERR_INPUT without air. */
int fe3d_mss_split(const mf_mesh3d *full, mf_mesh3d **sub, int **node_full, int **elem_full);
/** The Maxwell-stress coupling of model fe (made on the split's sub mesh) with the full mesh's
 *  magnetostatics; takes node_full and elem_full (freed with it, also on failure); the self-field
 *  effect of p; the staggered iteration's tolerance, relaxation and iterations from o (may be NULL). */
int fe3d_mss_create(mf_fe3d *fe, const mf_pattern *p, const mf_mesh3d *full, int *node_full, int *elem_full,
                    const mf_model_options *o);
void fe3d_mss_destroy(mf_fe3d *fe);
/** The staggered equilibrium at field B from u (in place), as fe3d_newton. */
int fe3d_mss_equilibrate(mf_fe3d *fe, double B, double *u, int *iters, double *res, int *neg, char *why, size_t nwhy);
/** A sweep starts: the air's mesh at rest, no forces held. */
void fe3d_mss_begin(mf_fe3d *fe);
void fe3d_mss_get_stats(const mf_fe3d *fe, mf_fe3d_mss_stats *out);
/** The Maxwell forces f [n_state] (N) on the structure's nodes at displacement u and field B (the
 *  air moved with u from the current base; the self-field factor of the model); MF_ERR_SOLVER
 *  when the air inverts. */
int fe3d_mss_forces(mf_fe3d *fe, double B, const double *u, double *f);
/** The self-field factor's storage (the parameter self-field); NULL with the energy method. */
double *fe3d_mss_self(mf_fe3d *fe);
/** Newton at field B from u (in place; fe3d_solve.c): 0, MF_NOT_CONVERGED (why says why), or an
 *  error code; *neg the negative pivots of the last unshifted tangent (-1: none or broke down). */
int fe3d_newton(mf_fe3d *fe, double B, double *u, int *iters, double *res, int *neg, char *why, size_t nwhy);

/** The largest displacement (m) the free DoFs would take under the extra load f [n_state] (N) with
 *  the last factorization of the tangent (after fe3d_newton: its last iterate's), K du = f (mixed:
 *  the pressures' rows zero); fe->du is the workspace. *out: that maximum over the displacement
 *  components. The staggered scheme's measure of a change of the held forces. */
int fe3d_load_response(mf_fe3d *fe, const double *f, double *out);
/** Newton's convergence measure (fe3d_solve.c): max over free DoFs of |R_i| over the largest sum
 *  of the elements' |contributions| to a free DoF plus 1e-5 G h^2. */
double fe3d_scaled_residual(const mf_fe3d *fe, const double *R, const double *Rabs);
/** Pseudo-arc-length continuation from the rest state through the fields' span (fe3d_arc.c);
 *  as mf_fe3d_solve. */
int fe3d_arc_solve(mf_fe3d *fe, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out);

/** The material of element e with the effects' factors (crease stiffness, patch magnetization)
 *  and the common remanence factor; tmp is the storage when it differs from fe->mat. */
const fe3d_material *fe3d_element_material(const mf_fe3d *fe, int e, fe3d_material *tmp);
/** The gravity acting (m/s^2, the load factor included). */
void fe3d_gravity_vector(const mf_fe3d *fe, double g[3]);
/** Read the pattern's effects and set up their storage; free with fe3d_effects_destroy. */
int fe3d_effects_create(mf_fe3d *fe, const mf_pattern *p);
void fe3d_effects_destroy(mf_fe3d *fe);
/** Segments of the fold observables and the creases between them (fe3d_observe.c). */
int fe3d_segments_create(mf_fe3d *fe, const mf_pattern *p);
/** Fold angles (rad) of the creases at displacement u: fold [n_creases]. */
void fe3d_fold(const mf_fe3d *fe, const double *u, double *fold);
/** The element containing reference point P [3] (m; the nearest one when P lies outside the
 *  mesh) and P's reference coordinates xi [3] in it. */
int fe3d_locate(const mf_fe3d *fe, const double P[3], double xi[3]);
/** Reference point P [3] mapped by displacement u: x [3] (m) and the deformation gradient F [9]
 *  there (may be NULL). */
void fe3d_map_point(const mf_fe3d *fe, const double *u, const double P[3], double x[3], double F[9]);

/** Assemble at field B (T) and displacement u [n_state]: energy *E (J), residual R [n_state] (N, fixed DoFs included), Rabs [n_state] the sum of the
 *  elements' |contributions| (may be NULL), and the free-free tangent into fe->K when tangent.
 *  0, FE3D_INVERTED, or an error code. */
int fe3d_assemble(mf_fe3d *fe, double B, const double *u, double *E, double *R, double *Rabs, int tangent);
/** The mixed form's set-up (fe3d_mixed.c): vertex pressure numbering, the tangent's pattern
 *  (n_sys = n_free + n_p), M_K assembled and factored. */
int fe3d_mixed_setup(mf_fe3d *fe);
/** fe3d_assemble in the mixed form: the pressures p = M_K^-1 int N theta(u) dV (the maximiser
 *  of the Lagrangian at u, so dL/dp = 0), then E = L(u, p), R = dL/du (= the gradient of the
 *  reduced energy), the mixed tangent. */
int fe3d_mixed_assemble(mf_fe3d *fe, double B, const double *u, double *E, double *R, double *Rabs, int tangent);
/** Factor the mixed tangent; when its displacement Schur complement is not positive definite
 *  (more than n_p negative pivots, or a zero pivot), shift the displacement diagonal only, ten-fold
 *  as factor_shifted. *neg: negative pivots of the unshifted tangent less n_p (-1: broke down).
 *  0, 1 (no shift helped), or an error code. */
int fe3d_mixed_factor(mf_fe3d *fe, int *neg);

/* ---- sheets (fe3d_sheet.c) ---- */

/** Material imat of the pattern as the 2D FE engine converts it (fe3d_model.c), its remanence
 *  along mdir [nd] (nd 2: (mx, my, 0); NULL: not magnetic). */
int fe3d_material_from(const mf_pattern *p, int imat, const double *mdir, int nd, fe3d_material *out);

/** The parameters' reference values (mf_model's E of material `substrate`, M, the load) and
 *  fe->mat0, the materials as read (fe->mat, n_mat set). */
int fe3d_params_init(mf_fe3d *fe, const mf_pattern *p, int substrate);
/** The sheet pattern's materials (0 the sheet's, 1 + i patch i's with its remanence along its
 *  magnetization), field direction, gravity and thickness. */
int fe3d_sheet_read(mf_fe3d *fe, const mf_pattern *p);
/** Element materials from the mesh's regions ("panel:<f>", "crease:<k>": 0, "mae:<i>": i) and
 *  the creases' elements (fe->ecrease, with fe3d_effects_create's storage). */
int fe3d_sheet_regions(mf_fe3d *fe, const mf_pattern *p, const mf_mesh3d_data *v);
/** The supports: every DoF of the "fix:face:<f>" groups' nodes; for "fix:vertex:<id>" the node
 *  of the vertex on the mid-surface. MF_ERR_INPUT when they would leave the sheet free to float. */
int fe3d_sheet_supports(mf_fe3d *fe, const mf_pattern *p, const mf_mesh3d_data *v);
/** Panels' nodes, creases' faces and vertices, vertices' nodes (the fold and vertex observables). */
int fe3d_sheet_observables(mf_fe3d *fe, const mf_pattern *p, const mf_mesh3d_data *v);
/** Fold angles (rad, valley positive) of the sheet's creases at u: the signed dihedral between
 *  the best-fit planes of the two panels. fold [n_creases] (NaN: a crease with one face). */
void fe3d_sheet_fold(const mf_fe3d *fe, const double *u, double *fold);
/** Current positions xyz [3 n_vert] (m) of the sheet's vertices (their mid-surface nodes), in the
 *  sheet's frame (the flat mid-surface at z = 0; the mesh's is at z = t / 2). */
void fe3d_sheet_vertices(const mf_fe3d *fe, const double *u, double *xyz);
void fe3d_sheet_destroy(mf_fe3d *fe);
/** The free DoFs' numbering from fe->fmap (0 free, -1 fixed) and the element DoF lists. */
int fe3d_number_dofs(mf_fe3d *fe);

/* ---- end supports (fe3d_supports.c) ---- */

/** The pattern's end supports into fe->end_fix, end_val, has_force, force_comp (no allocation). */
int fe3d_supports_read(mf_fe3d *fe, const mf_pattern *p);
/** Fix the end support's DoFs of the "end" face group gend's nodes in fe->fmap (-1) and store
 *  their values (fe->presc, fe->sup_node; freed by fe3d_supports_destroy). Before the free DoFs
 *  are numbered; nothing without an end support. */
int fe3d_supports_dofs(mf_fe3d *fe, const mf_mesh3d_data *v, int gend);
void fe3d_supports_destroy(mf_fe3d *fe);
/** The Dirichlet values into u [n_state]: 0 on the clamps, load x the prescribed displacement. */
void fe3d_supports_apply(const mf_fe3d *fe, double *u);
/** 1 when a nonzero end displacement is prescribed (ramped with the load before the sweep). */
int fe3d_supports_ramped(const mf_fe3d *fe);
/** The reaction at the end from the residual R [n_state] (N, fixed DoFs included): force [2]
 *  BY the structure ON the support, disp [2] the prescribed displacement now (m); NaN in a free
 *  component. */
void fe3d_supports_force(const mf_fe3d *fe, const double *R, double force[2], double disp[2]);
/** The reaction's columns (force, disp, multiplier) of row `row` of r from the residual R. */
void fe3d_supports_row(const mf_fe3d *fe, mf_result *r, int row, const double *R);

/** The tip point (x, y relative to the clamp face's centroid, m) and the end face's rotation about
 *  z (rad, in (-pi, pi]) at displacement u. */
void fe3d_tip(const mf_fe3d *fe, const double *u, double tip[2], double *angle);

#endif
