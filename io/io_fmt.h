/* Helpers shared by the readers and writers of io/ (internal): exact decimal formatting
 * and whole-file reading with the input size limit.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_IO_FMT_H
#define MF_IO_FMT_H

#include "mf_private.h"

#include <stddef.h>

/** The shortest decimal d with strtod(d) * scale == si (what a reader that multiplies by
 *  `scale` gives back); the closest within one ulp when none is exact. */
void mf_io_fmt_scaled(char *buf, size_t n, double si, double scale);
/** "x y z" for a unit 3-direction d: decimals whose normalisation v / |v| is d exactly and,
 *  when d2 != NULL, whose x-y projection normalised is d2 ((0, 0) for a z direction). */
void mf_io_fmt_direction3(char *buf, size_t n, const double d[3], const double *d2);
/** Read a whole file (at most MF_MAX_INPUT_BYTES) into *buf (mf_malloc'd, NUL-terminated),
 *  *len its length; `kind` names the format in messages ("FOLD", "SVG"). */
int mf_io_slurp(const char *path, const char *kind, char **buf, size_t *len);

#endif
