// The FRAM-like rejection rule (rejection.h).
#include "dfnkit/generator/rejection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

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

// A convex polygon as the distances see it: its corners and a unit normal (right-hand rule).
struct View {
  std::span<const Point3> corners;
  Point3 normal;
  std::size_t next(std::size_t k) const { return k + 1 == corners.size() ? 0 : k + 1; }
};

View view(const kernel::FracturePolygon& p) { return {p.corners(), p.normal_inexact()}; }

double distance_to_segment(const Point3& p, const Point3& a, const Point3& b) {
  const Point3 ab = kernel::sub_inexact(b, a), ap = kernel::sub_inexact(p, a);
  const double len2 = kernel::dot_inexact(ab, ab);
  const double t = len2 > 0 ? std::clamp(kernel::dot_inexact(ap, ab) / len2, 0.0, 1.0) : 0.0;
  const Point3 q{a.x + t * ab.x, a.y + t * ab.y, a.z + t * ab.z};
  return kernel::distance_inexact(p, q);
}

double boundary_distance(const Point3& p, const View& v) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < v.corners.size(); ++k)
    best = std::min(best, distance_to_segment(p, v.corners[k], v.corners[v.next(k)]));
  return best;
}

double polygon_distance(const Point3& p, const View& v) {
  const Point3& n = v.normal;
  const double offset = kernel::dot_inexact(kernel::sub_inexact(p, v.corners[0]), n);
  const Point3 foot{p.x - offset * n.x, p.y - offset * n.y, p.z - offset * n.z};
  // The foot is inside the convex polygon when it is on the inner side of every edge.
  bool inside = true;
  for (std::size_t k = 0; k < v.corners.size() && inside; ++k) {
    const Point3& a = v.corners[k];
    const Point3 inward = kernel::cross_inexact(n, kernel::sub_inexact(v.corners[v.next(k)], a));
    inside = kernel::dot_inexact(kernel::sub_inexact(foot, a), inward) >= 0;
  }
  return inside ? std::abs(offset) : boundary_distance(p, v);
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
double disjoint_distance(const View& p, const View& q) {
  double best = std::numeric_limits<double>::infinity();
  for (const Point3& c : p.corners) best = std::min(best, polygon_distance(c, q));
  for (const Point3& c : q.corners) best = std::min(best, polygon_distance(c, p));
  for (std::size_t i = 0; i < p.corners.size(); ++i)
    for (std::size_t j = 0; j < q.corners.size(); ++j)
      best = std::min(best, segment_distance(p.corners[i], p.corners[p.next(i)], q.corners[j], q.corners[q.next(j)]));
  return best;
}

// The smallest offset of p's corners from q's plane when they all lie strictly on one side of
// it, by more than a margin above the rounding of the offsets (about 1e-16 of the
// coordinates, and the corners' own offsets from their canonical plane); else -1. A positive
// answer means the polygons are exactly disjoint, at least that far apart.
double separation(const View& p, const View& q) {
  const Point3& o = q.corners[0];
  double scale = std::max({std::abs(o.x), std::abs(o.y), std::abs(o.z)});
  for (const Point3& c : p.corners) scale = std::max({scale, std::abs(c.x), std::abs(c.y), std::abs(c.z)});
  const double margin = 1e-12 * scale;
  double smallest = std::numeric_limits<double>::infinity();
  int above = 0, below = 0;
  for (const Point3& c : p.corners) {
    const double d = kernel::dot_inexact(kernel::sub_inexact(c, o), q.normal);
    if (d > margin) ++above;
    else if (d < -margin) ++below;
    else return -1;
    smallest = std::min(smallest, std::abs(d) - margin);
  }
  return above == 0 || below == 0 ? smallest : -1;
}

bool on_boundary(const kernel::PointLocation& l) { return l.where != kernel::PolygonLocation::Interior; }

// A segment intersection whose ends come within h of a boundary they do not lie on.
bool end_near_edge(const kernel::PolygonIntersection& x, const View& p, const View& q, double h) {
  for (std::size_t e = 0; e < x.count; ++e) {
    const kernel::IntersectionPoint& end = x.ends[e];
    if (on_boundary(end.in_first) && on_boundary(end.in_second)) return true;
    if (!on_boundary(end.in_first) && boundary_distance(end.rounded, p) < h) return true;
    if (!on_boundary(end.in_second) && boundary_distance(end.rounded, q) < h) return true;
  }
  return false;
}

bool vertex_close(const View& p, const View& q, double h) {
  for (const Point3& c : p.corners)
    if (polygon_distance(c, q) < h) return true;
  for (const Point3& c : q.corners)
    if (polygon_distance(c, p) < h) return true;
  return false;
}

// Newell's normal of a planar polygon's corners, unit.
Point3 newell_normal(std::span<const Point3> c) {
  Point3 n{0, 0, 0};
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Point3& a = c[k];
    const Point3& b = c[k + 1 == c.size() ? 0 : k + 1];
    n = {n.x + (a.y - b.y) * (a.z + b.z), n.y + (a.z - b.z) * (a.x + b.x), n.z + (a.x - b.x) * (a.y + b.y)};
  }
  const double len = kernel::norm_inexact(n);
  return {n.x / len, n.y / len, n.z / len};
}

}  // namespace

double distance_to_boundary(const Point3& p, const kernel::FracturePolygon& polygon) {
  return boundary_distance(p, view(polygon));
}

double distance_to_polygon(const Point3& p, const kernel::FracturePolygon& polygon) {
  return polygon_distance(p, view(polygon));
}

bool too_close_across_a_plane(const std::vector<Point3>& candidate, const kernel::FracturePolygon& accepted,
                              double h) {
  const View p{candidate, newell_normal(candidate)}, q = view(accepted);
  const double apart = std::max(separation(p, q), separation(q, p));
  return apart >= 0 && apart < h && disjoint_distance(p, q) < h;
}

RejectionReason judge_pair(const kernel::FracturePolygon& first, const kernel::FracturePolygon& second, double h) {
  DFN_ASSERT(h > 0, "judge_pair needs a positive distance");
  const View p = view(first), q = view(second);
  // Most pairs that pass the box prefilter are far apart across a plane: decided without
  // exact arithmetic.
  if (std::max(separation(p, q), separation(q, p)) >= h) return RejectionReason::None;
  const kernel::PolygonIntersection x = kernel::intersect_polygons(first, second);
  if (x.is_empty()) return disjoint_distance(p, q) < h ? RejectionReason::TooClose : RejectionReason::None;
  if (x.kind != kernel::IntersectionKind::Segment) return RejectionReason::Touching;
  if (kernel::distance_inexact(x.ends[0].rounded, x.ends[1].rounded) < h) return RejectionReason::ShortIntersection;
  if (vertex_close(p, q, h)) return RejectionReason::VertexClose;
  if (end_near_edge(x, p, q, h)) return RejectionReason::EndNearEdge;
  return RejectionReason::None;
}

}  // namespace dfn::generator
