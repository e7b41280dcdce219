/* magfold mesh (placeholder until the geometry/meshing work lands).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "cli.h"

int cmd_mesh(int argc, char **argv) {
  (void)argc;
  (void)argv;
  return cli_usage_error("mesh: not available in this build yet");
}
