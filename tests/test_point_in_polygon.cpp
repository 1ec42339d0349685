// Tests of point_in_polygon.h: locate_in_polygon for doubles and for exact points, against
// the rational reference, with points built exactly on edges and corners.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <cmath>
#include <limits>
#include <vector>

#include "dfnkit/kernel/exact.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/point_in_polygon.h"
#include "support/exact_reference.h"
#include "support/generators.h"

using namespace dfn::kernel;
namespace ref = dfn::reference;
namespace tg = dfn::testgen;

namespace {

using Corners = std::vector<Point3>;

ref::LocationResult to_ref(const PointLocation& l) {
  switch (l.where) {
    case PolygonLocation::Outside: return {ref::Location::Outside, l.index};
    case PolygonLocation::Interior: return {ref::Location::Interior, l.index};
    case PolygonLocation::OnEdge: return {ref::Location::OnEdge, l.index};
    case PolygonLocation::OnCorner: return {ref::Location::OnCorner, l.index};
  }
  return {};
}

ref::Polygon reference_of(const FracturePolygon& fp) {
  return ref::Polygon(fp.corners(), fp.plane().a(), fp.plane().b(), fp.plane().c(),
                      fp.projection_axis());
}

ref::QPoint to_q(const ExactPoint3& p) {
  return {ref::Q(CGAL::exact(p.x())), ref::Q(CGAL::exact(p.y())), ref::Q(CGAL::exact(p.z()))};
}

ExactPoint3 to_exact_point(const ref::QPoint& p) {
  return ExactPoint3(ExactNumber(p.x), ExactNumber(p.y), ExactNumber(p.z));
}

Corners scaled(const Corners& c, int e) {
  Corners out;
  for (const Point3& p : c) out.push_back({std::ldexp(p.x, e), std::ldexp(p.y, e), std::ldexp(p.z, e)});
  return out;
}

Point3 scaled(const Point3& p, int e) {
  return {std::ldexp(p.x, e), std::ldexp(p.y, e), std::ldexp(p.z, e)};
}

const PointLocation kInterior{PolygonLocation::Interior, -1};
const PointLocation kOutside{PolygonLocation::Outside, -1};
PointLocation edge(int k) { return {PolygonLocation::OnEdge, k}; }
PointLocation corner(int k) { return {PolygonLocation::OnCorner, k}; }

}  // namespace

namespace dfn::kernel {
std::ostream& operator<<(std::ostream& os, const PointLocation& l) {
  return os << to_string(l.where) << ' ' << l.index;
}
}  // namespace dfn::kernel

TEST_CASE("locate_in_polygon: unit square, every kind of location") {
  const Corners sq = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (bool cw : {false, true}) {
    Corners c = sq;
    if (cw) c = {sq[0], sq[3], sq[2], sq[1]};  // clockwise: edge k now runs c[k] -> c[k+1]
    const FracturePolygon fp(c);
    CAPTURE(cw);
    CHECK(locate_in_polygon(fp, Point3{0.5, 0.5, 0}) == kInterior);
    CHECK(locate_in_polygon(fp, Point3{0.25, 0.75, 0}) == kInterior);
    for (int k = 0; k < 4; ++k) {
      const Point3 a = c[k], b = c[(k + 1) % 4];
      CHECK(locate_in_polygon(fp, a) == corner(k));
      CHECK(locate_in_polygon(fp, Point3{(a.x + b.x) / 2, (a.y + b.y) / 2, 0}) == edge(k));
      CHECK(locate_in_polygon(fp, Point3{0.75 * a.x + 0.25 * b.x, 0.75 * a.y + 0.25 * b.y, 0}) ==
            edge(k));
      // Beyond the ends of the edge, on its line: outside.
      CHECK(locate_in_polygon(fp, Point3{2 * b.x - a.x, 2 * b.y - a.y, 0}) == kOutside);
    }
    CHECK(locate_in_polygon(fp, Point3{2, 2, 0}) == kOutside);
    CHECK(locate_in_polygon(fp, Point3{-1e-300, 0.5, 0}) == kOutside);
    CHECK(locate_in_polygon(fp, Point3{1e-300, 0.5, 0}) == kInterior);
    CHECK(locate_in_polygon(fp, Point3{0.5, -std::numeric_limits<double>::denorm_min(), 0}) ==
          kOutside);
    // Off the plane: the projection along z is located.
    CHECK(locate_in_polygon(fp, Point3{0.5, 0.5, 7}) == kInterior);
    CHECK(locate_in_polygon(fp, Point3{1, 1, -3}) == corner(cw ? 2 : 2));
  }
}

TEST_CASE("locate_in_polygon: a triangle, corner 0 and the closing edge") {
  const FracturePolygon fp({{0, 0, 5}, {4, 0, 5}, {0, 4, 5}});
  CHECK(locate_in_polygon(fp, Point3{0, 0, 5}) == corner(0));
  CHECK(locate_in_polygon(fp, Point3{4, 0, 5}) == corner(1));
  CHECK(locate_in_polygon(fp, Point3{0, 4, 5}) == corner(2));
  CHECK(locate_in_polygon(fp, Point3{2, 0, 5}) == edge(0));
  CHECK(locate_in_polygon(fp, Point3{2, 2, 5}) == edge(1));
  CHECK(locate_in_polygon(fp, Point3{0, 2, 5}) == edge(2));
  CHECK(locate_in_polygon(fp, Point3{1, 1, 5}) == kInterior);
  CHECK(locate_in_polygon(fp, Point3{0, -1, 5}) == kOutside);
}

TEST_CASE("locate_in_polygon: doubles against the reference") {
  rc::prop("exact degenerate points on integer polygons", [] {
    const tg::PolygonSample s = *tg::integer_convex_polygon();
    const FracturePolygon fp(s.corners);
    const ref::Polygon rp = reference_of(fp);
    int edges = 0, corners = 0;
    for (int i = 0; i < 8; ++i) {
      const Point3 p = *tg::point_near_plane(s.corners);
      const PointLocation got = locate_in_polygon(fp, p);
      RC_ASSERT(to_ref(got) == rp.locate(p));
      edges += got.where == PolygonLocation::OnEdge;
      corners += got.where == PolygonLocation::OnCorner;
    }
    RC_CLASSIFY(edges > 0, "some point on an edge");
    RC_CLASSIFY(corners > 0, "some point on a corner");
  });
  rc::prop("random points on polygons of any placement", [] {
    const tg::PolygonSample s = *tg::any_convex_polygon();
    const FracturePolygon fp(s.corners);
    const ref::Polygon rp = reference_of(fp);
    for (int i = 0; i < 6; ++i) {
      const Point3& k = s.corners[*tg::uniform<std::size_t>(0, s.corners.size() - 1)];
      const Point3 p = *rc::gen::oneOf(tg::point_one_scale(), tg::ulp_neighbour(k, 2),
                                       rc::gen::just(k));
      RC_ASSERT(to_ref(locate_in_polygon(fp, p)) == rp.locate(p));
    }
    // Each corner is found as itself, also when the polygon is not exactly planar.
    for (std::size_t k = 0; k < fp.size(); ++k)
      RC_ASSERT(locate_in_polygon(fp, fp.corner(k)) == corner(int(k)));
  });
  rc::prop("scaled by 2^+-1000", [] {
    const tg::PolygonSample s = *tg::integer_convex_polygon();
    const int e = *rc::gen::element(1000, -1000, 960);
    const Corners c = scaled(s.corners, e);
    const FracturePolygon fp(c);
    const FracturePolygon f1(s.corners);
    for (int i = 0; i < 5; ++i) {
      const Point3 p = *tg::point_near_plane(s.corners);
      RC_ASSERT(locate_in_polygon(fp, scaled(p, e)) == locate_in_polygon(f1, p));
      RC_ASSERT(to_ref(locate_in_polygon(fp, scaled(p, e))) == reference_of(fp).locate(scaled(p, e)));
    }
  });
  rc::prop("one ulp off an edge point", [] {
    const tg::PolygonSample s = *tg::integer_convex_polygon();
    const FracturePolygon fp(s.corners);
    const ref::Polygon rp = reference_of(fp);
    const std::size_t k = *tg::uniform<std::size_t>(0, s.corners.size() - 1);
    const Point3 on = tg::on_edge_line(s.corners, k, ref::Q(1) / ref::Q(2));
    RC_ASSERT(locate_in_polygon(fp, on) == edge(int(k)));
    const Point3 p = *tg::ulp_neighbour(on, 1);
    RC_ASSERT(to_ref(locate_in_polygon(fp, p)) == rp.locate(p));
  });
}

TEST_CASE("locate_in_polygon: exact points against the reference") {
  rc::prop("lifted corners, rational points on lifted edges, inside and outside", [] {
    const tg::PolygonSample s = *tg::any_convex_polygon();
    const FracturePolygon fp(s.corners);
    const ref::Polygon rp = reference_of(fp);
    const std::size_t n = fp.size();
    for (std::size_t k = 0; k < n; ++k) {
      // The lifted corner (exact, on the plane) is corner k.
      RC_ASSERT(locate_in_polygon(fp, fp.lifted_corner(k)) == corner(int(k)));
      RC_ASSERT(to_q(fp.lifted_corner(k)) == rp.corners[k]);
      // A third of the way along the lifted edge: not a double, on edge k.
      const ref::QPoint third = ref::lerp(rp.corners[k], rp.corners[(k + 1) % n], ref::Q(1) / 3);
      RC_ASSERT(locate_in_polygon(fp, to_exact_point(third)) == edge(int(k)));
      // Beyond the ends, along the edge's line: outside.
      const ref::QPoint beyond = ref::lerp(rp.corners[k], rp.corners[(k + 1) % n], ref::Q(4) / 3);
      RC_ASSERT(locate_in_polygon(fp, to_exact_point(beyond)) == kOutside);
    }
    // Centroid of three lifted corners: interior.
    const ref::QPoint cen = ref::scale(
        ref::Q(1) / 3, ref::add(rp.corners[0], ref::add(rp.corners[1], rp.corners[2])));
    RC_ASSERT(locate_in_polygon(fp, to_exact_point(cen)) == kInterior);
    // Random rational points of the plane: affine combinations of lifted corners.
    for (int i = 0; i < 5; ++i) {
      const ref::Q l = ref::Q(*tg::uniform(-9, 9)) / 7, m = ref::Q(*tg::uniform(-9, 9)) / 5;
      const ref::QPoint p = ref::add(
          rp.corners[0], ref::add(ref::scale(l, ref::sub(rp.corners[1], rp.corners[0])),
                                  ref::scale(m, ref::sub(rp.corners[n - 1], rp.corners[0]))));
      RC_ASSERT(rp.plane.side(p) == 0);
      RC_ASSERT(to_ref(locate_in_polygon(fp, to_exact_point(p))) == rp.locate(p));
    }
  });
  rc::prop("exact and double overloads agree on doubles", [] {
    const tg::PolygonSample s = *tg::integer_convex_polygon();
    const FracturePolygon fp(s.corners);
    for (int i = 0; i < 5; ++i) {
      const Point3 p = *tg::point_near_plane(s.corners);
      RC_ASSERT(locate_in_polygon(fp, to_exact(p)) == locate_in_polygon(fp, p));
    }
  });
}

TEST_CASE("locate_in_polygon: non-planar polygon is the polygon of its lifted corners") {
  // Square with corner 1 off the plane of corners 0, 2, 3 by 2^-20 along z (within the
  // default tolerance): plane z = -2^-21 (x - y); corner 1 (2, 0, 0) lifts to (2, 0, -2^-20).
  const double h = std::ldexp(1.0, -20);
  const FracturePolygon fp({{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, h}});
  REQUIRE_FALSE(fp.is_exactly_planar());
  REQUIRE(fp.projection_axis() == 2);
  REQUIRE(fp.plane_corners() == std::array<std::size_t, 3>{0, 2, 3});
  const Point3 lifted{2, 0, -h};
  CHECK(fp.side(lifted) == Side::On);
  CHECK(to_q(fp.lifted_corner(1)) == ref::to_q(lifted));
  CHECK(locate_in_polygon(fp, lifted) == corner(1));
  CHECK(locate_in_polygon(fp, Point3{2, 0, 0}) == corner(1));  // same projection
  CHECK(locate_in_polygon(fp, Point3{2, 1, -h / 2}) == edge(1));
  CHECK(locate_in_polygon(fp, Point3{1, 0, -h / 2}) == edge(0));
  CHECK(locate_in_polygon(fp, Point3{1, 1, 0}) == kInterior);
}
