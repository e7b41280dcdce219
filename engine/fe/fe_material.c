/* FE materials at a point: energy density, first Piola stress S = dW/dF and tangent
 * D = d2W/dF2 in the 2D components f = (F11, F12, F21, F22), with F33 = t (plane strain:
 * t = 1; plane stress: t from dW/dt = 0, tangent condensed).
 *
 * Hyperelastic (isochoric split, 3D invariants of F = diag(F2, t)):
 *   W = C10 (J^-2/3 I1 - 3) + C01 (J^-4/3 I2 - 3) + vol(J),  theta = J - 1
 *   I1 = i1 + t^2, I2 = j2^2 + i1 t^2, J = j2 t,  i1 = |F2|^2, j2 = det F2.
 * Linear elastic: W = mu (eps:eps - tr(eps)^2 / 3) + vol(tr eps), eps = sym(F) - I.
 * vol: mixed p theta - p^2 / (2 K), or displacement K/2 theta^2.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_fe.h"

#include <math.h>
#include <string.h>

/* Full 5-component energy: q = (F11, F12, F21, F22, t). g [5], H [25] */
static int core_hyper(const fe_material *m, const double q[5], double p, int vol, double *W, double g[5],
                      double H[25], double *th, double dth[5]) {
  double F11 = q[0], F12 = q[1], F21 = q[2], F22 = q[3], t = q[4];
  double i1 = F11 * F11 + F12 * F12 + F21 * F21 + F22 * F22, j2 = F11 * F22 - F12 * F21;
  double I1 = i1 + t * t, I2 = j2 * j2 + i1 * t * t, J = j2 * t;
  if (!(J > 0.0)) return -1;
  double Jm23 = pow(J, -2.0 / 3.0), Jm43 = Jm23 * Jm23;
  double C10 = m->C10, C01 = m->C01;
  /* W(I1, I2, J) and its derivatives */
  double WI[3], WII[9];
  double w = C10 * (Jm23 * I1 - 3.0) + C01 * (Jm43 * I2 - 3.0);
  WI[0] = C10 * Jm23;                                                     /* dW/dI1 */
  WI[1] = C01 * Jm43;                                                     /* dW/dI2 */
  WI[2] = -2.0 / 3.0 * C10 * Jm23 / J * I1 - 4.0 / 3.0 * C01 * Jm43 / J * I2; /* dW/dJ */
  memset(WII, 0, sizeof WII);
  WII[0 * 3 + 2] = WII[2 * 3 + 0] = -2.0 / 3.0 * C10 * Jm23 / J;
  WII[1 * 3 + 2] = WII[2 * 3 + 1] = -4.0 / 3.0 * C01 * Jm43 / J;
  WII[8] = 10.0 / 9.0 * C10 * Jm23 / (J * J) * I1 + 28.0 / 9.0 * C01 * Jm43 / (J * J) * I2;
  if (vol == FE_VOL_MIXED) {
    w += p * (J - 1.0) - 0.5 * p * p / m->K;                               /* p theta - p^2/2K */
    WI[2] += p;
  } else {
    w += 0.5 * m->K * (J - 1.0) * (J - 1.0);                               /* K/2 theta^2 */
    WI[2] += m->K * (J - 1.0);
    WII[8] += m->K;
  }
  /* stage B: (I1, I2, J) of r = (i1, j2, t) */
  double dI[3][3] = {{1.0, 0.0, 2.0 * t}, {t * t, 2.0 * j2, 2.0 * i1 * t}, {0.0, t, j2}};
  double Wr[3], Wrr[9];
  for (int a = 0; a < 3; ++a) {
    Wr[a] = 0.0;
    for (int k = 0; k < 3; ++k) Wr[a] += WI[k] * dI[k][a];                 /* W_r = dI^T W_I */
  }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) s += dI[k][a] * WII[k * 3 + l] * dI[l][b];
      Wrr[a * 3 + b] = s;                                                  /* dI^T W_II dI */
    }
  Wrr[2 * 3 + 2] += 2.0 * WI[0] + 2.0 * i1 * WI[1];                        /* + W_I1 I1_tt + W_I2 I2_tt */
  Wrr[1 * 3 + 1] += 2.0 * WI[1];                                           /* + W_I2 I2_jj */
  Wrr[0 * 3 + 2] += 2.0 * t * WI[1];                                       /* + W_I2 I2_it */
  Wrr[2 * 3 + 0] += 2.0 * t * WI[1];
  Wrr[1 * 3 + 2] += WI[2];                                                 /* + W_J J_jt */
  Wrr[2 * 3 + 1] += WI[2];
  /* stage C: r of q */
  double dr[3][5] = {{2 * F11, 2 * F12, 2 * F21, 2 * F22, 0}, {F22, -F21, -F12, F11, 0}, {0, 0, 0, 0, 1}};
  *W = w;
  for (int a = 0; a < 5; ++a) {
    g[a] = 0.0;
    for (int k = 0; k < 3; ++k) g[a] += Wr[k] * dr[k][a];
  }
  if (H) {
    for (int a = 0; a < 5; ++a)
      for (int b = 0; b < 5; ++b) {
        double s = 0.0;
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l) s += dr[k][a] * Wrr[k * 3 + l] * dr[l][b];
        H[a * 5 + b] = s;
      }
    for (int a = 0; a < 4; ++a) H[a * 5 + a] += 2.0 * Wr[0];              /* W_i1 d2 i1 */
    H[0 * 5 + 3] += Wr[1]; H[3 * 5 + 0] += Wr[1];                          /* W_j2 d2 j2 */
    H[1 * 5 + 2] -= Wr[1]; H[2 * 5 + 1] -= Wr[1];
  }
  if (th) {
    *th = J - 1.0;
    double dJ[5] = {F22 * t, -F21 * t, -F12 * t, F11 * t, j2};
    memcpy(dth, dJ, sizeof dJ);
  }
  return 0;
}

static int core_linear(const fe_material *m, const double q[5], double p, int vol, double *W, double g[5],
                       double H[25], double *th, double dth[5]) {
  double e11 = q[0] - 1.0, e22 = q[3] - 1.0, e33 = q[4] - 1.0, e12 = 0.5 * (q[1] + q[2]);
  double tr = e11 + e22 + e33, mu = m->G;
  double w = mu * (e11 * e11 + e22 * e22 + e33 * e33 + 2.0 * e12 * e12 - tr * tr / 3.0);
  double dv = 0.0, ddv = 0.0;
  if (vol == FE_VOL_MIXED) { w += p * tr - 0.5 * p * p / m->K; dv = p; }
  else { w += 0.5 * m->K * tr * tr; dv = m->K * tr; ddv = m->K; }
  *W = w;
  g[0] = mu * (2.0 * e11 - 2.0 * tr / 3.0) + dv;
  g[3] = mu * (2.0 * e22 - 2.0 * tr / 3.0) + dv;
  g[4] = mu * (2.0 * e33 - 2.0 * tr / 3.0) + dv;
  g[1] = g[2] = 2.0 * mu * e12;
  if (H) {
    memset(H, 0, 25 * sizeof *H);
    int d[3] = {0, 3, 4};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) H[d[a] * 5 + d[b]] = mu * ((a == b ? 2.0 : 0.0) - 2.0 / 3.0) + ddv;
    H[1 * 5 + 1] = H[2 * 5 + 2] = H[1 * 5 + 2] = H[2 * 5 + 1] = mu;
  }
  if (th) {
    *th = tr;
    double dt[5] = {1, 0, 0, 1, 1};
    memcpy(dth, dt, sizeof dt);
  }
  return 0;
}

static int core(const fe_material *m, const double q[5], double p, int vol, double *W, double g[5], double H[25],
                double *th, double dth[5]) {
  return m->model == FE_MAT_LIN ? core_linear(m, q, p, vol, W, g, H, th, dth)
                                : core_hyper(m, q, p, vol, W, g, H, th, dth);
}

int fe_material_eval(const fe_material *m, const double f[4], double p, int vol, int plane_stress, double *t33,
                     double *W, double S[4], double D[16], double *theta, double dtheta[4], double *S33) {
  double q[5] = {f[0], f[1], f[2], f[3], 1.0}, g[5], H[25], th = 0.0, dth[5];
  if (plane_stress) {
    double t = (t33 && *t33 > 0) ? *t33 : 1.0;
    int ok = 0;
    for (int it = 0; it < 50; ++it) {                     /* dW/dt = 0: S33 = 0 */
      q[4] = t;
      if (core(m, q, p, vol, W, g, H, NULL, NULL)) { t *= 1.5; continue; }
      double dt = -g[4] / H[24];
      if (!(H[24] > 0)) return -1;
      while (t + dt <= 0.0) dt *= 0.5;
      t += dt;
      if (fabs(dt) <= 1e-14 * t) { ok = 1; break; }
    }
    if (!ok) return -1;
    q[4] = t;
    if (t33) *t33 = t;
  }
  if (core(m, q, p, vol, W, g, H, theta ? &th : NULL, dth)) return -1;
  for (int a = 0; a < 4; ++a) S[a] = g[a];
  if (S33) *S33 = g[4];
  if (D) {
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) D[a * 4 + b] = H[a * 5 + b];
    if (plane_stress)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) D[a * 4 + b] -= H[a * 5 + 4] * H[4 * 5 + b] / H[24]; /* condense t */
  }
  if (theta) {
    *theta = th;
    for (int a = 0; a < 4; ++a) dtheta[a] = dth[a];
  }
  return 0;
}

int fe_magnetic(const double f[4], const double M[2], const double B[2], int follow, double *W, double S[4],
                double D[16]) {
  if (M[0] == 0.0 && M[1] == 0.0) return 0;
  if (!follow) {
    /* W = -(F M) . B = -B_a F_ab M_b: S_ab = -B_a M_b, no tangent */
    if (W) *W -= B[0] * (f[0] * M[0] + f[1] * M[1]) + B[1] * (f[2] * M[0] + f[3] * M[1]);
    if (S) { S[0] -= B[0] * M[0]; S[1] -= B[0] * M[1]; S[2] -= B[1] * M[0]; S[3] -= B[1] * M[1]; }
    return 0;
  }
  /* R = rot(phi), phi = atan2(F21 - F12, F11 + F22); W = -(a cos phi + b sin phi) */
  double x = f[0] + f[3], y = f[2] - f[1], r2 = x * x + y * y;
  if (!(r2 > 0.0)) return -1;
  double r = sqrt(r2), c = x / r, s = y / r;
  double a = M[0] * B[0] + M[1] * B[1], b = M[0] * B[1] - M[1] * B[0];
  double Wp = a * s - b * c, Wpp = a * c + b * s;                          /* dW/dphi, d2W/dphi2 */
  double px = -y / r2, py = x / r2;                                        /* dphi/dx, dphi/dy */
  double pxx = 2.0 * x * y / (r2 * r2), pyy = -pxx, pxy = (y * y - x * x) / (r2 * r2);
  double dx[4] = {1, 0, 0, 1}, dy[4] = {0, -1, 1, 0}, pf[4];
  for (int k = 0; k < 4; ++k) pf[k] = px * dx[k] + py * dy[k];
  if (W) *W -= a * c + b * s;
  if (S) for (int k = 0; k < 4; ++k) S[k] += Wp * pf[k];
  if (D)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        D[i * 4 + j] += Wpp * pf[i] * pf[j] +
                        Wp * (pxx * dx[i] * dx[j] + pyy * dy[i] * dy[j] + pxy * (dx[i] * dy[j] + dy[i] * dx[j]));
  return 0;
}
