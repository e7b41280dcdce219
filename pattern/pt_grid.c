/* A uniform grid over points (pt_grid.h). SPDX-License-Identifier: GPL-3.0-or-later */
#include "pt_grid.h"

#include <math.h>

static unsigned cell_hash(long long cx, long long cy) {
  unsigned long long h = (unsigned long long)cx * 0x9E3779B97F4A7C15ull ^ ((unsigned long long)cy + 0x632BE59BD9B4E019ull);
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  return (unsigned)(h ^ (h >> 29));
}

void mf_ptgrid_cell(const mf_ptgrid *g, double x, double y, long long *cx, long long *cy) {
  *cx = (long long)floor((x - g->x0) / g->h);
  *cy = (long long)floor((y - g->y0) / g->h);
}

int mf_ptgrid_create(mf_ptgrid *g, const double *xy, int n, double h) {
  int err = 0;
  g->cx = g->cy = NULL;
  g->head = g->next = NULL;
  g->n = n;
  g->h = h;
  MF_CHECK(n >= 0 && isfinite(h) && h > 0, MF_ERR_USAGE, "mf_ptgrid_create: n = %d, cell %g", n, h);
  g->x0 = g->y0 = INFINITY;
  for (int i = 0; i < n; ++i) {
    g->x0 = fmin(g->x0, xy[2 * i]);
    g->y0 = fmin(g->y0, xy[2 * i + 1]);
  }
  if (n == 0) g->x0 = g->y0 = 0;
  g->nb = 16;
  while (g->nb < 2 * n) g->nb *= 2;
  MF_MALLOC_GOTO(g->cx, n, long long);
  MF_MALLOC_GOTO(g->cy, n, long long);
  MF_MALLOC_GOTO(g->head, g->nb, int);
  MF_MALLOC_GOTO(g->next, n, int);
  for (int b = 0; b < g->nb; ++b) g->head[b] = -1;
  for (int i = n - 1; i >= 0; --i) { /* pushed from the last, so that each bucket runs in increasing index */
    double qx = (xy[2 * i] - g->x0) / h, qy = (xy[2 * i + 1] - g->y0) / h;
    MF_CHECK_GOTO(qx < 4.6e18 && qy < 4.6e18, MF_ERR_INPUT, "point grid: a point lies %g cells from the origin", fmax(qx, qy));
    mf_ptgrid_cell(g, xy[2 * i], xy[2 * i + 1], &g->cx[i], &g->cy[i]);
    unsigned b = cell_hash(g->cx[i], g->cy[i]) & (unsigned)(g->nb - 1);
    g->next[i] = g->head[b];
    g->head[b] = i;
  }
done:
  if (err) mf_ptgrid_free(g);
  return err;
}

void mf_ptgrid_free(mf_ptgrid *g) {
  mf_free(g->cx);
  mf_free(g->cy);
  mf_free(g->head);
  mf_free(g->next);
  g->cx = g->cy = NULL;
  g->head = g->next = NULL;
}

static int skip_to_cell(const mf_ptgrid *g, int i, long long cx, long long cy) {
  while (i >= 0 && (g->cx[i] != cx || g->cy[i] != cy)) i = g->next[i];
  return i;
}

int mf_ptgrid_first(const mf_ptgrid *g, long long cx, long long cy) {
  return skip_to_cell(g, g->head[cell_hash(cx, cy) & (unsigned)(g->nb - 1)], cx, cy);
}

int mf_ptgrid_next(const mf_ptgrid *g, int i, long long cx, long long cy) { return skip_to_cell(g, g->next[i], cx, cy); }
