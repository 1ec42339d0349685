// The uniform grid over the skeleton (skeleton_index.h).
#include "skeleton_index.h"

#include <algorithm>
#include <cmath>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"

namespace dfn::mesher::detail {

using kernel::Point3;

void Box::add(const Point3& p) {
  if (lo.x > hi.x) {
    lo = hi = p;
    return;
  }
  lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
  hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
}

void Box::add(const Box& b) {
  if (b.lo.x > b.hi.x) return;
  add(b.lo);
  add(b.hi);
}

Box rib_box(const SkeletonMesh& m, Index r) {
  Box b = Box::around(m.node(m.rib(r).nodes[0]));
  b.add(m.node(m.rib(r).nodes[1]));
  return b;
}

Box face_box(const SkeletonMesh& m, Index g) {
  const Face& fc = m.face(g);
  Box b = Box::around(m.node(fc.nodes[0]));
  for (int k = 1; k < fc.corner_count(); ++k) b.add(m.node(fc.nodes[k]));
  return b;
}

Box shell_box(const SkeletonMesh& m, Index p) {
  std::vector<OrientedFace> shell;
  return shell_box(m, p, shell);
}

Box shell_box(const SkeletonMesh& m, Index p, std::vector<OrientedFace>& shell) {
  shell.clear();
  m.youngest_shell(p, shell);
  Box b;
  for (OrientedFace o : shell) b.add(face_box(m, face_of(o)));
  return b;
}

bool quad_may_alternate(const SkeletonMesh& m, Index g) {
  const Face& fc = m.face(g);
  if (fc.corner_count() != 4) return false;
  const Point3* p[4];
  for (int k = 0; k < 4; ++k) p[k] = &m.node(fc.nodes[k]);
  if (kernel::orient3d(*p[0], *p[1], *p[2], *p[3]) != kernel::Sign::Zero) return true;
  // Coplanar: strictly convex when, in a projection along a coordinate axis, every corner
  // turns the same way, strictly (the projection is then one to one on the plane, and an
  // affine bijection keeps the diagonals crossing inside both).
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    auto turn = [&](int k) {
      const Point3 &a = *p[(k + 3) % 4], &b = *p[k], &c = *p[(k + 1) % 4];
      return kernel::orient2d(a[u], a[v], b[u], b[v], c[u], c[v]);
    };
    const kernel::Sign first = turn(0);
    if (first == kernel::Sign::Zero) continue;
    bool same = true;
    for (int k = 1; k < 4 && same; ++k) same = turn(k) == first;
    if (same) return false;
  }
  return true;
}

namespace {

// Below this many cells the grid is not refined further; above it, memory would outgrow
// the skeleton itself.
constexpr double kMaxCells = 1 << 22;

}  // namespace

SkeletonIndex::SkeletonIndex(const SkeletonMesh& m, double cells_per_element) {
  Box b;
  for (const Point3& p : m.nodes()) b.add(p);
  DFN_PRECONDITION(b.lo.x <= b.hi.x, "a skeleton has nodes");
  // Enlarged so that nodes made later (rounded points on ribs, centroids of shells) stay
  // inside; what lies outside anyway goes to the outside lists.
  double extent = 0;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, b.hi[a] - b.lo[a]);
  const double pad = 1e-6 * extent + 1e-300;
  lo_ = {b.lo.x - pad, b.lo.y - pad, b.lo.z - pad};
  hi_ = {b.hi.x + pad, b.hi.y + pad, b.hi.z + pad};
  const double target = std::clamp(cells_per_element * double(std::max<std::size_t>(m.coarse_count(), 1)), 1.0, kMaxCells);
  double volume = 1;
  for (int a = 0; a < 3; ++a) volume *= hi_[a] - lo_[a];
  const double side = std::cbrt(volume / target);
  std::size_t cells = 1;
  for (int a = 0; a < 3; ++a) {
    n_[a] = int(std::clamp(std::floor((hi_[a] - lo_[a]) / side + 0.5), 1.0, 1024.0));
    h_[a] = (hi_[a] - lo_[a]) / n_[a];
    cells *= std::size_t(n_[a]);
  }
  for (auto& c : cells_) c.resize(cells);
  update(m);
}

int SkeletonIndex::cell_of(int axis, double x) const {
  // Monotone in x (a rounded difference and quotient, then a floor), which is all the
  // queries need: a point common to two boxes maps to a cell in both boxes' ranges.
  const double t = std::floor((x - lo_[axis]) / h_[axis]);
  if (!(t > 0)) return 0;  // NaN too
  return t >= n_[axis] - 1 ? n_[axis] - 1 : int(t);
}

void SkeletonIndex::add(Kind kind, Index id, const Box& b) {
  const Box grid{lo_, hi_};
  if (!grid.contains(b)) {
    outside_[kind].push_back(id);
    if (logging_) log_.push_back({kind, UINT32_MAX});
  }
  const int i0 = cell_of(0, b.lo.x), i1 = cell_of(0, b.hi.x);
  const int j0 = cell_of(1, b.lo.y), j1 = cell_of(1, b.hi.y);
  const int k0 = cell_of(2, b.lo.z), k1 = cell_of(2, b.hi.z);
  for (int k = k0; k <= k1; ++k)
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const std::size_t c = cell_index(i, j, k);
        cells_[kind][c].push_back(id);
        if (logging_) log_.push_back({kind, std::uint32_t(c)});
      }
}

void SkeletonIndex::update(const SkeletonMesh& m) {
  for (Index r = Index(count_[kRibs]); r < Index(m.rib_count()); ++r) add(kRibs, r, rib_box(m, r));
  for (Index g = Index(count_[kFaces]); g < Index(m.face_count()); ++g) {
    const Box b = face_box(m, g);
    add(kFaces, g, b);
    if (quad_may_alternate(m, g)) add(kQuads, g, b);
  }
  std::vector<OrientedFace> shell;
  for (Index p = Index(count_[kPolyhedra]); p < Index(m.polyhedron_count()); ++p) {
    polyhedron_box_.push_back(shell_box(m, p, shell));
    add(kPolyhedra, p, polyhedron_box_.back());
  }
  count_[kRibs] = m.rib_count();
  count_[kFaces] = count_[kQuads] = m.face_count();
  count_[kPolyhedra] = m.polyhedron_count();
}

void SkeletonIndex::begin_transaction() {
  logging_ = true;
  log_.clear();
}

void SkeletonIndex::commit() {
  logging_ = false;
  log_.clear();
}

void SkeletonIndex::rollback(const SkeletonMesh& m) {
  const std::array<std::size_t, kKinds> keep{m.rib_count(), m.face_count(), m.polyhedron_count(), m.face_count()};
  // Ids in a cell are increasing (registered in order), so what the transaction added is
  // at the end of each logged cell.
  for (const auto& [kind, c] : log_) {
    std::vector<Index>& ids = c == UINT32_MAX ? outside_[kind] : cells_[kind][c];
    while (!ids.empty() && std::size_t(ids.back()) >= keep[kind]) ids.pop_back();
  }
  for (int k = 0; k < kKinds; ++k) count_[k] = std::min(count_[k], keep[k]);
  polyhedron_box_.resize(count_[kPolyhedra]);
  commit();
}

bool SkeletonIndex::fresh(Kind kind, Index id) {
  std::vector<std::uint32_t>& st = stamp_[kind];
  if (st.size() <= std::size_t(id)) st.resize(std::max(std::size_t(id) + 1, 2 * st.size()), 0);
  if (st[id] == query_) return false;
  st[id] = query_;
  return true;
}

void SkeletonIndex::gather_box(Kind kind, const Box& box, std::vector<Index>& out) {
  if (++query_ == 0) {
    for (auto& st : stamp_) std::fill(st.begin(), st.end(), 0);
    query_ = 1;
  }
  const int i0 = cell_of(0, box.lo.x), i1 = cell_of(0, box.hi.x);
  const int j0 = cell_of(1, box.lo.y), j1 = cell_of(1, box.hi.y);
  const int k0 = cell_of(2, box.lo.z), k1 = cell_of(2, box.hi.z);
  for (int k = k0; k <= k1; ++k)
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        for (Index id : cells_[kind][cell_index(i, j, k)])
          if (fresh(kind, id)) out.push_back(id);
}

void SkeletonIndex::ribs_meeting(const SkeletonMesh& m, const Box& box, std::vector<Index>& out) {
  out.clear();
  gather_box(kRibs, box, out);
  out.erase(std::remove_if(out.begin(), out.end(), [&](Index r) { return !rib_box(m, r).meets(box); }), out.end());
  std::sort(out.begin(), out.end());
}

void SkeletonIndex::faces_meeting(const SkeletonMesh& m, const Box& box, std::vector<Index>& out) {
  out.clear();
  gather_box(kFaces, box, out);
  out.erase(std::remove_if(out.begin(), out.end(), [&](Index g) { return !face_box(m, g).meets(box); }), out.end());
  std::sort(out.begin(), out.end());
}

void SkeletonIndex::polyhedra_at(const Point3& q, std::vector<Index>& out) {
  out.clear();
  gather_box(kPolyhedra, Box::around(q), out);
  out.erase(std::remove_if(out.begin(), out.end(), [&](Index p) { return !polyhedron_box_[p].contains(q); }),
            out.end());
  std::sort(out.begin(), out.end());
}

void SkeletonIndex::quads_near_plane(const kernel::PlaneClassifier& plane, std::vector<Index>& out) {
  gather_plane(kQuads, plane, all_cells(), 0, out);
}

void SkeletonIndex::ribs_near_plane(const kernel::PlaneClassifier& plane, std::vector<Index>& out) {
  gather_plane(kRibs, plane, all_cells(), 0, out);
}

void SkeletonIndex::ribs_meeting(const SkeletonMesh& m, const Box& box, const kernel::PlaneClassifier& plane,
                                 double thickness, std::vector<Index>& out) {
  gather_plane(kRibs, plane, cells_of(box), thickness, out);
  out.erase(std::remove_if(out.begin(), out.end(), [&](Index r) { return !rib_box(m, r).meets(box); }), out.end());
}

void SkeletonIndex::faces_meeting(const SkeletonMesh& m, const Box& box, const kernel::PlaneClassifier& plane,
                                  double thickness, std::vector<Index>& out) {
  gather_plane(kFaces, plane, cells_of(box), thickness, out);
  out.erase(std::remove_if(out.begin(), out.end(), [&](Index g) { return !face_box(m, g).meets(box); }), out.end());
}

void SkeletonIndex::gather_plane(Kind kind, const kernel::PlaneClassifier& plane, const CellRange& range,
                                 double thickness, std::vector<Index>& out) {
  out.clear();
  if (++query_ == 0) {
    for (auto& st : stamp_) std::fill(st.begin(), st.end(), 0);
    query_ = 1;
  }
  cells_near_plane(plane, range, thickness, cell_scratch_);
  for (std::uint32_t c : cell_scratch_)
    for (Index id : cells_[kind][c])
      if (fresh(kind, id)) out.push_back(id);
  for (Index id : outside_[kind])
    if (fresh(kind, id)) out.push_back(id);
  std::sort(out.begin(), out.end());
}

namespace {

// The plane's rounded normal n (from its points a, b, c) and the axis w of n's largest
// component, with the other two u, v: the plane as a height w over (u, v).
struct HeightAxes {
  Point3 a, n;
  int w = 0, u = 1, v = 2;
};
HeightAxes height_axes(const kernel::PlaneClassifier& plane) {
  HeightAxes h;
  h.a = plane.a();
  const Point3 &b = plane.b(), &c = plane.c(), &a = h.a;
  const Point3 ab{b.x - a.x, b.y - a.y, b.z - a.z}, ac{c.x - a.x, c.y - a.y, c.z - a.z};
  h.n = {ab.y * ac.z - ab.z * ac.y, ab.z * ac.x - ab.x * ac.z, ab.x * ac.y - ab.y * ac.x};
  for (int k = 1; k < 3; ++k)
    if (std::abs(h.n[k]) > std::abs(h.n[h.w])) h.w = k;
  h.u = (h.w + 1) % 3, h.v = (h.w + 2) % 3;
  return h;
}

}  // namespace

// For each column of cells along w, the axis of the largest component of the plane's
// (rounded) normal, the plane's height w at the column's four corner lines is estimated and
// then bracketed exactly: the plane's sides at w - e and w + e must be strictly opposite, so
// the exact crossing lies between them. The plane is affine, so over the column (widened by
// the rounding of cell_of) its heights lie between the corner lines' brackets, widened by
// that rounding times the slope (at most 1 per axis along the largest component, 2 with
// rounding). A corner line whose bracket cannot be certified makes its columns whole.
// Only the cells in `range` (per axis, first and last) are listed; `thickness` widens the
// heights (points within that distance along w of the plane).
void SkeletonIndex::cells_near_plane(const kernel::PlaneClassifier& plane, const CellRange& range, double thickness,
                                     std::vector<std::uint32_t>& cells) const {
  cells.clear();
  const HeightAxes h = height_axes(plane);
  const Point3 &a = h.a, &n = h.n;
  const int w = h.w, u = h.u, v = h.v;
  const int u0 = range[0][u], u1 = range[1][u], v0 = range[0][v], v1 = range[1][v];
  const int w0 = range[0][w], w1 = range[1][w];
  auto push_column = [&](int iu, int iv, int k0, int k1) {
    for (int k = std::max(k0, w0); k <= std::min(k1, w1); ++k) {
      int idx[3];
      idx[u] = iu, idx[v] = iv, idx[w] = k;
      cells.push_back(std::uint32_t(cell_index(idx[0], idx[1], idx[2])));
    }
  };
  const double rounding = 1e-12 * coordinate_magnitude();  // bounds cell_of's rounding at the column walls
  if (!(std::abs(n[w]) > 0)) {
    for (int iu = u0; iu <= u1; ++iu)
      for (int iv = v0; iv <= v1; ++iv) push_column(iu, iv, w0, w1);
    return;
  }
  // Brackets [low, high] of the exact height at each corner line of the range.
  const std::size_t su = std::size_t(u1 - u0 + 2), sv = std::size_t(v1 - v0 + 2);
  bracket_low_.resize(su * sv);
  bracket_high_.resize(su * sv);
  const double e0 = std::max(1e-7 * h_[w], 4 * rounding);
  for (int iu = u0; iu <= u1 + 1; ++iu)
    for (int iv = v0; iv <= v1 + 1; ++iv) {
      const double U = lo_[u] + iu * h_[u], V = lo_[v] + iv * h_[v];
      const double W = a[w] - (n[u] * (U - a[u]) + n[v] * (V - a[v])) / n[w];
      double lo_w = -HUGE_VAL, hi_w = HUGE_VAL;
      for (double e = e0; e <= 1e3 * e0 && std::isfinite(W); e *= 1e3) {
        double p[3], q[3];
        p[u] = q[u] = U, p[v] = q[v] = V;
        p[w] = W - e, q[w] = W + e;
        const kernel::Side sp = plane.classify({p[0], p[1], p[2]}), sq = plane.classify({q[0], q[1], q[2]});
        if (sp != kernel::Side::On && sq != kernel::Side::On && sp != sq) {
          lo_w = p[w], hi_w = q[w];
          break;
        }
      }
      const std::size_t i = std::size_t(iu - u0) * sv + std::size_t(iv - v0);
      bracket_low_[i] = lo_w;
      bracket_high_[i] = hi_w;
    }
  const double slack = 4 * rounding + thickness;
  for (int iu = u0; iu <= u1; ++iu)
    for (int iv = v0; iv <= v1; ++iv) {
      double wl = HUGE_VAL, wh = -HUGE_VAL;
      for (int du = 0; du < 2; ++du)
        for (int dv = 0; dv < 2; ++dv) {
          const std::size_t i = std::size_t(iu + du - u0) * sv + std::size_t(iv + dv - v0);
          wl = std::min(wl, bracket_low_[i]);
          wh = std::max(wh, bracket_high_[i]);
        }
      if (wh + slack < lo_[w] || wl - slack > hi_[w]) continue;  // passes beside the grid here
      const int k0 = std::isfinite(wl) ? cell_of(w, wl - slack) : 0;
      const int k1 = std::isfinite(wh) ? cell_of(w, wh + slack) : n_[w] - 1;
      push_column(iu, iv, k0, k1);
    }
}

double SkeletonIndex::height_offset(const kernel::PlaneClassifier& plane, const std::vector<Point3>& points) {
  const HeightAxes h = height_axes(plane);
  const Point3 &a = h.a, &n = h.n;
  const int w = h.w, u = h.u, v = h.v;
  if (!(std::abs(n[w]) > 0)) return HUGE_VAL;
  double offset = 0, scale = 0;
  for (const Point3& p : points) {
    const double W = a[w] - (n[u] * (p[u] - a[u]) + n[v] * (p[v] - a[v])) / n[w];
    offset = std::max(offset, std::abs(p[w] - W));
    scale = std::max({scale, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  }
  return 2 * offset + 1e-12 * scale;
}

SkeletonIndex::CellRange SkeletonIndex::cells_of(const Box& b) const {
  return {{{cell_of(0, b.lo.x), cell_of(1, b.lo.y), cell_of(2, b.lo.z)},
           {cell_of(0, b.hi.x), cell_of(1, b.hi.y), cell_of(2, b.hi.z)}}};
}

SkeletonIndex::CellRange SkeletonIndex::all_cells() const {
  return {{{0, 0, 0}, {n_[0] - 1, n_[1] - 1, n_[2] - 1}}};
}

}  // namespace dfn::mesher::detail
