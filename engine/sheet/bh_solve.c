/* The sheet engine's solver: Newton with backtracking line search on the total potential,
 * shifted Newton where the Hessian is indefinite, adaptive field continuation, the
 * Hessian's inertia at every converged row (docs/sheet.md).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bh_internal.h"

/* Assemble E, the free gradient gf [n_free] and the sparse Hessian (when H != 0) at x. */
static void assemble(mf_bh *bh, double B, const double *x, double *E, double *gfull, double *gf, int H) {
  double t0 = mf_clock_seconds();
  bh_sink s = {0};
  int N = 3 * bh->nv;
  if (gf) {
    memset(gfull, 0, (size_t)N * sizeof *gfull);
    s.g = gfull;
  }
  if (H) {
    mf_sparse_zero(bh->H);
    s.sparse = mf_sparse_values(bh->H);
    mf_sparse_pattern(bh->H, &s.Ap, &s.Ai);
  }
  bh_assemble(bh, B, x, E, &s);
  if (gf)
    for (int i = 0; i < N; ++i)
      if (bh->fmap[i] >= 0) gf[bh->fmap[i]] = gfull[i];
  bh->st.assemblies++;
  bh->st.t_assemble += mf_clock_seconds() - t0;
}

/* Factor H + shift I; *neg = negative pivots of D. 0, MF_SINGULAR on a zero or non-finite pivot (or
 * when CHOLMOD could not factor), MF_ERR_MEMORY. */
static int factor(mf_bh *bh, double shift, int *neg) {
  double t0 = mf_clock_seconds();
  int rc = mf_sparse_factor(bh->H, shift), n_neg, n_zero;
  bh->st.t_factor += mf_clock_seconds() - t0;
  bh->st.factorizations++;
  if (rc == MF_ERR_MEMORY) return rc;
  if (rc) return MF_SINGULAR;
  mf_sparse_inertia(bh->H, &n_neg, &n_zero);
  if (n_zero) return MF_SINGULAR;
  bh->st.nnz_L = mf_sparse_nnz_L(bh->H);
  *neg = n_neg;
  return 0;
}

static int backsolve(mf_bh *bh, double *b) {
  double t0 = mf_clock_seconds();
  MF_CALL(mf_sparse_solve(bh->H, 1, b, bh->n_free));
  bh->st.t_solve += mf_clock_seconds() - t0;
  return 0;
}

static void accept_angles(mf_bh *bh, const double *x) {
  for (int h = 0; h < bh->n_hinges; ++h) bh->rho_ref[h] = bh_hinge_angle(bh, x, h);
}

/* force scale (N) at field B: fold hinges, patch couples and weight over the sheet's size */
static double force_scale(const mf_bh *bh, double B) {
  double E = bh->E / bh->E0;
  double f = (E * bh->kf_max + bh->M * bh->m_total * fabs(B) + bh->m_weight * bh->g * bh->L_ref) / bh->L_ref;
  double noise = 1e4 * 2.2e-16 * E * bh->bar_factor * bh->kb_max * bh->L_ref;  /* rounding of bar forces */
  return fmax(f * bh->opt.tol, noise);
}

/* Newton from x at field B. w: workspace [3 (3 nv) + 2 n_free]. Returns 0 (converged), 1 (not). */
static int newton(mf_bh *bh, double B, double *x, double *w, int *iters) {
  int N = 3 * bh->nv, nf = bh->n_free;
  double *gfull = w, *xt = w + N, *dxf = w + 2 * N, *gf = w + 2 * N + nf;
  double tolF = force_scale(bh, B), E;
  double step_cap = 0.25 * bh->L_min;  /* no vertex moves more than a quarter of the shortest edge per step */
  *iters = 0;
  for (int it = 0; it < bh->opt.max_iter; ++it) {
    assemble(bh, B, x, &E, gfull, gf, 1);
    double gmax = 0.0;
    for (int i = 0; i < nf; ++i) gmax = fmax(gmax, fabs(gf[i]));
    if (!isfinite(gmax)) return 1;
    if (gmax <= tolF) return 0;
    /* positive-definite (shifted where needed) Newton direction */
    int neg = 0, ok = -1;
    double shift = 0.0, dscale = 0.0;
    {
      const int *Ap, *Ai;
      const double *Ax = mf_sparse_values(bh->H);
      mf_sparse_pattern(bh->H, &Ap, &Ai);
      for (int j = 0; j < nf; ++j)
        for (int p = Ap[j]; p < Ap[j + 1]; ++p)
          if (Ai[p] == j) dscale = fmax(dscale, fabs(Ax[p]));
    }
    for (int tr = 0; tr < 30; ++tr) {
      ok = factor(bh, shift, &neg);
      if ((ok == 0 && neg == 0) || ok == MF_ERR_MEMORY) break;
      shift = shift == 0.0 ? 1e-10 * dscale : 10.0 * shift;
    }
    if (ok != 0 || neg != 0) return 1;
    for (int i = 0; i < nf; ++i) dxf[i] = -gf[i];
    if (backsolve(bh, dxf)) return 1;
    double dmax = 0.0, slope = 0.0;
    for (int i = 0; i < nf; ++i) { dmax = fmax(dmax, fabs(dxf[i])); slope += gf[i] * dxf[i]; }
    double alpha = dmax > step_cap ? step_cap / dmax : 1.0;
    /* backtracking on the energy (Armijo), with a rounding allowance near convergence */
    int accepted = 0;
    for (int ls = 0; ls < 40; ++ls) {
      memcpy(xt, x, (size_t)N * sizeof *x);
      for (int i = 0; i < N; ++i)
        if (bh->fmap[i] >= 0) xt[i] += alpha * dxf[bh->fmap[i]];
      double Et;
      assemble(bh, B, xt, &Et, NULL, NULL, 0);
      if (isfinite(Et) && Et <= E + 1e-4 * alpha * slope + 1e-13 * fabs(E) + 1e-30) { accepted = 1; break; }
      alpha *= 0.5;
    }
    if (!accepted) return 1;
    memcpy(x, xt, (size_t)N * sizeof *x);
    accept_angles(bh, x);
    bh->st.newton++;
    (*iters)++;
  }
  assemble(bh, B, x, &E, gfull, gf, 0);
  double gmax = 0.0;
  for (int i = 0; i < nf; ++i) gmax = fmax(gmax, fabs(gf[i]));
  return gmax <= tolF ? 0 : 1;
}

/* smallest eigenvalue of the (unshifted, positive definite) Hessian by inverse iteration */
static double min_eig(mf_bh *bh, double *v) {
  int nf = bh->n_free;
  double lam = NAN;
  for (int i = 0; i < nf; ++i) v[i] = 1.0 + 0.1 * sin(1.0 + i);
  for (int it = 0; it < 60; ++it) {
    double n = 0.0;
    for (int i = 0; i < nf; ++i) n += v[i] * v[i];
    n = sqrt(n);
    for (int i = 0; i < nf; ++i) v[i] /= n;
    double *y = v + nf;
    memcpy(y, v, (size_t)nf * sizeof *v);
    if (backsolve(bh, y)) return NAN;
    double r = 0.0;
    for (int i = 0; i < nf; ++i) r += v[i] * y[i];  /* Rayleigh quotient of H^-1 */
    double l = 1.0 / r;
    memcpy(v, y, (size_t)nf * sizeof *v);
    if (isfinite(lam) && fabs(l - lam) <= 1e-8 * fabs(l)) { lam = l; break; }
    lam = l;
  }
  return lam;
}

/* field continuation through B[0..n-1] from the flat state */
static int field_solve(mf_bh *bh, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  int err = 0, N = 3 * bh->nv, nf = bh->n_free, nc = bh->n_creases;
  mf_result *r = NULL;
  double *x = NULL, *xs = NULL, *rs = NULL, *w = NULL, *xp = NULL;
  double t_start = mf_clock_seconds();
  MF_CHECK(B && n > 0 && out, MF_ERR_USAGE, "mf_bh_solve: no fields");
  *out = NULL;
  memset(&bh->st, 0, sizeof bh->st);
  bh->st.free_dofs = nf;
  bh->st.nnz_H = bh->nnz_H;
  MF_CALL_GOTO(mf_result_create(n, nc, N, 0, 1, &r));
  MF_MALLOC_GOTO(x, N, double);
  MF_MALLOC_GOTO(xs, N, double);
  MF_MALLOC_GOTO(xp, N, double);
  MF_MALLOC_GOTO(rs, bh->n_hinges + 1, double);
  MF_MALLOC_GOTO(w, 3 * (size_t)N + 2 * (size_t)nf, double);
  memcpy(x, bh->X0, (size_t)N * sizeof *x);
  for (int h = 0; h < bh->n_hinges; ++h) bh->rho_ref[h] = 0.0;
  double Bc = 0.0, h_last = 0.0;
  double Bmax = 0.0;
  for (int i = 0; i < n; ++i) Bmax = fmax(Bmax, fabs(B[i]));
  double h_min = ldexp(fmax(Bmax, 1e-6), -bh->opt.max_cutbacks - 4);
  int first = 1, have_prev = 0, predict = 1;
  for (int row = 0; row < n; ++row) {
    int iters_row = 0, event = MF_EVENT_NONE, cut = 0;
    MF_CHECK_GOTO(isfinite(B[row]), MF_ERR_INPUT, "field %d is not finite", row + 1);
    double h = B[row] - Bc;
    if (!first && h_last != 0.0 && fabs(h) > fabs(h_last) * 2.0) h = copysign(2.0 * fabs(h_last), h);
    for (;;) {
      double Bt = (first && h == 0.0) ? Bc : Bc + h;
      if ((h > 0 && Bt > B[row]) || (h < 0 && Bt < B[row])) Bt = B[row];
      memcpy(xs, x, (size_t)N * sizeof *x);
      memcpy(rs, bh->rho_ref, (size_t)bh->n_hinges * sizeof *rs);
      int used_prediction = 0;
      if (predict && have_prev && h_last != 0.0 && Bt != Bc) {  /* secant predictor along the path */
        double s = (Bt - Bc) / h_last;
        for (int i = 0; i < N; ++i) x[i] += s * (x[i] - xp[i]);
        used_prediction = 1;
      }
      int it = 0, bad = newton(bh, Bt, x, w, &it);
      iters_row += it;
      double dmax = 0.0;
      if (!bad)
        for (int k = 0; k < nc; ++k)
          if (bh->crease_hinge[k] >= 0) dmax = fmax(dmax, fabs(bh->rho_ref[bh->crease_hinge[k]] - rs[bh->crease_hinge[k]]));
      if ((bad || dmax > bh->opt.max_step_rad) && used_prediction) {  /* retry from the state itself */
        memcpy(x, xs, (size_t)N * sizeof *x);
        memcpy(bh->rho_ref, rs, (size_t)bh->n_hinges * sizeof *rs);
        predict = 0;
        continue;
      }
      predict = 1;
      if (bad || dmax > bh->opt.max_step_rad) {
        if (fabs(h) > h_min && cut < 4 * bh->opt.max_cutbacks + 8) {
          memcpy(x, xs, (size_t)N * sizeof *x);
          memcpy(bh->rho_ref, rs, (size_t)bh->n_hinges * sizeof *rs);
          h *= 0.5;
          cut++;
          continue;
        }
        if (bad) {
          memcpy(x, xs, (size_t)N * sizeof *x);
          memcpy(bh->rho_ref, rs, (size_t)bh->n_hinges * sizeof *rs);
          MF_FAIL_GOTO(MF_ERR_SOLVER, "sheet: Newton did not converge at B = %g mT (field %d of %d, step %.3g mT)",
                       Bt * 1e3, row + 1, n, h * 1e3);
        }
        event = MF_EVENT_SNAP;  /* a jump that no smaller step removes: the branch ended */
      }
      bh->st.substeps++;
      first = 0;
      if (Bt != Bc) {
        h_last = Bt - Bc;
        memcpy(xp, xs, (size_t)N * sizeof *x);
        have_prev = 1;
      }
      Bc = Bt;
      if (Bc == B[row]) break;
      if (fabs(B[row] - Bc) < 1e-15 * fmax(Bmax, 1e-12)) { Bc = B[row]; break; }
      if (cut == 0) h *= 2.0;
    }
    /* the row: folds, energy, stability */
    r->B[row] = B[row];
    for (int k = 0; k < nc; ++k) r->fold[row * nc + k] = bh->crease_hinge[k] >= 0 ? bh->rho_ref[bh->crease_hinge[k]] : 0.0;
    r->tip[2 * row] = r->tip[2 * row + 1] = NAN;
    r->tip_angle[row] = NAN;
    r->force[2 * row] = r->force[2 * row + 1] = NAN;
    r->disp[2 * row] = r->disp[2 * row + 1] = NAN;
    r->multiplier[2 * row] = r->multiplier[2 * row + 1] = 0.0;
    memcpy(r->state + (size_t)row * N, x, (size_t)N * sizeof *x);
    double E, *gfull = w, *gf = w + 2 * N + nf;
    assemble(bh, B[row], x, &E, gfull, gf, 1);
    r->energy[row] = E;
    int neg = 0;
    double lam = NAN;
    if (factor(bh, 0.0, &neg) != 0) neg = -1;
    if (neg == 0 && bh->opt.min_eig) lam = min_eig(bh, w + N);
    double ks = (bh->E / bh->E0) * bh->kf_max / (bh->L_ref * bh->L_ref);
    r->min_eig[row] = isfinite(lam) && ks > 0 ? lam / ks : NAN;
    r->n_negative[row] = neg < 0 ? 1 : neg;
    if (neg != 0 && event == MF_EVENT_NONE) event = MF_EVENT_UNSTABLE;
    if (event != MF_EVENT_NONE && r->lost_stability_row < 0) r->lost_stability_row = row;
    r->iterations[row] = iters_row;
    r->event[row] = event;
    r->n_rows = row + 1;
    if (progress && progress(ctx, row + 1, n)) break;
  }
done:
  bh->st.t_total = mf_clock_seconds() - t_start;
  mf_free(x);
  mf_free(xs);
  mf_free(xp);
  mf_free(rs);
  mf_free(w);
  if (r && (r->n_rows > 0 || err == 0)) *out = r;
  else mf_result_destroy(&r);
  return err;
}

int mf_bh_solve(mf_bh *bh, const double *B, int n, mf_progress_fn progress, void *ctx, mf_result **out) {
  if (bh && bh->opt.arc_length) return bh_arc_solve(bh, B, n, progress, ctx, out);
  return field_solve(bh, B, n, progress, ctx, out);
}

/* the solver's pieces for the arc-length continuation (bh_arc.c) */
int bh_field_solve(mf_bh *bh, const double *B, int n, mf_result **out) { return field_solve(bh, B, n, NULL, NULL, out); }
double bh_now(void) { return mf_clock_seconds(); }
void bh_solve_assemble(mf_bh *bh, double B, const double *x, double *E, double *gfull, double *gf, int H) {
  assemble(bh, B, x, E, gfull, gf, H);
}
int bh_solve_factor(mf_bh *bh, double shift, int *neg) { return factor(bh, shift, neg); }
int bh_solve_backsolve(mf_bh *bh, double *b) { return backsolve(bh, b); }
double bh_solve_force_scale(const mf_bh *bh, double B) { return force_scale(bh, B); }
double bh_solve_min_eig(mf_bh *bh, double *v) { return min_eig(bh, v); }

int mf_bh_hessian_solve(mf_bh *bh, double B, const double *x, int nrhs, double *rhs, int *neg_out) {
  int err = 0, N = 3 * bh->nv, nf = bh->n_free, neg = 0;
  double *gfull = NULL, *gf = NULL, E;
  MF_CHECK(x && rhs && nrhs >= 0, MF_ERR_USAGE, "mf_bh_hessian_solve: bad arguments");
  MF_MALLOC_GOTO(gfull, N, double);
  MF_MALLOC_GOTO(gf, nf, double);
  MF_CALL_GOTO(mf_bh_track(bh, x));
  assemble(bh, B, x, &E, gfull, gf, 1);
  MF_CHECK_GOTO(factor(bh, 0.0, &neg) == 0, MF_ERR_SOLVER,
                "sheet: singular Hessian at B = %g mT (a fold point): no sensitivity", B * 1e3);
  for (int k = 0; k < nrhs; ++k) {
    double *y = rhs + (size_t)k * (size_t)N;
    for (int i = 0; i < N; ++i)
      if (bh->fmap[i] >= 0) gf[bh->fmap[i]] = y[i];
    MF_CALL_GOTO(backsolve(bh, gf));
    for (int i = 0; i < N; ++i) y[i] = bh->fmap[i] >= 0 ? gf[bh->fmap[i]] : 0.0;    /* H_ff^-1 rhs_f */
  }
  if (neg_out) *neg_out = neg;
done:
  mf_free(gfull);
  mf_free(gf);
  return err;
}
