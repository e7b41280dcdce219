/* The interface an engine implements (PETSc's ops table, libCEED's backend registration).
 * Private to the library and its tests: users see mf_engine.h only.
 *
 * An engine is one ops table and one registration: the facade (engine/model.c) owns the
 * pattern, the options, parameter names, the effect catalog's bounds and location checks, and
 * dispatches everything else through m->ops. docs/architecture.md, "Adding an engine".
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_ENGINE_IMPL_H
#define MF_ENGINE_IMPL_H

#include "mf_private.h"

#include "mf_effects.h"
#include "mf_engine.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mf_engine_ops mf_engine_ops;

struct mf_engine_ops {
  const char *name;        /**< registry key: "mek", "fe", "fe-mss", "sheet", ... */
  const char *label;       /**< how a user selects it, for help: "fe --method mss" */
  const char *title;       /**< for reports: "MEK", "FE", ... */
  mf_effect_set effects;   /**< the catalog effects it implements */
  mf_effect_set always_on; /**< of those, the ones whose parameters exist without an <effects>
                                entry (their neutral value), e.g. crease-stiffness:k */
  /** 1 when the engine can take the pattern with these options; else 0 and a reason in why. */
  int (*accepts)(const mf_pattern *p, const mf_model_options *o, char *why, size_t nwhy);
  /** Build from the model's (validated, owned) pattern and options; m->pattern and m->opt stay
   *  valid for the engine's lifetime. The facade has checked the pattern's effects already. */
  int (*create)(const mf_model *m, void **impl);
  void (*destroy)(void **impl);
  /** The sweep B[0..n-1] (T); as mf_model_solve. */
  int (*solve)(void *impl, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out);
  int (*n_creases)(const void *impl);
  int (*n_state)(const void *impl);
  int (*has_force)(const void *impl);
  /** Parameters, resolved and checked by the facade (known name, finite, an effect the engine
   *  implements, location in range, within the catalog's bounds). Effect values in the catalog's
   *  units. */
  int (*get_param)(const void *impl, const mf_param_ref *p, double *value);
  int (*set_param)(void *impl, const mf_param_ref *p, double value);
  /** Eigenvalues of each row (1) or only the count of negative ones (0). May be NULL. */
  void (*set_spectra)(void *impl, int on);
  /* optional views; NULL when the engine has none */
  int (*shape)(const void *impl, const mf_result *r, int row, mf_shape *out);
  int (*crease_stiffness)(const void *impl, int k, double *stiffness);
  int (*fields)(const void *impl, const mf_result *r, int row, mf_fe_fields *out);
  int (*sheet_coords)(const void *impl, const mf_result *r, int row, double *xyz);
  int (*sheet_contact)(const void *impl, const mf_result *r, int row, int *n_pairs, double *force);
  int (*n_vertices)(const void *impl);
  const struct mf_sheet *(*sheet)(const void *impl);
  int (*field_view)(void *impl, const mf_result *r, int row, mf_field_view *out);
  int (*field_stats)(const void *impl, mf_field_stats *out);
  int (*fields3d)(const void *impl, const mf_result *r, int row, mf_fe3d_fields *out);
  int (*summary)(const void *impl, char *line, size_t n);
  int (*crease_rest)(const void *impl, int k, double *rest);   /**< rad; NULL: no rest angle */
};

/** The common state every model has; the engine's own is behind impl. */
struct mf_model {
  const mf_engine_ops *ops;
  void *impl;
  mf_pattern *pattern;       /**< owned clone of the caller's pattern */
  mf_model_options opt;      /**< the options as given (fe_mesh: NULL after create) */
  const struct mf_mesh *mesh;/**< opt.fe_mesh at create time (borrowed during create only) */
};

/** Register an engine (the table is not copied: it must outlive the process). Built-in engines
 *  are registered on first use; a name already registered is refused (MF_ERR_USAGE). */
int mf_engine_register(const mf_engine_ops *ops);
/** The registered engine of this name, or NULL. */
const mf_engine_ops *mf_engine_find(const char *name);
/** The engine state of m when m runs engine `ops`, else NULL. */
void *mf_model_impl(const mf_model *m, const mf_engine_ops *ops);

/* built-in engines (engine/mek.c, engine/fe/fe_model.c, engine/fe3d/fe3d_ops.c, engine/sheet/bh_model.c) */
extern const mf_engine_ops mf_mek_ops, mf_fe_ops, mf_fe_mss_ops, mf_fe3d_ops, mf_fe3d_sheet_ops, mf_sheet_ops;

#ifdef __cplusplus
}
#endif
#endif
