/* MEK engine against closed forms, symmetries, finite differences, hand calculations and
 * the hard-magnetic elastica table.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "build_pattern.h"
#include "mek_internal.h"
#include "mf_engine.h"
#include "test_util.h"

#define DEG (MF_PI / 180.0)

static strip_spec accordion(int n, double B_dir_x, double B_dir_y) {
  strip_spec s;
  memset(&s, 0, sizeof s);
  s.length = 119e-3; s.thickness = 3.18e-3; s.width = 15e-3;
  s.E_sub = 564e3; s.rho_sub = 1050; s.E_mae = 1.45e6; s.rho_mae = 2400; s.M = 35000;
  s.n = n;
  for (int i = 0; i < n; ++i) {
    s.at[i] = 4.765e-3 + i * 29.83e-3;
    s.len[i] = 20.3e-3;
    s.thick[i] = 3.18e-3;
    s.mdir[i][0] = (i % 2) ? -1.0 : 1.0;
    s.mdir[i][1] = 0.0;
  }
  s.field_dir[0] = B_dir_x; s.field_dir[1] = B_dir_y;
  return s;
}

static mf_result *sweep(mf_pattern *p, double Bmax, int n, int links, mf_model **keep) {
  mf_model_options o;
  mf_model_options_default(&o);
  o.links = links;
  mf_model *m = NULL;
  mf_result *r = NULL;
  double *B = malloc((size_t)n * sizeof *B);
  for (int i = 0; i < n; ++i) B[i] = Bmax * (i + 1) / n;
  if (mf_model_create(p, &o, &m) == 0) {
    if (mf_model_solve(m, B, n, NULL, NULL, &r) != 0) printf("solve failed: %s\n", mf_error_last()->msg);
  } else printf("create failed: %s\n", mf_error_last()->msg);
  free(B);
  if (keep) *keep = m; else mf_model_destroy(&m);
  return r;
}

/* one hinge, one patch, field perpendicular to the magnetization: k theta = m B cos theta */
static void test_single_hinge(void) {
  strip_spec s = accordion(1, 0, 1);
  s.length = 30e-3;
  s.at[0] = 5e-3;
  s.len[0] = 20e-3;
  mf_pattern *p = build_strip(&s);
  mf_result *r = sweep(p, 0.2, 8, 0, NULL);
  double EI = s.E_sub * s.width * pow(s.thickness, 3) / 12.0, k = EI / 5e-3;
  double mom = s.M * 20e-3 * 3.18e-3 * 15e-3;
  double worst = 0.0;
  for (int i = 0; r && i < r->n_rows; ++i) {
    double B = r->B[i], th = 0.0;
    for (int it = 0; it < 100; ++it) th -= (k * th - mom * B * cos(th)) / (k + mom * B * sin(th));  /* scalar Newton */
    worst = fmax(worst, fabs(r->fold[i] - th));
  }
  CHECK(r && r->n_rows == 8, "single hinge solved all fields");
  CHECK(worst < 1e-9, "single hinge vs k theta = m B cos theta: max error %.3e rad (tol 1e-9)", worst);
  printf("single hinge: max |theta - closed form| = %.2e rad\n", worst);
  mf_result_destroy(&r);
  mf_pattern_destroy(&p);
}

/* flipping every polarity flips every fold; rotating field and polarities together changes nothing */
static void test_symmetries(void) {
  strip_spec s = accordion(4, 0, 1), f = s, rot = s;
  for (int i = 0; i < 4; ++i) { f.mdir[i][0] = -s.mdir[i][0]; f.mdir[i][1] = -s.mdir[i][1]; }
  double a = 0.7;
  for (int i = 0; i < 4; ++i) {
    rot.mdir[i][0] = cos(a) * s.mdir[i][0] - sin(a) * s.mdir[i][1];
    rot.mdir[i][1] = sin(a) * s.mdir[i][0] + cos(a) * s.mdir[i][1];
  }
  rot.field_dir[0] = -sin(a);
  rot.field_dir[1] = cos(a);
  mf_pattern *p0 = build_strip(&s), *p1 = build_strip(&f), *p2 = build_strip(&rot);
  mf_result *r0 = sweep(p0, 0.2, 10, 0, NULL), *r1 = sweep(p1, 0.2, 10, 0, NULL), *r2 = sweep(p2, 0.2, 10, 0, NULL);
  double e1 = 0, e2 = 0, big = 0;
  for (int i = 0; r0 && r1 && r2 && i < r0->n_rows * 4; ++i) {
    e1 = fmax(e1, fabs(r0->fold[i] + r1->fold[i]));
    e2 = fmax(e2, fabs(r0->fold[i] - r2->fold[i]));
    big = fmax(big, fabs(r0->fold[i]));
  }
  CHECK(r0 && r1 && r2, "symmetry sweeps solved");
  CHECK(big > 30 * DEG, "the accordion folds (largest fold %.1f deg)", big / DEG);
  CHECK(e1 < 1e-9, "flipped polarities flip folds: max |f + f'| = %.2e rad", e1);
  CHECK(e2 < 1e-9, "rotating field and polarities together: max |f - f'| = %.2e rad", e2);
  /* alternating polarities alternate the fold signs: crease 2 and 3 have opposite signs */
  if (r0) {
    int last = r0->n_rows - 1;
    CHECK(r0->fold[last * 4 + 1] * r0->fold[last * 4 + 2] < 0, "alternating polarities give alternating folds");
  }
  mf_result_destroy(&r0); mf_result_destroy(&r1); mf_result_destroy(&r2);
  mf_pattern_destroy(&p0); mf_pattern_destroy(&p1); mf_pattern_destroy(&p2);
}

static double frand(unsigned *seed) { *seed = *seed * 1103515245u + 12345u; return ((*seed >> 8) & 0xFFFF) / 65535.0; }

/* gradient and Hessian of the energy (and of the constraints) against central differences */
static void fd_check(mf_pattern *p, const char *what, double B) {
  mf_model *m = NULL;
  if (mf_model_create(p, NULL, &m)) { CHECK(0, "%s: create: %s", what, mf_error_last()->msg); return; }
  int n = mf_model_n_state(m);
  mf_mek *k = mf_mek_of(m);
  double *x = calloc((size_t)n, sizeof *x), *g = calloc((size_t)n, sizeof *g), *H = calloc((size_t)(n * n), sizeof *H);
  double *gp = calloc((size_t)n, sizeof *gp), *gm = calloc((size_t)n, sizeof *gm);
  unsigned seed = 12345u;
  double worst_g = 0, worst_H = 0, worst_c = 0, worst_cH = 0;
  for (int trial = 0; trial < 5; ++trial) {
    for (int i = 0; i < n; ++i) x[i] = (frand(&seed) - 0.5) * 1.2;     /* angles within +-0.6 rad, strains too */
    for (int i = 0; i < k->n_stretches; ++i) x[k->stretches[i].s] *= 0.05;
    double E0;
    mf_mek_energy(m, B, x, &E0, g, H);
    double gs = 0, Hs = 0;
    for (int i = 0; i < n; ++i) gs = fmax(gs, fabs(g[i]));
    for (int i = 0; i < n * n; ++i) Hs = fmax(Hs, fabs(H[i]));
    for (int i = 0; i < n; ++i) {
      double h = 1e-6, xi = x[i], Ep, Em;
      x[i] = xi + h; mf_mek_energy(m, B, x, &Ep, gp, NULL);
      x[i] = xi - h; mf_mek_energy(m, B, x, &Em, gm, NULL);
      x[i] = xi;
      worst_g = fmax(worst_g, fabs((Ep - Em) / (2 * h) - g[i]) / gs);
      for (int j = 0; j < n; ++j) worst_H = fmax(worst_H, fabs((gp[j] - gm[j]) / (2 * h) - H[j * n + i]) / Hs);
    }
    if (k->n_con) {   /* constraints: Jacobian and lambda-weighted Hessian */
      double c[2], cp[2], cm2[2], lam[2] = {0.37, -1.3};
      double *J = calloc((size_t)(2 * n), sizeof *J), *Jp = calloc((size_t)(2 * n), sizeof *J),
             *Jm = calloc((size_t)(2 * n), sizeof *J);
      mf_band_zero(&k->H);
      mf_mek_eval_constraints(k, x, lam, c, J, &k->H);
      for (int i = 0; i < n; ++i) {
        double h = 1e-6, xi = x[i];
        x[i] = xi + h; mf_mek_eval_constraints(k, x, NULL, cp, Jp, NULL);
        x[i] = xi - h; mf_mek_eval_constraints(k, x, NULL, cm2, Jm, NULL);
        x[i] = xi;
        for (int q = 0; q < k->n_con; ++q) worst_c = fmax(worst_c, fabs((cp[q] - cm2[q]) / (2 * h) - J[q * n + i]) / k->length);
        for (int j = 0; j < n; ++j) {
          double fd = 0;
          for (int q = 0; q < k->n_con; ++q) fd += lam[q] * (Jp[q * n + j] - Jm[q * n + j]) / (2 * h);
          worst_cH = fmax(worst_cH, fabs(fd - mf_band_get(&k->H, i, j)) / k->length);
        }
      }
      free(J); free(Jp); free(Jm);
    }
  }
  /* central differences: error ~ h^2 f''' ~ 1e-12 relative, rounding ~ eps/h ~ 1e-10 */
  CHECK(worst_g < 1e-7, "%s: gradient vs central differences, scaled error %.2e", what, worst_g);
  CHECK(worst_H < 1e-7, "%s: Hessian vs central differences of the gradient, scaled error %.2e", what, worst_H);
  if (k->n_con) {
    CHECK(worst_c < 1e-7, "%s: constraint Jacobian scaled error %.2e", what, worst_c);
    CHECK(worst_cH < 1e-7, "%s: constraint Hessian scaled error %.2e", what, worst_cH);
  }
  printf("%s: FD scaled errors: gradient %.1e, Hessian %.1e%s\n", what, worst_g, worst_H, k->n_con ? " (+ constraints)" : "");
  free(x); free(g); free(H); free(gp); free(gm);
  mf_model_destroy(&m);
}

static void test_derivatives(void) {
  strip_spec s = accordion(4, 0.3, 1.0);
  s.gravity = 1; s.g[0] = 9.81; s.g[1] = -2.0;
  s.face[2] = 1;
  mf_pattern *p = build_strip(&s);
  fd_check(p, "open accordion with gravity", 0.1);
  mf_pattern_destroy(&p);
  s.clamp_end = 1;
  s.length = 125e-3;
  p = build_strip(&s);
  fd_check(p, "closed chain with gravity", 0.1);
  mf_pattern_destroy(&p);
  /* every effect of the catalog at once, open and closed chains */
  for (int which = -1; which < 10; ++which) {   /* -1: all open; 0..7: one effect alone; 8, 9: all closed */
    int closed = which >= 8;
    strip_spec e = accordion(4, 0.3, 1.0);
    e.clamp_end = closed;
    e.length = closed ? 125e-3 : 119e-3;
    p = build_strip(&e);
    const char *names[] = {"gravity", "induced-magnetization", "hinge-stiffening", "particle-rotation", "field-gradient",
                           "patch-interaction", "crease-stiffness", "patch-magnetization"};
    double vals[][2] = {{9.81, 30}, {0.8, 0}, {1.5, 0}, {3e3, 0}, {4.0, 0}, {50.0, 0}, {1.7, 0}, {0.6, 0}};
    int locs[] = {0, 0, 0, 0, 0, 0, 2, 3};
    for (int i = 0; i < 8; ++i) {
      if (which >= 0 && which < 8 && i != which) continue;
      mf_effect ef;
      memset(&ef, 0, sizeof ef);
      strcpy(ef.name, names[i]);
      ef.location = locs[i];
      ef.params[0] = vals[i][0];
      ef.params[1] = vals[i][1];
      ef.n_params = i == 0 ? 2 : 1;
      mf_pattern_add_effect(p, &ef);
    }
    char what[96];
    snprintf(what, sizeof what, "%s chain with %s", closed ? "closed" : "open",
             (which < 0 || which >= 8) ? "every effect" : names[which]);
    fd_check(p, what, which == 9 ? 0.0 : 0.15);
    mf_pattern_destroy(&p);
  }
  strip_spec r;
  memset(&r, 0, sizeof r);
  r.length = 0.05; r.thickness = 1e-3; r.width = 5e-3; r.E_sub = 1e6; r.M = 1e5; r.rho_mae = 3000;
  r.monolithic = 1; r.strip_mdir[0] = 1; r.field_dir[0] = 0.2; r.field_dir[1] = 1; r.gravity = 1; r.g[1] = -9.81;
  p = build_strip(&r);
  fd_check(p, "monolithic rod with gravity", 0.05);
  mf_pattern_destroy(&p);
}

/* clamped-clamped, one patch: the chain cannot rotate; the transverse reaction carries the
 * magnetic couple: F_y = m B / (c + l) (moment about the start, the creases' arcs counted at
 * their chord midpoints); an axial pull delta gives F_x = -E A delta / (sum of crease lengths). */
static void test_closed_chain(void) {
  strip_spec s;
  memset(&s, 0, sizeof s);
  double c = 6e-3, l = 20e-3;
  s.length = 2 * c + l; s.thickness = 2e-3; s.width = 10e-3; s.E_sub = 500e3; s.M = 40000;
  s.n = 1; s.at[0] = c; s.len[0] = l; s.thick[0] = 2e-3; s.mdir[0][0] = 1;
  s.field_dir[1] = 1; s.clamp_end = 1;
  mf_pattern *p = build_strip(&s);
  mf_result *r = sweep(p, 0.05, 5, 0, NULL);
  double mom = s.M * l * 2e-3 * 10e-3, worst = 0;
  for (int i = 0; r && i < r->n_rows; ++i) {
    double Fy = mom * r->B[i] / (c + l);
    worst = fmax(worst, fabs(r->force[2 * i + 1] - Fy) / Fy);
    worst = fmax(worst, fabs(r->force[2 * i]) / Fy);
  }
  CHECK(r && r->n_rows == 5, "clamped-clamped chain solved");
  CHECK(worst < 1e-9, "clamped-clamped reaction vs m B / (c + l): relative error %.2e", worst);
  printf("clamped-clamped: reaction force relative error %.2e\n", worst);
  mf_result_destroy(&r);
  mf_pattern_destroy(&p);
  s.displace = 1; s.displace_has[0] = 1; s.displace_value[0] = 0.1e-3;
  s.M = 0;
  s.n = 1;
  p = build_strip(&s);
  /* a non-magnetic patch is refused by validation; here the engine only needs the moment 0 */
  r = sweep(p, 0.0, 1, 0, NULL);
  double N = s.E_sub * s.width * s.thickness * 0.1e-3 / (2 * c);
  CHECK(r && fabs(r->force[0] + N) < 1e-9 * N, "axial pull: F_x = %.6g N, expected %.6g N", r ? r->force[0] : NAN, -N);
  mf_result_destroy(&r);
  mf_pattern_destroy(&p);
}

/* the hard-magnetic elastica: theta'' + Lambda sin(phi - theta) = 0 */
typedef struct { double phi, Lambda, tip_deg, x, y; } elastica_row;

static int read_elastica(elastica_row *rows, int max) {
  char path[1024];
  snprintf(path, sizeof path, "%s/docs/data/hard_magnetic_elastica.csv", MF_SOURCE_DIR);
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  char line[256];
  int n = 0;
  if (!fgets(line, sizeof line, f)) { fclose(f); return 0; }
  while (n < max && fgets(line, sizeof line, f))
    if (sscanf(line, "%lf,%lf,%lf,%lf,%lf", &rows[n].phi, &rows[n].Lambda, &rows[n].tip_deg, &rows[n].x, &rows[n].y) == 5) n++;
  fclose(f);
  return n;
}

/* tip angles (deg) of the rod at the table's Lambdas for phi, with N links */
static int rod_tips(const elastica_row *rows, int nrows, double phi, int N, double *tip_deg, double *pos, int *idx) {
  strip_spec s;
  memset(&s, 0, sizeof s);
  s.length = 0.05; s.thickness = 1e-3; s.width = 5e-3; s.E_sub = 1.2e6; s.M = 100e3;
  s.monolithic = 1; s.strip_mdir[0] = 1;
  s.field_dir[0] = cos(phi * DEG); s.field_dir[1] = sin(phi * DEG);
  double EI = s.E_sub * s.width * pow(s.thickness, 3) / 12.0, A = s.thickness * s.width;
  double B_per_Lambda = EI / (s.M * A * s.length * s.length);   /* Lambda = M B A L^2 / (E I) */
  double Bs[16];
  int nb = 0;
  for (int i = 0; i < nrows; ++i)
    if (rows[i].phi == phi && rows[i].Lambda <= 10.0 + 1e-9) { idx[nb] = i; Bs[nb++] = rows[i].Lambda * B_per_Lambda; }
  mf_pattern *p = build_strip(&s);
  mf_model_options o;
  mf_model_options_default(&o);
  o.links = N;
  mf_model *m = NULL;
  mf_result *r = NULL;
  int ok = mf_model_create(p, &o, &m) == 0 && mf_model_solve(m, Bs, nb, NULL, NULL, &r) == 0;
  if (!ok) printf("rod N=%d phi=%g: %s\n", N, phi, mf_error_last()->msg);
  for (int j = 0; ok && j < nb; ++j) {
    tip_deg[j] = r->tip_angle[j] / DEG;
    pos[2 * j] = r->tip[2 * j] / s.length;
    pos[2 * j + 1] = r->tip[2 * j + 1] / s.length;
  }
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
  return ok ? nb : 0;
}

static double max_abs_diff(const double *a, const double *b, int n) {
  double d = 0;
  for (int i = 0; i < n; ++i) d = fmax(d, fabs(a[i] - b[i]));
  return d;
}

static void test_elastica(void) {
  elastica_row rows[64];
  int n = read_elastica(rows, 64);
  CHECK(n >= 32, "read the elastica table (%d rows)", n);
  if (n < 32) return;
  double phis[2] = {90.0, 135.0};
  for (int k = 0; k < 2; ++k) {
    int idx[16], Ns[4] = {25, 50, 100, 200}, nb = 0;
    double tip[5][16], pos[5][32], ref[16], refpos[32];
    for (int j = 0; j < 4; ++j) nb = rod_tips(rows, n, phis[k], Ns[j], tip[j], pos[j], idx);
    int nbr = rod_tips(rows, n, phis[k], 3200, ref, refpos, idx);
    CHECK(nb > 0 && nbr == nb, "phi=%g: rods solved", phis[k]);
    if (nb == 0 || nbr != nb) continue;
    /* 1: against the table (3 decimals) at N = 200 */
    double etab = 0, ptab = 0;
    for (int j = 0; j < nb; ++j) {
      etab = fmax(etab, fabs(tip[3][j] - rows[idx[j]].tip_deg));
      ptab = fmax(ptab, hypot(pos[3][2 * j] - rows[idx[j]].x, pos[3][2 * j + 1] - rows[idx[j]].y));
    }
    /* 2: the rate, against N = 3200 (the table's rounding, 5e-4 deg, would hide it) */
    double e25 = max_abs_diff(tip[0], ref, nb), e50 = max_abs_diff(tip[1], ref, nb), e100 = max_abs_diff(tip[2], ref, nb);
    double r1 = log(e25 / e50) / log(2.0), r2 = log(e50 / e100) / log(2.0);
    double eref = 0;
    for (int j = 0; j < nb; ++j) eref = fmax(eref, fabs(ref[j] - rows[idx[j]].tip_deg));
    printf("elastica phi=%g, Lambda 0.5..10: tip angle error vs table %.4f deg at N=200 (N=3200: %.4f), tip position %.1e L; "
           "self-convergence %.2e/%.2e/%.2e deg at N=25/50/100, rates %.2f %.2f (expected 2)\n",
           phis[k], etab, eref, ptab, e25, e50, e100, r1, r2);
    CHECK(etab < 0.2, "phi=%g: tip angle error at N=200 is %.4f deg (< 0.2)", phis[k], etab);
    CHECK(eref < 1e-3, "phi=%g: converged rod within the table's rounding: %.4f deg", phis[k], eref);
    CHECK(fabs(r1 - 2) < 0.15 && fabs(r2 - 2) < 0.15, "phi=%g: rates %.2f %.2f, expected 2 (1/N^2)", phis[k], r1, r2);
    CHECK(ptab < 1e-3, "phi=%g: tip position error %.1e L (< 1e-3 L; table rounded to 1e-4)", phis[k], ptab);
  }
}

/* Stability: a rod in an antiparallel field stays straight until Lambda_c = pi^2/4 (theta'' +
 * Lambda sin theta = 0, theta(0) = 0, theta'(1) = 0). The straight state's Hessian is linear in
 * B, so the smallest eigenvalue extrapolated to zero from two fields below gives Lambda_c; past
 * it the engine must report the bifurcation and follow the stable (buckled) branch. */
static void test_buckling(void) {
  strip_spec s;
  memset(&s, 0, sizeof s);
  s.length = 0.05; s.thickness = 1e-3; s.width = 5e-3; s.E_sub = 1.2e6; s.M = 100e3;
  s.monolithic = 1; s.strip_mdir[0] = 1; s.field_dir[0] = -1; s.field_dir[1] = 0;
  double EI = s.E_sub * s.width * pow(s.thickness, 3) / 12.0, A = s.thickness * s.width;
  double BpL = EI / (s.M * A * s.length * s.length);
  mf_pattern *p = build_strip(&s);
  mf_model_options o;
  mf_model_options_default(&o);
  o.links = 200;
  mf_model *m = NULL;
  mf_result *r = NULL;
  double B[4] = {1.8 * BpL, 2.2 * BpL, 2.8 * BpL, 3.0 * BpL};
  int ok = mf_model_create(p, &o, &m) == 0 && mf_model_solve(m, B, 4, NULL, NULL, &r) == 0;
  CHECK(ok, "antiparallel rod solved: %s", ok ? "" : mf_error_last()->msg);
  if (ok) {
    double l1 = r->min_eig[0], l2 = r->min_eig[1];
    double Lc = 1.8 + (2.2 - 1.8) * l1 / (l1 - l2);             /* linear in B: lambda_min(Lc) = 0 */
    double exact = MF_PI * MF_PI / 4.0;
    printf("buckling: Lambda_c = %.6f from the Hessian spectrum (N = 200), exact pi^2/4 = %.6f, rel. error %.1e; "
           "event at Lambda 2.8: %d, tip angle %.2f deg, stable: %d\n", Lc, exact, fabs(Lc / exact - 1), r->event[2],
           r->tip_angle[2] / DEG, r->n_negative[2] == 0);
    /* discretization error ~ (1/N)^2 = 2.5e-5 */
    CHECK(fabs(Lc / exact - 1) < 1e-3, "critical Lambda %.6f vs pi^2/4 (rel. tol 1e-3)", Lc);
    CHECK(fabs(r->tip_angle[0]) < 1e-9 && fabs(r->tip_angle[1]) < 1e-9 && r->n_negative[1] == 0,
          "straight and stable below Lambda_c");
    CHECK(r->event[2] == MF_EVENT_BIFURCATION && r->lost_stability_row == 2, "the bifurcation is reported past Lambda_c");
    CHECK(fabs(r->tip_angle[2]) > 30 * DEG && r->n_negative[2] == 0 && r->n_negative[3] == 0,
          "the stable buckled branch is followed (tip %.1f deg)", r->tip_angle[2] / DEG);
  }
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
}

/* allocation failures: every failure point gives MF_ERR_MEMORY and leaks nothing */
static void test_alloc_failures(void) {
  strip_spec s = accordion(4, 0, 1);
  s.clamp_end = 1; s.length = 125e-3;
  mf_pattern *p = build_strip(&s);
  long live0 = mf_alloc_live();
  int failures = 0, ok = 0, bad = 0;
  double B[3] = {0.01, 0.02, 0.03};
  for (long k = 1; k < 500 && !ok; ++k) {
    mf_model *m = NULL;
    mf_result *r = NULL;
    mf_alloc_fail_after(k);
    int err = mf_model_create(p, NULL, &m);
    if (!err) err = mf_model_solve(m, B, 3, NULL, NULL, &r);
    mf_alloc_fail_after(0);
    if (err == 0) ok = 1;
    else if (err == MF_ERR_MEMORY) failures++;
    else bad++;
    mf_result_destroy(&r);
    mf_model_destroy(&m);
    if (mf_alloc_live() != live0) { bad++; break; }
  }
  CHECK(ok && bad == 0, "allocation failures: %d injected, all clean (MF_ERR_MEMORY, no leak); bad %d", failures, bad);
  mf_pattern_destroy(&p);
}

int main(void) {
  test_single_hinge();
  test_symmetries();
  test_derivatives();
  test_closed_chain();
  test_elastica();
  test_buckling();
  test_alloc_failures();
  return TEST_DONE();
}
