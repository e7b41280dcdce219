/* The 3D FE model of a crease-pattern sheet (docs/fe3d.md, "Sheets in 3D"): the sheet's wedge
 * mesh (pattern/mesh3d_sheet.c) with the panels and crease strips of the sheet's material (each
 * strip already at its own thickness in the geometry), the patches' materials magnetized along
 * their 3D directions, the supports of the sheet's <fix> elements, and the observables the
 * bar-and-hinge engine reports: each crease's fold angle and the vertices' positions.
 *
 * Fold angle of crease k (a -> b, face L on its left, R on its right): the signed dihedral
 * between the best-fit planes of the two panels (valley positive, the FOLD convention),
 *   rho = atan2((n_R x n_L) . e, n_L . n_R),
 * n the unit normals oriented towards the panels' top faces, e the current direction a -> b. A
 * valley fold turns the top faces towards each other: with e along x and L at +y lifted by rho
 * about e, n_L = (0, -sin rho, cos rho) and n_R = e_z, so (n_R x n_L) . e = sin rho.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"
#include "../mf_linalg.h"

#include "mf_sheet.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross3(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

int fe3d_sheet_read(mf_fe3d *fe, const mf_pattern *p) {
  int err = 0;
  const mf_sheet *sh = mf_pattern_sheet(p);
  const char *src = mf_pattern_source(p);
  MF_CHECK_GOTO(sh != NULL, MF_ERR_INPUT, "%s: the pattern has no sheet", src);
  MF_CHECK_GOTO(mf_sheet_material(sh) >= 0, MF_ERR_INPUT, "%s: the sheet has no material", src);
  int np = mf_sheet_n_patches(sh);
  fe->n_mat = 1 + np;
  MF_MALLOC_GOTO(fe->mat, fe->n_mat, fe3d_material);
  MF_CALL_GOTO(fe3d_material_from(p, mf_sheet_material(sh), NULL, 3, &fe->mat[0]));
  for (int i = 0; i < np; ++i) {
    const mf_sheet_patch *q = mf_sheet_patch_get(sh, i);
    MF_CALL_GOTO(fe3d_material_from(p, q->material, q->magnetization, 3, &fe->mat[1 + i]));
  }
  const mf_field *f = mf_pattern_field(p);
  for (int c = 0; c < 3; ++c) fe->field_dir[c] = f->direction3[c];
  double g[3] = {0, 0, 0};
  mf_pattern_gravity3(p, g, NULL);
  for (int c = 0; c < 3; ++c) fe->gravity[c] = g[c];
  fe->g0 = fe->g = sqrt(dot3(g, g));
  fe->thickness = mf_sheet_thickness(sh);
  MF_CALL_GOTO(fe3d_params_init(fe, p, mf_sheet_material(sh)));
done:
  return err;
}

/* region r's material (0 panels and creases, i patch i), face (panel:<f>) and crease (crease:<k>, 0-based) */
static int region_parse(const char *name, int n_faces, int n_creases, int n_patches, int *mat, int *face, int *crease) {
  int i = 0;
  *mat = *face = *crease = -1;
  if (sscanf(name, "panel:%d", &i) == 1 && i >= 0 && i < n_faces) { *mat = 0; *face = i; }
  else if (sscanf(name, "crease:%d", &i) == 1 && i >= 1 && i <= n_creases) { *mat = 0; *crease = i - 1; }
  else if (sscanf(name, "mae:%d", &i) == 1 && i >= 1 && i <= n_patches) *mat = i;
  return *mat >= 0 ? 0 : -1;
}

int fe3d_sheet_regions(mf_fe3d *fe, const mf_pattern *p, const mf_mesh3d_data *v) {
  int err = 0;
  int *rm = NULL;
  const mf_sheet *sh = mf_pattern_sheet(p);
  fe->n_faces = mf_sheet_n_faces(sh);
  fe->n_cfac = mf_sheet_n_creases(sh);
  MF_MALLOC_GOTO(rm, 3 * (size_t)v->n_regions, int);
  for (int r = 0; r < v->n_regions; ++r)
    MF_CHECK_GOTO(region_parse(v->region_name[r], fe->n_faces, fe->n_cfac, fe->n_mat - 1, rm + 3 * r, rm + 3 * r + 1,
                               rm + 3 * r + 2) == 0,
                  MF_ERR_INPUT, "3D FE: mesh region \"%s\" is no panel, crease or patch of the sheet", v->region_name[r]);
  MF_MALLOC_GOTO(fe->ecrease, fe->n_elem, int);
  MF_MALLOC_GOTO(fe->eseg, fe->n_elem, int);                              /* a panel element's face, else -1 */
  for (int e = 0; e < fe->n_elem; ++e) {
    const int *q = rm + 3 * v->elem_region[e];
    fe->emat[e] = q[0];
    fe->eseg[e] = q[1];
    fe->ecrease[e] = q[2];
  }
done:
  mf_free(rm);
  return err;
}

/* the node nearest the reference point P [3] */
static int nearest_node(const mf_fe3d *fe, const double P[3]) {
  int best = 0;
  double d2 = INFINITY;
  for (int i = 0; i < fe->n_nodes; ++i) {
    const double *x = fe->X + 3 * i;
    double d[3] = {x[0] - P[0], x[1] - P[1], x[2] - P[2]}, s = dot3(d, d);
    if (s < d2) { d2 = s; best = i; }
  }
  return best;
}

/* the node of vertex v on the panels' mid-surface (z = t / 2; the crease slabs are centred there) */
static int vertex_node(const mf_fe3d *fe, const mf_sheet *sh, int v) {
  double xy[2], P[3];
  mf_sheet_vertex(sh, v, xy);
  P[0] = xy[0]; P[1] = xy[1]; P[2] = 0.5 * fe->thickness;
  return nearest_node(fe, P);
}

/* every node of the group's faces fixed (QUAD9 or TRI6 in 9 slots) */
static int fix_group(mf_fe3d *fe, const mf_mesh3d_data *v, int g) {
  int n = 0;
  for (int f = 0; f < v->n_faces; ++f) {
    if (v->face_group[f] != g) continue;
    for (int j = 0; j < v->nodes_per_face; ++j) {
      int i = v->face_node[(size_t)v->nodes_per_face * f + j];
      if (i < 0) continue;
      for (int c = 0; c < 3; ++c) fe->fmap[3 * i + c] = -1;
      ++n;
    }
  }
  return n;
}

/* 1 when the fixed vertices (reference positions, in the plane) hold three points not on a line */
static int pins_hold(const mf_sheet *sh, const int *pin, int n) {
  double a[2], b[2], c[2], span = 0.0;
  if (n < 3) return 0;
  mf_sheet_vertex(sh, pin[0], a);
  for (int i = 1; i < n; ++i) {                             /* the farthest from the first, then the largest area */
    mf_sheet_vertex(sh, pin[i], c);
    span = fmax(span, hypot(c[0] - a[0], c[1] - a[1]));
  }
  for (int i = 1; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      mf_sheet_vertex(sh, pin[i], b);
      mf_sheet_vertex(sh, pin[j], c);
      double area2 = fabs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
      if (area2 > 1e-6 * span * span) return 1;
    }
  return 0;
}

int fe3d_sheet_supports(mf_fe3d *fe, const mf_pattern *p, const mf_mesh3d_data *v) {
  int err = 0, *pin = NULL;
  const mf_sheet *sh = mf_pattern_sheet(p);
  int nfix = mf_sheet_n_fixed_faces(sh), npin = mf_sheet_n_fixed_vertices(sh);
  for (int k = 0; k < nfix; ++k) {
    char name[64];
    snprintf(name, sizeof name, "fix:face:%d", mf_sheet_fixed_face(sh, k, NULL));
    int g = mf_mesh3d_find_group(fe->mesh, name);
    MF_CHECK_GOTO(g >= 0 && fix_group(fe, v, g) > 0, MF_ERR_INPUT, "3D FE: the mesh has no face group \"%s\"", name);
  }
  MF_MALLOC_GOTO(pin, npin > 0 ? npin : 1, int);
  for (int k = 0; k < npin; ++k) {                          /* a pin: the vertex's mid-surface node, held */
    pin[k] = mf_sheet_fixed_vertex(sh, k, NULL);
    int i = vertex_node(fe, sh, pin[k]);
    for (int c = 0; c < 3; ++c) fe->fmap[3 * i + c] = -1;
  }
  MF_CHECK_GOTO(nfix > 0 || pins_hold(sh, pin, npin), MF_ERR_INPUT,
                "%s: the sheet needs a <fix face=..> or three fixed vertices not on a line (it would float freely)",
                mf_pattern_source(p));
done:
  mf_free(pin);
  return err;
}

/* the nodes of each face's panel (CSR), from the panel elements (fe->eseg) */
static int panel_nodes(mf_fe3d *fe) {
  int err = 0, *mark = NULL, *fill = NULL, nf = fe->n_faces, nn = fe->nn;
  MF_MALLOC_GOTO(fe->panel_ptr, (size_t)nf + 1, int);
  memset(fe->panel_ptr, 0, ((size_t)nf + 1) * sizeof *fe->panel_ptr);
  MF_MALLOC_GOTO(mark, fe->n_nodes, int);
  for (int pass = 0; pass < 2; ++pass) {                    /* count, then fill */
    for (int i = 0; i < fe->n_nodes; ++i) mark[i] = -1;
    if (pass == 1) {
      for (int f = 0; f < nf; ++f) fe->panel_ptr[f + 1] += fe->panel_ptr[f];
      MF_MALLOC_GOTO(fe->panel_node, fe->panel_ptr[nf] > 0 ? fe->panel_ptr[nf] : 1, int);
      MF_MALLOC_GOTO(fill, nf > 0 ? nf : 1, int);
      memcpy(fill, fe->panel_ptr, (size_t)nf * sizeof *fill);
    }
    for (int e = 0; e < fe->n_elem; ++e) {
      int f = fe->eseg[e];
      if (f < 0) continue;
      for (int a = 0; a < nn; ++a) {
        int i = fe->en[(size_t)nn * e + a];
        if (mark[i] == f) continue;
        mark[i] = f;
        if (pass == 0) fe->panel_ptr[f + 1]++;
        else fe->panel_node[fill[f]++] = i;
      }
    }
  }
done:
  mf_free(fill);
  mf_free(mark);
  return err;
}

int fe3d_sheet_observables(mf_fe3d *fe, const mf_pattern *p, const mf_mesh3d_data *v) {
  int err = 0;
  const mf_sheet *sh = mf_pattern_sheet(p);
  (void)v;
  MF_CALL_GOTO(panel_nodes(fe));
  for (int f = 0; f < fe->n_faces; ++f)
    MF_CHECK_GOTO(fe->panel_ptr[f + 1] - fe->panel_ptr[f] >= 3, MF_ERR_INPUT, "3D FE: face %d of the sheet has no panel",
                  f);
  fe->n_creases = mf_sheet_n_creases(sh);
  MF_MALLOC_GOTO(fe->crease_face, 2 * (size_t)(fe->n_creases > 0 ? fe->n_creases : 1), int);
  MF_MALLOC_GOTO(fe->crease_vert, 2 * (size_t)(fe->n_creases > 0 ? fe->n_creases : 1), int);
  for (int k = 0; k < fe->n_creases; ++k) {
    int e = mf_sheet_crease_edge(sh, k + 1);
    const mf_sheet_edge *ed = mf_sheet_edge_get(sh, e);
    MF_CALL_GOTO(mf_sheet_edge_faces(sh, e, &fe->crease_face[2 * k], &fe->crease_face[2 * k + 1]));
    fe->crease_vert[2 * k] = ed->v[0];
    fe->crease_vert[2 * k + 1] = ed->v[1];
  }
  fe->n_vert = mf_sheet_n_vertices(sh);
  MF_MALLOC_GOTO(fe->vert_node, fe->n_vert > 0 ? fe->n_vert : 1, int);
  for (int i = 0; i < fe->n_vert; ++i) fe->vert_node[i] = vertex_node(fe, sh, i);
done:
  return err;
}

void fe3d_sheet_destroy(mf_fe3d *fe) {
  mf_free(fe->panel_ptr); mf_free(fe->panel_node);
  mf_free(fe->crease_face); mf_free(fe->crease_vert); mf_free(fe->vert_node);
  fe->panel_ptr = fe->panel_node = fe->crease_face = fe->crease_vert = fe->vert_node = NULL;
}

/* The unit normal n [3] of face f's best-fit plane at u: the eigenvector of the smallest
 * eigenvalue of the nodes' scatter matrix (the cross product of two rows of C - lambda I, the
 * longest of the three), turned towards the panel's top (the mean of its upper nodes minus the
 * mean of its lower ones, by reference z against t / 2). */
static void panel_normal(const mf_fe3d *fe, int f, const double *u, double n[3]) {
  double c[3] = {0, 0, 0}, up[3] = {0, 0, 0}, C[9] = {0}, w[3], A[9];
  int n0 = fe->panel_ptr[f], n1 = fe->panel_ptr[f + 1], m = n1 - n0;
  for (int j = n0; j < n1; ++j) {
    int i = fe->panel_node[j];
    double zr = fe->X[3 * i + 2] - 0.5 * fe->thickness;
    for (int k = 0; k < 3; ++k) {
      double x = fe->X[3 * i + k] + u[3 * i + k];
      c[k] += x / m;
      up[k] += zr > 0 ? x : zr < 0 ? -x : 0.0;
    }
  }
  for (int j = n0; j < n1; ++j) {
    int i = fe->panel_node[j];
    double d[3];
    for (int k = 0; k < 3; ++k) d[k] = fe->X[3 * i + k] + u[3 * i + k] - c[k];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) C[3 * a + b] += d[a] * d[b];
  }
  memcpy(A, C, sizeof A);
  mf_sym_eigen(3, A, w);
  for (int a = 0; a < 3; ++a) C[4 * a] -= w[0];
  double best = -1.0;
  for (int r = 0; r < 3; ++r) {
    double t[3];
    cross3(C + 3 * r, C + 3 * ((r + 1) % 3), t);
    double s = dot3(t, t);
    if (s > best) { best = s; memcpy(n, t, sizeof t); }
  }
  double s = sqrt(dot3(n, n)) * (dot3(n, up) < 0 ? -1.0 : 1.0);
  for (int k = 0; k < 3; ++k) n[k] /= s;
}

void fe3d_sheet_fold(const mf_fe3d *fe, const double *u, double *fold) {
  for (int k = 0; k < fe->n_creases; ++k) {
    int L = fe->crease_face[2 * k], R = fe->crease_face[2 * k + 1];
    if (L < 0 || R < 0) { fold[k] = NAN; continue; }
    double nL[3], nR[3], e[3], t[3];
    panel_normal(fe, L, u, nL);
    panel_normal(fe, R, u, nR);
    int a = fe->vert_node[fe->crease_vert[2 * k]], b = fe->vert_node[fe->crease_vert[2 * k + 1]];
    for (int c = 0; c < 3; ++c) e[c] = fe->X[3 * b + c] + u[3 * b + c] - fe->X[3 * a + c] - u[3 * a + c];
    cross3(nR, nL, t);
    fold[k] = atan2(dot3(t, e) / sqrt(dot3(e, e)), dot3(nL, nR));
  }
}

void fe3d_sheet_vertices(const mf_fe3d *fe, const double *u, double *xyz) {
  for (int v = 0; v < fe->n_vert; ++v) {
    for (int c = 0; c < 3; ++c) xyz[3 * v + c] = fe->X[3 * fe->vert_node[v] + c] + u[3 * fe->vert_node[v] + c];
    xyz[3 * v + 2] -= 0.5 * fe->thickness;               /* the flat sheet's mid-surface at z = 0, as the bar-and-hinge engine's */
  }
}
