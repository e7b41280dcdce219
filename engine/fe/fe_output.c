/* FE outputs: the deformed shape (mf_shape, as the MEK's) and the fields for VTU.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe_internal.h"

#include <math.h>
#include <string.h>

#define FE_CENTER_POINTS 121

/* element containing P (corner-affine inverse; the nearest when none contains it) */
static int locate(const mf_fe *fe, const double P[2], double *xi, double *eta) {
  int best = -1;
  double bestd = INFINITY;
  for (int e = 0; e < fe->n_elem; ++e) {
    const int *n = fe->en + 6 * e;
    const double *a = fe->X + 2 * n[0], *b = fe->X + 2 * n[1], *c = fe->X + 2 * n[2];
    double j11 = b[0] - a[0], j12 = c[0] - a[0], j21 = b[1] - a[1], j22 = c[1] - a[1];
    double det = j11 * j22 - j12 * j21, rx = P[0] - a[0], ry = P[1] - a[1];
    double s = (j22 * rx - j12 * ry) / det, t = (-j21 * rx + j11 * ry) / det;
    double o = fmax(0.0, fmax(-s, fmax(-t, s + t - 1.0)));
    if (o < bestd) { bestd = o; best = e; *xi = s; *eta = t; }
    if (o == 0.0) break;
  }
  return best;
}

/* deformed position of reference point P, and F there */
static void map_point(const mf_fe *fe, const double *x, const double P[2], double out[2], double F[4]) {
  double xi = 0, eta = 0, N[6], dr[12], J[4] = {0, 0, 0, 0}, G[4] = {0, 0, 0, 0};
  int e = locate(fe, P, &xi, &eta);
  const int *n = fe->en + 6 * e;
  fe_p2_shape(xi, eta, N, dr);
  out[0] = P[0];
  out[1] = P[1];
  for (int a = 0; a < 6; ++a) {
    out[0] += N[a] * x[2 * n[a]];
    out[1] += N[a] * x[2 * n[a] + 1];
    const double *X = fe->X + 2 * n[a];
    J[0] += X[0] * dr[2 * a]; J[1] += X[0] * dr[2 * a + 1]; J[2] += X[1] * dr[2 * a]; J[3] += X[1] * dr[2 * a + 1];
    G[0] += x[2 * n[a]] * dr[2 * a]; G[1] += x[2 * n[a]] * dr[2 * a + 1];          /* du/dxi */
    G[2] += x[2 * n[a] + 1] * dr[2 * a]; G[3] += x[2 * n[a] + 1] * dr[2 * a + 1];
  }
  if (F) {
    double det = J[0] * J[3] - J[1] * J[2], Ji[4] = {J[3] / det, -J[1] / det, -J[2] / det, J[0] / det};
    F[0] = 1.0 + G[0] * Ji[0] + G[1] * Ji[2]; F[1] = G[0] * Ji[1] + G[1] * Ji[3];  /* F = I + du/dxi J^-1 */
    F[2] = G[2] * Ji[0] + G[3] * Ji[2];       F[3] = 1.0 + G[2] * Ji[1] + G[3] * Ji[3];
  }
}

int mf_fe_shape(const mf_fe *fe, const mf_result *r, int row, mf_shape *out) {
  int err = 0;
  MF_CHECK(fe && r && out && row >= 0 && row < r->n_rows, MF_ERR_USAGE, "mf_model_shape: row %d of %d", row,
           r ? r->n_rows : 0);
  memset(out, 0, sizeof *out);
  const double *x = r->state + (size_t)row * (size_t)fe->n_state;
  const mf_pattern *p = fe->pattern;
  const mf_strip *st = mf_pattern_strip(p);
  int np = mf_pattern_n_patches(p);
  MF_MALLOC_GOTO(out->center, 2 * FE_CENTER_POINTS, double);
  for (int k = 0; k < FE_CENTER_POINTS; ++k) {
    double P[2] = {st->length * k / (FE_CENTER_POINTS - 1), 0.0};
    map_point(fe, x, P, out->center + 2 * k, NULL);
  }
  out->n_center = FE_CENTER_POINTS;
  out->thickness = st->thickness;
  out->magnetic_strip = np == 0;
  out->field_dir[0] = fe->field_dir[0];
  out->field_dir[1] = fe->field_dir[1];
  fe_gravity_vector(fe, out->gravity);
  out->end_support = mf_pattern_supports(fe->pattern)->clamp_end || mf_pattern_supports(fe->pattern)->displace;
  out->B = r->B[row];
  if (np > 0) {
    out->n_patches = out->n_arrows = np;
    MF_MALLOC_GOTO(out->patch_corners, 8 * np, double);
    MF_MALLOC_GOTO(out->patch_ref_dir, 2 * np, double);
    MF_MALLOC_GOTO(out->arrow_base, 2 * np, double);
    MF_MALLOC_GOTO(out->arrow_dir, 2 * np, double);
    for (int i = 0; i < np; ++i) {
      const mf_patch *q = mf_pattern_patch(p, i);
      double y0 = q->face == MF_FACE_TOP ? 0.5 * st->thickness : -0.5 * st->thickness - q->thickness, y1 = y0 + q->thickness;
      double c[4][2] = {{q->at, y0}, {q->at + q->length, y0}, {q->at + q->length, y1}, {q->at, y1}};
      for (int j = 0; j < 4; ++j) map_point(fe, x, c[j], out->patch_corners + 8 * i + 2 * j, NULL);
      double P[2] = {q->at + 0.5 * q->length, 0.5 * (y0 + y1)}, F[4];
      map_point(fe, x, P, out->arrow_base + 2 * i, F);
      double th = fe_segment_rotation(fe, i, x), cs = cos(th), sn = sin(th);
      out->patch_ref_dir[2 * i] = q->magnetization[0];
      out->patch_ref_dir[2 * i + 1] = q->magnetization[1];
      out->arrow_dir[2 * i] = cs * q->magnetization[0] - sn * q->magnetization[1];
      out->arrow_dir[2 * i + 1] = sn * q->magnetization[0] + cs * q->magnetization[1];
    }
  } else {
    int na = 10;
    out->n_arrows = na;
    MF_MALLOC_GOTO(out->arrow_base, 2 * na, double);
    MF_MALLOC_GOTO(out->arrow_dir, 2 * na, double);
    for (int j = 0; j < na; ++j) {
      double P[2] = {st->length * (j + 0.5) / na, 0.0}, F[4];
      map_point(fe, x, P, out->arrow_base + 2 * j, F);
      const double *e = st->magnetization;
      double d[2] = {F[0] * e[0] + F[1] * e[1], F[2] * e[0] + F[3] * e[1]}, nd = hypot(d[0], d[1]);
      out->arrow_dir[2 * j] = nd > 0 ? d[0] / nd : 0.0;
      out->arrow_dir[2 * j + 1] = nd > 0 ? d[1] / nd : 0.0;
    }
  }
done:
  if (err) mf_shape_free(out);
  return err;
}

void mf_fe_fields_free(mf_fe_fields *f) {
  if (!f) return;
  mf_free(f->xy); mf_free(f->u); mf_free(f->p); mf_free(f->sigma); mf_free(f->mdir); mf_free(f->mref); mf_free(f->fixed);
  mf_free(f->conn); mf_free(f->region);
  memset(f, 0, sizeof *f);
}

int mf_fe_get_fields(const mf_fe *fe, const mf_result *r, int row, mf_fe_fields *out) {
  int err = 0;
  double *cnt = NULL;
  MF_CHECK(fe && r && out && row >= 0 && row < r->n_rows, MF_ERR_USAGE, "mf_model_fields: row %d of %d", row,
           r ? r->n_rows : 0);
  memset(out, 0, sizeof *out);
  const double *x = r->state + (size_t)row * (size_t)fe->n_state;
  int nn = fe->n_nodes, ne = fe->n_elem;
  out->n_nodes = nn;
  out->n_elements = ne;
  out->B = r->B[row];
  MF_MALLOC_GOTO(out->xy, 2 * nn, double);
  MF_MALLOC_GOTO(out->u, 2 * nn, double);
  MF_MALLOC_GOTO(out->p, nn, double);
  MF_MALLOC_GOTO(out->sigma, 9 * nn, double);
  MF_MALLOC_GOTO(out->mdir, 2 * nn, double);
  MF_MALLOC_GOTO(out->mref, 2 * ne, double);
  MF_MALLOC_GOTO(out->fixed, nn, int);
  for (int i = 0; i < nn; ++i) {
    int a = fe->fix[2 * i], b = fe->fix[2 * i + 1];
    out->fixed[i] = a == FE_PRESCRIBED || b == FE_PRESCRIBED ? 2 : a == FE_CLAMP || b == FE_CLAMP ? 1 : 0;
  }
  fe_gravity_vector(fe, out->gravity);
  MF_MALLOC_GOTO(out->conn, 6 * ne, int);
  MF_MALLOC_GOTO(out->region, ne, int);
  MF_MALLOC_GOTO(cnt, nn, double);
  memcpy(out->xy, fe->X, 2 * (size_t)nn * sizeof(double));
  memcpy(out->u, x, 2 * (size_t)nn * sizeof(double));
  memcpy(out->conn, fe->en, 6 * (size_t)ne * sizeof(int));
  memcpy(out->region, fe->emat, (size_t)ne * sizeof(int));
  static const double nat[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
  double Bv[2] = {out->B * fe->field_dir[0], out->B * fe->field_dir[1]};
  for (int e = 0; e < ne; ++e) {
    const int *n = fe->en + 6 * e;
    const fe_material *mat = &fe->mat[fe->emat[e]];
    double M[2] = {fe->Mscale * mat->M[0], fe->Mscale * mat->M[1]};
    double Mn = hypot(mat->M[0], mat->M[1]);
    out->mref[2 * e] = Mn > 0 ? mat->M[0] / Mn : 0.0;
    out->mref[2 * e + 1] = Mn > 0 ? mat->M[1] / Mn : 0.0;
    double pe[3] = {0, 0, 0};
    if (fe->mixed)
      for (int a = 0; a < 3; ++a) pe[a] = x[2 * nn + fe->pidx[n[a]]];
    for (int k = 0; k < 6; ++k) {
      double N[6], dr[12], J[4] = {0, 0, 0, 0}, G[4] = {0, 0, 0, 0};
      fe_p2_shape(nat[k][0], nat[k][1], N, dr);
      for (int a = 0; a < 6; ++a) {
        const double *X = fe->X + 2 * n[a];
        J[0] += X[0] * dr[2 * a]; J[1] += X[0] * dr[2 * a + 1]; J[2] += X[1] * dr[2 * a]; J[3] += X[1] * dr[2 * a + 1];
        G[0] += x[2 * n[a]] * dr[2 * a]; G[1] += x[2 * n[a]] * dr[2 * a + 1];
        G[2] += x[2 * n[a] + 1] * dr[2 * a]; G[3] += x[2 * n[a] + 1] * dr[2 * a + 1];
      }
      double det = J[0] * J[3] - J[1] * J[2], Ji[4] = {J[3] / det, -J[1] / det, -J[2] / det, J[0] / det};
      double F[4] = {1.0 + G[0] * Ji[0] + G[1] * Ji[2], G[0] * Ji[1] + G[1] * Ji[3], G[2] * Ji[0] + G[3] * Ji[2],
                     1.0 + G[2] * Ji[1] + G[3] * Ji[3]};
      double Np[3] = {1.0 - nat[k][0] - nat[k][1], nat[k][0], nat[k][1]};
      double pk = fe->mixed ? Np[0] * pe[0] + Np[1] * pe[1] + Np[2] * pe[2] : 0.0;
      double t = 1.0, W, S[4], S33 = 0.0, th, dth[4];
      if (fe->t33) {
        double ts = 0;
        for (int q = 0; q < FE_NQ; ++q) ts += fe->t33[(size_t)e * FE_NQ + q];
        t = ts / FE_NQ;
      }
      if (fe_material_eval(mat, F, pk, fe->mixed ? FE_VOL_MIXED : FE_VOL_DISP, fe->plane_stress, &t, &W, S, NULL,
                           fe->mixed ? &th : NULL, dth, &S33))
        continue;
      if (!fe->mss) fe_magnetic(F, M, Bv, fe->follow, NULL, S, NULL);
      double Jd = (F[0] * F[3] - F[1] * F[2]) * t;
      double sg[9] = {(S[0] * F[0] + S[1] * F[1]) / Jd, (S[0] * F[2] + S[1] * F[3]) / Jd, 0,   /* sigma = P F^T / J */
                      (S[2] * F[0] + S[3] * F[1]) / Jd, (S[2] * F[2] + S[3] * F[3]) / Jd, 0,
                      0, 0, S33 * t / Jd};
      int nd = n[k];
      for (int c = 0; c < 9; ++c) out->sigma[9 * nd + c] += sg[c];
      out->p[nd] += fe->mixed ? pk : -(sg[0] + sg[4] + sg[8]) / 3.0;
      if (M[0] != 0.0 || M[1] != 0.0) {
        double d[2];
        if (fe->follow) {
          double ph = atan2(F[2] - F[1], F[0] + F[3]), c = cos(ph), s = sin(ph);
          d[0] = c * M[0] - s * M[1]; d[1] = s * M[0] + c * M[1];
        } else { d[0] = F[0] * M[0] + F[1] * M[1]; d[1] = F[2] * M[0] + F[3] * M[1]; }
        double dn = hypot(d[0], d[1]);
        out->mdir[2 * nd] += d[0] / dn;
        out->mdir[2 * nd + 1] += d[1] / dn;
      }
      cnt[nd] += 1.0;
    }
  }
  for (int i = 0; i < nn; ++i)
    if (cnt[i] > 0) {
      for (int c = 0; c < 9; ++c) out->sigma[9 * i + c] /= cnt[i];
      out->p[i] /= cnt[i];
      double dn = hypot(out->mdir[2 * i], out->mdir[2 * i + 1]);
      if (dn > 0) { out->mdir[2 * i] /= dn; out->mdir[2 * i + 1] /= dn; }
    }
done:
  mf_free(cnt);
  if (err) mf_fe_fields_free(out);
  return err;
}
