/* Pattern XML: the bad-file corpus with exact messages, SI values of good files, round
 * trips, the input size limit, silence of libxml2, allocation-failure injection.
 * Usage: test_pattern_xml SRC_DIR SCRATCH_DIR   (SRC_DIR = tests/io/xml, run from there)
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/relaxng.h>

#include "mf_io.h"

static int n_pass, n_fail;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void check(int ok, const char *fmt, ...) {
  if (ok) { n_pass++; return; }
  n_fail++;
  va_list ap;
  va_start(ap, fmt);
  fputs("FAIL: ", stdout);
  vprintf(fmt, ap);
  fputc('\n', stdout);
  va_end(ap);
}

static int close_rel(double a, double b, double rtol) {
  if (a == b) return 1;
  return fabs(a - b) <= rtol * fmax(fabs(a), fabs(b));
}

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap + 1);
  size_t got;
  while ((got = fread(buf + n, 1, cap - n, f)) > 0) {
    n += got;
    if (n == cap) { cap *= 2; buf = realloc(buf, cap + 1); }
  }
  fclose(f);
  buf[n] = '\0';
  if (len) *len = n;
  return buf;
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* sorted names of `dir` ending in `ext`; *n the count; free with free_names */
static char **list_dir(const char *dir, const char *ext, int *n) {
  DIR *d = opendir(dir);
  char **names = NULL;
  *n = 0;
  if (!d) return NULL;
  struct dirent *e;
  size_t le = strlen(ext);
  while ((e = readdir(d))) {
    size_t l = strlen(e->d_name);
    if (l <= le || strcmp(e->d_name + l - le, ext) != 0) continue;
    names = realloc(names, (size_t)(*n + 1) * sizeof *names);
    names[(*n)++] = strdup(e->d_name);
  }
  closedir(d);
  if (*n) qsort(names, (size_t)*n, sizeof *names, cmp_str);
  return names;
}

static void free_names(char **names, int n) {
  for (int i = 0; i < n; ++i) free(names[i]);
  free(names);
}

static void quiet_structured(void *ctx, xmlErrorPtr e) { (void)ctx; (void)e; }

/* 1 when the document at path is valid against the embedded schema, 0 when not, -1 when
 * it is not well-formed (or refused before: DOCTYPE) */
static int schema_valid(const char *path) {
  size_t len = 0;
  char *buf = slurp(path, &len);
  if (!buf || len == 0 || strstr(buf, "<!DOCTYPE")) { free(buf); return -1; }
  xmlDocPtr doc = xmlReadMemory(buf, (int)len, NULL, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
  free(buf);
  if (!doc) return -1;
  const char *s = mf_pattern_schema();
  xmlRelaxNGParserCtxtPtr pc = xmlRelaxNGNewMemParserCtxt(s, (int)strlen(s));
  xmlRelaxNGPtr schema = xmlRelaxNGParse(pc);
  xmlRelaxNGValidCtxtPtr vc = xmlRelaxNGNewValidCtxt(schema);
  xmlRelaxNGSetValidStructuredErrors(vc, quiet_structured, NULL);
  int ok = xmlRelaxNGValidateDoc(vc, doc) == 0;
  xmlRelaxNGFreeValidCtxt(vc);
  xmlRelaxNGFree(schema);
  xmlRelaxNGFreeParserCtxt(pc);
  xmlFreeDoc(doc);
  return ok;
}


/* expect mf_pattern_read(path) to fail with `code` and exactly `msg`; no leak */
static void expect_error(const char *path, int code, const char *msg) {
  mf_pattern *p = NULL;
  long live = mf_alloc_live();
  int e = mf_pattern_read(path, &p);
  const mf_error *er = mf_error_last();
  check(e == code && strcmp(er->msg, msg) == 0, "%s:\n   expected %s \"%s\"\n   got      %s \"%s\"", path,
        mf_error_name(code), msg, mf_error_name(e), e ? er->msg : "");
  check(p == NULL, "%s: *out must stay NULL on failure", path);
  mf_pattern_destroy(&p);
  check(mf_alloc_live() == live, "%s: %ld blocks leaked on the error path", path, mf_alloc_live() - live);
}

/* ---- (a) the bad corpus ---- */

static int test_bad_corpus(void) {
  int n = 0, nx = 0;
  char **names = list_dir("bad", ".xml", &n);
  char **exps = list_dir("bad", ".expected", &nx);
  check(n >= 25, "the bad corpus has %d files; at least 25 wanted", n);
  check(n == nx, "bad/: %d .xml files but %d .expected files", n, nx);
  for (int i = 0; i < n; ++i) {
    char path[512], epath[512];
    snprintf(path, sizeof path, "bad/%s", names[i]);
    snprintf(epath, sizeof epath, "bad/%.*s.expected", (int)(strlen(names[i]) - 4), names[i]);
    char *exp = slurp(epath, NULL);
    if (!exp) { check(0, "%s: no %s", path, epath); continue; }
    /* line 1: "<code> <message>"; line 2: "schema valid|invalid|not-parsed" */
    char *nl = strchr(exp, '\n');
    char empty[1] = "";
    char *line2 = nl ? nl + 1 : empty;
    if (nl) *nl = '\0';
    char *sp = strchr(exp, ' ');
    if (!sp) { check(0, "%s: malformed", epath); free(exp); continue; }
    *sp = '\0';
    int code = strcmp(exp, "io") == 0 ? MF_ERR_IO : MF_ERR_INPUT;
    expect_error(path, code, sp + 1);
    char *nl2 = strchr(line2, '\n');
    if (nl2) *nl2 = '\0';
    int sv = schema_valid(path);
    const char *got = sv == 1 ? "schema valid" : sv == 0 ? "schema invalid" : "schema not-parsed";
    check(strcmp(line2, got) == 0, "%s: schema verdict: expected \"%s\", got \"%s\"", path, line2, got);
    free(exp);
  }
  free_names(names, n);
  free_names(exps, nx);
  return n;
}

/* the size limit, a missing file, a directory: messages made here because they name
 * paths of the scratch directory */
static void test_generated(const char *scratch) {
  char path[1200], msg[1600];
  /* one byte over the limit */
  snprintf(path, sizeof path, "%s/too-large.xml", scratch);
  FILE *f = fopen(path, "wb");
  const char *head = "<?xml version=\"1.0\"?>\n<pattern version=\"1\"><!--";
  fputs(head, f);
  for (long i = (long)strlen(head); i < MF_MAX_INPUT_BYTES + 1 - 14; ++i) fputc('x', f);
  fputs("--></pattern>\n", f);
  fclose(f);
  struct stat st;
  stat(path, &st);
  check(st.st_size == MF_MAX_INPUT_BYTES + 1, "too-large.xml has %ld bytes", (long)st.st_size);
  snprintf(msg, sizeof msg, "%s: larger than the limit of %ld bytes for a pattern file", path, (long)MF_MAX_INPUT_BYTES);
  expect_error(path, MF_ERR_INPUT, msg);

  /* exactly at the limit: accepted by size (then judged on content) */
  const char *good = "<?xml version=\"1.0\"?>\n"
                     "<pattern version=\"1\"><material id=\"m\" model=\"neo-hookean\" E=\"1e6\"/>"
                     "<strip length=\"10\" thickness=\"1\" width=\"1\" material=\"m\"><clamp at=\"start\"/></strip><!--";
  snprintf(path, sizeof path, "%s/at-limit.xml", scratch);
  f = fopen(path, "wb");
  fputs(good, f);
  long k = (long)strlen(good);
  static const char pad[] = "-->\n<!-- padding padding padding padding padding padding padding padding padding padding  ";
  for (; k + (long)strlen(pad) < MF_MAX_INPUT_BYTES - 14; k += (long)strlen(pad)) fputs(pad, f);
  for (; k < MF_MAX_INPUT_BYTES - 14; ++k) fputc('x', f);
  fputs("--></pattern>\n", f);
  fclose(f);
  stat(path, &st);
  check(st.st_size == MF_MAX_INPUT_BYTES, "at-limit.xml has %ld bytes", (long)st.st_size);
  mf_pattern *p = NULL;
  int e = mf_pattern_read(path, &p);
  check(e == 0, "a file of exactly MF_MAX_INPUT_BYTES must be read: %s", e ? mf_error_last()->msg : "");
  mf_pattern_destroy(&p);
  remove(path);
  snprintf(path, sizeof path, "%s/too-large.xml", scratch);
  remove(path);

  /* the memory reader checks the length before touching the buffer */
  static const char tiny[] = "<pattern/>";
  e = mf_pattern_read_memory(tiny, (size_t)MF_MAX_INPUT_BYTES + 1, "big.xml", &p);
  snprintf(msg, sizeof msg, "big.xml: larger than the limit of %ld bytes for a pattern file", (long)MF_MAX_INPUT_BYTES);
  check(e == MF_ERR_INPUT && strcmp(mf_error_last()->msg, msg) == 0, "memory size limit: %s", mf_error_last()->msg);

  expect_error("bad/no-such-file.xml", MF_ERR_IO, "bad/no-such-file.xml: cannot open: No such file or directory");
  expect_error(scratch, MF_ERR_IO, (snprintf(msg, sizeof msg, "%s: cannot read: Is a directory", scratch), msg));
}

/* ---- (b) good files: SI values ---- */

#define REL 1e-12

static mf_pattern *read_ok(const char *path) {
  mf_pattern *p = NULL;
  int e = mf_pattern_read(path, &p);
  check(e == 0, "%s must read: %s", path, e ? mf_error_last()->msg : "");
  return p;
}

static void test_good_values(void) {
  mf_pattern *p = read_ok("good/full.xml");
  if (p) {
    double mpu;
    check(strcmp(mf_pattern_units(p, &mpu), "mm") == 0 && mpu == 1e-3, "full: units");
    check(strcmp(mf_pattern_name(p), "full & \"quoted\"") == 0, "full: name \"%s\"", mf_pattern_name(p));
    check(strcmp(mf_pattern_source(p), "good/full.xml") == 0, "full: source \"%s\"", mf_pattern_source(p));
    check(mf_pattern_n_materials(p) == 3, "full: 3 materials");
    const mf_material *m = mf_pattern_material(p, 0);
    check(m->model == MF_MAT_MOONEY_RIVLIN && m->C10 == 63000 && m->C01 == 31000 && m->K == 2.5e9 && m->density == 1050 &&
              m->remanence == 0 && m->line == 4, "full: pdms");
    m = mf_pattern_material(p, 1);
    check(m->model == MF_MAT_NEO_HOOKEAN && m->E == 1450000 && m->nu == 0.45 && m->remanence == 35000 && m->line == 5,
          "full: mae");
    m = mf_pattern_material(p, 2);
    check(m->model == MF_MAT_LINEAR_ELASTIC && m->E == 69000 && m->nu == 0.49 && m->remanence == 60000,
          "full: ecoflex nu default 0.49 (got %g)", m->nu);
    const mf_strip *s = mf_pattern_strip(p);
    check(s && close_rel(s->length, 0.119, REL) && close_rel(s->thickness, 3.18e-3, REL) && close_rel(s->width, 0.015, REL) &&
              s->material == 0 && s->magnetization[0] == 0 && s->magnetization[1] == 0 && s->line == 7, "full: strip");
    const mf_supports *sup = mf_pattern_supports(p);
    check(sup->clamp_start && sup->clamp_end && sup->line_clamp_start == 8 && sup->line_clamp_end == 9, "full: clamps");
    check(sup->displace && sup->displace_has[0] && sup->displace_has[1] && close_rel(sup->displace_value[0], -2.5e-3, REL) &&
              close_rel(sup->displace_value[1], 1.25e-3, REL) && sup->line_displace == 10, "full: displace");
    check(sup->measure && sup->measure_component == 1 && sup->line_measure == 11, "full: measure");
    check(mf_pattern_n_patches(p) == 3, "full: 3 patches");
    const mf_patch *q = mf_pattern_patch(p, 0); /* sorted by at */
    check(close_rel(q->at, 4.765e-3, REL) && close_rel(q->length, 20.3e-3, REL) && q->face == MF_FACE_TOP && q->material == 1 &&
              close_rel(q->magnetization[0], 0.6, REL) && close_rel(q->magnetization[1], 0.8, REL) && q->line == 13,
          "full: patch 1 (sorted; magnetization 3 4 -> 0.6 0.8)");
    q = mf_pattern_patch(p, 1);
    check(close_rel(q->at, 34.595e-3, REL) && q->face == MF_FACE_BOTTOM && q->material == 2 && q->magnetization[0] == -1 &&
              q->magnetization[1] == 0 && q->line == 12, "full: patch 2");
    q = mf_pattern_patch(p, 2);
    check(close_rel(q->thickness, 1.5e-3, REL) && q->face == MF_FACE_TOP && close_rel(q->magnetization[0], sqrt(0.5), REL) &&
              close_rel(q->magnetization[1], sqrt(0.5), REL), "full: patch 3 (face default top)");
    check(mf_pattern_n_crease_labels(p) == 4, "full: 4 crease labels");
    const mf_crease_label *c = mf_pattern_find_crease_label(p, 1);
    check(c && c->assignment == MF_ASSIGN_VALLEY && close_rel(c->target, MF_PI / 2, REL) && c->line == 15, "full: crease 1");
    c = mf_pattern_find_crease_label(p, 2);
    check(c && c->assignment == MF_ASSIGN_MOUNTAIN && isnan(c->target), "full: crease 2 target NaN");
    c = mf_pattern_find_crease_label(p, 3);
    check(c && c->assignment == MF_ASSIGN_NONE && close_rel(c->target, -45.5 * MF_PI / 180, REL) &&
              close_rel(c->target_field, 0.12, REL), "full: crease 3 (its target for 120 mT)");
    c = mf_pattern_find_crease_label(p, 4);
    check(c && c->assignment == MF_ASSIGN_FLAT, "full: crease 4");
    const mf_field *fd = mf_pattern_field(p);
    check(fd->direction[0] == 0 && fd->direction[1] == 1 && fd->n_values == 21 && fd->line == 20, "full: field");
    if (fd->n_values == 21)
      check(fd->values[0] == 0 && close_rel(fd->values[1], 0.01, REL) && close_rel(fd->values[20], 0.2, REL),
            "full: field values in T");
    double g[2];
    int gl = 0;
    check(mf_pattern_gravity(p, g, &gl) == 1 && g[0] == 9.81 && g[1] == 0 && gl == 21, "full: gravity");
    check(mf_pattern_n_effects(p) == 9, "full: 9 effects");
    const mf_effect *e = mf_pattern_effect(p, 0);
    check(strcmp(e->name, "gravity") == 0 && e->n_params == 0 && e->location == 0 && e->line == 23, "full: effect gravity");
    e = mf_pattern_effect(p, 7);
    check(strcmp(e->name, "crease-stiffness") == 0 && e->location == 2 && e->n_params == 1 && e->params[0] == 1.5,
          "full: crease-stiffness:2");
    e = mf_pattern_effect(p, 8);
    check(strcmp(e->name, "patch-magnetization") == 0 && e->location == 3 && e->n_params == 4 && e->params[3] == 0.3,
          "full: patch-magnetization:3");
    e = mf_pattern_effect(p, 3);
    check(strcmp(e->name, "particle-rotation") == 0 && e->params[0] == 1e5, "full: particle-rotation");
  }
  mf_pattern_destroy(&p);

  p = read_ok("good/units-m.xml");
  if (p) {
    const mf_strip *s = mf_pattern_strip(p);
    const mf_patch *q = mf_pattern_patch(p, 0);
    const mf_field *fd = mf_pattern_field(p);
    check(s->length == 0.05 && s->thickness == 0.001 && q->at == 0.01 && q->length == 0.015, "units m: lengths unscaled");
    check(q->magnetization[0] == 0 && q->magnetization[1] == -1, "units m: magnetization");
    check(close_rel(fd->direction[0], sqrt(0.5), REL) && close_rel(fd->direction[1], sqrt(0.5), REL), "units m: direction");
    check(fd->n_values == 4 && fd->values[0] == 0 && close_rel(fd->values[1], 0.0125, REL) && close_rel(fd->values[2], -0.025, REL) &&
              close_rel(fd->values[3], 0.05, REL), "units m: values in T");
    check(mf_pattern_material(p, 0)->nu == 0.49, "units m: nu default");
  }
  mf_pattern_destroy(&p);

  p = read_ok("good/units-um.xml");
  if (p) {
    const mf_strip *s = mf_pattern_strip(p);
    const mf_field *fd = mf_pattern_field(p);
    check(close_rel(s->length, 5e-3, REL) && close_rel(s->thickness, 1e-4, REL) && close_rel(s->width, 5e-4, REL), "units um");
    check(close_rel(mf_pattern_patch(p, 1)->at, 3e-3, REL) && mf_pattern_patch(p, 1)->face == MF_FACE_BOTTOM, "units um: patch");
    check(fd->n_values == 11 && fd->values[10] == 1e-3 && close_rel(fd->values[3], 3e-4, REL),
          "units um: sweep 0 1 0.1 gives 11 values ending at exactly 1 mT (n=%d)", fd->n_values);
    check(mf_pattern_material(p, 1)->C01 == 0 && mf_pattern_material(p, 1)->C10 == 1e5, "units um: mooney-rivlin C01=0");
  }
  mf_pattern_destroy(&p);

  p = read_ok("good/units-cm.xml");
  if (p) {
    const mf_field *fd = mf_pattern_field(p);
    check(close_rel(mf_pattern_strip(p)->length, 0.1, REL) && close_rel(mf_pattern_patch(p, 0)->at, 0.01, REL), "units cm");
    check(fd->n_values == 5 && close_rel(fd->values[0], 0.2, REL) && fd->values[4] == 0 && fd->direction[0] == -1,
          "units cm: descending sweep");
  }
  mf_pattern_destroy(&p);

  p = read_ok("good/monolithic.xml");
  if (p) {
    const mf_strip *s = mf_pattern_strip(p);
    check(close_rel(s->magnetization[0], sqrt(0.5), REL) && close_rel(s->magnetization[1], sqrt(0.5), REL) &&
              mf_pattern_n_patches(p) == 0, "monolithic: magnetization normalised");
    const mf_field *fd = mf_pattern_field(p);
    check(fd->direction[0] == 0 && fd->direction[1] == 1 && fd->n_values == 0 && fd->line == 0,
          "no <field>: direction (0,1), no values");
    double g[2];
    check(mf_pattern_gravity(p, g, NULL) == 0, "no <gravity>");
  }
  mf_pattern_destroy(&p);

  p = read_ok("good/order-free.xml");
  if (p) {
    check(mf_pattern_n_materials(p) == 2 && strcmp(mf_pattern_material(p, 1)->id, "pdms") == 0, "order-free: id trimmed");
    check(mf_pattern_strip(p)->material == 1 && mf_pattern_patch(p, 0)->material == 0, "order-free: references");
    check(mf_pattern_field(p)->n_values == 2 && close_rel(mf_pattern_field(p)->values[1], 0.01, REL), "order-free: values");
    check(mf_pattern_supports(p)->line_clamp_start == 11, "order-free: clamp line");
  }
  mf_pattern_destroy(&p);

  /* memory reader: same model, the given name in messages */
  size_t len = 0;
  char *buf = slurp("bad/nan.xml", &len);
  int e = mf_pattern_read_memory(buf, len, "in-memory.xml", &p);
  check(e == MF_ERR_INPUT && strcmp(mf_error_last()->msg, "in-memory.xml:7: <patch> at=\"nan\" is not a finite number") == 0,
        "memory reader message: %s", mf_error_last()->msg);
  free(buf);
  check(strstr(mf_pattern_schema(), "<grammar") != NULL, "mf_pattern_schema() is the RelaxNG grammar");
}

/* ---- (c) round trips ---- */

static double same_tol; /* 0: bitwise equal; else relative tolerance */
static int same_d(double a, double b) {
  return a == b || (isnan(a) && isnan(b)) || (same_tol > 0 && fabs(a - b) <= same_tol * fmax(fabs(a), fabs(b)));
}

/* every field but line numbers and the source name; prints the first differences */
static int same_pattern(const mf_pattern *a, const mf_pattern *b, const char *what) {
  int d = 0;
#define DIFF(cond, ...) do { if (!(cond)) { if (d < 5) { printf("  %s: ", what); printf(__VA_ARGS__); printf("\n"); } d++; } } while (0)
  double ma, mb;
  DIFF(strcmp(mf_pattern_name(a), mf_pattern_name(b)) == 0, "name");
  DIFF(strcmp(mf_pattern_units(a, &ma), mf_pattern_units(b, &mb)) == 0 && ma == mb, "units");
  DIFF(mf_pattern_n_materials(a) == mf_pattern_n_materials(b), "n materials");
  for (int i = 0; i < mf_pattern_n_materials(a) && i < mf_pattern_n_materials(b); ++i) {
    const mf_material *x = mf_pattern_material(a, i), *y = mf_pattern_material(b, i);
    DIFF(strcmp(x->id, y->id) == 0 && x->model == y->model && same_d(x->E, y->E) && same_d(x->nu, y->nu) &&
             same_d(x->C10, y->C10) && same_d(x->C01, y->C01) && same_d(x->K, y->K) && same_d(x->density, y->density) &&
             same_d(x->remanence, y->remanence), "material %d", i);
  }
  const mf_strip *s = mf_pattern_strip(a), *t = mf_pattern_strip(b);
  DIFF((s == NULL) == (t == NULL), "strip presence");
  if (s && t)
    DIFF(same_d(s->length, t->length) && same_d(s->thickness, t->thickness) && same_d(s->width, t->width) &&
             s->material == t->material && same_d(s->magnetization[0], t->magnetization[0]) &&
             same_d(s->magnetization[1], t->magnetization[1]), "strip (%.17g vs %.17g)", s->length, t->length);
  DIFF(mf_pattern_n_patches(a) == mf_pattern_n_patches(b), "n patches");
  for (int i = 0; i < mf_pattern_n_patches(a) && i < mf_pattern_n_patches(b); ++i) {
    const mf_patch *x = mf_pattern_patch(a, i), *y = mf_pattern_patch(b, i);
    DIFF(same_d(x->at, y->at) && same_d(x->length, y->length) && same_d(x->thickness, y->thickness) && x->face == y->face &&
             x->material == y->material, "patch %d geometry (at %.17g vs %.17g)", i, x->at, y->at);
    DIFF(same_d(x->magnetization[0], y->magnetization[0]) && same_d(x->magnetization[1], y->magnetization[1]),
         "patch %d magnetization (%.17g %.17g) vs (%.17g %.17g)", i, x->magnetization[0], x->magnetization[1],
         y->magnetization[0], y->magnetization[1]);
  }
  DIFF(mf_pattern_n_crease_labels(a) == mf_pattern_n_crease_labels(b), "n crease labels");
  for (int i = 0; i < mf_pattern_n_crease_labels(a) && i < mf_pattern_n_crease_labels(b); ++i) {
    const mf_crease_label *x = mf_pattern_crease_label(a, i), *y = mf_pattern_crease_label(b, i);
    DIFF(x->index == y->index && x->assignment == y->assignment && same_d(x->target, y->target) &&
             same_d(x->target_field, y->target_field), "crease label %d", i);
  }
  const mf_supports *u = mf_pattern_supports(a), *v = mf_pattern_supports(b);
  DIFF(u->clamp_start == v->clamp_start && u->clamp_end == v->clamp_end && u->displace == v->displace &&
           u->displace_has[0] == v->displace_has[0] && u->displace_has[1] == v->displace_has[1] &&
           (!u->displace_has[0] || same_d(u->displace_value[0], v->displace_value[0])) &&
           (!u->displace_has[1] || same_d(u->displace_value[1], v->displace_value[1])) && u->measure == v->measure &&
           u->measure_component == v->measure_component, "supports");
  const mf_field *f = mf_pattern_field(a), *g = mf_pattern_field(b);
  DIFF(same_d(f->direction[0], g->direction[0]) && same_d(f->direction[1], g->direction[1]), "field direction");
  DIFF(f->n_values == g->n_values, "n field values %d vs %d", f->n_values, g->n_values);
  for (int i = 0; i < f->n_values && i < g->n_values; ++i)
    DIFF(same_d(f->values[i], g->values[i]), "field value %d: %.17g vs %.17g", i, f->values[i], g->values[i]);
  double ga[2], gb[2];
  DIFF(mf_pattern_gravity(a, ga, NULL) == mf_pattern_gravity(b, gb, NULL) && ga[0] == gb[0] && ga[1] == gb[1], "gravity");
  DIFF(mf_pattern_n_effects(a) == mf_pattern_n_effects(b), "n effects");
  for (int i = 0; i < mf_pattern_n_effects(a) && i < mf_pattern_n_effects(b); ++i) {
    const mf_effect *x = mf_pattern_effect(a, i), *y = mf_pattern_effect(b, i);
    int same = strcmp(x->name, y->name) == 0 && x->location == y->location && x->n_params == y->n_params;
    for (int k = 0; same && k < x->n_params; ++k) same = x->params[k] == y->params[k];
    DIFF(same, "effect %d", i);
  }
#undef DIFF
  return d == 0;
}

/* write p, read it back, compare; then write again and compare the bytes */
static void round_trip(const mf_pattern *p, const char *scratch, const char *what) {
  char path1[1200], path2[1200];
  snprintf(path1, sizeof path1, "%s/rt1.xml", scratch);
  snprintf(path2, sizeof path2, "%s/rt2.xml", scratch);
  int e = mf_pattern_write(p, path1);
  check(e == 0, "%s: write: %s", what, e ? mf_error_last()->msg : "");
  if (e) return;
  mf_pattern *q = NULL;
  e = mf_pattern_read(path1, &q);
  check(e == 0, "%s: read back: %s", what, e ? mf_error_last()->msg : "");
  if (!e) {
    check(same_pattern(p, q, what), "%s: round trip changed the model", what);
    check(schema_valid(path1) == 1, "%s: the written file is valid against the schema", what);
    e = mf_pattern_write(q, path2);
    char *b1 = slurp(path1, NULL), *b2 = slurp(path2, NULL);
    if (same_tol == 0) check(e == 0 && b1 && b2 && strcmp(b1, b2) == 0, "%s: writing twice gives the same bytes", what);
    free(b1);
    free(b2);
  }
  mf_pattern_destroy(&q);
  remove(path1);
  remove(path2);
}

static unsigned long long rng = 88172645463325252ull;
static double rnd(void) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return (double)(rng >> 11) / 9007199254740992.0;
}

/* a length: kind 0 a random decimal of mm converted as the reader does, 1 any double */
static double len_m(int kind, double mm) { return kind ? mm / 1000.0 * (1 + 1e-15 * rnd()) : mm * 1e-3; }

static mf_pattern *build_random(int kind) {
  mf_pattern *p = NULL;
  mf_pattern_create(&p);
  mf_pattern_set_name(p, "built <in> code & \"quoted\"\ttab");
  mf_material m;
  memset(&m, 0, sizeof m);
  strcpy(m.id, "sub");
  m.model = MF_MAT_NEO_HOOKEAN;
  m.E = 1e5 * (1 + rnd());
  m.nu = 0.3 + 0.1 * rnd();
  mf_pattern_add_material(p, &m, NULL);
  strcpy(m.id, "mag");
  m.remanence = 1e5 * rnd();
  m.density = 1000 + 1000 * rnd();
  mf_pattern_add_material(p, &m, NULL);
  mf_strip s;
  memset(&s, 0, sizeof s);
  s.length = len_m(kind, 2000.0);
  s.thickness = len_m(kind, 1 + rnd());
  s.width = len_m(kind, 15 * rnd() + 1);
  mf_pattern_set_strip(p, &s);
  double x = 0.0; /* mm */
  for (int i = 0; i < 150; ++i) {
    mf_patch q;
    memset(&q, 0, sizeof q);
    x += i == 7 ? 0.07 : 1.0 + rnd(); /* crease 8 is 0.07 mm wide: below the default minimum */
    double l = 5.0 + 5.0 * rnd();
    q.at = len_m(kind, x);
    q.length = len_m(kind, l);
    q.thickness = len_m(kind, rnd() + 0.01);
    q.material = 1;
    q.face = rnd() < 0.5 ? MF_FACE_TOP : MF_FACE_BOTTOM;
    double ang = 2 * MF_PI * rnd();
    q.magnetization[0] = cos(ang) * (0.5 + rnd());
    q.magnetization[1] = sin(ang) * (0.5 + rnd());
    mf_pattern_add_patch(p, &q);
    x = (x + l) * (1 + 1e-9); /* keep a clear gap whatever the rounding */
  }
  mf_supports sup;
  memset(&sup, 0, sizeof sup);
  sup.clamp_start = 1;
  sup.displace = 1;
  sup.displace_has[1] = 1;
  sup.displace_value[1] = len_m(kind, -rnd());
  sup.measure = 1;
  mf_pattern_set_supports(p, &sup);
  double vals[37], dir[2] = {rnd() - 0.5, rnd() - 0.5};
  for (int i = 0; i < 37; ++i) vals[i] = kind ? 0.3 * rnd() - 0.1 : (300 * rnd() - 100) * 1e-3;
  mf_pattern_set_field(p, dir, vals, 37, 0);
  mf_crease_label c = {3, MF_ASSIGN_MOUNTAIN, kind ? -1.234567 * rnd() : -90 * rnd() * (MF_PI / 180.0), 0, 0};
  mf_pattern_add_crease_label(p, &c);
  double g[2] = {rnd(), -9.81 * rnd()};
  mf_pattern_set_gravity(p, g, 0);
  mf_effect ef;
  memset(&ef, 0, sizeof ef);
  strcpy(ef.name, "patch-magnetization");
  ef.location = 150;
  ef.n_params = 2;
  ef.params[0] = rnd();
  ef.params[1] = -rnd() * 1e-300;
  mf_pattern_add_effect(p, &ef);
  return p;
}

static int test_round_trips(const char *scratch, const char *patterns_dir) {
  int n = 0, count = 0;
  char **names = list_dir("good", ".xml", &n);
  for (int i = 0; i < n; ++i) {
    char path[512];
    snprintf(path, sizeof path, "good/%s", names[i]);
    mf_pattern *p = read_ok(path);
    if (p) { round_trip(p, scratch, path); count++; }
    mf_pattern_destroy(&p);
  }
  free_names(names, n);
  names = list_dir(patterns_dir, ".xml", &n);
  for (int i = 0; i < n; ++i) {
    char path[2200];
    snprintf(path, sizeof path, "%s/%s", patterns_dir, names[i]);
    mf_pattern *p = read_ok(path);
    if (p) { round_trip(p, scratch, path); count++; }
    mf_pattern_destroy(&p);
  }
  free_names(names, n);

  /* patterns built in code, as design would produce them. (1) lengths that are a decimal
   * number of mm times 1e-3 (what the reader makes), random directions: identical;
   * (2) arbitrary doubles: not every double is a decimal times the unit, so those come
   * back within one unit in the last place. */
  for (int kind = 0; kind < 2; ++kind) {
    mf_pattern *p = build_random(kind);
    int v = mf_pattern_validate(p, 5e-5);
    check(v == 0, "built pattern %d valid: %s", kind, v ? mf_error_last()->msg : "");
    same_tol = kind ? 2.3e-16 : 0;
    round_trip(p, scratch, kind ? "built in code, arbitrary doubles (1 ulp)" : "built in code, decimal mm");
    same_tol = 0;
    mf_pattern_destroy(&p);
  }
  return count + 2;
}

/* ---- (d) allocation failures ---- */

static void test_alloc_failures(const char *path, const char *scratch) {
  long live0 = mf_alloc_live();
  int n, ok = 0, mem = 0, wrong = 0, leaks = 0;
  for (n = 1; n < 10000; ++n) {
    mf_pattern *p = NULL;
    mf_alloc_fail_after(n);
    int e = mf_pattern_read(path, &p);
    mf_alloc_fail_after(0);
    if (e == MF_ERR_MEMORY) mem++;
    else if (e != 0) { wrong++; printf("  alloc failure %d: code %s: %s\n", n, mf_error_name(e), mf_error_last()->msg); }
    if (e != 0 && p != NULL) wrong++;
    mf_pattern_destroy(&p);
    if (mf_alloc_live() != live0) leaks++;
    if (e == 0) { ok = 1; break; }
  }
  check(ok, "%s: reading never succeeded under allocation-failure injection", path);
  check(wrong == 0, "%s: %d injected failures gave a code other than MF_ERR_MEMORY", path, wrong);
  check(leaks == 0, "%s: %d injected failures leaked", path, leaks);
  check(mem >= 5, "%s: only %d allocation points were exercised", path, mem);
  printf("allocation failures while reading %s: %d points, all MF_ERR_MEMORY, no leak\n", path, mem);

  /* the writer too: no leak, the target is either complete or absent */
  mf_pattern *p = read_ok(path);
  char out[1200];
  snprintf(out, sizeof out, "%s/alloc-write.xml", scratch);
  int wmem = 0, wok = 0;
  for (n = 1; p && n < 1000; ++n) {
    remove(out);
    long live = mf_alloc_live();
    mf_alloc_fail_after(n);
    int e = mf_pattern_write(p, out);
    mf_alloc_fail_after(0);
    check(e == 0 || e == MF_ERR_MEMORY, "write with allocation %d failing: %s", n, mf_error_last()->msg);
    check(mf_alloc_live() == live, "write with allocation %d failing leaked", n);
    struct stat st;
    if (e) { wmem++; check(stat(out, &st) != 0, "a failed write left %s behind", out); }
    if (e == 0) { wok = 1; break; }
  }
  check(wok, "writing never succeeded under allocation-failure injection");
  printf("allocation failures while writing: %d points, no leak\n", wmem);
  remove(out);
  mf_pattern_destroy(&p);
}

/* libxml2 prints nothing and the caller's handlers survive */
static void test_silence(const char *scratch) {
  char path[1200];
  snprintf(path, sizeof path, "%s/stderr.txt", scratch);
  fflush(stderr);
  int saved = dup(2);
  FILE *f = freopen(path, "w", stderr);
  (void)f;
  xmlSetStructuredErrorFunc((void *)path, quiet_structured);
  int n = 0;
  char **names = list_dir("bad", ".xml", &n);
  for (int i = 0; i < n; ++i) {
    char b[512];
    snprintf(b, sizeof b, "bad/%s", names[i]);
    mf_pattern *p = NULL;
    mf_pattern_read(b, &p);
    mf_pattern_destroy(&p);
  }
  free_names(names, n);
  check(xmlStructuredError == quiet_structured && xmlStructuredErrorContext == (void *)path,
        "the caller's libxml2 error handler is restored");
  xmlSetStructuredErrorFunc(NULL, NULL);
  fflush(stderr);
  dup2(saved, 2);
  close(saved);
  struct stat st;
  stat(path, &st);
  check(st.st_size == 0, "libxml2 printed %ld bytes to stderr (see %s)", (long)st.st_size, path);
  if (st.st_size == 0) remove(path);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: test_pattern_xml SRC_DIR SCRATCH_DIR\n");
    return 2;
  }
  if (chdir(argv[1]) != 0) { perror(argv[1]); return 2; }
  char scratch[1024], patterns[1024];
  snprintf(scratch, sizeof scratch, "%s/xmltest.XXXXXX", argv[2]);
  if (!mkdtemp(scratch)) { perror(scratch); return 2; }
  snprintf(patterns, sizeof patterns, "../../../patterns");

  int nbad = test_bad_corpus();
  test_generated(scratch);
  test_good_values();
  int nrt = test_round_trips(scratch, patterns);
  test_alloc_failures("good/full.xml", scratch);
  test_silence(scratch);
  rmdir(scratch);
  printf("bad corpus: %d files; round trips: %d patterns\n", nbad, nrt);
  printf("%d passed, %d failed\n", n_pass, n_fail);
  return n_fail ? 1 : 0;
}
