/* magfold: design and simulation of magnetically actuated origami.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _DEFAULT_SOURCE /* readlink, access, PATH_MAX */
#include "cli.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char usage[] =
    "usage: magfold VERB [ARGS]\n"
    "\n"
    "  demo                       the main job on the shipped four-segment accordion\n"
    "  info     PATTERN           print the parsed pattern: creases, stiffnesses, moments\n"
    "  check    PATTERN           lint: labels vs polarities, geometry, units\n"
    "  simulate PATTERN [--engine mek|fe] [--field FROM:TO:STEP] [--links N]\n"
    "           [-o results.csv] [--plot folds.png|svg] [--compare REC]\n"
    "           [--shape strip.png|svg] [--at B1,B2,...]\n"
    "           FE: [--plane strain|stress] [--magnetization follow=stretch|rotation]\n"
    "               [--dof-density D] [--vtu DIR]\n"
    "           sheets: [--arc-length [--arc-step S] [--arc-max-steps N]] (through snap-through)\n"
    "           [--plot-folds folds.png|svg] (fold angles vs field; for sheets --plot is the sheet)\n"
    "  mesh     PATTERN [-o mesh.msh] [--vtu mesh.vtu] [--plot mesh.png] ...\n"
    "  fit      PATTERN RECORDING --param E|M|g|EFFECT[,...] [-o fitted.xml] [--plot fit.png]\n"
    "           [--engine mek|fe [--plane strain|stress]]\n"
    "  diagnose PATTERN RECORDING [--report report.json] [--plot diag.png] [--baseline E|M]\n"
    "  synth    PATTERN --effect NAME[:LOC][=V[,V]] ... [--noise DEG] [--noise-mm MM]\n"
    "           [--seed N] [--field FROM:TO:STEP] [--columns folds|tip|all] -o recording.csv\n"
    "  design   PATTERN --target \"fold1=30,fold2=-60\" --field MT [--target @MT:foldK=DEG] [-o designed.xml]\n"
    "           [--free polarity,face,labels] [--min-crease MM] [--length MIN:MAX] [--plot before-after.png]\n"
    "           [--precision MM] [--verify mek] [--from-assignment [--patch-thickness MM]]\n"
    "           sheets: [--free polarity,direction,face] [--margin MM]   (patches move within their faces)\n"
    "  convert  IN -o OUT [--template PATTERN.xml]   pattern XML <-> FOLD <-> SVG crease patterns\n"
    "\n"
    "Fields in mT. Exit codes: 0 success, 1 usage, 2 bad input, 3 solver failure,\n"
    "4 design: a target not reached (the closest design is still written).\n"
    "See docs/cli.md for every verb.\n";

int cli_exit_code(int err) {
  switch (err) {
    case MF_OK: return 0;
    case MF_ERR_USAGE: return 1;
    case MF_ERR_INPUT:
    case MF_ERR_IO: return 2;
    default: return 3;
  }
}

int cli_fail(int err) {
  const mf_error *e = mf_error_last();
  if (err == MF_ERR_SOLVER) fprintf(stderr, "magfold: solver failure: %s\n", e->msg);
  else if (err == MF_ERR_MEMORY) fprintf(stderr, "magfold: out of memory: %s\n", e->msg);
  else if (err == MF_ERR_INTERNAL) fprintf(stderr, "magfold: internal error (%s:%d %s): %s\n", e->file, e->line, e->func, e->msg);
  else fprintf(stderr, "%s\n", e->msg);
  return cli_exit_code(err);
}

int cli_usage_error(const char *fmt, ...) {
  va_list ap;
  fputs("magfold: ", stderr);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputs(" (magfold --help)\n", stderr);
  return 1;
}

static int parse_num(const char *s, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return end != s && *end == '\0' && errno == 0 && isfinite(*v);
}

int cli_parse_sweep(const char *s, double **values, int *n) {
  double a, b, st;
  char buf[256];
  *values = NULL;
  *n = 0;
  if (strlen(s) >= sizeof buf) return 0;
  strcpy(buf, s);
  char *p1 = strchr(buf, ':'), *p2 = p1 ? strchr(p1 + 1, ':') : NULL;
  if (!p1 || !p2) return 0;
  *p1 = *p2 = '\0';
  if (!parse_num(buf, &a) || !parse_num(p1 + 1, &b) || !parse_num(p2 + 1, &st)) return 0;
  if (st == 0 || (b - a) / st < 0) return 0;
  double cnt = floor((b - a) / st + 1e-9) + 1;
  if (cnt > 1e5) return 0;
  int m = (int)cnt;
  *values = (double *)mf_malloc((size_t)m * sizeof(double));
  if (!*values) return 0;
  for (int i = 0; i < m; ++i) (*values)[i] = (a + i * st) * 1e-3;
  *n = m;
  return 1;
}

int cli_parse_list(const char *s, double **values, int *n) {
  int m = 1;
  for (const char *c = s; *c; ++c) m += *c == ',';
  *values = (double *)mf_malloc((size_t)m * sizeof(double));
  *n = 0;
  if (!*values) return 0;
  const char *c = s;
  for (int i = 0; i < m; ++i) {
    char buf[64];
    const char *e = strchr(c, ',');
    size_t len = e ? (size_t)(e - c) : strlen(c);
    if (len == 0 || len >= sizeof buf) { mf_free(*values); *values = NULL; return 0; }
    memcpy(buf, c, len);
    buf[len] = '\0';
    double v;
    if (!parse_num(buf, &v)) { mf_free(*values); *values = NULL; return 0; }
    (*values)[i] = v * 1e-3;
    c = e ? e + 1 : c + len;
  }
  *n = m;
  return 1;
}

int cli_check_output(const char *out, const char *const *inputs) {
  for (int i = 0; inputs[i]; ++i)
    if (strcmp(out, inputs[i]) == 0 || mf_same_file(out, inputs[i]))
      return mf_error_set(MF_ERR_INPUT, __FILE__, __LINE__, __func__,
                          "%s: refusing to overwrite an input file; choose another output name", out);
  return 0;
}

const char *cli_shipped_pattern(const char *argv0, const char *name) {
  static char path[PATH_MAX + 64];
  char exe[PATH_MAX / 2];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    exe[n] = '\0';
    char *slash = strrchr(exe, '/');
    if (slash) {
      *slash = '\0';
      snprintf(path, sizeof path, "%s/../patterns/%s", exe, name);  /* build/magfold -> patterns/ */
      if (access(path, R_OK) == 0) return path;
      snprintf(path, sizeof path, "%s/../share/magfold/patterns/%s", exe, name);
      if (access(path, R_OK) == 0) return path;
    }
  }
  (void)argv0;
  snprintf(path, sizeof path, "%s/patterns/%s", MF_SOURCE_DIR, name);
  return path;
}

/* OpenBLAS, behind CHOLMOD's supernodal factorisations, runs a thread per core that spins
 * between calls; magfold's factorisations are small and come by the thousand (a fit is
 * hundreds of sweeps), so one thread is faster on the machines it runs on: a two-parameter
 * MSS fit of accordion4 took 8.8 s of CPU (3.5 s of it system time) with the default and
 * 7.6 s with one thread. OPENBLAS_NUM_THREADS, when set, is left to OpenBLAS. The symbol is
 * weak: with another BLAS it is absent and nothing is called. */
extern void openblas_set_num_threads(int n) __attribute__((weak));

int main(int argc, char **argv) {
  if (openblas_set_num_threads && !getenv("OPENBLAS_NUM_THREADS")) openblas_set_num_threads(1);
  if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
    fputs(usage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 1 : 0;
  }
  if (strcmp(argv[1], "--version") == 0) { puts("magfold 0.1.0"); return 0; }
  const char *verb = argv[1];
  if (strcmp(verb, "info") == 0) return cmd_info(argc - 1, argv + 1);
  if (strcmp(verb, "check") == 0) return cmd_check(argc - 1, argv + 1);
  if (strcmp(verb, "simulate") == 0) return cmd_simulate(argc - 1, argv + 1);
  if (strcmp(verb, "demo") == 0) return cmd_demo(argc - 1, argv + 1);
  if (strcmp(verb, "mesh") == 0) return cmd_mesh(argc - 1, argv + 1);
  if (strcmp(verb, "fit") == 0) return cmd_fit(argc - 1, argv + 1);
  if (strcmp(verb, "diagnose") == 0) return cmd_diagnose(argc - 1, argv + 1);
  if (strcmp(verb, "synth") == 0) return cmd_synth(argc - 1, argv + 1);
  if (strcmp(verb, "design") == 0) return cmd_design(argc - 1, argv + 1);
  if (strcmp(verb, "convert") == 0) return cmd_convert(argc - 1, argv + 1);
  return cli_usage_error("unknown verb \"%s\"", verb);
}
