/* The least-squares quasi-Newton of the staggered schemes (engine/iqn.c) on affine fixed points
 * x = A x + b whose answer is known, x* = (I - A)^-1 b:
 * - A with eigenvalues on both sides of 1 (1.6 and -1.3 among them): plain iteration diverges and
 *   no single relaxation factor (Aitken's) contracts every mode, IQN-ILS converges; on an affine
 *   map it is GMRES in disguise (Haelterman et al. 2010), so within n + 1 iterations;
 * - a continuation of such solves (b changing): the columns of the last solves make the next one
 *   converge in a few iterations; a failed solve's columns are dropped;
 * - allocation failures reported, nothing leaked.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <string.h>

#include "mf_core.h"
#include "mf_linalg.h"
#include "test_util.h"

#define N 12

/* A = Q diag(lambda) Q^T with Q a product of Householder reflections (symmetric, known spectrum) */
static void make_map(double A[N][N]) {
  static const double lambda[N] = {1.6, -1.3, 0.9, 0.5, -0.4, 0.2, 0.0, 0.7, -0.8, 0.95, 0.3, 1.2};
  double Q[N][N], v[N], nv = 0.0;
  for (int i = 0; i < N; ++i) { v[i] = sin(1.0 + 2.3 * i); nv += v[i] * v[i]; }
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) Q[i][j] = (i == j) - 2.0 * v[i] * v[j] / nv;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      A[i][j] = 0.0;
      for (int k = 0; k < N; ++k) A[i][j] += Q[i][k] * lambda[k] * Q[j][k];
    }
}

static void apply(double A[N][N], const double *b, const double *x, double *y) {
  for (int i = 0; i < N; ++i) {
    y[i] = b[i];
    for (int j = 0; j < N; ++j) y[i] += A[i][j] * x[j];
  }
}

/* x* = (I - A)^-1 b */
static void exact(double A[N][N], const double *b, double *xs) {
  double M[N * N];
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) M[N * i + j] = (i == j) - A[i][j];
  memcpy(xs, b, N * sizeof *xs);
  mf_dense_solve(N, M, xs);
}

static double dist(const double *a, const double *b) {
  double d = 0.0, s = 0.0;
  for (int i = 0; i < N; ++i) { d += (a[i] - b[i]) * (a[i] - b[i]); s += b[i] * b[i]; }
  return sqrt(d / s);
}

/* iterate from x until |G(x) - x| <= tol |G(x)|; the iterations, or -1 past maxit */
static int solve(mf_iqn *q, double A[N][N], const double *b, double *x, double tol, int maxit) {
  double xt[N];
  for (int k = 1; k <= maxit; ++k) {
    apply(A, b, x, xt);
    double r = 0.0, s = 0.0;
    for (int i = 0; i < N; ++i) { r += (xt[i] - x[i]) * (xt[i] - x[i]); s += xt[i] * xt[i]; }
    if (sqrt(r) <= tol * sqrt(s)) { memcpy(x, xt, sizeof xt); return k; }
    if (q) mf_iqn_step(q, x, xt, 0.5);
    else {
      static double rp[N], omega;                  /* Aitken's relaxation, the reference */
      double rr[N];
      for (int i = 0; i < N; ++i) rr[i] = xt[i] - x[i];
      omega = k == 1 ? 0.5 : mf_aitken(rr, rp, N, omega, -10.0, 10.0);
      for (int i = 0; i < N; ++i) x[i] += omega * rr[i];
      memcpy(rp, rr, sizeof rr);
    }
  }
  return -1;
}

static void test_both_sides_of_one(void) {
  double A[N][N], b[N], x[N], xs[N];
  make_map(A);
  for (int i = 0; i < N; ++i) b[i] = cos(0.7 * i);
  exact(A, b, xs);
  memset(x, 0, sizeof x);
  int ka = solve(NULL, A, b, x, 1e-10, 500);
  CHECK(ka < 0, "Aitken's single factor cannot contract modes at 1.6 and -1.3 (converged in %d)", ka);
  mf_iqn *q = NULL;
  CHECK(mf_iqn_create(N, 2 * N, 2, &q) == 0, "create");
  memset(x, 0, sizeof x);
  int k = solve(q, A, b, x, 1e-10, 100);
  /* GMRES on I - A: the exact answer after at most n + 1 residuals; two of slack for rounding */
  CHECK(k > 0 && k <= N + 3, "IQN-ILS: %d iterations (expected <= n + 3 = %d)", k, N + 3);
  CHECK(dist(x, xs) < 1e-9, "IQN-ILS: |x - x*| / |x*| = %.2e (expected < 1e-9)", dist(x, xs));
  mf_iqn_destroy(&q);
  CHECK(q == NULL, "destroy clears the handle");
}

static void test_reuse(void) {
  double A[N][N], b[N], x[N], xs[N];
  make_map(A);
  mf_iqn *q = NULL, *q0 = NULL;
  mf_iqn_create(N, 3 * N, 3, &q);
  mf_iqn_create(N, 3 * N, 0, &q0);
  memset(x, 0, sizeof x);
  int first = 0, later = 0, later0 = 0, bad = 0;
  double x0[N];
  memset(x0, 0, sizeof x0);
  for (int step = 0; step < 5; ++step) {           /* a continuation: b grows, the last answer the start */
    for (int i = 0; i < N; ++i) b[i] = (1.0 + 0.3 * step) * cos(0.7 * i) + 0.1 * step * sin(i);
    exact(A, b, xs);
    mf_iqn_begin(q, 1);
    mf_iqn_begin(q0, 1);
    int k = solve(q, A, b, x, 1e-10, 100), k0 = solve(q0, A, b, x0, 1e-10, 100);
    bad += k < 0 || k0 < 0 || dist(x, xs) > 1e-9 || dist(x0, xs) > 1e-9;
    printf("continuation step %d: %d iterations with the kept columns, %d without\n", step, k, k0);
    if (step == 0) first = k;
    else { later += k; later0 += k0; }
  }
  CHECK(bad == 0, "continuation: %d solves missed x*", bad);
  /* the Jacobian is the same at every step: once learnt, one secant step solves the next */
  CHECK(later <= 4 * 3, "with the last solves' columns: %d iterations over 4 later solves (first %d; expected <= 3 each)",
        later, first);
  CHECK(later0 > 2 * later, "without them: %d iterations (expected more than twice %d)", later0, later);

  int held = mf_iqn_columns(q);
  mf_iqn_begin(q, 1);                              /* a solve that fails after two iterations */
  solve(q, A, b, x, 0.0, 3);
  CHECK(mf_iqn_columns(q) == held + 2 || mf_iqn_columns(q) == 3 * N, "the failed solve's columns held meanwhile: %d (had %d)",
        mf_iqn_columns(q), held);
  mf_iqn_begin(q, 0);
  CHECK(mf_iqn_columns(q) <= held, "a failed solve's columns dropped: %d held (had %d before it)", mf_iqn_columns(q), held);
  mf_iqn_reset(q);
  CHECK(mf_iqn_columns(q) == 0, "reset forgets every column");
  mf_iqn_destroy(&q);
  mf_iqn_destroy(&q0);
}

static void test_alloc_failures(void) {
  int failures = 0, leaks = 0, k;
  size_t live = mf_alloc_live();
  for (k = 1; k < 40; ++k) {
    mf_iqn *q = NULL;
    mf_alloc_fail_after(k);
    int rc = mf_iqn_create(N, N, 1, &q);
    mf_alloc_fail_after(0);
    if (rc == 0) { mf_iqn_destroy(&q); break; }
    failures += rc == MF_ERR_MEMORY && q == NULL;
    leaks += mf_alloc_live() != live;
  }
  CHECK(k > 1 && failures == k - 1 && leaks == 0, "alloc: %d of %d failures reported, %d leaks", failures, k - 1, leaks);
}

int main(void) {
  test_both_sides_of_one();
  test_reuse();
  test_alloc_failures();
  return TEST_DONE();
}
