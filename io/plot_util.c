/* Helpers shared by the cairo pictures (see plot_util.h): canvas, colours, text, axes.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "plot_util.h"

#include <cairo-svg.h>
#include <math.h>
#include <string.h>

#include "mf_io.h"

/* ================================================================ canvas */

static cairo_status_t stream_write(void *closure, const unsigned char *data, unsigned int length) {
  return fwrite(data, 1, length, (FILE *)closure) == length ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

int mf_canvas_ext_is(const char *path, const char *ext) {
  const char *dot = strrchr(path, '.');
  const char *slash = strrchr(path, '/');
  if (!dot || (slash && slash > dot)) return 0;
  ++dot;
  for (; *dot && *ext; ++dot, ++ext) {
    char c = (*dot >= 'A' && *dot <= 'Z') ? (char)(*dot - 'A' + 'a') : *dot;
    if (c != *ext) return 0;
  }
  return !*dot && !*ext;
}

/* bytes of memory a picture may need beyond its image: three times the measured 2.7 MB */
#define CANVAS_ROOM (8.0 * 1048576.0)

int mf_canvas_open(mf_canvas *c, const char *path, double w, double h, unsigned flags) {
  int err = 0, plain = (flags & MF_CANVAS_PLAIN) != 0;
  memset(c, 0, sizeof *c);
  MF_CHECK(path && *path, MF_ERR_USAGE, "plot: no output path");
  c->svg = mf_canvas_ext_is(path, "svg");
  MF_CHECK(c->svg || mf_canvas_ext_is(path, "png"), MF_ERR_USAGE,
           "%s: cannot tell the picture type; use a .png or .svg name", path);
  MF_CALL_GOTO(mf_atomic_open(path, &c->f, &c->tmp));
  if (c->svg) {
    c->surface = cairo_svg_surface_create_for_stream(stream_write, c->f, w, h);
#if CAIRO_VERSION >= CAIRO_VERSION_ENCODE(1, 16, 0)
    if (!plain) cairo_svg_surface_set_document_unit(c->surface, CAIRO_SVG_UNIT_PX);
#endif
  } else {
    c->surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)w, (int)h);
  }
  MF_CHECK_GOTO(cairo_surface_status(c->surface) == CAIRO_STATUS_SUCCESS, MF_ERR_MEMORY, "%s: cannot draw: %s", path,
                cairo_status_to_string(cairo_surface_status(c->surface)));
  c->cr = cairo_create(c->surface);
  MF_CHECK_GOTO(cairo_status(c->cr) == CAIRO_STATUS_SUCCESS, MF_ERR_MEMORY, "%s: cannot draw: %s", path,
                cairo_status_to_string(cairo_status(c->cr)));
  /* Drawing the first picture of a run loads fontconfig's cache and the faces (measured: the
   * address space grows by 2.7 MB between opening and closing accordion4's fold plot, 0.6 MB
   * for a second picture), and encoding a PNG allocates zlib's state (about 0.4 MB). With less
   * room than that an allocation fails inside those libraries, some of which crash then
   * instead of returning an error (a SIGSEGV in a longjmp at ulimit -v 102 MB, 2.8 MB left):
   * a picture is not started with less than CANVAS_ROOM left. */
  double room = mf_memory_headroom(NULL);
  MF_CHECK_GOTO(room >= CANVAS_ROOM, MF_ERR_MEMORY, "%s: cannot draw: %.1f MB of memory left, a picture needs about %.0f MB "
                "beyond its image", path, room / 1048576.0, CANVAS_ROOM / 1048576.0);
  if (!plain) cairo_set_antialias(c->cr, CAIRO_ANTIALIAS_BEST);
  cairo_set_source_rgb(c->cr, 1, 1, 1);
  cairo_paint(c->cr);
  cairo_select_font_face(c->cr, MF_PLOT_FONT, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
done:
  return err;
}

int mf_canvas_close(mf_canvas *c, const char *path, int ok) {
  int err = 0;
  cairo_status_t st = CAIRO_STATUS_SUCCESS;
  if (c->cr) {
    st = cairo_status(c->cr);
    cairo_destroy(c->cr);
  }
  if (c->surface) {
    if (ok && st == CAIRO_STATUS_SUCCESS) {
      if (c->svg) {
        cairo_surface_finish(c->surface);
        st = cairo_surface_status(c->surface);
      } else {
        st = cairo_surface_write_to_png_stream(c->surface, stream_write, c->f);
      }
    }
    cairo_surface_destroy(c->surface);
  }
  /* libpng reports its own allocation failures as a PNG error: with our stream's writes all
   * done (no write error on the file), that is what fails while encoding a picture we made */
  int png_oom = st == CAIRO_STATUS_PNG_ERROR && c->f && !ferror(c->f);
  if (ok && png_oom)
    err = MF_ERROR(MF_ERR_MEMORY, "%s: cannot write the picture: libpng failed while encoding it (out of memory)", path);
  else if (ok && st != CAIRO_STATUS_SUCCESS)
    err = MF_ERROR(st == CAIRO_STATUS_WRITE_ERROR ? MF_ERR_IO
                   : st == CAIRO_STATUS_NO_MEMORY ? MF_ERR_MEMORY : MF_ERR_INTERNAL,
                   "%s: cannot write the picture: %s", path, cairo_status_to_string(st));
  if (c->f) {
    int e = mf_atomic_close(c->f, c->tmp, path, ok && !err);
    if (!err) err = e;
  }
  memset(c, 0, sizeof *c);
  return err;
}

/* ================================================================ colours */

mf_rgb mf_rgb_hex(unsigned v) {
  mf_rgb c = {((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0, (v & 255) / 255.0};
  return c;
}

mf_rgb mf_rgb_mix(mf_rgb a, mf_rgb b, double t) {
  mf_rgb c = {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
  return c;
}

void mf_plot_set_rgb(cairo_t *cr, mf_rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

mf_rgb mf_plot_palette(int i) {
  static const unsigned pal[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0x9467bd, 0xff7f0e,
                                 0x8c564b, 0xe377c2, 0x17becf, 0xbcbd22, 0x7f7f7f};
  return mf_rgb_hex(pal[i % 10]);
}

mf_rgb mf_plot_hsl(double h, double s, double l) {
  double c = (1 - fabs(2 * l - 1)) * s, hp = fmod(fmod(h, 360.0) + 360.0, 360.0) / 60.0;
  double x = c * (1 - fabs(fmod(hp, 2.0) - 1)), m = l - c / 2;
  mf_rgb o = {0, 0, 0};
  if (hp < 1) { o.r = c; o.g = x; }
  else if (hp < 2) { o.r = x; o.g = c; }
  else if (hp < 3) { o.g = c; o.b = x; }
  else if (hp < 4) { o.g = x; o.b = c; }
  else if (hp < 5) { o.r = x; o.b = c; }
  else { o.r = c; o.b = x; }
  o.r += m; o.g += m; o.b += m;
  return o;
}

/* ================================================================ magnetization */

mf_rgb mf_plot_nonmagnetic(void) { return mf_rgb_hex(0xbdbdbd); }

mf_rgb mf_plot_field_colour(double t, unsigned stops[3]) {
  static const unsigned S[3] = {0xffffff, 0xbcd4f0, 0x8d7bd0};
  if (stops) memcpy(stops, S, sizeof S);
  t = fmin(1.0, fmax(0.0, t));
  return t < 0.5 ? mf_rgb_mix(mf_rgb_hex(S[0]), mf_rgb_hex(S[1]), 2 * t) : mf_rgb_mix(mf_rgb_hex(S[1]), mf_rgb_hex(S[2]), 2 * t - 1);
}

mf_rgb mf_plot_mag_colour(double dx, double dy) {
  static const double ang[] = {0, 90, 180, 270, 360}, hue[] = {0, 42, 215, 285, 360};
  if (!(hypot(dx, dy) > 0)) return mf_plot_nonmagnetic();
  double a = atan2(dy, dx) * 180.0 / MF_PI, h = 0;
  if (a < 0) a += 360.0;
  for (int i = 0; i < 4; ++i)
    if (a <= ang[i + 1]) { h = hue[i] + (hue[i + 1] - hue[i]) * (a - ang[i]) / (ang[i + 1] - ang[i]); break; }
  return mf_plot_hsl(h, 0.68, 0.52);
}

mf_rgb mf_plot_mag_colour3(const double d[3]) {
  double n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(n > 0)) return mf_plot_nonmagnetic();
  double z = d[2] / n;
  mf_rgb c = hypot(d[0], d[1]) > 1e-12 * n ? mf_plot_mag_colour(d[0], d[1]) : mf_plot_nonmagnetic();
  return mf_rgb_mix(c, z > 0 ? mf_rgb_hex(0x2e9d4a) : mf_rgb_hex(0x7a4a2a), fabs(z));
}

static void mag_label3(char *buf, size_t cap, const double d[3]) {
  double n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (fabs(d[2]) < 1e-9 * n) { mf_plot_mag_label(buf, cap, d[0], d[1]); return; }
  if (hypot(d[0], d[1]) < 1e-9 * n) { snprintf(buf, cap, "M along %sz", d[2] > 0 ? "+" : "\xE2\x88\x92"); return; }
  if (fabs(d[2]) >= cos(10.0 * MF_PI / 180.0) * n) {   /* within 10 deg of the normal: one key for all */
    snprintf(buf, cap, "M \xE2\x89\x88 %sz", d[2] > 0 ? "+" : "\xE2\x88\x92");
    return;
  }
  snprintf(buf, cap, "M (%.2g, %.2g, %.2g)", d[0] / n, d[1] / n, d[2] / n);
}

void mf_plot_mag_label(char *buf, size_t cap, double dx, double dy) {
  if (fabs(dy) < 1e-9 * fabs(dx)) snprintf(buf, cap, "M along %sx", dx > 0 ? "+" : "\xE2\x88\x92");
  else if (fabs(dx) < 1e-9 * fabs(dy)) snprintf(buf, cap, "M along %sy", dy > 0 ? "+" : "\xE2\x88\x92");
  else {
    snprintf(buf, cap, "M at %.0f\xC2\xB0", atan2(dy, dx) * 180.0 / MF_PI);
    mf_plot_minus(buf + 5, cap - 5);
  }
}

int mf_plot_mag_distinct(const double *dirs, int n, double *out, int max) {
  int k = 0;
  for (int i = 0; i < n && k < max; ++i) {
    double d = hypot(dirs[2 * i], dirs[2 * i + 1]);
    if (!(d > 0)) continue;
    double u[2] = {dirs[2 * i] / d, dirs[2 * i + 1] / d};
    int dup = 0;
    for (int j = 0; j < k && !dup; ++j) dup = fabs(out[2 * j] - u[0]) < 1e-6 && fabs(out[2 * j + 1] - u[1]) < 1e-6;
    if (dup) continue;
    out[2 * k] = u[0];
    out[2 * k + 1] = u[1];
    ++k;
  }
  return k;
}

#define KEY_MAX 8
static double last_key[2 * KEY_MAX];
static int last_key_n;
static char notes[4096];

/* the key of directions dirs [stride n] (stride 2 or 3) */
static double mag_key(cairo_t *cr, double x, double y, double fs, const double *dirs, int n, int stride) {
  char buf[64], shown[KEY_MAX][64];
  double u3[3 * KEY_MAX];
  int k3 = 0;
  for (int i = 0; i < n && k3 < KEY_MAX; ++i) {
    const double *e = dirs + (size_t)stride * i;
    double d3[3] = {e[0], e[1], stride == 3 ? e[2] : 0.0}, nn = sqrt(d3[0] * d3[0] + d3[1] * d3[1] + d3[2] * d3[2]);
    if (!(nn > 0)) continue;
    int dup = 0;
    for (int j = 0; j < k3 && !dup; ++j)
      dup = fabs(u3[3 * j] - d3[0] / nn) < 1e-6 && fabs(u3[3 * j + 1] - d3[1] / nn) < 1e-6 && fabs(u3[3 * j + 2] - d3[2] / nn) < 1e-6;
    mag_label3(buf, sizeof buf, d3);
    for (int j = 0; j < k3 && !dup; ++j) dup = strcmp(shown[j], buf) == 0;   /* one key per label */
    if (dup) continue;
    snprintf(shown[k3], sizeof shown[k3], "%s", buf);
    for (int c = 0; c < 3; ++c) u3[3 * k3 + c] = d3[c] / nn;
    last_key[2 * k3] = u3[3 * k3];
    last_key[2 * k3 + 1] = u3[3 * k3 + 1];
    ++k3;
  }
  last_key_n = k3;
  mf_plot_font(cr, fs, 0, 0);
  for (int k = 0; k < last_key_n; ++k) {
    const double *d = u3 + 3 * k;
    double sw = 1.6 * fs, sh = 0.9 * fs;
    mf_plot_set_rgb(cr, mf_plot_mag_colour3(d));
    cairo_rectangle(cr, x, y - 0.5 * sh, sw, sh);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);                        /* the direction on the swatch */
    double cx = x + 0.5 * sw, r = 0.4 * sh;
    mf_plot_arrow(cr, cx - r * d[0], y + r * d[1], cx + r * d[0], y - r * d[1], 1.4, 0.35 * fs, 0);
    mag_label3(buf, sizeof buf, d);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    mf_plot_text(cr, x + sw + 0.45 * fs, y, buf, 0, 0.5);
    x += sw + 0.45 * fs + mf_plot_text_width(cr, buf) + 1.5 * fs;
  }
  mf_plot_note("magnetization key");
  return x;
}

double mf_plot_mag_key(cairo_t *cr, double x, double y, double fs, const double *dirs, int n) {
  return mag_key(cr, x, y, fs, dirs, n, 2);
}

double mf_plot_mag_key3(cairo_t *cr, double x, double y, double fs, const double *dirs, int n) {
  return mag_key(cr, x, y, fs, dirs, n, 3);
}

int mf_plot_last_key(double *out, int max) {
  for (int k = 0; k < last_key_n && k < max; ++k) { out[2 * k] = last_key[2 * k]; out[2 * k + 1] = last_key[2 * k + 1]; }
  return last_key_n;
}

void mf_plot_note(const char *what) {
  if (strstr(notes, what)) return;
  size_t n = strlen(notes);
  snprintf(notes + n, sizeof notes - n, "%s%s", n ? "," : "", what);
}
const char *mf_plot_notes(void) { return notes; }
void mf_plot_notes_reset(void) { notes[0] = 0; last_key_n = 0; }

void mf_plot_scale_bar(cairo_t *cr, double x1, double y, double s, double max_px, double fs) {
  char buf[32];
  if (!(s > 0) || !(max_px > 0)) return;
  double mm = mf_plot_nice_num(fmax(0.8 * max_px / s * 1e3, 1e-9), 1);
  while (mm * 1e-3 * s > max_px) mm = mf_plot_nice_num(mm * 0.6, 1) < mm ? mf_plot_nice_num(mm * 0.6, 1) : mm * 0.5;
  double x0 = x1 - mm * 1e-3 * s;
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 4);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_move_to(cr, x0, y); cairo_line_to(cr, x1, y);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1.5);
  cairo_move_to(cr, x0, y - 6); cairo_line_to(cr, x0, y + 6);
  cairo_move_to(cr, x1, y - 6); cairo_line_to(cr, x1, y + 6);
  cairo_stroke(cr);
  snprintf(buf, sizeof buf, "%g mm", mm);
  mf_plot_font(cr, fs, 0, 0);
  mf_plot_text(cr, x0 - 8, y, buf, 1.0, 0.5);
  mf_plot_note("scale bar");
}

void mf_plot_gravity(cairo_t *cr, double x, double y, double len, const double gdir[2], double fs) {
  double d = hypot(gdir[0], gdir[1]);
  if (!(d > 0)) return;
  double ux = gdir[0] / d, uy = -gdir[1] / d;                  /* device y points down */
  cairo_set_source_rgb(cr, 0.1, 0.45, 0.2);
  mf_plot_arrow(cr, x - 0.5 * len * ux, y - 0.5 * len * uy, x + 0.5 * len * ux, y + 0.5 * len * uy, 2.6, 0.3 * len, 0);
  mf_plot_font(cr, fs, 1, 1);
  mf_plot_text(cr, x - 0.5 * len * fabs(ux) - 0.3 * fs - 4, y, "g", 1, 0.5);
  mf_plot_note("gravity");
}

void mf_plot_clamp(cairo_t *cr, double x, double y, double nx, double ny, double hh) {
  double tx = -ny, ty = nx, dep = fmax(0.35 * hh, 6.0);         /* along the face; the wall behind it */
  cairo_save(cr);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.28);
  cairo_set_line_width(cr, 2.5);
  cairo_move_to(cr, x - hh * tx, y - hh * ty);
  cairo_line_to(cr, x + hh * tx, y + hh * ty);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1.2);
  int nh = (int)fmax(3, fmin(12, 2 * hh / 6));
  for (int i = 0; i <= nh; ++i) {
    double t = -hh + 2 * hh * i / nh, px = x + t * tx, py = y + t * ty;
    cairo_move_to(cr, px, py);
    cairo_line_to(cr, px - dep * nx - 0.6 * dep * tx, py - dep * ny - 0.6 * dep * ty);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
  mf_plot_note("clamp");
}

/* ================================================================ text */

void mf_plot_font(cairo_t *cr, double size, int bold, int italic) {
  cairo_select_font_face(cr, MF_PLOT_FONT, italic ? CAIRO_FONT_SLANT_ITALIC : CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double mf_plot_text_width(cairo_t *cr, const char *s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s, &e);
  return e.x_advance;
}

void mf_plot_text(cairo_t *cr, double x, double y, const char *s, double ax, double ay) {
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  double w = mf_plot_text_width(cr, s), cap = fe.ascent * 0.78; /* about the height of capitals */
  double base = ay >= 1 ? y : y + cap * (1 - 2 * ay) + (ay > 0 ? cap * ay : 0);
  cairo_move_to(cr, x - ax * w, base);
  cairo_show_text(cr, s);
}

void mf_plot_minus(char *s, size_t cap) {
  if (s[0] == '-' && strlen(s) + 3 < cap) {
    memmove(s + 3, s + 1, strlen(s));
    s[0] = (char)0xE2; s[1] = (char)0x88; s[2] = (char)0x92;
  }
}

/* ================================================================ axes and marks */

double mf_plot_nice_num(double x, int round_it) {
  double e = floor(log10(x)), f = x / pow(10, e), nf;
  if (round_it) nf = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  else nf = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
  return nf * pow(10, e);
}

void mf_plot_nice_axis(double *lo, double *hi, double *step, int n) {
  double range;
  if (!(*hi > *lo)) {
    double d = fabs(*lo) > 0 ? 0.1 * fabs(*lo) : 1.0;
    *lo -= d; *hi += d;
  }
  range = mf_plot_nice_num(*hi - *lo, 0);
  *step = mf_plot_nice_num(range / (n - 1), 1);
  *lo = floor(*lo / *step + 1e-9) * *step;
  *hi = ceil(*hi / *step - 1e-9) * *step;
}

void mf_plot_tick_label(char *buf, size_t cap, double v, double step) {
  int dec = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
  if (fabs(v) < 1e-12 * step) v = 0;
  snprintf(buf, cap, "%.*f", dec, v);
  mf_plot_minus(buf, cap);
}

double mf_plot_axes_x(const mf_plot_axes *a, double v) { return a->L + (v - a->xlo) / (a->xhi - a->xlo) * (a->R - a->L); }
double mf_plot_axes_y(const mf_plot_axes *a, double v) { return a->B - (v - a->ylo) / (a->yhi - a->ylo) * (a->B - a->T); }

void mf_plot_axes_draw(cairo_t *cr, const mf_plot_axes *a) {
  char buf[64];
  cairo_set_line_width(cr, 1);
  cairo_set_source_rgb(cr, 0.91, 0.91, 0.91);                       /* grid */
  for (double v = a->xlo; v <= a->xhi + 1e-9 * a->xstep; v += a->xstep) {
    double x = round(mf_plot_axes_x(a, v)) + 0.5;
    cairo_move_to(cr, x, a->T); cairo_line_to(cr, x, a->B);
  }
  for (double v = a->ylo; v <= a->yhi + 1e-9 * a->ystep; v += a->ystep) {
    double y = round(mf_plot_axes_y(a, v)) + 0.5;
    cairo_move_to(cr, a->L, y); cairo_line_to(cr, a->R, y);
  }
  cairo_stroke(cr);
  if (a->ylo < 0 && a->yhi > 0) {                                   /* zero line */
    double y = round(mf_plot_axes_y(a, 0)) + 0.5;
    cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
    cairo_set_line_width(cr, 1.2);
    cairo_move_to(cr, a->L, y); cairo_line_to(cr, a->R, y);
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);                          /* frame */
  cairo_set_line_width(cr, 1.3);
  cairo_rectangle(cr, a->L, a->T, a->R - a->L, a->B - a->T);
  cairo_stroke(cr);
  mf_plot_font(cr, 16, 0, 0);                                        /* ticks and labels */
  for (double v = a->xlo; v <= a->xhi + 1e-9 * a->xstep; v += a->xstep) {
    double x = round(mf_plot_axes_x(a, v)) + 0.5;
    cairo_move_to(cr, x, a->B); cairo_line_to(cr, x, a->B + 6); cairo_stroke(cr);
    mf_plot_tick_label(buf, sizeof buf, v, a->xstep);
    mf_plot_text(cr, x, a->B + 20, buf, 0.5, 0.5);
  }
  for (double v = a->ylo; v <= a->yhi + 1e-9 * a->ystep; v += a->ystep) {
    double y = round(mf_plot_axes_y(a, v)) + 0.5;
    cairo_move_to(cr, a->L - 6, y); cairo_line_to(cr, a->L, y); cairo_stroke(cr);
    mf_plot_tick_label(buf, sizeof buf, v, a->ystep);
    mf_plot_text(cr, a->L - 11, y, buf, 1, 0.5);
  }
}

void mf_plot_marker(cairo_t *cr, double x, double y, double r, mf_rgb c) {
  cairo_arc(cr, x, y, r, 0, 2 * MF_PI);
  mf_plot_set_rgb(cr, c);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 1.2);
  cairo_stroke(cr);
}

/* ================================================================ columns */

int mf_plot_fold_number(const char *name) {
  int k = 0, n = 0;
  if (strncmp(name, "fold", 4) != 0) return 0;
  if (sscanf(name + 4, "%d_deg%n", &k, &n) != 1 || n == 0 || name[4 + n] != '\0' || k < 1) return 0;
  return k;
}

int mf_plot_sd_col(const mf_table *t, const char *name) {
  char buf[MF_COLNAME_MAX + 4];
  if (!t) return -1;
  snprintf(buf, sizeof buf, "%s_sd", name);
  return mf_table_col(t, buf);
}

void mf_plot_arrow(cairo_t *cr, double x0, double y0, double x1, double y1, double lw, double hs, int notch) {
  double dx = x1 - x0, dy = y1 - y0, L = hypot(dx, dy);
  if (L < 1e-9) return;
  double ux = dx / L, uy = dy / L;
  if (hs > 0.8 * L) hs = 0.8 * L;
  cairo_set_line_width(cr, lw);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1 - ux * hs * 0.8, y1 - uy * hs * 0.8);                   /* shaft into the head */
  cairo_stroke(cr);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - ux * hs - uy * hs * 0.45, y1 - uy * hs + ux * hs * 0.45);
  if (notch) cairo_line_to(cr, x1 - ux * hs * 0.75, y1 - uy * hs * 0.75);
  cairo_line_to(cr, x1 - ux * hs + uy * hs * 0.45, y1 - uy * hs - ux * hs * 0.45);
  cairo_close_path(cr);
  cairo_fill(cr);
}
