/* magfold geometry kernel over CGAL: exact planar arrangements of labelled polygons and
 * segments (see mf_geom.h). The only C++ translation unit of the library: every entry
 * point is extern "C", catches every exception and turns it into an error code.
 *
 * Internals live in std containers (and CGAL's own allocations); the handle and every
 * array handed to C go through the mf_malloc hook.
 *
 * Copyright (C) 2026 the magfold developers. SPDX-License-Identifier: GPL-3.0-or-later */
#include "mf_geom.h"

#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace {

typedef CGAL::Exact_predicates_exact_constructions_kernel K;
typedef K::Point_2 Point;
typedef CGAL::Arr_segment_traits_2<K> Seg_traits;
typedef CGAL::Arr_consolidated_curve_data_traits_2<Seg_traits, int> Traits;
typedef Traits::Curve_2 Curve;
typedef CGAL::Arrangement_2<Traits> Arr;

/* A failure with a code and a message, thrown inside the shim and caught at its edge. */
struct Geom_error : std::runtime_error {
  int code;
  Geom_error(int c, const std::string &m) : std::runtime_error(m), code(c) {}
};

struct Poly {
  std::vector<double> xy; /* CCW after add */
  int label;
  std::string what;
  int first_curve;        /* curve id of edge 0; edge k is first_curve + k */
};

struct Input_curve {
  int polygon;            /* -1 for a segment */
  int label;
  std::string what;
};

struct Seg {
  double xy[4];
  int curve;
};

}  // namespace

struct mf_geom {
  double snap;
  std::vector<Poly> polys;
  std::vector<Seg> segs;
  std::vector<Input_curve> curves;
};

namespace {

double signed_area(const std::vector<double> &xy) {
  size_t n = xy.size() / 2;
  double a = 0;
  for (size_t i = 0; i < n; ++i) {
    size_t j = (i + 1) % n;
    a += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
  }
  return 0.5 * a;
}

/* Snapped input: one vertex table shared by every curve, each input curve a chain of
 * vertex ids (a polygon edge split where other vertices lie on it within the tolerance). */
/* a key of two 64-bit words (exact coordinates, or a grid cell) */
struct Key2 {
  long long a, b;
  bool operator==(const Key2 &o) const { return a == o.a && b == o.b; }
};
struct Key2_hash {
  size_t operator()(const Key2 &k) const {
    unsigned long long h = (unsigned long long)k.a * 0x9E3779B97F4A7C15ull ^ ((unsigned long long)k.b + 0x632BE59BD9B4E019ull);
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    return (size_t)(h ^ (h >> 29));
  }
};
Key2 bits_of(double x, double y) {
  Key2 k;
  x += 0.0; /* -0 and 0 are one point */
  y += 0.0;
  std::memcpy(&k.a, &x, sizeof x);
  std::memcpy(&k.b, &y, sizeof y);
  return k;
}

struct Snapped {
  std::vector<double> v;                 /* 2 per vertex */
  std::vector<std::vector<int>> chain;   /* per input curve: vertex ids from start to end */
  std::vector<double> rx, ry;            /* cluster values of x and y */
  std::unordered_map<Key2, int, Key2_hash> at; /* vertex of each exact (snapped) point */
};

/* Snap each coordinate to a cluster value: values within tol of a cluster's first
 * (smallest) value take that value, so points that differ by rounding coincide exactly. */
std::vector<double> cluster_values(std::vector<double> v, double tol) {
  std::sort(v.begin(), v.end());
  std::vector<double> rep;
  for (double x : v)
    if (rep.empty() || x - rep.back() > tol) rep.push_back(x);
  return rep;
}

double snap_value(const std::vector<double> &rep, double x, double tol) {
  auto it = std::upper_bound(rep.begin(), rep.end(), x);
  if (it != rep.begin() && x - *(it - 1) <= tol) return *(it - 1);
  return x;
}

int snap_vertex(Snapped &s, double x, double y, double tol) {
  x = snap_value(s.rx, x, tol);
  y = snap_value(s.ry, y, tol);
  size_t n = s.v.size() / 2;
  auto hit = s.at.emplace(bits_of(x, y), (int)n);
  if (!hit.second) return hit.first->second;
  s.v.push_back(x);
  s.v.push_back(y);
  return (int)n;
}

/* Distance of vertex p from segment a-b and the projection parameter t in (0, 1). */
double seg_dist(const double *p, const double *a, const double *b, double *t) {
  double ex = b[0] - a[0], ey = b[1] - a[1], l2 = ex * ex + ey * ey;
  if (l2 == 0) { *t = 0; return std::hypot(p[0] - a[0], p[1] - a[1]); }
  double u = ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / l2;
  *t = u;
  double qx = a[0] + u * ex - p[0], qy = a[1] + u * ey - p[1];
  return std::hypot(qx, qy);
}

Snapped snap_input(const mf_geom &g) {
  Snapped s;
  s.chain.resize(g.curves.size());
  double tol = g.snap;
  {
    std::vector<double> xs, ys;
    for (const Poly &p : g.polys)
      for (size_t i = 0; i < p.xy.size() / 2; ++i) { xs.push_back(p.xy[2 * i]); ys.push_back(p.xy[2 * i + 1]); }
    for (const Seg &sg : g.segs) { xs.push_back(sg.xy[0]); xs.push_back(sg.xy[2]); ys.push_back(sg.xy[1]); ys.push_back(sg.xy[3]); }
    s.rx = cluster_values(xs, tol);
    s.ry = cluster_values(ys, tol);
  }
  for (const Poly &p : g.polys) {
    size_t n = p.xy.size() / 2;
    std::vector<int> ids(n);
    for (size_t i = 0; i < n; ++i) ids[i] = snap_vertex(s, p.xy[2 * i], p.xy[2 * i + 1], tol);
    for (size_t k = 0; k < n; ++k) s.chain[(size_t)p.first_curve + k] = {ids[k], ids[(k + 1) % n]};
  }
  for (const Seg &sg : g.segs)
    s.chain[(size_t)sg.curve] = {snap_vertex(s, sg.xy[0], sg.xy[1], tol), snap_vertex(s, sg.xy[2], sg.xy[3], tol)};
  /* a vertex within tol of an edge (not at its ends) is put on it. The candidates come from a
   * grid of cells of size h >= tol (about one vertex per cell): samples h/2 apart along the
   * edge, and the 3 x 3 cells around each; a vertex within tol of the edge is within
   * tol + h/4 < 2 h of the nearest sample, so in that block. O(total edge length / h). */
  size_t nv = s.v.size() / 2;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (size_t i = 0; i < nv; ++i)
    for (int k = 0; k < 2; ++k) { lo[k] = std::min(lo[k], s.v[2 * i + k]); hi[k] = std::max(hi[k], s.v[2 * i + k]); }
  double ext = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  double h = std::max(2.0 * tol, ext / std::sqrt((double)std::max<size_t>(nv, 1)));
  if (!(h > 0)) h = 1.0;
  std::unordered_map<Key2, std::vector<int>, Key2_hash> cell;
  auto cell_of = [&](double x, double y) { return Key2{(long long)std::floor((x - lo[0]) / h), (long long)std::floor((y - lo[1]) / h)}; };
  for (size_t i = 0; i < nv; ++i) cell[cell_of(s.v[2 * i], s.v[2 * i + 1])].push_back((int)i);
  std::vector<size_t> seen(nv, (size_t)-1);
  size_t chain_no = 0;
  for (auto &ch : s.chain) {
    ++chain_no;
    int a = ch.front(), b = ch.back();
    if (a == b) continue;
    std::vector<std::pair<double, int>> on;
    const double *pa = &s.v[2 * (size_t)a], *pb = &s.v[2 * (size_t)b];
    double len = std::hypot(pb[0] - pa[0], pb[1] - pa[1]);
    size_t ns = (size_t)std::ceil(len / (0.5 * h)) + 1;
    for (size_t k = 0; k <= ns; ++k) {
      double u = (double)k / (double)ns, x = pa[0] + u * (pb[0] - pa[0]), y = pa[1] + u * (pb[1] - pa[1]);
      Key2 c = cell_of(x, y);
      for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy) {
          auto it = cell.find(Key2{c.a + dx, c.b + dy});
          if (it == cell.end()) continue;
          for (int i : it->second) {
            if (i == a || i == b || seen[(size_t)i] == chain_no) continue;
            seen[(size_t)i] = chain_no;
            double t, d = seg_dist(&s.v[2 * (size_t)i], pa, pb, &t);
            if (d <= tol && t > 0 && t < 1) on.push_back({t, i});
          }
        }
    }
    if (on.empty()) continue;
    std::sort(on.begin(), on.end());
    std::vector<int> nch{a};
    for (auto &q : on) nch.push_back(q.second);
    nch.push_back(b);
    ch = nch;
  }
  return s;
}

void check_polygon(const mf_geom &g, const Poly &p, const Snapped &s) {
  size_t n = p.xy.size() / 2;
  std::vector<Point> pts;
  for (size_t k = 0; k < n; ++k) {
    int id = s.chain[(size_t)p.first_curve + k].front();
    Point q(s.v[2 * (size_t)id], s.v[2 * (size_t)id + 1]);
    if (pts.empty() || pts.back() != q) pts.push_back(q);
  }
  while (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
  if (pts.size() < 3)
    throw Geom_error(MF_ERR_INPUT, p.what + ": degenerate polygon (its corners coincide within the snap tolerance " +
                                       std::to_string(g.snap) + ")");
  CGAL::Polygon_2<K> poly(pts.begin(), pts.end());
  if (!poly.is_simple()) throw Geom_error(MF_ERR_INPUT, p.what + ": polygon boundary intersects itself");
  if (poly.orientation() != CGAL::COUNTERCLOCKWISE)
    throw Geom_error(MF_ERR_INPUT, p.what + ": polygon has zero area");
}

template <class T> T *c_array(const std::vector<T> &v) {
  T *a = (T *)mf_malloc((v.empty() ? 1 : v.size()) * sizeof(T));
  if (!a) throw std::bad_alloc();
  if (!v.empty()) std::memcpy(a, v.data(), v.size() * sizeof(T));
  return a;
}

void build(const mf_geom &g, mf_geom_partition *out) {
  Snapped s = snap_input(g);
  for (const Poly &p : g.polys) check_polygon(g, p, s);

  /* curve direction: 1 when the input curve runs left to right (lexicographic xy) */
  std::vector<int> ltr(g.curves.size(), 1);
  std::vector<Curve> cv;
  for (size_t c = 0; c < g.curves.size(); ++c) {
    const std::vector<int> &ch = s.chain[c];
    const double *a = &s.v[2 * (size_t)ch.front()], *b = &s.v[2 * (size_t)ch.back()];
    if (a[0] == b[0] && a[1] == b[1]) {
      if (g.curves[c].polygon >= 0) continue; /* an edge collapsed by snapping */
      throw Geom_error(MF_ERR_INPUT, g.curves[c].what + ": segment has zero length (within the snap tolerance)");
    }
    ltr[c] = (a[0] < b[0] || (a[0] == b[0] && a[1] < b[1])) ? 1 : 0;
    for (size_t k = 0; k + 1 < ch.size(); ++k) {
      const double *p = &s.v[2 * (size_t)ch[k]], *q = &s.v[2 * (size_t)ch[k + 1]];
      cv.push_back(Curve(Seg_traits::Curve_2(Point(p[0], p[1]), Point(q[0], q[1])), (int)c));
    }
  }
  Arr arr;
  CGAL::insert(arr, cv.begin(), cv.end());

  /* vertices */
  std::unordered_map<const void *, int> vid, eid, fid;
  std::vector<double> xy;
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) {
    if (v->is_isolated()) continue;
    vid[&*v] = (int)(xy.size() / 2);
    xy.push_back(CGAL::to_double(v->point().x()));
    xy.push_back(CGAL::to_double(v->point().y()));
  }
  /* faces: bounded ones get ids; the unbounded one is -1 */
  std::vector<Arr::Face_const_handle> faces;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    if (f->is_unbounded()) { fid[&*f] = -1; continue; }
    fid[&*f] = (int)faces.size();
    faces.push_back(f);
  }
  /* edges: the stored halfedge gives the direction */
  std::vector<int> ev, ef, esrc_start{0}, esrc;
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
    Arr::Halfedge_const_handle h = e;
    int id = (int)(ev.size() / 2);
    eid[&*h] = id;
    eid[&*h->twin()] = -(id + 1); /* the twin: negative */
    ev.push_back(vid.at(&*h->source()));
    ev.push_back(vid.at(&*h->target()));
    ef.push_back(fid.at(&*h->face()));
    ef.push_back(fid.at(&*h->twin()->face()));
    std::vector<int> src(h->curve().data().begin(), h->curve().data().end());
    std::sort(src.begin(), src.end());
    esrc.insert(esrc.end(), src.begin(), src.end());
    esrc_start.push_back((int)esrc.size());
  }

  /* coverage by flood fill from the unbounded face: crossing a polygon's edge sets
   * membership explicitly (interior on the left of the CCW edge), others carry over */
  size_t np = g.polys.size();
  std::vector<std::vector<char>> cover(faces.size());
  std::vector<char> seen(faces.size(), 0);
  std::vector<std::pair<Arr::Face_const_handle, std::vector<char>>> stack;
  stack.push_back({arr.unbounded_face(), std::vector<char>(np, 0)});
  while (!stack.empty()) {
    auto item = stack.back();
    stack.pop_back();
    Arr::Face_const_handle f = item.first;
    std::vector<Arr::Halfedge_const_handle> hs;
    if (!f->is_unbounded()) {
      auto c = f->outer_ccb(), c0 = c;
      do hs.push_back(c); while (++c != c0);
    }
    for (auto ic = f->inner_ccbs_begin(); ic != f->inner_ccbs_end(); ++ic) {
      auto c = *ic, c0 = c;
      do hs.push_back(c); while (++c != c0);
    }
    for (Arr::Halfedge_const_handle h : hs) {
      Arr::Face_const_handle gf = h->twin()->face();
      int gi = fid.at(&*gf);
      if (gi < 0 || seen[(size_t)gi]) continue;
      std::vector<char> m = item.second;
      int h_ltr = h->direction() == CGAL::ARR_LEFT_TO_RIGHT ? 1 : 0;
      for (int c : h->curve().data()) {
        int p = g.curves[(size_t)c].polygon;
        if (p < 0) continue;
        /* f is left of h; f is inside p iff p's edge runs the same way as h */
        m[(size_t)p] = (char)(ltr[(size_t)c] == h_ltr ? 0 : 1);
      }
      seen[(size_t)gi] = 1;
      cover[(size_t)gi] = m;
      stack.push_back({gf, m});
    }
  }

  std::vector<int> flabel, fcs{0}, fc, fls{0}, ls{0}, le;
  std::vector<double> farea;
  for (size_t fi = 0; fi < faces.size(); ++fi) {
    Arr::Face_const_handle f = faces[fi];
    int top = -1;
    for (size_t p = 0; p < np; ++p)
      if (cover[fi].size() == np && cover[fi][p]) { fc.push_back((int)p); top = (int)p; }
    fcs.push_back((int)fc.size());
    flabel.push_back(top >= 0 ? g.polys[(size_t)top].label : -1);
    K::FT area2 = 0;
    std::vector<Arr::Ccb_halfedge_const_circulator> ccbs{f->outer_ccb()};
    for (auto ic = f->inner_ccbs_begin(); ic != f->inner_ccbs_end(); ++ic) ccbs.push_back(*ic);
    for (auto c0 : ccbs) {
      auto c = c0;
      size_t before = le.size();
      do {
        if (c->twin()->face() != f) le.push_back(eid.at(&*c) >= 0 ? eid.at(&*c) + 1 : eid.at(&*c));
        const Point &a = c->source()->point(), &b = c->target()->point();
        area2 += a.x() * b.y() - b.x() * a.y();
      } while (++c != c0);
      if (le.size() > before) ls.push_back((int)le.size());
    }
    fls.push_back((int)ls.size() - 1);
    farea.push_back(CGAL::to_double(area2 / 2));
  }

  out->n_vertices = (int)(xy.size() / 2);
  out->xy = c_array(xy);
  out->n_edges = (int)(ev.size() / 2);
  out->edge_v = c_array(ev);
  out->edge_face = c_array(ef);
  out->edge_src_start = c_array(esrc_start);
  out->edge_src = c_array(esrc);
  out->n_faces = (int)faces.size();
  out->face_label = c_array(flabel);
  out->face_cover_start = c_array(fcs);
  out->face_cover = c_array(fc);
  out->face_loop_start = c_array(fls);
  out->n_loops = (int)ls.size() - 1;
  out->loop_start = c_array(ls);
  out->loop_edge = c_array(le);
  out->face_area = c_array(farea);
}

}  // namespace

#define GEOM_GUARD_BEGIN try {
#define GEOM_GUARD_END                                                                        \
  }                                                                                           \
  catch (const Geom_error &e) { MF_FAIL(e.code, "%s", e.what()); }                            \
  catch (const std::bad_alloc &) { MF_FAIL(MF_ERR_MEMORY, "geometry: out of memory"); }       \
  catch (const std::exception &e) { MF_FAIL(MF_ERR_INTERNAL, "geometry kernel: %s", e.what()); } \
  catch (...) { MF_FAIL(MF_ERR_INTERNAL, "geometry kernel: unknown exception"); }

extern "C" {

int mf_geom_create(double snap, mf_geom **out) {
  MF_CHECK(out != NULL, MF_ERR_USAGE, "mf_geom_create: no output pointer");
  *out = NULL;
  MF_CHECK(snap >= 0 && std::isfinite(snap), MF_ERR_USAGE, "mf_geom_create: snap tolerance %g must be finite and >= 0", snap);
  GEOM_GUARD_BEGIN
  void *mem = mf_malloc(sizeof(mf_geom));
  MF_CHECK(mem != NULL, MF_ERR_MEMORY, "geometry: out of memory");
  mf_geom *g = new (mem) mf_geom();
  g->snap = snap;
  *out = g;
  return 0;
  GEOM_GUARD_END
}

void mf_geom_destroy(mf_geom **g) {
  if (!g || !*g) return;
  try { (*g)->~mf_geom(); } catch (...) { }
  mf_free(*g);
  *g = NULL;
}

int mf_geom_add_polygon(mf_geom *g, const double *xy, int n, int label, const char *what, int *index) {
  MF_CHECK(g && xy, MF_ERR_USAGE, "mf_geom_add_polygon: no arrangement or coordinates");
  MF_CHECK(n >= 3, MF_ERR_INPUT, "%s: a polygon needs at least 3 vertices, got %d", what ? what : "polygon", n);
  MF_CHECK(label >= 0, MF_ERR_USAGE, "mf_geom_add_polygon: label %d must be >= 0", label);
  for (int i = 0; i < 2 * n; ++i)
    MF_CHECK(std::isfinite(xy[i]), MF_ERR_INPUT, "%s: vertex %d is not finite", what ? what : "polygon", i / 2);
  GEOM_GUARD_BEGIN
  Poly p;
  p.xy.assign(xy, xy + 2 * n);
  if (signed_area(p.xy) < 0)
    for (int i = 0; i < n / 2; ++i) {
      std::swap(p.xy[2 * (size_t)i], p.xy[2 * (size_t)(n - 1 - i)]);
      std::swap(p.xy[2 * (size_t)i + 1], p.xy[2 * (size_t)(n - 1 - i) + 1]);
    }
  p.label = label;
  p.what = what ? what : ("polygon " + std::to_string(g->polys.size()));
  p.first_curve = (int)g->curves.size();
  for (int k = 0; k < n; ++k) g->curves.push_back({(int)g->polys.size(), label, p.what});
  g->polys.push_back(p);
  if (index) *index = (int)g->polys.size() - 1;
  return 0;
  GEOM_GUARD_END
}

int mf_geom_add_segment(mf_geom *g, const double xy[4], int label, const char *what, int *curve) {
  MF_CHECK(g && xy, MF_ERR_USAGE, "mf_geom_add_segment: no arrangement or coordinates");
  for (int i = 0; i < 4; ++i)
    MF_CHECK(std::isfinite(xy[i]), MF_ERR_INPUT, "%s: coordinates are not finite", what ? what : "segment");
  MF_CHECK(xy[0] != xy[2] || xy[1] != xy[3], MF_ERR_INPUT, "%s: segment has zero length", what ? what : "segment");
  GEOM_GUARD_BEGIN
  Seg s;
  std::memcpy(s.xy, xy, sizeof s.xy);
  s.curve = (int)g->curves.size();
  g->curves.push_back({-1, label, what ? what : ("segment " + std::to_string(g->segs.size()))});
  g->segs.push_back(s);
  if (curve) *curve = s.curve;
  return 0;
  GEOM_GUARD_END
}

int mf_geom_curve_polygon(const mf_geom *g, int curve) {
  if (!g || curve < 0 || (size_t)curve >= g->curves.size()) return -1;
  return g->curves[(size_t)curve].polygon;
}

int mf_geom_curve_label(const mf_geom *g, int curve) {
  if (!g || curve < 0 || (size_t)curve >= g->curves.size()) return -1;
  return g->curves[(size_t)curve].label;
}

int mf_geom_build(const mf_geom *g, mf_geom_partition **out) {
  MF_CHECK(g && out, MF_ERR_USAGE, "mf_geom_build: no arrangement or output pointer");
  *out = NULL;
  mf_geom_partition *p = (mf_geom_partition *)mf_calloc(1, sizeof *p);
  MF_CHECK(p != NULL, MF_ERR_MEMORY, "geometry: out of memory");
  int err = 0;
  try {
    build(*g, p);
  } catch (const Geom_error &e) {
    err = MF_ERROR(e.code, "%s", e.what());
  } catch (const std::bad_alloc &) {
    err = MF_ERROR(MF_ERR_MEMORY, "geometry: out of memory");
  } catch (const std::exception &e) {
    err = MF_ERROR(MF_ERR_INTERNAL, "geometry kernel: %s", e.what());
  } catch (...) {
    err = MF_ERROR(MF_ERR_INTERNAL, "geometry kernel: unknown exception");
  }
  if (err) { mf_geom_free_partition(&p); return err; }
  *out = p;
  return 0;
}

void mf_geom_free_partition(mf_geom_partition **pp) {
  if (!pp || !*pp) return;
  mf_geom_partition *p = *pp;
  mf_free(p->xy);
  mf_free(p->edge_v);
  mf_free(p->edge_face);
  mf_free(p->edge_src_start);
  mf_free(p->edge_src);
  mf_free(p->face_label);
  mf_free(p->face_cover_start);
  mf_free(p->face_cover);
  mf_free(p->face_loop_start);
  mf_free(p->loop_start);
  mf_free(p->loop_edge);
  mf_free(p->face_area);
  mf_free(p);
  *pp = NULL;
}

/* ---- constrained Delaunay triangulation (sheets: faces with holes and slits) ---- */

namespace {
typedef CGAL::Exact_predicates_inexact_constructions_kernel Kc;
typedef CGAL::Triangulation_vertex_base_with_info_2<int, Kc> Cdt_vb;
typedef CGAL::Constrained_triangulation_face_base_2<Kc> Cdt_fb;
typedef CGAL::Triangulation_data_structure_2<Cdt_vb, Cdt_fb> Cdt_tds;
typedef CGAL::Constrained_Delaunay_triangulation_2<Kc, Cdt_tds, CGAL::No_constraint_intersection_tag> Cdt;
}  // namespace

int mf_geom_triangulate(const double *xy, int n, const int *seg, int n_seg, int **tri, int *n_tri) {
  MF_CHECK(xy && tri && n_tri && n >= 3 && n_seg >= 0 && (n_seg == 0 || seg), MF_ERR_USAGE,
           "mf_geom_triangulate: bad arguments (n = %d, n_seg = %d)", n, n_seg);
  *tri = NULL;
  *n_tri = 0;
  for (int i = 0; i < 2 * n; ++i)
    MF_CHECK(std::isfinite(xy[i]), MF_ERR_INPUT, "triangulation: vertex %d is not finite", i / 2);
  for (int i = 0; i < 2 * n_seg; ++i)
    MF_CHECK(seg[i] >= 0 && seg[i] < n, MF_ERR_USAGE, "triangulation: segment %d names vertex %d of %d", i / 2, seg[i], n);
  GEOM_GUARD_BEGIN
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> vh((size_t)n);
  for (int i = 0; i < n; ++i) {
    size_t before = cdt.number_of_vertices();
    vh[(size_t)i] = cdt.insert(Kc::Point_2(xy[2 * i], xy[2 * i + 1]));
    if (cdt.number_of_vertices() == before)
      throw Geom_error(MF_ERR_INPUT, "triangulation: vertex " + std::to_string(i) + " coincides with vertex " +
                                         std::to_string(vh[(size_t)i]->info()));
    vh[(size_t)i]->info() = i;
  }
  for (int k = 0; k < n_seg; ++k) {
    try {
      cdt.insert_constraint(vh[(size_t)seg[2 * k]], vh[(size_t)seg[2 * k + 1]]);
    } catch (const Cdt::Intersection_of_constraints_exception &) {
      throw Geom_error(MF_ERR_INPUT, "triangulation: segment " + std::to_string(seg[2 * k]) + "-" +
                                         std::to_string(seg[2 * k + 1]) + " crosses another segment");
    }
  }
  std::vector<int> t;
  for (Cdt::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    for (int k = 0; k < 3; ++k) t.push_back(f->vertex(k)->info());
  int *out = (int *)mf_malloc((t.empty() ? 1 : t.size()) * sizeof(int));
  if (!out) throw std::bad_alloc();
  std::copy(t.begin(), t.end(), out);
  *tri = out;
  *n_tri = (int)(t.size() / 3);
  return 0;
  GEOM_GUARD_END
}

}  /* extern "C" */
