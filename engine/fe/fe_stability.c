/* FE stability reported like the MEK's: the inertia of the tangent and its smallest eigenvalue
 * in the MEK's coordinates, scaled by the stiffest crease.
 *
 * The MEK's Hessian is in the rotations of its rigid segments (N m/rad^2) and it reports
 * lambda_min / k_max, k_max the stiffest crease's E I / L. The FE tangent is in nodal
 * displacements (N/m); its plain eigenvalues depend on the mesh. Its counterpart of the MEK's
 * Hessian is the tangent condensed onto the same coordinates, the segments' mean rotations
 * theta = T u (linearized at the state): the stiffness felt when the rotations are prescribed
 * and every other DoF relaxes,
 *   S_c = (T K^-1 T^T)^-1,     lambda_min = min over u of u^T K u / |T u|^2  (generalized),
 * with K the free-free tangent (Dirichlet DoFs eliminated) and, in the mixed form, K^-1 the
 * displacement block of the inverse of [K B; B^T -C] (pressures condensed). A bare strip has
 * one coordinate, the rotation of its end face, and k_ref = E I / L of the strip.
 * The inertia comes from the LDL^T pivots (n_p of them belong to -C); S_c takes one solve per
 * coordinate with that factorization, then a dense problem of the coordinates' size.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe_internal.h"
#include "mf_linalg.h"

#include <math.h>
#include <string.h>

/* eigenvector of the symmetric nc x nc F for its eigenvalue mu (inverse iteration); A [nc nc], b [nc] workspace */
static void eigvec(int nc, const double *F, double mu, double scale, double *r, double *A, double *b) {
  for (int i = 0; i < nc; ++i) r[i] = 1.0 + 0.1 * i;
  double sigma = mu + 1e-9 * scale;                            /* shift just off mu: (F - sigma I)^-1 */
  for (int it = 0; it < 4; ++it) {
    for (int i = 0; i < nc * nc; ++i) A[i] = F[i];
    for (int i = 0; i < nc; ++i) { A[i * nc + i] -= sigma; b[i] = r[i]; }
    if (mf_dense_solve(nc, A, b) != 0) return;
    double nb = 0.0;
    for (int i = 0; i < nc; ++i) nb += b[i] * b[i];
    nb = sqrt(nb);
    if (!(nb > 0) || !isfinite(nb)) return;
    for (int i = 0; i < nc; ++i) r[i] = b[i] / nb;
  }
}

int mf_fe_stability(mf_fe *fe, double B, const double *x, int want_eig, int *n_neg, double *min_eig, double *mode) {
  int err = 0, neg = 0, nf = fe->n_free;
  int nc = fe->n_seg > 0 ? fe->n_seg : (fe->has_tip ? 1 : 0);
  double *T = NULL, *Y = NULL, *g = NULL, *F = NULL, *W = NULL, *mu = NULL, *r = NULL;
  *n_neg = -1;
  if (min_eig) *min_eig = NAN;
  if (mode) memset(mode, 0, (size_t)fe->n_state * sizeof *mode);
  MF_CHECK(fe_assemble(fe, B, x, NULL, fe->Rt, NULL, 1) == 0, MF_ERR_SOLVER, "FE: an element is inverted at the state");
  int rf = fe_factor(fe, &neg);
  MF_CHECK(rf != MF_ERR_MEMORY, MF_ERR_MEMORY, "FE: out of memory factoring the tangent at B = %.6g mT", B * 1e3);
  MF_CHECK(rf == 0, MF_ERR_SOLVER, "FE: the tangent is singular at B = %.6g mT", B * 1e3);
  *n_neg = neg - fe->n_p;                                      /* n_p negative pivots are -C */
  if (!want_eig || !min_eig || nc == 0) goto done;
  MF_MALLOC_GOTO(T, (size_t)nc * nf, double);
  MF_MALLOC_GOTO(Y, (size_t)nc * nf, double);
  MF_MALLOC_GOTO(g, fe->n_state, double);
  MF_MALLOC_GOTO(F, nc * nc, double);
  MF_MALLOC_GOTO(W, nc * nc, double);
  MF_MALLOC_GOTO(mu, nc, double);
  MF_MALLOC_GOTO(r, 2 * nc, double);
  for (int c = 0; c < nc; ++c) {
    fe_rotation_grad(fe, fe->n_seg > 0 ? c : -1, x, g);
    for (int k = 0; k < nf; ++k) T[(size_t)c * nf + k] = Y[(size_t)c * nf + k] = g[fe->fdof[k]];
    MF_CHECK_GOTO(fe_backsolve(fe, Y + (size_t)c * nf) == 0, MF_ERR_MEMORY, "FE: out of memory in the solve");
  }
  for (int c = 0; c < nc; ++c)                                 /* F = T K^-1 T^T (compliance, rad^2 / N m) */
    for (int d = 0; d < nc; ++d) {
      double s = 0.0;
      for (int k = 0; k < nf; ++k) s += T[(size_t)c * nf + k] * Y[(size_t)d * nf + k];
      F[c * nc + d] = s;
    }
  for (int c = 0; c < nc; ++c)
    for (int d = 0; d < c; ++d) F[c * nc + d] = F[d * nc + c] = 0.5 * (F[c * nc + d] + F[d * nc + c]);
  memcpy(W, F, (size_t)(nc * nc) * sizeof *W);
  mf_sym_eigen(nc, W, mu);
  /* lambda = 1 / mu: the most negative lambda is the negative mu nearest 0, else 1 / the largest mu */
  double scale = fmax(fabs(mu[0]), fabs(mu[nc - 1])), best = NAN;
  for (int i = 0; i < nc; ++i)
    if (mu[i] < 0 && (isnan(best) || mu[i] > best)) best = mu[i];
  if (isnan(best) && mu[nc - 1] > 0) best = mu[nc - 1];
  double kscale = fe->k_ref * fe->E / fe->E0;
  if (isnan(best) || !(fabs(best) > 1e-14 * scale) || !(kscale > 0)) goto done;
  double lam = 1.0 / best;
  /* an unstable mode that leaves every coordinate at rest has no value here: NaN, not a false positive */
  if (*n_neg > 0 && lam > 0) goto done;
  *min_eig = lam / kscale;
  if (mode) {                                                  /* u = K^-1 T^T S_c r: T u = r, |r| = 1 */
    double *z = r + nc;
    eigvec(nc, F, best, scale, r, W, z);
    for (int i = 0; i < nc; ++i) z[i] = r[i] / best;           /* S_c r = r / mu */
    for (int k = 0; k < nf; ++k) {
      double s = 0.0;
      for (int c = 0; c < nc; ++c) s += Y[(size_t)c * nf + k] * z[c];
      mode[fe->fdof[k]] = s;
    }
  }
done:
  mf_free(T);
  mf_free(Y);
  mf_free(g);
  mf_free(F);
  mf_free(W);
  mf_free(mu);
  mf_free(r);
  return err;
}
