/* The 3D FE model of a strip: materials per element from the pattern, the DoF map with the clamp,
 * the sparse pattern (one symbolic analysis per mesh), assembly, the tip observables.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define K_OVER_G_DEFAULT 1000.0
/* Above this K / G (nu > 0.484) the automatic choice is the mixed u-p form: the displacement form
 * locks there (fe3d.locking: 1.6 - 2.6 % stiff at nu = 0.4995, element size h), below it the
 * displacement form is as accurate (fe3d.locking at nu = 0.3: the forms within 0.13 %) and its
 * positive definite tangent takes the supernodal Cholesky (the saddle tangent needs LDL^T). */
#define FE3D_MIXED_K_OVER_G 30.0  /* the 2D engine's bulk modulus when the pattern gives none (nu = 0.5) */

void mf_fe3d_options_default(mf_fe3d_options *o) {
  memset(o, 0, sizeof *o);
  o->tol = 1e-9;
  o->max_iter = 40;
  o->max_cutbacks = 16;
  o->mixed = -1;
}

/* The 2D FE engine's conversion (engine/fe/fe_model.c, material_from): Mooney-Rivlin keeps C10,
 * C01, K (K = 1000 G when not given); anything else is neo-Hookean with G = E / (2 (1 + nu)),
 * C10 = G / 2, K = E / (3 (1 - 2 nu)) (1000 G at nu = 0.5). mdir [nd]: the remanence's direction
 * (nd = 2: in the x-y plane), NULL when not magnetic here. */
int fe3d_material_from(const mf_pattern *p, int imat, const double *mdir, int nd, fe3d_material *out) {
  const mf_material *m = mf_pattern_material(p, imat);
  MF_CHECK(m != NULL, MF_ERR_INPUT, "%s: material %d missing", mf_pattern_source(p), imat);
  memset(out, 0, sizeof *out);
  if (m->model == MF_MAT_MOONEY_RIVLIN) {
    out->model = FE3D_MAT_MR;
    out->C10 = m->C10;
    out->C01 = m->C01;
    out->G = 2.0 * (m->C10 + m->C01);
    out->K = m->K > 0 ? m->K : K_OVER_G_DEFAULT * out->G;
  } else {
    out->model = FE3D_MAT_NH;
    out->G = m->E / (2.0 * (1.0 + m->nu));
    out->K = m->nu < 0.5 - 1e-12 ? m->E / (3.0 * (1.0 - 2.0 * m->nu)) : K_OVER_G_DEFAULT * out->G;
    out->C10 = 0.5 * out->G;
  }
  MF_CHECK(out->G > 0 && out->K > 0, MF_ERR_INPUT,
           "%s:%d: material \"%s\": shear modulus %g Pa and bulk modulus %g Pa must be positive", mf_pattern_source(p),
           m->line, m->id, out->G, out->K);
  out->rho = m->density;
  if (mdir && m->remanence > 0)
    for (int c = 0; c < nd; ++c) out->M[c] = m->remanence * mdir[c];
  return 0;
}

/* materials: 0 the strip's (magnetic when it has no patches), 1 + i patch i */
static int read_pattern(mf_fe3d *fe, const mf_pattern *p) {
  int err = 0;
  const mf_strip *st = mf_pattern_strip(p);
  MF_CHECK_GOTO(st != NULL, MF_ERR_INPUT, "%s: the pattern has no strip", mf_pattern_source(p));
  MF_CHECK_GOTO(mf_pattern_supports(p)->clamp_start, MF_ERR_INPUT,
                "%s: the 3D FE solver needs a clamp at the start of the strip", mf_pattern_source(p));
  MF_CALL_GOTO(fe3d_supports_read(fe, p));
  int np = mf_pattern_n_patches(p);
  fe->n_mat = 1 + np;
  MF_MALLOC_GOTO(fe->mat, fe->n_mat, fe3d_material);
  MF_CALL_GOTO(fe3d_material_from(p, st->material, np == 0 ? st->magnetization : NULL, 2, &fe->mat[0]));
  for (int i = 0; i < np; ++i) {
    const mf_patch *q = mf_pattern_patch(p, i);
    MF_CALL_GOTO(fe3d_material_from(p, q->material, q->magnetization, 2, &fe->mat[1 + i]));
  }
  const mf_field *f = mf_pattern_field(p);
  fe->field_dir[0] = f->direction[0];
  fe->field_dir[1] = f->direction[1];
  fe->field_dir[2] = 0.0;
  double g[2] = {0, 0};
  mf_pattern_gravity(p, g, NULL);
  fe->gravity[0] = g[0];
  fe->gravity[1] = g[1];
  fe->g0 = fe->g = hypot(g[0], g[1]);
  fe->thickness = st->thickness;
  MF_CALL_GOTO(fe3d_params_init(fe, p, st->material));
done:
  return err;
}

int fe3d_params_init(mf_fe3d *fe, const mf_pattern *p, int substrate) {
  int err = 0;
  fe->load = 1.0;
  fe->E0 = fe->E_young = mf_material_youngs(mf_pattern_material(p, substrate));
  fe->Mscale = 1.0;
  for (int i = 0; i < mf_pattern_n_materials(p); ++i)
    if (mf_pattern_material(p, i)->remanence > 0) { fe->M0 = mf_pattern_material(p, i)->remanence; break; }
  MF_MALLOC_GOTO(fe->mat0, fe->n_mat, fe3d_material);
  memcpy(fe->mat0, fe->mat, (size_t)fe->n_mat * sizeof *fe->mat);
done:
  return err;
}

/* the elements: a strip's 10-node tetrahedra, a sheet's 18-node wedges */
static int read_connectivity(mf_fe3d *fe, const mf_mesh3d_data *v) {
  int err = 0;
  if (fe->is_sheet)
    MF_CHECK(v->type == MF_ELEM3_WEDGE18 && v->nodes_per_element == FE3D_WN, MF_ERR_INPUT,
             "3D FE: the sheet's mesh has %d-node elements; the solver needs 18-node wedges", v->nodes_per_element);
  else
    MF_CHECK(v->type == MF_ELEM3_TET10 && v->nodes_per_element == 10 && v->nodes_per_face == 6, MF_ERR_INPUT,
             "3D FE: the mesh has %d-node elements; the solver needs 10-node tetrahedra", v->nodes_per_element);
  fe->nn = v->nodes_per_element;
  fe->nu = 3 * fe->nn;
  fe->n_elem = v->n_elements;
  MF_CHECK(fe->n_elem > 0, MF_ERR_INPUT, "3D FE: the mesh has no element");
  MF_MALLOC_GOTO(fe->en, (size_t)fe->nn * (size_t)fe->n_elem, int);
  MF_MALLOC_GOTO(fe->emat, fe->n_elem, int);
  memcpy(fe->en, v->elem_node, (size_t)fe->nn * (size_t)fe->n_elem * sizeof *fe->en);
done:
  return err;
}

/* a strip's element materials from the region names */
static int read_elements(mf_fe3d *fe, const mf_mesh3d_data *v) {
  int err = 0;
  int *regmat = NULL;
  MF_MALLOC_GOTO(regmat, v->n_regions, int);
  for (int r = 0; r < v->n_regions; ++r) {
    int i = 0;
    regmat[r] = -1;
    if (strcmp(v->region_name[r], "substrate") == 0) regmat[r] = 0;
    else if (sscanf(v->region_name[r], "mae:%d", &i) == 1 && i >= 1 && i < fe->n_mat) regmat[r] = i;
    MF_CHECK_GOTO(regmat[r] >= 0, MF_ERR_INPUT, "3D FE: mesh region \"%s\" is not the substrate or a patch of the pattern",
                  v->region_name[r]);
  }
  for (int e = 0; e < fe->n_elem; ++e) fe->emat[e] = regmat[v->elem_region[e]];
done:
  mf_free(regmat);
  return err;
}

/* area-weighted mean of a face group: weights per node of a straight TRI6 (corners 0, edge
 * nodes A/3 each), accumulated into w [n_nodes]; *area the group's area */
static void face_weights(const mf_mesh3d_data *v, int group, double *w, double *area) {
  *area = 0.0;
  for (int f = 0; f < v->n_faces; ++f) {
    if (v->face_group[f] != group) continue;
    const int *n = v->face_node + 6 * f;
    const double *a = v->xyz + 3 * n[0], *b = v->xyz + 3 * n[1], *c = v->xyz + 3 * n[2];
    double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double cr[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    double A = 0.5 * sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    for (int j = 3; j < 6; ++j) w[n[j]] += A / 3.0;                       /* int N_edge dA = A/3, corners 0 */
    *area += A;
  }
}

/* The clamp's fixed DoFs (fmap = -1): every component of the "clamp" face's nodes, or with
 * opt.beam_clamp a statically determinate set that leaves the section free to contract: u_x on
 * the face (the plane section, no rotation about y or z), u_y on its bottom edge (y = its minimum:
 * the y translation and the rotation about x), u_z at that edge's node nearest the face's mid-width
 * (the z translation). */
static void clamp_dofs(mf_fe3d *fe, const mf_mesh3d_data *v, int gclamp) {
  double ymin = INFINITY, zlo = INFINITY, zhi = -INFINITY, tol = 1e-9 * fe->h_ref, best = INFINITY;
  int iz = -1;
  for (int f = 0; f < v->n_faces; ++f)
    if (v->face_group[f] == gclamp)
      for (int j = 0; j < 6; ++j) {
        const double *x = fe->X + 3 * v->face_node[6 * f + j];
        ymin = fmin(ymin, x[1]);
        zlo = fmin(zlo, x[2]);
        zhi = fmax(zhi, x[2]);
      }
  for (int f = 0; f < v->n_faces; ++f)
    if (v->face_group[f] == gclamp)
      for (int j = 0; j < 6; ++j) {
        int i = v->face_node[6 * f + j];
        const double *x = fe->X + 3 * i;
        fe->fmap[3 * i] = -1;
        if (!fe->opt.beam_clamp) { fe->fmap[3 * i + 1] = fe->fmap[3 * i + 2] = -1; continue; }
        if (fabs(x[1] - ymin) > tol) continue;
        fe->fmap[3 * i + 1] = -1;
        double dz = fabs(x[2] - 0.5 * (zlo + zhi));
        if (dz < best) { best = dz; iz = i; }
      }
  if (iz >= 0) fe->fmap[3 * iz + 2] = -1;
}

/* fe->fmap [n_state]: 0 (free) at the nodes of an element, -1 (fixed) at any other */
static int dof_marks(mf_fe3d *fe) {
  int err = 0;
  fe->n_state = 3 * fe->n_nodes;
  MF_MALLOC_GOTO(fe->fmap, fe->n_state, int);
  for (int i = 0; i < fe->n_state; ++i) fe->fmap[i] = -1;
  for (int e = 0; e < fe->n_elem; ++e)
    for (int a = 0; a < fe->nn; ++a)
      for (int c = 0; c < 3; ++c) fe->fmap[3 * fe->en[(size_t)fe->nn * e + a] + c] = 0;
done:
  return err;
}

int fe3d_number_dofs(mf_fe3d *fe) {
  int err = 0;
  fe->n_free = 0;
  for (int i = 0; i < fe->n_state; ++i) fe->fmap[i] = fe->fmap[i] == 0 ? fe->n_free++ : -1;
  MF_CHECK(fe->n_free < fe->n_state, MF_ERR_INPUT, "3D FE: the supports fix no node");
  MF_CHECK(fe->n_free > 0, MF_ERR_INPUT, "3D FE: the supports fix every node");
  MF_MALLOC_GOTO(fe->fdof, fe->n_free, int);
  for (int i = 0; i < fe->n_state; ++i)
    if (fe->fmap[i] >= 0) fe->fdof[fe->fmap[i]] = i;
  MF_MALLOC_GOTO(fe->edof, (size_t)fe->nu * (size_t)fe->n_elem, int);
  for (int e = 0; e < fe->n_elem; ++e)
    for (int a = 0; a < fe->nn; ++a)
      for (int c = 0; c < 3; ++c) fe->edof[(size_t)fe->nu * e + 3 * a + c] = fe->fmap[3 * fe->en[(size_t)fe->nn * e + a] + c];
done:
  return err;
}

/* the clamp (fixed), the free DoFs' map, the element DoF lists, the end face's weights */
static int setup_dofs(mf_fe3d *fe, const mf_mesh3d_data *v) {
  int err = 0;
  double *w = NULL;
  int gclamp = mf_mesh3d_find_group(fe->mesh, "clamp"), gend = mf_mesh3d_find_group(fe->mesh, "end");
  MF_CHECK_GOTO(gclamp >= 0 && gend >= 0, MF_ERR_INPUT, "3D FE: the mesh has no \"%s\" face group",
                gclamp < 0 ? "clamp" : "end");
  MF_MALLOC_GOTO(w, fe->n_nodes, double);
  clamp_dofs(fe, v, gclamp);
  MF_CALL_GOTO(fe3d_supports_dofs(fe, v, gend));
  MF_CALL_GOTO(fe3d_number_dofs(fe));
  /* the clamp's reference centroid */
  double area = 0.0;
  memset(w, 0, (size_t)fe->n_nodes * sizeof *w);
  face_weights(v, gclamp, w, &area);
  for (int i = 0; i < fe->n_nodes; ++i)
    for (int c = 0; c < 3; ++c) fe->clamp_c[c] += w[i] * fe->X[3 * i + c] / area;
  /* the end face: its nodes with weights, and which side of its centroid (in y) each lies */
  memset(w, 0, (size_t)fe->n_nodes * sizeof *w);
  face_weights(v, gend, w, &area);
  MF_CHECK_GOTO(area > 0, MF_ERR_INPUT, "3D FE: the \"end\" face group is empty");
  for (int i = 0; i < fe->n_nodes; ++i) fe->n_end += w[i] > 0;
  MF_MALLOC_GOTO(fe->end_node, fe->n_end, int);
  MF_MALLOC_GOTO(fe->end_w, fe->n_end, double);
  MF_MALLOC_GOTO(fe->end_side, fe->n_end, int);
  double yc = 0.0;
  fe->n_end = 0;
  for (int i = 0; i < fe->n_nodes; ++i)
    if (w[i] > 0) {
      fe->end_node[fe->n_end] = i;
      fe->end_w[fe->n_end++] = w[i] / area;
      yc += w[i] / area * fe->X[3 * i + 1];
    }
  for (int j = 0; j < fe->n_end; ++j) {
    double y = fe->X[3 * fe->end_node[j] + 1] - yc;
    fe->end_side[j] = fabs(y) < 1e-9 * fe->h_ref ? 0 : (y > 0 ? 1 : -1);
  }
  fe->end_ref_angle = 0.0;
  double tip[2];
  fe3d_tip(fe, NULL, tip, &fe->end_ref_angle);
done:
  mf_free(w);
  return err;
}

/* a wedge's volume by its rule; MF_ERR_INPUT when det(dX/dxi) <= 0 at a point */
static int wedge_volume(const mf_fe3d *fe, int e, double *vol) {
  double q[FE3D_WQ][4], X[FE3D_WN][3];
  const int *n = fe->en + (size_t)FE3D_WN * e;
  fe3d_wedge_quadrature(q);
  for (int a = 0; a < FE3D_WN; ++a)
    for (int c = 0; c < 3; ++c) X[a][c] = fe->X[3 * n[a] + c];
  *vol = 0.0;
  for (int k = 0; k < FE3D_WQ; ++k) {
    double N[FE3D_WN], dNr[FE3D_WN][3], dNX[FE3D_WN][3], det;
    fe3d_wedge_shape(q[k], N, dNr);
    MF_CHECK(fe3d_reference_gradients(FE3D_WN, (const double(*)[3])X, (const double(*)[3])dNr, dNX, &det) == 0,
             MF_ERR_INPUT, "3D FE: wedge %d is inverted or degenerate (det %g at point %d)", e + 1, det, k + 1);
    *vol += q[k][3] * det;
  }
  return 0;
}

/* the volume, the reference size h_ref, and a check that no reference element is inverted */
static int reference_scales(mf_fe3d *fe) {
  double vol = 0.0;
  fe->G_ref = INFINITY;
  for (int i = 0; i < fe->n_mat; ++i) fe->G_ref = fmin(fe->G_ref, fe->mat[i].G);
  for (int e = 0; e < fe->n_elem && fe->nn == FE3D_WN; ++e) {
    double ve;
    MF_CALL(wedge_volume(fe, e, &ve));
    vol += ve;
  }
  for (int e = 0; e < fe->n_elem && fe->nn == FE3D_NN; ++e) {
    const int *n = fe->en + 10 * (size_t)e;
    const double *a = fe->X + 3 * n[0], *b = fe->X + 3 * n[1], *c = fe->X + 3 * n[2], *d = fe->X + 3 * n[3];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, s[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]},
           t[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    double det = u[0] * (s[1] * t[2] - s[2] * t[1]) - u[1] * (s[0] * t[2] - s[2] * t[0]) + u[2] * (s[0] * t[1] - s[1] * t[0]);
    MF_CHECK(det > 0, MF_ERR_INPUT, "3D FE: element %d is inverted or degenerate (6 V = %g m^3)", e + 1, det);
    vol += det / 6.0;
  }
  fe->h_ref = cbrt(vol / fe->n_elem);
  return 0;
}

static int sparse_setup(mf_fe3d *fe) {
  int err = 0;
  int *ptr = NULL, *len = NULL;
  MF_MALLOC_GOTO(ptr, fe->n_elem, int);
  MF_MALLOC_GOTO(len, fe->n_elem, int);
  for (int e = 0; e < fe->n_elem; ++e) { ptr[e] = fe->nu * e; len[e] = fe->nu; }
  double t0 = mf_clock_seconds();
  MF_CALL_GOTO(mf_sparse_create_pattern(fe->n_free, fe->n_elem, ptr, len, fe->edof, MF_SPARSE_LLT_FIRST,
                                        "3D FE tangent", &fe->K));
  fe->st.t_analyze = mf_clock_seconds() - t0;
  fe->st.nnz_K = mf_sparse_nnz(fe->K);
done:
  mf_free(ptr);
  mf_free(len);
  return err;
}

int mf_fe3d_create(const mf_pattern *p, const mf_mesh3d *mesh, const mf_fe3d_options *o, mf_fe3d **out) {
  int err = 0;
  mf_fe3d *fe = NULL;
  MF_CHECK(p && mesh && out, MF_ERR_USAGE, "mf_fe3d_create: NULL argument");
  *out = NULL;
  MF_MALLOC_GOTO(fe, 1, mf_fe3d);
  mf_fe3d_options_default(&fe->opt);
  if (o) fe->opt = *o;
  MF_CHECK_GOTO(fe->opt.tol > 0 && fe->opt.max_iter > 0 && fe->opt.max_cutbacks > 0, MF_ERR_USAGE,
                "mf_fe3d_create: tol %g, max_iter %d, max_cutbacks %d must be positive", fe->opt.tol, fe->opt.max_iter,
                fe->opt.max_cutbacks);
  MF_CHECK_GOTO((fe->opt.mixed >= -1 && fe->opt.mixed <= 1) && (fe->opt.beam_clamp == 0 || fe->opt.beam_clamp == 1),
                MF_ERR_USAGE, "mf_fe3d_create: mixed %d (-1, 0, 1) and beam_clamp %d (0, 1)", fe->opt.mixed,
                fe->opt.beam_clamp);
  fe->opt.tol = fmax(fe->opt.tol, 1e-12);
  fe->is_sheet = mf_pattern_sheet(p) != NULL;
  MF_CALL_GOTO(fe->is_sheet ? fe3d_sheet_read(fe, p) : read_pattern(fe, p));
  mf_mesh3d_data v;
  mf_mesh3d_view(mesh, &v);
  MF_CALL_GOTO(mf_mesh3d_create(&v, &fe->mesh));
  mf_mesh3d_view(fe->mesh, &v);
  fe->n_nodes = v.n_nodes;
  fe->X = v.xyz;
  MF_CALL_GOTO(read_connectivity(fe, &v));
  MF_CALL_GOTO(fe->is_sheet ? fe3d_sheet_regions(fe, p, &v) : read_elements(fe, &v));
  MF_CALL_GOTO(reference_scales(fe));
  MF_CALL_GOTO(dof_marks(fe));
  if (fe->is_sheet) {
    MF_CALL_GOTO(fe3d_sheet_supports(fe, p, &v));
    MF_CALL_GOTO(fe3d_number_dofs(fe));
    MF_CALL_GOTO(fe3d_sheet_observables(fe, p, &v));
    MF_CALL_GOTO(fe3d_effects_create(fe, p));
  } else {
    MF_CALL_GOTO(setup_dofs(fe, &v));
    MF_CALL_GOTO(fe3d_segments_create(fe, p));
    MF_CALL_GOTO(fe3d_effects_create(fe, p));
  }
  fe->n_sys = fe->n_free;
  if (fe->opt.mixed < 0) {                                                /* automatic: by the largest K / G */
    double kg = 0.0;
    for (int i = 0; i < fe->n_mat; ++i) kg = fmax(kg, fe->mat[i].K / fe->mat[i].G);
    fe->opt.mixed = kg > FE3D_MIXED_K_OVER_G;
  }
  MF_CHECK_GOTO(!(fe->opt.mixed && fe->nn != FE3D_NN), MF_ERR_INPUT,
                "%s: a material with K / G above %g (nu > 0.484) needs the mixed u-p form, which the 3D FE engine has "
                "for tetrahedra only, not yet for a sheet's wedges", mf_pattern_source(p), FE3D_MIXED_K_OVER_G);
  if (fe->opt.mixed) MF_CALL_GOTO(fe3d_mixed_setup(fe));
  else MF_CALL_GOTO(sparse_setup(fe));
  MF_MALLOC_GOTO(fe->R, fe->n_state, double);
  MF_MALLOC_GOTO(fe->Rabs, fe->n_state, double);
  MF_MALLOC_GOTO(fe->Rt, fe->n_state, double);
  MF_MALLOC_GOTO(fe->Rabst, fe->n_state, double);
  MF_MALLOC_GOTO(fe->ut, fe->n_state, double);
  MF_MALLOC_GOTO(fe->du, fe->n_sys, double);
  fe->st.dofs = fe->n_state;
  fe->st.free_dofs = fe->n_free;
  fe->st.pressure_dofs = fe->n_p;
  fe->st.n_elem = fe->n_elem;
  *out = fe;
  fe = NULL;
done:
  mf_fe3d_destroy(&fe);
  return err;
}

void mf_fe3d_destroy(mf_fe3d **pfe) {
  if (!pfe || !*pfe) return;
  mf_fe3d *fe = *pfe;
  mf_sparse_destroy(&fe->K);
  mf_sparse_destroy(&fe->Mk);
  mf_free(fe->pidx); mf_free(fe->medof); mf_free(fe->p);
  mf_mesh3d_destroy(&fe->mesh);
  fe3d_mss_destroy(fe);
  fe3d_effects_destroy(fe);
  mf_free(fe->eseg); mf_free(fe->crease_a); mf_free(fe->crease_b);
  mf_free(fe->en); mf_free(fe->emat); mf_free(fe->mat); mf_free(fe->mat0);
  mf_free(fe->fmap); mf_free(fe->fdof); mf_free(fe->edof);
  mf_free(fe->end_node); mf_free(fe->end_w); mf_free(fe->end_side);
  fe3d_supports_destroy(fe);
  mf_free(fe->R); mf_free(fe->Rabs); mf_free(fe->Rt); mf_free(fe->Rabst); mf_free(fe->ut); mf_free(fe->du);
  fe3d_sheet_destroy(fe);
  mf_free(fe);
  *pfe = NULL;
}

int mf_fe3d_n_state(const mf_fe3d *fe) { return fe->n_state; }
int mf_fe3d_n_creases(const mf_fe3d *fe) { return fe->n_creases; }
void mf_fe3d_get_stats(const mf_fe3d *fe, mf_fe3d_stats *s) {
  *s = fe->st;
  s->nnz_L = mf_sparse_nnz_L(fe->K);
  mf_sparse_info si;
  mf_sparse_get_info(fe->K, &si);
  s->lnz = si.lnz;
  s->flops = si.flops;
  s->cholmod_peak_bytes = si.peak_bytes;
  s->ordering = si.ordering;
  s->n_llt = si.n_llt;
  s->n_llt_failed = si.n_llt_failed;
  s->n_ldl = si.n_ldl;
}

/* the displacement form's assembly (fe3d_assemble) */
static int assemble_disp(mf_fe3d *fe, double B, const double *u, double *E, double *R, double *Rabs, int tangent) {
  double t0 = mf_clock_seconds();
  double Bv[3] = {B * fe->field_dir[0], B * fe->field_dir[1], B * fe->field_dir[2]};
  double g[3];
  fe3d_gravity_vector(fe, g);
  double Ke[FE3D_WU * FE3D_WU];
  int rc = 0, nn = fe->nn;
  *E = 0.0;
  memset(R, 0, (size_t)fe->n_state * sizeof *R);
  if (Rabs) memset(Rabs, 0, (size_t)fe->n_state * sizeof *Rabs);
  if (tangent) mf_sparse_zero(fe->K);
  for (int e = 0; e < fe->n_elem && !rc; ++e) {
    const int *n = fe->en + (size_t)nn * e;
    double X[FE3D_WN][3], x[FE3D_WN][3], Re[FE3D_WU], Ee = 0.0;
    for (int a = 0; a < nn; ++a)
      for (int c = 0; c < 3; ++c) {
        X[a][c] = fe->X[3 * n[a] + c];
        x[a][c] = X[a][c] + u[3 * n[a] + c];
      }
    fe3d_material tmp;
    const fe3d_material *m = fe3d_element_material(fe, e, &tmp);
    if (nn == FE3D_NN)
      rc = fe3d_element(m, (const double(*)[3])X, (const double(*)[3])x, Bv, fe->opt.follow, g, &Ee, Re, tangent ? Ke : NULL);
    else
      rc = fe3d_wedge_element(m, (const double(*)[3])X, (const double(*)[3])x, Bv, fe->opt.follow, g, &Ee, Re,
                              tangent ? Ke : NULL);
    if (rc) break;
    *E += Ee;
    for (int a = 0; a < nn; ++a)
      for (int c = 0; c < 3; ++c) {
        R[3 * n[a] + c] += Re[3 * a + c];
        if (Rabs) Rabs[3 * n[a] + c] += fabs(Re[3 * a + c]);
      }
    if (tangent) mf_sparse_add_element(fe->K, e, Ke, fe->nu);
  }
  fe->st.t_assemble += mf_clock_seconds() - t0;
  return rc;
}

/* A load f held fixed (the Maxwell-stress method's nodal forces): energy - f.u, residual - f */
static void external_load(const mf_fe3d *fe, const double *u, double *E, double *R, double *Rabs) {
  for (int i = 0; i < fe->n_state; ++i) {
    *E -= fe->f_ext[i] * u[i];
    R[i] -= fe->f_ext[i];
    if (Rabs) Rabs[i] += fabs(fe->f_ext[i]);
  }
}

int fe3d_assemble(mf_fe3d *fe, double B, const double *u, double *E, double *R, double *Rabs, int tangent) {
  double Bz = fe->mss ? 0.0 : B;                  /* the Maxwell-stress method: the field acts through f_ext */
  int rc = fe->n_p ? fe3d_mixed_assemble(fe, Bz, u, E, R, Rabs, tangent) : assemble_disp(fe, Bz, u, E, R, Rabs, tangent);
  if (rc == 0 && fe->f_ext) external_load(fe, u, E, R, Rabs);
  return rc;
}

int mf_fe3d_energy(mf_fe3d *fe, double B, const double *u, double *E, double *g) {
  int rc = fe3d_assemble(fe, B, u, E, fe->Rt, NULL, 0);
  if (!rc && g) memcpy(g, fe->Rt, (size_t)fe->n_state * sizeof *g);
  return rc;
}

void fe3d_tip(const mf_fe3d *fe, const double *u, double tip[2], double *angle) {
  if (fe->is_sheet) { tip[0] = tip[1] = *angle = NAN; return; }        /* a sheet has no tip */
  double c[3] = {0, 0, 0}, top[2] = {0, 0}, bot[2] = {0, 0}, wt = 0.0, wb = 0.0;
  for (int j = 0; j < fe->n_end; ++j) {
    int i = fe->end_node[j];
    double x[3];
    for (int k = 0; k < 3; ++k) x[k] = fe->X[3 * i + k] + (u ? u[3 * i + k] : 0.0);
    for (int k = 0; k < 3; ++k) c[k] += fe->end_w[j] * x[k];
    if (fe->end_side[j] > 0) { top[0] += fe->end_w[j] * x[0]; top[1] += fe->end_w[j] * x[1]; wt += fe->end_w[j]; }
    if (fe->end_side[j] < 0) { bot[0] += fe->end_w[j] * x[0]; bot[1] += fe->end_w[j] * x[1]; wb += fe->end_w[j]; }
  }
  tip[0] = c[0] - fe->clamp_c[0];
  tip[1] = c[1] - fe->clamp_c[1];
  /* the rotation of the vector from the lower half's mean to the upper half's mean */
  double dx = top[0] / wt - bot[0] / wb, dy = top[1] / wt - bot[1] / wb;
  double a = atan2(-dx, dy) - fe->end_ref_angle;
  while (a > MF_PI) a -= 2.0 * MF_PI;
  while (a <= -MF_PI) a += 2.0 * MF_PI;
  *angle = a;
}
