/* Parameter stepping shared by the continuation loops of the engines (private).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_CONT_STEP_H
#define MF_CONT_STEP_H

#include "mf_private.h"

#include <math.h>

/* Trial steps one continuation from `from` to `to` may take: enough for every halving down to
 * the smallest step and regrowth between any two of them, and finite, so a loop that cannot
 * reach its target ends with an error instead of running on. */
#define MF_CONT_MAX_TRIALS 100000

/* The next parameter value from `pos` towards `to` with the proposed step *step (either sign).
 * A step that would reach or pass `to`, or stop within rounding of it, lands on `to` exactly
 * (pos + (to - pos) need not equal to in floating point: 0.08 + (0.01 - 0.08) is
 * 0.009999999999999995), and *step becomes the step actually taken. A step pointing away from
 * `to` is turned round. */
static inline double mf_cont_next(double pos, double to, double from, double *step) {
  double rest = to - pos;
  if (*step * rest < 0.0) *step = -*step;
  if (fabs(*step) >= fabs(rest) || fabs(rest - *step) < 1e-12 * fabs(to - from)) {
    *step = rest;
    return to;
  }
  return pos + *step;
}

#endif
