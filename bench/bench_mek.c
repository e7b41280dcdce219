/* MEK benchmarks: sweep time for 4 and 200 creases (21 fields) and a rod of 1000 links.
 * Prints wall time per sweep (best of several repeats), unknowns, Newton iterations, peak RSS.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _DEFAULT_SOURCE /* getrusage, clock_gettime */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "build_pattern.h"
#include "mf_engine.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static mf_pattern *accordion(int n) {
  strip_spec s;
  memset(&s, 0, sizeof s);
  double c = 9.53e-3, l = 20.3e-3;
  s.length = c / 2 + n * l + (n - 1) * c + 4.445e-3;
  s.thickness = 3.18e-3; s.width = 15e-3; s.E_sub = 564e3; s.rho_sub = 1050; s.M = 35000; s.rho_mae = 2354;
  s.n = n;
  for (int i = 0; i < n; ++i) {
    s.at[i] = c / 2 + i * (l + c);
    s.len[i] = l;
    s.thick[i] = 3.18e-3;
    s.mdir[i][0] = (i % 2) ? -1.0 : 1.0;
  }
  s.field_dir[1] = 1;
  s.gravity = 1; s.g[0] = 9.81;
  return build_strip(&s);
}

/* a strip with many creases: build_strip holds up to 16 patches, so add the rest here */
static mf_pattern *long_strip(int n) {
  mf_pattern *p = accordion(1);
  mf_strip st = *mf_pattern_strip(p);
  double c = 2e-3, l = 5e-3;
  st.length = c + n * (l + c);
  mf_pattern_set_strip(p, &st);
  mf_pattern_clear_patches(p);
  for (int i = 0; i < n; ++i) {
    mf_patch q;
    memset(&q, 0, sizeof q);
    q.at = c + i * (l + c);
    q.length = l;
    q.thickness = 1e-3;
    q.material = 1;
    q.magnetization[0] = (i % 2) ? -1.0 : 1.0;
    mf_pattern_add_patch(p, &q);
  }
  return p;
}

static mf_pattern *rod(void) {
  strip_spec s;
  memset(&s, 0, sizeof s);
  s.length = 0.05; s.thickness = 1e-3; s.width = 5e-3; s.E_sub = 1.2e6; s.M = 100e3; s.rho_mae = 3000;
  s.monolithic = 1; s.strip_mdir[0] = 1; s.field_dir[1] = 1;
  return build_strip(&s);
}

static void run(const char *name, mf_pattern *p, int links, double Bmax) {
  mf_model_options o;
  mf_model_options_default(&o);
  o.links = links;
  double B[21];
  for (int i = 0; i < 21; ++i) B[i] = Bmax * i / 20.0;
  double best = INFINITY;
  int iters = 0, nstate = 0, rows = 0, reps = 0;
  double t_total = 0;
  while (reps < 3 || (t_total < 0.5 && reps < 2000)) {
    mf_model *m = NULL;
    mf_result *r = NULL;
    double t0 = now();
    int err = mf_model_create(p, &o, &m);
    if (!err) err = mf_model_solve(m, B, 21, NULL, NULL, &r);
    double dt = now() - t0;
    if (err) { printf("%-34s FAILED: %s\n", name, mf_error_last()->msg); mf_model_destroy(&m); mf_result_destroy(&r); return; }
    best = fmin(best, dt);
    t_total += dt;
    iters = 0;
    for (int i = 0; i < r->n_rows; ++i) iters += r->iterations[i];
    nstate = r->n_state;
    rows = r->n_rows;
    mf_result_destroy(&r);
    mf_model_destroy(&m);
    reps++;
  }
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  printf("%-34s %8d %6d %10d %12.3f %10.1f\n", name, nstate, rows, iters, best * 1e3, (double)ru.ru_maxrss / 1024.0);
}

int main(void) {
  printf("MEK sweeps, 21 fields each (best of >= 3 runs, one core)\n");
  printf("%-34s %8s %6s %10s %12s %10s\n", "case", "unknowns", "fields", "Newton its", "time [ms]", "RSS [MB]");
  mf_pattern *a4 = accordion(4), *s200 = long_strip(200), *r = rod();
  run("accordion, 4 creases, gravity", a4, 0, 0.2);
  run("strip, 200 creases", s200, 0, 0.05);
  run("MAE rod, 1000 links (Lambda 0..10)", r, 1000, 0.004); /* Lambda = 2500 per T */
  mf_pattern_destroy(&a4);
  mf_pattern_destroy(&s200);
  mf_pattern_destroy(&r);
  return 0;
}
