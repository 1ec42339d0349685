#include "dfnkit/kernel/plane_lift.h"

#include <cmath>

#include "dfnkit/kernel/orient.h"
#include "exact_kernel.h"

namespace dfn::kernel {

int lift_axis(const Point3& a, const Point3& b, const Point3& c) {
  const Point3 n = cross_inexact(sub_inexact(b, a), sub_inexact(c, a));
  const double m[3] = {std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)};
  const int axis = m[0] >= m[1] ? (m[0] >= m[2] ? 0 : 2) : (m[1] >= m[2] ? 1 : 2);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  // The exact normal's axis component is the orientation of the triangle projected on (u, v).
  if (orient2d(a[u], a[v], b[u], b[v], c[u], c[v]) == Sign::Zero) return -1;
  return axis;
}

std::optional<Point3> lift_onto_plane(const PlaneClassifier& plane, int axis, const Point3& p) {
  using detail::ENumber;
  using detail::to_ek;
  const auto A = to_ek(plane.a()), B = to_ek(plane.b()), C = to_ek(plane.c());
  const auto n = CGAL::cross_product(B - A, C - A);
  const ENumber coeff[3] = {n.x(), n.y(), n.z()};
  if (CGAL::sign(coeff[axis]) == CGAL::ZERO) return std::nullopt;
  // n . (x - A) = 0 solved for x[axis], the other two coordinates being p's.
  const ENumber pa[3] = {ENumber(p.x) - A.x(), ENumber(p.y) - A.y(), ENumber(p.z) - A.z()};
  ENumber rest = 0;
  for (int k = 0; k < 3; ++k)
    if (k != axis) rest += coeff[k] * pa[k];
  const ENumber base[3] = {A.x(), A.y(), A.z()};
  const double value = detail::round_exact(base[axis] - rest / coeff[axis]);
  if (!std::isfinite(value)) return std::nullopt;
  Point3 out = p;
  (axis == 0 ? out.x : axis == 1 ? out.y : out.z) = value;
  return out;
}

}  // namespace dfn::kernel
