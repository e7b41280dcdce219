/* magfold I/O for the design verb: the before/after picture and crease layouts (creases
 * given by position on a strip without patches, for `magfold design --from-assignment`).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_DESIGN_IO_H
#define MF_DESIGN_IO_H

#include "mf_core.h"
#include "mf_pattern.h"
#include "mf_shape.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A crease given by position: <crease index="k" at="..." width="..." assignment="..."/>. */
typedef struct {
  int index;               /**< 1-based */
  double at, width;        /**< m (converted from the file's units) */
  mf_assignment assignment;
  double target;           /**< rad; NaN = none */
  int line;
} mf_layout_crease;

/** Read a crease layout: a pattern file whose strip has no patches and whose <crease>
 *  elements carry at= and width= (docs/pattern-format.md, "Crease layouts"). *out is the
 *  bare strip (mf_pattern_destroy); *creases (mf_free) lists the positioned creases sorted
 *  by index, *n their count. Positioned creases are checked: indices 1..n, in order along
 *  the strip, inside it, not overlapping. */
int mf_pattern_read_layout(const char *path, mf_pattern **out, mf_layout_crease **creases, int *n);
/** The same from memory (`name` is used in messages). */
int mf_pattern_read_layout_memory(const char *buf, size_t len, const char *name, mf_pattern **out,
                                  mf_layout_crease **creases, int *n);

/** Before/after picture of a design: two panels side by side, the input design on the left
 *  and the designed one on the right, each drawing its states overlaid (n_states each,
 *  e.g. rest and every target field; faded from the first to the last). Under each panel
 *  up to n_notes lines of text (notes_before[i], notes_after[i]; may be NULL), e.g.
 *  "fold2 -59.98 deg (target -60)". PNG or SVG by the extension of path. Atomic. */
int mf_plot_design(const mf_shape *before, const mf_shape *after, int n_states, const char *const *notes_before,
                   const char *const *notes_after, int n_notes, const char *title, const char *path);

#ifdef __cplusplus
}
#endif
#endif
