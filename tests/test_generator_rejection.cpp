// The generator's FRAM-like rejection: the rule on hand-made pairs, and on generated networks
// checked pair by pair with an independent exact computation (CGAL's exact kernel on the
// polygons' fan triangles: intersection, point-triangle and segment-segment distances).
#include <catch2/catch.hpp>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <CGAL/squared_distance_3.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dfnkit/generator/generate_network.h"
#include "dfnkit/generator/rejection.h"

using namespace dfn;
using namespace dfn::generator;
using kernel::FracturePolygon;
using kernel::Point3;

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using P3 = K::Point_3;

P3 cg(const Point3& p) { return {p.x, p.y, p.z}; }

std::vector<K::Triangle_3> fan(const std::vector<Point3>& c) {
  std::vector<K::Triangle_3> t;
  for (std::size_t k = 1; k + 1 < c.size(); ++k) t.emplace_back(cg(c[0]), cg(c[k]), cg(c[k + 1]));
  return t;
}

double point_polygon(const Point3& p, const std::vector<Point3>& c) {
  K::FT best = -1;
  for (const auto& t : fan(c)) {
    const K::FT d = CGAL::squared_distance(cg(p), t);
    if (best < 0 || d < best) best = d;
  }
  return std::sqrt(CGAL::to_double(best));
}

// What an independent reference says about two corner polygons: do they meet, their distance
// when they do not, the length of their common segment when they do, and the smallest
// distance of a corner of one to the other.
struct PairTruth {
  bool meet = false;
  double distance = 0, common_length = 0, corner_distance = 0;
};

// Boxes farther apart than h along an axis: the polygons are farther apart than h.
bool boxes_apart(const std::vector<Point3>& a, const std::vector<Point3>& b, double h) {
  for (int axis = 0; axis < 3; ++axis) {
    double alo = a[0][axis], ahi = alo, blo = b[0][axis], bhi = blo;
    for (const Point3& p : a) alo = std::min(alo, p[axis]), ahi = std::max(ahi, p[axis]);
    for (const Point3& p : b) blo = std::min(blo, p[axis]), bhi = std::max(bhi, p[axis]);
    if (blo - ahi > h || alo - bhi > h) return true;
  }
  return false;
}

PairTruth truth(const std::vector<Point3>& a, const std::vector<Point3>& b) {
  PairTruth t;
  std::vector<P3> common;
  for (const auto& ta : fan(a))
    for (const auto& tb : fan(b)) {
      if (!CGAL::do_intersect(ta, tb)) continue;
      t.meet = true;
      const auto x = CGAL::intersection(ta, tb);
      if (const P3* p = boost::get<P3>(&*x)) common.push_back(*p);
      else if (const K::Segment_3* s = boost::get<K::Segment_3>(&*x)) common.insert(common.end(), {s->source(), s->target()});
      else common.push_back(P3(0, 0, 0)), t.common_length = -1;  // coplanar overlap: a triangle or polygon
    }
  t.corner_distance = std::numeric_limits<double>::infinity();
  for (const Point3& p : a) t.corner_distance = std::min(t.corner_distance, point_polygon(p, b));
  for (const Point3& p : b) t.corner_distance = std::min(t.corner_distance, point_polygon(p, a));
  if (t.meet) {
    if (t.common_length == 0)
      for (const P3& p : common)
        for (const P3& q : common) t.common_length = std::max(t.common_length, std::sqrt(CGAL::to_double(CGAL::squared_distance(p, q))));
    return t;
  }
  // Disjoint convex polygons: the closest pair is a corner against the other's face or two edges.
  double d = t.corner_distance;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const K::Segment_3 ea(cg(a[i]), cg(a[(i + 1) % a.size()])), eb(cg(b[j]), cg(b[(j + 1) % b.size()]));
      d = std::min(d, std::sqrt(CGAL::to_double(CGAL::squared_distance(ea, eb))));
    }
  t.distance = d;
  return t;
}

std::vector<Point3> square(double x0, double y0, double z, double side) {
  return {{x0, y0, z}, {x0 + side, y0, z}, {x0 + side, y0 + side, z}, {x0, y0 + side, z}};
}

// A vertical square in the plane x = x, spanning y0..y0+side and z0..z0+side.
std::vector<Point3> wall(double x, double y0, double z0, double side) {
  return {{x, y0, z0}, {x, y0 + side, z0}, {x, y0 + side, z0 + side}, {x, y0, z0 + side}};
}

RejectionReason judge(const std::vector<Point3>& a, const std::vector<Point3>& b, double h) {
  const RejectionReason r = judge_pair(FracturePolygon(a), FracturePolygon(b), h);
  CHECK(judge_pair(FracturePolygon(b), FracturePolygon(a), h) == r);
  return r;
}

}  // namespace

TEST_CASE("rule: far apart, parallel and close, touching, crossing well, crossing badly") {
  const std::vector<Point3> floor = square(0, 0, 0, 1);
  CHECK(judge(floor, square(0, 0, 0.5, 1), 0.1) == RejectionReason::None);
  CHECK(judge(floor, square(0, 0, 0.05, 1), 0.1) == RejectionReason::TooClose);
  // A wall standing on the floor's edge touches it along a segment: a T the mesher must snap.
  CHECK(judge(floor, wall(0.5, 0.0, 0.0, 1), 0.1) != RejectionReason::None);
  // Coplanar overlap.
  CHECK(judge(floor, square(0.5, 0.5, 0, 1), 0.1) == RejectionReason::Touching);
  // A wall through the middle, well inside: a long clean intersection.
  CHECK(judge(floor, wall(0.5, 0.2, -0.3, 0.6), 0.1) == RejectionReason::None);
  // A wall that only clips the floor's corner: a short intersection.
  CHECK(judge(floor, wall(0.95, -0.5, -0.5, 0.55), 0.1) == RejectionReason::ShortIntersection);
  // A wall crossing with its top edge just above the floor: a corner within h.
  CHECK(judge(floor, wall(0.5, 0.2, -0.5, 0.55), 0.1) == RejectionReason::VertexClose);
  // A wall crossing near the floor's edge: the intersection ends within h of that edge.
  CHECK(judge(floor, wall(0.5, 0.05, -0.3, 0.6), 0.1) == RejectionReason::EndNearEdge);
}

TEST_CASE("rejection: accepted pairs of a generated network are h apart or cross cleanly (exact reference)") {
  FamilySpec f;
  f.count = 150;
  f.size.law = SizeLaw::PowerLaw;
  f.size.alpha = 1.5;
  f.size.r_min = 0.04;
  f.size.r_max = 0.3;
  FamilySpec g;
  g.count = 60;
  g.shape.kind = ShapeKind::Rectangle;
  g.shape.aspect_ratio = 0.6;
  g.orientation.law = OrientationLaw::Fisher;
  g.orientation.kappa = 30;
  g.size.r_min = g.size.r_max = 0.1;
  GeneratorParameters p;
  p.families = {f, g};
  p.seed = 77;
  const double h = 0.02;
  p.rejection.min_distance = h;
  const GeneratedNetwork net = generate_network(p);
  REQUIRE(net.report.complete);
  REQUIRE(net.fractures.fractures.size() == 210);
  // The rule must have had work to do.
  CHECK(net.report.rejected > 50);
  const auto& fr = net.fractures.fractures;
  int crossing = 0, near = 0;
  for (std::size_t i = 0; i < fr.size(); ++i)
    for (std::size_t j = i + 1; j < fr.size(); ++j) {
      if (boxes_apart(fr[i].corners, fr[j].corners, 2 * h)) continue;
      const PairTruth t = truth(fr[i].corners, fr[j].corners);
      INFO("fractures " << i << " and " << j);
      // Distances compared with h are measured in doubles by the generator: a margin of 1e-9.
      if (!t.meet) {
        CHECK(t.distance >= h * (1 - 1e-9));
        near += t.distance < 2 * h;
        continue;
      }
      ++crossing;
      CHECK(t.common_length >= h * (1 - 1e-9));
      CHECK(t.corner_distance >= h * (1 - 1e-9));
    }
  CHECK(crossing >= 5);
  // Pairs between h and 2h: the rule was tested close to its threshold.
  CHECK(near >= 5);
}

TEST_CASE("rejection off: the same network keeps close pairs, which the reference finds") {
  FamilySpec f;
  f.count = 250;
  f.size.r_min = f.size.r_max = 0.15;
  GeneratorParameters p;
  p.families = {f};
  p.seed = 77;
  const GeneratedNetwork net = generate_network(p);
  const auto& fr = net.fractures.fractures;
  int close = 0;
  for (std::size_t i = 0; i < fr.size() && close == 0; ++i)
    for (std::size_t j = i + 1; j < fr.size(); ++j) {
      if (boxes_apart(fr[i].corners, fr[j].corners, 0.04)) continue;
      const PairTruth t = truth(fr[i].corners, fr[j].corners);
      if ((!t.meet && t.distance < 0.02) || (t.meet && t.corner_distance < 0.02)) ++close;
    }
  CHECK(close > 0);
  CHECK(net.report.rejected == 0);
  CHECK(net.report.pair_tests == 0);
}
