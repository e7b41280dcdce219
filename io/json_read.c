/* A small JSON reader (json_read.h): recursive descent with an explicit depth limit.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "json_read.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_core.h"

typedef struct {
  const char *p, *end, *name;
  int line;
  mf_jdoc *d;
} jp;

#define JBAD_MAX 1024 /* the length of mf_error.msg */

/* "NAME:LINE: JSON message" at the parser's line, into buf; returns buf */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static const char *at_line(const jp *P, char buf[JBAD_MAX], const char *fmt, ...) {
  char msg[300];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  snprintf(buf, JBAD_MAX, "%s:%d: JSON %s", P->name, P->line, msg);
  return buf;
}
/* A syntax error at the parser's line, recorded where it is found (the buffer is a compound literal). */
#define JBAD(P, ...) MF_ERROR(MF_ERR_INPUT, "%s", at_line((P), (char[JBAD_MAX]){0}, __VA_ARGS__))

static int new_node(jp *P, mf_jtype t, int *out) {
  mf_jdoc *d = P->d;
  if (d->n == d->cap) {
    int nc = d->cap ? 2 * d->cap : 256;
    mf_jnode *q = (mf_jnode *)mf_realloc(d->v, (size_t)nc * sizeof *q);
    MF_CHECK(q != NULL, MF_ERR_MEMORY, "%s: out of memory reading JSON (%d values)", P->name, nc);
    d->v = q;
    d->cap = nc;
  }
  mf_jnode *v = &d->v[d->n];
  memset(v, 0, sizeof *v);
  v->type = t;
  v->line = P->line;
  v->key = -1;
  v->first = -1;
  v->next = -1;
  *out = d->n++;
  return 0;
}

static int put_text(jp *P, const char *s, size_t n) {
  mf_jdoc *d = P->d;
  if (d->len + n + 1 > d->tcap) {
    size_t nc = d->tcap ? d->tcap : 1024;
    while (nc < d->len + n + 1) nc *= 2;
    char *q = (char *)mf_realloc(d->text, nc);
    MF_CHECK(q != NULL, MF_ERR_MEMORY, "%s: out of memory reading JSON strings", P->name);
    d->text = q;
    d->tcap = nc;
  }
  memcpy(d->text + d->len, s, n);
  d->len += n;
  return 0;
}

static void skip_ws(jp *P) {
  while (P->p < P->end) {
    char c = *P->p;
    if (c == '\n') ++P->line;
    else if (c != ' ' && c != '\t' && c != '\r') break;
    ++P->p;
  }
}

static int hex4(jp *P, unsigned *u) {
  *u = 0;
  for (int k = 0; k < 4; ++k) {
    if (P->p >= P->end) return JBAD(P, "string ends inside a \\u escape");
    char c = *P->p++;
    unsigned h = (c >= '0' && c <= '9') ? (unsigned)(c - '0') : (c >= 'a' && c <= 'f') ? (unsigned)(c - 'a' + 10)
                 : (c >= 'A' && c <= 'F') ? (unsigned)(c - 'A' + 10) : 16u;
    if (h == 16u) return JBAD(P, "\\u escape needs four hexadecimal digits");
    *u = *u * 16u + h;
  }
  return 0;
}

/* a string at P->p (after the opening quote) into the text buffer; *off its offset */
static int parse_string(jp *P, int *off) {
  *off = (int)P->d->len;
  MF_CHECK(P->d->len < 2147483000u, MF_ERR_INPUT, "%s: JSON strings too long", P->name);
  for (;;) {
    if (P->p >= P->end) return JBAD(P, "string is not closed (missing \")");
    const char *s = P->p;
    while (P->p < P->end && *P->p != '"' && *P->p != '\\' && (unsigned char)*P->p >= 0x20) ++P->p;
    MF_CALL(put_text(P, s, (size_t)(P->p - s)));
    if (P->p >= P->end) return JBAD(P, "string is not closed (missing \")");
    char c = *P->p++;
    if (c == '"') break;
    if (c != '\\') {
      --P->p;
      return JBAD(P, "string contains a control character (0x%02x); escape it", (unsigned)(unsigned char)c);
    }
    if (P->p >= P->end) return JBAD(P, "string ends after a backslash");
    char e = *P->p++;
    char ch;
    switch (e) {
      case '"': ch = '"'; break;
      case '\\': ch = '\\'; break;
      case '/': ch = '/'; break;
      case 'b': ch = '\b'; break;
      case 'f': ch = '\f'; break;
      case 'n': ch = '\n'; break;
      case 'r': ch = '\r'; break;
      case 't': ch = '\t'; break;
      case 'u': {
        unsigned u, lo;
        MF_CALL(hex4(P, &u));
        if (u >= 0xD800 && u <= 0xDBFF) {
          if (P->end - P->p < 2 || P->p[0] != '\\' || P->p[1] != 'u') return JBAD(P, "\\u%04X is a lone high surrogate", u);
          P->p += 2;
          MF_CALL(hex4(P, &lo));
          if (lo < 0xDC00 || lo > 0xDFFF) return JBAD(P, "\\u%04X is not followed by a low surrogate", u);
          u = 0x10000 + ((u - 0xD800) << 10) + (lo - 0xDC00);
        } else if (u >= 0xDC00 && u <= 0xDFFF) {
          return JBAD(P, "\\u%04X is a lone low surrogate", u);
        }
        if (u == 0) return JBAD(P, "string contains \\u0000, which magfold does not accept");
        char b[4];
        size_t nb;
        if (u < 0x80) { b[0] = (char)u; nb = 1; }
        else if (u < 0x800) { b[0] = (char)(0xC0 | (u >> 6)); b[1] = (char)(0x80 | (u & 0x3F)); nb = 2; }
        else if (u < 0x10000) {
          b[0] = (char)(0xE0 | (u >> 12)); b[1] = (char)(0x80 | ((u >> 6) & 0x3F)); b[2] = (char)(0x80 | (u & 0x3F)); nb = 3;
        } else {
          b[0] = (char)(0xF0 | (u >> 18)); b[1] = (char)(0x80 | ((u >> 12) & 0x3F));
          b[2] = (char)(0x80 | ((u >> 6) & 0x3F)); b[3] = (char)(0x80 | (u & 0x3F)); nb = 4;
        }
        MF_CALL(put_text(P, b, nb));
        continue;
      }
      default:
        return JBAD(P, "string has an unknown escape \\%c", (e >= 0x20 && e < 0x7f) ? e : '?');
    }
    MF_CALL(put_text(P, &ch, 1));
  }
  return put_text(P, "", 1);
}

static int parse_number(jp *P, double *v) {
  const char *s = P->p, *q = P->p;
  if (q < P->end && *q == '-') ++q;
  if (q >= P->end || *q < '0' || *q > '9') return JBAD(P, "expected a value (number, string, array, object, true, false, null)");
  if (*q == '0') ++q;
  else while (q < P->end && *q >= '0' && *q <= '9') ++q;
  if (q < P->end && *q == '.') {
    ++q;
    if (q >= P->end || *q < '0' || *q > '9') return JBAD(P, "number has no digits after its decimal point");
    while (q < P->end && *q >= '0' && *q <= '9') ++q;
  }
  if (q < P->end && (*q == 'e' || *q == 'E')) {
    ++q;
    if (q < P->end && (*q == '+' || *q == '-')) ++q;
    if (q >= P->end || *q < '0' || *q > '9') return JBAD(P, "number has no digits in its exponent");
    while (q < P->end && *q >= '0' && *q <= '9') ++q;
  }
  char tmp[64];
  size_t n = (size_t)(q - s);
  if (n >= sizeof tmp) { /* long digit strings: strtod needs a terminated copy */
    char *big = (char *)mf_malloc(n + 1);
    MF_CHECK(big != NULL, MF_ERR_MEMORY, "%s: out of memory reading a number", P->name);
    memcpy(big, s, n);
    big[n] = '\0';
    *v = strtod(big, NULL);
    mf_free(big);
  } else {
    memcpy(tmp, s, n);
    tmp[n] = '\0';
    *v = strtod(tmp, NULL);
  }
  if (!isfinite(*v)) return JBAD(P, "number %.*s is not a finite double", (int)(n < 40 ? n : 40), s);
  P->p = q;
  return 0;
}

static int parse_value(jp *P, int depth, int *out);

static int parse_container(jp *P, int depth, int obj, int self) {
  int last = -1;
  char close = obj ? '}' : ']';
  ++P->p;
  skip_ws(P);
  if (P->p < P->end && *P->p == close) { ++P->p; return 0; }
  for (;;) {
    int key = -1, child;
    skip_ws(P);
    if (obj) {
      if (P->p >= P->end || *P->p != '"') return JBAD(P, "expected a member name in double quotes");
      ++P->p;
      MF_CALL(parse_string(P, &key));
      skip_ws(P);
      if (P->p >= P->end || *P->p != ':') return JBAD(P, "expected ':' after the member name \"%.40s\"", P->d->text + key);
      ++P->p;
    }
    MF_CALL(parse_value(P, depth + 1, &child));
    P->d->v[child].key = key;
    if (last < 0) P->d->v[self].first = child;
    else P->d->v[last].next = child;
    last = child;
    P->d->v[self].n++;
    skip_ws(P);
    if (P->p >= P->end) return JBAD(P, "%s is not closed (missing '%c')", obj ? "object" : "array", close);
    if (*P->p == ',') { ++P->p; continue; }
    if (*P->p == close) { ++P->p; return 0; }
    return JBAD(P, "expected ',' or '%c' in %s", close, obj ? "an object" : "an array");
  }
}

static int parse_value(jp *P, int depth, int *out) {
  skip_ws(P);
  if (depth > MF_JSON_MAX_DEPTH) return JBAD(P, "nested deeper than %d levels", MF_JSON_MAX_DEPTH);
  if (P->p >= P->end) return JBAD(P, "ends where a value was expected");
  char c = *P->p;
  if (c == '{' || c == '[') {
    MF_CALL(new_node(P, c == '{' ? MF_JOBJ : MF_JARR, out));
    return parse_container(P, depth, c == '{', *out);
  }
  if (c == '"') {
    int off;
    ++P->p;
    MF_CALL(new_node(P, MF_JSTR, out));
    MF_CALL(parse_string(P, &off));
    P->d->v[*out].str = off;
    return 0;
  }
  static const char *const words[] = {"true", "false", "null"};
  for (int k = 0; k < 3; ++k) {
    size_t n = strlen(words[k]);
    if ((size_t)(P->end - P->p) >= n && memcmp(P->p, words[k], n) == 0) {
      MF_CALL(new_node(P, k == 2 ? MF_JNULL : MF_JBOOL, out));
      P->d->v[*out].num = k == 0;
      P->p += n;
      return 0;
    }
  }
  double v = 0;
  MF_CALL(parse_number(P, &v));
  MF_CALL(new_node(P, MF_JNUM, out));
  P->d->v[*out].num = v;
  return 0;
}

int mf_jdoc_parse(const char *buf, size_t len, const char *name, mf_jdoc *doc) {
  int err = 0, top = 0;
  jp P;
  MF_CHECK(doc != NULL && (buf != NULL || len == 0), MF_ERR_USAGE, "mf_jdoc_parse: NULL argument");
  memset(doc, 0, sizeof *doc);
  P.p = buf;
  P.end = buf + len;
  P.name = name ? name : "(memory)";
  P.line = 1;
  P.d = doc;
  if (len >= 3 && (unsigned char)buf[0] == 0xEF && (unsigned char)buf[1] == 0xBB && (unsigned char)buf[2] == 0xBF) P.p += 3;
  skip_ws(&P);
  if (P.p >= P.end) {
    err = JBAD(&P, "the file is empty; expected a JSON object");
    goto done;
  }
  MF_CALL_GOTO(parse_value(&P, 0, &top));
  skip_ws(&P);
  if (P.p < P.end) {
    err = JBAD(&P, "has more after the end of the top value");
    goto done;
  }
  return 0;
done:
  mf_jdoc_free(doc);
  return err;
}

void mf_jdoc_free(mf_jdoc *doc) {
  if (!doc) return;
  mf_free(doc->v);
  mf_free(doc->text);
  memset(doc, 0, sizeof *doc);
}

int mf_jdoc_member(const mf_jdoc *d, int o, const char *key, int *dup) {
  int found = -1;
  if (dup) *dup = -1;
  if (o < 0 || d->v[o].type != MF_JOBJ) return -1;
  for (int c = d->v[o].first; c >= 0; c = d->v[c].next)
    if (strcmp(d->text + d->v[c].key, key) == 0) {
      if (found < 0) found = c;
      else if (dup && *dup < 0) *dup = c;
    }
  return found;
}

const char *mf_jdoc_str(const mf_jdoc *d, int i) { return d->v[i].type == MF_JSTR ? d->text + d->v[i].str : ""; }
const char *mf_jdoc_key(const mf_jdoc *d, int i) { return d->v[i].key >= 0 ? d->text + d->v[i].key : ""; }

const char *mf_jtype_name(mf_jtype t) {
  switch (t) {
    case MF_JNULL: return "null";
    case MF_JBOOL: return "a boolean";
    case MF_JNUM: return "a number";
    case MF_JSTR: return "a string";
    case MF_JARR: return "an array";
    default: return "an object";
  }
}
