/* 3D materials at a point: energy density W (per reference volume), first Piola stress
 * P = dW/dF and tangent A = d2W/dFdF (fe3d_internal.h for the storage).
 *
 * Hyperelastic (the 2D engine's law, fe_material.c, with the full 3D F):
 *   W = C10 (J^-2/3 I1 - 3) + C01 (J^-4/3 I2 - 3) + vol(J),  theta = J - 1,
 *   I1 = F:F, I2 = (I1^2 - C:C)/2 (C = F^T F), J = det F.
 * Linear elastic: W = mu (eps:eps - tr(eps)^2 / 3) + vol(tr eps), eps = sym(F) - I.
 * vol: mixed p theta - p^2 / (2K), or displacement K/2 theta^2.
 * Zeeman: -(F M).B, or -(R M).B with F = R U (polar decomposition).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"

#include <math.h>
#include <string.h>

#define D(i, k) ((i) == (k) ? 1.0 : 0.0)
#define IX(i, j) (3 * (i) + (j))
#define AX(i, j, k, l) (9 * IX(i, j) + IX(k, l))

static void cofactor(const double F[9], double cof[9]) {              /* cof = J F^-T */
  cof[0] = F[4] * F[8] - F[5] * F[7]; cof[1] = F[5] * F[6] - F[3] * F[8]; cof[2] = F[3] * F[7] - F[4] * F[6];
  cof[3] = F[2] * F[7] - F[1] * F[8]; cof[4] = F[0] * F[8] - F[2] * F[6]; cof[5] = F[1] * F[6] - F[0] * F[7];
  cof[6] = F[1] * F[5] - F[2] * F[4]; cof[7] = F[2] * F[3] - F[0] * F[5]; cof[8] = F[0] * F[4] - F[1] * F[3];
}

/* W(I1, I2, J): value, gradient WI [3] and Hessian WII [9] of the isochoric part and vol */
static double hyper_invariants(const fe3d_material *m, double I1, double I2, double J, double p, int vol,
                               double WI[3], double WII[9]) {
  double Jm23 = pow(J, -2.0 / 3.0), Jm43 = Jm23 * Jm23, C10 = m->C10, C01 = m->C01;
  double w = C10 * (Jm23 * I1 - 3.0) + C01 * (Jm43 * I2 - 3.0);
  WI[0] = C10 * Jm23;                                                       /* dW/dI1 */
  WI[1] = C01 * Jm43;                                                       /* dW/dI2 */
  WI[2] = -2.0 / 3.0 * C10 * Jm23 / J * I1 - 4.0 / 3.0 * C01 * Jm43 / J * I2; /* dW/dJ */
  memset(WII, 0, 9 * sizeof *WII);
  WII[0 * 3 + 2] = WII[2 * 3 + 0] = -2.0 / 3.0 * C10 * Jm23 / J;
  WII[1 * 3 + 2] = WII[2 * 3 + 1] = -4.0 / 3.0 * C01 * Jm43 / J;
  WII[8] = 10.0 / 9.0 * C10 * Jm23 / (J * J) * I1 + 28.0 / 9.0 * C01 * Jm43 / (J * J) * I2;
  if (vol == FE3D_VOL_MIXED) {
    w += p * (J - 1.0) - 0.5 * p * p / m->K;                                 /* p theta - p^2/2K */
    WI[2] += p;
  } else {
    w += 0.5 * m->K * (J - 1.0) * (J - 1.0);                                 /* K/2 theta^2 */
    WI[2] += m->K * (J - 1.0);
    WII[8] += m->K;
  }
  return w;
}

/* A = dI^T W_II dI + W_I . d2I (the chain rule through I1, I2, J), for c >= r and mirrored (A is
 * symmetric: A_(ij)(kl) = A_(kl)(ij)); WdI = W_II dI is formed once. */
static void hyper_tangent(const double F[9], const double C[9], const double b[9], const double cof[9], double J,
                          double I1, const double WI[3], const double WII[9], const double dI[3][9], double A[81]) {
  double WdI[3][9];
  for (int x = 0; x < 3; ++x)
    for (int c = 0; c < 9; ++c) WdI[x][c] = WII[3 * x] * dI[0][c] + WII[3 * x + 1] * dI[1][c] + WII[3 * x + 2] * dI[2][c];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) {
          int r = IX(i, j), c = IX(k, l);
          if (c < r) continue;
          double s = dI[0][r] * WdI[0][c] + dI[1][r] * WdI[1][c] + dI[2][r] * WdI[2][c];   /* dI^T W_II dI */
          double d2I1 = 2.0 * D(i, k) * D(j, l);
          double d2I2 = 4.0 * F[r] * F[c] + 2.0 * I1 * D(i, k) * D(j, l) -
                        2.0 * (D(i, k) * C[IX(l, j)] + F[IX(i, l)] * F[IX(k, j)] + b[IX(i, k)] * D(j, l));
          double d2J = (cof[r] * cof[c] - cof[IX(i, l)] * cof[IX(k, j)]) / J;
          A[9 * r + c] = A[9 * c + r] = s + WI[0] * d2I1 + WI[1] * d2I2 + WI[2] * d2J;
        }
}

static int material_hyper(const fe3d_material *m, const double F[9], double p, int vol, double *W, double P[9],
                          double A[81], double *theta, double dtheta[9]) {
  double cof[9], C[9], FC[9], b[9];
  cofactor(F, cof);
  double J = F[0] * cof[0] + F[1] * cof[1] + F[2] * cof[2];
  if (!(J > 0.0) || !isfinite(J)) return FE3D_INVERTED;
  double I1 = 0.0, CC = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double c = 0.0, bb = 0.0;
      for (int k = 0; k < 3; ++k) { c += F[IX(k, i)] * F[IX(k, j)]; bb += F[IX(i, k)] * F[IX(j, k)]; }
      C[IX(i, j)] = c;                                                      /* C = F^T F */
      b[IX(i, j)] = bb;                                                     /* b = F F^T */
      I1 += F[IX(i, j)] * F[IX(i, j)];
    }
  for (int k = 0; k < 9; ++k) CC += C[k] * C[k];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += F[IX(i, k)] * C[IX(k, j)];
      FC[IX(i, j)] = s;                                                     /* F C */
    }
  double I2 = 0.5 * (I1 * I1 - CC), WI[3], WII[9];
  *W = hyper_invariants(m, I1, I2, J, p, vol, WI, WII);
  double dI[3][9];                                                          /* dI1, dI2, dJ / dF */
  for (int k = 0; k < 9; ++k) {
    dI[0][k] = 2.0 * F[k];                                                  /* 2 F */
    dI[1][k] = 2.0 * (I1 * F[k] - FC[k]);                                   /* 2 (I1 F - F C) */
    dI[2][k] = cof[k];                                                      /* J F^-T */
    P[k] = WI[0] * dI[0][k] + WI[1] * dI[1][k] + WI[2] * dI[2][k];
  }
  if (A) hyper_tangent(F, C, b, cof, J, I1, WI, WII, (const double(*)[9])dI, A);
  if (theta) {
    *theta = J - 1.0;
    memcpy(dtheta, cof, 9 * sizeof *cof);
  }
  return 0;
}

static int material_linear(const fe3d_material *m, const double F[9], double p, int vol, double *W, double P[9],
                           double A[81], double *theta, double dtheta[9]) {
  double eps[9], tr = 0.0, ee = 0.0, mu = m->G;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) eps[IX(i, j)] = 0.5 * (F[IX(i, j)] + F[IX(j, i)]) - D(i, j);
  for (int i = 0; i < 3; ++i) tr += eps[IX(i, i)];
  for (int k = 0; k < 9; ++k) ee += eps[k] * eps[k];
  double w = mu * (ee - tr * tr / 3.0), dv = 0.0, ddv = 0.0;
  if (vol == FE3D_VOL_MIXED) { w += p * tr - 0.5 * p * p / m->K; dv = p; }
  else { w += 0.5 * m->K * tr * tr; dv = m->K * tr; ddv = m->K; }
  *W = w;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) P[IX(i, j)] = 2.0 * mu * (eps[IX(i, j)] - D(i, j) * tr / 3.0) + dv * D(i, j);
  if (A)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l)                                       /* mu (d_ik d_jl + d_il d_jk) + (K - 2mu/3) d_ij d_kl */
            A[AX(i, j, k, l)] = mu * (D(i, k) * D(j, l) + D(i, l) * D(j, k)) +
                                (ddv - 2.0 * mu / 3.0) * D(i, j) * D(k, l);
  if (theta) {
    *theta = tr;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) dtheta[IX(i, j)] = D(i, j);
  }
  return 0;
}

int fe3d_material_eval(const fe3d_material *m, const double F[9], double p, int vol, double *W, double P[9],
                       double A[81], double *theta, double dtheta[9]) {
  return m->model == FE3D_MAT_LIN ? material_linear(m, F, p, vol, W, P, A, theta, dtheta)
                                  : material_hyper(m, F, p, vol, W, P, A, theta, dtheta);
}

/* ---- polar decomposition ---- */

/* eigenvalues s [3] and eigenvectors Q [9] (columns) of the symmetric S [9]: cyclic Jacobi */
static void sym_eigen(const double S[9], double s[3], double Q[9]) {
  double a[9];
  memcpy(a, S, sizeof a);
  for (int k = 0; k < 9; ++k) Q[k] = D(k / 3, k % 3);
  for (int sweep = 0; sweep < 50; ++sweep) {
    double off = fabs(a[1]) + fabs(a[2]) + fabs(a[5]), scale = fabs(a[0]) + fabs(a[4]) + fabs(a[8]);
    if (off <= 1e-300 || off <= 1e-17 * scale) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        double apq = a[IX(p, q)];
        if (apq == 0.0) continue;
        double th = 0.5 * (a[IX(q, q)] - a[IX(p, p)]) / apq;
        double t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0));  /* tan of the rotation */
        double c = 1.0 / sqrt(t * t + 1.0), sn = t * c;
        for (int k = 0; k < 3; ++k) {                                       /* a <- a G (columns p, q) */
          double akp = a[IX(k, p)], akq = a[IX(k, q)];
          a[IX(k, p)] = c * akp - sn * akq;
          a[IX(k, q)] = sn * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {                                       /* a <- G^T a (rows p, q) */
          double apk = a[IX(p, k)], aqk = a[IX(q, k)];
          a[IX(p, k)] = c * apk - sn * aqk;
          a[IX(q, k)] = sn * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {                                       /* Q <- Q G */
          double qkp = Q[IX(k, p)], qkq = Q[IX(k, q)];
          Q[IX(k, p)] = c * qkp - sn * qkq;
          Q[IX(k, q)] = sn * qkp + c * qkq;
        }
      }
  }
  for (int k = 0; k < 3; ++k) s[k] = a[IX(k, k)];
}

int fe3d_polar(const double F[9], double R[9], double U[9], double s[3], double Q[9]) {
  double cof[9], C[9], lam[3], V[9], Ui[9];
  cofactor(F, cof);
  double J = F[0] * cof[0] + F[1] * cof[1] + F[2] * cof[2];
  if (!(J > 0.0) || !isfinite(J)) return FE3D_INVERTED;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double c = 0.0;
      for (int k = 0; k < 3; ++k) c += F[IX(k, i)] * F[IX(k, j)];
      C[IX(i, j)] = c;                                                      /* C = F^T F = U^2 */
    }
  sym_eigen(C, lam, V);
  double sq[3];
  for (int k = 0; k < 3; ++k) {
    if (!(lam[k] > 0.0)) return FE3D_INVERTED;
    sq[k] = sqrt(lam[k]);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double u = 0.0, ui = 0.0;
      for (int k = 0; k < 3; ++k) {
        u += V[IX(i, k)] * sq[k] * V[IX(j, k)];                             /* U = V sqrt(lam) V^T */
        ui += V[IX(i, k)] / sq[k] * V[IX(j, k)];
      }
      if (U) U[IX(i, j)] = u;
      Ui[IX(i, j)] = ui;
    }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double r = 0.0;
      for (int k = 0; k < 3; ++k) r += F[IX(i, k)] * Ui[IX(k, j)];
      R[IX(i, j)] = r;                                                      /* R = F U^-1 */
    }
  if (s) memcpy(s, sq, sizeof sq);
  if (Q) memcpy(Q, V, sizeof V);
  return 0;
}

/* ---- Zeeman energy ---- */

static void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static void matvec(const double A[9], const double x[3], double y[3]) {
  for (int i = 0; i < 3; ++i) y[i] = A[IX(i, 0)] * x[0] + A[IX(i, 1)] * x[1] + A[IX(i, 2)] * x[2];
}

/* The rotation-following Zeeman energy -(R M).B. With dR = R [om]x, the skew part of
 * R^T dF = [om]x U + dU gives om = Y^-1 axial(R^T dF - dF^T R), Y = tr(U) I - U (positive
 * definite, U's eigenvectors): dW = -om . c, c = M x (R^T B), so dW = -d . axial(...) with
 * d = Y^-1 c. The tangent differentiates d along each unit dF = e_k e_l:
 * dd = Y^-1 (dc - dY d), dc = -M x (om x R^T B), dY = tr(dU) I - dU, dU = R^T dF - [om]x U,
 * and dP = -dR [d]x - R [dd]x (P = -R [d]x). */
typedef struct {
  double R[9], U[9], Yi[9]; /* polar factors, Y^-1 */
  double b[3], d[3];        /* R^T B, Y^-1 (M x R^T B) */
  const double *M;
} follow_state;

/* along dF = e_k e_l: w = axial(R^T dF - dF^T R) [3] and, when dP != NULL, dP [9] = dP/dF_kl */
static void follow_direction(const follow_state *z, int k, int l, double w[3], double dP[9]) {
  double G[9], om[3], dU[9], dY[9], t1[3], t2[3], rhs[3], dd[3], trdU = 0.0;
  for (int m = 0; m < 3; ++m)
    for (int n = 0; n < 3; ++n) G[IX(m, n)] = n == l ? z->R[IX(k, m)] : 0.0; /* R^T e_k e_l^T */
  w[0] = G[IX(2, 1)] - G[IX(1, 2)];
  w[1] = G[IX(0, 2)] - G[IX(2, 0)];
  w[2] = G[IX(1, 0)] - G[IX(0, 1)];
  if (!dP) return;
  matvec(z->Yi, w, om);
  for (int n = 0; n < 3; ++n) {                                             /* dU = G - [om]x U, column n */
    double un[3] = {z->U[IX(0, n)], z->U[IX(1, n)], z->U[IX(2, n)]};
    cross(om, un, t1);
    for (int m = 0; m < 3; ++m) dU[IX(m, n)] = G[IX(m, n)] - t1[m];
  }
  for (int m = 0; m < 3; ++m) trdU += dU[IX(m, m)];
  for (int m = 0; m < 9; ++m) dY[m] = trdU * D(m / 3, m % 3) - dU[m];        /* dY = tr(dU) I - dU */
  cross(om, z->b, t1);
  cross(z->M, t1, t2);                                                      /* dc = -M x (om x b) */
  matvec(dY, z->d, t1);
  for (int m = 0; m < 3; ++m) rhs[m] = -t2[m] - t1[m];
  matvec(z->Yi, rhs, dd);                                                   /* dd = Y^-1 (dc - dY d) */
  for (int j = 0; j < 3; ++j) {
    double ej[3] = {D(0, j), D(1, j), D(2, j)}, dxe[3], odx[3], ddx[3];
    cross(z->d, ej, dxe);                                                   /* [d]x e_j */
    cross(om, dxe, odx);                                                    /* [om]x [d]x e_j */
    cross(dd, ej, ddx);                                                     /* [dd]x e_j */
    for (int i = 0; i < 3; ++i) {
      double v = 0.0;
      for (int m = 0; m < 3; ++m) v += z->R[IX(i, m)] * (odx[m] + ddx[m]);
      dP[IX(i, j)] = -v;                                                    /* -R ([om]x [d]x + [dd]x) */
    }
  }
}

static int zeeman_follow(const double F[9], const double M[3], const double B[3], double *W, double P[9],
                         double A[81]) {
  follow_state z;
  double s[3], Q[9], c[3], RM[3];
  if (fe3d_polar(F, z.R, z.U, s, Q)) return FE3D_INVERTED;
  double trU = s[0] + s[1] + s[2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double y = 0.0;
      for (int k = 0; k < 3; ++k) y += Q[IX(i, k)] * Q[IX(j, k)] / (trU - s[k]); /* eigenvalues trU - s_k > 0 */
      z.Yi[IX(i, j)] = y;
    }
  z.M = M;
  for (int i = 0; i < 3; ++i) z.b[i] = z.R[IX(0, i)] * B[0] + z.R[IX(1, i)] * B[1] + z.R[IX(2, i)] * B[2]; /* R^T B */
  cross(M, z.b, c);
  matvec(z.Yi, c, z.d);
  matvec(z.R, M, RM);
  if (W) *W -= RM[0] * B[0] + RM[1] * B[1] + RM[2] * B[2];
  if (!P && !A) return 0;
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) {
      double w[3], dP[9];
      follow_direction(&z, k, l, w, A ? dP : NULL);
      if (P) P[IX(k, l)] -= z.d[0] * w[0] + z.d[1] * w[1] + z.d[2] * w[2]; /* dW = -d . axial */
      if (A)
        for (int r = 0; r < 9; ++r) A[9 * r + IX(k, l)] += dP[r];         /* column (k, l) */
    }
  return 0;
}

int fe3d_magnetic(const double F[9], const double M[3], const double B[3], int follow, double *W, double P[9],
                  double A[81]) {
  if (M[0] == 0.0 && M[1] == 0.0 && M[2] == 0.0) return 0;
  if (follow) return zeeman_follow(F, M, B, W, P, A);
  if (W) {                                                                  /* W = -B_i F_ij M_j */
    double FM[3];
    matvec(F, M, FM);
    *W -= FM[0] * B[0] + FM[1] * B[1] + FM[2] * B[2];
  }
  if (P)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) P[IX(i, j)] -= B[i] * M[j];               /* P_ij = -B_i M_j */
  return 0;
}
