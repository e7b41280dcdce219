/* FE model: materials and regions from the pattern, mesh, DoF maps, boundary conditions,
 * observables' geometry, parameters.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define K_OVER_G_DEFAULT 1000.0  /* bulk modulus when the pattern gives none (or nu = 0.5): K = 1000 G */

/* A linear-elastic material is the small-strain energy only when asked (verification); otherwise
 * it is the neo-Hookean solid with the same E and nu: identical at small strain, and objective
 * under the large rotations of folding, where the small-strain energy stiffens spuriously. */
static int material_from(const mf_pattern *p, int imat, const double *mdir, int small_strain, fe_material *out) {
  const mf_material *m = mf_pattern_material(p, imat);
  MF_CHECK(m != NULL, MF_ERR_INPUT, "%s: material %d missing", mf_pattern_source(p), imat);
  memset(out, 0, sizeof *out);
  if (m->model == MF_MAT_MOONEY_RIVLIN) {
    out->model = FE_MAT_MR;
    out->C10 = m->C10;
    out->C01 = m->C01;
    out->G = 2.0 * (m->C10 + m->C01);
    out->K = m->K > 0 ? m->K : K_OVER_G_DEFAULT * out->G;
  } else {
    out->model = (m->model == MF_MAT_LINEAR_ELASTIC && small_strain) ? FE_MAT_LIN : FE_MAT_NH;
    out->G = m->E / (2.0 * (1.0 + m->nu));
    out->K = m->nu < 0.5 - 1e-12 ? m->E / (3.0 * (1.0 - 2.0 * m->nu)) : K_OVER_G_DEFAULT * out->G;
    out->C10 = 0.5 * out->G;
  }
  MF_CHECK(out->G > 0 && out->K > 0, MF_ERR_INPUT, "%s:%d: material \"%s\": shear modulus %g Pa and bulk modulus %g Pa must be positive",
           mf_pattern_source(p), m->line, m->id, out->G, out->K);
  out->rho = m->density;
  if (mdir && m->remanence > 0) {
    out->M[0] = m->remanence * mdir[0];
    out->M[1] = m->remanence * mdir[1];
  }
  return 0;
}

static void scale_material(fe_material *m, const fe_material *m0, double s) {
  m->C10 = s * m0->C10;
  m->C01 = s * m0->C01;
  m->G = s * m0->G;
  m->K = s * m0->K;
}

static int copy_mesh(const mf_mesh *src, mf_mesh **out) {
  mf_mesh_data d;
  mf_mesh_view(src, &d);
  return mf_mesh_create(&d, out);
}

/* the options, parameters and materials of the pattern: 0 substrate, 1 + i patch i */
static int fe_read_pattern(mf_fe *fe, const mf_pattern *p, const mf_model_options *opt) {
  int err = 0;
  const mf_strip *st = mf_pattern_strip(p);
  MF_CHECK_GOTO(st != NULL, MF_ERR_INPUT, "%s: the pattern has no strip", mf_pattern_source(p));
  const mf_supports *sup = mf_pattern_supports(p);
  MF_CHECK_GOTO(sup->clamp_start, MF_ERR_INPUT, "%s: the FE engine needs a clamp at the start of the strip",
                mf_pattern_source(p));
  int np = mf_pattern_n_patches(p);
  fe->plane_stress = opt->fe_plane_stress != 0;
  fe->mixed = !opt->fe_displacement && !fe->plane_stress;
  fe->follow = opt->fe_follow != 0;
  fe->width = st->width;
  fe->field_dir[0] = mf_pattern_field(p)->direction[0];
  fe->field_dir[1] = mf_pattern_field(p)->direction[1];
  mf_pattern_gravity(p, fe->gravity, NULL);
  fe->g0 = fe->g = hypot(fe->gravity[0], fe->gravity[1]);
  fe->E0 = fe->E = mf_material_youngs(mf_pattern_material(p, st->material));
  fe->Mscale = 1.0;
  for (int i = 0; i < mf_pattern_n_materials(p); ++i)
    if (mf_pattern_material(p, i)->remanence > 0) { fe->M0 = mf_pattern_material(p, i)->remanence; break; }
  fe->load = 1.0;
  /* materials: 0 substrate, 1 + i patch i */
  fe->n_mat = 1 + np;
  MF_MALLOC_GOTO(fe->mat0, fe->n_mat, fe_material);
  MF_MALLOC_GOTO(fe->mat, fe->n_mat, fe_material);
  MF_CALL_GOTO(material_from(p, st->material, np == 0 ? st->magnetization : NULL, opt->fe_small_strain, &fe->mat0[0]));
  for (int i = 0; i < np; ++i) {
    const mf_patch *q = mf_pattern_patch(p, i);
    MF_CALL_GOTO(material_from(p, q->material, q->magnetization, opt->fe_small_strain, &fe->mat0[1 + i]));
  }
  memcpy(fe->mat, fe->mat0, (size_t)fe->n_mat * sizeof *fe->mat);
done:
  return err;
}

/* the mesh: a copy of the caller's, or the pattern meshed (no air for the energy method) */
static int fe_mesh_setup(mf_fe *fe, const mf_pattern *p, const mf_model_options *opt, const mf_mesh *mesh) {
  int err = 0;
  const mf_strip *st = mf_pattern_strip(p);
  if (mesh) MF_CALL_GOTO(copy_mesh(mesh, &fe->mesh));
  else {
    mf_mesh_options mo;
    mf_mesh_options_default(&mo);
    mo.no_air = opt->fe_method != MF_FE_MSS;
    mo.order = 2;
    if (opt->fe_dof_density > 0) mo.dof_density = opt->fe_dof_density;
    if (!mo.no_air) {
      /* MSS: air all around the strip, and room for it to bend: at least 3 strip lengths
       * along x and 2.5 along y (Table 3's boxes are for small deflections) */
      mf_mesh_defaults(p, 0, NULL, mo.air_ratio);
      mo.air_ratio[0] = fmax(mo.air_ratio[0], 3.0);
      mo.air_ratio[1] = fmax(mo.air_ratio[1], 2.5 * st->length / st->thickness);
      for (int c = 0; c < 2; ++c)
        if (opt->fe_air_box[c] > 0) mo.air_ratio[c] = opt->fe_air_box[c];
      /* the Maxwell stress of the magnet's own field is large (mu0 M^2 / 2) and its imbalance
       * across an unresolved thickness bends a thin strip: the default resolves the thinnest part */
      mo.layers = opt->fe_layers > 0 ? opt->fe_layers : (opt->fe_layers == 0 && !(opt->fe_dof_density > 0) ? MF_FE_MSS_LAYERS : 0);
    }
    double density = mo.dof_density;
    if (!(density > 0)) mf_mesh_defaults(p, 0, &density, NULL);
    if (mo.layers > 0) density = fmax(density, mf_mesh_layer_density(p, mo.layers));
    /* a Taylor-Hood sweep peaks at 4.2-4.7 kB per structure node (pattern/mesh.c); MSS adds
     * the magnetostatics on the air's nodes */
    MF_CALL_GOTO(mf_mesh_check_memory(p, density, mo.no_air ? 10e3 : 14e3, "the FE model"));
    MF_CALL_GOTO(mf_mesh_build(p, &mo, &fe->mesh, NULL));
  }
done:
  return err;
}

/* the structure's elements (regions "substrate", "mae:<i>"; the air's are left out), their
 * materials and the segment of the fold observables each belongs to */
static int fe_elements(mf_fe *fe, const mf_pattern *p, const mf_mesh_data *vv) {
  int err = 0, np = mf_pattern_n_patches(p);
  int *regmat = NULL;
  const mf_mesh_data v = *vv;
  MF_MALLOC_GOTO(regmat, v.n_regions, int);
  for (int r = 0; r < v.n_regions; ++r) {
    int i = 0;
    regmat[r] = -1;
    if (strcmp(v.region_name[r], "substrate") == 0) regmat[r] = 0;
    else if (sscanf(v.region_name[r], "mae:%d", &i) == 1 && i >= 1 && i <= np) regmat[r] = i;
  }
  int ne = 0;
  for (int e = 0; e < v.n_elements; ++e) ne += regmat[v.elem_region[e]] >= 0;
  fe->n_elem = ne;
  MF_MALLOC_GOTO(fe->en, 6 * ne, int);
  MF_MALLOC_GOTO(fe->emat, ne, int);
  MF_MALLOC_GOTO(fe->eseg, ne, int);
  MF_MALLOC_GOTO(fe->elem_full, ne, int);
  ne = 0;
  for (int e = 0; e < v.n_elements; ++e) {
    int mt = regmat[v.elem_region[e]];
    if (mt < 0) continue;
    MF_CHECK_GOTO(v.elem_type[e] == MF_ELEM_TRI6, MF_ERR_INPUT,
                  "FE engine: element %d has type %d; only P2 triangles (6 nodes) are supported", e + 1, v.elem_type[e]);
    memcpy(fe->en + 6 * ne, v.elem_node + v.elem_start[e], 6 * sizeof(int));
    fe->emat[ne] = mt;
    fe->elem_full[ne] = e;
    int seg = mt >= 1 ? mt - 1 : -1, k = 0;
    if (seg < 0 && v.elem_piece && v.elem_piece[e] >= 0 &&
        sscanf(v.piece_name[v.elem_piece[e]], "under:%d", &k) == 1 && k >= 1 && k <= np)
      seg = k - 1;
    fe->eseg[ne] = seg;
    ne++;
  }
  MF_CHECK_GOTO(ne > 0, MF_ERR_INPUT, "%s: the FE mesh has no element in the structure", mf_pattern_source(p));
done:
  mf_free(regmat);
  return err;
}

/* reference geometry at the quadrature points: weights times det J, shape-function gradients */
static int fe_geometry(mf_fe *fe) {
  int err = 0, ne = fe->n_elem;
  MF_MALLOC_GOTO(fe->gw, (size_t)ne * FE_NQ, double);
  MF_MALLOC_GOTO(fe->dN, (size_t)ne * FE_NQ * 12, double);
  if (fe->plane_stress) {
    MF_MALLOC_GOTO(fe->t33, (size_t)ne * FE_NQ, double);
    for (long i = 0; i < (long)ne * FE_NQ; ++i) fe->t33[i] = 1.0;
  }
  double area = 0.0;
  for (int e = 0; e < ne; ++e) {
    const int *n = fe->en + 6 * e;
    for (int q = 0; q < FE_NQ; ++q) {
      double N[6], dr[12], J[4] = {0, 0, 0, 0};
      fe_p2_shape(fe_qp[q][0], fe_qp[q][1], N, dr);
      for (int a = 0; a < 6; ++a) {
        const double *x = fe->X + 2 * n[a];
        J[0] += x[0] * dr[2 * a]; J[1] += x[0] * dr[2 * a + 1];             /* J = dX/dxi */
        J[2] += x[1] * dr[2 * a]; J[3] += x[1] * dr[2 * a + 1];
      }
      double det = J[0] * J[3] - J[1] * J[2];
      MF_CHECK_GOTO(det > 0, MF_ERR_INPUT, "FE mesh: element %d is inverted or degenerate (det J = %g)", e + 1, det);
      double *g = fe->dN + ((size_t)e * FE_NQ + q) * 12;
      for (int a = 0; a < 6; ++a) {                                         /* grad N = J^-T dN/dxi */
        g[2 * a] = (J[3] * dr[2 * a] - J[2] * dr[2 * a + 1]) / det;
        g[2 * a + 1] = (-J[1] * dr[2 * a] + J[0] * dr[2 * a + 1]) / det;
      }
      fe->gw[(size_t)e * FE_NQ + q] = fe_qp[q][2] * det;
      area += fe_qp[q][2] * det;
    }
  }
  fe->A_struct = area;
  fe->h_ref = sqrt(area / ne);
  fe->G_ref = INFINITY;
  for (int i = 0; i < fe->n_mat; ++i) fe->G_ref = fmin(fe->G_ref, fe->mat[i].G);
done:
  return err;
}

/* the DoFs (u of every node, p of the corner nodes of structure elements), the clamp, the
 * prescribed end and its nodes, the tip edge, the free DoFs' map */
static int fe_dofs(mf_fe *fe, const mf_pattern *p, const mf_mesh_data *vv) {
  int err = 0, ne = fe->n_elem;
  int *used = NULL;
  const mf_supports *sup = mf_pattern_supports(p);
  const mf_mesh_data v = *vv;
  MF_MALLOC_GOTO(used, fe->n_nodes, int);
  MF_MALLOC_GOTO(fe->pidx, fe->n_nodes, int);
  for (int i = 0; i < fe->n_nodes; ++i) fe->pidx[i] = -1;
  for (int e = 0; e < ne; ++e)
    for (int a = 0; a < 6; ++a) {
      used[fe->en[6 * e + a]] = 1;
      if (a < 3 && fe->mixed && fe->pidx[fe->en[6 * e + a]] < 0) fe->pidx[fe->en[6 * e + a]] = fe->n_p++;
    }
  fe->n_state = 2 * fe->n_nodes + fe->n_p;
  MF_MALLOC_GOTO(fe->fix, fe->n_state, int);
  MF_MALLOC_GOTO(fe->presc, fe->n_state, double);
  for (int i = 0; i < fe->n_nodes; ++i)
    if (!used[i]) fe->fix[2 * i] = fe->fix[2 * i + 1] = FE_CLAMP;
  int gclamp = mf_mesh_find_group(fe->mesh, "clamp"), gend = mf_mesh_find_group(fe->mesh, "end");
  MF_CHECK_GOTO(gclamp >= 0, MF_ERR_INPUT, "FE mesh: no \"clamp\" boundary group");
  MF_CHECK_GOTO(gend >= 0, MF_ERR_INPUT, "FE mesh: no \"end\" boundary group");
  int end_fix[2] = {0, 0};
  double end_val[2] = {0, 0};
  if (sup->clamp_end) { end_fix[0] = end_fix[1] = 1; }
  if (sup->displace)
    for (int c = 0; c < 2; ++c)
      if (sup->displace_has[c]) { end_fix[c] = 1; end_val[c] = sup->displace_value[c]; }
  fe->has_force = end_fix[0] || end_fix[1];
  fe->force_comp = sup->measure ? sup->measure_component : (end_fix[1] ? 1 : 0);
  /* end nodes */
  memset(used, 0, (size_t)fe->n_nodes * sizeof *used);
  double best = INFINITY;
  fe->end_bot = fe->end_top = -1;
  for (int k = 0; k < v.n_edges; ++k) {
    const int *en = v.edge_node + 3 * k;
    if (v.edge_group[k] == gclamp)
      for (int j = 0; j < 3; ++j)
        if (en[j] >= 0) fe->fix[2 * en[j]] = fe->fix[2 * en[j] + 1] = FE_CLAMP;
    if (v.edge_group[k] != gend) continue;
    for (int j = 0; j < 3; ++j) {
      int nd = en[j];
      if (nd < 0) continue;
      if (!used[nd]) { used[nd] = 1; fe->n_end++; }
      if (fe->end_bot < 0 || fe->X[2 * nd + 1] < fe->X[2 * fe->end_bot + 1]) fe->end_bot = nd;
      if (fe->end_top < 0 || fe->X[2 * nd + 1] > fe->X[2 * fe->end_top + 1]) fe->end_top = nd;
    }
    double y0 = fe->X[2 * en[0] + 1], y1 = fe->X[2 * en[1] + 1];
    double d = fmax(0.0, fmax(fmin(y0, y1), -fmax(y0, y1)));               /* distance of y = 0 from the edge */
    if (en[2] >= 0 && d < best) {
      best = d;
      fe->tip_e[0] = en[0]; fe->tip_e[1] = en[1]; fe->tip_e[2] = en[2];
      fe->tip_s = fabs(y1 - y0) > 0 ? 2.0 * (0.0 - y0) / (y1 - y0) - 1.0 : 0.0;
      fe->has_tip = 1;
    }
  }
  MF_CHECK_GOTO(fe->has_tip && fe->end_bot >= 0, MF_ERR_INPUT, "FE mesh: the \"end\" group has no quadratic edge");
  MF_MALLOC_GOTO(fe->end_nodes, fe->n_end, int);
  fe->n_end = 0;
  for (int i = 0; i < fe->n_nodes; ++i)
    if (used[i]) {
      fe->end_nodes[fe->n_end++] = i;
      for (int c = 0; c < 2; ++c)
        if (end_fix[c] && fe->fix[2 * i + c] != FE_CLAMP) { fe->fix[2 * i + c] = FE_PRESCRIBED; fe->presc[2 * i + c] = end_val[c]; }
    }
  mf_free(used);
  used = NULL;
  MF_MALLOC_GOTO(fe->fmap, fe->n_state, int);
  for (int i = 0; i < fe->n_state; ++i) fe->fmap[i] = fe->fix[i] == FE_FREE ? fe->n_free++ : -1;
  MF_MALLOC_GOTO(fe->fdof, fe->n_free, int);
  for (int i = 0; i < fe->n_state; ++i)
    if (fe->fmap[i] >= 0) fe->fdof[fe->fmap[i]] = i;
done:
  mf_free(used);
  return err;
}

/* the creases of the fold observables and the reference stiffness of the stability's scale */
static int fe_creases(mf_fe *fe, const mf_pattern *p) {
  int err = 0, ncr = 0, np = mf_pattern_n_patches(p);
  mf_crease *cr = NULL;
  const mf_strip *st = mf_pattern_strip(p);
  MF_CALL_GOTO(mf_pattern_creases(p, &cr, &ncr));
  fe->n_seg = np;
  fe->n_creases = np > 0 ? ncr : 0;
  MF_MALLOC_GOTO(fe->crease_a, fe->n_creases, int);
  MF_MALLOC_GOTO(fe->crease_b, fe->n_creases, int);
  for (int k = 0; k < fe->n_creases; ++k) { fe->crease_a[k] = cr[k].left_patch; fe->crease_b[k] = cr[k].right_patch; }
  fe->k_ref = 0.0;
  for (int k = 0; k < ncr; ++k)
    if (isfinite(cr[k].stiffness) && cr[k].stiffness > fe->k_ref) fe->k_ref = cr[k].stiffness;
  if (!(fe->k_ref > 0))                                        /* a bare strip: E I / L of the whole strip */
    fe->k_ref = mf_material_youngs(mf_pattern_material(p, st->material)) * st->width * pow(st->thickness, 3) / 12.0 /
                st->length;
done:
  mf_free(cr);
  return err;
}

int mf_fe_create(const mf_pattern *p, const mf_model_options *opt, const mf_mesh *mesh, mf_fe **out) {
  int err = 0;
  mf_fe *fe = NULL;
  MF_CHECK(p && opt && out, MF_ERR_USAGE, "mf_fe_create: NULL argument");
  *out = NULL;
  MF_MALLOC_GOTO(fe, 1, mf_fe);
  fe->opt = *opt;
  fe->opt.fe_mesh = NULL;
  MF_CALL_GOTO(mf_pattern_clone(p, &fe->pattern));
  MF_CALL_GOTO(fe_read_pattern(fe, p, opt));
  MF_CALL_GOTO(fe_mesh_setup(fe, p, opt, mesh));
  mf_mesh_data v;
  mf_mesh_view(fe->mesh, &v);
  fe->n_nodes = v.n_nodes;
  fe->X = v.xy;
  MF_CALL_GOTO(fe_elements(fe, p, &v));
  MF_CALL_GOTO(fe_geometry(fe));
  MF_CALL_GOTO(fe_dofs(fe, p, &v));
  MF_CALL_GOTO(fe_creases(fe, p));
  /* workspace and the sparse factorization */
  MF_MALLOC_GOTO(fe->R, fe->n_state, double);
  MF_MALLOC_GOTO(fe->Rabs, fe->n_state, double);
  MF_MALLOC_GOTO(fe->Rt, fe->n_state, double);
  MF_MALLOC_GOTO(fe->xt, fe->n_state, double);
  MF_MALLOC_GOTO(fe->dx, fe->n_free, double);
  MF_MALLOC_GOTO(fe->rt, fe->n_free, double);
  MF_CALL_GOTO(fe_sparse_setup(fe));
  if (opt->fe_method == MF_FE_MSS) MF_CALL_GOTO(fe_mss_create(fe));
  MF_CALL_GOTO(fe_effects_create(fe));
  fe->st.dofs = fe->n_state;
  fe->st.free_dofs = fe->n_free;
  *out = fe;
  fe = NULL;
done:
  mf_fe_destroy(&fe);
  return err;
}

void mf_fe_destroy(mf_fe **pfe) {
  if (!pfe || !*pfe) return;
  mf_fe *fe = *pfe;
  fe_mss_destroy(fe);
  fe_sparse_free(fe);
  mf_pattern_destroy(&fe->pattern);
  mf_mesh_destroy(&fe->mesh);
  mf_free(fe->en); mf_free(fe->emat); mf_free(fe->eseg); mf_free(fe->elem_full);
  fe_effects_destroy(fe);
  mf_free(fe->mat0); mf_free(fe->mat);
  mf_free(fe->gw); mf_free(fe->dN); mf_free(fe->t33);
  mf_free(fe->pidx); mf_free(fe->fix); mf_free(fe->presc); mf_free(fe->fmap); mf_free(fe->fdof);
  mf_free(fe->crease_a); mf_free(fe->crease_b); mf_free(fe->end_nodes);
  mf_free(fe->R); mf_free(fe->Rabs); mf_free(fe->Rt); mf_free(fe->xt); mf_free(fe->dx); mf_free(fe->rt);
  mf_free(fe);
  *pfe = NULL;
}

int mf_fe_n_creases(const mf_fe *fe) { return fe->n_creases; }
int mf_fe_has_force(const mf_fe *fe) { return fe->has_force; }
int mf_fe_n_state(const mf_fe *fe) { return fe->n_state; }
const mf_mesh *mf_fe_mesh(const mf_fe *fe) { return fe->mesh; }

void mf_fe_elements(const mf_fe *fe, int *n_elem, const int **conn, const int **mat, const int **seg) {
  *n_elem = fe->n_elem;
  *conn = fe->en;
  *mat = fe->emat;
  *seg = fe->eseg;
}

int mf_fe_material_get(const mf_fe *fe, int i, fe_material *out) {
  int err = 0;
  MF_CHECK(i >= 0 && i < fe->n_mat, MF_ERR_USAGE, "mf_fe_material_get: material %d of %d", i, fe->n_mat);
  *out = fe->mat[i];
  return err;
}
void mf_fe_get_stats(const mf_fe *fe, mf_fe_stats *s) { *s = fe->st; }

int mf_fe_free_dofs(const mf_fe *fe, int *idx) {
  if (idx) memcpy(idx, fe->fdof, (size_t)fe->n_free * sizeof *idx);
  return fe->n_free;
}

static int fe_get_param(const void *impl, const mf_param_ref *p, double *value) {
  const mf_fe *fe = impl;
  switch (p->base) {
  case MF_PARAM_E: *value = fe->E; return 0;
  case MF_PARAM_M: *value = fe->M0 * fe->Mscale; return 0;
  case MF_PARAM_G: *value = fe->g; return 0;
  default: return fe_effects_param((mf_fe *)(uintptr_t)fe, &p->effect, value, NULL);
  }
}

static int fe_set_param(void *impl, const mf_param_ref *p, double value) {
  mf_fe *fe = impl;
  switch (p->base) {
  case MF_PARAM_E:
    fe->E = value;
    scale_material(&fe->mat[0], &fe->mat0[0], value / fe->E0);
    return 0;
  case MF_PARAM_M:
    MF_CHECK(fe->M0 > 0, MF_ERR_INPUT, "parameter M: the pattern has no magnetic material");
    fe->Mscale = value / fe->M0;
    return 0;
  case MF_PARAM_G: fe->g = value; return 0;
  default: return fe_effects_param(fe, &p->effect, NULL, &value);
  }
}

/* ---------------------------------------------------------------- the engine's ops */

/* strips only; arc-length continuation with the energy method (fe_arc.c) */
static int fe_accepts(const mf_pattern *p, const mf_model_options *o, char *why, size_t n) {
  (void)o;
  if (mf_pattern_sheet(p)) {
    snprintf(why, n, "%s: a sheet pattern is solved by the sheet (bar-and-hinge) engine; --engine fe takes strips only",
             mf_pattern_source(p));
    return 0;
  }
  return 1;
}

/* as fe_accepts, without arc-length continuation: the staggered iteration between the field
 * problem and the mechanics converges to an equilibrium but has no consistent tangent in B */
static int fe_mss_accepts(const mf_pattern *p, const mf_model_options *o, char *why, size_t n) {
  if (!fe_accepts(p, o, why, n)) return 0;
  if (o->arc_length) {
    snprintf(why, n, "%s: the FE engine does not trace arc-length paths with --method mss (its staggered field/mechanics "
             "iteration has no consistent tangent in B); --method zeeman does", mf_pattern_source(p));
    return 0;
  }
  return 1;
}

static int fe_ops_create(const mf_model *m, void **impl) {
  mf_fe *fe = NULL;
  MF_CALL(mf_fe_create(m->pattern, &m->opt, m->mesh, &fe));
  *impl = fe;
  return 0;
}

static void fe_ops_destroy(void **impl) { mf_fe_destroy((mf_fe **)impl); }
static int fe_ops_solve(void *impl, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  return mf_fe_solve(impl, B, n, progress, ctx, out);
}
static int fe_ops_n_creases(const void *impl) { return mf_fe_n_creases(impl); }
static int fe_ops_n_state(const void *impl) { return mf_fe_n_state(impl); }
static int fe_ops_has_force(const void *impl) { return mf_fe_has_force(impl); }
static void fe_ops_set_spectra(void *impl, int on) { mf_fe_set_min_eig(impl, on); }
static int fe_ops_shape(const void *impl, const mf_result *r, int row, mf_shape *out) {
  return mf_fe_shape(impl, r, row, out);
}
static int fe_ops_fields(const void *impl, const mf_result *r, int row, mf_fe_fields *out) {
  return mf_fe_get_fields(impl, r, row, out);
}

#define FE_OPS_COMMON                                                                                    \
  .create = fe_ops_create, .destroy = fe_ops_destroy, .solve = fe_ops_solve,                              \
  .n_creases = fe_ops_n_creases, .n_state = fe_ops_n_state, .has_force = fe_ops_has_force,                \
  .get_param = fe_get_param, .set_param = fe_set_param, .set_spectra = fe_ops_set_spectra,                \
  .shape = fe_ops_shape, .fields = fe_ops_fields

/* the energy (Zeeman) method: a body couple, no air */
const mf_engine_ops mf_fe_ops = {
    .name = "fe",
    .label = "fe",
    .title = "FE",
    .accepts = fe_accepts,
    .effects = MF_EFFECT_BIT(MF_EFFECT_GRAVITY) | MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) |
               MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION),
    .always_on = MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) | MF_EFFECT_BIT(MF_EFFECT_PATCH_MAGNETIZATION),
    FE_OPS_COMMON,
};

/* the Maxwell-stress method in an air box (fe_mss.c); the patches' remanence is the field
 * problem's, so patch-magnetization is not among its effects */
const mf_engine_ops mf_fe_mss_ops = {
    .name = "fe-mss",
    .label = "fe --method mss",
    .title = "FE",
    .accepts = fe_mss_accepts,
    .effects = MF_EFFECT_BIT(MF_EFFECT_GRAVITY) | MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) |
               MF_EFFECT_BIT(MF_EFFECT_SELF_FIELD),
    .always_on = MF_EFFECT_BIT(MF_EFFECT_CREASE_STIFFNESS) | MF_EFFECT_BIT(MF_EFFECT_SELF_FIELD),
    FE_OPS_COMMON,
    .field_view = fe_mss_field_view,
    .field_stats = fe_mss_field_stats,
};

mf_fe *mf_model_fe(const mf_model *m) {
  mf_fe *fe = mf_model_impl(m, &mf_fe_ops);
  return fe ? fe : mf_model_impl(m, &mf_fe_mss_ops);
}

/* ---------------------------------------------------------------- observables */

/* Procrustes rotation of segment s at displacement x: theta = atan2(cross, dot) with
 * cross = int (X - Xc) x (x - xc), dot = int (X - Xc) . (x - xc), x = X + u; c: the reference
 * centroid Xc, for the gradient. Returns 0 when the segment has no elements. */
static int segment_procrustes(const mf_fe *fe, int s, const double *x, double *cross, double *dot, double c[2]) {
  double A = 0, X[2] = {0, 0}, U[2] = {0, 0}, XxU = 0, XdU = 0, XdX = 0;
  for (int e = 0; e < fe->n_elem; ++e) {
    if (fe->eseg[e] != s) continue;
    const int *n = fe->en + 6 * e;
    for (int q = 0; q < FE_NQ; ++q) {
      double N[6], dr[12], p[2] = {0, 0}, u[2] = {0, 0}, w = fe->gw[(size_t)e * FE_NQ + q];
      fe_p2_shape(fe_qp[q][0], fe_qp[q][1], N, dr);
      for (int a = 0; a < 6; ++a) {
        p[0] += N[a] * fe->X[2 * n[a]]; p[1] += N[a] * fe->X[2 * n[a] + 1];
        u[0] += N[a] * x[2 * n[a]];     u[1] += N[a] * x[2 * n[a] + 1];
      }
      A += w;
      X[0] += w * p[0]; X[1] += w * p[1]; U[0] += w * u[0]; U[1] += w * u[1];
      XxU += w * (p[0] * u[1] - p[1] * u[0]);
      XdU += w * (p[0] * u[0] + p[1] * u[1]);
      XdX += w * (p[0] * p[0] + p[1] * p[1]);
    }
  }
  if (!(A > 0)) return 0;
  *cross = XxU - (X[0] * U[1] - X[1] * U[0]) / A;
  *dot = (XdX - (X[0] * X[0] + X[1] * X[1]) / A) + XdU - (X[0] * U[0] + X[1] * U[1]) / A;
  c[0] = X[0] / A;
  c[1] = X[1] / A;
  return 1;
}

double fe_segment_rotation(const mf_fe *fe, int s, const double *x) {
  double cross, dot, c[2];
  if (!segment_procrustes(fe, s, x, &cross, &dot, c)) return 0.0;
  return atan2(cross, dot);
}

void fe_rotation_grad(const mf_fe *fe, int s, const double *x, double *g) {
  memset(g, 0, (size_t)fe->n_state * sizeof *g);
  if (s < 0) {                                                 /* angle = atan2(-dx, dy) of the end face */
    int b = fe->end_bot, t = fe->end_top;
    double dx = fe->X[2 * t] + x[2 * t] - fe->X[2 * b] - x[2 * b];
    double dy = fe->X[2 * t + 1] + x[2 * t + 1] - fe->X[2 * b + 1] - x[2 * b + 1], r2 = dx * dx + dy * dy;
    if (!(r2 > 0)) return;
    g[2 * t] = -dy / r2; g[2 * t + 1] = dx / r2;               /* d/d(dx) = -dy / r2, d/d(dy) = dx / r2 ... */
    g[2 * b] = dy / r2; g[2 * b + 1] = -dx / r2;               /* ... of atan2(-dx, dy) */
    return;
  }
  double cross, dot, c[2];
  if (!segment_procrustes(fe, s, x, &cross, &dot, c)) return;
  double r2 = cross * cross + dot * dot;
  if (!(r2 > 0)) return;
  for (int e = 0; e < fe->n_elem; ++e) {
    if (fe->eseg[e] != s) continue;
    const int *n = fe->en + 6 * e;
    for (int q = 0; q < FE_NQ; ++q) {
      double N[6], dr[12], p[2] = {0, 0}, w = fe->gw[(size_t)e * FE_NQ + q];
      fe_p2_shape(fe_qp[q][0], fe_qp[q][1], N, dr);
      for (int a = 0; a < 6; ++a) { p[0] += N[a] * fe->X[2 * n[a]]; p[1] += N[a] * fe->X[2 * n[a] + 1]; }
      double d0 = p[0] - c[0], d1 = p[1] - c[1];
      for (int a = 0; a < 6; ++a) {                            /* d theta = (dot d cross - cross d dot) / r2 */
        double wn = w * N[a] / r2;
        g[2 * n[a]] += wn * (dot * -d1 - cross * d0);
        g[2 * n[a] + 1] += wn * (dot * d0 - cross * d1);
      }
    }
  }
}

void fe_tip(const mf_fe *fe, const double *x, double tip[2], double *angle) {
  double s = fe->tip_s, N[3] = {0.5 * s * (s - 1.0), 0.5 * s * (s + 1.0), 1.0 - s * s};
  tip[0] = tip[1] = 0.0;
  for (int j = 0; j < 3; ++j) {
    int nd = fe->tip_e[j];
    tip[0] += N[j] * (fe->X[2 * nd] + x[2 * nd]);
    tip[1] += N[j] * (fe->X[2 * nd + 1] + x[2 * nd + 1]);
  }
  int b = fe->end_bot, t = fe->end_top;
  double dx = fe->X[2 * t] + x[2 * t] - fe->X[2 * b] - x[2 * b];
  double dy = fe->X[2 * t + 1] + x[2 * t + 1] - fe->X[2 * b + 1] - x[2 * b + 1];
  *angle = atan2(-dx, dy);                                                  /* rotation of the end face */
}

/* ---------------------------------------------------------------- structured meshes */

int mf_fe_rect_mesh(double L, double h, int nx, int ny, mf_mesh **out) {
  int err = 0;
  MF_CHECK(L > 0 && h > 0 && nx >= 1 && ny >= 1 && (long)nx * ny < 50000000L, MF_ERR_USAGE,
           "mf_fe_rect_mesh: L %g, h %g, %d x %d cells", L, h, nx, ny);
  int NX = 2 * nx + 1, NY = 2 * ny + 1, nn = NX * NY, ne = 2 * nx * ny, ned = 2 * ny;
  double *xy = NULL;
  int *type = NULL, *start = NULL, *node = NULL, *reg = NULL, *enode = NULL, *egrp = NULL;
  MF_MALLOC_GOTO(xy, 2 * nn, double);
  MF_MALLOC_GOTO(type, ne, int);
  MF_MALLOC_GOTO(start, ne + 1, int);
  MF_MALLOC_GOTO(node, 6 * ne, int);
  MF_MALLOC_GOTO(reg, ne, int);
  MF_MALLOC_GOTO(enode, 3 * ned, int);
  MF_MALLOC_GOTO(egrp, ned, int);
  for (int j = 0; j < NY; ++j)
    for (int i = 0; i < NX; ++i) {
      xy[2 * (j * NX + i)] = L * i / (NX - 1);
      xy[2 * (j * NX + i) + 1] = -0.5 * h + h * j / (NY - 1);
    }
#define ND(i, j) ((j) * NX + (i))
  int e = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      int I = 2 * i, J = 2 * j;
      int c00 = ND(I, J), c20 = ND(I + 2, J), c02 = ND(I, J + 2), c22 = ND(I + 2, J + 2);
      int t[2][6];
      if ((i + j) % 2 == 0) {                                               /* diagonal 00-22 */
        int a[6] = {c00, c20, c22, ND(I + 1, J), ND(I + 2, J + 1), ND(I + 1, J + 1)};
        int b[6] = {c00, c22, c02, ND(I + 1, J + 1), ND(I + 1, J + 2), ND(I, J + 1)};
        memcpy(t[0], a, sizeof a); memcpy(t[1], b, sizeof b);
      } else {                                                              /* diagonal 20-02 */
        int a[6] = {c00, c20, c02, ND(I + 1, J), ND(I + 1, J + 1), ND(I, J + 1)};
        int b[6] = {c20, c22, c02, ND(I + 2, J + 1), ND(I + 1, J + 2), ND(I + 1, J + 1)};
        memcpy(t[0], a, sizeof a); memcpy(t[1], b, sizeof b);
      }
      for (int k = 0; k < 2; ++k, ++e) {
        type[e] = MF_ELEM_TRI6;
        start[e] = 6 * e;
        memcpy(node + 6 * e, t[k], sizeof t[k]);
        reg[e] = 0;
      }
    }
  start[ne] = 6 * ne;
  for (int j = 0; j < ny; ++j) {
    int J = 2 * j;
    enode[3 * j] = ND(0, J); enode[3 * j + 1] = ND(0, J + 2); enode[3 * j + 2] = ND(0, J + 1); egrp[j] = 0;
    int k = ny + j;
    enode[3 * k] = ND(NX - 1, J); enode[3 * k + 1] = ND(NX - 1, J + 2); enode[3 * k + 2] = ND(NX - 1, J + 1); egrp[k] = 1;
  }
#undef ND
  const char *rname[1] = {"substrate"}, *gname[2] = {"clamp", "end"};
  mf_mesh_data d;
  memset(&d, 0, sizeof d);
  d.n_nodes = nn; d.xy = xy;
  d.n_elements = ne; d.elem_type = type; d.elem_start = start; d.elem_node = node; d.elem_region = reg;
  d.n_regions = 1; d.region_name = rname;
  d.n_edges = ned; d.edge_node = enode; d.edge_group = egrp;
  d.n_groups = 2; d.group_name = gname;
  err = mf_mesh_create(&d, out);
done:
  mf_free(xy); mf_free(type); mf_free(start); mf_free(node); mf_free(reg); mf_free(enode); mf_free(egrp);
  return err;
}

/* ---------------------------------------------------------------- test hooks */

void mf_fe_set_body_force(mf_fe *fe, mf_fe_body_fn fn, void *ctx) {
  fe->body = fn;
  fe->body_ctx = ctx;
}

int mf_fe_set_dirichlet(mf_fe *fe, const int *fixed, const double *values) {
  for (int i = 0; i < fe->n_state; ++i) {
    if (fe->fix[i] == FE_CLAMP && fe->pidx && i < 2 * fe->n_nodes && fe->fmap[i] < 0 && !fixed[i]) {
      /* unused nodes stay clamped */
      int nd = i / 2, used = 0;
      for (int e = 0; e < fe->n_elem && !used; ++e)
        for (int a = 0; a < 6; ++a) used |= fe->en[6 * e + a] == nd;
      if (!used) continue;
    }
    fe->fix[i] = fixed[i] ? FE_PRESCRIBED : FE_FREE;
    fe->presc[i] = fixed[i] ? values[i] : 0.0;
  }
  fe->n_free = 0;
  for (int i = 0; i < fe->n_state; ++i) fe->fmap[i] = fe->fix[i] == FE_FREE ? fe->n_free++ : -1;
  mf_free(fe->fdof);
  fe->fdof = mf_calloc((size_t)fe->n_free + 1, sizeof(int));
  MF_CHECK(fe->fdof != NULL, MF_ERR_MEMORY, "out of memory");
  for (int i = 0; i < fe->n_state; ++i)
    if (fe->fmap[i] >= 0) fe->fdof[fe->fmap[i]] = i;
  fe->st.free_dofs = fe->n_free;
  return fe_sparse_setup(fe);
}

void mf_fe_l2_error(const mf_fe *fe, const double *x, mf_fe_exact_fn fn, void *ctx, double *err, double *norm) {
  double e2 = 0.0, n2 = 0.0;
  for (int e = 0; e < fe->n_elem; ++e) {
    const int *n = fe->en + 6 * e;
    for (int q = 0; q < FE_NQ; ++q) {
      double N[6], dr[12], X[2] = {0, 0}, u[2] = {0, 0}, ue[2], w = fe->gw[(size_t)e * FE_NQ + q];
      fe_p2_shape(fe_qp[q][0], fe_qp[q][1], N, dr);
      for (int a = 0; a < 6; ++a) {
        X[0] += N[a] * fe->X[2 * n[a]]; X[1] += N[a] * fe->X[2 * n[a] + 1];
        u[0] += N[a] * x[2 * n[a]];     u[1] += N[a] * x[2 * n[a] + 1];
      }
      fn(ctx, X, ue);
      e2 += w * ((u[0] - ue[0]) * (u[0] - ue[0]) + (u[1] - ue[1]) * (u[1] - ue[1]));
      n2 += w * (ue[0] * ue[0] + ue[1] * ue[1]);
    }
  }
  *err = sqrt(e2);
  *norm = sqrt(n2);
}
