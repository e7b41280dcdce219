/* FE fields as VTU files and a .pvd collection.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L /* mkdir */
#include "mf_fe_io.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "mf_io.h"

static void vec_array(FILE *f, const char *name, int ncomp, const double *v, int n, int stride) {
  fprintf(f, "<DataArray type=\"Float64\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"ascii\">\n", name, ncomp);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < ncomp; ++c) fprintf(f, "%.9g ", c < stride ? v[(size_t)i * stride + c] : 0.0);
    fputc('\n', f);
  }
  fputs("</DataArray>\n", f);
}

int mf_fe_write_vtu(const mf_fe_fields *d, const char *path) {
  int err = 0;
  FILE *f = NULL;
  char *tmp = NULL;
  MF_CHECK(d && path, MF_ERR_USAGE, "mf_fe_write_vtu: NULL argument");
  MF_CALL_GOTO(mf_atomic_open(path, &f, &tmp));
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
             "<UnstructuredGrid>\n<Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n<Points>\n", d->n_nodes, d->n_elements);
  vec_array(f, "reference", 3, d->xy, d->n_nodes, 2);
  fputs("</Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n", f);
  for (int e = 0; e < d->n_elements; ++e) {
    const int *c = d->conn + 6 * e;
    fprintf(f, "%d %d %d %d %d %d\n", c[0], c[1], c[2], c[3], c[4], c[5]);
  }
  fputs("</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n", f);
  for (int e = 0; e < d->n_elements; ++e) fprintf(f, "%d\n", 6 * (e + 1));
  fputs("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n", f);
  for (int e = 0; e < d->n_elements; ++e) fputs("22\n", f);
  fputs("</DataArray>\n</Cells>\n<PointData Vectors=\"displacement\">\n", f);
  vec_array(f, "displacement", 3, d->u, d->n_nodes, 2);
  vec_array(f, "pressure", 1, d->p, d->n_nodes, 1);
  vec_array(f, "cauchy_stress", 9, d->sigma, d->n_nodes, 9);
  vec_array(f, "magnetization_direction", 3, d->mdir, d->n_nodes, 2);
  fputs("</PointData>\n<CellData>\n<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n", f);
  for (int e = 0; e < d->n_elements; ++e) fprintf(f, "%d\n", d->region[e]);
  fputs("</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n", f);
done:
  if (f) {
    int e2 = mf_atomic_close(f, tmp, path, !err);
    if (!err) err = e2;
  }
  return err;
}

int mf_fe3d_write_vtu(const mf_fe3d_fields *d, const char *path) {
  int err = 0;
  FILE *f = NULL;
  char *tmp = NULL;
  MF_CHECK(d && path, MF_ERR_USAGE, "mf_fe3d_write_vtu: NULL argument");
  int npe = d->nodes_per_element;
  MF_CHECK(npe == 10 || npe == 18, MF_ERR_USAGE, "%s: %d nodes per element (10-node tetrahedra or 18-node wedges)",
           path, npe);
  MF_CALL_GOTO(mf_atomic_open(path, &f, &tmp));
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
             "<UnstructuredGrid>\n<Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n<Points>\n", d->n_nodes, d->n_elements);
  vec_array(f, "reference", 3, d->xyz, d->n_nodes, 3);
  fputs("</Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n", f);
  for (int e = 0; e < d->n_elements; ++e) {
    const int *c = d->conn + (size_t)npe * e;
    for (int a = 0; a < npe; ++a) fprintf(f, "%d%c", c[a], a == npe - 1 ? '\n' : ' ');
  }
  fputs("</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n", f);
  for (int e = 0; e < d->n_elements; ++e) fprintf(f, "%d\n", npe * (e + 1));
  fputs("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n", f);
  for (int e = 0; e < d->n_elements; ++e)                     /* VTK_QUADRATIC_TETRA, VTK_BIQUADRATIC_QUADRATIC_WEDGE */
    fputs(npe == 10 ? "24\n" : "32\n", f);
  fputs("</DataArray>\n</Cells>\n<PointData Vectors=\"displacement\">\n", f);
  vec_array(f, "displacement", 3, d->u, d->n_nodes, 3);
  fputs("<DataArray type=\"Int32\" Name=\"fixed\" format=\"ascii\">\n", f);
  for (int i = 0; i < d->n_nodes; ++i) fprintf(f, "%d\n", d->fixed[i]);
  fputs("</DataArray>\n</PointData>\n<CellData>\n<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n", f);
  for (int e = 0; e < d->n_elements; ++e) fprintf(f, "%d\n", d->region[e]);
  fputs("</DataArray>\n", f);
  vec_array(f, "cauchy_stress", 9, d->sigma, d->n_elements, 9);
  vec_array(f, "magnetization_reference", 3, d->mref, d->n_elements, 3);
  vec_array(f, "magnetization_direction", 3, d->mdir, d->n_elements, 3);
  fputs("</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n", f);
done:
  if (f) {
    int e2 = mf_atomic_close(f, tmp, path, !err);
    if (!err) err = e2;
  }
  return err;
}

/* row i of r written to path: the 2D or the 3D engine's fields */
static int write_row(const mf_model *m, const mf_result *r, int i, int dim, const char *path) {
  int err = 0;
  if (dim == 3) {
    mf_fe3d_fields fl;
    memset(&fl, 0, sizeof fl);
    MF_CALL_GOTO(mf_model_fields3d(m, r, i, &fl));
    err = mf_fe3d_write_vtu(&fl, path);
    mf_fe3d_fields_free(&fl);
  } else {
    mf_fe_fields fl;
    memset(&fl, 0, sizeof fl);
    MF_CALL_GOTO(mf_model_fields(m, r, i, &fl));
    err = mf_fe_write_vtu(&fl, path);
    mf_fe_fields_free(&fl);
  }
done:
  return err;
}

int mf_fe_write_sweep(const mf_model *m, const mf_result *r, const char *dir) {
  int err = 0;
  FILE *f = NULL;
  char *tmp = NULL, path[4096], pvd[4096];
  MF_CHECK(m && r && dir, MF_ERR_USAGE, "mf_fe_write_sweep: NULL argument");
  int dim = mf_model_options_of(m)->dim == 3 ? 3 : 2;
  MF_CHECK(mkdir(dir, 0777) == 0 || errno == EEXIST, MF_ERR_IO, "%s: cannot create the directory: %s", dir, strerror(errno));
  for (int i = 0; i < r->n_rows; ++i) {
    snprintf(path, sizeof path, "%s/step_%04d.vtu", dir, i);
    MF_CALL_GOTO(write_row(m, r, i, dim, path));
  }
  snprintf(pvd, sizeof pvd, "%s/steps.pvd", dir);
  MF_CALL_GOTO(mf_atomic_open(pvd, &f, &tmp));
  fputs("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n", f);
  for (int i = 0; i < r->n_rows; ++i)
    fprintf(f, "<DataSet timestep=\"%.9g\" part=\"0\" file=\"step_%04d.vtu\"/>\n", r->B[i] * 1e3, i);
  fputs("</Collection>\n</VTKFile>\n", f);
done:
  if (f) {
    int e2 = mf_atomic_close(f, tmp, pvd, !err);
    if (!err) err = e2;
  }
  return err;
}
