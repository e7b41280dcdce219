/* Shared harness of the file-writing tests (CSV, plots, JSON, panels): EXPECT inside a
 * named check that reports "ok - name" / "FAIL - name", and helpers for the files a test
 * writes (temporary-file count, existence, whole-file reads).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_TEST_FILES_H
#define MF_TEST_FILES_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int n_pass, n_fail;

/* Inside a check with a local `int ok = 1;`: print the failure and clear ok. */
#define EXPECT(cond, ...)                                   \
  do {                                                      \
    if (!(cond)) {                                          \
      printf("  FAIL %s:%d: ", __FILE__, __LINE__);         \
      printf(__VA_ARGS__);                                  \
      printf("\n");                                         \
      ok = 0;                                               \
    }                                                       \
  } while (0)

/* Close a named check. */
static inline void report(const char *name, int ok) {
  printf("%s - %s\n", ok ? "ok" : "FAIL", name);
  if (ok) ++n_pass; else ++n_fail;
}

/* The closing line and the exit status. */
static inline int report_done(void) {
  printf("%d passed, %d failed\n", n_pass, n_fail);
  return n_fail ? 1 : 0;
}

static inline void path_join(char *out, size_t cap, const char *a, const char *b) { snprintf(out, cap, "%s/%s", a, b); }

/* Number of entries in dir whose name contains ".tmp." (left-over atomic-write temporaries). */
static inline int count_temp_files_in(const char *dir) {
  DIR *d = opendir(dir);
  struct dirent *e;
  int n = 0;
  if (!d) return -1;
  while ((e = readdir(d)))
    if (strstr(e->d_name, ".tmp.")) ++n;
  closedir(d);
  return n;
}

static inline int file_exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* Whole file as a NUL-terminated string (malloc'd; free with free), NULL when unreadable;
 * *n (may be NULL) receives the byte count. */
static inline char *slurp_file(const char *path, size_t *n) {
  FILE *f = fopen(path, "rb");
  char *buf;
  long len;
  size_t got;
  if (!f) return NULL;
  if (fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
    fclose(f);
    return NULL;
  }
  buf = malloc((size_t)len + 1);
  if (!buf) {
    fclose(f);
    return NULL;
  }
  got = fread(buf, 1, (size_t)len, f);
  buf[got] = '\0';
  fclose(f);
  if (n) *n = got;
  return buf;
}

#endif
