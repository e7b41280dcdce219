/* End supports of the 3D FE strip (docs/fe3d.md, "The engine"): `<clamp at="end"/>` and
 * `<displace at="end" x=".." y=".."/>` on the mesh's "end" face group (x = L), and the reaction
 * force at the end (`<measure force="x|y" at="end"/>`).
 *
 * As in the 2D FE engine (engine/fe/fe_model.c, fe_dofs): a clamped end fixes every component of
 * every node of the end face; a displaced end prescribes the given components (x and/or y) on
 * every node of the face, a grip that leaves the other components free (the face slides across
 * and contracts, but stays plane and normal to x when x is given: no rotation about y or z; y
 * alone does not hold the rotation about z, which moves the face's nodes in x: a pinned end). A
 * clamp with a displacement moves the clamped face rigidly by (dx, dy, 0). The prescribed values
 * enter the state scaled by the load factor (ramped from 0 to 1 at zero field with gravity). The
 * reaction is -sum dPi/du over the fixed DoFs of the end face in each component: the force BY
 * the structure ON the support (N), as the 2D engine's.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "fe3d_internal.h"

#include <math.h>
#include <string.h>

int fe3d_supports_read(mf_fe3d *fe, const mf_pattern *p) {
  const mf_supports *s = mf_pattern_supports(p);
  memset(fe->end_fix, 0, sizeof fe->end_fix);
  memset(fe->end_val, 0, sizeof fe->end_val);
  if (s->clamp_end) fe->end_fix[0] = fe->end_fix[1] = fe->end_fix[2] = 1;
  if (s->displace)
    for (int c = 0; c < 2; ++c)
      if (s->displace_has[c]) {
        MF_CHECK(isfinite(s->displace_value[c]), MF_ERR_INPUT, "%s: the end displacement's %c component %g is not finite",
                 mf_pattern_source(p), "xy"[c], s->displace_value[c]);
        fe->end_fix[c] = 1;
        fe->end_val[c] = s->displace_value[c];
      }
  fe->has_force = fe->end_fix[0] || fe->end_fix[1];
  fe->force_comp = s->measure ? s->measure_component : (fe->end_fix[1] ? 1 : 0);
  return 0;
}

int fe3d_supports_dofs(mf_fe3d *fe, const mf_mesh3d_data *v, int gend) {
  int err = 0;
  int *mark = NULL;
  if (!fe->end_fix[0] && !fe->end_fix[1] && !fe->end_fix[2]) return 0;
  MF_MALLOC_GOTO(mark, fe->n_nodes, int);
  for (int f = 0; f < v->n_faces; ++f)
    if (v->face_group[f] == gend)
      for (int j = 0; j < 6; ++j) mark[v->face_node[6 * f + j]] = 1;
  fe->n_sup = 0;
  for (int i = 0; i < fe->n_nodes; ++i) fe->n_sup += mark[i];
  MF_CHECK_GOTO(fe->n_sup > 0, MF_ERR_INPUT, "3D FE: the \"end\" face group has no node for the end support");
  MF_MALLOC_GOTO(fe->sup_node, fe->n_sup, int);
  MF_MALLOC_GOTO(fe->presc, fe->n_state, double);
  fe->n_sup = 0;
  for (int i = 0; i < fe->n_nodes; ++i) {
    if (!mark[i]) continue;
    fe->sup_node[fe->n_sup++] = i;
    for (int c = 0; c < 3; ++c)
      if (fe->end_fix[c]) {
        fe->fmap[3 * i + c] = -1;
        fe->presc[3 * i + c] = fe->end_val[c];
      }
  }
done:
  mf_free(mark);
  return err;
}

void fe3d_supports_destroy(mf_fe3d *fe) {
  mf_free(fe->sup_node);
  mf_free(fe->presc);
  fe->sup_node = NULL;
  fe->presc = NULL;
  fe->n_sup = 0;
}

void fe3d_supports_apply(const mf_fe3d *fe, double *u) {
  for (int k = 0; k < fe->n_state; ++k)
    if (fe->fmap[k] < 0) u[k] = fe->presc ? fe->load * fe->presc[k] : 0.0;
}

int fe3d_supports_ramped(const mf_fe3d *fe) { return fe->end_val[0] != 0.0 || fe->end_val[1] != 0.0; }

void fe3d_supports_force(const mf_fe3d *fe, const double *R, double force[2], double disp[2]) {
  for (int c = 0; c < 2; ++c) {
    double f = 0.0;
    for (int j = 0; j < fe->n_sup; ++j) f -= R[3 * fe->sup_node[j] + c];  /* BY the structure ON the support */
    force[c] = fe->end_fix[c] ? f : NAN;
    disp[c] = fe->end_fix[c] ? fe->load * fe->end_val[c] : NAN;
  }
}

void fe3d_supports_row(const mf_fe3d *fe, mf_result *r, int row, const double *R) {
  double f[2], d[2];
  fe3d_supports_force(fe, R, f, d);
  for (int c = 0; c < 2; ++c) {
    r->force[2 * row + c] = f[c];
    r->disp[2 * row + c] = d[c];
    r->multiplier[2 * row + c] = fe->end_fix[c] ? f[c] : 0.0;
  }
}
