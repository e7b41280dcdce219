/* magfold help: the usage of every verb (magfold VERB --help, magfold help VERB) and the
 * effect catalog (magfold help effects), printed from the engine's own catalog.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char usage_all[] =
    "usage: magfold VERB [ARGS]        (magfold VERB --help, magfold help VERB: one verb in full)\n"
    "\n"
    "  demo                       the main job on the shipped four-segment accordion\n"
    "  info     PATTERN [--snap TOL] print the parsed pattern: creases, stiffnesses, moments\n"
    "  check    PATTERN [--snap TOL] lint: labels vs polarities, geometry, units\n"
    "  simulate PATTERN [--engine mek|fe] [--field FROM:TO:STEP] [--links N]\n"
    "           [-o results.csv] [--plot folds.png|svg] [--compare REC]\n"
    "           [--shape strip.png|svg] [--at B1,B2,...] [--html view.html]\n"
    "           FE: [--plane strain|stress] [--magnetization follow=stretch|rotation]\n"
    "               [--dof-density D] [--vtu DIR]\n"
    "               [--dim 3 [--size MM] [--layers N]] (the strip as a solid in 10-node tetrahedra)\n"
    "           strips and sheets: [--arc-length [--arc-step S] [--arc-max-steps N]] (through snap-through)\n"
    "           sheets: [--no-contact] (faces may pass through each other)\n"
    "           [--plot-folds folds.png|svg] (fold angles vs field; for sheets --plot is the sheet)\n"
    "  mesh     PATTERN [-o mesh.msh] [--vtu mesh.vtu] [--plot mesh.png] ... [--dim 3]\n"
    "  fit      PATTERN RECORDING --param E|M|g|EFFECT[,...] [-o fitted.xml] [--plot fit.png]\n"
    "           [--engine mek|fe [--plane strain|stress]]\n"
    "  diagnose PATTERN RECORDING [--report report.json] [--plot diag.png] [--baseline E|M]\n"
    "  synth    PATTERN --effect NAME[:LOC]=V[,V] ... [--noise DEG] [--noise-mm MM]\n"
    "           [--seed N] [--field FROM:TO:STEP] [--columns folds|tip|all] -o recording.csv\n"
    "  design   PATTERN --target \"fold1=30,fold2=-60\" --field MT [--target @MT:foldK=DEG] [-o designed.xml]\n"
    "           [--free polarity,face,labels] [--min-crease MM] [--length MIN:MAX] [--plot before-after.png]\n"
    "           [--precision MM] [--verify mek] [--from-assignment [--patch-thickness MM]]\n"
    "           sheets: [--free polarity,direction,face] [--margin MM]   (patches move within their faces)\n"
    "  convert  IN -o OUT [--template PATTERN.xml] [--snap TOL]   pattern XML <-> FOLD <-> SVG crease patterns\n"
    "  help     [VERB|effects]    this text, one verb in full, or the effect catalog\n"
    "\n"
    "Fields in mT, lengths in mm, angles in degrees. Exit codes: 0 success, 1 usage, 2 bad input,\n"
    "3 solver failure, 4 design targets not reached. See docs/cli.md for every verb.\n";

static const char usage_demo[] =
    "usage: magfold demo [--out DIR]\n"
    "  Simulates the shipped four-segment accordion (patterns/accordion4.xml) with the MEK engine\n"
    "  from 0 to 200 mT, prints the table and writes DIR/demo-results.csv, DIR/demo-folds.png and\n"
    "  DIR/demo-shape.png (DIR: default the current folder; created when missing).\n";

static const char usage_info[] =
    "usage: magfold info PATTERN [--snap TOL] [--flatten TOL]\n"
    "  Prints the parsed pattern: materials, the strip or sheet, supports, every crease (extent,\n"
    "  length, E I, hinge stiffness k), every patch (magnetization, moment), the field, gravity and\n"
    "  effects. On a sheet: vertices, edges by assignment, faces (vertices, area), creases (length,\n"
    "  width, hinge stiffness, target) and patches. PATTERN: .xml, .fold or .svg.\n"
    "  --snap TOL: the drawing tolerance of SVG and foreign FOLD files: ends closer than it merge,\n"
    "              ends closer than it to a crease go onto it (a length: 0.01mm, 5um; or a\n"
    "              fraction of the diagonal: 1e-4; default 3e-5, docs/sheet-format.md); without it, a\n"
    "              drawing that gives no planar graph at 3e-5 (or free crease ends) is read at the\n"
    "              tolerance up to 1e-2 over which its graph holds longest (info says which)\n"
    "  --flatten TOL: SVG curves (path C S Q T A, circle, ellipse) become chords within TOL of\n"
    "              the curve (a length: 0.05mm); without it they are refused\n";


static const char usage_check[] =
    "usage: magfold check PATTERN [--snap TOL] [--flatten TOL]\n"
    "  Lints a valid pattern: creases shorter than the thickness, units, a field parallel to every\n"
    "  magnetization, M/V labels against the folds the MEK predicts, targets the layout misses;\n"
    "  on a sheet, flat-foldability (Kawasaki, Maekawa) at interior vertices, and a drawing tolerance\n"
    "  that moved a point by more than a tenth of itself. Exit 0 with the count of warnings.\n"
    "  --snap TOL: the drawing tolerance of SVG and foreign FOLD files: ends closer than it merge,\n"
    "              ends closer than it to a crease go onto it (a length: 0.01mm, 5um; or a\n"
    "              fraction of the diagonal: 1e-4; default 3e-5, docs/sheet-format.md); without it, a\n"
    "              drawing that gives no planar graph at 3e-5 (or free crease ends) is read at the\n"
    "              tolerance up to 1e-2 over which its graph holds longest (info says which)\n"
    "  --flatten TOL: SVG curves (path C S Q T A, circle, ellipse) become chords within TOL of\n"
    "              the curve (a length: 0.05mm); without it they are refused\n";


static const char usage_simulate[] =
    "usage: magfold simulate PATTERN [options]\n"
    "  --engine mek|fe            the engine (default mek; a <sheet>: the bar-and-hinge engine, fe its 3D solid)\n"
    "  --field FROM:TO:STEP       the sweep in mT (default the pattern's <field>); STEP < 0 sweeps down\n"
    "  --links N                  rigid links of a monolithic magnetic strip (default 100)\n"
    "  -o results.csv             results in the recording format\n"
    "  --plot F.png|F.svg         fold angle vs field (FE: the deformed mesh, 3D the solid; sheets: the folded sheet)\n"
    "  --plot-folds F.png|F.svg   fold angles vs field, the rows joined in order\n"
    "  --shape F.png|F.svg        the deformed strip at the --at fields\n"
    "  --at B1,B2,...             the fields (mT) of the pictures (default: spread over the sweep)\n"
    "  --compare REC              overlay a recording on the fold plot\n"
    "  --fold OUT.fold            sheets: one FOLD frame per field\n"
    "  --vtu DIR                  FE or sheets: VTU per field step and DIR/steps.pvd\n"
    "  --html F.html              every field step in an interactive 3D viewer (one self-contained page)\n"
    "  FE: --plane strain|stress, --magnetization follow=stretch|rotation, --dof-density D,\n"
    "      --method zeeman|mss [--air-box RX,RY] [--mss-tol T] [--layers N]\n"
    "  FE 3D: --dim 3 [--size MM] [--layers N]   the strip as a solid (10-node tetrahedra, energy method;\n"
    "      a sheet's in 18-node wedges):\n"
    "      element size MM, by default the thinnest layer / N (N = 2); docs/fe3d.md\n"
    "      --dim 3 --method mss [--air-box RX] [--mss-tol T]   strips: the Maxwell-stress method in an air\n"
    "      box RX strip lengths long (default 5: two lengths of air on every side); docs/mss.md\n"
    "  FE: --mesh-error           the sweep again on a mesh 2x finer (2D 4x the density and twice the\n"
    "      layers, 3D half the element size): the largest tip and fold differences, an estimate of the\n"
    "      discretisation error (of the coarser mesh's)\n"
    "  strips and sheets: --arc-length [--arc-step S] [--arc-max-steps N]   through limit points\n"
    "  sheets: --no-contact       faces may pass through each other (default: contact at the thickness)\n"
    "  -q, --quiet                no progress on stderr\n";

static const char usage_mesh[] =
    "usage: magfold mesh PATTERN [-o mesh.msh] [--vtu mesh.vtu] [--plot mesh.png|svg]\n"
    "                    [--no-air] [--order 1|2] [--quads] [--q8] [--dof-density D]\n"
    "                    [--air-box RX,RY] [--interface-factor F] [--crease-factor F] [--layers N] [-q]\n"
    "  Meshes the 2D cross-section (x along the strip, y through the thickness) with an\n"
    "  air box; defaults from the MAE-composites paper's Table 3. D: nodes (DoFs of one P2 field)\n"
    "  per mm^2 in the structure. See docs/mesh.md.\n"
    "       magfold mesh PATTERN --dim 3 [--vtu mesh.vtu] [--order 1|2] [--layers N] [--size MM]\n"
    "  The strip's solid in tetrahedra (gmsh, OpenCASCADE; patches bonded, interfaces conforming):\n"
    "  size MM everywhere, by default the thinnest layer / N (N = 2 at order 2, 4 at order 1).\n"
    "  A sheet in 18-node wedges (crease strips as thinner slabs, patches on top): MM the panels'\n"
    "  element size (default 2 x thickness), N layers per thickness (default 2). See docs/fe3d.md.\n";

static const char usage_fit[] =
    "usage: magfold fit PATTERN RECORDING --param P[,P...] [options]\n"
    "  --param P[,P...]           E (Pa), M (A/m), g (m/s^2) or effect parameters: NAME, NAME.PARAM,\n"
    "                             NAME:LOC for a located effect (magfold help effects)\n"
    "  -o fitted.xml              the pattern with the fitted values\n"
    "  --plot F.png|F.svg         data and fit, one panel per observable\n"
    "  --engine mek|fe            the engine (default mek); FE: --plane strain|stress,\n"
    "                             --dof-density D, --method zeeman|mss, --dim 3 [--size MM]\n"
    "  --links N                  rigid links of a monolithic magnetic strip (default 100)\n"
    "  -q, --quiet                no progress on stderr\n";

static const char usage_diagnose[] =
    "usage: magfold diagnose PATTERN RECORDING [options]\n"
    "  --report report.json       everything as JSON\n"
    "  --plot F.png|F.svg         data, baseline and the augmented model\n"
    "  --baseline E|M             the one scale parameter of the baseline (default E)\n"
    "  --try NAME[,NAME...]       try only these catalog effects (magfold help effects)\n"
    "  --noise X                  the noise level, when known (default: _sd columns or estimated)\n"
    "  --engine mek|fe            the engine (default mek); FE: --plane strain|stress,\n"
    "                             --dof-density D, --method zeeman|mss, --dim 3 [--size MM]\n"
    "  --links N                  rigid links of a monolithic magnetic strip (default 100)\n"
    "  -q, --quiet                no progress on stderr\n";

static const char usage_synth[] =
    "usage: magfold synth PATTERN [--effect NAME[:LOC]=V[,V]] ... -o recording.csv [options]\n"
    "  --effect NAME=V[,V]        switch a catalog effect on (repeatable); a located one names its\n"
    "                             crease or patch: crease-stiffness:K=V (magfold help effects)\n"
    "  -o recording.csv           the recording (required)\n"
    "  --noise DEG                Gaussian noise on the angle columns\n"
    "  --noise-mm MM, --noise-mN MN  noise on tip positions, on forces\n"
    "  --seed N                   the random seed (default 1)\n"
    "  --field FROM:TO:STEP       the sweep in mT (default the pattern's <field>)\n"
    "  --columns folds|tip|all    what is recorded (default folds, the tip for a rod)\n"
    "  --engine mek|fe            the engine (default mek); FE: --plane strain|stress,\n"
    "                             --dof-density D, --method zeeman|mss, --dim 3 [--size MM]\n"
    "  --links N                  rigid links of a monolithic magnetic strip (default 100)\n"
    "  -q, --quiet                do not print what was written\n";

static const char usage_design[] =
    "usage: magfold design PATTERN --target \"[@MT:]foldK=DEG,...\" [--field MT] [options]\n"
    "  --target SPEC              target fold angles (repeatable); @MT: gives their field\n"
    "  --field MT                 the field of targets without @MT:\n"
    "  -o designed.xml            the designed pattern\n"
    "  --plot F.png|F.svg         before and after (sheets: the designed sheet)\n"
    "  --free polarity,face,labels  also free the polarities, faces and crease labels (M/V:\n"
    "                             kept unless freed; relabelled creases are listed); sheets: direction\n"
    "  --precision MM             round positions to this fabrication grid (default 0.01; 0: off)\n"
    "  strips: --min-crease MM, --length MIN:MAX, --verify mek|fe,\n"
    "          --from-assignment [--patch-thickness MM]   patches from the crease labels\n"
    "  sheets: --margin MM        clearance of patches from their faces' edges\n"
    "          --verify fe        also solve the written sheet as a 3D solid (minutes)\n"
    "  -q, --quiet                no progress on stderr\n"
    "  Exit 4 when a target is not reached (the closest design is written). See docs/design.md.\n";

static const char usage_convert[] =
    "usage: magfold convert IN -o OUT [--template PATTERN.xml] [--snap TOL] [--flatten TOL]\n"
    "                       [--sheet-thickness MM] [--crease-thickness MM] [--crease-width MM]\n"
    "  IN, OUT: pattern XML (.xml), FOLD (.fold) or SVG crease pattern (.svg), by extension.\n"
    "  --template: materials, substrate, crease width, patches, field, gravity and effects from\n"
    "              a pattern file (for FOLD/SVG crease patterns, which have none of their own)\n"
    "  --snap TOL: the drawing tolerance of SVG and foreign FOLD files: ends closer than it merge,\n"
    "              ends closer than it to a crease go onto it (a length: 0.01mm, 5um; or a\n"
    "              fraction of the diagonal: 1e-4; default 3e-5, docs/sheet-format.md); without it, a\n"
    "              drawing that gives no planar graph at 3e-5 (or free crease ends) is read at the\n"
    "              tolerance up to 1e-2 over which its graph holds longest (info says which)\n"
    "  --flatten TOL: SVG curves (path C S Q T A, circle, ellipse) become chords within TOL of\n"
    "              the curve (a length: 0.05mm); without it they are refused\n"
    "  --sheet-thickness, --crease-thickness, --crease-width MM: the panel thickness and the\n"
    "              default crease section of the written sheet (without them: the input's, or for\n"
    "              SVG and foreign FOLD 1 mm panels, 1 mm wide creases 0.15 x as thick as the panels)\n";


static const char usage_help[] =
    "usage: magfold help [VERB|effects]\n"
    "  Without a topic, every verb in short; with a verb, its usage (= magfold VERB --help);\n"
    "  effects: the effect catalog (names, locations, parameters, bounds, engines).\n";

static const struct {
  const char *verb, *text;
} verb_usage[] = {
    {"demo", usage_demo},         {"info", usage_info},         {"check", usage_check},
    {"simulate", usage_simulate}, {"mesh", usage_mesh},         {"fit", usage_fit},
    {"diagnose", usage_diagnose}, {"synth", usage_synth},       {"design", usage_design},
    {"convert", usage_convert},   {"help", usage_help},
};

const char *cli_verb_usage(const char *verb) {
  if (!verb) return usage_all;
  for (size_t i = 0; i < sizeof verb_usage / sizeof *verb_usage; ++i)
    if (strcmp(verb_usage[i].verb, verb) == 0) return verb_usage[i].text;
  return NULL;
}

/* a bound as printed: "inf" for an unbounded side */
static void fmt_bound(char *b, size_t n, double v) {
  if (isinf(v)) snprintf(b, n, "%s", v > 0 ? "inf" : "-inf");
  else snprintf(b, n, "%g", v);
}

void cli_print_effects(FILE *f) {
  const mf_effect_info *cat;
  int n;
  mf_effect_catalog(&cat, &n);
  fprintf(f, "effect catalog (%d effects): switch one on with <effect name=\"NAME[:LOC]\" value=\"V\"/> in a\n"
             "pattern's <effects>, synth --effect NAME[:LOC]=V[,V], fit --param NAME[:LOC][.PARAM];\n"
             "diagnose tries each one (every location of a located one) in the engines that implement it.\n",
          n);
  for (int i = 0; i < n; ++i) {
    const mf_effect_info *e = &cat[i];
    const char *loc = e->located == MF_LOC_CREASE ? "crease" : e->located == MF_LOC_PATCH ? "patch" : "none";
    fprintf(f, "\n%s  (location: %s%s)\n  %s\n", e->name, loc,
            e->located == MF_LOC_CREASE ? ", written NAME:K" : e->located == MF_LOC_PATCH ? ", written NAME:I" : "",
            e->physics);
    fprintf(f, "  %-8s %-9s %10s %24s %10s\n", "param", "unit", "neutral", "physical bounds", "start");
    for (int k = 0; k < e->n_params; ++k) {
      char lo[32], hi[32], range[80];
      fmt_bound(lo, sizeof lo, e->lo[k]);
      fmt_bound(hi, sizeof hi, e->hi[k]);
      snprintf(range, sizeof range, "[%s, %s]", lo, hi);
      char neutral[32];
      fmt_bound(neutral, sizeof neutral, e->neutral[k]);
      fprintf(f, "  %-8s %-9s %10s %24s %10g\n", e->param[k], e->unit[k][0] ? e->unit[k] : "-", neutral, range,
              k == 0 ? e->start[k] : e->neutral[k]);
    }
    fprintf(f, "  engines:");
    int any = 0;
    for (int j = 0; j < mf_engine_count(); ++j) {
      const char *label;
      mf_effect_set has;
      mf_engine_info(j, NULL, &label, NULL, &has);
      if (has & MF_EFFECT_BIT(e->id)) fprintf(f, "%s %s", any++ ? "," : "", label);
    }
    fprintf(f, "%s\n", any ? "" : " none");
  }
}

int cmd_help(int argc, char **argv) {
  if (argc < 2) { fputs(usage_all, stdout); return 0; }
  if (argc > 2) return cli_usage_error("help takes one topic (a verb or effects), not \"%s\"", argv[2]);
  if (strcmp(argv[1], "effects") == 0) { cli_print_effects(stdout); return 0; }
  const char *u = cli_verb_usage(argv[1]);
  if (!u) return cli_usage_error("help %s: no such topic; the topics are the verbs and effects", argv[1]);
  fputs(u, stdout);
  return 0;
}
