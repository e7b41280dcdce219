/* gmsh, loaded on first use (private to pattern/).
 *
 * gmsh brings OpenCASCADE, FLTK and OpenGL: about 100 MB of shared libraries that every run
 * would map at start-up although only meshing needs them. magfold links none of it; the first
 * mesh loads libgmsh with dlopen and resolves the functions below. A run that never meshes
 * (the MEK, sheets, --version) then starts faster and fits in a smaller address space.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_GMSH_DL_H
#define MF_GMSH_DL_H

#include "mf_private.h"

#include <gmshc.h>

/* Every gmsh function magfold calls. */
#define MF_GMSH_FUNCTIONS(X)                                                                       \
  X(Initialize) X(Finalize) X(Free) X(OptionSetNumber) X(LoggerStart) X(LoggerStop)               \
  X(LoggerGetLastError) X(ModelAdd) X(ModelRemove) X(ModelGeoAddPoint) X(ModelGeoAddLine)         \
  X(ModelGeoAddCurveLoop) X(ModelGeoAddPlaneSurface) X(ModelGeoSynchronize)                        \
  X(ModelMeshSetRecombine) X(ModelMeshFieldAdd) X(ModelMeshFieldSetNumber)                         \
  X(ModelMeshFieldSetNumbers) X(ModelMeshFieldSetAsBackgroundMesh) X(ModelMeshGenerate)            \
  X(ModelMeshSetOrder) X(ModelMeshGetNodes) X(ModelMeshGetElements)                           \
  X(ModelMeshSetTransfiniteCurve) X(ModelMeshSetTransfiniteSurface)                               \
  X(ModelOccAddBox) X(ModelOccAddPoint) X(ModelOccAddLine) X(ModelOccAddCurveLoop)                   \
  X(ModelOccAddPlaneSurface) X(ModelOccFragment) X(ModelOccSynchronize) X(ModelGetEntities)                 \
  X(ModelGetBoundingBox) X(ModelGetAdjacencies) X(ModelMeshGetElementsByType) X(ModelOccAddSphere) X(ModelOccDilate) \
  X(ModelMeshOptimize)

/* The functions, with the exact types of gmshc.h. */
typedef struct {
#define MF_GMSH_MEMBER(name) __typeof__(gmsh##name) *name;
  MF_GMSH_FUNCTIONS(MF_GMSH_MEMBER)
#undef MF_GMSH_MEMBER
} mf_gmsh_api;

/* Load gmsh once (later calls return the same table). On failure (library missing, out of
 * address space) returns MF_ERR_MEMORY or MF_ERR_INTERNAL with the loader's message set.
 * The table is the library's, valid until exit. */
int mf_gmsh_load(const mf_gmsh_api **api);

/* gmsh's last error message (or "(no message)") copied into buf [n]; returns buf. */
const char *mf_gmsh_last_error(const mf_gmsh_api *api, char *buf, size_t n);

/* The nodes of gmsh's current mesh: *tags [*ntags] and *coord [*ncoord = 3 *ntags] (gmsh's,
 * released with api->Free), and *node_of [*max_tag + 1] the index of each tag (-1: no node;
 * mf_free). who: the mesher, for messages. 0 or an error code. */
int mf_gmsh_nodes(const mf_gmsh_api *api, const char *who, size_t **tags, size_t *ntags, double **coord, size_t *ncoord,
                  int **node_of, size_t *max_tag);

/* Append the elements of gmsh type `type' (npe nodes each) in the entity `tag' to *nodes
 * [npe per element, indices through node_of] and *vals [one `value' per element], *n of them
 * held in arrays of *cap elements (grown by mf_realloc). 0 or an error code. */
int mf_gmsh_collect(const mf_gmsh_api *api, const char *who, const int *node_of, size_t max_tag, int type, int npe,
                    int tag, int value, int **nodes, int **vals, int *n, int *cap);

#endif
