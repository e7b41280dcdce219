/* Flat-foldability lints at the interior vertices of a sheet (mf_sheet.h): Kawasaki's and
 * Maekawa's theorems for a single flat-folded vertex (Hull, "Origami design secrets" /
 * "Project Origami", ch. 9; Demaine & O'Rourke, "Geometric Folding Algorithms", 12.2).
 *
 * An interior vertex is one whose every edge is a crease (M, V, F, U) and around which the
 * creases close (the sector angles add up to 2 pi: not on the boundary). Flat creases (F)
 * do not fold: the sectors on their two sides merge. Kawasaki: the alternating sums of the
 * sector angles between the folding creases are pi each (an even number of folding
 * creases). Maekawa: |#M - #V| = 2 (only checked when no crease is unassigned).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_sheet.h"

#include <math.h>
#include <stdlib.h>

typedef struct { double angle; int kind; } spoke;

static int cmp_spoke(const void *a, const void *b) {
  double x = ((const spoke *)a)->angle, y = ((const spoke *)b)->angle;
  return x < y ? -1 : (x > y ? 1 : 0);
}

int mf_sheet_vertex_lint(const mf_sheet *s, int v, mf_sheet_flat_lint *out) {
  int err = 0;
  spoke *sp = NULL;
  MF_CHECK(s && out && v >= 0 && v < mf_sheet_n_vertices(s), MF_ERR_USAGE, "mf_sheet_vertex_lint: bad arguments (vertex %d)", v);
  out->interior = 0;
  out->n_folding = out->n_m = out->n_v = out->n_u = 0;
  out->kawasaki = 0;
  out->even_sum = out->odd_sum = 0;
  int ne = mf_sheet_n_edges(s), deg = 0;
  for (int e = 0; e < ne; ++e) {
    const mf_sheet_edge *g = mf_sheet_edge_get(s, e);
    if (g->v[0] == v || g->v[1] == v) {
      if (!mf_edge_kind_folds(g->kind)) return 0; /* on the boundary or a cut */
      ++deg;
    }
  }
  if (deg < 2) return 0;
  MF_MALLOC_GOTO(sp, deg, spoke);
  double c[2];
  mf_sheet_vertex(s, v, c);
  int k = 0;
  for (int e = 0; e < ne; ++e) {
    const mf_sheet_edge *g = mf_sheet_edge_get(s, e);
    if (g->v[0] != v && g->v[1] != v) continue;
    double o[2];
    mf_sheet_vertex(s, g->v[0] == v ? g->v[1] : g->v[0], o);
    sp[k].angle = atan2(o[1] - c[1], o[0] - c[0]);
    sp[k].kind = g->kind;
    ++k;
  }
  qsort(sp, (size_t)deg, sizeof *sp, cmp_spoke);
  /* interior: every gap between neighbouring creases is less than pi (a vertex on the rim of a
     sheet whose boundary edges were left out has a gap >= pi) */
  for (int i = 0; i < deg; ++i) {
    double gap = (i + 1 < deg ? sp[i + 1].angle : sp[0].angle + 2 * MF_PI) - sp[i].angle;
    if (gap >= MF_PI) goto done;
  }
  out->interior = 1;
  double first = 0, prev = 0;
  int nf = 0;
  for (int i = 0; i < deg; ++i) {
    if (sp[i].kind == MF_EDGE_FLAT) continue;
    if (sp[i].kind == MF_EDGE_MOUNTAIN) out->n_m++;
    else if (sp[i].kind == MF_EDGE_VALLEY) out->n_v++;
    else out->n_u++;
    if (nf == 0) first = sp[i].angle;
    else {
      double sector = sp[i].angle - prev;                    /* between folding creases nf-1 and nf */
      if ((nf - 1) % 2 == 0) out->even_sum += sector;
      else out->odd_sum += sector;
    }
    prev = sp[i].angle;
    ++nf;
  }
  out->n_folding = nf;
  if (nf >= 1) {
    double last = first + 2 * MF_PI - prev;                  /* closing sector */
    if ((nf - 1) % 2 == 0) out->even_sum += last;
    else out->odd_sum += last;
  }
  out->kawasaki = fabs(out->even_sum - MF_PI);              /* = |odd - pi| since even + odd = 2 pi */
done:
  mf_free(sp);
  return err;
}
