/* A deformed strip as plain geometry, for pictures and exports (engine -> io).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_SHAPE_H
#define MF_SHAPE_H

#ifdef __cplusplus
extern "C" {
#endif

/** Geometry of one deformed state. All lengths in m, in the pattern frame (docs/architecture.md).
 *  Arrays are owned by the shape: free with mf_shape_free. */
typedef struct {
  int n_center;        /**< points on the substrate's mid-thickness line */
  double *center;      /**< [2 n_center] x, y from the supported start to the free end */
  double thickness;    /**< substrate thickness (drawn as a band about the mid-line) */
  int magnetic_strip;  /**< 1 for a monolithic magnetic strip (draw the band as magnet) */
  int n_patches;
  double *patch_corners; /**< [8 n_patches]: 4 corners (x, y) per patch, counterclockwise */
  double *patch_ref_dir; /**< [2 n_patches]: reference magnetization direction (for colour) */
  int n_arrows;
  double *arrow_base;  /**< [2 n_arrows] centre of each magnetization arrow */
  double *arrow_dir;   /**< [2 n_arrows] current unit magnetization direction */
  double field_dir[2]; /**< unit direction of the applied field */
  double B;            /**< field magnitude, T */
  double gravity[2];   /**< m/s^2: the body-force acceleration acting (0 0 without gravity) */
  int end_support;     /**< 1 when the free end is clamped or its displacement prescribed */
} mf_shape;

/** Free the arrays of a shape and zero it; safe on a zeroed shape. */
void mf_shape_free(mf_shape *s);

#ifdef __cplusplus
}
#endif
#endif
