/* Pictures and VTU files of folded sheets (issue 8). Plain geometry in, files out: no physics.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_SHEET_IO_H
#define MF_SHEET_IO_H

#include "mf_core.h"
#include "mf_sheet.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Draw the folded sheet in an axonometric view, one panel per state: faces shaded by their
 *  normal (painter's order by depth; top side pale blue, bottom side tan), creases coloured
 *  (mountain red, valley blue, flat/unassigned grey), patches drawn on their faces with the
 *  direction of their turned magnetization, an axis triad and the field arrow.
 *  s: the (triangulated) sheet; xyz[i]: [3 n_vertices] positions (m) of state i; B[i]: field
 *  (T) of state i along fdir [3]; n: 1 .. 12 states. path: .png or .svg (written atomically). */
int mf_plot_sheet(const mf_sheet *s, const double *const *xyz, const double *B, int n, const double fdir[3],
                  const char *title, const char *path);

/** Write one VTU per state (the folded triangles, point data "displacement" in m, cell data
 *  "face" and "patch" (patch index covering the triangle's centroid, -1 none)) and a
 *  DIR/sheet.pvd collection indexed by the field in mT. xyz: [n (3 n_vertices)] row-major. */
int mf_sheet_write_vtu(const mf_sheet *s, const double *xyz, const double *B, int n, const char *dir);

#ifdef __cplusplus
}
#endif
#endif
