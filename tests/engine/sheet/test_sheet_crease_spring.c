/* The public crease-spring accessors of a bar-and-hinge sheet (mf_model_crease_stiffness,
 * mf_model_crease_rest), which the viewer's bending energy 1/2 k (rho - rho0)^2 uses:
 *  - patterns/flap-sheet.xml's one crease: k = L D / w = 4.180e-6 N m/rad, the closed form in the
 *    pattern's comment (given to 4 digits: its rounding is at most 1.2e-4 relative; asserted 1e-3);
 *    the rest angle 0 (the sheet engine's creases rest flat);
 *  - patterns/accordion4.xml in the MEK: k = E I / L of each bare-substrate crease (the closed form
 *    from the pattern's numbers; to rounding), resting straight;
 *  - crease numbers out of range are refused.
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
  if (mek) {   /* E I / L: E = 6 (C10 + C01) = 564 kPa (Mooney-Rivlin, small strain), I = w t^3 / 12
                  (15 x 3.18 mm), L = 9.53 mm (crease 2), the clamp's half crease 4.765 mm (crease 1) */
    double k1 = NAN, k2 = NAN, rest = NAN, x = 0, I = 0.015 * pow(3.18e-3, 3) / 12.0;
    double want2 = 6.0 * (63000.0 + 31000.0) * I / 9.53e-3, want1 = 6.0 * (63000.0 + 31000.0) * I / 4.765e-3;
    CHECK(mf_model_crease_stiffness(mek, 1, &k1) == 0 && fabs(k1 / want1 - 1) < 1e-12, "MEK crease 1 stiffness %.6g, E I / L %.6g", k1, want1);
    CHECK(mf_model_crease_stiffness(mek, 2, &k2) == 0 && fabs(k2 / want2 - 1) < 1e-12, "MEK crease 2 stiffness %.6g, E I / L %.6g", k2, want2);
    CHECK(mf_model_crease_rest(mek, 2, &rest) == 0 && rest == 0.0, "the MEK's creases rest straight: %g rad", rest);
    CHECK(mf_model_crease_rest(mek, 5, &x) == MF_ERR_USAGE, "crease 5 of the accordion's 4 refused");
    printf("accordion4 (MEK): k1 %.6g, k2 %.6g N m/rad (E I / L %.6g, %.6g), rest %g rad\n", k1, k2, want1, want2, rest);
  }
  mf_model_destroy(&m);
  mf_model_destroy(&mek);
  mf_pattern_destroy(&p);
  mf_pattern_destroy(&q);
  return TEST_DONE();
}
