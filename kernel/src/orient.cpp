#include "dfnkit/kernel/orient.h"

namespace dfn::kernel {

Sign orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return to_sign(CGAL::orientation(to_epick(a), to_epick(b), to_epick(c), to_epick(d)));
}

Sign orient3d(const ExactPoint3& a, const ExactPoint3& b, const ExactPoint3& c,
              const ExactPoint3& d) {
  return to_sign(CGAL::orientation(a, b, c, d));
}

Sign orient2d(double a0, double a1, double b0, double b1, double c0, double c1) {
  using P2 = Epick::Point_2;
  return to_sign(CGAL::orientation(P2(a0, a1), P2(b0, b1), P2(c0, c1)));
}

bool are_collinear(const Point3& a, const Point3& b, const Point3& c) {
  return CGAL::collinear(to_epick(a), to_epick(b), to_epick(c));
}

}  // namespace dfn::kernel
