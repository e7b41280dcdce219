/* The Maxwell-stress method in 3D (`--engine fe --dim 3 --method mss`, docs/mss.md): the strip's
 * tetrahedra inside an air box (pattern/mf_mesh3d.h, mf_mesh3d_options.air), the magnetostatics of
 * the whole mesh (mf_fe3d_mag.h) on the configuration the structure's displacement and the air's
 * mesh motion make, the Maxwell forces of every element carried to the structure by the adjoint of
 * the mesh motion (the volume form), and the mechanics under those forces with the Zeeman body
 * couple off. Staggered as the 2D method (engine/fe/fe_mss.c): the mechanics' equilibrium under
 * fixed forces, the field and the forces of that state, again, the next forces from the
 * least-squares quasi-Newton of the fixed point (engine/iqn.c; its secants of the last equilibria
 * kept, restarted when the change stalls; Aitken's factor on request), until the forces' change
 * would move the structure by less than a tolerance of its largest displacement (K^-1 df: the
 * nodal force vector itself carries a part that depends on the air motion's base, the air
 * elements' share of the magnet's surface traction handed back by the adjoint, O(1) in the vector
 * and small in the response; docs/mss.md). Magnetization per current volume F M / J
 * (the energy method's moment F M dV0 over J dV0; R M / J with follow).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"
#include "mf_fe3d_mag.h"
#include "../mf_linalg.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define MSS3_TOL_DEFAULT 1e-4
#define MSS3_MAXIT_DEFAULT 60
#define MSS3_OMEGA_MIN 0.05
#define MSS3_OMEGA_MAX 1.5
#define MSS3_INNER 1e-2       /* the mechanics' tolerance in a staggered step: this times the forces' change */
#define MSS3_INNER_MAX 1e-5   /* and at most this (the first step: the change unknown) */
#define MSS3_IQN_COLS 40      /* the quasi-Newton's secant columns */
#define MSS3_IQN_REUSE 4      /* of the last equilibria */
#define MSS3_U_FLOOR 1e-6    /* the displacement scale's floor: this times the thinnest layer */
#define MSS3_STALL 0.5        /* the secants restart when the change has not halved */
#define MSS3_STALL_ITERS 4    /* in this many iterations */

struct fe3d_mss {
  mf_fe3d_mag *ms;
  int n_full, ne_full;
  int *node_full;              /* [fe->n_nodes] the full mesh's node of each structure node */
  int *elem_full;              /* [fe->n_elem] the full mesh's element of each structure element */
  char *fixed;                 /* [n_full] 1 at the structure's nodes (the mesh motion's data) */
  double *m;                   /* [3 ne_full nq] A/m per current volume */
  double *Xf, *uf, *xf, *fw;   /* [3 n_full] the full mesh's reference positions, displacement, positions, nodal forces */
  double *f, *fn, *r, *rp;     /* [n_state] the held forces, the new ones, their change, the last change */
  double self, tol, relax;
  int maxit;
  mf_iqn *iqn;                 /* the quasi-Newton of the forces (NULL: Aitken's relaxation) */
  int last_ok;                 /* the last equilibrium converged */
  mf_fe3d_mss_stats st;
};

/* ---------------------------------------------------------------- the structure's mesh */

/* the index map of the names kept (drop: the one left out, -1 none) */
static int name_map(int n, int drop, int *map) {
  int k = 0;
  for (int i = 0; i < n; ++i) map[i] = i == drop ? -1 : k++;
  return k;
}

int fe3d_mss_split(const mf_mesh3d *full, mf_mesh3d **sub, int **node_full, int **elem_full) {
  int err = 0, ns = 0, nes = 0, nf = 0, nr, ng;
  int *sn = NULL, *nfull = NULL, *efull = NULL, *en = NULL, *er = NULL, *fnode = NULL, *fgrp = NULL, *rmap = NULL, *gmap = NULL;
  double *xyz = NULL;
  const char **rname = NULL, **gname = NULL;
  mf_mesh3d_data v, d;
  mf_mesh3d_view(full, &v);
  int ra = mf_mesh3d_find_region(full, "air"), gb = mf_mesh3d_find_group(full, "box"), npe = v.nodes_per_element;
  MF_CHECK(ra >= 0 && v.type == MF_ELEM3_TET10, MF_ERR_INPUT, "--method mss in 3D: the mesh has no air region of TET10 elements");
  MF_MALLOC_GOTO(sn, v.n_nodes, int);
  for (int i = 0; i < v.n_nodes; ++i) sn[i] = -1;
  MF_MALLOC_GOTO(efull, v.n_elements, int);
  for (int e = 0; e < v.n_elements; ++e) {                                  /* the structure's elements and nodes */
    if (v.elem_region[e] == ra) continue;
    efull[nes++] = e;
    for (int a = 0; a < npe; ++a)
      if (sn[v.elem_node[npe * e + a]] < 0) sn[v.elem_node[npe * e + a]] = ns++;
  }
  MF_CHECK_GOTO(nes > 0, MF_ERR_INPUT, "--method mss in 3D: the mesh has no structure");
  MF_MALLOC_GOTO(nfull, ns, int);
  MF_MALLOC_GOTO(xyz, 3 * (size_t)ns, double);
  for (int i = 0; i < v.n_nodes; ++i)
    if (sn[i] >= 0) { nfull[sn[i]] = i; memcpy(xyz + 3 * sn[i], v.xyz + 3 * i, 3 * sizeof *xyz); }
  MF_MALLOC_GOTO(rmap, v.n_regions, int);
  MF_MALLOC_GOTO(gmap, v.n_groups + 1, int);
  nr = name_map(v.n_regions, ra, rmap);
  ng = name_map(v.n_groups, gb, gmap);
  MF_MALLOC_GOTO(rname, nr + 1, const char *);
  MF_MALLOC_GOTO(gname, ng + 1, const char *);
  for (int i = 0; i < v.n_regions; ++i) if (rmap[i] >= 0) rname[rmap[i]] = v.region_name[i];
  for (int i = 0; i < v.n_groups; ++i) if (gmap[i] >= 0) gname[gmap[i]] = v.group_name[i];
  MF_MALLOC_GOTO(en, (size_t)npe * (size_t)nes, int);
  MF_MALLOC_GOTO(er, nes, int);
  for (int k = 0; k < nes; ++k) {
    for (int a = 0; a < npe; ++a) en[npe * k + a] = sn[v.elem_node[npe * efull[k] + a]];
    er[k] = rmap[v.elem_region[efull[k]]];
  }
  MF_MALLOC_GOTO(fnode, (size_t)v.nodes_per_face * (size_t)v.n_faces + 1, int);
  MF_MALLOC_GOTO(fgrp, v.n_faces + 1, int);
  for (int f = 0; f < v.n_faces; ++f) {                                     /* the structure's faces */
    int in = gmap[v.face_group[f]] >= 0;
    for (int a = 0; a < v.nodes_per_face && in; ++a) in = sn[v.face_node[v.nodes_per_face * f + a]] >= 0;
    if (!in) continue;
    for (int a = 0; a < v.nodes_per_face; ++a) fnode[v.nodes_per_face * nf + a] = sn[v.face_node[v.nodes_per_face * f + a]];
    fgrp[nf++] = gmap[v.face_group[f]];
  }
  memset(&d, 0, sizeof d);
  d.n_nodes = ns; d.xyz = xyz; d.type = v.type; d.nodes_per_element = npe; d.n_elements = nes; d.elem_node = en;
  d.elem_region = er; d.n_regions = nr; d.region_name = rname; d.nodes_per_face = v.nodes_per_face; d.n_faces = nf;
  d.face_node = fnode; d.face_group = fgrp; d.n_groups = ng; d.group_name = gname;
  MF_CALL_GOTO(mf_mesh3d_create(&d, sub));
  *node_full = nfull;
  *elem_full = efull;
  nfull = efull = NULL;
done:
  mf_free(sn); mf_free(nfull); mf_free(efull); mf_free(en); mf_free(er); mf_free(fnode); mf_free(fgrp);
  mf_free(rmap); mf_free(gmap); mf_free(xyz); mf_free((void *)rname); mf_free((void *)gname);
  return err;
}

/* ---------------------------------------------------------------- creation */

int fe3d_mss_create(mf_fe3d *fe, const mf_pattern *p, const mf_mesh3d *full, int *node_full, int *elem_full,
                    const mf_model_options *o) {
  int err = 0;
  fe3d_mss *s = NULL;
  mf_mesh3d_data v;
  mf_mesh3d_view(full, &v);
  MF_MALLOC_GOTO(s, 1, fe3d_mss);
  s->node_full = node_full;
  s->elem_full = elem_full;
  node_full = elem_full = NULL;
  s->n_full = v.n_nodes;
  s->ne_full = v.n_elements;
  MF_CALL_GOTO(mf_fe3d_mag_create(full, MF_FE3D_MAG_BC_DIPOLE, &s->ms));
  size_t n3 = 3 * (size_t)s->n_full, ns = (size_t)fe->n_state;
  MF_MALLOC_GOTO(s->fixed, s->n_full, char);
  for (int i = 0; i < fe->n_nodes; ++i) s->fixed[s->node_full[i]] = 1;
  MF_MALLOC_GOTO(s->m, 3 * (size_t)s->ne_full * FE3D_NQ, double);
  MF_MALLOC_GOTO(s->Xf, n3, double);
  memcpy(s->Xf, v.xyz, n3 * sizeof *s->Xf);
  MF_MALLOC_GOTO(s->uf, n3, double);
  MF_MALLOC_GOTO(s->xf, n3, double);
  MF_MALLOC_GOTO(s->fw, n3, double);
  MF_MALLOC_GOTO(s->f, ns, double);
  MF_MALLOC_GOTO(s->fn, ns, double);
  MF_MALLOC_GOTO(s->r, ns, double);
  MF_MALLOC_GOTO(s->rp, ns, double);
  s->self = 1.0;
  for (int i = 0; i < mf_pattern_n_effects(p); ++i) {
    const mf_effect *ef = mf_pattern_effect(p, i);
    const mf_effect_info *info = mf_effect_find(ef->name);
    if (info && info->id == MF_EFFECT_SELF_FIELD) s->self = ef->n_params > 0 ? ef->params[0] : 1.0;
  }
  s->tol = o && o->fe_mss_tol > 0 ? o->fe_mss_tol : MSS3_TOL_DEFAULT;
  s->relax = o && o->fe_mss_relax > 0 ? o->fe_mss_relax : 1.0;
  s->maxit = o && o->fe_mss_max_iter > 0 ? o->fe_mss_max_iter : MSS3_MAXIT_DEFAULT;
  if (!(o && o->fe_mss_accel == MF_MSS_ACCEL_AITKEN)) MF_CALL_GOTO(mf_iqn_create(fe->n_state, MSS3_IQN_COLS, MSS3_IQN_REUSE, &s->iqn));
  s->st.field_nodes = s->n_full;
  s->st.self = s->self;
  fe->mss = s;
  s = NULL;
done:
  mf_free(node_full);
  mf_free(elem_full);
  if (s) { fe->mss = s; fe3d_mss_destroy(fe); }
  return err;
}

void fe3d_mss_destroy(mf_fe3d *fe) {
  fe3d_mss *s = fe->mss;
  if (!s) return;
  mf_fe3d_mag_destroy(&s->ms);
  mf_iqn_destroy(&s->iqn);
  mf_free(s->node_full); mf_free(s->elem_full); mf_free(s->fixed); mf_free(s->m);
  mf_free(s->Xf); mf_free(s->uf); mf_free(s->xf); mf_free(s->fw); mf_free(s->f); mf_free(s->fn); mf_free(s->r); mf_free(s->rp);
  mf_free(s);
  fe->mss = NULL;
  fe->f_ext = NULL;
}

/* ---------------------------------------------------------------- the field and the forces */

/* the magnetization per current volume at the quadrature points of the structure's elements */
static void magnetization(const mf_fe3d *fe, const double *u, double *m) {
  const fe3d_mss *s = fe->mss;
  double q[FE3D_NQ][4];
  fe3d_quadrature(q);
  memset(m, 0, 3 * (size_t)s->ne_full * FE3D_NQ * sizeof *m);
  for (int e = 0; e < fe->n_elem; ++e) {
    fe3d_material tmp;
    const fe3d_material *mat = fe3d_element_material(fe, e, &tmp);
    if (mat->M[0] == 0.0 && mat->M[1] == 0.0 && mat->M[2] == 0.0) continue;
    const int *n = fe->en + FE3D_NN * e;
    double X[FE3D_NN][3], *me = m + 3 * (size_t)s->elem_full[e] * FE3D_NQ;
    for (int a = 0; a < FE3D_NN; ++a)
      for (int c = 0; c < 3; ++c) X[a][c] = fe->X[3 * n[a] + c];
    for (int k = 0; k < FE3D_NQ; ++k) {
      double N[FE3D_NN], dNr[FE3D_NN][3], dNX[FE3D_NN][3], det, F[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, R[9];
      fe3d_p2_shape(q[k], N, dNr);
      if (fe3d_reference_gradients(FE3D_NN, (const double(*)[3])X, (const double(*)[3])dNr, dNX, &det)) continue;
      for (int a = 0; a < FE3D_NN; ++a)                                     /* F = I + u (x) grad N */
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) F[3 * i + j] += u[3 * n[a] + i] * dNX[a][j];
      double J = F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) + F[2] * (F[3] * F[7] - F[4] * F[6]);
      if (!(J > 0)) continue;
      const double *Q = F;
      if (fe->opt.follow && fe3d_polar(F, R, NULL, NULL, NULL) == 0) Q = R;
      for (int i = 0; i < 3; ++i)
        me[3 * k + i] = (Q[3 * i] * mat->M[0] + Q[3 * i + 1] * mat->M[1] + Q[3 * i + 2] * mat->M[2]) / J;
    }
  }
}

/* the field at state u and field B: the air's mesh motion, the magnetostatics. 0, MF_NOT_CONVERGED
 * (an air element inverted; why says where), or an error code */
static int field_at(mf_fe3d *fe, double B, const double *u, char *why, size_t nwhy) {
  fe3d_mss *s = fe->mss;
  double t0 = mf_clock_seconds();
  memset(s->uf, 0, 3 * (size_t)s->n_full * sizeof *s->uf);
  for (int i = 0; i < fe->n_nodes; ++i) memcpy(s->uf + 3 * s->node_full[i], u + 3 * i, 3 * sizeof *u);
  int rc = mf_fe3d_mag_extend(s->ms, s->fixed, s->uf);
  if (rc) {
    snprintf(why, nwhy, "mesh motion: %s", mf_error_last()->msg);
    return rc == MF_ERR_MEMORY ? rc : MF_NOT_CONVERGED;
  }
  for (int i = 0; i < 3 * s->n_full; ++i) s->xf[i] = s->Xf[i] + s->uf[i];
  magnetization(fe, u, s->m);
  double Ba[3] = {B * fe->field_dir[0], B * fe->field_dir[1], B * fe->field_dir[2]};
  rc = mf_fe3d_mag_solve(s->ms, s->xf, s->m, Ba);
  s->st.t_field += mf_clock_seconds() - t0;
  s->st.field_solves++;
  if (rc) {
    snprintf(why, nwhy, "%s (the structure moved too far for the air mesh; remeshing is not implemented: enlarge the box or stop the "
             "sweep earlier)", mf_error_last()->msg);
    return rc == MF_ERR_MEMORY ? rc : MF_NOT_CONVERGED;
  }
  return 0;
}

/* the Maxwell forces (N) on the structure's nodes at state u, field B, into out [n_state] */
static int forces(mf_fe3d *fe, double B, const double *u, double *out, char *why, size_t nwhy) {
  fe3d_mss *s = fe->mss;
  int rc = field_at(fe, B, u, why, nwhy);
  if (rc) return rc;
  double t0 = mf_clock_seconds();
  memset(s->fw, 0, 3 * (size_t)s->n_full * sizeof *s->fw);
  rc = mf_fe3d_mag_maxwell_forces(s->ms, NULL, s->self, s->fw);             /* every element, */
  if (rc == 0) rc = mf_fe3d_mag_extend_adjoint(s->ms, s->fw);                /* the air's share to the structure */
  s->st.t_field += mf_clock_seconds() - t0;
  if (rc) { snprintf(why, nwhy, "%s", mf_error_last()->msg); return rc == MF_ERR_MEMORY ? rc : MF_NOT_CONVERGED; }
  for (int i = 0; i < fe->n_nodes; ++i) memcpy(out + 3 * i, s->fw + 3 * s->node_full[i], 3 * sizeof *out);
  return 0;
}

int fe3d_mss_forces(mf_fe3d *fe, double B, const double *u, double *f) {
  char why[512] = "";
  int rc = forces(fe, B, u, f, why, sizeof why);
  MF_CHECK(rc <= 0, MF_ERR_SOLVER, "3D Maxwell forces at B = %g mT: %s", 1e3 * B, why);
  return rc;
}

/* the largest displacement component of the free DoFs */
static double max_abs(const double *u, const mf_fe3d *fe) {
  double m = 0.0;
  for (int k = 0; k < fe->n_free; ++k) m = fmax(m, fabs(u[fe->fdof[k]]));
  return m;
}

static double dot(const double *a, const double *b, int n) {
  double d = 0.0;
  for (int i = 0; i < n; ++i) d += a[i] * b[i];
  return d;
}

/* ---------------------------------------------------------------- the staggered equilibrium */

int fe3d_mss_equilibrate(mf_fe3d *fe, double B, double *u, int *iters, double *res, int *neg, char *why, size_t nwhy) {
  fe3d_mss *s = fe->mss;
  int n = fe->n_state, rc, have_r = 0, k_best = 0;
  double best = INFINITY;
  *iters = 0;
  s->st.equilibria++;
  mf_iqn_begin(s->iqn, s->last_ok);
  s->last_ok = 0;
  rc = forces(fe, B, u, s->f, why, nwhy);
  if (rc) return rc;
  double omega = s->relax, floor = 1e-12 * fe->G_ref * fe->h_ref * fe->h_ref, change = INFINITY, move = INFINITY, tol = fe->opt.tol;
  for (int k = 1; k <= s->maxit; ++k) {
    int it = 0;
    fe->f_ext = s->f;
    double t0 = mf_clock_seconds();
    /* the load is known to its relative change only: the mechanics solved to a hundredth of it
     * (inexact staggering), to the model's tolerance once the forces have settled */
    fe->opt.tol = fmax(tol, fmin(MSS3_INNER_MAX, MSS3_INNER * change));
    rc = fe3d_newton(fe, B, u, &it, res, neg, why, nwhy);
    fe->opt.tol = tol;
    s->st.t_mech += mf_clock_seconds() - t0;
    *iters += it;
    s->st.staggered_iters++;
    if (rc) return rc;
    rc = forces(fe, B, u, s->fn, why, nwhy);
    if (rc) return rc;
    for (int i = 0; i < n; ++i) s->r[i] = s->fn[i] - s->f[i];
    double nr = sqrt(dot(s->r, s->r, n)), nf = sqrt(dot(s->fn, s->fn, n));
    change = nr / (nf + floor);
    rc = fe3d_load_response(fe, s->r, &move);                 /* how far the change would move the structure */
    if (rc) return rc;
    move /= max_abs(u, fe) + MSS3_U_FLOOR * fe->h_ref;
    if (move <= s->tol) {
      /* converged: u (solved to the model's tolerance under them, if it was not yet) is the
       * equilibrium under forces within tol of its own; keep them (the row's reactions hold them)
       * and make this air mesh the base of the next motion */
      memcpy(s->f, s->fn, (size_t)n * sizeof *s->f);
      if (*res > tol) {
        fe->f_ext = s->f;
        t0 = mf_clock_seconds();
        rc = fe3d_newton(fe, B, u, &it, res, neg, why, nwhy);
        s->st.t_mech += mf_clock_seconds() - t0;
        *iters += it;
        if (rc) return rc;
      }
      mf_fe3d_mag_motion_rebase(s->ms, s->uf);
      if (k > s->st.max_staggered) s->st.max_staggered = k;
      s->last_ok = 1;
      return 0;
    }
    if (s->iqn) {
      if (move < MSS3_STALL * best) { best = move; k_best = k; }
      else if (k - k_best >= MSS3_STALL_ITERS) { mf_iqn_restart(s->iqn); best = move; k_best = k; s->st.restarts++; }
      rc = mf_iqn_step(s->iqn, s->f, s->fn, s->relax);
      if (rc) return rc;
      continue;
    }
    if (have_r) omega = mf_aitken(s->r, s->rp, n, omega, MSS3_OMEGA_MIN, MSS3_OMEGA_MAX);
    for (int i = 0; i < n; ++i) s->f[i] += omega * s->r[i];
    memcpy(s->rp, s->r, (size_t)n * sizeof *s->r);
    have_r = 1;
  }
  snprintf(why, nwhy, "the staggered field-mechanics iteration did not converge in %d iterations (the forces' change would "
           "move the structure by %.2e of its largest displacement > %.1e; force change %.2e)", s->maxit, move, s->tol, change);
  return MF_NOT_CONVERGED;
}

void fe3d_mss_begin(mf_fe3d *fe) {
  fe3d_mss *s = fe->mss;
  memset(s->uf, 0, 3 * (size_t)s->n_full * sizeof *s->uf);                 /* a sweep starts from the undeformed air */
  mf_fe3d_mag_motion_rebase(s->ms, s->uf);
  memset(s->f, 0, (size_t)fe->n_state * sizeof *s->f);
  fe->f_ext = NULL;
  mf_iqn_reset(s->iqn);
  s->last_ok = 1;
}

void fe3d_mss_get_stats(const mf_fe3d *fe, mf_fe3d_mss_stats *out) {
  memset(out, 0, sizeof *out);
  if (fe->mss) { *out = fe->mss->st; out->self = fe->mss->self; out->aitken = fe->mss->iqn == NULL; }
}

double *fe3d_mss_self(mf_fe3d *fe) { return fe->mss ? &fe->mss->self : NULL; }
