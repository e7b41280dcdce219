/* FE engine benchmark (issue 6): time per Newton iteration split into assembly,
 * factorization and solve for ~10k, 50k, 200k DoFs (P2/P1 strips), peak memory, and the
 * four-segment accordion sweep (21 fields) at the seed paper's DoF density.
 * Usage: bench_fe [SOURCE_DIR]
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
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

int main(int argc, char **argv) {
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
