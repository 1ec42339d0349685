// Tests of plane_classifier.h: classify() must equal orient3d(a, b, c, p) everywhere, in
// particular where its semi-static filter must hand over to the exact predicate.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <cmath>
#include <limits>
#include <vector>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/plane_classifier.h"
#include "support/exact_reference.h"
#include "support/generators.h"

using namespace dfn::kernel;
namespace ref = dfn::reference;
namespace tg = dfn::testgen;

namespace {

int sd(Side s) { return to_int(s); }

Point3 scaled(const Point3& p, int e) {
  return {std::ldexp(p.x, e), std::ldexp(p.y, e), std::ldexp(p.z, e)};
}

// Checks classify(p) against the reference and against orient3d.
void check_point(const PlaneClassifier& pc, const Point3& p) {
  const int expected = ref::orient3d(pc.a(), pc.b(), pc.c(), p);
  RC_ASSERT(sd(pc.classify(p)) == expected);
  RC_ASSERT(pc.classify(p) == side_of_plane(pc.a(), pc.b(), pc.c(), p));
}

struct PlaneSample {
  Point3 a, b, c;
};

// Three non-collinear small-integer points.
rc::Gen<PlaneSample> integer_plane(int lim = 16) {
  return rc::gen::exec([lim] {
    PlaneSample s;
    s.a = *tg::point_of(tg::small_int_coord(lim));
    s.b = *tg::point_of(tg::small_int_coord(lim));
    s.c = *tg::point_of(tg::small_int_coord(lim));
    if (ref::collinear(s.a, s.b, s.c)) {  // no rejection loop: it could spin while shrinking
      s.b = {s.a.x + 1, s.a.y - 2, s.a.z + 3};
      s.c = {s.a.x - 3, s.a.y + 1, s.a.z + 2};
    }
    return s;
  });
}

// A point exactly on the plane of an integer plane sample, nudged by up to `ulps` ulps.
rc::Gen<Point3> near_plane_point(PlaneSample s, int e, int ulps) {
  return rc::gen::exec([=] {
    const Point3 on = tg::affine_exact(s.a, s.b, s.c, *tg::dyadic_q(4), *tg::dyadic_q(4));
    return *tg::ulp_neighbour(scaled(on, e), ulps);
  });
}

// Either a near-plane point or an arbitrary one.
rc::Gen<Point3> coin_point(PlaneSample s, int e) {
  return rc::gen::oneOf(near_plane_point(s, e, 1), tg::point_one_scale());
}

}  // namespace

TEST_CASE("PlaneClassifier: fixed cases") {
  const PlaneClassifier pc({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  CHECK(pc.classify({0, 0, 1}) == Side::Above);
  CHECK(pc.classify({0, 0, -1}) == Side::Below);
  CHECK(pc.classify({5, -3, 0}) == Side::On);
  CHECK(pc.classify({0, 0, 0}) == Side::On);  // p == a: zero differences
  CHECK(pc.classify({1, 0, 0}) == Side::On);  // p == b
  CHECK(pc.classify({0, 0, std::numeric_limits<double>::denorm_min()}) == Side::Above);
  CHECK(pc.classify({1e300, -1e300, -std::numeric_limits<double>::denorm_min()}) == Side::Below);
  CHECK(pc.a() == Point3{0, 0, 0});
  CHECK(pc.b() == Point3{1, 0, 0});
  CHECK(pc.c() == Point3{0, 1, 0});
  // Orientation follows (b - a) x (c - a).
  const PlaneClassifier flipped({0, 0, 0}, {0, 1, 0}, {1, 0, 0});
  CHECK(flipped.classify({0, 0, 1}) == Side::Below);
}

TEST_CASE("PlaneClassifier: agrees with orient3d on random planes and points") {
  rc::prop("one scale per point", [] {
    const Point3 a = *tg::point_one_scale(), b = *tg::point_one_scale(),
                 c = *tg::point_one_scale();
    RC_PRE(!ref::collinear(a, b, c));
    const PlaneClassifier pc(a, b, c);
    for (int i = 0; i < 8; ++i) check_point(pc, *tg::point_one_scale());
    check_point(pc, a);
    check_point(pc, b);
    check_point(pc, c);
  });
  rc::prop("mixed scales", [] {
    const Point3 a = *tg::point_mixed_scale(), b = *tg::point_mixed_scale(),
                 c = *tg::point_mixed_scale();
    RC_PRE(!ref::collinear(a, b, c));
    const PlaneClassifier pc(a, b, c);
    for (int i = 0; i < 8; ++i) check_point(pc, *tg::point_mixed_scale());
  });
}

TEST_CASE("PlaneClassifier: points exactly on the plane and one or two ulps off") {
  rc::prop("near-plane points at unit scale and scaled", [] {
    const PlaneSample s = *integer_plane();
    const int e = *rc::gen::element(0, 30, -30, 300, -300, 1000, -1000);
    const PlaneClassifier pc(scaled(s.a, e), scaled(s.b, e), scaled(s.c, e));
    int on = 0;
    for (int i = 0; i < 8; ++i) {
      const Point3 p = *near_plane_point(s, e, 2);
      check_point(pc, p);
      on += pc.classify(p) == Side::On;
    }
    RC_CLASSIFY(on > 0, "some point on the plane");
  });
  rc::prop("exactly on the plane is On", [] {
    const PlaneSample s = *integer_plane();
    const int e = *rc::gen::element(0, 300, -300, 1000, -1000);
    const PlaneClassifier pc(scaled(s.a, e), scaled(s.b, e), scaled(s.c, e));
    const Point3 p = *near_plane_point(s, e, 0);
    RC_ASSERT(ref::orient3d(pc.a(), pc.b(), pc.c(), p) == 0);
    RC_ASSERT(pc.classify(p) == Side::On);
  });
  rc::prop("a general plane (full-mantissa corners), points nudged off a rounded on-plane point",
           [] {
             const Point3 a = *tg::point_of(tg::random_coord()), b = *tg::point_of(tg::random_coord()),
                          c = *tg::point_of(tg::random_coord());
             RC_PRE(!ref::collinear(a, b, c));
             const PlaneClassifier pc(a, b, c);
             // The rounded rational point a + l (b - a) + m (c - a) is within rounding of the plane.
             const ref::QPoint qa = ref::to_q(a);
             const ref::QPoint x = ref::add(
                 qa, ref::add(ref::scale(*tg::dyadic_q(2), ref::sub(ref::to_q(b), qa)),
                              ref::scale(*tg::dyadic_q(2), ref::sub(ref::to_q(c), qa))));
             const Point3 p0 = ref::round_to_double(x);
             for (int i = 0; i < 6; ++i) check_point(pc, *tg::ulp_neighbour(p0, 3));
           });
}

TEST_CASE("PlaneClassifier: filter hand-over ranges") {
  // The semi-static filter is valid for max |differences| in [1e-97, 1e102); outside it (and
  // for zero differences) classify must still be exact.
  rc::prop("differences below 1e-97", [] {
    const PlaneSample s = *integer_plane();
    const int e = *rc::gen::element(-330, -340, -400, -1000, -1030);  // 2^-330 ~ 4e-100
    const PlaneClassifier pc(scaled(s.a, e), scaled(s.b, e), scaled(s.c, e));
    for (int i = 0; i < 6; ++i) check_point(pc, *near_plane_point(s, e, 2));
  });
  rc::prop("differences above 1e102", [] {
    const PlaneSample s = *integer_plane();
    const int e = *rc::gen::element(340, 350, 400, 1000, 1015);  // 2^340 ~ 2e102
    const PlaneClassifier pc(scaled(s.a, e), scaled(s.b, e), scaled(s.c, e));
    for (int i = 0; i < 6; ++i) check_point(pc, *near_plane_point(s, e, 2));
  });
  rc::prop("plane vectors in range, query differences out of range", [] {
    const PlaneSample s = *integer_plane();
    const PlaneClassifier pc(s.a, s.b, s.c);
    // A point far away (> 1e102) or very close (< 1e-97) to a, near the plane or not.
    const int e = *rc::gen::element(-400, -340, 340, 400, 1000);
    const Point3 dir = tg::affine_exact(s.a, s.b, s.c, *tg::dyadic_q(2), *tg::dyadic_q(2));
    const ref::QPoint off = ref::sub(ref::to_q(dir), ref::to_q(s.a));
    const ref::QPoint scaled_off = ref::scale(ref::to_q(std::ldexp(1.0, e)), off);
    const Point3 p = ref::round_to_double(ref::add(ref::to_q(s.a), scaled_off));
    check_point(pc, p);
    check_point(pc, *tg::ulp_neighbour(p, 2));
  });
  rc::prop("one plane vector tiny, the other ordinary", [] {
    const Point3 a = *tg::point_of(tg::small_int_coord());
    const Point3 db = *tg::point_of(tg::tiny_coord());
    const Point3 c = *tg::point_of(tg::small_int_coord());
    const Point3 b{a.x + db.x, a.y + db.y, a.z + db.z};
    RC_PRE(!ref::collinear(a, b, c));
    const PlaneClassifier pc(a, b, c);
    for (int i = 0; i < 6; ++i) check_point(pc, *tg::ulp_neighbour(*tg::point_of(tg::small_int_coord()), 1));
    check_point(pc, *tg::ulp_neighbour(a, 1));
  });
  SECTION("boundary values of the safe range") {
    // Plane z = 0 through corners of size exactly 1e-97 and just below it, and 1e102 and
    // just below; query differences at the same boundaries.
    const double lo = 1e-97, hi = 1e102;
    for (double s : {lo, std::nextafter(lo, 0.0), std::nextafter(lo, 1.0), hi,
                     std::nextafter(hi, 0.0)}) {
      const PlaneClassifier pc({0, 0, 0}, {s, 0, 0}, {0, s, 0});
      for (double q : {lo, std::nextafter(lo, 0.0), hi, std::nextafter(hi, 0.0), 1.0, 0.0}) {
        for (double z : {0.0, std::numeric_limits<double>::denorm_min(), -1e-300, 1e-200, -q}) {
          const Point3 p{q, q, z};
          CAPTURE(s, q, z);
          CHECK(sd(pc.classify(p)) == ref::orient3d(pc.a(), pc.b(), pc.c(), p));
        }
      }
    }
  }
  SECTION("zero differences in some coordinates") {
    const PlaneClassifier pc({1, 2, 3}, {4, 6, 3}, {1, 2, 8});
    for (const Point3& p : {Point3{1, 2, 3}, Point3{1, 2, 100}, Point3{1, 7, 3}, Point3{9, 2, 3},
                            Point3{1, std::nextafter(2.0, 3.0), 3}})
      CHECK(sd(pc.classify(p)) == ref::orient3d(pc.a(), pc.b(), pc.c(), p));
  }
}

TEST_CASE("PlaneClassifier: batch classify equals single classify") {
  rc::prop("batch", [] {
    const PlaneSample s = *integer_plane();
    const int e = *rc::gen::element(0, -400, 400);
    const PlaneClassifier pc(scaled(s.a, e), scaled(s.b, e), scaled(s.c, e));
    const std::size_t n = *tg::uniform<std::size_t>(0, 40);
    std::vector<Point3> pts;
    for (std::size_t i = 0; i < n; ++i)
      pts.push_back(*coin_point(s, e));
    std::vector<Side> out(n, Side::On);
    std::vector<Side> sentinel(n + 1, Side::Above);
    pc.classify(pts.data(), n, out.data());
    pc.classify(pts.data(), n, sentinel.data());
    for (std::size_t i = 0; i < n; ++i) {
      RC_ASSERT(out[i] == pc.classify(pts[i]));
      RC_ASSERT(sd(out[i]) == ref::orient3d(pc.a(), pc.b(), pc.c(), pts[i]));
    }
    RC_ASSERT(sentinel[n] == Side::Above);  // writes exactly `count` results
  });
}

#if defined(DFNKIT_CHECKS)
TEST_CASE("PlaneClassifier: collinear or non-finite corners violate the precondition") {
  CHECK_THROWS_AS(PlaneClassifier({0, 0, 0}, {1, 1, 1}, {2, 2, 2}), AssertionError);
  CHECK_THROWS_AS(PlaneClassifier({0, 0, 0}, {0, 0, 0}, {2, 0, 2}), AssertionError);
  CHECK_THROWS_AS(PlaneClassifier({0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}), AssertionError);
}
#endif
