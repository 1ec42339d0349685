// Tests of quad_diagonals.h: projected_quad_diagonals on convex, concave, crossed (bow tie)
// and degenerate quadrilaterals (three corners on a line, two corners equal, all on a line),
// clockwise loops, every projection axis and skew quadrilaterals; RapidCheck cross-checks
// against a rational reference written from the definition (a diagonal is valid when its
// line separates the two other corners strictly) and the symmetries of relabelling.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <array>
#include <string>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/quad_diagonals.h"
#include "support/exact_reference.h"
#include "support/generators.h"

using namespace dfn::kernel;
namespace ref = dfn::reference;
namespace tg = dfn::testgen;

namespace {

using Quad = std::array<Point3, 4>;

QuadDiagonals reference(const Quad& q, int axis) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  auto o = [&](const Point3& a, const Point3& b, const Point3& c) {
    return ref::orient2d(a[u], a[v], b[u], b[v], c[u], c[v]);
  };
  // The line through one diagonal's ends separates the other two corners strictly.
  const bool first = o(q[0], q[2], q[1]) * o(q[0], q[2], q[3]) < 0;
  const bool second = o(q[1], q[3], q[0]) * o(q[1], q[3], q[2]) < 0;
  return first && second ? QuadDiagonals::Both
         : first         ? QuadDiagonals::First
         : second        ? QuadDiagonals::Second
                         : QuadDiagonals::None;
}

QuadDiagonals swapped(QuadDiagonals d) {
  return d == QuadDiagonals::First ? QuadDiagonals::Second : d == QuadDiagonals::Second ? QuadDiagonals::First : d;
}

void check(const Quad& q, int axis, QuadDiagonals expected) {
  const QuadDiagonals got = projected_quad_diagonals(q[0], q[1], q[2], q[3], axis);
  CAPTURE(axis);
  CHECK(std::string(to_string(got)) == to_string(expected));
  CHECK(reference(q, axis) == expected);
  // Starting the loop one corner later exchanges the diagonals; reversing it keeps them.
  CHECK(projected_quad_diagonals(q[1], q[2], q[3], q[0], axis) == swapped(got));
  CHECK(projected_quad_diagonals(q[0], q[3], q[2], q[1], axis) == got);
}

// 2D (x, y) corners in the plane z = h.
Quad flat(std::array<std::array<double, 2>, 4> c, double h = 0) {
  Quad q;
  for (int k = 0; k < 4; ++k) q[k] = {c[k][0], c[k][1], h};
  return q;
}

}  // namespace

TEST_CASE("projected_quad_diagonals: convex, concave, crossed and degenerate loops") {
  using D = QuadDiagonals;
  check(flat({{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}), 2, D::Both);
  check(flat({{{0, 0}, {0, 1}, {1, 1}, {1, 0}}}), 2, D::Both);  // clockwise
  // A dart: corner 1 is reflex, only its diagonal 1-3 stays inside.
  check(flat({{{0, 0}, {2, 1}, {4, 0}, {2, 4}}}), 2, D::Second);
  check(flat({{{2, 1}, {4, 0}, {2, 4}, {0, 0}}}), 2, D::First);
  // A bow tie: the loop crosses itself.
  check(flat({{{0, 0}, {1, 1}, {1, 0}, {0, 1}}}), 2, D::None);
  check(flat({{{0, 0}, {1, 0}, {0, 1}, {1, 1}}}), 2, D::None);
  // Corners 0, 1, 2 on a line (a triangle with a node inside an edge): only the diagonal
  // from that node.
  check(flat({{{0, 0}, {1, 0}, {2, 0}, {1, 1}}}), 2, D::Second);
  // Two equal corners, and all four on one line.
  check(flat({{{0, 0}, {0, 0}, {1, 0}, {0, 1}}}), 2, D::None);
  check(flat({{{0, 0}, {1, 0}, {2, 0}, {3, 0}}}), 2, D::None);
  check(flat({{{1, 1}, {1, 1}, {1, 1}, {1, 1}}}), 2, D::None);
  // One ulp decides: corner 1 on the line y = x of diagonal 0-2, just off it on the far side
  // from corner 3 (convex), just off it on corner 3's side (reflex).
  const double up = std::nextafter(1.0, 2.0), down = std::nextafter(1.0, 0.0);
  check(flat({{{0, 0}, {1, 1}, {2, 2}, {0, 2}}}), 2, D::Second);
  check(flat({{{0, 0}, {1, down}, {2, 2}, {0, 2}}}), 2, D::Both);
  check(flat({{{0, 0}, {1, up}, {2, 2}, {0, 2}}}), 2, D::Second);
}

TEST_CASE("projected_quad_diagonals: projection axes and skew quadrilaterals") {
  using D = QuadDiagonals;
  // The unit square in each coordinate plane: a triangle-shaped view only along its normal.
  const Quad xy = flat({{{0, 0}, {1, 0}, {1, 1}, {0, 1}}});
  check(xy, 2, D::Both);
  check(xy, 0, D::None);  // seen edge-on: every corner on one line
  check(xy, 1, D::None);
  const Quad yz = {Point3{0, 0, 0}, Point3{0, 1, 0}, Point3{0, 1, 1}, Point3{0, 0, 1}};
  check(yz, 0, D::Both);
  check(yz, 1, D::None);
  const Quad zx = {Point3{0, 0, 0}, Point3{0, 0, 1}, Point3{1, 0, 1}, Point3{0.25, 0, 0.75}};
  check(zx, 1, D::Second);  // (z, x) view: corner 3 is reflex, inside triangle 0 1 2
  // A skew quadrilateral (corner 2 lifted): the view decides, not the 3D shape.
  const Quad skew = {Point3{0, 0, 0}, Point3{2, 0, 0}, Point3{2, 2, 1}, Point3{0, 2, 0}};
  check(skew, 2, D::Both);
  check(skew, 0, D::None);  // (y, z) view: corners 0 and 1 coincide
}

TEST_CASE("projected_quad_diagonals: agrees with the reference") {
  rc::prop("small integer quadrilaterals (many degenerate)", [] {
    Quad q;
    for (Point3& p : q) p = *tg::point_of(tg::small_int_coord(3));
    const int axis = *tg::uniform(0, 2);
    const QuadDiagonals got = projected_quad_diagonals(q[0], q[1], q[2], q[3], axis);
    RC_ASSERT(got == reference(q, axis));
    RC_ASSERT(projected_quad_diagonals(q[1], q[2], q[3], q[0], axis) == swapped(got));
    RC_ASSERT(projected_quad_diagonals(q[0], q[3], q[2], q[1], axis) == got);
    RC_CLASSIFY(got == QuadDiagonals::None, "none");
    RC_CLASSIFY(got == QuadDiagonals::Both, "both");
  });
  rc::prop("coordinates at every scale, and ulp neighbours of a collinear corner", [] {
    Quad q;
    for (Point3& p : q) p = *tg::point_one_scale();
    const int axis = *tg::uniform(0, 2);
    RC_ASSERT(projected_quad_diagonals(q[0], q[1], q[2], q[3], axis) == reference(q, axis));
    // Corner 1 at the midpoint of corners 0 and 2 (exact for small integers), then moved by
    // a few ulps.
    Quad d;
    for (Point3& p : d) p = *tg::point_of(tg::small_int_coord(8));
    d[1] = *tg::ulp_neighbour({(d[0].x + d[2].x) / 2, (d[0].y + d[2].y) / 2, (d[0].z + d[2].z) / 2}, 2);
    RC_ASSERT(projected_quad_diagonals(d[0], d[1], d[2], d[3], axis) == reference(d, axis));
  });
}

#if defined(DFNKIT_CHECKS)
TEST_CASE("projected_quad_diagonals: the axis is checked") {
  const Point3 p{0, 0, 0};
  CHECK_THROWS_AS(projected_quad_diagonals(p, p, p, p, 3), AssertionError);
}
#endif
