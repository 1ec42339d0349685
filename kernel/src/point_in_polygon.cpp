#include "dfnkit/kernel/point_in_polygon.h"

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"

namespace dfn::kernel {

const char* to_string(PolygonLocation l) {
  switch (l) {
    case PolygonLocation::Outside: return "outside";
    case PolygonLocation::Interior: return "interior";
    case PolygonLocation::OnEdge: return "on edge";
    case PolygonLocation::OnCorner: return "on corner";
  }
  return "?";
}

namespace {

// Classifies from the signs s_k = orientation(edge k, point) * polygon orientation, for a
// strictly convex polygon: all positive = interior; one zero = on that edge; two zeros at
// consecutive edges k-1, k = on corner k; any negative = outside.
template <class EdgeSign>
PointLocation classify(std::size_t n, EdgeSign&& edge_sign) {
  int zeros = 0;
  int first_zero = -1, second_zero = -1;
  for (std::size_t k = 0; k < n; ++k) {
    const Sign s = edge_sign(k);
    if (s == Sign::Negative) return {PolygonLocation::Outside, -1};
    if (s == Sign::Zero) {
      ++zeros;
      (first_zero < 0 ? first_zero : second_zero) = int(k);
    }
  }
  if (zeros == 0) return {PolygonLocation::Interior, -1};
  if (zeros == 1) return {PolygonLocation::OnEdge, first_zero};
  DFN_ASSERT(zeros == 2, "a point is on at most two edge lines of a strictly convex polygon");
  // Edges first_zero < second_zero meet at their shared corner.
  if (first_zero == 0 && second_zero == int(n) - 1) return {PolygonLocation::OnCorner, 0};
  DFN_ASSERT(second_zero == first_zero + 1, "the two edges are consecutive");
  return {PolygonLocation::OnCorner, second_zero};
}

}  // namespace

PointLocation locate_in_polygon(const FracturePolygon& polygon, const Point3& p) {
  const int u = (polygon.projection_axis() + 1) % 3, v = (polygon.projection_axis() + 2) % 3;
  const Sign o = polygon.projected_orientation();
  return classify(polygon.size(), [&](std::size_t k) {
    const Point3& a = polygon.corner(k);
    const Point3& b = polygon.corner(polygon.next(k));
    return o * orient2d(a[u], a[v], b[u], b[v], p[u], p[v]);
  });
}

PointLocation locate_in_polygon(const FracturePolygon& polygon, const ExactPoint3& p) {
  const int u = (polygon.projection_axis() + 1) % 3, v = (polygon.projection_axis() + 2) % 3;
  const Sign o = polygon.projected_orientation();
  const Epeck::Point_2 q(p[u], p[v]);
  return classify(polygon.size(), [&](std::size_t k) {
    const Point3& a = polygon.corner(k);
    const Point3& b = polygon.corner(polygon.next(k));
    return o * to_sign(CGAL::orientation(Epeck::Point_2(a[u], a[v]), Epeck::Point_2(b[u], b[v]), q));
  });
}

}  // namespace dfn::kernel
