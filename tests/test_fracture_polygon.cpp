// Tests of fracture_polygon.h: validation (every PolygonDefect and its message), the
// canonical plane, lifted corners, projection, and remove_collinear_corners.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/exact.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/orient.h"
#include "support/exact_reference.h"
#include "support/generators.h"

using namespace dfn::kernel;
namespace ref = dfn::reference;
namespace tg = dfn::testgen;

namespace {

using Corners = std::vector<Point3>;

// The PolygonError thrown by constructing a polygon from `corners`, or nothing.
std::optional<PolygonError> error_of(const Corners& corners, const PolygonOptions& opt = {}) {
  try {
    FracturePolygon p(corners, opt);
  } catch (const PolygonError& e) {
    return e;
  }
  return std::nullopt;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Six significant digits, as a user reads a distance.
std::string six_digits(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

Corners rotated(const Corners& c, std::size_t r) {
  Corners out(c.begin() + std::ptrdiff_t(r % c.size()), c.end());
  out.insert(out.end(), c.begin(), c.begin() + std::ptrdiff_t(r % c.size()));
  return out;
}

Corners reversed(Corners c) {
  std::reverse(c.begin(), c.end());
  return c;
}

Corners scaled(const Corners& c, int e) {
  Corners out;
  for (const Point3& p : c) out.push_back({std::ldexp(p.x, e), std::ldexp(p.y, e), std::ldexp(p.z, e)});
  return out;
}

Point3 scaled(const Point3& p, int e) {
  return {std::ldexp(p.x, e), std::ldexp(p.y, e), std::ldexp(p.z, e)};
}

// The rational value of an exact point.
ref::QPoint to_q(const ExactPoint3& p) {
  auto q = [](const ExactNumber& v) {
    const auto& e = CGAL::exact(v);
    return ref::Q(e);
  };
  return {q(p.x()), q(p.y()), q(p.z())};
}

// The reference polygon for a FracturePolygon: same corners, its canonical plane, its axis.
ref::Polygon reference_of(const FracturePolygon& fp) {
  return ref::Polygon(fp.corners(), fp.plane().a(), fp.plane().b(), fp.plane().c(),
                      fp.projection_axis());
}

rc::Gen<Point3> query_point(const Corners& c) {
  return rc::gen::exec([c] {
    if (*tg::coin()) return *tg::point_one_scale();
    // Near the polygon: a corner plus a small offset, or a corner itself.
    const Point3& k = c[*tg::uniform<std::size_t>(0, c.size() - 1)];
    if (*tg::coin()) return k;
    return Point3{k.x + *tg::dyadic_coord(), k.y + *tg::dyadic_coord(), k.z + *tg::dyadic_coord()};
  });
}

const Corners kSquare = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

}  // namespace

// ---------------------------------------------------------------------------------------
// Defects, one by one, with their messages.

TEST_CASE("FracturePolygon: fewer than three corners") {
  for (std::size_t n : {0u, 1u, 2u}) {
    const Corners c(kSquare.begin(), kSquare.begin() + std::ptrdiff_t(n));
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::TooFewCorners);
    CHECK(e->corner() == -1);
    CHECK(contains(e->what(), "has " + std::to_string(n) + " corner"));
    CHECK(contains(e->what(), "at least 3"));
  }
}

TEST_CASE("FracturePolygon: non-finite corners") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k)
    for (double bad : {nan, inf, -inf})
      for (int axis = 0; axis < 3; ++axis) {
        Corners c = kSquare;
        double v[3] = {c[k].x, c[k].y, c[k].z};
        v[axis] = bad;
        c[k] = {v[0], v[1], v[2]};
        const auto e = error_of(c);
        REQUIRE(e);
        CHECK(e->defect() == PolygonDefect::NonFiniteCorner);
        CHECK(e->corner() == k);
        CHECK(contains(e->what(), "corner " + std::to_string(k) + " has a non-finite"));
      }
  // The first non-finite corner is named.
  Corners c = kSquare;
  c[1].x = nan;
  c[3].z = inf;
  CHECK(error_of(c)->corner() == 1);
}

TEST_CASE("FracturePolygon: repeated corners") {
  SECTION("consecutive") {
    const Corners c = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::RepeatedCorner);
    CHECK(e->corner() == 2);
    CHECK(contains(e->what(), "corners 1 and 2 are equal"));
    CHECK(contains(e->what(), "zero-length edge"));
  }
  SECTION("last equals first (closed ring written out)") {
    const Corners c = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}};
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::RepeatedCorner);
    CHECK(contains(e->what(), "corners 3 and 0 are equal"));
    CHECK(e->corner() == 3);  // the later of the two, as for every other pair
  }
  SECTION("not consecutive") {
    const Corners c = {{0, 0, 0}, {2, 0, 0}, {0, 0, 0}, {0, 2, 0}};
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::RepeatedCorner);
    CHECK(e->corner() == 2);
    CHECK(contains(e->what(), "corners 0 and 2 are equal"));
  }
  SECTION("not consecutive, far apart in a larger polygon") {
    Corners c = {{0, 0, 0}, {4, 0, 0}, {5, 2, 0}, {4, 4, 0}, {4, 0, 0}, {0, 4, 0}};
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::RepeatedCorner);
    CHECK(e->corner() == 4);
    CHECK(contains(e->what(), "corners 1 and 4 are equal"));
  }
  SECTION("-0.0 and 0.0 are the same point") {
    const Corners c = {{0, 0, 0}, {1, 0, 0}, {-0.0, 0, 0}, {0, 1, 0}};
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::RepeatedCorner);
  }
}

TEST_CASE("FracturePolygon: collinear corners") {
  SECTION("a corner in the middle of an edge") {
    const Corners c = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::CollinearCorners);
    CHECK(e->corner() == 1);
    CHECK(contains(e->what(), "corner 1 lies on the line through its neighbours 0 and 2"));
  }
  SECTION("corner 0 collinear with corners n-1 and 1") {
    const Corners c = {{1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 0}};
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::CollinearCorners);
    CHECK(e->corner() == 0);
    CHECK(contains(e->what(), "corner 0 lies on the line through its neighbours 4 and 1"));
  }
  SECTION("a spike going back along the edge") {
    const Corners c = {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {1, 1, 0}};
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::CollinearCorners);
  }
  SECTION("collinear at huge and tiny scale (exact)") {
    const Corners c = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    for (int e : {1000, -1000}) {
      const auto err = error_of(scaled(c, e));
      REQUIRE(err);
      CHECK(err->defect() == PolygonDefect::CollinearCorners);
      CHECK(err->corner() == 1);
    }
  }
  SECTION("one ulp off the line is not collinear") {
    const Corners c = {{0, 0, 0}, {1, std::nextafter(0.0, 1.0), 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    // Corner 1 is now a (barely) reflex corner or a convex one: not "collinear".
    const auto e = error_of(c);
    if (e) CHECK(e->defect() != PolygonDefect::CollinearCorners);
    const Corners d = {{0, 0, 0}, {1, -std::numeric_limits<double>::denorm_min(), 0}, {2, 0, 0},
                       {2, 2, 0}, {0, 2, 0}};
    CHECK_NOTHROW(FracturePolygon(d));  // convex by a denormal
  }
}

TEST_CASE("FracturePolygon: all corners on one line") {
  for (const Corners& c : {Corners{{0, 0, 0}, {1, 1, 1}, {3, 3, 3}},
                           Corners{{0, 0, 0}, {1, 1, 1}, {3, 3, 3}, {2, 2, 2}},
                           Corners{{1, 2, 3}, {1, 2, 5}, {1, 2, -1}}}) {
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::Degenerate);
    CHECK(e->corner() == -1);
    CHECK(contains(e->what(), "all corners lie on one line"));
  }
}

TEST_CASE("FracturePolygon: not planar beyond the tolerance") {
  // Unit square with corner 3 lifted by h. Canonical triple: A = corner 0 (smallest),
  // B = corner 2 (farthest from A: sqrt 2 > sqrt(1 + h^2)), C = corner 3 (farther from the
  // diagonal than corner 1). So corner 1 is off the plane through 0, 2, 3, with normal
  // (1,1,0) x (0,1,h) = (h, -h, 1), at distance h / sqrt(1 + 2 h^2).
  const double h = 1e-3;
  const Corners c = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, h}};
  const auto e = error_of(c);
  REQUIRE(e);
  CHECK(e->defect() == PolygonDefect::NotPlanar);
  CHECK(e->corner() == 1);
  const double expected = h / std::sqrt(1 + 2 * h * h);
  CHECK(e->value() == Approx(expected).epsilon(1e-9));
  CHECK(contains(e->what(), "corner 1 is " + six_digits(expected) + " off the plane"));
  CHECK(contains(e->what(), "corners 0, 2, 3"));
  // A looser tolerance accepts it; exactly at the tolerance is accepted too (<=).
  PolygonOptions loose;
  loose.planarity_tolerance = 1e-2;
  CHECK_NOTHROW(FracturePolygon(c, loose));
  // Tolerance zero: any off-plane corner is rejected, an exactly planar polygon accepted.
  PolygonOptions strict;
  strict.planarity_tolerance = 0;
  CHECK(error_of(c, strict)->defect() == PolygonDefect::NotPlanar);
  CHECK_NOTHROW(FracturePolygon(kSquare, strict));
}

TEST_CASE("FracturePolygon: not planar at huge and tiny scale") {
  const Corners c = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 1e-3}};
  for (int e : {1000, -1000, 500, -500}) {
    const auto err = error_of(scaled(c, e));
    REQUIRE(err);
    CHECK(err->defect() == PolygonDefect::NotPlanar);
    CHECK(err->corner() == 1);
    CHECK(err->value() == Approx(std::ldexp(1e-3 / std::sqrt(1 + 2e-6), e)).epsilon(1e-9));
  }
}

TEST_CASE("FracturePolygon: not convex") {
  SECTION("a reflex corner is named") {
    const Corners c = {{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {2, 1, 0}, {0, 4, 0}};
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::NotConvex);
    CHECK(e->corner() == 3);
    CHECK(contains(e->what(), "corner 3"));
  }
  SECTION("a reflex corner, clockwise input") {
    const Corners c = reversed({{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {2, 1, 0}, {0, 4, 0}});
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::NotConvex);
    CHECK(e->corner() == 1);  // (2, 1, 0) is corner 1 after reversal
    CHECK(contains(e->what(), "corner 1"));
  }
  SECTION("a pentagram (every turn the same way, winding twice)") {
    Corners star;
    for (int k = 0; k < 5; ++k) {
      const double t = 2 * 3.141592653589793 * (2 * k % 5) / 5;
      star.push_back({std::cos(t), std::sin(t), 0});
    }
    const auto e = error_of(star);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::NotConvex);
    CHECK(contains(e->what(), "not convex"));
    CHECK(e->corner() >= 0);
    CHECK(e->corner() < 5);
  }
  SECTION("a bow tie (two corners swapped)") {
    const Corners c = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    const auto e = error_of(c);
    REQUIRE(e);
    CHECK(e->defect() == PolygonDefect::NotConvex);
  }
  SECTION("random convex polygons with two corners swapped are rejected as not convex") {
    rc::prop("swap", [] {
      const tg::PolygonSample s = *tg::convex_polygon(tg::Placement::IntegerPlane, true, 4, 10);
      Corners c = s.corners;
      const std::size_t i = *tg::uniform<std::size_t>(0, c.size() - 1);
      const std::size_t j = (i + 1 + *tg::uniform<std::size_t>(0, c.size() - 2)) % c.size();
      std::swap(c[i], c[j]);
      const auto e = error_of(c);
      if (c.size() == 4 && (i + 2) % 4 == j) {
        // Swapping opposite corners of a quadrilateral reverses it: still convex.
        RC_ASSERT(!e.has_value());
        RC_ASSERT(FracturePolygon(c).projected_orientation() ==
                  opposite(FracturePolygon(s.corners).projected_orientation()));
        return;
      }
      RC_ASSERT(e.has_value());
      RC_ASSERT(e->defect() == PolygonDefect::NotConvex);
    });
  }
}

TEST_CASE("FracturePolygon: accepts exactly the strictly convex corner lists (integer grid)") {
  rc::prop("random small-integer quadrilaterals and pentagons in a plane", [] {
    const std::size_t n = *tg::uniform<std::size_t>(3, 5);
    const int w_axis = *tg::uniform(0, 2);
    Corners c;
    for (std::size_t k = 0; k < n; ++k)
      c.push_back(tg::place(*tg::small_int_coord(3), *tg::small_int_coord(3), 7, w_axis, false));
    // Expected from the reference: distinct corners, not all on a line, strictly convex.
    bool distinct = true;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) distinct = distinct && c[i] != c[j];
    RC_PRE(distinct);
    bool on_line = true;
    for (std::size_t k = 2; k < n; ++k) on_line = on_line && ref::collinear(c[0], c[1], c[k]);
    const auto e = error_of(c);
    if (on_line) {
      RC_ASSERT(e.has_value());
      RC_ASSERT(e->defect() == PolygonDefect::Degenerate);
      return;
    }
    // Any three non-collinear corners span the plane; use them for the reference polygon.
    std::size_t k3 = 2;
    while (ref::collinear(c[0], c[1], c[k3])) ++k3;
    const ref::Polygon poly(c, c[0], c[1], c[k3]);
    RC_ASSERT(!e.has_value() == poly.is_strictly_convex());
  });
}

TEST_CASE("FracturePolygon: clockwise and counter-clockwise input are both accepted") {
  const FracturePolygon ccw(kSquare);
  const FracturePolygon cw(reversed(kSquare));
  // Normal by the right-hand rule: +z for the counter-clockwise square.
  CHECK(ccw.side(Point3{0.5, 0.5, 1}) == Side::Above);
  CHECK(cw.side(Point3{0.5, 0.5, 1}) == Side::Below);
  CHECK(ccw.projection_axis() == 2);
  CHECK(cw.projection_axis() == 2);
  CHECK(ccw.projected_orientation() == Sign::Positive);
  CHECK(cw.projected_orientation() == Sign::Negative);
  CHECK(ccw.normal_inexact().z == Approx(1.0));
  CHECK(cw.normal_inexact().z == Approx(-1.0));
  CHECK(ccw.is_exactly_planar());
  CHECK(ccw.diameter_inexact() == Approx(std::sqrt(2.0)));
  CHECK(ccw.max_corner_offset_inexact() == 0);
  // A = (0,0,0) corner 0, B = (1,1,0) corner 2, C: corners 1 and 3 tie at distance 1/sqrt2
  // from the diagonal; either way the triple is in cyclic order from corner 0.
  const auto pc = ccw.plane_corners();
  CHECK(pc[0] == 0);
  CHECK((pc == std::array<std::size_t, 3>{0, 1, 2} || pc == std::array<std::size_t, 3>{0, 2, 3}));
}

// ---------------------------------------------------------------------------------------
// Properties of the canonical plane.

TEST_CASE("FracturePolygon: canonical plane corners satisfy their definition") {
  rc::prop("A smallest, B farthest from A, C farthest from AB, cyclic order", [] {
    const tg::PolygonSample s = *tg::any_convex_polygon();
    const FracturePolygon fp(s.corners);
    const auto pc = fp.plane_corners();
    const std::size_t n = fp.size();
    RC_ASSERT(pc[0] != pc[1]);
    RC_ASSERT(pc[1] != pc[2]);
    RC_ASSERT(pc[0] != pc[2]);
    for (std::size_t k : pc) RC_ASSERT(k < n);
    // The plane's points are those corners, in that order.
    RC_ASSERT(fp.plane().a() == fp.corner(pc[0]));
    RC_ASSERT(fp.plane().b() == fp.corner(pc[1]));
    RC_ASSERT(fp.plane().c() == fp.corner(pc[2]));
    // Cyclic order starting at pc[0].
    auto pos = [&](std::size_t j) { return (j + n - pc[0]) % n; };
    RC_ASSERT(pos(pc[1]) < pos(pc[2]));
    // A is the lexicographically smallest corner.
    const Point3 A = fp.corner(pc[0]);
    for (const Point3& p : fp.corners())
      RC_ASSERT(std::tie(A.x, A.y, A.z) <= std::tie(p.x, p.y, p.z));
    // B and C maximise their measures, up to rounding of an inexact selection.
    const ref::QPoint qA = ref::to_q(A);
    // Which of pc[1], pc[2] is B is not stored; check that one of the two assignments fits.
    auto fits = [&](std::size_t b, std::size_t c) {
      const ref::QPoint qb = ref::to_q(fp.corner(b)), qc = ref::to_q(fp.corner(c));
      const ref::Q db = ref::squared_distance(qA, qb);
      const ref::QPoint ab = ref::sub(qb, qA);
      const ref::QPoint hc = ref::cross(ab, ref::sub(qc, qA));
      const ref::Q h2c = ref::dot(hc, hc);
      const ref::Q slack = ref::Q(1) - ref::Q(1) / ref::Q(1 << 30);
      for (const Point3& p : fp.corners()) {
        const ref::QPoint qp = ref::to_q(p);
        if (ref::squared_distance(qA, qp) * slack > db) return false;
        const ref::QPoint hp = ref::cross(ab, ref::sub(qp, qA));
        if (ref::dot(hp, hp) * slack > h2c) return false;
      }
      return true;
    };
    RC_ASSERT(fits(pc[1], pc[2]) || fits(pc[2], pc[1]));
  });
}

TEST_CASE("FracturePolygon: rotation invariance") {
  rc::prop("same plane corners (as points) and same sides after rotating the corner list", [] {
    const tg::PolygonSample s = *tg::any_convex_polygon();
    const FracturePolygon fp(s.corners);
    const std::size_t r = *tg::uniform<std::size_t>(1, s.corners.size() - 1);
    const FracturePolygon fr(rotated(s.corners, r));
    RC_ASSERT(fp.plane().a() == fr.plane().a());
    RC_ASSERT(fp.plane().b() == fr.plane().b());
    RC_ASSERT(fp.plane().c() == fr.plane().c());
    RC_ASSERT(fp.projection_axis() == fr.projection_axis());
    RC_ASSERT(fp.projected_orientation() == fr.projected_orientation());
    RC_ASSERT(fp.is_exactly_planar() == fr.is_exactly_planar());
    for (std::size_t k = 0; k < fp.size(); ++k) {
      const std::size_t kr = (k + fp.size() - r) % fp.size();  // corner k of fp in fr
      RC_ASSERT(fr.corner(kr) == fp.corner(k));
      RC_ASSERT(fr.corner_side(kr) == fp.corner_side(k));
      RC_ASSERT(to_q(fr.lifted_corner(kr)) == to_q(fp.lifted_corner(k)));
    }
    for (int i = 0; i < 10; ++i) {
      const Point3 p = *query_point(s.corners);
      RC_ASSERT(fp.side(p) == fr.side(p));
    }
  });
}

TEST_CASE("FracturePolygon: reversal flips every side") {
  rc::prop("sides flip, On stays On", [] {
    const tg::PolygonSample s = *tg::any_convex_polygon();
    const FracturePolygon fp(s.corners);
    const FracturePolygon fr(reversed(s.corners));
    RC_ASSERT(fp.projection_axis() == fr.projection_axis());
    RC_ASSERT(fr.projected_orientation() == opposite(fp.projected_orientation()));
    for (int i = 0; i < 10; ++i) {
      const Point3 p = *query_point(s.corners);
      RC_ASSERT(fr.side(p) == opposite(fp.side(p)));
    }
    for (std::size_t k = 0; k < fp.size(); ++k)
      RC_ASSERT(fr.corner_side(fp.size() - 1 - k) == opposite(fp.corner_side(k)));
  });
}

TEST_CASE("FracturePolygon: scaling by a power of two changes nothing exact") {
  rc::prop("2^e scaling", [] {
    const tg::PolygonSample s = *tg::any_convex_polygon();
    const int e = *rc::gen::element(-900, -600, -300, 300, 600, 950);
    const FracturePolygon fp(s.corners);
    const Corners sc = scaled(s.corners, e);
    RC_PRE(scaled(sc, -e) == s.corners);  // the scaling is exact (no subnormal coordinate)
    const FracturePolygon fs(sc);
    RC_ASSERT(fs.plane_corners() == fp.plane_corners());
    RC_ASSERT(fs.projection_axis() == fp.projection_axis());
    RC_ASSERT(fs.projected_orientation() == fp.projected_orientation());
    RC_ASSERT(fs.is_exactly_planar() == fp.is_exactly_planar());
    for (std::size_t k = 0; k < fp.size(); ++k) RC_ASSERT(fs.corner_side(k) == fp.corner_side(k));
    RC_ASSERT(fs.diameter_inexact() == Approx(std::ldexp(fp.diameter_inexact(), e)).epsilon(1e-12));
    const Point3 p = *query_point(s.corners);
    if (scaled(scaled(p, e), -e) == p && is_finite(scaled(p, e)))
      RC_ASSERT(fs.side(scaled(p, e)) == fp.side(p));
  });
  SECTION("a unit square at 1e-300 and 1e300, and a tiny square far from the origin") {
    for (int e : {-1000, -1070, 1000, 1020}) {
      const Corners c = scaled(kSquare, e);
      const FracturePolygon fp(c);
      CHECK(fp.projection_axis() == 2);
      CHECK(fp.normal_inexact().z == Approx(1.0));
    }
    // A 1e-300 square at distance 1 from the origin is not representable, but at 1e-290 it is.
    const double d = 1e-290, t = 1e-300;
    const Corners far = {{d, d, 0}, {d + t, d, 0}, {d + t, d + t, 0}, {d, d + t, 0}};
    const FracturePolygon fp(far);
    CHECK(fp.projection_axis() == 2);
    CHECK(fp.normal_inexact().z == Approx(1.0));
    // Mixed: a huge coordinate shared by all corners, tiny differences in the others.
    const double H = 1e300;
    const Corners mixed = {{H, 0, 0}, {H, t, 0}, {H, t, t}, {H, 0, t}};
    const FracturePolygon fm(mixed);
    CHECK(fm.projection_axis() == 0);
    CHECK(std::fabs(fm.normal_inexact().x) == Approx(1.0));
  }
}

// ---------------------------------------------------------------------------------------
// Lifted corners, planarity, projection.

TEST_CASE("FracturePolygon: lifted corners are exactly on the plane") {
  rc::prop("lift along the projection axis, as the reference does", [] {
    const tg::PolygonSample s = *tg::any_convex_polygon();
    const FracturePolygon fp(s.corners);
    const ref::Polygon rp = reference_of(fp);
    const int axis = fp.projection_axis();
    bool all_on = true;
    for (std::size_t k = 0; k < fp.size(); ++k) {
      const ref::QPoint lifted = to_q(fp.lifted_corner(k));
      RC_ASSERT(rp.plane.side(lifted) == 0);
      RC_ASSERT(ref::orient3d(ref::to_q(fp.plane().a()), ref::to_q(fp.plane().b()),
                              ref::to_q(fp.plane().c()), lifted) == 0);
      RC_ASSERT(lifted == rp.corners[k]);
      // Only the projection-axis coordinate moves.
      const ref::QPoint in = ref::to_q(fp.corner(k));
      for (int i = 0; i < 3; ++i)
        if (i != axis) RC_ASSERT(lifted[i] == in[i]);
      const int side = rp.plane.side(in);
      RC_ASSERT(to_int(fp.corner_side(k)) == side);
      if (side == 0) RC_ASSERT(lifted == in);
      all_on = all_on && side == 0;
    }
    RC_ASSERT(fp.is_exactly_planar() == all_on);
    // The offset is an inexact measure: zero when planar, tiny (possibly rounded to 0) else.
    if (all_on) RC_ASSERT(fp.max_corner_offset_inexact() == 0);
    RC_ASSERT(fp.max_corner_offset_inexact() <= 1e-6 * fp.diameter_inexact());
    RC_CLASSIFY(!all_on, "not exactly planar");
  });
}

TEST_CASE("FracturePolygon: non-planar within tolerance is accepted") {
  rc::prop("rounded and nudged placements", [] {
    const tg::PolygonSample s = *rc::gen::oneOf(tg::convex_polygon(tg::Placement::RoundedPlane),
                                                tg::convex_polygon(tg::Placement::Nudged));
    const FracturePolygon fp(s.corners);
    RC_ASSERT(fp.max_corner_offset_inexact() <= 1e-6 * fp.diameter_inexact());
  });
  // A square with a corner 1e-9 off (relative to diameter sqrt 2): accepted, not exactly planar.
  const Corners c = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 1e-9}};
  const FracturePolygon fp(c);
  CHECK_FALSE(fp.is_exactly_planar());
  CHECK(fp.max_corner_offset_inexact() == Approx(1e-9).epsilon(1e-6));
  CHECK(fp.corner_side(fp.plane_corners()[0]) == Side::On);
  CHECK(fp.corner_side(fp.plane_corners()[1]) == Side::On);
  CHECK(fp.corner_side(fp.plane_corners()[2]) == Side::On);
}

TEST_CASE("FracturePolygon: projection axis and projected orientation") {
  rc::prop("axis is a largest normal component; orientation is the projected winding", [] {
    const tg::PolygonSample s = *tg::any_convex_polygon();
    const FracturePolygon fp(s.corners);
    const ref::Polygon rp = reference_of(fp);
    const ref::QPoint& nrm = rp.plane.normal;
    const int axis = fp.projection_axis();
    RC_ASSERT(ref::sign(nrm[axis]) != 0);
    const ref::Q slack = ref::Q(1) - ref::Q(1) / ref::Q(1 << 30);
    for (int i = 0; i < 3; ++i) RC_ASSERT(abs(nrm[i]) * slack <= abs(nrm[axis]));
    // Orientation of the projected (lifted) corners: the sign of the shoelace area.
    RC_ASSERT(to_int(fp.projected_orientation()) == ref::sign(rp.projected_area2()));
    // ... which is also the sign of the normal's component along the axis.
    RC_ASSERT(to_int(fp.projected_orientation()) == ref::sign(nrm[axis]));
    // Unit normal, parallel to the exact one.
    const Point3 n = fp.normal_inexact();
    RC_ASSERT(std::fabs(norm_inexact(n) - 1) < 1e-12);
    const Point3 nd = ref::round_to_double(nrm);
    const double scale = std::max({std::fabs(nd.x), std::fabs(nd.y), std::fabs(nd.z)});
    const Point3 nu{nd.x / scale, nd.y / scale, nd.z / scale};
    const Point3 cr = cross_inexact(n, nu);
    RC_ASSERT(norm_inexact(cr) < 1e-9);
    RC_ASSERT(dot_inexact(n, nu) > 0);
    // When the generator put the polygon in an axis-aligned plane, that axis is the answer.
    if (s.placement == tg::Placement::AxisAligned) RC_ASSERT(axis == s.w_axis);
  });
  // Ties between components: the axis must have a non-zero exact component.
  const Corners diag = {{0, 0, 0}, {1, -1, 0}, {1, -1, 1}, {0, 0, 1}};  // normal along (1,1,0)
  const FracturePolygon fp(diag);
  CHECK((fp.projection_axis() == 0 || fp.projection_axis() == 1));
}

TEST_CASE("FracturePolygon: exact side overload and exact plane agree with the double side") {
  rc::prop("side(ExactPoint3), exact_plane()", [] {
    const tg::PolygonSample s = *tg::any_convex_polygon();
    const FracturePolygon fp(s.corners);
    const Epeck::Plane_3 pl = fp.exact_plane();
    for (int i = 0; i < 5; ++i) {
      const Point3 p = *query_point(s.corners);
      RC_ASSERT(fp.side(to_exact(p)) == fp.side(p));
      RC_ASSERT(to_side(to_sign(pl.oriented_side(to_exact(p)))) == fp.side(p));
    }
    // Lifted corners and a rational point between two of them are On.
    const std::size_t k = *tg::uniform<std::size_t>(0, fp.size() - 1);
    RC_ASSERT(fp.side(fp.lifted_corner(k)) == Side::On);
    const ExactPoint3 mid = CGAL::midpoint(fp.lifted_corner(k), fp.lifted_corner(fp.next(k)));
    RC_ASSERT(fp.side(mid) == Side::On);
    const ExactPoint3 third =
        fp.lifted_corner(k) + (fp.lifted_corner(fp.next(k)) - fp.lifted_corner(k)) / ExactNumber(3);
    RC_ASSERT(fp.side(third + fp.exact_plane().orthogonal_vector() / ExactNumber(1 << 30)) == Side::Above);
  });
}

TEST_CASE("FracturePolygon: accessors") {
  const FracturePolygon fp({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}});
  CHECK(fp.size() == 4);
  CHECK(fp.next(0) == 1);
  CHECK(fp.next(3) == 0);
  CHECK(fp.corner(2) == Point3{2, 1, 0});
  CHECK(fp.corners().size() == 4);
  CHECK(fp.diameter_inexact() == Approx(std::sqrt(5.0)));
}

// ---------------------------------------------------------------------------------------
// remove_collinear_corners.

TEST_CASE("remove_collinear_corners") {
  SECTION("removes corners strictly inside an edge, and repeated ones") {
    const Corners c = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 0, 0}, {2, 1, 0},
                       {2, 2, 0}, {1, 2, 0}, {0, 2, 0}, {0, 1, 0}, {0, 0, 0}};
    const Corners expected = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    CHECK(remove_collinear_corners(c) == expected);
    CHECK_NOTHROW(FracturePolygon(remove_collinear_corners(c)));
  }
  SECTION("a split corner 0 (first corner in the middle of the closing edge)") {
    const Corners c = {{1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 0}};
    const Corners expected = {{2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 0}};
    CHECK(remove_collinear_corners(c) == expected);
  }
  SECTION("keeps spikes (collinear but not between) for validation to reject") {
    const Corners c = {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {1, 1, 0}};
    CHECK(remove_collinear_corners(c) == c);
  }
  SECTION("keeps a triangle, and corners one ulp off the line") {
    const Corners tri = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    CHECK(remove_collinear_corners(tri) == tri);
    const Corners c = {{0, 0, 0}, {1, std::nextafter(0.0, -1.0), 0}, {2, 0, 0}, {2, 2, 0}};
    CHECK(remove_collinear_corners(c) == c);
  }
  SECTION("non-finite corners are left alone") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const Corners c = {{0, 0, 0}, {nan, 0, 0}, {2, 0, 0}, {2, 2, 0}};
    const Corners r = remove_collinear_corners(c);
    REQUIRE(r.size() == 4);
    CHECK(std::isnan(r[1].x));
  }
  SECTION("random convex polygons with points inserted on edges are restored") {
    rc::prop("insert then remove", [] {
      const tg::PolygonSample s = *tg::integer_convex_polygon();
      Corners with;
      std::size_t inserted = 0;
      for (std::size_t k = 0; k < s.corners.size(); ++k) {
        with.push_back(s.corners[k]);
        if (*tg::coin()) with.push_back(s.corners[k]);  // a repeated corner
        const int extra = *tg::uniform(0, 2);
        for (int i = 1; i <= extra; ++i) {
          // Points at i/4 and beyond along edge k, in order.
          with.push_back(tg::on_edge_line(s.corners, k, ref::Q(i) / ref::Q(4)));
          ++inserted;
        }
      }
      const int e = *rc::gen::element(0, 1000, -1000);
      const Corners r = remove_collinear_corners(scaled(with, e));
      RC_ASSERT(r == scaled(s.corners, e));
      RC_CLASSIFY(inserted > 0, "points inserted");
    });
  }
}
