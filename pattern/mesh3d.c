/* 3D meshes of strip patterns (mf_mesh3d.h): the substrate and the patches as OpenCASCADE
 * boxes, fragmented (shared faces become one, so the mesh conforms across every interface),
 * meshed by gmsh in tetrahedra of one size, h = thinnest layer / layers, in a child process
 * (mesh_isolate.c).
 *
 * Classification after fragmentation, from the CAD entities' bounding boxes (the boxes are
 * axis-aligned): a volume is the substrate when its centre lies in 0 < y < thickness, else
 * the patch whose box holds its centre; a surface bounding two volumes is an interface; one
 * bounding one volume is on the outside ("surface"), and the substrate's planes x = 0 and
 * x = length are "clamp" and "end".
 *
 * With an air box (options.air > 0) the box is one more OpenCASCADE box in the fragmentation:
 * the volume reaching outside the structure's bounding box is the air; a surface between the air
 * and the structure is "surface" (and "clamp" / "end" as above), one bounding the air alone is
 * "box". Sizes: gmsh Box fields, one per structure box, h inside and h + grading d at distance d
 * outside (a linear transition layer of thickness (h_max - h) / grading), their minimum the
 * background field: d to the nearest box is the distance to the structure.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mesh_internal.h"
#include "gmsh_dl.h"
#include "mf_mesh3d.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- the container */

void mf_mesh3d_options_default(mf_mesh3d_options *o) {
  memset(o, 0, sizeof *o);
  o->order = 2;
}

void mf_mesh3d_destroy(mf_mesh3d **pm) {
  if (!pm || !*pm) return;
  mf_mesh3d *m = *pm;
  mf_free(m->xyz);
  mf_free(m->elem_node);
  mf_free(m->elem_region);
  mf_free(m->face_node);
  mf_free(m->face_group);
  for (int i = 0; m->region_name && i < m->n_regions; ++i) mf_free(m->region_name[i]);
  for (int i = 0; m->group_name && i < m->n_groups; ++i) mf_free(m->group_name[i]);
  mf_free(m->region_name);
  mf_free(m->group_name);
  mf_free(m);
  *pm = NULL;
}

void mf_mesh3d_view(const mf_mesh3d *m, mf_mesh3d_data *v) {
  memset(v, 0, sizeof *v);
  v->n_nodes = m->n_nodes;
  v->xyz = m->xyz;
  v->type = m->type;
  v->nodes_per_element = m->npe;
  v->n_elements = m->n_elements;
  v->elem_node = m->elem_node;
  v->elem_region = m->elem_region;
  v->n_regions = m->n_regions;
  v->region_name = (const char *const *)m->region_name;
  v->nodes_per_face = m->npf;
  v->n_faces = m->n_faces;
  v->face_node = m->face_node;
  v->face_group = m->face_group;
  v->n_groups = m->n_groups;
  v->group_name = (const char *const *)m->group_name;
}

static int find_name(char *const *names, int n, const char *name) {
  for (int i = 0; name && i < n; ++i)
    if (strcmp(names[i], name) == 0) return i;
  return -1;
}

int mf_mesh3d_find_region(const mf_mesh3d *m, const char *name) { return find_name(m->region_name, m->n_regions, name); }
int mf_mesh3d_find_group(const mf_mesh3d *m, const char *name) { return find_name(m->group_name, m->n_groups, name); }

static int copy_names(char ***dst, const char *const *src, int n) {
  *dst = (char **)mf_calloc((size_t)n + 1, sizeof **dst);
  if (!*dst) return MF_ERR_MEMORY;
  for (int i = 0; i < n; ++i)
    if (!((*dst)[i] = mf_strdup(src[i] ? src[i] : ""))) return MF_ERR_MEMORY;
  return 0;
}

/* every index of d in range, names unique */
static int check_data(const mf_mesh3d_data *d) {
  MF_CHECK((d->type == MF_ELEM3_TET4 && d->nodes_per_element == 4 && d->nodes_per_face == 3) ||
               (d->type == MF_ELEM3_TET10 && d->nodes_per_element == 10 && d->nodes_per_face == 6) ||
               (d->type == MF_ELEM3_WEDGE18 && d->nodes_per_element == 18 && d->nodes_per_face == 9),
           MF_ERR_INPUT, "mesh3d: element type %d with %d nodes and %d per face", d->type, d->nodes_per_element,
           d->nodes_per_face);
  MF_CHECK(d->n_nodes >= 0 && d->n_elements >= 0 && d->n_faces >= 0 && d->n_regions >= 0 && d->n_groups >= 0,
           MF_ERR_INPUT, "mesh3d: negative counts");
  for (long k = 0; k < (long)d->n_elements * d->nodes_per_element; ++k)
    MF_CHECK(d->elem_node[k] >= 0 && d->elem_node[k] < d->n_nodes, MF_ERR_INPUT, "mesh3d: element %ld: node %d of %d",
             k / d->nodes_per_element, d->elem_node[k], d->n_nodes);
  for (int e = 0; e < d->n_elements; ++e)
    MF_CHECK(d->elem_region[e] >= 0 && d->elem_region[e] < d->n_regions, MF_ERR_INPUT, "mesh3d: element %d: region %d",
             e, d->elem_region[e]);
  for (long k = 0; k < (long)d->n_faces * d->nodes_per_face; ++k) {
    int slot = (int)(k % d->nodes_per_face), tri6 = d->type == MF_ELEM3_WEDGE18 && d->face_node[k - slot + 6] < 0;
    if (tri6 && slot >= 6) {                                         /* a TRI6 in a QUAD9's slots */
      MF_CHECK(d->face_node[k] == -1, MF_ERR_INPUT, "mesh3d: face %ld: slot %d of a triangle is %d, not -1",
               k / d->nodes_per_face, slot, d->face_node[k]);
      continue;
    }
    MF_CHECK(d->face_node[k] >= 0 && d->face_node[k] < d->n_nodes, MF_ERR_INPUT, "mesh3d: face %ld: node %d",
             k / d->nodes_per_face, d->face_node[k]);
  }
  for (int f = 0; f < d->n_faces; ++f)
    MF_CHECK(d->face_group[f] >= 0 && d->face_group[f] < d->n_groups, MF_ERR_INPUT, "mesh3d: face %d: group %d", f,
             d->face_group[f]);
  for (int i = 0; i < d->n_regions; ++i)
    for (int j = 0; j < i; ++j) MF_CHECK(strcmp(d->region_name[i], d->region_name[j]) != 0, MF_ERR_INPUT, "mesh3d: region %s twice", d->region_name[i]);
  for (int i = 0; i < d->n_groups; ++i)
    for (int j = 0; j < i; ++j) MF_CHECK(strcmp(d->group_name[i], d->group_name[j]) != 0, MF_ERR_INPUT, "mesh3d: group %s twice", d->group_name[i]);
  return 0;
}

int mf_mesh3d_create(const mf_mesh3d_data *d, mf_mesh3d **out) {
  int err = 0;
  mf_mesh3d *m = NULL;
  MF_CHECK(d && out, MF_ERR_USAGE, "mf_mesh3d_create: NULL argument");
  *out = NULL;
  MF_CALL(check_data(d));
  MF_MALLOC_GOTO(m, 1, mf_mesh3d);
  m->type = d->type;
  m->npe = d->nodes_per_element;
  m->npf = d->nodes_per_face;
  m->n_nodes = d->n_nodes;
  m->n_elements = d->n_elements;
  m->n_faces = d->n_faces;
  m->n_regions = d->n_regions;
  m->n_groups = d->n_groups;
  MF_MALLOC_GOTO(m->xyz, 3 * (size_t)d->n_nodes, double);
  MF_MALLOC_GOTO(m->elem_node, (size_t)d->n_elements * (size_t)m->npe, int);
  MF_MALLOC_GOTO(m->elem_region, d->n_elements, int);
  MF_MALLOC_GOTO(m->face_node, (size_t)d->n_faces * (size_t)m->npf, int);
  MF_MALLOC_GOTO(m->face_group, d->n_faces, int);
  memcpy(m->xyz, d->xyz, 3 * (size_t)d->n_nodes * sizeof *m->xyz);
  memcpy(m->elem_node, d->elem_node, (size_t)d->n_elements * (size_t)m->npe * sizeof(int));
  memcpy(m->elem_region, d->elem_region, (size_t)d->n_elements * sizeof(int));
  memcpy(m->face_node, d->face_node, (size_t)d->n_faces * (size_t)m->npf * sizeof(int));
  memcpy(m->face_group, d->face_group, (size_t)d->n_faces * sizeof(int));
  MF_CHECK_GOTO(copy_names(&m->region_name, d->region_name, d->n_regions) == 0, MF_ERR_MEMORY, "mesh3d: out of memory");
  MF_CHECK_GOTO(copy_names(&m->group_name, d->group_name, d->n_groups) == 0, MF_ERR_MEMORY, "mesh3d: out of memory");
  *out = m;
  m = NULL;
done:
  mf_mesh3d_destroy(&m);
  return err;
}

/* ---------------------------------------------------------------- the boxes */

/* A box: x0, y0, z0, x1, y1, z1 (m) and its region (0 substrate, 1 + i patch i). */
typedef struct { double b[6]; int region; } box_t;

static const char *src_of3(const mf_pattern *p) { return mf_pattern_source(p) ? mf_pattern_source(p) : "pattern"; }

/* the substrate and the patches as boxes [1 + n_patches]; the patches on a face must not overlap */
static int make_boxes(const mf_pattern *p, box_t *bx, double *thinnest) {
  const mf_strip *st = mf_pattern_strip(p);
  double L = st->length, h = st->thickness, w = st->width, tol = 1e-9 * L;
  int np = mf_pattern_n_patches(p);
  MF_CHECK(L > 0 && h > 0 && w > 0, MF_ERR_INPUT, "%s:%d: <strip> length %g mm, thickness %g mm and width %g mm must be "
           "positive for a 3D mesh", src_of3(p), st->line, L * 1e3, h * 1e3, w * 1e3);
  bx[0] = (box_t){{0, 0, -0.5 * w, L, h, 0.5 * w}, 0};
  *thinnest = h;
  for (int i = 0; i < np; ++i) {
    const mf_patch *q = mf_pattern_patch(p, i);
    MF_CHECK(q->length > tol && q->thickness > tol && q->at >= -tol && q->at + q->length <= L + tol, MF_ERR_INPUT,
             "%s:%d: <patch> %d (at %g mm, length %g mm, thickness %g mm) must lie on the strip with a positive size",
             src_of3(p), q->line, i + 1, q->at * 1e3, q->length * 1e3, q->thickness * 1e3);
    double y0 = q->face == MF_FACE_TOP ? h : -q->thickness;
    bx[1 + i] = (box_t){{fmax(q->at, 0.0), y0, -0.5 * w, fmin(q->at + q->length, L), y0 + q->thickness, 0.5 * w}, 1 + i};
    *thinnest = fmin(*thinnest, q->thickness);
    for (int j = 0; j < i; ++j) {
      const mf_patch *r = mf_pattern_patch(p, j);
      MF_CHECK(r->face != q->face || r->at + r->length <= q->at + tol || q->at + q->length <= r->at + tol, MF_ERR_INPUT,
               "%s:%d: <patch> %d overlaps patch %d on the same face", src_of3(p), q->line, i + 1, j + 1);
    }
  }
  return 0;
}

/* ---------------------------------------------------------------- gmsh */

static const mf_gmsh_api *g3_;
#define G3(name) g3_->name

#define G3_OK(call)                                                                                       \
  do {                                                                                                    \
    int ierr_ = 0;                                                                                        \
    call;                                                                                                 \
    if (ierr_) G3_FAIL_GOTO(#call);                                                                       \
  } while (0)
#define IERR3 (&ierr_)
#define G3_FAIL_GOTO(what)                                                                                \
  do {                                                                                                    \
    char why_[1024];                                                                                      \
    MF_FAIL_GOTO(MF_ERR_INTERNAL, "gmsh failed in %.60s: %s", (what), mf_gmsh_last_error(g3_, why_, sizeof why_));         \
  } while (0)


/* What one meshing run holds; job3_done frees it. */
typedef struct {
  const mf_pattern *p;
  mf_mesh3d_options o;
  box_t *bx;
  int nbox;                              /* the structure's boxes, then the air box if any */
  int nstruct;                           /* 1 + patches */
  int air;                               /* the air region (nstruct), -1: no air */
  double slo[3], shi[3];                 /* m: the structure's bounding box */
  double h, thinnest, h_air;             /* m: sizes in the structure, largest in the air */
  int *vol_tag, *vol_region, nvol;       /* gmsh volumes and their regions */
  int *srf_tag, *srf_group0, *srf_group1, nsrf;  /* surfaces and up to two groups each (-1) */
  size_t *ntags, n_ntags, ncoord;
  double *coord;                         /* gmsh's nodes (mm) */
  int *node_of;                          /* gmsh node tag -> node index */
  size_t max_tag;
  /* the mesh being made */
  int *en, *er, ne, cap_e;
  int *fn, *fg, nf, cap_f;
  char **gname;
  int ng;
} job3;

#define MM 1e3   /* gmsh works in mm */

static void job3_free(job3 *j) {
  if (j->ntags) G3(Free)(j->ntags);
  if (j->coord) G3(Free)(j->coord);
  mf_free(j->vol_tag); mf_free(j->vol_region); mf_free(j->srf_tag); mf_free(j->srf_group0); mf_free(j->srf_group1);
  mf_free(j->node_of); mf_free(j->en); mf_free(j->er); mf_free(j->fn); mf_free(j->fg);
  for (int i = 0; i < j->ng; ++i) mf_free(j->gname[i]);
  mf_free(j->gname);
}

/* the index of group `name', added when new */
static int group_of(job3 *j, const char *name, int *g) {
  for (int i = 0; i < j->ng; ++i)
    if (strcmp(j->gname[i], name) == 0) { *g = i; return 0; }
  char **ng = (char **)mf_realloc(j->gname, (size_t)(j->ng + 1) * sizeof *ng);
  MF_CHECK(ng != NULL, MF_ERR_MEMORY, "mesh3d: out of memory");
  j->gname = ng;
  MF_CHECK((j->gname[j->ng] = mf_strdup(name)) != NULL, MF_ERR_MEMORY, "mesh3d: out of memory");
  *g = j->ng++;
  return 0;
}

/* the boxes into OpenCASCADE, fragmented into conforming volumes */
static int g3_geometry(job3 *j) {
  int err = 0, *obj = NULL, *tool = NULL, *out = NULL, **map = NULL;
  size_t nout = 0, *map_n = NULL, map_nn = 0;
  MF_MALLOC_GOTO(obj, 2, int);
  MF_MALLOC_GOTO(tool, 2 * (size_t)j->nbox, int);
  for (int i = 0; i < j->nbox; ++i) {
    const double *b = j->bx[i].b;
    int tag;
    G3_OK(tag = G3(ModelOccAddBox)(b[0] * MM, b[1] * MM, b[2] * MM, (b[3] - b[0]) * MM, (b[4] - b[1]) * MM,
                                   (b[5] - b[2]) * MM, -1, IERR3));
    if (i == 0) { obj[0] = 3; obj[1] = tag; }
    else { tool[2 * (i - 1)] = 3; tool[2 * (i - 1) + 1] = tag; }
  }
  if (j->nbox > 1)
    G3_OK(G3(ModelOccFragment)(obj, 2, tool, 2 * (size_t)(j->nbox - 1), &out, &nout, &map, &map_n, &map_nn, -1, 1, 1,
                               IERR3));
  G3_OK(G3(ModelOccSynchronize)(IERR3));
done:
  if (out) G3(Free)(out);
  for (size_t k = 0; map && k < map_nn; ++k) G3(Free)(map[k]);
  if (map) G3(Free)(map);
  if (map_n) G3(Free)(map_n);
  mf_free(obj);
  mf_free(tool);
  return err;
}

/* whether the CAD bounding box lo, hi (mm) reaches outside the structure's */
static int reaches_out(const job3 *j, const double *lo, const double *hi) {
  const double tol = 1e-6 * (j->shi[0] - j->slo[0]);
  for (int k = 0; k < 3; ++k)
    if (lo[k] / MM < j->slo[k] - tol || hi[k] / MM > j->shi[k] + tol) return 1;
  return 0;
}

/* each volume's region: the air if it reaches outside the structure, else the box holding its centre */
static int g3_volumes(job3 *j) {
  int err = 0, *dt = NULL;
  size_t n = 0;
  G3_OK(G3(ModelGetEntities)(&dt, &n, 3, IERR3));
  j->nvol = (int)(n / 2);
  MF_MALLOC_GOTO(j->vol_tag, j->nvol, int);
  MF_MALLOC_GOTO(j->vol_region, j->nvol, int);
  for (int v = 0; v < j->nvol; ++v) {
    double lo[3], hi[3];
    j->vol_tag[v] = dt[2 * v + 1];
    G3_OK(G3(ModelGetBoundingBox)(3, dt[2 * v + 1], &lo[0], &lo[1], &lo[2], &hi[0], &hi[1], &hi[2], IERR3));
    double c[3] = {0.5 * (lo[0] + hi[0]) / MM, 0.5 * (lo[1] + hi[1]) / MM, 0.5 * (lo[2] + hi[2]) / MM};
    j->vol_region[v] = -1;
    if (j->air >= 0 && reaches_out(j, lo, hi)) j->vol_region[v] = j->air;
    for (int i = 0; i < j->nstruct && j->vol_region[v] < 0; ++i) {
      const double *b = j->bx[i].b;
      if (c[0] > b[0] && c[0] < b[3] && c[1] > b[1] && c[1] < b[4] && c[2] > b[2] && c[2] < b[5]) j->vol_region[v] = j->bx[i].region;
    }
    MF_CHECK_GOTO(j->vol_region[v] >= 0, MF_ERR_INTERNAL, "mesh3d: gmsh volume %d (centre %g, %g, %g mm) in no box",
                  dt[2 * v + 1], c[0] * MM, c[1] * MM, c[2] * MM);
  }
done:
  if (dt) G3(Free)(dt);
  return err;
}

static int region_of_volume(const job3 *j, int tag) {
  for (int v = 0; v < j->nvol; ++v)
    if (j->vol_tag[v] == tag) return j->vol_region[v];
  return -1;
}

/* "surface", and "clamp" / "end" for the substrate's planes x = 0 and x = L, of surface tag
 * bounding the structure's volume vol */
static int outer_groups(job3 *j, int tag, int vol, int *g0, int *g1) {
  int err = 0;
  const double L = j->bx[0].b[3], tol = 1e-6 * L * MM;
  double lo[3], hi[3];
  MF_CALL_GOTO(group_of(j, "surface", g0));
  G3_OK(G3(ModelGetBoundingBox)(2, tag, &lo[0], &lo[1], &lo[2], &hi[0], &hi[1], &hi[2], IERR3));
  int sub = region_of_volume(j, vol) == 0, plane_x = hi[0] - lo[0] < tol;
  if (sub && plane_x && fabs(lo[0]) < tol) MF_CALL_GOTO(group_of(j, "clamp", g1));
  if (sub && plane_x && fabs(lo[0] - L * MM) < tol) MF_CALL_GOTO(group_of(j, "end", g1));
done:
  return err;
}

/* each surface's groups: interfaces (two structure volumes), the outside (one structure volume,
 * or with air the structure and the air), clamp and end, the air box's faces (the air alone) */
static int g3_surfaces(job3 *j) {
  int err = 0, *dt = NULL, *up = NULL, *down = NULL;
  size_t n = 0, nu = 0, nd = 0;
  char name[48];
  G3_OK(G3(ModelGetEntities)(&dt, &n, 2, IERR3));
  j->nsrf = (int)(n / 2);
  MF_MALLOC_GOTO(j->srf_tag, j->nsrf, int);
  MF_MALLOC_GOTO(j->srf_group0, j->nsrf, int);
  MF_MALLOC_GOTO(j->srf_group1, j->nsrf, int);
  for (int s = 0; s < j->nsrf; ++s) {
    int tag = dt[2 * s + 1], g0 = -1, g1 = -1;
    j->srf_tag[s] = tag;
    G3_OK(G3(ModelGetAdjacencies)(2, tag, &up, &nu, &down, &nd, IERR3));
    int ra = nu > 0 ? region_of_volume(j, up[0]) : -1, rb = nu > 1 ? region_of_volume(j, up[1]) : -1;
    int air_a = j->air >= 0 && ra == j->air, air_b = j->air >= 0 && rb == j->air;
    if (nu == 2 && (air_a || air_b)) {   /* the structure's outside, bounding the air */
      MF_CHECK_GOTO(!(air_a && air_b), MF_ERR_INTERNAL, "mesh3d: gmsh surface %d between two air volumes", tag);
      MF_CALL_GOTO(outer_groups(j, tag, air_a ? up[1] : up[0], &g0, &g1));
    } else if (nu == 2) {   /* an interface: named after the patch (a patch meets the substrate only) */
      int patch = ra > 0 ? ra : rb;
      if (ra > 0 && rb > 0) snprintf(name, sizeof name, "interface:%d-%d", ra < rb ? ra : rb, ra < rb ? rb : ra);
      else snprintf(name, sizeof name, "interface:%d", patch);
      MF_CALL_GOTO(group_of(j, name, &g0));
    } else if (nu == 1 && air_a) {
      MF_CALL_GOTO(group_of(j, "box", &g0));
    } else if (nu == 1) {
      MF_CALL_GOTO(outer_groups(j, tag, up[0], &g0, &g1));
    }
    j->srf_group0[s] = g0;
    j->srf_group1[s] = g1;
    if (up) { G3(Free)(up); up = NULL; }
    if (down) { G3(Free)(down); down = NULL; }
  }
done:
  if (dt) G3(Free)(dt);
  if (up) G3(Free)(up);
  if (down) G3(Free)(down);
  return err;
}

/* the air's size field: per structure box, h inside and h + grading d at distance d outside,
 * up to h_air; their minimum */
static int g3_size_fields(job3 *j) {
  int err = 0, fm;
  double *fl = NULL;
  const double h = j->h * MM, hmax = j->h_air * MM;
  static const char *lo[3] = {"XMin", "YMin", "ZMin"}, *hi[3] = {"XMax", "YMax", "ZMax"};
  MF_MALLOC_GOTO(fl, j->nstruct, double);
  for (int i = 0; i < j->nstruct; ++i) {
    int fb;
    G3_OK(fb = G3(ModelMeshFieldAdd)("Box", -1, IERR3));
    G3_OK(G3(ModelMeshFieldSetNumber)(fb, "VIn", h, IERR3));
    G3_OK(G3(ModelMeshFieldSetNumber)(fb, "VOut", hmax, IERR3));
    G3_OK(G3(ModelMeshFieldSetNumber)(fb, "Thickness", (hmax - h) / j->o.air_grading, IERR3));   /* VIn .. VOut over it */
    for (int k = 0; k < 3; ++k) {
      G3_OK(G3(ModelMeshFieldSetNumber)(fb, lo[k], j->bx[i].b[k] * MM, IERR3));
      G3_OK(G3(ModelMeshFieldSetNumber)(fb, hi[k], j->bx[i].b[3 + k] * MM, IERR3));
    }
    fl[i] = fb;
  }
  G3_OK(fm = G3(ModelMeshFieldAdd)("Min", -1, IERR3));
  G3_OK(G3(ModelMeshFieldSetNumbers)(fm, "FieldsList", fl, (size_t)j->nstruct, IERR3));
  G3_OK(G3(ModelMeshFieldSetAsBackgroundMesh)(fm, IERR3));
done:
  mf_free(fl);
  return err;
}

/* gmsh's options and the mesh */
static int g3_generate(job3 *j) {
  int err = 0;
  if (j->air >= 0) MF_CALL_GOTO(g3_size_fields(j));
  G3_OK(G3(OptionSetNumber)("Mesh.MeshSizeMin", j->h * MM, IERR3));
  G3_OK(G3(OptionSetNumber)("Mesh.MeshSizeMax", (j->air >= 0 ? j->h_air : j->h) * MM, IERR3));
  G3_OK(G3(OptionSetNumber)("Mesh.MeshSizeFromPoints", 0, IERR3));
  G3_OK(G3(OptionSetNumber)("Mesh.MeshSizeFromCurvature", 0, IERR3));
  G3_OK(G3(OptionSetNumber)("Mesh.MeshSizeExtendFromBoundary", 0, IERR3));
  G3_OK(G3(OptionSetNumber)("Mesh.Algorithm3D", 1, IERR3));   /* Delaunay */
  G3_OK(G3(OptionSetNumber)("Mesh.Optimize", 1, IERR3));
  G3_OK(G3(OptionSetNumber)("Mesh.SecondOrderLinear", 1, IERR3));   /* straight edges: midside nodes at midpoints */
  G3_OK(G3(ModelMeshGenerate)(3, IERR3));
  if (j->o.order == 2) G3_OK(G3(ModelMeshSetOrder)(2, IERR3));
done:
  return err;
}

/* gmsh's nodes, and the map from their tags */
static int g3_nodes(job3 *j) {
  return mf_gmsh_nodes(g3_, "mesh3d", &j->ntags, &j->n_ntags, &j->coord, &j->ncoord, &j->node_of, &j->max_tag);
}

/* nodes of gmsh element type `type' in entity (dim, tag) appended to (*nodes, *regions) */
static int g3_collect(job3 *j, int type, int npe, int tag, int value, int **nodes, int **vals, int *n, int *cap) {
  return mf_gmsh_collect(g3_, "mesh3d", j->node_of, j->max_tag, type, npe, tag, value, nodes, vals, n, cap);
}

/* the tetrahedra of every volume and the triangles of every grouped surface */
static int g3_elements(job3 *j) {
  int err = 0;
  int tet = j->o.order == 2 ? 11 : 4, tri = j->o.order == 2 ? 9 : 2, npe = j->o.order == 2 ? 10 : 4, npf = npe == 10 ? 6 : 3;
  for (int v = 0; v < j->nvol; ++v)
    MF_CALL_GOTO(g3_collect(j, tet, npe, j->vol_tag[v], j->vol_region[v], &j->en, &j->er, &j->ne, &j->cap_e));
  for (int s = 0; s < j->nsrf; ++s) {
    if (j->srf_group0[s] >= 0)
      MF_CALL_GOTO(g3_collect(j, tri, npf, j->srf_tag[s], j->srf_group0[s], &j->fn, &j->fg, &j->nf, &j->cap_f));
    if (j->srf_group1[s] >= 0)
      MF_CALL_GOTO(g3_collect(j, tri, npf, j->srf_tag[s], j->srf_group1[s], &j->fn, &j->fg, &j->nf, &j->cap_f));
  }
done:
  return err;
}

/* the mesh from the collected arrays (nodes in m) */
static int g3_make(job3 *j, mf_mesh3d **out) {
  int err = 0, np = j->nbox - 1;   /* the regions 0 .. np: substrate, patches, air */
  double *xyz = NULL;
  char **rn = NULL;
  MF_MALLOC_GOTO(xyz, 3 * j->n_ntags, double);
  for (size_t k = 0; k < 3 * j->n_ntags; ++k) xyz[k] = j->coord[k] / MM;
  MF_MALLOC_GOTO(rn, (size_t)np + 1, char *);
  for (int i = 0; i <= np; ++i) {
    char buf[32];
    if (i == 0) snprintf(buf, sizeof buf, "substrate");
    else if (i == j->air) snprintf(buf, sizeof buf, "air");
    else snprintf(buf, sizeof buf, "mae:%d", i);
    MF_CHECK_GOTO((rn[i] = mf_strdup(buf)) != NULL, MF_ERR_MEMORY, "mesh3d: out of memory");
  }
  mf_mesh3d_data d;
  memset(&d, 0, sizeof d);
  d.n_nodes = (int)j->n_ntags;
  d.xyz = xyz;
  d.type = j->o.order == 2 ? MF_ELEM3_TET10 : MF_ELEM3_TET4;
  d.nodes_per_element = j->o.order == 2 ? 10 : 4;
  d.n_elements = j->ne;
  d.elem_node = j->en;
  d.elem_region = j->er;
  d.n_regions = np + 1;
  d.region_name = (const char *const *)rn;
  d.nodes_per_face = j->o.order == 2 ? 6 : 3;
  d.n_faces = j->nf;
  d.face_node = j->fn;
  d.face_group = j->fg;
  d.n_groups = j->ng;
  d.group_name = (const char *const *)j->gname;
  MF_CALL_GOTO(mf_mesh3d_create(&d, out));
done:
  for (int i = 0; rn && i <= np; ++i) mf_free(rn[i]);
  mf_free(rn);
  mf_free(xyz);
  return err;
}

/* the gmsh part (in the meshing process) */
static int generate3(void *arg, mf_mesh3d **out, mf_mesh3d_info *info) {
  job3 *j = (job3 *)arg;
  int err = 0, up = 0, ierr = 0;
  MF_CALL_GOTO(mf_gmsh_load(&g3_));
  G3(Initialize)(0, NULL, 0, &ierr);
  MF_CHECK_GOTO(!ierr, MF_ERR_INTERNAL, "mesh3d: gmsh could not be initialised");
  up = 1;
  G3_OK(G3(OptionSetNumber)("General.Terminal", 0, IERR3));
  G3_OK(G3(OptionSetNumber)("General.Verbosity", 1, IERR3));
  G3_OK(G3(LoggerStart)(IERR3));
  G3_OK(G3(ModelAdd)("magfold3d", IERR3));
  MF_CALL_GOTO(g3_geometry(j));
  MF_CALL_GOTO(g3_volumes(j));
  MF_CALL_GOTO(g3_surfaces(j));
  MF_CALL_GOTO(g3_generate(j));
  MF_CALL_GOTO(g3_nodes(j));
  MF_CALL_GOTO(g3_elements(j));
  MF_CALL_GOTO(g3_make(j, out));
  info->h = j->h;
  info->thinnest = j->thinnest;
  info->volumes = j->nvol;
  if (j->air >= 0) {
    info->air_h_max = j->h_air;
    for (int e = 0; e < j->ne; ++e) info->air_elements += j->er[e] == j->air;
  }
done:
  job3_free(j);
  if (up) {
    int e2 = 0;
    G3(LoggerStop)(&e2);
    G3(Finalize)(&e2);
  }
  return err;
}

/* the structure's bounding box; with air, the air box (bx[nstruct], region nstruct) around it and
 * the air's sizes (MF_ERR_INPUT for a margin below the element size). *est_air: about how many tetrahedra the air takes (6 per cube of the local
 * size s(d) = min(h + grading d, h_max), integrated over the shells at distance d of the box) */
static int air_box(job3 *j, double L, double *est_air) {
  *est_air = 0.0;
  for (int k = 0; k < 3; ++k) { j->slo[k] = j->bx[0].b[k]; j->shi[k] = j->bx[0].b[3 + k]; }
  for (int i = 1; i < j->nstruct; ++i)
    for (int k = 0; k < 3; ++k) { j->slo[k] = fmin(j->slo[k], j->bx[i].b[k]); j->shi[k] = fmax(j->shi[k], j->bx[i].b[3 + k]); }
  j->air = -1;
  if (j->o.air <= 0) return 0;
  double m = j->o.air * L, e[3];
  MF_CHECK(m >= j->h, MF_ERR_INPUT, "%s: the air box's margin %g L = %g mm must be at least the element size %g mm",
           src_of3(j->p), j->o.air, m * 1e3, j->h * 1e3);
  if (j->o.air_grading <= 0) j->o.air_grading = 0.4;
  j->h_air = fmax(j->o.air_h_max > 0 ? j->o.air_h_max : 0.5 * L, j->h);
  j->air = j->nstruct;
  box_t *a = &j->bx[j->nstruct];
  for (int k = 0; k < 3; ++k) { a->b[k] = j->slo[k] - m; a->b[3 + k] = j->shi[k] + m; e[k] = j->shi[k] - j->slo[k]; }
  a->region = j->air;
  const int steps = 400;
  for (int s = 0; s < steps; ++s) {   /* midpoint rule in d: dV = d/dd [(a + 2d)(b + 2d)(c + 2d)] dd */
    double d = (s + 0.5) * m / steps, size = fmin(j->h + j->o.air_grading * d, j->h_air);
    double dV = 2 * ((e[1] + 2 * d) * (e[2] + 2 * d) + (e[0] + 2 * d) * (e[2] + 2 * d) + (e[0] + 2 * d) * (e[1] + 2 * d));
    *est_air += 6.0 * dV * (m / steps) / (size * size * size);
  }
  return 0;
}

/* the options with their defaults, checked */
static int build_options(const mf_mesh3d_options *opt, mf_mesh3d_options *o) {
  if (opt) *o = *opt; else mf_mesh3d_options_default(o);
  if (o->order == 0) o->order = 2;
  MF_CHECK(o->order == 1 || o->order == 2, MF_ERR_USAGE, "mesh3d: order %d must be 1 or 2", o->order);
  MF_CHECK(o->air >= 0 && o->air_grading >= 0 && o->air_h_max >= 0 && isfinite(o->air) && isfinite(o->air_h_max) &&
               isfinite(o->air_grading),
           MF_ERR_USAGE, "mesh3d: air box margin %g, grading %g and largest size %g mm must be finite and not negative",
           o->air, o->air_grading, o->air_h_max * 1e3);
  if (o->layers <= 0) o->layers = o->order == 2 ? 2 : 4;
  return 0;
}

int mf_mesh3d_build(const mf_pattern *p, const mf_mesh3d_options *opt, mf_mesh3d **out, mf_mesh3d_info *info) {
  int err = 0;
  job3 j;
  mf_mesh3d_info got;
  double t0 = mf_clock_seconds();
  memset(&j, 0, sizeof j);
  memset(&got, 0, sizeof got);
  MF_CHECK(p && out, MF_ERR_USAGE, "mf_mesh3d_build: no pattern or output pointer");
  *out = NULL;
  const mf_strip *st = mf_pattern_strip(p);
  MF_CHECK(!(opt && opt->air != 0 && !st), MF_ERR_USAGE, "%s: an air box (margin %g) is for strips only, not sheets",
           src_of3(p), opt ? opt->air : 0.0);
  if (!st && mf_pattern_sheet(p)) return mf_mesh3d_build_sheet(p, opt, out, info);
  MF_CHECK(st != NULL, MF_ERR_INPUT, "%s: the pattern has no <strip>; only strips have a 3D mesh so far", src_of3(p));
  MF_CALL(build_options(opt, &j.o));
  j.p = p;
  j.nstruct = 1 + mf_pattern_n_patches(p);
  j.nbox = j.nstruct + (j.o.air > 0);
  MF_MALLOC_GOTO(j.bx, j.nbox, box_t);
  MF_CALL_GOTO(make_boxes(p, j.bx, &j.thinnest));
  j.h = j.o.h > 0 ? j.o.h : j.thinnest / j.o.layers;
  double est_air = 0.0;
  MF_CALL_GOTO(air_box(&j, st->length, &est_air));
  /* about 6 tetrahedra per cube of side h, 1.4 nodes per tetrahedron at order 2 */
  double vol = st->length * st->thickness * st->width, est = 6.0 * vol / (j.h * j.h * j.h);
  for (int i = 1; i < j.nstruct; ++i)
    est += 6.0 * (j.bx[i].b[3] - j.bx[i].b[0]) * (j.bx[i].b[4] - j.bx[i].b[1]) * (j.bx[i].b[5] - j.bx[i].b[2]) /
           (j.h * j.h * j.h);
  est += est_air;
  MF_CHECK_GOTO(est < 2e7, MF_ERR_INPUT, "%s: a 3D mesh of element size %g mm would have about %.3g tetrahedra; a larger "
                "size or fewer layers", src_of3(p), j.h * 1e3, est);
  mf_isolated_job3 iso = {generate3, &j};
  char what[512];
  if (j.air >= 0)
    snprintf(what, sizeof what, "%s: the 3D mesh of size %g mm in an air box of margin %g L, sizes up to %g mm (about %.3g "
             "tetrahedra)", src_of3(p), j.h * 1e3, j.o.air, j.h_air * 1e3, est);
  else
    snprintf(what, sizeof what, "%s: the 3D mesh of size %g mm (about %.3g tetrahedra)", src_of3(p), j.h * 1e3, est);
  MF_CALL_GOTO(mf_mesh3d_isolated(&iso, what, out, &got));
  if (info) *info = got;
done:
  if (info) info->seconds = mf_clock_seconds() - t0;
  mf_free(j.bx);
  return err;
}
