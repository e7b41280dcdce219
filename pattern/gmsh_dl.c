/* gmsh loaded on first use: see gmsh_dl.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "gmsh_dl.h"
#include "mf_core.h"

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>

#ifndef MF_GMSH_SONAME
#define MF_GMSH_SONAME "libgmsh.so"
#endif

static mf_gmsh_api api_;
static int loaded_;

int mf_gmsh_load(const mf_gmsh_api **api) {
  if (loaded_) { *api = &api_; return 0; }
  void *h = dlopen(MF_GMSH_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char *why = dlerror();
    int out_of_memory = why && (strstr(why, "map segment") || strstr(why, "memory"));
    MF_FAIL(out_of_memory ? MF_ERR_MEMORY : MF_ERR_INTERNAL, "meshing needs gmsh (%s), which could not be loaded: %s",
            MF_GMSH_SONAME, why ? why : "(no reason given)");
  }
  /* dlsym returns void *; POSIX guarantees it converts to a function pointer */
#define MF_GMSH_RESOLVE(name)                                                                          \
  {                                                                                                    \
    void *f = dlsym(h, "gmsh" #name);                                                                  \
    MF_CHECK(f, MF_ERR_INTERNAL,                                                                       \
             "%s has no function gmsh" #name " (a gmsh older than the one magfold was built with?)",   \
             MF_GMSH_SONAME);                                                                          \
    memcpy(&api_.name, &f, sizeof f);                                                                  \
  }
  MF_GMSH_FUNCTIONS(MF_GMSH_RESOLVE)
#undef MF_GMSH_RESOLVE
  loaded_ = 1;
  *api = &api_;
  return 0;
}

const char *mf_gmsh_last_error(const mf_gmsh_api *api, char *buf, size_t n) {
  char *msg = NULL;
  int ierr = 0;
  api->LoggerGetLastError(&msg, &ierr);
  snprintf(buf, n, "%s", msg && *msg ? msg : "(no message)");
  if (msg) api->Free(msg);
  return buf;
}

#define DL_OK(call)                                                                                       \
  do {                                                                                                    \
    int ierr_ = 0;                                                                                        \
    call;                                                                                                 \
    if (ierr_) {                                                                                          \
      char why_[1024];                                                                                    \
      MF_FAIL_GOTO(MF_ERR_INTERNAL, "%s: gmsh failed in %.60s: %s", who, #call, mf_gmsh_last_error(api, why_, sizeof why_)); \
    }                                                                                                     \
  } while (0)

int mf_gmsh_nodes(const mf_gmsh_api *api, const char *who, size_t **tags, size_t *ntags, double **coord, size_t *ncoord,
                  int **node_of, size_t *max_tag) {
  int err = 0;
  double *pc = NULL;
  size_t npc = 0;
  DL_OK(api->ModelMeshGetNodes(tags, ntags, coord, ncoord, &pc, &npc, -1, -1, 0, 0, &ierr_));
  if (pc) api->Free(pc);
  *max_tag = 0;
  for (size_t k = 0; k < *ntags; ++k) *max_tag = (*tags)[k] > *max_tag ? (*tags)[k] : *max_tag;
  MF_MALLOC_GOTO(*node_of, *max_tag + 1, int);
  for (size_t k = 0; k <= *max_tag; ++k) (*node_of)[k] = -1;
  for (size_t k = 0; k < *ntags; ++k) (*node_of)[(*tags)[k]] = (int)k;
done:
  return err;
}

/* grow (*nodes, *vals) to hold `need' elements */
static int collect_grow(const char *who, int npe, int need, int **nodes, int **vals, int *cap) {
  if (need <= *cap) return 0;
  int nc = 2 * need + 64;
  int *a = (int *)mf_realloc(*nodes, (size_t)nc * (size_t)npe * sizeof(int));
  MF_CHECK(a != NULL, MF_ERR_MEMORY, "%s: out of memory", who);
  *nodes = a;
  int *b = (int *)mf_realloc(*vals, (size_t)nc * sizeof(int));
  MF_CHECK(b != NULL, MF_ERR_MEMORY, "%s: out of memory", who);
  *vals = b;
  *cap = nc;
  return 0;
}

int mf_gmsh_collect(const mf_gmsh_api *api, const char *who, const int *node_of, size_t max_tag, int type, int npe,
                    int tag, int value, int **nodes, int **vals, int *n, int *cap) {
  int err = 0;
  size_t *et = NULL, net = 0, *nt = NULL, nnt = 0;
  DL_OK(api->ModelMeshGetElementsByType(type, &et, &net, &nt, &nnt, tag, 0, 1, &ierr_));
  int add = (int)net;
  MF_CALL_GOTO(collect_grow(who, npe, *n + add, nodes, vals, cap));
  for (int e = 0; e < add; ++e) {
    for (int k = 0; k < npe; ++k) {
      size_t t = nt[(size_t)e * (size_t)npe + (size_t)k];
      MF_CHECK_GOTO(t <= max_tag && node_of[t] >= 0, MF_ERR_INTERNAL, "%s: gmsh element with unknown node %zu", who, t);
      (*nodes)[(size_t)(*n + e) * (size_t)npe + (size_t)k] = node_of[t];
    }
    (*vals)[*n + e] = value;
  }
  *n += add;
done:
  if (et) api->Free(et);
  if (nt) api->Free(nt);
  return err;
}
