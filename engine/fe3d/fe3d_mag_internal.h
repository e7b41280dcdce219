/* 3D magnetostatics (mf_fe3d_mag.h): the solver's insides, private to the library and its
 * white-box tests (the coupling to the 3D mechanics will read them).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_FE3D_MAG_INTERNAL_H
#define MF_FE3D_MAG_INTERNAL_H

#include "mf_private.h"

#include "fe3d_internal.h"
#include "mf_fe3d_mag.h"

struct mf_fe3d_mag {
  int n_nodes, n_elem;
  mf_fe3d_mag_bc bc;
  double *X;                   /* [3 n] reference positions (m) */
  double *x;                   /* [3 n] configuration of the last solve (m) */
  int *en;                     /* [10 ne] gmsh's TET10 order */
  double box[6];               /* x0 y0 z0 x1 y1 z1 (m): the bounding box of the nodes */
  int n_free;
  int *fmap;                   /* [n] free index, -1 on the box */
  double *phi;                 /* [n] A */
  double *rhs;                 /* [n_free] */
  double *m;                   /* [3 ne nq] A/m: the magnetization of the last solve */
  double *mel;                 /* [3 ne] A/m: its element means */
  double Ba[3];                /* T */
  double moment[3], centre[3]; /* A m^2, m: the magnets' total moment and centre (last solve) */
  double q[FE3D_NQ][4];        /* the element rule */
  mf_sparse *K;                /* the Laplacian on the free nodes (element e: its 10 nodes) */
  int solved;
  mf_fe3d_mag_stats st;
  /* mesh motion (fe3d_mag_motion.c; NULL until the first extension) */
  char *xfixed;                /* [n] the structure's nodes (prescribed) */
  int *xfmap;                  /* [n] moving index, -1 fixed or on the box */
  int xn_free, xdirty;
  double *xb;                  /* [3 n] the base geometry of the motion (m) */
  double *xw;                  /* [ne] the stiffening weights */
  double vref;                 /* m^3: the mean element volume of the box */
  mf_sparse *xK;               /* the weighted Laplacian on the moving nodes */
};

/** The scalar P2 system's pattern on the nodes with fmap[i] >= 0 (nf of them) and its symbolic
 *  analysis (one per call, counted in the statistics); name for the messages. */
int fe3d_mag_pattern(mf_fe3d_mag *ms, const int *fmap, int nf, const char *name, mf_sparse **out);

#endif
