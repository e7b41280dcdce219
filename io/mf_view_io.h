/* The interactive 3D viewer: one self-contained HTML file (WebGL, no network) with the folded
 * structure at every field step of a sweep. Plain geometry in, a file out: no physics.
 * docs/cli.md, "--html".
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_VIEW_IO_H
#define MF_VIEW_IO_H

#include "mf_core.h"
#include "mf_engine.h"
#include "mf_pattern.h"
#include "mf_shape.h"
#include "mf_sheet.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What every viewer page shows beside the geometry: the field steps and the fold angles. */
typedef struct {
  int n_frames;         /**< field steps (rows), >= 1 */
  const double *B;      /**< [n_frames] T: each step's field along the pattern's field direction */
  int n_creases;        /**< creases of the model (may be 0) */
  const double *fold;   /**< [n_frames * n_creases] rad, row-major (NULL when n_creases is 0) */
  const char *title;    /**< the page's title (NULL: "magfold") */
  const char *engine;   /**< the engine's title for the page ("MEK", "sheet", ...; may be NULL) */
  /** sheets and MEK strips (NULL: none): each crease's bending energy 1/2 k (rho - rho0)^2 at each
   *  step, [n_frames * n_creases] J row-major, and its stiffness k [n_creases] N m/rad; the page
   *  colours each crease's edges by it (the "bending energy" colour map) */
  const double *crease_energy;
  const double *crease_k;
  /** each step's negative Hessian eigenvalues [n_frames] (NULL: unknown): the steps with some are
   *  unstable equilibria (an arc-length path's), drawn dashed in the fold-vs-field plot */
  const int *n_negative;
} mf_view_steps;

/** A folded sheet at every step into an HTML viewer at path (written atomically): the triangles
 *  (top side pale blue, bottom tan), edges coloured by assignment (the colours of mf_plot_sheet),
 *  patches coloured by magnetization with arrows along their turned magnetization, fixed faces
 *  and vertices, the field direction fdir [3] and gravity g [3] (m/s^2; NULL or zero: none).
 *  s: the triangulated sheet; xyz [n_frames][3 n_vertices] m, sheet frame. */
int mf_view_sheet_html(const mf_sheet *s, const double *xyz, const double fdir[3], const double *g,
                       const mf_view_steps *steps, const char *path);

/** A strip at every step into an HTML viewer at path (written atomically): each shape's
 *  mid-line as a band of the strip's thickness extruded over its width (pattern frame: x along
 *  the strip, y through it, z across), the bare-substrate creases coloured mountain / valley by
 *  the pattern's labels, patches as boxes coloured by magnetization with their arrows, the
 *  supports, the field and gravity. shapes [n_frames] (mf_model_shape of each row; equal counts of
 *  mid-line points and patches); p: the pattern (strip width, creases and their labels). */
int mf_view_strip_html(const mf_pattern *p, const mf_shape *shapes, const mf_view_steps *steps, const char *path);

/** A 2D FE strip's deformed mesh extruded over the strip's width, step by step: the P2 triangles
 *  drawn through their corner nodes, coloured by region (substrate grey, the bare-substrate creases
 *  mountain / valley by the pattern's labels, patches by their written magnetization), the crease
 *  elements' outline, an arrow per patch along its mean current magnetization, the clamped nodes.
 *  create: the topology from the fields of the first step f0 (mf_model_fields) for n_frames
 *  steps; set_step: step k's positions from its fields (same mesh); write: the page, atomically. */
typedef struct mf_view_fe mf_view_fe;
int mf_view_fe_create(const mf_pattern *p, const mf_fe_fields *f0, const double field_dir[2], int n_frames,
                      mf_view_fe **out);
int mf_view_fe_set_step(mf_view_fe *v, int k, const mf_fe_fields *f);
int mf_view_fe_write_html(const mf_view_fe *v, const mf_view_steps *steps, const char *path);
/** Step k's magnetic field on the section z = 0 (the strip's mid-width plane), from a Maxwell-stress
 *  model's mf_model_field_view of the same row: the field mesh's P2 triangles around the structure
 *  (every corner within a quarter of the structure's largest side of its reference bounding box;
 *  chosen at the first call), at their moved positions, coloured by |B| of the nodal mean B (mT,
 *  as the field VTU's) up to the largest element-centre |B| of those triangles over the steps (the
 *  --plot picture's bar; nodes above it take its top colour). The page's "|B| on the section"
 *  colour map. Optional; once given, every step needs it, on the same field mesh. */
int mf_view_fe_set_field(mf_view_fe *v, int k, const mf_field_view *fv);
/** The same for a 3D FE state (a strip's tetrahedra or a sheet's wedges, mf_model_fields3d): the
 *  outer surface (mf_fe3d_surface_triangles) coloured by region (patches by their written
 *  magnetization, a sheet's crease strips and a strip's bare-substrate creases mountain / valley),
 *  the solid's edges dark, the creases' borders in their colour, an arrow per patch along its mean
 *  current magnetization, the fixed nodes. s: the pattern's sheet (NULL for a strip). Written and
 *  freed with mf_view_fe_write_html and mf_view_fe_destroy. */
int mf_view_fe3d_create(const mf_pattern *p, const mf_fe3d_fields *f0, int n_frames, mf_view_fe **out);
int mf_view_fe3d_set_step(mf_view_fe *v, int k, const mf_fe3d_fields *f);
/** Free the viewer and set *v to NULL; safe on NULL. */
void mf_view_fe_destroy(mf_view_fe **v);

/** The viewer's page template (io/viewer/view.html, embedded at build time; a static string). */
const char *mf_view_template(void);

#ifdef __cplusplus
}
#endif
#endif
