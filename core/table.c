/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_table.h"
#include "mf_core.h"

#include <string.h>

int mf_table_create(int n_cols, const char *const *names, mf_table **out) {
  int err = 0;
  mf_table *t = NULL;
  MF_CHECK(out && n_cols > 0 && n_cols <= MF_TABLE_MAX_COLS, MF_ERR_USAGE, "mf_table_create: %d columns (1 to %d)", n_cols,
           MF_TABLE_MAX_COLS);
  MF_MALLOC_GOTO(t, 1, mf_table);
  t->n_cols = n_cols;
  t->names = (char (*)[MF_COLNAME_MAX])mf_calloc((size_t)n_cols, MF_COLNAME_MAX);
  MF_CHECK_GOTO(t->names != NULL, MF_ERR_MEMORY, "out of memory for %d column names", n_cols);
  for (int j = 0; j < n_cols; ++j) {
    MF_CHECK_GOTO(strlen(names[j]) < MF_COLNAME_MAX, MF_ERR_INPUT, "column name \"%.60s\" is longer than %d characters",
                  names[j], MF_COLNAME_MAX - 1);
    strcpy(t->names[j], names[j]);
  }
  *out = t;
  return 0;
done:
  mf_table_destroy(&t);
  return err;
}

void mf_table_destroy(mf_table **pt) {
  if (!pt || !*pt) return;
  mf_free((*pt)->names);
  mf_free((*pt)->data);
  mf_free((*pt)->row_line);
  mf_free(*pt);
  *pt = NULL;
}

int mf_table_add_row(mf_table *t, const double *values, int line) {
  if (t->n_rows == t->cap_rows) {
    int cap = t->cap_rows ? 2 * t->cap_rows : 16;
    double *d = (double *)mf_realloc(t->data, (size_t)cap * (size_t)t->n_cols * sizeof *d);
    MF_CHECK(d != NULL, MF_ERR_MEMORY, "out of memory growing a table to %d rows", cap);
    t->data = d;
    int *l = (int *)mf_realloc(t->row_line, (size_t)cap * sizeof *l);
    MF_CHECK(l != NULL, MF_ERR_MEMORY, "out of memory growing a table to %d rows", cap);
    t->row_line = l;
    t->cap_rows = cap;
  }
  memcpy(t->data + (size_t)t->n_rows * (size_t)t->n_cols, values, (size_t)t->n_cols * sizeof *values);
  t->row_line[t->n_rows] = line;
  t->n_rows++;
  return 0;
}

int mf_table_col(const mf_table *t, const char *name) {
  for (int j = 0; j < t->n_cols; ++j)
    if (strcmp(t->names[j], name) == 0) return j;
  return -1;
}
