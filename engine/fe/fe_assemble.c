/* FE element kernel and global assembly; the tangent's LDL^T (the sparse kernel, sparse.h).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe_internal.h"

#include <math.h>
#include <string.h>

/* Dunavant degree-4 rule, weights scaled by the reference area 1/2 */
#define QA 0.445948490915965
#define QB 0.091576213509771
#define WA (0.5 * 0.223381589678011)
#define WB (0.5 * 0.109951743655322)
const double fe_qp[FE_NQ][3] = {{QA, QA, WA}, {1 - 2 * QA, QA, WA}, {QA, 1 - 2 * QA, WA},
                                {QB, QB, WB}, {1 - 2 * QB, QB, WB}, {QB, 1 - 2 * QB, WB}};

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
  double t0 = mf_clock_seconds();
  double Bv[2] = {B * fe->field_dir[0], B * fe->field_dir[1]};
  double Ee, Re[FE_ND], Ra[FE_ND], Ke[FE_ND * FE_ND];
  int dofs[FE_ND], rc = 0;
  double Et = 0.0;
  if (R) memset(R, 0, (size_t)fe->n_state * sizeof *R);
  if (Rabs) memset(Rabs, 0, (size_t)fe->n_state * sizeof *Rabs);
  if (want_K) mf_sparse_zero(fe->K);
  int nd = fe->mixed ? FE_ND : FE_NU;
  for (int e = 0; e < fe->n_elem; ++e) {
    if (fe_element(fe, e, Bv, x, &Ee, Re, Rabs ? Ra : NULL, want_K ? Ke : NULL)) { rc = -1; break; }
    Et += Ee;
    fe_element_dofs(fe, e, dofs);
    for (int a = 0; a < nd; ++a) {
      if (R) R[dofs[a]] += Re[a];
      if (Rabs) Rabs[dofs[a]] += Ra[a];
    }
    if (want_K) mf_sparse_add_element(fe->K, e, Ke, FE_ND);
  }
  if (fe->f_ext && rc == 0)                                                 /* MSS: frozen magnetic forces, - f . u */
    for (int i = 0; i < 2 * fe->n_nodes; ++i) {
      Et -= fe->f_ext[i] * x[i];
      if (R) R[i] -= fe->f_ext[i];
      if (Rabs) Rabs[i] += fabs(fe->f_ext[i]);
    }
  if (E) *E = Et;
  fe->st.t_assemble += mf_clock_seconds() - t0;
  return rc;
}

/* ---------------------------------------------------------------- sparse LDL^T */

int fe_sparse_setup(mf_fe *fe) {
  int err = 0, nf = fe->n_free, nd = fe->mixed ? FE_ND : FE_NU;
  int *ptr = NULL, *len = NULL, *fd = NULL;
  double t0 = mf_clock_seconds();
  fe_sparse_free(fe);
  MF_CHECK(nf > 0, MF_ERR_INPUT, "the FE model has no free degree of freedom");
  MF_MALLOC_GOTO(ptr, fe->n_elem, int);
  MF_MALLOC_GOTO(len, fe->n_elem, int);
  MF_MALLOC_GOTO(fd, (size_t)fe->n_elem * (size_t)nd, int);
  for (int e = 0; e < fe->n_elem; ++e) {                      /* element e couples the free indices of its DoFs */
    int dofs[FE_ND];
    fe_element_dofs(fe, e, dofs);
    ptr[e] = e * nd;
    len[e] = nd;
    for (int a = 0; a < nd; ++a) fd[(size_t)e * nd + a] = fe->fmap[dofs[a]];
  }
  MF_CALL_GOTO(mf_sparse_create_pattern(nf, fe->n_elem, ptr, len, fd, MF_SPARSE_LDL, "FE tangent", &fe->K));
  fe->st.nnz_K = mf_sparse_nnz(fe->K);
  fe->st.t_analyze = mf_clock_seconds() - t0;
done:
  mf_free(ptr);
  mf_free(len);
  mf_free(fd);
  return err;
}

int fe_factor(mf_fe *fe, int *neg) {
  double t0 = mf_clock_seconds();
  int rc = mf_sparse_factor(fe->K, 0.0), n_neg, n_zero;
  fe->st.t_factor += mf_clock_seconds() - t0;
  fe->st.factorizations++;
  if (rc == MF_ERR_MEMORY) return MF_ERR_MEMORY;
  if (rc) return MF_SINGULAR;
  mf_sparse_inertia(fe->K, &n_neg, &n_zero);
  if (n_zero) return MF_SINGULAR;
  fe->st.nnz_L = mf_sparse_nnz_L(fe->K);
  *neg = n_neg;
  return 0;
}

int fe_backsolve(mf_fe *fe, double *b) {
  double t0 = mf_clock_seconds();
  MF_CALL(mf_sparse_solve(fe->K, 1, b, fe->n_free));
  fe->st.t_solve += mf_clock_seconds() - t0;
  return 0;
}

void fe_sparse_free(mf_fe *fe) { mf_sparse_destroy(&fe->K); }
