/* magfold design: place patches so that chosen folds reach target angles (docs/design.md).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _DEFAULT_SOURCE /* isatty */
#include "cli.h"
#include "mf_design.h"
#include "mf_design_io.h"
#include "mf_sheet.h"
#include "mf_sheet_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define DEG (MF_PI / 180.0)
#define MAX_TARGET_ARGS 64
#define MAX_TARGETS 1024
#define KEEP_TOL_DEG 2.0 /* --from-assignment: a crease that keeps its fold may move this far (docs/design.md) */
#define EXIT_NOT_REACHED 4
#define MF_STR2(x) #x
#define MF_STR(x) MF_STR2(x)

typedef struct {
  const char *pattern, *out, *plot, *field, *free_, *min_crease, *length, *verify, *patch_thickness, *margin, *precision;
  const char *targets[MAX_TARGET_ARGS];
  int n_target_args, from_assignment, quiet;
} design_args;

static int parse_design_args(int argc, char **argv, design_args *a) {
  memset(a, 0, sizeof *a);
  for (int i = 1; i < argc; ++i) {
    const char *s = argv[i];
    const char **dst = NULL;
    if (strcmp(s, "-o") == 0) dst = &a->out;
    else if (strcmp(s, "--plot") == 0) dst = &a->plot;
    else if (strcmp(s, "--field") == 0) dst = &a->field;
    else if (strcmp(s, "--free") == 0) dst = &a->free_;
    else if (strcmp(s, "--min-crease") == 0) dst = &a->min_crease;
    else if (strcmp(s, "--length") == 0) dst = &a->length;
    else if (strcmp(s, "--verify") == 0) dst = &a->verify;
    else if (strcmp(s, "--patch-thickness") == 0) dst = &a->patch_thickness;
    else if (strcmp(s, "--margin") == 0) dst = &a->margin;
    else if (strcmp(s, "--precision") == 0) dst = &a->precision;
    else if (strcmp(s, "--target") == 0) {
      if (i + 1 >= argc) return cli_usage_error("--target needs a value, e.g. \"fold1=30,fold2=-60\" or @80:fold2=-90");
      if (a->n_target_args >= MAX_TARGET_ARGS) return cli_usage_error("at most %d --target options", MAX_TARGET_ARGS);
      a->targets[a->n_target_args++] = argv[++i];
      continue;
    } else if (strcmp(s, "--from-assignment") == 0) { a->from_assignment = 1; continue; }
    else if (strcmp(s, "--quiet") == 0 || strcmp(s, "-q") == 0) { a->quiet = 1; continue; }
    else if (s[0] == '-' && s[1]) return cli_usage_error("design: unknown option %s", s);
    else if (!a->pattern) { a->pattern = s; continue; }
    else return cli_usage_error("design: unexpected argument \"%s\"", s);
    if (i + 1 >= argc) return cli_usage_error("%s needs a value", s);
    *dst = argv[++i];
  }
  if (!a->pattern) return cli_usage_error("design needs a PATTERN file");
  if (a->verify && strcmp(a->verify, "mek") != 0 && strcmp(a->verify, "fe") != 0)
    return cli_usage_error("--verify %s: expected mek or fe", a->verify);
  return 0;
}

/* "[@B:]foldK=DEG,foldK=DEG,..." (B in mT; without @ the --field value) */
static int parse_target(const char *spec, double Bdefault, mf_design_target *t, int *n) {
  char buf[4096];
  double B = Bdefault;
  MF_CHECK(strlen(spec) < sizeof buf, MF_ERR_USAGE, "--target: too long");
  strcpy(buf, spec);
  char *p = buf;
  if (*p == '@') {
    char *colon = strchr(p, ':');
    MF_CHECK(colon != NULL, MF_ERR_USAGE, "--target %s: expected @B:foldK=DEG,... (B in mT)", spec);
    *colon = '\0';
    MF_CHECK(cli_parse_num(p + 1, &B) && B > 0, MF_ERR_USAGE, "--target %s: field \"%s\" must be a positive number of mT", spec,
             p + 1);
    B *= 1e-3;
    p = colon + 1;
  }
  MF_CHECK(!isnan(B), MF_ERR_USAGE, "--target %s: give the field with --field MT or as @MT:...", spec);
  for (char *tok = strtok(p, ","); tok; tok = strtok(NULL, ",")) {
    int k;
    char *eq = strchr(tok, '=');
    MF_CHECK(eq && strncmp(tok, "fold", 4) == 0, MF_ERR_USAGE, "--target %s: \"%s\" should read foldK=DEG", spec, tok);
    *eq = '\0';
    char *end;
    long kk = strtol(tok + 4, &end, 10);
    MF_CHECK(end != tok + 4 && *end == '\0' && kk >= 1 && kk <= 100000, MF_ERR_USAGE,
             "--target %s: \"%s\" should be fold1, fold2, ...", spec, tok);
    k = (int)kk;
    double deg;
    MF_CHECK(cli_parse_num(eq + 1, &deg), MF_ERR_USAGE, "--target %s: fold%d=\"%s\" is not a number of degrees", spec, k, eq + 1);
    MF_CHECK(*n < MAX_TARGETS, MF_ERR_USAGE, "--target: at most %d targets", MAX_TARGETS);
    t[*n].crease = k;
    t[*n].B = B;
    t[*n].angle = deg * DEG;
    t[*n].tol = 0.0;
    (*n)++;
  }
  return 0;
}

static int parse_range_mm(const char *s, double *lo, double *hi) {
  char buf[128];
  if (strlen(s) >= sizeof buf) return 0;
  strcpy(buf, s);
  char *c = strchr(buf, ':');
  if (!c) return 0;
  *c = '\0';
  if (!cli_parse_num(buf, lo) || !cli_parse_num(c + 1, hi) || *lo <= 0 || *hi < *lo) return 0;
  *lo *= 1e-3;
  *hi *= 1e-3;
  return 1;
}

/* shapes at rest and at each distinct target field, for the before/after plot */
static int shapes_of(const mf_pattern *p, const double *B, int nB, mf_shape *sh) {
  int err = 0;
  mf_model *m = NULL;
  mf_result *r = NULL;
  double *Bs = NULL;
  MF_MALLOC_GOTO(Bs, nB + 1, double);
  Bs[0] = 0.0;
  memcpy(Bs + 1, B, (size_t)nB * sizeof *B);
  MF_CALL_GOTO(mf_model_create(p, NULL, &m));
  MF_CALL_GOTO(mf_model_solve(m, Bs, nB + 1, NULL, NULL, &r));
  for (int i = 0; i <= nB; ++i) MF_CALL_GOTO(mf_model_shape(m, r, i, &sh[i]));
done:
  mf_free(Bs);
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  return err;
}

static int write_plot(const mf_pattern *before, const mf_design_result *R, const char *path, const char *title) {
  int err = 0, nB = 0, nnotes = R->n_targets < 12 ? R->n_targets : 12;
  double B[64];
  mf_shape sb[65], sa[65];
  char (*nb)[96] = NULL, (*na)[96] = NULL;
  const char *pb[12], *pa[12];
  memset(sb, 0, sizeof sb);
  memset(sa, 0, sizeof sa);
  for (int j = 0; j < R->n_targets && nB < 64; ++j)
    if (nB == 0 || R->targets[j].B != B[nB - 1]) B[nB++] = R->targets[j].B;
  MF_CALL_GOTO(shapes_of(before, B, nB, sb));
  MF_CALL_GOTO(shapes_of(R->pattern, B, nB, sa));
  nb = mf_calloc((size_t)nnotes + 1, sizeof *nb);
  na = mf_calloc((size_t)nnotes + 1, sizeof *na);
  MF_CHECK_GOTO(nb && na, MF_ERR_MEMORY, "out of memory for plot notes");
  for (int j = 0; j < nnotes; ++j) {
    const mf_design_target *t = &R->targets[j];
    snprintf(nb[j], 96, "fold%d at %g mT: %.2f deg (target %.2f)", t->crease, t->B * 1e3, R->initial[j] / DEG, t->angle / DEG);
    snprintf(na[j], 96, "fold%d at %g mT: %.2f deg (target %.2f)", t->crease, t->B * 1e3, R->achieved[j] / DEG, t->angle / DEG);
    pb[j] = nb[j];
    pa[j] = na[j];
  }
  MF_CALL_GOTO(mf_plot_design(sb, sa, nB + 1, pb, pa, nnotes, title, path));
done:
  for (int i = 0; i <= nB; ++i) { mf_shape_free(&sb[i]); mf_shape_free(&sa[i]); }
  mf_free(nb);
  mf_free(na);
  return err;
}

/* a printed value that rounds to zero shows as 0, not -0 */
static double z4(double v) { return fabs(v) < 5e-5 ? 0.0 : v; }

/* the M/V word of a target's sign */
static const char *sense_word(double angle) { return angle > 0 ? "valley" : "mountain"; }

/* reached / NOT REACHED with its cause, the kept labels a target contradicts, the rounding, the soft
 * targets and the relabelled creases */
static void print_status(const mf_design_result *R) {
  int nt = R->n_targets, nsoft = 0;
  for (int j = 0; j < nt; ++j) nsoft += R->targets[j].tol > 0;
  if (nsoft) {
    printf("  soft targets (+-: creases that keep their folds, met anywhere in the band; error: beyond it)\n");
  }
  for (int j = 0; j < nt; ++j)
    if (R->label_conflict[j])
      printf("cannot be met: fold%d at %g mT = %+.3f deg is a %s fold but crease %d is labelled %s; labels are kept "
             "(--free labels relabels it)\n", R->targets[j].crease, R->targets[j].B * 1e3, R->targets[j].angle / DEG,
             sense_word(R->targets[j].angle), R->targets[j].crease, sense_word(-R->targets[j].angle));
  if (R->reached)
    printf("reached: every target within 0.2 deg (largest error %.4f deg)\n", R->max_error / DEG);
  else if (R->n_label_conflicts)
  {
    char others[64] = "";
    if (R->n_label_conflicts < nt) snprintf(others, sizeof others, " (largest error %.4f deg)", R->max_error / DEG);
    printf("NOT REACHED: %d target%s against %s crease's label (above); %s%s; the closest design found is written\n",
           R->n_label_conflicts, R->n_label_conflicts == 1 ? "" : "s", R->n_label_conflicts == 1 ? "its" : "their",
           R->blocking, others);
  }
  else
    printf("NOT REACHED: largest error %.3f deg; %s; the closest design found is written\n", R->max_error / DEG,
           R->blocking);
  if (R->precision > 0)
    printf("positions rounded to %g mm: the figures are the rounded design's (largest error %.4f deg; %.4f deg before "
           "rounding)\n", R->precision * 1e3, R->max_error / DEG, R->max_error_unrounded / DEG);
  else
    printf("positions not rounded (largest error %.4f deg)\n", R->max_error / DEG);
  if (R->n_relabelled) {
    printf("relabelled (--free labels):");
    for (int i = 0; i < R->n_relabelled; ++i) printf("%s %s", i ? ";" : "", R->relabelled[i]);
    printf("\n  (magfold check the written pattern: a relabelled crease can break a vertex's Maekawa count)\n");
  }
}

static void print_report(const design_args *a, const mf_pattern *in, const mf_design_result *R) {
  int nt = R->n_targets, nv = R->n_vars;
  printf("magfold design: %s, %d patch%s, %d target%s; free: start and length%s%s%s\n", a->pattern, R->n_patches,
         R->n_patches == 1 ? "" : "es", nt,
         nt == 1 ? "" : "s", a->free_ && strstr(a->free_, "polarity") ? ", polarity" : "",
         a->free_ && strstr(a->free_, "face") ? ", face" : "", a->free_ && strstr(a->free_, "labels") ? ", labels" : "");
  printf("  constraints: creases >= %.4g mm, patch lengths in [%.4g, %.4g] mm, patches inside the strip\n",
         R->min_crease * 1e3, R->len_min * 1e3, R->len_max * 1e3);
  printf("\n%-8s %8s %12s %12s %12s %10s %12s\n", "target", "B [mT]", "target", "before", "achieved", "error", "finer MEK");
  for (int j = 0; j < nt; ++j) {
    const mf_design_target *t = &R->targets[j];
    char name[32];
    snprintf(name, sizeof name, "fold%d", t->crease);
    char tg[32];                                                    /* a soft target: its band, the error beyond it */
    if (t->tol > 0) snprintf(tg, sizeof tg, "%.3f+-%.3g", t->angle / DEG, t->tol / DEG);
    else snprintf(tg, sizeof tg, "%.3f", t->angle / DEG);
    double e = t->tol > 0 ? (fabs(R->achieved[j] - t->angle) <= t->tol ? 0.0
                             : R->achieved[j] - t->angle - copysign(t->tol, R->achieved[j] - t->angle))
                          : R->achieved[j] - t->angle;
    printf("%-8s %8.4g %12s %12.3f %12.3f %10.4f %12.3f\n", name, t->B * 1e3, tg, R->initial[j] / DEG,
           R->achieved[j] / DEG, z4(e / DEG), R->verify[j] / DEG);
  }
  printf("  (degrees; valley positive)\n\n");
  print_status(R);
  printf("\n%-6s %14s %14s %16s %16s %9s %7s\n", "patch", "at before", "at after", "length before", "length after",
         "polarity", "face");
  for (int i = 0; i < R->n_patches; ++i) {
    const mf_patch *q = mf_pattern_patch(in, i);
    printf("%-6d %11.3f mm %11.3f mm %13.3f mm %13.3f mm %9s %7s\n", i + 1, q->at * 1e3, R->x[2 * i] * 1e3,
           q->length * 1e3, R->x[2 * i + 1] * 1e3, R->flipped[i] ? "flipped" : "kept",
           R->face[i] == MF_FACE_BOTTOM ? "bottom" : "top");
  }
  printf("\nactive constraints:");
  if (R->n_active == 0) printf(" none");
  printf("\n");
  for (int i = 0; i < R->n_active; ++i) printf("  %s%s\n", R->active[i], R->active_blocks[i] ? "  (holds a target back)" : "");
  printf("\nsensitivity of each achieved angle [deg/mm]:\n%-8s", "");
  for (int v = 0; v < nv; ++v) printf(" %8s", R->var_name[v]);
  printf("\n");
  for (int j = 0; j < nt; ++j) {
    char name[48];
    snprintf(name, sizeof name, "fold%d@%g", R->targets[j].crease, R->targets[j].B * 1e3);
    printf("%-8s", name);
    for (int v = 0; v < nv; ++v) printf(" %8.3f", R->sens[j * nv + v] / DEG * 1e-3);
    printf("\n");
  }
  printf("\nverification: ");
  if (R->verify_sub > 0 && isfinite(R->verify_max_diff))
    printf("finer MEK (every crease split into %d sub-links, effects from the pattern's <effects>): largest difference "
           "%.4f deg\n", R->verify_sub, R->verify_max_diff / DEG);
  else if (R->verify_sub > 0) printf("the finer MEK found no equilibrium\n");
  else printf("none\n");
  printf("simulate check: the written pattern's own sweep gives the achieved angles to %.2g deg\n",
         R->simulate_max_diff / DEG);
  printf("work: %d LM iterations, %d equilibrium sweeps, %d start%s\n", R->iterations, R->evaluations, R->starts,
         R->starts == 1 ? "" : "s");
}

/* --verify fe: the designed pattern through the finite-element engine at the target fields (a
 * strip: P2/P1, plane strain, the Table 3 density; a sheet: its 3D solid in 18-node wedges); target
 * vs design vs FE per target. */
static int verify_fe(const mf_pattern *designed, const mf_design_result *R, int quiet) {
  int err = 0, nB = 0, nt = R->n_targets, sheet = mf_pattern_sheet(designed) != NULL;
  double *B = NULL;
  mf_model *m = NULL;
  mf_result *r = NULL;
  mf_model_options o;
  cli_progress pg;
  MF_MALLOC_GOTO(B, nt, double);
  for (int j = 0; j < nt; ++j) {                                   /* the distinct target fields, ascending */
    int k = 0;
    while (k < nB && B[k] < R->targets[j].B) ++k;
    if (k < nB && B[k] == R->targets[j].B) continue;
    memmove(B + k + 1, B + k, (size_t)(nB - k) * sizeof *B);
    B[k] = R->targets[j].B;
    nB++;
  }
  mf_model_options_default(&o);
  o.engine = MF_ENGINE_FE;
  MF_CALL_GOTO(mf_model_create(designed, &o, &m));
  cli_progress_begin(&pg, sheet ? "3D FE check, field step" : "FE check, field step", quiet);
  int solve_err = mf_model_solve(m, B, nB, pg.on ? cli_progress_update : NULL, &pg, &r);
  cli_progress_end(&pg);
  if (solve_err && !r) { err = solve_err; goto done; }
  if (sheet) printf("\n3D FE check (the written sheet as a solid in 18-node wedges, docs/fe3d.md \"Sheets in 3D\"):\n");
  else printf("\nFE check (finite elements, P2/P1 plane strain, Table 3 density, the written pattern):\n");
  printf("%-8s %8s %12s %12s %12s %12s\n", "target", "B [mT]", "target", sheet ? "b-h design" : "MEK design",
         sheet ? "3D FE" : "FE", "FE - target");
  double worst = 0.0;
  for (int j = 0; j < nt; ++j) {
    const mf_design_target *t = &R->targets[j];
    int row = -1;
    for (int i = 0; i < r->n_rows; ++i)
      if (r->B[i] == t->B) row = i;
    double fe = row >= 0 && t->crease >= 1 && t->crease <= r->n_creases ? r->fold[row * r->n_creases + t->crease - 1] : NAN;
    char name[32];
    snprintf(name, sizeof name, "fold%d", t->crease);
    printf("%-8s %8.4g %12.3f %12.3f %12.3f %12.3f\n", name, t->B * 1e3, t->angle / DEG, R->achieved[j] / DEG, fe / DEG,
           (fe - t->angle) / DEG);
    if (isfinite(fe)) worst = fmax(worst, fabs(fe - R->achieved[j]));
  }
  if (sheet)
    printf("  largest 3D FE - bar-and-hinge difference %.3f deg (the 3D hinge turns at its roots in the panels,\n"
           "  5-10 %% softer than L D / w, and a wide crease strip can twist, which a line hinge cannot: docs/fe3d.md)\n",
           worst / DEG);
  else
    printf("  largest FE - MEK difference %.3f deg (the MEK hinge is E I / L; the plane-strain FE bends with\n"
           "  E' = E / (1 - nu^2) but its short creases are 22-45 %% more compliant than E' I / L, docs/fe.md: on accordion4\n"
           "  the two nearly cancel, to a few per cent)\n", worst / DEG);
  if (solve_err) {
    printf("  the FE found no equilibrium at every target field (%d of %d converged)\n", r->n_rows, nB);
    err = solve_err;
  }
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  mf_free(B);
  return err;
}

/* ---- sheets (docs/sheet.md "Design on sheets") ---- */

/* options that only mean something on a strip are refused on a sheet */
static int sheet_options_ok(const design_args *a, const mf_pattern *p) {
  const char *bad = a->min_crease ? "--min-crease" : a->length ? "--length" : a->patch_thickness ? "--patch-thickness"
                    : a->verify && strcmp(a->verify, "mek") == 0 ? "--verify mek" : NULL;
  MF_CHECK(bad == NULL, MF_ERR_INPUT,
           "%s: %s applies to strips; on a sheet patches keep their shape, move within their faces (--margin MM) and the "
           "design is verified by a full simulate sweep of the written pattern (--verify fe: also by its 3D solid)",
           mf_pattern_source(p), bad);
  return 0;
}

/* targets from the sheet's <crease ... target="DEG"> (M, V, U creases) at --field */
static int sheet_label_targets(const design_args *a, const mf_pattern *p, double B, mf_design_target *t, int *nt) {
  const mf_sheet *s = mf_pattern_sheet(p);
  for (int k = 1; k <= mf_sheet_n_creases(s) && *nt < MAX_TARGETS; ++k) {
    const mf_sheet_edge *e = mf_sheet_edge_get(s, mf_sheet_crease_edge(s, k));
    if (e->kind == MF_EDGE_FLAT || isnan(e->target)) continue;
    MF_CHECK(!isnan(B) || e->target_field > 0, MF_ERR_USAGE,
             "design needs --target \"fold1=30,...\" --field MT, or <crease target=...> and --field MT");
    t[*nt].crease = k;
    t[*nt].B = e->target_field > 0 ? e->target_field : B;          /* the field it was designed for */
    t[*nt].angle = e->target;
    (*nt)++;
  }
  MF_CHECK(*nt > 0, MF_ERR_USAGE, "%s: no --target given and no <crease ... target=...> on the sheet", a->pattern);
  return 0;
}

/* the face patch i of the input pattern lies on */
static int q0face(const mf_pattern *in, int i) {
  const mf_sheet_patch *q = mf_sheet_patch_get(mf_pattern_sheet(in), i);
  return q ? q->face : -1;
}

static void print_sheet_report(const design_args *a, const mf_pattern *in, const mf_design_result *R) {
  int nt = R->n_targets, nv = R->n_vars, dir = 0;
  for (int v = 0; v < nv; ++v) dir |= R->var_kind[v] == 2;
  printf("magfold design: %s (sheet), %d patch%s, %d target%s; free: place within the face%s%s%s%s\n", a->pattern,
         R->n_patches, R->n_patches == 1 ? "" : "es", nt, nt == 1 ? "" : "s", a->free_ && strstr(a->free_, "polarity") ? ", polarity" : "",
         dir ? ", magnetization direction" : "", a->free_ && strstr(a->free_, "face") ? ", face" : "",
         a->free_ && strstr(a->free_, "labels") ? ", labels" : "");
  double g3[3];
  int grav = mf_pattern_gravity3(in, g3, NULL) && (g3[0] != 0 || g3[1] != 0 || g3[2] != 0);
  printf("  constraints: patches inside their faces, %.4g mm + half the crease width from each crease, %.4g mm from "
         "boundaries%s\n", R->margin * 1e3, R->margin * 1e3, dir ? "; turns within +-180 deg" : "");
  if (!grav)
    printf("  (no gravity: a patch's place inside its face acts only through its panel's bending; polarity%s can "
           "change the folds directly)\n", dir ? " and direction" : "");
  printf("\n%-8s %8s %12s %12s %12s %10s\n", "target", "B [mT]", "target", "before", "achieved", "error");
  for (int j = 0; j < nt; ++j) {
    const mf_design_target *t = &R->targets[j];
    char name[32];
    snprintf(name, sizeof name, "fold%d", t->crease);
    printf("%-8s %8.4g %12.3f %12.3f %12.3f %10.4f\n", name, t->B * 1e3, t->angle / DEG, R->initial[j] / DEG,
           R->achieved[j] / DEG, z4((R->achieved[j] - t->angle) / DEG));
  }
  printf("  (degrees; valley positive)\n\n");
  print_status(R);
  printf("\n%-6s %6s %11s %11s %10s %9s  %s\n", "patch", "face", "dx [mm]", "dy [mm]", "turn [deg]", "polarity",
         "magnetization after");
  for (int i = 0; i < R->n_patches; ++i) {
    double d[3] = {0, 0, 0};
    for (int v = 0; v < nv; ++v)
      if (R->var_patch[v] == i) d[R->var_kind[v]] = R->x[v];
    const mf_sheet_patch *q = mf_sheet_patch_get(mf_pattern_sheet(R->pattern), i);
    printf("%-6d %6d %11.4f %11.4f %10.3f %9s  (%.4f, %.4f, %.4f)%s\n", i + 1, R->face[i], z4(d[0] * 1e3), z4(d[1] * 1e3),
           z4(d[2] / DEG), R->flipped[i] ? "flipped" : "kept", z4(q->magnetization[0]), z4(q->magnetization[1]),
           z4(q->magnetization[2]),
           R->position_fixed[i] == 1 ? "  (face not convex: place kept)"
           : R->position_fixed[i] == 2 ? "  (no room in its face: place kept)" : "");
    if (R->face_changed[i]) printf("       moved from face %d (dx, dy from its input place)\n", q0face(in, i));
  }
  printf("\nactive constraints:");
  if (R->n_active == 0) printf(" none");
  printf("\n");
  for (int i = 0; i < R->n_active; ++i) printf("  %s%s\n", R->active[i], R->active_blocks[i] ? "  (holds a target back)" : "");
  printf("\nsensitivity of each achieved angle [deg/mm; turns deg/deg]:\n%-9s", "");
  for (int j = 0; j < nt; ++j) {
    char name[48];
    snprintf(name, sizeof name, "fold%d@%g", R->targets[j].crease, R->targets[j].B * 1e3);
    printf(" %11s", name);
  }
  printf("\n");
  for (int v = 0; v < nv; ++v) {
    printf("%-9s", R->var_name[v]);
    for (int j = 0; j < nt; ++j) printf(" %11.4f", z4(R->sens[j * nv + v] * (R->var_kind[v] == 2 ? 1.0 : 1e-3 / DEG)));
    printf("\n");
  }
  printf("\nsimulate check: the written pattern's own sweep gives the achieved angles to %.2g deg\n",
         R->simulate_max_diff / DEG);
  printf("work: %d LM iterations, %d equilibrium sweeps, %d start%s\n", R->iterations, R->evaluations, R->starts,
         R->starts == 1 ? "" : "s");
}

/* the designed sheet folded at rest and at each distinct target field (at most 11) */
static int write_sheet_plot(const mf_design_result *R, const char *path) {
  int err = 0, nB = 1;
  double B[12] = {0.0};
  const double *xs[12];
  mf_model *m = NULL;
  mf_result *r = NULL;
  for (int j = 0; j < R->n_targets && nB < 12; ++j)
    if (R->targets[j].B != B[nB - 1]) B[nB++] = R->targets[j].B;
  MF_CALL_GOTO(mf_model_create(R->pattern, NULL, &m));
  MF_CALL_GOTO(mf_model_solve(m, B, nB, NULL, NULL, &r));
  for (int i = 0; i < nB; ++i) xs[i] = r->state + (size_t)i * (size_t)r->n_state;
  char title[256];
  snprintf(title, sizeof title, "%s: designed", mf_pattern_name(R->pattern));
  MF_CALL_GOTO(mf_plot_sheet(mf_model_sheet(m), xs, B, nB, mf_pattern_field(R->pattern)->direction3, title, path));
done:
  mf_result_destroy(&r);
  mf_model_destroy(&m);
  return err;
}

/* One run of design: the pattern (the proposed one with --from-assignment), its targets and the
 * design; design_done frees them. */
typedef struct {
  const design_args *a;
  mf_design_options o;
  double Bfield;                  /* T: --field (NaN: not given) */
  mf_pattern *p, *proposed;
  mf_layout_crease *lay;          /* --from-assignment: the creases' layout [nlay] */
  int nlay;
  mf_design_crease *dc;           /* [nlay] */
  double *fold;                   /* [nlay] rad: the proposal's folds */
  mf_design_target *t;            /* [MAX_TARGETS], nt of them */
  int nt;
  mf_design_result *R;
} design_run;

static int design_done(design_run *d, int err) {
  mf_design_result_destroy(&d->R);
  mf_pattern_destroy(&d->p);
  mf_pattern_destroy(&d->proposed);
  mf_free(d->lay);
  mf_free(d->dc);
  mf_free(d->t);
  mf_free(d->fold);
  return err;
}

/* --field, --free, --min-crease, --length, --precision and --margin into d->o and d->Bfield;
 * the --target options into d->t. */
static int design_options(design_run *d) {
  const design_args *a = d->a;
  mf_design_options *o = &d->o;
  mf_design_options_default(o);
  d->Bfield = NAN;
  if (a->field) {
    MF_CHECK(cli_parse_num(a->field, &d->Bfield) && d->Bfield > 0, MF_ERR_USAGE, "--field %s: expected a positive field in mT",
             a->field);
    d->Bfield *= 1e-3;
  }
  if (a->free_) {
    char buf[256];
    MF_CHECK(strlen(a->free_) < sizeof buf, MF_ERR_USAGE, "--free: too long");
    strcpy(buf, a->free_);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
      if (strcmp(tok, "polarity") == 0) o->free |= MF_DESIGN_FREE_POLARITY;
      else if (strcmp(tok, "face") == 0) o->free |= MF_DESIGN_FREE_FACE;
      else if (strcmp(tok, "direction") == 0) o->free |= MF_DESIGN_FREE_DIRECTION;
      else if (strcmp(tok, "labels") == 0) o->free |= MF_DESIGN_FREE_LABELS;
      else
        MF_FAIL(MF_ERR_USAGE, "--free %s: expected polarity, face, labels, direction (sheets) or a comma list",
                a->free_);
    }
  }
  if (a->min_crease) {
    double w;
    MF_CHECK(cli_parse_num(a->min_crease, &w) && w >= 0, MF_ERR_USAGE, "--min-crease %s: expected a width >= 0 in mm",
             a->min_crease);
    o->min_crease = w * 1e-3;
  }
  if (a->length)
    MF_CHECK(parse_range_mm(a->length, &o->len_min, &o->len_max), MF_ERR_USAGE,
             "--length %s: expected MIN:MAX in mm with 0 < MIN <= MAX", a->length);
  if (a->precision) {
    double mm;
    MF_CHECK(cli_parse_num(a->precision, &mm) && mm >= 0 && mm <= 10, MF_ERR_USAGE,
             "--precision %s: expected a fabrication precision in mm, 0 (none) to 10", a->precision);
    o->precision = mm * 1e-3;
  }
  if (a->margin) {
    double mm;
    MF_CHECK(cli_parse_num(a->margin, &mm) && mm >= 0, MF_ERR_USAGE, "--margin %s: expected a clearance >= 0 in mm",
             a->margin);
    o->margin = mm * 1e-3;
  }
  d->t = mf_calloc(MAX_TARGETS, sizeof *d->t);
  MF_CHECK(d->t != NULL, MF_ERR_MEMORY, "out of memory for %d targets", MAX_TARGETS);
  for (int i = 0; i < a->n_target_args; ++i) MF_CALL(parse_target(a->targets[i], d->Bfield, d->t, &d->nt));
  return 0;
}

/* --from-assignment, step 1: the strip's layout read and the patches proposed (polarities only)
 * at *Bmax, printed; *match: the M/V sequence is realised; *margin (rad): how far from flat a
 * fold counts as having its assigned sense. */
static int assignment_propose(design_run *d, double *Bmax, int *match, double *margin) {
  int err = 0;
  const design_args *a = d->a;
  MF_CALL_GOTO(mf_pattern_read_layout(a->pattern, &d->p, &d->lay, &d->nlay));
  MF_CHECK_GOTO(!mf_pattern_sheet(d->p), MF_ERR_INPUT,
                "%s: --from-assignment applies to strips; on a sheet give the patches and design their places and "
                "polarities (docs/sheet.md)", a->pattern);
  MF_CHECK_GOTO(d->nlay > 0, MF_ERR_INPUT, "%s: --from-assignment needs creases with at= and width= (docs/pattern-format.md)",
                a->pattern);
  *Bmax = d->Bfield;
  for (int j = 0; j < d->nt; ++j) *Bmax = isnan(*Bmax) ? d->t[j].B : fmax(*Bmax, d->t[j].B);
  MF_CHECK_GOTO(!isnan(*Bmax), MF_ERR_USAGE, "--from-assignment needs --field MT (the field of the M/V sequence)");
  int nlay = d->nlay;
  MF_MALLOC_GOTO(d->dc, nlay, mf_design_crease);
  MF_MALLOC_GOTO(d->fold, nlay, double);
  mf_design_crease *dc = d->dc;
  for (int k = 0; k < nlay; ++k) {
    dc[k].index = d->lay[k].index;
    dc[k].at = d->lay[k].at;
    dc[k].width = d->lay[k].width;
    dc[k].assignment = d->lay[k].assignment;
    dc[k].target = d->lay[k].target;
  }
  mf_assign_options ao;
  mf_assign_options_default(&ao);
  ao.B = *Bmax;
  ao.precision = d->o.precision;
  if (a->patch_thickness) {
    double th;
    MF_CHECK_GOTO(cli_parse_num(a->patch_thickness, &th) && th > 0, MF_ERR_USAGE,
                  "--patch-thickness %s: expected a positive thickness in mm", a->patch_thickness);
    ao.patch_thickness = th * 1e-3;
  }
  MF_CALL_GOTO(mf_design_from_assignment(d->p, dc, nlay, &ao, &d->proposed, d->fold, match));
  printf("magfold design --from-assignment: %s, %d crease%s; field %g mT along (%g, %g)\n", a->pattern, nlay,
         nlay == 1 ? "" : "s", *Bmax * 1e3,
         mf_pattern_field(d->p)->direction[0], mf_pattern_field(d->p)->direction[1]);
  printf("%-8s %10s %10s %12s %12s\n", "crease", "at [mm]", "width", "assignment", "fold [deg]");
  for (int k = 0; k < nlay; ++k) {
    static const char *const names[] = {"-", "valley", "mountain", "flat"};
    printf("fold%-4d %10.3f %10.3f %12s %12.3f\n", k + 1, dc[k].at * 1e3, dc[k].width * 1e3, names[dc[k].assignment],
           d->fold[k] / DEG);
  }
  printf("%-6s %10s %10s %14s\n", "patch", "at [mm]", "length", "magnetization");
  for (int i = 0; i < mf_pattern_n_patches(d->proposed); ++i) {
    const mf_patch *q = mf_pattern_patch(d->proposed, i);
    printf("%-6d %10.3f %10.3f %7.3g %6.3g\n", i + 1, q->at * 1e3, q->length * 1e3, z4(q->magnetization[0]),
           z4(q->magnetization[1]));
  }
  if (*match) printf("M/V sequence realised at %g mT by the polarities above\n", *Bmax * 1e3);
  else printf("polarities alone do not fold every crease as assigned at %g mT (the closest is shown)\n", *Bmax * 1e3);
  *margin = ao.margin;
done:
  return err;
}

/* --from-assignment, step 2: the targets of the layout's design (docs/design.md). Then the layout
 * is designed when there are targets (--target or target=) or the sequence is not realised yet:
 * every labelled crease gets a target - its own, else its fold when that already has the
 * assigned sense (by `margin` or more) as a soft target (met anywhere within KEEP_TOL_DEG of it
 * and never closer to flat than the margin: "keep" is not "hold exactly", which would spend the
 * layout's freedom on angles nobody asked for), else 10 deg of that sense. The proposal becomes
 * the pattern designed; *finished: nothing is left to design (the proposal is written). */
static int assignment_targets(design_run *d, double Bmax, int match, double margin, int *finished) {
  const design_args *a = d->a;
  mf_design_target *t = d->t;
  const mf_design_crease *dc = d->dc;
  const double *fold = d->fold;
  int explicit_targets = d->nt, nt = d->nt;
  *finished = 0;
  for (int k = 0; k < d->nlay; ++k) {
    int given = 0;
    for (int j = 0; j < explicit_targets; ++j) given |= t[j].crease == k + 1;
    if (given || nt >= MAX_TARGETS) continue;
    int want = dc[k].assignment == MF_ASSIGN_VALLEY ? 1 : dc[k].assignment == MF_ASSIGN_MOUNTAIN ? -1 : 0;
    t[nt].tol = 0.0;
    if (!isnan(dc[k].target)) { explicit_targets++; t[nt].angle = dc[k].target; }
    else if (want && want * fold[k] >= margin) {
      t[nt].angle = fold[k];
      t[nt].tol = fmin(KEEP_TOL_DEG * DEG, want * fold[k] - margin);
    } else if (want) t[nt].angle = want * 10.0 * DEG;
    else continue;
    t[nt].crease = k + 1;
    t[nt].B = Bmax;
    nt++;
  }
  d->nt = nt;
  if (!match) d->o.free |= MF_DESIGN_FREE_POLARITY;
  mf_pattern_destroy(&d->p);
  d->p = d->proposed;
  d->proposed = NULL;
  if (explicit_targets == 0 && match) {
    if (a->out) {
      MF_CALL(mf_pattern_write(d->p, a->out));
      printf("wrote %s\n", a->out);
    }
    *finished = 1;
    return 0;
  }
  printf("\nthen the patch layout is designed for %s:\n\n",
         match ? "the target angles (the other labelled creases keep their folds within +-" MF_STR(KEEP_TOL_DEG)
                 " deg: soft targets)"
               : "the assigned senses (unmatched creases aim at 10 deg, polarities free)");
  return 0;
}

/* Without --from-assignment: the pattern read, its options checked, targets from its labels when
 * no --target is given. */
static int pattern_targets(design_run *d) {
  const design_args *a = d->a;
  mf_design_target *t = d->t;
  MF_CALL(mf_pattern_read(a->pattern, &d->p));
  const mf_pattern *p = d->p;
  if (mf_pattern_sheet(p)) {
    MF_CALL(sheet_options_ok(a, p));
    if (d->nt == 0) MF_CALL(sheet_label_targets(a, p, d->Bfield, t, &d->nt));
  } else {
    MF_CHECK(!(d->o.free & MF_DESIGN_FREE_DIRECTION) && !a->margin, MF_ERR_USAGE,
             "%s: %s applies to sheets (a strip's patches keep their magnetization along the strip)", a->pattern,
             a->margin ? "--margin" : "--free direction");
  }
  if (d->nt == 0) {
    for (int i = 0; i < mf_pattern_n_crease_labels(p); ++i) {
      const mf_crease_label *l = mf_pattern_crease_label(p, i);
      if (isnan(l->target)) continue;
      MF_CHECK(!isnan(d->Bfield) || l->target_field > 0, MF_ERR_USAGE,
               "design needs --target \"fold1=30,...\" --field MT, or <crease target=...> labels and --field MT");
      t[d->nt].crease = l->index;
      t[d->nt].B = l->target_field > 0 ? l->target_field : d->Bfield;   /* the field it was designed for */
      t[d->nt].angle = l->target;
      d->nt++;
    }
    MF_CHECK(d->nt > 0, MF_ERR_USAGE, "%s: no --target given and no <crease target=...> label", a->pattern);
  }
  return 0;
}

/* The design run, its report printed, the pattern, the plot and the FE check written. */
static int design_and_report(design_run *d, int *not_reached) {
  const design_args *a = d->a;
  int err;
  cli_progress pg;
  cli_progress_begin(&pg, "design iteration", a->quiet);
  if (pg.on) { d->o.progress = cli_progress_update; d->o.ctx = &pg; }
  err = mf_design(d->p, d->t, d->nt, &d->o, &d->R);
  cli_progress_end(&pg);
  MF_CALL(err);
  const mf_design_result *R = d->R;
  *not_reached = !R->reached;
  if (R->sheet) print_sheet_report(a, d->p, R);
  else print_report(a, d->p, R);
  if (a->out) {
    MF_CALL(mf_pattern_write(R->pattern, a->out));
    printf("wrote %s\n", a->out);
  }
  if (a->plot && R->sheet) {
    MF_CALL(write_sheet_plot(R, a->plot));
    printf("wrote %s\n", a->plot);
  } else if (a->plot) {
    char title[256];
    snprintf(title, sizeof title, "%s: before and after design", mf_pattern_name(d->p)[0] ? mf_pattern_name(d->p) : a->pattern);
    MF_CALL(write_plot(d->p, R, a->plot, title));
    printf("wrote %s\n", a->plot);
  }
  if (a->verify && strcmp(a->verify, "fe") == 0) MF_CALL(verify_fe(R->pattern, R, a->quiet));
  return 0;
}

static int run_design(const design_args *a, int *not_reached) {
  int err = 0;
  design_run d;
  memset(&d, 0, sizeof d);
  d.a = a;
  const char *inputs[2] = {a->pattern, NULL};
  const cli_output outs[] = {{"-o", a->out, CLI_OUT_XML}, {"--plot", a->plot, CLI_OUT_PICTURE}};
  MF_CALL_GOTO(cli_check_outputs(outs, 2, inputs));
  MF_CALL_GOTO(design_options(&d));
  if (a->from_assignment) {
    double Bmax = NAN, margin = 0.0;
    int match = 0, finished = 0;
    MF_CALL_GOTO(assignment_propose(&d, &Bmax, &match, &margin));
    MF_CALL_GOTO(assignment_targets(&d, Bmax, match, margin, &finished));
    if (finished) goto done;
  } else
    MF_CALL_GOTO(pattern_targets(&d));
  MF_CALL_GOTO(design_and_report(&d, not_reached));
done:
  return design_done(&d, err);
}

int cmd_design(int argc, char **argv) {
  design_args a;
  int rc = parse_design_args(argc, argv, &a);
  if (rc) return rc;
  int not_reached = 0, err = run_design(&a, &not_reached);
  return err ? cli_fail(err) : not_reached ? EXIT_NOT_REACHED : 0;
}
