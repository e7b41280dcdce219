/* How much more memory this process may use: its address-space limit and the machine's free
 * memory, for refusing work that cannot fit before it starts.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _DEFAULT_SOURCE
#include "mf_core.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

/* a "Key: value kB" line of a /proc file, in bytes; -1 when absent */
static double proc_kb(const char *file, const char *key) {
  FILE *f = fopen(file, "r");
  char line[256];
  double v = -1;
  size_t n = strlen(key);
  if (!f) return -1;
  while (fgets(line, sizeof line, f))
    if (strncmp(line, key, n) == 0 && line[n] == ':') {
      double kb;
      if (sscanf(line + n + 1, "%lf", &kb) == 1) v = kb * 1024.0;
      break;
    }
  fclose(f);
  return v;
}

double mf_memory_headroom(const char **which) {
  double room = INFINITY;
  struct rlimit rl;
  if (which) *which = "";
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
    double used = proc_kb("/proc/self/status", "VmSize");
    room = (double)rl.rlim_cur - (used > 0 ? used : 0);
    if (which) *which = "the address-space limit (ulimit -v)";
  }
  double avail = proc_kb("/proc/meminfo", "MemAvailable");
  if (avail > 0 && avail < room) {
    room = avail;
    if (which) *which = "the machine's available memory";
  }
  return room > 0 ? room : 0;
}
