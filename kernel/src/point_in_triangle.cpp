#include "dfnkit/kernel/point_in_triangle.h"

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"
#include "triangle_edge_signs.h"

namespace dfn::kernel {

PointLocation locate_in_triangle(const Point3& a, const Point3& b, const Point3& c,
                                 const Point3& q) {
  DFN_PRECONDITION(orient3d(a, b, c, q) == Sign::Zero, "q lies in the triangle's plane");
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    if (orient2d(a[u], a[v], b[u], b[v], c[u], c[v]) == Sign::Zero)
      continue;  // the triangle projects to a segment along this axis
    // q is in the plane, so its three signs cannot all oppose the triangle's turn: mixed
    // signs are the only way out.
    const Sign edge[3] = {orient2d(a[u], a[v], b[u], b[v], q[u], q[v]),
                          orient2d(b[u], b[v], c[u], c[v], q[u], q[v]),
                          orient2d(c[u], c[v], a[u], a[v], q[u], q[v])};
    return detail::location_from_edge_signs(edge);
  }
  return {PolygonLocation::Outside, -1};  // flat: no projection is a triangle
}

}  // namespace dfn::kernel
