#include "dfnkit/kernel/polygon_intersection.h"

#include <CGAL/Gmpq.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include "dfnkit/kernel/error.h"
#include "support/csv_polygons.h"

using namespace dfn::kernel;

namespace {

// ---------------------------------------------------------------------------------------
// Small helpers
// ---------------------------------------------------------------------------------------

using Corners = std::vector<Point3>;

PointLocation interior() { return {PolygonLocation::Interior, -1}; }
PointLocation on_edge(int k) { return {PolygonLocation::OnEdge, k}; }
PointLocation at_corner(int k) { return {PolygonLocation::OnCorner, k}; }

std::string str(const PointLocation& l) {
  return std::string(to_string(l.where)) + (l.index >= 0 ? " " + std::to_string(l.index) : "");
}
std::string str(const Point3& p) {
  std::ostringstream s;
  s.precision(17);
  s << '(' << p.x << ", " << p.y << ", " << p.z << ')';
  return s.str();
}

Corners rotated(const Corners& c, std::size_t r) {
  Corners out(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) out[i] = c[(i + r) % c.size()];
  return out;
}
Corners reversed(Corners c) {
  std::reverse(c.begin(), c.end());
  return c;
}

// ---------------------------------------------------------------------------------------
// An independent computation in exact rationals (CGAL::Gmpq), sharing no code with the
// kernel: polygons as half-plane constraints, the crossing-plane case as a one-dimensional
// linear program on the common line, the coplanar case as the set of extreme points.
// ---------------------------------------------------------------------------------------

using Q = CGAL::Gmpq;

struct V3 {
  Q x, y, z;
};
V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(const Q& s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
Q dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
bool operator==(const V3& a, const V3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
bool is_zero(const V3& a) { return a.x == 0 && a.y == 0 && a.z == 0; }
bool lex_less(const V3& a, const V3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

// Epeck's exact rational, whichever type CGAL was configured with, as a Gmpq.
template <class T>
auto mpq_of(const T& q, int) -> decltype(q.get_mpq_t()) { return q.get_mpq_t(); }
template <class T>
auto mpq_of(const T& q, long) -> decltype(q.backend().data()) { return q.backend().data(); }
template <class T>
auto mpq_of(const T& q, ...) -> decltype(q.mpq()) { return q.mpq(); }
Q to_q(const ExactNumber& v) { return Q(mpq_of(CGAL::exact(v), 0)); }
V3 to_v3(const ExactPoint3& p) { return {to_q(p.x()), to_q(p.y()), to_q(p.z())}; }
V3 to_v3(const Point3& p) { return {Q(p.x), Q(p.y), Q(p.z)}; }

std::string str(const V3& p) {
  std::ostringstream s;
  s << '(' << p.x << ", " << p.y << ", " << p.z << ')';
  return s.str();
}

// A convex polygon as its corners (the fracture's lifted corners) and a normal about which
// they turn counter-clockwise (from corners 0, 1, 2: consecutive corners of a strictly
// convex polygon).
struct RationalPolygon {
  std::vector<V3> c;
  V3 n;

  explicit RationalPolygon(const FracturePolygon& p) {
    for (std::size_t k = 0; k < p.size(); ++k) c.push_back(to_v3(p.lifted_corner(k)));
    n = cross(c[1] - c[0], c[2] - c[0]);
  }
  std::size_t size() const { return c.size(); }
  const V3& next(std::size_t k) const { return c[(k + 1) % c.size()]; }
  // >= 0 for every k exactly when x (on the plane) is in the polygon.
  Q constraint(std::size_t k, const V3& x) const { return dot(cross(next(k) - c[k], x - c[k]), n); }
  // Location from which constraints are tight; nullopt when x is outside.
  std::optional<PointLocation> locate(const V3& x) const {
    std::vector<int> zeros;
    for (std::size_t k = 0; k < size(); ++k) {
      const Q g = constraint(k, x);
      if (g < 0) return std::nullopt;
      if (g == 0) zeros.push_back(int(k));
    }
    if (zeros.empty()) return interior();
    if (zeros.size() == 1) return on_edge(zeros[0]);
    if (zeros.size() != 2) return std::nullopt;  // cannot happen for a strictly convex polygon
    const int n_ = int(size());
    if (zeros[0] == 0 && zeros[1] == n_ - 1) return at_corner(0);
    return at_corner(zeros[1]);
  }
};

struct OraclePoint {
  V3 x;
  PointLocation in_first, in_second;
};

struct OracleResult {
  IntersectionKind kind = IntersectionKind::Empty;
  OverlapShape shape = OverlapShape::Empty;
  std::vector<OraclePoint> points;  // lexicographic order
  std::string error;                // a contradiction inside the oracle itself
};

OracleResult oracle_intersection(const FracturePolygon& fp, const FracturePolygon& fq) {
  const RationalPolygon p(fp), q(fq);
  OracleResult r;
  const V3 d = cross(p.n, q.n);
  auto finish = [&](std::vector<V3> pts) {
    std::sort(pts.begin(), pts.end(), lex_less);
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    for (const V3& x : pts) {
      const auto lp = p.locate(x), lq = q.locate(x);
      if (!lp || !lq) r.error = "oracle point " + str(x) + " outside a polygon";
      r.points.push_back({x, lp.value_or(PointLocation{}), lq.value_or(PointLocation{})});
    }
  };
  if (is_zero(d)) {
    if (dot(q.c[0] - p.c[0], p.n) != 0) return r;  // distinct parallel planes
    // Same plane: the common set is convex, and its extreme points are exactly the corners
    // of either polygon inside the other and the crossings of non-parallel edges.
    r.kind = IntersectionKind::CoplanarOverlap;
    std::vector<V3> pts;
    for (const V3& x : p.c)
      if (q.locate(x)) pts.push_back(x);
    for (const V3& x : q.c)
      if (p.locate(x)) pts.push_back(x);
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = 0; j < q.size(); ++j) {
        const V3 e = p.next(i) - p.c[i], f = q.next(j) - q.c[j];
        const V3 ef = cross(e, f);
        if (is_zero(ef)) continue;
        const Q ee = dot(ef, ef);
        const Q s = dot(cross(q.c[j] - p.c[i], f), ef) / ee;
        const Q t = dot(cross(q.c[j] - p.c[i], e), ef) / ee;
        if (s >= 0 && s <= 1 && t >= 0 && t <= 1) pts.push_back(p.c[i] + s * e);
      }
    finish(pts);
    if (r.points.empty()) {
      r.shape = OverlapShape::Empty;
    } else if (r.points.size() == 1) {
      r.shape = OverlapShape::Point;
    } else {
      bool collinear = true;
      for (std::size_t k = 2; k < r.points.size(); ++k)
        collinear = collinear && is_zero(cross(r.points[1].x - r.points[0].x, r.points[k].x - r.points[0].x));
      r.shape = collinear ? OverlapShape::Segment : OverlapShape::Polygon;
      if (collinear && r.points.size() != 2) r.error = "collinear extreme points beyond two";
    }
    return r;
  }
  // Crossing planes: x(t) = x0 + t d on both planes; each edge constraint of either polygon
  // is affine in t.
  const Q hp = dot(p.n, p.c[0]), hq = dot(q.n, q.c[0]);
  const Q dd = dot(d, d);
  const V3 x0 = (Q(1) / dd) * (hp * cross(q.n, d) + hq * cross(d, p.n));
  std::optional<Q> lo, hi;
  bool empty = false;
  auto constrain = [&](const RationalPolygon& poly) {
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const Q alpha = poly.constraint(k, x0);
      const Q beta = dot(cross(poly.next(k) - poly.c[k], d), poly.n);
      if (beta == 0) {
        if (alpha < 0) empty = true;
      } else if (beta > 0) {
        const Q t = -alpha / beta;
        if (!lo || t > *lo) lo = t;
      } else {
        const Q t = -alpha / beta;
        if (!hi || t < *hi) hi = t;
      }
    }
  };
  constrain(p);
  constrain(q);
  if (!lo || !hi) {
    r.error = "unbounded chord";
    return r;
  }
  if (empty || *lo > *hi) return r;
  if (*lo == *hi) {
    r.kind = IntersectionKind::Point;
    r.shape = OverlapShape::Point;
    finish({x0 + *lo * d});
  } else {
    r.kind = IntersectionKind::Segment;
    r.shape = OverlapShape::Segment;
    finish({x0 + *lo * d, x0 + *hi * d});
  }
  return r;
}

// The points of a result as a list in lexicographic order (a polygon's corners sorted).
std::vector<const IntersectionPoint*> points_of(const PolygonIntersection& r) {
  std::vector<const IntersectionPoint*> pts;
  for (std::size_t k = 0; k < r.count; ++k) pts.push_back(&r.ends[k]);
  for (const IntersectionPoint& p : r.polygon) pts.push_back(&p);
  std::sort(pts.begin(), pts.end(), [](const IntersectionPoint* a, const IntersectionPoint* b) {
    return CGAL::compare_xyz(a->exact, b->exact) == CGAL::SMALLER;
  });
  return pts;
}

// Empty when `r` agrees exactly with the oracle, else the first difference.
std::string compare_with_oracle(const FracturePolygon& p, const FracturePolygon& q,
                                const PolygonIntersection& r) {
  const OracleResult o = oracle_intersection(p, q);
  if (!o.error.empty()) return "oracle: " + o.error;
  if (r.kind != o.kind) return std::string("kind ") + to_string(r.kind) + " != oracle " + to_string(o.kind);
  if (r.shape != o.shape)
    return std::string("shape ") + to_string(r.shape) + " != oracle " + to_string(o.shape);
  const auto pts = points_of(r);
  if (pts.size() != o.points.size())
    return std::to_string(pts.size()) + " points != oracle " + std::to_string(o.points.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const V3 x = to_v3(pts[k]->exact);
    if (!(x == o.points[k].x)) return "point " + str(x) + " != oracle " + str(o.points[k].x);
    if (!(pts[k]->in_first == o.points[k].in_first))
      return "in first at " + str(x) + ": " + str(pts[k]->in_first) + " != oracle " + str(o.points[k].in_first);
    if (!(pts[k]->in_second == o.points[k].in_second))
      return "in second at " + str(x) + ": " + str(pts[k]->in_second) + " != oracle " + str(o.points[k].in_second);
    if (pts[k]->rounded != round_to_nearest(pts[k]->exact)) return "rounded is not the nearest double";
  }
  if (r.shape == OverlapShape::Polygon) {
    // Consecutive corners turn the way the first polygon turns (strictly: no 180 degrees).
    const RationalPolygon rp(p);
    const std::size_t m = r.polygon.size();
    for (std::size_t k = 0; k < m; ++k) {
      const V3 a = to_v3(r.polygon[k].exact), b = to_v3(r.polygon[(k + 1) % m].exact),
               c = to_v3(r.polygon[(k + 2) % m].exact);
      if (!(dot(cross(b - a, c - b), rp.n) > 0)) return "overlap corners not in the first polygon's turn";
    }
  } else if (!r.polygon.empty()) {
    return "polygon corners given for a shape that is not a polygon";
  }
  if (r.count != (r.shape == OverlapShape::Point ? 1u : r.shape == OverlapShape::Segment ? 2u : 0u))
    return "count does not match the shape";
  return {};
}

// Empty when `b` is `a` with b's locations mapped back by the given index maps (and, when
// `swapped`, first and second exchanged); compares point lists in lexicographic order.
using IndexMap = std::function<PointLocation(PointLocation)>;
PointLocation identity(PointLocation l) { return l; }

std::string compare_results(const PolygonIntersection& a, const PolygonIntersection& b,
                            const IndexMap& map_first, const IndexMap& map_second, bool swapped) {
  if (a.kind != b.kind) return std::string("kind ") + to_string(a.kind) + " vs " + to_string(b.kind);
  if (a.shape != b.shape) return std::string("shape ") + to_string(a.shape) + " vs " + to_string(b.shape);
  if (a.count != b.count) return "count differs";
  const auto pa = points_of(a), pb = points_of(b);
  if (pa.size() != pb.size()) return "number of points differs";
  for (std::size_t k = 0; k < pa.size(); ++k) {
    if (pa[k]->exact != pb[k]->exact) return "point " + str(pa[k]->rounded) + " vs " + str(pb[k]->rounded);
    const PointLocation f = map_first(swapped ? pb[k]->in_second : pb[k]->in_first);
    const PointLocation s = map_second(swapped ? pb[k]->in_first : pb[k]->in_second);
    if (!(f == pa[k]->in_first)) return "first location " + str(pa[k]->in_first) + " vs " + str(f);
    if (!(s == pa[k]->in_second)) return "second location " + str(pa[k]->in_second) + " vs " + str(s);
  }
  // Segment ends come in lexicographic order whatever the argument order.
  for (std::size_t k = 0; k < a.count; ++k)
    if (a.ends[k].exact != b.ends[k].exact) return "segment ends in a different order";
  return {};
}

// Location index maps for a polygon given as rotated(c, r): its corner/edge i is the
// original's (i + r) mod n.
IndexMap rotation_map(std::size_t n, std::size_t r) {
  return [n, r](PointLocation l) {
    if (l.index >= 0) l.index = int((std::size_t(l.index) + r) % n);
    return l;
  };
}
// For reversed(c): corner i is the original's n - 1 - i, edge i the original's n - 2 - i.
IndexMap reversal_map(std::size_t n) {
  return [n](PointLocation l) {
    const int nn = int(n);
    if (l.where == PolygonLocation::OnCorner) l.index = nn - 1 - l.index;
    if (l.where == PolygonLocation::OnEdge) l.index = ((nn - 2 - l.index) % nn + nn) % nn;
    return l;
  };
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Hand cases. Expected points and locations are read off the figures by hand; every case
// is also checked against the rational oracle and with the arguments swapped.
// ---------------------------------------------------------------------------------------

namespace {

// The square [-1, 1]^2 in z = 0, counter-clockwise about +z. Edges: 0 is y = -1, 1 is
// x = 1, 2 is y = 1, 3 is x = -1.
const Corners kSquare = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};

struct Expected {
  Point3 x;
  PointLocation in_first, in_second;
};

void check_hand_case(const Corners& pc, const Corners& qc, IntersectionKind kind, OverlapShape shape,
                     const std::vector<Expected>& expected) {
  const FracturePolygon p(pc), q(qc);
  const PolygonIntersection r = intersect_polygons(p, q);
  CHECK(to_string(r.kind) == std::string(to_string(kind)));
  CHECK(to_string(r.shape) == std::string(to_string(shape)));
  CHECK(compare_with_oracle(p, q, r) == "");
  CHECK(compare_results(r, intersect_polygons(q, p), identity, identity, true) == "");
  const auto pts = points_of(r);
  REQUIRE(pts.size() == expected.size());
  // `expected` is listed in lexicographic order of its points.
  for (std::size_t k = 0; k < pts.size(); ++k) {
    INFO("point " << k << " " << str(pts[k]->rounded));
    CHECK(pts[k]->rounded == expected[k].x);
    CHECK(pts[k]->exact == to_exact(expected[k].x));
    CHECK(str(pts[k]->in_first) == str(expected[k].in_first));
    CHECK(str(pts[k]->in_second) == str(expected[k].in_second));
  }
}

}  // namespace

TEST_CASE("crossing squares: a segment through both interiors") {
  // A vertical square in y = 0 spanning x in [0, 2]: the common line is the x axis, the
  // square's chord is [-1, 1], the other's [0, 2]; they overlap on [0, 1].
  const Corners q = {{0, 0, -1}, {2, 0, -1}, {2, 0, 1}, {0, 0, 1}};  // edge 3 is x = 0
  check_hand_case(kSquare, q, IntersectionKind::Segment, OverlapShape::Segment,
                  {{{0, 0, 0}, interior(), on_edge(3)}, {{1, 0, 0}, on_edge(1), interior()}});
  // Wider than the square on both sides: both ends on the square's edges.
  const Corners wide = {{-2, 0, -1}, {2, 0, -1}, {2, 0, 1}, {-2, 0, 1}};
  check_hand_case(kSquare, wide, IntersectionKind::Segment, OverlapShape::Segment,
                  {{{-1, 0, 0}, on_edge(3), interior()}, {{1, 0, 0}, on_edge(1), interior()}});
  // Through two opposite corners of the square (its diagonal y = x).
  const Corners diag = {{-2, -2, -1}, {2, 2, -1}, {2, 2, 1}, {-2, -2, 1}};
  check_hand_case(kSquare, diag, IntersectionKind::Segment, OverlapShape::Segment,
                  {{{-1, -1, 0}, at_corner(0), interior()}, {{1, 1, 0}, at_corner(2), interior()}});
}

TEST_CASE("T: an edge lying exactly on the other polygon's interior") {
  const Corners q = {{-0.5, 0, 0}, {0.5, 0, 0}, {0.5, 0, 1}, {-0.5, 0, 1}};  // edge 0 on z = 0
  check_hand_case(kSquare, q, IntersectionKind::Segment, OverlapShape::Segment,
                  {{{-0.5, 0, 0}, interior(), at_corner(0)}, {{0.5, 0, 0}, interior(), at_corner(1)}});
  // The same edge reaching beyond the square: the ends are on the square's edges and in the
  // interior of the edge.
  const Corners longer = {{-2, 0, 0}, {2, 0, 0}, {2, 0, 1}, {-2, 0, 1}};
  check_hand_case(kSquare, longer, IntersectionKind::Segment, OverlapShape::Segment,
                  {{{-1, 0, 0}, on_edge(3), on_edge(0)}, {{1, 0, 0}, on_edge(1), on_edge(0)}});
  // A slanted T: the plane is not perpendicular (x + z = 0.25 ... as a tilted quad).
  const Corners tilted = {{0.25, -0.5, 0}, {0.25, 0.5, 0}, {-0.75, 0.5, 1}, {-0.75, -0.5, 1}};
  check_hand_case(kSquare, tilted, IntersectionKind::Segment, OverlapShape::Segment,
                  {{{0.25, -0.5, 0}, interior(), at_corner(0)}, {{0.25, 0.5, 0}, interior(), at_corner(1)}});
}

TEST_CASE("touching at a corner gives a Point") {
  // A triangle standing on the square's centre.
  check_hand_case(kSquare, {{0, 0, 0}, {1, 0, 1}, {0, 1, 1}}, IntersectionKind::Point,
                  OverlapShape::Point, {{{0, 0, 0}, interior(), at_corner(0)}});
  // Corner on corner, the triangle going up and away.
  check_hand_case(kSquare, {{1, 1, 0}, {2, 1, 1}, {1, 2, 1}}, IntersectionKind::Point,
                  OverlapShape::Point, {{{1, 1, 0}, at_corner(2), at_corner(0)}});
  // The triangle's edge 1 lies on the square's plane (x + y = 2, z = 0) and touches the
  // square at its corner 2 only.
  check_hand_case(kSquare, {{2, 2, 2}, {2, 0, 0}, {0, 2, 0}}, IntersectionKind::Point,
                  OverlapShape::Point, {{{1, 1, 0}, at_corner(2), on_edge(1)}});
}

TEST_CASE("a corner on an edge gives a Point") {
  check_hand_case(kSquare, {{0, -1, 0}, {1, -2, 1}, {-1, -2, 1}}, IntersectionKind::Point,
                  OverlapShape::Point, {{{0, -1, 0}, on_edge(0), at_corner(0)}});
  // Edge across edge: the square's edge 1 (x = 1) and a vertical triangle's edge crossing it.
  check_hand_case(kSquare, {{0.5, 0, 0.5}, {1.5, 0, -0.5}, {1.5, 0, 0.5}}, IntersectionKind::Point,
                  OverlapShape::Point, {{{1, 0, 0}, on_edge(1), on_edge(0)}});
}

TEST_CASE("sharing an edge, or part of one") {
  // A tilted square hinged on the square's edge 0.
  check_hand_case(kSquare, {{1, -1, 0}, {-1, -1, 0}, {-1, -2, 1}, {1, -2, 1}},
                  IntersectionKind::Segment, OverlapShape::Segment,
                  {{{-1, -1, 0}, at_corner(0), at_corner(1)}, {{1, -1, 0}, at_corner(1), at_corner(0)}});
  // Sharing half of it.
  check_hand_case(kSquare, {{0, -1, 0}, {2, -1, 0}, {2, -2, 1}, {0, -2, 1}},
                  IntersectionKind::Segment, OverlapShape::Segment,
                  {{{0, -1, 0}, on_edge(0), at_corner(0)}, {{1, -1, 0}, at_corner(1), on_edge(0)}});
}

TEST_CASE("parallel planes, and a plane crossing the other polygon outside it, are Empty") {
  check_hand_case(kSquare, {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}}, IntersectionKind::Empty,
                  OverlapShape::Empty, {});
  check_hand_case(kSquare, {{0, 0, -1e-300}, {1, 0, -1e-300}, {1, 1, -1e-300}}, IntersectionKind::Empty,
                  OverlapShape::Empty, {});
  // The vertical square's plane y = 0 crosses the square, but the chords [-1, 1] and [5, 6]
  // on the x axis do not overlap.
  check_hand_case(kSquare, {{5, 0, -1}, {6, 0, -1}, {6, 0, 1}, {5, 0, 1}}, IntersectionKind::Empty,
                  OverlapShape::Empty, {});
  // Stopping just short: chord [1 + 2^-40, 2].
  const double e = std::ldexp(1.0, -40);
  check_hand_case(kSquare, {{1 + e, 0, -1}, {2, 0, -1}, {2, 0, 1}, {1 + e, 0, 1}}, IntersectionKind::Empty,
                  OverlapShape::Empty, {});
  // Touching the plane from above, but outside the square.
  check_hand_case(kSquare, {{2, 0, 0}, {3, 0, 1}, {2, 1, 1}}, IntersectionKind::Empty,
                  OverlapShape::Empty, {});
}

TEST_CASE("coplanar overlaps: polygon, shared edge, shared corner, disjoint") {
  // [0, 2]^2 overlaps the square in [0, 1]^2.
  check_hand_case(kSquare, {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}}, IntersectionKind::CoplanarOverlap,
                  OverlapShape::Polygon,
                  {{{0, 0, 0}, interior(), at_corner(0)},
                   {{0, 1, 0}, on_edge(2), on_edge(3)},
                   {{1, 0, 0}, on_edge(1), on_edge(0)},
                   {{1, 1, 0}, at_corner(2), interior()}});
  check_hand_case(kSquare, {{1, -1, 0}, {3, -1, 0}, {3, 1, 0}, {1, 1, 0}}, IntersectionKind::CoplanarOverlap,
                  OverlapShape::Segment,
                  {{{1, -1, 0}, at_corner(1), at_corner(0)}, {{1, 1, 0}, at_corner(2), at_corner(3)}});
  check_hand_case(kSquare, {{1, 1, 0}, {3, 1, 0}, {3, 3, 0}, {1, 3, 0}}, IntersectionKind::CoplanarOverlap,
                  OverlapShape::Point, {{{1, 1, 0}, at_corner(2), at_corner(0)}});
  check_hand_case(kSquare, {{2, 2, 0}, {3, 2, 0}, {3, 3, 0}}, IntersectionKind::CoplanarOverlap,
                  OverlapShape::Empty, {});
  // A triangle inside, clockwise: the overlap is the triangle, in the square's turn.
  check_hand_case(kSquare, {{0, 0, 0}, {-0.5, 0.5, 0}, {0.5, 0.5, 0}}, IntersectionKind::CoplanarOverlap,
                  OverlapShape::Polygon,
                  {{{-0.5, 0.5, 0}, interior(), at_corner(1)},
                   {{0, 0, 0}, interior(), at_corner(0)},
                   {{0.5, 0.5, 0}, interior(), at_corner(2)}});
  // A diamond cutting the square's four corners off: an octagon.
  const double t = 1.5;
  check_hand_case(kSquare, {{t, 0, 0}, {0, t, 0}, {-t, 0, 0}, {0, -t, 0}}, IntersectionKind::CoplanarOverlap,
                  OverlapShape::Polygon,
                  {{{-1, -0.5, 0}, on_edge(3), on_edge(2)},
                   {{-1, 0.5, 0}, on_edge(3), on_edge(1)},
                   {{-0.5, -1, 0}, on_edge(0), on_edge(2)},
                   {{-0.5, 1, 0}, on_edge(2), on_edge(1)},
                   {{0.5, -1, 0}, on_edge(0), on_edge(3)},
                   {{0.5, 1, 0}, on_edge(2), on_edge(0)},
                   {{1, -0.5, 0}, on_edge(1), on_edge(3)},
                   {{1, 0.5, 0}, on_edge(1), on_edge(0)}});
  // A tilted common plane (x + y + z = 1), where the projection is not the xy-plane.
  check_hand_case({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 0, 1}, {1, 0, 0}, {1, -1, 1}},
                  IntersectionKind::CoplanarOverlap, OverlapShape::Segment,
                  {{{0, 0, 1}, at_corner(2), at_corner(0)}, {{1, 0, 0}, at_corner(0), at_corner(1)}});
}

TEST_CASE("overlap polygon corners come in the first polygon's cyclic order") {
  const FracturePolygon p(kSquare), q(Corners{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}});
  const PolygonIntersection r = intersect_polygons(p, q);
  REQUIRE(r.polygon.size() == 4);
  // Counter-clockwise about +z like the square: (0,0) -> (1,0) -> (1,1) -> (0,1), from any start.
  std::size_t s = 0;
  while (s < 4 && r.polygon[s].rounded != Point3{0, 0, 0}) ++s;
  REQUIRE(s < 4);
  CHECK(r.polygon[(s + 1) % 4].rounded == Point3{1, 0, 0});
  CHECK(r.polygon[(s + 2) % 4].rounded == Point3{1, 1, 0});
  CHECK(r.polygon[(s + 3) % 4].rounded == Point3{0, 1, 0});
}

TEST_CASE("non-planar input: decisions use the lifted corners") {
  // Corner 2 is 1e-9 above the plane of the other three (accepted by the planarity
  // tolerance). The canonical plane passes through three corners, and the fourth is lifted
  // onto it, so the fracture is exactly planar and every intersection point is on it.
  const Corners pc = {{0, 0, 0}, {4, 0, 0}, {4, 4, 1e-9}, {0, 4, 0}};
  const FracturePolygon p(pc);
  REQUIRE_FALSE(p.is_exactly_planar());
  for (double x : {0.0, 1.0, 2.5, 4.0}) {
    const FracturePolygon q(Corners{{x, -1, -1}, {x, 5, -1}, {x, 5, 1}, {x, -1, 1}});
    const PolygonIntersection r = intersect_polygons(p, q);
    INFO("x = " << x);
    REQUIRE(r.kind == IntersectionKind::Segment);
    CHECK(compare_with_oracle(p, q, r) == "");
    for (std::size_t k = 0; k < 2; ++k) {
      CHECK(p.side(r.ends[k].exact) == Side::On);
      CHECK(q.side(r.ends[k].exact) == Side::On);
    }
  }
}

TEST_CASE("IntersectionKind and friends print") {
  CHECK(std::string(to_string(IntersectionKind::CoplanarOverlap)) == "coplanar overlap");
  CHECK(std::string(to_string(OverlapShape::Polygon)) == "polygon");
  CHECK(std::string(to_string(ContactKind::WithinTolerance)) == "within tolerance");
  CHECK(std::string(to_string(ContactSource::EdgeOnFace)) == "edge on face");
}

// ---------------------------------------------------------------------------------------
// Random and deliberately degenerate pairs. All coordinates are small dyadic rationals, so
// they are exact doubles and every polygon is exactly planar; degenerate configurations are
// made by rational interpolation between exactly representable points of the other plane.
// ---------------------------------------------------------------------------------------

namespace {

using Shape = std::vector<std::array<int, 2>>;
// Strictly convex lattice polygons, counter-clockwise.
const std::vector<Shape> kShapes = {
    {{0, 0}, {4, 0}, {0, 4}},
    {{0, 0}, {5, 1}, {2, 4}},
    {{0, 0}, {4, 0}, {4, 4}, {0, 4}},
    {{0, 0}, {4, 1}, {3, 4}, {-1, 3}},
    {{2, 0}, {4, 2}, {3, 4}, {1, 4}, {0, 2}},
    {{1, 0}, {3, 0}, {4, 2}, {3, 4}, {1, 4}, {0, 2}},
};

Point3 plus(const Point3& a, const Point3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Point3 minus(const Point3& a, const Point3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Point3 times(double s, const Point3& a) { return {s * a.x, s * a.y, s * a.z}; }

int draw_int(int lo, int hi) { return *rc::gen::inRange(lo, hi + 1); }
Point3 draw_vector(int lo, int hi) {
  return {double(draw_int(lo, hi)), double(draw_int(lo, hi)), double(draw_int(lo, hi))};
}
double draw_quarter(int lo, int hi) { return draw_int(lo, hi) / 4.0; }

// A lattice shape mapped by x a + y b, with its corner `at` placed on `origin`; reversed
// (clockwise) half of the time.
Corners draw_shape(const Point3& origin, const Point3& a, const Point3& b, bool corner_at_origin) {
  const Shape& s = kShapes[std::size_t(draw_int(0, int(kShapes.size()) - 1))];
  const std::size_t at = corner_at_origin ? std::size_t(draw_int(0, int(s.size()) - 1)) : 0;
  Corners c;
  for (const auto& xy : s) {
    const double x = xy[0] - (corner_at_origin ? s[at][0] : 0);
    const double y = xy[1] - (corner_at_origin ? s[at][1] : 0);
    c.push_back(plus(origin, plus(times(x, a), times(y, b))));
  }
  if (*rc::gen::arbitrary<bool>()) c = reversed(c);
  return rotated(c, std::size_t(draw_int(0, int(c.size()) - 1)));
}

Corners draw_generic(int spread) { return draw_shape(draw_vector(-spread, spread), draw_vector(-2, 2), draw_vector(-2, 2), false); }

// A point of the plane of q's first three corners, at dyadic parameters.
Point3 draw_on_plane(const Corners& q, int lo = -2, int hi = 6) {
  const double s = draw_quarter(lo, hi), t = draw_quarter(lo, hi);
  return plus(q[0], plus(times(s, minus(q[1], q[0])), times(t, minus(q[2], q[0]))));
}

enum PairType { Generic, CornerOnPlane, EdgeOnPlane, OnBoundary, Coplanar, Parallel, kPairTypes };
const char* kPairTypeNames[] = {"generic", "corner on plane", "edge on plane", "on boundary",
                                "coplanar", "parallel"};

struct Pair {
  Corners p, q;
  int type = Generic;
};

Pair draw_pair() {
  Pair r;
  r.type = draw_int(0, kPairTypes - 1);
  r.q = draw_generic(3);
  const Corners& q = r.q;
  switch (r.type) {
    case Generic: r.p = draw_generic(3); break;
    case CornerOnPlane: r.p = draw_shape(draw_on_plane(q), draw_vector(-2, 2), draw_vector(-2, 2), true); break;
    case EdgeOnPlane: {
      const Point3 x = draw_on_plane(q), y = draw_on_plane(q), w = draw_vector(-3, 3);
      r.p = *rc::gen::arbitrary<bool>() ? Corners{x, y, plus(y, w), plus(x, w)} : Corners{x, y, plus(x, w)};
      break;
    }
    case OnBoundary: {
      // A corner (and maybe the next one) on an edge line of q, or on a corner of q.
      const std::size_t k = std::size_t(draw_int(0, int(q.size()) - 1));
      const Point3 e = minus(q[(k + 1) % q.size()], q[k]);
      const Point3 x = plus(q[k], times(draw_quarter(0, 4), e));
      if (*rc::gen::arbitrary<bool>()) {
        r.p = draw_shape(x, draw_vector(-2, 2), draw_vector(-2, 2), true);
      } else {
        const Point3 y = plus(q[k], times(draw_quarter(-2, 6), e)), w = draw_vector(-3, 3);
        r.p = Corners{x, y, plus(y, w), plus(x, w)};
      }
      break;
    }
    case Coplanar: {
      const Point3 e1 = minus(q[1], q[0]), e2 = minus(q[2], q[0]);
      auto in_plane = [&] { return plus(times(draw_quarter(-4, 4), e1), times(draw_quarter(-4, 4), e2)); };
      r.p = draw_shape(draw_on_plane(q), in_plane(), in_plane(), *rc::gen::arbitrary<bool>());
      if (draw_int(0, 3) == 0) r.p = rotated(q, 1);  // the same polygon
      break;
    }
    case Parallel: {
      const Point3 e1 = minus(q[1], q[0]), e2 = minus(q[2], q[0]);
      auto in_plane = [&] { return plus(times(draw_quarter(-4, 4), e1), times(draw_quarter(-4, 4), e2)); };
      r.p = draw_shape(plus(draw_on_plane(q), draw_vector(-1, 1)), in_plane(), in_plane(), false);
      break;
    }
  }
  return r;
}

// The pair as fracture polygons; discards the draw when a polygon is invalid (collinear
// frame vectors and the like).
std::pair<FracturePolygon, FracturePolygon> polygons_of(const Pair& pr) {
  try {
    return {FracturePolygon(pr.p), FracturePolygon(pr.q)};
  } catch (const PolygonError&) {
    RC_DISCARD("degenerate polygon");
  }
}

}  // namespace

TEST_CASE("agrees with an independent computation in exact rationals") {
  rc::prop("random and degenerate pairs", [] {
    const Pair pr = draw_pair();
    const auto [p, q] = polygons_of(pr);
    const PolygonIntersection r = intersect_polygons(p, q);
    RC_TAG(kPairTypeNames[pr.type], std::string(to_string(r.kind)) + "/" + to_string(r.shape));
    RC_ASSERT(compare_with_oracle(p, q, r) == std::string());
    if (r.kind == IntersectionKind::Point || r.kind == IntersectionKind::Segment)
      for (std::size_t k = 0; k < r.count; ++k) {
        RC_ASSERT(p.side(r.ends[k].exact) == Side::On);
        RC_ASSERT(q.side(r.ends[k].exact) == Side::On);
      }
  });
}

TEST_CASE("symmetric: P with Q is Q with P, locations swapped") {
  rc::prop("swap", [] {
    const Pair pr = draw_pair();
    const auto [p, q] = polygons_of(pr);
    RC_ASSERT(compare_results(intersect_polygons(p, q), intersect_polygons(q, p), identity, identity, true) ==
              std::string());
  });
}

TEST_CASE("invariant under rotating either corner list") {
  rc::prop("rotate", [] {
    const Pair pr = draw_pair();
    const auto [p, q] = polygons_of(pr);
    const std::size_t i = std::size_t(draw_int(0, int(pr.p.size()) - 1));
    const std::size_t j = std::size_t(draw_int(0, int(pr.q.size()) - 1));
    const FracturePolygon pr_rot(rotated(pr.p, i)), qr_rot(rotated(pr.q, j));
    RC_ASSERT(compare_results(intersect_polygons(p, q), intersect_polygons(pr_rot, qr_rot),
                              rotation_map(p.size(), i), rotation_map(q.size(), j), false) == std::string());
  });
}

TEST_CASE("reversing a polygon changes only the edge and corner indices") {
  rc::prop("reverse", [] {
    const Pair pr = draw_pair();
    const auto [p, q] = polygons_of(pr);
    const bool first = *rc::gen::arbitrary<bool>();
    const FracturePolygon p2(first ? reversed(pr.p) : pr.p), q2(first ? pr.q : reversed(pr.q));
    const IndexMap mp = first ? reversal_map(p.size()) : IndexMap(identity);
    const IndexMap mq = first ? IndexMap(identity) : reversal_map(q.size());
    RC_ASSERT(compare_results(intersect_polygons(p, q), intersect_polygons(p2, q2), mp, mq, false) ==
              std::string());
  });
}

TEST_CASE("constructed degeneracies are found where they were put") {
  rc::prop("a corner on an edge or corner of the other, touching from one side", [] {
    const Corners qc = draw_generic(3);
    const std::size_t k = std::size_t(draw_int(0, int(qc.size()) - 1));
    const int quarters = draw_int(0, 3);  // 0: on corner k, else inside edge k
    const Point3 x = plus(qc[k], times(quarters / 4.0, minus(qc[(k + 1) % qc.size()], qc[k])));
    // The other two corners strictly on one side: w off the plane, then w scaled up and
    // moved parallel to the plane (along an edge of q), which keeps the side.
    const Point3 w = draw_vector(-3, 3);
    const Point3 along = minus(qc[1], qc[0]);
    const Point3 w2 = plus(times(1 + draw_int(0, 2), w), times(draw_int(-2, 2) + 0.5, along));
    const Corners pc = {x, plus(x, w), plus(x, w2)};
    const auto [p, q] = polygons_of({pc, qc, OnBoundary});
    const Side s1 = q.side(pc[1]), s2 = q.side(pc[2]);
    RC_PRE(s1 != Side::On);
    RC_ASSERT(s1 == s2);
    const PolygonIntersection r = intersect_polygons(p, q);
    RC_ASSERT(r.kind == IntersectionKind::Point);
    RC_ASSERT(r.ends[0].rounded == x);
    RC_ASSERT(r.ends[0].in_first == at_corner(0));
    RC_ASSERT(r.ends[0].in_second == (quarters == 0 ? at_corner(int(k)) : on_edge(int(k))));
  });
  rc::prop("an edge across the other's inside", [] {
    const Corners qc = draw_generic(3);
    // Barycentric (1/2, 1/4, 1/4) and (1/4, 1/2, 1/4) in the triangle of corners 0, 1, 2:
    // strictly inside q.
    const Point3 e1 = minus(qc[1], qc[0]), e2 = minus(qc[2], qc[0]);
    const Point3 x = plus(qc[0], plus(times(0.25, e1), times(0.25, e2)));
    const Point3 y = plus(qc[0], plus(times(0.5, e1), times(0.25, e2)));
    const Point3 w = draw_vector(-3, 3);
    const Corners pc = {x, y, plus(y, w), plus(x, w)};
    const auto [p, q] = polygons_of({pc, qc, EdgeOnPlane});
    RC_PRE(q.side(plus(x, w)) != Side::On);
    const PolygonIntersection r = intersect_polygons(p, q);
    RC_ASSERT(r.kind == IntersectionKind::Segment);
    const bool x_first = CGAL::compare_xyz(to_exact(x), to_exact(y)) == CGAL::SMALLER;
    RC_ASSERT(r.ends[0].rounded == (x_first ? x : y));
    RC_ASSERT(r.ends[1].rounded == (x_first ? y : x));
    RC_ASSERT(r.ends[0].in_first == at_corner(x_first ? 0 : 1));
    RC_ASSERT(r.ends[1].in_first == at_corner(x_first ? 1 : 0));
    RC_ASSERT(r.ends[0].in_second == interior());
    RC_ASSERT(r.ends[1].in_second == interior());
  });
}

// ---------------------------------------------------------------------------------------
// Contact within a distance tolerance
// ---------------------------------------------------------------------------------------

TEST_CASE("contact: an invalid tolerance is an input error") {
  const FracturePolygon p(kSquare), q(Corners{{0, 0, 1}, {1, 0, 2}, {0, 1, 2}});
  CHECK_THROWS_AS(find_polygon_contact(p, q, -1e-9), InputError);
  CHECK_THROWS_AS(find_polygon_contact(p, q, std::nan("")), InputError);
  CHECK_THROWS_AS(find_polygon_contact(p, q, HUGE_VAL), InputError);
  CHECK_NOTHROW(find_polygon_contact(p, q, 0.0));
}

TEST_CASE("contact: a T-termination lifted 1e-12 off the face") {
  const double h = 1e-12;
  const FracturePolygon p(kSquare);
  const FracturePolygon q(Corners{{-0.5, 0, h}, {0.5, 0, h}, {0.5, 0, 1}, {-0.5, 0, 1}});
  REQUIRE(intersect_polygons(p, q).is_empty());
  const PolygonContact c = find_polygon_contact(p, q, 1e-9);
  CHECK(c.kind == ContactKind::WithinTolerance);
  CHECK(c.intersection.is_empty());
  CHECK(c.contact.source == ContactSource::EdgeOnFace);
  CHECK(c.contact.polygon == 1);
  CHECK(c.contact.edge == 0);
  // The edge projected onto z = 0: exactly (-0.5, 0, 0) to (0.5, 0, 0).
  CHECK(c.contact.a == Point3{-0.5, 0, 0});
  CHECK(c.contact.b == Point3{0.5, 0, 0});
  CHECK(c.contact.offset_inexact == Approx(h).epsilon(1e-12));
  CHECK(c.closest.distance == Approx(h).epsilon(1e-12));
  // The other way round: the edge now belongs to the first polygon.
  const PolygonContact d = find_polygon_contact(q, p, 1e-9);
  CHECK(d.kind == ContactKind::WithinTolerance);
  CHECK(d.contact.polygon == 0);
  CHECK(d.contact.edge == 0);
  // Below the offset: apart, with the distance still measured.
  const PolygonContact e = find_polygon_contact(p, q, 0.5e-12);
  CHECK(e.kind == ContactKind::Apart);
  CHECK(e.contact.source == ContactSource::None);
  CHECK(e.closest.distance == Approx(h).epsilon(1e-12));
}

TEST_CASE("contact: a T-termination clipped by the face, and one crossing by rounding") {
  const FracturePolygon p(kSquare);
  // Twice as wide as the square and 3e-13 below it: the polygon crosses nothing (it is all
  // below), its edge's projection is clipped to x in [-1, 1].
  const double h = 3e-13;
  const FracturePolygon q(Corners{{-2, 0, -h}, {2, 0, -h}, {2, 0, -1}, {-2, 0, -1}});
  const PolygonContact c = find_polygon_contact(p, q, 1e-9);
  CHECK(c.kind == ContactKind::WithinTolerance);
  CHECK(c.contact.source == ContactSource::EdgeOnFace);
  CHECK(c.contact.a == Point3{-1, 0, 0});
  CHECK(c.contact.b == Point3{1, 0, 0});
  CHECK(c.contact.length_inexact() == 2.0);
  // Tilted so that one end is above and one below: exactly a (tiny) crossing, and the
  // contact still names the T-termination edge.
  const FracturePolygon t(Corners{{-0.5, 0, -h}, {0.5, 0, h}, {0.5, 0, 1}, {-0.5, 0, 1}});
  const PolygonContact d = find_polygon_contact(p, t, 1e-9);
  CHECK(d.kind == ContactKind::Intersecting);
  CHECK(d.intersection.kind == IntersectionKind::Segment);
  CHECK(d.contact.source == ContactSource::EdgeOnFace);
  CHECK(d.contact.length_inexact() == Approx(1.0).epsilon(1e-12));
  CHECK(d.closest.distance == 0);
  // With no tolerance the edge is not on the face: no contact segment.
  CHECK(find_polygon_contact(p, t, 0).contact.source == ContactSource::None);
}

TEST_CASE("contact: a near miss between two edges is a point contact") {
  const FracturePolygon p(kSquare);
  // The vertical square's chord on z = 0 starts at x = 1.02: 0.02 from the square's edge.
  const FracturePolygon q(Corners{{1.02, 0, -1}, {2, 0, -1}, {2, 0, 1}, {1.02, 0, 1}});
  const PolygonContact apart = find_polygon_contact(p, q, 0.019);
  CHECK(apart.kind == ContactKind::Apart);
  CHECK(apart.closest.distance == Approx(0.02).epsilon(1e-12));
  const PolygonContact near = find_polygon_contact(p, q, 0.021);
  CHECK(near.kind == ContactKind::WithinTolerance);
  CHECK(near.contact.source == ContactSource::ClosestApproach);
  CHECK(near.contact.a == near.contact.b);
  CHECK(near.contact.a.x == Approx(1.01));
  CHECK(near.contact.a.y == Approx(0).margin(1e-15));
  CHECK(near.contact.a.z == Approx(0).margin(1e-15));
  CHECK(near.closest.on_first.x == Approx(1.0));
  CHECK(near.closest.on_second.x == Approx(1.02));
}

TEST_CASE("contact: intersecting and parallel pairs") {
  const FracturePolygon p(kSquare);
  const FracturePolygon cross(Corners{{0, 0, -1}, {2, 0, -1}, {2, 0, 1}, {0, 0, 1}});
  const PolygonContact c = find_polygon_contact(p, cross, 0);
  CHECK(c.kind == ContactKind::Intersecting);
  CHECK(c.intersection.kind == IntersectionKind::Segment);
  CHECK(c.closest.distance == 0);
  CHECK(c.contact.source == ContactSource::None);
  // Parallel squares 0.5 apart, overlapping in projection: a corner over the face.
  const FracturePolygon above(Corners{{0, 0, 0.5}, {3, 0, 0.5}, {3, 3, 0.5}, {0, 3, 0.5}});
  const PolygonContact d = find_polygon_contact(p, above, 0.1);
  CHECK(d.kind == ContactKind::Apart);
  CHECK(d.closest.distance == 0.5);
  // Within 0.6: every edge of both is within tolerance of the other plane; the longest
  // clipped piece is a whole edge of the small square's overlap: length 1.
  const PolygonContact e = find_polygon_contact(p, above, 0.6);
  CHECK(e.kind == ContactKind::WithinTolerance);
  CHECK(e.contact.source == ContactSource::EdgeOnFace);
  CHECK(e.contact.length_inexact() == Approx(1.0));
}

namespace {

// A random point of a polygon: a convex combination of its corners (doubles).
Point3 draw_point_in(const Corners& c) {
  Point3 s{0, 0, 0};
  double total = 0;
  for (const Point3& x : c) {
    const double w = draw_int(0, 8);
    s = plus(s, times(w, x));
    total += w;
  }
  if (total == 0) return c[0];
  return times(1 / total, s);
}

double point_segment_distance(const Point3& x, const Point3& a, const Point3& b) {
  const Point3 d = minus(b, a);
  double t = dot_inexact(minus(x, a), d) / dot_inexact(d, d);
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return distance_inexact(x, plus(a, times(t, d)));
}

// Is x in the polygon, up to eps (inexact, for tests of inexact results)?
bool in_polygon_inexact(const FracturePolygon& p, const Point3& x, double eps) {
  if (std::fabs(dot_inexact(minus(x, p.plane().a()), p.normal_inexact())) > eps) return false;
  if (locate_in_polygon(p, x).where != PolygonLocation::Outside) return true;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (point_segment_distance(x, p.corner(k), p.corner(p.next(k))) <= eps) return true;
  return false;
}

}  // namespace

TEST_CASE("contact: the closest approach is attained and no sampled pair is closer") {
  rc::prop("random pairs", [] {
    const Pair pr = draw_pair();
    const auto [p, q] = polygons_of(pr);
    const PolygonContact c = find_polygon_contact(p, q, 0);
    RC_ASSERT((c.kind == ContactKind::Intersecting) == !intersect_polygons(p, q).is_empty());
    if (c.kind == ContactKind::Intersecting) {
      RC_ASSERT(c.closest.distance == 0.0);
      return;
    }
    const double eps = 1e-9;
    const double d = c.closest.distance;
    RC_ASSERT(d > 0);
    RC_ASSERT(in_polygon_inexact(p, c.closest.on_first, eps));
    RC_ASSERT(in_polygon_inexact(q, c.closest.on_second, eps));
    RC_ASSERT(std::fabs(distance_inexact(c.closest.on_first, c.closest.on_second) - d) <= eps);
    for (int s = 0; s < 20; ++s)
      RC_ASSERT(distance_inexact(draw_point_in(pr.p), draw_point_in(pr.q)) >= d - eps);
    // Symmetric, and the tolerance splits at the distance.
    RC_ASSERT(std::fabs(find_polygon_contact(q, p, 0).closest.distance - d) <= eps);
    RC_ASSERT(find_polygon_contact(p, q, 0.99 * d).kind == ContactKind::Apart);
    RC_ASSERT(find_polygon_contact(p, q, 1.01 * d).kind == ContactKind::WithinTolerance);
  });
}

TEST_CASE("contact: an edge shifted off the other's face by 2^-30 is found as a T") {
  rc::prop("shifted T-termination", [] {
    const Corners qc = draw_generic(3);
    const Point3 e1 = minus(qc[1], qc[0]), e2 = minus(qc[2], qc[0]);
    const Point3 x = plus(qc[0], plus(times(0.25, e1), times(0.25, e2)));  // inside q
    const Point3 y = draw_on_plane(qc, -4, 8);                               // anywhere
    const Point3 w = draw_vector(-3, 3);
    const Corners touching = {x, y, plus(y, w), plus(x, w)};
    const double eps = std::ldexp(1.0, -30);
    Corners shifted;
    for (const Point3& c : touching) shifted.push_back(plus(c, times(eps, w)));
    const auto [p0, q] = polygons_of({touching, qc, EdgeOnPlane});
    const FracturePolygon p(shifted);
    const Side side = q.side(plus(x, w));
    RC_PRE(side != Side::On);
    // The touching version meets q exactly along the part of [x, y] in q; the shifted one
    // does not meet it at all.
    const PolygonIntersection r0 = intersect_polygons(p0, q);
    RC_ASSERT(r0.kind == IntersectionKind::Segment);
    RC_ASSERT(intersect_polygons(p, q).is_empty());
    const double offset = eps * std::fabs(dot_inexact(w, q.normal_inexact()));
    const PolygonContact c = find_polygon_contact(p, q, 2 * offset);
    RC_ASSERT(c.kind == ContactKind::WithinTolerance);
    RC_ASSERT(c.contact.source == ContactSource::EdgeOnFace);
    RC_ASSERT(c.contact.polygon == 0);
    RC_ASSERT(c.contact.edge == 0);
    RC_ASSERT(std::fabs(c.contact.offset_inexact - offset) <= 1e-9 * offset);
    RC_ASSERT(std::fabs(c.closest.distance - offset) <= 1e-9 * offset);
    // The contact is the touching intersection, moved by the tangential part of the shift.
    // (Where [x, y] leaves q the shift can be magnified by a shallow angle with q's edge.)
    const double slack = 1e-6;
    const bool same_order = distance_inexact(c.contact.a, r0.ends[0].rounded) <
                            distance_inexact(c.contact.a, r0.ends[1].rounded);
    RC_ASSERT(distance_inexact(c.contact.a, r0.ends[same_order ? 0 : 1].rounded) <= slack);
    RC_ASSERT(distance_inexact(c.contact.b, r0.ends[same_order ? 1 : 0].rounded) <= slack);
    // Half the offset: apart.
    RC_ASSERT(find_polygon_contact(p, q, 0.5 * offset).kind == ContactKind::Apart);
  });
}

// ---------------------------------------------------------------------------------------
// The Berre et al. (2021) benchmark networks, read from their CSV files as published, and
// compared with the pairwise analysis shipped next to them (caseN_geometry_stats.json).
// ---------------------------------------------------------------------------------------

namespace {

using PairKey = std::pair<int, int>;
using PairSet = std::set<PairKey>;

PairKey key(int i, int j) { return {std::min(i, j), std::max(i, j)}; }

struct Network {
  std::vector<FracturePolygon> fractures;
  nlohmann::json stats;
  double diagonal = 0;
};

Network load_case(int n) {
  const std::string dir = std::string(DFNKIT_TEST_DATA) + "/berre2021/";
  const dfn::test::CsvNetwork csv = dfn::test::read_csv_polygons(dir + "csv/case" + std::to_string(n) + ".csv");
  Network net;
  for (std::size_t f = 0; f < csv.fractures.size(); ++f) {
    try {
      net.fractures.emplace_back(csv.fractures[f]);
    } catch (const PolygonError& e) {
      FAIL("case " << n << " fracture " << f << ": " << e.what());
    }
  }
  std::ifstream in(dir + "case" + std::to_string(n) + "_geometry_stats.json");
  REQUIRE(in);
  net.stats = nlohmann::json::parse(in);
  const auto& d = csv.domain;
  net.diagonal = std::sqrt((d[3] - d[0]) * (d[3] - d[0]) + (d[4] - d[1]) * (d[4] - d[1]) +
                           (d[5] - d[2]) * (d[5] - d[2]));
  REQUIRE(net.fractures.size() == net.stats["n_fractures"].get<std::size_t>());
  REQUIRE(net.diagonal == Approx(net.stats["domain_diag"].get<double>()).epsilon(1e-12));
  return net;
}

struct Survey {
  std::map<PairKey, PolygonContact> contact;  // every pair i < j
  PairSet touching;      // Intersecting or WithinTolerance
  PairSet exact;         // Intersecting
  PairSet edge_on_face;  // touching with an EdgeOnFace contact segment
  PairSet crossing;      // Intersecting without one
};

Survey survey(const Network& net, double tol) {
  Survey s;
  const int n = int(net.fractures.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const PolygonContact c = find_polygon_contact(net.fractures[std::size_t(i)], net.fractures[std::size_t(j)], tol);
      if (c.kind != ContactKind::Apart) s.touching.insert({i, j});
      if (c.kind == ContactKind::Intersecting) s.exact.insert({i, j});
      if (c.kind != ContactKind::Apart && c.contact.source == ContactSource::EdgeOnFace) s.edge_on_face.insert({i, j});
      if (c.kind == ContactKind::Intersecting && c.contact.source != ContactSource::EdgeOnFace) s.crossing.insert({i, j});
      s.contact.emplace(PairKey{i, j}, c);
    }
  return s;
}

// Length of the contact we would mesh: the T edge's piece, else the exact segment.
double contact_length(const PolygonContact& c) {
  if (c.contact.source == ContactSource::EdgeOnFace) return c.contact.length_inexact();
  if (c.intersection.shape == OverlapShape::Segment)
    return distance_inexact(c.intersection.ends[0].rounded, c.intersection.ends[1].rounded);
  return 0;
}
std::pair<Point3, Point3> contact_ends(const PolygonContact& c) {
  if (c.contact.source == ContactSource::EdgeOnFace) return {c.contact.a, c.contact.b};
  return {c.intersection.ends[0].rounded, c.intersection.ends[1].rounded};
}

Point3 point_of(const nlohmann::json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }

std::string str(const PairSet& s) {
  std::string out;
  for (const auto& [i, j] : s) out += "(" + std::to_string(i) + "," + std::to_string(j) + ") ";
  return out;
}

// Checks the survey against the stats file: the number of contacts and their kinds, every
// pair it names as intersecting, every pair it names as closest non-intersecting, and the
// lengths and ends it gives, up to 1e-8 of the domain diagonal: its analysis extends each
// segment by a tolerance of 1e-9 of the diagonal, which grows where the segment meets an
// edge at a shallow angle.
double length_diff = 0;  // largest |stats length - ours| / diagonal seen, for the report

void check_against_stats(const Network& net, const Survey& s, double tol) {
  const auto& st = net.stats;
  const double slack = 1e-8 * net.diagonal;
  INFO("touching: " << str(s.touching));
  CHECK(s.touching.size() == st["n_intersections"].get<std::size_t>());
  CHECK(s.crossing.size() == st["n_intersections_by_kind"]["crossing"].get<std::size_t>());
  CHECK(s.edge_on_face.size() == st["n_intersections_by_kind"]["edge_on_face"].get<std::size_t>());
  CHECK(st["n_intersections_by_kind"]["point"].get<int>() == 0);

  auto check_segment_entry = [&](const nlohmann::json& e) {
    const PairKey k = key(e["i"].get<int>(), e["j"].get<int>());
    INFO("pair (" << k.first << "," << k.second << ") " << e.dump());
    REQUIRE(s.touching.count(k) == 1);
    const std::string kind = e["kind"].get<std::string>();
    CHECK((kind == "edge_on_face" ? s.edge_on_face : s.crossing).count(k) == 1);
    const PolygonContact& c = s.contact.at(k);
    const double diff = e["length"].get<double>() - contact_length(c);
    CHECK(std::fabs(diff) <= slack);
    length_diff = std::max(length_diff, std::fabs(diff) / net.diagonal);
    if (e.contains("a")) {
      const auto [a, b] = contact_ends(c);
      const Point3 ea = point_of(e["a"]), eb = point_of(e["b"]);
      const bool same = distance_inexact(a, ea) < distance_inexact(a, eb);
      CHECK(distance_inexact(a, same ? ea : eb) <= slack);
      CHECK(distance_inexact(b, same ? eb : ea) <= slack);
    }
  };
  for (const auto& e : st["contacts_not_crossing"]) check_segment_entry(e);
  for (const auto& e : st["shortest_intersections"]) check_segment_entry(e);
  for (const auto& e : st["smallest_angle_intersections"]) check_segment_entry(e);
  for (const char* list : {"isect_end_near_edge_not_vertex", "isect_end_near_vertex"})
    for (const auto& e : st[list]) CHECK(s.touching.count(key(e["pair"][0].get<int>(), e["pair"][1].get<int>())) == 1);
  for (const auto& e : st["closest_intersection_segments_same_fracture"]) {
    CHECK(s.touching.count(key(e["p1"][0].get<int>(), e["p1"][1].get<int>())) == 1);
    CHECK(s.touching.count(key(e["p2"][0].get<int>(), e["p2"][1].get<int>())) == 1);
  }
  for (const char* list : {"closest_nonintersecting", "near_parallel_close_pairs"})
    for (const auto& e : st[list]) {
      const PairKey k = key(e["i"].get<int>(), e["j"].get<int>());
      const double dist = e["dist"].get<double>();
      INFO(list << " pair (" << k.first << "," << k.second << ") dist " << dist);
      const PolygonContact& c = s.contact.at(k);
      CHECK(c.kind == (dist <= tol ? ContactKind::WithinTolerance : ContactKind::Apart));
      CHECK(c.closest.distance == Approx(dist).epsilon(1e-9));
    }
  // Every exact answer agrees with the rational oracle (on the lifted corners).
  for (const auto& [k, c] : s.contact) {
    INFO("pair (" << k.first << "," << k.second << ")");
    CHECK(compare_with_oracle(net.fractures[std::size_t(k.first)], net.fractures[std::size_t(k.second)],
                              c.intersection) == "");
  }
}

}  // namespace

TEST_CASE("benchmark case 2: 27 contacts (9 crossings, 18 T), all exact") {
  const Network net = load_case(2);
  const double tol = 1e-9 * net.diagonal;
  const Survey s = survey(net, tol);
  check_against_stats(net, s, tol);
  // Coordinates like 0.5 and 0.75 are exact doubles: every contact is exactly realised.
  CHECK(s.exact == s.touching);
  // The T-contacts listed by the stats file are exactly on the face: offset 0.
  for (const auto& k : s.edge_on_face) CHECK(s.contact.at(k).contact.offset_inexact == 0);
}

TEST_CASE("benchmark case 3: 7 contacts, and the 0.02 near miss only above 0.02") {
  const Network net = load_case(3);
  const double tol = 1e-9 * net.diagonal;
  const Survey s = survey(net, tol);
  check_against_stats(net, s, tol);
  // The stats file lists the five closest non-intersecting pairs, sorted; the two at 0.02
  // are the only ones below its third (0.06).
  const auto& close = net.stats["closest_nonintersecting"];
  REQUIRE(close[2]["dist"].get<double>() > 0.05);
  PairSet near_miss = {key(close[0]["i"].get<int>(), close[0]["j"].get<int>()),
                       key(close[1]["i"].get<int>(), close[1]["j"].get<int>())};
  CHECK(near_miss.count({0, 3}) == 1);
  const Survey below = survey(net, 0.0199);
  const Survey above = survey(net, 0.0201);
  CHECK(below.touching == s.touching);
  PairSet expected = s.touching;
  expected.insert(near_miss.begin(), near_miss.end());
  CHECK(above.touching == expected);
  for (const auto& k : near_miss) {
    const PolygonContact& c = above.contact.at(k);
    CHECK(c.kind == ContactKind::WithinTolerance);
    CHECK(c.contact.source != ContactSource::None);
    CHECK(c.closest.distance == Approx(0.02).epsilon(1e-12));
  }
  // Fracture 3's edge y = 1 runs 0.02 below fracture 0's plane z = 0.5, over its face: a
  // T-termination that missed by 0.02, whose projection is that edge on z = 0.5.
  const PolygonContact& t = above.contact.at({0, 3});
  CHECK(t.contact.source == ContactSource::EdgeOnFace);
  CHECK(t.contact.polygon == 1);
  CHECK(t.contact.offset_inexact == Approx(0.02).epsilon(1e-12));
  CHECK(t.contact.a.y == Approx(1.0).epsilon(1e-15));
  CHECK(t.contact.a.z == Approx(0.5).epsilon(1e-15));
  CHECK(t.contact.length_inexact() == Approx(0.9).epsilon(1e-14));
}

TEST_CASE("benchmark case 4: 106 contacts (61 crossings, 45 T) within 1e-6 m") {
  const Network net = load_case(4);
  const double tol = 1e-6;
  const Survey s = survey(net, tol);
  check_against_stats(net, s, tol);
  // What rounding did to the 45 T-terminations: how many are exactly disjoint, and how far
  // their edges are from the other plane.
  int exactly_empty = 0, crossing_by_rounding = 0, on_plane = 0;
  double min_offset = HUGE_VAL, max_offset = 0, min_gap = HUGE_VAL, max_gap = 0;
  for (const auto& k : s.edge_on_face) {
    const PolygonContact& c = s.contact.at(k);
    const double off = c.contact.offset_inexact;
    if (off == 0) ++on_plane;
    else min_offset = std::min(min_offset, off), max_offset = std::max(max_offset, off);
    if (c.kind == ContactKind::WithinTolerance) {
      ++exactly_empty;
      min_gap = std::min(min_gap, c.closest.distance);
      max_gap = std::max(max_gap, c.closest.distance);
      CHECK(c.closest.distance <= off * (1 + 1e-9));  // the piece's own end is that close
    } else {
      ++crossing_by_rounding;
    }
  }
  std::cout << std::defaultfloat << std::setprecision(3) << "case 4: " << s.touching.size() << " contacts within " << tol << " m: " << s.exact.size()
            << " exact (" << s.crossing.size() << " crossings), " << s.edge_on_face.size() << " T-terminations: "
            << exactly_empty << " exactly empty, " << crossing_by_rounding << " exactly intersecting, " << on_plane
            << " with the edge exactly on the plane.\n  T edge offsets from the other plane (nonzero): "
            << min_offset << " .. " << max_offset << " m; gaps of the exactly empty ones: " << min_gap << " .. "
            << max_gap << " m\n  largest |stats length - ours| over the listed segments: " << length_diff
            << " x diagonal\n";
  // The benchmark's README: the T edges sit between 4.5e-16 and 1.3e-11 m off the plane.
  CHECK(max_offset <= 1.3e-11 * 1.05);
  CHECK(min_offset >= 4.5e-16 * 0.5);
  CHECK(exactly_empty > 0);
  // Nothing else is anywhere near: the closest non-touching pair is 2.9 m apart.
  CHECK(survey(net, 1.0).touching == s.touching);
}
