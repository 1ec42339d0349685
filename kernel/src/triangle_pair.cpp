#include "dfnkit/kernel/triangle_pair.h"

#include <CGAL/intersections.h>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/exact.h"

namespace dfn::kernel {

const char* to_string(TrianglePairContact c) {
  switch (c) {
    case TrianglePairContact::Apart: return "apart";
    case TrianglePairContact::Shared: return "shared";
    case TrianglePairContact::Overlapping: return "overlapping";
  }
  return "?";
}

TrianglePairContact triangle_pair_contact(const Point3& a0, const Point3& a1, const Point3& a2, const Point3& b0,
                                          const Point3& b1, const Point3& b2) {
  using T3 = Epick::Triangle_3;
  using S3 = Epick::Segment_3;
  const Point3 a[3] = {a0, a1, a2}, b[3] = {b0, b1, b2};
  DFN_PRECONDITION(!CGAL::collinear(to_epick(a0), to_epick(a1), to_epick(a2)) &&
                       !CGAL::collinear(to_epick(b0), to_epick(b1), to_epick(b2)),
                   "triangles are not flat");
  int in_b[3] = {-1, -1, -1};  // the corner of b equal to a[k]
  int shared = 0;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      if (a[k] == b[j]) {
        in_b[k] = j;
        ++shared;
      }
  const T3 ta(to_epick(a0), to_epick(a1), to_epick(a2)), tb(to_epick(b0), to_epick(b1), to_epick(b2));
  if (shared == 0) return CGAL::do_intersect(ta, tb) ? TrianglePairContact::Overlapping : TrianglePairContact::Apart;
  if (shared == 3) return TrianglePairContact::Overlapping;
  if (shared == 1) {
    int v = 0;
    while (in_b[v] < 0) ++v;
    const int w = in_b[v];
    const S3 opposite_a(to_epick(a[(v + 1) % 3]), to_epick(a[(v + 2) % 3]));
    const S3 opposite_b(to_epick(b[(w + 1) % 3]), to_epick(b[(w + 2) % 3]));
    return CGAL::do_intersect(opposite_a, tb) || CGAL::do_intersect(opposite_b, ta) ? TrianglePairContact::Overlapping
                                                                                   : TrianglePairContact::Shared;
  }
  // One shared edge (u, w); p and q are the third corners.
  int free_a = 0;
  while (in_b[free_a] >= 0) ++free_a;
  int free_b = 0;
  while (free_b == in_b[0] || free_b == in_b[1] || free_b == in_b[2]) ++free_b;
  const Point3& u = a[(free_a + 1) % 3];
  const Point3& w = a[(free_a + 2) % 3];
  const auto P = to_epick(a[free_a]), Q = to_epick(b[free_b]), U = to_epick(u), W = to_epick(w);
  if (CGAL::orientation(U, W, P, Q) != CGAL::COPLANAR) return TrianglePairContact::Shared;
  return CGAL::coplanar_orientation(U, W, P, Q) == CGAL::POSITIVE ? TrianglePairContact::Overlapping
                                                                 : TrianglePairContact::Shared;
}

}  // namespace dfn::kernel
