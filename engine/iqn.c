/* IQN-ILS: the interface quasi-Newton method with an approximation of the inverse Jacobian from
 * a least-squares model (Degroote, Bathe and Vierendeels, Comput. Struct. 87 (2009) 793-801), the
 * accelerator of partitioned fluid-structure codes, for the staggered field-mechanics schemes.
 *
 * A fixed point x = G(x) of n unknowns, iterates x_k, x~_k = G(x_k), residuals r_k = x~_k - x_k.
 * The differences V = [r_k - r_{k-1}, ...] and W = [x~_k - x~_{k-1}, ...] are secants of the map;
 * the step solves min |V c + r_k| and takes x_{k+1} = x~_k + W c (the Newton step of r = 0 with the
 * Jacobian the secants fit). Columns of the last `reuse` solves that added any are kept
 * (IQN-ILS(q)): a continuation's neighbouring load steps share most of the Jacobian. Columns nearly dependent
 * on newer ones are filtered out of the QR factorization (newest first).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_linalg.h"
#include "mf_core.h"

#include <limits.h>
#include <math.h>
#include <string.h>

#define IQN_FILTER 1e-2   /* a column is dropped when less than this fraction of it is new to the newer ones */

struct mf_iqn {
  int n, max_cols, reuse;
  int ncols;                /* columns held, newest first */
  int *solve;               /* [max_cols] the solve each column came from (0 this one, 1 the last, ...) */
  double *V, *W;            /* [n max_cols] column-major: residual and image differences */
  double *rp, *xtp;         /* [n] the last residual and image of this solve */
  double *r;                /* [n] the residual of this iterate */
  int have_prev;
  int pushed;               /* this solve added columns */
  /* workspace of the least squares */
  double *Q, *R, *c;        /* [n max_cols], [max_cols^2], [max_cols] */
  int *used;                /* [max_cols] the columns the QR kept */
};

int mf_iqn_create(int n, int max_cols, int reuse, mf_iqn **out) {
  int err = 0;
  mf_iqn *q = NULL;
  MF_CHECK(out && n > 0 && max_cols > 0 && reuse >= 0, MF_ERR_USAGE, "mf_iqn_create: bad arguments");
  MF_MALLOC_GOTO(q, 1, mf_iqn);                  /* zeroed */
  q->n = n; q->max_cols = max_cols; q->reuse = reuse;
  size_t nm = (size_t)n * (size_t)max_cols;
  MF_MALLOC_GOTO(q->solve, max_cols, int);
  MF_MALLOC_GOTO(q->V, nm, double);
  MF_MALLOC_GOTO(q->W, nm, double);
  MF_MALLOC_GOTO(q->Q, nm, double);
  MF_MALLOC_GOTO(q->rp, n, double);
  MF_MALLOC_GOTO(q->xtp, n, double);
  MF_MALLOC_GOTO(q->r, n, double);
  MF_MALLOC_GOTO(q->R, (size_t)max_cols * (size_t)max_cols, double);
  MF_MALLOC_GOTO(q->c, max_cols, double);
  MF_MALLOC_GOTO(q->used, max_cols, int);
  *out = q;
  q = NULL;
done:
  mf_iqn_destroy(&q);
  return err;
}

void mf_iqn_destroy(mf_iqn **q) {
  if (!q || !*q) return;
  mf_iqn *s = *q;
  mf_free(s->solve); mf_free(s->V); mf_free(s->W); mf_free(s->Q); mf_free(s->rp); mf_free(s->xtp); mf_free(s->r);
  mf_free(s->R); mf_free(s->c); mf_free(s->used);
  mf_free(s);
  *q = NULL;
}

void mf_iqn_reset(mf_iqn *q) {
  if (!q) return;
  q->ncols = 0;
  q->have_prev = q->pushed = 0;
}

/* keep the columns whose solve is in [lo, hi) (in order, newest first) */
static void keep_solves(mf_iqn *q, int lo, int hi) {
  int k = 0;
  size_t n = (size_t)q->n;
  for (int j = 0; j < q->ncols; ++j) {
    if (q->solve[j] < lo || q->solve[j] >= hi) continue;
    if (k != j) {
      memcpy(q->V + n * k, q->V + n * j, n * sizeof *q->V);
      memcpy(q->W + n * k, q->W + n * j, n * sizeof *q->W);
      q->solve[k] = q->solve[j];
    }
    ++k;
  }
  q->ncols = k;
}

void mf_iqn_begin(mf_iqn *q, int last_converged) {
  if (!q) return;
  if (!last_converged) keep_solves(q, 1, INT_MAX);         /* a failed solve's secants are not trusted */
  else if (q->pushed) {                                    /* a solve that learnt nothing new does not age them */
    for (int j = 0; j < q->ncols; ++j) q->solve[j]++;
    keep_solves(q, 1, q->reuse + 1);                       /* the last `reuse` solves */
  }
  q->have_prev = q->pushed = 0;
}

void mf_iqn_restart(mf_iqn *q) {
  if (q) q->ncols = 0;                             /* the last iterate's residual and image stay */
}

/* a new column (newest first; the oldest dropped when full) */
static void push_column(mf_iqn *q, const double *r, const double *xt) {
  size_t n = (size_t)q->n;
  int m = q->ncols < q->max_cols ? q->ncols + 1 : q->max_cols;
  memmove(q->V + n, q->V, n * (size_t)(m - 1) * sizeof *q->V);
  memmove(q->W + n, q->W, n * (size_t)(m - 1) * sizeof *q->W);
  memmove(q->solve + 1, q->solve, (size_t)(m - 1) * sizeof *q->solve);
  for (size_t i = 0; i < n; ++i) {
    q->V[i] = r[i] - q->rp[i];
    q->W[i] = xt[i] - q->xtp[i];
  }
  q->solve[0] = 0;
  q->ncols = m;
  q->pushed = 1;
}

/* the least squares min |V c + r| by modified Gram-Schmidt over the kept columns; returns their
 * count (c [ncols] zero at the dropped ones) */
static int least_squares(mf_iqn *q, const double *r) {
  size_t n = (size_t)q->n;
  int m = 0, M = q->max_cols;
  for (int j = 0; j < q->ncols; ++j) {
    double *qj = q->Q + n * m;
    const double *v = q->V + n * j;
    double nv = 0.0;
    memcpy(qj, v, n * sizeof *qj);
    for (size_t i = 0; i < n; ++i) nv += v[i] * v[i];
    nv = sqrt(nv);
    if (!(nv > 0)) continue;
    for (int k = 0; k < m; ++k) {                  /* q_j -= (q_k . q_j) q_k */
      const double *qk = q->Q + n * k;
      double d = 0.0;
      for (size_t i = 0; i < n; ++i) d += qk[i] * qj[i];
      q->R[M * k + m] = d;
      for (size_t i = 0; i < n; ++i) qj[i] -= d * qk[i];
    }
    double nq = 0.0;
    for (size_t i = 0; i < n; ++i) nq += qj[i] * qj[i];
    nq = sqrt(nq);
    if (nq < IQN_FILTER * nv) continue;            /* nearly dependent: filtered */
    for (size_t i = 0; i < n; ++i) qj[i] /= nq;
    q->R[M * m + m] = nq;
    q->used[m++] = j;
  }
  /* R c' = -Q^T r, back substitution; c' over the kept columns */
  double *cc = q->c;
  for (int k = 0; k < m; ++k) {
    const double *qk = q->Q + n * k;
    double d = 0.0;
    for (size_t i = 0; i < n; ++i) d += qk[i] * r[i];
    cc[k] = -d;
  }
  for (int k = m - 1; k >= 0; --k) {
    for (int l = k + 1; l < m; ++l) cc[k] -= q->R[M * k + l] * cc[l];
    cc[k] /= q->R[M * k + k];
  }
  return m;
}

int mf_iqn_step(mf_iqn *q, double *x, const double *xt, double omega) {
  MF_CHECK(q && x && xt, MF_ERR_USAGE, "mf_iqn_step: NULL argument");
  size_t n = (size_t)q->n;
  for (size_t i = 0; i < n; ++i) q->r[i] = xt[i] - x[i];
  if (q->have_prev) push_column(q, q->r, xt);
  memcpy(q->rp, q->r, n * sizeof *q->r);
  memcpy(q->xtp, xt, n * sizeof *xt);
  q->have_prev = 1;
  if (q->ncols == 0) {                             /* no secant yet: relaxation */
    for (size_t i = 0; i < n; ++i) x[i] += omega * q->rp[i];
    return 0;
  }
  int m = least_squares(q, q->rp);
  memcpy(x, xt, n * sizeof *x);
  for (int k = 0; k < m; ++k) {
    const double *w = q->W + n * (size_t)q->used[k];
    for (size_t i = 0; i < n; ++i) x[i] += q->c[k] * w[i];
  }
  return 0;
}

int mf_iqn_columns(const mf_iqn *q) { return q ? q->ncols : 0; }
