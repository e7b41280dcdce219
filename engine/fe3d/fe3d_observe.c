/* Observables of a 3D strip beyond the tip (fe3d_model.c): the fold angles of the creases (the
 * 2D FE engine's Procrustes rotation of each patch with the substrate under it, about z), points
 * of the reference solid mapped to the deformed one (the shape view of pictures), and the fields
 * of a state for VTU.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

static double det3(const double A[9]) {
  return A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) + A[2] * (A[3] * A[7] - A[4] * A[6]);
}

/* At xi of element e (a tetrahedron's or a wedge's reference coordinates): the shape values
 * N [nn], det(dX/dxi) and (F not NULL) the deformation gradient F [9] = I + sum_a u_a (x) dN_a/dX
 * of displacement u; through fe3d_reference_gradients, as the element routines (the reference
 * elements are checked positive at creation) */
static void point_kinematics(const mf_fe3d *fe, int e, const double *u, const double xi[3], double N[FE3D_WN],
                             double F[9], double *det) {
  int nn = fe->nn;
  const int *n = fe->en + (size_t)nn * e;
  double X[FE3D_WN][3], dNr[FE3D_WN][3], dNX[FE3D_WN][3];
  if (nn == FE3D_NN) fe3d_p2_shape(xi, N, dNr);
  else fe3d_wedge_shape(xi, N, dNr);
  for (int a = 0; a < nn; ++a)
    for (int c = 0; c < 3; ++c) X[a][c] = fe->X[3 * n[a] + c];
  fe3d_reference_gradients(nn, (const double(*)[3])X, (const double(*)[3])dNr, dNX, det);
  if (!F) return;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      F[3 * i + j] = i == j;
      for (int a = 0; a < nn; ++a) F[3 * i + j] += u[3 * n[a] + i] * dNX[a][j];
    }
}

/* patch i and the substrate elements whose centroid lies under it (along x) form segment i, as the
 * 2D mesh's "under:<i>" pieces; crease k lies between segments crease_a[k] and crease_b[k] */
int fe3d_segments_create(mf_fe3d *fe, const mf_pattern *p) {
  int err = 0, nc = 0, np = mf_pattern_n_patches(p);
  mf_crease *cr = NULL;
  MF_MALLOC_GOTO(fe->eseg, fe->n_elem, int);
  for (int e = 0; e < fe->n_elem; ++e) {
    const int *n = fe->en + 10 * e;
    double xc = 0.25 * (fe->X[3 * n[0]] + fe->X[3 * n[1]] + fe->X[3 * n[2]] + fe->X[3 * n[3]]);
    fe->eseg[e] = fe->emat[e] >= 1 ? fe->emat[e] - 1 : -1;
    for (int i = 0; i < np && fe->eseg[e] < 0; ++i) {
      const mf_patch *q = mf_pattern_patch(p, i);
      if (xc > q->at && xc < q->at + q->length) fe->eseg[e] = i;
    }
  }
  MF_CALL_GOTO(mf_pattern_creases(p, &cr, &nc));
  fe->n_creases = np > 0 ? nc : 0;
  MF_MALLOC_GOTO(fe->crease_a, fe->n_creases > 0 ? fe->n_creases : 1, int);
  MF_MALLOC_GOTO(fe->crease_b, fe->n_creases > 0 ? fe->n_creases : 1, int);
  for (int k = 0; k < fe->n_creases; ++k) {
    fe->crease_a[k] = cr[k].left_patch;
    fe->crease_b[k] = cr[k].right_patch;
  }
done:
  mf_free(cr);
  return err;
}

/* Procrustes rotation about z of segment s at displacement u: theta = atan2(cross, dot),
 * cross = int ((X - Xc) x (x - xc))_z, dot = int (X - Xc).(x - xc) over x, y; x = X + u.
 * 0 when the segment (s < 0: the clamp, which does not turn) has no elements. */
static double segment_rotation(const mf_fe3d *fe, int s, const double *u, const double (*q)[4]) {
  double V = 0, X[2] = {0, 0}, U[2] = {0, 0}, XxU = 0, XdU = 0;
  if (s < 0) return 0.0;
  for (int e = 0; e < fe->n_elem; ++e) {
    if (fe->eseg[e] != s) continue;
    const int *n = fe->en + 10 * e;
    for (int k = 0; k < FE3D_NQ; ++k) {
      double N[FE3D_WN], p[3] = {0, 0, 0}, d[2] = {0, 0}, det;
      point_kinematics(fe, e, u, q[k], N, NULL, &det);
      for (int a = 0; a < FE3D_NN; ++a)
        for (int i = 0; i < 3; ++i) {
          p[i] += N[a] * fe->X[3 * n[a] + i];
          if (i < 2) d[i] += N[a] * u[3 * n[a] + i];
        }
      double w = q[k][3] * det, x[2] = {p[0] + d[0], p[1] + d[1]};
      V += w;
      X[0] += w * p[0]; X[1] += w * p[1]; U[0] += w * x[0]; U[1] += w * x[1];
      XxU += w * (p[0] * x[1] - p[1] * x[0]);
      XdU += w * (p[0] * x[0] + p[1] * x[1]);
    }
  }
  if (!(V > 0)) return 0.0;
  double cross = XxU - (X[0] * U[1] - X[1] * U[0]) / V, dot = XdU - (X[0] * U[0] + X[1] * U[1]) / V;
  return atan2(cross, dot);
}

void fe3d_fold(const mf_fe3d *fe, const double *u, double *fold) {
  if (fe->is_sheet) { fe3d_sheet_fold(fe, u, fold); return; }
  double q[FE3D_NQ][4];
  fe3d_quadrature(q);
  for (int k = 0; k < fe->n_creases; ++k)
    fold[k] = segment_rotation(fe, fe->crease_b[k], u, (const double(*)[4])q) -
              segment_rotation(fe, fe->crease_a[k], u, (const double(*)[4])q);
}

/* barycentric coordinates L [4] of reference point P in the straight tetrahedron of element e */
static void barycentric(const mf_fe3d *fe, int e, const double P[3], double L[4]) {
  const int *n = fe->en + 10 * e;
  const double *a = fe->X + 3 * n[0];
  double A[9], r[3] = {P[0] - a[0], P[1] - a[1], P[2] - a[2]};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) A[3 * i + j] = fe->X[3 * n[j + 1] + i] - a[i];
  double det = det3(A), c[3];
  for (int j = 0; j < 3; ++j) {                                   /* Cramer: column j replaced by r */
    double B[9];
    memcpy(B, A, sizeof B);
    for (int i = 0; i < 3; ++i) B[3 * i + j] = r[i];
    c[j] = det3(B) / det;
  }
  L[0] = 1.0 - c[0] - c[1] - c[2];
  L[1] = c[0]; L[2] = c[1]; L[3] = c[2];
}

int fe3d_locate(const mf_fe3d *fe, const double P[3], double xi[3]) {
  int best = 0;
  double best_min = -DBL_MAX;
  for (int e = 0; e < fe->n_elem; ++e) {
    double L[4];
    barycentric(fe, e, P, L);
    double m = fmin(fmin(L[0], L[1]), fmin(L[2], L[3]));
    if (m > best_min) {
      best_min = m;
      best = e;
      xi[0] = L[1]; xi[1] = L[2]; xi[2] = L[3];
      if (m >= 0.0) break;                                        /* inside (or on a face) */
    }
  }
  return best;
}

void fe3d_map_point(const mf_fe3d *fe, const double *u, const double P[3], double x[3], double F[9]) {
  double xi[3], N[FE3D_WN], det;
  int e = fe3d_locate(fe, P, xi);
  const int *n = fe->en + 10 * e;
  point_kinematics(fe, e, u, xi, N, F, &det);
  for (int i = 0; i < 3; ++i) x[i] = P[i];
  for (int a = 0; a < FE3D_NN; ++a)
    for (int i = 0; i < 3; ++i) x[i] += N[a] * u[3 * n[a] + i];
}

/* ---------------------------------------------------------------- the shape view */

#define FE3D_CENTER_POINTS 64

/* the section's point (x, y about the substrate's mid-thickness, z = 0) mapped by u, relative to
 * the clamp face's reference centroid: the 2D engines' frame */
static void map_section(const mf_fe3d *fe, const double *u, const double P2[2], double out[2], double F[9]) {
  double P[3] = {P2[0], P2[1] + 0.5 * fe->thickness, 0.0}, x[3];
  fe3d_map_point(fe, u, P, x, F);
  out[0] = x[0] - fe->clamp_c[0];
  out[1] = x[1] - fe->clamp_c[1];
}

/* the direction F m (in x-y) of a unit reference direction m, normalised */
static void push_dir(const double F[9], const double *m, double d[2]) {
  double a = F[0] * m[0] + F[1] * m[1], b = F[3] * m[0] + F[4] * m[1], n = hypot(a, b);
  d[0] = n > 0 ? a / n : 0.0;
  d[1] = n > 0 ? b / n : 0.0;
}

int mf_fe3d_shape(const mf_fe3d *fe, const mf_pattern *p, const mf_result *r, int row, mf_shape *out) {
  int err = 0;
  MF_CHECK(fe && p && r && out && row >= 0 && row < r->n_rows, MF_ERR_USAGE, "mf_model_shape: row %d of %d", row,
           r ? r->n_rows : 0);
  memset(out, 0, sizeof *out);
  const double *u = r->state + (size_t)row * (size_t)fe->n_state;
  const mf_strip *st = mf_pattern_strip(p);
  int np = mf_pattern_n_patches(p);
  double F[9], g[3];
  MF_MALLOC_GOTO(out->center, 2 * FE3D_CENTER_POINTS, double);
  for (int k = 0; k < FE3D_CENTER_POINTS; ++k) {
    double P[2] = {st->length * k / (FE3D_CENTER_POINTS - 1), 0.0};
    map_section(fe, u, P, out->center + 2 * k, NULL);
  }
  out->n_center = FE3D_CENTER_POINTS;
  out->thickness = st->thickness;
  out->magnetic_strip = np == 0;
  out->field_dir[0] = fe->field_dir[0];
  out->field_dir[1] = fe->field_dir[1];
  fe3d_gravity_vector(fe, g);
  out->gravity[0] = g[0];
  out->gravity[1] = g[1];
  out->B = r->B[row];
  out->n_arrows = np > 0 ? np : 10;
  MF_MALLOC_GOTO(out->arrow_base, 2 * out->n_arrows, double);
  MF_MALLOC_GOTO(out->arrow_dir, 2 * out->n_arrows, double);
  if (np > 0) {
    out->n_patches = np;
    MF_MALLOC_GOTO(out->patch_corners, 8 * np, double);
    MF_MALLOC_GOTO(out->patch_ref_dir, 2 * np, double);
    for (int i = 0; i < np; ++i) {
      const mf_patch *q = mf_pattern_patch(p, i);
      double y0 = q->face == MF_FACE_TOP ? 0.5 * st->thickness : -0.5 * st->thickness - q->thickness, y1 = y0 + q->thickness;
      double c[4][2] = {{q->at, y0}, {q->at + q->length, y0}, {q->at + q->length, y1}, {q->at, y1}};
      for (int j = 0; j < 4; ++j) map_section(fe, u, c[j], out->patch_corners + 8 * i + 2 * j, NULL);
      double P[2] = {q->at + 0.5 * q->length, 0.5 * (y0 + y1)};
      map_section(fe, u, P, out->arrow_base + 2 * i, F);
      out->patch_ref_dir[2 * i] = q->magnetization[0];
      out->patch_ref_dir[2 * i + 1] = q->magnetization[1];
      push_dir(F, q->magnetization, out->arrow_dir + 2 * i);
    }
  } else {
    for (int j = 0; j < out->n_arrows; ++j) {
      double P[2] = {st->length * (j + 0.5) / out->n_arrows, 0.0};
      map_section(fe, u, P, out->arrow_base + 2 * j, F);
      push_dir(F, st->magnetization, out->arrow_dir + 2 * j);
    }
  }
done:
  if (err) mf_shape_free(out);
  return err;
}

/* ---------------------------------------------------------------- fields for VTU */

void mf_fe3d_fields_free(mf_fe3d_fields *f) {
  if (!f) return;
  mf_free(f->xyz); mf_free(f->u); mf_free(f->conn); mf_free(f->region); mf_free(f->sigma);
  mf_free(f->mref); mf_free(f->mdir); mf_free(f->fixed);
  memset(f, 0, sizeof *f);
}

/* element e's mean elastic Cauchy stress sigma [9] over its nq quadrature points q and the current
 * magnetization direction at its centroid md [3] */
static void element_fields(const mf_fe3d *fe, int e, const double *u, const double (*q)[4], int nq, double sigma[9],
                           double md[3]) {
  fe3d_material tmp;
  const fe3d_material *m = fe3d_element_material(fe, e, &tmp);
  double wsum = 0.0, N[FE3D_WN], F[9], det;
  memset(sigma, 0, 9 * sizeof *sigma);
  for (int k = 0; k < nq; ++k) {
    double P[9], W;
    point_kinematics(fe, e, u, q[k], N, F, &det);
    if (fe3d_material_eval(m, F, 0.0, FE3D_VOL_DISP, &W, P, NULL, NULL, NULL) != 0) continue;
    double Jf = det3(F), w = q[k][3] * det;
    for (int i = 0; i < 3; ++i)                               /* sigma = P F^T / J */
      for (int j = 0; j < 3; ++j) {
        double s = 0.0;
        for (int l = 0; l < 3; ++l) s += P[3 * i + l] * F[3 * j + l];
        sigma[3 * i + j] += w * s / Jf;
      }
    wsum += w;
  }
  for (int i = 0; i < 9; ++i) sigma[i] = wsum > 0 ? sigma[i] / wsum : 0.0;
  const double centroid_tet[3] = {0.25, 0.25, 0.25}, centroid_wedge[3] = {1.0 / 3.0, 1.0 / 3.0, 0.5};
  const double *centroid = fe->nn == FE3D_NN ? centroid_tet : centroid_wedge;
  double a[3] = {0, 0, 0};
  point_kinematics(fe, e, u, centroid, N, F, &det);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i] += F[3 * i + j] * m->M[j];
  double na = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (int i = 0; i < 3; ++i) md[i] = na > 0 ? a[i] / na : 0.0;
}

int mf_fe3d_get_fields(const mf_fe3d *fe, const mf_result *r, int row, mf_fe3d_fields *out) {
  int err = 0;
  MF_CHECK(fe && r && out && row >= 0 && row < r->n_rows, MF_ERR_USAGE, "mf_model_fields3d: row %d of %d", row,
           r ? r->n_rows : 0);
  memset(out, 0, sizeof *out);
  const double *u = r->state + (size_t)row * (size_t)fe->n_state;
  int nn = fe->n_nodes, ne = fe->n_elem, npe = fe->nn, nq = npe == FE3D_NN ? FE3D_NQ : FE3D_WQ;
  double q[FE3D_WQ][4];
  if (npe == FE3D_NN) fe3d_quadrature(q);
  else fe3d_wedge_quadrature(q);
  out->n_nodes = nn;
  out->n_elements = ne;
  out->nodes_per_element = npe;
  out->sheet = fe->is_sheet;
  out->B = r->B[row];
  for (int c = 0; c < 3; ++c) out->field_dir[c] = fe->field_dir[c];
  fe3d_gravity_vector(fe, out->gravity);
  MF_MALLOC_GOTO(out->xyz, 3 * (size_t)nn, double);
  MF_MALLOC_GOTO(out->u, 3 * (size_t)nn, double);
  MF_MALLOC_GOTO(out->fixed, nn, int);
  MF_MALLOC_GOTO(out->conn, (size_t)npe * (size_t)ne, int);
  MF_MALLOC_GOTO(out->region, ne, int);
  MF_MALLOC_GOTO(out->sigma, 9 * (size_t)ne, double);
  MF_MALLOC_GOTO(out->mref, 3 * (size_t)ne, double);
  MF_MALLOC_GOTO(out->mdir, 3 * (size_t)ne, double);
  memcpy(out->xyz, fe->X, 3 * (size_t)nn * sizeof *out->xyz);
  memcpy(out->u, u, 3 * (size_t)nn * sizeof *out->u);
  for (int i = 0; i < nn; ++i) out->fixed[i] = fe->fmap[3 * i] < 0 || fe->fmap[3 * i + 1] < 0 || fe->fmap[3 * i + 2] < 0;
  for (int e = 0; e < ne; ++e) {
    const double *M = fe->mat[fe->emat[e]].M;
    double nm = sqrt(M[0] * M[0] + M[1] * M[1] + M[2] * M[2]);
    for (int a = 0; a < npe; ++a)                             /* the wedge's order is VTK's */
      out->conn[(size_t)npe * e + a] = fe->en[(size_t)npe * e + (npe == FE3D_NN ? fe3d_vtk_from_gmsh[a] : a)];
    out->region[e] = fe->is_sheet && fe->ecrease[e] >= 0 ? -(fe->ecrease[e] + 1) : fe->emat[e];
    for (int c = 0; c < 3; ++c) out->mref[3 * e + c] = nm > 0 ? M[c] / nm : 0.0;
    element_fields(fe, e, u, (const double(*)[4])q, nq, out->sigma + 9 * e, out->mdir + 3 * e);
  }
done:
  if (err) mf_fe3d_fields_free(out);
  return err;
}
