/* magfold: design and simulation of magnetically actuated origami.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _DEFAULT_SOURCE /* dup, sigaction */
#include "cli.h"
#include "mf_mesh.h"

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* OpenBLAS, behind CHOLMOD's supernodal factorisations, runs a thread per core that spins
 * between calls; magfold's factorisations are small and come by the thousand (a fit is
 * hundreds of sweeps), so one thread is faster on the machines it runs on: a two-parameter
 * MSS fit of accordion4 took 8.8 s of CPU (3.5 s of it system time) with the default and
 * 7.6 s with one thread. OPENBLAS_NUM_THREADS, when set, is left to OpenBLAS. The symbol is
 * weak: with another BLAS it is absent and nothing is called. */
extern void openblas_set_num_threads(int n) __attribute__((weak));

/* SIGINT, SIGTERM, SIGHUP: remove the outputs being written (their temporary files), say so,
 * and exit 128 + the signal's number, as a shell reports it (130 for ^C, 143 for kill). */
static void on_signal(int sig) {
  static const char msg[] = "magfold: interrupted\n";
  mf_atomic_cleanup_signal();
  ssize_t w = write(2, msg, sizeof msg - 1);
  (void)w;
  _exit(128 + sig);
}

/* An output named "-" (-o -, --plot -) is the data on standard output: the verb's messages
 * (its table, "wrote ...") then go to standard error, so a pipe receives the data alone. */
static void route_standard_output(int argc, char **argv) {
  int dash = 0;
  for (int i = 2; i < argc; ++i)
    if (strcmp(argv[i], "-") == 0 && argv[i - 1][0] == '-' && argv[i - 1][1]) dash = 1;
  if (!dash) return;
  fflush(stdout);
  int data = dup(1);
  FILE *f = data >= 0 ? fdopen(data, "wb") : NULL;
  if (!f || dup2(2, 1) < 0) { if (f) fclose(f); return; }
  mf_atomic_set_stdout(f);
}

static void install_signal_handlers(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  sigaddset(&sa.sa_mask, SIGHUP);
  const int sigs[3] = {SIGINT, SIGTERM, SIGHUP};
  for (int i = 0; i < 3; ++i) {
    struct sigaction old;
    /* a signal the parent set to be ignored (nohup) stays ignored */
    if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(sigs[i], &sa, NULL);
  }
}

static const struct {
  const char *verb;
  int (*run)(int argc, char **argv);
} verbs[] = {
    {"info", cmd_info},         {"check", cmd_check}, {"simulate", cmd_simulate}, {"demo", cmd_demo},
    {"mesh", cmd_mesh},         {"fit", cmd_fit},     {"diagnose", cmd_diagnose}, {"synth", cmd_synth},
    {"design", cmd_design},     {"convert", cmd_convert}, {"help", cmd_help},
};

/* The allocation hook's test interface (tests/faults/test_alloc.py): MF_TEST_ALLOC_FAIL=n makes
 * the n-th mf_malloc of the run fail; MF_TEST_ALLOC_COUNT=1 prints the run's allocation count to
 * stderr at exit ("allocations: N"); MF_TEST_NO_MESH_ESTIMATE=1 lets a mesh the memory estimate
 * would refuse reach gmsh (tests/faults/test_meshmem.py). None changes anything when unset. */
static void print_alloc_count(void) { fprintf(stderr, "allocations: %ld\n", mf_alloc_count()); }

static void alloc_test_hooks(void) {
  const char *n = getenv("MF_TEST_ALLOC_FAIL");
  if (n && atol(n) > 0) mf_alloc_fail_after(atol(n));
  if (getenv("MF_TEST_ALLOC_COUNT")) atexit(print_alloc_count);
  if (getenv("MF_TEST_NO_MESH_ESTIMATE")) mf_mesh_skip_memory_check(1);
}

int main(int argc, char **argv) {
  alloc_test_hooks();
  if (openblas_set_num_threads && !getenv("OPENBLAS_NUM_THREADS")) openblas_set_num_threads(1);
  install_signal_handlers();
  route_standard_output(argc, argv);
  if (argc < 2) { fputs(cli_verb_usage(NULL), stderr); return 1; }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) { fputs(cli_verb_usage(NULL), stdout); return 0; }
  if (strcmp(argv[1], "--version") == 0) { puts("magfold 0.1.0"); return 0; }
  const char *verb = argv[1];
  for (size_t i = 0; i < sizeof verbs / sizeof *verbs; ++i) {
    if (strcmp(verb, verbs[i].verb) != 0) continue;
    cli_set_verb(verb);
    for (int j = 2; j < argc; ++j)     /* VERB ... --help anywhere: the verb's usage (a value is never "--help") */
      if (strcmp(argv[j], "--help") == 0 || strcmp(argv[j], "-h") == 0) {
        fputs(cli_verb_usage(verb), stdout);
        return 0;
      }
    return verbs[i].run(argc - 1, argv + 1);
  }
  return cli_usage_error("unknown verb \"%s\"", verb);
}
