#pragma once
/// \file segment_triangle.h
/// Does a segment meet a triangle given by three points, and where? Decided exactly from
/// orientation predicates on the inputs (no intersection point is constructed). The answer
/// uses the types of segment_polygon.h: the triangle is the polygon (a, b, c), its edge k runs
/// from corner k to corner k + 1 (edge 2 from c back to a), and its normal is
/// (b - a) x (c - a).

#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/segment_polygon.h"

namespace dfn::kernel {

/// Exact test of the closed segment [s, t] against the closed triangle (a, b, c).
///
/// - `source_side`, `target_side`: the sides of s and t of the oriented plane (a, b, c).
/// - Coplanar: both ends on that plane; nothing more is decided (the segment may or may not
///   meet the triangle). A flat triangle (collinear corners) has every point On its
///   "plane", so every segment is Coplanar to it.
/// - None: both ends strictly on one side, or the line of the segment passes beside the
///   triangle.
/// - Otherwise the segment meets the plane at one point, at `at` (Source or Target when that
///   end is on the plane, Inside when the ends are strictly on opposite sides), and that
///   point is in the triangle's interior (Interior), in the relative interior of edge
///   `index` (OnEdge), or is corner `index` (AtCorner).
///
/// A segment with s == t is None or Coplanar. No precondition beyond finite inputs.
SegmentCrossing segment_crosses_triangle(const Point3& s, const Point3& t, const Point3& a,
                                         const Point3& b, const Point3& c);

}  // namespace dfn::kernel
