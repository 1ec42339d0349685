// Tests of plane_distance.h: the exact comparison of a point's distance to a plane with a
// tolerance, at the tolerance itself, on the plane, and one ulp either side.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <cmath>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/plane_classifier.h"
#include "dfnkit/kernel/plane_distance.h"

using namespace dfn::kernel;

TEST_CASE("plane_distance: axis-aligned plane, exactly at, below and above the tolerance") {
  const PlaneClassifier z0({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  CHECK(compare_plane_distance(z0, {3, -2, 0.25}, 0.25) == Comparison::Equal);
  CHECK(compare_plane_distance(z0, {3, -2, -0.25}, 0.25) == Comparison::Equal);
  CHECK(compare_plane_distance(z0, {3, -2, std::nextafter(0.25, 1.0)}, 0.25) == Comparison::Larger);
  CHECK(compare_plane_distance(z0, {3, -2, std::nextafter(0.25, 0.0)}, 0.25) == Comparison::Smaller);
  CHECK(compare_plane_distance(z0, {7, 7, 0}, 0) == Comparison::Equal);
  CHECK(compare_plane_distance(z0, {7, 7, 0}, 1e-9) == Comparison::Smaller);
  CHECK(compare_plane_distance(z0, {7, 7, 1e-300}, 0) == Comparison::Larger);
}

TEST_CASE("plane_distance: an oblique plane, against the distance computed by hand") {
  // x + y + z = 1 through three unit points; (1, 1, 1) is at 2 / sqrt(3) = 1.1547...
  const PlaneClassifier p({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  CHECK(compare_plane_distance(p, {1, 1, 1}, 1.1547) == Comparison::Larger);
  CHECK(compare_plane_distance(p, {1, 1, 1}, 1.1548) == Comparison::Smaller);
  // Points exactly on it, far from its defining points.
  CHECK(compare_plane_distance(p, {1024, -1024, 1}, 0) == Comparison::Equal);
}

TEST_CASE("plane_distance: a bad tolerance is an input error") {
  const PlaneClassifier z0({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  CHECK_THROWS_AS(compare_plane_distance(z0, {0, 0, 1}, -1), InputError);
  CHECK_THROWS_AS(compare_plane_distance(z0, {0, 0, 1}, std::nan("")), InputError);
}

TEST_CASE("plane_distance: agrees with the side and with a scaled copy") {
  rc::prop("distance against tol is invariant under scaling by 2^k", [] {
    const auto coord = [] { return double(*rc::gen::inRange(-1000, 1000)) / 64.0; };
    const Point3 a{coord(), coord(), coord()}, b{coord(), coord(), coord()}, c{coord(), coord(), coord()};
    const Point3 q{coord(), coord(), coord()};
    const double tol = double(*rc::gen::inRange(0, 2000)) / 128.0;
    // Not collinear: the cross product of multiples of 1/64 below 16 is exact in doubles.
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z, vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    RC_PRE(uy * vz - uz * vy != 0 || uz * vx - ux * vz != 0 || ux * vy - uy * vx != 0);
    const PlaneClassifier plane(a, b, c);
    const Comparison r = compare_plane_distance(plane, q, tol);
    const auto sc = [](const Point3& p) { return Point3{p.x * 8, p.y * 8, p.z * 8}; };
    const PlaneClassifier scaled(sc(a), sc(b), sc(c));
    RC_ASSERT(compare_plane_distance(scaled, sc(q), tol * 8) == r);
    if (plane.classify(q) != Side::On) RC_ASSERT(compare_plane_distance(plane, q, 0) == Comparison::Larger);
  });
}
