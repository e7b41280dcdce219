/* Progress of long work on a terminal: what is being done, k/N, elapsed, and an estimate of
 * what remains; on one line of stderr rewritten in place, at most ten times a second, and
 * only when stderr is a terminal and --quiet was not given.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L /* clock_gettime, isatty */
#include "cli.h"

#include <stdio.h>
#include <time.h>
#include <unistd.h>

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_begin(cli_progress *p, const char *what, int quiet) {
  p->what = what;
  p->on = !quiet && isatty(2);
  p->shown = 0;
  p->t0 = wall();
  p->last = -1.0;
}

/* seconds as "4.2 s", "3 min 05 s" */
static void span(double s, char *buf, size_t n) {
  if (s < 60) snprintf(buf, n, "%.1f s", s);
  else snprintf(buf, n, "%d min %02d s", (int)(s / 60), (int)s % 60);
}

int cli_progress_update(void *ctx, int done, int total) {
  cli_progress *p = (cli_progress *)ctx;
  if (!p || !p->on) return 0;
  double t = wall(), el = t - p->t0;
  int last = total > 0 && done >= total;
  if (!last && p->last >= 0 && t - p->last < 0.1) return 0;
  p->last = t;
  char e[32], r[48] = "";
  span(el, e, sizeof e);
  if (total > 0 && done > 0 && done < total) {
    char left[32];
    span(el * (double)(total - done) / (double)done, left, sizeof left);
    snprintf(r, sizeof r, ", about %s left", left);
  }
  if (total > 0) fprintf(stderr, "\r  %s %d/%d (%s%s)   ", p->what, done, total, e, r);
  else fprintf(stderr, "\r  %s %d (%s)   ", p->what, done, e);
  fflush(stderr);
  p->shown = 1;
  return 0;
}

void cli_progress_end(cli_progress *p) {
  if (p && p->on && p->shown) fputs("\n", stderr);
  if (p) p->shown = 0;
}
