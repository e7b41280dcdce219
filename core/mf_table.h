/* A table of named numeric columns: recordings and results (docs/recording-format.md).
 * Values are in the recording units of their column name (B_mT in mT, fold<k>_deg in
 * degrees, tip_*_mm in mm, force_mN in mN); empty cells are NaN.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_TABLE_H
#define MF_TABLE_H

#ifdef __cplusplus
extern "C" {
#endif

#define MF_COLNAME_MAX 48
/** Most columns a table holds: a fold angle per crease of the largest patterns and then some. */
#define MF_TABLE_MAX_COLS 1000000

typedef struct {
  int n_rows, n_cols;
  char (*names)[MF_COLNAME_MAX]; /**< [n_cols] */
  double *data;                  /**< [n_rows * n_cols], row-major */
  int *row_line;                 /**< [n_rows] source line of each row (0 when built in code) */
  int cap_rows;
  int header_line;               /**< source line of the header row (0 when built in code) */
  char source[256];              /**< the file it was read from, for messages ("" when built in code) */
} mf_table;

/** Create a table with the given columns and no rows. *out: free with mf_table_destroy. */
int mf_table_create(int n_cols, const char *const *names, mf_table **out);
void mf_table_destroy(mf_table **t);
/** Append a row of n_cols values (copied). */
int mf_table_add_row(mf_table *t, const double *values, int line);
/** Column index by name, -1 when absent. */
int mf_table_col(const mf_table *t, const char *name);
/** Value at (row, col). */
static inline double mf_table_get(const mf_table *t, int row, int col) { return t->data[row * t->n_cols + col]; }

#ifdef __cplusplus
}
#endif
#endif
