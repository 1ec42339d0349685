#include "dfnkit/kernel/segment_triangle.h"

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"
#include "triangle_edge_signs.h"

namespace dfn::kernel {

SegmentCrossing segment_crosses_triangle(const Point3& s, const Point3& t, const Point3& a,
                                         const Point3& b, const Point3& c) {
  DFN_PRECONDITION(is_finite(s) && is_finite(t) && is_finite(a) && is_finite(b) && is_finite(c),
                   "inputs must be finite");
  SegmentCrossing r;
  r.source_side = side_of_plane(a, b, c, s);
  r.target_side = side_of_plane(a, b, c, t);
  if (r.source_side == Side::On && r.target_side == Side::On) {
    r.kind = CrossingKind::Coplanar;
    return r;
  }
  if (r.source_side == r.target_side) return r;  // strictly on one side
  // The line through s and t is not parallel to the plane and the triangle is not flat. The
  // line meets the closed triangle exactly when it turns the same way (or not at all) about
  // the three edges: the signs of orient3d(s, t, edge start, edge end).
  const Sign edge[3] = {orient3d(s, t, a, b), orient3d(s, t, b, c), orient3d(s, t, c, a)};
  const PointLocation where = detail::location_from_edge_signs(edge);
  switch (where.where) {
    case PolygonLocation::Outside: return r;  // the line passes beside the triangle
    case PolygonLocation::Interior: r.kind = CrossingKind::Interior; break;
    case PolygonLocation::OnEdge: r.kind = CrossingKind::OnEdge; break;
    case PolygonLocation::OnCorner: r.kind = CrossingKind::AtCorner; break;
  }
  r.index = where.index;
  r.at = r.source_side == Side::On   ? SegmentPart::Source
         : r.target_side == Side::On ? SegmentPart::Target
                                     : SegmentPart::Inside;
  return r;
}

}  // namespace dfn::kernel
