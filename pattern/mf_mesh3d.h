/* magfold 3D meshes: the solid of a strip pattern for the 3D finite elements (docs/fe3d.md).
 *
 * mf_mesh3d is opaque. It holds nodes (x, y, z in m: x along the strip, y through its
 * thickness, the substrate in 0 <= y <= thickness, z across its width, centred), tetrahedra
 * (linear or quadratic, gmsh's node order), one region per element ("substrate", "mae:<i>",
 * 1-based as the 2D mesh's), and boundary triangles tagged with group names ("clamp": the
 * substrate's face x = 0, "end": its face x = length, "interface:<i>": patch i's face bonded
 * to the substrate, "surface": every face on the outside); a triangle appears once per group
 * it belongs to. With an air box (mf_mesh3d_options.air) the mesh also holds the air around the
 * strip, region "air" after the others, its outer faces the group "box"; "surface", "clamp" and
 * "end" still name the structure's faces (now shared with the air).
 *
 * A sheet's mesh (mf_mesh3d_build_sheet) is in the sheet's frame instead (x, y in the flat sheet,
 * z through the thickness, the panels in 0 <= z <= t), of 18-node wedges, with regions
 * "panel:<f>", "crease:<k>", "mae:<i>" and quadrilateral or triangular faces (below).
 *
 * mf_mesh3d_build makes one with gmsh's OpenCASCADE kernel (the substrate and the patches as
 * boxes, fragmented so that the interfaces conform), in a process of its own as the 2D
 * mesher (mesh_isolate.c). Nothing here prints.
 *
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_MESH3D_H
#define MF_MESH3D_H

#include "mf_core.h"
#include "mf_pattern.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Element types of a 3D mesh; node order as gmsh (corners, then the edge midpoints 0-1, 1-2,
 *  2-0, 3-0, 3-2, 3-1 for TET10; corners, then 0-1, 1-2, 2-0 for TRI6). */
typedef enum {
  MF_ELEM3_TET4 = 1,   /**< P1 tetrahedron (faces TRI3) */
  MF_ELEM3_TET10 = 2,  /**< P2 tetrahedron (faces TRI6) */
  MF_ELEM3_WEDGE18 = 3 /**< biquadratic-quadratic wedge (sheets), VTK_BIQUADRATIC_QUADRATIC_WEDGE's order:
                            bottom triangle 0 1 2 (counter-clockwise from above), top 3 4 5, edge
                            nodes 0-1 1-2 2-0 3-4 4-5 5-3 0-3 1-4 2-5, centres of the quadrilaterals
                            (0 1 4 3) (1 2 5 4) (2 0 3 5); faces in 9 slots: a QUAD9 (corners
                            counter-clockwise seen from outside, edge nodes 0-1 1-2 2-3 3-0, centre) or
                            a TRI6 with slots 6-8 = -1 */
} mf_elem3_type;

typedef struct mf_mesh3d mf_mesh3d;

/** The mesh's arrays (pointers owned by the mesh, valid until it is destroyed). 0-based. */
typedef struct {
  int n_nodes;
  const double *xyz;           /**< [3 n_nodes]: m */
  int type;                    /**< mf_elem3_type of every element */
  int nodes_per_element;       /**< 4 or 10 */
  int n_elements;
  const int *elem_node;        /**< [nodes_per_element n_elements] */
  const int *elem_region;      /**< [n_elements]: 0 .. n_regions-1 */
  int n_regions;
  const char *const *region_name;
  int nodes_per_face;          /**< 3 or 6 */
  int n_faces;                 /**< boundary and interface triangles */
  const int *face_node;        /**< [nodes_per_face n_faces] */
  const int *face_group;       /**< [n_faces]: 0 .. n_groups-1 */
  int n_groups;
  const char *const *group_name;
} mf_mesh3d_data;

/** Options of mf_mesh3d_build; zeros mean the defaults. */
typedef struct {
  int order;      /**< 1 or 2 (default 2) */
  int layers;     /**< elements through the thinnest layer (the substrate or a patch): the size
                       h = thinnest / layers, everywhere (default 2 at order 2, 4 at order 1) */
  double h;       /**< m: the element size, overriding layers (0: from layers). Sheets: the
                       in-plane size in the panels (0: twice the panel thickness) */
  int across;     /**< sheets: quadratic elements across the narrowest crease strip (default 4;
                       at 2 a crease's fold stiffness comes out 19 % high at nu = 0.45, docs/fe3d.md):
                       the in-plane size in and near the creases is min(h, width / across) */
  double air;     /**< strips: the margin of an air box around the straight strip, as a multiple of
                       its length L (0: no air). The box is the bounding box of the substrate and the
                       patches widened by air L on all six sides, fragmented with them so that the
                       structure's outer faces conform with the air; region "air" (the last), face
                       group "box" (its six outer faces). Refused for sheets and for
                       a margin air L below the element size h */
  double air_grading; /**< strips with air: growth of the element size per unit distance d from the
                       structure, size h + air_grading d in the air (default 0.4; dimensionless) */
  double air_h_max;   /**< m, strips with air: the largest element size in the air (default L / 2,
                       at least h) */
} mf_mesh3d_options;

void mf_mesh3d_options_default(mf_mesh3d_options *o);

/** What mf_mesh3d_build did. */
typedef struct {
  double h;          /**< m: the element size asked of gmsh */
  double thinnest;   /**< m: the thinnest layer */
  int volumes;       /**< gmsh volumes after fragmentation (sheets: 2D surfaces) */
  double seconds;    /**< wall time */
  double h_crease;   /**< m, sheets: the in-plane size in and near the crease strips */
  int levels;        /**< sheets: node levels through the thickness (2 per quadratic layer + 1) */
  int straightened;  /**< a magnet's mesh (mf_mesh3d_magnet.h): curved elements made less curved */
  int air_elements;  /**< strips with an air box: the elements in the region "air" */
  double air_h_max;  /**< m, strips with an air box: the largest size asked of gmsh in the air */
} mf_mesh3d_info;

/** Mesh a strip pattern in 3D (a sheet pattern: mf_mesh3d_build_sheet) (its width the pattern's strip width; patches across the whole
 *  width). MF_ERR_INPUT for a pattern without a strip or with overlapping patches on a face,
 *  MF_ERR_MEMORY / MF_ERR_INTERNAL when gmsh fails (the message says which). *out:
 *  mf_mesh3d_destroy. info may be NULL. */
int mf_mesh3d_build(const mf_pattern *p, const mf_mesh3d_options *o, mf_mesh3d **out, mf_mesh3d_info *info);

/** Mesh a sheet pattern in 3D (docs/fe3d.md, "The mesh of a sheet"): its faces shrunk by half
 *  their creases' widths and extruded to the sheet thickness t (0 <= z <= t), each crease's
 *  strip to its own thickness t_c centred on the panels' mid-surface, patches on top
 *  (t <= z <= t + thickness) over their face's shrunk panel; 18-node wedges, conforming, every
 *  slab bound a node level, each gap cut into ceil(gap / (t / layers)) layers (layers default
 *  2); in-plane size o->h (default 2 t) in the panels, min(h, narrowest width / across) (across
 *  default 4) in and
 *  near the strips. Regions "panel:<f>" (0-based face), "crease:<k>" (1-based crease number),
 *  "mae:<i>" (1-based patch); face groups "surface" (the outside), and with supports "support",
 *  "fix:face:<f>" (the fixed panel's bottom faces), "fix:vertex:<id>" (the outside faces at the
 *  vertex's column of nodes). MF_ERR_INPUT for cuts, non-convex faces, creases wider than their
 *  faces, order 1. mf_mesh3d_build calls it for a pattern with a sheet. *out: mf_mesh3d_destroy. */
int mf_mesh3d_build_sheet(const mf_pattern *p, const mf_mesh3d_options *o, mf_mesh3d **out, mf_mesh3d_info *info);

/** Make a mesh from arrays (deep copy; every index checked). *out: mf_mesh3d_destroy. */
int mf_mesh3d_create(const mf_mesh3d_data *d, mf_mesh3d **out);

/** Free a mesh and set *m to NULL; safe on NULL. */
void mf_mesh3d_destroy(mf_mesh3d **m);

/** The mesh's arrays. */
void mf_mesh3d_view(const mf_mesh3d *m, mf_mesh3d_data *view);

/** Index of the region or face group with this name, or -1. */
int mf_mesh3d_find_region(const mf_mesh3d *m, const char *name);
int mf_mesh3d_find_group(const mf_mesh3d *m, const char *name);

#ifdef __cplusplus
}
#endif
#endif
