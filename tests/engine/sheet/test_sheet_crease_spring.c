/* The public crease-spring accessors of a bar-and-hinge sheet (mf_model_crease_stiffness,
 * mf_model_crease_rest), which the viewer's bending energy 1/2 k (rho - rho0)^2 uses:
 *  - patterns/flap-sheet.xml's one crease: k = L D / w = 4.180e-6 N m/rad, the closed form in the
 *    pattern's comment (given to 4 digits: its rounding is at most 1.2e-4 relative; asserted 1e-3);
 *    the rest angle 0 (the sheet engine's creases rest flat);
 *  - crease numbers out of range are refused, and so is the rest angle of the MEK (no hinge springs
 *    with a rest angle), whose stiffness the accessor does give.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>

#include "mf_engine.h"
#include "mf_io.h"
#include "test_util.h"

static mf_model *model_of(const char *src, const char *name, mf_pattern **p) {
  char path[4096];
  mf_model *m = NULL;
  snprintf(path, sizeof path, "%s/patterns/%s", src, name);
  CHECK(mf_pattern_read(path, p) == 0, "read %s: %s", path, mf_error_last()->msg);
  if (*p) CHECK(mf_model_create(*p, NULL, &m) == 0, "%s: model: %s", name, mf_error_last()->msg);
  return m;
}

int main(int argc, char **argv) {
  const char *src = argc > 1 ? argv[1] : ".";
  mf_pattern *p = NULL, *q = NULL;
  mf_model *m = model_of(src, "flap-sheet.xml", &p), *mek = model_of(src, "accordion4.xml", &q);
  if (m) {
    double k = NAN, rest = NAN, x = 0;
    CHECK(mf_model_n_creases(m) == 1, "the flap has one crease (%d)", mf_model_n_creases(m));
    CHECK(mf_model_crease_stiffness(m, 1, &k) == 0 && fabs(k / 4.180e-6 - 1) < 1e-3,
          "flap crease stiffness = L D / w = 4.180e-6 N m/rad: %.6g", k);
    CHECK(mf_model_crease_rest(m, 1, &rest) == 0 && rest == 0.0, "flap crease rests flat: %g rad", rest);
    CHECK(mf_model_crease_rest(m, 0, &x) == MF_ERR_USAGE && mf_model_crease_rest(m, 2, &x) == MF_ERR_USAGE,
          "crease 0 and 2 of 1 refused");
    printf("flap-sheet: k %.6g N m/rad (closed form 4.180e-6), rest %g rad\n", k, rest);
  }
  if (mek) {
    double k = NAN, rest = 0;
    CHECK(mf_model_crease_stiffness(mek, 1, &k) == 0 && k > 0, "MEK crease 1 stiffness %g N m/rad", k);
    CHECK(mf_model_crease_rest(mek, 1, &rest) == MF_ERR_USAGE, "the MEK's rest angle refused");
  }
  mf_model_destroy(&m);
  mf_model_destroy(&mek);
  mf_pattern_destroy(&p);
  mf_pattern_destroy(&q);
  return TEST_DONE();
}
