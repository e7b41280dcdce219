/* The one allocation hook (Lua's l_alloc, SQLite's faultsim).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_core.h"

#include <stdlib.h>
#include <string.h>

static long fail_countdown; /* 0: off; n: the n-th allocation from now fails */
static long n_alloc, n_live;

static long n_refused; /* allocations refused by the injection */

static int should_fail(void) {
  if (fail_countdown > 0 && --fail_countdown == 0) return (int)++n_refused > 0;
  return 0;
}

long mf_alloc_refused(void) { return n_refused; }

void mf_alloc_fail_after(long n) { fail_countdown = n > 0 ? n : 0; }
long mf_alloc_count(void) { return n_alloc; }
long mf_alloc_live(void) { return n_live; }

void *mf_malloc(size_t size) {
  void *p;
  if (should_fail()) return NULL;
  p = malloc(size ? size : 1);
  if (p) { ++n_alloc; ++n_live; }
  return p;
}

void *mf_calloc(size_t count, size_t size) {
  void *p;
  if (should_fail()) return NULL;
  p = calloc(count ? count : 1, size ? size : 1);
  if (p) { ++n_alloc; ++n_live; }
  return p;
}

void *mf_realloc(void *ptr, size_t size) {
  void *p;
  if (!ptr) return mf_malloc(size);
  if (should_fail()) return NULL;
  p = realloc(ptr, size ? size : 1);
  if (p) ++n_alloc;
  return p;
}

void mf_free(void *ptr) {
  if (!ptr) return;
  --n_live;
  free(ptr);
}

char *mf_strdup(const char *s) {
  size_t n = strlen(s) + 1;
  char *p = (char *)mf_malloc(n);
  if (p) memcpy(p, s, n);
  return p;
}
