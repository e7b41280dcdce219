/* The minimum-energy kinematic (MEK) engine (docs/physics.md).
 *
 * Rigid segments joined by creases. A crease of rest length L between bodies of angles a
 * and b is a circular arc: chord = L (1 + s) sinc((b - a)/2) e((a + b)/2), e(t) = (cos t, sin t),
 * where s is its axial strain (an unknown only when the end position is prescribed, so that
 * a closed chain can fold by stretching its creases). Energy
 *   Pi = sum 1/2 k_k (theta_k - theta_(k-1))^2 + sum 1/2 E A L s^2 - sum m_i . B - sum m_q g . x_q
 * with constraints tip(x) = target handled by Lagrange multipliers (the reaction force).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mek_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- building */

typedef struct {
  int cap_pieces, cap_points, cap_magnets, cap_springs, cap_stretches;
} build_caps;

static int grow_to(void **arr, int *cap, int n, size_t item) {
  if (n < *cap) return 0;
  int nc = *cap ? 2 * *cap : 16;
  void *q = mf_realloc(*arr, (size_t)nc * item);
  MF_CHECK(q != NULL, MF_ERR_MEMORY, "out of memory building the MEK chain");
  *arr = q;
  *cap = nc;
  return 0;
}

static int add_piece(mf_mek *m, build_caps *c, mf_piece_kind kind, int a, int b, int s, double L) {
  MF_CALL(grow_to((void **)&m->pieces, &c->cap_pieces, m->n_pieces, sizeof(mf_piece)));
  mf_piece *p = &m->pieces[m->n_pieces++];
  p->kind = kind; p->a = a; p->b = b; p->s = s; p->L = L;
  return 0;
}

static int add_point(mf_mek *m, build_caps *c, int piece, int on_arc, int a, double dx, double dy, double mass) {
  MF_CALL(grow_to((void **)&m->points, &c->cap_points, m->n_points, sizeof(mf_point)));
  mf_point *q = &m->points[m->n_points++];
  q->piece = piece; q->on_arc = on_arc; q->a = a; q->d[0] = dx; q->d[1] = dy; q->mass = mass;
  return 0;
}

/* a magnet of remanence M, volume vol, easy axis e (unit) on the body of angle a */
static int add_magnet(mf_mek *m, build_caps *c, int a, int psi, double M, double vol, const double e[2], double len,
                      int patch, int point) {
  MF_CALL(grow_to((void **)&m->magnets, &c->cap_magnets, m->n_magnets, sizeof(mf_magnet)));
  mf_magnet *g = &m->magnets[m->n_magnets++];
  g->a = a; g->psi = psi;
  g->m_ref[0] = M * vol * e[0]; g->m_ref[1] = M * vol * e[1];
  g->e[0] = e[0]; g->e[1] = e[1];
  g->vol = vol; g->len = len; g->patch = patch; g->point = point;
  return 0;
}

static int add_spring(mf_mek *m, build_caps *c, int a, int b, double k) {
  MF_CALL(grow_to((void **)&m->springs, &c->cap_springs, m->n_springs, sizeof(mf_spring)));
  mf_spring *s = &m->springs[m->n_springs++];
  s->a = a; s->b = b; s->k = k;
  if (k > m->k_max) m->k_max = k;
  return 0;
}

static int add_stretch(mf_mek *m, build_caps *c, int s, double k) {
  MF_CALL(grow_to((void **)&m->stretches, &c->cap_stretches, m->n_stretches, sizeof(mf_stretch)));
  m->stretches[m->n_stretches].s = s;
  m->stretches[m->n_stretches].k = k;
  m->n_stretches++;
  return 0;
}

/* The patterned strip: [s_1] theta_1 [s_2] theta_2 ... (stretches only for closed chains). */
static int build_patched(mf_mek *m, build_caps *c) {
  const mf_pattern *p = m->pattern;
  const mf_strip *st = mf_pattern_strip(p);
  const mf_material *sm = mf_pattern_material(p, st->material);
  mf_crease *cr = NULL;
  int err = 0, nc = 0, np = mf_pattern_n_patches(p);
  int extensible = m->n_con > 0;
  double hs = st->thickness, w = st->width, rho_s = sm->density;
  MF_CALL_GOTO(mf_pattern_creases(p, &cr, &nc));
  int prev = -1, var = 0;
  for (int k = 0; k < nc; ++k) {
    int s = extensible ? var++ : -1;
    int b = (k < np) ? var++ : -1;          /* the crease after the last patch ends at the clamp */
    int psi = (k < np && m->fx.rotation) ? var++ : -1;
    MF_CALL_GOTO(add_piece(m, c, PIECE_ARC, prev, b, s, cr[k].length));
    MF_CALL_GOTO(add_point(m, c, m->n_pieces - 1, 1, -1, 0, 0, rho_s * w * hs * cr[k].length));
    MF_CALL_GOTO(add_spring(m, c, prev, b, cr[k].stiffness));
    if (s >= 0) MF_CALL_GOTO(add_stretch(m, c, s, m->E0 * w * hs * cr[k].length));
    if (k < np) {
      const mf_patch *q = mf_pattern_patch(p, k);
      const mf_material *pm = mf_pattern_material(p, q->material);
      double ell = q->length;
      if (k == np - 1 && !mf_pattern_supports(p)->clamp_end) ell = st->length - q->at;  /* + free flap */
      MF_CALL_GOTO(add_piece(m, c, PIECE_RIGID, b, -1, -1, ell));
      int piece = m->n_pieces - 1;
      double yc = (q->face == MF_FACE_TOP ? 1.0 : -1.0) * 0.5 * (hs + q->thickness);
      double vp = q->length * q->thickness * w;
      MF_CALL_GOTO(add_point(m, c, piece, 0, b, 0.5 * q->length, yc, pm->density * vp));
      MF_CALL_GOTO(add_magnet(m, c, b, psi, pm->remanence, vp, q->magnetization, q->length, k, m->n_points - 1));
      MF_CALL_GOTO(add_point(m, c, piece, 0, b, 0.5 * ell, 0.0, rho_s * w * hs * ell));
    }
    prev = b;
  }
  m->n_var = var;
  m->n_ang = np;
  m->n_creases = nc;
  m->tip_var = mf_pattern_supports(p)->clamp_end ? -1 : prev;
done:
  mf_free(cr);
  return err;
}

/* A monolithic magnetic strip: N rigid links joined at points (discrete elastica). */
static int build_rod(mf_mek *m, build_caps *c) {
  const mf_pattern *p = m->pattern;
  const mf_strip *st = mf_pattern_strip(p);
  const mf_material *sm = mf_pattern_material(p, st->material);
  int N = m->opt.links;
  MF_CHECK(N >= 1 && N <= 1000000, MF_ERR_INPUT, "links=%d: a rod needs 1 to 10^6 links", N);
  double h = st->length / N, A = st->thickness * st->width;
  double EI = mf_material_youngs(sm) * st->width * pow(st->thickness, 3) / 12.0;
  int var = 0, prev = -1;
  for (int j = 0; j < N; ++j) {
    int a = var++, psi = m->fx.rotation ? var++ : -1;
    MF_CALL(add_piece(m, c, PIECE_RIGID, a, -1, -1, h));
    MF_CALL(add_point(m, c, j, 0, a, 0.5 * h, 0.0, sm->density * A * h));
    MF_CALL(add_magnet(m, c, a, psi, sm->remanence, A * h, st->magnetization, h, -1, m->n_points - 1));
    MF_CALL(add_spring(m, c, prev, a, (j == 0 ? 2.0 : 1.0) * EI / h));  /* clamp: half-link lever */
    prev = a;
  }
  if (mf_pattern_supports(p)->clamp_end) MF_CALL(add_spring(m, c, prev, -1, 2.0 * EI / h));
  m->n_var = var;
  m->n_ang = N;
  m->n_creases = 0;
  m->tip_var = mf_pattern_supports(p)->clamp_end ? -1 : prev;
  return 0;
}

/* Downstream masses per piece: the gravity energy is -g . sum_t piece_w[t] v_t - sum_rigid-points m g.R d */
static void build_gravity_weights(mf_mek *m) {
  for (int t = 0; t < m->n_pieces; ++t) m->piece_w[t] = 0.0;
  for (int q = 0; q < m->n_points; ++q) {
    const mf_point *pt = &m->points[q];
    for (int t = 0; t < pt->piece; ++t) m->piece_w[t] += pt->mass;
    if (pt->on_arc) m->piece_w[pt->piece] += 0.5 * pt->mass;
  }
}

/* Hessian bandwidth: the widest coupling of any term (dense for non-local effects). */
static int bandwidth(const mf_mek *m) {
  int b = 0;
  if (m->fx.gradient || m->fx.interaction) return m->n_var - 1;
  for (int t = 0; t < m->n_pieces; ++t) {
    int v[3] = {m->pieces[t].a, m->pieces[t].b, m->pieces[t].s};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (v[i] >= 0 && v[j] >= 0 && abs(v[i] - v[j]) > b) b = abs(v[i] - v[j]);
  }
  for (int i = 0; i < m->n_springs; ++i)
    if (m->springs[i].a >= 0 && m->springs[i].b >= 0 && abs(m->springs[i].a - m->springs[i].b) > b)
      b = abs(m->springs[i].a - m->springs[i].b);
  for (int i = 0; i < m->n_magnets; ++i)
    if (m->magnets[i].psi >= 0 && abs(m->magnets[i].psi - m->magnets[i].a) > b) b = abs(m->magnets[i].psi - m->magnets[i].a);
  return b;
}

/* the tip constraints: a clamped end fixes both components, a displaced one those it gives */
static void build_constraints(mf_mek *m, const mf_strip *st, const mf_supports *sup) {
  for (int c = 0; c < 2; ++c) {
    if (!sup->clamp_end && !(sup->displace && sup->displace_has[c])) continue;
    m->con_comp[m->n_con] = c;
    m->con_target[m->n_con] = (c == 0 ? st->length : 0.0) + (sup->displace && sup->displace_has[c] ? sup->displace_value[c] : 0.0);
    m->n_con++;
  }
  m->has_force = m->n_con > 0;
  m->force_comp = sup->measure ? sup->measure_component : (m->n_con ? m->con_comp[m->n_con - 1] : 1);
}

/* the reference values of the parameters and what the chain is made of */
static int read_strip(mf_mek *m) {
  const mf_pattern *p = m->pattern;
  const mf_strip *st = mf_pattern_strip(p);
  MF_CHECK(st != NULL, MF_ERR_INPUT, "%s: the pattern has no strip", mf_pattern_source(p));
  const mf_material *sm = mf_pattern_material(p, st->material);
  MF_CHECK(sm != NULL, MF_ERR_INPUT, "%s: the strip has no material", mf_pattern_source(p));
  m->E0 = m->E = mf_material_youngs(sm);
  m->M0 = m->M = 1.0;  /* remanence scale: the moments carry the pattern's remanence */
  mf_pattern_gravity(p, m->gravity, NULL);
  m->g0 = m->g = hypot(m->gravity[0], m->gravity[1]);
  m->field_dir[0] = mf_pattern_field(p)->direction[0];
  m->field_dir[1] = mf_pattern_field(p)->direction[1];
  m->length = st->length;
  m->rod = sm->remanence > 0 && mf_pattern_n_patches(p) == 0;
  build_constraints(m, st, mf_pattern_supports(p));
  return 0;
}

/* workspace sized by the chain */
static int allocate_work(mf_mek *m) {
  int err = 0;
  m->band = bandwidth(m);
  MF_MALLOC_GOTO(m->piece_w, m->n_pieces, double);
  build_gravity_weights(m);
  MF_CALL_GOTO(mf_band_create(m->n_var, m->band, &m->H));
  MF_CALL_GOTO(mf_band_create(m->n_var, m->band, &m->F));
  MF_MALLOC_GOTO(m->work, (size_t)(8 + 2 * MF_MAX_CON) * (size_t)m->n_var, double);
  if (m->fx.gradient || m->fx.interaction)
    MF_MALLOC_GOTO(m->fx_work, (size_t)(m->n_pieces + 1) * (size_t)(4 + 2 * m->n_var) + 10 * (size_t)m->n_var, double);
done:
  return err;
}

static void mek_destroy(void **impl) {
  if (!impl || !*impl) return;
  mf_mek *m = *impl;
  mf_free(m->pieces);
  mf_free(m->points);
  mf_free(m->magnets);
  mf_free(m->springs);
  mf_free(m->stretches);
  mf_free(m->piece_w);
  mf_free(m->fx.crease_factor);
  mf_free(m->fx.patch_factor);
  mf_band_free(&m->H);
  mf_band_free(&m->F);
  mf_free(m->work);
  mf_free(m->fx_work);
  mf_free(m);
  *impl = NULL;
}

static int mek_create(const mf_model *model, void **impl) {
  int err = 0;
  mf_mek *m = NULL;
  build_caps caps = {0, 0, 0, 0, 0};
  const mf_pattern *p = model->pattern;
  MF_MALLOC_GOTO(m, 1, mf_mek);
  memset(m, 0, sizeof *m);
  m->opt = model->opt;
  m->pattern = p;
  MF_CALL_GOTO(read_strip(m));
  MF_CALL_GOTO(mf_mek_effects_configure(m));
  if (m->rod) MF_CALL_GOTO(build_rod(m, &caps));
  else MF_CALL_GOTO(build_patched(m, &caps));
  MF_CHECK_GOTO(m->n_var > 0, MF_ERR_INPUT, "%s: the strip has no moving segment (no patch, not magnetic)",
                mf_pattern_source(p));
  MF_CHECK_GOTO(m->n_var >= m->n_con, MF_ERR_INPUT,
                "%s: %d prescribed end components but only %d unknowns: the chain cannot move",
                mf_pattern_source(p), m->n_con, m->n_var);
  MF_CALL_GOTO(allocate_work(m));
  *impl = m;
  m = NULL;
done:
  if (m) { void *v = m; mek_destroy(&v); }
  return err;
}

static int mek_accepts(const mf_pattern *p, const mf_model_options *o, char *why, size_t n) {
  if (mf_pattern_sheet(p)) {
    snprintf(why, n, "%s: a sheet pattern is solved by the sheet (bar-and-hinge) engine", mf_pattern_source(p));
    return 0;
  }
  (void)o;
  return 1;
}

mf_mek *mf_mek_of(const mf_model *model) { return mf_model_impl(model, &mf_mek_ops); }

static int mek_crease_stiffness(const void *impl, int k, double *stiffness) {
  const mf_mek *m = impl;
  *stiffness = m->E / m->E0 * m->springs[k - 1].k * (k <= m->fx.n_crease_factor ? m->fx.crease_factor[k - 1] : 1.0);
  return 0;
}

/* the creases' springs 1/2 k (theta_b - theta_a)^2 rest straight */
static int mek_crease_rest(const void *impl, int k, double *rest) {
  (void)impl; (void)k;
  *rest = 0.0;
  return 0;
}

static int mek_n_creases(const void *impl) { return ((const mf_mek *)impl)->n_creases; }
static int mek_n_state(const void *impl) { return ((const mf_mek *)impl)->n_var; }
static int mek_has_force(const void *impl) { return ((const mf_mek *)impl)->has_force; }
static void mek_set_spectra(void *impl, int on) { ((mf_mek *)impl)->opt.min_eig = on; }

/* the remanence of the first magnetic material (A/m) */
static double first_remanence(const mf_pattern *p) {
  for (int i = 0; i < mf_pattern_n_materials(p); ++i)
    if (mf_pattern_material(p, i)->remanence > 0) return mf_pattern_material(p, i)->remanence;
  return 0.0;
}

static int mek_get_param(const void *impl, const mf_param_ref *p, double *value) {
  const mf_mek *m = impl;
  switch (p->base) {
  case MF_PARAM_E: *value = m->E; return 0;
  case MF_PARAM_M: *value = first_remanence(m->pattern) * m->M; return 0;
  case MF_PARAM_G: *value = m->g; return 0;
  default: return mf_mek_effect_param((mf_mek *)(uintptr_t)m, &p->effect, value, NULL);
  }
}

static int mek_set_param(void *impl, const mf_param_ref *p, double value) {
  mf_mek *m = impl;
  switch (p->base) {
  case MF_PARAM_E: m->E = value; return 0;
  case MF_PARAM_M: {
    double M0 = first_remanence(m->pattern);
    MF_CHECK(M0 > 0, MF_ERR_INPUT, "parameter M: the pattern has no magnetic material");
    m->M = value / M0;
    return 0;
  }
  case MF_PARAM_G: m->g = value; return 0;
  default: return mf_mek_effect_param(m, &p->effect, NULL, &value);
  }
}

#define MEK_EFFECTS                                                                                        \
  (MF_EFFECT_BIT(MF_EFFECT_GRAVITY) | MF_EFFECT_BIT(MF_EFFECT_INDUCED_MAGNETIZATION) |                      \
   MF_EFFECT_BIT(MF_EFFECT_HINGE_STIFFENING) | MF_EFFECT_BIT(MF_EFFECT_PARTICLE_ROTATION) |                  \
   MF_EFFECT_BIT(MF_EFFECT_FIELD_GRADIENT) | MF_EFFECT_BIT(MF_EFFECT_PATCH_INTERACTION) |                    \
   MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) | MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION))

const mf_engine_ops mf_mek_ops = {
    .name = "mek",
    .label = "mek",
    .title = "MEK",
    .effects = MEK_EFFECTS,
    .always_on = MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) | MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION),
    .accepts = mek_accepts,
    .create = mek_create,
    .destroy = mek_destroy,
    .solve = mf_mek_solve,
    .n_creases = mek_n_creases,
    .n_state = mek_n_state,
    .has_force = mek_has_force,
    .get_param = mek_get_param,
    .set_param = mek_set_param,
    .set_spectra = mek_set_spectra,
    .shape = mf_mek_shape,
    .crease_stiffness = mek_crease_stiffness,
    .crease_rest = mek_crease_rest,
};

/* ---------------------------------------------------------------- kinematics */

/* sinc(u) = sin u / u and its first two derivatives */
static void sinc3(double u, double *f, double *f1, double *f2) {
  if (fabs(u) < 1e-3) {
    double u2 = u * u;
    *f = 1.0 - u2 / 6.0 + u2 * u2 / 120.0;
    *f1 = -u / 3.0 + u * u2 / 30.0;
    *f2 = -1.0 / 3.0 + u2 / 10.0;
  } else {
    double s = sin(u), c = cos(u);
    *f = s / u;
    *f1 = (u * c - s) / (u * u);
    *f2 = -*f - 2.0 * *f1 / u;
  }
}

/* Vector of a piece and its derivatives w.r.t. its slots (a, b, s):
 * v[2], dv[3][2], d2v[3][3][2]. Slots of fixed variables get zeros. */
static void piece_vec(const mf_piece *p, const double *x, double v[2], double dv[3][2], double d2v[3][3][2]) {
  memset(dv, 0, sizeof(double) * 6);
  if (d2v) memset(d2v, 0, sizeof(double) * 18);
  if (p->kind == PIECE_RIGID) {
    double t = var_of(x, p->a), c = cos(t), s = sin(t);
    v[0] = p->L * c; v[1] = p->L * s;
    if (p->a >= 0) {
      dv[0][0] = -p->L * s; dv[0][1] = p->L * c;
      if (d2v) { d2v[0][0][0] = -v[0]; d2v[0][0][1] = -v[1]; }
    }
    return;
  }
  double a = var_of(x, p->a), b = var_of(x, p->b), st = var_of(x, p->s);
  double D = b - a, mu = 0.5 * (a + b), u = p->L * (1.0 + st);
  double f, f1, f2;
  sinc3(0.5 * D, &f, &f1, &f2);
  double S = f, S1 = 0.5 * f1, S2 = 0.25 * f2;       /* S(D) = sinc(D/2) */
  double e[2] = {cos(mu), sin(mu)}, ep[2] = {-sin(mu), cos(mu)};
  for (int k = 0; k < 2; ++k) {
    v[k] = u * S * e[k];
    double cD = u * S1 * e[k], cM = u * S * ep[k];     /* dc/dD, dc/dmu */
    dv[0][k] = -cD + 0.5 * cM;                         /* d/da = -d/dD + 1/2 d/dmu */
    dv[1][k] = cD + 0.5 * cM;
    dv[2][k] = p->L * S * e[k];
    if (d2v) {
      double cDD = u * S2 * e[k], cDM = u * S1 * ep[k], cMM = -u * S * e[k];
      d2v[0][0][k] = cDD - cDM + 0.25 * cMM;
      d2v[1][1][k] = cDD + cDM + 0.25 * cMM;
      d2v[0][1][k] = d2v[1][0][k] = -cDD + 0.25 * cMM;
      d2v[0][2][k] = d2v[2][0][k] = p->L * (-S1 * e[k] + 0.5 * S * ep[k]);
      d2v[1][2][k] = d2v[2][1][k] = p->L * (S1 * e[k] + 0.5 * S * ep[k]);
    }
  }
  if (p->a < 0) for (int k = 0; k < 2; ++k) { dv[0][k] = 0; if (d2v) for (int j = 0; j < 3; ++j) d2v[0][j][k] = d2v[j][0][k] = 0; }
  if (p->b < 0) for (int k = 0; k < 2; ++k) { dv[1][k] = 0; if (d2v) for (int j = 0; j < 3; ++j) d2v[1][j][k] = d2v[j][1][k] = 0; }
  if (p->s < 0) for (int k = 0; k < 2; ++k) { dv[2][k] = 0; if (d2v) for (int j = 0; j < 3; ++j) d2v[2][j][k] = d2v[j][2][k] = 0; }
}

static void slots(const mf_piece *p, int idx[3]) {
  idx[0] = p->a;
  idx[1] = p->kind == PIECE_ARC ? p->b : -1;
  idx[2] = p->kind == PIECE_ARC ? p->s : -1;
}

/* Add w . v(piece) to E, its gradient to g, its Hessian to H (any may be NULL). */
void mf_mek_add_piece(const mf_piece *p, const double *x, const double w[2], double *E, double *g, mf_band *H) {
  double v[2], dv[3][2], d2v[3][3][2];
  int idx[3];
  piece_vec(p, x, v, dv, H ? d2v : NULL);
  slots(p, idx);
  if (E) *E += w[0] * v[0] + w[1] * v[1];
  for (int i = 0; i < 3; ++i) {
    if (idx[i] < 0) continue;
    if (g) g[idx[i]] += w[0] * dv[i][0] + w[1] * dv[i][1];
    if (H)
      for (int j = 0; j <= i; ++j)
        if (idx[j] >= 0) mf_band_add(H, idx[i], idx[j], w[0] * d2v[i][j][0] + w[1] * d2v[i][j][1]);
  }
}

/* Add w . R(t) d with t = x_a + x_b (either may be -1) */
void mf_mek_add_rot(int a, int b, const double d[2], const double *x, const double w[2], double *E, double *g, mf_band *H) {
  double t = var_of(x, a) + var_of(x, b), c = cos(t), s = sin(t);
  double r[2] = {c * d[0] - s * d[1], s * d[0] + c * d[1]};   /* R d */
  double rp[2] = {-r[1], r[0]};                               /* dR/dt d = J R d */
  double v1 = w[0] * rp[0] + w[1] * rp[1], v2 = -(w[0] * r[0] + w[1] * r[1]);
  if (E) *E += w[0] * r[0] + w[1] * r[1];
  int idx[2] = {a, b};
  for (int i = 0; i < 2; ++i) {
    if (idx[i] < 0) continue;
    if (g) g[idx[i]] += v1;
    if (H)
      for (int j = 0; j <= i; ++j)
        if (idx[j] >= 0) mf_band_add(H, idx[i], idx[j], (i == j ? 1.0 : 1.0) * v2);
  }
}

void mf_mek_eval_energy(const mf_mek *m, double B, const double *x, unsigned parts, double *E, double *g, mf_band *H) {
  double Es = m->E / m->E0;
  if (E) *E = 0.0;
  if (g) memset(g, 0, (size_t)m->n_var * sizeof *g);
  if (parts & MF_PART_ELASTIC) {
    for (int i = 0; i < m->n_springs; ++i) {
      const mf_spring *s = &m->springs[i];
      double k = Es * s->k * (i < m->fx.n_crease_factor ? m->fx.crease_factor[i] : 1.0);
      double d = var_of(x, s->b) - var_of(x, s->a);
      if (E) *E += 0.5 * k * d * d;                   /* 1/2 k (x_b - x_a)^2 */
      if (g) { if (s->b >= 0) g[s->b] += k * d; if (s->a >= 0) g[s->a] -= k * d; }
      if (H) {
        if (s->b >= 0) mf_band_add(H, s->b, s->b, k);
        if (s->a >= 0) mf_band_add(H, s->a, s->a, k);
        if (s->a >= 0 && s->b >= 0) mf_band_add(H, s->a, s->b, -k);
      }
    }
    for (int i = 0; i < m->n_stretches; ++i) {
      const mf_stretch *s = &m->stretches[i];
      double k = Es * s->k, e = x[s->s];
      if (E) *E += 0.5 * k * e * e;
      if (g) g[s->s] += k * e;
      if (H) mf_band_add(H, s->s, s->s, k);
    }
  }
  if (parts & MF_PART_MAGNETIC) {
    double w[2] = {-B * m->field_dir[0], -B * m->field_dir[1]};   /* -m . B */
    for (int i = 0; i < m->n_magnets; ++i) {
      const mf_magnet *g2 = &m->magnets[i];
      double f = m->M * (g2->patch >= 0 && m->fx.patch_factor ? m->fx.patch_factor[g2->patch] : 1.0);
      double d[2] = {f * g2->m_ref[0], f * g2->m_ref[1]};
      mf_mek_add_rot(g2->a, g2->psi, d, x, w, E, g, H);
    }
  }
  if ((parts & MF_PART_MAGNETIC)) mf_mek_eval_effects(m, B, x, E, g, H);
  if ((parts & MF_PART_GRAVITY) && (m->g0 > 0 || m->fx.gravity)) {
    double gs = m->g0 > 0 ? m->g / m->g0 : 0.0;
    double w[2] = {-gs * m->gravity[0], -gs * m->gravity[1]};
    if (m->fx.gravity) { w[0] = -m->g * cos(m->fx.g_angle); w[1] = -m->g * sin(m->fx.g_angle); }
    for (int t = 0; t < m->n_pieces; ++t) {
      double wt[2] = {w[0] * m->piece_w[t], w[1] * m->piece_w[t]};
      if (m->piece_w[t] != 0.0) mf_mek_add_piece(&m->pieces[t], x, wt, E, g, H);
    }
    for (int q = 0; q < m->n_points; ++q) {
      const mf_point *pt = &m->points[q];
      if (pt->on_arc || pt->mass == 0.0) continue;
      double wq[2] = {w[0] * pt->mass, w[1] * pt->mass};
      mf_mek_add_rot(pt->a, -1, pt->d, x, wq, E, g, H);
    }
  }
}

/* Tip constraints c_i = tip . e_comp - target, Jacobian rows J [n_con][n_var],
 * and sum_i lam_i Hess c_i added to H (when lam and H are given). */
void mf_mek_eval_constraints(const mf_mek *m, const double *x, const double *lam, double *c, double *J, mf_band *H) {
  int n = m->n_var;
  for (int i = 0; i < m->n_con; ++i) {
    double w[2] = {m->con_comp[i] == 0 ? 1.0 : 0.0, m->con_comp[i] == 1 ? 1.0 : 0.0};
    double val = 0.0;
    double *Ji = J ? J + (size_t)i * (size_t)n : NULL;
    if (Ji) memset(Ji, 0, (size_t)n * sizeof *Ji);
    for (int t = 0; t < m->n_pieces; ++t) mf_mek_add_piece(&m->pieces[t], x, w, &val, Ji, NULL);
    if (c) c[i] = val - m->con_target[i];
    if (H && lam) {
      double wl[2] = {lam[i] * w[0], lam[i] * w[1]};
      for (int t = 0; t < m->n_pieces; ++t) mf_mek_add_piece(&m->pieces[t], x, wl, NULL, NULL, H);
    }
  }
}

int mf_mek_energy(mf_model *model, double B, const double *x, double *energy, double *grad, double *hess) {
  mf_mek *m = mf_mek_of(model);
  MF_CHECK(m != NULL, MF_ERR_USAGE, "mf_mek_energy: not an MEK model");
  int n = m->n_var;
  double E = 0.0;
  if (hess) mf_band_zero(&m->H);
  mf_mek_eval_energy(m, B, x, MF_PART_ALL, &E, grad, hess ? &m->H : NULL);
  if (energy) *energy = E;
  if (hess)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) hess[i * n + j] = mf_band_get(&m->H, i, j);
  return 0;
}

void mf_mek_tip(const mf_mek *m, const double *x, double tip[2]) {
  double dv[3][2], v[2];
  tip[0] = tip[1] = 0.0;
  for (int t = 0; t < m->n_pieces; ++t) {
    piece_vec(&m->pieces[t], x, v, dv, NULL);
    tip[0] += v[0];
    tip[1] += v[1];
  }
}

