/* FE element kernel and global assembly; the sparse LDL^T (CHOLMOD, simplicial, no pivoting).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include "fe_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Dunavant degree-4 rule, weights scaled by the reference area 1/2 */
#define QA 0.445948490915965
#define QB 0.091576213509771
#define WA (0.5 * 0.223381589678011)
#define WB (0.5 * 0.109951743655322)
const double fe_qp[FE_NQ][3] = {{QA, QA, WA}, {1 - 2 * QA, QA, WA}, {QA, 1 - 2 * QA, WA},
                                {QB, QB, WB}, {1 - 2 * QB, QB, WB}, {QB, 1 - 2 * QB, WB}};

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void fe_p2_shape(double xi, double eta, double N[6], double dN[12]) {
  double L0 = 1.0 - xi - eta, L1 = xi, L2 = eta;
  N[0] = L0 * (2 * L0 - 1); N[1] = L1 * (2 * L1 - 1); N[2] = L2 * (2 * L2 - 1);
  N[3] = 4 * L0 * L1; N[4] = 4 * L1 * L2; N[5] = 4 * L2 * L0;
  /* d/dxi = d/dL1 - d/dL0, d/deta = d/dL2 - d/dL0 */
  dN[0] = -(4 * L0 - 1);        dN[1] = -(4 * L0 - 1);
  dN[2] = 4 * L1 - 1;           dN[3] = 0.0;
  dN[4] = 0.0;                  dN[5] = 4 * L2 - 1;
  dN[6] = 4 * (L0 - L1);        dN[7] = -4 * L1;
  dN[8] = 4 * L2;               dN[9] = 4 * L1;
  dN[10] = -4 * L2;             dN[11] = 4 * (L0 - L2);
}

void fe_element_dofs(const mf_fe *fe, int e, int *dofs) {
  const int *n = fe->en + 6 * e;
  for (int a = 0; a < 6; ++a) { dofs[2 * a] = 2 * n[a]; dofs[2 * a + 1] = 2 * n[a] + 1; }
  for (int a = 0; a < 3; ++a) dofs[FE_NU + a] = fe->mixed ? 2 * fe->n_nodes + fe->pidx[n[a]] : -1;
}

int fe_element(mf_fe *fe, int e, const double Bv[2], const double *x, double *Ee, double *Re, double *Rabs,
               double *Ke) {
  const int *n = fe->en + 6 * e;
  fe_material tmp;
  const fe_material *mat = fe_element_material(fe, e, &tmp);
  double ue[12], pe[3] = {0, 0, 0};
  int nd = fe->mixed ? FE_ND : FE_NU;
  for (int a = 0; a < 6; ++a) { ue[2 * a] = x[2 * n[a]]; ue[2 * a + 1] = x[2 * n[a] + 1]; }
  if (fe->mixed)
    for (int a = 0; a < 3; ++a) pe[a] = x[2 * fe->n_nodes + fe->pidx[n[a]]];
  if (Ee) *Ee = 0.0;
  if (Re) memset(Re, 0, FE_ND * sizeof *Re);
  if (Rabs) memset(Rabs, 0, FE_ND * sizeof *Rabs);
  if (Ke) memset(Ke, 0, FE_ND * FE_ND * sizeof *Ke);
  double gv[2];
  fe_gravity_vector(fe, gv);
  double M[2] = {fe->Mscale * mat->M[0], fe->Mscale * mat->M[1]};
  int vol = fe->mixed ? FE_VOL_MIXED : FE_VOL_DISP;
  for (int q = 0; q < FE_NQ; ++q) {
    const double *dN = fe->dN + ((size_t)e * FE_NQ + q) * 12;
    double w = fe->gw[(size_t)e * FE_NQ + q] * fe->width;
    double N[6], dNr[12];
    fe_p2_shape(fe_qp[q][0], fe_qp[q][1], N, dNr);
    double Np[3] = {1.0 - fe_qp[q][0] - fe_qp[q][1], fe_qp[q][0], fe_qp[q][1]};
    double F[4] = {1, 0, 0, 1}, u[2] = {0, 0}, p = 0.0;
    for (int a = 0; a < 6; ++a) {
      F[0] += ue[2 * a] * dN[2 * a];       F[1] += ue[2 * a] * dN[2 * a + 1];     /* F = I + u (x) grad N */
      F[2] += ue[2 * a + 1] * dN[2 * a];   F[3] += ue[2 * a + 1] * dN[2 * a + 1];
      u[0] += N[a] * ue[2 * a];            u[1] += N[a] * ue[2 * a + 1];
    }
    for (int a = 0; a < 3; ++a) p += Np[a] * pe[a];
    double W, S[4], D[16], th = 0.0, dth[4] = {0, 0, 0, 0};
    double *t33 = fe->t33 ? &fe->t33[(size_t)e * FE_NQ + q] : NULL;
    if (fe_material_eval(mat, F, p, vol, fe->plane_stress, t33, &W, S, Ke ? D : NULL, fe->mixed ? &th : NULL, dth, NULL))
      return -1;
    if (!fe->mss && fe_magnetic(F, M, Bv, fe->follow, &W, S, Ke ? D : NULL)) return -1;
    double rho = mat->rho, bf[2] = {0, 0};
    W -= rho * (gv[0] * u[0] + gv[1] * u[1]);                                /* - rho g . u */
    if (fe->body) {
      double X[2] = {0, 0};
      for (int a = 0; a < 6; ++a) { X[0] += N[a] * fe->X[2 * n[a]]; X[1] += N[a] * fe->X[2 * n[a] + 1]; }
      fe->body(fe->body_ctx, X, bf);
      bf[0] *= fe->load; bf[1] *= fe->load;
      W -= bf[0] * u[0] + bf[1] * u[1];                                      /* - f . u */
    }
    if (Ee) *Ee += W * w;
    if (Re || Rabs)
      for (int a = 0; a < 6; ++a)
        for (int c = 0; c < 2; ++c) {
          double r = (S[2 * c] * dN[2 * a] + S[2 * c + 1] * dN[2 * a + 1]) * w; /* R_u += B^T S w detJ */
          double rg = -(rho * gv[c] + bf[c]) * N[a] * w;                       /* - N (rho g + f) w detJ */
          if (Re) Re[2 * a + c] += r + rg;
          if (Rabs) Rabs[2 * a + c] += fabs(r) + fabs(rg);
        }
    if (fe->mixed && (Re || Rabs))
      for (int a = 0; a < 3; ++a) {
        double r1 = Np[a] * th * w, r2 = -Np[a] * p / mat->K * w;            /* R_p += N (theta - p/K) */
        if (Re) Re[FE_NU + a] += r1 + r2;
        if (Rabs) Rabs[FE_NU + a] += fabs(r1) + fabs(r2);
      }
    if (Ke) {
      for (int a = 0; a < 6; ++a)
        for (int c = 0; c < 2; ++c) {
          double *row = Ke + (size_t)(2 * a + c) * FE_ND;
          double DB[4];                                                        /* (D B)_(c b), column (a, c) */
          for (int k = 0; k < 4; ++k) DB[k] = D[k * 4 + 2 * c] * dN[2 * a] + D[k * 4 + 2 * c + 1] * dN[2 * a + 1];
          for (int b = 0; b < 6; ++b)
            for (int d = 0; d < 2; ++d)
              row[2 * b + d] += (DB[2 * d] * dN[2 * b] + DB[2 * d + 1] * dN[2 * b + 1]) * w; /* K += B^T D B w */
          if (fe->mixed) {
            double bt = (dth[2 * c] * dN[2 * a] + dth[2 * c + 1] * dN[2 * a + 1]) * w;
            for (int b = 0; b < 3; ++b) {
              row[FE_NU + b] += bt * Np[b];                                    /* K_up += B^T dtheta Np^T */
              Ke[(size_t)(FE_NU + b) * FE_ND + 2 * a + c] += bt * Np[b];
            }
          }
        }
      if (fe->mixed)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) Ke[(FE_NU + a) * FE_ND + FE_NU + b] -= Np[a] * Np[b] / mat->K * w; /* -Np Np^T/K */
    }
  }
  (void)nd;
  return 0;
}

int fe_assemble(mf_fe *fe, double B, const double *x, double *E, double *R, double *Rabs, int want_K) {
  double t0 = now();
  double Bv[2] = {B * fe->field_dir[0], B * fe->field_dir[1]};
  double Ee, Re[FE_ND], Ra[FE_ND], Ke[FE_ND * FE_ND];
  int dofs[FE_ND], rc = 0;
  double Et = 0.0;
  if (R) memset(R, 0, (size_t)fe->n_state * sizeof *R);
  if (Rabs) memset(Rabs, 0, (size_t)fe->n_state * sizeof *Rabs);
  if (want_K) memset(fe->A->x, 0, ((int *)fe->A->p)[fe->A->ncol] * sizeof(double));
  double *Ax = want_K ? (double *)fe->A->x : NULL;
  int nd = fe->mixed ? FE_ND : FE_NU;
  for (int e = 0; e < fe->n_elem; ++e) {
    if (fe_element(fe, e, Bv, x, &Ee, Re, Rabs ? Ra : NULL, want_K ? Ke : NULL)) { rc = -1; break; }
    Et += Ee;
    fe_element_dofs(fe, e, dofs);
    for (int a = 0; a < nd; ++a) {
      if (R) R[dofs[a]] += Re[a];
      if (Rabs) Rabs[dofs[a]] += Ra[a];
    }
    if (want_K) {
      const int *map = fe->emap + (size_t)e * FE_ND * FE_ND;
      for (int a = 0; a < nd; ++a)
        for (int b = 0; b < nd; ++b)
          if (map[a * FE_ND + b] >= 0) Ax[map[a * FE_ND + b]] += Ke[a * FE_ND + b];
    }
  }
  if (fe->f_ext && rc == 0)                                                 /* MSS: frozen magnetic forces, - f . u */
    for (int i = 0; i < 2 * fe->n_nodes; ++i) {
      Et -= fe->f_ext[i] * x[i];
      if (R) R[i] -= fe->f_ext[i];
      if (Rabs) Rabs[i] += fabs(fe->f_ext[i]);
    }
  if (E) *E = Et;
  fe->st.t_assemble += now() - t0;
  return rc;
}

/* ---------------------------------------------------------------- sparse LDL^T */

static int cmp_int(const void *a, const void *b) {
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

int fe_sparse_setup(mf_fe *fe) {
  int err = 0, nf = fe->n_free, nd = fe->mixed ? FE_ND : FE_NU;
  int *cnt = NULL, *colp = NULL, *rows = NULL, *fill = NULL;
  double t0 = now();
  cholmod_common *cc = &fe->cc;
  MF_CHECK(nf > 0, MF_ERR_INPUT, "the FE model has no free degree of freedom");
  /* column counts of the upper triangle (with duplicates) */
  MF_MALLOC_GOTO(cnt, nf + 1, int);
  int dofs[FE_ND], fd[FE_ND];
  for (int e = 0; e < fe->n_elem; ++e) {
    fe_element_dofs(fe, e, dofs);
    for (int a = 0; a < nd; ++a) fd[a] = fe->fmap[dofs[a]];
    for (int a = 0; a < nd; ++a)
      for (int b = 0; b < nd; ++b)
        if (fd[a] >= 0 && fd[b] >= 0 && fd[a] <= fd[b]) cnt[fd[b]]++;
  }
  MF_MALLOC_GOTO(colp, nf + 1, int);
  long tot = 0;
  for (int j = 0; j < nf; ++j) { colp[j] = (int)tot; tot += cnt[j]; }
  MF_CHECK_GOTO(tot < 2000000000L, MF_ERR_INPUT, "FE tangent too large (%ld entries)", tot);
  colp[nf] = (int)tot;
  MF_MALLOC_GOTO(rows, tot, int);
  MF_MALLOC_GOTO(fill, nf, int);
  for (int e = 0; e < fe->n_elem; ++e) {
    fe_element_dofs(fe, e, dofs);
    for (int a = 0; a < nd; ++a) fd[a] = fe->fmap[dofs[a]];
    for (int a = 0; a < nd; ++a)
      for (int b = 0; b < nd; ++b)
        if (fd[a] >= 0 && fd[b] >= 0 && fd[a] <= fd[b]) rows[colp[fd[b]] + fill[fd[b]]++] = fd[a];
  }
  /* sort and unique per column */
  long nnz = 0;
  for (int j = 0; j < nf; ++j) {
    int *r = rows + colp[j], m = fill[j], k = 0;
    qsort(r, (size_t)m, sizeof *r, cmp_int);
    for (int i = 0; i < m; ++i)
      if (k == 0 || r[i] != r[k - 1]) r[k++] = r[i];
    cnt[j] = k;
    nnz += k;
  }
  fe->A = cholmod_allocate_sparse((size_t)nf, (size_t)nf, (size_t)nnz, 1, 1, 1, CHOLMOD_REAL, cc);
  MF_CHECK_GOTO(fe->A != NULL, MF_ERR_MEMORY, "out of memory for the FE tangent (%ld entries)", nnz);
  int *Ap = fe->A->p, *Ai = fe->A->i;
  long pos = 0;
  for (int j = 0; j < nf; ++j) {
    Ap[j] = (int)pos;
    memcpy(Ai + pos, rows + colp[j], (size_t)cnt[j] * sizeof(int));
    pos += cnt[j];
  }
  Ap[nf] = (int)pos;
  memset(fe->A->x, 0, (size_t)pos * sizeof(double));
  /* element maps */
  MF_MALLOC_GOTO(fe->emap, (size_t)fe->n_elem * FE_ND * FE_ND, int);
  for (int e = 0; e < fe->n_elem; ++e) {
    int *map = fe->emap + (size_t)e * FE_ND * FE_ND;
    fe_element_dofs(fe, e, dofs);
    for (int a = 0; a < FE_ND; ++a) fd[a] = (a < nd) ? fe->fmap[dofs[a]] : -1;
    for (int a = 0; a < FE_ND; ++a)
      for (int b = 0; b < FE_ND; ++b) {
        map[a * FE_ND + b] = -1;
        if (fd[a] < 0 || fd[b] < 0 || fd[a] > fd[b]) continue;
        int lo = Ap[fd[b]], hi = Ap[fd[b] + 1] - 1;
        while (lo <= hi) {
          int mid = (lo + hi) / 2;
          if (Ai[mid] < fd[a]) lo = mid + 1;
          else if (Ai[mid] > fd[a]) hi = mid - 1;
          else { map[a * FE_ND + b] = mid; break; }
        }
        MF_CHECK_GOTO(map[a * FE_ND + b] >= 0, MF_ERR_INTERNAL, "FE sparsity: entry (%d, %d) missing", fd[a], fd[b]);
      }
  }
  /* symbolic factorization, once per mesh */
  cc->supernodal = CHOLMOD_SIMPLICIAL;
  cc->final_ll = 0;
  fe->L = cholmod_analyze(fe->A, cc);
  MF_CHECK_GOTO(fe->L != NULL, MF_ERR_MEMORY, "CHOLMOD analysis of the FE tangent failed (status %d)", cc->status);
  fe->st.nnz_K = nnz;
  fe->st.t_analyze = now() - t0;
done:
  mf_free(cnt);
  mf_free(colp);
  mf_free(rows);
  mf_free(fill);
  return err;
}

int fe_factor(mf_fe *fe, int *neg) {
  double t0 = now();
  cholmod_common *cc = &fe->cc;
  int ok = cholmod_factorize(fe->A, fe->L, cc);
  fe->st.t_factor += now() - t0;
  fe->st.factorizations++;
  if (cc->status == CHOLMOD_OUT_OF_MEMORY) return MF_ERR_MEMORY;
  if (!ok || cc->status == CHOLMOD_NOT_POSDEF || fe->L->minor < fe->L->n) return -1;
  const int *Lp = fe->L->p;
  const double *Lx = fe->L->x;
  int n = 0;
  for (size_t j = 0; j < fe->L->n; ++j) {
    double d = Lx[Lp[j]];
    if (!isfinite(d)) return -1;
    n += d < 0.0;
  }
  long lnz = 0;
  const int *Lnz = fe->L->nz;
  for (size_t j = 0; j < fe->L->n; ++j) lnz += Lnz[j];
  fe->st.nnz_L = lnz;
  *neg = n;
  return 0;
}

int fe_backsolve(mf_fe *fe, double *b) {
  double t0 = now();
  cholmod_common *cc = &fe->cc;
  cholmod_dense *bd = cholmod_allocate_dense((size_t)fe->n_free, 1, (size_t)fe->n_free, CHOLMOD_REAL, cc);
  if (!bd) return MF_ERR_MEMORY;
  memcpy(bd->x, b, (size_t)fe->n_free * sizeof(double));
  cholmod_dense *y = cholmod_solve(CHOLMOD_A, fe->L, bd, cc);
  cholmod_free_dense(&bd, cc);
  if (!y) return MF_ERR_MEMORY;
  memcpy(b, y->x, (size_t)fe->n_free * sizeof(double));
  cholmod_free_dense(&y, cc);
  fe->st.t_solve += now() - t0;
  return 0;
}

void fe_sparse_free(mf_fe *fe) {
  if (!fe->cc_started) return;
  cholmod_free_factor(&fe->L, &fe->cc);
  cholmod_free_sparse(&fe->A, &fe->cc);
  cholmod_finish(&fe->cc);
  fe->cc_started = 0;
}
