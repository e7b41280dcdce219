/* The effect catalog as the one source of effect names and bounds:
 *   - every identifier has its entry, names resolve back to them;
 *   - the one parser of NAME[:LOC][.PARAM][=V[,V]] on good and bad input;
 *   - the RelaxNG schema lists exactly the catalog's effects, located ones as NAME:[1-9][0-9]*;
 *   - a value outside an effect's physical range is refused the same way by every engine
 *     (MEK, FE, sheet), from a pattern and from set_param.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_effects.h"
#include "mf_engine.h"
#include "mf_io.h"
#include "test_util.h"

static void test_entries(void) {
  const mf_effect_info *cat;
  int n;
  mf_effect_catalog(&cat, &n);
  CHECK(n == MF_N_EFFECTS, "catalog has %d entries, %d identifiers", n, MF_N_EFFECTS);
  for (int i = 0; i < n; ++i) {
    CHECK(cat[i].id == (mf_effect_id)i && cat[i].name != NULL, "entry %d: id %d", i, (int)cat[i].id);
    if (!cat[i].name) continue;
    CHECK(mf_effect_find(cat[i].name) == &cat[i], "find(%s)", cat[i].name);
    CHECK(cat[i].n_params >= 1 && cat[i].n_params <= 2 && cat[i].physics && cat[i].physics[0], "%s: params, physics",
          cat[i].name);
    for (int k = 0; k < cat[i].n_params; ++k) {
      CHECK(cat[i].lo[k] < cat[i].hi[k], "%s.%s: bounds", cat[i].name, cat[i].param[k]);
      CHECK(mf_effect_in_bounds(&cat[i], k, cat[i].start[k]) || k > 0, "%s: start within bounds", cat[i].name);
    }
  }
  CHECK(mf_effect_find("no-such-effect") == NULL && mf_effect_get(MF_N_EFFECTS) == NULL, "unknown names and ids");
}

static mf_effect_parse_status parse(const char *s, unsigned flags, mf_effect_ref *r) {
  return mf_effect_parse(s, strlen(s), flags, r);
}

static void test_parser(void) {
  mf_effect_ref r;
  unsigned all = MF_EFFECT_ALLOW_PARAM | MF_EFFECT_ALLOW_VALUE;
  CHECK(parse("crease-stiffness:3=1.5", all, &r) == MF_EFFECT_PARSE_OK && r.info->id == MF_EFFECT_CREASE_STIFFNESS &&
            r.location == 3 && r.n_values == 1 && r.values[0] == 1.5,
        "crease-stiffness:3=1.5");
  CHECK(parse("gravity.angle", all, &r) == MF_EFFECT_PARSE_OK && r.param == 1 && r.has_param && r.n_values == 0,
        "gravity.angle");
  CHECK(parse("gravity=9.81,45", all, &r) == MF_EFFECT_PARSE_OK && r.n_values == 2 && r.values[1] == 45.0, "gravity=g,a");
  CHECK(parse("patch-magnetization:12.factor", all, &r) == MF_EFFECT_PARSE_OK && r.location == 12 && r.param == 0,
        "patch-magnetization:12.factor");
  CHECK(parse("crease-stiffness", all, &r) == MF_EFFECT_PARSE_NEEDS_LOC, "a located effect needs its location");
  CHECK(parse("crease-stiffness:0", all, &r) == MF_EFFECT_PARSE_BAD_LOC, "location 0");
  CHECK(parse("crease-stiffness:03", all, &r) == MF_EFFECT_PARSE_BAD_LOC, "leading zero");
  CHECK(parse("crease-stiffness:+3", all, &r) == MF_EFFECT_PARSE_BAD_LOC, "sign");
  CHECK(parse("gravity:2", all, &r) == MF_EFFECT_PARSE_NO_LOC, "gravity has no location");
  CHECK(parse("gravity.x", all, &r) == MF_EFFECT_PARSE_BAD_PARAM, "no parameter x");
  CHECK(parse("gravity.g", 0, &r) == MF_EFFECT_PARSE_BAD_PARAM, ".PARAM not allowed");
  CHECK(parse("gravity=1,2,3", all, &r) == MF_EFFECT_PARSE_BAD_VALUE, "three values");
  CHECK(parse("self-field=1,2", all, &r) == MF_EFFECT_PARSE_BAD_VALUE, "more values than parameters");
  CHECK(parse("gravity=nan", all, &r) == MF_EFFECT_PARSE_BAD_VALUE, "not finite");
  CHECK(parse("gravity=1,", all, &r) == MF_EFFECT_PARSE_BAD_VALUE, "trailing comma");
  CHECK(parse("gravity", MF_EFFECT_NEED_VALUE, &r) == MF_EFFECT_PARSE_NO_VALUE, "value required");
  CHECK(parse("gravit", all, &r) == MF_EFFECT_PARSE_UNKNOWN && r.info == NULL, "unknown");
  CHECK(parse("", all, &r) == MF_EFFECT_PARSE_EMPTY, "empty");
  double lo, hi;
  CHECK(mf_param_bounds("crease-stiffness:2", &lo, &hi) == 0 && lo == 0.001 && hi == 100.0, "bounds of crease-stiffness");
  CHECK(mf_param_bounds("gravity.angle", &lo, &hi) == 0 && lo == -360.0 && hi == 360.0, "bounds of gravity.angle");
  CHECK(mf_param_bounds("E", &lo, &hi) == 0 && lo == 0.0 && isinf(hi), "bounds of E");
  CHECK(mf_param_bounds("crease-stiffness", &lo, &hi) == MF_ERR_INPUT, "bounds need the location");
}

/* the schema's <define name="effect">: <value>NAME</value> and NAME:[1-9][0-9]* patterns */
static void test_schema(void) {
  char path[4096], *text = NULL;
  snprintf(path, sizeof path, "%s/io/schema/pattern-v1.rng", MF_SOURCE_DIR);
  FILE *f = fopen(path, "rb");
  CHECK(f != NULL, "open %s", path);
  if (!f) return;
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  text = calloc((size_t)len + 1, 1);
  CHECK(text && fread(text, 1, (size_t)len, f) == (size_t)len, "read the schema");
  fclose(f);
  const char *at = strstr(text, "<define name=\"effect\">");
  const char *end = at ? strstr(at, "</define>") : NULL;
  CHECK(at && end, "the schema defines \"effect\"");
  int seen[MF_N_EFFECTS] = {0}, n_names = 0;
  for (const char *c = at; c && c < end; ++c) {
    char name[64];
    int located = 0;
    if (strncmp(c, "<value>", 7) == 0 && sscanf(c + 7, "%63[^<]", name) == 1) located = 0;
    else if (strncmp(c, "\"pattern\">", 10) == 0 && sscanf(c + 10, "%63[^:]", name) == 1) located = 1;
    else continue;
    n_names++;
    const mf_effect_info *info = mf_effect_find(name);
    CHECK(info != NULL, "schema effect \"%s\" is in the catalog", name);
    if (!info) continue;
    CHECK((info->located != MF_LOC_NONE) == located, "schema: %s %s a location", name, located ? "takes" : "takes no");
    seen[info->id]++;
  }
  for (int i = 0; i < MF_N_EFFECTS; ++i)
    CHECK(seen[i] == 1, "catalog effect %s appears %d times in the schema", mf_effect_get((mf_effect_id)i)->name, seen[i]);
  CHECK(n_names == MF_N_EFFECTS, "the schema names %d effects, the catalog %d", n_names, MF_N_EFFECTS);
  free(text);
}

/* an engine refuses crease-stiffness:1 = 0.0005 (below the catalog's 0.001) in a pattern and by set_param */
static void refuse_out_of_range(const char *file, mf_engine_kind engine, const char *what) {
  char path[4096];
  snprintf(path, sizeof path, "%s/patterns/%s", MF_SOURCE_DIR, file);
  mf_pattern *p = NULL, *q = NULL;
  mf_model *m = NULL;
  mf_model_options o;
  mf_model_options_default(&o);
  o.engine = engine;
  o.fe_dof_density = 0.5;
  if (mf_pattern_read(path, &p)) { CHECK(0, "%s: read: %s", what, mf_error_last()->msg); return; }
  mf_effect e;
  memset(&e, 0, sizeof e);
  snprintf(e.name, sizeof e.name, "%s", mf_effect_get(MF_EFFECT_CREASE_STIFFNESS)->name);
  e.location = 1;
  e.params[0] = 0.0005;
  e.n_params = 1;
  e.line = 7;
  mf_pattern_clone(p, &q);
  mf_pattern_add_effect(q, &e);
  int rc = mf_model_create(q, &o, &m);
  const char *expect = ":7: <effect name=\"crease-stiffness\"> factor = 0.0005 lies outside its physical range [0.001, 100]";
  CHECK(rc == MF_ERR_INPUT && strstr(mf_error_last()->msg, expect), "%s: <effect> 0.0005 refused: rc %d, %s", what, rc,
        mf_error_last()->msg);
  mf_model_destroy(&m);
  rc = mf_model_create(p, &o, &m);
  CHECK(rc == 0, "%s: create: %s", what, mf_error_last()->msg);
  if (!rc) {
    rc = mf_model_set_param(m, "crease-stiffness:1", 0.0005);
    CHECK(rc == MF_ERR_INPUT && strstr(mf_error_last()->msg, "parameter crease-stiffness:1 = 0.0005 lies outside [0.001, 100]"),
          "%s: set_param 0.0005 refused: %s", what, mf_error_last()->msg);
    double v = 0;
    CHECK(mf_model_set_param(m, "crease-stiffness:1", 0.02) == 0 && mf_model_get_param(m, "crease-stiffness:1", &v) == 0 &&
              v == 0.02,
          "%s: 0.02 accepted and read back (%g)", what, v);
    int nc = mf_model_n_creases(m);
    char name[64];
    snprintf(name, sizeof name, "crease-stiffness:%d", nc + 1);
    CHECK(mf_model_set_param(m, name, 1.0) == MF_ERR_INPUT, "%s: crease %d of %d refused", what, nc + 1, nc);
  }
  mf_model_destroy(&m);
  mf_pattern_destroy(&q);
  mf_pattern_destroy(&p);
}

int main(void) {
  test_entries();
  test_parser();
  test_schema();
  refuse_out_of_range("accordion4.xml", MF_ENGINE_MEK, "MEK");
  refuse_out_of_range("accordion4.xml", MF_ENGINE_FE, "FE");
  refuse_out_of_range("accordion4-sheet.xml", MF_ENGINE_MEK, "sheet");
  return TEST_DONE();
}
