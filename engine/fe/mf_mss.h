/* The finite-element engine II: 2D magnetostatics in an air box and the Maxwell
 * surface stress (MSS) coupling (docs/fe.md, method 2; docs/mss.md).
 *
 * Magnetostatics: A = A_z (T m) on P2 triangles of the whole mesh (structure + air),
 *   B = curl(A e_z) = (dA/dy, -dA/dx),  H = B / mu0 - m,  curl H = 0:
 *   int grad A . grad v da = mu0 int (m_x dv/dy - m_y dv/dx) da - int_Gn v B_a . t ds,
 * on the current configuration (mu_r = 1 everywhere; m the magnetization per current volume,
 * A/m). The applied field B_a is uniform; the box boundary carries it exactly: on the two sides
 * most nearly parallel to B_a, Dirichlet A = B_a,x y - B_a,y x (B . n = B_a . n); on the two it
 * crosses, the natural condition H_t = B_a . t / mu0 (t = e_z x n). A uniform field is thus
 * reproduced exactly for any direction; for B_a along y it is the textbook A = const on the
 * sides parallel to the field and dA/dn = 0 on the others. CHOLMOD LL^T, symbolic analysis
 * once per Dirichlet set.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_MSS_H
#define MF_MSS_H

#include "mf_private.h"

#include "mf_core.h"
#include "mf_mesh.h"

typedef struct mf_ms mf_ms;

/** A magnetostatic solver on every element of a P2 triangle mesh (copied geometry: the
 *  reference node positions and connectivity; the box is the bounding box of the nodes).
 *  *out: mf_ms_destroy. MF_ERR_INPUT when an element is not a 6-node triangle. */
int mf_ms_create(const mf_mesh *mesh, mf_ms **out);
void mf_ms_destroy(mf_ms **ms);

/** Number of quadrature points per element (the engine's degree-4 rule). */
int mf_ms_n_qp(void);

/** Solve on configuration xy [2 n_nodes] (m; NULL: the mesh's reference positions) with the
 *  magnetization m [2 n_elem nq] (A/m per current volume at each element's quadrature
 *  points; NULL: none) in the uniform applied field Ba [2] (T). MF_ERR_SOLVER when an
 *  element of the configuration is inverted (message names it). */
int mf_ms_solve(mf_ms *ms, const double *xy, const double *m, const double Ba[2]);
/** The potential of the last solve, A [n_nodes] (T m), owned by the solver. */
const double *mf_ms_potential(const mf_ms *ms);
/** B (T) at local point (xi, eta) of element e, on the configuration of the last solve;
 *  x [2] (may be NULL) receives the point's position. 0, or -1 on a degenerate element. */
int mf_ms_field(const mf_ms *ms, int e, double xi, double eta, double B[2], double x[2]);
/** Element containing point x [2] of the configuration of the last solve (straight-sided
 *  corner triangles), its local coordinates; -1 when outside the mesh. */
int mf_ms_locate(const mf_ms *ms, const double x[2], double *xi, double *eta);
/** Harmonic extension (mesh motion): u [2 n_nodes] holds displacements (m) at the nodes with
 *  fixed[i] != 0 (the structure); the others get the solution of a Laplace problem weighted
 *  by (mean area / element area)^2 on the reference mesh (Jacobian-based stiffening), zero on
 *  the box. The fixed set is taken at the
 *  first call (factorized once) and must not change. */
int mf_ms_extend(mf_ms *ms, const char *fixed, double *u);
/** The adjoint of the extension (mf_ms_extend: its fixed set and current base): forces
 *  f [2 n_nodes] (any unit) at the moving nodes are carried to the fixed ones, f_s += E^T f_m,
 *  where u_m = E u_s is the extension (the moving nodes' entries are left as they are).
 *  With f = - int sigma grad N_a over every element (mf_ms_maxwell_forces, emask NULL), the
 *  result on the structure is the virtual work of the Maxwell stress for a virtual
 *  displacement of the structure continued into the air as the mesh moves with it. In the
 *  continuum any continuation gives the same force (div sigma = 0 in the air, zero on the box);
 *  discretely the air's stress is then weighed over the whole air instead of the one layer of
 *  elements at the interface (a volume form of the Maxwell stress integral, as Arkkio's method
 *  for the torque of electric machines). */
int mf_ms_extend_adjoint(mf_ms *ms, double *f);
/** Make the configuration X + u (u [2 n_nodes], m, e.g. of the last mf_ms_extend) the base of
 *  later extensions: they then solve for the increment from it on its geometry (updated
 *  Lagrangian mesh motion, refactorized once per rebase); large rotations go farther before
 *  an air element inverts. */
int mf_ms_motion_rebase(mf_ms *ms, const double *u);
/** Timings and counts (s, totals since creation). */
typedef struct {
  long n_nodes, n_free, nnz_L;
  int solves, analyses;
  double t_assemble, t_factor, t_solve;
} mf_ms_stats;
void mf_ms_get_stats(const mf_ms *ms, mf_ms_stats *s);

/* ---- the Maxwell surface stress on interfaces ---- */

/** Traction on every interface edge between elements of different magnetization class
 *  cls [n_elem] (e.g. 0 non-magnetic, 1 + i patch i; edges with both sides of class 0 or the
 *  same class are skipped): t = [sigma] n = K x (B_a + s (B_avg - B_a)), with
 *  K = e_z [B_t] / mu0 the surface current of the field jump, B_avg the mean of the two
 *  sides, n pointing from the side of higher class to the other, s = self (1: the full jump
 *  of the Maxwell stress (1/mu0)(B (x) B - |B|^2 I / 2); 0: the applied field only).
 *  Consistent nodal forces f [2 n_nodes] (N per unit depth: multiply by the width) are
 *  accumulated (not zeroed) with Gauss-Legendre quadrature on the current edge.
 *  Needs a solved state. */
int mf_ms_interface_forces(mf_ms *ms, const int *cls, double self, double *f);
/** Nodal magnetic forces f [2 n_nodes] (N per unit depth, accumulated) as the weak divergence
 *  of the Maxwell stress, f_a = - int sigma_s grad N_a da over the elements with emask[e]
 *  != 0 (NULL: all): the distributional form of div sigma, which holds the jumps [sigma] n
 *  at every interface (the surface tractions) and the bulk force of a non-uniform
 *  magnetization. sigma_s = sigma(B_a) + cross(B_a, b) + s sigma(b), b = B - B_a the
 *  field of the magnetization: s = 1 the full Maxwell stress, s = 0 the interaction with the
 *  applied field only (no self-field); sigma(B_a) is uniform and drops out at every node off
 *  the box boundary. Summed over the nodes of a body, the force and torque on it; robust
 *  at corners, where the field is singular but area integrals converge. The share of the air
 *  nodes: see mf_ms_extend_adjoint. */
int mf_ms_maxwell_forces(const mf_ms *ms, const int *emask, double self, double *f);
/** The interface edges found by the last mf_ms_interface_forces: count, and per edge its
 *  midpoint (m), normal (from the higher class) and traction (Pa) at the midpoint, for
 *  pictures and VTU; arrays owned by the solver. */
int mf_ms_interface_tractions(const mf_ms *ms, const double **mid, const double **normal, const double **traction);

/** A structured P2 mesh of the box [xs[0], xs[nx]] x [ys[0], ys[ny]] on the tensor grid of the
 *  increasing cell boundaries xs [nx + 1], ys [ny + 1] (m), each cell cut in two triangles
 *  along alternating diagonals; cells whose centre lies in magnet [4] (x0, y0, x1, y1; may be
 *  NULL) are region "mae:1", the others "air". For tests and benchmarks. */
int mf_ms_box_mesh(const double *xs, int nx, const double *ys, int ny, const double magnet[4], mf_mesh **out);

#endif
