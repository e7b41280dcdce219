/* Banded LDL^T and small dense kernels (CSparse-sized functions, one job each).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_linalg.h"
#include "mf_core.h"

#include <math.h>
#include <string.h>

int mf_band_create(int n, int b, mf_band *m) {
  if (b > n - 1) b = n > 0 ? n - 1 : 0;
  m->n = n;
  m->b = b;
  m->a = (double *)mf_calloc((size_t)n * (size_t)(b + 1), sizeof(double));
  MF_CHECK(m->a != NULL, MF_ERR_MEMORY, "out of memory for a band matrix n=%d b=%d", n, b);
  return 0;
}

void mf_band_free(mf_band *m) {
  mf_free(m->a);
  m->a = NULL;
  m->n = m->b = 0;
}

void mf_band_zero(mf_band *m) { memset(m->a, 0, (size_t)m->n * (size_t)(m->b + 1) * sizeof(double)); }

void mf_band_add(mf_band *m, int i, int j, double v) {
  if (i < j) { int t = i; i = j; j = t; }
  m->a[i * (m->b + 1) + (i - j)] += v;
}

double mf_band_get(const mf_band *m, int i, int j) {
  if (i < j) { int t = i; i = j; j = t; }
  if (i - j > m->b) return 0.0;
  return m->a[i * (m->b + 1) + (i - j)];
}

/* L(i,j) stored at f[i*(b+1)+(i-j)] for j<i, D(i) at f[i*(b+1)] */
int mf_band_ldlt(const mf_band *A, double shift, mf_band *f) {
  int n = A->n, b = A->b, w = b + 1, neg = 0;
  memcpy(f->a, A->a, (size_t)n * (size_t)w * sizeof(double));
  for (int i = 0; i < n; ++i) f->a[i * w] += shift;
  for (int j = 0; j < n; ++j) {
    double d = f->a[j * w];
    for (int k = (j - b > 0 ? j - b : 0); k < j; ++k) {
      double l = f->a[j * w + (j - k)];
      d -= l * l * f->a[k * w];                       /* D_j = A_jj - sum L_jk^2 D_k */
    }
    if (d == 0.0 || !isfinite(d)) return -1;
    f->a[j * w] = d;
    if (d < 0) ++neg;
    int iend = j + b < n - 1 ? j + b : n - 1;
    for (int i = j + 1; i <= iend; ++i) {
      double s = f->a[i * w + (i - j)];
      int k0 = i - b > 0 ? i - b : 0;
      for (int k = k0; k < j; ++k)
        s -= f->a[i * w + (i - k)] * f->a[j * w + (j - k)] * f->a[k * w];  /* L_ij D_j = A_ij - sum L_ik L_jk D_k */
      f->a[i * w + (i - j)] = s / d;
    }
  }
  return neg;
}

void mf_band_ldlt_solve(const mf_band *f, double *x) {
  int n = f->n, b = f->b, w = b + 1;
  for (int i = 0; i < n; ++i)                          /* L y = x */
    for (int k = (i - b > 0 ? i - b : 0); k < i; ++k) x[i] -= f->a[i * w + (i - k)] * x[k];
  for (int i = 0; i < n; ++i) x[i] /= f->a[i * w];     /* D z = y */
  for (int i = n - 1; i >= 0; --i) {                   /* L^T x = z */
    int kend = i + b < n - 1 ? i + b : n - 1;
    for (int k = i + 1; k <= kend; ++k) x[i] -= f->a[k * w + (k - i)] * x[k];
  }
}

void mf_band_gershgorin(const mf_band *A, double *lo, double *hi) {
  int n = A->n;
  *lo = INFINITY;
  *hi = -INFINITY;
  for (int i = 0; i < n; ++i) {
    double r = 0.0;
    int j0 = i - A->b > 0 ? i - A->b : 0, j1 = i + A->b < n - 1 ? i + A->b : n - 1;
    for (int j = j0; j <= j1; ++j)
      if (j != i) r += fabs(mf_band_get(A, i, j));
    double d = mf_band_get(A, i, i);
    if (d - r < *lo) *lo = d - r;
    if (d + r > *hi) *hi = d + r;
  }
  if (n == 0) *lo = *hi = 0.0;
}

int mf_sym_eigen(int n, double *a, double *w) {
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0.0, diag = 0.0;
    for (int i = 0; i < n; ++i) {
      diag += a[i * n + i] * a[i * n + i];
      for (int j = i + 1; j < n; ++j) off += a[i * n + j] * a[i * n + j];
    }
    if (off <= 1e-30 * (diag + 1e-300)) break;
    for (int p = 0; p < n; ++p)
      for (int q = p + 1; q < n; ++q) {
        double apq = a[p * n + q];
        if (apq == 0.0) continue;
        double theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
        double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
        double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < n; ++k) {                  /* A <- J^T A J */
          double akp = a[k * n + p], akq = a[k * n + q];
          a[k * n + p] = c * akp - s * akq;
          a[k * n + q] = s * akp + c * akq;
        }
        for (int k = 0; k < n; ++k) {
          double apk = a[p * n + k], aqk = a[q * n + k];
          a[p * n + k] = c * apk - s * aqk;
          a[q * n + k] = s * apk + c * aqk;
        }
      }
  }
  for (int i = 0; i < n; ++i) w[i] = a[i * n + i];
  for (int i = 1; i < n; ++i)                          /* insertion sort, ascending */
    for (int j = i; j > 0 && w[j] < w[j - 1]; --j) { double t = w[j]; w[j] = w[j - 1]; w[j - 1] = t; }
  return 0;
}

int mf_dense_solve(int n, double *A, double *b) {
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (fabs(A[i * n + k]) > fabs(A[p * n + k])) p = i;
    if (A[p * n + k] == 0.0) return -1;
    if (p != k) {
      for (int j = 0; j < n; ++j) { double t = A[k * n + j]; A[k * n + j] = A[p * n + j]; A[p * n + j] = t; }
      double t = b[k]; b[k] = b[p]; b[p] = t;
    }
    for (int i = k + 1; i < n; ++i) {
      double l = A[i * n + k] / A[k * n + k];
      for (int j = k; j < n; ++j) A[i * n + j] -= l * A[k * n + j];
      b[i] -= l * b[k];
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    for (int j = i + 1; j < n; ++j) b[i] -= A[i * n + j] * b[j];
    b[i] /= A[i * n + i];
  }
  return 0;
}

double mf_aitken(const double *r, const double *rp, int n, double omega, double lo, double hi) {
  double num = 0.0, den = 0.0;
  for (int i = 0; i < n; ++i) {
    double d = r[i] - rp[i];
    num += rp[i] * d;
    den += d * d;
  }
  if (den > 0) omega = -omega * num / den;
  return fmin(hi, fmax(lo, omega));
}
