/* Atomic output. A regular file (or a symbolic link to one) is written to a temporary file in
 * the target's own directory and renamed over it on success, removed on failure, so an output
 * is never half-written. What is not a regular file (a device such as /dev/null, a FIFO, a
 * terminal, /dev/stdout and everything under /dev and /proc) is written in place: renaming
 * over it would replace the special file with a regular one. "-" is standard output.
 *
 * Temporary names are "<name>.tmp.<pid>.XXXXXX" (the name shortened to keep within NAME_MAX).
 * The files being written are registered, so a signal handler can remove them
 * (mf_atomic_cleanup_signal), and a run that writes a target first removes the temporary
 * files of that target left by processes that no longer exist (killed with SIGKILL).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _GNU_SOURCE /* renameat2 */

#include "mf_io.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/types.h>
#include <unistd.h>

#define TMP_TAG ".tmp."
#define ATOMIC_MAX 32 /* outputs open at once (a verb writes them one after the other) */

/* Outputs being written. `live` is set last and cleared first, so a signal handler sees
 * either nothing or complete names. */
typedef struct {
  volatile sig_atomic_t live;
  FILE *f;
  int direct;                /* written in place: no temporary file */
  int is_dir;                /* a temporary directory (mf_atomic_dir_begin) */
  char tmp[PATH_MAX];
  char target[PATH_MAX];     /* what the temporary file replaces (symbolic links resolved) */
} atomic_entry;
static atomic_entry open_[ATOMIC_MAX];
static FILE *data_out_;    /* where "-" writes: standard output unless mf_atomic_set_stdout moved it */

void mf_atomic_set_stdout(FILE *f) { data_out_ = f; }

static atomic_entry *entry_new(void) {
  for (int i = 0; i < ATOMIC_MAX; ++i)
    if (!open_[i].live && !open_[i].f && !open_[i].tmp[0]) return &open_[i];
  return NULL;
}

static atomic_entry *entry_of(FILE *f) {
  for (int i = 0; i < ATOMIC_MAX; ++i)
    if (open_[i].f == f && f) return &open_[i];
  return NULL;
}

static void entry_free(atomic_entry *e) {
  e->live = 0;
  e->f = NULL;
  e->direct = e->is_dir = 0;
  e->tmp[0] = e->target[0] = '\0';
}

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

/* 1 when path is to be written in place: it exists and is not a regular file or directory,
 * or it lies in /dev or /proc (/dev/stdout -> /proc/self/fd/1 -> a pipe, a terminal, or the
 * very file a shell redirected to, which a rename would take away from under it). */
static int write_in_place(const char *path, const char *resolved) {
  struct stat st;
  if (strncmp(resolved, "/dev/", 5) == 0 || strncmp(resolved, "/proc/", 6) == 0) return 1;
  if (strncmp(path, "/dev/", 5) == 0 || strncmp(path, "/proc/", 6) == 0) return 1;
  return stat(path, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

/* The file a write to path replaces: path with its symbolic links resolved when it exists
 * (a link to a regular file: the file is replaced, the link stays), else path. */
static void resolve_target(const char *path, char *out) {
  char buf[PATH_MAX];
  if (realpath(path, buf)) snprintf(out, PATH_MAX, "%s", buf);
  else snprintf(out, PATH_MAX, "%s", path);
}

/* Split target into its directory ("." when none) and base name. */
static void split_path(const char *target, char *dir, const char **base) {
  const char *slash = strrchr(target, '/');
  if (!slash) { strcpy(dir, "."); *base = target; return; }
  size_t n = (size_t)(slash - target);
  if (n == 0) n = 1; /* "/x" */
  memcpy(dir, target, n);
  dir[n] = '\0';
  *base = slash + 1;
}

/* The temporary name's stem "<dir>/<base, shortened>.tmp." for target; returns its length. */
static size_t tmp_stem(const char *target, char *stem, size_t cap) {
  char dir[PATH_MAX];
  const char *base;
  split_path(target, dir, &base);
  /* NAME_MAX minus ".tmp." (5), a pid (<= 10), "." and "XXXXXX" */
  int keep = (int)strlen(base);
  if (keep > NAME_MAX - 22) keep = NAME_MAX - 22;
  int n = snprintf(stem, cap, "%s/%.*s" TMP_TAG, dir, keep, base);
  return n < 0 ? 0 : (size_t)n;
}

/* Remove the temporary files (and directories) of target left by processes that are gone. */
static void remove_stale(const char *target) {
  char stem[PATH_MAX], dir[PATH_MAX];
  const char *base;
  size_t n = tmp_stem(target, stem, sizeof stem);
  if (!n || n >= sizeof stem) return;
  split_path(stem, dir, &base);
  size_t nb = strlen(base);
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *de;
  while ((de = readdir(d)) != NULL) {
    if (strncmp(de->d_name, base, nb) != 0) continue;
    char *end = NULL;
    long pid = strtol(de->d_name + nb, &end, 10);
    if (pid <= 0 || !end || *end != '.' || strlen(end + 1) != 6) continue;
    if (pid == (long)getpid() || kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;  /* still running */
    char path[PATH_MAX];
    if (snprintf(path, sizeof path, "%s/%s", dir, de->d_name) >= (int)sizeof path) continue;
    struct stat st;
    if (lstat(path, &st) != 0) continue;
    if (S_ISDIR(st.st_mode)) mf_remove_tree(path);
    else if (S_ISREG(st.st_mode)) unlink(path);
  }
  closedir(d);
}

int mf_atomic_open(const char *path, FILE **f, char **tmp_path) {
  int err = 0, fd = -1;
  atomic_entry *e = NULL;
  MF_CHECK(path && *path && f && tmp_path, MF_ERR_USAGE, "mf_atomic_open: no path or output pointers");
  *f = NULL;
  *tmp_path = NULL;
  e = entry_new();
  MF_CHECK(e != NULL, MF_ERR_USAGE, "%s: more than %d outputs open at once", path, ATOMIC_MAX);
  if (strcmp(path, "-") == 0) {
    e->direct = 1;
    e->f = data_out_ ? data_out_ : stdout;
  } else {
    resolve_target(path, e->target);
    if (write_in_place(path, e->target)) {
      struct stat st, so;
      e->direct = 1;
      if (stat(path, &st) == 0 && fstat(1, &so) == 0 && st.st_dev == so.st_dev && st.st_ino == so.st_ino) {
        e->f = data_out_ ? data_out_ : stdout;    /* /dev/stdout: the stream itself, at its offset */
      } else {
        /* append: a /dev/fd/N or /proc path to a regular file is not truncated under its owner */
        e->f = fopen(path, "ab");
        MF_CHECK_GOTO(e->f != NULL, MF_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
      }
    } else {
      remove_stale(e->target);
      size_t n = tmp_stem(e->target, e->tmp, sizeof e->tmp);
      MF_CHECK_GOTO(n > 0 && n + 24 < sizeof e->tmp, MF_ERR_IO, "%s: cannot write: the name is too long", path);
      snprintf(e->tmp + n, sizeof e->tmp - n, "%ld.XXXXXX", (long)getpid());
      e->live = 1;                                     /* the handler may now remove e->tmp */
      fd = mkstemp(e->tmp);
      MF_CHECK_GOTO(fd >= 0, MF_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
      (void)fchmod(fd, output_mode(e->target)); /* best effort: the data matters more than the mode */
      e->f = fdopen(fd, "wb");
      if (!e->f) {
        int en = errno;
        close(fd);
        unlink(e->tmp);
        MF_CHECK_GOTO(0, MF_ERR_IO, "%s: cannot write: %s", path, strerror(en));
      }
    }
  }
  /* the caller's handle on the temporary name: a copy ("" when written in place) */
  *tmp_path = (char *)mf_malloc(strlen(e->tmp) + 1);
  if (!*tmp_path) {
    if (e->f && !e->direct) fclose(e->f);
    if (e->tmp[0]) unlink(e->tmp);
    MF_CHECK_GOTO(0, MF_ERR_MEMORY, "%s: cannot write: out of memory", path);
  }
  strcpy(*tmp_path, e->tmp);
  *f = e->f;
  e = NULL;
done:
  if (e) entry_free(e);
  return err;
}

int mf_atomic_close(FILE *f, char *tmp_path, const char *path, int ok) {
  int e = 0;
  atomic_entry *a = entry_of(f);
  if (!f || !a) {
    if (tmp_path && *tmp_path) unlink(tmp_path);
    mf_free(tmp_path);
    MF_CHECK(!ok, MF_ERR_USAGE, "%s: mf_atomic_close: no open file", path ? path : "(null)");
    return 0;
  }
  errno = 0;
  if (ok && (fflush(f) != 0 || ferror(f))) e = errno ? errno : EIO;
  int standard = f == stdout || f == data_out_;
  if (!standard && fclose(f) != 0 && ok && !e) e = errno ? errno : EIO;
  if (!a->direct) {
    if (ok && !e && rename(a->tmp, a->target) != 0) e = errno;
    if (!ok || e) unlink(a->tmp);
  }
  entry_free(a);
  mf_free(tmp_path);
  /* ok = 0: the caller has recorded its own error; keep it. */
  MF_CHECK(!e, MF_ERR_IO, "%s: cannot write: %s", path, strerror(e));
  return 0;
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
    err = MF_ERROR(MF_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
  int e2 = mf_atomic_close(f, tmp, path, err == 0);
  return err ? err : e2;
}

/* ---- sets of files: a directory swapped in whole ---- */

int mf_remove_tree(const char *path) {
  struct stat st;
  if (lstat(path, &st) != 0) return errno == ENOENT ? 0 : -1;
  if (!S_ISDIR(st.st_mode)) return unlink(path);
  DIR *d = opendir(path);
  if (!d) return -1;
  struct dirent *de;
  int rc = 0;
  while ((de = readdir(d)) != NULL) {
    if (strcmp(de->d_name, ".") == 0 || strcmp(de->d_name, "..") == 0) continue;
    char sub[PATH_MAX];
    if (snprintf(sub, sizeof sub, "%s/%s", path, de->d_name) >= (int)sizeof sub) { rc = -1; continue; }
    if (mf_remove_tree(sub) != 0) rc = -1;
  }
  closedir(d);
  return rmdir(path) == 0 ? rc : -1;
}

int mf_atomic_dir_begin(const char *dir, char **tmp_dir) {
  int err = 0;
  atomic_entry *e = NULL;
  struct stat st;
  MF_CHECK(dir && *dir && tmp_dir, MF_ERR_USAGE, "mf_atomic_dir_begin: no directory");
  *tmp_dir = NULL;
  MF_CHECK(stat(dir, &st) != 0 || S_ISDIR(st.st_mode), MF_ERR_IO, "%s: exists and is not a directory", dir);
  e = entry_new();
  MF_CHECK(e != NULL, MF_ERR_USAGE, "%s: more than %d outputs open at once", dir, ATOMIC_MAX);
  char clean[PATH_MAX];
  size_t n = strlen(dir);
  MF_CHECK_GOTO(n < sizeof clean, MF_ERR_IO, "%s: the name is too long", dir);
  memcpy(clean, dir, n + 1);
  while (n > 1 && clean[n - 1] == '/') clean[--n] = '\0';       /* "out/" -> "out" */
  resolve_target(clean, e->target);
  remove_stale(e->target);
  n = tmp_stem(e->target, e->tmp, sizeof e->tmp);
  MF_CHECK_GOTO(n > 0 && n + 24 < sizeof e->tmp, MF_ERR_IO, "%s: the name is too long", dir);
  snprintf(e->tmp + n, sizeof e->tmp - n, "%ld.XXXXXX", (long)getpid());
  e->is_dir = 1;
  e->live = 1;
  MF_CHECK_GOTO(mkdtemp(e->tmp) != NULL, MF_ERR_IO, "%s: cannot create the directory: %s", dir, strerror(errno));
  (void)chmod(e->tmp, output_mode(e->target) | 0111);
  *tmp_dir = (char *)mf_malloc(strlen(e->tmp) + 1);
  if (!*tmp_dir) {
    rmdir(e->tmp);
    MF_CHECK_GOTO(0, MF_ERR_MEMORY, "%s: out of memory", dir);
  }
  strcpy(*tmp_dir, e->tmp);
  e = NULL;
done:
  if (e) entry_free(e);
  return err;
}

int mf_atomic_dir_end(char *tmp_dir, const char *dir, int ok) {
  atomic_entry *a = NULL;
  int e = 0;
  for (int i = 0; i < ATOMIC_MAX && tmp_dir; ++i)
    if (open_[i].is_dir && strcmp(open_[i].tmp, tmp_dir) == 0) a = &open_[i];
  if (!a) {
    mf_free(tmp_dir);
    MF_CHECK(!ok, MF_ERR_USAGE, "%s: mf_atomic_dir_end: no directory begun", dir ? dir : "(null)");
    return 0;
  }
  if (ok) {
    struct stat st;
    if (stat(a->target, &st) == 0) {
      /* swap the new set in whole (Linux renameat2), then remove the old set, now at tmp */
      if (renameat2(AT_FDCWD, a->tmp, AT_FDCWD, a->target, RENAME_EXCHANGE) != 0) e = errno;
    } else if (rename(a->tmp, a->target) != 0) e = errno;
  }
  mf_remove_tree(a->tmp);   /* the old set after a swap, the new one on failure */
  entry_free(a);
  mf_free(tmp_dir);
  MF_CHECK(!e, MF_ERR_IO, "%s: cannot replace the directory: %s", dir, strerror(e));
  return 0;
}

/* ---- signals ---- */

/* Remove a temporary directory's files and the directory with system calls only (the
 * handler may have interrupted malloc, so no opendir): getdents64 into a stack buffer. */
struct linux_dirent64 {
  unsigned long long d_ino;
  long long d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  char d_name[];
};

static void remove_dir_signal_safe(const char *path) {
  int fd = open(path, O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    char buf[4096];
    for (int pass = 0; pass < 1000; ++pass) {
      long n = syscall(SYS_getdents64, fd, buf, sizeof buf);
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        struct linux_dirent64 *de = (struct linux_dirent64 *)(void *)(buf + off);
        if (strcmp(de->d_name, ".") != 0 && strcmp(de->d_name, "..") != 0) unlinkat(fd, de->d_name, 0);
        off += de->d_reclen;
      }
    }
    close(fd);
  }
  rmdir(path);
}

void mf_atomic_cleanup_signal(void) {
  for (int i = 0; i < ATOMIC_MAX; ++i) {
    if (!open_[i].live) continue;
    if (open_[i].is_dir) remove_dir_signal_safe(open_[i].tmp);
    else unlink(open_[i].tmp);
  }
}
