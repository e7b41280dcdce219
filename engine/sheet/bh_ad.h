/* Small forward-mode automatic differentiation types for the sheet engine (module-private).
 *   bh_dual: value + 12 first derivatives (the Hessian of a hinge angle as the exact
 *            derivative of Liu & Paulino's closed-form gradient);
 *   bh_jet:  value + 6 first + 6 x 6 second derivatives (the Zeeman energy of a face triad, in
 *            the two edge vectors u = x_b - x_a, v = x_c - x_a).
 * Exact to rounding: no finite differences. SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_BH_AD_H
#define MF_BH_AD_H

#include "mf_private.h"

#include <math.h>

#define BH_ND 12
typedef struct { double v, d[BH_ND]; } bh_dual;

static inline bh_dual bd_const(double v) { bh_dual r; r.v = v; for (int i = 0; i < BH_ND; ++i) r.d[i] = 0; return r; }
static inline bh_dual bd_add(bh_dual a, bh_dual b) { a.v += b.v; for (int i = 0; i < BH_ND; ++i) a.d[i] += b.d[i]; return a; }
static inline bh_dual bd_sub(bh_dual a, bh_dual b) { a.v -= b.v; for (int i = 0; i < BH_ND; ++i) a.d[i] -= b.d[i]; return a; }
static inline bh_dual bd_mul(bh_dual a, bh_dual b) {
  bh_dual r; r.v = a.v * b.v;
  for (int i = 0; i < BH_ND; ++i) r.d[i] = a.v * b.d[i] + b.v * a.d[i];
  return r;
}
static inline bh_dual bd_scale(bh_dual a, double s) { a.v *= s; for (int i = 0; i < BH_ND; ++i) a.d[i] *= s; return a; }
static inline bh_dual bd_div(bh_dual a, bh_dual b) {
  bh_dual r; double ib = 1.0 / b.v; r.v = a.v * ib;
  for (int i = 0; i < BH_ND; ++i) r.d[i] = (a.d[i] - r.v * b.d[i]) * ib;
  return r;
}
static inline bh_dual bd_sqrt(bh_dual a) {
  bh_dual r; r.v = sqrt(a.v); double h = 0.5 / r.v;
  for (int i = 0; i < BH_ND; ++i) r.d[i] = a.d[i] * h;
  return r;
}
static inline void bd_cross(const bh_dual a[3], const bh_dual b[3], bh_dual c[3]) {
  c[0] = bd_sub(bd_mul(a[1], b[2]), bd_mul(a[2], b[1]));
  c[1] = bd_sub(bd_mul(a[2], b[0]), bd_mul(a[0], b[2]));
  c[2] = bd_sub(bd_mul(a[0], b[1]), bd_mul(a[1], b[0]));
}
static inline bh_dual bd_dot(const bh_dual a[3], const bh_dual b[3]) {
  return bd_add(bd_add(bd_mul(a[0], b[0]), bd_mul(a[1], b[1])), bd_mul(a[2], b[2]));
}

#define BH_NJ 6
typedef struct { double v, d[BH_NJ], h[BH_NJ * BH_NJ]; } bh_jet;

static inline bh_jet bj_const(double v) { bh_jet r; memset(&r, 0, sizeof r); r.v = v; return r; }
static inline bh_jet bj_add(bh_jet a, const bh_jet *b) {
  a.v += b->v;
  for (int i = 0; i < BH_NJ; ++i) a.d[i] += b->d[i];
  for (int i = 0; i < BH_NJ * BH_NJ; ++i) a.h[i] += b->h[i];
  return a;
}
static inline bh_jet bj_sub(bh_jet a, const bh_jet *b) {
  a.v -= b->v;
  for (int i = 0; i < BH_NJ; ++i) a.d[i] -= b->d[i];
  for (int i = 0; i < BH_NJ * BH_NJ; ++i) a.h[i] -= b->h[i];
  return a;
}
static inline bh_jet bj_mul(const bh_jet *a, const bh_jet *b) {
  bh_jet r; r.v = a->v * b->v;
  for (int i = 0; i < BH_NJ; ++i) r.d[i] = a->v * b->d[i] + b->v * a->d[i];
  for (int i = 0; i < BH_NJ; ++i)
    for (int j = 0; j < BH_NJ; ++j)
      r.h[i * BH_NJ + j] = a->v * b->h[i * BH_NJ + j] + b->v * a->h[i * BH_NJ + j] + a->d[i] * b->d[j] + b->d[i] * a->d[j];
  return r;
}
static inline bh_jet bj_scale(bh_jet a, double s) {
  a.v *= s;
  for (int i = 0; i < BH_NJ; ++i) a.d[i] *= s;
  for (int i = 0; i < BH_NJ * BH_NJ; ++i) a.h[i] *= s;
  return a;
}
/* f(a) with f, f', f'' at a.v */
static inline bh_jet bj_apply(const bh_jet *a, double f, double f1, double f2) {
  bh_jet r; r.v = f;
  for (int i = 0; i < BH_NJ; ++i) r.d[i] = f1 * a->d[i];
  for (int i = 0; i < BH_NJ; ++i)
    for (int j = 0; j < BH_NJ; ++j) r.h[i * BH_NJ + j] = f1 * a->h[i * BH_NJ + j] + f2 * a->d[i] * a->d[j];
  return r;
}
static inline bh_jet bj_rsqrt(const bh_jet *a) {  /* a^(-1/2) */
  double s = 1.0 / sqrt(a->v);
  return bj_apply(a, s, -0.5 * s / a->v, 0.75 * s / (a->v * a->v));
}
static inline void bj_cross(const bh_jet a[3], const bh_jet b[3], bh_jet c[3]) {
  for (int i = 0; i < 3; ++i) {
    int j = (i + 1) % 3, k = (i + 2) % 3;
    bh_jet p = bj_mul(&a[j], &b[k]), q = bj_mul(&a[k], &b[j]);
    c[i] = bj_sub(p, &q);
  }
}
static inline bh_jet bj_dot(const bh_jet a[3], const bh_jet b[3]) {
  bh_jet r = bj_mul(&a[0], &b[0]), t = bj_mul(&a[1], &b[1]);
  r = bj_add(r, &t);
  t = bj_mul(&a[2], &b[2]);
  return bj_add(r, &t);
}

#endif
