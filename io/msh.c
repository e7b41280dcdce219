/* gmsh MSH 4.1 ASCII: writer and reader of mf_mesh (lengths in mm in the file, m inside).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _POSIX_C_SOURCE 200809L

#include "mf_mesh_io.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_io.h"

#define MSH_SCALE 1e3 /* file mm per m */
#define MSH_MAX_BYTES (1L << 30)

/* gmsh element type numbers */
static int gmsh_type(int t) {
  switch (t) {
    case MF_ELEM_TRI3: return 2;
    case MF_ELEM_TRI6: return 9;
    case MF_ELEM_QUAD4: return 3;
    case MF_ELEM_QUAD8: return 16;
    case MF_ELEM_QUAD9: return 10;
    default: return 0;
  }
}

static int cmp_int(const void *a, const void *b) {
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

/* ================================================================ writer */

typedef struct {
  int a, b, mid; /* sorted corners, midpoint */
  int first;     /* first edge record */
  int entity;    /* curve entity index */
} wedge;

static int cmp_wedge(const void *x, const void *y) {
  const wedge *p = (const wedge *)x, *q = (const wedge *)y;
  if (p->a != q->a) return (p->a > q->a) - (p->a < q->a);
  if (p->b != q->b) return (p->b > q->b) - (p->b < q->b);
  return (p->first > q->first) - (p->first < q->first);
}

static void write_name(FILE *f, int dim, int tag, const char *name) {
  fprintf(f, "%d %d \"", dim, tag);
  for (const char *c = name; *c; ++c)
    if (*c != '"' && *c != '\n') fputc(*c, f);
  fputs("\"\n", f);
}

int mf_mesh_write_msh(const mf_mesh *m, const char *path) {
  int err = 0;
  FILE *f = NULL;
  char *tmp = NULL;
  mf_mesh_data d;
  int *sent = NULL, *ent_reg = NULL, *ent_piece = NULL, *node_ent = NULL;
  wedge *we = NULL;
  int *uniq = NULL, *cset = NULL, *cset_start = NULL, *curve_of = NULL;
  int nse = 0, nue = 0, ncurve = 0;
  MF_CHECK(m && path, MF_ERR_USAGE, "mf_mesh_write_msh: no mesh or path");
  mf_mesh_view(m, &d);
  /* surface entities: distinct (region, piece) pairs */
  MF_MALLOC_GOTO(sent, d.n_elements, int);
  MF_MALLOC_GOTO(ent_reg, d.n_elements + 1, int);
  MF_MALLOC_GOTO(ent_piece, d.n_elements + 1, int);
  for (int e = 0; e < d.n_elements; ++e) {
    int k;
    for (k = 0; k < nse; ++k)
      if (ent_reg[k] == d.elem_region[e] && ent_piece[k] == d.elem_piece[e]) break;
    if (k == nse) { ent_reg[nse] = d.elem_region[e]; ent_piece[nse] = d.elem_piece[e]; nse++; }
    sent[e] = k;
  }
  /* node classification: the entity of the first element that uses the node */
  MF_MALLOC_GOTO(node_ent, d.n_nodes, int);
  for (int i = 0; i < d.n_nodes; ++i) node_ent[i] = -1;
  for (int e = 0; e < d.n_elements; ++e)
    for (int k = d.elem_start[e]; k < d.elem_start[e + 1]; ++k)
      if (node_ent[d.elem_node[k]] < 0) node_ent[d.elem_node[k]] = sent[e];
  for (int i = 0; i < d.n_nodes; ++i)
    if (node_ent[i] < 0) node_ent[i] = 0;
  /* edges: one line element per distinct edge; a curve entity per distinct group set */
  MF_MALLOC_GOTO(we, d.n_edges, wedge);
  for (int i = 0; i < d.n_edges; ++i) {
    int a = d.edge_node[3 * i], b = d.edge_node[3 * i + 1];
    we[i].a = a < b ? a : b;
    we[i].b = a < b ? b : a;
    we[i].mid = d.edge_node[3 * i + 2];
    we[i].first = i;
  }
  qsort(we, (size_t)d.n_edges, sizeof(wedge), cmp_wedge);
  MF_MALLOC_GOTO(uniq, d.n_edges + 1, int);   /* start of each distinct edge in we */
  for (int i = 0; i < d.n_edges; ++i)
    if (i == 0 || we[i].a != we[i - 1].a || we[i].b != we[i - 1].b) uniq[nue++] = i;
  uniq[nue] = d.n_edges;
  MF_MALLOC_GOTO(cset, d.n_edges + 1, int);
  MF_MALLOC_GOTO(cset_start, nue + 2, int);
  MF_MALLOC_GOTO(curve_of, nue + 1, int);
  cset_start[0] = 0;
  {
    int *gbuf = NULL;
    MF_MALLOC_GOTO(gbuf, d.n_groups + 1, int);
    for (int u = 0; u < nue; ++u) {
      int ng = 0;
      for (int i = uniq[u]; i < uniq[u + 1]; ++i) {
        int g = d.edge_group[we[i].first], dup = 0;
        for (int j = 0; j < ng; ++j) dup |= gbuf[j] == g;
        if (!dup) gbuf[ng++] = g;
      }
      qsort(gbuf, (size_t)ng, sizeof(int), cmp_int);
      int c;
      for (c = 0; c < ncurve; ++c)
        if (cset_start[c + 1] - cset_start[c] == ng && memcmp(cset + cset_start[c], gbuf, (size_t)ng * sizeof(int)) == 0)
          break;
      if (c == ncurve) {
        memcpy(cset + cset_start[ncurve], gbuf, (size_t)ng * sizeof(int));
        cset_start[ncurve + 1] = cset_start[ncurve] + ng;
        ncurve++;
      }
      curve_of[u] = c;
    }
    mf_free(gbuf);
  }

  MF_CALL_GOTO(mf_atomic_open(path, &f, &tmp));
  fprintf(f, "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
  fprintf(f, "$Comments\nmagfold mesh, lengths in mm\n$EndComments\n");
  fprintf(f, "$PhysicalNames\n%d\n", d.n_regions + d.n_pieces + d.n_groups);
  for (int r = 0; r < d.n_regions; ++r) write_name(f, 2, r + 1, d.region_name[r]);
  for (int p = 0; p < d.n_pieces; ++p) write_name(f, 2, d.n_regions + p + 1, d.piece_name[p]);
  for (int g = 0; g < d.n_groups; ++g) write_name(f, 1, g + 1, d.group_name[g]);
  fprintf(f, "$EndPhysicalNames\n$Entities\n0 %d %d 0\n", ncurve, nse);
  for (int c = 0; c < ncurve; ++c) {
    fprintf(f, "%d 0 0 0 0 0 0 %d", c + 1, cset_start[c + 1] - cset_start[c]);
    for (int k = cset_start[c]; k < cset_start[c + 1]; ++k) fprintf(f, " %d", cset[k] + 1);
    fprintf(f, " 0\n");
  }
  for (int s = 0; s < nse; ++s) {
    if (ent_piece[s] >= 0) fprintf(f, "%d 0 0 0 0 0 0 2 %d %d 0\n", s + 1, ent_reg[s] + 1, d.n_regions + ent_piece[s] + 1);
    else fprintf(f, "%d 0 0 0 0 0 0 1 %d 0\n", s + 1, ent_reg[s] + 1);
  }
  fprintf(f, "$EndEntities\n$Nodes\n");
  {
    int nblocks = 0;
    for (int s = 0; s < nse; ++s) {
      int cnt = 0;
      for (int i = 0; i < d.n_nodes; ++i) cnt += node_ent[i] == s;
      nblocks += cnt > 0;
    }
    fprintf(f, "%d %d %d %d\n", nblocks, d.n_nodes, d.n_nodes ? 1 : 0, d.n_nodes);
    for (int s = 0; s < nse; ++s) {
      int cnt = 0;
      for (int i = 0; i < d.n_nodes; ++i) cnt += node_ent[i] == s;
      if (!cnt) continue;
      fprintf(f, "2 %d 0 %d\n", s + 1, cnt);
      for (int i = 0; i < d.n_nodes; ++i)
        if (node_ent[i] == s) fprintf(f, "%d\n", i + 1);
      for (int i = 0; i < d.n_nodes; ++i)
        if (node_ent[i] == s) fprintf(f, "%.17g %.17g 0\n", d.xy[2 * i] * MSH_SCALE, d.xy[2 * i + 1] * MSH_SCALE);
    }
  }
  fprintf(f, "$EndNodes\n$Elements\n");
  {
    int nblocks = 0, types[] = {MF_ELEM_TRI3, MF_ELEM_TRI6, MF_ELEM_QUAD4, MF_ELEM_QUAD8, MF_ELEM_QUAD9};
    for (int s = 0; s < nse; ++s)
      for (int t = 0; t < 5; ++t) {
        int cnt = 0;
        for (int e = 0; e < d.n_elements && !cnt; ++e) cnt += sent[e] == s && d.elem_type[e] == types[t];
        nblocks += cnt > 0;
      }
    for (int c = 0; c < ncurve; ++c)
      for (int q = 2; q <= 3; ++q) {
        int cnt = 0;
        for (int u = 0; u < nue && !cnt; ++u) cnt += curve_of[u] == c && (we[uniq[u]].mid >= 0 ? 3 : 2) == q;
        nblocks += cnt > 0;
      }
    int total = d.n_elements + nue;
    fprintf(f, "%d %d %d %d\n", nblocks, total, total ? 1 : 0, total);
    for (int s = 0; s < nse; ++s)
      for (int t = 0; t < 5; ++t) {
        int cnt = 0;
        for (int e = 0; e < d.n_elements; ++e) cnt += sent[e] == s && d.elem_type[e] == types[t];
        if (!cnt) continue;
        fprintf(f, "2 %d %d %d\n", s + 1, gmsh_type(types[t]), cnt);
        for (int e = 0; e < d.n_elements; ++e) {
          if (sent[e] != s || d.elem_type[e] != types[t]) continue;
          fprintf(f, "%d", e + 1);
          for (int k = d.elem_start[e]; k < d.elem_start[e + 1]; ++k) fprintf(f, " %d", d.elem_node[k] + 1);
          fputc('\n', f);
        }
      }
    for (int c = 0; c < ncurve; ++c)
      for (int q = 2; q <= 3; ++q) {
        int cnt = 0;
        for (int u = 0; u < nue; ++u) cnt += curve_of[u] == c && (we[uniq[u]].mid >= 0 ? 3 : 2) == q;
        if (!cnt) continue;
        fprintf(f, "1 %d %d %d\n", c + 1, q == 3 ? 8 : 1, cnt);
        for (int u = 0; u < nue; ++u) {
          if (curve_of[u] != c || (we[uniq[u]].mid >= 0 ? 3 : 2) != q) continue;
          const int *en = d.edge_node + 3 * we[uniq[u]].first; /* keep the stored direction */
          fprintf(f, "%d %d %d", d.n_elements + u + 1, en[0] + 1, en[1] + 1);
          if (q == 3) fprintf(f, " %d", en[2] + 1);
          fputc('\n', f);
        }
      }
  }
  fprintf(f, "$EndElements\n");
done:
  if (f) {
    int e = mf_atomic_close(f, tmp, path, !err);
    if (!err) err = e;
  }
  mf_free(sent); mf_free(ent_reg); mf_free(ent_piece); mf_free(node_ent); mf_free(we);
  mf_free(uniq); mf_free(cset); mf_free(cset_start); mf_free(curve_of);
  return err;
}

/* ================================================================ reader */

typedef struct {
  const char *buf, *end, *p;
  const char *name;
  int line;
  char tok[256];
} lexer;

/* Next whitespace-separated token (a quoted string is one token, quotes removed). */
static int lex_next(lexer *L) {
  while (L->p < L->end && (*L->p == ' ' || *L->p == '\t' || *L->p == '\r' || *L->p == '\n')) {
    if (*L->p == '\n') L->line++;
    L->p++;
  }
  MF_CHECK(L->p < L->end, MF_ERR_INPUT, "%s:%d: unexpected end of file", L->name, L->line);
  size_t n = 0;
  if (*L->p == '"') {
    L->p++;
    while (L->p < L->end && *L->p != '"' && *L->p != '\n') {
      MF_CHECK(n + 1 < sizeof L->tok, MF_ERR_INPUT, "%s:%d: name too long", L->name, L->line);
      L->tok[n++] = *L->p++;
    }
    MF_CHECK(L->p < L->end && *L->p == '"', MF_ERR_INPUT, "%s:%d: unterminated quoted name", L->name, L->line);
    L->p++;
  } else {
    while (L->p < L->end && !(*L->p == ' ' || *L->p == '\t' || *L->p == '\r' || *L->p == '\n')) {
      MF_CHECK(n + 1 < sizeof L->tok, MF_ERR_INPUT, "%s:%d: token too long", L->name, L->line);
      L->tok[n++] = *L->p++;
    }
  }
  L->tok[n] = '\0';
  return 0;
}

static int lex_long(lexer *L, long lo, long hi, const char *what, long *v) {
  MF_CALL(lex_next(L));
  char *e;
  errno = 0;
  long x = strtol(L->tok, &e, 10);
  MF_CHECK(*L->tok && !*e && errno == 0, MF_ERR_INPUT, "%s:%d: %s: expected an integer, got \"%.40s\"", L->name, L->line,
           what, L->tok);
  MF_CHECK(x >= lo && x <= hi, MF_ERR_INPUT, "%s:%d: %s %ld out of range [%ld, %ld]", L->name, L->line, what, x, lo, hi);
  *v = x;
  return 0;
}

static int lex_int(lexer *L, long lo, long hi, const char *what, int *v) {
  long x;
  MF_CALL(lex_long(L, lo, hi, what, &x));
  *v = (int)x;
  return 0;
}

static int lex_double(lexer *L, const char *what, double *v) {
  MF_CALL(lex_next(L));
  char *e;
  errno = 0;
  double x = strtod(L->tok, &e);
  MF_CHECK(*L->tok && !*e && isfinite(x), MF_ERR_INPUT, "%s:%d: %s: expected a number, got \"%.40s\"", L->name, L->line,
           what, L->tok);
  *v = x;
  return 0;
}

static int lex_expect(lexer *L, const char *word) {
  MF_CALL(lex_next(L));
  MF_CHECK(strcmp(L->tok, word) == 0, MF_ERR_INPUT, "%s:%d: expected %s, got \"%.40s\"", L->name, L->line, word, L->tok);
  return 0;
}

/* Skip to the end marker of an unknown section "$Name" -> "$EndName". */
static int lex_skip_section(lexer *L, const char *sec) {
  char end[300];
  snprintf(end, sizeof end, "$End%s", sec + 1);
  for (;;) {
    MF_CALL(lex_next(L));
    if (strcmp(L->tok, end) == 0) return 0;
  }
}

typedef struct { int dim, tag, nphys, *phys; } rentity;
typedef struct { int dim, tag; char name[256]; int kind; int index; } rphys; /* kind 0 region, 1 piece, 2 group */

static int is_region_name(const char *s) {
  return strcmp(s, "substrate") == 0 || strcmp(s, "air") == 0 || strncmp(s, "mae:", 4) == 0;
}

/* growable int array */
typedef struct { int *a; long n, cap; } ivec;
static int iv_push(ivec *v, int x) {
  if (v->n == v->cap) {
    long cap = v->cap ? 2 * v->cap : 1024;
    int *na = (int *)mf_realloc(v->a, (size_t)cap * sizeof(int));
    MF_CHECK(na != NULL, MF_ERR_MEMORY, "msh: out of memory");
    v->a = na;
    v->cap = cap;
  }
  v->a[v->n++] = x;
  return 0;
}

typedef struct { long tag; int index; } tagidx;
static int cmp_tagidx(const void *x, const void *y) {
  const tagidx *p = (const tagidx *)x, *q = (const tagidx *)y;
  return (p->tag > q->tag) - (p->tag < q->tag);
}
static int find_tag(const tagidx *t, long n, long tag) {
  long lo = 0, hi = n - 1;
  while (lo <= hi) {
    long mid = (lo + hi) / 2;
    if (t[mid].tag == tag) return t[mid].index;
    if (t[mid].tag < tag) lo = mid + 1; else hi = mid - 1;
  }
  return -1;
}

int mf_mesh_read_msh_memory(const char *buf, size_t len, const char *name, mf_mesh **out) {
  int err = 0;
  lexer L;
  rentity *ents = NULL;
  rphys *phys = NULL;
  int nents = 0, nphys = 0, have_nodes = 0, have_elems = 0;
  tagidx *ntags = NULL;
  double *xy = NULL;
  long nnodes = 0;
  ivec etype = {0}, estart = {0}, enode = {0}, ereg = {0}, epiece = {0}, etagv = {0};
  ivec ednode = {0}, edgroup = {0};
  const char **rn = NULL, **pn = NULL, **gn = NULL;
  int nr = 0, np = 0, ng = 0;
  int *order = NULL;
  MF_CHECK(buf && out, MF_ERR_USAGE, "mf_mesh_read_msh: no buffer or output pointer");
  *out = NULL;
  if (!name) name = "mesh";
  memset(&L, 0, sizeof L);
  L.buf = L.p = buf;
  L.end = buf + len;
  L.name = name;
  L.line = 1;
  MF_CALL_GOTO(lex_expect(&L, "$MeshFormat"));
  {
    double ver = 0.0;
    int ftype, dsize;
    MF_CALL_GOTO(lex_double(&L, "format version", &ver));
    MF_CHECK_GOTO(ver == 4.1, MF_ERR_INPUT, "%s:%d: MSH format version %g is not supported; expected 4.1 (gmsh: File > Export, Version 4 ASCII)",
                  name, L.line, ver);
    MF_CALL_GOTO(lex_int(&L, 0, 1, "file type", &ftype));
    MF_CHECK_GOTO(ftype == 0, MF_ERR_INPUT, "%s:%d: binary MSH is not supported; save it as ASCII", name, L.line);
    MF_CALL_GOTO(lex_int(&L, 1, 64, "data size", &dsize));
    MF_CALL_GOTO(lex_expect(&L, "$EndMeshFormat"));
  }
  estart.n = 0;
  MF_CALL_GOTO(iv_push(&estart, 0));
  for (;;) {
    /* next section or end of file */
    while (L.p < L.end && (*L.p == ' ' || *L.p == '\t' || *L.p == '\r' || *L.p == '\n')) { if (*L.p == '\n') L.line++; L.p++; }
    if (L.p >= L.end) break;
    MF_CALL_GOTO(lex_next(&L));
    MF_CHECK_GOTO(L.tok[0] == '$', MF_ERR_INPUT, "%s:%d: expected a section ($Name), got \"%.40s\"", name, L.line, L.tok);
    if (strcmp(L.tok, "$PhysicalNames") == 0) {
      MF_CALL_GOTO(lex_int(&L, 0, 1000000, "number of physical names", &nphys));
      MF_MALLOC_GOTO(phys, nphys, rphys);
      for (int i = 0; i < nphys; ++i) {
        MF_CALL_GOTO(lex_int(&L, 0, 3, "physical dimension", &phys[i].dim));
        MF_CALL_GOTO(lex_int(&L, 1, 2147483647L, "physical tag", &phys[i].tag));
        MF_CALL_GOTO(lex_next(&L));
        snprintf(phys[i].name, sizeof phys[i].name, "%s", L.tok);
        phys[i].index = -1;
        phys[i].kind = phys[i].dim == 2 ? (is_region_name(L.tok) ? 0 : 1) : phys[i].dim == 1 ? 2 : 3;
        if (phys[i].kind == 0) phys[i].index = nr++;
        else if (phys[i].kind == 1) phys[i].index = np++;
        else if (phys[i].kind == 2) phys[i].index = ng++;
      }
      MF_CALL_GOTO(lex_expect(&L, "$EndPhysicalNames"));
    } else if (strcmp(L.tok, "$Entities") == 0) {
      int cnt[4], total;
      for (int k = 0; k < 4; ++k) MF_CALL_GOTO(lex_int(&L, 0, 10000000, "number of entities", &cnt[k]));
      total = cnt[0] + cnt[1] + cnt[2] + cnt[3];
      MF_MALLOC_GOTO(ents, total, rentity);
      for (int dim = 0; dim < 4; ++dim)
        for (int i = 0; i < cnt[dim]; ++i) {
          rentity *en = &ents[nents++];
          double bb;
          int nb;
          en->dim = dim;
          MF_CALL_GOTO(lex_int(&L, 1, 2147483647L, "entity tag", &en->tag));
          for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) MF_CALL_GOTO(lex_double(&L, "bounding box", &bb));
          MF_CALL_GOTO(lex_int(&L, 0, 100000, "number of physical tags", &en->nphys));
          MF_MALLOC_GOTO(en->phys, en->nphys, int);
          for (int k = 0; k < en->nphys; ++k) MF_CALL_GOTO(lex_int(&L, -2147483647L, 2147483647L, "physical tag", &en->phys[k]));
          if (dim > 0) {
            MF_CALL_GOTO(lex_int(&L, 0, 100000000, "number of bounding entities", &nb));
            for (int k = 0; k < nb; ++k) { long t; MF_CALL_GOTO(lex_long(&L, -2147483647L, 2147483647L, "bounding entity", &t)); }
          }
        }
      MF_CALL_GOTO(lex_expect(&L, "$EndEntities"));
    } else if (strcmp(L.tok, "$Nodes") == 0) {
      long nb, nn, mn, mx, k = 0;
      MF_CHECK_GOTO(!have_nodes, MF_ERR_INPUT, "%s:%d: a second $Nodes section", name, L.line);
      have_nodes = 1;
      MF_CALL_GOTO(lex_long(&L, 0, 100000000, "number of node blocks", &nb));
      MF_CALL_GOTO(lex_long(&L, 0, 100000000, "number of nodes", &nn));
      MF_CALL_GOTO(lex_long(&L, 0, 2147483647L, "minimum node tag", &mn));
      MF_CALL_GOTO(lex_long(&L, 0, 2147483647L, "maximum node tag", &mx));
      nnodes = nn;
      MF_MALLOC_GOTO(ntags, nn, tagidx);
      MF_MALLOC_GOTO(xy, 2 * nn, double);
      for (long b = 0; b < nb; ++b) {
        int edim, etag, par;
        long cnt;
        MF_CALL_GOTO(lex_int(&L, 0, 3, "entity dimension", &edim));
        MF_CALL_GOTO(lex_int(&L, 0, 2147483647L, "entity tag", &etag));
        MF_CALL_GOTO(lex_int(&L, 0, 1, "parametric flag", &par));
        MF_CALL_GOTO(lex_long(&L, 0, nn - k, "nodes in block", &cnt));
        for (long i = 0; i < cnt; ++i) {
          MF_CALL_GOTO(lex_long(&L, 1, 2147483647L, "node tag", &ntags[k + i].tag));
          ntags[k + i].index = (int)(k + i);
        }
        for (long i = 0; i < cnt; ++i) {
          double z, u;
          MF_CALL_GOTO(lex_double(&L, "node x", &xy[2 * (k + i)]));
          MF_CALL_GOTO(lex_double(&L, "node y", &xy[2 * (k + i) + 1]));
          MF_CALL_GOTO(lex_double(&L, "node z", &z));
          MF_CHECK_GOTO(z == 0, MF_ERR_INPUT, "%s:%d: node %ld has z = %g; a magfold mesh is planar (z = 0)", name, L.line,
                        ntags[k + i].tag, z);
          xy[2 * (k + i)] /= MSH_SCALE;
          xy[2 * (k + i) + 1] /= MSH_SCALE;
          if (par)
            for (int q = 0; q < edim; ++q) MF_CALL_GOTO(lex_double(&L, "parametric coordinate", &u));
        }
        k += cnt;
      }
      MF_CHECK_GOTO(k == nn, MF_ERR_INPUT, "%s:%d: $Nodes announces %ld nodes but its blocks hold %ld", name, L.line, nn, k);
      MF_CALL_GOTO(lex_expect(&L, "$EndNodes"));
      qsort(ntags, (size_t)nn, sizeof(tagidx), cmp_tagidx);
      for (long i = 1; i < nn; ++i)
        MF_CHECK_GOTO(ntags[i].tag != ntags[i - 1].tag, MF_ERR_INPUT, "%s:%d: node tag %ld appears twice", name, L.line,
                      ntags[i].tag);
      (void)mn;
      (void)mx;
    } else if (strcmp(L.tok, "$Elements") == 0) {
      long nb, ne, mn, mx;
      MF_CHECK_GOTO(have_nodes, MF_ERR_INPUT, "%s:%d: $Elements before $Nodes", name, L.line);
      MF_CHECK_GOTO(!have_elems, MF_ERR_INPUT, "%s:%d: a second $Elements section", name, L.line);
      have_elems = 1;
      MF_CALL_GOTO(lex_long(&L, 0, 100000000, "number of element blocks", &nb));
      MF_CALL_GOTO(lex_long(&L, 0, 100000000, "number of elements", &ne));
      MF_CALL_GOTO(lex_long(&L, 0, 2147483647L, "minimum element tag", &mn));
      MF_CALL_GOTO(lex_long(&L, 0, 2147483647L, "maximum element tag", &mx));
      for (long b = 0; b < nb; ++b) {
        int edim, etag, gt, line0;
        long cnt;
        MF_CALL_GOTO(lex_int(&L, 0, 3, "entity dimension", &edim));
        MF_CALL_GOTO(lex_int(&L, 0, 2147483647L, "entity tag", &etag));
        line0 = L.line;
        MF_CALL_GOTO(lex_int(&L, 1, 200, "element type", &gt));
        MF_CALL_GOTO(lex_long(&L, 0, ne, "elements in block", &cnt));
        int mt = 0, nn = 0;
        switch (gt) {
          case 15: nn = 1; break;
          case 1: nn = 2; break;
          case 8: nn = 3; break;
          case 2: mt = MF_ELEM_TRI3; break;
          case 9: mt = MF_ELEM_TRI6; break;
          case 3: mt = MF_ELEM_QUAD4; break;
          case 16: mt = MF_ELEM_QUAD8; break;
          case 10: mt = MF_ELEM_QUAD9; break;
          default:
            MF_CHECK_GOTO(0, MF_ERR_INPUT, "%s:%d: element type %d is not supported (3/6-node triangles, 4/8/9-node quadrilaterals, 2/3-node lines)",
                          name, line0, gt);
        }
        if (mt) nn = mf_elem_n_nodes(mt);
        MF_CHECK_GOTO(!mt || edim == 2, MF_ERR_INPUT, "%s:%d: surface elements on an entity of dimension %d", name, line0, edim);
        /* the entity's groups */
        rentity *en = NULL;
        for (int i = 0; i < nents; ++i)
          if (ents[i].dim == edim && ents[i].tag == etag) en = &ents[i];
        int region = -1, piece = -1, nreg = 0;
        if (en)
          for (int k = 0; k < en->nphys; ++k)
            for (int q = 0; q < nphys; ++q)
              if (phys[q].dim == edim && phys[q].tag == abs(en->phys[k])) {
                if (phys[q].kind == 0) { region = phys[q].index; nreg++; }
                else if (phys[q].kind == 1) piece = phys[q].index;
              }
        if (mt) {
          MF_CHECK_GOTO(nreg == 1, MF_ERR_INPUT,
                        "%s:%d: surface %d is in %d region groups; every surface element needs exactly one 2D physical group named substrate, air or mae:<i>",
                        name, line0, etag, nreg);
        }
        for (long i = 0; i < cnt; ++i) {
          long et, nt[9];
          MF_CALL_GOTO(lex_long(&L, 1, 2147483647L, "element tag", &et));
          for (int k = 0; k < nn; ++k) {
            MF_CALL_GOTO(lex_long(&L, 1, 2147483647L, "element node", &nt[k]));
            int idx = find_tag(ntags, nnodes, nt[k]);
            MF_CHECK_GOTO(idx >= 0, MF_ERR_INPUT, "%s:%d: element %ld refers to node %ld, which $Nodes does not have", name,
                          L.line, et, nt[k]);
            nt[k] = idx;
          }
          if (mt) {
            MF_CALL_GOTO(iv_push(&etype, mt));
            for (int k = 0; k < nn; ++k) MF_CALL_GOTO(iv_push(&enode, (int)nt[k]));
            MF_CALL_GOTO(iv_push(&estart, (int)enode.n));
            MF_CALL_GOTO(iv_push(&ereg, region));
            MF_CALL_GOTO(iv_push(&epiece, piece));
            MF_CALL_GOTO(iv_push(&etagv, (int)et));
          } else if (nn >= 2 && en) {
            for (int k = 0; k < en->nphys; ++k)
              for (int q = 0; q < nphys; ++q)
                if (phys[q].dim == 1 && phys[q].tag == abs(en->phys[k])) {
                  MF_CALL_GOTO(iv_push(&ednode, (int)nt[0]));
                  MF_CALL_GOTO(iv_push(&ednode, (int)nt[1]));
                  MF_CALL_GOTO(iv_push(&ednode, nn == 3 ? (int)nt[2] : -1));
                  MF_CALL_GOTO(iv_push(&edgroup, phys[q].index));
                }
          }
        }
      }
      MF_CALL_GOTO(lex_expect(&L, "$EndElements"));
      (void)mn;
      (void)mx;
    } else {
      char sec[256];
      snprintf(sec, sizeof sec, "%s", L.tok);
      MF_CALL_GOTO(lex_skip_section(&L, sec));
    }
  }
  MF_CHECK_GOTO(have_nodes && have_elems, MF_ERR_INPUT, "%s:%d: no $Nodes or no $Elements section", name, L.line);
  MF_CHECK_GOTO(etype.n > 0, MF_ERR_INPUT, "%s:%d: the mesh has no surface elements", name, L.line);
  MF_MALLOC_GOTO(rn, nr, const char *);
  MF_MALLOC_GOTO(pn, np, const char *);
  MF_MALLOC_GOTO(gn, ng, const char *);
  for (int q = 0; q < nphys; ++q) {
    if (phys[q].kind == 0) rn[phys[q].index] = phys[q].name;
    else if (phys[q].kind == 1) pn[phys[q].index] = phys[q].name;
    else if (phys[q].kind == 2) gn[phys[q].index] = phys[q].name;
  }
  {
    /* elements in the order of their tags (the writer's order) */
    long ne = etype.n;
    tagidx *ord = NULL;
    int *t2 = NULL, *s2 = NULL, *n2 = NULL, *r2 = NULL, *p2 = NULL;
    ord = (tagidx *)mf_malloc((size_t)ne * sizeof(tagidx));
    t2 = (int *)mf_malloc((size_t)ne * sizeof(int));
    s2 = (int *)mf_malloc((size_t)(ne + 1) * sizeof(int));
    n2 = (int *)mf_malloc((size_t)(enode.n + 1) * sizeof(int));
    r2 = (int *)mf_malloc((size_t)ne * sizeof(int));
    p2 = (int *)mf_malloc((size_t)ne * sizeof(int));
    if (ord && t2 && s2 && n2 && r2 && p2) {
      for (long e = 0; e < ne; ++e) { ord[e].tag = etagv.a[e]; ord[e].index = (int)e; }
      qsort(ord, (size_t)ne, sizeof(tagidx), cmp_tagidx);
      int c = 0;
      s2[0] = 0;
      for (long e = 0; e < ne; ++e) {
        int o = ord[e].index;
        t2[e] = etype.a[o];
        r2[e] = ereg.a[o];
        p2[e] = epiece.a[o];
        for (int k = estart.a[o]; k < estart.a[o + 1]; ++k) n2[c++] = enode.a[k];
        s2[e + 1] = c;
      }
      mf_mesh_data d;
      memset(&d, 0, sizeof d);
      d.n_nodes = (int)nnodes;
      d.xy = xy;
      d.n_elements = (int)ne;
      d.elem_type = t2;
      d.elem_start = s2;
      d.elem_node = n2;
      d.elem_region = r2;
      d.elem_piece = p2;
      d.n_regions = nr;
      d.region_name = rn;
      d.n_pieces = np;
      d.piece_name = pn;
      d.n_edges = (int)edgroup.n;
      d.edge_node = ednode.a;
      d.edge_group = edgroup.a;
      d.n_groups = ng;
      d.group_name = gn;
      /* nodes in the order of their tags */
      double *xy2 = (double *)mf_malloc((size_t)(2 * nnodes + 1) * sizeof(double));
      int *inv = (int *)mf_malloc((size_t)(nnodes + 1) * sizeof(int));
      if (xy2 && inv) {
        for (long i = 0; i < nnodes; ++i) {
          inv[ntags[i].index] = (int)i;
          xy2[2 * i] = xy[2 * ntags[i].index];
          xy2[2 * i + 1] = xy[2 * ntags[i].index + 1];
        }
        for (int k = 0; k < c; ++k) n2[k] = inv[n2[k]];
        for (long k = 0; k < ednode.n; ++k) if (ednode.a[k] >= 0) ednode.a[k] = inv[ednode.a[k]];
        d.xy = xy2;
        err = mf_mesh_create(&d, out);
      } else {
        err = mf_error_set(MF_ERR_MEMORY, __FILE__, __LINE__, __func__, "msh: out of memory");
      }
      mf_free(xy2);
      mf_free(inv);
    } else {
      err = mf_error_set(MF_ERR_MEMORY, __FILE__, __LINE__, __func__, "msh: out of memory");
    }
    mf_free(ord); mf_free(t2); mf_free(s2); mf_free(n2); mf_free(r2); mf_free(p2);
    if (err && err != MF_ERR_MEMORY) {
      const mf_error *le = mf_error_last();
      char msg[1100];
      snprintf(msg, sizeof msg, "%s", le->msg);
      err = mf_error_set(MF_ERR_INPUT, __FILE__, __LINE__, __func__, "%s:%d: %s", name, L.line, msg);
    }
  }
done:
  for (int i = 0; i < nents; ++i) mf_free(ents[i].phys);
  mf_free(ents);
  mf_free(phys);
  mf_free(ntags);
  mf_free(xy);
  mf_free(etype.a); mf_free(estart.a); mf_free(enode.a); mf_free(ereg.a); mf_free(epiece.a); mf_free(etagv.a);
  mf_free(ednode.a); mf_free(edgroup.a);
  mf_free(rn); mf_free(pn); mf_free(gn);
  mf_free(order);
  return err;
}

int mf_mesh_read_msh(const char *path, mf_mesh **out) {
  int err = 0;
  FILE *f = NULL;
  char *buf = NULL;
  long len;
  MF_CHECK(path && out, MF_ERR_USAGE, "mf_mesh_read_msh: no path or output pointer");
  *out = NULL;
  f = fopen(path, "rb");
  MF_CHECK(f != NULL, MF_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  MF_CHECK_GOTO(fseek(f, 0, SEEK_END) == 0 && (len = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0, MF_ERR_IO,
                "%s: cannot read: %s", path, strerror(errno));
  MF_CHECK_GOTO(len <= MSH_MAX_BYTES, MF_ERR_INPUT, "%s: %ld bytes is larger than the %ld accepted", path, len, MSH_MAX_BYTES);
  buf = (char *)mf_malloc((size_t)len + 1);
  MF_CHECK_GOTO(buf != NULL, MF_ERR_MEMORY, "%s: out of memory reading %ld bytes", path, len);
  MF_CHECK_GOTO(fread(buf, 1, (size_t)len, f) == (size_t)len, MF_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
  buf[len] = '\0';
  err = mf_mesh_read_msh_memory(buf, (size_t)len, path, out);
done:
  if (f) fclose(f);
  mf_free(buf);
  return err;
}
