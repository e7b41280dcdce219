/* Diagnosis, private to the library: what engine/diagnose.c (the baseline, the single-effect
 * candidates, the hold-out, mf_diagnose) and engine/diagnose_model.c (several effects, the
 * assessment of the best model, the guards, the advice) share.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_DIAGNOSE_INTERNAL_H
#define MF_DIAGNOSE_INTERNAL_H

#include "mf_private.h"

#include "mf_engine.h"

/* diagnose.c */
/** Where the residuals r [n] (rows row [n]) sit: the creases (from obs_rms, per observable) and
 *  the field range beyond twice the noise, in words into where [nwhere] and range (mT). */
void diag_locate(const mf_diagnosis *d, const mf_table *rec, const double *r, const int *row, int n, const double *obs_rms,
                 char *where, size_t nwhere, double range[2]);
/** d->obs_names / d->obs_rms from the residuals r [n] of columns col [n]. */
int diag_observables(mf_diagnosis *d, const mf_table *rec, const double *r, const int *col, int n);
/** The explanation of a single-effect verdict (or of none) into d->explanation. */
void diag_explain(mf_diagnosis *d, const mf_diagnose_options *o);
/** The recording without its held-out rows (every third). *out: mf_table_destroy. */
int diag_training_rows(const mf_table *rec, mf_table **out);
/** Fit names [np] of pattern q from v [np] on train, then the rms at rec's held-out rows into
 *  *out (NaN: no solution; MF_ERR_MEMORY is passed on). */
int diag_holdout_rms(const mf_pattern *q, const mf_model_options *mo, const mf_table *rec, const mf_table *train,
                     const char *const *names, const double *v, int np, double *out);

/* diagnose_model.c */
/** rms_units and the noise's units from the recording's columns (weighted: residuals in sd). */
void diag_units_of(mf_diagnosis *d, int weighted);
/** Several effects (forward selection, backward elimination), the best model's assessment
 *  (unexplained), the guards (model form, mesh) and the advice, on top of the ranked single
 *  candidates in d. */
int diag_verdict_model(mf_diagnosis *d, const mf_pattern *p, const mf_pattern *pb, const mf_model_options *mo,
                       const mf_table *rec, const mf_diagnose_options *o);

#endif
