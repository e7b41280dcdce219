/* Every allocation of a sheet's field sweep (engine/sheet/bh_solve.c through the continuation
 * driver, engine/cont_sweep.c) made to fail in turn, on patterns/accordion4-sheet.xml at 0, 10,
 * 20 mT: each failure ends the solve with MF_ERR_MEMORY (not a solver failure: an allocation
 * that fails inside the factorisation is not a step to cut back) or is absorbed with the same
 * rows, and nothing leaks.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <stdio.h>
#include <string.h>

#include "mf_engine.h"
#include "mf_io.h"
#include "test_util.h"

static int same_rows(const mf_result *a, const mf_result *b) {
  if (!a || !b || a->n_rows != b->n_rows || a->n_creases != b->n_creases) return 0;
  for (int i = 0; i < a->n_rows; ++i) {
    if (a->B[i] != b->B[i] || a->n_negative[i] != b->n_negative[i] || a->event[i] != b->event[i]) return 0;
    for (int k = 0; k < a->n_creases; ++k)
      if (a->fold[i * a->n_creases + k] != b->fold[i * b->n_creases + k]) return 0;
  }
  return 1;
}

int main(int argc, char **argv) {
  char path[4096];
  snprintf(path, sizeof path, "%s/patterns/accordion4-sheet.xml", argc > 1 ? argv[1] : ".");
  mf_pattern *p = NULL;
  mf_model *m = NULL;
  mf_result *r0 = NULL, *r = NULL;
  const double Bs[3] = {0.0, 10e-3, 20e-3};
  CHECK(mf_pattern_read(path, &p) == 0, "%s: %s", path, mf_error_last()->msg);
  if (!p) return TEST_DONE();
  CHECK(mf_model_create(p, NULL, &m) == 0, "sheet model: %s", mf_error_last()->msg);
  CHECK(m && mf_model_solve(m, Bs, 3, NULL, NULL, &r0) == 0 && r0->n_rows == 3, "the sweep: %s", mf_error_last()->msg);
  long c0 = mf_alloc_count();
  CHECK(m && mf_model_solve(m, Bs, 3, NULL, NULL, &r) == 0 && same_rows(r, r0), "a second sweep: the same rows");
  long calls = mf_alloc_count() - c0;
  mf_result_destroy(&r);
  int failures = 0, same = 0, bad = 0;
  for (long k = 1; k <= calls && m; ++k) {
    long live0 = mf_alloc_live();                /* a fresh model each time: what it keeps is freed with it */
    mf_model *mk = NULL;
    if (mf_model_create(p, NULL, &mk) != 0) { bad++; break; }
    mf_alloc_fail_after(k);
    int err = mf_model_solve(mk, Bs, 3, NULL, NULL, &r);
    mf_alloc_fail_after(0);
    if (err == MF_ERR_MEMORY) failures++;
    else if (err == 0 && same_rows(r, r0)) same++;
    else if (bad++ < 3) printf("allocation %ld of %ld: error %d (%s)\n", k, calls, err, mf_error_last()->msg);
    mf_result_destroy(&r);
    mf_model_destroy(&mk);
    if (mf_alloc_live() != live0) { bad++; printf("allocation %ld: %ld blocks leak\n", k, mf_alloc_live() - live0); break; }
  }
  printf("each of the %ld allocations of a sweep made to fail: %d MF_ERR_MEMORY, %d the same rows, %d other\n", calls,
         failures, same, bad);
  CHECK(calls > 0 && bad == 0 && failures + same == calls, "allocation failures: %d MF_ERR_MEMORY, %d the same, %d bad",
        failures, same, bad);
  mf_result_destroy(&r0);
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
  return TEST_DONE();
}
