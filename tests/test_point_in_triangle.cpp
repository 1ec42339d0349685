// Tests of point_in_triangle.h: locate_in_triangle in triangles of every coordinate plane and
// of tilted planes, every location (interior, each edge, each corner, outside, on an edge's
// line beyond it), clockwise triangles, flat triangles (no interior: Outside), and
// RapidCheck cross-checks against a rational reference written from the definition (signs
// of the exact normal against each edge, corners by equality).

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/point_in_triangle.h"
#include "support/exact_reference.h"
#include "support/generators.h"

using namespace dfn::kernel;
namespace ref = dfn::reference;
namespace tg = dfn::testgen;

namespace {

using Triangle = std::array<Point3, 3>;

PointLocation reference(const Triangle& tri, const Point3& q) {
  const ref::QPoint V[3] = {ref::to_q(tri[0]), ref::to_q(tri[1]), ref::to_q(tri[2])};
  const ref::QPoint Q = ref::to_q(q);
  const ref::QPoint n = ref::cross(ref::sub(V[1], V[0]), ref::sub(V[2], V[0]));
  if (ref::sign(n.x) == 0 && ref::sign(n.y) == 0 && ref::sign(n.z) == 0) return {PolygonLocation::Outside, -1};
  int w[3];
  for (int k = 0; k < 3; ++k) {
    w[k] = ref::sign(ref::dot(n, ref::cross(ref::sub(V[(k + 1) % 3], V[k]), ref::sub(Q, V[k]))));
    if (w[k] < 0) return {PolygonLocation::Outside, -1};
  }
  for (int k = 0; k < 3; ++k)
    if (Q == V[k]) return {PolygonLocation::OnCorner, k};
  for (int k = 0; k < 3; ++k)
    if (w[k] == 0) return {PolygonLocation::OnEdge, k};
  return {PolygonLocation::Interior, -1};
}

void check(const Triangle& tri, const Point3& q, PointLocation expected) {
  CAPTURE(q.x, q.y, q.z);
  const PointLocation got = locate_in_triangle(tri[0], tri[1], tri[2], q);
  CHECK(to_string(got.where) == std::string(to_string(expected.where)));
  CHECK(got.index == expected.index);
  CHECK(reference(tri, q) == expected);
}

const PointLocation kInterior{PolygonLocation::Interior, -1};
const PointLocation kOutside{PolygonLocation::Outside, -1};
PointLocation edge(int k) { return {PolygonLocation::OnEdge, k}; }
PointLocation corner(int k) { return {PolygonLocation::OnCorner, k}; }

// The triangle (0,0) (4,0) (0,4) of coordinates (u, v) placed in the plane w = 0 with w on
// axis `w_axis`, u on (w_axis + 1) % 3 and v on (w_axis + 2) % 3.
Point3 in_plane(int w_axis, double u, double v) {
  double c[3];
  c[w_axis] = 0;
  c[(w_axis + 1) % 3] = u;
  c[(w_axis + 2) % 3] = v;
  return {c[0], c[1], c[2]};
}

}  // namespace

TEST_CASE("locate_in_triangle: every location, in each coordinate plane") {
  for (int w = 0; w < 3; ++w) {
    CAPTURE(w);
    auto P = [&](double u, double v) { return in_plane(w, u, v); };
    const Triangle tri = {P(0, 0), P(4, 0), P(0, 4)};
    check(tri, P(1, 1), kInterior);
    check(tri, P(2, 0), edge(0));
    check(tri, P(2, 2), edge(1));
    check(tri, P(0, 2), edge(2));
    for (int k = 0; k < 3; ++k) check(tri, tri[k], corner(k));
    check(tri, P(3, 3), kOutside);
    check(tri, P(-1, 1), kOutside);
    check(tri, P(5, 0), kOutside);   // on edge 0's line, beyond corner 1
    check(tri, P(-2, 6), kOutside);  // on edge 1's line, beyond corner 2
    check(tri, P(1, std::nextafter(0.0, 1.0)), kInterior);
    check(tri, P(1, std::nextafter(0.0, -1.0)), kOutside);
    check(tri, P(2, std::nextafter(2.0, 3.0)), kOutside);
    check(tri, P(2, std::nextafter(2.0, 1.0)), kInterior);
  }
}

TEST_CASE("locate_in_triangle: tilted planes, clockwise and flat triangles") {
  struct Case {
    const char* what;
    Triangle tri;
    std::vector<std::pair<Point3, PointLocation>> points;
  };
  const Case cases[] = {
      {"the plane x + y + z = 2",
       {Point3{2, 0, 0}, Point3{0, 2, 0}, Point3{0, 0, 2}},
       {{{1, 0.5, 0.5}, kInterior}, {{1, 1, 0}, edge(0)}, {{0, 1, 1}, edge(1)}, {{1, 0, 1}, edge(2)},
        {{0, 0, 2}, corner(2)}, {{2, 2, -2}, kOutside}, {{3, -1, 0}, kOutside}}},
      // Flat along x: the test falls to the y projection.
      {"the plane y = z",
       {Point3{0, 0, 0}, Point3{2, 0, 0}, Point3{0, 2, 2}},
       {{{0.5, 0.5, 0.5}, kInterior}, {{1, 0, 0}, edge(0)}, {{1, 1, 1}, edge(1)}, {{0, 1, 1}, edge(2)},
        {{0, 2, 2}, corner(2)}, {{2, 2, 2}, kOutside}}},
      // The same point set as the counter-clockwise one: edges and corners renumbered.
      {"clockwise",
       {Point3{0, 0, 0}, Point3{0, 4, 0}, Point3{4, 0, 0}},
       {{{1, 1, 0}, kInterior}, {{0, 2, 0}, edge(0)}, {{2, 2, 0}, edge(1)}, {{2, 0, 0}, edge(2)},
        {{0, 4, 0}, corner(1)}, {{3, 3, 0}, kOutside}}},
      // No interior: every point is outside, even on the segment it spans.
      {"flat",
       {Point3{0, 0, 0}, Point3{1, 1, 1}, Point3{3, 3, 3}},
       {{{0.5, 0.5, 0.5}, kOutside}, {{1, 1, 1}, kOutside}, {{0, 0, 0}, kOutside}}},
      {"one point", {Point3{1, 2, 3}, Point3{1, 2, 3}, Point3{1, 2, 3}}, {{{1, 2, 3}, kOutside}}},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    for (const auto& [q, where] : c.points) check(c.tri, q, where);
  }
}

TEST_CASE("locate_in_triangle: agrees with the reference") {
  rc::prop("exact points of the plane of integer triangles", [] {
    const tg::PolygonSample s = *tg::integer_convex_polygon(3, 3);
    const Triangle tri = {s.corners[0], s.corners[1], s.corners[2]};
    for (int i = 0; i < 8; ++i) {
      const Point3 q = *tg::point_in_plane(s.corners);
      const PointLocation got = locate_in_triangle(tri[0], tri[1], tri[2], q);
      RC_LOG() << "q " << q << " kernel " << to_string(got.where) << ' ' << got.index << '\n';
      RC_ASSERT(got == reference(tri, q));
    }
  });
  rc::prop("scaled by 2^+-1000", [] {
    const tg::PolygonSample s = *tg::integer_convex_polygon(3, 3);
    const int e = *rc::gen::element(-1000, 1000);
    auto sc = [e](const Point3& p) { return Point3{std::ldexp(p.x, e), std::ldexp(p.y, e), std::ldexp(p.z, e)}; };
    const Triangle tri = {sc(s.corners[0]), sc(s.corners[1]), sc(s.corners[2])};
    const Point3 q0 = *tg::point_in_plane(s.corners);
    const Point3 q = sc(q0);
    const PointLocation got = locate_in_triangle(tri[0], tri[1], tri[2], q);
    RC_ASSERT(got == reference(tri, q));
    // Scaling by a power of two changes no sign (no coordinate under- or overflows here).
    RC_ASSERT(got == locate_in_triangle(s.corners[0], s.corners[1], s.corners[2], q0));
  });
}

#if defined(DFNKIT_CHECKS)
TEST_CASE("locate_in_triangle: a point off the plane is a precondition violation") {
  CHECK_THROWS_AS(locate_in_triangle({0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {1, 1, 1}), AssertionError);
}
#endif
