/* Pictures and VTU of the Maxwell-surface-stress method (`simulate --engine fe
 * --method mss --plot / --vtu`), like the MAE-composites paper's figures 6, 8 and 10: on the deformed
 * structure, the field lines (streamlines of B: in 2D the level lines of A_z, equally
 * spaced in A so that their density is |B|) over a shading of |B|, the magnetization
 * arrows, and the Maxwell-stress traction arrows on the magnetic interfaces. One panel per
 * chosen field. PNG or SVG by the extension; written atomically. No physics here: every
 * number comes from the model (mf_model_field_view).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_fe_io.h"

#include <cairo.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "mf_io.h"
#include "mf_mesh.h"
#include "plot_util.h"

#define PANEL_W 1200.0
#define PANEL_H 560.0
#define PAD 20.0
#define N_LINES 36      /* field lines across the view */
#define MAX_ARROWS 24   /* magnetization arrows per panel */
#define MAX_TRACTIONS 160 /* traction arrows per panel */

typedef struct { double s, ox, oy, cx, cy; } view_t;
static double VX(const view_t *v, double x) { return v->ox + v->s * (x - v->cx); }
static double VY(const view_t *v, double y) { return v->oy - v->s * (y - v->cy); }

/* the four linear sub-triangles of a P2 triangle (local node indices) */
static const int sub[4][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}};

/* |B| colour: white to light blue to violet, as every field picture */
static mf_rgb bcolour(double t) { return mf_plot_field_colour(t, NULL); }

/* the view of every panel: the deformed structures' common bounding box, widened (bb [4]) */
static void common_view(const mf_fe_fields *f, int n, double *bb) {
  bb[0] = bb[1] = INFINITY;
  bb[2] = bb[3] = -INFINITY;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 6 * f[i].n_elements; ++j) {              /* the structure's nodes (not the air's) */
      int k = f[i].conn[j];
      double x = f[i].xy[2 * k] + f[i].u[2 * k], y = f[i].xy[2 * k + 1] + f[i].u[2 * k + 1];
      bb[0] = fmin(bb[0], x); bb[1] = fmin(bb[1], y); bb[2] = fmax(bb[2], x); bb[3] = fmax(bb[3], y);
    }
  double m = 0.15 * fmax(bb[2] - bb[0], bb[3] - bb[1]);
  bb[0] -= m; bb[2] += m; bb[1] -= m; bb[3] += m;
}

/* colour bar of |B| from 0 to Bmax (T) at (x, y), w x h px */
static void colour_bar(cairo_t *cr, double x, double y, double w, double h, double Bmax) {
  char buf[48];
  for (int i = 0; i < 64; ++i) {
    mf_plot_set_rgb(cr, bcolour((i + 0.5) / 64.0));
    cairo_rectangle(cr, x + w * i / 64.0, y, w / 64.0 + 0.5, h);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x, y, w, h);
  cairo_stroke(cr);
  mf_plot_font(cr, 12, 0, 0);
  cairo_set_source_rgb(cr, 0, 0, 0);
  mf_plot_text(cr, x - 6, y + 0.5 * h, "|B|  0", 1, 0.5);
  snprintf(buf, sizeof buf, "%.3g mT", Bmax * 1e3);
  mf_plot_text(cr, x + w + 6, y + 0.5 * h, buf, 0, 0.5);
  mf_plot_note("colour bar");
}

static void draw_panel(cairo_t *cr, const mf_field_view *v, const mf_fe_fields *f, const double *bbv, double x0,
                       double y0, double W, double H, const char *label) {
  const double *xy = v->xy;
  const double *A = v->A;
  double bb[4] = {bbv[0], bbv[1], bbv[2], bbv[3]}, w = bb[2] - bb[0], h = bb[3] - bb[1];
  double top = 30.0;
  view_t vw;
  vw.s = fmin((W - 2 * PAD) / w, (H - top - PAD) / h);
  vw.cx = 0.5 * (bb[0] + bb[2]);
  vw.cy = 0.5 * (bb[1] + bb[3]);
  vw.ox = x0 + 0.5 * W;
  vw.oy = y0 + top + 0.5 * (H - top - PAD);
  double vx0 = VX(&vw, bb[0]), vy0 = VY(&vw, bb[3]), vx1 = VX(&vw, bb[2]), vy1 = VY(&vw, bb[1]);
  cairo_save(cr);
  cairo_rectangle(cr, vx0, vy0, vx1 - vx0, vy1 - vy0);
  cairo_clip(cr);
  /* |B| shading and the A range in view */
  double Bmax = 0.0, Amin = INFINITY, Amax = -INFINITY;
  for (int e = 0; e < v->n_elem; ++e) {
    const int *en = v->elem_node + v->elem_start[e];
    int in = 0;
    for (int k = 0; k < 3; ++k) {
      double px = xy[2 * en[k]], py = xy[2 * en[k] + 1];
      in |= px >= bb[0] && px <= bb[2] && py >= bb[1] && py <= bb[3];
    }
    if (!in) continue;
    double B[2];
    if (mf_field_view_B(v, e, 1.0 / 3, 1.0 / 3, B, NULL) == 0) Bmax = fmax(Bmax, hypot(B[0], B[1]));
    for (int k = 0; k < 6; ++k) { Amin = fmin(Amin, A[en[k]]); Amax = fmax(Amax, A[en[k]]); }
  }
  static const double loc[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
  for (int e = 0; e < v->n_elem; ++e) {
    const int *en = v->elem_node + v->elem_start[e];
    for (int s = 0; s < 4; ++s) {
      double cxi = 0, ceta = 0, B[2];
      for (int k = 0; k < 3; ++k) { cxi += loc[sub[s][k]][0] / 3; ceta += loc[sub[s][k]][1] / 3; }
      if (mf_field_view_B(v, e, cxi, ceta, B, NULL)) continue;
      mf_plot_set_rgb(cr, bcolour(Bmax > 0 ? hypot(B[0], B[1]) / Bmax : 0.0));
      for (int k = 0; k < 3; ++k) {
        int n = en[sub[s][k]];
        if (k == 0) cairo_move_to(cr, VX(&vw, xy[2 * n]), VY(&vw, xy[2 * n + 1]));
        else cairo_line_to(cr, VX(&vw, xy[2 * n]), VY(&vw, xy[2 * n + 1]));
      }
      cairo_close_path(cr);
      cairo_fill_preserve(cr);
      cairo_set_line_width(cr, 0.6);
      cairo_stroke(cr);
    }
  }
  /* structure: on top of the shading, translucent, coloured by the written magnetization */
  for (int e = 0; e < v->n_elem; ++e) {
    int se = v->structure[e];
    if (se < 0 || se >= f->n_elements) continue;
    const int *en = v->elem_node + v->elem_start[e];
    static const int ord[6] = {0, 3, 1, 4, 2, 5};
    for (int k = 0; k < 6; ++k) {
      int n = en[ord[k]];
      if (k == 0) cairo_move_to(cr, VX(&vw, xy[2 * n]), VY(&vw, xy[2 * n + 1]));
      else cairo_line_to(cr, VX(&vw, xy[2 * n]), VY(&vw, xy[2 * n + 1]));
    }
    cairo_close_path(cr);
    mf_rgb c = mf_plot_mag_colour(f->mref[2 * se], f->mref[2 * se + 1]);
    cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.75);
    cairo_fill(cr);
  }
  /* field lines: level lines of A on the sub-triangles (marching triangles) */
  if (Amax > Amin) {
    double dA = (Amax - Amin) / N_LINES;
    cairo_set_source_rgb(cr, 0.12, 0.16, 0.35);
    cairo_set_line_width(cr, 1.0);
    for (int e = 0; e < v->n_elem; ++e) {
      const int *en = v->elem_node + v->elem_start[e];
      for (int s = 0; s < 4; ++s) {
        int n3[3] = {en[sub[s][0]], en[sub[s][1]], en[sub[s][2]]};
        double a3[3] = {A[n3[0]], A[n3[1]], A[n3[2]]};
        double lo = fmin(a3[0], fmin(a3[1], a3[2])), hi = fmax(a3[0], fmax(a3[1], a3[2]));
        for (double lev = Amin + 0.5 * dA + dA * ceil((lo - Amin - 0.5 * dA) / dA); lev < hi; lev += dA) {
          double px[2], py[2];
          int np = 0;
          for (int k = 0; k < 3 && np < 2; ++k) {
            int i = k, j = (k + 1) % 3;
            if ((a3[i] - lev) * (a3[j] - lev) < 0) {
              double t = (lev - a3[i]) / (a3[j] - a3[i]);
              px[np] = xy[2 * n3[i]] + t * (xy[2 * n3[j]] - xy[2 * n3[i]]);
              py[np] = xy[2 * n3[i] + 1] + t * (xy[2 * n3[j] + 1] - xy[2 * n3[i] + 1]);
              np++;
            }
          }
          if (np == 2) {
            cairo_move_to(cr, VX(&vw, px[0]), VY(&vw, py[0]));
            cairo_line_to(cr, VX(&vw, px[1]), VY(&vw, py[1]));
            cairo_stroke(cr);
          }
        }
      }
    }
  }
  /* magnetization arrows: a subset of the magnetic elements, mean of the quadrature points */
  int nmag = 0, nq = v->n_qp;
  for (int e = 0; e < v->n_elem; ++e) {
    const double *me = v->m + (size_t)e * (size_t)nq * 2;
    nmag += me[0] != 0.0 || me[1] != 0.0;
  }
  int stride = nmag > MAX_ARROWS ? (nmag + MAX_ARROWS - 1) / MAX_ARROWS : 1, k = 0;
  double alen = 0.035 * (vx1 - vx0);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  for (int e = 0; e < v->n_elem; ++e) {
    const double *me = v->m + (size_t)e * (size_t)nq * 2;
    if (me[0] == 0.0 && me[1] == 0.0) continue;
    if (k++ % stride) continue;
    double mx = 0, my = 0, c[2], B[2];
    for (int q = 0; q < nq; ++q) { mx += me[2 * q]; my += me[2 * q + 1]; }
    double L = hypot(mx, my);
    if (!(L > 0) || mf_field_view_B(v, e, 1.0 / 3, 1.0 / 3, B, c)) continue;
    double sx = VX(&vw, c[0]), sy = VY(&vw, c[1]), ux = mx / L, uy = -my / L;
    mf_plot_arrow(cr, sx - 0.5 * alen * ux, sy - 0.5 * alen * uy, sx + 0.5 * alen * ux, sy + 0.5 * alen * uy, 1.4, 6.0, 0);
  }
  /* traction arrows on the magnetic interfaces (edge midpoints) */
  const double *mid = v->mid, *tr = v->traction;
  int nif = v->n_interface;
  double tmax = 0.0;
  for (int i = 0; i < nif; ++i) tmax = fmax(tmax, hypot(tr[2 * i], tr[2 * i + 1]));
  double tlen = 0.05 * (vx1 - vx0);
  int tstride = nif > MAX_TRACTIONS ? (nif + MAX_TRACTIONS - 1) / MAX_TRACTIONS : 1;
  cairo_set_source_rgb(cr, 0.80, 0.10, 0.10);
  for (int i = 0; i < nif && tmax > 0; i += tstride) {
    double sx = VX(&vw, mid[2 * i]), sy = VY(&vw, mid[2 * i + 1]);
    double ex = sx + tlen * tr[2 * i] / tmax, ey = sy - tlen * tr[2 * i + 1] / tmax;
    mf_plot_arrow(cr, sx, sy, ex, ey, 1.0, 4.0, 0);
  }
  /* clamps and end supports (fixed nodes of the start and the end face), gravity */
  if (f->fixed) {
    double xa = INFINITY, xb = -INFINITY;
    for (int j = 0; j < 6 * f->n_elements; ++j) { xa = fmin(xa, f->xy[2 * f->conn[j]]); xb = fmax(xb, f->xy[2 * f->conn[j]]); }
    for (int side = 0; side < 2; ++side) {
      double sx = 0, sy = 0, ylo = INFINITY, yhi = -INFINITY, cnt = 0;
      for (int j = 0; j < 6 * f->n_elements; ++j) {           /* the structure's nodes (repeats weigh alike) */
        int q = f->conn[j];
        if (!f->fixed[q] || (f->xy[2 * q] > 0.5 * (xa + xb)) != side) continue;
        double y = f->xy[2 * q + 1] + f->u[2 * q + 1];
        sx += f->xy[2 * q] + f->u[2 * q]; sy += y; cnt += 1;
        ylo = fmin(ylo, y); yhi = fmax(yhi, y);
      }
      if (cnt > 0) mf_plot_clamp(cr, VX(&vw, sx / cnt), VY(&vw, sy / cnt), side ? 1.0 : -1.0, 0.0, fmax(0.5 * vw.s * (yhi - ylo) + 4, 8));
    }
  }
  mf_plot_gravity(cr, vx1 - 40, vy0 + 40, 40, f->gravity, 14);
  cairo_restore(cr);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, vx0, vy0, vx1 - vx0, vy1 - vy0);
  cairo_stroke(cr);
  /* labels */
  char buf[256];
  cairo_set_source_rgb(cr, 0, 0, 0);
  mf_plot_font(cr, 15, 1, 0);
  mf_plot_text(cr, x0 + PAD, y0 + 20, label, 0, 1);
  mf_plot_font(cr, 12, 0, 0);
  snprintf(buf, sizeof buf, "field lines = level lines of A_z; red: Maxwell traction (max %.3g kPa); black: magnetization; self-field %g",
           tmax * 1e-3, v->self);
  mf_plot_text(cr, x0 + W - PAD, y0 + 20, buf, 1, 1);
  colour_bar(cr, vx0 + 60, vy1 - 24, 160, 12, Bmax);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
  cairo_rectangle(cr, vx1 - 0.22 * (vx1 - vx0) - 70, vy1 - 34, 0.22 * (vx1 - vx0) + 64, 28);
  cairo_fill(cr);
  mf_plot_scale_bar(cr, vx1 - 10, vy1 - 20, vw.s, 0.2 * (vx1 - vx0), 12);
}

int mf_plot_mss_rows(mf_model *m, const mf_result *r, const int *rows, int n, const char *title, const char *path) {
  int err = 0, nfl = 0;
  mf_fe_fields fl[16];
  memset(fl, 0, sizeof fl);
  mf_canvas c;
  memset(&c, 0, sizeof c);
  MF_CHECK(m && r && rows && n >= 1 && n <= 16 && path, MF_ERR_USAGE, "mf_plot_mss_rows: bad arguments");
  double W = PANEL_W, H = 64.0 + n * PANEL_H;
  MF_CALL_GOTO(mf_canvas_open(&c, path, W, H, 0));
  cairo_t *cr = c.cr;
  cairo_set_source_rgb(cr, 0, 0, 0);
  mf_plot_font(cr, 18, 1, 0);
  char buf[256];
  snprintf(buf, sizeof buf, "%s: Maxwell-stress method (FE, magnetostatics in an air box)", title ? title : "pattern");
  mf_plot_text(cr, PAD, 28, buf, 0, 1);
  for (int i = 0; i < n; ++i) {
    MF_CALL_GOTO(mf_model_fields(m, r, rows[i], &fl[i]));
    nfl++;
  }
  double bb[4];
  common_view(fl, n, bb);
  for (int i = 0; i < n; ++i) {
    mf_field_view v;
    MF_CALL_GOTO(mf_model_field_view(m, r, rows[i], &v));
    char label[128];
    snprintf(label, sizeof label, "B = %.1f mT", r->B[rows[i]] * 1e3);
    if (r->has_force) {
      size_t l = strlen(label);
      snprintf(label + l, sizeof label - l, ", reaction %.3f mN", r->force[2 * rows[i] + r->force_component] * 1e3);
    }
    draw_panel(cr, &v, &fl[i], bb, 0.0, 64.0 + i * PANEL_H, W, PANEL_H, label);
  }
  if (fl[0].mref) {                                            /* the magnetization key of every picture */
    mf_plot_mag_key(cr, PAD, 50, 14, fl[0].mref, fl[0].n_elements);
  }
done:
  {
    int e2 = mf_canvas_close(&c, path, err == 0);
    if (!err) err = e2;
  }
  for (int i = 0; i < nfl; ++i) mf_fe_fields_free(&fl[i]);
  return err;
}

/* ---------------------------------------------------------------- VTU of the field */

static int write_field_vtu(const mf_field_view *v, const mf_mesh *mesh, const char *path) {
  int err = 0;
  FILE *f = NULL;
  char *tmp = NULL;
  double *Bn = NULL, *Hn = NULL;
  int *cnt = NULL;
  mf_mesh_data d;
  mf_mesh_view(mesh, &d);
  int nn = v->n_nodes, ne = v->n_elem, nq = v->n_qp;
  MF_MALLOC_GOTO(Bn, 2 * nn, double);
  MF_MALLOC_GOTO(Hn, 2 * nn, double);
  MF_MALLOC_GOTO(cnt, nn, int);
  static const double loc[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
  for (int e = 0; e < ne; ++e) {
    const int *en = v->elem_node + v->elem_start[e];
    const double *me = v->m + (size_t)e * (size_t)nq * 2;
    double mm[2] = {0, 0};
    for (int q = 0; q < nq; ++q) { mm[0] += me[2 * q] / nq; mm[1] += me[2 * q + 1] / nq; }
    for (int k = 0; k < 6; ++k) {
      double B[2];
      if (mf_field_view_B(v, e, loc[k][0], loc[k][1], B, NULL)) continue;
      int n = en[k];
      Bn[2 * n] += B[0]; Bn[2 * n + 1] += B[1];
      Hn[2 * n] += B[0] / MF_MU0 - mm[0]; Hn[2 * n + 1] += B[1] / MF_MU0 - mm[1];  /* H = B / mu0 - m */
      cnt[n]++;
    }
  }
  for (int i = 0; i < nn; ++i)
    if (cnt[i]) { Bn[2 * i] /= cnt[i]; Bn[2 * i + 1] /= cnt[i]; Hn[2 * i] /= cnt[i]; Hn[2 * i + 1] /= cnt[i]; }
  MF_CALL_GOTO(mf_atomic_open(path, &f, &tmp));
  const double *A = v->A;
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
  fprintf(f, "<!-- magfold MSS field at B = %.9g T, self-field %g: nodal averages of B (T) and H (A/m); Maxwell nodal forces (N) -->\n",
          v->B, v->self);
  fprintf(f, "<UnstructuredGrid><Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n", nn, ne);
  fprintf(f, "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int i = 0; i < nn; ++i) fprintf(f, "%.10g %.10g 0\n", v->xy[2 * i], v->xy[2 * i + 1]);
  fprintf(f, "</DataArray></Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
  for (int e = 0; e < ne; ++e) {
    const int *en = v->elem_node + v->elem_start[e];
    fprintf(f, "%d %d %d %d %d %d\n", en[0], en[1], en[2], en[3], en[4], en[5]);
  }
  fprintf(f, "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  for (int e = 0; e < ne; ++e) fprintf(f, "%d\n", 6 * (e + 1));
  fprintf(f, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (int e = 0; e < ne; ++e) fprintf(f, "22\n");
  fprintf(f, "</DataArray>\n</Cells>\n<PointData Vectors=\"B\">\n");
  fprintf(f, "<DataArray type=\"Float64\" Name=\"A_z\" format=\"ascii\">\n");
  for (int i = 0; i < nn; ++i) fprintf(f, "%.10g\n", A[i]);
  fprintf(f, "</DataArray>\n<DataArray type=\"Float64\" Name=\"B\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int i = 0; i < nn; ++i) fprintf(f, "%.10g %.10g 0\n", Bn[2 * i], Bn[2 * i + 1]);
  fprintf(f, "</DataArray>\n<DataArray type=\"Float64\" Name=\"H\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int i = 0; i < nn; ++i) fprintf(f, "%.10g %.10g 0\n", Hn[2 * i], Hn[2 * i + 1]);
  fprintf(f, "</DataArray>\n<DataArray type=\"Float64\" Name=\"maxwell_force\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int i = 0; i < nn; ++i) fprintf(f, "%.10g %.10g 0\n", v->force[2 * i], v->force[2 * i + 1]);
  fprintf(f, "</DataArray>\n</PointData>\n<CellData>\n<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n");
  for (int e = 0; e < ne; ++e) fprintf(f, "%d\n", d.elem_region[e]);
  fprintf(f, "</DataArray>\n<DataArray type=\"Float64\" Name=\"magnetization\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int e = 0; e < ne; ++e) {
    const double *me = v->m + (size_t)e * (size_t)nq * 2;
    double mm[2] = {0, 0};
    for (int q = 0; q < nq; ++q) { mm[0] += me[2 * q] / nq; mm[1] += me[2 * q + 1] / nq; }
    fprintf(f, "%.10g %.10g 0\n", mm[0], mm[1]);
  }
  fprintf(f, "</DataArray>\n</CellData>\n</Piece></UnstructuredGrid>\n</VTKFile>\n");
  err = mf_atomic_close(f, tmp, path, 1);
  f = NULL;
  tmp = NULL;
done:
  if (f) mf_atomic_close(f, tmp, path, 0);
  mf_free(Bn);
  mf_free(Hn);
  mf_free(cnt);
  return err;
}

int mf_mss_write_sweep(mf_model *m, const mf_result *r, const char *dir) {
  int err = 0;
  MF_CHECK(m && r && dir, MF_ERR_USAGE, "mf_mss_write_sweep: bad arguments");
  if (mkdir(dir, 0777) != 0 && errno != EEXIST)
    MF_CHECK(0, MF_ERR_IO, "%s: cannot create the directory (%s)", dir, strerror(errno));
  char path[4096];
  for (int row = 0; row < r->n_rows; ++row) {
    mf_field_view v;
    MF_CALL(mf_model_field_view(m, r, row, &v));
    snprintf(path, sizeof path, "%s/field_%04d.vtu", dir, row);
    MF_CALL(write_field_vtu(&v, v.mesh, path));
  }
  FILE *f = NULL;
  char *tmp = NULL;
  snprintf(path, sizeof path, "%s/field.pvd", dir);
  MF_CALL(mf_atomic_open(path, &f, &tmp));
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n");
  for (int row = 0; row < r->n_rows; ++row)
    fprintf(f, "<DataSet timestep=\"%.10g\" part=\"0\" file=\"field_%04d.vtu\"/>\n", r->B[row] * 1e3, row);
  fprintf(f, "</Collection>\n</VTKFile>\n");
  err = mf_atomic_close(f, tmp, path, 1);
  return err;
}

int mf_mss_summary(const mf_model *m, char *buf, size_t n) {
  mf_field_stats s;
  MF_CHECK(m && buf && n > 0, MF_ERR_USAGE, "mf_mss_summary: NULL argument");
  MF_CALL(mf_model_field_stats(m, &s));
  int mx = 0;
  double mean = 0.0;
  for (int i = 0; i < s.n_rows; ++i) { mx = s.row_iters[i] > mx ? s.row_iters[i] : mx; mean += s.row_iters[i]; }
  if (s.n_rows > 0) mean /= s.n_rows;
  snprintf(buf, n, "MSS: self-field %g; %ld staggered iterations in %d equilibria (per row: mean %.1f, max %d; per equilibrium max %d); field %d solves on %ld nodes, %.2f s of %.2f s",
           s.self, s.staggered_iters, s.equilibria, mean, mx, s.max_staggered, s.field_solves, s.field_nodes, s.t_field,
           s.t_field + s.t_mech);
  return 0;
}
