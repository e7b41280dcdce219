/* JSON report writer: a nested report compared byte for byte with the expected text,
 * escapes, number forms, misuse errors with their messages, ok = 0 leaving no file (and an
 * existing file untouched), allocation-failure injection.
 * Usage: test_json WORK_DIR
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "mf_io.h"
#include "test_files.h"

static char dir[4096];

static int msg_has(const char *s) { return strstr(mf_error_last()->msg, s) != NULL; }

/* The nested report; every call's result is folded into the return value. */
static int write_report(const char *path) {
  mf_json *j = NULL;
  int err = mf_json_open(path, &j);
  if (err) return err;
  err |= mf_json_begin_object(j, NULL);
  err |= mf_json_string(j, "pattern", "accordion4");
  err |= mf_json_int(j, "n_creases", 3);
  err |= mf_json_number(j, "rms_deg", 1.23456789012345);
  err |= mf_json_number(j, "E_Pa", 1.5e6);
  err |= mf_json_number(j, "big", 12345678901.0);
  err |= mf_json_number(j, "tiny", 2.5e-20);
  err |= mf_json_number(j, "neg", -0.125);
  err |= mf_json_number(j, "neg_zero", -0.0);
  err |= mf_json_number(j, "nan", NAN);
  err |= mf_json_number(j, "inf", -INFINITY);
  err |= mf_json_bool(j, "converged", 1);
  err |= mf_json_bool(j, "stable", 0);
  err |= mf_json_null(j, "note");
  err |= mf_json_string(j, "none", NULL);
  err |= mf_json_begin_array(j, "creases");
  for (int k = 1; k <= 2; ++k) {
    err |= mf_json_begin_object(j, NULL);
    err |= mf_json_int(j, "k", k);
    err |= mf_json_number(j, "stiffness_Nm", 0.5 * k);
    err |= mf_json_begin_array(j, "B_mT");
    err |= mf_json_number(j, NULL, 10.0 * k);
    err |= mf_json_number(j, NULL, 20.0 * k);
    err |= mf_json_end(j);
    err |= mf_json_end(j);
  }
  err |= mf_json_begin_object(j, NULL);
  err |= mf_json_end(j);
  err |= mf_json_end(j);
  err |= mf_json_begin_array(j, "empty");
  err |= mf_json_end(j);
  err |= mf_json_begin_array(j, "nested");
  err |= mf_json_begin_array(j, NULL);
  err |= mf_json_int(j, NULL, -7);
  err |= mf_json_end(j);
  err |= mf_json_end(j);
  err |= mf_json_end(j);
  {
    int e = mf_json_close(&j, err == 0);
    if (!err) err = e;
  }
  return err;
}

static const char *expected_report =
    "{\n"
    "  \"pattern\": \"accordion4\",\n"
    "  \"n_creases\": 3,\n"
    "  \"rms_deg\": 1.23456789,\n"
    "  \"E_Pa\": 1500000,\n"
    "  \"big\": 12345678901,\n"
    "  \"tiny\": 2.5e-20,\n"
    "  \"neg\": -0.125,\n"
    "  \"neg_zero\": 0,\n"
    "  \"nan\": null,\n"
    "  \"inf\": null,\n"
    "  \"converged\": true,\n"
    "  \"stable\": false,\n"
    "  \"note\": null,\n"
    "  \"none\": null,\n"
    "  \"creases\": [\n"
    "    {\n"
    "      \"k\": 1,\n"
    "      \"stiffness_Nm\": 0.5,\n"
    "      \"B_mT\": [\n"
    "        10,\n"
    "        20\n"
    "      ]\n"
    "    },\n"
    "    {\n"
    "      \"k\": 2,\n"
    "      \"stiffness_Nm\": 1,\n"
    "      \"B_mT\": [\n"
    "        20,\n"
    "        40\n"
    "      ]\n"
    "    },\n"
    "    {}\n"
    "  ],\n"
    "  \"empty\": [],\n"
    "  \"nested\": [\n"
    "    [\n"
    "      -7\n"
    "    ]\n"
    "  ]\n"
    "}\n";

static void test_report(void) {
  int ok = 1;
  char p[4200];
  char *got;
  long live = mf_alloc_live();
  path_join(p, sizeof p, dir, "report.json");
  EXPECT(write_report(p) == 0, "%s", mf_error_last()->msg);
  got = slurp_file(p, NULL);
  EXPECT(got != NULL, "report.json not written");
  if (got && strcmp(got, expected_report) != 0) {
    EXPECT(0, "report.json differs; got:\n%s", got);
  }
  free(got);
  EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
  EXPECT(mf_alloc_live() == live, "leak: %ld blocks", mf_alloc_live() - live);
  report("json: nested report equals the expected text byte for byte", ok);
}

static void test_escapes(void) {
  int ok = 1, err = 0;
  char p[4200];
  char *got;
  mf_json *j = NULL;
  const char *expected =
      "{\n"
      "  \"say \\\"hi\\\"\": \"a\\\\b \\\"q\\\" /\",\n"
      "  \"ctl\": \"\\n\\t\\r\\b\\f\\u0001\\u001fx\",\n"
      "  \"utf8\": \"B = 5 \xC2\xB5T, \xE2\x88\x92" "1\xC2\xB0\",\n"
      "  \"del\": \"\x7f\"\n"
      "}\n";
  path_join(p, sizeof p, dir, "escapes.json");
  err |= mf_json_open(p, &j);
  err |= mf_json_begin_object(j, NULL);
  err |= mf_json_string(j, "say \"hi\"", "a\\b \"q\" /");
  err |= mf_json_string(j, "ctl", "\n\t\r\b\f\x01\x1f" "x");
  err |= mf_json_string(j, "utf8", "B = 5 \xC2\xB5T, \xE2\x88\x92" "1\xC2\xB0");
  err |= mf_json_string(j, "del", "\x7f");
  err |= mf_json_end(j);
  err |= mf_json_close(&j, 1);
  EXPECT(err == 0, "%s", mf_error_last()->msg);
  got = slurp_file(p, NULL);
  EXPECT(got && strcmp(got, expected) == 0, "escapes.json differs; got:\n%s", got ? got : "(none)");
  free(got);
  report("json: quotes, backslashes, control characters escaped in keys and values; UTF-8 passed through", ok);
}

/* One misuse on a fresh writer: the call returns MF_ERR_USAGE with `msg`, closing with ok = 1
 * then fails too (the output is incomplete) and leaves no file. */
typedef int (*misuse_fn)(mf_json *j);

static int mis_key_in_array(mf_json *j) {
  mf_json_begin_array(j, NULL);
  return mf_json_number(j, "x", 1);
}
static int mis_no_key_in_object(mf_json *j) {
  mf_json_begin_object(j, NULL);
  return mf_json_string(j, NULL, "v");
}
static int mis_no_key_container(mf_json *j) {
  mf_json_begin_object(j, NULL);
  return mf_json_begin_array(j, NULL);
}
static int mis_close_too_many(mf_json *j) {
  mf_json_begin_object(j, NULL);
  mf_json_end(j);
  return mf_json_end(j);
}
static int mis_end_first(mf_json *j) { return mf_json_end(j); }
static int mis_second_root(mf_json *j) {
  mf_json_begin_array(j, NULL);
  mf_json_end(j);
  return mf_json_int(j, NULL, 3);
}
static int mis_key_at_top(mf_json *j) { return mf_json_begin_object(j, "root"); }
static int mis_too_deep(mf_json *j) {
  for (int d = 0; d < 64; ++d)
    if (mf_json_begin_array(j, NULL)) return 1; /* 64 levels are allowed */
  return mf_json_begin_array(j, NULL);
}

static void test_misuse(void) {
  static const struct { const char *name; misuse_fn fn; const char *msg; } cases[] = {
      {"key inside an array", mis_key_in_array, "JSON number with key \"x\" inside an array (keys are NULL in arrays)"},
      {"no key inside an object", mis_no_key_in_object, "JSON string without a key inside an object"},
      {"container without key in an object", mis_no_key_container, "JSON array without a key inside an object"},
      {"closing more than opened", mis_close_too_many, "mf_json_end with no open object or array"},
      {"closing before opening", mis_end_first, "mf_json_end with no open object or array"},
      {"a second top-level value", mis_second_root, "JSON integer \"(no key)\" after the top-level value was closed"},
      {"a key at the top level", mis_key_at_top, "JSON object with key \"root\" at the top level"},
      {"deeper than 64", mis_too_deep, "JSON array \"(no key)\" nested deeper than 64 levels"},
  };
  char p[4200];
  long live = mf_alloc_live();
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
    int ok = 1, rc;
    mf_json *j = NULL;
    char name[200];
    path_join(p, sizeof p, dir, "misuse.json");
    remove(p);
    EXPECT(mf_json_open(p, &j) == 0, "%s", mf_error_last()->msg);
    mf_error_clear();
    rc = cases[c].fn(j);
    EXPECT(rc == MF_ERR_USAGE, "%s: returned %d", cases[c].name, rc);
    EXPECT(mf_error_last()->code == MF_ERR_USAGE && msg_has(cases[c].msg) && msg_has(p),
           "%s: message \"%s\", expected \"%s: ... %s\"", cases[c].name, mf_error_last()->msg, p, cases[c].msg);
    rc = mf_json_close(&j, 1);
    EXPECT(rc == MF_ERR_USAGE && msg_has("an earlier call on this writer failed"), "%s: close(ok=1) %d \"%s\"",
           cases[c].name, rc, mf_error_last()->msg);
    EXPECT(j == NULL, "%s: writer not reset", cases[c].name);
    EXPECT(!file_exists(p), "%s: file written after misuse", cases[c].name);
    snprintf(name, sizeof name, "json misuse: %s -> MF_ERR_USAGE, close(ok=1) refuses, no file", cases[c].name);
    report(name, ok);
  }
  {
    int ok = 1, rc;
    mf_json *j = NULL;
    path_join(p, sizeof p, dir, "open.json");
    EXPECT(mf_json_open(p, &j) == 0, "%s", mf_error_last()->msg);
    mf_json_begin_object(j, NULL);
    mf_json_begin_array(j, "a");
    mf_json_int(j, NULL, 1);
    rc = mf_json_close(&j, 1);
    EXPECT(rc == MF_ERR_USAGE && msg_has("JSON not written: 2 object(s) or array(s) still open"), "close %d \"%s\"",
           rc, mf_error_last()->msg);
    EXPECT(!file_exists(p), "file written with containers open");
    path_join(p, sizeof p, dir, "nothing.json");
    EXPECT(mf_json_open(p, &j) == 0, "%s", mf_error_last()->msg);
    rc = mf_json_close(&j, 1);
    EXPECT(rc == MF_ERR_USAGE && msg_has("JSON not written: no value was written"), "close %d \"%s\"", rc,
           mf_error_last()->msg);
    EXPECT(!file_exists(p), "file written without a value");
    report("json: close(ok=1) with containers still open or no value -> MF_ERR_USAGE, no file", ok);
  }
  {
    int ok = 1;
    mf_json *j = NULL;
    EXPECT(mf_json_open(NULL, &j) == MF_ERR_USAGE && j == NULL, "NULL path");
    EXPECT(mf_json_open("", &j) == MF_ERR_USAGE, "empty path");
    EXPECT(mf_json_open("x.json", NULL) == MF_ERR_USAGE, "NULL out");
    EXPECT(mf_json_number(NULL, "x", 1) == MF_ERR_USAGE, "NULL writer number");
    EXPECT(mf_json_begin_object(NULL, NULL) == MF_ERR_USAGE, "NULL writer object");
    EXPECT(mf_json_end(NULL) == MF_ERR_USAGE, "NULL writer end");
    EXPECT(mf_json_close(&j, 0) == 0, "close(NULL, 0)");
    EXPECT(mf_json_close(&j, 1) == MF_ERR_USAGE, "close(NULL, 1)");
    EXPECT(mf_json_close(NULL, 0) == MF_ERR_USAGE, "close(no pointer)");
    path_join(p, sizeof p, dir, "no/such/dir/r.json");
    EXPECT(mf_json_open(p, &j) == MF_ERR_IO && j == NULL, "missing directory: %s", mf_error_last()->msg);
    EXPECT(msg_has("cannot write"), "message \"%s\"", mf_error_last()->msg);
    report("json: NULL arguments -> MF_ERR_USAGE; missing directory -> MF_ERR_IO", ok);
  }
  {
    int ok = 1;
    EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
    EXPECT(mf_alloc_live() == live, "leak: %ld blocks", mf_alloc_live() - live);
    report("json misuse: no temporary file, no leak", ok);
  }
}

static void test_discard(void) {
  int ok = 1;
  char p[4200];
  char *got;
  mf_json *j = NULL;
  FILE *f;
  path_join(p, sizeof p, dir, "discard.json");
  remove(p);
  EXPECT(mf_json_open(p, &j) == 0, "%s", mf_error_last()->msg);
  mf_json_begin_object(j, NULL);
  mf_json_int(j, "a", 1);
  mf_json_end(j);
  EXPECT(mf_json_close(&j, 0) == 0, "close(ok=0): %s", mf_error_last()->msg);
  EXPECT(!file_exists(p), "ok=0 left a file");
  /* an existing report stays as it was */
  f = fopen(p, "wb");
  if (f) { fputs("{\"old\": 1}\n", f); fclose(f); }
  EXPECT(mf_json_open(p, &j) == 0, "%s", mf_error_last()->msg);
  mf_json_begin_object(j, NULL);
  mf_json_int(j, "new", 2);
  got = slurp_file(p, NULL);
  EXPECT(got && strcmp(got, "{\"old\": 1}\n") == 0, "target changed while writing");
  free(got);
  mf_json_end(j);
  EXPECT(mf_json_close(&j, 0) == 0, "close(ok=0): %s", mf_error_last()->msg);
  got = slurp_file(p, NULL);
  EXPECT(got && strcmp(got, "{\"old\": 1}\n") == 0, "ok=0 changed the existing file: %s", got ? got : "(gone)");
  free(got);
  EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
  report("json: ok=0 leaves no file and an existing file untouched", ok);
}

static void test_alloc_failures(void) {
  int ok = 1, err = -1, n;
  char p[4200];
  long live = mf_alloc_live();
  path_join(p, sizeof p, dir, "alloc.json");
  for (n = 1; n < 100; ++n) {
    remove(p);
    mf_alloc_fail_after(n);
    err = write_report(p);
    mf_alloc_fail_after(0);
    EXPECT(mf_alloc_live() == live, "n=%d: leak of %ld blocks", n, mf_alloc_live() - live);
    if (!err) break;
    EXPECT(err == MF_ERR_MEMORY, "n=%d: %d %s", n, err, mf_error_last()->msg);
    EXPECT(!file_exists(p), "n=%d: file written after a failure", n);
  }
  EXPECT(!err, "never succeeded");
  EXPECT(count_temp_files_in(dir) == 0, "temporary files left");
  printf("  succeeded from n=%d\n", n);
  report("json: allocation-failure injection -> MF_ERR_MEMORY, no leak, no file", ok);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s WORK_DIR\n", argv[0]);
    return 2;
  }
  snprintf(dir, sizeof dir, "%s/json", argv[1]);
  mkdir(dir, 0755);
  test_report();
  test_escapes();
  test_misuse();
  test_discard();
  test_alloc_failures();
  return report_done();
}
