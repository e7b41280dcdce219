/* A uniform grid over points (internal to pattern/): the points within a distance of a query
 * in expected O(1) each, so that snapping and merging n points costs O(n), not O(n^2).
 *
 * Cells are squares of side h; point i lies in cell (floor((x - x0) / h), floor((y - y0) / h)).
 * A point within h of (x, y) lies in the 3 x 3 block of cells around that of (x, y):
 *
 *   long long cx, cy;
 *   mf_ptgrid_cell(&g, x, y, &cx, &cy);
 *   for (int dx = -1; dx <= 1; ++dx)
 *     for (int dy = -1; dy <= 1; ++dy)
 *       for (int i = mf_ptgrid_first(&g, cx + dx, cy + dy); i >= 0; i = mf_ptgrid_next(&g, i, cx + dx, cy + dy))
 *         ...   (points of that cell, in increasing index)
 *
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_PT_GRID_H
#define MF_PT_GRID_H

#include "mf_core.h"

typedef struct {
  double h, x0, y0;
  int n, nb;             /* points; buckets (a power of two) */
  long long *cx, *cy;    /* [n] each point's cell */
  int *head, *next;      /* [nb] first point of each bucket, [n] the next point in its bucket (-1 ends) */
} mf_ptgrid;

/** Build the grid of the n points xy[2n] with cells of side h (> 0, finite; a cell index must
 *  fit a 64-bit integer: |x - x0| / h < 2^62). The points are not copied. Free with
 *  mf_ptgrid_free. */
int mf_ptgrid_create(mf_ptgrid *g, const double *xy, int n, double h);
void mf_ptgrid_free(mf_ptgrid *g);
/** The cell of a point. */
void mf_ptgrid_cell(const mf_ptgrid *g, double x, double y, long long *cx, long long *cy);
/** The first point of cell (cx, cy), or -1; the next one after point i, or -1. */
int mf_ptgrid_first(const mf_ptgrid *g, long long cx, long long cy);
int mf_ptgrid_next(const mf_ptgrid *g, int i, long long cx, long long cy);

#endif
