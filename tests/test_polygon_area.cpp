// Tests of polygon_area.h (the kernel's polygon in a tetrahedron) and polygon_area_in_mesh.h
// (a polygon's area inside a mesh's domain), against areas known by hand.

#include <cmath>
#include <numbers>
#include <vector>

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include "dfnkit/io/box.h"
#include "dfnkit/kernel/polygon_area.h"
#include "dfnkit/mesh/polygon_area_in_mesh.h"

using namespace dfn;
using dfn::kernel::FracturePolygon;
using dfn::kernel::Point3;
using dfn::kernel::SectionKind;
using dfn::kernel::Side;

namespace {

FracturePolygon square_z(double x0, double y0, double x1, double y1, double z) {
  return FracturePolygon({{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}});
}

Mesh box(CellType type, int nx, int ny, int nz, Point3 lo = {0, 0, 0}, Point3 hi = {1, 1, 1}) {
  io::BoxSpec spec;
  spec.min = lo;
  spec.max = hi;
  spec.cells = {nx, ny, nz};
  spec.type = type;
  spec.boundary_faces = false;
  return io::generate_box(spec);
}

const Point3 A{0, 0, 0}, B{1, 0, 0}, C{0, 1, 0}, D{0, 0, 1};

}  // namespace

TEST_CASE("polygon_in_tetrahedron: a large square through the unit tetrahedron cuts its section") {
  // z = 1/2 cuts the tetrahedron x, y, z >= 0, x + y + z <= 1 in the triangle x + y <= 1/2.
  const auto s = kernel::polygon_in_tetrahedron(square_z(-5, -5, 5, 5, 0.5), A, B, C, D);
  CHECK(s.kind == SectionKind::Crossing);
  CHECK(s.area == Approx(0.125).epsilon(1e-14));
  // The orientation of the tetrahedron does not matter.
  CHECK(kernel::polygon_in_tetrahedron(square_z(-5, -5, 5, 5, 0.5), B, A, C, D).area == Approx(0.125).epsilon(1e-14));
}

TEST_CASE("polygon_in_tetrahedron: a polygon inside the section, and one crossing it") {
  // The square [0.1, 0.2]^2 at z = 0.25 lies inside the section x + y <= 0.75: its own area.
  CHECK(kernel::polygon_in_tetrahedron(square_z(0.1, 0.1, 0.2, 0.2, 0.25), A, B, C, D).area ==
        Approx(0.01).epsilon(1e-13));
  // [0, 1] x [0, 0.25] at z = 0.5: the section x + y <= 1/2 with y <= 1/4 is the trapezoid of
  // area 0.125 - 0.25^2 / 2 = 0.09375.
  CHECK(kernel::polygon_in_tetrahedron(square_z(0, 0, 1, 0.25, 0.5), A, B, C, D).area ==
        Approx(0.09375).epsilon(1e-13));
  // Beyond the tetrahedron: nothing.
  CHECK(kernel::polygon_in_tetrahedron(square_z(2, 2, 3, 3, 0.5), A, B, C, D).area == 0);
}

TEST_CASE("polygon_in_tetrahedron: degenerate meetings are decided explicitly") {
  // The plane of a face: InFace, the tetrahedron above it (d has z = 1), area of the face.
  auto s = kernel::polygon_in_tetrahedron(square_z(-1, -1, 2, 2, 0), A, B, C, D);
  CHECK(s.kind == SectionKind::InFace);
  CHECK(s.side == Side::Above);
  CHECK(s.area == Approx(0.5).epsilon(1e-14));
  // Reversing the polygon's corners flips its normal: the tetrahedron is then below.
  s = kernel::polygon_in_tetrahedron(FracturePolygon({{-1, -1, 0}, {-1, 2, 0}, {2, 2, 0}, {2, -1, 0}}), A, B, C, D);
  CHECK(s.kind == SectionKind::InFace);
  CHECK(s.side == Side::Below);
  // Through the vertex D only (z = 1) or along an edge only: no area.
  CHECK(kernel::polygon_in_tetrahedron(square_z(-1, -1, 2, 2, 1), A, B, C, D).kind == SectionKind::Empty);
  CHECK(kernel::polygon_in_tetrahedron(FracturePolygon({{-1, 1, -1}, {1, -1, -1}, {1, -1, 2}, {-1, 1, 2}}), A, B, C, D)
            .kind == SectionKind::Empty);  // x + y = 0 holds the edge AD only
  // y = 0 holds the face ABD.
  s = kernel::polygon_in_tetrahedron(FracturePolygon({{-1, 0, -1}, {2, 0, -1}, {2, 0, 2}, {-1, 0, 2}}), A, B, C, D);
  CHECK(s.kind == SectionKind::InFace);
  CHECK(s.area == Approx(0.5).epsilon(1e-14));
}

TEST_CASE("polygon_area_in_mesh: a square through a unit cube, in every cell type") {
  for (CellType t : {CellType::Hexahedron, CellType::Tetrahedron, CellType::Prism, CellType::Pyramid}) {
    for (int n : {1, 3}) {
      const Mesh m = box(t, n, n, n);
      const DomainIndex index(m);
      INFO(to_string(t) << " " << n);
      CHECK(index.polygon_area(square_z(-1, -1, 2, 2, 0.3)).area == Approx(1).epsilon(1e-12));
      // Half outside: x in [0.5, 1.5].
      CHECK(index.polygon_area(square_z(0.5, 0, 1.5, 1, 0.3)).area == Approx(0.5).epsilon(1e-12));
      // Wholly outside.
      CHECK(index.polygon_area(square_z(1.5, 0, 2.5, 1, 0.3)).area == 0);
    }
  }
}

TEST_CASE("polygon_area_in_mesh: a polygon lying in faces counts once") {
  const Mesh m = box(CellType::Hexahedron, 2, 2, 2);
  const DomainIndex index(m);
  // An interior face plane (z = 0.5): each side counts the faces once.
  auto a = index.polygon_area(square_z(-1, -1, 2, 2, 0.5));
  CHECK(a.area_above == Approx(1).epsilon(1e-12));
  CHECK(a.area_below == Approx(1).epsilon(1e-12));
  CHECK(a.area == Approx(1).epsilon(1e-12));
  // The boundary z = 0: only the cells above see it; the area is that side's.
  a = index.polygon_area(square_z(-1, -1, 2, 2, 0));
  CHECK(a.area_above == Approx(1).epsilon(1e-12));
  CHECK(a.area_below == 0);
  CHECK(a.area == Approx(1).epsilon(1e-12));
  // An internal diagonal plane of the hexahedra's split into tetrahedra (x = y through the
  // cells' corners 0 and 6 of each): sqrt(2) x 1, once.
  const FracturePolygon diagonal({{-1, -1, -1}, {2, 2, -1}, {2, 2, 2}, {-1, -1, 2}});
  CHECK(index.polygon_area(diagonal).area == Approx(std::sqrt(2.0)).epsilon(1e-12));
}

TEST_CASE("polygon_area_in_mesh: x + y + z = 1.5 cuts a regular hexagon from the cube") {
  // Side sqrt(2) / 2: area 3 sqrt(3) / 2 x 1/2.
  const FracturePolygon big({{4.5, -1.5, -1.5}, {-1.5, 4.5, -1.5}, {-1.5, -1.5, 4.5}});
  const double want = 3 * std::sqrt(3.0) / 4;
  for (CellType t : {CellType::Hexahedron, CellType::Tetrahedron, CellType::Prism, CellType::Pyramid}) {
    for (auto n : {std::array<int, 3>{1, 1, 1}, {2, 3, 4}, {5, 4, 3}}) {
      const Mesh m = box(t, n[0], n[1], n[2]);
      INFO(to_string(t) << " " << n[0] << "x" << n[1] << "x" << n[2]);
      const DomainArea a = DomainIndex(m).polygon_area(big);
      CHECK(a.area == Approx(want).epsilon(1e-12));
      CHECK(a.cells > 0);
      CHECK(a.largest_cell_diameter > 0);
    }
  }
}

TEST_CASE("polygon_area_in_mesh: segment lengths inside the domain") {
  const Mesh m = box(CellType::Prism, 3, 2, 2);
  const DomainIndex index(m);
  CHECK(index.segment_length({-1, 0.3, 0.3}, {2, 0.3, 0.3}) == Approx(1).epsilon(1e-12));
  CHECK(index.segment_length({0.5, 0.3, 0.3}, {0.7, 0.3, 0.3}) == Approx(0.2).epsilon(1e-12));
  CHECK(index.segment_length({1.5, 0.3, 0.3}, {2, 0.3, 0.3}) == 0);
}

namespace {

int uniform(int lo, int hi) { return *rc::gen::resize(100, rc::gen::inRange(lo, hi)); }
double unit() { return uniform(0, 1 << 20) / double(1 << 20); }

// A convex polygon: corners on a circle of the plane through c with normal n.
std::vector<Point3> gen_polygon(double radius_max) {
  const Point3 c{0.1 + 0.8 * unit(), 0.1 + 0.8 * unit(), 0.1 + 0.8 * unit()};
  Point3 n{unit() - 0.5, unit() - 0.5, unit() - 0.5};
  if (kernel::norm_inexact(n) < 0.05) n = {0, 0, 1};
  Point3 e = std::fabs(n.x) < 0.6 ? Point3{1, 0, 0} : Point3{0, 1, 0};
  Point3 u = kernel::cross_inexact(n, e), v = kernel::cross_inexact(n, u);
  const double lu = kernel::norm_inexact(u), lv = kernel::norm_inexact(v);
  const double r = radius_max * (0.05 + 0.95 * unit());
  const int k = uniform(3, 9);
  std::vector<Point3> p;
  for (int i = 0; i < k; ++i) {
    const double t = 2 * std::numbers::pi * (i + 0.6 * unit()) / k;
    const double a = r * std::cos(t), b = r * std::sin(t);
    p.push_back({c.x + a * u.x / lu + b * v.x / lv, c.y + a * u.y / lu + b * v.y / lv, c.z + a * u.z / lu + b * v.z / lv});
  }
  return p;
}

}  // namespace

TEST_CASE("polygon_area_in_mesh: property: the area inside is at most the polygon's, equal when inside") {
  rc::prop("area in domain", [] {
    const CellType types[] = {CellType::Hexahedron, CellType::Tetrahedron, CellType::Prism, CellType::Pyramid};
    const CellType t = types[uniform(0, 4)];
    const Mesh m = box(t, uniform(1, 4), uniform(1, 4), uniform(1, 4));
    const std::vector<Point3> corners = gen_polygon(uniform(0, 2) ? 0.3 : 1.5);
    const FracturePolygon polygon(corners);
    const double full = kernel::polygon_area_inexact(polygon);
    const double in = DomainIndex(m).polygon_area(polygon).area;
    RC_ASSERT(in <= full * (1 + 1e-9));
    bool inside = true;
    for (const Point3& p : corners)
      inside = inside && p.x > 0 && p.x < 1 && p.y > 0 && p.y < 1 && p.z > 0 && p.z < 1;
    if (inside) RC_ASSERT(std::fabs(in - full) <= 1e-9 * full);
  });
}

TEST_CASE("polygon_in_tetrahedron: tetrahedra on a face within rounding of the plane count that face once") {
  // A tilted plane and a triangle of points rounded onto it (as fracture faces of a fine mesh
  // are), with a tetrahedron on each side: the two sections together are that triangle.
  const FracturePolygon big({{-3, -3, -0.7}, {4, -2, 0.9}, {1, 5, 1.3}});
  const Point3 n = big.normal_inexact();
  const Point3 o = big.plane().a();
  const auto onto = [&](double x, double y) {  // the plane's point above (x, y), rounded
    const double z = o.z - (n.x * (x - o.x) + n.y * (y - o.y)) / n.z;
    return Point3{x, y, z};
  };
  const Point3 a = onto(0.1, 0.2), b = onto(0.7, 0.3), c = onto(0.3, 0.9);
  const Point3 up{0.4, 0.4, 3}, down{0.4, 0.4, -3};
  const double face = kernel::norm_inexact(kernel::cross_inexact(kernel::sub_inexact(b, a), kernel::sub_inexact(c, a))) / 2;
  const auto s1 = kernel::polygon_in_tetrahedron(big, a, b, c, up);
  const auto s2 = kernel::polygon_in_tetrahedron(big, a, c, b, down);
  INFO(to_string(s1.kind) << " " << s1.area << ", " << to_string(s2.kind) << " " << s2.area);
  const double above = (s1.kind == SectionKind::Crossing || s1.side == Side::Above ? s1.area : 0) +
                       (s2.kind == SectionKind::Crossing || s2.side == Side::Above ? s2.area : 0);
  const double below = (s1.kind == SectionKind::Crossing || s1.side == Side::Below ? s1.area : 0) +
                       (s2.kind == SectionKind::Crossing || s2.side == Side::Below ? s2.area : 0);
  CHECK(std::max(above, below) == Approx(face).epsilon(1e-9));
  CHECK(s1.area <= face * (1 + 1e-9));
  CHECK(s2.area <= face * (1 + 1e-9));
}
