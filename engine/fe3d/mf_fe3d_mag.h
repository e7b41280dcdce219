/* 3D magnetostatics in an air box (docs/mss.md, "3D magnetostatics"): the field of hard magnets
 * (a remanence M, mu_r = 1 everywhere) and of a uniform applied field, on quadratic tetrahedra
 * (TET10) of the magnets and the air around them, the 3D counterpart of mf_mss.h.
 *
 * Reduced scalar potential: H = H_a - grad(phi), H_a = B_a / mu0 the applied field (uniform),
 * phi (A) the potential of the magnets' own (demagnetising and stray) field. div B = 0 with
 * B = mu0 (H + M) and div H_a = 0 gives, for every test function w vanishing on the box,
 *   int grad(w) . grad(phi) dV = int grad(w) . M dV        (mu0 divided out),
 * on the current configuration (M per current volume). The applied field never enters the
 * system: an empty box (M = 0) has phi = 0 and H = H_a exactly, for any direction.
 * Far field: phi is prescribed on the box's faces (the box is the bounding box of the nodes),
 * either 0 (MF_FE3D_MAG_BC_ZERO: the walls act on the magnets' field like a perfect magnetic
 * conductor) or the potential of the magnets' total moment m = int M dV placed at their
 * centre c = int |M| x dV / int |M| dV (MF_FE3D_MAG_BC_DIPOLE: phi = m.(x - c) / (4 pi |x - c|^3),
 * the first term of the exterior multipole expansion; the truncation error then comes from the
 * higher moments only, phi - phi_dip = O(r^-3) at the walls against O(r^-2)). CHOLMOD LL^T on
 * the nodes off the box, one symbolic analysis per mesh.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_FE3D_MAG_H
#define MF_FE3D_MAG_H

#include "mf_private.h"

#include "mf_core.h"
#include "mf_mesh3d.h"

typedef struct mf_fe3d_mag mf_fe3d_mag;

/** Far-field conditions on the box's faces (see the header comment). */
typedef enum {
  MF_FE3D_MAG_BC_ZERO = 0,   /**< phi = 0 */
  MF_FE3D_MAG_BC_DIPOLE = 1  /**< phi = the potential of the magnets' total moment at their centre */
} mf_fe3d_mag_bc;

/** A magnetostatic solver on every element of a TET10 mesh that fills its bounding box (copied
 *  geometry: node positions and connectivity), boundary condition bc. Curved (isoparametric)
 *  elements are allowed. *out: mf_fe3d_mag_destroy. MF_ERR_INPUT when the mesh is not TET10, has
 *  a reference element with det J <= 0, or no node off the box. */
int mf_fe3d_mag_create(const mf_mesh3d *mesh, mf_fe3d_mag_bc bc, mf_fe3d_mag **out);
/** Free the solver and set *ms to NULL; safe on NULL. */
void mf_fe3d_mag_destroy(mf_fe3d_mag **ms);

/** Number of quadrature points per element (the 3D engine's degree-5 rule, 14 points). */
int mf_fe3d_mag_n_qp(void);
/** Local coordinates xi [3] (reference tetrahedron) of quadrature point q. */
void mf_fe3d_mag_qp(int q, double xi[3]);

/** Solve on configuration xyz [3 n_nodes] (m; NULL: the mesh's reference positions) with the
 *  magnetization m [3 n_elem nq] (A/m per current volume at each element's quadrature points,
 *  element-major; NULL: none) in the uniform applied field Ba [3] (T). The magnetization is
 *  copied. MF_ERR_SOLVER when an element of the configuration is inverted (the message names
 *  it). */
int mf_fe3d_mag_solve(mf_fe3d_mag *ms, const double *xyz, const double *m, const double Ba[3]);
/** The potential of the last solve, phi [n_nodes] (A), owned by the solver. */
const double *mf_fe3d_mag_potential(const mf_fe3d_mag *ms);

/** Fields at quadrature point q of element e on the configuration of the last solve: H [3]
 *  (A/m), B [3] = mu0 (H + M) (T) with M the magnetization given at that point, x [3] (m) its
 *  position; any output may be NULL. 0, or -1 on a degenerate element, an index out of range or
 *  no solved field (a failed last solve). */
int mf_fe3d_mag_field_qp(const mf_fe3d_mag *ms, int e, int q, double H[3], double B[3], double x[3]);
/** Fields at local point xi [3] of element e, as mf_fe3d_mag_field_qp, with M the element's
 *  volume mean of its quadrature values (exact for a magnetization uniform in the element). */
int mf_fe3d_mag_field(const mf_fe3d_mag *ms, int e, const double xi[3], double H[3], double B[3], double x[3]);
/** Element containing point x [3] of the configuration of the last solve and its local
 *  coordinates xi [3] (Newton on the isoparametric map from the straight-sided guess; a linear
 *  search over the elements); -1 when no element holds it. */
int mf_fe3d_mag_locate(const mf_fe3d_mag *ms, const double x[3], double xi[3]);
/** Volume means over the elements with emask[e] != 0 (NULL: all) of H [3] (A/m) and B [3] (T)
 *  and their volume *vol (m^3); any output may be NULL. Needs a solved state. */
int mf_fe3d_mag_average(const mf_fe3d_mag *ms, const int *emask, double H[3], double B[3], double *vol);

/** Nodal magnetic forces f [3 n_nodes] (N, accumulated) as the weak divergence of the Maxwell
 *  stress, f_a = - int sigma_s grad N_a dV over the elements with emask[e] != 0 (NULL: all), as
 *  mf_ms_maxwell_forces in 2D: sigma_s = sigma(B_a) + (1/mu0)(B_a (x) b + b (x) B_a - (B_a.b) I)
 *  + s sigma(b), b = B - B_a, sigma(B) = (1/mu0)(B (x) B - |B|^2 I / 2), s = self (1 the full
 *  stress, 0 the interaction with the applied field only); the uniform sigma(B_a) is left out (it
 *  drops out at every node off the box). Summed over the nodes of a body, the
 *  force on it (the flux of sigma through the layer of air elements around it); x_a x f_a summed,
 *  the torque. Needs a solved state. */
int mf_fe3d_mag_maxwell_forces(const mf_fe3d_mag *ms, const int *emask, double self, double *f);

/* ---- mesh motion: the air follows the structure ---- */

/** Harmonic extension (mesh motion): u [3 n_nodes] holds displacements (m) at the nodes with
 *  fixed[i] != 0 (the structure); every other node off the box gets the solution of a Laplace
 *  problem weighted by (mean element volume / element volume)^2 on the base geometry (Jacobian-
 *  based stiffening: the small elements at the structure move nearly rigidly), the box's nodes 0.
 *  The fixed set is taken at the first call (one symbolic analysis; a numeric factorization per
 *  base) and must not change (MF_ERR_USAGE). MF_ERR_SOLVER when an element of the base is inverted. */
int mf_fe3d_mag_extend(mf_fe3d_mag *ms, const char *fixed, double *u);
/** The adjoint of the extension (its fixed set and current base): forces f [3 n_nodes] (any unit)
 *  at the moving nodes are carried to the fixed ones, f_s += E^T f_m with u_m = E u_s the extension
 *  (the moving nodes' entries are left as they are). With f = - int sigma grad N_a over every
 *  element (mf_fe3d_mag_maxwell_forces, emask NULL) the result on the structure is the virtual work
 *  of the Maxwell stress for a virtual displacement of the structure continued into the air as the
 *  mesh moves with it: a volume form of the Maxwell stress integral (Arkkio's method), which weighs
 *  the air's stress over the whole air instead of the one layer of elements at the interface. */
int mf_fe3d_mag_extend_adjoint(mf_fe3d_mag *ms, double *f);
/** Make X + u (u [3 n_nodes], m, e.g. of the last extension) the base of later extensions: they
 *  then solve for the increment from it on its geometry (updated-Lagrangian mesh motion, one
 *  refactorization per rebase), so large rotations go farther before an air element inverts. */
int mf_fe3d_mag_motion_rebase(mf_fe3d_mag *ms, const double *u);

/** Timings and counts (s, totals since creation). */
typedef struct {
  long n_nodes, n_free, nnz_L;
  int n_elem, solves, analyses;
  double t_assemble, t_factor, t_solve;
} mf_fe3d_mag_stats;
void mf_fe3d_mag_get_stats(const mf_fe3d_mag *ms, mf_fe3d_mag_stats *s);

#endif
