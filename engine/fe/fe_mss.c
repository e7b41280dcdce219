/* The Maxwell surface stress (MSS) coupling of the FE engine (docs/mss.md):
 * per field step a staggered iteration
 *   field on the current configuration -> Maxwell-stress nodal forces -> mechanics with the
 *   forces frozen -> air mesh moved by harmonic extension of the structure's displacement,
 * with Aitken relaxation, until the forces change by less than a tolerance.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fe_internal.h"
#include "../mf_linalg.h"
#include "mf_mss.h"

#define MSS_TOL_DEFAULT 1e-4
#define MSS_MAXIT_DEFAULT 60
#define MSS_OMEGA_MIN 0.05
#define MSS_OMEGA_MAX 1.5

struct fe_mss {
  mf_ms *ms;
  int n_full;          /* elements of the mesh (with air) */
  int *fe_of;          /* [n_full] FE element or -1 (air) */
  int *cls;            /* [n_full] 1 + material of a magnetic element, else 0 (interface tractions) */
  char *snode;         /* [n_nodes] node of the structure */
  double *m;           /* [2 n_full nq] magnetization per current area, A/m */
  double *u, *y;       /* [2 n] displacement of every node (air: extension), position */
  double *fw;          /* [2 n] Maxwell forces per unit depth */
  double *f, *fn, *r, *rp; /* [2 n] forces used, new forces, their difference, previous difference */
  double self;         /* self-field factor s */
  double tol, relax;
  int maxit;
  /* bookkeeping */
  long total_iters, mark;
  int max_iters, calls;
  int *row_iters, n_rows, cap_rows;
  double *row_u;       /* [cap_u][2 n] the air displacement of each recorded row (pictures) */
  int cap_u;
  double t_field, t_mech;
  double state_B;      /* field of the state last put into ms (for views) */
};

int fe_mss_create(mf_fe *fe) {
  int err = 0;
  struct fe_mss *s = NULL;
  MF_MALLOC_GOTO(s, 1, struct fe_mss);
  mf_mesh_data v;
  mf_mesh_view(fe->mesh, &v);
  int n = fe->n_nodes, nq = mf_ms_n_qp();
  s->n_full = v.n_elements;
  MF_CHECK_GOTO(v.n_elements > fe->n_elem, MF_ERR_INPUT,
                "--method mss: the FE mesh has no air (mesh the pattern with an air box, not --no-air)");
  MF_CALL_GOTO(mf_ms_create(fe->mesh, &s->ms));
  MF_MALLOC_GOTO(s->fe_of, s->n_full, int);
  MF_MALLOC_GOTO(s->cls, s->n_full, int);
  MF_MALLOC_GOTO(s->snode, n, char);
  MF_MALLOC_GOTO(s->m, (size_t)s->n_full * (size_t)nq * 2, double);
  MF_MALLOC_GOTO(s->u, 2 * n, double);
  MF_MALLOC_GOTO(s->y, 2 * n, double);
  MF_MALLOC_GOTO(s->fw, 2 * n, double);
  MF_MALLOC_GOTO(s->f, 2 * n, double);
  MF_MALLOC_GOTO(s->fn, 2 * n, double);
  MF_MALLOC_GOTO(s->r, 2 * n, double);
  MF_MALLOC_GOTO(s->rp, 2 * n, double);
  for (int e = 0; e < s->n_full; ++e) s->fe_of[e] = -1;
  for (int e = 0; e < fe->n_elem; ++e) {
    s->fe_of[fe->elem_full[e]] = e;
    const fe_material *mt = &fe->mat0[fe->emat[e]];
    s->cls[fe->elem_full[e]] = (mt->M[0] != 0.0 || mt->M[1] != 0.0) ? 1 + fe->emat[e] : 0;
    for (int a = 0; a < 6; ++a) s->snode[fe->en[6 * e + a]] = 1;
  }
  /* the structure must not touch the box: its nodes move, the box does not */
  double box[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (int i = 0; i < n; ++i) {
    box[0] = fmin(box[0], fe->X[2 * i]); box[1] = fmin(box[1], fe->X[2 * i + 1]);
    box[2] = fmax(box[2], fe->X[2 * i]); box[3] = fmax(box[3], fe->X[2 * i + 1]);
  }
  double tol = 1e-9 * fmax(box[2] - box[0], box[3] - box[1]);
  for (int i = 0; i < n; ++i) {
    if (!s->snode[i]) continue;
    double px = fe->X[2 * i], py = fe->X[2 * i + 1];
    MF_CHECK_GOTO(px - box[0] > tol && box[2] - px > tol && py - box[1] > tol && box[3] - py > tol, MF_ERR_INPUT,
                  "--method mss: the structure touches the air box at (%g, %g) mm; enlarge the box (--air-box)", px * 1e3,
                  py * 1e3);
  }
  s->self = 1.0;
  for (int i = 0; i < mf_pattern_n_effects(fe->pattern); ++i) {
    const mf_effect *ef = mf_pattern_effect(fe->pattern, i);
    const mf_effect_info *info = mf_effect_find(ef->name);
    if (info && info->id == MF_EFFECT_SELF_FIELD) s->self = ef->n_params > 0 ? ef->params[0] : 1.0;
  }
  s->tol = fe->opt.fe_mss_tol > 0 ? fe->opt.fe_mss_tol : MSS_TOL_DEFAULT;
  s->relax = fe->opt.fe_mss_relax > 0 ? fe->opt.fe_mss_relax : 1.0;
  s->maxit = fe->opt.fe_mss_max_iter > 0 ? fe->opt.fe_mss_max_iter : MSS_MAXIT_DEFAULT;
  fe->mss = s;
  s = NULL;
done:
  if (s) {
    fe->mss = s;
    fe_mss_destroy(fe);
  }
  return err;
}

void fe_mss_destroy(mf_fe *fe) {
  struct fe_mss *s = fe->mss;
  if (!s) return;
  mf_ms_destroy(&s->ms);
  mf_free(s->fe_of); mf_free(s->cls); mf_free(s->snode); mf_free(s->m); mf_free(s->u); mf_free(s->y);
  mf_free(s->fw); mf_free(s->f); mf_free(s->fn); mf_free(s->r); mf_free(s->rp); mf_free(s->row_iters); mf_free(s->row_u);
  mf_free(s);
  fe->mss = NULL;
  fe->f_ext = NULL;
}

/* magnetization per current area at the quadrature points of the structure: the moment of
 * the energy method, F M~ dA0 (or R M~ dA0 with follow = rotation), over the current area J dA0 */
static void magnetization(const mf_fe *fe, const double *x, double *m) {
  const struct fe_mss *s = fe->mss;
  int nq = mf_ms_n_qp();
  memset(m, 0, (size_t)s->n_full * (size_t)nq * 2 * sizeof *m);
  for (int e = 0; e < fe->n_elem; ++e) {
    const fe_material *mat = &fe->mat[fe->emat[e]];
    double M[2] = {fe->Mscale * mat->M[0], fe->Mscale * mat->M[1]};
    if (M[0] == 0.0 && M[1] == 0.0) continue;
    const int *n = fe->en + 6 * e;
    double *me = m + (size_t)fe->elem_full[e] * (size_t)nq * 2;
    for (int q = 0; q < nq; ++q) {
      const double *dN = fe->dN + ((size_t)e * FE_NQ + (size_t)q) * 12;
      double F[4] = {1, 0, 0, 1};
      for (int a = 0; a < 6; ++a) {
        F[0] += x[2 * n[a]] * dN[2 * a];     F[1] += x[2 * n[a]] * dN[2 * a + 1];   /* F = I + u (x) grad N */
        F[2] += x[2 * n[a] + 1] * dN[2 * a]; F[3] += x[2 * n[a] + 1] * dN[2 * a + 1];
      }
      double J = F[0] * F[3] - F[1] * F[2], Q[4];
      if (!(J > 0)) continue;
      if (fe->follow) {                                                     /* polar rotation of F */
        double th = atan2(F[2] - F[1], F[0] + F[3]);
        Q[0] = cos(th); Q[1] = -sin(th); Q[2] = sin(th); Q[3] = cos(th);
      } else memcpy(Q, F, sizeof Q);
      me[2 * q] = (Q[0] * M[0] + Q[1] * M[1]) / J;
      me[2 * q + 1] = (Q[2] * M[0] + Q[3] * M[1]) / J;
    }
  }
}

/* the field at state x and field B: mesh motion, magnetostatics; positions in s->y.
 * 0, MF_NOT_CONVERGED (an air element inverted; the reason in why), MF_ERR_MEMORY. */
static int field_at(mf_fe *fe, double B, const double *x, char *why, size_t nwhy) {
  struct fe_mss *s = fe->mss;
  int n = fe->n_nodes;
  double t0 = mf_clock_seconds();
  for (int i = 0; i < n; ++i) {
    s->u[2 * i] = s->snode[i] ? x[2 * i] : 0.0;
    s->u[2 * i + 1] = s->snode[i] ? x[2 * i + 1] : 0.0;
  }
  int rc = mf_ms_extend(s->ms, s->snode, s->u);
  if (rc) {
    snprintf(why, nwhy, "mesh motion: %s", mf_error_last()->msg);
    return rc == MF_ERR_MEMORY ? rc : MF_NOT_CONVERGED;
  }
  for (int i = 0; i < 2 * n; ++i) s->y[i] = fe->X[i] + s->u[i];
  magnetization(fe, x, s->m);
  double Ba[2] = {B * fe->field_dir[0], B * fe->field_dir[1]};
  rc = mf_ms_solve(s->ms, s->y, s->m, Ba);
  s->t_field += mf_clock_seconds() - t0;
  s->state_B = B;
  if (rc) {
    snprintf(why, nwhy, "%s (an air element inverted: the structure moved too far for the air mesh; remeshing is not implemented, enlarge the box or stop the sweep earlier)",
             mf_error_last()->msg);
    return rc == MF_ERR_MEMORY ? rc : MF_NOT_CONVERGED;
  }
  return 0;
}

/* Maxwell nodal forces (N) on the structure nodes at state x, field B, into out [2 n].
 * 0, MF_NOT_CONVERGED (the reason in why), MF_ERR_MEMORY. */
static int forces(mf_fe *fe, double B, const double *x, double *out, char *why, size_t nwhy) {
  struct fe_mss *s = fe->mss;
  int n = fe->n_nodes;
  int rc = field_at(fe, B, x, why, nwhy);
  if (rc) return rc;
  double t0 = mf_clock_seconds();
  memset(s->fw, 0, (size_t)(2 * n) * sizeof *s->fw);
  /* f_a = - int sigma grad N_a over every element; the air nodes' share carried to the
   * structure by the adjoint of the mesh motion: the air's stress weighed over the whole air, not
   * the one layer of elements at the interface, whose flux of the magnet's large self-stress
   * (mu0 M^2 / 2) is unbalanced by a mesh-dependent amount (docs/mss.md, the thin magnet) */
  rc = mf_ms_maxwell_forces(s->ms, NULL, s->self, s->fw);
  if (rc == 0) rc = mf_ms_extend_adjoint(s->ms, s->fw);
  s->t_field += mf_clock_seconds() - t0;
  if (rc) { snprintf(why, nwhy, "%s", mf_error_last()->msg); return MF_NOT_CONVERGED; }
  for (int i = 0; i < 2 * n; ++i) out[i] = s->snode[i / 2] ? fe->width * s->fw[i] : 0.0;
  return 0;
}

static double dot(const double *a, const double *b, int n) {
  double d = 0.0;
  for (int i = 0; i < n; ++i) d += a[i] * b[i];
  return d;
}

int fe_mss_newton(mf_fe *fe, double B, double *x, int *iters, double *res, int *neg_out, char *why, size_t nwhy) {
  struct fe_mss *s = fe->mss;
  int n2 = 2 * fe->n_nodes, rc;
  *iters = 0;
  s->calls++;
  rc = forces(fe, B, x, s->f, why, nwhy);
  if (rc) return rc;
  double omega = s->relax, floor = 1e-12 * fe->G_ref * fe->width * fe->h_ref, change = INFINITY;
  int have_r = 0;
  for (int k = 1; k <= s->maxit; ++k) {
    int it = 0;
    fe->f_ext = s->f;
    double t0 = mf_clock_seconds();
    rc = fe_newton_mech(fe, B, x, &it, res, neg_out, why, nwhy);
    s->t_mech += mf_clock_seconds() - t0;
    *iters += it;
    s->total_iters++;
    if (rc) return rc;
    rc = forces(fe, B, x, s->fn, why, nwhy);
    if (rc) return rc;
    for (int i = 0; i < n2; ++i) s->r[i] = s->fn[i] - s->f[i];
    double nr = sqrt(dot(s->r, s->r, n2)), nf = sqrt(dot(s->fn, s->fn, n2));
    change = nr / (nf + floor);
    if (nr <= s->tol * (nf + floor)) {
      /* converged: x is the equilibrium under forces within tol of those of x; keep them,
       * and move the base of the mesh motion to this (valid) air mesh */
      memcpy(s->f, s->fn, (size_t)n2 * sizeof *s->f);
      mf_ms_motion_rebase(s->ms, s->u);
      /* f_ext stays set: the row's residual (reactions at the supports) holds these forces */
      if (k > s->max_iters) s->max_iters = k;
      return 0;
    }
    if (have_r) omega = mf_aitken(s->r, s->rp, n2, omega, MSS_OMEGA_MIN, MSS_OMEGA_MAX);
    for (int i = 0; i < n2; ++i) s->f[i] += omega * s->r[i];
    memcpy(s->rp, s->r, (size_t)n2 * sizeof *s->r);
    have_r = 1;
  }
  snprintf(why, nwhy, "the staggered field-mechanics iteration did not converge in %d iterations (force change %.2e > %.1e)",
           s->maxit, change, s->tol);
  return MF_NOT_CONVERGED;
}

void fe_mss_begin(mf_fe *fe) {
  struct fe_mss *s = fe->mss;
  int n2 = 2 * fe->n_nodes;
  memset(s->u, 0, (size_t)n2 * sizeof *s->u);           /* the air mesh back to its reference: a sweep */
  mf_ms_motion_rebase(s->ms, s->u);                      /* starts from the undeformed structure */
  memset(s->f, 0, (size_t)n2 * sizeof *s->f);
  s->total_iters = s->mark = 0;
  s->max_iters = s->calls = s->n_rows = 0;
  if (s->cap_u < 0) s->cap_u = 0;
  s->t_field = s->t_mech = 0.0;
}

void fe_mss_row(mf_fe *fe, int row) {
  struct fe_mss *s = fe->mss;
  if (row >= s->cap_rows) {
    int cap = row + 16;
    int *a = mf_realloc(s->row_iters, (size_t)cap * sizeof *a);
    if (!a) return;                                                         /* bookkeeping only */
    s->row_iters = a;
    s->cap_rows = cap;
  }
  s->row_iters[row] = (int)(s->total_iters - s->mark);
  s->mark = s->total_iters;
  s->n_rows = row + 1;
  size_t n2 = 2 * (size_t)fe->n_nodes;                     /* the row's converged air mesh, so that */
  if (row >= s->cap_u) {                                    /* its picture is drawn on the same mesh */
    int cap = row + 16;
    double *a = mf_realloc(s->row_u, (size_t)cap * n2 * sizeof *a);
    if (!a) { s->cap_u = -1; return; }                      /* pictures fall back to the last base */
    s->row_u = a;
    s->cap_u = cap;
  }
  if (s->cap_u > row) memcpy(s->row_u + (size_t)row * n2, s->u, n2 * sizeof *s->u);
}

int fe_mss_param(mf_fe *fe, double *get, const double *set) {
  MF_CHECK(fe->mss != NULL, MF_ERR_INPUT, "parameter self-field needs the Maxwell-stress method (--engine fe --method mss)");
  if (get) *get = fe->mss->self;
  if (set) fe->mss->self = *set;
  return 0;
}

/* ---------------------------------------------------------------- public */

int mf_fe_mss_stats(const mf_fe *fe, mf_fe_mss_info *out) {
  MF_CHECK(fe && out, MF_ERR_USAGE, "mf_fe_mss_stats: NULL argument");
  MF_CHECK(fe->mss != NULL, MF_ERR_USAGE, "mf_fe_mss_stats: the model does not use the Maxwell-stress method");
  const struct fe_mss *s = fe->mss;
  mf_ms_stats ms;
  mf_ms_get_stats(s->ms, &ms);
  memset(out, 0, sizeof *out);
  out->staggered_iters = s->total_iters;
  out->max_staggered = s->max_iters;
  out->equilibria = s->calls;
  out->n_rows = s->n_rows;
  out->row_iters = s->row_iters;
  out->t_field = s->t_field;
  out->t_mech = s->t_mech;
  out->field_solves = ms.solves;
  out->field_nodes = ms.n_nodes;
  out->self = s->self;
  return 0;
}

int mf_fe_mss_state(mf_fe *fe, const mf_result *r, int row, mf_fe_mss_view *out) {
  MF_CHECK(fe && r && out, MF_ERR_USAGE, "mf_fe_mss_state: NULL argument");
  MF_CHECK(fe->mss != NULL, MF_ERR_USAGE, "mf_fe_mss_state: the model does not use the Maxwell-stress method");
  MF_CHECK(row >= 0 && row < r->n_rows && r->n_state == fe->n_state, MF_ERR_USAGE, "mf_fe_mss_state: row %d of %d", row,
           r->n_rows);
  struct fe_mss *s = fe->mss;
  char why[512] = "";
  const double *x = r->state + (size_t)row * (size_t)fe->n_state;
  if (r->n_rows == s->n_rows && row < s->cap_u)            /* the row's own air mesh (else: from the last one) */
    MF_CALL(mf_ms_motion_rebase(s->ms, s->row_u + (size_t)row * 2 * (size_t)fe->n_nodes));
  int rc = forces(fe, r->B[row], x, s->fn, why, sizeof why);
  MF_CHECK(rc == 0, rc == MF_ERR_MEMORY ? rc : MF_ERR_SOLVER, "MSS field at row %d (B = %g mT): %s", row + 1,
           r->B[row] * 1e3, why);
  MF_CALL(mf_ms_interface_forces(s->ms, s->cls, s->self, s->fw));  /* refresh the edge-traction cache (pictures) */
  mf_mesh_data v;
  mf_mesh_view(fe->mesh, &v);
  memset(out, 0, sizeof *out);
  out->ms = s->ms;
  out->n_nodes = fe->n_nodes;
  out->n_elem = s->n_full;
  out->xy = s->y;
  out->force = s->fn;
  out->m = s->m;
  out->structure = s->fe_of;
  out->elem_node = v.elem_node;
  out->elem_start = v.elem_start;
  out->B = r->B[row];
  out->field_dir[0] = fe->field_dir[0];
  out->field_dir[1] = fe->field_dir[1];
  out->width = fe->width;
  out->self = s->self;
  return 0;
}

/* ---------------------------------------------------------------- the public field view */

int fe_mss_field_view(void *impl, const mf_result *r, int row, mf_field_view *out) {
  mf_fe *fe = impl;
  mf_fe_mss_view v;
  MF_CALL(mf_fe_mss_state(fe, r, row, &v));
  memset(out, 0, sizeof *out);
  out->n_nodes = v.n_nodes;
  out->n_elem = v.n_elem;
  out->n_qp = mf_ms_n_qp();
  out->xy = v.xy;
  out->A = mf_ms_potential(v.ms);
  out->force = v.force;
  out->m = v.m;
  out->structure = v.structure;
  out->elem_node = v.elem_node;
  out->elem_start = v.elem_start;
  out->n_interface = mf_ms_interface_tractions(v.ms, &out->mid, &out->normal, &out->traction);
  out->mesh = fe->mesh;
  out->B = v.B;
  out->field_dir[0] = v.field_dir[0];
  out->field_dir[1] = v.field_dir[1];
  out->width = v.width;
  out->self = v.self;
  out->solver = v.ms;
  return 0;
}

int fe_mss_field_stats(const void *impl, mf_field_stats *out) { return mf_fe_mss_stats(impl, out); }

int mf_field_view_B(const mf_field_view *v, int e, double xi, double eta, double B[2], double x[2]) {
  MF_CHECK(v && v->solver && B, MF_ERR_USAGE, "mf_field_view_B: no view");
  MF_CHECK(e >= 0 && e < v->n_elem, MF_ERR_INPUT, "mf_field_view_B: element %d of %d", e, v->n_elem);
  return mf_ms_field((const mf_ms *)v->solver, e, xi, eta, B, x);
}
