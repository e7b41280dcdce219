/* Geometry of a solved MEK state for pictures and exports.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mek_internal.h"

#include <math.h>
#include <string.h>

#define ARC_POINTS 12

/* point at fraction t of an arc piece starting at p0 */
static void arc_point(const mf_piece *p, const double *x, double t, const double p0[2], double out[2]) {
  double a = var_of(x, p->a), b = var_of(x, p->b), s = var_of(x, p->s);
  double D = t * (b - a), u = 0.5 * D;
  double sc = fabs(u) < 1e-8 ? 1.0 - u * u / 6.0 : sin(u) / u;
  double len = t * p->L * (1.0 + s) * sc, mu = a + u;
  out[0] = p0[0] + len * cos(mu);
  out[1] = p0[1] + len * sin(mu);
}

int mf_mek_shape(const void *impl, const mf_result *r, int row, mf_shape *out) {
  const mf_mek *m = impl;
  int err = 0;
  double *seg_start = NULL;
  MF_CHECK(m && r && out && row >= 0 && row < r->n_rows, MF_ERR_USAGE, "mf_model_shape: row %d of %d", row,
           r ? r->n_rows : 0);
  memset(out, 0, sizeof *out);
  const double *x = r->state + (size_t)row * (size_t)m->n_var;
  const mf_pattern *p = m->pattern;
  const mf_strip *st = mf_pattern_strip(p);
  int np = mf_pattern_n_patches(p), npts = 1;
  for (int t = 0; t < m->n_pieces; ++t) npts += m->pieces[t].kind == PIECE_ARC ? ARC_POINTS : 1;
  MF_MALLOC_GOTO(out->center, 2 * npts, double);
  double cur[2] = {0.0, 0.0};
  int k = 0;
  out->center[k++] = 0.0;
  out->center[k++] = 0.0;

  MF_MALLOC_GOTO(seg_start, 2 * (m->n_pieces + 1), double);
  for (int t = 0; t < m->n_pieces; ++t) {
    const mf_piece *pc = &m->pieces[t];
    seg_start[2 * t] = cur[0];
    seg_start[2 * t + 1] = cur[1];
    if (pc->kind == PIECE_ARC) {
      double q[2] = {cur[0], cur[1]};
      for (int j = 1; j <= ARC_POINTS; ++j) {
        arc_point(pc, x, (double)j / ARC_POINTS, cur, q);
        out->center[k++] = q[0];
        out->center[k++] = q[1];
      }
      cur[0] = q[0];
      cur[1] = q[1];
    } else {
      double th = var_of(x, pc->a);
      cur[0] += pc->L * cos(th);
      cur[1] += pc->L * sin(th);
      out->center[k++] = cur[0];
      out->center[k++] = cur[1];
    }
  }
  out->n_center = k / 2;
  out->thickness = st->thickness;
  out->magnetic_strip = m->rod;
  out->field_dir[0] = m->field_dir[0];
  out->field_dir[1] = m->field_dir[1];
  out->B = r->B[row];
  {
    double gs = m->g0 > 0 ? m->g / m->g0 : 0.0;                /* as the energy's gravity term */
    out->gravity[0] = gs * m->gravity[0];
    out->gravity[1] = gs * m->gravity[1];
    if (m->fx.gravity) { out->gravity[0] = m->g * cos(m->fx.g_angle); out->gravity[1] = m->g * sin(m->fx.g_angle); }
    const mf_supports *sup = mf_pattern_supports(p);
    out->end_support = sup->clamp_end || sup->displace;
  }
  if (!m->rod) {
    out->n_patches = np;
    out->n_arrows = np;
    MF_MALLOC_GOTO(out->patch_corners, 8 * np, double);
    MF_MALLOC_GOTO(out->patch_ref_dir, 2 * np, double);
    MF_MALLOC_GOTO(out->arrow_base, 2 * np, double);
    MF_MALLOC_GOTO(out->arrow_dir, 2 * np, double);
    for (int i = 0; i < m->n_magnets; ++i) {
      const mf_magnet *g = &m->magnets[i];
      const mf_patch *q = mf_pattern_patch(p, g->patch);
      const mf_point *pt = &m->points[g->point];
      double th = var_of(x, g->a), c = cos(th), s = sin(th);
      const double *o = &seg_start[2 * pt->piece];
      double y0 = q->face == MF_FACE_TOP ? 0.5 * st->thickness : -0.5 * st->thickness - q->thickness;
      double y1 = y0 + q->thickness;
      double loc[4][2] = {{0, y0}, {q->length, y0}, {q->length, y1}, {0, y1}};
      for (int j = 0; j < 4; ++j) {
        out->patch_corners[8 * g->patch + 2 * j] = o[0] + c * loc[j][0] - s * loc[j][1];
        out->patch_corners[8 * g->patch + 2 * j + 1] = o[1] + s * loc[j][0] + c * loc[j][1];
      }
      double cx = 0.5 * q->length, cy = 0.5 * (y0 + y1);
      out->arrow_base[2 * g->patch] = o[0] + c * cx - s * cy;
      out->arrow_base[2 * g->patch + 1] = o[1] + s * cx + c * cy;
      out->patch_ref_dir[2 * g->patch] = q->magnetization[0];
      out->patch_ref_dir[2 * g->patch + 1] = q->magnetization[1];
      out->arrow_dir[2 * g->patch] = c * q->magnetization[0] - s * q->magnetization[1];
      out->arrow_dir[2 * g->patch + 1] = s * q->magnetization[0] + c * q->magnetization[1];
    }
  } else {
    int na = m->n_magnets < 10 ? m->n_magnets : 10;
    out->n_arrows = na;
    MF_MALLOC_GOTO(out->arrow_base, 2 * na, double);
    MF_MALLOC_GOTO(out->arrow_dir, 2 * na, double);
    for (int j = 0; j < na; ++j) {
      int i = (int)(((double)j + 0.5) * m->n_magnets / na);
      const mf_magnet *g = &m->magnets[i];
      const mf_point *pt = &m->points[g->point];
      double th = var_of(x, g->a), c = cos(th), s = sin(th), e[2];
      double mn = hypot(g->m_ref[0], g->m_ref[1]);
      e[0] = g->m_ref[0] / mn;
      e[1] = g->m_ref[1] / mn;
      const double *o = &seg_start[2 * pt->piece];
      out->arrow_base[2 * j] = o[0] + c * pt->d[0];
      out->arrow_base[2 * j + 1] = o[1] + s * pt->d[0];
      out->arrow_dir[2 * j] = c * e[0] - s * e[1];
      out->arrow_dir[2 * j + 1] = s * e[0] + c * e[1];
    }
  }
done:
  mf_free(seg_start);
  if (err) mf_shape_free(out);
  return err;
}

