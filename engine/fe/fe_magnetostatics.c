/* 2D magnetostatics (A_z, P2) in an air box and the Maxwell surface stress on interfaces
 * (formulation in mf_mss.h and docs/mss.md).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fe_internal.h"
#include "mf_mss.h"
#include "sparse.h"

#define SIDE_L 1
#define SIDE_R 2
#define SIDE_B 4
#define SIDE_T 8

typedef struct {
  int n[3];      /* corner, corner, midpoint */
  int side;      /* SIDE_* */
} bedge;

typedef struct {
  int e[2];      /* elements (e[1] = -1 on the boundary) */
  int la[2], lb[2]; /* local corner index of the edge's two corners in each element */
} iedge;

struct mf_ms {
  int n_nodes, n_elem;
  double *X;           /* [2 n] reference positions */
  double *x;           /* [2 n] configuration of the last solve */
  int *en;             /* [6 ne] */
  double box[4];       /* x0 y0 x1 y1 */
  int *side;           /* [n] SIDE_* bits */
  int n_bedge;
  bedge *be;
  int n_iedge;
  iedge *ie;           /* every element edge, once */
  /* linear system */
  int mode;            /* Dirichlet sides: 0 left/right, 1 bottom/top; -1 not set up */
  int n_free;
  int *fmap;           /* [n] free index or -1 */
  double *A;           /* [n] potential */
  double *rhs;         /* [n_free] */
  double Ba[2];
  mf_sparse *K;        /* the potential's matrix on the free nodes (element e: its 6 nodes) */
  /* mesh motion (harmonic extension) */
  int *xfmap, xn_free;
  double aref;         /* mean element area (m^2), the scale of the motion weights */
  double *xb, *xw;     /* base configuration of the motion [2 n], element weights [ne] */
  int xdirty;          /* the motion matrix must be refactorized on xb */
  char *xfixed;
  mf_sparse *xK;       /* the weighted Laplacian on the moving nodes */
  /* interface output */
  int n_if;
  double *if_mid, *if_n, *if_t;
  int if_cap;
  int solved;
  mf_ms_stats st;
};

int mf_ms_n_qp(void) { return FE_NQ; }

static const double corner_ref[3][2] = {{0, 0}, {1, 0}, {0, 1}};
/* local edge (corner i, corner j) -> midpoint node slot */
static int mid_slot(int i, int j) {
  int a = i < j ? i : j, b = i < j ? j : i;
  return a == 0 ? (b == 1 ? 3 : 5) : 4;
}

/* geometry at a local point of element e on configuration x: N, grad N [12] (current), det J */
static int elem_geom(const int *n, const double *x, double xi, double eta, double N[6], double g[12], double *det) {
  double dr[12], J[4] = {0, 0, 0, 0};
  fe_p2_shape(xi, eta, N, dr);
  for (int a = 0; a < 6; ++a) {
    const double *p = x + 2 * n[a];
    J[0] += p[0] * dr[2 * a]; J[1] += p[0] * dr[2 * a + 1];                 /* J = dx/dxi */
    J[2] += p[1] * dr[2 * a]; J[3] += p[1] * dr[2 * a + 1];
  }
  double d = J[0] * J[3] - J[1] * J[2];
  *det = d;
  if (!(d > 0)) return -1;
  for (int a = 0; a < 6; ++a) {                                             /* grad N = J^-T dN/dxi */
    g[2 * a] = (J[3] * dr[2 * a] - J[2] * dr[2 * a + 1]) / d;
    g[2 * a + 1] = (-J[1] * dr[2 * a] + J[0] * dr[2 * a + 1]) / d;
  }
  return 0;
}

typedef struct { int a, b, e, la, lb; } ekey;
static int cmp_ekey(const void *p, const void *q) {
  const ekey *u = p, *v = q;
  if (u->a != v->a) return (u->a > v->a) - (u->a < v->a);
  return (u->b > v->b) - (u->b < v->b);
}

int mf_ms_create(const mf_mesh *mesh, mf_ms **out) {
  int err = 0;
  mf_ms *ms = NULL;
  ekey *keys = NULL;
  MF_CHECK(mesh && out, MF_ERR_USAGE, "mf_ms_create: NULL argument");
  *out = NULL;
  mf_mesh_data v;
  mf_mesh_view(mesh, &v);
  MF_CHECK(v.n_nodes > 0 && v.n_elements > 0, MF_ERR_INPUT, "magnetostatics: the mesh is empty");
  MF_MALLOC_GOTO(ms, 1, mf_ms);
  ms->mode = -1;
  ms->n_nodes = v.n_nodes;
  ms->n_elem = v.n_elements;
  int n = v.n_nodes, ne = v.n_elements;
  MF_MALLOC_GOTO(ms->X, 2 * n, double);
  MF_MALLOC_GOTO(ms->x, 2 * n, double);
  memcpy(ms->X, v.xy, (size_t)(2 * n) * sizeof(double));
  memcpy(ms->x, v.xy, (size_t)(2 * n) * sizeof(double));
  MF_MALLOC_GOTO(ms->en, 6 * ne, int);
  for (int e = 0; e < ne; ++e) {
    MF_CHECK_GOTO(v.elem_type[e] == MF_ELEM_TRI6, MF_ERR_INPUT,
                  "magnetostatics: element %d has type %d; only P2 triangles (6 nodes) are supported", e + 1,
                  v.elem_type[e]);
    memcpy(ms->en + 6 * e, v.elem_node + v.elem_start[e], 6 * sizeof(int));
  }
  MF_MALLOC_GOTO(ms->A, n, double);
  MF_MALLOC_GOTO(ms->fmap, n, int);
  MF_MALLOC_GOTO(ms->side, n, int);
  /* box and the nodes on its sides */
  ms->box[0] = ms->box[2] = ms->X[0];
  ms->box[1] = ms->box[3] = ms->X[1];
  for (int i = 0; i < n; ++i) {
    ms->box[0] = fmin(ms->box[0], ms->X[2 * i]); ms->box[2] = fmax(ms->box[2], ms->X[2 * i]);
    ms->box[1] = fmin(ms->box[1], ms->X[2 * i + 1]); ms->box[3] = fmax(ms->box[3], ms->X[2 * i + 1]);
  }
  double tol = 1e-9 * fmax(ms->box[2] - ms->box[0], ms->box[3] - ms->box[1]);
  for (int i = 0; i < n; ++i) {
    double px = ms->X[2 * i], py = ms->X[2 * i + 1];
    ms->side[i] = (fabs(px - ms->box[0]) < tol ? SIDE_L : 0) | (fabs(px - ms->box[2]) < tol ? SIDE_R : 0) |
                  (fabs(py - ms->box[1]) < tol ? SIDE_B : 0) | (fabs(py - ms->box[3]) < tol ? SIDE_T : 0);
  }
  /* element edges: sort (min corner, max corner) keys, pair them */
  MF_MALLOC_GOTO(keys, 3 * ne, ekey);
  for (int e = 0; e < ne; ++e)
    for (int k = 0; k < 3; ++k) {
      int i = k, j = (k + 1) % 3, a = ms->en[6 * e + i], b = ms->en[6 * e + j];
      ekey *q = &keys[3 * e + k];
      q->a = a < b ? a : b; q->b = a < b ? b : a; q->e = e;
      q->la = a < b ? i : j; q->lb = a < b ? j : i;
    }
  qsort(keys, (size_t)(3 * ne), sizeof *keys, cmp_ekey);
  MF_MALLOC_GOTO(ms->ie, 3 * ne, iedge);
  MF_MALLOC_GOTO(ms->be, 3 * ne, bedge);
  for (int k = 0; k < 3 * ne;) {
    int m = 1;
    while (k + m < 3 * ne && keys[k + m].a == keys[k].a && keys[k + m].b == keys[k].b) m++;
    MF_CHECK_GOTO(m <= 2, MF_ERR_INPUT, "magnetostatics: mesh edge (%d, %d) is shared by %d elements", keys[k].a + 1,
                  keys[k].b + 1, m);
    iedge *ie = &ms->ie[ms->n_iedge++];
    ie->e[0] = keys[k].e; ie->la[0] = keys[k].la; ie->lb[0] = keys[k].lb;
    ie->e[1] = m == 2 ? keys[k + 1].e : -1;
    ie->la[1] = m == 2 ? keys[k + 1].la : -1; ie->lb[1] = m == 2 ? keys[k + 1].lb : -1;
    if (m == 1) {
      int s = ms->side[keys[k].a] & ms->side[keys[k].b];
      int mid = ms->en[6 * keys[k].e + mid_slot(keys[k].la, keys[k].lb)];
      s &= ms->side[mid];
      MF_CHECK_GOTO(s != 0, MF_ERR_INPUT,
                    "magnetostatics: boundary edge (%d, %d) at (%g, %g) mm is not on the air box; the mesh must fill a rectangle",
                    keys[k].a + 1, keys[k].b + 1, 1e3 * ms->X[2 * keys[k].a], 1e3 * ms->X[2 * keys[k].a + 1]);
      bedge *b = &ms->be[ms->n_bedge++];
      b->n[0] = keys[k].a; b->n[1] = keys[k].b; b->n[2] = mid;
      b->side = s;
    }
    k += m;
  }
  ms->st.n_nodes = n;
  *out = ms;
  ms = NULL;
done:
  mf_free(keys);
  mf_ms_destroy(&ms);
  return err;
}

void mf_ms_destroy(mf_ms **pms) {
  if (!pms || !*pms) return;
  mf_ms *ms = *pms;
  mf_sparse_destroy(&ms->K);
  mf_sparse_destroy(&ms->xK);
  mf_free(ms->X); mf_free(ms->x); mf_free(ms->en); mf_free(ms->side); mf_free(ms->be); mf_free(ms->ie);
  mf_free(ms->fmap); mf_free(ms->A); mf_free(ms->rhs);
  mf_free(ms->if_mid); mf_free(ms->if_n); mf_free(ms->if_t);
  mf_free(ms->xfmap); mf_free(ms->xfixed); mf_free(ms->xb); mf_free(ms->xw);
  mf_free(ms);
  *pms = NULL;
}

/* the P2 scalar system on the free nodes fmap (nf of them): pattern, scatter map and the
 * symbolic factorization (positive definite: CHOLMOD may go supernodal) */
static int ms_build(mf_ms *ms, const int *fmap, int nf, const char *name, mf_sparse **out) {
  int err = 0, ne = ms->n_elem;
  int *ptr = NULL, *len = NULL, *fd = NULL;
  MF_CHECK(nf > 0, MF_ERR_INPUT, "magnetostatics: no free node");
  MF_MALLOC_GOTO(ptr, ne, int);
  MF_MALLOC_GOTO(len, ne, int);
  MF_MALLOC_GOTO(fd, (size_t)ne * 6, int);
  for (int e = 0; e < ne; ++e) {
    ptr[e] = 6 * e;
    len[e] = 6;
    for (int a = 0; a < 6; ++a) fd[6 * e + a] = fmap[ms->en[6 * e + a]];
  }
  MF_CALL_GOTO(mf_sparse_create_pattern(nf, ne, ptr, len, fd, MF_SPARSE_SPD, name, out));
  ms->st.analyses++;
done:
  mf_free(ptr);
  mf_free(len);
  mf_free(fd);
  return err;
}

/* factor a matrix that is positive definite by construction; name for the message */
static int ms_factor_spd(mf_sparse *K, int code, const char *what) {
  int neg, zero;
  MF_CALL(mf_sparse_factor(K, 0.0));
  mf_sparse_inertia(K, &neg, &zero);
  MF_CHECK(neg == 0 && zero == 0, code, "%s is not positive definite (%d negative, %d zero pivots)", what, neg, zero);
  return 0;
}

/* Dirichlet sides for mode, the free map, the sparsity and the symbolic factorization */
static int ms_setup(mf_ms *ms, int mode) {
  int n = ms->n_nodes;
  mf_sparse_destroy(&ms->K);
  mf_free(ms->rhs);
  ms->rhs = NULL;
  ms->mode = -1;
  int dmask = mode == 0 ? (SIDE_L | SIDE_R) : (SIDE_B | SIDE_T);
  ms->n_free = 0;
  for (int i = 0; i < n; ++i) ms->fmap[i] = (ms->side[i] & dmask) ? -1 : ms->n_free++;
  ms->rhs = mf_calloc((size_t)ms->n_free + 1, sizeof(double));
  MF_CHECK(ms->rhs != NULL, MF_ERR_MEMORY, "out of memory (magnetostatic right-hand side)");
  MF_CALL(ms_build(ms, ms->fmap, ms->n_free, "magnetostatic matrix", &ms->K));
  ms->mode = mode;
  ms->st.n_free = ms->n_free;
  return 0;
}

/* ---------------------------------------------------------------- harmonic extension */

/* Jacobian-based stiffening of the mesh motion (Stein, Tezduyar and Benney 2003): weight
 * (A_ref / A_e)^chi; chi = 2 keeps the small elements at the structure nearly rigid */
#define MOTION_CHI 2.0
static double motion_weight(double area, double aref) { return pow(aref / area, MOTION_CHI); }

/* assemble and factorize the weighted Laplacian on the base geometry xb */
static int motion_factor(mf_ms *ms) {
  int ne = ms->n_elem;
  mf_sparse_zero(ms->xK);
  for (int e = 0; e < ne; ++e) {
    const int *en = ms->en + 6 * e;
    double Ke[36], area = 0.0;
    memset(Ke, 0, sizeof Ke);
    for (int q = 0; q < FE_NQ; ++q) {
      double N[6], g[12], det;
      MF_CHECK(elem_geom(en, ms->xb, fe_qp[q][0], fe_qp[q][1], N, g, &det) == 0, MF_ERR_SOLVER,
               "mesh motion: element %d of the base configuration is inverted", e + 1);
      double w = fe_qp[q][2] * det;
      area += w;
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) Ke[a * 6 + b] += (g[2 * a] * g[2 * b] + g[2 * a + 1] * g[2 * b + 1]) * w;
    }
    ms->xw[e] = motion_weight(area, ms->aref);
    for (int k = 0; k < 36; ++k) Ke[k] *= ms->xw[e];
    mf_sparse_add_element(ms->xK, e, Ke, 6);
  }
  MF_CALL(ms_factor_spd(ms->xK, MF_ERR_INTERNAL, "mesh motion: the Laplacian"));
  ms->xdirty = 0;
  return 0;
}

int mf_ms_motion_rebase(mf_ms *ms, const double *u) {
  MF_CHECK(ms && u, MF_ERR_USAGE, "mf_ms_motion_rebase: NULL argument");
  if (!ms->xb) return 0;                                                    /* no extension yet */
  for (int i = 0; i < 2 * ms->n_nodes; ++i) ms->xb[i] = ms->X[i] + u[i];
  ms->xdirty = 1;
  return 0;
}

/* K_e of the (unweighted) Laplacian of element e on the base configuration of the motion */
static void motion_element(const mf_ms *ms, int e, double Ke[36]) {
  const int *en = ms->en + 6 * e;
  memset(Ke, 0, 36 * sizeof *Ke);
  for (int q = 0; q < FE_NQ; ++q) {
    double N[6], g[12], det;
    if (elem_geom(en, ms->xb, fe_qp[q][0], fe_qp[q][1], N, g, &det)) continue;
    double w = fe_qp[q][2] * det;
    for (int a = 0; a < 6; ++a)
      for (int c = 0; c < 6; ++c) Ke[a * 6 + c] += (g[2 * a] * g[2 * c] + g[2 * a + 1] * g[2 * c + 1]) * w;
  }
}

/* The mesh motion's coupling K_mf of its free nodes to its fixed ones, element by element.
 * free_v [2 xn_free]: x then y by free index; node_v [2 n_nodes]: by node.
 * transpose 0: free_v -= K_mf (node_v - (xb - X)) at the fixed nodes (the increment from the base);
 * transpose 1: node_v -= K_mf^T free_v at the fixed nodes. */
static void motion_coupling(const mf_ms *ms, int transpose, double *free_v, double *node_v) {
  size_t nf = (size_t)ms->xn_free;
  for (int e = 0; e < ms->n_elem; ++e) {
    const int *en = ms->en + 6 * e;
    int any_f = 0, any_x = 0;
    for (int a = 0; a < 6; ++a) { any_f |= ms->xfmap[en[a]] >= 0; any_x |= ms->xfixed[en[a]] != 0; }
    if (!any_f || !any_x) continue;
    double Ke[36];
    motion_element(ms, e, Ke);
    for (int a = 0; a < 6; ++a) {
      int fa = ms->xfmap[en[a]];
      if (fa < 0) continue;
      for (int c = 0; c < 6; ++c) {
        int nc = en[c];
        if (ms->xfmap[nc] >= 0 || !ms->xfixed[nc]) continue;
        for (int d = 0; d < 2; ++d) {
          double k = Ke[a * 6 + c] * ms->xw[e];
          size_t i = (size_t)d * nf + (size_t)fa;
          int j = 2 * nc + d;
          if (transpose) node_v[j] -= k * free_v[i];
          else free_v[i] -= k * (node_v[j] - (ms->xb[j] - ms->X[j]));
        }
      }
    }
  }
}

int mf_ms_extend(mf_ms *ms, const char *fixed, double *u) {
  int err = 0, n = ms->n_nodes, ne = ms->n_elem;
  double *b = NULL;
  MF_CHECK(ms && fixed && u, MF_ERR_USAGE, "mf_ms_extend: NULL argument");
  if (!ms->xK) {
    ms->aref = (ms->box[2] - ms->box[0]) * (ms->box[3] - ms->box[1]) / ne;
    MF_MALLOC_GOTO(ms->xfmap, n, int);
    ms->xn_free = 0;
    for (int i = 0; i < n; ++i) ms->xfmap[i] = (fixed[i] || ms->side[i]) ? -1 : ms->xn_free++;
    MF_MALLOC_GOTO(ms->xfixed, n, char);
    memcpy(ms->xfixed, fixed, (size_t)n);
    MF_MALLOC_GOTO(ms->xb, 2 * n, double);
    memcpy(ms->xb, ms->X, (size_t)(2 * n) * sizeof(double));
    MF_MALLOC_GOTO(ms->xw, ne, double);
    if (ms->xn_free == 0) return 0;
    MF_CALL_GOTO(ms_build(ms, ms->xfmap, ms->xn_free, "mesh-motion Laplacian", &ms->xK));
    ms->xdirty = 1;
  } else {
    for (int i = 0; i < n; ++i)
      MF_CHECK(!fixed[i] == !ms->xfixed[i], MF_ERR_USAGE, "mf_ms_extend: the fixed set changed (node %d)", i + 1);
  }
  if (ms->xn_free == 0) return 0;
  if (ms->xdirty) MF_CALL_GOTO(motion_factor(ms));
  /* increments from the base: du = u - (xb - X) at the fixed nodes, 0 on the box */
  for (int i = 0; i < n; ++i)
    if (ms->side[i] && !fixed[i]) u[2 * i] = u[2 * i + 1] = 0.0;
  b = mf_calloc(2 * (size_t)ms->xn_free, sizeof *b);           /* two right-hand sides, x and y */
  MF_CHECK_GOTO(b != NULL, MF_ERR_MEMORY, "out of memory (mesh motion)");
  motion_coupling(ms, 0, b, u);
  MF_CALL_GOTO(mf_sparse_solve(ms->xK, 2, b, ms->xn_free));
  for (int i = 0; i < n; ++i)
    if (ms->xfmap[i] >= 0)
      for (int d = 0; d < 2; ++d)
        u[2 * i + d] = ms->xb[2 * i + d] - ms->X[2 * i + d] + b[(size_t)d * (size_t)ms->xn_free + (size_t)ms->xfmap[i]];
done:
  mf_free(b);
  return err;
}

int mf_ms_extend_adjoint(mf_ms *ms, double *f) {
  int err = 0, n;
  double *z = NULL;
  MF_CHECK(ms && f, MF_ERR_USAGE, "mf_ms_extend_adjoint: NULL argument");
  MF_CHECK(ms->xfixed != NULL, MF_ERR_USAGE, "mf_ms_extend_adjoint: no extension yet (mf_ms_extend first)");
  n = ms->n_nodes;
  if (ms->xn_free == 0) return 0;
  if (ms->xdirty) MF_CALL(motion_factor(ms));
  size_t nf = (size_t)ms->xn_free;
  z = mf_calloc(2 * nf, sizeof *z);
  MF_CHECK(z != NULL, MF_ERR_MEMORY, "out of memory (mesh-motion adjoint)");
  for (int i = 0; i < n; ++i)                                               /* z = K_mm^-1 f_m (K symmetric) */
    if (ms->xfmap[i] >= 0)
      for (int d = 0; d < 2; ++d) z[(size_t)d * nf + (size_t)ms->xfmap[i]] = f[2 * i + d];
  MF_CALL_GOTO(mf_sparse_solve(ms->xK, 2, z, ms->xn_free));
  motion_coupling(ms, 1, z, f);                                             /* f_s -= K_sm z: E = -K_mm^-1 K_ms */
done:
  mf_free(z);
  return err;
}

int mf_ms_solve(mf_ms *ms, const double *xy, const double *m, const double Ba[2]) {
  int n = ms->n_nodes, ne = ms->n_elem;
  MF_CHECK(ms && Ba && isfinite(Ba[0]) && isfinite(Ba[1]), MF_ERR_USAGE, "mf_ms_solve: bad arguments");
  /* Dirichlet on the sides most nearly parallel to Ba: left/right when |Ba_y| >= |Ba_x| */
  int mode = fabs(Ba[1]) >= fabs(Ba[0]) ? 0 : 1;
  if (ms->mode != mode) MF_CALL(ms_setup(ms, mode));
  double t0 = mf_clock_seconds();
  memcpy(ms->x, xy ? xy : ms->X, (size_t)(2 * n) * sizeof(double));
  ms->Ba[0] = Ba[0];
  ms->Ba[1] = Ba[1];
  ms->solved = 0;
  for (int i = 0; i < n; ++i) ms->A[i] = Ba[0] * ms->X[2 * i + 1] - Ba[1] * ms->X[2 * i];   /* uniform field on the box */
  mf_sparse_zero(ms->K);
  memset(ms->rhs, 0, (size_t)ms->n_free * sizeof(double));
  for (int e = 0; e < ne; ++e) {
    const int *en = ms->en + 6 * e;
    double Ke[36], fe[6];
    memset(Ke, 0, sizeof Ke);
    memset(fe, 0, sizeof fe);
    for (int q = 0; q < FE_NQ; ++q) {
      double N[6], g[12], det;
      if (elem_geom(en, ms->x, fe_qp[q][0], fe_qp[q][1], N, g, &det))
        MF_CHECK(0, MF_ERR_SOLVER,
                 "magnetostatics: element %d is inverted in the configuration (det J = %.3g mm^2 near (%.4g, %.4g) mm)",
                 e + 1, det * 1e6, 1e3 * ms->x[2 * en[0]], 1e3 * ms->x[2 * en[0] + 1]);
      double w = fe_qp[q][2] * det;
      const double *mq = m ? m + ((size_t)e * FE_NQ + (size_t)q) * 2 : NULL;
      for (int a = 0; a < 6; ++a) {
        for (int b = 0; b < 6; ++b) Ke[a * 6 + b] += (g[2 * a] * g[2 * b] + g[2 * a + 1] * g[2 * b + 1]) * w; /* grad N.grad N */
        if (mq) fe[a] += MF_MU0 * (mq[0] * g[2 * a + 1] - mq[1] * g[2 * a]) * w;                     /* mu0 (m x grad v) */
      }
    }
    for (int a = 0; a < 6; ++a) {
      int fa = ms->fmap[en[a]];
      if (fa < 0) continue;
      double r = fe[a];
      for (int b = 0; b < 6; ++b)
        if (ms->fmap[en[b]] < 0) r -= Ke[a * 6 + b] * ms->A[en[b]];                                 /* Dirichlet lift */
      ms->rhs[fa] += r;
    }
    mf_sparse_add_element(ms->K, e, Ke, 6);
  }
  /* natural condition on the sides the field crosses: - int v B_a . t ds, t = e_z x n */
  int nmask = mode == 0 ? (SIDE_B | SIDE_T) : (SIDE_L | SIDE_R);
  for (int k = 0; k < ms->n_bedge; ++k) {
    const bedge *b = &ms->be[k];
    if (!(b->side & nmask)) continue;
    double nrm[2] = {(b->side & SIDE_L) ? -1.0 : (b->side & SIDE_R) ? 1.0 : 0.0,
                     (b->side & SIDE_B) ? -1.0 : (b->side & SIDE_T) ? 1.0 : 0.0};
    double t[2] = {-nrm[1], nrm[0]};
    double Bt = Ba[0] * t[0] + Ba[1] * t[1];
    const double *p0 = ms->X + 2 * b->n[0], *p1 = ms->X + 2 * b->n[1];
    double len = hypot(p1[0] - p0[0], p1[1] - p0[1]);
    double wq[3] = {len / 6.0, len / 6.0, 2.0 * len / 3.0};                  /* int of the P2 edge functions */
    for (int j = 0; j < 3; ++j) {
      int f = ms->fmap[b->n[j]];
      if (f >= 0) ms->rhs[f] -= Bt * wq[j];
    }
  }
  double t1 = mf_clock_seconds();
  ms->st.t_assemble += t1 - t0;
  MF_CALL(ms_factor_spd(ms->K, MF_ERR_SOLVER, "magnetostatics: the matrix"));
  double t2 = mf_clock_seconds();
  ms->st.t_factor += t2 - t1;
  MF_CALL(mf_sparse_solve(ms->K, 1, ms->rhs, ms->n_free));       /* rhs := the free potentials */
  for (int i = 0; i < n; ++i)
    if (ms->fmap[i] >= 0) ms->A[i] = ms->rhs[ms->fmap[i]];
  ms->st.nnz_L = mf_sparse_nnz_L(ms->K);
  ms->st.t_solve += mf_clock_seconds() - t2;
  ms->st.solves++;
  ms->solved = 1;
  return 0;
}

const double *mf_ms_potential(const mf_ms *ms) { return ms->A; }
void mf_ms_get_stats(const mf_ms *ms, mf_ms_stats *s) { *s = ms->st; }

int mf_ms_field(const mf_ms *ms, int e, double xi, double eta, double B[2], double x[2]) {
  const int *en = ms->en + 6 * e;
  double N[6], g[12], det;
  B[0] = B[1] = 0.0;
  if (elem_geom(en, ms->x, xi, eta, N, g, &det)) return -1;
  if (x) x[0] = x[1] = 0.0;
  for (int a = 0; a < 6; ++a) {
    double A = ms->A[en[a]];
    B[0] += A * g[2 * a + 1];                                               /* B = (dA/dy, -dA/dx) */
    B[1] -= A * g[2 * a];
    if (x) { x[0] += N[a] * ms->x[2 * en[a]]; x[1] += N[a] * ms->x[2 * en[a] + 1]; }
  }
  return 0;
}

int mf_ms_locate(const mf_ms *ms, const double x[2], double *xi, double *eta) {
  for (int e = 0; e < ms->n_elem; ++e) {
    const int *en = ms->en + 6 * e;
    const double *p0 = ms->x + 2 * en[0], *p1 = ms->x + 2 * en[1], *p2 = ms->x + 2 * en[2];
    double a = p1[0] - p0[0], b = p2[0] - p0[0], c = p1[1] - p0[1], d = p2[1] - p0[1], det = a * d - b * c;
    if (det == 0.0) continue;
    double rx = x[0] - p0[0], ry = x[1] - p0[1];
    double s = (d * rx - b * ry) / det, t = (-c * rx + a * ry) / det, eps = 1e-12;
    if (s >= -eps && t >= -eps && s + t <= 1 + eps) { *xi = s; *eta = t; return e; }
  }
  return -1;
}

/* ---------------------------------------------------------------- Maxwell surface stress */

static int if_grow(mf_ms *ms, int need) {
  if (need <= ms->if_cap) return 0;
  int cap = need > 2 * ms->if_cap ? need : 2 * ms->if_cap;
  double *a = mf_realloc(ms->if_mid, (size_t)cap * 2 * sizeof(double));
  if (!a) return MF_ERR_MEMORY;
  ms->if_mid = a;
  a = mf_realloc(ms->if_n, (size_t)cap * 2 * sizeof(double));
  if (!a) return MF_ERR_MEMORY;
  ms->if_n = a;
  a = mf_realloc(ms->if_t, (size_t)cap * 2 * sizeof(double));
  if (!a) return MF_ERR_MEMORY;
  ms->if_t = a;
  ms->if_cap = cap;
  return 0;
}

int mf_ms_interface_forces(mf_ms *ms, const int *cls, double self, double *f) {
  MF_CHECK(ms && cls && f, MF_ERR_USAGE, "mf_ms_interface_forces: NULL argument");
  MF_CHECK(ms->solved, MF_ERR_USAGE, "mf_ms_interface_forces: no solved field");
  /* 3-point Gauss-Legendre on [0, 1] */
  static const double gs[3] = {0.11270166537925831, 0.5, 0.88729833462074169};
  static const double gw[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  ms->n_if = 0;
  for (int k = 0; k < ms->n_iedge; ++k) {
    const iedge *ie = &ms->ie[k];
    if (ie->e[1] < 0) continue;
    int c0 = cls[ie->e[0]], c1 = cls[ie->e[1]];
    if (c0 == c1) continue;
    int hi = c0 > c1 ? 0 : 1, lo = 1 - hi;    /* n points from the higher class (-) to the other (+) */
    int e_m = ie->e[hi];
    const int *enm = ms->en + 6 * e_m;
    int na = enm[ie->la[hi]], nb = enm[ie->lb[hi]], nm = enm[mid_slot(ie->la[hi], ie->lb[hi])];
    /* orient the edge so that the (-) element lies to its left: then n = (dy, -dx) / |dx| points out of it */
    int third = 3 - ie->la[hi] - ie->lb[hi];
    const double *pa = ms->x + 2 * na, *pb = ms->x + 2 * nb, *pc = ms->x + 2 * enm[third];
    double cr = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]);
    int flip = cr < 0;
    MF_CHECK(if_grow(ms, ms->n_if + 1) == 0, MF_ERR_MEMORY, "out of memory (interface tractions)");
    double tmid[2] = {0, 0}, nmid[2] = {0, 0}, xmid[2] = {0, 0};
    for (int g = 0; g < 3; ++g) {
      double s = gs[g];
      /* the point in both elements' local coordinates (corner la at s = 0, lb at s = 1) */
      double B[2][2], xg[2];
      for (int side = 0; side < 2; ++side) {
        int which = side == 0 ? hi : lo, e = ie->e[which];
        const double *ra = corner_ref[ie->la[which]], *rb = corner_ref[ie->lb[which]];
        double xi = (1 - s) * ra[0] + s * rb[0], eta = (1 - s) * ra[1] + s * rb[1];
        MF_CHECK(mf_ms_field(ms, e, xi, eta, B[side], side == 0 ? xg : NULL) == 0, MF_ERR_SOLVER,
                 "MSS: element %d is degenerate", e + 1);
      }
      /* tangent dx/ds along the (oriented) edge: quadratic edge a - m - b */
      double ds = flip ? -1.0 : 1.0;
      double dNa = 4 * s - 3, dNb = 4 * s - 1, dNm = 4 - 8 * s;               /* d/ds of the P2 edge functions */
      double tx = (dNa * pa[0] + dNb * pb[0] + dNm * ms->x[2 * nm]) * ds;
      double ty = (dNa * pa[1] + dNb * pb[1] + dNm * ms->x[2 * nm + 1]) * ds;
      double len = hypot(tx, ty);
      double nn[2] = {ty / len, -tx / len};                                  /* outward from the (-) side */
      double tt[2] = {-nn[1], nn[0]};
      double Bm[2] = {B[0][0], B[0][1]}, Bp[2] = {B[1][0], B[1][1]};
      double jump_t = (Bp[0] - Bm[0]) * tt[0] + (Bp[1] - Bm[1]) * tt[1];
      double K = jump_t / MF_MU0;                                            /* K = e_z [B_t] / mu0 */
      double Bav[2] = {0.5 * (Bm[0] + Bp[0]), 0.5 * (Bm[1] + Bp[1])};
      double Bu[2] = {ms->Ba[0] + self * (Bav[0] - ms->Ba[0]), ms->Ba[1] + self * (Bav[1] - ms->Ba[1])};
      double tr[2] = {-K * Bu[1], K * Bu[0]};                                /* t = K e_z x B */
      double Na = (1 - s) * (1 - 2 * s), Nb = s * (2 * s - 1), Nm = 4 * s * (1 - s);
      double w = gw[g] * len;
      int nodes[3] = {na, nb, nm};
      double Nv[3] = {Na, Nb, Nm};
      for (int j = 0; j < 3; ++j) {
        f[2 * nodes[j]] += Nv[j] * tr[0] * w;
        f[2 * nodes[j] + 1] += Nv[j] * tr[1] * w;
      }
      if (g == 1) {
        tmid[0] = tr[0]; tmid[1] = tr[1]; nmid[0] = nn[0]; nmid[1] = nn[1]; xmid[0] = xg[0]; xmid[1] = xg[1];
      }
    }
    ms->if_mid[2 * ms->n_if] = xmid[0]; ms->if_mid[2 * ms->n_if + 1] = xmid[1];
    ms->if_n[2 * ms->n_if] = nmid[0]; ms->if_n[2 * ms->n_if + 1] = nmid[1];
    ms->if_t[2 * ms->n_if] = tmid[0]; ms->if_t[2 * ms->n_if + 1] = tmid[1];
    ms->n_if++;
  }
  return 0;
}

int mf_ms_interface_tractions(const mf_ms *ms, const double **mid, const double **normal, const double **traction) {
  if (mid) *mid = ms->if_mid;
  if (normal) *normal = ms->if_n;
  if (traction) *traction = ms->if_t;
  return ms->n_if;
}

int mf_ms_maxwell_forces(const mf_ms *ms, const int *emask, double self, double *f) {
  MF_CHECK(ms && f, MF_ERR_USAGE, "mf_ms_maxwell_forces: NULL argument");
  MF_CHECK(ms->solved, MF_ERR_USAGE, "mf_ms_maxwell_forces: no solved field");
  const double *Ba = ms->Ba;
  for (int e = 0; e < ms->n_elem; ++e) {
    if (emask && !emask[e]) continue;
    const int *en = ms->en + 6 * e;
    for (int q = 0; q < FE_NQ; ++q) {
      double N[6], g[12], det, B[2] = {0, 0};
      MF_CHECK(elem_geom(en, ms->x, fe_qp[q][0], fe_qp[q][1], N, g, &det) == 0, MF_ERR_SOLVER,
               "MSS: element %d is inverted", e + 1);
      for (int a = 0; a < 6; ++a) { B[0] += ms->A[en[a]] * g[2 * a + 1]; B[1] -= ms->A[en[a]] * g[2 * a]; }
      double b[2] = {B[0] - Ba[0], B[1] - Ba[1]}, ab = Ba[0] * b[0] + Ba[1] * b[1], bb = b[0] * b[0] + b[1] * b[1];
      double S[4];                                                          /* sigma - sigma(B_a), times mu0 */
      S[0] = 2 * Ba[0] * b[0] - ab + self * (b[0] * b[0] - 0.5 * bb);        /* B_a (x) b + b (x) B_a - (B_a . b) I */
      S[1] = Ba[0] * b[1] + b[0] * Ba[1] + self * b[0] * b[1];               /*   + s (b (x) b - |b|^2 I / 2) */
      S[2] = S[1];
      S[3] = 2 * Ba[1] * b[1] - ab + self * (b[1] * b[1] - 0.5 * bb);
      double w = fe_qp[q][2] * det / MF_MU0;
      for (int a = 0; a < 6; ++a) {
        f[2 * en[a]] -= (S[0] * g[2 * a] + S[1] * g[2 * a + 1]) * w;         /* f_a = - int sigma grad N_a */
        f[2 * en[a] + 1] -= (S[2] * g[2 * a] + S[3] * g[2 * a + 1]) * w;
      }
    }
  }
  return 0;
}

/* ---------------------------------------------------------------- structured box meshes */

int mf_ms_box_mesh(const double *xs, int nx, const double *ys, int ny, const double magnet[4], mf_mesh **out) {
  int err = 0;
  MF_CHECK(xs && ys && out && nx >= 1 && ny >= 1 && (long)nx * ny < 20000000L, MF_ERR_USAGE, "mf_ms_box_mesh: bad arguments");
  int NX = 2 * nx + 1, NY = 2 * ny + 1, nn = NX * NY, ne = 2 * nx * ny;
  double *xy = NULL;
  int *type = NULL, *start = NULL, *node = NULL, *reg = NULL;
  MF_MALLOC_GOTO(xy, 2 * nn, double);
  MF_MALLOC_GOTO(type, ne, int);
  MF_MALLOC_GOTO(start, ne + 1, int);
  MF_MALLOC_GOTO(node, 6 * ne, int);
  MF_MALLOC_GOTO(reg, ne, int);
  for (int j = 0; j < NY; ++j)
    for (int i = 0; i < NX; ++i) {
      double x = (i % 2 == 0) ? xs[i / 2] : 0.5 * (xs[i / 2] + xs[i / 2 + 1]);
      double y = (j % 2 == 0) ? ys[j / 2] : 0.5 * (ys[j / 2] + ys[j / 2 + 1]);
      xy[2 * (j * NX + i)] = x;
      xy[2 * (j * NX + i) + 1] = y;
    }
#define ND(i, j) ((j) * NX + (i))
  int e = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      int I = 2 * i, J = 2 * j;
      int c00 = ND(I, J), c20 = ND(I + 2, J), c02 = ND(I, J + 2), c22 = ND(I + 2, J + 2);
      double cx = 0.5 * (xs[i] + xs[i + 1]), cy = 0.5 * (ys[j] + ys[j + 1]);
      int in = magnet && cx > magnet[0] && cx < magnet[2] && cy > magnet[1] && cy < magnet[3];
      int t[2][6];
      if ((i + j) % 2 == 0) {
        int a[6] = {c00, c20, c22, ND(I + 1, J), ND(I + 2, J + 1), ND(I + 1, J + 1)};
        int b[6] = {c00, c22, c02, ND(I + 1, J + 1), ND(I + 1, J + 2), ND(I, J + 1)};
        memcpy(t[0], a, sizeof a); memcpy(t[1], b, sizeof b);
      } else {
        int a[6] = {c00, c20, c02, ND(I + 1, J), ND(I + 1, J + 1), ND(I, J + 1)};
        int b[6] = {c20, c22, c02, ND(I + 2, J + 1), ND(I + 1, J + 2), ND(I + 1, J + 1)};
        memcpy(t[0], a, sizeof a); memcpy(t[1], b, sizeof b);
      }
      for (int k = 0; k < 2; ++k, ++e) {
        type[e] = MF_ELEM_TRI6;
        start[e] = 6 * e;
        memcpy(node + 6 * e, t[k], sizeof t[k]);
        reg[e] = in ? 1 : 0;
      }
    }
#undef ND
  start[ne] = 6 * ne;
  const char *rname[2] = {"air", "mae:1"};
  mf_mesh_data d;
  memset(&d, 0, sizeof d);
  d.n_nodes = nn; d.xy = xy;
  d.n_elements = ne; d.elem_type = type; d.elem_start = start; d.elem_node = node; d.elem_region = reg;
  d.n_regions = 2; d.region_name = rname;
  err = mf_mesh_create(&d, out);
done:
  mf_free(xy); mf_free(type); mf_free(start); mf_free(node); mf_free(reg);
  return err;
}
