/* FE output files: VTU per field step and a ParaView .pvd collection.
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

/** Write one 3D FE state as a VTK UnstructuredGrid (.vtu, ASCII XML, m, Pa): quadratic tetrahedra
 *  (VTK type 24) or, for a sheet, biquadratic-quadratic wedges (type 32) by f->nodes_per_element
 *  (10 or 18; else MF_ERR_USAGE), point data "displacement", "fixed", cell data "region", "cauchy_stress" (3x3,
 *  the element's mean), "magnetization_reference", "magnetization_direction". Atomic. */
int mf_fe3d_write_vtu(const mf_fe3d_fields *f, const char *path);

/** Write every row of an FE result (2D or 3D) into DIR (created if missing) as step_NNNN.vtu and
 *  a collection DIR/steps.pvd with the field in mT as "timestep". */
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

/* ---- 3D FE pictures (io/solid_plot.c) ---- */

/** Picture (PNG or SVG by the extension of @p path, atomic) of 3D FE states f [n] (1 to 12, one
 *  mesh of 10-node tetrahedra or 18-node wedges): one panel per state on a common scale, the
 *  deformed solid seen obliquely. A strip (f->sheet 0): the bending plane x-y facing the viewer,
 *  tilted 30 degrees about x to show the top face and the width z (x at full length across the
 *  page, y up at cos 30 = 0.87 of it); a sheet (1): from above at 32 degrees elevation, azimuth
 *  -60 degrees, as mf_plot_sheet. The outer surface (element faces of one element only) is drawn
 *  as four flat Lambert-shaded triangles per 6-node face (eight per 9-node quadrilateral), far to
 *  near, filled by each element's written magnetization direction (mf_plot_mag_colour3; grey
 *  where not magnetic, a sheet's crease strips a darker grey) with the key; the solid's edges
 *  dark, region borders lighter, the undeformed edges faint and dashed; a strip's clamped ends as
 *  hatched walls, a sheet's fixed nodes as hatched blocks beneath them; the current magnetization
 *  as arrows; the field value and direction per panel, gravity when it acts, an axis triad and a
 *  scale bar (mm, true for lengths parallel to the page: along x for a strip). The states are
 *  only read. */
int mf_plot_fe3d(const mf_fe3d_fields *f, int n, const char *title, const char *path);

/** The outer surface mf_plot_fe3d draws of f's reference mesh: the element faces that belong to one
 *  element only, as counts of 6-node triangles n_tri and 9-node quadrilaterals n_quad (a sheet's
 *  wedges), and their total reference area (m^2: the flat triangles through the mid-side and
 *  centre nodes the picture paints, 4 per triangle, 8 per quadrilateral). Outputs may be NULL. */
int mf_plot_fe3d_surface(const mf_fe3d_fields *f, int *n_tri, int *n_quad, double *area);

/** That outer surface as flat triangles through the nodes (4 per 6-node triangle, 8 per 9-node
 *  quadrilateral), turned outwards in the reference configuration: *tri [3 *n] node numbers, *elem
 *  [*n] the element of each, *sharp [3 *n] for side j (from corner j to j + 1) of each: 1 an edge of
 *  the solid (faces meeting at more than 30 degrees), 2 a border between regions, 0 neither. The
 *  arrays are the caller's (mf_free). */
int mf_fe3d_surface_triangles(const mf_fe3d_fields *f, int **tri, int **elem, unsigned char **sharp, int *n);

/** mf_plot_fe3d of rows [n] (0-based, 1 to 12) of the result r of the 3D FE model m. */
int mf_plot_fe3d_rows(const mf_model *m, const mf_result *r, const int *rows, int n, const char *title, const char *path);

/* ---- the Maxwell-surface-stress method (io/plot_field.c) ---- */

/** Picture (PNG or SVG, atomic) of rows [n] (0-based, 1 to 16) of the result r of an FE model
 *  made with fe_method = MF_FE_MSS: per row, on the deformed structure, the field lines
 *  (level lines of A_z), |B| shading, the magnetization arrows and the Maxwell traction
 *  arrows on the magnetic interfaces (figures 6, 8, 10 of the MAE-composites paper). The field of each
 *  row is solved again on its configuration. */
int mf_plot_mss_rows(mf_model *m, const mf_result *r, const int *rows, int n, const char *title, const char *path);

/** Write the field of every row of an MSS result into DIR (created if missing) as
 *  field_NNNN.vtu (whole mesh with air, deformed: A_z, nodal B (T) and H (A/m), Maxwell nodal
 *  forces (N), cell region and magnetization (A/m)) and DIR/field.pvd ("timestep" = mT). */
int mf_mss_write_sweep(mf_model *m, const mf_result *r, const char *dir);

/** One line on the staggered iterations and the field-solve share of an MSS model's last
 *  sweep into buf [n]; 0, or MF_ERR_USAGE when the model does not use the MSS. */
int mf_mss_summary(const mf_model *m, char *buf, size_t n);

#ifdef __cplusplus
}
#endif
#endif
