/* magfold geometry kernel: planar arrangements of labelled polygons and segments.
 *
 * A C interface over CGAL (pattern/geom_cgal.cpp: exact predicates and exact
 * constructions, Epeck). The caller adds closed polygons (each with a region label) and
 * open segments (each with a curve label, e.g. crease lines of a sheet); mf_geom_build
 * computes the planar partition they induce — every intersection, every overlap of
 * edges, every touching vertex is found exactly — and returns:
 *
 *   - vertices (x, y), in the caller's units;
 *   - edges (two vertex indices), each with the faces on its left and right and the
 *     list of input curves it came from (polygon edges and segments that overlap are
 *     merged into one edge carrying all their sources);
 *   - faces: the bounded faces of the partition, each with its outer boundary loop (CCW)
 *     and its holes (CW), as signed edge references, and the list of input polygons that
 *     cover it. The face's label is the label of its topmost cover (the polygon added
 *     last), or -1 for a face no polygon covers (a hole).
 *
 * Robustness: input coordinates are doubles; vertices closer than the snap tolerance
 * are merged, and a vertex closer than it to an edge is put on that edge, before the
 * exact arrangement is built, so that a patch "flush" with a strip end up to rounding
 * does not leave a sliver. Output coordinates are the exact vertices rounded to double.
 *
 * Errors: every function returns 0 or an mf_errcode and records a message with
 * mf_error_set. No C++ exception crosses this interface.
 *
 * Copyright (C) 2026 the magfold developers. SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_GEOM_H
#define MF_GEOM_H

#include "mf_core.h"

#ifdef __cplusplus
extern "C" {
#endif

/** An arrangement under construction (opaque). */
typedef struct mf_geom mf_geom;

/** The planar partition computed by mf_geom_build. All arrays are owned by the
 *  partition and freed by mf_geom_free_partition. Indices are 0-based. */
typedef struct {
  int n_vertices;
  double *xy;            /**< [2 n_vertices]: vertex coordinates */
  int n_edges;
  int *edge_v;           /**< [2 n_edges]: start and end vertex of each edge */
  int *edge_face;        /**< [2 n_edges]: face on the left and on the right of the edge
                              (start -> end); -1 = the unbounded outside. Equal entries
                              mark an edge inside a face (a slit): mesh it as embedded. */
  int *edge_src_start;   /**< [n_edges + 1]: sources of edge e are
                              edge_src[edge_src_start[e] .. edge_src_start[e+1]) */
  int *edge_src;         /**< input curve ids (mf_geom_curve_polygon / _label tell
                              where each came from), ascending */
  int n_faces;
  int *face_label;       /**< [n_faces]: label of the topmost covering polygon, -1 = none */
  int *face_cover_start; /**< [n_faces + 1] */
  int *face_cover;       /**< polygon indices covering each face, ascending */
  int *face_loop_start;  /**< [n_faces + 1]: loops of face f are
                              loop index face_loop_start[f] .. face_loop_start[f+1]-1;
                              the first is the outer boundary (CCW), the others holes (CW) */
  int n_loops;
  int *loop_start;       /**< [n_loops + 1]: signed edges of loop l are
                              loop_edge[loop_start[l] .. loop_start[l+1]) */
  int *loop_edge;        /**< +(e+1): edge e traversed start -> end; -(e+1): end -> start.
                              Slits are left out, so where a slit joins two parts of a
                              face's boundary (an island of edges tied to the outer loop
                              by one edge) consecutive edges do not share a vertex */
  double *face_area;     /**< [n_faces]: area (outer minus holes), computed exactly then
                              rounded */
} mf_geom_partition;

/** Create an empty arrangement. `snap` is the snap tolerance in the caller's length unit
 *  (>= 0; e.g. 1e-9 times the model size). *out: mf_geom_destroy. */
int mf_geom_create(double snap, mf_geom **out);
/** Free the arrangement and set *g to NULL; safe on NULL. */
void mf_geom_destroy(mf_geom **g);

/** Add a simple closed polygon of n >= 3 vertices xy[2n] (either orientation; it is
 *  reoriented CCW), with a region label (>= 0). Returns its polygon index in *index (may
 *  be NULL). Each of its n edges becomes an input curve (consecutive ids, edge 0 first;
 *  mf_geom_curve_polygon maps an id back). A self-intersecting or degenerate polygon is refused
 *  (MF_ERR_INPUT) with a message naming `what` (e.g. "patch 2"), copied. */
int mf_geom_add_polygon(mf_geom *g, const double *xy, int n, int label, const char *what, int *index);
/** Add an open segment (x0,y0)-(x1,y1) of non-zero length with a curve label, e.g. a
 *  crease line; it cuts the faces it crosses. *curve receives its input curve id. */
int mf_geom_add_segment(mf_geom *g, const double xy[4], int label, const char *what, int *curve);

/** For an input curve id: the polygon it belongs to (-1 for a segment), and its label
 *  (the polygon's region label, or the segment's curve label). */
int mf_geom_curve_polygon(const mf_geom *g, int curve);
int mf_geom_curve_label(const mf_geom *g, int curve);

/** Compute the planar partition of everything added. *out: mf_geom_free_partition.
 *  The arrangement stays valid: more input may be added and build called again. */
int mf_geom_build(const mf_geom *g, mf_geom_partition **out);
/** Free a partition and set *p to NULL; safe on NULL. */
void mf_geom_free_partition(mf_geom_partition **p);

/** Constrained Delaunay triangulation of n distinct points xy[2n] with n_seg constraint
 *  segments seg[2 n_seg] (vertex index pairs) that may touch only at their ends (a point on
 *  a segment splits it; crossing segments are refused, MF_ERR_INPUT). No points are added.
 *  *tri receives [3 *n_tri] vertex indices, every finite triangle of the convex hull, CCW;
 *  free it with mf_free. Exact predicates (Epick). */
int mf_geom_triangulate(const double *xy, int n, const int *seg, int n_seg, int **tri, int *n_tri);

#ifdef __cplusplus
}
#endif
#endif
