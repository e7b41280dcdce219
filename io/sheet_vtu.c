/* Folded sheets as VTU files (one per state) and a .pvd collection.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L /* mkdir */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "mf_io.h"
#include "mf_sheet_io.h"

static int write_one(const mf_sheet *s, const double *x, const int *patch_of, const char *path) {
  int err = 0, nv = mf_sheet_n_vertices(s), nt;
  const int *tri, *tf;
  FILE *f = NULL;
  char *tmp = NULL;
  mf_sheet_triangles(s, &tri, &tf, &nt);
  MF_CALL_GOTO(mf_atomic_open(path, &f, &tmp));
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
             "<UnstructuredGrid>\n<Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n<Points>\n"
             "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n", nv, nt);
  for (int i = 0; i < nv; ++i) fprintf(f, "%.12g %.12g %.12g\n", x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  fputs("</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n", f);
  for (int t = 0; t < nt; ++t) fprintf(f, "%d %d %d\n", tri[3 * t], tri[3 * t + 1], tri[3 * t + 2]);
  fputs("</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n", f);
  for (int t = 0; t < nt; ++t) fprintf(f, "%d\n", 3 * (t + 1));
  fputs("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n", f);
  for (int t = 0; t < nt; ++t) fputs("5\n", f);
  fputs("</DataArray>\n</Cells>\n<PointData Vectors=\"displacement\">\n"
        "<DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" format=\"ascii\">\n", f);
  for (int i = 0; i < nv; ++i) {
    double xy[2];
    mf_sheet_vertex(s, i, xy);
    fprintf(f, "%.12g %.12g %.12g\n", x[3 * i] - xy[0], x[3 * i + 1] - xy[1], x[3 * i + 2]);
  }
  fputs("</DataArray>\n</PointData>\n<CellData>\n<DataArray type=\"Int32\" Name=\"face\" format=\"ascii\">\n", f);
  for (int t = 0; t < nt; ++t) fprintf(f, "%d\n", tf[t]);
  fputs("</DataArray>\n<DataArray type=\"Int32\" Name=\"patch\" format=\"ascii\">\n", f);
  for (int t = 0; t < nt; ++t) fprintf(f, "%d\n", patch_of[t]);
  fputs("</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n", f);
done:
  if (f) {
    int e2 = mf_atomic_close(f, tmp, path, !err);
    if (!err) err = e2;
  }
  return err;
}

/* point-in-polygon (even-odd) */
static int inside(const mf_sheet_patch *q, double x, double y) {
  int in = 0;
  for (int i = 0, j = q->n - 1; i < q->n; j = i++)
    if ((q->xy[i][1] > y) != (q->xy[j][1] > y) &&
        x < (q->xy[j][0] - q->xy[i][0]) * (y - q->xy[i][1]) / (q->xy[j][1] - q->xy[i][1]) + q->xy[i][0])
      in = !in;
  return in;
}

int mf_sheet_write_vtu(const mf_sheet *s, const double *xyz, const double *B, int n, const char *dir) {
  int err = 0, nt, nv;
  const int *tri, *tf;
  FILE *f = NULL;
  char *tmp = NULL, path[4096], pvd[4096];
  int *patch_of = NULL;
  MF_CHECK(s && xyz && B && dir && n >= 0, MF_ERR_USAGE, "mf_sheet_write_vtu: NULL argument");
  mf_sheet_triangles(s, &tri, &tf, &nt);
  MF_CHECK(nt > 0, MF_ERR_USAGE, "mf_sheet_write_vtu: the sheet is not triangulated");
  nv = mf_sheet_n_vertices(s);
  MF_CHECK(mkdir(dir, 0777) == 0 || errno == EEXIST, MF_ERR_IO, "%s: cannot create the directory: %s", dir, strerror(errno));
  MF_MALLOC_GOTO(patch_of, nt, int);
  for (int t = 0; t < nt; ++t) {
    double c[2] = {0, 0}, xy[2];
    for (int k = 0; k < 3; ++k) {
      mf_sheet_vertex(s, tri[3 * t + k], xy);
      c[0] += xy[0] / 3; c[1] += xy[1] / 3;
    }
    patch_of[t] = -1;
    for (int q = 0; q < mf_sheet_n_patches(s) && patch_of[t] < 0; ++q)
      if (inside(mf_sheet_patch_get(s, q), c[0], c[1])) patch_of[t] = q;
  }
  for (int i = 0; i < n; ++i) {
    snprintf(path, sizeof path, "%s/step_%04d.vtu", dir, i);
    MF_CALL_GOTO(write_one(s, xyz + (size_t)i * 3 * (size_t)nv, patch_of, path));
  }
  snprintf(pvd, sizeof pvd, "%s/steps.pvd", dir);
  MF_CALL_GOTO(mf_atomic_open(pvd, &f, &tmp));
  fputs("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n", f);
  for (int i = 0; i < n; ++i) fprintf(f, "<DataSet timestep=\"%.9g\" part=\"0\" file=\"step_%04d.vtu\"/>\n", B[i] * 1e3, i);
  fputs("</Collection>\n</VTKFile>\n", f);
done:
  mf_free(patch_of);
  if (f) {
    int e2 = mf_atomic_close(f, tmp, pvd, !err);
    if (!err) err = e2;
  }
  return err;
}
