/* magfold core: error codes, the check macros, the allocation hook.
 * Copyright (C) 2026 the magfold developers. SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_CORE_H
#define MF_CORE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Error codes: every library function returns 0 or one of these (negative). */
typedef enum {
  MF_OK = 0,
  MF_ERR_USAGE = -1,    /**< a caller passed arguments outside the contract */
  MF_ERR_INPUT = -2,    /**< bad input: file, format or values (CLI exit 2) */
  MF_ERR_SOLVER = -3,   /**< a solver did not converge (CLI exit 3) */
  MF_ERR_MEMORY = -4,   /**< an allocation failed */
  MF_ERR_IO = -5,       /**< a file could not be read or written (CLI exit 2) */
  MF_ERR_INTERNAL = -6  /**< a broken invariant: a bug */
} mf_errcode;

/** Statuses: what an internal numerical step found that is not an error. Positive, so that a
 *  status never reads as an mf_errcode (a bare -1 would be MF_ERR_USAGE): a helper returns 0,
 *  a status or an error code, and its caller tests the status by name and, when it gives up,
 *  records an error (MF_ERR_SOLVER with the reason). No public function returns a status. */
typedef enum {
  MF_NOT_CONVERGED = 1, /**< an iteration stopped without an equilibrium (cut the step back) */
  MF_SINGULAR = 2       /**< a factorization met a zero or non-finite pivot */
} mf_status;

/** The last error recorded by MF_CHECK (thread-local). */
typedef struct {
  int code;          /**< mf_errcode */
  const char *file;  /**< source file of the check that failed */
  int line;
  const char *func;
  char msg[1024];    /**< one line, no trailing newline */
} mf_error;

/** Record an error (printf-style message) and return @p code. */
int mf_error_set(int code, const char *file, int line, const char *func, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
/** The last recorded error; never NULL (code 0 when none). Owned by the library. */
const mf_error *mf_error_last(void);
/** Forget the last error. */
void mf_error_clear(void);
/** Name of an error code ("input", "solver", ...). */
const char *mf_error_name(int code);

/** Return the error from the current function when @p cond fails. */
#define MF_CHECK(cond, code, ...) \
  do { if (!(cond)) return mf_error_set((code), __FILE__, __LINE__, __func__, __VA_ARGS__); } while (0)
/** Set `err` and jump to `done` (the single exit) when @p cond fails. */
#define MF_CHECK_GOTO(cond, code, ...) \
  do { if (!(cond)) { err = mf_error_set((code), __FILE__, __LINE__, __func__, __VA_ARGS__); goto done; } } while (0)
/** Propagate a non-zero return code. */
#define MF_CALL(expr) do { int mf_call_e_ = (expr); if (mf_call_e_) return mf_call_e_; } while (0)
/** Propagate through `err` and `goto done`. */
#define MF_CALL_GOTO(expr) do { err = (expr); if (err) goto done; } while (0)
/** The error as an expression (record it with this file, line and function; its value is code):
 *  for an error kept in a variable on the way to the single exit. */
#define MF_ERROR(code, ...) mf_error_set((code), __FILE__, __LINE__, __func__, __VA_ARGS__)
/** Fail unconditionally: return the error from the current function. */
#define MF_FAIL(code, ...) return mf_error_set((code), __FILE__, __LINE__, __func__, __VA_ARGS__)
/** Fail unconditionally through `err` and `goto done`. */
#define MF_FAIL_GOTO(code, ...) \
  do { err = mf_error_set((code), __FILE__, __LINE__, __func__, __VA_ARGS__); goto done; } while (0)

/* ---- allocation: every allocation of the library goes through these ---- */

/** malloc/calloc/realloc/free through the one hook; mf_malloc(0) returns a valid pointer. */
void *mf_malloc(size_t size);
void *mf_calloc(size_t count, size_t size);
void *mf_realloc(void *ptr, size_t size);
void mf_free(void *ptr);
/** strdup through the hook. */
char *mf_strdup(const char *s);

/** Make the n-th allocation from now fail (n >= 1); 0 turns injection off.
 *  For tests (fault injection, as SQLite's faultsim). */
void mf_alloc_fail_after(long n);
/** Number of allocations the injection refused since the process started (a library that
 *  recovers from a refused allocation on its own, as CHOLMOD's orderings do, is told by it). */
long mf_alloc_refused(void);
/** Number of allocations made since the process started (for tests). */
long mf_alloc_count(void);
/** Number of live blocks (allocated and not yet freed) (for leak tests). */
long mf_alloc_live(void);

/** Bytes this process can still use: the smaller of what its address-space limit (RLIMIT_AS,
 *  less what is mapped now) and the machine's available memory leave; INFINITY when neither is
 *  known. *which (may be NULL) names the one that binds. */
double mf_memory_headroom(const char **which);

/** Monotonic wall-clock time in seconds from an arbitrary origin (for timings and progress). */
double mf_clock_seconds(void);

/** Allocate and check: sets err and jumps to done on failure. */
#define MF_MALLOC_GOTO(ptr, n, type) \
  do { (ptr) = (type *)mf_calloc((size_t)(n) > 0 ? (size_t)(n) : 1, sizeof(type)); \
       MF_CHECK_GOTO((ptr) != NULL, MF_ERR_MEMORY, "out of memory allocating %zu %s", (size_t)(n), #type); } while (0)

/* ---- constants ---- */
#define MF_PI 3.14159265358979323846
#define MF_MU0 (4.0e-7 * MF_PI) /* T m/A; close enough to the 2019 SI value (rel. 1e-10) */

#ifdef __cplusplus
}
#endif
#endif
