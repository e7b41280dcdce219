/* magfold meshes: the insides of mf_mesh (module-private to pattern/).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_MESH_INTERNAL_H
#define MF_MESH_INTERNAL_H

#include "mf_private.h"

#include "mf_mesh.h"

struct mf_mesh {
  int n_nodes;
  double *xy;          /* [2 n_nodes] m */
  int n_elements;
  int *elem_type;      /* mf_elem_type */
  int *elem_start;     /* [n_elements + 1] */
  int *elem_node;
  int *elem_region;
  int *elem_piece;     /* -1 = none */
  int n_regions;
  char **region_name;
  int n_pieces;
  char **piece_name;
  int n_edges;
  int *edge_node;      /* [3 n_edges], -1 for no midpoint */
  int *edge_group;
  int n_groups;
  char **group_name;
};

#endif
