/* The effect catalog (docs/physics.md): the physics terms a simulation may have left out, as
 * data. Every part of magfold that names an effect reads it from here: the XML reader, the
 * schema check, `help effects`, fit, diagnose, synth, and the engines (which declare the effects
 * they implement in their ops table, engine/model_internal.h).
 *
 * Adding an effect: one entry in the X-macro list below (its identifier), one row of the table in
 * pattern/effect_catalog.c (name, location, parameters, bounds, explanation), its energy terms in
 * the engines that implement it (and the bit in their ops' effect set), a line in docs/physics.md.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_EFFECTS_H
#define MF_EFFECTS_H

#include "mf_core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The catalog's identifiers, in catalog order (the names are in effect_catalog.c only). */
#define MF_EFFECT_IDS(X)                                                          \
  X(GRAVITY) X(INDUCED_MAGNETIZATION) X(HINGE_STIFFENING) X(PARTICLE_ROTATION)     \
  X(FIELD_GRADIENT) X(PATCH_INTERACTION) X(SELF_FIELD) X(CREASE_STIFFNESS)        \
  X(PATCH_MAGNETIZATION)

typedef enum {
#define MF_EFFECT_ENUM_(id) MF_EFFECT_##id,
  MF_EFFECT_IDS(MF_EFFECT_ENUM_)
#undef MF_EFFECT_ENUM_
  MF_N_EFFECTS
} mf_effect_id;

/** A set of catalog effects: bit (1u << id). */
typedef unsigned mf_effect_set;
#define MF_EFFECT_BIT(id) (1u << (unsigned)(id))

typedef enum { MF_LOC_NONE = 0, MF_LOC_CREASE = 1, MF_LOC_PATCH = 2 } mf_location_kind;

/** One physics term. Parameter k of effect NAME is addressed as "NAME" (k = 0) or
 *  "NAME.PARAM"; a located effect as "NAME:LOC[.PARAM]". */
typedef struct {
  mf_effect_id id;
  const char *name;         /**< catalog name, as used in reports and <effects> blocks */
  mf_location_kind located; /**< crease- or patch-located effects are tried at every location */
  int n_params;
  const char *param[2];     /**< parameter names */
  const char *unit[2];      /**< SI units as written in files and reports; "" for a dimensionless one */
  double lo[2], hi[2];      /**< physical bounds, in the parameter's unit (hi may be INFINITY): every
                                 engine refuses a value outside them, from a file or a fit */
  double start[2];          /**< a typical starting value for fitting; the value of an <effect>
                                 written without value= */
  double neutral[2];        /**< the value at which the effect vanishes */
  const char *physics;      /**< one sentence for reports */
  const char *needs;        /**< where to find it when an engine lacks it, e.g. "--engine fe --method
                                 mss" (NULL: no hint) */
} mf_effect_info;

/** The catalog: *list (static) of *n entries, entry i has id i. */
void mf_effect_catalog(const mf_effect_info **list, int *n);
/** Entry by name (without location or parameter), or NULL. */
const mf_effect_info *mf_effect_find(const char *name);
/** Entry by identifier (id in [0, MF_N_EFFECTS)), or NULL. */
const mf_effect_info *mf_effect_get(mf_effect_id id);

/** What went wrong in mf_effect_parse (callers word their own messages from it). */
typedef enum {
  MF_EFFECT_PARSE_OK = 0,
  MF_EFFECT_PARSE_EMPTY,        /**< no name */
  MF_EFFECT_PARSE_UNKNOWN,      /**< the name is not in the catalog */
  MF_EFFECT_PARSE_NEEDS_LOC,    /**< a located effect without ":LOC" */
  MF_EFFECT_PARSE_BAD_LOC,      /**< ":LOC" is not a positive integer (no sign, no leading zero) */
  MF_EFFECT_PARSE_NO_LOC,       /**< ":LOC" on an effect that has no location */
  MF_EFFECT_PARSE_BAD_PARAM,    /**< ".PARAM" names no parameter of the effect */
  MF_EFFECT_PARSE_BAD_VALUE,    /**< "=V[,V]" is not one or two finite numbers (at most n_params) */
  MF_EFFECT_PARSE_NO_VALUE      /**< a value was required and is missing */
} mf_effect_parse_status;

/** A parsed "NAME[:LOC][.PARAM][=V[,V]]". */
typedef struct {
  const mf_effect_info *info;   /**< the catalog entry (NULL when the name is unknown) */
  int location;                 /**< crease or patch number (1-based), 0 when not located */
  int param;                    /**< parameter index k (0 without ".PARAM") */
  int has_param;                /**< 1 when ".PARAM" was given */
  int n_values;                 /**< numbers after '=' (0 without '=') */
  double values[2];
  size_t name_len;              /**< length of the NAME part */
} mf_effect_ref;

/** The one parser of effect references. `len` characters of `text` (no terminator needed) are
 *  parsed; flags: MF_EFFECT_ALLOW_PARAM accepts ".PARAM", MF_EFFECT_ALLOW_VALUE accepts "=V[,V]",
 *  MF_EFFECT_NEED_VALUE requires it. Returns MF_EFFECT_PARSE_OK or the first problem; *ref holds
 *  what was understood up to it. Sets no error (the caller words the message). */
enum { MF_EFFECT_ALLOW_PARAM = 1, MF_EFFECT_ALLOW_VALUE = 2, MF_EFFECT_NEED_VALUE = 4 };
mf_effect_parse_status mf_effect_parse(const char *text, size_t len, unsigned flags, mf_effect_ref *ref);

/** The value of parameter k of an effect written with n of its values given (values[0..n-1]):
 *  the given one, else the catalog's start (k = 0) or neutral (k > 0) value. */
double mf_effect_value(const mf_effect_info *info, const double *values, int n, int k);

/** 1 when v lies within the physical bounds of parameter k. */
int mf_effect_in_bounds(const mf_effect_info *info, int k, double v);

/** The model's own parameters besides the effects': "E" (Pa), "M" (A/m), "g" (m/s^2). */
typedef enum { MF_PARAM_NONE = -1, MF_PARAM_E = 0, MF_PARAM_M = 1, MF_PARAM_G = 2 } mf_base_param;

/** A parameter name resolved: a base parameter, or an effect reference (base == MF_PARAM_NONE). */
typedef struct {
  mf_base_param base;
  mf_effect_ref effect;
} mf_param_ref;

/** Resolve a parameter name (E, M, g, or NAME[:LOC][.PARAM]). MF_ERR_INPUT with a message naming
 *  the problem when it is none of them. */
int mf_param_parse(const char *name, mf_param_ref *out);

/** Bounds of a parameter by name (E, M > 0; 0 <= g <= 100; effect parameters from the catalog). */
int mf_param_bounds(const char *name, double *lo, double *hi);

#ifdef __cplusplus
}
#endif
#endif
