/* VTK UnstructuredGrid (.vtu, ASCII XML) of an mf_mesh, for ParaView.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_mesh_io.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mf_io.h"

static int vtk_type(int t) {
  switch (t) {
    case MF_ELEM_TRI3: return 5;   /* VTK_TRIANGLE */
    case MF_ELEM_TRI6: return 22;  /* VTK_QUADRATIC_TRIANGLE */
    case MF_ELEM_QUAD4: return 9;  /* VTK_QUAD */
    case MF_ELEM_QUAD8: return 23; /* VTK_QUADRATIC_QUAD */
    case MF_ELEM_QUAD9: return 28; /* VTK_BIQUADRATIC_QUAD */
    default: return 0;
  }
}

/* Shape quality of one element (as mf_mesh_quality: radius ratio or min scaled Jacobian). */
static double elem_quality(const mf_mesh_data *d, int e) {
  const int *c = d->elem_node + d->elem_start[e];
  int nc = mf_elem_n_corners(d->elem_type[e]);
  if (nc == 3) {
    const double *a = d->xy + 2 * c[0], *b = d->xy + 2 * c[1], *p = d->xy + 2 * c[2];
    double la = hypot(b[0] - p[0], b[1] - p[1]), lb = hypot(a[0] - p[0], a[1] - p[1]), lc = hypot(a[0] - b[0], a[1] - b[1]);
    double ar = 0.5 * ((b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1]));
    if (ar <= 0) return 0;
    return 2 * (ar / (0.5 * (la + lb + lc))) / (la * lb * lc / (4 * ar));
  }
  double q = 1;
  for (int i = 0; i < 4; ++i) {
    const double *p = d->xy + 2 * c[i], *a = d->xy + 2 * c[(i + 1) % 4], *b = d->xy + 2 * c[(i + 3) % 4];
    double ux = a[0] - p[0], uy = a[1] - p[1], vx = b[0] - p[0], vy = b[1] - p[1];
    double sj = (ux * vy - uy * vx) / (hypot(ux, uy) * hypot(vx, vy));
    if (sj < q) q = sj;
  }
  return q;
}

static void xml_text(FILE *f, const char *s) {
  for (; *s; ++s) {
    if (*s == '<') fputs("&lt;", f);
    else if (*s == '>') fputs("&gt;", f);
    else if (*s == '&') fputs("&amp;", f);
    else fputc(*s, f);
  }
}

/* a VTK string array: each string as its bytes (decimal) followed by 0 (ASCII format) */
static void string_array(FILE *f, const char *name, const char *const *v, int n) {
  fprintf(f, "<Array type=\"String\" Name=\"%s\" NumberOfTuples=\"%d\" format=\"ascii\">\n", name, n);
  for (int r = 0; r < n; ++r) {
    for (const char *c = v[r]; *c; ++c) fprintf(f, "%d ", (unsigned char)*c);
    fprintf(f, "0\n");
  }
  fprintf(f, "</Array>\n");
}

/* the file's end: the region names once more as a comment, for readers of the XML */
static void vtu_end(FILE *f, const char *const *names, int n) {
  fprintf(f, "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n");
  fprintf(f, "<!-- regions:");
  for (int r = 0; r < n; ++r) { fprintf(f, " %d=", r); xml_text(f, names[r]); }
  fprintf(f, " -->\n</VTKFile>\n");
}

int mf_mesh_write_vtu(const mf_mesh *m, const char *path) {
  int err = 0;
  FILE *f = NULL;
  char *tmp = NULL;
  mf_mesh_data d;
  MF_CHECK(m && path, MF_ERR_USAGE, "mf_mesh_write_vtu: no mesh or path");
  mf_mesh_view(m, &d);
  MF_CALL_GOTO(mf_atomic_open(path, &f, &tmp));
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
             "<UnstructuredGrid>\n<FieldData>\n");
  string_array(f, "region_names", d.region_name, d.n_regions);
  string_array(f, "piece_names", d.piece_name, d.n_pieces);
  fprintf(f, "</FieldData>\n");
  fprintf(f, "<Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n", d.n_nodes, d.n_elements);
  fprintf(f, "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int i = 0; i < d.n_nodes; ++i) fprintf(f, "%.17g %.17g 0\n", d.xy[2 * i], d.xy[2 * i + 1]);
  fprintf(f, "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
  for (int e = 0; e < d.n_elements; ++e) {
    for (int k = d.elem_start[e]; k < d.elem_start[e + 1]; ++k) fprintf(f, "%d ", d.elem_node[k]);
    fputc('\n', f);
  }
  fprintf(f, "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  for (int e = 0; e < d.n_elements; ++e) fprintf(f, "%d\n", d.elem_start[e + 1]);
  fprintf(f, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (int e = 0; e < d.n_elements; ++e) fprintf(f, "%d\n", vtk_type(d.elem_type[e]));
  fprintf(f, "</DataArray>\n</Cells>\n<CellData Scalars=\"region\">\n");
  fprintf(f, "<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n");
  for (int e = 0; e < d.n_elements; ++e) fprintf(f, "%d\n", d.elem_region[e]);
  fprintf(f, "</DataArray>\n<DataArray type=\"Int32\" Name=\"piece\" format=\"ascii\">\n");
  for (int e = 0; e < d.n_elements; ++e) fprintf(f, "%d\n", d.elem_piece[e]);
  fprintf(f, "</DataArray>\n<DataArray type=\"Float64\" Name=\"quality\" format=\"ascii\">\n");
  for (int e = 0; e < d.n_elements; ++e) fprintf(f, "%.6g\n", elem_quality(&d, e));
  vtu_end(f, d.region_name, d.n_regions);
done:
  if (f) {
    int e = mf_atomic_close(f, tmp, path, !err);
    if (!err) err = e;
  }
  return err;
}

/* gmsh's TET10 midside order (0-1, 1-2, 2-0, 3-0, 3-2, 3-1) to VTK's (0-1, 1-2, 0-2, 0-3, 1-3, 2-3) */
static const int tet10_vtk[10] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 8};

/* the volume of a tetrahedron over the regular one of the same RMS edge: 1 regular, 0 flat */
static double tet_quality(const double *a, const double *b, const double *c, const double *d) {
  const double *p[4] = {a, b, c, d};
  double u[3], v[3], w[3], l2 = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      for (int k = 0; k < 3; ++k) l2 += (p[j][k] - p[i][k]) * (p[j][k] - p[i][k]);
  for (int k = 0; k < 3; ++k) { u[k] = b[k] - a[k]; v[k] = c[k] - a[k]; w[k] = d[k] - a[k]; }
  double vol = (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0;
  double lrms = sqrt(l2 / 6.0);
  return vol / (lrms * lrms * lrms / (6.0 * sqrt(2.0)));
}

/* a wedge's thickness over its base triangle's longest edge (the structured layers' aspect ratio) */
static double wedge_quality(const double *xyz, const int *q) {
  double lmax = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double *p0 = xyz + 3 * q[a], *p1 = xyz + 3 * q[(a + 1) % 3];
    lmax = fmax(lmax, sqrt((p1[0] - p0[0]) * (p1[0] - p0[0]) + (p1[1] - p0[1]) * (p1[1] - p0[1]) + (p1[2] - p0[2]) * (p1[2] - p0[2])));
  }
  const double *b = xyz + 3 * q[0], *t = xyz + 3 * q[3];
  return sqrt((t[0] - b[0]) * (t[0] - b[0]) + (t[1] - b[1]) * (t[1] - b[1]) + (t[2] - b[2]) * (t[2] - b[2])) / lmax;
}

int mf_mesh3d_write_vtu(const mf_mesh3d *m, const char *path) {
  int err = 0;
  FILE *f = NULL;
  char *tmp = NULL;
  mf_mesh3d_data d;
  MF_CHECK(m && path, MF_ERR_USAGE, "mf_mesh3d_write_vtu: no mesh or path");
  mf_mesh3d_view(m, &d);
  /* TET10: gmsh's order permuted; WEDGE18: already VTK_BIQUADRATIC_QUADRATIC_WEDGE's (32) */
  int npe = d.nodes_per_element, quad = npe == 10, wedge = d.type == MF_ELEM3_WEDGE18;
  MF_CALL_GOTO(mf_atomic_open(path, &f, &tmp));
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
             "<UnstructuredGrid>\n<FieldData>\n");
  string_array(f, "region_names", d.region_name, d.n_regions);
  fprintf(f, "</FieldData>\n<Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n", d.n_nodes, d.n_elements);
  fprintf(f, "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int i = 0; i < d.n_nodes; ++i) fprintf(f, "%.17g %.17g %.17g\n", d.xyz[3 * i], d.xyz[3 * i + 1], d.xyz[3 * i + 2]);
  fprintf(f, "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
  for (int e = 0; e < d.n_elements; ++e) {
    const int *q = d.elem_node + (size_t)e * (size_t)npe;
    for (int k = 0; k < npe; ++k) fprintf(f, "%d ", q[quad ? tet10_vtk[k] : k]);
    fputc('\n', f);
  }
  fprintf(f, "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  for (int e = 0; e < d.n_elements; ++e) fprintf(f, "%ld\n", (long)(e + 1) * npe);
  fprintf(f, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (int e = 0; e < d.n_elements; ++e) fprintf(f, "%d\n", wedge ? 32 : quad ? 24 : 10);   /* VTK_QUADRATIC_TETRA, VTK_TETRA */
  fprintf(f, "</DataArray>\n</Cells>\n<CellData Scalars=\"region\">\n");
  fprintf(f, "<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n");
  for (int e = 0; e < d.n_elements; ++e) fprintf(f, "%d\n", d.elem_region[e]);
  fprintf(f, "</DataArray>\n<DataArray type=\"Float64\" Name=\"quality\" format=\"ascii\">\n");
  for (int e = 0; e < d.n_elements; ++e) {
    const int *q = d.elem_node + (size_t)e * (size_t)npe;
    if (wedge) { fprintf(f, "%.6g\n", wedge_quality(d.xyz, q)); continue; }
    fprintf(f, "%.6g\n", tet_quality(d.xyz + 3 * q[0], d.xyz + 3 * q[1], d.xyz + 3 * q[2], d.xyz + 3 * q[3]));
  }
  vtu_end(f, d.region_name, d.n_regions);
done:
  if (f) {
    int e = mf_atomic_close(f, tmp, path, !err);
    if (!err) err = e;
  }
  return err;
}
