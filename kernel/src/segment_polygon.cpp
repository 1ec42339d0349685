#include "dfnkit/kernel/segment_polygon.h"

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/point_in_polygon.h"

namespace dfn::kernel {

const char* to_string(CrossingKind k) {
  switch (k) {
    case CrossingKind::None: return "none";
    case CrossingKind::Interior: return "interior";
    case CrossingKind::OnEdge: return "on edge";
    case CrossingKind::AtCorner: return "at corner";
    case CrossingKind::Coplanar: return "coplanar";
  }
  return "?";
}

const char* to_string(SegmentPart p) {
  switch (p) {
    case SegmentPart::Source: return "source";
    case SegmentPart::Target: return "target";
    case SegmentPart::Inside: return "inside";
  }
  return "?";
}

SegmentCrossing segment_crosses_polygon(const FracturePolygon& polygon, const Point3& s,
                                        const Point3& t) {
  return segment_crosses_polygon(polygon, s, t, polygon.side(s), polygon.side(t));
}

SegmentCrossing segment_crosses_polygon(const FracturePolygon& polygon, const Point3& s,
                                        const Point3& t, Side s_side, Side t_side) {
  DFN_PRECONDITION(is_finite(s) && is_finite(t), "segment ends must be finite");
  DFN_PRECONDITION(s != t, "a segment has two distinct ends");
  DFN_ASSERT(s_side == polygon.side(s) && t_side == polygon.side(t), "given sides are exact");
  SegmentCrossing r;
  r.source_side = s_side;
  r.target_side = t_side;
  if (s_side == Side::On && t_side == Side::On) {
    r.kind = CrossingKind::Coplanar;
    return r;
  }
  if (s_side == t_side) return r;  // strictly on one side

  auto from_location = [&](PointLocation loc, SegmentPart at) {
    r.at = at;
    switch (loc.where) {
      case PolygonLocation::Outside: r.kind = CrossingKind::None; break;
      case PolygonLocation::Interior: r.kind = CrossingKind::Interior; break;
      case PolygonLocation::OnEdge: r.kind = CrossingKind::OnEdge; break;
      case PolygonLocation::OnCorner: r.kind = CrossingKind::AtCorner; break;
    }
    r.index = loc.index;
    return r;
  };
  // One end on the plane: the meeting point is that end, located exactly in 2D.
  if (s_side == Side::On) return from_location(locate_in_polygon(polygon, s), SegmentPart::Source);
  if (t_side == Side::On) return from_location(locate_in_polygon(polygon, t), SegmentPart::Target);

  // Proper crossing of the plane. With u above and v below, the crossing point is strictly
  // left of edge k (inside, for a polygon counter-clockwise about its normal) exactly when
  // orient3d(u, v, q_k, q_k+1) < 0, q being the lifted corners.
  const Point3& u = s_side == Side::Above ? s : t;
  const Point3& v = s_side == Side::Above ? t : s;
  const std::size_t n = polygon.size();
  int zeros = 0, first_zero = -1, second_zero = -1;
  if (polygon.is_exactly_planar()) {
    for (std::size_t k = 0; k < n; ++k) {
      const Sign o = orient3d(u, v, polygon.corner(k), polygon.corner(polygon.next(k)));
      if (o == Sign::Positive) return r;
      if (o == Sign::Zero) ++zeros, (first_zero < 0 ? first_zero : second_zero) = int(k);
    }
  } else {
    const ExactPoint3 eu = to_exact(u), ev = to_exact(v);
    for (std::size_t k = 0; k < n; ++k) {
      const Sign o = to_sign(CGAL::orientation(eu, ev, polygon.lifted_corner(k),
                                               polygon.lifted_corner(polygon.next(k))));
      if (o == Sign::Positive) return r;
      if (o == Sign::Zero) ++zeros, (first_zero < 0 ? first_zero : second_zero) = int(k);
    }
  }
  r.at = SegmentPart::Inside;
  if (zeros == 0) {
    r.kind = CrossingKind::Interior;
  } else if (zeros == 1) {
    r.kind = CrossingKind::OnEdge;
    r.index = first_zero;
  } else {
    DFN_ASSERT(zeros == 2, "a line meets at most two edge lines of a convex polygon there");
    r.kind = CrossingKind::AtCorner;
    r.index = (first_zero == 0 && second_zero == int(n) - 1) ? 0 : second_zero;
  }
  return r;
}

}  // namespace dfn::kernel
