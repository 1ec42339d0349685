#pragma once
/// \file point_in_triangle.h
/// Exact location of a point in a triangle of its plane, from orientation signs on a
/// coordinate projection. The answer uses the types of point_in_polygon.h: the triangle is
/// the polygon (a, b, c), its edge k runs from corner k to corner k + 1 (edge 2 from c back
/// to a).

#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/point_in_polygon.h"

namespace dfn::kernel {

/// Location of q in the closed triangle (a, b, c), q being in the triangle's plane.
///
/// The test runs on the projection dropping the first coordinate axis (x, then y, then z)
/// along which the triangle does not project to a segment; for a coplanar q that projection
/// preserves the location exactly. A flat triangle (collinear corners) has no interior and
/// no such projection: every q is Outside, even one on the segment it spans.
///
/// Precondition: orient3d(a, b, c, q) == Zero (checked with DFN_PRECONDITION). For a q off
/// the plane the result would be that of its projection, which callers must not rely on.
PointLocation locate_in_triangle(const Point3& a, const Point3& b, const Point3& c,
                                 const Point3& q);

}  // namespace dfn::kernel
