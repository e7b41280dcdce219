/* Meshing in a child process (mesh_internal.h, mf_mesh_isolated).
 *
 * gmsh cannot be made safe against allocation failure from outside: its 2D meshing runs in
 * an OpenMP parallel region, out of which a std::bad_alloc cannot propagate (the C API's
 * catch never sees it: the runtime calls std::terminate, SIGABRT), and after a failure its
 * model can be left half-built so that the next call crashes (GFace::deleteMesh, SIGSEGV).
 * So the gmsh part of mf_mesh_build runs in a forked child that inherits the pattern, the
 * partition and the limits; it sends the mesh (or its error) back through a pipe, and its
 * progress as it goes. A child that dies without sending is an error of the parent, never a
 * crash: out of memory when a memory limit binds, internal otherwise. The parent never maps
 * gmsh, so what runs after meshing (an FE sweep) has gmsh's ~120 MB of address space too.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _GNU_SOURCE /* prctl, strsignal */
#include "mesh_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

enum { REC_PROGRESS = 'P', REC_ERROR = 'E', REC_MESH = 'M', REC_MESH3 = '3' };

/* ---------------------------------------------------------------- writing (the child) */

static int put(int fd, const void *buf, size_t n) {
  const char *p = (const char *)buf;
  while (n > 0) {
    ssize_t k = write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return -1;
    p += k;
    n -= (size_t)k;
  }
  return 0;
}

static int put_int(int fd, int v) { return put(fd, &v, sizeof v); }

static int put_str(int fd, const char *s) {
  int n = s ? (int)strlen(s) : 0;
  return put_int(fd, n) || put(fd, s, (size_t)n);
}

static int put_names(int fd, char *const *names, int n) {
  for (int i = 0; i < n; ++i)
    if (put_str(fd, names[i])) return -1;
  return 0;
}

/* the mesh as counts, arrays and names, in struct mf_mesh's order */
static int put_mesh(int fd, const mf_mesh *m, const mf_mesh_info *info) {
  size_t nn = (size_t)m->n_nodes, ne = (size_t)m->n_elements, ned = (size_t)m->n_edges;
  size_t nen = (size_t)m->elem_start[ne];
  int has_piece = m->elem_piece != NULL;
  return put_int(fd, REC_MESH) || put(fd, info, sizeof *info) || put_int(fd, m->n_nodes) ||
         put(fd, m->xy, 2 * nn * sizeof *m->xy) || put_int(fd, m->n_elements) ||
         put(fd, m->elem_type, ne * sizeof(int)) || put(fd, m->elem_start, (ne + 1) * sizeof(int)) ||
         put(fd, m->elem_node, nen * sizeof(int)) || put(fd, m->elem_region, ne * sizeof(int)) ||
         put_int(fd, has_piece) || (has_piece && put(fd, m->elem_piece, ne * sizeof(int))) ||
         put_int(fd, m->n_regions) || put_names(fd, m->region_name, m->n_regions) || put_int(fd, m->n_pieces) ||
         put_names(fd, m->piece_name, m->n_pieces) || put_int(fd, m->n_edges) ||
         put(fd, m->edge_node, 3 * ned * sizeof(int)) || put(fd, m->edge_group, ned * sizeof(int)) ||
         put_int(fd, m->n_groups) || put_names(fd, m->group_name, m->n_groups);
}

/* the 3D mesh as counts, arrays and names, in struct mf_mesh3d's order */
static int put_mesh3(int fd, const mf_mesh3d *m, const mf_mesh3d_info *info) {
  size_t nn = (size_t)m->n_nodes, ne = (size_t)m->n_elements, nf = (size_t)m->n_faces;
  return put_int(fd, REC_MESH3) || put(fd, info, sizeof *info) || put_int(fd, m->type) || put_int(fd, m->npe) ||
         put_int(fd, m->npf) || put_int(fd, m->n_nodes) || put(fd, m->xyz, 3 * nn * sizeof *m->xyz) ||
         put_int(fd, m->n_elements) || put(fd, m->elem_node, (size_t)m->npe * ne * sizeof(int)) ||
         put(fd, m->elem_region, ne * sizeof(int)) || put_int(fd, m->n_regions) ||
         put_names(fd, m->region_name, m->n_regions) || put_int(fd, m->n_faces) ||
         put(fd, m->face_node, (size_t)m->npf * nf * sizeof(int)) || put(fd, m->face_group, nf * sizeof(int)) ||
         put_int(fd, m->n_groups) || put_names(fd, m->group_name, m->n_groups);
}

static int put_error(int fd, int err) {
  const mf_error *e = mf_error_last();
  return put_int(fd, REC_ERROR) || put_int(fd, err) || put_int(fd, e->line) || put_str(fd, e->file) ||
         put_str(fd, e->func) || put_str(fd, e->msg);
}

/* the child's progress callback: a record to the parent */
static int child_progress(void *ctx, int pass, int max_passes) {
  int fd = *(const int *)ctx;
  return put_int(fd, REC_PROGRESS) || put_int(fd, pass) || put_int(fd, max_passes) ? 1 : 0;
}

/* In the child: default signal dispositions (the parent's handlers clean the parent's files),
 * die with the parent, gmsh's and the C++ runtime's last words to /dev/null. */
static void child_setup(void) {
  static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
  for (size_t i = 0; i < sizeof sigs / sizeof *sigs; ++i) signal(sigs[i], SIG_DFL);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() == 1) _exit(1);
  int null = open("/dev/null", O_WRONLY);
  if (null >= 0) { dup2(null, 1); dup2(null, 2); close(null); }
}

/* run, send, leave without running the parent's exit handlers */
static void child_main(int fd, const mf_isolated_job *job) {
  child_setup();
  int pfd = fd;
  if (job->progress && *job->progress) {
    *job->progress = child_progress;
    *job->progress_ctx = &pfd;
  }
  mf_mesh *m = NULL;
  mf_mesh_info info;
  memset(&info, 0, sizeof info);
  int err = job->run(job->arg, &m, &info);
  int bad = err ? put_error(fd, err) : put_mesh(fd, m, &info);
  _exit(bad ? 1 : 0);
}

/* the child of a 3D job */
static void child_main3(int fd, const mf_isolated_job3 *job) {
  child_setup();
  mf_mesh3d *m = NULL;
  mf_mesh3d_info info;
  memset(&info, 0, sizeof info);
  int err = job->run(job->arg, &m, &info);
  int bad = err ? put_error(fd, err) : put_mesh3(fd, m, &info);
  _exit(bad ? 1 : 0);
}

/* ---------------------------------------------------------------- reading (the parent) */

static int get(int fd, void *buf, size_t n) {
  char *p = (char *)buf;
  while (n > 0) {
    ssize_t k = read(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return -1;
    p += k;
    n -= (size_t)k;
  }
  return 0;
}

static int get_int(int fd, int *v) { return get(fd, v, sizeof *v); }

/* a count in [0, max] */
static int get_count(int fd, int *v, int max) { return get_int(fd, v) || *v < 0 || *v > max ? -1 : 0; }

static int get_str(int fd, char *buf, size_t nbuf) {
  int n;
  if (get_count(fd, &n, (int)nbuf - 1) || get(fd, buf, (size_t)n)) return -1;
  buf[n] = '\0';
  return 0;
}

/* n names into names [n] (mf_malloc'd strings) */
static int get_names(int fd, char ***names, int n) {
  char buf[256];
  *names = (char **)mf_calloc((size_t)n + 1, sizeof **names);
  if (!*names) return MF_ERR_MEMORY;
  for (int i = 0; i < n; ++i) {
    if (get_str(fd, buf, sizeof buf)) return -1;
    if (!((*names)[i] = mf_strdup(buf))) return MF_ERR_MEMORY;
  }
  return 0;
}

/* read n items of size sz into a new array; -1 short read, MF_ERR_MEMORY */
static int get_array(int fd, void **out, size_t n, size_t sz) {
  *out = mf_malloc(n * sz);
  if (!*out) return MF_ERR_MEMORY;
  return get(fd, *out, n * sz);
}

#define COUNT_MAX 0x3fffffff

/* the mesh record after its tag, into m's fields: 0, -1 (the child stopped), MF_ERR_MEMORY */
static int get_mesh_fields(int fd, mf_mesh *m, mf_mesh_info *info) {
  int rc, has_piece;
  if (get(fd, info, sizeof *info) || get_count(fd, &m->n_nodes, COUNT_MAX)) return -1;
  if ((rc = get_array(fd, (void **)&m->xy, 2 * (size_t)m->n_nodes, sizeof *m->xy))) return rc;
  if (get_count(fd, &m->n_elements, COUNT_MAX)) return -1;
  size_t ne = (size_t)m->n_elements;
  if ((rc = get_array(fd, (void **)&m->elem_type, ne, sizeof(int))) ||
      (rc = get_array(fd, (void **)&m->elem_start, ne + 1, sizeof(int))))
    return rc;
  if (m->elem_start[0] != 0 || m->elem_start[ne] < 0) return -1;
  if ((rc = get_array(fd, (void **)&m->elem_node, (size_t)m->elem_start[ne], sizeof(int))) ||
      (rc = get_array(fd, (void **)&m->elem_region, ne, sizeof(int))))
    return rc;
  if (get_int(fd, &has_piece)) return -1;
  if (has_piece && (rc = get_array(fd, (void **)&m->elem_piece, ne, sizeof(int)))) return rc;
  if (get_count(fd, &m->n_regions, COUNT_MAX) || (rc = get_names(fd, &m->region_name, m->n_regions))) return rc ? rc : -1;
  if (get_count(fd, &m->n_pieces, COUNT_MAX) || (rc = get_names(fd, &m->piece_name, m->n_pieces))) return rc ? rc : -1;
  if (get_count(fd, &m->n_edges, COUNT_MAX)) return -1;
  if ((rc = get_array(fd, (void **)&m->edge_node, 3 * (size_t)m->n_edges, sizeof(int))) ||
      (rc = get_array(fd, (void **)&m->edge_group, (size_t)m->n_edges, sizeof(int))))
    return rc;
  if (get_count(fd, &m->n_groups, COUNT_MAX) || (rc = get_names(fd, &m->group_name, m->n_groups))) return rc ? rc : -1;
  return 0;
}

/* the 3D mesh record after its tag: 0, -1 (the child stopped or sent nonsense), MF_ERR_MEMORY */
static int get_mesh3_fields(int fd, mf_mesh3d *m, mf_mesh3d_info *info) {
  int rc;
  if (get(fd, info, sizeof *info) || get_int(fd, &m->type) || get_count(fd, &m->npe, 18) || get_count(fd, &m->npf, 9) ||
      get_count(fd, &m->n_nodes, COUNT_MAX))
    return -1;
  if ((rc = get_array(fd, (void **)&m->xyz, 3 * (size_t)m->n_nodes, sizeof *m->xyz))) return rc;
  if (get_count(fd, &m->n_elements, COUNT_MAX)) return -1;
  size_t ne = (size_t)m->n_elements;
  if ((rc = get_array(fd, (void **)&m->elem_node, (size_t)m->npe * ne, sizeof(int))) ||
      (rc = get_array(fd, (void **)&m->elem_region, ne, sizeof(int))))
    return rc;
  if (get_count(fd, &m->n_regions, COUNT_MAX) || (rc = get_names(fd, &m->region_name, m->n_regions))) return rc ? rc : -1;
  if (get_count(fd, &m->n_faces, COUNT_MAX)) return -1;
  if ((rc = get_array(fd, (void **)&m->face_node, (size_t)m->npf * (size_t)m->n_faces, sizeof(int))) ||
      (rc = get_array(fd, (void **)&m->face_group, (size_t)m->n_faces, sizeof(int))))
    return rc;
  if (get_count(fd, &m->n_groups, COUNT_MAX) || (rc = get_names(fd, &m->group_name, m->n_groups))) return rc ? rc : -1;
  return 0;
}

/* the child's error record after its tag: its code, with its message set here */
static int get_error(int fd) {
  static char file[256], func[128];
  char msg[1024];
  int code, line;
  if (get_int(fd, &code) || get_int(fd, &line) || get_str(fd, file, sizeof file) || get_str(fd, func, sizeof func) ||
      get_str(fd, msg, sizeof msg) || code >= 0)
    return -1;
  return mf_error_set(code, file, line, func, "%s", msg);
}

/* Read the child's records: progress to the job's callback, then the mesh (0) or the
 * child's error (its code); -1 when the child stopped before either. */
static int read_records(int fd, int (*progress)(void *, int, int), void *pctx, mf_mesh **out, mf_mesh_info *info,
                        mf_mesh3d **out3, mf_mesh3d_info *info3) {
  int tag;
  for (;;) {
    if (get_int(fd, &tag)) return -1;
    if (tag == REC_PROGRESS) {
      int pass, max;
      if (get_int(fd, &pass) || get_int(fd, &max)) return -1;
      if (progress) progress(pctx, pass, max);
      continue;
    }
    if (tag == REC_ERROR) return get_error(fd);
    if (tag == REC_MESH3 && out3) {
      mf_mesh3d *m3 = (mf_mesh3d *)mf_calloc(1, sizeof *m3);
      if (!m3) return mf_error_set(MF_ERR_MEMORY, __FILE__, __LINE__, __func__, "out of memory reading the mesh");
      mf_mesh3d_info got3;
      int rc3 = get_mesh3_fields(fd, m3, &got3);
      if (rc3 == 0) {   /* a checked copy: nothing the child sent is trusted unchecked */
        mf_mesh3d_data d;
        mf_mesh3d_view(m3, &d);
        rc3 = mf_mesh3d_create(&d, out3) ? -1 : 0;
      }
      mf_mesh3d_destroy(&m3);
      if (rc3) {
        if (rc3 == MF_ERR_MEMORY) return mf_error_set(rc3, __FILE__, __LINE__, __func__, "out of memory reading the mesh");
        return -1;
      }
      if (info3) *info3 = got3;
      return 0;
    }
    if (tag != REC_MESH || !out) return -1;
    mf_mesh *m = (mf_mesh *)mf_calloc(1, sizeof *m);
    if (!m) return mf_error_set(MF_ERR_MEMORY, __FILE__, __LINE__, __func__, "out of memory reading the mesh");
    mf_mesh_info got;
    int rc = get_mesh_fields(fd, m, &got);
    if (rc) {
      mf_mesh_destroy(&m);
      if (rc == MF_ERR_MEMORY) return mf_error_set(rc, __FILE__, __LINE__, __func__, "out of memory reading the mesh");
      return -1;
    }
    if (info) *info = got;
    *out = m;
    return 0;
  }
}

/* The error of a child that stopped before sending its mesh or its error. */
static int child_died(int status, const char *what) {
  const char *which;
  double room = mf_memory_headroom(&which);
  int limited = isfinite(room);
  char how[96];
  if (WIFSIGNALED(status))
    snprintf(how, sizeof how, "died of signal %d (%s)", WTERMSIG(status), strsignal(WTERMSIG(status)));
  else snprintf(how, sizeof how, "stopped with status %d", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  if (limited)
    MF_FAIL(MF_ERR_MEMORY, "%s: gmsh %s while meshing, with %.0f MB left by %s: an allocation inside gmsh failed; "
            "lower --dof-density", what, how, room / 1e6, which);
  MF_FAIL(MF_ERR_INTERNAL, "%s: gmsh %s while meshing", what, how);
}

/* The child forked and its records read: a 2D job (job) or a 3D one (job3). */
static int isolated(const mf_isolated_job *job, const mf_isolated_job3 *job3, const char *what, mf_mesh **out,
                    mf_mesh_info *info, mf_mesh3d **out3, mf_mesh3d_info *info3) {
  int fds[2], status = 0, err = 0;
  int (*progress)(void *, int, int) = job && job->progress ? *job->progress : NULL;
  void *pctx = job && job->progress_ctx ? *job->progress_ctx : NULL;
  MF_CHECK(pipe(fds) == 0, errno == EMFILE || errno == ENFILE ? MF_ERR_IO : MF_ERR_MEMORY,
           "%s: no pipe to the meshing process: %s", what, strerror(errno));
  fflush(NULL);                                         /* nothing buffered twice */
  pid_t pid = fork();
  if (pid < 0) {
    int e = errno;
    close(fds[0]);
    close(fds[1]);
    MF_FAIL(e == ENOMEM || e == EAGAIN ? MF_ERR_MEMORY : MF_ERR_INTERNAL, "%s: no process to mesh in: %s", what,
            strerror(e));
  }
  if (pid == 0) {
    close(fds[0]);
    if (job) child_main(fds[1], job);
    child_main3(fds[1], job3);
  }
  close(fds[1]);
  int rc = read_records(fds[0], progress, pctx, out, info, out3, info3);
  close(fds[0]);
  if (rc != 0) kill(pid, SIGKILL);                      /* a child that cannot be heard stops */
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (rc == -1) err = child_died(status, what);
  else err = rc;
  return err;
}

int mf_mesh_isolated(const mf_isolated_job *job, const char *what, mf_mesh **out, mf_mesh_info *info) {
  *out = NULL;
  int err = isolated(job, NULL, what, out, info, NULL, NULL);
  if (err) mf_mesh_destroy(out);
  return err;
}

int mf_mesh3d_isolated(const mf_isolated_job3 *job, const char *what, mf_mesh3d **out, mf_mesh3d_info *info) {
  *out = NULL;
  int err = isolated(NULL, job, what, NULL, NULL, out, info);
  if (err) mf_mesh3d_destroy(out);
  return err;
}
