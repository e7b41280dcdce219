/* Tiny test harness: CHECK counts, a closing "N passed, M failed" line.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_TEST_UTIL_H
#define MF_TEST_UTIL_H
#include <math.h>
#include <stdio.h>

static int t_pass, t_fail;
#define CHECK(cond, ...)                                            \
  do {                                                              \
    if (cond) t_pass++;                                             \
    else {                                                          \
      t_fail++;                                                     \
      printf("FAIL %s:%d: ", __FILE__, __LINE__);                   \
      printf(__VA_ARGS__);                                          \
      printf("\n");                                                 \
    }                                                               \
  } while (0)
#define TEST_DONE() (printf("%d passed, %d failed\n", t_pass, t_fail), t_fail ? 1 : 0)
#endif
