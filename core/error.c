/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_core.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static _Thread_local mf_error last_error;

int mf_error_set(int code, const char *file, int line, const char *func, const char *fmt, ...) {
  va_list ap;
  last_error.code = code;
  last_error.file = file;
  last_error.line = line;
  last_error.func = func;
  va_start(ap, fmt);
  vsnprintf(last_error.msg, sizeof last_error.msg, fmt, ap);
  va_end(ap);
  for (char *p = last_error.msg; *p; ++p)  /* one line: fold newlines */
    if (*p == '\n' || *p == '\r') *p = ' ';
  return code;
}

const mf_error *mf_error_last(void) { return &last_error; }

void mf_error_clear(void) { memset(&last_error, 0, sizeof last_error); }

const char *mf_error_name(int code) {
  switch (code) {
    case MF_OK: return "ok";
    case MF_ERR_USAGE: return "usage";
    case MF_ERR_INPUT: return "input";
    case MF_ERR_SOLVER: return "solver";
    case MF_ERR_MEMORY: return "memory";
    case MF_ERR_IO: return "io";
    case MF_ERR_INTERNAL: return "internal";
    default: return "unknown";
  }
}
