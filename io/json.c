/* Streaming JSON writer for reports: pretty printed (2-space indents), written through
 * mf_atomic_open so that a report is never half-written.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_io.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define JSON_MAX_DEPTH 64

struct mf_json {
  FILE *f;
  char *tmp;                       /* temporary file beside the target (mf_malloc'd) */
  char *path;                      /* target (mf_malloc'd) */
  int depth;                       /* open containers */
  char kind[JSON_MAX_DEPTH];       /* '{' or '[' per open container */
  long count[JSON_MAX_DEPTH];      /* members written in each open container */
  int root_done;                   /* the one top-level value is complete */
  int failed;                      /* an earlier call failed: the output is incomplete */
};

static void put_indent(FILE *f, int depth) {
  for (int i = 0; i < depth; ++i) fputs("  ", f);
}

/* String literal with JSON escapes; UTF-8 bytes >= 0x80 pass through. */
static void put_string(FILE *f, const char *s) {
  fputc('"', f);
  for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
    switch (*p) {
      case '"': fputs("\\\"", f); break;
      case '\\': fputs("\\\\", f); break;
      case '\n': fputs("\\n", f); break;
      case '\r': fputs("\\r", f); break;
      case '\t': fputs("\\t", f); break;
      case '\b': fputs("\\b", f); break;
      case '\f': fputs("\\f", f); break;
      default:
        if (*p < 0x20) fprintf(f, "\\u%04x", (unsigned)*p);
        else fputc(*p, f);
    }
  }
  fputc('"', f);
}

static const char *what_name(const char *key) { return key ? key : "(no key)"; }

/* Check the context for a new value with `key` and write the separator, indent and key.
 * `what` names the value in messages. */
static int begin_value(mf_json *j, const char *key, const char *what) {
  MF_CHECK(j != NULL, MF_ERR_USAGE, "mf_json: %s written to a NULL writer", what);
  if (j->depth == 0) {
    if (j->root_done) j->failed = 1;
    MF_CHECK(!j->root_done, MF_ERR_USAGE, "%s: JSON %s \"%s\" after the top-level value was closed", j->path, what,
             what_name(key));
    if (key) j->failed = 1;
    MF_CHECK(!key, MF_ERR_USAGE, "%s: JSON %s with key \"%s\" at the top level (the top-level value has no key)",
             j->path, what, key);
  } else if (j->kind[j->depth - 1] == '[') {
    if (key) j->failed = 1;
    MF_CHECK(!key, MF_ERR_USAGE, "%s: JSON %s with key \"%s\" inside an array (keys are NULL in arrays)", j->path,
             what, key);
  } else {
    if (!key) j->failed = 1;
    MF_CHECK(key != NULL, MF_ERR_USAGE, "%s: JSON %s without a key inside an object", j->path, what);
  }
  if (j->depth > 0) {
    fputs(j->count[j->depth - 1] ? ",\n" : "\n", j->f);
    ++j->count[j->depth - 1];
    put_indent(j->f, j->depth);
  }
  if (key) {
    put_string(j->f, key);
    fputs(": ", j->f);
  }
  return 0;
}

/* After a scalar or a closed container. */
static void end_value(mf_json *j) {
  if (j->depth == 0) {
    j->root_done = 1;
    fputc('\n', j->f);
  }
}

int mf_json_open(const char *path, mf_json **out) {
  int err = 0;
  mf_json *j = NULL;
  MF_CHECK(out != NULL, MF_ERR_USAGE, "mf_json_open: no output pointer");
  *out = NULL;
  MF_CHECK(path && *path, MF_ERR_USAGE, "mf_json_open: no path");
  MF_MALLOC_GOTO(j, 1, mf_json);
  j->path = mf_strdup(path);
  MF_CHECK_GOTO(j->path != NULL, MF_ERR_MEMORY, "%s: cannot write: out of memory", path);
  MF_CALL_GOTO(mf_atomic_open(path, &j->f, &j->tmp));
  *out = j;
  j = NULL;
done:
  if (j) {
    mf_free(j->path);
    mf_free(j);
  }
  return err;
}

static int begin_container(mf_json *j, const char *key, char kind) {
  const char *what = kind == '{' ? "object" : "array";
  MF_CHECK(j != NULL, MF_ERR_USAGE, "mf_json: %s begun on a NULL writer", what);
  if (j->depth >= JSON_MAX_DEPTH) j->failed = 1;
  MF_CHECK(j->depth < JSON_MAX_DEPTH, MF_ERR_USAGE, "%s: JSON %s \"%s\" nested deeper than %d levels", j->path, what,
           what_name(key), JSON_MAX_DEPTH);
  MF_CALL(begin_value(j, key, what));
  fputc(kind, j->f);
  j->kind[j->depth] = kind;
  j->count[j->depth] = 0;
  ++j->depth;
  return 0;
}

int mf_json_begin_object(mf_json *j, const char *key) { return begin_container(j, key, '{'); }

int mf_json_begin_array(mf_json *j, const char *key) { return begin_container(j, key, '['); }

int mf_json_end(mf_json *j) {
  char kind;
  MF_CHECK(j != NULL, MF_ERR_USAGE, "mf_json_end: NULL writer");
  if (j->depth == 0) j->failed = 1;
  MF_CHECK(j->depth > 0, MF_ERR_USAGE, "%s: mf_json_end with no open object or array", j->path);
  kind = j->kind[--j->depth];
  if (j->count[j->depth]) {
    fputc('\n', j->f);
    put_indent(j->f, j->depth);
  }
  fputc(kind == '{' ? '}' : ']', j->f);
  end_value(j);
  return 0;
}

int mf_json_number(mf_json *j, const char *key, double v) {
  MF_CALL(begin_value(j, key, "number"));
  if (!isfinite(v)) fputs("null", j->f);
  else if (v == floor(v) && fabs(v) < 9007199254740992.0) fprintf(j->f, "%.0f", v == 0 ? 0.0 : v); /* exact integers */
  else fprintf(j->f, "%.10g", v);
  end_value(j);
  return 0;
}

int mf_json_int(mf_json *j, const char *key, long v) {
  MF_CALL(begin_value(j, key, "integer"));
  fprintf(j->f, "%ld", v);
  end_value(j);
  return 0;
}

int mf_json_string(mf_json *j, const char *key, const char *s) {
  MF_CALL(begin_value(j, key, "string"));
  if (s) put_string(j->f, s);
  else fputs("null", j->f);
  end_value(j);
  return 0;
}

int mf_json_bool(mf_json *j, const char *key, int v) {
  MF_CALL(begin_value(j, key, "boolean"));
  fputs(v ? "true" : "false", j->f);
  end_value(j);
  return 0;
}

int mf_json_null(mf_json *j, const char *key) {
  MF_CALL(begin_value(j, key, "null"));
  fputs("null", j->f);
  end_value(j);
  return 0;
}

int mf_json_close(mf_json **jp, int ok) {
  int err = 0, e;
  mf_json *j;
  MF_CHECK(jp != NULL, MF_ERR_USAGE, "mf_json_close: no writer pointer");
  j = *jp;
  *jp = NULL;
  if (!j) {
    MF_CHECK(!ok, MF_ERR_USAGE, "mf_json_close: NULL writer");
    return 0;
  }
  if (ok) {
    if (j->failed)
      err = MF_ERROR(MF_ERR_USAGE, "%s: JSON not written: an earlier call on this writer failed", j->path);
    else if (j->depth > 0)
      err = MF_ERROR(MF_ERR_USAGE, "%s: JSON not written: %d object(s) or array(s) still open", j->path, j->depth);
    else if (!j->root_done)
      err = MF_ERROR(MF_ERR_USAGE, "%s: JSON not written: no value was written", j->path);
  }
  e = mf_atomic_close(j->f, j->tmp, j->path, ok && !err);
  if (!err) err = e;
  mf_free(j->path);
  mf_free(j);
  return err;
}
