/* The effect catalog (docs/physics.md) in the MEK engine: optional energy terms with analytic
 * gradients and Hessians.
 *   hinge-stiffening       1/4 k beta d^4 added to each crease's 1/2 k d^2
 *   induced-magnetization  -1/2 (chi V / mu0) (B . R(phi) e)^2
 *   particle-rotation      moments turn by psi_i relative to their body: 1/2 kappa V psi_i^2
 *   field-gradient         B(x) = B (1 + g (x - L/2)) at each magnet's centre
 *   patch-interaction      dipole-dipole energy between sub-dipoles of different patches
 *   crease-stiffness:k     factor on crease k;  patch-magnetization:i  factor on patch i
 *   gravity                g and its direction (the pattern's densities)
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mek_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Read the pattern's <effects> into m->fx. The facade has checked each against the catalog
 * (implemented here, values within bounds, locations in range). */
int mf_mek_effects_configure(mf_mek *m) {
  const mf_pattern *p = m->pattern;
  mf_effects *fx = &m->fx;
  mf_crease *cr = NULL;
  int nc = 0, err = 0, np = mf_pattern_n_patches(p);
  fx->chi = 0.0; fx->beta = 0.0; fx->kappa = INFINITY; fx->grad = 0.0; fx->inter = 0.0;
  MF_CALL_GOTO(mf_pattern_creases(p, &cr, &nc));
  fx->n_crease_factor = nc;
  fx->n_patch_factor = np;
  MF_MALLOC_GOTO(fx->crease_factor, nc, double);
  MF_MALLOC_GOTO(fx->patch_factor, np, double);
  for (int k = 0; k < nc; ++k) fx->crease_factor[k] = 1.0;
  for (int i = 0; i < np; ++i) fx->patch_factor[i] = 1.0;
  for (int i = 0; i < mf_pattern_n_effects(p); ++i) {
    const mf_effect *e = mf_pattern_effect(p, i);
    const mf_effect_info *info = mf_effect_find(e->name);
    double v0 = mf_effect_value(info, e->params, e->n_params, 0);
    switch (info->id) {
    case MF_EFFECT_GRAVITY:
      fx->gravity = 1;
      m->g = m->g0 = v0;
      fx->g_angle = mf_effect_value(info, e->params, e->n_params, 1) * MF_PI / 180.0;
      break;
    case MF_EFFECT_INDUCED_MAGNETIZATION: fx->induced = 1; fx->chi = v0; break;
    case MF_EFFECT_HINGE_STIFFENING: fx->stiffening = 1; fx->beta = v0; break;
    case MF_EFFECT_PARTICLE_ROTATION: fx->rotation = 1; fx->kappa = v0; break;
    case MF_EFFECT_FIELD_GRADIENT: fx->gradient = 1; fx->grad = v0; break;
    case MF_EFFECT_PATCH_INTERACTION: fx->interaction = 1; fx->inter = v0; break;
    case MF_EFFECT_CREASE_STIFFNESS:
      if (e->location >= 1 && e->location <= nc) fx->crease_factor[e->location - 1] = v0;
      break;
    case MF_EFFECT_PATCH_MAGNETIZATION:
      if (e->location >= 1 && e->location <= np) fx->patch_factor[e->location - 1] = v0;
      break;
    default: break;                                    /* not an MEK effect: refused by the facade */
    }
  }
done:
  mf_free(cr);
  return err;
}

/* the storage of parameter k of an effect, and the factor from the catalog's unit to it */
static double *effect_slot(mf_mek *m, const mf_effect_ref *r, double *scale) {
  mf_effects *fx = &m->fx;
  *scale = 1.0;
  switch (r->info->id) {
  case MF_EFFECT_GRAVITY:
    if (r->param == 1) { *scale = MF_PI / 180.0; return &fx->g_angle; }   /* the angle in degrees */
    return &m->g;
  case MF_EFFECT_INDUCED_MAGNETIZATION: return &fx->chi;
  case MF_EFFECT_HINGE_STIFFENING: return &fx->beta;
  case MF_EFFECT_PARTICLE_ROTATION: return &fx->kappa;
  case MF_EFFECT_FIELD_GRADIENT: return &fx->grad;
  case MF_EFFECT_PATCH_INTERACTION: return &fx->inter;
  case MF_EFFECT_CREASE_STIFFNESS: return &fx->crease_factor[r->location - 1];
  case MF_EFFECT_PATCH_MAGNETIZATION: return &fx->patch_factor[r->location - 1];
  default: return NULL;
  }
}

int mf_mek_effect_param(mf_mek *m, const mf_effect_ref *r, double *get, const double *set) {
  double scale;
  double *slot = effect_slot(m, r, &scale);
  MF_CHECK(slot != NULL, MF_ERR_INTERNAL, "parameter of %s: not an MEK effect", r->info->name);
  if (get) *get = *slot / scale;
  if (set) {
    *slot = *set * scale;
    if (r->info->id == MF_EFFECT_GRAVITY && r->param == 0) m->g0 = m->g;
  }
  return 0;
}

/* ---- small forward-mode second-order AD for local functions of up to 4 scalars ---- */

#define AD_N 4
typedef struct { double v, g[AD_N], h[AD_N][AD_N]; } ad;

static ad ad_const(double v) { ad a; memset(&a, 0, sizeof a); a.v = v; return a; }
static ad ad_var(double v, int i) { ad a = ad_const(v); a.g[i] = 1.0; return a; }
static ad ad_add(ad a, ad b) {
  ad c;
  c.v = a.v + b.v;
  for (int i = 0; i < AD_N; ++i) { c.g[i] = a.g[i] + b.g[i]; for (int j = 0; j < AD_N; ++j) c.h[i][j] = a.h[i][j] + b.h[i][j]; }
  return c;
}
static ad ad_scale(ad a, double s) {
  a.v *= s;
  for (int i = 0; i < AD_N; ++i) { a.g[i] *= s; for (int j = 0; j < AD_N; ++j) a.h[i][j] *= s; }
  return a;
}
static ad ad_mul(ad a, ad b) {
  ad c;
  c.v = a.v * b.v;
  for (int i = 0; i < AD_N; ++i) c.g[i] = a.g[i] * b.v + a.v * b.g[i];
  for (int i = 0; i < AD_N; ++i)
    for (int j = 0; j < AD_N; ++j) c.h[i][j] = a.h[i][j] * b.v + a.v * b.h[i][j] + a.g[i] * b.g[j] + a.g[j] * b.g[i];
  return c;
}
/* f(a) with f, f', f'' given */
static ad ad_chain(ad a, double f, double f1, double f2) {
  ad c;
  c.v = f;
  for (int i = 0; i < AD_N; ++i) c.g[i] = f1 * a.g[i];
  for (int i = 0; i < AD_N; ++i)
    for (int j = 0; j < AD_N; ++j) c.h[i][j] = f1 * a.h[i][j] + f2 * a.g[i] * a.g[j];
  return c;
}
static ad ad_cos(ad a) { return ad_chain(a, cos(a.v), -sin(a.v), -cos(a.v)); }
static ad ad_sin(ad a) { return ad_chain(a, sin(a.v), cos(a.v), -sin(a.v)); }
static ad ad_powr(ad a, double p) {
  double f = pow(a.v, p), f1 = p * f / a.v;                /* one pow: f' = p f / a, f'' = (p - 1) f' / a */
  return ad_chain(a, f, f1, (p - 1.0) * f1 / a.v);
}

/* ---- kinematics of points carried by the chain: p = node(piece) + R(theta_a) d ----
 * The node positions (prefix sums of the piece vectors) and their Jacobians are computed once
 * per evaluation; second derivatives are gathered as weights per node and applied per piece. */

typedef struct { int piece, a; double d[2]; } carried;

typedef struct {
  int n, np;
  double *P;   /* [2 (np+1)] node positions */
  double *J;   /* [(np+1) 2 n] node Jacobians: J[(t*2 + k)*n + i] */
  double *W;   /* [2 (np+1)] Hessian weights per node */
  double *scratch; /* [10 n] */
} chain_cache;

static void cache_build(const mf_mek *m, const double *x, chain_cache *c) {
  int n = m->n_var, np = m->n_pieces;
  c->n = n;
  c->np = np;
  c->P = m->fx_work;
  c->W = c->P + 2 * (np + 1);
  c->J = c->W + 2 * (np + 1);
  c->scratch = c->J + (size_t)(np + 1) * 2 * n;
  memset(c->P, 0, 2 * sizeof(double));
  memset(c->W, 0, (size_t)(2 * (np + 1)) * sizeof(double));
  memset(c->J, 0, (size_t)(2 * n) * sizeof(double));
  double ex[2] = {1, 0}, ey[2] = {0, 1};
  for (int t = 0; t < np; ++t) {
    double *Jt = c->J + (size_t)t * 2 * n, *Jn = Jt + 2 * n;
    memcpy(Jn, Jt, (size_t)(2 * n) * sizeof(double));
    double vx = 0, vy = 0;
    mf_mek_add_piece(&m->pieces[t], x, ex, &vx, Jn, NULL);
    mf_mek_add_piece(&m->pieces[t], x, ey, &vy, Jn + n, NULL);
    c->P[2 * (t + 1)] = c->P[2 * t] + vx;
    c->P[2 * (t + 1) + 1] = c->P[2 * t + 1] + vy;
  }
}

/* position and Jacobian rows (Jx, Jy: n each) of a carried point */
static void carried_pos_jac(const mf_mek *m, const double *x, const chain_cache *c, const carried *q, double p[2],
                            double *Jx, double *Jy) {
  int n = c->n;
  memcpy(Jx, c->J + (size_t)q->piece * 2 * n, (size_t)n * sizeof(double));
  memcpy(Jy, c->J + (size_t)q->piece * 2 * n + n, (size_t)n * sizeof(double));
  double th = var_of(x, q->a), co = cos(th), si = sin(th);
  p[0] = c->P[2 * q->piece] + co * q->d[0] - si * q->d[1];
  p[1] = c->P[2 * q->piece + 1] + si * q->d[0] + co * q->d[1];
  if (q->a >= 0) {
    Jx[q->a] += -si * q->d[0] - co * q->d[1];
    Jy[q->a] += co * q->d[0] - si * q->d[1];
  }
  (void)m;
}

/* H += w . d2p/dx2 of a carried point: local part now, chain part gathered at its node */
static void carried_hess(const mf_mek *m, const double *x, chain_cache *c, const carried *q, const double w[2], mf_band *H) {
  c->W[2 * q->piece] += w[0];
  c->W[2 * q->piece + 1] += w[1];
  mf_mek_add_rot(q->a, -1, q->d, x, w, NULL, NULL, H);
  (void)m;
}

/* apply the gathered weights: a piece t feels the weights of every node after it */
static void cache_flush(const mf_mek *m, const double *x, chain_cache *c, mf_band *H) {
  double acc[2] = {0, 0};
  for (int t = c->np - 1; t >= 0; --t) {
    acc[0] += c->W[2 * (t + 1)];
    acc[1] += c->W[2 * (t + 1) + 1];
    if (acc[0] != 0.0 || acc[1] != 0.0) mf_mek_add_piece(&m->pieces[t], x, acc, NULL, NULL, H);
  }
}

/* Scatter a local function U(q_0..q_3) with dq_k/dx = Q[k] (dense rows of n), and
 * d2q_k/dx2 supplied through callbacks, into g and H. */
typedef struct { double *rows[AD_N]; int nq; } local_map;

static void scatter(const mf_mek *m, const ad *U, const local_map *L, double *E, double *g, mf_band *H) {
  int n = m->n_var;
  if (E) *E += U->v;
  if (g)
    for (int k = 0; k < L->nq; ++k)
      for (int i = 0; i < n; ++i) g[i] += U->g[k] * L->rows[k][i];
  if (H)
    for (int k = 0; k < L->nq; ++k)
      for (int l = 0; l < L->nq; ++l) {
        double h = U->h[k][l];
        if (h == 0.0) continue;
        for (int i = 0; i < n; ++i) {
          double a = h * L->rows[k][i];
          if (a == 0.0) continue;
          for (int j = 0; j <= i; ++j)
            if (L->rows[l][j] != 0.0) mf_band_add(H, i, j, a * L->rows[l][j] * (i == j ? 1.0 : 1.0));
        }
      }
}
/* note on scatter's Hessian: sum_kl U_kl q_k,i q_l,j for i >= j covers each unordered pair once
 * because the (k,l) sum is over all ordered pairs; mf_band_add stores (i,j) symmetric. */

/* moment angle phi = theta_a + psi as a row */
static void angle_row(const mf_mek *m, const mf_magnet *g2, double *row) {
  memset(row, 0, (size_t)m->n_var * sizeof *row);
  if (g2->a >= 0) row[g2->a] = 1.0;
  if (g2->psi >= 0) row[g2->psi] = 1.0;
}

static double magnet_factor(const mf_mek *m, const mf_magnet *g2) {
  return m->M * (g2->patch >= 0 && m->fx.patch_factor ? m->fx.patch_factor[g2->patch] : 1.0);
}

/* field gradient: -B (1 + g (x_c - L/2)) (m(phi) . d) - the uniform part is in eval_energy, so add
 * only -B g (x_c - L/2) (m . d) here */
static void eval_gradient(const mf_mek *m, double B, const double *x, chain_cache *cc, double *E, double *g, mf_band *H) {
  int n = m->n_var;
  double *Jx = cc->scratch, *Jy = Jx + n, *arow = Jy + n;
  for (int i = 0; i < m->n_magnets; ++i) {
    const mf_magnet *g2 = &m->magnets[i];
    const mf_point *pt = &m->points[g2->point];
    carried c = {pt->piece, pt->a, {pt->d[0], pt->d[1]}};
    double p[2];
    carried_pos_jac(m, x, cc, &c, p, Jx, Jy);
    angle_row(m, g2, arow);
    double f = magnet_factor(m, g2);
    double phi = var_of(x, g2->a) + var_of(x, g2->psi);
    ad X = ad_var(p[0] - 0.5 * m->length, 0), P = ad_var(phi, 1);
    /* m . d = f (cos phi (mr . d) + sin phi (J mr . d)) */
    double mr[2] = {f * g2->m_ref[0], f * g2->m_ref[1]};
    double a0 = mr[0] * m->field_dir[0] + mr[1] * m->field_dir[1];
    double a1 = -mr[1] * m->field_dir[0] + mr[0] * m->field_dir[1];
    ad md = ad_add(ad_scale(ad_cos(P), a0), ad_scale(ad_sin(P), a1));
    ad U = ad_scale(ad_mul(X, md), -B * m->fx.grad);
    local_map L = {{Jx, arow, NULL, NULL}, 2};
    scatter(m, &U, &L, E, g, H);
    if (H) { double w[2] = {U.g[0], 0.0}; carried_hess(m, x, cc, &c, w, H); }
  }
}

/* dipole-dipole interaction between sub-dipoles of different patches */
#define N_SUB 3
static void eval_interaction(const mf_mek *m, const double *x, chain_cache *cc, double *E, double *g, mf_band *H) {
  int n = m->n_var;
  double *J1x = cc->scratch, *J1y = J1x + n, *J2x = J1y + n, *J2y = J2x + n, *r1 = J2y + n, *r2 = r1 + n;
  double *rx = r2 + n, *ry = rx + n;
  const double k0 = m->fx.inter * MF_MU0 / (4.0 * MF_PI);
  for (int i = 0; i < m->n_magnets; ++i)
    for (int j = i + 1; j < m->n_magnets; ++j) {
      const mf_magnet *A = &m->magnets[i], *Bm = &m->magnets[j];
      if (A->patch < 0 || Bm->patch < 0) continue;
      const mf_point *pa = &m->points[A->point], *pb = &m->points[Bm->point];
      double fa = magnet_factor(m, A) / N_SUB, fb = magnet_factor(m, Bm) / N_SUB;
      angle_row(m, A, r1);
      angle_row(m, Bm, r2);
      ad Pa = ad_var(var_of(x, A->a) + var_of(x, A->psi), 2), Pb = ad_var(var_of(x, Bm->a) + var_of(x, Bm->psi), 3);
      ad ca_ = ad_cos(Pa), sa_ = ad_sin(Pa), cb_ = ad_cos(Pb), sb_ = ad_sin(Pb);
      /* m = f R(phi) m_ref */
      ad m1x = ad_add(ad_scale(ca_, fa * A->m_ref[0]), ad_scale(sa_, -fa * A->m_ref[1]));
      ad m1y = ad_add(ad_scale(sa_, fa * A->m_ref[0]), ad_scale(ca_, fa * A->m_ref[1]));
      ad m2x = ad_add(ad_scale(cb_, fb * Bm->m_ref[0]), ad_scale(sb_, -fb * Bm->m_ref[1]));
      ad m2y = ad_add(ad_scale(sb_, fb * Bm->m_ref[0]), ad_scale(cb_, fb * Bm->m_ref[1]));
      ad mm = ad_add(ad_mul(m1x, m2x), ad_mul(m1y, m2y));
      if (!g && !H) {                                  /* energy only (line searches): plain doubles */
        for (int sa = 0; sa < N_SUB; ++sa)
          for (int sb = 0; sb < N_SUB; ++sb) {
            carried ca = {pa->piece, pa->a, {pa->d[0] + A->len * ((sa + 0.5) / N_SUB - 0.5), pa->d[1]}};
            carried cb = {pb->piece, pb->a, {pb->d[0] + Bm->len * ((sb + 0.5) / N_SUB - 0.5), pb->d[1]}};
            double p1[2], p2[2];
            carried_pos_jac(m, x, cc, &ca, p1, J1x, J1y);
            carried_pos_jac(m, x, cc, &cb, p2, J2x, J2y);
            double rxv = p2[0] - p1[0], ryv = p2[1] - p1[1], rr = rxv * rxv + ryv * ryv;
            double a1 = m1x.v * rxv + m1y.v * ryv, a2 = m2x.v * rxv + m2y.v * ryv;
            double ir3 = 1.0 / (rr * sqrt(rr));
            if (E) *E += k0 * ir3 * (mm.v - 3.0 * a1 * a2 / rr);
          }
        continue;
      }
      for (int sa = 0; sa < N_SUB; ++sa)
        for (int sb = 0; sb < N_SUB; ++sb) {
          carried ca = {pa->piece, pa->a, {pa->d[0] + A->len * ((sa + 0.5) / N_SUB - 0.5), pa->d[1]}};
          carried cb = {pb->piece, pb->a, {pb->d[0] + Bm->len * ((sb + 0.5) / N_SUB - 0.5), pb->d[1]}};
          double p1[2], p2[2];
          carried_pos_jac(m, x, cc, &ca, p1, J1x, J1y);
          carried_pos_jac(m, x, cc, &cb, p2, J2x, J2y);
          for (int k = 0; k < n; ++k) { rx[k] = J2x[k] - J1x[k]; ry[k] = J2y[k] - J1y[k]; }
          ad Rx = ad_var(p2[0] - p1[0], 0), Ry = ad_var(p2[1] - p1[1], 1);
          ad r2_ = ad_add(ad_mul(Rx, Rx), ad_mul(Ry, Ry));
          ad m1r = ad_add(ad_mul(m1x, Rx), ad_mul(m1y, Ry)), m2r = ad_add(ad_mul(m2x, Rx), ad_mul(m2y, Ry));
          /* U = k0 [ (m1.m2) / r^3 - 3 (m1.r)(m2.r) / r^5 ] */
          ad U = ad_add(ad_mul(mm, ad_powr(r2_, -1.5)), ad_scale(ad_mul(ad_mul(m1r, m2r), ad_powr(r2_, -2.5)), -3.0));
          U = ad_scale(U, k0);
          local_map L = {{rx, ry, r1, r2}, 4};
          scatter(m, &U, &L, E, g, H);
          if (H) {
            double w[2] = {U.g[0], U.g[1]}, wm[2] = {-U.g[0], -U.g[1]};
            carried_hess(m, x, cc, &cb, w, H);
            carried_hess(m, x, cc, &ca, wm, H);
          }
        }
    }
}

void mf_mek_eval_effects(const mf_mek *m, double B, const double *x, double *E, double *g, mf_band *H) {
  const mf_effects *fx = &m->fx;
  double Es = m->E / m->E0;
  if (fx->stiffening && fx->beta != 0.0)
    for (int i = 0; i < m->n_creases; ++i) {
      const mf_spring *s = &m->springs[i];
      double k = Es * s->k * fx->crease_factor[i] * fx->beta, d = var_of(x, s->b) - var_of(x, s->a);
      double d2 = d * d;
      if (E) *E += 0.25 * k * d2 * d2;                 /* 1/4 k beta d^4 */
      if (g) { if (s->b >= 0) g[s->b] += k * d2 * d; if (s->a >= 0) g[s->a] -= k * d2 * d; }
      if (H) {
        double h = 3.0 * k * d2;
        if (s->b >= 0) mf_band_add(H, s->b, s->b, h);
        if (s->a >= 0) mf_band_add(H, s->a, s->a, h);
        if (s->a >= 0 && s->b >= 0) mf_band_add(H, s->a, s->b, -h);
      }
    }
  if (fx->induced && fx->chi != 0.0)
    for (int i = 0; i < m->n_magnets; ++i) {
      const mf_magnet *g2 = &m->magnets[i];
      double c = 0.5 * fx->chi * g2->vol / MF_MU0;     /* E = -c (B . R(phi) e)^2 */
      double phi = var_of(x, g2->a) + var_of(x, g2->psi), co = cos(phi), si = sin(phi);
      double re[2] = {co * g2->e[0] - si * g2->e[1], si * g2->e[0] + co * g2->e[1]};
      double u = B * (m->field_dir[0] * re[0] + m->field_dir[1] * re[1]);
      double u1 = B * (-m->field_dir[0] * re[1] + m->field_dir[1] * re[0]);
      if (E) *E -= c * u * u;
      int idx[2] = {g2->a, g2->psi};
      for (int a = 0; a < 2; ++a) {
        if (idx[a] < 0) continue;
        if (g) g[idx[a]] -= 2.0 * c * u * u1;
        if (H)
          for (int b = 0; b <= a; ++b)
            if (idx[b] >= 0) mf_band_add(H, idx[a], idx[b], -2.0 * c * (u1 * u1 - u * u));
      }
    }
  if (fx->rotation && isfinite(fx->kappa))
    for (int i = 0; i < m->n_magnets; ++i) {
      const mf_magnet *g2 = &m->magnets[i];
      if (g2->psi < 0) continue;
      double k = fx->kappa * g2->vol, psi = x[g2->psi];
      if (E) *E += 0.5 * k * psi * psi;                /* 1/2 kappa V psi^2 */
      if (g) g[g2->psi] += k * psi;
      if (H) mf_band_add(H, g2->psi, g2->psi, k);
    }
  if ((fx->gradient && fx->grad != 0.0) || (fx->interaction && fx->inter != 0.0)) {
    chain_cache cc;
    cache_build(m, x, &cc);                            /* m->fx_work is allocated with the model */
    if (fx->gradient && fx->grad != 0.0) eval_gradient(m, B, x, &cc, E, g, H);
    if (fx->interaction && fx->inter != 0.0) eval_interaction(m, x, &cc, E, g, H);
    if (H) cache_flush(m, x, &cc, H);
  }
}
