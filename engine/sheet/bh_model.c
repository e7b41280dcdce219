/* The sheet engine's bar-and-hinge model: building from a sheet, parameters, and the energy
 * with its exact gradient and Hessian (formulas in mf_bh.h and docs/sheet.md).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bh_internal.h"
#include "mf_engine_impl.h"

/* ---------------------------------------------------------------- geometry helpers */

static void sub3(const double *a, const double *b, double *c) { c[0] = a[0] - b[0]; c[1] = a[1] - b[1]; c[2] = a[2] - b[2]; }
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross3(const double *a, const double *b, double *c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
static double norm3(const double *a) { return sqrt(dot3(a, a)); }

static double tri_area2d(const double *a, const double *b, const double *c) {
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

static double poly_area(const mf_sheet_patch *q) {
  double A = 0.0;
  for (int i = 0; i < q->n; ++i) {
    int j = (i + 1) % q->n;
    A += q->xy[i][0] * q->xy[j][1] - q->xy[j][0] * q->xy[i][1];
  }
  return 0.5 * fabs(A);
}

/* ---------------------------------------------------------------- hinge angle */

/* Raw fold angle in (-pi, pi] of the hinge i | j-k | l (i on the left of j->k in the flat
 * sheet, l on the right): valley positive. cos rho = -m.n/|m||n|, sin rho = (m x n).r_kj/(|m||n||r_kj|),
 * m = r_ij x r_kj, n = r_kj x r_kl (Liu & Paulino 2017 with rho = pi - theta). */
static double hinge_raw(const double *xi, const double *xj, const double *xk, const double *xl) {
  double rij[3], rkj[3], rkl[3], m[3], n[3], mn[3];
  sub3(xi, xj, rij); sub3(xk, xj, rkj); sub3(xk, xl, rkl);
  cross3(rij, rkj, m); cross3(rkj, rkl, n); cross3(m, n, mn);
  return atan2(dot3(mn, rkj) / norm3(rkj), -dot3(m, n));
}

double bh_unwrap(double raw, double ref) { return raw + 2.0 * MF_PI * floor((ref - raw) / (2.0 * MF_PI) + 0.5); }

double bh_hinge_angle(const mf_bh *bh, const double *x, int h) {
  const bh_hinge *g = &bh->hinges[h];
  double raw = hinge_raw(x + 3 * g->v[0], x + 3 * g->v[1], x + 3 * g->v[2], x + 3 * g->v[3]);
  return bh_unwrap(raw, bh->rho_ref[h]);
}

/* Gradient G [12] of rho (order i, j, k, l) as dual numbers: G[a].d[b] = d2 rho / dx_a dx_b. */
static void hinge_grad(const double *xi, const double *xj, const double *xk, const double *xl, bh_dual G[12]) {
  bh_dual X[4][3];
  const double *xs[4] = {xi, xj, xk, xl};
  for (int a = 0; a < 4; ++a)
    for (int c = 0; c < 3; ++c) {
      X[a][c] = bd_const(xs[a][c]);
      X[a][c].d[3 * a + c] = 1.0;
    }
  bh_dual rij[3], rkj[3], rkl[3], m[3], n[3];
  for (int c = 0; c < 3; ++c) {
    rij[c] = bd_sub(X[0][c], X[1][c]);
    rkj[c] = bd_sub(X[2][c], X[1][c]);
    rkl[c] = bd_sub(X[2][c], X[3][c]);
  }
  bd_cross(rij, rkj, m);
  bd_cross(rkj, rkl, n);
  bh_dual mm = bd_dot(m, m), nn = bd_dot(n, n), kj2 = bd_dot(rkj, rkj), kj = bd_sqrt(kj2);
  bh_dual fi = bd_scale(bd_div(kj, mm), -1.0), fl = bd_div(kj, nn);
  bh_dual A = bd_div(bd_dot(rij, rkj), kj2), Bq = bd_div(bd_dot(rkl, rkj), kj2);
  bh_dual one = bd_const(1.0);
  for (int c = 0; c < 3; ++c) {
    bh_dual gi = bd_mul(fi, m[c]), gl = bd_mul(fl, n[c]);
    G[c] = gi;
    G[9 + c] = gl;
    G[3 + c] = bd_sub(bd_mul(bd_sub(A, one), gi), bd_mul(Bq, gl));   /* dtheta/dx_j (LP eq. 2.12) */
    G[6 + c] = bd_sub(bd_mul(bd_sub(Bq, one), gl), bd_mul(A, gi));   /* dtheta/dx_k */
  }
}

/* ---------------------------------------------------------------- Zeeman of a face triad */

/* f = sum_i c_i t_i . B with the deformed triad of triangle (a, b, c):
 * t1 = u/|u|, t3 = (u x v)/|u x v|, t2 = t3 x t1, u = x_b - x_a, v = x_c - x_a. */
/* (derivatives with respect to u [0..2] and v [3..5]) */
static bh_jet triad_dot(const double *xa, const double *xb, const double *xc, const double c[3], const double B[3]) {
  bh_jet u[3], v[3], w[3], t1[3], t2[3], t3[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = bj_const(xb[k] - xa[k]);
    u[k].d[k] = 1.0;
    v[k] = bj_const(xc[k] - xa[k]);
    v[k].d[3 + k] = 1.0;
  }
  bj_cross(u, v, w);
  bh_jet uu = bj_dot(u, u), ww = bj_dot(w, w);
  bh_jet iu = bj_rsqrt(&uu), iw = bj_rsqrt(&ww);
  for (int k = 0; k < 3; ++k) {
    t1[k] = bj_mul(&u[k], &iu);
    t3[k] = bj_mul(&w[k], &iw);
  }
  bj_cross(t3, t1, t2);
  bh_jet f = bj_const(0.0);
  for (int k = 0; k < 3; ++k) {
    bh_jet s = bj_scale(t1[k], c[0] * B[k]);
    f = bj_add(f, &s);
    s = bj_scale(t2[k], c[1] * B[k]);
    f = bj_add(f, &s);
    s = bj_scale(t3[k], c[2] * B[k]);
    f = bj_add(f, &s);
  }
  return f;
}

/* the same value in plain arithmetic (energy-only evaluations: line searches) */
static double triad_dot_value(const double *xa, const double *xb, const double *xc, const double c[3], const double B[3]) {
  double u[3], v[3], w[3], t2[3];
  sub3(xb, xa, u);
  sub3(xc, xa, v);
  cross3(u, v, w);
  double lu = norm3(u), lw = norm3(w);
  for (int k = 0; k < 3; ++k) { u[k] /= lu; w[k] /= lw; }
  cross3(w, u, t2);
  return c[0] * dot3(u, B) + c[1] * dot3(t2, B) + c[2] * dot3(w, B);
}

/* ---------------------------------------------------------------- assembly */

/* Add a local Hessian block (nl nodes, matrix [3 nl x 3 nl] row-major) and gradient. */
static void add_local(const mf_bh *bh, bh_sink *s, const int *nodes, int nl, const double *gl, const double *Hl) {
  int n3 = 3 * nl;
  if (s->g)
    for (int a = 0; a < nl; ++a)
      for (int c = 0; c < 3; ++c) s->g[3 * nodes[a] + c] += gl[3 * a + c];
  if (!Hl) return;
  if (s->dense) {
    int N = 3 * bh->nv;
    for (int a = 0; a < n3; ++a)
      for (int b = 0; b < n3; ++b) s->dense[(size_t)(3 * nodes[a / 3] + a % 3) * N + 3 * nodes[b / 3] + b % 3] += Hl[a * n3 + b];
  }
  if (s->sparse) {
    for (int a = 0; a < n3; ++a) {
      int fa = bh->fmap[3 * nodes[a / 3] + a % 3];
      if (fa < 0) continue;
      for (int b = 0; b < n3; ++b) {
        int fb = bh->fmap[3 * nodes[b / 3] + b % 3];
        if (fb < 0 || fa > fb) continue;
        /* upper triangle: row fa of column fb */
        int lo = s->Ap[fb], hi = s->Ap[fb + 1] - 1;
        while (lo <= hi) {
          int mid = (lo + hi) >> 1;
          if (s->Ai[mid] < fa) lo = mid + 1;
          else if (s->Ai[mid] > fa) hi = mid - 1;
          else { s->sparse[mid] += Hl[a * n3 + b]; break; }
        }
      }
    }
  }
}

void bh_sink_add(const mf_bh *bh, bh_sink *s, const int *nodes, int nl, const double *gl, const double *Hl) {
  add_local(bh, s, nodes, nl, gl, Hl);
}

void bh_assemble(const mf_bh *bh, double B, const double *x, double *E, bh_sink *s) {
  double Et = 0.0;
  int want = s && (s->g || s->dense || s->sparse);
  int wantH = s && (s->dense || s->sparse);
  double Bv[3] = {B * bh->field_dir[0], B * bh->field_dir[1], B * bh->field_dir[2]};
  double Es = bh->E / bh->E0;
  int mech = !(s && s->zeeman_only);
  /* bars */
  for (int b = 0; mech && b < bh->n_bars; ++b) {
    const bh_bar *r = &bh->bars[b];
    double d[3];
    sub3(x + 3 * r->v[1], x + 3 * r->v[0], d);
    double l = norm3(d), k = Es * bh->bar_factor * r->k, dl = l - r->L;
    Et += 0.5 * k * dl * dl;
    if (!want) continue;
    double e[3] = {d[0] / l, d[1] / l, d[2] / l}, gl[6], Hl[36];
    for (int c = 0; c < 3; ++c) { gl[c] = -k * dl * e[c]; gl[3 + c] = k * dl * e[c]; }
    if (wantH) {
      double t = k * dl / l;
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) {
          double kk = k * e[p] * e[q] + t * ((p == q) - e[p] * e[q]);
          Hl[p * 6 + q] = kk; Hl[(p + 3) * 6 + q + 3] = kk;
          Hl[p * 6 + q + 3] = -kk; Hl[(p + 3) * 6 + q] = -kk;
        }
    }
    add_local(bh, s, r->v, 2, gl, wantH ? Hl : NULL);
  }
  /* hinges */
  for (int h = 0; mech && h < bh->n_hinges; ++h) {
    const bh_hinge *g = &bh->hinges[h];
    double k = Es * g->k * (g->crease > 0 ? bh->crease_factor[g->crease - 1] : bh->panel_factor);
    double rho = bh_hinge_angle(bh, x, h), dr = rho - g->rho0;
    Et += 0.5 * k * dr * dr;
    if (!want) continue;
    bh_dual G[12];
    hinge_grad(x + 3 * g->v[0], x + 3 * g->v[1], x + 3 * g->v[2], x + 3 * g->v[3], G);
    double gl[12], Hl[144];
    for (int a = 0; a < 12; ++a) gl[a] = k * dr * G[a].v;
    if (wantH)
      for (int a = 0; a < 12; ++a)
        for (int b = 0; b < 12; ++b)
          Hl[a * 12 + b] = k * G[a].v * G[b].v + k * dr * 0.5 * (G[a].d[b] + G[b].d[a]);
    add_local(bh, s, g->v, 4, gl, wantH ? Hl : NULL);
  }
  /* Zeeman: -sum over the patches' shares M V_tri (R_tri m~) . B = -sum_i c_i t_i . B */
  if (B != 0.0)
    for (int q = 0; q < bh->n_magnets; ++q) {
      const bh_magnet *mg = &bh->magnets[q];
      double sc = -bh->M * bh->patch_factor[mg->patch];
      if (sc == 0.0) continue;
      if (!want) {
        Et += sc * triad_dot_value(x + 3 * mg->v[0], x + 3 * mg->v[1], x + 3 * mg->v[2], mg->c, Bv);
        continue;
      }
      bh_jet f = triad_dot(x + 3 * mg->v[0], x + 3 * mg->v[1], x + 3 * mg->v[2], mg->c, Bv);
      Et += sc * f.v;
      if (!want) continue;
      /* x_a, x_b, x_c from (u, v): d/dx_a = -(d/du + d/dv), d/dx_b = d/du, d/dx_c = d/dv */
      double gl[9], Hl[81];
      static const double T[3][2] = {{-1, -1}, {1, 0}, {0, 1}};
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 3; ++k) gl[3 * a + k] = sc * (T[a][0] * f.d[k] + T[a][1] * f.d[3 + k]);
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 3; ++k)
          for (int b = 0; b < 3; ++b)
            for (int l = 0; l < 3; ++l) {
              double h = 0;
              for (int p2 = 0; p2 < 2; ++p2)
                for (int q2 = 0; q2 < 2; ++q2) h += T[a][p2] * T[b][q2] * f.h[(3 * p2 + k) * BH_NJ + 3 * q2 + l];
              Hl[(3 * a + k) * 9 + 3 * b + l] = sc * h;
            }
      add_local(bh, s, mg->v, 3, gl, wantH ? Hl : NULL);
    }
  /* gravity: -sum m_n g . x_n (linear) */
  if (bh->g != 0.0 && mech)
    for (int n = 0; n < bh->nv; ++n)
      for (int c = 0; c < 3; ++c) {
        double w = bh->mass[n] * bh->g * bh->g_dir[c];
        Et -= w * x[3 * n + c];
        if (s && s->g) s->g[3 * n + c] -= w;
      }
  if (mech) Et += bh_contact_assemble(bh, x, s);
  if (E) *E = Et;
}

int mf_bh_energy(mf_bh *bh, double B, const double *x, double *E, double *g, double *H) {
  MF_CHECK(bh && x, MF_ERR_USAGE, "mf_bh_energy: NULL argument");
  int N = 3 * bh->nv;
  bh_sink s = {0};
  s.g = g;
  s.dense = H;
  if (g) memset(g, 0, (size_t)N * sizeof *g);
  if (H) memset(H, 0, (size_t)N * (size_t)N * sizeof *H);
  bh_assemble(bh, B, x, E, &s);
  return 0;
}

double mf_bh_crease_stiffness(const mf_bh *bh, int k) {
  if (k < 1 || k > bh->n_creases || bh->crease_hinge[k - 1] < 0) return NAN;
  return bh->E / bh->E0 * bh->hinges[bh->crease_hinge[k - 1]].k * bh->crease_factor[k - 1];   /* as in the energy */
}

double mf_bh_fold(const mf_bh *bh, const double *x, int k) {
  if (k < 1 || k > bh->n_creases || bh->crease_hinge[k - 1] < 0) return NAN;
  return bh_hinge_angle(bh, x, bh->crease_hinge[k - 1]);
}

/* ---------------------------------------------------------------- building */

typedef struct { int a, b, t0, t1, c0, c1; } tri_edge;  /* a < b; triangles and their third vertices */

static int cmp_edge(const void *p, const void *q) {
  const int *x = p, *y = q;
  if (x[0] != y[0]) return (x[0] > y[0]) - (x[0] < y[0]);
  return (x[1] > y[1]) - (x[1] < y[1]);
}


/* The pattern's <effects>: crease-stiffness:k and patch-magnetization:i (factors); the facade has
 * refused any other and checked values and locations. */
static int apply_effects(mf_bh *bh, const mf_pattern *p) {
  for (int i = 0; i < mf_pattern_n_effects(p); ++i) {
    const mf_effect *e = mf_pattern_effect(p, i);
    const mf_effect_info *info = mf_effect_find(e->name);
    double v = mf_effect_value(info, e->params, e->n_params, 0);
    int loc = e->location;
    if (info->id == MF_EFFECT_CREASE_STIFFNESS && loc >= 1 && loc <= bh->n_creases) bh->crease_factor[loc - 1] = v;
    if (info->id == MF_EFFECT_PATCH_MAGNETIZATION && loc >= 1 && loc <= bh->n_patches) bh->patch_factor[loc - 1] = v;
  }
  return 0;
}

/* The build's workspace: the triangulated sheet (owned until it moves into the model), its
 * counts, the face thicknesses and the triangle edges matched in pairs. */
typedef struct {
  const mf_pattern *p;
  mf_sheet *sh;
  const mf_material *sm;
  const int *tri, *tf;
  int nt, nv, nf, npatch, nte;
  double t, nu;    /* panel thickness (m), the substrate's Poisson ratio */
  double *tface;   /* [nf] substrate + thickest patch (panel bending) */
  int *ed;         /* [5 * 3 nt]: a, b, tri, third vertex, start of the CCW edge (sorted by a, b) */
  tri_edge *te;    /* [nte] */
  int *edge_order; /* [n_edges] sheet edges sorted by their vertex pair */
} bh_build;

static int bh_build_done(bh_build *bc, int err) {
  mf_free(bc->tface);
  mf_free(bc->ed);
  mf_free(bc->te);
  mf_free(bc->edge_order);
  mf_sheet_destroy(&bc->sh);
  return err;
}

/* the sheet (triangulated here when it has no triangles), parameters, directions, positions */
static int bh_read(mf_bh *bh, bh_build *bc, const mf_model_options *opt) {
  int err = 0;
  const mf_pattern *p = bc->p;
  if (opt) bh->opt = *opt; else mf_model_options_default(&bh->opt);
  MF_CALL_GOTO(mf_sheet_clone(mf_pattern_sheet(p), &bc->sh));
  mf_sheet *sh = bc->sh;
  mf_sheet_triangles(sh, &bc->tri, &bc->tf, &bc->nt);
  if (bc->nt == 0) {
    MF_CALL_GOTO(mf_sheet_triangulate_simple(sh));
    mf_sheet_triangles(sh, &bc->tri, &bc->tf, &bc->nt);
  }
  int nt = bc->nt;
  MF_CHECK_GOTO(nt > 0, MF_ERR_INPUT, "%s: the sheet has no faces to fold", mf_pattern_source(p));
  bc->sm = mf_pattern_material(p, mf_sheet_material(sh));
  MF_CHECK_GOTO(bc->sm != NULL, MF_ERR_INPUT, "%s: the sheet has no substrate material", mf_pattern_source(p));
  int nv = bc->nv = bh->nv = mf_sheet_n_vertices(sh);
  bc->nf = mf_sheet_n_faces(sh);
  bc->t = mf_sheet_thickness(sh);
  bc->nu = mf_material_poisson(bc->sm);
  bh->E0 = bh->E = mf_material_youngs(bc->sm);
  bh->M = 1.0;
  bh->bar_factor = bh->panel_factor = 1.0;
  double g3[3];
  mf_pattern_gravity3(p, g3, NULL);
  bh->g0 = bh->g = norm3(g3);
  for (int k = 0; k < 3; ++k) bh->g_dir[k] = bh->g > 0 ? g3[k] / bh->g : 0.0;
  const mf_field *fd = mf_pattern_field(p);
  for (int k = 0; k < 3; ++k) bh->field_dir[k] = fd->direction3[k];
  if (norm3(bh->field_dir) == 0.0) { bh->field_dir[0] = fd->direction[0]; bh->field_dir[1] = fd->direction[1]; }
  MF_CHECK_GOTO(norm3(bh->field_dir) > 0.5, MF_ERR_INPUT, "%s: the field has no direction", mf_pattern_source(p));
  MF_MALLOC_GOTO(bh->X0, 3 * (size_t)nv, double);
  for (int i = 0; i < nv; ++i) {
    double xy[2];
    mf_sheet_vertex(sh, i, xy);
    bh->X0[3 * i] = xy[0]; bh->X0[3 * i + 1] = xy[1]; bh->X0[3 * i + 2] = 0.0;
  }
  MF_MALLOC_GOTO(bh->tri, 3 * (size_t)nt, int);
  MF_MALLOC_GOTO(bh->tri_face, nt, int);
  memcpy(bh->tri, bc->tri, 3 * (size_t)nt * sizeof(int));
  memcpy(bh->tri_face, bc->tf, (size_t)nt * sizeof(int));
  bh->nt = nt;
  bh->nf = bc->nf;
done:
  return err;
}

/* the supports, before anything large is built: fixed vertices (and those of fixed faces), three
 * of them not on a line, the free DoFs' map */
static int bh_supports(mf_bh *bh, bh_build *bc) {
  int err = 0, nv = bc->nv, nt = bc->nt;
  const mf_pattern *p = bc->p;
  mf_sheet *sh = bc->sh;
  MF_MALLOC_GOTO(bh->fixed, nv, int);
  for (int i = 0; i < nv; ++i) bh->fixed[i] = 0;
  for (int k = 0; k < mf_sheet_n_fixed_vertices(sh); ++k) bh->fixed[mf_sheet_fixed_vertex(sh, k, NULL)] = 1;
  for (int k = 0; k < mf_sheet_n_fixed_faces(sh); ++k) {
    const int *fv;
    int n;
    mf_sheet_face(sh, mf_sheet_fixed_face(sh, k, NULL), &fv, &n);
    for (int z = 0; z < n; ++z) bh->fixed[fv[z]] = 1;
  }
  {
    /* three non-collinear fixed vertices stop the rigid motions */
    int i0 = -1, i1 = -1, ok = 0;
    double area_scale = 0.0;
    for (int k = 0; k < nt; ++k) {
      int *v = bh->tri + 3 * k;
      area_scale += fabs(tri_area2d(bh->X0 + 3 * v[0], bh->X0 + 3 * v[1], bh->X0 + 3 * v[2]));
    }
    bh->L_ref = sqrt(area_scale);
    for (int i = 0; i < nv && !ok; ++i) {
      if (!bh->fixed[i]) continue;
      if (i0 < 0) { i0 = i; continue; }
      if (i1 < 0) { i1 = i; continue; }
      if (fabs(tri_area2d(bh->X0 + 3 * i0, bh->X0 + 3 * i1, bh->X0 + 3 * i)) > 1e-6 * area_scale) ok = 1;
    }
    MF_CHECK_GOTO(ok, MF_ERR_INPUT,
                  "%s: the sheet needs a <fix face=..> or three fixed vertices not on a line (it would float freely)",
                  mf_pattern_source(p));
  }
  MF_MALLOC_GOTO(bh->fmap, 3 * (size_t)nv, int);
  bh->n_free = 0;
  for (int i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c) bh->fmap[3 * i + c] = bh->fixed[i] ? -1 : bh->n_free++;
  MF_CHECK_GOTO(bh->n_free > 0, MF_ERR_INPUT, "%s: every vertex of the sheet is fixed", mf_pattern_source(p));
done:
  return err;
}

/* face thickness: the panel thickness + thickest patch on it (panel bending) */
static int bh_face_thickness(bh_build *bc) {
  int err = 0, nf = bc->nf;
  mf_sheet *sh = bc->sh;
  MF_MALLOC_GOTO(bc->tface, nf, double);
  MF_CALL_GOTO(mf_sheet_locate_patches(sh, mf_pattern_source(bc->p)));
  bc->npatch = mf_sheet_n_patches(sh);
  MF_CALL_GOTO(mf_sheet_face_thickness(sh, bc->tface));
done:
  return err;
}

/* triangle edges, sorted, matched in pairs (t0 has the CCW edge a -> b) */
static int bh_triangle_edges(bh_build *bc) {
  int err = 0, nt = bc->nt;
  const int *tri = bc->tri;
  const mf_pattern *p = bc->p;
  MF_MALLOC_GOTO(bc->ed, 5 * 3 * (size_t)nt, int);
  int *ed = bc->ed;
  for (int k = 0; k < nt; ++k)
    for (int e = 0; e < 3; ++e) {
      int a = tri[3 * k + e], b = tri[3 * k + (e + 1) % 3], c = tri[3 * k + (e + 2) % 3];
      int *r = ed + 5 * (3 * k + e);
      r[0] = a < b ? a : b; r[1] = a < b ? b : a; r[2] = k; r[3] = c; r[4] = a;  /* r[4]: start of the CCW edge */
    }
  qsort(ed, 3 * (size_t)nt, 5 * sizeof(int), cmp_edge);
  MF_MALLOC_GOTO(bc->te, 3 * (size_t)nt, tri_edge);
  tri_edge *te = bc->te;
  int nte = 0;
  for (int i = 0; i < 3 * nt;) {
    int *r = ed + 5 * i;
    tri_edge *q = &te[nte++];
    q->a = r[0]; q->b = r[1]; q->t0 = r[2]; q->c0 = r[3]; q->t1 = -1; q->c1 = -1;
    int j = i + 1;
    if (j < 3 * nt && ed[5 * j] == r[0] && ed[5 * j + 1] == r[1]) {
      /* orient: t0 has the CCW edge a -> b (its third vertex on the left of a->b) */
      int *s2 = ed + 5 * j;
      if (r[4] == q->a) { q->t1 = s2[2]; q->c1 = s2[3]; }
      else { q->t0 = s2[2]; q->c0 = s2[3]; q->t1 = r[2]; q->c1 = r[3]; }
      j++;
      MF_CHECK_GOTO(!(j < 3 * nt && ed[5 * j] == r[0] && ed[5 * j + 1] == r[1]), MF_ERR_INPUT,
                    "%s: vertices %d-%d: an edge of more than two triangles (the faces overlap)", mf_pattern_source(p), r[0], r[1]);
    } else if (r[4] != q->a) {
      /* single triangle with the edge b -> a: swap a, b so that t0 has a -> b */
      int tmp = q->a; q->a = q->b; q->b = tmp;
    }
    i = j;
  }
  bc->nte = nte;
done:
  return err;
}

/* sheet edges sorted by (smaller, larger) vertex, ties by index: the first edge of a vertex pair */
static const mf_sheet *edge_cmp_sheet;
static void edge_key(int e, int *lo, int *hi) {
  const mf_sheet_edge *E = mf_sheet_edge_get(edge_cmp_sheet, e);
  *lo = E->v[0] < E->v[1] ? E->v[0] : E->v[1];
  *hi = E->v[0] < E->v[1] ? E->v[1] : E->v[0];
}
static int cmp_sheet_edge(const void *x, const void *y) {
  int a = *(const int *)x, b = *(const int *)y, la, ha, lb, hb;
  edge_key(a, &la, &ha);
  edge_key(b, &lb, &hb);
  if (la != lb) return (la > lb) - (la < lb);
  if (ha != hb) return (ha > hb) - (ha < hb);
  return (a > b) - (a < b);
}

/* the sheet edge between vertices a and b, or -1 (binary search in edge_order) */
static int find_sheet_edge(const bh_build *bc, int n_edges, int a, int b) {
  int lo = a < b ? a : b, hi = a < b ? b : a, l = 0, r = n_edges;
  edge_cmp_sheet = bc->sh;
  while (l < r) {
    int m = (l + r) / 2, ml, mh;
    edge_key(bc->edge_order[m], &ml, &mh);
    if (ml < lo || (ml == lo && mh < hi)) l = m + 1; else r = m;
  }
  if (l < n_edges) {
    int ml, mh;
    edge_key(bc->edge_order[l], &ml, &mh);
    if (ml == lo && mh == hi) return bc->edge_order[l];
  }
  return -1;
}

/* bars: k = E t sum_tri A_tri / L^2 over the panel triangles (exact for an equilateral triangular
 * lattice: E_2D = E t, nu = 1/3), plus E t_c w / L of the crease strip along a crease; hinges: the
 * sheet's creases (the strip in cylindrical bending, plate modulus) and the panels' diagonals
 * (calibrated on the plate's energy, mf_sheet_panel_stiffness) */
static int bh_bars_hinges(mf_bh *bh, bh_build *bc) {
  int err = 0, nte = bc->nte;
  const mf_pattern *p = bc->p;
  mf_sheet *sh = bc->sh;
  const int *tri = bc->tri, *tf = bc->tf;
  const tri_edge *te = bc->te;
  const double *tface = bc->tface;
  double t = bc->t;
  int n_edges = mf_sheet_n_edges(sh);
  MF_MALLOC_GOTO(bc->edge_order, n_edges > 0 ? n_edges : 1, int);
  for (int e = 0; e < n_edges; ++e) bc->edge_order[e] = e;
  edge_cmp_sheet = sh;
  qsort(bc->edge_order, (size_t)n_edges, sizeof *bc->edge_order, cmp_sheet_edge);
  MF_MALLOC_GOTO(bh->bars, nte, bh_bar);
  MF_MALLOC_GOTO(bh->hinges, nte, bh_hinge);
  int ncr = bh->n_creases = mf_sheet_n_creases(sh);
  MF_MALLOC_GOTO(bh->crease_hinge, ncr > 0 ? ncr : 1, int);
  MF_MALLOC_GOTO(bh->crease_factor, ncr > 0 ? ncr : 1, double);
  for (int k = 0; k < ncr; ++k) { bh->crease_hinge[k] = -1; bh->crease_factor[k] = 1.0; }
  for (int i = 0; i < nte; ++i) {
    const tri_edge *q = &te[i];
    const double *Xa = bh->X0 + 3 * q->a, *Xb = bh->X0 + 3 * q->b;
    double d[3];
    sub3(Xb, Xa, d);
    double L = norm3(d), A = 0.0;
    MF_CHECK_GOTO(L > 0, MF_ERR_INPUT, "%s: vertices %d and %d coincide", mf_pattern_source(p), q->a, q->b);
    int tt[2] = {q->t0, q->t1};
    for (int z = 0; z < 2; ++z)
      if (tt[z] >= 0) A += fabs(tri_area2d(bh->X0 + 3 * tri[3 * tt[z]], bh->X0 + 3 * tri[3 * tt[z] + 1], bh->X0 + 3 * tri[3 * tt[z] + 2]));
    bh_bar *b = &bh->bars[bh->n_bars++];
    b->v[0] = q->a; b->v[1] = q->b; b->L = L; b->k = bh->E0 * t * A / (L * L);
    if (bh->L_min == 0.0 || L < bh->L_min) bh->L_min = L;
    if (b->k > bh->kb_max) bh->kb_max = b->k;
    if (q->t1 < 0) continue;
    /* which sheet edge is it? */
    int se = find_sheet_edge(bc, n_edges, q->a, q->b);
    int crease = 0;
    double k;
    if (se >= 0) {
      const mf_sheet_edge *E = mf_sheet_edge_get(sh, se);
      if (E->kind == MF_EDGE_CUT || E->kind == MF_EDGE_BOUNDARY) continue;
      for (int c = 1; c <= ncr; ++c)
        if (mf_sheet_crease_edge(sh, c) == se) crease = c;
      double w = mf_sheet_edge_width(sh, se), tc = mf_sheet_edge_thickness(sh, se);
      MF_CHECK_GOTO(w > 0, MF_ERR_INPUT, "%s:%d: crease %d has no width (set crease-width on the sheet)",
                    mf_pattern_source(p), E->line, crease);
      k = mf_sheet_fold_stiffness(L, w, tc, bh->E0, bc->nu);        /* L D_c / w */
      b->k += bh->E0 * tc * w / L;                                  /* the crease strip in tension along it */
      if (b->k > bh->kb_max) bh->kb_max = b->k;
      if (k > bh->kf_max) bh->kf_max = k;
    } else {
      /* a diagonal inside a face: panel bending of the quad of its two triangles */
      int f = tf[q->t0];
      const double *X = bh->X0;
      k = mf_sheet_panel_stiffness(X + 3 * q->a, X + 3 * q->b, X + 3 * q->c0, X + 3 * q->c1, tface[f], bh->E0, bc->nu);
      MF_CHECK_GOTO(isfinite(k) && k > 0, MF_ERR_INPUT, "%s: face %d: a degenerate pair of triangles at vertices %d-%d",
                    mf_pattern_source(p), f, q->a, q->b);
    }
    bh_hinge *g = &bh->hinges[bh->n_hinges];
    g->v[0] = q->c0; g->v[1] = q->a; g->v[2] = q->b; g->v[3] = q->c1;
    g->k = k; g->rho0 = 0.0; g->crease = crease;
    if (crease > 0) bh->crease_hinge[crease - 1] = bh->n_hinges; else bh->n_panel++;
    bh->n_hinges++;
  }
done:
  return err;
}

/* hinge references, lumped masses of the substrate */
static int bh_masses(mf_bh *bh, bh_build *bc) {
  int err = 0, nv = bc->nv, nt = bc->nt;
  const mf_material *sm = bc->sm;
  double t = bc->t;
  MF_MALLOC_GOTO(bh->rho_ref, bh->n_hinges > 0 ? bh->n_hinges : 1, double);
  for (int h = 0; h < bh->n_hinges; ++h) bh->rho_ref[h] = 0.0;
  MF_MALLOC_GOTO(bh->mass, nv, double);
  for (int i = 0; i < nv; ++i) bh->mass[i] = 0.0;
  for (int k = 0; k < nt; ++k) {
    int *v = bh->tri + 3 * k;
    double A = fabs(tri_area2d(bh->X0 + 3 * v[0], bh->X0 + 3 * v[1], bh->X0 + 3 * v[2]));
    for (int z = 0; z < 3; ++z) bh->mass[v[z]] += sm->density * t * A / 3.0;
  }
done:
  return err;
}

/* ---------------------------------------------------------------- a patch's footprint */

/* Clipping a polygon by a half-plane at most doubles its vertices: three half-planes (a triangle)
 * take a patch of MF_SHEET_POLY_MAX corners to at most 8 MF_SHEET_POLY_MAX. */
#define BH_CLIP_MAX (8 * MF_SHEET_POLY_MAX)

/* Sutherland-Hodgman step: the part of P [n] on the left of a->b (s = +1; s = -1: the right). */
static int clip_half_plane(const double (*P)[2], int n, const double *a, const double *b, double s, double (*Q)[2]) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const double *p = P[i], *q = P[(i + 1) % n];
    double dp = s * ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]));
    double dq = s * ((b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]));
    if (dp >= 0) { Q[m][0] = p[0]; Q[m][1] = p[1]; ++m; }
    if ((dp >= 0) != (dq >= 0)) {
      double u = dp / (dp - dq);                                    /* the crossing on p->q */
      Q[m][0] = p[0] + u * (q[0] - p[0]); Q[m][1] = p[1] + u * (q[1] - p[1]); ++m;
    }
  }
  return m;
}

/* Area (m^2) and centroid c of patch q ∩ triangle (a, b, c). The triangle is convex, so clipping by
 * its three half-planes is exact for any simple patch, convex or not: where the patch leaves
 * and re-enters, the clipped loop runs back and forth along the triangle's edge, segments of
 * zero area and zero first moment. */
static double patch_tri_overlap(const mf_sheet_patch *q, const double *a, const double *b, const double *c, double cen[2]) {
  double P[BH_CLIP_MAX][2], Q[BH_CLIP_MAX][2];
  const double *tv[3] = {a, b, c};
  double s = tri_area2d(a, b, c) > 0 ? 1.0 : -1.0;
  int n = q->n;
  for (int i = 0; i < n; ++i) { P[i][0] = q->xy[i][0]; P[i][1] = q->xy[i][1]; }
  for (int e = 0; e < 3 && n > 0; ++e) {
    n = clip_half_plane((const double(*)[2])P, n, tv[e], tv[(e + 1) % 3], s, Q);
    memcpy(P, Q, (size_t)n * sizeof P[0]);
  }
  double A2 = 0, cx = 0, cy = 0;
  for (int i = 0; i < n; ++i) {
    int j = (i + 1) % n;
    double w = P[i][0] * P[j][1] - P[j][0] * P[i][1];
    A2 += w; cx += (P[i][0] + P[j][0]) * w; cy += (P[i][1] + P[j][1]) * w;   /* sum (p + q)(p x q) = 6 A c */
  }
  if (A2 == 0.0) { cen[0] = a[0]; cen[1] = a[1]; return 0.0; }
  cen[0] = cx / (3 * A2); cen[1] = cy / (3 * A2);
  return 0.5 * fabs(A2);
}

/* One patch over its face's triangles: each triangle's share of the patch (area A_k of the
 * overlap) gets the mass rho t_p A_k on its vertices with the barycentric weights of the
 * overlap's centroid (total and first moment exact per triangle), and, when magnetized, the
 * moment M t_p A_k m in that triangle's flat triad (t1 along v0->v1, t3 = +-z with the
 * triangle's orientation so that it is the normal (v1 - v0) x (v2 - v0) of the triad). */
static int patch_spread(mf_bh *bh, bh_build *bc, int q) {
  int err = 0, nt = bc->nt;
  const mf_sheet_patch *pq = mf_sheet_patch_get(bc->sh, q);
  const mf_material *pm = mf_pattern_material(bc->p, pq->material);
  double A = poly_area(pq), cover = 0.0;
  for (int k = 0; k < nt; ++k) {
    double cen[2];
    int *v = bh->tri + 3 * k;
    if (bc->tf[k] == pq->face) cover += patch_tri_overlap(pq, bh->X0 + 3 * v[0], bh->X0 + 3 * v[1], bh->X0 + 3 * v[2], cen);
  }
  /* the patch lies in its face (mf_sheet_locate_patches) and the face's triangles tile it */
  MF_CHECK_GOTO(fabs(cover - A) <= 1e-4 * A, MF_ERR_INPUT,
                "%s:%d: <patch> of %g mm^2: its face's triangles cover %g mm^2 of it (the triangles do not tile face %d)",
                mf_pattern_source(bc->p), pq->line, A * 1e6, cover * 1e6, pq->face);
  for (int k = 0; k < nt; ++k) {
    int *v = bh->tri + 3 * k;
    const double *a = bh->X0 + 3 * v[0], *b = bh->X0 + 3 * v[1], *c = bh->X0 + 3 * v[2];
    double cen[2], Ak = bc->tf[k] == pq->face ? patch_tri_overlap(pq, a, b, c, cen) : 0.0;
    if (Ak <= 1e-12 * A) continue;                                 /* a touching edge or corner */
    double Vk = pq->thickness * Ak * A / cover;                      /* the shares add up to the patch */
    double d = 2.0 * tri_area2d(a, b, c);
    double w1 = ((cen[0] - a[0]) * (c[1] - a[1]) - (cen[1] - a[1]) * (c[0] - a[0])) / d;
    double w2 = ((b[0] - a[0]) * (cen[1] - a[1]) - (b[1] - a[1]) * (cen[0] - a[0])) / d;
    double w[3] = {1 - w1 - w2, w1, w2};
    for (int z = 0; z < 3; ++z) bh->mass[v[z]] += pm->density * Vk * w[z];
    if (pm->remanence <= 0) continue;
    bh_magnet *mg = &bh->magnets[bh->n_magnets++];
    mg->v[0] = v[0]; mg->v[1] = v[1]; mg->v[2] = v[2];
    mg->patch = q;
    double e1[3], e2[3], e3[3] = {0, 0, d > 0 ? 1.0 : -1.0};
    sub3(b, a, e1);
    double l = norm3(e1);
    for (int z = 0; z < 3; ++z) e1[z] /= l;
    cross3(e3, e1, e2);
    mg->c[0] = pm->remanence * Vk * dot3(pq->magnetization, e1);
    mg->c[1] = pm->remanence * Vk * dot3(pq->magnetization, e2);
    mg->c[2] = pm->remanence * Vk * dot3(pq->magnetization, e3);
  }
done:
  return err;
}

/* the patches: mass and moment spread over the triangles of their face by overlap area */
static int bh_magnets(mf_bh *bh, bh_build *bc) {
  int err = 0, nf = bc->nf, npatch = bc->npatch, nt = bc->nt, cap = 0;
  const mf_pattern *p = bc->p;
  mf_sheet *sh = bc->sh;
  bh->n_patches = npatch;
  for (int q = 0; q < npatch; ++q) {
    const mf_sheet_patch *pq = mf_sheet_patch_get(sh, q);
    const mf_material *pm = mf_pattern_material(p, pq->material);
    MF_CHECK_GOTO(pm != NULL && pq->face >= 0 && pq->face < nf, MF_ERR_INPUT, "%s:%d: <patch> lies on no face",
                  mf_pattern_source(p), pq->line);
    for (int k = 0; k < nt; ++k) cap += bc->tf[k] == pq->face;
  }
  MF_MALLOC_GOTO(bh->magnets, cap > 0 ? cap : 1, bh_magnet);
  MF_MALLOC_GOTO(bh->patch_factor, npatch > 0 ? npatch : 1, double);
  MF_MALLOC_GOTO(bh->M_ref, npatch > 0 ? npatch : 1, double);
  for (int q = 0; q < npatch; ++q) {
    const mf_sheet_patch *pq = mf_sheet_patch_get(sh, q);
    const mf_material *pm = mf_pattern_material(p, pq->material);
    bh->patch_factor[q] = 1.0;
    bh->M_ref[q] = pm->remanence;
    bh->m_total += pm->remanence * poly_area(pq) * pq->thickness;
    bh->n_magnetized += pm->remanence > 0;
    MF_CALL_GOTO(patch_spread(bh, bc, q));
  }
done:
  return err;
}

int mf_bh_create(const mf_pattern *p, const mf_model_options *opt, mf_bh **out) {
  int err = 0;
  mf_bh *bh = NULL;
  bh_build c;
  memset(&c, 0, sizeof c);
  c.p = p;
  MF_CHECK(p && out, MF_ERR_USAGE, "mf_bh_create: NULL argument");
  *out = NULL;
  MF_CHECK(mf_pattern_sheet(p) != NULL, MF_ERR_INPUT, "%s: the pattern has no sheet", mf_pattern_source(p));
  MF_MALLOC_GOTO(bh, 1, mf_bh);
  MF_CALL_GOTO(bh_read(bh, &c, opt));
  MF_CALL_GOTO(bh_supports(bh, &c));
  MF_CALL_GOTO(bh_face_thickness(&c));
  MF_CALL_GOTO(bh_triangle_edges(&c));
  MF_CALL_GOTO(bh_bars_hinges(bh, &c));
  MF_CALL_GOTO(bh_masses(bh, &c));
  MF_CALL_GOTO(bh_magnets(bh, &c));
  for (int i = 0; i < c.nv; ++i) bh->m_weight += bh->mass[i];
  MF_CALL_GOTO(bh_contact_create(bh, c.t));
  MF_CALL_GOTO(bh_sparse_setup(bh));
  MF_CALL_GOTO(apply_effects(bh, p));
  bh->sheet = c.sh;
  c.sh = NULL;
  *out = bh;
  bh = NULL;
done:
  mf_bh_destroy(&bh);
  return bh_build_done(&c, err);
}

void mf_bh_destroy(mf_bh **pb) {
  if (!pb || !*pb) return;
  mf_bh *bh = *pb;
  bh_sparse_free(bh);
  bh_contact_destroy(&bh->contact);
  mf_sheet_destroy(&bh->sheet);
  mf_free(bh->X0); mf_free(bh->tri); mf_free(bh->tri_face);
  mf_free(bh->bars); mf_free(bh->hinges); mf_free(bh->magnets); mf_free(bh->rho_ref);
  mf_free(bh->crease_hinge); mf_free(bh->crease_factor); mf_free(bh->patch_factor); mf_free(bh->M_ref);
  mf_free(bh->mass); mf_free(bh->fixed); mf_free(bh->fmap);
  mf_free(bh);
  *pb = NULL;
}

/* ---------------------------------------------------------------- sparsity */

/* The Hessian couples the 3 DoFs of every vertex with those of the vertices it shares a bar,
 * hinge or magnet triad with: one element per vertex (its diagonal block) and per term. */
int bh_sparse_setup(mf_bh *bh) {
  int ncp = bh_contact_n_pattern(bh);
  int err = 0, ne = bh->nv + bh->n_bars + bh->n_hinges + bh->n_magnets + ncp, e = 0;
  int *ptr = NULL, *len = NULL, *dof = NULL;
  long nd = 3L * bh->nv + 6L * bh->n_bars + 12L * bh->n_hinges + 9L * bh->n_magnets + 12L * ncp, at = 0;
  MF_MALLOC_GOTO(ptr, ne, int);
  MF_MALLOC_GOTO(len, ne, int);
  MF_MALLOC_GOTO(dof, nd, int);
#define ELEM(nodes, m)                                                              \
  do {                                                                              \
    ptr[e] = (int)at;                                                               \
    len[e++] = 3 * (m);                                                             \
    for (int a = 0; a < (m); ++a)                                                   \
      for (int c = 0; c < 3; ++c) dof[at++] = bh->fmap[3 * (nodes)[a] + c];         \
  } while (0)
  for (int i = 0; i < bh->nv; ++i) ELEM(&i, 1);
  for (int b = 0; b < bh->n_bars; ++b) ELEM(bh->bars[b].v, 2);
  for (int h = 0; h < bh->n_hinges; ++h) ELEM(bh->hinges[h].v, 4);
  for (int q = 0; q < bh->n_magnets; ++q) ELEM(bh->magnets[q].v, 3);
  for (int q = 0; q < ncp; ++q) {
    int nodes[4];
    bh_contact_pattern_pair(bh, q, nodes);
    ELEM(nodes, 4);
  }
#undef ELEM
  MF_CALL_GOTO(mf_sparse_create_pattern(bh->n_free, ne, ptr, len, dof, MF_SPARSE_LDL | MF_SPARSE_NO_MAP,
                                        "sheet Hessian", &bh->H));
  bh->nnz_H = mf_sparse_nnz(bh->H);
done:
  mf_free(ptr);
  mf_free(len);
  mf_free(dof);
  return err;
}

void bh_sparse_free(mf_bh *bh) { mf_sparse_destroy(&bh->H); }

/* ---------------------------------------------------------------- small accessors */

int mf_bh_n_creases(const mf_bh *bh) { return bh->n_creases; }
int mf_bh_n_state(const mf_bh *bh) { return 3 * bh->nv; }
int mf_bh_n_vertices(const mf_bh *bh) { return bh->nv; }
const struct mf_sheet *mf_bh_sheet(const mf_bh *bh) { return bh->sheet; }

void mf_bh_counts(const mf_bh *bh, int *n_bars, int *n_folds, int *n_panel, int *n_magnets) {
  if (n_bars) *n_bars = bh->n_bars;
  if (n_folds) *n_folds = bh->n_hinges - bh->n_panel;
  if (n_panel) *n_panel = bh->n_panel;
  if (n_magnets) *n_magnets = bh->n_magnetized;
}

int mf_bh_scale_stiffness(mf_bh *bh, double fb, double fp) {
  MF_CHECK(fb > 0 && fp > 0, MF_ERR_USAGE, "stiffness factors %g, %g must be positive", fb, fp);
  bh->bar_factor = fb;
  bh->panel_factor = fp;
  return 0;
}

int mf_bh_track(mf_bh *bh, const double *x) {
  MF_CHECK(bh && x, MF_ERR_USAGE, "mf_bh_track: NULL argument");
  for (int h = 0; h < bh->n_hinges; ++h) bh->rho_ref[h] = bh_hinge_angle(bh, x, h);
  return 0;
}

void mf_bh_get_stats(const mf_bh *bh, mf_bh_stats *st) { *st = bh->st; }

static double first_remanence(const mf_bh *bh) {
  double M0 = 0.0;
  for (int q = 0; q < bh->n_patches && M0 == 0.0; ++q) M0 = bh->M_ref[q];
  return M0;
}

/* parameters resolved and checked by the facade (bounds, locations) */
static int bh_get(const mf_bh *bh, const mf_param_ref *p, double *value) {
  switch (p->base) {
  case MF_PARAM_E: *value = bh->E; return 0;
  case MF_PARAM_M: *value = first_remanence(bh) * bh->M; return 0;
  case MF_PARAM_G: *value = bh->g; return 0;
  default: break;
  }
  int loc = p->effect.location;
  switch (p->effect.info->id) {
  case MF_EFFECT_CREASE_STIFFNESS: *value = bh->crease_factor[loc - 1]; return 0;
  case MF_EFFECT_PATCH_MAGNETIZATION: *value = bh->patch_factor[loc - 1]; return 0;
  default: MF_FAIL(MF_ERR_INTERNAL, "parameter of %s: not a sheet effect", p->effect.info->name);
  }
}

static int bh_set(mf_bh *bh, const mf_param_ref *p, double value) {
  switch (p->base) {
  case MF_PARAM_E: bh->E = value; return 0;
  case MF_PARAM_M: {
    double M0 = first_remanence(bh);
    MF_CHECK(M0 > 0, MF_ERR_INPUT, "parameter M: the sheet has no magnetic patch");
    bh->M = value / M0;
    return 0;
  }
  case MF_PARAM_G:
    bh->g = value;
    if (bh->g_dir[0] == 0 && bh->g_dir[1] == 0 && bh->g_dir[2] == 0) bh->g_dir[2] = -1.0;
    return 0;
  default: break;
  }
  int loc = p->effect.location;
  switch (p->effect.info->id) {
  case MF_EFFECT_CREASE_STIFFNESS: bh->crease_factor[loc - 1] = value; return 0;
  case MF_EFFECT_PATCH_MAGNETIZATION: bh->patch_factor[loc - 1] = value; return 0;
  default: MF_FAIL(MF_ERR_INTERNAL, "parameter of %s: not a sheet effect", p->effect.info->name);
  }
}

/* a name resolved for the engine-level calls (tests): the locations checked here */
static int resolve(const mf_bh *bh, const char *name, mf_param_ref *p) {
  MF_CALL(mf_param_parse(name, p));
  if (p->base != MF_PARAM_NONE) return 0;
  mf_effect_id id = p->effect.info->id;
  int n = id == MF_EFFECT_CREASE_STIFFNESS ? bh->n_creases : id == MF_EFFECT_PATCH_MAGNETIZATION ? bh->n_patches : -1;
  MF_CHECK(n >= 0, MF_ERR_INPUT, "parameter %s: the effect is not available in the sheet engine", name);
  MF_CHECK(p->effect.location >= 1 && p->effect.location <= n, MF_ERR_INPUT, "parameter %s: the sheet has %d %s", name, n,
           id == MF_EFFECT_CREASE_STIFFNESS ? "creases" : "patches");
  return 0;
}

int mf_bh_get_param(const mf_bh *bh, const char *name, double *value) {
  mf_param_ref p;
  MF_CALL(resolve(bh, name, &p));
  return bh_get(bh, &p, value);
}

int mf_bh_set_param(mf_bh *bh, const char *name, double value) {
  mf_param_ref p;
  MF_CALL(resolve(bh, name, &p));
  MF_CHECK(isfinite(value), MF_ERR_INPUT, "parameter %s = %g is not finite", name, value);
  return bh_set(bh, &p, value);
}

/* ---------------------------------------------------------------- the engine's ops */

static int bh_accepts(const mf_pattern *p, const mf_model_options *o, char *why, size_t n) {
  (void)o;
  if (mf_pattern_sheet(p)) return 1;
  snprintf(why, n, "%s: the sheet engine takes a pattern with a <sheet>", mf_pattern_source(p));
  return 0;
}

static int bh_ops_create(const mf_model *m, void **impl) {
  mf_bh *bh = NULL;
  MF_CALL(mf_bh_create(m->pattern, &m->opt, &bh));
  *impl = bh;
  return 0;
}

static void bh_ops_destroy(void **impl) { mf_bh_destroy((mf_bh **)impl); }
static int bh_ops_solve(void *impl, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  return mf_bh_solve(impl, B, n, progress, ctx, out);
}
static int bh_ops_n_creases(const void *impl) { return mf_bh_n_creases(impl); }
static int bh_ops_n_state(const void *impl) { return mf_bh_n_state(impl); }
static int bh_ops_has_force(const void *impl) { (void)impl; return 0; }
static int bh_ops_get(const void *impl, const mf_param_ref *p, double *v) { return bh_get(impl, p, v); }
static int bh_ops_set(void *impl, const mf_param_ref *p, double v) { return bh_set(impl, p, v); }
static void bh_ops_set_spectra(void *impl, int on) { ((mf_bh *)impl)->opt.min_eig = on; }
static int bh_ops_crease_stiffness(const void *impl, int k, double *s) {
  *s = mf_bh_crease_stiffness(impl, k);
  return 0;
}
static int bh_ops_crease_rest(const void *impl, int k, double *rest) {
  const mf_bh *bh = impl;
  *rest = bh->crease_hinge[k - 1] < 0 ? NAN : bh->hinges[bh->crease_hinge[k - 1]].rho0;
  return 0;
}
static int bh_ops_coords(const void *impl, const mf_result *r, int row, double *xyz) {
  int n = mf_bh_n_state(impl);
  MF_CHECK(r->n_state == n, MF_ERR_USAGE, "mf_model_sheet_coords: the result has %d unknowns per row, the sheet %d",
           r->n_state, n);
  memcpy(xyz, r->state + (size_t)row * (size_t)n, (size_t)n * sizeof *xyz);
  return 0;
}
static int bh_ops_contact(const void *impl, const mf_result *r, int row, int *n_pairs, double *force) {
  int n = mf_bh_n_state(impl);
  MF_CHECK(r->n_state == n, MF_ERR_USAGE, "mf_model_sheet_contact: the result has %d unknowns per row, the sheet %d",
           r->n_state, n);
  return mf_bh_contact(impl, r->state + (size_t)row * (size_t)n, n_pairs, force);
}
static int bh_ops_n_vertices(const void *impl) { return mf_bh_n_vertices(impl); }
static const struct mf_sheet *bh_ops_sheet(const void *impl) { return mf_bh_sheet(impl); }

const mf_engine_ops mf_sheet_ops = {
    .name = "sheet",
    .label = "sheet",
    .title = "sheet",
    .effects = MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) | MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION),
    .always_on = MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) | MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION),
    .accepts = bh_accepts,
    .create = bh_ops_create,
    .destroy = bh_ops_destroy,
    .solve = bh_ops_solve,
    .n_creases = bh_ops_n_creases,
    .n_state = bh_ops_n_state,
    .has_force = bh_ops_has_force,
    .get_param = bh_ops_get,
    .set_param = bh_ops_set,
    .set_spectra = bh_ops_set_spectra,
    .crease_stiffness = bh_ops_crease_stiffness,
    .crease_rest = bh_ops_crease_rest,
    .sheet_coords = bh_ops_coords,
    .sheet_contact = bh_ops_contact,
    .n_vertices = bh_ops_n_vertices,
    .sheet = bh_ops_sheet,
};

mf_bh *mf_model_bh(const mf_model *m) { return mf_model_impl(m, &mf_sheet_ops); }
