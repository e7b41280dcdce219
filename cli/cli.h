/* The magfold command line: shared helpers of the verbs (module-private).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_CLI_H
#define MF_CLI_H

#include "mf_engine.h"
#include "mf_io.h"

/** Exit code of a library error code (docs/cli.md): 0, 1 usage, 2 bad input, 3 solver. */
int cli_exit_code(int err);
/** Print the last library error as one line on stderr and return its exit code. */
int cli_fail(int err);
/** Print "magfold: MESSAGE" on stderr and return 1 (usage). */
int cli_usage_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
/** Parse "FROM:TO:STEP" (mT) into a malloc'd list of T values. */
int cli_parse_sweep(const char *s, double **values, int *n);
/** Parse "a,b,c" (mT) into a malloc'd list of T values. */
int cli_parse_list(const char *s, double **values, int *n);
/** Refuse to write `out` when it names one of the inputs (NULL-terminated list). */
int cli_check_output(const char *out, const char *const *inputs);
/** Path of a shipped pattern (patterns/NAME) for `demo`; static buffer. */
const char *cli_shipped_pattern(const char *argv0, const char *name);

int cmd_info(int argc, char **argv);
int cmd_check(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_demo(int argc, char **argv);
int cmd_mesh(int argc, char **argv);
int cmd_fit(int argc, char **argv);
int cmd_diagnose(int argc, char **argv);
int cmd_synth(int argc, char **argv);
int cmd_design(int argc, char **argv);
int cmd_convert(int argc, char **argv);
/** Read a recording (CSV) and check its columns and values against what the model of pattern
 *  p predicts (mf_recording_check); *out: free with mf_table_destroy. */
int cli_read_recording(const char *path, const mf_pattern *p, mf_table **out);
/** Sheet patterns in info and check (cmd_sheet_info.c). */
void cli_sheet_info(const mf_pattern *p);
int cli_sheet_check(const mf_pattern *p, const char *src, int *warnings);

#endif
