/* Recordings and results as CSV (DESIGN §4): reader and writer.
 *
 * Reader: an optional UTF-8 byte-order mark; `#` comment lines and blank lines before the
 * header and between the header and the first data row (blank lines also later); one
 * header row; data rows with exactly as many cells as the header. Cells are separated by
 * commas, spaces and tabs around a cell are ignored, a cell may be double-quoted ("" for a
 * quote inside), CRLF line ends are accepted. An empty cell is a missing value (NaN).
 * Numbers are decimal (sign, digits, point, exponent), read in full; "nan", "inf", hex and
 * trailing text are rejected. Every message is one line "FILE:LINE: ...".
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_io.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define CSV_MAX_COLS 9999 /* mf_table_create's limit */
#define CSV_SHOW 40       /* characters of a bad cell quoted in a message */

/* ---------------------------------------------------------------- helpers */

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

static char ascii_lower(char c) { return (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c; }

static int ascii_casecmp(const char *a, const char *b) {
  for (; *a && *b; ++a, ++b)
    if (ascii_lower(*a) != ascii_lower(*b)) return 1;
  return *a != *b;
}

/* Copy s into out for a message: at most CSV_SHOW characters, control characters as '?'. */
static void show(const char *s, char *out, size_t cap) {
  size_t i = 0, n = 0;
  for (; s[n] && i + 4 < cap && n < CSV_SHOW; ++n)
    out[i++] = ((unsigned char)s[n] < 0x20 || s[n] == 0x7f) ? '?' : s[n];
  if (s[n] && i + 3 < cap) { memcpy(out + i, "...", 3); i += 3; }
  out[i] = '\0';
}

/* Strict decimal number: [+-] (d+ [. d*] | . d+) [(e|E) [+-] d+], nothing else.
 * Returns 0 (ok), 1 (not a number) or 2 (outside the range of a double). */
static int parse_number(const char *s, double *v) {
  const char *p = s;
  char *end = NULL;
  int digits = 0;
  if (*p == '+' || *p == '-') ++p;
  while (*p >= '0' && *p <= '9') { ++p; ++digits; }
  if (*p == '.') {
    ++p;
    while (*p >= '0' && *p <= '9') { ++p; ++digits; }
  }
  if (!digits) return 1;
  if (*p == 'e' || *p == 'E') {
    int ed = 0;
    ++p;
    if (*p == '+' || *p == '-') ++p;
    while (*p >= '0' && *p <= '9') { ++p; ++ed; }
    if (!ed) return 1;
  }
  if (*p) return 1;
  errno = 0;
  *v = strtod(s, &end);
  if (end != p) return 1; /* a locale with another decimal point */
  if (!isfinite(*v)) return 2;
  if (errno == ERANGE && fabs(*v) > 1.0) return 2;
  return 0;
}

/* Split line s in place into cells (NUL-terminated, trimmed, unquoted). Stores the first
 * `max` cell pointers; returns the number of cells, or -1 (unterminated quote) or -2 (text
 * after a closing quote) with *bad set to the 1-based cell number. */
static int split_cells(char *s, char **cells, int max, int *bad) {
  int n = 0;
  char *p = s;
  for (;;) {
    char *start, *end, sep;
    while (is_blank(*p)) ++p;
    if (*p == '"') {
      char *w = p + 1, *q = p + 1;
      start = w;
      for (;;) {
        if (!*q) { *bad = n + 1; return -1; }
        if (*q == '"' && q[1] == '"') { *w++ = '"'; q += 2; continue; }
        if (*q == '"') { ++q; break; }
        *w++ = *q++;
      }
      end = w;
      while (is_blank(*q)) ++q;
      if (*q && *q != ',') { *bad = n + 1; return -2; }
      p = q;
    } else {
      start = p;
      while (*p && *p != ',') ++p;
      end = p;
      while (end > start && is_blank(end[-1])) --end;
    }
    sep = *p;
    *end = '\0';
    if (n < max) cells[n] = start;
    ++n;
    if (sep != ',') break;
    ++p;
  }
  return n;
}

/* The columns of DESIGN §4 (fold<k>_deg apart), for the case check. */
static const char *const known_columns[] = {"B_mT", "tip_x_mm", "tip_y_mm", "tip_angle_deg", "disp_mm", "force_mN"};

/* When `name` is, ignoring case and a trailing "_sd", a known column, write its canonical
 * spelling to canon (MF_COLNAME_MAX bytes) and return 1; return 2 for fold0_deg. */
static int canonical_name(const char *name, char *canon) {
  char base[MF_COLNAME_MAX];
  size_t n = strlen(name);
  int sd = 0;
  if (n >= MF_COLNAME_MAX) return 0;
  memcpy(base, name, n + 1);
  if (n > 3 && ascii_casecmp(base + n - 3, "_sd") == 0) { sd = 1; base[n - 3] = '\0'; n -= 3; }
  for (size_t i = 0; i < sizeof known_columns / sizeof *known_columns; ++i)
    if (ascii_casecmp(base, known_columns[i]) == 0) {
      snprintf(canon, MF_COLNAME_MAX, "%s%s", known_columns[i], sd ? "_sd" : "");
      return 1;
    }
  if (n > 8 && ascii_casecmp(base + n - 4, "_deg") == 0 && ascii_lower(base[0]) == 'f' && ascii_lower(base[1]) == 'o' &&
      ascii_lower(base[2]) == 'l' && ascii_lower(base[3]) == 'd') {
    long k = 0;
    size_t i = 4;
    for (; i < n - 4; ++i) {
      if (base[i] < '0' || base[i] > '9') return 0; /* "fold_total_deg": someone's own column */
      if (k < 1000000) k = 10 * k + (base[i] - '0');
    }
    if (k == 0) return 2;
    if (k >= 1000000) return 0;
    snprintf(canon, MF_COLNAME_MAX, "fold%ld_deg%s", k, sd ? "_sd" : "");
    return 1;
  }
  return 0;
}

/* ---------------------------------------------------------------- reader */

/* Parse buf[0..len) (buf[len] == '\0'; modified in place) into a table. */
static int parse_csv(char *buf, size_t len, const char *file, mf_table **out) {
  int err = 0, n_cols = 0, header_line = 0, first_data_line = 0, line = 0, b_col = -1;
  char **cells = NULL;
  const char **names = NULL;
  double *row = NULL;
  mf_table *t = NULL;
  char *p = buf, *stop = buf + len;
  char shown[CSV_SHOW + 8];
  const char *nul = (const char *)memchr(buf, '\0', len);

  *out = NULL;
  if (nul) {
    int l = 1;
    for (const char *q = buf; q < nul; ++q) l += *q == '\n';
    MF_CHECK_GOTO(0, MF_ERR_INPUT, "%s:%d: contains a NUL byte; a recording is a text file", file, l);
  }
  if (len >= 3 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB && (unsigned char)p[2] == 0xBF) p += 3;

  while (p < stop) {
    char *s = p, *eol = (char *)memchr(p, '\n', (size_t)(stop - p));
    if (!eol) eol = stop;
    p = eol < stop ? eol + 1 : stop;
    *eol = '\0';
    ++line;
    while (is_blank(*s)) ++s;
    if (!*s) continue; /* blank line */
    if (*s == '#') {
      MF_CHECK_GOTO(!first_data_line, MF_ERR_INPUT,
                    "%s:%d: comment line after the first data row (line %d); comments must come before the data",
                    file, line, first_data_line);
      continue;
    }

    if (!header_line) { /* ---- the header row */
      int max = 1, bad = 0;
      header_line = line;
      for (const char *q = s; *q; ++q) max += *q == ',';
      MF_CHECK_GOTO(max <= CSV_MAX_COLS, MF_ERR_INPUT, "%s:%d: the header has %d columns, at most %d are supported",
                    file, line, max, CSV_MAX_COLS);
      MF_MALLOC_GOTO(cells, max + 1, char *);
      n_cols = split_cells(s, cells, max, &bad);
      MF_CHECK_GOTO(n_cols != -1, MF_ERR_INPUT, "%s:%d: header column %d: quote is not closed", file, line, bad);
      MF_CHECK_GOTO(n_cols != -2, MF_ERR_INPUT, "%s:%d: header column %d: text after the closing quote", file, line,
                    bad);
      for (int j = 0; j < n_cols; ++j) {
        char canon[MF_COLNAME_MAX];
        int c;
        MF_CHECK_GOTO(cells[j][0], MF_ERR_INPUT, "%s:%d: header column %d has no name%s", file, line, j + 1,
                      j == n_cols - 1 && j > 0 ? " (a trailing comma?)" : "");
        show(cells[j], shown, sizeof shown);
        MF_CHECK_GOTO(strlen(cells[j]) < MF_COLNAME_MAX, MF_ERR_INPUT,
                      "%s:%d: header column %d: name \"%s\" is longer than %d characters", file, line, j + 1, shown,
                      MF_COLNAME_MAX - 1);
        c = canonical_name(cells[j], canon);
        MF_CHECK_GOTO(c != 2, MF_ERR_INPUT, "%s:%d: column \"%s\": creases are numbered from 1 (fold1_deg, fold2_deg, ...)",
                      file, line, shown);
        MF_CHECK_GOTO(c == 0 || strcmp(canon, cells[j]) == 0, MF_ERR_INPUT,
                      "%s:%d: column \"%s\": did you mean \"%s\"? (column names are case-sensitive)", file, line, shown,
                      canon);
        for (int i = 0; i < j; ++i)
          MF_CHECK_GOTO(strcmp(cells[i], cells[j]) != 0, MF_ERR_INPUT,
                        "%s:%d: column \"%s\" appears twice (columns %d and %d)", file, line, shown, i + 1, j + 1);
        if (strcmp(cells[j], "B_mT") == 0) b_col = j;
      }
      if (b_col < 0) {
        char list[400];
        size_t used = 0;
        list[0] = '\0';
        for (int j = 0; j < n_cols; ++j) {
          size_t need = strlen(cells[j]) + 2;
          if (used + need + 5 >= sizeof list) { strcpy(list + used, ", ..."); break; }
          used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", j ? ", " : "", cells[j]);
        }
        MF_CHECK_GOTO(0, MF_ERR_INPUT, "%s:%d: no B_mT column (columns: %s)", file, line, list);
      }
      MF_MALLOC_GOTO(names, n_cols, const char *);
      for (int j = 0; j < n_cols; ++j) names[j] = cells[j];
      MF_CALL_GOTO(mf_table_create(n_cols, names, &t));
      MF_MALLOC_GOTO(row, n_cols, double);
      continue;
    }

    { /* ---- a data row */
      int bad = 0, n = split_cells(s, cells, n_cols, &bad);
      if (!first_data_line) first_data_line = line;
      MF_CHECK_GOTO(n != -1, MF_ERR_INPUT, "%s:%d: cell %d: quote is not closed", file, line, bad);
      MF_CHECK_GOTO(n != -2, MF_ERR_INPUT, "%s:%d: cell %d: text after the closing quote", file, line, bad);
      MF_CHECK_GOTO(n == n_cols, MF_ERR_INPUT, "%s:%d: row has %d cell%s, the header has %d", file, line, n,
                    n == 1 ? "" : "s", n_cols);
      for (int j = 0; j < n_cols; ++j) {
        int r;
        if (!cells[j][0]) {
          MF_CHECK_GOTO(j != b_col, MF_ERR_INPUT, "%s:%d: column \"B_mT\" is empty; every row needs a field value",
                        file, line);
          row[j] = NAN;
          continue;
        }
        r = parse_number(cells[j], &row[j]);
        if (r) show(cells[j], shown, sizeof shown);
        MF_CHECK_GOTO(r != 1, MF_ERR_INPUT, "%s:%d: column \"%s\": \"%s\" is not a number", file, line, t->names[j],
                      shown);
        MF_CHECK_GOTO(r != 2, MF_ERR_INPUT, "%s:%d: column \"%s\": %s is out of range", file, line, t->names[j],
                      shown);
      }
      MF_CALL_GOTO(mf_table_add_row(t, row, line));
    }
  }

  MF_CHECK_GOTO(header_line, MF_ERR_INPUT, "%s: %s", file,
                line ? "no header row, only comments and blank lines" : "empty file, expected a header row");
  MF_CHECK_GOTO(t->n_rows > 0, MF_ERR_INPUT, "%s:%d: no data rows after the header", file, header_line);
  *out = t;
  t = NULL;
done:
  mf_free(cells);
  mf_free(names);
  mf_free(row);
  mf_table_destroy(&t);
  return err;
}

int mf_recording_read_memory(const char *buf, size_t len, const char *name, mf_table **out) {
  int err = 0;
  char *copy = NULL;
  const char *file = name ? name : "(memory)";
  MF_CHECK(out && (buf || !len), MF_ERR_USAGE, "mf_recording_read_memory: no buffer or output pointer");
  *out = NULL;
  MF_CHECK(len <= (size_t)MF_MAX_INPUT_BYTES, MF_ERR_INPUT, "%s: %zu bytes, larger than the limit of %ld bytes", file,
           len, MF_MAX_INPUT_BYTES);
  copy = (char *)mf_malloc(len + 1);
  MF_CHECK_GOTO(copy != NULL, MF_ERR_MEMORY, "%s: out of memory copying %zu bytes", file, len);
  if (len) memcpy(copy, buf, len);
  copy[len] = '\0';
  MF_CALL_GOTO(parse_csv(copy, len, file, out));
done:
  mf_free(copy);
  return err;
}

int mf_recording_read(const char *path, mf_table **out) {
  int err = 0;
  FILE *f = NULL;
  char *buf = NULL;
  size_t len = 0, cap = 0;
  struct stat st;
  MF_CHECK(path && out, MF_ERR_USAGE, "mf_recording_read: no path or output pointer");
  *out = NULL;
  f = fopen(path, "rb");
  MF_CHECK_GOTO(f != NULL, MF_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
  if (fstat(fileno(f), &st) == 0) {
    MF_CHECK_GOTO(!S_ISDIR(st.st_mode), MF_ERR_IO, "%s: cannot read: %s", path, strerror(EISDIR));
    MF_CHECK_GOTO(!S_ISREG(st.st_mode) || st.st_size <= MF_MAX_INPUT_BYTES, MF_ERR_INPUT,
                  "%s: %lld bytes, larger than the limit of %ld bytes", path, (long long)st.st_size,
                  MF_MAX_INPUT_BYTES);
    if (S_ISREG(st.st_mode)) cap = (size_t)st.st_size + 1;
  }
  if (cap < 4096) cap = 4096;
  buf = (char *)mf_malloc(cap);
  MF_CHECK_GOTO(buf != NULL, MF_ERR_MEMORY, "%s: out of memory for %zu bytes", path, cap);
  for (;;) {
    size_t got;
    if (len + 1 >= cap) {
      size_t ncap = 2 * cap;
      char *nb;
      if (ncap > (size_t)MF_MAX_INPUT_BYTES + 2) ncap = (size_t)MF_MAX_INPUT_BYTES + 2;
      MF_CHECK_GOTO(len <= (size_t)MF_MAX_INPUT_BYTES, MF_ERR_INPUT, "%s: larger than the limit of %ld bytes", path,
                    MF_MAX_INPUT_BYTES);
      nb = (char *)mf_realloc(buf, ncap);
      MF_CHECK_GOTO(nb != NULL, MF_ERR_MEMORY, "%s: out of memory for %zu bytes", path, ncap);
      buf = nb;
      cap = ncap;
    }
    got = fread(buf + len, 1, cap - 1 - len, f);
    len += got;
    if (got == 0) break;
  }
  MF_CHECK_GOTO(!ferror(f), MF_ERR_IO, "%s: cannot read: %s", path, strerror(errno ? errno : EIO));
  MF_CHECK_GOTO(len <= (size_t)MF_MAX_INPUT_BYTES, MF_ERR_INPUT, "%s: larger than the limit of %ld bytes", path,
                MF_MAX_INPUT_BYTES);
  buf[len] = '\0';
  MF_CALL_GOTO(parse_csv(buf, len, path, out));
done:
  if (f) fclose(f);
  mf_free(buf);
  return err;
}

/* ---------------------------------------------------------------- writer */

static int needs_quotes(const char *s, int first) {
  size_t n = strlen(s);
  if (!n) return 0;
  if (strpbrk(s, ",\"")) return 1;
  if (is_blank(s[0]) || is_blank(s[n - 1])) return 1;
  return first && s[0] == '#';
}

static void write_name(FILE *f, const char *s, int first) {
  if (!needs_quotes(s, first)) { fputs(s, f); return; }
  fputc('"', f);
  for (; *s; ++s) {
    if (*s == '"') fputc('"', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

int mf_table_write_csv(const mf_table *t, const char *comment, const char *path) {
  int err = 0;
  FILE *f = NULL;
  char *tmp = NULL;
  MF_CHECK(t && path && t->n_cols > 0 && t->names && (t->data || !t->n_rows), MF_ERR_USAGE,
           "mf_table_write_csv: no table or path");
  for (int j = 0; j < t->n_cols; ++j)
    MF_CHECK(t->names[j][0] && !strpbrk(t->names[j], "\r\n"), MF_ERR_USAGE,
             "%s: column %d: name \"%.47s\" cannot be written (empty or with a line break)", path, j + 1, t->names[j]);
  for (int i = 0; i < t->n_rows; ++i)
    for (int j = 0; j < t->n_cols; ++j)
      MF_CHECK(!isinf(mf_table_get(t, i, j)), MF_ERR_USAGE,
               "%s: column \"%s\", row %d: value %g cannot be written (the format has no infinity)", path,
               t->names[j], i + 1, mf_table_get(t, i, j));

  MF_CALL_GOTO(mf_atomic_open(path, &f, &tmp));
  if (comment) {
    const char *c = comment;
    while (*c) {
      const char *e = strchr(c, '\n');
      size_t n = e ? (size_t)(e - c) : strlen(c);
      size_t m = n;
      if (m && c[m - 1] == '\r') --m;
      if (m) fprintf(f, "# %.*s\n", (int)m, c);
      else fputs("#\n", f);
      c += n;
      if (*c == '\n') ++c;
    }
  }
  for (int j = 0; j < t->n_cols; ++j) {
    if (j) fputc(',', f);
    write_name(f, t->names[j], j == 0);
  }
  fputc('\n', f);
  for (int i = 0; i < t->n_rows; ++i) {
    for (int j = 0; j < t->n_cols; ++j) {
      double v = mf_table_get(t, i, j);
      if (j) fputc(',', f);
      if (!isnan(v)) fprintf(f, "%.10g", v);
    }
    fputc('\n', f);
  }
done:
  if (f) {
    int e = mf_atomic_close(f, tmp, path, err == 0);
    if (!err) err = e;
  }
  return err;
}
