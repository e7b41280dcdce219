/* 3D FE benchmark (engine/fe3d/, docs/fe3d.md "Speed"): the fe3d.rod sweep, the tangent's
 * factorization by simplicial LDL^T vs supernodal LL^T, and one Newton iteration's cost split
 * (assembly / factorization / solve) with memory on refined strip meshes.
 * Usage: bench_fe3d rod                  the rod of fe3d.rod (L/h = 40, w = 2 h, nu = 0.3, element
 *                                        size h, F-based Zeeman energy) at Lambda = 1, 2, 5, 10
 *        bench_fe3d element              CPU time of one neo-Hookean element with its tangent (F- and R-based Zeeman)
 *        bench_fe3d factor [SIZE]        CPU time of one factorization of the rod's tangent, LDL^T vs LL^T
 *                                        (SIZE: element size / h; default the mesher's --layers 1)
 *        bench_fe3d scale [SIZE ...]     one Newton iteration on the rod meshed at SIZE (element size / h;
 *                                        default 0.39 0.245 0.18: about 50k, 200k, 500k DoFs)
 *        bench_fe3d mss [LAYERS] [ROWS]  the Maxwell-stress method in 3D on patterns/zhao2019-rod.xml at the
 *                                        first ROWS fields of docs/data/zhao2019_perpendicular.csv (default
 *                                        10: all 13 fail past 22 mT), LAYERS elements through the
 *                                        thickness (default 1), self-field 1 and 0: tips, rms vs the
 *                                        experiment, DoFs, staggered iterations, field and mechanics times
 *        bench_fe3d export DIR           the rod for bench/fenics/fe3d_problem.py: DIR/rod3d.problem (corner
 *                                        mesh, material, fields, tolerance scale per row) and DIR/rod3d.magfold
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "build_pattern.h"
#include "fe3d/fe3d_internal.h"
#include "mf_engine.h"
#include "mf_io.h"
#include "mf_mesh3d.h"

static double cpu_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static long peak_kb(void) {
  struct rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

/* the rod of fe3d.rod: h = 1 mm, w = 2 h, L = 40 h, G = 0.3 MPa, nu = 0.3, M = 100 kA/m axial */
#define ROD_H 1e-3
#define ROD_LH 40.0
#define ROD_G 3e5
#define ROD_NU 0.3
#define ROD_M 1e5
static const double rod_lambda[4] = {1, 2, 5, 10};

static double rod_E(void) { return 2 * ROD_G * (1 + ROD_NU); }

static mf_pattern *rod_pattern(void) {
  double md[2] = {1, 0}, fd[2] = {0, 1}, h = ROD_H;
  return build_bare_strip(MF_MAT_NEO_HOOKEAN, rod_E(), ROD_NU, ROD_M, md, ROD_LH * h, h, 2 * h, fd);
}

static void rod_fields(double B[4]) {
  double h = ROD_H, L = ROD_LH * h;
  for (int k = 0; k < 4; ++k) B[k] = rod_lambda[k] * rod_E() * h * h / (12.0 * ROD_M * L * L);
}

/* the rod's mesh at element size size_h * h (0: the mesher's --layers 1, fe3d.rod's) */
static int rod_mesh(const mf_pattern *p, double size_h, mf_mesh3d **mesh, double *t) {
  mf_mesh3d_options mo;
  mf_mesh3d_options_default(&mo);
  mo.layers = 1;
  if (size_h > 0) mo.h = size_h * ROD_H;
  double t0 = mf_clock_seconds();
  int rc = mf_mesh3d_build(p, &mo, mesh, NULL);
  *t = mf_clock_seconds() - t0;
  if (rc) fprintf(stderr, "bench_fe3d: mesh: %s\n", mf_error_last()->msg);
  return rc;
}

static const char *ordering_name(int o) {
  return o == 2 ? "AMD" : o == 3 ? "METIS" : o == 4 ? "NESDIS" : o == 1 ? "given" : "other";
}

static void print_factor_stats(const mf_fe3d_stats *s) {
  printf("  CHOLMOD: %s, ordering %s, nnz L %.4g (nnz K %ld, fill %.2f), %.4g flops per LL^T, peak %.1f MB; "
         "%ld LL^T complete, %ld stopped at a pivot <= 0, %ld LDL^T; analysis %.2f s; %.0f flops / nnz L\n",
         s->n_llt + s->n_llt_failed > 0 ? "supernodal LL^T first" : "simplicial LDL^T (below the supernodal switch)",
         ordering_name(s->ordering), s->lnz, s->nnz_K, s->lnz / (double)s->nnz_K, s->flops,
         s->cholmod_peak_bytes / 1048576.0, s->n_llt, s->n_llt_failed, s->n_ldl, s->t_analyze, s->flops / s->lnz);
}

/* ---------------------------------------------------------------- rod */

static int run_rod(void) {
  int rc;
  mf_pattern *p = rod_pattern();
  mf_mesh3d *mesh = NULL;
  mf_fe3d *fe = NULL;
  mf_result *r = NULL;
  double B[4], tm;
  rod_fields(B);
  if ((rc = rod_mesh(p, 0, &mesh, &tm))) goto done;
  double t0 = mf_clock_seconds(), c0 = cpu_now();
  if ((rc = mf_fe3d_create(p, mesh, NULL, &fe))) goto done;
  double t1 = mf_clock_seconds();
  rc = mf_fe3d_solve(fe, B, 4, NULL, NULL, &r);
  double t2 = mf_clock_seconds(), c2 = cpu_now();
  if (rc) { fprintf(stderr, "bench_fe3d: solve: %s\n", mf_error_last()->msg); goto done; }
  mf_fe3d_stats s;
  mf_fe3d_get_stats(fe, &s);
  printf("rod (fe3d.rod, F-based Zeeman): %d TET10, %ld DoFs (%ld free); mesh %.2f s, model %.2f s, sweep %.2f s wall "
         "(%.2f s CPU with the model): assembly %.2f, factorization %.2f, solves %.3f; %ld Newton iterations, "
         "%ld factorizations (%ld shifted steps), %ld line-search cuts\n",
         s.n_elem, s.dofs, s.free_dofs, tm, t1 - t0, t2 - t1, c2 - c0, s.t_assemble, s.t_factor, s.t_solve,
         s.newton_iters, s.factorizations, s.shifted, s.line_cuts);
  print_factor_stats(&s);
  for (int k = 0; k < r->n_rows; ++k)
    printf("  Lambda %4.1f: tip y/L %.5f, x/L %.5f, angle %.3f deg, %d Newton iterations\n", rod_lambda[k],
           r->tip[2 * k + 1] / (ROD_LH * ROD_H), r->tip[2 * k] / (ROD_LH * ROD_H), r->tip_angle[k] * 180 / MF_PI,
           r->iterations[k]);
done:
  mf_result_destroy(&r);
  mf_fe3d_destroy(&fe);
  mf_mesh3d_destroy(&mesh);
  mf_pattern_destroy(&p);
  return rc;
}

/* ---------------------------------------------------------------- element */

static int run_element(void) {
  fe3d_material m;
  memset(&m, 0, sizeof m);
  m.model = FE3D_MAT_NH;
  m.C10 = 1e5;
  m.K = 1e7;
  m.M[0] = 1e5;
  double X[10][3], x[10][3], B[3] = {0, 0.01, 0}, g[3] = {0, 0, 0}, E, R[30], K[900];
  for (int a = 0; a < 10; ++a)                                              /* a skewed, strained element */
    for (int i = 0; i < 3; ++i) {
      X[a][i] = 1e-3 * fe3d_ref_nodes[a][i] * (1 + 0.1 * i);
      x[a][i] = X[a][i] * (1 + 0.02 * (a % 3)) + 1e-5 * i;
    }
  for (int f = 0; f < 2; ++f) {
    double best = 1e9;
    for (int rep = 0; rep < 5; ++rep) {
      double c0 = cpu_now();
      for (int r = 0; r < 4000; ++r)
        if (fe3d_element(&m, (const double (*)[3])X, (const double (*)[3])x, B, f, g, &E, R, K)) return MF_ERR_INTERNAL;
      best = fmin(best, (cpu_now() - c0) / 4000);
    }
    printf("element: neo-Hookean, %s Zeeman, residual and tangent, %d points: %.2f us CPU (best of 5 x 4000)\n",
           f ? "R-based" : "F-based", FE3D_NQ, best * 1e6);
  }
  return 0;
}

/* ---------------------------------------------------------------- factor */

/* CPU seconds per factorization of s (reps of them, shift 0) */
static double time_factor(mf_sparse *s, int reps) {
  double c0 = cpu_now();
  for (int k = 0; k < reps; ++k) mf_sparse_factor(s, 0.0);
  return (cpu_now() - c0) / reps;
}

static int run_factor(double size_h) {
  int rc;
  mf_pattern *p = rod_pattern();
  mf_mesh3d *mesh = NULL;
  mf_fe3d *fe = NULL;
  mf_sparse *ldl = NULL;
  int *ptr = NULL, *len = NULL;
  double tm, E, B[4];
  rod_fields(B);
  if ((rc = rod_mesh(p, size_h, &mesh, &tm))) goto done;
  if ((rc = mf_fe3d_create(p, mesh, NULL, &fe))) goto done;
  double *u = calloc((size_t)fe->n_state, sizeof *u);
  rc = fe3d_assemble(fe, B[0], u, &E, fe->R, NULL, 1);                  /* the rest tangent: positive definite */
  free(u);
  if (rc) goto done;
  ptr = malloc(sizeof(int) * (size_t)fe->n_elem);
  len = malloc(sizeof(int) * (size_t)fe->n_elem);
  for (int e = 0; e < fe->n_elem; ++e) { ptr[e] = 30 * e; len[e] = 30; }
  if ((rc = mf_sparse_create_pattern(fe->n_free, fe->n_elem, ptr, len, fe->edof, MF_SPARSE_LDL, "LDL", &ldl))) goto done;
  memcpy(mf_sparse_values(ldl), mf_sparse_values(fe->K), sizeof(double) * (size_t)mf_sparse_nnz(ldl));
  int reps = fe->n_free < 20000 ? 20 : 2, n1, z1, n2, z2;
  double t_ldl = time_factor(ldl, reps), t_llt = time_factor(fe->K, reps);
  mf_sparse_inertia(ldl, &n1, &z1);
  mf_sparse_inertia(fe->K, &n2, &z2);
  /* the same matrix made indefinite: LL^T stops, LDL^T follows (the cost of a failed attempt) */
  double lam = 0.0;
  const int *Ap, *Ai;
  mf_sparse_pattern(fe->K, &Ap, &Ai);
  for (int j = 0; j < fe->n_free; ++j) lam = fmax(lam, fabs(mf_sparse_values(fe->K)[Ap[j + 1] - 1]));
  double c0 = cpu_now();
  for (int k = 0; k < reps; ++k) mf_sparse_factor(fe->K, -1e-3 * lam);
  double t_fallback = (cpu_now() - c0) / reps;
  int n3, z3;
  mf_sparse_inertia(fe->K, &n3, &z3);
  mf_fe3d_stats s;
  mf_fe3d_get_stats(fe, &s);
  printf("factor (the rod's rest tangent, %ld free DoFs, CPU s per factorization over %d): simplicial LDL^T (AMD, as "
         "before) %.4f s, nnz L %ld; LLT_FIRST (%s) %.4f s, nnz L %.4g; ratio %.2f. Inertia LDL^T %d neg / %d zero, "
         "LL^T %d / %d. Shifted by -1e-3 max diag: LL^T attempt + LDL^T %.4f s, %d negative pivots\n",
         s.free_dofs, reps, t_ldl, mf_sparse_nnz_L(ldl), ordering_name(s.ordering), t_llt, s.lnz, t_ldl / t_llt, n1, z1,
         n2, z2, t_fallback, n3);
  print_factor_stats(&s);
done:
  free(ptr);
  free(len);
  mf_sparse_destroy(&ldl);
  mf_fe3d_destroy(&fe);
  mf_mesh3d_destroy(&mesh);
  mf_pattern_destroy(&p);
  return rc;
}

/* ---------------------------------------------------------------- scale */

/* one Newton iteration at Lambda = 1 from the rest state at element size size_h * h */
static int scale_one(double size_h) {
  int rc;
  mf_pattern *p = rod_pattern();
  mf_mesh3d *mesh = NULL;
  mf_fe3d *fe = NULL;
  double *u = NULL, tm, E, B[4];
  rod_fields(B);
  if ((rc = rod_mesh(p, size_h, &mesh, &tm))) goto done;
  double t0 = mf_clock_seconds();
  if ((rc = mf_fe3d_create(p, mesh, NULL, &fe))) { fprintf(stderr, "bench_fe3d: create: %s\n", mf_error_last()->msg); goto done; }
  double t_model = mf_clock_seconds() - t0;
  u = calloc((size_t)fe->n_state, sizeof *u);
  double c0 = cpu_now();
  t0 = mf_clock_seconds();
  if ((rc = fe3d_assemble(fe, B[0], u, &E, fe->R, fe->Rabs, 1))) goto done;
  double t_asm = mf_clock_seconds() - t0, c_asm = cpu_now() - c0;
  c0 = cpu_now();
  t0 = mf_clock_seconds();
  if ((rc = mf_sparse_factor(fe->K, 0.0))) { fprintf(stderr, "bench_fe3d: factor: %s\n", mf_error_last()->msg); goto done; }
  double t_fac = mf_clock_seconds() - t0, c_fac = cpu_now() - c0;
  for (int k = 0; k < fe->n_free; ++k) fe->du[k] = -fe->R[fe->fdof[k]];
  c0 = cpu_now();
  t0 = mf_clock_seconds();
  if ((rc = mf_sparse_solve(fe->K, 1, fe->du, fe->n_free))) goto done;
  double t_sol = mf_clock_seconds() - t0, c_sol = cpu_now() - c0;
  mf_fe3d_stats s;
  mf_fe3d_get_stats(fe, &s);
  printf("| %.3f h | %d | %ld | %.2f | %.2f | %.2f (%.2f) | %.2f (%.2f) | %.3f (%.3f) | %.4g | %.4g | %.0f | %.0f |\n",
         size_h, s.n_elem, s.dofs, tm, t_model, t_asm, c_asm, t_fac, c_fac, t_sol, c_sol, s.lnz, s.flops,
         s.cholmod_peak_bytes / 1048576.0, (double)peak_kb() / 1024.0);
  fflush(stdout);
  fprintf(stderr, "  size %.3f h: ordering %s, analysis %.2f s\n", size_h, ordering_name(s.ordering), s.t_analyze);
done:
  free(u);
  mf_fe3d_destroy(&fe);
  mf_mesh3d_destroy(&mesh);
  mf_pattern_destroy(&p);
  return rc;
}

static int run_scale(int n, char **sizes) {
  static const double def[3] = {0.39, 0.245, 0.18};
  printf("| size | TET10 | DoFs | mesh (s) | model + analysis (s) | assembly wall (CPU) s | factorization (LL^T) | solve | "
         "nnz L | flops | CHOLMOD peak MB | peak RSS MB |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int k = 0; k < (n > 0 ? n : 3); ++k) {
    int rc = scale_one(n > 0 ? atof(sizes[k]) : def[k]);
    if (rc) return rc;
  }
  return 0;
}

/* ---------------------------------------------------------------- export */

/* DIR/rod3d.problem: the corner mesh (vertices, tetrahedra: P2 on straight-sided tetrahedra is
 * the same space as magfold's TET10 with midpoint edge nodes), the material, the fields, and per
 * field the residual scale of magfold's criterion at the converged state (max over free DoFs of
 * the sum of |element contributions| + the floor): FEniCS stops at max |R_i| <= tol x scale */
static int write_problem(const char *path, const mf_fe3d *fe, const double *B, const double *scale) {
  FILE *f = fopen(path, "w");
  if (!f) return MF_ERR_IO;
  int *vid = malloc(sizeof(int) * (size_t)fe->n_nodes), nv = 0;
  for (int i = 0; i < fe->n_nodes; ++i) vid[i] = -1;
  for (int e = 0; e < fe->n_elem; ++e)
    for (int a = 0; a < 4; ++a)
      if (vid[fe->en[10 * e + a]] < 0) vid[fe->en[10 * e + a]] = nv++;
  fprintf(f, "# bench_fe3d export: the rod of fe3d.rod (SI units)\nlength %.17g\nthickness %.17g\nwidth %.17g\n",
          ROD_LH * ROD_H, ROD_H, 2 * ROD_H);
  fprintf(f, "material %.17g %.17g %.17g\n", fe->mat[0].C10, fe->mat[0].K, ROD_M);
  fprintf(f, "tol %.17g\nfields 4\n", fe->opt.tol);
  for (int k = 0; k < 4; ++k) fprintf(f, "%.17g %.17g\n", B[k], scale[k]);
  fprintf(f, "vertices %d\n", nv);
  double *xyz = malloc(sizeof(double) * 3 * (size_t)nv);
  for (int i = 0; i < fe->n_nodes; ++i)
    if (vid[i] >= 0) memcpy(xyz + 3 * vid[i], fe->X + 3 * i, 3 * sizeof(double));
  for (int i = 0; i < nv; ++i) fprintf(f, "%.17g %.17g %.17g\n", xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  fprintf(f, "tetrahedra %d\n", fe->n_elem);
  for (int e = 0; e < fe->n_elem; ++e)
    fprintf(f, "%d %d %d %d\n", vid[fe->en[10 * e]], vid[fe->en[10 * e + 1]], vid[fe->en[10 * e + 2]],
            vid[fe->en[10 * e + 3]]);
  free(xyz);
  free(vid);
  return fclose(f) ? MF_ERR_IO : 0;
}

/* the scale of the scaled residual (fe3d_solve.c) at state u */
static double residual_scale(mf_fe3d *fe, double B, const double *u) {
  double E, a = 0.0;
  fe3d_assemble(fe, B, u, &E, fe->Rt, fe->Rabst, 0);
  for (int k = 0; k < fe->n_free; ++k) a = fmax(a, fe->Rabst[fe->fdof[k]]);
  return a + 1e-5 * fe->G_ref * fe->h_ref * fe->h_ref;
}

static int run_export(const char *dir) {
  int rc;
  char path[4096];
  mf_pattern *p = rod_pattern();
  mf_mesh3d *mesh = NULL;
  mf_fe3d *fe = NULL;
  mf_result *r = NULL;
  double B[4], scale[4], tm;
  rod_fields(B);
  if ((rc = rod_mesh(p, 0, &mesh, &tm))) goto done;
  if ((rc = mf_fe3d_create(p, mesh, NULL, &fe))) goto done;
  double t0 = mf_clock_seconds(), c0 = cpu_now();
  if ((rc = mf_fe3d_solve(fe, B, 4, NULL, NULL, &r))) goto done;
  double wall = mf_clock_seconds() - t0, cpu = cpu_now() - c0;
  for (int k = 0; k < 4; ++k) scale[k] = residual_scale(fe, B[k], r->state + (size_t)k * fe->n_state);
  snprintf(path, sizeof path, "%s/rod3d.problem", dir);
  if ((rc = write_problem(path, fe, B, scale))) goto done;
  mf_fe3d_stats s;
  mf_fe3d_get_stats(fe, &s);
  snprintf(path, sizeof path, "%s/rod3d.magfold", dir);
  FILE *f = fopen(path, "w");
  if (!f) { rc = MF_ERR_IO; goto done; }
  fprintf(f, "dofs %ld\nnewton %ld\nfactorizations %ld\nwall %.4f\ncpu %.4f\nrows 4\n", s.dofs, s.newton_iters,
          s.factorizations, wall, cpu);
  for (int k = 0; k < 4; ++k)
    fprintf(f, "%.9g %.9g %.9g %.9g\n", B[k], r->tip[2 * k] / (ROD_LH * ROD_H), r->tip[2 * k + 1] / (ROD_LH * ROD_H),
            r->tip_angle[k] * 180 / MF_PI);
  rc = fclose(f) ? MF_ERR_IO : 0;
  printf("exported %s/rod3d.problem (%d TET10, %ld DoFs); magfold sweep %.2f s wall, %.2f s CPU, %ld Newton iterations\n",
         dir, s.n_elem, s.dofs, wall, cpu, s.newton_iters);
done:
  mf_result_destroy(&r);
  mf_fe3d_destroy(&fe);
  mf_mesh3d_destroy(&mesh);
  mf_pattern_destroy(&p);
  return rc;
}

/* ---------------------------------------------------------------- the 3D Maxwell stress on the Zhao rod */

/* one sweep at the recording's first n fields with self-field factor self: tips (mm) into y, the
 * weighted rms, the summary line */
static int mss_sweep(const mf_table *rec, int n, int layers, double self, double *y, double *rms) {
  char path[4096], line[1024];
  mf_pattern *p = NULL;
  mf_model *m = NULL;
  mf_result *r = NULL;
  double B[64];
  int cB = mf_table_col(rec, "B_mT"), cy = mf_table_col(rec, "tip_y_mm"), cs = mf_table_col(rec, "tip_y_mm_sd");
  snprintf(path, sizeof path, "%s/patterns/zhao2019-rod.xml", MF_SOURCE_DIR);
  int rc = mf_pattern_read(path, &p);
  if (!rc && self != 1.0) {
    mf_effect ef;
    memset(&ef, 0, sizeof ef);
    snprintf(ef.name, sizeof ef.name, "self-field");
    ef.n_params = 1;
    ef.params[0] = self;
    rc = mf_pattern_add_effect(p, &ef);
  }
  for (int i = 0; i < n; ++i) B[i] = 1e-3 * mf_table_get(rec, i, cB);
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;
  o.dim = 3;
  o.fe_method = MF_FE_MSS;
  o.fe_layers = layers;
  double t0 = mf_clock_seconds(), c0 = cpu_now();
  if (!rc) rc = mf_model_create(p, &o, &m);
  if (!rc) rc = mf_model_solve(m, B, n, NULL, NULL, &r);
  double wall = mf_clock_seconds() - t0, cpu = cpu_now() - c0;
  if (!rc) {
    double s2 = 0.0;
    for (int i = 0; i < n; ++i) {
      y[i] = 1e3 * r->tip[2 * i + 1];
      double d = (y[i] - mf_table_get(rec, i, cy)) / mf_table_get(rec, i, cs);
      s2 += d * d;
    }
    *rms = sqrt(s2 / n);
    if (mf_model_summary(m, line, sizeof line) == 0) printf("self-field %g: %s\n", self, line);
    printf("self-field %g: %d fields in %.1f s wall, %.1f s CPU, peak RSS %.0f MB\n", self, n, wall, cpu, (double)peak_kb() / 1024.0);
  }
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
  return rc;
}

static int run_mss(int layers, int n) {
  char path[4096];
  mf_table *rec = NULL;
  double y1[64], y0[64], rms1 = NAN, rms0 = NAN;
  snprintf(path, sizeof path, "%s/docs/data/zhao2019_perpendicular.csv", MF_SOURCE_DIR);
  int rc = mf_recording_read(path, &rec);
  if (rc) return rc;
  if (n <= 0 || n > rec->n_rows) n = rec->n_rows;
  printf("Zhao 2019 rod, 3D Maxwell stress, %d element(s) through the thickness, the recording's first %d fields\n", layers, n);
  rc = mss_sweep(rec, n, layers, 1.0, y1, &rms1);
  if (!rc) rc = mss_sweep(rec, n, layers, 0.0, y0, &rms0);
  if (!rc) {
    int cB = mf_table_col(rec, "B_mT"), cy = mf_table_col(rec, "tip_y_mm");
    printf("  B (mT)   recorded   MSS full   MSS s = 0   (tip y, mm)\n");
    for (int i = 0; i < n; ++i)
      printf("  %7.3f  %8.3f  %9.3f  %10.3f\n", mf_table_get(rec, i, cB), mf_table_get(rec, i, cy), y1[i], y0[i]);
    printf("weighted rms vs the experiment: full %.3f, s = 0 %.3f\n", rms1, rms0);
  }
  mf_table_destroy(&rec);
  return rc;
}

int main(int argc, char **argv) {
  const char *mode = argc > 1 ? argv[1] : "rod";
  int rc;
  if (!strcmp(mode, "rod")) rc = run_rod();
  else if (!strcmp(mode, "element")) rc = run_element();
  else if (!strcmp(mode, "factor")) rc = run_factor(argc > 2 ? atof(argv[2]) : 0.0);
  else if (!strcmp(mode, "scale")) rc = run_scale(argc - 2, argv + 2);
  else if (!strcmp(mode, "export") && argc > 2) rc = run_export(argv[2]);
  else if (!strcmp(mode, "mss")) rc = run_mss(argc > 2 ? atoi(argv[2]) : 1, argc > 3 ? atoi(argv[3]) : 10);
  else {
    fprintf(stderr, "usage: bench_fe3d rod | element | factor [SIZE] | scale [SIZE ...] | mss [LAYERS] [ROWS] | export DIR\n");
    return 2;
  }
  if (rc) fprintf(stderr, "bench_fe3d: error %d: %s\n", rc, mf_error_last()->msg);
  return rc ? 1 : 0;
}
