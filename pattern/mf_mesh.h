/* magfold meshes: the finite-element mesh of a pattern's 2D cross-section.
 *
 * mf_mesh is opaque. It holds nodes (x, y in m), elements (linear or quadratic triangles
 * and quadrilaterals, node order of gmsh = VTK), one region per element (named:
 * "substrate", "mae:<i>", "air"), an optional piece per element (named: "crease:<k>",
 * "under:<i>", "flap", the crease numbering of docs/architecture.md, 1-based), and boundary edges tagged with
 * group names ("clamp", "end", "air:left", "air:right", "air:top", "air:bottom",
 * "interface:<i>", "interface:substrate", "surface"); an edge appears once per group
 * it belongs to.
 *
 * mf_mesh_build makes one from a pattern through the geometry kernel (mf_geom.h) and
 * gmsh; mf_mesh_create makes one from plain arrays (readers, tests). Nothing here prints.
 *
 * Copyright (C) 2026 the magfold developers. SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_MESH_H
#define MF_MESH_H

#include "mf_core.h"
#include "mf_pattern.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Element types; node order as gmsh and VTK (corners CCW, then edge midpoints
 *  0-1, 1-2, 2-0 (3-0), then the centre for QUAD9). */
typedef enum {
  MF_ELEM_TRI3 = 1,  /**< P1 triangle */
  MF_ELEM_TRI6 = 2,  /**< P2 triangle */
  MF_ELEM_QUAD4 = 3, /**< Q1 quadrilateral */
  MF_ELEM_QUAD8 = 4, /**< serendipity quadratic quadrilateral */
  MF_ELEM_QUAD9 = 5  /**< Q2 (Lagrange, biquadratic) quadrilateral */
} mf_elem_type;

/** Nodes of an element type (0 for an unknown type). */
int mf_elem_n_nodes(int type);
/** Corner nodes of an element type (3 or 4; 0 for an unknown type). */
int mf_elem_n_corners(int type);

typedef struct mf_mesh mf_mesh;

/** A mesh as plain arrays: the input of mf_mesh_create (copied) and the view returned by
 *  mf_mesh_view (pointers owned by the mesh, valid until it is destroyed). 0-based. */
typedef struct {
  int n_nodes;
  const double *xy;            /**< [2 n_nodes]: m */
  int n_elements;
  const int *elem_type;        /**< [n_elements]: mf_elem_type */
  const int *elem_start;       /**< [n_elements + 1]: nodes of element e are
                                    elem_node[elem_start[e] .. elem_start[e+1]) */
  const int *elem_node;
  const int *elem_region;      /**< [n_elements]: 0 .. n_regions-1 */
  const int *elem_piece;       /**< [n_elements]: -1 .. n_pieces-1 (NULL in: all -1) */
  int n_regions;
  const char *const *region_name;
  int n_pieces;
  const char *const *piece_name;
  int n_edges;                 /**< boundary and interface edges */
  const int *edge_node;        /**< [3 n_edges]: ends, then the midpoint (-1 when linear) */
  const int *edge_group;       /**< [n_edges]: 0 .. n_groups-1 */
  int n_groups;
  const char *const *group_name;
} mf_mesh_data;

/** Make a mesh from arrays (deep copy). Checks every index, the node count of every
 *  element and that names are unique; MF_ERR_INPUT with a message otherwise.
 *  *out: mf_mesh_destroy. */
int mf_mesh_create(const mf_mesh_data *d, mf_mesh **out);
/** Free a mesh and set *m to NULL; safe on NULL. */
void mf_mesh_destroy(mf_mesh **m);
/** The mesh's arrays (owned by the mesh). */
void mf_mesh_view(const mf_mesh *m, mf_mesh_data *view);

int mf_mesh_n_nodes(const mf_mesh *m);
int mf_mesh_n_elements(const mf_mesh *m);
/** Index of the region, piece or edge group with this name, or -1. */
int mf_mesh_find_region(const mf_mesh *m, const char *name);
int mf_mesh_find_piece(const mf_mesh *m, const char *name);
int mf_mesh_find_group(const mf_mesh *m, const char *name);

/** Options of mf_mesh_build. Zero values mean "default"; start from
 *  mf_mesh_options_default. */
typedef struct {
  int order;               /**< 1 or 2 (default 2) */
  int quads;               /**< 1: recombine into quadrilaterals (Q2 = QUAD9 at order 2) */
  int serendipity;         /**< with quads and order 2: QUAD8 instead of QUAD9 */
  int no_air;              /**< 1: mesh the structure only */
  double air_ratio[2];     /**< air box / model size along x (strip length) and y (substrate
                                thickness); 0 = Table 3 default (see mf_mesh_defaults) */
  double dof_density;      /**< target nodes per mm^2 in the structure (one DoF of a
                                scalar field per node); 0 = Table 3 default */
  double interface_factor; /**< element size at magnetic interfaces / structure size (0.5) */
  double crease_factor;    /**< element size in creases / structure size (0.7) */
  double far_size;         /**< element size far out in the air, m; 0 = auto */
  double growth;           /**< size growth per unit distance into the air (0.3) */
  int layers;              /**< >= 1: when the density's mesh has fewer than this many elements
                                (at its magnetic-interface size) through the thinnest part
                                (substrate or patch), the structure's rectangles are meshed in
                                structured layers of size thinnest / layers (alternating
                                diagonals, mirror-symmetric about the mid-plane for an even
                                count), graded into the air; the density is then exceeded.
                                0 = size fields only (default) */
  int (*progress)(void *ctx, int pass, int max_passes); /**< after each meshing pass; may be NULL */
  void *ctx;               /**< passed to progress */
} mf_mesh_options;

void mf_mesh_options_default(mf_mesh_options *o);

/** The MAE-composites paper's Table 3 defaults for this pattern: DoF density (per mm^2) and air box
 *  ratios. Monolithic magnetic strip (the cantilever): 11.1, (1, 16) — the box is (16 B,
 *  2 D) with 2 D = 50 mm = the beam length; two patches (two-segment accordion): 14.2,
 *  (4, 16); otherwise (four-segment accordion): 12.9 with triangles, 11.7 with quads,
 *  (4, 16). */
void mf_mesh_defaults(const mf_pattern *p, int quads, double *dof_density, double air_ratio[2]);

/** What mf_mesh_build did. */
typedef struct {
  double h_structure;      /**< m: element size used in the structure bulk */
  double h_far;            /**< m: element size far out in the air */
  double box[4];           /**< m: air box x0, y0, x1, y1 (zeros with no_air) */
  double dof_density;      /**< target, per mm^2 */
  double achieved_density; /**< nodes per mm^2 of the structure */
  int passes;              /**< meshing passes (calibration of the size, plus one for layers) */
  int layers;              /**< elements through the thinnest part when layered, else 0 */
  double h_layer;          /**< m: the layers' size (0 unless layered) */
  double seconds;          /**< wall time of geometry + meshing */
  int n_faces;             /**< faces of the geometric partition */
} mf_mesh_info;

/** Mesh a strip pattern (SI units). The planar partition comes from the geometry kernel:
 *  substrate pieces (each crease, each stretch under a patch, a free flap), patches, the
 *  air box; gmsh meshes it conformingly with size fields refined along magnetic
 *  interfaces and in creases; the structure size is calibrated (at most 5 passes) so that
 *  the structure's node density matches the target within 5 %. Bad geometry (a patch
 *  off the strip, overlapping patches) is MF_ERR_INPUT with "source:line: ..." messages.
 *  info may be NULL. *out: mf_mesh_destroy. */
int mf_mesh_build(const mf_pattern *p, const mf_mesh_options *o, mf_mesh **out, mf_mesh_info *info);

/** Nodes per mm^2 of a uniform P2 triangle mesh whose size is the thinnest part's thickness
 *  (substrate or patch) over `layers`: the density of mf_mesh_build's layered structure. 0 for
 *  no strip or layers <= 0. */
double mf_mesh_layer_density(const mf_pattern *p, int layers);
/** Structure nodes a mesh of pattern p at `density` nodes per mm^2 will have (the density
 *  times the strip's and patches' area; mf_mesh_build meets the density within 5 %). */
double mf_mesh_estimate_nodes(const mf_pattern *p, double density);
/** Refuse (MF_ERR_INPUT, with the estimate, the limit and the way out) work on a mesh of p at
 *  `density` that needs bytes_per_node per structure node (plus gmsh itself when it is not
 *  loaded yet) beyond what mf_memory_headroom leaves. what: "the mesh", "the FE model". */
int mf_mesh_check_memory(const mf_pattern *p, double density, double bytes_per_node, const char *what);
/** Tests only: skip (1) or make (0) mf_mesh_check_memory's refusal, so that a mesh too large for
 *  the memory reaches gmsh (whose failure must still be clean). */
void mf_mesh_skip_memory_check(int skip);

/** Quality and size figures of a mesh. */
typedef struct {
  int n_tri, n_quad, n_nodes, n_corner_nodes;
  int order;               /**< 1 or 2 (2 when any element is quadratic) */
  int n_structure_nodes;   /**< nodes of non-air elements */
  int n_structure_corners; /**< corner nodes of non-air elements (P1 pressure) */
  long dofs_mechanics;     /**< 2 n_structure_nodes (+ n_structure_corners at order 2) */
  long dofs_magnetics;     /**< n_nodes: one potential per node of every region */
  double area_structure, area_air; /**< m^2 */
  double q_min, q_mean;    /**< triangles: radius ratio 2 r / R; quads: min scaled Jacobian
                                at the corners; 1 = ideal */
  double min_angle_deg;    /**< smallest corner angle */
  double max_angle_deg;    /**< largest corner angle */
  int n_bad;               /**< elements with quality below 0.2 */
} mf_mesh_stats;

/** Compute stats of a mesh. */
int mf_mesh_quality(const mf_mesh *m, mf_mesh_stats *s);
/** Area of element e (m^2; straight-sided: the polygon of its corners). */
double mf_mesh_element_area(const mf_mesh *m, int e);

#ifdef __cplusplus
}
#endif
#endif
