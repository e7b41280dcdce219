/* A magnet inside an air box in 3D (mf_mesh3d_magnet.h): the magnet (an OpenCASCADE sphere, a
 * sphere dilated into an ellipsoid, or a box) fragmented with the air box so that its surface
 * conforms; the size field h in the magnet's bounding box and h + grading d at distance d from
 * its surface, up to h_max; second order with the magnet's mid-edge nodes on the CAD surface
 * (curved) unless straight elements are asked for.
 * Classification after fragmentation: the volume whose bounding box is the air box's is the air,
 * the other the magnet; a surface bounding two volumes is the interface, one bounding one the box.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mesh_internal.h"
#include "gmsh_dl.h"
#include "mf_mesh3d_magnet.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const mf_gmsh_api *gm_;
#define GM(name) gm_->name
#define GM_OK(call)                                                                                       \
  do {                                                                                                    \
    int ierr_ = 0;                                                                                        \
    call;                                                                                                 \
    if (ierr_) GM_FAIL_GOTO(#call);                                                                       \
  } while (0)
#define IERRM (&ierr_)
#define GM_FAIL_GOTO(what)                                                                                \
  do {                                                                                                    \
    char why_[1024];                                                                                      \
    MF_FAIL_GOTO(MF_ERR_INTERNAL, "gmsh failed in %.60s: %s", (what), mf_gmsh_last_error(gm_, why_, sizeof why_)); \
  } while (0)

#define MM 1e3   /* gmsh works in mm */

/* One meshing run; jm_free frees it. */
typedef struct {
  mf_mesh3d_magnet_options o;
  int vol[2];                    /* gmsh volumes: magnet, air */
  int *srf, *srf_group, nsrf;    /* surfaces, their group (0 interface, 1 box) */
  size_t *ntags, n_ntags, ncoord;
  double *coord;                 /* gmsh's nodes (mm) */
  int *node_of;                  /* gmsh node tag -> node index */
  size_t max_tag;
  int *en, *er, ne, cap_e;       /* elements, regions */
  int *fn, *fg, nf, cap_f;       /* faces, groups */
  int n_straightened;            /* curved elements made less curved (uncurve_bad) */
} jobm;

static void jm_free(jobm *j) {
  if (j->ntags) GM(Free)(j->ntags);
  if (j->coord) GM(Free)(j->coord);
  mf_free(j->srf); mf_free(j->srf_group); mf_free(j->node_of);
  mf_free(j->en); mf_free(j->er); mf_free(j->fn); mf_free(j->fg);
}

/* the magnet and the box into OpenCASCADE, fragmented */
static int gm_geometry(jobm *j) {
  int err = 0, obj[2], tool[2], *out = NULL, **map = NULL, tag = -1;
  size_t nout = 0, *map_n = NULL, map_nn = 0;
  const double *a = j->o.a, L = j->o.box * MM;
  if (j->o.shape == MF_MAGNET3_BOX) {
    GM_OK(tag = GM(ModelOccAddBox)(-a[0] * MM, -a[1] * MM, -a[2] * MM, 2 * a[0] * MM, 2 * a[1] * MM, 2 * a[2] * MM, -1, IERRM));
  } else {
    double r = a[0] * MM;
    GM_OK(tag = GM(ModelOccAddSphere)(0, 0, 0, r, -1, -0.5 * MF_PI, 0.5 * MF_PI, 2 * MF_PI, IERRM));
    if (j->o.shape == MF_MAGNET3_ELLIPSOID) {
      int dt[2] = {3, tag};
      GM_OK(GM(ModelOccDilate)(dt, 2, 0, 0, 0, 1.0, a[1] / a[0], a[2] / a[0], IERRM));
    }
  }
  tool[0] = 3; tool[1] = tag;
  GM_OK(tag = GM(ModelOccAddBox)(-L, -L, -L, 2 * L, 2 * L, 2 * L, -1, IERRM));
  obj[0] = 3; obj[1] = tag;
  GM_OK(GM(ModelOccFragment)(obj, 2, tool, 2, &out, &nout, &map, &map_n, &map_nn, -1, 1, 1, IERRM));
  GM_OK(GM(ModelOccSynchronize)(IERRM));
done:
  if (out) GM(Free)(out);
  for (size_t k = 0; map && k < map_nn; ++k) GM(Free)(map[k]);
  if (map) GM(Free)(map);
  if (map_n) GM(Free)(map_n);
  return err;
}

/* which volume is the air (its bounding box the box's), which the magnet; the surfaces' groups */
static int gm_classify(jobm *j) {
  int err = 0, *dt = NULL, *up = NULL, *down = NULL;
  size_t n = 0, nu = 0, nd = 0;
  const double L = j->o.box * MM;
  GM_OK(GM(ModelGetEntities)(&dt, &n, 3, IERRM));
  MF_CHECK_GOTO(n == 4, MF_ERR_INTERNAL, "mesh3d magnet: %zu volumes after fragmentation, not 2", n / 2);
  for (int v = 0; v < 2; ++v) {
    double lo[3], hi[3];
    GM_OK(GM(ModelGetBoundingBox)(3, dt[2 * v + 1], &lo[0], &lo[1], &lo[2], &hi[0], &hi[1], &hi[2], IERRM));
    int is_air = hi[0] - lo[0] > 1.999 * L;
    j->vol[is_air ? 1 : 0] = dt[2 * v + 1];
  }
  MF_CHECK_GOTO(j->vol[0] != j->vol[1], MF_ERR_INTERNAL, "mesh3d magnet: the magnet and the air are not told apart");
  GM(Free)(dt);
  dt = NULL;
  GM_OK(GM(ModelGetEntities)(&dt, &n, 2, IERRM));
  j->nsrf = (int)(n / 2);
  MF_MALLOC_GOTO(j->srf, j->nsrf, int);
  MF_MALLOC_GOTO(j->srf_group, j->nsrf, int);
  for (int s = 0; s < j->nsrf; ++s) {
    j->srf[s] = dt[2 * s + 1];
    GM_OK(GM(ModelGetAdjacencies)(2, j->srf[s], &up, &nu, &down, &nd, IERRM));
    j->srf_group[s] = nu == 2 ? 0 : 1;
    if (up) { GM(Free)(up); up = NULL; }
    if (down) { GM(Free)(down); down = NULL; }
  }
done:
  if (dt) GM(Free)(dt);
  if (up) GM(Free)(up);
  if (down) GM(Free)(down);
  return err;
}

/* the size fields: h in the magnet's bounding box, h + grading d outside, their minimum */
static int gm_size_fields(jobm *j) {
  int err = 0, fb, fd, ft, fm;
  double *tags = NULL, fl[2];
  const double h = j->o.h * MM, hmax = j->o.h_max * MM, big = 1e3 * j->o.box * MM;
  const double *a = j->o.a;
  GM_OK(fb = GM(ModelMeshFieldAdd)("Box", -1, IERRM));
  GM_OK(GM(ModelMeshFieldSetNumber)(fb, "VIn", h, IERRM));
  GM_OK(GM(ModelMeshFieldSetNumber)(fb, "VOut", big, IERRM));
  const char *lo[3] = {"XMin", "YMin", "ZMin"}, *hi[3] = {"XMax", "YMax", "ZMax"};
  for (int i = 0; i < 3; ++i) {
    double ai = (j->o.shape == MF_MAGNET3_SPHERE ? a[0] : a[i]) * MM;
    GM_OK(GM(ModelMeshFieldSetNumber)(fb, lo[i], -ai, IERRM));
    GM_OK(GM(ModelMeshFieldSetNumber)(fb, hi[i], ai, IERRM));
  }
  int nint = 0;
  MF_MALLOC_GOTO(tags, j->nsrf, double);
  for (int s = 0; s < j->nsrf; ++s)
    if (j->srf_group[s] == 0) tags[nint++] = j->srf[s];
  GM_OK(fd = GM(ModelMeshFieldAdd)("Distance", -1, IERRM));
  int ierr2 = 0;
  GM(ModelMeshFieldSetNumbers)(fd, "SurfacesList", tags, (size_t)nint, &ierr2);
  if (ierr2) {                                                             /* gmsh before 4.9 */
    ierr2 = 0;
    GM(ModelMeshFieldSetNumbers)(fd, "FacesList", tags, (size_t)nint, &ierr2);
    if (ierr2) GM_FAIL_GOTO("Distance field on the magnet's surface");
  }
  GM_OK(ft = GM(ModelMeshFieldAdd)("Threshold", -1, IERRM));
  GM_OK(GM(ModelMeshFieldSetNumber)(ft, "InField", fd, IERRM));
  GM_OK(GM(ModelMeshFieldSetNumber)(ft, "LcMin", h, IERRM));
  GM_OK(GM(ModelMeshFieldSetNumber)(ft, "LcMax", hmax, IERRM));
  GM_OK(GM(ModelMeshFieldSetNumber)(ft, "DistMin", 0, IERRM));
  GM_OK(GM(ModelMeshFieldSetNumber)(ft, "DistMax", (hmax - h) / j->o.grading, IERRM));
  GM_OK(fm = GM(ModelMeshFieldAdd)("Min", -1, IERRM));
  fl[0] = fb; fl[1] = ft;
  GM_OK(GM(ModelMeshFieldSetNumbers)(fm, "FieldsList", fl, 2, IERRM));
  GM_OK(GM(ModelMeshFieldSetAsBackgroundMesh)(fm, IERRM));
done:
  mf_free(tags);
  return err;
}

/* gmsh's options and the mesh */
static int gm_generate(jobm *j) {
  int err = 0;
  GM_OK(GM(OptionSetNumber)("Mesh.MeshSizeMin", j->o.h * MM, IERRM));
  GM_OK(GM(OptionSetNumber)("Mesh.MeshSizeMax", j->o.h_max * MM, IERRM));
  GM_OK(GM(OptionSetNumber)("Mesh.MeshSizeFromPoints", 0, IERRM));
  GM_OK(GM(OptionSetNumber)("Mesh.MeshSizeFromCurvature", 0, IERRM));
  GM_OK(GM(OptionSetNumber)("Mesh.MeshSizeExtendFromBoundary", 0, IERRM));
  GM_OK(GM(OptionSetNumber)("Mesh.Algorithm3D", 1, IERRM));              /* Delaunay */
  GM_OK(GM(OptionSetNumber)("Mesh.Optimize", 1, IERRM));
  GM_OK(GM(OptionSetNumber)("Mesh.SecondOrderLinear", j->o.straight ? 1 : 0, IERRM));
  GM_OK(GM(ModelMeshGenerate)(3, IERRM));
  GM_OK(GM(ModelMeshSetOrder)(2, IERRM));
  if (!j->o.straight) {
    /* gmsh's fast high-order optimizer first; that it misses its target is no error (uncurve_bad
     * repairs what it leaves) */
    int ierr2 = 0;
    GM(ModelMeshOptimize)("HighOrder", 0, 1, NULL, 0, &ierr2);
  }
done:
  return err;
}

/* gmsh's nodes and the map from their tags */
static int gm_nodes(jobm *j) {
  return mf_gmsh_nodes(gm_, "mesh3d magnet", &j->ntags, &j->n_ntags, &j->coord, &j->ncoord, &j->node_of, &j->max_tag);
}

/* the elements of gmsh type `type' (npe nodes) in entity `tag' appended with value `value' */
static int gm_collect(jobm *j, int type, int npe, int tag, int value, int **nodes, int **vals, int *n, int *cap) {
  return mf_gmsh_collect(gm_, "mesh3d magnet", j->node_of, j->max_tag, type, npe, tag, value, nodes, vals, n, cap);
}

/* TET10 edges in gmsh's order (nodes 4-9) */
static const int tet10_edge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};

/* det(dx/dxi) of the TET10 with nodes en at barycentric point L [4] */
static double tet10_det(const double *xyz, const int *en, const double L[4]) {
  static const double dL[4][3] = {{-1, -1, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double J[9] = {0};
  for (int a = 0; a < 10; ++a) {
    double g[3];
    if (a < 4)
      for (int b = 0; b < 3; ++b) g[b] = (4 * L[a] - 1) * dL[a][b];                 /* N = L (2 L - 1) */
    else {
      int p = tet10_edge[a - 4][0], q = tet10_edge[a - 4][1];
      for (int b = 0; b < 3; ++b) g[b] = 4 * (L[p] * dL[q][b] + L[q] * dL[p][b]);  /* N = 4 L_p L_q */
    }
    const double *x = xyz + 3 * en[a];
    for (int i = 0; i < 3; ++i)
      for (int b = 0; b < 3; ++b) J[3 * i + b] += x[i] * g[b];
  }
  return J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) + J[2] * (J[3] * J[7] - J[4] * J[6]);
}

/* the smallest det J over the nodes, the faces' and the element's centroids, over the straight
 * element's (the scaled Jacobian, 1 for a straight tetrahedron) */
static double tet10_scaled_jacobian(const double *xyz, const int *en) {
  static const double pts[15][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1},
                                    {.5, .5, 0, 0}, {0, .5, .5, 0}, {.5, 0, .5, 0}, {.5, 0, 0, .5}, {0, 0, .5, .5}, {0, .5, 0, .5},
                                    {0, 1. / 3, 1. / 3, 1. / 3}, {1. / 3, 0, 1. / 3, 1. / 3}, {1. / 3, 1. / 3, 0, 1. / 3},
                                    {1. / 3, 1. / 3, 1. / 3, 0}, {.25, .25, .25, .25}};
  const double *p0 = xyz + 3 * en[0];
  double A[9];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) A[3 * i + j] = xyz[3 * en[j + 1] + i] - p0[i];
  double d0 = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) + A[2] * (A[3] * A[7] - A[4] * A[6]);
  double m = INFINITY;
  for (int k = 0; k < 15; ++k) m = fmin(m, tet10_det(xyz, en, pts[k]));
  return d0 > 0 ? m / d0 : -1.0;
}

/* Curved elements whose Jacobian nearly vanishes (a thin element at the curved surface) are made
 * less curved: their mid-edge nodes moved towards the edges' midpoints, x = m + t (x_gmsh - m), t
 * halved from 1/2 until the element is valid, t = 0 (straight) at the end. The nodes are shared, so
 * the mesh stays conforming and the neighbours change with them (hence three passes); the surface
 * is then approximated less closely there. *n the elements changed. */
#define CURVED_MIN_JACOBIAN 0.02
static void uncurve_bad(double *xyz, const double *orig, const int *en, int ne, int *n) {
  static const double ts[5] = {0.5, 0.25, 0.125, 0.0625, 0.0};
  *n = 0;
  for (int pass = 0; pass < 3; ++pass) {
    int changed = 0;
    for (int e = 0; e < ne; ++e) {
      const int *n10 = en + 10 * e;
      if (tet10_scaled_jacobian(xyz, n10) >= CURVED_MIN_JACOBIAN) continue;
      for (int it = 0; it < 5; ++it) {
        for (int k = 0; k < 6; ++k) {
          int mid = n10[4 + k];
          for (int i = 0; i < 3; ++i) {
            double m = 0.5 * (xyz[3 * n10[tet10_edge[k][0]] + i] + xyz[3 * n10[tet10_edge[k][1]] + i]);
            xyz[3 * mid + i] = m + ts[it] * (orig[3 * mid + i] - m);
          }
        }
        if (tet10_scaled_jacobian(xyz, n10) >= CURVED_MIN_JACOBIAN) break;
      }
      changed++;
    }
    *n += changed;
    if (!changed) break;
  }
}

/* the mesh from gmsh's (nodes in m) */
static int gm_make(jobm *j, mf_mesh3d **out) {
  int err = 0;
  double *xyz = NULL, *orig = NULL;
  for (int v = 0; v < 2; ++v) MF_CALL_GOTO(gm_collect(j, 11, 10, j->vol[v], v, &j->en, &j->er, &j->ne, &j->cap_e));
  for (int s = 0; s < j->nsrf; ++s)
    MF_CALL_GOTO(gm_collect(j, 9, 6, j->srf[s], j->srf_group[s], &j->fn, &j->fg, &j->nf, &j->cap_f));
  MF_MALLOC_GOTO(xyz, 3 * j->n_ntags, double);
  for (size_t k = 0; k < 3 * j->n_ntags; ++k) xyz[k] = j->coord[k] / MM;
  if (!j->o.straight) {
    MF_MALLOC_GOTO(orig, 3 * j->n_ntags, double);
    memcpy(orig, xyz, 3 * j->n_ntags * sizeof *orig);
    uncurve_bad(xyz, orig, j->en, j->ne, &j->n_straightened);
  }
  const char *rn[2] = {"magnet", "air"}, *gn[2] = {"interface", "box"};
  mf_mesh3d_data d;
  memset(&d, 0, sizeof d);
  d.n_nodes = (int)j->n_ntags;
  d.xyz = xyz;
  d.type = MF_ELEM3_TET10;
  d.nodes_per_element = 10;
  d.n_elements = j->ne;
  d.elem_node = j->en;
  d.elem_region = j->er;
  d.n_regions = 2;
  d.region_name = rn;
  d.nodes_per_face = 6;
  d.n_faces = j->nf;
  d.face_node = j->fn;
  d.face_group = j->fg;
  d.n_groups = 2;
  d.group_name = gn;
  MF_CALL_GOTO(mf_mesh3d_create(&d, out));
done:
  mf_free(xyz);
  mf_free(orig);
  return err;
}

/* the gmsh part (in the meshing process) */
static int generate_magnet(void *arg, mf_mesh3d **out, mf_mesh3d_info *info) {
  jobm *j = (jobm *)arg;
  int err = 0, up = 0, ierr = 0;
  MF_CALL_GOTO(mf_gmsh_load(&gm_));
  GM(Initialize)(0, NULL, 0, &ierr);
  MF_CHECK_GOTO(!ierr, MF_ERR_INTERNAL, "mesh3d magnet: gmsh could not be initialised");
  up = 1;
  GM_OK(GM(OptionSetNumber)("General.Terminal", 0, IERRM));
  GM_OK(GM(OptionSetNumber)("General.Verbosity", 1, IERRM));
  GM_OK(GM(LoggerStart)(IERRM));
  GM_OK(GM(ModelAdd)("magfold-magnet", IERRM));
  MF_CALL_GOTO(gm_geometry(j));
  MF_CALL_GOTO(gm_classify(j));
  MF_CALL_GOTO(gm_size_fields(j));
  MF_CALL_GOTO(gm_generate(j));
  MF_CALL_GOTO(gm_nodes(j));
  MF_CALL_GOTO(gm_make(j, out));
  info->h = j->o.h;
  info->thinnest = 2 * fmin(j->o.a[0], fmin(j->o.a[1], j->o.a[2]));
  info->volumes = 2;
  info->straightened = j->n_straightened;
done:
  jm_free(j);
  if (up) {
    int e2 = 0;
    GM(LoggerStop)(&e2);
    GM(Finalize)(&e2);
  }
  return err;
}

/* the options with their defaults, checked */
static int magnet_options(const mf_mesh3d_magnet_options *in, mf_mesh3d_magnet_options *o) {
  *o = *in;
  MF_CHECK(o->shape >= MF_MAGNET3_SPHERE && o->shape <= MF_MAGNET3_BOX, MF_ERR_USAGE, "mesh3d magnet: shape %d", o->shape);
  if (o->shape == MF_MAGNET3_SPHERE) o->a[1] = o->a[2] = o->a[0];
  MF_CHECK(o->a[0] > 0 && o->a[1] > 0 && o->a[2] > 0, MF_ERR_INPUT,
           "mesh3d magnet: semi-axes %g, %g, %g mm must be positive", o->a[0] * 1e3, o->a[1] * 1e3, o->a[2] * 1e3);
  double amax = fmax(o->a[0], fmax(o->a[1], o->a[2])), amin = fmin(o->a[0], fmin(o->a[1], o->a[2]));
  if (o->box <= 0) o->box = MF_MAGNET3_BOX_FACTOR * amax;
  if (o->h <= 0) o->h = amin / 3;
  if (o->grading <= 0) o->grading = 0.4;
  if (o->h_max <= 0) o->h_max = o->box / 3;
  o->h_max = fmax(o->h_max, o->h);
  MF_CHECK(o->box >= amax + o->h, MF_ERR_INPUT, "mesh3d magnet: the air box (half-edge %g mm) must hold the magnet "
           "(largest semi-axis %g mm) with a margin of the element size %g mm", o->box * 1e3, amax * 1e3, o->h * 1e3);
  return 0;
}

int mf_mesh3d_build_magnet(const mf_mesh3d_magnet_options *opt, mf_mesh3d **out, mf_mesh3d_info *info) {
  int err = 0;
  jobm j;
  mf_mesh3d_info got;
  double t0 = mf_clock_seconds();
  memset(&j, 0, sizeof j);
  memset(&got, 0, sizeof got);
  MF_CHECK(opt && out, MF_ERR_USAGE, "mf_mesh3d_build_magnet: NULL argument");
  *out = NULL;
  MF_CALL(magnet_options(opt, &j.o));
  /* about 6 tetrahedra per cube of side h in the magnet's bounding box */
  double est = 6.0 * 8 * j.o.a[0] * j.o.a[1] * j.o.a[2] / (j.o.h * j.o.h * j.o.h);
  MF_CHECK(est < 2e7, MF_ERR_INPUT, "mesh3d magnet: element size %g mm would make about %.3g tetrahedra in the magnet",
           j.o.h * 1e3, est);
  mf_isolated_job3 iso = {generate_magnet, &j};
  char what[256];
  snprintf(what, sizeof what, "the 3D mesh of a magnet (size %g mm, box %g mm)", j.o.h * 1e3, j.o.box * 1e3);
  MF_CALL_GOTO(mf_mesh3d_isolated(&iso, what, out, &got));
  if (info) *info = got;
done:
  if (info) info->seconds = mf_clock_seconds() - t0;
  return err;
}
