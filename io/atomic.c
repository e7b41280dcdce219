/* Atomic output: write "<path>.tmp.XXXXXX" beside the target, rename over it on success,
 * remove it on failure, so that an output file is never half-written.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_io.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/* Permissions of the new file: those of the file it replaces, else 0666 minus umask
 * (mkstemp creates 0600, which would surprise a user who shares results). */
static mode_t output_mode(const char *path) {
  struct stat st;
  mode_t mask;
  if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) return st.st_mode & 07777;
  mask = umask(022);
  umask(mask);
  return (mode_t)(0666 & ~mask);
}

int mf_atomic_open(const char *path, FILE **f, char **tmp_path) {
  int err = 0, fd = -1;
  char *tmp = NULL;
  size_t n;
  MF_CHECK(path && *path && f && tmp_path, MF_ERR_USAGE, "mf_atomic_open: no path or output pointers");
  *f = NULL;
  *tmp_path = NULL;
  n = strlen(path);
  tmp = (char *)mf_malloc(n + sizeof ".tmp.XXXXXX");
  MF_CHECK_GOTO(tmp != NULL, MF_ERR_MEMORY, "%s: cannot write: out of memory", path);
  memcpy(tmp, path, n);
  memcpy(tmp + n, ".tmp.XXXXXX", sizeof ".tmp.XXXXXX");
  fd = mkstemp(tmp);
  MF_CHECK_GOTO(fd >= 0, MF_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
  (void)fchmod(fd, output_mode(path)); /* best effort: the data matters more than the mode */
  *f = fdopen(fd, "wb");
  if (!*f) {
    int e = errno;
    close(fd);
    unlink(tmp);
    fd = -1;
    MF_CHECK_GOTO(0, MF_ERR_IO, "%s: cannot write: %s", path, strerror(e));
  }
  *tmp_path = tmp;
  tmp = NULL;
done:
  mf_free(tmp);
  return err;
}

int mf_atomic_close(FILE *f, char *tmp_path, const char *path, int ok) {
  int err = 0, e = 0;
  if (!f) {
    if (tmp_path) unlink(tmp_path);
    mf_free(tmp_path);
    MF_CHECK(!ok, MF_ERR_USAGE, "%s: mf_atomic_close: no open file", path ? path : "(null)");
    return 0;
  }
  errno = 0;
  if (ok) {
    if (fflush(f) != 0 || ferror(f)) e = errno ? errno : EIO;
  }
  if (fclose(f) != 0 && ok && !e) e = errno ? errno : EIO;
  if (!tmp_path) {
    MF_CHECK(!ok, MF_ERR_USAGE, "%s: mf_atomic_close: no temporary file name", path ? path : "(null)");
    return 0;
  }
  if (ok && !e && rename(tmp_path, path) != 0) e = errno;
  if (!ok || e) unlink(tmp_path);
  mf_free(tmp_path);
  /* ok = 0: the caller has recorded its own error; keep it. */
  MF_CHECK(!e, MF_ERR_IO, "%s: cannot write: %s", path, strerror(e));
  return err;
}

int mf_same_file(const char *a, const char *b) {
  struct stat sa, sb;
  if (!a || !b) return 0;
  if (stat(a, &sa) != 0 || stat(b, &sb) != 0) return 0;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

int mf_atomic_write(const char *path, mf_write_body_fn body, const void *ctx) {
  FILE *f = NULL;
  char *tmp = NULL;
  MF_CHECK(path != NULL && body != NULL, MF_ERR_USAGE, "mf_atomic_write: NULL argument");
  MF_CALL(mf_atomic_open(path, &f, &tmp));
  int err = body(f, ctx);
  if (!err && (fflush(f) != 0 || ferror(f)))
    err = mf_error_set(MF_ERR_IO, __FILE__, __LINE__, __func__, "%s: cannot write: %s", path, strerror(errno));
  int e2 = mf_atomic_close(f, tmp, path, err == 0);
  return err ? err : e2;
}
