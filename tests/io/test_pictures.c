/* Pictures that do not mislead: one colour rule for a magnetization direction in every picture,
 * the key it draws, and the marks of what acts (clamps, end supports, gravity, scale bars, the
 * |B| colour bar), checked from what each picture recorded (mf_plot_last_key, mf_plot_notes).
 * The PNGs are left in the output folder to be looked at.
 * Usage: test_pictures SOURCE_DIR OUT_DIR
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_engine.h"
#include "mf_fe_io.h"
#include "mf_io.h"
#include "mf_mesh.h"
#include "mf_mesh_io.h"
#include "mf_shape.h"
#include "mf_sheet_io.h"
#include "plot_util.h"
#include "test_util.h"

static double cdist(mf_rgb a, mf_rgb b) { return sqrt((a.r - b.r) * (a.r - b.r) + (a.g - b.g) * (a.g - b.g) + (a.b - b.b) * (a.b - b.b)); }

/* the colour rule: opposite directions far apart, every direction its own colour, the length
 * does not matter, no magnetization is the non-magnetic grey */
static void test_colour_rule(void) {
  double dmin_opp = INFINITY, dmin_any = INFINITY;
  for (int i = 0; i < 72; ++i) {
    double a = i * 5.0 * MF_PI / 180.0;
    mf_rgb c = mf_plot_mag_colour(cos(a), sin(a)), o = mf_plot_mag_colour(-cos(a), -sin(a));
    dmin_opp = fmin(dmin_opp, cdist(c, o));
    mf_rgb n = mf_plot_mag_colour(cos(a + 15 * MF_PI / 180), sin(a + 15 * MF_PI / 180));
    dmin_any = fmin(dmin_any, cdist(c, n));
    CHECK(cdist(c, mf_plot_mag_colour(3 * cos(a), 3 * sin(a))) < 1e-12, "the colour depends on the length at %d deg", 5 * i);
  }
  printf("colour rule: opposite directions at least %.3f apart, 15 deg apart at least %.3f (RGB distance)\n", dmin_opp,
         dmin_any);
  CHECK(dmin_opp > 0.35, "two opposite directions nearly share a colour (%.3f)", dmin_opp);
  CHECK(dmin_any > 0.03, "directions 15 deg apart share a colour (%.3f)", dmin_any);
  CHECK(cdist(mf_plot_mag_colour(0, 0), mf_plot_nonmagnetic()) < 1e-12, "no magnetization is not the non-magnetic grey");
  char buf[64];
  mf_plot_mag_label(buf, sizeof buf, -2, 0);
  CHECK(strcmp(buf, "M along \xE2\x88\x92x") == 0, "label of -x: %s", buf);
  mf_plot_mag_label(buf, sizeof buf, 1, -1);
  CHECK(strcmp(buf, "M at \xE2\x88\x92" "45\xC2\xB0") == 0, "label of (1, -1): %s", buf);
  double d[8] = {1, 0, 0, 0, 2, 0, -1, 0}, u[8];
  CHECK(mf_plot_mag_distinct(d, 4, u, 4) == 2 && u[0] == 1 && u[2] == -1, "distinct directions");
}

/* the key drawn lists exactly the directions of the pattern (two opposite ones: accordion) */
static void check_key(const char *what, int n_expected) {
  double k[16];
  int n = mf_plot_last_key(k, 8), plus = 0, minus = 0;
  for (int i = 0; i < n; ++i) { plus += k[2 * i] > 0.999; minus += k[2 * i] < -0.999; }
  printf("%s: key of %d directions, marks \"%s\"\n", what, n, mf_plot_notes());
  CHECK(n == n_expected && plus == 1 && minus == 1, "%s: key of %d directions (+x %d, -x %d), expected +x and -x", what, n,
        plus, minus);
}

static void check_note(const char *what, const char *mark, int want) {
  int has = strstr(mf_plot_notes(), mark) != NULL;
  CHECK(has == want, "%s: %s %s", what, mark, want ? "not drawn" : "drawn");
}

/* many-crease fold plot: 30 creases, the even ones mountains; mountains dashed, valleys solid, the
 * legend lists first and last among evenly spaced ones and says so */
static void test_many_folds(const char *out) {
  char names[31][24], png[4096];
  const char *ptr[31];
  mf_table *t = NULL;
  snprintf(names[0], sizeof names[0], "B_mT");
  ptr[0] = names[0];
  for (int k = 1; k <= 30; ++k) { snprintf(names[k], sizeof names[k], "fold%d_deg", k); ptr[k] = names[k]; }
  CHECK(mf_table_create(31, ptr, &t) == 0, "table");
  if (!t) return;
  for (int i = 0; i <= 10; ++i) {
    double row[31];
    row[0] = 5.0 * i;
    for (int k = 1; k <= 30; ++k) row[k] = (k % 2 ? 1.0 : -1.0) * i * (1.0 + 0.1 * k);
    mf_table_add_row(t, row, i + 2);
  }
  snprintf(png, sizeof png, "%s/pictures_folds30.png", out);
  mf_plot_notes_reset();
  CHECK(mf_plot_folds(t, NULL, "30 creases", png) == 0, "fold plot: %s", mf_error_last()->msg);
  const char *n = mf_plot_notes();
  int dashed_even = 1, solid_odd = 1, listed = 0;
  for (int k = 1; k <= 30; ++k) {
    char d[40], l[40];
    snprintf(d, sizeof d, "dashed fold %d,", k);
    snprintf(l, sizeof l, "legend fold %d,", k);
    char nn[4200];
    snprintf(nn, sizeof nn, "%s,", n);                         /* every entry ends with ',' */
    int has = strstr(nn, d) != NULL;
    if (k % 2 == 0 && !has) dashed_even = 0;
    if (k % 2 == 1 && has) solid_odd = 0;
    listed += strstr(nn, l) != NULL;
    if ((k == 1 || k == 30) && !strstr(nn, l)) CHECK(0, "fold %d not in the legend", k);
  }
  printf("30-crease fold plot: %d creases listed in the legend\n", listed);
  CHECK(dashed_even && solid_odd, "mountains (even creases) dashed, valleys solid: %s", n);
  CHECK(listed == 19, "%d creases listed, expected 19 of 30", listed);
  mf_table_destroy(&t);
}

int main(int argc, char **argv) {
  const char *src = argc > 1 ? argv[1] : ".", *out = argc > 2 ? argv[2] : ".";
  char path[4096], png[4096];
  mf_pattern *p = NULL, *p2 = NULL;
  mf_model *m = NULL, *ms = NULL;
  mf_result *r = NULL, *rs = NULL;
  mf_mesh *mesh = NULL;
  double *md = NULL;
  test_colour_rule();
  test_many_folds(out);
  snprintf(path, sizeof path, "%s/patterns/accordion4.xml", src);
  CHECK(mf_pattern_read(path, &p) == 0, "%s: %s", path, mf_error_last()->msg);
  if (!p) goto done;
  /* MEK shape: the key of the written directions; gravity acts on the accordion */
  {
    mf_model_options o;
    mf_model_options_default(&o);
    o.engine = MF_ENGINE_FE;
    o.fe_dof_density = 2.0;
    double B[2] = {0.0, 0.05};
    CHECK(mf_model_create(p, &o, &m) == 0 && mf_model_solve(m, B, 2, NULL, NULL, &r) == 0, "accordion FE: %s",
          mf_error_last()->msg);
    if (!r) goto done;
    int rows[2] = {0, 1};
    const mf_field *f = mf_pattern_field(p);
    snprintf(png, sizeof png, "%s/pictures_fe.png", out);
    mf_plot_notes_reset();
    CHECK(mf_plot_fe_rows(m, r, rows, 2, f->direction, NULL, NULL, "accordion", png) == 0, "FE picture: %s",
          mf_error_last()->msg);
    check_key("FE picture", 2);
    check_note("FE picture", "clamp", 1);
    check_note("FE picture", "gravity", 1);
    check_note("FE picture", "scale bar", 1);
  }
  /* MEK shapes: the key, the clamp, gravity, the scale bar; accordion2's end support too */
  for (int pass = 0; pass < 2; ++pass) {
    mf_pattern *pp = NULL;
    mf_model *mm = NULL;
    mf_result *rr = NULL;
    mf_shape sh[2];
    memset(sh, 0, sizeof sh);
    snprintf(path, sizeof path, "%s/patterns/%s.xml", src, pass ? "accordion2" : "accordion4");
    mf_model_options o;
    mf_model_options_default(&o);
    double B[2] = {0.0, 0.045};
    CHECK(mf_pattern_read(path, &pp) == 0 && mf_model_create(pp, &o, &mm) == 0 &&
          mf_model_solve(mm, B, 2, NULL, NULL, &rr) == 0 && mf_model_shape(mm, rr, 0, &sh[0]) == 0 &&
          mf_model_shape(mm, rr, 1, &sh[1]) == 0, "%s MEK: %s", path, mf_error_last()->msg);
    snprintf(png, sizeof png, "%s/pictures_mek%d.png", out, pass + 1);
    mf_plot_notes_reset();
    CHECK(rr && mf_plot_shapes(sh, 2, pass ? "accordion2" : "accordion4", png) == 0, "MEK picture: %s", mf_error_last()->msg);
    check_key(pass ? "MEK accordion2" : "MEK accordion4", 2);
    check_note("MEK picture", "clamp", 1);
    check_note("MEK picture", "gravity", 1);
    check_note("MEK picture", "scale bar", 1);
    check_note("MEK picture", "end support", pass);
    mf_shape_free(&sh[0]);
    mf_shape_free(&sh[1]);
    mf_result_destroy(&rr);
    mf_model_destroy(&mm);
    mf_pattern_destroy(&pp);
  }
  /* mesh picture: regions by their written direction */
  {
    mf_mesh_options mo;
    mf_mesh_options_default(&mo);
    mo.dof_density = 2.0;
    int nmd = 0;
    CHECK(mf_mesh_build(p, &mo, &mesh, NULL) == 0, "mesh: %s", mf_error_last()->msg);
    CHECK(mf_pattern_mag_dirs(p, &md, &nmd) == 0 && nmd == 5, "directions: %d", nmd);
    if (!mesh || !md) goto done;
    CHECK(md[0] == 0 && md[1] == 0 && md[2] == 1 && md[4] == -1 && md[6] == 1 && md[8] == -1,
          "written directions of accordion4: substrate (%g %g), patches %g %g %g %g", md[0], md[1], md[2], md[4], md[6], md[8]);
    snprintf(png, sizeof png, "%s/pictures_mesh.png", out);
    mf_plot_notes_reset();
    CHECK(mf_mesh_plot(mesh, md, nmd, 0, "accordion mesh", png) == 0, "mesh picture: %s", mf_error_last()->msg);
    check_key("mesh picture", 2);
    check_note("mesh picture", "clamp", 1);
    check_note("mesh picture", "end support", 0);                /* accordion4's end is free */
  }
  /* MSS picture: the key, a colour bar of |B|, clamps at both ends of accordion2, scale bars */
  {
    snprintf(path, sizeof path, "%s/patterns/accordion2.xml", src);
    CHECK(mf_pattern_read(path, &p2) == 0, "%s: %s", path, mf_error_last()->msg);
    if (!p2) goto done;
    mf_model_options o;
    mf_model_options_default(&o);
    o.engine = MF_ENGINE_FE;
    o.fe_method = MF_FE_MSS;
    o.fe_dof_density = 1.0;
    double B[2] = {0.0, 0.045};
    CHECK(mf_model_create(p2, &o, &ms) == 0 && mf_model_solve(ms, B, 2, NULL, NULL, &rs) == 0, "accordion2 MSS: %s",
          mf_error_last()->msg);
    if (!rs) goto done;
    int rows[2] = {0, 1};
    snprintf(png, sizeof png, "%s/pictures_mss.png", out);
    mf_plot_notes_reset();
    CHECK(mf_plot_mss_rows(ms, rs, rows, 2, "accordion2", png) == 0, "MSS picture: %s", mf_error_last()->msg);
    check_key("MSS picture", 2);
    check_note("MSS picture", "colour bar", 1);
    check_note("MSS picture", "clamp", 1);
    check_note("MSS picture", "scale bar", 1);
  }
  /* sheet picture: four directions of the Miura sheet, the fixed face */
  {
    mf_pattern *ps = NULL;
    mf_model *mm = NULL;
    mf_result *rr = NULL;
    double *xyz = NULL;
    snprintf(path, sizeof path, "%s/patterns/miura-sheet.xml", src);
    mf_model_options o;
    mf_model_options_default(&o);
    double B[1] = {0.05};
    CHECK(mf_pattern_read(path, &ps) == 0 && mf_model_create(ps, &o, &mm) == 0 &&
          mf_model_solve(mm, B, 1, NULL, NULL, &rr) == 0, "miura: %s", mf_error_last()->msg);
    if (rr) {
      xyz = calloc(3 * (size_t)mf_model_sheet_n_vertices(mm), sizeof *xyz);
      CHECK(mf_model_sheet_coords(mm, rr, 0, xyz) == 0, "miura coords: %s", mf_error_last()->msg);
      const double *st[1] = {xyz};
      snprintf(png, sizeof png, "%s/pictures_sheet.png", out);
      mf_plot_notes_reset();
      CHECK(mf_plot_sheet(mf_model_sheet(mm), st, B, 1, mf_pattern_field(ps)->direction3, "miura", png) == 0,
            "sheet picture: %s", mf_error_last()->msg);
      double k[16];
      int nk = mf_plot_last_key(k, 8);
      printf("sheet picture: key of %d directions, marks \"%s\"\n", nk, mf_plot_notes());
      CHECK(nk == 4, "sheet picture: key of %d directions, expected the Miura's 4", nk);
      check_note("sheet picture", "fixed face", 1);
      check_note("sheet picture", "scale bar", 1);
      check_note("sheet picture", "gravity", 0);
      double g3[3] = {9.81, 0, 0};
      mf_plot_notes_reset();
      CHECK(mf_plot_sheet_g(mf_model_sheet(mm), st, B, 1, mf_pattern_field(ps)->direction3, g3, "miura", png) == 0,
            "sheet picture: %s", mf_error_last()->msg);
      check_note("sheet picture with gravity", "gravity", 1);
    }
    free(xyz);
    mf_result_destroy(&rr);
    mf_model_destroy(&mm);
    mf_pattern_destroy(&ps);
  }
  /* arc-length path of the snapping flap: the unstable branch dotted, the two limit points ringed */
  {
    mf_pattern *ps = NULL;
    mf_model *mm = NULL;
    mf_result *rr = NULL;
    mf_table *tt = NULL;
    snprintf(path, sizeof path, "%s/tests/engine/sheet/data/snap-fold.xml", src);
    mf_model_options o;
    mf_model_options_default(&o);
    o.arc_length = 1;
    double B[2] = {0.0, 0.003};
    CHECK(mf_pattern_read(path, &ps) == 0 && mf_model_create(ps, &o, &mm) == 0 &&
          mf_model_solve(mm, B, 2, NULL, NULL, &rr) == 0 && mf_result_to_table(rr, &tt) == 0, "snap-fold arc: %s",
          mf_error_last()->msg);
    if (tt) {
      int nu = 0;
      for (int i = 0; i < rr->n_rows; ++i) nu += rr->n_negative[i] > 0;
      snprintf(png, sizeof png, "%s/pictures_arc.png", out);
      mf_plot_notes_reset();
      CHECK(mf_plot_folds_path(tt, NULL, rr->n_negative, "snap fold", png) == 0, "arc plot: %s", mf_error_last()->msg);
      printf("arc-length plot: %d rows, %d unstable; marks \"%s\"\n", rr->n_rows, nu, mf_plot_notes());
      check_note("arc-length plot", "unstable branch", 1);
      check_note("arc-length plot", "limit point", 1);
      mf_plot_notes_reset();
      CHECK(mf_plot_folds(tt, NULL, "snap fold", png) == 0, "arc plot: %s", mf_error_last()->msg);
      check_note("fold plot without stability", "unstable branch", 0);
    }
    mf_table_destroy(&tt);
    mf_result_destroy(&rr);
    mf_model_destroy(&mm);
    mf_pattern_destroy(&ps);
  }
done:
  mf_free(md);
  mf_mesh_destroy(&mesh);
  mf_result_destroy(&r);
  mf_result_destroy(&rs);
  mf_model_destroy(&m);
  mf_model_destroy(&ms);
  mf_pattern_destroy(&p);
  mf_pattern_destroy(&p2);
  return TEST_DONE();
}
