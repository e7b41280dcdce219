/* The engines' one sparse symmetric kernel: a pattern from element connectivity, assembly by
 * scatter, CHOLMOD's factorization (symbolic analysis once, numeric on every call), the inertia
 * of D and solves. Internal to the library (not installed).
 *
 * Storage: the upper triangle of a symmetric n x n matrix in compressed columns (CHOLMOD's
 * stype 1), rows sorted within each column, every entry any element couples. Each object owns
 * its own cholmod_common (settings, workspace and the last status belong to one matrix; the
 * objects of one model never share CHOLMOD state).
 *
 * Zero pivots. A pivot D(k,k) is zero when it is exactly 0.0 or not finite: no tolerance and
 * no scale. This is CHOLMOD's own test in LDL^T (it stops at the first exact zero and sets
 * every later pivot to zero, so those count as zero as well); non-finite pivots come from
 * non-finite entries. Near-singularity is the caller's business (the sheet's Newton shifts,
 * the smallest eigenvalue of a stability check): a relative threshold here would reclassify
 * states near a fold point. A singular factorization is not an error of mf_sparse_factor: it
 * returns 0 and mf_sparse_inertia reports n_zero >= 1; a solve with it returns MF_ERR_SOLVER.
 * Without pivoting, an indefinite matrix can meet an exact zero pivot and still be regular
 * (tridiag(-1, 1, -1) eliminated from an end): it is reported the same way.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_SPARSE_H
#define MF_SPARSE_H

#include "mf_private.h"

#include "mf_core.h"

typedef struct mf_sparse mf_sparse;

/** Options of mf_sparse_create_pattern (bits). How the matrix is factored is fixed at
 *  creation: CHOLMOD chooses the method in its analysis. */
enum {
  /** Simplicial LDL^T without pivoting (the default): the signs of D give the inertia
   *  (Sylvester), for tangents and Hessians that may be indefinite. */
  MF_SPARSE_LDL = 0,
  /** CHOLMOD's choice of simplicial LDL^T or supernodal LL^T (faster on large meshes), for
   *  matrices that are positive definite by construction (Laplacians). A supernodal LL^T stops
   *  at the first pivot <= 0: it and the columns after it count as zero, none as negative. */
  MF_SPARSE_SPD = 1,
  /** No scatter map (it takes elem_len^2 ints per element): for callers that place entries
   *  with mf_sparse_add or the pattern; mf_sparse_add_element is then not available. */
  MF_SPARSE_NO_MAP = 2,
  /** For tangents that are positive definite most of the time (3D solids): one fill-reducing
   *  ordering (CHOLMOD's pick of AMD, METIS and its nested dissection, NESDIS), two
   *  symbolic analyses of it: a supernodal LL^T (BLAS) and the simplicial LDL^T.
   *  mf_sparse_factor tries LL^T first and, when it meets a pivot <= 0, factors by LDL^T, whose
   *  signs give the inertia: the inertia is that of MF_SPARSE_LDL either way (a complete LL^T has
   *  0 negative and 0 zero pivots). mf_sparse_factor_posdef: the LL^T alone. Small systems (below
   *  100 flops per nonzero of L, where the supernodal factorization was the slower, sparse.c)
   *  keep the simplicial LDL^T alone. Not with MF_SPARSE_SPD. */
  MF_SPARSE_LLT_FIRST = 4
};

/** The pattern of a symmetric n x n matrix assembled from n_elem elements: element e couples
 *  the indices elem_dof[elem_ptr[e] + a], a < elem_len[e] (in [0, n), or negative for a degree
 *  of freedom outside the system); every pair of them is an entry. name (copied) says what the
 *  matrix is in messages ("FE tangent"). The symbolic analysis is done here, once.
 *  MF_ERR_INPUT when the pattern exceeds 2^31 entries, MF_ERR_MEMORY. *out: mf_sparse_destroy. */
int mf_sparse_create_pattern(int n, int n_elem, const int *elem_ptr, const int *elem_len, const int *elem_dof,
                             int options, const char *name, mf_sparse **out);
void mf_sparse_destroy(mf_sparse **s);

/** Set every stored value to zero (the factorization, if any, is kept). */
void mf_sparse_zero(mf_sparse *s);
/** Add the symmetric element matrix Ke (row-major, elem_len[e] rows, leading dimension ld) of
 *  element e through the scatter map: entry (a, b) goes to its upper-triangle slot, entries of
 *  the lower triangle and of indices outside the system are skipped. */
void mf_sparse_add_element(mf_sparse *s, int e, const double *Ke, int ld);
/** Add v at (i, j) (either triangle; i, j in [0, n)). MF_ERR_USAGE when it is not in the pattern. */
int mf_sparse_add(mf_sparse *s, int i, int j, double v);

/** Order n, stored entries, and the pattern (column pointers [n + 1], row indices [nnz]) and
 *  values [nnz] of the upper triangle, for callers that assemble or read the matrix directly. */
int mf_sparse_n(const mf_sparse *s);
long mf_sparse_nnz(const mf_sparse *s);
void mf_sparse_pattern(const mf_sparse *s, const int **Ap, const int **Ai);
double *mf_sparse_values(mf_sparse *s);

/** Factor A + shift I (the current values) reusing the symbolic analysis. Returns 0 when the
 *  numeric factorization ran, singular or not (see mf_sparse_inertia); MF_ERR_MEMORY when
 *  CHOLMOD runs out of memory (no factorization is then held). */
int mf_sparse_factor(mf_sparse *s, double shift);
/** MF_SPARSE_LLT_FIRST only: factor A + shift I by the supernodal LL^T alone. *posdef = 1 when
 *  it completed (the factorization is then held: solves, inertia 0 negative, 0 zero), 0 when a
 *  pivot was <= 0 (nothing is held: mf_sparse_inertia gives -1, a solve MF_ERR_USAGE). For
 *  searches that need only "positive definite or not" (the shift of shifted Newton), at the cost of
 *  the columns up to the failing one. A small system (simplicial LDL^T alone): mf_sparse_factor,
 *  *posdef = no negative and no zero pivot. 0, MF_ERR_USAGE (another option), MF_ERR_MEMORY. */
int mf_sparse_factor_posdef(mf_sparse *s, double shift, int *posdef);
/** Of the last factorization: *n_neg negative and *n_zero zero pivots (header's policy), either
 *  may be NULL. With n_zero == 0, n_neg is the number of negative eigenvalues of A + shift I;
 *  with n_zero > 0 the factorization broke down and n_neg (the negative pivots met) is no inertia.
 *  -1 for both when nothing has been factored. */
void mf_sparse_inertia(const mf_sparse *s, int *n_neg, int *n_zero);
/** Nonzeros of the last factorization's L (0 before one). */
long mf_sparse_nnz_L(const mf_sparse *s);

/** The factorizations' figures, from CHOLMOD's common (cholmod_common: lnz, fl, memory_usage). */
typedef struct {
  double lnz;           /**< nonzeros of L by the chosen ordering (symbolic: no amalgamation zeros) */
  double flops;         /**< flops of one LL^T by that ordering (CHOLMOD's fl; an LDL^T: fl - n) */
  double peak_bytes;    /**< peak memory CHOLMOD allocated for this matrix (factors, workspace) */
  int ordering;         /**< CHOLMOD_AMD (2), CHOLMOD_METIS (3), CHOLMOD_NESDIS (4), ... chosen */
  int supernodal;       /**< the last factorization was a supernodal LL^T (1) or simplicial (0) */
  long n_llt, n_llt_failed, n_ldl;  /**< LL^T factorizations completed, LL^T that met a pivot <= 0, LDL^T */
} mf_sparse_info;
/** The figures of s (valid after mf_sparse_create_pattern; the counts since then). */
void mf_sparse_get_info(const mf_sparse *s, mf_sparse_info *info);

/** Solve (A + shift I) X = B with the last factorization, in place: b [ldb nrhs], column k at
 *  b + k ldb, ldb >= n. MF_ERR_USAGE before a factorization, MF_ERR_SOLVER when it is singular,
 *  MF_ERR_MEMORY. */
int mf_sparse_solve(mf_sparse *s, int nrhs, double *b, int ldb);

#endif
