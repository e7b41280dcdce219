/* magfold simulate, magfold demo.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _DEFAULT_SOURCE /* isatty */
#include "cli.h"
#include "mf_fe_io.h"
#include "mf_sheet_io.h"
#include "mf_view_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
  const char *pattern, *out, *plot, *compare, *shape, *at, *field;
  int quiet;
  cli_model_args model;                                      /* --engine, --links, FE and arc-length options */
  const char *vtu;                                           /* FE, sheets: VTU steps */
  const char *fold;                                          /* sheets: FOLD frames of the folded states */
  const char *plot_folds;                                    /* fold angles vs field (sheets: --plot is the sheet) */
  const char *html;                                          /* the interactive 3D viewer of every step */
  const char *verb;                                          /* "demo" for the demo (NULL: simulate) */
  int mesh_error;                                            /* FE: the sweep again on a mesh 2x finer */
} sim_args;

/* The --vtu directory as one set: written into a new directory that then replaces dir whole,
 * so an interrupted run leaves the old set and a shorter run leaves no steps of a longer one. */
static int write_vtu_set(mf_model *m, const mf_result *r, const char *dir, int sheet, int mss) {
  char *tmp = NULL;
  MF_CALL(mf_atomic_dir_begin(dir, &tmp));
  int err = sheet && mf_model_options_of(m)->dim != 3 ? mf_sheet_write_vtu(mf_model_sheet(m), r->state, r->B, r->n_rows, tmp)
                                                      : mf_fe_write_sweep(m, r, tmp);    /* bar-and-hinge or 3D FE */
  if (!err && mss) err = mf_mss_write_sweep(m, r, tmp);
  int e2 = mf_atomic_dir_end(tmp, dir, err == 0);
  return err ? err : e2;
}

/* FOLD file with the crease pattern and one frame per solved row (3D vertices, fold angles). */
static int write_fold_frames(const mf_model *m, const mf_pattern *p, const mf_result *r, const char *path, int print) {
  int err = 0, nv = mf_model_sheet_n_vertices(m);
  double *xyz = NULL;
  MF_CHECK(nv == mf_sheet_n_vertices(mf_pattern_sheet(p)), MF_ERR_INTERNAL,
           "--fold: the model has %d vertices, the pattern %d", nv, mf_sheet_n_vertices(mf_pattern_sheet(p)));
  MF_MALLOC_GOTO(xyz, (size_t)r->n_rows * 3 * (size_t)nv, double);
  for (int i = 0; i < r->n_rows; ++i) MF_CALL_GOTO(mf_model_sheet_coords(m, r, i, xyz + (size_t)i * 3 * (size_t)nv));
  MF_CALL_GOTO(mf_fold_write_frames(path, p, r->n_rows, r->B, xyz, r->fold));
  if (print) printf("wrote %s (%d folded frames)\n", path, r->n_rows);
done:
  mf_free(xyz);
  return err;
}

static int parse_sim_args(int argc, char **argv, sim_args *a) {
  memset(a, 0, sizeof *a);
  cli_model_args_init(&a->model, CLI_MODEL_SIMULATE);
  for (int i = 1; i < argc; ++i) {
    const char *s = argv[i];
    const char **dst = NULL;
    int rc;
    if (cli_model_arg(&a->model, argc, argv, &i, &rc)) {
      if (rc) return rc;
      continue;
    }
    if (strcmp(s, "-o") == 0) dst = &a->out;
    else if (strcmp(s, "--plot") == 0) dst = &a->plot;
    else if (strcmp(s, "--compare") == 0) dst = &a->compare;
    else if (strcmp(s, "--shape") == 0) dst = &a->shape;
    else if (strcmp(s, "--at") == 0) dst = &a->at;
    else if (strcmp(s, "--field") == 0) dst = &a->field;
    else if (strcmp(s, "--vtu") == 0) dst = &a->vtu;
    else if (strcmp(s, "--fold") == 0) dst = &a->fold;
    else if (strcmp(s, "--plot-folds") == 0) dst = &a->plot_folds;
    else if (strcmp(s, "--html") == 0) dst = &a->html;
    else if (strcmp(s, "--quiet") == 0 || strcmp(s, "-q") == 0) { a->quiet = 1; continue; }
    else if (strcmp(s, "--mesh-error") == 0) { a->mesh_error = 1; continue; }
    else if (s[0] == '-' && s[1]) return cli_usage_error("simulate: unknown option %s", s);
    else if (!a->pattern) { a->pattern = s; continue; }
    else return cli_usage_error("simulate: unexpected argument \"%s\"", s);
    if (i + 1 >= argc) return cli_usage_error("%s needs a value", s);
    *dst = argv[++i];
  }
  if (!a->pattern) return cli_usage_error("simulate needs a PATTERN file");
  int rc = cli_model_check(&a->model);
  if (rc) return rc;
  if (a->mesh_error && !a->model.fe) return cli_usage_error("--mesh-error needs --engine fe (a mesh to refine)");
  if (a->mesh_error && a->model.arc_length)
    return cli_usage_error("--mesh-error and --arc-length: the two meshes' paths have no common rows to compare");
  return 0;
}

/* arc-length path: the limit points (field, crease angles), bifurcation hints and the path's end */
static void print_arc_summary(const mf_result *r, double B_end, FILE *f) {
  int nc = r->n_creases, n_lim = 0, n_unst = 0;
  for (int i = 0; i < r->n_rows; ++i) {
    n_unst += r->n_negative[i] > 0;
    if (r->event[i] == MF_EVENT_LIMIT) {
      fprintf(f, "limit point %d at B = %.6g mT (dB/ds changes sign: the path turns back in field; a sweep past it snaps):", ++n_lim,
              r->B[i] * 1e3);
      for (int k = 0; k < nc && k < 8; ++k) fprintf(f, " fold%d %.4f deg", k + 1, r->fold[i * nc + k] * 180.0 / MF_PI);
      fprintf(f, "%s\n", nc > 8 ? " ..." : "");
    } else if (r->event[i] == MF_EVENT_BRANCH && i > 0)
      fprintf(f, "bifurcation hint between B = %.6g and %.6g mT: the Hessian's negative eigenvalues went from %d to %d "
                 "without a limit point\n", r->B[i - 1] * 1e3, r->B[i] * 1e3, r->n_negative[i - 1], r->n_negative[i]);
  }
  fprintf(f, "arc-length path: %d points in path order, %d limit point%s, %d unstable point%s", r->n_rows, n_lim,
          n_lim == 1 ? "" : "s", n_unst, n_unst == 1 ? "" : "s");
  if (r->n_rows > 0 && r->B[r->n_rows - 1] != B_end)
    fprintf(f, "; stopped at B = %.6g mT before the end field %.6g mT (--arc-max-steps)", r->B[r->n_rows - 1] * 1e3, B_end * 1e3);
  fputs("\n", f);
}

/* v as printed with `decimals` decimals: a value that rounds to zero shows as 0, not -0 */
static double z(double v, int decimals) { return fabs(v) < 0.5 * pow(10.0, -decimals) ? 0.0 : v; }

static void print_table(const mf_result *r, const char *csv, FILE *f) {
  int nc = r->n_creases, tip = r->n_rows == 0 || !isnan(r->tip[0]);  /* sheets have no tip */
  fprintf(f, "%8s", "B [mT]");
  for (int k = 0; k < nc && k < 8; ++k) fprintf(f, "  fold%d [deg]", k + 1);
  if (tip) fprintf(f, "  %10s %10s", "tip x [mm]", "tip y [mm]");
  if (r->has_force) fprintf(f, "  %10s", "F [mN]");
  fprintf(f, "  %9s\n", "stability");
  for (int i = 0; i < r->n_rows; ++i) {
    fprintf(f, "%8.2f", z(r->B[i] * 1e3, 2));
    for (int k = 0; k < nc && k < 8; ++k) fprintf(f, "  %11.3f", z(r->fold[i * nc + k] * 180.0 / MF_PI, 3));
    if (tip) fprintf(f, "  %10.3f %10.3f", z(r->tip[2 * i] * 1e3, 3), z(r->tip[2 * i + 1] * 1e3, 3));
    if (r->has_force) fprintf(f, "  %10.4f", z(r->force[2 * i + r->force_component] * 1e3, 4));
    if (isnan(r->min_eig[i]))   /* the engine counts negative pivots only (3D FE); -1: no tangent factored */
      fprintf(f, "  %9s%s\n", r->n_negative[i] > 0 ? "neg. piv." : r->n_negative[i] == 0 ? "stable" : "-",
              r->n_negative[i] > 0 ? " UNSTABLE" : "");
    else
      fprintf(f, "  %9.3g%s\n", r->min_eig[i], r->n_negative[i] > 0 ? " UNSTABLE" : "");
  }
  if (nc > 8) {
    char which[32];
    if (nc == 9) snprintf(which, sizeof which, "crease 9");
    else snprintf(which, sizeof which, "creases 9-%d", nc);
    if (csv) fprintf(f, "(%s: in %s)\n", which, csv);
    else fprintf(f, "(%s not shown: -o FILE.csv writes every crease)\n", which);
  }
}

static void print_events(const mf_result *r) {
  for (int i = 0; i < r->n_rows; ++i) {
    double B = r->B[i] * 1e3, Bp = i > 0 ? r->B[i - 1] * 1e3 : 0.0;
    switch (r->event[i]) {
      case MF_EVENT_SNAP:
        if (i == 0)
          fprintf(stderr, "magfold: note: at the first field (%.4g mT) the equilibrium lies far from the undeformed "
                          "state (reached by load stepping; smallest scaled Hessian eigenvalue %.3g)\n", B, r->min_eig[i]);
        else
          fprintf(stderr, "magfold: warning: the stable branch was lost between %.4g and %.4g mT: the structure snaps "
                          "(the state jumps; smallest scaled Hessian eigenvalue after the jump %.3g)\n", Bp, B, r->min_eig[i]);
        break;
      case MF_EVENT_BIFURCATION:
        fprintf(stderr, "magfold: warning: at %.4g mT the continued state became unstable (symmetric bifurcation); "
                        "the stable branch was followed\n", B);
        break;
      case MF_EVENT_UNSTABLE:
        fprintf(stderr, "magfold: warning: the state at %.4g mT is an unstable equilibrium (%d negative Hessian "
                        "eigenvalue%s)\n", B, r->n_negative[i], r->n_negative[i] == 1 ? "" : "s");
        break;
      default: break;
    }
  }
}

/* Indices of the rows nearest to the requested fields (or first / middle / last). */
/* Rows to draw: the nearest solved field to each --at value (else four spread over the sweep).
 * note (may be NULL): where to say which fields were drawn when they differ from those asked for. */
static int pick_rows(const mf_result *r, const char *at, int *rows, int max, FILE *note) {
  int n = 0;
  if (at) {
    double *v = NULL;
    int nv = 0, differ = 0;
    if (!cli_parse_list(at, &v, &nv)) return -1;
    for (int j = 0; j < nv && n < max; ++j) {
      int best = 0;
      for (int i = 1; i < r->n_rows; ++i)
        if (fabs(r->B[i] - v[j]) < fabs(r->B[best] - v[j])) best = i;
      rows[n++] = best;
      differ |= fabs(r->B[best] - v[j]) > 1e-9 * fmax(fabs(v[j]), 1e-3);
    }
    if (note && (differ || nv > max)) {
      fprintf(note, "--at %s: drew B =", at);
      for (int j = 0; j < n; ++j) fprintf(note, "%s %.4g", j ? "," : "", r->B[rows[j]] * 1e3);
      if (nv > max) fprintf(note, " mT (the nearest solved fields; the first %d of %d)\n", max, nv);
      else fprintf(note, " mT (the nearest solved fields)\n");
    }
    mf_free(v);
  } else {
    int cand[4] = {0, r->n_rows / 3, (2 * r->n_rows) / 3, r->n_rows - 1};
    for (int j = 0; j < 4; ++j)
      if (n == 0 || cand[j] != rows[n - 1]) rows[n++] = cand[j];
  }
  return n;
}

static int write_shapes(const mf_model *m, const mf_result *r, const char *at, const char *path, const char *title,
                        FILE *note) {
  int rows[16], err = 0, ns = 0;
  mf_shape shapes[16];
  int n = pick_rows(r, at, rows, 16, note);
  MF_CHECK(n >= 0, MF_ERR_USAGE, "--at %s: expected B1,B2,... in mT", at);
  memset(shapes, 0, sizeof shapes);
  for (int i = 0; i < n; ++i) {
    MF_CALL_GOTO(mf_model_shape(m, r, rows[i], &shapes[i]));
    ns++;
  }
  MF_CALL_GOTO(mf_plot_shapes(shapes, ns, title, path));
done:
  for (int i = 0; i < ns; ++i) mf_shape_free(&shapes[i]);
  return err;
}

/* One run of simulate (or demo): its pattern, sweep, model, result and tables; sim_done frees them. */
typedef struct {
  const sim_args *a;
  int print, fe, sheet, mss;
  mf_pattern *p;
  mf_model *m;
  mf_result *r;
  mf_table *t, *rec;
  double *B;                 /* [nB] T: the fields asked for */
  int nB;
  int solve_err;             /* the solver failed after some rows: they are written, then this is returned */
  mf_error solve_error;      /* its message */
} sim_run;

static int sim_done(sim_run *s, int err) {
  mf_free(s->B);
  mf_table_destroy(&s->t);
  mf_table_destroy(&s->rec);
  mf_result_destroy(&s->r);
  mf_model_destroy(&s->m);
  mf_pattern_destroy(&s->p);
  return err;
}

/* The sweep parsed, the outputs checked, the pattern and the recording read, the fields. */
static int sim_read(sim_run *s) {
  int err = 0;
  const sim_args *a = s->a;
  const char *inputs[3] = {a->pattern, a->compare, NULL};
  const cli_output outs[] = {{"-o", a->out, CLI_OUT_CSV}, {"--plot", a->plot, CLI_OUT_PICTURE},
                             {"--shape", a->shape, CLI_OUT_PICTURE}, {"--fold", a->fold, CLI_OUT_FOLD},
                             {"--plot-folds", a->plot_folds, CLI_OUT_PICTURE}, {"--vtu", a->vtu, CLI_OUT_DIR},
                             {"--html", a->html, CLI_OUT_HTML}};
  if (a->field) MF_CALL_GOTO(cli_parse_sweep("--field", a->field, &s->B, &s->nB));   /* the arguments, then the outputs */
  for (size_t i = 0; i < sizeof outs / sizeof *outs; ++i)   /* an input named as output: refused before reading */
    if (outs[i].path) MF_CALL_GOTO(cli_check_output(outs[i].path, inputs));
  MF_CALL_GOTO(mf_pattern_read_any(a->pattern, &s->p));
  s->fe = a->model.fe;
  s->sheet = mf_pattern_sheet(s->p) != NULL;
  MF_CHECK_GOTO(!a->vtu || s->fe || s->sheet, MF_ERR_USAGE, "--vtu needs --engine fe or a sheet pattern");
  MF_CHECK_GOTO(!a->fold || s->sheet, MF_ERR_USAGE, "--fold needs a sheet pattern (FOLD frames of the folded sheet)");
  MF_CALL_GOTO(cli_check_outputs(outs, (int)(sizeof outs / sizeof *outs), inputs));
  if (a->compare) MF_CALL_GOTO(cli_read_recording(a->compare, s->p, &s->rec));
  if (!a->field) {
    const mf_field *f = mf_pattern_field(s->p);
    MF_CHECK_GOTO(f->n_values > 0, MF_ERR_INPUT, "%s: the pattern has no <field> values; give --field FROM:TO:STEP",
                  a->pattern);
    s->nB = f->n_values;
    MF_MALLOC_GOTO(s->B, s->nB, double);
    memcpy(s->B, f->values, (size_t)s->nB * sizeof *s->B);
  }
done:
  return err;
}

/* The faces' contact: the rows where pairs are active, the last row's pairs and force. */
static void print_contact(const mf_model *m, const mf_result *r, FILE *f) {
  int first = -1, n_last = 0, n_max = 0;
  double F_last = 0.0, F_max = 0.0;
  for (int row = 0; row < r->n_rows; ++row) {
    int n;
    double F;
    if (mf_model_sheet_contact(m, r, row, &n, &F) != 0) return;
    if (n > 0 && first < 0) first = row;
    n_max = n > n_max ? n : n_max;
    F_max = fmax(F_max, F);
    n_last = n;
    F_last = F;
  }
  if (first < 0) {
    fprintf(f, "contact: no faces within reach of each other in any row\n");
    return;
  }
  fprintf(f, "contact: faces touching from B = %.4g mT (row %d); last row %d pair%s, normal force %.3g mN; at most %d "
          "pairs, %.3g mN\n", 1e3 * r->B[first], first + 1, n_last, n_last == 1 ? "" : "s", 1e3 * F_last, n_max,
          1e3 * F_max);
}

/* The model built and the sweep solved; a solver failure after some rows keeps them (s->solve_err). */
static int sim_solve(sim_run *s) {
  const sim_args *a = s->a;
  mf_model_options opt;
  cli_model_options(&a->model, &opt);
  MF_CALL(mf_model_create(s->p, &opt, &s->m));
  s->sheet = mf_model_is_sheet(s->m);
  cli_progress pg;
  cli_progress_begin(&pg, a->model.arc_length ? "arc step" : s->fe ? (mf_model_options_of(s->m)->dim == 3 ? "field (FE 3D)" : "field (FE)") : "field",
                     a->quiet);
  s->solve_err = mf_model_solve(s->m, s->B, s->nB, pg.on ? cli_progress_update : NULL, &pg, &s->r);
  cli_progress_end(&pg);
  if (s->solve_err && !s->r) return s->solve_err;
  s->solve_error = *mf_error_last();
  return 0;
}

/* The table and events printed; the CSV, VTU and FOLD outputs written. */
static int sim_write(sim_run *s) {
  const sim_args *a = s->a;
  const mf_result *r = s->r;
  int print = s->print;
  if (print) print_table(r, a->out, stdout);
  if (a->model.arc_length) {
    if (print) print_arc_summary(r, s->B[s->nB - 1], stdout);
  } else
    print_events(r);
  if (print && s->sheet && !a->model.no_contact && r->n_rows > 0) print_contact(s->m, r, stdout);
  MF_CALL(mf_result_to_table(r, &s->t));
  if (a->out && s->t->n_rows > 0) {   /* nothing converged: no file (a header alone is no recording) */
    char comment[512];
    snprintf(comment, sizeof comment, "magfold %s %s (engine %s%s%s)%s", a->verb ? a->verb : "simulate", a->pattern,
             s->fe ? (mf_model_options_of(s->m)->dim == 3 ? "fe, 3D" : "fe") : s->sheet ? "sheet" : "mek",
             mf_pattern_strip(s->p) && mf_pattern_n_patches(s->p) == 0 ? ", monolithic rod" : "",
             a->model.arc_length ? ", arc-length path: rows in path order" : "",
             s->solve_err ? "; SOLVER FAILED: only the converged rows" : "");
    MF_CALL(mf_table_write_csv(s->t, comment, a->out));
    if (print) printf("wrote %s (%d rows)\n", a->out, s->t->n_rows);
  }
  /* the 2D Maxwell-stress outputs (field VTU, field pictures); a 3D one writes its solid's */
  s->mss = s->fe && a->model.mss && mf_model_options_of(s->m)->dim != 3;
  if (a->vtu && r->n_rows > 0) MF_CALL(write_vtu_set(s->m, r, a->vtu, s->sheet, s->mss));
  if (a->vtu && r->n_rows > 0 && print) {
    printf("wrote %s/steps.pvd (%d VTU steps)\n", a->vtu, r->n_rows);
  }
  if (a->fold && r->n_rows > 0) MF_CALL(write_fold_frames(s->m, s->p, r, a->fold, print));
  if (s->mss && print) {
    char line[512];
    if (mf_mss_summary(s->m, line, sizeof line) == 0) printf("%s\n", line);
  }
  if (s->fe && mf_model_options_of(s->m)->dim == 3 && print) {
    char line[512];
    if (mf_model_summary(s->m, line, sizeof line) == 0) printf("%s\n", line);
  }
  if (a->vtu && r->n_rows > 0 && s->mss && print)
    printf("wrote %s/field.pvd (%d VTU steps of B, H and the Maxwell forces, air included)\n", a->vtu, r->n_rows);
  return 0;
}

/* the largest differences of the observables between two sweeps at the same fields (rows of r0) */
typedef struct {
  double tip, tip_B, tip_max, angle, fold, fold_B;   /* m, T, m, rad, rad, T */
  int fold_crease;
} mesh_diff;

static void sweep_difference(const mf_result *r0, const mf_result *r1, mesh_diff *d) {
  memset(d, 0, sizeof *d);
  int n = r0->n_rows < r1->n_rows ? r0->n_rows : r1->n_rows, nc = r0->n_creases == r1->n_creases ? r0->n_creases : 0;
  for (int i = 0; i < n; ++i) {
    double dt = hypot(r1->tip[2 * i] - r0->tip[2 * i], r1->tip[2 * i + 1] - r0->tip[2 * i + 1]);
    d->tip_max = fmax(d->tip_max, hypot(r0->tip[2 * i], r0->tip[2 * i + 1]));
    if (dt > d->tip) { d->tip = dt; d->tip_B = r0->B[i]; }
    d->angle = fmax(d->angle, fabs(r1->tip_angle[i] - r0->tip_angle[i]));
    for (int c = 0; c < nc; ++c) {
      double df = fabs(r1->fold[(size_t)nc * i + c] - r0->fold[(size_t)nc * i + c]);
      if (df > d->fold) { d->fold = df; d->fold_B = r0->B[i]; d->fold_crease = c + 1; }
    }
  }
}

/* --mesh-error: the converged fields once more on a mesh 2x finer in each direction
 * (mf_model_options_finer), the largest differences of the observables printed as the estimate of
 * the discretisation error (of the coarser mesh's; the finer one's is about a quarter of it at
 * second order). A failure of the finer sweep is a solver failure (exit 3), the outputs kept. */
static int sim_mesh_error(sim_run *s) {
  const sim_args *a = s->a;
  if (!a->mesh_error || !s->r || s->r->n_rows == 0) return 0;
  int err = 0, layers = 0;
  double density = 0.0;
  mf_model_options opt, fine;
  mf_model *m = NULL;
  mf_result *r = NULL;
  char mesh[128];
  cli_model_options(&a->model, &opt);
  if (!mf_model_options_finer(s->p, &opt, &fine, &density, &layers)) {
    if (s->print) printf("mesh error: not estimated (no finer mesh is defined for this model)\n");
    return 0;
  }
  if (density > 0) snprintf(mesh, sizeof mesh, "%.3g nodes/mm^2%s", density, layers > 0 ? ", twice the layers" : "");
  else snprintf(mesh, sizeof mesh, "half the element size%s", layers > 0 ? ", twice the layers" : "");
  MF_CALL_GOTO(mf_model_create(s->p, &fine, &m));
  cli_progress pg;
  cli_progress_begin(&pg, "field (finer mesh)", a->quiet);
  int rc = mf_model_solve(m, s->r->B, s->r->n_rows, pg.on ? cli_progress_update : NULL, &pg, &r);
  cli_progress_end(&pg);
  if (rc) {
    MF_CHECK_GOTO(rc != MF_ERR_MEMORY, MF_ERR_MEMORY, "--mesh-error: %s", mf_error_last()->msg);
    MF_FAIL_GOTO(MF_ERR_SOLVER, "--mesh-error: the sweep on the finer mesh (%s) failed: %s", mesh, mf_error_last()->msg);
  }
  mesh_diff d;
  sweep_difference(s->r, r, &d);
  if (s->print) {
    printf("Discretisation error estimate (the sweep again on a mesh 2x finer, %s): tip up to %.3g mm (%.2g %% of its "
           "distance from the start) at %.4g mT, tip angle up to %.3g deg", mesh, 1e3 * d.tip,
           d.tip_max > 0 ? 100 * d.tip / d.tip_max : 0.0, 1e3 * d.tip_B, d.angle * 180 / MF_PI);
    if (d.fold_crease > 0) printf(", folds up to %.3g deg (crease %d at %.4g mT)", d.fold * 180 / MF_PI, d.fold_crease, 1e3 * d.fold_B);
    printf("\n");
  }
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  return err;
}

/* A sheet drawn through its vertices at the --at fields into each of paths [2] given (the
 * bar-and-hinge state is the vertices; the 3D FE's are its vertices' nodes). */
static int sheet_pictures(const sim_run *s, const char *const paths[2], int solid) {
  const mf_result *r = s->r;
  const mf_pattern *p = s->p;
  int print = s->print, err = 0;
  const char *at = s->a->at;
  int rows[12], nr = pick_rows(r, at, rows, 12, print ? stdout : NULL);
  MF_CHECK(nr > 0, MF_ERR_USAGE, "--at %s: expected B1,B2,... in mT", at ? at : "");
  const double *xs[12];
  double Bs[12], *vx = NULL;
  int nv = mf_model_sheet_n_vertices(s->m);
  if (solid) MF_MALLOC_GOTO(vx, (size_t)nr * 3 * (size_t)nv, double);
  for (int i = 0; i < nr; ++i) {
    xs[i] = r->state + (size_t)rows[i] * (size_t)r->n_state;
    if (solid) {
      MF_CALL_GOTO(mf_model_sheet_coords(s->m, r, rows[i], vx + (size_t)i * 3 * (size_t)nv));
      xs[i] = vx + (size_t)i * 3 * (size_t)nv;
    }
    Bs[i] = r->B[rows[i]];
  }
  for (int j = 0; j < 2; ++j)
    if (paths[j]) {
      double g3[3] = {0, 0, 0};
      if (mf_pattern_gravity3(p, g3, NULL) != 1) g3[0] = g3[1] = g3[2] = 0.0;
      MF_CALL_GOTO(mf_plot_sheet_g(mf_model_sheet(s->m), xs, Bs, nr, mf_pattern_field(p)->direction3, g3,
                                   mf_pattern_name(p), paths[j]));
      if (print) printf("wrote %s\n", paths[j]);
    }
done:
  mf_free(vx);
  return err;
}

/* --html of a 2D FE strip: the deformed mesh of every row, extruded over the width; with the
 * Maxwell-stress method, the field on the section too */
static int write_html_fe(const sim_run *s, const mf_view_steps *st) {
  int err = 0;
  mf_fe_fields f;
  mf_view_fe *v = NULL;
  memset(&f, 0, sizeof f);
  for (int i = 0; i < s->r->n_rows; ++i) {
    MF_CALL_GOTO(mf_model_fields(s->m, s->r, i, &f));
    if (i == 0) MF_CALL_GOTO(mf_view_fe_create(s->p, &f, mf_pattern_field(s->p)->direction, s->r->n_rows, &v));
    MF_CALL_GOTO(mf_view_fe_set_step(v, i, &f));
    mf_fe_fields_free(&f);
    if (mf_model_options_of(s->m)->fe_method == MF_FE_MSS) {     /* |B| on the section */
      mf_field_view fv;
      MF_CALL_GOTO(mf_model_field_view(s->m, s->r, i, &fv));
      MF_CALL_GOTO(mf_view_fe_set_field(v, i, &fv));
    }
  }
  MF_CALL_GOTO(mf_view_fe_write_html(v, st, s->a->html));
done:
  mf_fe_fields_free(&f);
  mf_view_fe_destroy(&v);
  return err;
}

/* --html of a 3D FE solid (a strip's or a sheet's): its outer surface in every row */
static int write_html_fe3d(const sim_run *s, const mf_view_steps *st) {
  int err = 0;
  mf_fe3d_fields f;
  mf_view_fe *v = NULL;
  memset(&f, 0, sizeof f);
  for (int i = 0; i < s->r->n_rows; ++i) {
    MF_CALL_GOTO(mf_model_fields3d(s->m, s->r, i, &f));
    if (i == 0) MF_CALL_GOTO(mf_view_fe3d_create(s->p, &f, s->r->n_rows, &v));
    MF_CALL_GOTO(mf_view_fe3d_set_step(v, i, &f));
    mf_fe3d_fields_free(&f);
  }
  MF_CALL_GOTO(mf_view_fe_write_html(v, st, s->a->html));
done:
  mf_fe3d_fields_free(&f);
  mf_view_fe_destroy(&v);
  return err;
}

/* the creases' bending energy 1/2 k (rho - rho0)^2 (J) at every row, *E [n_rows * nc], and their
 * stiffness, *kc [nc], from the model's hinge springs (a sheet's or the MEK's; allocated, the
 * caller frees), set as the viewer's steps' energies */
static int crease_energies(const mf_model *m, const mf_result *r, mf_view_steps *st, double **E, double **kc) {
  int err = 0, nc = r->n_creases;
  MF_MALLOC_GOTO(*E, (size_t)r->n_rows * (size_t)nc, double);
  MF_MALLOC_GOTO(*kc, (size_t)nc, double);
  for (int k = 0; k < nc; ++k) {
    double rest = 0.0;
    MF_CALL_GOTO(mf_model_crease_stiffness(m, k + 1, &(*kc)[k]));
    MF_CALL_GOTO(mf_model_crease_rest(m, k + 1, &rest));
    for (int i = 0; i < r->n_rows; ++i) {
      double d = r->fold[(size_t)i * (size_t)nc + (size_t)k] - rest;
      (*E)[(size_t)i * (size_t)nc + (size_t)k] = 0.5 * (*kc)[k] * d * d;
    }
  }
  st->crease_energy = *E;
  st->crease_k = *kc;
done:
  return err;
}

/* --html: every solved row in the 3D viewer; a 3D FE solid (strip or sheet) through its surface, a
 * bar-and-hinge sheet through its vertices, a 2D FE strip through its mesh, an MEK strip through
 * its shapes. */
static int write_html(const sim_run *s) {
  const mf_result *r = s->r;
  const mf_pattern *p = s->p;
  int err = 0, ns = 0, n = r->n_rows;
  double *xyz = NULL, *energy = NULL, *kc = NULL;
  mf_shape *shapes = NULL;
  mf_view_steps st = {n, r->B, r->n_creases, r->fold, mf_pattern_name(p), mf_model_engine_title(s->m), NULL, NULL, r->n_negative};
  if (s->fe && mf_model_options_of(s->m)->dim == 3) {            /* 3D FE: the solid's surface */
    MF_CALL_GOTO(write_html_fe3d(s, &st));
  } else if (s->sheet) {
    double g3[3] = {0, 0, 0};
    int nv = mf_model_sheet_n_vertices(s->m);
    if (mf_pattern_gravity3(p, g3, NULL) != 1) g3[0] = g3[1] = g3[2] = 0.0;
    MF_MALLOC_GOTO(xyz, (size_t)n * 3 * (size_t)nv, double);
    for (int i = 0; i < n; ++i) MF_CALL_GOTO(mf_model_sheet_coords(s->m, r, i, xyz + (size_t)i * 3 * (size_t)nv));
    if (r->n_creases > 0 && r->n_creases == mf_sheet_n_creases(mf_model_sheet(s->m)))
      MF_CALL_GOTO(crease_energies(s->m, r, &st, &energy, &kc));
    MF_CALL_GOTO(mf_view_sheet_html(mf_model_sheet(s->m), xyz, mf_pattern_field(p)->direction3, g3, &st, s->a->html));
  } else if (s->fe && mf_model_options_of(s->m)->dim != 3) {   /* 2D FE: the deformed mesh */
    MF_CALL_GOTO(write_html_fe(s, &st));
  } else {
    MF_MALLOC_GOTO(shapes, n, mf_shape);
    for (; ns < n; ++ns) MF_CALL_GOTO(mf_model_shape(s->m, r, ns, &shapes[ns]));
    if (r->n_creases > 0 && r->n_creases == mf_model_n_creases(s->m))     /* MEK: the creases' springs */
      MF_CALL_GOTO(crease_energies(s->m, r, &st, &energy, &kc));
    MF_CALL_GOTO(mf_view_strip_html(p, shapes, &st, s->a->html));
  }
  if (s->print) printf("wrote %s (3D viewer, %d step%s)\n", s->a->html, n, n == 1 ? "" : "s");
done:
  for (int i = 0; i < ns; ++i) mf_shape_free(&shapes[i]);
  mf_free(shapes);
  mf_free(xyz);
  mf_free(energy);
  mf_free(kc);
  return err;
}

/* --plot, --plot-folds and --shape: what each draws depends on the engine and the pattern. */
static int sim_plots(sim_run *s) {
  const sim_args *a = s->a;
  const mf_result *r = s->r;
  const mf_pattern *p = s->p;
  int print = s->print, fe = s->fe, mss = s->mss, solid = fe && mf_model_options_of(s->m)->dim == 3;
  /* a sheet: the folded sheet through its vertices at the --at fields (with the 3D FE, --shape; its
   * --plot is the solid, below) */
  /* a sheet: the folded sheet through its vertices (with the 3D FE, --shape; its --plot is the solid, below) */
  const char *paths[2] = {solid ? NULL : a->plot, a->shape};
  if ((paths[0] || paths[1]) && r->n_rows > 0 && s->sheet) MF_CALL(sheet_pictures(s, paths, solid));
  int plot = a->plot && r->n_rows > 0 && !(s->sheet && !solid);             /* --plot not drawn above */
  if (plot && mss) { /* MSS: field lines, magnetization and tractions at the --at fields */
    int rows[16];
    int nr = pick_rows(r, a->at, rows, 16, print ? stdout : NULL);
    MF_CHECK(nr >= 0, MF_ERR_USAGE, "--at %s: expected B1,B2,... in mT", a->at);
    MF_CALL(mf_plot_mss_rows(s->m, r, rows, nr, mf_pattern_name(p), a->plot));
    if (print) printf("wrote %s\n", a->plot);
  } else if (plot && solid) { /* FE 3D: the deformed solid (a strip's or a sheet's) at the --at fields */
    int rows[12], nr = pick_rows(r, a->at, rows, 12, print ? stdout : NULL);
    MF_CHECK(nr > 0, MF_ERR_USAGE, "--at %s: expected B1,B2,... in mT", a->at ? a->at : "");
    MF_CALL(mf_plot_fe3d_rows(s->m, r, rows, nr, mf_pattern_name(p), a->plot));
    if (print) printf("wrote %s\n", a->plot);
  } else if (plot && fe) { /* FE: the deformed mesh at the --at fields and the folds */
    int rows[16], nr = pick_rows(r, a->at, rows, 16, print ? stdout : NULL);
    MF_CHECK(nr > 0, MF_ERR_USAGE, "--at %s: expected B1,B2,... in mT", a->at ? a->at : "");
    MF_CALL(mf_plot_fe_rows(s->m, r, rows, nr, mf_pattern_field(p)->direction, s->t, s->rec, mf_pattern_name(p), a->plot));
    if (print) printf("wrote %s\n", a->plot);
  } else if (plot) {
    MF_CALL(mf_plot_folds_path(s->t, s->rec, r->n_negative, mf_pattern_name(p), a->plot));
    if (print) printf("wrote %s\n", a->plot);
  }
  if (a->plot_folds && r->n_rows > 0) {  /* the fold angles vs field, rows joined in order (an arc-length path as traced) */
    MF_CALL(mf_plot_folds_path(s->t, s->rec, r->n_negative, mf_pattern_name(p), a->plot_folds));
    if (print) printf("wrote %s\n", a->plot_folds);
  }
  if (a->shape && r->n_rows > 0 && !s->sheet) {
    MF_CALL(write_shapes(s->m, r, a->at, a->shape, mf_pattern_name(p), print && !(a->plot && (fe || mss)) ? stdout : NULL));
    if (print) printf("wrote %s\n", a->shape);
  }
  if (a->html && r->n_rows > 0) MF_CALL(write_html(s));
  return 0;
}

/* After a solver failure with some rows written: the solver's error restored, what was kept said. */
static int sim_partial(const sim_run *s) {
  const sim_args *a = s->a;
  const mf_result *r = s->r;
  const mf_error *e = &s->solve_error;
  if (!s->solve_err) return 0;
  mf_error_set(e->code, e->file, e->line, e->func, "%s", e->msg);
  if (a->model.arc_length)
    fprintf(stderr, "magfold: the arc-length path stopped after %d points%s%s\n", r->n_rows,
            a->out ? "; they were written to " : "", a->out ? a->out : "");
  else {
    fprintf(stderr, "magfold: %d of %d fields converged%s%s\n", r->n_rows, r->n_requested,
            !a->out ? "" : r->n_rows ? "; they were written to " : "; nothing was written to ",
            a->out ? a->out : "");
    if (mf_model_is_sheet(s->m))
      fprintf(stderr, "magfold: hint: if the sheet snaps through there, --arc-length traces the path through the "
                      "limit point\n");
  }
  return s->solve_err;
}

static int run_simulation(const sim_args *a, int print) {
  int err = 0;
  sim_run s;
  memset(&s, 0, sizeof s);
  s.a = a;
  s.print = print;
  MF_CALL_GOTO(sim_read(&s));
  MF_CALL_GOTO(sim_solve(&s));
  MF_CALL_GOTO(sim_write(&s));
  MF_CALL_GOTO(sim_plots(&s));
  MF_CALL_GOTO(sim_mesh_error(&s));
  err = sim_partial(&s);
done:
  return sim_done(&s, err);
}

int cmd_simulate(int argc, char **argv) {
  sim_args a;
  int rc = parse_sim_args(argc, argv, &a);
  if (rc) return rc;
  int err = run_simulation(&a, 1);
  return err ? cli_fail(err) : 0;
}

int cmd_demo(int argc, char **argv) {
  sim_args a;
  memset(&a, 0, sizeof a);
  cli_model_args_init(&a.model, CLI_MODEL_SIMULATE);
  const char *dir = ".";
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) dir = argv[++i];
    else if (strcmp(argv[i], "--out") == 0) return cli_usage_error("demo: --out needs a folder");
    else return cli_usage_error("demo: unexpected argument \"%s\" (demo [--out DIR])", argv[i]);
  }
  static char out[4096], plot[4096], shape[4096];
  snprintf(out, sizeof out, "%s/demo-results.csv", dir);
  snprintf(plot, sizeof plot, "%s/demo-folds.png", dir);
  snprintf(shape, sizeof shape, "%s/demo-shape.png", dir);
  a.pattern = cli_shipped_pattern(argv[0], "accordion4.xml");
  a.verb = "demo";
  const cli_output folder[1] = {{"--out", dir, CLI_OUT_DIR}};
  const char *none[1] = {NULL};
  int err = cli_check_outputs(folder, 1, none);
  if (err) return cli_fail(err);
  a.out = out;
  a.plot = plot;
  a.shape = shape;
  printf("magfold demo: the four-segment accordion of the MAE-composites paper (%s), MEK engine\n\n", a.pattern);
  err = run_simulation(&a, 1);
  return err ? cli_fail(err) : 0;
}
