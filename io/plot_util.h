/* Module-private helpers of the cairo pictures (io/plot.c, io/plot_panels.c,
 * io/mesh_plot.c): the output canvas, colours, text, axes and markers. Not installed;
 * nothing outside io/ includes this header.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_PLOT_UTIL_H
#define MF_PLOT_UTIL_H

#include "mf_private.h"

#include <cairo.h>
#include <stddef.h>
#include <stdio.h>

#include "mf_table.h"

/** Font family of every picture. */
#define MF_PLOT_FONT "sans"

/* ---- canvas ---- */

/** An output picture being drawn: the surface, its context, the temporary file behind it. */
typedef struct mf_canvas {
  cairo_surface_t *surface;
  cairo_t *cr;
  FILE *f;   /**< temporary file of mf_atomic_open */
  char *tmp; /**< its name, owned by the canvas */
  int svg;   /**< 1 SVG, 0 PNG */
} mf_canvas;

/** mf_canvas_open flag: cairo's default antialiasing and SVG document unit (pt), as mf_mesh_plot draws. */
#define MF_CANVAS_PLAIN 1u

/** 1 when @p path ends in "." @p ext (lower-case @p ext, the path's extension in any case), else 0. */
int mf_canvas_ext_is(const char *path, const char *ext);
/** Open @p path (.png or .svg) through mf_atomic_open and a white w x h surface (px; pt = px in SVG unless
 *  MF_CANVAS_PLAIN); on failure *c holds what to release with mf_canvas_close. */
int mf_canvas_open(mf_canvas *c, const char *path, double w, double h, unsigned flags);
/** Finish drawing and write (ok = 1) or discard (ok = 0) @p path; always releases everything and zeroes *c. */
int mf_canvas_close(mf_canvas *c, const char *path, int ok);

/* ---- colours ---- */

/** A colour, components in [0, 1]. */
typedef struct { double r, g, b; } mf_rgb;

/** Colour of 0xRRGGBB. */
mf_rgb mf_rgb_hex(unsigned v);
/** a + (b - a) t, componentwise. */
mf_rgb mf_rgb_mix(mf_rgb a, mf_rgb b, double t);
/** Make @p c the source of @p cr. */
void mf_plot_set_rgb(cairo_t *cr, mf_rgb c);
/** Colour @p i of the ten-colour series palette (blue, red, green, ...), repeating. */
mf_rgb mf_plot_palette(int i);

/** Colour of hue h (degrees), saturation s and lightness l in [0, 1]. */
mf_rgb mf_plot_hsl(double h, double s, double l);

/* ---- magnetization: one colour rule and one key for every picture ---- */

/** Colour of a magnetization direction (dx, dy) (any length): a hue wheel with +x red, +y amber,
 *  -x blue, -y purple, piecewise linear in the angle, so every direction has its own colour and
 *  opposite directions are far apart. (0, 0): not magnetic, the grey of mf_plot_nonmagnetic. Every
 *  picture that fills a magnetic patch (MEK shape, FE mesh, MSS field, mesh, sheet) uses it. */
mf_rgb mf_plot_mag_colour(double dx, double dy);
/** The same rule for a 3D direction (sheets): the hue of its (x, y) part, mixed towards green (+z)
 *  or brown (-z) by its z share; a direction in the x-y plane has the colour of mf_plot_mag_colour. */
mf_rgb mf_plot_mag_colour3(const double d[3]);
/** Key of 3D directions dirs [3 n] (sheets), as mf_plot_mag_key. */
double mf_plot_mag_key3(cairo_t *cr, double x, double y, double fs, const double *dirs, int n);
/** The |B| colour ramp of every field picture (MSS --plot, the viewer's section): t in [0, 1]
 *  (clamped) from white through light blue to violet; the ramp's stops into stops [3] (0xRRGGBB;
 *  may be NULL) for renderers that interpolate themselves. */
mf_rgb mf_plot_field_colour(double t, unsigned stops[3]);
/** Fill of non-magnetic material (substrate) in every picture. */
mf_rgb mf_plot_nonmagnetic(void);
/** Key label of direction (dx, dy): "M along +x", "M along −y", "M at 30°". */
void mf_plot_mag_label(char *buf, size_t cap, double dx, double dy);
/** Distinct directions (unit, within 1e-6 rad) of dirs [2 n] in order of first appearance, zero
 *  vectors skipped, at most max into out [2 max]; returns how many. */
int mf_plot_mag_distinct(const double *dirs, int n, double *out, int max);
/** Draw the magnetization key in a row from (x, y) (y: the row's middle) in font size fs: a swatch and
 *  label per distinct direction of dirs [2 n] (at most 8). Returns the x after the last entry. The
 *  entries are recorded for mf_plot_last_key. */
double mf_plot_mag_key(cairo_t *cr, double x, double y, double fs, const double *dirs, int n);
/** What the last picture drew (for tests): its key's directions (out [2 max]) and count, and the
 *  marks it drew with mf_plot_note (a comma-separated list, e.g. "gravity,clamp,scale bar"). */
int mf_plot_last_key(double *out, int max);
/** Record that the picture drew mark @p what (test hook; see mf_plot_last_key). */
void mf_plot_note(const char *what);
/** The marks noted since mf_plot_notes_reset (never NULL). */
const char *mf_plot_notes(void);
void mf_plot_notes_reset(void);
/** Scale bar of a nice length at most max_px long for s px per metre, drawn from its right end (x1, y)
 *  leftwards with its label to the left; noted as "scale bar". */
void mf_plot_scale_bar(cairo_t *cr, double x1, double y, double s, double max_px, double fs);
/** The gravity vector (unit direction gdir of the picture's x, y-up frame), an arrow of length len px
 *  centred on (x, y) with "g" beside it; noted as "gravity". Nothing for a zero vector. */
void mf_plot_gravity(cairo_t *cr, double x, double y, double len, const double gdir[2], double fs);
/** A clamp (hatched wall) at device (x, y) along the device direction (nx, ny) (outward normal of the
 *  clamped face, unit) over half-height hh px; noted as "clamp". */
void mf_plot_clamp(cairo_t *cr, double x, double y, double nx, double ny, double hh);

/* ---- text ---- */

/** Select MF_PLOT_FONT of @p size (px), bold and/or italic. */
void mf_plot_font(cairo_t *cr, double size, int bold, int italic);
/** Advance width of @p s in the current font (px). */
double mf_plot_text_width(cairo_t *cr, const char *s);
/** Text anchored at (x, y): ax = 0 left, 0.5 centre, 1 right; ay = 0 top, 0.5 middle, 1 baseline. */
void mf_plot_text(cairo_t *cr, double x, double y, const char *s, double ax, double ay);
/** Replace a leading '-' of @p s (buffer of @p cap bytes) by a typographic minus. */
void mf_plot_minus(char *s, size_t cap);

/* ---- axes and marks ---- */

/** A nice number near x > 0: 1, 2, 5 or 10 x 10^k, rounded or not smaller (Heckbert, Graphics Gems 1990). */
double mf_plot_nice_num(double x, int round_it);
/** Widen [*lo, *hi] to multiples of a nice *step giving about n ticks; an empty range is widened first. */
void mf_plot_nice_axis(double *lo, double *hi, double *step, int n);
/** Label of tick @p v on an axis of @p step: as many decimals as the step needs, typographic minus. */
void mf_plot_tick_label(char *buf, size_t cap, double v, double step);
/** An axes box: the plot rectangle (device units: left, top, right, bottom) showing data
 *  [xlo, xhi] x [ylo, yhi] with ticks every xstep / ystep: light grid, the y = 0 line when
 *  the range spans it, the frame, ticks and tick labels. */
typedef struct {
  double L, T, R, B;
  double xlo, xhi, xstep, ylo, yhi, ystep;
} mf_plot_axes;
/** Device x / y of data value v on the axes. */
double mf_plot_axes_x(const mf_plot_axes *a, double v);
double mf_plot_axes_y(const mf_plot_axes *a, double v);
/** Draw grid, zero line, frame, ticks and tick labels of the axes. */
void mf_plot_axes_draw(cairo_t *cr, const mf_plot_axes *a);
/** Arrow from (x0, y0) to (x1, y1) in device units: a butt-capped shaft of width lw and a filled
 *  head of length hs (at most 0.8 of the arrow), notched when notch = 1. In the current colour. */
void mf_plot_arrow(cairo_t *cr, double x0, double y0, double x1, double y1, double lw, double hs, int notch);
/** Data point: a disc of radius @p r filled with @p c, white rim. */
void mf_plot_marker(cairo_t *cr, double x, double y, double r, mf_rgb c);

/* ---- columns ---- */

/** k of a column named "fold<k>_deg" (k >= 1), else 0. */
int mf_plot_fold_number(const char *name);
/** Column "<name>_sd" of @p t, -1 when absent or @p t is NULL. */
int mf_plot_sd_col(const mf_table *t, const char *name);

#endif
