/* 3D meshes of one magnet inside a cubic air box, for the 3D magnetostatics (engine/fe3d/
 * mf_fe3d_mag.h, docs/mss.md "3D magnetostatics"): a sphere, an ellipsoid or a box magnet centred
 * at the origin, its axes along x, y, z, in the box [-L, L]^3; OpenCASCADE solids fragmented so
 * that the magnet's surface conforms, quadratic tetrahedra (TET10) graded from the magnet's size
 * into the air, meshed by gmsh in a process of its own (mesh_isolate.c) as mf_mesh3d_build.
 * Regions "magnet" and "air"; face groups "interface" (the magnet's surface) and "box" (the
 * outer faces).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_MESH3D_MAGNET_H
#define MF_MESH3D_MAGNET_H

#include "mf_core.h"
#include "mf_mesh3d.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  MF_MAGNET3_SPHERE = 0,    /**< radius a[0] */
  MF_MAGNET3_ELLIPSOID = 1, /**< semi-axes a[0], a[1], a[2] along x, y, z */
  MF_MAGNET3_BOX = 2        /**< half-edges a[0], a[1], a[2] */
} mf_magnet3_shape;

/** The box rule: the default half-edge of the air box is this many times the magnet's largest
 *  semi-axis (docs/mss.md, "The air box in 3D": the box grown until the interior field stops
 *  changing). */
#define MF_MAGNET3_BOX_FACTOR 6.0

/** Options of mf_mesh3d_build_magnet; zeros mean the defaults. */
typedef struct {
  int shape;        /**< mf_magnet3_shape */
  double a[3];      /**< m: semi-axes (half-edges of a box magnet); a sphere uses a[0] */
  double box;       /**< m: half-edge L of the air box (0: MF_MAGNET3_BOX_FACTOR x the largest semi-axis) */
  double h;         /**< m: element size in the magnet and on its surface (0: the smallest semi-axis / 3) */
  double grading;   /**< growth of the size with the distance d from the magnet, h + grading d (0: 0.4) */
  double h_max;     /**< m: the largest size, in the air far out (0: L / 3) */
  int straight;     /**< 1: straight-sided elements (mid-edge nodes at the edges' midpoints); 0 (default):
                         curved, the mid-edge nodes of the magnet's surface on the exact surface, except
                         in the elements whose scaled Jacobian would fall below 0.02 (made less curved,
                         their mid-edge nodes moved towards the chords, info->straightened) */
} mf_mesh3d_magnet_options;

/** Mesh the magnet and its air box. MF_ERR_INPUT for non-positive semi-axes or a box that does not
 *  hold the magnet with a margin of at least h, MF_ERR_INTERNAL / MF_ERR_MEMORY when gmsh fails.
 *  *out: mf_mesh3d_destroy. info may be NULL (info->h the magnet's size). */
int mf_mesh3d_build_magnet(const mf_mesh3d_magnet_options *o, mf_mesh3d **out, mf_mesh3d_info *info);

#ifdef __cplusplus
}
#endif
#endif
