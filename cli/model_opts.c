/* The model options of the command line, parsed and turned into mf_model_options in one place
 * for every verb that builds a model (cli.h, "model options").
 *
 * simulate and demo take every option, keep the values as given and check them once the
 * arguments are read (cli_model_check, in a fixed order, then their combinations); fit,
 * diagnose and synth take --engine, --plane, --method, --dof-density and --links and check each
 * value as it is read, in their own words (a missing --engine "needs mek or fe", a --dof-density
 * of 0 is the default). --links is checked as read in both families.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum {
  OPT_ENGINE, OPT_PLANE, OPT_METHOD, OPT_MAGNETIZATION, OPT_DOF_DENSITY, OPT_AIR_BOX, OPT_MSS_TOL, OPT_ARC_STEP,
  OPT_ARC_MAX_STEPS, OPT_LAYERS, OPT_LINKS, OPT_DIM, OPT_SIZE, OPT_N
};

#define SIM (1u << CLI_MODEL_SIMULATE)
#define REC (1u << CLI_MODEL_RECORDING)

/* an option with a value: its name, the families that take it, and each family's message for a
 * missing value (NULL: "NAME needs a value") */
static const struct {
  const char *name;
  unsigned verbs;
  const char *missing[2];
} opts[OPT_N] = {
    [OPT_ENGINE] = {"--engine", SIM | REC, {NULL, "--engine needs mek or fe"}},
    [OPT_PLANE] = {"--plane", SIM | REC, {NULL, "--plane needs strain or stress"}},
    [OPT_METHOD] = {"--method", SIM | REC, {NULL, "--method needs zeeman or mss (with --engine fe)"}},
    [OPT_MAGNETIZATION] = {"--magnetization", SIM, {NULL, NULL}},
    [OPT_DOF_DENSITY] = {"--dof-density", SIM | REC, {NULL, NULL}},
    [OPT_AIR_BOX] = {"--air-box", SIM, {NULL, NULL}},
    [OPT_MSS_TOL] = {"--mss-tol", SIM, {NULL, NULL}},
    [OPT_ARC_STEP] = {"--arc-step", SIM, {NULL, NULL}},
    [OPT_ARC_MAX_STEPS] = {"--arc-max-steps", SIM, {NULL, NULL}},
    [OPT_LAYERS] = {"--layers", SIM, {NULL, NULL}},
    [OPT_LINKS] = {"--links", SIM | REC, {"--links needs a number", "--links needs a whole number"}},
    [OPT_DIM] = {"--dim", SIM | REC, {NULL, "--dim needs 2 or 3 (with --engine fe)"}},
    [OPT_SIZE] = {"--size", SIM | REC, {NULL, NULL}},
};

_Static_assert(OPT_N == CLI_MODEL_N_VALUES, "cli_model_args.value holds every option with a value");

void cli_model_args_init(cli_model_args *m, cli_model_verbs verbs) {
  memset(m, 0, sizeof *m);
  m->verbs = verbs;
  m->links = 100;
}

/* the choice v of an option of two words */
static int is_one_of(const char *v, const char *a, const char *b) { return strcmp(v, a) == 0 || strcmp(v, b) == 0; }

/* The value of option k checked and kept; 0 or the exit code of the usage error printed. */
static int model_value(cli_model_args *m, int k) {
  const char *v = m->value[k];
  int rec = m->verbs == CLI_MODEL_RECORDING;
  char *end, c;
  switch (k) {
    case OPT_ENGINE:
      if (!is_one_of(v, "mek", "fe")) return cli_usage_error("--engine %s: expected mek or fe", v);
      if (strcmp(v, "fe") == 0) m->fe = 1;  /* a recording verb reads every --engine: fe, once given, stays */
      return 0;
    case OPT_PLANE:
      if (!is_one_of(v, "strain", "stress")) return cli_usage_error("--plane %s: expected strain or stress", v);
      m->plane_stress = strcmp(v, "stress") == 0;
      return 0;
    case OPT_METHOD:
      if (!is_one_of(v, "zeeman", "mss"))
        return cli_usage_error("--method %s: expected zeeman or mss%s", v, rec ? " (with --engine fe)" : "");
      m->mss = strcmp(v, "mss") == 0;
      return 0;
    case OPT_MAGNETIZATION:
      if (!is_one_of(v, "follow=stretch", "follow=rotation"))
        return cli_usage_error("--magnetization %s: expected follow=stretch or follow=rotation", v);
      m->follow_rotation = strcmp(v, "follow=rotation") == 0;
      return 0;
    case OPT_DOF_DENSITY:
      m->dof_density = strtod(v, &end);
      if (rec && (*end || !(m->dof_density >= 0) || !isfinite(m->dof_density)))
        return cli_usage_error("--dof-density %s: expected a number >= 0", v);
      if (!rec && (*end || !(m->dof_density > 0 && m->dof_density < 1e5)))
        return cli_usage_error("--dof-density %s: expected nodes per mm^2 (0 to 1e5)", v);
      return 0;
    case OPT_AIR_BOX:
      if (m->dim == 3) {                         /* a cube-like box: its length in strip lengths, air on every side */
        if (sscanf(v, "%lf%c", &m->air_box[0], &c) != 1 || !(m->air_box[0] > 1 && m->air_box[0] < 1e3))
          return cli_usage_error("--air-box %s: with --dim 3 expected RX (the box's length / the strip's, > 1)", v);
        return 0;
      }
      if (sscanf(v, "%lf,%lf%c", &m->air_box[0], &m->air_box[1], &c) != 2 ||
          !(m->air_box[0] > 1 && m->air_box[0] < 1e3 && m->air_box[1] > 1 && m->air_box[1] < 1e4))
        return cli_usage_error("--air-box %s: expected RX,RY (box / strip length > 1, box / thickness > 1)", v);
      return 0;
    case OPT_MSS_TOL:
      m->mss_tol = strtod(v, &end);
      if (*end || !(m->mss_tol > 0 && m->mss_tol < 1))
        return cli_usage_error("--mss-tol %s: expected a relative tolerance in (0, 1)", v);
      return 0;
    case OPT_ARC_STEP:
      m->arc_step = strtod(v, &end);
      if (*end || !(m->arc_step > 0 && m->arc_step <= 1))
        return cli_usage_error("--arc-step %s: expected a scaled arc step in (0, 1]", v);
      return 0;
    case OPT_ARC_MAX_STEPS: {
      long n = strtol(v, &end, 10);
      if (*end || n < 1 || n > 1000000)
        return cli_usage_error("--arc-max-steps %s: expected a whole number from 1 to 1000000", v);
      m->arc_max_steps = (int)n;
      return 0;
    }
    case OPT_LAYERS: {
      long n = strtol(v, &end, 10);
      if (*end || n < 0 || n > 64)
        return cli_usage_error("--layers %s: expected elements through the thinnest part, 0 (none) to 64", v);
      m->layers = n > 0 ? (int)n : -1;
      return 0;
    }
    case OPT_DIM:
      if (!is_one_of(v, "2", "3")) return cli_usage_error("--dim %s: expected 2 or 3", v);
      m->dim = v[0] - '0';
      return 0;
    case OPT_SIZE:
      m->size_mm = strtod(v, &end);
      if (*end || !(m->size_mm > 0 && m->size_mm < 1e3))
        return cli_usage_error("--size %s: expected the 3D element size in mm (0 to 1000)", v);
      return 0;
    default: {                                                          /* OPT_LINKS */
      long n = strtol(v, &end, 10);
      if (rec && (*end || n < 1 || n > 1000000000)) return cli_usage_error("--links %s: expected a whole number", v);
      if (!rec && (*end || n < 1 || n > 1000000))
        return cli_usage_error("--links %s: expected a whole number from 1 to 1000000", v);
      m->links = (int)n;
      return 0;
    }
  }
}

int cli_model_arg(cli_model_args *m, int argc, char **argv, int *i, int *rc) {
  const char *s = argv[*i];
  int k = 0;
  *rc = 0;
  if (m->verbs == CLI_MODEL_SIMULATE && strcmp(s, "--arc-length") == 0) {
    m->arc_length = 1;
    return 1;
  }
  if (m->verbs == CLI_MODEL_SIMULATE && strcmp(s, "--no-contact") == 0) {
    m->no_contact = 1;
    return 1;
  }
  while (k < OPT_N && !(strcmp(s, opts[k].name) == 0 && (opts[k].verbs & (1u << m->verbs)))) ++k;
  if (k == OPT_N) return 0;
  if (*i + 1 >= argc) {
    const char *missing = opts[k].missing[m->verbs];
    *rc = missing ? cli_usage_error("%s", missing) : cli_usage_error("%s needs a value", s);
    return 1;
  }
  m->value[k] = argv[++*i];
  if (m->verbs == CLI_MODEL_RECORDING || k == OPT_LINKS) *rc = model_value(m, k);
  return 1;
}

/* the value of option k, when given, checked (0 or the exit code) */
static int given_value(cli_model_args *m, int k) { return m->value[k] ? model_value(m, k) : 0; }

int cli_model_check(cli_model_args *m) {
  const char *const *v = m->value;
  int rc;
  if (m->verbs == CLI_MODEL_RECORDING) {
    if (m->mss && !m->fe) return cli_usage_error("--method mss needs --engine fe");
    if (m->dim && !m->fe) return cli_usage_error("--dim needs --engine fe");
    if (v[OPT_SIZE] && m->dim != 3) return cli_usage_error("--size needs --engine fe --dim 3");
    return 0;
  }
  if ((rc = given_value(m, OPT_ENGINE)) || (rc = given_value(m, OPT_PLANE)) || (rc = given_value(m, OPT_MAGNETIZATION)) ||
      (rc = given_value(m, OPT_DOF_DENSITY)))
    return rc;
  if (!m->fe && (v[OPT_PLANE] || v[OPT_MAGNETIZATION] || v[OPT_DOF_DENSITY]))
    return cli_usage_error("--plane, --magnetization and --dof-density need --engine fe");
  if ((rc = given_value(m, OPT_METHOD))) return rc;
  if (v[OPT_METHOD] && !m->fe) return cli_usage_error("--method needs --engine fe");
  if ((rc = given_value(m, OPT_DIM))) return rc;
  if (v[OPT_DIM] && !m->fe) return cli_usage_error("--dim needs --engine fe");
  if (m->dim == 3 && (v[OPT_DOF_DENSITY] || v[OPT_PLANE]))
    return cli_usage_error("--dof-density and --plane are the 2D section's; --dim 3 takes --size and --layers");
  if (v[OPT_SIZE] && m->dim != 3) return cli_usage_error("--size needs --engine fe --dim 3");
  if ((rc = given_value(m, OPT_SIZE))) return rc;
  if (m->dim == 3 && v[OPT_LAYERS]) {
    if ((rc = given_value(m, OPT_LAYERS))) return rc;
    if (m->layers < 0) return cli_usage_error("--layers 0: with --dim 3, give elements through the thinnest layer (1 to 64)");
  }
  if ((v[OPT_AIR_BOX] || v[OPT_MSS_TOL] || (v[OPT_LAYERS] && m->dim != 3)) && !m->mss)
    return cli_usage_error("--air-box, --mss-tol and --layers need --engine fe --method mss (--layers also --dim 3)");
  if ((rc = given_value(m, OPT_AIR_BOX)) || (rc = given_value(m, OPT_MSS_TOL)) || (rc = given_value(m, OPT_LAYERS)))
    return rc;
  if ((v[OPT_ARC_STEP] || v[OPT_ARC_MAX_STEPS]) && !m->arc_length)
    return cli_usage_error("--arc-step and --arc-max-steps need --arc-length");
  if ((rc = given_value(m, OPT_ARC_STEP)) || (rc = given_value(m, OPT_ARC_MAX_STEPS))) return rc;
  return 0;
}

void cli_model_options(const cli_model_args *m, mf_model_options *mo) {
  mf_model_options_default(mo);
  mo->links = m->links;
  mo->no_contact = m->no_contact;
  if (m->fe) {
    mo->engine = MF_ENGINE_FE;
    mo->fe_plane_stress = m->plane_stress;
    mo->fe_follow = m->follow_rotation;
    mo->fe_dof_density = m->dof_density;
    if (m->mss) {
      mo->fe_method = MF_FE_MSS;
      mo->fe_air_box[0] = m->air_box[0];
      mo->fe_air_box[1] = m->air_box[1];
      mo->fe_mss_tol = m->mss_tol;
      mo->fe_layers = m->layers;
    }
    if (m->dim == 3) {
      mo->dim = 3;
      mo->fe3d_size = 1e-3 * m->size_mm;
      mo->fe_layers = m->layers > 0 ? m->layers : 0;
    }
  }
  if (m->arc_length) {
    mo->arc_length = 1;
    mo->arc_step = m->arc_step;
    mo->arc_max_steps = m->arc_max_steps;
  }
}
