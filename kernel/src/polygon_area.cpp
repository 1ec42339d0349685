#include "dfnkit/kernel/polygon_area.h"

#include <array>
#include <cmath>

#include <boost/container/small_vector.hpp>

#include "dfnkit/kernel/orient.h"
#include "exact_kernel.h"

namespace dfn::kernel {

const char* to_string(SectionKind k) {
  switch (k) {
    case SectionKind::Empty: return "empty";
    case SectionKind::Crossing: return "crossing";
    case SectionKind::InFace: return "in face";
  }
  return "?";
}

namespace {

using detail::ENumber;
using detail::EPoint;
using detail::EPoint2;
using detail::to_ek;

// A section or clipped piece has at most 4 + (polygon corners) vertices.
template <class T>
using SmallVector = boost::container::small_vector<T, 16>;

// The polygon's projection: coordinates u, v, with its corners turning counter-clockwise
// (o = +1) or clockwise (o = -1) there.
struct Projection {
  int axis, u, v, o;
  explicit Projection(const FracturePolygon& p)
      : axis(p.projection_axis()), u((axis + 1) % 3), v((axis + 2) % 3), o(to_int(p.projected_orientation())) {}
  // Side of projected q against polygon edge k: positive inside, exactly.
  int inside(const FracturePolygon& p, std::size_t k, const Point3& q) const {
    const Point3& a = p.corner(k);
    const Point3& b = p.corner(p.next(k));
    return o * to_int(orient2d(a[u], a[v], b[u], b[v], q[u], q[v]));
  }
  // The factor from projected area to area: 1 / |unit normal along the axis|.
  double area_factor(const FracturePolygon& p) const { return 1 / std::fabs(p.normal_inexact()[axis]); }
};

// The plane's section of the tetrahedron as the tetrahedron vertices and edges it passes
// through, in cyclic order: (i, i) a vertex on the plane, (i, j) the crossing of edge ij.
using SectionLoop = SmallVector<std::array<int, 2>>;

// The section's loop from the vertices' sides; empty when the plane meets no area.
SectionLoop section_loop(const std::array<Side, 4>& s, SectionKind& kind, Side& side) {
  SectionLoop loop;
  int above = 0, below = 0;
  for (Side x : s) above += x == Side::Above, below += x == Side::Below;
  const int on = 4 - above - below;
  if (above == 0 || below == 0) {
    if (on == 3 && above + below == 1) {
      kind = SectionKind::InFace;
      for (int i = 0; i < 4; ++i)
        if (s[i] == Side::On) loop.push_back({i, i});
        else side = s[i];
    }
    return loop;
  }
  kind = SectionKind::Crossing;
  if (above == 2 && below == 2) {
    // a, b above, c, d below: consecutive crossings share a face of the tetrahedron.
    std::array<int, 2> up{}, dn{};
    int nu = 0, nd = 0;
    for (int i = 0; i < 4; ++i) (s[i] == Side::Above ? up[nu++] : dn[nd++]) = i;
    loop = {{up[0], dn[0]}, {up[0], dn[1]}, {up[1], dn[1]}, {up[1], dn[0]}};
    return loop;
  }
  // Three points: vertices on the plane and crossings of edges with ends on both sides.
  for (int i = 0; i < 4; ++i) {
    if (s[i] == Side::On) loop.push_back({i, i});
    for (int j = i + 1; j < 4; ++j)
      if (to_int(s[i]) * to_int(s[j]) < 0) loop.push_back({i, j});
  }
  return loop;
}

// Twice the signed area of a loop of 2D points (relative to its first point, which keeps
// the rounded sums accurate far from the origin).
template <class P, class N>
N twice_area(const SmallVector<P>& loop) {
  N sum = 0;
  const N x0 = loop[0].x(), y0 = loop[0].y();
  for (std::size_t k = 1; k + 1 < loop.size(); ++k)
    sum += (loop[k].x() - x0) * (loop[k + 1].y() - y0) - (loop[k].y() - y0) * (loop[k + 1].x() - x0);
  return sum;
}

struct Inexact2 {
  double px, py;
  double x() const { return px; }
  double y() const { return py; }
};

// The plane's crossing of tetrahedron edge pq (ends on opposite sides), exactly.
EPoint crossing(const EPoint& origin, const CGAL::Vector_3<detail::EK>& normal, const EPoint& p, const EPoint& q) {
  const ENumber dp = normal * (p - origin), dq = normal * (q - origin);
  return p + (q - p) * ENumber(dp / (dp - dq));
}

// The whole section: its vertices exact, rounded once, its area in rounded arithmetic. (A
// rounded crossing parameter would not do: a tetrahedron whose face lies within rounding of
// the plane, as fracture faces in a fine mesh do, has a section as large as that face whose
// crossings rounded plane offsets place anywhere along the edges.)
double section_area_inexact(const FracturePolygon& polygon, const Projection& pr, const std::array<Point3, 4>& t,
                            const SectionLoop& loop) {
  const PlaneClassifier& pl = polygon.plane();
  const EPoint origin = to_ek(pl.a());
  const auto normal = CGAL::cross_product(to_ek(pl.b()) - origin, to_ek(pl.c()) - origin);
  SmallVector<Inexact2> pts;
  for (const auto& e : loop) {
    const Point3& p = t[e[0]];
    if (e[0] == e[1]) {
      pts.push_back({p[pr.u], p[pr.v]});
      continue;
    }
    const EPoint x = crossing(origin, normal, to_ek(p), to_ek(t[e[1]]));
    pts.push_back({detail::round_exact(x[pr.u]), detail::round_exact(x[pr.v])});
  }
  return std::fabs(twice_area<Inexact2, double>(pts)) / 2 * pr.area_factor(polygon);
}

// The section clipped by the polygon, exactly, in the projection; its area rounded.
double clipped_area_exact(const FracturePolygon& polygon, const Projection& pr, const std::array<Point3, 4>& t,
                          const SectionLoop& loop) {
  const PlaneClassifier& pl = polygon.plane();
  const EPoint origin = to_ek(pl.a());
  const auto normal = CGAL::cross_product(to_ek(pl.b()) - origin, to_ek(pl.c()) - origin);
  SmallVector<EPoint2> cur, next;
  for (const auto& e : loop) {
    const EPoint p = to_ek(t[e[0]]);
    if (e[0] == e[1]) {
      cur.push_back(EPoint2(p[pr.u], p[pr.v]));
      continue;
    }
    const EPoint x = crossing(origin, normal, p, to_ek(t[e[1]]));
    cur.push_back(EPoint2(x[pr.u], x[pr.v]));
  }
  // Sutherland-Hodgman against each edge's closed inner half-plane (at most polygon.size()
  // passes over at most size() + 4 points).
  for (std::size_t k = 0; k < polygon.size() && !cur.empty(); ++k) {
    const Point3& a3 = polygon.corner(k);
    const Point3& b3 = polygon.corner(polygon.next(k));
    const EPoint2 a(a3[pr.u], a3[pr.v]), b(b3[pr.u], b3[pr.v]);
    const auto value = [&](const EPoint2& x) -> ENumber { return ENumber(CGAL::determinant(b - a, x - a)) * pr.o; };
    next.clear();
    for (std::size_t i = 0; i < cur.size(); ++i) {
      const EPoint2& p = cur[i];
      const EPoint2& q = cur[(i + 1) % cur.size()];
      const ENumber vp = value(p), vq = value(q);
      if (CGAL::sign(vp) >= 0) next.push_back(p);
      if ((CGAL::sign(vp) > 0 && CGAL::sign(vq) < 0) || (CGAL::sign(vp) < 0 && CGAL::sign(vq) > 0))
        next.push_back(p + (q - p) * (vp / (vp - vq)));
    }
    cur.swap(next);
  }
  if (cur.size() < 3) return 0;
  const double twice = std::fabs(detail::round_exact(twice_area<EPoint2, ENumber>(cur)));
  return twice / 2 * pr.area_factor(polygon);
}

}  // namespace

TetrahedronSection polygon_in_tetrahedron(const FracturePolygon& polygon, const Point3& a, const Point3& b,
                                          const Point3& c, const Point3& d) {
  const std::array<Point3, 4> t{a, b, c, d};
  const std::array<Side, 4> s{polygon.side(a), polygon.side(b), polygon.side(c), polygon.side(d)};
  TetrahedronSection out;
  const SectionLoop loop = section_loop(s, out.kind, out.side);
  if (loop.size() < 3) {
    out.kind = SectionKind::Empty;
    out.side = Side::On;
    return out;
  }
  const Projection pr(polygon);
  // The projection of the section lies in that of the tetrahedron: decided on its vertices.
  bool all_inside = true;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    int outside = 0;
    for (const Point3& p : t) {
      const int in = pr.inside(polygon, k, p);
      all_inside = all_inside && in > 0;
      outside += in < 0;
    }
    if (outside == 4) return out;  // beyond one edge: nothing of the polygon (area 0)
  }
  out.area = all_inside ? section_area_inexact(polygon, pr, t, loop) : clipped_area_exact(polygon, pr, t, loop);
  return out;
}

double polygon_area_inexact(const FracturePolygon& polygon) {
  const Projection pr(polygon);
  SmallVector<Inexact2> pts;
  for (const Point3& p : polygon.corners()) pts.push_back({p[pr.u], p[pr.v]});
  return std::fabs(twice_area<Inexact2, double>(pts)) / 2 * pr.area_factor(polygon);
}

double polygon_perimeter_inexact(const FracturePolygon& polygon) {
  double sum = 0;
  for (std::size_t k = 0; k < polygon.size(); ++k) sum += distance_inexact(polygon.corner(k), polygon.corner(polygon.next(k)));
  return sum;
}

}  // namespace dfn::kernel
