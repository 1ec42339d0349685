// The FRAM-like rejection rule (rejection.h).
#include "dfnkit/generator/rejection.h"

#include <algorithm>
#include <limits>
#include <cmath>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/polygon_intersection.h"

namespace dfn::generator {

using kernel::Point3;

const char* to_string(RejectionReason reason) {
  switch (reason) {
    case RejectionReason::None: return "none";
    case RejectionReason::TooClose: return "too_close";
    case RejectionReason::Touching: return "touching";
    case RejectionReason::ShortIntersection: return "short_intersection";
    case RejectionReason::VertexClose: return "vertex_close";
    case RejectionReason::EndNearEdge: return "end_near_edge";
    case RejectionReason::InvalidPolygon: return "invalid_polygon";
  }
  return "?";
}

namespace {

double distance_to_segment(const Point3& p, const Point3& a, const Point3& b) {
  const Point3 ab = kernel::sub_inexact(b, a), ap = kernel::sub_inexact(p, a);
  const double len2 = kernel::dot_inexact(ab, ab);
  const double t = len2 > 0 ? std::clamp(kernel::dot_inexact(ap, ab) / len2, 0.0, 1.0) : 0.0;
  const Point3 q{a.x + t * ab.x, a.y + t * ab.y, a.z + t * ab.z};
  return kernel::distance_inexact(p, q);
}

bool on_boundary(const kernel::PointLocation& l) { return l.where != kernel::PolygonLocation::Interior; }

// A segment intersection whose ends come within h of a boundary they do not lie on.
bool end_near_edge(const kernel::PolygonIntersection& x, const kernel::FracturePolygon& p,
                   const kernel::FracturePolygon& q, double h) {
  for (std::size_t e = 0; e < x.count; ++e) {
    const kernel::IntersectionPoint& end = x.ends[e];
    if (on_boundary(end.in_first) && on_boundary(end.in_second)) return true;
    if (!on_boundary(end.in_first) && distance_to_boundary(end.rounded, p) < h) return true;
    if (!on_boundary(end.in_second) && distance_to_boundary(end.rounded, q) < h) return true;
  }
  return false;
}

bool vertex_close(const kernel::FracturePolygon& p, const kernel::FracturePolygon& q, double h) {
  for (const Point3& c : p.corners())
    if (distance_to_polygon(c, q) < h) return true;
  for (const Point3& c : q.corners())
    if (distance_to_polygon(c, p) < h) return true;
  return false;
}

// True when every corner of p lies farther than h from q's plane, all on one side, with a
// margin above the rounding of the offsets (about 1e-16 of the coordinates): then p is
// farther than h from all of q (and exactly disjoint from it).
bool beyond_plane(const kernel::FracturePolygon& p, const kernel::FracturePolygon& q, double h) {
  const Point3& n = q.normal_inexact();
  const Point3& o = q.corner(0);
  double scale = std::max({std::abs(o.x), std::abs(o.y), std::abs(o.z)});
  for (const Point3& c : p.corners()) scale = std::max({scale, std::abs(c.x), std::abs(c.y), std::abs(c.z)});
  const double bound = h * (1 + 1e-9) + 1e-12 * scale;
  int above = 0, below = 0;
  for (const Point3& c : p.corners()) {
    const double d = kernel::dot_inexact(kernel::sub_inexact(c, o), n);
    if (d > bound) ++above;
    else if (d < -bound) ++below;
    else return false;
  }
  return above == 0 || below == 0;
}

// Distance between segments ab and cd (Ericson, Real-Time Collision Detection, 5.1.9): the
// distance between two points of the segments, so never below the true distance by more
// than rounding.
double segment_distance(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Point3 u = kernel::sub_inexact(b, a), v = kernel::sub_inexact(d, c), w = kernel::sub_inexact(a, c);
  const double uu = kernel::dot_inexact(u, u), vv = kernel::dot_inexact(v, v), uv = kernel::dot_inexact(u, v);
  const double uw = kernel::dot_inexact(u, w), vw = kernel::dot_inexact(v, w);
  const double denominator = uu * vv - uv * uv;
  // Closest point parameters s on ab, t on cd; parallel segments take s = 0.
  double s = denominator > 0 ? std::clamp((uv * vw - vv * uw) / denominator, 0.0, 1.0) : 0.0;
  double t = (uv * s + vw) / vv;
  if (t < 0) {
    t = 0;
    s = std::clamp(-uw / uu, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((uv - uw) / uu, 0.0, 1.0);
  }
  const Point3 p{a.x + s * u.x, a.y + s * u.y, a.z + s * u.z}, q{c.x + t * v.x, c.y + t * v.y, c.z + t * v.z};
  return kernel::distance_inexact(p, q);
}

// Distance between two exactly disjoint convex polygons: the closest pair is then a corner
// against the other polygon or a point of each of two edges.
double disjoint_distance(const kernel::FracturePolygon& p, const kernel::FracturePolygon& q) {
  double best = std::numeric_limits<double>::infinity();
  for (const Point3& c : p.corners()) best = std::min(best, distance_to_polygon(c, q));
  for (const Point3& c : q.corners()) best = std::min(best, distance_to_polygon(c, p));
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < q.size(); ++j)
      best = std::min(best, segment_distance(p.corner(i), p.corner(p.next(i)), q.corner(j), q.corner(q.next(j))));
  return best;
}

}  // namespace

double distance_to_boundary(const Point3& p, const kernel::FracturePolygon& polygon) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k)
    best = std::min(best, distance_to_segment(p, polygon.corner(k), polygon.corner(polygon.next(k))));
  return best;
}

double distance_to_polygon(const Point3& p, const kernel::FracturePolygon& polygon) {
  const Point3& n = polygon.normal_inexact();
  const double offset = kernel::dot_inexact(kernel::sub_inexact(p, polygon.corner(0)), n);
  const Point3 foot{p.x - offset * n.x, p.y - offset * n.y, p.z - offset * n.z};
  // The foot is inside the convex polygon when it is on the inner side of every edge.
  bool inside = true;
  for (std::size_t k = 0; k < polygon.size() && inside; ++k) {
    const Point3& a = polygon.corner(k);
    const Point3 edge = kernel::sub_inexact(polygon.corner(polygon.next(k)), a);
    const Point3 inward = kernel::cross_inexact(n, edge);
    inside = kernel::dot_inexact(kernel::sub_inexact(foot, a), inward) >= 0;
  }
  if (inside) return std::abs(offset);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k)
    best = std::min(best, distance_to_segment(p, polygon.corner(k), polygon.corner(polygon.next(k))));
  return best;
}

RejectionReason judge_pair(const kernel::FracturePolygon& p, const kernel::FracturePolygon& q, double h) {
  DFN_ASSERT(h > 0, "judge_pair needs a positive distance");
  // Most pairs that pass the box prefilter are far apart across a plane: decided without
  // exact arithmetic.
  if (beyond_plane(p, q, h) || beyond_plane(q, p, h)) return RejectionReason::None;
  const kernel::PolygonIntersection x = kernel::intersect_polygons(p, q);
  if (x.is_empty()) return disjoint_distance(p, q) < h ? RejectionReason::TooClose : RejectionReason::None;
  if (x.kind != kernel::IntersectionKind::Segment) return RejectionReason::Touching;
  if (kernel::distance_inexact(x.ends[0].rounded, x.ends[1].rounded) < h) return RejectionReason::ShortIntersection;
  if (vertex_close(p, q, h)) return RejectionReason::VertexClose;
  if (end_near_edge(x, p, q, h)) return RejectionReason::EndNearEdge;
  return RejectionReason::None;
}

}  // namespace dfn::generator
