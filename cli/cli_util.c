/* The helpers every verb shares: exit codes and error lines, the usage error, numbers and field
 * sweeps, the checks of output paths, the shipped patterns.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _DEFAULT_SOURCE /* readlink, access, realpath, mkdir, PATH_MAX */
#include "cli.h"
#include "mf_sheet_io.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int cli_exit_code(int err) {
  switch (err) {
    case MF_OK: return 0;
    case MF_ERR_USAGE: return 1;
    case MF_ERR_INPUT:
    case MF_ERR_IO: return 2;
    default: return 3;
  }
}

static const char *current_verb;

void cli_set_verb(const char *verb) { current_verb = verb; }

/* " (magfold VERB --help)": where the usage of the verb being run is */
static void help_hint(void) {
  if (current_verb) fprintf(stderr, " (magfold %s --help)\n", current_verb);
  else fputs(" (magfold --help)\n", stderr);
}

int cli_fail(int err) {
  const mf_error *e = mf_error_last();
  if (err == MF_ERR_SOLVER) fprintf(stderr, "magfold: solver failure: %s\n", e->msg);
  else if (err == MF_ERR_MEMORY) fprintf(stderr, "magfold: out of memory: %s\n", e->msg);
  else if (err == MF_ERR_INTERNAL) fprintf(stderr, "magfold: internal error (%s:%d %s): %s\n", e->file, e->line, e->func, e->msg);
  else if (err == MF_ERR_USAGE) { fprintf(stderr, "magfold: %s", e->msg); help_hint(); }
  else fprintf(stderr, "%s\n", e->msg);
  return cli_exit_code(err);
}

int cli_usage_error(const char *fmt, ...) {
  va_list ap;
  fputs("magfold: ", stderr);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  help_hint();
  return 1;
}

int cli_parse_num(const char *s, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return end != s && *end == '\0' && errno == 0 && isfinite(*v);
}

#define USAGE(...) MF_ERROR(MF_ERR_USAGE, __VA_ARGS__)

int cli_parse_sweep(const char *opt, const char *s, double **values, int *n) {
  double a, b, st;
  char buf[256];
  *values = NULL;
  *n = 0;
  if (strlen(s) >= sizeof buf) return USAGE("%s: too long; expected FROM:TO:STEP in mT", opt);
  strcpy(buf, s);
  char *p1 = strchr(buf, ':'), *p2 = p1 ? strchr(p1 + 1, ':') : NULL;
  if (!p1 || !p2 || strchr(p2 + 1, ':')) return USAGE("%s %s: expected FROM:TO:STEP in mT (three numbers)", opt, s);
  *p1 = *p2 = '\0';
  if (!cli_parse_num(buf, &a) || !cli_parse_num(p1 + 1, &b) || !cli_parse_num(p2 + 1, &st))
    return USAGE("%s %s: expected FROM:TO:STEP in mT; \"%s\" is not a number", opt, s,
                 !cli_parse_num(buf, &a) ? buf : !cli_parse_num(p1 + 1, &b) ? p1 + 1 : p2 + 1);
  if (st == 0) return USAGE("%s %s: STEP must be nonzero (> 0 from a lower to a higher field, < 0 down)", opt, s);
  if (a > b && st > 0)
    return USAGE("%s %s: FROM > TO with a positive STEP never reaches TO; a descending sweep has STEP < 0 (%s:%s:%g)", opt,
                 s, buf, p1 + 1, -st);
  if (a < b && st < 0)
    return USAGE("%s %s: FROM < TO with a negative STEP never reaches TO; an ascending sweep has STEP > 0 (%s:%s:%g)", opt,
                 s, buf, p1 + 1, -st);
  double cnt = floor((b - a) / st + 1e-9) + 1;
  if (!(cnt <= CLI_MAX_FIELDS))
    return USAGE("%s %s: %.0f fields; at most %d (a larger STEP)", opt, s, cnt, CLI_MAX_FIELDS);
  int m = (int)cnt;
  *values = (double *)mf_malloc((size_t)m * sizeof(double));
  MF_CHECK(*values, MF_ERR_MEMORY, "%s: %d fields", opt, m);
  for (int i = 0; i < m; ++i) (*values)[i] = (a + i * st) * 1e-3;
  *n = m;
  return 0;
}

int cli_parse_list(const char *s, double **values, int *n) {
  int m = 1;
  for (const char *c = s; *c; ++c) m += *c == ',';
  *values = (double *)mf_malloc((size_t)m * sizeof(double));
  *n = 0;
  if (!*values) return 0;
  const char *c = s;
  for (int i = 0; i < m; ++i) {
    char buf[64];
    const char *e = strchr(c, ',');
    size_t len = e ? (size_t)(e - c) : strlen(c);
    if (len == 0 || len >= sizeof buf) { mf_free(*values); *values = NULL; return 0; }
    memcpy(buf, c, len);
    buf[len] = '\0';
    double v;
    if (!cli_parse_num(buf, &v)) { mf_free(*values); *values = NULL; return 0; }
    (*values)[i] = v * 1e-3;
    c = e ? e + 1 : c + len;
  }
  *n = m;
  return 1;
}

int cli_check_output(const char *out, const char *const *inputs) {
  for (int i = 0; inputs[i]; ++i)
    if (strcmp(out, inputs[i]) == 0 || mf_same_file(out, inputs[i]))
      MF_FAIL(MF_ERR_INPUT, "%s: refusing to overwrite an input file; choose another output name", out);
  return 0;
}

/* the extensions (lower case, without the dot) of each output kind, and how to say them */
static const struct {
  const char *ext[3], *what;
} out_kinds[] = {
    [CLI_OUT_CSV] = {{"csv"}, "a table is written as CSV: use a .csv name"},
    [CLI_OUT_PICTURE] = {{"png", "svg"}, "a picture is PNG or SVG: use a .png or .svg name"},
    [CLI_OUT_XML] = {{"xml"}, "a pattern is written as XML: use a .xml name"},
    [CLI_OUT_PATTERN] = {{"xml", "fold", "svg"}, "a pattern is XML, FOLD or SVG: use a .xml, .fold or .svg name"},
    [CLI_OUT_FOLD] = {{"fold"}, "FOLD frames: use a .fold name"},
    [CLI_OUT_JSON] = {{"json"}, "a report is JSON: use a .json name"},
    [CLI_OUT_MSH] = {{"msh"}, "a gmsh mesh: use a .msh name"},
    [CLI_OUT_VTU] = {{"vtu"}, "a VTU mesh: use a .vtu name"},
    [CLI_OUT_HTML] = {{"html", "htm"}, "the 3D viewer is an HTML page: use a .html name"},
    [CLI_OUT_DIR] = {{NULL}, NULL},
};

/* "-", or a path that is or leads to something other than a regular file or folder */
static int is_stream(const char *path) {
  struct stat st;
  if (strcmp(path, "-") == 0 || strncmp(path, "/dev/", 5) == 0 || strncmp(path, "/proc/", 6) == 0) return 1;
  return stat(path, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

static int ext_is(const char *path, const char *ext) {
  const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
  if (!dot || (slash && slash > dot) || dot == path || dot[-1] == '/') return 0;
  size_t n = strlen(ext);
  if (strlen(dot + 1) != n) return 0;
  for (size_t i = 0; i < n; ++i) {
    char c = dot[1 + i];
    if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
    if (c != ext[i]) return 0;
  }
  return 1;
}

/* make folder `dir` and its missing parents (mkdir -p); 0 or MF_ERR_IO naming opt and the folder */
static int make_folder(const char *opt, const char *path, const char *dir) {
  char buf[PATH_MAX];
  struct stat st;
  MF_CHECK(strlen(dir) < sizeof buf, MF_ERR_IO, "%s %s: path too long", opt, path);
  strcpy(buf, dir);
  for (char *c = buf + 1;; ++c) {
    if (*c != '/' && *c != '\0') continue;
    char keep = *c;
    *c = '\0';
    if (stat(buf, &st) != 0) {
      if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        MF_FAIL(MF_ERR_IO, "%s %s: cannot create the folder %s: %s", opt, path, buf, strerror(errno));
    } else if (!S_ISDIR(st.st_mode))
      MF_FAIL(MF_ERR_IO, "%s %s: %s is a file, not a folder", opt, path, buf);
    *c = keep;
    if (keep == '\0') break;
  }
  MF_CHECK(access(dir, W_OK | X_OK) == 0, MF_ERR_IO, "%s %s: cannot write in the folder %s: %s", opt, path, dir,
           strerror(errno));
  return 0;
}

int cli_check_outputs(const cli_output *outs, int n, const char *const *inputs) {
  struct stat st;
  for (int i = 0; i < n; ++i) {
    const cli_output *o = &outs[i];
    if (!o->path) continue;
    MF_CHECK(o->path[0] != '\0', MF_ERR_USAGE, "%s: the output name is empty", o->option);
    MF_CALL(cli_check_output(o->path, inputs));
    for (int j = 0; j < i; ++j)
      MF_CHECK(!outs[j].path || strcmp(outs[j].path, o->path) != 0, MF_ERR_USAGE, "%s %s: the same file as %s", o->option,
               o->path, outs[j].option);
    if (o->kind == CLI_OUT_DIR) {
      MF_CALL(make_folder(o->option, o->path, o->path));
      continue;
    }
    /* a stream ("-", a device, a FIFO, /dev/stdout): written in place in the kind's first
     * format (mf_atomic_open); only a kind of several formats needs its extension */
    if (is_stream(o->path)) {
      MF_CHECK(o->kind != CLI_OUT_PATTERN, MF_ERR_USAGE, "%s %s: a pattern's format comes from its extension; %s",
               o->option, o->path, out_kinds[o->kind].what);
      continue;
    }
    int ok = 0;
    for (int k = 0; k < 3 && out_kinds[o->kind].ext[k]; ++k) ok |= ext_is(o->path, out_kinds[o->kind].ext[k]);
    if (!ok) {
      const char *dot = strrchr(o->path, '.'), *slash = strrchr(o->path, '/');
      if (dot && (!slash || dot > slash + 1))
        MF_FAIL(MF_ERR_USAGE, "%s %s: unknown extension \"%s\"; %s", o->option, o->path, dot,
                out_kinds[o->kind].what);
      MF_FAIL(MF_ERR_USAGE, "%s %s: no extension; %s", o->option, o->path, out_kinds[o->kind].what);
    }
    if (stat(o->path, &st) == 0) {
      MF_CHECK(!S_ISDIR(st.st_mode), MF_ERR_IO, "%s %s: is a folder; give a file name", o->option, o->path);
      MF_CHECK(access(o->path, W_OK) == 0, MF_ERR_IO, "%s %s: not writable: %s", o->option, o->path, strerror(errno));
    }
    char dir[PATH_MAX];
    const char *slash = strrchr(o->path, '/');
    if (!slash) snprintf(dir, sizeof dir, ".");
    else if (slash == o->path) snprintf(dir, sizeof dir, "/");
    else snprintf(dir, sizeof dir, "%.*s", (int)(slash - o->path), o->path);
    MF_CALL(make_folder(o->option, o->path, dir));
  }
  return 0;
}

const char *cli_shipped_pattern(const char *argv0, const char *name) {
  static char path[PATH_MAX + 64];
  char exe[PATH_MAX / 2];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    exe[n] = '\0';
    char *slash = strrchr(exe, '/');
    if (slash) {
      *slash = '\0';
      static char real[PATH_MAX];
      snprintf(path, sizeof path, "%s/../patterns/%s", exe, name);  /* build/magfold -> patterns/ */
      if (access(path, R_OK) == 0) return realpath(path, real) ? real : path;
      snprintf(path, sizeof path, "%s/../share/magfold/patterns/%s", exe, name);
      if (access(path, R_OK) == 0) return realpath(path, real) ? real : path;
    }
  }
  (void)argv0;
  snprintf(path, sizeof path, "%s/patterns/%s", MF_SOURCE_DIR, name);
  return path;
}

/* t as a positive length with its unit (m, *abs_m) or a bare positive number (*bare); both 0
 * when it is neither */
static void tolerance_value(const char *t, double *abs_m, double *bare) {
  static const struct { const char *u; double m; } units[] = {{"mm", 1e-3}, {"um", 1e-6}, {"cm", 1e-2}, {"m", 1}, {"in", 0.0254}};
  char *end = NULL;
  errno = 0;
  double v = strtod(t, &end);
  *abs_m = *bare = 0;
  if (end == t || errno != 0 || !isfinite(v) || !(v > 0)) return;
  if (*end == '\0') *bare = v;
  for (size_t k = 0; k < sizeof units / sizeof units[0]; ++k)
    if (strcmp(end, units[k].u) == 0) *abs_m = v * units[k].m;
}

/* the index of "opt" in argv (its value after it), or 0; -1 after a usage error (no value) */
static int option_at(int argc, char **argv, const char *opt, const char *needs) {
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], opt) != 0) continue;
    if (i + 1 < argc) return i;
    cli_usage_error("%s needs %s", opt, needs);
    return -1;
  }
  return 0;
}

static void drop_two(int *argc, char **argv, int i) {
  for (int k = i; k + 2 < *argc; ++k) argv[k] = argv[k + 2];
  *argc -= 2;
  argv[*argc] = NULL;
}

int cli_take_flatten(int *argc, char **argv) {
  int i = option_at(*argc, argv, "--flatten", "a chord tolerance: a length such as 0.05mm");
  if (i <= 0) return i < 0;
  double m, bare;
  tolerance_value(argv[i + 1], &m, &bare);
  if (!(m > 0)) return cli_usage_error("--flatten \"%s\": expected a positive length with its unit (0.05mm, 20um)", argv[i + 1]);
  if (mf_svg_import_set_flatten(m) != 0) return cli_usage_error("--flatten \"%s\": %s", argv[i + 1], mf_error_last()->msg);
  drop_two(argc, argv, i);
  return 0;
}

int cli_take_snap(int *argc, char **argv) {
  int i = option_at(*argc, argv, "--snap",
                    "a tolerance: a length such as 0.01mm, or a fraction of the drawing's diagonal such as 1e-4");
  if (i <= 0) return i < 0;
  double abs_m, rel;
  tolerance_value(argv[i + 1], &abs_m, &rel);
  if (!(abs_m > 0) && !(rel > 0 && rel < 1))
    return cli_usage_error("--snap \"%s\": expected a positive length with its unit (0.01mm, 5um) or a fraction of the "
                           "drawing's diagonal below 1 (1e-4)", argv[i + 1]);
  if (!(abs_m > 0)) abs_m = 0;
  if (mf_sheet_import_set_snap(abs_m, abs_m > 0 ? 0 : rel) != 0)
    return cli_usage_error("--snap \"%s\": %s", argv[i + 1], mf_error_last()->msg);
  drop_two(argc, argv, i);
  return 0;
}
