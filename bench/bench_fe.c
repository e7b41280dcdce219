/* FE engine benchmark: time per Newton iteration split into assembly,
 * factorization and solve for ~10k, 50k, 200k DoFs (P2/P1 strips), peak memory, and the
 * four-segment accordion sweep (21 fields) at the MAE-composites paper's DoF density.
 * Usage: bench_fe [SOURCE_DIR]
 *        bench_fe --export DIR [SOURCE_DIR]: write the two problems of the FEniCS comparison
 *          (bench/fenics: the accordion sweep and a slender rod to Lambda = 10) as DIR/<name>.problem
 *          (mesh, materials, fixed DoFs, fields) and solve them, DIR/<name>.magfold (counts, times,
 *          observables per field).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "fe/mf_fe.h"
#include "mf_engine.h"
#include "mf_io.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* CPU time of this process (s): less inflated than wall time on a shared machine */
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

static mf_pattern *rod(double L, double h) {
  mf_pattern *p = NULL;
  mf_pattern_create(&p);
  mf_pattern_set_source(p, "bench");
  mf_material m;
  memset(&m, 0, sizeof m);
  strcpy(m.id, "m");
  m.model = MF_MAT_NEO_HOOKEAN; m.E = 9e5; m.nu = 0.4995; m.remanence = 1e5;
  int im = 0;
  mf_pattern_add_material(p, &m, &im);
  mf_strip st;
  memset(&st, 0, sizeof st);
  st.length = L; st.thickness = h; st.width = 5e-3; st.material = im; st.magnetization[0] = 1.0;
  mf_pattern_set_strip(p, &st);
  mf_supports s;
  memset(&s, 0, sizeof s);
  s.clamp_start = 1;
  mf_pattern_set_supports(p, &s);
  double d[2] = {0, 1}, z = 0;
  mf_pattern_set_field(p, d, &z, 1, 0);
  return p;
}

/* ---- the FEniCS comparison (bench/fenics/compare.sh) ---- */

/* the problem of model m with fields B [nB] (T): mesh, materials, fixed DoFs, loads */
static int export_problem(const mf_model *m, const mf_pattern *p, const double *B, int nB, const char *path) {
  mf_fe *fe = mf_model_fe(m);
  const mf_mesh *mesh = mf_fe_mesh(fe);
  mf_mesh_data d;
  mf_mesh_view(mesh, &d);
  int ne = 0, nmat = 1 + mf_pattern_n_patches(p), nfree = mf_fe_free_dofs(fe, NULL), nst = mf_fe_n_state(fe);
  const int *conn, *mat, *seg;
  mf_fe_elements(fe, &ne, &conn, &mat, &seg);
  FILE *f = fopen(path, "w");
  if (!f) { printf("%s: cannot write\n", path); return 1; }
  const mf_strip *st = mf_pattern_strip(p);
  const mf_field *fl = mf_pattern_field(p);
  double g[2] = {0, 0};
  mf_pattern_gravity(p, g, NULL);
  fprintf(f, "# magfold FE problem (bench_fe --export): SI units\nwidth %.17g\nthickness %.17g\nlength %.17g\n", st->width,
          st->thickness, st->length);
  fprintf(f, "gravity %.17g %.17g\nfield_dir %.17g %.17g\nfields %d", g[0], g[1], fl->direction[0], fl->direction[1], nB);
  for (int i = 0; i < nB; ++i) fprintf(f, " %.17g", B[i]);
  fprintf(f, "\nmaterials %d\n", nmat);
  for (int i = 0; i < nmat; ++i) {
    fe_material q;
    mf_fe_material_get(fe, i, &q);
    fprintf(f, "%d %.17g %.17g %.17g %.17g %.17g %.17g\n", q.model, q.C10, q.C01, q.K, q.rho, q.M[0], q.M[1]);
  }
  fprintf(f, "nodes %d\n", d.n_nodes);
  for (int i = 0; i < d.n_nodes; ++i) fprintf(f, "%.17g %.17g\n", d.xy[2 * i], d.xy[2 * i + 1]);
  fprintf(f, "elements %d\n", ne);
  for (int e = 0; e < ne; ++e)
    fprintf(f, "%d %d %d %d %d %d %d %d\n", conn[6 * e], conn[6 * e + 1], conn[6 * e + 2], conn[6 * e + 3], conn[6 * e + 4],
            conn[6 * e + 5], mat[e], seg[e]);
  /* fixed displacement DoFs (state index 2 node + component): the complement of the free ones */
  int *idx = calloc((size_t)nfree, sizeof *idx), *isfree = calloc((size_t)nst, sizeof *isfree), nfix = 0;
  mf_fe_free_dofs(fe, idx);
  for (int k = 0; k < nfree; ++k) isfree[idx[k]] = 1;
  for (int i = 0; i < 2 * d.n_nodes; ++i) nfix += !isfree[i];
  fprintf(f, "fixed %d\n", nfix);
  for (int i = 0; i < 2 * d.n_nodes; ++i)
    if (!isfree[i]) fprintf(f, "%d\n", i);
  free(idx);
  free(isfree);
  fclose(f);
  return 0;
}

static int export_and_solve(const char *name, mf_pattern *p, mf_mesh *mesh, const double *B, int nB, const char *dir) {
  char path[4096];
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;
  o.fe_mesh = mesh;
  mf_model *m = NULL;
  mf_result *r = NULL;
  if (mf_model_create(p, &o, &m)) { printf("%s: %s\n", name, mf_error_last()->msg); return 1; }
  snprintf(path, sizeof path, "%s/%s.problem", dir, name);
  if (export_problem(m, p, B, nB, path)) return 1;
  double t0 = now(), c0 = cpu_now();
  int rc = mf_model_solve(m, B, nB, NULL, NULL, &r);
  double t1 = now(), c1 = cpu_now();
  mf_fe_stats s;
  mf_fe_get_stats(mf_model_fe(m), &s);
  snprintf(path, sizeof path, "%s/%s.magfold", dir, name);
  FILE *f = fopen(path, "w");
  if (!f) { printf("%s: cannot write\n", path); return 1; }
  fprintf(f, "dofs %ld\nnewton %d\nfactorizations %d\nwall %.4f\ncpu %.4f\nrc %d\nrows %d %d\n", s.dofs, s.newton_iters,
          s.factorizations, t1 - t0, c1 - c0, rc, r ? r->n_rows : 0, r ? r->n_creases : 0);
  for (int i = 0; r && i < r->n_rows; ++i) {
    fprintf(f, "%.17g", r->B[i]);
    for (int k = 0; k < r->n_creases; ++k) fprintf(f, " %.10g", r->fold[i * r->n_creases + k] * 180.0 / MF_PI);
    fprintf(f, " %.10g\n", r->tip_angle[i] * 180.0 / MF_PI);
  }
  fclose(f);
  printf("%s: %ld DoFs, %d Newton iterations, %d factorizations, %.2f s wall, %.2f s CPU (rc %d)\n", name, s.dofs,
         s.newton_iters, s.factorizations, t1 - t0, c1 - c0, rc);
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  return rc;
}

static int export_mode(const char *dir, const char *src) {
  char path[4096];
  int err = 0;
  /* 1. the four-segment accordion, Table 3 density, its 21 fields 0..200 mT */
  snprintf(path, sizeof path, "%s/patterns/accordion4.xml", src);
  mf_pattern *p = NULL;
  if (mf_pattern_read(path, &p)) { printf("%s\n", mf_error_last()->msg); return 1; }
  const mf_field *fl = mf_pattern_field(p);
  err |= export_and_solve("accordion4", p, NULL, fl->values, fl->n_values, dir);
  mf_pattern_destroy(&p);
  /* 2. slender rod L/h = 30 (as fe.elastica, phi = 90 deg) to Lambda = 10 on 260 x 4 cells (~10.7k DoFs) */
  double L = 30e-3, h = 1e-3, E = 9e5, nu = 0.4995, M = 1e5, Ep = E / (1 - nu * nu);
  double Lam[6] = {0.5, 1, 2, 3, 5, 10}, B[6];
  for (int i = 0; i < 6; ++i) B[i] = Lam[i] * Ep * h * h / (12.0 * M * L * L);     /* Lambda = 12 M B L^2 / (E' h^2) */
  mf_mesh *mesh = NULL;
  p = rod(L, h);
  mf_fe_rect_mesh(L, h, 260, 4, &mesh);
  err |= export_and_solve("rod", p, mesh, B, 6, dir);
  mf_mesh_destroy(&mesh);
  mf_pattern_destroy(&p);
  return err;
}

int main(int argc, char **argv) {
  if (argc > 2 && strcmp(argv[1], "--export") == 0) return export_mode(argv[2], argc > 3 ? argv[3] : MF_SOURCE_DIR);
  const char *src = argc > 1 ? argv[1] : MF_SOURCE_DIR;
  int sizes[3][2] = {{200, 4}, {500, 8}, {1000, 16}};
  printf("P2/P1 strip L/h = 30, one field step (Lambda ~ 1), one core:\n");
  printf("%9s %9s %10s %9s %9s %9s %9s %8s %9s\n", "DoFs", "free", "nnz(L)", "analyze", "assemble", "factor", "solve",
         "iters", "peak MB");
  for (int k = 0; k < 3; ++k) {
    mf_pattern *p = rod(30e-3, 1e-3);
    mf_mesh *mesh = NULL;
    mf_fe *fe = NULL;
    mf_result *r = NULL;
    mf_model_options o;
    mf_model_options_default(&o);
    mf_fe_rect_mesh(30e-3, 1e-3, sizes[k][0], sizes[k][1], &mesh);
    if (mf_fe_create(p, &o, mesh, &fe)) { printf("create: %s\n", mf_error_last()->msg); return 1; }
    double B = 4e-3;
    mf_fe_solve(fe, &B, 1, NULL, NULL, &r);
    mf_fe_stats s;
    mf_fe_get_stats(fe, &s);
    int it = s.newton_iters > 0 ? s.newton_iters : 1;
    printf("%9ld %9ld %10ld %8.3fs %7.1fms %7.1fms %7.1fms %8d %9.1f\n", s.dofs, s.free_dofs, s.nnz_L, s.t_analyze,
           1e3 * s.t_assemble / it, 1e3 * s.t_factor / s.factorizations, 1e3 * s.t_solve / it, s.newton_iters,
           (double)peak_kb() / 1024.0);
    mf_result_destroy(&r);
    mf_fe_destroy(&fe);
    mf_mesh_destroy(&mesh);
    mf_pattern_destroy(&p);
  }
  char path[4096];
  snprintf(path, sizeof path, "%s/patterns/accordion4.xml", src);
  mf_pattern *p = NULL;
  if (mf_pattern_read(path, &p)) { printf("%s\n", mf_error_last()->msg); return 1; }
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;
  double t0 = now();
  mf_model *m = NULL;
  if (mf_model_create(p, &o, &m)) { printf("%s\n", mf_error_last()->msg); return 1; }
  double t1 = now();
  const mf_field *f = mf_pattern_field(p);
  mf_result *r = NULL;
  double c1 = cpu_now();
  int rc = mf_model_solve(m, f->values, f->n_values, NULL, NULL, &r);
  double t2 = now(), c2 = cpu_now();
  mf_fe_stats s;
  mf_fe_get_stats(mf_model_fe(m), &s);
  printf("\naccordion4, Table 3 density: %ld DoFs (%ld free), %d fields: mesh+setup %.2f s, sweep %.2f s wall, %.2f s CPU (rc %d)\n",
         s.dofs, s.free_dofs, f->n_values, t1 - t0, t2 - t1, c2 - c1, rc);
  printf("  nnz(L) %ld\n", s.nnz_L);
  printf("  %d Newton iterations, %d factorizations, %d load steps, %d cut-backs; assembly %.2f s, factorization %.2f s, "
         "solve %.2f s, analysis %.3f s; peak %.1f MB\n", s.newton_iters, s.factorizations, s.load_steps, s.cutbacks,
         s.t_assemble, s.t_factor, s.t_solve, s.t_analyze, (double)peak_kb() / 1024.0);
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_pattern_destroy(&p);
  return 0;
}
