// Tests of orient.h (orient3d, orient2d, are_collinear, side_of_plane) against the rational
// reference, and self-checks of the reference itself (rounding, orientation convention).

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <cmath>
#include <limits>

#include "dfnkit/kernel/exact.h"
#include "dfnkit/kernel/orient.h"
#include "support/exact_reference.h"
#include "support/generators.h"

using namespace dfn::kernel;
namespace ref = dfn::reference;
namespace tg = dfn::testgen;

namespace {

int sgn(Sign s) { return to_int(s); }

Point3 scaled(const Point3& p, int e) {
  return {std::ldexp(p.x, e), std::ldexp(p.y, e), std::ldexp(p.z, e)};
}

// Four small-integer points with d exactly coplanar with a, b, c (dyadic combination).
struct CoplanarQuad {
  Point3 a, b, c, d;
};
rc::Gen<CoplanarQuad> coplanar_quad() {
  return rc::gen::exec([] {
    const Point3 a = *tg::point_of(tg::small_int_coord(16));
    Point3 b = *tg::point_of(tg::small_int_coord(16));
    Point3 c = *tg::point_of(tg::small_int_coord(16));
    if (ref::collinear(a, b, c)) {  // no rejection loop: it could spin while shrinking
      b = {a.x + 1, a.y - 2, a.z + 3};
      c = {a.x - 3, a.y + 1, a.z + 2};
    }
    const Point3 d = tg::affine_exact(a, b, c, *tg::dyadic_q(3), *tg::dyadic_q(3));
    return CoplanarQuad{a, b, c, d};
  });
}

}  // namespace

// ---------------------------------------------------------------------------------------
// The reference itself.

TEST_CASE("reference: rounding of exact doubles is the identity") {
  rc::prop("round_to_double(to_q(d)) == d", [] {
    const double d = *rc::gen::oneOf(tg::any_scale_coord(), tg::full_mantissa_coord(-1074, 1023));
    RC_ASSERT(ref::round_to_double(ref::to_q(d)) == d);
  });
  // Subnormals and the extremes, explicitly.
  for (double d : {std::numeric_limits<double>::denorm_min(), 3 * std::numeric_limits<double>::denorm_min(),
                   std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                   -std::numeric_limits<double>::max(), 1.0, -0.5, 0.1})
    CHECK(ref::round_to_double(ref::to_q(d)) == d);
}

TEST_CASE("reference: rounding of midpoints goes to even, off-midpoints to the nearer") {
  rc::prop("midpoints and their neighbours", [] {
    const double lo = *rc::gen::oneOf(tg::full_mantissa_coord(-1074, 1022), tg::random_coord());
    const double hi = std::nextafter(lo, std::numeric_limits<double>::infinity());
    RC_PRE(std::isfinite(hi));
    const ref::Q mid = (ref::to_q(lo) + ref::to_q(hi)) / 2;
    const ref::Q gap = ref::to_q(hi) - ref::to_q(lo);
    // The even one of two neighbours has an even last mantissa bit; frexp exposes it.
    auto is_even = [](double x) {
      if (x == 0) return true;
      int e;
      const double f = std::frexp(x, &e);
      // Mantissa as an integer of 53 bits, or fewer for subnormals: x / denorm_min is an
      // exact integer for |x| < 2^-1021; for larger x scale to 53 bits.
      const double m = (e < -1021) ? x / std::numeric_limits<double>::denorm_min()
                                   : std::ldexp(f, 53);
      return std::fmod(m, 2.0) == 0;
    };
    const double expected_mid = is_even(lo) ? lo : hi;
    RC_ASSERT(is_even(lo) != is_even(hi));
    RC_ASSERT(ref::round_to_double(mid) == expected_mid);
    const ref::Q tiny = gap / ref::Q(1 << 20) / ref::Q(1 << 20);
    RC_ASSERT(ref::round_to_double(mid - tiny) == lo);
    RC_ASSERT(ref::round_to_double(mid + tiny) == hi);
    RC_ASSERT(ref::round_to_double(-(mid + tiny)) == -hi);
  });
  // Overflow threshold: above DBL_MAX + half an ulp is infinity, below is DBL_MAX.
  const double mx = std::numeric_limits<double>::max();
  const ref::Q half_ulp = ref::to_q(std::ldexp(1.0, 970));
  CHECK(ref::round_to_double(ref::to_q(mx) + half_ulp / 2) == mx);
  CHECK(std::isinf(ref::round_to_double(ref::to_q(mx) + half_ulp)));
  CHECK(ref::round_to_double(ref::Q(1) / 3) == 1.0 / 3);
  CHECK(ref::round_to_double(ref::Q(-2) / 3) == -2.0 / 3);
}

TEST_CASE("reference: orientation convention") {
  // Normal (1,0,0) x (0,1,0) = +z: (0,0,1) is above, (0,0,-1) below.
  CHECK(ref::orient3d(Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0, 0, 1}) == 1);
  CHECK(ref::orient3d(Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0, 0, -1}) == -1);
  CHECK(ref::orient3d(Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{5, 7, 0}) == 0);
  CHECK(ref::orient2d(0.0, 0.0, 1.0, 0.0, 0.0, 1.0) == 1);  // left of the x axis
  CHECK(ref::orient2d(0.0, 0.0, 1.0, 0.0, 0.0, -1.0) == -1);
}

// ---------------------------------------------------------------------------------------
// orient3d.

TEST_CASE("orient3d: fixed cases") {
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0};
  CHECK(orient3d(o, x, y, Point3{0, 0, 1}) == Sign::Positive);
  CHECK(orient3d(o, x, y, Point3{0, 0, -1}) == Sign::Negative);
  CHECK(orient3d(o, x, y, Point3{3, -4, 0}) == Sign::Zero);
  CHECK(orient3d(o, y, x, Point3{0, 0, 1}) == Sign::Negative);
  CHECK(side_of_plane(o, x, y, Point3{0, 0, 1e-300}) == Side::Above);
  CHECK(side_of_plane(o, x, y, Point3{0, 0, -std::numeric_limits<double>::denorm_min()}) ==
        Side::Below);
  // Degenerate plane: every point is "coplanar".
  CHECK(orient3d(o, x, Point3{2, 0, 0}, Point3{0, 0, 1}) == Sign::Zero);
  CHECK(orient3d(o, o, y, Point3{0, 0, 1}) == Sign::Zero);
  // A classic near-degenerate case: 0.1-based points are not exactly coplanar in doubles.
  const Point3 a{0.1, 0.1, 0.1}, b{0.2, 0.2, 0.2}, c{0.3, 0.3, 0.3};
  CHECK(sgn(orient3d(a, b, Point3{0.1, 0.2, 0.3}, c)) == ref::orient3d(a, b, Point3{0.1, 0.2, 0.3}, c));
}

TEST_CASE("orient3d: agrees with the reference on random points of every scale") {
  rc::prop("one scale per point", [] {
    const Point3 a = *tg::point_one_scale(), b = *tg::point_one_scale(),
                 c = *tg::point_one_scale(), d = *tg::point_one_scale();
    RC_ASSERT(sgn(orient3d(a, b, c, d)) == ref::orient3d(a, b, c, d));
  });
  rc::prop("mixed scales in one point", [] {
    const Point3 a = *tg::point_mixed_scale(), b = *tg::point_mixed_scale(),
                 c = *tg::point_mixed_scale(), d = *tg::point_mixed_scale();
    RC_ASSERT(sgn(orient3d(a, b, c, d)) == ref::orient3d(a, b, c, d));
  });
  rc::prop("antisymmetric under swapping two points", [] {
    const Point3 a = *tg::point_one_scale(), b = *tg::point_one_scale(),
                 c = *tg::point_one_scale(), d = *tg::point_one_scale();
    const Sign s = orient3d(a, b, c, d);
    RC_ASSERT(orient3d(b, a, c, d) == opposite(s));
    RC_ASSERT(orient3d(a, c, b, d) == opposite(s));
    RC_ASSERT(orient3d(a, b, d, c) == opposite(s));
    RC_ASSERT(orient3d(b, c, d, a) == opposite(s));  // a cyclic shift of four is odd
  });
}

TEST_CASE("orient3d: exactly coplanar points, at unit scale and scaled by 2^+-1000") {
  rc::prop("coplanar is Zero", [] {
    const CoplanarQuad q = *coplanar_quad();
    RC_ASSERT(ref::orient3d(q.a, q.b, q.c, q.d) == 0);  // the construction is exact
    RC_ASSERT(orient3d(q.a, q.b, q.c, q.d) == Sign::Zero);
    for (int e : {1000, -1000, 900, -1020}) {
      const Point3 a = scaled(q.a, e), b = scaled(q.b, e), c = scaled(q.c, e), d = scaled(q.d, e);
      RC_ASSERT(ref::orient3d(a, b, c, d) == 0);
      RC_ASSERT(orient3d(a, b, c, d) == Sign::Zero);
    }
  });
}

TEST_CASE("orient3d: one ulp off a coplanar configuration") {
  rc::prop("nudged points agree with the reference", [] {
    const CoplanarQuad q = *coplanar_quad();
    const int e = *rc::gen::element(0, 1000, -1000, 40, -40);
    const Point3 a = scaled(q.a, e), b = scaled(q.b, e), c = scaled(q.c, e);
    const Point3 d = *tg::ulp_neighbour(scaled(q.d, e), 1);
    const int expected = ref::orient3d(a, b, c, d);
    RC_ASSERT(sgn(orient3d(a, b, c, d)) == expected);
    RC_CLASSIFY(expected == 0, "still coplanar");
  });
  // A point one ulp above/below the plane z = 1 at large and small scales.
  for (double s : {1.0, 1e300, 1e-300, 1e-310}) {
    const Point3 a{0, 0, s}, b{s, 0, s}, c{0, s, s};
    const Point3 up{s / 3, s / 7, std::nextafter(s, 2 * s)};
    const Point3 down{s / 3, s / 7, std::nextafter(s, 0.0)};
    CHECK(orient3d(a, b, c, up) == Sign::Positive);
    CHECK(orient3d(a, b, c, down) == Sign::Negative);
    CHECK(orient3d(a, b, c, Point3{s / 3, s / 7, s}) == Sign::Zero);
  }
}

TEST_CASE("orient3d: exact-point overload agrees with the reference") {
  rc::prop("rational points thirds along edges", [] {
    const CoplanarQuad q = *coplanar_quad();
    const Point3 d = *tg::point_one_scale();
    // ExactPoint3 at a + (b - a) / 3: not a double; coplanar with a, b and anything.
    const ExactPoint3 ea = to_exact(q.a), eb = to_exact(q.b);
    const ExactPoint3 third = ea + (eb - ea) / ExactNumber(3);
    const ref::QPoint rthird = ref::lerp(ref::to_q(q.a), ref::to_q(q.b), ref::Q(1) / 3);
    RC_ASSERT(orient3d(ea, eb, third, to_exact(d)) == Sign::Zero);
    RC_ASSERT(sgn(orient3d(ea, third, to_exact(q.c), to_exact(d))) ==
              ref::orient3d(ref::to_q(q.a), rthird, ref::to_q(q.c), ref::to_q(d)));
    RC_ASSERT(sgn(orient3d(to_exact(q.a), to_exact(q.b), to_exact(q.c), to_exact(d))) ==
              ref::orient3d(q.a, q.b, q.c, d));
  });
}

// ---------------------------------------------------------------------------------------
// orient2d.

TEST_CASE("orient2d: agrees with the reference") {
  rc::prop("random of every scale", [] {
    const auto g = rc::gen::oneOf(tg::any_scale_coord(), tg::any_scale_coord());
    const double a0 = *g, a1 = *g, b0 = *g, b1 = *g, c0 = *g, c1 = *g;
    RC_ASSERT(sgn(orient2d(a0, a1, b0, b1, c0, c1)) == ref::orient2d(a0, a1, b0, b1, c0, c1));
  });
  rc::prop("collinear by construction, scaled and nudged", [] {
    const double a0 = *tg::small_int_coord(), a1 = *tg::small_int_coord();
    const double b0 = *tg::small_int_coord(), b1 = *tg::small_int_coord();
    const ref::Q t = *tg::dyadic_q(3);
    const double c0 = ref::exact_double(ref::to_q(a0) + t * (ref::to_q(b0) - ref::to_q(a0)));
    const double c1 = ref::exact_double(ref::to_q(a1) + t * (ref::to_q(b1) - ref::to_q(a1)));
    const int e = *rc::gen::element(0, 1000, -1000);
    auto s = [e](double v) { return std::ldexp(v, e); };
    RC_ASSERT(orient2d(s(a0), s(a1), s(b0), s(b1), s(c0), s(c1)) == Sign::Zero);
    const double n0 = tg::nudge(s(c0), *tg::uniform(-1, 1));
    const double n1 = tg::nudge(s(c1), *tg::uniform(-1, 1));
    RC_ASSERT(sgn(orient2d(s(a0), s(a1), s(b0), s(b1), n0, n1)) ==
              ref::orient2d(s(a0), s(a1), s(b0), s(b1), n0, n1));
  });
  CHECK(orient2d(0, 0, 1, 0, 0.5, 1e-300) == Sign::Positive);
  CHECK(orient2d(0, 0, 1, 0, 0.5, -1e-300) == Sign::Negative);
  CHECK(orient2d(0, 0, 1, 1, 0.1, 0.1) == Sign::Zero);
  // Orientation flips with the order of a and b.
  CHECK(orient2d(1, 0, 0, 0, 0.5, 1) == Sign::Negative);
}

// ---------------------------------------------------------------------------------------
// are_collinear.

TEST_CASE("are_collinear: agrees with the reference") {
  rc::prop("random", [] {
    const Point3 a = *tg::point_one_scale(), b = *tg::point_one_scale(),
                 c = *tg::point_one_scale();
    RC_ASSERT(are_collinear(a, b, c) == ref::collinear(a, b, c));
  });
  rc::prop("on a line by construction, scaled, then nudged", [] {
    const Point3 a = *tg::point_of(tg::small_int_coord(16));
    const Point3 b = *tg::point_of(tg::small_int_coord(16));
    const ref::Q t = *tg::dyadic_q(3);
    const Point3 c = ref::exact_double(ref::lerp(ref::to_q(a), ref::to_q(b), t));
    const int e = *rc::gen::element(0, 1000, -1000);
    RC_ASSERT(are_collinear(scaled(a, e), scaled(b, e), scaled(c, e)));
    const Point3 n = *tg::ulp_neighbour(scaled(c, e), 1);
    RC_ASSERT(are_collinear(scaled(a, e), scaled(b, e), n) ==
              ref::collinear(scaled(a, e), scaled(b, e), n));
  });
  const Point3 p{1, 2, 3};
  CHECK(are_collinear(p, p, Point3{4, 5, 7}));  // coincident points are on a line
  CHECK(are_collinear(p, p, p));
  CHECK(are_collinear(Point3{0, 0, 0}, Point3{1, 1, 1}, Point3{1e300, 1e300, 1e300}));
  // Collinear in the xy projection but not in 3D.
  CHECK_FALSE(are_collinear(Point3{0, 0, 0}, Point3{1, 1, 0}, Point3{2, 2, 1}));
  // Collinear in two projections but not the third is impossible; but one-ulp off is not.
  CHECK_FALSE(are_collinear(Point3{0, 0, 0}, Point3{1, 1, 1},
                            Point3{3, 3, std::nextafter(3.0, 4.0)}));
}
