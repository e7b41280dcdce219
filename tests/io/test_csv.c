/* Recordings CSV and atomic output: round trips, the bad-file corpus with exact messages,
 * comments/blank lines/CRLF, allocation-failure injection, atomic writes.
 * Usage: test_csv BAD_CORPUS_DIR WORK_DIR
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mf_io.h"
#include "test_files.h"

static char work[4096];

static int write_file(const char *path, const char *data, size_t n) {
  FILE *f = fopen(path, "wb");
  if (!f) return -1;
  if (n && fwrite(data, 1, n, f) != n) { fclose(f); return -1; }
  return fclose(f);
}

static int same_value(double a, double b) { return (isnan(a) && isnan(b)) || a == b; }

static mf_table *sample_table(void) {
  const char *names[] = {"B_mT", "fold1_deg", "fold2_deg", "fold1_deg_sd", "tip_x_mm", "note, with \"comma\""};
  double rows[4][6] = {{0, 0, 0, 0.5, 119, 1},
                       {10, 12.5, -11.25, 0.5, 118.25, NAN},
                       {20, NAN, -30.125, NAN, 1.234567891e-300, -2},
                       {1e5, -0.0, 123456.7891, 0.25, -1.5e17, 3}};
  mf_table *t = NULL;
  if (mf_table_create(6, names, &t)) return NULL;
  for (int i = 0; i < 4; ++i)
    if (mf_table_add_row(t, rows[i], 0)) { mf_table_destroy(&t); return NULL; }
  return t;
}

static void test_round_trip(void) {
  int ok = 1;
  char path[4200];
  long live = mf_alloc_live();
  mf_table *t = sample_table(), *r = NULL;
  size_t n = 0;
  char *text = NULL;
  path_join(path, sizeof path, work, "round_trip.csv");
  EXPECT(t != NULL, "sample table");
  EXPECT(mf_table_write_csv(t, "magfold test\n\nsecond line\n", path) == 0, "write: %s", mf_error_last()->msg);
  text = slurp_file(path, &n);
  EXPECT(text && strncmp(text, "# magfold test\n#\n# second line\nB_mT,fold1_deg,", 46) == 0, "file starts: %.60s",
         text ? text : "(none)");
  EXPECT(text && strstr(text, "\n10,12.5,-11.25,0.5,118.25,\n"), "row 2 with an empty cell: %s", text ? text : "");
  EXPECT(text && strstr(text, ",\"note, with \"\"comma\"\"\"\n"), "quoted column name");
  EXPECT(mf_recording_read(path, &r) == 0, "read back: %s", mf_error_last()->msg);
  if (r && t) {
    EXPECT(r->n_cols == t->n_cols && r->n_rows == t->n_rows, "shape %dx%d", r->n_rows, r->n_cols);
    for (int j = 0; j < t->n_cols && j < r->n_cols; ++j)
      EXPECT(strcmp(t->names[j], r->names[j]) == 0, "name %d: %s", j, r->names[j]);
    for (int i = 0; i < t->n_rows && i < r->n_rows; ++i) {
      EXPECT(r->row_line[i] == 5 + i, "row %d line %d", i, r->row_line[i]);
      for (int j = 0; j < t->n_cols && j < r->n_cols; ++j)
        EXPECT(same_value(mf_table_get(t, i, j), mf_table_get(r, i, j)), "(%d,%d): %.17g vs %.17g", i, j,
               mf_table_get(t, i, j), mf_table_get(r, i, j));
    }
    EXPECT(signbit(mf_table_get(r, 3, 1)), "-0 keeps its sign");
  }
  EXPECT(count_temp_files_in(work) == 0, "temporary files left in %s", work);
  free(text);
  mf_table_destroy(&t);
  mf_table_destroy(&r);
  EXPECT(mf_alloc_live() == live, "leak: %ld blocks", mf_alloc_live() - live);
  report("csv round trip (write, read, equal; NaN cells, -0, quoted names, comments)", ok);
}

static void test_round_trip_precision(void) {
  int ok = 1;
  char path[4200];
  const char *names[] = {"B_mT", "fold1_deg"};
  mf_table *t = NULL, *r = NULL;
  path_join(path, sizeof path, work, "precision.csv");
  mf_table_create(2, names, &t);
  for (int i = 0; i < 50; ++i) {
    double v[2] = {i / 3.0, sin(i) * 1e3 / 7.0};
    mf_table_add_row(t, v, 0);
  }
  EXPECT(mf_table_write_csv(t, NULL, path) == 0, "write: %s", mf_error_last()->msg);
  EXPECT(mf_recording_read(path, &r) == 0, "read: %s", mf_error_last()->msg);
  for (int i = 0; r && i < 50; ++i)
    for (int j = 0; j < 2; ++j) {
      double a = mf_table_get(t, i, j), b = mf_table_get(r, i, j);
      EXPECT(fabs(a - b) <= 5e-10 * fabs(a), "(%d,%d) %.17g vs %.17g: more than %%.10g rounding", i, j, a, b);
    }
  EXPECT(r && r->row_line[0] == 2, "no comment: first row on line 2");
  mf_table_destroy(&t);
  mf_table_destroy(&r);
  report("csv round trip of arbitrary doubles within %.10g rounding (relative 5e-10)", ok);
}

static void test_comments_blank_crlf(void) {
  int ok = 1;
  static const char text[] =
      "\xEF\xBB\xBF# magfold recording\r\n"
      "\r\n"
      "   # indented comment, with, commas\r\n"
      "\t\r\n"
      " B_mT ,\tfold1_deg , \"fold2_deg\" ,other_col,fold2_deg_sd\r\n"
      "# a comment between the header and the data\r\n"
      "\r\n"
      "0 , 0,0,7,\r\n"
      "  10,\t12.5 ,-3e1,  ,0.5\r\n"
      "\r\n"
      "20,\"-1.5\",,8,\r\n"
      "\n\n";
  mf_table *t = NULL;
  EXPECT(mf_recording_read_memory(text, sizeof text - 1, "mem.csv", &t) == 0, "read: %s", mf_error_last()->msg);
  if (t) {
    static const char *names[] = {"B_mT", "fold1_deg", "fold2_deg", "other_col", "fold2_deg_sd"};
    double want[3][5] = {{0, 0, 0, 7, NAN}, {10, 12.5, -30, NAN, 0.5}, {20, -1.5, NAN, 8, NAN}};
    int lines[3] = {8, 9, 11};
    EXPECT(t->n_cols == 5 && t->n_rows == 3, "shape %dx%d", t->n_rows, t->n_cols);
    for (int j = 0; j < 5 && j < t->n_cols; ++j) EXPECT(strcmp(t->names[j], names[j]) == 0, "name %d \"%s\"", j, t->names[j]);
    for (int i = 0; i < 3 && i < t->n_rows; ++i) {
      EXPECT(t->row_line[i] == lines[i], "row %d: line %d, want %d", i, t->row_line[i], lines[i]);
      for (int j = 0; j < 5 && j < t->n_cols; ++j)
        EXPECT(same_value(mf_table_get(t, i, j), want[i][j]), "(%d,%d) = %g, want %g", i, j, mf_table_get(t, i, j),
               want[i][j]);
    }
  }
  mf_table_destroy(&t);
  report("csv comments, blank lines, CRLF, BOM, spaces, tabs, quotes, other columns kept", ok);
}

static void test_number_grammar(void) {
  int ok = 1;
  static const char *good[] = {"1", "-1", "+1", ".5", "5.", "1e3", "1E+3", "-2.5e-3", "0", "1e-320", "00012"};
  static const double gv[] = {1, -1, 1, .5, 5., 1e3, 1e3, -2.5e-3, 0, 1e-320, 12};
  static const char *bad[] = {"e3", ".", "-", "1e", "1e+", "1.2.3", "0x1p3", "NaN", "Infinity", "1_000", "--1", "1d3"};
  for (size_t i = 0; i < sizeof good / sizeof *good; ++i) {
    char buf[128];
    mf_table *t = NULL;
    int n = snprintf(buf, sizeof buf, "B_mT,x\n0,%s\n", good[i]);
    EXPECT(mf_recording_read_memory(buf, (size_t)n, "g.csv", &t) == 0, "\"%s\": %s", good[i], mf_error_last()->msg);
    EXPECT(t && mf_table_get(t, 0, 1) == gv[i], "\"%s\" read as %g", good[i], t ? mf_table_get(t, 0, 1) : 0.0);
    mf_table_destroy(&t);
  }
  for (size_t i = 0; i < sizeof bad / sizeof *bad; ++i) {
    char buf[128], want[200];
    mf_table *t = NULL;
    int n = snprintf(buf, sizeof buf, "B_mT,x\n0,%s\n", bad[i]);
    snprintf(want, sizeof want, "b.csv:2: column \"x\": \"%s\" is not a number", bad[i]);
    EXPECT(mf_recording_read_memory(buf, (size_t)n, "b.csv", &t) == MF_ERR_INPUT && !t, "\"%s\" accepted", bad[i]);
    EXPECT(strcmp(mf_error_last()->msg, want) == 0, "message \"%s\"", mf_error_last()->msg);
  }
  report("csv strict number grammar (11 good, 12 bad spellings)", ok);
}

static void test_bad_corpus(const char *dir) {
  int ok = 1, n = 0;
  char path[4200], line[2048];
  FILE *f;
  char cwd[4096];
  path_join(path, sizeof path, dir, "expected.txt");
  f = fopen(path, "r");
  EXPECT(f != NULL, "cannot open %s", path);
  if (!f) { report("bad csv corpus", 0); return; }
  if (!getcwd(cwd, sizeof cwd) || chdir(dir) != 0) { fclose(f); report("bad csv corpus: chdir", 0); return; }
  while (fgets(line, sizeof line, f)) {
    char *name = line, *code, *msg, *nl;
    mf_table *t = NULL;
    long live = mf_alloc_live();
    int err;
    char *data;
    size_t len = 0;
    if (line[0] == '#' || line[0] == '\n') continue;
    if ((nl = strchr(line, '\n'))) *nl = '\0';
    code = strchr(name, '|');
    if (!code) continue;
    *code++ = '\0';
    msg = strchr(code, '|');
    if (!msg) continue;
    *msg++ = '\0';
    ++n;
    err = mf_recording_read(name, &t);
    EXPECT(err != 0 && strcmp(mf_error_name(err), code) == 0, "%s: error %s, want %s", name, mf_error_name(err), code);
    EXPECT(t == NULL, "%s: table returned on failure", name);
    EXPECT(strcmp(mf_error_last()->msg, msg) == 0, "%s:\n     got  \"%s\"\n     want \"%s\"", name, mf_error_last()->msg, msg);
    mf_table_destroy(&t);
    data = slurp_file(name, &len);
    err = mf_recording_read_memory(data, len, name, &t);
    EXPECT(err != 0 && strcmp(mf_error_last()->msg, msg) == 0, "%s from memory: \"%s\"", name, mf_error_last()->msg);
    free(data);
    mf_table_destroy(&t);
    EXPECT(mf_alloc_live() == live, "%s: leak of %ld blocks", name, mf_alloc_live() - live);
  }
  fclose(f);
  if (chdir(cwd) != 0) ok = 0;
  EXPECT(n >= 10, "only %d bad files", n);
  snprintf(line, sizeof line, "bad csv corpus: %d files, exact messages (file and memory)", n);
  report(line, ok);
}

static void test_io_errors(void) {
  int ok = 1;
  char path[4200], want[4400];
  mf_table *t = NULL;
  FILE *f;
  path_join(path, sizeof path, work, "does-not-exist.csv");
  EXPECT(mf_recording_read(path, &t) == MF_ERR_IO && !t, "missing file");
  snprintf(want, sizeof want, "%s: cannot read: No such file or directory", path);
  EXPECT(strcmp(mf_error_last()->msg, want) == 0, "message \"%s\"", mf_error_last()->msg);
  EXPECT(mf_recording_read(work, &t) == MF_ERR_IO && !t, "directory");
  snprintf(want, sizeof want, "%s: cannot read: Is a directory", work);
  EXPECT(strcmp(mf_error_last()->msg, want) == 0, "message \"%s\"", mf_error_last()->msg);
  path_join(path, sizeof path, work, "big.csv");
  f = fopen(path, "wb");
  if (f) {
    fputs("B_mT\n", f);
    fseek(f, MF_MAX_INPUT_BYTES, SEEK_SET); /* sparse: 16 MiB + 1 byte */
    fputc('\n', f);
    fclose(f);
  }
  EXPECT(mf_recording_read(path, &t) == MF_ERR_INPUT && !t, "oversized file accepted");
  snprintf(want, sizeof want, "%s: %ld bytes, larger than the limit of %ld bytes", path, MF_MAX_INPUT_BYTES + 1,
           MF_MAX_INPUT_BYTES);
  EXPECT(strcmp(mf_error_last()->msg, want) == 0, "message \"%s\"", mf_error_last()->msg);
  EXPECT(mf_recording_read_memory("B_mT\n", (size_t)MF_MAX_INPUT_BYTES + 1, "big", &t) == MF_ERR_INPUT && !t,
         "oversized buffer accepted");
  unlink(path);
  report("csv unreadable, directory and oversized inputs (MF_ERR_IO / MF_ERR_INPUT)", ok);
}

static void test_alloc_failures(void) {
  int ok = 1, n, err = -1;
  static const char good[] = "# c\nB_mT,fold1_deg,fold2_deg,x\n0,1,2,3\n10,,5,6\n20,7,8,\n";
  static const char bad[] = "B_mT,fold1_deg\n0,1\n10,zz\n";
  char path[4200];
  mf_table *t = NULL, *w = NULL;
  long live = mf_alloc_live();
  /* 40 rows so that the table grows past its first capacity */
  static char many[4096];
  size_t len = (size_t)snprintf(many, sizeof many, "B_mT,fold1_deg\n");
  for (int i = 0; i < 40; ++i) len += (size_t)snprintf(many + len, sizeof many - len, "%d,%d\n", i, -i);

  for (n = 1; n < 1000; ++n) {
    mf_alloc_fail_after(n);
    err = mf_recording_read_memory(good, sizeof good - 1, "good.csv", &t);
    mf_alloc_fail_after(0);
    if (!err) break;
    EXPECT(err == MF_ERR_MEMORY && !t, "n=%d: %s %s", n, mf_error_name(err), mf_error_last()->msg);
    EXPECT(mf_alloc_live() == live, "n=%d: leak of %ld blocks", n, mf_alloc_live() - live);
  }
  EXPECT(!err && t && t->n_rows == 3, "never succeeded");
  mf_table_destroy(&t);
  for (n = 1; n < 1000; ++n) {
    mf_alloc_fail_after(n);
    err = mf_recording_read_memory(many, len, "many.csv", &t);
    mf_alloc_fail_after(0);
    if (!err) break;
    EXPECT(err == MF_ERR_MEMORY && !t, "many n=%d: %s", n, mf_error_name(err));
    EXPECT(mf_alloc_live() == live, "many n=%d: leak", n);
  }
  EXPECT(!err && t && t->n_rows == 40, "many: never succeeded");
  mf_table_destroy(&t);
  for (n = 1; n < 1000; ++n) {
    mf_alloc_fail_after(n);
    err = mf_recording_read_memory(bad, sizeof bad - 1, "bad.csv", &t);
    mf_alloc_fail_after(0);
    EXPECT(err == MF_ERR_MEMORY || err == MF_ERR_INPUT, "bad n=%d: %s", n, mf_error_name(err));
    EXPECT(mf_alloc_live() == live && !t, "bad n=%d: leak", n);
    if (err == MF_ERR_INPUT) break;
  }
  path_join(path, sizeof path, work, "alloc.csv");
  write_file(path, good, sizeof good - 1);
  for (n = 1; n < 1000; ++n) {
    mf_alloc_fail_after(n);
    err = mf_recording_read(path, &t);
    mf_alloc_fail_after(0);
    if (!err) break;
    EXPECT(err == MF_ERR_MEMORY && !t, "file n=%d: %s", n, mf_error_name(err));
    EXPECT(mf_alloc_live() == live, "file n=%d: leak", n);
  }
  EXPECT(!err && t, "file: never succeeded");
  /* writer: a failed write leaves the old file and no temporary file */
  w = sample_table();
  live = mf_alloc_live();
  for (n = 1; n < 1000; ++n) {
    size_t m = 0;
    char *text;
    mf_alloc_fail_after(n);
    err = mf_table_write_csv(w, "comment", path);
    mf_alloc_fail_after(0);
    if (!err) break;
    EXPECT(err == MF_ERR_MEMORY, "write n=%d: %s", n, mf_error_name(err));
    text = slurp_file(path, &m);
    EXPECT(text && m == sizeof good - 1 && memcmp(text, good, m) == 0, "write n=%d clobbered the target", n);
    free(text);
    EXPECT(count_temp_files_in(work) == 0, "write n=%d: temporary file left", n);
    EXPECT(mf_alloc_live() == live, "write n=%d: leak", n);
  }
  EXPECT(!err, "write never succeeded");
  mf_table_destroy(&t);
  mf_table_destroy(&w);
  report("csv allocation-failure injection (read memory, read file, bad input, write): MF_ERR_MEMORY, no leak", ok);
}

static void test_atomic(void) {
  int ok = 1, err;
  char dir[4200], path[4300], want[4500], *text;
  size_t m = 0;
  mf_table *t = sample_table();
  struct stat st;
  FILE *f = NULL;
  char *tmp = NULL;
  static const char keep[] = "B_mT\n1\n";
  path_join(dir, sizeof dir, work, "atomic");
  mkdir(dir, 0755);
  path_join(path, sizeof path, dir, "out.csv");
  write_file(path, keep, sizeof keep - 1);

  /* refused before opening (infinite value): target untouched */
  t->data[1] = INFINITY;
  err = mf_table_write_csv(t, NULL, path);
  EXPECT(err == MF_ERR_USAGE, "infinite value written: %s", mf_error_name(err));
  snprintf(want, sizeof want, "%s: column \"fold1_deg\", row 1: value inf cannot be written (the format has no infinity)",
           path);
  EXPECT(strcmp(mf_error_last()->msg, want) == 0, "message \"%s\"", mf_error_last()->msg);
  t->data[1] = 0;
  text = slurp_file(path, &m);
  EXPECT(text && strcmp(text, keep) == 0, "target clobbered");
  free(text);

  /* caller failure (ok = 0): temp removed, target untouched */
  EXPECT(mf_atomic_open(path, &f, &tmp) == 0 && f && tmp, "open: %s", mf_error_last()->msg);
  if (f) {
    EXPECT(strncmp(tmp, path, strlen(path)) == 0 && strstr(tmp, ".tmp."), "temp name %s", tmp);
    fputs("half a file", f);
    EXPECT(count_temp_files_in(dir) == 1, "temp file not beside the target");
    EXPECT(mf_atomic_close(f, tmp, path, 0) == 0, "close(ok = 0)");
  }
  text = slurp_file(path, &m);
  EXPECT(text && strcmp(text, keep) == 0, "target clobbered by a failed write");
  free(text);
  EXPECT(count_temp_files_in(dir) == 0, "temp file left after failure");

  /* missing directory */
  path_join(path, sizeof path, work, "no-such-dir/out.csv");
  err = mf_table_write_csv(t, NULL, path);
  snprintf(want, sizeof want, "%s: cannot write: No such file or directory", path);
  EXPECT(err == MF_ERR_IO && strcmp(mf_error_last()->msg, want) == 0, "missing dir: %s", mf_error_last()->msg);

  /* the target is a directory: rename fails, temp removed, directory intact */
  path_join(path, sizeof path, dir, "sub");
  mkdir(path, 0755);
  err = mf_table_write_csv(t, NULL, path);
  snprintf(want, sizeof want, "%s: cannot write: Is a directory", path);
  EXPECT(err == MF_ERR_IO && strcmp(mf_error_last()->msg, want) == 0, "target dir: %s", mf_error_last()->msg);
  EXPECT(stat(path, &st) == 0 && S_ISDIR(st.st_mode), "directory replaced");
  EXPECT(count_temp_files_in(dir) == 0, "temp file left after a failed rename");

  /* unwritable directory (meaningless as root, who may write anywhere) */
  path_join(path, sizeof path, dir, "out.csv");
  if (geteuid() != 0) {
    chmod(dir, 0555);
    err = mf_table_write_csv(t, NULL, path);
    snprintf(want, sizeof want, "%s: cannot write: Permission denied", path);
    EXPECT(err == MF_ERR_IO && strcmp(mf_error_last()->msg, want) == 0, "read-only dir: %s", mf_error_last()->msg);
    chmod(dir, 0755);
    text = slurp_file(path, &m);
    EXPECT(text && strcmp(text, keep) == 0, "target clobbered in a read-only directory");
    free(text);
  } else {
    printf("  (running as root: read-only directory case skipped)\n");
  }

  /* success: replaced, no temp, mode not mkstemp's 0600 */
  EXPECT(mf_table_write_csv(t, NULL, path) == 0, "write: %s", mf_error_last()->msg);
  text = slurp_file(path, &m);
  EXPECT(text && strncmp(text, "B_mT,fold1_deg", 14) == 0, "target not replaced");
  free(text);
  EXPECT(count_temp_files_in(dir) == 0, "temp file left after success");
  EXPECT(stat(path, &st) == 0 && (st.st_mode & 0777) != 0600, "mode %o", (unsigned)(st.st_mode & 0777));

  /* mf_same_file */
  snprintf(want, sizeof want, "%s/./out.csv", dir);
  EXPECT(mf_same_file(path, want) == 1, "same file by two names");
  path_join(want, sizeof want, dir, "sub");
  EXPECT(mf_same_file(path, want) == 0, "different files");
  path_join(want, sizeof want, dir, "missing.csv");
  EXPECT(mf_same_file(path, want) == 0 && mf_same_file(want, want) == 0, "missing file");
  mf_table_destroy(&t);
  report("atomic writer: no temp file left, target kept on failure, mode, mf_same_file", ok);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s BAD_CORPUS_DIR WORK_DIR\n", argv[0]);
    return 2;
  }
  snprintf(work, sizeof work, "%s/csv-work", argv[2]);
  mkdir(work, 0755);
  test_round_trip();
  test_round_trip_precision();
  test_comments_blank_crlf();
  test_number_grammar();
  test_bad_corpus(argv[1]);
  test_io_errors();
  test_alloc_failures();
  test_atomic();
  return report_done();
}
