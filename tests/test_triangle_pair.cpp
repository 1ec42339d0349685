// Tests of triangle_pair.h: each contact with 0, 1, 2 and 3 shared corners, coplanar and not,
// touching at one point, and RapidCheck properties: the answer does not depend on the order
// of the triangles or of their corners, and it agrees with a reference built from CGAL's
// intersection of the two triangles (exact on small integer coordinates).

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/triangle_pair.h"
#include "support/generators.h"

using namespace dfn::kernel;
namespace tg = dfn::testgen;
using C = TrianglePairContact;

namespace {

C contact(const Point3 (&a)[3], const Point3 (&b)[3]) { return triangle_pair_contact(a[0], a[1], a[2], b[0], b[1], b[2]); }

// Reference from the definition: the exact intersection of the two closed triangles is
// computed (a point, segment, triangle or polygon); it is Shared when it is empty of points
// other than the shared corners and the shared edge.
C reference(const Point3 (&a)[3], const Point3 (&b)[3]) {
  using K = CGAL::Exact_predicates_exact_constructions_kernel;
  auto P = [](const Point3& p) { return K::Point_3(p.x, p.y, p.z); };
  const K::Triangle_3 ta(P(a[0]), P(a[1]), P(a[2])), tb(P(b[0]), P(b[1]), P(b[2]));
  const auto x = CGAL::intersection(ta, tb);
  if (!x) return C::Apart;
  std::vector<K::Point_3> shared;
  for (const auto& p : a)
    for (const auto& q : b)
      if (p == q) shared.push_back(P(p));
  // Every point of the intersection must be a shared corner or on the shared edge.
  auto allowed = [&](const K::Point_3& p) {
    if (shared.size() == 1) return p == shared[0];
    if (shared.size() == 2) return K::Segment_3(shared[0], shared[1]).has_on(p);
    return false;
  };
  if (const auto* p = boost::get<K::Point_3>(&*x)) return allowed(*p) ? C::Shared : C::Overlapping;
  if (const auto* s = boost::get<K::Segment_3>(&*x))
    return allowed(s->source()) && allowed(s->target()) ? C::Shared : C::Overlapping;
  return C::Overlapping;  // a triangle or polygon: an area in common
}

}  // namespace

TEST_CASE("disjoint and crossing triangles without shared corners") {
  const Point3 a[3] = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
  const Point3 apart[3] = {{0, 0, 1}, {4, 0, 1}, {0, 4, 1}};
  const Point3 crossing[3] = {{1, 1, -1}, {1, 1, 1}, {3, 3, 0}};
  const Point3 touching[3] = {{1, 1, 0}, {1, 1, 2}, {2, 3, 2}};  // a corner inside a's interior
  const Point3 beside[3] = {{5, 5, -1}, {5, 5, 1}, {6, 6, 0}};
  CHECK(contact(a, apart) == C::Apart);
  CHECK(contact(a, crossing) == C::Overlapping);
  CHECK(contact(a, touching) == C::Overlapping);
  CHECK(contact(a, beside) == C::Apart);
}

TEST_CASE("one shared corner") {
  const Point3 a[3] = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
  const Point3 fan[3] = {{0, 0, 0}, {-4, 0, 0}, {0, -4, 0}};      // coplanar, opposite wedge
  const Point3 inside[3] = {{0, 0, 0}, {1, 0.5, 0}, {0.5, 1, 0}}; // coplanar, within a
  const Point3 up[3] = {{0, 0, 0}, {1, 1, 1}, {1, 2, 3}};         // leaves the plane at once
  const Point3 through[3] = {{0, 0, 0}, {1, 1, 1}, {1, 1, -1}};   // its opposite edge pierces a
  const Point3 along[3] = {{0, 0, 0}, {2, 0, 0}, {2, 0, 3}};      // an edge along a's edge
  CHECK(contact(a, fan) == C::Shared);
  CHECK(contact(a, inside) == C::Overlapping);
  CHECK(contact(a, up) == C::Shared);
  CHECK(contact(a, through) == C::Overlapping);
  CHECK(contact(a, along) == C::Overlapping);
}

TEST_CASE("a shared edge: coplanar on the same side overlaps, any other way does not") {
  const Point3 a[3] = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
  const Point3 other_side[3] = {{4, 0, 0}, {0, 0, 0}, {1, -3, 0}};
  const Point3 same_side[3] = {{4, 0, 0}, {0, 0, 0}, {1, 1, 0}};
  const Point3 folded[3] = {{4, 0, 0}, {0, 0, 0}, {1, 1, 1e-300}};
  const Point3 same[3] = {{0, 4, 0}, {0, 0, 0}, {4, 0, 0}};
  CHECK(contact(a, other_side) == C::Shared);
  CHECK(contact(a, same_side) == C::Overlapping);
  CHECK(contact(a, folded) == C::Shared);
  CHECK(contact(a, same) == C::Overlapping);
}

namespace {

// Two triangles on a small integer grid sharing 0 to 2 corners: every degenerate contact
// happens often there.
struct Pair {
  Point3 a[3], b[3];
};
std::ostream& operator<<(std::ostream& os, const Pair& p) {
  for (const auto& q : p.a) os << q << " ";
  os << "| ";
  for (const auto& q : p.b) os << q << " ";
  return os;
}

rc::Gen<Pair> grid_pair() {
  return rc::gen::exec([] {
    const auto pt = tg::point_of(tg::small_int_coord(2));
    Pair p;
    do {
      for (auto& q : p.a) q = *pt;
    } while (are_collinear(p.a[0], p.a[1], p.a[2]));
    const int shared = *rc::gen::inRange(0, 3);
    do {
      for (auto& q : p.b) q = *pt;
      for (int k = 0; k < shared; ++k) p.b[k] = p.a[k];
    } while (are_collinear(p.b[0], p.b[1], p.b[2]));
    return p;
  });
}

}  // namespace

TEST_CASE("triangle pairs agree with an exact intersection, in any order") {
  rc::prop("reference", [] {
    const Pair p = *grid_pair();
    RC_ASSERT(contact(p.a, p.b) == reference(p.a, p.b));
  });
  rc::prop("symmetric and corner order free", [] {
    const Pair p = *grid_pair();
    const Point3 rot[3] = {p.a[1], p.a[2], p.a[0]}, flip[3] = {p.b[2], p.b[1], p.b[0]};
    const C c = contact(p.a, p.b);
    RC_ASSERT(contact(p.b, p.a) == c);
    RC_ASSERT(contact(rot, flip) == c);
  });
}
