/* Small dense and banded symmetric linear algebra for the engines (module-private).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_LINALG_H
#define MF_LINALG_H

#include "mf_private.h"

/** Symmetric band matrix, lower storage: a[i*(b+1) + (i-j)] holds A(i,j), i-b <= j <= i. */
typedef struct {
  int n, b;
  double *a;   /**< [n*(b+1)] */
} mf_band;

int mf_band_create(int n, int b, mf_band *m);
void mf_band_free(mf_band *m);
void mf_band_zero(mf_band *m);
/** A(i,j) += v for |i-j| <= b (either triangle; stored once). */
void mf_band_add(mf_band *m, int i, int j, double v);
double mf_band_get(const mf_band *m, int i, int j);
/** In-place LDL^T (no pivoting) of A + shift I into f (same shape, preallocated).
 *  Returns the number of negative pivots, or -1 on a zero pivot. */
int mf_band_ldlt(const mf_band *A, double shift, mf_band *f);
/** Solve (L D L^T) x = rhs in place. */
void mf_band_ldlt_solve(const mf_band *f, double *x);
/** Gershgorin interval of the eigenvalues of A. */
void mf_band_gershgorin(const mf_band *A, double *lo, double *hi);

/** Eigenvalues of a dense symmetric n x n matrix a (row-major, destroyed) by cyclic Jacobi,
 *  sorted ascending into w [n]. */
int mf_sym_eigen(int n, double *a, double *w);
/** Solve the dense n x n system A x = b by LU with partial pivoting (A and b destroyed;
 *  x returned in b). Returns -1 when singular. */
int mf_dense_solve(int n, double *A, double *b);

/** Aitken's relaxation factor of a fixed-point iteration (the staggered field-mechanics schemes):
 *  from the last factor omega and the residuals r, rp [n] of this and the last iteration,
 *  omega' = -omega rp.(r - rp) / |r - rp|^2 (omega unchanged when r = rp), clamped to [lo, hi]. */
double mf_aitken(const double *r, const double *rp, int n, double omega, double lo, double hi);

/** IQN-ILS, the least-squares quasi-Newton of a fixed point x = G(x) (engine/iqn.c): the
 *  accelerator of the staggered field-mechanics schemes. */
typedef struct mf_iqn mf_iqn;
/** n unknowns, at most max_cols secant columns, those of the last `reuse` solves that added any kept. */
int mf_iqn_create(int n, int max_cols, int reuse, mf_iqn **q);
void mf_iqn_destroy(mf_iqn **q);
/** Forget every column (a new sweep). */
void mf_iqn_reset(mf_iqn *q);
/** A new fixed-point solve: the last one's columns kept if it converged, dropped if not. */
void mf_iqn_begin(mf_iqn *q, int last_converged);
/** Forget every column but keep the last iterate (a stagnating solve starts its secants afresh). */
void mf_iqn_restart(mf_iqn *q);
/** From the iterate x [n] and its image xt = G(x) [n], the next iterate into x: x~ + W c, the
 *  least-squares secant step, or x + omega (x~ - x) while no column is held. */
int mf_iqn_step(mf_iqn *q, double *x, const double *xt, double omega);
/** The columns held. */
int mf_iqn_columns(const mf_iqn *q);

#endif
