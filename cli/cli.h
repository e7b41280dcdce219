/* The magfold command line: shared helpers of the verbs (module-private).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_CLI_H
#define MF_CLI_H

#include "mf_engine.h"
#include "mf_io.h"

#include <stddef.h>
#include <stdio.h>

/** Exit code of a library error code (docs/cli.md): 0, 1 usage, 2 bad input, 3 solver. */
int cli_exit_code(int err);
/** Print the last library error as one line on stderr and return its exit code. */
int cli_fail(int err);
/** The verb being run (main sets it), named in usage errors: "(magfold VERB --help)". */
void cli_set_verb(const char *verb);
/** Print "magfold: MESSAGE (magfold VERB --help)" on stderr and return 1 (usage). */
int cli_usage_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
/** Take "--snap TOL" out of argv (argc updated) and set the drawing tolerance of imports:
 *  TOL with a length unit (mm, um, cm, m, in: "0.01mm") is absolute, a bare number a fraction
 *  of the drawing's diagonal ("1e-4"). Returns 0, or 1 after a usage error. */
int cli_take_snap(int *argc, char **argv);
/** Take "--flatten TOL" out of argv (argc updated) and set the chord tolerance to which SVG
 *  curves are flattened (a length with its unit: "0.05mm"). Returns 0, or 1 after a usage error. */
int cli_take_flatten(int *argc, char **argv);
/** 1 when s is a whole finite number (strtod, nothing after it), *v its value. */
int cli_parse_num(const char *s, double *v);
/** At most this many fields in one --field sweep. */
#define CLI_MAX_FIELDS 100000
/** Parse "FROM:TO:STEP" (mT) into a malloc'd list of T values (*values: mf_free). STEP may be
 *  negative for a descending sweep; it must lead from FROM to TO. opt names the option in the
 *  message ("--field"). Returns 0 or MF_ERR_USAGE with a message saying what is wrong. */
int cli_parse_sweep(const char *opt, const char *s, double **values, int *n);
/** Parse "a,b,c" (mT) into a malloc'd list of T values. */
int cli_parse_list(const char *s, double **values, int *n);
/** Refuse to write `out` when it names one of the inputs (NULL-terminated list). */
int cli_check_output(const char *out, const char *const *inputs);

/** What an output path holds, which decides the extensions it may have. */
typedef enum {
  CLI_OUT_CSV,      /**< .csv: results, recordings */
  CLI_OUT_PICTURE,  /**< .png or .svg */
  CLI_OUT_XML,      /**< .xml: a pattern file */
  CLI_OUT_PATTERN,  /**< .xml, .fold or .svg: a pattern in any of its formats */
  CLI_OUT_FOLD,     /**< .fold */
  CLI_OUT_JSON,     /**< .json */
  CLI_OUT_MSH,      /**< .msh */
  CLI_OUT_VTU,      /**< .vtu: one file */
  CLI_OUT_HTML,     /**< .html: the 3D viewer */
  CLI_OUT_DIR       /**< a folder (made when missing) */
} cli_out_kind;

/** One output of a verb: the option that names it ("-o", "--plot"), its path (NULL: not asked). */
typedef struct {
  const char *option, *path;
  cli_out_kind kind;
} cli_output;

/** Check every output before any computation (one helper for every verb): it names no input
 *  (`inputs`: NULL-terminated) and no other output, its extension fits its kind, its folder
 *  exists or is made (and a DIR output is made), it is writable and not a folder (files).
 *  Returns 0, MF_ERR_USAGE (a wrong extension), MF_ERR_INPUT (an input named) or MF_ERR_IO. */
int cli_check_outputs(const cli_output *outs, int n, const char *const *inputs);

/** The model options of the command line (cli/model_opts.c): --engine, --plane, --method,
 *  --magnetization, --dof-density, --air-box, --mss-tol, --links, --arc-length, --arc-step,
 *  --arc-max-steps. The verbs that build a model come in two families, which take different
 *  sets of these and word a bad value differently. */
typedef enum {
  CLI_MODEL_SIMULATE,  /**< simulate, demo: every model option; values checked after the arguments */
  CLI_MODEL_RECORDING  /**< fit, diagnose, synth: --engine, --plane, --method, --dof-density, --links;
                            each value checked as it is read */
} cli_model_verbs;

/** Number of model options that take a value (the size of cli_model_args.value). */
#define CLI_MODEL_N_VALUES 13

/** The model options of one command line: as given, and their checked values. */
typedef struct {
  cli_model_verbs verbs;
  const char *value[CLI_MODEL_N_VALUES]; /**< each option's value as given (NULL: not given) */
  int arc_length;                        /**< --arc-length given */
  int no_contact;                        /**< --no-contact given (sheets: faces pass through each other) */
  /* checked values (cli_model_arg, cli_model_check); 0 when not given */
  int links;                             /**< --links (default 100) */
  int fe, plane_stress, follow_rotation, mss, arc_max_steps;
  int layers;                            /**< --layers N: N (N > 0) or -1 (--layers 0: none) */
  int dim;                               /**< --dim 2 or 3 (0: not given, 2D) */
  double size_mm;                        /**< --size MM: the 3D element size (0: from --layers) */
  double dof_density, air_box[2], mss_tol, arc_step;
} cli_model_args;

/** No model option given yet (links 100), for the verbs of the family `verbs`. */
void cli_model_args_init(cli_model_args *m, cli_model_verbs verbs);
/** argv[*i] when it is one of the family's model options: its value taken (*i advanced past it)
 *  and returns 1, with *rc 0 or the exit code of the usage error printed (a missing value, or a
 *  bad one when the family checks values as read). Returns 0 (and *rc 0) for any other argument. */
int cli_model_arg(cli_model_args *m, int argc, char **argv, int *i, int *rc);
/** After the arguments: the values not checked yet and the options' combinations (--method
 *  needs --engine fe, ...). Returns 0 or the exit code of the usage error printed. */
int cli_model_check(cli_model_args *m);
/** The mf_model_options the checked options ask for (the defaults elsewhere). */
void cli_model_options(const cli_model_args *m, mf_model_options *mo);

/** The usage text of a verb (NULL: every verb in short), or NULL for an unknown verb. */
const char *cli_verb_usage(const char *verb);
/** The effect catalog as `magfold help effects` prints it. */
void cli_print_effects(FILE *f);
int cmd_help(int argc, char **argv);
/** Path of a shipped pattern (patterns/NAME) for `demo`, resolved (no "build/.."); static buffer. */
const char *cli_shipped_pattern(const char *argv0, const char *name);

/** Progress on stderr (cli/progress.c): on only when stderr is a terminal and not quiet. */
typedef struct {
  const char *what;  /**< "field", "candidate", "LM iteration", ... */
  int on, shown;
  double t0, last;
} cli_progress;
void cli_progress_begin(cli_progress *p, const char *what, int quiet);
/** An mf_progress_fn: ctx is the cli_progress; total <= 0 when the end is not known. */
int cli_progress_update(void *ctx, int done, int total);
void cli_progress_end(cli_progress *p);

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
/** m: the sheet's model for the hinge stiffnesses (NULL: not shown). */
void cli_sheet_info(const mf_pattern *p, const mf_model *m);
int cli_sheet_check(const mf_pattern *p, const char *src, int *warnings);

#endif
