// Tests of segment_triangle.h: every CrossingKind and SegmentPart against a triangle, the
// degenerate cases (through an edge or a corner, along an edge, one end on the plane, a flat
// triangle, a segment of one point), and RapidCheck cross-checks against a rational reference
// written from the definition: the meeting point is constructed exactly and located in the
// triangle.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/segment_triangle.h"
#include "support/exact_reference.h"
#include "support/generators.h"

using namespace dfn::kernel;
namespace ref = dfn::reference;
namespace tg = dfn::testgen;

namespace {

// The reference: sides from the plane's exact normal; the meeting point x = s + u (t - s);
// its location from the signs of n . ((corner k+1 - corner k) x (x - corner k)), a corner
// when x equals it. It answers with the kernel's enums (only the labels are shared).
struct Reference {
  CrossingKind kind = CrossingKind::None;
  int index = -1;
  SegmentPart at = SegmentPart::Inside;
  int source_side = 0, target_side = 0;
};

Reference reference(const Point3& s, const Point3& t, const Point3& a, const Point3& b,
                    const Point3& c) {
  const ref::QPoint S = ref::to_q(s), T = ref::to_q(t);
  const ref::QPoint V[3] = {ref::to_q(a), ref::to_q(b), ref::to_q(c)};
  const ref::QPoint n = ref::cross(ref::sub(V[1], V[0]), ref::sub(V[2], V[0]));
  const ref::Q ds = ref::dot(n, ref::sub(S, V[0])), dt = ref::dot(n, ref::sub(T, V[0]));
  Reference r;
  r.source_side = ref::sign(ds);
  r.target_side = ref::sign(dt);
  if (r.source_side == 0 && r.target_side == 0) {
    r.kind = CrossingKind::Coplanar;
    return r;
  }
  if (r.source_side == r.target_side) return r;
  const ref::QPoint x = ref::lerp(S, T, ref::Q(ds / (ds - dt)));
  int w[3];
  for (int k = 0; k < 3; ++k) {
    w[k] = ref::sign(ref::dot(n, ref::cross(ref::sub(V[(k + 1) % 3], V[k]), ref::sub(x, V[k]))));
    if (w[k] < 0) return r;
  }
  r.at = r.source_side == 0 ? SegmentPart::Source : r.target_side == 0 ? SegmentPart::Target : SegmentPart::Inside;
  for (int k = 0; k < 3; ++k)
    if (x == V[k]) {
      r.kind = CrossingKind::AtCorner;
      r.index = k;
      return r;
    }
  for (int k = 0; k < 3; ++k)
    if (w[k] == 0) {
      r.kind = CrossingKind::OnEdge;
      r.index = k;
      return r;
    }
  r.kind = CrossingKind::Interior;
  return r;
}

bool agrees(const SegmentCrossing& k, const Reference& r) {
  if (k.kind != r.kind || k.index != r.index) return false;
  if (to_int(k.source_side) != r.source_side || to_int(k.target_side) != r.target_side) return false;
  return !k.meets() || k.at == r.at;
}

struct Expect {
  CrossingKind kind;
  int index;
  SegmentPart at;
};

using Triangle = std::array<Point3, 3>;

void check(const Triangle& tri, const Point3& s, const Point3& t, Expect e) {
  const SegmentCrossing c = segment_crosses_triangle(s, t, tri[0], tri[1], tri[2]);
  CAPTURE(s.x, s.y, s.z, t.x, t.y, t.z);
  CHECK(to_string(c.kind) == std::string(to_string(e.kind)));
  CHECK(c.index == e.index);
  if (c.meets()) CHECK(to_string(c.at) == std::string(to_string(e.at)));
  CHECK(agrees(c, reference(s, t, tri[0], tri[1], tri[2])));
  // Swapping the ends swaps the sides and Source / Target, nothing else.
  const SegmentCrossing w = segment_crosses_triangle(t, s, tri[0], tri[1], tri[2]);
  CHECK(w.kind == c.kind);
  CHECK(w.index == c.index);
  CHECK(w.source_side == c.target_side);
  CHECK(w.target_side == c.source_side);
}

void check_against_reference(const Triangle& tri, const Point3& s, const Point3& t) {
  const SegmentCrossing k = segment_crosses_triangle(s, t, tri[0], tri[1], tri[2]);
  const Reference r = reference(s, t, tri[0], tri[1], tri[2]);
  RC_LOG() << "s " << s << " t " << t << " kernel " << to_string(k.kind) << ' ' << k.index << ' '
           << to_string(k.at) << '\n';
  RC_ASSERT(agrees(k, r));
}

// Counter-clockwise about +z.
const Triangle kTri = {Point3{0, 0, 0}, Point3{4, 0, 0}, Point3{0, 4, 0}};

}  // namespace

TEST_CASE("segment_crosses_triangle: every kind on one triangle") {
  using K = CrossingKind;
  using P = SegmentPart;
  struct Row {
    Point3 s, t;
    Expect e;
  };
  const double up = std::nextafter(0.0, 1.0);
  const std::vector<Row> rows = {
      // Proper crossings: inside, beside edge 1, on an edge's line beyond its ends.
      {{1, 1, 1}, {1, 1, -1}, {K::Interior, -1, P::Inside}},
      {{0.5, 1, -1}, {1.5, 1, 3}, {K::Interior, -1, P::Inside}},
      {{3, 3, 1}, {3, 3, -1}, {K::None, -1, P::Inside}},
      {{5, 0, 1}, {5, 0, -1}, {K::None, -1, P::Inside}},
      {{-1, 5, 1}, {-1, 5, -1}, {K::None, -1, P::Inside}},
      // Strictly on one side.
      {{1, 1, 1}, {1, 1, 2}, {K::None, -1, P::Inside}},
      {{1, 1, -1}, {1, 1, -1e-300}, {K::None, -1, P::Inside}},
      // In the plane: inside, along edge 0, overlapping it, outside. Nothing more decided.
      {{1, 1, 0}, {2, 1, 0}, {K::Coplanar, -1, P::Inside}},
      {{0, 0, 0}, {4, 0, 0}, {K::Coplanar, -1, P::Inside}},
      {{-1, 0, 0}, {9, 0, 0}, {K::Coplanar, -1, P::Inside}},
      {{7, 7, 0}, {8, 9, 0}, {K::Coplanar, -1, P::Inside}},
      // The source on the plane (inside, on edge 0, at corner 2, outside), then the target.
      {{1, 1, 0}, {1, 1, 1}, {K::Interior, -1, P::Source}},
      {{2, 0, 0}, {5, 5, -1}, {K::OnEdge, 0, P::Source}},
      {{0, 4, 0}, {0, 4, 1}, {K::AtCorner, 2, P::Source}},
      {{5, 1, 0}, {1, 1, 1}, {K::None, -1, P::Source}},
      {{1, 1, -4}, {1, 2, 0}, {K::Interior, -1, P::Target}},
      {{1, 1, -4}, {2, 2, 0}, {K::OnEdge, 1, P::Target}},
      {{7, 7, 7}, {4, 0, 0}, {K::AtCorner, 1, P::Target}},
      {{1, 1, 1}, {-1e-300, 1, 0}, {K::None, -1, P::Target}},
      // One ulp either side of edge 0, of corner 1 along edge 0, and of edge 1 (x + y = 4).
      {{1, up, 1}, {1, up, -1}, {K::Interior, -1, P::Inside}},
      {{1, -up, 1}, {1, -up, -1}, {K::None, -1, P::Inside}},
      {{std::nextafter(4.0, 5.0), 0, 1}, {std::nextafter(4.0, 5.0), 0, -1}, {K::None, -1, P::Inside}},
      {{std::nextafter(4.0, 0.0), 0, 1}, {std::nextafter(4.0, 0.0), 0, -1}, {K::OnEdge, 0, P::Inside}},
      {{2, std::nextafter(2.0, 3.0), 1}, {2, std::nextafter(2.0, 3.0), -1}, {K::None, -1, P::Inside}},
      {{2, std::nextafter(2.0, 1.0), 1}, {2, std::nextafter(2.0, 1.0), -1}, {K::Interior, -1, P::Inside}},
  };
  for (const Row& r : rows) check(kTri, r.s, r.t, r.e);
  // Through the middle of each edge and through each corner, vertically and obliquely.
  const Point3 mids[3] = {{2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  for (int k = 0; k < 3; ++k) {
    const Point3 m = mids[k], c = kTri[k];
    check(kTri, {m.x, m.y, 1}, {m.x, m.y, -1}, {K::OnEdge, k, P::Inside});
    check(kTri, {m.x + 1, m.y - 0.5, 2}, {m.x - 0.5, m.y + 0.25, -1}, {K::OnEdge, k, P::Inside});
    check(kTri, {c.x, c.y, 1}, {c.x, c.y, -1}, {K::AtCorner, k, P::Inside});
    check(kTri, {c.x + 3, c.y - 1, 2}, {c.x - 1.5, c.y + 0.5, -1}, {K::AtCorner, k, P::Inside});
  }
  // The sides themselves.
  const SegmentCrossing below = segment_crosses_triangle({1, 1, -1}, {1, 1, -1e-300}, kTri[0], kTri[1], kTri[2]);
  CHECK(below.source_side == Side::Below);
  CHECK(below.target_side == Side::Below);
  const SegmentCrossing in_plane = segment_crosses_triangle({1, 1, 0}, {2, 1, 0}, kTri[0], kTri[1], kTri[2]);
  CHECK(in_plane.source_side == Side::On);
  CHECK(in_plane.target_side == Side::On);
  CHECK_FALSE(in_plane.meets());
}

TEST_CASE("segment_crosses_triangle: orientation, flat triangles, one-point segments") {
  SECTION("a clockwise triangle swaps the sides and renumbers edges and corners") {
    const Triangle cw = {kTri[0], kTri[2], kTri[1]};  // edge 0 runs (0,0) -> (0,4)
    check(cw, {0, 2, 1}, {0, 2, -1}, {CrossingKind::OnEdge, 0, SegmentPart::Inside});
    check(cw, {0, 4, 1}, {0, 4, -1}, {CrossingKind::AtCorner, 1, SegmentPart::Inside});
    const SegmentCrossing c = segment_crosses_triangle({1, 1, 1}, {1, 1, 0}, cw[0], cw[1], cw[2]);
    CHECK(c.kind == CrossingKind::Interior);
    CHECK(c.source_side == Side::Below);  // the normal points to -z
    CHECK(c.target_side == Side::On);
    CHECK(c.at == SegmentPart::Target);
  }
  SECTION("a flat triangle makes every segment coplanar") {
    const Triangle flat = {Point3{0, 0, 0}, Point3{1, 1, 1}, Point3{3, 3, 3}};
    check(flat, {1, 0, 0}, {0, 1, 5}, {CrossingKind::Coplanar, -1, SegmentPart::Inside});
    check(flat, {1, 1, 1}, {2, 0, 0}, {CrossingKind::Coplanar, -1, SegmentPart::Inside});
    const Triangle point = {Point3{1, 2, 3}, Point3{1, 2, 3}, Point3{1, 2, 3}};
    check(point, {1, 2, 4}, {1, 2, 2}, {CrossingKind::Coplanar, -1, SegmentPart::Inside});
  }
  SECTION("a segment of one point") {
    check(kTri, {1, 1, 0}, {1, 1, 0}, {CrossingKind::Coplanar, -1, SegmentPart::Inside});
    check(kTri, {1, 1, 2}, {1, 1, 2}, {CrossingKind::None, -1, SegmentPart::Inside});
  }
  SECTION("a triangle in a tilted plane, exactly") {
    const Triangle t = {Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0, 0, 1}};  // x + y + z = 1
    check(t, {0, 0, 0}, {1, 1, 1}, {CrossingKind::Interior, -1, SegmentPart::Inside});
    check(t, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {CrossingKind::OnEdge, 0, SegmentPart::Inside});
    check(t, {-1, -1, 1}, {3, 3, 1}, {CrossingKind::AtCorner, 2, SegmentPart::Inside});
    check(t, {2, 2, 2}, {1, 0, 0}, {CrossingKind::AtCorner, 0, SegmentPart::Target});
  }
}

TEST_CASE("segment_crosses_triangle: agrees with the reference") {
  rc::prop("random segments and triangles at one scale", [] {
    const Triangle tri = {*tg::point_one_scale(), *tg::point_one_scale(), *tg::point_one_scale()};
    for (int i = 0; i < 4; ++i) check_against_reference(tri, *tg::point_one_scale(), *tg::point_one_scale());
  });
  rc::prop("segments near random triangles' corners", [] {
    const tg::PolygonSample s = *tg::convex_polygon(tg::Placement::RoundedPlane, false, 3, 3);
    const Triangle tri = {s.corners[0], s.corners[1], s.corners[2]};
    for (int i = 0; i < 4; ++i) {
      const Point3& k = tri[*tg::uniform<std::size_t>(0, 2)];
      const Point3 near = *tg::ulp_neighbour(k, 3);
      const Point3 d{*tg::small_int_coord(), *tg::small_int_coord(), *tg::small_int_coord()};
      check_against_reference(tri, {near.x + d.x, near.y + d.y, near.z + d.z},
                              {near.x - d.x, near.y - d.y, near.z - d.z});
    }
  });
  rc::prop("degenerate segments on integer triangles: through corners, edges, in plane", [] {
    const tg::PolygonSample s = *tg::integer_convex_polygon(3, 3);
    const Triangle tri = {s.corners[0], s.corners[1], s.corners[2]};
    // Through a point of the plane (a corner, an edge, an edge's line, the interior), both
    // ends in the plane, one end in it, ends near it; each both ways round.
    const std::pair<Point3, Point3> segments[] = {
        *tg::segment_through(*tg::point_in_plane(s.corners)),
        {*tg::point_in_plane(s.corners), *tg::point_in_plane(s.corners)},
        {*tg::point_in_plane(s.corners), *tg::point_near_plane(s.corners)},
        {*tg::point_near_plane(s.corners), *tg::point_near_plane(s.corners)},
    };
    int boundary = 0;
    for (const auto& [a, b] : segments) {
      check_against_reference(tri, a, b);
      check_against_reference(tri, b, a);
      const auto k = segment_crosses_triangle(a, b, tri[0], tri[1], tri[2]).kind;
      boundary += k == CrossingKind::OnEdge || k == CrossingKind::AtCorner;
    }
    RC_CLASSIFY(boundary > 0, "a segment met an edge or a corner");
  });
}

#if defined(DFNKIT_CHECKS)
TEST_CASE("segment_crosses_triangle: preconditions are checked") {
  CHECK_THROWS_AS(segment_crosses_triangle({1, 1, 1}, {1, std::nan(""), -1}, kTri[0], kTri[1], kTri[2]),
                  AssertionError);
}
#endif
