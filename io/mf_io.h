/* magfold I/O: pattern files, recordings and results, pictures.
 * Every reader reports bad input as MF_ERR_INPUT with a one-line message
 * "FILE:LINE: <element or column> what was wrong, what was expected".
 * Every writer writes a temporary file beside the target and renames it, so an output is
 * never half-written; writers refuse to overwrite a file that was given as an input
 * (the CLI checks that, with mf_same_file).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_IO_H
#define MF_IO_H

#include <stdio.h>

#include "mf_core.h"
#include "mf_pattern.h"
#include "mf_shape.h"
#include "mf_table.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest pattern or recording file accepted (bytes). */
#define MF_MAX_INPUT_BYTES (16L * 1024 * 1024)

/* ---- pattern files (XML, docs/pattern-format.md) ---- */

/** Read and validate a pattern file (schema, then mf_pattern_validate with the pattern's
 *  minimum crease width). *out: mf_pattern_destroy. */
int mf_pattern_read(const char *path, mf_pattern **out);
/** The same from memory; `name` is used as the file name in messages. */
int mf_pattern_read_memory(const char *buf, size_t len, const char *name, mf_pattern **out);
/** Write a pattern as XML (format version 1, lengths in the pattern's units). Atomic. */
int mf_pattern_write(const mf_pattern *p, const char *path);
/** The RelaxNG schema of pattern format version 1 (a static string). */
const char *mf_pattern_schema(void);

/* ---- recordings and results (CSV, docs/recording-format.md) ---- */

/** Read a recording: one header row, `#` comment lines anywhere before the data, empty
 *  cells as NaN. Requires a B_mT column. *out: mf_table_destroy. */
int mf_recording_read(const char *path, mf_table **out);
int mf_recording_read_memory(const char *buf, size_t len, const char *name, mf_table **out);
/** Write a table as CSV with optional comment lines (each prefixed "# "; may be NULL).
 *  Numbers printed with 10 significant digits ("%.10g"), NaN as an empty cell. Atomic. */
int mf_table_write_csv(const mf_table *t, const char *comment, const char *path);

/* ---- atomic output ---- */

/** Open path for writing. A regular file (or a symbolic link to one: its target is replaced)
 *  is written to "<name>.tmp.<pid>.XXXXXX" in the target's directory, after the temporary
 *  files of that target left by dead processes are removed; a device, FIFO, terminal or
 *  anything under /dev or /proc is written in place; "-" is standard output. *tmp_path is
 *  mf_malloc'd ("" when written in place); pass f and it to mf_atomic_close. */
int mf_atomic_open(const char *path, FILE **f, char **tmp_path);
/** Close f; rename the temporary file over the target (ok = 1) or remove it (ok = 0); frees
 *  tmp_path. Standard output is flushed, not closed. */
int mf_atomic_close(FILE *f, char *tmp_path, const char *path, int ok);
/** A set of files written as a whole (a --vtu directory): the caller writes into *tmp_dir (a
 *  new directory beside dir, mf_malloc'd) and mf_atomic_dir_end swaps it in for dir in one
 *  step (the old set removed) when ok, or removes it. Readers see the old set or the new. */
int mf_atomic_dir_begin(const char *dir, char **tmp_dir);
int mf_atomic_dir_end(char *tmp_dir, const char *dir, int ok);
/** Remove a file or a directory tree, as far as it can: 0 on success (also when it did not
 *  exist), else -1 with errno set (POSIX style, not an mf_errcode: it records no error, so that
 *  a cleanup on a failure path keeps the error being reported; callers do not pass it up). */
int mf_remove_tree(const char *path);
/** Where an output named "-" goes (default: stdout). The command line sends its own messages
 *  to stderr when data goes to standard output, and the data here. */
void mf_atomic_set_stdout(FILE *f);
/** Remove every temporary file and directory being written now. Async-signal-safe: for a
 *  SIGINT/SIGTERM handler that then exits. */
void mf_atomic_cleanup_signal(void);
/** Write a whole file atomically: body(f, ctx) writes the content to a temporary file beside
 *  path, which replaces path only when body returned 0 and every write succeeded. */
typedef int (*mf_write_body_fn)(FILE *f, const void *ctx);
int mf_atomic_write(const char *path, mf_write_body_fn body, const void *ctx);
/** 1 when a and b name the same existing file (same device and inode). */
int mf_same_file(const char *a, const char *b);

/* ---- pictures (cairo; PNG or SVG chosen by the extension of path) ---- */

/** Fold angle vs field: one curve per fold<k>_deg column of `sim` (lines), the same
 *  columns of `rec` as points when rec != NULL; tip or force columns are plotted instead
 *  when there are no folds. Title may be NULL. Atomic. */
int mf_plot_folds(const mf_table *sim, const mf_table *rec, const char *title, const char *path);
/** mf_plot_folds with the stability of the simulated rows: n_negative [sim rows] (NULL: not known), the
 *  unstable modes of each row (an arc-length path's unstable branch is drawn dotted) and its limit
 *  points (rows where B turns back) marked with rings. */
int mf_plot_folds_path(const mf_table *sim, const mf_table *rec, const int *n_negative, const char *title,
                       const char *path);
/** Deformed strip at n states side by side or overlaid (substrate band, patches coloured by
 *  polarity, magnetization arrows, field arrow, scale bar, B label). Atomic. */
int mf_plot_shapes(const mf_shape *shapes, int n, const char *title, const char *path);

/** Comparison of a recording with several models: one panel per observable column found in
 *  `rec` (fold<k>_deg, tip_x_mm, tip_y_mm, tip_angle_deg, force_mN; "_sd" columns as error
 *  bars), each panel showing the recording as points and every model table as a line
 *  (models[i] labelled labels[i], e.g. "baseline (E fitted)", "with gravity"). Tables hold
 *  the recording format; models may have extra columns. Atomic; PNG or SVG by extension. */
int mf_plot_panels(const mf_table *rec, const mf_table *const *models, const char *const *labels, int n_models,
                   const char *title, const char *path);

/* ---- JSON output (reports) ---- */

/** A streaming JSON writer with pretty printing, writing atomically to a file.
 *  Usage: mf_json_open(path, &j); mf_json_begin_object(j, NULL); mf_json_number(j, "rms", 1.2);
 *  ... mf_json_end(j); mf_json_close(&j, ok). Keys are NULL inside arrays. Non-finite numbers
 *  are written as null. Strings are escaped (UTF-8 passed through, control characters \uXXXX). */
typedef struct mf_json mf_json;
int mf_json_open(const char *path, mf_json **out);
int mf_json_begin_object(mf_json *j, const char *key);
int mf_json_begin_array(mf_json *j, const char *key);
int mf_json_end(mf_json *j);                 /**< closes the innermost object or array */
int mf_json_number(mf_json *j, const char *key, double v);
int mf_json_int(mf_json *j, const char *key, long v);
int mf_json_string(mf_json *j, const char *key, const char *s);
int mf_json_bool(mf_json *j, const char *key, int v);
int mf_json_null(mf_json *j, const char *key);
/** Finish: ok = 1 renames the temporary file over the target (all containers must be closed);
 *  ok = 0 discards it. Sets *j to NULL. */
int mf_json_close(mf_json **j, int ok);

#ifdef __cplusplus
}
#endif
#endif
