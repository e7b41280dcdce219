/* Fuzz target: the recording reader must reject or accept any bytes without crashing,
 * leaking or reading out of bounds, and a rejection must come with a one-line message.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "mf_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  mf_table *t = NULL;
  long live = mf_alloc_live();
  int err = mf_recording_read_memory((const char *)data, size, "fuzz.csv", &t);
  if (err) {
    const char *msg = mf_error_last()->msg;
    if (t != NULL || err != MF_ERR_INPUT || !msg[0] || strchr(msg, '\n')) abort();
  } else {
    if (!t || t->n_rows < 1 || mf_table_col(t, "B_mT") < 0) abort();
    for (int i = 0; i < t->n_rows; ++i)
      if (t->row_line[i] < 2) abort(); /* a header line comes first */
  }
  mf_table_destroy(&t);
  if (mf_alloc_live() != live) abort();
  return 0;
}
