#pragma once
// Internal to the kernel (not installed): where a point of a triangle's plane lies in the
// triangle, from the three signs of its edges, as segment_triangle.cpp and
// point_in_triangle.cpp both need it.

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/point_in_polygon.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::kernel::detail {

// edge[k]: the sign of the point against edge k (corner k to corner k + 1) of a non-flat
// triangle, all measured with one orientation. Mixed signs: outside; none zero: interior;
// one zero: on that edge; two zeros: on the corner the two edges share (edges k - 1 and k
// meet at corner k, edges 0 and 2 at corner 0). Three zeros cannot happen for a non-flat
// triangle.
inline PointLocation location_from_edge_signs(const Sign (&edge)[3]) {
  bool positive = false, negative = false;
  int zeros = 0, first_zero = -1, second_zero = -1;
  for (int k = 0; k < 3; ++k) {
    positive |= edge[k] == Sign::Positive;
    negative |= edge[k] == Sign::Negative;
    if (edge[k] == Sign::Zero) (zeros++ == 0 ? first_zero : second_zero) = k;
  }
  if (positive && negative) return {PolygonLocation::Outside, -1};
  if (zeros == 0) return {PolygonLocation::Interior, -1};
  if (zeros == 1) return {PolygonLocation::OnEdge, first_zero};
  DFN_ASSERT(zeros == 2, "a point is on at most two edge lines of a non-flat triangle");
  return {PolygonLocation::OnCorner, first_zero == 0 && second_zero == 2 ? 0 : second_zero};
}

}  // namespace dfn::kernel::detail
