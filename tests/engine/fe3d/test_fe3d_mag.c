/* 3D magnetostatics (engine/fe3d/fe3d_mag.c) against closed forms (docs/mss.md, "3D magnetostatics").
 *
 *   empty      M = 0 in a box: the uniform applied field, exactly (phi = 0 is the exact discrete solution)
 *   sphere     a uniformly magnetized sphere: interior H = -M/3 (demagnetising factor 1/3), the
 *              error at the default mesh and its convergence rate over three meshes
 *   exterior   outside the sphere, the dipole field of its moment
 *   box        the air box's truncation error: the sphere's N as the box grows (phi = 0 and the dipole
 *              condition), the box rule MF_MAGNET3_BOX_FACTOR
 *   ellipsoid  spheroids' demagnetising factors (prolate c/a = 2, 4; oblate 1/2) against Osborn (1945) / Stoner (1945)
 *   torque     a rigid magnet in a uniform field: Maxwell-stress force ~ 0 and torque m x B_a
 *   cube       a cube's N = 1/3 (symmetry) and its convergence, limited by the edges
 *   mesh       the mesher: regions, groups, the curved surface, the volume, refusals
 *   motion     a rigid motion of the configuration rotates the field; an inverted element is refused
 *   extend     the air's mesh motion: its adjoint, the volume form of the force and torque, a 10 deg
 *              rotation extended and rebased
 *   alloc      every allocation of the solver made to fail in turn: a clean error, no leak
 *   explore    (not a ctest) a table of N against h, box, condition: MAG_SHAPE, MAG_H, MAG_BOX, ...
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe3d/mf_fe3d_mag.h"
#include "mf_mesh3d.h"
#include "mf_mesh3d_magnet.h"
#include "test_util.h"

static const double A_ = 1e-3;      /* m: the magnet's (largest) semi-axis */
static const double M0 = 1e5;       /* A/m (mu0 M = 0.126 T) */

typedef struct {
  double N[3];        /* demagnetising factors along x, y, z: -<H_d,i> / M for M along i */
  double maxdev;      /* max over the magnet's quadrature points of |H_d - <H_d>| / M (M along z) */
  double vol;         /* m^3: the discrete magnet's volume */
  int nodes, elems;
  double t_mesh, t_solve;
} mag_row;

static double now(void) { return mf_clock_seconds(); }

static int last_straightened = -1;   /* of the last mesh built */
static double g_scale = 0;   /* > 0: grading and h_max scale with h (h / (amin g_scale)) */

static int build(int shape, const double a[3], double box, double h, int straight, mf_mesh3d **mesh, double *tm) {
  mf_mesh3d_magnet_options o;
  memset(&o, 0, sizeof o);
  if (getenv("MAG_GRADING")) o.grading = atof(getenv("MAG_GRADING"));
  if (g_scale > 0) {
    double amin = fmin(a[0], fmin(a[1], a[2])), s = h / (amin / g_scale);
    o.grading = 0.4 * s;
    o.h_max = (box > 0 ? box : MF_MAGNET3_BOX_FACTOR * fmax(a[0], fmax(a[1], a[2]))) / 3 * s;
  }
  o.shape = shape;
  memcpy(o.a, a, sizeof o.a);
  o.box = box;
  o.h = h;
  o.straight = straight;
  double t0 = now();
  mf_mesh3d_info info;
  int rc = mf_mesh3d_build_magnet(&o, mesh, &info);
  *tm = now() - t0;
  last_straightened = rc ? -1 : info.straightened;
  if (rc) printf("mesh: %s\n", mf_error_last()->msg);
  return rc;
}

/* the magnet's elements */
static int *magnet_mask(const mf_mesh3d *mesh) {
  mf_mesh3d_data v;
  mf_mesh3d_view(mesh, &v);
  int rm = mf_mesh3d_find_region(mesh, "magnet");
  int *mask = calloc((size_t)v.n_elements, sizeof *mask);
  for (int e = 0; e < v.n_elements; ++e) mask[e] = v.elem_region[e] == rm;
  return mask;
}

/* m [3 ne nq]: M along unit direction d in the magnet, 0 in the air */
static double *uniform_m(const int *mask, int ne, const double d[3]) {
  int nq = mf_fe3d_mag_n_qp();
  double *m = calloc(3 * (size_t)ne * (size_t)nq, sizeof *m);
  for (int e = 0; e < ne; ++e)
    for (int q = 0; q < nq && mask[e]; ++q)
      for (int i = 0; i < 3; ++i) m[3 * ((size_t)e * nq + q) + i] = M0 * d[i];
  return m;
}

/* N along the three axes (three solves on one factorization pattern) and the spread of H_d in the magnet */
static int measure(const mf_mesh3d *mesh, mf_fe3d_mag_bc bc, mag_row *row) {
  int rc = 0, nq = mf_fe3d_mag_n_qp();
  mf_fe3d_mag *ms = NULL;
  mf_mesh3d_data v;
  mf_mesh3d_view(mesh, &v);
  int *mask = magnet_mask(mesh);
  double *m = NULL, t0 = now(), Ba[3] = {0, 0, 0};
  row->nodes = v.n_nodes;
  row->elems = v.n_elements;
  rc = mf_fe3d_mag_create(mesh, bc, &ms);
  for (int ax = 0; ax < 3 && !rc; ++ax) {
    double d[3] = {0, 0, 0}, H[3];
    d[ax] = 1.0;
    free(m);
    m = uniform_m(mask, v.n_elements, d);
    rc = mf_fe3d_mag_solve(ms, NULL, m, Ba);
    if (!rc) rc = mf_fe3d_mag_average(ms, mask, H, NULL, &row->vol);
    if (rc) break;
    row->N[ax] = -H[ax] / M0;
    if (ax == 2) {
      row->maxdev = 0;
      for (int e = 0; e < v.n_elements; ++e)
        for (int q = 0; q < nq && mask[e]; ++q) {
          double h[3];
          mf_fe3d_mag_field_qp(ms, e, q, h, NULL, NULL);
          double dv = sqrt((h[0] - H[0]) * (h[0] - H[0]) + (h[1] - H[1]) * (h[1] - H[1]) + (h[2] - H[2]) * (h[2] - H[2]));
          row->maxdev = fmax(row->maxdev, dv / M0);
        }
    }
  }
  if (rc) printf("solve: %s\n", mf_error_last()->msg);
  row->t_solve = now() - t0;
  mf_fe3d_mag_destroy(&ms);
  free(mask);
  free(m);
  return rc;
}

/* the demagnetising factor of a prolate spheroid along its long axis (eccentricity e) */
static double n_prolate(double c_over_a) {
  double e = sqrt(1.0 - 1.0 / (c_over_a * c_over_a));
  return (1 - e * e) / (e * e * e) * (atanh(e) - e);
}

/* the demagnetising factor of an oblate spheroid along its short axis c (c/a < 1) */
static double n_oblate(double c_over_a) {
  double q = sqrt(1.0 / (c_over_a * c_over_a) - 1.0);
  return (1 + q * q) / (q * q * q) * (q - atan(q));
}

/* along the symmetry axis of a spheroid of axis ratio c/a (1: the sphere's 1/3) */
static double n_spheroid(double c_over_a) {
  return c_over_a > 1 ? n_prolate(c_over_a) : c_over_a < 1 ? n_oblate(c_over_a) : 1.0 / 3.0;
}

static double envd(const char *k, double d) {
  const char *s = getenv(k);
  return s ? atof(s) : d;
}

/* ---------------------------------------------------------------- explore */

static int run_explore(void) {
  int shape = (int)envd("MAG_SHAPE", 0), bc = (int)envd("MAG_BC", 0), straight = (int)envd("MAG_STRAIGHT", 0);
  double ratio = envd("MAG_RATIO", 2.0), boxf = envd("MAG_BOX", 6.0);
  g_scale = envd("MAG_GSCALE", 0);
  const char *hs = getenv("MAG_H");
  double hlist[8] = {3, 4, 6};
  int nh = 3;
  if (hs) {
    nh = 0;
    char *p = NULL;
    for (const char *s = hs; *s && nh < 8; s = p + 1) {
      hlist[nh++] = strtod(s, &p);
      if (*p != ',') break;
    }
  }
  double a[3] = {A_, A_, A_};
  if (shape == MF_MAGNET3_ELLIPSOID) { a[0] = a[1] = A_ / ratio; }
  double amin = fmin(a[0], a[2]);
  double Nz = shape == MF_MAGNET3_ELLIPSOID ? n_spheroid(ratio) : 1.0 / 3.0, Nx = (1 - Nz) / 2;
  if (shape == MF_MAGNET3_BOX) Nz = Nx = 1.0 / 3.0;
  printf("shape %d bc %d straight %d box %g x a, exact N = %.6f, %.6f\n", shape, bc, straight, boxf, Nx, Nz);
  printf("  amin/h   nodes    elems   Nx          Nz          err_x      err_z      maxdev   vol err   mesh s  solve s  straight\n");
  for (int k = 0; k < nh; ++k) {
    mf_mesh3d *mesh = NULL;
    mag_row r;
    memset(&r, 0, sizeof r);
    if (build(shape, a, boxf * A_, amin / hlist[k], straight, &mesh, &r.t_mesh)) return 1;
    if (measure(mesh, (mf_fe3d_mag_bc)bc, &r)) return 1;
    double vex = 4.0 / 3.0 * MF_PI * a[0] * a[1] * a[2];
    if (shape == MF_MAGNET3_BOX) vex = 8 * a[0] * a[1] * a[2];
    printf("  %5.2f  %7d  %7d  %.7f  %.7f  %+.2e  %+.2e  %.2e  %+.1e  %6.2f  %6.2f  %d\n", hlist[k], r.nodes, r.elems, r.N[0],
           r.N[2], r.N[0] / Nx - 1, r.N[2] / Nz - 1, r.maxdev, r.vol / vex - 1, r.t_mesh, r.t_solve, last_straightened);
    mf_mesh3d_destroy(&mesh);
  }
  return 0;
}

/* ---------------------------------------------------------------- the tests */

/* M = 0: phi = 0 exactly, B = B_a at every quadrature point and at located points, both conditions */
static void run_empty(void) {
  double a[3] = {A_, A_, A_}, tm, Ba[3] = {0.011, -0.023, 0.037};
  mf_mesh3d *mesh = NULL;
  if (build(MF_MAGNET3_SPHERE, a, 0, A_ / 2, 0, &mesh, &tm)) { CHECK(0, "mesh"); return; }
  for (int bc = 0; bc < 2; ++bc) {
    mf_fe3d_mag *ms = NULL;
    int rc = mf_fe3d_mag_create(mesh, (mf_fe3d_mag_bc)bc, &ms);
    if (!rc) rc = mf_fe3d_mag_solve(ms, NULL, NULL, Ba);
    CHECK(rc == 0, "solve bc %d: %s", bc, mf_error_last()->msg);
    if (rc) { mf_fe3d_mag_destroy(&ms); continue; }
    mf_fe3d_mag_stats st;
    mf_fe3d_mag_get_stats(ms, &st);
    double pmax = 0, emax = 0, nb = sqrt(Ba[0] * Ba[0] + Ba[1] * Ba[1] + Ba[2] * Ba[2]);
    for (long k = 0; k < st.n_nodes; ++k) pmax = fmax(pmax, fabs(mf_fe3d_mag_potential(ms)[k]));
    for (int e = 0; e < st.n_elem; ++e)
      for (int q = 0; q < mf_fe3d_mag_n_qp(); ++q) {
        double B[3];
        mf_fe3d_mag_field_qp(ms, e, q, NULL, B, NULL);
        for (int i = 0; i < 3; ++i) emax = fmax(emax, fabs(B[i] - Ba[i]) / nb);
      }
    /* located points: the element found holds the point, the field there is B_a */
    double lmax = 0, xmax = 0;
    int found = 0;
    srand(7);
    for (int k = 0; k < 20; ++k) {
      double p[3], xi[3], x[3], B[3];
      for (int i = 0; i < 3; ++i) p[i] = (2.0 * rand() / RAND_MAX - 1.0) * 5.5 * A_;
      int e = mf_fe3d_mag_locate(ms, p, xi);
      if (e < 0) continue;
      found++;
      mf_fe3d_mag_field(ms, e, xi, NULL, B, x);
      for (int i = 0; i < 3; ++i) { lmax = fmax(lmax, fabs(B[i] - Ba[i]) / nb); xmax = fmax(xmax, fabs(x[i] - p[i])); }
    }
    printf("empty box, bc %d: %ld nodes; max |phi| %.1e A, max |B - B_a| / |B_a| %.1e at the quadrature points, %.1e at "
           "%d located points (position error %.1e m)\n", bc, st.n_nodes, pmax, emax, lmax, found, xmax);
    CHECK(pmax == 0.0, "bc %d: phi = 0 exactly (max %.3g)", bc, pmax);
    CHECK(emax < 1e-14 && lmax < 1e-14, "bc %d: B = B_a to round-off (%.3g, %.3g)", bc, emax, lmax);
    CHECK(found == 20 && xmax < 1e-12, "bc %d: every point located (%d of 20), position error %.3g m", bc, found, xmax);
    mf_fe3d_mag_destroy(&ms);
  }
  mf_mesh3d_destroy(&mesh);
}

/* one mesh of a series: h = amin / k with the air's grading and largest size scaled with h (a uniform
 * refinement of the same graded mesh), or the defaults (scaled 0) */
static int series_row(int shape, const double a[3], double box, double k, int scaled, mf_fe3d_mag_bc bc, mag_row *r) {
  mf_mesh3d *mesh = NULL;
  double amin = fmin(a[0], fmin(a[1], a[2]));
  g_scale = scaled ? 3.0 : 0.0;
  memset(r, 0, sizeof *r);
  int rc = build(shape, a, box, amin / k, 0, &mesh, &r->t_mesh);
  if (!rc) rc = measure(mesh, bc, r);
  mf_mesh3d_destroy(&mesh);
  g_scale = 0;
  return rc;
}

static double err_max(const mag_row *r, const double N[3]) {
  double e = 0;
  for (int i = 0; i < 3; ++i) e = fmax(e, fabs(r->N[i] / N[i] - 1));
  return e;
}

/* the sphere: N = 1/3 within 1 % at the default mesh; the rate over three meshes */
static void run_sphere(void) {
  double a[3] = {A_, A_, A_}, N[3] = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  mag_row d, s[3];
  double ks[3] = {2, 3, 4};
  int rc = series_row(MF_MAGNET3_SPHERE, a, 0, 3, 0, MF_FE3D_MAG_BC_DIPOLE, &d);
  CHECK(rc == 0, "default mesh");
  if (rc) return;
  printf("sphere, default mesh (h = a/3, box 6a, dipole condition): %d nodes, N = %.6f %.6f %.6f, max error %.2e, "
         "pointwise spread of H in the magnet %.2e M; mesh %.2f s, 3 solves %.2f s\n",
         d.nodes, d.N[0], d.N[1], d.N[2], err_max(&d, N), d.maxdev, d.t_mesh, d.t_solve);
  CHECK(err_max(&d, N) < 0.01, "sphere: N within 1 %% of 1/3 at the default mesh (%.3g)", err_max(&d, N));
  printf("  a/h  nodes   max |N/N_exact - 1|  rate (h ~ nodes^-1/3)\n");
  for (int k = 0; k < 3; ++k) {
    rc = series_row(MF_MAGNET3_SPHERE, a, 0, ks[k], 1, MF_FE3D_MAG_BC_DIPOLE, &s[k]);
    CHECK(rc == 0, "mesh a/%g", ks[k]);
    if (rc) return;
    double rate = k ? log(err_max(&s[k - 1], N) / err_max(&s[k], N)) / (log((double)s[k].nodes / s[k - 1].nodes) / 3) : NAN;
    printf("  %3g  %6d  %.3e            %.2f\n", ks[k], s[k].nodes, err_max(&s[k], N), rate);
    if (k) CHECK(err_max(&s[k], N) < err_max(&s[k - 1], N), "the error falls at refinement %d", k);
  }
  /* expected 4: the mean interior field is the magnetostatic energy (N M^2 V = int |grad phi_h|^2 for
   * exact boundary data), whose error is |phi - phi_h|^2_H1 = O(h^2p), p = 2 (curved P2 elements) */
  double rate = log(err_max(&s[1], N) / err_max(&s[2], N)) / (log((double)s[2].nodes / s[1].nodes) / 3);
  CHECK(fabs(rate - 4.0) < 0.6, "sphere: convergence rate %.2f of N (expected 4)", rate);
}

/* rms over 40 located points of each radius (1.5 a, 2 a, 3 a) of |B - B_dip| / (mu0 m / (2 pi r^3)) (the
 * dipole's largest |B| at r), B_dip = mu0 (3 (m.n) n - m) / (4 pi r^3), m = M V of the exact sphere */
static int exterior_errors(const mf_mesh3d *mesh, double err[3], int *nodes) {
  double dz[3] = {0, 0, 1}, B0[3] = {0, 0, 0}, radii[3] = {1.5, 2, 3};
  mf_mesh3d_data v;
  mf_mesh3d_view(mesh, &v);
  *nodes = v.n_nodes;
  int *mask = magnet_mask(mesh), found = 0;
  double *m = uniform_m(mask, v.n_elements, dz);
  mf_fe3d_mag *ms = NULL;
  int rc = mf_fe3d_mag_create(mesh, MF_FE3D_MAG_BC_DIPOLE, &ms);
  if (!rc) rc = mf_fe3d_mag_solve(ms, NULL, m, B0);
  double mz = M0 * 4.0 / 3.0 * MF_PI * A_ * A_ * A_;
  for (int k = 0; k < 3 && !rc; ++k) {
    double r = radii[k] * A_, c = MF_MU0 * mz / (4 * MF_PI * r * r * r), sum = 0;
    srand(11 + k);
    for (int p = 0; p < 40; ++p) {
      double n[3], nn = 0, xi[3], B[3], de = 0;
      for (int i = 0; i < 3; ++i) { n[i] = 2.0 * rand() / RAND_MAX - 1.0; nn += n[i] * n[i]; }
      for (int i = 0; i < 3; ++i) n[i] /= sqrt(nn);
      double x[3] = {r * n[0], r * n[1], r * n[2]};
      int e = mf_fe3d_mag_locate(ms, x, xi);
      if (e < 0 || mf_fe3d_mag_field(ms, e, xi, NULL, B, NULL)) continue;
      found++;
      for (int i = 0; i < 3; ++i) de += pow(B[i] - c * (3 * n[2] * n[i] - dz[i]), 2);
      sum += de / (4 * c * c);
    }
    err[k] = sqrt(sum / 40);
  }
  if (rc) printf("solve: %s\n", mf_error_last()->msg);
  mf_fe3d_mag_destroy(&ms);
  free(mask); free(m);
  return rc ? rc : found == 120 ? 0 : -1;
}

/* outside the sphere: the field is the dipole's; its error over a uniform refinement */
static void run_exterior(void) {
  double a[3] = {A_, A_, A_}, ks[3] = {3, 4.5, 6}, err[3][3], tm;
  int nodes[3];
  printf("sphere, outside: rms |B - B_dipole| / max |B_dipole| at r = 1.5, 2, 3 a (uniform refinement)\n");
  for (int k = 0; k < 3; ++k) {
    mf_mesh3d *mesh = NULL;
    g_scale = 3.0;
    int rc = build(MF_MAGNET3_SPHERE, a, 0, A_ / ks[k], 0, &mesh, &tm);
    g_scale = 0;
    if (!rc) rc = exterior_errors(mesh, err[k], &nodes[k]);
    mf_mesh3d_destroy(&mesh);
    CHECK(rc == 0, "a/%g: every point located and solved", ks[k]);
    if (rc) return;
    printf("  a/%-3g %6d nodes: %.2e %.2e %.2e\n", ks[k], nodes[k], err[k][0], err[k][1], err[k][2]);
  }
  for (int r = 0; r < 3; ++r) {
    double rate = log(err[0][r] / err[2][r]) / log(ks[2] / ks[0]);
    printf("  rate at r = %g a: %.2f (expected 2: the P1 gradient of P2)\n", r == 0 ? 1.5 : r == 1 ? 2.0 : 3.0, rate);
    CHECK(fabs(rate - 2.0) < 0.6, "exterior field rate %.2f (expected 2)", rate);
  }
}

/* the box: the truncation error of phi = 0 on the walls, isolated on each mesh against the dipole
 * condition (exact for a sphere); its decay with the box and the rule */
static void run_box(void) {
  double a[3] = {A_, A_, A_}, L[4] = {3, 4.5, 6, 9}, dN[4];
  printf("sphere, h = a/3: truncation of phi = 0 on the walls, dN = N(phi = 0) - N(dipole) on one mesh\n");
  printf("  L/a   N(phi = 0)   N(dipole)    dN/N        dN/N (L/a)^3\n");
  for (int k = 0; k < 4; ++k) {
    mag_row z, p;
    mf_mesh3d *mesh = NULL;
    double tm;
    int rc = build(MF_MAGNET3_SPHERE, a, L[k] * A_, A_ / 3, 0, &mesh, &tm);
    if (!rc) rc = measure(mesh, MF_FE3D_MAG_BC_ZERO, &z);
    if (!rc) rc = measure(mesh, MF_FE3D_MAG_BC_DIPOLE, &p);
    mf_mesh3d_destroy(&mesh);
    CHECK(rc == 0, "box %g", L[k]);
    if (rc) return;
    dN[k] = (z.N[2] - p.N[2]) / p.N[2];
    printf("  %4.1f  %.7f    %.7f    %+.3e   %+.3f\n", L[k], z.N[2], p.N[2], dN[k], dN[k] * pow(L[k], 3));
  }
  /* expected: the walls act on the dipole field like images, dN ~ (a/L)^3 */
  double slope = -log(dN[3] / dN[0]) / log(L[3] / L[0]);
  printf("  decay exponent %.2f (expected 3); rule for phi = 0: L >= a (|c| / tol)^(1/3), c = dN/N (L/a)^3 at 9 a\n", slope);
  CHECK(fabs(slope - 3.0) < 0.3, "truncation of phi = 0 decays as (a/L)^%.2f (expected 3)", slope);
  double c0 = dN[0] * pow(L[0], 3), c3 = dN[3] * pow(L[3], 3);
  CHECK(c0 < 0 && fabs(c3 / c0 - 1) < 0.05, "the law dN/N = c (a/L)^3 holds from 3 a to 9 a (c = %.3f, %.3f)", c0, c3);
}

/* a prolate spheroid c/a = 2: N along and across the axis against the closed form */
static void run_ellipsoid(void) {
  double ratio = 2.0, a[3] = {A_ / ratio, A_ / ratio, A_};
  double Nz = n_prolate(ratio), Nx = 0.5 * (1 - Nz), N[3] = {Nx, Nx, Nz};
  mag_row d, b;
  int rc = series_row(MF_MAGNET3_ELLIPSOID, a, 0, 3, 0, MF_FE3D_MAG_BC_DIPOLE, &d);
  if (!rc) rc = series_row(MF_MAGNET3_ELLIPSOID, a, 9 * A_, 3, 0, MF_FE3D_MAG_BC_DIPOLE, &b);
  CHECK(rc == 0, "ellipsoid meshes");
  if (rc) return;
  printf("prolate spheroid c/a = %g (Osborn 1945: N_c = %.6f, N_a = %.6f), default mesh (h = a/3, box 6c, dipole): "
         "%d nodes, N = %.6f %.6f %.6f, errors %+.2e %+.2e %+.2e; mesh %.2f s, 3 solves %.2f s\n", ratio, Nz, Nx,
         d.nodes, d.N[0], d.N[1], d.N[2], d.N[0] / Nx - 1, d.N[1] / Nx - 1, d.N[2] / Nz - 1, d.t_mesh, d.t_solve);
  printf("  box 9c: N = %.6f %.6f %.6f (change from 6c %.2e)\n", b.N[0], b.N[1], b.N[2], fabs(b.N[2] / d.N[2] - 1));
  CHECK(err_max(&d, N) < 0.01, "spheroid: N within 1 %% of the closed form at the default mesh (%.3g)", err_max(&d, N));
  CHECK(fabs(b.N[2] / d.N[2] - 1) < 3e-3, "spheroid: box 6c to 9c changes N_c by %.2e (< 0.3 %%)", fabs(b.N[2] / d.N[2] - 1));
  /* a longer prolate one (c/a = 4) and an oblate one (c/a = 1/2: a = 2 mm, c = 1 mm), default meshes */
  double ratios[2] = {4.0, 0.5};
  for (int k = 0; k < 2; ++k) {
    double r = ratios[k], ak[3] = {A_ / r, A_ / r, A_}, nz = n_spheroid(r), Nk[3] = {0.5 * (1 - nz), 0.5 * (1 - nz), nz};
    mag_row e;
    rc = series_row(MF_MAGNET3_ELLIPSOID, ak, 0, 3, 0, MF_FE3D_MAG_BC_DIPOLE, &e);
    CHECK(rc == 0, "spheroid c/a = %g", r);
    if (rc) return;
    printf("%s spheroid c/a = %g (N_c = %.6f, N_a = %.6f), default mesh: %d nodes, N = %.6f %.6f %.6f, errors %+.2e "
           "%+.2e %+.2e\n", r > 1 ? "prolate" : "oblate", r, nz, Nk[0], e.nodes, e.N[0], e.N[1], e.N[2], e.N[0] / Nk[0] - 1,
           e.N[1] / Nk[1] - 1, e.N[2] / nz - 1);
    CHECK(err_max(&e, Nk) < 0.01, "spheroid c/a = %g: N within 1 %% at the default mesh (%.3g)", r, err_max(&e, Nk));
  }
}

/* a rigid spheroid (c/a = 2), M at 30 deg to its axis, in B_a = 50 mT across it: the Maxwell-stress force
 * and torque summed over the magnet's nodes (full stress, self = 1; and the applied part, self = 0) against
 * F = 0 and T = m x B_a, m = M V (V the discrete volume) */
static void run_torque(void) {
  double ratio = 2.0, a[3] = {A_ / ratio, A_ / ratio, A_}, tm, Ba[3] = {0.05, 0.02, 0.0};
  double d[3] = {sin(MF_PI / 6), 0, cos(MF_PI / 6)};
  mf_mesh3d *mesh = NULL;
  mf_fe3d_mag *ms = NULL;
  double *m = NULL, *f = NULL;
  int *mask = NULL;
  if (build(MF_MAGNET3_ELLIPSOID, a, 0, a[0] / envd("MAG_K", 3), 0, &mesh, &tm)) { CHECK(0, "mesh"); return; }
  mf_mesh3d_data v;
  mf_mesh3d_view(mesh, &v);
  mask = magnet_mask(mesh);
  m = uniform_m(mask, v.n_elements, d);
  f = calloc(3 * (size_t)v.n_nodes, sizeof *f);
  char *mnode = calloc((size_t)v.n_nodes, 1);
  for (int e = 0; e < v.n_elements; ++e)
    for (int k = 0; k < 10 && mask[e]; ++k) mnode[v.elem_node[10 * e + k]] = 1;
  int rc = mf_fe3d_mag_create(mesh, MF_FE3D_MAG_BC_DIPOLE, &ms);
  if (!rc) rc = mf_fe3d_mag_solve(ms, NULL, m, Ba);
  CHECK(rc == 0, "solve: %s", mf_error_last()->msg);
  double vol = 0;
  if (!rc) mf_fe3d_mag_average(ms, mask, NULL, NULL, &vol);
  double mom[3] = {M0 * d[0] * vol, M0 * d[1] * vol, M0 * d[2] * vol};
  double T0[3] = {mom[1] * Ba[2] - mom[2] * Ba[1], mom[2] * Ba[0] - mom[0] * Ba[2], mom[0] * Ba[1] - mom[1] * Ba[0]};
  double nT = sqrt(T0[0] * T0[0] + T0[1] * T0[1] + T0[2] * T0[2]), Fs = nT / A_;   /* force scale: T / a */
  for (int self = 1; self >= 0 && !rc; --self) {
    memset(f, 0, 3 * (size_t)v.n_nodes * sizeof *f);
    rc = mf_fe3d_mag_maxwell_forces(ms, NULL, self, f);
    double F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
    for (int k = 0; k < v.n_nodes; ++k) {
      if (!mnode[k]) continue;
      const double *x = v.xyz + 3 * k, *fk = f + 3 * k;
      for (int i = 0; i < 3; ++i) F[i] += fk[i];
      T[0] += x[1] * fk[2] - x[2] * fk[1];
      T[1] += x[2] * fk[0] - x[0] * fk[2];
      T[2] += x[0] * fk[1] - x[1] * fk[0];
    }
    double eT = sqrt((T[0] - T0[0]) * (T[0] - T0[0]) + (T[1] - T0[1]) * (T[1] - T0[1]) + (T[2] - T0[2]) * (T[2] - T0[2])) / nT;
    double eF = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]) / Fs;
    printf("rigid spheroid, self = %d: T = (%.4e, %.4e, %.4e) N m against m x B_a = (%.4e, %.4e, %.4e): error %.2e; "
           "|F| / (|T| / a) = %.2e\n", self, T[0], T[1], T[2], T0[0], T0[1], T0[2], eT, eF);
    CHECK(eT < 0.01, "self %d: torque within 1 %% of m x B_a (%.3g)", self, eT);
    CHECK(eF < 0.01, "self %d: net force below 1 %% of |T| / a (%.3g)", self, eF);
  }
  mf_fe3d_mag_destroy(&ms);
  mf_mesh3d_destroy(&mesh);
  free(mask); free(m); free(f); free(mnode);
}

/* the mesh motion (mf_fe3d_mag_extend) with the rigid spheroid of `torque` as the structure:
 *  - the adjoint: for any structure displacement u_s and forces f, f . E u_s (every node) equals
 *    (E^T f)_s . u_s (mf_fe3d_mag_extend_adjoint), to rounding;
 *  - the volume form of the force: the Maxwell forces of every element, the air nodes' share carried
 *    to the magnet by the adjoint, summed over the magnet: force ~ 0 and torque m x B_a within 1 %
 *    (the same bound as the layer sum of `torque`), for the full stress and the applied part;
 *  - a rigid rotation of the magnet by 10 deg, extended and solved on the moved mesh: every element
 *    stays valid, and the rebase takes it as the base of the next extension (an extension of the
 *    same displacement from there moves no air node) */
static void run_extend(void) {
  double ratio = 2.0, a[3] = {A_ / ratio, A_ / ratio, A_}, tm, Ba[3] = {0.05, 0.02, 0.0};
  double d[3] = {sin(MF_PI / 6), 0, cos(MF_PI / 6)};
  mf_mesh3d *mesh = NULL;
  mf_fe3d_mag *ms = NULL;
  if (build(MF_MAGNET3_ELLIPSOID, a, 0, a[0] / 3, 0, &mesh, &tm)) { CHECK(0, "mesh"); return; }
  mf_mesh3d_data v;
  mf_mesh3d_view(mesh, &v);
  int n = v.n_nodes, *mask = magnet_mask(mesh);
  double *m = uniform_m(mask, v.n_elements, d), *u = calloc(3 * (size_t)n, sizeof *u), *f = calloc(3 * (size_t)n, sizeof *f);
  double *f0 = calloc(3 * (size_t)n, sizeof *f0), *x = calloc(3 * (size_t)n, sizeof *x);
  char *fixed = calloc((size_t)n, 1);
  for (int e = 0; e < v.n_elements; ++e)
    for (int k = 0; k < 10 && mask[e]; ++k) fixed[v.elem_node[10 * e + k]] = 1;
  int rc = mf_fe3d_mag_create(mesh, MF_FE3D_MAG_BC_DIPOLE, &ms);
  /* the adjoint identity on pseudo-random data */
  unsigned seed = 12345u;
  for (int i = 0; i < 3 * n; ++i) {
    seed = seed * 1103515245u + 12345u;
    double r = (double)(seed >> 8 & 0xffff) / 65535.0 - 0.5;
    u[i] = fixed[i / 3] ? 1e-6 * r : 0.0;
    f[i] = r;
  }
  memcpy(f0, f, 3 * (size_t)n * sizeof *f);
  if (!rc) rc = mf_fe3d_mag_extend(ms, fixed, u);
  if (!rc) rc = mf_fe3d_mag_extend_adjoint(ms, f);
  CHECK(rc == 0, "extend: %s", mf_error_last()->msg);
  double lhs = 0, rhs = 0, scale = 0, um = 0, us = 0, fa = 0;
  for (int i = 0; i < 3 * n; ++i) {
    if (fixed[i / 3]) { us = fmax(us, fabs(u[i])); fa = fmax(fa, fabs(f[i] - f0[i])); }
    else um = fmax(um, fabs(u[i]));
  }
  printf("extension: the magnet's nodes moved up to %.3g um, the air's up to %.3g um; the adjoint added up to %.3g to a magnet node's force\n",
         1e6 * us, 1e6 * um, fa);
  CHECK(um > 0.05 * us && fa > 0, "the extension moves the air (%.3g of the magnet's motion) and the adjoint carries forces", um / us);
  for (int i = 0; i < 3 * n; ++i) {
    int on_box = 0;
    for (int k = 0; k < 3; ++k) on_box |= fabs(fabs(v.xyz[3 * (i / 3) + k]) - MF_MAGNET3_BOX_FACTOR * A_) < 1e-12;
    if (on_box) continue;
    lhs += f0[i] * u[i];
    scale += fabs(f0[i] * u[i]);
    if (fixed[i / 3]) rhs += f[i] * u[i];
  }
  printf("extension adjoint: f . E u = %.12e, (E^T f) . u = %.12e, difference %.1e of sum |f u|\n", lhs, rhs, fabs(lhs - rhs) / scale);
  CHECK(!rc && fabs(lhs - rhs) < 1e-10 * scale, "the adjoint of the extension (%.3g)", fabs(lhs - rhs) / scale);
  /* the volume form of the force and torque on the rigid magnet */
  double vol = 0;
  memset(u, 0, 3 * (size_t)n * sizeof *u);
  if (!rc) rc = mf_fe3d_mag_solve(ms, NULL, m, Ba);
  if (!rc) mf_fe3d_mag_average(ms, mask, NULL, NULL, &vol);
  double mom[3] = {M0 * d[0] * vol, M0 * d[1] * vol, M0 * d[2] * vol};
  double T0[3] = {mom[1] * Ba[2] - mom[2] * Ba[1], mom[2] * Ba[0] - mom[0] * Ba[2], mom[0] * Ba[1] - mom[1] * Ba[0]};
  double nT = sqrt(T0[0] * T0[0] + T0[1] * T0[1] + T0[2] * T0[2]);
  for (int self = 1; self >= 0 && !rc; --self) {
    double F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
    memset(f, 0, 3 * (size_t)n * sizeof *f);
    rc = mf_fe3d_mag_maxwell_forces(ms, NULL, self, f);
    if (!rc) rc = mf_fe3d_mag_extend_adjoint(ms, f);
    for (int k = 0; k < n && !rc; ++k) {
      if (!fixed[k]) continue;
      const double *p = v.xyz + 3 * k, *fk = f + 3 * k;
      for (int i = 0; i < 3; ++i) F[i] += fk[i];
      T[0] += p[1] * fk[2] - p[2] * fk[1];
      T[1] += p[2] * fk[0] - p[0] * fk[2];
      T[2] += p[0] * fk[1] - p[1] * fk[0];
    }
    double eT = sqrt((T[0] - T0[0]) * (T[0] - T0[0]) + (T[1] - T0[1]) * (T[1] - T0[1]) + (T[2] - T0[2]) * (T[2] - T0[2])) / nT;
    double eF = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]) / (nT / A_);
    printf("volume form, self = %d: T = (%.4e, %.4e, %.4e) N m against m x B_a (%.4e, %.4e, %.4e): error %.2e; |F| / (|T| / a) = %.2e\n",
           self, T[0], T[1], T[2], T0[0], T0[1], T0[2], eT, eF);
    CHECK(eT < 0.01 && eF < 0.01, "self %d: volume-form torque within 1 %% (%.3g), force below 1 %% (%.3g)", self, eT, eF);
  }
  /* a rigid rotation by 10 deg about y, extended, solved, rebased */
  double c = cos(MF_PI / 18), sn = sin(MF_PI / 18);
  for (int k = 0; k < n; ++k) {
    const double *p = v.xyz + 3 * k;
    u[3 * k] = fixed[k] ? c * p[0] + sn * p[2] - p[0] : 0.0;
    u[3 * k + 1] = 0.0;
    u[3 * k + 2] = fixed[k] ? -sn * p[0] + c * p[2] - p[2] : 0.0;
  }
  if (!rc) rc = mf_fe3d_mag_extend(ms, fixed, u);
  for (int i = 0; i < 3 * n; ++i) x[i] = v.xyz[i] + u[i];
  if (!rc) rc = mf_fe3d_mag_solve(ms, x, m, Ba);
  CHECK(rc == 0, "the magnet turned by 10 deg, the air extended: the moved mesh solves (%s)", rc ? mf_error_last()->msg : "ok");
  if (!rc) rc = mf_fe3d_mag_motion_rebase(ms, u);
  memcpy(f, u, 3 * (size_t)n * sizeof *f);
  if (!rc) rc = mf_fe3d_mag_extend(ms, fixed, f);
  double dmax = 0, umax = 0;
  for (int i = 0; i < 3 * n; ++i) { dmax = fmax(dmax, fabs(f[i] - u[i])); umax = fmax(umax, fabs(u[i])); }
  printf("rebased: the same displacement extended again moves the air by %.1e of the largest %.3g mm\n", dmax / umax, 1e3 * umax);
  CHECK(!rc && dmax < 1e-9 * umax, "after the rebase the same displacement is a zero increment (%.3g)", dmax / umax);
  mf_fe3d_mag_destroy(&ms);
  mf_mesh3d_destroy(&mesh);
  free(mask); free(m); free(u); free(f); free(f0); free(x); free(fixed);
}

/* the cube: N = 1/3 by symmetry (N_x + N_y + N_z = 1 for any body, the three equal); its field is
 * singular at the edges, so the rate is bounded below by the edges' (below) rather than 4 */
static void run_cube(void) {
  double a[3] = {A_, A_, A_}, N[3] = {1.0 / 3, 1.0 / 3, 1.0 / 3}, ks[3] = {2, 3, 4};
  mag_row s[3];
  printf("cube, dipole condition, uniform refinement\n  a/h  nodes   N_x       N_y       N_z       max error  rate\n");
  for (int k = 0; k < 3; ++k) {
    int rc = series_row(MF_MAGNET3_BOX, a, 0, ks[k], 1, MF_FE3D_MAG_BC_DIPOLE, &s[k]);
    CHECK(rc == 0, "mesh a/%g", ks[k]);
    if (rc) return;
    double rate = k ? log(err_max(&s[k - 1], N) / err_max(&s[k], N)) / (log((double)s[k].nodes / s[k - 1].nodes) / 3) : NAN;
    printf("  %3g  %6d  %.6f  %.6f  %.6f  %.3e  %.2f\n", ks[k], s[k].nodes, s[k].N[0], s[k].N[1], s[k].N[2],
           err_max(&s[k], N), rate);
    if (k) CHECK(err_max(&s[k], N) < err_max(&s[k - 1], N), "the error falls at refinement %d", k);
  }
  /* at least the edges' rate: phi ~ r^(2/3) at an edge of exterior angle 3 pi / 2, so the energy error
   * (N's) is O(h^(4/3)) asymptotically */
  double rate = log(err_max(&s[1], N) / err_max(&s[2], N)) / (log((double)s[2].nodes / s[1].nodes) / 3);
  CHECK(rate > 4.0 / 3.0 - 0.2, "cube: rate %.2f at least the edge singularity's 4/3", rate);
  CHECK(err_max(&s[2], N) < 0.01, "cube: N within 1 %% at h = a/4 (%.3g)", err_max(&s[2], N));
}

/* the mesher: regions, groups, the surface's nodes on the exact sphere, the volume, refusals */
static void run_mesh(void) {
  double a[3] = {A_, A_, A_}, tm, L = 6 * A_;
  for (int straight = 0; straight < 2; ++straight) {
    mf_mesh3d *mesh = NULL;
    if (build(MF_MAGNET3_SPHERE, a, 0, A_ / 3, straight, &mesh, &tm)) { CHECK(0, "mesh"); return; }
    mf_mesh3d_data v;
    mf_mesh3d_view(mesh, &v);
    int gi = mf_mesh3d_find_group(mesh, "interface"), gb = mf_mesh3d_find_group(mesh, "box");
    CHECK(mf_mesh3d_find_region(mesh, "magnet") >= 0 && mf_mesh3d_find_region(mesh, "air") >= 0, "regions magnet, air");
    CHECK(gi >= 0 && gb >= 0 && v.type == MF_ELEM3_TET10, "groups interface, box; TET10");
    double rdev[2] = {0, 0}, bdev = 0;                                        /* corners, mid-edge nodes */
    for (int f = 0; f < v.n_faces; ++f)
      for (int k = 0; k < 6; ++k) {
        const double *x = v.xyz + 3 * v.face_node[6 * f + k];
        if (v.face_group[f] == gi) rdev[k >= 3] = fmax(rdev[k >= 3], fabs(sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) / A_ - 1));
        if (v.face_group[f] == gb) bdev = fmax(bdev, fabs(fmax(fabs(x[0]), fmax(fabs(x[1]), fabs(x[2]))) / L - 1));
      }
    mf_fe3d_mag *ms = NULL;
    int *mask = magnet_mask(mesh);
    double vol = 0, B0[3] = {0, 0, 0};
    int rc = mf_fe3d_mag_create(mesh, MF_FE3D_MAG_BC_ZERO, &ms);
    if (!rc) rc = mf_fe3d_mag_solve(ms, NULL, NULL, B0);
    if (!rc) rc = mf_fe3d_mag_average(ms, mask, NULL, NULL, &vol);
    double verr = vol / (4.0 / 3.0 * MF_PI * A_ * A_ * A_) - 1;
    printf("mesh (%s): %d nodes, %d elements, %d faces; interface corners off the sphere by %.1e, mid-edge nodes by "
           "%.1e (relative); box faces off the box by %.1e; magnet volume error %+.2e\n",
           straight ? "straight" : "curved", v.n_nodes, v.n_elements, v.n_faces, rdev[0], rdev[1], bdev, verr);
    CHECK(rc == 0 && rdev[0] < 1e-9 && bdev < 1e-12, "corners on the sphere and on the box");
    if (!straight) CHECK(rdev[1] < 1e-9 && fabs(verr) < 1e-3, "curved: mid-edge nodes on the sphere, volume %.2e", verr);
    else CHECK(rdev[1] > 1e-3 && verr < -1e-2, "straight: mid-edge nodes inside, volume short by %.2e", verr);
    mf_fe3d_mag_destroy(&ms);
    free(mask);
    mf_mesh3d_destroy(&mesh);
  }
  mf_mesh3d_magnet_options o;
  mf_mesh3d *mesh = NULL;
  memset(&o, 0, sizeof o);
  o.shape = MF_MAGNET3_ELLIPSOID;
  o.a[0] = A_; o.a[1] = -A_; o.a[2] = A_;
  CHECK(mf_mesh3d_build_magnet(&o, &mesh, NULL) == MF_ERR_INPUT &&
            strstr(mf_error_last()->msg, "semi-axes 1, -1, 1 mm must be positive"), "refused: %s", mf_error_last()->msg);
  o.a[1] = A_;
  o.box = 1.05 * A_;
  o.h = 0.2 * A_;
  CHECK(mf_mesh3d_build_magnet(&o, &mesh, NULL) == MF_ERR_INPUT && strstr(mf_error_last()->msg, "must hold the magnet"),
        "refused: %s", mf_error_last()->msg);
  CHECK(mesh == NULL, "nothing made");
}

/* every allocation of mf_fe3d_mag_create and of a solve made to fail in turn: MF_ERR_MEMORY (or, where
 * CHOLMOD recovers on its own, the same potential), nothing leaks */
static void run_alloc(void) {
  double a[3] = {A_, A_, A_}, tm, Ba[3] = {0, 0, 0.01}, dz[3] = {0, 0, 1};
  mf_mesh3d *mesh = NULL;
  if (build(MF_MAGNET3_SPHERE, a, 4 * A_, A_ / 1.5, 0, &mesh, &tm)) { CHECK(0, "mesh"); return; }
  mf_mesh3d_data v;
  mf_mesh3d_view(mesh, &v);
  int *mask = magnet_mask(mesh);
  double *m = uniform_m(mask, v.n_elements, dz), *phi0 = malloc((size_t)v.n_nodes * sizeof *phi0);
  mf_fe3d_mag *ms = NULL;
  int failures = 0, same = 0, bad = 0;
  CHECK(mf_fe3d_mag_create(mesh, MF_FE3D_MAG_BC_DIPOLE, &ms) == 0 && mf_fe3d_mag_solve(ms, NULL, m, Ba) == 0, "reference");
  memcpy(phi0, mf_fe3d_mag_potential(ms), (size_t)v.n_nodes * sizeof *phi0);
  mf_fe3d_mag_destroy(&ms);
  for (int phase = 0; phase < 2 && !bad; ++phase) {
    long c0 = mf_alloc_count();
    if (mf_fe3d_mag_create(mesh, MF_FE3D_MAG_BC_DIPOLE, &ms)) { bad++; break; }
    if (phase == 1) { c0 = mf_alloc_count(); mf_fe3d_mag_solve(ms, NULL, m, Ba); }
    long calls = mf_alloc_count() - c0;
    mf_fe3d_mag_destroy(&ms);
    for (long k = 1; k <= calls; ++k) {
      long live0 = mf_alloc_live();
      int err = phase == 1 ? mf_fe3d_mag_create(mesh, MF_FE3D_MAG_BC_DIPOLE, &ms) : 0;
      mf_alloc_fail_after(k);
      if (phase == 0) err = mf_fe3d_mag_create(mesh, MF_FE3D_MAG_BC_DIPOLE, &ms);
      else if (!err) err = mf_fe3d_mag_solve(ms, NULL, m, Ba);
      mf_alloc_fail_after(0);
      int equal = !err && ms && (phase == 0 || memcmp(phi0, mf_fe3d_mag_potential(ms), (size_t)v.n_nodes * sizeof *phi0) == 0);
      if (err == MF_ERR_MEMORY && (phase == 1 || !ms)) failures++;
      else if (equal) same++;
      else if (bad++ < 3) printf("phase %d allocation %ld of %ld: error %d (%s)\n", phase, k, calls, err, mf_error_last()->msg);
      mf_fe3d_mag_destroy(&ms);
      if (mf_alloc_live() != live0) { bad++; printf("allocation %ld: %ld blocks leak\n", k, mf_alloc_live() - live0); break; }
    }
    printf("%s: each of %ld allocations made to fail\n", phase ? "a solve" : "mf_fe3d_mag_create", calls);
  }
  printf("allocation failures: %d MF_ERR_MEMORY, %d the same result, %d other\n", failures, same, bad);
  CHECK(bad == 0 && failures > 0, "allocation failures: %d MF_ERR_MEMORY, %d the same, %d bad", failures, same, bad);
  free(mask); free(m); free(phi0);
  mf_mesh3d_destroy(&mesh);
}

/* the configuration path (mf_fe3d_mag_solve with xyz): a rigid motion x -> R x + t of the mesh, with M
 * and B_a rotated, rotates H at every quadrature point (the discrete problem is equivariant: to
 * round-off), and an inverted element of a configuration is refused with its number */
static void run_motion(void) {
  double a[3] = {A_ / 2, A_ / 2, A_}, tm, Ba[3] = {0.02, -0.01, 0.03}, d[3] = {0.6, 0.0, 0.8};
  mf_mesh3d *mesh = NULL;
  if (build(MF_MAGNET3_ELLIPSOID, a, 0, A_ / 4, 0, &mesh, &tm)) { CHECK(0, "mesh"); return; }
  mf_mesh3d_data v;
  mf_mesh3d_view(mesh, &v);
  int nq = mf_fe3d_mag_n_qp(), *mask = magnet_mask(mesh);
  double c1 = cos(0.7), s1 = sin(0.7), c2 = cos(-1.1), s2 = sin(-1.1);
  double Rz[9] = {c1, -s1, 0, s1, c1, 0, 0, 0, 1}, Rx[9] = {1, 0, 0, 0, c2, -s2, 0, s2, c2}, R[9] = {0};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) R[3 * i + j] += Rz[3 * i + k] * Rx[3 * k + j];
  double t[3] = {3e-3, -1e-3, 2e-3}, dr[3] = {0, 0, 0}, Bar[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) { dr[i] += R[3 * i + k] * d[k]; Bar[i] += R[3 * i + k] * Ba[k]; }
  double *x = malloc(3 * (size_t)v.n_nodes * sizeof *x), *m0 = uniform_m(mask, v.n_elements, d);
  double *mr = uniform_m(mask, v.n_elements, dr), *H0 = malloc(3 * (size_t)v.n_elements * nq * sizeof *H0);
  for (int bc = 0; bc < 2; ++bc) {
    for (int k = 0; k < v.n_nodes; ++k)
      for (int i = 0; i < 3; ++i) {
        x[3 * k + i] = t[i];
        for (int j = 0; j < 3; ++j) x[3 * k + i] += R[3 * i + j] * v.xyz[3 * k + j];
      }
    mf_fe3d_mag *ms = NULL;
    int rc = mf_fe3d_mag_create(mesh, (mf_fe3d_mag_bc)bc, &ms);
    if (!rc) rc = mf_fe3d_mag_solve(ms, NULL, m0, Ba);
    for (int e = 0; e < v.n_elements && !rc; ++e)
      for (int q = 0; q < nq; ++q) mf_fe3d_mag_field_qp(ms, e, q, H0 + 3 * ((size_t)e * nq + q), NULL, NULL);
    if (!rc) rc = mf_fe3d_mag_solve(ms, x, mr, Bar);
    CHECK(rc == 0, "solves: %s", mf_error_last()->msg);
    double dev = 0, hmax = 0;
    for (int e = 0; e < v.n_elements && !rc; ++e)
      for (int q = 0; q < nq; ++q) {
        double H[3], RH[3] = {0, 0, 0};
        const double *h0 = H0 + 3 * ((size_t)e * nq + q);
        mf_fe3d_mag_field_qp(ms, e, q, H, NULL, NULL);
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 3; ++k) RH[i] += R[3 * i + k] * h0[k];
        for (int i = 0; i < 3; ++i) { dev = fmax(dev, fabs(H[i] - RH[i])); hmax = fmax(hmax, fabs(RH[i])); }
      }
    printf("rigid motion, bc %d: max |H(R x + t) - R H(x)| / max |H| = %.1e\n", bc, dev / hmax);
    CHECK(!rc && dev < 1e-9 * hmax, "bc %d: the field rotates with the configuration (%.3g)", bc, dev / hmax);
    /* an element turned inside out: its fourth corner moved through the opposite face */
    if (!rc) {
      const int *en = v.elem_node + 10 * 0;
      memcpy(x, v.xyz, 3 * (size_t)v.n_nodes * sizeof *x);
      for (int i = 0; i < 3; ++i) {
        double c = (v.xyz[3 * en[0] + i] + v.xyz[3 * en[1] + i] + v.xyz[3 * en[2] + i]) / 3;
        x[3 * en[3] + i] = 2 * c - v.xyz[3 * en[3] + i];
      }
      rc = mf_fe3d_mag_solve(ms, x, m0, Ba);
      CHECK(rc == MF_ERR_SOLVER && strstr(mf_error_last()->msg, "element 1 is inverted in the configuration"),
            "inverted element refused: %s", mf_error_last()->msg);
      CHECK(mf_fe3d_mag_average(ms, NULL, NULL, NULL, NULL) == MF_ERR_USAGE, "no field after a failed solve");
    }
    mf_fe3d_mag_destroy(&ms);
  }
  free(x); free(m0); free(mr); free(H0); free(mask);
  mf_mesh3d_destroy(&mesh);
}

int main(int argc, char **argv) {
  const char *what = argc > 1 ? argv[1] : "explore";
  if (strcmp(what, "explore") == 0) return run_explore();
  else if (strcmp(what, "empty") == 0) run_empty();
  else if (strcmp(what, "sphere") == 0) run_sphere();
  else if (strcmp(what, "box") == 0) run_box();
  else if (strcmp(what, "exterior") == 0) run_exterior();
  else if (strcmp(what, "ellipsoid") == 0) run_ellipsoid();
  else if (strcmp(what, "torque") == 0) run_torque();
  else if (strcmp(what, "cube") == 0) run_cube();
  else if (strcmp(what, "mesh") == 0) run_mesh();
  else if (strcmp(what, "alloc") == 0) run_alloc();
  else if (strcmp(what, "motion") == 0) run_motion();
  else if (strcmp(what, "extend") == 0) run_extend();
  else {
    printf("unknown test %s\n", what);
    CHECK(0, "unknown test %s", what);
  }
  return TEST_DONE();
}
