// Tests of point_in_cell.h: locate_in_convex_cell on a cube, a sheared box and a pyramid on
// grids of exact points (interior, faces, edges, vertices, outside), with facets that have no
// plane, and against barycentric coordinates in a random tetrahedron.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <vector>

#include "dfnkit/kernel/point_in_cell.h"
#include "support/exact_reference.h"
#include "support/generators.h"

using namespace dfn::kernel;
namespace ref = dfn::reference;
namespace tg = dfn::testgen;

namespace {

using Facets = std::vector<CellFacet>;

Point3 add(const Point3& o, double s, const Point3& u, double t, const Point3& v, double r, const Point3& w) {
  return {o.x + s * u.x + t * v.x + r * w.x, o.y + s * u.y + t * v.y + r * w.y, o.z + s * u.z + t * v.z + r * w.z};
}

// The box o + [0, 1] u + [0, 1] v + [0, 1] w (u, v, w right-handed), one facet per face.
Facets box(const Point3& o, const Point3& u, const Point3& v, const Point3& w) {
  const auto at = [&](double s, double t, double r) { return add(o, s, u, t, v, r, w); };
  return {{at(0, 0, 0), at(0, 1, 0), at(1, 0, 0)}, {at(0, 0, 1), at(1, 0, 1), at(0, 1, 1)},   // r = 0, 1
          {at(0, 0, 0), at(1, 0, 0), at(0, 0, 1)}, {at(0, 1, 0), at(0, 1, 1), at(1, 1, 0)},   // t = 0, 1
          {at(0, 0, 0), at(0, 0, 1), at(0, 1, 0)}, {at(1, 0, 0), at(1, 1, 0), at(1, 0, 1)}};  // s = 0, 1
}

// The location in the box of o + s u + t v + r w, from (s, t, r).
CellLocation box_location(double s, double t, double r) {
  int on = 0;
  for (const double x : {s, t, r}) {
    if (x < 0 || x > 1) return CellLocation::Outside;
    on += x == 0 || x == 1;
  }
  const CellLocation by_count[] = {CellLocation::Interior, CellLocation::OnFace, CellLocation::OnEdge,
                                   CellLocation::OnVertex};
  return by_count[on];
}

void check_box_grid(const Point3& o, const Point3& u, const Point3& v, const Point3& w, const Facets& facets) {
  const double grid[] = {-0.5, 0, 0.25, 0.5, 1, 1.5};
  for (const double s : grid)
    for (const double t : grid)
      for (const double r : grid) {
        CAPTURE(s, t, r);
        CHECK(locate_in_convex_cell(facets, add(o, s, u, t, v, r, w)) == box_location(s, t, r));
      }
}

}  // namespace

namespace dfn::kernel {
std::ostream& operator<<(std::ostream& os, CellLocation l) { return os << to_string(l); }
}  // namespace dfn::kernel

TEST_CASE("locate_in_convex_cell: unit cube, every kind of location") {
  const Point3 o{0, 0, 0}, u{1, 0, 0}, v{0, 1, 0}, w{0, 0, 1};
  const Facets cube = box(o, u, v, w);
  check_box_grid(o, u, v, w, cube);
  CHECK(locate_in_convex_cell(cube, {0.5, 0.5, -1e-300}) == CellLocation::Outside);
  CHECK(locate_in_convex_cell(cube, {0.5, 0.5, 1e-300}) == CellLocation::Interior);
  CHECK(locate_in_convex_cell(cube, {2, 0.5, 0}) == CellLocation::Outside);  // on a face's plane, beyond the cell
}

TEST_CASE("locate_in_convex_cell: a sheared box in space") {
  const Point3 o{3, -2, 7}, u{4, 2, -2}, v{-2, 4, 6}, w{1, -3, 5};
  REQUIRE(ref::orient3d(o, add(o, 1, u, 0, v, 0, w), add(o, 0, u, 1, v, 0, w), add(o, 0, u, 0, v, 1, w)) > 0);
  check_box_grid(o, u, v, w, box(o, u, v, w));
}

TEST_CASE("locate_in_convex_cell: a pyramid's apex is on four planes, a vertex") {
  const Point3 b0{0, 0, 0}, b1{2, 0, 0}, b2{2, 2, 0}, b3{0, 2, 0}, apex{1, 1, 1};
  const Facets pyramid = {{b0, b3, b2}, {b0, b1, apex}, {b1, b2, apex}, {b2, b3, apex}, {b3, b0, apex}};
  CHECK(locate_in_convex_cell(pyramid, apex) == CellLocation::OnVertex);
  CHECK(locate_in_convex_cell(pyramid, b1) == CellLocation::OnVertex);
  CHECK(locate_in_convex_cell(pyramid, {1, 1, 0.5}) == CellLocation::Interior);
  CHECK(locate_in_convex_cell(pyramid, {1, 1, 0}) == CellLocation::OnFace);
  CHECK(locate_in_convex_cell(pyramid, {1, 0.5, 0.5}) == CellLocation::OnFace);
  CHECK(locate_in_convex_cell(pyramid, {0.5, 0.5, 0.5}) == CellLocation::OnEdge);  // on the edge b0-apex
  CHECK(locate_in_convex_cell(pyramid, {1, 0, 0}) == CellLocation::OnEdge);
  CHECK(locate_in_convex_cell(pyramid, {1, 1, 1.5}) == CellLocation::Outside);
  CHECK(locate_in_convex_cell(pyramid, {1, 1, -0.5}) == CellLocation::Outside);
}

TEST_CASE("locate_in_convex_cell: facets without a plane are skipped, planes are counted") {
  const Point3 o{0, 0, 0}, u{1, 0, 0}, v{0, 1, 0}, w{0, 0, 1};
  Facets cube = box(o, u, v, w);
  cube.push_back({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});  // three points on one line
  cube.push_back({{5, 5, 5}, {5, 5, 5}, {5, 5, 5}});  // one point
  check_box_grid(o, u, v, w, cube);
  // No facets: nothing bounds the cell.
  CHECK(locate_in_convex_cell({}, {1e300, -1e300, 0}) == CellLocation::Interior);
  // A plane listed twice counts twice: the names assume each plane once.
  Facets twice = box(o, u, v, w);
  twice.push_back(twice[0]);
  CHECK(locate_in_convex_cell(twice, {0.5, 0.5, 0}) == CellLocation::OnEdge);
  CHECK(locate_in_convex_cell(twice, {0.5, 0.5, 0.5}) == CellLocation::Interior);
}

TEST_CASE("locate_in_convex_cell: a tetrahedron against barycentric coordinates") {
  rc::prop("exact points with dyadic barycentric coordinates, some zero or negative", [] {
    Point3 p[4];
    for (Point3& x : p) x = *tg::point_of(tg::small_int_coord(64));
    RC_PRE(ref::orient3d(p[0], p[1], p[2], p[3]) != 0);
    if (ref::orient3d(p[0], p[1], p[2], p[3]) < 0) std::swap(p[0], p[1]);
    // Outward faces of the positive tetrahedron (Gmsh order), the one opposite corner k last.
    const Facets tet = {{p[0], p[2], p[1]}, {p[0], p[1], p[3]}, {p[0], p[3], p[2]}, {p[1], p[2], p[3]}};
    for (int i = 0; i < 8; ++i) {
      ref::Q l[4];
      ref::Q sum = 0;
      for (int k = 1; k < 4; ++k) {
        const int c = *tg::uniform<int>(-1, 3);  // a weight of -1/4, 0, ... 3/4
        l[k] = ref::Q(c) / ref::Q(4);
        sum += l[k];
      }
      l[0] = ref::Q(ref::Q(1) - sum);
      ref::QPoint q = ref::scale(l[0], ref::to_q(p[0]));
      for (int k = 1; k < 4; ++k) q = ref::add(q, ref::scale(l[k], ref::to_q(p[k])));
      int negative = 0, zero = 0;
      for (const ref::Q& x : l) {
        negative += ref::sign(x) < 0;
        zero += ref::sign(x) == 0;
      }
      const CellLocation want = negative ? CellLocation::Outside
                                : zero == 0 ? CellLocation::Interior
                                : zero == 1 ? CellLocation::OnFace
                                : zero == 2 ? CellLocation::OnEdge
                                            : CellLocation::OnVertex;
      RC_ASSERT(locate_in_convex_cell(tet, ref::exact_double(q)) == want);
    }
  });
  rc::prop("random points: outside exactly when beyond some face", [] {
    Point3 p[4];
    for (Point3& x : p) x = *tg::point_one_scale();
    RC_PRE(ref::orient3d(p[0], p[1], p[2], p[3]) != 0);
    if (ref::orient3d(p[0], p[1], p[2], p[3]) < 0) std::swap(p[0], p[1]);
    const Facets tet = {{p[0], p[2], p[1]}, {p[0], p[1], p[3]}, {p[0], p[3], p[2]}, {p[1], p[2], p[3]}};
    const Point3 q = *tg::point_one_scale();
    bool outside = false;
    for (const CellFacet& f : tet) outside = outside || ref::orient3d(f.a, f.b, f.c, q) > 0;
    RC_ASSERT((locate_in_convex_cell(tet, q) == CellLocation::Outside) == outside);
    for (const Point3& x : p) RC_ASSERT(locate_in_convex_cell(tet, x) == CellLocation::OnVertex);
  });
}
