/* Helpers shared by io/ (io_fmt.h): exact decimals, whole-file reading.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "io_fmt.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_io.h"

/* the shortest decimal d with strtod(d) * scale == si: what the reader gives back */
void mf_io_fmt_scaled(char *buf, size_t n, double si, double scale) {
  double u0 = si / scale, c[7];
  int nc = 0;
  c[nc++] = u0;
  double up = u0, down = u0;
  for (int k = 0; k < 3; ++k) {
    up = nextafter(up, INFINITY);
    down = nextafter(down, -INFINITY);
    c[nc++] = up;
    c[nc++] = down;
  }
  for (int prec = 1; prec <= 17; ++prec)
    for (int i = 0; i < nc; ++i) {
      snprintf(buf, n, "%.*g", prec, c[i]);
      if (strtod(buf, NULL) * scale != si) continue;
      /* the same digits without an exponent when that is no longer ("20", not "2e+01") */
      double a = fabs(c[i]);
      if (strchr(buf, 'e') && a >= 1e-4 && a < 1e15) {
        char plain[48];
        int mag = (int)floor(log10(a)), dec = prec - 1 - mag;
        snprintf(plain, sizeof plain, "%.*f", dec > 0 ? dec : 0, c[i]);
        if (strtod(plain, NULL) * scale == si && strlen(plain) <= strlen(buf) + 3) snprintf(buf, n, "%s", plain);
      }
      return;
    }
  /* no decimal maps back exactly (possible for a value built in code: not every double is
   * a decimal times the unit): the closest, within one unit in the last place */
  double best = INFINITY;
  char tmp[48];
  for (int i = 0; i < nc; ++i) {
    snprintf(tmp, sizeof tmp, "%.17g", c[i]);
    double dev = fabs(strtod(tmp, NULL) * scale - si);
    if (dev < best) { best = dev; snprintf(buf, n, "%s", tmp); }
  }
}

/* the normalisation of the pattern model (pattern.c normalise2) */
static void unit2(const double v[2], double u[2]) {
  double nrm = hypot(v[0], v[1]);
  u[0] = v[0];
  u[1] = v[1];
  if (nrm > 0 && isfinite(nrm)) { u[0] /= nrm; u[1] /= nrm; }
}

/* "x y z" for a unit 3-direction d that mf_pattern_set_field3 normalises on reading: decimals
 * whose normalisation gives d back exactly (and, when `d2` is given, whose x-y projection
 * normalises to d2 exactly), searched as fmt_direction does */
static int same_after_unit3(const char *a, const char *b, const char *c, const double d[3], const double *d2) {
  double v[3] = {strtod(a, NULL), strtod(b, NULL), strtod(c, NULL)};
  double m = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(m > 0)) return 0;
  for (int k = 0; k < 3; ++k)
    if (v[k] / m != d[k]) return 0;
  if (d2) {
    double u[2];
    unit2(v, u);
    if (hypot(v[0], v[1]) == 0) u[0] = u[1] = 0.0;
    if (u[0] != d2[0] || u[1] != d2[1]) return 0;
  }
  return 1;
}

void mf_io_fmt_direction3(char *buf, size_t n, const double dir[3], const double *d2) {
  char a[40], b[40], c[40];
  const double d[3] = {dir[0] == 0 ? 0.0 : dir[0], dir[1] == 0 ? 0.0 : dir[1], dir[2] == 0 ? 0.0 : dir[2]};   /* never "-0" */
  for (int prec = 1; prec <= 17; ++prec) {
    snprintf(a, sizeof a, "%.*g", prec, d[0]);
    snprintf(b, sizeof b, "%.*g", prec, d[1]);
    snprintf(c, sizeof c, "%.*g", prec, d[2]);
    if (same_after_unit3(a, b, c, d, d2)) { snprintf(buf, n, "%s %s %s", a, b, c); return; }
  }
  for (int k = 1; k <= 64; ++k)
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int l = -1; l <= 1; ++l) {
          double x = d[0] * k, y = d[1] * k, z = d[2] * k;
          if (i) x = nextafter(x, i > 0 ? INFINITY : -INFINITY);
          if (j) y = nextafter(y, j > 0 ? INFINITY : -INFINITY);
          if (l) z = nextafter(z, l > 0 ? INFINITY : -INFINITY);
          snprintf(a, sizeof a, "%.17g", x);
          snprintf(b, sizeof b, "%.17g", y);
          snprintf(c, sizeof c, "%.17g", z);
          if (same_after_unit3(a, b, c, d, d2)) { snprintf(buf, n, "%s %s %s", a, b, c); return; }
        }
  snprintf(buf, n, "%.17g %.17g %.17g", d[0], d[1], d[2]); /* not found: may differ in the last bit */
}

int mf_io_slurp(const char *path, const char *kind, char **out, size_t *out_len) {
  int err = 0;
  FILE *f = NULL;
  char *buf = NULL;
  size_t len = 0, cap = 0;
  *out = NULL;
  *out_len = 0;
  f = fopen(path, "rb");
  MF_CHECK(f != NULL, MF_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  for (;;) {
    if (len + 1 >= cap) {
      size_t ncap = cap ? 2 * cap : 65536;
      if (ncap > (size_t)MF_MAX_INPUT_BYTES + 2) ncap = (size_t)MF_MAX_INPUT_BYTES + 2;
      char *nb = (char *)mf_realloc(buf, ncap);
      MF_CHECK_GOTO(nb != NULL, MF_ERR_MEMORY, "out of memory reading %s", path);
      buf = nb;
      cap = ncap;
    }
    size_t got = fread(buf + len, 1, cap - 1 - len, f);
    len += got;
    if (got == 0) {
      MF_CHECK_GOTO(!ferror(f), MF_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
      break;
    }
    MF_CHECK_GOTO(len <= (size_t)MF_MAX_INPUT_BYTES, MF_ERR_INPUT, "%s: larger than the limit of %ld bytes for a %s file",
                  path, (long)MF_MAX_INPUT_BYTES, kind);
  }
  buf[len] = '\0';
  *out = buf;
  *out_len = len;
  buf = NULL;
done:
  mf_free(buf);
  fclose(f);
  return err;
}
