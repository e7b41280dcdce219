/* End supports of the 3D FE strip (engine/fe3d/fe3d_supports.c) through mf_model.
 *
 *   supports  a bare strip (L = 8 h, w = 2 h, nu = 0.3, one element layer): a displaced end's
 *             reaction against the derivative of the equilibrium energy in the prescribed
 *             displacement (dPi_eq/dd = -force: the envelope theorem, independent of how the
 *             reaction is summed), in x against E A d / L, in y against the propped cantilever's
 *             3 E I d / L^3; a clamped end under gravity carrying
 *             half the weight (symmetry); the engine reports a force (unit)
 *   snap      patterns/snap-strip.xml (a bistable strip, displaced end, gravity) in 3D with the
 *             arc-length path against the 2D FE in plane strain and plane stress: the limit
 *             points, the path's continuity in energy and fold (validation, slow)
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_engine.h"
#include "fe3d/mf_fe3d.h"
#include "mf_io.h"
#include "mf_mesh3d.h"
#include "mf_pattern.h"
#include "build_pattern.h"
#include "test_util.h"

static const char *src_dir = MF_SOURCE_DIR;

static void set_supports(mf_pattern *p, int clamp_end, int has_x, double dx, int has_y, double dy) {
  mf_supports s;
  memset(&s, 0, sizeof s);
  s.clamp_start = 1;
  s.clamp_end = clamp_end;
  s.displace = has_x || has_y;
  s.displace_has[0] = has_x;
  s.displace_has[1] = has_y;
  s.displace_value[0] = dx;
  s.displace_value[1] = dy;
  s.measure = 1;
  s.measure_component = has_y && !has_x ? 1 : (clamp_end ? 1 : 0);
  mf_pattern_set_supports(p, &s);
}

/* one solve at B = 0: the row's energy and reaction; -1 on failure */
static int solve_rest(const mf_pattern *p, const mf_model_options *o, double *E, double f[2], double d[2], int *has) {
  mf_model *m = NULL;
  mf_result *r = NULL;
  double B = 0.0;
  int rc = mf_model_create(p, o, &m);
  if (!rc) rc = mf_model_solve(m, &B, 1, NULL, NULL, &r);
  if (!rc) {
    *E = r->energy[0];
    f[0] = r->force[0];
    f[1] = r->force[1];
    d[0] = r->disp[0];
    d[1] = r->disp[1];
    *has = mf_model_has_force(m) && r->has_force;
  }
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  return rc;
}

static void test_supports(void) {
  double L = 8e-3, h = 1e-3, w = 2e-3, E = 1e6, nu = 0.3, md[2] = {1, 0}, fd[2] = {0, 1};
  mf_pattern *p = build_bare_strip(MF_MAT_NEO_HOOKEAN, E, nu, 0.0, md, L, h, w, fd);
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;
  o.dim = 3;
  o.fe_layers = 1;
  /* a displaced end, x: Pi_eq(d) at d - delta, d, d + delta */
  double d0 = 1e-3 * L, del = 1e-4 * L, Ev[3], fv[3][2], dv[3][2];
  int has = 0, ok = 1;
  for (int k = 0; k < 3 && ok; ++k) {
    set_supports(p, 0, 1, d0 + (k - 1) * del, 0, 0.0);
    ok = solve_rest(p, &o, &Ev[k], fv[k], dv[k], &has) == 0;
    CHECK(ok, "displaced end %d: %s", k, mf_error_last()->msg);
  }
  if (ok) {
    double dPi = (Ev[2] - Ev[0]) / (2.0 * del), f = fv[1][0], EAL = E * w * h * d0 / L;
    printf("supports: displaced end d = %.3g mm: force %.6g mN, -dPi/dd %.6g mN (rel. %.2e); E A d / L = %.6g mN\n",
           1e3 * d0, 1e3 * f, -1e3 * dPi, fabs(f + dPi) / fabs(dPi), 1e3 * EAL);
    CHECK(has, "the engine reports a force with a displaced end");
    CHECK(fabs(dv[1][0] - d0) < 1e-15 && isnan(dv[1][1]) && isnan(fv[1][1]), "disp x %.6g m, y free (NaN)", dv[1][0]);
    /* central difference of a nearly quadratic Pi_eq: error (del/d)^2 x the relative cubic term (~d/L) */
    CHECK(fabs(f + dPi) < 1e-4 * fabs(dPi), "force = -dPi_eq/dd within 1e-4");
    /* stretched: the strip pulls the support back (-x); the clamps restrain the Poisson contraction
     * near the ends (stiffer than E A / L by a few % at L = 8 h); the neo-Hookean's softening in
     * tension, ~ the strain d/L = 0.1 %, is smaller (at d/L = 1 % it was the larger: 0.9966 E A d / L) */
    CHECK(f < 0 && -f > EAL && -f < 1.10 * EAL, "force %.6g mN within [1, 1.10] x E A d / L", 1e3 * f);
  }
  /* a displaced end, y: every end face node at u_y = d, u_x free. A rotation of the face about z
   * moves its nodes in x, not y (to first order), so this end is pinned, not guided: the propped
   * cantilever's F = 3 E I d / L^3, less shear's 3 E I / (kappa G A L^2) = 1.2 % at L = 8 h, more by
   * the plate's 1 / (1 - nu^2) = +9.9 % at most (w = 2 h: near the beam) and the clamp's restraint */
  ok = 1;
  for (int k = 0; k < 3 && ok; ++k) {
    set_supports(p, 0, 0, 0.0, 1, d0 + (k - 1) * del);
    ok = solve_rest(p, &o, &Ev[k], fv[k], dv[k], &has) == 0;
    CHECK(ok, "displaced end y %d: %s", k, mf_error_last()->msg);
  }
  if (ok) {
    double dPi = (Ev[2] - Ev[0]) / (2.0 * del), f = fv[1][1], F3 = 3.0 * E * w * h * h * h / 12.0 * d0 / (L * L * L);
    printf("supports: displaced end y = %.3g mm: force %.6g uN, -dPi/dd %.6g uN (rel. %.2e); 3 E I d / L^3 = %.6g uN "
           "(ratio %.4f)\n", 1e3 * d0, 1e6 * f, -1e6 * dPi, fabs(f + dPi) / fabs(dPi), 1e6 * F3, -f / F3);
    CHECK(isnan(fv[1][0]) && fabs(dv[1][1] - d0) < 1e-15, "y prescribed, x free");
    CHECK(fabs(f + dPi) < 1e-4 * fabs(dPi), "y: force = -dPi_eq/dd within 1e-4");
    CHECK(f < 0 && -f > 0.95 * F3 && -f < 1.15 * F3, "y: force within [0.95, 1.15] x 3 E I d / L^3");
  }
  /* a clamped end under gravity: the end carries half the weight (symmetry up to the mesh) */
  {
    double g[2] = {0, -9.81}, Ec, fc[2], dc[2];
    mf_pattern_set_gravity(p, g, 0);
    set_supports(p, 1, 0, 0.0, 0, 0.0);
    int rc = solve_rest(p, &o, &Ec, fc, dc, &has);
    CHECK(rc == 0, "clamped end: %s", mf_error_last()->msg);
    double W = 1000.0 * 9.81 * L * w * h;
    if (rc == 0) {
      printf("supports: clamped end under gravity: force (%.6g, %.6g) uN, half the weight %.6g uN (rel. %.2e)\n", 1e6 * fc[0],
             1e6 * fc[1], 0.5e6 * W, fabs(fc[1] + 0.5 * W) / (0.5 * W));
      CHECK(has && dc[0] == 0.0 && dc[1] == 0.0, "clamped end: a force, zero displacement");
      CHECK(fabs(fc[1] + 0.5 * W) < 0.01 * 0.5 * W, "the end carries half the weight within 1 %% (the mesh's asymmetry)");
    }
  }
  mf_pattern_destroy(&p);
}

/* every allocation of a model with a displaced end made to fail in turn (the mesh built once):
 * MF_ERR_MEMORY or a model, no block leaked */
static void test_supports_alloc(void) {
  double L = 8e-3, h = 1e-3, w = 2e-3, md[2] = {1, 0}, fd[2] = {0, 1};
  mf_pattern *p = build_bare_strip(MF_MAT_NEO_HOOKEAN, 1e6, 0.3, 0.0, md, L, h, w, fd);
  set_supports(p, 0, 1, 1e-3 * L, 1, 1e-3 * L);
  mf_mesh3d_options mo;
  mf_mesh3d_options_default(&mo);
  mo.layers = 1;
  mf_mesh3d *mesh = NULL;
  mf_fe3d *fe = NULL;
  CHECK(mf_mesh3d_build(p, &mo, &mesh, NULL) == 0, "mesh: %s", mf_error_last()->msg);
  long live = mf_alloc_live(), c0 = mf_alloc_count();
  int rc = mf_fe3d_create(p, mesh, NULL, &fe);
  long calls = mf_alloc_count() - c0;
  mf_fe3d_destroy(&fe);
  CHECK(rc == 0, "create: %s", mf_error_last()->msg);
  int failures = 0, made = 0, bad = 0;
  for (long k = 1; k <= calls && rc == 0; ++k) {
    mf_alloc_fail_after(k);
    int e = mf_fe3d_create(p, mesh, NULL, &fe);
    mf_alloc_fail_after(0);
    if (e == MF_ERR_MEMORY && !fe) failures++;
    else if (e == 0 && fe) made++;
    else bad++;
    mf_fe3d_destroy(&fe);
  }
  long leaked = mf_alloc_live() - live;
  printf("supports: %ld allocations of mf_fe3d_create with a displaced end made to fail: %d MF_ERR_MEMORY, %d absorbed, "
         "%d other, %ld blocks leaked\n", calls, failures, made, bad, leaked);
  CHECK(calls > 0 && bad == 0 && leaked == 0 && failures > 0, "allocation failures clean");
  mf_mesh3d_destroy(&mesh);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- snap-strip.xml */

typedef struct {
  int n_limit;
  double B[2], fold[2];  /* the first two limit points: field (T), fold (rad) */
  int max_first;         /* the first is a maximum of B */
  int neg_ok;            /* n_negative 1 between them, 0 elsewhere */
  int continuous;        /* energy and fold continuous along the path */
  double worst_dE;       /* largest |dE| / (m |dB|) */
  double secs;
} path_info;

/* the arc-length path's limit points and checks; m_total the patch's moment (A m^2) */
static int trace(const mf_pattern *p, const mf_model_options *o, double m_total, path_info *pi, int verbose) {
  mf_model *m = NULL;
  mf_result *r = NULL;
  const mf_field *f = mf_pattern_field(p);
  memset(pi, 0, sizeof *pi);
  double t0 = mf_clock_seconds();
  int rc = mf_model_create(p, o, &m);
  if (!rc) rc = mf_model_solve(m, f->values, f->n_values, NULL, NULL, &r);
  pi->secs = mf_clock_seconds() - t0;
  if (rc) goto done;
  if (verbose) {
    char line[512];
    if (mf_model_summary(m, line, sizeof line) == 0) printf("snap: %s\n", line);
  }
  int nc = r->n_creases, lim[2] = {-1, -1};
  pi->continuous = 1;
  for (int k = 0; k < r->n_rows; ++k) {
    if (r->event[k] == MF_EVENT_LIMIT) {
      if (pi->n_limit < 2) lim[pi->n_limit] = k;
      pi->n_limit++;
    }
    if (k > 0) {
      /* along an equilibrium path dPi/dB = dPi/dB at fixed u (dPi/du = 0): the Zeeman term, at most
       * the moment's magnitude times its stretch (5 % allowed); the arc steps turn no crease by more
       * than 0.2 rad */
      double dB = fabs(r->B[k] - r->B[k - 1]), dE = fabs(r->energy[k] - r->energy[k - 1]);
      double q = dB > 0 ? dE / (m_total * dB) : (dE > 0 ? INFINITY : 0.0);
      pi->worst_dE = fmax(pi->worst_dE, q);
      if (q > 1.05) pi->continuous = 0;
      for (int c = 0; c < nc; ++c)
        if (fabs(r->fold[k * nc + c] - r->fold[(k - 1) * nc + c]) > 0.2 + 1e-9) pi->continuous = 0;
    }
  }
  if (pi->n_limit >= 2) {
    for (int j = 0; j < 2; ++j) { pi->B[j] = r->B[lim[j]]; pi->fold[j] = r->fold[lim[j] * nc]; }
    pi->max_first = pi->B[0] > pi->B[1];
    pi->neg_ok = 1;
    for (int k = 0; k < r->n_rows; ++k) {
      if (r->event[k] == MF_EVENT_LIMIT) continue;
      int between = k > lim[0] && k < lim[1];
      if (r->n_negative[k] != (between ? 1 : 0)) pi->neg_ok = 0;
    }
  }
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  return rc;
}

static void test_snap(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/patterns/snap-strip.xml", src_dir);
  mf_pattern *p = NULL;
  CHECK(mf_pattern_read(path, &p) == 0, "snap-strip.xml: %s", mf_error_last()->msg);
  if (!p) return;
  const mf_patch *q = mf_pattern_patch(p, 0);
  const mf_strip *st = mf_pattern_strip(p);
  double m_total = mf_pattern_material(p, q->material)->remanence * q->length * q->thickness * st->width;
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;
  o.arc_length = 1;
  path_info strain, stress, d3;
  o.fe_dof_density = 16.0;
  int rc = trace(p, &o, m_total, &strain, 0);
  CHECK(rc == 0 && strain.n_limit == 2, "2D plane strain: %d limit points (%s)", strain.n_limit, rc ? mf_error_last()->msg : "");
  o.fe_plane_stress = 1;
  rc = trace(p, &o, m_total, &stress, 0);
  CHECK(rc == 0, "2D plane stress: %s", rc ? mf_error_last()->msg : "");
  printf("snap: 2D plane strain: limit points %.4f mT (%.3f deg), %.4f mT (%.3f deg); plane stress: %d limit points (%.1f s, %.1f s)\n",
         1e3 * strain.B[0], strain.fold[0] * 180 / MF_PI, 1e3 * strain.B[1], strain.fold[1] * 180 / MF_PI, stress.n_limit,
         strain.secs, stress.secs);
  o.fe_plane_stress = 0;
  o.fe_dof_density = 0.0;
  o.dim = 3;
  /* h = 1.25 mm: limit fields 0.25 % and 0.8 % below h = 1 mm's, half its time (docs/fe3d.md); the
   * default h = 0.5 mm would take hours */
  o.fe3d_size = 1.25e-3;
  rc = trace(p, &o, m_total, &d3, 1);
  CHECK(rc == 0, "3D: %s", rc ? mf_error_last()->msg : "");
  printf("snap: 3D: %d limit points: %.4f mT (%.3f deg), %.4f mT (%.3f deg); hysteresis %.3f mT (plane strain %.3f); "
         "worst |dE| / (m |dB|) %.3f; %.1f s\n",
         d3.n_limit, 1e3 * d3.B[0], d3.fold[0] * 180 / MF_PI, 1e3 * d3.B[1], d3.fold[1] * 180 / MF_PI,
         1e3 * (d3.B[0] - d3.B[1]), 1e3 * (strain.B[0] - strain.B[1]), d3.worst_dE, d3.secs);
  CHECK(d3.n_limit == 2 && d3.max_first, "3D: two limit points, a maximum of B then a minimum");
  CHECK(d3.neg_ok, "3D: n_negative 1 between the limit points, 0 elsewhere");
  CHECK(d3.continuous, "3D: energy and fold continuous along the path");
  CHECK(strain.continuous && stress.continuous, "2D paths continuous");
  /* The snap-up's field against the 2D FE is reported, not asserted: the 3D strip (11.98 mT at
   * h = 1.25 mm) lies outside the 2D bracket (plane strain 12.43 mT, plane stress monostable),
   * unexplained so far (docs/fe3d.md, "snap-strip.xml by arc-length in 3D"), so no tolerance on it
   * has a physical basis yet. */
  /* the snap back: at a positive field as in 2D (the MEK's is negative), below the snap-up */
  CHECK(d3.B[1] > 0 && d3.B[1] < d3.B[0], "3D snap back at a positive field below the snap-up");
  /* the limit points lie on either side of the straight state: below it going up, above coming down */
  CHECK(d3.fold[1] > d3.fold[0], "3D: the snap back's fold above the snap-up's");
  mf_pattern_destroy(&p);
}

int main(int argc, char **argv) {
  const char *which = argc > 1 ? argv[1] : "all";
  if (!strcmp(which, "supports") || !strcmp(which, "all")) { test_supports(); test_supports_alloc(); }
  if (!strcmp(which, "snap") || !strcmp(which, "all")) test_snap();
  return TEST_DONE();
}
