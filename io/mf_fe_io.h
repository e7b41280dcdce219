/* FE output files (issue 6): VTU per field step and a ParaView .pvd collection.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_FE_IO_H
#define MF_FE_IO_H

#include "mf_engine.h"
#include "mf_table.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Write one FE state as a VTK UnstructuredGrid (.vtu, ASCII XML, m, Pa): quadratic triangles
 *  (VTK type 22), point data "displacement", "pressure", "cauchy_stress" (3x3),
 *  "magnetization_direction", cell data "region". Atomic (temporary file + rename). */
int mf_fe_write_vtu(const mf_fe_fields *f, const char *path);

/** Write every row of an FE result into DIR (created if missing) as step_NNNN.vtu and a
 *  collection DIR/fields.pvd with the field in mT as "timestep". */
int mf_fe_write_sweep(const mf_model *m, const mf_result *r, const char *dir);

/** Picture (PNG or SVG by the extension of @p path, atomic) of FE states f [n] (n >= 1): one
 *  panel per state on a common scale with the deformed P2 triangles coloured by region
 *  (substrate; patches alternating by number), each patch's mean current
 *  magnetization direction as an arrow, the undeformed mesh faint, the field value and the
 *  field direction field_dir [2] (may be NULL); below, when sim != NULL, the fold angles of
 *  sim (columns B_mT, fold<k>_deg) against the field, the recording rec (may be NULL) as
 *  points, the states' fields marked. */
int mf_plot_fe(const mf_fe_fields *f, int n, const double *field_dir, const mf_table *sim, const mf_table *rec,
               const char *title, const char *path);

/** mf_plot_fe of rows [n] (0-based, at most 16) of the result r of the FE model m. */
int mf_plot_fe_rows(const mf_model *m, const mf_result *r, const int *rows, int n, const double *field_dir,
                    const mf_table *sim, const mf_table *rec, const char *title, const char *path);

#ifdef __cplusplus
}
#endif
#endif
