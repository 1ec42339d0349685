#pragma once
/// \file orient.h
/// Orientation predicates, exact for any finite double input (CGAL filtered predicates).
/// Our predicates live in dfn::kernel so they never clash with TetGen's global orient3d.

#include "dfnkit/kernel/exact.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::kernel {

/// Sign of det(b - a, c - a, d - a). Positive when d lies on the side of the plane (a, b, c)
/// that the normal (b - a) x (c - a) points to; Zero when the four points are coplanar.
Sign orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d);
/// Same, for exactly constructed points.
Sign orient3d(const ExactPoint3& a, const ExactPoint3& b, const ExactPoint3& c,
              const ExactPoint3& d);

/// Side of d with respect to the oriented plane through a, b, c (normal (b - a) x (c - a)).
inline Side side_of_plane(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return to_side(orient3d(a, b, c, d));
}

/// Sign of det(b - a, c - a) for the 2D points (a0, a1), (b0, b1), (c0, c1).
/// Positive when c is to the left of the line from a to b.
Sign orient2d(double a0, double a1, double b0, double b1, double c0, double c1);

/// Exactly: are a, b and c on one line? (All three 2D projections of the triangle vanish.)
bool are_collinear(const Point3& a, const Point3& b, const Point3& c);

}  // namespace dfn::kernel
