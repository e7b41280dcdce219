/* A small JSON reader (RFC 8259) for FOLD files: the whole document into an array of
 * nodes, with the source line of every value for messages. Internal to io/.
 *
 * Limits: nesting depth MF_JSON_MAX_DEPTH, input size MF_MAX_INPUT_BYTES (the caller's),
 * numbers must be finite doubles, strings valid JSON escapes (\uXXXX with surrogate pairs
 * into UTF-8; a lone surrogate or U+0000 is refused), no control characters in strings,
 * nothing after the top value but white space. Errors: MF_ERR_INPUT with
 * "NAME:LINE: JSON <what was expected>".
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_JSON_READ_H
#define MF_JSON_READ_H

#include "mf_private.h"

#include <stddef.h>

#define MF_JSON_MAX_DEPTH 64

typedef enum { MF_JNULL, MF_JBOOL, MF_JNUM, MF_JSTR, MF_JARR, MF_JOBJ } mf_jtype;

typedef struct {
  mf_jtype type;
  int line;
  double num;    /* MF_JNUM; MF_JBOOL: 0 or 1 */
  int str;       /* MF_JSTR: offset of the NUL-terminated string in the document's text */
  int key;       /* member of an object: offset of its key; -1 otherwise */
  int first;     /* MF_JARR / MF_JOBJ: first child, -1 when empty */
  int next;      /* next sibling, -1 at the end */
  int n;         /* number of children */
} mf_jnode;

typedef struct {
  mf_jnode *v;   /* v[0] is the top value */
  int n, cap;
  char *text;    /* strings and keys */
  size_t len, tcap;
} mf_jdoc;

/** Parse buf[len]; name is the file name in messages. *doc: mf_jdoc_free. */
int mf_jdoc_parse(const char *buf, size_t len, const char *name, mf_jdoc *doc);
void mf_jdoc_free(mf_jdoc *doc);
/** Member `key` of object node o: its index, -1 when absent. *dup (may be NULL) receives the
 *  index of a second member with that key, -1 when none. */
int mf_jdoc_member(const mf_jdoc *d, int o, const char *key, int *dup);
/** The string of node i (MF_JSTR) or key of member i. */
const char *mf_jdoc_str(const mf_jdoc *d, int i);
const char *mf_jdoc_key(const mf_jdoc *d, int i);
/** Name of a type for messages ("a number", "an array", ...). */
const char *mf_jtype_name(mf_jtype t);

#endif
