/* The interactive 3D viewer page: a scene (vertices per step, triangles, edges, arrows, supports)
 * built from a sheet's vertices or a strip's shapes, written as JSON into the embedded page
 * template. Positions and arrows are quantised to 16 bits in the bounding box of every step
 * (base64); the topology is written once. Geometry only.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_fe_io.h"
#include "mf_io.h"
#include "mf_mesh.h"
#include "mf_view_io.h"
#include "plot_util.h"

extern const char mf_view_html_text[];

const char *mf_view_template(void) { return mf_view_html_text; }

/* the page template's placeholder that the scene's JSON replaces */
#define DATA_MARK "/*@MF_VIEW_DATA@*/"

/* edge kinds of the scene, and their colours (those of the sheet picture, io/sheet_plot.c) */
enum { LINE_BOUNDARY = 0, LINE_MOUNTAIN, LINE_VALLEY, LINE_FLAT, LINE_CUT, LINE_KINDS };
static const unsigned LINE_RGB[LINE_KINDS] = {0x202020, 0xd62728, 0x1f5fbf, 0x7f7f7f, 0x2ca02c};
static const char *const LINE_NAME[LINE_KINDS] = {"boundary", "mountain", "valley", "flat / unassigned", "cut"};

#define MAX_STYLES 64
#define MAX_MARKS 48   /* support marks drawn at most (a 3D solid's clamp has hundreds of nodes) */

/* The magnetic field on the section z = 0 of a 2D Maxwell-stress model: the field mesh's P2
 * triangles near the structure, each drawn as its four linear sub-triangles through its six nodes,
 * coloured by the nodal |B| of every step. nv == 0: none. */
typedef struct {
  int nv, nt, ne;     /* vertices (field-mesh nodes), sub-triangles, field elements in the window */
  int n_nodes, n_elem;/* the field mesh's counts (the same at every step) */
  int *node;          /* [nv] the field-mesh node of each vertex */
  int *of;            /* [n_nodes] the vertex of a node, -1 outside the window */
  int *elem;          /* [ne] the window's field elements */
  int *tri;           /* [3 nt] */
  double *xy;         /* [nf][2 nv] m, in the plane z = 0 */
  double *B;          /* [nf][nv] |B| of the nodal mean B, mT */
  double top;         /* mT: the colour bar's top, the largest element-centre |B| of the window over the steps */
  unsigned char *set; /* [nf] 1 once the step is given */
} view_section;

/* A scene: nv vertices at nf steps, nt triangles each with a style (top and bottom colour), nl
 * edges each with a kind, na arrows per step (base and tip), the supported vertices. */
typedef struct {
  int nv, nf, nt, nl, na, nfix;
  double *xyz;     /* [nf][3 nv] m */
  int *tri;        /* [3 nt] */
  unsigned char *tri_style; /* [nt] */
  int *line;       /* [2 nl] */
  unsigned char *line_kind; /* [nl] */
  double *arrow;   /* [nf][6 na] base xyz, tip xyz, m */
  int *fixed;      /* [nfix] */
  int n_styles;
  unsigned style[MAX_STYLES][2]; /* 0xRRGGBB of the top and the bottom side */
  char style_name[MAX_STYLES][48];
  double field[3], gravity[3];
  int up;          /* the axis that is up in the views: 1 y (strips), 2 z (sheets) */
  int mirror;      /* > 0: the last `mirror` vertices are the first ones with z negated (not written) */
  double *scalar;  /* [nf][nv] a value per vertex to colour by (NULL: none), in scalar_unit */
  int *line_crease; /* [nl] the crease (1-based) of each edge, 0 none (NULL: no creases' energy) */
  const char *scalar_name, *scalar_unit;
  const char *kind;
  view_section sec;
} scene;

static void scene_free(scene *sc) {
  mf_free(sc->xyz);
  mf_free(sc->tri);
  mf_free(sc->tri_style);
  mf_free(sc->line);
  mf_free(sc->line_kind);
  mf_free(sc->arrow);
  mf_free(sc->fixed);
  mf_free(sc->scalar);
  mf_free(sc->line_crease);
  mf_free(sc->sec.node);
  mf_free(sc->sec.of);
  mf_free(sc->sec.elem);
  mf_free(sc->sec.tri);
  mf_free(sc->sec.xy);
  mf_free(sc->sec.B);
  mf_free(sc->sec.set);
  memset(sc, 0, sizeof *sc);
}

static int scene_alloc(scene *sc, int nv, int nf, int nt, int nl, int na, int nfix) {
  int err = 0;
  sc->nv = nv; sc->nf = nf; sc->nt = nt; sc->nl = nl; sc->na = na; sc->nfix = nfix;
  MF_CHECK(nv > 0 && nf > 0 && nt > 0, MF_ERR_USAGE, "viewer: %d vertices, %d steps, %d triangles", nv, nf, nt);
  MF_MALLOC_GOTO(sc->xyz, (size_t)nf * 3 * (size_t)nv, double);
  MF_MALLOC_GOTO(sc->tri, 3 * (size_t)nt, int);
  MF_MALLOC_GOTO(sc->tri_style, (size_t)nt, unsigned char);
  MF_MALLOC_GOTO(sc->line, 2 * (size_t)nl + 1, int);
  MF_MALLOC_GOTO(sc->line_kind, (size_t)nl + 1, unsigned char);
  MF_MALLOC_GOTO(sc->arrow, (size_t)nf * 6 * (size_t)na + 1, double);
  MF_MALLOC_GOTO(sc->fixed, (size_t)nfix + 1, int);
done:
  return err;
}

static unsigned rgb_hex(mf_rgb c) {
  unsigned r = (unsigned)lround(255 * c.r), g = (unsigned)lround(255 * c.g), b = (unsigned)lround(255 * c.b);
  return (r << 16) | (g << 8) | b;
}

/* the style of (top, bottom, name), added when new; -1 when the table is full */
static int scene_style(scene *sc, unsigned top, unsigned bottom, const char *name) {
  for (int i = 0; i < sc->n_styles; ++i)
    if (sc->style[i][0] == top && sc->style[i][1] == bottom && strcmp(sc->style_name[i], name) == 0) return i;
  if (sc->n_styles == MAX_STYLES) return -1;
  sc->style[sc->n_styles][0] = top;
  sc->style[sc->n_styles][1] = bottom;
  snprintf(sc->style_name[sc->n_styles], sizeof sc->style_name[0], "%s", name);
  return sc->n_styles++;
}

/* ================================================================ writing */

static const char B64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/* bytes as base64 in a JSON string */
static void put_base64(FILE *f, const unsigned char *b, size_t n) {
  fputc('"', f);
  for (size_t i = 0; i < n; i += 3) {
    unsigned v = (unsigned)b[i] << 16 | (i + 1 < n ? (unsigned)b[i + 1] << 8 : 0u) | (i + 2 < n ? b[i + 2] : 0u);
    char q[4] = {B64[v >> 18 & 63], B64[v >> 12 & 63], i + 1 < n ? B64[v >> 6 & 63] : '=', i + 2 < n ? B64[v & 63] : '='};
    fwrite(q, 1, 4, f);
  }
  fputc('"', f);
}

/* n non-negative integers as little-endian unsigned integers of w bytes (2 or 4) in base64 */
static int put_uint(FILE *f, const int *v, size_t n, int w) {
  int err = 0;
  unsigned char *b = NULL;
  size_t sw = (size_t)w;
  MF_MALLOC_GOTO(b, sw * n + 1, unsigned char);
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < sw; ++k) b[sw * i + k] = (unsigned char)((unsigned)v[i] >> (8 * k) & 255u);
  put_base64(f, b, sw * n);
done:
  mf_free(b);
  return err;
}

/* n points p [d n] (d components each, 2 or 3) quantised to 16 bits in the box lo + [0, span],
 * little-endian, base64 */
static int put_q16(FILE *f, const double *p, size_t n, int d, const double lo[3], const double span[3]) {
  int err = 0;
  unsigned char *b = NULL;
  size_t sd = (size_t)d;
  MF_MALLOC_GOTO(b, 2 * sd * n + 1, unsigned char);
  for (size_t i = 0; i < sd * n; ++i) {
    double t = span[i % sd] > 0 ? (p[i] - lo[i % sd]) / span[i % sd] : 0.0;
    long q = lround(65535.0 * fmin(fmax(t, 0.0), 1.0));
    b[2 * i] = (unsigned char)(q & 255);
    b[2 * i + 1] = (unsigned char)(q >> 8 & 255);
  }
  put_base64(f, b, 2 * sd * n);
done:
  mf_free(b);
  return err;
}

/* a JSON string: quotes, backslashes and control characters escaped, '<' as \u003c (no "</script>") */
static void put_string(FILE *f, const char *s) {
  fputc('"', f);
  for (const unsigned char *c = (const unsigned char *)(s ? s : ""); *c; ++c) {
    if (*c == '"' || *c == '\\') fprintf(f, "\\%c", *c);
    else if (*c < 0x20 || *c == '<' || *c == '>' || *c == '&') fprintf(f, "\\u%04x", *c);
    else fputc(*c, f);
  }
  fputc('"', f);
}

static void put_doubles(FILE *f, const double *v, int n, double scale) {
  fputc('[', f);
  for (int i = 0; i < n; ++i) fprintf(f, "%s%.6g", i ? "," : "", isfinite(v[i]) ? v[i] * scale : 0.0);
  fputc(']', f);
}

typedef struct {
  const scene *sc;
  const mf_view_steps *st;
} page_ctx;

/* the bounding box of every step's vertices and arrows */
static void scene_box(const scene *sc, double lo[3], double span[3]) {
  double hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  lo[0] = lo[1] = lo[2] = INFINITY;
  size_t nx = (size_t)sc->nf * (size_t)sc->nv, na = (size_t)sc->nf * 2 * (size_t)sc->na;
  for (size_t i = 0; i < nx + na; ++i) {
    const double *p = i < nx ? sc->xyz + 3 * i : sc->arrow + 3 * (i - nx);
    for (int k = 0; k < 3; ++k) {
      lo[k] = fmin(lo[k], p[k]);
      hi[k] = fmax(hi[k], p[k]);
    }
  }
  for (int k = 0; k < 3; ++k) span[k] = hi[k] - lo[k];
}

/* every step's vertices, without the mirrored ones */
static int put_positions(FILE *f, const scene *sc, const double lo[3], const double span[3]) {
  int err = 0;
  size_t nw = (size_t)(sc->nv - sc->mirror), nv = (size_t)sc->nv;
  double *p = NULL;
  if (sc->mirror == 0) return put_q16(f, sc->xyz, (size_t)sc->nf * nv, 3, lo, span);
  MF_MALLOC_GOTO(p, (size_t)sc->nf * 3 * nw, double);
  for (size_t k = 0; k < (size_t)sc->nf; ++k) memcpy(p + k * 3 * nw, sc->xyz + k * 3 * nv, 3 * nw * sizeof *p);
  MF_CALL_GOTO(put_q16(f, p, (size_t)sc->nf * nw, 3, lo, span));
done:
  mf_free(p);
  return err;
}

/* the values to colour by: their range over every step, 16-bit steps of it (without the mirrored
 * vertices, which repeat the first ones' values) */
static int put_scalar(FILE *f, const scene *sc) {
  int err = 0;
  size_t nw = (size_t)(sc->nv - sc->mirror), nv = (size_t)sc->nv, n = (size_t)sc->nf * nw;
  double lo = INFINITY, hi = -INFINITY;
  unsigned char *b = NULL;
  for (size_t k = 0; k < (size_t)sc->nf; ++k)
    for (size_t i = 0; i < nw; ++i) {
      double v = sc->scalar[k * nv + i];
      if (isfinite(v)) { lo = fmin(lo, v); hi = fmax(hi, v); }
    }
  if (!(hi >= lo)) lo = hi = 0;
  MF_MALLOC_GOTO(b, 2 * n + 1, unsigned char);
  for (size_t k = 0; k < (size_t)sc->nf; ++k)
    for (size_t i = 0; i < nw; ++i) {
      double v = sc->scalar[k * nv + i], t = hi > lo && isfinite(v) ? (v - lo) / (hi - lo) : 0.0;
      long q = lround(65535.0 * fmin(fmax(t, 0.0), 1.0));
      b[2 * (k * nw + i)] = (unsigned char)(q & 255);
      b[2 * (k * nw + i) + 1] = (unsigned char)(q >> 8 & 255);
    }
  fprintf(f, ",\n\"scalar\":{\"name\":");
  put_string(f, sc->scalar_name);
  fprintf(f, ",\"unit\":");
  put_string(f, sc->scalar_unit);
  fprintf(f, ",\"lo\":%.6g,\"hi\":%.6g,\"data\":", lo, hi);
  put_base64(f, b, 2 * n);
  fputc('}', f);
done:
  mf_free(b);
  return err;
}

/* the creases' bending energy (J) of every step, their stiffness (N m/rad), each edge's crease, and
 * the unit of the colour bar: mJ from 0.1 mJ up, uJ below */
static void put_crease_energy(FILE *f, const scene *sc, const mf_view_steps *st) {
  size_t n = (size_t)st->n_frames * (size_t)st->n_creases;
  double hi = 0.0;
  for (size_t i = 0; i < n; ++i)
    if (isfinite(st->crease_energy[i])) hi = fmax(hi, st->crease_energy[i]);
  int milli = hi >= 1e-4;
  fprintf(f, ",\n\"creaseEnergy\":{\"name\":\"bending energy per crease\",\"unit\":\"%s\",\"scale\":%g,\"hi_J\":%.6g,\"k_Nm\":",
          milli ? "mJ" : "uJ", milli ? 1e3 : 1e6, hi);
  put_doubles(f, st->crease_k, st->n_creases, 1.0);
  fprintf(f, ",\"E_J\":");
  put_doubles(f, st->crease_energy, (int)n, 1.0);
  fprintf(f, ",\"lineCrease\":[");
  for (int e = 0; e < sc->nl; ++e) fprintf(f, "%s%d", e ? "," : "", sc->line_crease[e]);
  fprintf(f, "]}");
}

/* the field's section: its triangles, every step's vertices (x, y: 16-bit steps of their own box) and
 * |B| (16-bit steps of [0, top], clipped at the top), the colour ramp of the field pictures */
static int put_section(FILE *f, const scene *sc) {
  const view_section *S = &sc->sec;
  int err = 0;
  size_t n = (size_t)sc->nf * (size_t)S->nv;
  double lo[3] = {INFINITY, INFINITY, 0.0}, hi[3] = {-INFINITY, -INFINITY, 0.0}, span[3];
  unsigned stops[3];
  unsigned char *b = NULL;
  for (size_t i = 0; i < 2 * n; ++i) { lo[i % 2] = fmin(lo[i % 2], S->xy[i]); hi[i % 2] = fmax(hi[i % 2], S->xy[i]); }
  for (int k = 0; k < 3; ++k) span[k] = hi[k] - lo[k];
  mf_plot_field_colour(0.0, stops);
  MF_MALLOC_GOTO(b, 2 * n + 1, unsigned char);
  for (size_t i = 0; i < n; ++i) {
    double t = S->top > 0 && isfinite(S->B[i]) ? S->B[i] / S->top : 0.0;
    long q = lround(65535.0 * fmin(fmax(t, 0.0), 1.0));
    b[2 * i] = (unsigned char)(q & 255);
    b[2 * i + 1] = (unsigned char)(q >> 8 & 255);
  }
  int w = S->nv <= 65536 ? 2 : 4;
  fprintf(f, ",\n\"section\":{\"name\":\"|B| on the section z = 0\",\"unit\":\"mT\",\"top\":%.6g,\"ramp\":[\"#%06x\",\"#%06x\",\"#%06x\"],"
          "\"nv\":%d,\"nt\":%d,\"indexBytes\":%d,\"box\":", S->top, stops[0], stops[1], stops[2], S->nv, S->nt, w);
  double box[6] = {lo[0], lo[1], lo[2], span[0], span[1], span[2]};
  put_doubles(f, box, 6, 1.0);
  fprintf(f, ",\"tri\":");
  MF_CALL_GOTO(put_uint(f, S->tri, 3 * (size_t)S->nt, w));
  fprintf(f, ",\"pos\":");
  MF_CALL_GOTO(put_q16(f, S->xy, n, 2, lo, span));
  fprintf(f, ",\"data\":");
  put_base64(f, b, 2 * n);
  fputc('}', f);
done:
  mf_free(b);
  return err;
}

static int put_scene(FILE *f, const scene *sc, const mf_view_steps *st) {
  double lo[3], span[3];
  scene_box(sc, lo, span);
  MF_CHECK(isfinite(span[0] + span[1] + span[2]), MF_ERR_USAGE, "viewer: the steps have no finite coordinates");
  fprintf(f, "{\"format\":\"magfold-view-1\",\"title\":");
  put_string(f, st->title && *st->title ? st->title : "magfold");
  fprintf(f, ",\"engine\":");
  put_string(f, st->engine);
  fprintf(f, ",\"kind\":\"%s\",\"up\":%d,\"nv\":%d,\"mirror\":%d,\"nf\":%d,\"nt\":%d,\"nl\":%d,\"na\":%d,\n\"box\":",
          sc->kind, sc->up, sc->nv, sc->mirror, sc->nf, sc->nt, sc->nl, sc->na);
  double box[6] = {lo[0], lo[1], lo[2], span[0], span[1], span[2]};
  put_doubles(f, box, 6, 1.0);
  fprintf(f, ",\"field\":");
  put_doubles(f, sc->field, 3, 1.0);
  fprintf(f, ",\"gravity\":");
  put_doubles(f, sc->gravity, 3, 1.0);
  fprintf(f, ",\n\"B_mT\":");
  put_doubles(f, st->B, st->n_frames, 1e3);
  if (st->n_negative) {
    fprintf(f, ",\n\"unstable\":[");
    for (int i = 0; i < st->n_frames; ++i) fprintf(f, "%s%d", i ? "," : "", st->n_negative[i] > 0);
    fputc(']', f);
  }
  fprintf(f, ",\n\"nc\":%d,\"fold_deg\":", st->n_creases);
  put_doubles(f, st->fold ? st->fold : st->B, st->fold ? st->n_frames * st->n_creases : 0, 180.0 / MF_PI);
  fprintf(f, ",\n\"styles\":[");
  for (int i = 0; i < sc->n_styles; ++i) {
    fprintf(f, "%s[\"#%06x\",\"#%06x\",", i ? "," : "", sc->style[i][0], sc->style[i][1]);
    put_string(f, sc->style_name[i]);
    fputc(']', f);
  }
  fprintf(f, "],\"lineKinds\":[");
  for (int i = 0; i < LINE_KINDS; ++i) {
    fprintf(f, "%s[\"#%06x\",", i ? "," : "", LINE_RGB[i]);
    put_string(f, LINE_NAME[i]);
    fputc(']', f);
  }
  fprintf(f, "],\"arrowColour\":\"#e07b00\",\"fieldColour\":\"#7b2cbf\",\"gravityColour\":\"#1a7333\",\n\"fixed\":[");
  for (int i = 0; i < sc->nfix; ++i) fprintf(f, "%s%d", i ? "," : "", sc->fixed[i]);
  fprintf(f, "],\n\"triStyle\":");
  put_base64(f, sc->tri_style, (size_t)sc->nt);
  fprintf(f, ",\n\"lineKind\":");
  put_base64(f, sc->line_kind, (size_t)sc->nl);
  int w = sc->nv <= 65536 ? 2 : 4;                                 /* bytes per vertex index */
  fprintf(f, ",\n\"indexBytes\":%d,\"tri\":", w);
  MF_CALL(put_uint(f, sc->tri, 3 * (size_t)sc->nt, w));
  fprintf(f, ",\n\"lines\":");
  MF_CALL(put_uint(f, sc->line, 2 * (size_t)sc->nl, w));
  fprintf(f, ",\n\"pos\":");
  MF_CALL(put_positions(f, sc, lo, span));
  if (sc->scalar) MF_CALL(put_scalar(f, sc));
  if (sc->sec.nv > 0) MF_CALL(put_section(f, sc));
  if (sc->line_crease && st->crease_energy && st->crease_k && st->n_creases > 0) put_crease_energy(f, sc, st);
  fprintf(f, ",\n\"arrows\":");
  MF_CALL(put_q16(f, sc->arrow, (size_t)sc->nf * 2 * (size_t)sc->na, 3, lo, span));
  fprintf(f, "}");
  return 0;
}

/* the template up to its data mark, the scene, the rest of the template */
static int page_body(FILE *f, const void *vctx) {
  const page_ctx *c = vctx;
  const char *t = mf_view_html_text, *mark = strstr(t, DATA_MARK);
  MF_CHECK(mark != NULL, MF_ERR_INTERNAL, "viewer: the page template has no data mark %s", DATA_MARK);
  fwrite(t, 1, (size_t)(mark - t), f);
  MF_CALL(put_scene(f, c->sc, c->st));
  fputs(mark + strlen(DATA_MARK), f);
  return 0;
}

static int scene_write(const scene *sc, const mf_view_steps *st, const char *path) {
  page_ctx c = {sc, st};
  MF_CHECK(st->n_creases == 0 || st->fold, MF_ERR_USAGE, "viewer: %d creases without fold angles", st->n_creases);
  return mf_atomic_write(path, page_body, &c);
}

/* ================================================================ sheets */

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross3(const double *a, const double *b, double *c) {
  c[0] = a[1] * b[2] - a[2] * b[1]; c[1] = a[2] * b[0] - a[0] * b[2]; c[2] = a[0] * b[1] - a[1] * b[0];
}
static void unit3(double *a) {
  double n = sqrt(dot3(a, a));
  if (n > 0) for (int k = 0; k < 3; ++k) a[k] /= n;
}

/* barycentric coordinates of flat point p in flat triangle (a, b, c) */
static void bary(const double *a, const double *b, const double *c, const double *p, double w[3]) {
  double d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  w[1] = ((p[0] - a[0]) * (c[1] - a[1]) - (p[1] - a[1]) * (c[0] - a[0])) / d;
  w[2] = ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])) / d;
  w[0] = 1.0 - w[1] - w[2];
}

/* the largest triangle of face f (the patch on it is mapped by its affine map), -1 when none */
static int face_ref_tri(const int *tri, const int *tf, int nt, const double *X, int f) {
  int best = -1;
  double ba = -1.0;
  for (int t = 0; t < nt; ++t) {
    if (tf[t] != f) continue;
    const int *v = tri + 3 * t;
    double a = fabs((X[2 * v[1]] - X[2 * v[0]]) * (X[2 * v[2] + 1] - X[2 * v[0] + 1]) -
                    (X[2 * v[1] + 1] - X[2 * v[0] + 1]) * (X[2 * v[2]] - X[2 * v[0]]));
    if (a > ba) { ba = a; best = t; }
  }
  return best;
}

/* the flat (E) and folded (T) triads of triangle v: e1 along its first side, e3 its normal */
static void triads(const double *X, const double *x, const int *v, double E[3][3], double T[3][3]) {
  double vv[3];
  E[0][0] = X[2 * v[1]] - X[2 * v[0]]; E[0][1] = X[2 * v[1] + 1] - X[2 * v[0] + 1]; E[0][2] = 0;
  E[2][0] = 0; E[2][1] = 0; E[2][2] = 1;
  unit3(E[0]);
  cross3(E[2], E[0], E[1]);
  for (int z = 0; z < 3; ++z) { T[0][z] = x[3 * v[1] + z] - x[3 * v[0] + z]; vv[z] = x[3 * v[2] + z] - x[3 * v[0] + z]; }
  cross3(T[0], vv, T[2]);
  unit3(T[0]);
  unit3(T[2]);
  cross3(T[2], T[0], T[1]);
}

/* a sheet's patch polygon: its centroid (flat) and signed area */
static double patch_centroid(const mf_sheet_patch *pq, double cen[2]) {
  double area = 0;
  cen[0] = cen[1] = 0;
  for (int j = 0; j < pq->n; ++j) {
    int k = (j + 1) % pq->n;
    double c = pq->xy[j][0] * pq->xy[k][1] - pq->xy[k][0] * pq->xy[j][1];
    area += c;
    cen[0] += (pq->xy[j][0] + pq->xy[k][0]) * c;
    cen[1] += (pq->xy[j][1] + pq->xy[k][1]) * c;
  }
  if (area != 0) { cen[0] /= 3 * area; cen[1] /= 3 * area; }
  return 0.5 * area;
}

static int edge_line_kind(mf_edge_kind k) {
  switch (k) {
    case MF_EDGE_MOUNTAIN: return LINE_MOUNTAIN;
    case MF_EDGE_VALLEY: return LINE_VALLEY;
    case MF_EDGE_FLAT: case MF_EDGE_UNASSIGNED: return LINE_FLAT;
    case MF_EDGE_CUT: return LINE_CUT;
    default: return LINE_BOUNDARY;
  }
}

typedef struct {
  const mf_sheet *s;
  const int *tri, *tf;
  int nt, nvs, np;
  double *X;     /* [2 nvs] flat */
  int *ref;      /* [np] each patch's reference triangle (-1: not drawn) */
  int *cnt;      /* [nvs] workspace of sheet_strain */
  double Ls;     /* m: the sheet's size from the origin */
} sheet_ctx;

/* the sheet's triangles (fixed faces in their own style) and the patches' fans */
static int sheet_topology(scene *sc, const sheet_ctx *c) {
  const mf_sheet *s = c->s;
  int top = scene_style(sc, 0xbcd3ea, 0xe3c9a0, "sheet"), held = scene_style(sc, 0x8a97a6, 0xa3927a, "fixed face");
  for (int t = 0; t < c->nt; ++t) {
    int fixed = 0, nfix = 0;                                   /* a fixed face, or a triangle of fixed vertices */
    for (int k = 0; k < mf_sheet_n_fixed_faces(s) && !fixed; ++k) fixed = mf_sheet_fixed_face(s, k, NULL) == c->tf[t];
    for (int k = 0; k < mf_sheet_n_fixed_vertices(s); ++k)
      for (int j = 0; j < 3; ++j) nfix += mf_sheet_fixed_vertex(s, k, NULL) == c->tri[3 * t + j];
    fixed |= nfix >= 3;
    memcpy(sc->tri + 3 * t, c->tri + 3 * t, 3 * sizeof(int));
    sc->tri_style[t] = (unsigned char)(fixed ? held : top);
  }
  int v0 = c->nvs, t0 = c->nt;
  for (int i = 0; i < c->np; ++i) {
    const mf_sheet_patch *pq = mf_sheet_patch_get(s, i);
    if (c->ref[i] < 0) continue;
    unsigned col = rgb_hex(mf_plot_mag_colour3(pq->magnetization));
    double cen[2];
    int flip = patch_centroid(pq, cen) < 0;                    /* a clockwise polygon: its fan turned */
    int st = scene_style(sc, col, rgb_hex(mf_rgb_mix(mf_plot_mag_colour3(pq->magnetization), mf_rgb_hex(0xe3c9a0), 0.6)),
                         "patch");
    MF_CHECK(st >= 0, MF_ERR_USAGE, "viewer: more than %d colours of patches", MAX_STYLES - 2);
    for (int j = 0; j < pq->n; ++j) {                          /* a fan about the centroid (vertex v0 + n) */
      int *T = sc->tri + 3 * t0;
      T[0] = v0 + pq->n; T[1] = v0 + j; T[2] = v0 + (j + 1) % pq->n;
      if (flip) { int x = T[1]; T[1] = T[2]; T[2] = x; }
      sc->tri_style[t0++] = (unsigned char)st;
    }
    v0 += pq->n + 1;
  }
  for (int e = 0; e < sc->nl; ++e) {
    const mf_sheet_edge *E = mf_sheet_edge_get(s, e);
    sc->line[2 * e] = E->v[0];
    sc->line[2 * e + 1] = E->v[1];
    sc->line_kind[e] = (unsigned char)edge_line_kind(E->kind);
    if (sc->line_crease) sc->line_crease[e] = mf_sheet_edge_crease(s, e);
  }
  return 0;
}

/* the strain of the triangles' edges at vertex i of step x (%): the mean over the triangle sides that
 * end at it of |x_a - x_b| / |X_a - X_b| - 1 (a side shared by two triangles counts twice) */
static void sheet_strain(const sheet_ctx *c, const double *x, double *S, int *cnt) {
  for (int i = 0; i < c->nvs; ++i) { S[i] = 0; cnt[i] = 0; }
  for (int t = 0; t < c->nt; ++t)
    for (int j = 0; j < 3; ++j) {
      int a = c->tri[3 * t + j], b = c->tri[3 * t + (j + 1) % 3];
      double L0 = hypot(c->X[2 * a] - c->X[2 * b], c->X[2 * a + 1] - c->X[2 * b + 1]);
      double d[3] = {x[3 * a] - x[3 * b], x[3 * a + 1] - x[3 * b + 1], x[3 * a + 2] - x[3 * b + 2]};
      double e = L0 > 0 ? 100.0 * (sqrt(dot3(d, d)) / L0 - 1.0) : 0.0;
      S[a] += e; S[b] += e;
      cnt[a]++; cnt[b]++;
    }
  for (int i = 0; i < c->nvs; ++i) S[i] = cnt[i] ? S[i] / cnt[i] : 0;
}

/* step k: the sheet's vertices, the patches' points on their faces (lifted off the top side so
 * they do not fight the face for depth), the magnetization arrows (as in mf_plot_sheet), the
 * edge strain (a patch's points: interpolated in their face's triangle) */
static void sheet_step(scene *sc, const sheet_ctx *c, const double *x, int k) {
  double *P = sc->xyz + (size_t)k * 3 * (size_t)sc->nv, *A = sc->arrow + (size_t)k * 6 * (size_t)sc->na;
  double *S = sc->scalar + (size_t)k * (size_t)sc->nv;
  memcpy(P, x, 3 * (size_t)c->nvs * sizeof *P);
  sheet_strain(c, x, S, c->cnt);
  int v0 = c->nvs, a = 0;
  for (int i = 0; i < c->np; ++i) {
    const mf_sheet_patch *pq = mf_sheet_patch_get(c->s, i);
    if (c->ref[i] < 0) continue;
    const int *v = c->tri + 3 * c->ref[i];
    double E[3][3], T[3][3], cen[2], w[3];
    triads(c->X, x, v, E, T);
    double area = patch_centroid(pq, cen), lift = 0.004 * c->Ls;
    for (int j = 0; j <= pq->n; ++j) {
      const double *q = j < pq->n ? pq->xy[j] : cen;
      double *o = P + 3 * (v0 + j);
      bary(c->X + 2 * v[0], c->X + 2 * v[1], c->X + 2 * v[2], q, w);
      for (int z = 0; z < 3; ++z) o[z] = w[0] * x[3 * v[0] + z] + w[1] * x[3 * v[1] + z] + w[2] * x[3 * v[2] + z] + lift * T[2][z];
      S[v0 + j] = w[0] * S[v[0]] + w[1] * S[v[1]] + w[2] * S[v[2]];
    }
    double m1 = dot3(pq->magnetization, E[0]), m2 = dot3(pq->magnetization, E[1]), m3 = dot3(pq->magnetization, E[2]);
    double len = fmax(0.9 * sqrt(fabs(area)), 0.08 * c->Ls);
    for (int z = 0; z < 3; ++z) {
      A[6 * a + z] = P[3 * (v0 + pq->n) + z];
      A[6 * a + 3 + z] = A[6 * a + z] + len * (m1 * T[0][z] + m2 * T[1][z] + m3 * T[2][z]);
    }
    a++;
    v0 += pq->n + 1;
  }
}

int mf_view_sheet_html(const mf_sheet *s, const double *xyz, const double fdir[3], const double *g,
                       const mf_view_steps *steps, const char *path) {
  int err = 0;
  scene sc;
  sheet_ctx c;
  memset(&sc, 0, sizeof sc);
  memset(&c, 0, sizeof c);
  MF_CHECK(s && xyz && fdir && steps && steps->B && path, MF_ERR_USAGE, "mf_view_sheet_html: NULL argument");
  MF_CHECK(steps->n_frames >= 1, MF_ERR_USAGE, "%s: no steps to show", path);
  c.s = s;
  mf_sheet_triangles(s, &c.tri, &c.tf, &c.nt);
  MF_CHECK(c.nt > 0, MF_ERR_USAGE, "%s: the sheet is not triangulated", path);
  c.nvs = mf_sheet_n_vertices(s);
  c.np = mf_sheet_n_patches(s);
  MF_MALLOC_GOTO(c.X, 2 * (size_t)c.nvs, double);
  MF_MALLOC_GOTO(c.ref, (size_t)c.np + 1, int);
  MF_MALLOC_GOTO(c.cnt, c.nvs, int);
  for (int i = 0; i < c.nvs; ++i) {
    mf_sheet_vertex(s, i, c.X + 2 * i);
    c.Ls = fmax(c.Ls, hypot(c.X[2 * i], c.X[2 * i + 1]));
  }
  int nv = c.nvs, nt = c.nt, na = 0;
  for (int i = 0; i < c.np; ++i) {
    const mf_sheet_patch *pq = mf_sheet_patch_get(s, i);
    double cen[2];
    c.ref[i] = face_ref_tri(c.tri, c.tf, c.nt, c.X, pq->face);
    if (c.ref[i] >= 0 && patch_centroid(pq, cen) == 0) c.ref[i] = -1;
    if (c.ref[i] < 0) continue;
    nv += pq->n + 1;
    nt += pq->n;
    na++;
  }
  int nfix = mf_sheet_n_fixed_vertices(s);
  for (int k = 0; k < mf_sheet_n_fixed_faces(s); ++k) {
    const int *fv = NULL;
    int n = 0;
    mf_sheet_face(s, mf_sheet_fixed_face(s, k, NULL), &fv, &n);
    nfix += n;
  }
  MF_CALL_GOTO(scene_alloc(&sc, nv, steps->n_frames, nt, mf_sheet_n_edges(s), na, nfix));
  sc.kind = "sheet";
  sc.up = 2;
  MF_MALLOC_GOTO(sc.scalar, (size_t)steps->n_frames * (size_t)nv, double);
  sc.scalar_name = "edge strain";
  sc.scalar_unit = "%";
  MF_CHECK_GOTO(!steps->crease_energy || steps->n_creases == mf_sheet_n_creases(s), MF_ERR_USAGE,
                "%s: energies of %d creases for a sheet of %d", path, steps->n_creases, mf_sheet_n_creases(s));
  if (steps->crease_energy) MF_MALLOC_GOTO(sc.line_crease, (size_t)sc.nl + 1, int);
  memcpy(sc.field, fdir, sizeof sc.field);
  if (g) memcpy(sc.gravity, g, sizeof sc.gravity);
  nfix = 0;
  for (int k = 0; k < mf_sheet_n_fixed_vertices(s); ++k) sc.fixed[nfix++] = mf_sheet_fixed_vertex(s, k, NULL);
  for (int k = 0; k < mf_sheet_n_fixed_faces(s); ++k) {
    const int *fv = NULL;
    int n = 0;
    mf_sheet_face(s, mf_sheet_fixed_face(s, k, NULL), &fv, &n);
    for (int j = 0; j < n; ++j) sc.fixed[nfix++] = fv[j];
  }
  MF_CALL_GOTO(sheet_topology(&sc, &c));
  for (int k = 0; k < steps->n_frames; ++k) sheet_step(&sc, &c, xyz + (size_t)k * 3 * (size_t)c.nvs, k);
  MF_CALL_GOTO(scene_write(&sc, steps, path));
done:
  mf_free(c.X);
  mf_free(c.ref);
  mf_free(c.cnt);
  scene_free(&sc);
  return err;
}

/* ================================================================ strips */

/* A strip's section at mid-line point i: 4 vertices (+n +z, +n -z, -n -z, -n +z), n the in-plane
 * normal; a patch: 8 vertices (its 4 corners at +z, then at -z). */
#define SEC 4

typedef struct {
  int nc;          /* mid-line points */
  int np;          /* patches */
  double width, length;
  const mf_crease *creases;
  int n_creases;
  const mf_pattern *p;
} strip_ctx;

/* the label (LINE_*) of crease k (1-based), LINE_FLAT when unlabelled */
static int crease_kind(const mf_pattern *p, int k) {
  const mf_crease_label *l = mf_pattern_find_crease_label(p, k);
  if (!l) return LINE_FLAT;
  return l->assignment == MF_ASSIGN_MOUNTAIN ? LINE_MOUNTAIN : l->assignment == MF_ASSIGN_VALLEY ? LINE_VALLEY : LINE_FLAT;
}

/* the crease (index into c->creases) at reference arc length s, -1 for none */
static int crease_at(const strip_ctx *c, double s) {
  for (int k = 0; k < c->n_creases; ++k)
    if (s >= c->creases[k].x0 && s <= c->creases[k].x1) return k;
  return -1;
}

static void quad(scene *sc, int *t, int a, int b, int cc, int d, int style) {
  int *T = sc->tri + 3 * *t;
  T[0] = a; T[1] = b; T[2] = cc; T[3] = a; T[4] = cc; T[5] = d;
  sc->tri_style[(*t)++] = (unsigned char)style;
  sc->tri_style[(*t)++] = (unsigned char)style;
}

/* the band's quads (segments on a crease in the crease's colour, their long edges as lines), its
 * end caps, the patches' boxes; s0: the reference arc length at each mid-line point of shape 0 */
static int strip_topology(scene *sc, const strip_ctx *c, const mf_shape *sh0, const double *s0) {
  /* a monolithic magnet in the colour of mf_plot_shapes' band */
  mf_rgb band = sh0->magnetic_strip ? mf_rgb_mix(mf_plot_mag_colour(1, 0), mf_rgb_hex(0xffffff), 0.2) : mf_plot_nonmagnetic();
  int sub = scene_style(sc, rgb_hex(band), rgb_hex(band), sh0->magnetic_strip ? "magnetic strip" : "substrate"), t = 0, l = 0;
  int crease_style[LINE_KINDS];
  for (int k = 0; k < LINE_KINDS; ++k)
    crease_style[k] = scene_style(sc, rgb_hex(mf_rgb_mix(mf_rgb_hex(LINE_RGB[k]), band, 0.35)),
                                  rgb_hex(mf_rgb_mix(mf_rgb_hex(LINE_RGB[k]), band, 0.35)), LINE_NAME[k]);
  for (int i = 0; i + 1 < c->nc; ++i) {
    int a = SEC * i, b = SEC * (i + 1), k = sh0->magnetic_strip ? -1 : crease_at(c, 0.5 * (s0[i] + s0[i + 1]));
    int kind = k >= 0 ? crease_kind(c->p, c->creases[k].index) : -1, st = kind >= 0 ? crease_style[kind] : sub;
    for (int f = 0; f < SEC; ++f) quad(sc, &t, a + f, b + f, b + (f + 1) % SEC, a + (f + 1) % SEC, st);
    if (kind >= 0) {
      int e[2][2] = {{a + 0, b + 0}, {a + 3, b + 3}};                 /* the crease's top edges, both sides */
      for (int j = 0; j < 2; ++j) {
        sc->line[2 * l] = e[j][0];
        sc->line[2 * l + 1] = e[j][1];
        if (sc->line_crease) sc->line_crease[l] = c->creases[k].index;
        sc->line_kind[l++] = (unsigned char)kind;
      }
    }
  }
  int e = SEC * (c->nc - 1);
  quad(sc, &t, 3, 2, 1, 0, sub);
  quad(sc, &t, e + 0, e + 1, e + 2, e + 3, sub);
  for (int q = 0; q < c->np; ++q) {
    int v = SEC * c->nc + 8 * q, st = scene_style(sc, rgb_hex(mf_plot_mag_colour(sh0->patch_ref_dir[2 * q], sh0->patch_ref_dir[2 * q + 1])),
                                                 rgb_hex(mf_plot_mag_colour(sh0->patch_ref_dir[2 * q], sh0->patch_ref_dir[2 * q + 1])), "patch");
    MF_CHECK(st >= 0, MF_ERR_USAGE, "viewer: more than %d colours of patches", MAX_STYLES - LINE_KINDS - 1);
    for (int f = 0; f < 4; ++f) quad(sc, &t, v + f, v + 4 + f, v + 4 + (f + 1) % 4, v + (f + 1) % 4, st);
    quad(sc, &t, v + 0, v + 1, v + 2, v + 3, st);
    quad(sc, &t, v + 7, v + 6, v + 5, v + 4, st);
  }
  sc->nl = l;
  return 0;
}

/* the reference arc length of every mid-line point: the deformed one scaled to the strip's length */
static void strip_arc(const mf_shape *sh, double length, double *s) {
  s[0] = 0;
  for (int i = 1; i < sh->n_center; ++i)
    s[i] = s[i - 1] + hypot(sh->center[2 * i] - sh->center[2 * i - 2], sh->center[2 * i + 1] - sh->center[2 * i - 1]);
  double L = s[sh->n_center - 1];
  if (L > 0)
    for (int i = 0; i < sh->n_center; ++i) s[i] *= length / L;
}

/* step k: the band's sections, the patches' boxes, the arrows on the front face (z = +w/2) */
static void strip_step(scene *sc, const strip_ctx *c, const mf_shape *sh, int k) {
  double *P = sc->xyz + (size_t)k * 3 * (size_t)sc->nv, *A = sc->arrow + (size_t)k * 6 * (size_t)sc->na;
  double h = 0.5 * sh->thickness, w = 0.5 * c->width;
  for (int i = 0; i < c->nc; ++i) {
    int i0 = i > 0 ? i - 1 : i, i1 = i + 1 < c->nc ? i + 1 : i;
    double tx = sh->center[2 * i1] - sh->center[2 * i0], ty = sh->center[2 * i1 + 1] - sh->center[2 * i0 + 1];
    double tl = hypot(tx, ty), nx = tl > 0 ? -ty / tl : 0, ny = tl > 0 ? tx / tl : 1;
    const double sn[SEC] = {1, 1, -1, -1}, sz[SEC] = {1, -1, -1, 1};
    for (int j = 0; j < SEC; ++j) {
      double *o = P + 3 * (SEC * i + j);
      o[0] = sh->center[2 * i] + sn[j] * h * nx;
      o[1] = sh->center[2 * i + 1] + sn[j] * h * ny;
      o[2] = sz[j] * w;
    }
  }
  for (int q = 0; q < c->np; ++q)
    for (int j = 0; j < 8; ++j) {
      double *o = P + 3 * (SEC * c->nc + 8 * q + j);
      o[0] = sh->patch_corners[8 * q + 2 * (j % 4)];
      o[1] = sh->patch_corners[8 * q + 2 * (j % 4) + 1];
      o[2] = j < 4 ? w : -w;
    }
  double len = 0.08 * c->length;
  for (int a = 0; a < sc->na; ++a) {
    double *o = A + 6 * a;
    o[0] = sh->arrow_base[2 * a]; o[1] = sh->arrow_base[2 * a + 1]; o[2] = 1.02 * w;
    o[3] = o[0] + len * sh->arrow_dir[2 * a]; o[4] = o[1] + len * sh->arrow_dir[2 * a + 1]; o[5] = o[2];
  }
}

int mf_view_strip_html(const mf_pattern *p, const mf_shape *shapes, const mf_view_steps *steps, const char *path) {
  int err = 0;
  scene sc;
  strip_ctx c;
  mf_crease *cr = NULL;
  double *s0 = NULL;
  memset(&sc, 0, sizeof sc);
  memset(&c, 0, sizeof c);
  MF_CHECK(p && shapes && steps && steps->B && path, MF_ERR_USAGE, "mf_view_strip_html: NULL argument");
  const mf_strip *st = mf_pattern_strip(p);
  MF_CHECK(st, MF_ERR_USAGE, "%s: the pattern has no strip", path);
  MF_CHECK(steps->n_frames >= 1, MF_ERR_USAGE, "%s: no steps to show", path);
  const mf_shape *sh0 = &shapes[0];
  c.nc = sh0->n_center;
  c.np = sh0->n_patches;
  c.width = st->width;
  c.length = st->length;
  c.p = p;
  MF_CHECK(c.nc >= 2, MF_ERR_USAGE, "%s: a strip of %d mid-line points", path, c.nc);
  for (int k = 1; k < steps->n_frames; ++k)
    MF_CHECK(shapes[k].n_center == c.nc && shapes[k].n_patches == c.np && shapes[k].n_arrows == sh0->n_arrows,
             MF_ERR_USAGE, "%s: step %d has %d mid-line points and %d patches, step 1 %d and %d", path, k + 1,
             shapes[k].n_center, shapes[k].n_patches, c.nc, c.np);
  if (!sh0->magnetic_strip) MF_CALL_GOTO(mf_pattern_creases(p, &cr, &c.n_creases));
  c.creases = cr;
  MF_MALLOC_GOTO(s0, (size_t)c.nc, double);
  strip_arc(sh0, c.length, s0);
  int nv = SEC * c.nc + 8 * c.np, nt = 2 * SEC * (c.nc - 1) + 4 + 12 * c.np;
  int nfix = SEC * (1 + (sh0->end_support != 0));
  MF_CALL_GOTO(scene_alloc(&sc, nv, steps->n_frames, nt, 2 * (c.nc - 1), sh0->n_arrows, nfix));
  sc.kind = "strip";
  sc.up = 1;
  sc.field[0] = sh0->field_dir[0];
  sc.field[1] = sh0->field_dir[1];
  sc.gravity[0] = sh0->gravity[0];
  sc.gravity[1] = sh0->gravity[1];
  for (int j = 0; j < SEC; ++j) {
    sc.fixed[j] = j;                                             /* the clamp at the start */
    if (sh0->end_support) sc.fixed[SEC + j] = SEC * (c.nc - 1) + j;
  }
  if (steps->crease_energy && steps->n_creases > 0) {          /* the creases' bending energy on their edges */
    for (int k = 0; k < c.n_creases; ++k)
      MF_CHECK_GOTO(c.creases[k].index >= 1 && c.creases[k].index <= steps->n_creases, MF_ERR_USAGE,
                    "%s: crease %d of energies for %d creases", path, c.creases[k].index, steps->n_creases);
    MF_MALLOC_GOTO(sc.line_crease, (size_t)sc.nl + 1, int);
  }
  MF_CALL_GOTO(strip_topology(&sc, &c, sh0, s0));
  for (int k = 0; k < steps->n_frames; ++k) strip_step(&sc, &c, &shapes[k], k);
  MF_CALL_GOTO(scene_write(&sc, steps, path));
done:
  mf_free(cr);
  mf_free(s0);
  scene_free(&sc);
  return err;
}

/* the von Mises stress of a Cauchy stress s [9] (row-major 3 x 3), in its unit */
static double von_mises(const double *s) {
  double d1 = s[0] - s[4], d2 = s[4] - s[8], d3 = s[8] - s[0];
  return sqrt(0.5 * (d1 * d1 + d2 * d2 + d3 * d3) + 3.0 * (s[1] * s[1] + s[5] * s[5] + s[2] * s[2]));
}

/* ================================================================ 2D FE strips */

/* A 2D FE strip's scene: the mesh's corner nodes at the front (z = +w/2: vertex j) and the back
 * (z = -w/2: vertex nb + j), the elements on both faces, the outline's walls between them. */
struct mf_view_fe {
  scene sc;
  int nb;          /* corner nodes drawn */
  int *node;       /* [nb] their FE node numbers */
  int *vert;       /* [n_nodes] the vertex of an FE node, -1 for a mid-side node */
  int n_nodes, n_elements, n_regions;
  double width, length;
  int dim;         /* 2: a section extruded, 3: a solid's surface */
  int *surf_elem;  /* 3D: [nt] the element of each surface triangle */
  double size;     /* m: the reference mesh's largest extent (3D arrows) */
};

typedef struct { int a, b, e; } fe_edge;
static int cmp_edge(const void *x, const void *y) {
  const fe_edge *p = x, *q = y;
  return p->a != q->a ? (p->a > q->a) - (p->a < q->a) : (p->b > q->b) - (p->b < q->b);
}

/* the element's corners counterclockwise in the reference plane */
static void fe_corners(const mf_fe_fields *f, int e, int c[3]) {
  const int *n = f->conn + 6 * e;
  double ax = f->xy[2 * n[1]] - f->xy[2 * n[0]], ay = f->xy[2 * n[1] + 1] - f->xy[2 * n[0] + 1];
  double bx = f->xy[2 * n[2]] - f->xy[2 * n[0]], by = f->xy[2 * n[2] + 1] - f->xy[2 * n[0] + 1];
  int ccw = ax * by - ay * bx >= 0;
  c[0] = n[0]; c[1] = ccw ? n[1] : n[2]; c[2] = ccw ? n[2] : n[1];
}

/* the edges that bound one element only: the outline (e: its element), *n of them at the front of ed */
static int fe_outline(const mf_view_fe *v, const mf_fe_fields *f, fe_edge *ed, int *n) {
  int m = 0, k = 0;
  for (int e = 0; e < f->n_elements; ++e) {
    int c[3];
    fe_corners(f, e, c);
    for (int j = 0; j < 3; ++j) {
      int a = v->vert[c[j]], b = v->vert[c[(j + 1) % 3]];
      ed[m].a = a < b ? a : b; ed[m].b = a < b ? b : a; ed[m].e = e;
      ++m;
    }
  }
  qsort(ed, (size_t)m, sizeof *ed, cmp_edge);
  for (int i = 0; i < m;) {
    int j = i + 1;
    while (j < m && ed[j].a == ed[i].a && ed[j].b == ed[i].b) ++j;
    if (j == i + 1) ed[k++] = ed[i];
    i = j;
  }
  *n = k;
  return 0;
}

/* the style of element e: a patch by its written magnetization, the substrate by the crease it lies
 * in (by its reference centroid along the strip); *kind the crease's LINE_* or -1 */
static int fe_style(scene *sc, const strip_ctx *c, const mf_fe_fields *f, int e, const int *styles, int *kind) {
  const int *n = f->conn + 6 * e;
  *kind = -1;
  if (f->region[e] > 0) {
    mf_rgb col = mf_plot_mag_colour(f->mref[2 * e], f->mref[2 * e + 1]);
    return scene_style(sc, rgb_hex(col), rgb_hex(col), "patch");
  }
  double x = (f->xy[2 * n[0]] + f->xy[2 * n[1]] + f->xy[2 * n[2]]) / 3.0;
  int k = crease_at(c, x);
  if (k < 0) return styles[LINE_KINDS];
  *kind = crease_kind(c->p, c->creases[k].index);
  return styles[*kind];
}

static int fe_topology(mf_view_fe *v, const mf_pattern *p, const mf_fe_fields *f, const fe_edge *ed, int ne) {
  scene *sc = &v->sc;
  int err = 0, t = 0, l = 0, nb = v->nb, styles[LINE_KINDS + 1], *kind = NULL, nc = 0;
  mf_crease *cr = NULL;
  strip_ctx c;
  memset(&c, 0, sizeof c);
  MF_CALL_GOTO(mf_pattern_creases(p, &cr, &nc));
  c.creases = cr;
  c.n_creases = nc;
  c.p = p;
  mf_rgb band = mf_plot_nonmagnetic();
  for (int k = 0; k < LINE_KINDS; ++k) {
    unsigned col = rgb_hex(mf_rgb_mix(mf_rgb_hex(LINE_RGB[k]), band, 0.35));
    styles[k] = scene_style(sc, col, col, LINE_NAME[k]);
  }
  styles[LINE_KINDS] = scene_style(sc, rgb_hex(band), rgb_hex(band), "substrate");
  MF_MALLOC_GOTO(kind, f->n_elements, int);
  for (int e = 0; e < f->n_elements; ++e) {
    int cn[3], st = fe_style(sc, &c, f, e, styles, &kind[e]);
    MF_CHECK_GOTO(st >= 0, MF_ERR_USAGE, "viewer: more than %d colours of patches", MAX_STYLES - LINE_KINDS - 1);
    fe_corners(f, e, cn);
    int *T = sc->tri + 3 * t;
    T[0] = v->vert[cn[0]]; T[1] = v->vert[cn[1]]; T[2] = v->vert[cn[2]];          /* front */
    T[3] = nb + T[0]; T[4] = nb + T[2]; T[5] = nb + T[1];                           /* back */
    sc->tri_style[t++] = (unsigned char)st;
    sc->tri_style[t++] = (unsigned char)st;
  }
  for (int i = 0; i < ne; ++i) {
    int a = ed[i].a, b = ed[i].b;
    quad(sc, &t, a, b, nb + b, nb + a, sc->tri_style[2 * ed[i].e]);
    if (kind[ed[i].e] >= 0)
      for (int side = 0; side < 2; ++side) {
        sc->line[2 * l] = a + side * nb;
        sc->line[2 * l + 1] = b + side * nb;
        sc->line_kind[l++] = (unsigned char)kind[ed[i].e];
      }
  }
  sc->nl = l;
done:
  mf_free(kind);
  mf_free(cr);
  return err;
}

int mf_view_fe_create(const mf_pattern *p, const mf_fe_fields *f0, const double field_dir[2], int n_frames,
                      mf_view_fe **out) {
  int err = 0, ne = 0;
  mf_view_fe *v = NULL;
  fe_edge *ed = NULL;
  MF_CHECK(p && f0 && field_dir && out, MF_ERR_USAGE, "mf_view_fe_create: NULL argument");
  *out = NULL;
  const mf_strip *st = mf_pattern_strip(p);
  MF_CHECK(st && f0->n_elements > 0 && n_frames >= 1, MF_ERR_USAGE, "mf_view_fe_create: no strip, mesh or steps");
  MF_MALLOC_GOTO(v, 1, mf_view_fe);
  v->dim = 2;
  v->n_nodes = f0->n_nodes;
  v->n_elements = f0->n_elements;
  v->width = st->width;
  v->length = st->length;
  MF_MALLOC_GOTO(v->vert, f0->n_nodes, int);
  MF_MALLOC_GOTO(v->node, f0->n_nodes, int);
  for (int i = 0; i < f0->n_nodes; ++i) v->vert[i] = -1;
  for (int e = 0; e < f0->n_elements; ++e) {
    for (int j = 0; j < 3; ++j) {
      int n = f0->conn[6 * e + j];
      if (v->vert[n] < 0) { v->vert[n] = v->nb; v->node[v->nb++] = n; }
    }
    v->n_regions = f0->region[e] > v->n_regions ? f0->region[e] : v->n_regions;
  }
  MF_MALLOC_GOTO(ed, 3 * (size_t)f0->n_elements, fe_edge);
  MF_CALL_GOTO(fe_outline(v, f0, ed, &ne));
  int nfix = 0;
  for (int j = 0; j < v->nb; ++j) nfix += 2 * (f0->fixed[v->node[j]] != 0);
  MF_CALL_GOTO(scene_alloc(&v->sc, 2 * v->nb, n_frames, 2 * f0->n_elements + 2 * ne, 2 * ne, v->n_regions, nfix));
  v->sc.kind = "strip";
  v->sc.up = 1;
  v->sc.mirror = v->nb;                                          /* the back face: the front at -z */
  MF_MALLOC_GOTO(v->sc.scalar, (size_t)n_frames * (size_t)v->sc.nv, double);
  v->sc.scalar_name = "von Mises stress";
  v->sc.scalar_unit = "kPa";
  v->sc.field[0] = field_dir[0];
  v->sc.field[1] = field_dir[1];
  v->sc.gravity[0] = f0->gravity[0];
  v->sc.gravity[1] = f0->gravity[1];
  nfix = 0;
  for (int j = 0; j < v->nb; ++j)
    if (f0->fixed[v->node[j]]) { v->sc.fixed[nfix++] = j; v->sc.fixed[nfix++] = v->nb + j; }
  MF_CALL_GOTO(fe_topology(v, p, f0, ed, ne));
  *out = v;
  v = NULL;
done:
  mf_free(ed);
  mf_view_fe_destroy(&v);
  return err;
}

int mf_view_fe_set_step(mf_view_fe *v, int k, const mf_fe_fields *f) {
  MF_CHECK(v && f && v->dim == 2 && k >= 0 && k < v->sc.nf, MF_ERR_USAGE, "mf_view_fe_set_step: step %d of %d", k, v ? v->sc.nf : 0);
  MF_CHECK(f->n_nodes == v->n_nodes && f->n_elements == v->n_elements, MF_ERR_USAGE,
           "mf_view_fe_set_step: step %d has %d nodes and %d elements, the first %d and %d", k + 1, f->n_nodes,
           f->n_elements, v->n_nodes, v->n_elements);
  scene *sc = &v->sc;
  double *P = sc->xyz + (size_t)k * 3 * (size_t)sc->nv, *A = sc->arrow + (size_t)k * 6 * (size_t)sc->na, w = 0.5 * v->width;
  for (int j = 0; j < v->nb; ++j) {
    int n = v->node[j];
    for (int side = 0; side < 2; ++side) {
      double *o = P + 3 * (j + side * v->nb);
      o[0] = f->xy[2 * n] + f->u[2 * n];
      o[1] = f->xy[2 * n + 1] + f->u[2 * n + 1];
      o[2] = side ? -w : w;
      if (sc->scalar) sc->scalar[(size_t)k * (size_t)sc->nv + (size_t)(j + side * v->nb)] = 1e-3 * von_mises(f->sigma + 9 * n);
    }
  }
  for (int r = 1; r <= v->n_regions; ++r) {      /* each patch's arrow: from its centroid along its mean direction */
    double cx = 0, cy = 0, mx = 0, my = 0, cnt = 0;
    for (int e = 0; e < f->n_elements; ++e) {
      if (f->region[e] != r) continue;
      for (int j = 0; j < 3; ++j) {
        int n = f->conn[6 * e + j];
        cx += f->xy[2 * n] + f->u[2 * n]; cy += f->xy[2 * n + 1] + f->u[2 * n + 1];
        mx += f->mdir[2 * n]; my += f->mdir[2 * n + 1];
        cnt += 1;
      }
    }
    double ml = hypot(mx, my), len = ml > 0 ? 0.08 * v->length / ml : 0, *o = A + 6 * (r - 1);
    if (cnt > 0) { cx /= cnt; cy /= cnt; }
    o[0] = cx; o[1] = cy; o[2] = 1.02 * w;
    o[3] = cx + len * mx; o[4] = cy + len * my; o[5] = o[2];
  }
  return 0;
}

/* ---- the field on the section z = 0 (a Maxwell-stress model) ---- */

/* the window around the structure: its reference bounding box widened by a quarter of its largest
 * side on every side (the air that moves with it; the far air box is left out) */
static void section_window(const mf_field_view *fv, const double *X, double w[4]) {
  w[0] = w[1] = INFINITY;
  w[2] = w[3] = -INFINITY;
  for (int e = 0; e < fv->n_elem; ++e) {
    if (fv->structure[e] < 0) continue;
    for (int j = fv->elem_start[e]; j < fv->elem_start[e + 1]; ++j) {
      const double *p = X + 2 * fv->elem_node[j];
      w[0] = fmin(w[0], p[0]); w[1] = fmin(w[1], p[1]); w[2] = fmax(w[2], p[0]); w[3] = fmax(w[3], p[1]);
    }
  }
  double m = 0.25 * fmax(w[2] - w[0], w[3] - w[1]);
  w[0] -= m; w[1] -= m; w[2] += m; w[3] += m;
}

/* the section's elements (every corner in the window), vertices and sub-triangles, once */
static int section_topology(view_section *S, const mf_field_view *fv, int nf) {
  static const int sub[4][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}};   /* of the P2 triangle's nodes */
  int err = 0;
  double w[4];
  mf_mesh_data d;
  mf_mesh_view(fv->mesh, &d);
  MF_CHECK(d.n_nodes == fv->n_nodes, MF_ERR_USAGE, "viewer: the field view's %d nodes, its mesh's %d", fv->n_nodes, d.n_nodes);
  section_window(fv, d.xy, w);
  S->n_nodes = fv->n_nodes;
  S->n_elem = fv->n_elem;
  MF_MALLOC_GOTO(S->of, fv->n_nodes, int);
  MF_MALLOC_GOTO(S->elem, fv->n_elem, int);
  for (int i = 0; i < fv->n_nodes; ++i) S->of[i] = -1;
  for (int e = 0; e < fv->n_elem; ++e) {
    const int *en = fv->elem_node + fv->elem_start[e];
    int in = 1;
    for (int j = 0; j < 3; ++j) {
      const double *p = d.xy + 2 * en[j];
      in &= p[0] >= w[0] && p[0] <= w[2] && p[1] >= w[1] && p[1] <= w[3];
    }
    if (!in) continue;
    MF_CHECK_GOTO(fv->elem_start[e + 1] - fv->elem_start[e] == 6, MF_ERR_USAGE,
                  "viewer: the field mesh's element %d has %d nodes (the section takes P2 triangles)", e,
                  fv->elem_start[e + 1] - fv->elem_start[e]);
    S->elem[S->ne++] = e;
    for (int j = 0; j < 6; ++j)
      if (S->of[en[j]] < 0) S->of[en[j]] = S->nv++;
  }
  MF_CHECK_GOTO(S->ne > 0, MF_ERR_USAGE, "viewer: no field element around the structure");
  S->nt = 4 * S->ne;
  MF_MALLOC_GOTO(S->node, S->nv, int);
  MF_MALLOC_GOTO(S->tri, 3 * (size_t)S->nt, int);
  MF_MALLOC_GOTO(S->xy, (size_t)nf * 2 * (size_t)S->nv, double);
  MF_MALLOC_GOTO(S->B, (size_t)nf * (size_t)S->nv, double);
  MF_MALLOC_GOTO(S->set, nf, unsigned char);
  for (int i = 0; i < fv->n_nodes; ++i)
    if (S->of[i] >= 0) S->node[S->of[i]] = i;
  for (int k = 0; k < S->ne; ++k) {
    const int *en = fv->elem_node + fv->elem_start[S->elem[k]];
    for (int s = 0; s < 4; ++s)
      for (int j = 0; j < 3; ++j) S->tri[3 * (4 * k + s) + j] = S->of[en[sub[s][j]]];
  }
done:
  return err;
}

/* step k's section: the moved nodes, |B| of the mean B over every element of each node (as the
 * field VTU's nodal B), the colour bar's top */
static int section_step(view_section *S, int k, const mf_field_view *fv) {
  static const double loc[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
  int err = 0, *cnt = NULL;
  double *Bs = NULL, *P = S->xy + (size_t)k * 2 * (size_t)S->nv, *Bk = S->B + (size_t)k * (size_t)S->nv;
  MF_MALLOC_GOTO(Bs, 2 * (size_t)S->nv, double);
  MF_MALLOC_GOTO(cnt, S->nv, int);
  for (int e = 0; e < fv->n_elem; ++e) {
    const int *en = fv->elem_node + fv->elem_start[e];
    int ne = fv->elem_start[e + 1] - fv->elem_start[e];
    for (int j = 0; j < ne && j < 6; ++j) {
      double B[2];
      int i = S->of[en[j]];
      if (i < 0 || ne != 6 || mf_field_view_B(fv, e, loc[j][0], loc[j][1], B, NULL)) continue;
      Bs[2 * i] += B[0]; Bs[2 * i + 1] += B[1];
      cnt[i]++;
    }
  }
  for (int i = 0; i < S->nv; ++i) {
    int n = S->node[i];
    P[2 * i] = fv->xy[2 * n]; P[2 * i + 1] = fv->xy[2 * n + 1];
    Bk[i] = cnt[i] ? 1e3 * hypot(Bs[2 * i], Bs[2 * i + 1]) / cnt[i] : 0.0;
  }
  for (int j = 0; j < S->ne; ++j) {
    double B[2];
    if (mf_field_view_B(fv, S->elem[j], 1.0 / 3, 1.0 / 3, B, NULL) == 0) S->top = fmax(S->top, 1e3 * hypot(B[0], B[1]));
  }
  S->set[k] = 1;
done:
  mf_free(Bs);
  mf_free(cnt);
  return err;
}

int mf_view_fe_set_field(mf_view_fe *v, int k, const mf_field_view *fv) {
  MF_CHECK(v && fv && fv->mesh && fv->xy && fv->structure && v->dim == 2 && k >= 0 && k < v->sc.nf, MF_ERR_USAGE,
           "mf_view_fe_set_field: step %d of %d", k, v ? v->sc.nf : 0);
  view_section *S = &v->sc.sec;
  if (!S->of) MF_CALL(section_topology(S, fv, v->sc.nf));
  MF_CHECK(fv->n_nodes == S->n_nodes && fv->n_elem == S->n_elem, MF_ERR_USAGE,
           "mf_view_fe_set_field: step %d's field mesh has %d nodes and %d elements, the first %d and %d", k + 1,
           fv->n_nodes, fv->n_elem, S->n_nodes, S->n_elem);
  return section_step(S, k, fv);
}

int mf_view_fe_write_html(const mf_view_fe *v, const mf_view_steps *steps, const char *path) {
  MF_CHECK(v && steps && steps->B && path, MF_ERR_USAGE, "mf_view_fe_write_html: NULL argument");
  MF_CHECK(steps->n_frames == v->sc.nf, MF_ERR_USAGE, "%s: %d steps for a viewer of %d", path, steps->n_frames, v->sc.nf);
  for (int k = 0; k < v->sc.nf && v->sc.sec.set; ++k)
    MF_CHECK(v->sc.sec.set[k], MF_ERR_USAGE, "%s: the field of step %d was not given (mf_view_fe_set_field)", path, k + 1);
  return scene_write(&v->sc, steps, path);
}

void mf_view_fe_destroy(mf_view_fe **v) {
  if (!v || !*v) return;
  scene_free(&(*v)->sc);
  mf_free((*v)->node);
  mf_free((*v)->surf_elem);
  mf_free((*v)->vert);
  mf_free(*v);
  *v = NULL;
}

/* ================================================================ 3D FE: the solid's surface */

/* element e's reference corner centroid (4 tetrahedron or 6 wedge corners) */
static void fe3d_centroid(const mf_fe3d_fields *f, const double *x, int e, double c[3]) {
  int nc = f->nodes_per_element == 18 ? 6 : 4;
  const int *n = f->conn + (size_t)f->nodes_per_element * (size_t)e;
  c[0] = c[1] = c[2] = 0;
  for (int j = 0; j < nc; ++j)
    for (int k = 0; k < 3; ++k) c[k] += x[3 * n[j] + k] / nc;
}

/* the style and crease kind (LINE_*, -1 none) of element e */
static int fe3d_style(scene *sc, const strip_ctx *c, const mf_sheet *sh, const mf_fe3d_fields *f, int e,
                      const int *styles, int *kind) {
  int r = f->region[e];
  *kind = -1;
  if (r > 0 || (r == 0 && dot3(f->mref + 3 * e, f->mref + 3 * e) > 0)) {   /* a patch, a monolithic magnet */
    mf_rgb col = mf_plot_mag_colour3(f->mref + 3 * e);
    return scene_style(sc, rgb_hex(col), rgb_hex(col), r > 0 ? "patch" : "magnetic strip");
  }
  if (r < 0 && sh) {                                             /* a sheet's crease strip */
    int ed = mf_sheet_crease_edge(sh, -r);
    *kind = ed >= 0 ? edge_line_kind(mf_sheet_edge_get(sh, ed)->kind) : LINE_FLAT;
    return styles[*kind];
  }
  if (!sh && c->n_creases) {                                     /* a strip's bare substrate: on a crease? */
    double x[3];
    fe3d_centroid(f, f->xyz, e, x);
    int k = crease_at(c, x[0]);
    if (k >= 0) { *kind = crease_kind(c->p, c->creases[k].index); return styles[*kind]; }
  }
  return styles[LINE_KINDS];
}

static int fe3d_topology(mf_view_fe *v, const mf_pattern *p, const mf_fe3d_fields *f, const int *tri, const int *elem,
                         const unsigned char *sharp, int nt) {
  scene *sc = &v->sc;
  int err = 0, l = 0, styles[LINE_KINDS + 1], nc = 0, *kind = NULL;
  const mf_sheet *sh = f->sheet ? mf_pattern_sheet(p) : NULL;
  mf_crease *cr = NULL;
  strip_ctx c;
  memset(&c, 0, sizeof c);
  if (!sh && mf_pattern_strip(p)) MF_CALL_GOTO(mf_pattern_creases(p, &cr, &nc));
  c.creases = cr;
  c.n_creases = nc;
  c.p = p;
  mf_rgb base = mf_plot_nonmagnetic();
  for (int k = 0; k < LINE_KINDS; ++k) {
    unsigned col = rgb_hex(mf_rgb_mix(mf_rgb_hex(LINE_RGB[k]), sh ? mf_rgb_hex(0xbcd3ea) : base, 0.35));
    styles[k] = scene_style(sc, col, col, LINE_NAME[k]);
  }
  styles[LINE_KINDS] = sh ? scene_style(sc, 0xbcd3ea, 0xe3c9a0, "sheet") : scene_style(sc, rgb_hex(base), rgb_hex(base), "substrate");
  MF_MALLOC_GOTO(kind, f->n_elements, int);
  for (int e = 0; e < f->n_elements; ++e) kind[e] = -2;        /* not yet styled */
  for (int t = 0; t < nt; ++t) {
    int e = elem[t], k;
    int st = fe3d_style(sc, &c, sh, f, e, styles, &k);
    MF_CHECK_GOTO(st >= 0, MF_ERR_USAGE, "viewer: more than %d colours of patches", MAX_STYLES - LINE_KINDS - 1);
    kind[e] = k;
    int held = 1;                                                 /* a triangle of fixed nodes: a support's face */
    for (int j = 0; j < 3; ++j) held &= f->fixed[tri[3 * t + j]] != 0;
    if (held) {
      unsigned top = rgb_hex(mf_rgb_mix(mf_rgb_hex(sc->style[st][0]), mf_rgb_hex(0x303030), 0.35));
      unsigned bot = rgb_hex(mf_rgb_mix(mf_rgb_hex(sc->style[st][1]), mf_rgb_hex(0x303030), 0.35));
      st = scene_style(sc, top, bot, "fixed face");
      MF_CHECK_GOTO(st >= 0, MF_ERR_USAGE, "viewer: more than %d colours", MAX_STYLES);
    }
    for (int j = 0; j < 3; ++j) sc->tri[3 * t + j] = v->vert[tri[3 * t + j]];
    sc->tri_style[t] = (unsigned char)st;
    for (int j = 0; j < 3; ++j) {
      int lk = sharp[3 * t + j] == 1 ? LINE_BOUNDARY : sharp[3 * t + j] == 2 && k >= 0 ? k : -1;
      if (lk < 0) continue;
      sc->line[2 * l] = v->vert[tri[3 * t + j]];
      sc->line[2 * l + 1] = v->vert[tri[3 * t + (j + 1) % 3]];
      sc->line_kind[l++] = (unsigned char)lk;
    }
  }
  sc->nl = l;
done:
  mf_free(kind);
  mf_free(cr);
  return err;
}

int mf_view_fe3d_create(const mf_pattern *p, const mf_fe3d_fields *f0, int n_frames, mf_view_fe **out) {
  int err = 0, nt = 0, nl = 0, nfix = 0;
  int *tri = NULL, *elem = NULL;
  unsigned char *sharp = NULL;
  mf_view_fe *v = NULL;
  MF_CHECK(p && f0 && out && n_frames >= 1, MF_ERR_USAGE, "mf_view_fe3d_create: NULL argument or no steps");
  *out = NULL;
  MF_CALL_GOTO(mf_fe3d_surface_triangles(f0, &tri, &elem, &sharp, &nt));
  MF_MALLOC_GOTO(v, 1, mf_view_fe);
  v->dim = 3;
  v->n_nodes = f0->n_nodes;
  v->n_elements = f0->n_elements;
  MF_MALLOC_GOTO(v->vert, f0->n_nodes, int);
  MF_MALLOC_GOTO(v->node, f0->n_nodes, int);
  for (int i = 0; i < f0->n_nodes; ++i) v->vert[i] = -1;
  for (int t = 0; t < 3 * nt; ++t)
    if (v->vert[tri[t]] < 0) { v->vert[tri[t]] = v->nb; v->node[v->nb++] = tri[t]; }
  for (int t = 0; t < 3 * nt; ++t) nl += sharp[t] != 0;
  for (int e = 0; e < f0->n_elements; ++e) v->n_regions = f0->region[e] > v->n_regions ? f0->region[e] : v->n_regions;
  for (int j = 0; j < v->nb; ++j) nfix += f0->fixed[v->node[j]] != 0;
  if (nfix > MAX_MARKS) nfix = 0;                                /* many: shown by their faces alone */
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int i = 0; i < f0->n_nodes; ++i)
    for (int k = 0; k < 3; ++k) { lo[k] = fmin(lo[k], f0->xyz[3 * i + k]); hi[k] = fmax(hi[k], f0->xyz[3 * i + k]); }
  v->size = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
  MF_CALL_GOTO(scene_alloc(&v->sc, v->nb, n_frames, nt, nl, v->n_regions, nfix));
  v->sc.kind = f0->sheet ? "sheet" : "strip";
  v->sc.up = f0->sheet ? 2 : 1;
  MF_MALLOC_GOTO(v->sc.scalar, (size_t)n_frames * (size_t)v->sc.nv, double);
  v->sc.scalar_name = "von Mises stress";
  v->sc.scalar_unit = "kPa";
  MF_MALLOC_GOTO(v->surf_elem, nt, int);
  memcpy(v->surf_elem, elem, (size_t)nt * sizeof *elem);
  memcpy(v->sc.field, f0->field_dir, sizeof v->sc.field);
  memcpy(v->sc.gravity, f0->gravity, sizeof v->sc.gravity);
  for (int j = 0, i = 0; j < v->nb && i < nfix; ++j)
    if (f0->fixed[v->node[j]]) v->sc.fixed[i++] = j;
  MF_CALL_GOTO(fe3d_topology(v, p, f0, tri, elem, sharp, nt));
  *out = v;
  v = NULL;
done:
  mf_free(tri);
  mf_free(elem);
  mf_free(sharp);
  mf_view_fe_destroy(&v);
  return err;
}

int mf_view_fe3d_set_step(mf_view_fe *v, int k, const mf_fe3d_fields *f) {
  MF_CHECK(v && f && v->dim == 3 && k >= 0 && k < v->sc.nf, MF_ERR_USAGE, "mf_view_fe3d_set_step: step %d of %d", k,
           v ? v->sc.nf : 0);
  MF_CHECK(f->n_nodes == v->n_nodes && f->n_elements == v->n_elements, MF_ERR_USAGE,
           "mf_view_fe3d_set_step: step %d has %d nodes and %d elements, the first %d and %d", k + 1, f->n_nodes,
           f->n_elements, v->n_nodes, v->n_elements);
  scene *sc = &v->sc;
  double *P = sc->xyz + (size_t)k * 3 * (size_t)sc->nv, *A = sc->arrow + (size_t)k * 6 * (size_t)sc->na;
  for (int j = 0; j < v->nb; ++j)
    for (int c = 0; c < 3; ++c) P[3 * j + c] = f->xyz[3 * v->node[j] + c] + f->u[3 * v->node[j] + c];
  if (sc->scalar && f->sigma) {                  /* a vertex's value: the mean over its surface triangles' elements */
    double *S = sc->scalar + (size_t)k * (size_t)sc->nv;
    int *cnt = mf_calloc((size_t)sc->nv, sizeof *cnt);
    MF_CHECK(cnt != NULL, MF_ERR_MEMORY, "out of memory: %d vertex counts", sc->nv);
    for (int j = 0; j < sc->nv; ++j) S[j] = 0;
    for (int t = 0; t < sc->nt; ++t)
      for (int j = 0; j < 3; ++j) {
        S[sc->tri[3 * t + j]] += 1e-3 * von_mises(f->sigma + 9 * v->surf_elem[t]);
        cnt[sc->tri[3 * t + j]]++;
      }
    for (int j = 0; j < sc->nv; ++j) S[j] = cnt[j] ? S[j] / cnt[j] : 0;
    mf_free(cnt);
  }
  for (int r = 1; r <= v->n_regions; ++r) {      /* each patch's arrow: from its centroid along its mean direction */
    double cen[3] = {0, 0, 0}, m[3] = {0, 0, 0}, cnt = 0, *o = A + 6 * (r - 1);
    for (int e = 0; e < f->n_elements; ++e) {
      if (f->region[e] != r) continue;
      double x[3];
      for (int j = 0; j < 3; ++j) x[j] = 0;
      int nc = f->nodes_per_element == 18 ? 6 : 4;
      for (int j = 0; j < nc; ++j) {
        int n = f->conn[(size_t)f->nodes_per_element * (size_t)e + (size_t)j];
        for (int c = 0; c < 3; ++c) x[c] += (f->xyz[3 * n + c] + f->u[3 * n + c]) / nc;
      }
      for (int c = 0; c < 3; ++c) { cen[c] += x[c]; m[c] += f->mdir[3 * e + c]; }
      cnt += 1;
    }
    double ml = sqrt(dot3(m, m)), len = ml > 0 ? 0.08 * v->size / ml : 0;
    for (int c = 0; c < 3; ++c) {
      o[c] = cnt > 0 ? cen[c] / cnt : 0;
      o[3 + c] = o[c] + len * m[c];
    }
  }
  return 0;
}
