/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_shape.h"
#include "mf_core.h"

#include <string.h>

void mf_shape_free(mf_shape *s) {
  if (!s) return;
  mf_free(s->center);
  mf_free(s->patch_corners);
  mf_free(s->patch_ref_dir);
  mf_free(s->arrow_base);
  mf_free(s->arrow_dir);
  memset(s, 0, sizeof *s);
}
