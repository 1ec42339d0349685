// Tests of segment_polygon.h: every CrossingKind and SegmentPart, degenerate ribs (through a
// corner, an edge, along an edge, one end on the plane), polygons sharing an edge, a
// non-planar (lifted) polygon, and a RapidCheck cross-check against the rational reference,
// which constructs the meeting point and locates it.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/segment_polygon.h"
#include "support/exact_reference.h"
#include "support/generators.h"

using namespace dfn::kernel;
namespace ref = dfn::reference;
namespace tg = dfn::testgen;

namespace {

using Corners = std::vector<Point3>;

ref::Polygon reference_of(const FracturePolygon& fp) {
  return ref::Polygon(fp.corners(), fp.plane().a(), fp.plane().b(), fp.plane().c(),
                      fp.projection_axis());
}

ref::Crossing to_ref(CrossingKind k) {
  switch (k) {
    case CrossingKind::None: return ref::Crossing::None;
    case CrossingKind::Interior: return ref::Crossing::Interior;
    case CrossingKind::OnEdge: return ref::Crossing::OnEdge;
    case CrossingKind::AtCorner: return ref::Crossing::AtCorner;
    case CrossingKind::Coplanar: return ref::Crossing::Coplanar;
  }
  return ref::Crossing::None;
}

ref::Part to_ref(SegmentPart p) {
  switch (p) {
    case SegmentPart::Source: return ref::Part::Source;
    case SegmentPart::Target: return ref::Part::Target;
    case SegmentPart::Inside: return ref::Part::Inside;
  }
  return ref::Part::Inside;
}

// Compares a kernel crossing with the reference's, field by field where meaningful.
bool agrees(const SegmentCrossing& k, const ref::CrossingResult& r) {
  if (to_ref(k.kind) != r.kind) return false;
  if (to_int(k.source_side) != r.source_side || to_int(k.target_side) != r.target_side)
    return false;
  if (k.meets() != r.meets()) return false;
  if (k.meets() && to_ref(k.at) != r.at) return false;
  if (k.kind == CrossingKind::OnEdge || k.kind == CrossingKind::AtCorner) return k.index == r.index;
  return k.index == -1;
}

void check_against_reference(const FracturePolygon& fp, const ref::Polygon& rp, const Point3& s,
                             const Point3& t) {
  if (s == t) return;
  const SegmentCrossing k = segment_crosses_polygon(fp, s, t);
  const ref::CrossingResult r = ref::segment_crossing(rp, s, t);
  RC_LOG() << "s " << s << " t " << t << " kernel " << to_string(k.kind) << ' ' << k.index << ' '
           << to_string(k.at) << " reference " << r << '\n';
  RC_ASSERT(agrees(k, r));
  // The overload with known sides gives the same answer.
  const SegmentCrossing k2 = segment_crosses_polygon(fp, s, t, fp.side(s), fp.side(t));
  RC_ASSERT(k2.kind == k.kind);
  RC_ASSERT(k2.index == k.index);
  RC_ASSERT(k2.at == k.at);
}

struct Expect {
  CrossingKind kind;
  int index;
  SegmentPart at;
};

void check(const FracturePolygon& fp, const Point3& s, const Point3& t, Expect e) {
  const SegmentCrossing c = segment_crosses_polygon(fp, s, t);
  CAPTURE(s.x, s.y, s.z, t.x, t.y, t.z);
  CHECK(to_string(c.kind) == std::string(to_string(e.kind)));
  CHECK(c.index == e.index);
  if (c.meets()) CHECK(to_string(c.at) == std::string(to_string(e.at)));
  // The reference agrees with the hand-written expectation.
  const ref::CrossingResult r = ref::segment_crossing(reference_of(fp), s, t);
  CHECK(r.kind == to_ref(e.kind));
  CHECK(r.index == e.index);
  if (r.meets()) CHECK(r.at == to_ref(e.at));
}

const Corners kSquare = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};  // CCW about +z

}  // namespace

TEST_CASE("segment_crosses_polygon: every kind on the unit square") {
  const FracturePolygon fp(kSquare);
  using K = CrossingKind;
  using P = SegmentPart;
  SECTION("proper crossings") {
    check(fp, {0.5, 0.5, 1}, {0.5, 0.5, -1}, {K::Interior, -1, P::Inside});
    check(fp, {0.25, 0.5, -1}, {0.75, 0.5, 3}, {K::Interior, -1, P::Inside});
    check(fp, {2, 2, 1}, {2, 2, -1}, {K::None, -1, P::Inside});
    // Through each edge and each corner, vertically and obliquely.
    const Point3 mids[4] = {{0.5, 0, 0}, {1, 0.5, 0}, {0.5, 1, 0}, {0, 0.5, 0}};
    for (int k = 0; k < 4; ++k) {
      const Point3 m = mids[k], c = kSquare[k];
      check(fp, {m.x, m.y, 1}, {m.x, m.y, -1}, {K::OnEdge, k, P::Inside});
      check(fp, {m.x + 0.25, m.y - 0.125, 2}, {m.x - 0.125, m.y + 0.0625, -1},
            {K::OnEdge, k, P::Inside});
      check(fp, {c.x, c.y, 1}, {c.x, c.y, -1}, {K::AtCorner, k, P::Inside});
      check(fp, {c.x + 3, c.y - 1, 2}, {c.x - 1.5, c.y + 0.5, -1}, {K::AtCorner, k, P::Inside});
    }
    // Through the line of an edge, beyond its end: outside.
    check(fp, {2, 0, 1}, {2, 0, -1}, {K::None, -1, P::Inside});
  }
  SECTION("strictly on one side") {
    check(fp, {0.5, 0.5, 1}, {0.5, 0.5, 2}, {K::None, -1, P::Inside});
    check(fp, {0.5, 0.5, -1}, {0.7, 0.5, -1e-300}, {K::None, -1, P::Inside});
    const SegmentCrossing c = segment_crosses_polygon(fp, {0.5, 0.5, -1}, {0.5, 0.5, -2});
    CHECK(c.source_side == Side::Below);
    CHECK(c.target_side == Side::Below);
    CHECK_FALSE(c.meets());
  }
  SECTION("coplanar, including along an edge") {
    check(fp, {0.2, 0.2, 0}, {0.8, 0.8, 0}, {K::Coplanar, -1, P::Inside});
    check(fp, {0, 0, 0}, {1, 0, 0}, {K::Coplanar, -1, P::Inside});        // along edge 0
    check(fp, {-1, 0, 0}, {3, 0, 0}, {K::Coplanar, -1, P::Inside});       // overlapping it
    check(fp, {5, 5, 0}, {6, 7, 0}, {K::Coplanar, -1, P::Inside});        // outside, in plane
    const SegmentCrossing c = segment_crosses_polygon(fp, {0, 0, 0}, {1, 0, 0});
    CHECK(c.source_side == Side::On);
    CHECK(c.target_side == Side::On);
    CHECK_FALSE(c.meets());
  }
  SECTION("one end on the plane") {
    // Source on the plane: inside, on an edge, on a corner, outside.
    check(fp, {0.5, 0.5, 0}, {0.5, 0.5, 1}, {K::Interior, -1, P::Source});
    check(fp, {0.5, 0, 0}, {3, 3, -1}, {K::OnEdge, 0, P::Source});
    check(fp, {1, 1, 0}, {1, 1, 1}, {K::AtCorner, 2, P::Source});
    check(fp, {2, 0.5, 0}, {0.5, 0.5, 1}, {K::None, -1, P::Source});
    // Target on the plane.
    check(fp, {0.5, 0.5, -4}, {0.25, 0.5, 0}, {K::Interior, -1, P::Target});
    check(fp, {0.5, 0.5, -4}, {1, 0.75, 0}, {K::OnEdge, 1, P::Target});
    check(fp, {7, 7, 7}, {0, 1, 0}, {K::AtCorner, 3, P::Target});
    check(fp, {0.5, 0.5, 1}, {-1e-300, 0.5, 0}, {K::None, -1, P::Target});
    const SegmentCrossing c = segment_crosses_polygon(fp, {0.5, 0.5, 0}, {0.5, 0.5, -1});
    CHECK(c.source_side == Side::On);
    CHECK(c.target_side == Side::Below);
  }
  SECTION("one ulp either side of an edge or a corner") {
    const double up = std::nextafter(0.0, 1.0);
    check(fp, {0.5, up, 1}, {0.5, up, -1}, {K::Interior, -1, P::Inside});
    check(fp, {0.5, -up, 1}, {0.5, -up, -1}, {K::None, -1, P::Inside});
    check(fp, {std::nextafter(1.0, 0.0), std::nextafter(1.0, 0.0), 1},
          {std::nextafter(1.0, 0.0), std::nextafter(1.0, 0.0), -1}, {K::Interior, -1, P::Inside});
    check(fp, {std::nextafter(1.0, 2.0), 1, 1}, {std::nextafter(1.0, 2.0), 1, -1},
          {K::None, -1, P::Inside});
  }
}

TEST_CASE("segment_crosses_polygon: clockwise polygon and swapped ends") {
  const FracturePolygon ccw(kSquare);
  const FracturePolygon cw({kSquare[0], kSquare[3], kSquare[2], kSquare[1]});
  // Edge 0 of cw runs (0,0) -> (0,1); corner 1 of cw is (0,1).
  check(cw, {0, 0.5, 1}, {0, 0.5, -1}, {CrossingKind::OnEdge, 0, SegmentPart::Inside});
  check(cw, {0, 1, 1}, {0, 1, -1}, {CrossingKind::AtCorner, 1, SegmentPart::Inside});
  check(cw, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {CrossingKind::Interior, -1, SegmentPart::Inside});
  const SegmentCrossing c = segment_crosses_polygon(cw, {0.5, 0.5, 1}, {0.5, 0.5, 0});
  CHECK(c.source_side == Side::Below);  // the cw normal points to -z
  CHECK(c.target_side == Side::On);
  CHECK(c.kind == CrossingKind::Interior);
  CHECK(c.at == SegmentPart::Target);
}

TEST_CASE("segment_crosses_polygon: polygons sharing an edge") {
  // Square A in z = 0 and square B in the plane x + z = 1 share the edge (1,0,0)-(1,1,0):
  // A's edge 1, and B's edge 3 (B = (1,0,0) (2,0,-1) (2,1,-1) (1,1,0), closing edge 3 -> 0).
  const FracturePolygon A(kSquare);
  const FracturePolygon B({{1, 0, 0}, {2, 0, -1}, {2, 1, -1}, {1, 1, 0}});
  // A rib through the middle of the shared edge, crossing both planes there.
  const Point3 s{1, 0.5, 1}, t{1, 0.5, -1};
  const SegmentCrossing ca = segment_crosses_polygon(A, s, t);
  const SegmentCrossing cb = segment_crosses_polygon(B, s, t);
  CHECK(ca.kind == CrossingKind::OnEdge);
  CHECK(ca.index == 1);
  CHECK(cb.kind == CrossingKind::OnEdge);
  CHECK(cb.index == 3);
  // Through the shared corner (1,1,0): corner 2 of A, corner 3 of B.
  const Point3 s2{1.5, 1.25, 2}, t2{0.5, 0.75, -2};
  const SegmentCrossing da = segment_crosses_polygon(A, s2, t2);
  const SegmentCrossing db = segment_crosses_polygon(B, s2, t2);
  CHECK(da.kind == CrossingKind::AtCorner);
  CHECK(da.index == 2);
  CHECK(db.kind == CrossingKind::AtCorner);
  CHECK(db.index == 3);
  // A rib along the shared edge is coplanar with both.
  CHECK(segment_crosses_polygon(A, {1, 0, 0}, {1, 1, 0}).kind == CrossingKind::Coplanar);
  CHECK(segment_crosses_polygon(B, {1, 0, 0}, {1, 1, 0}).kind == CrossingKind::Coplanar);
  // A rib with one end on the shared edge and the other above A, on B's positive side.
  const SegmentCrossing ea = segment_crosses_polygon(A, {1, 0.25, 0}, {0.5, 0.5, 1});
  const SegmentCrossing eb = segment_crosses_polygon(B, {1, 0.25, 0}, {0.5, 0.5, 1});
  CHECK(ea.kind == CrossingKind::OnEdge);
  CHECK(ea.at == SegmentPart::Source);
  CHECK(eb.kind == CrossingKind::OnEdge);
  CHECK(eb.index == 3);
  CHECK(eb.at == SegmentPart::Source);
}

TEST_CASE("segment_crosses_polygon: a non-planar polygon is the polygon of its lifted corners") {
  // Square with corner 1 off the plane of corners 0, 2, 3 by 2^-20 along z (within the
  // default tolerance): plane z = -2^-21 (x - y); corner 1 (2, 0, 0) lifts to (2, 0, -2^-20).
  const double h = std::ldexp(1.0, -20);
  const FracturePolygon fp({{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, h}});
  REQUIRE_FALSE(fp.is_exactly_planar());
  REQUIRE(fp.projection_axis() == 2);
  // A vertical rib through the input corner meets the plane at the lifted corner.
  check(fp, {2, 0, 1}, {2, 0, -1}, {CrossingKind::AtCorner, 1, SegmentPart::Inside});
  // An oblique rib through the lifted corner.
  check(fp, {3, -1, 1 - h}, {1, 1, -1 - h}, {CrossingKind::AtCorner, 1, SegmentPart::Inside});
  // An oblique rib through the input corner (2, 0, 0), which is above the plane: it meets the
  // plane beyond the corner, outside.
  check(fp, {3, 1, -1}, {1, -1, 1}, {CrossingKind::None, -1, SegmentPart::Inside});
  // Through the middle of lifted edge 1 ((2,0,-h) to (2,2,0)) and lifted edge 0.
  check(fp, {2, 1, 1}, {2, 1, -1}, {CrossingKind::OnEdge, 1, SegmentPart::Inside});
  check(fp, {1, 0, 1}, {1, 0, -1}, {CrossingKind::OnEdge, 0, SegmentPart::Inside});
  // One end exactly at the lifted corner.
  check(fp, {2, 0, -h}, {0, 0, 5}, {CrossingKind::AtCorner, 1, SegmentPart::Source});
  // The input corner itself is not on the plane: a rib from it is not "at corner" by its end.
  const SegmentCrossing c = segment_crosses_polygon(fp, {2, 0, 0}, {2, 0, 1});
  CHECK(c.kind == CrossingKind::None);
  CHECK(c.source_side == fp.corner_side(1));
}

TEST_CASE("segment_crosses_polygon: agrees with the reference") {
  rc::prop("random ribs near polygons of any placement", [] {
    const tg::PolygonSample s = *tg::any_convex_polygon();
    const FracturePolygon fp(s.corners);
    const ref::Polygon rp = reference_of(fp);
    for (int i = 0; i < 6; ++i) {
      // Ends: around a random corner, at various offsets, or anywhere.
      auto end = [&] {
        const Point3& k = s.corners[*tg::uniform<std::size_t>(0, s.corners.size() - 1)];
        const double r = std::ldexp(1.0, *tg::uniform(-4, 8));
        return *rc::gen::oneOf(
            tg::point_one_scale(),
            rc::gen::exec([=] {
              return Point3{k.x + r * *tg::small_int_coord(), k.y + r * *tg::small_int_coord(),
                            k.z + r * *tg::small_int_coord()};
            }));
      };
      check_against_reference(fp, rp, end(), end());
    }
  });
  rc::prop("degenerate ribs on integer polygons: through corners, edges, in plane, one end on",
           [] {
             const tg::PolygonSample s = *tg::integer_convex_polygon();
             const FracturePolygon fp(s.corners);
             const ref::Polygon rp = reference_of(fp);
             int meets_boundary = 0;
             for (int i = 0; i < 6; ++i) {
               Point3 a, b;
               switch (*tg::uniform(0, 3)) {
                 case 0: {  // through a point of the plane (corner, edge, line, interior)
                   const auto st = *tg::segment_through(*tg::point_in_plane(s.corners));
                   a = st.first, b = st.second;
                   break;
                 }
                 case 1:  // both ends in the plane: coplanar
                   a = *tg::point_in_plane(s.corners);
                   b = *tg::point_in_plane(s.corners);
                   break;
                 case 2:  // one end in the plane
                   a = *tg::point_in_plane(s.corners);
                   b = *tg::point_near_plane(s.corners);
                   if (*tg::coin()) std::swap(a, b);
                   break;
                 default:
                   a = *tg::point_near_plane(s.corners);
                   b = *tg::point_near_plane(s.corners);
               }
               check_against_reference(fp, rp, a, b);
               if (a != b) {
                 const auto k = segment_crosses_polygon(fp, a, b).kind;
                 meets_boundary += k == CrossingKind::OnEdge || k == CrossingKind::AtCorner;
               }
             }
             RC_CLASSIFY(meets_boundary > 0, "a rib met an edge or corner");
           });
  rc::prop("ribs through lifted-corner projections of non-planar polygons", [] {
    const tg::PolygonSample s = *rc::gen::oneOf(tg::convex_polygon(tg::Placement::Nudged),
                                                tg::convex_polygon(tg::Placement::RoundedPlane));
    const FracturePolygon fp(s.corners);
    const ref::Polygon rp = reference_of(fp);
    const int axis = fp.projection_axis();
    for (std::size_t k = 0; k < fp.size(); ++k) {
      // A rib along the projection axis through the input corner meets the plane at the lifted
      // corner (same projection), so it passes AtCorner k.
      Point3 lo = fp.corner(k), hi = fp.corner(k);
      double l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
      const double span = std::max(1.0, std::fabs(l[axis])) * 16;
      l[axis] -= span;
      h[axis] += span;
      lo = {l[0], l[1], l[2]};
      hi = {h[0], h[1], h[2]};
      const SegmentCrossing c = segment_crosses_polygon(fp, lo, hi);
      RC_ASSERT(c.kind == CrossingKind::AtCorner);
      RC_ASSERT(c.index == int(k));
      check_against_reference(fp, rp, lo, hi);
      check_against_reference(fp, rp, fp.corner(k), *tg::point_one_scale());
    }
  });
}

TEST_CASE("segment_crosses_polygon: symmetries") {
  rc::prop("swapping the ends swaps Source and Target; reversing the polygon renumbers", [] {
    const tg::PolygonSample s = *tg::integer_convex_polygon();
    const FracturePolygon fp(s.corners);
    Corners rev(s.corners.rbegin(), s.corners.rend());
    const FracturePolygon fr(rev);
    const int n = int(fp.size());
    for (int i = 0; i < 6; ++i) {
      const auto st = *rc::gen::oneOf(tg::segment_through(*tg::point_in_plane(s.corners)),
                                      rc::gen::exec([&] {
                                        return std::make_pair(*tg::point_near_plane(s.corners),
                                                              *tg::point_near_plane(s.corners));
                                      }));
      if (st.first == st.second) continue;
      const SegmentCrossing c = segment_crosses_polygon(fp, st.first, st.second);
      const SegmentCrossing d = segment_crosses_polygon(fp, st.second, st.first);
      RC_ASSERT(c.kind == d.kind);
      RC_ASSERT(c.index == d.index);
      RC_ASSERT(c.source_side == d.target_side);
      RC_ASSERT(c.target_side == d.source_side);
      if (c.meets()) {
        const SegmentPart swapped = c.at == SegmentPart::Source   ? SegmentPart::Target
                                    : c.at == SegmentPart::Target ? SegmentPart::Source
                                                                  : SegmentPart::Inside;
        RC_ASSERT(d.at == swapped);
      }
      // Reversed corners: corner k is corner n-1-k, edge k (k -> k+1) is edge n-2-k.
      const SegmentCrossing r = segment_crosses_polygon(fr, st.first, st.second);
      RC_ASSERT(r.kind == c.kind);
      RC_ASSERT(r.source_side == opposite(c.source_side));
      RC_ASSERT(r.target_side == opposite(c.target_side));
      if (c.kind == CrossingKind::AtCorner) RC_ASSERT(r.index == n - 1 - c.index);
      if (c.kind == CrossingKind::OnEdge) RC_ASSERT(r.index == ((n - 2 - c.index) % n + n) % n);
      if (c.meets()) RC_ASSERT(r.at == c.at);
    }
  });
}

TEST_CASE("segment_crosses_polygon: huge and tiny coordinates") {
  rc::prop("scaled by 2^e, same answers", [] {
    const tg::PolygonSample s = *tg::integer_convex_polygon();
    const int e = *rc::gen::element(1000, -1000, 500, -500);
    auto sc = [e](const Point3& p) {
      return Point3{std::ldexp(p.x, e), std::ldexp(p.y, e), std::ldexp(p.z, e)};
    };
    Corners scaled;
    for (const Point3& p : s.corners) scaled.push_back(sc(p));
    const FracturePolygon fp(s.corners), fs(scaled);
    const ref::Polygon rs = reference_of(fs);
    for (int i = 0; i < 4; ++i) {
      const auto st = *tg::segment_through(*tg::point_in_plane(s.corners));
      const SegmentCrossing c = segment_crosses_polygon(fp, st.first, st.second);
      const SegmentCrossing d = segment_crosses_polygon(fs, sc(st.first), sc(st.second));
      RC_ASSERT(c.kind == d.kind);
      RC_ASSERT(c.index == d.index);
      RC_ASSERT(c.at == d.at);
      check_against_reference(fs, rs, sc(st.first), sc(st.second));
    }
  });
}

#if defined(DFNKIT_CHECKS)
TEST_CASE("segment_crosses_polygon: preconditions are checked") {
  const FracturePolygon fp(kSquare);
  CHECK_THROWS_AS(segment_crosses_polygon(fp, {0.5, 0.5, 1}, {0.5, 0.5, 1}), AssertionError);
  CHECK_THROWS_AS(segment_crosses_polygon(fp, {0.5, 0.5, 1}, {0.5, std::nan(""), 1}),
                  AssertionError);
  // Wrong precomputed sides.
  CHECK_THROWS_AS(segment_crosses_polygon(fp, {0.5, 0.5, 1}, {0.5, 0.5, -1}, Side::Below,
                                          Side::Above),
                  AssertionError);
}
#endif
