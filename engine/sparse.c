/* The sparse symmetric kernel on CHOLMOD (sparse.h): pattern, scatter, LDL^T (or a supernodal
 * LL^T first), inertia, solves.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "sparse.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <suitesparse/cholmod.h>

struct mf_sparse {
  int n;
  int options;               /* MF_SPARSE_* */
  char name[64];
  cholmod_common cc;         /* this matrix's own CHOLMOD state */
  int cc_started;
  cholmod_sparse *A;         /* upper triangle, sorted, packed */
  cholmod_factor *L;         /* symbolic after create; numeric after a factorization (LLT_FIRST: the supernodal LL^T) */
  cholmod_factor *Lldl;      /* LLT_FIRST: the simplicial LDL^T of the same ordering (NULL otherwise) */
  cholmod_factor *cur;       /* the factor the last factorization is in (NULL: none) */
  double lnz, fl;            /* of the chosen ordering (CHOLMOD's analysis) */
  int ordering;              /* CHOLMOD_AMD, ... chosen */
  long n_llt, n_llt_failed, n_ldl;
  int n_elem;
  int *elen;                 /* [n_elem] element lengths */
  size_t *moff;              /* [n_elem + 1] start of element e's elen[e]^2 slots in map */
  int *map;                  /* slot in A->x of each element entry (a, b), or -1 (NULL: MF_SPARSE_NO_MAP) */
  int factored;              /* L holds a numeric factorization */
  int n_neg, n_zero, first_zero;
  cholmod_dense *X, *Y, *E;  /* solve result and workspace, reused from solve to solve */
};

static int cmp_int(const void *a, const void *b) {
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

/* entries (with duplicates) per column of the upper triangle into cnt [n]; their total */
static long count_columns(int n_elem, const int *ptr, const int *len, const int *dof, int *cnt) {
  long tot = 0;
  for (int e = 0; e < n_elem; ++e) {
    const int *d = dof + ptr[e];
    for (int a = 0; a < len[e]; ++a)
      for (int b = 0; b < len[e]; ++b)
        if (d[a] >= 0 && d[b] >= 0 && d[a] <= d[b]) { cnt[d[b]]++; tot++; }
  }
  return tot;
}

/* rows of each column (colp [n + 1]), sorted and unique: cnt [n] := unique count; total */
static long column_rows(int n, int n_elem, const int *ptr, const int *len, const int *dof, const int *colp,
                        int *rows, int *fill, int *cnt) {
  for (int e = 0; e < n_elem; ++e) {
    const int *d = dof + ptr[e];
    for (int a = 0; a < len[e]; ++a)
      for (int b = 0; b < len[e]; ++b)
        if (d[a] >= 0 && d[b] >= 0 && d[a] <= d[b]) rows[colp[d[b]] + fill[d[b]]++] = d[a];
  }
  long nnz = 0;
  for (int j = 0; j < n; ++j) {
    int *r = rows + colp[j], m = fill[j], k = 0;
    qsort(r, (size_t)m, sizeof *r, cmp_int);
    for (int i = 0; i < m; ++i)
      if (k == 0 || r[i] != r[k - 1]) r[k++] = r[i];
    cnt[j] = k;
    nnz += k;
  }
  return nnz;
}

/* the upper-triangle pattern into s->A */
static int build_pattern(mf_sparse *s, int n_elem, const int *ptr, const int *len, const int *dof) {
  int err = 0, n = s->n;
  int *cnt = NULL, *colp = NULL, *rows = NULL, *fill = NULL;
  MF_MALLOC_GOTO(cnt, n + 1, int);
  long tot = count_columns(n_elem, ptr, len, dof, cnt);
  MF_CHECK_GOTO(tot < 2000000000L, MF_ERR_INPUT, "%s too large (%ld entries)", s->name, tot);
  MF_MALLOC_GOTO(colp, n + 1, int);
  for (int j = 0, at = 0; j < n; ++j) { colp[j] = at; at += cnt[j]; }
  colp[n] = (int)tot;
  MF_MALLOC_GOTO(rows, tot, int);
  MF_MALLOC_GOTO(fill, n, int);
  long nnz = column_rows(n, n_elem, ptr, len, dof, colp, rows, fill, cnt);
  s->A = cholmod_allocate_sparse((size_t)n, (size_t)n, (size_t)nnz, 1, 1, 1, CHOLMOD_REAL, &s->cc);
  MF_CHECK_GOTO(s->A != NULL, MF_ERR_MEMORY, "out of memory for the %s (%ld entries)", s->name, nnz);
  int *Ap = s->A->p, *Ai = s->A->i;
  long pos = 0;
  for (int j = 0; j < n; ++j) {
    Ap[j] = (int)pos;
    memcpy(Ai + pos, rows + colp[j], (size_t)cnt[j] * sizeof(int));
    pos += cnt[j];
  }
  Ap[n] = (int)pos;
  memset(s->A->x, 0, (size_t)pos * sizeof(double));
done:
  mf_free(cnt);
  mf_free(colp);
  mf_free(rows);
  mf_free(fill);
  return err;
}

/* slot of (i, j), i <= j, in the upper triangle, or -1 */
static int find_slot(const mf_sparse *s, int i, int j) {
  const int *Ap = s->A->p, *Ai = s->A->i;
  int lo = Ap[j], hi = Ap[j + 1] - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2;
    if (Ai[mid] < i) lo = mid + 1;
    else if (Ai[mid] > i) hi = mid - 1;
    else return mid;
  }
  return -1;
}

/* the scatter map: element entry (a, b) -> slot, -1 off the upper triangle or the system */
static int build_map(mf_sparse *s, const int *ptr, const int *len, const int *dof) {
  int err = 0;
  MF_MALLOC_GOTO(s->elen, s->n_elem, int);
  MF_MALLOC_GOTO(s->moff, (size_t)s->n_elem + 1, size_t);
  for (int e = 0; e < s->n_elem; ++e) {
    s->elen[e] = len[e];
    s->moff[e + 1] = s->moff[e] + (size_t)len[e] * (size_t)len[e];
  }
  MF_MALLOC_GOTO(s->map, s->moff[s->n_elem], int);
  for (int e = 0; e < s->n_elem; ++e) {
    const int *d = dof + ptr[e];
    int *map = s->map + s->moff[e];
    for (int a = 0; a < len[e]; ++a)
      for (int b = 0; b < len[e]; ++b) {
        int at = -1;
        if (d[a] >= 0 && d[b] >= 0 && d[a] <= d[b]) {
          at = find_slot(s, d[a], d[b]);
          MF_CHECK_GOTO(at >= 0, MF_ERR_INTERNAL, "%s: entry (%d, %d) missing from the pattern", s->name, d[a], d[b]);
        }
        map[a * len[e] + b] = at;
      }
  }
done:
  return err;
}

/* LLT_FIRST: CHOLMOD's supernodal switch (flops per nonzero of L; CHOLMOD's default 40). The
 * 3D tangents of bench_fe3d (P2 strips): supernodal LL^T took 1.3 times the CPU of the simplicial
 * LDL^T at 78 flops per entry (5.4k DoFs), 0.65-0.8 times at 143 (11k), 0.43 at 307 (40k). */
#define LLT_SWITCH 100.0

/* one cholmod_analyze(_p) into *L with the settings in s->cc; perm NULL: CHOLMOD's orderings */
static int analyze_one(mf_sparse *s, int *perm, cholmod_factor **L) {
  long refused = mf_alloc_refused();
  *L = perm ? cholmod_analyze_p(s->A, perm, NULL, 0, &s->cc) : cholmod_analyze(s->A, &s->cc);
  MF_CHECK(*L != NULL, MF_ERR_MEMORY, "CHOLMOD analysis of the %s failed (status %d)", s->name, s->cc.status);
  if (mf_alloc_refused() != refused) { /* an ordering ran out of memory and CHOLMOD took another: still out of memory */
    cholmod_free_factor(L, &s->cc);
    MF_FAIL(MF_ERR_MEMORY, "CHOLMOD analysis of the %s: out of memory", s->name);
  }
  return 0;
}

/* MF_SPARSE_LLT_FIRST: the best of AMD, METIS and nested dissection for a supernodal LL^T (stopping
 * at the first pivot <= 0) when the factorization has at least LLT_SWITCH flops per nonzero of L,
 * then the simplicial LDL^T of the same permutation; below that, the simplicial LDL^T alone. */
static int analyze_llt_first(mf_sparse *s) {
  s->cc.nmethods = 3;
  s->cc.method[0].ordering = CHOLMOD_AMD;
  s->cc.method[1].ordering = CHOLMOD_METIS;
  s->cc.method[2].ordering = CHOLMOD_NESDIS;
  s->cc.supernodal = CHOLMOD_AUTO;
  s->cc.supernodal_switch = LLT_SWITCH;
  s->cc.quick_return_if_not_posdef = 1;
  MF_CALL(analyze_one(s, NULL, &s->L));
  s->ordering = s->cc.method[s->cc.selected].ordering;
  s->lnz = s->cc.lnz;
  s->fl = s->cc.fl;
  if (!s->L->is_super) return 0;                            /* small: L is the simplicial LDL^T */
  s->cc.nmethods = 1;
  s->cc.method[0].ordering = CHOLMOD_GIVEN;
  s->cc.supernodal = CHOLMOD_SIMPLICIAL;
  return analyze_one(s, s->L->Perm, &s->Lldl);
}

/* CHOLMOD's symbolic analysis (ordering, elimination tree, column counts), once per pattern */
static int analyze(mf_sparse *s) {
  s->cc.final_ll = 0;                                       /* a simplicial factor stays LDL^T */
  if (s->options & MF_SPARSE_LLT_FIRST) return analyze_llt_first(s);
  s->cc.supernodal = (s->options & MF_SPARSE_SPD) ? CHOLMOD_AUTO : CHOLMOD_SIMPLICIAL;
  MF_CALL(analyze_one(s, NULL, &s->L));
  s->ordering = s->cc.method[s->cc.selected].ordering;
  s->lnz = s->cc.lnz;
  s->fl = s->cc.fl;
  return 0;
}

/* CHOLMOD allocates through the library's one hook (mf_malloc: counts, fault injection), set
 * before its first allocation in the process and never reset, so that every block it frees was
 * allocated through the same functions. */
static void route_allocations(void) {
#if SUITESPARSE_MAIN_VERSION >= 7
  SuiteSparse_config_malloc_func_set(mf_malloc);
  SuiteSparse_config_calloc_func_set(mf_calloc);
  SuiteSparse_config_realloc_func_set(mf_realloc);
  SuiteSparse_config_free_func_set(mf_free);
#else
  SuiteSparse_config.malloc_func = mf_malloc;
  SuiteSparse_config.calloc_func = mf_calloc;
  SuiteSparse_config.realloc_func = mf_realloc;
  SuiteSparse_config.free_func = mf_free;
#endif
}

int mf_sparse_create_pattern(int n, int n_elem, const int *elem_ptr, const int *elem_len, const int *elem_dof,
                             int options, const char *name, mf_sparse **out) {
  int err = 0;
  mf_sparse *s = NULL;
  MF_CHECK(out && n >= 0 && n_elem >= 0 && (n_elem == 0 || (elem_ptr && elem_len && elem_dof)), MF_ERR_USAGE,
           "mf_sparse_create_pattern: bad arguments");
  MF_CHECK(!((options & MF_SPARSE_SPD) && (options & MF_SPARSE_LLT_FIRST)), MF_ERR_USAGE,
           "mf_sparse_create_pattern: MF_SPARSE_SPD and MF_SPARSE_LLT_FIRST exclude each other");
  *out = NULL;
  for (int e = 0; e < n_elem; ++e)
    for (int a = 0; a < elem_len[e]; ++a)
      MF_CHECK(elem_dof[elem_ptr[e] + a] < n, MF_ERR_USAGE, "mf_sparse_create_pattern: element %d index %d >= n = %d",
               e, elem_dof[elem_ptr[e] + a], n);
  MF_MALLOC_GOTO(s, 1, mf_sparse);
  s->n = n;
  s->options = options;
  s->n_elem = n_elem;
  s->n_neg = s->n_zero = s->first_zero = -1;
  snprintf(s->name, sizeof s->name, "%s", name ? name : "sparse matrix");
  route_allocations();
  cholmod_start(&s->cc);
  s->cc_started = 1;
  s->cc.print = 0;
  s->cc.error_handler = NULL;
  MF_CALL_GOTO(build_pattern(s, n_elem, elem_ptr, elem_len, elem_dof));
  if (!(options & MF_SPARSE_NO_MAP)) MF_CALL_GOTO(build_map(s, elem_ptr, elem_len, elem_dof));
  MF_CALL_GOTO(analyze(s));
  *out = s;
  s = NULL;
done:
  mf_sparse_destroy(&s);
  return err;
}

void mf_sparse_destroy(mf_sparse **ps) {
  if (!ps || !*ps) return;
  mf_sparse *s = *ps;
  if (s->cc_started) {
    cholmod_free_dense(&s->X, &s->cc);
    cholmod_free_dense(&s->Y, &s->cc);
    cholmod_free_dense(&s->E, &s->cc);
    cholmod_free_factor(&s->L, &s->cc);
    cholmod_free_factor(&s->Lldl, &s->cc);
    cholmod_free_sparse(&s->A, &s->cc);
    cholmod_finish(&s->cc);
  }
  mf_free(s->elen);
  mf_free(s->moff);
  mf_free(s->map);
  mf_free(s);
  *ps = NULL;
}

/* ---------------------------------------------------------------- assembly */

void mf_sparse_zero(mf_sparse *s) { memset(s->A->x, 0, (size_t)mf_sparse_nnz(s) * sizeof(double)); }

void mf_sparse_add_element(mf_sparse *s, int e, const double *Ke, int ld) {
  double *Ax = s->A->x;
  int m = s->elen[e];
  const int *map = s->map + s->moff[e];
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b)
      if (map[a * m + b] >= 0) Ax[map[a * m + b]] += Ke[(size_t)a * (size_t)ld + (size_t)b];
}

int mf_sparse_add(mf_sparse *s, int i, int j, double v) {
  MF_CHECK(i >= 0 && j >= 0 && i < s->n && j < s->n, MF_ERR_USAGE, "%s: (%d, %d) outside %d x %d", s->name, i, j,
           s->n, s->n);
  int at = i <= j ? find_slot(s, i, j) : find_slot(s, j, i);
  MF_CHECK(at >= 0, MF_ERR_USAGE, "%s: (%d, %d) is not in the pattern", s->name, i, j);
  ((double *)s->A->x)[at] += v;
  return 0;
}

int mf_sparse_n(const mf_sparse *s) { return s->n; }
long mf_sparse_nnz(const mf_sparse *s) { return (long)((const int *)s->A->p)[s->n]; }
double *mf_sparse_values(mf_sparse *s) { return s->A->x; }

void mf_sparse_pattern(const mf_sparse *s, const int **Ap, const int **Ai) {
  if (Ap) *Ap = s->A->p;
  if (Ai) *Ai = s->A->i;
}

/* ---------------------------------------------------------------- factorization */

/* the inertia of the numeric factor s->cur (the policy in sparse.h) */
static void count_pivots(mf_sparse *s) {
  int n = s->n, minor = (int)s->cur->minor;
  s->n_neg = s->n_zero = 0;
  s->first_zero = n;
  if (s->cur->is_ll) {                                      /* LL^T: every computed pivot is > 0 */
    s->n_zero = minor < n ? n - minor : 0;
    s->first_zero = minor;
    return;
  }
  const int *Lp = s->cur->p;
  const double *Lx = s->cur->x;
  for (int j = 0; j < n; ++j) {
    double d = Lx[Lp[j]];
    if (d == 0.0 || !isfinite(d)) {
      s->n_zero++;
      if (s->first_zero == n) s->first_zero = j;
    } else
      s->n_neg += d < 0.0;
  }
}

/* the numeric factorization of A + shift I into L (its symbolic kind decides the method) */
static int factor_into(mf_sparse *s, cholmod_factor *L, double shift) {
  double beta[2] = {shift, 0.0};
  int ok = cholmod_factorize_p(s->A, beta, NULL, 0, L, &s->cc);
  MF_CHECK(s->cc.status != CHOLMOD_OUT_OF_MEMORY, MF_ERR_MEMORY, "out of memory factoring the %s (%d unknowns)",
           s->name, s->n);
  MF_CHECK(ok, MF_ERR_INTERNAL, "CHOLMOD could not factor the %s (status %d)", s->name, s->cc.status);
  return 0;
}

int mf_sparse_factor(mf_sparse *s, double shift) {
  s->factored = 0;
  s->cur = NULL;
  s->n_neg = s->n_zero = s->first_zero = -1;
  cholmod_factor *L = s->L;
  if (s->Lldl) {
    MF_CALL(factor_into(s, s->L, shift));
    if ((int)s->L->minor >= s->n) s->n_llt++;
    else {                                                  /* a pivot <= 0: the inertia by LDL^T */
      s->n_llt_failed++;
      s->n_ldl++;
      L = s->Lldl;
      MF_CALL(factor_into(s, L, shift));
    }
  } else {
    MF_CALL(factor_into(s, L, shift));
    if (s->options & MF_SPARSE_LLT_FIRST) s->n_ldl++;
  }
  s->cur = L;
  count_pivots(s);
  s->factored = 1;
  return 0;
}

int mf_sparse_factor_posdef(mf_sparse *s, double shift, int *posdef) {
  MF_CHECK(posdef && (s->options & MF_SPARSE_LLT_FIRST), MF_ERR_USAGE,
           "%s: mf_sparse_factor_posdef needs MF_SPARSE_LLT_FIRST", s->name);
  *posdef = 0;
  if (!s->Lldl) {                                           /* small: the simplicial LDL^T alone */
    MF_CALL(mf_sparse_factor(s, shift));
    *posdef = s->n_neg == 0 && s->n_zero == 0;
    return 0;
  }
  s->factored = 0;
  s->cur = NULL;
  s->n_neg = s->n_zero = s->first_zero = -1;
  MF_CALL(factor_into(s, s->L, shift));
  if ((int)s->L->minor < s->n) { s->n_llt_failed++; return 0; }
  s->n_llt++;
  s->cur = s->L;
  count_pivots(s);
  s->factored = 1;
  *posdef = 1;
  return 0;
}

void mf_sparse_inertia(const mf_sparse *s, int *n_neg, int *n_zero) {
  if (n_neg) *n_neg = s->n_neg;
  if (n_zero) *n_zero = s->n_zero;
}

long mf_sparse_nnz_L(const mf_sparse *s) {
  if (!s->factored) return 0;
  if (s->cur->is_super) return (long)s->lnz;
  long lnz = 0;
  const int *Lnz = s->cur->nz;
  for (int j = 0; j < s->n; ++j) lnz += Lnz[j];
  return lnz;
}

void mf_sparse_get_info(const mf_sparse *s, mf_sparse_info *info) {
  memset(info, 0, sizeof *info);
  info->lnz = s->lnz;
  info->flops = s->fl;
  info->peak_bytes = (double)s->cc.memory_usage;
  info->ordering = s->ordering;
  info->supernodal = s->factored && s->cur->is_super;
  info->n_llt = s->n_llt;
  info->n_llt_failed = s->n_llt_failed;
  info->n_ldl = s->n_ldl;
}

/* ---------------------------------------------------------------- solves */

int mf_sparse_solve(mf_sparse *s, int nrhs, double *b, int ldb) {
  MF_CHECK(nrhs >= 0 && ldb >= s->n && (b || nrhs == 0), MF_ERR_USAGE, "mf_sparse_solve: bad arguments");
  MF_CHECK(s->factored, MF_ERR_USAGE, "%s: solve before a factorization", s->name);
  MF_CHECK(s->n_zero == 0, MF_ERR_SOLVER, "the %s is singular (pivot %d of %d is zero): no solve", s->name,
           s->first_zero + 1, s->n);
  if (nrhs == 0 || s->n == 0) return 0;
  cholmod_dense B;                                          /* a header on the caller's array */
  memset(&B, 0, sizeof B);
  B.nrow = (size_t)s->n;
  B.ncol = (size_t)nrhs;
  B.d = (size_t)ldb;
  B.nzmax = (size_t)ldb * (size_t)nrhs;
  B.x = b;
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  if (s->cur->is_super) {
    /* cholmod_solve2's supernodal branch allocates Y, then E, and tests the status once: E's
     * allocation resets it, so a failed Y went on as NULL (a crash under fault injection). Y
     * is made here with the dimensions it asks for (n x nrhs, real), which it then reuses. */
    cholmod_ensure_dense(&s->Y, (size_t)s->n, (size_t)nrhs, (size_t)s->n, CHOLMOD_REAL, &s->cc);
    MF_CHECK(s->Y != NULL && s->cc.status >= CHOLMOD_OK, MF_ERR_MEMORY, "out of memory solving with the %s", s->name);
  }
  int ok = cholmod_solve2(CHOLMOD_A, s->cur, &B, NULL, &s->X, NULL, &s->Y, &s->E, &s->cc);
  MF_CHECK(ok || s->cc.status != CHOLMOD_OUT_OF_MEMORY, MF_ERR_MEMORY, "out of memory solving with the %s", s->name);
  MF_CHECK(ok, MF_ERR_INTERNAL, "CHOLMOD could not solve with the %s (status %d)", s->name, s->cc.status);
  const double *x = s->X->x;
  for (int k = 0; k < nrhs; ++k)
    memcpy(b + (size_t)k * (size_t)ldb, x + (size_t)k * s->X->d, (size_t)s->n * sizeof(double));
  return 0;
}
