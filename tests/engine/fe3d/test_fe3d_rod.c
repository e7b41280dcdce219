/* The 3D FE solver (engine/fe3d/fe3d_model.c, fe3d_solve.c) on a clamped rod.
 *
 *   gradient  the assembled gradient vs central differences of the assembled energy, and the
 *             solve of a tiny rod converging at B = 0 in zero iterations (rest state)
 *   gradient_mixed  the same in the mixed form, and its Newton step (the saddle-point solve) against
 *             central differences of the gradient
 *   locking   nu = 0.4995 with the beam clamp: mixed form vs elastica, the displacement form locked;
 *             the two forms at nu = 0.3 (test_locking)
 *   rod       a narrow rod (w = 2 h, L/h = 40), magnetized along its axis, field across (along
 *             y), neo-Hookean, nu = 0.3, element size h, with the F- and the R-based Zeeman
 *             energy: tip y/L (asserted within 1 %), x/L and the end rotation (printed) against
 *             the hard-magnetic elastica
 *             (docs/data/hard_magnetic_elastica.csv, phi = 90 deg) at
 *             Lambda = 12 M B L^2 / (E h^2) = 1, 2, 5, 10
 *
 * Why nu = 0.3 and not nearer 0.5: the 3D clamp fixes the whole face x = 0, so it also stops the
 * section's Poisson contraction there, which the elastica's clamp (a rigid section, free to
 * contract) does not. That stiffens a layer of about h at the root, where the bending moment is
 * largest: an error that falls as h/L and grows with nu. Measured (docs/fe3d.md, "Solver"):
 * tip y/L at Lambda = 1, element size h, -2.22 % (L/h = 20) and -1.16 % (L/h = 40) at nu = 0.45,
 * -0.66 % and -0.38 % at nu = 0.3. The elastica itself does not depend on nu.
 *
 * Environment (for the studies of docs/fe3d.md): MF_LH (L/h, default 40), MF_LAYERS (elements
 * through the thickness, default 1: size h), MF_NU (default 0.3), MF_SIZE (element size / h, overriding
 * MF_LAYERS), MF_FOLLOW (0 or 1: only that Zeeman energy), MF_MIXED (1: the mixed form; default 0),
 * MF_BEAM (1: the beam clamp), MF_TOL (Newton's tolerance).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe3d/fe3d_internal.h"
#include "mf_mesh3d.h"
#include "mf_pattern.h"
#include "build_pattern.h"
#include "test_util.h"

static const char *src_dir = MF_SOURCE_DIR;


/* ---------------------------------------------------------------- gradient */

static unsigned long rng = 2026;
static double urand(void) {
  rng = rng * 6364136223846793005UL + 1442695040888963407UL;
  return (double)(rng >> 11) / 9007199254740992.0;
}

/* the Newton step of the mixed form: with the tangent at u assembled and factored, the u part du
 * of [K_uu B^T; B -M_K] (du, dp) = (b, 0) must satisfy Pi''(u) du = b for the reduced energy
 * Pi(u) = L(u, p(u)): central differences of the assembled gradient along du against b (the
 * tangent factored unshifted; *neg its negative pivots less the n_p of -M_K) */
static double mixed_step_check(mf_fe3d *fe, double B, const double *u, double h, int *neg) {
  int n = fe->n_state;
  double *b = calloc((size_t)fe->n_sys, sizeof *b), *U = malloc((size_t)n * sizeof *U), *gp = malloc((size_t)n * sizeof *gp),
         *gm = malloc((size_t)n * sizeof *gm), *du = malloc((size_t)fe->n_sys * sizeof *du), E, err = INFINITY, bmax = 0.0,
         dmax = 0.0, e = 0.0;
  int nz = 0;
  if (fe3d_assemble(fe, B, u, &E, fe->R, NULL, 1) || mf_sparse_factor(fe->K, 0.0)) goto done;   /* unshifted */
  mf_sparse_inertia(fe->K, neg, &nz);
  if (nz) goto done;
  *neg -= fe->n_p;
  for (int k = 0; k < fe->n_free; ++k) { b[k] = urand() - 0.5; bmax = fmax(bmax, fabs(b[k])); }
  memcpy(du, b, (size_t)fe->n_sys * sizeof *du);
  int rc = mf_sparse_solve(fe->K, 1, du, fe->n_sys);
  for (int k = 0; k < fe->n_free; ++k) dmax = fmax(dmax, fabs(du[k]));
  double eps = 1e-5 * h / dmax;       /* a node moves by at most 1e-5 h: the rounding of g (~1e-16 of the
                                       * element forces, divided by eps) stays below 1e-6 of b */
  for (int sgn = 0; sgn < 2 && !rc; ++sgn) {
    memcpy(U, u, (size_t)n * sizeof *U);
    for (int k = 0; k < fe->n_free; ++k) U[fe->fdof[k]] += (sgn ? -eps : eps) * du[k];
    rc = mf_fe3d_energy(fe, B, U, &E, sgn ? gm : gp);
  }
  for (int k = 0; k < fe->n_free && !rc; ++k) e = fmax(e, fabs((gp[fe->fdof[k]] - gm[fe->fdof[k]]) / (2 * eps) - b[k]));
  if (!rc) err = e / bmax;
done:
  free(du);
  free(b); free(U); free(gp); free(gm);
  return err;
}

/* The beam clamp on the rod's mesh: fixed are u_x of every clamp-face node (x = 0), u_y of the
 * bottom edge's (y = 0) and u_z of one node of that edge, the one nearest mid-width (z = 0); the
 * uniaxial field u = (e x, -n e y, -n e (z - z0)) with its free contraction is admissible (zero
 * at every fixed DoF); no combination of the six rigid modes is admissible (their values at the
 * fixed DoFs have a Gram matrix of rank 6: Cholesky pivots against the largest); the rest tangent
 * has no negative or zero pivot besides the pressures' */
static void check_beam_clamp(const mf_pattern *p, const mf_mesh3d *mesh, double h) {
  mf_fe3d_options fo;
  mf_fe3d_options_default(&fo);
  fo.beam_clamp = 1;
  mf_fe3d *fe = NULL;
  double *u = NULL, E;
  int rc = mf_fe3d_create(p, mesh, &fo, &fe);
  CHECK(rc == 0, "beam clamp: create: %s", mf_error_last()->msg);
  if (rc) return;
  int n_face = 0, n_edge = 0, iz = -1, nz_fixed = 0, bad = 0, neg = -2;
  double zbest = INFINITY, z0 = NAN, tol = 1e-9 * h;
  for (int i = 0; i < fe->n_nodes; ++i) {
    const double *X = fe->X + 3 * i;
    if (fabs(X[0]) > tol) continue;
    n_face++;
    if (fabs(X[1]) > tol) continue;
    n_edge++;
    if (fabs(X[2]) < zbest) { zbest = fabs(X[2]); iz = i; }
  }
  for (int i = 0; i < fe->n_nodes; ++i)
    if (fe->fmap[3 * i + 2] < 0) { nz_fixed++; z0 = fe->X[3 * i + 2]; if (fabs(z0) > zbest) bad++; }
  for (int k = 0; k < fe->n_state; ++k)
    if (fe->fmap[k] < 0) {
      const double *X = fe->X + 3 * (k / 3);
      double f[3] = {0.01 * X[0], -0.4 * 0.01 * X[1], -0.4 * 0.01 * (X[2] - z0)};
      if (fabs(f[k % 3]) > 1e-12 * h) bad++;
    }
  double Gm[36] = {0}, pmin = INFINITY, pmax = 0.0;
  for (int k = 0; k < fe->n_state; ++k)
    if (fe->fmap[k] < 0) {
      const double *X = fe->X + 3 * (k / 3);
      double d[3] = {X[0] / h, X[1] / h - 0.5, X[2] / h}, r[6];              /* about (0, h/2, 0), in units of h */
      int c = k % 3;
      for (int m = 0; m < 3; ++m) r[m] = c == m;                            /* translations */
      for (int m = 0; m < 3; ++m) {                                        /* rotations: (e_m x d)_c */
        double e[3] = {m == 0, m == 1, m == 2};
        double cr[3] = {e[1] * d[2] - e[2] * d[1], e[2] * d[0] - e[0] * d[2], e[0] * d[1] - e[1] * d[0]};
        r[3 + m] = cr[c];
      }
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) Gm[6 * a + b] += r[a] * r[b];
    }
  for (int j = 0; j < 6; ++j) {                                            /* Cholesky in place */
    for (int k = 0; k < j; ++k) Gm[6 * j + j] -= Gm[6 * j + k] * Gm[6 * j + k];
    double piv = Gm[6 * j + j];
    pmin = fmin(pmin, piv);
    pmax = fmax(pmax, piv);
    if (!(piv > 0.0)) break;
    Gm[6 * j + j] = sqrt(piv);
    for (int i = j + 1; i < 6; ++i) {
      for (int k = 0; k < j; ++k) Gm[6 * i + j] -= Gm[6 * i + k] * Gm[6 * j + k];
      Gm[6 * i + j] /= Gm[6 * j + j];
    }
  }
  printf("beam clamp: the rigid modes at the fixed DoFs: Gram matrix's smallest / largest Cholesky pivot %.2e\n", pmin / pmax);
  CHECK(pmin > 1e-6 * pmax, "beam clamp: a rigid mode is left (pivot ratio %.3g)", pmin / pmax);
  u = calloc((size_t)fe->n_state, sizeof *u);
  rc = fe3d_assemble(fe, 0.0, u, &E, fe->R, NULL, 1);
  long shifted = fe->st.shifted;
  int f = rc ? -1 : fe3d_mixed_factor(fe, &neg);
  printf("beam clamp: %d fixed DoFs (%d face nodes' u_x, %d bottom-edge nodes' u_y, %d u_z at z = %.3g mm; nearest mid-width "
         "%.3g mm); the uniaxial field with free contraction admissible (%d violations); rest tangent: %d negative pivots "
         "besides the pressures, %s\n", fe->n_state - fe->n_free, n_face, n_edge, nz_fixed, 1e3 * z0, 1e3 * zbest, bad, neg,
         fe->st.shifted == shifted ? "not shifted" : "shifted");
  CHECK(fe->n_state - fe->n_free == n_face + n_edge + 1 && nz_fixed == 1 && iz >= 0 && bad == 0, "beam clamp DoFs");
  CHECK(f == 0 && neg == 0 && fe->st.shifted == shifted, "beam clamp: the rest tangent is positive definite (%d)", neg);
  free(u);
  mf_fe3d_destroy(&fe);
}

static void test_gradient(int mixed) {
  double L = 8e-3, h = 1e-3, w = 2e-3, E = 8.7e5, M = 1e5, md[2] = {1, 0}, fd[2] = {0.6, 0.8};
  mf_pattern *p = build_bare_strip(MF_MAT_NEO_HOOKEAN, E, 0.45, M, md, L, h, w, fd);
  mf_mesh3d *mesh = NULL;
  mf_fe3d *fe = NULL;
  mf_result *r = NULL;
  double *u = NULL, *g = NULL;
  mf_mesh3d_options mo;
  mf_mesh3d_options_default(&mo);
  mo.layers = 1;
  mf_fe3d_options fo;
  mf_fe3d_options_default(&fo);
  fo.mixed = mixed;
  const char *form = mixed ? "mixed" : "displacement";
  int rc = mf_mesh3d_build(p, &mo, &mesh, NULL);
  CHECK(rc == 0, "gradient: mesh: %s", mf_error_last()->msg);
  rc = rc ? rc : mf_fe3d_create(p, mesh, &fo, &fe);
  CHECK(rc == 0, "gradient: create: %s", mf_error_last()->msg);
  if (rc) goto done;
  int n = mf_fe3d_n_state(fe);
  u = calloc((size_t)n, sizeof *u);
  g = calloc((size_t)n, sizeof *g);
  /* a smooth bending field plus a little noise (fixed DoFs are differentiated too) */
  mf_mesh3d_data v;
  mf_mesh3d_view(mesh, &v);
  for (int i = 0; i < v.n_nodes; ++i) {
    double X = v.xyz[3 * i];
    u[3 * i + 1] = 0.2 * X * X / L;
    for (int c = 0; c < 3; ++c) u[3 * i + c] += 1e-5 * (urand() - 0.5);
  }
  double B = 0.01, E0 = 0.0;
  CHECK(mf_fe3d_energy(fe, B, u, &E0, g) == 0, "gradient: energy");
  double worst = 0.0, gmax = 0.0;
  for (int i = 0; i < n; ++i) gmax = fmax(gmax, fabs(g[i]));
  for (int t = 0; t < 40; ++t) {
    int i = (int)(urand() * n) % n;
    double s = 1e-7 * h, ui = u[i], Ep = 0, Em = 0;
    u[i] = ui + s; mf_fe3d_energy(fe, B, u, &Ep, NULL);
    u[i] = ui - s; mf_fe3d_energy(fe, B, u, &Em, NULL);
    u[i] = ui;
    worst = fmax(worst, fabs((Ep - Em) / (2 * s) - g[i]) / gmax);
  }
  printf("gradient (%s form): %d DoFs (%d pressures), max |FD - g| / max |g| over 40 DoFs %.2e\n", form, n, fe->n_p, worst);
  CHECK(worst < 1e-6, "gradient vs FD: %.3e", worst);
  if (mixed) {
    int neg = -2;
    double es = mixed_step_check(fe, B, u, h, &neg);
    printf("mixed Newton step: |FD of g along du - b| / |b| %.2e (Pi'' du = b; %d negative pivots besides the %d of -M_K)\n",
           es, neg, fe->n_p);
    CHECK(es < 1e-5, "mixed step: Pi'' du vs b %.3e", es);
    check_beam_clamp(p, mesh, h);
  }
  /* at B = 0 the rest state is the equilibrium: no Newton iteration, tip at (L, 0) */
  double B0 = 0.0;
  rc = mf_fe3d_solve(fe, &B0, 1, NULL, NULL, &r);
  CHECK(rc == 0 && r && r->n_rows == 1, "rest: %s", mf_error_last()->msg);
  if (rc == 0 && r) {
    printf("rest: %d iterations, tip (%.3e, %.3e) m vs (L, 0), angle %.1e\n", r->iterations[0], r->tip[0] - L, r->tip[1],
           r->tip_angle[0]);
    CHECK(r->iterations[0] == 0 && fabs(r->tip[0] - L) < 1e-12 * L && fabs(r->tip[1]) < 1e-12 * L &&
              fabs(r->tip_angle[0]) < 1e-12,
          "rest state");
  }
  /* every allocation of mf_fe3d_create and of a one-row sweep made to fail in turn: MF_ERR_MEMORY
   * (or, where CHOLMOD recovers on its own, the same row), nothing leaks */
  if (rc == 0 && r) {
    double B1 = 2e-4, y1 = NAN;
    mf_result *r1 = NULL;
    CHECK(mf_fe3d_solve(fe, &B1, 1, NULL, NULL, &r1) == 0, "one row: %s", mf_error_last()->msg);
    if (r1) y1 = r1->tip[1];
    mf_result_destroy(&r1);
    int failures = 0, same = 0, bad = 0;
    for (int phase = 0; phase < 2; ++phase) {
      long c0 = mf_alloc_count();
      mf_fe3d *fk = NULL;
      if (mf_fe3d_create(p, mesh, &fo, &fk)) { bad++; break; }
      if (phase == 1) {
        c0 = mf_alloc_count();
        mf_fe3d_solve(fk, &B1, 1, NULL, NULL, &r1);
      }
      long calls = mf_alloc_count() - c0;
      mf_result_destroy(&r1);
      mf_fe3d_destroy(&fk);
      for (long k = 1; k <= calls; ++k) {
        long live0 = mf_alloc_live();
        int err = 0;
        if (phase == 1) err = mf_fe3d_create(p, mesh, &fo, &fk);
        mf_alloc_fail_after(k);
        if (phase == 0) err = mf_fe3d_create(p, mesh, &fo, &fk);
        else if (!err) err = mf_fe3d_solve(fk, &B1, 1, NULL, NULL, &r1);
        mf_alloc_fail_after(0);
        if (err == MF_ERR_MEMORY && (phase == 1 || !fk)) failures++;
        else if (err == 0 && (phase == 0 ? fk != NULL : (r1 && r1->n_rows == 1 && r1->tip[1] == y1))) same++;
        else if (bad++ < 3) printf("phase %d allocation %ld of %ld: error %d (%s)\n", phase, k, calls, err, mf_error_last()->msg);
        mf_result_destroy(&r1);
        mf_fe3d_destroy(&fk);
        if (mf_alloc_live() != live0) { bad++; printf("allocation %ld: %ld blocks leak\n", k, mf_alloc_live() - live0); break; }
      }
      printf("%s: each of %ld allocations made to fail\n", phase ? "a one-row sweep" : "mf_fe3d_create", calls);
    }
    printf("allocation failures: %d MF_ERR_MEMORY, %d the same result, %d other\n", failures, same, bad);
    CHECK(bad == 0 && failures > 0, "allocation failures: %d MF_ERR_MEMORY, %d the same, %d bad", failures, same, bad);
  }
done:
  free(u);
  free(g);
  mf_result_destroy(&r);
  mf_fe3d_destroy(&fe);
  mf_mesh3d_destroy(&mesh);
  mf_pattern_destroy(&p);
}

/* ---------------------------------------------------------------- rod vs elastica */

typedef struct { double Lambda, tip_deg, x, y; } ela_row;

static int read_elastica(double phi, ela_row *rows, int max) {
  char path[4096];
  snprintf(path, sizeof path, "%s/docs/data/hard_magnetic_elastica.csv", src_dir);
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  char line[256];
  int n = 0;
  while (fgets(line, sizeof line, f) && n < max) {
    double a, b, c, dx, dy;
    if (sscanf(line, "%lf,%lf,%lf,%lf,%lf", &a, &b, &c, &dx, &dy) == 5 && a == phi) rows[n++] = (ela_row){b, c, dx, dy};
  }
  fclose(f);
  return n;
}

static void test_rod(void) {
  const double Lam[4] = {1, 2, 5, 10}, issue_y[4] = {0.3017, 0.4935, 0.7138, 0.8106};
  ela_row rows[64], ref[4];
  int nr = read_elastica(90.0, rows, 64), found = 0;
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < nr; ++i)
      if (rows[i].Lambda == Lam[k]) { ref[k] = rows[i]; found++; }
  CHECK(found == 4, "elastica table: %d of the 4 rows", found);
  if (found != 4) return;
  for (int k = 0; k < 4; ++k) CHECK(fabs(ref[k].y - issue_y[k]) < 1e-12, "table y/L %g vs the issue's %g", ref[k].y, issue_y[k]);
  double LH = getenv("MF_LH") ? atof(getenv("MF_LH")) : 40.0;
  int layers = getenv("MF_LAYERS") ? atoi(getenv("MF_LAYERS")) : 1;
  double h = 1e-3, w = 2 * h, L = LH * h, G = 3e5, nu = getenv("MF_NU") ? atof(getenv("MF_NU")) : 0.3, E = 2 * G * (1 + nu), M = 1e5;
  double md[2] = {1, 0}, fd[2] = {0, 1}, B[4];
  for (int k = 0; k < 4; ++k) B[k] = Lam[k] * E * h * h / (12.0 * M * L * L);   /* Lambda = 12 M B L^2 / (E h^2) */
  mf_pattern *p = build_bare_strip(MF_MAT_NEO_HOOKEAN, E, nu, M, md, L, h, w, fd);
  mf_mesh3d *mesh = NULL;
  mf_fe3d *fe = NULL;
  mf_result *r = NULL;
  mf_mesh3d_options mo;
  mf_mesh3d_options_default(&mo);
  mo.layers = layers;
  if (getenv("MF_SIZE")) mo.h = atof(getenv("MF_SIZE")) * h;                /* element size in units of h */
  double t0 = mf_clock_seconds();
  int rc = mf_mesh3d_build(p, &mo, &mesh, NULL);
  CHECK(rc == 0, "rod: mesh: %s", mf_error_last()->msg);
  /* both Zeeman energies: -(F M).B and -(R M).B; on a rod that hardly stretches they are the same
   * load (R M = F M / stretch along the axis), so the same tolerance holds */
  int f0 = getenv("MF_FOLLOW") ? atoi(getenv("MF_FOLLOW")) : 0, f1 = getenv("MF_FOLLOW") ? f0 : 1;
  double t_mesh = mf_clock_seconds() - t0;
  for (int follow = f0; follow <= f1 && rc == 0; ++follow) {
    mf_fe3d_options fo;
    mf_fe3d_options_default(&fo);
    fo.follow = follow;
    fo.mixed = getenv("MF_MIXED") ? atoi(getenv("MF_MIXED")) : 0;         /* the displacement form (the table) */
    fo.beam_clamp = getenv("MF_BEAM") ? atoi(getenv("MF_BEAM")) : 0;
    if (getenv("MF_TOL")) fo.tol = atof(getenv("MF_TOL"));
    t0 = mf_clock_seconds();
    rc = mf_fe3d_create(p, mesh, &fo, &fe);
    CHECK(rc == 0, "rod: create: %s", mf_error_last()->msg);
    double t1 = mf_clock_seconds();
    rc = rc ? rc : mf_fe3d_solve(fe, B, 4, NULL, NULL, &r);
    double t2 = mf_clock_seconds();
    CHECK(rc == 0 && r && r->n_rows == 4, "rod: solve: %s", mf_error_last()->msg);
    if (fe) {
      mf_fe3d_stats s;
      mf_fe3d_get_stats(fe, &s);
      printf("rod %s Zeeman, L/h = %g, w = 2 h, nu = %g, %d layers: %d TET10, %ld DoFs (%ld free), nnz K %ld, "
             "nnz L %ld; mesh %.2f s, model %.2f s, sweep %.2f s (assembly %.2f, factorization %.2f, solves %.2f); %ld Newton iterations, %ld factorizations "
             "(%ld shifted), %ld line-search cuts, %ld trials, %ld cut-backs\n",
             follow ? "R-based" : "F-based", LH, nu, layers, s.n_elem, s.dofs, s.free_dofs, s.nnz_K, s.nnz_L, t_mesh,
             t1 - t0, t2 - t1, s.t_assemble, s.t_factor, s.t_solve, s.newton_iters, s.factorizations, s.shifted, s.line_cuts, s.trials, s.cutbacks);
    }
    /* 1 %: the issue's tolerance on tip y/L; x/L and the end angle are printed beside it. The
     * F-based Zeeman energy of a uniform axial M is -M B A y_tip: a dead transverse tip load
     * P = M A B with P L^2 / (E I) = Lambda, the elastica's problem. Beam theory neglects shear
     * (a softening of 3 E I / (kappa G A L^2) ~ 1.3e-3 at L/h = 40), the anticlastic stiffening of
     * the w = 2 h section (w^2 kappa / h <= 0.3 at Lambda = 10, a correction of order nu^2 times its
     * square, ~1e-2 of that) and the clamp's Poisson restraint above: all below 1 % here. */
    for (int k = 0; r && k < r->n_rows; ++k) {
      double y = r->tip[2 * k + 1] / L, x = r->tip[2 * k] / L, a = r->tip_angle[k] * 180.0 / MF_PI;
      double ey = (y - ref[k].y) / ref[k].y, ex = (x - ref[k].x) / ref[k].x, ea = (a - ref[k].tip_deg) / ref[k].tip_deg;
      printf("rod %s Lambda %4.1f (B = %.4f mT): tip y/L %.5f vs %.4f (%+.3f %%), x/L %.5f vs %.4f (%+.3f %%), angle %.3f vs "
             "%.3f deg (%+.3f %%), %d Newton iterations\n",
             follow ? "R" : "F", Lam[k], B[k] * 1e3, y, ref[k].y, 100 * ey, x, ref[k].x, 100 * ex, a, ref[k].tip_deg,
             100 * ea, r->iterations[k]);
      CHECK(fabs(ey) < 0.01, "rod follow %d Lambda %g: tip y/L %.5f vs %.4f", follow, Lam[k], y, ref[k].y);
      CHECK(r->n_negative[k] == 0, "rod Lambda %g: %d negative pivots at a stable state", Lam[k], r->n_negative[k]);
    }
    mf_result_destroy(&r);
    mf_fe3d_destroy(&fe);
  }
  mf_mesh3d_destroy(&mesh);
  mf_pattern_destroy(&p);
}

/* tip y/L at Lambda = 1 of a rod L/h, nu (element size h, F-based Zeeman), or NAN */
static double rod_tip_lambda1(double LH, double nu) {
  double h = 1e-3, w = 2 * h, L = LH * h, G = 3e5, E = 2 * G * (1 + nu), M = 1e5;
  double md[2] = {1, 0}, fd[2] = {0, 1}, B = E * h * h / (12.0 * M * L * L), y = NAN;
  mf_pattern *p = build_bare_strip(MF_MAT_NEO_HOOKEAN, E, nu, M, md, L, h, w, fd);
  mf_mesh3d *mesh = NULL;
  mf_fe3d *fe = NULL;
  mf_result *r = NULL;
  mf_mesh3d_options mo;
  mf_fe3d_options fo;
  mf_mesh3d_options_default(&mo);
  mo.layers = 1;
  mf_fe3d_options_default(&fo);
  fo.mixed = 0;                                                          /* the displacement form's end effect */
  if (p && mf_mesh3d_build(p, &mo, &mesh, NULL) == 0 && mf_fe3d_create(p, mesh, &fo, &fe) == 0 &&
      mf_fe3d_solve(fe, &B, 1, NULL, NULL, &r) == 0 && r && r->n_rows == 1)
    y = r->tip[1] / L;
  CHECK(isfinite(y), "rod L/h = %g, nu = %g: %s", LH, nu, mf_error_last()->msg);
  mf_result_destroy(&r);
  mf_fe3d_destroy(&fe);
  mf_mesh3d_destroy(&mesh);
  mf_pattern_destroy(&p);
  return y;
}

/* The clamp's Poisson restraint, measured rather than avoided: at nu = 0.45 the rod is stiffer
 * than the elastica by an end effect of the fully fixed face x = 0, which must fall as h / L
 * (doubling L/h about halves it: measured -2.22 % and -1.16 %) while nu = 0.3 is within 1 %. */
static void test_clamp_restraint(void) {
  const double y_ref = 0.3017;   /* the elastica at Lambda = 1 (the table above) */
  double e20 = (rod_tip_lambda1(20, 0.45) - y_ref) / y_ref, e40 = (rod_tip_lambda1(40, 0.45) - y_ref) / y_ref;
  printf("clamp restraint at nu = 0.45, Lambda = 1: tip y/L error %+.3f %% at L/h = 20, %+.3f %% at L/h = 40 (ratio %.2f; "
         "an h/L end effect halves)\n", 100 * e20, 100 * e40, e20 / e40);
  CHECK(e20 < 0 && e40 < 0, "the clamp restraint stiffens: errors %+.3f %%, %+.3f %%", 100 * e20, 100 * e40);
  CHECK(e20 / e40 > 1.6 && e20 / e40 < 2.6, "the end effect falls as h/L: ratio %.2f (expected about 2)", e20 / e40);
}

/* ---------------------------------------------------------------- locking */

/* One F-based sweep of the rod (h = 1 mm, w = 2 h, L/h, nu, neo-Hookean, G = 0.3 MPa, M = 100 kA/m,
 * field across) at Lambda [n], element size h / layers, in the mixed or displacement form, with the
 * full or the beam clamp, Newton tolerance tol: tip y/L per row into y [n] (NAN where the sweep
 * stopped), the negative pivots of each row into neg [n]; prints the run's figures. */
static void rod_sweep(double LH, double nu, int layers, int mixed, int beam, double tol, const double *Lam, int n,
                      double *y, int *neg) {
  double h = 1e-3, w = 2 * h, L = LH * h, G = 3e5, E = 2 * G * (1 + nu), M = 1e5, md[2] = {1, 0}, fd[2] = {0, 1}, B[8];
  for (int k = 0; k < n; ++k) { B[k] = Lam[k] * E * h * h / (12.0 * M * L * L); y[k] = NAN; neg[k] = -1; }
  mf_pattern *p = build_bare_strip(MF_MAT_NEO_HOOKEAN, E, nu, M, md, L, h, w, fd);
  mf_mesh3d *mesh = NULL;
  mf_fe3d *fe = NULL;
  mf_result *r = NULL;
  mf_mesh3d_options mo;
  mf_fe3d_options fo;
  mf_mesh3d_options_default(&mo);
  mo.layers = layers;
  mf_fe3d_options_default(&fo);
  fo.mixed = mixed;
  fo.beam_clamp = beam;
  fo.tol = tol;
  double t0 = mf_clock_seconds();
  int rc = p ? mf_mesh3d_build(p, &mo, &mesh, NULL) : MF_ERR_MEMORY;
  rc = rc ? rc : mf_fe3d_create(p, mesh, &fo, &fe);
  CHECK(rc == 0, "rod L/h %g nu %g: %s", LH, nu, mf_error_last()->msg);
  if (rc == 0) {
    rc = mf_fe3d_solve(fe, B, n, NULL, NULL, &r);
    mf_fe3d_stats s;
    mf_fe3d_get_stats(fe, &s);
    printf("  %s form, %s clamp, L/h = %g, nu = %g, %d layer(s), tol %.0e: %d TET10, %ld displacement DoFs, %ld pressures; "
           "%ld Newton iterations, %ld factorizations (%ld shifted), %ld cut-backs, %.1f s; %s\n",
           mixed ? "mixed" : "displacement", beam ? "beam" : "full", LH, nu, layers, tol, s.n_elem, s.dofs, s.pressure_dofs,
           s.newton_iters, s.factorizations, s.shifted, s.cutbacks, mf_clock_seconds() - t0,
           rc ? mf_error_last()->msg : "all rows converged");
    for (int k = 0; r && k < r->n_rows; ++k) { y[k] = r->tip[2 * k + 1] / L; neg[k] = r->n_negative[k]; }
  }
  mf_error_clear();
  mf_result_destroy(&r);
  mf_fe3d_destroy(&fe);
  mf_mesh3d_destroy(&mesh);
  mf_pattern_destroy(&p);
}

/* Locking: the rod at nu = 0.4995 (K = 1000 G) with the beam clamp, against the elastica, at
 * L/h = 20, element size h (one element through the thickness: the coarsest mesh, where locking
 * shows most; L/h = 20 because a sweep at nu = 0.4995 takes ~170 Newton iterations per row). The
 * mixed form within 1 % at every Lambda; the displacement form on the same mesh beside it, at
 * tol 1e-6 (at the default 1e-9 it does not converge: its first field step stalls near a scaled
 * residual of 1e-6), asserted stiffer than the elastica by more than 1 % and by more than 5 times
 * the mixed form's error (measured docs/fe3d.md: 10 and 44 times at Lambda = 1, 2; 6.6 at 10).
 * Then an independent check of the mixed form where the displacement form is good: nu = 0.3, full
 * clamp, element sizes h and h/2: the two forms' tips approach each other (their difference at
 * least halves when h halves; a P2 pair converging at first order at least, the rate the clamp's
 * singular edge leaves). Environment: MF_LH (default 20); MF_LOCK_FULL=1: Lambda = 1, 2, 5, 10
 * (default 1, 2) and also the displacement form at tol 1e-9 (docs/fe3d.md's table). */
static void test_locking(void) {
  const double Lam[4] = {1, 2, 5, 10};
  ela_row rows[64], ref[4];
  int full = getenv("MF_LOCK_FULL") && atoi(getenv("MF_LOCK_FULL")) == 1;
  int nr = read_elastica(90.0, rows, 64), found = 0, n = full ? 4 : 2;
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < nr; ++i)
      if (rows[i].Lambda == Lam[k]) { ref[k] = rows[i]; found++; }
  CHECK(found == 4, "elastica table: %d of the 4 rows", found);
  if (found != 4) return;
  double LH = getenv("MF_LH") ? atof(getenv("MF_LH")) : 20.0, ym[4], yd[4] = {NAN, NAN, NAN, NAN}, ydl[4];
  int nm[4], nd[4] = {-1, -1, -1, -1}, ndl[4];
  printf("locking: nu = 0.4995, beam clamp, L/h = %g, element size h\n", LH);
  /* tol 1e-8: at K = 1000 G the scaled residual levels off near 1.3e-9 - 2.7e-9 (docs/fe3d.md),
   * so the default 1e-9 is reached only by chance */
  rod_sweep(LH, 0.4995, 1, 1, 1, 1e-8, Lam, n, ym, nm);
  if (full) rod_sweep(LH, 0.4995, 1, 0, 1, 1e-9, Lam, n, yd, nd);
  rod_sweep(LH, 0.4995, 1, 0, 1, 1e-6, Lam, n, ydl, ndl);
  for (int k = 0; k < n; ++k) {
    double em = (ym[k] - ref[k].y) / ref[k].y, ed = (yd[k] - ref[k].y) / ref[k].y, edl = (ydl[k] - ref[k].y) / ref[k].y;
    printf("locking Lambda %4.1f: elastica y/L %.4f; mixed %.5f (%+.3f %%, %d negative pivots); displacement %.5f (%+.3f %%), "
           "at tol 1e-6 %.5f (%+.3f %%)\n", Lam[k], ref[k].y, ym[k], 100 * em, nm[k], yd[k], 100 * ed, ydl[k], 100 * edl);
    CHECK(fabs(em) < 0.01, "mixed, nu = 0.4995, Lambda %g: tip y/L %.5f vs %.4f", Lam[k], ym[k], ref[k].y);
    CHECK(nm[k] == 0, "mixed, Lambda %g: %d negative pivots at a stable state", Lam[k], nm[k]);
    CHECK(edl < -0.01 && fabs(edl) > 5 * fabs(em), "displacement form locked at Lambda %g: %+.3f %% vs mixed %+.3f %%", Lam[k],
          100 * edl, 100 * em);
  }
  double y3[2][2], e3[2];
  int n3[2][2];
  printf("mixed vs displacement form at nu = 0.3, full clamp, L/h = %g, Lambda = 1\n", LH);
  for (int l = 0; l < 2; ++l) {
    rod_sweep(LH, 0.3, l + 1, 1, 0, 1e-9, Lam, 1, &y3[l][0], &n3[l][0]);
    rod_sweep(LH, 0.3, l + 1, 0, 0, 1e-9, Lam, 1, &y3[l][1], &n3[l][1]);
    e3[l] = (y3[l][0] - y3[l][1]) / ref[0].y;
    printf("nu = 0.3, element size h/%d: mixed %.5f (%+.3f %%), displacement %.5f (%+.3f %%) vs the elastica; "
           "mixed - displacement %+.3f %% of it\n", l + 1, y3[l][0], 100 * (y3[l][0] - ref[0].y) / ref[0].y, y3[l][1],
           100 * (y3[l][1] - ref[0].y) / ref[0].y, 100 * e3[l]);
  }
  printf("nu = 0.3: |mixed - displacement| falls by %.2f when h halves\n", fabs(e3[0] / e3[1]));
  CHECK(isfinite(e3[0]) && isfinite(e3[1]) && fabs(e3[1]) < 0.5 * fabs(e3[0]), "nu = 0.3: the forms approach each other: "
        "%+.3f %% at h, %+.3f %% at h/2", 100 * e3[0], 100 * e3[1]);
}

int main(int argc, char **argv) {
  const char *g = argc > 1 ? argv[1] : "all";
  int all = !strcmp(g, "all");
  if (all || !strcmp(g, "gradient")) test_gradient(0);
  if (all || !strcmp(g, "gradient_mixed")) test_gradient(1);
  if (all || !strcmp(g, "rod")) test_rod();
  if (all || !strcmp(g, "clamp")) test_clamp_restraint();
  if (all || !strcmp(g, "locking")) test_locking();
  return TEST_DONE();
}
