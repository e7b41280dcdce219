/* Meshing benchmark: the MAE-composites paper's three structures at Table 3 densities.
 * Usage: bench_mesh [SOURCE_DIR]. Prints one line per structure and element kind.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <stdio.h>

#include "mf_io.h"
#include "mf_mesh.h"

int main(int argc, char **argv) {
  const char *src = argc > 1 ? argv[1] : MF_SOURCE_DIR;
  const char *names[] = {"cantilever.xml", "accordion2.xml", "accordion4.xml"};
  printf("%-16s %-5s %7s %9s %8s %8s %8s %8s %9s %6s %6s %6s %5s\n", "structure", "kind", "target", "achieved", "elements",
         "nodes", "mech", "magn", "time_s", "passes", "q_min", "q_mean", "angle");
  for (int i = 0; i < 3; ++i) {
    char path[1024];
    snprintf(path, sizeof path, "%s/patterns/%s", src, names[i]);
    mf_pattern *p = NULL;
    if (mf_pattern_read(path, &p)) { fprintf(stderr, "%s\n", mf_error_last()->msg); return 2; }
    for (int quads = 0; quads < 2; ++quads) {
      mf_mesh_options o;
      mf_mesh_options_default(&o);
      o.quads = quads;
      mf_mesh *m = NULL;
      mf_mesh_info info;
      mf_mesh_stats s;
      if (mf_mesh_build(p, &o, &m, &info) || mf_mesh_quality(m, &s)) {
        fprintf(stderr, "%s: %s\n", names[i], mf_error_last()->msg);
        mf_pattern_destroy(&p);
        return 3;
      }
      printf("%-16s %-5s %7.1f %9.2f %8d %8d %8ld %8ld %9.3f %6d %6.3f %6.3f %5.1f\n", names[i], quads ? "Q2" : "P2",
             info.dof_density, info.achieved_density, s.n_tri + s.n_quad, s.n_nodes, s.dofs_mechanics, s.dofs_magnetics,
             info.seconds, info.passes, s.q_min, s.q_mean, s.min_angle_deg);
      mf_mesh_destroy(&m);
    }
    mf_pattern_destroy(&p);
  }
  return 0;
}
