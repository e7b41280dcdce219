/* FE output files (issue 6): VTU per field step and a ParaView .pvd collection.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_FE_IO_H
#define MF_FE_IO_H

#include "mf_engine.h"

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

#ifdef __cplusplus
}
#endif
#endif
