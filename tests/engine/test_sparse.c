/* The sparse symmetric kernel (engine/sparse.c) against results it did not produce: closed-form
 * solutions of 1D Laplacians, inertia known by construction (Sylvester's law, the closed-form
 * spectrum of the second-difference matrix), singular matrices under the zero-pivot policy,
 * and refactorization with new values.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <string.h>

#include "sparse.h"
#include "test_util.h"

/* A chain of n + 1 nodes joined by n springs (element i: nodes i, i + 1); node 0 clamped
 * (index -1), node i > 0 is unknown i - 1. */
static int chain(int n, int options, mf_sparse **out) {
  int ptr[200], len[200], dof[400];
  if (n > 200) return -1;
  for (int i = 0; i < n; ++i) {
    ptr[i] = 2 * i;
    len[i] = 2;
    dof[2 * i] = i - 1;
    dof[2 * i + 1] = i;
  }
  return mf_sparse_create_pattern(n, n, ptr, len, dof, options, "test chain", out);
}

/* spring constants k[i] (element i), or 1/h on a uniform mesh when k is NULL */
static void chain_assemble(mf_sparse *s, int n, const double *k, double h) {
  mf_sparse_zero(s);
  for (int i = 0; i < n; ++i) {
    double c = k ? k[i] : 1.0 / h;
    double Ke[4] = {c, -c, -c, c};
    mf_sparse_add_element(s, i, Ke, 2);
  }
}

/* the same entry by entry (no scatter map), the clamped chain's numbering */
static int chain_assemble_entries(mf_sparse *s, int n, double h) {
  int bad = 0;
  mf_sparse_zero(s);
  for (int i = 0; i < n; ++i) {
    double c = 1.0 / h;
    if (i > 0) bad |= mf_sparse_add(s, i - 1, i - 1, c) | mf_sparse_add(s, i, i - 1, -c);
    bad |= mf_sparse_add(s, i, i, c);
  }
  return bad;
}

/* -u'' = 1 on (0, 1), u(0) = 0, u'(1) = 0, linear elements: exact at the nodes,
 * u = x - x^2 / 2; and a unit load at the free end: u = x. Two right-hand sides in one solve. */
static void test_laplacian(int options, const char *what) {
  enum { N = 40 };
  mf_sparse *s = NULL;
  double h = 1.0 / N, b[2 * N];
  CHECK(chain(N, options, &s) == 0 && s, "%s: pattern", what);
  if (!s) return;
  CHECK(mf_sparse_n(s) == N && mf_sparse_nnz(s) == 2 * N - 1, "%s: n %d, nnz %ld (want %d, %d)", what,
        mf_sparse_n(s), mf_sparse_nnz(s), N, 2 * N - 1);
  if (options & MF_SPARSE_NO_MAP) CHECK(chain_assemble_entries(s, N, h) == 0, "%s: mf_sparse_add", what);
  else chain_assemble(s, N, NULL, h);
  CHECK(mf_sparse_solve(s, 1, b, N) == MF_ERR_USAGE, "%s: a solve before a factorization is refused", what);
  CHECK(mf_sparse_factor(s, 0.0) == 0, "%s: factor", what);
  int neg = -9, zero = -9;
  mf_sparse_inertia(s, &neg, &zero);
  CHECK(neg == 0 && zero == 0, "%s: positive definite (neg %d, zero %d)", what, neg, zero);
  CHECK(mf_sparse_nnz_L(s) >= N, "%s: nnz(L) %ld", what, mf_sparse_nnz_L(s));
  for (int i = 0; i < N; ++i) {
    b[i] = i == N - 1 ? 0.5 * h : h;                   /* consistent load of f = 1 */
    b[N + i] = i == N - 1 ? 1.0 : 0.0;                 /* unit end load */
  }
  CHECK(mf_sparse_solve(s, 2, b, N) == 0, "%s: solve", what);
  double e1 = 0.0, e2 = 0.0;
  for (int i = 0; i < N; ++i) {
    double x = (i + 1) * h;
    e1 = fmax(e1, fabs(b[i] - (x - 0.5 * x * x)));
    e2 = fmax(e2, fabs(b[N + i] - x));
  }
  CHECK(e1 < 1e-12 && e2 < 1e-12, "%s: nodal error %.2e (distributed), %.2e (end load)", what, e1, e2);
  mf_sparse_destroy(&s);
  CHECK(s == NULL, "%s: destroy clears the pointer", what);
}

/* Refactorization of the same object (its one symbolic analysis) with new spring constants:
 * under a unit end load u_j = sum_{i <= j} 1 / k_i. */
static void test_refactor(void) {
  enum { N = 25 };
  mf_sparse *s = NULL;
  double k[N], b[N];
  CHECK(chain(N, MF_SPARSE_LDL, &s) == 0, "refactor: pattern");
  if (!s) return;
  for (int pass = 0; pass < 3; ++pass) {
    for (int i = 0; i < N; ++i) k[i] = pass == 0 ? 1.0 : pass == 1 ? 1.0 + i : 1.0 / (1.0 + 0.1 * i * i);
    chain_assemble(s, N, k, 0.0);
    CHECK(mf_sparse_factor(s, 0.0) == 0, "refactor %d: factor", pass);
    for (int i = 0; i < N; ++i) b[i] = i == N - 1 ? 1.0 : 0.0;
    CHECK(mf_sparse_solve(s, 1, b, N) == 0, "refactor %d: solve", pass);
    double u = 0.0, err = 0.0;
    for (int j = 0; j < N; ++j) {
      u += 1.0 / k[j];
      err = fmax(err, fabs(b[j] - u) / u);
    }
    CHECK(err < 1e-12, "refactor %d: relative error %.2e", pass, err);
  }
  /* the factorization stays that of the values at the factor call: a solve after new values */
  chain_assemble(s, N, NULL, 1.0);
  for (int i = 0; i < N; ++i) b[i] = i == N - 1 ? 1.0 : 0.0;
  CHECK(mf_sparse_solve(s, 1, b, N) == 0, "refactor: solve with the held factorization");
  double u = 0.0, err = 0.0;
  for (int j = 0; j < N; ++j) {
    u += 1.0 / k[j];
    err = fmax(err, fabs(b[j] - u) / u);
  }
  CHECK(err < 1e-12, "refactor: the held factorization is the last one's (error %.2e)", err);
  mf_sparse_destroy(&s);
}

/* A = Q^T L D L^T Q, D = diag(2, -1, 3, -4), L unit lower triangular, Q a permutation: two
 * negative eigenvalues (Sylvester). One dense 4 x 4 element. */
static void test_inertia_sylvester(void) {
  static const double D[4] = {2, -1, 3, -4};
  static const double Lw[4][4] = {{1, 0, 0, 0}, {0.5, 1, 0, 0}, {-0.3, 0.7, 1, 0}, {0.2, -0.6, 0.4, 1}};
  static const int perm[4] = {2, 0, 3, 1};
  double M[16], A[16];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k) sum += Lw[i][k] * D[k] * Lw[j][k];
      M[i * 4 + j] = sum;
    }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) A[i * 4 + j] = M[perm[i] * 4 + perm[j]];
  int ptr[1] = {0}, len[1] = {4}, dof[4] = {0, 1, 2, 3};
  mf_sparse *s = NULL;
  CHECK(mf_sparse_create_pattern(4, 1, ptr, len, dof, MF_SPARSE_LDL, "test 4x4", &s) == 0, "sylvester: pattern");
  if (!s) return;
  CHECK(mf_sparse_nnz(s) == 10, "sylvester: 10 upper entries (got %ld)", mf_sparse_nnz(s));
  mf_sparse_zero(s);
  mf_sparse_add_element(s, 0, A, 4);
  CHECK(mf_sparse_factor(s, 0.0) == 0, "sylvester: factor");
  int neg = -9, zero = -9;
  mf_sparse_inertia(s, &neg, &zero);
  CHECK(neg == 2 && zero == 0, "sylvester: 2 negative, 0 zero pivots (got %d, %d)", neg, zero);
  /* A x = b for a known x */
  double x[4] = {1.0, -2.0, 0.5, 3.0}, b[4];
  for (int i = 0; i < 4; ++i) {
    b[i] = 0.0;
    for (int j = 0; j < 4; ++j) b[i] += A[i * 4 + j] * x[j];
  }
  CHECK(mf_sparse_solve(s, 1, b, 4) == 0, "sylvester: solve");
  double err = 0.0;
  for (int i = 0; i < 4; ++i) err = fmax(err, fabs(b[i] - x[i]));
  CHECK(err < 1e-12, "sylvester: indefinite solve error %.2e", err);
  /* a shift beyond every row's Gershgorin radius makes A + shift I positive definite */
  double g = 0.0;
  for (int i = 0; i < 4; ++i) {
    double r = 0.0;
    for (int j = 0; j < 4; ++j) r += fabs(A[i * 4 + j]);
    g = fmax(g, r);
  }
  CHECK(mf_sparse_factor(s, g + 1.0) == 0, "sylvester: shifted factor");
  mf_sparse_inertia(s, &neg, &zero);
  CHECK(neg == 0 && zero == 0, "sylvester: A + %.3g I positive definite (got %d, %d)", g + 1.0, neg, zero);
  /* the same matrix entry by entry (either triangle) */
  mf_sparse_zero(s);
  int bad = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if ((i + j) % 2 ? i < j : i >= j) bad |= mf_sparse_add(s, i, j, A[i * 4 + j]);
  CHECK(bad == 0 && mf_sparse_factor(s, 0.0) == 0, "sylvester: mf_sparse_add of one triangle");
  mf_sparse_inertia(s, &neg, &zero);
  CHECK(neg == 2 && zero == 0, "sylvester: the same inertia from mf_sparse_add (got %d, %d)", neg, zero);
  mf_sparse_destroy(&s);
}

/* T = tridiag(-1, 2, -1) of order n (both ends clamped) has the eigenvalues
 * 2 - 2 cos(k pi / (n + 1)), k = 1..n: T - sigma I has as many negative pivots as eigenvalues
 * below sigma. */
static void test_inertia_spectrum(void) {
  enum { N = 60 };
  int ptr[N + 1], len[N + 1], dof[2 * (N + 1)];
  for (int i = 0; i <= N; ++i) {                       /* springs between nodes i and i + 1 of 0..N+1 */
    ptr[i] = 2 * i;
    len[i] = 2;
    dof[2 * i] = i - 1;
    dof[2 * i + 1] = i < N ? i : -1;
  }
  mf_sparse *s = NULL;
  CHECK(mf_sparse_create_pattern(N, N + 1, ptr, len, dof, MF_SPARSE_LDL, "test tridiag", &s) == 0, "spectrum: pattern");
  if (!s) return;
  mf_sparse_zero(s);
  for (int i = 0; i <= N; ++i) {
    double Ke[4] = {1, -1, -1, 1};
    mf_sparse_add_element(s, i, Ke, 2);
  }
  static const double sigmas[] = {0.001, 0.37, 1.1, 1.9, 2.5, 3.99, 4.5};
  for (size_t t = 0; t < sizeof sigmas / sizeof *sigmas; ++t) {
    double sg = sigmas[t];
    int want = 0;
    for (int k = 1; k <= N; ++k) want += 2.0 - 2.0 * cos(k * MF_PI / (N + 1)) < sg;
    int neg = -9, zero = -9;
    CHECK(mf_sparse_factor(s, -sg) == 0, "spectrum: factor at sigma %g", sg);
    mf_sparse_inertia(s, &neg, &zero);
    CHECK(neg == want && zero == 0, "spectrum: sigma %g: %d negative pivots (want %d), %d zero", sg, neg, want, zero);
  }
  mf_sparse_destroy(&s);
}

/* Singular matrices: the factorization runs, reports zero pivots, and a solve is refused. */
static void test_singular(void) {
  enum { N = 12 };
  /* a free-free chain: the rigid translation is in its null space (pivots exactly 0 in any
   * elimination order of a path: integer arithmetic) */
  int ptr[N], len[N], dof[2 * N];
  for (int i = 0; i < N - 1; ++i) {
    ptr[i] = 2 * i;
    len[i] = 2;
    dof[2 * i] = i;
    dof[2 * i + 1] = i + 1;
  }
  mf_sparse *s = NULL;
  CHECK(mf_sparse_create_pattern(N, N - 1, ptr, len, dof, MF_SPARSE_LDL, "test free chain", &s) == 0,
        "singular: pattern");
  if (!s) return;
  mf_sparse_zero(s);
  for (int i = 0; i < N - 1; ++i) {
    double Ke[4] = {1, -1, -1, 1};
    mf_sparse_add_element(s, i, Ke, 2);
  }
  double b[N];
  for (int i = 0; i < N; ++i) b[i] = 1.0;
  int neg = -9, zero = -9;
  CHECK(mf_sparse_factor(s, 0.0) == 0, "singular: a singular factorization is not an error of the factor call");
  mf_sparse_inertia(s, &neg, &zero);
  CHECK(zero >= 1 && neg == 0, "singular: free chain: %d zero pivots (want >= 1), %d negative", zero, neg);
  mf_error_clear();
  CHECK(mf_sparse_solve(s, 1, b, N) == MF_ERR_SOLVER, "singular: the solve is refused");
  CHECK(strstr(mf_error_last()->msg, "singular") && strstr(mf_error_last()->msg, "test free chain"),
        "singular: the message says what and why: '%s'", mf_error_last()->msg);
  CHECK(b[0] == 1.0 && b[N - 1] == 1.0, "singular: the right-hand side is left alone");
  /* the same pattern, a shift: regular again */
  CHECK(mf_sparse_factor(s, 1.0) == 0, "singular: shifted factor");
  mf_sparse_inertia(s, &neg, &zero);
  CHECK(neg == 0 && zero == 0, "singular: chain + I is positive definite (got %d, %d)", neg, zero);
  CHECK(mf_sparse_solve(s, 1, b, N) == 0, "singular: solve after the shift");
  /* a degree of freedom in the pattern that no value reaches: an exactly zero row */
  mf_sparse_zero(s);
  for (int i = 0; i < N - 1; ++i) {
    double c = i == 4 || i == 5 ? 0.0 : 1.0;           /* node 5 only in elements 4 and 5 */
    double Ke[4] = {c, -c, -c, c};
    mf_sparse_add_element(s, i, Ke, 2);
  }
  mf_sparse_add(s, 0, 0, 1.0);                         /* clamp both remaining pieces */
  mf_sparse_add(s, N - 1, N - 1, 1.0);
  CHECK(mf_sparse_factor(s, 0.0) == 0, "singular: zero row: factor");
  mf_sparse_inertia(s, &neg, &zero);
  CHECK(zero >= 1, "singular: zero row: %d zero pivots (want >= 1)", zero);
  CHECK(mf_sparse_solve(s, 1, b, N) == MF_ERR_SOLVER, "singular: zero row: solve refused");
  /* a non-finite entry counts as a zero pivot */
  chain_assemble(s, N - 1, NULL, 1.0);
  mf_sparse_add(s, 0, 0, 1.0);
  mf_sparse_add(s, 3, 3, NAN);
  CHECK(mf_sparse_factor(s, 0.0) == 0, "singular: NaN: factor");
  mf_sparse_inertia(s, &neg, &zero);
  CHECK(zero >= 1, "singular: a NaN entry gives a non-finite pivot (zero %d)", zero);
  mf_sparse_destroy(&s);
}

/* MF_SPARSE_SPD on a dense element large enough for CHOLMOD to go supernodal: A = m I + J
 * (J all ones) has A x = m x + (sum x) 1; A = J - I/2 is not positive definite. */
static void test_spd_dense(void) {
  enum { M = 240 };
  static int dof[M];
  static double Ke[M * M], b[M], x[M];
  int ptr[1] = {0}, len[1] = {M};
  for (int i = 0; i < M; ++i) dof[i] = M - 1 - i;
  mf_sparse *s = NULL;
  CHECK(mf_sparse_create_pattern(M, 1, ptr, len, dof, MF_SPARSE_SPD, "test dense", &s) == 0, "dense: pattern");
  if (!s) return;
  for (int i = 0; i < M * M; ++i) Ke[i] = 1.0;
  for (int i = 0; i < M; ++i) Ke[i * M + i] += M;
  mf_sparse_zero(s);
  mf_sparse_add_element(s, 0, Ke, M);
  double sum = 0.0;
  for (int i = 0; i < M; ++i) { x[i] = sin(0.3 * i); sum += x[i]; }
  for (int i = 0; i < M; ++i) b[i] = M * x[i] + sum;
  int neg = -9, zero = -9;
  CHECK(mf_sparse_factor(s, 0.0) == 0, "dense: factor");
  mf_sparse_inertia(s, &neg, &zero);
  CHECK(neg == 0 && zero == 0, "dense: positive definite (got %d, %d)", neg, zero);
  CHECK(mf_sparse_solve(s, 1, b, M) == 0, "dense: solve");
  double err = 0.0;
  for (int i = 0; i < M; ++i) err = fmax(err, fabs(b[i] - x[i]));
  CHECK(err < 1e-12, "dense: solve error %.2e", err);
  for (int i = 0; i < M; ++i) Ke[i * M + i] = 0.5;                    /* J - I/2 */
  mf_sparse_zero(s);
  mf_sparse_add_element(s, 0, Ke, M);
  CHECK(mf_sparse_factor(s, 0.0) == 0, "dense: indefinite factor");
  mf_sparse_inertia(s, &neg, &zero);
  CHECK(neg > 0 || zero > 0, "dense: J - I/2 is reported not positive definite (neg %d, zero %d)", neg, zero);
  CHECK(mf_sparse_solve(s, 1, b, M) != 0 || neg > 0, "dense: no solve with a failed LL^T");
  mf_sparse_destroy(&s);
}

/* the dense A = M I + J (J all ones) of test_spd_dense into s (one element over all M indices) */
static void dense_assemble(mf_sparse *s, int m, double *Ke) {
  for (int i = 0; i < m * m; ++i) Ke[i] = 1.0;
  for (int i = 0; i < m; ++i) Ke[i * m + i] += m;
  mf_sparse_zero(s);
  mf_sparse_add_element(s, 0, Ke, m);
}

/* MF_SPARSE_LLT_FIRST on the dense A = M I + J (large enough for the supernodal LL^T: about M/1.5
 * flops per nonzero of L): the eigenvalues are M (M - 1 times) and 2 M, so A - (M + 1/2) I has
 * exactly M - 1 negative eigenvalues, which the LDL^T after the failed LL^T must count; A - s I
 * solves to x from b = (M - s) x + (sum x) 1. */
static void test_llt_first_dense(void) {
  enum { M = 240 };
  static int dof[M];
  static double Ke[M * M], b[M], x[M];
  int ptr[1] = {0}, len[1] = {M};
  for (int i = 0; i < M; ++i) dof[i] = M - 1 - i;
  mf_sparse *s = NULL;
  CHECK(mf_sparse_create_pattern(M, 1, ptr, len, dof, MF_SPARSE_LLT_FIRST, "test dense", &s) == 0, "llt: pattern");
  if (!s) return;
  dense_assemble(s, M, Ke);
  double sum = 0.0;
  for (int i = 0; i < M; ++i) { x[i] = sin(0.3 * i); sum += x[i]; }
  const double shift[2] = {0.0, -(M + 0.5)};
  const int want_neg[2] = {0, M - 1};
  for (int c = 0; c < 2; ++c) {
    int neg = -9, zero = -9;
    mf_sparse_info in;
    CHECK(mf_sparse_factor(s, shift[c]) == 0, "llt: factor, shift %g", shift[c]);
    mf_sparse_inertia(s, &neg, &zero);
    mf_sparse_get_info(s, &in);
    CHECK(neg == want_neg[c] && zero == 0, "llt: shift %g: %d negative (want %d), %d zero pivots", shift[c], neg,
          want_neg[c], zero);
    CHECK(in.supernodal == (c == 0) && in.n_llt == 1 && in.n_llt_failed == c && in.n_ldl == c,
          "llt: shift %g: supernodal %d, %ld LL^T, %ld failed, %ld LDL^T", shift[c], in.supernodal, in.n_llt,
          in.n_llt_failed, in.n_ldl);
    for (int i = 0; i < M; ++i) b[i] = (M + shift[c]) * x[i] + sum;
    CHECK(mf_sparse_solve(s, 1, b, M) == 0, "llt: solve, shift %g", shift[c]);
    double err = 0.0;
    for (int i = 0; i < M; ++i) err = fmax(err, fabs(b[i] - x[i]));
    CHECK(err < 1e-10, "llt: shift %g: solve error %.2e", shift[c], err);
  }
  int pd = -1, neg = -9, zero = -9;
  CHECK(mf_sparse_factor_posdef(s, -(M + 0.5), &pd) == 0 && pd == 0, "llt: posdef: A - (M + 1/2) I is not (%d)", pd);
  mf_sparse_inertia(s, &neg, &zero);
  CHECK(neg == -1 && zero == -1 && mf_sparse_solve(s, 1, b, M) == MF_ERR_USAGE, "llt: nothing held after a failed LL^T");
  CHECK(mf_sparse_factor_posdef(s, 0.0, &pd) == 0 && pd == 1, "llt: posdef: A is (%d)", pd);
  mf_sparse_info in;
  mf_sparse_get_info(s, &in);
  printf("llt: dense %d x %d: nnz L %.0f, %.3g flops (%.0f per nonzero), CHOLMOD peak %.2f MB, ordering %d\n", M, M,
         in.lnz, in.flops, in.flops / in.lnz, in.peak_bytes / 1048576.0, in.ordering);
  CHECK(in.lnz == M * (M + 1) / 2 && in.flops > 0 && in.peak_bytes > 0, "llt: figures (nnz L %.0f)", in.lnz);
  mf_sparse_destroy(&s);
  CHECK(mf_sparse_create_pattern(M, 1, ptr, len, dof, MF_SPARSE_LLT_FIRST | MF_SPARSE_SPD, "x", &s) == MF_ERR_USAGE,
        "llt: not with MF_SPARSE_SPD");
}

/* LLT_FIRST: allocation failures at every point of the construction, the factorizations (LL^T,
 * the LDL^T after a failed one) and a solve: MF_ERR_MEMORY, no leak */
static void test_llt_alloc_failures(void) {
  enum { M = 240 };
  static int dof[M];
  static double Ke[M * M], b[M];
  int ptr[1] = {0}, len[1] = {M}, failures = 0, leaks = 0, k;
  for (int i = 0; i < M; ++i) dof[i] = i;
  for (k = 1; k < 400; ++k) {
    long live = mf_alloc_live();
    mf_sparse *s = NULL;
    mf_alloc_fail_after(k);
    int rc = mf_sparse_create_pattern(M, 1, ptr, len, dof, MF_SPARSE_LLT_FIRST, "test dense", &s);
    if (!rc) {
      dense_assemble(s, M, Ke);
      for (int i = 0; i < M; ++i) b[i] = 1.0;
      rc = mf_sparse_factor(s, 0.0);
      if (!rc) rc = mf_sparse_factor(s, -(M + 0.5));
      if (!rc) rc = mf_sparse_solve(s, 1, b, M);
    }
    mf_alloc_fail_after(0);
    mf_sparse_destroy(&s);
    if (rc == 0) break;
    failures += rc == MF_ERR_MEMORY;
    leaks += mf_alloc_live() != live;
  }
  CHECK(k > 1 && k < 400 && failures == k - 1 && leaks == 0, "llt alloc: %d of %d failures reported MF_ERR_MEMORY, %d leaks",
        failures, k - 1, leaks);
}

/* the scatter map: entries of indices outside the system and of the lower triangle are not stored */
static void test_scatter(void) {
  int ptr[2] = {0, 3}, len[2] = {3, 2}, dof[5] = {2, -1, 0, 0, 1};
  mf_sparse *s = NULL;
  CHECK(mf_sparse_create_pattern(3, 2, ptr, len, dof, MF_SPARSE_LDL, "test scatter", &s) == 0, "scatter: pattern");
  if (!s) return;
  const int *Ap, *Ai;
  mf_sparse_pattern(s, &Ap, &Ai);
  /* element 0 couples {2, 0}, element 1 {0, 1}: upper entries (0,0) (1,1) (0,1) (2,2) (0,2) */
  CHECK(Ap[0] == 0 && Ap[1] == 1 && Ap[2] == 3 && Ap[3] == 5, "scatter: column pointers %d %d %d %d", Ap[0], Ap[1],
        Ap[2], Ap[3]);
  CHECK(Ai[0] == 0 && Ai[1] == 0 && Ai[2] == 1 && Ai[3] == 0 && Ai[4] == 2, "scatter: sorted rows");
  double K0[9] = {4, 9, 1, 9, 9, 9, 1, 9, 5};          /* the 9s belong to the clamped index */
  double K1[4] = {3, -1, -1, 2};
  mf_sparse_zero(s);
  mf_sparse_add_element(s, 0, K0, 3);
  mf_sparse_add_element(s, 1, K1, 2);
  const double *x = mf_sparse_values(s);
  CHECK(x[0] == 8 && x[1] == -1 && x[2] == 2 && x[3] == 1 && x[4] == 4, "scatter: values %g %g %g %g %g", x[0], x[1],
        x[2], x[3], x[4]);
  CHECK(mf_sparse_add(s, 1, 2, 1.0) == MF_ERR_USAGE, "scatter: (1, 2) is not in the pattern");
  mf_sparse_destroy(&s);
  int bad[2] = {0, 3};
  CHECK(mf_sparse_create_pattern(3, 1, ptr, len, bad, MF_SPARSE_LDL, "bad", &s) == MF_ERR_USAGE && !s,
        "scatter: an index >= n is refused");
}

/* allocation failures at every point of the construction: an error, no leak */
static void test_alloc_failures(void) {
  int failures = 0, leaks = 0, k;
  for (k = 1; k < 200; ++k) {
    long live = mf_alloc_live();
    mf_sparse *s = NULL;
    mf_alloc_fail_after(k);
    int rc = chain(30, MF_SPARSE_LDL, &s);
    mf_alloc_fail_after(0);
    if (rc == 0) {
      mf_sparse_destroy(&s);
      break;
    }
    failures += rc == MF_ERR_MEMORY && s == NULL;
    leaks += mf_alloc_live() != live;
  }
  CHECK(k > 1 && failures == k - 1 && leaks == 0, "alloc: %d of %d failures reported MF_ERR_MEMORY, %d leaks", failures,
        k - 1, leaks);
}

int main(void) {
  test_laplacian(MF_SPARSE_LDL, "LDL");
  test_laplacian(MF_SPARSE_SPD, "SPD");
  test_laplacian(MF_SPARSE_LDL | MF_SPARSE_NO_MAP, "LDL, no map");
  test_refactor();
  test_inertia_sylvester();
  test_inertia_spectrum();
  test_singular();
  test_spd_dense();
  test_laplacian(MF_SPARSE_LLT_FIRST, "LLT_FIRST (small: simplicial)");
  test_llt_first_dense();
  test_llt_alloc_failures();
  test_scatter();
  test_alloc_failures();
  return TEST_DONE();
}
